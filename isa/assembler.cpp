#include "isa/assembler.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <unordered_map>

#include "isa/semantics.h"

namespace mpsim::isa {

namespace {

// ---------------------------------------------------------------------------------- tokens
enum class Tok { Ident, Number, String, Comma, LBracket, RBracket, Plus, Minus, Colon, End };

struct Token {
  Tok kind;
  std::string text;  // identifier / number spelling / decoded string
  uint32_t col;      // 1-based
};

struct LineError {
  uint32_t col;
  std::string msg;
};

bool ident_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }
bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '$'; }

// Splits one line into tokens; comments start with ';' or '//' outside strings.
std::vector<Token> tokenize(std::string_view line, std::optional<LineError>& err) {
  std::vector<Token> out;
  size_t i = 0;
  while (i < line.size()) {
    char c = line[i];
    uint32_t col = uint32_t(i + 1);
    if (c == ' ' || c == '\t' || c == '\r') { ++i; continue; }
    if (c == ';' || (c == '/' && i + 1 < line.size() && line[i + 1] == '/')) break;
    if (c == ',') { out.push_back({Tok::Comma, ",", col}); ++i; continue; }
    if (c == '[') { out.push_back({Tok::LBracket, "[", col}); ++i; continue; }
    if (c == ']') { out.push_back({Tok::RBracket, "]", col}); ++i; continue; }
    if (c == '+') { out.push_back({Tok::Plus, "+", col}); ++i; continue; }
    if (c == '-') { out.push_back({Tok::Minus, "-", col}); ++i; continue; }
    if (c == ':') { out.push_back({Tok::Colon, ":", col}); ++i; continue; }
    if (c == '"') {
      std::string s;
      ++i;
      bool closed = false;
      while (i < line.size()) {
        char d = line[i];
        if (d == '"') { closed = true; ++i; break; }
        if (d == '\\' && i + 1 < line.size()) {
          char e = line[i + 1];
          i += 2;
          switch (e) {
            case 'n': s += '\n'; break;
            case 't': s += '\t'; break;
            case 'r': s += '\r'; break;
            case '0': s += '\0'; break;
            case '\\': s += '\\'; break;
            case '"': s += '"'; break;
            case 'x': {
              int v = 0, n = 0;
              while (n < 2 && i < line.size() && std::isxdigit(static_cast<unsigned char>(line[i]))) {
                v = v * 16 + (std::isdigit(static_cast<unsigned char>(line[i])) ? line[i] - '0' : (std::tolower(line[i]) - 'a' + 10));
                ++i; ++n;
              }
              if (n == 0) { err = LineError{uint32_t(i), "\\x needs hexadecimal digits"}; return out; }
              s += char(v);
              break;
            }
            default: err = LineError{uint32_t(i - 1), std::string("unknown escape \\") + e}; return out;
          }
          continue;
        }
        s += d;
        ++i;
      }
      if (!closed) { err = LineError{col, "unterminated string"}; return out; }
      out.push_back({Tok::String, s, col});
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c))) {
      size_t j = i;
      while (j < line.size() && (std::isalnum(static_cast<unsigned char>(line[j])) || line[j] == '.' ||
                                 ((line[j] == '+' || line[j] == '-') && (line[j - 1] == 'e' || line[j - 1] == 'E') &&
                                  !(line[i] == '0' && i + 1 < line.size() && (line[i + 1] == 'x' || line[i + 1] == 'X')))))
        ++j;
      out.push_back({Tok::Number, std::string(line.substr(i, j - i)), col});
      i = j;
      continue;
    }
    if (ident_start(c)) {
      size_t j = i;
      while (j < line.size() && ident_char(line[j])) ++j;
      out.push_back({Tok::Ident, std::string(line.substr(i, j - i)), col});
      i = j;
      continue;
    }
    err = LineError{col, std::string("unexpected character '") + c + "'"};
    return out;
  }
  out.push_back({Tok::End, "", uint32_t(line.size() + 1)});
  return out;
}

// ---------------------------------------------------------------------------------- numbers
bool parse_int_literal(const std::string& s, int64_t* v) {
  errno = 0;
  char* end = nullptr;
  unsigned long long u;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) u = std::strtoull(s.c_str() + 2, &end, 16);
  else if (s.size() > 2 && s[0] == '0' && (s[1] == 'b' || s[1] == 'B')) u = std::strtoull(s.c_str() + 2, &end, 2);
  else u = std::strtoull(s.c_str(), &end, 10);
  if (errno || !end || *end) return false;
  *v = static_cast<int64_t>(u);
  return true;
}

