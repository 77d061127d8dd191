#include "sim/timing/dpu_timing.h"

#include <zlib.h>

#include <algorithm>

#include "isa/diagnostics.h"
#include "isa/files.h"

namespace mpsim {

using isa::CostClass;
using isa::Opcode;
using Unit = UnitSchedule::Unit;

const char* stall_name(Stall s) {
  static const char* names[] = {"memory_queue_full", "register_loading", "register_in_use", "array_order",
                                "memory_drain", "router_busy", "global_result", "array_queue_full", "barrier"};
  static_assert(sizeof(names) / sizeof(names[0]) == kNumStalls, "a name per stall cause");
  return names[size_t(s)];
}

const char* stall_meaning(Stall s) {
  static const char* text[] = {
      "the ACU waited for a free slot in the memory queue",
      "the array waited for a register a load had not delivered",
      "the array waited to overwrite a register a store had still to read, or a load to write",
      "the memory units waited for the array to reach a request's place (its enable bits, its address, the readers of a register it loads)",
      "the array waited for the memory queue to drain before a router operation",
      "the ACU waited for the array, held by a router operation",
      "the ACU waited for a result of the array (reduction, global OR, proc[] access)",
      "the ACU waited for the array, issue_queue_depth instructions behind",
      "the ACU waited for every unit to finish (tstart, tread, halt)"};
  static_assert(sizeof(text) / sizeof(text[0]) == kNumStalls, "a meaning per stall cause");
  return text[size_t(s)];
}

const char* stall_unit(Stall s) {
  switch (s) {
    case Stall::RegisterLoading: case Stall::RegisterInUse: case Stall::MemoryDrain: return "array";
    case Stall::ArrayOrder: return "memory";
    default: return "acu";
  }
}

namespace {

TimingKind kind_of(const isa::Instr& in) {
  switch (in.op) {
    case Opcode::TSTART: case Opcode::TREAD: case Opcode::HALT: return TimingKind::Barrier;
    case Opcode::BANY: case Opcode::BNONE: return TimingKind::GlobalBranch;
    case Opcode::SRED: case Opcode::SANY: return TimingKind::Reduce;
    case Opcode::SGETP: case Opcode::SPUTP: case Opcode::SLDP: case Opcode::SSTP: return TimingKind::ProcAccess;
    case Opcode::RSEND: case Opcode::RFETCH: return TimingKind::Router;
    case Opcode::PLD: case Opcode::PLDX: return TimingKind::Load;
    case Opcode::PST: case Opcode::PSTX: return TimingKind::Store;
    default: return isa::unit_of(in.op) == isa::Unit::Pe ? TimingKind::Array : TimingKind::Singular;
  }
}

bool xnet_by_register(const isa::Instr& in) {
  CostClass c = isa::op_info(in.op).cost;
  return (c == CostClass::Xnet || c == CostClass::XnetCopy || c == CostClass::XnetPipe) && in.xkind == isa::OperandKind::Sreg;
}

}  // namespace

bool TimingTrace::records_value(const isa::Instr& in) {
  TimingKind k = kind_of(in);
  return k == TimingKind::Load || k == TimingKind::Store || xnet_by_register(in);
}

DpuTiming::DpuTiming(const MachineModel& m, const isa::Program& prog, UnitSchedule* units)
    : m_(m), cost_(m), units_(units) {
  info_.resize(prog.code.size());
  for (size_t pc = 0; pc < prog.code.size(); ++pc) {
    const isa::Instr& in = prog.code[pc];
    PcInfo& p = info_[pc];
    p.in = in;
    p.kind = kind_of(in);
    p.cls = isa::op_info(in.op).cost;
    p.cycles = cost_.cycles(in);
    p.dynamic = p.kind == TimingKind::Load || p.kind == TimingKind::Store || p.kind == TimingKind::Router || xnet_by_register(in);
    p.writes_enable = p.cls == CostClass::Enable;
    for (const isa::RegisterUse& r : isa::registers_of(in)) {
      for (unsigned k = 0; k < r.count; ++k) {
        uint8_t reg = uint8_t(r.reg + k);
        if (r.cls == isa::RegisterUse::Plural) {
          if (r.written) p.writes[p.nwrites++] = reg; else p.reads[p.nreads++] = reg;
        } else if (r.cls == isa::RegisterUse::Singular) {
          if (r.written) p.swrites[p.nswrites++] = reg; else p.sreads[p.nsreads++] = reg;
        }
      }
    }
  }
  array_starts_.assign(std::max<uint32_t>(m.acu.issue_queue_depth, 1), 0);
  memory_ends_.assign(m.mem.queue_depth, 0);
}

// When the ACU may run the instruction: its singular sources are there, and a singular register
// the ACU writes is not still to be written by an earlier reduction (a reduction's own result
// lands after the earlier one's, in the array's order).
uint64_t DpuTiming::singular_ready(const PcInfo& p) const {
  uint64_t t = 0;
  for (int i = 0; i < p.nsreads; ++i) t = std::max(t, sready_[p.sreads[i]]);
  if (p.kind != TimingKind::Reduce)
    for (int i = 0; i < p.nswrites; ++i) t = std::max(t, sready_[p.swrites[i]]);
  return t;
}

uint64_t DpuTiming::plural_ready(const PcInfo& p, Wait& w) const {
  for (int i = 0; i < p.nreads; ++i) {
    uint8_t r = p.reads[i];
    w.at_least(ready_[r], loaded_[r] ? Stall::RegisterLoading : Stall::ArrayOrder);
  }
  return w.until;
}

uint64_t DpuTiming::plural_free(const PcInfo& p, Wait& w) const {
  for (int i = 0; i < p.nwrites; ++i) {
    uint8_t r = p.writes[i];
    w.at_least(held_[r], Stall::RegisterInUse);
    if (loaded_[r]) w.at_least(ready_[r], Stall::RegisterInUse);
  }
  return w.until;
}

void DpuTiming::mark_read(const PcInfo& p, uint64_t start) {
  for (int i = 0; i < p.nreads; ++i) last_read_[p.reads[i]] = std::max(last_read_[p.reads[i]], start);
}

void DpuTiming::mark_written(const PcInfo& p, uint64_t end) {
  for (int i = 0; i < p.nwrites; ++i) {
    ready_[p.writes[i]] = end;
    loaded_[p.writes[i]] = false;
  }
}

void DpuTiming::acu_wait(uint64_t until, Unit on, Stall why) {
  if (until <= acu_t_) return;
  add_stall(why, until - acu_t_);
  if (units_) units_->acu_waits(acu_t_, until, on, why);
  acu_t_ = until;
}

Unit DpuTiming::last_to_finish() const {
  if (memory_t_ > array_t_) return Unit::Memory;
  return memory_held_by_router_ && memory_t_ == array_t_ ? Unit::Router : Unit::Array;
}

uint64_t DpuTiming::array_slot() {
  const uint32_t q = m_.acu.issue_queue_depth;
  uint64_t until = q == 0 ? array_t_ : array_count_ >= q ? array_starts_[(array_count_ - q) % q] : 0;
  // Waiting for an instruction that could start only when a router operation ended is waiting
  // for the router.
  bool router = until > acu_t_ && until == router_end_;
  acu_wait(until, router && q == 0 ? Unit::Router : Unit::Array, router ? Stall::RouterBusy : Stall::ArrayQueueFull);
  return acu_t_;
}

void DpuTiming::record_array(uint32_t pc, uint64_t start, uint64_t end) {
  const uint32_t q = m_.acu.issue_queue_depth;
  if (q) array_starts_[array_count_ % q] = start;
  ++array_count_;
  array_t_ = end;
  if (units_) units_->busy(Unit::Array, start, end, pc);
}

uint64_t DpuTiming::memory_slot() {
  const uint32_t d = m_.mem.queue_depth;
  if (memory_count_ >= d) acu_wait(memory_ends_[(memory_count_ - d) % d], Unit::Memory, Stall::MemoryQueueFull);
  return acu_t_;
}

uint64_t DpuTiming::memory_service(const PcInfo& p, uint64_t active) const {
  return cost_.memory_service(p.cls, p.in.t, uint32_t(active));
}

IssueTiming DpuTiming::issue_serialised(uint32_t pc, const PcInfo& p, DynamicCost dyn) {
  IssueTiming r;
  uint64_t cyc = p.cycles;
  Unit unit = Unit::Array;
  switch (p.kind) {
    case TimingKind::Load: case TimingKind::Store: cyc = memory_service(p, dyn.value); unit = Unit::Memory; break;
    case TimingKind::Router: cyc = p.cycles + dyn.value; unit = Unit::Router; break;
    case TimingKind::Array: if (p.dynamic) cyc = cost_.cycles(CostKey::of(p.in, uint32_t(dyn.value))); break;
    default: break;
  }
  bool plural = p.kind == TimingKind::Array || p.kind == TimingKind::Load || p.kind == TimingKind::Store ||
                p.kind == TimingKind::Router || p.kind == TimingKind::Reduce;
  if (plural) cyc += m_.acu_cost.issue;
  r.start = frontier_;
  r.end = frontier_ + cyc;
  r.advance = cyc;
  frontier_ = acu_t_ = array_t_ = memory_t_ = r.end;
  if (units_ && plural) units_->busy(unit, r.start, r.end, pc);
  return r;
}

IssueTiming DpuTiming::issue(uint32_t pc, DynamicCost dyn) {
  const PcInfo& p = info_[pc];
  if (!m_.timing.overlap) return issue_serialised(pc, p, dyn);
  const uint64_t before = frontier_;
  const StallCounts stalls_before = stalls_;
  IssueTiming r;
  // The ACU needs a singular operand an array result brings (a reduction's sum as a broadcast).
  acu_wait(singular_ready(p), Unit::Array, Stall::GlobalResult);

  switch (p.kind) {
    case TimingKind::Singular:
      r.start = acu_t_;
      r.end = acu_t_ += p.cycles;
      break;

    case TimingKind::Array: case TimingKind::Reduce: case TimingKind::Router: {
      const uint64_t issued = array_slot();
      Wait w;
      w.until = std::max(issued, array_t_);
      const uint64_t base = w.until;
      if (p.kind == TimingKind::Router) w.at_least(memory_t_, Stall::MemoryDrain);
      plural_ready(p, w);
      plural_free(p, w);
      uint64_t cyc = p.cycles;
      if (p.kind == TimingKind::Router) cyc += dyn.value;
      else if (p.dynamic) cyc = cost_.cycles(CostKey::of(p.in, uint32_t(dyn.value)));
      r.start = w.until;
      r.end = r.start + cyc;
      if (r.start > base) { r.stall = w.why; r.stall_cycles = r.start - base; add_stall(w.why, r.stall_cycles); }
      mark_read(p, r.start);
      mark_written(p, r.end);
      if (p.writes_enable) enable_t_ = r.end;
      for (int i = 0; i < p.nswrites; ++i) sready_[p.swrites[i]] = r.end;
      record_array(pc, r.start, r.end);
      if (p.kind == TimingKind::Router) {
        memory_t_ = r.end;
        router_end_ = r.end;
        memory_held_by_router_ = true;
        if (units_) units_->busy(Unit::Router, r.start, r.end, pc);
      }
      acu_t_ = issued + m_.acu_cost.issue;
      break;
    }

    case TimingKind::Load: case TimingKind::Store: {
      const uint64_t issued = memory_slot();
      Wait w;
      w.until = issued;
      w.at_least(enable_t_, Stall::ArrayOrder);
      plural_ready(p, w);
      if (p.kind == TimingKind::Load) {
        for (int i = 0; i < p.nwrites; ++i) {
          uint8_t d = p.writes[i];
          w.at_least(last_read_[d], Stall::RegisterInUse);
          w.at_least(ready_[d], loaded_[d] ? Stall::RegisterInUse : Stall::ArrayOrder);
        }
      }
      const uint64_t requested = w.until;
      // The memory units idle from the later of their last end and the request's issue until the
      // request can be served; what held it back is the array's progress, whatever it waited for.
      const uint64_t idle_from = std::max(issued, memory_t_);
      if (requested > idle_from) { r.stall = Stall::ArrayOrder; r.stall_cycles = requested - idle_from; add_stall(Stall::ArrayOrder, r.stall_cycles); }
      r.start = std::max(requested, memory_t_);
      r.end = r.start + memory_service(p, dyn.value);
      memory_t_ = r.end;
      memory_held_by_router_ = false;
      memory_ends_[memory_count_ % m_.mem.queue_depth] = r.end;
      ++memory_count_;
      ++mem_requests_;
      mem_busy_ += r.end - r.start;
      // The address is latched when the request is made; a stored value is read as it drains.
      for (int i = 0; i < p.nreads; ++i) last_read_[p.reads[i]] = std::max(last_read_[p.reads[i]], requested);
      if (p.kind == TimingKind::Store) {
        uint8_t v = p.reads[0];  // the value register (and its pair) lead the reads
        held_[v] = std::max(held_[v], r.end);
        if (isa::is_wide(p.in.t)) held_[uint8_t(v + 1)] = std::max(held_[uint8_t(v + 1)], r.end);
      } else {
        for (int i = 0; i < p.nwrites; ++i) {
          ready_[p.writes[i]] = r.end;
          loaded_[p.writes[i]] = true;
        }
      }
      if (units_) units_->busy(Unit::Memory, r.start, r.end, pc);
      acu_t_ = issued + m_.acu_cost.issue;
      break;
    }

    case TimingKind::GlobalBranch:
      // The OR of the enable bits: everything issued to the array before must have run.
      acu_wait(array_t_, last_to_finish() == Unit::Router ? Unit::Router : Unit::Array, Stall::GlobalResult);
      r.start = acu_t_;
      r.end = acu_t_ += p.cycles;
      break;

    case TimingKind::ProcAccess: case TimingKind::Barrier:
      acu_wait(std::max(array_t_, memory_t_), last_to_finish(),
               p.kind == TimingKind::Barrier ? Stall::Barrier : Stall::GlobalResult);
      r.start = acu_t_;
      r.end = acu_t_ += p.cycles;
      break;
  }
  frontier_ = std::max({frontier_, r.end, acu_t_});
  r.advance = frontier_ - before;
  // The cause the instruction waited longest for, whichever unit waited.
  uint64_t most = r.stall_cycles;
  for (int s = 0; s < kNumStalls; ++s) {
    uint64_t c = stalls_.cycles[s] - stalls_before.cycles[s];
    if (c > most) { most = c; r.stall = Stall(s); }
  }
  r.stall_cycles = most;
  return r;
}

// ---- the trace's text form: a header, then deflated little-endian varints, base64

namespace {

void put_varint(std::vector<uint8_t>& out, uint64_t v) {
  while (v >= 0x80) { out.push_back(uint8_t(v) | 0x80); v >>= 7; }
  out.push_back(uint8_t(v));
}

struct Reader {
  const std::vector<uint8_t>& b;
  size_t i = 0;
  uint64_t varint() {
    uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (i >= b.size()) throw UserError("error: the timing trace is truncated");
      uint8_t c = b[i++];
      v |= uint64_t(c & 0x7f) << shift;
      if (!(c & 0x80)) return v;
    }
    throw UserError("error: the timing trace is corrupt (a number too long)");
  }
};

const char kB64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::vector<uint8_t>& in) {
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (size_t i = 0; i < in.size(); i += 3) {
    uint32_t v = uint32_t(in[i]) << 16 | (i + 1 < in.size() ? uint32_t(in[i + 1]) << 8 : 0) | (i + 2 < in.size() ? in[i + 2] : 0);
    out += kB64[v >> 18 & 63];
    out += kB64[v >> 12 & 63];
    out += i + 1 < in.size() ? kB64[v >> 6 & 63] : '=';
    out += i + 2 < in.size() ? kB64[v & 63] : '=';
  }
  return out;
}

