/* SPDX-License-Identifier: MIT
 * seismic: disruption-threshold sets and the specific energy that disperses half a target.
 *
 *   Q*_D(R, ρ) = Q0 (R/cm)^α + B ρ (R/cm)^β          [erg g⁻¹]
 *   (Benz & Asphaug 1999, Icarus 142:5, eq. 6; the form Jutzi et al. 2010, Icarus 207:54, fit to
 *   porous targets and M14 §3.5 eq. 8 use at 3 and 5 km/s.)
 *   dQ*_D/dR = 0  at  R* = (-α Q0 / (β B ρ))^(1/(β-α))   (the strength-gravity transition)
 *
 * The constants are data (data/disruption_thresholds.csv), one row per impact speed, grouped into
 * named sets with a status. Rows whose constants are not known (Jutzi 2010, UNCONFIRMED) are kept
 * with empty cells; a set is usable only when all its rows have constants, and the default set
 * is the first usable one in file order, so filling in those rows is a data-only change. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "seismic_internal.h"

enum {
    COL_SET,
    COL_TARGET,
    COL_VIMP,
    COL_Q0,
    COL_ALPHA,
    COL_B,
    COL_BETA,
    COL_STATUS,
    COL_STANDS,
    COL_SOURCE,
    COL_NOTE,
    N_COLS
};
static const char *const set_cols[N_COLS] = {
    "set",    "target", "v_imp_km_s",    "Q0_erg_g", "alpha", "B_erg_cm3_g2",
    "beta",   "status", "stands_in_for", "source",   "note"};

static int status_rank(const char *s)
{
    if (!strcmp(s, "CONFIRMED"))
        return 2;
    if (!strcmp(s, "INFERRED"))
        return 1;
    if (!strcmp(s, "UNCONFIRMED"))
        return 0;
    return -1;
}

const char *seismic_threshold_set_status(const struct seismic_threshold_set *set)
{
    int worst = 2;
    for (size_t i = 0; i < set->n_rows; i++) {
        int r = status_rank(set->rows[i].status);
        if (r < worst)
            worst = r;
    }
    return worst == 2 ? "CONFIRMED" : worst == 1 ? "INFERRED" : "UNCONFIRMED";
}

int seismic_threshold_set_usable(const struct seismic_threshold_set *set)
{
    if (set->n_rows == 0)
        return 0;
    for (size_t i = 0; i < set->n_rows; i++)
        if (!set->rows[i].has_constants)
            return 0;
    return 1;
}

void seismic_threshold_sets_free(struct seismic_threshold_sets *t)
{
    if (!t)
        return;
    free(t->sets);
    memset(t, 0, sizeof *t);
}

const struct seismic_threshold_set *
seismic_threshold_sets_get(const struct seismic_threshold_sets *t, const char *name)
{
    for (size_t i = 0; i < t->n_sets; i++)
        if (seismic_streq_ci(t->sets[i].name, name))
            return &t->sets[i];
    return NULL;
}

enum seismic_status seismic_threshold_sets_load(struct seismic_threshold_sets *t, const char *path,
                                                struct dem_error *err)
{
    struct seismic_csv csv;
    enum seismic_status st = seismic_csv_read(&csv, path, set_cols, N_COLS, N_COLS, err);
    if (st != SEISMIC_OK)
        return st;
    size_t n0 = t->n_sets;
    for (size_t r = 0; r < csv.n_rows; r++) {
        char name[SEISMIC_NAME_LEN];
        struct seismic_threshold row;
        memset(&row, 0, sizeof row);
        if ((st = seismic_csv_text(&csv, r, COL_SET, name, sizeof name, 1, err)) ||
            (st = seismic_csv_text(&csv, r, COL_STATUS, row.status, sizeof row.status, 1, err)))
            goto fail;
        if (status_rank(row.status) < 0) {
            st = seismic_csv_fail(&csv, r, COL_STATUS, err, SEISMIC_ERR_PARSE,
                                  "must be CONFIRMED, INFERRED or UNCONFIRMED, got '%s'",
                                  row.status);
            goto fail;
        }
        double v_km_s;
        if ((st = seismic_csv_number(&csv, r, COL_VIMP, 0, &v_km_s, NULL, err)))
            goto fail;
        if (!(v_km_s > 0)) {
            st = seismic_csv_fail(&csv, r, COL_VIMP, err, SEISMIC_ERR_PARSE,
                                  "impact speed must be > 0 km/s, got %g", v_km_s);
            goto fail;
        }
        row.v_imp = v_km_s * 1e5;
        double *c[4] = {&row.q0, &row.alpha, &row.b, &row.beta};
        size_t cc[4] = {COL_Q0, COL_ALPHA, COL_B, COL_BETA};
        int n_present = 0;
        size_t first_missing = COL_Q0;
        for (int k = 3; k >= 0; k--) {
            int present;
            if ((st = seismic_csv_number(&csv, r, cc[k], 1, c[k], &present, err)))
                goto fail;
            n_present += present;
            if (!present)
                first_missing = cc[k];
        }
        if (n_present != 0 && n_present != 4) {
            st = seismic_csv_fail(&csv, r, first_missing, err, SEISMIC_ERR_PARSE,
                                  "give all four constants Q0, alpha, B, beta or none");
            goto fail;
        }
        if (n_present == 0 && strcmp(row.status, "UNCONFIRMED")) {
            st = seismic_csv_fail(&csv, r, COL_Q0, err, SEISMIC_ERR_PARSE,
                                  "constants may be left empty only when the status is "
                                  "UNCONFIRMED (status is %s)",
                                  row.status);
            goto fail;
        }
        row.has_constants = n_present == 4;
        if (row.has_constants) {
            if (!(row.q0 > 0) || !(row.b > 0)) {
                st = seismic_csv_fail(&csv, r, row.q0 > 0 ? COL_B : COL_Q0, err,
                                      SEISMIC_ERR_PARSE, "Q0 and B must be > 0");
                goto fail;
            }
            if (!(row.alpha < 0) || !(row.beta > 0)) {
                st = seismic_csv_fail(&csv, r, row.alpha < 0 ? COL_BETA : COL_ALPHA, err,
                                      SEISMIC_ERR_PARSE,
                                      "expected alpha < 0 (strength regime) and beta > 0 "
                                      "(gravity regime), got alpha %g, beta %g",
                                      row.alpha, row.beta);
                goto fail;
            }
        }

        struct seismic_threshold_set *set = NULL;
        for (size_t i = n0; i < t->n_sets; i++)
            if (!strcmp(t->sets[i].name, name))
                set = &t->sets[i];
        for (size_t i = 0; i < n0 && !set; i++)
            if (seismic_streq_ci(t->sets[i].name, name)) {
                st = seismic_csv_fail(&csv, r, COL_SET, err, SEISMIC_ERR_PARSE,
                                      "set '%s' was already loaded from another file", name);
                goto fail;
            }
        if (!set) {
            if (t->n_sets == t->cap_sets) {
                size_t cap = t->cap_sets ? 2 * t->cap_sets : 8;
                struct seismic_threshold_set *ns = realloc(t->sets, cap * sizeof *ns);
                if (!ns) {
                    st = seismic_fail(err, SEISMIC_ERR_NOMEM, "out of memory");
                    goto fail;
                }
                t->sets = ns;
                t->cap_sets = cap;
            }
            set = &t->sets[t->n_sets++];
            memset(set, 0, sizeof *set);
            seismic_copy(set->name, sizeof set->name, name);
            if ((st = seismic_csv_text(&csv, r, COL_TARGET, set->target, sizeof set->target, 1, err)) ||
                (st = seismic_csv_text(&csv, r, COL_SOURCE, set->source, sizeof set->source, 1, err)) ||
                (st = seismic_csv_text(&csv, r, COL_STANDS, set->stands_in_for,
                                 sizeof set->stands_in_for, 0, err)))
                goto fail;
        } else {
            if (strcmp(set->source, seismic_csv_get(&csv, r, COL_SOURCE)) ||
                strcmp(set->target, seismic_csv_get(&csv, r, COL_TARGET)) ||
                strcmp(set->stands_in_for, seismic_csv_get(&csv, r, COL_STANDS))) {
                st = seismic_csv_fail(&csv, r, COL_SET, err, SEISMIC_ERR_PARSE,
                                      "rows of set '%s' must share target, source and "
                                      "stands_in_for",
                                      name);
                goto fail;
            }
        }
        if (!set->note[0] &&
            (st = seismic_csv_text(&csv, r, COL_NOTE, set->note, sizeof set->note, 0, err)))
            goto fail;
        for (size_t i = 0; i < set->n_rows; i++)
            if (set->rows[i].v_imp == row.v_imp) {
                st = seismic_csv_fail(&csv, r, COL_VIMP, err, SEISMIC_ERR_PARSE,
                                      "set '%s' already has a row at %g km/s", name, v_km_s);
                goto fail;
            }
        if (set->n_rows == SEISMIC_MAX_SET_ROWS) {
            st = seismic_csv_fail(&csv, r, COL_SET, err, SEISMIC_ERR_PARSE,
                                  "set '%s' has more than %d rows", name, SEISMIC_MAX_SET_ROWS);
            goto fail;
        }
        if ((st = seismic_csv_text(&csv, r, COL_NOTE, row.note, sizeof row.note, 0, err)))
            goto fail;
        set->rows[set->n_rows++] = row;
    }
    /* stands_in_for must name a set of the table. */
    for (size_t i = n0; i < t->n_sets; i++)
        if (t->sets[i].stands_in_for[0] && !seismic_threshold_sets_get(t, t->sets[i].stands_in_for)) {
            st = seismic_fail(err, SEISMIC_ERR_PARSE,
                              "%s: set '%s' stands in for '%s', which is not in the table", path,
                              t->sets[i].name, t->sets[i].stands_in_for);
            goto fail;
        }
    seismic_csv_free(&csv);
    return SEISMIC_OK;
