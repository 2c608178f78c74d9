#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fault injection into `regolith sweep` (issue 24): a sweep folder is a database. On a plan of
# one bed and two runs of tests/pipelines/tiny.ini (a few seconds each), and the --test-size
# test-eps plan for the full disk; every resumed sweep's summary.csv is compared with an
# uninterrupted one's, the wall-clock columns (run_time_s, particle_steps_per_s) cut:
#  1. two processes: a second `sweep run` and a `sweep collect` on a folder a run holds are
#     refused (exit 1) naming the holder's pid; `collect --wait` and `run --wait` queue behind it;
#  2. SIGKILL of the parent alone: its workers are gone within 2 s (they checkpoint and stop),
#     and the resume finishes the same table;
#  3. SIGKILL of the whole process group: the resume finishes the same table;
#  4. a state/ID.running mark naming a live regolith process on this host: that run is not
#     started (exit 1, the holder named), the others are; once it is gone a rerun finishes;
#  5. links in the state folder (ID.running, ID.failed) to files outside: never written through;
#  6. a full disk at every write of a sweep (tmpfs of 16 kB to 700 kB, as root; skipped
#     otherwise): exit 0 or 1, never a crash, "no space left on device" when 1, no .tmp left;
#     once space is freed the rerun finishes the same table; "free some space" appears only for
#     errors about space (a table renamed onto a folder, a run file whose .tmp is a folder).
# usage: test_sweep_faults.sh REGOLITH SOURCE_ROOT
set -u
regolith=$(readlink -f "$1") src=$(readlink -f "$2")
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -KILL -- "-$p" 2>/dev/null; kill -KILL "$p" 2>/dev/null; done
  umount "$tmp/disk" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
cd "$tmp" || exit 1
cat >plan.ini <<EOF
[plan]
name = faults
scene = $src/tests/pipelines/tiny.ini
seeds = 1
cycles = 16
stop = cycles
checkpoint_minutes = 0
[axis eps]
keys = material.eps_n, material.eps_t
values = 0.5, 0.7
EOF
# the table without its wall-clock columns
cut_table() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) drop[i] = ($i == "run_time_s" || $i == "particle_steps_per_s") }
           { line = ""; for (i = 1; i <= NF; i++) if (!drop[i]) line = line $i ","; print line }' "$1"
}
same_table() { cut_table "$1/summary.csv" >a.cut; cut_table "$2/summary.csv" >b.cut; cmp -s a.cut b.cut; }
# wait_for COND [TENTHS]: poll COND every 0.1 s, at most TENTHS (default 300) times
wait_for() { local n=${2:-300}; while [ "$n" -gt 0 ]; do eval "$1" && return 0; sleep 0.1; n=$((n - 1)); done; return 1; }
# the pids of the live processes named by DIR's running marks of runs (not beds)
run_marks() { cat "$1"/state/r*.running 2>/dev/null | awk '{print $2}'; }
# alive PID: a process that is not a zombie (a dead orphan waits for init to reap it)
alive() { local st; st=$(ps -o stat= -p "$1" 2>/dev/null) && [ -n "$st" ] && [ "${st#Z}" = "$st" ]; }
start() { setsid "$regolith" sweep run plan.ini -o "$1" -j 2 >"$1.out" 2>&1 & bg=$!; pids+=("$bg"); }

"$regolith" sweep run plan.ini -o ref -j 2 --quiet >ref.out 2>&1 || { echo "FAIL: the reference sweep: $(cat ref.out)"; exit 1; }
ok "the reference sweep"

# 1. two processes on one folder
start two; first=$bg
wait_for "grep -q \" $first run\" two/sweep.lock 2>/dev/null" || fail "the first run never locked two/"
"$regolith" sweep run plan.ini -o two -j 2 >second.out 2>&1; rc=$?
[ $rc = 1 ] && grep -q "two is in use by \`regolith sweep run\` (pid $first on " second.out &&
    ok "a second sweep run is refused naming the holder" || fail "second sweep run: exit $rc: $(cat second.out)"
