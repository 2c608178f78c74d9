/* SPDX-License-Identifier: MIT
 * Hostile scene input (issue 11): whatever loads must read back identically through
 * dem_scene_format (every key, with hostile strings: inline-comment ';', '=', blanks, long
 * values, signed zeros, denormals, huge integers); lines longer than inih's buffer are an error
 * (a long comment is skipped whole, its tail never read as a key); NUL bytes, HDF5 files,
 * empty files, /dev/null and directories are refused; seeds are exact integers; non-finite
 * gravity schedules and out-of-range derived numbers (mass, k_n, dt, steps per cycle), skins and
 * pour grids are refused naming the key. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dem.h"
#include "test.h"

static struct dem_error err;

struct key_list {
    const char *section[128], *key[128];
    int n;
};

static int collect(void *ctx, const struct dem_scene_key *k)
{
    struct key_list *l = ctx;
    l->section[l->n] = k->section;
    l->key[l->n] = k->key;
    l->n++;
    return 0;
}

/* If text loads, its formatted text must load to the same scene, bit for bit. */
static int round_trip(const char *text, int *loaded)
{
    static struct dem_scene a, b;
    static char t1[32768], t2[32768];
    *loaded = 0;
    if (dem_scene_load_string(&a, text, "rt.ini", &err) != DEM_OK)
        return 1;
    *loaded = 1;
    dem_scene_format(&a, t1, sizeof t1);
    if (dem_scene_load_string(&b, t1, "rt2.ini", &err) != DEM_OK) {
        printf("loads but its formatted text does not:\n--- in\n%s--- out\n%s--- error\n%s", text,
               t1, err.message);
        return 0;
    }
    dem_scene_format(&b, t2, sizeof t2);
    if (strcmp(t1, t2) || memcmp(&a, &b, sizeof a)) {
        printf("round trip differs for:\n%s", text);
        return 0;
    }
    if (dem_scene_validate(&a, "rt.ini", &err) != DEM_OK) {
        printf("loads but does not validate:\n%s%s", text, err.message);
        return 0;
    }
    return 1;
}

static int refused(const char *text, const char *want1, const char *want2)
{
    struct dem_scene s;
    enum dem_status st = dem_scene_load_string(&s, text, "bad.ini", &err);
    int ok = st != DEM_OK && strstr(err.message, want1) && (!want2 || strstr(err.message, want2));
    if (!ok)
        printf("want '%s' ... '%s' for:\n%sgot (status %d):\n%s\n", want1, want2 ? want2 : "", text,
               (int)st, err.message);
    return ok;
}

