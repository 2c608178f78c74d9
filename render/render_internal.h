/* SPDX-License-Identifier: MIT
 * Private declarations shared by the files of render/: the FreeType text renderer that writes
 * captions and legends straight into the RGBA framebuffer, and the last-error helper. */
#ifndef REGOLITH_RENDER_INTERNAL_H
#define REGOLITH_RENDER_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "render.h"

/* printf-style message into buf (truncated, always terminated); a NULL buf is ignored. */

/* A FreeType library handle and one face. */
struct render_text;

/* Open the font at path (NULL: the Debian DejaVu Sans paths). */
enum render_status render_text_create(const char *path, struct render_text **out,
                                      struct dem_error *err);
void render_text_free(struct render_text *text);

/* Set the pixel height of the em square. */
enum render_status render_text_set_size(struct render_text *text, unsigned px);

/* Advance width [px] of a UTF-8-free (ASCII/Latin-1) string at the current size. */
int render_text_width(struct render_text *text, const char *s);

/* Ascender and descender [px] (descender negative) at the current size. */
void render_text_metrics(const struct render_text *text, int *ascender, int *descender);

/* Blend string s into a top-down RGBA buffer, pen starting at (x, baseline y), colour rgb.
 * Glyphs are clipped at the buffer's edges. */
void render_text_draw(struct render_text *text, uint8_t *rgba, size_t width, size_t height, int x,
                      int y, const char *s, const uint8_t rgb[3]);

#endif

/* ---------------------------------------------------------------- overlay (caption, legend) */

/* Where things go in the image: the caption strip on top, the legend strip on the right, the
 * plot area (the OpenGL viewport) in the rest. Sizes in pixels. */
struct render_layout {
    int font_px;            /* em height of the caption font */
    int caption_h;          /* caption strip height, 0 = none */
    int legend_w;           /* legend strip width, 0 = none */
    int plot_w, plot_h;     /* plot area, bottom-left of the image */
    double speed_max;       /* [cm/s] top of the colour bar (speed mode) */
    int has_intruder;       /* list the intruder in the legend */
};

/* Choose the layout for an image of width x height; needs the text face for label widths. */
void render_overlay_layout(struct render_text *text, size_t width, size_t height,
                           const struct render_options *opt, struct render_layout *lay);

/* Draw the caption and legend into the top-down RGBA buffer. */
void render_overlay_draw(struct render_text *text, uint8_t *rgba, size_t width, size_t height,
                         const struct render_frame *frame, const struct render_options *opt,
                         const struct render_layout *lay);

/* Fill a rectangle [x0, x1) x [y0, y1) (top-down pixel rows) with an opaque colour, clipped. */
void render_fill_rect(uint8_t *rgba, size_t width, size_t height, int x0, int y0, int x1, int y1,
                      const uint8_t rgb[3]);

/* ---------------------------------------------------------------- impostor spheres (impostor.c) */

struct render_impostor {
    unsigned prog;              /* GL program, owned by the OSMesa context */
    int loc_persp, loc_grow;    /* uniform locations */
    float *buf;                 /* [cap][4][9] quad vertices */
    size_t cap;
};

/* Compile and link the impostor shaders in the current context. RENDER_ERR_GL with the log. */
enum render_status render_impostor_init(struct render_impostor *im, struct dem_error *err);
void render_impostor_release(struct render_impostor *im);

/* Draw n spheres given as [n][7] floats (centre x, y, z [cm], radius [cm], sRGB colour) with the
 * current projection and modelview; perspective selects the ray model. */
enum render_status render_impostor_draw(struct render_impostor *im, size_t n, const float *sph,
                                        int perspective);
