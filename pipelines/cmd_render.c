/* SPDX-License-Identifier: MIT
 * `regolith render RUN.h5`: PNG frames (and an ffmpeg movie) of a run's snapshots.
 *
 * Reads the run file through core's reader (dem_runfile.h): the snapshots' positions, radius,
 * species, layer, velocity (for --color speed), the observables container_z (the floor's offset,
 * matched to each snapshot by step) and cycle (else omega t / 2 pi), and the [container] and
 * [shaking] parameters. Hands each snapshot to render/ and
 * writes it with render_png_write(). The window is the same for every frame of a run, so a movie
 * does not jitter: the container's width, from below the lowest floor position to above the
 * highest sphere top of every snapshot (--window auto, the default: a dilating bed and a rising
 * intruder are never cut off) or of the first snapshot plus twice the shaking amplitude
 * (--window first, the old default).
 * Exit codes: 0 ok, 1 run error (rendering, writing), 2 usage or input error. */
/* environ, for posix_spawnp: <unistd.h> declares it with _GNU_SOURCE (glibc's documented way) */
#define _GNU_SOURCE
#include <errno.h>
#include <float.h>
#include <math.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "dem_runfile.h"
#include "frames.h"
#include "pipeline_util.h"
#include "render.h"

/* ---------------------------------------------------------------- the run file */

struct run {
    const char *path;
    char name[256];        /* the file's stem: names frame files */
    char title[256];       /* the caption's scene name: [scene] name, else the stem */
    struct dem_runfile *f; /* read through core's run-file reader */
    int have_vel;          /* velocities are read (--color speed) */
    size_t n, n_frames;
    int64_t *step;         /* [F] snapshot steps */
    double *time;          /* [F] [s] */
    double *radius;        /* [N] [cm] */
    int32_t *species;      /* [N] */
    int32_t *layer;        /* [N] or NULL if absent */
    char no_layer[1024];   /* why there are no layers */
    double *cycles;        /* [F] each snapshot's shaking cycle (frames_cycles) */
    struct frames_series cz;
    struct render_container box;
    double amplitude, omega; /* [cm], [rad/s] */
    struct dem_error err;    /* the last failure */
};

static void run_close(struct run *r)
{
    dem_runfile_close(r->f);
    free(r->step);
    free(r->time);
    free(r->radius);
    free(r->species);
    free(r->layer);
    free(r->cycles);
    frames_series_free(&r->cz);
}

/* The reader's message into r->err; returns -1. */
static int fail(struct run *r, const char *also)
{
    dem_error_set(&r->err, DEM_ERR_FORMAT, "%s%s", dem_runfile_error(r->f), also);
    return -1;
}

/* A numeric /parameters value; required or defaulting to *out's value. */
static int read_attr(struct run *r, const char *section, const char *key, double *out,
                     int required)
{
    if (!required && !dem_runfile_has_parameter(r->f, section, key))
        return 0;
    return dem_runfile_parameter(r->f, section, key, out) ? fail(r, "") : 0;
}

