#!/usr/bin/python3
"""`make bench`: the micro benchmarks and the whole-process figures, into bench/results.json.

Runs rocket6_bench (Google Benchmark, repetitions with aggregates, JSON), then
bench/whole_runs.py, then bench/side_by_side.py (beside the original ROCKET6G given by
--cadac-bin, or against its quoted figure), and writes one record: the machine (nproc, CPU model, load average at the
start and end, date, git revision and whether the tree was modified), every micro benchmark's
median and spread (min, max, coefficient of variation of the repetitions), and the whole-run
figures. Prints the record as a table.

    bench/run_bench.py --build build/bench [--repetitions 5] [--mc-runs 20] [--cadac-bin B]
                       [--out F]
    bench/run_bench.py --table bench/results.json    # print the table of an earlier record
"""

import argparse
import datetime
import json
import os
import platform
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import side_by_side  # noqa: E402  (its table)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def git(*args):
    try:
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def machine():
    cpu = None
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {
        "nproc": os.cpu_count(),
        "cpu": cpu,
        "kernel": platform.release(),
        "load_avg_start": list(os.getloadavg()),
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "git_revision": git("rev-parse", "HEAD"),
        "git_tree_modified": bool(git("status", "--porcelain", "--untracked-files=no")),
    }


def micro(build, repetitions, extra):
    """Per benchmark: Google Benchmark's aggregates of the repetitions (mean, median, stddev,
    cv) and the min and max of the repetitions themselves, cpu and real time."""
    with tempfile.NamedTemporaryFile(suffix=".json") as tmp:
        # display_aggregates_only: the console shows the aggregates, the JSON keeps every
        # repetition too (for min and max, which are not among the aggregates).
        argv = [os.path.join(build, "bench", "rocket6_bench"), f"--benchmark_repetitions={repetitions}",
                "--benchmark_display_aggregates_only=true", f"--benchmark_out={tmp.name}",
                "--benchmark_out_format=json", *extra]
        load0 = list(os.getloadavg())
        subprocess.run(argv, cwd=ROOT, check=True)
        with open(tmp.name) as f:
            raw = json.load(f)
    out = {"context": raw["context"], "load_avg_start": load0,
           "load_avg_end": list(os.getloadavg()), "benchmarks": {}}
    skip = {"real_time", "cpu_time", "repetitions", "repetition_index", "threads", "iterations",
            "family_index", "per_family_instance_index"}
    reps = {}
    for b in raw["benchmarks"]:
        entry = out["benchmarks"].setdefault(b["run_name"], {"time_unit": b["time_unit"]})
        if b.get("run_type") == "aggregate":
            entry[b["aggregate_name"]] = {"real_time": b["real_time"], "cpu_time": b["cpu_time"]}
            continue
        reps.setdefault(b["run_name"], []).append(b)
        entry["iterations"] = b["iterations"]
        for k, v in b.items():
            if k not in skip and isinstance(v, (int, float)):
                entry.setdefault("counters", {})[k] = v
    for name, rs in reps.items():
        e = out["benchmarks"][name]
        for agg, fn in (("min", min), ("max", max)):
            e[agg] = {t: fn(r[t] for r in rs) for t in ("real_time", "cpu_time")}
        e.setdefault("median", {t: rs[0][t] for t in ("real_time", "cpu_time")})
    return out


def fmt_ms(s):
    return f"{s * 1e3:8.1f}"


