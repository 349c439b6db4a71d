#!/usr/bin/python3
"""Trajectory traces of one rocket6 run: rocket6 plot RUN_DIR writes RUN_DIR/trajectory.png.

Run with Debian's /usr/bin/python3 (it sees python3-matplotlib). Reads RUN_DIR/trajectory.csv
and, when present, the event times of RUN_DIR/summary.json (drawn as dotted lines).

A campaign directory of 'rocket6 mc' (it holds runs.csv) gets instead, as the paper's Fig. 10,
DIR/insertion_errors.png: speed error against radius ("range") error of the runs that reached an
insertion (completed or envelope_exceeded, the runs statistics.json summarizes) with
the 50 % error ellipse of statistics.json, and the histogram of flight path angle error; and
DIR/traces.png: altitude and inertial speed against time of the runs kept in DIR/traces/.
A sweep directory of 'rocket6 sweep' (it holds sweep.csv) gets its figures of
rocket6_sweep_plot.py.
"""
import csv
import glob
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# (title, [(column, label)], y unit)
PANELS = [
    ("Altitude", [("alt_m", "altitude")], "km", 1e-3),
    ("Speed", [("dvbi_mps", "inertial"), ("dvbe_mps", "wrt Earth")], "m/s", 1.0),
    ("Flight path angle", [("fpa_deg", "wrt Earth"), ("fpa_inertial_deg", "inertial")], "deg", 1.0),
    ("Mach", [("mach", "Mach")], "-", 1.0),
    ("Dynamic pressure", [("qbar_pa", "q")], "kPa", 1e-3),
    ("Incidence", [("alpha_deg", "alpha"), ("beta_deg", "beta"), ("alpha_total_deg", "total")],
     "deg", 1.0),
    ("Nozzle (TVC)", [("eta_deg", "pitch"), ("zeta_deg", "yaw")], "deg", 1.0),
    ("RCS thrusters", [("rcs_roll", "roll"), ("rcs_pitch", "pitch"), ("rcs_yaw", "yaw")], "-", 1.0),
    ("Mass", [("mass_kg", "mass")], "t", 1e-3),
    ("Thrust", [("thrust_n", "thrust")], "kN", 1e-3),
    ("Load factor", [("load_factor_g", "normal"), ("lateral_g", "lateral")], "g", 1.0),
    ("Attitude", [("theta_deg", "pitch"), ("psi_deg", "yaw"), ("phi_deg", "roll")], "deg", 1.0),
]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ValueError(f"{path}: no data rows")
    header = rows[0]
    cols = {name: [] for name in header}
    for line_no, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}:{line_no}: expected {len(header)} fields, got {len(row)}")
        for name, value in zip(header, row):
            cols[name].append(float(value))
    return cols


