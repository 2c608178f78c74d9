#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `regolith scaling` end to end on the tiny --test-size bed (120 spheres, 2 cycles):
#  1. bad options exit 2 with a message, --help exits 0 with examples;
#  2. gravity scaling: each body's run from the rescaled Earth bed with k_n ∝ a_g, dt ∝ a_g^-1/2
#     repeats the Earth run: over the first half cycle the largest deviation of the dimensionless
#     trajectories (z_l and median z_s in d_s against cycle) stays below TOL = 1e-6 d_s
#     (measured 2.7e-9; 3.9e-12 over the first quarter cycle). Later the bed's granular dynamics
#     amplify the round-off of the non-power-of-two gravity ratios exponentially (1.5e-4 d_s
#     after one cycle, 2e-3 after two), which is printed, not asserted. The control, the Moon
#     run with Earth's k_n, must depart by more than 1e-3 d_s (so the comparison can see a
#     difference). Files, plots and the JSON are there. With gravities 4 and 1/16 times Earth's
#     every number scales by a power of two and the deviation must be exactly 0 over both cycles;
#  3. resume: a sweep interrupted with SIGINT keeps its finished run files (same inode and
#     mtime after the rerun), resumes or redoes the rest, and every run is bit-identical in its
#     observables to the uninterrupted sweep of test 2;
#  4. critical-speed runs on the tiny bed and writes its summary;
#  4b. the fits read the sweep's table (issue 12): summary.h5 /runs holds the scaling measure's
#     columns (surfaced, rise_cycle, ...), and every run of summary.json (what the fits
#     and the page used) has the table's verdict, rise cycle, rise speed and max ratio;
#  5. both commands run the plans shipped in data/plans/ through the sweep engine (same run ids
#     as `regolith sweep plan`), their folders answer `sweep status` and `sweep collect`, and they
#     take the sweep's backend options (--slurm-dry-run writes the array scripts).
# usage: test_scaling.sh REGOLITH PNG_CHECK [SOURCE_ROOT]
set -u
regolith=$1 png_check=$2 src=${3:-$(cd "$(dirname "$0")/../.." && pwd)}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
TOL=1e-6

# 1. usage errors
expect2() {
  "$regolith" scaling "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  if [ "$rc" -ne 2 ]; then
    fail "scaling $* exited $rc, want 2: $(cat "$tmp/err")"
  elif ! grep -q "regolith scaling" "$tmp/err"; then
    fail "scaling $*: no message on stderr"
  else
    echo "ok: scaling $* -> 2: $(head -n 1 "$tmp/err")"
  fi
}
expect2
expect2 bogus
expect2 gravity --jobs 0
expect2 gravity --jobs x
expect2 gravity --seeds 0
expect2 gravity --cycles -3
expect2 gravity --bodies moon,earth,ceres
expect2 gravity --bodies earth,pluto,moon
expect2 gravity --bodies earth,moon
expect2 gravity --bodies earth,moon,ceres --fixed-k itokawa
expect2 gravity --bed default
expect2 gravity --quick --test-size
expect2 gravity --frobnicate
expect2 critical-speed --bed huge
expect2 critical-speed --omegas 1,-2
expect2 critical-speed --quick --bed deep
expect2 critical-speed --test-size --omegas 3 --amplitudes 1
"$regolith" scaling --help >"$tmp/help" 2>&1 || fail "--help exited non-zero"
grep -q "regolith scaling gravity --quick" "$tmp/help" || fail "--help has no example"
grep -q "exit codes" "$tmp/help" || fail "--help does not give the exit codes"

# 2. the scaling coincidence
start=$(date +%s)
"$regolith" scaling gravity --test-size -j 2 -o "$tmp/g" >"$tmp/g.out" 2>"$tmp/g.err" ||
  fail "scaling gravity --test-size failed: $(tail -n 5 "$tmp/g.err")"
echo "gravity --test-size took $(( $(date +%s) - start )) s"
cat "$tmp/g.out"
for f in summary.h5 summary.json summary.html heights.png heights_fixed_k.png; do
  [ -s "$tmp/g/$f" ] || fail "gravity: $f missing or empty"
