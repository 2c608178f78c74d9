#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `regolith sweep` end to end on the tiny --test-size bed:
#  1. plan errors: every problem of a bad plan at once as FILE:LINE: [section] key: ..., exit 2;
#     an axis value failing the scene's validation reports every bad combination with its values
#     before anything runs (no folder made);
#  2. `sweep plan` expands a 10^4-run plan in under a second; ids are stable (a value added to an
#     axis keeps the old ids); runs that only change material share a bed;
#  3. `sweep run` locally; a rerun redoes nothing (same inode and mtime); an interrupted sweep
#     (SIGINT) resumes and gives bit-identical observables; a run file that no longer reads back
#     is rerun; a run that fails (its output's temporary name is taken) is retried once, reported
#     by status with its error and log, and rerun by the next invocation; another plan's folder
#     is refused naming its first differing run; -j follows the affinity mask (taskset);
#  4. `regolith run DIR/scenes/ID.ini --bed DIR/beds/BED.h5` reproduces a run bit for bit, and the
#     run file's /bed group names the bed and its material; `run --bed` accepts a bed poured with
#     another mu_s and refuses one with another particle count;
#  5. status / collect; --slurm-dry-run prints the array scripts; without sbatch on PATH, or with
#     an sbatch that refuses, --slurm fails with a clear message and leaves nothing submitted (a
#     pours job accepted before the runs were refused is scancelled); tasks run by hand (what the
#     arrays run) give the local pool's table.
# usage: test_sweep.sh REGOLITH SOURCE_ROOT
set -u
regolith=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
scene=$src/data/scenes/quick.ini

# 1. plan errors, all at once
cat >"$tmp/bad.ini" <<EOF
[plan]
name = bad
scene = $scene
combine = sideways
seeds = 3..1
frob = 1

[axis a]
keys = material.eps_n, material.nonsense
values = 0.1:0.9:0

[axis b]
keys = scene.seed
values =

[axis c]
EOF
"$regolith" sweep plan "$tmp/bad.ini" >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] || fail "bad plan exited $rc, want 2"
for want in "bad.ini:4: \[plan\] combine" "bad.ini:5: \[plan\] seeds" "bad.ini:6: \[plan\] frob: unknown key" \
            "bad.ini:9: \[axis a\] keys: 'material.nonsense' is not a scene key" \
            "bad.ini:10: \[axis a\] values: range" "bad.ini:13: \[axis b\] keys: 'scene.seed' cannot be an axis" \
            "bad.ini:14: \[axis b\] values: the axis is empty" "bad.ini:16: \[axis c\] keys: missing"; do
  grep -q "$want" "$tmp/err" || fail "bad plan: no '$want' in: $(cat "$tmp/err")"
done
ok "bad plan -> 2 with $(grep -c ': \[' "$tmp/err") errors at once"

cat >"$tmp/badval.ini" <<EOF
[plan]
name = badval
scene = $scene
seeds = 1..2
[axis eps]
keys = material.eps_n
values = 0.5, 1.5, -2
[axis r]
keys = container.radius
values = 3, 0
EOF
"$regolith" sweep run "$tmp/badval.ini" -o "$tmp/badval" --test-size >"$tmp/out" 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] || fail "bad values exited $rc, want 2"
n=$(grep -c "fails the scene's validation" "$tmp/err")
[ "$n" -eq 5 ] || fail "bad values: $n bad combinations reported, want 5: $(cat "$tmp/err")"
grep -q "material.eps_n = 1.5, container.radius = 3" "$tmp/err" || fail "bad values: the values are not named"
grep -q "\[material\] eps_n" "$tmp/err" || fail "bad values: the scene's message is missing"
[ ! -e "$tmp/badval" ] || fail "bad values: the output folder was made before validating"
ok "bad axis values -> 2, $n bad combinations named, nothing made"

