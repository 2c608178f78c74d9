/* SPDX-License-Identifier: MIT
 * The default bed of the benchmarks: pour, cache, build a shaking world, export to the peers.
 *
 * Pouring: n_small spheres of 1 cm and one 3 cm intruder (on the axis, at the bottom), placed
 * without overlap on a jittered square lattice filling z0 .. z0 + height inside the cylinder,
 * fall under 980 cm/s^2 with M14's contact model onto a static floor, inside a static
 * cylinder, until the kinetic energy per particle is below 0.5 m (1 cm/s)^2 (and at least the
 * free-fall time has passed). The settled positions are saved; velocities are dropped.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench.h"

void bench_model_default(struct bench_model *m)
{
    *m = (struct bench_model){.k_n = BENCH_KN, .dt = BENCH_DT, .eps = 0.5, .mu_s = 0.7,
                              .mu_r = 0.1, .mu_t = 0, .amplitude = BENCH_A,
                              .omega = BENCH_OMEGA, .rho_intruder = BENCH_RHO, .n_threads = 1};
}

double bench_cpu(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double bench_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double sphere_mass(double r, double rho)
{
    return 4.0 / 3.0 * M_PI * r * r * r * rho;
}

void bench_bed_free(struct bench_bed *b)
{
    free(b->x);
    free(b->mass);
    free(b->tags);
    memset(b, 0, sizeof *b);
}

static int bed_alloc(struct bench_bed *b, size_t n)
{
    b->n = n;
    b->x = calloc(n ? n : 1, sizeof *b->x);
    b->mass = calloc(n ? n : 1, sizeof *b->mass);
    b->tags = calloc(n ? n : 1, sizeof *b->tags);
    return b->x && b->mass && b->tags ? 0 : -1;
}

struct dem_world *bench_world(const struct bench_bed *b, const struct bench_model *m)
{
    return bench_world_at(b, m, NULL, NULL, 0);
}

struct dem_world *bench_world_at(const struct bench_bed *b, const struct bench_model *m,
                                 const double (*v)[4], const double (*om)[4], double t0)
{
    struct dem_config cfg;
    dem_config_init(&cfg);
    cfg.dt = m->dt;
    cfg.n_threads = m->n_threads;
    const char *skin = getenv("BENCH_SKIN"); /* [cm]; unset: the engine's default (0.1 r_min) */
    if (skin && *skin)
        cfg.skin = atof(skin);
    cfg.materials[0] = (struct dem_material){.eps_n = m->eps, .eps_t = m->eps, .mu_s = m->mu_s,
                                             .mu_r = m->mu_r, .mu_t = m->mu_t, .k_n = m->k_n};
    cfg.gravity = (struct dem_gravity){.kind = DEM_GRAVITY_CONSTANT, .g = {0, 0, -BENCH_G}};
    struct dem_motion mo = {.kind = DEM_MOTION_STATIC, .direction = {0, 0, 1}};
    if (m->amplitude > 0)
        mo = (struct dem_motion){.kind = DEM_MOTION_SINE, .amplitude = m->amplitude,
                                 .omega = m->omega, .direction = {0, 0, 1}};
    cfg.n_walls = 2;
    cfg.walls[0] = (struct dem_wall){.kind = DEM_WALL_PLANE, .normal = {0, 0, 1}, .motion = mo};
    cfg.walls[1] = (struct dem_wall){.kind = DEM_WALL_CYLINDER, .normal = {0, 0, 1},
                                     .radius = b->r_cyl, .motion = mo};
    struct dem_world *w = dem_world_create(b->n);
    if (!w || dem_world_configure(w, &cfg)) {
        fprintf(stderr, "bench: %s\n", dem_world_error(w));
        dem_world_free(w);
        return NULL;
    }
    for (size_t i = 0; i < b->n; i++) {
        double mass = b->mass[i];
        if (b->tags[i] & DEM_TAG_INTRUDER)
            mass = sphere_mass(b->x[i][3], m->rho_intruder);
        struct dem_particle p = {.x = {b->x[i][0], b->x[i][1], b->x[i][2]},
                                 .radius = b->x[i][3], .mass = mass, .tags = b->tags[i],
                                 .layer = -1};
        for (int k = 0; k < 3 && v; k++) {
            p.v[k] = v[i][k];
            p.w[k] = om[i][k];
        }
        if (dem_world_add_particle(w, &p)) {
            fprintf(stderr, "bench: %s\n", dem_world_error(w));
            dem_world_free(w);
            return NULL;
        }
    }
    if (dem_world_start(w, t0)) {
        fprintf(stderr, "bench: %s\n", dem_world_error(w));
        dem_world_free(w);
        return NULL;
    }
    return w;
}

