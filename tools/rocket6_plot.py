#!/usr/bin/python3
"""Figures of rocket6 results (docs/visualisation.md). Called by 'rocket6 plot'.

    rocket6_plot.py RUN_DIR                        RUN_DIR/trajectory.png, ground_track.png
    rocket6_plot.py RUN_DIR... --columns a,b,c [--out FILE.png]
                                                   those columns of every run, overlaid
                                                   (default FIRST_RUN_DIR/columns.png)

Run with Debian's /usr/bin/python3 (it sees python3-matplotlib). A run's figure reads
RUN_DIR/trajectory.csv and, when present, the events of RUN_DIR/summary.json (vertical lines,
named in a legend of their own). A panel whose columns are absent (a run recording fewer
columns) is left out, and said so; one whose columns are all zero or undefined (a rigid body's
nozzle, RCS and thrust) is left out and named in the PNG's text "Omitted". Mass and thrust are
in t and kN from a tonne and a kilonewton up, else kg and N; the RCS as the fraction of each
second its thrusters fired. RUN_DIR/ground_track.png: latitude against longitude and altitude
against downrange (great-circle distance from the launch point), the launch site and the
events marked. With navigation on (INS errors recorded and not all zero), panels of the INS
position, velocity and tilt errors, with the GPS filter's one-sigma after its updates. Yaw and
roll are not drawn while the pitch is within 10 deg of the vertical, where 3-2-1 Euler angles
are singular (the vehicle stands on the pad at 90 deg): flight path angle and heading are drawn
in panels of their own.

A campaign directory of 'rocket6 mc' (it holds runs.csv) gets instead, as the paper's Fig. 10,
DIR/insertion_errors.png: speed error against radius ("range") error of the runs that reached
an insertion (completed or envelope_exceeded) with the 50 % and 95 % error ellipses, and the
histogram of flight path angle error; the title says how many of the campaign's runs are on
disk ("6 of 40 runs") while it is incomplete. The statistics are statistics.json's when it
describes the rows on disk, else computed here from them (an interrupted campaign's).
DIR/histograms.png: the fuel margin and the envelope's peaks of runs.csv. DIR/traces.png:
altitude, speed, flight path angle, dynamic pressure, total alpha and mass against time of
every run kept in DIR/traces/. DIR/sensitivity.png: the dispersed inputs' shares of each
output's variance, from statistics.json's sensitivity table (when it describes the rows on
disk and has one). 'rocket6 mc' draws them as it ends (--campaign-end: a missing matplotlib is
then one line of note, exit 0). A sweep directory of 'rocket6 sweep' (it holds sweep.csv) gets
its figures of rocket6_sweep_plot.py.
"""
import csv
import glob
import json
import math
import os
import re
import sys

try:
    import numpy
except ImportError:  # said in one line by main()
    numpy = None

plt = None  # matplotlib.pyplot, imported once the inputs are read (it takes a second)


def load_pyplot():
    global plt
    if plt is None:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot
        plt = matplotlib.pyplot

# (title, [(column, label)], y unit, scale); a unit of AUTO_UNITS is chosen by the magnitude
# of the values drawn (a 2 g sphere's mass in kg, an SLV's in t).
PANELS = [
    ("Altitude", [("alt_m", "altitude")], "km", 1e-3),
    ("Speed", [("dvbi_mps", "inertial"), ("dvbe_mps", "wrt Earth")], "m/s", 1.0),
    ("Flight path angle", [("fpa_deg", "flight path angle")], "deg", 1.0),
    ("Heading of the velocity", [("heading_deg", "heading")], "deg", 1.0),
    ("Mach", [("mach", "Mach")], "-", 1.0),
    ("Dynamic pressure", [("qbar_pa", "q")], "kPa", 1e-3),
    ("Incidence", [("alpha_deg", "alpha"), ("beta_deg", "beta"), ("alpha_total_deg", "total")],
     "deg", 1.0),
    ("Nozzle (TVC)", [("eta_deg", "pitch"), ("zeta_deg", "yaw")], "deg", 1.0),
    ("RCS duty (fraction of each second firing)",
     [("rcs_roll", "roll"), ("rcs_pitch", "pitch"), ("rcs_yaw", "yaw")], "-", 1.0),
    ("Mass", [("mass_kg", "mass")], "mass", 1.0),
    ("Thrust", [("thrust_n", "thrust")], "force", 1.0),
    ("Load factor", [("load_factor_g", "normal"), ("lateral_g", "lateral")], "g", 1.0),
    ("Attitude (yaw, roll where |pitch| < 80 deg)",
     [("theta_deg", "pitch"), ("psi_deg", "yaw"), ("phi_deg", "roll")], "deg", 1.0),
]
# unit: [(from this magnitude of the SI values up, unit, scale)], largest first.
AUTO_UNITS = {"mass": [(1e3, "t", 1e-3), (0.0, "kg", 1.0)],
              "force": [(1e3, "kN", 1e-3), (0.0, "N", 1.0)]}
