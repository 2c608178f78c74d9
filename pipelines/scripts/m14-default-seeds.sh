#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# M14's headline number: the default experiment (data/scenes/default.ini) on N independent
# beds (seeds 1..N, default 10), each poured and shaken until the intruder surfaces (or 150
# cycles). Prints every run's rise cycle and bed depth, then the mean and standard deviation
# beside M14's 92.0 +- 6.7 (10 realisations), with the wall time. Not part of `meson test`.
# usage: pipelines/scripts/m14-default-seeds.sh [N] [JOBS] [OUTDIR]
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
n=${1:-10}; jobs=${2:-$(nproc)}; out=${3:-results/m14-seeds}
regolith=$here/build/pipelines/regolith
[ -x "$regolith" ] || { echo "build first: meson setup build && meson compile -C build" >&2; exit 2; }
mkdir -p "$out"
sed 's/^cycles = 150/cycles = 150\non_surface = true/' "$here/data/scenes/default.ini" > "$out/default-stop.ini"
start=$(date +%s)
run_one() {
  local s=$1
  [ -f "$out/seed$s.h5" ] && return 0   # finished earlier: not redone
  "$regolith" run "$out/default-stop.ini" --seed "$s" -o "$out/seed$s.h5" --quiet \
      > "$out/seed$s.log" 2>&1 || { echo "seed $s failed: see $out/seed$s.log" >&2; return 1; }
}
export -f run_one; export out regolith
seq 1 "$n" | xargs -P "$jobs" -I{} bash -c 'run_one {}'
end=$(date +%s)
python3 - "$out" "$n" "$((end - start))" <<'PY'
import re, statistics, subprocess, sys
out, n, wall = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
rise, depth, secs = [], [], []
print(f"{'seed':>4} {'rise cycle':>10} {'bed depth [cm]':>14} {'run time [s]':>12}")
for s in range(1, n + 1):
    info = subprocess.run([sys.argv[0] if False else __import__('os').environ['regolith'], 'info',
                           f'{out}/seed{s}.h5'], capture_output=True, text=True).stdout
    m = re.search(r'rise cycle: ([0-9.]+)', info)
    d = re.search(r'bed depth \(2 x median small height\): ([0-9.]+)', info)
    t = re.search(r'steps in ([0-9.]+) s', info)
    r = float(m.group(1)) if m else float('nan')
    rise.append(r); depth.append(float(d.group(1))); secs.append(float(t.group(1)))
    print(f"{s:>4} {r:>10.2f} {depth[-1]:>14.2f} {secs[-1]:>12.0f}")
ok = [r for r in rise if r == r]
print(f"surfaced in {len(ok)} of {n} runs (the others are not in the mean)")
if len(ok) >= 2:
    print(f"rise cycle: {statistics.mean(ok):.1f} +- {statistics.stdev(ok):.1f} (mean +- sd)   "
          f"M14: 92.0 +- 6.7")
print(f"bed depth (2 x median small height): {statistics.mean(depth):.2f} +- "
      f"{statistics.stdev(depth) if len(depth) > 1 else 0:.2f} cm   M14: just under 22 cm")
print(f"wall time: {wall} s for {n} runs ({sum(secs)/len(secs):.0f} s of shaking per run on average)")
PY
