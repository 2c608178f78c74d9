/* SPDX-License-Identifier: MIT
 * regolith-bench: benchmark driver (tests/bench/run.sh calls it; see bench.h).
 *   regolith-bench pour BED                         pour and cache the default bed
 *   regolith-bench shake BED STEPS [THREADS] [mu_r mu_t]   particle-steps/s (median of 3)
 *   regolith-bench threads BED STEPS                1 vs 2 threads: speed-up and bit-identity
 *   regolith-bench size DIR STEPS [N_SIZES]         900 .. 57600 spheres: cost per particle-step
 *   regolith-bench skip BED STEPS                   what a scene does not need
 *   regolith-bench steady BED WARM STEPS BLOCKS [THREADS]  steady state: WARM steps untimed, then
 *                                                   BLOCKS timed blocks of STEPS (median)
 *   regolith-bench team BED WARM STEPS [BLOCKS]      per-thread busy time and barrier waits, 1 vs 2
 *   regolith-bench locality BED WARM STEPS [R]     the same state in three row orders (CPU time)
 *   regolith-bench latency                          the two cores' cache-line round trip and barrier
 *   regolith-bench export BED WARM STEPS BLOCKS DIR LAMMPS and LIGGGHTS inputs (the same schedule)
 *   regolith-bench error BED PNG [quick]            run time against error (+ PNG plot)
 *   regolith-bench stress BED                       stability stress table
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "bench.h"
#include "dem_internal.h" /* team: the thread profile (bench only) */

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h> /* no-op outside callgrind: profile the timed blocks only */
#endif
#endif
#ifndef CALLGRIND_START_INSTRUMENTATION
#define CALLGRIND_START_INSTRUMENTATION
#endif
#ifndef CALLGRIND_DUMP_STATS
#define CALLGRIND_DUMP_STATS
#endif

/* BENCH_PERF_CTL=FIFO: `perf record -D -1 --control fifo:FIFO,ACK` samples the timed blocks only
 * (this writes "enable" to FIFO when they start and waits for perf's ack on ACK if given as
 * BENCH_PERF_ACK). No-op when unset. */
static void perf_enable(void)
{
    const char *ctl = getenv("BENCH_PERF_CTL"), *ack = getenv("BENCH_PERF_ACK");
    if (!ctl || !*ctl)
        return;
    FILE *f = fopen(ctl, "w");
    if (!f)
        return;
    fputs("enable\n", f);
    fclose(f);
    if (ack && *ack && (f = fopen(ack, "r"))) {
        char buf[16];
        if (!fgets(buf, sizeof buf, f))
            buf[0] = 0;
        fclose(f);
    }
}

