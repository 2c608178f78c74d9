/* SPDX-License-Identifier: MIT
 * The local surfacing rule ([stop] surface_rule = local, issue 14): on constructed beds whose
 * answer is known, the run's first observation (taken before any step) gives h_loc = the
 * third-highest small-sphere top within r_l + d_s of the intruder's axis (fewer than three:
 * the lowest of them; none: 0) and surfaced = z_l > h_loc; spheres outside the column are
 * ignored however high. With the default rule (median) nothing changes: local_surface_z is NAN
 * and surfaced is z_l > 2 median z_s. The run file carries /observables/local_surface_z only
 * with the local rule, and a checkpoint carries it across a resume. The scene text omits the
 * key at its default (so older scene texts and sweep run ids are unchanged). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "dem.h"
#include "test.h"

static const char base[] = "[scene]\nname = surface\n"
                           "[container]\nkind = cylinder\nradius = 10\n"
                           "[particles]\ncount = 20\n"
                           "[output]\nsnapshot_every = 0\ncheckpoint_minutes = 0\n";

struct sph {
    double x, y, z;
};

static void clean(const char *dir, const char *out)
{
    char junk[320];
    const char *sfx[] = {"", ".ckpt", ".ckpt.prev", ".snapshots"};
    for (int k = 0; k < 4; k++) {
        snprintf(junk, sizeof junk, "%s%s", out, sfx[k]);
        remove(junk);
    }
    snprintf(junk, sizeof junk, "%s/run.xdmf", dir);
    remove(junk);
    rmdir(dir);
}

/* A run over the intruder (0, 0, zl) and small spheres (radius 0.5) at p[0..n-1]; returns its
 * first observation (taken before any step). With has_ds non-NULL (the bed must then not
 * overlap) the run is executed for two steps and *has_ds says whether its file has
 * /observables/local_surface_z; with resume, the first observation must come back from a
 * checkpoint bit for bit. */
static struct dem_observation observe(const char *rule, double zl, const struct sph *p, size_t n,
                                      int *has_ds, int resume)
{
    struct dem_observation o0;
    memset(&o0, 0, sizeof o0);
    o0.local_surface_z = -999;
    char text[1024];
    snprintf(text, sizeof text, "%s[stop]\nsurface_rule = %s\n", base, rule);
    struct dem_scene s;
    struct dem_error err = {0};
    CHECK(dem_scene_load_string(&s, text, "surface", &err) == DEM_OK);
    double a_g = dem_scene_gravity_magnitude(&s);
    struct dem_scene_derived dg;
    CHECK(dem_scene_derive(&s, a_g, &dg, NULL) == DEM_OK);
    struct dem_scene_derived d;
    struct dem_config cfg;
    CHECK(dem_scene_derive(&s, a_g, &d, &err) == DEM_OK);
    CHECK(dem_scene_config(&s, &d, &cfg, &err) == DEM_OK);
    struct dem_world *w = dem_world_create(n + 1);
    CHECK(dem_world_configure(w, &cfg) == DEM_OK);
    struct dem_particle in = {.x = {0, 0, zl}, .radius = 1.5, .mass = 38.17,
                              .tags = DEM_TAG_INTRUDER, .layer = -1};
    CHECK(dem_world_add_particle(w, &in) == DEM_OK);
    for (size_t i = 0; i < n; i++) {
        struct dem_particle q = {.x = {p[i].x, p[i].y, p[i].z}, .radius = 0.5, .mass = 1.41,
                                 .layer = 0};
        CHECK(dem_world_add_particle(w, &q) == DEM_OK);
    }
    CHECK(dem_world_start(w, 0) == DEM_OK);
    char dir[] = "/tmp/regolith-surface-XXXXXX";
    if (!mkdtemp(dir))
        return o0;
    char out[256], ck[300];
    snprintf(out, sizeof out, "%s/run.h5", dir);
    snprintf(ck, sizeof ck, "%s.ckpt", out);
    struct dem_run_options ro = {.output = out, .checkpoint_minutes = -1, .steps = 2};
    struct dem_run *r = NULL;
    CHECK(dem_run_create(&r, &s, &dg, w, &ro, &err) == DEM_OK);
    if (!r) {
        clean(dir, out);
        return o0;
    }
    size_t nobs = 0;
    const struct dem_observation *obs = dem_run_observations(r, &nobs);
    CHECK(nobs == 1);
    o0 = obs[0];
    if (resume) { /* the checkpoint carries local_surface_z */
        CHECK(dem_run_checkpoint(r) == DEM_OK);
        dem_run_free(r);
        r = NULL;
        struct dem_run_options rr = {.checkpoint_minutes = -1};
        CHECK(dem_run_resume(&r, ck, &rr, &err) == DEM_OK);
        if (r) {
            obs = dem_run_observations(r, &nobs);
            CHECK(nobs == 1);
            CHECK(memcmp(&obs[0].local_surface_z, &o0.local_surface_z, sizeof(double)) == 0);
        }
    }
    if (r && has_ds) {
        enum dem_status st = dem_run_execute(r);
        if (st)
            printf("run: %s\n", dem_run_error(r));
        CHECK(st == DEM_OK);
        hid_t f = H5Fopen(out, H5F_ACC_RDONLY, H5P_DEFAULT);
        CHECK(f >= 0);
        *has_ds = f >= 0 && H5Lexists(f, "/observables/local_surface_z", H5P_DEFAULT) > 0;
        if (f >= 0)
            H5Fclose(f);
    }
    dem_run_free(r);
    clean(dir, out);
    return o0;
}