RCS_COLUMNS = ("rcs_roll", "rcs_pitch", "rcs_yaw")
# Navigation panels: (title, [(error column, one-sigma column, axis label)], unit)
NAV_PANELS = [
    ("INS position error, GPS filter 1-sigma (inertial axes)",
     [("nav_dx_m", "gps_sig_x_m", "x"), ("nav_dy_m", "gps_sig_y_m", "y"),
      ("nav_dz_m", "gps_sig_z_m", "z")], "m"),
    ("INS velocity error, GPS filter 1-sigma (inertial axes)",
     [("nav_dvx_mps", "gps_sig_vx_mps", "x"), ("nav_dvy_mps", "gps_sig_vy_mps", "y"),
      ("nav_dvz_mps", "gps_sig_vz_mps", "z")], "m/s"),
    ("INS tilt error (inertial axes)",
     [("nav_tilt_x_mrad", None, "x"), ("nav_tilt_y_mrad", None, "y"),
      ("nav_tilt_z_mrad", None, "z")], "mrad"),
]
NEAR_VERTICAL_DEG = 80.0  # yaw and roll are not drawn above this pitch
NAN = float("nan")
FIGURE_MARKER = "rocket6 plot"  # output::kFigureMarker (src/output/plot.hpp)
QUIET = False  # --quiet: the files drawn are not listed on stdout (rocket6 mc --quiet's redraw)
CAMPAIGN_END = False  # --campaign-end: called by rocket6 mc as it ends (its notes, not errors)


class PlotError(Exception):
    """A problem with the input: one line, exit status 2."""


def fail(message):
    print(f"rocket6: error: {message}", file=sys.stderr)
    return 2


def save(fig, out, title, panels, extra=None):
    """The figure, its title and panel titles also as the file's text (for tests and indexing
    tools: PIL's Image.open(out).text), with rocket6's mark. Drawn into a temporary file beside `out` and renamed
    over it, so that an interrupted or failed save (a full disk, the file size limit) leaves
    the old figure or none, never half a figure; the format is `out`'s extension (rocket6 plot
    gives one of .png, .pdf, .svg)."""
    fmt = os.path.splitext(out)[1][1:].lower() or "png"
    if fmt == "pdf":
        metadata = {"Title": title, "Subject": " | ".join(panels)}
    else:
        metadata = {"Title": title, "Description": " | ".join(panels)}
        metadata.update(extra or {})
    # rocket6's mark (output::kFigureMarker): rocket6 plot replaces a file that carries it, a
    # figure it drew, and refuses any other without --overwrite.
    metadata["Software" if fmt == "png" else "Creator"] = FIGURE_MARKER
    directory, name = os.path.split(out)
    tmp = os.path.join(directory, f".{name}.tmp-{os.getpid()}")
    try:
        fig.savefig(tmp, dpi=110, format=fmt, metadata=metadata)
        os.replace(tmp, out)
    finally:
        plt.close(fig)
        if os.path.lexists(tmp):
            os.remove(tmp)
    if not QUIET:
        if DRAWN is not None:
            DRAWN.append(out)
        else:
            print(out)


DRAWN = None  # in a process of in_parallel: the files drawn, listed by the parent in order


def in_parallel(tasks):
    """Runs the callables, the first here and each other in a forked process of its own when
    the machine has more than one core (matplotlib draws on one: a campaign's four figures take
    2.4 s one after the other, 1.5 s on two cores). The files are listed in the tasks' order,
    as one after the other would list them; a task's error is its process's, raised here as a
    PlotError once all have ended."""
    global DRAWN
    if len(tasks) < 2 or (os.cpu_count() or 1) < 2 or not hasattr(os, "fork"):
        for t in tasks:
            t()
        return
    children = []
    for t in tasks[1:]:
        r, w = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: draw, report what was drawn or the error, and leave
            os.close(r)
            DRAWN, code, error = [], 0, ""
            try:
                t()
            except PlotError as e:
                code, error = 2, str(e)
            except OSError as e:
                code, error = 2, f"{e.filename or 'plot'}: {e.strerror or e}"
            except BaseException as e:  # noqa: BLE001 - reported by the parent
                code, error = 1, f"{type(e).__name__}: {e}"
            with os.fdopen(w, "w") as f:
                json.dump({"drawn": DRAWN, "error": error}, f)
            os._exit(code)
        os.close(w)
        children.append((pid, r))
    errors = []
    try:
        tasks[0]()
    finally:  # the others are waited for whatever the first did
        for pid, r in children:
            with os.fdopen(r) as f:
                text = f.read()
            os.waitpid(pid, 0)
            report = json.loads(text) if text else {"drawn": [], "error": "a figure's process died"}
            for out in report["drawn"]:
                print(out)
            if report["error"]:
                errors.append(report["error"])
    if errors:
        raise PlotError("; ".join(errors))


def read_csv(path, wanted=None):
    """The columns of a trajectory CSV as numpy arrays: all of them, or only those named in
    `wanted` (and time_s) that the file has, so that a figure of a few columns of a large
    trajectory reads only those (pandas usecols: a 80 MB file's two columns take a few MB, not
    the whole file as text)."""
    if not os.path.isfile(path):
        raise PlotError(f"{path}: not found (expected a run directory of 'rocket6 run')")
    import pandas
    with open(path, newline="") as f:
        header = next(csv.reader(f), None)
        if not header:
            raise PlotError(f"{path}: empty (no header line)")
        # pandas with usecols drops a row's extra fields and fills missing ones with NaN without
        # a word: every row's width is checked first, streamed (a line at a time in memory).
        commas = len(header) - 1
        for line_no, line in enumerate(f, start=2):
            if line.count(",") != commas and line.strip():
                raise PlotError(f"{path}:{line_no}: expected {len(header)} fields, got "
                                f"{line.count(',') + 1}")
    keep = header if wanted is None else [c for c in header if c in set(wanted) | {"time_s"}]
    try:
        frame = pandas.read_csv(path, usecols=keep, dtype=float, engine="c")
    except (ValueError, pandas.errors.ParserError) as e:
        raise PlotError(f"{path}: {' '.join(str(e).split())}") from None
    if len(frame) < 1:
        raise PlotError(f"{path}: no data rows")
    cols = {name: frame[name].to_numpy() for name in keep}
    if "time_s" not in cols:
        raise PlotError(f"{path}: no column time_s, which every figure is drawn against")
    return cols, header


