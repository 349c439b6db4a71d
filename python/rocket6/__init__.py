"""rocket6: six-degree-of-freedom simulation of a three-stage solid rocket's ascent to orbit.

The Python front end of the rocket6 library (the same layers the ``rocket6`` command calls):

    import rocket6
    sc = rocket6.load("scenarios/slv_insertion_ideal.yaml",
                      overrides={"guidance.target.speed_mps": 6650.0}, step=0.005,
                      integrator="heun")
    r = rocket6.run(sc)                 # in memory; nothing is written unless out= is given
    r.status, r.summary["insertion"]["radius_error_m"], r.trajectory["alt_m"]
    df = r.to_pandas()                  # the trajectory as a DataFrame (pandas installed)

    c = rocket6.mc(sc, runs=100, seed=1234, threads=2)   # runs.csv and statistics.json
    c.to_pandas(), c.statistics["metrics"]["radius_error_m"]["sigma"]

    s = rocket6.sweep(sc, vary={"payload": ...}, threads=2)   # sweep.csv's table

    sim = rocket6.Simulation(sc)        # a run stepped from Python, looked into read-only
    sim.run_until(10.0); sim.time_s, sim.state, sim.plant()["qbar_pa"]

Units are SI with the unit in each name (``alt_m``, ``qbar_pa``), as in the files. A bad
scenario raises ScenarioError with the command line's one-line message (file:line:column,
key, what was expected). Long calls release the GIL and stop on Ctrl-C (KeyboardInterrupt).
See docs/python.md.
"""
import csv
import io
import json
import math
import os
import stat
import sys
import tempfile


def _needs(module, what):
    """The ImportError of a missing NumPy or pandas: one line that says which, for what, and how
    to get it (Debian's python3-* packages, seen by /usr/bin/python3 and by a venv made with
    --system-site-packages), instead of the bare traceback of the import."""
    return ImportError(
        f"rocket6 needs {module} ({what}), which {sys.executable} does not have: install "
        f"python3-{module} (apt) and use /usr/bin/python3, or a venv made with "
        f"'/usr/bin/python3 -m venv --system-site-packages' (docs/python.md)")


try:
    import numpy as np
except ImportError:
    raise _needs("numpy", "every result is NumPy arrays") from None

from . import _rocket6
from ._rocket6 import ScenarioError
from ._rocket6 import __version__  # the build's project version (CMakeLists.txt)

__all__ = [
    "ScenarioError", "Scenario", "Result", "Campaign", "SweepTable", "Simulation", "load", "run",
    "mc", "sweep", "trajectory_columns", "scenario_file", "resources",
]

_HERE = os.path.dirname(os.path.abspath(__file__))
# Where rocket6's data/ (the tables scenarios name), scenarios/, tools/ (the plot scripts) and
# examples/ are: in the package when it was installed with pip (setup.py copies them in), else
# in the source tree the build came from (PYTHONPATH=build/release/python).
resources = _HERE if os.path.isdir(os.path.join(_HERE, "data")) else _rocket6.source_dir
_DATA_DIR = os.path.join(resources, "data")


def scenario_file(name):
    """The path of a scenario rocket6 ships ("slv_insertion_ideal.yaml",
    "nesc/atmos_01_dropped_sphere.yaml"), in rocket6.resources/scenarios: the same file from
    any directory, installed or not. A name it does not ship raises FileNotFoundError."""
    path = os.path.join(resources, "scenarios", os.fspath(name))
    if not os.path.isfile(path):
        raise FileNotFoundError(f"rocket6 ships no scenario {name!r} (in "
                                f"{os.path.join(resources, 'scenarios')})")
    return path


def _pandas():
    try:
        import pandas
    except ImportError:
        raise _needs("pandas", "to_pandas() makes a pandas DataFrame") from None
    return pandas

ScenarioError.__doc__ = (
    "A scenario, deck or option that rocket6 refuses. str(e) is the command line's one line "
    "(after 'rocket6: error: '): file:line:column: key: what was expected.")