expect2() {
  "$regolith" sweep "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [ $rc -eq 2 ] && grep -q "regolith sweep" "$tmp/err" && ok "sweep $* -> 2" || fail "sweep $* exited $rc, want 2 with a message"
}
expect2
expect2 bogus
expect2 run
expect2 run "$src/data/plans/test-eps.ini"
expect2 run "$src/data/plans/test-eps.ini" -o "$tmp/x" -j 0
expect2 run "$src/data/plans/test-eps.ini" -o "$tmp/x" --chunk 2
expect2 task "$tmp/nowhere" 0
expect2 status
# sweep plan --estimate (issue 14): one line per plan and a total, the same numbers as each
# plan's own `sweep plan`; a bad plan among them is reported, left out of the total, exit 2
plans="$src/data/plans/test-eps.ini $src/data/plans/restitution.ini $src/data/plans/critical-speed.ini"
"$regolith" sweep plan --estimate $plans >"$tmp/est" 2>"$tmp/est.err" || fail "sweep plan --estimate exited $?: $(cat "$tmp/est.err")"
[ "$(wc -l <"$tmp/est")" -eq 4 ] || fail "--estimate: want 3 plan lines and a total: $(cat "$tmp/est")"
want_runs=0 want_hours=0
for p in $plans; do
  line=$("$regolith" sweep plan "$p" | head -n 1)
  n=$(echo "$line" | sed -E 's/.* = ([0-9]+) runs.*/\1/')
  grep -q "^$p: plan .*: $n runs" "$tmp/est" || fail "--estimate: no line '$p: ... $n runs' in $(cat "$tmp/est")"
  h=$("$regolith" sweep plan "$p" | sed -nE 's/^estimated CPU time at most ([^ ]+) CPU-hours.*/\1/p')
  grep -q "^$p: .* at most $h CPU-hours" "$tmp/est" || fail "--estimate: $p's CPU-hours differ from sweep plan's $h"
  want_runs=$((want_runs + n))
done
grep -Eq "^total: 3 plans, $want_runs runs, [0-9]+ beds, at most [0-9.e+]+ CPU-hours$" "$tmp/est" || fail "--estimate total: $(tail -n 1 "$tmp/est"), want $want_runs runs"
tot=$(awk -F'at most ' '/^total/ {split($2, a, " "); print a[1]}' "$tmp/est")
sum=$(awk -F'at most ' '!/^total/ {split($2, a, " "); s += a[1]} END {printf "%.3g", s}' "$tmp/est")
[ "$tot" = "$sum" ] || fail "--estimate total $tot CPU-hours is not the sum $sum of the lines"
printf '[plan]\nname = x\n' >"$tmp/half.ini"
"$regolith" sweep plan --estimate "$src/data/plans/test-eps.ini" "$tmp/half.ini" >"$tmp/est2" 2>"$tmp/est2.err"; rc=$?
[ $rc -eq 2 ] && grep -q "half.ini:.* scene: missing" "$tmp/est2.err" && grep -q "^total: 1 plan, 4 runs, 2 beds.*1 of 2 plans have errors" "$tmp/est2" \
  || fail "--estimate with a bad plan: rc $rc, $(cat "$tmp/est2" "$tmp/est2.err")"
ok "sweep plan --estimate: one line per plan, the total, a bad plan named and not counted"
"$regolith" sweep --keys | grep -q "^axis NAME  values" || fail "--keys lists no axis values"
"$regolith" sweep --help | grep -q "exit codes" || fail "--help gives no exit codes"

