#include "sim/timing/cost_model.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace mpsim {

using isa::CostClass;
using isa::DataType;
using isa::Opcode;

const char* area_name(Area a) {
  static const char* names[] = {"acu", "pe_alu", "pe_memory", "xnet", "router", "global"};
  return names[static_cast<int>(a)];
}

Area area_of(Opcode op) {
  const isa::OpInfo& info = isa::op_info(op);
  switch (info.cost) {
    case CostClass::Load: case CostClass::Store: case CostClass::LoadIndirect: case CostClass::StoreIndirect:
      return isa::unit_of(op) == isa::Unit::Pe ? Area::PeMemory : Area::Acu;
    case CostClass::Xnet: case CostClass::XnetCopy: case CostClass::XnetPipe: return Area::Xnet;
    case CostClass::RouterSend: case CostClass::RouterFetch: return Area::Router;
    case CostClass::Reduce: case CostClass::Scan: case CostClass::GlobalOr: case CostClass::ProcAccess: return Area::Global;
    default: return isa::unit_of(op) == isa::Unit::Pe ? Area::PeAlu : Area::Acu;
  }
}

CostKey CostKey::of(const isa::Instr& in) {
  CostClass c = isa::op_info(in.op).cost;
  bool xn = c == CostClass::Xnet || c == CostClass::XnetCopy || c == CostClass::XnetPipe;
  // A reduction's or scan's operator decides its cost (a product multiplies at every level).
  if (c == CostClass::Reduce || c == CostClass::Scan) return of(in, in.sub);
  return of(in, xn && in.xkind == isa::OperandKind::Imm ? uint32_t(in.imm) : 0);
}

bool CostKey::operator<(const CostKey& o) const {
  return std::tie(op, t, t2, xkind, aux) < std::tie(o.op, o.t, o.t2, o.xkind, o.aux);
}
bool CostKey::operator==(const CostKey& o) const {
  return op == o.op && t == o.t && t2 == o.t2 && xkind == o.xkind && aux == o.aux;
}

CostModel::CostModel(const MachineModel& m) : m_(m) {
  levels_ = 0;
  while ((uint64_t(1) << levels_) < m.npe()) ++levels_;
}

uint32_t CostModel::steps(unsigned bits) const { return (bits + m_.pe.alu_bits - 1) / m_.pe.alu_bits; }

bool CostModel::is_dynamic(const isa::Instr& in) {
  CostClass c = isa::op_info(in.op).cost;
  if (c == CostClass::RouterSend || c == CostClass::RouterFetch) return true;
  bool xn = c == CostClass::Xnet || c == CostClass::XnetCopy || c == CostClass::XnetPipe;
  return xn && in.xkind == isa::OperandKind::Sreg;
}

// Integer work scales with the ALU width; floats are priced per operation by the model, scaled
// from its peak-rate figures.
uint64_t CostModel::pe_compute(CostClass c, DataType t, DataType t2) const {
  const PeCosts& p = m_.pe_cost;
  unsigned w = t == DataType::None ? 32 : isa::width_bits(t);
  bool f = isa::is_float(t), f64 = t == DataType::F64;
  uint64_t s = steps(w);
  auto fl = [&](uint32_t peak) { return uint64_t(std::llround(double(peak) * p.float_over_peak)); };
  switch (c) {
    case CostClass::Add: case CostClass::Cmp:
      return f ? fl(f64 ? p.f64_add : p.f32_add) : s * p.alu_step;
    case CostClass::Logic: case CostClass::Select: case CostClass::Move: case CostClass::Ident:
      return s * p.alu_step;
    case CostClass::Shift: return s * p.shift_step;
    case CostClass::Mul: return f ? fl(f64 ? p.f64_mul : p.f32_mul) : s * s * p.mul_step;
    case CostClass::Div: return f ? fl(f64 ? p.f64_div : p.f32_div) : uint64_t(w) * s * p.div_step;
    case CostClass::Sqrt: return fl(f64 ? p.f64_sqrt : p.f32_sqrt);
    case CostClass::Convert: {
      bool any64 = t == DataType::F64 || t2 == DataType::F64;
      if (f || isa::is_float(t2)) return fl(any64 ? p.f64_convert : p.f32_convert);
      return uint64_t(steps(std::max(w, isa::width_bits(t2)))) * p.alu_step;
    }
    case CostClass::Flag: return p.flag_op;
    case CostClass::Enable: return p.enable_op;
    default: return 0;
  }
}

