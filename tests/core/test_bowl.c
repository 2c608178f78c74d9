/* SPDX-License-Identifier: MIT
 * The bowl keeps its bed (issue 14): the spherical cap continued above its rim by a vertical
 * cylinder of the rim's radius (contact_law.h, dem_law_bowl_distance).
 *  1. Analytic wall distances and normals: in the cap, on the seam, in the cylinder far above
 *     the rim, under the lip of a bowl deeper than a hemisphere (the rim circle is nearest), in
 *     the crease of a shallower one (the nearer piece), out of reach; the distance is
 *     continuous across the seam of the hemisphere.
 *  2. A short shaken run in a small hemispherical bowl at Gamma~ = 9 whose bed is thrown above
 *     the rim: before the cylinder it died ("overlaps wall 0 by 1.18 of its radius") after
 *     ~3 cycles; now it runs its 4 cycles and every sphere ends inside the wall. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dem.h"
#include "test.h"

#include "../../core/engine/contact_law.h"

static const double O[3] = {0, 0, 5}, AX[3] = {0, 0, 1};

/* distance and normal of a sphere of radius s at x from the bowl (centre O, radius R, cap) */
static double bowl(double R, double cap, double x, double y, double z, double s,
                   struct dem_vec3 *n)
{
    const double p[3] = {x, y, z};
    return dem_law_wall_distance(DEM_WALL_BOWL, O, AX, R, cap, p, s, n);
}

static void analytic(void)
{
    const double R = 5, s = 0.5;
    struct dem_vec3 n;
    /* in the cap: straight below the centre, and 40 degrees off the axis */
    CHECK_ABS(bowl(R, 0, 0, 0, 0.3, s, &n), 0.3, 1e-15);
    CHECK_ABS(n.z, -1, 1e-15);
    double th = 40 * M_PI / 180, r = R - 0.2;
    double d = bowl(R, 0, r * sin(th), 0, 5 - r * cos(th), s, &n);
    CHECK_ABS(d, 0.2, 1e-14);
    CHECK_ABS(n.x, sin(th), 1e-14);
    CHECK_ABS(n.z, -cos(th), 1e-14);
    /* on the seam (level with the centre, the rim of the hemisphere) */
    d = bowl(R, 0, 0, R - 0.25, 5, s, &n);
    CHECK_ABS(d, 0.25, 1e-15);
    CHECK_ABS(n.y, 1, 1e-15);
    CHECK_ABS(n.z, 0, 1e-15);
    /* just below and just above it: continuous, the normal turning smoothly */
    double below = bowl(R, 0, R - 0.25, 0, 5 - 1e-9, s, &n), nzb = n.z;
    double above = bowl(R, 0, R - 0.25, 0, 5 + 1e-9, s, &n), nza = n.z;
    CHECK_ABS(below, 0.25, 1e-12);
    CHECK_ABS(above, 0.25, 1e-12);
    CHECK(nzb < 0 && nzb > -1e-8 && nza == 0);
    /* in the cylinder, far above the rim (before the fix: no wall there, INFINITY) */
    d = bowl(R, 0, 3 / 5.0 * (R - 0.3), 4 / 5.0 * (R - 0.3), 40, s, &n);
    CHECK_ABS(d, 0.3, 1e-14);
    CHECK_ABS(n.x, 0.6, 1e-14);
    CHECK_ABS(n.y, 0.8, 1e-14);
    CHECK_ABS(n.z, 0, 1e-15);
    /* a sphere past the cylinder (escaped) has a negative distance: a fatal overlap, not free */
    d = bowl(R, 0, R + 0.1, 0, 30, s, &n);
    CHECK_ABS(d, -0.1, 1e-14);
    /* out of reach: on the axis, and 0.6 from the cylinder for s = 0.5 */
    CHECK(bowl(R, 0, 0, 0, 20, s, &n) == INFINITY);
    CHECK(bowl(R, 0, R - 0.6, 0, 20, s, &n) == INFINITY);
    CHECK(bowl(R, 0, 0, 0, 5, s, &n) == INFINITY);

    /* deeper than a hemisphere: cap = 3, rim radius 4, a lip. Just under the lip, at
     * (3.8, 0, 5 + 2.9), the point is below the rim plane but its projection on the sphere is
     * above it (5 x 2.9 / 4.78 = 3.03 > 3): the rim circle (4, 0, 8) is nearest, at
     * sqrt(0.2^2 + 0.1^2) */
    d = bowl(R, 3, 3.8, 0, 7.9, s, &n);
    CHECK_ABS(d, sqrt(0.05), 1e-14);
    CHECK_ABS(n.x, 0.2 / sqrt(0.05), 1e-13);
    CHECK_ABS(n.z, 0.1 / sqrt(0.05), 1e-13);
    /* above the lip inside the cylinder of radius 4 */
    d = bowl(R, 3, 3.7, 0, 9, s, &n);
    CHECK_ABS(d, 0.3, 1e-14);
    CHECK_ABS(n.x, 1, 1e-15);
    /* in the bulge below the lip, the sphere */
    d = bowl(R, 3, 4.6, 0, 6, s, &n);
    CHECK_ABS(d, R - sqrt(4.6 * 4.6 + 1), 1e-14);

    /* shallower than a hemisphere: cap = -3, rim radius 4 at z = 2 (a crease the bed sits in);
     * the nearer piece: at (3.8, 0, 2.05) the cylinder (0.2) beats the sphere */
    double ds = R - sqrt(3.8 * 3.8 + 2.95 * 2.95);
    d = bowl(R, -3, 3.8, 0, 2.05, s, &n);
    CHECK_ABS(d, fmin(ds, 0.2), 1e-14);
    CHECK_ABS(n.x, ds < 0.2 ? 3.8 / sqrt(3.8 * 3.8 + 2.95 * 2.95) : 1, 1e-14);
    /* and a closed sphere (cap >= R) has no cylinder: the top of the sphere is a wall */
    d = bowl(R, R, 0, 0, 9.7, s, &n);
    CHECK_ABS(d, 0.3, 1e-14);
    CHECK_ABS(n.z, 1, 1e-15);
    /* a hemisphere walked from the bottom up the wall: the distance never jumps */
    double prev = NAN, worst = 0;
    for (int k = 0; k <= 4000; k++) {
        double a = -M_PI / 2 + k * (M_PI / 2) / 2000.0; /* polar angle, -90 .. +90 degrees */
        double x = a <= 0 ? (R - 0.2) * cos(a) : (R - 0.2), z = a <= 0 ? 5 + (R - 0.2) * sin(a)
                                                                       : 5 + 10 * a;
        double dd = bowl(R, 0, x, 0, z, s, &n);
        if (k)
            worst = fmax(worst, fabs(dd - prev));
        prev = dd;
    }
    MEASURE("largest jump of the distance along the wall (0.2 cm inside it)", worst, "cm");
    CHECK(worst < 1e-12);
}

