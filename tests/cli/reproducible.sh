#!/usr/bin/env bash
# The same scenario and seed give the same summary.json, byte for byte, apart from the
# process's wall time and peak resident set (the fields that measure the machine, not the
# flight).
set -euo pipefail
rocket6="$1"
src="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# Under the sanitizers (ROCKET6_SANITIZED=1) at the fast setting: a tenth of the cost, the same
# question.
fast=()
if [ "${ROCKET6_SANITIZED:-0}" = 1 ]; then fast=(--step 0.005 --integrator heun); fi
for k in 1 2; do
  "$rocket6" run "$src/scenarios/slv_insertion.yaml" --out "$tmp/run$k" --quiet "${fast[@]}"
  grep -v -e '"wall_time_s"' -e '"peak_rss_kib"' "$tmp/run$k/summary.json" > "$tmp/summary$k.json"
done
if ! cmp -s "$tmp/summary1.json" "$tmp/summary2.json"; then
  echo "summary.json differs between two runs of the same scenario and seed:" >&2
  diff "$tmp/summary1.json" "$tmp/summary2.json" >&2 || true
  exit 1
fi
# And the whole time history too.
cmp "$tmp/run1/trajectory.csv" "$tmp/run2/trajectory.csv"
lines=$(wc -l < "$tmp/summary1.json")
echo "reproducible: summary.json ($lines lines without wall time and RSS) and trajectory.csv identical"
