/* SPDX-License-Identifier: MIT
 * `regolith scaling` outputs for people: the PNG plots (the scaling library's PLplot helpers),
 * summary.json (cJSON, CGS with the unit in each key), summary.html (one offline page in the
 * style of `regolith report`) and the results printed on stdout. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "report.h"
#include "scaling_pipeline.h"

static int first_run(const struct sp_plan *p, int group, int seed_index)
{
    for (size_t k = 0; k < p->n_jobs; k++)
        if (p->jobs[k].kind == SP_RUN && p->jobs[k].group == group &&
            p->jobs[k].seed_index == seed_index)
            return (int)k;
    return -1;
}

/* ------------------------------------------------------------------------ plots ----- */

static int plot_heights(const struct sp_plan *p, const struct sp_analysis *an, int fixed,
                        const char *name, struct dem_error *err)
{
    struct scaling_plot_curve c[12];
    size_t n = 0;
    for (size_t g = 0; g < p->n_groups && n < 12; g++) {
        int member = p->mode == SP_CRITICAL ||
                     (fixed ? p->groups[g].variant == SP_FIXED_K || g == 0
                            : p->groups[g].variant == SP_SCALED);
        int k = member ? first_run(p, (int)g, 0) : -1;
        if (k < 0 || !an->runs[k].have || an->runs[k].n < 2)
            continue;
        /* once a cycle when there are enough cycles, else every sample (the bed breathes) */
        const struct sp_run_result *r = &an->runs[k];
        int strobe = r->n_strobe >= 10;
        c[n++] = (struct scaling_plot_curve){.label = p->groups[g].label,
                                             .n = strobe ? r->n_strobe : r->n,
                                             .cycle = strobe ? r->s_cycle : r->cycle,
                                             .intruder_z = strobe ? r->s_zl : r->zl,
                                             .median_small_z = strobe ? r->s_zs : r->zs};
    }
    if (n == 0)
        return 0;
    char path[SP_PATH + 64];
    snprintf(path, sizeof path, "%s/%s", p->out_dir, name);
    struct dem_error e = {0};
    if (scaling_plot_heights(path, 0, 0, c, n, &e)) {
        dem_error_copy(err, &e);
        dem_error_prefix(err, "%s: ", path);
        return -1;
    }
    return 0;
}

