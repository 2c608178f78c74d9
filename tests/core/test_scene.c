/* SPDX-License-Identifier: MIT
 * Scene files: every scene in data/scenes loads and validates; the INI text written for the
 * /parameters group reads back to the same scene; M14's derived numbers come out of the
 * default (A = 1 cm, omega = 93.915 rad/s, k_n = 2.261947e9, dt = 1.851201e-6); and malformed
 * scenes are refused with a message naming the file, the line and the key — 26 cases, plus one
 * file with several problems that must all be reported at once. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dem.h"
#include "test.h"

struct bad_case {
    const char *text, *want1, *want2;
};

static const struct bad_case bad[] = {
    {"[container]\nkind = sphere\n", "bad.ini:2: [container] kind", "not one of cylinder"},
    {"[particles]\ncolour = red\n", "bad.ini:2: [particles] colour", "unknown key"},
    {"[partcles]\ncount = 5\n", "bad.ini:2: [partcles]", "unknown section"},
    {"[container]\nradius = -1\n", "bad.ini:2: [container] radius", "out of range"},
    {"[material]\neps_n = 0\n", "bad.ini:2: [material] eps_n", "out of range (0, 1]"},
    {"[material]\n\neps_n = 1.5\n", "bad.ini:3: [material] eps_n", "out of range"},
    {"[wall_material]\nmu_s = -0.1\n", "bad.ini:2: [wall_material] mu_s", "out of range"},
    {"[particles]\ncount = 1.5\n", "bad.ini:2: [particles] count", "whole number"},
    {"[particles]\ncount = many\n", "bad.ini:2: [particles] count", "whole number"},
    {"[particles]\ndiameter = 0\n", "bad.ini:2: [particles] diameter", "out of range"},
    {"seed = 3\n", "bad.ini:1: []", "outside any section"},
    {"[scene]\nseed = 3\nseed = 4\n", "bad.ini:3: [scene] seed", "given twice (first on line 2)"},
    {"[shaking]\namplitude = 1\namplitude_ratio = 1\n", "bad.ini:2: [shaking] amplitude",
     "either amplitude or amplitude_ratio"},
    {"[container]\nradius = 1\n", "bad.ini:2: [container] radius", "cannot fit a cylinder"},
    {"[pour]\nz_min = 50\nz_max = 40\n", "bad.ini:3: [pour] z_max", "must be above z_min"},
    {"[particles]\ncount = 100000\n", "bad.ini:2: [particles] count",
     "cannot be placed without overlap"},
    {"[numerics]\ndt = 1e-3\n", "bad.ini:2: [numerics] dt", "above the stability bound"},
    {"[gravity]\nkind = body\n", "bad.ini:2: [gravity] body", "needs a body name"},
    {"[gravity]\nvector = 0 0\n", "bad.ini:2: [gravity] vector", "three numbers"},
    {"[gravity]\nkind = schedule\nschedule = 0 0 0 0\n", "bad.ini:3: [gravity] schedule",
     "segment 1"},
    {"[stop]\non_surface = maybe\n", "bad.ini:2: [stop] on_surface", "true or false"},
    {"[scene]\njust some words\n", "bad.ini:2:", "syntax error"},
    {"[intruder]\ncount = 2\n", "bad.ini:2: [intruder] count", "out of range [0, 1]"},
    {"[particles]\ndiameter_sigma = 0.5\n", "bad.ini:2: [particles] diameter_sigma",
     "at most a quarter"},
    {"[gravity]\nkind = jolt-random\non_min = 0.3\non_max = 0.1\n", "bad.ini:4: [gravity] on_max",
     "must be >= on_min"},
    {"[numerics]\nk_n = soft\n", "bad.ini:2: [numerics] k_n", "a number or 'auto'"},
};

static int n_lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

int main(void)
{
    struct dem_error err = {0};
    struct dem_scene s;

    /* every scene in data/scenes */
    DIR *d = opendir(REGOLITH_SCENES);
    CHECK(d != NULL);
    int n_scenes = 0;
    struct dirent *e;
    while (d && (e = readdir(d))) {
        size_t len = strlen(e->d_name);
        if (len < 5 || strcmp(e->d_name + len - 4, ".ini"))
            continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", REGOLITH_SCENES, e->d_name);
        enum dem_status st = dem_scene_load(&s, path, &err);
        if (st)
            printf("%s", err.message);
        CHECK(st == DEM_OK);
        CHECK(dem_scene_validate(&s, path, &err) == DEM_OK);
        /* the formatted text reads back to the same scene */
        static char text[16384], text2[16384];
        dem_scene_format(&s, text, sizeof text);
        struct dem_scene s2;
        CHECK(dem_scene_load_string(&s2, text, path, &err) == DEM_OK);
        dem_scene_format(&s2, text2, sizeof text2);
        CHECK(strcmp(text, text2) == 0);
        n_scenes++;
    }
    if (d)
        closedir(d);
    printf("%d scenes load and validate\n", n_scenes);
    CHECK(n_scenes >= 9);

    /* M14's derived numbers from the default scene */
    char path[1024];
    snprintf(path, sizeof path, "%s/default.ini", REGOLITH_SCENES);
    CHECK(dem_scene_load(&s, path, &err) == DEM_OK);
    struct dem_scene_derived dv;
    CHECK(dem_scene_derive(&s, dem_scene_gravity_magnitude(&s), &dv, &err) == DEM_OK);
    CHECK_REL(dv.amplitude, 1.0, 1e-15);
    CHECK_REL(dv.omega, 93.9148550549912, 1e-12);
    CHECK_REL(dv.k_n, 2.261947e9, 5e-7);
    CHECK_REL(dv.dt, 1.851201e-6, 5e-7);
    CHECK(s.particles.count == 1800 && s.intruder.count == 1);

    /* malformed scenes */
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        enum dem_status st = dem_scene_load_string(&s, bad[i].text, "bad.ini", &err);
        int ok = st == DEM_ERR_INVALID && strstr(err.message, bad[i].want1) &&
                 strstr(err.message, bad[i].want2);
        CHECK(ok);
        if (!ok)
            printf("case %zu: got '%s', want '%s' ... '%s'\n", i, err.message, bad[i].want1,
                   bad[i].want2);
    }
    printf("%zu malformed scenes refused with file, line and key\n", sizeof bad / sizeof bad[0]);

    /* several problems at once: all reported */
    const char *many = "[container]\nradius = -2\n[material]\nmu_r = -1\nbogus = 1\n"
                       "[particles]\ncount = x\n";
    CHECK(dem_scene_load_string(&s, many, "many.ini", &err) == DEM_ERR_INVALID);
    CHECK(n_lines(err.message) == 4);
    CHECK(strstr(err.message, "many.ini:2:") && strstr(err.message, "many.ini:4:") &&
          strstr(err.message, "many.ini:5:") && strstr(err.message, "many.ini:7:"));
    printf("all at once:\n%s", err.message);

    /* an unreadable file */
    CHECK(dem_scene_load(&s, "/nonexistent/scene.ini", &err) == DEM_ERR_IO);
    CHECK(strstr(err.message, "/nonexistent/scene.ini: cannot read") != NULL);
    return test_exit();
}
