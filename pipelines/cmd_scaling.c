/* SPDX-License-Identifier: MIT
 * `regolith scaling gravity` and `regolith scaling critical-speed` (issue 6; M14 §3.3, §3.5;
 * physics.md §8): plan the pours and shaking runs, run them in a pool of processes
 * (scaling_pool.c), resume after an interruption, and turn the run files into laws
 * (scaling_collect.c) and a summary page (scaling_page.c).
 *
 * gravity: the experiment at (w~, A~) = (3, 1) in the gravity of each body of data/bodies.csv
 * named, with the Earth bed of each seed rescaled to the body's units (dem_bed_rescale) and
 * k_n, k_t ∝ a_g, dt ∝ 1/sqrt(a_g), so that each run is the Earth run in other units: the
 * dimensionless trajectories must coincide and the rise speed go as a_g^(1/2). A second variant
 * keeps k_n, k_t and dt at the Earth values (same bed, same shaking groups).
 * critical-speed: rise speed against v~_osc = A~ w~ over A~ = 1, w~ = 1..4 and w~ = 3,
 * A~ = 0.5..3, several seeds each, and v~_c as the zero crossing of the weighted line.
 * Exit codes: 0 ok, 1 a run failed or the sweep was interrupted, 2 usage error. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "convection_run.h"
#include "pipeline_util.h"
#include "scaling_pipeline.h"
#include "sweep_dir.h"

static const char *const default_bodies[] = {"earth", "moon", "ceres", "sylvia", "eros",
                                             "itokawa"};

static void help(FILE *f)
{
    fputs(
        "usage: regolith scaling gravity [OPTIONS]\n"
        "       regolith scaling critical-speed [--bed default|shallow|deep|wide] [OPTIONS]\n"
        "       regolith scaling critical-speed --from DIR [DIR options] -o FIG.png\n"
        "                                   (refit Fig. 9 from sweep tables; see its --help)\n"
        "       regolith scaling convection RUN.h5 [-o DIR]   (one run's convection and mixing;\n"
        "                                                     see its --help)\n"
        "\n"
        "gravity: the Brazil-nut experiment at (w~, A~) = (3, 1) under the gravity of Earth (the\n"
        "  bed scene's, 980 cm/s^2 as in M14), the Moon, Ceres, Sylvia, Eros and Itokawa\n"
        "  (data/bodies.csv). Each seed's bed is poured on Earth and rescaled to every body\n"
        "  with k_n, k_t ∝ a_g and dt ∝ 1/sqrt(a_g), so each run is the Earth run in other\n"
        "  units. Prints how far the dimensionless trajectories (heights in d_s against\n"
        "  cycle) depart from Earth's, and beta of rise speed ∝ a_g^beta against 1/2. A second\n"
        "  variant keeps k_n, k_t and dt at Earth's values (same beds) and shows how far the\n"
        "  results move. Prints the `regolith report itokawa eros --rise-law C,BETA` command\n"
        "  with the measured law.\n"
        "critical-speed: rise speed against v~_osc = A~ w~ for A~ = 1, w~ = 1..4 and w~ = 3,\n"
        "  A~ = 0.5..3, several seeds each (one Earth bed per seed), then v~_c +- se as the zero\n"
        "  crossing of the weighted straight line (scaling_fit_crossing).\n"
        "\n"
        "The command writes its plan (DIR/plan.ini, DIR/base.ini) and runs it through the\n"
        "`regolith sweep` engine: DIR also answers `regolith sweep status` and `sweep collect`.\n"
        "Runs are independent processes, --jobs at a time. Rerunning the same command resumes:\n"
        "finished runs (the run file reads back) are kept, interrupted ones continue from their\n"
        "checkpoints (Ctrl-C or SIGTERM checkpoints them), and the summary is rebuilt from the\n"
        "run files. Output in DIR: summary.h5, summary.json, summary.html, PNG plots, runs/\n"
        "(run files), beds/, scenes/ (each run's scene: `regolith run` reruns it), logs/.\n"
        "\n"
        "options:\n"
        "  -o, --output DIR        output folder (default results/scaling-<command>[-quick])\n"
        "  -j, --jobs N            processes at a time (default: the CPUs this process may use)\n"
        "  --slurm [--partition P] [--time T] [--array-max M] [--chunk K] [--sbatch-arg A]\n"
        "                          submit the runs as Slurm job arrays instead (as `regolith\n"
        "                          sweep run --slurm`); rerun the command without --slurm when\n"
        "                          they are done to write the summary\n"
        "  --slurm-dry-run         write and print the Slurm scripts, submit nothing\n"
        "  --quick                 a small bed (data/scenes/quick.ini: 300 spheres, 7 cm\n"
        "                          cylinder, at most 60 cycles, stop on surfacing): minutes\n"
        "  --test-size             a tiny bed (120 spheres) and a few cycles: seconds; what the\n"
        "                          test suite runs (not for results)\n"
        "  --seeds N               beds (seeds) per point (gravity: 1, critical-speed: 3; with\n"
        "                          --quick 1 and 2)\n"
        "  --seed S                first seed (default: the scene's)\n"
        "  --cycles N              cycles at most (default 150; --quick 60)\n"
        "  --checkpoint-minutes M  checkpoint each run every M minutes (default 5)\n"
        "  --scene FILE            use this scene as the bed instead (its shaking is replaced)\n"
        "  --quiet                 no progress on stderr\n"
        "gravity:\n"
        "  --bodies LIST           comma-separated bodies, Earth first (default\n"
        "                          earth,moon,ceres,sylvia,eros,itokawa); NAME:A_G is a gravity\n"
        "                          of your own in cm/s^2, e.g. mars:371\n"
        "  --fixed-k LIST|none     bodies of the fixed-k_n variant (default moon,ceres,sylvia;\n"
        "                          --quick moon,ceres; --test-size moon); its cost per cycle\n"
        "                          grows as 1/sqrt(a_g): Sylvia's is 14 x, Itokawa's 350 x "
        "Earth's\n"
        "critical-speed:\n"
        "  --bed NAME              default, shallow, deep or wide (data/scenes/NAME.ini)\n"
        "  --omegas LIST           w~ values at A~ = 1 (default 1,1.5,2,2.5,3,3.5,4; --quick\n"
        "                          1,2,3,4)\n"
        "  --amplitudes LIST       A~ values at w~ = 3 (default 0.5,1,1.5,2,2.5,3; --quick\n"
        "                          0.5,2,3)\n"
        "\n"
        "examples:\n"
        "  regolith scaling gravity --quick\n"
        "  regolith scaling gravity --seeds 3 -j 8 -o results/gravity\n"
        "  regolith scaling critical-speed --quick --seeds 3\n"
        "  regolith scaling critical-speed --bed shallow -j 16\n"
        "\n"
        "exit codes: 0 ok, 1 a run failed or the sweep was interrupted (rerun to resume),\n"
        "2 usage error\n",
        f);
}

struct opts {
    enum sp_mode mode;
    const char *out, *scene, *bed;
    int jobs, quick, test_size, quiet;
    uint64_t jobs64;
    struct sw_slurm slurm;
    long seeds;
    int have_seed;
    uint64_t seed;
    double cycles, ckpt_min;
    char bodies[SP_MAX_BODIES][32];
    size_t n_bodies;
    char fixed[SP_MAX_BODIES][32];
    size_t n_fixed;
    int fixed_given;
    double omegas[SP_MAX_GRID], amps[SP_MAX_GRID];
    size_t n_omegas, n_amps;
};

__attribute__((format(printf, 1, 2))) static int usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "regolith scaling: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n(see regolith scaling --help)\n");
    va_end(ap);
    return EXIT_USAGE;
}

static int parse_list_names(const char *v, char (*out)[32], size_t *n)
{
    *n = 0;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", v);
    for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        if (*n == SP_MAX_BODIES || strlen(t) >= 32 || !*t)
            return -1;
        snprintf(out[(*n)++], 32, "%s", t);
    }
    return *n ? 0 : -1;
}

static int parse_list_numbers(const char *v, double *out, size_t *n)
{
    *n = 0;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", v);
    for (char *save = NULL, *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        char *end;
        double x = strtod(t, &end);
        if (*end || !(x > 0) || !isfinite(x) || *n == SP_MAX_GRID)
            return -1;
        out[(*n)++] = x;
    }
    return *n ? 0 : -1;
}

static int parse_number(const char *v, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(v, &end);
    return end != v && !*end && !errno && isfinite(*x);
}

/* One option of either sub-command (id from cli_next, value val): 0 taken, else an exit code. */
static int take_option(struct opts *o, int id, const char *val)
{
    double x;
    int b = sw_backend_take(id, val, &o->jobs64, &o->slurm, "regolith scaling");
    if (b < 0)
        return EXIT_USAGE;
    if (b) {
        o->jobs = (int)o->jobs64;
        return 0;
    }
    switch (id) {
    case 'o':
        if (!*val)
            return usage_error("--output needs a folder");
        o->out = val;
        return 0;
    case OPT_SCALING_QUICK: o->quick = 1; return 0;
    case OPT_SCALING_TEST_SIZE: o->test_size = 1; return 0;
    case 'q': o->quiet = 1; return 0;
    case OPT_SCALING_SEEDS:
        if (!parse_number(val, &x) || x < 1 || x > 1000 || x != floor(x))
            return usage_error("--seeds must be a whole number in 1..1000, got '%s'", val);
        o->seeds = (long)x;
        return 0;
    case OPT_SCALING_SEED:
        if (!parse_number(val, &x) || x < 0 || x > 1e15 || x != floor(x))
            return usage_error("--seed must be a whole number >= 0, got '%s'", val);
        o->seed = (uint64_t)x;
        o->have_seed = 1;
        return 0;
    case OPT_SCALING_CYCLES:
        if (!parse_number(val, &o->cycles) || !(o->cycles >= 1) || o->cycles > 1e6)
            return usage_error("--cycles must be a number in 1..1e6, got '%s'", val);
        return 0;
    case OPT_SCALING_CHECKPOINT_MINUTES:
        if (!parse_number(val, &o->ckpt_min) || !(o->ckpt_min > 0))
            return usage_error("--checkpoint-minutes must be > 0, got '%s'", val);
        return 0;
    case OPT_SCALING_SCENE: o->scene = val; return 0;
    case OPT_SCALING_BODIES:
        if (parse_list_names(val, o->bodies, &o->n_bodies))
            return usage_error("--bodies needs a comma-separated list of body keys, got '%s'",
                               val);
        return 0;
    case OPT_SCALING_FIXED_K:
        o->fixed_given = 1;
        if (!strcmp(val, "none"))
            o->n_fixed = 0;
        else if (parse_list_names(val, o->fixed, &o->n_fixed))
            return usage_error("--fixed-k needs a comma-separated list of bodies or 'none', got "
                               "'%s'", val);
        return 0;
    case OPT_SCALING_BED:
        if (strcmp(val, "default") && strcmp(val, "shallow") && strcmp(val, "deep") &&
            strcmp(val, "wide"))
            return usage_error("--bed must be default, shallow, deep or wide, got '%s'", val);
        o->bed = val;
        return 0;
    case OPT_SCALING_OMEGAS:
        if (parse_list_numbers(val, o->omegas, &o->n_omegas))
            return usage_error("--omegas needs positive numbers separated by commas, got '%s'",
                               val);
        return 0;
    case OPT_SCALING_AMPLITUDES:
        if (parse_list_numbers(val, o->amps, &o->n_amps))
            return usage_error("--amplitudes needs positive numbers separated by commas, got "
                               "'%s'", val);
        return 0;
    }
    return EXIT_USAGE;
}

