#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""What part of a bowl's bed ever leaves the curved part (issue 22 item 4).

The bowl (data/scenes/bowl.ini) is a spherical cap of radius R whose lowest point is the floor,
continued above its rim by a vertical cylinder of the rim's radius. This script reads the
snapshots of each bowl run file of a sweep folder (DIR/runs/*.h5) and writes one row per run:

  frac_above_rim      the fraction of the small spheres whose centre was above the rim in at
                      least one snapshot
  frac_on_cylinder    the fraction that touched the cylinder above the rim in at least one
                      snapshot (centre above the rim, r_xy + a > R_rim: overlapping it)
  mean_above_rim      the mean over snapshots of the fraction of small spheres above the rim

Heights are relative to the moving floor (the container's z offset, /observables/container_z,
interpolated to the snapshot's time). Snapshots sample the bed once per cycle (or as the run
asked): a sphere that rose above the rim between two snapshots is not seen, so the fractions
are lower bounds. The rim is at height R + bowl_cap above the floor, its radius
sqrt(R^2 - bowl_cap^2).

usage: bowl-rim.py DIR [-o OUT.csv]      (CSV on stdout without -o)
"""
import argparse
import csv
import glob
import math
import os
import sys

try:
    import h5py
    import numpy as np
except ImportError as e:  # pragma: no cover
    sys.exit(f"bowl-rim.py: {e.name} is needed (Debian: python3-h5py, python3-numpy)")


def scene_text(f):
    v = f["/parameters/scene_ini"][()]
    return v.decode() if isinstance(v, bytes) else str(v)


def one_run(path):
    with h5py.File(path, "r") as f:
        c = f["/parameters/container"].attrs
        kind = c["kind"]
        kind = kind.decode() if isinstance(kind, bytes) else str(kind)
        if kind != "bowl":
            return None
        R = float(c["bowl_radius"])
        cap = float(c["bowl_cap"])
        if abs(cap) >= R:
            raise ValueError(f"{path}: bowl_cap {cap} outside (-R, R)")
        rim_z, rim_r = R + cap, math.sqrt(R * R - cap * cap)
        if "position" not in f["/particles/all"]:
            raise ValueError(f"{path}: no snapshots (the run saved none: plan snapshots = 0)")
        pos = f["/particles/all/position/value"]
        t = f["/particles/all/position/time"][:]
        radius = f["/particles/all/radius"][:]
        species = f["/particles/all/species"][:]
        ot = f["/observables/container_z/time"][:]
        oz = f["/observables/container_z/value"][:]
        small = species == np.min(species)  # species 0: the small spheres, 1: the intruder
        n_small = int(small.sum())
        ever_above = np.zeros(n_small, bool)
        ever_cyl = np.zeros(n_small, bool)
        fr = []
        for k in range(pos.shape[0]):
            x = pos[k][small]
            z = x[:, 2] - np.interp(t[k], ot, oz)
            above = z > rim_z
            cyl = above & (np.hypot(x[:, 0], x[:, 1]) + radius[small] > rim_r)
            ever_above |= above
            ever_cyl |= cyl
            fr.append(above.mean())
        seed = f["/parameters/scene"].attrs.get("seed", -1)
        dens = float(f["/parameters/intruder"].attrs["density"])
    return {
        "run_id": os.path.basename(path)[:-3],
        "seed": int(seed),
        "intruder.density": dens,
        "n_small": n_small,
        "snapshots": len(fr),
        "rim_z_cm": rim_z,
        "frac_above_rim": float(ever_above.mean()),
        "frac_on_cylinder": float(ever_cyl.mean()),
        "mean_above_rim": float(np.mean(fr)) if fr else float("nan"),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir", help="a sweep folder of bowl runs (its runs/*.h5)")
    ap.add_argument("-o", "--output", help="the CSV to write (default: stdout)")
    a = ap.parse_args()
    runs = sorted(glob.glob(os.path.join(a.dir, "runs", "*.h5")))
    if not runs:
        sys.exit(f"bowl-rim.py: {a.dir}: no run files under runs/")
    rows = []
    for p in runs:
        try:
            r = one_run(p)
        except (OSError, KeyError, ValueError) as e:
            sys.exit(f"bowl-rim.py: {p}: {e}")
        if r:
            rows.append(r)
    if not rows:
        sys.exit(f"bowl-rim.py: {a.dir}: no bowl runs")
    out = open(a.output, "w", newline="") if a.output else sys.stdout
    w = csv.DictWriter(out, fieldnames=list(rows[0].keys()), lineterminator="\n")
    w.writeheader()
    w.writerows(rows)


if __name__ == "__main__":
    main()