# 2. a 10^4-run plan in under a second; stable ids; shared beds
cat >"$tmp/big.ini" <<EOF
[plan]
name = big
scene = $scene
seeds = 1..5
[axis eps]
keys = material.eps_n, material.eps_t
values = 0.05:1:0.05
[axis mu]
keys = material.mu_s
values = 0.1:5:0.1
[axis w]
keys = shaking.omega_ratio
values = 2, 3.5
EOF
TIMEFORMAT='%U %S %R'
{ time "$regolith" sweep plan "$tmp/big.ini" >"$tmp/big.out" 2>&1 || fail "big plan: $(cat "$tmp/big.out")"; } 2>"$tmp/time"
read -r tu ts tr <"$tmp/time"
grep -q "= 10000 runs" "$tmp/big.out" || fail "big plan: $(head -2 "$tmp/big.out")"
grep -q "5 beds to pour" "$tmp/big.out" || fail "big plan: runs that only change material and shaking must share 5 beds: $(head -1 "$tmp/big.out")"
# CPU time, not wall time: the machine may be shared (wall time is printed). A sanitizer build
# runs several times slower, so there the bound is 5 s.
limit=1.0
ldd "$regolith" 2>/dev/null | grep -q libasan && limit=5.0
awk -v u="$tu" -v s="$ts" -v l="$limit" 'BEGIN { exit !(u + s < l) }' && ok "10^4-run plan expanded in $tu s user + $ts s system ($tr s wall; limit $limit s)" \
  || fail "10^4-run plan took $tu s user + $ts s system, want < $limit s"

plan=$src/data/plans/test-eps.ini
"$regolith" sweep plan "$plan" --test-size --runs | grep "^  run" | awk '{print $2}' >"$tmp/ids1"
sed 's/^values = 0.5, 0.7$/values = 0.5, 0.6, 0.7/' "$plan" | sed "s|^scene = .*|scene = $scene|" >"$tmp/plus.ini"
"$regolith" sweep plan "$tmp/plus.ini" --test-size --runs | grep "^  run" | awk '{print $2}' >"$tmp/ids2"
"$regolith" sweep plan "$plan" --test-size --runs | grep "^  run" | awk '{print $2}' >"$tmp/ids1b"
[ "$(wc -l <"$tmp/ids2")" -eq 6 ] || fail "--runs lists $(wc -l <"$tmp/ids2") runs, want 6"
cmp -s "$tmp/ids1" "$tmp/ids1b" || fail "ids differ between two expansions of one plan"
[ -z "$(comm -23 <(sort "$tmp/ids1") <(sort "$tmp/ids2"))" ] && ok "adding a value keeps the old run ids" \
  || fail "adding a value renamed runs: $(comm -23 <(sort "$tmp/ids1") <(sort "$tmp/ids2"))"