/* 0 parsed, -1 --help printed, else an exit code. */
static int parse_opts(int argc, char **argv, struct opts *o)
{
    memset(o, 0, sizeof *o);
    o->seeds = -1;
    o->ckpt_min = 5;
    if (argc < 2)
        return usage_error("name a sub-command: gravity or critical-speed");
    if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
        help(stdout);
        return -1;
    }
    if (!strcmp(argv[1], "gravity"))
        o->mode = SP_GRAVITY;
    else if (!strcmp(argv[1], "critical-speed"))
        o->mode = SP_CRITICAL;
    else
        return usage_error("unknown sub-command '%s' (gravity or critical-speed)", argv[1]);
    struct cli_parser cp;
    cli_begin(&cp, o->mode == SP_GRAVITY ? "scaling gravity" : "scaling critical-speed", argc - 1,
              argv + 1);
    const char *val;
    for (int c; (c = cli_next(&cp, &val)) != CLI_END;) {
        if (c == 'h') {
            help(stdout);
            return -1;
        }
        int rc = c == CLI_ERROR ? EXIT_USAGE : take_option(o, c, val);
        if (rc)
            return rc;
    }
    if (optind + 1 < argc)
        return usage_error("unexpected argument '%s'", argv[optind + 1]);
    if (o->quick && o->test_size)
        return usage_error("give --quick or --test-size, not both");
    if (o->scene && (o->quick || o->test_size || o->bed))
        return usage_error("--scene replaces the bed of --quick, --test-size and --bed");
    if (o->bed && (o->quick || o->test_size))
        return usage_error("--quick and --test-size use their own small bed; drop --bed");
    if (sw_backend_check(&o->slurm, o->jobs64, "regolith scaling"))
        return EXIT_USAGE;
    return 0;
}