bool parse_float_literal(const std::string& s, double* v) {
  errno = 0;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return !errno && end && !*end;
}

// a + sign * b in 64 bits, wrapping: literals are raw 64-bit patterns (0xffffffffffffffff is
// -1), so their sums wrap as the machine's do rather than overflow a signed type.
int64_t wrapping_add(int64_t a, int64_t b, int sign) {
  uint64_t ub = uint64_t(b);
  return int64_t(uint64_t(a) + (sign < 0 ? 0 - ub : ub));
}

bool looks_float(const std::string& s) {
  if (s.size() > 1 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) return false;
  return s.find_first_of(".eE") != std::string::npos;
}

// ---------------------------------------------------------------------------------- the assembler
struct Fixup {
  size_t index;       // instruction index (text) or byte offset (data)
  Section section;    // where the value goes
  unsigned bytes;     // data fixups: width
  std::string symbol;
  int64_t addend;
  uint32_t line, col;
  // What the resolved value must fit, as a number written in its place would: an immediate of
  // type vt, or an address offset. (Branch targets and data have their own checks.)
  enum Use : uint8_t { Other, Immediate, Address } use = Other;
  DataType vt = DataType::None;
};

class Assembler {
 public:
  Assembler(const SourceFile& src, const AsmTarget& target, Diagnostics& diags)
      : src_(src), target_(target), diags_(diags) {
    prog_.files.push_back(src.path());
  }

  Program run() {
    for (uint32_t ln = 1; ln <= src_.line_count(); ++ln) {
      line_ = ln;
      std::optional<LineError> err;
      toks_ = tokenize(src_.line(ln), err);
      if (err) { diags_.error(src_, ln, err->col, err->msg); continue; }
      pos_ = 0;
      // A line that fails leaves no fixups: an instruction's fixups name the index it was to
      // have, which is the next instruction's when it is refused.
      size_t fixups_before = fixups_.size();
      try {
        parse_line();
      } catch (const LineError& e) {
        diags_.error(src_, ln, e.col, e.msg);
        fixups_.resize(fixups_before);
        pending_array_.reset();  // it must not land on a later instruction
      }
    }
    if (pending_array_) diags_.error(src_, pending_array_->line, pending_array_->col, ".array is not followed by an instruction");
    resolve();
    return std::move(prog_);
  }

 private:
  // --- token helpers
  const Token& peek() const { return toks_[pos_]; }
  const Token& next() { return toks_[pos_ < toks_.size() - 1 ? pos_++ : pos_]; }
  bool at(Tok k) const { return peek().kind == k; }
  [[noreturn]] void fail(uint32_t col, std::string msg) { throw LineError{col, std::move(msg)}; }
  const Token& expect(Tok k, const char* what) {
    if (!at(k)) fail(peek().col, std::string("expected ") + what + (at(Tok::End) ? " at end of line" : ", found '" + peek().text + "'"));
    return next();
  }

  void parse_line() {
    // Labels: name ':' (any number of them before a statement).
    while (at(Tok::Ident) && toks_[pos_ + 1].kind == Tok::Colon) {
      const Token& t = next();
      next();
      define_label(t);
    }
    if (at(Tok::End)) return;
    const Token& head = expect(Tok::Ident, "a mnemonic or directive");
    if (head.text[0] == '.') directive(head);
    else instruction(head);
    if (!at(Tok::End)) fail(peek().col, "unexpected '" + peek().text + "' after the operands");
  }

  void define_label(const Token& t) {
    if (t.text[0] == '.' || is_register_name(t.text)) fail(t.col, "'" + t.text + "' cannot be a label");
    if (prog_.symbols.count(t.text) || equs_.count(t.text)) fail(t.col, "label '" + t.text + "' is defined twice");
    uint32_t value = section_ == Section::Text ? uint32_t(prog_.code.size())
                     : section_ == Section::Data ? uint32_t(prog_.acu_data.size()) : uint32_t(prog_.pe_data.size());
    prog_.symbols[t.text] = Symbol{section_, value};
  }

  static bool is_register_name(const std::string& s) {
    if (s.size() < 2 || (s[0] != 's' && s[0] != 'p' && s[0] != 'f')) return false;
    for (size_t i = 1; i < s.size(); ++i) if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    return true;
  }

  // --- directives
  std::vector<uint8_t>& data_section(const Token& t) {
    if (section_ == Section::Data) return prog_.acu_data;
    if (section_ == Section::PData) return prog_.pe_data;
    fail(t.col, t.text + " needs a data section (.data for ACU memory, .pdata for PE memory)");
  }

