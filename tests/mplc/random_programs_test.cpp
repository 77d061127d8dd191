// Random well-formed programs (plural and singular variables, nested plural control with
// break and continue, calls, communication, reductions) must give the same output at every
// optimisation level and on a register-starved target: a differential test of the register
// allocator, spilling, folding and the enable-stack code. Every loop is bounded, every
// divisor positive, so every program halts without a fault.
#include <cstdlib>
#include <random>
#include <sstream>

#include "tests/mplc/mplc_harness.h"

using namespace mpsim;
using namespace mpsim::test;

namespace {

class Generator {
 public:
  explicit Generator(uint32_t seed) : rng_(seed) {}

  std::string program() {
    std::ostringstream o;
    o << "plural int table[8];\n"
         "plural int mix(plural int a, int b) { if (a > b) return a - b; return a * 3 + b; }\n"
         "int smix(int a, int b) { return (a ^ b) + (a & 7); }\n"
         "plural int walk(plural int a) {\n"
         "  plural int i = 0;\n"
         "  while (i < (a & 7)) { i++; if (a & i & 2) return i * 10; if (i == 3) continue; a += 1; }\n"
         "  return -1;\n"
         "}\n"
         "void main() {\n"
         "  plural int p0 = iproc, p1 = iproc * 3 - 700, p2 = iproc % 17, p3 = 5;\n"
         "  int s0 = 7, s1 = -3, s2 = 100, s3 = 0;\n"
         "  plural double d0 = iproc * 0.5;\n"
         "  plural unsigned char c0 = iproc;\n"
         "  int k1, k2, k3;\n"        // one loop counter per nesting depth: no loop resets another's
         "  plural int w1, w2, w3;\n"
         "  for (k1 = 0; k1 < 8; k1++) table[k1] = iproc + k1;\n";
    depth_ = 0;
    for (int i = 0; i < 6; ++i) o << stmt(1, false);
    o << "  printf(\"%d %d %d %d | %d %d %d %d | %g %d\\n\", reduceAdd(p0), reduceAdd(p1), reduceAdd(p2), reduceAdd(p3),"
         " s0, s1, s2, s3, reduceAdd(d0), reduceAdd(table[iproc % 8]) + reduceAdd(c0));\n}\n";
    return o.str();
  }

 private:
  int pick(int n) { return int(rng_() % uint32_t(n)); }
  std::string pvar() { return "p" + std::to_string(pick(4)); }
  std::string svar() { return "s" + std::to_string(pick(4)); }
  std::string constant() { return std::to_string(pick(41) - 20); }

  std::string sexpr(int d) {
    if (d <= 0 || pick(3) == 0) return pick(2) ? svar() : constant();
    switch (pick(7)) {
      case 0: return "(" + sexpr(d - 1) + " + " + sexpr(d - 1) + ")";
      case 1: return "(" + sexpr(d - 1) + " * " + sexpr(d - 1) + ")";
      case 2: return "(" + sexpr(d - 1) + " - " + sexpr(d - 1) + ")";
      case 3: return "(" + sexpr(d - 1) + " / ((" + sexpr(d - 1) + " & 7) + 1))";
      case 4: return "(" + sexpr(d - 1) + " < " + sexpr(d - 1) + " ? " + sexpr(d - 1) + " : " + sexpr(d - 1) + ")";
      case 5: return "smix(" + sexpr(d - 1) + ", " + sexpr(d - 1) + ")";
      default: return "reduceMax(" + pexpr(d - 1) + " & 255)";
    }
  }

  std::string pexpr(int d) {
    if (d <= 0 || pick(3) == 0) {
      switch (pick(4)) {
        case 0: return pvar();
        case 1: return constant();
        case 2: return svar();
        default: return "iproc";
      }
    }
    switch (pick(14)) {
      case 12: return "walk(" + pexpr(d - 1) + ")";
      case 13: return "(c0 + " + pexpr(d - 1) + ")";
      case 0: return "(" + pexpr(d - 1) + " + " + pexpr(d - 1) + ")";
      case 1: return "(" + pexpr(d - 1) + " - " + pexpr(d - 1) + ")";
      case 2: return "(" + pexpr(d - 1) + " * " + pexpr(d - 1) + ")";
      case 3: return "(" + pexpr(d - 1) + " ^ " + pexpr(d - 1) + ")";
      case 4: return "(" + pexpr(d - 1) + " % ((" + pexpr(d - 1) + " & 15) + 1))";
      case 5: return "(" + pexpr(d - 1) + " > " + pexpr(d - 1) + ")";
      case 6: return "(" + pexpr(d - 1) + " ? " + pexpr(d - 1) + " : " + pexpr(d - 1) + ")";
      case 7: return "(" + pexpr(d - 1) + " && " + pexpr(d - 1) + ")";
      case 8: return "mix(" + pexpr(d - 1) + ", " + sexpr(d - 1) + ")";
      case 9: return "xnetE[1]." + pvar();
      case 10: return "table[" + pexpr(d - 1) + " & 7]";
      default: return "scanAdd(" + pexpr(d - 1) + " & 3)";
    }
  }

