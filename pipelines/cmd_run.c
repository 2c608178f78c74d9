/* SPDX-License-Identifier: MIT
 * `regolith pour`, `regolith run`, `regolith info` and `regolith scene`: load a scene, pour a
 * bed, shake it with progress on stderr, checkpoint on SIGINT/SIGTERM and resume, and print
 * what a run file holds. Exit codes: 0 ok, 1 run error (or interrupted), 2 usage or scene error.
 */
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

#include "convection_run.h"
#include "commands.h"
#include "dem.h"
#include "cli.h"
#include "pipeline_util.h"

/* ------------------------------------------------------------------- progress ----- */

struct progress_ctx {
    int quiet, tty;
    double last_print, last_fraction;
    int printed;
    FILE *json; /* --progress-json: one JSON object per progress call, NULL = none */
};

/* --progress-json: {"phase", "step", "time" [s], "cycle", "fraction", "rate"
 * [particle-steps/s], "eta" [s], "intruder_z" [cm], "v_rms" [cm/s], "rise_cycle"}; numbers
 * that are not known yet (eta while pouring, rise_cycle before surfacing) are null. */
static void progress_json(FILE *f, const struct dem_progress *p)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "phase", p->phase);
    cJSON_AddNumberToObject(o, "step", (double)p->step);
    const char *names[] = {"time", "cycle", "fraction", "rate", "eta", "intruder_z", "v_rms",
                           "rise_cycle"};
    const double v[] = {p->time, p->cycle,      p->fraction, p->rate,
                        p->eta,  p->intruder_z, p->v_rms,    p->rise_cycle};
    for (size_t i = 0; i < sizeof v / sizeof *v; i++) {
        if (isfinite(v[i]))
            cJSON_AddNumberToObject(o, names[i], v[i]);
        else
            cJSON_AddNullToObject(o, names[i]);
    }
    char *text = cJSON_PrintUnformatted(o);
    if (text) {
        fprintf(f, "%s\n", text);
        fflush(f);
    }
    free(text);
    cJSON_Delete(o);
}

/* Options shared by pour and run (--author, --progress-json): 0, or EXIT_USAGE after a
 * message. "-" is stderr; a file is created (replaced) and closed by progress_json_close. */
static int progress_json_open(const char *cmd, const char *path, struct progress_ctx *c)
{
    static FILE *file; /* reachable until exit, also on the early returns of a command */
    if (!path)
        return 0;
    c->json = file = strcmp(path, "-") ? fopen(path, "w") : stderr;
    if (!c->json) {
        fprintf(stderr, "regolith %s: --progress-json %s: cannot create: %s\n", cmd, path,
                strerror(errno));
        return EXIT_USAGE;
    }
    return 0;
}

static void progress_json_close(struct progress_ctx *c)
{
    if (c->json && c->json != stderr)
        fclose(c->json);
    c->json = NULL;
}

/* The command line as one string for the run file's /provenance, joined before getopt_long
 * permutes argv (kept until the next call, so the early returns of a command need not free
 * it; NULL when out of memory). */
static char *join_argv(int argc, char **argv)
{
    static char *kept;
    free(kept);
    size_t n = 16;
    for (int i = 0; i < argc; i++)
        n += strlen(argv[i]) + 3;
    char *line = malloc(n);
    if (line) {
        snprintf(line, n, "regolith");
        for (int i = 0; i < argc; i++) {
            /* an argument with a blank is quoted, as a shell would need it */
            int q = argv[i][strcspn(argv[i], " \t")] != 0 && !strchr(argv[i], '\'');
            strcat(line, q ? " '" : " ");
            strcat(line, argv[i]);
            if (q)
                strcat(line, "'");
        }
    }
    return kept = line;
}

static void set_provenance(const char *author, const char *line)
{
    dem_provenance_set(author, line);
}