struct watch {
    struct dem_run *r;
    double top;  /* highest small-sphere centre seen [cm] */
    double rmax; /* largest distance from the axis above the rim [cm] */
};

static int watch_cb(void *ctx, const struct dem_progress *p)
{
    (void)p;
    struct watch *wt = ctx;
    if (!wt->r)
        return 0;
    struct dem_particles_view v = dem_world_particles(dem_run_world(wt->r));
    for (size_t i = 0; i < v.n; i++) {
        wt->top = fmax(wt->top, v.x[i][2]);
        if (v.x[i][2] > 5 + 1.0)
            wt->rmax = fmax(wt->rmax, hypot(v.x[i][0], v.x[i][1]) + v.x[i][3]);
    }
    return 0;
}

static const char scene_text[] = "[scene]\nname = bowl-escape\nseed = 1\n"
                                 "[container]\nkind = bowl\nbowl_radius = 5\nbowl_cap = 0\n"
                                 "[particles]\ncount = 150\n"
                                 "[intruder]\ncount = 1\ndiameter = 3\n"
                                 "[pour]\nz_min = 4\nz_max = 40\n"
                                 "[shaking]\namplitude_ratio = 1\nomega_ratio = 3\n"
                                 "[output]\nsnapshot_every = 1\ncheckpoint_minutes = 0\n"
                                 "[stop]\ncycles = 4\n";

/* The XDMF sidecar draws the wall as the run had it: the first frame's container points are the
 * hemisphere (radius 5, rim at z = 5) and, up to the drawn height h above the bed, the cylinder
 * of the rim's radius: every point higher than the rim lies at radius 5 and the highest is at h. */
