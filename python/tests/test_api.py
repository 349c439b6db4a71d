"""The Python module against the command line: the same run bit for bit, the same campaign,
the same error messages; Ctrl-C, memory over many runs, the stepped simulation."""
import csv
import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import rocket6
from conftest import EXE, FAST, SRC, cli

IDEAL = "scenarios/slv_insertion_ideal.yaml"
MC = "scenarios/slv_insertion_mc.yaml"


def without_wall_time(summary):
    s = dict(summary)
    s.pop("wall_time_s")
    s.pop("peak_rss_kib")  # of the process: Python holds more than the command
    return s


def read_csv_text(path):
    with open(path, newline="") as f:
        return list(csv.reader(f))


def test_run_equals_cli_bit_for_bit(tmp_path):
    cli("run", IDEAL, *FAST, "--out", str(tmp_path / "cli"), "--quiet")
    sc = rocket6.load(IDEAL, step=0.005, integrator="heun")
    written = rocket6.run(sc, out=tmp_path / "py")
    memory = rocket6.run(sc)
    assert memory.out is None and written.out == str(tmp_path / "py")
    # The files: byte for byte (summary.json but its wall time).
    for name in ["trajectory.csv", "scenario_effective.yaml"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    py_summary = json.loads((tmp_path / "py" / "summary.json").read_text())
    assert without_wall_time(py_summary) == without_wall_time(cli_summary)
    # In memory: the same summary, and the trajectory the file shows (12 significant digits,
    # as trajectory.csv) from arrays of full precision.
    assert without_wall_time(memory.summary) == without_wall_time(cli_summary)
    assert without_wall_time(written.summary) == without_wall_time(cli_summary)
    rows = read_csv_text(tmp_path / "cli" / "trajectory.csv")
    header, body = rows[0], rows[1:]
    assert header == rocket6.trajectory_columns() == list(memory.trajectory)
    for j, name in enumerate(header):
        column = memory.trajectory[name]
        assert column.dtype == np.float64 and len(column) == len(body)
        assert ["%.12g" % v for v in column] == [r[j] for r in body], name
        assert np.array_equal(column, written.trajectory[name]), name
    assert memory.status == "completed" and memory.exit_status == 0
    # The same events, one per happening, with the sequence entries they stand for.
    assert [(e["name"], e.get("sequence")) for e in memory.events] == \
        [(e["name"], e.get("sequence")) for e in cli_summary["events"]]
    assert ("burnout_stage1", "stage1_burnout") in [(e["name"], e.get("sequence"))
                                                    for e in memory.events]
    assert memory.summary["insertion"]["beco_time_s"] == cli_summary["insertion"]["beco_time_s"]


def test_to_pandas(tmp_path):
    pd = pytest.importorskip("pandas")
    r = rocket6.run(rocket6.load(IDEAL, step=0.005, integrator="heun",
                                 overrides={"simulation.end_time_s": 20.0}))
    df = r.to_pandas()
    assert list(df.columns) == rocket6.trajectory_columns()
    assert df["time_s"].iloc[-1] == pytest.approx(20.0)
    assert np.array_equal(df["alt_m"].to_numpy(), r.trajectory["alt_m"])
    assert isinstance(df, pd.DataFrame)


def test_overrides_and_text_source(tmp_path):
    text = open(IDEAL).read()
    # The same scenario from its text (data files found from directory=).
    a = rocket6.load(text, directory="scenarios", overrides={"simulation.end_time_s": 30.0},
                     step=0.005)
    b = rocket6.load(IDEAL, overrides=["simulation.end_time_s=30"], step=0.005)
    ra, rb = rocket6.run(a), rocket6.run(b)
    assert a.file == "<string>" and b.file == IDEAL
    assert a.overrides == ["simulation.step_s=0.005", "simulation.end_time_s=30.0"]
    assert np.array_equal(ra.trajectory["alt_m"], rb.trajectory["alt_m"])
    assert ra.summary["final"] == rb.summary["final"]


def test_mc_equals_cli_runs_csv(tmp_path):
    pd = pytest.importorskip("pandas")
    args = ["--runs", "6", "--seed", "7", "--threads", "2", "--traces", "1", *FAST]
    cli("mc", MC, *args, "--out", str(tmp_path / "cli"), "--quiet", "--no-plots",
        check=False)
    sc = rocket6.load(MC, step=0.005, integrator="heun")
    written = rocket6.mc(sc, runs=6, seed=7, threads=2, out=tmp_path / "py", traces=1)
    temporary = rocket6.mc(sc, runs=6, seed=7, threads=1)
    assert temporary.out is None
    for name in ["runs.csv", "statistics.json", "traces/run_0.csv", "scenario_effective.yaml"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    stats = json.loads((tmp_path / "cli" / "statistics.json").read_text())
    assert written.statistics == stats and temporary.statistics == stats
    # The runs table, exactly as runs.csv holds it, on 1 thread and on 2.
    expected = pd.read_csv(tmp_path / "cli" / "runs.csv", float_precision="round_trip",
                           keep_default_na=False, na_values=[""])
    for c in [written, temporary]:
        df = c.to_pandas()
        assert list(df.columns) == list(expected.columns)
        assert list(df["run"]) == list(range(6))
        assert [int(s) for s in df["seed"]] == [int(s) for s in expected["seed"]]
        assert list(df["status"]) == list(expected["status"])
        for name in df.columns:
            if df[name].dtype == np.float64:
                np.testing.assert_array_equal(df[name].to_numpy(),
                                              pd.to_numeric(expected[name]).to_numpy(), name)
    assert c.master_seed == 7


def cli_error(args):
    p = cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rocket6: error: ")
    return lines[0][len("rocket6: error: "):]


@pytest.mark.parametrize("case", ["01_unknown_key", "05_wrong_type_bool", "20_missing_required_key",
                                  "27_missing_data_file", "44_duplicate_key",
                                  "45_key_with_newline", "60_set_bad_value", "64_set_bad_index"])
def test_errors_are_the_cli_message(case):
    d = f"tests/bad_inputs/{case}"
    lines = open(f"{d}/args").read() if os.path.exists(f"{d}/args") else "run\n@CASE@/scenario.yaml"
    args = [a.replace("@CASE@", d) for a in lines.split("\n") if a]
    assert args[0] == "run"
    scenario, sets = args[1], [args[i + 1] for i, a in enumerate(args) if a == "--set"]
    message = cli_error(args)
    with pytest.raises(rocket6.ScenarioError) as e:
        rocket6.load(scenario, overrides=sets)
    assert str(e.value) == message
    assert isinstance(e.value, ValueError)


def test_error_of_a_missing_file_and_an_option():
    message = cli_error(["run", "scenarios/no_such.yaml"])
    with pytest.raises(rocket6.ScenarioError) as e:
        rocket6.load("scenarios/no_such.yaml")
    assert str(e.value) == message
    with pytest.raises(rocket6.ScenarioError) as e:
        rocket6.load(IDEAL, overrides={"guidance.target.radius_m": "far"})
    assert str(e.value) == cli_error(["run", IDEAL, "--set", "guidance.target.radius_m=far"])
    # A scenario given as text is named <string> in its messages.
    with pytest.raises(rocket6.ScenarioError, match="^<string>:2:44: simulation.bogus: unknown"):
        rocket6.load("name: x\nsimulation: {step_s: 0.001, end_time_s: 1, bogus: 2}\n")


def test_ctrl_c_interrupts_a_long_campaign(tmp_path):
    out = tmp_path / "mc"
    script = textwrap.dedent(f"""
        import sys, time
        import rocket6
        sc = rocket6.load({MC!r}, step=0.005, integrator="heun")
        print("started", flush=True)
        try:
            rocket6.mc(sc, runs=5000, seed=3, threads=2, out={str(out)!r})
        except KeyboardInterrupt:
            print("interrupted", time.monotonic(), flush=True)
            sys.exit(0)
        print("finished", flush=True)
        sys.exit(1)
    """)
    p = subprocess.Popen([sys.executable, "-c", script], cwd=SRC, stdout=subprocess.PIPE,
                         text=True, env=os.environ)
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.5)
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    try:
        stdout, _ = p.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        p.kill()
        raise AssertionError("Ctrl-C did not stop the campaign within 20 s")
    assert p.returncode == 0, stdout
    word, when = stdout.split()
    assert word == "interrupted" and float(when) - sent < 3.0  # the runs in flight, then out
    # The finished runs are kept in order: runs.csv resumes, and the resumed campaign is the
    # command line's uninterrupted one.
    rows = read_csv_text(out / "runs.csv")[1:]
    assert 0 < len(rows) < 5000
    assert [int(r[0]) for r in rows] == list(range(len(rows)))
    n = len(rows) + 3
    rocket6.mc(rocket6.load(MC, step=0.005, integrator="heun"), runs=n, seed=3, threads=2,
               out=out, resume=True)
    cli("mc", MC, "--runs", str(n), "--seed", "3", "--threads", "2", *FAST, "--traces", "0",
        "--quiet", "--no-plots", "--out", str(tmp_path / "cli"), check=False)
    assert (out / "runs.csv").read_bytes() == (tmp_path / "cli" / "runs.csv").read_bytes()


def resident_kib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise AssertionError("no VmRSS")


def test_memory_does_not_grow_over_1000_runs():
    # 2 s of flight at the scenario's 1 ms step: the whole machinery, a few ms a run.
    sc = rocket6.load(IDEAL, overrides={"simulation.end_time_s": 2.0})
    first = rocket6.run(sc)
    for _ in range(99):
        rocket6.run(sc)
    before = resident_kib()
    for _ in range(900):
        r = rocket6.run(sc)
    after = resident_kib()
    assert r.summary["final"] == first.summary["final"] and len(r.trajectory["time_s"]) == 21
    # A leak of one trajectory (21 x 83 doubles, 14 KiB) a run would be 12 MiB.
    assert after - before < 2048, (before, after)


def test_simulation_steps_what_run_flies():
    sc = rocket6.load(IDEAL, step=0.005, integrator="heun")
    sim = rocket6.Simulation(sc)
    assert sim.status == "running" and sim.time_s == 0.0
    assert not sim.run_until(10.0)
    assert sim.time_s == pytest.approx(10.0) and sim.steps == 2000
    o, p = sim.observe(), sim.plant()
    assert p["qbar_pa"] == o["qbar_pa"] and p["mach"] == o["mach"]
    assert p["alt_m"] == o["alt_m"] and p["mass_kg"] == o["mass_kg"]
    assert p["T_BI"].shape == (3, 3)
    np.testing.assert_allclose(p["T_BI"] @ p["T_BI"].T, np.eye(3), atol=1e-12)
    assert np.linalg.norm(sim.q_IB) == pytest.approx(1.0, abs=1e-12)
    assert np.linalg.norm(sim.r_BI_I) > 6.3e6
    with pytest.raises(ValueError):
        sim.state[0] = 0.0  # read-only
    sim.step(5)
    assert sim.steps == 2005
    sim.finish()
    r = rocket6.run(sc)
    assert sim.done and sim.status == "completed"
    assert sim.events == r.events
    traj = sim.trajectory()
    for name in ["time_s", "alt_m", "dvbi_mps", "alpha_total_deg"]:
        assert np.array_equal(traj[name], r.trajectory[name]), name


def test_version_is_the_commands():
    out = cli("--version").stdout.strip()
    assert out == f"rocket6 {rocket6.__version__}"
    assert rocket6.__version__.count(".") == 2
