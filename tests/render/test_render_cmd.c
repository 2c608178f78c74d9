/* SPDX-License-Identifier: MIT
 * `regolith render` end to end on run files this test writes with core's run-file writer
 * (runfile.h, the writer `regolith run` uses): a small packed bed whose intruder rises over three
 * snapshots while the container shakes, observations four times as often as snapshots.
 *  - --all writes one PNG per snapshot and each is pixel-identical to rendering that snapshot
 *    straight through render/ with the positions, radii, species, layers, the container offset
 *    at the snapshot's step, time and cycle: so the reader read all of them correctly;
 *  - --time and --cycle pick the nearest snapshot (read back from the PNG's text chunks);
 *  - --color speed --view perspective and the default window work; --movie runs ffmpeg or
 *    prints its command;
 *  - a missing file, a file that is not HDF5, a run without /observables/container_z or without
 *    layers, and bad options exit with 2 and a message naming the file and what is missing.
 * Usage: test_render_cmd REGOLITH_EXE WORK_DIR */
#define _XOPEN_SOURCE 700 /* realpath */
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <png.h>

#include "bed.h"
#include "png_read.h"
#include "render.h"
#include "runfile.h"
#include "test.h"

#define W 180
#define H 240
#define F 3
#define NS 70

static const char *exe, *work;
static char out_text[8192];

/* Run `regolith render ARGS`, return its exit code; stdout + stderr land in out_text. */
static int run(const char *args)
{
    char cmd[4096], log[1024];
    snprintf(log, sizeof log, "%s/cmd_out.txt", work);
    snprintf(cmd, sizeof cmd, "cd '%s' && '%s' render %s > '%s' 2>&1", work, exe, args, log);
    int st = system(cmd);
    out_text[0] = 0;
    FILE *fp = fopen(log, "r");
    if (fp) {
        size_t n = fread(out_text, 1, sizeof out_text - 1, fp);
        out_text[n] = 0;
        fclose(fp);
    }
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}