/* ------------------------------------------------------------------ plans ----- */

static int load_base(const struct opts *o, struct dem_scene *s)
{
    char path[SP_PATH];
    struct dem_error err = {0};
    if (o->scene)
        snprintf(path, sizeof path, "%s", o->scene);
    else
        snprintf(path, sizeof path, "%s/scenes/%s.ini", pipeline_data_dir(),
                 o->quick || o->test_size ? "quick" : o->bed ? o->bed : "default");
    if (dem_scene_load(s, path, &err)) {
        fprintf(stderr, "regolith scaling: %s", err.message);
        return -1;
    }
    if (o->test_size) {
        /* a tiny bed: 120 spheres in a 6 cm cylinder, poured from 5-25 cm */
        s->particles.count = 120;
        s->container.radius = 3;
        s->pour.z_min = 5;
        s->pour.z_max = 25;
        snprintf(s->name, sizeof s->name, "test-size");
    }
    return 0;
}

static struct sp_job *add_job(struct sp_plan *p)
{
    if (p->n_jobs == p->cap_jobs) {
        size_t cap = p->cap_jobs ? 2 * p->cap_jobs : 64;
        void *q = realloc(p->jobs, cap * sizeof *p->jobs);
        if (!q)
            return NULL;
        p->jobs = q;
        p->cap_jobs = cap;
    }
    struct sp_job *j = &p->jobs[p->n_jobs++];
    memset(j, 0, sizeof *j);
    j->dep = -1;
    j->group = -1;
    j->fd = -1;
    return j;
}

