/* SPDX-License-Identifier: MIT
 * `regolith report` report.json: every number the report shows, in CGS with the unit in each
 * key's name, written with cJSON. Layout: program, body, radius convention, disruption set (with
 * its status and the set it stands in for), eta, derived quantities, grains, impacts, rise
 * estimates, verdict, figures. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "pipeline_util.h"
#include "report.h"

static cJSON *set_json(const struct seismic_threshold_set *s)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", s->name);
    cJSON_AddStringToObject(o, "target", s->target);
    cJSON_AddStringToObject(o, "source", s->source);
    cJSON_AddStringToObject(o, "status", seismic_threshold_set_status(s));
    cJSON_AddBoolToObject(o, "has_constants", seismic_threshold_set_usable(s));
    cJSON_AddStringToObject(o, "stands_in_for", s->stands_in_for);
    cJSON_AddStringToObject(o, "formula", "Q*_D = Q0 (R/cm)^alpha + B rho (R/cm)^beta");
    cJSON *rows = cJSON_AddArrayToObject(o, "rows");
    for (size_t i = 0; i < s->n_rows; i++) {
        const struct seismic_threshold *r = &s->rows[i];
        cJSON *j = cJSON_CreateObject();
        cJSON_AddNumberToObject(j, "v_imp_cm_s", r->v_imp);
        if (r->has_constants) {
            cJSON_AddNumberToObject(j, "Q0_erg_g", r->q0);
            cJSON_AddNumberToObject(j, "alpha", r->alpha);
            cJSON_AddNumberToObject(j, "B_erg_cm3_g2", r->b);
            cJSON_AddNumberToObject(j, "beta", r->beta);
        } else {
            cJSON_AddNullToObject(j, "Q0_erg_g");
            cJSON_AddNullToObject(j, "alpha");
            cJSON_AddNullToObject(j, "B_erg_cm3_g2");
            cJSON_AddNullToObject(j, "beta");
        }
        cJSON_AddStringToObject(j, "status", r->status);
        cJSON_AddStringToObject(j, "note", r->note);
        cJSON_AddItemToArray(rows, j);
    }
    return o;
}

int report_write_json(const struct seismic_report *rep, const struct report_meta *meta,
                      const char *path, struct dem_error *err)
{
    const struct seismic_body *b = &rep->body;
    cJSON *root = cJSON_CreateObject();
    if (!root) {
        dem_error_set(err, DEM_ERR_NOMEM, "%s: out of memory", path);
        return 1;
    }
    cJSON *prog = cJSON_AddObjectToObject(root, "program");
    cJSON_AddStringToObject(prog, "name", "regolith report");
    cJSON_AddStringToObject(prog, "version", meta->version);
    cJSON_AddStringToObject(prog, "command", meta->command);
    cJSON_AddStringToObject(prog, "generated_utc", meta->generated);
    cJSON_AddStringToObject(prog, "data_dir", meta->data_dir);
    cJSON_AddStringToObject(root, "units", "CGS: cm, g, s, erg; key suffixes give the unit");
    cJSON_AddStringToObject(root, "reference",
                            "Matsumura et al. 2014 MNRAS (M14) section 3.5, eqs. 2-8");

    cJSON *body = cJSON_AddObjectToObject(root, "body");
    cJSON_AddStringToObject(body, "key", b->key);
    cJSON_AddStringToObject(body, "name", b->name);
    if (b->a > 0) {
        cJSON_AddNumberToObject(body, "a_cm", b->a);
        cJSON_AddNumberToObject(body, "b_cm", b->b);
        cJSON_AddNumberToObject(body, "c_cm", b->c);
    } else {
        cJSON_AddNullToObject(body, "a_cm");
        cJSON_AddNullToObject(body, "b_cm");
        cJSON_AddNullToObject(body, "c_cm");
    }
    cJSON_AddNumberToObject(body, "mass_g", b->mass);
    cJSON_AddNumberToObject(body, "density_g_cm3", b->density);
    cJSON_AddStringToObject(body, "radius_rule", seismic_radius_rule_name(b->rule));
    cJSON_AddStringToObject(body, "radius_rule_text",
                            b->rule == SEISMIC_RADIUS_MEAN_SEMIAXES
                                ? "R = (a+b+c)/6, the mean of the semi-axes (reproduces M14's "
                                  "escape speeds)"
                            : b->rule == SEISMIC_RADIUS_VOLUME_EQUIVALENT
                                ? "R = (abc)^(1/3)/2, the ellipsoid's volume-equivalent radius"
                                : "R as given");
    cJSON_AddNumberToObject(body, "radius_cm", rep->radius);
    cJSON_AddNumberToObject(body, "volume_cm3", rep->volume);
    cJSON_AddNumberToObject(body, "gravity_cm_s2", rep->gravity);
    cJSON_AddNumberToObject(body, "escape_speed_cm_s", rep->escape_speed);
    cJSON_AddNumberToObject(body, "amplitude_max_cm", rep->amplitude_max);
    cJSON_AddStringToObject(body, "status", b->status);
    cJSON_AddStringToObject(body, "source", b->source);
    cJSON_AddStringToObject(body, "note", b->note);
    cJSON_AddNumberToObject(root, "G_cgs", SEISMIC_G_CGS);

    cJSON_AddItemToObject(root, "disruption_set", set_json(&rep->set));
    if (meta->standin)
        cJSON_AddItemToObject(root, "stands_in_for_set", set_json(meta->standin));
    else
        cJSON_AddNullToObject(root, "stands_in_for_set");
    cJSON_AddNumberToObject(root, "eta", rep->eta);

    cJSON *grains = cJSON_AddArrayToObject(root, "grain_conditions");
    for (size_t g = 0; g < rep->n_grains; g++) {
        cJSON *j = cJSON_CreateObject();
        cJSON_AddNumberToObject(j, "d_s_cm", rep->grains[g]);
        cJSON_AddNumberToObject(j, "v_c_cm_s", rep->vc_grain[g]);
        cJSON_AddStringToObject(j, "formula", "v_c = sqrt(d_s a_g)");
        cJSON_AddItemToArray(grains, j);
    }
    cJSON *tan = cJSON_AddObjectToObject(root, "tancredi2012_threshold");
    cJSON_AddNumberToObject(tan, "v_cm_s", rep->vc_tancredi);
    cJSON_AddStringToObject(tan, "formula", "v = 1.12 a_g^0.42 in SI units (m/s, m/s^2)");
    cJSON *imps = cJSON_AddArrayToObject(root, "impacts");
    for (size_t i = 0; i < rep->n_impacts; i++) {
        const struct seismic_report_impact *im = &rep->impacts[i];
        cJSON *j = cJSON_CreateObject();
        cJSON_AddNumberToObject(j, "v_imp_cm_s", im->v_imp);
        cJSON_AddNumberToObject(j, "Q_star_D_erg_g", im->qstar);
        cJSON_AddNumberToObject(j, "v_s_cm_s", im->v_s);
        cJSON_AddNumberToObject(j, "v_s_over_v_esc", im->escape_ratio);
        cJSON_AddBoolToObject(j, "below_escape", im->escape_ratio < 1.0);
        cJSON_AddNumberToObject(j, "amplitude_max_gamma1_cm", im->amplitude_max);
        cJSON *m = cJSON_AddArrayToObject(j, "v_s_over_v_c");
        for (size_t g = 0; g < rep->n_grains; g++)
            cJSON_AddItemToArray(m, cJSON_CreateNumber(im->margin_grain[g]));
        cJSON_AddStringToObject(j, "status", im->status);
        cJSON_AddItemToArray(imps, j);
    }
    cJSON *rise = cJSON_AddArrayToObject(root, "rise_times");
    for (size_t i = 0; i < rep->n_rise; i++) {
        const struct seismic_report_rise *r = &rep->rise[i];
        cJSON *j = cJSON_CreateObject();
        cJSON_AddNumberToObject(j, "depth_cm", r->depth);
        cJSON_AddNumberToObject(j, "rise_speed_cm_s", r->speed);
        cJSON_AddNumberToObject(j, "rise_time_s", r->time);
        if (r->quoted > 0) {
            cJSON_AddNumberToObject(j, "m14_quoted_s", r->quoted);
            cJSON_AddStringToObject(j, "m14_quoted_text", r->quoted_text);
        } else {
            cJSON_AddNullToObject(j, "m14_quoted_s");
            cJSON_AddNullToObject(j, "m14_quoted_text");
        }
        cJSON_AddStringToObject(j, "label", r->label);
        cJSON_AddItemToArray(rise, j);
    }
    cJSON_AddStringToObject(root, "verdict", rep->verdict);
    cJSON *figs = cJSON_AddArrayToObject(root, "figures");
    cJSON_AddItemToArray(figs, cJSON_CreateString(REPORT_FIG13));
    cJSON_AddItemToArray(figs, cJSON_CreateString(REPORT_FIGRISE));

    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    if (!text) {
        dem_error_set(err, DEM_ERR_NOMEM, "%s: cannot serialise (out of memory)", path);
        return 1;
    }
    FILE *f = fopen(path, "w");
    int bad = !f;
    if (f) {
        bad |= fputs(text, f) < 0;
        bad |= fputc('\n', f) == EOF;
        bad |= fclose(f) != 0;
    }
    cJSON_free(text);
    if (bad) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write", path);
        return 1;
    }
    return 0;
}
