// The progress line's rules, on a clock the test moves: quiet for two seconds, then at most four
// redraws a second; erased at the end on a terminal; one line per update when forced elsewhere.
#include "sim/cli/progress_line.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

using namespace mpsim::cli;

namespace {

// A FILE* whose bytes the test reads back.
struct Captured {
  char* data = nullptr;
  size_t size = 0;
  std::FILE* f = open_memstream(&data, &size);
  ~Captured() {
    std::fclose(f);
    std::free(data);
  }
  std::string text() {
    std::fflush(f);
    return std::string(data, size);
  }
};

struct FakeClock {
  double now = 100;
  ProgressLine::Clock fn() {
    return [this] { return now; };
  }
};

}  // namespace

TEST(ProgressLine, OnATerminalWaitsTwoSecondsThenRedrawsInPlaceAtMostFourTimesASecond) {
  Captured out;
  FakeClock clock;
  ProgressLine line(ProgressMode::Auto, true, out.f, clock.fn());
  int composed = 0;
  auto text = [&] { ++composed; return std::string("step ") + std::to_string(composed); };
  line.update(text);
  clock.now += 1.9;
  line.update(text);
  EXPECT_EQ(out.text(), "");
  EXPECT_EQ(composed, 0) << "the text is composed only when it is drawn";
  clock.now += 0.1;
  line.update(text);
  EXPECT_EQ(out.text(), "\rstep 1\033[K");
  clock.now += 0.2;
  line.update(text);
  EXPECT_EQ(composed, 1) << "a redraw 0.2 s after the last is too soon";
  clock.now += 0.05;
  line.update(text);
  EXPECT_EQ(out.text(), "\rstep 1\033[K\rstep 2\033[K");
  line.finish("done");
  EXPECT_EQ(out.text(), "\rstep 1\033[K\rstep 2\033[K\r\033[K") << "erased at the end, the final text unshown";
}

TEST(ProgressLine, AShortRunOnATerminalLeavesNothing) {
  Captured out;
  FakeClock clock;
  ProgressLine line(ProgressMode::Auto, true, out.f, clock.fn());
  line.update([] { return std::string("x"); });
  clock.now += 1.0;
  line.finish("done");
  EXPECT_EQ(out.text(), "");
}

TEST(ProgressLine, AutoOffATerminalIsQuiet) {
  Captured out;
  FakeClock clock;
  ProgressLine line(ProgressMode::Auto, false, out.f, clock.fn());
  for (int i = 0; i < 10; ++i, clock.now += 1) line.update([] { return std::string("x"); });
  line.clear();
  line.finish("done");
  EXPECT_EQ(out.text(), "");
}

TEST(ProgressLine, NeverIsQuietEvenOnATerminal) {
  Captured out;
  FakeClock clock;
  ProgressLine line(ProgressMode::Never, true, out.f, clock.fn());
  for (int i = 0; i < 10; ++i, clock.now += 1) line.update([] { return std::string("x"); });
  line.finish("done");
  EXPECT_EQ(out.text(), "");
}

TEST(ProgressLine, AlwaysOffATerminalWritesLinesFromTheStartAndTheFinalState) {
  Captured out;
  FakeClock clock;
  ProgressLine line(ProgressMode::Always, false, out.f, clock.fn());
  line.update([] { return std::string("first"); });
  clock.now += 0.1;
  line.update([] { return std::string("too soon"); });
  clock.now += 0.2;
  line.update([] { return std::string("second"); });
  line.finish("done");
  EXPECT_EQ(out.text(), "first\nsecond\ndone\n") << "no escapes off a terminal";
}

TEST(ProgressLine, TheGuardErasesTheLineBeforeTheProgramWrites) {
  Captured out;
  FakeClock clock;
  std::ostringstream program_out;
  ProgressLine line(ProgressMode::Always, true, out.f, clock.fn());
  std::ostream& console = line.guard(program_out);
  line.update([] { return std::string("busy"); });
  console << "hello " << 42 << '\n';
  EXPECT_EQ(program_out.str(), "hello 42\n");
  EXPECT_EQ(out.text(), "\rbusy\033[K\r\033[K") << "erased once, before the first write";
  line.finish("done");
  EXPECT_EQ(out.text(), "\rbusy\033[K\r\033[K") << "nothing left to erase";
}

TEST(ProgressLine, ALongLineIsCutShortOfTheTerminalWidth) {
  Captured out;
  FakeClock clock;
  ProgressLine line(ProgressMode::Always, true, out.f, clock.fn());
  line.update([] { return std::string(200, 'x'); });
  EXPECT_EQ(out.text(), "\r" + std::string(79, 'x') + "\033[K");
}

TEST(ProgressLine, ModesAndNumbers) {
  ProgressMode m = ProgressMode::Never;
  EXPECT_TRUE(parse_progress_mode("always", &m));
  EXPECT_EQ(m, ProgressMode::Always);
  EXPECT_TRUE(parse_progress_mode("auto", &m));
  EXPECT_EQ(m, ProgressMode::Auto);
  EXPECT_FALSE(parse_progress_mode("sometimes", &m));
  EXPECT_EQ(short_count(999), "999");
  EXPECT_EQ(short_count(12345), "12.3k");
  EXPECT_EQ(short_count(123456789), "123.5M");
  EXPECT_EQ(short_count(999949), "999.9k");
  EXPECT_EQ(short_count(999999), "1.0M") << "not 1000.0k";
  EXPECT_EQ(short_count(999999999), "1.00G");
  EXPECT_EQ(short_count(4200000000ull), "4.20G");
  EXPECT_EQ(short_duration(4.24), "4.2 s");
  EXPECT_EQ(short_duration(185), "3m05s");
  EXPECT_EQ(short_duration(3720), "1h02m");
  EXPECT_EQ(run_progress_text("VWS", 123456789, 0.00987, 12345678, 4.24), "4.2 s, phase VWS, 12.3M instructions, 123.5M cycles = 9.9 ms");
  EXPECT_EQ(run_progress_text("", 500, 5e-5, 20, 0.5), "0.5 s, halted, 20 instructions, 500 cycles = 50.0 us");
  EXPECT_EQ(run_progress_text("a_very_long_phase_name", 1, 1e-7, 1, 0), "0.0 s, phase a_very_long_pha~, 1 instructions, 1 cycles = 0.1 us");
  EXPECT_LE(("mpsim render: " + run_progress_text("PPS", 999999999, 999.0, 999999999, 3599)).size(), 79u)
      << "the longest usual line fits 80 columns";
}
