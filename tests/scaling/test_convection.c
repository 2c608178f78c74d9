/* SPDX-License-Identifier: MIT
 * The convection measure and the mixing index on synthetic snapshots with a known imposed flow
 * (issue 14; mass conservation, issue 22).
 *
 * The roll: NAZ loops around the axis, each a closed conveyor in the (r, z) plane on a lattice of
 * levels STEP apart - up at r = 2.5 (the axis band, r < 5), out along the top level at r = 5.5,
 * 6.5, 7.5, down at r = 9 (the wall band, r > 8), back along the bottom level - with a sphere on
 * every position; each cycle every sphere moves on by one position (or as many as the test
 * says). The occupied positions never change: the roll conserves mass exactly, as a closed bed's
 * does. Spheres going up move +STEP a cycle, going down -STEP, along the top and bottom 0. One
 * sphere per loop rests at r = 9.6 on the top level (so the two bands differ in their heights, as
 * a heaped bed's do). On top of the roll the whole bed moves by itself: each cycle every height h
 * above the floor goes to (1 - c) h + L (uniform compaction and a rigid lift) or to
 * h - c h^2/H + L (compaction that grows with height). The floor is shaken and drifts (heights
 * are taken above it); an intruder jumps about (ignored); one frame is off the phase (skipped).
 *
 * The exact circulation of sphere i from frame a to b (n_a, n_b cycles of the bed's motion C,
 * lattice heights z at a and b): w_i = [C^n_b(z_i(b)) - C^n_b(z_i(a))] / g, the roll's
 * displacement in the bed as it is at b; expect() averages it over the bands from the lattice
 * (it knows where every sphere is; it does not sort anything), and the measure must give it to
 * 1e-12 cm/cycle. The measure before issue 22 (axis band's raw displacement minus the wall
 * band's) is off by the bed's motion there: it is kept in the _abs fields, and the test checks
 * that it is off (on the old code the first two cases fail: see the commit message). A bed that
 * only compacts and lifts, with no roll, must read 0. Then interval-to-interval scatter, the
 * mixing index on hand-computed cases (ties by midranks, an inverted bed, an uncorrelated one),
 * refusals, and the PNG. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scaling.h"
#include "test.h"

#define NAZ 8              /* loops around the axis */
#define M 8                /* positions on each vertical leg */
#define J 3                /* positions on each horizontal leg */
#define P (2 * M + 2 * J)  /* positions on a loop */
#define NS (NAZ * (P + 1)) /* small spheres: the loops and one resting sphere each */
#define NP (NS + 1)        /* and the intruder */
#define MAXF 8
#define STEP 0.5  /* [cm] the lattice's level spacing */
#define TOL 1e-12 /* [cm/cycle] */

static const double r_mid[J] = {5.5, 6.5, 7.5};
static double pos[MAXF][NP][3], cyc[MAXF], flo[MAXF];
static int species[NP], layer[NP];

enum bed_motion { STILL, LINEAR, CURVED };
struct flow {
    enum bed_motion bed;
    double c, lift; /* [-] compaction per cycle, [cm] lift per cycle */
};

/* the bed's own motion over n cycles, applied to a height h [cm] */
static double bed_after(const struct flow *fl, double h, int n)
{
    for (int k = 0; k < n; k++)
        h = fl->bed == LINEAR   ? (1 - fl->c) * h + fl->lift
            : fl->bed == CURVED ? h - fl->c * h * h / 6 + fl->lift
                                : h;
    return h;
}

