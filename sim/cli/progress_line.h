// A progress line on stderr for long runs: shown on a terminal once a run has taken two seconds,
// redrawn in place at most four times a second and erased at the end, so that a finished run's
// terminal looks as if it had never been there. Off a terminal it says nothing unless forced
// (--progress always), and then writes one line per update, which a log keeps.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <memory>
#include <ostream>
#include <string>

namespace mpsim::cli {

enum class ProgressMode { Auto, Always, Never };

// "auto", "always" or "never"; false for anything else.
bool parse_progress_mode(const std::string& text, ProgressMode* mode);

class ProgressLine {
 public:
  // Seconds on a monotonic clock; a test passes its own.
  using Clock = std::function<double()>;
  static constexpr double kDelaySeconds = 2.0;     // Auto: runs shorter than this stay quiet
  static constexpr double kIntervalSeconds = 0.25;  // at most four redraws a second

  // `terminal`: `out` is a terminal that takes "\r" and "erase to end of line".
  ProgressLine(ProgressMode mode, bool terminal, std::FILE* out, Clock clock = {});
  // For stderr, with `terminal` from isatty(2) and $TERM (a "dumb" terminal takes no escapes).
  static std::unique_ptr<ProgressLine> on_stderr(ProgressMode mode);
  ~ProgressLine();

  // Cheap to call often: reads the clock and composes the text only when a redraw is due.
  void update(const std::function<std::string()>& text);
  // Erases the line on a terminal (before other output, and at the end); else nothing.
  void clear();
  // The end: erased on a terminal; a forced line elsewhere ends with the final state.
  void finish(const std::string& final_text);
  // Seconds since this line was made.
  double elapsed() const;

  // A stream that erases the line before each write to `target`, for a program's console
  // output that shares the terminal with the line.
  std::ostream& guard(std::ostream& target);

 private:
  void draw(const std::string& text);

  bool shown_;      // this line may draw at all
  bool terminal_;
  bool always_;
  std::FILE* out_;
  Clock clock_;
  double start_, next_;
  size_t width_ = 80;   // the terminal's columns
  bool drawn_ = false;  // a line is on the terminal now
  std::unique_ptr<std::streambuf> guard_buf_;
  std::unique_ptr<std::ostream> guard_stream_;
};

// "12.3M" for counts: a progress line's numbers at a glance.
std::string short_count(uint64_t n);
// "4.2 s", "3m05s", "1h02m".
std::string short_duration(double seconds);
// A running program's line, "4.2 s, phase VWS, 12.3M instructions, 123.5M cycles = 9.9 ms" (host
// time, then the machine's); "4.2 s, halted, ..." for an empty phase (the final line). One line
// of 80 columns with the command's name before it.
std::string run_progress_text(const std::string& phase, uint64_t cycles, double simulated_seconds, uint64_t instructions, double elapsed);

}  // namespace mpsim::cli
