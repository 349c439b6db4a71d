#!/usr/bin/env bash
# The promise (issue 28) for Monte Carlo campaigns, mc-merge and replay: a merge never writes
# into a shard and leaves nothing behind when refused; a damaged or blocking campaign.json is
# one line naming the file and the field; a replay never writes into its campaign; --resume
# sees the data files' contents; a campaign resumes from any kill point; a finished campaign
# shows no stale figure. Each case checks the exit status, the one-line message and that the
# user's files ($user) are unchanged, every file hashed before and after.
# Usage: promise_campaign.sh ROCKET6_BINARY SOURCE_DIR
source "$(dirname "$0")/check_lib.sh"
source "$(dirname "$0")/promise_lib.sh"
mc_scenario="$src/scenarios/slv_insertion_mc.yaml"
fast=(--step 0.005 --integrator heun --quiet)
bin="$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")"  # the cases cd into campaigns
# --no-plots: the campaigns' figures are not what these cases check (but the stale-figure
# case below, which draws with a stand-in script).
mc_any=("$bin" mc "$mc_scenario" "${fast[@]}" --no-plots)
mc=("${mc_any[@]}" --seed 7)
hash_tree() { (cd "$1" && find . -type f ! -name .rocket6.lock -exec sha256sum {} + | LC_ALL=C sort -k2); }

# A straight campaign of 6 runs and its two shards; the shards merged as a reference.
"${mc[@]}" --runs 6 --traces 4 --out "$work/straight" 2>/dev/null
check "straight campaign: exit 0" test $? -eq 0
"${mc[@]}" --runs 6 --traces 4 --shard 0/2 --out "$user/s0" 2>/dev/null
"${mc[@]}" --runs 6 --traces 4 --shard 1/2 --out "$user/s1" 2>/dev/null
check "shards flown" test -s "$user/s0/runs.csv" -a -s "$user/s1/runs.csv"
# A campaign in the way is refused before the scenario is loaded (and its ascent designed):
# the refusal, not the load's error of the unknown key.
refused "mc into a campaign without --resume, before loading" \
  "$user/s0/runs.csv: a campaign is already here: pass --resume" \
  "${mc[@]}" --runs 6 --shard 0/2 --set no_such.key=1 --out "$user/s0"

# --- mc-merge -------------------------------------------------------------------------------
refused "mc-merge --out inside a shard" "$user/s0/merged: is inside the shard $user/s0: " \
  "$bin" mc-merge "$user/s0" "$user/s1" --out "$user/s0/merged"
refused "mc-merge --out a shard" "$user/s1/: is the shard $user/s1: " \
  "$bin" mc-merge "$user/s0" "$user/s1" --out "$user/s1/"
ln -s "$user/s0" "$work/s0link"
refused "mc-merge --out inside a shard through a link" "$work/s0link/m: is inside the shard" \
  "$bin" mc-merge "$user/s0" "$user/s1" --out "$work/s0link/m"

# A shard cut short is refused after the merge made its directory: nothing is left of it.
cp -r "$user/s1" "$user/s1cut"
sed -i '$d' "$user/s1cut/runs.csv"
refused "mc-merge of a shard cut short" "$user/s1cut/runs.csv: holds 2 of the shard's 3 runs" \
  "$bin" mc-merge "$user/s0" "$user/s1cut" --out "$work/m_cut"
check "refused merge: no directory left" test ! -e "$work/m_cut"
mkdir "$work/m_empty"
refused "mc-merge into an empty directory, refused" "$user/s1cut/runs.csv: holds 2" \
  "$bin" mc-merge "$user/s0" "$user/s1cut" --out "$work/m_empty"
check "refused merge: the empty directory left empty" test -z "$(ls -A "$work/m_empty")"
rm -rf "$user/s1cut"

