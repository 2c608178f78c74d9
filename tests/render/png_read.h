/* SPDX-License-Identifier: MIT
 * Reading a PNG back with libpng for the render tests: size, bit depth, colour type, the text
 * chunks regolith writes and the raw rows. */
#ifndef REGOLITH_TEST_RENDER_PNG_READ_H
#define REGOLITH_TEST_RENDER_PNG_READ_H

#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>

struct decoded {
    png_uint_32 w, h;
    int depth, color_type;
    char title[64], software[64], time[64], cycle[64];
    unsigned char *rows; /* h rows of w * channels bytes */
};

static int read_png(const char *path, struct decoded *d)
{
    memset(d, 0, sizeof *d);
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return -1;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        fclose(fp);
        return -1;
    }
    png_init_io(png, fp);
    png_read_png(png, info, PNG_TRANSFORM_IDENTITY, NULL);
    d->w = png_get_image_width(png, info);
    d->h = png_get_image_height(png, info);
    d->depth = png_get_bit_depth(png, info);
    d->color_type = png_get_color_type(png, info);
    png_textp text;
    int n_text = 0;
    png_get_text(png, info, &text, &n_text);
    for (int i = 0; i < n_text; i++) {
        char *dst = !strcmp(text[i].key, "Title")             ? d->title
                    : !strcmp(text[i].key, "Software")        ? d->software
                    : !strcmp(text[i].key, "Simulation time") ? d->time
                    : !strcmp(text[i].key, "Cycle")           ? d->cycle
                                                              : NULL;
        if (dst)
            snprintf(dst, 64, "%s", text[i].text);
    }
    png_bytepp rows = png_get_rows(png, info);
    size_t stride = png_get_rowbytes(png, info);
    d->rows = malloc(stride * d->h);
    for (png_uint_32 y = 0; y < d->h; y++)
        memcpy(d->rows + y * stride, rows[y], stride);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(fp);
    return 0;
}

#endif
