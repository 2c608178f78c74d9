/* SPDX-License-Identifier: MIT
 * Run time against error (issue 7, item 5) and the stability stress table (item 6).
 *
 * Error grid: dt in {dt0/4, dt0/2, dt0, 2 dt0, 4 dt0} x k_n in {k0, k0/10, k0/100}, with dt
 * following sqrt(m/k_n) (so dt0 becomes dt0 sqrt(k0/k_n)). For each setting:
 *   time     the 150-cycle default run's time on one core, from the CPU time of one shaken cycle;
 *   overlap  the largest overlap / smaller radius over that cycle (small-small and intruder);
 *   restit.  |e - eps_n| / eps_n of a head-on small-small impact at 200 cm/s, eps_n = 0.5;
 *   energy   the largest relative energy deviation of a 216-sphere elastic frictionless gas in
 *            a box over the same simulated time (1e4 dt0).
 * The change of the default scene's rise cycle is measured by `tests/bench/run.sh rise`
 * (regolith run per setting and seed).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef HAVE_PLPLOT
#include <plplot.h>
#endif

#include "bench.h"

static double sphere_mass(double r, double rho)
{
    return 4.0 / 3.0 * M_PI * r * r * r * rho;
}

/* Head-on impact of two 1 cm spheres at relative speed v: measured restitution. */
static double restitution(double k_n, double dt, double v)
{
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = dt;
    cfg.materials[0].k_n = k_n;
    struct dem_world *w = dem_world_create(2);
    if (!w || dem_world_configure(w, &cfg))
        return NAN;
    double m = sphere_mass(0.5, BENCH_RHO);
    struct dem_particle a = {.x = {0, 0, 0}, .v = {0.5 * v, 0, 0}, .radius = 0.5, .mass = m,
                             .layer = -1};
    struct dem_particle b = a;
    b.x[0] = 1.0 + 0.3 * v * dt; /* contact begins a fraction of a step in */
    b.v[0] = -0.5 * v;
    dem_world_add_particle(w, &a);
    dem_world_add_particle(w, &b);
    double e = NAN;
    if (dem_world_start(w, 0) == DEM_OK) {
        int touched = 0;
        for (int k = 0; k < 1000000; k++) {
            if (dem_world_step(w))
                break;
            struct dem_diagnostics d;
            dem_world_diagnostics(w, &d);
            touched |= d.n_contacts > 0;
            if (touched && d.n_contacts == 0) {
                struct dem_particles_view pv = dem_world_particles(w);
                e = (pv.v[1][0] - pv.v[0][0]) / v;
                break;
            }
        }
    }
    dem_world_free(w);
    return e;
}