/* The common part of every job scene: one thread, no snapshots, the plan's stop rule. */
static void job_scene_common(const struct sp_plan *p, const struct opts *o, struct dem_scene *s,
                             uint64_t seed, const char *name)
{
    s->seed = seed;
    s->numerics.threads = 1;
    s->output.snapshot_every = 0;
    s->output.checkpoint_minutes = o->ckpt_min;
    s->stop.cycles = p->cycles;
    s->stop.on_surface = p->on_surface;
    snprintf(s->name, sizeof s->name, "%.63s", name);
}

static void set_shaking(struct dem_scene *s, double omega_t, double amplitude_t)
{
    s->shaking.amplitude = 0;
    s->shaking.omega = 0;
    s->shaking.amplitude_ratio = amplitude_t;
    s->shaking.omega_ratio = omega_t;
}

/* A body of bodies.csv by key, or NAME:A_G for a gravity of one's own [cm s^-2]. */
static int body_gravity(char *key, double *a_g, char *label, size_t len)
{
    char *colon = strchr(key, ':');
    if (colon) {
        *colon = '\0';
        if (!*key || !parse_number(colon + 1, a_g) || !(*a_g > 0)) {
            fprintf(stderr, "regolith scaling: --bodies: '%s:%s' needs NAME:A_G with a_g > 0 in "
                            "cm s^-2\n",
                    key, colon + 1);
            return -1;
        }
        snprintf(label, len, "%.31s", key);
        return 1;
    }
    struct dem_scene s;
    dem_scene_defaults(&s);
    s.gravity.kind = DEM_SCENE_GRAVITY_BODY;
    snprintf(s.gravity.body, sizeof s.gravity.body, "%.31s", key);
    struct dem_error err = {0};
    if (pipeline_gravity(&s, a_g, &err)) {
        fprintf(stderr, "regolith scaling: --bodies: %s\n", err.message);
        return -1;
    }
    snprintf(label, len, "%.31s", key);
    if (label[0] >= 'a' && label[0] <= 'z')
        label[0] = (char)(label[0] - 'a' + 'A');
    return 0;
}

static struct sp_job *add_pour(struct sp_plan *p, const struct opts *o,
                               const struct dem_scene *base, double a_g, uint64_t seed)
{
    struct sp_job *j = add_job(p);
    if (!j)
        return NULL;
    snprintf(j->name, sizeof j->name, "bed-s%llu", (unsigned long long)seed);
    j->kind = SP_POUR;
    j->scene = *base;
    job_scene_common(p, o, &j->scene, seed, j->name);
    j->a_g = a_g;
    j->cost = sp_pour_cost(&j->scene, a_g);
    snprintf(j->out_path, sizeof j->out_path, "%s/beds/%s.h5", p->out_dir, j->name);
    return j;
}

