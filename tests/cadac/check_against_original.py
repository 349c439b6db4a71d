#!/usr/bin/python3
"""Checks a rocket6 run of a CADAC deck against the original's own time history of it.

    check_against_original.py ORIGINAL_PLOT RUN_DIR

The tolerances of issue 15, over the whole ascent outside 0.2 s around events (both runs'):
altitude 100 m, inertial speed 2 m/s, flight path angle 0.1 deg, pitch and alpha 1 deg, and the
BECO time within 0.1 s of the original's; the ascent ends at the original's BECO. Prints the largest differences; exit 1 when one is
outside its tolerance.
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
import compare_cadac  # noqa: E402

TOLERANCES = {"alt": 100.0, "dvbi": 2.0, "thtvdx": 0.1, "thtbdx": 1.0, "alphax": 1.0}
COLUMNS = {name: column for name, column, *_ in compare_cadac.QUANTITIES}


def main():
    original, run_dir = sys.argv[1], Path(sys.argv[2])
    orig = compare_cadac.read_original(original)
    traj = compare_cadac.read_trajectory(run_dir / "trajectory.csv")
    import json
    events = compare_cadac.run_events(json.loads((run_dir / "summary.json").read_text()))
    ignitions, burnouts = compare_cadac.original_events(orig)
    t = orig["time"]
    # The ascent: to the original's cut-off (after it both coast with the rates damped).
    end = burnouts[-1] if len(burnouts) >= 3 else t[-1]
    keep = t <= min(end, traj["time_s"][-1])
    for e in list(ignitions) + list(burnouts) + [v for k, v in events.items() if k != "start"]:
        keep &= np.abs(t - e) > 0.2
    ok = True
    for name, tol in TOLERANCES.items():
        ours = np.interp(t, traj["time_s"], traj[COLUMNS[name]])
        d = np.where(keep, ours - orig[name], 0.0)
        i = int(np.argmax(np.abs(d)))
        good = abs(d[i]) <= tol
        ok &= good
        print(f"{'ok' if good else 'FAILED'}: {name} largest difference {d[i]:+.4g} at "
              f"{t[i]:.1f} s (tolerance {tol})")
    beco_orig = burnouts[-1] if len(burnouts) >= 3 else None
    beco = events.get("beco")
    good = beco is not None and beco_orig is not None and abs(beco - beco_orig) <= 0.1
    ok &= good
    print(f"{'ok' if good else 'FAILED'}: BECO {beco} s, original {beco_orig} s (tolerance 0.1 s)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