int bench_bed_pour(struct bench_bed *b, size_t n_small, double r_cyl, double z0, double height,
                   uint64_t seed, const struct bench_model *m)
{
    struct bench_bed init = {.r_cyl = r_cyl};
    if (bed_alloc(&init, n_small + 1))
        return -1;
    uint64_t s = seed * 6364136223846793005ull + 1442695040888963407ull;
    const double r = 0.5, gap = 0.2, cell = 2 * r + gap, jit = 0.4 * gap;
    /* lattice points per layer inside the cylinder */
    double pts[4096][2];
    size_t n_pts = 0;
    int half = (int)(r_cyl / cell) + 1;
    for (int a = -half; a <= half; a++)
        for (int c = -half; c <= half; c++) {
            double px = a * cell, py = c * cell;
            if (sqrt(px * px + py * py) <= r_cyl - r - jit - 0.01 && n_pts < 4096) {
                pts[n_pts][0] = px;
                pts[n_pts][1] = py;
                n_pts++;
            }
        }
    size_t layers = (n_small + n_pts - 1) / n_pts + 3; /* + room the intruder takes */
    double dz = height / (double)layers;
    if (dz < cell)
        dz = cell;
    init.x[0][0] = init.x[0][1] = 0;
    init.x[0][2] = z0 + 1.5;
    init.x[0][3] = 1.5;
    init.mass[0] = sphere_mass(1.5, BENCH_RHO);
    init.tags[0] = DEM_TAG_INTRUDER;
    size_t k = 1;
    for (size_t l = 0; k <= n_small; l++) {
        double z = z0 + r + gap + dz * (double)l;
        for (size_t q = 0; q < n_pts && k <= n_small; q++) {
            double p[3] = {pts[q][0], pts[q][1], z};
            for (int d = 0; d < 3; d++) {
                s = s * 6364136223846793005ull + 1442695040888963407ull;
                p[d] += jit * ((double)(s >> 11) * 0x1p-53 - 0.5) * 2;
            }
            double dx = p[0], dy = p[1], dd = p[2] - init.x[0][2];
            if (dx * dx + dy * dy + dd * dd < (2.0 + gap) * (2.0 + gap))
                continue; /* leave the intruder room */
            memcpy(init.x[k], p, sizeof p);
            init.x[k][3] = r;
            init.mass[k] = sphere_mass(r, BENCH_RHO);
            k++;
        }
    }
    struct bench_model pm = *m;
    pm.amplitude = 0;
    pm.n_threads = 1;
    struct dem_world *w = bench_world(&init, &pm);
    bench_bed_free(&init);
    if (!w)
        return -1;
    double t_fall = sqrt(2 * (z0 + height) / BENCH_G), e_tol = 0.5 * sphere_mass(r, BENCH_RHO);
    double t0 = bench_now();
    for (;;) {
        if (dem_world_advance(w, 2000)) {
            fprintf(stderr, "bench: pour: %s\n", dem_world_error(w));
            dem_world_free(w);
            return -1;
        }
        struct dem_diagnostics d;
        dem_world_diagnostics(w, &d);
        double t = dem_world_time(w);
        if ((t > t_fall && d.kinetic_energy < e_tol * (double)(n_small + 1)) || t > 4 * t_fall) {
            fprintf(stderr, "bench: poured %zu spheres: t = %.3f s, KE = %.3g erg, %.1f s wall\n",
                    n_small + 1, t, d.kinetic_energy, bench_now() - t0);
            break;
        }
    }
    struct dem_particles_view v = dem_world_particles(w);
    if (bed_alloc(b, v.n)) {
        dem_world_free(w);
        return -1;
    }
    b->r_cyl = r_cyl;
    for (size_t i = 0; i < v.n; i++) {
        memcpy(b->x[i], v.x[i], sizeof b->x[i]);
        b->mass[i] = v.mass[i];
        b->tags[i] = v.tags[i];
    }
    dem_world_free(w);
    return 0;
}