/* sphere i after adv positions of the roll: radius, azimuth and lattice height [cm] */
static void lattice(int i, long adv, double *r, double *phi, double *z)
{
    int q = i / (P + 1), j = i % (P + 1), level;
    *phi = 2 * M_PI * q / NAZ;
    if (j == P) { /* the resting sphere */
        *r = 9.6;
        *phi += 0.2;
        level = M;
    } else {
        long k = (j + adv) % P;
        if (k < M) { /* up */
            *r = 2.5;
            level = (int)k;
        } else if (k < M + J) { /* out along the top */
            *r = r_mid[k - M];
            level = M;
        } else if (k < 2 * M + J) { /* down */
            *r = 9;
            level = M - (int)(k - M - J);
        } else { /* in along the bottom */
            *r = r_mid[J - 1 - (k - 2 * M - J)];
            level = 0;
        }
    }
    *z = 1 + STEP * level;
}

/* cycles since frame 0 (the bed's motion applied), or -1 off the phase */
static int cycles_since(const double *cycles, size_t f)
{
    double g = cycles[f] - cycles[0], m = floor(g + 0.5);
    return fabs(g - m) < 1e-9 ? (int)m : -1;
}

/* frames at the given cycles; at frame f the roll has moved adv[f] positions */
static struct scaling_snapshots build(const double *cycles, size_t nf, const long *adv,
                                      const struct flow *fl)
{
    for (size_t f = 0; f < nf; f++) {
        cyc[f] = cycles[f];
        flo[f] = 0.5 * sin(2 * M_PI * cycles[f]) + 0.1 * (double)f; /* shaken, drifting */
        int n = cycles_since(cycles, f);
        for (int i = 0; i < NS; i++) {
            double r, phi, z;
            lattice(i, adv[f], &r, &phi, &z);
            if (f == 0)
                layer[i] = (int)floor((z - 1) / STEP + 0.5);
            species[i] = 0;
            pos[f][i][0] = r * cos(phi);
            pos[f][i][1] = r * sin(phi);
            pos[f][i][2] = (n >= 0 ? bed_after(fl, z, n) : z + 0.37 * (i % 3)) + flo[f];
        }
        species[NS] = 1; /* the intruder: far and fast, never counted */
        layer[NS] = -1;
        pos[f][NS][0] = 0;
        pos[f][NS][1] = 0;
        pos[f][NS][2] = 3 + 7.0 * (double)(f % 2) + flo[f];
    }
    return (struct scaling_snapshots){.n_frames = nf,
                                      .n_particles = NP,
                                      .cycle = cyc,
                                      .position = &pos[0][0][0],
                                      .floor_z = flo,
                                      .species = species,
                                      .layer = layer,
                                      .axis = {0, 0},
                                      .container_radius = 10,
                                      .d_s = 1};
}

/* what the measure must find, from the lattice */
struct want {
    double axis, wall, conv, conv_se, axis_abs, wall_abs, conv_abs, bed;
    double bins[5];
};

static void mean_se(const double *v, size_t k, double *mean, double *se)
{
    double s = 0, s2 = 0;
    for (size_t i = 0; i < k; i++)
        s += v[i];
    *mean = s / (double)k;
    for (size_t i = 0; i < k; i++)
        s2 += (v[i] - *mean) * (v[i] - *mean);
    *se = k > 1 ? sqrt(s2 / (double)(k - 1) / (double)k) : NAN;
}

/* band sums of one interval: w (exact circulation) and u (raw displacement) */
struct sum {
    double w, u;
    int n;
};