static int progress(void *ctx, const struct dem_progress *p)
{
    struct progress_ctx *c = ctx;
    if (pipeline_stop_requested())
        return 1;
    if (c->json)
        progress_json(c->json, p);
    if (c->quiet)
        return 0;
    double now = pipeline_now();
    char line[256], eta[32];
    pipeline_format_duration(p->eta, eta, sizeof eta);
    if (!strcmp(p->phase, "pour"))
        snprintf(line, sizeof line, "pour: t = %.3f s, rms speed %.3g cm/s, %.3g particle-steps/s",
                 p->time, p->v_rms, p->rate);
    else {
        char rise[48] = "";
        if (isfinite(p->rise_cycle))
            snprintf(rise, sizeof rise, ", surfaced at cycle %.2f", p->rise_cycle);
        snprintf(line, sizeof line,
                 "shake: cycle %.2f (%.1f %%), t = %.3f s, intruder %.2f cm, %.3g particle-steps/s, "
                 "ETA %s%s",
                 p->cycle, 100 * p->fraction, p->time, p->intruder_z, p->rate, eta, rise);
    }
    if (c->tty) {
        if (now - c->last_print > 0.5) {
            fprintf(stderr, "\r%-120s", line);
            fflush(stderr);
            c->last_print = now;
            c->printed = 1;
        }
    } else if (p->fraction - c->last_fraction >= 0.05 || (!c->printed && p->fraction == 0)) {
        fprintf(stderr, "%s\n", line);
        c->last_fraction = p->fraction;
        c->printed = 1;
    }
    return 0;
}

static void progress_done(struct progress_ctx *c)
{
    if (c->tty && c->printed && !c->quiet)
        fprintf(stderr, "\n");
    c->printed = 0;
}

/* --------------------------------------------------------------------- helpers ----- */

