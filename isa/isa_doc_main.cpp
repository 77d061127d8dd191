// Prints the instruction reference generated from the table (isa/README.md).
#include <cstdio>
#include <cstring>
#include <iostream>

#include "isa/isa_doc.h"
#include "mpsim_version.h"

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0) {
    std::cout << mpsim::version_line("mpsim-isa-doc");
    return 0;
  }
  if (argc == 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0)) {
    std::cout << "usage: mpsim-isa-doc [--version]\n\nPrints the instruction reference (isa/README.md) generated from isa/opcodes.def.\n";
    return 0;
  }
  if (argc > 1) {
    std::fprintf(stderr, "mpsim-isa-doc: error: unexpected argument '%s' (mpsim-isa-doc --help)\n", argv[1]);
    return 1;
  }
  std::cout << mpsim::isa::isa_reference_markdown();
  return 0;
}
