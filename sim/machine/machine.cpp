#include "sim/machine/machine.h"

#include <algorithm>
#include <cstdio>
#include <fstream>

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

VcdText::VcdText(const std::vector<std::string>& names) {
  size_t chars = 1;
  for (const std::string& n : names) chars = std::max(chars, std::min(n.size(), kMaxChars));
  const int bits = int(8 * chars);
  auto encode = [&](std::string n) {
    if (n.size() > chars) n.resize(chars);
    sc_dt::sc_bv_base v(bits);
    v = 0;
    // As a Verilog string: the last character in bits 7..0.
    for (size_t i = 0; i < n.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(n[n.size() - 1 - i]);
      for (int b = 0; b < 8; ++b)
        if (c >> b & 1) v[int(8 * i) + b] = true;
    }
    return v;
  };
  for (const std::string& n : names) texts_.push_back(encode(n));
  texts_.push_back(encode("?"));
  value_ = std::make_unique<sc_dt::sc_bv_base>(bits);
  *value_ = 0;
}

void VcdText::show(uint32_t code) {
  if (code == shown_) return;
  shown_ = code;
  *value_ = texts_[std::min<size_t>(code, texts_.size() - 1)];
}

std::string vcd_safe(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f && c != '$' && c != '\\') {
      out += char(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  return out;
}

VcdLegends VcdLegends::of(const isa::Program& prog, const std::string& first_phase) {
  VcdLegends l;
  for (int c = 0; c < isa::kNumCostClasses; ++c) l.cost_class.emplace_back(isa::cost_class_name(isa::CostClass(c)));
  l.stall.emplace_back("none");
  for (int s = 0; s < kNumStalls; ++s) l.stall.emplace_back(stall_name(Stall(s)));
  l.phase.push_back(first_phase);
  for (const isa::Instr& in : prog.code)
    if (in.op == isa::Opcode::PHASE && uint64_t(in.imm) < prog.strings.size()) {
      const std::string& name = prog.strings[size_t(in.imm)];
      if (std::find(l.phase.begin(), l.phase.end(), name) == l.phase.end()) l.phase.push_back(name);
    }
  return l;
}

std::vector<std::string> VcdLegends::comments() const {
  std::vector<std::string> out;
  out.push_back("mpsim: acu.phase, acu.cost_class and acu.stall are codes, named by the legend lines below "
                "(legend SIGNAL CODE = NAME); acu.phase_name, acu.cost_class_name and acu.stall_name carry the same "
                "names as ASCII text (8 bits a character; GTKWave: Data Format > ASCII)");
  auto add = [&](const char* signal, const std::vector<std::string>& names) {
    for (size_t i = 0; i < names.size(); ++i)
      out.push_back("legend " + std::string(signal) + " " + std::to_string(i) + " = " + vcd_safe(names[i]));
  };
  add("acu.phase", phase);
  add("acu.cost_class", cost_class);
  add("acu.stall", stall);
  return out;
}

void make_vcd_reproducible(const std::string& path) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  if (!f) throw UserError(path + ": error: cannot reopen the VCD");
  // The header (legends, date, version, scopes) comes before the first value; the date is near
  // its top, after the legends.
  std::string head(1 << 20, '\0');
  f.read(head.data(), std::streamsize(head.size()));
  head.resize(size_t(f.gcount()));
  f.clear();
  size_t defs = head.find("$enddefinitions");
  size_t date = head.find("$date");
  if (date == std::string::npos || date > defs) return;
  size_t from = date + 5, to = head.find("$end", from);
  if (to == std::string::npos || to > defs) return;
  std::string blank(to - from, ' ');
  blank.front() = '\n';
  blank.back() = '\n';
  const std::string note = "  (not recorded)";
  if (blank.size() >= note.size() + 2) blank.replace(1, note.size(), note);
  f.seekp(std::streamoff(from));
  f.write(blank.data(), std::streamsize(blank.size()));
  f.flush();
  if (!f) throw UserError(path + ": error: write failed");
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
  legends_ = VcdLegends::of(prog_, core_->phase_name());
  for (size_t i = 0; i < legends_.phase.size(); ++i) phase_code_.emplace(legends_.phase[i], uint32_t(i));
  phase_text_ = std::make_unique<VcdText>(legends_.phase);
  class_text_ = std::make_unique<VcdText>(legends_.cost_class);
  stall_text_ = std::make_unique<VcdText>(legends_.stall);
  phase_text_->show(0);
  stall_text_->show(0);
  // Before anything else of the header: a $comment block each.
  for (const std::string& c : legends_.comments()) sc_core::sc_write_comment(tf, c);
  sc_core::sc_trace(tf, pc_sig_, "acu.pc");
  sc_core::sc_trace(tf, active_sig_, "pe.active_pes");
  sc_core::sc_trace(tf, phase_sig_, "acu.phase");
  sc_core::sc_trace(tf, phase_text_->value(), "acu.phase_name");
  sc_core::sc_trace(tf, class_sig_, "acu.cost_class");
  sc_core::sc_trace(tf, class_text_->value(), "acu.cost_class_name");
  sc_core::sc_trace(tf, stall_sig_, "acu.stall");
  sc_core::sc_trace(tf, stall_text_->value(), "acu.stall_name");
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
  // Without a VCD no other process has anything to show, and the schedule has already decided
  // the cycles: the thread keeps running ahead and catches up by the quantum (run()). Waiting
  // here was a context switch per stall, a third of the host time of a 1K frame.
  if (!vcd_) return;
  sync_to(from);
  show_stall(uint32_t(why) + 1);
  UnitTimeline* unit = timelines_[size_t(on)];
  if (unit) {
    // The unit's process reaches the end (or start) the schedule waits for at exactly `until`.
    while (sc_cycles() < until) wait(unit->edge);
    if (sc_cycles() != until)
      throw std::logic_error("internal error: the " + std::string(stall_name(why)) + " wait ended at cycle " +
                             std::to_string(sc_cycles()) + ", the schedule says " + std::to_string(until));
  } else {
    sync_to(until);
  }
  show_stall(0);
}

void Acu::show_stall(uint32_t code) {
  stall_sig_.write(code);
  stall_text_->show(code);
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
        class_text_->show(uint32_t(cls));
        xnet_sig_.write(cls == isa::CostClass::Xnet || cls == isa::CostClass::XnetCopy || cls == isa::CostClass::XnetPipe);
        active_sig_.write(pe_.active_count());
      }
      AcuStep st = core_->step();
      if (vcd_ && core_->phase() != stats_phase_) {
        stats_phase_ = core_->phase();
        auto it = phase_code_.find(core_->phase_name());
        uint32_t code = it == phase_code_.end() ? uint32_t(legends_.phase.size()) : it->second;
        phase_sig_.write(code);
        phase_text_->show(code);
      }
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
