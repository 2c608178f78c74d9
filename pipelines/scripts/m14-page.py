#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The M14 campaign's page (issue 14): from a campaign folder (one sweep folder per plan, as
pipelines/scripts/m14-campaign.sh makes them) write data/results/m14/:

  PLAN/summary.csv, PLAN/points.csv  each plan's collected tables, copied (a points.csv written
                                     before it carried regolith_version and git_revision gets
                                     them from its own summary.csv: the same collect wrote both)
  PLAN.png                           the plan's figure, `regolith sweep plot DIR -o PLAN.png`
  README.md                          for each experiment: the plan, the command, the figure, a
                                     table of our numbers per point (rise cycle mean +- se, the
                                     surfaced fraction, the final intruder height) and, where
                                     ../shared/reference/data/paper_setup.csv gives M14's number
                                     or set-up, that beside ours; the wall time of each plan.

The campaign folder is only read. README.md is generated whole, except the text between
`<!-- hand: NAME begin -->` and `<!-- hand: NAME end -->` markers, which is read from the
existing README.md and put back in its place on every run (a block whose place is gone is kept
at the end, under "Hand-written text without a place", never dropped).

Figures come from PLplot through `regolith sweep plot`; this script needs only Python's standard
library.

usage: m14-page.py CAMPAIGN [--out DIR] [--regolith EXE] [--log DRIVER.log] [--reference CSV]
                            [--source ROOT] [--form reduced|full] [PLAN...]
Every plan of data/plans/m14/reduced/ (or the full ones) gets a section, started or not.
exit codes: 0 ok, 1 a figure or a copy failed, 2 usage error
"""
import argparse
import csv
import io
import math
import os
import re
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# M14's number or set-up for each experiment: the rows of paper_setup.csv to quote, and for
# some points the paper's value to put beside ours (a function of the point's scene values).
PAPER_ROWS = {
    "cost-vs-science-error": ["R1", "R2", "S6", "S7"],
    "fig03-restitution-grid": ["S5", "R1", "R6"],
    "fig04-rise-vs-restitution": ["S5", "R1", "R2"],
    "fig05-friction-map": ["F1", "F9", "S5"],
    "fig06-layer-mixing": ["S18", "F1"],
    "fig07-zero-friction": ["S5", "S1"],
    "fig08-oscillation-map": ["O1", "O7", "D1", "D2", "D3"],
    "fig09-rise-speed-deep": ["S13", "O7", "O6", "D3", "D6"],
    "fig09-rise-speed-shallow": ["S12", "O7", "O6", "D3", "D6"],
    "fig09-rise-speed-wide": ["S14", "O7", "O6", "D3", "D6"],
    "fig10-tancredi": ["T1", "T2", "T3", "T4", "T5", "T8", "T9"],
    "fig12-gravity-w3-a1": ["L1", "L2"],
    "fig13-gravity-w3-a3": ["L1", "L2"],
    "sec35-jolt-random": ["J2"],
    "sec35-jolt-vertical": ["J1"],
    "sec4-bowl": ["J4", "C1"],
}

# The figure's column where M14's figure shows another quantity than the default (the rise
# cycle, or the final height for plans that stop by cycles): regular expressions tried on
# summary.csv's header in order; a column that is not there (yet) is skipped.
FIGURE_Y = {
    "fig06-": [r"mix"],                  # Fig. 6: layer mixing
    "fig07-": [r"convect", r"mix"],      # Fig. 7: the convection pattern
    "fig09-": [r"^rise_speed_cm_s$"],    # Fig. 9: rise speed against v~_osc
}

# The figure's horizontal axis where it is a column (per-point means: `sweep plot --x COLUMN`)
# rather than the plan's axis: what each saving in k_n or dt costs, against CPU time.
FIGURE_X = {
    "cost-vs-science-error": "run_time_s",
}

# M14 Fig. 9 across beds (`regolith scaling critical-speed --from ...` on the copied tables):
# (plan, bed, rows kept). A key that is not a column of the plan's table (Ã or ω̃ held at the
# plan's scene value) is set from data/scenes/SCENE.ini.
FIG9_SOURCES = [
    ("fig08-oscillation-map", "default", []),
    ("fig04-rise-vs-restitution", "default", ["material.eps_n=0.5"]),
    ("fig09-rise-speed-shallow", "shallow", []),
    ("fig09-rise-speed-deep", "deep", []),
    ("fig09-rise-speed-wide", "wide", []),
]
FIG9_ROWS = ["O6", "O7", "D3", "D4", "D6"]

M14_DEFAULT = "92.0 ± 6.7 cycles (R1, R2)"


def _num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _groups(scene):
    """(A~, w~, Gamma~, v~_osc) of a run's scene when it gives them as ratios (M14 D1-D3)."""
    a = _num(scene.get("shaking.amplitude_ratio"))
    w = _num(scene.get("shaking.omega_ratio"))
    if math.isnan(a) or math.isnan(w):
        return None
    return a, w, a * w * w, a * w


