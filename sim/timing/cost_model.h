// Cycles per instruction on a machine model. Plain C++ (no SystemC) so that the compiler's
// listings can print costs and a saved run can be re-costed under other parameters.
//
// What a run counts is a multiset of CostKeys; the cost of a run is the sum of cycles(key) over
// it plus the router operations (priced from their rounds). Changing a cost parameter and
// summing again gives the run's time under the new model without simulating it again.
#pragma once

#include <cstdint>
#include <string>

#include "isa/isa.h"
#include "sim/timing/machine_model.h"

namespace mpsim {

// Where the cycles go, for the "ACU vs PE vs X-net vs router" breakdown.
enum class Area : uint8_t { Acu, PeAlu, PeMemory, Xnet, Router, Global, Count };
constexpr int kNumAreas = static_cast<int>(Area::Count);
const char* area_name(Area a);
Area area_of(isa::Opcode op);

// The part of an instruction its cost depends on. aux: the X-net distance; for reductions and
// scans, the operator (isa::ReduceOp).
struct CostKey {
  isa::Opcode op = isa::Opcode::NOP;
  isa::DataType t = isa::DataType::None, t2 = isa::DataType::None;
  isa::OperandKind xkind = isa::OperandKind::None;
  uint32_t aux = 0;

  // The key of an instruction; an X-net distance given as an immediate becomes aux.
  static CostKey of(const isa::Instr& in);
  static CostKey of(const isa::Instr& in, uint32_t aux) { return {in.op, in.t, in.t2, in.xkind, aux}; }
  bool operator<(const CostKey& o) const;
  bool operator==(const CostKey& o) const;
};

class CostModel {
 public:
  explicit CostModel(const MachineModel& m);

  // Cycles of an instruction. For router operations this is only the issue cost; the router's
  // rounds come from RouterNetwork::resolve. For X-net instructions aux is the distance. For a
  // plural load or store it is the memory unit's service with every PE active (memory_service).
  uint64_t cycles(const CostKey& k) const;
  uint64_t cycles(const isa::Instr& in) const { return cycles(CostKey::of(in)); }

  // True when the cost depends on run-time values beyond the key (the router; an X-net
  // distance held in a register is resolved into aux at run time).
  static bool is_dynamic(const isa::Instr& in);

  // Cycles a memory path is busy serving one plural load or store when `active` of its PEs
  // request (the busiest path sets the instruction's time: all paths work at once).
  uint64_t memory_service(isa::CostClass c, isa::DataType t, uint32_t active) const;
  // PEs that share one memory path.
  uint32_t pes_per_path() const;

  // ALU-width steps of an integer operation of this many bits.
  uint32_t steps(unsigned bits) const;
  const MachineModel& model() const { return m_; }

 private:
  uint64_t pe_compute(isa::CostClass c, isa::DataType t, isa::DataType t2) const;
  uint64_t acu_compute(isa::CostClass c, isa::DataType t, isa::DataType t2) const;
  uint64_t xnet(isa::CostClass c, isa::DataType t, uint32_t distance) const;

  MachineModel m_;
  uint32_t levels_;  // ceil(log2(nproc)): depth of the reduction and OR trees
};

}  // namespace mpsim
