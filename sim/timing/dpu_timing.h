// When each instruction runs on the DPU's concurrent units, and what it waited for.
//
// The units (DESIGN: "timing emerges from concurrent units"):
//   ACU      issues the instruction stream in order: runs singular instructions itself and hands
//            plural ones to the array or the memory units, at most acu.issue_queue_depth plural
//            instructions ahead of the array;
//   array    the PE ALU, with the X-net, the router ports and the scan network: in order;
//   memory   the cluster memory units (one schedule for all: every path serves the same
//            instruction at once and the busiest path sets its time), a FIFO of queued loads and
//            stores served beside the array; cost.mem.queue_depth requests in flight.
// Dependencies go through a register scoreboard: an instruction waits for a register a load has
// not delivered; a register a store has not drained, or one an earlier instruction has still to
// read, is not overwritten; memory requests follow the array's enable bits; router operations
// and the ACU's own reaching into PE memory wait for the memory queue to drain; the ACU waits
// for the array's global results (reductions, global OR, proc[] access) and at timer barriers.
// With timing.overlap off every instruction starts when the one before has finished.
//
// Plain C++, a pure function of the instruction stream and the machine model: the plain path and
// the SystemC model run the same schedule (the SystemC processes occupy the times it gives and
// synchronise on them), and a saved run's stream re-times exactly under another model.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "isa/isa.h"
#include "isa/program.h"
#include "sim/timing/cost_model.h"

namespace mpsim {

// Why a unit sat idle. Each cause belongs to one unit (the ACU, the PE array or the memory
// units) and a unit waits for one thing at a time, so a unit's stalls never overlap each other;
// they overlap the other units' work, so all stalls together do not add up to the run's time.
enum class Stall : uint8_t {
  MemoryQueueFull,   // ACU: a free slot in the memory queue
  RegisterLoading,   // array: a register a load had not delivered
  RegisterInUse,     // array: a register a store had still to read, or a load to write
  ArrayOrder,        // memory units: the array to reach a request's place (enable bits, an address, readers)
  MemoryDrain,       // array: the memory queue to drain before a router operation
  RouterBusy,        // ACU: the array, held by a router operation
  GlobalResult,      // ACU: a result of the array (reduction, global OR, proc[] access)
  ArrayQueueFull,    // ACU: the array, issue_queue_depth instructions behind
  Barrier,           // ACU: every unit to finish (tstart, tread, halt)
  Count
};
constexpr int kNumStalls = static_cast<int>(Stall::Count);
const char* stall_name(Stall s);
const char* stall_meaning(Stall s);
const char* stall_unit(Stall s);  // "acu", "array" or "memory"

struct StallCounts {
  std::array<uint64_t, kNumStalls> cycles{}, events{};
  void add(Stall s, uint64_t c) {
    if (!c) return;
    cycles[size_t(s)] += c;
    ++events[size_t(s)];
  }
};

// How the timing model treats an instruction.
enum class TimingKind : uint8_t {
  Singular,      // runs on the ACU
  Array,         // PE ALU, flags, enable bits, X-net, scans: in order on the array
  Load, Store,   // queued on the memory units
  Router,        // holds the array and the memory units
  Reduce,        // array work whose result goes to the ACU (sred, sany)
  GlobalBranch,  // bany, bnone: the ACU branches on the global OR of the enable bits
  ProcAccess,    // the ACU reaching one PE (proc[]): waits for the array and memory to drain
  Barrier,       // tstart, tread, halt: every unit drains first
};

// What the run tells the timing model about one executed instruction beyond its pc: the active
// PEs of the busiest memory path (loads, stores), the network's cycles (router), the distance
// (an X-net distance held in a register).
struct DynamicCost {
  uint64_t value = 0;
};

// What one instruction did to the schedule.
struct IssueTiming {
  uint64_t start = 0, end = 0;  // on its unit
  uint64_t advance = 0;         // how far it moved the machine's time (the run's end) forward
  Stall stall = Stall::Count;   // what it waited for, if anything
  uint64_t stall_cycles = 0;
};

// The SystemC model's view of the schedule: told of each unit's busy interval as it is
// decided, and asked to let the ACU wait when the schedule says it waits. The plain path passes
// none.
class UnitSchedule {
 public:
  virtual ~UnitSchedule() = default;
  enum class Unit : uint8_t { Array, Memory, Router };
  virtual void busy(Unit u, uint64_t start, uint64_t end, uint32_t pc) = 0;
  // The ACU, at `from`, waits until `until` for `on` (the unit whose interval ends or starts then).
  virtual void acu_waits(uint64_t from, uint64_t until, Unit on, Stall why) = 0;
};

class DpuTiming {
 public:
  DpuTiming(const MachineModel& m, const isa::Program& prog, UnitSchedule* units = nullptr);

