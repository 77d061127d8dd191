// Host speed of the PE array: nanoseconds per PE per plural instruction on a 16K machine, for
// the simple ALU operations the speed targets name (32-bit integer add, float multiply) and a few
// others, medians over repeated runs. Two views: the bare loop (PeArrayCore::execute) and a
// whole program through the ACU (fetch, decode, dispatch, accounting included), fused (runs of
// plural instructions executed tile by tile) and not, with the ratio of the two in one run.
#include <algorithm>
#include <sstream>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "isa/assembler.h"
#include "isa/diagnostics.h"
#include "sim/machine/dpu.h"

using namespace mpsim;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Integer operands live in p2, p4; float operands (normal numbers: denormals would measure the
// host's slow path, not the simulator) in p8, p10 (pairs for f64).
isa::Instr binary(isa::Opcode op, isa::DataType t) {
  isa::Instr in;
  bool f = isa::is_float(t);
  in.op = op; in.t = t; in.a = 6; in.b = f ? 8 : 2; in.c = f ? 10 : 4; in.xkind = isa::OperandKind::Preg;
  return in;
}

// ns per PE per instruction for the bare PE loop, median of `runs` runs of `reps` instructions.
double bare_loop(PeArrayCore& pe, const isa::Instr& in, int reps, int runs) {
  uint32_t s[64] = {};
  std::vector<double> per;
  for (int r = 0; r < runs; ++r) {
    auto t0 = Clock::now();
    for (int k = 0; k < reps; ++k) pe.execute(in, s);
    double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    per.push_back(ns / (double(reps) * pe.npe()));
  }
  return median(per);
}

// ns per PE per plural instruction (`instrs` of them in the run).
double whole_program(const MachineModel& m, const std::string& body, int instrs, int runs, bool fuse) {
  std::vector<double> per;
  for (int r = 0; r < runs; ++r) {
    isa::Program p = isa::assemble_or_throw(SourceFile("bench.s", body));
    DpuCores cores(m);
    DirectUnits units(cores);
    RunStats stats;
    std::ostringstream out;
    AcuCore acu(m, p, units, Fidelity::Cycle, stats, out, nullptr);
    acu.set_fusion(fuse);
    auto t0 = Clock::now();
    while (!acu.halted()) acu.step();
    double ns = std::chrono::duration<double, std::nano>(Clock::now() - t0).count();
    per.push_back(ns / (double(instrs) * m.npe()));
  }
  return median(per);
}

}  // namespace