static int run_open(struct run *r, const char *path, int need_velocity)
{
    memset(r, 0, sizeof *r);
    r->path = path;
    const char *base = strrchr(path, '/');
    snprintf(r->name, sizeof r->name, "%s", base ? base + 1 : path);
    char *dot = strrchr(r->name, '.');
    if (dot && dot != r->name)
        *dot = 0;
    if (dem_runfile_open(&r->f, path, &r->err))
        return -1;
    snprintf(r->title, sizeof r->title, "%s", r->name);
    if (dem_runfile_has_parameter(r->f, "scene", "name") &&
        dem_runfile_parameter_text(r->f, "scene", "name", r->title, sizeof r->title))
        return fail(r, "");
    if (dem_runfile_snapshots(r->f, &r->step, &r->time, &r->n_frames))
        return fail(r, "");
    struct dem_runfile_particles p;
    if (dem_runfile_read_particles(r->f, &p))
        return fail(r, "");
    r->n = p.n;
    r->radius = p.radius;
    r->species = p.species;
    r->layer = p.layer;
    free(p.id); /* rows are drawn by index */
    if (!r->layer)
        snprintf(r->no_layer, sizeof r->no_layer, "%s", dem_runfile_error(r->f));
    /* the snapshots' shape, checked on the first one */
    double(*rows)[3] = malloc((r->n ? r->n : 1) * sizeof *rows);
    if (!rows) {
        dem_error_set(&r->err, DEM_ERR_NOMEM, "%s: out of memory", path);
        return -1;
    }
    int bad = dem_runfile_snapshot(r->f, DEM_RUNFILE_POSITION, 0, r->n, rows) ? fail(r, "") : 0;
    if (!bad && need_velocity) {
        bad = dem_runfile_snapshot(r->f, DEM_RUNFILE_VELOCITY, 0, r->n, rows)
                  ? fail(r, " (needed by --color speed)")
                  : 0;
        r->have_vel = !bad;
    }
    free(rows);
    if (bad || frames_series_read(r->f, "container_z", &r->cz, &r->err))
        return -1;

    char kind[32];
    if (dem_runfile_parameter_text(r->f, "container", "kind", kind, sizeof kind))
        return fail(r, "");
    struct render_container *b = &r->box;
    b->kind = !strcmp(kind, "cylinder") ? RENDER_CONTAINER_CYLINDER
              : !strcmp(kind, "box")    ? RENDER_CONTAINER_BOX
              : !strcmp(kind, "bowl")   ? RENDER_CONTAINER_BOWL
              : !strcmp(kind, "floor")  ? RENDER_CONTAINER_FLOOR
                                        : RENDER_CONTAINER_NONE;
    if (b->kind == RENDER_CONTAINER_NONE) {
        dem_error_set(&r->err, DEM_ERR_FORMAT,
                      "%s: unknown container kind '%s' in the run's [container]", path, kind);
        return -1;
    }
    const char *pc = "container";
    if (read_attr(r, pc, "floor_z", &b->floor_z, 1) ||
        read_attr(r, pc, "radius", &b->radius, b->kind == RENDER_CONTAINER_CYLINDER) ||
        read_attr(r, pc, "size_x", &b->size_x, b->kind == RENDER_CONTAINER_BOX) ||
        read_attr(r, pc, "size_y", &b->size_y, b->kind == RENDER_CONTAINER_BOX) ||
        read_attr(r, pc, "bowl_radius", &b->bowl_radius, b->kind == RENDER_CONTAINER_BOWL) ||
        read_attr(r, pc, "bowl_cap", &b->bowl_cap, 0) ||
        read_attr(r, "shaking", "amplitude", &r->amplitude, 0) ||
        read_attr(r, "shaking", "omega", &r->omega, 0))
        return -1;
    if (!(r->cycles = malloc(r->n_frames * sizeof *r->cycles))) {
        dem_error_set(&r->err, DEM_ERR_NOMEM, "%s: out of memory", path);
        return -1;
    }
    return frames_cycles(r->f, r->n_frames, r->step, r->time, r->omega, r->cycles, &r->err);
}

/* Read snapshot k of an element into buf [N][3]. */
static int read_block(struct run *r, enum dem_runfile_element which, size_t k, double *buf)
{
    return dem_runfile_snapshot(r->f, which, k, r->n, (double(*)[3])buf) ? fail(r, "") : 0;
}

/* ---------------------------------------------------------------- the command */

struct args {
    const char *input, *output, *movie, *font;
    struct frames_selection sel; /* --time, --cycle, --frame, --all (frames.h) */
    long width, height, fps, level;
    double duration;    /* --duration [s]; 0 = not given */
    int rgba, timing, quiet, have_window, have_fps;
    int have_size; /* --width or --height given */
    enum { WIN_AUTO, WIN_FIRST } win_mode; /* without explicit --window XLO,XHI,ZLO,ZHI */
    double window[4];
    struct render_options opt;
};

