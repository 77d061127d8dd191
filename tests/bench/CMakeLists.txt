# Benchmarks, not tests: `make bench` runs them (speed targets are measured, never asserted); the
# one test here checks only that the frame benchmark works.
add_executable(mpsim_bench pe_bench.cpp)
target_link_libraries(mpsim_bench PRIVATE mpsim_core)

# The frame benchmark's script on a tiny render, once: that it runs and reads the stats and the
# baselines. Its timings are not asserted.
add_test(NAME bench.frame_bench_check
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/frame_bench.py $<TARGET_FILE:mpsim> --check --runs 1
                 --baseline ${CMAKE_CURRENT_SOURCE_DIR}/frame_baseline.json
                 --write-baseline ${CMAKE_CURRENT_BINARY_DIR}/frame_baseline_check.json
                 -- --volume phantom:sphere:16 --machine mp1-1k)