  void directive(const Token& d) {
    const std::string& name = d.text;
    if (name == ".text") { section_ = Section::Text; return; }
    if (name == ".data") { section_ = Section::Data; return; }
    if (name == ".pdata") { section_ = Section::PData; return; }
    if (name == ".entry") {
      const Token& t = expect(Tok::Ident, "the entry label");
      entry_symbol_ = t.text; entry_col_ = t.col; entry_line_ = line_;
      return;
    }
    if (name == ".str") { intern(expect(Tok::String, "a string").text); return; }
    if (name == ".loc") {
      const Token& f = expect(Tok::String, "a file name");
      expect(Tok::Comma, "','");
      int64_t ln = int_literal("a line number");
      expect(Tok::Comma, "','");
      int64_t col = int_literal("a column number");
      uint32_t fi = 0;
      for (; fi < prog_.files.size(); ++fi) if (prog_.files[fi] == f.text) break;
      if (fi == prog_.files.size()) prog_.files.push_back(f.text);
      loc_ = SourcePos{fi, uint32_t(ln), uint32_t(col)};
      return;
    }
    if (name == ".array") { array_directive(d); return; }
    if (name == ".equ") {
      const Token& n = expect(Tok::Ident, "a name");
      expect(Tok::Comma, "','");
      bool neg = false;
      if (at(Tok::Minus)) { next(); neg = true; }
      int64_t v = int_literal("a value");
      if (prog_.symbols.count(n.text) || equs_.count(n.text)) fail(n.col, "'" + n.text + "' is defined twice");
      equs_[n.text] = wrapping_add(0, v, neg ? -1 : 1);
      return;
    }
    if (name == ".byte" || name == ".half" || name == ".word" || name == ".dword") {
      auto& sec = data_section(d);
      unsigned w = name == ".byte" ? 1 : name == ".half" ? 2 : name == ".word" ? 4 : 8;
      do {
        uint32_t col = peek().col;
        std::string sym;
        int64_t v = int_expr(&sym);
        if (!sym.empty()) {
          fixups_.push_back({sec.size(), section_, w, sym, v, line_, col});
          v = 0;
        } else if (w < 8) {
          int64_t lo = -(int64_t(1) << (w * 8 - 1));
          if (v < lo || v > int64_t((uint64_t(1) << (w * 8)) - 1))
            fail(col, "value " + std::to_string(v) + " does not fit in " + std::to_string(w) + " bytes");
        }
        for (unsigned i = 0; i < w; ++i) sec.push_back(uint8_t(uint64_t(v) >> (8 * i)));
      } while (at(Tok::Comma) && (next(), true));
      return;
    }
    if (name == ".float" || name == ".double") {
      auto& sec = data_section(d);
      do {
        double v = float_expr();
        if (name == ".float") { uint32_t u = lo_word(float(v)); for (int i = 0; i < 4; ++i) sec.push_back(uint8_t(u >> (8 * i))); }
        else { uint64_t u = uint64_t(hi_word(v)) << 32 | lo_word(v); for (int i = 0; i < 8; ++i) sec.push_back(uint8_t(u >> (8 * i))); }
      } while (at(Tok::Comma) && (next(), true));
      return;
    }
    if (name == ".space") {
      auto& sec = data_section(d);
      int64_t n = int_literal("a size in bytes");
      if (n < 0 || n > (int64_t(1) << 30)) fail(d.col, ".space size out of range");
      sec.resize(sec.size() + size_t(n), 0);
      return;
    }
    if (name == ".align") {
      auto& sec = data_section(d);
      int64_t n = int_literal("an alignment in bytes");
      if (n <= 0 || (n & (n - 1)) || n > 4096) fail(d.col, ".align takes a power of two up to 4096");
      while (sec.size() % size_t(n)) sec.push_back(0);
      return;
    }
    if (name == ".ascii" || name == ".asciz") {
      auto& sec = data_section(d);
      const std::string& s = expect(Tok::String, "a string").text;
      sec.insert(sec.end(), s.begin(), s.end());
      if (name == ".asciz") sec.push_back(0);
      return;
    }
    fail(d.col, "unknown directive '" + name + "'");
  }

