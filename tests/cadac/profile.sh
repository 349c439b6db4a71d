#!/usr/bin/env bash
# A CADAC deck flown as the original flies it (the compatibility profile rocket6g and the deck's
# own data files): the ideal deck against the original's own time history, the deck's aero deck
# read and used, a missing or bad weather deck an error naming the file, --physics rocket6.
# Arguments: ROCKET6_BINARY SOURCE_DIR; ROCKET6_SHARED_DIR names ../shared.
source "$(dirname "$0")/../cli/check_lib.sh"
ref="${ROCKET6_SHARED_DIR:-$src/../shared}/reference/rocket6g"
if [ ! -f "$ref/original_ideal_plot1.csv" ]; then
  echo "skipped: $ref/original_ideal_plot1.csv not found"
  exit 0
fi
py=/usr/bin/python3

# 1. The ideal deck overlays the original's trajectory.
# The original's own flight leaves the envelope (total alpha 28 deg > 20 deg in its stage-1
# pitch-over, 48-61 s): rocket6 says so with envelope_exceeded, exit 5.
"$bin" run "$ref/input_insertion_ideal.asc" --out "$work/ideal" --quiet
status=$?
check "ideal deck flies, outside the envelope as the original (exit 5)" test "$status" = 5
check "... envelope_exceeded in summary.json" grep -q '"status": "envelope_exceeded"' "$work/ideal/summary.json"
check "... within the tolerances of the original's time history" \
  "$py" "$src/tests/cadac/check_against_original.py" "$ref/original_ideal_plot1.csv" "$work/ideal"
check "... the compare tool prints its table and draws it" \
  "$py" "$src/tools/compare_cadac.py" "$ref/original_ideal_plot1.csv" "$work/ideal" \
  --plot "$work/compare.png" --json "$work/compare.json"
check "... the plot exists" test -s "$work/compare.png"
check "... the table has three phases" \
  "$py" -c "import json,sys; sys.exit(len(json.load(open('$work/compare.json'))['phases']) != 3)"
check "... the effective scenario carries the profile" \
  grep -q "profile: rocket6g" "$work/ideal/scenario_effective.yaml"

# The imported scenario keeps it: the profile, the deck's data files, the same flight; its
# comment says how to fly rocket6's own physics.
check "import-cadac writes the deck's scenario" \
  "$bin" import-cadac "$ref/input_insertion_ideal.asc" --out "$work/imported.yaml"
check "... with the profile" grep -q "^compatibility: {profile: rocket6g}" "$work/imported.yaml"
check "... naming the deck's own aero deck" grep -q "aero_deck: .*aero_deck_SLV.asc" "$work/imported.yaml"
check "... saying how to fly rocket6's physics" grep -q -- "--physics rocket6" "$work/imported.yaml"
"$bin" run "$work/imported.yaml" --out "$work/imported_run" --quiet
check "... which flies the deck's trajectory bit for bit" \
  cmp -s "$work/ideal/trajectory.csv" "$work/imported_run/trajectory.csv"

# 2. The deck's own aero deck: CA0 doubled changes the flight.
mkdir -p "$work/edited"
cp "$ref/input_insertion_ideal.asc" "$ref/weather_deck_Wallops.asc" "$work/edited/"
"$py" - "$ref/aero_deck_SLV.asc" "$work/edited/aero_deck_SLV.asc" <<'PY'
import sys
out, doubling = [], False
for line in open(sys.argv[1]).read().splitlines():
    w = line.split()
    if len(w) >= 2 and w[0] in ("1DIM", "2DIM", "3DIM"):
        doubling = w[0] == "1DIM" and w[1].startswith("ca0slv") and not w[1].startswith("ca0b")
    elif doubling and len(w) == 2:
        try:
            line = f"{w[0]} {float(w[1]) * 2}"
        except ValueError:
            pass
    out.append(line)
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
"$bin" run "$work/edited/input_insertion_ideal.asc" --out "$work/edited_run" --quiet
status=$?
check "edited aero deck: no cut-off any more (exit 4, target_not_reached)" test "$status" = 4
check "... its trajectory differs" \
  bash -c "! cmp -s '$work/ideal/trajectory.csv' '$work/edited_run/trajectory.csv'"

# 3. A missing or bad weather deck is an error naming the file; nothing is written.
mkdir -p "$work/missing"
cp "$ref/input_insertion_ideal.asc" "$ref/aero_deck_SLV.asc" "$work/missing/"
msg="$("$bin" run "$work/missing/input_insertion_ideal.asc" --out "$work/missing_run" 2>&1)"
status=$?
check "missing weather deck: exit 2" test "$status" = 2
check "... one line naming the deck's line and the file" \
  bash -c "[ \$(printf '%s\n' \"\$1\" | wc -l) = 1 ] && printf '%s' \"\$1\" | grep -q 'input_insertion_ideal.asc:52: WEATHER_DECK: .*no such file: .*weather_deck_Wallops.asc'" _ "$msg"
check "... nothing written" test ! -e "$work/missing_run"
echo "garbage" > "$work/missing/weather_deck_Wallops.asc"
msg="$("$bin" run "$work/missing/input_insertion_ideal.asc" --out "$work/missing_run" 2>&1)"
status=$?
check "garbage weather deck: exit 2" test "$status" = 2
check "... names the weather deck" \
  bash -c "printf '%s' \"\$1\" | grep -q 'weather_deck_Wallops.asc:1: no tables found'" _ "$msg"

# 4. --physics rocket6 flies rocket6's own physics: the native replacements, with warnings.
msg="$("$bin" run "$ref/input_insertion_ideal.asc" --physics rocket6 --out "$work/own" 2>&1)"
check "--physics rocket6: the pitch program replaced, with a warning" \
  bash -c "printf '%s' \"\$1\" | grep -q 'ancomx -0.15 replaced by -0.38'" _ "$msg"
check "... no profile in its effective scenario" \
  grep -q "profile: none" "$work/own/scenario_effective.yaml"

echo "cadac profile: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