  TimingKind kind(uint32_t pc) const { return info_[pc].kind; }
  // True when the instruction at pc needs a DynamicCost (memory, router, X-net by register).
  bool dynamic(uint32_t pc) const { return info_[pc].dynamic; }
  // The static cycles of the instruction at pc on its unit (memory: every PE active).
  uint64_t static_cycles(uint32_t pc) const { return info_[pc].cycles; }

  IssueTiming issue(uint32_t pc, DynamicCost dyn = {});
  // Stalls are also added here (the current phase's counts), when set.
  void set_stall_sink(StallCounts* sink) { sink_ = sink; }

  uint64_t now() const { return frontier_; }  // the machine's time: the last unit's end so far
  uint64_t acu_time() const { return acu_t_; }
  const StallCounts& stalls() const { return stalls_; }

  // Memory unit totals: requests and the cycles the units were busy serving them.
  uint64_t memory_requests() const { return mem_requests_; }
  uint64_t memory_busy_cycles() const { return mem_busy_; }

 private:
  struct PcInfo {
    isa::Instr in;
    TimingKind kind = TimingKind::Singular;
    isa::CostClass cls = isa::CostClass::Control;
    bool dynamic = false, writes_enable = false;
    uint64_t cycles = 0;
    uint8_t nreads = 0, nwrites = 0, nsreads = 0, nswrites = 0;
    std::array<uint8_t, 6> reads{}, writes{}, sreads{}, swrites{};  // register numbers (pairs expanded)
  };
  struct Wait {
    uint64_t until = 0;
    Stall why = Stall::Count;
    void at_least(uint64_t t, Stall w) {
      if (t > until) { until = t; why = w; }
    }
  };

  uint64_t plural_ready(const PcInfo& p, Wait& w) const;   // the plural sources, with why
  uint64_t plural_free(const PcInfo& p, Wait& w) const;    // the destinations may be written
  uint64_t singular_ready(const PcInfo& p) const;
  void acu_wait(uint64_t until, UnitSchedule::Unit on, Stall why);
  UnitSchedule::Unit last_to_finish() const;
  uint64_t array_slot();         // when the ACU may issue another plural instruction
  uint64_t memory_slot();        // when the memory queue has room
  void record_array(uint32_t pc, uint64_t start, uint64_t end);
  void mark_written(const PcInfo& p, uint64_t end);
  void mark_read(const PcInfo& p, uint64_t start);
  uint64_t memory_service(const PcInfo& p, uint64_t active) const;

  IssueTiming issue_serialised(uint32_t pc, const PcInfo& p, DynamicCost dyn);

  const MachineModel& m_;
  CostModel cost_;
  UnitSchedule* units_;
  std::vector<PcInfo> info_;

