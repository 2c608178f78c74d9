#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `regolith pour` / `run` / `info` end to end on a tiny bed:
#  - a run killed with SIGKILL mid-way and resumed from its checkpoint gives a time series and
#    final state bit-identical (h5diff, no tolerance) to a run never interrupted;
#  - SIGINT checkpoints and exits 1; resuming gives the same bits again;
#  - a truncated checkpoint is refused (exit 2) with a clear message, the previous good one is
#    still there and resumes to the same bits;
#  - a bed poured for another scene, an unreadable bed file and a malformed scene exit 2 with
#    messages naming the file, line and key;
#  - a run from a bed records it (/bed); a run stopped by a fatal overlap leaves a run file
#    that info and render read;
#  - a run on 2 threads gives the same run file, bit for bit.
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
check "xdmf sidecar" "grep -q 'a.h5:/xdmf/position/0<' a.xdmf && grep -q 'Name=\"velocity\"' a.xdmf && grep -q 'Name=\"container\"' a.xdmf"

# the renderer reads the run file the engine wrote (issue: offscreen renderer)
"$regolith" render a.h5 --frame 0 --color layer --width 320 --height 320 -o first.png > r1.out 2>&1
check "render one snapshot of a real run file" "[ -s first.png ] && head -c 8 first.png | od -An -c | grep -q 'P   N   G'"
"$regolith" render a.h5 --all --width 160 --height 160 -o frames --quiet > r2.out 2>&1
nsnap=$(grep -o 'snapshots: [0-9]*' info.out | grep -o '[0-9]*')
check "render every snapshot ($nsnap) as numbered frames" "[ \$(ls frames/*.png | wc -l) = $nsnap ] && [ $nsnap -gt 5 ]"

same() { # every group bit for bit: /particles, /observables, /parameters (every attribute and
  # dataset) and /summary except its two wall-clock attributes; h5diff exits 0 for datasets of
  # different shapes ("not comparable"), so that is checked too
  bash "$src/tests/pipelines/same_run.sh" "$1" "$2"
}
# the comparison can fail: a run of another seed differs
"$regolith" run "$scene" --bed bed.h5 -o other.h5 --quiet --steps 20000 > /dev/null 2>&1
check "the comparison tells runs apart (a shorter run is not the same)" "! same a.h5 other.h5"
# two threads, each on a slab of the bed (core/engine/domain.c): the same bits
OMP_WAIT_POLICY=passive "$regolith" run "$scene" --bed bed.h5 -o t2.h5 --quiet --threads 2 \
  --checkpoint-steps 40000 > t2.out 2>&1
check "2 threads give the same run file as 1, bit for bit" "same a.h5 t2.h5"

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

# a --steps run resumed is the same file as the uninterrupted one, /summary included (it said
# "stopped by cycles": the steps option was not restored on resume)
"$regolith" run "$scene" --bed bed.h5 -o s1.h5 --quiet --steps 150000 > /dev/null 2>&1
"$regolith" run "$scene" --bed bed.h5 -o s2.h5 --quiet --steps 150000 --checkpoint-steps 40000 > s2.out 2>&1 &
pid=$!
for _ in $(seq 1 600); do [ -f s2.h5.ckpt.prev ] && break; sleep 0.05; done
kill -KILL $pid 2>/dev/null; wait $pid 2>/dev/null
"$regolith" run --resume s2.h5.ckpt --quiet > s2r.out 2>&1
check "a resumed --steps run says stopped by steps" "h5dump -a /summary/stopped_by s2.h5 | grep -q '\"steps\"'"
check "a resumed --steps run is bit-identical, /summary and /parameters included" "same s1.h5 s2.h5"

# a checkpoint copied to another folder (with its snapshot spool) resumes there
run_until_prev e.h5 KILL
mkdir -p moved && mv e.h5.ckpt e.h5.snapshots moved/ && rm -f e.h5.ckpt.prev
"$regolith" run --resume moved/e.h5.ckpt --quiet > e2.out 2>&1; rc=$?
check "a checkpoint moved to another folder resumes, writing beside it" "[ $rc = 0 ] && [ -f moved/e.h5 ] && [ ! -f moved/e.h5.snapshots ] && same a.h5 moved/e.h5"

# a leftover temporary checkpoint (a kill inside a checkpoint write) is removed by the resume
run_until_prev t.h5 KILL
cp t.h5.ckpt t.h5.ckpt.tmp
"$regolith" run --resume t.h5.ckpt --quiet > t2.out 2>&1
check "a leftover .ckpt.tmp is removed after a successful resume" "[ -f t.h5 ] && [ ! -e t.h5.ckpt.tmp ] && [ ! -e t.h5.ckpt.prev ]"

# a checkpoint that fails its checksum names the previous good one
run_until_prev g.h5 KILL
python3 - g.h5.ckpt <<'PY'
import sys
p = sys.argv[1]; b = bytearray(open(p, 'rb').read())
# flip bytes in the last quarter (compressed, checksummed datasets), not the superblock
for k in range(len(b) * 3 // 4, len(b) - 64, 997): b[k] ^= 0x5a
open(p, 'wb').write(b)
PY
"$regolith" run --resume g.h5.ckpt --quiet > g2.out 2>&1; rc=$?
check "a corrupt checkpoint is refused with exit 2 and names the good .prev" "[ $rc = 2 ] && grep -q 'still there: regolith run --resume g.h5.ckpt.prev' g2.out"
"$regolith" run --resume g.h5.ckpt.prev --quiet > g3.out 2>&1
check "the named .prev resumes to the same bits" "same a.h5 g.h5"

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

# a run from a bed records it (issue 12): /bed file, seed, material and hash, as sweeps do
check "run --bed records its bed in /bed" "h5dump -a /bed/file a.h5 | grep -q '\"bed.h5\"' && h5dump -a /bed/material a.h5 | grep -q 'material\] mu_s = 0.69999' && h5dump -a /bed/hash a.h5 | grep -q '\"[0-9a-f]\{16\}\"'"
# a run the engine stops with a fatal overlap leaves its run file (issue 14): shaken at
# w~ = 400 a sphere overlaps the floor by more than half its radius within a few steps
sed 's/^\[stop\]/[shaking]\nomega_ratio = 400\n\n[stop]/' "$scene" > crash.ini
"$regolith" run crash.ini --bed bed.h5 -o crash.h5 --quiet > crash.out 2>&1; rc=$?
check "a crashed run exits 1 and says where its run file is" "[ $rc = 1 ] && grep -q 'overlaps wall 0 by' crash.out && grep -q 'the run up to this error is in crash.h5' crash.out"
"$regolith" info crash.h5 > crash_info.out 2>&1
check "the crashed run's file reads back, stopped by the error" "grep -q 'stopped by error: step' crash_info.out && [ ! -f crash.h5.snapshots ]"
"$regolith" render crash.h5 -o crash.png --quiet > crash_r.out 2>&1
check "the crashed run's last snapshot renders" "[ -s crash.png ]"

echo "$fails failed"
[ "$fails" = 0 ]
