#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The Python package pipelines/python/regolith on a real run of the tiny bed: regolith.open()
# gives the parameters, observables with units, snapshots and summary that the file holds
# (checked against h5py and `regolith info --json`); the frame views of the XDMF sidecar equal
# the H5MD frames; a run file with the old fixed-length strings still opens (in regolith info
# and in Python) with the same values; read_table() types a CSV's columns; the README's worked
# example (the rise-cycle curve) runs and writes a PNG. Where MDAnalysis is installed, its
# H5MD reader's verdict on the file is checked to be the one README states (it knows no cm).
# Exit 77 (skip) only if no python3 has numpy, h5py and matplotlib.
set -u
regolith=$(readlink -f "$1"); src=$(readlink -f "$2")
scene=$src/tests/pipelines/tiny.ini
py=""
for p in ${PYTHON:-} python3 /usr/bin/python3; do
  if command -v "$p" >/dev/null && "$p" -c 'import numpy, h5py, matplotlib' 2>/dev/null; then
    py=$p; break
  fi
done
[ -n "$py" ] || { echo "skip: no python3 with numpy, h5py and matplotlib (.ci/install-deps --test)"; exit 77; }
export PYTHONPATH=$src/pipelines/python${PYTHONPATH:+:$PYTHONPATH}
# the source tree's package has no layout.json beside it: it asks the program (info --layout)
export REGOLITH=$regolith; unset REGOLITH_LAYOUT
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }

"$regolith" run "$scene" -o a.h5 --cycles 8 --quiet --author "Ada Lovelace" > a.out 2>&1
check "a run to read" "[ -f a.h5 ]"
"$regolith" info --json a.h5 > info.json

check "regolith.open: parameters, observables, snapshots, summary" "$py - <<'PY'
import json, math
import numpy as np, h5py
import regolith
run = regolith.open('a.h5'); info = json.load(open('info.json'))
f = h5py.File('a.h5', 'r')
assert run.parameters['scene']['name'] == 'tiny', run.parameters['scene']
assert run.parameters['container']['radius'] == 3.0 and isinstance(run.parameters['program_version'], str)
assert run.parameters['scene_ini'].startswith('[scene]') or '[scene]' in run.parameters['scene_ini']
assert run.n_particles == info['particles'] == 151 and run.n_snapshots == info['snapshots']
zl = run.observables['intruder_z']
assert zl.unit == 'cm' and run.observables['cycle'].unit is None and run.observables['container_vz'].unit == 'cm s-1'
assert np.array_equal(zl.value, f['observables/intruder_z/value'][()]) and len(zl) == info['observations']
assert np.array_equal(zl.cycle, f['observables/cycle/value'][()])
s = run.snapshot(-1)
assert s.positions.shape == (151, 3) and np.array_equal(s.positions, f['particles/all/position/value'][-1])
assert np.array_equal(s.velocities, f['particles/all/velocity/value'][-1])
assert int(s.species.sum()) == 1 and s.radius[s.species == 1][0] == 1.0 and s.layer[s.species == 0].min() == 0
assert run.summary['steps'] == info['summary']['steps'] and run.summary['stopped_by'] == 'cycles'
assert math.isnan(run.rise_cycle) == (info['summary']['rise_cycle'] is None)
assert run.author == 'Ada Lovelace' and run.provenance['author'] == 'Ada Lovelace'
assert 'git_revision' in run.provenance and run.provenance['command_line'].startswith('regolith run')
# h5py reads the new strings as str, not bytes
assert isinstance(f['h5md/author'].attrs['name'], str) and f['particles/all/position/value'].attrs['unit'] == 'cm'
# the sidecar's frame views are the H5MD frames
for k in range(run.n_snapshots):
    assert np.array_equal(f[f'xdmf/position/{k}'][()], f['particles/all/position/value'][k])
    assert np.array_equal(f[f'xdmf/velocity/{k}'][()], f['particles/all/velocity/value'][k])
assert np.array_equal(f['xdmf/vertices'][()], np.arange(151))
PY"

# the old layout: every string fixed-length, units as before issue 13
check "a run file with fixed-length strings still opens, same values" "$py - <<'PY' && \"$regolith\" info old.h5 > old.txt 2>&1 && grep -q 'stopped by cycles' old.txt && \"$regolith\" info --json old.h5 | $py -c 'import json,sys; d=json.load(sys.stdin); assert d[\"program_version\"] == json.load(open(\"info.json\"))[\"program_version\"]'
import shutil, h5py, numpy as np
import regolith
shutil.copy('a.h5', 'old.h5')
with h5py.File('old.h5', 'r+') as f:
    def fix(name, obj):
        for k in list(obj.attrs):
            v = obj.attrs[k]
            if isinstance(v, str):
                obj.attrs.create(k, np.bytes_(v.encode()))
            elif isinstance(v, np.ndarray) and v.dtype.kind == 'O':
                obj.attrs.create(k, np.array([x.encode() for x in v], dtype='S'))
        if isinstance(obj, h5py.Dataset) and obj.dtype.kind == 'O' and obj.shape == ():
            strings.append(name)
    strings = []
    fix('/', f); f.visititems(fix)
    for name in strings:
        t = f[name][()]; t = t.decode() if isinstance(t, bytes) else t
        del f[name]; f.create_dataset(name, data=np.bytes_(t.encode()))
    assert f['summary'].attrs['stopped_by'] == b'cycles'
    f['observables/cycle/value'].attrs.create('unit', np.bytes_(b'-'))