int main(void)
{
    /* the column of an intruder of radius 1.5 at (0, 0, 5) with d_s = 1: horizontal distance
     * <= 2.5; no two spheres overlap */
    const struct sph bed[] = {
        {2.2, 0, 3},  {-2.2, 0, 4},  {0, -2.2, 5},          /* beside the intruder: tops 3.5-5.5 */
        {0, 2.4, 9},                                        /* at the column's edge: top 9.5 */
        {0, 0, 12},                                         /* straight above: top 12.5 */
        {0.5, 1, 10.2},                                     /* top 10.7 */
        {2.6, 0, 30}, {-1.8, 1.8, 25},                      /* outside (2.6, 2.55): ignored */
        {5, 5, 1},    {-5, 3, 1},    {3, -6, 1},   {6, 0, 1}, /* the rest of the bed */
    };
    const size_t nb = sizeof bed / sizeof bed[0];
    int has = -1;
    struct dem_observation o = observe("local", 5, bed, nb, &has, 1);
    printf("local rule, buried intruder: h_loc = %.17g, surfaced = %g\n", o.local_surface_z,
           o.surfaced);
    CHECK_ABS(o.local_surface_z, 9.5, 1e-12); /* 12.5, 10.7, then 9.5 */
    CHECK(o.surfaced == 0);
    CHECK(has == 1);
    o = observe("local", 9.6, bed, nb, NULL, 0); /* the intruder's centre just above it */
    CHECK_ABS(o.local_surface_z, 9.5, 1e-12);
    CHECK(o.surfaced == 1);
    o = observe("local", 9.4, bed, nb, NULL, 0);
    CHECK(o.surfaced == 0);
    /* the median rule on the same bed: 2 median z_s = 2 x (4 + 5)/2 = 9 > 5, not surfaced,
     * and no local height, no dataset; at z_l = 9.4 it has surfaced (the two rules differ) */
    o = observe("median", 5, bed, nb, &has, 0);
    CHECK(isnan(o.local_surface_z));
    CHECK_ABS(o.median_small_z, 4.5, 1e-12);
    CHECK(o.surfaced == 0);
    CHECK(has == 0);
    o = observe("median", 9.4, bed, nb, NULL, 0);
    CHECK(o.surfaced == 1);
    /* a heap beside the column does not count: with only two spheres in the column, the lower
     * of their tops (4.5) */
    const struct sph two[] = {{2.2, 0, 4}, {0, 0, 12}, {3, 0, 40}, {0, 3, 41}, {4, 4, 42}};
    o = observe("local", 4.4, two, 5, NULL, 0);
    CHECK_ABS(o.local_surface_z, 4.5, 1e-12);
    CHECK(o.surfaced == 0);
    o = observe("local", 4.6, two, 5, NULL, 0);
    CHECK(o.surfaced == 1);
    /* an empty column: h_loc = 0, surfaced (nothing above or beside the intruder) */
    const struct sph none[] = {{4, 0, 1}, {0, -4, 1}, {-4, 0, 30}};
    o = observe("local", 1.5, none, 3, NULL, 0);
    CHECK(o.local_surface_z == 0);
    CHECK(o.surfaced == 1);

    /* the scene text: the key only when not the default */
    struct dem_scene s;
    char text[16384];
    struct dem_error err = {0};
    CHECK(dem_scene_load_string(&s, base, "surface", &err) == DEM_OK);
    dem_scene_format(&s, text, sizeof text);
    CHECK(!strstr(text, "surface_rule"));
    s.stop.surface_rule = DEM_SURFACE_LOCAL;
    dem_scene_format(&s, text, sizeof text);
    CHECK(strstr(text, "surface_rule = local\n") != NULL);
    struct dem_scene back;
    CHECK(dem_scene_load_string(&back, text, "formatted", &err) == DEM_OK);
    CHECK(back.stop.surface_rule == DEM_SURFACE_LOCAL);
    CHECK(dem_scene_load_string(&back, "[stop]\nsurface_rule = top\n", "bad", &err) ==
          DEM_ERR_INVALID);
    printf("bad rule: %s\n", err.message);
    CHECK(strstr(err.message, "surface_rule") != NULL);
    return test_exit();
}
