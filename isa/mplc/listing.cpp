// The annotated listing (mplc -S) and the options of a machine: the part of the compiler that
// knows the timing model.
#include <cstdlib>
#include <memory>
#include <sstream>

#include "isa/disassembler.h"
#include "isa/mplc/mplc.h"
#include "sim/timing/cost_model.h"
#include "sim/timing/machine_model.h"

namespace mpsim::mplc {

isa::AsmTarget asm_target_for(const MachineModel& m) {
  isa::AsmTarget t;
  t.singular_regs = m.acu.registers;
  t.plural_regs = m.pe.registers;
  t.flag_regs = m.pe.flags;
  t.name = m.name;
  return t;
}

CompileOptions options_for(const MachineModel& m, int opt_level) {
  CompileOptions o;
  o.opt_level = opt_level;
  o.target = asm_target_for(m);
  o.pe_memory_bytes = m.pe.memory_bytes;
  o.acu_memory_bytes = m.acu.memory_bytes;
  o.machine = &m;
  return o;
}

namespace {

constexpr size_t kInstrColumn = 44;  // where the cost comment starts

std::string trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::string cost_text(const isa::Instr& in, const CostModel* cost) {
  if (!cost) return "";
  uint64_t c = cost->cycles(in);
  if (!CostModel::is_dynamic(in)) return std::to_string(c) + (c == 1 ? " cycle" : " cycles");
  isa::CostClass cls = isa::op_info(in.op).cost;
  if (cls == isa::CostClass::RouterSend || cls == isa::CostClass::RouterFetch)
    return std::to_string(c) + " + router rounds (dynamic: depends on the destinations)";
  // An X-net distance in a register: the cost at distance 1, and more per further step.
  return ">= " + std::to_string(c) + " cycles (dynamic: distance in s" + std::to_string(in.c) + ")";
}

}  // namespace

std::string listing(const SourceFile& src, const CompileOptions& opt, Diagnostics& diags) {
  size_t errors_before = diags.error_count();
  std::string assembly = compile(src, opt, diags);
  if (diags.error_count() > errors_before) return "";
  Diagnostics asm_diags;
  isa::Program prog = isa::assemble(SourceFile(src.path() + ".s", assembly), opt.target, asm_diags);
  if (asm_diags.has_errors()) {
    diags.error(src.path(), "internal compiler error: the generated assembly does not assemble:\n" + asm_diags.format());
    return "";
  }
  std::unique_ptr<CostModel> cost;
  if (opt.machine) cost = std::make_unique<CostModel>(*opt.machine);

  std::ostringstream out;
  out << "; mplc -S " << src.path() << " -O" << opt.opt_level;
  if (opt.machine) out << " --machine " << opt.machine->name << " (" << opt.machine->family << ", "
                       << opt.machine->clock_hz / 1e6 << " MHz)";
  out << "\n; Each source line is followed by the instructions it became and their cost in cycles.\n"
      << "; A plural instruction costs the same however many PEs are active.\n";
  std::istringstream in(assembly);
  std::string line;
  size_t k = 0;             // instruction index in prog.code
  uint32_t printed = 0;     // source lines shown so far
  uint32_t current = 0;
  while (std::getline(in, line)) {
    std::string t = trim(line);
    if (t.rfind(".loc", 0) == 0) {
      // .loc "file", line, col
      size_t q = t.rfind('"');
      uint32_t ln = q == std::string::npos ? 0 : uint32_t(std::strtoul(t.c_str() + t.find(',', q) + 1, nullptr, 10));
      if (ln && ln != current) {
        if (ln > printed) {
          for (uint32_t n = printed + 1; n <= ln; ++n) {
            std::string s(src.line(n));
            if (n < ln && trim(s).empty()) continue;
            out << "; " << n << " | " << s << "\n";
          }
          printed = ln;
        } else {
          out << "; " << ln << " | " << src.line(ln) << "\n";
        }
        current = ln;
      }
      continue;
    }
    bool is_instr = !t.empty() && t[0] != ';' && t[0] != '.' && t.back() != ':';
    if (!is_instr || k >= prog.code.size()) {
      out << line << "\n";
      continue;
    }
    std::string c = cost_text(prog.code[k], cost.get());
    ++k;
    std::string text = "        " + t;
    if (!c.empty()) {
      if (text.size() < kInstrColumn) text += std::string(kInstrColumn - text.size(), ' ');
      else text += "  ";
      text += "; " + c;
    }
    out << text << "\n";
  }
  // The rest of the source (closing braces, trailing comments).
  for (uint32_t n = printed + 1; n <= src.line_count(); ++n) {
    std::string s(src.line(n));
    if (!trim(s).empty()) out << "; " << n << " | " << s << "\n";
  }
  return out.str();
}

}  // namespace mpsim::mplc
