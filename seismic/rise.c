/* SPDX-License-Identifier: MIT
 * seismic: rise-time estimates for an intruder under sustained shaking.
 *
 *   t_rise = depth / v_rise                                    (M14 §3.5)
 *   v_rise = given,  or  f · v_osc,  or  c · a_g^β  (a fitted law, e.g. the scaling module's
 *            rise speed ∝ sqrt(a_g) at fixed Ã, ω̃: M14 §3.5, physics.md §8)
 * M14's estimates: Itokawa 100 m at 1 and 0.1 cm/s -> 2.8 h and 27.8 h; Eros 5.5 km at 100 and
 * 10 cm/s -> 92 min and 15.3 h. They are data in data/rise_estimates.csv. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "seismic_internal.h"

enum seismic_status seismic_rise_speed(const struct seismic_rise_law *law, double a_g, double v_osc,
                                       double *speed, struct dem_error *err)
{
    switch (law->kind) {
    case SEISMIC_RISE_GIVEN:
        if (!isfinite(law->speed) || !(law->speed > 0))
            return seismic_fail(err, SEISMIC_ERR_INVALID, "rise speed must be > 0 cm/s, got %g",
                                law->speed);
        *speed = law->speed;
        return SEISMIC_OK;
    case SEISMIC_RISE_FRACTION:
        if (!isfinite(law->fraction) || !(law->fraction > 0) || law->fraction > 1)
            return seismic_fail(err, SEISMIC_ERR_INVALID,
                                "rise fraction of the oscillation speed must be in (0, 1], got "
                                "%g",
                                law->fraction);
        if (!isfinite(v_osc) || !(v_osc > 0))
            return seismic_fail(err, SEISMIC_ERR_INVALID,
                                "oscillation speed must be > 0 cm/s, got %g", v_osc);
        *speed = law->fraction * v_osc;
        return SEISMIC_OK;
    case SEISMIC_RISE_POWER:
        if (!isfinite(law->coeff) || !(law->coeff > 0) || !isfinite(law->exponent))
            return seismic_fail(err, SEISMIC_ERR_INVALID,
                                "rise law c*a_g^beta needs c > 0 and a finite beta, got c = %g, "
                                "beta = %g",
                                law->coeff, law->exponent);
        if (!isfinite(a_g) || !(a_g > 0))
            return seismic_fail(err, SEISMIC_ERR_INVALID, "gravity must be > 0 cm/s^2, got %g",
                                a_g);
        *speed = law->coeff * pow(a_g, law->exponent);
        return SEISMIC_OK;
    }
    return seismic_fail(err, SEISMIC_ERR_INVALID, "unknown rise-law kind %d", (int)law->kind);
}

enum seismic_status seismic_rise_time(double depth, double speed, double *time,
                                      struct dem_error *err)
{
    if (!isfinite(depth) || !(depth > 0))
        return seismic_fail(err, SEISMIC_ERR_INVALID, "depth must be > 0 cm, got %g", depth);
    if (!isfinite(speed) || !(speed > 0))
        return seismic_fail(err, SEISMIC_ERR_INVALID, "rise speed must be > 0 cm/s, got %g",
                            speed);
    *time = depth / speed;
    return SEISMIC_OK;
}

enum { COL_BODY, COL_DEPTH, COL_SPEED, COL_QVAL, COL_QUNIT, COL_SOURCE, N_COLS };
static const char *const rise_cols[N_COLS] = {"body",         "depth_cm",    "rise_speed_cm_s",
                                              "quoted_value", "quoted_unit", "source"};

void seismic_rise_cases_free(struct seismic_rise_cases *t)
{
    if (!t)
        return;
    free(t->cases);
    memset(t, 0, sizeof *t);
}

enum seismic_status seismic_rise_cases_load(struct seismic_rise_cases *t, const char *path,
                                            struct dem_error *err)
{
    struct seismic_csv csv;
    enum seismic_status st = seismic_csv_read(&csv, path, rise_cols, N_COLS, N_COLS, err);
    if (st != SEISMIC_OK)
        return st;
    size_t n0 = t->n_cases;
    for (size_t r = 0; r < csv.n_rows; r++) {
        struct seismic_rise_case c;
        memset(&c, 0, sizeof c);
        const char *body = seismic_csv_get(&csv, r, COL_BODY);
        if (!*body || seismic_copy(c.body, sizeof c.body, body)) {
            st = seismic_csv_fail(&csv, r, COL_BODY, err, SEISMIC_ERR_PARSE,
                                  "a body key of 1 to %zu characters is required",
                                  sizeof c.body - 1);
            goto fail;
        }
        double q;
        if ((st = seismic_csv_number(&csv, r, COL_DEPTH, 0, &c.depth, NULL, err)) ||
            (st = seismic_csv_number(&csv, r, COL_SPEED, 0, &c.speed, NULL, err)) ||
            (st = seismic_csv_number(&csv, r, COL_QVAL, 0, &q, NULL, err)))
            goto fail;
        size_t bad = !(c.depth > 0) ? COL_DEPTH : !(c.speed > 0) ? COL_SPEED
                                              : !(q > 0)         ? COL_QVAL
                                                                 : N_COLS;
        if (bad != N_COLS) {
            st = seismic_csv_fail(&csv, r, bad, err, SEISMIC_ERR_PARSE, "must be > 0");
            goto fail;
        }
        const char *unit = seismic_csv_get(&csv, r, COL_QUNIT);
        double scale = !strcmp(unit, "s") ? 1.0 : !strcmp(unit, "min") ? 60.0
                                              : !strcmp(unit, "h")     ? 3600.0
                                                                       : 0.0;
        if (scale == 0.0) {
            st = seismic_csv_fail(&csv, r, COL_QUNIT, err, SEISMIC_ERR_PARSE,
                                  "unit must be s, min or h, got '%s'", unit);
            goto fail;
        }
        c.quoted = q * scale;
        seismic_format(c.quoted_text, sizeof c.quoted_text, "%s %s", seismic_csv_get(&csv, r, COL_QVAL),
                 unit);
        seismic_copy(c.source, sizeof c.source, seismic_csv_get(&csv, r, COL_SOURCE));
        if (t->n_cases == t->cap_cases) {
            size_t cap = t->cap_cases ? 2 * t->cap_cases : 8;
            struct seismic_rise_case *nc = realloc(t->cases, cap * sizeof *nc);
            if (!nc) {
                st = seismic_fail(err, SEISMIC_ERR_NOMEM, "out of memory");
                goto fail;
            }
            t->cases = nc;
            t->cap_cases = cap;
        }
        t->cases[t->n_cases++] = c;
    }
    seismic_csv_free(&csv);
    return SEISMIC_OK;
fail:
    t->n_cases = n0;
    seismic_csv_free(&csv);
    return st;
}