"$regolith" sweep collect two >collect.out 2>&1; rc=$?
[ $rc = 1 ] && grep -q "in use by \`regolith sweep run\` (pid $first" collect.out &&
    ok "a collect during the run is refused naming the holder" || fail "collect during a run: exit $rc: $(cat collect.out)"
"$regolith" sweep collect two --wait >cwait.out 2>&1 & cw=$!
"$regolith" sweep run plan.ini -o two -j 2 --wait >rwait.out 2>&1 & rw=$!
wait "$first"; rc1=$?
wait "$cw"; rcc=$?
wait "$rw"; rcr=$?
[ $rc1 = 0 ] && [ $rcc = 0 ] && [ $rcr = 0 ] && grep -q "3 already finished" rwait.out &&
    ok "collect --wait and run --wait queue behind it (the queued run finds all 3 jobs done)" ||
    fail "queued: run $rc1, collect --wait $rcc, run --wait $rcr: $(cat two.out cwait.out rwait.out)"
same_table ref two && ok "... the same table" || fail "two processes: the table differs: $(diff a.cut b.cut)"

# 2. SIGKILL of the parent alone
start orphan; parent=$bg
wait_for "[ \$(run_marks orphan | wc -l) = 2 ]" || fail "the runs never started: $(cat orphan.out)"
sleep 1
workers=$(run_marks orphan)
kill -KILL "$parent"
gone() { for w in $workers; do alive "$w" && return 1; done; return 0; }
wait_for gone 20 && ok "SIGKILL of the parent: its workers ($(echo $workers)) are gone within 2 s" ||
    fail "SIGKILL of the parent: workers $(for w in $workers; do alive "$w" && echo "$w"; done) run on"
wait_for gone
"$regolith" sweep run plan.ini -o orphan -j 2 >orphan2.out 2>&1 || fail "resume after killing the parent: $(cat orphan2.out)"
same_table ref orphan && ok "... the resume finishes the same table" || fail "parent killed: the table differs: $(diff a.cut b.cut)"

# 3. SIGKILL of the whole process group
start group; leader=$bg
wait_for "[ \$(run_marks group | wc -l) = 2 ]" || fail "the runs never started: $(cat group.out)"
sleep 1
kill -KILL -- "-$leader"
wait "$leader" 2>/dev/null
"$regolith" sweep run plan.ini -o group -j 2 >group2.out 2>&1 || fail "resume after killing the group: $(cat group2.out)"
same_table ref group && ok "SIGKILL of the group: the resume finishes the same table" ||
    fail "group killed: the table differs: $(diff a.cut b.cut)"

# 4. a running mark naming a live regolith process on this host
ids=$("$regolith" sweep plan plan.ini --runs | awk '/^  run /{sub(":", "", $2); print $2}')
run1=$(echo "$ids" | head -n 1)
mkdir -p bin busy/state; cp "$(command -v sleep)" bin/regolith
bin/regolith 60 & holder=$!; pids+=("$holder")
echo "$(hostname) $holder" >"busy/state/$run1.running"
"$regolith" sweep run plan.ini -o busy -j 2 >busy.out 2>&1; rc=$?
[ $rc = 1 ] && grep -q "not starting $run1: it is being run by pid $holder on " busy.out &&
    [ ! -e "busy/runs/$run1.h5" ] && [ "$(ls busy/runs/*.h5 | wc -l)" = 1 ] &&
    ok "a run marked by a live process is not started (exit 1, named), the other is" ||
    fail "a live running mark: exit $rc: $(cat busy.out)"
kill "$holder"; wait "$holder" 2>/dev/null
"$regolith" sweep run plan.ini -o busy -j 2 >busy2.out 2>&1 && same_table ref busy &&
    ok "... once that process is gone, a rerun finishes the same table" || fail "rerun after the mark's process ended: $(cat busy2.out)"