static double bench_loadavg(void)
{
    double l = -1;
    FILE *f = fopen("/proc/loadavg", "r");
    if (f) {
        if (fscanf(f, "%lf", &l) != 1)
            l = -1;
        fclose(f);
    }
    return l;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

struct shake_result {
    double seconds; /* median wall time */
    double cpu;     /* median CPU time (all threads) */
    double rate;    /* particle-steps per second */
    uint64_t rebuilds;
    size_t contacts, wall_contacts, pairs;
    uint64_t hash;
};

static uint64_t state_hash(const struct dem_world *w)
{
    struct dem_particles_view v = dem_world_particles(w);
    uint64_t h = 1469598103934665603ull;
    const unsigned char *arrs[3] = {(const unsigned char *)v.x, (const unsigned char *)v.v,
                                    (const unsigned char *)v.w};
    for (int a = 0; a < 3; a++)
        for (size_t i = 0; i < v.n * 4 * sizeof(double); i++)
            h = (h ^ arrs[a][i]) * 1099511628211ull;
    return h;
}

static int shake(const struct bench_bed *b, const struct bench_model *m, uint64_t steps,
                 int repeat, struct shake_result *r)
{
    double t[16], c[16];
    if (repeat > 16)
        repeat = 16;
    for (int k = 0; k < repeat; k++) {
        struct dem_world *w = bench_world(b, m);
        if (!w)
            return -1;
        double t0 = bench_now(), c0 = bench_cpu();
        enum dem_status s = dem_world_advance(w, steps);
        t[k] = bench_now() - t0;
        c[k] = bench_cpu() - c0;
        if (s) {
            fprintf(stderr, "bench: shake: %s\n", dem_world_error(w));
            dem_world_free(w);
            return -1;
        }
        struct dem_diagnostics d;
        dem_world_diagnostics(w, &d);
        r->rebuilds = d.n_rebuilds;
        r->contacts = d.n_contacts;
        r->wall_contacts = d.n_wall_contacts;
        r->pairs = d.n_pairs;
        r->hash = state_hash(w);
        dem_world_free(w);
    }
    qsort(t, (size_t)repeat, sizeof t[0], cmp_double);
    qsort(c, (size_t)repeat, sizeof c[0], cmp_double);
    r->seconds = t[repeat / 2];
    r->cpu = c[repeat / 2];
    r->rate = (double)b->n * (double)steps / r->seconds;
    return 0;
}

static int load(struct bench_bed *b, const char *path)
{
    if (bench_bed_cached(b, path, 1800, BENCH_RCYL, 10.0, 120.0)) {
        fprintf(stderr, "bench: cannot load or pour %s\n", path);
        return -1;
    }
    return 0;
}

static int cmd_shake(int argc, char **argv)
{
    struct bench_bed b;
    if (argc < 2 || load(&b, argv[0]))
        return 2;
    struct bench_model m;
    bench_model_default(&m);
    uint64_t steps = strtoull(argv[1], NULL, 10);
    if (argc > 2)
        m.n_threads = atoi(argv[2]);
    if (argc > 4) {
        m.mu_r = atof(argv[3]);
        m.mu_t = atof(argv[4]);
    }
    struct shake_result r;
    if (shake(&b, &m, steps, 3, &r))
        return 1;
    printf("regolith  %zu spheres  %llu steps  %d thread(s)  median wall %.3f s  %.4g "
           "particle-steps/s  (CPU %.3f s: %.4g per CPU-second; %llu rebuilds, %zu pairs, "
           "%zu contacts, %zu wall contacts at the end)\n",
           b.n, (unsigned long long)steps, m.n_threads, r.seconds, r.rate, r.cpu,
           (double)b.n * (double)steps / r.cpu,
           (unsigned long long)r.rebuilds, r.pairs, r.contacts, r.wall_contacts);
    printf("RATE %.6g CPURATE %.6g\n", r.rate, (double)b.n * (double)steps / r.cpu);
    bench_bed_free(&b);
    return 0;
}

/* Kinetic energy [erg] in the container's frame (it moves as z = A sin(omega t)), translation
 * only: the frame the LIGGGHTS deck integrates in, so the codes' beds can be compared. */
static double frame_ke(const struct dem_world *w, const struct bench_model *m)
{
    struct dem_particles_view v = dem_world_particles(w);
    double vc = m->amplitude * m->omega * cos(m->omega * dem_world_time(w)), ke = 0;
    for (size_t i = 0; i < v.n; i++) {
        double dz = v.v[i][2] - vc;
        ke += 0.5 * v.mass[i] * (v.v[i][0] * v.v[i][0] + v.v[i][1] * v.v[i][1] + dz * dz);
    }
    return ke;
}

/* The state a shaken bed spends its run in: WARM steps untimed from the settled bed, then BLOCKS
 * consecutive timed blocks of STEPS; contacts and list pairs sampled every 1000 steps. */
static int cmd_steady(int argc, char **argv)
{
    struct bench_bed b;
    if (argc < 4 || load(&b, argv[0]))
        return 2;
    struct bench_model m;
    bench_model_default(&m);
    uint64_t warm = strtoull(argv[1], NULL, 10), steps = strtoull(argv[2], NULL, 10);
    int blocks = atoi(argv[3]);
    if (argc > 4)
        m.n_threads = atoi(argv[4]);
    if (blocks < 1 || blocks > 16 || steps < 1000) {
        fprintf(stderr, "regolith-bench steady: 1..16 blocks of >= 1000 steps\n");
        return 2;
    }
    struct dem_world *w = bench_world(&b, &m);
    double tw0 = bench_now();
    if (!w || dem_world_advance(w, warm)) {
        fprintf(stderr, "bench: steady: %s\n", w ? dem_world_error(w) : "no world");
        dem_world_free(w);
        return 1;
    }
    double tw = bench_now() - tw0;
    printf("regolith after %llu warm-up steps (t = %.4f s, %.3f s wall, %.4g particle-steps/s): "
           "frame KE %.6g erg\n",
           (unsigned long long)warm, dem_world_time(w), tw, (double)b.n * (double)warm / tw,
           frame_ke(w, &m));
    double t[16], c[16], contacts = 0, wall = 0, pairs = 0, ke = 0;
    size_t samples = 0;
    uint64_t rebuilds0 = 0;
    struct dem_diagnostics d;
    dem_world_diagnostics(w, &d);
    rebuilds0 = d.n_rebuilds;
    CALLGRIND_START_INSTRUMENTATION;
    perf_enable();
    for (int k = 0; k < blocks; k++) {
        double t0 = bench_now(), c0 = bench_cpu();
        for (uint64_t done = 0; done < steps;) {
            uint64_t n = steps - done < 1000 ? steps - done : 1000;
            if (dem_world_advance(w, n)) {
                fprintf(stderr, "bench: steady: %s\n", dem_world_error(w));
                dem_world_free(w);
                return 1;
            }
            done += n;
            dem_world_diagnostics(w, &d);
            contacts += (double)d.n_contacts;
            wall += (double)d.n_wall_contacts;
            pairs += (double)d.n_pairs;
            ke += frame_ke(w, &m);
            samples++;
        }
        t[k] = bench_now() - t0;
        c[k] = bench_cpu() - c0;
        printf("regolith block %d: %.3f s wall, %.3f s CPU, %.4g particle-steps/s; frame KE %.6g "
               "erg at t = %.4f s\n",
               k + 1, t[k], c[k], (double)b.n * (double)steps / t[k], frame_ke(w, &m),
               dem_world_time(w));
    }
    qsort(t, (size_t)blocks, sizeof t[0], cmp_double);
    qsort(c, (size_t)blocks, sizeof c[0], cmp_double);
    printf("regolith steady: %.4g contacts, %.4g wall contacts, %.4g list pairs per step (mean of "
           "%zu samples), %.4g steps per rebuild\n",
           contacts / (double)samples, wall / (double)samples, pairs / (double)samples, samples,
           (double)steps * blocks / (double)(d.n_rebuilds - rebuilds0 ? d.n_rebuilds - rebuilds0 : 1));
    double total = 0;
    for (int k = 0; k < blocks; k++)
        total += t[k];
    printf("RATE %.6g CPURATE %.6g CONTACTS %.6g PAIRS %.6g WARMRATE %.6g MIN %.6g MAX %.6g KE %.6g\n",
           (double)b.n * (double)steps * blocks / total, (double)b.n * (double)steps / c[blocks / 2],
           contacts / (double)samples, pairs / (double)samples, (double)b.n * (double)warm / tw,
           (double)b.n * (double)steps / t[blocks - 1], (double)b.n * (double)steps / t[0],
           ke / (double)samples);
    dem_world_free(w);
    bench_bed_free(&b);
    return 0;
}

static int cmd_threads(int argc, char **argv)
{
    struct bench_bed b;
    if (argc < 2 || load(&b, argv[0]))
        return 2;
    struct bench_model m;
    bench_model_default(&m);
    uint64_t steps = strtoull(argv[1], NULL, 10);
    struct shake_result r1, r2;
    m.n_threads = 1;
    if (shake(&b, &m, steps, 3, &r1))
        return 1;
    m.n_threads = 2;
    if (shake(&b, &m, steps, 3, &r2))
        return 1;
    printf("threads  1: %.4g particle-steps/s (%.3f s)   2: %.4g particle-steps/s (%.3f s)   "
           "speed-up %.2fx   trajectories %s (state hash %016llx vs %016llx)\n",
           r1.rate, r1.seconds, r2.rate, r2.seconds, r1.seconds / r2.seconds,
           r1.hash == r2.hash ? "bit-identical" : "DIFFER", (unsigned long long)r1.hash,
           (unsigned long long)r2.hash);
    bench_bed_free(&b);
    return r1.hash == r2.hash ? 0 : 1;
}

static int bench_pour_fast(struct bench_bed *b, const char *path, size_t n, double rc)
{
    struct bench_model m;
    bench_model_default(&m);
    m.k_n /= 100; /* M14's rule at 1/100 of the stiffness: dt 10x longer, 30 steps/contact */
    m.dt *= 10;
    if (bench_bed_pour(b, n - 1, rc, 0.5, 1.25 * 22.0, 1, &m))
        return -1;
    return bench_bed_save(b, path);
}

static int cmd_size(int argc, char **argv)
{
    if (argc < 2)
        return 2;
    uint64_t steps = strtoull(argv[1], NULL, 10);
    static const size_t sizes[] = {900, 1800, 3600, 14400, 57600};
    size_t n_sizes = argc > 2 ? (size_t)atoi(argv[2]) : 5;
    printf("%8s %8s %8s %10s %14s %10s %10s %16s %9s\n", "spheres", "R_cyl", "steps",
           "seconds", "ns/part-step", "rebuilds", "contacts", "2 threads: ns/ps", "speed-up");
    for (size_t s = 0; s < n_sizes && s < 5; s++) {
        size_t n = sizes[s];
        double rc = BENCH_RCYL * sqrt((double)n / 1800.0); /* same bed depth */
        char path[4096];
        snprintf(path, sizeof path, "%s/bed%zu.txt", argv[0], n);
        struct bench_bed b;
        /* dense start (just above the floor) so large beds settle quickly, poured with springs
         * 100x softer (and dt 10x longer) since only the packing matters here; the shaking
         * then uses M14's k_n and dt (the first steps release the soft overlaps) */
        if (bench_bed_load(&b, path) && bench_pour_fast(&b, path, n, rc)) {
            fprintf(stderr, "bench: cannot pour %zu\n", n);
            return 1;
        }
        struct bench_model m;
        bench_model_default(&m);
        struct shake_result r;
        uint64_t st = steps;
        m.n_threads = 1;
        if (shake(&b, &m, st, 3, &r))
            return 1;
        struct shake_result r2;
        m.n_threads = 2;
        if (shake(&b, &m, st, 3, &r2))
            return 1;
        printf("%8zu %8.2f %8llu %10.3f %14.2f %10llu %10zu %16.2f %8.2fx%s\n", b.n, rc,
               (unsigned long long)st, r.seconds, 1e9 / r.rate, (unsigned long long)r.rebuilds,
               r.contacts, 1e9 / r2.rate, r.seconds / r2.seconds,
               r.hash == r2.hash ? "" : "  (trajectories DIFFER)");
        if (r.hash != r2.hash)
            return 1;
        bench_bed_free(&b);
    }
    return 0;
}

static int cmd_skip(int argc, char **argv)
{
    struct bench_bed b;
    if (argc < 2 || load(&b, argv[0]))
        return 2;
    uint64_t steps = strtoull(argv[1], NULL, 10);
    struct {
        const char *name;
        double mu_r, mu_t, mu_s;
    } rows[] = {{"M14 default (mu_s 0.7, mu_r 0.1, mu_t 0)", 0.1, 0, 0.7},
                {"mu_r = 0 (rolling term skipped)", 0, 0, 0.7},
                {"mu_t = 0.1 (twisting term on)", 0.1, 0.1, 0.7},
                {"mu_s = 0 (no tangential spring)", 0.1, 0, 0},
                {"mu_s = mu_r = 0 (normal force only)", 0, 0, 0}};
    printf("%-44s %14s %10s\n", "scene (CPU time, median of 3)", "part-steps/s", "time vs default");
    double base = 0;
    for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
        struct bench_model m;
        bench_model_default(&m);
        m.mu_r = rows[k].mu_r;
        m.mu_t = rows[k].mu_t;
        m.mu_s = rows[k].mu_s;
        struct shake_result r;
        if (shake(&b, &m, steps, 3, &r))
            return 1;
        if (k == 0)
            base = r.cpu;
        printf("%-44s %14.4g %9.1f%%\n", rows[k].name, (double)b.n * (double)steps / r.cpu,
               100 * (r.cpu / base - 1));
    }
    bench_bed_free(&b);
    return 0;
}