  // .array "NAME", [BASE], ELEM, COUNT: the next instruction reaches this array through a
  // computed address (debug information for the bounds check; Program::arrays). BASE is a data
  // label, a number, or a singular register (the frame the array lives in), each with an offset.
  void array_directive(const Token& d) {
    if (pending_array_) fail(d.col, "two .array directives for one instruction (the first is on line " + std::to_string(pending_array_->line) + ")");
    if (section_ != Section::Text) fail(d.col, ".array describes the next instruction: it belongs in .text");
    PendingArray pa;
    pa.line = line_;
    pa.col = d.col;
    pa.a.name = expect(Tok::String, "the array's name").text;
    expect(Tok::Comma, "','");
    expect(Tok::LBracket, "'[' (the array's base address)");
    Address addr = address([&](const Token& t) {
      if (pa.a.base_reg != kNoReg) fail(t.col, "an array's base takes one singular register");
      pa.a.base_reg = reg('s', next());
    });
    const int64_t offset = addr.offset;
    pa.symbol = addr.symbol;
    pa.symbol_col = addr.symbol_col;
    if (offset < INT32_MIN || offset > UINT32_MAX) fail(d.col, "address offset out of range");
    pa.a.base_offset = uint32_t(offset);
    expect(Tok::Comma, "','");
    int64_t elem = int_literal("the element size in bytes");
    expect(Tok::Comma, "','");
    const Token& count_token = peek();
    int64_t count = int_literal("the element count");
    if (elem < 1 || elem > UINT32_MAX) fail(d.col, "an element size of at least one byte");
    if (count < 1 || count > UINT32_MAX || uint64_t(elem) * uint64_t(count) > (uint64_t(1) << 32))
      fail(count_token.col, "an array of 1 to 2^32 bytes");
    pa.a.elem_bytes = uint32_t(elem);
    pa.a.count = uint32_t(count);
    pending_array_ = std::move(pa);
  }

  // The instruction just assembled takes the waiting .array: it must reach memory through an
  // address, ACU memory (sld, sst) or PE memory (the plural, router and proc[] accesses).
  void attach_array(const Instr& in, uint32_t col) {
    PendingArray pa = std::move(*pending_array_);
    pending_array_.reset();
    pa.a.section = memory_reached(in.op);
    if (pa.a.section == Section::Text)
      fail(col, std::string("the .array on line ") + std::to_string(pa.line) + " describes a memory access, and " +
                    op_info(in.op).mnemonic + " makes none through an address");
    pa.a.pc = uint32_t(prog_.code.size());
    prog_.arrays.push_back(pa.a);
    if (!pa.symbol.empty()) array_bases_.push_back({prog_.arrays.size() - 1, pa.symbol, pa.line, pa.symbol_col});
  }

  int64_t int_literal(const char* what) {
    const Token& t = expect(Tok::Number, what);
    int64_t v;
    if (!parse_int_literal(t.text, &v)) fail(t.col, "'" + t.text + "' is not an integer");
    return v;
  }

  // An integer expression: terms joined by + and -, at most one symbol (returned in *sym, its
  // addend in the result).
  int64_t int_expr(std::string* sym) {
    int64_t total = 0;
    bool first = true;
    for (;;) {
      int sign = 1;
      if (!first) {
        if (at(Tok::Plus)) next();
        else if (at(Tok::Minus)) { next(); sign = -1; }
        else break;
      }
      while (at(Tok::Minus) || at(Tok::Plus)) { if (next().kind == Tok::Minus) sign = -sign; }
      const Token& t = peek();
      if (t.kind == Tok::Number) {
        next();
        int64_t v;
        if (looks_float(t.text)) fail(t.col, "'" + t.text + "' is not an integer (this operand is an integer)");
        if (!parse_int_literal(t.text, &v)) fail(t.col, "'" + t.text + "' is not a number");
        total = wrapping_add(total, v, sign);
      } else if (t.kind == Tok::Ident && !is_register_name(t.text)) {
        next();
        auto e = equs_.find(t.text);
        if (e != equs_.end()) { total = wrapping_add(total, e->second, sign); }
        else {
          if (!sym->empty()) fail(t.col, "an expression may name one label only");
          if (sign < 0) fail(t.col, "a label cannot be negated");
          *sym = t.text;
        }
      } else {
        fail(t.col, t.kind == Tok::End ? "expected a value at end of line" : "expected a value, found '" + t.text + "'");
      }
      first = false;
    }
    return total;
  }

  double float_expr() {
    double sign = 1;
    while (at(Tok::Minus) || at(Tok::Plus)) { if (next().kind == Tok::Minus) sign = -sign; }
    const Token& t = peek();
    if (t.kind == Tok::Ident && (t.text == "inf" || t.text == "nan")) {
      next();
      return sign * (t.text == "inf" ? std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN());
    }
    if (t.kind == Tok::Ident && equs_.count(t.text)) { next(); return sign * double(equs_[t.text]); }
    const Token& n = expect(Tok::Number, "a number");
    double v;
    if (!parse_float_literal(n.text, &v)) {
      int64_t iv;
      if (!parse_int_literal(n.text, &iv)) fail(n.col, "'" + n.text + "' is not a number");
      v = double(iv);
    }
    return sign * v;
  }

