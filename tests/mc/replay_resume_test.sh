#!/usr/bin/env bash
# Replay and resume (issue 21): 'rocket6 replay CAMPAIGN_DIR K' flies run K of a campaign flown
# with --integrator rk4 (the scenario's 5 ms step, another integrator than its Heun) with the
# campaign's own settings and matches its runs.csv row bit for bit (from another directory
# too), where 'run --mc-run K' without that flag warns and flies another run; a campaign stopped by SIGINT prints the exact command that
# resumes it, which ends with the straight campaign's bytes; its plot says "N of M runs" and
# is redrawn by the resume.
# Usage: replay_resume_test.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/../cli/check_lib.sh"
fast=(--step 0.005 --integrator heun)
camp=(--integrator rk4)  # not the scenario's own setting (slv_insertion_mc.yaml flies Heun)
png_title() {
  /usr/bin/python3 -c 'import sys; from PIL import Image; print(Image.open(sys.argv[1]).text["Title"])' "$1"
}

# The campaign, started from the source directory with a relative scenario path.
(cd "$src" && "$bin" mc scenarios/slv_insertion_mc.yaml --runs 4 --seed 5 --traces 0 --quiet --no-plots \
  "${camp[@]}" --out "$work/c")
check "rk4 campaign exits 0" test $? -eq 0
row2="$(sed -n 4p "$work/c/runs.csv")"
# Replayed from elsewhere: campaign.json's absolute path and its overrides.
mkdir "$work/elsewhere"
(cd "$work/elsewhere" && "$bin" replay ../c 2 --quiet) >"$work/out.txt" 2>"$work/err.txt"
status=$?
check "replay: exit 0 (got $status)" test "$status" -eq 0
check "replay: matches bit for bit" grep -q "^rocket6 replay: run 2 of ../c matches its runs.csv row bit for bit$" "$work/out.txt"
check "replay: default directory out/c_run2" test -s "$work/elsewhere/out/c_run2/trajectory.csv"
beco_csv="$(cut -d, -f6 <<<"$row2")"
beco_json="$(/usr/bin/python3 -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["insertion"]["beco_time_s"]))' "$work/elsewhere/out/c_run2/summary.json")"
check "replay: summary.json's BECO time is runs.csv's ($beco_json, $beco_csv)" test "$beco_json" = "$beco_csv"
check "replay: summary.json names the run" grep -q '"run": 2' "$work/elsewhere/out/c_run2/summary.json"

# --mc-run without the campaign's flag: a warning, and another run (the scenario's Heun).
m2_flags=()
"$bin" run "$src/scenarios/slv_insertion_mc.yaml" --mc-run 2 --seed 5 --out "$work/m2" --quiet \
  "${m2_flags[@]}" 2>"$work/err.txt"
check "--mc-run: warns that the flags cannot be checked" grep -q "^rocket6: warning: --mc-run 2 flies the campaign's run only if .*'rocket6 replay CAMPAIGN_DIR K'" "$work/err.txt"
beco_m2="$(/usr/bin/python3 -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["insertion"]["beco_time_s"]))' "$work/m2/summary.json")"
check "--mc-run without --step/--integrator flies another run ($beco_m2 vs $beco_csv)" test "$beco_m2" != "$beco_csv"

# A row that is not the replay's is found and named; bad requests are one line, exit 2.
cp -r "$work/c" "$work/tampered"
sed -i '4s/^\(\([^,]*,\)\{5\}\)[^,]*/\1183.5/' "$work/tampered/runs.csv"
"$bin" replay "$work/tampered" 2 --out "$work/t2" --quiet >/dev/null 2>"$work/err.txt"
check "replay of a changed row: exit 1" test $? -eq 1
check "replay of a changed row: names beco_time_s" grep -q "^rocket6 replay: run 2 differs from its row in $work/tampered/runs.csv in beco_time_s$" "$work/err.txt"
"$bin" replay "$work/c" 4 2>"$work/err.txt"
check "replay K outside: exit 2, one line" test $? -eq 2 -a "$(wc -l <"$work/err.txt")" -eq 1
check "replay K outside: says the runs" grep -q "the campaign holds runs 0 to 3" "$work/err.txt"
"$bin" replay "$work/elsewhere" 0 2>"$work/err.txt"
check "replay of no campaign: exit 2" test $? -eq 2
check "replay of no campaign: says why" grep -q "campaign.json: missing" "$work/err.txt"
"$bin" replay "$work/c" 1 --out "$work/c/r1" 2>"$work/err.txt"
check "replay into the campaign: exit 2" test $? -eq 2 -a ! -e "$work/c/r1"

