/* SPDX-License-Identifier: MIT
 * `regolith sweep` (issue 12): sweep any scene keys over a plan file, on local cores (the
 * process pool of scaling_pool.c, the one engine) or as a Slurm job array, resumable, collected
 * into one table.
 *   sweep plan PLAN.ini              the expansion: runs, beds, estimated CPU-hours
 *   sweep run PLAN.ini -o DIR        run it (-j N local processes, or --slurm)
 *   sweep task DIR INDEX             one array task (what the Slurm script calls)
 *   sweep status DIR                 done / running / failed / pending
 *   sweep collect DIR                DIR/summary.csv, DIR/summary.h5 (status and collect:
 *                                    sweep_status.c)
 * Exit codes: 0 ok, 1 a run failed / not all done / interrupted, 2 usage or plan error. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <sched.h>
#include <signal.h>
#include <stddef.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "pipeline_util.h"
#include "sweep_dir.h"

void sweep_help(FILE *f)
{
    fputs(
        "usage: regolith sweep plan PLAN.ini [--test-size] [--runs]\n"
        "       regolith sweep plan --estimate PLAN.ini [PLAN.ini...] [--test-size]\n"
        "       regolith sweep run PLAN.ini -o DIR [-j N] [--test-size] [--quiet]\n"
        "       regolith sweep run PLAN.ini -o DIR --slurm [--partition P] [--time T]\n"
        "                          [--array-max M] [--chunk K] [--sbatch-arg ARG]... "
        "[--slurm-dry-run]\n"
        "       regolith sweep task DIR INDEX [--bed] [--chunk K]\n"
        "       regolith sweep status DIR\n"
        "       regolith sweep collect DIR\n"
        "       regolith sweep plot DIR [-o FILE.png] [--x AXIS] [--y COLUMN] [--z COLUMN]\n"
        "       regolith sweep --keys\n"
        "\n"
        "A plan (INI) names a base scene and axes of scene keys; every combination (product or\n"
        "zip) and seed is a run with a stable id (a hash of its full scene). A bed is poured\n"
        "once per seed and bed-defining values (container, particles, intruder, pour, springs,\n"
        "gravity) and shared by the runs that change only material, shaking or stop keys.\n"
        "\n"
        "  plan     print the expansion without running anything; --estimate: one line per\n"
        "           plan (runs, beds, CPU-hours at the plan's rate) and the total, for a\n"
        "           campaign of plans (e.g. data/plans/m14/*.ini)\n"
        "  run      local: -j processes at a time (default: the CPUs this process may use).\n"
        "           Rerun to resume: finished runs are kept, interrupted ones continue from\n"
        "           their checkpoints (Ctrl-C checkpoints them); a failed run is retried once.\n"
        "           --slurm: write DIR/beds.sbatch and DIR/sweep.sbatch (job arrays: the\n"
        "           pours, then the runs with --dependency=afterok), submit them with sbatch and\n"
        "           print the job ids; --slurm-dry-run prints the scripts and submits nothing.\n"
        "  task     one array task: the bed INDEX (--bed) or the runs INDEX*K .. INDEX*K+K-1\n"
        "  status   exit 0 only when every run is done\n"
        "  collect  one row per run and one per point (mean +- se of the rise cycle)\n"
        "  plot     a PNG figure of the table (see regolith sweep plot --help)\n"
        "  --test-size  the tiny bed (120 spheres) and at most 3 cycles: seconds a run\n"
        "\n"
        "example plan:\n"
        "  [plan]\n"
        "  name = restitution\n"
        "  scene = quick\n"
        "  seeds = 1..3\n"
        "  cycles = 60\n"
        "  stop = surfaced\n"
        "  [axis eps]\n"
        "  keys = material.eps_n, material.eps_t\n"
        "  values = 0.1:0.9:0.1\n"
        "\n"
        "examples:\n"
        "  regolith sweep plan data/plans/restitution.ini\n"
        "  regolith sweep plan --estimate data/plans/*.ini\n"
        "  regolith sweep run data/plans/restitution.ini -o results/eps -j 8\n"
        "  regolith sweep run data/plans/restitution.ini -o /scratch/eps --slurm --partition "
        "debug --time 2:00:00\n"
        "  regolith sweep status results/eps && regolith sweep collect results/eps\n"
        "\n"
        "exit codes: 0 ok, 1 a run failed or not all done, 2 usage or plan error\n",
        f);
}

int sweep_usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "regolith sweep: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n(see regolith sweep --help)\n");
    va_end(ap);
    return EXIT_USAGE;
}

int sweep_default_jobs(void)
{
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) {
        int n = CPU_COUNT(&set);
        if (n > 0)
            return n;
    }
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)n : 1;
}

/* ------------------------------------------------------------------ sweep plan ----- */