# 3. local runs, resume, refusal
"$regolith" sweep run "$plan" -o "$tmp/a" --test-size -j 2 >"$tmp/a.out" 2>"$tmp/a.err" || fail "sweep run: $(tail -3 "$tmp/a.err")"
[ "$(ls "$tmp/a/runs"/*.h5 | wc -l)" -eq 4 ] || fail "sweep run: $(ls "$tmp/a/runs")"
[ "$(ls "$tmp/a/beds"/*.h5 | wc -l)" -eq 2 ] || fail "sweep run: 2 beds (one per seed) expected: $(ls "$tmp/a/beds")"
grep -q "all 4 runs done" "$tmp/a.err" || fail "no final line: $(tail -2 "$tmp/a.err")"
"$regolith" sweep status "$tmp/a" >"$tmp/st" || fail "status of a finished sweep exited non-zero: $(cat "$tmp/st")"
grep -q "runs 4 done, 0 running, 0 failed, 0 pending" "$tmp/st" || fail "status: $(cat "$tmp/st")"
stat -c '%i %Y' "$tmp/a/runs"/*.h5 >"$tmp/stat1"
"$regolith" sweep run "$plan" -o "$tmp/a" --test-size -j 2 >/dev/null 2>"$tmp/a2.err" || fail "rerun failed"
stat -c '%i %Y' "$tmp/a/runs"/*.h5 >"$tmp/stat2"
cmp -s "$tmp/stat1" "$tmp/stat2" && grep -q "6 already finished" "$tmp/a2.err" && ok "a rerun redoes nothing" \
  || fail "a rerun touched finished runs: $(head -2 "$tmp/a2.err")"
cp "$tmp/a/summary.csv" "$tmp/a-summary.csv"
"$regolith" sweep collect "$tmp/a" >/dev/null || fail "collect"
cut -d, -f1-16,19- "$tmp/a/summary.csv" >"$tmp/c1"; cut -d, -f1-16,19- "$tmp/a-summary.csv" >"$tmp/c2"
cmp -s "$tmp/c1" "$tmp/c2" || fail "collect twice gives different tables"
head -1 "$tmp/a/summary.csv" | grep -q "^run_id,plan,material.eps_n,material.eps_t,seed,bed_id,surfaced,rise_cycle,rise_cycle_phase2,rise_cycle_phase3,rise_cycle_phase4,rise_time_s,rise_speed_cm_s,final_intruder_z_cm,bed_depth_cm,cycles_run,run_time_s,particle_steps_per_s,t_end_s,threshold_at_rise_cm,rise_cycle_persist,rise_cycle_median,frac_above_after_rise,frac_at_surface,max_ratio,final_ratio,z_l_mean_last_half_cm,n_tests,n_sparse_tests,convection_cm_cycle,convection_se_cm_cycle,v_axis_cm_cycle,v_wall_cm_cycle,mixing_final,mixing_half_cycle,regolith_version,git_revision$" \
  || fail "summary.csv columns: $(head -1 "$tmp/a/summary.csv")"
h5dump -H "$tmp/a/summary.h5" | grep -q 'DATASET "rise_cycle"' || fail "summary.h5 has no /runs/rise_cycle"
h5dump -H "$tmp/a/summary.h5" | grep -q 'DATASET "rise_cycle_persist"' || fail "summary.h5 has no /runs/rise_cycle_persist"
[ "$(wc -l <"$tmp/a/points.csv")" -eq 3 ] || fail "points.csv: $(cat "$tmp/a/points.csv")"

# a run file that no longer reads back is rerun
victim=$(ls "$tmp/a/runs"/*.h5 | head -1)
echo garbage >"$victim"
"$regolith" sweep status "$tmp/a" >"$tmp/st"; rc=$?
[ $rc -eq 1 ] && grep -q "3 done" "$tmp/st" || fail "status with a broken run file exited $rc: $(cat "$tmp/st")"
"$regolith" sweep run "$plan" -o "$tmp/a" --test-size -j 2 >/dev/null 2>"$tmp/a3.err" || fail "rerun after corruption failed"
grep -q "start $(basename "$victim" .h5)" "$tmp/a3.err" && [ "$(grep -c 'sweep: start' "$tmp/a3.err")" -eq 1 ] \
  && ok "a broken run file (and only it) is rerun" || fail "broken run: $(cat "$tmp/a3.err")"

# a run that fails is retried once, then reported (status names its error and log); the next
# invocation runs it again. The fault: its run file's temporary name is taken by a folder.
victim=$(ls "$tmp/a/runs"/*.h5 | tail -1)
vid=$(basename "$victim" .h5)
rm "$victim"; mkdir "$victim.tmp"
"$regolith" sweep run "$plan" -o "$tmp/a" --test-size -j 2 >/dev/null 2>"$tmp/f.err"; rc=$?
[ $rc -eq 1 ] && grep -q "$vid failed (.*); retrying it once" "$tmp/f.err" && grep -q "FAILED $vid" "$tmp/f.err" \
  && [ "$(grep -c "start $vid" "$tmp/f.err")" -eq 2 ] && ok "a failing run is retried once, then reported" \
  || fail "failing run: exit $rc: $(cat "$tmp/f.err")"
"$regolith" sweep status "$tmp/a" >"$tmp/st"; rc=$?
[ $rc -eq 1 ] && grep -q "^failed  run $vid: .*tmp.*(log .*logs/$vid.log)" "$tmp/st" && grep -q "3 done, 0 running, 1 failed" "$tmp/st" \
  && ok "status: $(grep "^failed" "$tmp/st" | cut -c1-120)" || fail "status of a failed run: $(cat "$tmp/st")"
rmdir "$victim.tmp"
"$regolith" sweep run "$plan" -o "$tmp/a" --test-size -j 2 >/dev/null 2>&1 && "$regolith" sweep status "$tmp/a" >"$tmp/st" \
  && grep -q "4 done, 0 running, 0 failed" "$tmp/st" || fail "the failed run did not recover: $(cat "$tmp/st")"

# interrupted sweep resumes to the same bits
sed 's/^cycles = .*/cycles = 20/; s/^checkpoint_minutes = .*/checkpoint_minutes = 0/' "$plan" | sed "s|^scene = .*|scene = $scene|" >"$tmp/long.ini"
"$regolith" sweep run "$tmp/long.ini" -o "$tmp/full" --test-size -j 2 --quiet 2>/dev/null || fail "uninterrupted long sweep"
"$regolith" sweep run "$tmp/long.ini" -o "$tmp/int" --test-size -j 2 >"$tmp/int.err" 2>&1 &
pid=$!
for _ in $(seq 300); do grep -q "start r" "$tmp/int.err" && break; sleep 0.1; done
sleep 1
kill -INT $pid
wait $pid; rc=$?
[ $rc -eq 1 ] || fail "interrupted sweep exited $rc, want 1"
grep -q "checkpointed\|interrupted" "$tmp/int.err" || fail "no checkpoint message: $(tail -3 "$tmp/int.err")"
"$regolith" sweep run "$tmp/long.ini" -o "$tmp/int" --test-size -j 2 >"$tmp/int2.err" 2>&1 || fail "resume: $(tail -3 "$tmp/int2.err")"
same=1
for f in "$tmp/full/runs"/*.h5; do
  h5diff -r "$f" "$tmp/int/runs/$(basename "$f")" /observables /observables >/dev/null 2>&1 || { same=0; fail "resumed $(basename "$f") differs"; }
done
[ $same = 1 ] && ok "an interrupted sweep resumes ($(grep -c resuming "$tmp/int2.err") from checkpoints) to bit-identical observables"
cut -d, -f1-16,19- "$tmp/full/summary.csv" >"$tmp/c1"; cut -d, -f1-16,19- "$tmp/int/summary.csv" >"$tmp/c2"
cmp -s "$tmp/c1" "$tmp/c2" || fail "the interrupted sweep's table differs"

# another plan's folder
sed 's/^values = 0.5, 0.7$/values = 0.5, 0.9/' "$plan" | sed "s|^scene = .*|scene = $scene|" >"$tmp/other.ini"
"$regolith" sweep run "$tmp/other.ini" -o "$tmp/a" --test-size >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 2 ] && grep -q "holds another plan's runs.*material.eps_n,material.eps_t = 0.7, seed" "$tmp/err" && ok "another plan's folder refused: $(head -1 "$tmp/err" | cut -c1-150)" \
  || fail "another plan's folder: exit $rc: $(cat "$tmp/err")"
"$regolith" sweep run "$tmp/plus.ini" -o "$tmp/a" --test-size -j 2 >/dev/null 2>"$tmp/err" && grep -q "6 already finished" "$tmp/err" \
  && ok "a value added to the axis adds runs and keeps the old ones" || fail "extended plan: $(head -3 "$tmp/err")"

# 4. by hand, the bed record, the bed check
id=$(awk -F'\t' '$1 == "run" && $2 == 0 {print $3}' "$tmp/a/sweep.tsv")
bedi=$(awk -F'\t' '$1 == "run" && $2 == 0 {print $6}' "$tmp/a/sweep.tsv")
bed=$(awk -F'\t' -v b="$bedi" '$1 == "bed" && $2 == b {print $3}' "$tmp/a/sweep.tsv")
"$regolith" run "$tmp/a/scenes/$id.ini" --bed "$tmp/a/beds/$bed.h5" -o "$tmp/byhand.h5" --quiet >/dev/null 2>&1 || fail "regolith run by hand"
h5diff -r "$tmp/a/runs/$id.h5" "$tmp/byhand.h5" /observables /observables >/dev/null 2>&1 && \
  h5diff -r "$tmp/a/runs/$id.h5" "$tmp/byhand.h5" /particles /particles >/dev/null 2>&1 && ok "regolith run reproduces run $id bit for bit" \
  || fail "regolith run by hand differs from the sweep's run $id"
h5dump -a /bed/file "$tmp/a/runs/$id.h5" | grep -q "beds/$bed.h5" || fail "the run file does not name its bed"
h5dump -a /bed/material "$tmp/a/runs/$id.h5" | grep -q "\[material\] mu_s = 0.69999" || fail "the run file does not give the bed's material"
sed 's/^mu_s = .*/mu_s = 0.3/' "$tmp/a/scenes/$id.ini" >"$tmp/mu.ini"
grep -q "^mu_s = 0.3" "$tmp/mu.ini" || fail "could not make the mu_s scene"
"$regolith" run "$tmp/mu.ini" --bed "$tmp/a/beds/$bed.h5" --cycles 0.5 -o "$tmp/mu.h5" --quiet >/dev/null 2>"$tmp/err" \
  && ok "run --bed accepts a bed poured with another mu_s" || fail "run --bed refused another mu_s: $(cat "$tmp/err")"
