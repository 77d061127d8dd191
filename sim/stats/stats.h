// What a run counted and where its cycles went: per phase (the program's phase markers), per
// cost class, per area (ACU, PE ALU, PE memory, X-net, router, global trees), the active-PE
// fraction, router and X-net totals, one record per router operation, and the counts behind
// the cycles (instructions by CostKey) so that a run can be re-costed without simulating it.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/net/router.h"
#include "sim/net/xnet.h"
#include "sim/timing/cost_model.h"
#include "sim/timing/dpu_timing.h"

namespace mpsim {

// The stats JSON's format: 2 added the memory units, stalls by cause and the timing trace, and
// re-costs by re-timing the trace.
constexpr const char* kStatsFormat = "mpsim-stats-2";

struct RouterTotals {
  uint64_t ops = 0, messages = 0, rounds = 0, lower_bound = 0;
  uint64_t blocked_target_busy = 0, blocked_wire_busy = 0;
  uint64_t cycles = 0, conflict_free_cycles = 0, payload_bits = 0;
  void add(const RouterOpRecord& r);
};

struct XnetTotals {
  uint64_t ops = 0, payload_bits = 0, cycles = 0;
};

// The memory units: plural loads and stores, and the cycles the units spent serving them (some
// of it beside the array's work, so not all of it in the run's time).
struct MemoryTotals {
  uint64_t requests = 0, busy_cycles = 0;
};

struct PhaseStats {
  std::string name;
  uint64_t cycles = 0, instructions = 0;
  std::array<uint64_t, kNumAreas> area_cycles{};
  std::array<uint64_t, isa::kNumCostClasses> class_cycles{}, class_instructions{};
  uint64_t plural_instructions = 0, plural_cycles = 0;
  uint64_t plural_busy_cycles = 0;  // plural instructions' time on their units
  double active_pe_sum = 0;        // over plural instructions: active PEs
  double active_pe_cycle_sum = 0;  // over plural instructions: active PEs x their time on their unit
  RouterTotals router;
  XnetTotals xnet;
  MemoryTotals memory;
  StallCounts stalls;
};

// One router operation, for the report and the trace.
struct RouterOpLog {
  uint32_t phase = 0, pc = 0;
  uint64_t start_cycle = 0;
  bool fetch = false;
  uint32_t data_bits = 0, addr_bits = 0;
  uint64_t messages = 0, rounds = 0, lower_bound = 0, blocked_target_busy = 0, blocked_wire_busy = 0;
  uint32_t max_src_load = 0, max_dst_load = 0;
  uint64_t cycles = 0, conflict_free_cycles = 0;
  std::vector<uint64_t> blocked_by_stage;
};

struct HostFigures {
  double seconds = 0;
  std::map<std::string, double> phase_seconds;  // host time spent in each phase
  uint64_t pe_operations = 0;  // nproc per plural instruction executed: the simulator's work
};

class RunStats {
 public:
  RunStats();

  uint32_t phase_index(const std::string& name);  // creates the phase on first use
  PhaseStats& phase(uint32_t i) { return phases_[i]; }
  const std::vector<PhaseStats>& phases() const { return phases_; }
  PhaseStats totals() const;  // all phases summed

  // Counts per (phase, key): the re-costing basis.
  void add_count(uint32_t phase, const CostKey& key, uint64_t n) { counts_[{phase, key}] += n; }
  const std::map<std::pair<uint32_t, CostKey>, uint64_t>& counts() const { return counts_; }

  // Router operations in the order they ran (the re-costing basis), the first
  // kMaxRouterOpLog of them: past that a run keeps counting them but logs none, so that its
  // memory stays flat. 2^18: eight times the longest paper frame's 33,664.
  static constexpr uint64_t kMaxRouterOpLog = uint64_t{1} << 18;
  std::vector<RouterOpLog> router_ops;
  uint64_t router_ops_total = 0;  // logged or not
  TimingTrace timing_trace;  // the executed stream, for re-timing (empty at functional fidelity)
  HostFigures host;
  uint64_t total_cycles = 0;
  uint64_t instructions = 0;

  // The JSON document mpsim writes with --stats. Model figures and host figures are apart
  // ("host" holds everything that varies between identical runs).
  nlohmann::json to_json(const MachineModel& m, const std::string& program, const std::string& fidelity) const;

 private:
  std::vector<PhaseStats> phases_;
  std::map<std::string, uint32_t> by_name_;
  std::map<std::pair<uint32_t, CostKey>, uint64_t> counts_;
};

// Re-costs a saved run (the JSON of RunStats::to_json) under another machine model of the same
// grid: its timing trace re-timed by the schedule (DpuTiming), router operations priced from
// their rounds. The network's routing is taken as it was (its rounds are kept); cost and timing
// parameters (overlap and queue depths included) change the result exactly as a new run would.
struct Recosted {
  std::map<std::string, uint64_t> phase_cycles;
  uint64_t total_cycles = 0;
};
Recosted recost(const nlohmann::json& stats, const MachineModel& m, uint64_t max_instructions = 0);
// Throws UserError naming the key when a stats document does not fit the schema recost reads.
void validate_stats(const nlohmann::json& stats);

// A printable summary (the text `mpsim run` prints).
std::string format_summary(const RunStats& s, const MachineModel& m, const std::string& fidelity);

}  // namespace mpsim
