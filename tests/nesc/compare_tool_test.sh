#!/usr/bin/env bash
# tools/compare_nesc.py, the user's NESC comparison (issue 33), on case 1: it flies the
# check's scenario, reports every quantity of scenarios/nesc/checks.json within tolerance
# (exit 0, the table, the JSON), draws the case's figure (PIL reads it); on the same run with
# its altitude raised by 1 m (the envelope there is a few mm wide, the tolerance 1 cm) it
# reports alt_m outside and exits 1 (--no-plot: no figure); a check it does not know is exit 2. Exit 77 (skipped)
# without the reference data.
# Usage: compare_tool_test.sh ROCKET6_BINARY SOURCE_DIR SHARED_DIR
set -u
bin="$1"
src="$2"
refdir="$3/reference/nesc/cases"
[ -d "$refdir/Atmos_01_DroppedSphere" ] || { echo "SKIP: no reference data at $refdir"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
tool=(/usr/bin/python3 "$src/tools/compare_nesc.py" --rocket6 "$bin" --refdir "$refdir")
failures=0
check() {  # check "description" command...
  local what="$1"
  shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; failures=$((failures + 1)); fi
}

"${tool[@]}" nesc_01_dropped_sphere --out "$work/ok" --json "$work/ok.json" >"$work/ok.txt" 2>&1
status=$?
cat "$work/ok.txt"
check "case 1: exit 0 (got $status)" test "$status" -eq 0
check "case 1: PASS line" grep -q "^PASS: nesc_01_dropped_sphere: every compared sample" \
  "$work/ok.txt"
check "case 1: the 12 quantities ok" test "$(grep -cE '^[a-z_]+ .* ok$' "$work/ok.txt")" -eq 12
check "case 1: the JSON report and the figure" /usr/bin/python3 - "$work" <<'PY'
import json, sys
from PIL import Image
w = sys.argv[1]
r = json.load(open(f"{w}/ok.json"))
c = r["checks"][0]
assert r["passed"] and c["passed"] and c["reference_sims"] == [
    "sim_01", "sim_02", "sim_03", "sim_04", "sim_06"], c["reference_sims"]
alt = c["quantities"]["alt_m"]
assert alt["tol_abs"] == 0.01 and alt["tol_rel"] == 1e-6, alt  # checks.json's default
assert alt["samples"] == 301 and alt["violations"] == 0 and alt["max_diff_to_nearest"] < 1e-4, alt
with Image.open(f"{w}/ok/nesc_01_dropped_sphere.png") as im:
    assert im.format == "PNG" and im.size[0] > 800 and im.size[1] > 800, im.size
PY

# The same run, 1 m higher: outside the envelope.
cp -r "$work/ok/nesc_01_dropped_sphere/run" "$work/high"
/usr/bin/python3 - "$work/high/trajectory.csv" <<'PY'
import sys
import pandas as pd
f = sys.argv[1]
t = pd.read_csv(f)
t["alt_m"] += 1.0
t.to_csv(f, index=False)
PY
"${tool[@]}" nesc_01_dropped_sphere --run-dir "$work/high" --out "$work/bad" --no-plot \
  >"$work/bad.txt" 2>&1
status=$?
cat "$work/bad.txt"
check "1 m higher: exit 1 (got $status)" test "$status" -eq 1
check "1 m higher: alt_m OUTSIDE" grep -qE '^alt_m .* OUTSIDE$' "$work/bad.txt"
check "1 m higher: the FAIL line names alt_m" \
  grep -q "^FAIL: nesc_01_dropped_sphere: alt_m: 301 of 301 samples outside" "$work/bad.txt"
check "--no-plot: no figure" test ! -e "$work/bad/nesc_01_dropped_sphere.png"

"${tool[@]}" nesc_99_unknown --out "$work/unknown" >"$work/unknown.txt" 2>&1
status=$?
check "an unknown check: exit 2 (got $status)" test "$status" -eq 2
check "an unknown check: one line naming it" \
  test "$(grep -c 'compare_nesc: unknown check nesc_99_unknown' "$work/unknown.txt")" -eq 1

echo "compare_tool_test: $failures failed"
[ "$failures" -eq 0 ]
