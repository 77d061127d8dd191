# One test directory per part of the source; each registers its cases with CTest.
# Tests labelled "long" run only under `make test-long`; a test named *Long* is labelled so.
# bench/ holds the benchmarks (MPSIM_TOOLS) and a check that the frame benchmark runs.
foreach(part layers isa sim net mplc volren render cli bench report fuzz)
  if(part STREQUAL bench AND NOT MPSIM_TOOLS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
