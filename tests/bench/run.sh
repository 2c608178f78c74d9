#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# regolith's benchmarks (issue 7), one command from a clean clone:
#   bash tests/bench/run.sh [quick|peers|rise]    (peers: section 1 only)
# Builds (build/, default options) if needed, installs lammps and liggghts from Debian if
# missing, pours and caches M14's default bed (build/tests/bench/bed1800.txt), then prints:
#   1. throughput against LAMMPS and LIGGGHTS on the same bed, same steps, closest model
#   2. threads (1 vs 2, bit-identity)    3. cost against size    4. what a scene does not need
#   5. run time against error (+ PNG)    6. stability stress
# Environment: BENCH_STEPS (default 36140 = one shaking cycle), BENCH_REPEAT (default 3),
# BUILD (default build). Timings are wall clock, median of BENCH_REPEAT runs, one process at
# a time; on a shared machine expect noise and read the CPU-time figures as well.
set -euo pipefail
cd "$(dirname "$0")/../.."
QUICK=${1:-}
BUILD=${BUILD:-build}
STEPS=${BENCH_STEPS:-36140}
REPEAT=${BENCH_REPEAT:-3}
[ "$QUICK" = quick ] && STEPS=${BENCH_STEPS:-5000} && REPEAT=${BENCH_REPEAT:-1}
# `run.sh rise` runs everything plus the rise-cycle runs of item 5

# OpenMP threads spin at the barriers instead of sleeping (libgomp's default sleeps soon,
# and a step of the default bed is ~25 us: waking a thread costs more than the step)
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-active}

bash .ci/install-deps --bench
[ -d "$BUILD" ] || meson setup "$BUILD" >/dev/null
meson compile -C "$BUILD" >/dev/null
B="$BUILD/tests/bench/regolith-bench"
BED="$BUILD/tests/bench/bed1800.txt"
OUT="$BUILD/tests/bench/out"
mkdir -p "$OUT"
"$B" pour "$BED"

