#include "isa/disassembler.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "isa/semantics.h"

namespace mpsim::isa {

namespace {

std::string quote(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      case '\\': o += "\\\\"; break;
      case '"': o += "\\\""; break;
      default:
        if (c < 32 || c >= 127) { char b[8]; std::snprintf(b, sizeof b, "\\x%02x", c); o += b; }
        else o += char(c);
    }
  }
  return o + "\"";
}

// Shortest text that parses back to exactly the same float.
template <class T>
std::string float_text(T v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  char buf[64];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, double(v));
    T back = static_cast<T>(std::strtod(buf, nullptr));
    if (back == v && std::signbit(back) == std::signbit(v)) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a float literal
  return s;
}

std::string imm_text(DataType t, int64_t imm) {
  if (t == DataType::F32) return float_text(from_imm<float>(imm));
  if (t == DataType::F64) return float_text(from_imm<double>(imm));
  return std::to_string(imm);
}

std::string reg_text(char cls, uint8_t r) { return std::string(1, cls) + std::to_string(r); }

std::string mem_text(Operand kind, const Instr& in) {
  std::string s = "[";
  bool any = false;
  auto add = [&](const std::string& part) { if (any) s += " + "; s += part; any = true; };
  if ((kind == Operand::MemX || kind == Operand::RMem) && in.c != kNoReg) add(reg_text('p', in.c));
  uint8_t sb = kind == Operand::RMem ? in.d : in.b;
  if (sb != kNoReg) add(reg_text('s', sb));
  if (!any) s += std::to_string(in.imm);
  else if (in.imm > 0) s += " + " + std::to_string(in.imm);
  else if (in.imm < 0) s += " - " + std::to_string(0 - uint64_t(in.imm));  // INT64_MIN has no int64_t negation
  return s + "]";
}

uint8_t field_value(const Instr& in, Field f) {
  switch (f) {
    case Field::A: return in.a;
    case Field::B: return in.b;
    case Field::C: return in.c;
    case Field::D: return in.d;
    default: return kNoReg;
  }
}

std::string label_for(uint32_t target, const Program* prog, const std::map<uint32_t, std::string>* labels) {
  if (labels) { auto it = labels->find(target); if (it != labels->end()) return it->second; }
  return "L" + std::to_string(target);
}

std::string instr_text(const Instr& in, const Program* prog, const std::map<uint32_t, std::string>* labels) {
  const FormatInfo& fmt = format_of(in.op);
  std::string s = full_mnemonic(in);
  for (int n = 0; n < fmt.noperands; ++n) {
    const OperandSpec& spec = fmt.operands[n];
    std::string o;
    switch (spec.kind) {
      case Operand::SregW: case Operand::SregR: o = reg_text('s', field_value(in, spec.field)); break;
      case Operand::PregW: case Operand::PregR: o = reg_text('p', field_value(in, spec.field)); break;
      case Operand::FlagW: case Operand::FlagR: o = reg_text('f', field_value(in, spec.field)); break;
      case Operand::FlagOpt:
        if (field_value(in, spec.field) == kNoReg) continue;
        o = reg_text('f', field_value(in, spec.field));
        break;
      case Operand::SregOrImm: case Operand::AnyOrImm:
        if (in.xkind == OperandKind::Imm) {
          DataType vt = spec.value == ValueRole::Data ? in.t : spec.value == ValueRole::Data2 ? in.t2 : DataType::U32;
          o = imm_text(vt, in.imm);
        } else {
          o = reg_text(in.xkind == OperandKind::Sreg ? 's' : 'p', in.c);
        }
        break;
      case Operand::Mem: case Operand::MemX: case Operand::RMem: o = mem_text(spec.kind, in); break;
      case Operand::DirSel: o = std::string(dir_name(Dir(in.sub))); break;
      case Operand::IdSelOp: o = std::string(idsel_name(IdSel(in.sub))); break;
      case Operand::Label: o = label_for(uint32_t(in.imm), prog, labels); break;
      case Operand::Str:
        if (prog && in.imm >= 0 && size_t(in.imm) < prog->strings.size()) o = quote(prog->strings[size_t(in.imm)]);
        else o = "<string " + std::to_string(in.imm) + ">";
        break;
      case Operand::Imm: o = std::to_string(in.imm); break;
    }
    s += n == 0 ? " " : ", ";
    s += o;
  }
  return s;
}

