/* SPDX-License-Identifier: MIT
 * A plausible packed bed, made synthetically for the render tests and the benchmark: hexagonal
 * close-packed layers (ABAB, layer spacing sqrt(2/3) d) of small spheres inside a cylinder of
 * radius R on a floor at z = 0, the intruder resting on the floor at the axis (as M14 start it),
 * small spheres overlapping it removed, filled bottom-up until n_small are placed, with a small
 * deterministic jitter in x and y. Initial layers are n_layers equal height bands of the bed. */
#ifndef REGOLITH_TEST_RENDER_BED_H
#define REGOLITH_TEST_RENDER_BED_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

/* x [n_small + 1][3], r, species, layer sized n_small + 1; the intruder is the last entry.
 * Returns the number of spheres placed (n_small + 1), or 0 if the cylinder is too narrow. */
static size_t bed_generate(size_t n_small, double r_small, double r_intruder, double R,
                           int n_layers, double *x, double *r, int32_t *species, int32_t *layer)
{
    const double d = 2.0 * r_small, a = 1.002 * d, h = sqrt(2.0 / 3.0) * a;
    uint64_t rng = 0x9e3779b97f4a7c15ull;
    size_t m = 0;
    int span = (int)ceil(R / a) + 2;
    for (int j = 0; m < n_small && j < 100000; j++) {
        double z = r_small + j * h, ox = (j & 1) ? 0.5 * a : 0.0, oy = (j & 1) ? a / (2 * sqrt(3.0)) : 0;
        size_t before = m;
        for (int v = -2 * span; v <= 2 * span && m < n_small; v++)
            for (int u = -2 * span; u <= 2 * span && m < n_small; u++) {
                double px = ox + u * a + 0.5 * v * a, py = oy + v * a * sqrt(3.0) / 2.0;
                if (hypot(px, py) > R - r_small - 0.01 * d)
                    continue;
                double dz = z - r_intruder;
                if (sqrt(px * px + py * py + dz * dz) < r_intruder + r_small)
                    continue;
                rng = rng * 6364136223846793005ull + 1442695040888963407ull;
                double jx = ((rng >> 40) / 16777216.0 - 0.5) * 0.002 * d;
                double jy = ((rng >> 16 & 0xffffff) / 16777216.0 - 0.5) * 0.002 * d;
                x[3 * m] = px + jx, x[3 * m + 1] = py + jy, x[3 * m + 2] = z;
                r[m] = r_small;
                species[m] = 0;
                m++;
            }
        if (m == before && z > r_intruder + r_small)
            return 0; /* a layer with no room: the cylinder is too narrow */
    }
    x[3 * m] = 0, x[3 * m + 1] = 0, x[3 * m + 2] = r_intruder;
    r[m] = r_intruder;
    species[m] = 1;
    double top = 0;
    for (size_t i = 0; i < m; i++)
        top = fmax(top, x[3 * i + 2] + r[i]);
    for (size_t i = 0; i < m; i++) {
        int l = (int)floor(x[3 * i + 2] / top * n_layers);
        layer[i] = l < 0 ? 0 : l >= n_layers ? n_layers - 1 : l;
    }
    layer[m] = -1;
    return m + 1;
}

#endif