static int plan_gravity(struct sp_plan *p, const struct opts *o, struct dem_scene *base)
{
    size_t nb = o->n_bodies;
    char bodies[SP_MAX_BODIES][32];
    if (nb)
        memcpy(bodies, o->bodies, sizeof bodies);
    else {
        nb = sizeof default_bodies / sizeof *default_bodies;
        for (size_t i = 0; i < nb; i++)
            snprintf(bodies[i], 32, "%s", default_bodies[i]);
    }
    static const char *const def_fixed[] = {"moon", "ceres", "sylvia"};
    char fixed[SP_MAX_BODIES][32];
    size_t nf = o->fixed_given ? o->n_fixed : o->test_size ? 1 : o->quick ? 2 : 3;
    for (size_t i = 0; i < nf; i++)
        snprintf(fixed[i], 32, "%s", o->fixed_given ? o->fixed[i] : def_fixed[i]);
    if (nb > SP_MAX_BODIES || nf > SP_MAX_BODIES)
        return usage_error("at most %d bodies", SP_MAX_BODIES);
    if (strcmp(bodies[0], "earth"))
        return usage_error("--bodies must start with earth, the reference run");
    if (nb < 3)
        return usage_error("--bodies needs at least three bodies for the fit of beta");
    double a_g[SP_MAX_BODIES];
    char label[SP_MAX_BODIES][32];
    int custom[SP_MAX_BODIES];
    for (size_t b = 1; b < nb; b++)
        if ((custom[b] = body_gravity(bodies[b], &a_g[b], label[b], sizeof label[b])) < 0)
            return EXIT_USAGE;
    /* Earth is the bed's own gravity: 980 cm/s^2 in every scene of data/scenes, M14's value
     * (bodies.csv's GM/R^2 is 982), so the Earth run is the scene's own run */
    struct dem_error gerr = {0};
    if (base->gravity.kind != DEM_SCENE_GRAVITY_VECTOR || pipeline_gravity(base, &a_g[0], &gerr))
        return usage_error("the bed's scene must have a constant gravity vector (Earth's)");
    custom[0] = 1;
    snprintf(label[0], sizeof label[0], "Earth");
    for (size_t i = 0; i < nf; i++) {
        int known = 0;
        for (size_t b = 1; b < nb; b++)
            known |= !strcmp(fixed[i], bodies[b]);
        if (!known)
            return usage_error("--fixed-k body '%s' is not among --bodies (other than earth)",
                               fixed[i]);
    }
    p->a_ref = a_g[0];
    /* the reference: the base bed shaken at (3, 1) on Earth */
    struct dem_scene earth = *base;
    set_shaking(&earth, 3, 1);
    struct dem_scene_derived d;
    struct dem_error err = {0};
    if (dem_scene_derive(&earth, p->a_ref, &d, &err)) {
        fprintf(stderr, "regolith scaling: %s", err.message);
        return EXIT_USAGE;
    }
    p->k_n_ref = d.k_n;
    p->dt_ref = d.dt;
    earth.numerics.k_n = d.k_n;
    earth.numerics.k_t = d.k_t;
    earth.numerics.dt = d.dt;
    earth.output.observe_every = d.observe_every;
    /* groups: scaled for every body, fixed-k for the chosen ones (Earth's is the scaled run) */
    for (size_t b = 0; b < nb; b++) {
        struct sp_group *g = &p->groups[p->n_groups++];
        snprintf(g->key, sizeof g->key, "%s", bodies[b]);
        snprintf(g->label, sizeof g->label, "%s", label[b]);
        g->variant = SP_SCALED;
        g->a_g = a_g[b];
        g->omega_t = 3;
        g->amplitude_t = 1;
        g->v_osc_t = 3;
    }
    for (size_t i = 0; i < nf; i++) {
        size_t b = 1;
        while (strcmp(bodies[b], fixed[i]))
            b++;
        struct sp_group *g = &p->groups[p->n_groups++];
        snprintf(g->key, sizeof g->key, "%s", bodies[b]);
        snprintf(g->label, sizeof g->label, "%s (Earth k_n)", label[b]);
        g->variant = SP_FIXED_K;
        g->a_g = a_g[b];
        g->omega_t = 3;
        g->amplitude_t = 1;
        g->v_osc_t = 3;
    }
    for (size_t si = 0; si < p->n_seeds; si++) {
        uint64_t seed = p->seed0 + si;
        size_t pour_index = p->n_jobs;
        if (!add_pour(p, o, &earth, p->a_ref, seed))
            return EXIT_RUN_ERROR;
        for (size_t gi = 0; gi < p->n_groups; gi++) {
            const struct sp_group *g = &p->groups[gi];
            struct sp_job *j = add_job(p);
            if (!j)
                return EXIT_RUN_ERROR;
            snprintf(j->name, sizeof j->name, "%s-%s-s%llu", g->key,
                     g->variant == SP_SCALED ? "scaled" : "fixedk", (unsigned long long)seed);
            j->kind = SP_RUN;
            j->group = (int)gi;
            j->seed_index = (int)si;
            j->dep = (int)pour_index;
            j->scene = earth;
            j->a_g = g->a_g;
            double q = g->a_g / p->a_ref;
            if (gi > 0) {
                size_t b = 0;
                while (b + 1 < nb && strcmp(bodies[b], g->key))
                    b++;
                if (custom[b]) {
                    j->scene.gravity.kind = DEM_SCENE_GRAVITY_VECTOR;
                    j->scene.gravity.vector[0] = j->scene.gravity.vector[1] = 0;
                    j->scene.gravity.vector[2] = -g->a_g;
                } else {
                    j->scene.gravity.kind = DEM_SCENE_GRAVITY_BODY;
                    snprintf(j->scene.gravity.body, sizeof j->scene.gravity.body, "%s", g->key);
                }
                if (g->variant == SP_SCALED) {
                    j->scene.numerics.k_n = d.k_n * q;
                    j->scene.numerics.k_t = d.k_t * q;
                    j->scene.numerics.dt = d.dt / sqrt(q);
                } else {
                    j->scene.output.observe_every = 0; /* 100 a cycle of its own */
                }
            }
            job_scene_common(p, o, &j->scene, seed, j->name);
            j->cost = sp_run_cost(&j->scene, j->a_g);
            snprintf(j->out_path, sizeof j->out_path, "%s/runs/%s.h5", p->out_dir, j->name);
            if (gi == 0) {
                snprintf(j->bed_path, sizeof j->bed_path, "%s", p->jobs[pour_index].out_path);
            } else {
                j->rescale = 1;
                snprintf(j->bed_path, sizeof j->bed_path, "%s/beds/%s.h5", p->out_dir, j->name);
            }
        }
    }
    return 0;
}