a, b = regolith.open('a.h5'), regolith.open('old.h5')
assert repr(b.summary) == repr(a.summary) and repr(b.parameters) == repr(a.parameters), 'values differ'
assert b.observables['cycle'].unit is None and b.observables['intruder_z'].unit == 'cm'
PY"

printf 'scene,seed,omega_ratio,rise_cycle,surfaced\nquick,1,3.0,33.75,yes\nquick,2,3,nan,no\n' > summary.csv
check "read_table: a CSV as a structured array, numbers typed" "$py - <<'PY'
import numpy as np, regolith
t = regolith.read_table('summary.csv')
assert t.dtype.names == ('scene', 'seed', 'omega_ratio', 'rise_cycle', 'surfaced')
assert t['seed'].dtype == np.int64 and t['omega_ratio'].dtype == np.float64 and t['scene'].dtype.kind == 'U'
assert list(t['seed']) == [1, 2] and t['rise_cycle'][0] == 33.75 and np.isnan(t['rise_cycle'][1])
try:
    open('bad.csv', 'w').write('a,b\n1\n'); regolith.read_table('bad.csv'); raise SystemExit('no error')
except ValueError as e:
    assert 'bad.csv:2' in str(e), e
PY"

"$py" "$src/pipelines/python/examples/rise_curve.py" a.h5 rise.png > ex.out 2>&1
check "the README's worked example writes the rise-cycle curve" \
  "[ -s rise.png ] && head -c 8 rise.png | od -An -c | grep -q 'P   N   G' && grep -q 'author Ada Lovelace' ex.out"

# The package spells no group or dataset name itself: it reads the layout the program gives
# (regolith info --layout, from core/sim/runfile_layout.h). With a layout that moves /summary
# and /particles/all, it reads a file moved the same way, and refuses the original.
"$regolith" info --layout > layout.json
check "info --layout: the run file's names and observables with units, as JSON" "$py - <<'PY'
import json, regolith
L = json.load(open('layout.json'))
assert L == regolith.layout(), 'the package reads the program layout'
assert L['groups']['particles'] == 'particles/all' and L['element']['value'] == 'value'
assert {'name': 'intruder_z', 'unit': 'cm'} in L['observables'] and {'name': 'cycle', 'unit': None} in L['observables']
assert 'stopped_by' in L['summary_attributes']
PY"
cat > open_moved.py <<'PY'
import sys
import regolith
run = regolith.open(sys.argv[1])
s = run.snapshot(-1)
print(run.summary["stopped_by"], run.n_particles, s.positions.shape)
PY
check "the package follows a changed layout (REGOLITH_LAYOUT), names from nowhere else" "$py - <<'PY'
import json, os, shutil, subprocess, sys
import h5py
shutil.copy('a.h5', 'moved.h5')
with h5py.File('moved.h5', 'a') as f:
    f.move('summary', 'summary_moved')
    f.create_group('parts')
    f.move('particles/all', 'parts/every')
L = json.load(open('layout.json'))
L['groups']['summary'] = 'summary_moved'; L['groups']['particles'] = 'parts/every'
json.dump(L, open('moved.json', 'w'))
env = dict(os.environ, REGOLITH_LAYOUT='moved.json')
out = subprocess.run([sys.executable, 'open_moved.py', 'moved.h5'], env=env, capture_output=True, text=True)
assert out.returncode == 0 and out.stdout.split()[0] == 'cycles', (out.stdout, out.stderr)
bad = subprocess.run([sys.executable, 'open_moved.py', 'a.h5'], env=env, capture_output=True, text=True)
assert bad.returncode != 0 and 'not a regolith run file' in bad.stderr, bad.stderr
PY"

if "$py" -c 'import MDAnalysis' 2>/dev/null; then
  check "MDAnalysis 2.4: refuses the unit cm itself (not bytes), with or without convert_units" "$py - <<'PY' 2>/dev/null
import warnings; warnings.simplefilter('ignore')
from MDAnalysis.coordinates.H5MD import H5MDReader
for conv in (True, False):
    try:
        H5MDReader('a.h5', convert_units=conv); raise SystemExit('MDAnalysis loaded it: update README')
    except RuntimeError as e:
        assert \"length unit 'cm' is not recognized\" in str(e), e
PY"
else
  echo "note: MDAnalysis not installed, its check is left out"
fi

echo "$fails failed"
[ $fails = 0 ]
