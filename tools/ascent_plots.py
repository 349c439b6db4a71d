#!/usr/bin/python3
"""The ascent's structural figure (issue 29, docs/ascent.md):

    ascent_plots.py PATH... --out FILE.png [--traces N] [--t-max S]

Three stacked panels against time: the total angle of attack (deg), q-bar x total alpha
(kPa deg) and the steering angle, the angle between the commanded thrust direction and the
air-relative velocity (deg). One line per run. A PATH is a run directory (its trajectory.csv),
a campaign directory of 'rocket6 mc' (its traces/run_K.csv, the first N by run number, default
5: 'rocket6 mc ... --traces 5' keeps them) or a trajectory CSV file itself.

The steering angle is the column `steer_angle_deg` where a run records it; a run without it
draws its total alpha instead, dashed, and its legend entry says so (before the steering angle
is recorded, the body axis stands for the thrust direction: the two differ by the nozzle
deflection and the attitude error). Reference lines: 200 kPa deg (a launcher's usual q-bar alpha
limit, issue 29) and 20 deg (the envelope's alpha limit while q-bar >= 1 kPa). The figure's
title and panel titles are also its PNG text (PIL's Image.open(out).text: "Title",
"Description"), as rocket6_plot.py's, and "Steering" names each run's steering column.

Run with Debian's /usr/bin/python3 (python3-matplotlib); the Agg backend, no display needed.
Exit status 0 drawn, 2 bad arguments or an input without the columns.
"""
import argparse
import csv
import glob
import math
import os
import re
import sys

QBAR_ALPHA_REF_KPA_DEG = 200.0
ALPHA_REF_DEG = 20.0
STEER = "steer_angle_deg"


def fail(msg):
    print(f"ascent_plots: error: {msg}", file=sys.stderr)
    sys.exit(2)


def read_csv(path):
    """time_s, alpha_total_deg, qbar_pa and (if present) steer_angle_deg, as lists."""
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        try:
            head = next(reader)
        except StopIteration:
            fail(f"{path}: empty")
        need = ["time_s", "alpha_total_deg", "qbar_pa"]
        missing = [c for c in need if c not in head]
        if missing:
            fail(f"{path}: no column {', '.join(missing)} (record.columns must include the aero group)")
        idx = {c: head.index(c) for c in need + ([STEER] if STEER in head else [])}
        cols = {c: [] for c in idx}
        for row in reader:
            if len(row) != len(head):
                continue  # a partial last line of a trace still being written
            for c, i in idx.items():
                try:
                    cols[c].append(float(row[i]))
                except ValueError:
                    cols[c].append(math.nan)
    return cols


def inputs(paths, traces):
    """(label, csv path) of each line to draw."""
    out = []
    for p in paths:
        p = p.rstrip("/") or p
        if os.path.isfile(p):
            out.append((os.path.splitext(os.path.basename(p))[0], p))
        elif os.path.isfile(os.path.join(p, "trajectory.csv")):
            out.append((os.path.basename(os.path.abspath(p)), os.path.join(p, "trajectory.csv")))
        elif os.path.isdir(os.path.join(p, "traces")):
            found = []
            for f in glob.glob(os.path.join(p, "traces", "run_*.csv")):
                m = re.search(r"run_(\d+)\.csv$", f)
                if m:
                    found.append((int(m.group(1)), f))
            if not found:
                fail(f"{p}: a campaign without traces (rocket6 mc ... --traces 5)")
            name = os.path.basename(os.path.abspath(p))
            for k, f in sorted(found)[:traces]:
                out.append((f"{name} run {k}", f))
        else:
            fail(f"{p}: neither a run directory (trajectory.csv), a campaign (traces/) nor a CSV file")
    return out


def main(argv):
    ap = argparse.ArgumentParser(prog="ascent_plots.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="+", metavar="PATH")
    ap.add_argument("--out", required=True, help="the figure (PNG)")
    ap.add_argument("--traces", type=int, default=5, help="runs drawn of each campaign (5)")
    ap.add_argument("--t-max", type=float, default=None, help="end of the time axis, s")
    a = ap.parse_args(argv[1:])
    if a.traces < 1:
        fail("--traces must be at least 1")
    runs = [(label, read_csv(path)) for label, path in inputs(a.paths, a.traces)]

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    titles = ["Total angle of attack", "q-bar x total alpha",
              "Steering angle: commanded thrust direction from the air-relative velocity"]
    fig, ax = plt.subplots(3, 1, figsize=(10, 10), sharex=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    steering = []  # what each run's steering panel shows, also the PNG's "Steering" text
    for i, (label, c) in enumerate(runs):
        col = colours[i % len(colours)]
        t = c["time_s"]
        alpha = c["alpha_total_deg"]
        qa = [q * 1e-3 * al for q, al in zip(c["qbar_pa"], alpha)]
        ax[0].plot(t, alpha, color=col, lw=1.0, label=label)
        ax[1].plot(t, qa, color=col, lw=1.0, label=label)
        steering.append(f"{label}: {STEER if STEER in c else 'alpha_total_deg'}")
        if STEER in c:
            ax[2].plot(t, c[STEER], color=col, lw=1.0, label=label)
        else:
            ax[2].plot(t, alpha, color=col, lw=1.0, ls="--",
                       label=f"{label}: no {STEER}, total alpha drawn")
    ax[0].axhline(ALPHA_REF_DEG, color="k", ls=":", lw=1.0, label=f"{ALPHA_REF_DEG:g} deg")
    ax[1].axhline(QBAR_ALPHA_REF_KPA_DEG, color="k", ls=":", lw=1.0,
                  label=f"{QBAR_ALPHA_REF_KPA_DEG:g} kPa deg")
    ax[2].axhline(ALPHA_REF_DEG, color="k", ls=":", lw=1.0, label=f"{ALPHA_REF_DEG:g} deg")
    for axis, title, unit in zip(ax, titles, ["deg", "kPa deg", "deg"]):
        axis.set_title(title, fontsize=10)
        axis.set_ylabel(unit)
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize=7, loc="upper right")
    ax[2].set_xlabel("time, s")
    if a.t_max is not None:
        ax[2].set_xlim(0, a.t_max)
    title = "Ascent: " + ", ".join(label for label, _ in runs)
    fig.suptitle(title if len(title) < 110 else title[:107] + "...", fontsize=10)
    fig.tight_layout()
    directory, name = os.path.split(os.path.abspath(a.out))
    tmp = os.path.join(directory, f".{name}.tmp-{os.getpid()}")
    try:
        fig.savefig(tmp, dpi=110, format="png",
                    metadata={"Title": title, "Description": " | ".join(titles),
                              "Steering": "; ".join(steering)})
        os.replace(tmp, a.out)
    finally:
        plt.close(fig)
        if os.path.lexists(tmp):
            os.remove(tmp)
    print(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