int bench_bed_save(const struct bench_bed *b, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "regolith-bed 1 %zu %.17g\n", b->n, b->r_cyl);
    for (size_t i = 0; i < b->n; i++)
        fprintf(f, "%.17g %.17g %.17g %.17g %.17g %u\n", b->x[i][0], b->x[i][1], b->x[i][2],
                b->x[i][3], b->mass[i], b->tags[i]);
    return fclose(f) ? -1 : 0;
}

int bench_bed_load(struct bench_bed *b, const char *path)
{
    FILE *f = fopen(path, "r");
    size_t n;
    double rc;
    if (!f)
        return -1;
    if (fscanf(f, "regolith-bed 1 %zu %lg", &n, &rc) != 2 || bed_alloc(b, n)) {
        fclose(f);
        return -1;
    }
    b->r_cyl = rc;
    for (size_t i = 0; i < n; i++)
        if (fscanf(f, "%lg %lg %lg %lg %lg %u", &b->x[i][0], &b->x[i][1], &b->x[i][2],
                   &b->x[i][3], &b->mass[i], &b->tags[i]) != 6) {
            fclose(f);
            bench_bed_free(b);
            return -1;
        }
    fclose(f);
    return 0;
}

int bench_bed_cached(struct bench_bed *b, const char *path, size_t n_small, double r_cyl,
                     double z0, double height)
{
    if (bench_bed_load(b, path) == 0)
        return 0;
    struct bench_model m;
    bench_model_default(&m);
    m.n_threads = 0;
    if (bench_bed_pour(b, n_small, r_cyl, z0, height, 1, &m))
        return -1;
    return bench_bed_save(b, path);
}

/* The peers' inputs share one particle list: id type diameter density x y z. */
static int write_atoms(FILE *f, const struct bench_bed *b, const struct bench_model *m,
                       int liggghts)
{
    double zmax = 0;
    for (size_t i = 0; i < b->n; i++)
        zmax = fmax(zmax, b->x[i][2]);
    double L = b->r_cyl + 0.5;
    fprintf(f, "regolith bed, %zu spheres\n\n%zu atoms\n1 atom types\n\n", b->n, b->n);
    fprintf(f, "%.6f %.6f xlo xhi\n%.6f %.6f ylo yhi\n%.6f %.6f zlo zhi\n\n", -L, L, -L, L,
            liggghts ? -2.0 : -1.5, liggghts ? 200.0 : fmax(60.0, 2 * zmax + 10));
    fprintf(f, "Atoms\n\n");
    for (size_t i = 0; i < b->n; i++) {
        double r = b->x[i][3];
        double rho = (b->tags[i] & DEM_TAG_INTRUDER) ? m->rho_intruder : BENCH_RHO;
        if (liggghts) /* LIGGGHTS atom_style sphere: id type diameter density x y z */
            fprintf(f, "%zu 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2 * r, rho, b->x[i][0],
                    b->x[i][1], b->x[i][2]);
        else /* LAMMPS atom_style sphere: id type diameter density x y z */
            fprintf(f, "%zu 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2 * r, rho, b->x[i][0],
                    b->x[i][1], b->x[i][2]);
    }
    return 0;
}

static FILE *open_in(const char *dir, const char *name)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return fopen(path, "w");
}

/* The run schedule every code follows: WARM steps untimed, BLOCKS timed runs of STEPS, then one
 * more run of STEPS that samples the bed every 1000 steps (kept out of the timed runs: a peer's
 * thermo with compute contact/atom costs a neighbour build per sample). Thermo columns: step,
 * atoms (a lost atom is an error), kinetic energy, kinetic energy in the container's frame [erg],
 * particle-particle contacts. */
static void write_schedule(FILE *f, uint64_t warm, uint64_t steps, int blocks)
{
    fprintf(f, "thermo 0\nrun %llu\n", (unsigned long long)warm);
    for (int k = 0; k < blocks; k++)
        fprintf(f, "run %llu\n", (unsigned long long)steps);
    fprintf(f, "thermo 1000\nrun %llu\n", (unsigned long long)steps);
}

