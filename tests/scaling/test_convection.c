/* SPDX-License-Identifier: MIT
 * The convection measure and the mixing index on synthetic snapshots with a known imposed flow
 * (issue 14): small spheres at radii 1, 3, 5.5, 7 and 9.5 cm in a 10 cm container rise 0.3 cm a
 * cycle within r < 5, sink 0.2 within r > 8 and stand still between; the floor moves between
 * frames (heights are taken above it); an intruder jumps about (ignored); one frame is off the
 * phase (skipped); the pairs two cycles apart count per cycle. Then interval-to-interval
 * scatter of known standard error, the mixing index on hand-computed cases (ties by midranks,
 * an inverted bed, an uncorrelated one), refusals, and the PNG. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scaling.h"
#include "test.h"

#define NR 5
#define PER 24 /* spheres per radius */
#define NS (NR * PER)
#define NP (NS + 1)
#define MAXF 8

static const double radii[NR] = {1, 3, 5.5, 7, 9.5};
static double pos[MAXF][NP][3], cyc[MAXF], flo[MAXF];
static int species[NP], layer[NP];

static double flow(double r)
{
    return r < 5 ? 0.3 : (r > 8 ? -0.2 : 0);
}

/* frames at the given cycles; the axis band's speed in interval k gets extra[k] added */
static struct scaling_snapshots build(const double *cycles, size_t nf, const double *extra)
{
    for (size_t f = 0; f < nf; f++) {
        cyc[f] = cycles[f];
        flo[f] = 0.5 * sin(2 * M_PI * cycles[f]) + 0.1 * (double)f; /* shaken, drifting */
        for (int q = 0; q < NR; q++)
            for (int j = 0; j < PER; j++) {
                int i = q * PER + j;
                double a = 2 * M_PI * j / PER + 0.1 * q;
                layer[i] = j % 11;
                species[i] = 0;
                /* height above the floor: the layer's, plus the flow since the first frame */
                double z = 1 + layer[i];
                double t = 0;
                for (size_t g = 1; g <= f; g++) { /* piecewise: extra[] per whole interval */
                    double dc = cycles[g] - cycles[g - 1];
                    double u = flow(radii[q]);
                    if (extra && radii[q] < 5)
                        u += extra[g - 1];
                    t += u * dc;
                }
                z += t;
                pos[f][i][0] = radii[q] * cos(a);
                pos[f][i][1] = radii[q] * sin(a);
                pos[f][i][2] = z + flo[f];
            }
        species[NS] = 1; /* the intruder: far and fast, never counted */
        layer[NS] = -1;
        pos[f][NS][0] = 0;
        pos[f][NS][1] = 0;
        pos[f][NS][2] = 3 + 7.0 * (double)(f % 2) + flo[f];
    }
    return (struct scaling_snapshots){.n_frames = nf, .n_particles = NP, .cycle = cyc,
                                      .position = &pos[0][0][0], .floor_z = flo,
                                      .species = species, .layer = layer, .axis = {0, 0},
                                      .container_radius = 10, .d_s = 1};
}

