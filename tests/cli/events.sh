#!/usr/bin/env bash
# One event per happening (issue 33, docs/outputs.md "Events: one per happening"): the ideal
# insertion's events have no two within 1 ms (no burn-out beside the sequence entry it fired,
# no cut-off beside the insertion), a separation for each dropped stage, every sequence entry
# once (an event's name or its `sequence`), and the console, summary.json, the KML and CZML
# exports and the figures' event lines show the same list. A converted CADAC deck, whose
# entries drop stages by lighting the next one, has its separations too.
# Usage: events.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/check_lib.sh"
py=/usr/bin/python3
shared="${ROCKET6_SHARED_DIR:-$src/../shared}"

ideal="$src/scenarios/slv_insertion_ideal.yaml"
"$bin" run "$ideal" "${sanitized_fast[@]}" --out "$work/ideal" >"$work/console.txt" 2>"$work/err.txt"
check "ideal run exits 0" test $? -eq 0
"$bin" export "$work/ideal" --kml --czml >/dev/null
check "export exits 0" test $? -eq 0

# The checks, on one run directory: its console, summary.json, exports and figure labels.
# check_run DIR CONSOLE SCENARIO_ENTRIES STAGES_DROPPED
check_run() {
  "$py" - "$1" "$2" "$3" "$4" "$src/tools" <<'PY'
import json, re, sys
import xml.etree.ElementTree as ET
run, console, entries, dropped, tools = sys.argv[1:6]
entries = [e for e in entries.split(",") if e]
events = json.load(open(f"{run}/summary.json"))["events"]
bad = []
# No two events within 1 ms: each is a happening of its own.
for a, b in zip(events, events[1:]):
    if b["time_s"] - a["time_s"] < 1e-3:
        bad.append(f"{a['name']} at {a['time_s']} and {b['name']} at {b['time_s']} within 1 ms")
# No burn-out or cut-off twice: once by its own name, once by the entry it fired.
names = [e["name"] for e in events]
for n in names:
    if names.count(n) > 1:
        bad.append(f"{n} recorded {names.count(n)} times")
# Every sequence entry once: its own event, or the `sequence` of the happening it stands for.
shown = [e["name"] for e in events] + [e["sequence"] for e in events if "sequence" in e]
for entry in entries:
    if shown.count(entry) != 1:
        bad.append(f"sequence entry {entry} shown {shown.count(entry)} times")
# A separation for each dropped stage, after the stage's burn-out when it burned out.
for k in range(1, int(dropped) + 1):
    sep = [e for e in events if e["name"] == f"stage{k}_separation"]
    if len(sep) != 1:
        bad.append(f"stage {k}: {len(sep)} separation events")
        continue
    burnout = [e for e in events if e["name"] == f"burnout_stage{k}"]
    if burnout and not burnout[0]["time_s"] < sep[0]["time_s"]:
        bad.append(f"stage {k} separates at {sep[0]['time_s']}, before its burn-out")
# The console: one line per event, the same names, times and sequence entries.
lines = [l for l in open(console) if l.startswith("  event ")]
parsed = [re.match(r"  event (\S+) +t = +(\S+) s(?:  sequence (\S+))?$", l.rstrip("\n")) for l in lines]
if None in parsed or len(parsed) != len(events):
    bad.append(f"console event lines {lines} are not the {len(events)} events")
else:
    for m, e in zip(parsed, events):
        if (m[1], float(m[2]), m[3]) != (e["name"], round(e["time_s"], 4), e.get("sequence")):
            bad.append(f"console {m.group(0)!r} against {e}")
# The exports: a placemark and a CZML point per event (start and end time are no place),
# named as the event, the sequence entry in the description.
placed = [e for e in events if e["name"] not in ("start", "end_time")]
ns = {"k": "http://www.opengis.net/kml/2.2"}
marks = ET.parse(f"{run}/trajectory.kml").getroot().findall(".//k:Placemark", ns)[1:]
kml = [(m.find("k:name", ns).text, m.find("k:description", ns).text) for m in marks]
czml = [(p["name"], p["description"]) for p in json.load(open(f"{run}/trajectory.czml"))
        if p.get("id", "").startswith("event_")]
for what, got in (("KML", kml), ("CZML", czml)):
    if [n for n, _ in got] != [e["name"] for e in placed]:
        bad.append(f"{what} events {[n for n, _ in got]}")
    for (n, d), e in zip(got, placed):
        if ("sequence entry " in d) != ("sequence" in e) or e.get("sequence", "") not in d:
            bad.append(f"{what} description {d!r} of {e}")
# The figures: one line per event, labelled with its sequence entry.
sys.path.insert(0, tools)
import rocket6_plot
_, lines = rocket6_plot.read_events(run)
labels = " / ".join(n for n, _ in lines).split(" / ")
if labels != [rocket6_plot.event_label(e) for e in sorted(placed, key=lambda e: e["time_s"])]:
    bad.append(f"figure labels {labels}")
for b in bad:
    print("  " + b)
print(f"  {len(events)} events: " + ", ".join(
    e["name"] + (f" ({e['sequence']})" if "sequence" in e else "") for e in events))
sys.exit(1 if bad else 0)
PY
}

entries="stage1_burnout,stage1_jettison,stage2_ignition,stage2_burnout,stage2_jettison,stage3_ignition,insertion"
check_run "$work/ideal" "$work/console.txt" "$entries" 2
check "ideal insertion: one event per happening, a separation per dropped stage, all outputs agree" test $? -eq 0
check "... the burn-out named with its entry" test "$("$py" -c '
import json, sys
e = {e["name"]: e.get("sequence") for e in json.load(open(sys.argv[1]))["events"]}
print(e.get("burnout_stage1"), e.get("stage1_separation"), e.get("thrust_decayed"), e.get("beco"))
' "$work/ideal/summary.json")" = "stage1_burnout stage1_jettison insertion None"
check "... the trajectory is the one flown without the change (its digest)" test \
  "$(sha256sum <"$work/ideal/trajectory.csv" | cut -d' ' -f1)" = \
  "$(grep '^scenarios/slv_insertion_ideal.yaml/trajectory.csv ' "$src/tests/identity/digests.txt" | cut -d' ' -f2)" \
  -o "${ROCKET6_SANITIZED:-0}" = 1

# A converted deck: its ignitions drop the spent stages (no separate_stage entry).
deck="$shared/reference/rocket6g/input_insertion_ideal.asc"
if [ -f "$deck" ]; then
  "$bin" run "$deck" "${sanitized_fast[@]}" --out "$work/deck" >"$work/deck_console.txt" 2>/dev/null
  status=$?
  check "deck run ends (exit 0 or an outcome)" test "$status" -eq 0 -o "$status" -ge 3
  "$bin" export "$work/deck" --kml --czml >/dev/null
  deck_entries="$("$py" -c '
import sys, yaml
print(",".join(e["name"] for e in yaml.safe_load(open(sys.argv[1]))["sequence"]))
' "$work/deck/scenario_effective.yaml")"
  check_run "$work/deck" "$work/deck_console.txt" "$deck_entries" 2
  check "converted deck: one event per happening, its two separations, all outputs agree" test $? -eq 0
else
  echo "skip: the converted deck ($deck not found)"
fi

echo "events: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
