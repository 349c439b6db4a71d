#!/usr/bin/python3
"""Campaigns beyond one process, measured on this machine (issue 17; docs/cluster.md).

  throughput  full-error campaigns (slv_insertion_mc.yaml, the fast setting) on K = 1 and 2
              ranks of one thread (rocket6-mpi), and rocket6 mc on one thread: runs per
              second, parallel efficiency, CPU seconds a run
  capacity    the coordinating rank's capacity: runs made trivially short (the NESC dropped
              sphere for 10 ms), on 3 ranks; rank 0's thread CPU time and write time per row
              (campaign.json "writer") give the rows a second it can receive and write
  scale       peak memory of a campaign against its runs: full error (fast setting) at 1e3
              and 1e4 runs, short runs at 1e4 and 1e5 runs (campaign.json peak_rss_kib)
  model       from the figures above, the efficiency expected at 10, 100 and 1000 ranks
              (the function model() states it and its assumptions)

Writes bench/mpi_results.json (merging what earlier invocations measured) and prints a table.
Usage: mpi_bench.py --build build/release [--parts throughput,capacity,scale]
                    [--runs 100] [--repeats 3] [--short-runs 20000] [--scale-runs 1000,10000]
                    [--short-scale-runs 10000,100000]
"""
import argparse
import json
import os
import pathlib
import resource
import shutil
import statistics
import subprocess
import tempfile
import time

SRC = pathlib.Path(__file__).resolve().parent.parent
FULL = ["scenarios/slv_insertion_mc.yaml", "--seed", "1234", "--step", "0.005",
        "--integrator", "heun", "--quiet", "--traces", "0"]
SHORT = ["scenarios/nesc/atmos_01_dropped_sphere.yaml", "--set", "simulation.end_time_s=0.01",
         "--quiet", "--traces", "0"]
MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe"]