void data_lines(std::ostringstream& out, const std::vector<uint8_t>& bytes, Section sec, const Program& prog) {
  std::map<uint32_t, std::vector<std::string>> at;
  for (const auto& [name, sym] : prog.symbols) if (sym.section == sec) at[sym.value].push_back(name);
  size_t i = 0;
  while (i < bytes.size()) {
    if (auto it = at.find(uint32_t(i)); it != at.end()) for (const auto& n : it->second) out << n << ":\n";
    // A run of bytes up to the next label, 16 per line.
    auto next_label = at.upper_bound(uint32_t(i));
    size_t end = next_label == at.end() ? bytes.size() : std::min(bytes.size(), size_t(next_label->first));
    size_t zeros = i;
    while (zeros < end && bytes[zeros] == 0) ++zeros;
    if (zeros - i >= 16) { out << "        .space " << (zeros - i) << "\n"; i = zeros; continue; }
    size_t stop = std::min(end, i + 16);
    out << "        .byte ";
    for (size_t k = i; k < stop; ++k) out << (k > i ? ", " : "") << unsigned(bytes[k]);
    out << "\n";
    i = stop;
  }
  // Labels at the very end of the section (zero-sized objects).
  if (auto it = at.find(uint32_t(bytes.size())); it != at.end()) for (const auto& n : it->second) out << n << ":\n";
}

}  // namespace

std::string array_directive(const ArrayAccess& a) {
  std::string base = a.base_reg == kNoReg ? std::to_string(a.base_offset)
                                          : "s" + std::to_string(a.base_reg) + (a.base_offset ? " + " + std::to_string(a.base_offset) : "");
  return ".array " + quote(a.name) + ", [" + base + "], " + std::to_string(a.elem_bytes) + ", " + std::to_string(a.count);
}

std::string disassemble_instr(const Instr& in, const Program* prog) { return instr_text(in, prog, nullptr); }

std::string disassemble(const Program& prog) {
  std::ostringstream out;
  out << "; disassembled by mpsim\n";
  // Code labels: the program's own where it has them, L<n> for other branch targets.
  std::map<uint32_t, std::string> labels;
  for (const auto& [name, sym] : prog.symbols)
    if (sym.section == Section::Text && !labels.count(sym.value)) labels[sym.value] = name;
  for (const Instr& in : prog.code) {
    const FormatInfo& fmt = format_of(in.op);
    if (fmt.noperands && fmt.operands[fmt.noperands - 1].kind == Operand::Label && !labels.count(uint32_t(in.imm)))
      labels[uint32_t(in.imm)] = "L" + std::to_string(in.imm);
  }
  // Keep the string table's order so that the image is the same.
  for (const auto& s : prog.strings) out << "        .str " << quote(s) << "\n";
  if (!prog.acu_data.empty() || std::any_of(prog.symbols.begin(), prog.symbols.end(), [](auto& kv) { return kv.second.section == Section::Data; })) {
    out << "        .data\n";
    data_lines(out, prog.acu_data, Section::Data, prog);
  }
  if (!prog.pe_data.empty() || std::any_of(prog.symbols.begin(), prog.symbols.end(), [](auto& kv) { return kv.second.section == Section::PData; })) {
    out << "        .pdata\n";
    data_lines(out, prog.pe_data, Section::PData, prog);
  }
  out << "        .text\n";
  std::string entry = labels.count(prog.entry) ? labels[prog.entry] : "";
  if (entry.empty() && !prog.code.empty()) { entry = "L" + std::to_string(prog.entry); labels[prog.entry] = entry; }
  if (!entry.empty()) out << "        .entry " << entry << "\n";
  auto array = prog.arrays.begin();
  for (uint32_t pc = 0; pc < prog.code.size(); ++pc) {
    if (auto it = labels.find(pc); it != labels.end()) out << it->second << ":\n";
    while (array != prog.arrays.end() && array->pc < pc) ++array;
    if (array != prog.arrays.end() && array->pc == pc) out << "        " << array_directive(*array) << "\n";
    out << "        " << instr_text(prog.code[pc], &prog, &labels) << "\n";
  }
  if (auto it = labels.find(uint32_t(prog.code.size())); it != labels.end()) out << it->second << ":\n";
  return out.str();
}

}  // namespace mpsim::isa