std::vector<uint8_t> unbase64(const std::string& in) {
  int8_t map[256];
  std::fill(std::begin(map), std::end(map), int8_t(-1));
  for (int i = 0; i < 64; ++i) map[uint8_t(kB64[i])] = int8_t(i);
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : in) {
    if (c == '=') break;
    int8_t v = map[uint8_t(c)];
    if (v < 0) throw UserError("error: the timing trace is not base64");
    acc = acc << 6 | uint32_t(v);
    bits += 6;
    if (bits >= 8) { bits -= 8; out.push_back(uint8_t(acc >> bits)); }
  }
  return out;
}

constexpr uint64_t kTraceMagic = 0x4d5054494d453031ull;  // "MPTIME01"

}  // namespace

std::string TimingTrace::encode() const {
  std::vector<uint8_t> raw;
  put_varint(raw, kTraceMagic);
  put_varint(raw, code_.size());
  for (const isa::Instr& in : code_) {
    isa::EncodedInstr e = isa::encode(in);
    put_varint(raw, e.w0);
    put_varint(raw, e.w1);
  }
  put_varint(raw, strings_.size());
  for (const std::string& str : strings_) {
    put_varint(raw, str.size());
    raw.insert(raw.end(), str.begin(), str.end());
  }
  put_varint(raw, count_);
  put_varint(raw, runs_.size());
  for (uint32_t v : runs_) put_varint(raw, v);
  put_varint(raw, values_.size());
  for (uint64_t v : values_) put_varint(raw, v);
  uLongf packed_size = compressBound(raw.size());
  std::vector<uint8_t> packed(packed_size + 8);
  for (int i = 0; i < 8; ++i) packed[i] = uint8_t(uint64_t(raw.size()) >> (8 * i));
  if (compress2(packed.data() + 8, &packed_size, raw.data(), raw.size(), 6) != Z_OK)
    throw std::runtime_error("internal error: compressing the timing trace failed");
  packed.resize(packed_size + 8);
  return base64(packed);
}