def campaign(cmd, out):
    """Runs one campaign; returns wall time, CPU time of all its processes, campaign.json."""
    shutil.rmtree(out, ignore_errors=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    done = subprocess.run(cmd + ["--out", str(out)], cwd=SRC)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode not in (0, 6):
        raise SystemExit(f"failed ({done.returncode}): {' '.join(cmd)}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    cj = json.loads((pathlib.Path(out) / "campaign.json").read_text())
    return wall, cpu, cj


def load_average():
    return round(os.getloadavg()[0], 2)


def throughput(build, runs, repeats, tmp):
    """Medians of `repeats` campaigns each: rocket6 mc on one thread, rocket6-mpi on 1 and 2
    ranks of one thread (launch and load included)."""
    r = {"runs": runs, "repeats": repeats, "load_average_before": load_average()}
    cases = {"rocket6_mc_1_thread": [str(build / "rocket6"), "mc"] + FULL + ["--threads", "1"]}
    for k in (1, 2):
        cases[f"mpi_{k}_ranks"] = MPIRUN + ["-n", str(k), str(build / "rocket6-mpi"), "mc"] + FULL
    walls = {name: [] for name in cases}
    cpus = {name: [] for name in cases}
    for _ in range(repeats):
        for name, cmd in cases.items():
            wall, cpu, _ = campaign(cmd + ["--runs", str(runs)], tmp / name)
            walls[name].append(wall)
            cpus[name].append(cpu)
    for name in cases:
        wall = statistics.median(walls[name])
        r[name] = {"wall_s": wall, "wall_s_all": walls[name], "runs_per_s": runs / wall,
                   "cpu_s_per_run": statistics.median(cpus[name]) / runs}
    same = all((tmp / d / f).read_bytes() == (tmp / "rocket6_mc_1_thread" / f).read_bytes()
               for d in ("mpi_1_ranks", "mpi_2_ranks") for f in ("runs.csv", "statistics.json"))
    r["identical_to_rocket6_mc"] = same
    r["efficiency_2_ranks"] = r["mpi_2_ranks"]["runs_per_s"] / (2 * r["mpi_1_ranks"]["runs_per_s"])
    # On a machine shared with other work, wall times favour more processes (they get a larger
    # share of the cores); the CPU a run costs is what the ranks add: 1 rank's over 2 ranks'.
    r["cpu_efficiency_2_ranks"] = (r["mpi_1_ranks"]["cpu_s_per_run"] /
                                   r["mpi_2_ranks"]["cpu_s_per_run"])
    r["load_average_after"] = load_average()
    return r


def capacity(build, runs, tmp):
    """Rank 0's cost a row, with runs made trivially short on 3 ranks. Its thread's CPU time
    (receiving, decoding, ordering, formatting and writing rows; the idle polls too) per row
    is what bounds it: the wait inside fsync is not, since the rows that arrive meanwhile are
    written together by the next write (rows per write grows with the load), so rank 0 keeps
    up with any rate below 1 / (CPU seconds a row)."""
    wall, cpu, cj = campaign(MPIRUN + ["-n", "3", str(build / "rocket6-mpi"), "mc"] + SHORT +
                             ["--runs", str(runs)], tmp / "short")
    w = cj["writer"]
    per_row = w["cpu_s"] / w["rows"]
    return {"runs": runs, "ranks": 3, "wall_s": wall, "rows_per_s_achieved": runs / wall,
            "cpu_s_per_run_all_ranks": cpu / runs,
            "coordinator_cpu_s": w["cpu_s"], "coordinator_write_s": w["write_s"],
            "coordinator_writes": w["writes"], "rows_per_write": w["rows"] / w["writes"],
            "fsync_write_s_each": w["write_s"] / w["writes"],
            "coordinator_s_per_row": per_row, "coordinator_rows_per_s_capacity": 1.0 / per_row,
            "load_average": load_average()}


def scale(build, full_runs, short_runs, tmp):
    out = {"full_error": [], "short": []}
    for n in full_runs:
        wall, _, cj = campaign([str(build / "rocket6"), "mc"] + FULL + ["--runs", str(n),
                                                                        "--threads", "2"],
                               tmp / "scale")
        out["full_error"].append({"runs": n, "wall_s": wall, "peak_rss_kib": cj["peak_rss_kib"],
                                  "runs_csv_bytes": (tmp / "scale" / "runs.csv").stat().st_size})
    for n in short_runs:
        wall, _, cj = campaign(MPIRUN + ["-n", "3", str(build / "rocket6-mpi"), "mc"] + SHORT +
                               ["--runs", str(n)], tmp / "scale")
        out["short"].append({"runs": n, "ranks": 3, "wall_s": wall,
                             "peak_rss_kib_rank0": cj["peak_rss_kib"],
                             "runs_csv_bytes": (tmp / "scale" / "runs.csv").stat().st_size})
    return out


def startup(build, tmp):
    """Wall time of a one-run campaign on 2 ranks, less that run: launch, load, finish."""
    wall, _, _ = campaign(MPIRUN + ["-n", "2", str(build / "rocket6-mpi"), "mc"] + FULL +
                          ["--runs", "1"], tmp / "one")
    return wall


def model(res):
    """The efficiency expected at K ranks of T = 1 thread for a campaign of N full-error runs,
    as the product of three factors (assumptions: the workers' cores as fast as this one's, a
    message to rank 0 and back well under a run's time, writes on a filesystem as fast as this
    one's):
      coordinator  min(1, t / (K T c)): K T threads make K T / t rows a second, rank 0 takes
                   1 / c (t: CPU seconds a run; c: rank 0's CPU seconds a row, capacity())
      tail         1 / (1 + (T + 1) K / N): a rank holds up to 2 T + 2 runs, so when the last
                   run is handed out the ranks still have 0 .. (2 + 2/T) t to fly, on
                   average (1 + 1/T) t idle each, against N t / (K T) of flight
      start-up     W / (W + s), W = N t / (K T): launch, load and finish, s seconds
    """
    t = res["throughput"]["mpi_1_ranks"]["cpu_s_per_run"]
    c = res["capacity"]["coordinator_s_per_row"]
    s = max(0.0, res.get("startup_s", 0.0) - t)
    out = {"t_run_s": t, "c_row_s": c, "startup_s": s, "ranks_saturating_rank0": t / c}
    for n in (10_000, 100_000, 1_000_000):
        for k in (10, 100, 1000):
            w = n * t / k
            e = min(1.0, t / (k * c)) / (1.0 + 2.0 * k / n) * w / (w + s)
            out[f"N={n},K={k}"] = round(e, 4)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--parts", default="throughput,capacity,scale")
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--short-runs", type=int, default=20000)
    ap.add_argument("--scale-runs", default="1000,10000")
    ap.add_argument("--short-scale-runs", default="10000,100000")
    args = ap.parse_args()
    build = (SRC / args.build).resolve()
    results_file = SRC / "bench" / "mpi_results.json"
    res = json.loads(results_file.read_text()) if results_file.exists() else {}
    parts = args.parts.split(",")
    with tempfile.TemporaryDirectory() as d:
        tmp = pathlib.Path(d)
        if "throughput" in parts:
            res["throughput"] = throughput(build, args.runs, args.repeats, tmp)
            res["startup_s"] = startup(build, tmp)
        if "capacity" in parts:
            res["capacity"] = capacity(build, args.short_runs, tmp)
        if "scale" in parts:
            res["scale"] = scale(build, [int(x) for x in args.scale_runs.split(",")],
                                 [int(x) for x in args.short_scale_runs.split(",")], tmp)
    if "throughput" in res and "capacity" in res:
        res["model"] = model(res)
    res["machine"] = {"cores": os.cpu_count()}
    results_file.write_text(json.dumps(res, indent=2) + "\n")
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
