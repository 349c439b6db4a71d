#!/usr/bin/env bash
# rocket6 keys (issue 33): every scenario key with its unit, default, range and meaning, from
# the loader's own reads (tests/unit/test_key_schema.cpp holds the table to the loader): the
# whole list, a prefix, --json, and an unknown prefix refused in one line naming the closest key.
# Usage: keys.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/check_lib.sh"
source "$(dirname "$0")/promise_lib.sh"

"$bin" keys >"$work/all.txt" 2>"$work/err.txt"
check "keys: exit 0" test $? -eq 0
check "keys: nothing on stderr" test ! -s "$work/err.txt"
check "keys: hundreds of keys" test "$(wc -l <"$work/all.txt")" -gt 300
check "keys: a required number with its unit and range" \
  grep -qE '^simulation\.end_time_s +s +required +in \(0, 1e\+07\] +end of the run$' "$work/all.txt"
check "keys: a default and a choice" \
  grep -qE '^simulation\.integrator +- +rk4 +rk4, heun, ab2 +' "$work/all.txt"
check "keys: a list entry's key, its indices dropped" \
  grep -qE '^vehicle\.stages\[\]\.isp_s +s ' "$work/all.txt"
check "keys: a DAVE-ML vehicle's key" grep -qE '^vehicle\.aero_file ' "$work/all.txt"
check "keys: a kick stage's key" grep -qE '^guidance\.kick\.reserve_mps ' "$work/all.txt"

"$bin" keys guidance.target. >"$work/target.txt"
check "keys PREFIX: only that prefix" test -z "$(grep -v '^guidance\.target\.' "$work/target.txt")"
check "keys PREFIX: the target's inclination" \
  grep -qE '^guidance\.target\.inclination_deg +deg ' "$work/target.txt"

"$bin" keys --json earth. >"$work/earth.json"
check "keys --json: the fields of each key" /usr/bin/python3 - "$work/earth.json" <<'PY'
import json, sys
keys = {k["key"]: k for k in json.load(open(sys.argv[1]))}
assert all(k.startswith("earth.") for k in keys), keys
j2 = keys["earth.gravity"]
assert (j2["kind"], j2["default"], j2["allowed"]) == ("choice", "j2", "j2, point_mass"), j2
a = keys["earth.semi_major_axis_m"]
assert a["unit"] == "m" and a["meaning"], a
PY

refused "keys with an unknown prefix" \
  "rocket6 keys: no scenario key starts with 'guidanse\.' \(the closest: 'guidance\..*'\)$" \
  "$bin" keys guidanse.

echo "keys: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