static int load_and_expand(const char *path, int test_size, struct sw_plan *p,
                           struct sw_expansion *x)
{
    static struct dem_error err;
    if (pipeline_explain_missing("plan", path, "plans", 0, &err)) {
        fprintf(stderr, "regolith sweep: %s\n", err.message);
        return EXIT_USAGE;
    }
    int rc = sw_plan_load(p, path, test_size, &err);
    if (rc) {
        fprintf(stderr, "%s", err.message);
        if (rc == -1)
            fprintf(stderr, "regolith sweep: the plan has errors (see `regolith sweep --keys`)\n");
        sw_plan_free(p);
        return EXIT_USAGE;
    }
    long bad = sw_expand(p, x, &err);
    if (bad < 0) {
        fprintf(stderr, "regolith sweep: out of memory expanding %s\n", path);
        sw_plan_free(p);
        return EXIT_RUN_ERROR;
    }
    if (bad) {
        fprintf(stderr, "%s", err.message);
        fprintf(stderr, "regolith sweep: %ld combination%s of %s fail%s the scene's validation; "
                        "nothing was run\n",
                bad, bad == 1 ? "" : "s", path, bad == 1 ? "s" : "");
        sw_expansion_free(x);
        sw_plan_free(p);
        return EXIT_USAGE;
    }
    return 0;
}

