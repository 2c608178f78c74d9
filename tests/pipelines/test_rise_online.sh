#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Online = offline (issue 22): the rise columns `regolith sweep collect` computes from each run
# file's /observables (core's rise detector, dem_rise_of_runfile) equal, exactly, what the run
# wrote into its own /summary as it ran (the same detector fed each observation). Four runs of
# the quick scene (300 spheres; it surfaces near cycle 34): the median and the local rule, each
# stopping on surfacing and running 40 cycles (a plan per stop rule, a scene per surface rule,
# since [stop] surface_rule cannot be a sweep axis). `regolith info --json`'s "rise" (the same
# detector from /observables) is checked against /summary too, to cJSON's 15 digits, and the
# observables' cycles increase strictly (a run stopping on surfacing stops at an observation,
# which the final snapshot must not observe again).
set -u
regolith=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n_fail=0
fail() { echo "FAIL: $*" >&2; n_fail=$((n_fail + 1)); }
ok() { echo "ok: $*"; }

cp "$src/data/scenes/quick.ini" "$tmp/q-median.ini"
sed 's/^\[stop\]/[stop]\nsurface_rule = local/' "$src/data/scenes/quick.ini" >"$tmp/q-local.ini"
for rule in median local; do
  for stop in surfaced cycles; do
    cat >"$tmp/p-$rule-$stop.ini" <<EOP
[plan]
name = rise-$rule-$stop
scene = $tmp/q-$rule.ini
seeds = 1
cycles = 40
stop = $stop
checkpoint_minutes = 0
snapshots = 1
[axis e]
keys = material.eps_t
values = 0.5
EOP
    "$regolith" sweep run "$tmp/p-$rule-$stop.ini" -o "$tmp/$rule-$stop" -j 1 >"$tmp/log" 2>&1 ||
      { fail "$rule/$stop: sweep run exited $?: $(tail -3 "$tmp/log")"; continue; }
    "$regolith" sweep collect "$tmp/$rule-$stop" >"$tmp/log" 2>&1 ||
      { fail "$rule/$stop: collect exited $?: $(tail -3 "$tmp/log")"; continue; }
    python3 - "$tmp/$rule-$stop" "$regolith" "$rule" "$stop" <<'EOP' || fail "$rule/$stop: the table is not the run's /summary"
import csv, glob, json, math, re, subprocess, sys
d, regolith, rule, stop = sys.argv[1:5]
rows = list(csv.DictReader(open(d + "/summary.csv")))
files = sorted(set(glob.glob(d + "/runs/*.h5")))
files = [f for f in files if "/beds/" not in f and not f.endswith(".ckpt")]
assert len(rows) == 1 and rows[0]["run_id"], rows
run = [f for f in files if rows[0]["run_id"] in f]
assert len(run) == 1, (files, rows[0]["run_id"])
def attr(name):
    out = subprocess.run(["h5dump", "-m", "%.17g", "-a", "/summary/" + name, run[0]], capture_output=True,
                         text=True, check=True).stdout
    data = out.split("DATA {", 1)[1].split("}", 1)[0]
    return [float(v) for v in re.sub(r"\(\d+\):", "", data).replace(",", " ").split()]
info = json.loads(subprocess.run([regolith, "info", "--json", run[0]], capture_output=True,
                                 text=True, check=True).stdout)["rise"]
r = rows[0]
def same(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b
pairs = {"rise_cycle": attr("rise_cycle")[0]}
ph = attr("rise_cycle_phases")
for q in range(1, 4):
    pairs["rise_cycle_phase%d" % (q + 1)] = ph[q]
for name in ("rise_time_s", "rise_speed_cm_s", "threshold_at_rise_cm", "rise_cycle_persist",
             "rise_cycle_median", "frac_above_after_rise", "frac_at_surface", "max_ratio",
             "final_ratio", "n_tests", "n_sparse_tests", "t_end_s", "z_l_mean_last_half_cm"):
    pairs[name] = attr(name)[0]
bad = []
for name, want in pairs.items():
    got = float(r[name])
    if not same(got, want):
        bad.append("%s: table %r, /summary %r" % (name, got, want))
    if name in info:
        gi = math.nan if info[name] is None else float(info[name])
        if not (same(gi, want) or abs(gi - want) <= 1e-14 * abs(want)):  # cJSON: 15 digits
            bad.append("%s: info %r, /summary %r" % (name, gi, want))
if float(r["surfaced"]) != (0.0 if math.isnan(pairs["rise_cycle"]) else 1.0):
    bad.append("surfaced %s but rise_cycle %r" % (r["surfaced"], pairs["rise_cycle"]))
# the run stops at an observation (the detector decides on observations): it is taken once
out = subprocess.run(["h5dump", "-m", "%.17g", "-y", "-d", "/observables/cycle/value", run[0]],
                     capture_output=True, text=True, check=True).stdout
cyc = [float(v) for v in out.split("DATA {", 1)[1].split("}", 1)[0].replace(",", " ").split()]
if any(b <= a for a, b in zip(cyc, cyc[1:])):
    bad.append("/observables/cycle does not increase strictly (an observation taken twice)")
if bad:
    print("\n".join(bad), file=sys.stderr)
    sys.exit(1)
print("%s/%s: %d rise columns equal /summary exactly (rise cycle %s, stopped at %s cycles)"
      % (rule, stop, len(pairs), r["rise_cycle"], r["cycles_run"]))
EOP
  done
done
[ $n_fail -eq 0 ] && ok "online = offline for the median and local rules, with and without the stop"
exit $((n_fail > 0))