def paper_point(plan, scene):
    """M14's value (or criterion) for one point, or None."""
    eps = (scene.get("material.eps_n"), scene.get("material.eps_t"))
    mu = (scene.get("material.mu_s"), scene.get("material.mu_r"))
    default_material = (_num(eps[0]) == 0.5 and _num(eps[1]) == 0.5 and _num(mu[0]) == 0.7
                        and _num(mu[1]) == 0.1)
    if plan in ("fig03-restitution-grid", "fig04-rise-vs-restitution"):
        return M14_DEFAULT + " at M14's default ε = 0.5" if default_material else None
    if plan == "cost-vs-science-error":
        kn, dt = _num(scene.get("numerics.k_n")), _num(scene.get("numerics.dt"))
        if abs(kn / 2.261947e9 - 1) < 1e-6 and abs(dt / 1.851201e-6 - 1) < 1e-6:
            return M14_DEFAULT + " with M14's k_n, dt (S6, S7)"
        return "— (M14 ran k₀, dt₀ only)"
    if plan.startswith("fig08") or plan.startswith("fig09"):
        g = _groups(scene)
        if not g:
            return None
        a, w, gam, v = g
        if gam >= 1.2 and v >= 1.2:
            expect = "BNE expected"
        elif gam < 0.8 or v < 0.8:
            expect = "no BNE expected"
        else:
            expect = "marginal"
        return "Γ̃ = %.3g, ṽ_osc = %.3g: %s (O7: Γ̃ ≳ 1 and ṽ_osc ≳ 1)" % (gam, v, expect)
    if plan in ("fig12-gravity-w3-a1", "fig13-gravity-w3-a3"):
        return "L2: BNE at every gravity for (ω̃, Ã) = (3, 1) and (3, 3)"
    if plan == "sec35-jolt-vertical":
        return "J1: the intruder reaches the surface in ~20 s"
    if plan == "sec35-jolt-random":
        return "J2: after ~180 s the intruder has risen only ~1/4 of the bed depth"
    if plan == "fig10-tancredi":
        return "T5: A = v_f × 0.1 s, ω = 10 rad/s; M14 Fig. 10: BNE at the larger v_f"
    return None


# ---------------------------------------------------------------------------------------------

def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return (rows[0], rows[1:]) if rows else ([], [])


def read_manifest(d):
    plan = {"axes": [], "runs": []}
    with open(os.path.join(d, "sweep.tsv")) as f:
        for line in f:
            p = line.rstrip("\n").split("\t")
            if p[0] == "plan":
                plan["name"], plan["path"] = p[1], p[2]
            elif p[0] == "axis":
                plan["axes"].append((p[1], p[2].split(",")))
            elif p[0] == "run":
                plan["runs"].append({"id": p[2], "point": int(p[3]), "seed": p[4],
                                     "values": p[10:]})
    return plan


def read_scene(path):
    """SECTION.KEY -> value of an INI scene file (what sweep_dir.c writes)."""
    out, sec = {}, ""
    try:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if not line or line[0] in ";#":
                    continue
                if line.startswith("["):
                    sec = line.strip("[]").strip()
                elif "=" in line:
                    k, v = line.split("=", 1)
                    out[sec + "." + k.strip()] = v.strip()
    except OSError:
        pass
    return out


def plan_header(path):
    """(title, set-up/reduction text) from the plan file's leading comment block."""
    title, reduced, lines = [], [], []
    try:
        with open(path) as f:
            for line in f:
                if not line.startswith("#"):
                    break
                lines.append(line[1:].strip())
    except OSError:
        return "", ""
    part = title
    for line in lines:
        if line.startswith("Set-up rules"):
            part = None
        elif line.startswith("REDUCED"):
            part = reduced
        if part is not None:
            part.append(line)
        elif part is None and reduced:
            reduced.append(line)
    return " ".join(title), " ".join(reduced)


def short(value):
    """An axis value for a table cell: numbers with 4 significant digits, text as it is."""
    x = _num(value)
    if math.isnan(x) or value.strip() == "":
        return value if value != "" else "(empty)"
    return "%.4g" % x


def mean_se(xs):
    xs = [x for x in xs if not math.isnan(x)]
    if not xs:
        return math.nan, math.nan, 0
    m = sum(xs) / len(xs)
    if len(xs) < 2:
        return m, math.nan, len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1))
    return m, sd / math.sqrt(len(xs)), len(xs)