# The columns the run figure draws: read_csv reads these only.
RUN_FIGURE_COLUMNS = ({c for p in PANELS for c, _ in p[1]} |
                      {c for p in NAV_PANELS for e, s, _ in p[1] for c in (e, s) if c} |
                      {"gps_updates", "nav_pos_err_m", "nav_vel_err_mps", "nav_tilt_err_mrad",
                       "lat_deg", "lon_deg"})
RUNS_COLUMNS = ("status", "radius_error_m", "speed_error_mps", "flight_path_angle_error_deg")


def read_runs(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in RUNS_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise PlotError(f"{path}: no column {', '.join(missing)} (a campaign's runs.csv of "
                            "'rocket6 mc' has them)")
        return list(reader)


def read_json(path):
    if not os.path.isfile(path):
        return {}
    with open(path) as f:
        try:
            return json.load(f)
        except ValueError as e:
            raise PlotError(f"{path}: not valid JSON ({e})") from None


def event_label(e):
    """An event's name, with the sequence entry it stands for (docs/outputs.md, "events")."""
    return f'{e["name"]} ({e["sequence"]})' if e.get("sequence") else e["name"]


def read_events(run_dir):
    """summary.json's events but start and end_time; those closer than 2 % of the run's
    duration share a line (a burn-out and the separation after it)."""
    s = read_json(os.path.join(run_dir, "summary.json"))
    events = [(event_label(e), e["time_s"]) for e in s.get("events", [])
              if e["name"] not in ("start", "end_time")]
    groups = []
    span = max([t for _, t in events] + [1.0])
    for name, t in sorted(events, key=lambda e: e[1]):
        if groups and t - groups[-1][1] < 0.02 * span:
            groups[-1][0].append(name)
        else:
            groups.append(([name], t))
    return s.get("scenario"), [(" / ".join(names), t) for names, t in groups]


def draw_events(ax, events, labelled):
    """The events as vertical lines, one colour each; `labelled`: named in the panel's legend
    (time and name), which stays clear of the curves where the lines' texts would not."""
    lines = []
    for i, (name, t) in enumerate(events):
        lines.append(ax.axvline(t, color=f"C{i % 10}", linestyle=":", linewidth=0.9,
                                label=f"{t:.1f} s {name}"))
    if labelled and lines:
        legend = ax.legend(handles=lines, fontsize=6, loc="lower right", title="events",
                           title_fontsize=6)
        ax.add_artist(legend)
    return lines


def draw_event_legend(ax, lines):
    """The events' legend in a cell of its own, in a size that reads (time and name)."""
    ax.axis("off")
    ax.legend(handles=lines, loc="center", fontsize=9, title="events", title_fontsize=10,
              frameon=False, ncol=1 if len(lines) <= 9 else 2)


def navigation_on(cols):
    for c in ("nav_pos_err_m", "nav_vel_err_mps", "nav_tilt_err_mrad"):
        if c in cols and bool((cols[c] != 0.0).any()):
            return True
    return False


def informative(values):
    """Whether a series says anything: some value finite and not zero. A rigid body's nozzle,
    RCS and thrust columns are recorded all zero; a masked heading is all NaN."""
    return bool(numpy.any(numpy.isfinite(values) & (values != 0.0)))


def auto_unit(unit, scale, values):
    """The unit and scale of a panel: AUTO_UNITS's by the largest magnitude drawn (kg below a
    tonne), else the panel's own."""
    if unit not in AUTO_UNITS:
        return unit, scale
    finite = numpy.abs(values[numpy.isfinite(values)])
    peak = float(finite.max()) if finite.size else 0.0
    for floor, name, k in AUTO_UNITS[unit]:
        if peak >= floor:
            return name, k
    return AUTO_UNITS[unit][-1][1:]


def rcs_duty(t, state):
    """The fraction of each whole second [k, k + 1) that an axis' thrusters fired (either
    direction), each recorded state held until the next sample (the Schmitt trigger's output
    is held until the next control tick): the time on, integrated exactly at the bin edges,
    over the part of the bin the run covers. A pulse shorter than the recording interval is
    seen only when a sample falls in it."""
    if len(t) < 2:
        return None
    on = (state[:-1] != 0.0) & numpy.isfinite(state[:-1])
    on_time = numpy.concatenate([[0.0], numpy.cumsum(numpy.diff(t) * on)])
    edges = numpy.arange(math.floor(t[0]), math.ceil(t[-1]) + 1.0)
    if len(edges) < 2:
        edges = numpy.array([math.floor(t[0]), math.floor(t[0]) + 1.0])
    covered = numpy.diff(numpy.clip(edges, t[0], t[-1]))
    fired = numpy.diff(numpy.interp(edges, t, on_time))
    duty = numpy.divide(fired, covered, out=numpy.zeros_like(fired), where=covered > 0)
    return edges, duty


def run_panel_series(panel, cols):
    """The series of a plain panel that are recorded and say something: [(label, values)],
    yaw and roll left out near the vertical and the heading of a vertical velocity (no
    direction); the RCS as duty per second (edges, duty)."""
    name, series, unit, scale = panel
    theta = cols.get("theta_deg")
    out = []
    for col, label in series:
        if col not in cols:
            continue
        ys = cols[col]
        if col in ("psi_deg", "phi_deg") and theta is not None:
            ys = numpy.where(numpy.abs(theta) > NEAR_VERTICAL_DEG, NAN, ys)
        if col == "heading_deg" and "fpa_deg" in cols:
            ys = numpy.where(numpy.abs(cols["fpa_deg"]) > NEAR_VERTICAL_DEG, NAN, ys)
        if informative(ys):
            out.append((col, label, ys))
    return out


def plot_run(run_dir):
    cols, _ = read_csv(os.path.join(run_dir, "trajectory.csv"), RUN_FIGURE_COLUMNS)
    scenario, events = read_events(run_dir)
    title = scenario or os.path.basename(os.path.normpath(run_dir))
    t = cols["time_s"]
    panels, missing, omitted = [], [], []
    for p in PANELS:
        missing += [c for c, _ in p[1] if c not in cols]
        series = run_panel_series(p, cols)
        if series:
            panels.append(("plain", p, series))
        elif any(c in cols for c, _ in p[1]):
            omitted.append(f"{p[0]} ({', '.join(c for c, _ in p[1] if c in cols)}: all zero "
                           "or undefined)")
    if navigation_on(cols):
        for p in NAV_PANELS:
            present = [e for e, _, _ in p[1] if e in cols]
            if present:
                panels.append(("nav", p, None))
    if missing:
        print(f"rocket6 plot: note: {run_dir}/trajectory.csv has no {', '.join(missing)}: "
              "left out of the figure", file=sys.stderr)
    if not panels:
        raise PlotError(f"{run_dir}/trajectory.csv: none of the columns of the figure is recorded "
                        "with a value (rocket6 plot RUN_DIR --columns a,b,c draws any others)")
    ncol = 3
    cells = len(panels) + (1 if events else 0)  # the events' legend has a cell of its own
    nrow = (cells + ncol - 1) // ncol
    load_pyplot()
    fig, axes = plt.subplots(nrow, ncol, figsize=(5 * ncol, 2.9 * nrow), sharex=True,
                             squeeze=False)
    lines = []
    for ax, (kind, panel, series) in zip(axes.flat, panels):
        if kind == "plain":
            name, _, unit, scale = panel
            unit, scale = auto_unit(unit, scale, numpy.concatenate([ys for _, _, ys in series]))
            for col, label, ys in series:
                if col in RCS_COLUMNS:
                    duty = rcs_duty(t, ys)
                    if duty is not None:
                        ax.stairs(duty[1], duty[0], label=label, linewidth=1.0)
                    continue
                ax.plot(t, ys * scale, label=label, linewidth=1.0)
            if panel[1][0][0] in RCS_COLUMNS:
                ax.set_ylim(-0.02, 1.02)
                unit = "duty"
            if len(series) > 1:
                ax.legend(fontsize=7, loc="best")
        else:
            name, series, unit = panel
            updated = cols.get("gps_updates", numpy.zeros(len(t)))
            for k, (err, sig, label) in enumerate(series):
                if err not in cols:
                    continue
                ax.plot(t, cols[err], color=f"C{k}", linewidth=1.0, label=f"error {label}")
                if sig is not None and sig in cols:
                    s = numpy.where(updated > 0, cols[sig], NAN)
                    ax.plot(t, s, color=f"C{k}", linewidth=0.7, linestyle="--",
                            label=f"±1σ {label}")
                    ax.plot(t, -s, color=f"C{k}", linewidth=0.7, linestyle="--")
            ax.legend(fontsize=6, loc="best", ncol=2)
        lines = draw_events(ax, events, labelled=False)
        ax.set_title(name, fontsize=10)
        ax.set_ylabel(unit)
        ax.grid(True, linewidth=0.3)
    rest = list(axes.flat[len(panels):])
    if lines:
        draw_event_legend(rest.pop(0), lines)
    for ax in rest:
        ax.axis("off")
    # The time axis under the lowest drawn panel of each column.
    for c in range(ncol):
        drawn = [r for r in range(nrow) if r * ncol + c < len(panels)]
        if drawn:
            axes[drawn[-1], c].set_xlabel("time (s)")
            axes[drawn[-1], c].xaxis.set_tick_params(labelbottom=True)
    suptitle = f"{title}: trajectory traces"
    fig.suptitle(suptitle, fontsize=12)
    fig.tight_layout()
    out = os.path.join(run_dir, "trajectory.png")
    save(fig, out, suptitle, [p[1][0] for p in panels],
         {"Omitted": " | ".join(omitted), "Units": " | ".join(
             f"{p[1][0]}: {ax.get_ylabel()}" for p, ax in zip(panels, axes.flat))})
    plot_ground_track(run_dir, cols, events, title)
    return 0


EARTH_MEAN_RADIUS_M = 6371008.8  # IUGG mean radius R1 of GRS 80 (Moritz, Geodetic Reference System 1980)


def downrange_m(lat_deg, lon_deg):
    """The great-circle distance of each sample from the first (the launch point), on a
    sphere of the Earth's mean radius (haversine: exact at short range, where the cosine
    formula loses digits). Within 0.5 % of the ellipsoid's geodesic."""
    la0, lo0 = math.radians(lat_deg[0]), math.radians(lon_deg[0])
    la, lo = numpy.radians(lat_deg), numpy.radians(lon_deg)
    h = (numpy.sin(0.5 * (la - la0)) ** 2 +
         math.cos(la0) * numpy.cos(la) * numpy.sin(0.5 * (lo - lo0)) ** 2)
    return 2.0 * EARTH_MEAN_RADIUS_M * numpy.arcsin(numpy.sqrt(numpy.clip(h, 0.0, 1.0)))


def plot_ground_track(run_dir, cols, events, title):
    """RUN_DIR/ground_track.png: latitude against longitude (unwrapped across the date line)
    with the launch site and the events marked, and altitude against downrange from the
    launch point. Left out, and said so, when the run does not record lat_deg, lon_deg and
    alt_m."""
    absent = [c for c in ("lat_deg", "lon_deg", "alt_m") if c not in cols]
    if absent:
        print(f"rocket6 plot: note: {run_dir}/trajectory.csv has no {', '.join(absent)}: no "
              "ground track", file=sys.stderr)
        return
    t, lat = cols["time_s"], cols["lat_deg"]
    lon = numpy.degrees(numpy.unwrap(numpy.radians(cols["lon_deg"])))
    alt_km = cols["alt_m"] * 1e-3
    down_km = downrange_m(lat, lon) * 1e-3
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 5))
    ax1.plot(lon, lat, color="0.3", linewidth=1.2, label="ground track")
    ax2.plot(down_km, alt_km, color="0.3", linewidth=1.2, label="trajectory")
    for ax, xs, ys in ((ax1, lon, lat), (ax2, down_km, alt_km)):
        ax.plot([xs[0]], [ys[0]], "*", color="k", markersize=12,
                label=f"launch site {lat[0]:.4f}°, {cols['lon_deg'][0]:.4f}°")
        for i, (name, te) in enumerate(events):
            ax.plot([numpy.interp(te, t, xs)], [numpy.interp(te, t, ys)], "o",
                    color=f"C{i % 10}", markersize=6, label=f"{te:.1f} s {name}")
        ax.grid(True, linewidth=0.3)
        ax.legend(fontsize=8, loc="best")
    ax1.set_xlabel("longitude (deg)")
    ax1.set_ylabel("latitude (deg, geodetic)")
    ax1.set_title("Ground track", fontsize=10)
    # Equal distances on the ground look equal: one degree of longitude is cos(lat) of one of
    # latitude.
    ax1.set_aspect(1.0 / max(math.cos(math.radians(float(numpy.mean(lat)))), 0.05),
                   adjustable="datalim")
    ax2.set_xlabel("downrange, great-circle distance from the launch point (km)")
    ax2.set_ylabel("altitude (km)")
    ax2.set_title("Altitude against downrange", fontsize=10)
    suptitle = f"{title}: ground track, {down_km[-1]:.1f} km downrange at the end"
    fig.suptitle(suptitle, fontsize=12)
    fig.tight_layout()
    save(fig, os.path.join(run_dir, "ground_track.png"), suptitle,
         ["Ground track", "Altitude against downrange"])


