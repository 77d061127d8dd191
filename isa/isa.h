// The instruction set: opcodes, formats, decoded instructions and their binary encoding, all
// generated from isa/opcodes.def. Knows nothing of SystemC or of costs.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "isa/types.h"

namespace mpsim::isa {

enum class Opcode : uint16_t {
#define X(name, mn, fmt, types, cost, sem, doc) name,
#include "isa/opcodes.def"
#undef X
  Count
};
constexpr int kNumOpcodes = static_cast<int>(Opcode::Count);

// How an instruction's operands are written and which fields hold them.
enum class Format : uint8_t {
  S_BIN, S_UN, S_CMP, S_SEL, S_CVT, S_ID, S_LD, S_ST, BR, BRC, NONE, S_RD, STRING, S_PRINTV,
  P_BIN, P_UN, P_CMP, P_SEL, P_CVT, P_ID, P_LD, P_ST, P_LDX, P_STX,
  F_BIN, F_UN, F_SET, P_FLAG, EN_OPTF, EN_F, EN_N, X_NET, R_SEND, R_FETCH,
  S_RED, S_ANY, P_SCAN, S_GETP, S_PUTP, S_LDP, S_STP, EN_NONE,
  Count
};

// What the timing model charges an instruction for; with the unit (ACU or PE) and the data type
// it selects a cost parameter in the machine model.
enum class CostClass : uint8_t {
  Add, Logic, Shift, Mul, Div, Sqrt, Transc, Cmp, Select, Move, Convert, Ident,
  Load, Store, LoadIndirect, StoreIndirect, Flag, Enable,
  Xnet, XnetCopy, XnetPipe, RouterSend, RouterFetch, Reduce, Scan, GlobalOr, ProcAccess,
  Branch, Call, Control, Timer, Print,
  Count
};
constexpr int kNumCostClasses = static_cast<int>(CostClass::Count);
std::string_view cost_class_name(CostClass c);

enum class Unit : uint8_t { Acu, Pe };

// The functor in isa/semantics.h that computes the instruction's value, or Special.
enum class Sem : uint8_t {
  Add, Sub, Mul, Div, Rem, Min, Max, And, Or, Xor, Shl, Shr, Neg, Abs, Not, Mov, Sqrt, Sin, Cos,
  Cmp, Sel, Cvt, Rnd, Flr, Special
};

// The kind of a source operand that may be a register or an immediate.
enum class OperandKind : uint8_t { Preg = 0, Sreg = 1, Imm = 2, None = 3 };

// Modifiers written in the mnemonic: pcmp.lt.i32, sred.add.f32.
enum class Cond : uint8_t { Eq, Ne, Lt, Le, Gt, Ge, Count };
enum class ReduceOp : uint8_t { Add, Max, Min, And, Or, Xor, Mul, Count };
// X-net directions, clockwise from north; (dx, dy) with y growing southwards (row index).
enum class Dir : uint8_t { N, NE, E, SE, S, SW, W, NW, Count };
// Identity selectors: plural (iproc, ixproc, iyproc) and singular (nproc, nxproc, nyproc, clock_hz).
enum class IdSel : uint8_t { Iproc, Ixproc, Iyproc, Nproc, Nxproc, Nyproc, ClockHz, Count };

std::string_view cond_name(Cond);
std::string_view reduce_op_name(ReduceOp);
// The bitwise reduction operators (and, or, xor) take integer types only.
bool reduce_op_is_bitwise(ReduceOp);
// "add, max, min, and, or, xor, mul": the operators by name, for messages and the reference page.
std::string reduce_op_list();
std::string_view dir_name(Dir);
std::string_view idsel_name(IdSel);
int dir_dx(Dir);
int dir_dy(Dir);

constexpr uint8_t kNoReg = 0xff;

// A decoded instruction. Field use is fixed by the format (see kFormats in isa.cpp).
struct Instr {
  Opcode op = Opcode::NOP;
  DataType t = DataType::None;   // operand type (for conversions: destination type)
  DataType t2 = DataType::None;  // conversions: source type
  uint8_t a = kNoReg, b = kNoReg, c = kNoReg, d = kNoReg;
  OperandKind xkind = OperandKind::None;  // the register-or-immediate operand
  uint8_t sub = 0;                         // Cond, ReduceOp, Dir or IdSel
  int64_t imm = 0;  // immediate (raw bits of the operand type), address, label or string index

