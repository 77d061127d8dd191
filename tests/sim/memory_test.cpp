// PE memory: direct and indirect loads and stores of every width against a host model of the
// PEs' bytes, with random enable masks; and the front end's byte access.
#include <gtest/gtest.h>

#include <random>

#include "sim/pe/pe_array.h"
#include "tests/sim/harness.h"

using namespace mpsim;
using namespace mpsim::test;
using isa::DataType;
using isa::Instr;
using isa::Opcode;

namespace {

constexpr uint32_t kWindow = 256;  // bytes of each PE the test models

uint64_t load_ref(const std::vector<uint8_t>& bytes, uint32_t addr, DataType t) {
  unsigned n = isa::width_bytes(t);
  uint64_t v = 0;
  for (unsigned k = 0; k < n; ++k) v |= uint64_t(bytes[addr + k]) << (8 * k);
  // Registers hold narrow signed values sign-extended to 32 bits.
  if (t == DataType::I8) v = uint32_t(int32_t(int8_t(v)));
  if (t == DataType::I16) v = uint32_t(int32_t(int16_t(v)));
  return v;
}

}  // namespace

TEST(PeMemory, DirectAndIndirectAccessesMatchAHostModel) {
  const MachineModel& m = model("mp1-1k");
  PeArrayCore pe(m);
  std::mt19937_64 rng(77);
  const uint32_t n = pe.npe();
  std::vector<std::vector<uint8_t>> shadow(n, std::vector<uint8_t>(kWindow));
  for (uint32_t i = 0; i < n; ++i) {
    for (auto& b : shadow[i]) b = uint8_t(rng());
    pe.write_bytes(i, 0, shadow[i].data(), kWindow);
  }
  uint32_t s[64] = {};
  const DataType types[] = {DataType::I8, DataType::U8, DataType::I16, DataType::U16, DataType::I32, DataType::U32, DataType::F32, DataType::I64, DataType::F64};
  for (int rep = 0; rep < 400; ++rep) {
    DataType t = types[rng() % 9];
    unsigned bytes = isa::width_bytes(t);
    bool indirect = rng() & 1, store = rng() & 1;
    for (uint32_t i = 0; i < n; ++i) pe.enable()[i] = rng() % 3 != 0;
    pe.recount_active();
    Instr in;
    in.t = t;
    in.a = 10;
    // Base, offset and index keep every access inside the modelled window: at most
    // 56 + 56 + 120 + 8 = 240 bytes.
    s[3] = uint32_t(rng() % 8) * 8;
    in.b = 3;
    in.imm = int64_t(rng() % 8) * bytes;
    std::vector<uint32_t> addr(n);
    if (indirect) {
      in.op = store ? Opcode::PSTX : Opcode::PLDX;
      in.c = 12;
      for (uint32_t i = 0; i < n; ++i) {
        uint32_t idx = uint32_t(rng() % (128 / bytes)) * bytes;
        pe.reg(12)[i] = idx;
        addr[i] = idx + s[3] + uint32_t(in.imm);
      }
    } else {
      in.op = store ? Opcode::PST : Opcode::PLD;
      for (uint32_t i = 0; i < n; ++i) addr[i] = s[3] + uint32_t(in.imm);
    }
    std::vector<uint64_t> value(n), before(n);
    for (uint32_t i = 0; i < n; ++i) {
      value[i] = rng();
      if (!isa::is_wide(t)) value[i] &= 0xffffffffu;
      pe.reg(10)[i] = uint32_t(value[i]);
      pe.reg(11)[i] = uint32_t(value[i] >> 32);
      before[i] = value[i];
    }
    ASSERT_EQ(isa::validate(in), "") << isa::full_mnemonic(in);
    pe.execute(in, s);
    for (uint32_t i = 0; i < n; ++i) {
      bool en = pe.enable()[i];
      if (store) {
        if (en) for (unsigned k = 0; k < bytes; ++k) shadow[i][addr[i] + k] = uint8_t(value[i] >> (8 * k));
      } else {
        uint64_t got = pe.reg(10)[i] | (isa::is_wide(t) ? uint64_t(pe.reg(11)[i]) << 32 : 0);
        uint64_t want = en ? load_ref(shadow[i], addr[i], t) : (isa::is_wide(t) ? before[i] : before[i] & 0xffffffffu);
        ASSERT_EQ(got, want) << isa::full_mnemonic(in) << " PE " << i << " addr " << addr[i] << " enabled " << en;
      }
    }
    if (store)
      for (uint32_t i = 0; i < n; i += 37) {
        std::vector<uint8_t> got(kWindow);
        pe.read_bytes(i, 0, got.data(), kWindow);
        ASSERT_EQ(got, shadow[i]) << "PE " << i << " after " << isa::full_mnemonic(in);
      }
  }
}

