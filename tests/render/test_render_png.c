/* SPDX-License-Identifier: MIT
 * PNG output read back with libpng's own reader: size, bit depth, colour type (RGB and RGBA),
 * the text chunks (Title, Software, Simulation time, Cycle), and the pixels equal to the
 * framebuffer; two renders of the same input give byte-identical files; write errors are
 * reported with the path. */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>

#include "fixture.h"
#include "png_read.h"
#include "render.h"
#include "test.h"

#define W 200
#define H 150

static unsigned char *slurp(const char *path, size_t *n)
{
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return NULL;
    fseek(fp, 0, SEEK_END);
    long len = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)len);
    *n = fread(b, 1, (size_t)len, fp);
    fclose(fp);
    return b;
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : ".";
    char p_rgba[512], p_rgb[512], p_again[512];
    struct dem_error msg = {0};
    snprintf(p_rgba, sizeof p_rgba, "%s/test_png_rgba.png", dir);
    snprintf(p_rgb, sizeof p_rgb, "%s/test_png_rgb.png", dir);
    snprintf(p_again, sizeof p_again, "%s/test_png_again.png", dir);

    struct render_context *ctx = NULL;
    enum render_status st = render_context_create(W, H, NULL, &ctx, &msg);
    if (st != RENDER_OK) {
        fprintf(stderr, "%s\n", msg.message);
        return 1;
    }
    struct fixture fx;
    fixture_init(&fx);
    struct render_options opt;
    render_options_init(&opt);
    opt.color = RENDER_COLOR_LAYER;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    const uint8_t *img = render_context_pixels(ctx, NULL, NULL);
    struct render_png_meta meta = {"five spheres", "regolith " REGOLITH_VERSION, 1.25, 2.5};
    CHECK(render_png_write(p_rgba, img, W, H, 4, -1, &meta, &msg) == RENDER_OK);
    CHECK(render_png_write(p_rgb, img, W, H, 3, 9, &meta, &msg) == RENDER_OK);

    struct decoded d;
    CHECK(read_png(p_rgba, &d) == 0);
    CHECK(d.w == W && d.h == H && d.depth == 8 && d.color_type == PNG_COLOR_TYPE_RGB_ALPHA);
    CHECK(!strcmp(d.title, "five spheres"));
    CHECK(!strcmp(d.software, "regolith " REGOLITH_VERSION));
    CHECK(!strcmp(d.time, "1.25 s"));
    CHECK(!strcmp(d.cycle, "2.5"));
    CHECK(d.rows && memcmp(d.rows, img, (size_t)W * H * 4) == 0);
    free(d.rows);

    CHECK(read_png(p_rgb, &d) == 0);
    CHECK(d.w == W && d.h == H && d.depth == 8 && d.color_type == PNG_COLOR_TYPE_RGB);
    CHECK(!strcmp(d.title, "five spheres") && !strcmp(d.cycle, "2.5"));
    long n_diff = 0;
    for (size_t i = 0; d.rows && i < (size_t)W * H; i++)
        n_diff += memcmp(d.rows + 3 * i, img + 4 * i, 3) != 0;
    CHECK(d.rows && n_diff == 0);
    free(d.rows);

    /* Without metadata no text chunk is written. */
    struct render_png_meta none = {NULL, NULL, NAN, NAN};
    CHECK(render_png_write(p_again, img, W, H, 4, 1, &none, &msg) == RENDER_OK);
    CHECK(read_png(p_again, &d) == 0);
    CHECK(!d.title[0] && !d.software[0] && !d.time[0] && !d.cycle[0]);
    free(d.rows);

    /* Render again from scratch in a fresh context: the same file, byte for byte. */
    render_context_free(ctx);
    ctx = NULL;
    CHECK(render_context_create(W, H, NULL, &ctx, &msg) == RENDER_OK);
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    CHECK(render_png_write(p_again, render_context_pixels(ctx, NULL, NULL), W, H, 4, -1, &meta,
                           &msg) == RENDER_OK);
    size_t n1 = 0, n2 = 0;
    unsigned char *b1 = slurp(p_rgba, &n1), *b2 = slurp(p_again, &n2);
    MEASURE("RGBA PNG size", n1, "bytes");
    CHECK(b1 && b2 && n1 == n2 && n1 > 100 && memcmp(b1, b2, n1) == 0);
    free(b1);
    free(b2);

    /* Errors carry the path and the reason; nothing is printed. */
    CHECK(render_png_write("/nonexistent-dir/x.png", img, W, H, 4, -1, &meta, &msg) ==
          RENDER_ERR_IO);
    CHECK(strstr(msg.message, "/nonexistent-dir/x.png") && strstr(msg.message, strerror(ENOENT)));
    CHECK(render_png_write(p_again, img, W, H, 2, -1, &meta, &msg) == RENDER_ERR_ARG);
    CHECK(render_png_write(p_again, img, 0, H, 4, -1, &meta, &msg) == RENDER_ERR_ARG);
    render_context_free(ctx);
    return test_exit();
}