# A killed shard's run_K.csv.partial is no trace of the merged campaign.
cp -r "$user/s1" "$work/s1killed"
echo "t_s,alt_m" >"$work/s1killed/traces/run_3.csv.partial"
"$bin" mc-merge "$user/s0" "$work/s1killed" --out "$work/merged" >/dev/null 2>"$work/err.txt"
check "merge: exit 0" test $? -eq 0
check "merge: runs.csv as the straight campaign's" cmp -s "$work/straight/runs.csv" "$work/merged/runs.csv"
check "merge: statistics.json as the straight campaign's" \
  cmp -s "$work/straight/statistics.json" "$work/merged/statistics.json"
check "merge: no partial trace copied" test -z "$(ls "$work/merged/traces" | grep -v '^run_[0-9]*\.csv$')"
check "merge: the finished traces copied" test "$(ls "$work/merged/traces" | wc -l)" -eq 4

# Two merges at once into one --out: one wins, the other is refused in one line.
for attempt in 1 2 3; do
  rm -rf "$work/mm"
  "$bin" mc-merge "$user/s0" "$user/s1" --out "$work/mm" >/dev/null 2>"$work/mm1.txt" &
  p1=$!
  "$bin" mc-merge "$user/s0" "$user/s1" --out "$work/mm" >/dev/null 2>"$work/mm2.txt" &
  p2=$!
  wait "$p1"
  s1=$?
  wait "$p2"
  s2=$?
  check "concurrent merges ($attempt): one exit 0, one exit 2 (got $s1, $s2)" \
    test "$((s1 + s2))" -eq 2 -a "$((s1 * s2))" -eq 0
  loser="$work/mm1.txt"
  [ "$s1" -eq 0 ] && loser="$work/mm2.txt"
  check "concurrent merges ($attempt): the loser says why in one line ($(head -c 300 "$loser"))" \
    grep -qE "^rocket6: error: $work/mm(/runs.csv: a campaign is already here|: is being written by another rocket6 mc-merge)" "$loser"
  check "concurrent merges ($attempt): one line" test "$(wc -l <"$loser")" -eq 1
  check "concurrent merges ($attempt): the straight campaign's runs.csv" \
    cmp -s "$work/straight/runs.csv" "$work/mm/runs.csv"
  check "concurrent merges ($attempt): no temporary file left" \
    test -z "$(ls -A "$work/mm" | grep tmp)"
done

# --- A damaged campaign.json, for mc --resume, mc-merge and replay ---------------------------
json_edit() {  # json_edit FILE PYTHON-STATEMENT (on the dict j)
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); $2; json.dump(j, open(sys.argv[1], 'w'))" "$1"
}
damaged() {  # damaged "what" "edit" "message after FILE: "
  local what="$1" edit="$2" message="$3"
  for cmd in resume merge replay; do
    rm -rf "$user/bad"
    cp -r "$user/s0" "$user/bad"
    json_edit "$user/bad/campaign.json" "$edit"
    case $cmd in
      resume)
        refused "mc --resume, campaign.json $what" "$user/bad/campaign.json: $message" \
          "${mc[@]}" --runs 6 --traces 4 --shard 0/2 --out "$user/bad" --resume ;;
      merge)
        refused "mc-merge, campaign.json $what" "$user/bad/campaign.json: $message" \
          "$bin" mc-merge "$user/bad" "$user/s1" --out "$work/m_bad"
        check "mc-merge, campaign.json $what: nothing left" test ! -e "$work/m_bad" ;;
      replay)
        refused "replay, campaign.json $what" "$user/bad/campaign.json: $message" \
          "$bin" replay "$user/bad" 0 --out "$work/r_bad" --quiet
        check "replay, campaign.json $what: nothing left" test -z "$(ls -d "$work/r_bad"* 2>/dev/null)" ;;
    esac
  done
  rm -rf "$user/bad"
}
damaged 'shard.first_run "x"' 'j["shard"]["first_run"]="x"' \
  'shard.first_run: is "x", expected a whole number from 0 to 6'
