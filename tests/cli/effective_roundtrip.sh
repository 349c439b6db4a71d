#!/usr/bin/env bash
# The effective scenario is the flown scenario (issue 27): for every shipped scenario and the
# original's decks (../shared/reference/rocket6g, skipped when absent), `rocket6 run
# OUT/scenario_effective.yaml` run from another directory flies the same trajectory.csv, byte
# for byte, with the same exit status; a shipped scenario copied alone into an empty folder runs
# (its data files found along the data path) and flies what it flies in the source tree; and
# ROCKET6_DATA_PATH comes before rocket6's data/.
#
# The SLV scenarios fly the fast setting (--step 0.005 --integrator heun), the NESC cases and
# the decks as they are. Under the sanitizers (ROCKET6_SANITIZED=1) one of each kind.
#
# Usage: effective_roundtrip.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/check_lib.sh"
bin="$(realpath "$bin")"
src="$(realpath "$src")"
shared="${ROCKET6_SHARED_DIR:-$src/../shared}"
decks="$shared/reference/rocket6g"
fast=(--step 0.005 --integrator heun)

slv=("$src"/scenarios/*.yaml)
nesc=("$src"/scenarios/nesc/*.yaml)
deck_names=(input_insertion input_insertion_ideal input_ballistic input_insertion_sensitivity)
if [ "${ROCKET6_SANITIZED:-0}" = 1 ]; then
  slv=("$src/scenarios/slv_insertion_ideal.yaml")
  nesc=("$src/scenarios/nesc/atmos_01_dropped_sphere.yaml")
  deck_names=(input_insertion_ideal)
fi

# A run's exit status: 0, or an outcome (3-6) whose outputs are written all the same.
status=0
run() {  # run DIR ARGS...: rocket6 run ARGS in DIR, its status in $status
  local dir="$1"
  shift
  status=0
  (cd "$dir" && "$bin" run "$@" --quiet 2> /dev/null) || status=$?
}

# same_flight NAME OUT: every run directory under OUT (one per vehicle of a deck) reloaded from
# its scenario_effective.yaml, from another directory, flies the same trajectory.csv.
same_flight() {
  local name="$1" out="$2" first="$3"
  local effective
  for effective in $(find "$out" -name scenario_effective.yaml | sort); do
    local dir
    dir="$(dirname "$effective")"
    local again="$work/again.$RANDOM"
    mkdir -p "$work/elsewhere"
    run "$work/elsewhere" "$effective" --out "$again"
    local reloaded=$status
    # A deck's vehicle alone exits with its own outcome; the deck's run exits with the highest
    # of its vehicles' (the sensitivity deck's third misses its target, the others leave the
    # envelope).
    local own="$first"
    if [ "$dir" != "$out" ]; then
      own="$(/usr/bin/python3 -c 'import json, sys
print({"completed": 0, "failed": 3, "target_not_reached": 4, "envelope_exceeded": 5}[json.load(open(sys.argv[1]))["status"]])' "$dir/summary.json")"
    fi
    check "$name ($dir): the effective scenario reloads (status $reloaded, first $own)" \
      test "$reloaded" = "$own"
    check "$name ($dir): the same trajectory.csv" cmp -s "$dir/trajectory.csv" "$again/trajectory.csv"
    rm -rf "$again"
  done
}

# flown NAME STATUS: the first run produced a trajectory (a bad input, 1 or 2, is a failure).
flown() {
  check "$1: flies (status $2)" test "$2" = 0 -o "$2" -ge 3
}

for s in "${slv[@]}"; do
  name="${s#"$src"/}"
  run "$work" "$s" "${fast[@]}" --out "$work/first"
  flown "$name" "$status"
  same_flight "$name" "$work/first" "$status"
  rm -rf "$work/first"
done
for s in "${nesc[@]}"; do
  name="${s#"$src"/}"
  run "$work" "$s" --out "$work/first"
  flown "$name" "$status"
  same_flight "$name" "$work/first" "$status"
  rm -rf "$work/first"
done
# Headings the mission step resolves (an azimuth, a target plane): the effective scenario holds
# them, and the attitude commands that follow them, as flown.
for heading in "initial.launch_azimuth_deg=-75" "guidance.target.inclination_deg=97.5"; do
  run "$work" "$src/scenarios/slv_insertion_ideal.yaml" "${fast[@]}" --set "$heading" \
    --out "$work/first"
  flown "slv_insertion_ideal.yaml --set $heading" "$status"
  same_flight "slv_insertion_ideal.yaml --set $heading" "$work/first" "$status"
  rm -rf "$work/first"
done

# A campaign's run flown alone: its draws and run seed are in its effective scenario.
run "$work" "$src/scenarios/slv_insertion_mc.yaml" "${fast[@]}" --mc-run 3 --seed 1234 \
  --out "$work/first"
flown "slv_insertion_mc.yaml --mc-run 3" "$status"
same_flight "slv_insertion_mc.yaml --mc-run 3" "$work/first" "$status"
rm -rf "$work/first"
if [ -d "$decks" ]; then
  for d in "${deck_names[@]}"; do
    run "$work" "$decks/$d.asc" --out "$work/first"
    flown "rocket6g/$d.asc" "$status"
    same_flight "rocket6g/$d.asc" "$work/first" "$status"
    rm -rf "$work/first"
  done
else
  echo "skipped: the original's decks ($decks is absent)"
fi

# A shipped scenario copied alone into an empty folder: its weather and aero decks are found
# along the data path, and it flies what it flies in the source tree.
mkdir -p "$work/copy"
cp "$src/scenarios/slv_insertion.yaml" "$work/copy/"
run "$work" "$src/scenarios/slv_insertion.yaml" "${fast[@]}" --out "$work/tree"
tree_status=$status
run "$work/copy" slv_insertion.yaml "${fast[@]}" --out out
check "a copied scenario runs (status $status)" test "$status" = "$tree_status"
check "a copied scenario flies as in the source tree" \
  cmp -s "$work/tree/trajectory.csv" "$work/copy/out/trajectory.csv"
check "its effective scenario names the shipped decks, absolute" \
  grep -q "aero_deck: $src/data/slv/aero_deck.yaml" "$work/copy/out/scenario_effective.yaml"

# ROCKET6_DATA_PATH before rocket6's data/.
mkdir -p "$work/mydata"
cp -r "$src/data/slv" "$work/mydata/"
(cd "$work/copy" && ROCKET6_DATA_PATH="$work/nowhere:$work/mydata" \
  "$bin" run slv_insertion.yaml "${fast[@]}" --out env --quiet 2> /dev/null) || true
check "ROCKET6_DATA_PATH is searched before rocket6's data/" \
  grep -q "aero_deck: $work/mydata/slv/aero_deck.yaml" "$work/copy/env/scenario_effective.yaml"

echo "effective round trip: $passes passed, $failures failed"
[ "$failures" = 0 ]
