// What the subcommands share in reading their options: --help and --version, the options of the
// kernel that `run` and `render` both drive (declared once, so that their defaults cannot drift
// apart), counts that refuse a sign (Boost reads "-1" into an unsigned as 2^64 - 1) and the run
// limits' defaults.
#pragma once

#include <boost/program_options.hpp>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>

#include "isa/diagnostics.h"
#include "mpsim_version.h"
#include "sim/cli/progress_line.h"

namespace mpsim::cli {

// A default instruction limit that stops a runaway program within a minute or so of host time and
// that every example and every paper frame fits four times over (the longest, 256^3 on the 1K
// machine unoptimised, executes 22.8 million instructions).
constexpr uint64_t kDefaultMaxInstructions = 100'000'000;

// A default cycle limit for runs whose instructions are long (router operations, proc[] loops)
// and so reach few instructions in much simulated time: 10^10 cycles, 800 s of the machine at
// 12.5 MHz, eight times the longest paper frame (256^3 on the 1K machine unoptimised, 1.22e9
// cycles in reports/data/model_figures.json), and ten thousand times the longest example
// (reduce: 62 ms, under 10^6 cycles, on the 16K machine).
constexpr uint64_t kDefaultMaxCycles = 10'000'000'000;

// The SystemC kernel's temporal decoupling, in cycles. The cycles and the stats are the same for
// any quantum (tests/cli/same_stats.sh); only the host time differs. Measured on this project's
// runs: a quantum of 1000 takes a third of the host time of 0 on a singular loop (a million
// iterations, 5 s against 1.5 s) and about a fifth less on a render; 10^6 gains nothing more.
constexpr uint64_t kDefaultQuantum = 1000;

// -h/--help and --version, which every command takes.
inline void add_standard_options(boost::program_options::options_description& desc) {
  desc.add_options()("help,h", "print this help and exit")("version", "print the version and exit");
}

// Handles --help (the synopsis, then the options) and --version; true when one was printed.
inline bool help_or_version(const boost::program_options::variables_map& vm, const boost::program_options::options_description& desc,
                            const std::string& program, const std::string& synopsis) {
  if (vm.count("help")) {
    std::cout << synopsis << "\n\n" << desc;
    return true;
  }
  if (vm.count("version")) {
    std::cout << version_line(program);
    return true;
  }
  return false;
}

// The kernel options of `run` and `render`.
inline void add_kernel_options(boost::program_options::options_description& desc) {
  desc.add_options()
      ("plain", "run the cores without the SystemC kernel (same results; no VCD)")
      ("no-fuse", "run each plural instruction over all PEs before the next, not runs of them tile by tile (same results, slower host)")
      ("quantum", boost::program_options::value<std::string>()->default_value(std::to_string(kDefaultQuantum)),
       "SystemC temporal decoupling: the ACU runs up to this many cycles ahead between events (0: one event per "
       "instruction). The cycles are the same for any quantum; 1000 is the default because it is the fastest measured "
       "(a third of the host time of 0 on a singular loop)")
      ("max-instructions", boost::program_options::value<std::string>()->default_value(std::to_string(kDefaultMaxInstructions)),
       "stop with an error after this many instructions (0: no limit)")
      ("max-cycles", boost::program_options::value<std::string>()->default_value(std::to_string(kDefaultMaxCycles)),
       "stop with an error once the run passes this many simulated cycles (0: no limit)")
      ("check-bounds", boost::program_options::value<std::string>(),
       "yes or no: stop at the first array index out of range (a variable index into a plural or singular array, "
       "router[] and proc[] included), naming the MPL line, the array, the index and the PE. The simulator's check, "
       "not the machine's: no cycle, the same stats. Default: yes when the MPL program is compiled at -O0, no otherwise")
      ("progress", boost::program_options::value<std::string>()->default_value("auto"),
       "a progress line on stderr: auto (on a terminal, for runs over two seconds), always, or never");
}

inline ProgressMode progress_option(const boost::program_options::variables_map& vm, const std::string& command) {
  ProgressMode mode;
  const std::string text = vm["progress"].as<std::string>();
  if (!parse_progress_mode(text, &mode))
    throw UserError("mpsim " + command + ": error: --progress must be auto, always or never, not '" + text + "'");
  return mode;
}

// --check-bounds yes|no; without it, on for a debug build (MPL compiled at -O0), as MPL's were.
inline bool check_bounds_option(const boost::program_options::variables_map& vm, const std::string& command, bool debug_build) {
  if (!vm.count("check-bounds")) return debug_build;
  const std::string text = vm["check-bounds"].as<std::string>();
  if (text != "yes" && text != "no") throw UserError("mpsim " + command + ": error: --check-bounds must be yes or no, not '" + text + "'");
  return text == "yes";
}

// A count option (--quantum, --max-instructions, --max-cycles): digits only, 0 to 2^64 - 1.
inline uint64_t count_option(const boost::program_options::variables_map& vm, const char* name) {
  const std::string text = vm[name].as<std::string>();
  bool digits = !text.empty();
  for (char c : text) digits = digits && std::isdigit(static_cast<unsigned char>(c));
  errno = 0;
  unsigned long long v = digits ? std::strtoull(text.c_str(), nullptr, 10) : 0;
  if (!digits || errno == ERANGE)
    throw UserError(std::string("--") + name + ": error: expected a count from 0 to 18446744073709551615, not '" + text + "'");
  return v;
}

}  // namespace mpsim::cli