int bench_export_lammps(const struct bench_bed *b, const struct bench_model *m, uint64_t warm,
                        uint64_t steps, int blocks, const char *dir)
{
    FILE *f = open_in(dir, "bed.lammps.data");
    if (!f)
        return -1;
    write_atoms(f, b, m, 0);
    fclose(f);
    f = open_in(dir, "in.lammps");
    if (!f)
        return -1;
    /* LAMMPS 2021 has no restitution-based damping for hooke: `damping velocity` takes C_n
     * itself, exact for the small-small pairs (and, in the walls' own fixes, small-wall);
     * C_t = x_gamma_t C_n with x_gamma_t = sqrt(k_t / k_n), exact at eps_t = eps_n. */
    double kt = 2.0 / 7.0 * m->k_n, xgt = sqrt(2.0 / 7.0);
    double ms = sphere_mass(0.5, BENCH_RHO);
    double cn_pp = dem_damping_coefficient(m->eps, m->k_n, 0.5 * ms);
    double cn_pw = dem_damping_coefficient(m->eps, m->k_n, ms);
    fprintf(f,
            "# regolith bench: M14 default bed, LAMMPS pair granular (closest model)\n"
            "units cgs\natom_style sphere\nboundary f f fm\nnewton off\ncomm_modify vel yes\n"
            "read_data bed.lammps.data\n"
            "pair_style granular\n"
            "pair_coeff * * hooke %.9g %.9g tangential linear_history %.9g %.9g %.9g "
            "damping velocity rolling sds %.9g 0 %.9g\n"
            "neighbor 0.05 bin\nneigh_modify delay 0 every 1 check yes\n"
            "fix grav all gravity %.9g vector 0 0 -1\n"
            "fix int all nve/sphere\n",
            m->k_n, cn_pp, kt, xgt, m->mu_s, kt, m->mu_r, BENCH_G);
    char cyl[64];
    snprintf(cyl, sizeof cyl, "zcylinder %.9g", b->r_cyl);
    for (int wall = 0; wall < 2; wall++)
        fprintf(f,
                "fix %s all wall/gran granular hooke %.9g %.9g tangential linear_history %.9g "
                "%.9g %.9g damping velocity rolling sds %.9g 0 %.9g %s wiggle z %.9g %.9g\n",
                wall ? "cyl" : "floor", m->k_n, cn_pw, kt, xgt, m->mu_s, kt, m->mu_r,
                wall ? cyl : "zplane 0.0 NULL", m->amplitude, 2 * M_PI / m->omega);
    /* Lab frame, walls moved by wall/gran's wiggle. LAMMPS's wiggle is z = A (1 - cos(omega t)),
     * velocity A omega sin(omega t): the container starts at rest at its lowest point, a quarter
     * period behind regolith's z = A sin(omega t) (and 1 cm higher on average, which changes
     * nothing). So the warm-up runs a quarter period longer, and every timed block then starts
     * and ends at the drive phase regolith's and LIGGGHTS's blocks do. The frame kinetic energy
     * subtracts the container's velocity v_c from every particle's: KE - P_z v_c + M v_c^2 / 2. */
    uint64_t quarter = (uint64_t)llround(0.5 * M_PI / m->omega / m->dt);
    fprintf(f,
            "timestep %.9g\n"
            "variable vc equal %.9g*sin(%.9g*step*dt)\n"
            "variable kef equal ke-mass(all)*vcm(all,z)*v_vc+0.5*mass(all)*v_vc*v_vc\n"
            "compute cn all contact/atom\ncompute cs all reduce sum c_cn\n"
            "variable contacts equal c_cs/2\n"
            "thermo_style custom step atoms ke v_kef v_contacts\n"
            "thermo_modify lost error norm no\n",
            m->dt, m->amplitude * m->omega, m->omega);
    warm += quarter;
    write_schedule(f, warm, steps, blocks);
    return fclose(f) ? -1 : 0;
}