static void usage(FILE *out)
{
    fprintf(out,
            "usage: regolith render RUN.h5 [-o DIR|FILE.png] [--time T | --cycle C | --frame K | --all]\n"
            "                       [--width W] [--height H] [--slab CM] [--color kind|layer|speed]\n"
            "                       [--view section|perspective] [--vmax CM_PER_S]\n"
            "                       [--window auto|first|XLO,XHI,ZLO,ZHI] [--movie OUT.mp4]\n"
            "                       [--duration SECONDS | --fps N]\n"
            "                       [--rgba] [--level 0-9] [--font FILE.ttf] [--timing] [--quiet]\n"
            "\n"
            "Render snapshots of a run file as PNG: a cross-section through the container's axis\n"
            "(spheres whose centres lie in a slab, default one small diameter thick) or a perspective\n"
            "view of the bed cut open along that plane, with the container at its shaken position.\n"
            "\n"
            "  -o PATH          FILE.png for one snapshot; otherwise a folder (created). Default: one\n"
            "                   snapshot to ./STEM_KKKKK.png, --all to ./STEM_frames/frame_KKKKK.png\n"
            "  --time T         the snapshot nearest to time T [s]\n"
            "  --cycle C        the snapshot nearest to shaking cycle C\n"
            "  --frame K        snapshot number K (0 = first; default: the last snapshot)\n"
            "  --all            every snapshot, as numbered frames (progress on stderr)\n"
            "  --width, --height  image size in pixels (default: 1024 along the section window's\n"
            "                   longer side, the other side in its proportion, so a tall bed fills\n"
            "                   the frame; 1024 x 1024 with --view perspective or XLO,XHI,ZLO,ZHI)\n"
            "  --slab CM        slab thickness [cm] (default: one small-sphere diameter)\n"
            "  --color MODE     kind (intruder cyan, default), layer (initial top red, bottom blue),\n"
            "                   speed (viridis, 0 to --vmax; default vmax = amplitude * omega)\n"
            "  --view VIEW      section (orthographic, default) or perspective\n"
            "  --window W       the section's window, the same for every frame: auto (default: the\n"
            "                   container's width, from the lowest floor to the highest sphere top\n"
            "                   of all snapshots), first (from the first snapshot's top + 2\n"
            "                   amplitudes), or XLO,XHI,ZLO,ZHI [cm]\n"
            "  --movie OUT.mp4  implies --all; runs ffmpeg if installed, else prints its command\n"
            "  --duration S     movie length [s]; default: 25 frames/s, stretched to at least 10 s\n"
            "                   (a 35-snapshot run plays in 10 s at 3.5 frames/s)\n"
            "  --fps N          movie frame rate instead of a duration\n"
            "  --rgba           write RGBA instead of RGB PNG\n"
            "  --level Z        PNG zlib level (default 3)\n"
            "  --font FILE      TrueType font for the caption (default DejaVu Sans)\n"
            "  --timing         print where the time went: reading, drawing, PNG encoding\n"
            "  -q, --quiet      no progress or summary line on stderr\n"
            "  -h, --help       this help\n"
            "Options take --opt VALUE or --opt=VALUE, spelled out in full.\n"
            "\n"
            "examples:\n"
            "  regolith render bed.h5 --cycle 0 -o before.png\n"
            "  regolith render bed.h5 --color layer -o after.png\n"
            "  regolith render bed.h5 --all --movie bed.mp4 --width 720 --height 1280\n"
            "  regolith render bed.h5 --time 2.5 --view perspective --color speed -o t2.5.png\n"
            "\n"
            "exit codes: 0 ok, 1 run error (rendering, writing), 2 usage or input error\n");
}

