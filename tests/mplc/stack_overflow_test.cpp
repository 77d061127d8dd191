// Programs that nest too deep for the machine's stacks: recursion past the ACU's call stack,
// plural control past the PE enable stack. The machine raises the error; the message names the
// MPL line where the stack ran out, at every optimisation level, and the run ends there.
#include <sstream>

#include "tests/mplc/mplc_harness.h"

using namespace mpsim;
using namespace mpsim::test;

namespace {

// The line number of a fault "test.mpl:LINE:COL: error: ...", or 0.
uint32_t fault_line(const std::string& fault) {
  const std::string head = "test.mpl:";
  if (fault.compare(0, head.size(), head) != 0) return 0;
  return uint32_t(std::strtoul(fault.c_str() + head.size(), nullptr, 10));
}

}  // namespace

TEST(StackOverflow, SingularRecursionOverflowsTheCallStackAtItsCall) {
  const std::string src =
      "int down(int n) {\n"
      "  if (n < 0) return 0;\n"
      "  return down(n + 1) + 1;\n"
      "}\n"
      "void main() { printf(\"%d\\n\", down(0)); }\n";
  for (int level : {0, 1, 2}) {
    MplRun r = run_mpl(src, level);
    EXPECT_EQ(r.fault.rfind("test.mpl:3:", 0), 0u) << "-O" << level << ": " << r.fault;
    EXPECT_NE(r.fault.find("error: call stack overflow: calls nest deeper than acu.call_stack_depth = 1024"), std::string::npos) << r.fault;
    EXPECT_EQ(r.console, "");
  }
}

TEST(StackOverflow, PluralRecursionOverflowsTheEnableStack) {
  // A plural return pushes an enable level per call: 64 of them fill the MP-1's stack.
  const std::string src =
      "plural int pdown(plural int n) {\n"
      "  if (n > 0) return pdown(n - 1);\n"
      "  return n;\n"
      "}\n"
      "void main() { plural int r = pdown(iproc + 100); }\n";
  for (int level : {0, 1, 2}) {
    MplRun r = run_mpl(src, level);
    uint32_t line = fault_line(r.fault);
    EXPECT_TRUE(line == 1 || line == 2) << "-O" << level << ": " << r.fault;
    EXPECT_NE(r.fault.find("error: enable stack overflow: plural control flow nests deeper than pe.enable_stack_depth = 64"), std::string::npos)
        << r.fault;
  }
}

TEST(StackOverflow, DeeplyNestedPluralIfsOverflowTheEnableStackAtAnIf) {
  constexpr int kDepth = 70;  // beyond the 64 levels of the MP-1's enable stack
  std::ostringstream src;
  src << "plural int hits;\nvoid main() {\n";
  for (int k = 0; k < kDepth; ++k) src << "  if (iproc > " << k << ") {\n";
  src << "  hits = hits + 1;\n";
  for (int k = 0; k < kDepth; ++k) src << "  }\n";
  src << "}\n";
  SourceFile file("test.mpl", src.str());
  for (int level : {0, 1, 2}) {
    MplRun r = run_mpl(src.str(), level);
    uint32_t line = fault_line(r.fault);
    ASSERT_GT(line, 0u) << "-O" << level << ": " << r.fault;
    EXPECT_NE(std::string(file.line(line)).find("if (iproc > "), std::string::npos) << "line " << line << " is not an if: " << r.fault;
    EXPECT_NE(r.fault.find("error: enable stack overflow"), std::string::npos) << r.fault;
  }
}
