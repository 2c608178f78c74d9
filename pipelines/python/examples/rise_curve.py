# SPDX-License-Identifier: MIT
"""The rise-cycle curve of a run: intruder height and 2 x median small-particle height against
shaking cycle, with the rise cycle marked. Usage: python3 rise_curve.py RUN.h5 OUT.png"""
import sys

import matplotlib
matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt

import regolith

run = regolith.open(sys.argv[1])
zl = run.observables["intruder_z"]
zs = run.observables["median_small_z"]
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(zl.cycle, zl.value, label="intruder height $z_l$")
ax.plot(zs.cycle, 2 * zs.value, label="2 x median small height $2 z_s$")
if run.rise_cycle == run.rise_cycle:  # not nan: the intruder surfaced
    ax.axvline(run.rise_cycle, color="k", ls="--", lw=0.8,
               label=f"rise cycle {run.rise_cycle:.2f}")
ax.set_xlabel("cycle")
ax.set_ylabel(f"height above the floor [{zl.unit}]")
ax.set_title(run.parameters["scene"]["name"] if "scene" in run.parameters else run.path)
ax.legend(loc="best", fontsize=8)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=100)
print(f"{sys.argv[2]}: {len(zl)} observations, rise cycle {run.rise_cycle:g}, "
      f"{run.n_snapshots} snapshots, author {run.author}")
