#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# `regolith export` (issue 25 item 8) on a tiny run with a few snapshots:
#  - --format lammps-dump: one multi-frame dump, read back by an independent parser (awk's
#    ITEM: sections, then Python), whose TIME/TIMESTEP and every column (id type radius x y z vx
#    vy vz omegax omegay omegaz) equal the run file's snapshots read with h5py, exactly (17
#    significant digits read back to the same doubles);
#  - --format vtk: every .vtp parsed with Python's xml module equals the run file likewise, and
#    the .pvd lists each file with its snapshot's time; where pvbatch is installed, ParaView's
#    PVD reader reads the same (pvd_check.py, shared with .ci/paraview-test);
#  - --frame/--cycle/--time pick snapshots as render does; a second export replaces its own
#    files, never another's without --force;
#  - bad input (not a run file, a bed file, a run without snapshots, an unknown format, -o onto
#    the input, --frame past the end) is one line and exit 2, leaving no file.
set -u
regolith=$(readlink -f "$1"); src=$(readlink -f "$2")
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
fails=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fails=$((fails+1)); fi; }
/usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null || { echo "SKIP: no h5py"; exit 77; }

sed 's/^cycles = 24/cycles = 6/' "$src/tests/pipelines/tiny.ini" > tiny.ini
"$regolith" run tiny.ini -o run.h5 --quiet > run.out 2>&1 || { cat run.out; echo "FAIL: run"; exit 1; }
nsnap=$(/usr/bin/python3 -c 'import h5py; print(len(h5py.File("run.h5")["particles/all/position/step"]))')
check "the run has a few snapshots ($nsnap)" "[ $nsnap -ge 3 ]"

"$regolith" export run.h5 --format lammps-dump -o run.dump > d.out 2>&1
check "lammps-dump exits 0 and says where" "[ \$? = 0 ] && grep -q 'run.dump' d.out"
check "the dump names its units (cgs) once" "[ \"\$(head -2 run.dump | tr '\n' ' ')\" = 'ITEM: UNITS cgs ' ] && [ \$(grep -c 'ITEM: UNITS' run.dump) = 1 ]"
check "the dump has one frame per snapshot" "[ \$(grep -c '^ITEM: TIMESTEP' run.dump) = $nsnap ]"
# the independent parser: awk splits the ITEM: sections into one table per frame
awk '/^ITEM: /{item=substr($0,7); next}
     item=="TIME"{t=$1} item=="TIMESTEP"{s=$1; f++}
     item ~ /^ATOMS /{print f-1, s, t, $0 > "atoms.txt"}
     item ~ /^BOX BOUNDS/{print f-1, $0 > "box.txt"}' run.dump
head -1 run.dump > /dev/null
cat > cmp_dump.py <<'PY'
import sys, h5py, numpy as np
f = h5py.File("run.h5", "r"); a = f["particles/all"]
pos, vel, om = a["position/value"][()], a["velocity/value"][()], a["angular_velocity/value"][()]
steps, times = a["position/step"][()], a["position/time"][()]
ids, sp, rad = a["id"][()], a["species"][()], a["radius"][()]
hdr = [l for l in open("run.dump") if l.startswith("ITEM: ATOMS")]
assert all(h.split()[2:] == "id type radius x y z vx vy vz omegax omegay omegaz".split() for h in hdr), hdr[0]
rows = np.loadtxt("atoms.txt")
F, N = pos.shape[0], pos.shape[1]
assert rows.shape == (F * N, 15), rows.shape
for k in range(F):
    r = rows[rows[:, 0] == k]
    assert (r[:, 1] == steps[k]).all() and (r[:, 2] == times[k]).all(), f"frame {k}: step/time"
    assert (r[:, 3] == ids).all() and (r[:, 4] == sp + 1).all() and (r[:, 5] == rad).all(), f"frame {k}: id/type/radius"
    for name, want, c in (("position", pos, 6), ("velocity", vel, 9), ("angular velocity", om, 12)):
        assert (r[:, c:c + 3] == want[k]).all(), f"frame {k}: {name} differs by {abs(r[:, c:c+3] - want[k]).max()}"
