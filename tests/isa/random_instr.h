// Random well-formed instructions of a given opcode, for encoding and round-trip tests.
#pragma once

#include <random>

#include "isa/isa.h"
#include "isa/semantics.h"

namespace mpsim::isa {

inline Instr random_valid_instr(Opcode op, std::mt19937_64& rng, int registers = 48) {
  const OpInfo& info = op_info(op);
  const FormatInfo& fmt = format_info(info.format);
  auto pick = [&](int n) { return int(rng() % uint64_t(n)); };
  Instr in;
  in.op = op;
  std::vector<DataType> types;
  for (int t = 0; t < kNumDataTypes; ++t) if (info.types & (1u << t)) types.push_back(DataType(t));
  if (fmt.ntypes >= 1) in.t = types[pick(int(types.size()))];
  if (fmt.ntypes == 2) in.t2 = types[pick(int(types.size()))];
  if (fmt.modifier == FormatInfo::CondMod) in.sub = uint8_t(pick(int(Cond::Count)));
  if (fmt.modifier == FormatInfo::ReduceMod) {
    std::vector<uint8_t> ops;  // the bitwise operators take integers only
    for (int r = 0; r < int(ReduceOp::Count); ++r)
      if (!is_float(in.t) || !reduce_op_is_bitwise(ReduceOp(r))) ops.push_back(uint8_t(r));
    in.sub = ops[pick(int(ops.size()))];
  }
  auto reg_for = [&](ValueRole role) -> uint8_t {
    DataType vt = role == ValueRole::Data ? in.t : role == ValueRole::Data2 ? in.t2 : DataType::U32;
    int r = pick(registers - 1);
    if (is_wide(vt)) r &= ~1;
    return uint8_t(r);
  };
  auto set = [&](Field f, uint8_t v) {
    if (f == Field::A) in.a = v; else if (f == Field::B) in.b = v; else if (f == Field::C) in.c = v; else if (f == Field::D) in.d = v;
  };
  auto random_imm = [&](DataType vt) -> int64_t {
    if (vt == DataType::F32) return to_imm(float(std::uniform_real_distribution<double>(-1e6, 1e6)(rng)));
    if (vt == DataType::F64) return to_imm(std::uniform_real_distribution<double>(-1e12, 1e12)(rng));
    return with_type(vt == DataType::None ? DataType::U32 : vt, [&](auto z) -> int64_t { using T = decltype(z); return to_imm(static_cast<T>(rng())); });
  };
  for (int k = 0; k < fmt.noperands; ++k) {
    const OperandSpec& s = fmt.operands[k];
    switch (s.kind) {
      case Operand::SregW: case Operand::SregR: case Operand::PregW: case Operand::PregR:
        set(s.field, reg_for(s.value)); break;
      case Operand::FlagW: case Operand::FlagR: set(s.field, uint8_t(pick(16))); break;
      case Operand::FlagOpt: if (pick(2)) set(s.field, uint8_t(pick(16))); break;
      case Operand::SregOrImm: case Operand::AnyOrImm: {
        int kinds = s.kind == Operand::AnyOrImm ? 3 : 2;
        int k2 = pick(kinds);
        if (s.kind == Operand::SregOrImm) k2 += 1;  // Sreg or Imm
        if (k2 >= 3) k2 = 2;
        in.xkind = OperandKind(k2);
        DataType vt = s.value == ValueRole::Data ? in.t : s.value == ValueRole::Data2 ? in.t2 : DataType::U32;
        if (in.xkind == OperandKind::Imm) {
          in.imm = s.value == ValueRole::Word ? int64_t(pick(200)) : random_imm(vt);
        } else {
          in.c = reg_for(s.value);
        }
        break;
      }
      case Operand::Mem: if (pick(2)) in.b = uint8_t(pick(registers)); in.imm = int64_t(pick(4096)) * 8; break;
      case Operand::MemX: in.c = uint8_t(pick(registers)); if (pick(2)) in.b = uint8_t(pick(registers)); in.imm = int64_t(pick(4096)) * 8; break;
      case Operand::RMem: if (pick(2)) in.c = uint8_t(pick(registers)); if (pick(2)) in.d = uint8_t(pick(registers)); in.imm = int64_t(pick(4096)) * 8; break;
      case Operand::DirSel: in.sub = uint8_t(pick(int(Dir::Count))); break;
      case Operand::IdSelOp: in.sub = uint8_t(fmt.unit == Unit::Pe ? pick(3) : 3 + pick(4)); break;
      case Operand::Label: in.imm = pick(10); break;
      case Operand::Str: in.imm = 0; break;
      case Operand::Imm: in.imm = op == Opcode::FSET ? pick(2) : 1 + pick(5); break;
    }
  }
  return in;
}

}  // namespace mpsim::isa