def table(rec):
    lines = []
    m = rec["machine"]
    lines.append(f"rocket6 benchmarks  {m['date']}  nproc {m['nproc']}  {m['cpu']}")
    lines.append(f"load average at start {m['load_avg_start']}, at end {m.get('load_avg_end')}")
    if "micro" in rec:
        lines.append("")
        head = "micro benchmark (CPU time)"
        lines.append(f"{head:34} {'median':>10} {'min':>10} {'max':>10} {'cv':>7}")
        for name, b in rec["micro"]["benchmarks"].items():
            u = b["time_unit"]
            med = b["median"]["cpu_time"]
            lo = b.get("min", {}).get("cpu_time", float("nan"))
            hi = b.get("max", {}).get("cpu_time", float("nan"))
            cv = b.get("cv", {}).get("cpu_time", float("nan"))
            lines.append(f"{name:34} {med:8.1f}{u:>2} {lo:8.1f}{u:>2} {hi:8.1f}{u:>2} "
                         f"{cv * 100:6.1f}%")
    w = rec.get("whole_runs", {})
    if "runs" in w:
        lines.append("")
        lines.append(f"{'whole run (ms)':26} {'wall med':>8} {'min':>8} {'max':>8} {'user med':>8} "
                     f"{'sim s/s':>8} {'RSS MiB':>8}  errors r/v/fpa")
        for key, r in w["runs"].items():
            ins = r["insertion"]
            lines.append(
                f"{key:26} {fmt_ms(r['wall_s']['median'])} {fmt_ms(r['wall_s']['min'])} "
                f"{fmt_ms(r['wall_s']['max'])} {fmt_ms(r['user_s']['median'])} "
                f"{r['sim_s_per_wall_s']['median']:8.0f} {r['peak_rss_kib']['median'] / 1024:8.1f}"
                f"  {ins['radius_error_m']:.4f} m, {ins['speed_error_mps']:.4f} m/s, "
                f"{ins['flight_path_angle_error_deg']:.5f} deg")
    if "step_study" in w:
        lines.append("")
        lines.append(f"{'ideal, step (ms)':26} {'wall med':>8} {'min':>8} {'max':>8} {'steps':>8}"
                     f"  errors r/v/fpa, BECO")
        for r in w["step_study"]:
            ins = r["insertion"]
            name = f"{r.get('integrator', 'rk4')} {r['step_s'] * 1e3:g}"
            lines.append(
                f"{name:26} {fmt_ms(r['wall_s']['median'])} "
                f"{fmt_ms(r['wall_s']['min'])} {fmt_ms(r['wall_s']['max'])} {ins['steps']:8d}"
                f"  {ins['radius_error_m']:.4f} m, {ins['speed_error_mps']:.4f} m/s, "
                f"{ins['flight_path_angle_error_deg']:.5f} deg, {ins['beco_time_s']:.4f} s")
            for q in r.get("perturbed", []):
                i = q["insertion"]
                lines.append(
                    f"{'  launch alt ' + str(q['alt_m']) + ' m':26} {'':35}  "
                    f"{i['radius_error_m']:.4f} m, {i['speed_error_mps']:.4f} m/s, "
                    f"{i['flight_path_angle_error_deg']:.5f} deg, {i['beco_time_s']:.4f} s")
    if "mc" in w:
        mc = w["mc"]
        lines.append("")
        lines.append(f"Monte Carlo, {mc['runs']} runs of {mc['scenario']} "
                     f"{' '.join(mc.get('sets', []))}:")
        for t in (1, 2):
            x = mc[f"threads_{t}"]
            lines.append(f"  {t} thread(s): wall {x['wall_s']['median']:.3f} s "
                         f"(min {x['wall_s']['min']:.3f}, max {x['wall_s']['max']:.3f}), "
                         f"{x['runs_per_s']['median']:.1f} runs/s, "
                         f"peak RSS {x['peak_rss_kib']['median'] / 1024:.1f} MiB")
        lines.append(f"  parallel efficiency (t1/t2)/2 = {mc['parallel_efficiency'] * 100:.1f} %")
    if "memory" in w:
        mem = w["memory"]
        sizes = [k for k in mem if k.startswith("runs_")]
        parts = ", ".join(f"{k[5:]} runs {mem[k]['peak_rss_kib'] / 1024:.1f} MiB" for k in sizes)
        lines.append(f"campaign peak RSS ({' '.join(mem['sets'])}, 2 threads): {parts}; "
                     f"growth {mem['rss_growth_kib']} KiB")
    if "side_by_side" in rec:
        lines.append("")
        lines.append(side_by_side.table(rec["side_by_side"]))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build/bench"))
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--repeats", type=int, default=7, help="whole runs per scenario")
    ap.add_argument("--mc-runs", type=int, default=20)
    ap.add_argument("--rss-runs", default="20,200")
    ap.add_argument("--benchmark-filter", default=None)
    ap.add_argument("--skip-micro", action="store_true")
    ap.add_argument("--skip-whole", action="store_true")
    ap.add_argument("--skip-side-by-side", action="store_true")
    ap.add_argument("--cadac-bin", default="",
                    help="the original ROCKET6G's executable, for bench/side_by_side.py's ratios")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench/results.json"))
    ap.add_argument("--table", metavar="RESULTS", help="print the table of a record and exit")
    args = ap.parse_args()

    if args.table:
        with open(args.table) as f:
            print(table(json.load(f)))
        return

    build = os.path.abspath(args.build)
    rec = {"machine": machine()}
    if not args.skip_micro:
        extra = [f"--benchmark_filter={args.benchmark_filter}"] if args.benchmark_filter else []
        rec["micro"] = micro(build, args.repetitions, extra)
    if not args.skip_whole:
        with tempfile.NamedTemporaryFile(suffix=".json") as tmp:
            subprocess.run([sys.executable, os.path.join(ROOT, "bench/whole_runs.py"),
                            "--rocket6", os.path.join(build, "rocket6"),
                            "--repeats", str(args.repeats), "--mc-runs", str(args.mc_runs),
                            "--rss-runs", args.rss_runs, "--out", tmp.name], check=True)
            with open(tmp.name) as f:
                rec["whole_runs"] = json.load(f)
    if not args.skip_side_by_side:
        with tempfile.NamedTemporaryFile(suffix=".json") as tmp:
            subprocess.run([sys.executable, os.path.join(ROOT, "bench/side_by_side.py"),
                            "--rocket6", os.path.join(build, "rocket6"), "--repeats",
                            str(args.repeats), "--cadac-bin", args.cadac_bin, "--out", tmp.name],
                           check=True)
            with open(tmp.name) as f:
                rec["side_by_side"] = json.load(f)
    rec["machine"]["load_avg_end"] = list(os.getloadavg())
    with open(args.out, "w") as f:
        json.dump(rec, f, indent=2)
        f.write("\n")
    print()
    print(table(rec))
    print(f"\nwritten to {os.path.relpath(args.out, ROOT)}")


if __name__ == "__main__":
    main()
