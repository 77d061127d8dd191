// Error messages for everything a user writes (assembly, MPL, model files): the clang-style
// `file:line:col: error: message`, then the source line and a caret under the column.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mpsim {

// Where a line of a preprocessed text came from: a file (an index into the map's files) and a
// line there, and the file's own place in the include chain.
struct LineOrigins {
  struct Origin {
    uint32_t file = 0, line = 0;
  };
  struct Inclusion {
    int32_t parent = -1;  // the including file, -1 for the main file
    uint32_t line = 0;    // the #include's line in the parent
  };
  std::vector<std::string> files;      // [0]: the main file
  std::vector<Inclusion> included_from;  // per file
  std::vector<Origin> lines;           // per line of the text, from line 1

  // "In file included from a.m:3:\n" lines for a file, innermost first (none for the main file).
  std::string include_chain(uint32_t file) const;
};

class SourceFile {
 public:
  SourceFile(std::string path, std::string text);
  static SourceFile read(const std::string& path);  // throws UserError when unreadable

  const std::string& path() const { return path_; }
  const std::string& text() const { return text_; }
  size_t line_count() const { return line_starts_.size(); }
  std::string_view line(uint32_t line) const;  // 1-based, without the newline

  // A preprocessed text names the files and lines its lines came from; messages and .loc
  // directives use those. Without a map a line is its own origin.
  void set_origins(LineOrigins origins) { origins_ = std::move(origins); }
  bool has_origins() const { return !origins_.lines.empty(); }
  const LineOrigins& origins() const { return origins_; }
  const std::string& origin_path(uint32_t line) const;
  uint32_t origin_line(uint32_t line) const;
  // "In file included from a.m:3:\n" lines, innermost first, for a line of an included file.
  std::string include_context(uint32_t line) const;

 private:
  std::string path_, text_;
  std::vector<size_t> line_starts_;
  LineOrigins origins_;
};

struct Diagnostic {
  enum Severity { Error, Warning, Note } severity = Error;
  std::string path;
  uint32_t line = 0, col = 0;  // 1-based; 0 when not tied to a position
  std::string message;
  std::string source_line;     // the text of the line, when known
  std::string context;         // printed before the message: the include chain, when any

  std::string format() const;  // with the source line and a caret
};

class Diagnostics {
 public:
  void error(const SourceFile& f, uint32_t line, uint32_t col, std::string msg);
  void warning(const SourceFile& f, uint32_t line, uint32_t col, std::string msg);
  void error(std::string path, std::string msg);  // no position (e.g. a missing file)
  void add(Diagnostic d) { all_.push_back(std::move(d)); if (all_.back().severity == Diagnostic::Error) ++errors_; }

  bool has_errors() const { return errors_ > 0; }
  size_t error_count() const { return errors_; }
  const std::vector<Diagnostic>& all() const { return all_; }
  std::string format() const;  // every diagnostic, one after another

 private:
  std::vector<Diagnostic> all_;
  size_t errors_ = 0;
};

// An error in what the user gave us (a program, a model, a volume, an option). The message is
// complete and formatted; the tools print it and exit non-zero.
class UserError : public std::runtime_error {
 public:
  explicit UserError(const std::string& msg) : std::runtime_error(msg) {}
};

}  // namespace mpsim
