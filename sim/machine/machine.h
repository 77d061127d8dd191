// The SystemC model of the machine: modules Acu, PeArray, MemoryUnits, Xnet and Router, wired by
// a top Machine from a machine model. The Acu's thread runs the instruction stream: plural work
// goes through ports to the PeArray, Xnet and Router modules, which run it on the shared
// structure-of-arrays state (DpuCores); the schedule (DpuTiming) says when each unit is busy.
// The array, the memory units and the router are processes (UnitTimeline) that occupy those
// intervals in simulated time (when a VCD records them); the Acu thread runs ahead of SystemC
// time by up to a quantum and, with a VCD, where the schedule makes it wait for a unit, waits for
// that unit's event. No module per PE:
// the PE array is one module with loops inside, the memory units of all clusters one process.
#pragma once

#include <systemc>

#include <array>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/machine/dpu.h"

namespace mpsim {

// One unit's timeline as a process: it takes the busy intervals the schedule hands it, in
// order, and is busy through each (signals for the VCD; `edge` at every start and end).
class UnitTimeline : public sc_core::sc_module {
 public:
  SC_HAS_PROCESS(UnitTimeline);
  UnitTimeline(sc_core::sc_module_name name, sc_core::sc_time period);
  void push(uint64_t start, uint64_t end, uint32_t pc);
  uint64_t now_cycles() const;
  sc_core::sc_event edge;
  sc_core::sc_signal<bool> busy{"busy"};
  sc_core::sc_signal<uint32_t> pc{"pc"}, queued{"queued"};

 private:
  struct Interval { uint64_t start, end; uint32_t pc; };
  void run();
  void show_queue();  // the one writer of `queued`: pushes and takes both change it
  sc_core::sc_time period_;
  sc_core::sc_event pushed_, queue_changed_;
  std::deque<Interval> queue_;
};

// A coded signal's names as text in the VCD: a vector of 8 bits a character holding the name as a
// Verilog string does (the last character in the low byte, NUL bytes before the first), which
// GTKWave shows as text in its ASCII data format and any other viewer as a number. A name longer
// than kMaxChars shows its first kMaxChars characters.
class VcdText {
 public:
  static constexpr size_t kMaxChars = 40;
  explicit VcdText(const std::vector<std::string>& names);
  sc_dt::sc_bv_base& value() { return *value_; }  // what sc_trace follows
  void show(uint32_t code);                       // a code past the names shows "?"
 private:
  std::vector<sc_dt::sc_bv_base> texts_;
  std::unique_ptr<sc_dt::sc_bv_base> value_;
  uint32_t shown_ = ~0u;
};

// The names of the VCD's coded ACU signals, one list per signal, the code the index: the cost
// classes of the ISA table, the stall causes after 0 for none, the program's phases (the first
// phase, then each phase("...") of the program in the order of its code).
struct VcdLegends {
  std::vector<std::string> cost_class, stall, phase;
  static VcdLegends of(const isa::Program& prog, const std::string& first_phase);
  // The legend as the VCD's $comment lines: "legend SIGNAL CODE = NAME", one a block.
  std::vector<std::string> comments() const;
};

// A name as a VCD comment or text holds it: printable ASCII but '$' (which would end a
// block), the rest as \xHH.
std::string vcd_safe(const std::string& s);

// SystemC writes the wall-clock date into a VCD's $date block; this blanks it in the closed file
// at `path`, so that identical runs write identical files.
void make_vcd_reproducible(const std::string& path);

struct PluralIf : virtual sc_core::sc_interface {
  virtual void plural(const isa::Instr& in, const uint32_t* s) = 0;
  virtual void plural_batch(const PeOp* ops, size_t count, bool enables) = 0;
  virtual uint64_t reduce(const isa::Instr& in) = 0;
  virtual bool any_active() = 0;
  virtual bool any_flag(unsigned f) = 0;
  virtual uint32_t active_count() = 0;
  virtual PeArrayCore& pe_state() = 0;
};
struct XnetIf : virtual sc_core::sc_interface {
  virtual XnetResult transfer(const isa::Instr& in, const uint32_t* s) = 0;
};
struct RouterIf : virtual sc_core::sc_interface {
  virtual RouterOpRecord transfer(const isa::Instr& in, const uint32_t* s, Fidelity f) = 0;
};

class PeArray : public sc_core::sc_module, public PluralIf {
 public:
  PeArray(sc_core::sc_module_name name, PeArrayCore& core, sc_core::sc_time period)
      : sc_module(name), timeline("alu", period), core_(core) {}
  UnitTimeline timeline;  // the PE ALU with the X-net and scan network
  void plural(const isa::Instr& in, const uint32_t* s) override { core_.execute(in, s); }
  void plural_batch(const PeOp* ops, size_t count, bool enables) override { core_.run_batch(ops, count, enables); }
  uint64_t reduce(const isa::Instr& in) override { return core_.reduce(in); }
  bool any_active() override { return core_.active_count() > 0; }
  bool any_flag(unsigned f) override { return core_.any_flag(f); }
  uint32_t active_count() override { return core_.active_count(); }
  PeArrayCore& pe_state() override { return core_; }

 private:
  PeArrayCore& core_;
};

class Xnet : public sc_core::sc_module, public XnetIf {
 public:
  Xnet(sc_core::sc_module_name name, XnetCore& core) : sc_module(name), core_(core) {}
  XnetResult transfer(const isa::Instr& in, const uint32_t* s) override { return core_.execute(in, s); }

