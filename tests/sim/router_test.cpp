// Router data movement: every message arrives exactly once, at the right PE and address, for
// the classic patterns; rounds are never below the busiest port's load; fetch returns what a
// send left; conflicting sends to one address resolve in delivery order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>

#include "sim/net/router.h"
#include "tests/sim/harness.h"

using namespace mpsim;
using namespace mpsim::test;
using isa::Instr;
using isa::Opcode;

namespace {

std::vector<uint32_t> pattern(const std::string& name, const MachineModel& m) {
  const uint32_t n = m.npe(), nx = m.nxproc;
  std::vector<uint32_t> d(n);
  std::mt19937 rng(4242);
  unsigned bits = 0;
  while ((1u << bits) < n) ++bits;
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t x = i % nx, y = i / nx;
    if (name == "identity") d[i] = i;
    else if (name == "transpose") d[i] = x * nx + y;
    else if (name == "shift") d[i] = (i + 16 * 5) % n;
    else if (name == "bitreverse") { uint32_t r = 0; for (unsigned b = 0; b < bits; ++b) if (i >> b & 1) r |= 1u << (bits - 1 - b); d[i] = r; }
    else if (name == "cluster-local") d[i] = (y / 4 * 4 + (3 - y % 4)) * nx + (x / 4 * 4 + (3 - x % 4));
    else if (name == "hotspot") d[i] = 0;
    else if (name == "hotcluster") d[i] = (i % 16 % 4) + (i % 16 / 4) * nx;  // the 16 PEs of cluster 0
  }
  if (name == "random") { std::iota(d.begin(), d.end(), 0u); std::shuffle(d.begin(), d.end(), rng); }
  return d;
}

struct Outcome { RouterOpRecord rec; };

// Each PE sends (its number + 1) to slot `sender` of its destination: distinct addresses, so
// every message must be found exactly where it was sent.
Outcome send_to_slots(const std::string& machine, const std::vector<uint32_t>& dst, const std::vector<uint8_t>& active, Fidelity f) {
  const MachineModel& m = model(machine);
  PeArrayCore pe(m);
  RouterCore router(pe, m.router);
  const uint32_t n = pe.npe();
  for (uint32_t i = 0; i < n; ++i) { pe.reg(1)[i] = dst[i]; pe.reg(2)[i] = i + 1; pe.reg(3)[i] = i * 4 % (m.pe.memory_bytes - 4); pe.enable()[i] = active[i]; }
  pe.recount_active();
  Instr in;
  in.op = Opcode::RSEND; in.t = isa::DataType::U32; in.a = 1; in.b = 2; in.c = 3;
  uint32_t s[64] = {};
  Outcome o{router.execute(in, s, f)};
  for (uint32_t i = 0; i < n; ++i) {
    if (!active[i]) continue;
    EXPECT_EQ(pe.read_mem(dst[i], i * 4 % (m.pe.memory_bytes - 4), isa::DataType::U32), i + 1) << "message of PE " << i;
  }
  // Nothing else was written: the number of non-zero words equals the messages sent (checked on
  // the small machine, where scanning all of PE memory is cheap).
  if (n > 1024) return o;
  uint64_t nonzero = 0;
  for (uint32_t w = 0; w < m.pe.memory_bytes / 4; ++w)
    for (uint32_t i = 0; i < n; ++i) nonzero += pe.mem_words(w)[i] != 0;
  EXPECT_EQ(nonzero, uint64_t(std::count(active.begin(), active.end(), 1)));
  return o;
}

}  // namespace

