/* SPDX-License-Identifier: MIT
 * `regolith run`: load a scene, pour a bed (or take one), shake it with progress on stderr,
 * checkpoint on SIGINT/SIGTERM and resume (--resume). Exit codes: 0 ok, 1 run error (or
 * interrupted), 2 usage or scene error. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "convection_run.h"
#include "commands.h"
#include "dem.h"
#include "pipeline_util.h"
#include "progress.h"

/* The output and every file written beside it (temporary file, snapshot spool, checkpoints,
 * XDMF sidecar) checked before the work starts: see pipeline_check_output. A checkpoint of an
 * interrupted run at that name is not overwritten without --force. */
static int check_run_output(const char *cmd, const char *out, int resume, int force,
                            const char *const *inputs, size_t n_inputs)
{
    struct dem_error err = {0};
    if (pipeline_check_output("-o", out, PIPELINE_FILE_RUN, force, inputs, n_inputs, &err)) {
        fprintf(stderr, "regolith %s: %s\n", cmd, err.message);
        return -1;
    }
    char side[PIPELINE_PATH_EXT];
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
            "  --threads T               threads, each on a slab of the bed (results are\n"
            "                            identical on any count). Only on idle cores, with\n"
            "                            OMP_WAIT_POLICY=active: 2 threads ran the default bed\n"
            "                            1.5x faster. For many seeds, run them side by side.\n"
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

struct run_args {
    const char *out, *bed_path, *resume, *author, *pjson, *scene;
    uint64_t seed, threads;
    int have_seed, quiet, force;
    struct dem_run_options ro;
};

/* 0 parsed, -1 --help printed, else EXIT_USAGE after a message. */
static int parse_run_args(int argc, char **argv, struct run_args *a)
{
    const char *optarg;
    int c, bad = 0;
    struct cli_parser cp;
    cli_begin(&cp, "run", argc, argv);
    while (!bad && (c = cli_next(&cp, &optarg)) != CLI_END) {
        bad = c == CLI_ERROR;
        switch (c) {
        case 'o':
            a->out = optarg;
            break;
        case OPT_RUN_BED:
            a->bed_path = optarg;
            break;
        case OPT_RUN_CYCLES:
            if (pipeline_opt_double("run", "--cycles", optarg, 0, 1e9, 1, &a->ro.cycles))
                bad = 1;
            break;
        case OPT_RUN_STEPS:
            if (pipeline_opt_u64("run", "--steps", optarg, 1, UINT64_MAX / 2, &a->ro.steps))
                bad = 1;
            break;
        case OPT_RUN_SEED:
            if (pipeline_opt_u64("run", "--seed", optarg, 0, UINT64_MAX, &a->seed))
                bad = 1;
            a->have_seed = 1;
            break;
        case OPT_RUN_THREADS:
            if (pipeline_opt_u64("run", "--threads", optarg, 0, 1024, &a->threads))
                bad = 1;
            break;
        case OPT_RUN_RESUME:
            a->resume = optarg;
            break;
        case OPT_RUN_CHECKPOINT_MINUTES:
            if (pipeline_opt_double("run", "--checkpoint-minutes", optarg, 0, 1e9, 0,
                                    &a->ro.checkpoint_minutes))
                bad = 1;
            break;
        case OPT_RUN_CHECKPOINT_STEPS:
            if (pipeline_opt_u64("run", "--checkpoint-steps", optarg, 0, UINT64_MAX,
                                 &a->ro.checkpoint_steps))
                bad = 1;
            break;
        case OPT_RUN_FORCE:
            a->force = 1;
            break;
        case OPT_RUN_AUTHOR:
            a->author = optarg;
            break;
        case OPT_RUN_PROGRESS_JSON:
            a->pjson = optarg;
            break;
        case 'q':
            a->quiet = 1;
            break;
        case 'h':
            cli_end(&cp);
            run_usage(stdout);
            return -1;
        }
    }
    cli_end(&cp);
    if (bad)
        return EXIT_USAGE;
    if ((a->resume && optind != argc) || (!a->resume && optind != argc - 1)) {
        fprintf(stderr, "regolith run: %s; see regolith run --help\n",
                a->resume ? "--resume takes no scene file"
                : optind == argc ? "no scene file given (e.g. regolith run quick)"
                                 : "one scene file at a time");
        return EXIT_USAGE;
    }
    if (a->resume && (a->bed_path || a->have_seed)) {
        fprintf(stderr, "regolith run: --resume continues a run as it was started: no --bed or "
                        "--seed\n");
        return EXIT_USAGE;
    }
    if (a->ro.cycles > 0 && a->ro.steps) {
        fprintf(stderr, "regolith run: give --cycles or --steps, not both\n");
        return EXIT_USAGE;
    }
    a->scene = a->resume ? NULL : argv[optind];
    a->ro.threads = (int)a->threads;
    return 0;
}

/* A new run of a->scene: its bed read (--bed) or poured, then created; an exit code. */
static int create_run(struct run_args *a, struct progress_ctx *pc, struct dem_run **run,
                      struct dem_error *err)
{
    static char default_out[512];
    struct dem_scene s;
    struct dem_scene_derived d;
    int rc = pipeline_load_scene(a->scene, &s, &d);
    if (rc)
        return rc;
    if (a->have_seed)
        s.seed = a->seed;
    if (!a->out) {
        mkdir("results", 0777);
        snprintf(default_out, sizeof default_out, "results/%.400s.h5", s.name);
        a->out = default_out;
    }
    const char *inputs[] = {a->scene, a->bed_path};
    if (check_run_output("run", a->out, 0, a->force, inputs, 2))
        return EXIT_USAGE;
    a->ro.output = a->out;
    struct dem_world *bed = NULL;
    enum dem_status st;
    if (a->bed_path) {
        a->ro.bed_file = a->bed_path; /* recorded in the run file's /bed */
        st = dem_bed_read(a->bed_path, &s, &d, &bed, err);
        if (st) {
            fprintf(stderr, "regolith run: %s\n", err->message);
            return EXIT_USAGE;
        }
    } else {
        st = dem_pour(&s, &d, s.seed, progress_report, pc, &bed, err);
        progress_done(pc);
        if (st) {
            fprintf(stderr, "regolith run: pouring: %s\n", err->message);
            return st == DEM_ERR_INVALID ? EXIT_USAGE : EXIT_RUN_ERROR;
        }
        if (!a->quiet)
            pipeline_print_bed(bed, NULL);
    }
    st = dem_run_create(run, &s, &d, bed, &a->ro, err);
    if (st) {
        fprintf(stderr, "regolith run: %s\n", err->message);
        return st == DEM_ERR_INVALID ? EXIT_USAGE : EXIT_RUN_ERROR;
    }
    return EXIT_OK;
}

static void print_summary(const struct dem_run *run)
{
    struct dem_run_summary sm;
    dem_run_get_summary(run, &sm);
    printf("run: %.2f cycles (%llu steps) in %.1f s, %.3g particle-steps/s; stopped by %s\n",
           sm.cycles, (unsigned long long)sm.steps, sm.wall_seconds,
           sm.particle_steps_per_second, sm.stopped_by);
    printf("bed depth (2 x median small height) %.2f cm\n", sm.bed_depth);
    if (isfinite(sm.rise_cycle)) {
        char ph[3][16];
        for (int j = 1; j < 4; j++)
            snprintf(ph[j - 1], sizeof ph[j - 1],
                     isfinite(sm.rise_cycle_phase[j]) ? "%.2f" : "never", sm.rise_cycle_phase[j]);
        printf("intruder surfaced (z_l > 2 median z_s) at cycle %.2f (test phase %.3f rad); "
               "at the other phases: %s, %s, %s\n",
               sm.rise_cycle, sm.test_phase[0], ph[0], ph[1], ph[2]);
    } else {
        printf("the intruder did not surface in this run\n");
    }
    printf("results: %s (H5MD; ParaView: the .xdmf beside it; `regolith info %s`)\n",
           dem_run_output_path(run), dem_run_output_path(run));
}

int cmd_run(int argc, char **argv)
{
    char *cmdline = progress_join_argv(argc, argv);
    static struct run_args a;
    memset(&a, 0, sizeof a);
    a.ro.checkpoint_minutes = -1;
    int rc = parse_run_args(argc, argv, &a);
    if (rc)
        return rc < 0 ? EXIT_OK : rc;
    struct progress_ctx pc = {.quiet = a.quiet, .tty = isatty(2)};
    a.ro.progress = progress_report;
    a.ro.ctx = &pc;
    dem_provenance_set(a.author, cmdline);
    if (progress_json_open("run", a.pjson, &pc))
        return EXIT_USAGE;
    pipeline_catch_stop_signals();
    struct dem_error err = {0};
    struct dem_run *run = NULL;
    enum dem_status st;
    if (a.resume) {
        const char *inputs[] = {a.resume};
        if (a.out && check_run_output("run", a.out, 1, a.force, inputs, 1))
            return EXIT_USAGE;
        a.ro.output = a.out;
        st = dem_run_resume(&run, a.resume, &a.ro, &err);
        if (st) {
            fprintf(stderr, "regolith run: %s\n", err.message);
            return st == DEM_ERR_INVALID || st == DEM_ERR_FORMAT ? EXIT_USAGE : EXIT_RUN_ERROR;
        }
    } else if ((rc = create_run(&a, &pc, &run, &err))) {
        return rc;
    }
    st = dem_run_execute(run);
    progress_done(&pc);
    progress_json_close(&pc);
    if (st) {
        fprintf(stderr, "regolith run: %s\n", dem_run_error(run));
        dem_run_free(run);
        return EXIT_RUN_ERROR;
    }
    print_summary(run);
    /* the convection pattern into /summary/convection (convection_run.c) */
    dem_error_clear(&err);
    struct pc_convection cv;
    int kept = pc_convection_store(dem_run_output_path(run), &cv, &err);
    if (kept < 0)
        fprintf(stderr, "regolith run: warning: the convection pattern is not in /summary: %s\n",
                dem_error_message(&err));
    else if (kept > 0) {
        if (!a.quiet)
            printf("convection (axis - wall) %.3g ± %.2g cm/cycle, layer mixing %.3f at the end: "
                   "in /summary/convection\n",
                   cv.c.convection, cv.c.convection_se, cv.c.mixing_final);
        pc_convection_free(&cv);
    }
    dem_run_free(run);
    return EXIT_OK;
}
