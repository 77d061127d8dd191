// The C preprocessor in front of the MPL compiler (Boost.Wave, C99 rules): #include, #define,
// #if/#ifdef, #error, -D, -U and -I, and `_MPL` and `__STDMPL__` predefined as MasPar's compiler
// did. The result is a SourceFile whose every line knows the file and line it came from, so that
// messages and the program's source positions name the original place, with the include chain.
#pragma once

#include <string>
#include <vector>

#include "isa/diagnostics.h"

namespace mpsim::mplc {

struct PreprocessOptions {
  std::vector<std::string> defines;       // "NAME" or "NAME=VALUE", as -D
  std::vector<std::string> undefines;     // as -U, applied after the defines
  std::vector<std::string> include_dirs;  // as -I: searched for "..." (after the including file's directory) and <...>
};

// The directory of the shipped headers (<mpl.h>): searched last for <...>.
std::string system_include_dir();

// The preprocessed text of `src`, named by its path. Errors (a missing include, #error, a bad
// directive) go to `diags` at their original place; the text is what could be produced.
SourceFile preprocess(const SourceFile& src, const PreprocessOptions& opt, Diagnostics& diags);

}  // namespace mpsim::mplc
