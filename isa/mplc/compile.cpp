#include <sstream>

#include "isa/mplc/check.h"
#include "isa/mplc/codegen.h"
#include "isa/mplc/lexer.h"
#include "isa/mplc/mplc.h"
#include "isa/mplc/parser.h"
#include "isa/mplc/preprocess.h"

namespace mpsim::mplc {

std::string compile(const SourceFile& original, const CompileOptions& opt, Diagnostics& diags) {
  size_t errors_before = diags.error_count();
  // Every later stage reads the preprocessed text; its lines name their original places.
  SourceFile src = preprocess(original, opt.preprocessor, diags);
  if (diags.error_count() > errors_before) return "";
  std::vector<Token> tokens = lex(src, diags);
  Unit unit;
  parse(src, tokens, unit, diags);
  // The checker runs even after syntax errors (on what parsed), so that one run reports
  // mistakes of both kinds; code is generated only from a clean program.
  check(src, unit, diags);
  if (diags.error_count() > errors_before) return "";
  return generate(src, unit, opt, diags);
}

isa::Program compile_program(const SourceFile& src, const CompileOptions& opt, Diagnostics& diags) {
  size_t errors_before = diags.error_count();
  std::string assembly = compile(src, opt, diags);
  if (diags.error_count() > errors_before) return {};
  Diagnostics asm_diags;
  isa::Program prog = isa::assemble(SourceFile(src.path() + ".s", assembly), opt.target, asm_diags);
  if (asm_diags.has_errors()) {
    // The compiler's output should always assemble; if it does not, that is a compiler bug.
    diags.error(src.path(), "internal compiler error: the generated assembly does not assemble:\n" + asm_diags.format());
  }
  return prog;
}

}  // namespace mpsim::mplc