def read_runs(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def ellipse_outline(e, n=200):
    """Points of the error ellipse from its centre, covariance and scale k (statistics.json)."""
    (a, b), (_, d) = e["covariance"]
    k = e["scale_sqrt_chi2_2"]
    # Eigen-decomposition of the symmetric 2x2 covariance [[a, b], [b, d]].
    mean = 0.5 * (a + d)
    rad = math.hypot(0.5 * (a - d), b)
    l1, l2 = mean + rad, max(mean - rad, 0.0)
    theta = 0.5 * math.atan2(2.0 * b, a - d)
    c, s = math.cos(theta), math.sin(theta)
    xs, ys = [], []
    for i in range(n + 1):
        t = 2.0 * math.pi * i / n
        u, v = k * math.sqrt(l1) * math.cos(t), k * math.sqrt(l2) * math.sin(t)
        xs.append(e["centre"][0] + c * u - s * v)
        ys.append(e["centre"][1] + s * u + c * v)
    return xs, ys


def plot_campaign(run_dir):
    rows = read_runs(os.path.join(run_dir, "runs.csv"))
    stats_path = os.path.join(run_dir, "statistics.json")
    stats = {}
    if os.path.isfile(stats_path):
        with open(stats_path) as f:
            stats = json.load(f)
    name = os.path.basename(os.path.normpath(run_dir))
    campaign_path = os.path.join(run_dir, "campaign.json")
    if os.path.isfile(campaign_path):
        with open(campaign_path) as f:
            name = json.load(f).get("scenario_name", name)
    # The runs statistics.json's insertion statistics are over (insertion_statistics_over).
    inserted = stats.get("insertion_statistics_over", ["completed", "envelope_exceeded"])
    done = [r for r in rows if r["status"] in inserted]
    failed = len(rows) - len(done)
    if not done:
        print(f"rocket6 plot: {run_dir}: no run with an insertion to plot", file=sys.stderr)
        return 2
    dr = [float(r["radius_error_m"]) for r in done]
    dv = [float(r["speed_error_mps"]) for r in done]
    dg = [float(r["flight_path_angle_error_deg"]) for r in done]
    metrics = stats.get("metrics", {})

    def label(key, unit):
        m = metrics.get(key, {})
        if m.get("mean") is None or m.get("sigma") is None:
            return ""
        return f"{m['mean']:.4g} ± {m['sigma']:.4g} {unit}"

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5))
    ax1.scatter(dr, dv, s=12, color="C0", label=f"{len(done)} runs")
    e = stats.get("error_ellipse_50")
    if e:
        xs, ys = ellipse_outline(e)
        ax1.plot(xs, ys, color="C3", linewidth=1.5,
                 label=f"50 % ellipse ({e['points_inside']} of {e['points']} inside)")
        ax1.plot([e["centre"][0]], [e["centre"][1]], "+", color="C3", markersize=10)
    ax1.set_xlabel("range (radius) error (m)")
    ax1.set_ylabel("speed error (m/s)")
    ax1.set_title(f"range {label('radius_error_m', 'm')}\nspeed {label('speed_error_mps', 'm/s')}",
                  fontsize=10)
    ax1.grid(True, linewidth=0.3)
    ax1.legend(fontsize=8, loc="best")
    ax2.hist(dg, bins=max(5, min(30, len(dg) // 4)), color="C0", edgecolor="white")
    ax2.set_xlabel("flight path angle error (deg)")
    ax2.set_ylabel("runs")
    ax2.set_title(f"flight path angle {label('flight_path_angle_error_deg', 'deg')}", fontsize=10)
    ax2.grid(True, linewidth=0.3)
    failed_text = f", {failed} without an insertion" if failed else ""
    fig.suptitle(f"{name}: insertion errors at BECO, {len(rows)} runs{failed_text}", fontsize=12)
    fig.tight_layout()
    out = os.path.join(run_dir, "insertion_errors.png")
    fig.savefig(out, dpi=110)
    print(out)

    traces = glob.glob(os.path.join(run_dir, "traces", "run_*.csv"))
    traces.sort(key=lambda p: int(re.search(r"run_(\d+)\.csv$", p).group(1)))
    if traces:
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.5), sharex=True)
        for path in traces:
            try:
                cols = read_csv(path)
            except ValueError as err:
                print(f"rocket6 plot: {err}", file=sys.stderr)
                continue
            run = re.search(r"run_(\d+)\.csv$", path).group(1)
            ax1.plot(cols["time_s"], [v * 1e-3 for v in cols["alt_m"]], linewidth=1.0,
                     label=f"run {run}")
            ax2.plot(cols["time_s"], cols["dvbi_mps"], linewidth=1.0, label=f"run {run}")
        ax1.set_title("Altitude", fontsize=10)
        ax1.set_ylabel("km")
        ax2.set_title("Inertial speed", fontsize=10)
        ax2.set_ylabel("m/s")
        for ax in (ax1, ax2):
            ax.set_xlabel("time (s)")
            ax.grid(True, linewidth=0.3)
            ax.legend(fontsize=8, loc="best")
        fig.suptitle(f"{name}: the first {len(traces)} runs", fontsize=12)
        fig.tight_layout()
        out = os.path.join(run_dir, "traces.png")
        fig.savefig(out, dpi=110)
        print(out)
    return 0


def main(argv):
    if len(argv) != 2:
        print("usage: rocket6_plot.py RUN_DIR", file=sys.stderr)
        return 2
    run_dir = argv[1]
    if os.path.isfile(os.path.join(run_dir, "sweep.csv")):  # rocket6 sweep's directory
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import rocket6_sweep_plot
        return rocket6_sweep_plot.main(argv)
    if os.path.isfile(os.path.join(run_dir, "runs.csv")):
        return plot_campaign(run_dir)
    traj = os.path.join(run_dir, "trajectory.csv")
    if not os.path.isfile(traj):
        print(f"rocket6 plot: {traj}: not found (expected a run directory of 'rocket6 run')",
              file=sys.stderr)
        return 2
    try:
        cols = read_csv(traj)
    except ValueError as e:
        print(f"rocket6 plot: {e}", file=sys.stderr)
        return 2
    events = []
    summary = os.path.join(run_dir, "summary.json")
    title = os.path.basename(os.path.normpath(run_dir))
    if os.path.isfile(summary):
        with open(summary) as f:
            s = json.load(f)
        title = s.get("scenario", title)
        events = [(e["name"], e["time_s"]) for e in s.get("events", [])
                  if e["name"] not in ("start", "end_time")]
    panels = [p for p in PANELS if any(c in cols for c, _ in p[1])]
    ncol = 3
    nrow = (len(panels) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(5 * ncol, 2.8 * nrow), sharex=True,
                             squeeze=False)
    t = cols["time_s"]
    for ax, (name, series, unit, scale) in zip(axes.flat, panels):
        for col, label in series:
            if col in cols:
                ax.plot(t, [v * scale for v in cols[col]], label=label, linewidth=1.0)
        for _, te in events:
            ax.axvline(te, color="0.6", linestyle=":", linewidth=0.8)
        ax.set_title(name, fontsize=10)
        ax.set_ylabel(unit)
        ax.grid(True, linewidth=0.3)
        if len(series) > 1:
            ax.legend(fontsize=7, loc="best")
    for ax in axes.flat[len(panels):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(f"{title}: trajectory traces", fontsize=12)
    fig.tight_layout()
    out = os.path.join(run_dir, "trajectory.png")
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
