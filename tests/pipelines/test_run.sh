#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `regolith pour` / `run` / `info` end to end on a tiny bed:
#  - a run killed with SIGKILL mid-way and resumed from its checkpoint gives a time series and
#    final state bit-identical (h5diff, no tolerance) to a run never interrupted;
#  - SIGINT checkpoints and exits 1; resuming gives the same bits again;
#  - a truncated checkpoint is refused (exit 2) with a clear message, the previous good one is
#    still there and resumes to the same bits;
#  - a bed poured for another scene, an unreadable bed file and a malformed scene exit 2 with
#    messages naming the file, line and key.
set -u
regolith=$(readlink -f "$1"); src=$(readlink -f "$2")
scene=$src/tests/pipelines/tiny.ini
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }

"$regolith" pour "$scene" -o bed.h5 --quiet > pour.out 2>&1
check "pour writes a bed" "[ -f bed.h5 ] && grep -q 'depth 2 x median height' pour.out"

"$regolith" run "$scene" --bed bed.h5 -o a.h5 --quiet --checkpoint-steps 40000 > a.out 2>&1
check "uninterrupted run" "[ -f a.h5 ] && [ ! -f a.h5.ckpt ] && [ ! -f a.h5.snapshots ]"
check "run prints where the results are" "grep -q 'results: a.h5' a.out"
"$regolith" info a.h5 > info.out 2>&1
check "info prints the summary" "grep -q 'bed depth' info.out && grep -q 'rise cycle' info.out && grep -q 'particle-steps/s' info.out"
check "xdmf sidecar" "grep -q 'a.h5:/particles/all/position/value' a.xdmf"

# the renderer reads the run file the engine wrote (issue: offscreen renderer)
"$regolith" render a.h5 --frame 0 --color layer --width 320 --height 320 -o first.png > r1.out 2>&1
check "render one snapshot of a real run file" "[ -s first.png ] && head -c 8 first.png | od -An -c | grep -q 'P   N   G'"
"$regolith" render a.h5 --all --width 160 --height 160 -o frames --quiet > r2.out 2>&1
nsnap=$(grep -o 'snapshots: [0-9]*' info.out | grep -o '[0-9]*')
check "render every snapshot ($nsnap) as numbered frames" "[ \$(ls frames/*.png | wc -l) = $nsnap ] && [ $nsnap -gt 5 ]"

same() { # the time series, the snapshots and the final state, bit for bit (h5diff exits 0 for
  # datasets of different shapes, "not comparable", so that is checked too)
  local g out
  for g in /observables /particles; do
    out=$(h5diff -c "$1" "$2" "$g" "$g" 2>&1) || return 1
    if echo "$out" | grep -qi "not comparable"; then return 1; fi
  done
  return 0
}
# the comparison can fail: a run of another seed differs
"$regolith" run "$scene" --bed bed.h5 -o other.h5 --quiet --steps 20000 > /dev/null 2>&1
check "the comparison tells runs apart (a shorter run is not the same)" "! same a.h5 other.h5"

# wait until the run's checkpoint and the one before it exist, then kill it
run_until_prev() { # $1 = output name, $2 = signal
  "$regolith" run "$scene" --bed bed.h5 -o "$1" --quiet --checkpoint-steps 40000 > "$1.out" 2>&1 &
  local pid=$!
  for _ in $(seq 1 600); do
    [ -f "$1.ckpt.prev" ] && break
    sleep 0.05
  done
  kill "-$2" "$pid" 2>/dev/null
  wait "$pid"; echo $? > "$1.rc"
}

run_until_prev b.h5 KILL
check "killed run left checkpoints and no run file" "[ -f b.h5.ckpt ] && [ -f b.h5.ckpt.prev ] && [ ! -f b.h5 ]"
"$regolith" run --resume b.h5.ckpt --quiet > b2.out 2>&1
check "resume after SIGKILL finishes" "[ -f b.h5 ]"
check "resumed run is bit-identical to the uninterrupted one" "same a.h5 b.h5"

run_until_prev c.h5 INT
check "SIGINT exits 1 after a checkpoint" "[ \$(cat c.h5.rc) = 1 ] && grep -q 'resume with --resume' c.h5.out"
"$regolith" run --resume c.h5.ckpt --quiet > c2.out 2>&1
check "resume after SIGINT is bit-identical" "same a.h5 c.h5"

run_until_prev d.h5 KILL
size=$(stat -c %s d.h5.ckpt)
head -c $((size / 2)) d.h5.ckpt > d.trunc && mv d.trunc d.h5.ckpt
"$regolith" run --resume d.h5.ckpt --quiet > d2.out 2>&1; rc=$?
check "a truncated checkpoint is refused with exit 2" "[ $rc = 2 ] && grep -q 'truncated or corrupt' d2.out"
check "the message points at the previous checkpoint" "grep -q 'd.h5.ckpt.prev' d2.out && [ -f d.h5.ckpt.prev ]"
"$regolith" run --resume d.h5.ckpt.prev -o d.h5 --quiet > d3.out 2>&1
check "the previous checkpoint resumes to the same bits" "same a.h5 d.h5"

sed 's/^count = 150/count = 140/' "$scene" > other.ini
"$regolith" run other.ini --bed bed.h5 -o x.h5 --quiet > mm.out 2>&1; rc=$?
check "a mismatched bed is refused with exit 2" "[ $rc = 2 ] && grep -q 'bed was poured with \[particles\] count = 150, the scene has 140' mm.out"
echo junk > junk.h5
"$regolith" run "$scene" --bed junk.h5 -o x.h5 --quiet > junk.out 2>&1; rc=$?
check "an unreadable bed is refused with exit 2" "[ $rc = 2 ] && grep -q 'junk.h5: not a readable HDF5 bed file' junk.out"
printf '[particles]\ncount = -3\n[shaking]\nomega = fast\n' > bad.ini
"$regolith" run bad.ini --quiet > bad.out 2>&1; rc=$?
check "a malformed scene exits 2 naming file, line and key" "[ $rc = 2 ] && grep -q 'bad.ini:2: \[particles\] count' bad.out && grep -q 'bad.ini:4: \[shaking\] omega' bad.out"
"$regolith" run "$scene" --cycles 2 --steps 5 > both.out 2>&1; rc=$?
check "--cycles with --steps is a usage error" "[ $rc = 2 ]"

echo "$fails failed"
[ "$fails" = 0 ]
