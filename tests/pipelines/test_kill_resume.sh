#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Fault injection (issue 11): SIGKILL at random moments, including inside checkpoint writes,
# over TRIALS runs of the tiny bed (tests/pipelines/tiny.ini) checkpointing every 2000 steps
# (about every 10 ms, so a good share of the kills land inside a write); one run in three is
# killed a second time while resuming. Every run is then resumed to the end and compared with a
# run never interrupted (and never checkpointed) on every group, /summary included, minus its
# two wall-clock attributes (same_run.sh). The delays come from a seeded generator
# (REGOLITH_FAULT_SEED, default 11; TRIALS default 12), so a failure can be replayed; where a
# kill lands depends on the machine's speed, and the counts are printed.
set -u
regolith=$(readlink -f "$1"); src=$(readlink -f "$2")
scene=$src/tests/pipelines/tiny.ini
trials=${TRIALS:-12}
RANDOM=${REGOLITH_FAULT_SEED:-11}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0
"$regolith" pour "$scene" -o bed.h5 --quiet > /dev/null 2>&1 || { echo "FAIL: pour"; exit 1; }
t0=$(date +%s.%N)
"$regolith" run "$scene" --bed bed.h5 -o ref.h5 --quiet > /dev/null 2>&1 || { echo "FAIL: reference"; exit 1; }
t1=$(date +%s.%N)
# delays spread over the run's own length on this machine, in ms
span=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%d", (b - a) * 1000 * 1.1 + 50 }')
echo "reference run: $span ms (with margin); $trials trials, seed ${REGOLITH_FAULT_SEED:-11}"
before=0 between=0 inside=0 after=0 second=0
# kill_at MS CMD...: run CMD in the background, SIGKILL it after MS ms; sets landed
kill_at() {
  local ms=$1; shift
  "$@" > /dev/null 2>&1 &
  local pid=$!
  sleep "$(awk -v m="$ms" 'BEGIN { printf "%.3f", m / 1000 }')"
  if kill -KILL "$pid" 2>/dev/null; then wait "$pid" 2>/dev/null; killed=1; else wait "$pid"; killed=0; fi
}
classify() { # $1 = output name; sets landed (no subshell: the counts are kept)
  if [ $killed = 0 ]; then after=$((after+1)); landed="finished before the kill"
  elif [ -e "$1.ckpt.tmp" ]; then inside=$((inside+1)); landed="inside a checkpoint write"
  elif [ -e "$1.ckpt" ]; then between=$((between+1)); landed="between checkpoints"
  else before=$((before+1)); landed="before the first checkpoint"; fi
}
for k in $(seq 1 "$trials"); do
  o=t$k.h5
  ms=$(( (RANDOM * 32768 + RANDOM) % span ))
  kill_at $ms "$regolith" run "$scene" --bed bed.h5 -o $o --quiet --checkpoint-steps 2000
  classify $o; where=$landed
  # before any checkpoint there is nothing to resume: the run starts over (--force: a
  # temporary file of a kill inside the first checkpoint write is no run to keep)
  if [ ! -e $o ] && [ $((k % 3)) = 0 ] && [ -e $o.ckpt ]; then
    ms2=$(( (RANDOM * 32768 + RANDOM) % (span / 2 + 1) ))
    kill_at $ms2 "$regolith" run --resume $o.ckpt --quiet
    second=$((second+1)); classify $o; where="$where; resume killed after $ms2 ms: $landed"
  fi
  if [ ! -e $o ]; then
    # a checkpoint is at its name at every moment (a kill never leaves only .prev)
    if [ -e $o.ckpt ]; then "$regolith" run --resume $o.ckpt --quiet > r$k.out 2>&1
    elif [ -e $o.ckpt.prev ]; then echo "only $o.ckpt.prev is left" > r$k.out
    else "$regolith" run "$scene" --bed bed.h5 -o $o --quiet --force > r$k.out 2>&1; fi
  fi
  if [ -f $o ] && bash "$src/tests/pipelines/same_run.sh" ref.h5 $o 2> diff$k.out && \
     [ -z "$(ls $o.* 2>/dev/null | grep -v '\.xdmf$')" ]; then
    echo "ok: trial $k, killed after $ms ms ($where): resumed bit-identical, nothing left over"
  else
    echo "FAIL: trial $k, killed after $ms ms ($where): $(head -c 300 diff$k.out r$k.out 2>/dev/null) $(ls $o.* 2>/dev/null)"
    fails=$((fails+1))
  fi
done
echo "kills: $before before the first checkpoint, $between between checkpoints, $inside inside a checkpoint write, $after after the end; $second resumes killed again"
echo "$fails failed"
[ "$fails" = 0 ]
