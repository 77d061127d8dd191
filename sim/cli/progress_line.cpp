#include "sim/cli/progress_line.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <streambuf>

namespace mpsim::cli {

namespace {

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Forwards to `target`, erasing the progress line first. Unbuffered, so that every write passes
// here and lands on the terminal in the order it was made.
class ClearingBuf : public std::streambuf {
 public:
  ClearingBuf(ProgressLine& line, std::streambuf* target) : line_(line), target_(target) {}

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    line_.clear();
    return target_->sputc(traits_type::to_char_type(c));
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    line_.clear();
    return target_->sputn(s, n);
  }
  int sync() override { return target_->pubsync(); }

 private:
  ProgressLine& line_;
  std::streambuf* target_;
};

}  // namespace

bool parse_progress_mode(const std::string& text, ProgressMode* mode) {
  if (text == "auto") *mode = ProgressMode::Auto;
  else if (text == "always") *mode = ProgressMode::Always;
  else if (text == "never") *mode = ProgressMode::Never;
  else return false;
  return true;
}

ProgressLine::ProgressLine(ProgressMode mode, bool terminal, std::FILE* out, Clock clock)
    : shown_(mode == ProgressMode::Always || (mode == ProgressMode::Auto && terminal)),
      terminal_(terminal),
      always_(mode == ProgressMode::Always),
      out_(out),
      clock_(clock ? std::move(clock) : Clock(steady_seconds)) {
  start_ = clock_();
  next_ = always_ ? start_ : start_ + kDelaySeconds;
}

std::unique_ptr<ProgressLine> ProgressLine::on_stderr(ProgressMode mode) {
  const char* term = std::getenv("TERM");
  bool terminal = isatty(STDERR_FILENO) && !(term && std::strcmp(term, "dumb") == 0);
  auto line = std::make_unique<ProgressLine>(mode, terminal, stderr);
  winsize ws{};
  if (terminal && ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1) line->width_ = ws.ws_col;
  return line;
}

ProgressLine::~ProgressLine() { clear(); }

double ProgressLine::elapsed() const { return clock_() - start_; }

void ProgressLine::update(const std::function<std::string()>& text) {
  if (!shown_) return;
  double now = clock_();
  if (now < next_) return;
  next_ = now + kIntervalSeconds;
  draw(text());
}

void ProgressLine::draw(const std::string& text) {
  if (terminal_) {
    // One column short of the width: a full line would wrap, and "\r" would then redraw only
    // its second half.
    std::string shown = text.size() >= width_ ? text.substr(0, width_ - 1) : text;
    std::fprintf(out_, "\r%s\033[K", shown.c_str());
    drawn_ = true;
  } else {
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
}

void ProgressLine::clear() {
  if (!drawn_) return;
  std::fputs("\r\033[K", out_);
  std::fflush(out_);
  drawn_ = false;
}

void ProgressLine::finish(const std::string& final_text) {
  if (!shown_) return;
  if (terminal_) clear();
  else if (always_) draw(final_text);
  shown_ = false;
}

std::ostream& ProgressLine::guard(std::ostream& target) {
  guard_buf_ = std::make_unique<ClearingBuf>(*this, target.rdbuf());
  guard_stream_ = std::make_unique<std::ostream>(guard_buf_.get());
  return *guard_stream_;
}

std::string short_count(uint64_t n) {
  char b[32];
  // The bounds are where the rounding would show 1000.0 of a unit: that is the next unit's 1.0.
  if (n < 1000) std::snprintf(b, sizeof b, "%llu", (unsigned long long)n);
  else if (n < 999950) std::snprintf(b, sizeof b, "%.1fk", n / 1e3);
  else if (n < 999950000) std::snprintf(b, sizeof b, "%.1fM", n / 1e6);
  else std::snprintf(b, sizeof b, "%.2fG", n / 1e9);
  return b;
}

std::string short_duration(double s) {
  char b[48];
  if (s < 60) std::snprintf(b, sizeof b, "%.1f s", s);
  else if (s < 3600) std::snprintf(b, sizeof b, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(b, sizeof b, "%dh%02dm", int(s) / 3600, int(s) % 3600 / 60);
  return b;
}

std::string run_progress_text(const std::string& phase, uint64_t cycles, double sim, uint64_t instructions, double elapsed) {
  char t[32];
  if (sim < 1e-3) std::snprintf(t, sizeof t, "%.1f us", sim * 1e6);
  else if (sim < 1) std::snprintf(t, sizeof t, "%.1f ms", sim * 1e3);
  else std::snprintf(t, sizeof t, "%.2f s", sim);
  // A phase name is the program's own text: a long one must not push the counts off the line.
  std::string p = phase.size() > 16 ? phase.substr(0, 15) + "~" : phase;
  // Elapsed first, the rest by what changes least: a narrow terminal cuts the end.
  return short_duration(elapsed) + ", " + (phase.empty() ? "halted" : "phase " + p) + ", " + short_count(instructions) +
         " instructions, " + short_count(cycles) + " cycles = " + t;
}

}  // namespace mpsim::cli
