#!/usr/bin/python3
"""rocket6 beside the original ROCKET6G (issue 34): whole processes, alternated, medians.

Each round runs every case once, as a user would, with its normal outputs; the rounds
alternate the cases' order (forward, then backward) so that a drift of the machine's load falls
on all of them alike. Times are the child's own, from os.wait4: CPU (user + system) and wall.

  original        the original ROCKET6G (--cadac-bin; scripts/build-original.sh builds it) on
                  its ideal deck, input_insertion_ideal.asc at its own 1 ms, in a scratch
                  directory holding the decks of ../shared/reference/rocket6g (it reads
                  input.asc there and writes plot1.asc, traj.asc, tabout.asc);
  deck_1ms        rocket6 on the same deck at its 1 ms (the compatibility profile);
  fast_ideal      rocket6 scenarios/slv_insertion_ideal.yaml --step 0.005 --integrator heun:
                  the whole run, with its pre-flight ascent design (docs/ascent.md);
  fast_ideal_kick the same flight with the designed kick pitch given
                  (--set control.gravity_turn.kick_pitch_deg=, read from fast_ideal's
                  summary.json): the work the original does, which flies a pitch program it is
                  given and designs nothing;
  mc100           rocket6 mc scenarios/slv_insertion_mc.yaml --runs 100 as written (2 threads).

Every rocket6 case must end inside the insertion goal: its cut-off within the default
guidance.tolerance (25 m, 2 m/s, 0.02 deg). The deck flies the paper's ascent, which leaves the
envelope (exit 5, envelope_exceeded: docs/cadac_decks.md) and is accepted with that status
only; a campaign must report every run inserted.

Without --cadac-bin the ratios are taken against REFERENCE, the original measured on this kind
of machine on the date it gives.

    bench/side_by_side.py --rocket6 build/bench/rocket6 [--cadac-bin PATH] [--repeats 7]
                          [--out F]
"""

import argparse
import glob
import json
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import whole_runs  # noqa: E402  (run_process, spread)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.environ.get("ROCKET6_SHARED_DIR", os.path.join(os.path.dirname(ROOT), "shared"))
DECKS = os.path.join(SHARED, "reference", "rocket6g")
IDEAL = os.path.join(ROOT, "scenarios", "slv_insertion_ideal.yaml")
MC = os.path.join(ROOT, "scenarios", "slv_insertion_mc.yaml")
FAST = ["--step", "0.005", "--integrator", "heun"]
# guidance.tolerance's defaults (docs/scenarios.md): the insertion goal.
GOAL = {"radius_error_m": 25.0, "speed_error_mps": 2.0, "flight_path_angle_error_deg": 0.02}
# The original ROCKET6G (SwaggyTyrion/CADAC example/ROCKET6G, g++ -O2 with the header fixes of
# scripts/build-original.sh) on input_insertion_ideal.asc, this machine type (2 cores), quiet:
# 7 runs alternated with rocket6's, 2026-12-25.
REFERENCE = {"cpu_s_median": 2.325, "wall_s_median": 2.329, "date": "2026-12-25",
             "how": "bench/side_by_side.py --cadac-bin (scripts/build-original.sh), 7 rounds, "
                    "load average 0.2-1.3"}
# The campaign target: 100 full-error runs in at most 2 s on 2 threads (wall). A
# campaign is not a thing the original does, so it has no ratio.
MC_TARGET_WALL_S = 2.0


def run(argv, cwd, ok_codes=(0,)):
    """Runs argv to completion (whole_runs.run_process); its wall and CPU (user + system)."""
    r = whole_runs.run_process(argv, cwd, ok_codes)
    return {"wall_s": r["wall_s"], "cpu_s": r["user_s"] + r["sys_s"]}


def within_goal(out_dir):
    with open(os.path.join(out_dir, "summary.json")) as f:
        s = json.load(f)
    ins = s.get("insertion") or {}
    if "radius_error_m" not in ins:
        return False, s["status"], {}
    errs = {k: ins[k] for k in GOAL}
    return all(abs(errs[k]) <= GOAL[k] for k in GOAL), s["status"], errs


def campaign_inserted(out_dir):
    with open(os.path.join(out_dir, "statistics.json")) as f:
        st = json.load(f)
    return st