damaged 'physics 5' 'j["physics"]=5' 'physics: is 5, expected "original" or "rocket6"'
damaged 'runs -5' 'j["runs"]=-5' 'runs: is -5, expected a whole number from 1 to 100000000'
damaged 'runs 9e18' 'j["runs"]=9e18' 'runs: is 9e\+18, expected a whole number from 1 to 100000000'
damaged 'runs 2^63' 'j["runs"]=2**63' 'runs: is 9223372036854775808, expected a whole number'
damaged 'shard.count -1' 'j["shard"]["count"]=-1' 'shard.count: is -1, expected a whole number from 1 to 6'
damaged 'shard.count 0' 'j["shard"]["count"]=0' 'shard.count: is 0, expected a whole number from 1 to 6'
damaged 'shard.end_run off' 'j["shard"]["end_run"]=5' 'shard.end_run: is 5, expected 3 \(shard 0 of 2 of 6 runs\)'
damaged 'no master_seed' 'del j["master_seed"]' 'master_seed: missing'
damaged 'a list' 'j=[1]' 'is \[1\], expected a JSON object'

# A FIFO in place of campaign.json or runs.csv: refused at once, never waited on.
for name in campaign.json runs.csv; do
  rm -rf "$user/fifo" && cp -r "$user/s0" "$user/fifo"
  rm "$user/fifo/$name" && mkfifo "$user/fifo/$name"
  refused "replay, $name a FIFO" "$user/fifo/$name: .*(FIFO|not a regular file)" \
    "$bin" replay "$user/fifo" 0 --out "$work/r_fifo" --quiet
  refused "mc --resume, $name a FIFO" "$user/fifo/$name: .*(FIFO|not a regular file)" \
    "${mc[@]}" --runs 6 --traces 4 --shard 0/2 --out "$user/fifo" --resume
  refused "mc-merge, $name a FIFO" "$user/fifo/$name: .*(FIFO|not a regular file)" \
    "$bin" mc-merge "$user/fifo" "$user/s1" --out "$work/m_fifo"
  check "mc-merge, $name a FIFO: nothing left" test ! -e "$work/m_fifo"
done
rm -rf "$user/fifo"

# --- replay writes beside its campaign, never into it ----------------------------------------
"${mc[@]}" --runs 4 --traces 0 --out "$user/c10" 2>/dev/null
ln -s "$user/c10" "$work/c10link"
refused "replay --out through a link into the campaign" "$work/c10link/sub: is inside the campaign's directory" \
  "$bin" replay "$user/c10" 1 --out "$work/c10link/sub" --quiet
refused "replay --out the campaign, trailing slash" "$user/c10/: is inside the campaign's directory" \
  "$bin" replay "$user/c10" 1 --out "$user/c10/" --quiet
refused "replay --out ./ of the campaign" "$user/c10/./x/..: is inside the campaign's directory" \
  "$bin" replay "$user/c10" 1 --out "$user/c10/./x/.." --quiet
mkdir -p "$work/wc"
cp -r "$user/c10" "$work/wc/c10"
before="$(hash_tree "$work/wc/c10")"
(cd "$work/wc/c10" && "$bin" replay . 1 --quiet) >"$work/out.txt" 2>"$work/err.txt"
check "cd CAMPAIGN; replay . 1: exit 0 (got $?)" test $? -eq 0
check "cd CAMPAIGN; replay . 1: the campaign unchanged" test "$before" = "$(hash_tree "$work/wc/c10")"
check "cd CAMPAIGN; replay . 1: beside it, named after it" test -s "$work/wc/c10_run1/trajectory.csv"
(cd "$work/wc" && "$bin" replay c10/ 2 --quiet) >"$work/out.txt" 2>"$work/err.txt"
check "replay c10/ 2: exit 0" test $? -eq 0
check "replay c10/ 2: out/c10_run2" test -s "$work/wc/out/c10_run2/trajectory.csv"

# --- Resume checks the data files' contents --------------------------------------------------
mkdir -p "$user/ds"
cp "$mc_scenario" "$user/ds/mc.yaml"
cp -r "$src/data/slv" "$user/ds/slv"
"$bin" mc "$user/ds/mc.yaml" "${fast[@]}" --no-plots --seed 7 --runs 3 --traces 0 --out "$work/dc" 2>/dev/null
check "campaign of a copied scenario: exit 0" test $? -eq 0
check "campaign.json keeps the weather table's digest" \
  grep -q "\"file\": \"$user/ds/slv/weather_wallops.yaml\"" "$work/dc/campaign.json"