def plot_columns(dirs, columns, out):
    runs = []
    for d in dirs:
        cols, header = read_csv(os.path.join(d, "trajectory.csv"), columns)
        absent = [c for c in columns if c not in cols]
        if absent:
            raise PlotError(f"{d}/trajectory.csv: no column {', '.join(absent)} (it has: "
                            f"{', '.join(header)})")
        scenario, events = read_events(d)
        runs.append((d, cols, events))
    load_pyplot()
    fig, axes = plt.subplots(len(columns), 1, figsize=(10, 2.6 * len(columns) + 0.6),
                             sharex=True, squeeze=False)
    for ax, col in zip(axes[:, 0], columns):
        for d, cols, _ in runs:
            ax.plot(cols["time_s"], cols[col], linewidth=1.0,
                    label=os.path.basename(os.path.normpath(d)))
        if len(runs) == 1:
            draw_events(ax, runs[0][2], labelled=ax is axes[0, 0])
        ax.set_ylabel(col)
        ax.grid(True, linewidth=0.3)
        if len(runs) > 1:
            ax.legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel("time_s")
    names = ", ".join(os.path.basename(os.path.normpath(d)) for d in dirs)
    suptitle = f"{names}: {', '.join(columns)}"
    fig.suptitle(suptitle, fontsize=11)
    fig.tight_layout()
    save(fig, out, suptitle, columns)
    return 0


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


