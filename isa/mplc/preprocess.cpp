#include "isa/mplc/preprocess.h"

#include <sys/stat.h>

#include <boost/filesystem.hpp>
#include <boost/wave.hpp>
#include <boost/wave/cpplexer/cpp_lex_iterator.hpp>
#include <boost/wave/cpplexer/cpp_lex_token.hpp>

#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#ifndef MPSIM_MPL_INCLUDE_DIR
#define MPSIM_MPL_INCLUDE_DIR "isa/mplc/include"
#endif

namespace mpsim::mplc {

namespace {

namespace wave = boost::wave;

// Includes past this size are not sources (as SourceFile::read): no include can exhaust memory.
constexpr uint64_t kMaxIncludeBytes = uint64_t{64} << 20;
// Messages past this many stop the preprocessor (as the parser's limit).
constexpr size_t kMaxMessages = 20;
// __DATE__ and __TIME__ are fixed, so that compiling the same source twice gives the same
// program (runs are reproducible bit for bit); the values are C's format at the epoch.
constexpr const char* kFixedDate = "\"Jan  1 1970\"";
constexpr const char* kFixedTime = "\"00:00:00\"";

// What the preprocessor has read: the files, where each was included, and the file it is in.
struct Files {
  LineOrigins origins;
  std::map<std::string, uint32_t> index_of;  // by the name Wave gives positions
  std::vector<uint32_t> stack;               // the files being read, innermost last
  uint32_t directive_line = 0;               // of the last directive in the current file
  std::string refused;                       // why the last include was not read, when it was not

  uint32_t file(const std::string& wave_name, const std::string& shown) {
    auto it = index_of.find(wave_name);
    if (it != index_of.end()) return it->second;
    uint32_t i = uint32_t(origins.files.size());
    origins.files.push_back(shown);
    origins.included_from.push_back({});
    index_of.emplace(wave_name, i);
    return i;
  }
  // The shown name of a file Wave names in a position (a macro body's file, maybe not opened).
  uint32_t known(const std::string& wave_name) { return file(wave_name, wave_name); }
};

// A file as messages name it: relative to the working directory when it lies below it, as the
// main file is usually given, else its full path.
std::string shown_name(const std::string& path) {
  namespace fs = boost::filesystem;
  boost::system::error_code ec;
  fs::path rel = fs::relative(fs::path(path), fs::current_path(ec), ec);
  if (ec || rel.empty() || *rel.begin() == "..") return path;
  return rel.string();
}

class Hooks : public wave::context_policies::default_preprocessing_hooks {
 public:
  explicit Hooks(Files* files) : files_(files) {}

  template <typename ContextT, typename TokenT>
  bool found_directive(ContextT const&, TokenT const& directive) {
    files_->directive_line = uint32_t(directive.get_position().get_line());
    return false;
  }

  template <typename ContextT>
  bool locate_include_file(ContextT& ctx, std::string& file_path, bool is_system, char const* current_name,
                           std::string& dir_path, std::string& native_name) {
    files_->refused.clear();
    if (!ctx.find_include_file(file_path, dir_path, is_system, current_name)) return false;
    struct stat st {};
    if (::stat(file_path.c_str(), &st) != 0) return false;
    if (!S_ISREG(st.st_mode)) {
      files_->refused = file_path + " is not a regular file";
      return false;
    }
    if (uint64_t(st.st_size) > kMaxIncludeBytes) {
      files_->refused = file_path + " is " + std::to_string(uint64_t(st.st_size)) + " bytes, more than any source (64 MB)";
      return false;
    }
    native_name = file_path;
    return true;
  }

  template <typename ContextT>
  void opened_include_file(ContextT const&, std::string const&, std::string const& absname, bool) {
    uint32_t parent = files_->stack.empty() ? 0 : files_->stack.back();
    uint32_t f = files_->file(absname, shown_name(absname));
    if (f != 0) files_->origins.included_from[f] = {int32_t(parent), files_->directive_line};  // the main file has no includer
    files_->stack.push_back(f);
  }

  template <typename ContextT>
  void returning_from_include_file(ContextT const&) {
    if (files_->stack.size() > 1) files_->stack.pop_back();
  }

  // Left unexpanded here and replaced by fixed text in the output (kFixedDate).
  template <typename ContextT, typename TokenT, typename ContainerT>
  bool expanding_object_like_macro(ContextT const&, TokenT const& macro, ContainerT const&, TokenT const&) {
    const auto& name = macro.get_value();
    return name == "__DATE__" || name == "__TIME__";
  }

 private:
  Files* files_;
};

using Token = wave::cpplexer::lex_token<>;
using LexIterator = wave::cpplexer::lex_iterator<Token>;
using Context = wave::context<std::string::const_iterator, LexIterator, wave::iteration_context_policies::load_file_to_string, Hooks>;

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// The output, one line per original line: tokens of the text being read keep their line and
// column; tokens a macro produced go where its call was.
class Output {
 public:
  explicit Output(Files* files) : files_(files) {}