static int cmp_id(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* The run whose id is at id (an x->runs[].id). */
static size_t run_of(const struct sw_expansion *x, const char *id)
{
    const void *r = id - offsetof(struct sw_run, id);
    return (size_t)((const struct sw_run *)r - x->runs);
}

static int check_unique(const struct sw_plan *p, const struct sw_expansion *x)
{
    const char **ids = malloc((x->n_runs ? x->n_runs : 1) * sizeof *ids);
    if (!ids)
        return -1;
    for (size_t i = 0; i < x->n_runs; i++)
        ids[i] = x->runs[i].id;
    qsort(ids, x->n_runs, sizeof *ids, cmp_id);
    int bad = 0;
    for (size_t i = 0; i + 1 < x->n_runs && !bad; i++)
        if (!strcmp(ids[i], ids[i + 1])) {
            /* the plan's line: the values of the first axis where the two points differ */
            size_t r0 = run_of(x, ids[i]), r1 = run_of(x, ids[i + 1]), a = 0;
            while (a + 1 < p->n_axes && sw_point_value(p, x->runs[r0].point, a) ==
                                            sw_point_value(p, x->runs[r1].point, a))
                a++;
            fprintf(stderr, "%s:%d: [axis %s] values: points %zu and %zu give the same scene (run "
                            "%s): an axis repeats a value in another spelling, or two axes cancel "
                            "out\n",
                    p->path, p->axes[a].line, p->axes[a].name, x->runs[r0].point + 1,
                    x->runs[r1].point + 1, ids[i]);
            bad = 1;
        }
    free(ids);
    return bad;
}

/* One line per plan and the total: what a campaign of plans costs. */
static int sweep_estimate(char **paths, int n, int test_size)
{
    size_t runs = 0, beds = 0, n_ok = 0;
    double hours = 0;
    int rc = EXIT_OK;
    for (int i = 0; i < n; i++) {
        static struct sw_plan p;
        struct sw_expansion x;
        int r = load_and_expand(paths[i], test_size, &p, &x);
        if (!r && check_unique(&p, &x))
            r = EXIT_USAGE, sw_expansion_free(&x), sw_plan_free(&p);
        if (r) {
            rc = rc == EXIT_OK || r == EXIT_USAGE ? r : rc;
            continue;
        }
        double h = (x.run_cost + x.bed_cost) / p.rate / 3600;
        printf("%s: plan %s: %zu runs, %zu bed%s, at most %.3g CPU-hours (%.3g particle-steps "
               "at %.3g per CPU-second)\n",
               paths[i], p.name, x.n_runs, x.n_beds, x.n_beds == 1 ? "" : "s", h,
               x.run_cost + x.bed_cost, p.rate);
        runs += x.n_runs;
        beds += x.n_beds;
        hours += h;
        n_ok++;
        sw_expansion_free(&x);
        sw_plan_free(&p);
    }
    printf("total: %zu plan%s, %zu runs, %zu beds, at most %.3g CPU-hours", n_ok,
           n_ok == 1 ? "" : "s", runs, beds, hours);
    if (n_ok < (size_t)n)
        printf(" (%zu of %d plans have errors, see stderr; not counted)", (size_t)n - n_ok, n);
    printf("\n");
    return rc;
}

static int sweep_cmd_plan(int argc, char **argv)
{
    int test_size = 0, all = 0, estimate = 0;
    struct cli_parser cp;
    cli_begin(&cp, "sweep plan", argc, argv);
    const char *val;
    for (int c; (c = cli_next(&cp, &val)) != CLI_END;) {
        switch (c) {
        case OPT_SWEEP_TEST_SIZE: test_size = 1; break;
        case OPT_SWEEP_RUNS: all = 1; break;
        case OPT_SWEEP_ESTIMATE: estimate = 1; break;
        case 'h': sweep_help(stdout); return EXIT_OK;
        default: return EXIT_USAGE;
        }
    }
    int n_paths = argc - optind;
    char **paths = argv + optind;
    if (!n_paths)
        return sweep_usage_error("plan: give a plan file");
    if (estimate) {
        if (all)
            return sweep_usage_error("plan: --runs lists one plan's runs; drop it with --estimate");
        return sweep_estimate(paths, n_paths, test_size);
    }
    if (n_paths > 1)
        return sweep_usage_error("plan: one plan file, got '%s' and '%s' (--estimate takes several)",
                           paths[0], paths[1]);
    const char *path = paths[0];
    double t0 = pipeline_now();
    static struct sw_plan p;
    struct sw_expansion x;
    int rc = load_and_expand(path, test_size, &p, &x);
    if (rc)
        return rc;
    if (check_unique(&p, &x)) {
        sw_expansion_free(&x);
        sw_plan_free(&p);
        return EXIT_USAGE;
    }
    double t = pipeline_now() - t0;
    printf("plan %s (%s): %zu point%s x %zu seed%s = %zu runs (%s), %zu bed%s to pour\n", p.name,
           path, p.n_points, p.n_points == 1 ? "" : "s", p.n_seeds, p.n_seeds == 1 ? "" : "s",
           x.n_runs, p.zip ? "zip" : "product", x.n_beds, x.n_beds == 1 ? "" : "s");
    printf("base scene %s%s; %g cycles at most%s\n", p.scene_path,
           test_size ? " (--test-size: the tiny bed)" : "", p.base.stop.cycles,
           p.base.stop.on_surface ? ", stopping once the intruder has surfaced" : "");
    for (size_t a = 0; a < p.n_axes; a++) {
        printf("axis %s:", p.axes[a].name);
        for (size_t k = 0; k < p.axes[a].n_keys; k++)
            printf("%s %s.%s%s", k ? "," : "", p.axes[a].section[k], p.axes[a].key[k],
                   p.axes[a].bed[k] ? " (defines the bed)" : "");
        printf(" = ");
        size_t n = p.axes[a].n_values;
        for (size_t v = 0; v < n && v < 12; v++)
            printf("%s%s", v ? ", " : "", p.axes[a].values[v]);
        if (n > 12)
            printf(", ... (%zu values)", n);
        printf("\n");
    }
    double hours = (x.run_cost + x.bed_cost) / p.rate / 3600;
    printf("estimated CPU time at most %.3g CPU-hours (%.3g particle-steps: runs %.3g, pours "
           "%.3g, at %.3g particle-steps per CPU-second%s)\n",
           hours, x.run_cost + x.bed_cost, x.run_cost, x.bed_cost, p.rate,
           p.rate == SW_RATE_RECORDED ? ", recorded for the default run on one core" : "");
    size_t show = all || x.n_runs < 5 ? x.n_runs : 5;
    for (size_t i = 0; i < show; i++) {
        char vals[1024] = "";
        size_t u = 0;
        for (size_t a = 0; a < p.n_axes; a++)
            u += (size_t)snprintf(vals + u, u < sizeof vals ? sizeof vals - u : 0, "%s%s = %s",
                                  a ? ", " : "", p.axes[a].name,
                                  p.axes[a].values[sw_point_value(&p, x.runs[i].point, a)]);
        printf("  run %s: point %zu (%s), seed %llu, bed %s\n", x.runs[i].id,
               x.runs[i].point + 1, vals, (unsigned long long)x.runs[i].seed,
               x.beds[x.runs[i].bed].id);
    }
    if (x.n_runs > show)
        printf("  ... %zu more (--runs lists them all)\n", x.n_runs - show);
    printf("expanded in %.3f s\n", t);
    sw_expansion_free(&x);
    sw_plan_free(&p);
    return EXIT_OK;
}

/* ------------------------------------------------------------------ helpers ----- */

/* ------------------------------------------------------------------ sweep run ----- */

static int refuse_other_plan(const char *dir, const struct sw_plan *p,
                             const struct sw_expansion *x)
{
    struct sw_manifest old;
    struct dem_error err = {0};
    int rc = sw_manifest_read(dir, &old, &err);
    if (rc == -2)
        return 0;
    if (rc) {
        fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
        return 1;
    }
    const char **ids = malloc((x->n_runs ? x->n_runs : 1) * sizeof *ids);
    if (!ids) {
        sw_manifest_free(&old);
        return 1;
    }
    for (size_t i = 0; i < x->n_runs; i++)
        ids[i] = x->runs[i].id;
    qsort(ids, x->n_runs, sizeof *ids, cmp_id);
    int bad = 0;
    for (size_t i = 0; i < old.n_runs && !bad; i++) {
        const char *key = old.runs[i].id;
        if (!bsearch(&key, ids, x->n_runs, sizeof *ids, cmp_id)) {
            char vals[1024] = "";
            size_t u = 0;
            for (size_t a = 0; a < old.n_axes; a++)
                u += (size_t)snprintf(vals + u, u < sizeof vals ? sizeof vals - u : 0, "%s%s = %s",
                                      a ? ", " : "", old.axis_keys[a], old.runs[i].values[a]);
            fprintf(stderr,
                    "regolith sweep: %s holds another plan's runs (plan '%s' from %s): its run %s "
                    "(%s, seed %llu) is not in %s; give another -o folder\n",
                    dir, old.name, old.plan_path, key, vals,
                    (unsigned long long)old.runs[i].seed, p->path);
            bad = 1;
        }
    }
    free(ids);
    sw_manifest_free(&old);
    return bad;
}

static int prepare_dir(const char *dir, const struct sw_plan *p, const struct sw_expansion *x)
{
    const char *sub[] = {"", "/runs", "/beds", "/scenes", "/logs", "/state"};
    for (size_t i = 0; i < 6; i++) {
        char d[SP_PATH + 16];
        snprintf(d, sizeof d, "%s%s", dir, sub[i]);
        if (sw_make_dir(d)) {
            fprintf(stderr, "regolith sweep: cannot create the folder '%s': %s\n", d,
                    strerror(errno));
            return EXIT_RUN_ERROR;
        }
    }
    if (refuse_other_plan(dir, p, x))
        return EXIT_USAGE;
    for (size_t b = 0; b < x->n_beds; b++) {
        struct sw_paths ps;
        sw_paths(dir, x->beds[b].id, 1, &ps);
        if (sw_write_scene(ps.scene, &x->beds[b].scene)) {
            fprintf(stderr, "regolith sweep: cannot write %s\n", ps.scene);
            return EXIT_RUN_ERROR;
        }
    }
    for (size_t i = 0; i < x->n_runs; i++) {
        struct sw_paths ps;
        sw_paths(dir, x->runs[i].id, 0, &ps);
        if (sw_write_scene(ps.scene, &x->runs[i].scene)) {
            fprintf(stderr, "regolith sweep: cannot write %s\n", ps.scene);
            return EXIT_RUN_ERROR;
        }
    }
    struct dem_error err = {0};
    if (sw_manifest_write(dir, p, x, &err)) {
        fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
        return EXIT_RUN_ERROR;
    }
    return 0;
}

static int finished_states(struct sp_plan *plan, size_t *n_done)
{
    *n_done = 0;
    for (size_t k = 0; k < plan->n_jobs; k++) {
        struct sp_job *j = &plan->jobs[k];
        struct dem_error err = {0};
        int f = sp_job_finished(j, &err);
        if (f < 0) {
            fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
            return -1;
        }
        j->state = f ? SP_DONE : SP_QUEUED;
        j->was_done = f;
        j->fraction = f;
        *n_done += (size_t)f;
    }
    return 0;
}

int sweep_execute(const char *plan_path, const char *dir, int jobs, int test_size, int quiet,
                  const struct sw_slurm *so, const char *tag, struct sw_manifest *m,
                  int *submitted, int *n_bad)
{
    *submitted = 0;
    *n_bad = 0;
    memset(m, 0, sizeof *m);
    static struct sw_plan p;
    struct sw_expansion x;
    int rc = load_and_expand(plan_path, test_size, &p, &x);
    if (rc)
        return rc;
    struct dem_error err = {0};
    if (check_unique(&p, &x)) {
        rc = EXIT_USAGE;
        goto out;
    }
    if ((rc = prepare_dir(dir, &p, &x)))
        goto out;
    if (sw_manifest_read(dir, m, &err)) {
        fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
        rc = EXIT_RUN_ERROR;
        goto out;
    }
    if (so && so->on) {
        rc = sw_submit_slurm(dir, m, so);
        *submitted = rc == EXIT_OK && !so->dry;
        goto out;
    }
    static struct sp_plan plan;
    memset(&plan, 0, sizeof plan);
    plan.out_dir = dir;
    plan.quiet = quiet;
    plan.n_workers = jobs > 0 ? jobs : sweep_default_jobs();
    plan.tag = tag;
    static char state[SP_PATH + 16];
    snprintf(state, sizeof state, "%s/state", dir);
    plan.state_dir = state;
    if (sw_plan_jobs(m, 0, m->n_runs, 1, &plan, &err)) {
        fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
        rc = EXIT_RUN_ERROR;
        free(plan.jobs);
        goto out;
    }
    size_t n_done;
    if (finished_states(&plan, &n_done)) {
        rc = EXIT_USAGE;
        free(plan.jobs);
        goto out;
    }
    if (!quiet)
        fprintf(stderr, "%s %s: %zu runs and %zu bed%s, %zu already finished; %d at a time; "
                        "output in %s\n",
                tag, p.name, m->n_runs, m->n_beds, m->n_beds == 1 ? "" : "s", n_done,
                plan.n_workers, dir);
    int interrupted = 0;
    *n_bad = sp_pool_run(&plan, &interrupted);
    size_t fin = 0;
    for (size_t k = 0; k < plan.n_jobs; k++)
        fin += plan.jobs[k].state == SP_DONE;
    if (interrupted) {
        fprintf(stderr, "regolith %s: interrupted with %zu of %zu jobs finished; run the same "
                        "command again to resume\n",
                tag, fin, plan.n_jobs);
        rc = EXIT_RUN_ERROR;
    } else if (*n_bad) {
        fprintf(stderr, "regolith %s: %d job%s failed twice (see `regolith sweep status %s`); "
                        "the others are finished\n",
                tag, *n_bad, *n_bad == 1 ? "" : "s", dir);
        rc = EXIT_RUN_ERROR;
    }
    free(plan.jobs);
out:
    sw_expansion_free(&x);
    sw_plan_free(&p);
    return rc;
}

static int sweep_run_plan(const char *plan_path, const char *dir, int jobs, int test_size,
                          int quiet, const struct sw_slurm *so)
{
    struct sw_manifest m;
    int submitted, n_bad;
    int rc = sweep_execute(plan_path, dir, jobs, test_size, quiet, so, "sweep", &m, &submitted,
                           &n_bad);
    if (rc == EXIT_OK && !(so && so->on)) {
        size_t missing = 0;
        struct dem_error err = {0};
        if (sw_collect(&m, &missing, &err)) {
            fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
            rc = EXIT_RUN_ERROR;
        } else if (!quiet) {
            fprintf(stderr, "sweep %s: all %zu runs done; table in %s/summary.csv and "
                            "%s/summary.h5\n",
                    m.name, m.n_runs, dir, dir);
        }
    }
    sw_manifest_free(&m);
    return rc;
}

int sw_backend_take(int id, const char *value, uint64_t *jobs, struct sw_slurm *so,
                    const char *prefix)
{
    struct dem_error e = {0};
    uint64_t *target = NULL, hi = 1000000;
    const char *name = NULL;
    switch (id) {
    case OPT_BK_SLURM: so->on = 1; return 1;
    case OPT_BK_SLURM_DRY_RUN: so->on = so->dry = 1; return 1;
    case OPT_BK_PARTITION: so->partition = value; return 1;
    case OPT_BK_TIME: so->time = value; return 1;
    case OPT_BK_SBATCH_ARG:
        if (so->n_extra == sizeof so->extra / sizeof so->extra[0]) {
            fprintf(stderr, "%s: at most %zu --sbatch-arg\n", prefix,
                    sizeof so->extra / sizeof so->extra[0]);
            return -1;
        }
        so->extra[so->n_extra++] = value;
        return 1;
    case 'j': target = jobs, hi = SW_MAX_JOBS, name = "--jobs"; break;
    case OPT_BK_ARRAY_MAX: target = &so->array_max, name = "--array-max"; break;
    case OPT_BK_CHUNK: target = &so->chunk, name = "--chunk"; break;
    default: return 0;
    }
    if (pipeline_parse_u64(name, value, 1, hi, target, &e)) {
        fprintf(stderr, "%s: %s\n", prefix, e.message);
        return -1;
    }
    return 1;
}

int sw_backend_check(const struct sw_slurm *so, uint64_t jobs, const char *prefix)
{
    if (!so->on && (so->partition || so->time || so->array_max || so->chunk || so->n_extra)) {
        fprintf(stderr, "%s: --partition, --time, --array-max, --chunk and --sbatch-arg go with "
                        "--slurm\n", prefix);
        return -1;
    }
    if (so->on && jobs) {
        fprintf(stderr, "%s: -j is for local runs; with --slurm each task is one process\n",
                prefix);
        return -1;
    }
    return 0;
}

static int sweep_cmd_run(int argc, char **argv)
{
    const char *dir = NULL;
    int test_size = 0, quiet = 0;
    uint64_t jobs = 0;
    static struct sw_slurm so;
    memset(&so, 0, sizeof so);
    struct cli_parser cp;
    cli_begin(&cp, "sweep run", argc, argv);
    const char *v;
    for (int c; (c = cli_next(&cp, &v)) != CLI_END;) {
        int b = c == CLI_ERROR ? 0 : sw_backend_take(c, v, &jobs, &so, "regolith sweep run");
        if (b < 0)
            return EXIT_USAGE;
        if (b)
            continue;
        switch (c) {
        case 'o': dir = v; break;
        case OPT_SWEEP_TEST_SIZE: test_size = 1; break;
        case 'q': quiet = 1; break;
        case 'h': sweep_help(stdout); return EXIT_OK;
        default: return EXIT_USAGE;
        }
    }
    if (optind >= argc)
        return sweep_usage_error("run: give a plan file");
    if (argc - optind > 1)
        return sweep_usage_error("run: one plan file, got '%s' and '%s'", argv[optind],
                           argv[optind + 1]);
    if (!dir || !*dir)
        return sweep_usage_error("run: give the output folder with -o DIR");
    if (sw_backend_check(&so, jobs, "regolith sweep run"))
        return EXIT_USAGE;
    return sweep_run_plan(argv[optind], dir, (int)jobs, test_size, quiet, &so);
}

/* ------------------------------------------------------------------ sweep task ----- */

static int sweep_cmd_task(int argc, char **argv)
{
    int bed = 0;
    uint64_t chunk = 1, index = 0;
    struct dem_error e = {0};
    struct cli_parser cp;
    cli_begin(&cp, "sweep task", argc, argv);
    const char *v;
    for (int c; (c = cli_next(&cp, &v)) != CLI_END;) {
        switch (c) {
        case OPT_SWEEP_BED: bed = 1; break;
        case OPT_SWEEP_CHUNK:
            if (pipeline_parse_u64("--chunk", v, 1, 1000000, &chunk, &e))
                return sweep_usage_error("%s", e.message);
            break;
        case 'h': sweep_help(stdout); return EXIT_OK;
        default: return EXIT_USAGE;
        }
    }
    if (argc - optind > 2)
        return sweep_usage_error("task: DIR INDEX, got a third argument '%s'", argv[optind + 2]);
    if (argc - optind < 2)
        return sweep_usage_error("task: give DIR and INDEX");
    const char *dir = argv[optind], *index_text = argv[optind + 1];
    if (pipeline_parse_u64("INDEX", index_text, 0, UINT64_MAX / 2, &index, &e))
        return sweep_usage_error("%s", e.message);
    struct sw_manifest m;
    struct dem_error err = {0};
    if (sw_manifest_read(dir, &m, &err)) {
        fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
        return EXIT_USAGE;
    }
    size_t lo = 0, hi = 0;
    if (!bed) {
        /* INDEX * K could wrap past 2^64 (to runs 0..K-1): compare INDEX with the task count */
        if (index >= (m.n_runs + chunk - 1) / chunk) {
            sw_manifest_free(&m);
            return sweep_usage_error("task: INDEX %llu is past the %zu runs (%llu tasks of %llu)",
                                     (unsigned long long)index, m.n_runs,
                                     (unsigned long long)((m.n_runs + chunk - 1) / chunk),
                                     (unsigned long long)chunk);
        }
        lo = (size_t)(index * chunk);
        hi = lo + (size_t)chunk > m.n_runs ? m.n_runs : lo + (size_t)chunk;
    } else if (index >= m.n_beds) {
        size_t nb = m.n_beds;
        sw_manifest_free(&m);
        return sweep_usage_error("task: bed INDEX %llu is past the %zu beds", (unsigned long long)index,
                           nb);
    }
    static struct sp_plan plan;
    memset(&plan, 0, sizeof plan);
    plan.out_dir = dir;
    plan.tag = "sweep task";
    char state[SP_PATH + 16];
    snprintf(state, sizeof state, "%s/state", dir);
    plan.state_dir = state;
    if (sw_plan_jobs(&m, lo, hi, bed, &plan, &err)) {
        fprintf(stderr, "regolith sweep: %s\n", dem_error_message(&err));
        sw_manifest_free(&m);
        free(plan.jobs);
        return EXIT_RUN_ERROR;
    }
    size_t n_done;
    if (finished_states(&plan, &n_done)) {
        sw_manifest_free(&m);
        free(plan.jobs);
        return EXIT_USAGE;
    }
    pipeline_stop_reset();
    pipeline_catch_stop_signals();
    int rc = EXIT_OK;
    for (size_t k = 0; k < plan.n_jobs && !pipeline_stop_requested(); k++) {
        struct sp_job *j = &plan.jobs[k];
        if (bed ? (j->kind != SP_POUR || k != index) : j->kind != SP_RUN)
            continue;
        if (j->state == SP_DONE) {
            fprintf(stderr, "sweep task: %s is finished (%s)\n", j->name, j->out_path);
            continue;
        }
        if (j->kind == SP_RUN && plan.jobs[j->dep].state != SP_DONE) {
            fprintf(stderr, "sweep task: %s: its bed %s is not poured (the beds job failed?)\n",
                    j->name, plan.jobs[j->dep].out_path);
            snprintf(j->message, sizeof j->message, "its bed %.400s is not poured",
                     plan.jobs[j->dep].out_path);
            sp_job_record(&plan, j, 1);
            rc = EXIT_RUN_ERROR;
            continue;
        }
        char log[SP_PATH + 64];
        snprintf(log, sizeof log, "%s/logs/%s.log", dir, j->name);
        int lf = open(log, O_WRONLY | O_CREAT | O_APPEND, 0666);
        int saved = dup(2);
        fprintf(stderr, "sweep task: start %s\n", j->name);
        int st = -1;
        for (int attempt = 0; attempt < 2 && st != 0 && st != 3; attempt++) {
            if (lf >= 0) {
                fflush(stderr);
                dup2(lf, 2);
            }
            st = sp_job_execute(&plan, k);
            fflush(stderr);
            if (saved >= 0)
                dup2(saved, 2);
            if (st == 1 && attempt == 0)
                fprintf(stderr, "sweep task: %s failed (%s); retrying it once\n", j->name,
                        j->message);
        }
        if (lf >= 0)
            close(lf);
        if (saved >= 0)
            close(saved);
        if (st == 0) {
            j->state = SP_DONE;
            sp_job_record(&plan, j, 0);
            fprintf(stderr, "sweep task: done %s -> %s\n", j->name, j->out_path);
        } else if (st == 3) {
            fprintf(stderr, "sweep task: %s stopped by a signal (checkpointed; a requeued task "
                            "resumes it)\n",
                    j->name);
            rc = EXIT_RUN_ERROR;
        } else {
            sp_job_record(&plan, j, 1);
            fprintf(stderr, "sweep task: FAILED %s: %s (log %s)\n", j->name, j->message, log);
            rc = EXIT_RUN_ERROR;
        }
    }
    if (pipeline_stop_requested())
        rc = EXIT_RUN_ERROR;
    free(plan.jobs);
    sw_manifest_free(&m);
    return rc;
}

int cmd_sweep(int argc, char **argv)
{
    if (argc < 2)
        return sweep_usage_error("give a sub-command: plan, run, task, status or collect");
    const char *s = argv[1];
    if (!strcmp(s, "--help") || !strcmp(s, "-h")) {
        sweep_help(stdout);
        return EXIT_OK;
    }
    if (!strcmp(s, "--keys")) {
        sw_print_keys();
        return EXIT_OK;
    }
    if (!strcmp(s, "plan"))
        return sweep_cmd_plan(argc - 1, argv + 1);
    if (!strcmp(s, "run"))
        return sweep_cmd_run(argc - 1, argv + 1);
    if (!strcmp(s, "task"))
        return sweep_cmd_task(argc - 1, argv + 1);
    if (!strcmp(s, "status"))
        return sweep_cmd_status(argc - 1, argv + 1);
    if (!strcmp(s, "collect"))
        return sweep_cmd_collect(argc - 1, argv + 1);
    if (!strcmp(s, "plot")) /* sweep_plot.c */
        return sweep_cmd_plot(argc - 1, argv + 1);
    return sweep_usage_error("unknown sub-command '%s' (plan, run, task, status, collect, plot)", s);
}