sed -i '0,/[0-9]\.[0-9]/s/\([0-9]\)\.\([0-9]\)/\1.9\2/' "$user/ds/slv/weather_wallops.yaml"
cp -r "$work/dc" "$user/dc"
refused "--resume after the weather table changed" \
  "$user/ds/slv/weather_wallops.yaml: this data file of the scenario changed since the campaign flew" \
  "$bin" mc "$user/ds/mc.yaml" "${fast[@]}" --no-plots --seed 7 --runs 3 --traces 0 --out "$user/dc" --resume
refused "replay after the weather table changed" \
  "$user/ds/slv/weather_wallops.yaml: this data file of the scenario changed" \
  "$bin" replay "$user/dc" 1 --out "$work/r_dc" --quiet
rm -rf "$user/dc" "$user/ds"

# A campaign written before campaign.json kept the data files' digests still resumes (on its
# fingerprint alone), and records them from then on.
"$bin" mc "$mc_scenario" "${fast[@]}" --no-plots --seed 7 --runs 3 --traces 0 --out "$work/dc_old2" 2>/dev/null
json_edit "$work/dc_old2/campaign.json" 'del j["data_files"]'
sed -i '$d' "$work/dc_old2/runs.csv"
"$bin" mc "$mc_scenario" "${fast[@]}" --no-plots --seed 7 --runs 3 --traces 0 --out "$work/dc_old2" --resume \
  2>"$work/err.txt"
check "campaign.json without data_files: --resume exit 0" test $? -eq 0
check "campaign.json without data_files: records them now" grep -q '"data_files"' "$work/dc_old2/campaign.json"

# --- Resumable from any kill point -----------------------------------------------------------
# Under the sanitizers (ten times slower a flight) fewer runs and kill points: the paths a kill
# can cut are the same, the instants only come later.
kill_runs=12 kill_points=(0.005 0.01 0.02 0.04 0.08)
if [ "${ROCKET6_SANITIZED:-0}" = 1 ]; then kill_runs=4 kill_points=(0.02 0.2); fi
# The same campaign serves the kill points and the cases after them.
kmc=("${mc_any[@]}" --runs "$kill_runs" --seed 11 --traces 2)
kill_mc=("${kmc[@]}")
"${kmc[@]}" --out "$work/k_straight" 2>/dev/null
set -m
for point in "${kill_points[@]}"; do
  for sig in KILL INT; do
    rm -rf "$work/k"
    "${kill_mc[@]}" --out "$work/k" --threads 2 2>/dev/null &
    pid=$!
    sleep "$point"
    kill -s "$sig" "$pid" 2>/dev/null
    { wait "$pid"; } 2>/dev/null
    "${kill_mc[@]}" --out "$work/k" --resume >/dev/null 2>"$work/err.txt"
    status=$?
    check "killed (SIG$sig at $point s), --resume: exit 0 (got $status: $(head -1 "$work/err.txt"))" \
      test "$status" -eq 0
    check "killed (SIG$sig at $point s), --resume: runs.csv as a straight campaign's" \
      cmp -s "$work/k_straight/runs.csv" "$work/k/runs.csv"
  done
done
set +m
# What an older rocket6 killed between runs.csv's header and campaign.json left.
rm -rf "$work/k" && mkdir "$work/k"
printf 'rocket6 mc\n' >"$work/k/.rocket6"
head -1 "$work/k_straight/runs.csv" >"$work/k/runs.csv"
"${kmc[@]}" --out "$work/k" --resume >/dev/null 2>"$work/err.txt"
check "runs.csv header alone, no campaign.json: --resume exit 0" test $? -eq 0
check "runs.csv header alone, no campaign.json: runs.csv as a straight campaign's" \
  cmp -s "$work/k_straight/runs.csv" "$work/k/runs.csv"

