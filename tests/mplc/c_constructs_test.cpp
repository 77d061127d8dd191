// MPL closer to C (issue 13, part 1): the reductions and scans that complete the set. Each
// program runs at every optimisation level and on a register-starved target, its results
// checked against the same computation on the host.

#include "tests/mplc/mplc_harness.h"

using namespace mpsim;
using namespace mpsim::test;

namespace {

// A per-PE pseudo-random 32-bit value, written the same way in MPL and here.
uint32_t hash(uint32_t p) {
  uint32_t h = p * 2654435761u;
  h ^= h >> 13;
  h *= 2246822519u;
  return h ^ (h >> 16);
}
const char* const kHashMpl =
    "plural unsigned int hash(plural unsigned int p) {\n"
    "  plural unsigned int h = p * 2654435761u;\n"
    "  h ^= h >> 13;\n"
    "  h *= 2246822519u;\n"
    "  return h ^ (h >> 16);\n"
    "}\n";

}  // namespace

TEST(CConstructs, ReductionsAndScansMatchTheHost) {
  // Every operator over hashed values with about a third of the PEs disabled, and over no PE
  // at all (the identity): 32-bit integers and, where the operator has them, floats.
  std::string src = std::string(kHashMpl) + R"(
    plural int iscan[4];
    plural float fscan;
    void main() {
      plural unsigned int h = hash(iproc);
      plural int x = h, odd = h | 1;
      plural float f = 1.0f + ((int) (h & 255) - 128) / 4096.0f;
      int mul = 0, xr = 0, an = 0, o = 0, e_mul = 0, e_xor = 0, e_and = 0, e_or = 0;
      float fmul = 0, e_fmul = 0;
      iscan[0] = iscan[1] = iscan[2] = iscan[3] = 12345;
      fscan = -1;
      if (h % 3 != 0) {
        mul = reduceMul(odd);
        xr = reduceXor(x);
        an = reduceAnd(x | 0x10000);
        o = reduceOr(x & 0x7f00ff);
        fmul = reduceMul(f);
        iscan[0] = scanOr(x & 0xff0);
        iscan[1] = scanAnd(x | 0x0f0f0f0f);
        iscan[2] = scanXor(x);
        iscan[3] = scanMul(odd, iproc % 37 == 0);
        fscan = scanMul(f);
      }
      if (iproc < 0) {
        e_mul = reduceMul(x); e_xor = reduceXor(x); e_and = reduceAnd(x); e_or = reduceOr(x); e_fmul = reduceMul(f);
      }
      printf("%u %u %u %u %a | %d %d %d %d %a\n", mul, xr, an, o, fmul, e_mul, e_xor, e_and, e_or, e_fmul);
    }
  )";
  MplRun r = run_levels(src);
  const uint32_t n = r.npe();
  std::vector<bool> on(n);
  for (uint32_t p = 0; p < n; ++p) on[p] = hash(p) % 3 != 0;
  uint32_t mul = 1, xr = 0, an = ~0u, o = 0;
  for (uint32_t p = 0; p < n; ++p)
    if (on[p]) {
      uint32_t h = hash(p);
      mul *= h | 1;
      xr ^= h;
      an &= h | 0x10000;
      o |= h & 0x7f00ff;
    }
  auto fval = [](uint32_t p) { return 1.0f + float(int(hash(p) & 255) - 128) / 4096.0f; };
  // A float reduction combines pairwise in iproc order, disabled PEs giving the identity.
  std::vector<float> level(n);
  for (uint32_t p = 0; p < n; ++p) level[p] = on[p] ? fval(p) : 1.0f;
  for (size_t m = n; m > 1; m = (m + 1) / 2) {
    for (size_t k = 0; k < m / 2; ++k) level[k] = level[2 * k] * level[2 * k + 1];
    if (m % 2) level[m / 2] = level[m - 1];
  }
  char buf[256];
  std::snprintf(buf, sizeof buf, "%u %u %u %u %a | 1 0 -1 0 %a\n", mul, xr, an, o, double(level[0]), 1.0);
  EXPECT_EQ(r.console, buf);
  uint32_t s_or = 0, s_and = ~0u, s_xor = 0, s_mul = 1;
  float s_f = 1.0f;
  for (uint32_t p = 0; p < n; ++p) {
    uint32_t h = hash(p);
    if (!on[p]) {
      for (int k = 0; k < 4; ++k) EXPECT_EQ(r.plural<int32_t>("iscan", k)[p], 12345) << p;
      EXPECT_EQ(r.plural<float>("fscan")[p], -1.0f) << p;
      continue;
    }
    s_or |= h & 0xff0;
    s_and &= h | 0x0f0f0f0f;
    s_xor ^= h;
    if (p % 37 == 0) s_mul = 1;  // a segment starts here
    s_mul *= h | 1;
    s_f *= fval(p);
    EXPECT_EQ(r.plural<uint32_t>("iscan", 0)[p], s_or) << p;
    EXPECT_EQ(r.plural<uint32_t>("iscan", 1)[p], s_and) << p;
    EXPECT_EQ(r.plural<uint32_t>("iscan", 2)[p], s_xor) << p;
    EXPECT_EQ(r.plural<uint32_t>("iscan", 3)[p], s_mul) << p;
    EXPECT_EQ(r.plural<float>("fscan")[p], s_f) << p;
  }
}

// ---------------------------------------------------------------------------- errors

namespace {

std::string compile_errors(const std::string& src) {
  mplc::CompileOptions opt = mplc::options_for(model("mp1-1k"), 1);
  Diagnostics d;
  mplc::compile(SourceFile("bad.mpl", src), opt, d);
  return d.format();
}

// "bad.mpl:LINE:COL: error: MESSAGE", with the source line and a caret under the column.
void expect_error(const std::string& src, int line, int col, const std::string& message) {
  std::string text = compile_errors(src);
  std::string head = "bad.mpl:" + std::to_string(line) + ":" + std::to_string(col) + ": error: ";
  size_t at = text.find(head);
  EXPECT_NE(at, std::string::npos) << "expected an error at " << line << ":" << col << " in:\n" << src << "\ngot:\n" << text;
  if (at != std::string::npos) {
    EXPECT_NE(text.find(message, at), std::string::npos) << text;
    EXPECT_NE(text.find(std::string(size_t(col) - 1, ' ') + "^", at), std::string::npos) << "no caret under column " << col << ":\n" << text;
  }
}

}  // namespace

TEST(CConstructsErrors, BitwiseReductionsTakeIntegers) {
  expect_error("void main() { float f; int s = reduceXor(f); }", 1, 42, "reduceXor needs an integer, not float");
  expect_error("void main() { plural float f; f = scanAnd(f); }", 1, 43, "scanAnd needs an integer, not float");
}
