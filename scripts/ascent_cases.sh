#!/usr/bin/env bash
# scripts/ascent_cases.sh BINARY OUTDIR [--quick] [--threads N]: flies issue 29's "Done when"
# cases with BINARY and prints their Markdown table (also OUTDIR/ascent_cases.md): one row per
# case with its status(es), insertion errors, fuel left and envelope peaks. docs/ascent.md
# defines each column and keeps the tables measured with it.
#
# Single runs fly the ideal scenario (1 ms RK4 unless the case says "fast": --step 0.005
# --integrator heun); campaigns fly at the fast setting with the scenario's own master seed
# (100 runs, 30 for the planes; --quick: 5 each, a smoke check). Everything goes into OUTDIR
# (one directory per case, commands.txt with every command line, ascent_plots.png when
# matplotlib is there); progress on stderr. Deterministic: the same binary gives the same table
# (campaign results do not depend on --threads).
set -uo pipefail
usage() { echo "usage: $0 BINARY OUTDIR [--quick] [--threads N]" >&2; exit 2; }
[ $# -ge 2 ] || usage
bin="$1"; out="$2"; shift 2
quick=0; threads=2
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --threads) [ $# -ge 2 ] || usage; threads="$2"; shift ;;
    *) usage ;;
  esac
  shift
done
[ -x "$bin" ] || { echo "$0: $bin is not an executable" >&2; exit 2; }
src="$(cd "$(dirname "$0")/.." && pwd)"
py=/usr/bin/python3
if [ "$quick" = 1 ]; then n_big=5; n_plane=5; else n_big=100; n_plane=30; fi
ideal="$src/scenarios/slv_insertion_ideal.yaml"
full="$src/scenarios/slv_insertion.yaml"
mcs="$src/scenarios/slv_insertion_mc.yaml"
fast=(--step 0.005 --integrator heun)
us76=(--set 'atmosphere={model: us76}')
sso=(--set guidance.target.inclination_deg=97.5 --set guidance.target.direction=southbound)
polar=(--set guidance.target.inclination_deg=90 --set guidance.target.direction=northbound)
# A campaign also records the body rates at every 5 ms step (the runs' flight is unchanged:
# recording only reads the state), reduced to each run's peak after t = 5 s, then removed.
rates=(--set 'record.columns=[p_degps, q_degps, r_degps]' --set simulation.record_period_s=0.005)

mkdir -p "$out" || exit 1
out="$(cd "$out" && pwd)"
manifest="$out/cases.tsv"
: > "$manifest"
: > "$out/commands.txt"
n_cases=0
# quoted NAME ARGS...: one line of commands.txt, the command as it can be pasted.
quoted() {
  local name="$1"; shift
  { printf '%s:' "$name"; printf ' %q' "$@"; printf '\n'; } >> "$out/commands.txt"
}

# run NAME LABEL ARGS...: one `rocket6 run` into OUTDIR/NAME.
run() {
  local name="$1" label="$2"; shift 2
  n_cases=$((n_cases + 1))
  echo "ascent_cases: [$n_cases] $label" >&2
  rm -rf "$out/$name"
  quoted "$name" "$bin" run "$@" --out "$out/$name" --quiet
  "$bin" run "$@" --out "$out/$name" --quiet > "$out/$name.log" 2>&1
  printf '%s\t%s\t%s\t%s\t%s\n' "$name" run "$label" "$?" "" >> "$manifest"
}
# campaign NAME LABEL RUNS TARGET_INCLINATION ARGS...: one `rocket6 mc` into OUTDIR/NAME.
campaign() {
  local name="$1" label="$2" runs="$3" incl="$4"; shift 4
  n_cases=$((n_cases + 1))
  echo "ascent_cases: [$n_cases] $label ($runs runs)" >&2
  rm -rf "$out/$name"
  quoted "$name" "$bin" mc "$@" --runs "$runs" --threads "$threads" --traces "$runs" "${rates[@]}" \
    --out "$out/$name" --quiet
  "$bin" mc "$@" --runs "$runs" --threads "$threads" --traces "$runs" "${rates[@]}" \
    --out "$out/$name" --quiet > "$out/$name.log" 2>&1
  local rc=$?
  # Each run's peak body rate after lift-off clearance (t >= 5 s), then the traces go.
  if [ -d "$out/$name/traces" ]; then
    "$py" - "$out/$name/traces" "$out/$name/body_rate_after_5s.csv" <<'PY'
import csv, glob, math, os, re, sys
rows = []
for f in glob.glob(os.path.join(sys.argv[1], "run_*.csv")):
    k = int(re.search(r"run_(\d+)\.csv$", f).group(1))
    peak, at = 0.0, float("nan")
    with open(f) as fh:
        for r in csv.DictReader(fh):
            t = float(r["time_s"])
            if t < 5.0:
                continue
            w = math.sqrt(sum(float(r[c]) ** 2 for c in ("p_degps", "q_degps", "r_degps")))
            if w > peak:
                peak, at = w, t
    rows.append((k, peak, at))
with open(sys.argv[2], "w") as fh:
    fh.write("run,max_body_rate_after_5s_degps,time_s\n")
    for k, w, t in sorted(rows):
        fh.write(f"{k},{w!r},{t!r}\n")
PY
    rm -rf "$out/$name/traces"
  fi
  printf '%s\t%s\t%s\t%s\t%s\n' "$name" mc "$label" "$rc" "$incl" >> "$manifest"
}