  uint32_t intern(const std::string& s) {
    for (uint32_t i = 0; i < prog_.strings.size(); ++i) if (prog_.strings[i] == s) return i;
    prog_.strings.push_back(s);
    return uint32_t(prog_.strings.size() - 1);
  }

  // --- registers
  uint8_t reg(char cls, const Token& t) {
    if (t.kind != Tok::Ident || !is_register_name(t.text) || t.text[0] != cls) {
      const char* what = cls == 's' ? "a singular register (s0, s1, ...)" : cls == 'p' ? "a plural register (p0, p1, ...)" : "a flag register (f0, f1, ...)";
      fail(t.col, std::string("expected ") + what + (t.kind == Tok::End ? " at end of line" : ", found '" + t.text + "'"));
    }
    unsigned long n = std::strtoul(t.text.c_str() + 1, nullptr, 10);
    uint32_t limit = cls == 's' ? target_.singular_regs : cls == 'p' ? target_.plural_regs : target_.flag_regs;
    const char* kind = cls == 's' ? "singular" : cls == 'p' ? "plural" : "flag";
    if (t.text.size() > 4 || n >= limit || n >= kNoReg)
      fail(t.col, "register " + t.text + " out of range: " + target_.name + " has " + std::to_string(std::min<uint32_t>(limit, kNoReg)) +
                      " " + kind + " registers (" + cls + "0-" + cls + std::to_string(std::min<uint32_t>(limit, kNoReg) - 1) + ")");
    return uint8_t(n);
  }

  // An immediate for an operand of value type vt: integers range-checked and canonicalised,
  // floats parsed as floats. Labels are allowed for integers (fixed up later).
  int64_t imm_value(DataType vt, size_t instr_index, uint32_t col) {
    if (is_float(vt)) {
      double v = float_expr();
      return vt == DataType::F32 ? to_imm(float(v)) : to_imm(v);
    }
    std::string sym;
    int64_t v = int_expr(&sym);
    if (!sym.empty()) {
      fixups_.push_back({instr_index, Section::Text, 0, sym, v, line_, col, Fixup::Immediate, vt});
      return 0;
    }
    return canonical_int(vt, v, col);
  }

  int64_t canonical_int(DataType vt, int64_t v, uint32_t col) {
    unsigned w = vt == DataType::None ? 32 : width_bits(vt);
    if (w < 64) {
      int64_t lo = -(int64_t(1) << (w - 1)), hi = int64_t((uint64_t(1) << w) - 1);
      if (v < lo || v > hi)
        fail(col, "immediate " + std::to_string(v) + " does not fit in " + std::string(vt == DataType::None ? "u32" : type_name(vt)));
    }
    return with_type(vt == DataType::None ? DataType::U32 : vt, [&](auto z) -> int64_t {
      using T = decltype(z);
      return to_imm(static_cast<T>(v));
    });
  }

  // An address's terms up to its ']' (the '[' already read): numbers and .equ names add to the
  // offset, at most one label, and registers, which `on_register` takes (it is at the token).
  struct Address {
    int64_t offset = 0;
    std::string symbol;
    uint32_t symbol_col = 0;
  };
  template <class OnRegister>
  Address address(OnRegister on_register) {
    Address a;
    for (bool first = true; !at(Tok::RBracket); first = false) {
      int sign = 1;
      if (!first) {
        if (at(Tok::Plus)) next();
        else if (at(Tok::Minus)) { next(); sign = -1; }
        else fail(peek().col, "expected '+', '-' or ']'");
      } else if (at(Tok::Minus)) { next(); sign = -1; }
      const Token& t = peek();
      if (t.kind == Tok::Ident && is_register_name(t.text)) {
        if (sign < 0) fail(t.col, "a register cannot be subtracted in an address");
        on_register(t);
      } else if (t.kind == Tok::Number) {
        next();
        int64_t v;
        if (looks_float(t.text) || !parse_int_literal(t.text, &v)) fail(t.col, "'" + t.text + "' is not an integer offset");
        a.offset = wrapping_add(a.offset, v, sign);
      } else if (t.kind == Tok::Ident) {
        next();
        if (auto e = equs_.find(t.text); e != equs_.end()) a.offset = wrapping_add(a.offset, e->second, sign);
        else {
          if (!a.symbol.empty()) fail(t.col, "an address may name one label only");
          if (sign < 0) fail(t.col, "a label cannot be negated");
          a.symbol = t.text;
          a.symbol_col = t.col;
        }
      } else {
        fail(t.col, t.kind == Tok::End ? "expected ']' at end of line" : "unexpected '" + t.text + "' in an address");
      }
    }
    next();  // ]
    return a;
  }

