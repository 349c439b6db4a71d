#!/usr/bin/env bash
# Keys whose meaning is checked (issue 28): a heading given twice modulo a turn is one heading,
# a number without a stated bound is not refused by a hidden one. The refusals of keys that
# cannot apply or contradict another (compatibility switches, percent spreads, deck timing and
# MONTE) are bad-input cases 290-297.
# Usage: promise_keys.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/check_lib.sh"
source "$(dirname "$0")/promise_lib.sh"
sphere="$src/scenarios/nesc/atmos_06_sphere_drag.yaml"
rocket="$src/scenarios/nesc/atmos_17_two_stage_rocket.yaml"

# psi_deg -83 and launch_azimuth_deg 277 (both by --set, so they are compared) are one heading:
# accepted, and the flight is the one psi_deg 277 flies, byte for byte.
"$bin" run "$sphere" --quiet "${sanitized_fast[@]}" --out "$work/both" --set initial.psi_deg=-83 \
  --set initial.launch_azimuth_deg=277 2>"$work/err.txt"
status=$?
check "psi -83 beside azimuth 277: exit 0 (got $status)" test "$status" -eq 0
promise_row "psi_deg -83 beside launch_azimuth_deg 277" "$status" "$(head -1 "$work/err.txt")"
"$bin" run "$sphere" --quiet "${sanitized_fast[@]}" --out "$work/one" --set initial.psi_deg=277
check "psi -83 beside azimuth 277 flies psi 277" cmp -s "$work/both/trajectory.csv" \
  "$work/one/trajectory.csv"
# A heading that differs is still refused.
refused "psi -83 beside azimuth 270" "--set initial.launch_azimuth_deg=270: .*270 deg contradicts initial.psi_deg = -83 deg" \
  "$bin" run "$sphere" --quiet --out "$work/diff" --set initial.psi_deg=-83 \
  --set initial.launch_azimuth_deg=270

# A reference area of 1e307 m^2 has no stated upper bound: it is flown, and the flight fails
# honestly (exit 3, the state's first non-finite values named), instead of a refusal that
# states a bound of 0 ("expected > 0") the value meets.
"$bin" run "$rocket" --quiet --out "$work/area" --step 0.005 --integrator heun \
  --set vehicle.reference_area_m2=1e307 2>"$work/err.txt"
status=$?
check "reference area 1e307: flown, fails honestly (exit 3, got $status)" test "$status" -eq 3
check "reference area 1e307: says the state became non-finite" \
  grep -q "^rocket6: run failed: state became non-finite" "$work/err.txt"
promise_row "--set vehicle.reference_area_m2=1e307" "$status" "$(head -1 "$work/err.txt")"

echo "promise_keys: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
