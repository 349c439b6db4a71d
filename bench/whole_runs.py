#!/usr/bin/python3
"""Whole-process benchmarks of rocket6 (issue 8).

Each figure comes from running `rocket6` as a whole process, as a user does, with its normal
outputs (trajectory.csv, summary.json, scenario_effective.yaml; for campaigns runs.csv,
statistics.json and the traces):

  runs        the ideal and the full-error insertion, N times each, at the scenarios' 1 ms
              (RK4), at a 5 ms step with RK4 (--step 0.005: integration step and control
              period 5 ms) and at the fast setting (--step 0.005 --integrator heun): wall and
              user CPU time (median, min, max), simulated seconds per wall second, peak RSS,
              and the insertion errors from summary.json (identical in every repeat: checked);
  step_study  the ideal insertion with each integrator (rk4, heun) at integration and
              control steps of 1, 2, 2.5, 5 and 10 ms (guidance stays at 10 ms and recording at
              0.1 s, whole multiples of each), each also from a launch altitude 0.5 m lower
              and higher (how robust the errors are to a small change of the path): errors
              and time;
  mc          campaigns of the full-error insertion at the fast setting on 1 and 2 threads:
              runs per second and parallel efficiency (t1 / t2) / 2;
  memory      peak RSS of campaigns of two sizes (short runs), to show that it does not grow
              with the number of runs.

Times are the child's own, from os.wait4 (rusage of that one process); peak RSS is the one
rocket6 reports of itself (VmHWM, in summary.json and campaign.json: wait4's figure would count
this Python's pages at the fork too). A first run of each scenario, not counted, warms the
file cache.

    bench/whole_runs.py --rocket6 build/bench/rocket6 [--repeats 7] [--mc-runs 20] [--out F]
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IDEAL = "scenarios/slv_insertion_ideal.yaml"
FULL = "scenarios/slv_insertion.yaml"
# What --step 0.005 sets: the control period follows the step.
STEP_5MS = ("simulation.step_s=0.005",)
# The fast setting, --step 0.005 --integrator heun (docs/performance.md).
FAST = STEP_5MS + ("simulation.integrator=heun",)


def spread(values):
    """Median, min, max (and the values) of a list of numbers."""
    return {
        "median": statistics.median(values),
        "min": min(values),
        "max": max(values),
        "n": len(values),
        "values": values,
    }


def run_process(argv, cwd=ROOT, ok_codes=(0,)):
    """Runs argv in cwd to completion; returns wall (s), user and system CPU (s), peak RSS
    (KiB). Exits naming the command when its status is not one of ok_codes."""
    t0 = time.perf_counter()
    p = subprocess.Popen(argv, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    # wait4 gives this child's own rusage (RUSAGE_CHILDREN would mix all children's peaks).
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    err = p.stderr.read().decode(errors="replace")
    p.stderr.close()
    if p.returncode not in ok_codes:
        sys.exit(f"whole_runs: {' '.join(argv)} exited {p.returncode}: {err.strip()[-400:]}")
    return {"wall_s": wall, "user_s": ru.ru_utime, "sys_s": ru.ru_stime, "rss_kib": ru.ru_maxrss}


def load():
    return list(os.getloadavg())


def fly(rocket6, scenario, out_dir, sets):
    argv = [rocket6, "run", scenario, "--out", out_dir]
    for s in sets:
        argv += ["--set", s]
    return run_process(argv)


def insertion_of(out_dir):
    with open(os.path.join(out_dir, "summary.json")) as f:
        summary = json.load(f)
    ins = summary.get("insertion") or {}
    return {
        "status": summary["status"],
        "steps": summary["steps"],
        "step_s": summary["step_s"],
        "sim_time_s": summary["events"][-1]["time_s"],
        "beco_time_s": ins.get("beco_time_s"),
        "radius_error_m": ins.get("radius_error_m"),
        "speed_error_mps": ins.get("speed_error_mps"),
        "flight_path_angle_error_deg": ins.get("flight_path_angle_error_deg"),
        "internal_wall_time_s": summary.get("wall_time_s"),
        "peak_rss_kib": summary.get("peak_rss_kib"),
    }


def repeat_runs(rocket6, scenario, scratch, repeats, sets=()):
    """repeats whole runs of scenario (after one uncounted warm-up)."""
    out_dir = os.path.join(scratch, "run")
    fly(rocket6, scenario, out_dir, sets)
    samples, ins = [], None
    load0 = load()
    for _ in range(repeats):
        shutil.rmtree(out_dir, ignore_errors=True)
        samples.append(fly(rocket6, scenario, out_dir, sets))
        this = insertion_of(out_dir)
        this.pop("internal_wall_time_s")
        # The process's own peak (VmHWM): wait4's ru_maxrss would count this Python's pages
        # at the fork as well.
        samples[-1]["rss_kib"] = this.pop("peak_rss_kib")
        if ins is not None and this != ins:
            sys.exit(f"whole_runs: {scenario} gave different results between repeats")
        ins = this
    result = {
        "scenario": scenario,
        "sets": list(sets),
        "load_avg_start": load0,
        "load_avg_end": load(),
        "wall_s": spread([s["wall_s"] for s in samples]),
        "user_s": spread([s["user_s"] for s in samples]),
        "sys_s": spread([s["sys_s"] for s in samples]),
        "peak_rss_kib": spread([s["rss_kib"] for s in samples]),
        "insertion": ins,
    }
    result["sim_s_per_wall_s"] = spread([ins["sim_time_s"] / s["wall_s"] for s in samples])
    return result


def campaign(rocket6, scratch, runs, threads, sets=()):
    out_dir = os.path.join(scratch, f"mc_{runs}_{threads}")
    shutil.rmtree(out_dir, ignore_errors=True)  # an existing runs.csv is refused
    argv = [rocket6, "mc", FULL, "--runs", str(runs), "--threads", str(threads), "--out", out_dir,
            "--quiet"]
    for s in sets:
        argv += ["--set", s]
    r = run_process(argv)
    with open(os.path.join(out_dir, "campaign.json")) as f:
        cj = json.load(f)
    r["internal_wall_time_s"] = cj.get("wall_time_s")
    r["rss_kib"] = cj.get("peak_rss_kib")  # the process's own peak (see repeat_runs)
    shutil.rmtree(out_dir, ignore_errors=True)
    return r


def mc_throughput(rocket6, scratch, runs, repeats):
    out = {"scenario": FULL, "sets": list(FAST), "runs": runs, "load_avg_start": load()}
    walls = {}
    # One thread and two in turn, so that a change of the machine's load during the
    # measurement falls on both alike.
    by_threads = {1: [], 2: []}
    for _ in range(repeats):
        for threads in (1, 2):
            by_threads[threads].append(campaign(rocket6, scratch, runs, threads, FAST))
    for threads in (1, 2):
        samples = by_threads[threads]
        w = [s["wall_s"] for s in samples]
        walls[threads] = statistics.median(w)
        out[f"threads_{threads}"] = {
            "wall_s": spread(w),
            "user_s": spread([s["user_s"] for s in samples]),
            "runs_per_s": spread([runs / x for x in w]),
            "peak_rss_kib": spread([s["rss_kib"] for s in samples]),
        }
    out["parallel_efficiency"] = (walls[1] / walls[2]) / 2.0
    out["load_avg_end"] = load()
    return out


def memory(rocket6, scratch, small, large, end_time_s):
    """Peak RSS of a campaign of `small` and of `large` runs of end_time_s each, 2 threads."""
    sets = [f"simulation.end_time_s={end_time_s}"]
    out = {"scenario": FULL, "sets": sets, "threads": 2, "load_avg_start": load()}
    for n in (small, large):
        r = campaign(rocket6, scratch, n, 2, sets)
        out[f"runs_{n}"] = {"peak_rss_kib": r["rss_kib"], "wall_s": r["wall_s"]}
    out["rss_growth_kib"] = out[f"runs_{large}"]["peak_rss_kib"] - out[f"runs_{small}"]["peak_rss_kib"]
    out["load_avg_end"] = load()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rocket6", default=os.path.join(ROOT, "build/bench/rocket6"))
    ap.add_argument("--repeats", type=int, default=7, help="whole runs per scenario")
    ap.add_argument("--step-repeats", type=int, default=3, help="runs per step size")
    ap.add_argument("--steps", default="0.001,0.002,0.0025,0.005,0.01",
                    help="step sizes of the study, s")
    ap.add_argument("--mc-runs", type=int, default=20, help="runs per throughput campaign")
    ap.add_argument("--mc-repeats", type=int, default=3, help="campaigns per thread count")
    ap.add_argument("--rss-runs", default="20,200", help="campaign sizes of the memory figure")
    ap.add_argument("--rss-end-time", type=float, default=20.0, help="their run length, s")
    ap.add_argument("--only", default="runs,step_study,mc,memory", help="sections to run")
    ap.add_argument("--out", help="write the figures here (JSON); default: stdout")
    args = ap.parse_args()

    rocket6 = os.path.abspath(args.rocket6)
    sections = args.only.split(",")
    results = {}
    scratch = tempfile.mkdtemp(prefix="rocket6_bench_")
    try:
        if "runs" in sections:
            results["runs"] = {
                "ideal": repeat_runs(rocket6, IDEAL, scratch, args.repeats),
                "ideal_5ms_rk4": repeat_runs(rocket6, IDEAL, scratch, args.repeats, STEP_5MS),
                "ideal_fast": repeat_runs(rocket6, IDEAL, scratch, args.repeats, FAST),
                "full_errors": repeat_runs(rocket6, FULL, scratch, args.repeats),
                "full_errors_5ms_rk4": repeat_runs(rocket6, FULL, scratch, args.repeats,
                                                   STEP_5MS),
                "full_errors_fast": repeat_runs(rocket6, FULL, scratch, args.repeats, FAST),
            }
        if "step_study" in sections:
            study = []
            for method in ("rk4", "heun"):
                for h in args.steps.split(","):
                    sets = [f"simulation.step_s={h}", f"simulation.integrator={method}"]
                    r = repeat_runs(rocket6, IDEAL, scratch, args.step_repeats, sets)
                    r["step_s"] = float(h)
                    r["integrator"] = method
                    # The same step from a launch altitude 0.5 m off (once each): the spread
                    # of the errors under a small change of the path.
                    r["perturbed"] = []
                    for alt in (99.5, 100.5):
                        p = repeat_runs(rocket6, IDEAL, scratch, 1,
                                        sets + [f"initial.alt_m={alt}"])
                        r["perturbed"].append({"alt_m": alt, "insertion": p["insertion"]})
                    study.append(r)
            results["step_study"] = study
        if "mc" in sections:
            results["mc"] = mc_throughput(rocket6, scratch, args.mc_runs, args.mc_repeats)
        if "memory" in sections:
            small, large = (int(x) for x in args.rss_runs.split(","))
            results["memory"] = memory(rocket6, scratch, small, large, args.rss_end_time)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)

    text = json.dumps(results, indent=2)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text + "\n")
    else:
        print(text)


if __name__ == "__main__":
    main()
