/* SPDX-License-Identifier: MIT
 * seismic report numbers: for Itokawa and Eros with the default (stand-in) set, every number of
 * the report agrees with the module's functions and the published values (v_esc, v_s of
 * jutzi2010.csv, M14's rise times), and the verdict follows the numbers: on Itokawa the 5 km/s
 * disruption-level shaking exceeds escape (M14: "slightly above"), on Eros both stay below. */
#include <string.h>

#include "seismic.h"
#include "test.h"

/* seismic_report_depth_range and seismic_report_rise_speeds on hand-made reports (known
 * answers: decades around 1 m and the shortest semi-axis, widened by the rise depths; the
 * distinct speeds in order with their first labels). */
static void test_rise_table(void)
{
    static struct seismic_report r;
    memset(&r, 0, sizeof r);
    r.body.radius = 3.7e4; /* no axes: the radius is the shortest semi-axis */
    static const struct { double depth, speed; const char *label; } rows[] = {
        {1e4, 1, "a"}, {5.5e5, 100, "b"}, {1e4, 1, "c"}, {30, 0.1, "d"}, {2e3, 100, "e"}};
    static const struct { size_t n; double lo, hi; size_t n_speeds; } want[] = {
        {0, 100, 1e5, 0}, {1, 100, 1e5, 1}, {2, 100, 1e6, 2}, {3, 100, 1e6, 2},
        {4, 10, 1e6, 3},  {5, 10, 1e6, 3}};
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        r.n_rise = want[k].n;
        for (size_t i = 0; i < r.n_rise; i++) {
            r.rise[i].depth = rows[i].depth;
            r.rise[i].speed = rows[i].speed;
            snprintf(r.rise[i].label, sizeof r.rise[i].label, "%s", rows[i].label);
        }
        double lo, hi, sp[SEISMIC_MAX_RISE];
        const char *lab[SEISMIC_MAX_RISE];
        seismic_report_depth_range(&r, &lo, &hi);
        CHECK_REL(lo, want[k].lo, 1e-15);
        CHECK_REL(hi, want[k].hi, 1e-15);
        size_t n = seismic_report_rise_speeds(&r, sp, lab, SEISMIC_MAX_RISE);
        CHECK(n == want[k].n_speeds);
        static const double speeds[3] = {1, 100, 0.1};
        static const char *const labels[3] = {"a", "b", "d"};
        for (size_t i = 0; i < n && i < 3; i++)
            CHECK(sp[i] == speeds[i] && !strcmp(lab[i], labels[i]));
    }
    double sp[1];
    const char *lab[1];
    CHECK(seismic_report_rise_speeds(&r, sp, lab, 1) == 1 && sp[0] == 1); /* at most cap */
}

