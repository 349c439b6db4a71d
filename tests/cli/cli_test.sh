#!/usr/bin/env bash
# End-to-end checks of the rocket6 command line: outputs, --set, bad input and exit codes.
# Usage: cli_test.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/check_lib.sh"

scenario="$src/scenarios/nesc/atmos_06_sphere_drag.yaml"

# A good run writes the three files, the contract columns, and a completed summary.
"$bin" run "$scenario" --out "$work/good" --quiet
check "good run exits 0" test $? -eq 0
check "trajectory.csv written" test -s "$work/good/trajectory.csv"
check "summary.json written" test -s "$work/good/summary.json"
check "scenario_effective.yaml written" test -s "$work/good/scenario_effective.yaml"
header="$(head -n 1 "$work/good/trajectory.csv")"
for col in time_s lat_deg lon_deg alt_m vn_mps ve_mps vd_mps psi_deg theta_deg phi_deg \
           p_degps q_degps r_degps rho_kgpm3 mach qbar_pa; do
  check "column $col present" grep -qE "(^|,)$col(,|$)" <<<"$header"
done
check "summary says completed" grep -q '"status": "completed"' "$work/good/summary.json"
check "301 samples at 0.1 s over 30 s" test "$(($(wc -l <"$work/good/trajectory.csv") - 1))" -eq 301
check "no staging directory left" test -z "$(ls -d "$work"/good.partial-* 2>/dev/null)"

# The effective configuration runs again to the same trajectory.
"$bin" run "$work/good/scenario_effective.yaml" --out "$work/again" --quiet
check "effective configuration reruns" cmp -s "$work/good/trajectory.csv" "$work/again/trajectory.csv"

# --set changes the run and shows in the effective configuration.
"$bin" run "$scenario" --out "$work/set" --quiet --set simulation.end_time_s=2 --set vehicle.aero.cd=0.2
check "--set run exits 0" test $? -eq 0
check "--set end time honoured" test "$(($(wc -l <"$work/set/trajectory.csv") - 1))" -eq 21
check "--set shows in effective yaml" grep -q "cd: 0.20000000000000001\|cd: 0.2" "$work/set/scenario_effective.yaml"

# Bad input: exit 2, one message with file:line:column, nothing written.
bad="$work/bad.yaml"
sed 's/^  mass_kg:/  mas_kg:/' "$scenario" >"$bad"
msg="$("$bin" run "$bad" --out "$work/bad_out" 2>&1)"
code=$?
check "misspelled key exits 2" test $code -eq 2
check "message names file:line:column and the suggestion" \
  grep -qE "bad.yaml:[0-9]+:3: vehicle.mas_kg: unknown key 'mas_kg' \(did you mean 'mass_kg'\?\)" <<<"$msg"
check "message is one line" test "$(wc -l <<<"$msg")" -eq 1
check "no output directory for bad input" test ! -e "$work/bad_out"
check "no staging directory for bad input" test -z "$(ls -d "$work"/bad_out.* 2>/dev/null)"

msg="$("$bin" run "$scenario" --out "$work/bad_set" --set simulation.step_s=abc 2>&1)"
check "bad --set exits 2" test $? -eq 2
check "bad --set is named" grep -q "^rocket6: error: --set simulation.step_s=abc: simulation.step_s: expected a number" <<<"$msg"
check "no output for bad --set" test ! -e "$work/bad_set"

"$bin" run "$work/does_not_exist.yaml" --out "$work/nofile" 2>/dev/null
check "missing scenario exits 2" test $? -eq 2
"$bin" run "$work" --out "$work/dir" 2>/dev/null
check "directory as scenario exits 2" test $? -eq 2

# An existing result is replaced whole.
"$bin" run "$scenario" --out "$work/good" --quiet --set simulation.end_time_s=1
check "rerun replaces the old result" test "$(($(wc -l <"$work/good/trajectory.csv") - 1))" -eq 11

# plot draws the traces of a run directory; a directory without a run is refused.
"$bin" plot "$work/good" >/dev/null
check "plot exits 0" test $? -eq 0
check "plot writes trajectory.png" test -s "$work/good/trajectory.png"
"$bin" plot "$work/nothing_here" 2>/dev/null
check "plot of a missing run exits 2" test $? -eq 2

# Help explains the options.
check "--help lists run" grep -q "run" <<<"$("$bin" --help)"
runhelp="$("$bin" run --help)"
for opt in --out --set --quiet; do check "run --help mentions $opt" grep -q -- "$opt" <<<"$runhelp"; done
"$bin" 2>/dev/null
check "no subcommand is a usage error" test $? -eq 2

# --step sets the integration step and the control period together; an explicit --set wins.
"$bin" run "$scenario" --out "$work/step" --quiet --step 0.005 --set simulation.end_time_s=2
check "--step run exits 0" test $? -eq 0
check "--step shows as the step" grep -qE '^  step_s: 0\.0050*1?$' "$work/step/scenario_effective.yaml"
check "--step shows as the control period" \
  grep -qE '^  period_s: 0\.0050*1?$' "$work/step/scenario_effective.yaml"
"$bin" run "$scenario" --out "$work/step2" --quiet --step 0.005 --set simulation.step_s=0.0025 \
  --set simulation.end_time_s=2
check "--set after --step wins" grep -qE '^  step_s: 0\.00250*1?$' "$work/step2/scenario_effective.yaml"
"$bin" run "$scenario" --out "$work/step3" --quiet --step 0 2>/dev/null
check "--step 0 is a usage error" test $? -eq 2

echo "$passes passed, $failures failed"
test $failures -eq 0
