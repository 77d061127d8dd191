#include "isa/mplc/lexer.h"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <unordered_map>

namespace mpsim::mplc {

namespace {

const std::unordered_map<std::string, T>& keywords() {
  static const std::unordered_map<std::string, T> k = {
      {"char", T::KwChar},       {"short", T::KwShort},       {"int", T::KwInt},
      {"long", T::KwLong},       {"unsigned", T::KwUnsigned}, {"signed", T::KwSigned},
      {"float", T::KwFloat},     {"double", T::KwDouble},     {"void", T::KwVoid},
      {"struct", T::KwStruct},   {"const", T::KwConst},       {"volatile", T::KwVolatile},
      {"register", T::KwRegister}, {"extern", T::KwExtern},   {"static", T::KwStatic},
      {"plural", T::KwPlural},   {"if", T::KwIf},             {"else", T::KwElse},
      {"while", T::KwWhile},     {"do", T::KwDo},             {"for", T::KwFor},
      {"break", T::KwBreak},     {"continue", T::KwContinue}, {"return", T::KwReturn},
      {"all", T::KwAll},         {"sizeof", T::KwSizeof},
      {"switch", T::KwSwitch},   {"case", T::KwCase},         {"default", T::KwDefault},
      {"goto", T::KwGoto},       {"typedef", T::KwTypedef},   {"enum", T::KwEnum},
      {"union", T::KwUnion},     {"visible", T::KwVisible},   {"singular", T::KwSingular},
  };
  return k;
}

struct Punct {
  const char* text;
  T kind;
};
// Longest first, so that "<<=" wins over "<<" and "<".
const Punct kPuncts[] = {
    {"<<=", T::ShlEq}, {">>=", T::ShrEq}, {"+=", T::PlusEq}, {"-=", T::MinusEq}, {"*=", T::StarEq},
    {"/=", T::SlashEq}, {"%=", T::PercentEq}, {"&=", T::AmpEq}, {"|=", T::PipeEq}, {"^=", T::CaretEq},
    {"<<", T::Shl}, {">>", T::Shr}, {"==", T::EqEq}, {"!=", T::NotEq}, {"<=", T::Le}, {">=", T::Ge},
    {"&&", T::AndAnd}, {"||", T::OrOr}, {"++", T::PlusPlus}, {"--", T::MinusMinus}, {"->", T::Arrow},
    {"(", T::LParen}, {")", T::RParen}, {"[", T::LBracket}, {"]", T::RBracket}, {"{", T::LBrace},
    {"}", T::RBrace}, {";", T::Semi}, {",", T::Comma}, {".", T::Dot}, {"?", T::Question}, {":", T::Colon},
    {"+", T::Plus}, {"-", T::Minus}, {"*", T::Star}, {"/", T::Slash}, {"%", T::Percent}, {"&", T::Amp},
    {"|", T::Pipe}, {"^", T::Caret}, {"~", T::Tilde}, {"!", T::Bang}, {"<", T::Lt}, {">", T::Gt},
    {"=", T::Assign},
};

class Lexer {
 public:
  Lexer(const SourceFile& src, Diagnostics& diags) : src_(src), s_(src.text()), diags_(diags) {}

  std::vector<Token> run() {
    std::vector<Token> out;
    for (;;) {
      if (!out.empty() && out.back().end.line == 0) out.back().end = here();
      skip_space_and_comments();
      Token t;
      t.loc = here();
      if (i_ >= s_.size()) {
        t.kind = T::End;
        t.end = t.loc;
        out.push_back(t);
        return out;
      }
      char c = s_[i_];
      if (std::isalpha(uc(c)) || c == '_') {
        size_t j = i_;
        while (j < s_.size() && (std::isalnum(uc(s_[j])) || s_[j] == '_')) ++j;
        t.text = s_.substr(i_, j - i_);
        auto k = keywords().find(t.text);
        t.kind = k == keywords().end() ? T::Ident : k->second;
        advance(j - i_);
        out.push_back(std::move(t));
        continue;
      }
      if (std::isdigit(uc(c)) || (c == '.' && i_ + 1 < s_.size() && std::isdigit(uc(s_[i_ + 1])))) {
        number(t);
        out.push_back(std::move(t));
        continue;
      }
      if (c == '\'') {
        char_literal(t);
        out.push_back(std::move(t));
        continue;
      }
      if (c == '"') {
        string_literal(t);
        out.push_back(std::move(t));
        continue;
      }
      if (c == '#') {
        // Directives are the preprocessor's; a '#' the lexer sees is not at a line's start.
        error(t.loc, "a '#' outside a preprocessor directive: a directive (#define, #include, #if ...) begins its line");
        while (i_ < s_.size() && s_[i_] != '\n') advance(1);
        continue;
      }
      bool matched = false;
      for (const Punct& p : kPuncts) {
        size_t n = std::strlen(p.text);
        if (s_.compare(i_, n, p.text) == 0) {
          t.kind = p.kind;
          t.text = p.text;
          advance(n);
          matched = true;
          break;
        }
      }
      if (matched) {
        out.push_back(std::move(t));
        continue;
      }
      if (uc(c) >= 0x80 || !std::isprint(uc(c)))
        error(t.loc, "unexpected byte 0x" + hex2(uc(c)) + " in the source");
      else
        error(t.loc, std::string("unexpected character '") + c + "'");
      advance(1);
    }
  }

