#!/usr/bin/env bash
# Behaviour identity: the outputs of every shipped scenario, of the original's decks and of two
# 20-run campaigns, byte for byte, against the SHA-256 digests in digests.txt beside this
# script. A refactoring must leave them all unchanged; a change of behaviour updates digests.txt
# in a commit that says why (`check_identity.sh ROCKET6 SRC --write`).
#
# Compared: trajectory.csv and summary.json (less "wall_time_s" and "peak_rss_kib", which
# measure the machine) of each run; runs.csv and statistics.json of each campaign. The decks'
# cases are left out (and said so) when ../shared is not beside the source tree.
#
# Usage: check_identity.sh ROCKET6 SRC [--write]
set -euo pipefail
rocket6="$1"
src="$2"
mode="${3:-check}"
shared="${ROCKET6_SHARED_DIR:-$src/../shared}"
decks="$shared/reference/rocket6g"
digests="$src/tests/identity/digests.txt"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
out="$tmp/digests.txt"
: > "$out"

# A run's or campaign's exit status that reports its outcome (3 failed, 4 target not reached,
# 5 envelope exceeded, 6 some campaign runs did not complete): the outputs are compared all
# the same. 1 and 2 (error, bad input) still stop the check.
outcome() {
  local status=$?
  [ "$status" -ge 3 ] && [ "$status" -le 6 ]
}
# name file: one digest line.
digest() {
  printf '%s %s\n' "$1" "$(sha256sum < "$2" | cut -d' ' -f1)" >> "$out"
}
# name dir: a run's two files (of each vehicle's directory, for a deck with several).
run_digests() {
  if [ ! -f "$2/trajectory.csv" ]; then
    for v in "$2"/*/; do run_digests "$1/$(basename "$v")" "$v"; done
    return
  fi
  digest "$1/trajectory.csv" "$2/trajectory.csv"
  grep -v -e '"wall_time_s"' -e '"peak_rss_kib"' "$2/summary.json" > "$tmp/summary.json"
  digest "$1/summary.json" "$tmp/summary.json"
}
campaign_digests() {
  digest "$1/runs.csv" "$2/runs.csv"
  digest "$1/statistics.json" "$2/statistics.json"
}

for s in "$src"/scenarios/*.yaml "$src"/scenarios/nesc/*.yaml; do
  name="${s#"$src"/}"
  "$rocket6" run "$s" --out "$tmp/run" --quiet || true  # a failed run's outputs count too
  run_digests "$name" "$tmp/run"
  rm -rf "$tmp/run"
done
# The fast setting, which takes other paths (Heun, the first stage reused).
"$rocket6" run "$src/scenarios/slv_insertion.yaml" --step 0.005 --integrator heun \
  --out "$tmp/run" --quiet 2> /dev/null || outcome
run_digests "scenarios/slv_insertion.yaml@fast" "$tmp/run"
rm -rf "$tmp/run"

# A campaign run replayed alone (its draws in summary.json).
"$rocket6" run "$src/scenarios/slv_insertion_mc.yaml" --mc-run 3 --seed 1234 --out "$tmp/run" \
  --quiet 2> /dev/null || outcome
run_digests "scenarios/slv_insertion_mc.yaml@run3" "$tmp/run"
rm -rf "$tmp/run"

"$rocket6" mc "$src/scenarios/slv_insertion_mc.yaml" --runs 20 --seed 1234 --out "$tmp/mc" \
  --quiet 2> /dev/null || outcome
campaign_digests "scenarios/slv_insertion_mc.yaml@mc20" "$tmp/mc"

skipped=""
if [ -d "$decks" ]; then
  for d in input_insertion input_insertion_ideal input_ballistic input_insertion_sensitivity; do
    "$rocket6" run "$decks/$d.asc" --out "$tmp/run" --quiet 2> /dev/null || true
    run_digests "rocket6g/$d.asc" "$tmp/run"
    rm -rf "$tmp/run"
  done
  # The original's input deck as a 20-run campaign (its MONTE line set to 20 runs).
  mkdir -p "$tmp/deck"
  cp "$decks/aero_deck_SLV.asc" "$decks/weather_deck_Wallops.asc" "$tmp/deck/"  # it reads them
  sed 's/^MONTE 1 1234/MONTE 20 1234/' "$decks/input_insertion.asc" > "$tmp/deck/input_insertion.asc"
  "$rocket6" run "$tmp/deck/input_insertion.asc" --out "$tmp/deckmc" --quiet 2> /dev/null || outcome
  campaign_digests "rocket6g/input_insertion.asc@MONTE20" "$tmp/deckmc"
else
  skipped=" (the original's decks left out: no $decks)"
fi

if [ "$mode" = "--write" ]; then
  cp "$out" "$digests"
  echo "identity: wrote $(wc -l < "$out") digests to $digests"
  exit 0
fi
# Compare the lines this run could make (a missing deck leaves its lines out).
expected="$tmp/expected.txt"
awk 'NR==FNR { want[$1] = 1; next } ($1 in want)' "$out" "$digests" > "$expected"
if ! diff "$expected" "$out" > "$tmp/diff"; then
  echo "identity: outputs differ from tests/identity/digests.txt:" >&2
  cat "$tmp/diff" >&2
  exit 1
fi
n=$(wc -l < "$out")
missing=$(awk 'NR==FNR { have[$1] = 1; next } !($1 in have)' "$out" "$digests" | wc -l)
if [ "$missing" -gt 0 ] && [ -d "$decks" ]; then
  echo "identity: $missing digests of digests.txt were not produced" >&2
  exit 1
fi
echo "identity: $n outputs byte-identical to tests/identity/digests.txt$skipped"