# Section 1 runs every code on the same CPU: this machine's two vCPUs differ in speed by up to
# ~30 % (measured: the same binary at 5.5e7 on one and 7.4e7 on the other), so unpinned
# comparisons mostly measure where the scheduler put each process.
CPU=${BENCH_CPU:-0}
PIN=""
command -v taskset >/dev/null && PIN="taskset -c $CPU"
median() { sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
echo "== machine: $cpu, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "== kernels: $("$B" isa "$BED" 2>/dev/null || echo '?'), build: $BUILD ($(meson configure "$BUILD" 2>/dev/null | awk '$1=="native"{print "native="$2}'))"

echo
echo "== 1. throughput: the settled 1801-sphere bed, $STEPS steps, one core (${PIN:-unpinned}), median of $REPEAT"
"$B" export "$BED" "$STEPS" "$OUT" >/dev/null
reg=(); regc=(); lmp_t=(); lmp_c=(); lig_t=(); lig_c=()
TIME=/usr/bin/time
for r in $(seq "$REPEAT"); do
  line=$($PIN "$B" shake "$BED" "$STEPS" 1 | awk '/^RATE/{print $2, $4}')
  reg+=("${line% *}"); regc+=("${line#* }")
  if command -v lmp >/dev/null; then
    (cd "$OUT" && OMP_NUM_THREADS=1 $PIN $TIME -f "%U %S" -o lammps.time lmp -in in.lammps -log lammps.log -screen none)
    lmp_t+=("$(awk '/^Loop time/{print $4}' "$OUT/lammps.log")")
    lmp_c+=("$(awk '{print $1 + $2}' "$OUT/lammps.time")")
  fi
  if command -v liggghts >/dev/null; then
    (cd "$OUT" && $PIN $TIME -f "%U %S" -o liggghts.time liggghts -in in.liggghts -log liggghts.log -screen none)
    lig_t+=("$(awk '/^Loop time/{print $4}' "$OUT/liggghts.log")")
    lig_c+=("$(awk '{print $1 + $2}' "$OUT/liggghts.time")")
  fi
done
N=1801
R=$(printf '%s\n' "${reg[@]}" | median); RC=$(printf '%s\n' "${regc[@]}" | median)
rate() { awk -v n=$N -v s="$STEPS" -v t="$1" 'BEGIN{print n*s/t}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", a/b}'; }
printf '%-30s %14s %10s %14s %10s\n' "code" "wall p-steps/s" "regolith/x" "CPU p-steps/s" "regolith/x"
printf '%-30s %14.4g %10s %14.4g %10s\n' "regolith ($("$B" isa "$BED") kernels)" "$R" "1.00" "$RC" "1.00"
best=0; bestc=0
if [ ${#lmp_t[@]} -gt 0 ]; then
  L=$(rate "$(printf '%s\n' "${lmp_t[@]}" | median)"); LC=$(rate "$(printf '%s\n' "${lmp_c[@]}" | median)")
  printf '%-30s %14.4g %10s %14.4g %10s\n' "LAMMPS $(cd "$OUT" && lmp -h | awk '/^Large-scale/{print $(NF-5),$(NF-4),$(NF-3)}' | head -1)" "$L" "$(ratio "$R" "$L")" "$LC" "$(ratio "$RC" "$LC")"
  best=$L; bestc=$LC
fi
if [ ${#lig_t[@]} -gt 0 ]; then
  G=$(rate "$(printf '%s\n' "${lig_t[@]}" | median)"); GC=$(rate "$(printf '%s\n' "${lig_c[@]}" | median)")
  printf '%-30s %14.4g %10s %14.4g %10s\n' "LIGGGHTS 3.8.0" "$G" "$(ratio "$R" "$G")" "$GC" "$(ratio "$RC" "$GC")"
  best=$(awk -v a="$best" -v b="$G" 'BEGIN{print (a > b ? a : b)}')
  bestc=$(awk -v a="$bestc" -v b="$GC" 'BEGIN{print (a > b ? a : b)}')
fi
echo "(CPU p-steps/s: particle-steps per CPU-second of the whole process, setup included for the"
echo " peers; on a shared machine it is the steadier figure)"
[ "$best" != 0 ] && echo "regolith / fastest peer: $(ratio "$R" "$best")x wall, $(ratio "$RC" "$bestc")x CPU   (goal >= 3x, aim 5x)"
echo "(this is the first shaken cycle from rest, ~200 contacts a step on average; from the third"
echo " cycle on the fluidised bed keeps ~450-520 and a step costs ~1.6x more: section 7 times the"
echo " real 150-cycle run)"
cat <<'TXT'
Peer settings: neighbour skin 0.05 cm (regolith's default 0.1 r_small), binned, rebuilt on
demand (LAMMPS neigh_modify delay 0 every 1 check yes; LIGGGHTS delay 0); one MPI rank, one
thread; thermo output only at the end.
Model differences not closed:
 - LAMMPS 2021: no restitution-based damping for `hooke`; `damping velocity` gives a constant
   C_n (and C_t = 0.5345 C_n), exact for small-small pairs (and, in the wall fixes, for
   small-wall contacts); intruder contacts get ~28 % less damping than regolith's
   C ~ sqrt(reduced mass).
 - LAMMPS `rolling sds` is a spring-dashpot-slider (k_roll = k_t, no dashpot, slider at
   mu_r = 0.1): it carries its own spring history and reaches regolith's constant torque only
   once the spring saturates; regolith's constant-torque model has no spring.
 - LIGGGHTS `rolling_friction cdt` is the constant directional torque (same as regolith) but
   with the reduced radius as lever; walls are static primitives in the container's frame
   (gravity g(t) = -g + A w^2 sin(w t), bed started at -A w): exact for the rigid container,
   but every wall contact sees the frame's velocity, not the lab's.
 - LIGGGHTS walls multiply gamma by the particle mass: exact for small spheres on a wall, the
   intruder-wall damping is 2.6x regolith's.
 - Both peers: velocity-Verlet with half-step velocities in the dashpot and no event
   quadrature (restitution 0.482 instead of 0.5 at this dt); the tangential spring is projected
   onto the tangent plane instead of rotated with the contact frame; twisting friction (mu_t)
   is 0 in M14 and absent in the peers' inputs.
TXT
[ "$QUICK" = peers ] && exit 0

echo
TSTEPS=$((STEPS / 4))
echo "== 2. threads ($TSTEPS steps, a quarter cycle from the settled bed; median of 3 each)"
echo "load average now: $(cut -d' ' -f1-3 /proc/loadavg) (2 threads need both cores idle)"
"$B" threads "$BED" "$TSTEPS" || true

echo
SIZE_STEPS=2000; NSIZES=5
[ "$QUICK" = quick ] && SIZE_STEPS=500 && NSIZES=3
echo "== 3. cost against size (same bed depth ~22 cm, cylinder widened; $SIZE_STEPS steps of the settled bed; 1 and 2 threads)"
"$B" size "$BUILD/tests/bench" "$SIZE_STEPS" "$NSIZES"

echo
echo "== 4. what a scene does not need (2000 steps of the settled bed: the same contacts in every row)"
"$B" skip "$BED" 2000
REG="$BUILD/pipelines/regolith"
if [ -x "$REG" ]; then
  # snapshots: two shaken cycles through `regolith run` from one poured bed, with and without
  [ -f "$OUT/default-bed.h5" ] || "$REG" pour data/scenes/default.ini -o "$OUT/default-bed.h5" --quiet >/dev/null
  for snap in 1 0; do
    sc="$OUT/snap$snap.ini"
    sed 's/^\[stop\]/[output]\nsnapshot_every = '"$snap"'\n\n[stop]/' data/scenes/default.ini > "$sc"
    t=$("$REG" run "$sc" --bed "$OUT/default-bed.h5" --cycles 2 -o "$OUT/snap$snap.h5" --quiet | sed -n 's/^run: .* in \([0-9.]*\) s,.*/\1/p')
    echo "regolith run, 2 cycles, snapshot_every = $snap cycle(s): ${t:-?} s"
  done
fi
echo "stop-on-surfacing ([stop] on_surface = true) instead of 150 fixed cycles saves 1 - rise/150"
echo "of the run: 37 % for the default scene's seed 1 (surfaces at cycle 94.75), 39 % at M14's 92."

echo
echo "== 5. run time against error"
"$B" error "$BED" "$OUT/error.png" $QUICK
echo "plot: $OUT/error.png"
if [ "$QUICK" = rise ]; then
  # 5b. the default scene's rise cycle (regolith run, pour included, stop on surfacing) for a
  # few settings and seeds: ~2-3 minutes per run on one core. Only with `run.sh rise`.
  REG="$BUILD/pipelines/regolith"
  printf '%-22s %6s %12s %10s\n' "setting" "seed" "rise cycle" "run [s]"
  for setting in "k0 dt0:2.261947e9:1.851201e-6" "k0 2dt0:2.261947e9:3.702402e-6" \
                 "k0/10 dt*:2.261947e8:5.853961e-6"; do
    IFS=: read -r name kn dt <<<"$setting"
    tag=${name//[ \/*]/_}; sc="$OUT/rise-$tag.ini"
    sed 's/^\[stop\]/[stop]\non_surface = true/' data/scenes/default.ini > "$sc"
    printf '\n[numerics]\nk_n = %s\ndt = %s\n' "$kn" "$dt" >> "$sc"
    for seed in ${RISE_SEEDS:-1 2 3}; do
      log="$OUT/rise-$tag-$seed.log"
      "$REG" run "$sc" --seed "$seed" -o "$OUT/rise-$tag-$seed.h5" --quiet > "$log" 2>&1 || true
      rc=$(sed -n 's/.*surfaced (z_l > 2 median z_s) at cycle \([0-9.]*\).*/\1/p' "$log")
      t=$(sed -n 's/^run: .* in \([0-9.]*\) s,.*/\1/p' "$log")
      printf '%-22s %6s %12s %10s\n' "$name" "$seed" "${rc:-none}" "${t:-?}"
    done
  done
else
  echo "rise-cycle change: run \`bash tests/bench/run.sh rise\` (regolith run per setting and seed, ~2-3 min each)"
fi

echo
echo "== 6. stability stress"
"$B" stress "$BED"

if [ "$QUICK" != quick ] && [ -x "$BUILD/pipelines/regolith" ]; then
  echo
  echo "== 7. the full default run: regolith run data/scenes/default.ini (150 cycles, 5.42e6 steps,"
  echo "   observations, a snapshot every cycle, checkpoints every 10 min) from the poured bed of section 4"
  REG="$BUILD/pipelines/regolith"
  for th in 1 2; do
    pin=""; [ "$th" = 1 ] && pin=$PIN
    log="$OUT/full-$th.log"
    /usr/bin/time -f "%e s wall, %U s user" -o "$OUT/full-$th.time" $pin "$REG" run data/scenes/default.ini \
      --bed "$OUT/default-bed.h5" --threads "$th" -o "$OUT/full-$th.h5" --quiet > "$log" 2>&1 || true
    echo "threads $th: $(sed -n 's/^run: //p' "$log")   [$(cat "$OUT/full-$th.time")]"
    sed -n 's/^intruder surfaced/  intruder surfaced/p' "$log"
  done
  if command -v h5diff >/dev/null; then
    if h5diff -q "$OUT/full-1.h5" "$OUT/full-2.h5" /particles >/dev/null 2>&1; then
      echo "1 and 2 threads: /particles bit-identical (h5diff)"
    else
      echo "1 and 2 threads: /particles DIFFER"
    fi
  fi
  echo "(goal: under 120 s on this 2-core machine)"
fi
