"""The Python module keeps the command line's promise (issue 28): rocket6.sweep's output place
and resume refuse as `rocket6 sweep` does (the same message, as ScenarioError), its axes mean
what the docstring says, rocket6.mc caps its runs as --runs does, a killed call's temporary
directory is removed by the next call, one Simulation stepped from several threads stays
whole, and a one-line string is a file name."""
import hashlib
import os
import signal
import subprocess
import sys
import tempfile
import textwrap
import threading
import time

import numpy as np
import pytest

import rocket6
from conftest import FAST, SRC, cli

IDEAL = "scenarios/slv_insertion_ideal.yaml"
MC = "scenarios/slv_insertion_mc.yaml"
PAYLOAD = "vehicle.payload_mass_kg"


def tree(d):
    """Every path under d with its bytes' hash: what 'unchanged' means."""
    out = {}
    for root, dirs, files in os.walk(d):
        for name in dirs + files:
            p = os.path.join(root, name)
            out[os.path.relpath(p, d)] = (
                hashlib.sha256(open(p, "rb").read()).hexdigest() if os.path.isfile(p) else "dir")
    return out


def cli_message(*args):
    p = cli(*args, check=False)
    assert p.returncode == 2 and len(p.stderr.splitlines()) == 1, p.stderr
    return p.stderr.strip()[len("rocket6: error: "):]


@pytest.fixture(scope="module")
def ideal():
    # Module-scoped, so made before the autouse chdir into the source tree: the full path.
    return rocket6.load(os.path.join(SRC, IDEAL), step=0.005, integrator="heun")


def refused_like_cli(ideal, out, **kwargs):
    """rocket6.sweep into out is refused with the command line's message, out unchanged."""
    before = tree(out) if os.path.isdir(out) else open(out, "rb").read()
    args = ["sweep", IDEAL, *FAST, "--vary", f"{PAYLOAD}=0:100:2", "--out", str(out)]
    if kwargs.get("resume"):
        args.append("--resume")
    message = cli_message(*args)
    with pytest.raises(rocket6.ScenarioError) as e:
        rocket6.sweep(ideal, {PAYLOAD: (0, 100, 2)}, out=out, plot=False, **kwargs)
    assert str(e.value) == message
    assert before == (tree(out) if os.path.isdir(out) else open(out, "rb").read())
    return message


def test_sweep_out_a_regular_file(ideal, tmp_path):
    f = tmp_path / "s4file"
    f.write_text("keep me\n")
    message = refused_like_cli(ideal, f)
    assert message.startswith(f"{f}: is a regular file, not an output directory")


def test_sweep_refuses_a_users_sweep_json(ideal, tmp_path):
    d = tmp_path / "s1"
    d.mkdir()
    (d / "sweep.json").write_text('{"mine":1}\n')
    assert "rocket6 did not write it" in refused_like_cli(ideal, d)


def test_resume_never_truncates_a_one_line_table(ideal, tmp_path):
    d = tmp_path / "s6"
    d.mkdir()
    (d / "sweep.csv").write_bytes(b"point,mydata")
    message = refused_like_cli(ideal, d, resume=True)
    assert message.startswith(f"{d}/sweep.csv:1: its header differs")


def test_sweep_refuses_a_campaign(ideal, tmp_path):
    rocket6.mc(MC, runs=1, seed=3, out=tmp_path / "camp")
    assert "is a Monte Carlo campaign ('rocket6 mc'), not a sweep" in refused_like_cli(
        ideal, tmp_path / "camp")


def test_a_range_tuple_has_a_whole_count_of_two_or_more(ideal, tmp_path):
    with pytest.raises(rocket6.ScenarioError, match=r"whole count >= 2, got count 2.5"):
        rocket6.sweep(ideal, {PAYLOAD: (0, 100, 2.5)})
    with pytest.raises(rocket6.ScenarioError, match=r"whole count >= 2, got count 1 "):
        rocket6.sweep(ideal, {PAYLOAD: (0, 100, 1)})
    with pytest.raises(rocket6.ScenarioError, match=r"COUNT '1' is not a whole number in \[2,"):
        rocket6.sweep(ideal, {PAYLOAD: "0:100:1"})
    with pytest.raises(rocket6.ScenarioError, match=r"a tuple is \(start, stop, count\)"):
        rocket6.sweep(ideal, {PAYLOAD: (0, 100)})
    s = rocket6.sweep(ideal, {PAYLOAD: (0, 100, 2)}, threads=2)
    assert list(s.table["point"]) == [0, 1]
    assert list(s.table[PAYLOAD]) == [0.0, 100.0]


