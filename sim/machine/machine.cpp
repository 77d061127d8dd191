#include "sim/machine/machine.h"

#include "isa/diagnostics.h"

namespace mpsim {

UnitTimeline::UnitTimeline(sc_core::sc_module_name name, sc_core::sc_time period) : sc_module(name), period_(period) {
  SC_THREAD(run);
  SC_METHOD(show_queue);
  sensitive << queue_changed_;
  dont_initialize();
}

void UnitTimeline::show_queue() { queued.write(uint32_t(queue_.size())); }

uint64_t UnitTimeline::now_cycles() const { return uint64_t(sc_core::sc_time_stamp() / period_ + 0.5); }

void UnitTimeline::push(uint64_t start, uint64_t end, uint32_t at_pc) {
  queue_.push_back({start, end, at_pc});
  queue_changed_.notify(sc_core::SC_ZERO_TIME);
  pushed_.notify();
}

void UnitTimeline::run() {
  for (;;) {
    while (queue_.empty()) wait(pushed_);
    Interval iv = queue_.front();
    uint64_t now = now_cycles();
    if (iv.start > now) wait(double(iv.start - now) * period_);
    queue_.pop_front();
    queue_changed_.notify(sc_core::SC_ZERO_TIME);
    busy.write(true);
    pc.write(iv.pc);
    edge.notify();
    if (iv.end > iv.start) wait(double(iv.end - iv.start) * period_);
    busy.write(false);
    edge.notify();
  }
}

Acu::Acu(sc_core::sc_module_name name, const MachineModel& m, const isa::Program& prog, Fidelity fidelity,
         RunStats& stats, std::ostream& console, TraceWriter* trace, PeArrayCore& pe)
    : sc_module(name), pe_port("pe_port"), xnet_port("xnet_port"), router_port("router_port"),
      period_(1e12 / m.clock_hz, sc_core::SC_PS), prog_(prog), pe_(pe) {
  core_ = std::make_unique<AcuCore>(m, prog, *this, fidelity, stats, console, trace, this);
  SC_THREAD(run);
}

void Acu::enable_vcd(sc_core::sc_trace_file* tf) {
  vcd_ = true;
  // The signals show the active count before every instruction: no batch may hold it back.
  core_->set_fusion(false);
  sc_core::sc_trace(tf, pc_sig_, "acu.pc");
  sc_core::sc_trace(tf, active_sig_, "pe.active_pes");
  sc_core::sc_trace(tf, phase_sig_, "acu.phase");
  sc_core::sc_trace(tf, class_sig_, "acu.cost_class");
  sc_core::sc_trace(tf, stall_sig_, "acu.stall");
  sc_core::sc_trace(tf, router_sig_, "router.busy");
  sc_core::sc_trace(tf, xnet_sig_, "xnet.busy");
  const char* names[] = {"array", "memory", "router"};
  for (size_t u = 0; u < timelines_.size(); ++u) {
    if (!timelines_[u]) continue;
    std::string n = names[u];
    sc_core::sc_trace(tf, timelines_[u]->busy, n + ".busy");
    sc_core::sc_trace(tf, timelines_[u]->pc, n + ".pc");
    if (u == size_t(Unit::Memory)) sc_core::sc_trace(tf, timelines_[u]->queued, "memory.queued");
  }
}

uint64_t Acu::sc_cycles() const { return uint64_t(sc_core::sc_time_stamp() / period_ + 0.5); }

void Acu::sync_to(uint64_t cycles) {
  uint64_t now = sc_cycles();
  if (cycles > now) wait(double(cycles - now) * period_);
}

void Acu::busy(Unit u, uint64_t start, uint64_t end, uint32_t pc) {
  if (vcd_ && timelines_[size_t(u)]) timelines_[size_t(u)]->push(start, end, pc);
}

void Acu::acu_waits(uint64_t from, uint64_t until, Unit on, Stall why) {
  sync_to(from);
  if (vcd_) stall_sig_.write(uint32_t(why) + 1);
  UnitTimeline* unit = timelines_[size_t(on)];
  if (vcd_ && unit) {
    // The unit's process reaches the end (or start) the schedule waits for at exactly `until`.
    while (sc_cycles() < until) wait(unit->edge);
    if (sc_cycles() != until)
      throw std::logic_error("internal error: the " + std::string(stall_name(why)) + " wait ended at cycle " +
                             std::to_string(sc_cycles()) + ", the schedule says " + std::to_string(until));
  } else {
    sync_to(until);
  }
  if (vcd_) stall_sig_.write(0);
}

void Acu::run() {
  try {
    uint64_t executed = 0;
    while (!core_->halted()) {
      if (vcd_) {
        // Signals hold the instruction the ACU issues for the cycles until the next.
        const isa::Instr& in = prog_.code[core_->pc()];
        isa::CostClass cls = isa::op_info(in.op).cost;
        pc_sig_.write(core_->pc());
        class_sig_.write(uint32_t(cls));
        router_sig_.write(cls == isa::CostClass::RouterSend || cls == isa::CostClass::RouterFetch);
        xnet_sig_.write(cls == isa::CostClass::Xnet || cls == isa::CostClass::XnetCopy || cls == isa::CostClass::XnetPipe);
        active_sig_.write(pe_.active_count());
      }
      AcuStep st = core_->step();
      if (vcd_) phase_sig_.write(core_->phase());
      // Temporal decoupling (as TLM's quantum keeper): the thread runs ahead of SystemC time by up
      // to a quantum; it waits in the schedule's stalls (acu_waits) and at the end.
      uint64_t ahead = core_->acu_time() - std::min(core_->acu_time(), sc_cycles());
      if (ahead && (ahead >= quantum_cycles || st.halted || vcd_)) sync_to(core_->acu_time());
      ++executed;
      if (max_instructions && executed >= max_instructions && !st.halted)
        throw UserError(instruction_limit_message(prog_, core_->pc(), max_instructions));
      if (max_cycles && core_->now() > max_cycles && !st.halted)
        throw UserError(cycle_limit_message(prog_, core_->pc(), core_->now(), max_cycles));
      if (on_progress && executed % kProgressStride == 0) on_progress(executed);
    }
    sync_to(core_->now());
  } catch (...) {
    error = std::current_exception();
  }
  sc_core::sc_stop();
}

Machine::Machine(sc_core::sc_module_name name, const MachineModel& m, const isa::Program& prog, DpuCores& cores,
                 Fidelity fidelity, RunStats& stats, std::ostream& console, TraceWriter* trace)
    : sc_module(name),
      pe_array("pe_array", cores.pe, sc_core::sc_time(1e12 / m.clock_hz, sc_core::SC_PS)),
      memory("memory", sc_core::sc_time(1e12 / m.clock_hz, sc_core::SC_PS)),
      xnet("xnet", cores.xnet),
      router("router", cores.router, sc_core::sc_time(1e12 / m.clock_hz, sc_core::SC_PS)),
      acu("acu", m, prog, fidelity, stats, console, trace, cores.pe) {
  acu.pe_port.bind(pe_array);
  acu.xnet_port.bind(xnet);
  acu.router_port.bind(router);
  acu.set_timelines(&pe_array.timeline, &memory.timeline, &router.timeline);
}

}  // namespace mpsim