/* the exact answer over the frame pairs pa[k] -> pb[k] (k < np), bands r > r_wall, r < r_axis */
static void expect(const double *cycles, const long *adv, const struct flow *fl, const int *pa,
                   const int *pb, size_t np, double r_wall, double r_axis, struct want *x)
{
    double ax[MAXF], wa[MAXF], df[MAXF], axu[MAXF], wau[MAXF], dfu[MAXF], bd[MAXF];
    double bins[5][MAXF];
    for (size_t k = 0; k < np; k++) {
        int na = cycles_since(cycles, (size_t)pa[k]), nb = cycles_since(cycles, (size_t)pb[k]);
        double g = nb - na;
        struct sum A = {0}, W = {0}, all = {0}, B[5] = {{0}};
        for (int i = 0; i < NS; i++) {
            double r, phi, za, zb, rb;
            lattice(i, adv[pa[k]], &r, &phi, &za);
            lattice(i, adv[pb[k]], &rb, &phi, &zb);
            double hb = bed_after(fl, zb, nb);
            double w = (hb - bed_after(fl, za, nb)) / g, u = (hb - bed_after(fl, za, na)) / g;
            struct sum *to[4] = {&all, r > r_wall ? &W : NULL, r < r_axis ? &A : NULL,
                                 &B[(int)(r / 2)]};
            for (int t = 0; t < 4; t++)
                if (to[t]) {
                    to[t]->w += w;
                    to[t]->u += u;
                    to[t]->n++;
                }
        }
        ax[k] = A.w / A.n;
        wa[k] = W.w / W.n;
        df[k] = ax[k] - wa[k];
        axu[k] = A.u / A.n;
        wau[k] = W.u / W.n;
        dfu[k] = axu[k] - wau[k];
        bd[k] = all.u / all.n;
        for (int q = 0; q < 5; q++)
            bins[q][k] = B[q].n ? B[q].w / B[q].n : NAN;
    }
    double se;
    mean_se(ax, np, &x->axis, &se);
    mean_se(wa, np, &x->wall, &se);
    mean_se(df, np, &x->conv, &x->conv_se);
    mean_se(axu, np, &x->axis_abs, &se);
    mean_se(wau, np, &x->wall_abs, &se);
    mean_se(dfu, np, &x->conv_abs, &se);
    mean_se(bd, np, &x->bed, &se);
    for (int q = 0; q < 5; q++)
        mean_se(bins[q], np, &x->bins[q], &se);
}

/* the measure's result against the exact answer */
static void agree(const struct scaling_convection *c, const struct want *x, const char *what)
{
    printf("%s: convection %.6g (exact %.6g, before issue 22 %.6g), axis %.6g (%.6g, %.6g), "
           "wall %.6g (%.6g, %.6g), bed %.6g cm/cycle\n",
           what, c->convection, x->conv, c->convection_abs, c->v_axis, x->axis, c->v_axis_abs,
           c->v_wall, x->wall, c->v_wall_abs, c->v_bed);
    CHECK_ABS(c->v_axis, x->axis, TOL);
    CHECK_ABS(c->v_wall, x->wall, TOL);
    CHECK_ABS(c->convection, x->conv, TOL);
    CHECK(fabs(c->convection_se - x->conv_se) <= TOL ||
          (isnan(x->conv_se) && isnan(c->convection_se)));
    CHECK_ABS(c->v_axis_abs, x->axis_abs, TOL);
    CHECK_ABS(c->v_wall_abs, x->wall_abs, TOL);
    CHECK_ABS(c->convection_abs, x->conv_abs, TOL);
    CHECK_ABS(c->v_bed, x->bed, TOL);
    double flux = 0; /* mass: the rings' circulation, weighted by their spheres, is nothing */
    for (unsigned q = 0; q < c->n_bins && q < 5; q++) {
        if (isnan(x->bins[q]))
            CHECK(isnan(c->bin_v[q]) && c->bin_n[q] == 0);
        else
            CHECK_ABS(c->bin_v[q], x->bins[q], TOL);
        if (c->bin_n[q])
            flux += (double)c->bin_n[q] * c->bin_v[q];
    }
    CHECK_ABS(flux, 0, 1e-9);
}

/* same-phase frames 1.75 ... 5.75 and one off the phase at 3.25 (skipped): 4 intervals */
static const double c1[] = {1.75, 2.75, 3.25, 3.75, 4.75, 5.75};
static const long adv1[] = {0, 1, 1, 2, 3, 4};
static const int pa1[] = {0, 1, 3, 4}, pb1[] = {1, 3, 4, 5};

