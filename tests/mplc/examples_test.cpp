// The teaching programs: each one's output on a 1K-PE MP-1 against its golden file (simulated
// times masked: they belong to the cost model), the same at every optimisation level, and a
// clean run on the other machines. The golden outputs were checked against host computations
// of the same formulas when they were written; MPLC_UPDATE_GOLDEN=1 rewrites them.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/mplc/mplc_harness.h"

using namespace mpsim;
using namespace mpsim::test;

namespace {

std::string example_source(const std::string& name) { return read_text(std::string(MPSIM_SOURCE_DIR) + "/programs/examples/" + name + ".mpl"); }
std::string golden_path(const std::string& name) { return std::string(MPSIM_SOURCE_DIR) + "/tests/mplc/golden/" + name + ".out"; }

class Example : public ::testing::TestWithParam<const char*> {};

}  // namespace

TEST_P(Example, MatchesItsGoldenOutputAtEveryLevel) {
  std::string name = GetParam();
  std::string src = example_source(name);
  ASSERT_FALSE(src.empty()) << name;
  MplRun r = run_levels(src, "mp1-1k");
  std::string got = mask_times(r.console);
  if (std::getenv("MPLC_UPDATE_GOLDEN")) std::ofstream(golden_path(name)) << got;
  EXPECT_EQ(got, read_text(golden_path(name))) << name;
}

TEST_P(Example, RunsOnTheOtherMachines) {
  std::string name = GetParam();
  std::string src = example_source(name);
  for (const char* machine : {"mp1-2k", "mp2-4k"}) {
    MplRun r = run_mpl(src, 1, machine);
    EXPECT_EQ(r.fault, "") << name << " on " << machine;
    EXPECT_FALSE(r.console.empty()) << name << " on " << machine;
    EXPECT_EQ(r.console.find("WRONG"), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(Programs, Example, ::testing::ValuesIn(kExamples),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

TEST(Examples, EachBeginsWithWhatItTeachesAndWhatItCosts) {
  for (const char* name : kExamples) {
    std::string src = example_source(name);
    EXPECT_EQ(src.rfind("// " + std::string(name) + ":", 0), 0u) << name << " begins with a comment naming itself";
    EXPECT_NE(src.find("MP-2"), std::string::npos) << name << " says what the MP-1 against the MP-2 shows";
  }
}
