/* SPDX-License-Identifier: MIT
 * `regolith info [--json] RUN.h5`: what a run file holds (parameters, bed depth, rise cycle,
 * run time, speed), for people or as one JSON object. The rise is core's rise detector's
 * (dem_rise.h) over the file's /observables, as every table has it (for a file of this version
 * the same numbers as its /summary; for an older one, whose /summary followed the rule of its
 * time, the detector's). Exit codes: 0 ok, 1 unreadable file, 2
 * usage error. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "cli.h"
#include "convection_run.h"
#include "commands.h"
#include "dem_runfile.h"
#include "dem.h"
#include "pipeline_util.h"
#include "progress.h"

static void add_num(cJSON *o, const char *name, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(o, name, v);
    else
        cJSON_AddNullToObject(o, name);
}

/* The detector's measures as info --json's "rise" object. */
static void rise_json(cJSON *o, const struct dem_rise_result *d, double z_mean)
{
    cJSON *r = cJSON_AddObjectToObject(o, "rise");
    const char *names[] = {"rise_cycle",        "rise_time_s",       "rise_speed_cm_s",
                           "threshold_at_rise_cm", "rise_cycle_persist", "rise_cycle_median",
                           "frac_above_after_rise", "frac_at_surface", "max_ratio",
                           "final_ratio",       "n_tests",           "n_sparse_tests",
                           "t_end_s",           "z_l_mean_last_half_cm"};
    const double v[] = {d->rise_cycle,       d->rise_time,          d->rise_speed,
                        d->threshold_at_rise, d->rise_cycle_persist, d->rise_cycle_median,
                        d->frac_above_after, d->frac_at_surface,    d->max_ratio,
                        d->final_ratio,      d->n_tests,            d->n_sparse,
                        d->t_end,            z_mean};
    for (size_t i = 0; i < sizeof v / sizeof *v; i++)
        add_num(r, names[i], v[i]);
}

/* The detector over path's /observables into info's summary rise cycles, *d and *z_mean; the
 * file's /summary values when that fails (a message on stderr). */
static void detect(const char *path, struct dem_run_file_info *info, struct dem_rise_result *d,
                   double *z_mean)
{
    struct dem_error err = {0};
    struct dem_runfile *f = NULL;
    if (dem_runfile_open(&f, path, &err) || dem_rise_of_runfile(f, path, d, z_mean, &err)) {
        fprintf(stderr, "regolith info: %s (the rise shown is the file's /summary)\n",
                err.message);
        dem_rise_from_summary(&info->summary, d, z_mean);
    } else {
        info->summary.rise_cycle = d->rise_cycle;
        for (int j = 0; j < DEM_N_TEST_PHASES; j++)
            info->summary.rise_cycle_phase[j] = d->rise_cycle_phase[j];
    }
    dem_runfile_close(f);
}

/* One number for people: "never" where it is not known (NaN); fractions and means "none". */
static void show(const char *what, const char *fmt, double v)
{
    printf("%s", what);
    if (isfinite(v))
        printf(fmt, v);
    else
        printf("%s%s", strstr(what, "cycle") || strstr(what, "time") ? "never" : "none",
               fmt[strlen(fmt) - 1] == '\n' ? "\n" : "");
}

/* The detector's other measures, in words. */
static void print_rise(const struct dem_rise_result *d, double z_mean)
{
    show("rise (M14's first crossing at the test phase): time ", "%.4g s", d->rise_time);
    show(", speed ", "%.4g cm/s", d->rise_speed);
    show("; persistent rise at cycle ", "%.2f", d->rise_cycle_persist);
    show("; running median above the surface at cycle ", "%.2f", d->rise_cycle_median);
    show("\nfraction of test cycles above the surface after the first crossing: ", "%.3g",
         d->frac_above_after);
    show(", over the run: ", "%.3g", d->frac_at_surface);
    show("; z_l / threshold at most ", "%.3g", d->max_ratio);
    show(", at the last test ", "%.3g", d->final_ratio);
    printf("\n%.0f tests at the test phase, %.0f tests too sparse to decide", d->n_tests,
           d->n_sparse);
    show("; mean z_l over the last half ", "%.3g cm", z_mean);
    show("; shaken ", "%.4g s\n", d->t_end);
}