/* Locality of a particle order: mean |i - j| over the pairs closer than skin, the share within
 * 32 rows of each other, and the share crossing the middle row (two threads' halves). */
static void order_locality(size_t n, const double (*x)[4], double skin, double out[3])
{
    uint32_t(*pr)[2] = NULL;
    size_t np = 0;
    out[0] = out[1] = out[2] = 0;
    if (dem_neighbor_pairs(n, x, skin, &pr, &np) || !np) {
        free(pr);
        return;
    }
    for (size_t k = 0; k < np; k++) {
        double d = (double)pr[k][1] - (double)pr[k][0];
        out[0] += d;
        out[1] += d <= 32;
        out[2] += pr[k][0] < n / 2 && pr[k][1] >= n / 2;
    }
    for (int q = 0; q < 3; q++)
        out[q] /= (double)np;
    free(pr);
}

static const double (*sort_x)[4];
static int cmp_spatial(const void *a, const void *b)
{
    /* slabs of 1 cm in z, rows of 1 cm in y, then x: rows of a cell grid in memory order */
    const double *p = sort_x[*(const uint32_t *)a], *q = sort_x[*(const uint32_t *)b];
    for (int k = 2; k >= 0; k--) {
        double cp = floor(p[k]), cq = floor(q[k]);
        if (k == 0)
            cp = p[0], cq = q[0];
        if (cp != cq)
            return (cp > cq) - (cp < cq);
    }
    return 0;
}