static int parse_args(int argc, char **argv, struct args *a)
{
    memset(a, 0, sizeof *a);
    a->width = a->height = 1024;
    a->fps = 25;
    a->level = 3;
    render_options_init(&a->opt);
    int took, c;
    const char *v;
    struct cli_parser cp;
    const struct cli_command *table = cli_find("render");
    cli_begin(&cp, "render", argc, argv);
    while ((c = cli_next(&cp, &v)) != CLI_END) {
        char o[64] = "";
        for (const struct cli_option *t = table->opts; t->name; t++)
            if (t->id == c)
                snprintf(o, sizeof o, "--%s", t->name);
        double x = 0;
        uint64_t u = 0;
        struct dem_error perr = {0};
        if (c == CLI_ERROR) {
            cli_end(&cp);
            return -1;
        }
#define FAIL_PARSE                                                                      \
    do {                                                                                \
        cli_end(&cp);                                                                   \
        return -1;                                                                      \
    } while (0)
#define NEED_VALUE
#define NUMBER(lo, hi)                                                                             \
    if (pipeline_parse_double(o, v, (lo), (hi), &x, &perr)) {                                      \
        fprintf(stderr, "regolith render: %s\n", perr.message);                                    \
        FAIL_PARSE;                                                                                \
    }
#define WHOLE(lo, hi)                                                                              \
    if (pipeline_parse_u64(o, v, (lo), (hi), &u, &perr)) {                                         \
        fprintf(stderr, "regolith render: %s\n", perr.message);                                    \
        FAIL_PARSE;                                                                                \
    }
        if (!strcmp(o, "--help")) {
            cli_end(&cp);
            usage(stdout);
            return 1;
        } else if (!strcmp(o, "-o") || !strcmp(o, "--output")) {
            NEED_VALUE;
            a->output = v;
        } else if ((took = frames_take_option(&a->sel, o, v, &perr)) != 0) {
            if (took < 0) {
                fprintf(stderr, "regolith render: %s\n", perr.message);
                FAIL_PARSE;
            }
        } else if (!strcmp(o, "--width") || !strcmp(o, "--height")) {
            WHOLE(1, 16384);
            *(o[2] == 'w' ? &a->width : &a->height) = (long)u;
            a->have_size = 1;
        } else if (!strcmp(o, "--slab")) {
            NUMBER(0, DBL_MAX);
            a->opt.slab = x;
        } else if (!strcmp(o, "--vmax")) {
            NUMBER(0, DBL_MAX);
            a->opt.speed_max = x;
        } else if (!strcmp(o, "--fps")) {
            WHOLE(1, 1000);
            a->fps = (long)u;
            a->have_fps = 1;
        } else if (!strcmp(o, "--duration")) {
            NUMBER(0.01, 86400);
            a->duration = x;
        } else if (!strcmp(o, "--level")) {
            WHOLE(0, 9);
            a->level = (long)u;
        } else if (!strcmp(o, "--color")) {
            NEED_VALUE;
            if (!strcmp(v, "kind"))
                a->opt.color = RENDER_COLOR_KIND;
            else if (!strcmp(v, "layer"))
                a->opt.color = RENDER_COLOR_LAYER;
            else if (!strcmp(v, "speed"))
                a->opt.color = RENDER_COLOR_SPEED;
            else {
                fprintf(stderr, "regolith render: --color: '%s' is not kind, layer or speed\n", v);
                FAIL_PARSE;
            }
        } else if (!strcmp(o, "--view")) {
            NEED_VALUE;
            if (!strcmp(v, "section"))
                a->opt.view = RENDER_VIEW_SECTION;
            else if (!strcmp(v, "perspective"))
                a->opt.view = RENDER_VIEW_PERSPECTIVE;
            else {
                fprintf(stderr, "regolith render: --view: '%s' is not section or perspective\n", v);
                FAIL_PARSE;
            }
        } else if (!strcmp(o, "--window") && v && (!strcmp(v, "auto") || !strcmp(v, "first"))) {
            a->win_mode = v[0] == 'a' ? WIN_AUTO : WIN_FIRST;
            a->have_window = 0;
        } else if (!strcmp(o, "--window")) {
            NEED_VALUE;
            double *w = a->window;
            char buf[512];
            snprintf(buf, sizeof buf, "%s", v);
            int nw = 0, bad = strlen(v) >= sizeof buf;
            for (char *save = NULL, *t = strtok_r(buf, ",", &save); t && !bad;
                 t = strtok_r(NULL, ",", &save))
                bad = nw == 4 ||
                      pipeline_parse_double("--window", t, -DBL_MAX, DBL_MAX, &w[nw++], &perr);
            if (bad || nw != 4 || strstr(v, ",,") || v[0] == ',' || v[strlen(v) - 1] == ',' ||
                !(w[1] > w[0]) || !(w[3] > w[2])) {
                fprintf(stderr, "regolith render: --window wants auto, first or XLO,XHI,ZLO,ZHI "
                                "with XLO < XHI and ZLO < ZHI, got '%s'\n", v);
                FAIL_PARSE;
            }
            a->have_window = 1;
        } else if (!strcmp(o, "--movie")) {
            NEED_VALUE;
            a->movie = v;
        } else if (!strcmp(o, "--font")) {
            NEED_VALUE;
            a->font = v;
        } else if (!strcmp(o, "--rgba") || !strcmp(o, "--timing") || !strcmp(o, "--quiet")) {
            *(o[2] == 'r' ? &a->rgba : o[2] == 't' ? &a->timing : &a->quiet) = 1;
        }
#undef NUMBER
#undef WHOLE
#undef NEED_VALUE
#undef FAIL_PARSE
    }
    cli_end(&cp);
    if (optind < argc)
        a->input = argv[optind];
    if (optind + 1 < argc) {
        fprintf(stderr, "regolith render: one run file at a time ('%s' and '%s')\n", a->input,
                argv[optind + 1]);
        return -1;
    }
    if (!a->input) {
        fprintf(stderr, "regolith render: no run file given; see regolith render --help\n");
        return -1;
    }
    if (a->sel.n_given > 1) {
        fprintf(stderr, "regolith render: choose one of --time, --cycle, --frame, --all\n");
        return -1;
    }
    if (a->movie && a->sel.kind != FRAMES_ALL && a->sel.n_given) {
        fprintf(stderr, "regolith render: --movie renders every snapshot; drop --time/--cycle/--frame\n");
        return -1;
    }
    if (a->have_fps && a->duration > 0) {
        fprintf(stderr, "regolith render: give --fps or --duration, not both\n");
        return -1;
    }
    if ((a->have_fps || a->duration > 0) && !a->movie) {
        fprintf(stderr, "regolith render: --fps and --duration set the movie's pace: add --movie OUT.mp4\n");
        return -1;
    }
    if (a->movie)
        a->sel.kind = FRAMES_ALL;
    size_t lo = a->output ? strlen(a->output) : 0;
    if (a->sel.kind == FRAMES_ALL && lo > 4 && !strcmp(a->output + lo - 4, ".png")) {
        fprintf(stderr, "regolith render: --all writes numbered frames: -o takes a folder, not '%s'\n",
                a->output);
        return -1;
    }
    return 0;
}

