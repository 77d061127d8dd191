// The PE array's state and plural execution: plain C++, no SystemC (the PeArray module wraps it).
//
// Everything is structure-of-arrays over the PEs so that each plural instruction is one tight
// loop the compiler vectorises: register r of every PE is one array, flag f one byte array, the
// enable bits one byte array, and PE memory is word-interleaved (word w of every PE contiguous)
// so that a direct load reads consecutive host memory. Disabled PEs spend the time (the cost
// model charges every instruction) but their state is never written.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "isa/isa.h"
#include "sim/timing/machine_model.h"

namespace mpsim {

// An error in a simulated run that one PE caused (address out of range, division by zero).
class PeFault : public std::runtime_error {
 public:
  PeFault(uint32_t pe, const std::string& what) : std::runtime_error(what), pe(pe) {}
  uint32_t pe;
};

// An error in a simulated run not tied to one PE (enable stack overflow, bad ACU address).
class MachineFault : public std::runtime_error {
 public:
  explicit MachineFault(const std::string& what) : std::runtime_error(what) {}
};

// A plural instruction decoded against the PE array's state: its loop and the arrays and
// singular values it works on, resolved when the ACU issues it (later singular instructions may
// change the registers it read). Every kernel is lane-local: PE i reads and writes index i only,
// so a batch of them run tile by tile over the PEs gives what they give one after another.
struct PeOp {
  using Kernel = void (*)(const PeOp&, uint32_t begin, uint32_t n);
  Kernel run = nullptr;
  uint32_t* d0 = nullptr;  // written: a register (pair) or PE memory words
  uint32_t* d1 = nullptr;
  const uint32_t* a0 = nullptr;  // read: first operand (pair), or the words a load or store copies
  const uint32_t* a1 = nullptr;
  const uint32_t* b0 = nullptr;  // read: second operand (pair), or an indirect access's index
  const uint32_t* b1 = nullptr;
  uint8_t* fd = nullptr;
  const uint8_t* fa = nullptr;
  const uint8_t* fb = nullptr;
  const uint8_t* en = nullptr;
  const uint32_t* mem = nullptr;  // indirect accesses: all of PE memory
  uint32_t* memw = nullptr;
  uint64_t x = 0;  // a singular operand's raw bits, a constant result, or an indirect base
  uint32_t u = 0, v = 0;  // a conversion's mode, nxproc, a byte offset or stride; access bytes
  uint8_t t = 0;          // a narrow load's type
  // Enable instructions: the enable bits written, the stack entry's saved bits and condition
  // (resolved at issue, where the stack's depth is decided), and where each tile adds the count
  // of PEs it leaves active (the active count after the instruction, for the statistics).
  uint8_t* enw = nullptr;
  uint8_t* saved = nullptr;
  uint8_t* cond = nullptr;
  uint32_t* active = nullptr;
};

class PeArrayCore {
 public:
  explicit PeArrayCore(const MachineModel& m);

  uint32_t npe() const { return npe_; }
  uint32_t nx() const { return nx_; }
  uint32_t ny() const { return ny_; }
  uint32_t memory_bytes() const { return mem_bytes_; }
  uint32_t registers() const { return nregs_; }
  uint32_t flags() const { return nflags_; }

  // ---- state, structure of arrays
  uint32_t* reg(unsigned r) { return regs_.get() + size_t(r) * stride_; }
  const uint32_t* reg(unsigned r) const { return regs_.get() + size_t(r) * stride_; }
  uint8_t* flag(unsigned f) { return flags_.get() + size_t(f) * stride_; }
  const uint8_t* flag(unsigned f) const { return flags_.get() + size_t(f) * stride_; }
  uint8_t* enable() { path_active_valid_ = false; return enable_.get(); }
  const uint8_t* enable() const { return enable_.get(); }
  uint32_t active_count() const { return active_; }
  uint32_t enable_depth() const { return uint32_t(stack_.size()); }
  uint32_t* mem_words(uint32_t word) { return mem_.get() + size_t(word) * stride_; }
  const uint32_t* mem_words(uint32_t word) const { return mem_.get() + size_t(word) * stride_; }

  // ---- plural instructions (compute, memory, flags, enable, scans): s is the ACU's register
  // file, for singular operands (broadcasts, base addresses).
  void execute(const isa::Instr& in, const uint32_t* s);