  uint64_t frontier_ = 0, acu_t_ = 0, array_t_ = 0, memory_t_ = 0, enable_t_ = 0;
  bool memory_held_by_router_ = false;
  uint64_t router_end_ = 0;  // the end of the latest router operation
  // Per register: when its value is there (and whether a load brings it), until when a store
  // still reads it, the latest start of an instruction reading it; singular: array results.
  std::array<uint64_t, 256> ready_{}, held_{}, last_read_{}, sready_{};
  std::array<bool, 256> loaded_{};
  std::vector<uint64_t> array_starts_;  // ring: start times of the last issue_queue_depth array instructions
  std::vector<uint64_t> memory_ends_;   // ring: end times of the last queue_depth memory requests
  uint64_t array_count_ = 0, memory_count_ = 0;
  uint64_t mem_requests_ = 0, mem_busy_ = 0;
  StallCounts stalls_;
  StallCounts* sink_ = nullptr;
  void add_stall(Stall s, uint64_t c) {
    stalls_.add(s, c);
    if (sink_) sink_->add(s, c);
  }
};

// The instruction stream of a run, kept so that the run can be re-timed under another model
// without simulating it again: the program's code, the executed pcs as runs of consecutive
// instructions, and the values of the instructions whose cost depends on the run (active PEs of
// a memory access, an X-net distance in a register). Router operations are re-costed from their
// rounds in the stats' operation list, in the order they ran.
class TimingTrace {
 public:
  static bool records_value(const isa::Instr& in);
  void set_program(const isa::Program& p) { code_ = p.code; strings_ = p.strings; }
  // What the trace may hold in host memory; past it the run keeps no trace (a long run's memory
  // stays flat, and it cannot be re-costed). 128 MB: several times the longest paper frame's.
  static constexpr uint64_t kMaxBytes = uint64_t{128} << 20;
  void add(uint32_t pc, uint64_t value) {
    ++count_;
    if (dropped_) return;
    if ((runs_.size() * sizeof(uint32_t) + values_.size() * sizeof(uint64_t)) >= kMaxBytes) {
      dropped_ = true;
      std::vector<uint32_t>().swap(runs_);
      std::vector<uint64_t>().swap(values_);
      return;
    }
    if (pc == next_pc_ && !runs_.empty()) ++runs_.back();
    else { runs_.push_back(pc); runs_.push_back(1); }
    next_pc_ = pc + 1;
    if (records_value(code_[pc])) values_.push_back(value);
  }
  // A compact text form (deflated, base64) for the stats JSON, and back (throws UserError). A
  // trace of more than max_instructions executed instructions (0: no limit) is refused before
  // anything walks it: a few MB of deflated runs can claim billions, which re-timing would replay.
  std::string encode() const;
  static TimingTrace decode(const std::string& text, uint64_t max_instructions = 0);

  const std::vector<isa::Instr>& code() const { return code_; }
  const std::vector<std::string>& strings() const { return strings_; }  // phase names among them
  bool empty() const { return count_ == 0; }
  bool dropped() const { return dropped_; }  // the run outgrew kMaxBytes
  uint64_t instructions() const { return count_; }
  // Calls f(pc, value) for every executed instruction in order (value 0 where none is kept).
  template <class F>
  void replay(F f) const {
    std::vector<uint8_t> keeps(code_.size());
    for (size_t pc = 0; pc < code_.size(); ++pc) keeps[pc] = records_value(code_[pc]);
    size_t v = 0;
    for (size_t r = 0; r + 1 < runs_.size(); r += 2)
      for (uint32_t pc = runs_[r], n = 0; n < runs_[r + 1]; ++n, ++pc)
        f(pc, keeps[pc] ? values_[v++] : 0);
  }

 private:
  std::vector<isa::Instr> code_;
  std::vector<std::string> strings_;
  std::vector<uint32_t> runs_;    // pairs: first pc, length
  std::vector<uint64_t> values_;  // recorded values, in order
  uint64_t count_ = 0;
  uint32_t next_pc_ = UINT32_MAX;
  bool dropped_ = false;
};

}  // namespace mpsim
