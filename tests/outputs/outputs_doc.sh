#!/usr/bin/env bash
# Every output documented (issue 21): flies small runs that between them write every field
# (the ideal insertion without navigation models; the full-error one with INS, GPS and star
# tracker; a target not reached; one outside the envelope; a replayed dispersed campaign run;
# a run that fails) and a 3-run dispersed campaign (three, so that the error ellipse is
# written), all at the fast setting, then checks the names against docs/outputs.md.
set -uo pipefail
# $bin, $src, $work (removed at exit) and, under the sanitizers, the wrapper that gives the
# gravity turn's kick instead of designing it at each load.
source "$(dirname "$0")/../cli/check_lib.sh"
fast=(--step 0.005 --integrator heun --quiet)
s="$src/scenarios"
# The ideal run designs its ascent (summary.json's ascent_design) under every build: the
# binary itself, not the sanitizers' wrapper that gives the kick.
# Its optimised ascent (ascent_design.optimised) in 3 flights of the optimiser.
"${real_bin:-$bin}" run "$s/slv_insertion_ideal.yaml" "${fast[@]}" --out "$work/ideal" \
  --set control.gravity_turn.optimise=true --set control.gravity_turn.optimise_max_flights=3 ||
  exit 1
"$bin" run "$s/slv_insertion.yaml" "${fast[@]}" --out "$work/full" || exit 1
"$bin" run "$s/slv_insertion_ideal.yaml" "${fast[@]}" --out "$work/short" \
  --set guidance.target.inertial_speed_mps=8000 2> /dev/null
"$bin" run "$s/slv_insertion_ideal.yaml" "${fast[@]}" --out "$work/outside" \
  --set envelope.alpha_limit_deg=15 2> /dev/null
"$bin" run "$s/slv_insertion_ideal.yaml" "${fast[@]}" --out "$work/plane" \
  --set guidance.target.inclination_deg=97.5 --set guidance.target.direction=southbound || exit 1
"$bin" run "$s/slv_insertion_mc.yaml" "${fast[@]}" --mc-run 1 --out "$work/replay" || exit 1
"$bin" run "$s/nesc/atmos_03_tumbling_brick_damping.yaml" --out "$work/failed" --quiet \
  --set vehicle.aero.cmq=-1000 --set vehicle.aero.clp=-1000 --set vehicle.aero.cnr=-1000 \
  --set simulation.step_s=1 --set simulation.record_period_s=1 --set simulation.end_time_s=30 \
  --set control.period_s=1 2> /dev/null
"$bin" mc "$s/slv_insertion_mc.yaml" "${fast[@]}" --no-plots --runs 3 --threads 2 --traces 0 \
  --out "$work/mc" || exit 1
for d in short outside failed; do
  [ -f "$work/$d/summary.json" ] || { echo "outputs_doc: $d wrote no summary.json"; exit 1; }
done
# Not exec: the EXIT trap must still remove $work (an exec left it in $TMPDIR, issue 26).
/usr/bin/python3 "$src/tests/outputs/check_outputs_doc.py" "$src/docs/outputs.md" "$src" \
  "$work"/{ideal,full,short,outside,plane,replay,failed} --campaign "$work/mc"