def test_a_list_element_is_one_value(ideal):
    with pytest.raises(rocket6.ScenarioError, match=r"the value 'a,b' holds a comma"):
        rocket6.sweep(ideal, {"name": ["a,b"]})
    with pytest.raises(rocket6.ScenarioError,
                       match=r"is a list or mapping: .*vary a vector's entries one by one"):
        rocket6.sweep(ideal, {"initial.velocity_ned_mps": [[0, 0, 0], [0, 0, 1]]})
    # The way that works: the vector's entry.
    s = rocket6.sweep(ideal, {"initial.velocity_ned_mps[2]": [-1, -2]}, threads=2)
    assert list(s.table["initial.velocity_ned_mps[2]"]) == [-1.0, -2.0]


def test_mc_runs_capped_as_the_cli(ideal, tmp_path):
    message = cli_message("mc", MC, "--runs", "1000000000", "--out", "/nonexistent/x")
    # out= a regular file: were the cap lost, the call would be refused for the file at once
    # (another message) instead of flying 10^9 runs.
    (tmp_path / "afile").write_text("x\n")
    with pytest.raises(rocket6.ScenarioError) as e:
        rocket6.mc(MC, runs=10**9, out=tmp_path / "afile")
    assert str(e.value) == message == "--runs: Value 1000000000 not in range 1 to 100000000"
    with pytest.raises(rocket6.ScenarioError, match="^--runs: Value 1000000000 not in range 1 to"):
        rocket6.sweep(ideal, {PAYLOAD: [0, 1]}, runs=10**9, out=tmp_path / "afile")


def test_a_killed_calls_temporary_directory_is_removed_by_the_next(tmp_path, monkeypatch):
    script = textwrap.dedent(f"""
        import rocket6
        sc = rocket6.load({MC!r}, step=0.005, integrator="heun")
        rocket6.mc(sc, runs=5000, seed=3, threads=1)
    """)
    env = dict(os.environ, TMPDIR=str(tmp_path))
    child = subprocess.Popen([sys.executable, "-c", script], cwd=SRC, env=env)
    try:
        deadline = time.time() + 60
        while time.time() < deadline:
            left = [n for n in os.listdir(tmp_path) if n.startswith("rocket6_mc_")]
            if left and os.path.exists(tmp_path / left[0] / "campaign" / "runs.csv"):
                break
            time.sleep(0.05)
        assert left == [f for f in left if f.startswith(f"rocket6_mc_{child.pid}_")], left
        child.send_signal(signal.SIGKILL)
        child.wait()
    finally:
        if child.poll() is None:
            child.kill()
    assert os.path.isdir(tmp_path / left[0])  # left by the killed process
    # A user's directory of a look-alike name (a dead process's number, but not what the module
    # makes: a file of the user's in it) is not the module's to remove.
    mine = tmp_path / "rocket6_mc_4194000_mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me\n")
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    rocket6.mc(MC, runs=1, seed=3)
    assert [n for n in os.listdir(tmp_path) if n.startswith("rocket6_")] == [mine.name]
    assert (mine / "notes.txt").read_text() == "keep me\n"


def test_a_simulation_stepped_from_four_threads_stays_whole(ideal):
    threaded = rocket6.Simulation(ideal, record=True)
    errors = []

    def worker():
        try:
            for _ in range(50):
                threaded.step(20)
                threaded.state, threaded.time_s, threaded.observe()
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=worker) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    # The calls ran one after the other: the same state as 4 x 50 x 20 steps on one thread.
    serial = rocket6.Simulation(ideal, record=True)
    serial.step(4 * 50 * 20)
    assert threaded.steps == serial.steps == 4000
    np.testing.assert_array_equal(threaded.state, serial.state)
    np.testing.assert_array_equal(threaded.trajectory()["alt_m"], serial.trajectory()["alt_m"])


def test_a_one_line_string_is_a_file_name():
    message = cli_message("run", "C:nope.yaml")
    with pytest.raises(rocket6.ScenarioError) as e:
        rocket6.load("C:nope.yaml")
    assert str(e.value) == message and "not found" in message
    # A line break makes it text.
    with pytest.raises(rocket6.ScenarioError, match="^<string>:1:1: "):
        rocket6.load("C:nope.yaml\n")