/* regolith-bench locality BED WARM STEPS [REPEAT]: why a mixed bed costs more. WARM steps from
 * the settled bed, then the state (positions, velocities, spins; contact histories are not
 * copied) restarted as three worlds that differ only in the order of the particle rows: as it
 * is, sorted by space (1 cm cells), shuffled; each shaken STEPS steps, CPU time, median. */
static int cmd_locality(int argc, char **argv)
{
    struct bench_bed b;
    if (argc < 3 || load(&b, argv[0]))
        return 2;
    struct bench_model m;
    bench_model_default(&m);
    uint64_t warm = strtoull(argv[1], NULL, 10), steps = strtoull(argv[2], NULL, 10);
    int repeat = argc > 3 ? atoi(argv[3]) : 3;
    if (repeat < 1 || repeat > 16)
        repeat = 3;
    struct dem_world *w0 = bench_world(&b, &m);
    if (!w0 || dem_world_advance(w0, warm)) {
        fprintf(stderr, "bench: locality: %s\n", w0 ? dem_world_error(w0) : "no world");
        return 1;
    }
    struct dem_particles_view v = dem_world_particles(w0);
    const size_t n = v.n;
    const double t0 = dem_world_time(w0);
    uint32_t *ord[3];
    for (int o = 0; o < 3; o++) {
        ord[o] = malloc(n * sizeof *ord[o]);
        for (size_t i = 0; i < n; i++)
            ord[o][i] = (uint32_t)i;
    }
    sort_x = v.x;
    qsort(ord[1], n, sizeof *ord[1], cmp_spatial);
    uint64_t r = 88172645463325252ull;
    for (size_t i = n - 1; i > 0; i--) { /* Fisher-Yates, xorshift64 */
        r ^= r << 13, r ^= r >> 7, r ^= r << 17;
        size_t j = (size_t)(r % (i + 1));
        uint32_t t = ord[2][i];
        ord[2][i] = ord[2][j];
        ord[2][j] = t;
    }
    const char *names[3] = {"as it is (after the warm-up)", "sorted by space", "shuffled"};
    struct bench_bed pb[3];
    double(*pv[3])[4], (*pw[3])[4];
    double cpu[3][16];
    size_t cont[3] = {0, 0, 0}, pairs[3] = {0, 0, 0};
    for (int o = 0; o < 3; o++) {
        pb[o] = (struct bench_bed){.n = n, .r_cyl = b.r_cyl};
        pb[o].x = malloc(n * sizeof *pb[o].x);
        pb[o].mass = malloc(n * sizeof *pb[o].mass);
        pb[o].tags = malloc(n * sizeof *pb[o].tags);
        pv[o] = malloc(n * sizeof *pv[o]);
        pw[o] = malloc(n * sizeof *pw[o]);
        for (size_t i = 0; i < n; i++) {
            uint32_t s = ord[o][i];
            memcpy(pb[o].x[i], v.x[s], sizeof pb[o].x[i]);
            memcpy(pv[o][i], v.v[s], sizeof pv[o][i]);
            memcpy(pw[o][i], v.w[s], sizeof pw[o][i]);
            pb[o].mass[i] = v.mass[s];
            pb[o].tags[i] = v.tags[s];
        }
    }
    for (int k = 0; k < repeat; k++)
        for (int o = 0; o < 3; o++) {
            struct dem_world *w = bench_world_at(&pb[o], &m, (const double(*)[4])pv[o],
                                                 (const double(*)[4])pw[o], t0);
            if (!w)
                return 1;
            double c0 = bench_cpu();
            if (dem_world_advance(w, steps)) {
                fprintf(stderr, "bench: locality: %s\n", dem_world_error(w));
                return 1;
            }
            cpu[o][k] = bench_cpu() - c0;
            struct dem_diagnostics d;
            dem_world_diagnostics(w, &d);
            cont[o] = d.n_contacts;
            pairs[o] = d.n_pairs;
            dem_world_free(w);
        }
    printf("%-30s %16s %10s %10s %12s %12s %12s\n", "row order", "p-steps/CPU-s", "contacts",
           "list", "mean |i-j|", "|i-j| <= 32", "cross half");
    for (int o = 0; o < 3; o++) {
        qsort(cpu[o], (size_t)repeat, sizeof cpu[o][0], cmp_double);
        double loc[3];
        order_locality(n, (const double(*)[4])pb[o].x, 0.05, loc);
        printf("%-30s %16.4g %10zu %10zu %12.1f %11.1f%% %11.1f%%\n", names[o],
               (double)n * (double)steps / cpu[o][repeat / 2], cont[o], pairs[o], loc[0],
               100 * loc[1], 100 * loc[2]);
    }
    double loc[3];
    order_locality(n, (const double(*)[4])b.x, 0.05, loc);
    printf("%-30s %16s %10s %10s %12.1f %11.1f%% %11.1f%%\n", "(the settled bed, from rest)", "",
           "", "", loc[0], 100 * loc[1], 100 * loc[2]);
    for (int o = 0; o < 3; o++) {
        bench_bed_free(&pb[o]);
        free(pv[o]);
        free(pw[o]);
        free(ord[o]);
    }
    dem_world_free(w0);
    bench_bed_free(&b);
    return 0;
}


