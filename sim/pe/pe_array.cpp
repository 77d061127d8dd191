#include "sim/pe/pe_array.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "isa/diagnostics.h"
#include "isa/semantics.h"

namespace mpsim {

using isa::DataType;
using isa::Format;
using isa::Instr;
using isa::Opcode;
using isa::OperandKind;
using isa::Sem;

void PeArrayCore::FreeDeleter::operator()(void* p) const { std::free(p); }

namespace {

// The PE state is touched row by row, every PE of a row at once, so the touched part of a large
// array is contiguous: 2 MB pages there take a 512th of the page faults (with 4 KB pages a 16K
// frame spent a tenth of its host time in them) and hold little that is not used. Linux only;
// elsewhere, and where the kernel declines, the pages stay as they are.
void advise_huge_pages(void* p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr uintptr_t kHuge = uintptr_t(2) << 20;
  if (bytes < 8 * kHuge) return;
  const uintptr_t begin = (reinterpret_cast<uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t end = (reinterpret_cast<uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

template <class T>
T* zeroed(size_t n, const char* what, const MachineModel& m) {
  // calloc: PE memory of a 16K machine is 1 GB of host memory that a program mostly never
  // touches; the OS hands out zero pages only where it does.
  void* p = std::calloc(n, sizeof(T));
  if (!p)
    throw UserError("the host cannot hold the " + std::string(what) + " of " + m.name + ": " +
                    std::to_string(n * sizeof(T) >> 20) + " MB for " + std::to_string(m.npe()) + " PEs (pe.memory_bytes = " +
                    std::to_string(m.pe.memory_bytes) + ", pe.registers = " + std::to_string(m.pe.registers) + ")");
  advise_huge_pages(p, n * sizeof(T));
  return static_cast<T*>(p);
}

constexpr bool wide(DataType t) { return isa::is_wide(t); }

// ---- the loop shapes every plural instruction reduces to. `#pragma GCC ivdep`: destination
// and sources may be the same register (padd p1, p1, p2), which is safe because iteration i
// touches index i only; it lets the compiler vectorise without run-time alias checks.

// d[i] = f(i) where enabled.
template <class F>
inline void masked_write(uint32_t* d, const uint8_t* en, uint32_t n, F f) {
#pragma GCC ivdep
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t v = f(i);
    d[i] = en[i] ? v : d[i];
  }
}

// fd[i] = f(i) where enabled, for flags. Flags are bytes and AVX2 has no byte-masked store, so
// the select form above compiles to a branch and a store per PE here. Computing a chunk of values
// for every PE first and merging it with a bit blend (en is 0 or 1) keeps both loops branch-free
// and vectorised. f(i) may read fd[i] (fd may be a source): each chunk is computed before it is
// written, and iteration i touches index i only.
template <class F>
inline void masked_flag_write(uint8_t* fd, const uint8_t* en, uint32_t n, F f) {
  constexpr uint32_t kChunk = 2048;
  alignas(64) uint8_t v[kChunk];
  for (uint32_t base = 0; base < n; base += kChunk) {
    const uint32_t len = std::min(kChunk, n - base), end = base + len;
    // i runs over [base, end) itself, not base + [0, len): the compiler then sees that the index
    // never wraps and vectorises the loop (with base + i it did not: 5x slower compares).
#pragma GCC ivdep
    for (uint32_t i = base; i < end; ++i) v[i - base] = f(i);
    uint8_t* d = fd + base;
    const uint8_t* e = en + base;
#pragma GCC ivdep
    for (uint32_t i = 0; i < len; ++i) {
      const uint8_t m = uint8_t(0u - e[i]);
      d[i] = uint8_t((d[i] & uint8_t(~m)) | (v[i] & m));
    }
  }
}

// Typed read of register arrays (lo, hi: the pair for 64-bit types).
template <class T>
inline T rd(const uint32_t* lo, const uint32_t* hi, uint32_t i) {
  if constexpr (sizeof(T) == 8) return isa::from_words<T>(lo[i], hi[i]);
  else return isa::from_words<T>(lo[i], 0);
}

// Writes a value of type T where enabled.
template <class T, class F>
inline void masked_write_t(uint32_t* dlo, uint32_t* dhi, const uint8_t* en, uint32_t n, F f) {
  if constexpr (sizeof(T) == 8) {
#pragma GCC ivdep
    for (uint32_t i = 0; i < n; ++i) {
      T v = f(i);
      uint32_t lo = isa::lo_word(v), hi = isa::hi_word(v);
      dlo[i] = en[i] ? lo : dlo[i];
      dhi[i] = en[i] ? hi : dhi[i];
    }
  } else {
    masked_write(dlo, en, n, [&](uint32_t i) { return isa::lo_word(f(i)); });
  }
}

// The singular value of a broadcast operand: a singular register (pair) or the immediate.
template <class T>
T scalar_operand(const Instr& in, const uint32_t* s) {
  if (in.xkind == OperandKind::Imm) return isa::from_imm<T>(in.imm);
  if constexpr (sizeof(T) == 8) return isa::from_words<T>(s[in.c], s[in.c + 1]);
  else return isa::from_words<T>(s[in.c], 0);
}

}  // namespace

PeArrayCore::PeArrayCore(const MachineModel& m)
    : nx_(m.nxproc), ny_(m.nyproc), npe_(m.npe()), nregs_(m.pe.registers), nflags_(m.pe.flags),
      mem_bytes_(m.pe.memory_bytes), max_depth_(m.pe.enable_stack_depth),
      path_w_(m.cluster_width * m.mem.clusters_per_path), path_h_(m.cluster_height) {
  stride_ = (npe_ + 63) / 64 * 64;  // each array starts on a cache line
  regs_.reset(zeroed<uint32_t>(size_t(nregs_) * stride_, "registers", m));
  flags_.reset(zeroed<uint8_t>(size_t(nflags_) * stride_, "flags", m));
  enable_.reset(zeroed<uint8_t>(stride_, "enable bits", m));
  mem_.reset(zeroed<uint32_t>(size_t(mem_bytes_ / 4) * stride_, "PE memory", m));
  std::memset(enable_.get(), 1, npe_);
  active_ = npe_;
}

std::string PeArrayCore::pe_name(uint32_t pe) const {
  return "PE " + std::to_string(pe) + " (ixproc " + std::to_string(pe % nx_) + ", iyproc " + std::to_string(pe / nx_) + ")";
}

void PeArrayCore::recount_active() {
  uint32_t c = 0;
  const uint8_t* en = enable_.get();
  for (uint32_t i = 0; i < npe_; ++i) c += en[i];
  active_ = c;
  path_active_valid_ = false;
}

uint32_t PeArrayCore::max_active_per_path() {
  if (path_active_valid_) return path_active_;
  path_active_valid_ = true;
  const uint32_t full = path_w_ * path_h_;
  if (active_ == npe_) return path_active_ = full;
  if (active_ == 0) return path_active_ = 0;
  const uint8_t* en = enable_.get();
  // Per band of path_h_ rows: the enable bits summed down each grid column (a vectorised add of
  // whole rows), then across each path's path_w_ columns.
  column_sum_.resize(nx_);
  uint8_t* col = column_sum_.data();
  uint32_t best = 0;
  for (uint32_t y0 = 0; y0 < ny_ && best < full; y0 += path_h_) {
    std::memcpy(col, en + size_t(y0) * nx_, nx_);
    for (uint32_t y = y0 + 1; y < y0 + path_h_; ++y) {
      const uint8_t* row = en + size_t(y) * nx_;
#pragma GCC ivdep
      for (uint32_t x = 0; x < nx_; ++x) col[x] = uint8_t(col[x] + row[x]);
    }
    for (uint32_t x0 = 0; x0 < nx_; x0 += path_w_) {
      uint32_t n = 0;
      for (uint32_t k = 0; k < path_w_; ++k) n += col[x0 + k];
      best = std::max(best, n);
    }
  }
  return path_active_ = best;
}

void PeArrayCore::check_address(uint32_t pe, uint64_t addr, unsigned bytes) const {
  if (addr + bytes > mem_bytes_)
    throw PeFault(pe, pe_name(pe) + ": PE memory address " + std::to_string(addr) + " out of range (" +
                          std::to_string(bytes) + "-byte access; PE memory is " + std::to_string(mem_bytes_) + " bytes)");
  if (addr % bytes)
    throw PeFault(pe, pe_name(pe) + ": PE memory address " + std::to_string(addr) + " is not aligned to its " +
                          std::to_string(bytes) + "-byte access");
}

// ---------------------------------------------------------------------------- one PE
uint64_t PeArrayCore::read_reg(uint32_t pe, unsigned r, DataType t) const {
  uint64_t lo = reg(r)[pe];
  return wide(t) ? (uint64_t(reg(r + 1)[pe]) << 32 | lo) : lo;
}

void PeArrayCore::write_reg(uint32_t pe, unsigned r, DataType t, uint64_t raw) {
  isa::with_type(t, [&](auto z) {
    using T = decltype(z);
    T v = isa::from_words<T>(uint32_t(raw), uint32_t(raw >> 32));
    reg(r)[pe] = isa::lo_word(v);
    if (wide(t)) reg(r + 1)[pe] = isa::hi_word(v);
  });
}

namespace {
// Byte-lane read and write inside a 32-bit memory word.
inline uint32_t lane_read(uint32_t word, uint32_t byte_off, unsigned bytes) {
  if (bytes == 4) return word;
  uint32_t mask = bytes == 1 ? 0xffu : 0xffffu;
  return (word >> (8 * byte_off)) & mask;
}
inline uint32_t lane_write(uint32_t word, uint32_t byte_off, unsigned bytes, uint32_t v) {
  if (bytes == 4) return v;
  uint32_t mask = (bytes == 1 ? 0xffu : 0xffffu) << (8 * byte_off);
  return (word & ~mask) | ((v << (8 * byte_off)) & mask);
}
// Extends a loaded 8/16-bit value to the register representation of its type.
inline uint32_t extend(DataType t, uint32_t v) {
  switch (t) {
    case DataType::I8: return uint32_t(int32_t(int8_t(v)));
    case DataType::I16: return uint32_t(int32_t(int16_t(v)));
    default: return v;
  }
}
}  // namespace

uint64_t PeArrayCore::read_mem(uint32_t pe, uint32_t addr, DataType t) const {
  unsigned bytes = isa::width_bytes(t);
  check_address(pe, addr, bytes);
  uint32_t w = addr / 4;
  if (bytes == 8) return uint64_t(mem_words(w + 1)[pe]) << 32 | mem_words(w)[pe];
  return extend(t, lane_read(mem_words(w)[pe], addr % 4, bytes));
}

void PeArrayCore::write_mem(uint32_t pe, uint32_t addr, DataType t, uint64_t raw) {
  unsigned bytes = isa::width_bytes(t);
  check_address(pe, addr, bytes);
  uint32_t w = addr / 4;
  if (bytes == 8) {
    mem_words(w)[pe] = uint32_t(raw);
    mem_words(w + 1)[pe] = uint32_t(raw >> 32);
    return;
  }
  uint32_t& word = mem_words(w)[pe];
  word = lane_write(word, addr % 4, bytes, uint32_t(raw));
}

void PeArrayCore::gather_mem(const uint32_t* pe, const uint32_t* addr, const uint8_t* active, uint32_t n, DataType t,
                             uint32_t* lo, uint32_t* hi) const {
  if (isa::width_bytes(t) == 4) {
    for (uint32_t i = 0; i < n; ++i)
      if (active[i]) lo[i] = mem_words(addr[i] / 4)[pe[i]];
    return;
  }
  for (uint32_t i = 0; i < n; ++i) {
    if (!active[i]) continue;
    const uint64_t v = read_mem(pe[i], addr[i], t);
    lo[i] = uint32_t(v);
    if (hi) hi[i] = uint32_t(v >> 32);
  }
}

void PeArrayCore::scatter_mem(const uint32_t* pe, const uint32_t* addr, const uint8_t* active, uint32_t n, DataType t,
                              const uint32_t* lo, const uint32_t* hi) {
  if (isa::width_bytes(t) == 4) {
    for (uint32_t i = 0; i < n; ++i)
      if (active[i]) mem_words(addr[i] / 4)[pe[i]] = lo[i];
    return;
  }
  for (uint32_t i = 0; i < n; ++i)
    if (active[i]) write_mem(pe[i], addr[i], t, lo[i] | (hi ? uint64_t(hi[i]) << 32 : 0));
}

void PeArrayCore::write_bytes(uint32_t pe, uint32_t addr, const uint8_t* data, size_t n) {
  if (uint64_t(addr) + n > mem_bytes_) check_address(pe, uint64_t(addr) + n - 1, 1);
  for (size_t k = 0; k < n; ++k) {
    uint32_t a = addr + uint32_t(k);
    uint32_t& word = mem_words(a / 4)[pe];
    word = lane_write(word, a % 4, 1, data[k]);
  }
}

void PeArrayCore::read_bytes(uint32_t pe, uint32_t addr, uint8_t* data, size_t n) const {
  if (uint64_t(addr) + n > mem_bytes_) check_address(pe, uint64_t(addr) + n - 1, 1);
  for (size_t k = 0; k < n; ++k) {
    uint32_t a = addr + uint32_t(k);
    data[k] = uint8_t(lane_read(mem_words(a / 4)[pe], a % 4, 1));
  }
}

void PeArrayCore::write_words(uint32_t pe, uint32_t addr, const uint32_t* words, size_t n) {
  check_address(pe, addr, 4);
  if (n) check_address(pe, uint64_t(addr) + 4 * (n - 1), 4);
  for (size_t k = 0; k < n; ++k) mem_words(addr / 4 + uint32_t(k))[pe] = words[k];
}

void PeArrayCore::read_words(uint32_t pe, uint32_t addr, uint32_t* words, size_t n) const {
  check_address(pe, addr, 4);
  if (n) check_address(pe, uint64_t(addr) + 4 * (n - 1), 4);
  for (size_t k = 0; k < n; ++k) words[k] = mem_words(addr / 4 + uint32_t(k))[pe];
}

void PeArrayCore::broadcast_bytes(uint32_t addr, const uint8_t* data, size_t n) {
  if (uint64_t(addr) + n > mem_bytes_)
    throw MachineFault("PE data of " + std::to_string(n) + " bytes does not fit in PE memory (" + std::to_string(mem_bytes_) + " bytes)");
  // A whole word is the same on every PE: composed once and filled (a render's .pdata is tens of
  // KB on 16K PEs, and byte by byte it cost 5-7% of the frame's host time). The partial words at
  // either end keep their other bytes.
  for (size_t k = 0; k < n;) {
    const uint32_t a = addr + uint32_t(k);
    uint32_t* words = mem_words(a / 4);
    if (a % 4 == 0 && n - k >= 4) {
      const uint32_t w = uint32_t(data[k]) | uint32_t(data[k + 1]) << 8 | uint32_t(data[k + 2]) << 16 | uint32_t(data[k + 3]) << 24;
      std::fill(words, words + npe_, w);
      k += 4;
    } else {
      for (uint32_t pe = 0; pe < npe_; ++pe) words[pe] = lane_write(words[pe], a % 4, 1, data[k]);
      ++k;
    }
  }
}

// ---------------------------------------------------------------------------- plural execution
// Every instruction the array runs lane by lane is decoded into a PeOp (its kernel and the
// arrays and singular values it reads) and run over a range of PEs. execute() runs one over all
// PEs; run_batch() runs a batch tile by tile, each tile through every instruction, which is the
// same because every kernel is lane-local. The per-PE checks stay in check(), ahead of any
// kernel, so that a fault leaves the state as the instructions before it left it.
namespace {

void k_nop(const PeOp&, uint32_t, uint32_t) {}

template <class T, class P>
inline P* hi_at(P* p, uint32_t b) {
  if constexpr (sizeof(T) == 8) return p + b;
  else return nullptr;
}

template <class T, class S, bool Binary, bool SafeDiv>
void k_arith_rr(const PeOp& o, uint32_t b, uint32_t n) {
  uint32_t* dlo = o.d0 + b;
  uint32_t* dhi = hi_at<T>(o.d1, b);
  const uint32_t* alo = Binary ? o.a0 + b : nullptr;
  const uint32_t* ahi = Binary ? hi_at<T>(o.a1, b) : nullptr;
  const uint32_t* blo = o.b0 + b;
  const uint32_t* bhi = hi_at<T>(o.b1, b);
  const uint8_t* en = o.en + b;
  masked_write_t<T>(dlo, dhi, en, n, [&](uint32_t i) {
    T y = rd<T>(blo, bhi, i);
    // Disabled PEs may hold a zero divisor (check() saw to the enabled ones): divide them by
    // one, their result is discarded, so the host never traps.
    if constexpr (SafeDiv) y = y == T(0) ? T(1) : y;
    return S::apply(Binary ? rd<T>(alo, ahi, i) : T(0), y);
  });
}

template <class T, class S>
void k_arith_rs(const PeOp& o, uint32_t b, uint32_t n) {
  uint32_t* dlo = o.d0 + b;
  uint32_t* dhi = hi_at<T>(o.d1, b);
  const uint32_t* alo = o.a0 + b;
  const uint32_t* ahi = hi_at<T>(o.a1, b);
  const uint8_t* en = o.en + b;
  const T y = isa::from_words<T>(uint32_t(o.x), uint32_t(o.x >> 32));
  masked_write_t<T>(dlo, dhi, en, n, [&](uint32_t i) { return S::apply(rd<T>(alo, ahi, i), y); });
}

// The same value on every PE (a unary operation of a singular operand, a broadcast).
template <class T>
void k_fill(const PeOp& o, uint32_t b, uint32_t n) {
  const T r = isa::from_words<T>(uint32_t(o.x), uint32_t(o.x >> 32));
  masked_write_t<T>(o.d0 + b, hi_at<T>(o.d1, b), o.en + b, n, [&](uint32_t) { return r; });
}

template <isa::Cond C>
struct CmpOp {
  template <class T>
  static uint8_t apply(T a, T b) {
    if constexpr (C == isa::Cond::Eq) return a == b;
    else if constexpr (C == isa::Cond::Ne) return a != b;
    else if constexpr (C == isa::Cond::Lt) return a < b;
    else if constexpr (C == isa::Cond::Le) return a <= b;
    else if constexpr (C == isa::Cond::Gt) return a > b;
    else return a >= b;
  }
};

template <class T, class Cmp, bool Preg>
void k_cmp(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t* alo = o.a0 + b;
  const uint32_t* ahi = hi_at<T>(o.a1, b);
  if constexpr (Preg) {
    const uint32_t* blo = o.b0 + b;
    const uint32_t* bhi = hi_at<T>(o.b1, b);
    masked_flag_write(o.fd + b, o.en + b, n, [&](uint32_t i) -> uint8_t { return Cmp::apply(rd<T>(alo, ahi, i), rd<T>(blo, bhi, i)); });
  } else {
    const T y = isa::from_words<T>(uint32_t(o.x), uint32_t(o.x >> 32));
    masked_flag_write(o.fd + b, o.en + b, n, [&](uint32_t i) -> uint8_t { return Cmp::apply(rd<T>(alo, ahi, i), y); });
  }
}

template <class T, bool Preg>
void k_sel(const PeOp& o, uint32_t b, uint32_t n) {
  const uint8_t* fs = o.fa + b;
  const uint32_t* alo = o.a0 + b;
  const uint32_t* ahi = hi_at<T>(o.a1, b);
  if constexpr (Preg && sizeof(T) == 4) {
    // One word per PE: a bit blend of the two words, which vectorises where the
    // typed select did not.
    const uint32_t* blo = o.b0 + b;
    masked_write(o.d0 + b, o.en + b, n, [&](uint32_t i) {
      const uint32_t m = 0u - uint32_t(fs[i] != 0);
      return (alo[i] & m) | (blo[i] & ~m);
    });
  } else if constexpr (Preg) {
    const uint32_t* blo = o.b0 + b;
    const uint32_t* bhi = hi_at<T>(o.b1, b);
    masked_write_t<T>(o.d0 + b, hi_at<T>(o.d1, b), o.en + b, n, [&](uint32_t i) { return fs[i] ? rd<T>(alo, ahi, i) : rd<T>(blo, bhi, i); });
  } else {
    const T y = isa::from_words<T>(uint32_t(o.x), uint32_t(o.x >> 32));
    masked_write_t<T>(o.d0 + b, hi_at<T>(o.d1, b), o.en + b, n, [&](uint32_t i) { return fs[i] ? rd<T>(alo, ahi, i) : y; });
  }
}

// The rounding mode is a template argument: read per PE at run time it kept the loop scalar.
template <class D, class S, isa::CvtMode Mode>
void k_cvt(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t* alo = o.a0 + b;
  const uint32_t* ahi = hi_at<S>(o.a1, b);
  masked_write_t<D>(o.d0 + b, hi_at<D>(o.d1, b), o.en + b, n, [&](uint32_t i) { return isa::convert<D, S>(rd<S>(alo, ahi, i), Mode); });
}

// i counts from the tile's start; the identity is of the PE, b + i.
void k_id_iproc(const PeOp& o, uint32_t b, uint32_t n) {
  masked_write(o.d0 + b, o.en + b, n, [b](uint32_t i) { return b + i; });
}
void k_id_ixproc(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t nx = o.u;
  masked_write(o.d0 + b, o.en + b, n, [b, nx](uint32_t i) { return (b + i) % nx; });
}
void k_id_iyproc(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t nx = o.u;
  masked_write(o.d0 + b, o.en + b, n, [b, nx](uint32_t i) { return (b + i) / nx; });
}

// Direct loads and stores: d0/d1 the words written (register or memory), a0/a1 those read.
void k_copy(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t* m0 = o.a0 + b;
  masked_write(o.d0 + b, o.en + b, n, [&](uint32_t i) { return m0[i]; });
}
void k_copy2(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t* m0 = o.a0 + b;
  const uint32_t* m1 = o.a1 + b;
  masked_write(o.d0 + b, o.en + b, n, [&](uint32_t i) { return m0[i]; });
  masked_write(o.d1 + b, o.en + b, n, [&](uint32_t i) { return m1[i]; });
}
// 8- and 16-bit accesses: the width and the extension fixed per kernel, so that the loop
// holds no per-PE choice (lane_read and extend, spelt out).
template <unsigned Bytes, bool Signed>
void k_ld_narrow(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t* m0 = o.a0 + b;
  const uint32_t shift = 8 * o.u;
  masked_write(o.d0 + b, o.en + b, n, [&](uint32_t i) {
    uint32_t v = (m0[i] >> shift) & (Bytes == 1 ? 0xffu : 0xffffu);
    if constexpr (Signed) return Bytes == 1 ? uint32_t(int32_t(int8_t(v))) : uint32_t(int32_t(int16_t(v)));
    else return v;
  });
}
template <unsigned Bytes>
void k_st_lane(const PeOp& o, uint32_t b, uint32_t n) {
  uint32_t* m0 = o.d0 + b;
  const uint32_t* r0 = o.a0 + b;
  const uint32_t off = o.u;
  masked_write(m0, o.en + b, n, [&](uint32_t i) { return lane_write(m0[i], off, Bytes, r0[i]); });
}

// Indirect: b0 the per-PE index, x the singular base, mem the PE memory (stride u words apart).
// Index is the word index's type: int32_t where PE memory has under 2^31 words, so that the host
// gathers eight lanes at a time, not four with 64-bit index shuffles; size_t otherwise.
template <class Index>
void k_ldx32(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t* idx = o.b0 + b;
  const uint8_t* en = o.en + b;
  const uint32_t* mem = o.mem + b;
  const uint32_t base = uint32_t(o.x), stride = o.u;
  // Disabled PEs may hold any index; read a safe word for them and discard it.
  masked_write(o.d0 + b, en, n, [&](uint32_t i) {
    uint32_t a = en[i] ? idx[i] + base : 0;
    return mem[Index(a / 4) * Index(stride) + Index(i)];
  });
}
void k_ldx(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t* idx = o.b0 + b;
  const uint8_t* en = o.en + b;
  const uint32_t* mem = o.mem + b;
  const uint32_t base = uint32_t(o.x), stride = o.u, bytes = o.v;
  const DataType t = DataType(o.t);
  // Disabled PEs may hold any index; read a safe word for them and discard it.
  masked_write(o.d0 + b, en, n, [&](uint32_t i) {
    uint32_t a = en[i] ? idx[i] + base : 0;
    return extend(t, lane_read(mem[size_t(a / 4) * stride + i], a % 4, bytes));
  });
}
void k_ldx64(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t* idx = o.b0 + b;
  const uint8_t* en = o.en + b;
  const uint32_t* mem = o.mem + b;
  uint32_t* r0 = o.d0 + b;
  uint32_t* r1 = o.d1 + b;
  const uint32_t base = uint32_t(o.x), stride = o.u;
  for (uint32_t i = 0; i < n; ++i) {
    if (!en[i]) continue;
    uint32_t a = idx[i] + base;
    r0[i] = mem[size_t(a / 4) * stride + i];
    r1[i] = mem[size_t(a / 4 + 1) * stride + i];
  }
}
void k_stx(const PeOp& o, uint32_t b, uint32_t n) {
  const uint32_t* idx = o.b0 + b;
  const uint8_t* en = o.en + b;
  uint32_t* memw = o.memw + b;
  const uint32_t* r0 = o.a0 + b;
  const uint32_t* r1 = o.v == 8 ? o.a1 + b : nullptr;
  const uint32_t base = uint32_t(o.x), stride = o.u, bytes = o.v;
  for (uint32_t i = 0; i < n; ++i) {
    if (!en[i]) continue;
    uint32_t a = idx[i] + base;
    uint32_t& word = memw[size_t(a / 4) * stride + i];
    if (bytes == 8) { word = r0[i]; memw[size_t(a / 4 + 1) * stride + i] = r1[i]; }
    else word = lane_write(word, a % 4, bytes, r0[i]);
  }
}

template <Opcode Op>
void k_fbin(const PeOp& o, uint32_t b, uint32_t n) {
  const uint8_t* fa = o.fa + b;
  const uint8_t* fb = o.fb + b;
  masked_flag_write(o.fd + b, o.en + b, n, [&](uint32_t i) -> uint8_t {
    if constexpr (Op == Opcode::FAND) return fa[i] & fb[i];
    else if constexpr (Op == Opcode::FOR) return fa[i] | fb[i];
    else if constexpr (Op == Opcode::FXOR) return fa[i] ^ fb[i];
    else return fa[i] & (fb[i] ^ 1);  // FANDN
  });
}
template <bool Neg>
void k_fun(const PeOp& o, uint32_t b, uint32_t n) {
  const uint8_t* fa = o.fa + b;
  masked_flag_write(o.fd + b, o.en + b, n, [&](uint32_t i) -> uint8_t { return Neg ? fa[i] ^ 1 : fa[i]; });
}
void k_fset(const PeOp& o, uint32_t b, uint32_t n) {
  const uint8_t v = uint8_t(o.x);
  masked_flag_write(o.fd + b, o.en + b, n, [&](uint32_t) { return v; });
}
void k_pflag(const PeOp& o, uint32_t b, uint32_t n) {
  const uint8_t* fa = o.fa + b;
  masked_write(o.d0 + b, o.en + b, n, [&](uint32_t i) { return uint32_t(fa[i]); });
}

// Enable instructions over a tile, each adding the tile's active PEs after it to *o.active.
inline void count_active(const PeOp& o, const uint8_t* en, uint32_t n) {
  uint32_t c = 0;
  for (uint32_t i = 0; i < n; ++i) c += en[i];
  *o.active += c;
}
template <bool Cond>
void k_en_push(const PeOp& o, uint32_t b, uint32_t n) {  // enpush [f]
  uint8_t* en = o.enw + b;
  uint8_t* saved = o.saved + b;
  std::memcpy(saved, en, n);
  if constexpr (Cond) {
    const uint8_t* f = o.fa + b;
    std::memcpy(o.cond + b, f, n);
#pragma GCC ivdep
    for (uint32_t i = 0; i < n; ++i) en[i] &= f[i];
  }
  count_active(o, en, n);
}
void k_en_all(const PeOp& o, uint32_t b, uint32_t n) {  // enall
  std::memcpy(o.saved + b, o.enw + b, n);
  std::memset(o.enw + b, 1, n);
  *o.active += n;
}
void k_en_else(const PeOp& o, uint32_t b, uint32_t n) {
  uint8_t* en = o.enw + b;
  const uint8_t* saved = o.saved + b;
  const uint8_t* cond = o.cond + b;
#pragma GCC ivdep
  for (uint32_t i = 0; i < n; ++i) en[i] = saved[i] & (cond[i] ^ 1);
  count_active(o, en, n);
}
void k_en_pop(const PeOp& o, uint32_t b, uint32_t n) {
  std::memcpy(o.enw + b, o.saved + b, n);
  count_active(o, o.enw + b, n);
}
void k_en_and(const PeOp& o, uint32_t b, uint32_t n) {
  uint8_t* en = o.enw + b;
  const uint8_t* f = o.fa + b;
#pragma GCC ivdep
  for (uint32_t i = 0; i < n; ++i) en[i] &= f[i];
  count_active(o, en, n);
}

// The raw bits of a singular operand (register pair or immediate) as type T holds them.
template <class T>
uint64_t raw_of(T v) { return uint64_t(isa::hi_word(v)) << 32 | isa::lo_word(v); }

uint64_t direct_address(const Instr& in, const uint32_t* s) {
  return (uint64_t(in.b == isa::kNoReg ? 0 : s[in.b]) + uint64_t(in.imm)) & 0xffffffffu;  // 32-bit words on both sides
}
uint32_t indirect_base(const Instr& in, const uint32_t* s) {
  return uint32_t((in.b == isa::kNoReg ? 0 : s[in.b]) + uint64_t(in.imm));
}

}  // namespace

bool PeArrayCore::lane_local(const Instr& in) {
  switch (isa::op_info(in.op).format) {
    case Format::P_BIN: case Format::P_UN: case Format::P_CMP: case Format::P_SEL: case Format::P_CVT:
    case Format::P_ID: case Format::P_LD: case Format::P_ST: case Format::P_LDX: case Format::P_STX:
    case Format::F_BIN: case Format::F_UN: case Format::F_SET: case Format::P_FLAG:
      return true;
    default:
      return false;
  }
}

bool PeArrayCore::needs_check(const Instr& in, const uint32_t* s) const {
  const isa::OpInfo& info = isa::op_info(in.op);
  switch (info.format) {
    case Format::P_BIN:
      return isa::with_type(in.t, [&](auto z) -> bool {
        using T = decltype(z);
        if constexpr (std::is_integral_v<T>) {
          if (info.sem != Sem::Div && info.sem != Sem::Rem) return false;
          return in.xkind == OperandKind::Preg || scalar_operand<T>(in, s) == T(0);
        }
        return false;
      });
    case Format::P_LD: case Format::P_ST: {
      uint64_t addr = direct_address(in, s);
      unsigned bytes = isa::width_bytes(in.t);
      return addr + bytes > mem_bytes_ || addr % bytes;
    }
    case Format::P_LDX: case Format::P_STX:
      return true;
    default:
      return false;
  }
}

bool PeArrayCore::check(const Instr& in, const uint32_t* s) const {
  const isa::OpInfo& info = isa::op_info(in.op);
  const uint8_t* en = enable_.get();
  const uint32_t n = npe_;
  switch (info.format) {
    case Format::P_BIN:
      return isa::with_type(in.t, [&](auto z) -> bool {
        using T = decltype(z);
        if constexpr (std::is_integral_v<T>) {
          if (info.sem != Sem::Div && info.sem != Sem::Rem) return true;
          if (in.xkind == OperandKind::Preg) {
            const uint32_t* blo = reg(in.c);
            const uint32_t* bhi = wide(in.t) ? reg(in.c + 1) : nullptr;
            for (uint32_t i = 0; i < n; ++i)
              if (en[i] && rd<T>(blo, bhi, i) == T(0)) throw PeFault(i, pe_name(i) + ": integer division by zero");
          } else if (scalar_operand<T>(in, s) == T(0)) {
            for (uint32_t i = 0; i < n; ++i) if (en[i]) throw PeFault(i, pe_name(i) + ": integer division by zero");
            return false;  // nothing enabled: nothing divides
          }
        }
        return true;
      });
    case Format::P_LD: case Format::P_ST: {
      // One address for all: check once (name the first active PE).
      uint32_t who = 0;
      while (who < n && !en[who]) ++who;
      if (who == n) return false;  // nothing enabled: no access, no fault
      check_address(who, direct_address(in, s), isa::width_bytes(in.t));
      return true;
    }
    case Format::P_LDX: case Format::P_STX: {
      uint32_t base = indirect_base(in, s);
      unsigned bytes = isa::width_bytes(in.t);
      const uint32_t* idx = reg(in.c);
      // Every address inside and aligned, the common case, in one pass without branches (it
      // vectorises); the PE to name only when there is one. Widths are powers of two.
      const uint32_t last = mem_bytes_ >= bytes ? uint32_t(mem_bytes_ - bytes) : 0;
      const uint32_t misaligned = bytes - 1;
      uint8_t any = mem_bytes_ < bytes;
      for (uint32_t i = 0; i < n; ++i) {
        const uint32_t a = idx[i] + base;
        any |= uint8_t(en[i] != 0) & (uint8_t(a > last) | uint8_t((a & misaligned) != 0));
      }
      if (!any) return true;
      for (uint32_t i = 0; i < n; ++i)
        if (en[i]) {
          uint32_t a = idx[i] + base;
          if (uint64_t(a) + bytes > mem_bytes_ || a % bytes) check_address(i, a, bytes);
        }
      return true;
    }
    default:
      return true;
  }
}

PeOp PeArrayCore::decode(const Instr& in, const uint32_t* s) {
  const isa::OpInfo& info = isa::op_info(in.op);
  PeOp o;
  o.en = enable_.get();
  auto hi = [&](unsigned r, DataType t) -> uint32_t* { return wide(t) ? reg(r + 1) : nullptr; };
  switch (info.format) {
    case Format::P_BIN:
    case Format::P_UN: {
      const bool binary = info.format == Format::P_BIN;
      o.d0 = reg(in.a);
      o.d1 = hi(in.a, in.t);
      if (binary) { o.a0 = reg(in.b); o.a1 = hi(in.b, in.t); }
      isa::with_type(in.t, [&](auto z) {
        using T = decltype(z);
        isa::with_sem(info.sem, [&](auto sem) {
          using S = decltype(sem);
          if (in.xkind == OperandKind::Preg) {
            o.b0 = reg(in.c);
            o.b1 = hi(in.c, in.t);
            constexpr bool safe = std::is_integral_v<T> && (std::is_same_v<S, isa::SemDiv> || std::is_same_v<S, isa::SemRem>);
            o.run = binary ? &k_arith_rr<T, S, true, safe> : &k_arith_rr<T, S, false, safe>;
          } else if (binary) {
            o.x = raw_of(scalar_operand<T>(in, s));
            o.run = &k_arith_rs<T, S>;
          } else {
            o.x = raw_of(S::apply(T(0), scalar_operand<T>(in, s)));  // the same value on every PE
            o.run = &k_fill<T>;
          }
        });
      });
      return o;
    }

    case Format::P_CMP: {
      o.fd = flag(in.a);
      o.a0 = reg(in.b);
      o.a1 = hi(in.b, in.t);
      const bool preg = in.xkind == OperandKind::Preg;
      if (preg) { o.b0 = reg(in.c); o.b1 = hi(in.c, in.t); }
      isa::with_type(in.t, [&](auto z) {
        using T = decltype(z);
        if (!preg) o.x = raw_of(scalar_operand<T>(in, s));
        auto pick = [&](auto cmp) {
          using C = decltype(cmp);
          o.run = preg ? &k_cmp<T, C, true> : &k_cmp<T, C, false>;
        };
        switch (static_cast<isa::Cond>(in.sub)) {
          case isa::Cond::Eq: pick(CmpOp<isa::Cond::Eq>{}); break;
          case isa::Cond::Ne: pick(CmpOp<isa::Cond::Ne>{}); break;
          case isa::Cond::Lt: pick(CmpOp<isa::Cond::Lt>{}); break;
          case isa::Cond::Le: pick(CmpOp<isa::Cond::Le>{}); break;
          case isa::Cond::Gt: pick(CmpOp<isa::Cond::Gt>{}); break;
          case isa::Cond::Ge: pick(CmpOp<isa::Cond::Ge>{}); break;
          default: break;
        }
      });
      if (!o.run) o.run = &k_nop;  // no such condition: the flag is left as it was
      return o;
    }

    case Format::P_SEL: {
      o.fa = flag(in.d);
      o.d0 = reg(in.a);
      o.d1 = hi(in.a, in.t);
      o.a0 = reg(in.b);
      o.a1 = hi(in.b, in.t);
      const bool preg = in.xkind == OperandKind::Preg;
      if (preg) { o.b0 = reg(in.c); o.b1 = hi(in.c, in.t); }
      isa::with_type(in.t, [&](auto z) {
        using T = decltype(z);
        if (preg) o.run = &k_sel<T, true>;
        else { o.x = raw_of(scalar_operand<T>(in, s)); o.run = &k_sel<T, false>; }
      });
      return o;
    }

    case Format::P_CVT: {
      o.d0 = reg(in.a);
      o.d1 = hi(in.a, in.t);
      o.a0 = reg(in.b);
      o.a1 = hi(in.b, in.t2);
      const isa::CvtMode mode = isa::cvt_mode(info.sem);
      isa::with_type(in.t, [&](auto zd) {
        using D = decltype(zd);
        isa::with_type(in.t2, [&](auto zs) {
          using S = decltype(zs);
          if constexpr (std::is_floating_point_v<S>) {
            o.run = mode == isa::CvtMode::Round ? &k_cvt<D, S, isa::CvtMode::Round>
                  : mode == isa::CvtMode::Floor ? &k_cvt<D, S, isa::CvtMode::Floor> : &k_cvt<D, S, isa::CvtMode::Trunc>;
          } else {
            o.run = &k_cvt<D, S, isa::CvtMode::Trunc>;  // an integer source has nothing to round
          }
        });
      });
      return o;
    }

    case Format::P_ID: {
      o.d0 = reg(in.a);
      o.u = nx_;
      auto sel = static_cast<isa::IdSel>(in.sub);
      o.run = sel == isa::IdSel::Iproc ? &k_id_iproc : sel == isa::IdSel::Ixproc ? &k_id_ixproc : &k_id_iyproc;
      return o;
    }

    case Format::P_LD:
    case Format::P_ST: {
      // check() has seen the address in range (or no PE enabled, and then no kernel runs).
      uint64_t addr = direct_address(in, s);
      unsigned bytes = isa::width_bytes(in.t);
      uint32_t w = uint32_t(addr / 4);
      o.u = uint32_t(addr % 4);
      o.v = bytes;
      o.t = uint8_t(in.t);
      if (info.format == Format::P_LD) {
        o.d0 = reg(in.a);
        o.a0 = mem_words(w);
        if (bytes == 8) { o.d1 = reg(in.a + 1); o.a1 = mem_words(w + 1); o.run = &k_copy2; }
        else if (bytes == 4) o.run = &k_copy;
        else if (in.t == DataType::I8) o.run = &k_ld_narrow<1, true>;
        else if (in.t == DataType::U8) o.run = &k_ld_narrow<1, false>;
        else if (in.t == DataType::I16) o.run = &k_ld_narrow<2, true>;
        else o.run = &k_ld_narrow<2, false>;
      } else {
        o.d0 = mem_words(w);
        o.a0 = reg(in.a);
        if (bytes == 8) { o.d1 = mem_words(w + 1); o.a1 = reg(in.a + 1); o.run = &k_copy2; }
        else o.run = bytes == 4 ? &k_copy : bytes == 2 ? &k_st_lane<2> : &k_st_lane<1>;
      }
      return o;
    }

    case Format::P_LDX:
    case Format::P_STX: {
      unsigned bytes = isa::width_bytes(in.t);
      o.x = indirect_base(in, s);
      o.u = stride_;
      o.v = bytes;
      o.t = uint8_t(in.t);
      o.b0 = reg(in.c);
      o.mem = mem_.get();
      o.memw = mem_.get();
      if (info.format == Format::P_LDX) {
        o.d0 = reg(in.a);
        if (bytes == 8) { o.d1 = reg(in.a + 1); o.run = &k_ldx64; }
        else if (bytes == 4) o.run = uint64_t(mem_bytes_ / 4) * stride_ < (uint64_t(1) << 31) ? &k_ldx32<int32_t> : &k_ldx32<size_t>;
        else o.run = &k_ldx;
      } else {
        o.a0 = reg(in.a);
        if (bytes == 8) o.a1 = reg(in.a + 1);
        o.run = &k_stx;
      }
      return o;
    }

    case Format::F_BIN:
      o.fd = flag(in.a);
      o.fa = flag(in.b);
      o.fb = flag(in.c);
      switch (in.op) {
        case Opcode::FAND: o.run = &k_fbin<Opcode::FAND>; break;
        case Opcode::FOR: o.run = &k_fbin<Opcode::FOR>; break;
        case Opcode::FXOR: o.run = &k_fbin<Opcode::FXOR>; break;
        default: o.run = &k_fbin<Opcode::FANDN>; break;
      }
      return o;
    case Format::F_UN:
      o.fd = flag(in.a);
      o.fa = flag(in.b);
      o.run = in.op == Opcode::FNOT ? &k_fun<true> : &k_fun<false>;
      return o;
    case Format::F_SET:
      o.fd = flag(in.a);
      o.x = uint8_t(in.imm);
      o.run = &k_fset;
      return o;
    case Format::P_FLAG:
      o.d0 = reg(in.a);
      o.fa = flag(in.b);
      o.run = &k_pflag;
      return o;

    default:
      throw MachineFault(std::string("the PE array cannot execute ") + info.mnemonic + " lane by lane");
  }
}

void PeArrayCore::run_batch(const PeOp* ops, size_t count, bool enables) {
  if (count == 1) ops[0].run(ops[0], 0, npe_);
  else
    for (uint32_t b = 0; b < npe_; b += tile_) {
      const uint32_t len = std::min(tile_, npe_ - b);
      for (size_t k = 0; k < count; ++k) ops[k].run(ops[k], b, len);
    }
  if (enables) recount_active();
}

bool PeArrayCore::enable_lane_local(const Instr& in) {
  switch (in.op) {
    case Opcode::ENPUSH: case Opcode::ENELSE: case Opcode::ENPOP: case Opcode::ENAND: case Opcode::ENALL:
      return true;
    default:
      return false;  // enclr writes as many saved entries as it names
  }
}

PeOp PeArrayCore::decode_enable(const Instr& in, uint32_t* active) {
  PeOp o;
  o.enw = enable_.get();
  o.en = o.enw;
  o.active = active;
  switch (in.op) {
    case Opcode::ENPUSH: {
      StackEntry& e = push_entry();
      o.saved = e.saved.data();
      if (in.b != isa::kNoReg) {
        e.cond.resize(npe_);
        e.has_cond = true;
        o.cond = e.cond.data();
        o.fa = flag(in.b);
        o.run = &k_en_push<true>;
      } else {
        o.run = &k_en_push<false>;
      }
      return o;
    }
    case Opcode::ENELSE: {
      if (stack_.empty()) throw MachineFault("enelse with an empty enable stack");
      StackEntry& e = stack_.back();
      if (!e.has_cond) throw MachineFault("enelse on an enable-stack entry pushed without a condition");
      o.saved = e.saved.data();
      o.cond = e.cond.data();
      o.run = &k_en_else;
      return o;
    }
    case Opcode::ENPOP: {
      if (stack_.empty()) throw MachineFault("enpop with an empty enable stack");
      // The entry's masks move to the spares with their buffers: a later push in the same batch
      // that takes them writes each PE's byte after this pop has read it (tile order is program
      // order for each PE).
      o.saved = stack_.back().saved.data();
      spare_.push_back(std::move(stack_.back()));
      stack_.pop_back();
      o.run = &k_en_pop;
      return o;
    }
    case Opcode::ENAND:
      o.fa = flag(in.b);
      o.run = &k_en_and;
      return o;
    case Opcode::ENALL:
      o.saved = push_entry().saved.data();
      o.run = &k_en_all;
      return o;
    default:
      throw MachineFault("not an enable instruction fused execution takes");
  }
}

PeArrayCore::StackEntry& PeArrayCore::push_entry() {
  if (stack_.size() >= max_depth_)
    throw MachineFault("enable stack overflow: plural control flow nests deeper than pe.enable_stack_depth = " + std::to_string(max_depth_));
  if (!spare_.empty()) { stack_.push_back(std::move(spare_.back())); spare_.pop_back(); }
  else stack_.emplace_back();
  StackEntry& e = stack_.back();
  e.saved.resize(npe_);
  e.has_cond = false;
  return e;
}

void PeArrayCore::execute(const Instr& in, const uint32_t* s) {
  const isa::OpInfo& info = isa::op_info(in.op);
  switch (info.format) {
    case Format::EN_OPTF: case Format::EN_F: case Format::EN_N: case Format::EN_NONE:
      enable_op(in);
      return;
    case Format::P_SCAN:
      scan(in);
      return;
    default:
      break;
  }
  if (!lane_local(in)) throw MachineFault(std::string("the PE array cannot execute ") + info.mnemonic);
  if (!check(in, s)) return;
  PeOp op = decode(in, s);
  op.run(op, 0, npe_);
}

void PeArrayCore::scan(const Instr& in) {
  const uint8_t* en = enable_.get();
  const uint32_t n = npe_;
  auto op = static_cast<isa::ReduceOp>(in.sub);
  const uint8_t* seg = in.d == isa::kNoReg ? nullptr : flag(in.d);
  isa::with_type(in.t, [&](auto z) {
    using T = decltype(z);
    uint32_t* dlo = reg(in.a);
    uint32_t* dhi = wide(in.t) ? reg(in.a + 1) : nullptr;
    const uint32_t* alo = reg(in.b);
    const uint32_t* ahi = wide(in.t) ? reg(in.b + 1) : nullptr;
    // Inclusive, in iproc order over the active PEs; a set segment flag on an active PE
    // starts a new segment there.
    T acc = isa::reduce_identity<T>(op);
    for (uint32_t i = 0; i < n; ++i) {
      if (!en[i]) continue;
      if (seg && seg[i]) acc = isa::reduce_identity<T>(op);
      acc = isa::reduce_step(op, acc, rd<T>(alo, ahi, i));
      dlo[i] = isa::lo_word(acc);
      if constexpr (sizeof(T) == 8) dhi[i] = isa::hi_word(acc);
    }
  });
}
uint64_t PeArrayCore::reduce(const Instr& in) {
  auto op = static_cast<isa::ReduceOp>(in.sub);
  const uint8_t* en = enable_.get();
  return isa::with_type(in.t, [&](auto z) -> uint64_t {
    using T = decltype(z);
    const uint32_t* lo = reg(in.b);
    const uint32_t* hi = wide(in.t) ? reg(in.b + 1) : nullptr;
    T acc = isa::reduce_identity<T>(op);
    if constexpr (std::is_floating_point_v<T>) {
      // Floats: a balanced pairwise tree over the PEs in iproc order (disabled PEs contribute
      // the identity), the order a hardware reduction tree would combine them.
      std::vector<T> level(npe_);
      for (uint32_t i = 0; i < npe_; ++i) level[i] = en[i] ? rd<T>(lo, hi, i) : isa::reduce_identity<T>(op);
      size_t m = npe_;
      while (m > 1) {
        size_t half = (m + 1) / 2;
        for (size_t k = 0; k < m / 2; ++k) level[k] = isa::reduce_step(op, level[2 * k], level[2 * k + 1]);
        if (m % 2) level[m / 2] = level[m - 1];
        m = half;
      }
      acc = npe_ ? level[0] : acc;
    } else {
      for (uint32_t i = 0; i < npe_; ++i) if (en[i]) acc = isa::reduce_step(op, acc, rd<T>(lo, hi, i));
    }
    return uint64_t(isa::hi_word(acc)) << 32 | isa::lo_word(acc);
  });
}

bool PeArrayCore::any_flag(unsigned f) const {
  const uint8_t* en = enable_.get();
  const uint8_t* fl = flag(f);
  uint8_t any = 0;
  for (uint32_t i = 0; i < npe_; ++i) any |= en[i] & fl[i];
  return any;
}

// ---------------------------------------------------------------------------- the enable stack
void PeArrayCore::enable_op(const Instr& in) {
  uint8_t* en = enable_.get();
  const uint32_t n = npe_;
  // By value: were en and n captured by reference, every byte store in the loops below could alias
  // them, and the compiler would reload both per PE instead of vectorising.
  auto push = [this, en, n]() -> StackEntry& {
    StackEntry& e = push_entry();
    std::memcpy(e.saved.data(), en, n);
    return e;
  };
  switch (in.op) {
    case Opcode::ENPUSH: {
      StackEntry& e = push();
      if (in.b != isa::kNoReg) {
        const uint8_t* f = flag(in.b);
        e.cond.assign(f, f + n);
        e.has_cond = true;
#pragma GCC ivdep
        for (uint32_t i = 0; i < n; ++i) en[i] &= f[i];
      }
      break;
    }
    case Opcode::ENELSE: {
      if (stack_.empty()) throw MachineFault("enelse with an empty enable stack");
      StackEntry& e = stack_.back();
      if (!e.has_cond) throw MachineFault("enelse on an enable-stack entry pushed without a condition");
#pragma GCC ivdep
      for (uint32_t i = 0; i < n; ++i) en[i] = e.saved[i] & (e.cond[i] ^ 1);
      break;
    }
    case Opcode::ENPOP: {
      if (stack_.empty()) throw MachineFault("enpop with an empty enable stack");
      std::memcpy(en, stack_.back().saved.data(), n);
      spare_.push_back(std::move(stack_.back()));
      stack_.pop_back();
      break;
    }
    case Opcode::ENAND: {
      const uint8_t* f = flag(in.b);
#pragma GCC ivdep
      for (uint32_t i = 0; i < n; ++i) en[i] &= f[i];
      break;
    }
    case Opcode::ENALL: {
      push();
      std::memset(en, 1, n);
      break;
    }
    case Opcode::ENCLR: {
      uint32_t levels = uint32_t(in.imm);
      if (levels > stack_.size())
        throw MachineFault("enclr " + std::to_string(levels) + " with only " + std::to_string(stack_.size()) + " enable-stack entries");
      for (uint32_t k = 0; k < levels; ++k) {
        std::vector<uint8_t>& saved = stack_[stack_.size() - 1 - k].saved;
#pragma GCC ivdep
        for (uint32_t i = 0; i < n; ++i) saved[i] &= en[i] ^ 1;
      }
      std::memset(en, 0, n);
      break;
    }
    default:
      throw MachineFault("not an enable instruction");
  }
  recount_active();
}

}  // namespace mpsim
