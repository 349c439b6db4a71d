# rocket6: the two commands of the README, and a few more for developers.
#   make demo   set up, build, run the main scenario and print its summary
#   make test   set up, build, run the whole test suite (ctest)
BUILD     ?= build/release
SAN_BUILD ?= build/sanitize
JOBS      ?= $(shell nproc)
DEMO      ?= scenarios/slv_insertion_ideal.yaml

.PHONY: setup build demo test test-quick build-sanitize test-sanitize fuzz-short bench side-by-side bench-mpi format clean

setup:
	@scripts/setup-deps.sh

# Quiet: a line for the configuration, one progress line for the build, the compiler's output
# (warnings, errors) in full; the generator's directory and target lines only in
# $(BUILD)/build.log (scripts/quiet-build.sh).
build: setup
	@scripts/quiet-build.sh . $(BUILD) $(JOBS) -DCMAKE_BUILD_TYPE=Release

demo: build
	$(BUILD)/rocket6 run $(DEMO) --out out/demo
	$(BUILD)/rocket6 plot out/demo

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS)

# The unit tests and lints alone (ctest labels unit and lint): under half a minute once built.
test-quick: build
	ctest --test-dir $(BUILD) --output-on-failure -j$(JOBS) -L 'unit|lint'

# The whole suite under AddressSanitizer and UndefinedBehaviorSanitizer: clang at -O2 (the
# suite 793 s against 983 s at -O1 on 2 cores, the same 443 tests passing, 2026-12-25); the
# same build also carries the libFuzzer targets (so that CI compiles the code twice, not
# three times).
build-sanitize: setup
	@scripts/quiet-build.sh . $(SAN_BUILD) $(JOBS) -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O2 -g1" -DROCKET6_SANITIZE=ON -DROCKET6_FUZZ=ON \
	  -DROCKET6_BUILD_BENCH=OFF

test-sanitize: build-sanitize
	ctest --test-dir $(SAN_BUILD) --output-on-failure -j$(JOBS)

# Each libFuzzer target for 60 s (clang, ASan + UBSan; scripts/fuzz.sh). Reuses the sanitizer
# build when make test-sanitize has configured it, else builds its own in build/fuzz.
fuzz-short: setup
	JOBS=$(JOBS) FUZZ_BUILD=$$(grep -qs '^ROCKET6_FUZZ:BOOL=ON' $(SAN_BUILD)/CMakeCache.txt && \
	  echo $(SAN_BUILD) || echo build/fuzz) scripts/fuzz.sh 60

# Micro benchmarks (Google Benchmark, 5 repetitions) and whole-process figures (whole runs,
# step-size study, Monte Carlo throughput on 1 and 2 threads, peak RSS) into bench/results.json,
# then a table. A Release build of its own, so that benchmarking never rebuilds a tree that is
# being tested in. About 5 minutes on 2 cores; the issue's 100-run figure: make bench MC_RUNS=100.
BENCH_BUILD ?= build/bench
MC_RUNS     ?= 20
REPEATS     ?= 7
RSS_RUNS    ?= 20,200
# The original ROCKET6G's executable (scripts/build-original.sh builds one) for the side-by-side
# ratios; without it they are taken against the figure bench/side_by_side.py quotes, with its date.
CADAC_BIN   ?=
bench: setup
	@cmake -S . -B $(BENCH_BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BENCH_BUILD) -j$(JOBS) --target rocket6 rocket6_bench
	/usr/bin/python3 bench/run_bench.py --build $(BENCH_BUILD) --repetitions 5 \
	  --repeats $(REPEATS) --mc-runs $(MC_RUNS) --rss-runs $(RSS_RUNS) --cadac-bin "$(CADAC_BIN)"

# The side-by-side figures alone (about 1.5 minutes): bench/side_by_side.json.
side-by-side: setup
	@cmake -S . -B $(BENCH_BUILD) -DCMAKE_BUILD_TYPE=Release > /dev/null
	@cmake --build $(BENCH_BUILD) -j$(JOBS) --target rocket6
	/usr/bin/python3 bench/side_by_side.py --rocket6 $(BENCH_BUILD)/rocket6 --repeats $(REPEATS) \
	  --cadac-bin "$(CADAC_BIN)"

# Campaigns beyond one process (docs/cluster.md): throughput on 1 and 2 MPI ranks, the
# coordinating rank's capacity, peak memory against the runs, the model for 10-1000 ranks;
# into bench/mpi_results.json. About 20 minutes on 2 cores (the 1e4- and 1e5-run campaigns).
bench-mpi: build
	/usr/bin/python3 bench/mpi_bench.py --build $(BUILD)

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf build out
