#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A campaign continues from its committed rows (issue 22 item 6): `sweep run PLAN -o DIR --rows
# TABLE.csv` counts the runs with a row in TABLE as done and collect keeps their rows.
#  1. collect, delete the folder, resume from the rows: nothing runs again, and summary.csv and
#     points.csv are the same bytes as before;
#  2. from half the rows: only the other runs run, and the table equals the uninterrupted one
#     but for the re-run rows' wall-clock columns (run_time_s, particle_steps_per_s);
#  3. bad tables are refused, exit 2, naming the problem: a missing column, a row of another
#     seed, a repeated row; rows of runs the plan does not have are left out, said once;
#  4. `sweep status` counts an imported run as done.
# usage: test_sweep_rows.sh REGOLITH
set -u
regolith=$(realpath "$1")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
cd "$tmp" || exit 1
cat > p.ini <<'INI'
[plan]
name = rows-test
scene = quick
seeds = 1..2
stop = cycles
[axis eps]
keys = material.eps_n, material.eps_t
values = 0.5, 0.7
INI
"$regolith" sweep run p.ini -o a --test-size -j 2 --quiet > log 2>&1 || { fail "first sweep: $(tail -3 log)"; exit 1; }
cp a/summary.csv full.csv; cp a/points.csv points.csv
[ "$(wc -l < full.csv)" -eq 5 ] || fail "want 4 rows, got: $(cat full.csv)"

# 1. everything from the rows
rm -rf a
"$regolith" sweep run p.ini -o a --test-size -j 2 --rows full.csv > log 2>&1 || fail "resume from rows: $(tail -3 log)"
grep -q "4 runs continued from the committed rows of full.csv" log || fail "no import line: $(cat log)"
[ -z "$(ls a/runs 2>/dev/null)" ] && ok "no run ran again" || fail "runs ran again: $(ls a/runs)"
cmp -s full.csv a/summary.csv && ok "summary.csv from the rows is the same bytes" || fail "summary.csv differs: $(diff full.csv a/summary.csv | head -5)"
cmp -s points.csv a/points.csv && ok "points.csv the same bytes" || fail "points.csv differs: $(diff points.csv a/points.csv | head -5)"
"$regolith" sweep status a > st 2>&1 && ok "status: done" || fail "status after import: $(cat st)"

# 2. half of them
rm -rf a; head -3 full.csv > half.csv
"$regolith" sweep run p.ini -o a --test-size -j 2 --rows half.csv > log 2>&1 || fail "resume from half: $(tail -3 log)"
[ "$(ls a/runs | grep -c '\.h5$')" -eq 2 ] && ok "two runs ran, two came from rows" || fail "runs: $(ls a/runs)"
python3 - full.csv a/summary.csv <<'PY' && ok "the table equals the uninterrupted one but for wall-clock columns" || fail "tables differ"
import csv, sys
a, b = (list(csv.DictReader(open(p, newline=""))) for p in sys.argv[1:3])
skip = {"run_time_s", "particle_steps_per_s"}
bad = [(r["run_id"], k) for r, s in zip(a, b) for k in r if k not in skip and r[k] != s[k]]
print(bad[:5]) if bad else None
sys.exit(1 if bad or len(a) != len(b) else 0)
PY

# 3. bad tables
bad() { # NAME FILE WANT
  rm -rf b
  "$regolith" sweep run p.ini -o b --test-size -j 2 --rows "$2" > log 2>&1; local rc=$?
  [ $rc -eq 2 ] && grep -q "$3" log && ok "$1: exit 2 ($(grep -m1 -- '--rows' log | cut -c1-150))" \
    || fail "$1: exit $rc, want 2 and '$3': $(cat log)"
}
cut -d, -f1-7,9- full.csv > nocol.csv
bad "a missing column" nocol.csv "rise_cycle"
awk -F, -v OFS=, 'NR == 2 { for (i = 1; i <= NF; i++) if (h[i] == "seed") $i = 9 } NR == 1 { for (i = 1; i <= NF; i++) h[i] = $i } { print }' full.csv > seed.csv
bad "a row of another seed" seed.csv "another plan or bed"
(cat full.csv; sed -n 2p full.csv) > twice.csv
bad "a repeated row" twice.csv "has a row already"
sed '2s/^r[0-9a-f]*/r000000000000/' full.csv > other.csv
rm -rf c
"$regolith" sweep run p.ini -o c --test-size -j 2 --rows other.csv > log 2>&1 \
  && grep -q "1 row of other.csv name no run of this plan" log \
  && ok "a row of another run is left out, said once" || fail "foreign row: $(cat log)"
"$regolith" sweep run p.ini -o d --test-size --rows missing.csv > log 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "missing.csv" log && ok "a missing table: exit 2" || fail "missing table: exit $rc: $(cat log)"

echo "$n_fail failed"
[ $n_fail -eq 0 ]
