/* SPDX-License-Identifier: MIT
 * seismic thresholds: Q*_D = Q0 (R/cm)^α + B ρ (R/cm)^β for the Benz & Asphaug 1999 basalt sets
 * (the labelled stand-in for Jutzi 2010) at known radii, its minimum against the closed form and
 * the published minima (1.27e6 erg/g at D = 235 m, 3.46e6 erg/g at D = 327 m, ρ = 2.7), and the
 * seismic speeds listed in shared/reference/data/jutzi2010.csv, to 1 %:
 *   Itokawa (R = 173 m, ρ 1.9): Q 1.19e6 / 3.23e6 erg/g, v_s 15.4 / 25.4 cm/s at 3 / 5 km/s
 *   Eros (R = 9.47 km, ρ 2.67): Q 1.08e8 / 1.80e8 erg/g, v_s 1.47 / 1.90 m/s. */
#include <string.h>

#include "seismic.h"
#include "test.h"

static const struct seismic_threshold *row_at(const struct seismic_threshold_set *s, double kms)
{
    for (size_t i = 0; i < s->n_rows; i++)
        if (fabs(s->rows[i].v_imp - kms * 1e5) < 1.0)
            return &s->rows[i];
    return NULL;
}

int main(void)
{
    struct seismic_threshold_sets t = {0};
    struct dem_error err = {0};
    enum seismic_status st =
        seismic_threshold_sets_load(&t, SEISMIC_TEST_DATA "/disruption_thresholds.csv", &err);
    CHECK(st == SEISMIC_OK);
    if (st != SEISMIC_OK) {
        fprintf(stderr, "%s\n", err.message);
        return test_exit();
    }
    CHECK(t.n_sets == 4);

    /* The default set is the first usable one: BA99 basalt, standing in for Jutzi porous. */
    const struct seismic_threshold_set *set = NULL;
    CHECK(seismic_threshold_sets_find(&t, NULL, &set, &err) == SEISMIC_OK);
    CHECK(set && !strcmp(set->name, "ba99-basalt"));
    CHECK(set && !strcmp(set->stands_in_for, "jutzi2010-porous"));
    CHECK(set && !strcmp(seismic_threshold_set_status(set), "CONFIRMED"));

    /* The Jutzi rows are present, UNCONFIRMED, without constants, and refused with a reason. */
    const struct seismic_threshold_set *jp = seismic_threshold_sets_get(&t, "jutzi2010-porous");
    CHECK(jp && jp->n_rows == 2 && !seismic_threshold_set_usable(jp));
    CHECK(jp && !strcmp(seismic_threshold_set_status(jp), "UNCONFIRMED"));
    const struct seismic_threshold_set *tmp = NULL;
    st = seismic_threshold_sets_find(&t, "jutzi2010-porous", &tmp, &err);
    CHECK(st == SEISMIC_ERR_NO_CONSTANTS && strstr(err.message, "UNCONFIRMED") &&
          strstr(err.message, "ba99-basalt"));
    printf("message: %s\n", err.message);
    st = seismic_threshold_sets_find(&t, "jutzi2011", &tmp, &err);
    CHECK(st == SEISMIC_ERR_NOT_FOUND && strstr(err.message, "ba99-basalt"));
    double q;
    CHECK(seismic_qstar(&jp->rows[0], 1e4, 2.0, &q, &err) == SEISMIC_ERR_NO_CONSTANTS);
    /* The ice set mixes a CONFIRMED and an UNCONFIRMED row: the set is UNCONFIRMED. */
    const struct seismic_threshold_set *ice = seismic_threshold_sets_get(&t, "BA99-ICE");
    CHECK(ice && !strcmp(seismic_threshold_set_status(ice), "UNCONFIRMED"));

    const struct seismic_threshold *r3 = row_at(set, 3), *r5 = row_at(set, 5);
    CHECK(r3 && r5);
    if (!r3 || !r5)
        return test_exit();
    CHECK(r3->q0 == 3.5e7 && r3->alpha == -0.38 && r3->b == 0.3 && r3->beta == 1.36);
    CHECK(r5->q0 == 9.0e7 && r5->alpha == -0.36 && r5->b == 0.5 && r5->beta == 1.36);

    /* Q*_D at a known radius, by hand: R = 1 km, rho = 2.7, 3 km/s. */
    CHECK(seismic_qstar(r3, 1e5, 2.7, &q, &err) == SEISMIC_OK);
    CHECK_REL(q, 3.5e7 * pow(1e5, -0.38) + 0.3 * 2.7 * pow(1e5, 1.36), 1e-14);
    /* R = 1 cm: Q*_D = Q0 + B rho. */
    CHECK(seismic_qstar(r5, 1.0, 2.7, &q, &err) == SEISMIC_OK);
    CHECK_REL(q, 9.0e7 + 0.5 * 2.7, 1e-14);

    /* Minima: closed form vs BA99's published curve minima (rho 2.7). */
    double rmin, qmin;
    CHECK(seismic_qstar_min_radius(r3, 2.7, &rmin, &err) == SEISMIC_OK);
    CHECK(seismic_qstar(r3, rmin, 2.7, &qmin, &err) == SEISMIC_OK);
    MEASURE("BA99 basalt 3 km/s: D at min Q*_D", 2 * rmin / 100, "m");
    MEASURE("BA99 basalt 3 km/s: min Q*_D", qmin, "erg/g");
    CHECK_REL(2 * rmin, 23500.0, 0.01);
    CHECK_REL(qmin, 1.27e6, 0.01);
    double qlo, qhi;
    seismic_qstar(r3, rmin * 0.999, 2.7, &qlo, &err);
    seismic_qstar(r3, rmin * 1.001, 2.7, &qhi, &err);
    CHECK(qlo > qmin && qhi > qmin);
    CHECK(seismic_qstar_min_radius(r5, 2.7, &rmin, &err) == SEISMIC_OK);
    CHECK(seismic_qstar(r5, rmin, 2.7, &qmin, &err) == SEISMIC_OK);
    MEASURE("BA99 basalt 5 km/s: D at min Q*_D", 2 * rmin / 100, "m");
    MEASURE("BA99 basalt 5 km/s: min Q*_D", qmin, "erg/g");
    CHECK_REL(2 * rmin, 32700.0, 0.01);
    CHECK_REL(qmin, 3.46e6, 0.01);

    /* jutzi2010.csv's placeholder rows: Q and v_s for Itokawa and Eros (eta = 1e-4), 1 %. */
    struct {
        const char *what;
        const struct seismic_threshold *row;
        double r, rho, q, vs;
    } cases[] = {
        {"Itokawa 3 km/s", r3, 17300, 1.90, 1.19e6, 15.4},
        {"Itokawa 5 km/s", r5, 17300, 1.90, 3.23e6, 25.4},
        {"Eros 3 km/s", r3, 946667, 2.67, 1.08e8, 147.0},
        {"Eros 5 km/s", r5, 946667, 2.67, 1.80e8, 190.0},
    };
    for (size_t i = 0; i < 4; i++) {
        double vs;
        CHECK(seismic_qstar(cases[i].row, cases[i].r, cases[i].rho, &q, &err) == SEISMIC_OK);
        CHECK(seismic_speed_from_q(1e-4, q, &vs, &err) == SEISMIC_OK);
        printf("measure: %s: Q*_D = %.4g erg/g (listed %.3g), v_s = %.4g cm/s (listed %.3g, rel "
               "err %.2g)\n",
               cases[i].what, q, cases[i].q, vs, cases[i].vs, fabs(vs / cases[i].vs - 1));
        CHECK_REL(q, cases[i].q, 0.01);
        CHECK_REL(vs, cases[i].vs, 0.01);
    }

    /* Nonsense input. */
    CHECK(seismic_qstar(r3, -5, 2.7, &q, &err) == SEISMIC_ERR_INVALID);
    CHECK(seismic_qstar(r3, 1e4, 0, &q, &err) == SEISMIC_ERR_INVALID);
    CHECK(seismic_qstar(r3, NAN, 2.7, &q, &err) == SEISMIC_ERR_INVALID);
    CHECK(seismic_qstar_min_radius(r3, -1, &rmin, &err) == SEISMIC_ERR_INVALID);

    seismic_threshold_sets_free(&t);
    return test_exit();
}