fail:
    t->n_sets = n0;
    seismic_csv_free(&csv);
    return st;
}

static void usable_list(const struct seismic_threshold_sets *t, char *buf, size_t len)
{
    buf[0] = '\0';
    int any = 0;
    for (size_t i = 0; i < t->n_sets; i++)
        if (seismic_threshold_set_usable(&t->sets[i])) {
            size_t used = strlen(buf);
            snprintf(buf + used, len - used, "%s%s", any ? ", " : "", t->sets[i].name);
            any = 1;
        }
    if (!any)
        snprintf(buf, len, "none");
}

enum seismic_status seismic_threshold_sets_find(const struct seismic_threshold_sets *t,
                                                const char *name,
                                                const struct seismic_threshold_set **set,
                                                struct dem_error *err)
{
    char usable[SEISMIC_ERR_LEN / 2];
    if (!name) {
        for (size_t i = 0; i < t->n_sets; i++)
            if (seismic_threshold_set_usable(&t->sets[i])) {
                *set = &t->sets[i];
                return SEISMIC_OK;
            }
        return seismic_fail(err, SEISMIC_ERR_NO_CONSTANTS,
                            "no disruption-threshold set has all its constants");
    }
    const struct seismic_threshold_set *s = seismic_threshold_sets_get(t, name);
    usable_list(t, usable, sizeof usable);
    if (!s)
        return seismic_fail(err, SEISMIC_ERR_NOT_FOUND,
                            "unknown disruption-threshold set '%s' (usable sets: %s)", name,
                            usable);
    if (!seismic_threshold_set_usable(s))
        return seismic_fail(err, SEISMIC_ERR_NO_CONSTANTS,
                            "disruption-threshold set '%s' has no constants yet (status %s); "
                            "usable sets: %s",
                            s->name, seismic_threshold_set_status(s), usable);
    *set = s;
    return SEISMIC_OK;
}