# SIGINT: the message names the runs on disk and the command; that command finishes it.
scenario="$src/scenarios/slv_insertion_ideal.yaml"
runs=60
# The sanitizer build (ROCKET6_SANITIZED=1) flies each run about ten times slower: fewer runs
# leave the interrupt as far from both ends.
[ "${ROCKET6_SANITIZED:-0}" = 1 ] && runs=20
"$bin" mc "$scenario" --runs $runs --traces 2 --threads 2 --quiet --no-plots "${fast[@]}" \
  --out "$work/straight"
set -m
"$bin" mc "$scenario" --runs $runs --traces 2 --threads 2 --quiet --no-plots "${fast[@]}" --out "$work/int" \
  2>"$work/int.txt" &
pid=$!
for _ in $(seq 1 600); do
  test "$({ wc -l <"$work/int/runs.csv"; } 2>/dev/null || echo 0)" -ge 4 && break
  sleep 0.05
done
kill -s INT "$pid"
wait "$pid"
status=$?
set +m
check "SIGINT: exit 130 (got $status)" test "$status" -eq 130
line="$(cat "$work/int.txt")"
pattern="^rocket6: interrupted by SIGINT; $work/int/runs.csv holds ([0-9]+) of $runs runs; continue the campaign with: (.*)$"
matched=no on_disk=0 command=false
if [[ "$line" =~ $pattern ]]; then matched=yes on_disk="${BASH_REMATCH[1]}" command="${BASH_REMATCH[2]}"; fi
check "SIGINT: one line with the runs on disk and the command ($line)" test "$matched" = yes
check "SIGINT: the count is runs.csv's ($on_disk)" test "$on_disk" -eq "$(($(wc -l <"$work/int/runs.csv") - 1))"
check "SIGINT: stopped early ($on_disk of $runs)" test "$on_disk" -lt "$runs"
check "SIGINT: the command spells out the settings" grep -Eq -- "--seed 1 .*--set simulation.step_s=0.005 --set simulation.integrator=heun( --set [^ ]+)* --resume$" <<<"$command"
"$bin" plot "$work/int" >/dev/null
check "interrupted plot: '$on_disk of $runs runs'" grep -q "$on_disk of $runs runs (incomplete" <<<"$(png_title "$work/int/insertion_errors.png")"
cp "$work/int/insertion_errors.png" "$work/interrupted.png"
eval "$command --quiet" >"$work/resume.txt"
check "the printed command resumes: exit 0" test $? -eq 0
check "--quiet resume (with its redraw) prints nothing" test ! -s "$work/resume.txt"
check "resumed runs.csv is the straight campaign's" cmp -s "$work/int/runs.csv" "$work/straight/runs.csv"
check "resumed statistics.json is the straight campaign's" cmp -s "$work/int/statistics.json" "$work/straight/statistics.json"
check "resume redrew the plot: '$runs of $runs runs'" grep -q "$runs of $runs runs$" <<<"$(png_title "$work/int/insertion_errors.png")"
check "campaign.json keeps the command" grep -q '"resume_command": ' "$work/int/campaign.json"
if [ -n "${ROCKET6_FIGURES_DIR:-}" ]; then  # for the record: the figures before and after
  cp "$work/interrupted.png" "$ROCKET6_FIGURES_DIR/campaign_interrupted.png"
  cp "$work/int/insertion_errors.png" "$ROCKET6_FIGURES_DIR/campaign_resumed.png"
fi

echo "replay_resume: $passes passed, $failures failed"
test "$failures" -eq 0