# 5. links in the state folder
mkdir -p links/state
for id in $ids; do
  for k in running failed; do echo precious >"outside.$id.$k"; ln -s "$tmp/outside.$id.$k" "links/state/$id.$k"; done
done
"$regolith" sweep run plan.ini -o links -j 2 >links.out 2>&1 || fail "sweep run with state links: $(cat links.out)"
n_bad=0
for f in outside.*; do [ "$(cat "$f")" = precious ] || n_bad=$((n_bad + 1)); done
[ $n_bad = 0 ] && [ -z "$(find links/state -type l)" ] && ok "state links (.running, .failed) are never written through" ||
    fail "$n_bad outside files written through the state links"
same_table ref links || fail "links: the table differs"

# 6. a full disk at every write of a sweep; "free some space" only about space
small=small.ini # one bed, two runs of the --test-size bed: ~0.5 MB
sed 's/^seeds = .*/seeds = 1/' "$src/data/plans/test-eps.ini" >"$small"
"$regolith" sweep run "$small" -o small_ref --test-size -j 2 --quiet >/dev/null 2>&1 || fail "the small reference sweep"
mkdir isdir; cp -r small_ref isdir/s; rm isdir/s/summary.h5; mkdir isdir/s/summary.h5
"$regolith" sweep collect isdir/s >isdir.out 2>&1; rc=$?
[ $rc = 1 ] && grep -q "summary.h5: Is a directory" isdir.out && ! grep -q "free some space" isdir.out &&
    [ -z "$(find isdir -name '*.tmp')" ] && ok "a table that cannot be renamed: exit 1, no 'free some space', no .tmp" ||
    fail "rename onto a folder: exit $rc: $(cat isdir.out)"
"$regolith" pour "$src/tests/pipelines/tiny.ini" -o bed.h5 --quiet >/dev/null 2>&1
mkdir r.h5.tmp
"$regolith" run "$src/tests/pipelines/tiny.ini" --bed bed.h5 -o r.h5 --quiet --cycles 2 >r.out 2>&1
grep -q "kept in its checkpoint" r.out && ! grep -q "free some space" r.out &&
    ok "a run file whose .tmp is a folder: no 'free some space'" || fail "run with r.h5.tmp a folder: $(cat r.out)"
mkdir disk
if [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=64k tmpfs disk 2>/dev/null; then
  umount disk
  n_sizes=0 n_full=0 fails_before=$n_fail
  for kb in 16 150 300 450 700; do
    mount -t tmpfs -o size=${kb}k tmpfs disk
    "$regolith" sweep run "$small" -o disk/s --test-size -j 2 >full.out 2>&1; rc=$?
    leftovers=$(find disk -name '*.tmp')
    if [ $rc -gt 1 ] || [ -n "$leftovers" ] || { [ $rc = 1 ] && ! grep -q "no space left on device" full.out; }; then
      fail "disk of ${kb} kB: exit $rc, leftovers '$leftovers': $(tail -3 full.out)"
    fi
    [ $rc = 1 ] && n_full=$((n_full + 1))
    grep -q "free some space" full.out && ! grep -q "no space left on device" full.out &&
        fail "disk of ${kb} kB: 'free some space' for an error not about space: $(cat full.out)"
    mount -o remount,size=16m disk
    "$regolith" sweep run "$small" -o disk/s --test-size -j 2 >grown.out 2>&1 && same_table small_ref disk/s ||
        fail "disk of ${kb} kB, space freed: the rerun does not finish the same table: $(tail -3 grown.out)"
    umount disk
    n_sizes=$((n_sizes + 1))
  done
  [ $n_fail = "$fails_before" ] &&
      ok "full disk at $n_sizes sizes ($n_full of them full): exit 0 or 1, said, nothing left, resumed to the same table"
else
  echo "skip: the full disk needs root (a tmpfs)"
fi

echo "$n_fail failed"
[ $n_fail = 0 ]
