#!/usr/bin/env bash
# The promise (issue 28) for the commands that write single outputs or a run's directory:
# rocket6 plot, export, import-cadac, convert-aero-deck, and run's own output (inputs under
# --overwrite, directories older than markers, the current directory, the file size limit,
# a FIFO for a marker, the size warning). Each case checks the exit status, the one-line
# message and that the user's tree ($user, every file hashed) is unchanged.
# Usage: promise_outputs.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/check_lib.sh"
source "$(dirname "$0")/promise_lib.sh"
shared="${ROCKET6_SHARED_DIR:-$src/../shared}"
fast=(--step 0.005 --integrator heun --quiet)
sphere="$(realpath "$src/scenarios/nesc/atmos_06_sphere_drag.yaml")"
py=/usr/bin/python3
bin="$(realpath "$bin")"  # the cases that cd elsewhere run it too

# A run of rocket6's own (marked), and the user's copies of its files in folders rocket6 did
# not write.
"$bin" run "$sphere" "${fast[@]}" --out "$work/run"
check "the sphere flies: exit 0" test $? -eq 0
mkdir -p "$user/unmarked" "$user/pl3"
cp "$work/run/trajectory.csv" "$work/run/summary.json" "$user/unmarked/"
rm "$user/unmarked/summary.json"  # a folder of the user's with a trajectory: no run directory
echo "my figure" >"$user/unmarked/trajectory.png"
echo "my columns" >"$user/unmarked/columns.png"
echo "my fig" >"$user/pl3/fig.png"

# --- plot --------------------------------------------------------------------------------
refused "plot DIR over a user's trajectory.png" \
  "$user/unmarked/trajectory.png: exists: refusing to replace it with the figure \(pass --overwrite" \
  "$bin" plot "$user/unmarked"
refused "plot DIR --columns over a user's columns.png" \
  "$user/unmarked/columns.png: exists: refusing to replace it" \
  "$bin" plot "$user/unmarked" --columns alt_m
refused "plot --out pl3/fig: matplotlib's pl3/fig.png kept" "$user/pl3/fig.png: exists" \
  "$bin" plot "$work/run" --columns alt_m --out "$user/pl3/fig"
refused "plot --out the run's trajectory.csv --overwrite" \
  "$work/run/trajectory.csv: is the input $work/run/trajectory.csv" \
  "$bin" plot "$work/run" --columns alt_m --out "$work/run/trajectory.csv" --overwrite
refused "plot --out nodir/x.png" "$work/nodir/x.png: the directory .*nodir does not exist" \
  "$bin" plot "$work/run" --columns alt_m --out "$work/nodir/x.png"
refused "plot --out x.v2 (no format)" "$work/x.v2: '.v2' is no figure format" \
  "$bin" plot "$work/run" --columns alt_m --out "$work/x.v2"
mkdir -p "$work/camp"
printf 'run,status\n0,completed\n' >"$work/camp/runs.csv"
refused "plot of a runs.csv without error columns" \
  "$work/camp/runs.csv: no column radius_error_m" "$bin" plot "$work/camp"
# usecols alone would drop a row's extra field or fill a missing one with NaN: refused.
mkdir -p "$user/short"
printf 'time_s,alt_m\n0,1\n1\n2,3\n' >"$user/short/trajectory.csv"
refused "plot --columns of a row with a field missing" \
  "$user/short/trajectory.csv:3: expected 2 fields, got 1" \
  "$bin" plot "$user/short" --columns alt_m --out "$work/short.png"
printf 'time_s,alt_m\n0,1\n1,2,3\n' >"$user/short/trajectory.csv"
refused "plot of a row with a field too many" \
  "$user/short/trajectory.csv:3: expected 2 fields, got 3" "$bin" plot "$user/short"
mkdir -p "$work/fifo_plot" && mkfifo "$work/fifo_plot/trajectory.csv"
refused "plot of a FIFO trajectory.csv (no hang)" \
  "$work/fifo_plot/trajectory.csv: is not a regular file" timeout 20 "$bin" plot "$work/fifo_plot"
# What plot may do: redraw its own figures in a marked run, write a new file, or replace the
# user's with --overwrite.
"$bin" plot "$work/run" >/dev/null && "$bin" plot "$work/run" >/dev/null
check "plot of its own run, twice: exit 0" test $? -eq 0 -a -s "$work/run/trajectory.png"
"$bin" plot "$work/run" --columns alt_m --out "$work/fig" >/dev/null
check "plot --out fig writes fig.png" test $? -eq 0 -a -s "$work/fig.png"
cp -r "$user/unmarked" "$work/unmarked2"
"$bin" plot "$work/unmarked2" --overwrite >/dev/null
check "plot --overwrite replaces the figure" test $? -eq 0 -a "$(head -c 4 "$work/unmarked2/trajectory.png" | tail -c 3)" = PNG
check "no temporary figure left" test -z "$(ls -A "$work/unmarked2" | grep tmp-)"