def rows_statistics(dr, dv):
    """The mean and sigma (n - 1) of the rows, and their 50 % ellipse, as statistics.json's."""
    n = len(dr)
    mx, my = sum(dr) / n, sum(dv) / n
    if n < 3:
        return None
    sxx = sum((x - mx) ** 2 for x in dr) / (n - 1)
    syy = sum((y - my) ** 2 for y in dv) / (n - 1)
    sxy = sum((x - mx) * (y - my) for x, y in zip(dr, dv)) / (n - 1)
    det = sxx * syy - sxy * sxy
    k = math.sqrt(2.0 * math.log(2.0))
    inside = 0
    if det > 0:
        for x, y in zip(dr, dv):
            u, v = x - mx, y - my
            inside += (syy * u * u - 2 * sxy * u * v + sxx * v * v) / det <= k * k
    return {"centre": [mx, my], "covariance": [[sxx, sxy], [sxy, syy]], "scale_sqrt_chi2_2": k,
            "points": n, "points_inside": inside}


def points_inside(e, xs, ys):
    """How many of the points lie inside the ellipse e (centre, covariance, scale)."""
    (a, b), (_, d) = e["covariance"]
    det = a * d - b * b
    if det <= 0:
        return 0
    k2 = e["scale_sqrt_chi2_2"] ** 2
    cx, cy = e["centre"]
    return sum((d * (x - cx) ** 2 - 2 * b * (x - cx) * (y - cy) + a * (y - cy) ** 2) / det <= k2
               for x, y in zip(xs, ys))