static void xdmf_walls(const char *dir, const struct dem_run_summary *sum)
{
    char path[320];
    snprintf(path, sizeof path, "%s/run.xdmf", dir);
    FILE *f = fopen(path, "r");
    CHECK(f != NULL);
    if (!f)
        return;
    static char text[1 << 20];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = 0;
    const char *g = strstr(text, "Name=\"container0\"");
    g = g ? strstr(g, "GeometryType=\"XYZ\"") : NULL;
    g = g ? strstr(g, "Format=\"XML\">") : NULL;
    CHECK(g != NULL);
    if (!g)
        return;
    g += strlen("Format=\"XML\">");
    double p[3], zmin = INFINITY, zmax = -INFINITY, worst = 0;
    size_t n_pt = 0, n_above = 0;
    double (*pts)[3] = malloc(4096 * sizeof *pts);
    char *end;
    while (pts && n_pt < 4096) {
        for (int k = 0; k < 3; k++, g = end) {
            p[k] = strtod(g, &end);
            if (end == g)
                goto done;
        }
        memcpy(pts[n_pt++], p, sizeof p);
        zmin = fmin(zmin, p[2]), zmax = fmax(zmax, p[2]);
    }
done:
    for (size_t i = 0; i < n_pt; i++)
        if (pts[i][2] - zmin > 5 + 1e-6) {
            n_above++;
            worst = fmax(worst, fabs(hypot(pts[i][0], pts[i][1]) - 5));
        }
    free(pts);
    double h = fmax(1.5 * sum->bed_surface, sum->bed_surface + 3);
    MEASURE("XDMF wall points above the rim", (double)n_above, "");
    MEASURE("their largest distance from the rim's radius", worst, "cm");
    CHECK(h > 5);                       /* the drawn walls reach above the rim here */
    CHECK(n_above > 0);                 /* the cylinder is drawn */
    CHECK(worst < 1e-6);                /* at the rim's radius */
    CHECK_ABS(zmax - zmin, h, 1e-6);    /* up to the drawn height */
}

static void escape_run(void)
{
    char dir[] = "/tmp/regolith-bowl-XXXXXX";
    if (!mkdtemp(dir)) {
        CHECK(!"mkdtemp");
        return;
    }
    char out[256], ck[300];
    snprintf(out, sizeof out, "%s/run.h5", dir);
    snprintf(ck, sizeof ck, "%s.ckpt", out);
    struct dem_scene s;
    struct dem_error err = {0};
    CHECK(dem_scene_load_string(&s, scene_text, "bowl-escape", &err) == DEM_OK);
    double a_g = dem_scene_gravity_magnitude(&s);
    struct dem_scene_derived dg;
    CHECK(dem_scene_derive(&s, a_g, &dg, NULL) == DEM_OK);
    struct dem_world *w = NULL;
    CHECK(dem_pour(&s, &dg, s.seed, NULL, NULL, &w, &err) == DEM_OK);
    if (!w)
        return;
    struct watch wt = {0};
    struct dem_run_options o = {.output = out, .checkpoint_minutes = -1, .progress = watch_cb,
                                .ctx = &wt, .progress_every = 500};
    struct dem_run *r = NULL;
    CHECK(dem_run_create(&r, &s, &dg, w, &o, &err) == DEM_OK);
    if (!r)
        return;
    wt.r = r;
    enum dem_status st = dem_run_execute(r);
    printf("4 cycles in a 5 cm hemisphere: %s%s%s\n", dem_status_str(st),
           *dem_run_error(r) ? ": " : "", dem_run_error(r));
    CHECK(st == DEM_OK);
    struct dem_run_summary sum;
    dem_run_get_summary(r, &sum);
    CHECK_ABS(sum.cycles, 4, 1e-3);
    MEASURE("highest sphere centre (the rim is at 5 cm)", wt.top, "cm");
    MEASURE("largest rho + r above the rim (the cylinder is at 5 cm)", wt.rmax, "cm");
    CHECK(wt.top > 5 + 3);        /* the bed was thrown well above the rim */
    CHECK(wt.rmax > 5 - 0.05);    /* and pressed on the cylinder */
    CHECK(wt.rmax < 5 + 0.5 * 0.5); /* never through it */
    dem_run_free(r);
    xdmf_walls(dir, &sum);
    remove(out);
    remove(ck);
    char p2[320];
    snprintf(p2, sizeof p2, "%s.prev", ck);
    remove(p2);
    snprintf(p2, sizeof p2, "%s/run.xdmf", dir);
    remove(p2);
    snprintf(p2, sizeof p2, "%s.snapshots", out);
    remove(p2);
    rmdir(dir);
}

int main(void)
{
    analytic();
    escape_run();
    return test_exit();
}
