// <pmath.h>, the plural math library in MPL: every routine on every PE against the host's libm
// (in double, rounded to float: the correctly rounded value but for rare ties), in ulps, over
// random arguments in the domains its header states, and its special cases.
#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include "tests/mplc/mplc_harness.h"

using namespace mpsim;
using namespace mpsim::test;

namespace {

// The distance between two floats in units in the last place (adjacent floats are 1 apart).
int64_t ulps(float a, float b) {
  auto ordered = [](float f) {
    int32_t i;
    std::memcpy(&i, &f, 4);
    return i < 0 ? int64_t(INT32_MIN) - i : int64_t(i);
  };
  return std::llabs(ordered(a) - ordered(b));
}

constexpr int kRounds = 8;  // arguments per PE: 8 x 1024 per routine on the 1K machine

// Runs `call` (an MPL expression of plural floats a and b) on kRounds x nproc arguments drawn by
// the host, and returns the host's arguments and the machine's results.
struct Sample {
  std::vector<float> a, b, got;
};

Sample run_routine(const std::string& call, std::function<float(std::mt19937&)> draw_a,
                   std::function<float(std::mt19937&)> draw_b = nullptr) {
  std::string src = "#include <pmath.h>\nplural float in_a[" + std::to_string(kRounds) + "], in_b[" + std::to_string(kRounds) +
                    "], out[" + std::to_string(kRounds) + "];\nvoid main() {\n  int k;\n  for (k = 0; k < " + std::to_string(kRounds) +
                    "; k++) {\n    plural float a = in_a[k], b = in_b[k];\n    out[k] = " + call + ";\n  }\n}\n";
  const MachineModel& m = model("mp1-1k");
  isa::Program p = compile_mpl(src, 1, m);
  auto dpu = std::make_unique<TestDpu>(m, std::move(p), Fidelity::Functional);
  auto addr = [&](const std::string& name) { return dpu->prog.symbols.at(name).value; };
  Sample s;
  std::mt19937 rng(12345);
  const uint32_t npe = dpu->pe().npe();
  for (int k = 0; k < kRounds; ++k)
    for (uint32_t pe = 0; pe < npe; ++pe) {
      float a = draw_a(rng), b = draw_b ? draw_b(rng) : 0.0f;
      uint32_t ua, ub;
      std::memcpy(&ua, &a, 4);
      std::memcpy(&ub, &b, 4);
      dpu->pe().write_mem(pe, addr("in_a") + 4 * k, isa::DataType::U32, ua);
      dpu->pe().write_mem(pe, addr("in_b") + 4 * k, isa::DataType::U32, ub);
      s.a.push_back(a);
      s.b.push_back(b);
    }
  dpu->run();
  for (int k = 0; k < kRounds; ++k)
    for (uint32_t pe = 0; pe < npe; ++pe) {
      uint32_t u = uint32_t(dpu->pe().read_mem(pe, addr("out") + 4 * k, isa::DataType::U32));
      float f;
      std::memcpy(&f, &u, 4);
      s.got.push_back(f);
    }
  return s;
}

std::function<float(std::mt19937&)> uniform(float lo, float hi) {
  return [lo, hi](std::mt19937& r) { return std::uniform_real_distribution<float>(lo, hi)(r); };
}
// Magnitudes spread over the exponents, as log and pow meet them.
std::function<float(std::mt19937&)> log_uniform(float lo, float hi) {
  return [lo, hi](std::mt19937& r) { return std::exp(std::uniform_real_distribution<float>(std::log(lo), std::log(hi))(r)); };
}

// The largest error over the sample; `absolute` forgives errors below it (near a zero of the function).
int64_t worst_ulps(const Sample& s, std::function<double(double, double)> ref, double absolute = 0, std::string* where = nullptr) {
  int64_t worst = 0;
  for (size_t i = 0; i < s.got.size(); ++i) {
    float want = float(ref(s.a[i], s.b[i]));
    if (std::fabs(double(want) - double(s.got[i])) <= absolute) continue;
    int64_t u = ulps(want, s.got[i]);
    if (u > worst) {
      worst = u;
      if (where) *where = "at " + std::to_string(s.a[i]) + ", " + std::to_string(s.b[i]) + ": " + std::to_string(s.got[i]) + " vs " + std::to_string(want);
    }
  }
  return worst;
}

}  // namespace