box = np.loadtxt("box.txt")  # per frame: x, y, z lines
assert box.shape == (3 * F, 3)
for k in range(F):
    b = box[box[:, 0] == k][:, 1:]
    lo, hi = pos[k] - rad[:, None], pos[k] + rad[:, None]
    assert (b[:, 0] <= lo.min(axis=0)).all() and (b[:, 1] >= hi.max(axis=0)).all(), f"frame {k}: box {b}"
    assert b[0, 0] == -3 and b[0, 1] == 3 and b[2, 1] == hi[:, 2].max(), f"frame {k}: box {b}"
print("dump ok", F, "frames", N, "spheres")
PY
/usr/bin/python3 cmp_dump.py > cmp_dump.out 2>&1
check "the dump's columns equal the run file's snapshots exactly ($(tail -1 cmp_dump.out))" "grep -q 'dump ok' cmp_dump.out"

"$regolith" export run.h5 --format vtk -o vtk > v.out 2>&1
check "vtk exits 0 and names the .pvd" "[ \$? = 0 ] && grep -q 'vtk/run.pvd' v.out"
check "vtk writes one .vtp per snapshot" "[ \$(ls vtk/frame_*.vtp | wc -l) = $nsnap ] && [ ! -e vtk/run.pvd.tmp ]"
cat > cmp_vtk.py <<'PY'
import sys, os, h5py, numpy as np, xml.etree.ElementTree as ET
folder = sys.argv[1]
f = h5py.File("run.h5", "r"); a = f["particles/all"]
pos, vel, om = a["position/value"][()], a["velocity/value"][()], a["angular_velocity/value"][()]
times = a["position/time"][()]
ids, sp, rad = a["id"][()], a["species"][()], a["radius"][()]
pvd = ET.parse(os.path.join(folder, "run.pvd")).getroot()
assert pvd.get("type") == "Collection"
sets = pvd.find("Collection").findall("DataSet")
assert len(sets) == len(times), len(sets)
def arr(parent, name):
    d = [e for e in parent.iter("DataArray") if e.get("Name") == name]
    assert len(d) == 1, name
    n = int(d[0].get("NumberOfComponents", "1"))
    v = np.array(d[0].text.split(), dtype=float)
    return v.reshape(-1, n) if n > 1 else v
for k, ds in enumerate(sets):
    assert float(ds.get("timestep")) == times[k], f"{k}: pvd time"
    root = ET.parse(os.path.join(folder, ds.get("file"))).getroot()
    assert root.get("type") == "PolyData"
    piece = root.find("PolyData/Piece")
    assert int(piece.get("NumberOfPoints")) == len(rad)
    assert arr(root.find("PolyData/FieldData"), "TimeValue")[0] == times[k]
    pd = piece.find("PointData")
    assert (arr(pd, "id") == ids).all() and (arr(pd, "type") == sp + 1).all() and (arr(pd, "radius") == rad).all()
    assert (arr(piece.find("Points"), "position") == pos[k]).all(), f"{k}: position"
    assert (arr(pd, "velocity") == vel[k]).all() and (arr(pd, "angular_velocity") == om[k]).all(), f"{k}: velocity"
    assert (arr(piece.find("Verts"), "offsets") == np.arange(1, len(rad) + 1)).all()
print("vtk ok", len(sets), "files")
PY
/usr/bin/python3 cmp_vtk.py vtk > cmp_vtk.out 2>&1
check "every .vtp (xml.etree) equals the run file's snapshots exactly ($(tail -1 cmp_vtk.out))" "grep -q 'vtk ok' cmp_vtk.out"

# ParaView's own reader, where it is installed (.ci/paraview-test installs it in CI)
if command -v pvbatch > /dev/null && /usr/bin/python3 -c 'import paraview' 2> /dev/null; then
  pvbatch --force-offscreen-rendering "$src/tests/pipelines/pvd_check.py" vtk/run.pvd run.h5 > pv.out 2> pv.err
  pv=$?
  check "ParaView's PVD reader loads the export as the run file holds it ($(head -1 pv.out))" "[ $pv = 0 ]"