int main(void)
{
    struct dem_scene s;
    struct key_list keys = {0};
    dem_scene_defaults(&s);
    dem_scene_each(&s, collect, &keys);
    CHECK(keys.n > 50);

    /* every key with hostile values: refused, or read back identically */
    char long_value[400];
    memset(long_value, 'x', sizeof long_value - 1);
    long_value[sizeof long_value - 1] = 0;
    char long_sched[400] = "";
    for (int i = 0; i < 20; i++)
        snprintf(long_sched + strlen(long_sched), sizeof long_sched - strlen(long_sched),
                 "%d 0 0 0 -980;", i);
    const char *hostile[] = {
        ";x", "=;x", ";0 0 0 0 -980", "x ;y", "x\t;y", "a=b", "a:b", "#x", "[x]", "x;y", "nan",
        "inf", "-inf", "-0", "+0", "0", "-0.0", "1e-320", "4.9e-324", "0x1p3", "0x1p-1074",
        "1e308", "1e309", "-1e308", "9007199254740993", "18000000000000000000",
        "18446744073709551615", "18446744073709551616", "-1", " 5", "1e4", "1e19", "auto",
        "AUTO", "true", "yes", "1", "1 2 3", "1 2 3 4", "0 0 -980", "0 0 0 0 -980",
        "0 0 0 0 -980;", "0 0 0 0 -980 ;1 0 0 0 -9", "0 0 0 0 -980;1 0 0 0 -490",
        "0 0 0 0 nan", "0 inf 0 0 -980", "moon", "cylinder", "jolt-random", "\xff\xfe",
        "\xc3\xa9t\xc3\xa9", "x\x7fy", long_value, long_value + 200, long_value + 230,
        long_sched, "1e-300", "1e300", "1e12", "2.5e-16", "0.1", "150.000000000000001",
    };
    int n_loaded = 0, n_cases = 0;
    static char text[4096];
    for (int k = 0; k < keys.n; k++) {
        for (size_t h = 0; h < sizeof hostile / sizeof hostile[0]; h++) {
            const char *extra = !strcmp(keys.key[k], "schedule") ? "kind = schedule\n"
                                : !strcmp(keys.key[k], "body") ? "kind = body\n" : "";
            snprintf(text, sizeof text, "[%s]\n%s%s = %s\n", keys.section[k], extra, keys.key[k],
                     hostile[h]);
            if (!strcmp(keys.section[k], "gravity") && !strcmp(keys.key[k], "kind"))
                snprintf(text, sizeof text, "[gravity]\nkind = %s\n", hostile[h]);
            int loaded;
            CHECK(round_trip(text, &loaded));
            n_loaded += loaded;
            n_cases++;
            /* and with '=' glued to the value, as the example */
            snprintf(text, sizeof text, "[%s]\n%s%s =%s\n", keys.section[k], extra, keys.key[k],
                     hostile[h]);
            CHECK(round_trip(text, &loaded));
            n_loaded += loaded;
            n_cases++;
        }
    }
    printf("%d hostile key = value cases, %d loaded and read back identically\n", n_cases,
           n_loaded);
    CHECK(n_loaded > 100);

    /* the two examples are refused at load */
    CHECK(refused("[gravity]\nkind = schedule\nschedule =;0 0 0 0 -980\n",
                  "bad.ini:3: [gravity] schedule", "comment"));
    CHECK(refused("[scene]\nname =;x\n", "bad.ini:2: [scene] name", "comment"));

    /* a long comment is skipped whole: its tail 'seed = 7' is not a key */
    char big[1024];
    snprintf(big, sizeof big, "[scene]\n# %0300d seed = 7\nname = long\n", 0);
    CHECK(dem_scene_load_string(&s, big, "long.ini", &err) == DEM_OK);
    CHECK(s.seed == 1);
    /* a long key line is an error naming file and line */
    snprintf(big, sizeof big, "[scene]\nname = %0250d\n", 0);
    CHECK(refused(big, "bad.ini:2: the line is 257 characters long", NULL));
    snprintf(big, sizeof big, "[stop]\ncycles = 1 %0300d\n[scene]\nseed = 7\n", 0);
    CHECK(refused(big, "bad.ini:2: the line is", NULL));
    CHECK(dem_scene_max_line() >= 80);

    /* seeds are exact integers */
    CHECK(dem_scene_load_string(&s, "[scene]\nseed = 9007199254740993\n", "seed.ini", &err) ==
          DEM_OK);
    CHECK(s.seed == 9007199254740993ull);
    CHECK(dem_scene_load_string(&s, "[scene]\nseed = 17999999999999999999\n", "seed.ini", &err) ==
          DEM_OK);
    CHECK(s.seed == 17999999999999999999ull);
    CHECK(dem_scene_load_string(&s, "[particles]\ncount = 1e3\n", "c.ini", &err) == DEM_OK);
    CHECK(s.particles.count == 1000);
    CHECK(refused("[scene]\nseed = 1e17\n", "[scene] seed", "whole number"));
    CHECK(refused("[scene]\nseed = -1\n", "[scene] seed", "whole number"));

    /* NUL bytes and HDF5 files */
    static const char with_nul[] = "[scene]\nna\0me = x\n";
    CHECK(dem_scene_load_buffer(&s, with_nul, sizeof with_nul - 1, "nul.ini", &err) != DEM_OK);
    CHECK(strstr(err.message, "nul.ini:2: a NUL byte") != NULL);
    static const char h5[] = "\211HDF\r\n\032\n\0\0\0\0";
    CHECK(dem_scene_load_buffer(&s, h5, sizeof h5 - 1, "run.h5", &err) != DEM_OK);
    CHECK(strstr(err.message, "run.h5: this is an HDF5 file") && strstr(err.message, "--bed") &&
          strstr(err.message, "--resume"));

    /* a directory, /dev/null, an empty file, a file of comments */
    CHECK(dem_scene_load(&s, REGOLITH_SCENES, &err) != DEM_OK);
    CHECK(strstr(err.message, "directory") != NULL);
    CHECK(dem_scene_load(&s, "/dev/null", &err) != DEM_OK);
    CHECK(strstr(err.message, "/dev/null: the file is empty") != NULL);
    char path[] = "/tmp/regolith-empty-XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    CHECK(dem_scene_load(&s, path, &err) != DEM_OK);
    CHECK(strstr(err.message, "empty") != NULL);
    CHECK(write(fd, "# only\n\n; comments\n", 19) == 19);
    CHECK(dem_scene_load(&s, path, &err) != DEM_OK);
    CHECK(strstr(err.message, "no section or key") != NULL);
    close(fd);
    remove(path);

    /* non-finite gravity schedules */
    CHECK(refused("[gravity]\nkind = schedule\nschedule = 0 0 0 0 nan\n",
                  "bad.ini:3: [gravity] schedule", "finite"));
    CHECK(refused("[gravity]\nkind = schedule\nschedule = 0 0 0 0 -980; 1 inf 0 0 -9\n",
                  "bad.ini:3: [gravity] schedule", "segment 2"));
    CHECK(refused("[gravity]\nkind = schedule\nschedule = 0 0 inf 0 -980\n",
                  "bad.ini:3: [gravity] schedule", "finite"));
    CHECK(refused("[gravity]\nkind = schedule\nschedule = 0 0 0 0 0; 1 0 0 0 -980\n",
                  "bad.ini:3: [gravity] schedule", "first segment"));
    CHECK(refused("[gravity]\nkind = schedule\nschedule = 0 0 0 0 -1e200\n",
                  "bad.ini:3: [gravity] schedule", "first segment"));
    /* and the engine itself refuses them (dem_gravity_validate via dem_world_configure) */
    for (int c = 0; c < 2; c++) {
        struct dem_config cfg;
        dem_config_init(&cfg);
        cfg.gravity = (struct dem_gravity){.kind = DEM_GRAVITY_SCHEDULE, .n_segments = 1};
        cfg.gravity.segments[0].g[2] = c ? -980 : NAN;
        cfg.gravity.segments[0].ramp = c ? INFINITY : 0;
        struct dem_world *w = dem_world_create(4);
        CHECK(w && dem_world_configure(w, &cfg) == DEM_ERR_INVALID);
        dem_world_free(w);
    }

    /* derived numbers and sizes, naming the key */
    CHECK(refused("[particles]\ndiameter = 1e-300\n", "bad.ini:2: [particles] diameter", "mass"));
    CHECK(refused("[numerics]\ndt = 1e-300\n", "bad.ini:2: [numerics] dt", "steps"));
    CHECK(refused("[numerics]\nk_n = 1e300\n", "bad.ini:2: [numerics] k_n", "steps"));
    CHECK(refused("[numerics]\nv_max = 1e200\n", "bad.ini:2: [numerics] v_max", "k_n"));
    CHECK(refused("[numerics]\nskin = 1e12\n", "bad.ini:2: [numerics] skin", "diameter"));
    CHECK(refused("[container]\nradius = 1e12\n", "bad.ini:2: [container] radius",
                  "too large"));
    CHECK(refused("[container]\nkind = box\nsize_y = 1e9\n", "bad.ini:3: [container] size_y",
                  "too large"));
    CHECK(refused("[pour]\nz_max = 1e12\n", "bad.ini:2: [pour] z_max", "too large"));
    CHECK(refused("[stop]\ncycles = 1e300\n", "bad.ini:2: [stop] cycles", "steps"));
    CHECK(refused("[gravity]\nvector = 0 0 -1e200\n", "bad.ini:2: [gravity] vector",
                  "overflows"));
    struct dem_scene_derived dv;
    dem_scene_defaults(&s);
    s.numerics.dt = 1e-300;
    CHECK(dem_scene_derive(&s, 980, &dv, &err) != DEM_OK);
    dem_scene_defaults(&s);
    s.particles.diameter = 1e-300;
    CHECK(dem_scene_derive(&s, 980, &dv, &err) != DEM_OK);

    /* a signed zero given for an 'auto' key reads back as itself */
    int loaded;
    CHECK(round_trip("[shaking]\namplitude = -0\n", &loaded) && loaded);
    return test_exit();
}