static int find_in_path(const char *exe)
{
    const char *path = getenv("PATH");
    char buf[PIPELINE_MSG];
    while (path && *path) {
        const char *colon = strchr(path, ':');
        size_t len = colon ? (size_t)(colon - path) : strlen(path);
        snprintf(buf, sizeof buf, "%.*s/%s", (int)len, path, exe);
        if (len && access(buf, X_OK) == 0)
            return 1;
        path = colon ? colon + 1 : NULL;
    }
    return 0;
}

/* CPU time of the whole process (llvmpipe's rasteriser threads included) [s]. */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The extent [xl, xh, bottom, top] of one snapshot's spheres [cm], merged into e. */
static void extent_add(const struct run *r, const double *x, double e[4])
{
    for (size_t i = 0; i < r->n; i++) {
        e[0] = fmin(e[0], x[3 * i] - r->radius[i]);
        e[1] = fmax(e[1], x[3 * i] + r->radius[i]);
        e[2] = fmin(e[2], x[3 * i + 2] - r->radius[i]);
        e[3] = fmax(e[3], x[3 * i + 2] + r->radius[i]);
    }
}

/* The section window every frame of the run shares (see the file's comment). x is scratch space
 * for one snapshot. Returns -1 with r->err set if a snapshot cannot be read. */
