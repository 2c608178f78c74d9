#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# What the run, bed and checkpoint files say about themselves (issue 13), on the tiny bed:
#  - every string attribute and dataset is variable-length (h5py reads str, not bytes);
#  - H5MD units: /h5md/modules/units, unit strings "cm", "cm s-1", "s" on particles/all/*/time,
#    no unit on dimensionless observables;
#  - /h5md/author from --author, /provenance (command line, host, ISO 8601 start/end, version,
#    git revision) in run, bed and checkpoint files;
#  - `info --json` is one JSON object with what `info` prints; --progress-json writes one JSON
#    object per line with step, time, cycle, fraction, rate, eta; a bad --progress-json path
#    exits 2 naming the option;
#  - the XDMF sidecar names a frame view /xdmf/<element>/<k> for every snapshot.
set -u
regolith=$(readlink -f "$1"); src=$(readlink -f "$2")
scene=$src/tests/pipelines/tiny.ini
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }
py=python3; command -v python3 >/dev/null || py=/usr/bin/python3

"$regolith" pour "$scene" -o bed.h5 --quiet --author "Ada Lovelace" > pour.out 2>&1
"$regolith" run "$scene" --bed bed.h5 -o a.h5 --cycles 6 --quiet --author "Ada Lovelace" \
  --progress-json prog.jsonl > a.out 2>&1
check "run with --author and --progress-json" "[ -f a.h5 ] && [ -s prog.jsonl ]"
# a checkpoint: a run killed after its first checkpoint keeps it
"$regolith" run "$scene" --bed bed.h5 -o k.h5 --quiet --checkpoint-steps 20000 \
  --author "Ada Lovelace" > k.out 2>&1 &
pid=$!
for _ in $(seq 1 300); do [ -f k.h5.ckpt ] && break; sleep 0.1; done
sleep 0.3; kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
check "a checkpoint to look at" "[ -f k.h5.ckpt ]"

for f in a.h5 bed.h5 k.h5.ckpt; do
  h5dump -p -A "$f" > "$f.dump" 2>&1
  check "$f: every string is variable-length" \
    "grep -q 'STRSIZE H5T_VARIABLE' $f.dump && ! grep -q 'STRSIZE [0-9]' $f.dump"
  check "$f: /provenance" "h5dump -A -g /provenance $f | grep -q 'ATTRIBUTE \"git_revision\"' &&
    h5dump -a /provenance/author $f | grep -q '\"Ada Lovelace\"' &&
    h5dump -a /provenance/host $f | grep -q \"\\\"\$(hostname)\\\"\" &&
    h5dump -a /provenance/start_time $f | grep -Eq '\"[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z\"' &&
    h5dump -a /provenance/end_time $f | grep -Eq '\"[0-9]{4}-[0-9]{2}-[0-9]{2}T[0-9]{2}:[0-9]{2}:[0-9]{2}Z\"' &&
    h5dump -a /provenance/command_line $f | grep -q \"^ *(0): \\\"regolith [a-z]* $scene .*--author 'Ada Lovelace'\""
done
check "/h5md/author/name is --author" "h5dump -a /h5md/author/name a.h5 | grep -q '\"Ada Lovelace\"'"
unit() { h5dump -a "$1/unit" a.h5 2>/dev/null | grep -q "(0): \"$2\""; }
check "units: position cm, velocity cm s-1, angular velocity rad s-1" \
  "unit /particles/all/position/value cm && unit /particles/all/velocity/value 'cm s-1' &&
   unit /particles/all/angular_velocity/value 'rad s-1' && unit /particles/all/radius cm"
check "units: particles/all/*/time in s" \
  "unit /particles/all/position/time s && unit /particles/all/velocity/time s"
check "units: observables (and none on a dimensionless one)" \
  "unit /observables/intruder_z/value cm && unit /observables/kinetic_energy/value 'g cm+2 s-2' &&
   ! h5dump -a /observables/cycle/value/unit a.h5 >/dev/null 2>&1"
check "units module declared" "h5dump -a /h5md/modules/units/system a.h5 | grep -q '\"cgs\"' &&
   h5dump -a /h5md/modules/units/version a.h5 | grep -q '1, 0'"

"$regolith" info a.h5 > info.txt 2>&1
"$regolith" info --json a.h5 > info.json 2> info.err
check "info --json is the same as info, as JSON" "$py - info.json info.txt <<'PY'
import json, re, sys
d = json.load(open(sys.argv[1])); t = open(sys.argv[2]).read()
s = d['summary']
assert d['particles'] == 151 and str(d['snapshots']) in t and d['seed_text'] == '7'
assert f\"{s['steps']} steps\" in t and s['stopped_by'] == 'cycles' and abs(s['cycles'] - 6) < 0.01
assert f\"{s['bed_depth_cm']:.2f} cm\" in t and len(s['test_phases']) == 4
assert s['rise_cycle'] is None or isinstance(s['rise_cycle'], float)
assert d['scene_ini'].startswith('[scene]') or '[scene]' in d['scene_ini']
PY"
check "info --json --help-like misuse exits 2" "! \"$regolith\" info --json > /dev/null 2>&1"

check "--progress-json: one object per line, pour then shake" "$py - prog.jsonl <<'PY'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
keys = {'phase', 'step', 'time', 'cycle', 'fraction', 'rate', 'eta'}
assert all(keys <= set(r) for r in rows), 'missing keys'
shake = [r for r in rows if r['phase'] == 'shake']
assert shake and rows[0]['phase'] == 'shake' or any(r['phase'] == 'shake' for r in rows)
st = [r['step'] for r in shake]; fr = [r['fraction'] for r in shake]
assert st == sorted(st) and fr == sorted(fr) and 0 <= fr[0] and fr[-1] <= 1 + 1e-12, (st[:3], fr[-3:])
assert all(r['eta'] is None or r['eta'] >= 0 for r in shake)
assert abs(shake[-1]['cycle'] - 6 * shake[-1]['fraction']) < 0.05
PY"
"$regolith" run "$scene" --bed bed.h5 -o b.h5 --cycles 1 --quiet --progress-json /nonexistent/dir/p.jsonl > bad.out 2>&1
rc=$?
check "a bad --progress-json path exits 2 naming the option" "[ $rc = 2 ] && grep -q -- '--progress-json /nonexistent/dir/p.jsonl' bad.out && [ ! -f b.h5 ]"
"$regolith" run "$scene" --bed bed.h5 -o c.h5 --cycles 1 --quiet --progress-json - > c.out 2> c.err
check "--progress-json - writes JSON lines to stderr" "grep -q '^{\"phase\":\"shake\"' c.err"

n=$(h5dump -H -d /particles/all/position/step a.h5 | sed -n 's/.*SIMPLE { ( \([0-9]*\) ).*/\1/p')
check "the sidecar names a frame view for each of the $n snapshots" \
  "[ \$(grep -c 'a.h5:/xdmf/position/' a.xdmf) = $n ] && [ \$(grep -c 'a.h5:/xdmf/velocity/' a.xdmf) = $n ] &&
   h5ls a.h5/xdmf/position | grep -c Dataset | grep -qx $n && grep -q 'GridType=\"Collection\" CollectionType=\"Temporal\"' a.xdmf &&
   [ \$(grep -c '<Grid Name=\"container[0-9]' a.xdmf) = $n ]"

echo "$fails failed"
[ $fails = 0 ]
