/* SPDX-License-Identifier: MIT
 * render/png.c: frames to PNG with libpng, 8-bit RGBA or RGB (the alpha byte stripped by
 * png_set_filler), with tEXt chunks Title, Software, "Simulation time" and Cycle. libpng reports
 * errors by longjmp; the jump lands in this file and becomes a status code with libpng's message.
 * Frames are mostly flat colour, so the "sub" filter with a low zlib level is several times faster
 * than libpng's adaptive filtering and files stay small. */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>

#include "render_internal.h"

struct png_err {
    char text[256];
};

static void on_png_error(png_structp png, png_const_charp m)
{
    struct png_err *pe = png_get_error_ptr(png);
    snprintf(pe->text, sizeof pe->text, "%s", m);
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp m)
{
    (void)png;
    (void)m; /* warnings are not errors; the library stays silent */
}

/* What one encode needs; everything is set up before setjmp and not changed after it. */
struct job {
    FILE *fp;
    png_bytep *rows;
    png_uint_32 width, height;
    int channels, level;
    png_text text[4];
    int n_text;
    struct png_err err;
};

/* The only function that calls libpng's writer; a libpng error longjmps back here. */
static int encode(struct job *j)
{
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &j->err, on_png_error,
                                              on_png_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(&png, NULL);
        snprintf(j->err.text, sizeof j->err.text, "out of memory");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return -1;
    }
    png_init_io(png, j->fp);
    png_set_IHDR(png, info, j->width, j->height, 8,
                 j->channels == 4 ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, j->level);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    if (j->n_text)
        png_set_text(png, info, j->text, j->n_text);
    png_write_info(png, info);
    if (j->channels == 3)
        png_set_filler(png, 0, PNG_FILLER_AFTER); /* the input is RGBA: drop the 4th byte */
    png_write_image(png, j->rows);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return 0;
}

static void add_text(struct job *j, const char *key, const char *value)
{
    png_text *t = &j->text[j->n_text++];
    t->compression = PNG_TEXT_COMPRESSION_NONE;
    t->key = (png_charp)key;
    t->text = (png_charp)value;
    t->text_length = strlen(value);
}

enum render_status render_png_write(const char *path, const uint8_t *rgba, size_t width,
                                    size_t height, int channels, int level,
                                    const struct render_png_meta *meta, struct dem_error *err)
{
    if (!path || !rgba || width == 0 || height == 0 || width > 0x7fffffff ||
        height > 0x7fffffff || (channels != 3 && channels != 4) || level < -1 || level > 9) {
        dem_error_set(err, RENDER_ERR_ARG,
                      "png: bad arguments (path %s, %zux%zu, %d channels, level %d)",
                      path ? path : "NULL", width, height, channels, level);
        return RENDER_ERR_ARG;
    }
    struct job j;
    memset(&j, 0, sizeof j);
    j.width = (png_uint_32)width;
    j.height = (png_uint_32)height;
    j.channels = channels;
    j.level = level < 0 ? 3 : level;
    char s_time[32], s_cycle[32];
    if (meta) {
        if (meta->title)
            add_text(&j, "Title", meta->title);
        if (meta->software)
            add_text(&j, "Software", meta->software);
        if (!isnan(meta->time)) {
            snprintf(s_time, sizeof s_time, "%.9g s", meta->time);
            add_text(&j, "Simulation time", s_time);
        }
        if (!isnan(meta->cycle)) {
            snprintf(s_cycle, sizeof s_cycle, "%.9g", meta->cycle);
            add_text(&j, "Cycle", s_cycle);
        }
    }
    j.rows = malloc(height * sizeof *j.rows);
    if (!j.rows) {
        dem_error_set(err, RENDER_ERR_NOMEM, "png: out of memory");
        return RENDER_ERR_NOMEM;
    }
    for (size_t y = 0; y < height; y++)
        j.rows[y] = (png_bytep)(rgba + y * width * 4);
    j.fp = fopen(path, "wb");
    if (!j.fp) {
        free(j.rows);
        dem_error_set(err, RENDER_ERR_IO, "png: cannot open '%s' for writing: %s", path,
                      strerror(errno));
        return RENDER_ERR_IO;
    }
    int bad = encode(&j);
    free(j.rows);
    int closed = fclose(j.fp);
    if (bad) {
        remove(path);
        dem_error_set(err, RENDER_ERR_PNG, "png: writing '%s': %s", path, j.err.text);
        return RENDER_ERR_PNG;
    }
    if (closed != 0) {
        dem_error_set(err, RENDER_ERR_IO, "png: closing '%s': %s", path, strerror(errno));
        return RENDER_ERR_IO;
    }
    return RENDER_OK;
}