static int plan_critical(struct sp_plan *p, const struct opts *o, struct dem_scene *base)
{
    static const double full_w[] = {1, 1.5, 2, 2.5, 3, 3.5, 4}, full_a[] = {0.5, 1, 1.5, 2, 2.5, 3};
    static const double quick_w[] = {1, 2, 3, 4}, quick_a[] = {0.5, 2, 3};
    static const double test_w[] = {2, 3}, test_a[] = {2};
    const double *w = full_w, *a = full_a;
    size_t nw = 7, na = 6;
    if (o->quick)
        w = quick_w, nw = 4, a = quick_a, na = 3;
    if (o->test_size)
        w = test_w, nw = 2, a = test_a, na = 1;
    if (o->n_omegas)
        w = o->omegas, nw = o->n_omegas;
    if (o->n_amps)
        a = o->amps, na = o->n_amps;
    double a_g;
    struct dem_error err = {0};
    if (pipeline_gravity(base, &a_g, &err)) {
        fprintf(stderr, "regolith scaling: %s\n", err.message);
        return EXIT_USAGE;
    }
    p->a_ref = a_g;
    for (size_t i = 0; i < nw + na; i++) {
        double wt = i < nw ? w[i] : 3, at = i < nw ? 1 : a[i - nw];
        int dup = 0;
        for (size_t g = 0; g < p->n_groups; g++)
            dup |= p->groups[g].omega_t == wt && p->groups[g].amplitude_t == at;
        if (dup)
            continue;
        struct sp_group *g = &p->groups[p->n_groups++];
        snprintf(g->key, sizeof g->key, "w%g-A%g", wt, at);
        snprintf(g->label, sizeof g->label, "w~=%g A~=%g", wt, at);
        g->variant = SP_SCALED;
        g->a_g = a_g;
        g->omega_t = wt;
        g->amplitude_t = at;
        g->v_osc_t = wt * at;
    }
    if (p->n_groups < 3)
        return usage_error("critical-speed needs at least three (w~, A~) points, got %zu",
                           p->n_groups);
    for (size_t si = 0; si < p->n_seeds; si++) {
        uint64_t seed = p->seed0 + si;
        size_t pour_index = p->n_jobs;
        if (!add_pour(p, o, base, a_g, seed))
            return EXIT_RUN_ERROR;
        for (size_t gi = 0; gi < p->n_groups; gi++) {
            const struct sp_group *g = &p->groups[gi];
            struct sp_job *j = add_job(p);
            if (!j)
                return EXIT_RUN_ERROR;
            snprintf(j->name, sizeof j->name, "%s-s%llu", g->key, (unsigned long long)seed);
            j->kind = SP_RUN;
            j->group = (int)gi;
            j->seed_index = (int)si;
            j->dep = (int)pour_index;
            j->scene = *base;
            set_shaking(&j->scene, g->omega_t, g->amplitude_t);
            job_scene_common(p, o, &j->scene, seed, j->name);
            j->a_g = a_g;
            j->cost = sp_run_cost(&j->scene, a_g);
            snprintf(j->out_path, sizeof j->out_path, "%s/runs/%s.h5", p->out_dir, j->name);
            snprintf(j->bed_path, sizeof j->bed_path, "%s", p->jobs[pour_index].out_path);
        }
    }
    return 0;
}

/* ------------------------------------------------------------- the command ----- */

struct key_list {
    char section[64][32], key[64][32], value[64][DEM_TEXT_LEN];
    size_t n;
};

static int list_cb(void *ctx, const struct dem_scene_key *k)
{
    struct key_list *l = ctx;
    if (!strcmp(k->section, "scene")) /* name and seed are the plan's */
        return 0;
    size_t i = l->n < 64 ? l->n++ : 63;
    snprintf(l->section[i], 32, "%s", k->section);
    snprintf(l->key[i], 32, "%s", k->key);
    snprintf(l->value[i], DEM_TEXT_LEN, "%s", k->value);
    return 0;
}

/* DIR/base.ini (the first run's scene) and DIR/plan.ini: a zip axis for every scene key whose
 * value differs between the points (seed index 0's runs, one per group). */