done
"$png_check" --min-ink 0.01 --min-colours 4 --min-size 1000x750 "$tmp"/g/*.png || fail "a plot does not decode or is blank"
grep -q "largest deviation of a scaled run from Earth's" "$tmp/g.out" || fail "the deviation is not printed"
if grep -Eq '(src|href)="(https?:)?//' "$tmp/g/summary.html"; then fail "summary.html refers to the network"; fi
python3 - "$tmp/g/summary.json" "$TOL" <<'PY' || n_fail=$((n_fail + 1))
import json, sys
j = json.load(open(sys.argv[1])); tol = float(sys.argv[2]); bad = 0
t = j["trajectories"]
pairs = t["pairs"]
scaled = [p for p in pairs if "Earth k_n" not in p["b"]]
fixed = [p for p in pairs if "Earth k_n" in p["b"]]
win = {w["first_cycles"]: w["max_deviation_ds"] for w in t["by_window"]}
print("largest deviation over the whole 2 cycles %.3g d_s; over the first cycles %s; %d scaled pairs, %d fixed-k"
      % (t["max_deviation_ds"], win, len(scaled), len(fixed)))
if len(scaled) != 5: print("FAIL: want 5 scaled comparisons, got", len(scaled)); bad = 1
if not (win.get(0.5, 1) < tol): print("FAIL: over the first half cycle the scaled trajectories differ by", win.get(0.5), "d_s, tolerance", tol); bad = 1
for p in scaled:
    if not (p["cycles_compared"] > 1.9): print("FAIL: only", p["cycles_compared"], "cycles compared for", p["b"]); bad = 1
if len(fixed) != 1 or not (fixed[0]["max_dz_intruder_ds"] > 1e-3):
    print("FAIL: the fixed-k control does not differ:", fixed); bad = 1
if j["n_runs_read"] != 7: print("FAIL: runs read", j["n_runs_read"]); bad = 1
sys.exit(bad)
PY

# 2b. gravity ratios that are powers of 4 (r = 2, 1/4) scale every number by a power of two,
#     which floating point does exactly: the trajectories must then be identical, deviation 0.
a_e=$(python3 -c 'import json,sys; print(repr(json.load(open(sys.argv[1]))["runs"][0]["a_g_cm_s2"]))' "$tmp/g/summary.json")
x4=$(python3 -c "print(repr($a_e * 4))") x16=$(python3 -c "print(repr($a_e / 16))")
"$regolith" scaling gravity --test-size -j 2 --fixed-k none --bodies "earth,x4:$x4,x1_16:$x16" -o "$tmp/p" >"$tmp/p.out" 2>"$tmp/p.err" ||
  fail "scaling gravity with power-of-4 gravities failed: $(tail -n 3 "$tmp/p.err")"
python3 - "$tmp/p/summary.json" <<'PY' || n_fail=$((n_fail + 1))
import json, sys
t = json.load(open(sys.argv[1]))["trajectories"]
for p in t["pairs"]:
    print("%s vs %s: max |dz_l| %r, |dz_s| %r d_s" % (p["b"], p["a"], p["max_dz_intruder_ds"], p["max_dz_median_ds"]))
ok = len(t["pairs"]) == 2 and all(p["max_dz_intruder_ds"] == 0 and p["max_dz_median_ds"] == 0 for p in t["pairs"])
if not ok: print("FAIL: power-of-4 gravities do not reproduce the Earth run exactly")
sys.exit(0 if ok else 1)
PY

# 3. resume after SIGINT: one job at a time, 4 cycles each, interrupted after the second run
"$regolith" scaling gravity --test-size --cycles 4 --fixed-k none -j 1 -o "$tmp/r" >"$tmp/r1.out" 2>"$tmp/r1.err" &
pid=$!
for _ in $(seq 1 600); do
  [ "$(ls "$tmp"/r/runs/*.h5 2>/dev/null | wc -l)" -ge 2 ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.05
done
sleep 0.2
kill -INT "$pid" 2>/dev/null
wait "$pid"
rc=$?
[ "$rc" -eq 1 ] || fail "the interrupted sweep exited $rc, want 1: $(tail -n 3 "$tmp/r1.err")"
grep -q "interrupted with" "$tmp/r1.err" || fail "the interrupted sweep does not say so: $(tail -n 3 "$tmp/r1.err")"
finished=$(cd "$tmp/r/runs" && ls ./*.h5 2>/dev/null | wc -l)
echo "interrupted with $finished of 6 run files written"
[ "$finished" -ge 2 ] && [ "$finished" -lt 6 ] || fail "the interrupt came at the wrong moment ($finished of 6 runs finished)"
stat -c '%n %i %y' "$tmp"/r/runs/*.h5 >"$tmp/before"
"$regolith" scaling gravity --test-size --cycles 4 --fixed-k none -j 1 -o "$tmp/r" >"$tmp/r2.out" 2>"$tmp/r2.err" ||
  fail "the resumed sweep failed: $(tail -n 5 "$tmp/r2.err")"
grep -q "$((finished + 1)) already finished" "$tmp/r2.err" || fail "the rerun does not report the bed and the $finished finished runs: $(head -n 1 "$tmp/r2.err")"
while read -r name _; do
  grep -qxF "$(stat -c '%n %i %y' "$name")" "$tmp/before" || fail "$name was rewritten: $(grep -F "$name" "$tmp/before") -> $(stat -c '%i %y' "$name")"
done <"$tmp/before"
starts=$(grep -c "scaling: start" "$tmp/r2.err")
[ "$starts" -eq $((6 - finished)) ] || fail "the rerun started $starts jobs, want $((6 - finished))"
grep -q "resuming from its checkpoint" "$tmp/r2.err" && echo "ok: a run resumed from its checkpoint"
"$regolith" scaling gravity --test-size --cycles 4 --fixed-k none -j 2 -o "$tmp/u" >/dev/null 2>"$tmp/u.err" ||
  fail "the uninterrupted sweep failed: $(tail -n 3 "$tmp/u.err")"
for f in "$tmp"/u/runs/*.h5; do
  b=$(basename "$f")
  { out=$(h5diff -c "$f" "$tmp/r/runs/$b" /observables /observables 2>&1) &&
    ! echo "$out" | grep -qi "not comparable"; } ||
    fail "$b: the resumed sweep's observables differ from the uninterrupted sweep's"
done
grep -q '"n_runs_read":	6' "$tmp/r/summary.json" ||
  fail "the resumed summary does not hold all 6 runs: $(grep -o '"n_runs[a-z_]*":[^,]*' "$tmp/r/summary.json" | head -3 | tr '\n' ' '); rerun: $(tr '\n' '|' <"$tmp/r2.err" | tail -c 600)"

# 4. critical-speed on the tiny bed
"$regolith" scaling critical-speed --test-size -o "$tmp/c" >"$tmp/c.out" 2>"$tmp/c.err" ||
  fail "critical-speed --test-size failed: $(tail -n 5 "$tmp/c.err")"
cat "$tmp/c.out"
for f in summary.h5 summary.json summary.html heights.png; do
  [ -s "$tmp/c/$f" ] || fail "critical-speed: $f missing or empty"
done
grep -q "critical oscillation speed" "$tmp/c.out" || fail "critical-speed prints no result line"

# 4b. the numbers come from the sweep's table (summary.csv holds what summary.h5 held when
# the fits read it; the command then writes its own summary.h5 over it)
for d in "$tmp/g" "$tmp/c"; do
  python3 - "$d/summary.json" "$d/summary.csv" <<'PY' || fail "$d: summary.json's runs differ from the sweep table"
import csv, json, math, sys
runs = {r["name"]: r for r in json.load(open(sys.argv[1]))["runs"]}
rows = list(csv.DictReader(open(sys.argv[2])))
names = {0: "no BNE", 1: "BNE"}
def same(a, b):  # JSON null is the table's nan; the JSON has 15 significant digits
    return (a is None and b != b) or (a is not None and math.isclose(float(a), b, rel_tol=1e-14))
bad = 0
for t in rows:
    need = ("surfaced", "rise_cycle", "rise_speed_cm_s", "max_ratio", "final_ratio", "cycles_run")
    if any(c not in t for c in need):
        print("the table lacks", [c for c in need if c not in t]); sys.exit(1)
    r = runs.get(t["run_id"])
    if r is None or not r["measured"] or r["verdict"] != names[int(float(t["surfaced"]))] \
       or not same(r.get("rise_cycle"), float(t["rise_cycle"])) \
       or not same(r.get("rise_speed_cm_s"), float(t["rise_speed_cm_s"])) \
       or not same(r["max_ratio"], float(t["max_ratio"])):
        print("run", t["run_id"], "table", {c: t[c] for c in need}, "json", r)
        bad += 1
if not bad:
    print("ok: %d runs of %s have the table's verdict, rise cycle, speed and max ratio" % (len(rows), sys.argv[1]))
sys.exit(1 if bad or not rows else 0)
PY
done

# 5. the shipped plans, the sweep engine's folder, the backend options
"$regolith" sweep status "$tmp/c" >"$tmp/st" && grep -q "runs 3 done, 0 running, 0 failed, 0 pending" "$tmp/st" || fail "sweep status of the critical-speed folder: $(cat "$tmp/st")"
"$regolith" sweep collect "$tmp/c" >/dev/null && [ "$(wc -l <"$tmp/c/summary.csv")" -eq 4 ] || fail "sweep collect of the critical-speed folder"
[ -s "$tmp/g/summary.csv" ] && [ "$(wc -l <"$tmp/g/summary.csv")" -eq 8 ] || fail "gravity wrote no sweep table (summary.csv)"
for cmd in gravity critical-speed; do
  "$regolith" scaling $cmd --slurm-dry-run --partition debug -o "$tmp/dry-$cmd" >"$tmp/dry.out" 2>&1 || fail "scaling $cmd --slurm-dry-run: $(tail -2 "$tmp/dry.out")"
  grep -q '#SBATCH --partition="debug"' "$tmp/dry-$cmd/sweep.sbatch" || fail "scaling $cmd: no sweep.sbatch"
  "$regolith" sweep plan "$src/data/plans/$cmd.ini" --runs | awk '/^  run/ {sub(":", "", $2); print $2}' | sort >"$tmp/ids-shipped"
  awk -F'\t' '$1 == "run" {print $3}' "$tmp/dry-$cmd/sweep.tsv" | sort >"$tmp/ids-cmd"
  [ -s "$tmp/ids-cmd" ] && cmp -s "$tmp/ids-shipped" "$tmp/ids-cmd" && echo "ok: scaling $cmd runs data/plans/$cmd.ini ($(wc -l <"$tmp/ids-cmd") runs, same ids)" \
    || fail "scaling $cmd does not run data/plans/$cmd.ini: $(diff "$tmp/ids-shipped" "$tmp/ids-cmd" | head -3)"
done

echo "$n_fail failure(s)"
[ "$n_fail" -eq 0 ]