  void token(uint32_t file, uint32_t line, uint32_t col, const std::string& text, bool space, bool from_text) {
    if (from_text && (!open_ || file != line_file_ || line > line_no_)) start_line(file, line);
    if (!open_) start_line(file, line);
    if (space) {
      if (!from_text && !current_.empty() && current_.back() != ' ') current_ += ' ';
      return;
    }
    // Tokens of the text keep their columns, and tokens that touched still touch: the lexer
    // then reads what was written (so "0x" stays one bad literal, not "0" and "x").
    if (from_text && current_.size() + 1 < col) current_.append(col - 1 - current_.size(), ' ');
    else if (!(from_text && current_.size() + 1 == col) && !current_.empty() && current_.back() != ' ' &&
             needs_space(current_.back(), text))
      current_ += ' ';
    current_ += text;
  }

  std::string finish(LineOrigins* origins) {
    if (open_) end_line();
    *origins = files_->origins;
    origins->lines = lines_;
    return text_;
  }

 private:
  // Two tokens that would read as one without a space between them.
  static bool needs_space(char last, const std::string& next) {
    if (next.empty()) return false;
    if (is_word_char(last) && is_word_char(next[0])) return true;
    static const std::string glue = "+-*/%&|^<>=!.#:";
    return glue.find(last) != std::string::npos && glue.find(next[0]) != std::string::npos;
  }
  void start_line(uint32_t file, uint32_t line) {
    if (open_) end_line();
    open_ = true;
    line_file_ = file;
    line_no_ = line;
  }
  void end_line() {
    text_ += current_;
    text_ += '\n';
    lines_.push_back({line_file_, line_no_});
    current_.clear();
    open_ = false;
  }

  Files* files_;
  std::string text_, current_;
  std::vector<LineOrigins::Origin> lines_;
  bool open_ = false;
  uint32_t line_file_ = 0, line_no_ = 0;
};

// Wave's descriptions begin with their severity, which the message prints itself.
std::string without_severity(std::string msg) {
  for (const char* p : {"fatal error: ", "error: ", "warning: ", "remark: "})
    if (msg.rfind(p, 0) == 0) return msg.substr(std::strlen(p));
  return msg;
}

// ": the text" of "encountered #error directive or #pragma wave stop(): the text".
std::string after_colon(const std::string& msg) {
  size_t at = msg.find("): ");
  return at == std::string::npos ? "" : ": " + msg.substr(at + 3);
}

// Where the last '/*' that no '*/' closes begins (outside strings, characters and // comments).
void unclosed_comment_start(const std::string& text, uint32_t* line, uint32_t* col) {
  uint32_t l = 1, c = 1, open_line = 0, open_col = 0;
  bool in_comment = false, in_line_comment = false;
  char quote = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    char ch = text[i], next = i + 1 < text.size() ? text[i + 1] : '\0';
    if (in_comment) {
      if (ch == '*' && next == '/') { in_comment = false; ++i; ++c; }
    } else if (in_line_comment) {
      if (ch == '\n') in_line_comment = false;
    } else if (quote) {
      if (ch == '\\') { ++i; ++c; } else if (ch == quote || ch == '\n') quote = 0;
    } else if (ch == '/' && next == '*') {
      in_comment = true; open_line = l; open_col = c; ++i; ++c;
    } else if (ch == '/' && next == '/') {
      in_line_comment = true;
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    }
    if (text[i] == '\n') { ++l; c = 1; } else { ++c; }
  }
  if (in_comment) { *line = open_line; *col = open_col; }
}

std::string line_of_file(const std::string& path, uint32_t line) {
  std::ifstream in(path);
  std::string s;
  for (uint32_t n = 1; n <= line && std::getline(in, s); ++n)
    if (n == line) return s;
  return "";
}

}  // namespace

std::string system_include_dir() { return MPSIM_MPL_INCLUDE_DIR; }

