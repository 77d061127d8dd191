#include "isa/isa.h"

#include <cctype>
#include <cstring>
#include <unordered_map>

namespace mpsim::isa {

namespace {

using O = Operand;
using F = Field;
using V = ValueRole;
using FI = FormatInfo;

constexpr OperandSpec op(O k, F f, const char* role, V v = V::Data) { return {k, f, role, v}; }

// Operand syntax and field use of every format: the assembler, the disassembler, validation
// and the reference page all read this table.
const FormatInfo kFormats[] = {
  /*S_BIN*/   {"S_BIN", Unit::Acu, 1, FI::NoMod, {op(O::SregW, F::A, "sd"), op(O::SregR, F::B, "sa"), op(O::SregOrImm, F::C, "sx")}, 3},
  /*S_UN*/    {"S_UN", Unit::Acu, 1, FI::NoMod, {op(O::SregW, F::A, "sd"), op(O::SregOrImm, F::C, "sx")}, 2},
  /*S_CMP*/   {"S_CMP", Unit::Acu, 1, FI::CondMod, {op(O::SregW, F::A, "sd", V::Word), op(O::SregR, F::B, "sa"), op(O::SregOrImm, F::C, "sx")}, 3},
  /*S_SEL*/   {"S_SEL", Unit::Acu, 1, FI::NoMod, {op(O::SregW, F::A, "sd"), op(O::SregR, F::D, "sc", V::Word), op(O::SregR, F::B, "sa"), op(O::SregOrImm, F::C, "sx")}, 4},
  /*S_CVT*/   {"S_CVT", Unit::Acu, 2, FI::NoMod, {op(O::SregW, F::A, "sd"), op(O::SregR, F::B, "sa", V::Data2)}, 2},
  /*S_ID*/    {"S_ID", Unit::Acu, 0, FI::NoMod, {op(O::SregW, F::A, "sd", V::Word), op(O::IdSelOp, F::Sub, "name", V::None)}, 2},
  /*S_LD*/    {"S_LD", Unit::Acu, 1, FI::NoMod, {op(O::SregW, F::A, "sd"), op(O::Mem, F::B, "[sb+imm]", V::Word)}, 2},
  /*S_ST*/    {"S_ST", Unit::Acu, 1, FI::NoMod, {op(O::SregR, F::A, "sv"), op(O::Mem, F::B, "[sb+imm]", V::Word)}, 2},
  /*BR*/      {"BR", Unit::Acu, 0, FI::NoMod, {op(O::Label, F::ImmF, "label", V::None)}, 1},
  /*BRC*/     {"BRC", Unit::Acu, 0, FI::NoMod, {op(O::SregR, F::B, "sa", V::Word), op(O::Label, F::ImmF, "label", V::None)}, 2},
  /*NONE*/    {"NONE", Unit::Acu, 0, FI::NoMod, {}, 0},
  /*S_RD*/    {"S_RD", Unit::Acu, 0, FI::NoMod, {op(O::SregW, F::A, "sd", V::Word)}, 1},
  /*STRING*/  {"STRING", Unit::Acu, 0, FI::NoMod, {op(O::Str, F::ImmF, "\"text\"", V::None)}, 1},
  /*S_PRINTV*/{"S_PRINTV", Unit::Acu, 1, FI::NoMod, {op(O::SregR, F::B, "sa"), op(O::Str, F::ImmF, "\"format\"", V::None)}, 2},
  /*P_BIN*/   {"P_BIN", Unit::Pe, 1, FI::NoMod, {op(O::PregW, F::A, "pd"), op(O::PregR, F::B, "pa"), op(O::AnyOrImm, F::C, "px")}, 3},
  /*P_UN*/    {"P_UN", Unit::Pe, 1, FI::NoMod, {op(O::PregW, F::A, "pd"), op(O::AnyOrImm, F::C, "px")}, 2},
  /*P_CMP*/   {"P_CMP", Unit::Pe, 1, FI::CondMod, {op(O::FlagW, F::A, "fd", V::None), op(O::PregR, F::B, "pa"), op(O::AnyOrImm, F::C, "px")}, 3},
  /*P_SEL*/   {"P_SEL", Unit::Pe, 1, FI::NoMod, {op(O::PregW, F::A, "pd"), op(O::FlagR, F::D, "fs", V::None), op(O::PregR, F::B, "pa"), op(O::AnyOrImm, F::C, "px")}, 4},
  /*P_CVT*/   {"P_CVT", Unit::Pe, 2, FI::NoMod, {op(O::PregW, F::A, "pd"), op(O::PregR, F::B, "pa", V::Data2)}, 2},
  /*P_ID*/    {"P_ID", Unit::Pe, 0, FI::NoMod, {op(O::PregW, F::A, "pd", V::Word), op(O::IdSelOp, F::Sub, "name", V::None)}, 2},
  /*P_LD*/    {"P_LD", Unit::Pe, 1, FI::NoMod, {op(O::PregW, F::A, "pd"), op(O::Mem, F::B, "[sb+imm]", V::Word)}, 2},
  /*P_ST*/    {"P_ST", Unit::Pe, 1, FI::NoMod, {op(O::PregR, F::A, "pv"), op(O::Mem, F::B, "[sb+imm]", V::Word)}, 2},
  /*P_LDX*/   {"P_LDX", Unit::Pe, 1, FI::NoMod, {op(O::PregW, F::A, "pd"), op(O::MemX, F::C, "[pi+sb+imm]", V::Word)}, 2},
  /*P_STX*/   {"P_STX", Unit::Pe, 1, FI::NoMod, {op(O::PregR, F::A, "pv"), op(O::MemX, F::C, "[pi+sb+imm]", V::Word)}, 2},
  /*F_BIN*/   {"F_BIN", Unit::Pe, 0, FI::NoMod, {op(O::FlagW, F::A, "fd", V::None), op(O::FlagR, F::B, "fa", V::None), op(O::FlagR, F::C, "fb", V::None)}, 3},
  /*F_UN*/    {"F_UN", Unit::Pe, 0, FI::NoMod, {op(O::FlagW, F::A, "fd", V::None), op(O::FlagR, F::B, "fa", V::None)}, 2},
  /*F_SET*/   {"F_SET", Unit::Pe, 0, FI::NoMod, {op(O::FlagW, F::A, "fd", V::None), op(O::Imm, F::ImmF, "0|1", V::None)}, 2},
  /*P_FLAG*/  {"P_FLAG", Unit::Pe, 0, FI::NoMod, {op(O::PregW, F::A, "pd", V::Word), op(O::FlagR, F::B, "fa", V::None)}, 2},
  /*EN_OPTF*/ {"EN_OPTF", Unit::Pe, 0, FI::NoMod, {op(O::FlagOpt, F::B, "[fa]", V::None)}, 1},
  /*EN_F*/    {"EN_F", Unit::Pe, 0, FI::NoMod, {op(O::FlagR, F::B, "fa", V::None)}, 1},
  /*EN_N*/    {"EN_N", Unit::Pe, 0, FI::NoMod, {op(O::Imm, F::ImmF, "levels", V::None)}, 1},
  /*X_NET*/   {"X_NET", Unit::Pe, 1, FI::NoMod, {op(O::PregW, F::A, "pd"), op(O::PregR, F::B, "pa"), op(O::DirSel, F::Sub, "dir", V::None), op(O::SregOrImm, F::C, "dist", V::Word)}, 4},
  /*R_SEND*/  {"R_SEND", Unit::Pe, 1, FI::NoMod, {op(O::PregR, F::A, "pe", V::Word), op(O::PregR, F::B, "pa"), op(O::RMem, F::C, "[pi+sb+imm]", V::Word)}, 3},
  /*R_FETCH*/ {"R_FETCH", Unit::Pe, 1, FI::NoMod, {op(O::PregW, F::A, "pd"), op(O::PregR, F::B, "pe", V::Word), op(O::RMem, F::C, "[pi+sb+imm]", V::Word)}, 3},
  /*S_RED*/   {"S_RED", Unit::Pe, 1, FI::ReduceMod, {op(O::SregW, F::A, "sd"), op(O::PregR, F::B, "pa")}, 2},
  /*S_ANY*/   {"S_ANY", Unit::Pe, 0, FI::NoMod, {op(O::SregW, F::A, "sd", V::Word), op(O::FlagR, F::B, "fa", V::None)}, 2},
  /*P_SCAN*/  {"P_SCAN", Unit::Pe, 1, FI::ReduceMod, {op(O::PregW, F::A, "pd"), op(O::PregR, F::B, "pa"), op(O::FlagOpt, F::D, "[fseg]", V::None)}, 3},
  /*S_GETP*/  {"S_GETP", Unit::Acu, 1, FI::NoMod, {op(O::SregW, F::A, "sd"), op(O::PregR, F::B, "pa"), op(O::SregR, F::D, "spe", V::Word)}, 3},
  /*S_PUTP*/  {"S_PUTP", Unit::Acu, 1, FI::NoMod, {op(O::PregW, F::A, "pd"), op(O::SregOrImm, F::C, "sx"), op(O::SregR, F::D, "spe", V::Word)}, 3},
  /*S_LDP*/   {"S_LDP", Unit::Acu, 1, FI::NoMod, {op(O::SregW, F::A, "sd"), op(O::SregR, F::D, "spe", V::Word), op(O::Mem, F::B, "[sb+imm]", V::Word)}, 3},
  /*S_STP*/   {"S_STP", Unit::Acu, 1, FI::NoMod, {op(O::SregR, F::A, "sv"), op(O::SregR, F::D, "spe", V::Word), op(O::Mem, F::B, "[sb+imm]", V::Word)}, 3},
  /*EN_NONE*/ {"EN_NONE", Unit::Pe, 0, FI::NoMod, {}, 0},
};
static_assert(sizeof(kFormats) / sizeof(kFormats[0]) == static_cast<size_t>(Format::Count),
              "one FormatInfo per Format, in enum order");

const OpInfo kOps[] = {
#define X(name, mn, fmt, types, cost, sem, doc) \
  {Opcode::name, mn, Format::fmt, types, CostClass::cost, Sem::sem, doc},
#include "isa/opcodes.def"
#undef X
};

const char* const kCostClassNames[] = {
  "add", "logic", "shift", "mul", "div", "sqrt", "transc", "cmp", "select", "move", "convert",
  "ident", "load", "store", "load_indirect", "store_indirect", "flag", "enable",
  "xnet", "xnet_copy", "xnet_pipe", "router_send", "router_fetch", "reduce", "scan",
  "global_or", "proc_access", "branch", "call", "control", "timer", "print",
};
static_assert(sizeof(kCostClassNames) / sizeof(kCostClassNames[0]) == kNumCostClasses, "");

const char* const kCondNames[] = {"eq", "ne", "lt", "le", "gt", "ge"};
const char* const kReduceNames[] = {"add", "max", "min", "and", "or", "xor", "mul"};
static_assert(sizeof(kReduceNames) / sizeof(kReduceNames[0]) == static_cast<size_t>(ReduceOp::Count), "");
const char* const kDirNames[] = {"n", "ne", "e", "se", "s", "sw", "w", "nw"};
const int kDirDx[] = {0, 1, 1, 1, 0, -1, -1, -1};
const int kDirDy[] = {-1, -1, 0, 1, 1, 1, 0, -1};
const char* const kIdNames[] = {"iproc", "ixproc", "iyproc", "nproc", "nxproc", "nyproc", "clock_hz"};
const char* const kTypeNames[] = {"i8", "u8", "i16", "u16", "i32", "u32", "i64", "u64", "f32", "f64"};

// Bit positions of the fields in word 0.
constexpr int kOpShift = 0, kOpBits = 9;
constexpr int kTShift = 9, kT2Shift = 13, kTypeBits = 4;
constexpr int kAShift = 17, kBShift = 25, kCShift = 33, kDShift = 41, kRegBits = 8;
constexpr int kKindShift = 49, kKindBits = 2;
constexpr int kSubShift = 51, kSubBits = 5;
constexpr int kUsedBits = 56;

uint64_t field(uint64_t w, int shift, int bits) { return (w >> shift) & ((uint64_t(1) << bits) - 1); }

}  // namespace

std::string_view cost_class_name(CostClass c) { return kCostClassNames[static_cast<int>(c)]; }
std::string_view cond_name(Cond c) { return kCondNames[static_cast<int>(c)]; }
std::string_view reduce_op_name(ReduceOp r) { return kReduceNames[static_cast<int>(r)]; }
bool reduce_op_is_bitwise(ReduceOp r) { return r == ReduceOp::And || r == ReduceOp::Or || r == ReduceOp::Xor; }
std::string reduce_op_list() {
  std::string s;
  for (int i = 0; i < static_cast<int>(ReduceOp::Count); ++i) s += (i ? ", " : "") + std::string(kReduceNames[i]);
  return s;
}
std::string_view dir_name(Dir d) { return kDirNames[static_cast<int>(d)]; }
std::string_view idsel_name(IdSel s) { return kIdNames[static_cast<int>(s)]; }
int dir_dx(Dir d) { return kDirDx[static_cast<int>(d)]; }
int dir_dy(Dir d) { return kDirDy[static_cast<int>(d)]; }

std::string_view type_name(DataType t) {
  int i = static_cast<int>(t);
  return i < kNumDataTypes ? kTypeNames[i] : "none";
}

bool parse_type(std::string_view s, DataType* out) {
  for (int i = 0; i < kNumDataTypes; ++i)
    if (s == kTypeNames[i]) { *out = static_cast<DataType>(i); return true; }
  return false;
}

bool Instr::operator==(const Instr& o) const {
  return op == o.op && t == o.t && t2 == o.t2 && a == o.a && b == o.b && c == o.c && d == o.d &&
         xkind == o.xkind && sub == o.sub && imm == o.imm;
}

const OpInfo& op_info(Opcode op) { return kOps[static_cast<int>(op)]; }
const FormatInfo& format_info(Format f) { return kFormats[static_cast<int>(f)]; }

std::optional<Opcode> find_mnemonic(std::string_view mnemonic) {
  static const std::unordered_map<std::string_view, Opcode> by_name = [] {
    std::unordered_map<std::string_view, Opcode> m;
    for (const OpInfo& o : kOps) m.emplace(o.mnemonic, o.op);
    return m;
  }();
  auto it = by_name.find(mnemonic);
  if (it == by_name.end()) return std::nullopt;
  return it->second;
}

EncodedInstr encode(const Instr& in) {
  EncodedInstr e;
  e.w0 = uint64_t(static_cast<uint16_t>(in.op)) << kOpShift |
         uint64_t(static_cast<uint8_t>(in.t)) << kTShift |
         uint64_t(static_cast<uint8_t>(in.t2)) << kT2Shift |
         uint64_t(in.a) << kAShift | uint64_t(in.b) << kBShift | uint64_t(in.c) << kCShift |
         uint64_t(in.d) << kDShift | uint64_t(static_cast<uint8_t>(in.xkind)) << kKindShift |
         uint64_t(in.sub) << kSubShift;
  e.w1 = static_cast<uint64_t>(in.imm);
  return e;
}

bool decode(const EncodedInstr& e, Instr* out, std::string* why) {
  if (e.w0 >> kUsedBits) { *why = "reserved bits set"; return false; }
  uint64_t op = field(e.w0, kOpShift, kOpBits);
  if (op >= static_cast<uint64_t>(kNumOpcodes)) { *why = "no such opcode " + std::to_string(op); return false; }
  Instr in;
  in.op = static_cast<Opcode>(op);
  in.t = static_cast<DataType>(field(e.w0, kTShift, kTypeBits));
  in.t2 = static_cast<DataType>(field(e.w0, kT2Shift, kTypeBits));
  in.a = field(e.w0, kAShift, kRegBits);
  in.b = field(e.w0, kBShift, kRegBits);
  in.c = field(e.w0, kCShift, kRegBits);
  in.d = field(e.w0, kDShift, kRegBits);
  in.xkind = static_cast<OperandKind>(field(e.w0, kKindShift, kKindBits));
  in.sub = field(e.w0, kSubShift, kSubBits);
  in.imm = static_cast<int64_t>(e.w1);
  std::string problem = validate(in);
  if (!problem.empty()) { *why = problem; return false; }
  *out = in;
  return true;
}

namespace {

bool type_ok(DataType t) { return static_cast<int>(t) < kNumDataTypes; }

uint8_t reg_field(const Instr& in, Field f) {
  switch (f) {
    case Field::A: return in.a;
    case Field::B: return in.b;
    case Field::C: return in.c;
    case Field::D: return in.d;
    default: return kNoReg;
  }
}

}  // namespace

RegisterUses registers_of(const Instr& in) {
  RegisterUses out;
  const FormatInfo& fmt = format_of(in.op);
  auto add = [&](RegisterUse::Class cls, uint8_t reg, unsigned count, bool written) {
    out.use[out.n++] = {cls, reg, uint8_t(count), written};
  };
  for (int k = 0; k < fmt.noperands; ++k) {
    const OperandSpec& s = fmt.operands[k];
    DataType vt = s.value == ValueRole::Data ? in.t : s.value == ValueRole::Data2 ? in.t2 : DataType::U32;
    unsigned cnt = is_wide(vt) ? 2 : 1;
    uint8_t r = reg_field(in, s.field);
    switch (s.kind) {
      case Operand::SregW: add(RegisterUse::Singular, r, cnt, true); break;
      case Operand::SregR: add(RegisterUse::Singular, r, cnt, false); break;
      case Operand::PregW: add(RegisterUse::Plural, r, cnt, true); break;
      case Operand::PregR: add(RegisterUse::Plural, r, cnt, false); break;
      case Operand::FlagW: case Operand::FlagR: case Operand::FlagOpt:
        if (r != kNoReg) add(RegisterUse::Flag, r, 1, s.kind == Operand::FlagW);
        break;
      case Operand::SregOrImm: case Operand::AnyOrImm:
        if (in.xkind == OperandKind::Sreg) add(RegisterUse::Singular, in.c, cnt, false);
        if (in.xkind == OperandKind::Preg) add(RegisterUse::Plural, in.c, cnt, false);
        break;
      case Operand::Mem: if (in.b != kNoReg) add(RegisterUse::Singular, in.b, 1, false); break;
      case Operand::MemX:
        add(RegisterUse::Plural, in.c, 1, false);
        if (in.b != kNoReg) add(RegisterUse::Singular, in.b, 1, false);
        break;
      case Operand::RMem:
        if (in.c != kNoReg) add(RegisterUse::Plural, in.c, 1, false);
        if (in.d != kNoReg) add(RegisterUse::Singular, in.d, 1, false);
        break;
      default: break;
    }
  }
  return out;
}

std::string parse_print_format(const std::string& spec, DataType t, PrintConversion* out) {
  PrintConversion pc;
  bool found = false;
  for (size_t i = 0; i < spec.size(); ++i) {
    if (spec[i] != '%') continue;
    if (i + 1 < spec.size() && spec[i + 1] == '%') { ++i; continue; }
    if (found) return "the format \"" + spec + "\" has more than one conversion";
    found = true;
    pc.start = i;
    size_t j = i + 1;
    while (j < spec.size() && std::strchr("-+ #0", spec[j])) ++j;
    auto field = [&](const char* what) -> std::string {
      size_t from = j;
      while (j < spec.size() && std::isdigit(static_cast<unsigned char>(spec[j]))) ++j;
      if (j - from > 3 || (j > from && std::stoi(spec.substr(from, j - from)) > kMaxPrintField))
        return std::string("the format \"") + spec.substr(i, j - i) + "...\" has a " + what + " over " + std::to_string(kMaxPrintField);
      return "";
    };
    if (std::string e = field("width"); !e.empty()) return e;
    if (j < spec.size() && spec[j] == '.') {
      ++j;
      if (std::string e = field("precision"); !e.empty()) return e;
    }
    if (j >= spec.size()) return "the format \"" + spec + "\" ends inside a conversion";
    pc.letter = spec[j];
    pc.end = j + 1;
    i = j;
  }
  if (!found) return "the format \"" + spec + "\" has no conversion";
  bool int_conv = std::strchr("diuxXoc", pc.letter) != nullptr, float_conv = std::strchr("feEgGaA", pc.letter) != nullptr;
  if (!int_conv && !float_conv) return std::string("the format \"") + spec + "\" has an unknown conversion '%" + pc.letter + "'";
  if (is_float(t) && !float_conv) return "the format \"" + spec + "\" does not print a " + std::string(type_name(t));
  if (!is_float(t) && !int_conv) return "the format \"" + spec + "\" does not print an integer";
  if (out) *out = pc;
  return "";
}

std::string validate(const Instr& in) {
  const OpInfo& info = op_info(in.op);
  const FormatInfo& fmt = format_info(info.format);
  std::string name = info.mnemonic;

  // Types.
  if (fmt.ntypes == 0) {
    if (in.t != DataType::None || in.t2 != DataType::None) return name + " takes no type suffix";
  } else {
    if (!type_ok(in.t)) return name + " needs a type suffix, e.g. " + name + ".i32";
    if (!(info.types & type_bit(in.t)))
      return name + " does not take type " + std::string(type_name(in.t));
    if (fmt.ntypes == 2) {
      if (!type_ok(in.t2)) return name + " needs two type suffixes (destination.source), e.g. " + name + ".f32.i32";
      if (!(info.types & type_bit(in.t2)))
        return name + " does not take source type " + std::string(type_name(in.t2));
    } else if (in.t2 != DataType::None) {
      return name + " takes one type suffix";
    }
  }

  // Modifier.
  if (fmt.modifier == FormatInfo::CondMod) {
    if (in.sub >= static_cast<int>(Cond::Count)) return name + ": no such condition";
  } else if (fmt.modifier == FormatInfo::ReduceMod) {
    if (in.sub >= static_cast<int>(ReduceOp::Count)) return name + ": no such reduction operator";
    auto r = static_cast<ReduceOp>(in.sub);
    if (reduce_op_is_bitwise(r) && is_float(in.t))
      return name + "." + std::string(reduce_op_name(r)) + " needs an integer type";
  }

  // Fields: each register field the format uses holds a register (or none where optional);
  // every field it does not use is empty, so that each instruction has one encoding.
  bool used[4] = {false, false, false, false};
  bool uses_sub = fmt.modifier != FormatInfo::NoMod, uses_imm = false, uses_kind = false;
  auto need = [&](Field f, bool optional) -> std::string {
    int i = static_cast<int>(f);
    used[i] = true;
    if (!optional && reg_field(in, f) == kNoReg) return name + ": missing register operand";
    return "";
  };
  for (int k = 0; k < fmt.noperands; ++k) {
    const OperandSpec& s = fmt.operands[k];
    std::string e;
    switch (s.kind) {
      case Operand::SregW: case Operand::SregR: case Operand::PregW: case Operand::PregR:
      case Operand::FlagW: case Operand::FlagR:
        e = need(s.field, false); break;
      case Operand::FlagOpt: e = need(s.field, true); break;
      case Operand::SregOrImm:
        uses_kind = true;
        if (in.xkind == OperandKind::Sreg) { e = need(s.field, false); }
        else if (in.xkind == OperandKind::Imm) { used[static_cast<int>(s.field)] = true; uses_imm = true;
          if (in.c != kNoReg) e = name + ": an immediate operand leaves its register field empty"; }
        else e = name + ": operand " + s.role + " must be a singular register or an immediate";
        break;
      case Operand::AnyOrImm:
        uses_kind = true;
        if (in.xkind == OperandKind::Preg || in.xkind == OperandKind::Sreg) { e = need(s.field, false); }
        else if (in.xkind == OperandKind::Imm) { used[static_cast<int>(s.field)] = true; uses_imm = true;
          if (in.c != kNoReg) e = name + ": an immediate operand leaves its register field empty"; }
        else e = name + ": operand " + s.role + " must be a register or an immediate";
        break;
      case Operand::Mem: e = need(Field::B, true); uses_imm = true; break;
      case Operand::MemX: e = need(Field::C, false); if (e.empty()) e = need(Field::B, true); uses_imm = true; break;
      case Operand::RMem: e = need(Field::C, true); if (e.empty()) e = need(Field::D, true); uses_imm = true; break;
      case Operand::DirSel:
        uses_sub = true;
        if (in.sub >= static_cast<int>(Dir::Count)) e = name + ": no such X-net direction";
        break;
      case Operand::IdSelOp: {
        uses_sub = true;
        bool plural = fmt.unit == Unit::Pe;
        auto sel = static_cast<IdSel>(in.sub);
        bool ok = plural ? (sel == IdSel::Iproc || sel == IdSel::Ixproc || sel == IdSel::Iyproc)
                         : (sel == IdSel::Nproc || sel == IdSel::Nxproc || sel == IdSel::Nyproc || sel == IdSel::ClockHz);
        if (in.sub >= static_cast<int>(IdSel::Count) || !ok)
          e = name + (plural ? ": expected iproc, ixproc or iyproc" : ": expected nproc, nxproc, nyproc or clock_hz");
        break;
      }
      case Operand::Label: case Operand::Str:
        uses_imm = true;
        if (in.imm < 0) e = name + ": negative address";
        break;
      case Operand::Imm: uses_imm = true; break;
    }
    if (!e.empty()) return e;
  }
  if (in.op == Opcode::FSET && in.imm != 0 && in.imm != 1) return "fset takes 0 or 1";
  if (in.op == Opcode::ENCLR && (in.imm < 0 || in.imm > 255)) return "enclr takes 0 to 255 levels";
  if (in.op == Opcode::XFETCH || in.op == Opcode::XSEND || in.op == Opcode::XSENDC ||
      in.op == Opcode::XFETCHP || in.op == Opcode::XSENDP) {
    if (in.xkind == OperandKind::Imm && (in.imm < 0 || in.imm > 0xffff)) return name + ": distance out of range (0..65535)";
  }
  for (int i = 0; i < 4; ++i) {
    uint8_t r = i == 0 ? in.a : i == 1 ? in.b : i == 2 ? in.c : in.d;
    if (!used[i] && r != kNoReg) return name + ": unused register field set";
  }
  if (!uses_sub && in.sub != 0) return name + ": unused modifier field set";
  if (!uses_imm && in.imm != 0) return name + ": unused immediate set";
  if (!uses_kind && in.xkind != OperandKind::None) return name + ": unused operand-kind field set";

  // 64-bit values live in even/odd register pairs.
  for (int k = 0; k < fmt.noperands; ++k) {
    const OperandSpec& s = fmt.operands[k];
    DataType vt = s.value == ValueRole::Data ? in.t : s.value == ValueRole::Data2 ? in.t2 : DataType::None;
    if (!is_wide(vt)) continue;
    bool is_reg = s.kind == Operand::SregW || s.kind == Operand::SregR || s.kind == Operand::PregW ||
                  s.kind == Operand::PregR ||
                  ((s.kind == Operand::SregOrImm || s.kind == Operand::AnyOrImm) && in.xkind != OperandKind::Imm);
    if (!is_reg) continue;
    uint8_t r = reg_field(in, s.field);
    if (r != kNoReg && (r & 1))
      return name + ": a " + std::string(type_name(vt)) + " value needs an even register (a pair), not register " + std::to_string(r);
  }
  return "";
}

std::string full_mnemonic(const Instr& in) {
  const OpInfo& info = op_info(in.op);
  const FormatInfo& fmt = format_info(info.format);
  std::string s = info.mnemonic;
  if (fmt.modifier == FormatInfo::CondMod) { s += "."; s += cond_name(static_cast<Cond>(in.sub)); }
  if (fmt.modifier == FormatInfo::ReduceMod) { s += "."; s += reduce_op_name(static_cast<ReduceOp>(in.sub)); }
  if (fmt.ntypes >= 1) { s += "."; s += type_name(in.t); }
  if (fmt.ntypes == 2) { s += "."; s += type_name(in.t2); }
  return s;
}

}  // namespace mpsim::isa
