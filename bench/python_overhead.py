#!/usr/bin/python3
"""The overhead of a Python run against the command line's, same scenario, medians.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_overhead.py [--build DIR]
        [--repeats N] [SCENARIO]

Interleaved, so that a busy machine slows every variant alike; each line is the median of N:
  cli            rocket6 run SCENARIO --out DIR --quiet (a whole process: load, fly, write)
  py load+run    rocket6.run(rocket6.load(SCENARIO)): in memory, nothing written
  py run         rocket6.run(sc) of a scenario loaded once
  py run out=    rocket6.run(sc, out=DIR): the files the command writes
both at the scenarios' 1 ms RK4 and at the fast 5 ms Heun.
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import rocket6


def timed(f):
    t0 = time.perf_counter()
    f()
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario", nargs="?", default="scenarios/slv_insertion_ideal.yaml")
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--repeats", type=int, default=15)
    a = ap.parse_args()
    exe = os.path.join(a.build, "rocket6")
    tmp = tempfile.mkdtemp(prefix="rocket6_overhead_")
    for label, fast in [("1 ms RK4", []), ("5 ms Heun", ["--step", "0.005", "--integrator", "heun"])]:
        kw = {"step": 0.005, "integrator": "heun"} if fast else {}
        sc = rocket6.load(a.scenario, **kw)
        variants = {
            "cli": lambda: subprocess.run([exe, "run", a.scenario, *fast, "--out",
                                           os.path.join(tmp, "cli"), "--quiet"], check=True),
            "py load+run": lambda: rocket6.run(rocket6.load(a.scenario, **kw)),
            "py run": lambda: rocket6.run(sc),
            "py run out=": lambda: rocket6.run(sc, out=os.path.join(tmp, "py")),
        }
        times = {k: [] for k in variants}
        for k, f in variants.items():  # warm up
            f()
        for _ in range(a.repeats):
            for k, f in variants.items():
                times[k].append(timed(f))
        cli = statistics.median(times["cli"])
        print(f"{a.scenario}, {label}: medians of {a.repeats}")
        for k, t in times.items():
            m = statistics.median(t)
            print(f"  {k:<12} {m * 1e3:8.1f} ms  ({m / cli:5.2f} x the command line)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