SourceFile preprocess(const SourceFile& src, const PreprocessOptions& opt, Diagnostics& diags) {
  Files files;
  // C wants a newline at the end; a file without one is read as if it had it.
  const std::string text = src.text().empty() || src.text().back() == '\n' ? src.text() : src.text() + "\n";
  Hooks hooks(&files);
  Context ctx(text.begin(), text.end(), src.path().c_str(), hooks);
  ctx.set_language(wave::language_support(wave::support_c99 | wave::support_option_long_long |
                                          wave::support_option_variadics | wave::support_option_emit_pragma_directives));
  // The main file: Wave names positions in it by its complete path.
  const std::string main_name = ctx.get_main_pos().get_file().c_str();
  files.file(main_name, src.path());
  // Positions name the main file by its complete path; any spelling of it is the main file.
  for (const std::string& name : {src.path(), boost::filesystem::absolute(src.path()).string(),
                                  boost::filesystem::absolute(src.path()).lexically_normal().string(),
                                  boost::filesystem::weakly_canonical(boost::filesystem::absolute(src.path())).string()})
    files.index_of.emplace(name, 0);
  files.stack.push_back(0);

  auto report = [&](Diagnostic::Severity sev, const std::string& wave_file, uint32_t line, uint32_t col, const std::string& msg) {
    uint32_t f = files.known(wave_file);
    Diagnostic d;
    d.severity = sev;
    d.path = files.origins.files[f];
    d.line = line;
    d.col = col;
    d.message = msg;
    d.source_line = f == 0 ? std::string(src.line(line)) : line_of_file(wave_file, line);
    d.context = files.origins.include_chain(f);
    diags.add(std::move(d));
  };

  size_t messages = 0;
  Output out(&files);
  try {
    ctx.add_macro_definition(std::string("_MPL=1"), true);
    ctx.add_macro_definition(std::string("__STDMPL__=1"), true);
    ctx.add_macro_definition(std::string("__MPSIM__=1"), true);
    for (const std::string& dir : opt.include_dirs) {
      ctx.add_include_path(dir.c_str());
      ctx.add_sysinclude_path(dir.c_str());
    }
    ctx.add_sysinclude_path(system_include_dir().c_str());
    for (const std::string& d : opt.defines) ctx.add_macro_definition(d.find('=') == std::string::npos ? d + "=1" : d);
    for (const std::string& u : opt.undefines) ctx.remove_macro_definition(u);
  } catch (const wave::cpp_exception& e) {
    diags.error(src.path(), std::string("a -D or -U option: ") + e.description());
    return SourceFile(src.path(), "");
  }

  auto it = ctx.begin();
  const auto end = ctx.end();
  // After an error Wave goes on from the token it was leaving, which was already written.
  bool resumed = false;
  Token last;
  while (messages < kMaxMessages) {
    try {
      if (it == end) break;
      const Token& tok = *it;
      if (resumed) {
        resumed = false;
        if (tok == last && tok.get_position() == last.get_position()) {
          ++it;
          continue;
        }
      }
      last = tok;
      const wave::token_id id = wave::token_id(tok);
      if (id == wave::T_EOF || id == wave::T_EOI) break;
      const auto& pos = tok.get_position();
      const uint32_t file = files.known(pos.get_file().c_str());
      const bool from_text = file == files.stack.back();
      const bool newline = id == wave::T_NEWLINE || id == wave::T_CPPCOMMENT;
      const bool space = newline || id == wave::T_SPACE || id == wave::T_SPACE2 || id == wave::T_CONTLINE || id == wave::T_CCOMMENT;
      std::string value = tok.get_value().c_str();
      if (id == wave::T_IDENTIFIER && value == "__DATE__") value = kFixedDate;
      if (id == wave::T_IDENTIFIER && value == "__TIME__") value = kFixedTime;
      if (!newline) out.token(file, uint32_t(pos.get_line()), uint32_t(pos.get_column()), value, space, from_text);
      ++it;
    } catch (const wave::cpp_exception& e) {
      const bool warning = e.get_severity() == wave::util::severity_warning || e.get_severity() == wave::util::severity_remark;
      std::string msg = without_severity(e.description());
      if (e.get_errorcode() == wave::preprocess_exception::error_directive) msg = "#error" + after_colon(msg);
      if (!files.refused.empty()) msg += " (" + files.refused + ")";
      files.refused.clear();
      report(warning ? Diagnostic::Warning : Diagnostic::Error, e.file_name(), uint32_t(e.line_no()), uint32_t(e.column_no()), msg);
      if (!warning) ++messages;
      if (!wave::is_recoverable(e)) break;
      resumed = true;
    } catch (const wave::cpplexer::lexing_exception& e) {
      // Wave's lexer meets what the compiler's own lexer explains better (an unterminated
      // comment, a stray character); its message is kept, at the place where the trouble began.
      std::string msg = without_severity(e.description());
      uint32_t line = uint32_t(e.line_no()), col = uint32_t(e.column_no());
      if (msg.find("Unterminated 'C' style comment") != std::string::npos) {
        msg = "unterminated comment: '/*' without '*/'";
        if (files.stack.back() == 0) unclosed_comment_start(src.text(), &line, &col);
        report(Diagnostic::Error, e.file_name(), line, col, msg);
        ++messages;
        break;  // the rest of the file is inside the comment
      }
      msg = "the preprocessor cannot read this: " + msg;
      report(Diagnostic::Error, e.file_name(), line, col, msg);
      ++messages;
      if (!wave::cpplexer::is_recoverable(e)) break;
      resumed = true;
    }
  }
  LineOrigins origins;
  std::string result = out.finish(&origins);
  SourceFile pre(src.path(), std::move(result));
  pre.set_origins(std::move(origins));
  return pre;
}

}  // namespace mpsim::mplc
