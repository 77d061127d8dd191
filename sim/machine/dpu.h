// The data-parallel unit without SystemC: the PE array, X-net and router cores, and a plain
// loop around the ACU. Tests and tools that run many programs in one process use this; `mpsim`
// runs the same cores inside the SystemC model (machine.h). Both give identical results.
#pragma once

#include <memory>

#include "sim/acu/acu.h"

namespace mpsim {

// How often a run loop reports its progress, in instructions: a counter test per instruction,
// and a call (which reads a clock) only every 1024 of them, a few thousand times a second.
constexpr uint64_t kProgressStride = 1024;

// The state a run works on, shared by the plain and the SystemC machine.
struct DpuCores {
  explicit DpuCores(const MachineModel& m) : pe(m), xnet(pe), router(pe, m.router) {}
  PeArrayCore pe;
  XnetCore xnet;
  RouterCore router;
};

// DpuUnits bound straight to the cores.
class DirectUnits : public DpuUnits {
 public:
  explicit DirectUnits(DpuCores& c) : c_(c) {}
  void plural(const isa::Instr& in, const uint32_t* s) override { c_.pe.execute(in, s); }
  void plural_batch(const PeOp* ops, size_t count, bool enables) override { c_.pe.run_batch(ops, count, enables); }
  uint64_t reduce(const isa::Instr& in) override { return c_.pe.reduce(in); }
  bool any_active() override { return c_.pe.active_count() > 0; }
  bool any_flag(unsigned f) override { return c_.pe.any_flag(f); }
  uint32_t active_count() override { return c_.pe.active_count(); }
  XnetResult xnet(const isa::Instr& in, const uint32_t* s) override { return c_.xnet.execute(in, s); }
  RouterOpRecord router(const isa::Instr& in, const uint32_t* s, Fidelity f) override { return c_.router.execute(in, s, f); }
  PeArrayCore& pe_state() override { return c_.pe; }

 private:
  DpuCores& c_;
};

}  // namespace mpsim
