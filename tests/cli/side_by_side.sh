#!/usr/bin/env bash
# bench/side_by_side.py (issue 34; make bench CADAC_BIN=..., make side-by-side), the tool that
# times rocket6 beside the original ROCKET6G: with a stand-in for the original's executable
# (a script that reads input.asc in its directory, as the original does, and writes plot1.asc)
# it flies every case once, checks each inside the insertion goal, and gives each case's ratio
# to the original's median; without one, its ratios are to the figure it quotes, with its date.
# What the ratios are on this machine is the benchmark's business, not this test's.
# Usage: side_by_side.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/check_lib.sh"
py=/usr/bin/python3
shared="${ROCKET6_SHARED_DIR:-$src/../shared}"
if [ ! -f "$shared/reference/rocket6g/input_insertion_ideal.asc" ]; then
  # The tool flies the original's deck: without ../shared there is nothing to time beside.
  echo "skip: side_by_side ($shared/reference/rocket6g/input_insertion_ideal.asc not found)"
  exit 0
fi

fake="$work/original"
cat >"$fake" <<'FAKE'
#!/usr/bin/env bash
# Stands in for ROCKET6G: it needs input.asc and the decks it names beside it.
grep -q "aero_deck_SLV.asc" input.asc && test -f aero_deck_SLV.asc || exit 3
echo "plot1 stand-in" >plot1.asc
FAKE
chmod +x "$fake"

"$py" "$src/bench/side_by_side.py" --rocket6 "$bin" --cadac-bin "$fake" --repeats 1 --skip-mc \
  --out "$work/with.json" >"$work/with.txt" 2>&1
check "side_by_side with an original exits 0" test $? -eq 0
"$py" "$src/bench/side_by_side.py" --rocket6 "$bin" --repeats 1 --skip-mc \
  --out "$work/without.json" >"$work/without.txt" 2>&1
check "side_by_side without one exits 0" test $? -eq 0

"$py" - "$work/with.json" "$work/without.json" <<'PY'
import json, sys
bad = []
with_, without = (json.load(open(p)) for p in sys.argv[1:3])
want = ["original", "deck_1ms", "fast_ideal", "fast_ideal_kick"]
if list(with_["cases"]) != want:
    bad.append(f"cases {list(with_['cases'])}, not {want}")
o = with_["cases"]["original"]["cpu_s"]["median"]
for rec, base in ((with_, o), (without, without["original"]["cpu_s_median"])):
    for name, c in rec["cases"].items():
        if name == "original":
            continue
        r = c["result"]
        # Inside the goal: guidance.tolerance's defaults.
        if not (abs(r["radius_error_m"]) <= 25 and abs(r["speed_error_mps"]) <= 2
                and abs(r["flight_path_angle_error_deg"]) <= 0.02):
            bad.append(f"{name}: outside the goal {r}")
        ratio = base / c["cpu_s"]["median"]
        if abs(c["speedup_cpu"] - ratio) > 1e-9 * ratio:
            bad.append(f"{name}: speedup {c['speedup_cpu']} is not {ratio}")
if with_["original"]["how"] != "measured in these rounds":
    bad.append(f"with an original: its base is {with_['original']}")
if not without["original"].get("date") or "original" in without["cases"]:
    bad.append(f"without one: base {without['original']}, cases {list(without['cases'])}")
# The kick flown beside is the design's.
k = with_["kick_pitch_deg"]
argv = " ".join(with_["cases"]["fast_ideal_kick"]["argv"])
if f"kick_pitch_deg={k!r}" not in argv:
    bad.append(f"the given kick is not the design's {k}: {argv}")
print("\n".join(bad))
sys.exit(1 if bad else 0)
PY
check "both records: every case inside the goal, ratios to the original's median" test $? -eq 0
grep -q "x CPU" "$work/with.txt"
check "the table is printed" test $? -eq 0
echo "side_by_side: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
