#!/usr/bin/env bash
# The command line's conveniences (issue 33): an unknown command names the closest one;
# `mc --resume DIR` alone takes the campaign's scenario and options from its campaign.json
# (and refuses options that contradict it), `sweep --resume DIR` likewise from its sweep.json;
# `export DIR` writes both formats; `plot --out F`
# replaces a figure it drew itself but never the user's file; `--set` of a target's other form
# replaces the file's form with a note; a `--set` distribution without its mean is centred on
# the file's value. Each refusal checks the exit status, the one line and that the user's files
# are unchanged (promise_lib.sh).
# Usage: conveniences.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/check_lib.sh"
source "$(dirname "$0")/promise_lib.sh"
bin="$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")"  # the cases cd elsewhere
# The kick given: no ascent design before each load (a few seconds less per command).
fast=(--step 0.005 --integrator heun --quiet --set control.gravity_turn.kick_pitch_deg=62.2)
ideal="$src/scenarios/slv_insertion_ideal.yaml"
# A resume from a directory takes its --set from campaign.json: not through the sanitizer
# build's wrapper, which would add one (check_lib.sh).
resume_bin="${real_bin:-$bin}"

# --- an unknown command -----------------------------------------------------------------
refused "runn: did you mean run" "unknown command 'runn'; did you mean 'run'\?$" \
  "$bin" runn x.yaml
refused "expotr: did you mean export" "unknown command 'expotr'; did you mean 'export'\?$" \
  "$bin" expotr DIR
refused "xyzzy: the list of commands" "unknown command 'xyzzy'; the commands are run, .*, export" \
  "$bin" xyzzy
refused "mc without a scenario" "mc: a scenario is required \(or --resume DIR" "$bin" mc
refused "mc without --runs" "mc: --runs is required$" "$bin" mc "$ideal"

# --- mc --resume DIR --------------------------------------------------------------------
"$bin" mc "$src/scenarios/slv_insertion_mc.yaml" --runs 3 --seed 7 --traces 1 "${fast[@]}" \
  --out "$work/straight" 2>/dev/null
check "straight campaign: exit 0" test $? -eq 0
cp -r "$work/straight" "$user/camp"
sed -i '$d' "$user/camp/runs.csv"  # the last run not flown yet
for bad in "--runs 4:--runs 3, not --runs 4" "--seed 8:--seed 7, not --seed 8" \
  "--traces 5:--traces 1, not --traces 5" "--shard 0/3:no --shard, not --shard 0/3" \
  "--step 0.01:--set simulation.step_s=0.005 .*, not --set simulation.step_s=0.01"; do
  option="${bad%%:*}"
  # shellcheck disable=SC2086
  refused "mc --resume DIR $option (contradicts campaign.json)" \
    "$user/camp/campaign.json: the campaign was flown with ${bad#*:}: --resume continues it" \
    "$resume_bin" mc --resume "$user/camp" $option --quiet
done
refused "mc --resume DIR --out another" "$user/camp: is a campaign's directory and --out names another" \
  "$resume_bin" mc --resume "$user/camp" --out "$work/straight" --quiet
mkdir -p "$user/empty"
refused "mc --resume DIR without campaign.json" \
  "$user/empty/campaign.json: missing: rocket6 mc --resume $user/empty takes the campaign's" \
  "$bin" mc --resume "$user/empty"
# From another directory, only the directory given: the campaign ends as the straight one.
(cd "$work" && "$resume_bin" mc --resume "$user/camp" --quiet)
check "mc --resume DIR alone: exit 0" test $? -eq 0
check "mc --resume DIR alone: runs.csv as the straight campaign's" \
  cmp -s "$work/straight/runs.csv" "$user/camp/runs.csv"
sed -i '$d' "$user/camp/runs.csv"
# The same options again are allowed, and so is --resume --out DIR without a scenario.
"$resume_bin" mc --resume --out "$user/camp" --runs 3 --seed 7 --traces 1 --step 0.005 \
  --integrator heun --set control.gravity_turn.kick_pitch_deg=62.2 --threads 1 --quiet
check "mc --resume --out DIR with the campaign's own options: exit 0" test $? -eq 0
check "mc --resume --out DIR: runs.csv as the straight campaign's" \
  cmp -s "$work/straight/runs.csv" "$user/camp/runs.csv"
rm -rf "$user/camp" "$user/empty"

