#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A sweep folder's inputs are never written over, and its runs never counted twice (issue 24,
# items 1, 3 and 5); no run is simulated here but the one tiny sweep of part 3 (seconds):
#  1. `scaling critical-speed --from DIR`: -o DIR/summary.csv, --points or --fits naming an input
#     (by name, through a symlink, as ./DIR/...) or one another, and a figure that is not .png
#     are refused, exit 2, the table intact; `sweep run PLAN -o D` with PLAN at a name the sweep
#     writes (D/summary.csv, D/scenes/X, through a link to D) is refused, exit 2, nothing made;
#  2. the same runs twice: --from D --from D, a copy of D, a link to D and a table with a
#     repeated run_id row are refused, exit 2, naming the run id and both rows;
#  3. writes never follow links: a state/ID.running symlink to a file outside the folder, and a
#     logs/ID.log and a summary.csv.tmp symlink, are not written through; the tables are written
#     by a temporary file and a rename (a summary.csv that is a link is replaced, not followed);
#     a sweep.lock that is a link is refused; a manifest listing a run twice is refused by
#     collect, naming the run and both of its lines.
# usage: test_sweep_safe.sh REGOLITH SOURCE_ROOT
set -u
regolith=$(readlink -f "$1") src=$(readlink -f "$2")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }
cd "$tmp" || exit 1

# 1. outputs onto inputs
g=39.478417604357432
mkdir a1
printf '%s\n' "run_id,plan,shaking.amplitude_ratio,seed,surfaced,rise_cycle,cycles_run,bed_depth_cm" \
    r1,p,1,1,1,10,30,10 r2,p,2,1,1,10,30,30 r3,p,3,1,0,nan,30,50 >a1/summary.csv
cp a1/summary.csv keep.csv
ln -s a1/summary.csv link.csv
set_a=(--set shaking.omega_ratio=1 --set gravity.magnitude=$g)
refused() { # WHAT GREP ARGS...: exit 2, a message matching GREP, the table intact
  local what=$1 want=$2; shift 2
  "$regolith" scaling critical-speed "$@" >out 2>err
  local rc=$?
  if [ $rc = 2 ] && grep -Eq -- "$want" err && cmp -s a1/summary.csv keep.csv; then ok "$what -> 2"
  else fail "$what: exit $rc, want 2 and '$want', table intact: $(cat err)"; cp keep.csv a1/summary.csv; fi
}
refused "-o DIR/summary.csv" "-o a1/summary.csv: the figure is a PNG" --from a1 "${set_a[@]}" -o a1/summary.csv
refused "--points DIR/summary.csv" "--points a1/summary.csv: is the input a1/summary.csv" \
    --from a1 "${set_a[@]}" -o f.png --points a1/summary.csv
refused "--fits ./DIR/summary.csv" "--fits ./a1/summary.csv: is the input" --from a1 "${set_a[@]}" -o f.png --fits ./a1/summary.csv
refused "--fits through a symlink" "--fits link.csv: is the input a1/summary.csv" \
    --from a1 "${set_a[@]}" -o f.png --fits link.csv
ln -s a1/summary.csv fig.png
refused "-o FIG.png, a symlink to the table" "-o fig.png: is the input" --from a1 "${set_a[@]}" -o fig.png
refused "--points and --fits one file" "--points and --fits name one file" \
    --from a1 "${set_a[@]}" -o f.png --points x.csv --fits ./x.csv
refused "-o not .png" "the figure is a PNG file" --from a1 "${set_a[@]}" -o f.svg
"$regolith" scaling critical-speed --from a1 "${set_a[@]}" -o f.png --points p.csv --fits fits.csv >out 2>err &&
    [ -s f.png ] && [ -s p.csv ] && [ -s fits.csv ] && ok "distinct outputs are written" || fail "good outputs: $(cat err)"

plan=$src/data/plans/test-eps.ini
mkdir -p D/scenes
cp "$plan" D/summary.csv; cp "$plan" D/scenes/p.ini; cp "$plan" D/plan.ini; ln -s D Dlink
plan_refused() { # WHAT PLAN DIR
  "$regolith" sweep run "$2" -o "$3" --test-size >out 2>err
  local rc=$?
  [ $rc = 2 ] && grep -q "which the sweep writes" err && cmp -s D/summary.csv "$plan" && [ ! -e D/sweep.tsv ] &&
      ok "sweep run: $1 -> 2, nothing made" || fail "sweep run: $1: exit $rc: $(cat err)"
}
plan_refused "the plan is D/summary.csv" D/summary.csv D
plan_refused "the plan is in D/scenes/" D/scenes/p.ini D/
plan_refused "the plan is D/summary.csv through a link to D" Dlink/summary.csv D