static void roll_with_bed_motion(void)
{
    struct scaling_convection c;
    struct dem_error e = {0};
    struct want x;
    double mix[MAXF];
    /* the roll alone: the measure is the roll's, and the raw displacements are too */
    const struct flow still = {STILL, 0, 0};
    struct scaling_snapshots s = build(c1, 6, adv1, &still);
    CHECK(scaling_convection_measure(&s, NULL, &c, mix, &e) == SCALING_OK);
    expect(c1, adv1, &still, pa1, pb1, 4, 8, 5, &x);
    agree(&c, &x, "the roll alone");
    CHECK(c.n_intervals == 4);
    CHECK_ABS(c.cycles_covered, 4, 1e-12);
    CHECK_ABS(c.v_axis, STEP, TOL);                  /* every axis-band sphere goes up */
    CHECK_ABS(c.v_wall, -STEP * M / (M + 1.0), TOL); /* the wall band's 8 of 9 go down */
    CHECK_ABS(c.convection, STEP * (2 * M + 1.0) / (M + 1.0), TOL);
    CHECK(c.convection_se < 1e-12);
    CHECK_ABS(c.v_bed, 0, TOL);
    CHECK_ABS(c.wall_r0, 8, 1e-15);
    CHECK_ABS(c.axis_r1, 5, 1e-15);
    CHECK(c.n_axis == 4 * NAZ * M && c.n_wall == 4 * NAZ * (M + 1));
    CHECK(c.n_bins == 5 && isnan(c.bin_v[0]) && c.bin_n[1] == 4 * NAZ * M);
    CHECK_ABS(mix[0], 0, 1e-12); /* the first frame is stratified, later frames less */
    CHECK(c.mixing_final > 0.01 && c.mixing_final == mix[5]);
    MEASURE("mixing index after 4 cycles of the roll", c.mixing_final, "");

    /* with uniform compaction and a rigid lift: the roll's steps in the compacted bed, (1 - c)^n
     * STEP at the axis; the raw displacements are far off */
    const struct flow lin = {LINEAR, 0.02, 0.15};
    s = build(c1, 6, adv1, &lin);
    CHECK(scaling_convection_measure(&s, NULL, &c, NULL, &e) == SCALING_OK);
    expect(c1, adv1, &lin, pa1, pb1, 4, 8, 5, &x);
    agree(&c, &x, "roll, compaction and lift");
    double f = 0;
    for (int n = 1; n <= 4; n++)
        f += pow(1 - lin.c, n) / 4;
    CHECK_ABS(c.v_axis, STEP * f, TOL);
    CHECK_ABS(c.convection, STEP * f * (2 * M + 1.0) / (M + 1.0), TOL);
    CHECK(fabs(c.v_axis_abs - c.v_axis) > 0.05 && fabs(c.v_wall_abs - c.v_wall) > 0.05);
    CHECK(fabs(c.convection_abs - c.convection) > 0.005);
    MEASURE("error of the measure before issue 22 with compaction and lift, axis - wall",
            c.convection_abs - x.conv, "cm/cycle");

    /* compaction that grows with height, and a sinking bed */
    const struct flow curved = {CURVED, 0.15, -0.25};
    s = build(c1, 6, adv1, &curved);
    CHECK(scaling_convection_measure(&s, NULL, &c, NULL, &e) == SCALING_OK);
    expect(c1, adv1, &curved, pa1, pb1, 4, 8, 5, &x);
    agree(&c, &x, "roll, curved compaction and sinking");
    CHECK(c.v_axis_abs < 0 && c.v_wall_abs < 0 && c.convection > 0);
}

