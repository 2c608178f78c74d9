/* SPDX-License-Identifier: MIT
 * The cell-grid neighbour search gives exactly the pairs of the O(N^2) oracle on random
 * polydisperse packings: monodisperse, Gaussian radii, a 3:1 intruder among small spheres,
 * and a configuration with one particle far from the rest (which widens the grid's cells). */
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "dem.h"
#include "test.h"

static void compare(size_t n, double (*x)[4], double skin, const char *what)
{
    uint32_t (*a)[2], (*b)[2];
    size_t na, nb;
    CHECK(dem_neighbor_pairs(n, (const double (*)[4])x, skin, &a, &na) == DEM_OK);
    CHECK(dem_neighbor_pairs_brute(n, (const double (*)[4])x, skin, &b, &nb) == DEM_OK);
    CHECK(na == nb);
    CHECK(na > n / 2); /* the packings are dense enough to have many pairs */
    if (na == nb)
        CHECK(memcmp(a, b, na * sizeof *a) == 0);
    printf("%s: %zu particles, %zu pairs, grid == oracle: %s\n", what, n, na,
           na == nb && !memcmp(a, b, na * sizeof *a) ? "yes" : "NO");
    free(a);
    free(b);
}

int main(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7);
    size_t n = 3000;
    double (*x)[4] = malloc(n * sizeof *x);
    for (int kind = 0; kind < 4; kind++) {
        for (size_t i = 0; i < n; i++) {
            for (int k = 0; k < 3; k++)
                x[i][k] = 14.0 * gsl_rng_uniform(rng);
            double r = 0.5;
            if (kind == 1)
                r = 0.5 + gsl_ran_gaussian(rng, 0.05);
            if (kind == 2 && i % 300 == 0)
                r = 1.5;
            x[i][3] = r;
        }
        if (kind == 3) {
            x[17][0] = 5000;
            x[17][2] = -3000;
        }
        const char *names[] = {"monodisperse", "gaussian radii", "3:1 intruders", "outlier"};
        compare(n, x, 0.05, names[kind]);
        compare(n, x, 0.0, names[kind]);
    }
    free(x);
    gsl_rng_free(rng);
    return test_exit();
}