  // [sb + pi + imm] in any order; which registers are allowed depends on the operand kind.
  void mem_operand(Operand kind, Instr& in, size_t idx) {
    expect(Tok::LBracket, "'['");
    Address a = address([&](const Token& t) {
      if (t.text[0] == 's') {
        uint8_t& field = kind == Operand::RMem ? in.d : in.b;
        if (field != kNoReg) fail(t.col, "an address takes one singular base register");
        field = reg('s', next());
      } else if (t.text[0] == 'p') {
        if (kind == Operand::Mem) fail(t.col, "a direct address takes no plural register (use the indirect form, e.g. pldx)");
        if (in.c != kNoReg) fail(t.col, "an address takes one plural index register");
        in.c = reg('p', next());
      } else {
        fail(t.col, "a flag register cannot be part of an address");
      }
    });
    const int64_t offset = a.offset;
    const std::string& sym = a.symbol;
    const uint32_t sym_col = a.symbol_col;
    if (kind == Operand::MemX && in.c == kNoReg) fail(peek().col, "an indirect address needs a plural index register, e.g. [p3 + 16]");
    if (!sym.empty()) fixups_.push_back({idx, Section::Text, 0, sym, offset, line_, sym_col, Fixup::Address});
    in.imm = sym.empty() ? offset : 0;
    if (offset < INT32_MIN || offset > UINT32_MAX) fail(sym_col, "address offset out of range");
  }

  // --- instructions
  void instruction(const Token& head) {
    if (section_ != Section::Text) fail(head.col, "instructions belong in .text");
    // mnemonic[.modifier][.type[.type]]
    std::vector<std::string> parts;
    {
      size_t s = 0;
      const std::string& m = head.text;
      for (size_t i = 0; i <= m.size(); ++i)
        if (i == m.size() || m[i] == '.') { parts.push_back(m.substr(s, i - s)); s = i + 1; }
    }
    auto opc = find_mnemonic(parts[0]);
    if (!opc) fail(head.col, "unknown mnemonic '" + parts[0] + "'");
    Instr in;
    in.op = *opc;
    const OpInfo& info = op_info(in.op);
    const FormatInfo& fmt = format_info(info.format);
    size_t k = 1;
    DataType probe;
    if (fmt.modifier != FormatInfo::NoMod && k < parts.size() && parse_type(parts[k], &probe))
      fail(head.col, std::string(info.mnemonic) + (fmt.modifier == FormatInfo::CondMod ? " needs a condition before its type, e.g. " + std::string(info.mnemonic) + ".lt." + parts[k]
                                                                                        : " needs an operator before its type, e.g. " + std::string(info.mnemonic) + ".add." + parts[k]));
    if (fmt.modifier == FormatInfo::CondMod) {
      if (k >= parts.size()) fail(head.col, std::string(info.mnemonic) + " needs a condition: eq, ne, lt, le, gt or ge, e.g. " + info.mnemonic + ".lt.i32");
      int i = 0;
      for (; i < int(Cond::Count); ++i) if (parts[k] == cond_name(Cond(i))) break;
      if (i == int(Cond::Count)) fail(head.col, "unknown condition '" + parts[k] + "' (eq, ne, lt, le, gt, ge)");
      in.sub = uint8_t(i); ++k;
    } else if (fmt.modifier == FormatInfo::ReduceMod) {
      if (k >= parts.size()) fail(head.col, std::string(info.mnemonic) + " needs an operator (" + reduce_op_list() + "), e.g. " + info.mnemonic + ".add.i32");
      int i = 0;
      for (; i < int(ReduceOp::Count); ++i) if (parts[k] == reduce_op_name(ReduceOp(i))) break;
      if (i == int(ReduceOp::Count)) fail(head.col, "unknown operator '" + parts[k] + "' (" + reduce_op_list() + ")");
      in.sub = uint8_t(i); ++k;
    }
    for (int n = 0; n < fmt.ntypes; ++n, ++k) {
      if (k >= parts.size())
        fail(head.col, std::string(info.mnemonic) + (fmt.ntypes == 2 ? " needs destination and source types, e.g. " + std::string(info.mnemonic) + ".f32.i32"
                                                                    : " needs a type suffix, e.g. " + std::string(info.mnemonic) + ".i32"));
      DataType t;
      if (!parse_type(parts[k], &t)) fail(head.col, "unknown type '" + parts[k] + "' (i8 u8 i16 u16 i32 u32 i64 u64 f32 f64)");
      (n == 0 ? in.t : in.t2) = t;
    }
    if (k < parts.size()) fail(head.col, "unexpected suffix '." + parts[k] + "' on " + info.mnemonic);
    if (fmt.ntypes >= 1 && !(info.types & type_bit(in.t)))
      fail(head.col, std::string(info.mnemonic) + " does not take type " + std::string(type_name(in.t)));

    size_t idx = prog_.code.size();
    for (int n = 0; n < fmt.noperands; ++n) {
      const OperandSpec& spec = fmt.operands[n];
      bool optional = spec.kind == Operand::FlagOpt;
      if (n > 0 && !(optional && at(Tok::End))) expect(Tok::Comma, "','");
      if (optional && at(Tok::End)) break;
      operand(spec, in, idx);
    }
    std::string problem = validate(in);
    if (!problem.empty()) fail(head.col, problem);
    if (pending_array_) attach_array(in, head.col);
    prog_.code.push_back(in);
    prog_.pos.push_back(loc_.line ? loc_ : SourcePos{0, line_, head.col});
  }