int sp_write_plots(const struct sp_plan *p, const struct sp_analysis *an, struct dem_error *err)
{
    if (!scaling_plot_available()) {
        dem_error_set(err, DEM_ERR_IO, "this build has no PLplot pngcairo driver");
        return -1;
    }
    if (plot_heights(p, an, 0, SP_PNG_HEIGHTS, err))
        return -1;
    char path[SP_PATH + 64];
    struct dem_error e = {0};
    if (p->mode == SP_GRAVITY) {
        int have_fixed = 0;
        for (size_t g = 0; g < p->n_groups; g++)
            have_fixed |= p->groups[g].variant == SP_FIXED_K;
        if (have_fixed && plot_heights(p, an, 1, SP_PNG_HEIGHTS_FIXED, err))
            return -1;
        for (int v = 0; v < 2; v++) {
            double a[64], y[64], s[64];
            size_t n = 0;
            for (size_t g = 0; g < p->n_groups && n < 64; g++) {
                int member = (int)p->groups[g].variant == v || (v == SP_FIXED_K && g == 0);
                if (member && an->points[g].in_fit) {
                    a[n] = p->groups[g].a_g;
                    y[n] = an->points[g].mean;
                    s[n] = an->points[g].sigma;
                    n++;
                }
            }
            if (n == 0 || (v == SP_FIXED_K && !have_fixed))
                continue;
            snprintf(path, sizeof path, "%s/%s", p->out_dir,
                     v == SP_SCALED ? SP_PNG_GRAVITY : SP_PNG_GRAVITY_FIXED);
            if (scaling_plot_speed_gravity(path, 0, 0, a, y, s, n,
                                           an->fits[v].ok ? &an->fits[v].law : NULL, &e)) {
                dem_error_copy(err, &e);
                dem_error_prefix(err, "%s: ", path);
                return -1;
            }
        }
        return 0;
    }
    double x[2 * SP_MAX_GRID], y[2 * SP_MAX_GRID], s[2 * SP_MAX_GRID];
    size_t n = 0;
    for (size_t g = 0; g < p->n_groups; g++) {
        const struct sp_point *pt = &an->points[g];
        if (pt->in_fit || (pt->n_runs && pt->n_read == pt->n_runs && pt->n_surfaced == 0)) {
            x[n] = p->groups[g].v_osc_t;
            y[n] = pt->in_fit ? pt->mean : 0;
            s[n] = pt->in_fit ? pt->sigma : 0;
            n++;
        }
    }
    if (n == 0)
        return 0;
    snprintf(path, sizeof path, "%s/%s", p->out_dir, SP_PNG_VOSC);
    if (scaling_plot_speed_vosc(path, 0, 0, x, y, s, n,
                                an->fits[0].ok ? &an->fits[0].crossing : NULL, &e)) {
        dem_error_copy(err, &e);
        dem_error_prefix(err, "%s: ", path);
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------------- json ----- */

static cJSON *num(double v)
{
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

static void add(cJSON *o, const char *k, double v)
{
    cJSON_AddItemToObject(o, k, num(v));
}

static cJSON *line_json(const struct scaling_line *l)
{
    cJSON *o = cJSON_CreateObject();
    add(o, "c0", l->c0);
    add(o, "c1", l->c1);
    add(o, "cov00", l->cov00);
    add(o, "cov01", l->cov01);
    add(o, "cov11", l->cov11);
    add(o, "chisq", l->chisq);
    add(o, "dof", (double)l->dof);
    add(o, "chisq_dof", l->chisq_dof);
    add(o, "chisq_q", l->chisq_q);
    add(o, "r2", l->r2);
    return o;
}

int sp_write_json(const struct sp_plan *p, const struct sp_analysis *an, const char *path,
                  struct dem_error *err)
{
    cJSON *root = cJSON_CreateObject();
    cJSON *prog = cJSON_AddObjectToObject(root, "program");
    cJSON_AddStringToObject(prog, "name", p->mode == SP_GRAVITY ? "regolith scaling gravity"
                                                                : "regolith scaling critical-speed");
    cJSON_AddStringToObject(prog, "version", REGOLITH_VERSION);
    cJSON_AddStringToObject(prog, "command", p->command);
    cJSON_AddStringToObject(root, "units", "CGS: cm, s; heights in d_s where the key says _ds");
    cJSON_AddStringToObject(root, "reference", "Matsumura et al. 2014 MNRAS (M14) 3.3, 3.5");
    cJSON_AddStringToObject(root, "bed", p->base_name);
    add(root, "cycles_max", p->cycles);
    add(root, "n_seeds", (double)p->n_seeds);
    add(root, "n_runs", (double)an->n_runs);
    add(root, "n_runs_read", (double)an->n_read);
    cJSON *runs = cJSON_AddArrayToObject(root, "runs");
    for (size_t k = 0; k < p->n_jobs; k++) {
        const struct sp_job *j = &p->jobs[k];
        if (j->kind != SP_RUN)
            continue;
        const struct sp_run_result *r = &an->runs[k];
        const struct sp_group *g = &p->groups[j->group];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "name", j->name);
        cJSON_AddStringToObject(o, "point", g->label);
        cJSON_AddStringToObject(o, "run_file", j->out_path);
        cJSON_AddStringToObject(o, "scene_file", j->scene_path);
        add(o, "seed", (double)j->scene.seed);
        add(o, "a_g_cm_s2", g->a_g);
        add(o, "omega_t", g->omega_t);
        add(o, "amplitude_t", g->amplitude_t);
        cJSON_AddBoolToObject(o, "fixed_k", g->variant == SP_FIXED_K);
        cJSON_AddBoolToObject(o, "read", r->have);
        cJSON_AddBoolToObject(o, "measured", r->rise_ok);
        if (r->rise_ok) {
            cJSON_AddStringToObject(o, "verdict", scaling_verdict_str(r->rise.verdict));
            cJSON_AddStringToObject(o, "verdict_rule", r->rise.verdict_text);
            add(o, "rise_cycle", r->rise.rise_cycle >= 0 ? (double)r->rise.rise_cycle : NAN);
            add(o, "rise_time_s", r->rise.verdict == SCALING_VERDICT_YES ? r->rise.rise_time : NAN);
            add(o, "rise_speed_cm_s",
                r->rise.verdict == SCALING_VERDICT_YES ? r->rise.rise_speed : NAN);
            add(o, "max_ratio", r->rise.max_ratio);
            add(o, "bed_depth_cm", r->bed_depth);
            add(o, "cycles_run", r->cycles);
            add(o, "wall_seconds", r->wall_seconds);
            cJSON_AddStringToObject(o, "stopped_by", r->stopped_by);
        } else {
            cJSON_AddStringToObject(o, "error", r->error);
        }
        cJSON_AddItemToArray(runs, o);
    }
    cJSON *pts = cJSON_AddArrayToObject(root, "points");
    for (size_t g = 0; g < p->n_groups; g++) {
        const struct sp_point *pt = &an->points[g];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "label", p->groups[g].label);
        cJSON_AddStringToObject(o, "variant",
                                p->groups[g].variant == SP_FIXED_K ? "fixed_k" : "scaled");
        add(o, "a_g_cm_s2", p->groups[g].a_g);
        add(o, "v_osc_t", p->groups[g].v_osc_t);
        add(o, "n_runs", (double)pt->n_runs);
        add(o, "n_read", (double)pt->n_read);
        add(o, "n_surfaced", (double)pt->n_surfaced);
        add(o, "rise_speed_mean_cm_s", pt->mean);
        add(o, "rise_speed_se_cm_s", pt->se);
        add(o, "counting_floor_cm_s", pt->floor);
        add(o, "sigma_cm_s", pt->sigma);
        add(o, "rise_cycle_mean", pt->have_ens ? pt->ens.rise_cycle.mean : NAN);
        add(o, "rise_cycle_lower_bound", pt->have_ens ? pt->ens.rise_cycle_lower : NAN);
        cJSON_AddBoolToObject(o, "in_fit", pt->in_fit);
        cJSON_AddStringToObject(o, "note", pt->note);
        cJSON_AddItemToArray(pts, o);
    }
    cJSON *fits = cJSON_AddArrayToObject(root, "fits");
    for (size_t i = 0; i < an->n_fits; i++) {
        const struct sp_fit *f = &an->fits[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "what", f->what);
        cJSON_AddStringToObject(o, "rule", f->rule);
        cJSON_AddBoolToObject(o, "ok", f->ok);
        add(o, "n_points", (double)f->n_points);
        if (!f->ok)
            cJSON_AddStringToObject(o, "error", f->error);
        else if (p->mode == SP_GRAVITY) {
            add(o, "beta", f->law.beta);
            add(o, "beta_se", f->law.beta_se);
            add(o, "beta_se_scaled", f->law.beta_se_scaled);
            add(o, "beta_minus_half_in_se_scaled",
                f->law.beta_se_scaled > 0 ? (f->law.beta - 0.5) / f->law.beta_se_scaled : NAN);
            add(o, "prefactor_cm_s", f->law.prefactor);
            add(o, "prefactor_se_cm_s", f->law.prefactor_se);
            add(o, "a_ref_cm_s2", f->law.a_ref);
            add(o, "rise_law_C", f->rise_law_c);
            add(o, "rise_law_beta", f->law.beta);
            add(o, "rise_law_C_beta_half", f->rise_law_c_half);
            cJSON_AddItemToObject(o, "line", line_json(&f->law.line));
        } else {
            add(o, "v_c", f->crossing.value);
            add(o, "v_c_se", f->crossing.se);
            add(o, "v_c_se_scaled", f->crossing.se_scaled);
            cJSON_AddBoolToObject(o, "weak_slope", f->crossing.weak_slope);
            cJSON_AddItemToObject(o, "line", line_json(&f->crossing.line));
        }
        cJSON_AddItemToArray(fits, o);
    }
    if (p->mode == SP_GRAVITY) {
        cJSON *cmp = cJSON_AddObjectToObject(root, "trajectories");
        add(cmp, "max_deviation_ds", an->n_compares ? an->max_dev_ds : NAN);
        add(cmp, "first_cycle_above_1e-9_ds", an->min_horizon_roundoff);
        add(cmp, "first_cycle_above_0.01_ds", an->min_horizon_visible);
        cJSON_AddStringToObject(cmp, "what",
                                "max |dz_l|, |dz_s| / d_s of every scaled run against the Earth "
                                "run of its seed, at the same cycles; fixed-k runs against the "
                                "scaled run of the same body");
        cJSON *win = cJSON_AddArrayToObject(cmp, "by_window");
        for (int w = 0; w < SP_N_WINDOWS; w++)
            if (isfinite(an->win_max[w])) {
                cJSON *o = cJSON_CreateObject();
                add(o, "first_cycles", sp_windows[w]);
                add(o, "max_deviation_ds", an->win_max[w]);
                cJSON_AddItemToArray(win, o);
            }
        cJSON *arr = cJSON_AddArrayToObject(cmp, "pairs");
        for (size_t i = 0; i < an->n_compares; i++) {
            const struct sp_compare *c = &an->compares[i];
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "a", p->groups[c->group_a].label);
            cJSON_AddStringToObject(o, "b", p->groups[c->group_b].label);
            add(o, "seed_index", c->seed_index);
            add(o, "max_dz_intruder_ds", c->ok ? c->max_intruder_ds : NAN);
            add(o, "rms_dz_intruder_ds", c->ok ? c->rms_intruder_ds : NAN);
            add(o, "max_dz_median_ds", c->ok ? c->max_median_ds : NAN);
            add(o, "cycles_compared", c->ok ? c->c.last_cycle - c->c.first_cycle : NAN);
            add(o, "first_cycle_above_1e-9_ds", c->horizon_roundoff);
            add(o, "first_cycle_above_0.01_ds", c->horizon_visible);
            add(o, "rise_cycle_b_minus_a", c->rise_diff);
            cJSON *wo = cJSON_AddObjectToObject(o, "max_deviation_ds_over_first_cycles");
            for (int w = 0; w < SP_N_WINDOWS; w++)
                if (isfinite(c->win_dev[w])) {
                    char key[16];
                    snprintf(key, sizeof key, "%g", sp_windows[w]);
                    add(wo, key, c->win_dev[w]);
                }
            cJSON_AddItemToArray(arr, o);
        }
        if (an->report_command[0])
            cJSON_AddStringToObject(root, "report_command", an->report_command);
    }
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    FILE *f = text ? fopen(path, "w") : NULL;
    int bad = !f || fputs(text, f) < 0 || fputc('\n', f) == EOF;
    if (f && fclose(f))
        bad = 1;
    free(text);
    if (bad) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write", path);
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------------- html ----- */

static void cell(FILE *f, double v, const char *fmt)
{
    if (isfinite(v))
        fprintf(f, "<td class=n>"), fprintf(f, fmt, v), fputs("</td>", f);
    else
        fputs("<td class=n>&ndash;</td>", f);
}

static void figure(FILE *f, const struct sp_plan *p, const char *name, const char *caption)
{
    char path[SP_PATH + 64];
    snprintf(path, sizeof path, "%s/%s", p->out_dir, name);
    FILE *t = fopen(path, "rb");
    if (!t)
        return;
    fclose(t);
    fprintf(f, "<figure><img src=\"%s\" width=1000 height=750 alt=\"%s\">\n<figcaption>", name,
            name);
    fputs(caption, f);
    fputs("</figcaption></figure>\n", f);
}

static void points_table(FILE *f, const struct sp_plan *p, const struct sp_analysis *an)
{
    fputs("<h2>Points</h2>\n<table id=\"points\"><tr><th>point</th><th>a<sub>g</sub> "
          "[cm/s<sup>2</sup>]</th><th>v&#771;<sub>osc</sub></th><th>runs read / planned</th>"
          "<th>surfaced</th><th>mean rise cycle</th><th>rise speed [cm/s]</th><th>se</th>"
          "<th>counting floor</th><th>&sigma; in the fit</th><th>in the fit</th><th>note</th>"
          "</tr>\n",
          f);
    for (size_t g = 0; g < p->n_groups; g++) {
        const struct sp_point *pt = &an->points[g];
        fputs("<tr><td>", f);
        report_html_escape(f, p->groups[g].label);
        fputs("</td>", f);
        cell(f, p->groups[g].a_g, "%.4g");
        cell(f, p->groups[g].v_osc_t, "%.3g");
        fprintf(f, "<td class=n>%zu / %zu</td><td class=n>%zu</td>", pt->n_read, pt->n_runs,
                pt->n_surfaced);
        cell(f, pt->have_ens && pt->n_surfaced ? pt->ens.rise_cycle.mean : NAN, "%.1f");
        cell(f, pt->mean, "%.4g");
        cell(f, pt->se, "%.2g");
        cell(f, pt->floor, "%.2g");
        cell(f, pt->sigma, "%.2g");
        fprintf(f, "<td>%s</td><td>", pt->in_fit ? "yes" : "no");
        report_html_escape(f, pt->note);
        fputs("</td></tr>\n", f);
    }
    fputs("</table>\n", f);
}

static void runs_table(FILE *f, const struct sp_plan *p, const struct sp_analysis *an)
{
    fputs("<h2>Runs</h2>\n<table id=\"runs\"><tr><th>run</th><th>seed</th><th>verdict</th>"
          "<th>rise cycle</th><th>rise speed [cm/s]</th><th>max z<sub>l</sub>/2z&#772;<sub>s"
          "</sub></th><th>cycles run</th><th>wall time [s]</th><th>run file</th></tr>\n",
          f);
    for (size_t k = 0; k < p->n_jobs; k++) {
        const struct sp_job *j = &p->jobs[k];
        if (j->kind != SP_RUN)
            continue;
        const struct sp_run_result *r = &an->runs[k];
        fputs("<tr><td>", f);
        report_html_escape(f, j->name);
        fprintf(f, "</td><td class=n>%llu</td>", (unsigned long long)j->scene.seed);
        if (!r->rise_ok) {
            fputs("<td colspan=6 class=missing>", f);
            report_html_escape(f, r->error);
            fputs("</td>", f);
        } else {
            fprintf(f, "<td>%s</td>", scaling_verdict_str(r->rise.verdict));
            cell(f, r->rise.rise_cycle >= 0 ? (double)r->rise.rise_cycle : NAN, "%.0f");
            cell(f, r->rise.verdict == SCALING_VERDICT_YES ? r->rise.rise_speed : NAN, "%.4g");
            cell(f, r->rise.max_ratio, "%.3f");
            cell(f, r->cycles, "%.2f");
            cell(f, r->wall_seconds, "%.1f");
        }
        fputs("<td><code>", f);
        report_html_escape(f, j->out_path);
        fputs("</code></td></tr>\n", f);
    }
    fputs("</table>\n", f);
}

static void gravity_body(FILE *f, const struct sp_plan *p, const struct sp_analysis *an)
{
    fputs("<h2>(a) Do the dimensionless trajectories coincide?</h2>\n", f);
    if (an->n_compares)
        fprintf(f, "<p class=\"verdict\" id=\"deviation\">Largest deviation of a scaled run from "
                   "the Earth run of its seed: <b>%.3g d<sub>s</sub></b> (max |&Delta;z<sub>l</sub>|"
                   " and |&Delta;z&#772;<sub>s</sub>| at the same cycle).</p>\n",
                an->max_dev_ds);
    if (an->n_compares)
        fprintf(f, "<p>Every scaled run stays within 10<sup>&minus;9</sup> d<sub>s</sub> of the "
                   "Earth run %s%.3g cycles and within 0.01 d<sub>s</sub> %s%.3g cycles (the "
                   "earliest departure over the runs; &ldquo;all&rdquo; = the whole run).</p>\n",
                isfinite(an->min_horizon_roundoff) ? "for the first " : "for all ",
                isfinite(an->min_horizon_roundoff) ? an->min_horizon_roundoff : p->cycles,
                isfinite(an->min_horizon_visible) ? "for the first " : "for all ",
                isfinite(an->min_horizon_visible) ? an->min_horizon_visible : p->cycles);
    fputs("<table id=\"growth\"><tr><th>over the first &hellip; cycles</th>", f);
    for (int w = 0; w < SP_N_WINDOWS; w++)
        if (isfinite(an->win_max[w]))
            fprintf(f, "<th>%g</th>", sp_windows[w]);
    fputs("</tr>\n<tr><td>largest deviation [d<sub>s</sub>]</td>", f);
    for (int w = 0; w < SP_N_WINDOWS; w++)
        if (isfinite(an->win_max[w]))
            fprintf(f, "<td class=n>%.2g</td>", an->win_max[w]);
    fputs("</tr></table>\n", f);
    fputs("<table id=\"trajectories\"><tr><th>run b</th><th>against a</th><th>seed</th>"
          "<th>max |&Delta;z<sub>l</sub>| [d<sub>s</sub>]</th><th>rms</th><th>max "
          "|&Delta;z&#772;<sub>s</sub>| [d<sub>s</sub>]</th><th>cycles compared</th>"
          "<th>first cycle above 10<sup>&minus;9</sup> d<sub>s</sub> (z<sub>l</sub> or z&#772;<sub>s</sub>)</th><th>first cycle above "
          "0.01 d<sub>s</sub></th><th>rise cycle b &minus; a</th></tr>\n",
          f);
    for (size_t i = 0; i < an->n_compares; i++) {
        const struct sp_compare *c = &an->compares[i];
        fputs("<tr><td>", f);
        report_html_escape(f, p->groups[c->group_b].label);
        fputs("</td><td>", f);
        report_html_escape(f, p->groups[c->group_a].label);
        fprintf(f, "</td><td class=n>%d</td>", c->seed_index + 1);
        cell(f, c->ok ? c->max_intruder_ds : NAN, "%.3g");
        cell(f, c->ok ? c->rms_intruder_ds : NAN, "%.3g");
        cell(f, c->ok ? c->max_median_ds : NAN, "%.3g");
        cell(f, c->ok ? c->c.last_cycle - c->c.first_cycle : NAN, "%.1f");
        cell(f, c->horizon_roundoff, "%.2f");
        cell(f, c->horizon_visible, "%.2f");
        cell(f, c->rise_diff, "%+.0f");
        fputs("</tr>\n", f);
    }
    fputs("</table>\n<p>Each scaled run starts from the Earth bed of its seed rescaled to the "
          "body's units (<code>dem_bed_rescale</code>: velocities &times; r, forces &times; "
          "r<sup>2</sup>, r = (a<sub>g</sub>/a<sub>Earth</sub>)<sup>1/2</sup>) with k<sub>n</sub>,"
          " k<sub>t</sub> &prop; a<sub>g</sub> and dt &prop; a<sub>g</sub><sup>&minus;1/2</sup>. "
          "It is then the Earth run in other units, up to round-off; the bed's granular dynamics "
          "amplify that round-off, so the runs agree to round-off level for the first cycles and "
          "then drift apart like two runs of one bed (see the first-cycle columns). The fixed-"
          "k<sub>n</sub> runs start from the same rescaled bed with Earth's springs.</p>\n",
          f);
    figure(f, p, SP_PNG_HEIGHTS,
           "Intruder height (solid) and twice the median small-particle height (dashed) against "
           "cycle, once per cycle at the surfacing-test phase, for every gravity (first seed). "
           "The curves lie on top of each other where the scaling holds.");
    figure(f, p, SP_PNG_HEIGHTS_FIXED,
           "The same with Earth's k<sub>n</sub> and dt in every gravity (first seed).");
    fputs("<h2>(b) Rise speed against gravity</h2>\n", f);
    int have_fixed = 0;
    for (size_t g = 0; g < p->n_groups; g++)
        have_fixed |= p->groups[g].variant == SP_FIXED_K;
    for (int v = 0; v < 1 + have_fixed; v++) {
        const struct sp_fit *ft = &an->fits[v];
        fputs("<p class=\"verdict\">", f);
        report_html_escape(f, ft->what);
        if (ft->ok)
            fprintf(f, ": <b>&beta; = %.4f &plusmn; %.4f</b> (Birge-scaled %.4f; &chi;<sup>2</sup>"
                       "/dof = %.3g, %zu gravities), %.2g Birge-scaled se from 1/2. Rise speed "
                       "= %.4g a<sub>g</sub><sup>%.4f</sup> cm/s.",
                    ft->law.beta, ft->law.beta_se, ft->law.beta_se_scaled,
                    ft->law.line.chisq_dof, ft->n_points,
                    ft->law.beta_se_scaled > 0 ? fabs(ft->law.beta - 0.5) / ft->law.beta_se_scaled
                                               : NAN,
                    ft->rise_law_c, ft->law.beta);
        else {
            fputs(": not fitted: ", f);
            report_html_escape(f, ft->error);
        }
        fputs("<br><small>", f);
        report_html_escape(f, ft->rule);
        fputs("</small></p>\n", f);
    }
    figure(f, p, SP_PNG_GRAVITY,
           "Rise speed against a<sub>g</sub> (log axes), k<sub>n</sub> scaled, with &plusmn;&sigma;"
           " bars, the fitted law and the lines v &prop; a<sub>g</sub><sup>1/2</sup> (M14) and v "
           "&prop; a<sub>g</sub>.");
    figure(f, p, SP_PNG_GRAVITY_FIXED, "The same with Earth's k<sub>n</sub> and dt.");
    if (an->report_command[0]) {
        fputs("<h2>Feed the measured law into the asteroid report</h2>\n<p><code id=\"report-"
              "command\">",
              f);
        report_html_escape(f, an->report_command);
        fputs("</code></p><p>The first law is the fit; the second keeps &beta; = 1/2 through the "
              "same point. Both give the rise speed of this bed's intruder (d<sub>s</sub> as "
              "in the scene) at (&omega;&#771;, A&#771;) = (3, 1).</p>\n",
              f);
    }
}

static void critical_body(FILE *f, const struct sp_plan *p, const struct sp_analysis *an)
{
    const struct sp_fit *ft = &an->fits[0];
    fputs("<h2>Critical oscillation speed</h2>\n<p class=\"verdict\" id=\"vc\">", f);
    if (ft->ok)
        fprintf(f, "<b>v&#771;<sub>c</sub> = %.3f &plusmn; %.3f</b> (Birge-scaled &plusmn; %.3f; "
                   "&chi;<sup>2</sup>/dof = %.3g, %zu points%s). M14: v&#771;<sub>c</sub> "
                   "&asymp; 1.",
                ft->crossing.value, ft->crossing.se, ft->crossing.se_scaled,
                ft->crossing.line.chisq_dof, ft->n_points,
                ft->crossing.weak_slope ? "; the slope is weak, the error is unreliable" : "");
    else {
        fputs("v&#771;<sub>c</sub> not determined: ", f);
        report_html_escape(f, ft->error);
    }
    fputs("<br><small>", f);
    report_html_escape(f, ft->rule);
    fputs("</small></p>\n", f);
    figure(f, p, SP_PNG_VOSC,
           "Mean rise speed against v&#771;<sub>osc</sub> = A&#771; &omega;&#771; with &plusmn;"
           "&sigma; bars, the fitted line and v&#771;<sub>c</sub> with its &plusmn;1 se band. "
           "Points drawn at zero speed: no run surfaced (not fitted).");
    figure(f, p, SP_PNG_HEIGHTS,
           "Intruder height (solid) and twice the median small-particle height (dashed) against "
           "cycle for each shaking (first seed).");
}

int sp_write_html(const struct sp_plan *p, const struct sp_analysis *an, const char *path,
                  struct dem_error *err)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write", path);
        return -1;
    }
    const char *title = p->mode == SP_GRAVITY ? "The Brazil-nut effect in six gravities"
                                              : "The critical oscillation speed";
    fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>%s"
               "</title>\n<style>%s</style>\n</head>\n<body>\n<h1>%s</h1>\n",
            title, report_html_style, title);
    fprintf(f, "<p class=meta>Summary by <code>regolith</code> %s, following Matsumura et al. "
               "2014 (MNRAS, &ldquo;M14&rdquo;) &sect;%s. Command: <code>",
            REGOLITH_VERSION, p->mode == SP_GRAVITY ? "3.5" : "3.3");
    report_html_escape(f, p->command);
    fprintf(f, "</code>. Bed <code>");
    report_html_escape(f, p->base_name);
    fprintf(f, "</code>, %zu seed%s, at most %g cycles%s. %zu of %zu runs read. All numbers are "
               "also in <a href=\"summary.json\">summary.json</a> and summary.h5.</p>\n",
            p->n_seeds, p->n_seeds == 1 ? "" : "s", p->cycles,
            p->on_surface ? ", each stopping once the intruder surfaced" : "", an->n_read,
            an->n_runs);
    if (p->quick || p->test_size)
        fputs("<div class=set><b>Small bed.</b> This is a quick check on a small bed, not a "
              "reproduction of M14's numbers.</div>\n",
              f);
    if (p->mode == SP_GRAVITY)
        gravity_body(f, p, an);
    else
        critical_body(f, p, an);
    points_table(f, p, an);
    runs_table(f, p, an);
    fputs("<h2>Definitions</h2>\n<ul><li>Surface arrival: z<sub>l</sub> &gt; 2 z&#772;<sub>s"
          "</sub>, tested once per cycle at the scene's test phase (M14 &sect;3.1); rise cycle k, "
          "rise time k 2&pi;/&omega;, rise speed 2 z&#772;<sub>s</sub>(k) / rise time (M14 "
          "&sect;3.3).</li><li>A&#771; = A/d<sub>s</sub>, &omega;&#771; = &omega; / (a<sub>g"
          "</sub>/d<sub>s</sub>)<sup>1/2</sup>, v&#771;<sub>osc</sub> = A&#771; &omega;&#771;."
          "</li><li>Counting floor of a point: the rise cycle is a whole number, uniform error "
          "1/&radic;12 cycle, so &sigma;<sub>v</sub> = v/(k&radic;12) per run, averaged over the "
          "seeds; added in quadrature to the se over seeds.</li></ul>\n",
          f);
    fprintf(f, "<script>%s</script>\n</body></html>\n", report_html_script);
    if (fclose(f)) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write", path);
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------------- stdout ----- */

