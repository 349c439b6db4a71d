#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang with ASan and UBSan, in build/fuzz) and runs each
# for SECONDS seconds in one process, then prints the executions per target.
# Usage: scripts/fuzz.sh SECONDS [TARGET...]
#   (targets: scenario_yaml cadac_deck cadac_table table_file daveml; default all five)
#   JOBS=N         build parallelism, and how many targets fuzz at once (default 1; each
#                  target is one process on one core, so 2 cores fuzz two at a time with the
#                  same SECONDS each: five targets take 3 x SECONDS instead of 5 x SECONDS)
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
fuzz_one() {  # fuzz_one TARGET: runs it, then writes its result line to $build/fuzz_TARGET.result
  local t="$1" corpus="$build/corpus/$1" artifacts="$build/artifacts/$1/" log="$build/fuzz_$1.log"
  local status=0 start=$SECONDS seeds execs rate outcome="ok"
  mkdir -p "$corpus" "$artifacts"
  mapfile -t seeds < <(seeds_of "$t")
  # The file-based targets write each input into a scratch directory (fuzz/fuzz_files.hpp) that
  # lives as long as the process: under the build directory, removed when the target ends.
  local scratch="$build/fuzz_tmp/$t"
  rm -rf "$scratch" && mkdir -p "$scratch"
  TMPDIR="$scratch" "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -runs="${RUNS:--1}" \
    -max_len="${MAX_LEN:-65536}" \
    -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 -dict="fuzz/$t.dict" \
    -artifact_prefix="$artifacts" "$corpus" "${seeds[@]}" >"$log" 2>&1 || status=$?
  rm -rf "$scratch"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  if [ "$status" -ne 0 ]; then outcome="FAILED (status $status; see $log and $artifacts)"; fi
  printf '%-14s %12s executions in %5d s, %6s exec/s  %s\n' "$t" "${execs:-?}" \
    "$((SECONDS - start))" "${rate:-?}" "$outcome" >"$build/fuzz_$t.result"
}

parallel="${JOBS:-1}"
running=0
for t in "${targets[@]}"; do
  echo "fuzz: $t for $seconds s (log $build/fuzz_$t.log)"
  rm -f "$build/fuzz_$t.result"
  fuzz_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true

failed=0
echo "fuzz: $seconds s per target, $parallel at a time"
for t in "${targets[@]}"; do
  if [ -f "$build/fuzz_$t.result" ]; then
    line="$(cat "$build/fuzz_$t.result")"
  else
    line="$t: no result (the fuzzing shell failed)"
  fi
  printf '  %s\n' "$line"
  case "$line" in *FAILED* | *"no result"*) failed=1 ;; esac
done
exit "$failed"
