#!/usr/bin/env bash
# Sweeps and capability maps beyond one process (issue 32), end to end: a two-key sweep flown
# in 4 shards and merged by rocket6 mc-merge, and on 2 and 3 MPI ranks, writes the sweep.csv of
# 'rocket6 sweep' on its threads byte for byte, and sweep.json differs only in how it was
# flown; a capability map (2 points) in 2 shards merged gives its sweep.csv and figure; shards
# of another sweep, a missing, a repeated or an unfinished shard are refused with one line and
# leave no merged directory; rocket6-mpi refuses a sweep of campaigns.
# Usage: sweep_cluster_test.sh ROCKET6 ROCKET6_MPI SOURCE_DIR
mpi_bin="$2"
set -- "$1" "$3"
source "$(dirname "$0")/../cli/check_lib.sh"
export TMPDIR="$work/tmp"  # mpirun's session directory
mkdir -p "$TMPDIR"
ideal="$src/scenarios/slv_insertion_ideal.yaml"
# The plain sweep's points concern the files, not the ascent: the kick given skips each load's
# design (as tests/cli/promise_sweep.sh). 6 points, ~0.1 s each.
fast=(--step 0.005 --integrator heun --quiet)
plain=("$ideal" "${fast[@]}" --set control.gravity_turn.kick_pitch_deg=62.2
  --vary vehicle.payload_mass_kg=0:200:3 --vary guidance.target.inertial_speed_mps=6550,6650)
mpirun_=(mpirun --allow-run-as-root --oversubscribe)
: >"$work/no_plot.py"
export ROCKET6_SWEEP_PLOT_SCRIPT="$work/no_plot.py"
# sweep.json without how it was flown (threads, ranks, shard, merged_from).
what() {
  /usr/bin/python3 -c 'import json,sys
j=json.load(open(sys.argv[1]))
for k in ("threads","ranks","shard","merged_from"): j.pop(k,None)
print(json.dumps(j,sort_keys=True))' "$1"
}
same() {  # same DIR: sweep.csv the reference's bytes, sweep.json the same but for how
  cmp -s "$work/ref/sweep.csv" "$1/sweep.csv" && test "$(what "$work/ref/sweep.json")" = "$(what "$1/sweep.json")"
}

"$bin" sweep "${plain[@]}" --threads 2 --out "$work/ref"
check "threaded reference sweep exits 0" test $? -eq 0
check "reference has 6 rows" test "$(wc -l <"$work/ref/sweep.csv")" -eq 7

# --- Shards: point k in shard k mod 4 ----------------------------------------------------------
for i in 0 1 2 3; do
  "$bin" sweep "${plain[@]}" --threads 1 --shard "$i/4" --out "$work/s$i"
  check "shard $i/4 exits 0" test $? -eq 0
done
check "shard 1/4 holds points 1 and 5" \
  test "$(tail -n +2 "$work/s1/sweep.csv" | cut -d, -f1 | tr '\n' ' ')" = "1 5 "
check "shard 3/4 holds point 3 only" test "$(wc -l <"$work/s3/sweep.csv")" -eq 2
"$bin" mc-merge "$work/s2" "$work/s0" "$work/s3" "$work/s1" --out "$work/merged" >/dev/null
check "mc-merge of the 4 shards (in any order) exits 0" test $? -eq 0
check "merged: sweep.csv identical, sweep.json but for how" same "$work/merged"
check "merged sweep.json names its shards" grep -q '"merged_from"' "$work/merged/sweep.json"
check "merged directory is a sweep's" grep -qx "rocket6 sweep" "$work/merged/.rocket6"