def mean_sigma(values):
    n = len(values)
    if n < 2:
        return None
    m = sum(values) / n
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1))


def plot_sensitivity(run_dir, name, table, top=8):
    """DIR/sensitivity.png: for each output of statistics.json's sensitivity table, the
    largest shares of its variance (the dispersed inputs' squared standardized regression
    coefficients), what the inputs leave unexplained (1 - R^2), and the share an unrelated input
    gets by chance (dotted)."""
    outputs = [(k, v) for k, v in table.get("outputs", {}).items() if v]
    if not outputs:
        return
    fig, axes = plt.subplots(len(outputs), 1, figsize=(10, 2.3 * len(outputs) + 0.6),
                             squeeze=False)
    titles = []
    for ax, (output, v) in zip(axes[:, 0], outputs):
        shares = sorted(v["shares"].items(), key=lambda kv: -kv[1])[:top]
        labels = [k for k, _ in shares] + ["not explained (1 - R²)"]
        values = [x for _, x in shares] + [v["not_explained"]]
        colors = ["C0"] * len(shares) + ["0.6"]
        ys = list(range(len(labels)))[::-1]
        ax.barh(ys, values, color=colors)
        ax.set_yticks(ys)
        ax.set_yticklabels(labels, fontsize=7)
        ax.axvline(v["chance_share"], color="C3", linestyle=":", linewidth=1.0)
        ax.set_xlim(0, 1)
        title = (f"{output}: R² {v['r_squared']:.3f} (adjusted {v['r_squared_adjusted']:.3f}) "
                 f"over {v['runs']} runs")
        ax.set_title(title, fontsize=9)
        titles.append(title)
        ax.grid(True, axis="x", linewidth=0.3)
    axes[-1, 0].set_xlabel("share of the output's variance (dotted: an unrelated input's, by chance)")
    suptitle = f"{name}: what the dispersed inputs explain"
    fig.suptitle(suptitle, fontsize=11)
    fig.tight_layout()
    save(fig, os.path.join(run_dir, "sensitivity.png"), suptitle, titles)