TEST(PeMemory, ProgramDataIsOnEveryPE) {
  auto d = run_asm(".pdata\nk: .word 0x11223344\n.half 7\n.text\npld.u32 p1, [k]\npld.u16 p2, [k + 4]\npld.i8 p3, [k + 3]\nhalt\n");
  for (uint32_t i = 0; i < d->pe().npe(); i += 101) {
    EXPECT_EQ(d->pe().reg(1)[i], 0x11223344u);
    EXPECT_EQ(d->pe().reg(2)[i], 7u);
    EXPECT_EQ(d->pe().reg(3)[i], 0x11u);
  }
}

TEST(PeMemory, AcuReachesOnePE) {
  auto d = run_asm(
      ".pdata\nx: .space 8\n.text\n"
      "pid p1, iproc\npmul.u32 p2, p1, 3\npst.u32 p2, [x]\n"
      "smov.u32 s1, 77\n"
      "sgetp.u32 s2, p2, s1\n"       // PE 77's p2 = 231
      "sldp.u32 s3, s1, [x]\n"       // PE 77's x = 231
      "smov.u32 s4, 5\nsputp.u32 p2, 1000, s4\n"  // PE 5's p2 = 1000
      "smov.i32 s5, -9\nsstp.i32 s5, s4, [x + 4]\n"
      "halt\n");
  EXPECT_EQ(d->s()[2], 231u);
  EXPECT_EQ(d->s()[3], 231u);
  EXPECT_EQ(d->pe().reg(2)[5], 1000u);
  EXPECT_EQ(d->pe().reg(2)[6], 18u);
  EXPECT_EQ(int32_t(d->pe().read_mem(5, 4, DataType::I32)), -9);
}

// A program's .pdata reaches every PE at any address and length: whole words and the bytes of the
// partial words at either end, the other bytes of those words kept (a host model of the bytes).
TEST(PeMemory, BroadcastBytesAtAnyAlignmentMatchesAHostModel) {
  const MachineModel& m = model("mp1-1k");
  PeArrayCore pe(m);
  std::mt19937_64 rng(5);
  const uint32_t n = pe.npe();
  constexpr uint32_t kBytes = 64;
  std::vector<std::vector<uint8_t>> shadow(n, std::vector<uint8_t>(kBytes));
  for (uint32_t i = 0; i < n; ++i) {
    for (auto& b : shadow[i]) b = uint8_t(rng());
    pe.write_bytes(i, 0, shadow[i].data(), kBytes);
  }
  for (int rep = 0; rep < 40; ++rep) {
    const uint32_t addr = uint32_t(rng() % 24), len = uint32_t(rng() % 24);
    std::vector<uint8_t> data(len);
    for (auto& b : data) b = uint8_t(rng());
    pe.broadcast_bytes(addr, data.data(), len);
    for (uint32_t i = 0; i < n; ++i) std::copy(data.begin(), data.end(), shadow[i].begin() + addr);
    for (uint32_t i : {0u, 1u, n / 2, n - 1}) {
      std::vector<uint8_t> got(kBytes);
      pe.read_bytes(i, 0, got.data(), kBytes);
      ASSERT_EQ(got, shadow[i]) << "PE " << i << ", " << len << " bytes at " << addr;
    }
  }
}
