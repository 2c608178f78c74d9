/* SPDX-License-Identifier: MIT
 * regolith-bench: the benchmark driver behind tests/bench/run.sh (issue 7). It pours and caches
 * M14's default bed, shakes it, exports it to LAMMPS and LIGGGHTS inputs, and prints the tables:
 * throughput, threads, size, skipped terms, run time against error, stability stress. */
#ifndef REGOLITH_BENCH_H
#define REGOLITH_BENCH_H

#include <stddef.h>
#include <stdint.h>

#include "dem.h"

/* M14's default bed (physics.md sec. 7-8). */
#define BENCH_KN 2.261947e9     /* g s^-2 */
#define BENCH_DT 1.851201e-6    /* s */
#define BENCH_RHO 2.7           /* g cm^-3 */
#define BENCH_G 980.0           /* cm s^-2 */
#define BENCH_A 1.0             /* cm */
#define BENCH_OMEGA 93.91485505 /* 3 sqrt(980) rad/s */
#define BENCH_RCYL 5.0          /* cm: the 10 cm cylinder */

struct bench_bed {
    size_t n;
    double r_cyl;    /* cylinder radius [cm] */
    double (*x)[4];  /* x, y, z, radius */
    double *mass;
    uint32_t *tags;
};

/* The model knobs a benchmark varies; bench_model_default gives M14's. */
struct bench_model {
    double k_n, dt, eps, mu_s, mu_r, mu_t;
    double amplitude, omega; /* wall motion; amplitude 0 = static */
    double rho_intruder;     /* g cm^-3 */
    int n_threads;
};

void bench_model_default(struct bench_model *m);
double bench_now(void); /* monotonic wall clock [s] */
double bench_cpu(void); /* CPU time of the process, all threads [s] */

/* Pour n_small 1 cm spheres and one 3 cm intruder (at the bottom) into a cylinder of radius
 * r_cyl: placed without overlap from z0 upward on a jittered lattice of the given spacing, then
 * fallen under gravity until the kinetic energy per particle is below ke_tol [erg]. */
int bench_bed_pour(struct bench_bed *b, size_t n_small, double r_cyl, double z0, double spacing,
                   uint64_t seed, const struct bench_model *m);
int bench_bed_save(const struct bench_bed *b, const char *path);
int bench_bed_load(struct bench_bed *b, const char *path);
void bench_bed_free(struct bench_bed *b);
/* Load path if it exists, else pour (as above) and save it there. */
int bench_bed_cached(struct bench_bed *b, const char *path, size_t n_small, double r_cyl,
                     double z0, double spacing);

/* A world holding the bed at rest, floor + cylinder shaking with z = A sin(omega t). */
struct dem_world *bench_world(const struct bench_bed *b, const struct bench_model *m);
/* The same with velocities v and spins om (rows of 4; NULL: at rest), started at time t0. */
struct dem_world *bench_world_at(const struct bench_bed *b, const struct bench_model *m,
                                 const double (*v)[4], const double (*om)[4], double t0);

/* Peers' inputs: a LAMMPS data file + input script, a LIGGGHTS input + data file, each running
 * WARM steps, then BLOCKS runs of STEPS (the schedule of `regolith-bench steady`). */
int bench_export_lammps(const struct bench_bed *b, const struct bench_model *m, uint64_t warm,
                        uint64_t steps, int blocks, const char *dir);
int bench_export_liggghts(const struct bench_bed *b, const struct bench_model *m,
                          uint64_t warm, uint64_t steps, int blocks, const char *dir);

/* bench_error.c */
int bench_error_table(const char *bed_path, const char *png, int quick);
int bench_stress_table(const char *bed_path);

#endif