static int write_plan(const struct sp_plan *p, const struct opts *o, char *path, size_t len)
{
    size_t ng = p->n_groups;
    static struct key_list lists[2 * SP_MAX_BODIES + 2 * SP_MAX_GRID];
    const struct sp_job *first = NULL;
    for (size_t g = 0; g < ng; g++) {
        const struct sp_job *j = NULL;
        for (size_t k = 0; k < p->n_jobs && !j; k++)
            if (p->jobs[k].kind == SP_RUN && p->jobs[k].group == (int)g &&
                p->jobs[k].seed_index == 0)
                j = &p->jobs[k];
        if (!j)
            return -1;
        if (!g)
            first = j;
        memset(&lists[g], 0, sizeof lists[g]);
        dem_scene_each(&j->scene, list_cb, &lists[g]);
    }
    char base[SP_PATH + 32];
    snprintf(base, sizeof base, "%s/base.ini", p->out_dir);
    struct dem_scene b = first->scene;
    b.seed = p->seed0;
    snprintf(b.name, sizeof b.name, "scaling-%s", p->mode == SP_GRAVITY ? "gravity"
                                                                         : "critical-speed");
    size_t need = dem_scene_format(&b, NULL, 0);
    char *text = malloc(need);
    if (!text)
        return -1;
    dem_scene_format(&b, text, need);
    FILE *f = fopen(base, "w");
    int bad = !f || fputs(text, f) < 0;
    if (f && fclose(f))
        bad = 1;
    free(text);
    snprintf(path, len, "%s/plan.ini", p->out_dir);
    f = bad ? NULL : fopen(path, "w");
    if (!f) {
        fprintf(stderr, "regolith scaling: cannot write %s and %s\n", base, path);
        return -1;
    }
    fprintf(f, "# written by: %s\n# the same sweep by hand: regolith sweep run %s -o DIR\n",
            p->command, path);
    fprintf(f, "[plan]\nname = %s\nscene = base.ini\ncombine = zip\nseeds = %llu..%llu\n",
            b.name, (unsigned long long)p->seed0,
            (unsigned long long)(p->seed0 + p->n_seeds - 1));
    fprintf(f, "cycles = %.17g\nstop = %s\ncheckpoint_minutes = %.17g\nbeds = %s\n", p->cycles,
            p->on_surface ? "surfaced" : "cycles", o->ckpt_min,
            p->mode == SP_GRAVITY ? "rescaled" : "poured");
    size_t n_axes = 0;
    for (size_t k = 0; k < lists[0].n; k++) {
        int differs = 0;
        for (size_t g = 1; g < ng; g++)
            differs |= strcmp(lists[g].value[k], lists[0].value[k]) != 0;
        if (!differs)
            continue;
        fprintf(f, "\n[axis %s_%s]\nkeys = %s.%s\nvalues = ", lists[0].section[k],
                lists[0].key[k], lists[0].section[k], lists[0].key[k]);
        for (size_t g = 0; g < ng; g++)
            fprintf(f, "%s%s", g ? ",\n    " : "", /* one a line: inih reads 200 */
                    lists[g].value[k][0] ? lists[g].value[k] : "\"\"");
        fprintf(f, "\n");
        n_axes++;
    }
    if (!n_axes) /* one point: an axis of one value */
        fprintf(f, "\n[axis point]\nkeys = stop.persist\nvalues = %llu\n",
                (unsigned long long)first->scene.stop.persist);
    bad = fclose(f) != 0;
    return bad ? -1 : 0;
}