def _yaml_value(value):
    """The --set text of a Python value: numbers exactly (repr is round-trip), booleans as
    YAML's, lists and dicts as JSON (which YAML reads), strings as they are."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value)
    return str(value)


def _overrides(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{k}={_yaml_value(v)}" for k, v in overrides.items()]
    return [str(o) for o in overrides]


class Scenario:
    """A scenario (or CADAC input deck) loaded and checked once; runs are sampled from it.

    Made by rocket6.load. Attributes: file, overrides (the --set list it was loaded with),
    master_seed (a campaign's default seed), vehicles (a deck's vehicle names), is_deck.
    """

    def __init__(self, native):
        self._native = native

    file = property(lambda self: self._native.file)
    overrides = property(lambda self: list(self._native.overrides))
    master_seed = property(lambda self: self._native.master_seed)
    vehicles = property(lambda self: list(self._native.vehicles))
    is_deck = property(lambda self: self._native.is_deck)

    def effective_yaml(self, vehicle=0):
        """scenario_effective.yaml's text: every parameter as used, the dispersed at their
        means."""
        return self._native.effective_yaml(vehicle)

    def dispersed(self, vehicle=0):
        """The dispersed keys and their means, {key: mean}."""
        return dict(self._native.dispersed(vehicle))

    def get(self, key, vehicle=0):
        """The value of a dotted key as the scenario uses it ("vehicle.payload_mass_kg",
        "vehicle.stages[0].gross_mass_kg"): scenario_effective.yaml's, defaults filled in and
        the dispersed at their means; a mapping as a dict, a list as a list. A key the
        scenario does not hold raises ScenarioError."""
        return self._native.value(key, vehicle)

    def set(self, key, value=None):
        """A new Scenario: this one loaded again with `key` set to `value`, as --set KEY=VALUE
        (the loader's checks and messages: ScenarioError). set({key: value, ...}) sets several
        at once. This Scenario is unchanged."""
        pairs = key if isinstance(key, dict) else {key: value}
        return Scenario(self._native.with_overrides(_overrides(pairs)))

    def __repr__(self):
        extra = f", overrides={self.overrides}" if self.overrides else ""
        return f"rocket6.Scenario({self.file!r}{extra})"


def load(source, overrides=None, step=None, integrator=None, lenient=False, directory=None):
    """Loads and checks a scenario; returns a Scenario.

    source: a scenario file (YAML), an original CADAC input deck (.asc), or the YAML text
    itself. A str holding a line break is YAML text; any other str (and any os.PathLike) is
    a file name, so a missing file is "scenario file not found", never parsed as YAML (give a
    one-line text with its newline: "{name: x, ...}\n").
    overrides: {"dotted.key": value} or ["dotted.key=value", ...], as --set (validated like
    the file; a value may be a distribution, {"gauss": {"mean": 1, "sigma": 0.1}}).
    step: the integration step and control period (s), as --step; integrator: "rk4",
    "heun" or "ab2", as --integrator. lenient: a deck's unknown variables are warnings.
    directory: where a YAML text's relative data files are found (default: the current one).
    Raises ScenarioError for a bad scenario, with the command line's message.
    """
    text = os.fspath(source) if isinstance(source, os.PathLike) else source
    # A line break is the one sign of text: a file name of one line may hold ':' (C:x.yaml,
    # a:b/c.yaml) and must be refused as a missing file, not read as a YAML scalar.
    is_text = not isinstance(source, os.PathLike) and "\n" in text
    native = _rocket6.load(text, is_text, directory or os.getcwd(), _overrides(overrides),
                           None if step is None else float(step), integrator, bool(lenient),
                           _DATA_DIR)
    return Scenario(native)


_TMP_PREFIXES = ("rocket6_mc_", "rocket6_sweep_")


def _remove_stale_temporaries():
    """Removes the temporary directories of mc and sweep calls (without out=) whose process was
    killed before it could remove its own: rocket6_mc_PID_* and rocket6_sweep_PID_* in
    tempfile.gettempdir() whose process PID no longer runs and whose result directory is not
    locked by a writer (the flock a campaign or sweep holds, which also spans containers
    sharing the directory)."""
    import fcntl
    import shutil
    base = tempfile.gettempdir()
    try:
        names = os.listdir(base)
    except OSError:
        return
    for name in names:
        prefix = next((p for p in _TMP_PREFIXES if name.startswith(p)), None)
        if prefix is None:
            continue
        pid = name[len(prefix):].split("_", 1)[0]
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            os.kill(int(pid), 0)
            continue  # its process still runs
        except ProcessLookupError:
            pass
        except OSError:
            continue  # another user's process: not ours to judge
        path = os.path.join(base, name)
        inner_name = "campaign" if prefix == "rocket6_mc_" else "sweep"
        inner = os.path.join(path, inner_name)
        # Only a directory this module made: a real directory (not a link) of this user's,
        # holding nothing but its result directory, which carries rocket6's marker. Anything
        # else of that name is someone's file and stays.
        try:
            st = os.lstat(path)
            if not stat.S_ISDIR(st.st_mode) or st.st_uid != os.getuid():
                continue
            held = os.listdir(path)
            if held and (held != [inner_name] or os.path.islink(inner) or
                         not os.path.isfile(os.path.join(inner, ".rocket6"))):
                continue
        except OSError:
            continue
        lock = os.path.join(inner, ".rocket6.lock")
        try:
            if os.path.exists(lock):
                fd = os.open(lock, os.O_RDONLY | os.O_NOFOLLOW)
                try:
                    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                finally:
                    os.close(fd)
        except OSError:
            continue  # locked: a writer still runs
        shutil.rmtree(path, ignore_errors=True)


def _temporary(prefix):
    """The temporary directory of a call without out=: named after this process
    (rocket6_mc_PID_...), so that one left by a killed process is found and removed by the
    next call (_remove_stale_temporaries)."""
    _remove_stale_temporaries()
    return tempfile.TemporaryDirectory(prefix=f"{prefix}{os.getpid()}_")


def _scenario(scenario):
    if isinstance(scenario, Scenario):
        return scenario
    return load(scenario)


class Result:
    """One run's outcome.

    status: "completed", "target_not_reached", "envelope_exceeded" or "failed"; exit_status:
    what `rocket6 run` would exit with; reason: why, when not completed. summary: the content
    of summary.json (a dict). events: [{"name", "time_s"[, "sequence"][, "fuel_left_kg"]},
    ...], one per happening (docs/outputs.md). warnings: lines. trajectory: {column: numpy
    array} by trajectory.csv's names, full double precision (the file shows 12 significant
    digits). out: the directory written, or None.
    """

    def __init__(self, d):
        self.status = d["status"]
        self.exit_status = d["exit_status"]
        self.reason = d["reason"]
        self.summary = json.loads(d["summary_json"])
        self.events = list(d["events"])
        self.warnings = list(d["warnings"])
        self.trajectory = dict(d["trajectory"])
        self.wall_time_s = d["wall_time_s"]
        self.out = d["out"]

    def to_pandas(self):
        """The trajectory as a pandas DataFrame (needs pandas: python3-pandas)."""
        pd = _pandas()
        return pd.DataFrame(self.trajectory)

    def __repr__(self):
        return (f"rocket6.Result(status={self.status!r}, "
                f"samples={len(self.trajectory.get('time_s', []))})")


def run(scenario, out=None, mc_run=None, seed=None, vehicle=None):
    """Flies one run of a scenario; returns a Result.

    scenario: a Scenario (or a file name, loaded with rocket6.load). The dispersed values take
    their means unless mc_run or seed is given: then it is run mc_run (default 0) of the
    campaign of master seed `seed` (default the scenario's), as `rocket6 run --mc-run K
    --seed S`. out: a directory to write as `rocket6 run --out` does (trajectory.csv,
    summary.json, scenario_effective.yaml), else nothing is written. vehicle: which of a deck's
    vehicles. Releases the GIL; Ctrl-C stops it (KeyboardInterrupt).
    """
    sc = _scenario(scenario)
    return Result(_rocket6.run(sc._native, mc_run, seed, None if out is None else os.fspath(out),
                               vehicle))


_INT_COLUMNS = {"run", "point", "runs", "completed", "not_completed", "outside_envelope", "trial",
                "feasible", "at_max", "trials"}
_TEXT_COLUMNS = {"status", "reason", "envelope_exceeded", "why", "check_status"}


def _read_table(path):
    """A runs.csv or sweep.csv as {column: numpy array}: run numbers as int64, seeds as
    uint64, text as str, numbers as float64 (empty cells NaN), parsed exactly."""
    with open(path, newline="") as f:
        return _parse_table(list(csv.reader(f)))


def _parse_table(rows):
    header, body = rows[0], rows[1:]
    cols = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in body]
        if name in _INT_COLUMNS:
            cols[name] = np.array([int(c) for c in cells], dtype=np.int64)
        elif name == "seed":
            cols[name] = np.array([int(c) for c in cells], dtype=np.uint64)
        elif name in _TEXT_COLUMNS:
            cols[name] = np.array(cells, dtype=object)
        else:
            try:
                cols[name] = np.array([float(c) if c else math.nan for c in cells],
                                      dtype=np.float64)
            except ValueError:  # a varied key with text values
                cols[name] = np.array(cells, dtype=object)
    return cols


class Campaign:
    """A Monte Carlo campaign's results, as `rocket6 mc` writes them.

    runs: runs.csv as {column: numpy array} (run, seed, status, reason, envelope_exceeded,
    BECO time, insertion errors, fuel left, envelope maxima, the drawn values, ...).
    statistics: statistics.json (a dict). master_seed, threads, wall_time_s; out: the
    campaign directory, or None when it was a temporary one.
    """

    def __init__(self, d, runs, out):
        self.runs = runs
        self.statistics = json.loads(d["statistics_json"])
        self.master_seed = d["master_seed"]
        self.threads = d["threads"]
        self.wall_time_s = d["wall_time_s"]
        self.out = out

    def to_pandas(self):
        """runs.csv as a pandas DataFrame, one row per run."""
        pd = _pandas()
        return pd.DataFrame(self.runs)

    def __repr__(self):
        return (f"rocket6.Campaign(runs={len(self.runs['run'])}, "
                f"completed={self.statistics['completed']})")


def mc(scenario, runs, seed=None, threads=0, out=None, resume=False, traces=0, progress=False):
    """A Monte Carlo campaign, as `rocket6 mc`; returns a Campaign.

    runs: how many; seed: the master seed (default the scenario's simulation.seed); run k
    flies with MixSeed(seed, k), so the results are the same on any number of threads.
    threads: 0 for all cores. out: the campaign directory (runs.csv, statistics.json,
    campaign.json, scenario_effective.yaml, traces/ of the first `traces` runs); without it,
    a temporary directory rocket6_mc_PID_* in tempfile.gettempdir(), removed afterwards (one
    left by a killed process is removed by the next mc or sweep call without out=). runs: at
    most 10^8, as the command line's --runs. resume: continue the campaign in out.
    progress: the progress line on stderr. Releases the GIL; Ctrl-C stops it after the runs
    in flight (the finished ones stay in out's runs.csv: resume=True continues).
    """
    sc = _scenario(scenario)
    with _temporary("rocket6_mc_") as tmp:
        d = os.fspath(out) if out is not None else os.path.join(tmp, "campaign")
        r = _rocket6.mc(sc._native, int(runs), seed, int(threads), d, bool(resume), int(traces),
                        bool(progress))
        table = _read_table(os.path.join(d, "runs.csv"))
    return Campaign(r, table, None if out is None else d)


class SweepTable:
    """A sweep's results: table is sweep.csv as {column: numpy array}, one entry per grid point
    (point, the varied keys, status, BECO time, insertion errors, fuel left, envelope maxima;
    with runs per point their means and sigmas). out: the sweep directory, or None; plots: the
    figures drawn (sweep_<key>.png)."""

    def __init__(self, d, table, out, plots):
        self.table = table
        self.points = d["points"]
        self.threads = d["threads"]
        self.wall_time_s = d["wall_time_s"]
        self.out = out
        self.plots = plots

    def to_pandas(self):
        """sweep.csv as a pandas DataFrame."""
        pd = _pandas()
        return pd.DataFrame(self.table)

    def __repr__(self):
        return f"rocket6.SweepTable(points={self.points})"


def _vary(key, values):
    """The --vary option of one axis: a str as written; a tuple is (start, stop, count) with a
    whole count >= 2 (anything else is refused, not read as a list of three values); a list
    (or range, or NumPy array) is the values, each one value: an element holding a comma, a
    list or a mapping is refused (the list is split at commas: vary a vector's entries,
    KEY[0]=...)."""
    def refuse(why):
        raise ScenarioError(f"--vary {key}: {why}")
    if isinstance(values, str):
        return f"{key}={values}"
    if isinstance(values, tuple):
        if len(values) != 3:
            refuse(f"a tuple is (start, stop, count), got {len(values)} items {values!r} (give a "
                   "list for a list of values)")
        start, stop, count = values
        if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 2:
            refuse(f"a tuple is (start, stop, count) with a whole count >= 2, got count "
                   f"{count!r} (give a list for a list of values)")
        for what, v in (("start", start), ("stop", stop)):
            if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
                refuse(f"a tuple is (start, stop, count) of numbers, got {what} {v!r}")
        return f"{key}={_yaml_value(float(start))}:{_yaml_value(float(stop))}:{int(count)}"
    items = []
    for v in list(values):
        if isinstance(v, (list, tuple, dict, np.ndarray)):
            refuse(f"the value {v!r} is a list or mapping: a sweep varies one number or word "
                   "per value; vary a vector's entries one by one (KEY[0]=...)")
        text = _yaml_value(v)
        if "," in text:  # the --vary list splits at every comma
            refuse(f"the value {text!r} holds a comma: each element of the list is one value, "
                   "and a value may not hold a comma")
        items.append(text)
    return f"{key}=" + ",".join(items)


def sweep(scenario, vary, runs=0, seed=None, threads=0, out=None, resume=False, plot=True,
          progress=False, max_payload=False, reserve=0.0, precision=1.0):
    """A trade study, as `rocket6 sweep`: the scenario at every point of the full factorial
    grid of `vary`; returns a SweepTable.

    vary: {key: (start, stop, count)} (count values evenly spaced, both ends included; a whole
    count >= 2), {key: [v1, v2, ...]} (each element one value: one holding a comma, a list or
    a mapping is refused; vary a vector by its entries, "initial.velocity_ned_mps[2]"), or
    {key: "START:STOP:COUNT" / "V1,V2"}; the last key varies fastest. At most 10^6 points.
    runs: 0 flies each point once with its dispersed values at their means; N > 0 flies a
    campaign of N runs per point (master seed `seed`). threads: 0 for all cores. out: the
    sweep directory (sweep.csv, sweep.json, points/ and, with plot, sweep_<key>.png); without
    it a temporary one (rocket6_sweep_PID_* in tempfile.gettempdir()), removed. out is
    checked as the command line's --out (a file, a run or campaign directory, one holding
    the user's files: ScenarioError). resume: continue the sweep in out. Ctrl-C stops it; the
    finished points stay in out's sweep.csv. max_payload: a capability map, each point the
    heaviest payload that reaches the target there (as maximum_payload, with `reserve` and
    `precision` kg; table's payload_kg, NaN where none; its figure sweep_capability.png).
    """
    sc = _scenario(scenario)
    options = [_vary(k, v) for k, v in vary.items()]
    with _temporary("rocket6_sweep_") as tmp:
        d = os.fspath(out) if out is not None else os.path.join(tmp, "sweep")
        r = _rocket6.sweep(sc._native, options, int(runs), seed, int(threads), d, bool(resume),
                           bool(progress), bool(max_payload), float(reserve), float(precision))
        table = _read_table(os.path.join(d, "sweep.csv"))
        plots = []
        if plot and out is not None:
            script = os.path.join(resources, "tools", "rocket6_sweep_plot.py")
            if _rocket6.plot(d, script) != 0:
                raise RuntimeError(f"rocket6: the sweep's plots of {d} could not be drawn")
            plots = sorted(os.path.join(d, f) for f in os.listdir(d)
                           if f.startswith("sweep_") and f.endswith(".png"))
    return SweepTable(r, table, None if out is None else d, plots)


def _read_only(a):
    a = np.asarray(a)
    a.setflags(write=False)
    return a


class Simulation:
    """One run stepped from Python, to look inside it. Everything it shows is a copy, read-only.

    Simulation(scenario, mc_run=None, seed=None, vehicle=None, record=True): the run as
    rocket6.run would fly it. step(n=1) and run_until(time_s) advance it (they return whether
    the run has ended); finish() flies it to its end. time_s, steps, done, status,
    failure_reason; state: the continuous state vector (24: r_BI_I m, v_BI_I m/s, q_IB (w, x,
    y, z), w_BI_B rad/s, the vehicle model's states, the smoothed wind, the sensed velocity);
    r_BI_I, v_BI_I, q_IB, w_BI_B: its parts. observe(): the trajectory columns now (a dict);
    plant(): the plant evaluated now (frames, geodetic position, air, air data, mass
    properties, loads, specific force, gravity; SI, angles in rad). events; trajectory(): the
    samples recorded so far by column (with record=True).
    """

    def __init__(self, scenario, mc_run=None, seed=None, vehicle=None, record=True):
        sc = _scenario(scenario)
        self._scenario = sc
        self._native = _rocket6.Simulation(sc._native, mc_run, seed, vehicle, bool(record))

    def step(self, n=1):
        """Advances n integration steps (fewer when the run ends); True once it has ended."""
        return self._native.step(int(n))

    def run_until(self, time_s):
        """Advances until the simulation time reaches time_s or the run ends."""
        return self._native.run_until(float(time_s))

    def finish(self):
        """Flies to the run's end (and records its final state, as rocket6.run does)."""
        self._native.finish()

    time_s = property(lambda self: self._native.time_s, doc="simulation time, s")
    steps = property(lambda self: self._native.steps, doc="integration steps so far")
    done = property(lambda self: self._native.done, doc="whether the run has ended")
    status = property(lambda self: self._native.status,
                      doc="'running', 'completed' or 'failed'")
    failure_reason = property(lambda self: self._native.failure_reason)
    events = property(lambda self: list(self._native.events),
                      doc="the events so far: "
                          "[{'name', 'time_s'[, 'sequence'][, 'fuel_left_kg']}]")
    state = property(lambda self: _read_only(self._native.state),
                     doc="the continuous state vector (24 numbers, SI)")
    r_BI_I = property(lambda self: self.state[0:3], doc="position wrt Earth's centre, inertial, m")
    v_BI_I = property(lambda self: self.state[3:6], doc="inertial velocity, inertial axes, m/s")
    q_IB = property(lambda self: self.state[6:10], doc="attitude quaternion (w, x, y, z)")
    w_BI_B = property(lambda self: self.state[10:13], doc="body rate wrt inertial, body, rad/s")

    def observe(self):
        """The trajectory columns at this instant, {name: value} (trajectory.csv's names)."""
        return dict(self._native.observe())

    def plant(self):
        """The plant evaluated at this instant under the inputs held now: T_DI, T_BI, lat_rad,
        lon_rad, alt_m, v_BE_D_mps, w_BE_B_radps, v_WE_D_mps, density_kgpm3, pressure_pa,
        temperature_k, speed_of_sound_mps, v_BA_B_mps, airspeed_mps, alpha_rad, beta_rad,
        alpha_total_rad, phi_aero_rad, mach, qbar_pa, mass_kg, xcg_m, roll_moi_kgm2,
        trans_moi_kgm2, f_aero_B_N, m_aero_B_Nm, f_B_N, m_B_Nm, f_sp_B_mps2, g_I_mps2."""
        return {k: (_read_only(v) if isinstance(v, np.ndarray) else v)
                for k, v in dict(self._native.plant()).items()}

    def trajectory(self):
        """The samples recorded so far, {column: numpy array}."""
        return dict(self._native.trajectory())

    def __repr__(self):
        return f"rocket6.Simulation(time_s={self.time_s}, status={self.status!r})"


def trajectory_columns():
    """trajectory.csv's column names, in order."""
    return list(_rocket6.trajectory_columns())


class PayloadSearch:
    """A maximum-payload search's result (rocket6 payload): payload_kg (None when even 0 kg
    does not reach the target), at_max (the bound itself reached it), best and check
    (payload.json's trials at the answer and at +1 %, dicts), result (payload.json as a
    dict), table (payload_search.csv as {column: numpy array}, one entry per trial), out (the
    directory, or None)."""

    def __init__(self, result, table, out):
        self.result = result
        self.payload_kg = result["payload_kg"]
        self.at_max = result.get("at_max", False)
        self.best = result.get("best")
        self.check = result.get("check")
        self.table = table
        self.out = out

    def to_pandas(self):
        """payload_search.csv as a pandas DataFrame, a row per trial in the order flown."""
        pd = _pandas()
        return pd.DataFrame(self.table)

    def __repr__(self):
        return f"rocket6.PayloadSearch(payload_kg={self.payload_kg})"


def maximum_payload(scenario, reserve=0.0, precision=1.0, max=100000.0, out=None, resume=False):
    """The heaviest vehicle.payload_mass_kg that reaches the scenario's target, as `rocket6
    payload`: each trial a run with the dispersed values at their means and its own designed
    ascent, feasible when it completes with at least `reserve` kg of fuel left; 0, 100, 200,
    400, ... kg up to `max`, then bisection to `precision` kg, then a trial at +1 %.
    Returns a PayloadSearch. out: the directory (payload_search.csv, payload.json; checked
    as --out is), resumed with resume=True; without it, nothing is written. Ctrl-C stops it.
    """
    sc = _scenario(scenario)
    d = "" if out is None else os.fspath(out)
    r = _rocket6.max_payload(sc._native, float(reserve), float(precision), float(max), d,
                             bool(resume))
    if out is None:
        result = json.loads(r["json"])
        table = _parse_table(list(csv.reader(io.StringIO(r["table"]))))
    else:
        with open(os.path.join(d, "payload.json")) as f:
            result = json.load(f)
        table = _read_table(os.path.join(d, "payload_search.csv"))
    return PayloadSearch(result, table, None if out is None else d)