TEST(Pmath, SqrtIsExactAndZeroBelowZero) {
  Sample s = run_routine("p_sqrt(a)", uniform(-10.0f, 1e6f));
  for (size_t i = 0; i < s.got.size(); ++i) EXPECT_EQ(s.got[i], s.a[i] > 0 ? std::sqrt(s.a[i]) : 0.0f) << s.a[i];
}

TEST(Pmath, SinAndCosWithinTwoUlps) {
  std::string where;
  Sample s = run_routine("p_sin(a)", uniform(-1000.0f, 1000.0f));
  EXPECT_LE(worst_ulps(s, [](double a, double) { return std::sin(a); }, 0x1p-24, &where), 2) << where;
  Sample c = run_routine("p_cos(a)", uniform(-1000.0f, 1000.0f));
  EXPECT_LE(worst_ulps(c, [](double a, double) { return std::cos(a); }, 0x1p-24, &where), 2) << where;
  Sample small = run_routine("p_sin(a)", uniform(-1.0f, 1.0f));
  EXPECT_LE(worst_ulps(small, [](double a, double) { return std::sin(a); }, 0, &where), 2) << where;
}

TEST(Pmath, ExpAndLogWithinTwoUlps) {
  std::string where;
  Sample e = run_routine("p_exp(a)", uniform(-87.0f, 88.0f));
  EXPECT_LE(worst_ulps(e, [](double a, double) { return std::exp(a); }, 0, &where), 2) << where;
  Sample l = run_routine("p_log(a)", log_uniform(1.2e-38f, 3e38f));
  EXPECT_LE(worst_ulps(l, [](double a, double) { return std::log(a); }, 0, &where), 2) << where;
  Sample near_one = run_routine("p_log(a)", uniform(0.5f, 2.0f));
  EXPECT_LE(worst_ulps(near_one, [](double a, double) { return std::log(a); }, 0x1p-24, &where), 2) << where;
}

TEST(Pmath, AtanAndAtan2WithinThreeUlps) {
  std::string where;
  Sample t = run_routine("p_atan(a)", uniform(-100.0f, 100.0f));
  EXPECT_LE(worst_ulps(t, [](double a, double) { return std::atan(a); }, 0, &where), 3) << where;
  Sample t2 = run_routine("p_atan2(a, b)", uniform(-10.0f, 10.0f), uniform(-10.0f, 10.0f));
  EXPECT_LE(worst_ulps(t2, [](double a, double b) { return std::atan2(a, b); }, 0, &where), 3) << where;
}

TEST(Pmath, PowWithin24UlpsWhereTheProductIsModerate) {
  std::string where;
  Sample p = run_routine("p_pow(a, b)", uniform(0.1f, 10.0f), uniform(-4.0f, 4.0f));
  EXPECT_LE(worst_ulps(p, [](double a, double b) { return std::pow(a, b); }, 0, &where), 24) << where;
}

TEST(Pmath, SpecialCases) {
  auto one = [](const std::string& call) {
    Sample s = run_routine(call, [](std::mt19937&) { return 0.0f; });
    return s.got[0];
  };
  EXPECT_EQ(one("p_exp(a + 100.0f)"), INFINITY);
  EXPECT_EQ(one("p_exp(a - 200.0f)"), 0.0f);
  EXPECT_EQ(one("p_exp(a)"), 1.0f);
  EXPECT_EQ(one("p_log(a + 1.0f)"), 0.0f);
  EXPECT_LT(one("p_log(a)"), -1e38f);
  EXPECT_EQ(one("p_log(a - 1.0f)"), 0.0f);
  EXPECT_EQ(one("p_pow(a, a)"), 1.0f);
  EXPECT_EQ(one("p_pow(a - 2.0f, a + 3.0f)"), -8.0f);
  EXPECT_EQ(one("p_pow(a - 2.0f, a + 0.5f)"), 0.0f);
  EXPECT_EQ(one("p_atan2(a, a)"), 0.0f);
  EXPECT_FLOAT_EQ(one("p_atan2(a + 1.0f, a)"), float(M_PI / 2));
  EXPECT_FLOAT_EQ(one("p_atan2(a, a - 1.0f)"), float(M_PI));
  EXPECT_EQ(one("p_sin(a)"), 0.0f);
  EXPECT_EQ(one("p_cos(a)"), 1.0f);
}