int main(void)
{
    test_rise_table();
    struct seismic_bodies bodies = {0};
    struct seismic_threshold_sets sets = {0};
    struct seismic_rise_cases cases = {0};
    struct dem_error err = {0};
    if (seismic_bodies_load(&bodies, SEISMIC_TEST_DATA "/bodies.csv", &err) ||
        seismic_threshold_sets_load(&sets, SEISMIC_TEST_DATA "/disruption_thresholds.csv",
                                    &err) ||
        seismic_rise_cases_load(&cases, SEISMIC_TEST_DATA "/rise_estimates.csv", &err)) {
        fprintf(stderr, "%s\n", err.message);
        return 1;
    }
    const struct seismic_threshold_set *set = NULL;
    CHECK(seismic_threshold_sets_find(&sets, NULL, &set, &err) == SEISMIC_OK);
    struct seismic_report_options opt;
    seismic_report_options_init(&opt);
    static struct seismic_report rep;

    const struct seismic_body *ito = NULL, *eros = NULL;
    CHECK(seismic_bodies_find(&bodies, "itokawa", &ito, &err) == SEISMIC_OK);
    CHECK(seismic_bodies_find(&bodies, "eros", &eros, &err) == SEISMIC_OK);
    if (!ito || !eros || !set)
        return test_exit();

    CHECK(seismic_report_compute(ito, set, &sets, &cases, &opt, &rep, &err) == SEISMIC_OK);
    printf("verdict (Itokawa): %s\n", rep.verdict);
    CHECK_REL(rep.escape_speed, 16.5, 0.005);
    CHECK(rep.n_grains == 3 && rep.n_impacts == 2 && rep.n_rise == 2);
    CHECK_REL(rep.vc_grain[1], sqrt(10 * rep.gravity), 1e-15);
    CHECK_REL(rep.impacts[0].v_s, 15.4, 0.01);
    CHECK_REL(rep.impacts[1].v_s, 25.4, 0.01);
    CHECK(rep.impacts[0].escape_ratio < 1 && rep.impacts[1].escape_ratio > 1);
    CHECK_REL(rep.impacts[1].margin_grain[2], rep.impacts[1].v_s / sqrt(100 * rep.gravity),
              1e-15);
    CHECK_REL(rep.rise[0].time, 2.8 * 3600, 0.01);
    CHECK_REL(rep.rise[1].time, 27.8 * 3600, 0.01);
    CHECK(!strcmp(rep.set_status, "CONFIRMED") && !strcmp(rep.standin_status, "UNCONFIRMED"));
    CHECK(strstr(rep.verdict, "exceeds the escape speed") != NULL);
    CHECK(strstr(rep.verdict, "stays below the escape speed") != NULL);
    CHECK(strstr(rep.verdict, "for every grain size") != NULL);
    CHECK(strstr(rep.verdict, "ba99-basalt") && strstr(rep.verdict, "jutzi2010-porous"));
    CHECK(strstr(rep.verdict, "extrapolation") == NULL);

    /* Eros, with a fitted rise law and a fraction law added. */
    opt.n_laws = 2;
    opt.laws[0] = (struct seismic_rise_law){.kind = SEISMIC_RISE_POWER, .coeff = 0.114,
                                            .exponent = 0.5};
    opt.laws[1] = (struct seismic_rise_law){.kind = SEISMIC_RISE_FRACTION, .fraction = 0.04};
    CHECK(seismic_report_compute(eros, set, &sets, &cases, &opt, &rep, &err) == SEISMIC_OK);
    printf("verdict (Eros): %s\n", rep.verdict);
    CHECK_REL(rep.escape_speed, 971.0, 0.005);
    CHECK_REL(rep.impacts[0].v_s, 147.0, 0.01);
    CHECK_REL(rep.impacts[1].v_s, 190.0, 0.01);
    CHECK(rep.impacts[0].escape_ratio < 1 && rep.impacts[1].escape_ratio < 1);
    CHECK(strstr(rep.verdict, "exceeds the escape speed") == NULL);
    /* 2 M14 cases + 1 power law at 1 depth + fraction law x 2 impacts at 1 depth. */
    CHECK(rep.n_rise == 5);
    CHECK_REL(rep.rise[0].time, 92 * 60, 0.01);
    CHECK_REL(rep.rise[1].time, 15.3 * 3600, 0.01);
    CHECK_REL(rep.rise[2].speed, 0.114 * sqrt(rep.gravity), 1e-14);
    CHECK_REL(rep.rise[2].time, 5.5e5 / (0.114 * sqrt(rep.gravity)), 1e-14);
    CHECK_REL(rep.rise[3].speed, 0.04 * rep.impacts[0].v_s, 1e-14);
    CHECK_REL(rep.rise[4].speed, 0.04 * rep.impacts[1].v_s, 1e-14);

    /* A grain too coarse for the shaking: 1 km boulders on Itokawa fall short. */
    seismic_report_options_init(&opt);
    opt.n_grains = 2;
    opt.grains[0] = 1.0;
    opt.grains[1] = 1e5;
    CHECK(seismic_report_compute(ito, set, &sets, &cases, &opt, &rep, &err) == SEISMIC_OK);
    CHECK(rep.impacts[1].margin_grain[1] < 1);
    CHECK(strstr(rep.verdict, "only for d_s = 1 cm") != NULL);
    printf("verdict (Itokawa, 1 km grains): %s\n", rep.verdict);

    /* The Moon is far beyond the fitted target sizes: the verdict says so. */
    const struct seismic_body *moon = NULL;
    CHECK(seismic_bodies_find(&bodies, "moon", &moon, &err) == SEISMIC_OK);
    seismic_report_options_init(&opt);
    CHECK(moon && seismic_report_compute(moon, set, &sets, &cases, &opt, &rep, &err) == SEISMIC_OK);
    CHECK(strstr(rep.verdict, "extrapolations") != NULL);
    /* No M14 estimate and no rise law: the four reference speeds at 100 m. */
    CHECK(rep.n_rise == 4 && rep.rise[0].depth == 1e4 && rep.rise[0].speed == 0.1 &&
          rep.rise[3].speed == 100.0 && rep.rise[0].quoted == 0);

    /* The report's number formatting (3 significant digits, unit by magnitude). */
    char buf[32];
    seismic_format_speed(971.035, buf, sizeof buf);
    CHECK(!strcmp(buf, "9.71 m/s"));
    seismic_format_speed(16.4569, buf, sizeof buf);
    CHECK(!strcmp(buf, "16.5 cm/s"));
    seismic_format_speed(1.12e6, buf, sizeof buf);
    CHECK(!strcmp(buf, "11.2 km/s"));
    seismic_format_length(5.5e5, buf, sizeof buf);
    CHECK(!strcmp(buf, "5.5 km"));
    seismic_format_length(3.47e8, buf, sizeof buf);
    CHECK(!strcmp(buf, "3470 km"));
    seismic_format_time(5500, buf, sizeof buf);
    CHECK(!strcmp(buf, "91.7 min"));
    seismic_format_time(1e4, buf, sizeof buf);
    CHECK(!strcmp(buf, "2.78 h"));

    /* Nonsense options. */
    seismic_report_options_init(&opt);
    opt.eta = 2;
    CHECK(seismic_report_compute(ito, set, &sets, &cases, &opt, &rep, &err) ==
          SEISMIC_ERR_INVALID);
    seismic_report_options_init(&opt);
    opt.grains[0] = -1;
    CHECK(seismic_report_compute(ito, set, &sets, &cases, &opt, &rep, &err) ==
          SEISMIC_ERR_INVALID);
    seismic_report_options_init(&opt);
    const struct seismic_threshold_set *jp = seismic_threshold_sets_get(&sets, "jutzi2010-porous");
    CHECK(jp && seismic_report_compute(ito, jp, &sets, &cases, &opt, &rep, &err) ==
                    SEISMIC_ERR_NO_CONSTANTS);

    seismic_bodies_free(&bodies);
    seismic_threshold_sets_free(&sets);
    seismic_rise_cases_free(&cases);
    return test_exit();
}