int main(int argc, char** argv) {
  MachineModel m = load_machine_model("mp1-16k");
  PeArrayCore pe(m);
  for (uint32_t i = 0; i < pe.npe(); ++i) {
    pe.reg(2)[i] = i * 2654435761u;
    pe.reg(4)[i] = i | 1;
    float a = 1.0f + float(i % 1000) / 1000.0f, b = 0.999f;
    std::memcpy(&pe.reg(8)[i], &a, 4);
    std::memcpy(&pe.reg(10)[i], &b, 4);
  }
  const int reps = 2000, runs = 7;
  std::printf("mpsim PE-array benchmark: %u PEs (%s), median of %d runs\n\n", pe.npe(), m.name.c_str(), runs);
  std::printf("%-34s %12s %16s\n", "bare PE loop", "ns/PE/instr", "PE-ops/s");
  struct Case { const char* name; isa::Instr in; };
  isa::Instr masked_add = binary(isa::Opcode::PADD, isa::DataType::I32);
  std::vector<Case> cases = {
      {"padd.i32 (all PEs enabled)", binary(isa::Opcode::PADD, isa::DataType::I32)},
      {"pmul.f32 (all PEs enabled)", binary(isa::Opcode::PMUL, isa::DataType::F32)},
      {"padd.u8", binary(isa::Opcode::PADD, isa::DataType::U8)},
      {"pmul.f64", {}},
      {"pdiv.i32", binary(isa::Opcode::PDIV, isa::DataType::I32)},
  };
  cases[3].in = binary(isa::Opcode::PMUL, isa::DataType::F64);
  // The byte-wide state: a compare into a flag (plural if and while tests) and an enable update
  // (enand with an all-ones flag, so the active set stays whole from run to run).
  isa::Instr cmp = binary(isa::Opcode::PCMP, isa::DataType::F32);
  cmp.a = 1;
  cmp.sub = uint8_t(isa::Cond::Lt);
  isa::Instr enand;
  enand.op = isa::Opcode::ENAND; enand.b = 2;
  std::memset(pe.flag(2), 1, pe.npe());
  cases.push_back({"pcmp.lt.f32 (to a flag)", cmp});
  cases.push_back({"enand (enable &= flag)", enand});
  for (auto& c : cases) {
    double ns = bare_loop(pe, c.in, reps, runs);
    std::printf("%-34s %12.3f %16.3g\n", c.name, ns, 1e9 / ns);
  }
  for (uint32_t i = 0; i < pe.npe(); ++i) pe.enable()[i] = (i * 7) % 3 != 0;
  pe.recount_active();
  double ns = bare_loop(pe, masked_add, reps, runs);
  std::printf("%-34s %12.3f %16.3g\n", "padd.i32 (2/3 of PEs enabled)", ns, 1e9 / ns);

  // Through the ACU: a straight run of instructions, so dispatch and accounting are included.
  const int n = 4000;
  std::string add = "pmov.i32 p2, 7\npmov.i32 p4, 3\n", mul = "pmov.f32 p2, 1.5\npmov.f32 p4, 0.5\n";
  for (int k = 0; k < n; ++k) { add += "padd.i32 p6, p2, p4\n"; mul += "pmul.f32 p6, p2, p4\n"; }
  add += "halt\n"; mul += "halt\n";
  // A basic block in a loop, as compiled plural code runs: arithmetic, a compare and select,
  // a store and a load, singular loop control.
  const int iters = 500;
  std::string block =
      ".pdata\nbuf: .space 64\n.text\n"
      "        pid p0, iproc\n        pcvt.f32.u32 p1, p0\n        smov.u32 s1, 0\n        smov.u32 s2, 8\n"
      "loop:   pmul.f32 p2, p1, 0.5\n        padd.f32 p3, p2, p1\n        pcmp.lt.f32 f1, p3, 1000.0\n"
      "        psel.f32 p4, f1, p3, p2\n        pst.f32 p4, [s2 + buf]\n        pld.f32 p5, [s2 + buf]\n"
      "        psub.f32 p1, p5, p2\n        pmax.f32 p1, p1, 1.0\n"
      "        sadd.u32 s1, s1, 1\n        scmp.lt.u32 s3, s1, " + std::to_string(iters) + "\n        bnz s3, loop\n        halt\n";
  const int block_plural = 2 + 8 * iters;
  // Plural if/else in a loop (enpush, enelse, enpop around short bodies), as MPL compiles it.
  std::string branches =
      "        pid p0, iproc\n        pcvt.f32.u32 p1, p0\n        smov.u32 s1, 0\n"
      "loop:   pcmp.lt.f32 f1, p1, 8000.0\n        enpush f1\n        pmul.f32 p2, p1, 0.5\n        padd.f32 p1, p2, p1\n"
      "        enelse\n        psub.f32 p1, p1, 7000.0\n        enpop\n        pmax.f32 p1, p1, 1.0\n"
      "        sadd.u32 s1, s1, 1\n        scmp.lt.u32 s3, s1, " + std::to_string(iters) + "\n        bnz s3, loop\n        halt\n";
  const int branches_plural = 2 + 8 * iters;
  std::printf("\n%-34s %12s %16s %12s %8s\n", "whole program through the ACU", "ns/PE/instr", "PE-ops/s", "unfused ns", "speedup");
  struct Prog { const char* name; const std::string* body; int plural; };
  for (const Prog& pr : {Prog{"padd.i32 (straight line)", &add, n + 2}, Prog{"pmul.f32 (straight line)", &mul, n + 2},
                         Prog{"basic block in a loop (f32)", &block, block_plural},
                         Prog{"plural if/else in a loop (f32)", &branches, branches_plural}}) {
    double fused = whole_program(m, *pr.body, pr.plural, runs, true), plain = whole_program(m, *pr.body, pr.plural, runs, false);
    std::printf("%-34s %12.3f %16.3g %12.3f %7.2fx\n", pr.name, fused, 1e9 / fused, plain, plain / fused);
  }
  // Each kernel shape the renderer leans on, one instruction 16 times in a loop: a kernel the host
  // compiler leaves scalar stands out here as several times the others' cost.
  std::printf("\n%-34s %12s %16s\n", "one instruction in a loop", "ns/PE/instr", "PE-ops/s");
  const char* kernels[] = {"fand f3, f1, f2", "pcmp.lt.f32 f3, p8, p10", "pcmp.lt.i32 f3, p2, 5", "psel.f32 p6, f1, p8, p10",
                           "pld.u32 p6, [s2 + buf]", "pst.u32 p2, [s2 + buf]", "pld.u16 p6, [s2 + buf]", "pcvt.f32.u16 p6, p2",
                           "pcvt.i32.f32 p6, p8", "psqrt.f32 p6, p8", "pdiv.f32 p6, p8, s5", "pldx.f32 p6, [s2 + p3]"};
  for (const char* k : kernels) {
    std::string body =
        ".pdata\nbuf: .space 256\n.text\n        pid p0, iproc\n        pand.u32 p3, p0, 60\n        pcvt.f32.u32 p8, p0\n"
        "        pmov.f32 p10, 3.5\n        pcmp.lt.u32 f1, p0, 9000\n        pcmp.lt.u32 f2, p0, 4000\n        pmov.i32 p2, 7\n"
        "        smov.u32 s1, 0\n        smov.u32 s2, 8\n        smov.f32 s5, 2.5\nloop:\n";
    for (int r = 0; r < 16; ++r) body += std::string("        ") + k + "\n";
    body += "        sadd.u32 s1, s1, 1\n        scmp.lt.u32 s3, s1, " + std::to_string(iters) + "\n        bnz s3, loop\n        halt\n";
    double ns = whole_program(m, body, 16 * iters, runs, true);
    std::printf("%-34s %12.3f %16.3g\n", k, ns, 1e9 / ns);
  }
  std::printf("\ntarget: at least 1e9 PE-operations per host second on one core for simple ALU operations\n");
  return 0;
}