/* info --json: what `regolith info` prints, as one object (numbers not known are null). */
static int info_json(const char *path, const struct dem_run_file_info *info, const char *scene,
                     const struct dem_rise_result *d, double z_mean)
{
    const struct dem_run_summary *s = &info->summary;
    cJSON *o = cJSON_CreateObject(), *sm = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "file", path);
    cJSON_AddStringToObject(o, "program_version", info->program_version);
    char seed[32];
    snprintf(seed, sizeof seed, "%llu", (unsigned long long)info->seed);
    cJSON_AddNumberToObject(o, "seed", (double)info->seed); /* exact below 2^53 */
    cJSON_AddStringToObject(o, "seed_text", seed);           /* exact always */
    cJSON_AddNumberToObject(o, "particles", (double)info->n_particles);
    cJSON_AddNumberToObject(o, "snapshots", (double)info->n_snapshots);
    cJSON_AddNumberToObject(o, "observations", (double)info->n_observations);
    cJSON_AddNumberToObject(o, "gravity_cm_s2", info->a_g);
    const char *names[] = {"rise_cycle",   "bed_depth_cm", "bed_surface_cm",
                           "wall_seconds", "particle_steps_per_second", "cycles"};
    const double v[] = {s->rise_cycle,   s->bed_depth, s->bed_surface,
                        s->wall_seconds, s->particle_steps_per_second, s->cycles};
    for (size_t i = 0; i < sizeof v / sizeof *v; i++) {
        if (isfinite(v[i]))
            cJSON_AddNumberToObject(sm, names[i], v[i]);
        else
            cJSON_AddNullToObject(sm, names[i]);
    }
    cJSON_AddNumberToObject(sm, "steps", (double)s->steps);
    cJSON_AddStringToObject(sm, "stopped_by", s->stopped_by);
    cJSON *ph = cJSON_AddArrayToObject(sm, "test_phases");
    for (int j = 0; j < DEM_N_TEST_PHASES; j++) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddNumberToObject(e, "phase_rad", s->test_phase[j]);
        if (isfinite(s->rise_cycle_phase[j]))
            cJSON_AddNumberToObject(e, "rise_cycle", s->rise_cycle_phase[j]);
        else
            cJSON_AddNullToObject(e, "rise_cycle");
        cJSON_AddItemToArray(ph, e);
    }
    cJSON_AddItemToObject(o, "summary", sm);
    rise_json(o, d, z_mean);
    pc_convection_json(path, o); /* from the snapshots (convection_run.c) */
    if (scene)
        cJSON_AddStringToObject(o, "scene_ini", scene);
    else
        cJSON_AddNullToObject(o, "scene_ini");
    char *text = cJSON_Print(o);
    cJSON_Delete(o);
    if (!text) {
        fprintf(stderr, "regolith info: out of memory\n");
        return EXIT_RUN_ERROR;
    }
    printf("%s\n", text);
    free(text);
    return EXIT_OK;
}

static void info_usage(FILE *f)
{
    fprintf(f, "usage: regolith info [--json] RUN.h5\n       regolith info --layout\n\nPrint a run "
               "file's parameters and results\n(--json: the same as one JSON object).\n"
               "\noptions:\n  --json      one JSON object instead of text\n"
               "  --layout    the run file layout (groups, datasets, attributes, observables and\n"
               "              their units) as JSON, no file needed: what the Python package reads\n"
               "  -h, --help  this help\n"
               "\nexample:\n  regolith info results/quick.h5\n"
               "\nexit codes: 0 ok, 2 usage error or a file that is not a readable run file\n");
}

