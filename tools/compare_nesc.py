#!/usr/bin/python3
"""rocket6 against NASA's NESC atmospheric check cases (NASA/TM-2015-218675), with figures.

    /usr/bin/python3 tools/compare_nesc.py CHECK [CHECK ...] | --all | --list
        [--rocket6 EXE] [--run-dir DIR] [--refdir DIR] [--out DIR] [--json FILE] [--no-plot]

CHECK is a check of scenarios/nesc/checks.json (e.g. nesc_01_dropped_sphere; --list shows them),
the table the ctest tests use: which scenario flies which case, the quantities compared and their
tolerances. For each check the tool flies the scenario (`rocket6 run SCENARIO --out
OUT/CHECK/run`; checks that share a scenario fly it once) or, with --run-dir (one check only),
reads an existing run directory; reads the case's reference CSVs (REFDIR/<case>/Atmos_NN_sim_KK.csv,
US customary units converted to rocket6's), interpolates each reference sim linearly onto
rocket6's output times, and prints per quantity:
  - max |ours - nearest|: at each time the smallest difference to a reference sim, largest over
    the flight, with its time and sim;
  - spread: the reference sims' own spread (max - min) at that time;
  - tolerance abs:rel and max outside: the distance beyond [min, max] of the sims widened by
    abs + rel * max(|min|, |max|), the rule and numbers of the tests (tests/nesc/nesc_check.cpp);
    a quantity passes when no sample is outside. Angles compare modulo 360 deg; yaw and roll are
    not compared near gimbal lock (|pitch| > 89.5 deg in ours or a reference).
Checks with thrust events compare our summary.json events with the instants where the
reference's specific force jumps. Each check draws OUT/CHECK.png: per quantity rocket6 and each
reference sim (the sims' spread shaded), and below it rocket6 - each sim with the allowed band
(the sims' spread around rocket6, widened by the tolerance: rocket6 passes where it covers 0).

Defaults: --rocket6 build/release/rocket6 of this tree (else `rocket6` on PATH), --refdir
../shared/reference/nesc/cases beside this tree, --out nesc_compare.
Exit status: 0 every check within its tolerances, 1 one outside (or its run failed), 2 bad
usage or unreadable input.
"""

import argparse
import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

TREE = Path(__file__).resolve().parent.parent
CHECKS_FILE = TREE / "scenarios" / "nesc" / "checks.json"

FT = 0.3048
# rocket6's column -> (unit, reference column, scale to ours, angle compared modulo 360, label).
# The reference column of dvbi_mps is the magnitude of eiVelocity_ft_s_X/_Y/_Z. The same map as
# tests/nesc/nesc_check.cpp's kQuantities.
QUANTITIES = {
    "alt_m": ("m", "altitudeMsl_ft", FT, False, "altitude"),
    "lat_deg": ("deg", "latitude_deg", 1.0, False, "latitude"),
    "lon_deg": ("deg", "longitude_deg", 1.0, True, "longitude"),
    "vn_mps": ("m/s", "feVelocity_ft_s_X", FT, False, "north velocity"),
    "ve_mps": ("m/s", "feVelocity_ft_s_Y", FT, False, "east velocity"),
    "vd_mps": ("m/s", "feVelocity_ft_s_Z", FT, False, "down velocity"),
    "psi_deg": ("deg", "eulerAngle_deg_Yaw", 1.0, True, "yaw"),
    "theta_deg": ("deg", "eulerAngle_deg_Pitch", 1.0, True, "pitch"),
    "phi_deg": ("deg", "eulerAngle_deg_Roll", 1.0, True, "roll"),
    "p_degps": ("deg/s", "bodyAngularRateWrtEi_deg_s_Roll", 1.0, False, "roll rate"),
    "q_degps": ("deg/s", "bodyAngularRateWrtEi_deg_s_Pitch", 1.0, False, "pitch rate"),
    "r_degps": ("deg/s", "bodyAngularRateWrtEi_deg_s_Yaw", 1.0, False, "yaw rate"),
    "rho_kgpm3": ("kg/m^3", "airDensity_slug_ft3", 515.378818, False, "air density"),
    "mach": ("-", "mach", 1.0, False, "Mach"),
    "qbar_pa": ("Pa", "dynamicPressure_lbf_ft2", 47.880258980, False, "dynamic pressure"),
    "dvbi_mps": ("m/s", "eiVelocity_ft_s", FT, False, "inertial speed"),
}
TIME_SLACK_S = 1e-6  # a time this close to a reference's span counts as inside
GIMBAL_LOCK_PITCH_DEG = 89.5
THRUST_JUMP_MPS2 = 10.0  # a change of specific force between intervals larger than this: an event