/* Elastic, frictionless gas: 216 spheres in a box; largest relative energy deviation. */
static double gas_energy_error(double k_n, double dt, double t_end)
{
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = dt;
    cfg.materials[0] = (struct dem_material){.eps_n = 1, .eps_t = 1, .k_n = k_n};
    const double L = 6 * 1.6;
    const double nrm[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    cfg.n_walls = 6;
    for (int i = 0; i < 6; i++) {
        cfg.walls[i] = (struct dem_wall){.kind = DEM_WALL_PLANE};
        for (int k = 0; k < 3; k++) {
            cfg.walls[i].normal[k] = nrm[i][k];
            cfg.walls[i].point[k] = nrm[i][k] < 0 ? L : 0;
        }
    }
    struct dem_world *w = dem_world_create(216);
    if (!w || dem_world_configure(w, &cfg))
        return NAN;
    uint64_t s = 12345;
    for (int i = 0; i < 216; i++) {
        struct dem_particle p = {.radius = 0.5, .mass = sphere_mass(0.5, BENCH_RHO), .layer = -1};
        int c[3] = {i % 6, i / 6 % 6, i / 36};
        for (int k = 0; k < 3; k++) {
            s = s * 6364136223846793005ull + 1442695040888963407ull;
            p.x[k] = (c[k] + 0.5) * 1.6 + 0.1 * ((double)(s >> 11) * 0x1p-53 - 0.5);
            s = s * 6364136223846793005ull + 1442695040888963407ull;
            p.v[k] = 200 * ((double)(s >> 11) * 0x1p-53 - 0.5);
        }
        dem_world_add_particle(w, &p);
    }
    double worst = NAN;
    if (dem_world_start(w, 0) == DEM_OK) {
        struct dem_diagnostics d;
        dem_world_diagnostics(w, &d);
        double e0 = d.kinetic_energy + d.elastic_energy;
        worst = 0;
        uint64_t n = (uint64_t)(t_end / dt);
        for (uint64_t k = 0; k < n; k += 10) {
            if (dem_world_advance(w, 10)) {
                worst = NAN;
                break;
            }
            dem_world_diagnostics(w, &d);
            worst = fmax(worst, fabs(d.kinetic_energy + d.elastic_energy - e0) / e0);
        }
    }
    dem_world_free(w);
    return worst;
}

struct cycle_result {
    double rate;        /* particle-steps per second */
    double max_overlap; /* over the run */
    double max_ke;      /* [erg] */
    int status;
    char err[DEM_ERRLEN];
    int garbage; /* a particle non-finite or outside the container at the end */
};

/* Shake the bed for `cycles` periods, sampling the largest overlap every 20 steps. */
static void shake_cycles(const struct bench_bed *b, const struct bench_model *m, double cycles,
                         struct cycle_result *r)
{
    memset(r, 0, sizeof *r);
    struct dem_world *w = bench_world(b, m);
    if (!w) {
        r->status = -1;
        snprintf(r->err, sizeof r->err, "refused at start (see above)");
        return;
    }
    uint64_t steps = (uint64_t)(cycles * 2 * M_PI / m->omega / m->dt);
    double t0 = bench_cpu(); /* CPU time: steadier than the wall clock on a shared machine */
    uint64_t done = 0;
    while (done < steps) {
        uint64_t k = steps - done < 20 ? steps - done : 20;
        enum dem_status s = dem_world_advance(w, k);
        done += k;
        struct dem_diagnostics d;
        dem_world_diagnostics(w, &d);
        r->max_overlap = fmax(r->max_overlap, d.max_overlap_ratio);
        r->max_ke = fmax(r->max_ke, d.kinetic_energy);
        if (s) {
            r->status = (int)s;
            snprintf(r->err, sizeof r->err, "%s: %s", dem_status_str(s), dem_world_error(w));
            break;
        }
    }
    r->rate = (double)b->n * (double)done / (bench_cpu() - t0);
    struct dem_particles_view v = dem_world_particles(w);
    double zmin = -m->amplitude - 1.0;
    for (size_t i = 0; i < v.n && !r->status; i++) {
        double rr = sqrt(v.x[i][0] * v.x[i][0] + v.x[i][1] * v.x[i][1]);
        if (!isfinite(v.x[i][0] + v.x[i][1] + v.x[i][2] + v.v[i][0] + v.v[i][1] + v.v[i][2]) ||
            rr > b->r_cyl || v.x[i][2] < zmin)
            r->garbage = 1;
    }
    dem_world_free(w);
}

int bench_error_table(const char *bed_path, const char *png, int quick)
{
    struct bench_bed b;
    if (bench_bed_load(&b, bed_path)) {
        fprintf(stderr, "bench: cannot load %s\n", bed_path);
        return 2;
    }
    static const double fdt[5] = {0.25, 0.5, 1, 2, 4}, fk[3] = {1, 0.1, 0.01};
    double cycles = quick ? 0.1 : 1.0;
    double t_gas = (quick ? 2e3 : 1e4) * BENCH_DT;
    double T[3][5], OV[3][5], RE[3][5], EG[3][5];
    printf("shaken-bed columns over %.2g cycle(s); the default scenes use k0 = %.7g g/s^2, "
           "dt0 = %.7g s (M14)\n",
           cycles, BENCH_KN, BENCH_DT);
    printf("%9s %6s %12s %11s %12s %11s %11s %12s\n", "k_n/k0", "dt/dt*", "dt [s]",
           "steps/cont", "150 cyc [s]", "overlap %", "restit. %", "gas energy");
    for (int a = 0; a < 3; a++)
        for (int c = 0; c < 5; c++) {
            struct bench_model m;
            bench_model_default(&m);
            m.k_n = BENCH_KN * fk[a];
            m.dt = BENCH_DT * fdt[c] / sqrt(fk[a]);
            struct cycle_result r;
            shake_cycles(&b, &m, cycles, &r);
            double steps150 = 150 * 2 * M_PI / m.omega / m.dt;
            T[a][c] = r.status ? NAN : (double)b.n * steps150 / r.rate;
            OV[a][c] = r.status ? NAN : 100 * r.max_overlap;
            double e = restitution(m.k_n, m.dt, 200);
            RE[a][c] = 100 * fabs(e - 0.5) / 0.5;
            EG[a][c] = gas_energy_error(m.k_n, m.dt, t_gas);
            double tau = M_PI * sqrt(0.5 * sphere_mass(0.5, BENCH_RHO) / m.k_n);
            printf("%9.3g %6.3g %12.5g %11.1f %12.1f %11.3f %11.3f %12.3g%s\n", fk[a], fdt[c],
                   m.dt, tau / m.dt, T[a][c], OV[a][c], RE[a][c], EG[a][c],
                   r.status ? "  (unstable)" : "");
            fflush(stdout);
        }
    printf("dt* = dt0 sqrt(k0/k_n): the same steps per contact as M14 at that stiffness.\n"
           "overlap: largest overlap / smaller radius in the shaken bed (small-small and the 38 g\n"
           "intruder landing); restit.: head-on small-small impact at 200 cm/s, eps_n = 0.5;\n"
           "gas energy: max |E - E0|/E0 over %.3g s. Softer k_n is a model change: bigger overlaps\n"
           "(and, in the peers, an intruder surfacing ~15 %% sooner).\n"
           "150 cyc: one core, from the CPU time of the shaken cycle. The rise-cycle change on a\n"
           "few seeds: `bash tests/bench/run.sh rise` (regolith run per setting and seed).\n",
           t_gas);
#ifdef HAVE_PLPLOT
    plsdev("pngcairo");
    plsfnam(png);
    plsetopt("geometry", "900x650");
    plscolbg(255, 255, 255);
    plscol0(15, 0, 0, 0); /* text and axes black on the white page */
    plinit();
    double xmin = INFINITY, xmax = 0, ymin = INFINITY, ymax = 0;
    for (int a = 0; a < 3; a++)
        for (int c = 0; c < 5; c++) {
            double vals[3] = {OV[a][c], RE[a][c], 100 * EG[a][c]};
            if (isfinite(T[a][c]) && T[a][c] > 0) {
                xmin = fmin(xmin, T[a][c]);
                xmax = fmax(xmax, T[a][c]);
            }
            for (int q = 0; q < 3; q++)
                if (isfinite(vals[q]) && vals[q] > 0) {
                    ymin = fmin(ymin, vals[q]);
                    ymax = fmax(ymax, vals[q]);
                }
        }
    plcol0(15);
    plenv(log10(xmin) - 0.1, log10(xmax) + 0.1, log10(ymin) - 0.3, log10(ymax) + 0.3, 0, 30);
    pllab("time of the 150-cycle default run, one core [s]", "error [%]",
          "regolith: run time against error (dt x {1/4,1/2,1,2,4}, k_n x {1, 1/10, 1/100})");
    const char *names[3] = {"max overlap / r", "restitution error", "gas energy error"};
    int colors[3] = {1, 3, 9};
    for (int q = 0; q < 3; q++)
        for (int a = 0; a < 3; a++) {
            PLFLT xs[5], ys[5];
            int n = 0;
            for (int c = 0; c < 5; c++) {
                double v = q == 0 ? OV[a][c] : q == 1 ? RE[a][c] : 100 * EG[a][c];
                if (isfinite(T[a][c]) && isfinite(v) && v > 0 && T[a][c] > 0) {
                    xs[n] = log10(T[a][c]);
                    ys[n] = log10(v);
                    n++;
                }
            }
            plcol0(colors[q]);
            pllsty(a + 1);
            if (n > 1)
                plline(n, xs, ys);
            plpoin(n, xs, ys, a == 0 ? 17 : a == 1 ? 5 : 4);
        }
    PLINT opt[3], tcol[3], lcol[3], lsty[3], scol[3], sn[3];
    PLFLT lw[3], ss[3];
    const char *sym[3] = {"", "", ""};
    for (int q = 0; q < 3; q++) {
        opt[q] = PL_LEGEND_LINE;
        tcol[q] = 15;
        lcol[q] = colors[q];
        lsty[q] = 1;
        lw[q] = 1;
        scol[q] = colors[q];
        ss[q] = 1;
        sn[q] = 1;
    }
    PLFLT lx, ly;
    pllegend(&lx, &ly, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, PL_POSITION_TOP |
             PL_POSITION_RIGHT | PL_POSITION_INSIDE, 0, 0, 0.1, 0, 0, 1, 1, 1, 3, opt, 1.0, 1.0,
             2.0, 1.0, tcol, names, NULL, NULL, NULL, NULL, lcol, lsty, lw, scol, ss, sn, sym);
    plcol0(15);
    plmtex("b", 4.2, 0.5, 0.5, "dots: k0 (M14), crosses: k0/10, circles: k0/100; dt from dt*/4 (right) to 4 dt* (left)");
    plend();
#else
    (void)png;
    printf("(built without PLplot: no PNG)\n");
#endif
    bench_bed_free(&b);
    return 0;
}

int bench_stress_table(const char *bed_path)
{
    struct bench_bed b;
    if (bench_bed_load(&b, bed_path)) {
        fprintf(stderr, "bench: cannot load %s\n", bed_path);
        return 2;
    }
    struct bench_model m0;
    bench_model_default(&m0);
    /* the stability bound the world computes (refusal message names it) */
    double m_s = sphere_mass(0.5, BENCH_RHO);
    double le = log(0.5), xi = -le / sqrt(M_PI * M_PI + le * le);
    double bound = 2.0 * (sqrt(1.0 + xi * xi) - xi) / sqrt(BENCH_KN / (0.5 * m_s));
    struct {
        const char *name;
        double dt, eps, mu_s, A, omega, kfac, rho_i, cycles;
    } cases[] = {
        {"default (M14)", BENCH_DT, 0.5, 0.7, 1, BENCH_OMEGA, 1, BENCH_RHO, 1},
        {"dt = 0.99 x stability bound", 0.99 * bound, 0.5, 0.7, 1, BENCH_OMEGA, 1, BENCH_RHO, 1},
        {"dt = 1.5 x stability bound", 1.5 * bound, 0.5, 0.7, 1, BENCH_OMEGA, 1, BENCH_RHO, 1},
        {"eps = 0.99", BENCH_DT, 0.99, 0.7, 1, BENCH_OMEGA, 1, BENCH_RHO, 1},
        {"mu_s = 0", BENCH_DT, 0.5, 0, 1, BENCH_OMEGA, 1, BENCH_RHO, 1},
        {"omega~ = 8, A~ = 4", BENCH_DT, 0.5, 0.7, 4, 8 * sqrt(BENCH_G), 1, BENCH_RHO, 1},
        {"k_n / 100 (same dt)", BENCH_DT, 0.5, 0.7, 1, BENCH_OMEGA, 0.01, BENCH_RHO, 1},
        {"intruder 10x denser", BENCH_DT, 0.5, 0.7, 1, BENCH_OMEGA, 1, 10 * BENCH_RHO, 1},
    };
    printf("stability bound of the stiffest, lightest pair: %.6g s (dt0 = %.6g s)\n", bound,
           BENCH_DT);
    printf("%-30s %8s %12s %12s  %s\n", "case", "cycles", "max ovl %", "max KE [erg]",
           "outcome");
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        struct bench_model m = m0;
        m.dt = cases[k].dt;
        m.eps = cases[k].eps;
        m.mu_s = cases[k].mu_s;
        m.amplitude = cases[k].A;
        m.omega = cases[k].omega;
        m.k_n = BENCH_KN * cases[k].kfac;
        m.rho_intruder = cases[k].rho_i;
        struct cycle_result r;
        shake_cycles(&b, &m, cases[k].cycles, &r);
        const char *outcome = r.status < 0 ? "refused by dem_world_start (DEM_ERR_INVALID)"
                              : r.status  ? "stopped: DEM_ERR_UNSTABLE"
                              : r.garbage ? "GARBAGE (non-finite or escaped)"
                                          : "bounded";
        printf("%-30s %8.2g %12.3f %12.4g  %s\n", cases[k].name, cases[k].cycles,
               100 * r.max_overlap, r.max_ke, outcome);
        if (r.status > 0)
            printf("%-30s   %s\n", "", r.err);
        fflush(stdout);
    }
    bench_bed_free(&b);
    return 0;
}
