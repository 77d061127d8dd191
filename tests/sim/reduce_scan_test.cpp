// Reductions and scans against host results: every operator and type, random values and
// enable masks, segmented scans; globalor; what a product costs.
#include <gtest/gtest.h>

#include <random>

#include "isa/semantics.h"
#include "sim/timing/cost_model.h"
#include "tests/sim/harness.h"
#include "tests/sim/reference.h"

using namespace mpsim;
using namespace mpsim::test;
using isa::DataType;
using isa::Instr;
using isa::Opcode;

namespace {

// The reference combines exact integers (mod 2^w) and floats pairwise in iproc order.
Words combine(const std::string& op, DataType t, Words a, Words b) {
  return *reference(op, t, a, b);
}

Words identity(const std::string& op, DataType t) {
  if (op == "add" || op == "or" || op == "xor") return isa::is_float(t) ? float_words(t, 0.0) : int_words(t, 0);
  if (op == "mul") return isa::is_float(t) ? float_words(t, 1.0) : int_words(t, 1);
  if (op == "and") return int_words(t, -1);
  if (op == "max") return isa::is_float(t) ? float_words(t, -INFINITY) : int_words(t, int_min(t));
  return isa::is_float(t) ? float_words(t, INFINITY) : int_words(t, int_max(t));
}

Words small_random(const std::string& op, DataType t, std::mt19937_64& rng) {
  // Sums of many floats: keep values moderate so that the check is about order, not overflow;
  // products near 1 in magnitude, so that a thousand of them stay finite and non-zero.
  if (isa::is_float(t) && op == "mul") return float_words(t, (rng() % 2 ? 1.0 : -1.0) * (1.0 + double(int64_t(rng() % 2001) - 1000) / 65536.0));
  if (isa::is_float(t)) return float_words(t, double(int64_t(rng() % 2001) - 1000) / 8.0);
  return random_words(t, rng);
}

// Every operator, in the encoding's order; the bitwise ones take integers only.
const char* const kOps[] = {"add", "max", "min", "and", "or", "xor", "mul"};
constexpr int kNumOps = int(sizeof kOps / sizeof kOps[0]);
static_assert(kNumOps == int(isa::ReduceOp::Count), "a reduction operator is missing from the test");
bool applies(int op, DataType t) { return !isa::is_float(t) || !isa::reduce_op_is_bitwise(isa::ReduceOp(op)); }

}  // namespace

TEST(ReduceScan, ReductionsMatchTheHost) {
  const MachineModel& m = model("mp1-1k");
  PeArrayCore pe(m);
  std::mt19937_64 rng(3);
  const char* const* ops = kOps;
  for (int ti = 0; ti < isa::kNumDataTypes; ++ti)
    for (int o = 0; o < kNumOps; ++o) {
      DataType t = DataType(ti);
      if (!applies(o, t)) continue;
      for (int density : {0, 1, 2}) {
        std::vector<Words> v(pe.npe());
        for (uint32_t i = 0; i < pe.npe(); ++i) {
          v[i] = small_random(ops[o], t, rng);
          pe.reg(2)[i] = v[i].lo; pe.reg(3)[i] = v[i].hi;
          pe.enable()[i] = density == 0 ? 0 : density == 1 ? (rng() % 10 == 0) : 1;
        }
        pe.recount_active();
        Instr in;
        in.op = Opcode::SRED; in.t = t; in.sub = uint8_t(o); in.a = 4; in.b = 2;
        uint64_t raw = pe.reduce(in);
        Words got{uint32_t(raw), uint32_t(raw >> 32)};
        Words want = identity(ops[o], t);
        if (isa::is_float(t)) {
          std::vector<Words> level(pe.npe());
          for (uint32_t i = 0; i < pe.npe(); ++i) level[i] = pe.enable()[i] ? v[i] : identity(ops[o], t);
          for (size_t len = level.size(); len > 1; len = (len + 1) / 2) {
            for (size_t k = 0; k < len / 2; ++k) level[k] = combine(ops[o], t, level[2 * k], level[2 * k + 1]);
            if (len % 2) level[len / 2] = level[len - 1];
          }
          want = level[0];
        } else {
          for (uint32_t i = 0; i < pe.npe(); ++i) if (pe.enable()[i]) want = combine(ops[o], t, want, v[i]);
        }
        ASSERT_TRUE(same(t, got, want)) << "sred." << ops[o] << "." << isa::type_name(t) << " density " << density;
      }
    }
}