uint64_t CostModel::acu_compute(CostClass c, DataType t, DataType t2) const {
  const AcuCosts& a = m_.acu_cost;
  bool f = isa::is_float(t);
  switch (c) {
    case CostClass::Add: case CostClass::Cmp: return f ? a.float_add : a.alu;
    case CostClass::Logic: case CostClass::Shift: case CostClass::Select: case CostClass::Move: case CostClass::Ident:
      return a.alu;
    case CostClass::Mul: return f ? a.float_mul : a.mul;
    case CostClass::Div: return f ? a.float_div : a.div;
    case CostClass::Sqrt: return a.float_sqrt;
    case CostClass::Transc: return a.transcendental;
    case CostClass::Convert: return f || isa::is_float(t2) ? a.float_add : a.alu;
    case CostClass::Load: return a.load;
    case CostClass::Store: return a.store;
    case CostClass::Branch: return a.branch;
    case CostClass::Call: return a.call;
    case CostClass::Control: return a.control;
    case CostClass::Timer: return a.timer;
    case CostClass::Print: return a.print;
    case CostClass::ProcAccess: return a.proc_access;
    default: return 0;
  }
}

uint32_t CostModel::pes_per_path() const { return m_.cluster_width * m_.cluster_height * m_.mem.clusters_per_path; }

// The polling network grants the requesting PEs of a path one at a time; each moves its bytes in
// path-width transfers. A direct access reads the same address of every PE, which the
// PE-interleaved cluster memory holds in one DRAM row; per-PE addresses open a row each.
uint64_t CostModel::memory_service(CostClass c, DataType t, uint32_t active) const {
  const MemCosts& mc = m_.mem;
  if (active == 0) return 0;
  uint64_t transfer = uint64_t((isa::width_bits(t) + mc.path_bits - 1) / mc.path_bits) * mc.access_cycles;
  if (c == CostClass::LoadIndirect || c == CostClass::StoreIndirect) return active * (mc.row_open_cycles + transfer);
  return mc.row_open_cycles + active * transfer;
}

uint64_t CostModel::xnet(CostClass c, DataType t, uint32_t distance) const {
  const XnetCosts& x = m_.xnet;
  uint64_t hop = c == CostClass::XnetCopy ? x.copy_hop_cycles : c == CostClass::XnetPipe ? x.pipe_hop_cycles : x.hop_cycles;
  uint64_t further = distance > 1 ? distance - 1 : 0;
  return x.setup_cycles + uint64_t(isa::width_bits(t)) * x.cycles_per_bit + further * hop;
}

uint64_t CostModel::cycles(const CostKey& k) const {
  const isa::OpInfo& info = isa::op_info(k.op);
  const isa::FormatInfo& fmt = isa::format_info(info.format);
  CostClass c = info.cost;
  const GlobalCosts& g = m_.global;
  unsigned w = k.t == DataType::None ? 32 : isa::width_bits(k.t);
  switch (c) {
    case CostClass::Reduce: case CostClass::Scan: {
      // The tree combines add, max, min and the bitwise operators bit-serially as the operand
      // streams through a level; a product cannot be formed that way, so each level also
      // multiplies on the PEs (a scan's up and down sweeps: twice).
      bool scan = c == CostClass::Scan;
      uint64_t per_level = scan ? g.scan_level_cycles + uint64_t(w) * g.scan_cycles_per_bit
                                : g.reduce_level_cycles + uint64_t(w) * g.reduce_cycles_per_bit;
      if (isa::ReduceOp(k.aux) == isa::ReduceOp::Mul) per_level += (scan ? 2 : 1) * pe_compute(CostClass::Mul, k.t, k.t2);
      return m_.pe_cost.issue + (scan ? g.scan_setup : g.reduce_setup) + uint64_t(levels_) * per_level;
    }
    case CostClass::GlobalOr: {
      uint64_t tree = g.globalor_setup + uint64_t(levels_) * g.globalor_level_cycles;
      return fmt.unit == isa::Unit::Acu || k.op == Opcode::BANY || k.op == Opcode::BNONE ? tree + m_.acu_cost.branch
                                                                                          : m_.pe_cost.issue + tree;
    }
    case CostClass::ProcAccess: return m_.acu_cost.proc_access;
    case CostClass::RouterSend: case CostClass::RouterFetch: return m_.pe_cost.issue;
    case CostClass::Xnet: case CostClass::XnetCopy: case CostClass::XnetPipe:
      return m_.pe_cost.issue + xnet(c, k.t, k.aux);
    case CostClass::Load: case CostClass::Store: case CostClass::LoadIndirect: case CostClass::StoreIndirect:
      if (fmt.unit == isa::Unit::Pe) return memory_service(c, k.t, pes_per_path());
      return acu_compute(c, k.t, k.t2);
    default: break;
  }
  if (fmt.unit == isa::Unit::Acu) return acu_compute(c, k.t, k.t2);
  uint64_t cyc = m_.pe_cost.issue + pe_compute(c, k.t, k.t2);
  bool takes_x = fmt.noperands > 0 && std::any_of(fmt.operands.begin(), fmt.operands.begin() + fmt.noperands,
                                                    [](const isa::OperandSpec& s) { return s.kind == isa::Operand::AnyOrImm; });
  if (takes_x && (k.xkind == isa::OperandKind::Sreg || k.xkind == isa::OperandKind::Imm)) cyc += m_.pe_cost.broadcast;
  return cyc;
}

}  // namespace mpsim
