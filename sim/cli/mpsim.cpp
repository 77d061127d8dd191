// mpsim: the command line of the simulator. Subcommands: run, asm, disasm, recost, models.
// Every user mistake ends in a message saying what and where, and a non-zero exit.
#include <systemc>

#include <boost/program_options.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "isa/assembler.h"
#include "isa/disassembler.h"
#include "isa/isa_doc.h"
#include "isa/files.h"
#include "sim/cli/cli_options.h"
#include "sim/host/session.h"
#include "sim/timing/machine_model.h"
#ifdef MPSIM_HAVE_MPLC
#include "isa/mplc/mplc.h"
#endif

namespace po = boost::program_options;
using namespace mpsim;

#ifdef MPSIM_HAVE_RENDER
namespace mpsim { int cmd_render(int argc, char** argv); int cmd_filter_error(int argc, char** argv); }
#endif

namespace {

const char* kUsage =
    "usage: mpsim <command> [options]\n"
    "\n"
    "commands:\n"
    "  run PROGRAM      run a program (.mpl, .s or a program image) on a simulated machine\n"
    "  render           render a volume with the paper's renderer on a simulated machine\n"
    "  filter-error     the paper's filter-quality tables from volumes the simulated machine resampled\n"
    "  asm FILE.s       assemble to a program image (-o FILE)\n"
    "  disasm FILE      disassemble a program image to assembly\n"
    "  recost STATS     re-cost a saved run (--stats JSON) under another model or --set values\n"
    "  models           list the machine models and the keys a model file has\n"
    "  isa              print the instruction reference\n"
    "\n"
    "`mpsim <command> --help` describes each command's options.\n";

isa::AsmTarget target_of(const MachineModel& m) {
  isa::AsmTarget t;
  t.singular_regs = m.acu.registers;
  t.plural_regs = m.pe.registers;
  t.flag_regs = m.pe.flags;
  t.name = m.name;
  return t;
}

bool ends_with(const std::string& s, const char* tail) {
  size_t n = std::strlen(tail);
  return s.size() >= n && s.compare(s.size() - n, n, tail) == 0;
}

// A program image, assembly (.s) or MPL (.mpl, compiled on the fly at `opt_level`).
isa::Program load_program(const std::string& path, const MachineModel* m, int opt_level = 1) {
  if (isa::is_program_file(path)) return isa::read_program_file(path);
  SourceFile src = SourceFile::read(path);
  if (ends_with(path, ".mpl")) {
#ifdef MPSIM_HAVE_MPLC
    if (!m) throw UserError(path + ": error: compiling MPL needs a machine model");
    mplc::CompileOptions opt = mplc::options_for(*m, opt_level);
    Diagnostics d;
    isa::Program p = mplc::compile_program(src, opt, d);
    if (d.has_errors()) throw UserError(d.format());
    return p;
#else
    throw UserError(path + ": error: this mpsim was built without the MPL compiler");
#endif
  }
  Diagnostics d;
  isa::Program p = isa::assemble(src, m ? target_of(*m) : isa::AsmTarget{}, d);
  if (d.has_errors()) throw UserError(d.format());
  return p;
}

std::string model_path_beside(const std::string& stats_path) {
  std::string base = stats_path;
  if (base.size() > 5 && base.substr(base.size() - 5) == ".json") base.resize(base.size() - 5);
  return base + ".model.toml";
}

void write_text(const std::string& path, const std::string& text) { write_file_atomically(path, text); }

bool help_requested(const po::variables_map& vm, const po::options_description& desc, const char* synopsis) {
  if (!vm.count("help")) return false;
  std::cout << synopsis << "\n" << desc;
  return true;
}

po::variables_map parse(int argc, char** argv, const po::options_description& desc, const po::positional_options_description& pos) {
  po::variables_map vm;
  po::store(po::command_line_parser(argc, argv).options(desc).positional(pos).run(), vm);
  po::notify(vm);
  return vm;
}

int cmd_run(int argc, char** argv) {
  po::options_description desc("options");
  desc.add_options()
      ("help,h", "this help")
      ("program", po::value<std::string>(), "assembly source (.s) or program image")
      ("machine,m", po::value<std::string>()->default_value("mp1-16k"), "machine model: a name in models/ (mp1-1k ... mp1-16k, mp2-4k, mp2-16k) or a .toml path")
      ("fidelity,f", po::value<std::string>()->default_value("cycle"), "functional (no timing), analytic (router rounds from port loads alone), cycle (the router's multistage network, round by round)")
      ("set", po::value<std::vector<std::string>>()->composing(), "override a model key for this run: --set cost.pe.f32_mul=100 (repeatable)")
      ("stats", po::value<std::string>(), "write the run's statistics as JSON here (and the effective model beside it, .model.toml)")
      ("trace", po::value<std::string>(), "write a Chrome/Perfetto trace (JSON) of phases and communication here")
      ("vcd", po::value<std::string>(), "write ACU-level signals as VCD here (GTKWave)")
      ("heatmap", po::value<std::string>(), "write a PNG heat map of one router operation over the cluster grid here")
      ("heatmap-op", po::value<int64_t>()->default_value(-1), "which router operation (from 0); default: the one that took the most cycles")
      ("heatmap-of", po::value<std::string>()->default_value("load"), "what the heat map shows: load (messages sent per cluster), dst-load (received), blocked (refused attempts)")
      ("max-instructions", po::value<std::string>()->default_value(std::to_string(cli::kDefaultMaxInstructions)), "stop with an error after this many instructions (0: no limit)")
      ("plain", "run the cores without the SystemC kernel (same results; no VCD)")
      ("quantum", po::value<std::string>()->default_value("0"), "SystemC temporal decoupling: let the ACU run this many cycles ahead between events (0: one event per instruction)")
      ("quiet,q", "print only the program's console output")
      ("opt,O", po::value<int>()->default_value(1), "MPL programs: the compiler's optimisation level, 0, 1 or 2");
  po::positional_options_description pos;
  pos.add("program", 1);
  po::variables_map vm = parse(argc, argv, desc, pos);
  if (help_requested(vm, desc, "usage: mpsim run PROGRAM.mpl|.s [--machine M] [-O N] [--fidelity F] [--set k=v]... [--stats S.json] [--trace T.json] [--vcd V.vcd]\n\nRuns a program on a simulated machine and prints its console output, the simulated\ntime and where the cycles went."))
    return 0;
  if (!vm.count("program")) throw UserError("mpsim run: error: no program given (mpsim run --help)");
  std::vector<std::string> sets = vm.count("set") ? vm["set"].as<std::vector<std::string>>() : std::vector<std::string>{};
  MachineModel model = load_machine_model(vm["machine"].as<std::string>(), sets);
  std::string fid_name = vm["fidelity"].as<std::string>();
  RunOptions opt;
  if (!parse_fidelity(fid_name, &opt.fidelity))
    throw UserError("mpsim run: error: --fidelity must be functional, analytic or cycle, not '" + fid_name + "'");
  opt.use_systemc = !vm.count("plain");
  if (vm.count("trace")) opt.trace_path = vm["trace"].as<std::string>();
  if (vm.count("vcd")) opt.vcd_path = vm["vcd"].as<std::string>();
  opt.max_instructions = cli::count_option(vm, "max-instructions");
  opt.quantum_cycles = cli::count_option(vm, "quantum");
  if (vm.count("heatmap")) {
    opt.heatmap_path = vm["heatmap"].as<std::string>();
    opt.heatmap_op = vm["heatmap-op"].as<int64_t>();
    if (!vm["heatmap-op"].defaulted() && opt.heatmap_op < 0)
      throw UserError("mpsim run: error: --heatmap-op takes an operation's index, from 0, not " + std::to_string(opt.heatmap_op));
    std::string what = vm["heatmap-of"].as<std::string>();
    if (!parse_heatmap_quantity(what, &opt.heatmap_of))
      throw UserError("mpsim run: error: --heatmap-of must be load, dst-load or blocked, not '" + what + "'");
  }
  // Every output is checked before the run, so that a long run does not end in a lost file.
  for (const char* o : {"stats", "trace", "vcd", "heatmap"})
    if (vm.count(o)) check_output_path(std::string("--") + o, vm[o].as<std::string>());
  if (vm.count("stats")) check_output_path("--stats", model_path_beside(vm["stats"].as<std::string>()));
  std::string prog_path = vm["program"].as<std::string>();
  int opt_level = vm["opt"].as<int>();
  if (opt_level < 0 || opt_level > 2) throw UserError("mpsim run: error: -O takes 0, 1 or 2");
  isa::Program prog = load_program(prog_path, &model, opt_level);

  Session session(model, std::move(prog), opt);
  session.run();
  std::cout.flush();
  const RunStats& st = session.stats();
  if (!vm.count("quiet")) std::cout << format_summary(st, model, fid_name);
  if (vm.count("stats")) {
    std::string path = vm["stats"].as<std::string>();
    nlohmann::json j = st.to_json(model, prog_path, fid_name);
    j["model_file"] = model_path_beside(path);
    write_text(path, j.dump(1) + "\n");
    write_text(model_path_beside(path), model.to_toml());
  }
  return 0;
}

int cmd_asm(int argc, char** argv) {
  po::options_description desc("options");
  desc.add_options()("help,h", "this help")("source", po::value<std::string>(), "assembly source")
      ("output,o", po::value<std::string>(), "program image to write")
      ("machine,m", po::value<std::string>(), "check registers against this machine model");
  po::positional_options_description pos;
  pos.add("source", 1);
  po::variables_map vm = parse(argc, argv, desc, pos);
  if (help_requested(vm, desc, "usage: mpsim asm FILE.s -o FILE.img [--machine M]")) return 0;
  if (!vm.count("source") || !vm.count("output")) throw UserError("mpsim asm: error: need a source file and -o OUTPUT");
  check_output_path("-o", vm["output"].as<std::string>());
  std::unique_ptr<MachineModel> m;
  if (vm.count("machine")) m = std::make_unique<MachineModel>(load_machine_model(vm["machine"].as<std::string>()));
  SourceFile src = SourceFile::read(vm["source"].as<std::string>());
  Diagnostics d;
  isa::Program p = isa::assemble(src, m ? target_of(*m) : isa::AsmTarget{}, d);
  if (d.has_errors()) throw UserError(d.format());
  isa::write_program_file(p, vm["output"].as<std::string>());
  return 0;
}

int cmd_disasm(int argc, char** argv) {
  po::options_description desc("options");
  desc.add_options()("help,h", "this help")("image", po::value<std::string>(), "program image or assembly source");
  po::positional_options_description pos;
  pos.add("image", 1);
  po::variables_map vm = parse(argc, argv, desc, pos);
  if (help_requested(vm, desc, "usage: mpsim disasm FILE")) return 0;
  if (!vm.count("image")) throw UserError("mpsim disasm: error: no program given");
  std::cout << isa::disassemble(load_program(vm["image"].as<std::string>(), nullptr));
  return 0;
}

int cmd_recost(int argc, char** argv) {
  po::options_description desc("options");
  desc.add_options()("help,h", "this help")("stats", po::value<std::string>(), "a --stats JSON of a run")
      ("machine,m", po::value<std::string>(), "machine model (default: the run's)")
      ("set", po::value<std::vector<std::string>>()->composing(), "override a model key (repeatable)")
      ("max-instructions", po::value<std::string>()->default_value(std::to_string(cli::kDefaultMaxInstructions)),
       "refuse a run that executed more instructions than this, as `run` stops one (0: no limit)");
  po::positional_options_description pos;
  pos.add("stats", 1);
  po::variables_map vm = parse(argc, argv, desc, pos);
  if (help_requested(vm, desc, "usage: mpsim recost STATS.json [--machine M] [--set k=v]...\n\nPrints the run's cycles per phase under another cost model, from its saved counts,\nwithout simulating it again.")) return 0;
  if (!vm.count("stats")) throw UserError("mpsim recost: error: no stats file given");
  const uint64_t max_instructions = cli::count_option(vm, "max-instructions");
  std::string path = vm["stats"].as<std::string>();
  // 1 GB: a hundred times the stats of the longest paper frame.
  std::vector<unsigned char> text = read_file_bounded(path, uint64_t{1} << 30, "stats file");
  nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) throw UserError(path + ": error: not JSON");
  try {
    validate_stats(j);
  } catch (const UserError& e) {
    throw UserError(path + ": " + e.what());
  }
  std::string run_machine = j.contains("machine") && j["machine"].is_string() ? j["machine"].get<std::string>() : "";
  if (run_machine.empty() && !vm.count("machine")) throw UserError(path + ": error: the stats name no machine: give --machine");
  std::string machine = vm.count("machine") ? vm["machine"].as<std::string>() : run_machine;
  std::vector<std::string> sets = vm.count("set") ? vm["set"].as<std::vector<std::string>>() : std::vector<std::string>{};
  MachineModel m = load_machine_model(machine, sets);
  if (!run_machine.empty() && m.name != run_machine)
    std::fprintf(stderr, "%s: warning: the run was on %s; re-costing it on %s\n", path.c_str(), run_machine.c_str(), m.name.c_str());
  Recosted r;
  try {
    r = recost(j, m, max_instructions);
  } catch (const UserError& e) {
    throw UserError(path + ": " + e.what());
  }
  std::printf("%-16s %14s %14s\n", "phase", "run cycles", "re-costed");
  for (const auto& p : j.at("phases")) {
    std::string name = p.at("name");
    std::printf("%-16s %14llu %14llu\n", name.c_str(), (unsigned long long)p.at("cycles").get<uint64_t>(),
                (unsigned long long)r.phase_cycles[name]);
  }
  std::printf("%-16s %14llu %14llu  (%.6f s on %s)\n", "total", (unsigned long long)j.at("cycles").get<uint64_t>(),
              (unsigned long long)r.total_cycles, double(r.total_cycles) / m.clock_hz, m.name.c_str());
  return 0;
}

