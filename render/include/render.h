/* SPDX-License-Identifier: MIT
 * render: offscreen frames of a shaken granular bed, drawn with OSMesa (no display, no X server)
 * and written as PNG with libpng. The library knows nothing of the DEM engine: a caller hands it
 * one snapshot as borrowed arrays (struct render_frame) and gets back an RGBA image.
 *
 * Views: a cross-section (every sphere that intersects a slab through the container's axis, clipped
 * to the slab, seen orthographically along the slab's normal, as in the schematic of Matsumura et al. 2014,
 * "M14"), or a perspective view of the bed cut open along the same plane. Colour modes: by kind
 * (the intruder in M14's cyan), by initial layer (top red, bottom blue, as in M14's mixing
 * figure), by speed (viridis colour map and a colour bar). The caption (scene name, time, cycle)
 * and legends are drawn with FreeType.
 *
 * Frame of reference: lab frame, CGS units, z up, the container's axis vertical through
 * (axis_x, axis_y). The section plane contains the axis and is normal to y; the camera looks
 * along +y, so image right is +x and image up is +z. */
#ifndef REGOLITH_RENDER_H
#define REGOLITH_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "dem_error.h"

/* ---------------------------------------------------------------- status codes */

#define RENDER_STATUS_LIST(X)                                                           \
    X(RENDER_OK, "ok")                                                                  \
    X(RENDER_ERR_ARG, "invalid argument")                                               \
    X(RENDER_ERR_NOMEM, "out of memory")                                                \
    X(RENDER_ERR_GL, "OSMesa/OpenGL error")                                             \
    X(RENDER_ERR_FONT, "font error")                                                    \
    X(RENDER_ERR_IO, "file error")                                                      \
    X(RENDER_ERR_PNG, "PNG encoding error")

enum render_status {
#define X(code, text) code,
    RENDER_STATUS_LIST(X)
#undef X
};

/* A static string naming the status ("out of memory"); "unknown status" if out of range. */
const char *render_status_str(enum render_status status);

/* ---------------------------------------------------------------- input: one snapshot */

enum render_container_kind {
    RENDER_CONTAINER_NONE,     /* nothing drawn */
    RENDER_CONTAINER_CYLINDER, /* vertical cylinder of `radius` with a flat floor */
    RENDER_CONTAINER_BOX,      /* rectangular box size_x by size_y with a flat floor */
    RENDER_CONTAINER_BOWL,     /* spherical bowl of `bowl_radius`, lowest point at floor_z */
    RENDER_CONTAINER_FLOOR,    /* a flat floor only */
};

/* The container as it stands at the snapshot: its rest geometry plus its vertical offset. */
struct render_container {
    enum render_container_kind kind; /* default RENDER_CONTAINER_NONE */
    double radius;                   /* [cm] cylinder radius */
    double size_x, size_y;           /* [cm] box inner sizes */
    double bowl_radius;              /* [cm] bowl radius of curvature */
    double bowl_cap;                 /* [cm] bowl rim height above the sphere's centre (0 = hemisphere);
                                      * above the rim the wall is a cylinder of the rim's radius */
    double floor_z;                  /* [cm] floor height at rest */
    double height;                   /* [cm] wall height above the floor; 0 = up to the view's top */
    double offset_z;                 /* [cm] the shaken container's offset at this snapshot */
    double axis_x, axis_y;           /* [cm] the vertical axis the section plane contains */
};

/* One snapshot, all arrays borrowed: they must stay valid during render_context_draw() only. */
struct render_frame {
    size_t n;                        /* number of spheres */
    const double *x;                 /* [cm] centres, [n][3], lab frame */
    const double *r;                 /* [cm] radii, [n] */
    const int32_t *species;          /* [n] 0 = small, 1 = intruder; NULL = all small */
    const int32_t *layer;            /* [n] initial layer 0 = bottom ... top, -1 intruder; may be NULL */
    int32_t n_layers;                /* number of initial layers; 0 = 1 + max(layer) */
    const double *speed;             /* [cm/s] [n] speeds; required for RENDER_COLOR_SPEED */
    struct render_container container;
    double time;                     /* [s] simulated time, shown in the caption */
    double cycle;                    /* shaking cycles elapsed, shown in the caption */
    const char *name;                /* scene name for the caption; NULL = none */
};

/* ---------------------------------------------------------------- options */

enum render_view {
    RENDER_VIEW_SECTION,     /* orthographic, slab spheres only (default) */
    RENDER_VIEW_PERSPECTIVE, /* perspective, every sphere behind the section plane's front face */
};

enum render_color {
    RENDER_COLOR_KIND,  /* small spheres sand, intruder cyan (default) */
    RENDER_COLOR_LAYER, /* top initial layer red, bottom blue, others neutral, intruder cyan */
    RENDER_COLOR_SPEED, /* viridis map of speed from 0 to speed_max, with a colour bar */
};

struct render_options {
    enum render_view view;   /* default RENDER_VIEW_SECTION */
    enum render_color color; /* default RENDER_COLOR_KIND */
    double slab;             /* [cm] slab thickness; 0 = one small diameter (default 0) */
    double speed_max;        /* [cm/s] top of the speed map; 0 = fastest drawn sphere (default 0) */
    const char *speed_max_label; /* what speed_max is, printed under the colour bar as
                              * "top = LABEL" (e.g. "A*omega"); NULL = "top = fastest" when
                              * speed_max is 0, else nothing (default NULL) */
    double x_lo, x_hi;       /* [cm] horizontal extent of the section window; both 0 = auto */
    double z_lo, z_hi;       /* [cm] vertical extent of the window; both 0 = auto (default).
                              * With both extents set, the perspective camera frames this box
                              * (as deep as it is wide) instead of following the spheres. */
    int caption;             /* draw the caption with name, time and cycle (default 1) */
    int legend;              /* draw the legend or colour bar (default 1) */
    uint8_t background[3];   /* sRGB background (default white 255, 255, 255) */
};