/* no roll: a bed that only compacts and lifts (or sinks) has no circulation */
static void bed_motion_alone(void)
{
    struct scaling_convection c;
    struct dem_error e = {0};
    const long none[] = {0, 0, 0, 0, 0, 0};
    const struct flow flows[] = {{LINEAR, 0.02, 0.15}, {LINEAR, 0.01, -0.2}, {CURVED, 0.05, 0}};
    for (size_t k = 0; k < 3; k++) {
        struct scaling_snapshots s = build(c1, 6, none, &flows[k]);
        CHECK(scaling_convection_measure(&s, NULL, &c, NULL, &e) == SCALING_OK);
        printf("bed motion alone %zu: convection %.3g, axis %.3g, wall %.3g (before issue 22: "
               "%.3g, %.3g, %.3g), bed %.3g cm/cycle\n",
               k, c.convection, c.v_axis, c.v_wall, c.convection_abs, c.v_axis_abs, c.v_wall_abs,
               c.v_bed);
        CHECK_ABS(c.convection, 0, TOL);
        CHECK_ABS(c.v_axis, 0, TOL);
        CHECK_ABS(c.v_wall, 0, TOL);
        for (unsigned q = 1; q < c.n_bins; q++)
            CHECK_ABS(c.bin_v[q], 0, TOL);
        CHECK(fabs(c.convection_abs) > 1e-3 && fabs(c.v_axis_abs) > 0.01);
    }
}

/* frames two cycles apart, a frame before min_cycle, scatter from interval to interval, a
 * wider wall band */
static void intervals_and_options(void)
{
    struct scaling_convection c;
    struct dem_error e = {0};
    struct want x;
    const struct flow lin = {LINEAR, 0.02, 0.15};
    /* two cycles apart (the frame at 0.75 is before min_cycle = 1): per cycle */
    const double c2[] = {0.75, 1.75, 3.75, 5.75};
    const long adv2[] = {0, 1, 3, 5};
    const int pa2[] = {1, 2}, pb2[] = {2, 3};
    struct scaling_snapshots s = build(c2, 4, adv2, &lin);
    CHECK(scaling_convection_measure(&s, NULL, &c, NULL, &e) == SCALING_OK);
    CHECK(c.n_intervals == 2);
    expect(c2, adv2, &lin, pa2, pb2, 2, 8, 5, &x);
    agree(&c, &x, "two cycles apart");
    /* the roll moves 1, 3, 2, 2 positions in the four cycles: known scatter */
    const long adv3[] = {0, 1, 1, 4, 6, 8};
    s = build(c1, 6, adv3, &lin);
    CHECK(scaling_convection_measure(&s, NULL, &c, NULL, &e) == SCALING_OK);
    expect(c1, adv3, &lin, pa1, pb1, 4, 8, 5, &x);
    agree(&c, &x, "a roll of changing speed");
    CHECK(c.convection_se > 0.01);
    MEASURE("se of axis - wall over the four intervals", c.convection_se, "cm/cycle");
    /* a wider wall band (4 d_s: r > 6) takes in the still spheres at 6.5 and 7.5 */
    struct scaling_convection_options o;
    scaling_convection_options_init(&o);
    o.wall_band = 4;
    s = build(c1, 6, adv1, &lin);
    CHECK(scaling_convection_measure(&s, &o, &c, NULL, &e) == SCALING_OK);
    expect(c1, adv1, &lin, pa1, pb1, 4, 6, 5, &x);
    agree(&c, &x, "wall band 4 d_s");
}

/* the mixing index, by hand */
static void mixing_by_hand(void)
{
    struct dem_error e = {0};
    double m;
    const double z3[] = {1, 3, 2};
    const int l3[] = {0, 1, 2};
    CHECK(scaling_mixing_index(z3, l3, 3, &m, &e) == SCALING_OK);
    CHECK_ABS(m, 0.5, 1e-15); /* rho = 1/2 */
    const double z4[] = {1, 2, 4, 3};
    const int l4[] = {0, 0, 1, 1};
    CHECK(scaling_mixing_index(z4, l4, 4, &m, &e) == SCALING_OK);
    CHECK_ABS(m, 1 - 4 / sqrt(20), 1e-15); /* midranks 1.5, 1.5, 3.5, 3.5 */
    const double z5[] = {1, 4, 2, 3};
    CHECK(scaling_mixing_index(z5, l4, 4, &m, &e) == SCALING_OK);
    CHECK_ABS(m, 1, 1e-15); /* uncorrelated: mixed */
    const double z6[] = {4, 3, 2, 1};
    const int l6[] = {0, 1, 2, 3};
    CHECK(scaling_mixing_index(z6, l6, 4, &m, &e) == SCALING_OK);
    CHECK_ABS(m, 0, 1e-15); /* overturned: ordered, not mixed */
    const int same[] = {2, 2, 2, 2};
    CHECK(scaling_mixing_index(z6, same, 4, &m, &e) == SCALING_ERR_DEGENERATE);
}