  bool operator==(const Instr& o) const;
  bool operator!=(const Instr& o) const { return !(*this == o); }
};

// Operand classes as written in assembly.
enum class Operand : uint8_t {
  SregW, SregR,      // singular register written / read
  PregW, PregR,      // plural register written / read
  FlagW, FlagR,      // flag register written / read
  FlagOpt,           // optional flag (enpush, pscan segments)
  SregOrImm,         // singular register or immediate (xkind)
  AnyOrImm,          // plural register, singular register (broadcast) or immediate (xkind)
  Mem,               // [sb + imm]        direct address: sb optional
  MemX,              // [pi + sb + imm]   indirect address: pi required, sb optional
  RMem,              // [pi + sb + imm]   router address: pi and sb optional
  DirSel, IdSelOp, Label, Str, Imm,
};
// Register fields by operand: most operands name one field; Mem uses B (sb) and the immediate,
// MemX uses C (pi), B (sb) and the immediate, RMem uses C (pi), D (sb) and the immediate.
enum class Field : uint8_t { A, B, C, D, Sub, ImmF, None };

// What a register operand holds: a value of the instruction's type, of its second (source)
// type, or a 32-bit word (address, PE number, distance, truth value).
enum class ValueRole : uint8_t { Data, Data2, Word, None };

struct OperandSpec {
  Operand kind;
  Field field;
  const char* role;   // name in the reference page: "sd", "pa", "dist"
  ValueRole value = ValueRole::Data;
};

struct FormatInfo {
  const char* name;
  Unit unit;
  int ntypes;          // type suffixes in the mnemonic: 0, 1 or 2 (conversions)
  enum Modifier : uint8_t { NoMod, CondMod, ReduceMod } modifier;
  std::array<OperandSpec, 4> operands;
  int noperands;
};

struct OpInfo {
  Opcode op;
  const char* mnemonic;
  Format format;
  uint32_t types;  // TypeSet
  CostClass cost;
  Sem sem;
  const char* summary;
};

const OpInfo& op_info(Opcode op);
const FormatInfo& format_info(Format f);
inline const FormatInfo& format_of(Opcode op) { return format_info(op_info(op).format); }
inline Unit unit_of(Opcode op) { return format_of(op).unit; }
std::optional<Opcode> find_mnemonic(std::string_view mnemonic);  // base mnemonic, no suffixes

// Binary encoding: two 64-bit words per instruction, word 0 the fields, word 1 the immediate.
struct EncodedInstr {
  uint64_t w0 = 0, w1 = 0;
  bool operator==(const EncodedInstr& o) const { return w0 == o.w0 && w1 == o.w1; }
};
EncodedInstr encode(const Instr& in);
// Returns false (with a reason) for words that no instruction encodes.
bool decode(const EncodedInstr& e, Instr* out, std::string* why);

// Checks what the encoding cannot: types allowed by the operation, required fields present,
// register pairs even for 64-bit types, modifier values in range. Returns an empty string when
// the instruction is well formed.
std::string validate(const Instr& in);

// printv's format: exactly one conversion of the register's kind (integer or float), with
// flags, a width and a precision of at most kMaxPrintField each, and any literal text around it.
// Returns "" when well formed, else why not.
constexpr int kMaxPrintField = 100;
struct PrintConversion {
  size_t start = 0, end = 0;  // the conversion is spec[start, end): '%' up to its letter
  char letter = 0;
};
std::string parse_print_format(const std::string& spec, DataType t, PrintConversion* out = nullptr);

// The instruction's full mnemonic with its suffixes: "pcmp.lt.i32".
std::string full_mnemonic(const Instr& in);

// The registers an instruction names, each with how many consecutive registers it occupies (2
// for a 64-bit value) and whether it is written: what range checks and the timing model's
// register scoreboard read, from the format table.
struct RegisterUse {
  enum Class : uint8_t { Singular, Plural, Flag } cls;
  uint8_t reg;
  uint8_t count;
  bool written;
};
struct RegisterUses {
  std::array<RegisterUse, 6> use{};
  int n = 0;
  const RegisterUse* begin() const { return use.data(); }
  const RegisterUse* end() const { return use.data() + n; }
};
RegisterUses registers_of(const Instr& in);

}  // namespace mpsim::isa
