/* SPDX-License-Identifier: MIT
 * render/overlay.c: the parts of a frame drawn on the CPU after OpenGL has finished: the caption
 * strip (scene name, simulated time, shaking cycle) and the legend strip (colour swatches for the
 * kind and layer modes, a viridis colour bar with its end values for the speed mode). Text comes
 * from FreeType (text.c); swatches and the bar are plain rectangles. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "render_internal.h"

static const uint8_t ink[3] = {25, 25, 30};

static void to_u8(const double c[3], uint8_t out[3])
{
    for (int i = 0; i < 3; i++) {
        double v = c[i] < 0 ? 0 : c[i] > 1 ? 1 : c[i];
        out[i] = (uint8_t)lround(v * 255.0);
    }
}

struct entry {
    const char *label;
    double rgb[3];
};

/* The legend's entries for the kind and layer modes; returns how many. */
static int legend_entries(const struct render_options *opt, int has_intruder, struct entry e[4])
{
    int n = 0;
    const struct entry small = {"small", RENDER_RGB_SMALL}, top = {"top layer", RENDER_RGB_TOP},
                       bottom = {"bottom layer", RENDER_RGB_BOTTOM},
                       other = {"other layers", RENDER_RGB_NEUTRAL},
                       intruder = {"intruder", RENDER_RGB_INTRUDER};
    if (opt->color == RENDER_COLOR_KIND) {
        e[n++] = small;
    } else if (opt->color == RENDER_COLOR_LAYER) {
        e[n++] = top;
        e[n++] = other;
        e[n++] = bottom;
    } else {
        return 0;
    }
    if (has_intruder)
        e[n++] = intruder;
    return n;
}

static const char *speed_title = "speed [cm/s]";

/* The line under the colour bar that says what its top value is; "" if nothing to say. */
static void speed_note(const struct render_options *opt, char *out, size_t cap)
{
    if (opt->speed_max_label)
        snprintf(out, cap, "top = %s", opt->speed_max_label);
    else if (!(opt->speed_max > 0))
        snprintf(out, cap, "top = fastest");
    else
        out[0] = 0;
}

enum { SPEED_TICKS = 5 }; /* ticks at 0, 1/4, 1/2, 3/4 and 1 of the top value */

void render_overlay_layout(struct render_text *text, size_t width, size_t height,
                           const struct render_options *opt, struct render_layout *lay)
{
    size_t m = width < height ? width : height;
    int fs = (int)(m / 42);
    fs = fs < 9 ? 9 : fs > 64 ? 64 : fs;
    lay->font_px = fs;
    render_text_set_size(text, (unsigned)fs);
    lay->caption_h = opt->caption ? (int)lround(1.8 * fs) : 0;
    lay->legend_w = 0;
    if (opt->legend) {
        int pad = fs / 2 + 1, wmax = 0;
        if (opt->color == RENDER_COLOR_SPEED) {
            char top[32];
            snprintf(top, sizeof top, "%.3g", lay->speed_max);
            int wt = render_text_width(text, top), w0 = render_text_width(text, "0");
            wmax = fs + pad + (wt > w0 ? wt : w0);
            int wtitle = render_text_width(text, speed_title);
            if (wtitle > wmax)
                wmax = wtitle;
            char note[96];
            speed_note(opt, note, sizeof note);
            int wnote = render_text_width(text, note);
            if (wnote > wmax)
                wmax = wnote;
        } else {
            struct entry e[4];
            int n = legend_entries(opt, lay->has_intruder, e);
            for (int i = 0; i < n; i++) {
                int w = fs + pad + render_text_width(text, e[i].label);
                if (w > wmax)
                    wmax = w;
            }
        }
        lay->legend_w = wmax + 3 * pad;
    }
    /* A small image keeps its plot: drop what does not fit. */
    if (lay->legend_w > (int)width / 2)
        lay->legend_w = 0;
    if (lay->caption_h > (int)height / 4)
        lay->caption_h = 0;
    lay->plot_w = (int)width - lay->legend_w;
    lay->plot_h = (int)height - lay->caption_h;
}