# plot --columns reads only the columns it draws: an 80 MB trajectory stays far below the
# 939 MB the whole file as text took (measured with /usr/bin/time -v before the change).
if [ "${ROCKET6_SANITIZED:-0}" != 1 ] && [ -x /usr/bin/time ]; then
  mkdir -p "$work/big"
  cp "$work/run/.rocket6" "$work/run/summary.json" "$work/big/"
  "$py" - "$work/run/trajectory.csv" "$work/big/trajectory.csv" <<'PY'
import sys
lines = open(sys.argv[1]).read().splitlines()
with open(sys.argv[2], "w") as f:
    f.write(lines[0] + "\n")
    size, i, rows = 0, 0, lines[1:]
    while size < 80e6:
        r = rows[i % len(rows)].split(",")
        r[0] = repr(i * 0.01)
        line = ",".join(r) + "\n"
        f.write(line)
        size += len(line)
        i += 1
PY
  /usr/bin/time -v "$bin" plot "$work/big" --columns alt_m >/dev/null 2>"$work/time.txt"
  check "plot --columns of 80 MB: exit 0" test $? -eq 0
  peak_kib=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$work/time.txt")
  check "plot --columns of 80 MB peaks below 300 MB (got ${peak_kib} KiB)" test "$peak_kib" -lt 300000
  # export streams rocket6's own trajectory: no 64 MiB CSV cap.
  "$bin" export "$work/big" --kml >/dev/null 2>"$work/err.txt"
  check "export of an 80 MB trajectory.csv: exit 0" test $? -eq 0 -a -s "$work/big/trajectory.kml"
  rm -rf "$work/big"
fi

# --- export ------------------------------------------------------------------------------
mkdir -p "$user/only"
cp "$work/run/trajectory.csv" "$user/only/"
refused "export of a folder holding only trajectory.csv" \
  "$user/only: not a run directory of 'rocket6 run' \(it has no marker .rocket6" \
  "$bin" export "$user/only" --kml
check "... the reason names no --out" test -z "$(grep -- "--out" "$work/err.txt")"
cp -r "$work/run" "$work/ev"
"$py" - "$work/ev/summary.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
j["events"].append({"name": "bad\x01name <&>", "time_s": 1.0})
json.dump(j, open(sys.argv[1], "w"))
PY
"$bin" export "$work/ev" --kml >/dev/null
check "export with a control character in an event: exit 0" test $? -eq 0
"$py" -c "import sys, xml.dom.minidom as m; m.parse(sys.argv[1])" "$work/ev/trajectory.kml"
check "... the KML is well-formed XML" test $? -eq 0
check "... the name escaped" grep -qF '<name>bad\x01name &lt;&amp;&gt;</name>' "$work/ev/trajectory.kml"
"$bin" run "$sphere" "${fast[@]}" --out "$work/epoch" --set initial.epoch_utc=2024-02-29T23:59:50Z
"$bin" export "$work/epoch" --czml >/dev/null
check "CZML of a run with an epoch: exit 0" test $? -eq 0
check "... its clock starts at initial.epoch_utc" \
  grep -q '"interval": "2024-02-29T23:59:50.000Z/2024-03-01T00:00' "$work/epoch/trajectory.czml"
check "... its position's epoch too" grep -q '"epoch": "2024-02-29T23:59:50.000Z"' \
  "$work/epoch/trajectory.czml"
"$bin" export "$work/run" --czml >/dev/null
check "CZML without an epoch starts at J2000" grep -q '"epoch": "2000-01-01T12:00:00Z"' \
  "$work/run/trajectory.czml"
cp -r "$work/run" "$work/fifo_summary"
rm "$work/fifo_summary/summary.json" && mkfifo "$work/fifo_summary/summary.json"
refused "export with summary.json a FIFO (no hang)" "$work/fifo_summary/summary.json: is a FIFO" \
  timeout 20 "$bin" export "$work/fifo_summary" --kml

# --- import-cadac and the converters -------------------------------------------------------
ref="$shared/reference/rocket6g"
if [ -f "$ref/input_insertion_ideal.asc" ]; then
  mkdir -p "$user/deck"
  cp "$ref/input_insertion_ideal.asc" "$ref/aero_deck_SLV.asc" "$ref/weather_deck_Wallops.asc" \
    "$user/deck/"
  echo "my notes" >"$user/deck/notes.yaml"
  echo "my scenario" >"$user/deck/my_scenario.yaml"
  refused "import-cadac --out the user's notes.yaml" "$user/deck/notes.yaml: exists: refusing" \
    "$bin" import-cadac "$user/deck/input_insertion_ideal.asc" --out "$user/deck/notes.yaml"
  refused "convert-aero-deck --out the user's my_scenario.yaml" \
    "$user/deck/my_scenario.yaml: exists: refusing" \
    "$bin" convert-aero-deck "$user/deck/aero_deck_SLV.asc" --out "$user/deck/my_scenario.yaml"
  refused "convert-weather-deck --out a missing directory" "$work/nodir/w.yaml: the directory" \
    "$bin" convert-weather-deck "$user/deck/weather_deck_Wallops.asc" --out "$work/nodir/w.yaml"
  "$bin" import-cadac "$user/deck/input_insertion_ideal.asc" --out "$work/imp.yaml" >/dev/null &&
    "$bin" import-cadac "$user/deck/input_insertion_ideal.asc" --out "$work/imp.yaml" \
      --overwrite >/dev/null
  check "import-cadac --overwrite replaces its own file: exit 0" test $? -eq 0 -a -s "$work/imp.yaml"
  # A deck of two vehicles writes two_1.yaml and two_2.yaml: both checked before either.
  b="$ref/input_ballistic.asc"
  { sed -n 1,38p "$b"; echo "VEHICLES 2"; sed -n 40,241p "$b"
    sed -n 40,241p "$b" | sed 's/HYPER6 SLV/HYPER6 SLV2/'; sed -n 242,243p "$b"; } \
    >"$user/deck/two.asc"
  echo "my first" >"$user/deck/two_1.yaml"
  unchanged_by "import-cadac of two vehicles over a user's two_1.yaml" \
    "$bin" import-cadac "$user/deck/two.asc" --out "$user/deck/two.yaml"
  check "... exit 2 (got $status)" test "$status" -eq 2
  check "... names two_1.yaml" grep -q "^rocket6: error: $user/deck/two_1.yaml: exists" \
    "$work/err.txt"
  check "... and writes no two_2.yaml" test ! -e "$user/deck/two_2.yaml"
