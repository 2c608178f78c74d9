#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# regolith's benchmarks (issue 7), one command from a clean clone:
#   bash tests/bench/run.sh [quick|peers|rise|profile|threads]    (peers: section 1 only;
#   profile: the per-thread phase profile and the row-order experiment of core/README.md, issue
#   16; threads: the cores' latency, the 2-thread profile of the steady bed and section 7)
# Builds (build/, default options) if needed, installs lammps and liggghts from Debian if
# missing, pours and caches M14's default bed (build/tests/bench/bed1800.txt), then prints:
#   1. steady-state throughput against LAMMPS and LIGGGHTS: the same settled bed shaken 6 cycles
#      untimed, then 4 timed cycles, closest model, the bed's state (contacts, list, frame KE,
#      atoms kept) printed for every code; the first cycles from rest as a second column
#   2. threads (1 vs 2, bit-identity)    3. cost against size    4. what a scene does not need
#   5. run time against error (+ PNG)    6. stability stress
# Environment: BENCH_STEPS (default 36140 = one shaking cycle), BENCH_WARM (216840 = 6 cycles),
# BENCH_BLOCKS (4 timed runs of BENCH_STEPS), BENCH_REPEAT (default 3, the later sections),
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

latency() { echo "== the two cores now: $("$B" latency 2>&1)"; }

# section 7: the full default run on 1 and 2 threads (bit-identity checked), between two
# readings of the cores' latency
full_runs() {
  REG="$BUILD/pipelines/regolith"
  [ -f "$OUT/default-bed.h5" ] || "$REG" pour data/scenes/default.ini -o "$OUT/default-bed.h5" --quiet >/dev/null
  echo
  echo "== 7. the full default run: regolith run data/scenes/default.ini (150 cycles, 5.42e6 steps,"
  echo "   observations, a snapshot every cycle, checkpoints every 10 min) from the poured bed of section 4"
  latency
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
  latency
  echo "(goal: under 120 s on 2 cores of the AVX-512 kind)"
}


if [ "$QUICK" = threads ]; then
  # where 2 threads stand (core/README.md, "Threads"): the cores' latency, the steady bed's
  # profile on 1 and 2 threads, then the full default run on 1 and 2 threads (section 7)
  latency
  "$B" team "$BED" 216840 18070 2
  [ -x "$BUILD/pipelines/regolith" ] && full_runs
  exit 0
fi

if [ "$QUICK" = profile ]; then
  # the steady state's profile (core/README.md, "The steady state, phase by phase"): where two
  # threads spend a step, and what the order of the particle rows costs
  echo "== profile: 1 vs 2 threads on the same stretch of the steady bed (thread CPU time per phase)"
  "$B" team "$BED" 216840 10000 2
  echo
  echo "== profile: the bed after 6 cycles restarted in three row orders (CPU time, median of 3)"
  "$B" locality "$BED" 216840 36140 3
  exit 0
fi