TEST(Router, EveryMessageArrivesOnceForClassicPatterns) {
  for (std::string machine : {"mp1-1k", "mp1-4k"})
    for (std::string p : {"identity", "random", "transpose", "shift", "bitreverse", "cluster-local", "hotspot", "hotcluster"})
      for (Fidelity f : {Fidelity::Functional, Fidelity::Analytic, Fidelity::Cycle}) {
        const MachineModel& m = model(machine);
        std::vector<uint32_t> dst = pattern(p, m);
        std::vector<uint8_t> active(m.npe(), 1);
        // One 4-byte slot per sender must fit in the receiving PE's memory.
        if ((p == "hotspot" || p == "hotcluster") && m.npe() * 4 >= m.pe.memory_bytes) continue;
        Outcome o = send_to_slots(machine, dst, active, f);
        const RouterResult& r = o.rec.net;
        EXPECT_EQ(r.messages, m.npe());
        // Delivery rounds: set exactly for the senders; the last one is rounds - 1.
        uint32_t last = 0;
        for (uint32_t i = 0; i < m.npe(); ++i) { ASSERT_NE(r.delivery_round[i], RouterResult::kNotSent); last = std::max(last, r.delivery_round[i]); }
        EXPECT_GE(r.rounds, r.lower_bound) << machine << " " << p;
        // At cycle level the delivery rounds are the schedule the network ran.
        if (f == Fidelity::Cycle) { EXPECT_EQ(r.rounds, uint64_t(last) + 1) << machine << " " << p; }
        if (f == Fidelity::Analytic) { EXPECT_EQ(r.rounds, r.lower_bound); }
        if (p == "hotspot") { EXPECT_EQ(r.lower_bound, m.npe()); }
        if (p == "identity" || p == "random" || p == "transpose") { EXPECT_EQ(r.lower_bound, 16u); }
      }
}

TEST(Router, SparseActivity) {
  const MachineModel& m = model("mp1-1k");
  std::vector<uint32_t> dst = pattern("random", m);
  std::vector<uint8_t> active(m.npe(), 0);
  for (uint32_t i = 0; i < m.npe(); i += 97) active[i] = 1;
  Outcome o = send_to_slots("mp1-1k", dst, active, Fidelity::Analytic);
  EXPECT_EQ(o.rec.net.messages, (m.npe() + 96) / 97);
  for (uint32_t i = 0; i < m.npe(); ++i) EXPECT_EQ(o.rec.net.delivery_round[i] == RouterResult::kNotSent, !active[i]);
}

TEST(Router, FetchReturnsWhatASendLeft) {
  auto d = run_asm(
      ".pdata\nbox: .space 8\n.text\n"
      "sid s1, nproc\nssub.u32 s1, s1, 1\n"
      "pid p0, iproc\npxor.u32 p1, p0, s1      ; partner: the bitwise complement\n"
      "pmul.u32 p2, p0, 7\n"
      "rsend.u32 p1, p2, [box]\n"
      "rfetch.u32 p3, p1, [box]                ; fetch back from the partner what I sent it\n"
      "halt\n");
  for (uint32_t i = 0; i < d->pe().npe(); ++i) ASSERT_EQ(d->pe().reg(3)[i], i * 7);
  ASSERT_EQ(d->stats.router_ops.size(), 2u);
  EXPECT_TRUE(d->stats.router_ops[1].fetch);
  // A fetch carries the request and the reply: it costs more than a send of the same size.
  EXPECT_GT(d->stats.router_ops[1].cycles, d->stats.router_ops[0].cycles);
}

TEST(Router, ConflictingSendsKeepTheHighestSenderAtEveryFidelity) {
  const MachineModel& m = model("mp1-1k");
  for (Fidelity f : {Fidelity::Functional, Fidelity::Analytic, Fidelity::Cycle}) {
    PeArrayCore pe(m);
    RouterCore router(pe, m.router);
    for (uint32_t i = 0; i < pe.npe(); ++i) { pe.reg(1)[i] = 5; pe.reg(2)[i] = i + 100; pe.enable()[i] = i % 3 == 0; }
    pe.recount_active();
    isa::Instr in;
    in.op = Opcode::RSEND; in.t = isa::DataType::U32; in.a = 1; in.b = 2;
    uint32_t s[64] = {};
    RouterOpRecord r = router.execute(in, s, f);
    EXPECT_EQ(pe.read_mem(5, 0, isa::DataType::U32), 1023 + 100u);  // 1023 is the highest active PE
    EXPECT_EQ(r.net.lower_bound, (pe.npe() + 2) / 3);                 // one target port: one message a round
  }
}

