#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# One point statistics (issue 25 item 2): `sweep plot --x COL --y rise_cycle` prints each point's
# mean +- se, which must be points.csv's rise_cycle_mean +- rise_cycle_se (both from
# scaling_point_stats, an unsurfaced run entered at its cycles run). Before, points.csv entered
# an unsurfaced run at floor(cycles_run) + 1 and the plot at cycles_run (4 against 3 here).
# usage: test_point_stats.sh REGOLITH
set -u
regolith=$(realpath "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp" || exit 1
cat > p.ini <<'INI'
[plan]
name = point-stats
scene = quick
seeds = 1..3
stop = cycles
[axis eps]
keys = material.eps_n, material.eps_t
values = 0.5, 0.7
INI
"$regolith" sweep run p.ini -o a --test-size -j 2 --quiet > log 2>&1 || { echo "FAIL: sweep: $(tail -3 log)"; exit 1; }
"$regolith" sweep plot a -o f.png --x run_time_s --y rise_cycle > plot.txt 2>&1 || { echo "FAIL: plot: $(cat plot.txt)"; exit 1; }
python3 - a/points.csv plot.txt <<'PY'
import csv, re, sys
pts = list(csv.DictReader(open(sys.argv[1], newline="")))
lines = [l for l in open(sys.argv[2]) if l.strip().startswith("point ")]
bad = 0
for p, l in zip(pts, lines):
    m = re.search(r"rise_cycle (?:>= )?(\S+) \+- (\S+)", l)
    mean, se = float(m.group(1)), m.group(2)
    want, want_se = float(p["rise_cycle_mean"]), float(p["rise_cycle_se"])
    ok = abs(mean - want) <= 1e-5 * abs(want) and (se == "nan" and want_se != want_se or
                                                    abs(float(se) - want_se) <= 1e-2 * abs(want_se) + 1e-12)
    print(("ok" if ok else "FAIL") + f": point {p['point']}: plot {mean} +- {se}, points.csv {want} +- {want_se}")
    bad += not ok
if len(lines) != len(pts) or not pts:
    print(f"FAIL: {len(lines)} plotted points, {len(pts)} in points.csv"); bad += 1
sys.exit(1 if bad else 0)
PY
