#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The M14 campaign's plans (issue 14), without running anything:
#  1. every data/plans/m14/*.ini, reduced/*.ini and campaign/*.ini expands with `regolith sweep plan` (exit 0,
#     no error line), and each reduced plan has its full form (a full plan may have none: it is
#     left to a cluster);
#  2. `sweep run PLAN -o TMP --slurm-dry-run` for the full restitution grid (fig03) and the full
#     rise-against-restitution plan (fig04, with --chunk 4) prints the two array scripts: the
#     runs array has one task per run (per K runs with --chunk K), the pours array one task per
#     bed, counts taken from `sweep plan`'s own line, the task lines exec `sweep task DIR
#     "$SLURM_ARRAY_TASK_ID"` (--bed for the pours), and nothing is submitted;
#  3. the plan keys persist and snapshots: a plan setting them gives every scenes/ID.ini
#     `[stop] persist` and `[output] snapshot_every`; bad values are FILE:LINE: [plan] KEY errors,
#     all at once, exit 2, and no folder is made.
# usage: test_m14_plans.sh REGOLITH SOURCE_ROOT
set -u
regolith=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
plans=$src/data/plans/m14

# 1. every plan expands
n=0
for f in "$plans"/*.ini "$plans"/reduced/*.ini "$plans"/campaign/*.ini; do
  [ -f "$f" ] || continue
  n=$((n + 1))
  "$regolith" sweep plan "$f" >"$tmp/out" 2>"$tmp/err"; rc=$?
  if [ $rc -ne 0 ] || [ -s "$tmp/err" ] || ! grep -q "^plan .* runs (" "$tmp/out"; then
    fail "sweep plan ${f#"$src"/}: exit $rc: $(head -c 600 "$tmp/err")"
  fi
done
[ $n -ge 2 ] || fail "no plans under $plans"
ok "$n M14 plans expand with sweep plan"
for f in "$plans"/reduced/*.ini; do
  [ -f "$plans/$(basename "$f")" ] || fail "reduced/$(basename "$f") has no full form"
done
ok "each reduced plan has its full form$(for f in "$plans"/*.ini; do [ -f "$plans/reduced/$(basename "$f")" ] || printf ' (%s: full only)' "$(basename "$f" .ini)"; done)"

# 2. the Slurm scripts of two full plans
dry() { # PLAN CHUNK
  local plan=$plans/$1.ini chunk=$2 out=$tmp/$1
  "$regolith" sweep plan "$plan" >"$tmp/plan.out" 2>&1 || { fail "$1: sweep plan failed"; return; }
  local runs beds
  runs=$(sed -n 's/.* = \([0-9]*\) runs (.*/\1/p' "$tmp/plan.out")
  beds=$(sed -n 's/.*, \([0-9]*\) beds\{0,1\} to pour$/\1/p' "$tmp/plan.out")
  [ -n "$runs" ] && [ -n "$beds" ] || { fail "$1: no run/bed counts in: $(head -1 "$tmp/plan.out")"; return; }
  local tasks=$(( (runs + chunk - 1) / chunk ))
  PATH=/nonexistent "$regolith" sweep run "$plan" -o "$out" --slurm-dry-run --chunk "$chunk" \
    >"$tmp/dry" 2>&1; local rc=$?
  [ $rc -eq 0 ] || { fail "$1: --slurm-dry-run exit $rc: $(head -c 600 "$tmp/dry")"; return; }
  # the printed text holds two scripts: the pours (first) and the runs
  awk '/^# .*beds.sbatch/{s=1} /^# .*sweep.sbatch/{s=2} s==1' "$tmp/dry" >"$tmp/beds.txt"
  awk '/^# .*sweep.sbatch/{s=2} s==2' "$tmp/dry" >"$tmp/runs.txt"
  grep -qx "#SBATCH --array=0-$((beds - 1))" "$tmp/beds.txt" \
    && grep -q "^exec '.*regolith' sweep task '$out' \"\$SLURM_ARRAY_TASK_ID\" --bed$" "$tmp/beds.txt" \
    && grep -q "($beds pours\{0,1\}; submitted first)" "$tmp/beds.txt" \
    && ok "$1: the pours array has $beds task(s), one per bed, each 'sweep task DIR ID --bed'" \
    || fail "$1: pours script (want --array=0-$((beds - 1))): $(cat "$tmp/beds.txt")"
  grep -qx "#SBATCH --array=0-$((tasks - 1))" "$tmp/runs.txt" \
    && grep -q "^exec '.*regolith' sweep task '$out' \"\$SLURM_ARRAY_TASK_ID\" --chunk $chunk$" "$tmp/runs.txt" \
    && grep -q "($runs runs in $tasks tasks; submitted with --dependency=afterok:BEDS_JOB)" "$tmp/runs.txt" \
    && grep -qx "#SBATCH --requeue" "$tmp/runs.txt" \
    && ok "$1: the runs array has $tasks task(s) for $runs runs (--chunk $chunk)" \
    || fail "$1: runs script (want --array=0-$((tasks - 1))): $(cat "$tmp/runs.txt")"
  [ "$(grep -c '^run	' "$out/sweep.tsv")" -eq "$runs" ] && [ "$(ls "$out/scenes" | grep -c '^r')" -eq "$runs" ] \
    && [ ! -e "$out/slurm-jobs.txt" ] && [ -z "$(ls "$out/runs")" ] \
    && ok "$1: manifest and $runs scenes written, nothing run or submitted" \
    || fail "$1: the folder after a dry run: $(ls "$out")"
}
dry fig03-restitution-grid 1
dry fig04-rise-vs-restitution 4

