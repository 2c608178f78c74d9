/* SPDX-License-Identifier: MIT
 * seismic bodies: data/bodies.csv loads, M14's escape speeds (16.5 cm/s Itokawa, 9.71 m/s Eros,
 * M14 §3.5) are reproduced to 0.5 % with R = (a+b+c)/6, the surface gravities match the table
 * of shared/reference/data/asteroids.csv, user bodies parse, and bad input is refused. */
#include <string.h>

#include "seismic.h"
#include "test.h"

static const struct seismic_body *get(const struct seismic_bodies *t, const char *name)
{
    const struct seismic_body *b = NULL;
    struct dem_error err = {0};
    if (seismic_bodies_find(t, name, &b, &err) != SEISMIC_OK) {
        fprintf(stderr, "%s\n", err.message);
        return NULL;
    }
    return b;
}

int main(void)
{
    struct seismic_bodies t = {0};
    struct dem_error err = {0};
    enum seismic_status st = seismic_bodies_load(&t, SEISMIC_TEST_DATA "/bodies.csv", &err);
    CHECK(st == SEISMIC_OK);
    if (st != SEISMIC_OK) {
        fprintf(stderr, "%s\n", err.message);
        return test_exit();
    }
    CHECK(t.n_bodies == 6);
    const char *names[] = {"itokawa", "eros", "moon", "ceres", "sylvia", "earth"};
    for (size_t i = 0; i < 6; i++)
        CHECK(get(&t, names[i]) != NULL);

    /* Escape speeds, M14 §3.5: ~16.5 cm/s and ~9.71 m/s, to 0.5 %. */
    const struct seismic_body *ito = get(&t, "Itokawa"), *eros = get(&t, "433 Eros");
    CHECK(ito && eros);
    if (!ito || !eros)
        return test_exit();
    double v_ito = seismic_body_escape_speed(ito), v_eros = seismic_body_escape_speed(eros);
    MEASURE("v_esc Itokawa", v_ito, "cm/s");
    MEASURE("v_esc Eros", v_eros, "cm/s");
    MEASURE("v_esc Itokawa rel err vs 16.5", fabs(v_ito / 16.5 - 1), "");
    MEASURE("v_esc Eros rel err vs 971", fabs(v_eros / 971.0 - 1), "");
    CHECK_REL(v_ito, 16.5, 0.005);
    CHECK_REL(v_eros, 971.0, 0.005);
    CHECK_REL(seismic_body_radius(ito), 17300.0, 1e-12);
    CHECK_REL(seismic_body_radius(eros), 946666.6666666666, 1e-12);

    /* The ellipsoid's volume-equivalent radius (abc)^(1/3)/2 gives a larger v_esc (asteroids.csv
     * lists 16.92 cm/s and 10.3 m/s with the shape-model volumes; the ellipsoid is smaller). */
    struct seismic_body alt = *ito;
    alt.rule = SEISMIC_RADIUS_VOLUME_EQUIVALENT;
    double r_eq = 0.5 * cbrt(53500.0 * 29400.0 * 20900.0);
    CHECK_REL(seismic_body_radius(&alt), r_eq, 1e-14);
    CHECK_REL(seismic_body_escape_speed(&alt), sqrt(2 * 6.6743e-8 * 3.51e13 / r_eq), 1e-14);
    CHECK(seismic_body_escape_speed(&alt) > 16.92 && seismic_body_escape_speed(&alt) < 17.2);

    /* Surface gravities against asteroids.csv (g_surface_cm_s2_Rmean, or the given radius). */
    struct {
        const char *key;
        double g, rtol;
    } table[] = {
        {"itokawa", 7.83e-3, 0.005}, /* 7.83e-3 cm/s^2 (R_mean) */
        {"eros", 0.498, 0.005},      /* 0.498 cm/s^2 (R_mean) */
        {"moon", 162.0, 0.005},      /* 1.62 m/s^2 */
        {"sylvia", 4.8, 0.01},       /* GM/R^2 with D = 286 km, quoted to 2 digits */
        {"earth", 980.0, 0.005},     /* M14's g = 980 cm/s^2 (GM/R^2 = 982) */
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        const struct seismic_body *b = get(&t, table[i].key);
        CHECK(b != NULL);
        if (!b)
            continue;
        double g = seismic_body_gravity(b);
        printf("measure: g %s = %.6g cm/s^2 (table %.4g, rel err %.2g)\n", table[i].key, g,
               table[i].g, fabs(g / table[i].g - 1));
        CHECK_REL(g, table[i].g, table[i].rtol);
    }
    const struct seismic_body *ceres = get(&t, "ceres");
    CHECK(ceres && seismic_body_gravity(ceres) >= 27.0 && seismic_body_gravity(ceres) <= 28.5);
    /* Table's density vs mass/volume: Itokawa 1.90 with V = 0.0184 km^3 (ellipsoid 0.01721). */
    CHECK_REL(seismic_body_volume(eros), 3.1415926535 / 6 * 3.44e6 * 1.12e6 * 1.12e6, 1e-9);

    /* The optional note column: Itokawa's says where M14's text disagrees with its gravity. */
    CHECK(strstr(ito->note, "seismic/README.md, section Quoted numbers") != NULL); /* a citation a reader can open */
    CHECK(get(&t, "moon") && get(&t, "moon")->note[0] == '\0');

    /* Unknown body: the message lists the known ones. */
    const struct seismic_body *none = NULL;
    st = seismic_bodies_find(&t, "vesta", &none, &err);
    CHECK(st == SEISMIC_ERR_NOT_FOUND);
    CHECK(strstr(err.message, "vesta") && strstr(err.message, "itokawa") &&
          strstr(err.message, "earth"));
    printf("message: %s\n", err.message);

    /* A user body: Dimorphos-like, density given, mass derived from the ellipsoid volume. */
    struct seismic_body u;
    st = seismic_body_parse("name=Dimorphos,a_m=177,b_m=174,c_m=116,density_g_cm3=2.4", &u, &err);
    CHECK(st == SEISMIC_OK);
    CHECK(!strcmp(u.key, "dimorphos"));
    CHECK(u.rule == SEISMIC_RADIUS_MEAN_SEMIAXES);
    CHECK_REL(u.mass, 2.4 * 3.14159265358979 / 6 * 17700 * 17400 * 11600, 1e-9);
    CHECK_REL(seismic_body_radius(&u), (17700 + 17400 + 11600) / 6.0, 1e-12);
    CHECK(seismic_bodies_add(&t, &u, &err) == SEISMIC_OK);
    CHECK(get(&t, "dimorphos") != NULL);
    CHECK(seismic_bodies_add(&t, &u, &err) == SEISMIC_ERR_INVALID); /* defined twice */

    /* Same Itokawa given by hand reproduces the table's numbers. */
    st = seismic_body_parse("name=ito2,a_m=535,b_m=294,c_m=209,mass_kg=3.51e10", &u, &err);
    CHECK(st == SEISMIC_OK);
    CHECK_REL(seismic_body_escape_speed(&u), v_ito, 1e-12);
    CHECK_REL(u.density, 3.51e13 / (3.14159265358979 / 6 * 53500 * 29400 * 20900), 1e-9);
    st = seismic_body_parse("name=ball,radius_km=1,mass_kg=1e13", &u, &err);
    CHECK(st == SEISMIC_OK && u.rule == SEISMIC_RADIUS_GIVEN && u.radius == 1e5);

    /* Nonsense: negative sizes, missing pieces, unknown keys, junk numbers. */
    const char *bad[] = {
        "name=x,radius_m=-5,mass_kg=1e10",     "name=x,a_m=1,b_m=2,mass_kg=1",
        "name=x,mass_kg=1e10",                 "name=x,radius_m=10",
        "radius_m=10,mass_kg=1",               "name=x,radius_m=10,mass_kg=1,colour=red",
        "name=x,radius_m=1e1x,mass_kg=1",      "name=x,radius_m=10,mass_kg=0",
        "name=x,radius_m=10,radius_m=11,mass_kg=1", "name=x,radius_m=10,mass_kg=1,rule=mean",
        "name=x,radius_m=10,mass_kg=1,rule=mean_semiaxes", "name=x,radius",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err.message[0] = '\0';
        st = seismic_body_parse(bad[i], &u, &err);
        CHECK(st != SEISMIC_OK);
        CHECK(err.message[0] != '\0');
        printf("refused '%s': %s\n", bad[i], err.message);
    }
    struct seismic_body neg = *ito;
    neg.a = -1;
    CHECK(seismic_body_validate(&neg, &err) == SEISMIC_ERR_INVALID);
    neg = *ito;
    neg.density = 0;
    CHECK(seismic_body_validate(&neg, &err) == SEISMIC_ERR_INVALID);
    neg = *ito;
    neg.mass = NAN;
    CHECK(seismic_body_validate(&neg, &err) == SEISMIC_ERR_INVALID);

    seismic_bodies_free(&t);
    seismic_bodies_free(&t); /* a freed table is a no-op */
    return test_exit();
}