 private:
  XnetCore& core_;
};

// The cluster memory units of every cluster, as one process: they serve the same instruction at
// once, and the busiest path sets its time.
class MemoryUnits : public sc_core::sc_module {
 public:
  MemoryUnits(sc_core::sc_module_name name, sc_core::sc_time period) : sc_module(name), timeline("units", period) {}
  UnitTimeline timeline;
};

class Router : public sc_core::sc_module, public RouterIf {
 public:
  Router(sc_core::sc_module_name name, RouterCore& core, sc_core::sc_time period)
      : sc_module(name), timeline("network", period), core_(core) {}
  UnitTimeline timeline;
  RouterOpRecord transfer(const isa::Instr& in, const uint32_t* s, Fidelity f) override { return core_.execute(in, s, f); }

 private:
  RouterCore& core_;
};

// The ACU module: its thread runs the AcuCore, which reaches the other modules through the
// ports (the DpuUnits it is given are this module), and hands the units their intervals (the
// UnitSchedule it is given is this module too).
class Acu : public sc_core::sc_module, public DpuUnits, public UnitSchedule {
 public:
  sc_core::sc_port<PluralIf> pe_port;
  sc_core::sc_port<XnetIf> xnet_port;
  sc_core::sc_port<RouterIf> router_port;

  SC_HAS_PROCESS(Acu);
  Acu(sc_core::sc_module_name name, const MachineModel& m, const isa::Program& prog, Fidelity fidelity,
      RunStats& stats, std::ostream& console, TraceWriter* trace, PeArrayCore& pe);

  AcuCore& core() { return *core_; }
  // Traces the signals into `tf` and writes the legends of the coded ones into its header
  // ($comment blocks); before sc_start.
  void enable_vcd(sc_core::sc_trace_file* tf);
  const VcdLegends& vcd_legends() const { return legends_; }
  void set_timelines(UnitTimeline* array, UnitTimeline* memory, UnitTimeline* router) {
    timelines_[size_t(Unit::Array)] = array;
    timelines_[size_t(Unit::Memory)] = memory;
    timelines_[size_t(Unit::Router)] = router;
  }
  uint64_t max_instructions = 0;
  uint64_t max_cycles = 0;  // 0: no limit
  // Temporal decoupling (as TLM's quantum keeper): the thread waits once it has run this many
  // cycles ahead of SystemC time, instead of after every instruction. 0: one event per
  // instruction. The total time is the same; only the events are coarser.
  uint64_t quantum_cycles = 0;
  // Called every kProgressStride instructions with the count so far (a progress line); the
  // stride keeps the hook, and the clock its user reads, out of the per-instruction cost.
  std::function<void(uint64_t instructions)> on_progress;
  // A fault inside the thread is kept here and rethrown by the caller of sc_start.
  std::exception_ptr error;

  void plural(const isa::Instr& in, const uint32_t* s) override { pe_port->plural(in, s); }
  void plural_batch(const PeOp* ops, size_t count, bool enables) override { pe_port->plural_batch(ops, count, enables); }
  uint64_t reduce(const isa::Instr& in) override { return pe_port->reduce(in); }
  bool any_active() override { return pe_port->any_active(); }
  bool any_flag(unsigned f) override { return pe_port->any_flag(f); }
  uint32_t active_count() override { return pe_port->active_count(); }
  XnetResult xnet(const isa::Instr& in, const uint32_t* s) override { return xnet_port->transfer(in, s); }
  RouterOpRecord router(const isa::Instr& in, const uint32_t* s, Fidelity f) override { return router_port->transfer(in, s, f); }
  PeArrayCore& pe_state() override { return pe_; }

  // UnitSchedule: intervals go to the unit processes when they have something to show (a VCD);
  // the ACU waits on the unit's events then, else for the time (exact either way).
  void busy(Unit u, uint64_t start, uint64_t end, uint32_t pc) override;
  void acu_waits(uint64_t from, uint64_t until, Unit on, Stall why) override;

 private:
  void run();
  void sync_to(uint64_t cycles);  // SystemC time up to the ACU's own
  uint64_t sc_cycles() const;
  std::array<UnitTimeline*, 3> timelines_{};
  sc_core::sc_time period_;
  const isa::Program& prog_;
  PeArrayCore& pe_;
  std::unique_ptr<AcuCore> core_;
  bool vcd_ = false;
  // ACU-level signals for GTKWave, written only when a VCD is asked for. The phase, cost class
  // and stall are codes (legends in the VCD's header) and the same as text (VcdText).
  sc_core::sc_signal<uint32_t> pc_sig_{"pc"}, active_sig_{"active_pes"}, phase_sig_{"phase"}, class_sig_{"cost_class"};
  sc_core::sc_signal<uint32_t> stall_sig_{"stall"};
  sc_core::sc_signal<bool> xnet_sig_{"xnet_busy"};
  VcdLegends legends_;
  std::map<std::string, uint32_t> phase_code_;  // the stats' phase name -> its legend code
  uint32_t stats_phase_ = ~0u;                  // the stats' phase index last shown
  std::unique_ptr<VcdText> phase_text_, class_text_, stall_text_;
  void show_stall(uint32_t code);
};

class Machine : public sc_core::sc_module {
 public:
  Machine(sc_core::sc_module_name name, const MachineModel& m, const isa::Program& prog, DpuCores& cores,
          Fidelity fidelity, RunStats& stats, std::ostream& console, TraceWriter* trace);
  PeArray pe_array;
  MemoryUnits memory;
  Xnet xnet;
  Router router;
  Acu acu;
};

}  // namespace mpsim