  DataType value_type(const Instr& in, ValueRole r) {
    return r == ValueRole::Data ? in.t : r == ValueRole::Data2 ? in.t2 : DataType::U32;
  }

  void set_field(Instr& in, Field f, uint8_t v) {
    switch (f) {
      case Field::A: in.a = v; break;
      case Field::B: in.b = v; break;
      case Field::C: in.c = v; break;
      case Field::D: in.d = v; break;
      default: break;
    }
  }

  void operand(const OperandSpec& spec, Instr& in, size_t idx) {
    const Token& t = peek();
    switch (spec.kind) {
      case Operand::SregW: case Operand::SregR: set_field(in, spec.field, reg('s', next())); break;
      case Operand::PregW: case Operand::PregR: set_field(in, spec.field, reg('p', next())); break;
      case Operand::FlagW: case Operand::FlagR: case Operand::FlagOpt: set_field(in, spec.field, reg('f', next())); break;
      case Operand::SregOrImm: case Operand::AnyOrImm:
        if (t.kind == Tok::Ident && is_register_name(t.text) && (t.text[0] == 's' || t.text[0] == 'p')) {
          if (t.text[0] == 'p' && spec.kind == Operand::SregOrImm)
            fail(t.col, std::string("operand ") + spec.role + " is singular: a singular register or an immediate");
          in.xkind = t.text[0] == 's' ? OperandKind::Sreg : OperandKind::Preg;
          set_field(in, spec.field, reg(t.text[0], next()));
        } else {
          in.xkind = OperandKind::Imm;
          in.imm = imm_value(value_type(in, spec.value), idx, t.col);
        }
        break;
      case Operand::Mem: case Operand::MemX: case Operand::RMem: mem_operand(spec.kind, in, idx); break;
      case Operand::DirSel: {
        const Token& d = expect(Tok::Ident, "an X-net direction (n ne e se s sw w nw)");
        int i = 0;
        for (; i < int(Dir::Count); ++i) if (d.text == dir_name(Dir(i))) break;
        if (i == int(Dir::Count)) fail(d.col, "unknown X-net direction '" + d.text + "' (n ne e se s sw w nw)");
        in.sub = uint8_t(i);
        break;
      }
      case Operand::IdSelOp: {
        const Token& d = expect(Tok::Ident, "an identity name");
        int i = 0;
        for (; i < int(IdSel::Count); ++i) if (d.text == idsel_name(IdSel(i))) break;
        if (i == int(IdSel::Count)) fail(d.col, "unknown identity '" + d.text + "'");
        in.sub = uint8_t(i);
        break;
      }
      case Operand::Label: {
        const Token& l = expect(Tok::Ident, "a label");
        fixups_.push_back({idx, Section::Text, 0, l.text, 0, line_, l.col});
        break;
      }
      case Operand::Str: {
        const Token& str = expect(Tok::String, "a string");
        if (in.op == Opcode::PRINTV) {
          std::string problem = parse_print_format(str.text, in.t);
          if (!problem.empty()) fail(str.col, "printv: " + problem);
        }
        in.imm = intern(str.text);
        break;
      }
      case Operand::Imm: {
        std::string sym;
        int64_t v = int_expr(&sym);
        if (!sym.empty()) fail(t.col, "this operand takes a number, not a label");
        in.imm = v;
        break;
      }
    }
  }