int main(int argc, char **argv)
{
    /* same-phase frames at 1.75 ... 5.75 and one off the phase at 3.25 (skipped) */
    const double c1[] = {1.75, 2.75, 3.25, 3.75, 4.75, 5.75};
    struct scaling_snapshots s = build(c1, 6, NULL);
    struct scaling_convection c;
    double mix[MAXF];
    struct dem_error e = {0};
    CHECK(scaling_convection_measure(&s, NULL, &c, mix, &e) == SCALING_OK);
    printf("imposed flow: axis %.6g, wall %.6g, convection %.6g +- %.3g cm/cycle over %zu "
           "intervals\n",
           c.v_axis, c.v_wall, c.convection, c.convection_se, c.n_intervals);
    CHECK(c.n_intervals == 4);
    CHECK_ABS(c.cycles_covered, 4, 1e-12);
    CHECK_ABS(c.v_axis, 0.3, 1e-12);
    CHECK_ABS(c.v_wall, -0.2, 1e-12);
    CHECK_ABS(c.convection, 0.5, 1e-12);
    CHECK(c.convection_se < 1e-6);
    CHECK_ABS(c.wall_r0, 8, 1e-15);
    CHECK_ABS(c.axis_r1, 5, 1e-15);
    CHECK(c.n_axis == 4 * 2 * PER && c.n_wall == 4 * PER);
    CHECK_ABS(c.v_all, (2 * 0.3 - 0.2) / 5, 1e-12);
    CHECK(c.n_bins == 5);
    const double want_bins[5] = {0.3, 0.3, 0, 0, -0.2};
    for (int b = 0; b < 5; b++) {
        CHECK_ABS(c.bin_v[b], want_bins[b], 1e-12);
        CHECK(c.bin_n[b] == 4 * PER);
        CHECK_ABS(c.bin_lo[b], 2.0 * b, 1e-15);
    }
    /* mixing: the first frame is stratified (height order = layer order), later frames less */
    CHECK_ABS(mix[0], 0, 1e-12);
    CHECK_ABS(c.mixing_first, 0, 1e-12);
    CHECK(c.mixing_final > 0.01 && c.mixing_final == mix[5]);
    MEASURE("mixing index after 4 cycles of the imposed flow", c.mixing_final, "");

    /* frames two cycles apart: the same speeds per cycle; a frame before min_cycle is not used */
    const double c2[] = {0.75, 1.75, 3.75, 5.75};
    s = build(c2, 4, NULL);
    CHECK(scaling_convection_measure(&s, NULL, &c, NULL, &e) == SCALING_OK);
    CHECK(c.n_intervals == 2);
    CHECK_ABS(c.v_axis, 0.3, 1e-12);
    CHECK_ABS(c.convection, 0.5, 1e-12);

    /* interval-to-interval scatter: axis 0.4, 0.2, 0.35, 0.25 -> 0.3 +- sqrt(0.025/3)/2 */
    const double extra[] = {0.1, -0.1, 0.05, -0.05};
    const double c3[] = {1.75, 2.75, 3.75, 4.75, 5.75};
    s = build(c3, 5, extra);
    CHECK(scaling_convection_measure(&s, NULL, &c, NULL, &e) == SCALING_OK);
    CHECK_ABS(c.v_axis, 0.3, 1e-12);
    CHECK_ABS(c.v_axis_se, sqrt(0.025 / 3) / 2, 1e-12);
    CHECK_ABS(c.convection, 0.5, 1e-12);
    CHECK_ABS(c.convection_se, sqrt(0.025 / 3) / 2, 1e-12);
    CHECK(c.v_wall_se < 1e-6);

    /* options: a wider wall band (4 d_s: r > 6) takes in the still ring at 7 */
    struct scaling_convection_options o;
    scaling_convection_options_init(&o);
    o.wall_band = 4;
    o.n_bins = 2;
    s = build(c1, 6, NULL);
    CHECK(scaling_convection_measure(&s, &o, &c, NULL, &e) == SCALING_OK);
    CHECK_ABS(c.v_wall, -0.1, 1e-12);
    CHECK_ABS(c.bin_v[0], 0.3, 1e-12);        /* r = 1, 3 in [0, 5) */
    CHECK_ABS(c.bin_v[1], -0.2 / 3, 1e-12);   /* r = 5.5, 7, 9.5 in [5, 10] */

    /* the mixing index, by hand */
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

    /* refusals */
    s = build(c1, 6, NULL);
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
    o.n_bins = 0;
    CHECK(scaling_convection_measure(&s, &o, &c, NULL, &e) == SCALING_ERR_INVALID);
    printf("refused: %s\n", e.message);
    pos[2][7][2] = NAN;
    CHECK(scaling_convection_measure(&s, NULL, &c, NULL, &e) == SCALING_ERR_INVALID);
    /* one frame only: no interval, every speed NAN, the mixing still measured */
    s = build(c1, 1, NULL);
    CHECK(scaling_convection_measure(&s, NULL, &c, mix, &e) == SCALING_OK);
    CHECK(c.n_intervals == 0 && isnan(c.convection) && isnan(c.v_wall));
    CHECK_ABS(mix[0], 0, 1e-12);

    /* the figure */
    s = build(c1, 6, NULL);
    CHECK(scaling_convection_measure(&s, NULL, &c, mix, &e) == SCALING_OK);
    char path[1024];
    snprintf(path, sizeof path, "%s/convection.png", argc > 1 ? argv[1] : ".");
    enum scaling_status st = scaling_plot_convection(path, 0, 0, &c, cyc, mix, 6,
                                                     "imposed flow", &e);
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