 private:
  static unsigned char uc(char c) { return static_cast<unsigned char>(c); }
  static std::string hex2(unsigned v) {
    const char* d = "0123456789abcdef";
    return std::string(1, d[(v >> 4) & 15]) + d[v & 15];
  }
  Loc here() const { return Loc{line_, col_}; }
  void advance(size_t n) {
    for (size_t k = 0; k < n && i_ < s_.size(); ++k, ++i_) {
      if (s_[i_] == '\n') { ++line_; col_ = 1; }
      else ++col_;
    }
  }
  void error(Loc l, std::string msg) {
    if (diags_.error_count() < kMaxLexErrors) diags_.error(src_, l.line, l.col, std::move(msg));
  }

  void skip_space_and_comments() {
    while (i_ < s_.size()) {
      char c = s_[i_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') { advance(1); continue; }
      if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '/') {
        while (i_ < s_.size() && s_[i_] != '\n') advance(1);
        continue;
      }
      if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '*') {
        Loc start = here();
        advance(2);
        bool closed = false;
        while (i_ < s_.size()) {
          if (s_[i_] == '*' && i_ + 1 < s_.size() && s_[i_ + 1] == '/') { advance(2); closed = true; break; }
          advance(1);
        }
        if (!closed) error(start, "unterminated comment");
        continue;
      }
      break;
    }
  }

  void number(Token& t) {
    size_t j = i_;
    bool is_hex = s_.compare(j, 2, "0x") == 0 || s_.compare(j, 2, "0X") == 0;
    bool floating = false;
    if (is_hex) {
      j += 2;
      while (j < s_.size() && std::isxdigit(uc(s_[j]))) ++j;
    } else {
      while (j < s_.size() && std::isdigit(uc(s_[j]))) ++j;
      if (j < s_.size() && s_[j] == '.') { floating = true; ++j; while (j < s_.size() && std::isdigit(uc(s_[j]))) ++j; }
      if (j < s_.size() && (s_[j] == 'e' || s_[j] == 'E')) {
        size_t k = j + 1;
        if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
        if (k < s_.size() && std::isdigit(uc(s_[k]))) {
          floating = true;
          j = k;
          while (j < s_.size() && std::isdigit(uc(s_[j]))) ++j;
        }
      }
    }
    std::string body = s_.substr(i_, j - i_);
    // Suffixes, then anything identifier-like glued on is an error.
    size_t k = j;
    while (k < s_.size() && (std::isalnum(uc(s_[k])) || s_[k] == '_' || s_[k] == '.')) ++k;
    std::string suffix = s_.substr(j, k - j);
    Loc loc = t.loc;
    advance(k - i_);
    t.text = body + suffix;
    if (floating) {
      t.kind = T::FloatLit;
      errno = 0;
      t.fval = std::strtod(body.c_str(), nullptr);
      if (suffix == "f" || suffix == "F") t.is_float = true;
      else if (!suffix.empty() && suffix != "l" && suffix != "L")
        error(loc, "invalid suffix '" + suffix + "' on a floating constant");
      return;
    }
    t.kind = T::IntLit;
    t.decimal = !is_hex && !(body.size() > 1 && body[0] == '0');
    if (is_hex && body.size() == 2) { error(loc, "hexadecimal constant without digits"); return; }
    // Octal digits only after a leading 0.
    if (!is_hex && body.size() > 1 && body[0] == '0') {
      for (char c : body)
        if (c == '8' || c == '9') { error(loc, "invalid digit '" + std::string(1, c) + "' in an octal constant"); return; }
    }
    errno = 0;
    unsigned long long v = std::strtoull(is_hex ? body.c_str() + 2 : body.c_str(), nullptr, is_hex ? 16 : (t.decimal ? 10 : 8));
    if (errno == ERANGE) { t.overflow = true; error(loc, "integer constant '" + body + "' is too large"); v = 0; }
    t.ival = v;
    std::string sfx;
    for (char c : suffix) sfx += char(std::tolower(uc(c)));
    if (sfx == "") {}
    else if (sfx == "u") t.is_unsigned = true;
    else if (sfx == "l") t.is_long = true;
    else if (sfx == "ul" || sfx == "lu") { t.is_unsigned = true; t.is_long = true; }
    else if (sfx == "ll") t.is_longlong = true;
    else if (sfx == "ull" || sfx == "llu") { t.is_unsigned = true; t.is_longlong = true; }
    else error(loc, "invalid suffix '" + suffix + "' on an integer constant");
  }