else
  echo "skip: ParaView's PVD reader (no pvbatch here)"
fi

# the selection render uses
"$regolith" export run.h5 --format lammps-dump --frame 1 -o one.dump --quiet
check "--frame 1: one frame, snapshot 1's step" "[ \$(grep -c '^ITEM: TIMESTEP' one.dump) = 1 ] && [ \"\$(sed -n 6p one.dump)\" = \"\$(awk '/^ITEM: TIMESTEP/{getline; n++; if (n==2) print}' run.dump)\" ]"
"$regolith" export run.h5 --format vtk --cycle 0 -o first --quiet
check "--cycle 0: the first snapshot only" "[ \"\$(ls first)\" = \"\$(printf 'frame_00000.vtp\nrun.pvd')\" ]"
"$regolith" export run.h5 --format lammps-dump --time 1e9 -o late.dump > late.out 2>&1
check "--time past the end: exit 2, says so" "[ \$? = 2 ] && grep -q 'past the end' late.out && [ ! -e late.dump ]"

# outputs: its own files are replaced, others' only with --force
"$regolith" export run.h5 --format lammps-dump -o run.dump --quiet
check "a second export replaces its own dump" "[ \$? = 0 ]"
"$regolith" export run.h5 --format vtk -o vtk --quiet
check "a second export replaces its own vtk files" "[ \$? = 0 ]"
echo "keep me" > notes.txt
"$regolith" export run.h5 --format lammps-dump -o notes.txt > n.out 2>&1
check "another file needs --force" "[ \$? = 2 ] && grep -q -- '--force' n.out && grep -q 'keep me' notes.txt"
"$regolith" export run.h5 --format lammps-dump -o notes.txt --force --quiet
check "--force replaces it" "[ \$? = 0 ] && head -1 notes.txt | grep -q 'ITEM: UNITS'"
mkdir -p dumps; "$regolith" export run.h5 --format lammps-dump -o dumps --quiet
check "-o FOLDER: STEM.dump in it" "[ -s dumps/run.dump ]"

# bad input: one line, exit 2
"$regolith" pour tiny.ini -o bed.h5 --quiet > /dev/null 2>&1
sed 's/^snapshot_every = 2/snapshot_every = 0/' tiny.ini > nosnap.ini
"$regolith" run nosnap.ini -o nosnap.h5 --quiet --cycles 1 > /dev/null 2>&1
cp run.h5 orig.h5
bad() { # NAME REGEX ARGS...
  local name=$1 re=$2; shift 2
  "$regolith" export "$@" > bad.out 2>&1; local rc=$?
  check "$name: exit 2, one line ($(head -1 bad.out))" "[ $rc = 2 ] && [ \$(wc -l < bad.out) = 1 ] && grep -Eq -e \"\$re\" bad.out"
}
bad "not a run file" "notes.txt: not a run file" notes.txt --format vtk -o x1
bad "a bed file" "bed.h5: is a bed file, not a run file" bed.h5 --format vtk -o x2
bad "a run without snapshots" "nosnap.h5: no snapshots" nosnap.h5 --format lammps-dump -o x3.dump
bad "an unknown format" "'xyz' is not lammps-dump or vtk" run.h5 --format xyz
bad "no format" "give --format" run.h5
bad "-o onto the input" "is the input" run.h5 --format lammps-dump -o run.h5
bad "-o vtk onto the input" "not a folder" run.h5 --format vtk -o run.h5
bad "--frame past the end" "--frame 99: past the end" run.h5 --format vtk --frame 99 -o x4
bad "-o in a missing folder" "does not exist" run.h5 --format lammps-dump -o nowhere/x.dump
check "bad input leaves no file and the input intact" "[ ! -e x1 ] && [ ! -e x2 ] && [ ! -e x3.dump ] && [ ! -e x4 ] && cmp -s run.h5 orig.h5"

echo "$fails failed"
[ $fails = 0 ]