class Case:
    def __init__(self, name, argv, cwd, check, ok_codes=(0,)):
        self.name, self.argv, self.cwd, self.check, self.ok_codes = name, argv, cwd, check, ok_codes
        self.samples = []
        self.result = None

    def once(self, out_dir):
        if out_dir:
            shutil.rmtree(out_dir, ignore_errors=True)
        r = run(self.argv, self.cwd, self.ok_codes)
        if self.check:
            result = self.check()
            if self.result is not None and result != self.result:
                sys.exit(f"side_by_side: {self.name} gave different results between rounds")
            self.result = result
        return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rocket6", required=True)
    ap.add_argument("--cadac-bin", default="", help="the original's executable")
    ap.add_argument("--repeats", type=int, default=7, help="rounds (at least 7 for the issue)")
    ap.add_argument("--skip-mc", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "side_by_side.json"))
    args = ap.parse_args()
    rocket6 = os.path.abspath(args.rocket6)
    scratch = tempfile.mkdtemp(prefix="rocket6_side_by_side_")
    try:
        cases = []
        deck_dir = os.path.join(scratch, "decks")
        os.makedirs(deck_dir)
        for f in glob.glob(os.path.join(DECKS, "*.asc")):
            shutil.copy(f, deck_dir)
        deck = os.path.join(deck_dir, "input_insertion_ideal.asc")
        if args.cadac_bin:
            orig_dir = os.path.join(scratch, "original")
            shutil.copytree(deck_dir, orig_dir)
            shutil.copy(deck, os.path.join(orig_dir, "input.asc"))
            orig = Case("original", [os.path.abspath(args.cadac_bin)], orig_dir,
                        lambda: os.path.getsize(os.path.join(orig_dir, "plot1.asc")) > 0)
            cases.append(orig)
        out = {k: os.path.join(scratch, k) for k in ("deck", "fast", "kick", "mc")}

        def goal(d, statuses):
            def check():
                inside, status, errs = within_goal(d)
                if not inside or status not in statuses:
                    sys.exit(f"side_by_side: {d}: {status}, outside the insertion goal: {errs}")
                return errs
            return check

        cases.append(Case("deck_1ms", [rocket6, "run", deck, "-q", "--out", out["deck"]], ROOT,
                          goal(out["deck"], ("completed", "envelope_exceeded")), ok_codes=(0, 5)))
        cases.append(Case("fast_ideal", [rocket6, "run", IDEAL, *FAST, "-q", "--out", out["fast"]],
                          ROOT, goal(out["fast"], ("completed",))))
        # The designed kick, read once from a warm-up run of fast_ideal.
        run(cases[-1].argv, ROOT)
        with open(os.path.join(out["fast"], "summary.json")) as f:
            kick_deg = json.load(f)["ascent_design"]["kick_pitch_deg"]
        cases.append(Case("fast_ideal_kick",
                          [rocket6, "run", IDEAL, *FAST, "--set",
                           f"control.gravity_turn.kick_pitch_deg={kick_deg!r}", "-q", "--out",
                           out["kick"]], ROOT, goal(out["kick"], ("completed",))))
        if not args.skip_mc:
            def mc_check():
                st = campaign_inserted(out["mc"])
                if st["completed"] != st["runs"]:
                    sys.exit(f"side_by_side: mc100: {st['by_status']}: not every run inserted")
                return {"runs": st["runs"], "completed": st["completed"]}
            cases.append(Case("mc100", [rocket6, "mc", MC, "--runs", "100", "-q", "--out",
                                        out["mc"]], ROOT, mc_check))
        outs = {"deck_1ms": out["deck"], "fast_ideal": out["fast"], "fast_ideal_kick": out["kick"],
                "mc100": out["mc"]}
        for c in cases:  # warm the file cache, uncounted
            c.once(outs.get(c.name))
        load0 = list(os.getloadavg())
        for k in range(args.repeats):
            order = cases if k % 2 == 0 else list(reversed(cases))
            for c in order:
                c.samples.append(c.once(outs.get(c.name)))
            print(f"side_by_side: round {k + 1}/{args.repeats}", file=sys.stderr)
        rec = {"date": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "nproc": os.cpu_count(),
               "load_avg_start": load0, "load_avg_end": list(os.getloadavg()),
               "rounds": args.repeats, "kick_pitch_deg": kick_deg, "cases": {}}
        for c in cases:
            rec["cases"][c.name] = {"argv": [os.path.basename(c.argv[0])] + c.argv[1:],
                                    "cpu_s": whole_runs.spread([s["cpu_s"] for s in c.samples]),
                                    "wall_s": whole_runs.spread([s["wall_s"] for s in c.samples]),
                                    "result": c.result}
        if args.cadac_bin:
            o = rec["cases"]["original"]
            base = {"cpu_s_median": o["cpu_s"]["median"], "wall_s_median": o["wall_s"]["median"],
                    "date": rec["date"], "how": "measured in these rounds"}
        else:
            base = REFERENCE
        rec["original"] = base
        for name, c in rec["cases"].items():
            if name == "mc100":
                c["target_wall_s"] = MC_TARGET_WALL_S
            if name in ("original", "mc100"):
                continue
            c["speedup_cpu"] = base["cpu_s_median"] / c["cpu_s"]["median"]
            c["speedup_wall"] = base["wall_s_median"] / c["wall_s"]["median"]
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    with open(args.out, "w") as f:
        json.dump(rec, f, indent=2)
        f.write("\n")
    print(table(rec))
    print(f"written to {os.path.relpath(args.out, ROOT)}")


def table(rec):
    b = rec["original"]
    lines = [f"side by side, {rec['rounds']} rounds alternated, {rec['date']}, load "
             f"{rec['load_avg_start'][0]:.2f} -> {rec['load_avg_end'][0]:.2f}; the original: "
             f"{b['cpu_s_median']:.3f} s CPU, {b['wall_s_median']:.3f} s wall ({b['how']}, "
             f"{b['date']})",
             f"{'case':18} {'CPU med':>9} {'min':>8} {'max':>8} {'wall med':>9} {'x CPU':>7} "
             f"{'x wall':>7}"]
    for name, c in rec["cases"].items():
        if "speedup_cpu" in c:
            x = f"{c['speedup_cpu']:7.1f} {c['speedup_wall']:7.1f}"
        elif "target_wall_s" in c:
            x = f"  (target: at most {c['target_wall_s']:g} s wall)"
        else:
            x = ""
        lines.append(f"{name:18} {c['cpu_s']['median']:9.3f} {c['cpu_s']['min']:8.3f} "
                     f"{c['cpu_s']['max']:8.3f} {c['wall_s']['median']:9.3f} {x}")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