int cmd_scaling(int argc, char **argv)
{
    if (argc >= 2 && !strcmp(argv[1], "convection")) /* one run's convection (convection_run.c) */
        return cmd_scaling_convection(argc - 1, argv + 1);
    if (argc >= 2 &&
        !strcmp(argv[1], "critical-speed")) /* refit from tables (scaling_critical.c) */
        for (int i = 2; i < argc; i++)
            if (!strcmp(argv[i], "--from") || !strncmp(argv[i], "--from=", 7))
                return cmd_scaling_critical_from(argc - 1, argv + 1);
    static struct opts o;
    int rc = parse_opts(argc, argv, &o);
    if (rc < 0)
        return EXIT_OK;
    if (rc)
        return rc;
    static struct sp_plan plan;
    memset(&plan, 0, sizeof plan);
    plan.mode = o.mode;
    plan.quick = o.quick;
    plan.test_size = o.test_size;
    plan.quiet = o.quiet;
    plan.n_workers = o.jobs ? o.jobs : sweep_default_jobs();
    static char out_default[SP_PATH];
    snprintf(out_default, sizeof out_default, "results/scaling-%s%s",
             o.mode == SP_GRAVITY ? "gravity" : "critical-speed",
             o.quick ? "-quick" : o.test_size ? "-test" : "");
    plan.out_dir = o.out ? o.out : out_default;
    size_t used = (size_t)snprintf(plan.command, sizeof plan.command, "regolith");
    for (int i = 0; i < argc && used < sizeof plan.command; i++)
        used += (size_t)snprintf(plan.command + used, sizeof plan.command - used, " %s", argv[i]);
    plan.n_seeds = o.seeds > 0 ? (size_t)o.seeds
                   : o.mode == SP_GRAVITY ? 1
                   : o.quick || o.test_size ? (o.test_size ? 1 : 2)
                                            : 3;
    plan.cycles = o.cycles > 0 ? o.cycles : o.test_size ? (o.mode == SP_GRAVITY ? 2 : 3)
                                          : o.quick     ? 60
                                                        : 150;
    plan.on_surface = !(o.test_size && o.mode == SP_GRAVITY);
    struct dem_scene base;
    if (load_base(&o, &base))
        return EXIT_USAGE;
    snprintf(plan.base_name, sizeof plan.base_name, "%s", base.name);
    plan.seed0 = o.have_seed ? o.seed : base.seed;
    rc = o.mode == SP_GRAVITY ? plan_gravity(&plan, &o, &base) : plan_critical(&plan, &o, &base);
    if (rc) {
        free(plan.jobs);
        return rc;
    }
    /* the plan, run through the sweep engine: DIR/base.ini is the first run's scene, and one
     * zip axis per scene key that differs between the points */
    if (pipeline_make_dirs(plan.out_dir)) {
        fprintf(stderr, "regolith scaling: cannot create the folder '%s': %s\n", plan.out_dir,
                strerror(errno));
        free(plan.jobs);
        return EXIT_RUN_ERROR;
    }
    char plan_path[SP_PATH + 32];
    if (write_plan(&plan, &o, plan_path, sizeof plan_path)) {
        free(plan.jobs);
        return EXIT_RUN_ERROR;
    }
    struct sw_manifest m;
    int submitted = 0, n_bad = 0;
    rc = sweep_execute(plan_path, plan.out_dir, o.jobs, 0, o.quiet, &o.slurm, "scaling", &m,
                       &submitted, &n_bad);
    if (o.slurm.on || (rc && rc != EXIT_RUN_ERROR) || !m.runs || (rc && !n_bad)) {
        if (submitted)
            fprintf(stderr, "regolith scaling: when the jobs are done, run the same command "
                            "without --slurm (it finds every run finished) to write the summary; "
                            "`regolith sweep status %s` follows them\n",
                    plan.out_dir);
        sw_manifest_free(&m);
        free(plan.jobs);
        return rc;
    }
    /* the analysis reads the runs the engine made: point i is group i */
    free(plan.jobs);
    plan.jobs = NULL;
    plan.n_jobs = plan.cap_jobs = 0;
    struct dem_error merr = {0};
    if (m.n_points != plan.n_groups || sw_plan_jobs(&m, 0, m.n_runs, 1, &plan, &merr)) {
        fprintf(stderr, "regolith scaling: the sweep in %s does not match the plan: %s\n",
                plan.out_dir,
                m.n_points != plan.n_groups ? "other points" : dem_error_message(&merr));
        sw_manifest_free(&m);
        free(plan.jobs);
        return EXIT_RUN_ERROR;
    }
    sw_manifest_free(&m);
    for (size_t k = 0; k < plan.n_jobs; k++)
        plan.jobs[k].state = sp_job_finished(&plan.jobs[k], NULL) == 1 ? SP_DONE : SP_FAILED;
    static struct sp_analysis an;
    memset(&an, 0, sizeof an);
    int status = n_bad ? EXIT_RUN_ERROR : EXIT_OK;
    /* the sweep's table of every run (the finished ones measured, the others empty rows) is
     * what the fits read: one path from the run files to the numbers */
    struct sw_manifest mc;
    static struct sw_table table;
    size_t missing = 0;
    char path[SP_PATH + 32];
    struct dem_error err = {0};
    if (sw_manifest_read(plan.out_dir, &mc, &err) || sw_collect(&mc, &missing, &err) ||
        sw_table_read(plan.out_dir, &table, &err)) {
        fprintf(stderr, "regolith scaling: the sweep table: %s\n", dem_error_message(&err));
        sw_manifest_free(&mc);
        status = EXIT_RUN_ERROR;
        goto done;
    }
    sw_manifest_free(&mc);
    if (sp_analyse(&plan, &table, &an)) {
        fprintf(stderr, "regolith scaling: out of memory in the analysis\n");
        status = EXIT_RUN_ERROR;
        goto done;
    }
    snprintf(path, sizeof path, "%s/summary.h5", plan.out_dir);
    if (sp_write_summary_h5(&plan, &an, path, &err)) {
        fprintf(stderr, "regolith scaling: %s\n", dem_error_message(&err));
        status = EXIT_RUN_ERROR;
    }
    if (sp_write_plots(&plan, &an, &err)) {
        fprintf(stderr, "regolith scaling: plots: %s\n", dem_error_message(&err));
        status = EXIT_RUN_ERROR;
    }
    snprintf(path, sizeof path, "%s/summary.json", plan.out_dir);
    if (sp_write_json(&plan, &an, path, &err)) {
        fprintf(stderr, "regolith scaling: %s\n", dem_error_message(&err));
        status = EXIT_RUN_ERROR;
    }
    snprintf(path, sizeof path, "%s/summary.html", plan.out_dir);
    if (sp_write_html(&plan, &an, path, &err)) {
        fprintf(stderr, "regolith scaling: %s\n", dem_error_message(&err));
        status = EXIT_RUN_ERROR;
    }
    sp_print_results(&plan, &an);
    if (an.n_failed_read) {
        fprintf(stderr, "regolith scaling: %zu finished run file%s could not be read (see above)\n",
                an.n_failed_read, an.n_failed_read == 1 ? "" : "s");
        status = EXIT_RUN_ERROR;
    }
    if (n_bad)
        fprintf(stderr, "regolith scaling: %d job%s failed or skipped (see above); the summary "
                        "covers the finished runs\n",
                n_bad, n_bad == 1 ? "" : "s");
done:
    sp_analysis_free(&an);
    sw_table_free(&table);
    free(plan.jobs);
    return status;
}