refused() {  # refused "what" PATTERN DIRS...: exit 2, one line, no merged directory left
  local what="$1" pattern="$2"
  shift 2
  "$bin" mc-merge "$@" --out "$work/bad" >/dev/null 2>"$work/err.txt"
  local status=$?
  check "$what: exit 2 (got $status)" test "$status" -eq 2
  check "$what: one line" test "$(wc -l <"$work/err.txt")" -eq 1
  check "$what: '$pattern'" grep -qE "^rocket6: error: .*$pattern" "$work/err.txt" || cat "$work/err.txt"
  check "$what: nothing left behind" test ! -e "$work/bad"
}
refused "a missing shard" "shard 2/4 of the sweep is missing" "$work/s0" "$work/s1" "$work/s3"
refused "a repeated shard" "shard 1/4 given twice" "$work/s0" "$work/s1" "$work/s1" "$work/s2" "$work/s3"
"$bin" sweep "${plain[@]}" --set vehicle.payload_mass_kg=1 --shard 3/4 --out "$work/other3"
refused "another sweep's shard" "differ from those of" "$work/s0" "$work/s1" "$work/s2" "$work/other3"
"$bin" sweep "${plain[@]}" --shard 1/2 --out "$work/half"
refused "a shard of another count" "is one of 4 shards" "$work/s0" "$work/half"
cp -r "$work/s1" "$work/cut1" && head -n 2 "$work/s1/sweep.csv" >"$work/cut1/sweep.csv"
refused "an unfinished shard" "cut1/sweep.csv: holds 1 of the shard's 2 points" \
  "$work/s0" "$work/cut1" "$work/s2" "$work/s3"
refused "a directory without --shard" "not a shard" "$work/ref"
"$bin" sweep "${plain[@]}" --shard 0/7 --out "$work/seven" 2>"$work/err.txt"
check "7 shards of 6 points: exit 2" test $? -eq 2
check "7 shards of 6 points: at most one shard a point" grep -q "at most one shard a point" "$work/err.txt"
"$bin" sweep "${plain[@]}" --shard 2/4 --out "$work/s1" --resume 2>"$work/err.txt"
check "--resume of shard 1/4's directory as shard 2/4: refused" grep -q "flown as shard 1/4" "$work/err.txt"

# --- MPI: points handed out to the ranks ------------------------------------------------------
"${mpirun_[@]}" -n 2 "$mpi_bin" sweep "${plain[@]}" --out "$work/n2"
check "mpirun -n 2 exits 0" test $? -eq 0
check "2 ranks: sweep.csv identical, sweep.json but for how" same "$work/n2"
check "sweep.json records 2 ranks" grep -q '"ranks": 2' "$work/n2/sweep.json"
"${mpirun_[@]}" -n 3 "$mpi_bin" sweep "${plain[@]}" --threads 2 --out "$work/n3"
check "3 ranks of 2 threads: identical" same "$work/n3"
"${mpirun_[@]}" -n 2 "$mpi_bin" sweep "$ideal" "${fast[@]}" --vary vehicle.payload_mass_kg=0,1 \
  --runs 2 --out "$work/mpiruns" 2>"$work/err.txt"
check "rocket6-mpi sweep --runs: exit 2" test $? -eq 2
check "rocket6-mpi sweep --runs: one line, once" test "$(grep -c 'rocket6: error' "$work/err.txt")" -eq 1

# --- A capability map in shards, its figure too -------------------------------------------------
unset ROCKET6_SWEEP_PLOT_SCRIPT
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then export PATH="/usr/bin:$PATH"; fi
map=("$ideal" "${fast[@]}" --max-payload --precision 50
  --vary guidance.target.inertial_speed_mps=6550,6650 --vary guidance.target.flight_path_angle_deg=1)
"$bin" sweep "${map[@]}" --threads 2 --out "$work/map" >/dev/null
check "capability map exits 0" test $? -eq 0
for i in 0 1; do "$bin" sweep "${map[@]}" --threads 1 --shard "$i/2" --out "$work/map$i" >/dev/null; done
"$bin" mc-merge "$work/map0" "$work/map1" --out "$work/mapm" >/dev/null
check "map shards merged: exit 0" test $? -eq 0
check "map shards merged: sweep.csv identical" cmp -s "$work/map/sweep.csv" "$work/mapm/sweep.csv"
if [ -f "$work/map/sweep_capability.png" ]; then
  check "map shards merged: the figure identical" \
    cmp -s "$work/map/sweep_capability.png" "$work/mapm/sweep_capability.png"
fi

echo "sweep_cluster_test: $passes passed, $failures failed"
test "$failures" -eq 0