run ideal_1ms "ideal, 1 ms RK4" "$ideal"
run ideal_fast "ideal, fast" "$ideal" "${fast[@]}"
campaign full_mc "slv_insertion.yaml, fast" "$n_big" "" "$full" "${fast[@]}"
campaign mc_mc "slv_insertion_mc.yaml, fast" "$n_big" "" "$mcs" "${fast[@]}"
for az in -60 -83 -120 175 0; do
  run "az_${az}" "ideal, azimuth $az deg" "$ideal" --set "initial.launch_azimuth_deg=$az"
done
run site_28n "ideal, 28.5 N 80.6 W, azimuth 90 deg" "$ideal" --set initial.lat_deg=28.5 \
  --set initial.lon_deg=-80.6 --set initial.launch_azimuth_deg=90
run plane_sso_run "plane 97.5 S, us76 + deck wind, deck's errors (seed 1234)" "$full" \
  "${us76[@]}" "${sso[@]}"
campaign plane_sso_mc "plane 97.5 S, us76 + deck wind, fast" "$n_plane" 97.5 "$full" \
  "${fast[@]}" "${us76[@]}" "${sso[@]}"
run plane_polar_run "plane 90 N, us76 + deck wind, deck's errors (seed 1234)" "$full" \
  "${us76[@]}" "${polar[@]}"
campaign plane_polar_mc "plane 90 N, us76 + deck wind, fast" "$n_plane" 90 "$full" \
  "${fast[@]}" "${us76[@]}" "${polar[@]}"
for m in 0 200; do
  run "payload_${m}" "ideal, payload $m kg" "$ideal" --set "vehicle.payload_mass_kg=$m"
done
for k in 0.97 1.03; do
  run "thrust1_${k}" "ideal, stage-1 thrust scale $k" "$ideal" \
    --set "vehicle.stages[0].thrust_scale=$k"
done

# The plot's campaign runs: the first 5 runs of slv_insertion.yaml (the same runs as the
# campaign's first 5: a run is a function of scenario, seed and index), every column.
echo "ascent_cases: the plot's 5 traced runs of slv_insertion.yaml, fast" >&2
rm -rf "$out/plot_traces"
quoted plot_traces "$bin" mc "$full" "${fast[@]}" --runs 5 --traces 5 --threads "$threads" \
  --out "$out/plot_traces" --quiet
"$bin" mc "$full" "${fast[@]}" --runs 5 --traces 5 --threads "$threads" --out "$out/plot_traces" \
  --quiet > "$out/plot_traces.log" 2>&1
if "$py" -c "import matplotlib" 2> /dev/null; then
  "$py" "$src/tools/ascent_plots.py" "$out/ideal_1ms" "$out/plot_traces" \
    --out "$out/ascent_plots.png" >&2 || echo "ascent_cases: the plot failed" >&2
fi

"$py" - "$manifest" "$out" "$bin" "$quick" > "$out/ascent_cases.md" <<'PY'
import csv, json, math, os, sys
manifest, out, binary, quick = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4] == "1"

def f(x, d):
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{d}f}"

def peak_rate_after(run_dir, summary):
    """Peak |w_BI| after t = 5 s: the summary's peak (every step) when it came later, else the
    trajectory's rows (every record period)."""
    m = ((summary.get("envelope") or {}).get("max") or {}).get("body_rate_degps")
    if m and m.get("time_s", 0.0) >= 5.0:
        return m["value"], m["time_s"]
    best, at = float("nan"), float("nan")
    with open(os.path.join(run_dir, "trajectory.csv")) as fh:
        for r in csv.DictReader(fh):
            t = float(r["time_s"])
            if t >= 5.0:
                w = math.sqrt(sum(float(r[c]) ** 2 for c in ("p_degps", "q_degps", "r_degps")))
                if not w <= best:
                    best, at = w, t
    return best, at