/* regolith-bench latency: what a team's step pays per crossing between the cores, measured
 * now: two threads hand a counter back and forth through one cache line (a round trip is two
 * line transfers), then meet at N OpenMP barriers. On this VM both vary by 5x from hour to hour
 * (the host places the two vCPUs), so the thread figures are printed with them. */
static int cmd_latency(void)
{
#ifdef _OPENMP
    enum { N = 200000 };
    static _Alignas(64) _Atomic long flag;
    double t0 = 0, t1 = 0, t2 = 0;
    flag = 0;
#pragma omp parallel num_threads(2)
    {
        const long me = omp_get_thread_num();
        if (omp_get_num_threads() == 2) {
#pragma omp barrier
#pragma omp master
            t0 = bench_now();
            for (long i = 0; i < N; i++) {
                while (flag != 2 * i + me)
                    ;
                flag = 2 * i + me + 1;
            }
#pragma omp barrier
#pragma omp master
            t1 = bench_now();
            for (long i = 0; i < N; i++) {
#pragma omp barrier
            }
#pragma omp master
            t2 = bench_now();
        }
    }
    if (t1 <= t0) {
        fprintf(stderr, "bench: latency: two threads are needed\n");
        return 1;
    }
    printf("cross-core round trip %.0f ns (two cache-line transfers), barrier %.0f ns (%s)\n",
           1e9 * (t1 - t0) / N, 1e9 * (t2 - t1) / N,
           getenv("OMP_WAIT_POLICY") ? getenv("OMP_WAIT_POLICY") : "default wait policy");
    return 0;
#else
    fprintf(stderr, "bench: latency: built without OpenMP\n");
    return 1;
#endif
}

