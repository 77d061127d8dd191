// The annotated listing (mplc -S) and the options of a machine: the part of the compiler that
// knows the timing model.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <vector>
#include <sstream>

#include "isa/disassembler.h"
#include "isa/mplc/mplc.h"
#include "sim/stats/profile.h"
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

std::string share_text(uint64_t part, uint64_t whole) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f%%", whole ? 100.0 * double(part) / double(whole) : 0.0);
  return b;
}

// What the run measured for one instruction, after its static cost.
std::string measured_text(const MeasuredProfile& m, size_t pc) {
  const InstructionProfile p = pc < m.instructions.size() ? m.instructions[pc] : InstructionProfile{};
  if (!p.executions) return "ran 0 times";
  return "ran " + std::to_string(p.executions) + "x: " + std::to_string(p.cycles) + (p.cycles == 1 ? " cycle, " : " cycles, ") +
         share_text(p.cycles, m.total_cycles);
}

// A source line's measured totals over every instruction it became.
struct LineTotals {
  uint64_t executions = 0, cycles = 0;
};

}  // namespace

std::string listing(const SourceFile& src, const CompileOptions& opt, Diagnostics& diags, const MeasuredProfile* measured) {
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
  std::vector<LineTotals> line_totals;
  if (measured) {
    std::string here = program_fingerprint(prog);
    if (here != measured->fingerprint || measured->instructions.size() > prog.code.size()) {
      diags.error(src.path(), "the profile was measured on another build of this program (profile " + measured->fingerprint +
                                  ", this listing " + here + "): list it with the -O level and --machine of the run (the profile's machine: " +
                                  measured->machine + ")");
      return "";
    }
    line_totals.resize(src.line_count() + 1);
    for (size_t pc = 0; pc < prog.code.size() && pc < measured->instructions.size(); ++pc) {
      uint32_t ln = prog.pos[pc].line;
      if (ln >= line_totals.size() || prog.files[prog.pos[pc].file] != src.path()) continue;
      line_totals[ln].executions = std::max(line_totals[ln].executions, measured->instructions[pc].executions);
      line_totals[ln].cycles += measured->instructions[pc].cycles;
    }
  }
  // The measured totals under a source line, the first time it is shown.
  std::vector<bool> totals_shown(line_totals.size(), false);
  auto show_totals = [&](std::ostringstream& o, uint32_t ln) {
    if (!measured || ln >= line_totals.size() || totals_shown[ln] || !line_totals[ln].cycles) return;
    totals_shown[ln] = true;
    o << ";      measured: line " << ln << " ran " << line_totals[ln].executions << "x, " << line_totals[ln].cycles << " cycles, "
      << share_text(line_totals[ln].cycles, measured->total_cycles) << " of the run\n";
  };

  std::ostringstream out;
  out << "; mplc -S " << src.path() << " -O" << opt.opt_level;
  if (opt.machine) out << " --machine " << opt.machine->name << " (" << opt.machine->family << ", "
                       << opt.machine->clock_hz / 1e6 << " MHz)";
  out << "\n; Each source line is followed by the instructions it became and their cost in cycles.\n"
      << "; A plural instruction costs the same however many PEs are active.\n";
  if (measured)
    out << "; Measured by the profile of " << measured->program << " on " << measured->machine << " (" << measured->total_cycles
        << " cycles): after each cost, how often the instruction ran and the cycles it added to the run;\n"
        << "; a line's totals follow its text. The run's cycles are the sum over its instructions.\n";
  std::istringstream in(assembly);
  std::string line;
  size_t k = 0;             // instruction index in prog.code
  uint32_t printed = 0;     // source lines shown so far
  uint32_t current = 0;
  std::string current_file = src.path();
  std::map<std::string, std::unique_ptr<SourceFile>> included;
  while (std::getline(in, line)) {
    std::string t = trim(line);
    if (t.rfind(".loc", 0) == 0) {
      // .loc "file", line, col
      size_t q0 = t.find('"'), q = t.rfind('"');
      uint32_t ln = q == std::string::npos ? 0 : uint32_t(std::strtoul(t.c_str() + t.find(',', q) + 1, nullptr, 10));
      std::string file = q0 < q ? t.substr(q0 + 1, q - q0 - 1) : src.path();
      if (ln && file != src.path()) {
        // A line of an included file: shown with its file's name, read once.
        auto it = included.find(file);
        if (it == included.end()) {
          std::unique_ptr<SourceFile> f;
          try {
            f = std::make_unique<SourceFile>(SourceFile::read(file));
          } catch (const UserError&) {
          }
          it = included.emplace(file, std::move(f)).first;
        }
        if (it->second && (file != current_file || ln != current)) out << "; " << file << ":" << ln << " | " << it->second->line(ln) << "\n";
        current_file = file;
        current = ln;
        continue;
      }
      if (ln && (ln != current || file != current_file)) {
        current_file = file;
        if (ln > printed) {
          for (uint32_t n = printed + 1; n <= ln; ++n) {
            std::string s(src.line(n));
            if (n < ln && trim(s).empty()) continue;
            out << "; " << n << " | " << s << "\n";
            show_totals(out, n);
          }
          printed = ln;
        } else {
          out << "; " << ln << " | " << src.line(ln) << "\n";
          show_totals(out, ln);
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
    if (measured) c += std::string(c.empty() ? "" : " | ") + measured_text(*measured, k);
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