awk '/^\[particles\]/ {p=1} p && /^count/ {print "count = 119"; p=0; next} {print}' "$tmp/a/scenes/$id.ini" >"$tmp/n.ini"
"$regolith" run "$tmp/n.ini" --bed "$tmp/a/beds/$bed.h5" --cycles 0.5 -o "$tmp/n.h5" --quiet >/dev/null 2>"$tmp/err" \
  && fail "run --bed accepted another particle count" || { grep -q "\[particles\] count" "$tmp/err" && ok "run --bed refuses another particle count" || fail "bed check message: $(cat "$tmp/err")"; }

# 5. Slurm scripts without a cluster
"$regolith" sweep run "$plan" -o "$tmp/s" --test-size --slurm-dry-run --partition debug --time 1:00:00 --array-max 2 --chunk 3 --sbatch-arg=--mem=1G >"$tmp/dry" 2>&1 \
  || fail "dry run: $(cat "$tmp/dry")"
grep -q "#SBATCH --array=0-1%2" "$tmp/dry" && grep -q "sweep task .* --chunk 3" "$tmp/dry" && grep -q "#SBATCH --requeue" "$tmp/dry" \
  && grep -q '#SBATCH --partition="debug"' "$tmp/dry" && grep -q "#SBATCH --array=0-1%2" "$tmp/s/sweep.sbatch" \
  && grep -q "sweep task .* --bed" "$tmp/s/beds.sbatch" && ok "--slurm-dry-run writes and prints the two array scripts" \
  || fail "dry run script: $(cat "$tmp/dry")"