def plot_campaign(run_dir):
    rows = read_runs(os.path.join(run_dir, "runs.csv"))
    stats = read_json(os.path.join(run_dir, "statistics.json"))
    campaign = read_json(os.path.join(run_dir, "campaign.json"))
    name = campaign.get("scenario_name", os.path.basename(os.path.normpath(run_dir)))
    total = campaign.get("runs", len(rows))
    if isinstance(campaign.get("shard"), dict):
        total = campaign["shard"]["end_run"] - campaign["shard"]["first_run"]
    inserted = stats.get("insertion_statistics_over", ["completed", "envelope_exceeded"])
    done = [r for r in rows if r["status"] in inserted]
    failed = len(rows) - len(done)
    if not done:
        # The traces and histograms still say what the runs did.
        load_pyplot()
        plot_histograms(run_dir, name, rows, f"{len(rows)} of {total} runs")
        plot_traces(run_dir, name, len(rows), total)
        print(f"rocket6 {'mc: note' if CAMPAIGN_END else 'plot'}: {run_dir}: no run with an "
              "insertion: no insertion_errors.png", file=sys.stderr)
        return 0 if CAMPAIGN_END else 2
    dr = [float(r["radius_error_m"]) for r in done]
    dv = [float(r["speed_error_mps"]) for r in done]
    dg = [float(r["flight_path_angle_error_deg"]) for r in done]
    # statistics.json is written when a campaign ends: an interrupted one's describes fewer
    # rows (or is absent), and its figures are then computed from the rows on disk.
    current = stats.get("runs") == len(rows)
    metrics = stats.get("metrics", {}) if current else {}
    values = {"radius_error_m": dr, "speed_error_mps": dv, "flight_path_angle_error_deg": dg}

    def label(key, unit):
        m = metrics.get(key, {})
        if m.get("mean") is not None and m.get("sigma") is not None:
            return f"{m['mean']:.4g} ± {m['sigma']:.4g} {unit}"
        ms = mean_sigma(values[key])
        return f"{ms[0]:.4g} ± {ms[1]:.4g} {unit}" if ms else f"({len(values[key])} run)"

    load_pyplot()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5))
    ax1.scatter(dr, dv, s=12, color="C0", label=f"{len(done)} runs")
    e = stats.get("error_ellipse_50") if current else rows_statistics(dr, dv)
    ellipses = []
    if e:
        xs, ys = ellipse_outline(e)
        ax1.plot(xs, ys, color="C3", linewidth=1.5,
                 label=f"50 % ellipse ({e['points_inside']} of {e['points']} inside)")
        ax1.plot([e["centre"][0]], [e["centre"][1]], "+", color="C3", markersize=10)
        # The 95 % ellipse of the same covariance: scale sqrt(chi2_2(0.95)) = sqrt(-2 ln 0.05).
        e95 = dict(e, scale_sqrt_chi2_2=math.sqrt(-2.0 * math.log(0.05)))
        xs, ys = ellipse_outline(e95)
        inside = points_inside(e95, dr, dv)
        ax1.plot(xs, ys, color="C1", linewidth=1.2, linestyle="--",
                 label=f"95 % ellipse ({inside} of {len(dr)} inside)")
        ellipses = [f"50 %: {e['points_inside']} of {e['points']} inside",
                    f"95 %: {inside} of {len(dr)} inside"]
    ax1.set_xlabel("range (radius) error, desired - achieved (m)")
    ax1.set_ylabel("speed error, desired - achieved (m/s)")
    ax1.set_title(f"range {label('radius_error_m', 'm')}\nspeed {label('speed_error_mps', 'm/s')}",
                  fontsize=10)
    ax1.grid(True, linewidth=0.3)
    ax1.legend(fontsize=8, loc="best")
    ax2.hist(dg, bins=max(5, min(30, len(dg) // 4)), color="C0", edgecolor="white")
    ax2.set_xlabel("flight path angle error, desired - achieved (deg)")
    ax2.set_ylabel("runs")
    ax2.set_title(f"flight path angle {label('flight_path_angle_error_deg', 'deg')}", fontsize=10)
    ax2.grid(True, linewidth=0.3)
    failed_text = f", {failed} without an insertion" if failed else ""
    if len(rows) < total:
        count = f"{len(rows)} of {total} runs (incomplete: rocket6 mc ... --resume)"
    else:
        count = f"{len(rows)} of {total} runs"
    suptitle = f"{name}: insertion errors at BECO, {count}{failed_text}"
    fig.suptitle(suptitle, fontsize=12)
    fig.tight_layout()
    out = os.path.join(run_dir, "insertion_errors.png")
    save(fig, out, suptitle, [ax1.get_title(), ax2.get_title()],
         {"Ellipses": " | ".join(ellipses)})

    def first():
        if current and stats.get("sensitivity"):
            plot_sensitivity(run_dir, name, stats["sensitivity"])
        plot_histograms(run_dir, name, rows, count)

    # The traces, the slowest figure, beside the others.
    in_parallel([first, lambda: plot_traces(run_dir, name, len(rows), total)])
    return 0


# The histograms of a campaign: (runs.csv column, title, unit, scale); those the campaign's
# runs.csv has with a value are drawn.
HISTOGRAMS = [
    ("fuel_left_kg", "Fuel margin at cut-off", "kg", 1.0),
    ("max_qbar_pa", "Peak dynamic pressure", "kPa", 1e-3),
    ("max_alpha_total_deg", "Peak total angle of attack", "deg", 1.0),
    ("max_alpha_total_high_qbar_deg", "Peak total alpha at high q-bar", "deg", 1.0),
    ("max_qbar_alpha_kpa_deg", "Peak q-bar alpha", "kPa deg", 1.0),
    ("max_normal_load_g", "Peak normal load", "g", 1.0),
    ("max_axial_load_g", "Peak axial load", "g", 1.0),
    ("max_body_rate_degps", "Peak body rate", "deg/s", 1.0),
]


def column_values(rows, col):
    """The finite values of a runs.csv column (an empty cell: no value, as a run that did not
    reach an insertion has no fuel margin)."""
    out = []
    for r in rows:
        try:
            v = float(r.get(col) or "nan")
        except ValueError:
            continue
        if math.isfinite(v):
            out.append(v)
    return out


def plot_histograms(run_dir, name, rows, count):
    """DIR/histograms.png: the fuel margin (fuel left at cut-off) and the flight envelope's
    peaks over the campaign's runs, with their mean and sigma; a column absent or without a
    value is left out."""
    drawn = [(h, column_values(rows, h[0])) for h in HISTOGRAMS]
    drawn = [(h, v) for h, v in drawn if v]
    if not drawn:
        return
    ncol = min(4, len(drawn))
    nrow = (len(drawn) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(4 * ncol, 3.2 * nrow + 0.6), squeeze=False)
    titles = []
    for ax, ((col, title, unit, scale), values) in zip(axes.flat, drawn):
        v = [x * scale for x in values]
        ax.hist(v, bins=max(5, min(30, len(v) // 4)), color="C0", edgecolor="white")
        ms = mean_sigma(v)
        stat = f"{ms[0]:.4g} ± {ms[1]:.4g} {unit}" if ms else f"{v[0]:.4g} {unit}"
        ax.set_title(f"{title}\n{stat}", fontsize=9)
        ax.set_xlabel(f"{col} ({unit})" if scale == 1.0 else f"{col} × {scale:g} ({unit})",
                      fontsize=8)
        ax.set_ylabel("runs")
        ax.grid(True, linewidth=0.3)
        titles.append(title)
    for ax in axes.flat[len(drawn):]:
        ax.axis("off")
    suptitle = f"{name}: fuel margin and envelope peaks, {count}"
    fig.suptitle(suptitle, fontsize=12)
    fig.tight_layout()
    save(fig, os.path.join(run_dir, "histograms.png"), suptitle, titles)


# The traces of a campaign's kept runs: (trajectory column, title, unit, scale).
TRACE_PANELS = [
    ("alt_m", "Altitude", "km", 1e-3),
    ("dvbi_mps", "Inertial speed", "m/s", 1.0),
    ("fpa_inertial_deg", "Inertial flight path angle", "deg", 1.0),
    ("qbar_pa", "Dynamic pressure", "kPa", 1e-3),
    ("alpha_total_deg", "Total angle of attack", "deg", 1.0),
    ("mass_kg", "Mass", "mass", 1.0),
]


def plot_traces(run_dir, name, on_disk, total):
    """DIR/traces.png: every run kept in DIR/traces/ (--traces N), each quantity of
    TRACE_PANELS that the traces record with a value, against time; runs named in a legend
    while there are at most 10."""
    traces = glob.glob(os.path.join(run_dir, "traces", "run_*.csv"))
    traces.sort(key=lambda p: int(re.search(r"run_(\d+)\.csv$", p).group(1)))
    runs = []
    for path in traces:
        try:
            cols, _ = read_csv(path, [c for c, _, _, _ in TRACE_PANELS])
        except PlotError as err:
            print(f"rocket6 plot: {err}", file=sys.stderr)
            continue
        runs.append((re.search(r"run_(\d+)\.csv$", path).group(1), cols))
    panels = [p for p in TRACE_PANELS
              if any(p[0] in cols and informative(cols[p[0]]) for _, cols in runs)]
    if not panels:
        return
    ncol = min(3, len(panels))
    nrow = (len(panels) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(5 * ncol, 3.4 * nrow + 0.6), sharex=True,
                             squeeze=False)
    width = 1.0 if len(runs) <= 10 else 0.6
    for ax, (col, title, unit, scale) in zip(axes.flat, panels):
        every = numpy.concatenate([cols[col] for _, cols in runs if col in cols])
        unit, scale = auto_unit(unit, scale, every)
        for k, (run, cols) in enumerate(runs):
            if col in cols:
                ax.plot(cols["time_s"], cols[col] * scale, linewidth=width, color=f"C{k % 10}",
                        alpha=1.0 if len(runs) <= 10 else 0.6, label=f"run {run}")
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(unit)
        ax.grid(True, linewidth=0.3)
        if len(runs) <= 10:
            ax.legend(fontsize=7, loc="best")
    for ax in axes.flat[len(panels):]:
        ax.axis("off")
    for c in range(ncol):
        drawn = [r for r in range(nrow) if r * ncol + c < len(panels)]
        axes[drawn[-1], c].set_xlabel("time (s)")
        axes[drawn[-1], c].xaxis.set_tick_params(labelbottom=True)
    suptitle = f"{name}: the {len(runs)} kept runs' traces ({on_disk} of {total} on disk)"
    fig.suptitle(suptitle, fontsize=12)
    fig.tight_layout()
    save(fig, os.path.join(run_dir, "traces.png"), suptitle, [p[1] for p in panels])


def missing_modules():
    """The modules the figures need that this Python cannot import (found, not imported:
    matplotlib is imported once the inputs are read)."""
    import importlib.util
    return [m for m in ("numpy", "pandas", "matplotlib") if importlib.util.find_spec(m) is None]


def main(argv):
    args = argv[1:]
    columns, out = None, None
    dirs = []
    i = 0
    global QUIET, CAMPAIGN_END
    while i < len(args):
        if args[i] in ("--quiet", "--campaign-end"):
            QUIET = QUIET or args[i] == "--quiet"
            CAMPAIGN_END = CAMPAIGN_END or args[i] == "--campaign-end"
            i += 1
            continue
        if args[i] in ("--columns", "--out") and i + 1 < len(args):
            if args[i] == "--columns":
                columns = [c.strip() for c in args[i + 1].split(",") if c.strip()]
            else:
                out = args[i + 1]
            i += 2
            continue
        dirs.append(args[i])
        i += 1
    if not dirs or (columns is None and (len(dirs) != 1 or out is not None)):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    missing = missing_modules()
    if missing:
        who = "rocket6 mc: note: no figures drawn" if CAMPAIGN_END else "rocket6: error: plot"
        print(f"{who}: {sys.executable} cannot import {', '.join(missing)} (Debian: apt-get "
              f"install {' '.join('python3-' + m for m in missing)})"
              f"{'; --no-plots skips them' if CAMPAIGN_END else ''}", file=sys.stderr)
        return 0 if CAMPAIGN_END else 1
    try:
        if columns is not None:
            if not columns:
                raise PlotError("--columns: no column named")
            return plot_columns(dirs, columns, out or os.path.join(dirs[0], "columns.png"))
        run_dir = dirs[0]
        if os.path.isfile(os.path.join(run_dir, "sweep.csv")):  # rocket6 sweep's directory
            sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
            import rocket6_sweep_plot
            return rocket6_sweep_plot.main([argv[0], run_dir])
        if os.path.isfile(os.path.join(run_dir, "runs.csv")):
            return plot_campaign(run_dir)
        return plot_run(run_dir)
    except PlotError as e:
        return fail(e)
    except OSError as e:
        # A file that cannot be read or written (a permission, a full disk, the file size
        # limit): one line naming it, as rocket6's own errors.
        return fail(f"{e.filename or 'plot'}: {e.strerror or e}")


if __name__ == "__main__":
    sys.exit(main(sys.argv))
