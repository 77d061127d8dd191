# The two commands a new user runs: `make demo` and `make test`. Each installs what is missing,
# configures, builds and runs. Everything else here is a convenience around the CMake build.
BUILD ?= build
JOBS  ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test test-long test-sanitize demo bench fuzz report clean

all: build

deps:
	@scripts/install-deps.sh

$(BUILD)/build.ninja:
	cmake -S . -B $(BUILD) -G Ninja $(CMAKE_FLAGS)

configure: deps $(BUILD)/build.ninja

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) -LE long

test-long: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The suite (without the long cases) under GCC's AddressSanitizer and UndefinedBehaviorSanitizer,
# in its own build directory, without the benchmarks and tools no test runs (MPSIM_TOOLS=OFF).
# Any report fails its test. SystemC's coroutine switches hand ASan no place to keep a fake stack,
# so use-after-return detection (fake stacks: off by default in GCC's runtime, on in clang's) must
# stay off: each switch would free the fake frames of the coroutine it leaves (a crash). The other
# half of SystemC under ASan, the main thread's stack after a run, is sim/host/session.cpp's.
SAN_BUILD ?= build-san
SAN_FLAGS := -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
test-sanitize: deps
	cmake -S . -B $(SAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMPSIM_NATIVE=OFF -DMPSIM_TOOLS=OFF \
	  -DCMAKE_CXX_FLAGS="$(SAN_FLAGS)"
	cmake --build $(SAN_BUILD) -j $(JOBS)
	cd $(SAN_BUILD) && ASAN_OPTIONS=detect_stack_use_after_return=0 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -LE long

demo: build
	@scripts/demo.sh $(BUILD)

# The frame rows time whole renders: medians of BENCH_RUNS interleaved runs, as single runs on a
# shared host vary by a third, beside the committed tests/bench/frame_baseline.json.
BENCH_RUNS ?= 5
bench: build
	$(BUILD)/tests/bench/mpsim_bench
	$(BUILD)/tests/net/mpsim_router_bench
	python3 tests/bench/frame_bench.py $(BUILD)/sim/cli/mpsim --runs $(BENCH_RUNS) --baseline tests/bench/frame_baseline.json

clean:
	rm -rf $(BUILD)

# The libFuzzer targets (tests/fuzz/ and the MPL front end's tests/mplc/fuzz/), built with clang
# (installed when missing), ASan, UBSan and the C++ library's bounds checks in their own build
# directory, then run one after another for FUZZ_SECONDS in all (default 300, split evenly):
# scripts/fuzz.sh. New inputs go to build-fuzz/corpus/NAME; a crash is saved as
# build-fuzz/crash-* and ends the run non-zero. FUZZ_TARGETS="asm stats" runs some of them.
fuzz:
	MPSIM_WITH_CLANG=1 scripts/install-deps.sh
	cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DMPSIM_FUZZ=ON -DMPSIM_NATIVE=OFF \
	  -DCMAKE_CXX_FLAGS="-g -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -D_GLIBCXX_ASSERTIONS"
	cmake --build build-fuzz -j $(JOBS) --target fuzz_targets
	FUZZ_SECONDS=$(or $(FUZZ_SECONDS),300) scripts/fuzz.sh

# The paper reproduced (reports/REPORT.md, figures/, data/): every experiment declared in
# reports/experiments.py, run through Dask on this machine's cores, cached under reports/cache/.
# Pass options through REPORT_FLAGS, e.g. REPORT_FLAGS="--scheduler tcp://host:8786" or "--dry-run".
report: build
	$$(scripts/python-env.sh $(BUILD)) reports/make_report.py --mode full --mpsim $(BUILD)/sim/cli/mpsim $(REPORT_FLAGS)

# A few cells (under five minutes), written to $(BUILD)/report-quick and checked against the
# committed report's model figures.
.PHONY: report-quick
report-quick: build
	$$(scripts/python-env.sh $(BUILD)) reports/make_report.py --mode quick --mpsim $(BUILD)/sim/cli/mpsim \
	  --out $(BUILD)/report-quick --compare-with reports/data/model_figures.json $(REPORT_FLAGS)