# --- sweep --resume DIR -----------------------------------------------------------------
: >"$work/no_plot.py"  # the figures are tested by python_api: a script that draws nothing
vary=(--vary vehicle.payload_mass_kg=0:100:3)
ROCKET6_SWEEP_PLOT_SCRIPT="$work/no_plot.py" "$bin" sweep "$ideal" "${fast[@]}" "${vary[@]}" \
  --out "$work/sw_straight"
check "straight sweep: exit 0" test $? -eq 0
cp -r "$work/sw_straight" "$user/sw"
sed -i '$d' "$user/sw/sweep.csv"  # the last point not flown yet
for bad in "--vary vehicle.payload_mass_kg=0:100:4:--vary vehicle.payload_mass_kg=0,50,100, not" \
  "--runs 2:--runs 0, not --runs 2" "--seed 8:--seed [0-9]*, not --seed 8" \
  "--max-payload:no --max-payload, not --max-payload --reserve 0 --precision 1" \
  "--step 0.01:--set simulation.step_s=0.005 .*, not --set simulation.step_s=0.01"; do
  option="${bad%%:[-n]*}"
  # shellcheck disable=SC2086
  refused "sweep --resume DIR $option (contradicts sweep.json)" \
    "$user/sw/sweep.json: the sweep was flown with ${bad#"$option":}" \
    "$resume_bin" sweep --resume "$user/sw" $option --quiet
done
refused "sweep --resume DIR --out another" \
  "$user/sw: is a sweep's directory and --out names another" \
  "$resume_bin" sweep --resume "$user/sw" --out "$work/sw_straight" --quiet
mkdir -p "$user/empty"
refused "sweep --resume DIR without sweep.json" \
  "$user/empty/sweep.json: missing: rocket6 sweep --resume $user/empty takes the sweep's" \
  "$bin" sweep --resume "$user/empty"
refused "sweep without a scenario" "sweep: a scenario is required \(or --resume DIR" "$bin" sweep
refused "sweep without --vary" "sweep: --vary is required$" "$bin" sweep "$ideal"
# From another directory, only the directory given: the sweep ends as the straight one.
(cd "$work" &&
  ROCKET6_SWEEP_PLOT_SCRIPT="$work/no_plot.py" "$resume_bin" sweep --resume "$user/sw" --quiet)
check "sweep --resume DIR alone: exit 0" test $? -eq 0
check "sweep --resume DIR alone: sweep.csv as the straight sweep's" \
  cmp -s "$work/sw_straight/sweep.csv" "$user/sw/sweep.csv"
sed -i '$d' "$user/sw/sweep.csv"
# The same options again are allowed (a range as its values), and --resume --out DIR.
ROCKET6_SWEEP_PLOT_SCRIPT="$work/no_plot.py" "$resume_bin" sweep --resume --out "$user/sw" \
  "${fast[@]}" --vary vehicle.payload_mass_kg=0,50,100 --threads 1
check "sweep --resume --out DIR with the sweep's own options: exit 0" test $? -eq 0
check "sweep --resume --out DIR: sweep.csv as the straight sweep's" \
  cmp -s "$work/sw_straight/sweep.csv" "$user/sw/sweep.csv"
rm -rf "$user/sw" "$user/empty"

# --- export DIR -------------------------------------------------------------------------
"$bin" run "$src/scenarios/nesc/atmos_06_sphere_drag.yaml" --step 0.005 --integrator heun \
  --quiet --out "$work/run"
check "the sphere flies: exit 0" test $? -eq 0
"$bin" export "$work/run" >"$work/export.txt"
check "export DIR: exit 0" test $? -eq 0
check "export DIR: both formats" test -s "$work/run/trajectory.kml" -a -s "$work/run/trajectory.czml"
check "export DIR: says so" test "$(grep -c '^rocket6: wrote ' "$work/export.txt")" -eq 2

# --- plot --out F: its own figure replaced, the user's kept -----------------------------
for ext in png svg pdf; do
  "$bin" plot "$work/run" --columns alt_m --out "$user/fig.$ext" >/dev/null &&
    "$bin" plot "$work/run" --columns mach --out "$user/fig.$ext" >/dev/null
  check "plot --out fig.$ext twice: its own figure replaced" test $? -eq 0 -a -s "$user/fig.$ext"
  echo "my $ext" >"$user/mine.$ext"
  refused "plot --out over the user's mine.$ext" \
    "$user/mine.$ext: exists: refusing to replace it with the figure \(pass --overwrite" \
    "$bin" plot "$work/run" --columns alt_m --out "$user/mine.$ext"