PATH=/nonexistent "$regolith" sweep run "$plan" -o "$tmp/s" --test-size --slurm >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "sbatch is not on PATH.*nothing was submitted" "$tmp/err" && ok "no sbatch: $(cut -c1-100 "$tmp/err")" \
  || fail "no sbatch: exit $rc: $(cat "$tmp/err")"
mkdir -p "$tmp/fake"; printf '#!/bin/sh\necho "sbatch: error: invalid partition specified: nope" >&2\nexit 1\n' >"$tmp/fake/sbatch"; chmod +x "$tmp/fake/sbatch"
PATH=$tmp/fake:$PATH "$regolith" sweep run "$plan" -o "$tmp/s" --test-size --slurm --partition nope >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "sbatch refused.*invalid partition.*nothing was submitted" "$tmp/err" && ok "sbatch refusing: clear message" \
  || fail "sbatch refusing: exit $rc: $(cat "$tmp/err")"
# the pours accepted, the runs refused: the pours job is cancelled, nothing is left submitted
printf '#!/bin/sh\ncase "$*" in *beds.sbatch*) echo 4242;; *) echo "sbatch: error: QOSMaxSubmitJobPerUserLimit" >&2; exit 1;; esac\n' >"$tmp/fake/sbatch"
printf '#!/bin/sh\necho "$*" >>"%s/scancelled"\n' "$tmp" >"$tmp/fake/scancel"; chmod +x "$tmp/fake/sbatch" "$tmp/fake/scancel"
PATH=$tmp/fake:$PATH "$regolith" sweep run "$plan" -o "$tmp/s" --test-size --slurm >"$tmp/out" 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "QOSMaxSubmitJobPerUserLimit.*the beds job was cancelled: nothing is left submitted" "$tmp/err" \
  && grep -qx "4242" "$tmp/scancelled" && ok "runs refused after the pours: the pours job 4242 is cancelled" \
  || fail "half submission: exit $rc: $(cat "$tmp/err") scancel: $(cat "$tmp/scancelled" 2>/dev/null)"