  // --- second pass: labels
  void resolve() {
    for (const Fixup& f : fixups_) {
      auto it = prog_.symbols.find(f.symbol);
      if (it == prog_.symbols.end()) {
        diags_.error(src_, f.line, f.col, "undefined label '" + f.symbol + "'");
        continue;
      }
      int64_t v = wrapping_add(int64_t(it->second.value), f.addend, 1);
      if (f.section == Section::Text) {
        Instr& in = prog_.code[f.index];
        const FormatInfo& fmt = format_of(in.op);
        bool is_branch = fmt.operands[fmt.noperands - 1].kind == Operand::Label;
        if (is_branch && it->second.section != Section::Text) {
          diags_.error(src_, f.line, f.col, "'" + f.symbol + "' is a data label, not a code label");
          continue;
        }
        if (f.use == Fixup::Immediate) {
          try {
            v = canonical_int(f.vt, v, f.col);
          } catch (const LineError& e) {
            diags_.error(src_, f.line, e.col, e.msg);
            continue;
          }
        } else if (f.use == Fixup::Address && (v < INT32_MIN || v > UINT32_MAX)) {
          diags_.error(src_, f.line, f.col, "address offset out of range");
          continue;
        }
        in.imm = v;
        std::string problem = validate(in);
        if (!problem.empty()) diags_.error(src_, f.line, f.col, problem);
      } else {
        if (f.bytes < 8 && (v < -(int64_t(1) << (f.bytes * 8 - 1)) || v > int64_t((uint64_t(1) << (f.bytes * 8)) - 1))) {
          diags_.error(src_, f.line, f.col, "value " + std::to_string(v) + " does not fit in " + std::to_string(f.bytes) + " bytes");
          continue;
        }
        auto& sec = f.section == Section::Data ? prog_.acu_data : prog_.pe_data;
        for (unsigned i = 0; i < f.bytes; ++i) sec[f.index + i] = uint8_t(uint64_t(v) >> (8 * i));
      }
    }
    for (const ArrayBase& b : array_bases_) {
      ArrayAccess& a = prog_.arrays[b.array];
      auto it = prog_.symbols.find(b.symbol);
      if (it == prog_.symbols.end()) {
        diags_.error(src_, b.line, b.col, "undefined label '" + b.symbol + "'");
      } else if (it->second.section != a.section) {
        diags_.error(src_, b.line, b.col, "'" + b.symbol + "' is not a label of " +
                                              (a.section == Section::Data ? ".data (the instruction reaches ACU memory)" : ".pdata (the instruction reaches PE memory)"));
      } else {
        a.base_offset += it->second.value;
      }
    }
    if (!entry_symbol_.empty()) {
      auto it = prog_.symbols.find(entry_symbol_);
      if (it == prog_.symbols.end() || it->second.section != Section::Text)
        diags_.error(src_, entry_line_, entry_col_, "entry '" + entry_symbol_ + "' is not a code label");
      else prog_.entry = it->second.value;
    } else if (auto it = prog_.symbols.find("main"); it != prog_.symbols.end() && it->second.section == Section::Text) {
      prog_.entry = it->second.value;
    }
    if (prog_.code.empty() && !diags_.has_errors()) diags_.error(src_.path(), "the program has no instructions");
  }

  const SourceFile& src_;
  AsmTarget target_;
  Diagnostics& diags_;
  Program prog_;
  std::vector<Token> toks_;
  size_t pos_ = 0;
  uint32_t line_ = 0;
  Section section_ = Section::Text;
  SourcePos loc_{};
  std::vector<Fixup> fixups_;
  // .array: the directive waiting for its instruction, and the bases that name a label.
  struct PendingArray {
    ArrayAccess a;
    std::string symbol;
    uint32_t line = 0, col = 0, symbol_col = 0;
  };
  std::optional<PendingArray> pending_array_;
  struct ArrayBase {
    size_t array;
    std::string symbol;
    uint32_t line, col;
  };
  std::vector<ArrayBase> array_bases_;
  std::map<std::string, int64_t> equs_;
  std::string entry_symbol_;
  uint32_t entry_col_ = 0, entry_line_ = 0;
};

}  // namespace

Program assemble(const SourceFile& src, const AsmTarget& target, Diagnostics& diags) {
  return Assembler(src, target, diags).run();
}

Program assemble_or_throw(const SourceFile& src, const AsmTarget& target) {
  Diagnostics d;
  Program p = assemble(src, target, d);
  if (d.has_errors()) throw UserError(d.format());
  return p;
}

}  // namespace mpsim::isa