  std::string indent(int level) { return std::string(2 * level + 2, ' '); }

  std::string block(int level, bool in_plural_loop) {
    std::string s = "{\n";
    int n = 1 + pick(3);
    for (int i = 0; i < n; ++i) s += stmt(level + 1, in_plural_loop);
    return s + indent(level) + "}\n";
  }

  // One statement; `in_plural_loop`: break/continue may appear (under plural ifs too).
  std::string stmt(int level, bool in_plural_loop) {
    std::string in = indent(level);
    int choice = depth_ >= 3 ? pick(4) : pick(14);
    switch (choice) {
      case 10: return in + "xnet" + std::string(pick(2) ? "W" : "SE") + "[" + std::to_string(pick(3)) + "]." + pvar() + " = " + pexpr(2) + ";\n";
      case 11: return in + pvar() + (pick(2) ? " += " : " ^= ") + pexpr(2) + ";\n";
      case 12: return in + "c0 = " + pexpr(2) + ";\n";
      case 13: {
        std::string v = pvar();
        const char* forms[] = {"++", "--"};
        return in + (pick(2) ? forms[pick(2)] + v : v + forms[pick(2)]) + ";\n";
      }
      case 0: case 1: return in + pvar() + " = " + pexpr(3) + ";\n";
      case 2: return in + svar() + " = " + sexpr(2) + ";\n";
      case 3:
        if (in_plural_loop && pick(2)) return in + (pick(2) ? "break;\n" : "continue;\n");
        return in + "d0 = d0 * 0.5 + " + pvar() + ";\n";
      case 4: case 5: {
        ++depth_;
        std::string s = in + "if (" + pexpr(2) + ") " + block(level, in_plural_loop);
        if (pick(2)) s += in + "else " + block(level, in_plural_loop);
        --depth_;
        return s;
      }
      case 6: {
        // A plural loop bounded by its own counter, which the body never writes.
        ++depth_;
        std::string w = "w" + std::to_string(depth_);
        std::string s = in + w + " = 0;\n" + in + "while (" + w + " < ((" + pvar() + " & 3) + 1)) {\n" + indent(level + 1) + w + "++;\n";
        int n = 1 + pick(3);
        for (int i = 0; i < n; ++i) s += stmt(level + 1, true);
        --depth_;
        return s + in + "}\n";
      }
      case 7: {
        ++depth_;
        std::string k = "k" + std::to_string(depth_);
        std::string s = in + "for (" + k + " = 0; " + k + " < 3; " + k + "++) " + block(level, false);
        --depth_;
        return s;
      }
      case 8: {
        ++depth_;
        std::string s = in + "all " + block(level, false);
        --depth_;
        return s;
      }
      default: return in + "router[(iproc + " + std::to_string(pick(50)) + ") % nproc].table[" + pexpr(1) + " & 7] = " + pexpr(2) + ";\n";
    }
  }

  std::mt19937 rng_;
  int depth_ = 0;
};

// The test suite's share; MPLC_RANDOM_PROGRAMS=N runs more (a longer search).
constexpr uint32_t kPrograms = 40;
uint32_t programs() {
  const char* n = std::getenv("MPLC_RANDOM_PROGRAMS");
  return n ? uint32_t(std::strtoul(n, nullptr, 10)) : kPrograms;
}

}  // namespace

TEST(RandomPrograms, SameOutputAtEveryLevelAndOnAStarvedTarget) {
  for (uint32_t seed = 1; seed <= programs(); ++seed) {
    std::string src = Generator(seed).program();
    SCOPED_TRACE("seed " + std::to_string(seed) + ":\n" + src);
    MplRun r = run_levels(src);
    EXPECT_FALSE(r.console.empty());
    if (::testing::Test::HasFailure()) break;  // one failing program is enough to read
  }
}

// The generator indexes its arrays in range (`& 7`, `% nproc`): with --check-bounds on, the same
// programs run to the same output in the same cycles, at the level that checks by default and
// at the optimised one.
TEST(RandomPrograms, InRangeIndicesNeverTripTheBoundsCheck) {
  for (uint32_t seed = 1; seed <= programs(); ++seed) {
    std::string src = Generator(seed).program();
    SCOPED_TRACE("seed " + std::to_string(seed) + ":\n" + src);
    for (int level : {0, 2}) {
      MplRun plain = run_mpl(src, level);
      MplRun checked = run_mpl(src, level, "mp1-1k", nullptr, Fidelity::Analytic, /*check_bounds=*/true);
      EXPECT_EQ(checked.fault, "") << "-O" << level;
      EXPECT_EQ(checked.console, plain.console) << "-O" << level;
      EXPECT_EQ(checked.cycles, plain.cycles) << "-O" << level;
    }
    if (::testing::Test::HasFailure()) break;
  }
}