/* Fill *opt with the defaults above. */
void render_options_init(struct render_options *opt);

/* ---------------------------------------------------------------- colours and shading
 * Exposed so that tests and legends agree with the pictures. Colours are sRGB in [0, 1]. */

#define RENDER_RGB_SMALL {0.86, 0.78, 0.60}     /* sand */
#define RENDER_RGB_INTRUDER {0.00, 0.85, 0.90}  /* M14's cyan */
#define RENDER_RGB_TOP {0.85, 0.10, 0.10}       /* initial top layer, red */
#define RENDER_RGB_BOTTOM {0.10, 0.25, 0.85}    /* initial bottom layer, blue */
#define RENDER_RGB_NEUTRAL {0.80, 0.80, 0.80}   /* other layers */
#define RENDER_RGB_WALL {0.25, 0.25, 0.28}      /* container */

/* Sphere lighting, per pixel (impostor shader): one directional light toward RENDER_LIGHT_DIR
 * (eye space, the viewer at +z), colour = base * (AMBIENT + DIFFUSE * max(0, n.l))
 * + SPECULAR * max(0, n.h)^SHININESS with h = normalize(l + (0, 0, 1)), clamped to 1. The
 * perspective view's container uses the same light through OpenGL's fixed-function lighting. */
#define RENDER_LIGHT_DIR {-0.35, 0.45, 0.82}
#define RENDER_LIGHT_AMBIENT 0.30
#define RENDER_LIGHT_DIFFUSE 0.75
#define RENDER_LIGHT_SPECULAR 0.25
#define RENDER_LIGHT_SHININESS 24.0

/* The viridis colour map (van der Walt & Smith, CC0) at s in [0, 1] (clamped), sRGB in [0, 1]. */
void render_colormap_viridis(double s, double rgb[3]);

/* ---------------------------------------------------------------- the renderer */

/* An OSMesa context with its own RGBA framebuffer and depth buffer, plus a FreeType face. */
struct render_context;

/* Create a context of width x height pixels (1 ... OSMesa's maximum, 16384 with llvmpipe).
 * font_path: a TrueType/OpenType file for captions; NULL tries the DejaVu Sans paths of Debian.
 * On success *out owns the context; on failure *out = NULL and err (dem_error.h; may be NULL)
 * holds the reason. Returns RENDER_ERR_ARG, RENDER_ERR_NOMEM, RENDER_ERR_GL or RENDER_ERR_FONT. */
enum render_status render_context_create(size_t width, size_t height, const char *font_path,
                                         struct render_context **out, struct dem_error *err);

/* Release a context and everything it owns; NULL is a no-op. */
void render_context_free(struct render_context *ctx);

/* The last error's detail ("frame: x is NULL with n = 10"); "" if none. Valid until next call. */
const char *render_context_error(const struct render_context *ctx);

/* Draw one frame into the context's framebuffer: clear, spheres, container, caption, legend.
 * Returns RENDER_OK, RENDER_ERR_ARG (bad frame or options, detail in render_context_error) or
 * RENDER_ERR_GL. The same inputs give the same bytes. */
enum render_status render_context_draw(struct render_context *ctx, const struct render_frame *frame,
                                       const struct render_options *opt);

/* The framebuffer: width*height*4 bytes, RGBA, rows top to bottom. Borrowed; the next draw
 * overwrites it, render_context_free() releases it. */
const uint8_t *render_context_pixels(const struct render_context *ctx, size_t *width,
                                     size_t *height);

/* Spheres the last draw showed: those that intersect the slab (section) or lie behind its front
 * face (perspective) and, in the section view, reach into the window. */
size_t render_context_n_drawn(const struct render_context *ctx);

/* Project a lab-frame point [cm] with the last draw's camera to pixel coordinates (px right,
 * py down from the top-left corner, pixel centres at .5); returns 0 if behind the camera. */
int render_context_project(const struct render_context *ctx, const double p[3], double *px,
                           double *py);

/* ---------------------------------------------------------------- PNG output */

/* Text stored in the PNG as tEXt chunks: Title, Software, Simulation time, Cycle. */
struct render_png_meta {
    const char *title;   /* scene name; NULL = not written */
    const char *software; /* program and version, e.g. "regolith 0.1.0"; NULL = not written */
    double time;         /* [s] written as "Simulation time" unless NaN */
    double cycle;        /* written as "Cycle" unless NaN */
};

/* Write an 8-bit RGBA (channels = 4) or RGB (channels = 3, alpha dropped) PNG of a top-down RGBA
 * buffer. level: zlib level 0-9 (-1 = 3, fast and compact for frames with flat backgrounds).
 * Returns RENDER_OK, RENDER_ERR_ARG, RENDER_ERR_IO (with errno text) or RENDER_ERR_PNG (with
 * libpng's message), the detail in err (may be NULL). */
enum render_status render_png_write(const char *path, const uint8_t *rgba, size_t width,
                                    size_t height, int channels, int level,
                                    const struct render_png_meta *meta, struct dem_error *err);

#endif
