# SPDX-License-Identifier: MIT
"""Read regolith's run files (H5MD, see core/README.md) and sweep tables with numpy + h5py.

    import regolith
    run = regolith.open("quick.h5")
    run.parameters["shaking"]["omega"]        # the scene as nested dicts, numbers as float
    z = run.observables["intruder_z"]          # z.cycle, z.time, z.step, z.value, z.unit
    snap = run.snapshot(-1)                    # positions, velocities, radius, species, layer
    run.summary["rise_cycle"]                  # nan if the intruder never surfaced
    table = regolith.read_table("summary.csv")  # a numpy structured array

Strings come back as str for run files of every regolith version (older ones stored
fixed-length strings, which h5py returns as bytes).

The file's layout (group, dataset and attribute names) is not spelled here: it is the
program's, read from layout.json beside this file (generated at build time by
`regolith info --layout` and installed with the package), else from $REGOLITH_LAYOUT (a file),
else, in the source tree, from build/pipelines/layout.json (unless $REGOLITH is set), else
from `regolith info --layout` itself ($REGOLITH, else regolith on the PATH).
"""
import builtins as _builtins
import csv as _csv
import json as _json
import math as _math
import os as _os
import subprocess as _subprocess

import h5py as _h5py
import numpy as _np

__all__ = ["open", "read_table", "layout", "Run", "Series", "Snapshot"]


def _text(v):
    """An attribute value as str (bytes of old fixed-length strings decoded), arrays of
    strings as lists of str, numbers as Python or numpy numbers."""
    if isinstance(v, (bytes, _np.bytes_)):
        return v.decode("utf-8")
    if isinstance(v, _np.ndarray):
        if v.dtype.kind in "SO":
            return [_text(x) for x in v.tolist()]
        if v.shape == ():
            return v.item()
        return v
    if isinstance(v, _np.generic):
        return v.item()
    return v


_LAYOUT = None


def layout():
    """The run file's layout as the program describes it (`regolith info --layout`)."""
    global _LAYOUT
    if _LAYOUT is None:
        pkg = _os.path.dirname(_os.path.abspath(__file__))
        here = _os.path.join(pkg, "layout.json")
        # the source tree (PYTHONPATH=pipelines/python): the build folder's layout.json
        tree = _os.path.join(pkg, "..", "..", "..", "build", "pipelines", "layout.json")
        path = here if _os.path.exists(here) else _os.environ.get("REGOLITH_LAYOUT")
        if not path and _os.path.exists(tree) and not _os.environ.get("REGOLITH"):
            path = tree
        if path:
            with _builtins.open(path) as fh:
                _LAYOUT = _json.load(fh)
        else:
            exe = _os.environ.get("REGOLITH", "regolith")
            try:
                out = _subprocess.run([exe, "info", "--layout"], check=True,
                                      capture_output=True, text=True).stdout
            except (OSError, _subprocess.CalledProcessError) as e:
                raise RuntimeError(f"regolith: no layout.json beside {__file__} and "
                                   f"`{exe} info --layout` failed ({e}); set $REGOLITH to the "
                                   "program or $REGOLITH_LAYOUT to its layout.json") from None
            _LAYOUT = _json.loads(out)
    return _LAYOUT


def _attrs(obj):
    return {k: _text(obj.attrs[k]) for k in obj.attrs}


class Series:
    """One observable: step, time [s], cycle and value as numpy arrays; unit is the H5MD unit
    string ("cm", "cm s-1") or None for a dimensionless one."""

    def __init__(self, name, step, time, value, unit, cycle):
        self.name, self.step, self.time, self.value, self.unit = name, step, time, value, unit
        self.cycle = cycle

    def __len__(self):
        return len(self.value)

    def __repr__(self):
        return f"Series({self.name!r}, {len(self)} values, unit={self.unit!r})"


class Snapshot:
    """Snapshot k of a run: time [s], step, positions [N,3] cm, velocities [N,3] cm/s,
    angular_velocities [N,3] rad/s, and per particle radius [cm], species (1 = the
    intruder), layer (initial layer, 0 = bottom), id."""

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def __repr__(self):
        return f"Snapshot(k={self.k}, time={self.time:g} s, {len(self.radius)} particles)"