int cmd_info(int argc, char **argv)
{
    struct cli_parser cp;
    const char *v;
    int c, json = 0, layout = 0;
    cli_begin(&cp, "info", argc, argv);
    while ((c = cli_next(&cp, &v)) != CLI_END) {
        if (c == OPT_INFO_JSON || c == OPT_INFO_LAYOUT) {
            json |= c == OPT_INFO_JSON;
            layout |= c == OPT_INFO_LAYOUT;
            continue;
        }
        cli_end(&cp);
        if (c == 'h')
            info_usage(stdout);
        return c == 'h' ? EXIT_OK : EXIT_USAGE;
    }
    cli_end(&cp);
    if (layout) {
        if (json || optind != argc) {
            fprintf(stderr, "regolith info: --layout takes no run file and no --json\n");
            return EXIT_USAGE;
        }
        size_t n = dem_runfile_layout_json(NULL, 0);
        char *text = malloc(n);
        if (!text) {
            fprintf(stderr, "regolith info: out of memory\n");
            return EXIT_RUN_ERROR;
        }
        dem_runfile_layout_json(text, n);
        fputs(text, stdout);
        free(text);
        return EXIT_OK;
    }
    if (optind != argc - 1) {
        fprintf(stderr, "regolith info: %s; see regolith info --help\n",
                optind == argc ? "no run file given" : "one run file at a time");
        return EXIT_USAGE;
    }
    argv += optind - 1;
    struct dem_run_file_info info;
    char *scene = NULL;
    struct dem_error err = {0};
    if (dem_run_file_read(argv[1], &info, &scene, &err)) {
        fprintf(stderr, "regolith info: %s\n", err.message);
        return EXIT_USAGE;
    }
    struct dem_rise_result d;
    double z_mean;
    detect(argv[1], &info, &d, &z_mean);
    if (json) {
        int rc = info_json(argv[1], &info, scene, &d, z_mean);
        free(scene);
        return rc;
    }
    const struct dem_run_summary *s = &info.summary;
    printf("file: %s (regolith %s, seed %llu)\n", argv[1], info.program_version,
           (unsigned long long)info.seed);
    printf("particles: %llu; snapshots: %llu; observations: %llu; gravity %.6g cm s^-2\n",
           (unsigned long long)info.n_particles, (unsigned long long)info.n_snapshots,
           (unsigned long long)info.n_observations, info.a_g);
    printf("bed depth (2 x median small height): %.2f cm; top surface %.2f cm\n", s->bed_depth,
           s->bed_surface);
    printf("ran %.2f cycles, %llu steps in %.1f s (%.3g particle-steps/s); stopped by %s\n",
           s->cycles, (unsigned long long)s->steps, s->wall_seconds,
           s->particle_steps_per_second, s->stopped_by);
    if (isfinite(s->rise_cycle))
        printf("rise cycle: %.2f at phase %.3f rad\n", s->rise_cycle, s->test_phase[0]);
    else
        printf("rise cycle: the intruder did not surface\n");
    printf("rise cycle at the four test phases:");
    for (int j = 0; j < DEM_N_TEST_PHASES; j++)
        if (isfinite(s->rise_cycle_phase[j]))
            printf(" %.3f rad: %.2f;", s->test_phase[j], s->rise_cycle_phase[j]);
        else
            printf(" %.3f rad: never;", s->test_phase[j]);
    printf("\n");
    print_rise(&d, z_mean);
    pc_convection_print(argv[1]); /* from the snapshots (convection_run.c) */
    /* the stored text keeps every digit (%.17g); people get the shortest text of each number
     * that reads back to the same double (mu_s = 0.7, not 0.69999999999999996) */
    char *shown = scene ? pipeline_scene_text_for_people(scene) : NULL;
    printf("\n\nparameters (numbers shortened, the same doubles as in the file):\n%s",
           shown ? shown : scene ? scene : "(none)\n");
    free(shown);
    free(scene);
    return EXIT_OK;
}