TimingTrace TimingTrace::decode(const std::string& text, uint64_t max_instructions) {
  std::vector<uint8_t> packed = unbase64(text);
  if (packed.size() < 8) throw UserError("error: the timing trace is truncated");
  uint64_t raw_size = 0;
  for (int i = 0; i < 8; ++i) raw_size |= uint64_t(packed[i]) << (8 * i);
  // Deflate expands at most 1032 to 1, so a size beyond that is a lie; check before allocating.
  if (raw_size > (uint64_t(1) << 32) || raw_size > 1032 * uint64_t(packed.size()))
    throw UserError("error: the timing trace claims an implausible size");
  // Deflate's ratio lets a few MB of stats claim GBs; what the trace will take of host memory is
  // checked before each allocation, the tables' counts bounded by the bytes left to fill them.
  uint64_t need = raw_size;
  check_host_memory(need, "the timing trace");
  std::vector<uint8_t> raw(raw_size);
  uLongf got = raw_size;
  if (uncompress(raw.data(), &got, packed.data() + 8, packed.size() - 8) != Z_OK || got != raw_size)
    throw UserError("error: the timing trace does not inflate");
  Reader rd{raw};
  if (rd.varint() != kTraceMagic) throw UserError("error: not a timing trace of this mpsim (format MPTIME01)");
  TimingTrace t;
  uint64_t ncode = rd.varint();
  if (ncode > (raw.size() - rd.i) / 2) throw UserError("error: the timing trace is corrupt (code size)");  // two varints each
  need += ncode * sizeof(isa::Instr);
  check_host_memory(need, "the timing trace");
  t.code_.resize(ncode);
  for (auto& in : t.code_) {
    isa::EncodedInstr e;
    e.w0 = rd.varint();
    e.w1 = rd.varint();
    std::string why;
    if (!isa::decode(e, &in, &why)) throw UserError("error: the timing trace holds an invalid instruction: " + why);
  }
  uint64_t nstrings = rd.varint();
  if (nstrings > raw.size() - rd.i) throw UserError("error: the timing trace is corrupt (strings)");
  need += nstrings * sizeof(std::string);
  check_host_memory(need, "the timing trace");
  t.strings_.resize(nstrings);
  for (auto& str : t.strings_) {
    uint64_t len = rd.varint();
    if (len > raw.size() - rd.i) throw UserError("error: the timing trace is truncated");
    str.assign(reinterpret_cast<const char*>(raw.data() + rd.i), len);
    rd.i += len;
  }
  t.count_ = rd.varint();
  uint64_t nruns = rd.varint();
  if (nruns > raw.size() - rd.i || nruns % 2) throw UserError("error: the timing trace is corrupt (runs)");
  need += nruns * sizeof(uint32_t);
  check_host_memory(need, "the timing trace");
  t.runs_.resize(nruns);
  uint64_t executed = 0;
  for (size_t i = 0; i < nruns; ++i) {
    uint64_t v = rd.varint();
    if (v > UINT32_MAX) throw UserError("error: the timing trace is corrupt (a run)");
    t.runs_[i] = uint32_t(v);
    if (i % 2) {
      if (uint64_t(t.runs_[i - 1]) + v > ncode) throw UserError("error: the timing trace runs past its code");
      executed += v;
    }
  }
  if (executed != t.count_) throw UserError("error: the timing trace is corrupt (instruction count)");
  if (max_instructions && executed > max_instructions)
    throw UserError("error: the run executed " + std::to_string(executed) + " instructions, more than --max-instructions (" +
                    std::to_string(max_instructions) + "): give a larger limit, or 0 for none, to re-time it");
  uint64_t nvalues = rd.varint();
  if (nvalues > raw.size() - rd.i) throw UserError("error: the timing trace is corrupt (values)");
  need += nvalues * sizeof(uint64_t);
  check_host_memory(need, "the timing trace");
  t.values_.resize(nvalues);
  for (auto& v : t.values_) v = rd.varint();
  uint64_t needed = 0;
  for (size_t r = 0; r < nruns; r += 2)
    for (uint32_t k = 0; k < t.runs_[r + 1]; ++k) needed += records_value(t.code_[t.runs_[r] + k]);
  if (needed != nvalues) throw UserError("error: the timing trace is corrupt (values do not match its code)");
  return t;
}

}  // namespace mpsim