done
# A user's PNG that is no figure of rocket6's (matplotlib's own mark, not rocket6's).
/usr/bin/python3 -c "
import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt
plt.plot([0, 1]); plt.savefig('$user/theirs.png')"
refused "plot --out over a user's matplotlib PNG" "$user/theirs.png: exists: refusing" \
  "$bin" plot "$work/run" --columns alt_m --out "$user/theirs.png"
# In a folder rocket6 did not mark, a trajectory.png it drew is redrawn; a user's is not.
mkdir -p "$work/unmarked"
cp "$work/run/trajectory.csv" "$work/unmarked/"
"$bin" plot "$work/unmarked" >/dev/null && "$bin" plot "$work/unmarked" >/dev/null
check "plot of an unmarked folder twice: its own trajectory.png replaced" test $? -eq 0

# --- --set of a target's other form -----------------------------------------------------
"$bin" run "$ideal" "${fast[@]}" --out "$work/apsides" --set guidance.target.perigee_altitude_m=95000 \
  --set guidance.target.apogee_altitude_m=200000 2>"$work/err.txt"
check "--set apsides over the file's radius: flown (exit $?)" test -s "$work/apsides/summary.json"
check "--set apsides over the file's radius: the note" grep -qx "rocket6: note: --set \
guidance.target.perigee_altitude_m replaces the file's radius_m, inertial_speed_mps, \
flight_path_angle_deg" "$work/err.txt"
check "--set apsides: the effective target is the apsides alone" \
  test "$(sed -n '/^  target:/,/^  stages:/p' "$work/apsides/scenario_effective.yaml" |
    grep -c 'radius_m\|perigee_altitude_m: 95000\|apogee_altitude_m: 200000')" -eq 2
refused "--set radius_m and the apsides (both forms on the command line)" \
  "--set guidance.target.radius_m=6470000: guidance.target.radius_m: give either" \
  "$bin" run "$ideal" "${fast[@]}" --out "$work/both" --set guidance.target.radius_m=6470000 \
  --set guidance.target.perigee_altitude_m=95000 --set guidance.target.apogee_altitude_m=200000

# --- a --set distribution without its mean ----------------------------------------------
"$bin" mc "$ideal" --runs 2 "${fast[@]}" --out "$work/isp" \
  --set 'vehicle.stages[2].isp_vacuum_s={gauss: {sigma: 2}}' 2>/dev/null
check "--set {gauss: {sigma: 2}}: the campaign flies" test -s "$work/isp/runs.csv"
check "--set {gauss: {sigma: 2}}: its mean the file's 284 s" \
  test "$(grep 'isp_vacuum_s:' "$work/isp/scenario_effective.yaml" | sed -n 3p | tr -d ' ')" = \
  "isp_vacuum_s:284"
column="$(head -1 "$work/isp/runs.csv" | tr ',' '\n' | grep -nx 'vehicle.stages\[2\].isp_vacuum_s' | cut -d: -f1)"
check "--set {gauss: {sigma: 2}}: drawn about 284 s" \
  awk -F, -v c="${column:-0}" 'NR > 1 { if (c == 0 || $c < 270 || $c > 298) bad = 1; n++ }
    END { exit bad || n != 2 }' "$work/isp/runs.csv"

# --- the designed launch azimuth: on the console beside its plane and in summary.json ---------
# The sun-synchronous plane from Vandenberg (southbound): the azimuth the mission step designs
# is the one flown (scenario_effective.yaml's psi_deg), and both outputs give it.
"$bin" run "$ideal" --step 0.005 --integrator heun --set control.gravity_turn.kick_pitch_deg=62.2 \
  --set guidance.target.inclination_deg=97.5 --set guidance.target.direction=southbound \
  --out "$work/az" > "$work/az.txt" 2>&1
line="$(grep '^  launch azimuth ' "$work/az.txt")"
check "the console's launch azimuth line names the plane" \
  grep -q "for the 97.5 deg plane's southbound pass$" <<<"$line"
check "... and it is the one flown, as summary.json says" /usr/bin/python3 - "$work/az" "$line" <<'PY'
import json, re, sys
d, line = sys.argv[1], sys.argv[2]
az = json.load(open(f"{d}/summary.json"))["launch_azimuth_deg"]
psi = float(re.search(r"^  psi_deg: (\S+)$", open(f"{d}/scenario_effective.yaml").read(), re.M)[1])
shown = float(re.search(r"launch azimuth (\S+) deg", line)[1])
assert abs(az - psi) < 1e-9 and abs(shown - az) < 5e-5 and 180 < az % 360 < 270, (az, psi, shown)
PY

echo "conveniences: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
