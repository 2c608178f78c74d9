#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A full disk never loses a run (issue 11, item 1: output to a 2 MB tmpfs crashed with SIGSEGV
# in H5F__close_cb at exit, and when the final run-file write failed no checkpoint remained).
# On a small tmpfs (root, as CI runs; otherwise `ulimit -f` stands in, and the output says which):
#  - the run file does not fit: exit 1 (not 139), "no space left on device writing ... (needs
#    ~N kB ...)", no partial file, the finished run kept in its checkpoint; once space is freed
#    `--resume` writes the file, the same bits as a run that never failed;
#  - a checkpoint does not fit mid-run: exit 1, the previous checkpoint kept and named; resumed
#    once space is freed, the same bits;
#  - a bed does not fit: exit 1, a message, nothing left behind.
set -u
regolith=$(readlink -f "$1"); src=$(readlink -f "$2")
scene=$src/tests/pipelines/tiny.ini
same="bash $src/tests/pipelines/same_run.sh"
tmp=$(mktemp -d); mnt=$tmp/disk
trap 'umount "$mnt" 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$tmp"; mkdir "$mnt"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }

"$regolith" pour "$scene" -o bed.h5 --quiet > /dev/null 2>&1 || { echo "FAIL: pour"; exit 1; }
"$regolith" run "$scene" --bed bed.h5 -o ref.h5 --quiet > /dev/null 2>&1 || { echo "FAIL: reference run"; exit 1; }

mode=ulimit # REGOLITH_TEST_DISK=ulimit forces the stand-in
if [ "${REGOLITH_TEST_DISK:-}" != ulimit ] && [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=64k tmpfs "$mnt" 2>/dev/null; then mode=tmpfs; fi
echo "full disk simulated with: $mode"
# disk SIZE: a fresh disk of SIZE kB (tmpfs), or a per-file limit of SIZE kB (ulimit -f)
disk() { if [ $mode = tmpfs ]; then umount "$mnt"; mount -t tmpfs -o size=${1}k tmpfs "$mnt"; fi; lim=$1; }
# grow: free space (tmpfs: resized, the files kept; ulimit: no limit)
grow() { if [ $mode = tmpfs ]; then mount -o remount,size=16m "$mnt"; fi; lim=unlimited; }
on() { ( ulimit -f $( [ $mode = ulimit ] && echo $lim || echo unlimited ); "$regolith" "$@" ); }
nospace='no space left on device|file size limit exceeded'

# 1. the run file (~560 kB) does not fit; the spool (~140 kB) and final checkpoint (~260 kB) do
disk 700; [ $mode = ulimit ] && disk 400
on run "$scene" --bed bed.h5 -o "$mnt/r.h5" --quiet > r.out 2>&1; rc=$?
check "run file does not fit: exit 1, not a crash" "[ $rc = 1 ]"
check "the message says why, which file and what it needs" "grep -Eq \"($nospace) writing $mnt/r.h5.tmp \\(needs ~[0-9]+ kB\" r.out"
check "the message says the run is kept and how to finish it" "grep -q \"finished run is kept in its checkpoint.*--resume $mnt/r.h5.ckpt\" r.out"
check "no partial run file, the checkpoint and spool kept" "[ ! -e $mnt/r.h5 ] && [ ! -e $mnt/r.h5.tmp ] && [ -f $mnt/r.h5.ckpt ] && [ -f $mnt/r.h5.snapshots ]"
grow
"$regolith" run --resume "$mnt/r.h5.ckpt" --quiet > r2.out 2>&1; rc=$?
check "once space is freed --resume writes the run file" "[ $rc = 0 ] && [ -f $mnt/r.h5 ] && [ ! -e $mnt/r.h5.ckpt ]"
check "... the same bits as the run that never failed (/summary included)" "$same ref.h5 $mnt/r.h5"

# 2. a checkpoint does not fit mid-run (checkpoints every 40000 steps)
rm -f "$mnt"/*
disk 600; [ $mode = ulimit ] && disk 200
on run "$scene" --bed bed.h5 -o "$mnt/c.h5" --quiet --checkpoint-steps 40000 > c.out 2>&1; rc=$?
check "a checkpoint does not fit: exit 1" "[ $rc = 1 ]"
check "... with the reason and the checkpoint kept" "grep -Eq \"checkpoint: ($nospace) writing $mnt/c.h5.ckpt.tmp\" c.out && grep -q \"the run is kept up to cycle [0-9.]* in $mnt/c.h5.ckpt\" c.out"
check "... the previous checkpoint is in place, no temporary file" "[ -f $mnt/c.h5.ckpt ] && [ ! -e $mnt/c.h5.ckpt.tmp ]"
grow
"$regolith" run --resume "$mnt/c.h5.ckpt" --quiet > c2.out 2>&1; rc=$?
check "once space is freed the run resumes to the same bits" "[ $rc = 0 ] && $same ref.h5 $mnt/c.h5"

# 3. a bed does not fit (~92 kB)
rm -f "$mnt"/*
disk 48
on pour "$scene" -o "$mnt/b.h5" --quiet > b.out 2>&1; rc=$?
check "a bed that does not fit: exit 1 with the reason" "[ $rc = 1 ] && grep -Eq \"($nospace) writing $mnt/b.h5.tmp\" b.out"
check "... nothing left behind" "[ -z \"\$(ls -A $mnt)\" ]"

echo "$fails failed"
[ "$fails" = 0 ]
