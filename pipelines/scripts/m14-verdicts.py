#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""M14's statements, one line each, against the science-grade campaign (issue 22 item 8).

Reads the committed per-run rows of the campaign (data/results/m14/campaign/PLAN/summary.csv,
one folder per plan of data/plans/m14/campaign/, as `regolith sweep collect` writes them; the
critical-speed fits in data/results/m14/campaign/fig09-critical-speed/fits.csv when present) and
M14's numbers (../shared/reference/data/paper_setup.csv), and writes a Markdown page: for every
statement of paper_setup.csv (by id) M14's value, ours with the number of seeds, and a verdict:

  agree         M14's value is inside our interval (the rule is printed on the line)
  disagree      it is outside, with the numbers
  not decided   too few seeds or runs so far, or no run measures it yet: the line says what
                would decide it
  set-up        a set-up value or a definition we use as given (where: the scene or the code)
  not ours      a statement about other work (the comparison table) or about seismic/ numbers
                that the campaign does not measure (`regolith report` does)

Rules (fixed before the runs; never tuned to agree):
  - a mean is compared with M14's mean by a two-sample z-test at 2 sigma, our se from the
    seed-to-seed scatter, M14's from its sigma over its realisations (R1, R2: 10);
  - a standard deviation by the chi-square 95 % interval of ours (n - 1 degrees of freedom);
  - "~X" values (bed heights, times) agree when X lies within our mean +- 2 sd of the seeds, or
    within 10 % of our mean when the seeds agree better than that;
  - a yes/no statement (BNE or not) agrees when every one of our runs says the same, and is not
    decided while any set-up has fewer than 3 seeds.
Every number is M14's first crossing (z_l > 2 median z_s at the test phase) unless said.

The cost-against-error experiment (issue 22 item 7) gets its own table: per set-up the cost
(particle-steps, CPU seconds), the rise-cycle distribution's mean shift and two-sample KS p-value
against the reference (scipy.stats.ks_2samp when python3-scipy is installed), the convection and
mixing shifts, the largest overlap, and the verdict by the plan's stated tolerance.

usage: m14-verdicts.py [--results DIR] [--reference CSV] [--plans DIR] [-o PAGE.md]
exit codes: 0 ok, 2 usage error or unreadable input
"""
import argparse
import csv
import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

K0, DT0 = 2261946710.584651, 1.8512012242326526e-06


def die(msg):
    sys.stderr.write(f"m14-verdicts.py: {msg}\n")
    sys.exit(2)


def num(v):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return math.nan
    return x


def read_rows(path):
    """The rows of one summary.csv as dicts ({} when the file is absent)."""
    if not os.path.exists(path):
        return []
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except (OSError, csv.Error, UnicodeDecodeError) as e:
        die(f"{path}: {e}")


def stats(xs):
    """(n, mean, sd, se) of the finite values of xs."""
    xs = [x for x in xs if math.isfinite(x)]
    n = len(xs)
    if n == 0:
        return 0, math.nan, math.nan, math.nan
    m = sum(xs) / n
    if n == 1:
        return 1, m, math.nan, math.nan
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (n - 1))
    return n, m, sd, sd / math.sqrt(n)


def g(v, d=3):
    return "—" if not math.isfinite(v) else f"{v:.{d}g}"


def pm(m, e, d=3):
    if not math.isfinite(m):
        return "—"
    return f"{m:.{d}g}" if not math.isfinite(e) else f"{m:.{d}g} ± {e:.2g}"


def surfaced(r):
    return num(r.get("surfaced")) == 1


def key(r, name):
    return num(r.get(name))


class Campaign:
    def __init__(self, results):
        self.results = results
        self.plans = {}
        if os.path.isdir(results):
            for name in sorted(os.listdir(results)):
                rows = read_rows(os.path.join(results, name, "summary.csv"))
                if rows:
                    self.plans[name] = rows

    def rows(self, plan):
        return self.plans.get(plan, [])

    def default_runs(self):
        """One row per seed of the default set-up (M14 sec. 2.2: eps 0.5, mu_s 0.7, mu_r 0.1,
        A~ 1, omega~ 3, k0, dt0, 150 cycles): the cost plan's reference arm, then Fig. 4 at
        eps = 0.5 and Fig. 9 at omega~ = 3, one row per (bed, seed): the same seed in two plans
        shakes the same bed with the same scene, so it is one sample, not two."""
        out, seen = [], set()

        def take(rows, pick):
            for r in rows:
                if not pick(r):
                    continue
                if r.get("seed") in seen:
                    continue
                seen.add(r.get("seed"))
                out.append(r)

        ref = lambda r: key(r, "numerics.k_n") == K0 and key(r, "numerics.dt") == DT0
        take(self.rows("cost-vs-error-paired"), ref)
        take(self.rows("cost-vs-error-repoured"), ref)
        take(self.rows("fig04-restitution"), lambda r: key(r, "material.eps_n") == 0.5)
        take(self.rows("fig09-default-a1"), lambda r: key(r, "shaking.omega_ratio") == 3)
        return out


def z_agree(m, se, m_ref, se_ref):
    if not (math.isfinite(m) and math.isfinite(se)):
        return None
    z = (m - m_ref) / math.sqrt(se * se + se_ref * se_ref)
    return abs(z) <= 2, z


def chi2_interval(sd, n):
    try:
        from scipy.stats import chi2
    except ImportError:
        return None
    lo = sd * math.sqrt((n - 1) / chi2.ppf(0.975, n - 1))
    hi = sd * math.sqrt((n - 1) / chi2.ppf(0.025, n - 1))
    return lo, hi


def approx_agree(x_ref, xs):
    n, m, sd, _ = stats(xs)
    if n == 0:
        return None, n, m, sd
    tol = max(2 * sd if math.isfinite(sd) else 0, 0.1 * abs(m))
    return abs(x_ref - m) <= tol, n, m, sd


def v_rise(c):
    """R1, R2: the default set-up's rise cycle over its seeds."""
    runs = c.default_runs()
    rc = [key(r, "rise_cycle") for r in runs if surfaced(r)]
    n_all = len(runs)
    n, m, sd, se = stats(rc)
    return runs, n_all, n, m, sd, se


