/* SPDX-License-Identifier: MIT
 * The build and the stiffness helper:
 *  - -ffp-contract=off is in force (a fused multiply-add would change the probe's result);
 *  - M14's k_n = 2.261947e9 g s^-2 and dt = 1.851201e-6 s come out of the helper to 7 digits
 *    (physics.md sec. 7);
 *  - a world whose dt is above its stiffest, lightest pair's stability bound is refused with
 *    both numbers in the message;
 *  - every status code has a description. */
#include <math.h>
#include <string.h>

#include "dem.h"
#include "test.h"

static int build_world(double dt, char *msg, size_t len)
{
    struct dem_config cfg;
    dem_config_init(&cfg);
    double k, dt0;
    dem_stiffness_rule(0.5, 2.7, 200, 0.01, 30, &k, &dt0);
    cfg.materials[0].k_n = k;
    cfg.dt = dt;
    struct dem_world *w = dem_world_create(2);
    CHECK(w != NULL);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    double m = 4.0 / 3.0 * M_PI * 0.125 * 2.7;
    struct dem_particle a = {.x = {0, 0, 0}, .radius = 0.5, .mass = m, .layer = -1};
    struct dem_particle b = {.x = {2, 0, 0}, .radius = 0.5, .mass = m, .layer = -1};
    CHECK(dem_world_add_particle(w, &a) == DEM_OK);
    CHECK(dem_world_add_particle(w, &b) == DEM_OK);
    int s = dem_world_start(w, 0.0);
    snprintf(msg, len, "%s", dem_world_error(w));
    dem_world_free(w);
    return s;
}

int main(void)
{
    double a = 1.0 + ldexp(1.0, -30), b = 1.0 - ldexp(1.0, -30);
    double r = dem_build_fp_contract_probe(a, b, -1.0);
    CHECK(r == 0.0);
    MEASURE("fp contract probe (0 unfused, -2^-60 fused)", r, "");

    double k, dt;
    CHECK(dem_stiffness_rule(0.5, 2.7, 200.0, 0.01, 30.0, &k, &dt) == DEM_OK);
    CHECK_REL(k, 2.261947e9, 5e-7);
    CHECK_REL(dt, 1.851201e-6, 5e-7);
    MEASURE("k_n (M14 2.261947e9)", k, "g s^-2");
    MEASURE("dt (M14 1.851201e-6)", dt, "s");
    CHECK(dem_stiffness_rule(-0.5, 2.7, 200.0, 0.01, 30.0, &k, &dt) == DEM_ERR_INVALID);

    char msg[DEM_ERRLEN];
    CHECK(build_world(1.851201e-6, msg, sizeof msg) == DEM_OK);
    /* the bound for the default pair is about 2 (sqrt(1+xi^2) - xi)/w0 = 2.9e-5 s */
    CHECK(build_world(1e-4, msg, sizeof msg) == DEM_ERR_INVALID);
    CHECK(strstr(msg, "dt = 0.0001 s") != NULL);
    CHECK(strstr(msg, "stability bound") != NULL);
    printf("refused: %s\n", msg);

    for (int s = DEM_OK; s <= DEM_ERR_FORMAT; s++)
        CHECK(strlen(dem_status_str((enum dem_status)s)) > 0);
    return test_exit();
}
