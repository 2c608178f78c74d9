# SPDX-License-Identifier: MIT
# A `regolith export --format vtk` folder read with ParaView's PVD reader (the one ParaView picks
# for a .pvd) equals the run file it came from: every snapshot time, point, radius, type,
# velocity and angular velocity (h5py). Usage: pvbatch pvd_check.py FOLDER/STEM.pvd RUN.h5
import sys
import h5py, numpy as np
from paraview.simple import PVDReader
from paraview import servermanager as sm
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet
from vtkmodules.util.numpy_support import vtk_to_numpy
pvd, h5 = sys.argv[1], sys.argv[2]
a = h5py.File(h5, "r")["particles/all"]
want = {"position": a["position/value"][()], "velocity": a["velocity/value"][()],
        "angular_velocity": a["angular_velocity/value"][()]}
times, radius, species = a["position/time"][()], a["radius"][()], a["species"][()]
r = PVDReader(FileName=pvd); ts = list(r.TimestepValues); problems = []
if len(ts) != len(times) or not np.allclose(ts, times, rtol=1e-12, atol=0):
    problems.append(f"{len(ts)} timesteps: not the run file's {len(times)} snapshot times")
for k, t in enumerate(ts[:len(times)]):
    r.UpdatePipeline(t); d = sm.Fetch(r)
    if isinstance(d, vtkCompositeDataSet):
        it = d.NewIterator(); it.InitTraversal(); d = it.GetCurrentDataObject()
    pd = d.GetPointData()
    got = {n: vtk_to_numpy(pd.GetArray(n)) for n in ("velocity", "angular_velocity", "radius", "type")}
    got["position"] = vtk_to_numpy(d.GetPoints().GetData())
    if d.GetNumberOfPoints() != len(radius) or d.GetNumberOfCells() != len(radius):
        problems.append(f"t={t:g}: {d.GetNumberOfPoints()} points, {d.GetNumberOfCells()} cells")
    elif not np.array_equal(got["radius"], radius) or not np.array_equal(got["type"], species + 1):
        problems.append(f"t={t:g}: radius/type differ from the run file")
    for n in ("position", "velocity", "angular_velocity"):
        if not np.array_equal(got[n], want[n][k]):
            problems.append(f"t={t:g}: {n} differs from the run file")
print(f"PVDReader: {len(ts)} timesteps of {len(radius)} points; position velocity angular_velocity")
for p in problems[:5]:
    print("  FAIL", p)
sys.exit(1 if problems else 0)