fi

# --- run's output --------------------------------------------------------------------------
cp -r "$work/run" "$user/rundir"
refused "run DIR/scenario_effective.yaml --out DIR --overwrite" \
  "$user/rundir: holds the input $user/rundir/scenario_effective.yaml, which the run would write over" \
  "$bin" run "$user/rundir/scenario_effective.yaml" --out "$user/rundir" --overwrite "${fast[@]}"
# A run directory older than markers (summary.json and trajectory.csv, no .rocket6) with the
# user's trajectory.kml and columns.png, names rocket6 wrote only since markers exist.
mkdir -p "$user/legacy"
cp "$work/run/trajectory.csv" "$work/run/summary.json" "$user/legacy/"
echo "<kml/>" >"$user/legacy/trajectory.kml"
echo "my columns" >"$user/legacy/columns.png"
refused "run --out a pre-marker run directory with the user's KML" \
  "$user/legacy: holds files rocket6 did not write \(columns.png, trajectory.kml\)" \
  "$bin" run "$sphere" "${fast[@]}" --out "$user/legacy"
refused "... with --overwrite" "$user/legacy: holds columns.png, trajectory.kml" \
  "$bin" run "$sphere" "${fast[@]}" --out "$user/legacy" --overwrite
mkdir -p "$work/legacy_own"
cp "$work/run/trajectory.csv" "$work/run/summary.json" "$work/run/scenario_effective.yaml" \
  "$work/legacy_own/"
"$bin" run "$sphere" "${fast[@]}" --out "$work/legacy_own"
check "a pre-marker run directory of its own names only is replaced" \
  test $? -eq 0 -a -f "$work/legacy_own/.rocket6"
# The current directory cannot be replaced whole: refused before the flight.
mkdir -p "$user/empty"
refused "run --out . in an empty directory" \
  "\.: is the current directory \(or holds it\)" \
  bash -c 'cd "$1" && shift && exec "$@"' _ "$user/empty" "$bin" run "$sphere" "${fast[@]}" --out .
# The file size limit: a message, a nonzero status and no staging directory left.
mkdir -p "$work/fsz"
(cd "$work/fsz" && ulimit -f 400 &&
  exec "$bin" run "$sphere" "${fast[@]}" --out df2 --set simulation.record_period_s=0.005) \
  2>"$work/err.txt"
status=$?
check "ulimit -f 400: exit 2, not killed by SIGXFSZ (got $status)" test "$status" -eq 2
check "... one line naming the limit" grep -q "^rocket6: error: .*File too large (the file size limit, ulimit -f, was reached; nothing was kept)$" "$work/err.txt"
check "... one line only" test "$(wc -l <"$work/err.txt")" -eq 1
check "... no staging directory left" test -z "$(ls -A "$work/fsz")"
# A FIFO in the marker's place is refused without blocking.
mkdir -p "$user/fifo_marker"
cp "$work/run/trajectory.csv" "$work/run/summary.json" "$user/fifo_marker/"
mkfifo "$user/fifo_marker/.rocket6"
refused "run --out a directory whose marker is a FIFO (no hang)" \
  "$user/fifo_marker/.rocket6: is a FIFO" \
  timeout 20 "$bin" run "$sphere" "${fast[@]}" --out "$user/fifo_marker"
# A run that would write ~100 GB says so before it flies.
timeout 60 "$bin" run "$sphere" "${fast[@]}" --out "$work/long" \
  --set simulation.end_time_s=10000000 2>"$work/err.txt"
check "a 10^7 s run: warned of ~109 GB" \
  grep -q "^rocket6: warning: trajectory.csv may grow to about 109 GB (100000001 rows of" \
  "$work/err.txt"
"$bin" run "$sphere" "${fast[@]}" --out "$work/short" 2>"$work/err.txt"
check "a short run: no size warning" test ! -s "$work/err.txt"

echo "promise_outputs: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