static int load_scene(const char *name, struct dem_scene *s, double *a_g)
{
    static char err[16384], found[4400];
    const char *path = pipeline_find_scene(name, found, sizeof found);
    enum dem_status st = dem_scene_load(s, path, err, sizeof err);
    if (st) {
        fprintf(stderr, "%s", err);
        return EXIT_USAGE;
    }
    char gerr[1024];
    if (pipeline_gravity(s, a_g, gerr, sizeof gerr)) {
        fprintf(stderr, "%s: %s\n", path, gerr);
        return EXIT_USAGE;
    }
    struct dem_scene_derived d;
    if (dem_scene_derive(s, *a_g, &d, err, sizeof err)) {
        fprintf(stderr, "%s: %s", path, err);
        return EXIT_USAGE;
    }
    if (s->gravity.kind == DEM_SCENE_GRAVITY_BODY &&
        dem_scene_check_numerics(s, *a_g, path, err, sizeof err)) {
        fprintf(stderr, "%s", err);
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

/* Strict option values (pipeline_parse_*), the message prefixed with the command. */
static int opt_u64(const char *cmd, const char *opt, const char *v, uint64_t min, uint64_t max,
                   uint64_t *out)
{
    char err[512];
    if (pipeline_parse_u64(opt, v, min, max, out, err, sizeof err)) {
        fprintf(stderr, "regolith %s: %s\n", cmd, err);
        return -1;
    }
    return 0;
}

/* A number in [min, max], or in (0, max] when positive is set. */
static int opt_double(const char *cmd, const char *opt, const char *v, double min, double max,
                      int positive, double *out)
{
    char err[512];
    double x;
    if (pipeline_parse_double(opt, v, min, max, &x, err, sizeof err)) {
        fprintf(stderr, "regolith %s: %s\n", cmd, err);
        return -1;
    }
    if (positive && !(x > 0)) {
        fprintf(stderr, "regolith %s: %s: must be > 0, got '%s'\n", cmd, opt, v);
        return -1;
    }
    *out = x;
    return 0;
}

/* The output and every file written beside it (temporary file, snapshot spool, checkpoints,
 * XDMF sidecar) checked before the work starts: see pipeline_check_output. A checkpoint of an
 * interrupted run at that name is not overwritten without --force. */
static int check_run_output(const char *cmd, const char *out, int resume, int force,
                            const char *const *inputs, size_t n_inputs)
{
    char err[8192];
    if (pipeline_check_output("-o", out, PIPELINE_FILE_RUN, force, inputs, n_inputs, err,
                              sizeof err)) {
        fprintf(stderr, "regolith %s: %s\n", cmd, err);
        return -1;
    }
    char side[4200];
    const char *suffix[] = {".tmp", ".snapshots", ".ckpt", ".ckpt.prev", ".ckpt.tmp", ".xdmf"};
    for (size_t j = 0; j < sizeof suffix / sizeof suffix[0]; j++) {
        if (j == 5) { /* run.h5 -> run.xdmf */
            size_t n = strlen(out);
            snprintf(side, sizeof side, "%.*s.xdmf",
                     (int)(n > 3 && !strcmp(out + n - 3, ".h5") ? n - 3 : n), out);
        } else
            snprintf(side, sizeof side, "%.4000s%s", out, suffix[j]);
        if (resume && j >= 1 && j <= 4)
            continue; /* a resumed run's own spool and checkpoints */
        for (size_t i = 0; i < n_inputs; i++)
            if (inputs[i] && pipeline_same_file(side, inputs[i])) {
                fprintf(stderr, "regolith %s: -o %s: its file %s is the input %s; writing it "
                                "would destroy it\n", cmd, out, side, inputs[i]);
                return -1;
            }
        if (!resume && j == 2 && !force && pipeline_file_kind(side) != PIPELINE_FILE_NONE) {
            fprintf(stderr, "regolith %s: %s exists: an interrupted run of this output; continue "
                            "it with regolith run --resume %s, or give --force to start over\n",
                    cmd, side, side);
            return -1;
        }
    }
    return 0;
}

static void print_bed(const struct dem_world *w, const char *path)
{
    double depth, surface;
    dem_bed_depth(w, &depth, &surface);
    printf("bed: %zu particles at rest after %.3f s; depth 2 x median height = %.2f cm, "
           "top surface %.2f cm (M14: just under 22 cm for the default)\n",
           dem_world_particles(w).n, dem_world_time(w), depth, surface);
    if (path)
        printf("bed written to %s\n", path);
}

/* ------------------------------------------------------------------------ pour ----- */

static void pour_usage(FILE *f)
{
    fprintf(f, "usage: regolith pour SCENE.ini -o BED.h5 [--seed S] [--force] [--quiet]\n"
               "                     [--author NAME] [--progress-json FILE|-]\n\n"
               "Pour the scene's bed: the intruder on the floor, the small particles dropped from\n"
               "random heights ([pour] z_min..z_max) until the bed is at rest. --seed overrides\n"
               "[scene] seed and gives an independent bed. An existing BED.h5 is replaced only\n"
               "when it is a bed file (--force: any file; never the scene itself).\n\n"
               "options:\n"
               "  -o, --output BED.h5   the bed file to write (required)\n"
               "  -s, --seed S          override [scene] seed\n"
               "  --force               replace an existing file that is not a bed file\n"
               "  --author NAME         the bed's /h5md/author (default: the login name)\n"
               "  --progress-json FILE|-  also one JSON object per progress report (-: stderr)\n"
               "  -q, --quiet           no progress on stderr\n"
               "  -h, --help            this help\n\n"
               "A scene named without a folder (default) is found in the data folders (regolith\n"
               "scene --list).\n\n"
               "example:\n  regolith pour data/scenes/default.ini -o default-bed.h5 --seed 3\n"
               "\nexit codes: 0 ok, 1 run error (pouring or writing failed, or interrupted),\n"
               "2 usage or scene error\n");
}

int cmd_pour(int argc, char **argv)
{
    const char *out = NULL, *v, *author = NULL, *pjson = NULL;
    char *cmdline = join_argv(argc, argv);
    uint64_t seed = 0;
    int have_seed = 0, quiet = 0, force = 0, c;
    struct cli_parser cp;
    cli_begin(&cp, "pour", argc, argv);
    while ((c = cli_next(&cp, &v)) != CLI_END) {
        switch (c) {
        case 'o':
            out = v;
            break;
        case 's':
            if (opt_u64("pour", "--seed", v, 0, UINT64_MAX, &seed))
                c = CLI_ERROR;
            have_seed = 1;
            break;
        case OPT_POUR_FORCE:
            force = 1;
            break;
        case OPT_POUR_AUTHOR:
            author = v;
            break;
        case OPT_POUR_PROGRESS_JSON:
            pjson = v;
            break;
        case 'q':
            quiet = 1;
            break;
        case 'h':
            cli_end(&cp);
            pour_usage(stdout);
            return EXIT_OK;
        }
        if (c == CLI_ERROR) {
            cli_end(&cp);
            return EXIT_USAGE;
        }
    }
    cli_end(&cp);
    if (optind != argc - 1 || !out) {
        fprintf(stderr, "regolith pour: %s; see regolith pour --help\n",
                !out ? "-o BED.h5 is required" : optind == argc ? "no scene file given"
                                                               : "one scene file at a time");
        return EXIT_USAGE;
    }
    {
        char perr[8192], tmp[4200];
        const char *inputs[] = {argv[optind]};
        snprintf(tmp, sizeof tmp, "%.4000s.tmp", out);
        if (pipeline_check_output("-o", out, PIPELINE_FILE_BED, force, inputs, 1, perr,
                                  sizeof perr) ||
            (pipeline_same_file(tmp, argv[optind]) &&
             snprintf(perr, sizeof perr, "-o %s: its file %s is the input %s", out, tmp,
                      argv[optind]) > 0)) {
            fprintf(stderr, "regolith pour: %s\n", perr);
            return EXIT_USAGE;
        }
    }
    struct dem_scene s;
    double a_g;
    int rc = load_scene(argv[optind], &s, &a_g);
    if (rc)
        return rc;
    if (have_seed)
        s.seed = seed;
    pipeline_catch_stop_signals();
    struct progress_ctx pc = {.quiet = quiet, .tty = isatty(2)};
    set_provenance(author, cmdline);
    if (progress_json_open("pour", pjson, &pc))
        return EXIT_USAGE;
    struct dem_world *w;
    char err[2048];
    enum dem_status st = dem_pour(&s, a_g, s.seed, progress, &pc, &w, err, sizeof err);
    progress_done(&pc);
    progress_json_close(&pc);
    if (st) {
        fprintf(stderr, "regolith pour: %s\n", err);
        return st == DEM_ERR_INVALID ? EXIT_USAGE : EXIT_RUN_ERROR;
    }
    st = dem_bed_write(out, w, &s, a_g, s.seed, err, sizeof err);
    if (st) {
        fprintf(stderr, "regolith pour: %s\n", err);
        dem_world_free(w);
        return EXIT_RUN_ERROR;
    }
    print_bed(w, out);
    dem_world_free(w);
    return EXIT_OK;
}

/* ------------------------------------------------------------------------- run ----- */

static void run_usage(FILE *f)
{
    fprintf(f,
            "usage: regolith run SCENE.ini [--bed BED.h5] [-o OUT.h5] [--cycles N | --steps N]\n"
            "                    [--seed S] [--threads T] [--force] [--quiet]\n"
            "                    [--author NAME] [--progress-json FILE|-]\n"
            "       regolith run --resume CHECKPOINT [-o OUT.h5] [--quiet]\n\n"
            "Shake a bed (poured first when --bed is not given) until [stop] says, writing one\n"
            "HDF5 (H5MD) run file. Checkpoints go to OUT.h5.ckpt every [output]\n"
            "checkpoint_minutes and on SIGINT/SIGTERM; --resume continues exactly.\n\n"
            "options:\n"
            "  -o, --output FILE         run file (default: results/<scene name>.h5)\n"
            "  --bed FILE                start from a bed written by `regolith pour`\n"
            "  --cycles N / --steps N    override [stop] cycles / stop after N steps\n"
            "  --seed S                  override [scene] seed (the pour)\n"
            "  --threads T               threads (results are identical on any count; they pay\n"
            "                            on beds of ~10^4 spheres and more: for the default bed\n"
            "                            run seeds side by side instead)\n"
            "  --checkpoint-minutes M    override [output] checkpoint_minutes\n"
            "  --checkpoint-steps N      also checkpoint every N steps\n"
            "  --force                   replace an existing OUT.h5 that is not a run file, or\n"
            "                            start over where OUT.h5.ckpt holds an interrupted run\n"
            "                            (an input is never overwritten)\n"
            "  -q, --quiet               no progress on stderr\n"
            "  --author NAME             the run file's /h5md/author (default: the login name)\n"
            "  --progress-json FILE|-    also one JSON object per progress report to FILE (-:\n"
            "                            stderr): phase, step, time, cycle, fraction, rate,\n"
            "                            eta, intruder_z, v_rms, rise_cycle (null if unknown)\n"
            "  -h, --help                this help\n\n"
            "Options take --opt VALUE or --opt=VALUE, spelled out in full (--cycle is not\n"
            "--cycles). A scene named without a folder (quick, default.ini) is found in the data\n"
            "folders: $REGOLITH_DATA/scenes, the source tree, the installed copy (regolith scene\n"
            "--list).\n\n"
            "examples:\n"
            "  regolith run quick\n"
            "  regolith run data/scenes/quick.ini\n"
            "  regolith run data/scenes/default.ini --bed default-bed.h5 -o default.h5\n"
            "  regolith run --resume default.h5.ckpt\n"
            "\nexit codes: 0 ok, 1 run error (the run or writing failed, or it was interrupted:\n"
            "resume from the checkpoint), 2 usage or scene error\n");
}

int cmd_run(int argc, char **argv)
{
    const char *out = NULL, *bed_path = NULL, *resume = NULL, *optarg, *author = NULL,
               *pjson = NULL;
    char *cmdline = join_argv(argc, argv);
    uint64_t seed = 0, threads = 0;
    int have_seed = 0, quiet = 0, force = 0, c, bad = 0;
    struct dem_run_options ro = {.checkpoint_minutes = -1};
    struct cli_parser cp;
    cli_begin(&cp, "run", argc, argv);
    while (!bad && (c = cli_next(&cp, &optarg)) != CLI_END) {
        bad = c == CLI_ERROR;
        switch (c) {
        case 'o':
            out = optarg;
            break;
        case OPT_RUN_BED:
            bed_path = optarg;
            break;
        case OPT_RUN_CYCLES:
            if (opt_double("run", "--cycles", optarg, 0, 1e9, 1, &ro.cycles))
                bad = 1;
            break;
        case OPT_RUN_STEPS:
            if (opt_u64("run", "--steps", optarg, 1, UINT64_MAX / 2, &ro.steps))
                bad = 1;
            break;
        case OPT_RUN_SEED:
            if (opt_u64("run", "--seed", optarg, 0, UINT64_MAX, &seed))
                bad = 1;
            have_seed = 1;
            break;
        case OPT_RUN_THREADS:
            if (opt_u64("run", "--threads", optarg, 0, 1024, &threads))
                bad = 1;
            break;
        case OPT_RUN_RESUME:
            resume = optarg;
            break;
        case OPT_RUN_CHECKPOINT_MINUTES:
            if (opt_double("run", "--checkpoint-minutes", optarg, 0, 1e9, 0,
                           &ro.checkpoint_minutes))
                bad = 1;
            break;
        case OPT_RUN_CHECKPOINT_STEPS:
            if (opt_u64("run", "--checkpoint-steps", optarg, 0, UINT64_MAX, &ro.checkpoint_steps))
                bad = 1;
            break;
        case OPT_RUN_FORCE:
            force = 1;
            break;
        case OPT_RUN_AUTHOR:
            author = optarg;
            break;
        case OPT_RUN_PROGRESS_JSON:
            pjson = optarg;
            break;
        case 'q':
            quiet = 1;
            break;
        case 'h':
            cli_end(&cp);
            run_usage(stdout);
            return EXIT_OK;
        }
    }
    cli_end(&cp);
    if (bad)
        return EXIT_USAGE;
    if ((resume && optind != argc) || (!resume && optind != argc - 1)) {
        fprintf(stderr, "regolith run: %s; see regolith run --help\n",
                resume ? "--resume takes no scene file"
                : optind == argc ? "no scene file given (e.g. regolith run quick)"
                                 : "one scene file at a time");
        return EXIT_USAGE;
    }
    if (resume && (bed_path || have_seed)) {
        fprintf(stderr, "regolith run: --resume continues a run as it was started: no --bed or "
                        "--seed\n");
        return EXIT_USAGE;
    }
    if (ro.cycles > 0 && ro.steps) {
        fprintf(stderr, "regolith run: give --cycles or --steps, not both\n");
        return EXIT_USAGE;
    }
    ro.threads = (int)threads;
    struct progress_ctx pc = {.quiet = quiet, .tty = isatty(2)};
    ro.progress = progress;
    ro.ctx = &pc;
    set_provenance(author, cmdline);
    if (progress_json_open("run", pjson, &pc))
        return EXIT_USAGE;
    pipeline_catch_stop_signals();
    char err[4096];
    struct dem_run *run = NULL;
    enum dem_status st;
    char default_out[512];
    if (resume) {
        const char *inputs[] = {resume};
        if (out && check_run_output("run", out, 1, force, inputs, 1))
            return EXIT_USAGE;
        ro.output = out;
        st = dem_run_resume(&run, resume, &ro, err, sizeof err);
        if (st) {
            fprintf(stderr, "regolith run: %s\n", err);
            return st == DEM_ERR_INVALID || st == DEM_ERR_FORMAT ? EXIT_USAGE : EXIT_RUN_ERROR;
        }
    } else {
        struct dem_scene s;
        double a_g;
        int rc = load_scene(argv[optind], &s, &a_g);
        if (rc)
            return rc;
        if (have_seed)
            s.seed = seed;
        if (!out) {
            mkdir("results", 0777);
            snprintf(default_out, sizeof default_out, "results/%.400s.h5", s.name);
            out = default_out;
        }
        const char *inputs[] = {argv[optind], bed_path};
        if (check_run_output("run", out, 0, force, inputs, 2))
            return EXIT_USAGE;
        ro.output = out;
        struct dem_world *bed = NULL;
        if (bed_path) {
            st = dem_bed_read(bed_path, &s, a_g, &bed, err, sizeof err);
            if (st) {
                fprintf(stderr, "regolith run: %s\n", err);
                return EXIT_USAGE;
            }
        } else {
            st = dem_pour(&s, a_g, s.seed, progress, &pc, &bed, err, sizeof err);
            progress_done(&pc);
            if (st) {
                fprintf(stderr, "regolith run: pouring: %s\n", err);
                return st == DEM_ERR_INVALID ? EXIT_USAGE : EXIT_RUN_ERROR;
            }
            if (!quiet)
                print_bed(bed, NULL);
        }
        st = dem_run_create(&run, &s, a_g, bed, &ro, err, sizeof err);
        if (st) {
            fprintf(stderr, "regolith run: %s\n", err);
            return st == DEM_ERR_INVALID ? EXIT_USAGE : EXIT_RUN_ERROR;
        }
    }
    st = dem_run_execute(run, err, sizeof err);
    progress_done(&pc);
    progress_json_close(&pc);
    if (st) {
        fprintf(stderr, "regolith run: %s\n", err);
        dem_run_free(run);
        return EXIT_RUN_ERROR;
    }
    struct dem_run_summary sm;
    dem_run_get_summary(run, &sm);
    printf("run: %.2f cycles (%llu steps) in %.1f s, %.3g particle-steps/s; stopped by %s\n",
           sm.cycles, (unsigned long long)sm.steps, sm.wall_seconds,
           sm.particle_steps_per_second, sm.stopped_by);
    printf("bed depth (2 x median small height) %.2f cm\n", sm.bed_depth);
    if (isfinite(sm.rise_cycle))
    {
        char ph[3][16];
        for (int j = 1; j < 4; j++)
            snprintf(ph[j - 1], sizeof ph[j - 1], isfinite(sm.rise_cycle_phase[j]) ? "%.2f" : "never",
                     sm.rise_cycle_phase[j]);
        printf("intruder surfaced (z_l > 2 median z_s) at cycle %.2f (test phase %.3f rad); "
               "at the other phases: %s, %s, %s\n",
               sm.rise_cycle, sm.test_phase[0], ph[0], ph[1], ph[2]);
    }
    else
        printf("the intruder did not surface in this run\n");
    printf("results: %s (H5MD; ParaView: the .xdmf beside it; `regolith info %s`)\n",
           dem_run_output_path(run), dem_run_output_path(run));
    dem_run_free(run);
    return EXIT_OK;
}

/* ------------------------------------------------------------------------ info ----- */

/* info --json: what `regolith info` prints, as one object (numbers not known are null). */
static int info_json(const char *path, const struct dem_run_file_info *info, const char *scene)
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
    fprintf(f, "usage: regolith info [--json] RUN.h5\n\nPrint a run file's parameters and "
               "results\n(--json: the same as one JSON object).\n"
               "\noptions:\n  --json      one JSON object instead of text\n  -h, --help  this help\n"
               "\nexample:\n  regolith info results/quick.h5\n"
               "\nexit codes: 0 ok, 2 usage error or a file that is not a readable run file\n");
}

int cmd_info(int argc, char **argv)
{
    struct cli_parser cp;
    const char *v;
    int c, json = 0;
    cli_begin(&cp, "info", argc, argv);
    while ((c = cli_next(&cp, &v)) != CLI_END) {
        if (c == OPT_INFO_JSON) {
            json = 1;
            continue;
        }
        cli_end(&cp);
        if (c == 'h')
            info_usage(stdout);
        return c == 'h' ? EXIT_OK : EXIT_USAGE;
    }
    cli_end(&cp);
    if (optind != argc - 1) {
        fprintf(stderr, "regolith info: %s; see regolith info --help\n",
                optind == argc ? "no run file given" : "one run file at a time");
        return EXIT_USAGE;
    }
    argv += optind - 1;
    struct dem_run_file_info info;
    char *scene = NULL, err[1024];
    if (dem_run_file_read(argv[1], &info, &scene, err, sizeof err)) {
        fprintf(stderr, "regolith info: %s\n", err);
        return EXIT_USAGE;
    }
    if (json) {
        int rc = info_json(argv[1], &info, scene);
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
    pc_convection_print(argv[1]); /* from the snapshots (convection_run.c) */
    /* the stored text keeps every digit (%.17g); people get the shortest text of each number
     * that reads back to the same double (mu_s = 0.7, not 0.69999999999999996) */
    char *shown = scene ? pipeline_scene_text_for_people(scene) : NULL;
    printf("\nparameters (numbers shortened, the same doubles as in the file):\n%s",
           shown ? shown : scene ? scene : "(none)\n");
    free(shown);
    free(scene);
    return EXIT_OK;
}

/* ----------------------------------------------------------------------- scene ----- */

static int print_key(void *ctx, const struct dem_scene_key *k)
{
    const char **last = ctx;
    if (!*last || strcmp(*last, k->section))
        printf("\n[%s]\n", k->section);
    *last = k->section;
    printf("  %-18s %-12s %-9s default %-10s range %-22s %s\n", k->key, k->type, k->unit,
           k->default_value, k->range, k->doc);
    return 0;
}

static void scene_usage(FILE *f)
{
    fprintf(f, "usage: regolith scene --keys          every scene key with type, unit, default "
               "and range\n"
               "       regolith scene --check FILE    load and validate a scene\n"
               "       regolith scene --list          the scenes found (name, first comment "
               "line)\n\n"
               "A scene named without a folder (quick, default.ini) is looked up in\n"
               "$REGOLITH_DATA/scenes, the source tree's data/scenes and the installed data\n"
               "folder, in that order; --list shows which folder is used.\n\n"
               "example:\n  regolith scene --check data/scenes/default.ini\n"
               "\nexit codes: 0 ok, 2 usage error or a scene that does not load\n");
}

int cmd_scene(int argc, char **argv)
{
    struct cli_parser cp;
    const char *v, *check = NULL;
    int c, keys = 0, list = 0, n = 0;
    cli_begin(&cp, "scene", argc, argv);
    while ((c = cli_next(&cp, &v)) != CLI_END) {
        if (c == CLI_ERROR || c == 'h') {
            cli_end(&cp);
            if (c == 'h')
                scene_usage(stdout);
            return c == 'h' ? EXIT_OK : EXIT_USAGE;
        }
        n++;
        keys |= c == OPT_SCENE_KEYS;
        list |= c == OPT_SCENE_LIST;
        if (c == OPT_SCENE_CHECK)
            check = v;
    }
    cli_end(&cp);
    if (n != 1 || optind != argc) {
        fprintf(stderr, "regolith scene: give one of --keys, --check FILE, --list; see "
                        "regolith scene --help\n");
        return EXIT_USAGE;
    }
    if (list)
        return pipeline_list_scenes(stdout) ? EXIT_USAGE : EXIT_OK;
    if (keys) {
        struct dem_scene s;
        dem_scene_defaults(&s);
        const char *last = NULL;
        printf("scene keys: section, key, type, unit, default, range, meaning (CGS units)\n");
        dem_scene_each(&s, print_key, &last);
        return EXIT_OK;
    }
    {
        struct dem_scene s;
        double a_g;
        int rc = load_scene(check, &s, &a_g);
        if (rc)
            return rc;
        struct dem_scene_derived d;
        char err[512];
        dem_scene_derive(&s, a_g, &d, err, sizeof err);
        char found[4400];
        printf("%s: ok (a_g = %.6g cm s^-2, A = %.4g cm, omega = %.6g rad/s, k_n = %.7g g s^-2, "
               "dt = %.7g s)\n",
               pipeline_find_scene(check, found, sizeof found), a_g, d.amplitude, d.omega, d.k_n, d.dt);
        return EXIT_OK;
    }
}
