// The three lessons of programs/examples/README.md ("Lessons"): each lesson's table gives, per
// source line, what the profiler measures on a 16K-PE MP-1 (-O1, --fidelity cycle). This test
// measures them again and requires every row of the README's tables to be what the run gives,
// so the text stays true when the model changes; and it checks the answers the text draws.
#include <fstream>
#include <sstream>

#include "sim/stats/profile.h"
#include "tests/mplc/mplc_harness.h"

using namespace mpsim;
using namespace mpsim::test;

namespace {

const std::string kDir = std::string(MPSIM_SOURCE_DIR) + "/programs/examples/";

struct Lesson : ProfiledRun {
  std::string src;
  std::vector<LineProfile> lines;

  // The line of the source holding `text` (1-based), which must be unique.
  uint32_t line_of(const std::string& text) const {
    size_t at = src.find(text);
    EXPECT_NE(at, std::string::npos) << text;
    EXPECT_EQ(src.find(text, at + 1), std::string::npos) << text << " is not unique";
    return uint32_t(std::count(src.begin(), src.begin() + std::ptrdiff_t(at), '\n') + 1);
  }
  const LineProfile* line(const std::string& text) const {
    uint32_t n = line_of(text);
    for (const LineProfile& l : lines)
      if (l.line == n) return &l;
    return nullptr;
  }
  // "| line N | executions | cycles |", the start of the README's row for that line.
  std::string row(const std::string& text) const {
    const LineProfile* l = line(text);
    return "| line " + std::to_string(line_of(text)) + " | " + std::to_string(l ? l->executions : 0) + " | " +
           std::to_string(l ? l->cycles : 0) + " |";
  }
};

Lesson run_lesson(const std::string& name, const std::string& machine = "mp1-16k") {
  Lesson s;
  s.src = read_text(kDir + name + ".mpl");
  static_cast<ProfiledRun&>(s) = run_profiled(s.src, 1, machine);
  s.lines = profile_by_line(s.dpu->prog, s.profile);
  return s;
}

const std::string& readme() {
  static const std::string text = read_text(kDir + "README.md");
  return text;
}

void expect_in_readme(const std::string& row) { EXPECT_NE(readme().find(row), std::string::npos) << "README.md lacks the row: " << row; }

}  // namespace

TEST(Lessons, RouterPermutationsCostTheirRounds) {
  Lesson s = run_lesson("lesson_router");
  EXPECT_NE(s.dpu->console.str().find(", 0 PEs got a wrong word"), std::string::npos) << s.dpu->console.str();
  const auto& ops = s.dpu->stats.router_ops;
  ASSERT_EQ(ops.size(), 3u);
  const char* lines[] = {"router[iproc].inbox = iproc;", "router[down].inbox = iproc;", "router[mirror].inbox = iproc;"};
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(ops[k].lower_bound, 16u);  // a cluster's 16 PEs through one port
    expect_in_readme(s.row(lines[k]) + " " + std::to_string(ops[k].rounds) + " |");
  }
  // The answer the text draws: the identity and the shift meet the bound, the transpose 8 times it.
  EXPECT_EQ(ops[0].rounds, 16u);
  EXPECT_EQ(ops[1].rounds, 16u);
  EXPECT_EQ(ops[2].rounds, 128u);
  EXPECT_GT(s.line(lines[2])->cycles, 7 * s.line(lines[0])->cycles);
}

TEST(Lessons, TheXnetBeatsTheRouterForNeighbours) {
  Lesson s = run_lesson("lesson_neighbours");
  EXPECT_NE(s.dpu->console.str().find(": 0 PEs read a wrong word"), std::string::npos) << s.dpu->console.str();
  const char* xnet = "plural int by_xnet = xnetE[1].word;";
  const char* router = "plural int by_router = router[east].word;";
  const char* xnet8 = "plural int by_xnet8 = xnetE[8].word;";
  for (const char* l : {xnet, router, xnet8}) expect_in_readme(s.row(l));
  EXPECT_GT(s.line(router)->cycles, 5 * s.line(xnet)->cycles);
  EXPECT_LT(s.line(xnet8)->cycles, s.line(router)->cycles);
  // On the MP-2 the X-net is the MP-1's; the router too, but a fetch reads the word from the
  // target PE's memory, which the MP-2 reaches faster.
  Lesson mp2 = run_lesson("lesson_neighbours", "mp2-16k");
  EXPECT_LT(mp2.dpu->stats.totals().router.cycles, s.dpu->stats.totals().router.cycles);
  EXPECT_GT(mp2.dpu->stats.totals().router.cycles, s.dpu->stats.totals().router.cycles * 9 / 10);
  EXPECT_EQ(mp2.dpu->stats.totals().xnet.cycles, s.dpu->stats.totals().xnet.cycles);
}

TEST(Lessons, APluralIfRunsBothArms) {
  Lesson s = run_lesson("lesson_plural_if");
  EXPECT_NE(s.dpu->console.str().find("1 PE took the first arm"), std::string::npos) << s.dpu->console.str();
  const char* arm1 = "x = x * 0.5f + 1.0f / (x + 1.0f);\n  } else {\n    for";
  const char* arm2 = "x = x * 0.25f + 2.0f / (x + 2.0f);";
  const char* singular_taken = "x = x + 1.0f;";
  // The first arm's loop line (the text after it tells it from the singular if's copy).
  const LineProfile* a1 = s.line(arm1);
  const LineProfile* a2 = s.line(arm2);
  ASSERT_TRUE(a1 && a2);
  expect_in_readme(s.row(arm1));
  expect_in_readme(s.row(arm2));
  expect_in_readme(s.row(singular_taken));
  // Both arms ran, 8 trips each, and their arithmetic cost the same for 1 PE as for 16,383;
  // only the cluster memory, which serves its enabled PEs one by one, costs less for fewer.
  EXPECT_EQ(a1->executions, 9u);
  EXPECT_EQ(a2->executions, 9u);
  EXPECT_EQ(a1->area_cycles[size_t(Area::PeAlu)], a2->area_cycles[size_t(Area::PeAlu)]);
  EXPECT_LT(a1->area_cycles[size_t(Area::PeMemory)], a2->area_cycles[size_t(Area::PeMemory)]);
  expect_in_readme("PE ALU " + std::to_string(a1->area_cycles[size_t(Area::PeAlu)]) + " cycles in each");
  // The singular if's arm not taken never ran.
  size_t third = s.src.rfind("for (k = 0; k < 8; k++) x = x * 0.5f");
  uint32_t not_taken = uint32_t(std::count(s.src.begin(), s.src.begin() + std::ptrdiff_t(third), '\n') + 1);
  for (const LineProfile& l : s.lines) EXPECT_NE(l.line, not_taken) << "the singular arm not taken ran";
}