def num(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return float("nan")

def stats(xs):
    xs = [x for x in xs if not math.isnan(x)]
    if not xs:
        return None
    n = len(xs)
    mean = sum(xs) / n
    sig = math.sqrt(sum((x - mean) ** 2 for x in xs) / (n - 1)) if n > 1 else float("nan")
    return mean, sig, max(abs(x) for x in xs)

def ms(xs, d):
    s = stats(xs)
    return "-" if s is None else f"{s[0]:.{d}f} ± {s[1]:.{d}f}, max {s[2]:.{d}f}"

rows, notes = [], []
for name, kind, label, rc, incl in csv.reader(open(manifest), delimiter="\t"):
    d = os.path.join(out, name)
    rc = int(rc)
    if kind == "run":
        sp = os.path.join(d, "summary.json")
        if not os.path.exists(sp):
            rows.append([label, f"error (exit {rc})"] + ["-"] * 9)
            continue
        s = json.load(open(sp))
        ins = s.get("insertion") or {}
        env = (s.get("envelope") or {}).get("max") or {}
        lim = (s.get("envelope") or {}).get("limits") or {}
        plane = ins.get("plane") or {}
        w, wt = peak_rate_after(d, s)
        qa = env.get("qbar_alpha_kpa_deg", {})
        ah = env.get("alpha_total_high_qbar_deg", {})
        fuel = ins.get("fuel_remaining_kg")
        status = s["status"]
        if lim.get("alpha_limit_min_qbar_pa") not in (None, 1000.0):
            notes.append(f"{label}: the alpha peak is over q-bar >= {lim['alpha_limit_min_qbar_pa']} Pa")
        rows.append([label, status,
                     f(ins.get("radius_error_m"), 3), f(ins.get("speed_error_mps"), 4),
                     f(ins.get("flight_path_angle_error_deg"), 5),
                     f(plane.get("inclination_error_deg"), 5), f(fuel, 1),
                     f"{f(qa.get('value'), 0)} ({f(qa.get('time_s'), 1)} s)",
                     f"{f(ah.get('value'), 2)} ({f(ah.get('time_s'), 1)} s)",
                     f"{f(w, 2)} ({f(wt, 1)} s)", str(len(s.get("warnings") or []))])
        if s.get("reason"):
            notes.append(f"{label}: {s['reason']}")
        for wn in s.get("warnings") or []:
            notes.append(f"{label}: warning: {wn}")
        sf = s.get("shortfall")
        if sf:
            notes.append(f"{label}: shortfall at {f(sf.get('time_s'), 2)} s: radius "
                         f"{f(sf.get('radius_m'), 1)} m, speed {f(sf.get('inertial_speed_mps'), 2)} m/s, "
                         f"angle {f(sf.get('flight_path_angle_deg'), 4)} deg")
    else:
        rp = os.path.join(d, "runs.csv")
        if not os.path.exists(rp):
            rows.append([label, f"error (exit {rc})"] + ["-"] * 9)
            continue
        rs = list(csv.DictReader(open(rp)))
        counts = {}
        for r in rs:
            counts[r["status"]] = counts.get(r["status"], 0) + 1
        status = ", ".join(f"{k} {v}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1]))
        br = {}
        bp = os.path.join(d, "body_rate_after_5s.csv")
        if os.path.exists(bp):
            br = {int(r["run"]): float(r["max_body_rate_after_5s_degps"]) for r in csv.DictReader(open(bp))}
        di = [float(incl) - num(r["inclination_deg"]) for r in rs] if incl else []
        fuel = [num(r["fuel_left_kg"]) for r in rs]
        fuel = [x for x in fuel if not math.isnan(x)]
        def mx(col):
            xs = [num(r[col]) for r in rs]
            xs = [x for x in xs if not math.isnan(x)]
            return max(xs) if xs else float("nan")
        rows.append([f"{label}, {len(rs)} runs", status,
                     ms([num(r["radius_error_m"]) for r in rs], 2),
                     ms([num(r["speed_error_mps"]) for r in rs], 3),
                     ms([num(r["flight_path_angle_error_deg"]) for r in rs], 4),
                     ms(di, 4) if incl else "-",
                     f"{f(sum(fuel) / len(fuel), 1)} (min {f(min(fuel), 1)})" if fuel else "-",
                     f"max {f(mx('max_qbar_alpha_kpa_deg'), 0)}",
                     f"max {f(mx('max_alpha_total_high_qbar_deg'), 2)}",
                     f"max {f(max(br.values()), 2)}" if br else "-", "-"])
        bad = [r for r in rs if r["status"] != "completed"]
        for r in bad[:5]:
            notes.append(f"{label}: run {r['run']} {r['status']}: {r['reason'] or r['envelope_exceeded']}")
        if len(bad) > 5:
            notes.append(f"{label}: ... and {len(bad) - 5} more runs not completed")

head = ["case", "status", "dr m", "dv m/s", "dgamma deg", "di deg", "fuel left kg",
        "peak q-bar alpha kPa deg", "peak alpha, q-bar >= 1 kPa, deg", "peak body rate, t >= 5 s, deg/s",
        "warnings"]
print(f"Binary: `{binary}`{' (--quick)' if quick else ''}. Errors desired minus achieved; "
      "campaigns: mean ± sigma, max |x| over the runs with a cut-off.\n")
print("| " + " | ".join(head) + " |")
print("|" + "---|" * len(head))
for r in rows:
    print("| " + " | ".join(r) + " |")
if notes:
    print("\nNotes:\n")
    for n in notes:
        print(f"- {n}")
PY
cat "$out/ascent_cases.md"
echo "ascent_cases: $n_cases cases; table in $out/ascent_cases.md" >&2