  // One character of a character or string literal, escapes decoded. Returns false at the end
  // of the line (an unterminated literal).
  bool literal_char(char quote, int* out) {
    if (i_ >= s_.size() || s_[i_] == '\n') return false;
    char c = s_[i_];
    if (c != '\\') { advance(1); *out = uc(c); return true; }
    Loc at = here();
    advance(1);
    if (i_ >= s_.size() || s_[i_] == '\n') return false;
    char e = s_[i_];
    advance(1);
    switch (e) {
      case 'n': *out = '\n'; return true;
      case 't': *out = '\t'; return true;
      case 'r': *out = '\r'; return true;
      case 'a': *out = '\a'; return true;
      case 'b': *out = '\b'; return true;
      case 'f': *out = '\f'; return true;
      case 'v': *out = '\v'; return true;
      case '\\': *out = '\\'; return true;
      case '\'': *out = '\''; return true;
      case '"': *out = '"'; return true;
      case '?': *out = '?'; return true;
      case 'x': {
        int v = 0, n = 0;
        while (i_ < s_.size() && std::isxdigit(uc(s_[i_]))) {
          char d = s_[i_];
          v = (v * 16 + (std::isdigit(uc(d)) ? d - '0' : std::tolower(uc(d)) - 'a' + 10)) & 0xff;
          advance(1);
          ++n;
        }
        if (n == 0) error(at, "\\x needs hexadecimal digits");
        *out = v;
        return true;
      }
      default:
        if (e >= '0' && e <= '7') {
          int v = e - '0', n = 1;
          while (n < 3 && i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '7') { v = v * 8 + (s_[i_] - '0'); advance(1); ++n; }
          *out = v & 0xff;
          return true;
        }
        error(at, std::string("unknown escape sequence '\\") + e + "'");
        *out = uc(e);
        return true;
    }
    (void)quote;
  }

  void char_literal(Token& t) {
    t.kind = T::CharLit;
    advance(1);
    int v = 0, n = 0;
    while (i_ < s_.size() && s_[i_] != '\'') {
      int c;
      if (!literal_char('\'', &c)) break;
      v = c;
      ++n;
    }
    if (i_ >= s_.size() || s_[i_] != '\'') { error(t.loc, "unterminated character constant"); return; }
    advance(1);
    if (n == 0) error(t.loc, "empty character constant");
    else if (n > 1) error(t.loc, "character constant with more than one character");
    // char is signed: '\xff' is -1, as C on the host.
    t.ival = uint64_t(int64_t(int8_t(v)));
  }

  void string_literal(Token& t) {
    t.kind = T::StrLit;
    advance(1);
    std::string s;
    while (i_ < s_.size() && s_[i_] != '"') {
      int c;
      if (!literal_char('"', &c)) break;
      s += char(c);
    }
    if (i_ >= s_.size() || s_[i_] != '"') { error(t.loc, "unterminated string"); t.text = s; return; }
    advance(1);
    t.text = s;
  }

  static constexpr size_t kMaxLexErrors = 50;
  const SourceFile& src_;
  const std::string& s_;
  Diagnostics& diags_;
  size_t i_ = 0;
  uint32_t line_ = 1, col_ = 1;
};

}  // namespace

std::string token_name(T kind) {
  switch (kind) {
    case T::End: return "end of file";
    case T::Ident: return "identifier";
    case T::IntLit: return "integer constant";
    case T::FloatLit: return "floating constant";
    case T::CharLit: return "character constant";
    case T::StrLit: return "string";
    default: break;
  }
  for (const auto& [text, k] : keywords())
    if (k == kind) return "'" + text + "'";
  for (const Punct& p : kPuncts)
    if (p.kind == kind) return std::string("'") + p.text + "'";
  return "token";
}

std::vector<Token> lex(const SourceFile& src, Diagnostics& diags) { return Lexer(src, diags).run(); }

}  // namespace mpsim::mplc
