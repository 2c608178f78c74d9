/* SPDX-License-Identifier: MIT
 * render/text.c: captions and legend labels rasterised by FreeType (anti-aliased 8-bit coverage
 * from FT_Load_Char with FT_LOAD_RENDER) and blended over the RGBA framebuffer:
 * out = cov * colour + (1 - cov) * out, per channel, coverage in [0, 255]. Pen positions follow the
 * glyph advances in whole pixels (26.6 fixed point rounded), so the same string always lands on the
 * same pixels. */
#include <stdlib.h>
#include <string.h>

#include <ft2build.h>
#include FT_FREETYPE_H

#include "render_internal.h"

struct render_text {
    FT_Library lib;
    FT_Face face;
};

static const char *const default_fonts[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/local/share/fonts/DejaVuSans.ttf",
};

enum render_status render_text_create(const char *path, struct render_text **out,
                                      struct dem_error *err)
{
    *out = NULL;
    struct render_text *t = calloc(1, sizeof *t);
    if (!t) {
        dem_error_set(err, RENDER_ERR_NOMEM, "font: out of memory");
        return RENDER_ERR_NOMEM;
    }
    FT_Error e = FT_Init_FreeType(&t->lib);
    if (e) {
        dem_error_set(err, RENDER_ERR_FONT, "font: FreeType initialisation failed (error %d)", e);
        goto fail;
    }
    if (path) {
        e = FT_New_Face(t->lib, path, 0, &t->face);
        if (e) {
            dem_error_set(err, RENDER_ERR_FONT, "font: cannot open '%s' (FreeType error %d)", path,
                          e);
            goto fail;
        }
    } else {
        for (size_t i = 0; i < sizeof default_fonts / sizeof default_fonts[0] && !t->face; i++)
            if (FT_New_Face(t->lib, default_fonts[i], 0, &t->face))
                t->face = NULL;
        if (!t->face) {
            dem_error_set(err, RENDER_ERR_FONT,
                          "font: DejaVu Sans not found (install fonts-dejavu-core, looked in %s "
                          "and 3 other places) and no font path given",
                          default_fonts[0]);
            goto fail;
        }
    }
    *out = t;
    return RENDER_OK;
fail:
    render_text_free(t);
    return RENDER_ERR_FONT;
}

void render_text_free(struct render_text *t)
{
    if (!t)
        return;
    if (t->face)
        FT_Done_Face(t->face);
    if (t->lib)
        FT_Done_FreeType(t->lib);
    free(t);
}

enum render_status render_text_set_size(struct render_text *t, unsigned px)
{
    return FT_Set_Pixel_Sizes(t->face, 0, px) ? RENDER_ERR_FONT : RENDER_OK;
}

void render_text_metrics(const struct render_text *t, int *ascender, int *descender)
{
    *ascender = (int)((t->face->size->metrics.ascender + 32) >> 6);
    *descender = (int)((t->face->size->metrics.descender - 32) >> 6);
}

int render_text_width(struct render_text *t, const char *s)
{
    long pen = 0;
    for (const unsigned char *p = (const unsigned char *)s; *p; p++)
        if (!FT_Load_Char(t->face, *p, FT_LOAD_DEFAULT))
            pen += (t->face->glyph->advance.x + 32) >> 6;
    return (int)pen;
}

void render_text_draw(struct render_text *t, uint8_t *rgba, size_t width, size_t height, int x,
                      int y, const char *s, const uint8_t rgb[3])
{
    long pen = x;
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (FT_Load_Char(t->face, *p, FT_LOAD_RENDER))
            continue;
        const FT_GlyphSlot g = t->face->glyph;
        const FT_Bitmap *b = &g->bitmap;
        long x0 = pen + g->bitmap_left, y0 = (long)y - g->bitmap_top;
        for (unsigned row = 0; row < b->rows; row++) {
            long py = y0 + (long)row;
            if (py < 0 || py >= (long)height)
                continue;
            const unsigned char *src = b->buffer + (long)row * b->pitch;
            for (unsigned col = 0; col < b->width; col++) {
                long px = x0 + (long)col;
                if (px < 0 || px >= (long)width)
                    continue;
                unsigned cov = src[col];
                if (!cov)
                    continue;
                uint8_t *d = rgba + ((size_t)py * width + (size_t)px) * 4;
                for (int c = 0; c < 3; c++)
                    d[c] = (uint8_t)((cov * rgb[c] + (255u - cov) * d[c] + 127u) / 255u);
                d[3] = 255;
            }
        }
        pen += (g->advance.x + 32) >> 6;
    }
}
