/* SPDX-License-Identifier: MIT
 * seismic rise times: M14 §3.5's estimates, depth / rise speed, to 1 %:
 *   Itokawa 100 m at 1 cm/s -> 2.8 h, at 0.1 cm/s -> 27.8 h
 *   Eros 5.5 km at 100 cm/s -> 92 min, at 10 cm/s -> 15.3 h
 * both from the API directly and from data/rise_estimates.csv; the three rise-speed laws (given,
 * fraction of v_osc, c·a_g^β) by hand; and nonsense refused. */
#include <string.h>

#include "seismic.h"
#include "test.h"

int main(void)
{
    struct dem_error err = {0};
    struct {
        const char *what;
        double depth, speed, quoted_s;
    } m14[] = {
        {"Itokawa 100 m at 1 cm/s", 1e4, 1.0, 2.8 * 3600},
        {"Itokawa 100 m at 0.1 cm/s", 1e4, 0.1, 27.8 * 3600},
        {"Eros 5.5 km at 100 cm/s", 5.5e5, 100.0, 92 * 60},
        {"Eros 5.5 km at 10 cm/s", 5.5e5, 10.0, 15.3 * 3600},
    };
    for (size_t i = 0; i < 4; i++) {
        double t;
        CHECK(seismic_rise_time(m14[i].depth, m14[i].speed, &t, &err) == SEISMIC_OK);
        printf("measure: %s: %.6g s = %.4g h (M14 %.4g h, rel err %.2g)\n", m14[i].what, t,
               t / 3600, m14[i].quoted_s / 3600, fabs(t / m14[i].quoted_s - 1));
        CHECK_REL(t, m14[i].quoted_s, 0.01);
    }

    struct seismic_rise_cases cases = {0};
    enum seismic_status st =
        seismic_rise_cases_load(&cases, SEISMIC_TEST_DATA "/rise_estimates.csv", &err);
    CHECK(st == SEISMIC_OK);
    if (st != SEISMIC_OK)
        fprintf(stderr, "%s\n", err.message);
    CHECK(cases.n_cases == 4);
    for (size_t i = 0; i < cases.n_cases && i < 4; i++) {
        double t;
        CHECK(seismic_rise_time(cases.cases[i].depth, cases.cases[i].speed, &t, &err) ==
              SEISMIC_OK);
        CHECK_REL(t, cases.cases[i].quoted, 0.01);
        CHECK_REL(cases.cases[i].quoted, m14[i].quoted_s, 1e-12); /* the data says what M14 says */
    }
    seismic_rise_cases_free(&cases);

    /* Rise-speed laws. */
    double v;
    struct seismic_rise_law law = {.kind = SEISMIC_RISE_GIVEN, .speed = 3.0};
    CHECK(seismic_rise_speed(&law, 0.5, 0.0, &v, &err) == SEISMIC_OK && v == 3.0);
    law = (struct seismic_rise_law){.kind = SEISMIC_RISE_FRACTION, .fraction = 0.04};
    CHECK(seismic_rise_speed(&law, 0.5, 25.0, &v, &err) == SEISMIC_OK);
    CHECK_REL(v, 1.0, 1e-15);
    law = (struct seismic_rise_law){.kind = SEISMIC_RISE_POWER, .coeff = 0.114, .exponent = 0.5};
    CHECK(seismic_rise_speed(&law, 980.0, 0.0, &v, &err) == SEISMIC_OK);
    CHECK_REL(v, 0.114 * sqrt(980.0), 1e-15);
    /* A sqrt(a_g) law scales Earth's rise speed to Itokawa by sqrt(7.83e-3/980). */
    double v_ito;
    CHECK(seismic_rise_speed(&law, 7.83e-3, 0.0, &v_ito, &err) == SEISMIC_OK);
    CHECK_REL(v_ito / v, sqrt(7.83e-3 / 980.0), 1e-13);

    /* Nonsense. */
    CHECK(seismic_rise_time(-1e4, 1.0, &v, &err) == SEISMIC_ERR_INVALID);
    CHECK(strstr(err.message, "depth") != NULL);
    CHECK(seismic_rise_time(1e4, 0.0, &v, &err) == SEISMIC_ERR_INVALID);
    law = (struct seismic_rise_law){.kind = SEISMIC_RISE_FRACTION, .fraction = 1.5};
    CHECK(seismic_rise_speed(&law, 0.5, 25.0, &v, &err) == SEISMIC_ERR_INVALID);
    law = (struct seismic_rise_law){.kind = SEISMIC_RISE_POWER, .coeff = -1, .exponent = 0.5};
    CHECK(seismic_rise_speed(&law, 0.5, 0.0, &v, &err) == SEISMIC_ERR_INVALID);
    law = (struct seismic_rise_law){.kind = SEISMIC_RISE_POWER, .coeff = 1, .exponent = 0.5};
    CHECK(seismic_rise_speed(&law, -0.5, 0.0, &v, &err) == SEISMIC_ERR_INVALID);
    law = (struct seismic_rise_law){.kind = SEISMIC_RISE_GIVEN, .speed = -2};
    CHECK(seismic_rise_speed(&law, 0.5, 0.0, &v, &err) == SEISMIC_ERR_INVALID);
    return test_exit();
}
