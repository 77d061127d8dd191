// The disassembler: a Program back to assembly text that assembles to the same image.
#pragma once

#include <string>

#include "isa/program.h"

namespace mpsim::isa {

// One instruction in assembly syntax; branch targets and strings come from the program.
std::string disassemble_instr(const Instr& in, const Program* prog = nullptr);

// The .array directive that gives an instruction its array (assembles back to the same record).
std::string array_directive(const ArrayAccess& a);

// The whole program: directives for strings and data, labels, instructions with their arrays.
std::string disassemble(const Program& prog);

}  // namespace mpsim::isa
