#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang with ASan and UBSan, in build/fuzz) and runs each
# for SECONDS seconds in one process, then prints the executions per target.
# Usage: scripts/fuzz.sh SECONDS [TARGET...]
#   (targets: scenario_yaml cadac_deck cadac_table table_file daveml; default all five)
#   JOBS=N         build parallelism (default 1)
#   FUZZ_BUILD=DIR build directory (default build/fuzz)
#   RUNS=N         stop each target after N executions instead (SECONDS still caps the time)
#   MAX_LEN=N      largest input in bytes (default 65536; smaller is faster for the deck readers)
# Seeds: fuzz/corpus/<target>/ and the shipped files (scenarios/, data/slv/, data/nesc/, and
# the original's decks and NASA's DAVE-ML models in ../shared/reference when present); what the fuzzer adds goes to
# FUZZ_BUILD/corpus/<target>/, crashes to FUZZ_BUILD/artifacts/<target>/. Exit status 1 when a
# target found a crash, a leak or a timeout.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:?usage: scripts/fuzz.sh SECONDS [TARGET...]}"
shift
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(scenario_yaml cadac_deck cadac_table table_file daveml)
build="${FUZZ_BUILD:-build/fuzz}"
shared="${ROCKET6_SHARED_DIR:-../shared}/reference/rocket6g"
nesc_models="${ROCKET6_SHARED_DIR:-../shared}/reference/nesc/models"

# A build directory that is already configured for fuzzing (e.g. the sanitizer build, which
# make test-sanitize configures with ROCKET6_FUZZ=ON) is used as it is.
if ! grep -qs '^ROCKET6_FUZZ:BOOL=ON' "$build/CMakeCache.txt"; then
  cmake -S . -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DROCKET6_FUZZ=ON -DROCKET6_BUILD_TESTS=OFF -DROCKET6_BUILD_BENCH=OFF >/dev/null
fi
build_targets=()
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
cmake --build "$build" -j"${JOBS:-1}" --target "${build_targets[@]}" >/dev/null

seeds_of() {  # the seed directories of a target
  echo "fuzz/corpus/$1"
  case "$1" in
    scenario_yaml) echo scenarios ;;
    table_file) echo data/slv ;;
    cadac_deck | cadac_table) [ -d "$shared" ] && echo "$shared" ;;
    daveml)
      echo data/nesc/two_stage
      [ -d "$nesc_models" ] && find "$nesc_models" -name '*.dml' -size -64k -printf '%h\n' | sort -u
      ;;
  esac
  return 0
}

# Bounded inputs: 64 KiB each, 2 GiB of memory, 10 s per input; leaks are findings too.
failed=0
results=()
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t/"
  mkdir -p "$corpus" "$artifacts"
  log="$build/fuzz_$t.log"
  mapfile -t seeds < <(seeds_of "$t")
  echo "fuzz: $t for $seconds s (log $log)"
  status=0
  start=$SECONDS
  "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -runs="${RUNS:--1}" \
    -max_len="${MAX_LEN:-65536}" \
    -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 -dict="fuzz/$t.dict" \
    -artifact_prefix="$artifacts" "$corpus" "${seeds[@]}" >"$log" 2>&1 || status=$?
  elapsed=$((SECONDS - start))
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  outcome="ok"
  if [ "$status" -ne 0 ]; then
    outcome="FAILED (status $status; see $log and $artifacts)"
    failed=1
  fi
  results+=("$(printf '%-14s %12s executions in %5d s, %6s exec/s  %s' "$t" "${execs:-?}" \
    "$elapsed" "${rate:-?}" "$outcome")")
done

echo "fuzz: $seconds s per target"
printf '  %s\n' "${results[@]}"
exit "$failed"
