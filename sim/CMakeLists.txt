# sim/: the machine. mpsim_core is plain C++ (cores, timing, stats) and runs without SystemC;
# mpsim_systemc adds the SystemC modules and the host session around the same cores.
add_subdirectory(image_file)

# The router network's rounds and costs (sim/timing/router_network.*): plain C++, usable without
# the rest of the machine (the router tests, benchmark and heat-map tool link it alone).
add_library(mpsim_net STATIC timing/router_network.cpp)
target_include_directories(mpsim_net PUBLIC ${MPSIM_SOURCE_DIR})

# Pictures of a router operation, written through sim/image_file (OpenImageIO, loaded on first use).
add_library(mpsim_heatmap STATIC stats/router_heatmap.cpp)
target_link_libraries(mpsim_heatmap PUBLIC mpsim_net PRIVATE mpsim_image_file)

add_library(mpsim_core STATIC
  timing/machine_model.cpp timing/cost_model.cpp timing/cost_listing.cpp timing/dpu_timing.cpp
  pe/pe_array.cpp
  net/xnet.cpp net/router.cpp
  acu/acu.cpp acu/bounds_check.cpp
  stats/stats.cpp stats/trace.cpp stats/profile.cpp)
target_link_libraries(mpsim_core PUBLIC mpsim_isa mpsim_net PkgConfig::TOMLPP nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_compile_definitions(mpsim_core PRIVATE MPSIM_DEFAULT_MODELS_DIR="${MPSIM_SOURCE_DIR}/models")
# A plural float op computes every lane and keeps the enabled ones (pe_array.cpp, masked_write).
# Under the default -ftrapping-math the compiler may not evaluate a float op for a lane whose
# result is discarded (it could raise a flag), so on hosts without masked vector arithmetic
# (AVX2, not AVX-512) it sinks the op under the enable test and the loop stays scalar: 4x slower
# float PE loops on such a host. Nothing reads the host's floating-point flags, and the option
# changes no result (each operation still rounds as IEEE says), so the simulation stays
# bit-identical to the golden model. -fno-math-errno likewise: a square root that must set errno
# for a negative operand is a library call per lane; without errno it is the host's vector square
# root, which rounds the same (IEEE's square root is exact-rounded), 10x faster.
set_source_files_properties(pe/pe_array.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-fno-math-errno")

add_library(mpsim_systemc STATIC machine/machine.cpp host/session.cpp)
target_link_libraries(mpsim_systemc PUBLIC mpsim_core mpsim_heatmap PkgConfig::SYSTEMC)

add_subdirectory(cli)
