// --check-bounds: an instruction compiled to reach an array through a variable index
// (isa::Program::arrays) must stay inside it. The check is the simulator's, not the machine's:
// it adds no instruction and costs no cycle, so a run's timing and statistics are the same with
// it and without. It reads the state the instruction is about to use (the ACU's registers, the
// PEs' index registers and enable bits) and throws the fault that names the array, its size, the
// index and the PE; AcuCore adds the source position.
#pragma once

#include <cstdint>
#include <vector>

#include "isa/program.h"
#include "sim/pe/pe_array.h"
#include "sim/timing/machine_model.h"

namespace mpsim {

class ArrayBoundsCheck {
 public:
  // Refuses (UserError) an array whose base register the machine does not have.
  ArrayBoundsCheck(const isa::Program& prog, const MachineModel& m);

  // The array the instruction at pc reaches, or null: the fast path's only question.
  const isa::ArrayAccess* at(uint32_t pc) const {
    const uint32_t k = index_[pc];
    return k ? &prog_.arrays[k - 1] : nullptr;
  }
  // Whether the check reads plural registers (an indirect or router address): then the PE state
  // must be what the instructions before it made it.
  static bool reads_plural_registers(const isa::Instr& in);
  // Throws PeFault (a PE's index) or MachineFault (the ACU's, or proc[]'s) when the address the
  // instruction is about to use lies outside the array; disabled PEs access nothing.
  void check(const isa::Instr& in, const isa::ArrayAccess& a, const uint32_t* sregs, const PeArrayCore& pe) const;

 private:
  const isa::Program& prog_;
  std::vector<uint32_t> index_;  // per pc: 1 + the index into prog_.arrays, or 0
};

}  // namespace mpsim