class InputError(Exception):
    """Bad usage or an unreadable file: exit status 2."""


def wrap180(angle_deg):
    """Angle (difference) reduced to [-180, 180] deg."""
    return np.remainder(np.asarray(angle_deg) + 180.0, 360.0) - 180.0


def load_checks(path):
    try:
        table = json.loads(Path(path).read_text())
        checks = {c["name"]: c for c in table["checks"]}
        defaults = table["default_tolerances"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise InputError(f"{path}: not a checks table ({e})") from e
    return checks, defaults


def tolerance_of(check, defaults, quantity):
    """(abs, rel) of a compared quantity: the check's own, else the default."""
    tol = check.get("tolerances", {}).get(quantity, defaults.get(quantity))
    if tol is None:
        raise InputError(f"{CHECKS_FILE}: check {check['name']}: no tolerance for {quantity}")
    return float(tol["abs"]), float(tol["rel"])


def read_csv(path):
    import pandas as pd  # late: --help and --list work without pandas

    try:
        return pd.read_csv(path, skipinitialspace=True)
    except (OSError, ValueError) as e:
        raise InputError(f"{path}: {e}") from e


def thrust_events(frame):
    """Instants where a reference sim's specific force jumps: the port of nesc_check's
    ThrustEvents (the change of inertial velocity less radial gravitation; an event between the
    intervals J-1 and J is placed by the time spent at the level before). None without the
    columns it needs."""
    names = [f"eiPosition_ft_{a}" for a in "XYZ"] + [f"eiVelocity_ft_s_{a}" for a in "XYZ"]
    if "time" not in frame or "localGravity_ft_s2" not in frame or any(
            n not in frame for n in names):
        return None
    t = frame["time"].to_numpy(float)
    r = frame[names[:3]].to_numpy(float)
    v = frame[names[3:]].to_numpy(float)
    g = frame["localGravity_ft_s2"].to_numpy(float)
    dt = np.diff(t)
    r_mid = 0.5 * (r[1:] + r[:-1])
    g_mid = 0.5 * (g[1:] + g[:-1])
    f = np.diff(v, axis=0) / dt[:, None] + g_mid[:, None] * r_mid / np.linalg.norm(
        r_mid, axis=1)[:, None]
    a = np.linalg.norm(f, axis=1) * FT
    events, j = [], 2
    while j + 1 < len(a):
        if abs(a[j] - a[j - 1]) > THRUST_JUMP_MPS2:
            before, after = a[j - 2], a[j + 1]
            frac = ((a[j - 1] - after) + (a[j] - after)) / (before - after)
            events.append(t[j - 1] + (t[j] - t[j - 1]) * frac)
            j += 3
        else:
            j += 1
    return events


def load_reference(path):
    """One reference sim in rocket6's units: name, time, {quantity: values}, thrust events."""
    frame = read_csv(path)
    if "time" not in frame:
        raise InputError(f"{path}: no column 'time'")
    values = {}
    for q, (_, column, scale, _, _) in QUANTITIES.items():
        if column in frame:
            values[q] = frame[column].to_numpy(float) * scale
        elif all(f"{column}_{a}" in frame for a in "XYZ"):
            xyz = frame[[f"{column}_{a}" for a in "XYZ"]].to_numpy(float)
            values[q] = np.linalg.norm(xyz, axis=1) * scale
    name = path.stem[path.stem.find("sim_"):] if "sim_" in path.stem else path.stem
    return {"name": name, "time": frame["time"].to_numpy(float), "values": values,
            "events": thrust_events(frame)}


def at_times(sim, quantity, t, is_angle):
    """A reference sim's quantity interpolated linearly to the times t (angles along the shorter
    arc); NaN outside its span or without the quantity."""
    if quantity not in sim["values"]:
        return np.full(len(t), np.nan)
    ts, v = sim["time"], sim["values"][quantity]
    if is_angle:
        v = v[0] + np.concatenate([[0.0], np.cumsum(wrap180(np.diff(v)))])
    out = np.interp(np.clip(t, ts[0], ts[-1]), ts, v)
    out[(t < ts[0] - TIME_SLACK_S) | (t > ts[-1] + TIME_SLACK_S)] = np.nan
    return out


def compare_quantity(q, t, ours, refs, tol, skip):
    """The envelope check of one quantity. refs: (sims, samples) interpolated to t; skip: samples
    left out (gimbal lock). Returns the result row and the arrays the figure draws."""
    unit, _, _, is_angle, _ = QUANTITIES[q]
    has = np.isfinite(refs)
    compared = has.any(axis=0) & ~skip
    if is_angle:  # every sim within 180 deg of the first one present, ours within 180 of mid
        anchor = refs[np.argmax(has, axis=0), np.arange(refs.shape[1])]
        refs = anchor + wrap180(refs - anchor)
    lo = np.min(np.where(has, refs, np.inf), axis=0)
    hi = np.max(np.where(has, refs, -np.inf), axis=0)
    mid = 0.5 * (lo + hi)  # NaN (inf - inf) where no sim is: those samples are not compared
    value = mid + wrap180(ours - mid) if is_angle else ours
    widening = tol[0] + tol[1] * np.maximum(np.abs(lo), np.abs(hi))
    outside = np.maximum(np.maximum(lo - widening - value, value - hi - widening), 0.0)
    outside[~np.isfinite(ours)] = np.inf
    diff = value - refs  # ours - each sim, (sims, samples)
    nearest = np.nanmin(np.where(has, np.abs(diff), np.inf), axis=0)
    row = {"unit": unit, "tol_abs": tol[0], "tol_rel": tol[1], "sims": int(has.any(axis=1).sum()),
           "samples": int(compared.sum()), "skipped": int((has.any(axis=0) & skip).sum()),
           "violations": int((outside[compared] > 0).sum()), "max_diff_to_nearest": None,
           "time_s": None, "nearest_sim_index": None, "spread": None, "max_outside": 0.0,
           "max_outside_time_s": None}
    if row["samples"]:
        i = np.flatnonzero(compared)[np.argmax(nearest[compared])]
        row.update(max_diff_to_nearest=float(nearest[i]), time_s=float(t[i]),
                   nearest_sim_index=int(np.nanargmin(np.where(has[:, i], np.abs(diff[:, i]),
                                                               np.inf))),
                   spread=float(hi[i] - lo[i]))
        k = np.flatnonzero(compared)[np.argmax(outside[compared])]
        row.update(max_outside=float(outside[k]), max_outside_time_s=float(t[k]))
    row["passed"] = row["samples"] > 0 and row["violations"] == 0
    band = (np.where(compared, value - hi - widening, np.nan),
            np.where(compared, value - lo + widening, np.nan))
    return row, {"refs": refs, "diff": diff, "lo": lo, "hi": hi, "value": value, "band": band}


def fly(rocket6, scenario, run_dir):
    """`rocket6 run SCENARIO --out RUN_DIR` (which replaces a run directory of its own and
    refuses anything else); its log beside it."""
    run_dir.parent.mkdir(parents=True, exist_ok=True)
    log = run_dir.parent / (run_dir.name + ".log")
    with open(log, "w") as out:
        status = subprocess.call([rocket6, "run", str(scenario), "--out", str(run_dir)],
                                 stdout=out, stderr=subprocess.STDOUT)
    if status != 0:
        tail = "".join(log.read_text().splitlines(keepends=True)[-10:])
        raise RuntimeError(f"rocket6 run {scenario} exited with status {status}; {log}:\n{tail}")


def compare_check(check, defaults, run_dir, refdir):
    """Everything about one check: its rows, events, failures and what the figure draws."""
    case_dir = Path(refdir) / check["case"]
    files = sorted(case_dir.glob("Atmos_*_sim_*.csv"))
    if not files:
        raise InputError(f"{case_dir}: no reference data Atmos_NN_sim_KK.csv (give --refdir)")
    sims = [load_reference(f) for f in files]
    ours = read_csv(run_dir / "trajectory.csv")
    if "time_s" not in ours:
        raise InputError(f"{run_dir / 'trajectory.csv'}: no column 'time_s'")
    t = ours["time_s"].to_numpy(float)
    ref_start = min(s["time"][0] for s in sims)
    ref_end = max(s["time"][-1] for s in sims)
    step = max(float(np.median(np.diff(s["time"]))) for s in sims)
    failures = []
    if t[0] > ref_start + step + TIME_SLACK_S or t[-1] < ref_end - step - TIME_SLACK_S:
        failures.append(f"our trajectory covers t = [{t[0]:.6g}, {t[-1]:.6g}] s but the "
                        f"references span [{ref_start:.6g}, {ref_end:.6g}] s")
    inside = (t >= ref_start - TIME_SLACK_S) & (t <= ref_end + TIME_SLACK_S)
    inside &= t <= check.get("until_s", math.inf) + TIME_SLACK_S
    t = t[inside]
    theta = [at_times(s, "theta_deg", t, True) for s in sims]
    if "theta_deg" in ours:
        theta.append(ours["theta_deg"].to_numpy(float)[inside])
    locked = np.any(np.abs(wrap180(np.array(theta))) > GIMBAL_LOCK_PITCH_DEG, axis=0)
    rows, drawn = {}, {}
    for q in check["quantities"]:
        if q not in QUANTITIES:
            raise InputError(f"{CHECKS_FILE}: check {check['name']}: unknown quantity {q}")
        if q not in ours:
            failures.append(f"{q}: {run_dir / 'trajectory.csv'} has no column '{q}'")
            continue
        refs = np.array([at_times(s, q, t, QUANTITIES[q][3]) for s in sims])
        skip = locked if q in ("psi_deg", "phi_deg") else np.zeros(len(t), bool)
        row, drawn[q] = compare_quantity(q, t, ours[q].to_numpy(float)[inside], refs,
                                         tolerance_of(check, defaults, q), skip)
        if row["nearest_sim_index"] is not None:
            row["nearest_sim"] = sims[row.pop("nearest_sim_index")]["name"]
        rows[q] = row
        if row["samples"] == 0:
            failures.append(f"{q}: nothing compared")
        elif row["violations"]:
            failures.append(f"{q}: {row['violations']} of {row['samples']} samples outside, by "
                            f"up to {row['max_outside']:.4g} {row['unit']} at "
                            f"t = {row['max_outside_time_s']:.6g} s")
    events = compare_events(check, run_dir, sims, failures)
    return {"check": check["name"], "case": check["case"], "scenario": check["scenario"],
            "run_dir": str(run_dir), "reference_sims": [s["name"] for s in sims],
            "passed": not failures, "failures": failures, "quantities": rows, "events": events,
            "_draw": {"t": t, "sims": sims, "drawn": drawn}}


def compare_events(check, run_dir, sims, failures):
    names = check.get("thrust_events", [])
    if not names:
        return []
    tol = float(check.get("event_tolerance_s", 0.1))
    try:
        ours = {e["name"]: e["time_s"]
                for e in json.loads((run_dir / "summary.json").read_text()).get("events", [])}
    except (OSError, ValueError) as e:
        raise InputError(f"{run_dir / 'summary.json'}: {e}") from e
    rows = []
    for sim in sims:
        theirs = sim["events"] or []
        for i, name in enumerate(names):
            row = {"name": name, "ours_s": ours.get(name),
                   "reference_s": float(theirs[i]) if i < len(theirs) else None,
                   "sim": sim["name"], "tolerance_s": tol}
            if row["ours_s"] is None or row["reference_s"] is None:
                failures.append(f"event {name}: not in ours or in {sim['name']}")
            elif abs(row["ours_s"] - row["reference_s"]) > tol:
                failures.append(f"event {name}: ours at {row['ours_s']:.4f} s, {sim['name']} at "
                                f"{row['reference_s']:.4f} s, more than {tol} s apart")
            rows.append(row)
    return rows


def fmt(x, spec=".4g"):
    return "-" if x is None else format(x, spec)


def print_result(r):
    print(f"\n{r['check']} ({r['case']}, {r['scenario']}): reference sims "
          f"{' '.join(r['reference_sims'])}")
    line = "{:<10} {:<7} {:>15} {:>18} {:>8} {:>7} {:>11} {:>11} {:>9} {:>6}"
    print(line.format("quantity", "unit", "tol abs:rel", "max |ours-nearest|", "at t s", "sim",
                      "sim spread", "max outside", "samples", ""))
    for q, row in r["quantities"].items():
        print(line.format(q, row["unit"], f"{row['tol_abs']:g}:{row['tol_rel']:g}",
                          fmt(row["max_diff_to_nearest"]), fmt(row["time_s"], ".2f"),
                          row.get("nearest_sim", "-"), fmt(row["spread"]),
                          fmt(row["max_outside"]), row["samples"],
                          "ok" if row["passed"] else "OUTSIDE"))
    for e in r["events"]:
        diff = None if None in (e["ours_s"], e["reference_s"]) else e["ours_s"] - e["reference_s"]
        print(f"event {e['name']:<16} ours {fmt(e['ours_s'], '.4f')} s, {e['sim']} "
              f"{fmt(e['reference_s'], '.4f')} s, diff {fmt(diff, '.4f')} s "
              f"(tolerance {e['tolerance_s']} s)")
    if r["passed"]:
        print(f"PASS: {r['check']}: every compared sample within its tolerance")
    else:
        print(f"FAIL: {r['check']}: " + "; ".join(r["failures"]))


def draw(r, path):
    """Per quantity: values (rocket6, each sim, the sims' spread) over rocket6 - each sim with
    the allowed band."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = r["_draw"]
    quantities = list(d["drawn"])
    cols = min(3, max(1, len(quantities)))
    rows = math.ceil(len(quantities) / cols)
    fig, axes = plt.subplots(2 * rows, cols, figsize=(5.2 * cols, 4.4 * rows), squeeze=False,
                             gridspec_kw={"height_ratios": [2, 1] * rows})
    t = d["t"]
    for n, q in enumerate(quantities):
        top, bottom = axes[2 * (n // cols), n % cols], axes[2 * (n // cols) + 1, n % cols]
        x, row = d["drawn"][q], r["quantities"][q]
        unit, label = QUANTITIES[q][0], QUANTITIES[q][4]
        if len(d["sims"]) > 1:
            top.fill_between(t, x["lo"], x["hi"], color="0.8", label="sims' spread")
        for k, sim in enumerate(d["sims"]):
            top.plot(t, x["refs"][k], lw=0.8, ls="--", label=sim["name"])
            bottom.plot(t, x["diff"][k], lw=0.8, ls="--")
        top.plot(t, x["value"], color="k", lw=1.2, label="rocket6")
        bottom.fill_between(t, x["band"][0], x["band"][1], color="tab:green", alpha=0.2,
                            label="allowed (covers 0: pass)")
        bottom.axhline(0.0, color="k", lw=0.6)
        top.set_title(f"{label} ({'ok' if row['passed'] else 'OUTSIDE'})", fontsize=9)
        top.set_ylabel(f"{q} [{unit}]", fontsize=8)
        bottom.set_ylabel(f"rocket6 - sim [{unit}]", fontsize=8)
        bottom.set_xlabel("time [s]", fontsize=8)
        for ax in (top, bottom):
            ax.tick_params(labelsize=7)
            ax.grid(alpha=0.3)
        if n == 0:
            top.legend(fontsize=6)
            bottom.legend(fontsize=6)
    for n in range(len(quantities), rows * cols):
        axes[2 * (n // cols), n % cols].axis("off")
        axes[2 * (n // cols) + 1, n % cols].axis("off")
    verdict = "PASS" if r["passed"] else "FAIL"
    fig.suptitle(f"{r['check']}: rocket6 against NESC {r['case']} ({verdict})")
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.3 / fig.get_figheight()))  # room for the title
    fig.savefig(path, dpi=80)
    plt.close(fig)


def parse_args(argv):
    p = argparse.ArgumentParser(
        description="rocket6 against the NESC check cases (scenarios/nesc/checks.json).")
    p.add_argument("checks", nargs="*", metavar="CHECK", help="check names (--list)")
    p.add_argument("--all", action="store_true", help="every check of the table")
    p.add_argument("--list", action="store_true", help="print the checks and exit")
    p.add_argument("--rocket6", help="the rocket6 executable")
    p.add_argument("--run-dir", type=Path, help="compare this run directory (one check), no run")
    p.add_argument("--refdir", type=Path,
                   default=TREE.parent / "shared" / "reference" / "nesc" / "cases",
                   help="reference cases directory (default ../shared/reference/nesc/cases)")
    p.add_argument("--out", type=Path, default=Path("nesc_compare"), help="runs and figures")
    p.add_argument("--json", type=Path, help="write the results as JSON")
    p.add_argument("--no-plot", action="store_true", help="no figures")
    return p.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    np.seterr(invalid="ignore")  # inf - inf where no reference sim covers a sample: not compared
    checks, defaults = load_checks(CHECKS_FILE)
    if args.list:
        for name, c in checks.items():
            print(f"{name:<34} {c['case']:<40} {c['scenario']}")
        return 0
    names = list(checks) if args.all else args.checks
    if not names:
        raise InputError("name a check (--list) or give --all")
    unknown = [n for n in names if n not in checks]
    if unknown:
        raise InputError(f"unknown check {', '.join(unknown)} (known: {', '.join(checks)})")
    if args.run_dir is not None and len(names) != 1:
        raise InputError("--run-dir compares one check: name exactly one")
    rocket6 = args.rocket6 or next((str(p) for p in [TREE / "build" / "release" / "rocket6"]
                                    if p.is_file()), None) or shutil.which("rocket6")
    results, flown = [], {}
    for name in names:
        check = checks[name]
        run_dir = args.run_dir
        if run_dir is None:
            scenario = CHECKS_FILE.parent / check["scenario"]
            run_dir = flown.get(scenario)
            if run_dir is None:
                if rocket6 is None:
                    raise InputError("no rocket6 executable found: give --rocket6")
                run_dir = args.out / name / "run"
                try:
                    fly(rocket6, scenario, run_dir)
                except RuntimeError as e:
                    print(f"FAIL: {name}: {e}")
                    results.append({"check": name, "passed": False, "failures": [str(e)]})
                    continue
                flown[scenario] = run_dir
        r = compare_check(check, defaults, run_dir, args.refdir)
        print_result(r)
        if not args.no_plot:
            args.out.mkdir(parents=True, exist_ok=True)
            r["figure"] = str(args.out / f"{name}.png")
            draw(r, r["figure"])
            print(f"figure: {r['figure']}")
        r.pop("_draw")
        results.append(r)
    passed = all(r["passed"] for r in results)
    print(f"\n{sum(r['passed'] for r in results)} of {len(results)} checks within tolerance")
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"passed": passed, "checks": results}, indent=1) + "\n")
    return 0 if passed else 1


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except InputError as e:
        print(f"compare_nesc: {e}", file=sys.stderr)
        sys.exit(2)
