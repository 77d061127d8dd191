// mplc: the compiler of the MPL-like language (ANSI C with `plural`) to the mpsim instruction
// set. This is the library API that `mplc` and `mpsim run FILE.mpl` are built on.
//
//   mpsim::mplc::CompileOptions opt = mpsim::mplc::options_for(model, /*opt_level=*/1);
//   mpsim::Diagnostics diags;
//   std::string assembly = mpsim::mplc::compile(src, opt, diags);        // text, with .loc
//   isa::Program prog = mpsim::mplc::compile_program(src, opt, diags);   // assembled
//
// Errors in the source land in `diags` as `file:line:col: error: ...` with the line and a
// caret; when diags.has_errors() the returned assembly or program is not usable.
#pragma once

#include <cstdint>
#include <string>

#include "isa/assembler.h"
#include "isa/diagnostics.h"
#include "isa/mplc/preprocess.h"
#include "isa/program.h"

namespace mpsim {
struct MachineModel;     // sim/timing/machine_model.h; only listings read it
struct MeasuredProfile;  // sim/stats/profile.h; only listings read it
}

namespace mpsim::mplc {

// The fewest registers compiled code can live with: the calling convention's fixed ones
// (results, stack pointers, scratch) plus room for a few temporaries. Smaller targets are
// refused; at this size every expression spills, which the tests and the fuzzer use.
constexpr uint32_t kMinSingularRegs = 12, kMinPluralRegs = 12, kMinFlagRegs = 4;

struct CompileOptions {
  // 0: every variable not declared `register` lives in memory (the paper's non-optimised
  // programs); 1: variables in registers, constants folded, dead code dropped; 2: as 1, plus
  // strength reduction and peephole clean-up. Every level computes the same results.
  int opt_level = 1;
  // Register files of the target machine: the compiler allocates within them and spills to
  // memory beyond. The defaults are the MP-1's.
  isa::AsmTarget target = default_target();
  // PE and ACU memory of the target, when known: data that does not fit is a compile error.
  // 0 leaves the check to the machine that loads the program.
  uint32_t pe_memory_bytes = 0;
  uint32_t acu_memory_bytes = 0;
  // `.loc` directives, so that run-time errors and listings point at MPL source lines.
  bool emit_loc = true;
  // -D, -U and -I of the C preprocessor that runs first (isa/mplc/preprocess.h).
  PreprocessOptions preprocessor;
  // The machine whose costs annotated listings print (listing() needs it; compile() does not).
  const MachineModel* machine = nullptr;

  static isa::AsmTarget smallest_target() {
    isa::AsmTarget t;
    t.singular_regs = kMinSingularRegs;
    t.plural_regs = kMinPluralRegs;
    t.flag_regs = kMinFlagRegs;
    t.name = "the smallest target";
    return t;
  }
  static isa::AsmTarget default_target() {
    isa::AsmTarget t;
    t.singular_regs = 32;
    t.plural_regs = 48;
    t.flag_regs = 16;
    t.name = "the MP-1";
    return t;
  }
};

// The register counts, memory sizes and cost model of a machine (implemented with the
// listing, which links the timing model).
CompileOptions options_for(const MachineModel& m, int opt_level);
// The register counts alone, for assembling a program for that machine.
isa::AsmTarget asm_target_for(const MachineModel& m);

// MPL source to assembly text in the syntax of isa/README.md.
std::string compile(const SourceFile& src, const CompileOptions& opt, Diagnostics& diags);

// MPL source to a loadable program (compile, then assemble for opt.target). The program's
// positions name the MPL source; extern and global variables are symbols by their own names
// (plus NAME.end after each extern and visible one, so the front end knows its size).
isa::Program compile_program(const SourceFile& src, const CompileOptions& opt, Diagnostics& diags);

// The annotated listing of `mplc -S`: every source line, then the instructions it became, each
// with its cycle cost on opt.machine. Dynamic costs (router rounds, an X-net distance held in a
// register) are marked as such. The listing is itself valid assembly. With a profile measured by
// `mpsim run --profile` on the same program, every instruction and source line also shows what
// the run measured (executions, cycles, share); a profile of another build is refused.
std::string listing(const SourceFile& src, const CompileOptions& opt, Diagnostics& diags,
                    const MeasuredProfile* measured = nullptr);

}  // namespace mpsim::mplc
