# isa/: the instruction set (one table, isa/opcodes.def) and its tool chain. No SystemC, no costs.
add_library(mpsim_isa STATIC isa.cpp diagnostics.cpp files.cpp program.cpp assembler.cpp disassembler.cpp isa_doc.cpp)
target_include_directories(mpsim_isa PUBLIC ${MPSIM_SOURCE_DIR})

# The reference page isa/README.md is generated from the table; a test keeps it in step.
if(MPSIM_TOOLS)
  add_executable(mpsim-isa-doc isa_doc_main.cpp)
  target_link_libraries(mpsim-isa-doc PRIVATE mpsim_isa mpsim_version)
endif()
add_subdirectory(mplc)