static int run_window(struct run *r, int mode, double *x, double win[4])
{
    const struct render_container *b = &r->box;
    double e[4] = {DBL_MAX, -DBL_MAX, DBL_MAX, -DBL_MAX};
    size_t n_scan = mode == WIN_FIRST ? 1 : r->n_frames;
    for (size_t k = 0; k < n_scan; k++) {
        if (read_block(r, DEM_RUNFILE_POSITION, k, x))
            return -1;
        extent_add(r, x, e);
    }
    double xl = e[0], xh = e[1], bottom = e[2], top = e[3];
    if (b->kind == RENDER_CONTAINER_CYLINDER)
        xl = b->axis_x - b->radius, xh = b->axis_x + b->radius;
    else if (b->kind == RENDER_CONTAINER_BOX)
        xl = b->axis_x - 0.5 * b->size_x, xh = b->axis_x + 0.5 * b->size_x;
    bottom = fmin(bottom, b->floor_z) - fabs(r->amplitude); /* the floor at its lowest */
    /* first: the bed may still rise by about two amplitudes; auto has seen every snapshot, and
     * between two snapshots a sphere moves by less than the amplitude's worth of margin kept */
    top += (mode == WIN_FIRST ? 2.0 : 1.0) * fabs(r->amplitude);
    if (!(xh > xl))
        xl = -1, xh = 1;
    if (!(top > bottom))
        bottom = -1, top = 1;
    double m = 0.05 * fmax(xh - xl, top - bottom);
    win[0] = xl - m, win[1] = xh + m, win[2] = bottom - m, win[3] = top + m;
    return 0;
}

/* The picture's size when neither --width nor --height nor an explicit window is given: 1024
 * pixels along the section window's longer side and the other side in the window's proportion
 * (even, for the movie's encoder; at least 384, so the caption fits), so a tall bed fills the
 * frame instead of a quarter of a square. */
static void fit_size(const struct render_options *o, long *width, long *height)
{
    double w = o->x_hi - o->x_lo, h = o->z_hi - o->z_lo;
    if (!(w > 0) || !(h > 0))
        return;
    long side = 1024, other = 2 * lround(0.5 * side * fmin(w, h) / fmax(w, h));
    other = other < 384 ? 384 : other;
    *width = w >= h ? side : other;
    *height = w >= h ? other : side;
}