void sp_print_results(const struct sp_plan *p, const struct sp_analysis *an)
{
    for (size_t k = 0; k < p->n_jobs; k++)
        if (p->jobs[k].kind == SP_RUN && p->jobs[k].state == SP_DONE && !an->runs[k].rise_ok)
            fprintf(stderr, "regolith scaling: %s: %s\n", p->jobs[k].name, an->runs[k].error);
    printf("points (%zu of %zu runs measured):\n", an->n_read, an->n_runs);
    for (size_t g = 0; g < p->n_groups; g++) {
        const struct sp_point *pt = &an->points[g];
        printf("  %-22s a_g %-9.4g v~_osc %-5.3g surfaced %zu/%zu", p->groups[g].label,
               p->groups[g].a_g, p->groups[g].v_osc_t, pt->n_surfaced, pt->n_runs);
        if (pt->n_surfaced)
            printf("  rise cycle %.1f  rise speed %.4g +- %.2g cm/s", pt->ens.rise_cycle.mean,
                   pt->mean, pt->sigma);
        if (!pt->in_fit || pt->note[0])
            printf("  [%s]", pt->note);
        printf("\n");
    }
    if (p->mode == SP_GRAVITY) {
        if (an->n_compares) {
            printf("trajectories (heights in d_s against cycle), largest deviation of a scaled run "
                   "from Earth's: %.3g d_s\n",
                   an->max_dev_ds);
            printf("  every scaled run is within 1e-9 d_s of Earth's up to cycle %.3g and within "
                   "0.01 d_s up to cycle %.3g%s\n",
                   isfinite(an->min_horizon_roundoff) ? an->min_horizon_roundoff : p->cycles,
                   isfinite(an->min_horizon_visible) ? an->min_horizon_visible : p->cycles,
                   isfinite(an->min_horizon_visible)
                       ? " (then round-off, amplified by the granular dynamics, takes over)"
                       : "");
            printf("  largest deviation over the first N cycles:");
            for (int w = 0; w < SP_N_WINDOWS; w++)
                if (isfinite(an->win_max[w]))
                    printf(" %g: %.2g;", sp_windows[w], an->win_max[w]);
            printf(" [d_s]\n");
            for (size_t i = 0; i < an->n_compares; i++) {
                const struct sp_compare *c = &an->compares[i];
                if (!c->ok)
                    continue;
                printf("  %-22s vs %-8s seed %d: max |dz_l| %.3g, |dz_s| %.3g d_s over %.1f "
                       "cycles; above 1e-9 d_s from cycle %.2f, above 0.01 d_s from cycle %.2f\n",
                       p->groups[c->group_b].label, p->groups[c->group_a].label,
                       c->seed_index + 1, c->max_intruder_ds, c->max_median_ds,
                       c->c.last_cycle - c->c.first_cycle, c->horizon_roundoff,
                       c->horizon_visible);
            }
        }
        int have_fixed = 0;
        for (size_t g = 0; g < p->n_groups; g++)
            have_fixed |= p->groups[g].variant == SP_FIXED_K;
        for (int v = 0; v < 1 + have_fixed; v++) {
            const struct sp_fit *ft = &an->fits[v];
            if (ft->ok)
                printf("%s: beta = %.4f +- %.4f (Birge-scaled %.4f, chi2/dof %.3g, %zu "
                       "gravities); beta - 1/2 = %+.4f = %+.2f Birge-scaled se\n",
                       ft->what, ft->law.beta, ft->law.beta_se, ft->law.beta_se_scaled,
                       ft->law.line.chisq_dof, ft->n_points, ft->law.beta - 0.5,
                       (ft->law.beta - 0.5) / ft->law.beta_se_scaled);
            else
                printf("%s: not fitted: %s\n", ft->what, ft->error);
        }
        if (an->report_command[0])
            printf("asteroid rise times with the measured law:\n  %s\n", an->report_command);
    } else {
        const struct sp_fit *ft = &an->fits[0];
        if (ft->ok)
            printf("critical oscillation speed: v~_c = %.3f +- %.3f (Birge-scaled %.3f; chi2/dof "
                   "%.3g, %zu points%s)\n",
                   ft->crossing.value, ft->crossing.se, ft->crossing.se_scaled,
                   ft->crossing.line.chisq_dof, ft->n_points,
                   ft->crossing.weak_slope ? "; weak slope" : "");
        else
            printf("critical oscillation speed: not determined: %s\n", ft->error);
        printf("fit rule: %s\n", ft->rule);
    }
    printf("summary: %s/summary.html (and summary.json, summary.h5)\n", p->out_dir);
}
