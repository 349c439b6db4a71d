#!/usr/bin/env bash
# How a run ends, end to end: the flight envelope's limits (each made to be exceeded alone),
# unreachable targets, a stage dropped while burning, and the exit statuses of run and mc
# (README "Exit status"). Usage: outcomes.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/check_lib.sh"
json() {  # json FILE PYTHON-EXPRESSION-OF-j: prints its value
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print($2)" "$1"
}

ideal="$src/scenarios/slv_insertion_ideal.yaml"
# Every envelope limit out of reach: what the shipped ascent does apart from the envelope.
relax=(--set envelope.alpha_limit_deg=180 --set envelope.qbar_alpha_limit_kpa_deg=1e6
  --set envelope.body_rate_limit_degps=1e5 --set envelope.load_limit_g=100
  --set envelope.table_range_min_qbar_pa=1e9)

"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/relaxed" --quiet "${relax[@]}" 2> "$work/relaxed.err"
check "ideal run inside a relaxed envelope exits 0" test $? -eq 0
check "... status completed" test "$(json "$work/relaxed/summary.json" 'j["status"]')" = completed
check "... nothing exceeded" test "$(json "$work/relaxed/summary.json" 'len(j["envelope"]["exceeded"])')" = 0
check "... no stderr" test ! -s "$work/relaxed.err"

# Each limit alone: the relaxed envelope with that one limit tightened (or at its default).
one_limit() {  # one_limit NAME --set KEY=VALUE
  local name="$1"
  shift
  "$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/$name" --quiet "${relax[@]}" "$@" 2> "$work/$name.err"
  local code=$?
  check "$name exceeded: exit 5" test $code -eq 5
  check "$name exceeded: status" test "$(json "$work/$name/summary.json" 'j["status"]')" = envelope_exceeded
  check "$name exceeded: listed" test "$(json "$work/$name/summary.json" '";".join(x["limit"] for x in j["envelope"]["exceeded"])')" = "$name"
  check "$name exceeded: one console line" grep -q "^rocket6: envelope_exceeded: left the flight envelope: $name " "$work/$name.err"
  check "$name exceeded: worst above the limit" test "$(json "$work/$name/summary.json" 'int(j["envelope"]["exceeded"][0]["worst"] > j["envelope"]["exceeded"][0]["limit_value"])')" = 1
}
# The shipped ideal ascent (its designed gravity turn, docs/ascent.md) peaks at 16.5 deg while
# q-bar >= 1 kPa, 164 kPa deg, 0.28 g and 9.7 deg/s, and stays inside the aero tables' 30 deg;
# a kick to 67 deg lofts it, and guidance's dive after the bound's release goes beyond them
# (38 deg at 91.7 s, q-bar above 100 Pa; from 69 deg it no longer reaches the target). The design's
# limits are its own: tightening the envelope changes what is reported, not the ascent.
one_limit alpha_total --set envelope.alpha_limit_deg=15
one_limit qbar_alpha --set envelope.qbar_alpha_limit_kpa_deg=100
one_limit normal_load_factor --set envelope.load_limit_g=0.1
one_limit body_rate --set envelope.body_rate_limit_degps=5
one_limit aero_table_alpha_range --set envelope.table_range_min_qbar_pa=100 \
  --set control.gravity_turn.kick_pitch_deg=67
# The lateral load factor of the ideal ascent peaks at 0.030 g, its normal one at 0.29 g.
"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/lateral" --quiet "${relax[@]}" --set envelope.load_limit_g=0.005 \
  2> /dev/null
check "lateral load factor listed" grep -q '"lateral_load_factor"' "$work/lateral/summary.json"
# The shipped ideal ascent at the default limits: inside (it was at 39.9 deg alpha at 65.4 s
# before deviation 34).
"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/default" --quiet 2> /dev/null
check "ideal run at the default limits exits 0" test $? -eq 0
check "... peak alpha at q-bar >= 1 kPa below 20 deg" test "$(json "$work/default/summary.json" 'int(j["envelope"]["max"]["alpha_total_high_qbar_deg"]["value"] < 20)')" = 1

# Unreachable targets: no cut-off; the shortfall at the last stage's burn-out; exit 4.
unreachable() {  # unreachable NAME KEY=VALUE SHORTFALL-KEY
  local name="$1"
  "$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/$name" --quiet --set "$2" 2> "$work/$name.err"
  local code=$?
  check "$name: exit 4" test $code -eq 4
  check "$name: status" test "$(json "$work/$name/summary.json" 'j["status"]')" = target_not_reached
  check "$name: insertion null" test "$(json "$work/$name/summary.json" 'j["insertion"]')" = None
  check "$name: shortfall at burn-out of stage 3" test "$(json "$work/$name/summary.json" 'int(j["shortfall"]["time_s"] > 100)')" = 1
  check "$name: $3 still missing" test "$(json "$work/$name/summary.json" "int(abs(j['shortfall']['$3']) > 0)")" = 1
  check "$name: one console line" grep -q '^rocket6: target_not_reached: no boost engine cut-off: at the last stage' "$work/$name.err"
}
unreachable speed_8000 guidance.target.inertial_speed_mps=8000 inertial_speed_mps
# Without --quiet the console's headline is the run's outcome, not "completed" (issue 33).
"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/loud" --set guidance.target.inertial_speed_mps=8000 > "$work/loud.out" 2> /dev/null
check "headline names the outcome" grep -q '^rocket6: .* — target_not_reached: no boost engine cut-off' "$work/loud.out"
check "... and the envelope line each limit" grep -q 'while q-bar >= 1000 Pa (limit 20 deg)' "$work/loud.out"
unreachable fpa_30 guidance.target.flight_path_angle_deg=30 flight_path_angle_deg
# At 8000 m/s the vehicle stays inside the envelope all the same.
check "speed 8000: envelope not exceeded" test "$(json "$work/speed_8000/summary.json" 'len(j["envelope"]["exceeded"])')" = 0
# A cut-off outside the guidance tolerance is no insertion either: the ideal ascent's (0.0017
# m/s from the speed at the fast setting, 0.0059 at 1 ms) against a tolerance of 0.5 mm/s;
# within the default one it is.
"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/speed_tol" --quiet \
  --set guidance.tolerance.speed_mps=0.0005 2> "$work/speed_tol.err"