int cmd_models(int argc, char** argv) {
  std::cout << "machine models in " << models_dir() << ": mp1-1k mp1-2k mp1-4k mp1-8k mp1-16k mp2-4k mp2-16k\n\nkeys of a model file:\n";
  for (const auto& k : model_schema()) std::printf("  %-34s %-34s %s\n", k.key.c_str(), k.type.c_str(), k.meaning.c_str());
  return 0;
}

int dispatch(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" || std::string(argv[1]) == "help") {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  std::string cmd = argv[1];
  if (cmd == "run") return cmd_run(argc - 1, argv + 1);
#ifdef MPSIM_HAVE_RENDER
  if (cmd == "render") return mpsim::cmd_render(argc - 1, argv + 1);
  if (cmd == "filter-error") return mpsim::cmd_filter_error(argc - 1, argv + 1);
#endif
  if (cmd == "asm") return cmd_asm(argc - 1, argv + 1);
  if (cmd == "disasm") return cmd_disasm(argc - 1, argv + 1);
  if (cmd == "recost") return cmd_recost(argc - 1, argv + 1);
  if (cmd == "models") return cmd_models(argc - 1, argv + 1);
  if (cmd == "isa") { std::cout << isa::isa_reference_markdown(); return 0; }
  std::cerr << "mpsim: error: unknown command '" << cmd << "'\n\n" << kUsage;
  return 2;
}

}  // namespace

// The SystemC kernel calls sc_main; main only silences the kernel's banner first (it prints
// when the kernel starts), so that stdout carries the program's output and the summary.
int main(int argc, char** argv) {
  setenv("SYSTEMC_DISABLE_COPYRIGHT_MESSAGE", "1", 1);
  return sc_core::sc_elab_and_sim(argc, argv);
}

int sc_main(int argc, char** argv) {
  sc_core::sc_report_handler::set_actions(sc_core::SC_INFO, sc_core::SC_DO_NOTHING);
  sc_core::sc_report_handler::set_actions("/IEEE_Std_1666/deprecated", sc_core::SC_DO_NOTHING);
  try {
    int rc = dispatch(argc, argv);
    // A full disk or a closed pipe must not pass for a complete output.
    std::cout.flush();
    if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::cerr << "mpsim: error: writing the standard output failed\n";
      return 1;
    }
    return rc;
  } catch (const UserError& e) {
    std::string msg = e.what();
    std::cerr << msg << (msg.empty() || msg.back() != '\n' ? "\n" : "");
    return 1;
  } catch (const po::error& e) {
    std::cerr << "mpsim: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mpsim: internal error: " << e.what() << "\n";
    return 3;
  }
}