# -j defaults to the CPUs this process may use
if command -v taskset >/dev/null; then
  taskset -c 0 "$regolith" sweep run "$tmp/plus.ini" -o "$tmp/a" --test-size 2>&1 | grep -q "; 1 at a time" \
    && ok "-j defaults to the affinity mask (taskset -c 0: 1 at a time)" || fail "-j default ignores the affinity mask"
fi
h5dump -H "$tmp/a/summary.h5" | grep -q 'GROUP "points"' && h5dump -d /points/material.eps_n "$tmp/a/summary.h5" | grep -q '"0.5"' \
  || fail "summary.h5 /points lacks the axis values"

# tasks run by hand (what the arrays do), on the dry run's fresh folder: without its bed a task
# fails and says why; after the pours it runs its chunk
"$regolith" sweep task "$tmp/s" 1 --chunk 3 >/dev/null 2>"$tmp/err"; rc=$?
[ $rc -eq 1 ] && grep -q "not poured" "$tmp/err" && grep -q "failed .*not poured" <("$regolith" sweep status "$tmp/s") \
  && ok "a task whose bed is missing fails and status shows why" || fail "task without its bed: exit $rc: $(cat "$tmp/err")"
"$regolith" sweep task "$tmp/s" 0 --bed >/dev/null 2>&1 && "$regolith" sweep task "$tmp/s" 1 --bed >/dev/null 2>&1 \
  && "$regolith" sweep task "$tmp/s" 0 --chunk 3 >/dev/null 2>"$tmp/err" || fail "tasks by hand: $(tail -2 "$tmp/err")"
"$regolith" sweep status "$tmp/s" >"$tmp/st"; rc=$?
[ $rc -eq 1 ] && grep -q "runs 3 done, 0 running, 1 failed, 0 pending" "$tmp/st" && ok "tasks by hand: $(tail -1 "$tmp/st" | cut -c1-90)" || fail "status after a task: $(cat "$tmp/st")"
"$regolith" sweep task "$tmp/s" 1 --chunk 3 >/dev/null 2>"$tmp/err" && "$regolith" sweep status "$tmp/s" >"$tmp/st" \
  && "$regolith" sweep collect "$tmp/s" >/dev/null || fail "the last task: $(cat "$tmp/err" "$tmp/st")"
cut -d, -f1-16,19- "$tmp/s/summary.csv" >"$tmp/c1"; cut -d, -f1-16,19- "$tmp/a-summary.csv" >"$tmp/c2"
cmp -s "$tmp/c1" "$tmp/c2" && ok "tasks by hand give the local pool's table" || fail "task table differs: $(diff "$tmp/c1" "$tmp/c2" | head -4)"

[ $n_fail -eq 0 ] && echo "all sweep tests passed" || echo "$n_fail sweep test(s) failed"
exit $((n_fail > 0))