/* regolith-bench team BED WARM STEPS [BLOCKS]: where the threads of a step spend it. Two
 * worlds from the settled bed, each WARM steps on one thread (the same bits), then BLOCKS blocks
 * of STEPS steps: the first world on one thread, the second on two, so each block is the same
 * stretch of trajectory on both (checked: the state hashes must agree at the end). The team
 * profile (dem_team_profile, team.c; the step's hooks between its phases, step.c) gives per
 * thread the wall seconds of its pairs, its ghosts' and export rows, its particles, the clock
 * and fields, the rebuilds, and the barrier waits (under callgrind
 * --separate-threads=yes --instr-atstart=no, one dump per block and thread: the
 * instructions). Busy is what a thread computed; the best speed-up the work allows is the one
 * thread's busy time over the slower thread's. */
static int cmd_team(int argc, char **argv)
{
    struct bench_bed b;
    if (argc < 3 || load(&b, argv[0]))
        return 2;
    struct bench_model m;
    bench_model_default(&m);
    uint64_t warm = strtoull(argv[1], NULL, 10), steps = strtoull(argv[2], NULL, 10);
    int blocks = argc > 3 ? atoi(argv[3]) : 2;
    m.n_threads = 1;
    struct dem_world *ws[3] = {NULL, bench_world(&b, &m), bench_world(&b, &m)};
    for (int nt = 1; nt <= 2; nt++)
        if (!ws[nt] || dem_world_advance(ws[nt], warm)) {
            fprintf(stderr, "bench: team: %s\n", ws[nt] ? dem_world_error(ws[nt]) : "no world");
            return 1;
        }
    ws[2]->cfg.n_threads = 2; /* bench only: the team of the next steps (never changes a bit) */
    struct dem_team_prof sum[3][DEM_TEAM_PROF_MAX];
    memset(sum, 0, sizeof sum);
    double wall[3] = {0, 0, 0};
    /* under callgrind (--instr-atstart=no --separate-threads=yes): one dump per run of a block */
    CALLGRIND_START_INSTRUMENTATION;
    for (int k = 0; k < blocks; k++)
        for (int nt = 1; nt <= 2; nt++) {
            struct dem_world *w = ws[nt];
            if (dem_team_profile(w, 1))
                return 1;
            double t0 = bench_now();
            for (uint64_t done = 0; done < steps;) {
                uint64_t c = steps - done < 1000 ? steps - done : 1000;
                if (dem_world_advance(w, c)) {
                    fprintf(stderr, "bench: team: %s\n", dem_world_error(w));
                    return 1;
                }
                done += c;
            }
            wall[nt] += bench_now() - t0;
            CALLGRIND_DUMP_STATS;
            for (int t = 0; t < nt; t++) {
                const double *src = (const double *)&w->prof[t];
                double *dst = (double *)&sum[nt][t];
                for (size_t q = 0; q < sizeof sum[0][0] / sizeof(double); q++)
                    dst[q] += src[q];
            }
            dem_team_profile(w, 0);
        }
    printf("%-10s %7s %9s %9s %9s %9s %9s %9s %9s %9s  [us per step]\n", "threads", "thread",
           "pairs", "ghosts", "particles", "fields", "rebuild", "busy", "wait pairs",
           "wait parts");
    double busy[3][2] = {{0}};
    for (int nt = 1; nt <= 2; nt++)
        for (int t = 0; t < nt; t++) {
            const struct dem_team_prof *q = &sum[nt][t];
            double u = q->steps > 0 ? 1e6 / q->steps : 0;
            busy[nt][t] = (q->pairs + q->ghosts + q->parts + q->fields + q->rebuild) * u;
            printf("%-10d %7d %9.2f %9.2f %9.2f %9.2f %9.2f %9.2f %9.2f %9.2f\n", nt, t,
                   q->pairs * u, q->ghosts * u, q->parts * u, q->fields * u, q->rebuild * u,
                   busy[nt][t], q->wait_pairs * u, q->wait_parts * u);
        }
    double slow = busy[2][0] > busy[2][1] ? busy[2][0] : busy[2][1];
    double n_steps = (double)steps * blocks;
    printf("wall per step: 1 thread %.2f us, 2 threads %.2f us (load average %.2f)\n",
           wall[1] * 1e6 / n_steps, wall[2] * 1e6 / n_steps, bench_loadavg());
    printf("best 2-thread speed-up the work allows (1-thread busy / slower thread's busy): %.2fx; "
           "extra work of 2 threads: %+.1f %%; imbalance: %.1f %%; trajectories %s\n",
           busy[1][0] / slow, 100 * ((busy[2][0] + busy[2][1]) / busy[1][0] - 1),
           100 * (slow / (0.5 * (busy[2][0] + busy[2][1])) - 1),
           state_hash(ws[1]) == state_hash(ws[2]) ? "bit-identical" : "DIFFER");
    int same = state_hash(ws[1]) == state_hash(ws[2]);
    dem_world_free(ws[1]);
    dem_world_free(ws[2]);
    bench_bed_free(&b);
    return same ? 0 : 1;
}