TEST(Router, PublishedBandwidthOfAFullPermutation) {
  for (auto [machine, gbps] : {std::pair{"mp1-16k", 1.28e9}, std::pair{"mp1-1k", 80e6}, std::pair{"mp2-4k", 325e6}}) {
    const MachineModel& m = model(machine);
    std::vector<uint32_t> dst = pattern("identity", m);
    PeArrayCore pe(m);
    RouterCore router(pe, m.router);
    for (uint32_t i = 0; i < pe.npe(); ++i) pe.reg(1)[i] = dst[i];
    Instr in;
    in.op = Opcode::RSEND; in.t = isa::DataType::U32; in.a = 1; in.b = 2;
    uint32_t s[64] = {};
    RouterOpRecord r = router.execute(in, s, Fidelity::Analytic);
    double bw = double(r.payload_bits / 8) / (double(r.net.cycles) / m.clock_hz);
    EXPECT_NEAR(bw / gbps, 1.0, 0.02) << machine << ": " << bw;
  }
}

// Every width through both directions: a send writes only its own bytes of the target's word
// (the neighbours keep their fill), a fetch returns the value as a load of that type would
// (sign- or zero-extended), against a host computation of the same bytes.
TEST(Router, EveryTypeMovesExactlyItsOwnBytes) {
  const MachineModel& m = model("mp1-1k");
  std::mt19937 rng(77);
  std::vector<uint32_t> dst(m.npe());
  std::iota(dst.begin(), dst.end(), 0u);
  std::shuffle(dst.begin(), dst.end(), rng);
  using isa::DataType;
  for (DataType t : {DataType::U8, DataType::I8, DataType::U16, DataType::I16, DataType::U32, DataType::F32, DataType::I64, DataType::F64}) {
    PeArrayCore pe(m);
    RouterCore router(pe, m.router);
    const unsigned bytes = isa::width_bytes(t);
    const uint32_t addr = 8 + bytes;  // not word-aligned for the narrow types
    for (uint32_t w = 0; w < 8; ++w) std::fill(pe.mem_words(w), pe.mem_words(w) + pe.npe(), 0xabababab);
    for (uint32_t i = 0; i < pe.npe(); ++i) {
      pe.reg(1)[i] = dst[i];
      pe.reg(2)[i] = 0x80000000u ^ (i * 2654435761u);
      pe.reg(3)[i] = i * 40503u;
      pe.enable()[i] = i % 5 != 0;
    }
    pe.recount_active();
    isa::Instr send;
    send.op = Opcode::RSEND; send.t = t; send.a = 1; send.b = 2; send.imm = addr;
    uint32_t s[64] = {};
    router.execute(send, s, Fidelity::Cycle);
    std::vector<uint8_t> got(pe.npe(), 0);
    for (uint32_t i = 0; i < pe.npe(); ++i) {
      if (i % 5 == 0) continue;
      const uint64_t sent = uint64_t(pe.reg(2)[i]) | (bytes == 8 ? uint64_t(pe.reg(3)[i]) << 32 : 0);
      uint8_t want[16];
      std::memset(want, 0xab, sizeof want);
      for (unsigned b = 0; b < bytes; ++b) want[addr - 8 + b] = uint8_t(sent >> (8 * b));
      uint8_t have[16];
      for (uint32_t w = 0; w < 4; ++w) {
        const uint32_t word = pe.mem_words(2 + w)[dst[i]];
        std::memcpy(have + 4 * w, &word, 4);
      }
      ASSERT_EQ(std::memcmp(have, want, sizeof want), 0) << isa::type_name(t) << " PE " << i;
      got[dst[i]] = 1;
    }
    // Fetch it back from the same place: the sender's value, extended as its type says.
    isa::Instr fetch;
    fetch.op = Opcode::RFETCH; fetch.t = t; fetch.a = 4; fetch.b = 1; fetch.imm = addr;
    router.execute(fetch, s, Fidelity::Cycle);
    for (uint32_t i = 0; i < pe.npe(); ++i) {
      if (i % 5 == 0) continue;
      const uint64_t sent = uint64_t(pe.reg(2)[i]) | (bytes == 8 ? uint64_t(pe.reg(3)[i]) << 32 : 0);
      uint64_t want = bytes == 8 ? sent : bytes == 4 ? uint32_t(sent) : bytes == 2 ? uint16_t(sent) : uint8_t(sent);
      if (t == DataType::I8) want = uint32_t(int32_t(int8_t(sent)));
      if (t == DataType::I16) want = uint32_t(int32_t(int16_t(sent)));
      const uint64_t have = uint64_t(pe.reg(4)[i]) | (bytes == 8 ? uint64_t(pe.reg(5)[i]) << 32 : 0);
      ASSERT_EQ(have, want) << isa::type_name(t) << " PE " << i;
    }
  }
}
