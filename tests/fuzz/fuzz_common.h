// What the fuzz targets share: when an outcome is a finding, and a private directory for the
// files a target writes (the loaders under test read paths, not bytes).
//
// A UserError (or a Diagnostics error) is the answer bad input deserves. A finding is anything
// else: another exception, a diagnostic that admits an internal error, or an invariant the code
// promises (a round trip, a probe agreeing with the load) broken. A finding prints what broke
// and aborts, so that libFuzzer keeps the input and the replay test fails.
#pragma once

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "isa/diagnostics.h"

namespace mpsim::fuzz {

[[noreturn]] inline void finding(const char* target, const std::string& what) {
  std::fprintf(stderr, "%s fuzz: finding: %s\n", target, what.c_str());
  std::fflush(stderr);
  std::abort();
}

// The compiler reports its own failures as diagnostics that begin "internal compiler error"
// (isa/mplc); the message proper, not the formatted diagnostic, which quotes the source line.
inline bool admits_internal_error(const std::string& message) {
  return message.rfind("internal compiler error", 0) == 0 || message.rfind("internal error", 0) == 0;
}

inline void check_diagnostics(const char* target, const Diagnostics& d) {
  for (const Diagnostic& x : d.all())
    if (admits_internal_error(x.message)) finding(target, "a diagnostic admits an internal error:\n" + d.format());
}

// MPSIM_FUZZ_VERBOSE=1 prints every refusal: what an input of a corpus reaches.
inline void note_refusal(const char* what) {
  static const bool verbose = std::getenv("MPSIM_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "refused: %s\n", what);
}

// Runs f; a UserError is the expected refusal (true: f returned, false: it refused). Any other
// exception is a finding: the tools report those as "internal error" (sim/cli/mpsim.cpp), and
// the code's own internal errors are thrown as such (std::logic_error, std::runtime_error). A
// refusal's text is not searched: it quotes the input, which may say anything. `Expected` adds
// a further exception type that is a refusal too.
struct NoOtherRefusal : std::exception {};
template <class Expected = NoOtherRefusal, class F>
bool refuses_or_runs(const char* target, F&& f) {
  try {
    f();
    return true;
  } catch (const UserError& e) {
    note_refusal(e.what());
    return false;
  } catch (const Expected& e) {
    note_refusal(e.what());
    return false;
  } catch (const std::exception& e) {
    finding(target, std::string("unexpected exception ") + typeid(e).name() + ": " + e.what());
  }
}

// A directory of this process's own, removed at exit. What the fuzzer writes goes here and
// nowhere else. A finding aborts, and libFuzzer ends without exit handlers, so the directories
// of processes that are gone are removed when the next one starts (the name holds the pid).
inline const std::filesystem::path& private_dir() {
  namespace fs = std::filesystem;
  struct Dir {
    fs::path path;
    ~Dir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Dir dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    const fs::path base = tmp && *tmp ? tmp : "/tmp";
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(base, ec)) {
      std::string name = e.path().filename().string();
      if (name.rfind("mpsim-fuzz-", 0) != 0) continue;
      long pid = std::strtol(name.c_str() + 11, nullptr, 10);
      if (pid > 0 && kill(pid_t(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
    }
    std::string pattern = (base / ("mpsim-fuzz-" + std::to_string(getpid()) + "-XXXXXX")).string();
    if (!mkdtemp(pattern.data())) {
      std::perror("mpsim fuzz: mkdtemp");
      std::abort();
    }
    return Dir{pattern};
  }();
  return dir.path;
}

inline void write_bytes(const std::filesystem::path& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(static_cast<const char*>(data), std::streamsize(size));
  if (!out) {
    std::fprintf(stderr, "mpsim fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
}

}  // namespace mpsim::fuzz