TEST(ReduceScan, ScansMatchTheHost) {
  const MachineModel& m = model("mp1-1k");
  PeArrayCore pe(m);
  std::mt19937_64 rng(4);
  uint32_t s[64] = {};
  const char* const* ops = kOps;
  for (int ti = 0; ti < isa::kNumDataTypes; ++ti)
    for (int o = 0; o < kNumOps; ++o)
      for (bool segmented : {false, true}) {
        DataType t = DataType(ti);
        if (!applies(o, t)) continue;
        std::vector<Words> v(pe.npe()), before(pe.npe());
        for (uint32_t i = 0; i < pe.npe(); ++i) {
          v[i] = small_random(ops[o], t, rng);
          before[i] = random_words(t, rng);
          pe.reg(2)[i] = v[i].lo; pe.reg(3)[i] = v[i].hi;
          pe.reg(4)[i] = before[i].lo; pe.reg(5)[i] = before[i].hi;
          pe.enable()[i] = rng() % 4 != 0;
          pe.flag(1)[i] = rng() % 9 == 0;
        }
        pe.recount_active();
        Instr in;
        in.op = Opcode::PSCAN; in.t = t; in.sub = uint8_t(o); in.a = 4; in.b = 2;
        if (segmented) in.d = 1;
        pe.execute(in, s);
        Words acc = identity(ops[o], t);
        for (uint32_t i = 0; i < pe.npe(); ++i) {
          Words got{pe.reg(4)[i], pe.reg(5)[i]};
          if (!pe.enable()[i]) { ASSERT_TRUE(same(t, got, before[i])); continue; }
          if (segmented && pe.flag(1)[i]) acc = identity(ops[o], t);
          acc = combine(ops[o], t, acc, v[i]);
          ASSERT_TRUE(same(t, got, acc)) << "pscan." << ops[o] << "." << isa::type_name(t) << " PE " << i;
        }
      }
}

TEST(ReduceScan, GlobalOrAndBranchesOnActivity) {
  auto d = run_asm(
      "pid p0, iproc\npcmp.eq.u32 f1, p0, 777\nsany s1, f1\n"
      "pcmp.eq.u32 f2, p0, 5000\nsany s2, f2\n"
      "enpush f2\nsmov.u32 s3, 0\nbany L1\nsmov.u32 s3, 1\nL1: enpop\n"
      "enpush f1\nsmov.u32 s4, 0\nbnone L2\nsmov.u32 s4, 1\nL2: enpop\nhalt\n");
  EXPECT_EQ(d->s()[1], 1u);
  EXPECT_EQ(d->s()[2], 0u);  // no PE 5000 on a 1K machine
  EXPECT_EQ(d->s()[3], 1u);  // no active PE: bany falls through
  EXPECT_EQ(d->s()[4], 1u);  // PE 777 active: bnone falls through
}

TEST(ReduceScan, AProductCostsAMultiplyPerLevel) {
  // The reduction tree combines add, max, min and the bitwise operators bit-serially as the
  // operand streams through; a product multiplies at each of its log2(nproc) levels, which the
  // MP-1's 4-bit ALU does far more slowly than the MP-2's 32-bit one.
  uint64_t extra[2] = {};
  int i = 0;
  for (const char* machine : {"mp1-1k", "mp2-4k"}) {
    CostModel cost(model(machine));
    auto cycles = [&](isa::Opcode op, isa::ReduceOp r) {
      isa::Instr in;
      in.op = op;
      in.t = isa::DataType::I32;
      in.sub = uint8_t(r);
      in.a = 4;
      in.b = 6;
      return cost.cycles(in);
    };
    for (isa::Opcode op : {isa::Opcode::SRED, isa::Opcode::PSCAN}) {
      uint64_t add = cycles(op, isa::ReduceOp::Add);
      EXPECT_EQ(cycles(op, isa::ReduceOp::Xor), add) << machine;
      EXPECT_GT(cycles(op, isa::ReduceOp::Mul), add) << machine;
    }
    extra[i++] = cycles(isa::Opcode::SRED, isa::ReduceOp::Mul) - cycles(isa::Opcode::SRED, isa::ReduceOp::Add);
  }
  EXPECT_GT(extra[0], extra[1]);
}