def statement(c, sid, row):
    """(ours, verdict, note) for one paper_setup.csv row."""
    q = row["quantity"]
    if sid in ("R1", "R2"):
        runs, n_all, n, m, sd, se = v_rise(c)
        if n_all < 5:
            return (f"{n_all} seed(s) so far", "not decided",
                    "≥ 5 seeds of the default set-up (cost-vs-error-paired's reference arm, "
                    "fig04 at ε = 0.5, fig09-default at ω̃ = 3)")
        unsurf = n_all - n
        ours = f"{pm(m, se)} cycles (sd {g(sd)}; {n} of {n_all} seeds surfaced"
        ours += f", {unsurf} not within 150 cycles)" if unsurf else ")"
        if unsurf:
            return ours, "not decided", ("a seed that did not surface makes the mean a lower "
                                         "bound: run those seeds longer")
        if sid == "R1":
            a = z_agree(m, se, 92.0, 6.7 / math.sqrt(10))
            return ours, "agree" if a[0] else "disagree", f"z = {a[1]:.2f} (|z| ≤ 2 agrees)"
        ci = chi2_interval(sd, n)
        if ci is None:
            return ours, "not decided", "the chi-square interval needs python3-scipy"
        ok = ci[0] <= 6.7 <= ci[1]
        return ours, "agree" if ok else "disagree", f"our sd's 95 % interval {g(ci[0])}–{g(ci[1])}"
    beds = {"S11": ("fig09-default-a1", 22.0), "S12": ("fig09-shallow-a1", 13.0),
            "S13": ("fig09-deep-a1", 47.0), "S14": ("fig09-wide-a1", 13.0)}
    if sid in beds:
        plan, ref = beds[sid]
        per_seed = {}
        for r in c.rows(plan) or (c.default_runs() if sid == "S11" else []):
            per_seed.setdefault(r.get("seed"), key(r, "bed_depth_cm"))
        ok, n, m, sd = approx_agree(ref, list(per_seed.values()))
        if n == 0:
            return "no run yet", "not decided", f"the {plan} runs"
        ours = f"{pm(m, sd)} cm (2 × median small height at the first test, mean ± sd of {n} bed(s))"
        return ours, "agree" if ok else "disagree", "M14's value within our mean ± max(2 sd, 10 %)"
    if sid == "O7":
        fits = read_rows(os.path.join(c.results, "fig09-critical-speed", "fits.csv"))
        if not fits:
            return "no fit yet", "not decided", ("the four fig09-*-a1 plans and `regolith scaling "
                                                 "critical-speed --from` their tables")
        parts, verdicts = [], []
        for f in fits:
            name = f.get("bed") or f.get("series") or "?"
            if f.get("series_key"):  # critical-speed --from's per-series censored fits
                name += " %s = %s" % ({"amplitude_ratio": "Ã", "omega_ratio": "ω̃"}.get(
                    f["series_key"], f["series_key"]), f.get("series_value"))
            v = num(f.get("v_c") or f.get("vc") or f.get("v_c_censored"))
            e = num(f.get("v_c_err") or f.get("v_c_se") or f.get("vc_se") or
                    f.get("v_c_censored_se"))
            n = f.get("seeds", "?")
            parts.append(f"{name}: {pm(v, e)} ({n} seeds, {f.get('runs', '?')} runs, "
                         f"{f.get('censored', '?')} censored)")
            if math.isfinite(v) and math.isfinite(e) and num(f.get("seeds")) >= 3:
                verdicts.append(abs(v - 1.0) <= 2 * e)  # a fit of < 3 seeds decides nothing
        if verdicts and not all(verdicts):
            verdict = "disagree"  # one bed's ṽ_c far from 1 is enough
        elif len(verdicts) >= 4 and len(verdicts) == len(fits):  # the four beds of Fig. 9
            verdict = "agree"
        else:
            verdict = "not decided"
        return ("; ".join(parts), verdict,
                "ṽ_c ~ 1 agrees when 1 lies within 2 errors (censored ML, seed bootstrap) of the fit "
                "of every bed's series, each of ≥ 3 seeds (the four beds of Fig. 9); one bed outside "
                "it disagrees")
    if sid == "L2":
        sets = {"fig12-gravity-w1-a0p5": False, "fig12-gravity-w1-a1": False,
                "fig12-gravity-w3-a1": True, "fig12-gravity-w3-a3": True}
        parts, undecided, bad = [], False, False
        for plan, bne in sets.items():
            rows = c.rows(plan)
            if len(rows) < 18:
                undecided = True
            k = sum(surfaced(r) for r in rows)
            parts.append(f"{plan[13:]}: {k}/{len(rows)} surfaced")
            if rows and ((bne and k < len(rows)) or (not bne and k > 0)):
                bad = True
        verdict = "not decided" if undecided else ("disagree" if bad else "agree")
        return "; ".join(parts), verdict, "every body, 3 seeds each, must say the same"
    if sid == "J1":
        rows = c.rows("sec35-jolt-vertical")
        t = [key(r, "rise_time_s") for r in rows if surfaced(r)]
        if len(rows) < 3:
            return f"{len(rows)} seed(s) so far", "not decided", "3 seeds of sec35-jolt-vertical"
        if len(t) < len(rows):
            return (f"{len(t)} of {len(rows)} surfaced", "disagree" if not t else "not decided",
                    "M14: every run surfaces in ~20 s")
        ok, n, m, sd = approx_agree(20.0, t)
        return f"{pm(m, sd)} s over {n} seeds", "agree" if ok else "disagree", "~20 s within mean ± 2 sd"
    if sid == "J2":
        rows = c.rows("sec35-jolt-random")
        if not rows:
            return "no run yet", "not decided", "the 180 s random-jolt run"
        fr = [key(r, "final_intruder_z_cm") / key(r, "bed_depth_cm") for r in rows]
        t = [key(r, "t_end_s") for r in rows]
        return (f"final z_l / depth {g(stats(fr)[1])} after {g(stats(t)[1])} s ({len(rows)} seed)",
                "not decided" if len(rows) < 3 else "see the plan",
                "M14: ~1/4 of the depth after ~180 s; one seed cannot give its scatter")
    if sid in ("T9",):
        rows = c.rows("fig10-tancredi")
        if not rows:
            return "no run yet", "not decided", "the fig10-tancredi runs"
        by = {}
        for r in rows:
            by.setdefault(key(r, "shaking.amplitude") * 10.0 / 100.0, []).append(surfaced(r))
        s = ", ".join(f"{v:g} m/s: {sum(b)}/{len(b)}" for v, b in sorted(by.items()))
        return f"surfaced per v_f: {s}", "see the plan", "Tancredi: v_thre = 2.9 m/s at 1 g"
    if sid[0] in "SDT" or sid in ("F9", "O1", "F1", "L1"):
        return "used as given", "set-up", "the scenes and plans quote it"
    if sid[0] in "AC" or sid in ("O6", "O11", "F8", "R6", "J4"):
        return "—", "not ours", "not measured by the campaign"
    return "—", "not decided", "no experiment of the campaign measures it yet"