# 3. persist and snapshots
cat >"$tmp/ps.ini" <<EOF
[plan]
name = ps
scene = quick
persist = 4
snapshots = 2.5
[axis e]
keys = material.eps_n
values = 0.3, 0.6
EOF
PATH=/nonexistent "$regolith" sweep run "$tmp/ps.ini" -o "$tmp/ps" --slurm-dry-run >"$tmp/out" 2>&1 \
  || fail "persist/snapshots plan: $(cat "$tmp/out")"
n_ok=0
for s in "$tmp"/ps/scenes/r*.ini; do
  awk '/^\[/{sec=$0} sec=="[stop]" && $1=="persist" && $3=="4" {p=1}
       sec=="[output]" && $1=="snapshot_every" && $3=="2.5" {q=1} END{exit !(p && q)}' "$s" \
    && n_ok=$((n_ok + 1)) || fail "$(basename "$s"): no [stop] persist = 4 and [output] snapshot_every = 2.5"
done
[ $n_ok -eq 2 ] && ok "persist = 4, snapshots = 2.5 -> [stop] persist and [output] snapshot_every in both runs' scenes" \
  || fail "persist/snapshots: $n_ok of 2 scenes"
# without the keys a run keeps the scene's (quick.ini: persist 1 or absent, no snapshots)
cat >"$tmp/plain.ini" <<EOF
[plan]
name = plain
scene = quick
[axis e]
keys = material.eps_n
values = 0.3
EOF
PATH=/nonexistent "$regolith" sweep run "$tmp/plain.ini" -o "$tmp/plain" --slurm-dry-run >/dev/null 2>&1
s=$(ls "$tmp"/plain/scenes/r*.ini | head -1)
awk '/^\[/{sec=$0} sec=="[output]" && $1=="snapshot_every" && $3!="0" {bad=1} END{exit bad}' "$s" \
  && ok "without snapshots = ... the runs write no snapshots" || fail "plain plan: $(grep snapshot_every "$s")"
bad_plan() { # NAME PERSIST SNAPSHOTS ('-': empty)
  local p=$2 q=$3
  [ "$p" = - ] && p=; [ "$q" = - ] && q=
  printf '[plan]\nname = %s\nscene = quick\npersist = %s\nsnapshots = %s\n[axis e]\nkeys = material.eps_n\nvalues = 0.3\n' \
    "$1" "$p" "$q" >"$tmp/$1.ini"
}
for c in "zero 0 -1" "frac 2.5 often" "huge 1e30 inf" "empty - -"; do
  set -- $c
  bad_plan "$1" "$2" "$3"
  "$regolith" sweep run "$tmp/$1.ini" -o "$tmp/$1.out" --slurm-dry-run >"$tmp/out" 2>"$tmp/err"; rc=$?
  [ $rc -eq 2 ] && grep -q "^$tmp/$1.ini:4: \[plan\] persist: " "$tmp/err" \
    && grep -q "^$tmp/$1.ini:5: \[plan\] snapshots: " "$tmp/err" && [ ! -e "$tmp/$1.out" ] \
    && ok "persist = $2, snapshots = $3 -> exit 2: $(head -1 "$tmp/err" | sed "s|$tmp/||")" \
    || fail "persist = $2, snapshots = $3: exit $rc: $(cat "$tmp/err")"
done
"$regolith" sweep --keys | grep -q "persist" && "$regolith" sweep --keys | grep -q "snapshots" \
  && ok "sweep --keys lists persist and snapshots" || fail "sweep --keys lacks persist/snapshots"

echo "$n_fail failure(s)"
[ $n_fail -eq 0 ]
