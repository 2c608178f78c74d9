#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The campaign's rows, for committing as they finish (issue 22 item 6): for each sweep folder
# CAMPAIGN/NAME (one per plan, as m14-campaign.sh makes them), `regolith sweep collect` it and
# copy into DEST/NAME/ its summary.csv with only the rows of finished runs (a finite cycles_run)
# and its points.csv. A fresh clone continues the campaign from DEST's rows:
#   regolith sweep run data/plans/m14/campaign/NAME.ini -o DIR --rows DEST/NAME/summary.csv
# Collect only reads the run files and rewrites the folder's tables, so it may run beside the
# sweep that is still filling the folder.
# usage: pipelines/scripts/m14-rows.sh CAMPAIGN [DEST]   (DEST: data/results/m14/campaign)
set -uo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
camp=${1:?usage: m14-rows.sh CAMPAIGN [DEST]}; dest=${2:-$here/data/results/m14/campaign}
regolith=${REGOLITH:-$here/build/pipelines/regolith}
[ -x "$regolith" ] || { echo "m14-rows: no $regolith (build first, or set REGOLITH)" >&2; exit 2; }
n_total=0
for d in "$camp"/*/; do
  d=${d%/}; name=$(basename "$d")
  [ -f "$d/sweep.tsv" ] || continue
  nice -n 19 "$regolith" sweep collect "$d" > "$d/collect.log" 2>&1
  [ -s "$d/summary.csv" ] || { echo "m14-rows: $name: no table ($(tail -1 "$d/collect.log"))" >&2; continue; }
  mkdir -p "$dest/$name"
  # keep the header and the rows whose cycles_run is a number (the run finished); RFC 4180 CSV
  python3 - "$d/summary.csv" "$dest/$name/summary.csv.tmp" <<'PY' || { echo "m14-rows: $name: no cycles_run column" >&2; rm -f "$dest/$name/summary.csv.tmp"; continue; }
import csv, math, sys
with open(sys.argv[1], newline="") as f:
    rows = list(csv.reader(f))
if not rows or "cycles_run" not in rows[0]:
    sys.exit(3)
c = rows[0].index("cycles_run")
def done(r):
    try:
        return math.isfinite(float(r[c]))
    except (IndexError, ValueError):
        return False
with open(sys.argv[2], "w", newline="") as f:
    csv.writer(f, lineterminator="\n").writerows([rows[0]] + [r for r in rows[1:] if done(r)])
PY
  mv "$dest/$name/summary.csv.tmp" "$dest/$name/summary.csv"
  [ -f "$d/points.csv" ] && cp "$d/points.csv" "$dest/$name/points.csv"
  n=$(($(wc -l < "$dest/$name/summary.csv") - 1)); n_total=$((n_total + n))
  echo "$name: $n finished run(s) of $(grep -c '^run	' "$d/sweep.tsv")"
done
echo "m14-rows: $n_total rows in $dest"