echo
WARM=${BENCH_WARM:-216840}   # 6 cycles of 36140 steps: the bed is fluidised from cycle ~3 on
BLOCKS=${BENCH_BLOCKS:-4}
[ "$QUICK" = quick ] && WARM=${BENCH_WARM:-36140} && BLOCKS=${BENCH_BLOCKS:-2}
echo "== 1. steady state: the settled 1801-sphere bed, $WARM steps shaken untimed, then $BLOCKS timed"
echo "   runs of $STEPS steps (one cycle each); one core (${PIN:-unpinned}); every code runs this schedule"
"$B" export "$BED" "$WARM" "$STEPS" "$BLOCKS" "$OUT" >/dev/null
# peer_stats LOG: warm-up rate, steady rate (all timed steps / their loop time), slowest and
# fastest block, mean contacts and list neighbours per timed step, mean frame KE, fewest atoms
peer_stats() {
  awk -v n=1801 -v nb_=$BLOCKS '
    /^Loop time of/ { t[++nl] = $4; st[nl] = $(NF-5) + 0; if ($0 ~ /for [0-9]+ steps/) { match($0, /for [0-9]+ steps/); st[nl] = substr($0, RSTART+4, RLENGTH-10) + 0 } next }
    /^Total # of neighbors/ { if (nl > 1 && nl <= nb_ + 1) { nb += $NF; nnb++ } next }
    /^ *[0-9]+ +[0-9]+ +[-+0-9.eE]+ +[-+0-9.eE]+ +[-+0-9.eE]+ *$/ {
      if ($2 < atoms || atoms == "") atoms = $2
      if (nl == nb_ + 1 && !($1 in seen)) { seen[$1] = 1; ke += $4; c += $5; ns++ }
      next }
    END {
      if (nl < 2) { print "?"; exit }
      tt = 0; mn = 1e30; mx = 0
      for (k = 2; k <= nb_ + 1; k++) { tt += t[k]; r = n * st[k] / t[k]; if (r < mn) mn = r; if (r > mx) mx = r; ss += st[k] }
      printf "%.4g %.4g %.4g %.4g %.4g %.4g %.4g %d\n", n * st[1] / t[1], n * ss / tt, mn, mx,
             ns ? c / ns : 0, nnb ? nb / nnb : 0, ns ? ke / ns : 0, atoms
    }' "$1"
}
row() { printf '%-34s %12s %12s %18s %9s %9s %10s %6s %6s\n' "$@"; }
g3() { awk -v x="$1" 'BEGIN{printf "%.3g", x}'; }
row "code (cycles after the warm-up)" "steady p-s/s" "from rest" "blocks min-max" "contacts" "list" "frame KE" "atoms" "reg/x"
line=$($PIN "$B" steady "$BED" "$WARM" "$STEPS" "$BLOCKS" | awk '/^RATE/{print $2, $10, $12, $14, $6, $8, $16}')
read -r R RW RMIN RMAX RCON RPAIR RKE <<<"$line"
row "regolith ($("$B" isa "$BED") kernels)" "$(g3 "$R")" "$(g3 "$RW")" "$(g3 "$RMIN")-$(g3 "$RMAX")" "$(g3 "$RCON")" "$(g3 "$RPAIR")" "$(g3 "$RKE")" 1801 "1.00"
best=0
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", a/b}'; }
for peer in liggghts lammps; do
  exe=$peer; in=in.$peer; [ $peer = lammps ] && exe=lmp
  command -v $exe >/dev/null || continue
  if ! (cd "$OUT" && OMP_NUM_THREADS=1 $PIN $exe -in $in -log $peer.log -screen none > $peer.out 2>&1); then
    echo "$peer FAILED (a lost atom stops it: thermo_modify lost error): $(grep -m1 ERROR "$OUT/$peer.log" "$OUT/$peer.out" | head -1)"
    continue
  fi
  read -r PW P PMIN PMAX PCON PNB PKE PATOMS <<<"$(peer_stats "$OUT/$peer.log")"
  name="LIGGGHTS 3.8.0 (container frame)"
  [ $peer = lammps ] && name="LAMMPS $(lmp -h | awk '/^Large-scale/{print $(NF-5),$(NF-4),$(NF-3)}' | head -1) (lab frame)"
  row "$name" "$(g3 "$P")" "$(g3 "$PW")" "$(g3 "$PMIN")-$(g3 "$PMAX")" "$(g3 "$PCON")" "$(g3 "$PNB")" "$(g3 "$PKE")" "$PATOMS" "$(ratio "$R" "$P")"
  best=$(awk -v a="$best" -v b="$P" 'BEGIN{print (a > b ? a : b)}')
done
[ "$best" != 0 ] && echo "regolith / fastest peer, steady state: $(ratio "$R" "$best")x   (goal >= 2x, aim 3x)"
cat <<'TXT'
(steady p-s/s: particle-steps per wall second over the timed runs; from rest: the untimed warm-up
 from the settled bed, i.e. the first cycles, where a dense bed has few contacts; blocks: the
 slowest and fastest timed run; contacts: particle-particle contacts per step (regolith: touching
 at the last evaluation, sampled every 1000 timed steps; peers: compute contact/atom / 2, every
 1000 steps of one more untimed cycle, since a peer's sample costs a neighbour build); list:
 neighbour-list pairs (peers: "Total # of neighbors" after each timed run); frame KE:
 translational kinetic energy in the container's frame [erg], mean of the same samples. LAMMPS's wiggle lags regolith's drive by a quarter period and its
 warm-up is a quarter period longer, so all blocks start at the same drive phase.)
TXT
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
   (gravity g(t) = -g + A w^2 sin(w t) for a container at z = A sin(w t), bed started at -A w;
   LIGGGHTS normalises `fix gravity`'s vector, so the time dependence is in its magnitude):
   exact for the rigid container, but every wall contact sees the frame's velocity.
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
latency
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
  full_runs
fi