def fmt(m, se, digits=4):
    if math.isnan(m):
        return "—"
    s = "%.*g" % (digits, m)
    if not math.isnan(se):
        s += " ± %.2g" % se
    return s


def wall_times(log_paths):
    """PLAN -> seconds from the campaign driver's 'PLAN done in N s' lines (the last one)."""
    out = {}
    for p in log_paths:
        try:
            with open(p) as f:
                for line in f:
                    m = re.search(r"worker \d+: (\S+) (done in|FAILED after) (\d+) s", line)
                    if m:
                        out[m.group(1)] = (int(m.group(3)), m.group(2) == "done in")
        except OSError:
            pass
    return out


def full_estimate(regolith, plan):
    """'N runs, at most X CPU-hours' from `regolith sweep plan` of the full form."""
    r = subprocess.run([regolith, "sweep", "plan", plan], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    runs = re.search(r" = (\d+) runs \((\w+)\), (\d+) beds? to pour", r.stdout)
    hours = re.search(r"estimated CPU time at most (\S+) CPU-hours", r.stdout)
    if r.returncode or not runs or not hours:
        return None
    return ("%s runs and %s pour%s, at most %s CPU-hours by `regolith sweep plan` (for a "
            "cluster: `regolith sweep run %s -o DIR --slurm`)" %
            (runs.group(1), runs.group(3), "" if runs.group(3) == "1" else "s", hours.group(1),
             plan[plan.find("data/plans/"):]))


def read_reference(path):
    try:
        with open(path, newline="") as f:
            return {r["id"]: r for r in csv.DictReader(f)}
    except OSError:
        return {}


def hand_blocks(readme):
    """NAME -> text of every hand-written block of an existing page."""
    try:
        with open(readme) as f:
            text = f.read()
    except OSError:
        return {}
    pat = re.compile(r"<!-- hand: (\S+) begin -->\n(.*?)<!-- hand: \1 end -->", re.S)
    return {m.group(1): m.group(2) for m in pat.finditer(text)}


class Page:
    def __init__(self, old):
        self.old, self.used, self.out = old, set(), io.StringIO()

    def w(self, s=""):
        self.out.write(s + "\n")

    def hand(self, name, placeholder):
        self.used.add(name)
        body = self.old.get(name, "*(" + placeholder + ")*\n")
        self.w("<!-- hand: %s begin -->" % name)
        self.out.write(body)
        self.w("<!-- hand: %s end -->" % name)


# ---------------------------------------------------------------------------------------------

KNOWN = {"surfaced", "rise_cycle", "rise_cycle_phase2", "rise_cycle_phase3", "rise_cycle_phase4",
         "rise_time_s", "rise_speed_cm_s", "final_intruder_z_cm", "bed_depth_cm", "cycles_run",
         "run_time_s", "particle_steps_per_s", "seed", "t_end_s", "threshold_at_rise_cm",
         "n_tests", "n_sparse_tests"}


def copy_tables(src, dst):
    """Copy summary.csv and points.csv; give points.csv the version columns if it lacks them.
    Returns (version, revision) of the table, '' when absent."""
    os.makedirs(dst, exist_ok=True)
    head, rows = read_csv(os.path.join(src, "summary.csv"))
    ver = rev = ""
    if "regolith_version" in head and rows:
        ver = rows[0][head.index("regolith_version")]
        rev = rows[0][head.index("git_revision")]
    shutil.copyfile(os.path.join(src, "summary.csv"), os.path.join(dst, "summary.csv"))
    ph, prows = read_csv(os.path.join(src, "points.csv"))
    if "regolith_version" not in ph:
        ph = ph + ["regolith_version", "git_revision"]
        prows = [r + [ver, rev] for r in prows]
    with open(os.path.join(dst, "points.csv"), "w", newline="") as f:
        wr = csv.writer(f, lineterminator="\n")
        wr.writerow(ph)
        wr.writerows(prows)
    return ver, rev


def experiment(page, plan, d, out, args, times, ref):
    """One plan's section. Returns a row of the overview table."""
    started = os.path.isfile(os.path.join(d, "sweep.tsv"))
    man = read_manifest(d) if started else {
        "path": os.path.join("data", "plans", "m14", *(["reduced"] if args.form == "reduced"
                                                        else []), plan + ".ini"),
        "axes": [], "runs": []}
    full_only = not started and not os.path.exists(os.path.join(args.source, man["path"]))
    if full_only:
        man["path"] = os.path.join("data", "plans", "m14", plan + ".ini")
    rel_plan = man["path"]
    i = rel_plan.find("data/plans/")
    rel_plan = rel_plan[i:] if i >= 0 else rel_plan
    src_plan = os.path.join(args.source, rel_plan)
    title, reduction = plan_header(src_plan if os.path.exists(src_plan) else man["path"])
    full = rel_plan.replace("/reduced/", "/")
    page.w("## %s" % plan)
    page.w()
    if title:
        page.w(title)
        page.w()
    link = os.path.relpath(os.path.join(args.source, rel_plan), out)
    page.w("- **Plan:** [`%s`](%s)%s" % (rel_plan, link, (
        " (the full form for a cluster: [`%s`](%s))" %
        (full, os.path.relpath(os.path.join(args.source, full), out)))
        if full != rel_plan and os.path.exists(os.path.join(args.source, full)) else ""))
    if full != rel_plan and os.path.exists(os.path.join(args.source, full)):
        est = full_estimate(args.regolith, os.path.join(args.source, full))
        if est:
            page.w("- **Full form:** %s" % est)
    if reduction:
        page.w("- **Reduced:** %s" % reduction.replace("REDUCED form, run on 2 cores for "
                                                       "data/results/m14/: ", ""))
    form = "reduced" if "/reduced/" in rel_plan else "full"
    page.w("- **Command:** `pipelines/scripts/m14-campaign.sh %s OUT 2 %s`, which runs "
           "`regolith sweep run %s -o OUT/%s -j 1 && regolith sweep collect OUT/%s`" %
           (form, plan, rel_plan, plan, plan))
    if full_only:
        page.w("- **Status:** not in the %s campaign (no %s form of this plan): the full plan "
               "is for a cluster" % (args.form, args.form))
        page.w()
        page.hand("discussion-" + plan, "the lead's note on %s" % plan)
        page.w()
        return [plan, "—", "—", "full plan only", "—"]
    if not started:
        page.w("- **Status:** not started")
        page.w()
        page.hand("discussion-" + plan, "the lead's discussion of %s: where we agree with M14, "
                  "where not and why" % plan)
        page.w()
        return [plan, "—", "—", "not started", "—"]
    n_runs = len(man["runs"])
    wt = times.get(plan)
    collected = os.path.exists(os.path.join(d, "summary.csv"))
    n_files = len([f for f in os.listdir(os.path.join(d, "runs"))
                   if f.endswith(".h5")]) if os.path.isdir(os.path.join(d, "runs")) else 0
    if not collected:
        page.w("- **Status:** not collected yet: %d of %d runs have a run file%s" %
               (n_files, n_runs, "; the plan FAILED after %d s" % wt[0] if wt and not wt[1]
                else ""))
        page.w()
        page.hand("discussion-" + plan, "the lead's discussion of %s: where we agree with M14, "
                  "where not and why" % plan)
        page.w()
        return [plan, "%d" % n_runs, "—", "not collected", "—"]
    ver, rev = copy_tables(d, os.path.join(out, plan))
    head, rows = read_csv(os.path.join(d, "summary.csv"))
    col = {h: k for k, h in enumerate(head)}

    def v(r, name):
        return _num(r[col[name]]) if name in col else math.nan

    run_time = sum(v(r, "run_time_s") for r in rows if not math.isnan(v(r, "run_time_s")))
    n_surf = sum(1 for r in rows if v(r, "surfaced") == 1)
    n_read = sum(1 for r in rows if not math.isnan(v(r, "cycles_run")))
    wall = ("%d s (%.2g h) by the campaign driver's log" % (wt[0], wt[0] / 3600)
            if wt and wt[1] else "not in the driver's log")
    page.w("- **Wall time:** %s; the runs' own run_time_s add up to %.0f s (%d runs on one core "
           "each, %d with a readable run file)" % (wall, run_time, n_runs, n_read))
    page.w("- **Tables:** [`%s/summary.csv`](%s/summary.csv) (one row per run), "
           "[`%s/points.csv`](%s/points.csv) (one per point); regolith %s, git %s" %
           (plan, plan, plan, plan, ver or "?", rev or "?"))
    # the figure
    png = os.path.join(out, plan + ".png")
    cmd = [args.regolith, "sweep", "plot", d, "-o", png]
    if plan in FIGURE_X and FIGURE_X[plan] in head:
        cmd += ["--x", FIGURE_X[plan]]
    for prefix, pats in FIGURE_Y.items():
        if plan.startswith(prefix):
            hit = [h for pat in pats for h in head if re.search(pat, h)]
            if hit:
                cmd += ["--y", hit[0]]
                break
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode:
        sys.stderr.write("m14-page: %s: %s" % (plan, r.stderr))
        args.failed += 1
        page.w("- **Figure:** `regolith sweep plot` failed: %s" % r.stderr.strip())
    else:
        page.w("- **Figure:** `regolith sweep plot OUT/%s -o data/results/m14/%s.png%s`" %
               (plan, plan, "".join(" " + a for a in cmd[6:])))
        page.w()
        page.w("![%s](%s.png)" % (plan, plan))
    page.w()
    # our numbers per point
    keys = [k for _, ks in man["axes"] for k in ks]
    # one column per axis that varies (its first key: tied keys share its values)
    shown = [ks[0] for _, ks in man["axes"]
             if ks[0] in col and len({r[col[ks[0]]] for r in rows}) > 1] or keys[:1]
    pts = {}
    for r in rows:
        pts.setdefault(tuple(r[col[k]] for k in keys if k in col), []).append(r)
    first_run = {}
    for run in man["runs"]:
        first_run.setdefault(run["point"], run["id"])
    extra = [h for h in head if h not in KNOWN and h not in keys and "." not in h
             and h not in ("run_id", "plan", "bed_id", "regolith_version", "git_revision")
             and any(not math.isnan(_num(r[col[h]])) for r in rows)]
    paper = {}
    for p, rid in first_run.items():
        paper[p] = paper_point(plan, read_scene(os.path.join(d, "scenes", rid + ".ini")))
    with_paper = any(x for x in paper.values())
    hdr = [k for k in shown] + ["runs", "rise cycle (mean ± se)", "surfaced", "rise time [s]",
                                "final z_l [cm] (mean ± se)"]
    if with_paper:
        hdr.append("M14")
    page.w("| " + " | ".join(hdr) + " |")
    page.w("|" + "---|" * len(hdr))
    for n_point, (vals, rs) in enumerate(pts.items()):
        surf = [r for r in rs if v(r, "surfaced") == 1]
        read = [r for r in rs if not math.isnan(v(r, "cycles_run"))]
        cens = [v(r, "rise_cycle") if v(r, "surfaced") == 1 else v(r, "cycles_run")
                for r in read]
        m, se, _ = mean_se(cens)
        if not read:
            rise = "no run file"
        elif not surf:
            rise = "not surfaced (≥ %.4g)" % m
        else:
            rise = ("≥ " if len(surf) < len(read) else "") + fmt(m, se)
        t, tse, _ = mean_se([v(r, "rise_time_s") for r in surf])
        z, zse, _ = mean_se([v(r, "final_intruder_z_cm") for r in read])
        cells = [short(r0) for k, r0 in zip([k for k in keys if k in col], vals) if k in shown]
        cells += ["%d" % len(rs), rise, "%d/%d" % (len(surf), len(read)), fmt(t, tse),
                  fmt(z, zse)]
        if with_paper:
            pid = man["runs"][[r["id"] for r in man["runs"]].index(rs[0][col["run_id"]])]["point"]
            cells.append(paper.get(pid) or "")
        page.w("| " + " | ".join(cells) + " |")
    page.w()
    sc = read_scene(os.path.join(d, "scenes", man["runs"][0]["id"] + ".ini"))
    persist = sc.get("stop.persist", "1")
    page.w("Rise cycle: the first time M14's test z_l > 2 z̄_s (D5) holds at the test phase "
           "(core's rise detector)%s, mean ± se over the point's runs; a run "
           "that did not surface enters at its cycles run, so a mean marked ≥ is a lower "
           "bound. Final z_l: the intruder height above the floor at the run's last sample. "
           "The runs stop %s." %
           ("; the rise holding for %s test cycles in a row ([stop] persist) is the column "
            "rise_cycle_persist, and the online stop waits for it" % persist
            if persist not in ("", "1") else "",
            "once the intruder has surfaced or after %s cycles" % sc.get("stop.cycles", "?")
            if sc.get("stop.on_surface") == "true" else
            "after %s cycles" % sc.get("stop.cycles", "?")))
    if extra:
        page.w()
        page.w("Other measures (columns of summary.csv, mean ± se over the runs):")
        page.w()
        page.w("| " + " | ".join(shown + extra) + " |")
        page.w("|" + "---|" * (len(shown) + len(extra)))
        for vals, rs in pts.items():
            cells = [short(r0) for k, r0 in zip([k for k in keys if k in col], vals)
                     if k in shown]
            for h in extra:
                m, se, _ = mean_se([v(r, h) for r in rs])
                cells.append(fmt(m, se))
            page.w("| " + " | ".join(cells) + " |")
    ids = PAPER_ROWS.get(plan, [])
    rows_ref = [ref[i] for i in ids if i in ref]
    if rows_ref:
        page.w()
        page.w("M14's set-up and numbers (`../shared/reference/data/paper_setup.csv`):")
        page.w()
        page.w("| id | quantity | M14 | units | where | notes |")
        page.w("|---|---|---|---|---|---|")
        for rr in rows_ref:
            page.w("| %s | %s | %s | %s | %s | %s |" % tuple(
                (rr.get(k) or "").replace("|", "/") for k in
                ("id", "quantity", "value", "units", "where_in_paper", "status_notes")))
    page.w()
    page.hand("discussion-" + plan, "the lead's discussion of %s: where we agree with M14, where "
              "not and why" % plan)
    page.w()
    means = []
    for rs in pts.values():
        read = [r for r in rs if not math.isnan(v(r, "cycles_run"))]
        if any(v(r, "surfaced") == 1 for r in read):
            means.append(mean_se([v(r, "rise_cycle") if v(r, "surfaced") == 1
                                  else v(r, "cycles_run") for r in read]))
    headline = "%d/%d surfaced" % (n_surf, n_read)
    if len(pts) == 1 and means:
        headline += "; rise cycle %s" % fmt(means[0][0], means[0][1])
    elif means:
        headline += "; point means %.3g to %.3g cycles" % (min(m[0] for m in means),
                                                          max(m[0] for m in means))
    return [plan, "%d" % n_runs, headline, (("%d s" % wt[0]) if wt and wt[1] else "—"),
            "%.0f s" % run_time]


def plan_scene_keys(args, plan):
    """(persist, {shaking.KEY: value}) of a plan: its [plan] persist and its scene's [shaking]."""
    rel = os.path.join("data", "plans", "m14", *(["reduced"] if args.form == "reduced" else []),
                       plan + ".ini")
    persist, scene = None, None
    try:
        with open(os.path.join(args.source, rel)) as f:
            for line in f:
                m = re.match(r"\s*(persist|scene)\s*=\s*(\S+)", line)
                if m and m.group(1) == "persist":
                    persist = m.group(2)
                elif m:
                    scene = m.group(2)
    except OSError:
        pass
    keys = read_scene(os.path.join(args.source, "data", "scenes", (scene or "default") + ".ini"))
    return persist, {k: v for k, v in keys.items() if k.startswith("shaking.")}


def fig9_section(page, out, args, ref):
    """M14 Fig. 9 over every bed with a table: `regolith scaling critical-speed --from ...`."""
    cmd = [args.regolith, "scaling", "critical-speed"]
    shown = []
    for plan, bed, where in FIG9_SOURCES:
        table = os.path.join(out, plan, "summary.csv")
        if not os.path.isfile(table):
            continue
        head, _ = read_csv(table)
        _, shaking = plan_scene_keys(args, plan)
        part = ["--from", os.path.join(out, plan), "--bed", bed]
        for w in where:
            part += ["--where", w]
        for k in ("shaking.amplitude_ratio", "shaking.omega_ratio"):
            if k not in head and k in shaking:
                part += ["--set", "%s=%s" % (k, shaking[k])]
        cmd += part
        shown.append((plan, bed, part))
    page.w("## fig09-critical-speed")
    page.w()
    page.w("M14 Fig. 9 across the beds: the rise speed of every run against ṽ_osc = Ã ω̃ (runs "
           "that did not surface as upper limits), the Γ̃ = 1 line and ṽ_c per series from a "
           "censored fit of every run, refitted from the tables above (nothing is run).")
    page.w()
    if not shown:
        page.w("- **Status:** no fig08, fig04 or fig09 table collected yet")
        page.w()
        page.hand("discussion-fig09-critical-speed", "the lead's discussion of Fig. 9")
        page.w()
        return
    d = os.path.join(out, "fig09-critical-speed")
    os.makedirs(d, exist_ok=True)
    png = os.path.join(out, "fig09-critical-speed.png")
    pts, fits = os.path.join(d, "points.csv"), os.path.join(d, "fits.csv")
    cmd += ["-o", png, "--points", pts, "--fits", fits]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def rel(x):
        return x.replace(out, "data/results/m14") if x.startswith(out) else x
    page.w("- **Tables read:** %s" % ", ".join("[`%s`](%s/summary.csv) as bed %s%s" % (
        plan, plan, bed, " (%s)" % " ".join(part[4:]) if len(part) > 4 else "")
        for plan, bed, part in shown))
    page.w("- **Command:** `regolith %s`" % " ".join(rel(a) for a in cmd[1:]))
    if r.returncode:
        sys.stderr.write("m14-page: fig09-critical-speed: %s" % r.stderr)
        args.failed += 1
        page.w("- **Figure:** the command failed: %s" % r.stderr.strip())
        page.w()
        page.hand("discussion-fig09-critical-speed", "the lead's discussion of Fig. 9")
        page.w()
        return
    page.w("- **Tables:** [`fig09-critical-speed/points.csv`](fig09-critical-speed/points.csv) "
           "(one row per bed and (Ã, ω̃)), [`fig09-critical-speed/fits.csv`]"
           "(fig09-critical-speed/fits.csv) (ṽ_c per series)")
    page.w()
    page.w("![fig09-critical-speed](fig09-critical-speed.png)")
    page.w()
    page.w("Every run enters (`scaling/censored.c`). A surfaced run's speed is its bed depth D "
           "(`bed_depth_cm`, 2 z̄_s of the poured bed, M14 D6) over its rise time; a run that did "
           "not surface says its speed is below D/t_end. Per series (a bed at a fixed Ã over "
           "several ω̃, or at a fixed ω̃ over several Ã), ṽ_c is the maximum-likelihood fit of "
           "v = b (ṽ_osc − ṽ_c) with a fitted scatter σ (Tobit: the normal density of a surfaced "
           "run's speed, P(v < D/t_end) for the others); its error is the larger of the ML se "
           "and a bootstrap over whole seeds (3 or more seeds). Beside it, the zero crossing of "
           "the least-squares line of every run's convection speed. A fit needs 3 surfaced runs "
           "at 2 or more ṽ_osc. Dotted: Γ̃ = 1, i.e. ṽ_osc = 1/ω̃ at each ω̃ shown; dashed: "
           "M14's ṽ_c ≈ 1.")
    page.w()
    ph, prow = read_csv(pts)
    pc = {h: k for k, h in enumerate(ph)}
    page.w("| bed | Ã | ω̃ | ṽ_osc | Γ̃ | Γ' (Godoy) | ζ' (Godoy) | runs | surfaced | "
           "speed [cm/s] | bound [cm/s] |")
    page.w("|---|---|---|---|---|---|---|---|---|---|---|")
    for row in prow:
        sp, bound = _num(row[pc["speed_cm_s"]]), _num(row[pc["bound_cm_s"]])
        page.w("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            row[pc["bed"]], short(row[pc["amplitude_ratio"]]), short(row[pc["omega_ratio"]]),
            short(row[pc["v_osc"]]), short(row[pc["gamma"]]), short(row[pc["gamma_godoy"]]),
            short(row[pc["zeta_godoy"]]), row[pc["runs"]], row[pc["surfaced"]],
            "—" if math.isnan(sp) else "%.3g" % sp,
            "—" if math.isnan(bound) else "< %.3g" % bound))
    page.w()
    fh, frow = read_csv(fits)
    fc = {h: k for k, h in enumerate(fh)}
    if not frow:
        page.w("No series: no bed has runs at 2 or more ω̃ of one Ã, or 2 or more Ã of one ω̃, "
               "so no ṽ_c.")
    else:
        page.w("| bed | series | runs / censored / seeds | ṽ_c (censored fit) | error | "
               "ṽ_c (convection) | |")
        page.w("|---|---|---|---|---|---|---|")
    for row in frow:
        v, conv = _num(row[fc["v_c"]]), _num(row[fc["conv_v_c"]])
        key = {"amplitude_ratio": "Ã", "omega_ratio": "ω̃"}.get(row[fc["series_key"]], "?")
        note = "; ".join(x for x in (row[fc["why"]], row[fc["conv_why"]]) if x)
        page.w("| %s | %s = %s | %s / %s / %s | %s | %s | %s | %s |" % (
            row[fc["bed"]], key, short(row[fc["series_value"]]), row[fc["runs"]],
            row[fc["censored"]], row[fc["seeds"]],
            "none" if math.isnan(v) else "%.3g ± %.2g" % (v, _num(row[fc["v_c_err"]])),
            row[fc["err_method"]] or "—",
            "none" if math.isnan(conv) else "%.3g ± %.2g" % (conv, _num(row[fc["conv_err"]])),
            note.replace("|", "/")))
    rows_ref = [ref[i] for i in FIG9_ROWS if i in ref]
    if rows_ref:
        page.w()
        page.w("M14's set-up and numbers (`../shared/reference/data/paper_setup.csv`):")
        page.w()
        page.w("| id | quantity | M14 | units | where | notes |")
        page.w("|---|---|---|---|---|---|")
        for rr in rows_ref:
            page.w("| %s | %s | %s | %s | %s | %s |" % tuple(
                (rr.get(k) or "").replace("|", "/") for k in
                ("id", "quantity", "value", "units", "where_in_paper", "status_notes")))
    page.w()
    page.hand("discussion-fig09-critical-speed", "the lead's discussion of Fig. 9")
    page.w()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("campaign", help="the campaign folder (one sweep folder per plan)")
    ap.add_argument("plans", nargs="*", help="only these plans (folder names), in this order")
    ap.add_argument("--out", default=os.path.join(ROOT, "data", "results", "m14"))
    ap.add_argument("--regolith", default=os.path.join(ROOT, "build", "pipelines", "regolith"))
    ap.add_argument("--log", action="append", default=None,
                    help="the campaign driver's log (default CAMPAIGN/driver.log and "
                    "CAMPAIGN/../driver.log)")
    ap.add_argument("--reference", default=os.path.join(ROOT, "..", "shared", "reference",
                                                        "data", "paper_setup.csv"))
    ap.add_argument("--source", default=ROOT, help="the source tree (plan files)")
    ap.add_argument("--form", choices=("reduced", "full"), default="reduced",
                    help="which plans of data/plans/m14/ the page lists (default reduced)")
    args = ap.parse_args()
    args.failed = 0
    camp = os.path.abspath(args.campaign)
    if not os.path.isdir(camp):
        ap.error("%s is not a folder" % args.campaign)
    if not os.access(args.regolith, os.X_OK):
        ap.error("%s is not an executable (build first, or --regolith EXE)" % args.regolith)
    out = os.path.abspath(args.out)
    if out == camp or out.startswith(camp + os.sep):
        ap.error("--out %s is inside the campaign folder, which is only read" % args.out)
    # every plan of the form (those not started too), and any other sweep folder of the campaign
    pdir = os.path.join(args.source, "data", "plans", "m14",
                        *(["reduced"] if args.form == "reduced" else []))
    fdir = os.path.join(args.source, "data", "plans", "m14")
    known = sorted({f[:-4] for d in (pdir, fdir) if os.path.isdir(d)
                    for f in os.listdir(d) if f.endswith(".ini")})
    plans = args.plans or sorted(set(known) | {p for p in os.listdir(camp)
                                               if os.path.isfile(os.path.join(camp, p,
                                                                              "sweep.tsv"))})
    for p in args.plans:
        if p not in known and not os.path.isfile(os.path.join(camp, p, "sweep.tsv")):
            ap.error("%s: neither a plan of %s nor a sweep folder of %s" % (p, pdir,
                                                                           args.campaign))
    os.makedirs(out, exist_ok=True)
    logs = args.log or [os.path.join(camp, "driver.log"),
                        os.path.join(os.path.dirname(camp), "driver.log")]
    times = wall_times(logs)
    ref = read_reference(args.reference)
    readme = os.path.join(out, "README.md")
    page = Page(hand_blocks(readme))
    body = Page(page.old)
    overview = []
    last9 = max([i for i, p in enumerate(plans) if p.startswith(("fig08-", "fig09-"))],
                default=-1)
    for i, p in enumerate(plans):
        overview.append(experiment(body, p, os.path.join(camp, p), out, args, times, ref))
        if i == last9:
            fig9_section(body, out, args, ref)
    page.used |= body.used
    page.w("# M14 reproduced: the reduced campaign")
    page.w()
    page.w("<!-- Generated by pipelines/scripts/m14-page.py from the campaign folder; only the "
           "text between 'hand: NAME begin/end' markers is kept when it is run again. -->")
    page.w()
    page.hand("intro", "the lead's introduction: what was run, on what machine, what is reduced")
    page.w()
    page.w("| experiment | runs | surfaced | wall time (driver) | sum of run times |")
    page.w("|---|---|---|---|---|")
    for row in overview:
        page.w("| [%s](#%s) | %s |" % (row[0], row[0], " | ".join(row[1:])))
    page.w()
    page.w("Made with `python3 pipelines/scripts/m14-page.py CAMPAIGN` (CAMPAIGN: the folder of "
           "`pipelines/scripts/m14-campaign.sh reduced CAMPAIGN`); the figures are "
           "`regolith sweep plot` (PLplot). M14's numbers and set-ups are quoted from "
           "`../shared/reference/data/paper_setup.csv` by id.")
    page.w()
    page.out.write(body.out.getvalue())
    page.hand("closing", "the lead's closing note: each experiment's headline number and wall "
              "time")
    orphans = [k for k in page.old if k not in page.used]
    if orphans:
        page.w()
        page.w("## Hand-written text without a place")
        page.w()
        for k in orphans:
            page.w("<!-- hand: %s begin -->" % k)
            page.out.write(page.old[k])
            page.w("<!-- hand: %s end -->" % k)
    tmp = readme + ".tmp"
    with open(tmp, "w") as f:
        f.write(page.out.getvalue())
    os.replace(tmp, readme)
    print("m14-page: %s: %d experiments (%d collected)" %
          (readme, len(plans), sum(1 for r in overview
                                   if r[3] not in ("not collected", "not started",
                                                   "full plan only"))))
    return 1 if args.failed else 0


if __name__ == "__main__":
    sys.exit(main())