check "speed 0.5 mm/s tolerance: exit 4" test $? -eq 4
check "... status" test "$(json "$work/speed_tol/summary.json" 'j["status"]')" = target_not_reached
check "... the cut-off's errors kept" test "$(json "$work/speed_tol/summary.json" 'int(abs(j["insertion"]["speed_error_mps"]) > 0.0005)')" = 1
check "... one console line" grep -q '^rocket6: target_not_reached: cut-off at t = .* outside the guidance tolerance' "$work/speed_tol.err"
"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/tol" --quiet --set guidance.tolerance.speed_mps=1 2> /dev/null
check "... within a wider tolerance: exit 0" test $? -eq 0
check "speed 8000: > 900 m/s missing" test "$(json "$work/speed_8000/summary.json" 'int(j["shortfall"]["inertial_speed_mps"] > 900)')" = 1

# Impossible targets are refused before flight (exit 2, one line naming the key).
"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/below" --quiet --set guidance.target.radius_m=6000000 2> "$work/below.err"
check "radius below the surface: exit 2" test $? -eq 2
check "... one line naming the key" test "$(wc -l < "$work/below.err")" -eq 1
check "... names guidance.target.radius_m" grep -q "guidance.target.radius_m: 6000000 m is below the Earth's surface" "$work/below.err"
check "... nothing written" test ! -e "$work/below"
"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/fpa95" --quiet --set guidance.target.flight_path_angle_deg=95 2> "$work/fpa95.err"
check "fpa 95 deg: exit 2" test $? -eq 2
check "... names the key" grep -q "guidance.target.flight_path_angle_deg: value 95 out of range" "$work/fpa95.err"

# Stage 2 separated on a timer, 49.5 s after its ignition, 2.14 s before its curve ends: 0.09 s
# of full flow and its 2.04 s tail-off at half flow are left, 189.1 x (0.09 + 1.02) = 210 kg.
"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/drop" --quiet "${relax[@]}" \
  --set 'sequence[3].when={after_previous_s: 49}' 2> "$work/drop.err"
check "stage dropped burning: run ends (exit 0 or 4)" test $? -le 4
check "... event in summary.json" test "$(json "$work/drop/summary.json" '[(e["name"], e.get("sequence")) for e in j["events"] if "fuel_left_kg" in e]')" = "[('stage2_separation', 'stage2_jettison')]"
check "... with the fuel left (about 210 kg)" test "$(json "$work/drop/summary.json" 'int(200 < [e["fuel_left_kg"] for e in j["events"] if "fuel_left_kg" in e][0] < 220)')" = 1
check "... warning on stderr" grep -q '^rocket6: warning: stage 2 dropped at t = .* while its motor still burned' "$work/drop.err"
check "... warning in summary.json" test "$(json "$work/drop/summary.json" 'len(j["warnings"])')" = 1
"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/nodrop" --quiet "${relax[@]}" 2> /dev/null
check "nominal fuel flow: no such event" test "$(json "$work/nodrop/summary.json" 'len(j["warnings"])')" = 0

# Monte Carlo: every status counted, exit 6 when a run did not complete, 0 when all did.
"$bin" mc "$ideal" "${sanitized_fast[@]}" --runs 2 --out "$work/mc_bad" --quiet --no-plots --set guidance.target.inertial_speed_mps=8000 \
  2> "$work/mc_bad.err"
check "mc with runs not completed: exit 6" test $? -eq 6
check "... by_status counts them" test "$(json "$work/mc_bad/statistics.json" 'j["by_status"]["target_not_reached"]')" = 2
check "... runs.csv status names" test "$(cut -d, -f3 "$work/mc_bad/runs.csv" | tail -n +2 | sort -u)" = target_not_reached
check "... none outside the envelope" test "$(json "$work/mc_bad/statistics.json" 'j["envelope_exceeded"]["runs"]')" = 0
check "... one console line" grep -q '^rocket6 mc: 2 of 2 runs did not complete' "$work/mc_bad.err"
"$bin" mc "$ideal" "${sanitized_fast[@]}" --runs 2 --out "$work/mc_good" --quiet --no-plots "${relax[@]}" 2> /dev/null
check "mc with every run completed: exit 0" test $? -eq 0
check "... runs.csv has the envelope columns" grep -q ',max_alpha_total_deg,.*,alpha_outside_tables_s' "$work/mc_good/runs.csv"
check "... nothing outside the envelope" test "$(json "$work/mc_good/statistics.json" 'j["envelope_exceeded"]["runs"]')" = 0

echo "outcomes: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
