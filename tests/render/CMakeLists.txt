# The renderer on the simulated machine equals the host golden model, bit for bit. Cases named
# *Long* (the paper's 128^3 frames) run under `make test-long` only.
add_executable(mpsim_render_tests render_test.cpp soak_test.cpp)
target_link_libraries(mpsim_render_tests PRIVATE mpsim_render_driver GTest::gtest_main)
gtest_discover_tests(mpsim_render_tests DISCOVERY_TIMEOUT 120 TEST_FILTER "-*Long*" PROPERTIES TIMEOUT 900)
gtest_discover_tests(mpsim_render_tests DISCOVERY_TIMEOUT 120 TEST_FILTER "*Long*" TEST_SUFFIX ".long"
  PROPERTIES LABELS long TIMEOUT 3600)

# Fused execution against unfused: every example, random programs, faults inside a batch and
# rendered frames give the same stats, outputs and final state.
add_executable(mpsim_fusion_tests fusion_test.cpp)
target_link_libraries(mpsim_fusion_tests PRIVATE mpsim_render_driver GTest::gtest_main)
target_compile_definitions(mpsim_fusion_tests PRIVATE MPSIM_SOURCE_DIR="${MPSIM_SOURCE_DIR}")
gtest_discover_tests(mpsim_fusion_tests DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