static int file_exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: test_render_cmd REGOLITH_EXE WORK_DIR\n");
        return 2;
    }
    static char exe_abs[4096], work_abs[4096]; /* the commands run from inside work */
    if (!realpath(argv[1], exe_abs) || !realpath(argv[2], work_abs)) {
        fprintf(stderr, "test_render_cmd: cannot resolve %s or %s\n", argv[1], argv[2]);
        return 2;
    }
    exe = exe_abs;
    work = work_abs;
    static double x0[(NS + 1) * 3], pos[F][NS + 1][3], vel[F][NS + 1][3], r[NS + 1];
    static int32_t species[NS + 1], layer[NS + 1];
    size_t n = bed_generate(NS, 0.5, 1.0, 3.0, 3, x0, r, species, layer);
    CHECK(n == NS + 1);
    for (int k = 0; k < F; k++)
        for (size_t i = 0; i < n; i++) {
            for (int c = 0; c < 3; c++) {
                pos[k][i][c] = x0[3 * i + c];
                vel[k][i][c] = 0.5 * k * (c == 2) + 0.01 * (double)(i % 7);
            }
            if (species[i] == 1)
                pos[k][i][2] += 1.5 * k, vel[k][i][2] = 3.0; /* the intruder rises */
        }
    struct runfile_spec spec = {
        .n = n, .n_frames = F, .obs_per_frame = 4, .steps_per_obs = 50, .dt = 1e-3,
        .pos = &pos[0][0][0], .vel = &vel[0][0][0], .radius = r, .species = species,
        .layer = layer, .container_radius = 3.0, .floor_z = 0.0, .amplitude = 0.4,
        .omega = 2.0 * acos(-1.0) * 2.0, .vlen_strings = 1, .omit = OMIT_NONE,
    };
    char path[1024], bad[1024], nolayer[1024], args[2048], png_path[1200];
    snprintf(path, sizeof path, "%s/run.h5", work);
    CHECK(runfile_write(path, &spec) == 0);

    /* Every snapshot, compared with a direct render of what the file holds. */
    const char *window = "--window -4,4,-1,9";
    snprintf(args, sizeof args, "run.h5 --all -o cmd_frames --width %d --height %d %s --color layer",
             W, H, window);
    int rc = run(args);
    CHECK(rc == 0);
    if (rc)
        fprintf(stderr, "%s", out_text);
    /* issue 25 item 6: --all says where the frames went and how many */
    char said[128];
    snprintf(said, sizeof said, "%d frames (%dx%d) in cmd_frames/", F, W, H);
    CHECK(strstr(out_text, said) != NULL);
    if (!strstr(out_text, said))
        fprintf(stderr, "--all did not print '%s':\n%s", said, out_text);
    struct render_context *ctx = NULL;
    struct dem_error msg = {0};
    CHECK(render_context_create(W, H, NULL, &ctx, &msg) == RENDER_OK);
    struct render_options opt;
    render_options_init(&opt);
    opt.color = RENDER_COLOR_LAYER;
    opt.x_lo = -4, opt.x_hi = 4, opt.z_lo = -1, opt.z_hi = 9;
    const double pi = acos(-1.0);
    double worst_cz_shift = 0;
    for (int k = 0; k < F; k++) {
        double t = (double)(k * spec.obs_per_frame * spec.steps_per_obs) * spec.dt;
        struct render_frame fr = {
            .n = n, .x = &pos[k][0][0], .r = r, .species = species, .layer = layer,
            .container = {.kind = RENDER_CONTAINER_CYLINDER, .radius = 3.0,
                          .offset_z = spec.amplitude * sin(spec.omega * t)},
            .time = t, .cycle = spec.omega * t / (2 * pi), .name = "run",
        };
        worst_cz_shift = fmax(worst_cz_shift, fabs(fr.container.offset_z));
        CHECK(ctx && render_context_draw(ctx, &fr, &opt) == RENDER_OK);
        snprintf(png_path, sizeof png_path, "%s/cmd_frames/frame_%05d.png", work, k);
        struct decoded p;
        CHECK(read_png(png_path, &p) == 0);
        CHECK(p.w == W && p.h == H && p.color_type == PNG_COLOR_TYPE_RGB);
        const uint8_t *want = render_context_pixels(ctx, NULL, NULL);
        long n_diff = 0;
        for (size_t i = 0; p.rows && i < (size_t)W * H; i++)
            n_diff += memcmp(p.rows + 3 * i, want + 4 * i, 3) != 0;
        if (n_diff)
            fprintf(stderr, "frame %d: %ld pixels differ from the direct render\n", k, n_diff);
        CHECK(p.rows && n_diff == 0);
        char want_time[64];
        snprintf(want_time, sizeof want_time, "%.9g s", t);
        CHECK(!strcmp(p.time, want_time) && !strcmp(p.title, "run"));
        free(p.rows);
    }
    MEASURE("largest container offset among the snapshots", worst_cz_shift, "cm");
    CHECK(worst_cz_shift > 0.1); /* the snapshots do see the container shaken */
    snprintf(png_path, sizeof png_path, "%s/cmd_frames/frame_%05d.png", work, F);
    CHECK(!file_exists(png_path));

    /* --cycle and --time pick the nearest snapshot: cycles are 0, 0.8, 1.6. */
    CHECK(run("run.h5 --cycle 0.9 -o cmd_cycle.png --width 64 --height 64 --quiet") == 0);
    struct decoded p;
    snprintf(png_path, sizeof png_path, "%s/cmd_cycle.png", work);
    CHECK(read_png(png_path, &p) == 0 && !strcmp(p.cycle, "0.8"));
    free(p.rows);
    CHECK(run("run.h5 --time 0.39 -o cmd_time.png --width 64 --height 64 --rgba") == 0);
    snprintf(png_path, sizeof png_path, "%s/cmd_time.png", work);
    CHECK(read_png(png_path, &p) == 0 && !strcmp(p.time, "0.4 s") &&
          p.color_type == PNG_COLOR_TYPE_RGB_ALPHA);
    CHECK(strstr(out_text, "cmd_time.png") != NULL); /* names what it wrote */
    free(p.rows);

    /* Other modes and the default window (one snapshot, the last by default). */
    CHECK(run("run.h5 --color speed --view perspective -o cmd_persp.png --width 96 --height 128") ==
          0);
    CHECK(run("run.h5 -o cmd_default --width 96 --height 128 --quiet") == 0);
    snprintf(png_path, sizeof png_path, "%s/cmd_default/run_%05d.png", work, F - 1);
    CHECK(file_exists(png_path));

    /* issue 25 item 6: without --width/--height the picture takes the section window's
     * proportion, 1024 pixels along its longer side (the same bed in a cylinder 2 cm across
     * makes a window about three times as tall as wide); a given size or an explicit window
     * keep the square default. */
    struct decoded fit = {0}, sq = {0};
    struct runfile_spec tall = spec;
    tall.container_radius = 1.0;
    snprintf(png_path, sizeof png_path, "%s/tall.h5", work);
    CHECK(runfile_write(png_path, &tall) == 0);
    CHECK(run("tall.h5 -o cmd_fit.png --quiet") == 0);
    snprintf(png_path, sizeof png_path, "%s/cmd_fit.png", work);
    CHECK(read_png(png_path, &fit) == 0 && fit.h == 1024 && fit.w < 1024 && fit.w >= 384 &&
          fit.w % 2 == 0);
    fprintf(stderr, "default frame of a tall bed: %u x %u\n", (unsigned)fit.w, (unsigned)fit.h);
    CHECK(run("tall.h5 -o cmd_sq.png --height 1024 --quiet") == 0);
    snprintf(png_path, sizeof png_path, "%s/cmd_sq.png", work);
    CHECK(read_png(png_path, &sq) == 0 && sq.w == 1024 && sq.h == 1024);
    free(sq.rows);
    CHECK(run("tall.h5 -o cmd_sq.png --window -4,4,-1,9 --quiet") == 0);
    CHECK(read_png(png_path, &sq) == 0 && sq.w == 1024 && sq.h == 1024);
    free(fit.rows);
    free(sq.rows);

    /* The other container kinds of the layout. */
    static const char *kinds[] = {"box", "bowl", "floor"};
    for (int i = 0; i < 3; i++) {
        char kpath[1200];
        spec.kind = kinds[i];
        snprintf(kpath, sizeof kpath, "%s/run_%s.h5", work, kinds[i]);
        CHECK(runfile_write(kpath, &spec) == 0);
        snprintf(args, sizeof args, "run_%s.h5 --width 96 --height 128 --quiet -o cmd_%s.png",
                 kinds[i], kinds[i]);
        CHECK(run(args) == 0);
    }
    CHECK(run("run_bowl.h5 --view perspective --width 96 --height 128 --quiet -o cmd_bowl_p.png") ==
          0);
    spec.kind = "teacup";
    snprintf(bad, sizeof bad, "%s/no_cz.h5", work);
    CHECK(runfile_write(bad, &spec) == 0);
    CHECK(run("no_cz.h5") == 2 && strstr(out_text, "teacup"));
    spec.kind = NULL;

    /* The movie: assembled by ffmpeg if present, else the command is printed. */
    rc = run("run.h5 --movie cmd.mp4 -o cmd_movie --width 64 --height 64 --quiet");
    CHECK(rc == 0);
    snprintf(png_path, sizeof png_path, "%s/cmd.mp4", work);
    CHECK(file_exists(png_path) || (strstr(out_text, "ffmpeg") && strstr(out_text, "cmd.mp4") &&
                                    strstr(out_text, "frame_%05d.png")));

    /* Input errors: exit 2, the file named, what is missing said. */
    CHECK(run("missing.h5") == 2 && strstr(out_text, "missing.h5"));
    snprintf(bad, sizeof bad, "%s/not_hdf5.h5", work);
    FILE *fp = fopen(bad, "w");
    fputs("not an HDF5 file\n", fp);
    fclose(fp);
    CHECK(run("not_hdf5.h5") == 2 && strstr(out_text, "not_hdf5.h5") &&
          strstr(out_text, "not an HDF5 file"));
    spec.omit = OMIT_CONTAINER_Z;
    spec.vlen_strings = 0; /* and fixed-length string attributes this time */
    snprintf(bad, sizeof bad, "%s/no_cz.h5", work);
    CHECK(runfile_write(bad, &spec) == 0);
    CHECK(run("no_cz.h5 --width 32 --height 32") == 2 && strstr(out_text, "no_cz.h5") &&
          strstr(out_text, "/observables/container_z"));
    spec.omit = OMIT_LAYER;
    snprintf(nolayer, sizeof nolayer, "%s/no_layer.h5", work);
    CHECK(runfile_write(nolayer, &spec) == 0);
    CHECK(run("no_layer.h5 --width 32 --height 32 --quiet -o cmd_nolayer.png") == 0);
    CHECK(run("no_layer.h5 --color layer --width 32 --height 32") == 2 &&
          strstr(out_text, "no_layer.h5") && strstr(out_text, "/particles/all/layer"));
    spec.omit = OMIT_CONTAINER_KIND;
    CHECK(runfile_write(bad, &spec) == 0);
    CHECK(run("no_cz.h5") == 2 && strstr(out_text, "kind"));
    CHECK(run("run.h5 --frame 7") == 2 && strstr(out_text, "0 ... 2"));
    CHECK(run("run.h5 --color plaid") == 2 && strstr(out_text, "plaid"));
    CHECK(run("run.h5 --width 0") == 2);
    CHECK(run("run.h5 --all -o x.png") == 2);
    CHECK(run("run.h5 --bogus") == 2 && strstr(out_text, "--bogus"));
    CHECK(run("") == 2);
    CHECK(run("--help") == 0 && strstr(out_text, "examples"));
    render_context_free(ctx);
    return test_exit();
}