enum seismic_status seismic_qstar(const struct seismic_threshold *row, double radius, double rho,
                                  double *qstar, struct dem_error *err)
{
    if (!row->has_constants)
        return seismic_fail(err, SEISMIC_ERR_NO_CONSTANTS,
                            "Q*_D at %g km/s: the constants are not known (status %s)",
                            row->v_imp / 1e5, row->status);
    if (!isfinite(radius) || !(radius > 0))
        return seismic_fail(err, SEISMIC_ERR_INVALID, "Q*_D: target radius must be > 0 cm, got %g",
                            radius);
    if (!isfinite(rho) || !(rho > 0))
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "Q*_D: target density must be > 0 g/cm^3, got %g", rho);
    *qstar = row->q0 * pow(radius, row->alpha) + row->b * rho * pow(radius, row->beta);
    return SEISMIC_OK;
}

enum seismic_status seismic_qstar_min_radius(const struct seismic_threshold *row, double rho,
                                             double *radius, struct dem_error *err)
{
    if (!row->has_constants)
        return seismic_fail(err, SEISMIC_ERR_NO_CONSTANTS,
                            "Q*_D at %g km/s: the constants are not known", row->v_imp / 1e5);
    if (!isfinite(rho) || !(rho > 0))
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "Q*_D minimum: density must be > 0 g/cm^3, got %g", rho);
    if (!(row->alpha < 0 && row->beta > 0))
        return seismic_fail(err, SEISMIC_ERR_INVALID,
                            "Q*_D minimum needs alpha < 0 < beta (got %g, %g)", row->alpha,
                            row->beta);
    *radius = pow(-row->alpha * row->q0 / (row->beta * row->b * rho), 1.0 / (row->beta - row->alpha));
    return SEISMIC_OK;
}