int cmd_render(int argc, char **argv)
{
    struct args a;
    int pa = parse_args(argc, argv, &a);
    if (pa)
        return pa > 0 ? EXIT_OK : EXIT_USAGE;
    struct run r = {0};
    int rc = EXIT_OK;
    struct render_context *ctx = NULL;
    double *x = NULL, *v = NULL, *speed = NULL;
    if (run_open(&r, a.input, a.opt.color == RENDER_COLOR_SPEED)) {
        fprintf(stderr, "regolith render: %s\n", r.err.message);
        rc = EXIT_USAGE;
        goto done;
    }
    if (a.opt.color == RENDER_COLOR_LAYER && !r.layer) {
        fprintf(stderr, "regolith render: %s (needed by --color layer)\n", r.no_layer);
        rc = EXIT_USAGE;
        goto done;
    }
    size_t first, last;
    struct dem_error serr = {0};
    if (frames_resolve(&a.sel, r.path, r.n_frames, r.time, r.cycles, r.omega, 0, &first, &last,
                       &serr)) {
        fprintf(stderr, "regolith render: %s\n", serr.message);
        rc = EXIT_USAGE;
        goto done;
    }

    x = malloc((r.n ? r.n : 1) * 3 * sizeof *x);
    v = malloc((r.n ? r.n : 1) * 3 * sizeof *v);
    speed = malloc((r.n ? r.n : 1) * sizeof *speed);
    if (!x || !v || !speed) {
        fprintf(stderr, "regolith render: out of memory for %zu particles\n", r.n);
        rc = EXIT_RUN_ERROR;
        goto done;
    }
    if (a.have_window) {
        memcpy(&a.opt.x_lo, a.window, 2 * sizeof(double));
        memcpy(&a.opt.z_lo, a.window + 2, 2 * sizeof(double));
    } else {
        double win[4];
        if (run_window(&r, a.win_mode, x, win)) {
            fprintf(stderr, "regolith render: %s\n", r.err.message);
            rc = EXIT_USAGE;
            goto done;
        }
        a.opt.x_lo = win[0], a.opt.x_hi = win[1], a.opt.z_lo = win[2], a.opt.z_hi = win[3];
    }
    if (!a.have_size && !a.have_window && a.opt.view == RENDER_VIEW_SECTION)
        fit_size(&a.opt, &a.width, &a.height);
    struct dem_error msg = {0};
    enum render_status st =
        render_context_create((size_t)a.width, (size_t)a.height, a.font, &ctx, &msg);
    if (st != RENDER_OK) {
        fprintf(stderr, "regolith render: %s\n", msg.message);
        rc = st == RENDER_ERR_ARG || st == RENDER_ERR_FONT ? EXIT_USAGE : EXIT_RUN_ERROR;
        goto done;
    }
    if (a.opt.color == RENDER_COLOR_SPEED && !(a.opt.speed_max > 0)) {
        a.opt.speed_max = fabs(r.amplitude * r.omega); /* still 0 = per-frame maximum */
        if (a.opt.speed_max > 0)
            a.opt.speed_max_label = "A*omega (shaking speed)";
    }

    char dir[PIPELINE_PATH] = ".", file[PIPELINE_PATH + 64];
    size_t lo = a.output ? strlen(a.output) : 0;
    int single_file = a.sel.kind != FRAMES_ALL && lo > 4 && !strcmp(a.output + lo - 4, ".png");
    if (a.output && !single_file)
        snprintf(dir, sizeof dir, "%s", a.output);
    else if (a.sel.kind == FRAMES_ALL)
        snprintf(dir, sizeof dir, "%s_frames", r.name);
    if (!single_file && pipeline_make_dirs(dir)) {
        fprintf(stderr, "regolith render: cannot create folder '%s': %s\n", dir, strerror(errno));
        rc = EXIT_RUN_ERROR;
        goto done;
    }

    double t_read = 0, t_draw = 0, t_png = 0, t_first = 0, t_first_draw = 0, t_start = pipeline_now();
    double cpu_start = cpu_now(), cpu_after_first = cpu_start;
    size_t n_out = 0, total = last - first + 1;
    int tty = isatty(2);
    for (size_t k = first; k <= last; k++) {
        double t0 = pipeline_now();
        if (read_block(&r, DEM_RUNFILE_POSITION, k, x) ||
            (r.have_vel && read_block(&r, DEM_RUNFILE_VELOCITY, k, v))) {
            fprintf(stderr, "regolith render: %s\n", r.err.message);
            rc = EXIT_USAGE;
            goto done;
        }
        if (r.have_vel)
            for (size_t i = 0; i < r.n; i++)
                speed[i] = sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] +
                                v[3 * i + 2] * v[3 * i + 2]);
        struct render_frame fr = {
            .n = r.n, .x = x, .r = r.radius, .species = r.species, .layer = r.layer,
            .speed = r.have_vel ? speed : NULL, .container = r.box, .time = r.time[k],
            .cycle = r.cycles[k], .name = r.title,
        };
        fr.container.offset_z = frames_series_at(&r.cz, r.step[k]);
        if (isnan(fr.container.offset_z)) {
            fprintf(stderr, "regolith render: %s: the observable container_z has no value at or "
                            "before step %lld (snapshot %zu)\n", r.path, (long long)r.step[k], k);
            rc = EXIT_USAGE;
            goto done;
        }
        double t1 = pipeline_now();
        st = render_context_draw(ctx, &fr, &a.opt);
        if (st != RENDER_OK) {
            fprintf(stderr, "regolith render: %s: snapshot %zu: %s\n", r.path, k,
                    render_context_error(ctx));
            rc = st == RENDER_ERR_ARG ? EXIT_USAGE : EXIT_RUN_ERROR;
            goto done;
        }
        double t2 = pipeline_now();
        if (single_file)
            snprintf(file, sizeof file, "%s", a.output);
        else if (a.sel.kind == FRAMES_ALL)
            snprintf(file, sizeof file, "%s/frame_%05zu.png", dir, k - first);
        else
            snprintf(file, sizeof file, "%s/%s_%05zu.png", dir, r.name, k);
        struct render_png_meta meta = {r.title, "regolith " REGOLITH_VERSION, fr.time, fr.cycle};
        st = render_png_write(file, render_context_pixels(ctx, NULL, NULL), (size_t)a.width,
                              (size_t)a.height, a.rgba ? 4 : 3, (int)a.level, &meta, &msg);
        if (st != RENDER_OK) {
            fprintf(stderr, "regolith render: %s\n", msg.message);
            rc = EXIT_RUN_ERROR;
            goto done;
        }
        double t3 = pipeline_now();
        if (n_out == 0)
            t_first = t3 - t0, t_first_draw = t2 - t1, cpu_after_first = cpu_now();
        else
            t_read += t1 - t0, t_draw += t2 - t1, t_png += t3 - t2;
        n_out++;
        if (!a.quiet && total > 1 &&
            (tty || n_out == total || n_out % (total / 10 ? total / 10 : 1) == 0))
            fprintf(stderr, "%srender: frame %zu/%zu (%.1f frames/s)%s", tty ? "\r" : "", n_out,
                    total, n_out / (pipeline_now() - t_start), tty && n_out < total ? "" : "\n");
        if (!a.quiet && total == 1)
            fprintf(stderr, "render: %s (t = %.4g s, cycle %.3g, %zu of %zu spheres in view)\n",
                    file, fr.time, fr.cycle, render_context_n_drawn(ctx), r.n);
    }
    if (!a.quiet && a.sel.kind == FRAMES_ALL)
        fprintf(stderr, "render: %zu frame%s (%ldx%ld) in %s/: frame_00000.png ... "
                        "frame_%05zu.png\n", n_out, n_out == 1 ? "" : "s", a.width, a.height,
                dir, n_out ? n_out - 1 : 0);
    if (a.timing) {
        /* The first frame pays for llvmpipe compiling its shaders; the rest is the steady state. */
        double all = pipeline_now() - t_start;
        printf("frames %zu, %ldx%ld, %zu particles, %.2f frames/s overall\n", n_out, a.width,
               a.height, r.n, n_out / all);
        printf("first frame %.1f ms (draw %.1f ms, includes llvmpipe's shader compilation)\n",
               1e3 * t_first, 1e3 * t_first_draw);
        if (n_out > 1) {
            size_t m = n_out - 1;
            double per = (t_read + t_draw + t_png) / m;
            printf("then per frame: read %.2f ms, draw %.2f ms, png %.2f ms = %.2f ms, "
                   "%.2f frames/s\n", 1e3 * t_read / m, 1e3 * t_draw / m, 1e3 * t_png / m,
                   1e3 * per, 1.0 / per);
            printf("process CPU time per frame %.2f ms (all threads; what a busy machine "
                   "cannot take away)\n", 1e3 * (cpu_now() - cpu_after_first) / m);
        }
    }
    if (a.movie) {
        /* Pace: --fps; else --duration; else 25 frames/s unless that plays for under 10 s, when
         * the frames are stretched over 10 s (players get 25 frames/s either way: -r 25). */
        char pattern[PIPELINE_PATH + 32], rate[32];
        double fps = a.have_fps ? (double)a.fps
                     : a.duration > 0 ? (double)n_out / a.duration
                                      : fmin(25.0, (double)n_out / 10.0);
        snprintf(pattern, sizeof pattern, "%s/frame_%%05d.png", dir);
        snprintf(rate, sizeof rate, "%.6g", fps);
        char *cmd[] = {"ffmpeg", "-y", "-loglevel", "error", "-framerate", rate, "-i", pattern,
                       "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-r", "25", "-c:v", "libx264",
                       "-pix_fmt", "yuv420p", (char *)a.movie, NULL};
        if (!find_in_path("ffmpeg")) {
            printf("ffmpeg is not installed (Debian: apt install ffmpeg); to make the movie run:\n ");
            for (char **c = cmd; *c; c++)
                printf(strchr(*c, '(') || strchr(*c, '%') ? " '%s'" : " %s", *c);
            printf("\n");
        } else {
            pid_t pid;
            int status = 0;
            if (posix_spawnp(&pid, "ffmpeg", NULL, NULL, cmd, environ) != 0 ||
                waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
                fprintf(stderr, "regolith render: ffmpeg failed making '%s' from %s\n", a.movie,
                        pattern);
                rc = EXIT_RUN_ERROR;
                goto done;
            }
            if (!a.quiet)
                fprintf(stderr, "render: movie %s (%zu frames at %.3g frames/s: %.3g s; "
                                "--duration S or --fps N to change)\n",
                        a.movie, n_out, fps, n_out / fps);
        }
    }
done:
    render_context_free(ctx);
    free(x);
    free(v);
    free(speed);
    run_close(&r);
    return rc;
}