void render_fill_rect(uint8_t *rgba, size_t width, size_t height, int x0, int y0, int x1, int y1,
                      const uint8_t rgb[3])
{
    x0 = x0 < 0 ? 0 : x0;
    y0 = y0 < 0 ? 0 : y0;
    x1 = x1 > (int)width ? (int)width : x1;
    y1 = y1 > (int)height ? (int)height : y1;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            uint8_t *d = rgba + ((size_t)y * width + (size_t)x) * 4;
            d[0] = rgb[0];
            d[1] = rgb[1];
            d[2] = rgb[2];
            d[3] = 255;
        }
}

static void caption(struct render_text *text, uint8_t *rgba, size_t width, size_t height,
                    const struct render_frame *frame, const struct render_layout *lay)
{
    char s[320];
    int asc, desc;
    snprintf(s, sizeof s, "%s%st = %.4f s    cycle %.2f", frame->name ? frame->name : "",
             frame->name && frame->name[0] ? "    " : "", frame->time, frame->cycle);
    render_text_metrics(text, &asc, &desc);
    int baseline = (lay->caption_h + asc + desc) / 2;
    render_text_draw(text, rgba, width, height, lay->font_px / 2 + 1, baseline, s, ink);
}

static void legend(struct render_text *text, uint8_t *rgba, size_t width, size_t height,
                   const struct render_options *opt, const struct render_layout *lay)
{
    int fs = lay->font_px, pad = fs / 2 + 1, asc, desc;
    render_text_metrics(text, &asc, &desc);
    int x0 = lay->plot_w + pad, y = lay->caption_h + pad;
    uint8_t c[3];
    if (opt->color == RENDER_COLOR_SPEED) {
        render_text_draw(text, rgba, width, height, x0, y + asc, speed_title, ink);
        y += asc - desc + pad;
        int bar_h = lay->plot_h * 2 / 5, bar_top = y + asc / 2;
        for (int i = 0; i < bar_h; i++) {
            double rgb[3];
            render_colormap_viridis(1.0 - (double)i / (bar_h > 1 ? bar_h - 1 : 1), rgb);
            to_u8(rgb, c);
            render_fill_rect(rgba, width, height, x0, bar_top + i, x0 + fs, bar_top + i + 1, c);
        }
        /* Ticks right of the bar; every tick labelled when there is room, else the two ends. */
        int mid = (asc + desc) / 2, tick = fs / 3 + 1, line = asc - desc;
        int all = bar_h >= (SPEED_TICKS - 1) * (line + 2) * 2;
        for (int k = 0; k < SPEED_TICKS; k++) {
            double s = (double)k / (SPEED_TICKS - 1);
            int ty = bar_top + (int)lround((1.0 - s) * (bar_h - 1));
            render_fill_rect(rgba, width, height, x0 + fs, ty, x0 + fs + tick, ty + 1, ink);
            if (!all && k != 0 && k != SPEED_TICKS - 1)
                continue;
            char label[32];
            snprintf(label, sizeof label, "%.3g", s * lay->speed_max);
            render_text_draw(text, rgba, width, height, x0 + fs + pad, ty + mid, label, ink);
        }
        char note[96];
        speed_note(opt, note, sizeof note);
        if (note[0])
            render_text_draw(text, rgba, width, height, x0, bar_top + bar_h + pad + asc, note,
                             ink);
        return;
    }
    struct entry e[4];
    int n = legend_entries(opt, lay->has_intruder, e);
    for (int i = 0; i < n; i++) {
        to_u8(e[i].rgb, c);
        render_fill_rect(rgba, width, height, x0, y, x0 + fs, y + fs, ink);
        render_fill_rect(rgba, width, height, x0 + 1, y + 1, x0 + fs - 1, y + fs - 1, c);
        render_text_draw(text, rgba, width, height, x0 + fs + pad, y + (fs + asc + desc) / 2,
                         e[i].label, ink);
        y += fs + pad;
    }
}

void render_overlay_draw(struct render_text *text, uint8_t *rgba, size_t width, size_t height,
                         const struct render_frame *frame, const struct render_options *opt,
                         const struct render_layout *lay)
{
    render_text_set_size(text, (unsigned)lay->font_px);
    if (lay->caption_h)
        caption(text, rgba, width, height, frame, lay);
    if (lay->legend_w)
        legend(text, rgba, width, height, opt, lay);
}