# Killed while it made its directory: only the marker's temporary file, or only the lock.
for left in '..rocket6.tmp-123' '.rocket6.lock'; do
  rm -rf "$work/k" && mkdir "$work/k"
  printf 'rocket6' >"$work/k/$left"
  "${kmc[@]}" --out "$work/k" --resume >/dev/null 2>"$work/err.txt"
  status=$?
  check "only $left left: --resume exit 0 (got $status: $(head -1 "$work/err.txt"))" \
    test "$status" -eq 0
  check "only $left left: runs.csv as a straight campaign's" \
    cmp -s "$work/k_straight/runs.csv" "$work/k/runs.csv"
  check "only $left left: no temporary file" test ! -e "$work/k/..rocket6.tmp-123"
done

# --- Blank lines after the last row ----------------------------------------------------------
cp -r "$work/k_straight" "$user/blank"
printf '\n\n' >>"$user/blank/runs.csv"
refused "--resume over blank lines" "$user/blank/runs.csv:$((kill_runs + 2)): a blank line; runs.csv holds only" \
  "${kmc[@]}" --out "$user/blank" --resume
rm -rf "$user/blank"

# --- No stale figure at the end of a campaign ------------------------------------------------
# A stand-in for rocket6_plot.py: the figure says how many rows runs.csv held when drawn.
cat >"$work/plot.py" <<'EOF'
import os, sys
d = sys.argv[1]
rows = sum(1 for _ in open(os.path.join(d, "runs.csv"))) - 1
for name in ("insertion_errors.png", "traces.png"):
    open(os.path.join(d, name), "w").write("drawn from %d runs\n" % rows)
EOF
"${kmc[@]}" --out "$work/fig" 2>/dev/null
head -$((kill_runs / 2 + 1)) "$work/fig/runs.csv" >"$work/fig/runs_half.csv" && mv "$work/fig/runs_half.csv" "$work/fig/runs.csv"
ROCKET6_PLOT_SCRIPT="$work/plot.py" "$bin" plot "$work/fig" >/dev/null 2>&1
check "figure of the incomplete campaign drawn" grep -q "drawn from $((kill_runs / 2)) runs" "$work/fig/traces.png"
kmc_plots=("$bin" mc "$mc_scenario" "${fast[@]}" --runs "$kill_runs" --seed 11 --traces 2)
ROCKET6_PLOT_SCRIPT="$work/plot.py" "${kmc_plots[@]}" --out "$work/fig" --resume >/dev/null 2>&1
check "resumed campaign: exit 0" test $? -eq 0
check "resumed campaign: insertion_errors.png redrawn from the $kill_runs runs" \
  grep -q "drawn from $kill_runs runs" "$work/fig/insertion_errors.png"
check "resumed campaign: traces.png redrawn from the $kill_runs runs" \
  grep -q "drawn from $kill_runs runs" "$work/fig/traces.png"
# Without a plotter that works the stale figures are removed, not kept.
head -$((kill_runs / 2 + 1)) "$work/fig/runs.csv" >"$work/fig/runs_half.csv" && mv "$work/fig/runs_half.csv" "$work/fig/runs.csv"
ROCKET6_PLOT_SCRIPT="$work/no_such_plot.py" "${kmc_plots[@]}" --out "$work/fig" --resume >/dev/null 2>&1
check "resumed campaign, no plotter: no stale figure" test ! -e "$work/fig/insertion_errors.png" -a ! -e "$work/fig/traces.png"

# --- Another command's directory -------------------------------------------------------------
mkdir -p "$user/sw"
printf 'rocket6 sweep\n' >"$user/sw/.rocket6"
printf 'point\n' >"$user/sw/sweep.csv"
refused "mc --out a sweep directory" \
  "$user/sw: is a sweep \('rocket6 sweep'\), not a Monte Carlo campaign \('rocket6 mc'\)" \
  "${mc[@]}" --runs 3 --out "$user/sw"
refused "mc-merge --out a sweep directory" "$user/sw: is a sweep \('rocket6 sweep'\)" \
  "$bin" mc-merge "$user/s0" "$user/s1" --out "$user/sw"

echo "promise_campaign: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