static int cmd_export(int argc, char **argv)
{
    struct bench_bed b;
    if (argc < 5 || load(&b, argv[0]))
        return 2;
    struct bench_model m;
    bench_model_default(&m);
    uint64_t warm = strtoull(argv[1], NULL, 10), steps = strtoull(argv[2], NULL, 10);
    int blocks = atoi(argv[3]);
    mkdir(argv[4], 0777);
    int rc = bench_export_lammps(&b, &m, warm, steps, blocks, argv[4]) ||
             bench_export_liggghts(&b, &m, warm, steps, blocks, argv[4]);
    bench_bed_free(&b);
    return rc ? 1 : 0;
}

int main(int argc, char **argv)
{
    if (argc == 2 && !strcmp(argv[1], "latency"))
        return cmd_latency();
    if (argc < 3) {
        fprintf(stderr, "usage: regolith-bench pour|shake|steady|threads|size|skip|team|locality|"
                        "export|error|stress BED ...\n       regolith-bench latency\n");
        return 2;
    }
    const char *cmd = argv[1];
    if (!strcmp(cmd, "pour")) {
        struct bench_bed b;
        if (load(&b, argv[2]))
            return 1;
        printf("bed %s: %zu spheres\n", argv[2], b.n);
        bench_bed_free(&b);
        return 0;
    }
    if (!strcmp(cmd, "isa")) {
        struct dem_world *w = dem_world_create(1);
        printf("%s\n", dem_world_isa(w));
        dem_world_free(w);
        return 0;
    }
    if (!strcmp(cmd, "shake"))
        return cmd_shake(argc - 2, argv + 2);
    if (!strcmp(cmd, "steady"))
        return cmd_steady(argc - 2, argv + 2);
    if (!strcmp(cmd, "threads"))
        return cmd_threads(argc - 2, argv + 2);
    if (!strcmp(cmd, "size"))
        return cmd_size(argc - 2, argv + 2);
    if (!strcmp(cmd, "skip"))
        return cmd_skip(argc - 2, argv + 2);
    if (!strcmp(cmd, "team"))
        return cmd_team(argc - 2, argv + 2);
    if (!strcmp(cmd, "locality"))
        return cmd_locality(argc - 2, argv + 2);
    if (!strcmp(cmd, "export"))
        return cmd_export(argc - 2, argv + 2);
    if (!strcmp(cmd, "error"))
        return bench_error_table(argv[2], argc > 3 ? argv[3] : "error.png",
                                 argc > 4 && !strcmp(argv[4], "quick"));
    if (!strcmp(cmd, "stress"))
        return bench_stress_table(argv[2]);
    fprintf(stderr, "regolith-bench: unknown command '%s'\n", cmd);
    return 2;
}