class Run:
    """A run file opened for reading (use as a context manager, or call close())."""

    def __init__(self, path):
        self.path = str(path)
        self._f = _h5py.File(self.path, "r")
        f = self._f
        L = self._L = layout()
        G, E, P = L["groups"], L["element"], L["per_particle"]
        if G["summary"] not in f or G["parameters"] not in f or G["particles"] not in f:
            self._f.close()
            raise ValueError(f"{self.path}: not a regolith run file (no /{G['summary']}, "
                             f"/{G['parameters']} or /{G['particles']})")
        self.parameters = self._read_parameters(f[G["parameters"]])
        self.summary = _attrs(f[G["summary"]])
        self.author = _text(f[G["author"]].attrs.get(L["attributes"]["name"], "")) \
            if G["author"] in f else ""
        self.provenance = _attrs(f[G["provenance"]]) if G["provenance"] in f else {}
        self.observables = {}
        unit_attr = L["attributes"]["unit"]
        obs = f[G["observables"]]
        cycle = obs["cycle"][E["value"]][()] if "cycle" in obs else None
        for name, g in obs.items():
            v = g[E["value"]]
            unit = _text(v.attrs[unit_attr]) if unit_attr in v.attrs else None
            if unit == "-":  # files before the H5MD units strings
                unit = None
            self.observables[name] = Series(name, g[E["step"]][()], g[E["time"]][()], v[()],
                                            unit, cycle)
        a = f[G["particles"]]
        self.radius = a[P["radius"]][()]
        self.species = a[P["species"]][()]
        self.layer = a[P["layer"]][()]
        self.mass = a[P["mass"]][()]
        self.id = a[P["id"]][()]
        pos = a[L["elements"]["position"]["name"]]
        self.snapshot_time = pos[E["time"]][()]
        self.snapshot_step = pos[E["step"]][()]

    @staticmethod
    def _read_parameters(g):
        out = _attrs(g)
        for k, v in g.items():
            if isinstance(v, _h5py.Group):
                out[k] = _attrs(v)
            else:
                out[k] = _text(v[()])
        return out

    @property
    def n_snapshots(self):
        return len(self.snapshot_time)

    @property
    def n_particles(self):
        return len(self.radius)

    def snapshot(self, k):
        """Snapshot k (negative counts from the end)."""
        n = self.n_snapshots
        if not -n <= k < n:
            raise IndexError(f"{self.path}: snapshot {k} of {n}")
        k %= n
        L = self._L
        a, el, value = self._f[L["groups"]["particles"]], L["elements"], L["element"]["value"]
        frame = {name: a[el[name]["name"]][value][k] for name in el}
        return Snapshot(k=k, time=float(self.snapshot_time[k]),
                        step=int(self.snapshot_step[k]),
                        positions=frame["position"], velocities=frame["velocity"],
                        angular_velocities=frame["angular_velocity"],
                        radius=self.radius, species=self.species, layer=self.layer, id=self.id)

    def snapshots(self):
        for k in range(self.n_snapshots):
            yield self.snapshot(k)

    @property
    def rise_cycle(self):
        """The cycle at which the intruder surfaced (nan if it did not)."""
        return float(self.summary.get("rise_cycle", _math.nan))

    def close(self):
        self._f.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return (f"Run({self.path!r}: {self.n_particles} particles, {self.n_snapshots} "
                f"snapshots, rise cycle {self.rise_cycle:g})")


def open(path):  # noqa: A001 - the package's entry point, regolith.open()
    """Open a run file written by `regolith run`."""
    return Run(path)


def _convert(col):
    """A column of strings as int64 if every cell is an integer, float64 if every cell is a
    number ("nan", "inf" and empty cells count, as nan), else str."""
    try:
        if all(c.strip() and c.strip().lstrip("+-").isdigit() for c in col):
            return _np.array([int(c) for c in col], dtype=_np.int64)
    except ValueError:
        pass
    try:
        return _np.array([float(c) if c.strip() else _math.nan for c in col], dtype=_np.float64)
    except ValueError:
        return _np.array(col, dtype=str)


def read_table(path):
    """A CSV file with a header row (such as the summary.csv of `regolith sweep collect`) as a
    numpy structured array: one field per column, numeric columns as int64 or float64, the
    others as str. Lines starting with '#' before the header are skipped."""
    with _builtins.open(path, newline="") as fh:
        rows = [r for r in _csv.reader(fh)]
    while rows and (not rows[0] or rows[0][0].startswith("#")):
        rows.pop(0)
    if not rows:
        raise ValueError(f"{path}: no header row")
    header, body = [h.strip() for h in rows[0]], [r for r in rows[1:] if r]
    if len(set(header)) != len(header) or any(not h for h in header):
        raise ValueError(f"{path}:1: the header has empty or repeated column names")
    for i, r in enumerate(body, start=2):
        if len(r) != len(header):
            raise ValueError(f"{path}:{i}: {len(r)} cells, the header has {len(header)}")
    cols = [_convert([r[j] for r in body]) for j in range(len(header))]
    dtype = [(h, c.dtype) for h, c in zip(header, cols)]
    out = _np.empty(len(body), dtype=dtype)
    for h, c in zip(header, cols):
        out[h] = c
    return out