# 2. the same runs counted twice
dup() { # WHAT GREP ARGS...
  local what=$1 want=$2; shift 2
  "$regolith" scaling critical-speed "$@" -o d.png >out 2>err
  local rc=$?
  [ $rc = 2 ] && grep -Eq "$want" err && ok "$what -> 2, named" || fail "$what: exit $rc: $(cat out err)"
}
cp -r a1 a1copy; ln -s a1 a1link
dup "--from D --from D" "run r1 is counted twice: a1/summary.csv:2 and a1/summary.csv:2" \
    --from a1 "${set_a[@]}" --from a1 "${set_a[@]}"
dup "a copy of D" "run r1 is counted twice: a1/summary.csv:2 and a1copy/summary.csv:2" \
    --from a1 "${set_a[@]}" --from a1copy "${set_a[@]}"
dup "a link to D" "run r1 is counted twice: a1/summary.csv:2 and a1link/summary.csv:2" \
    --from a1 "${set_a[@]}" --from a1link "${set_a[@]}"
mkdir rep; { cat a1/summary.csv; echo r2,p,2,1,1,10,30,30; } >rep/summary.csv
dup "a repeated run_id row" "run r2 is counted twice: rep/summary.csv:3 and rep/summary.csv:5" \
    --from rep "${set_a[@]}"
"$regolith" scaling critical-speed --from a1 "${set_a[@]}" --where shaking.amplitude_ratio=1 \
    --from a1copy "${set_a[@]}" --bed a1 --where shaking.amplitude_ratio=2 -o d.png >out 2>err &&
    grep -q "from 2 runs in 2 folders" out && ok "one folder's disjoint rows (--where) from two --from" ||
    fail "disjoint --where rows refused: $(cat err)"

# 3. writes never follow links (one tiny sweep)
ids=$("$regolith" sweep plan "$plan" --test-size --runs | awk '/^  run /{sub(":", "", $2); print $2}')
run1=$(echo "$ids" | head -n 1)
mkdir -p L/state L/logs
for f in running log tmp csv; do echo precious >"outside_$f"; done
ln -s "$tmp/outside_running" "L/state/$run1.running"
ln -s "$tmp/outside_log" "L/logs/$run1.log"
ln -s "$tmp/outside_tmp" L/summary.csv.tmp
ln -s "$tmp/outside_csv" L/summary.csv
"$regolith" sweep run "$plan" -o L --test-size -j 2 --quiet >out 2>err || fail "sweep run with links: $(cat err)"
for f in running log tmp csv; do
  [ "$(cat "outside_$f")" = precious ] && ok "a link at its $f file is not written through" ||
      fail "the $f link was written through: $(cat "outside_$f")"
done
[ -f L/summary.csv ] && [ ! -L L/summary.csv ] && [ ! -e L/summary.csv.tmp ] && [ ! -L L/summary.csv.tmp ] &&
    ok "summary.csv is a file of its own, no .tmp left" || fail "summary.csv: $(ls -l L/)"
[ -f "L/logs/$run1.log" ] && [ ! -L "L/logs/$run1.log" ] && ok "the log is a file of its own (the link replaced)" ||
    fail "the log link is kept: $(ls -l L/logs)"
[ ! -e "L/state/$run1.running" ] && [ ! -L "L/state/$run1.running" ] && ok "no running mark left" ||
    fail "a running mark is left: $(ls -l L/state)"
mkdir -p L2; ln -s "$tmp/outside_lock" L2/sweep.lock
"$regolith" sweep run "$plan" -o L2 --test-size >out 2>err; rc=$?
[ $rc = 1 ] && [ ! -e outside_lock ] && grep -q "L2/sweep.lock: cannot open the folder's lock" err &&
    ok "a link at sweep.lock is refused, not followed" || fail "sweep.lock link: exit $rc: $(cat err)"
# a manifest that lists a run twice is refused by collect, naming it
cp -r L L3
awk -F'\t' -v OFS='\t' '{ print } $1 == "run" { n = $2 + 1; if ($2 == "0") { first = $0 } }
    END { split(first, a, "\t"); a[2] = n; line = a[1]; for (i = 2; i in a; i++) line = line "\t" a[i]; print line }' \
    L/sweep.tsv >L3/sweep.tsv
"$regolith" sweep collect L3 >out 2>err; rc=$?
[ $rc = 1 ] && grep -q "sweep.tsv: run $run1 is listed twice (runs 0 and 4)" err &&
    ok "collect: a run listed twice in the manifest -> 1, named" || fail "collect of a duplicated run: exit $rc: $(cat err)"

echo "$n_fail failed"
[ $n_fail = 0 ]