int bench_export_liggghts(const struct bench_bed *b, const struct bench_model *m,
                          uint64_t warm, uint64_t steps, int blocks, const char *dir)
{
    FILE *f = open_in(dir, "bed.liggghts.data");
    if (!f)
        return -1;
    write_atoms(f, b, m, 1);
    fclose(f);
    f = open_in(dir, "in.liggghts");
    if (!f)
        return -1;
    double kt = 2.0 / 7.0 * m->k_n;
    double mu_ss = 0.5 * sphere_mass(0.5, BENCH_RHO);
    double le = log(m->eps);
    double cn = -2 * le * sqrt(m->k_n * mu_ss / (M_PI * M_PI + le * le));
    double ct = -2 * le * sqrt(kt * mu_ss / (M_PI * M_PI + le * le));
    /* walls: LIGGGHTS 3.8's wall fix has no absolute damping; it multiplies gamma by the
     * particle's mass, so gamma = C / m_small is exact for small spheres on a wall */
    double ms = 2 * mu_ss;
    double cn_w = dem_damping_coefficient(m->eps, m->k_n, ms), ct_w = dem_damping_coefficient(m->eps, kt, ms);
    /* In the container's frame the walls are static and gravity carries the shaking. The lab
     * container moves as z_c = A sin(omega t), so a particle's acceleration relative to it is
     * g_lab - z_c'' = -g + A omega^2 sin(omega t), and the bed, at rest in the lab, starts with
     * v - z_c'(0) = -A omega (exact for a rigidly translating container). LIGGGHTS's
     * `fix gravity MAG vector x y z` normalises the vector (a variable in it only flips the
     * sign of a fixed |MAG|), so the time dependence goes into the magnitude along -z:
     * MAG(t) = g - A omega^2 sin(omega t). The box is 200 cm tall so that nothing thrown up
     * leaves it, and a lost atom stops the run (thermo_modify lost error). */
    fprintf(f,
            "# regolith bench: M14 default bed, LIGGGHTS hooke/stiffness (closest model)\n"
            "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
            "communicate single vel yes\nunits cgs\n"
            "read_data bed.liggghts.data\n"
            "neighbor 0.05 bin\nneigh_modify delay 0\n"
            "fix m1 all property/global kn peratomtypepair 1 %.9g\n"
            "fix m2 all property/global kt peratomtypepair 1 %.9g\n"
            "fix m3 all property/global gamman_abs peratomtypepair 1 %.9g\n"
            "fix m4 all property/global gammat_abs peratomtypepair 1 %.9g\n"
            "fix m3w all property/global gamman peratomtypepair 1 %.9g\n"
            "fix m4w all property/global gammat peratomtypepair 1 %.9g\n"
            "fix m5 all property/global coefficientFriction peratomtypepair 1 %.9g\n"
            "fix m6 all property/global coefficientRollingFriction peratomtypepair 1 %.9g\n"
            "pair_style gran model hooke/stiffness tangential history rolling_friction cdt "
            "absolute_damping on\n"
            "pair_coeff * *\n"
            "timestep %.9g\n"
            "fix floor all wall/gran model hooke/stiffness tangential history "
            "rolling_friction cdt primitive type 1 zplane 0.0\n"
            "fix cyl all wall/gran model hooke/stiffness tangential history "
            "rolling_friction cdt primitive type 1 zcylinder %.9g 0 0\n"
            "variable gm equal %.9g-%.9g*sin(%.9g*step*dt)\n"
            "fix grav all gravity v_gm vector 0 0 -1\n"
            "fix int all nve/sphere\n"
            "velocity all set 0 0 %.9g units box\n"
            "compute cn all contact/atom\ncompute cs all reduce sum c_cn\n"
            "variable contacts equal c_cs/2\nvariable kef equal ke\n"
            "thermo_style custom step atoms ke v_kef v_contacts\n"
            "thermo_modify lost error norm no\n",
            m->k_n, kt, cn, ct, cn_w / ms, ct_w / ms, m->mu_s, m->mu_r, m->dt, b->r_cyl, BENCH_G,
            m->amplitude * m->omega * m->omega, m->omega, -m->amplitude * m->omega);
    write_schedule(f, warm, steps, blocks);
    return fclose(f) ? -1 : 0;
}