  // ---- the same in parts, for fused execution (the ACU defers runs of lane-local instructions
  // and runs them as one batch). execute() is check(), decode() and the kernel over all PEs.
  // Whether the instruction is one decode() takes (computing, flags, PE memory).
  static bool lane_local(const isa::Instr& in);
  // Whether it can fault on some PE given the singular operands (an indirect address, a plural
  // divisor, a direct address out of range): then check() must see the state before it runs.
  bool needs_check(const isa::Instr& in, const uint32_t* s) const;
  // Throws the PeFault execute() would; false when the instruction would do nothing at all.
  bool check(const isa::Instr& in, const uint32_t* s) const;
  PeOp decode(const isa::Instr& in, const uint32_t* s);
  // Enable instructions but enclr: the stack's push or pop happens here, with the faults
  // execute() would throw (overflow, an empty stack); the kernel moves the bits. `active` gets the
  // active count after it, once the batch has run.
  static bool enable_lane_local(const isa::Instr& in);
  PeOp decode_enable(const isa::Instr& in, uint32_t* active);
  // Runs the ops in order, each tile of tile() PEs through all of them before the next tile.
  // `enables`: the batch holds enable instructions (the active count is counted again after).
  void run_batch(const PeOp* ops, size_t count, bool enables = false);
  uint32_t tile() const { return tile_; }
  void set_tile(uint32_t pes) { tile_ = std::max<uint32_t>(64, pes / 64 * 64); }
  // Reductions and global OR return their singular result as raw 64 bits.
  uint64_t reduce(const isa::Instr& in);
  bool any_flag(unsigned f) const;

  // ---- one PE, from the ACU (proc[pe]) or the front end; enable bits do not matter.
  uint64_t read_reg(uint32_t pe, unsigned r, isa::DataType t) const;
  void write_reg(uint32_t pe, unsigned r, isa::DataType t, uint64_t raw);
  uint64_t read_mem(uint32_t pe, uint32_t addr, isa::DataType t) const;   // checks range, alignment
  void write_mem(uint32_t pe, uint32_t addr, isa::DataType t, uint64_t raw);
  // The router's accesses: for each active i, the memory of PE pe[i] at addr[i] (checked by the
  // caller) is read into lo[i] (hi[i]: a 64-bit type's high word), or written from them, in PE
  // order, so that the highest-numbered writer to a place is the one that stays. One tight loop
  // of independent loads, where a call per message waited on each one's cache miss.
  void gather_mem(const uint32_t* pe, const uint32_t* addr, const uint8_t* active, uint32_t n, isa::DataType t,
                  uint32_t* lo, uint32_t* hi) const;
  void scatter_mem(const uint32_t* pe, const uint32_t* addr, const uint8_t* active, uint32_t n, isa::DataType t,
                   const uint32_t* lo, const uint32_t* hi);
  void write_bytes(uint32_t pe, uint32_t addr, const uint8_t* data, size_t n);
  void read_bytes(uint32_t pe, uint32_t addr, uint8_t* data, size_t n) const;
  // Aligned 32-bit words of one PE, for the front end's bulk loads and read-backs (checked).
  void write_words(uint32_t pe, uint32_t addr, const uint32_t* words, size_t n);
  void read_words(uint32_t pe, uint32_t addr, uint32_t* words, size_t n) const;
  // The same bytes at the same address on every PE (a program's .pdata).
  void broadcast_bytes(uint32_t addr, const uint8_t* data, size_t n);

  // Checks an access of `bytes` at `addr` (throws PeFault naming the PE and the address).
  void check_address(uint32_t pe, uint64_t addr, unsigned bytes) const;

  void recount_active();
  // Active PEs on the busiest memory path (a path: clusters_per_path clusters side by side in a
  // row of clusters): what a plural load or store costs the memory units. Kept until the enable
  // bits change.
  uint32_t max_active_per_path();
  std::string pe_name(uint32_t pe) const;  // "PE 1234 (ixproc 82, iyproc 9)"

 private:
  void enable_op(const isa::Instr& in);
  struct StackEntry;
  StackEntry& push_entry();  // checks the depth; the entry's masks sized, not yet written
  void scan(const isa::Instr& in);

  uint32_t nx_, ny_, npe_, stride_, nregs_, nflags_, mem_bytes_, max_depth_;
  // PEs per tile of a fused batch: a multiple of 64 (cache lines of every array), small enough
  // that a batch's registers and flags for one tile stay in L1/L2.
  uint32_t tile_ = 1024;
  uint32_t path_w_, path_h_;  // a memory path's PEs: a path_w_ x path_h_ tile of the grid
  bool path_active_valid_ = false;
  uint32_t path_active_ = 0;
  std::vector<uint8_t> column_sum_;  // max_active_per_path's scratch: one band's column sums
  struct FreeDeleter { void operator()(void* p) const; };
  std::unique_ptr<uint32_t[], FreeDeleter> regs_, mem_;
  std::unique_ptr<uint8_t[], FreeDeleter> flags_, enable_;
  uint32_t active_ = 0;
  struct StackEntry {
    std::vector<uint8_t> saved, cond;
    bool has_cond = false;
  };
  std::vector<StackEntry> stack_;
  std::vector<StackEntry> spare_;  // popped entries kept to avoid reallocating their masks
};

}  // namespace mpsim