static void refusals(void)
{
    struct scaling_convection c;
    struct scaling_convection_options o;
    double mix[MAXF];
    struct dem_error e = {0};
    const struct flow still = {STILL, 0, 0};
    struct scaling_snapshots s;
    s = build(c1, 6, adv1, &still);
    struct scaling_snapshots bad = s;
    bad.container_radius = 0;
    CHECK(scaling_convection_measure(&bad, NULL, &c, NULL, &e) == SCALING_ERR_INVALID);
    bad = s;
    bad.position = NULL;
    CHECK(scaling_convection_measure(&bad, NULL, &c, NULL, &e) == SCALING_ERR_NULL);
    bad = s;
    cyc[3] = cyc[2];
    CHECK(scaling_convection_measure(&bad, NULL, &c, NULL, &e) == SCALING_ERR_SERIES);
    cyc[3] = 3.75;
    scaling_convection_options_init(&o);
    o.n_bins = 0;
    CHECK(scaling_convection_measure(&s, &o, &c, NULL, &e) == SCALING_ERR_INVALID);
    printf("refused: %s\n", e.message);
    pos[2][7][2] = NAN;
    CHECK(scaling_convection_measure(&s, NULL, &c, NULL, &e) == SCALING_ERR_INVALID);
    /* one frame only: no interval, every speed NAN, the mixing still measured */
    s = build(c1, 1, adv1, &still);
    CHECK(scaling_convection_measure(&s, NULL, &c, mix, &e) == SCALING_OK);
    CHECK(c.n_intervals == 0 && isnan(c.convection) && isnan(c.v_wall));
    CHECK_ABS(mix[0], 0, 1e-12);
}

int main(int argc, char **argv)
{
    roll_with_bed_motion();
    bed_motion_alone();
    intervals_and_options();
    mixing_by_hand();
    refusals();
    struct scaling_convection c;
    double mix[MAXF];
    struct dem_error e = {0};
    const struct flow still = {STILL, 0, 0};
    struct scaling_snapshots s;
    /* the figure */
    s = build(c1, 6, adv1, &still);
    CHECK(scaling_convection_measure(&s, NULL, &c, mix, &e) == SCALING_OK);
    char path[1024];
    snprintf(path, sizeof path, "%s/convection.png", argc > 1 ? argv[1] : ".");
    enum scaling_status st =
        scaling_plot_convection(path, 0, 0, &c, cyc, mix, 6, "imposed flow", &e);
    if (st == SCALING_ERR_UNSUPPORTED) {
        printf("no PLplot: the figure is not checked (%s)\n", e.message);
    } else {
        CHECK(st == SCALING_OK);
        FILE *f = fopen(path, "rb");
        unsigned char sig[8] = {0};
        long size = 0;
        if (f) {
            CHECK(fread(sig, 1, 8, f) == 8);
            fseek(f, 0, SEEK_END);
            size = ftell(f);
            fclose(f);
        }
        CHECK(memcmp(sig, "\x89PNG\r\n\x1a\n", 8) == 0);
        CHECK(size > 10000);
        printf("figure: %s (%ld bytes)\n", path, size);
    }
    return test_exit();
}