def cost_table(c, out):
    rows = c.rows("cost-vs-error-paired")
    if not rows:
        out.append("No run of `cost-vs-error-paired` yet.\n")
        return
    setups = {}
    for r in rows:
        setups.setdefault((key(r, "numerics.k_n"), key(r, "numerics.dt")), []).append(r)
    ref = setups.get((K0, DT0), [])
    ref_rc = [key(r, "rise_cycle") for r in ref if surfaced(r)]
    try:
        from scipy.stats import ks_2samp
    except ImportError:
        ks_2samp = None
    out.append("| k_n [g s⁻²] | dt [s] | seeds | surfaced | rise cycle | shift | KS p | "
               "convection [cm/cycle] | mixing | particle-steps | CPU s (sum) | verdict |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
    _, mref, _, _ = stats(ref_rc)
    _, cref, _, _ = stats([key(r, "convection_cm_cycle") for r in ref])
    for (kn, dt), rs in sorted(setups.items(), key=lambda kv: -kv[0][0]):
        rc = [key(r, "rise_cycle") for r in rs if surfaced(r)]
        n, m, sd, se = stats(rc)
        conv = stats([key(r, "convection_cm_cycle") for r in rs])[1]
        mix = stats([key(r, "mixing_final") for r in rs])[1]
        steps = sum(key(r, "cycles_run") * (2 * math.pi / 93.91486) / dt for r in rs) * 1801
        cpu = sum(key(r, "run_time_s") for r in rs)
        p = ks_2samp(rc, ref_rc).pvalue if ks_2samp and len(rc) > 1 and len(ref_rc) > 1 else math.nan
        if (kn, dt) == (K0, DT0):
            verdict = "reference"
        elif len(rs) < 10 or len(ref) < 10:
            verdict = "not decided (< 10 seeds)"
        else:
            ok = (math.isfinite(p) and p >= 0.05 and abs(m - mref) <= 7
                  and abs(conv - cref) <= 0.15 * abs(cref))
            verdict = "agrees" if ok else "differs"
        out.append(f"| {kn:.4g} | {dt:.4g} | {len(rs)} | {n}/{len(rs)} | {pm(m, se)} | "
                   f"{g(m - mref)} | {g(p, 2)} | {g(conv)} | {g(mix)} | {steps:.3g} | {g(cpu, 4)} | "
                   f"{verdict} |")
    out.append("")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--results", default=os.path.join(ROOT, "data", "results", "m14", "campaign"))
    ap.add_argument("--reference", default=os.path.join(ROOT, "..", "shared", "reference", "data",
                                                        "paper_setup.csv"))
    ap.add_argument("-o", "--output", help="the page to write (default: stdout)")
    a = ap.parse_args()
    ref = read_rows(a.reference)
    if not ref:
        die(f"{a.reference}: no statements (is ../shared/reference beside the clone?)")
    c = Campaign(a.results)
    out = ["# M14's statements against the science-grade campaign", "",
           "<!-- Generated by pipelines/scripts/m14-verdicts.py from the committed rows; do not "
           "edit by hand. -->", "",
           f"Rows read: {sum(len(v) for v in c.plans.values())} runs in {len(c.plans)} plan(s) "
           f"({', '.join(f'{k}: {len(v)}' for k, v in c.plans.items()) or 'none yet'}). "
           "Criterion: M14's first crossing, z_l > 2 median z_s at the test phase (the bowl: "
           "the local surface), unless a line says otherwise. Rules: this script's header.", "",
           "| id | statement | M14 | ours | verdict | how decided / what would decide it |",
           "|---|---|---|---|---|---|"]
    for row in ref:
        sid = row["id"]
        ours, verdict, note = statement(c, sid, row)
        m14 = row["value"] + (f" {row['units']}" if row.get("units") not in ("", "-", None) else "")
        cell = lambda s: str(s).replace("|", "\\|")
        out.append(f"| {sid} | {cell(row['quantity'])} | {cell(m14)} | {cell(ours)} | "
                   f"**{verdict}** | {cell(note)} |")
    out += ["", "## Run time against error (issue 22 item 7)", "",
            "Ten paired seeds on shared beds (`cost-vs-error-paired`); the tolerance, fixed in the "
            "plan before running: KS p ≥ 0.05, mean first crossing within 7 cycles, convection "
            "within 15 % of the reference.", ""]
    cost_table(c, out)
    text = "\n".join(out) + "\n"
    if a.output:
        with open(a.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
