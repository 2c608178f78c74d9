/* SPDX-License-Identifier: MIT
 * render/context.c: the OSMesa context and how one frame is drawn into it.
 *
 * A context owns an OSMesa (llvmpipe) compatibility-profile context rendering into our own RGBA
 * buffer (rows top to bottom, OSMESA_Y_UP = 0), a 24-bit depth buffer, the impostor shader and a
 * FreeType face. A frame is drawn in four passes:
 *   1. cull: keep the spheres that intersect the slab |y - axis_y| <= slab/2 (section; a sphere
 *      whose centre lies outside the slab is drawn as the largest circle of it inside the slab,
 *      radius sqrt(r^2 - (|dy| - slab/2)^2), which is its silhouette clipped to the slab seen
 *      along y) or whose centres lie behind the slab's front face y - axis_y >= -slab/2
 *      (perspective, the bed cut open);
 *   2. camera: section = orthographic along +y over a window fitted to the plot area with square
 *      pixels; perspective = 30 degree field of view from 30 degrees azimuth, 20 elevation;
 *   3. OpenGL: the spheres as ray-cast impostors (impostor.c) lit per pixel by one directional
 *      light (constants in render.h), then the container at its shaken position;
 *   4. CPU: caption and legend (overlay.c).
 * Camera matrices are built here in double precision and loaded with glLoadMatrixd, so that
 * render_context_project() maps points exactly as the picture does. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <GL/gl.h>
#include <GL/osmesa.h>

#include "render_internal.h"

#define MAX_SIDE 16384 /* llvmpipe's largest framebuffer */

struct render_context {
    OSMesaContext gl;
    uint8_t *pixels;                 /* width*height*4, top-down RGBA */
    size_t width, height;
    struct render_text *text;
    struct render_impostor imp;
    float *sph;                      /* [cap_drawn][7] drawn spheres for impostor.c */
    size_t *drawn;                   /* indices of the spheres that survive culling */
    double *rdrawn;                  /* [cap_drawn] their drawn radii [cm] (clipped to the slab) */
    size_t cap_drawn, n_drawn;
    size_t n_visible;                /* drawn spheres that reach into the window */
    double pv[16];                   /* projection * view, column-major */
    int vp_w, vp_h;                  /* viewport (bottom-left at 0, 0) */
    int have_camera;
    struct dem_error err[1]; /* the last error (render_context_error) */
};

enum render_status render_context_create(size_t width, size_t height, const char *font_path,
                                         struct render_context **out, struct dem_error *err)
{
    enum render_status st = RENDER_ERR_NOMEM;
    *out = NULL;
    if (width < 1 || height < 1 || width > MAX_SIDE || height > MAX_SIDE) {
        dem_error_set(err, RENDER_ERR_ARG, "context: size %zux%zu outside 1x1 ... %dx%d", width,
                      height, MAX_SIDE, MAX_SIDE);
        return RENDER_ERR_ARG;
    }
    struct render_context *c = calloc(1, sizeof *c);
    if (!c) {
        dem_error_set(err, RENDER_ERR_NOMEM, "context: out of memory");
        return RENDER_ERR_NOMEM;
    }
    c->width = width;
    c->height = height;
    c->pixels = malloc(width * height * 4);
    if (!c->pixels) {
        dem_error_set(err, RENDER_ERR_GL, "context: out of memory for a %zux%zu framebuffer", width,
                      height);
        goto fail;
    }
    st = render_text_create(font_path, &c->text, err);
    if (st != RENDER_OK)
        goto fail;
    st = RENDER_ERR_GL;
    const int attr[] = {OSMESA_FORMAT,       OSMESA_RGBA,           OSMESA_DEPTH_BITS, 24,
                        OSMESA_STENCIL_BITS, 0,                     OSMESA_ACCUM_BITS, 0,
                        OSMESA_PROFILE,      OSMESA_COMPAT_PROFILE, 0};
    c->gl = OSMesaCreateContextAttribs(attr, NULL);
    if (!c->gl) {
        dem_error_set(err, RENDER_ERR_GL,
                      "context: OSMesaCreateContextAttribs failed (RGBA, 24-bit "
                      "depth, compatibility profile)");
        goto fail;
    }
    if (!OSMesaMakeCurrent(c->gl, c->pixels, GL_UNSIGNED_BYTE, (GLsizei)width, (GLsizei)height)) {
        dem_error_set(err, RENDER_ERR_GL, "context: OSMesaMakeCurrent failed for %zux%zu", width,
                      height);
        goto fail;
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    st = render_impostor_init(&c->imp, err);
    if (st != RENDER_OK)
        goto fail;
    *out = c;
    return RENDER_OK;
fail:
    render_context_free(c);
    return st;
}

void render_context_free(struct render_context *c)
{
    if (!c)
        return;
    if (c->gl)
        OSMesaDestroyContext(c->gl);
    render_text_free(c->text);
    render_impostor_release(&c->imp);
    free(c->sph);
    free(c->drawn);
    free(c->rdrawn);
    free(c->pixels);
    free(c);
}

const char *render_context_error(const struct render_context *c)
{
    return c ? dem_error_message(c->err) : "";
}

const uint8_t *render_context_pixels(const struct render_context *c, size_t *width, size_t *height)
{
    if (width)
        *width = c->width;
    if (height)
        *height = c->height;
    return c->pixels;
}

size_t render_context_n_drawn(const struct render_context *c) { return c->n_visible; }

int render_context_project(const struct render_context *c, const double p[3], double *px,
                           double *py)
{
    if (!c->have_camera)
        return 0;
    const double *m = c->pv;
    double clip[4];
    for (int i = 0; i < 4; i++)
        clip[i] = m[i] * p[0] + m[4 + i] * p[1] + m[8 + i] * p[2] + m[12 + i];
    if (!(clip[3] > 0))
        return 0;
    double nx = clip[0] / clip[3], ny = clip[1] / clip[3];
    *px = (nx + 1.0) * 0.5 * c->vp_w;
    *py = (double)c->height - (ny + 1.0) * 0.5 * c->vp_h;
    return 1;
}

void render_options_init(struct render_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->view = RENDER_VIEW_SECTION;
    opt->color = RENDER_COLOR_KIND;
    opt->caption = 1;
    opt->legend = 1;
    opt->background[0] = opt->background[1] = opt->background[2] = 255;
}

/* ---------------------------------------------------------------- checks and culling */

static int fail_arg(struct render_context *c, const char *what)
{
    dem_error_set(c->err, RENDER_ERR_ARG, "%s", what);
    return RENDER_ERR_ARG;
}

static enum render_status check_input(struct render_context *c, const struct render_frame *f,
                                      const struct render_options *o)
{
    if (!f || !o)
        return fail_arg(c, "draw: frame or options is NULL");
    if (f->n && (!f->x || !f->r))
        return fail_arg(c, "frame: centres x or radii r is NULL with n > 0");
    if (o->color == RENDER_COLOR_SPEED && f->n && !f->speed)
        return fail_arg(c, "frame: colour by speed needs the speed array");
    if (o->view != RENDER_VIEW_SECTION && o->view != RENDER_VIEW_PERSPECTIVE)
        return fail_arg(c, "options: unknown view");
    if (o->color != RENDER_COLOR_KIND && o->color != RENDER_COLOR_LAYER &&
        o->color != RENDER_COLOR_SPEED)
        return fail_arg(c, "options: unknown colour mode");
    if (!(o->slab >= 0) || !isfinite(o->slab) || !(o->speed_max >= 0) || !isfinite(o->speed_max))
        return fail_arg(c, "options: slab and speed_max must be finite and >= 0");
    if (!isfinite(o->x_lo) || !isfinite(o->x_hi) || !isfinite(o->z_lo) || !isfinite(o->z_hi) ||
        o->x_hi < o->x_lo || o->z_hi < o->z_lo)
        return fail_arg(c, "options: window needs finite x_lo <= x_hi and z_lo <= z_hi");
    for (size_t i = 0; i < f->n; i++)
        if (!isfinite(f->x[3 * i]) || !isfinite(f->x[3 * i + 1]) || !isfinite(f->x[3 * i + 2]) ||
            !(f->r[i] > 0) || !isfinite(f->r[i])) {
            return dem_error_set(c->err, RENDER_ERR_ARG,
                                 "frame: sphere %zu has a non-finite centre or a radius that is "
                                 "not > 0",
                                 i);
        }
    if (c->cap_drawn < f->n) {
        size_t *p = realloc(c->drawn, f->n * sizeof *p);
        if (p)
            c->drawn = p;
        float *q = p ? realloc(c->sph, f->n * 7 * sizeof *q) : NULL;
        if (q)
            c->sph = q;
        double *rd = q ? realloc(c->rdrawn, f->n * sizeof *rd) : NULL;
        if (rd)
            c->rdrawn = rd;
        if (!p || !q || !rd) {
            dem_error_set(c->err, RENDER_ERR_NOMEM, "draw: out of memory for %zu spheres", f->n);
            return RENDER_ERR_NOMEM;
        }
        c->cap_drawn = f->n;
    }
    return RENDER_OK;
}

static int is_intruder(const struct render_frame *f, size_t i)
{
    return (f->species && f->species[i] == 1) || (f->layer && f->layer[i] == -1);
}

/* Slab thickness: the option, or one diameter of the smallest small sphere. */
static double slab_of(const struct render_frame *f, const struct render_options *o)
{
    if (o->slab > 0)
        return o->slab;
    double rmin = DBL_MAX, rall = DBL_MAX;
    for (size_t i = 0; i < f->n; i++) {
        if (f->r[i] < rall)
            rall = f->r[i];
        if (!is_intruder(f, i) && f->r[i] < rmin)
            rmin = f->r[i];
    }
    if (rmin == DBL_MAX)
        rmin = rall;
    return rmin == DBL_MAX ? 1.0 : 2.0 * rmin;
}

static void cull(struct render_context *c, const struct render_frame *f, int view, double slab)
{
    double ay = f->container.axis_y, h = 0.5 * slab;
    size_t n = 0;
    for (size_t i = 0; i < f->n; i++) {
        double dy = f->x[3 * i + 1] - ay, r = f->r[i], out = fabs(dy) - h; /* [cm] */
        if (view == RENDER_VIEW_SECTION) {
            if (out >= r)
                continue; /* misses the slab (or only touches it) */
            c->rdrawn[n] = out <= 0 ? r : sqrt(r * r - out * out);
            c->drawn[n++] = i;
        } else if (dy >= -h) {
            c->rdrawn[n] = r;
            c->drawn[n++] = i;
        }
    }
    c->n_drawn = n;
}

/* How many drawn spheres reach into the window [xl, xh] x [zl, zh] (section view). */
static size_t count_visible(const struct render_context *c, const struct render_frame *f,
                            const double win[4])
{
    size_t n = 0;
    for (size_t k = 0; k < c->n_drawn; k++) {
        size_t i = c->drawn[k];
        double x = f->x[3 * i], z = f->x[3 * i + 2], r = c->rdrawn[k];
        n += x + r > win[0] && x - r < win[1] && z + r > win[2] && z - r < win[3];
    }
    return n;
}

static void sphere_color(const struct render_frame *f, const struct render_options *o,
                         double speed_max, int32_t n_layers, size_t i, double rgb[3])
{
    static const double small[3] = RENDER_RGB_SMALL, intr[3] = RENDER_RGB_INTRUDER,
                        top[3] = RENDER_RGB_TOP, bottom[3] = RENDER_RGB_BOTTOM,
                        neutral[3] = RENDER_RGB_NEUTRAL;
    const double *src = small;
    if (o->color == RENDER_COLOR_SPEED) {
        render_colormap_viridis(f->speed[i] / speed_max, rgb);
        return;
    }
    if (is_intruder(f, i))
        src = intr;
    else if (o->color == RENDER_COLOR_LAYER)
        src = !f->layer                         ? neutral
              : f->layer[i] == n_layers - 1     ? top
              : f->layer[i] == 0                ? bottom
                                                : neutral;
    memcpy(rgb, src, 3 * sizeof *rgb);
}

/* ---------------------------------------------------------------- camera */

struct bounds {
    double lo[3], hi[3];
};

static void bounds_add(struct bounds *b, double x, double y, double z, double r)
{
    double p[3] = {x, y, z};
    for (int k = 0; k < 3; k++) {
        if (p[k] - r < b->lo[k])
            b->lo[k] = p[k] - r;
        if (p[k] + r > b->hi[k])
            b->hi[k] = p[k] + r;
    }
}

/* The box around the drawn spheres and the container's walls at their current offset. */
static struct bounds scene_bounds(const struct render_context *c, const struct render_frame *f)
{
    struct bounds b = {{DBL_MAX, DBL_MAX, DBL_MAX}, {-DBL_MAX, -DBL_MAX, -DBL_MAX}};
    for (size_t k = 0; k < c->n_drawn; k++) {
        size_t i = c->drawn[k];
        bounds_add(&b, f->x[3 * i], f->x[3 * i + 1], f->x[3 * i + 2], c->rdrawn[k]);
    }
    const struct render_container *w = &f->container;
    double fz = w->floor_z + w->offset_z, hx = 0, hy = 0;
    if (w->kind == RENDER_CONTAINER_CYLINDER)
        hx = hy = w->radius;
    else if (w->kind == RENDER_CONTAINER_BOX)
        hx = 0.5 * w->size_x, hy = 0.5 * w->size_y;
    if (w->kind != RENDER_CONTAINER_NONE) {
        bounds_add(&b, w->axis_x - hx, w->axis_y - hy, fz, 0);
        bounds_add(&b, w->axis_x + hx, w->axis_y + hy, fz + w->height, 0);
    }
    if (b.lo[0] > b.hi[0]) /* nothing at all */
        for (int k = 0; k < 3; k++)
            b.lo[k] = -1, b.hi[k] = 1;
    return b;
}

static void mat_mul(const double a[16], const double b[16], double out[16])
{
    for (int col = 0; col < 4; col++)
        for (int row = 0; row < 4; row++) {
            double s = 0;
            for (int k = 0; k < 4; k++)
                s += a[k * 4 + row] * b[col * 4 + k];
            out[col * 4 + row] = s;
        }
}

/* Orthographic along +y over the window, fitted to the plot with square pixels.
 * Returns the scale [px/cm]; fills the window actually shown. */
static double camera_section(const struct render_frame *f, const struct render_options *o,
                             const struct bounds *b, int pw, int ph, double proj[16],
                             double view[16], double win[4])
{
    double xl = o->x_lo, xh = o->x_hi, zl = o->z_lo, zh = o->z_hi;
    double span = fmax(b->hi[0] - b->lo[0], b->hi[2] - b->lo[2]), margin = 0.04 * span;
    if (!(xh > xl))
        xl = b->lo[0] - margin, xh = b->hi[0] + margin;
    if (!(zh > zl))
        zl = b->lo[2] - margin, zh = b->hi[2] + margin;
    double s = fmin(pw / (xh - xl), ph / (zh - zl));
    /* Spare width is shared left and right; spare height goes on top, where an intruder rises
     * and grains are thrown, so the floor stays near the bottom of the picture. */
    double xc = 0.5 * (xl + xh);
    xl = xc - 0.5 * pw / s, xh = xc + 0.5 * pw / s;
    zh = zl + ph / s;
    win[0] = xl, win[1] = xh, win[2] = zl, win[3] = zh;
    double ay = f->container.axis_y;
    double depth = fmax(fabs(b->lo[1] - ay), fabs(b->hi[1] - ay)) + 1.0;
    memset(view, 0, 16 * sizeof *view);
    view[0] = 1, view[6] = -1, view[9] = 1, view[14] = ay, view[15] = 1;
    memset(proj, 0, 16 * sizeof *proj);
    double n = -depth, fa = depth;
    proj[0] = 2 / (xh - xl), proj[12] = -(xh + xl) / (xh - xl);
    proj[5] = 2 / (zh - zl), proj[13] = -(zh + zl) / (zh - zl);
    proj[10] = -2 / (fa - n), proj[14] = -(fa + n) / (fa - n);
    proj[15] = 1;
    return s;
}

/* Perspective from 30 deg azimuth (toward +x from the -y side) and 20 deg elevation, looking at
 * the box's centre from just far enough for all eight corners to fit the plot (30 deg field of
 * view across its narrower side, 4% margin). Returns the focal factor 1/tan(fovy/2); eye out. */
static double camera_perspective(const struct bounds *b, int pw, int ph, double proj[16],
                                 double view[16], double eye[3])
{
    const double pi = acos(-1.0), az = 30 * pi / 180, el = 20 * pi / 180, fov = 30 * pi / 180;
    double ctr[3];
    for (int k = 0; k < 3; k++)
        ctr[k] = 0.5 * (b->lo[k] + b->hi[k]);
    double aspect = (double)pw / ph, t = tan(0.5 * fov);
    if (aspect < 1)
        t /= aspect; /* widen vertically so the box fits across */
    double tv = t / 1.04, th = t * aspect / 1.04;
    /* Camera axes: side sd, up uu, back u (from the centre toward the eye). */
    double u[3] = {sin(az) * cos(el), -cos(az) * cos(el), sin(el)};
    double sd[3] = {cos(az), sin(az), 0};
    double uu[3] = {u[1] * sd[2] - u[2] * sd[1], u[2] * sd[0] - u[0] * sd[2],
                    u[0] * sd[1] - u[1] * sd[0]};
    /* A corner q (relative to the centre) lands at x = sd.q, y = uu.q, depth dist - u.q; it is in
     * view when |x| <= th (dist - u.q) and |y| <= tv (dist - u.q). */
    double dist = 0, zmin = DBL_MAX, zmax = -DBL_MAX;
    for (int m = 0; m < 8; m++) {
        double q[3];
        for (int k = 0; k < 3; k++)
            q[k] = ((m >> k) & 1 ? b->hi[k] : b->lo[k]) - ctr[k];
        double x = sd[0] * q[0] + sd[1] * q[1] + sd[2] * q[2];
        double y = uu[0] * q[0] + uu[1] * q[1] + uu[2] * q[2];
        double z = u[0] * q[0] + u[1] * q[1] + u[2] * q[2];
        dist = fmax(dist, fmax(fabs(x) / th, fabs(y) / tv) + z);
        zmin = fmin(zmin, z), zmax = fmax(zmax, z);
    }
    for (int k = 0; k < 3; k++)
        eye[k] = ctr[k] + dist * u[k];
    memset(view, 0, 16 * sizeof *view);
    for (int k = 0; k < 3; k++) {
        view[k * 4 + 0] = sd[k];
        view[k * 4 + 1] = uu[k];
        view[k * 4 + 2] = u[k];
    }
    view[12] = -(sd[0] * eye[0] + sd[1] * eye[1] + sd[2] * eye[2]);
    view[13] = -(uu[0] * eye[0] + uu[1] * eye[1] + uu[2] * eye[2]);
    view[14] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
    view[15] = 1;
    double n = fmax(0.5 * (dist - zmax), 0.01 * dist), fa = 1.5 * (dist - zmin), fy = 1 / t;
    memset(proj, 0, 16 * sizeof *proj);
    proj[0] = fy / aspect, proj[5] = fy;
    proj[10] = (fa + n) / (n - fa), proj[14] = 2 * fa * n / (n - fa);
    proj[11] = -1;
    return fy;
}

/* ---------------------------------------------------------------- OpenGL passes */

static void setup_light(void)
{
    static const double dir[3] = RENDER_LIGHT_DIR;
    double l = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    const GLfloat pos[4] = {(GLfloat)(dir[0] / l), (GLfloat)(dir[1] / l), (GLfloat)(dir[2] / l), 0};
    const GLfloat amb[4] = {RENDER_LIGHT_AMBIENT, RENDER_LIGHT_AMBIENT, RENDER_LIGHT_AMBIENT, 1};
    const GLfloat dif[4] = {RENDER_LIGHT_DIFFUSE, RENDER_LIGHT_DIFFUSE, RENDER_LIGHT_DIFFUSE, 1};
    const GLfloat spe[4] = {RENDER_LIGHT_SPECULAR, RENDER_LIGHT_SPECULAR, RENDER_LIGHT_SPECULAR, 1};
    const GLfloat black[4] = {0, 0, 0, 1}, white[4] = {1, 1, 1, 1};
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity(); /* the light is fixed in eye space */
    glLightfv(GL_LIGHT0, GL_POSITION, pos);
    glLightfv(GL_LIGHT0, GL_AMBIENT, amb);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, dif);
    glLightfv(GL_LIGHT0, GL_SPECULAR, spe);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, black);
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_FALSE);
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, white);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, (GLfloat)RENDER_LIGHT_SHININESS);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    glEnable(GL_COLOR_MATERIAL);
    glEnable(GL_LIGHT0);
}

/* A flat rectangle in the section plane y = axis_y, x0..x1 by z0..z1 [cm]. */
static void wall_rect(double ay, double x0, double x1, double z0, double z1)
{
    glVertex3d(x0, ay, z0);
    glVertex3d(x1, ay, z0);
    glVertex3d(x1, ay, z1);
    glVertex3d(x0, ay, z1);
}

/* The container cut by the section plane: walls and floor as bands t [cm] thick, outside. */
static void draw_container_section(const struct render_container *w, const double win[4], double t)
{
    if (w->kind == RENDER_CONTAINER_NONE)
        return;
    const double pi = acos(-1.0);
    static const double wall[3] = RENDER_RGB_WALL;
    double ax = w->axis_x, ay = w->axis_y, fz = w->floor_z + w->offset_z;
    double top = w->height > 0 ? fz + w->height : win[3];
    glColor3dv(wall);
    if (w->kind == RENDER_CONTAINER_BOWL) {
        /* the spherical cap (polar angle from the lowest point up to the rim's), then the
         * cylinder of the rim's radius above the rim (core/engine/wall.c) */
        double b = w->bowl_radius, half = 0.5 * (win[1] - win[0]);
        double th_rim = acos(fmin(1.0, fmax(-1.0, -w->bowl_cap / b)));
        double th = fmin(fmin(acos(fmin(1.0, fmax(-1.0, 1.0 - (top - fz) / b))), th_rim),
                         asin(fmin(1.0, half / b)));
        int n = 96;
        glBegin(GL_TRIANGLE_STRIP);
        for (int i = 0; i <= n; i++) {
            double a = -th + 2 * th * i / n, sa = sin(a), ca = cos(a);
            glVertex3d(ax + b * sa, ay, fz + b - b * ca);
            glVertex3d(ax + (b + t) * sa, ay, fz + b - (b + t) * ca);
        }
        glEnd();
        double z_rim = fz + b + w->bowl_cap, rho = b * sin(th_rim);
        if (top > z_rim) {
            glBegin(GL_QUADS);
            wall_rect(ay, ax - rho - t, ax - rho, z_rim, top);
            wall_rect(ay, ax + rho, ax + rho + t, z_rim, top);
            glEnd();
        }
        (void)pi;
        return;
    }
    glBegin(GL_QUADS);
    if (w->kind == RENDER_CONTAINER_FLOOR) {
        wall_rect(ay, win[0], win[1], fz - t, fz);
    } else {
        double hx = w->kind == RENDER_CONTAINER_CYLINDER ? w->radius : 0.5 * w->size_x;
        wall_rect(ay, ax - hx - t, ax - hx, fz - t, top);
        wall_rect(ay, ax + hx, ax + hx + t, fz - t, top);
        wall_rect(ay, ax - hx - t, ax + hx + t, fz - t, fz);
    }
    glEnd();
}

/* The back half (y >= ay) of a vertical cylinder of radius r [cm] from z0 to z1, its normals
 * pointing inwards, in n quads: the cylinder's wall, and the bowl's above its rim. */
static void back_half_cylinder(double ax, double ay, double r, double z0, double z1, int n)
{
    const double pi = acos(-1.0);
    glBegin(GL_QUAD_STRIP);
    for (int i = 0; i <= n; i++) {
        double a = pi * i / n, ca = cos(a), sa = sin(a);
        glNormal3d(-ca, -sa, 0);
        glVertex3d(ax + r * ca, ay + r * sa, z0);
        glVertex3d(ax + r * ca, ay + r * sa, z1);
    }
    glEnd();
}

/* The back half (y >= axis_y) of the container as lit surfaces, seen from inside. */
static void draw_container_perspective(const struct render_container *w, const struct bounds *b)
{
    if (w->kind == RENDER_CONTAINER_NONE)
        return;
    const double pi = acos(-1.0);
    const double grey[3] = {0.62, 0.62, 0.66};
    double ax = w->axis_x, ay = w->axis_y, fz = w->floor_z + w->offset_z;
    double top = w->height > 0 ? fz + w->height : b->hi[2];
    int n = 64;
    glColor3dv(grey);
    if (w->kind == RENDER_CONTAINER_CYLINDER || w->kind == RENDER_CONTAINER_FLOOR) {
        double r = w->kind == RENDER_CONTAINER_CYLINDER
                       ? w->radius
                       : 0.5 * fmax(b->hi[0] - b->lo[0], b->hi[1] - b->lo[1]);
        if (w->kind == RENDER_CONTAINER_CYLINDER) {
            back_half_cylinder(ax, ay, r, fz, top, n);
        }
        glBegin(GL_TRIANGLE_FAN);
        glNormal3d(0, 0, 1);
        glVertex3d(ax, ay, fz);
        for (int i = 0; i <= n; i++)
            glVertex3d(ax + r * cos(pi * i / n), ay + r * sin(pi * i / n), fz);
        glEnd();
    } else if (w->kind == RENDER_CONTAINER_BOX) {
        double hx = 0.5 * w->size_x, hy = 0.5 * w->size_y;
        glBegin(GL_QUADS);
        glNormal3d(0, 0, 1); /* floor */
        glVertex3d(ax - hx, ay, fz), glVertex3d(ax + hx, ay, fz);
        glVertex3d(ax + hx, ay + hy, fz), glVertex3d(ax - hx, ay + hy, fz);
        glNormal3d(0, -1, 0); /* back wall */
        glVertex3d(ax - hx, ay + hy, fz), glVertex3d(ax + hx, ay + hy, fz);
        glVertex3d(ax + hx, ay + hy, top), glVertex3d(ax - hx, ay + hy, top);
        for (int s = -1; s <= 1; s += 2) { /* side walls */
            glNormal3d(-s, 0, 0);
            glVertex3d(ax + s * hx, ay, fz), glVertex3d(ax + s * hx, ay + hy, fz);
            glVertex3d(ax + s * hx, ay + hy, top), glVertex3d(ax + s * hx, ay, top);
        }
        glEnd();
    } else { /* bowl: back half of the spherical cap up to the rim, and of the cylinder above */
        double r = w->bowl_radius, th_rim = acos(fmin(1.0, fmax(-1.0, -w->bowl_cap / r)));
        double th = fmin(acos(fmin(1.0, fmax(-1.0, 1.0 - (top - fz) / r))), th_rim);
        double z_rim = fz + r + w->bowl_cap, rho = r * sin(th_rim);
        if (top > z_rim) {
            back_half_cylinder(ax, ay, rho, z_rim, top, n);
        }
        int m = 32;
        for (int i = 0; i < m; i++) {
            glBegin(GL_QUAD_STRIP);
            for (int j = 0; j <= n; j++) {
                double ph = pi * j / n;
                for (int k = 0; k < 2; k++) {
                    double t = th * (i + k) / m;
                    double nx = sin(t) * cos(ph), ny = sin(t) * sin(ph), nz = -cos(t);
                    glNormal3d(-nx, -ny, -nz);
                    glVertex3d(ax + r * nx, ay + r * ny, fz + r + r * nz);
                }
            }
            glEnd();
        }
    }
}

/* Hand the drawn spheres, with their colours, to the impostor shader. */
static enum render_status draw_spheres(struct render_context *c, const struct render_frame *f,
                                       const struct render_options *o, double speed_max,
                                       int32_t n_layers)
{
    for (size_t k = 0; k < c->n_drawn; k++) {
        size_t i = c->drawn[k];
        float *s = c->sph + 7 * k;
        double rgb[3];
        sphere_color(f, o, speed_max, n_layers, i, rgb);
        s[0] = (float)f->x[3 * i], s[1] = (float)f->x[3 * i + 1], s[2] = (float)f->x[3 * i + 2];
        s[3] = (float)c->rdrawn[k];
        s[4] = (float)rgb[0], s[5] = (float)rgb[1], s[6] = (float)rgb[2];
    }
    return render_impostor_draw(&c->imp, c->n_drawn, c->sph, o->view == RENDER_VIEW_PERSPECTIVE);
}

enum render_status render_context_draw(struct render_context *c, const struct render_frame *f,
                                       const struct render_options *o)
{
    if (!c)
        return RENDER_ERR_ARG;
    dem_error_clear(c->err);
    c->have_camera = 0;
    c->n_drawn = c->n_visible = 0;
    enum render_status st = check_input(c, f, o);
    if (st != RENDER_OK)
        return st;
    if (OSMesaGetCurrentContext() != c->gl &&
        !OSMesaMakeCurrent(c->gl, c->pixels, GL_UNSIGNED_BYTE, (GLsizei)c->width,
                           (GLsizei)c->height)) {
        dem_error_set(c->err, RENDER_ERR_GL, "draw: OSMesaMakeCurrent failed");
        return RENDER_ERR_GL;
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);

    double slab = slab_of(f, o);
    cull(c, f, o->view, slab);
    int32_t n_layers = f->n_layers;
    if (n_layers <= 0 && f->layer)
        for (size_t i = 0; i < f->n; i++)
            if (f->layer[i] + 1 > n_layers)
                n_layers = f->layer[i] + 1;
    struct render_layout lay = {0};
    lay.speed_max = o->speed_max;
    if (o->color == RENDER_COLOR_SPEED && !(lay.speed_max > 0)) {
        for (size_t k = 0; k < c->n_drawn; k++)
            if (f->speed[c->drawn[k]] > lay.speed_max)
                lay.speed_max = f->speed[c->drawn[k]];
        if (!(lay.speed_max > 0))
            lay.speed_max = 1;
    }
    for (size_t i = 0; i < f->n && !lay.has_intruder; i++)
        lay.has_intruder = is_intruder(f, i);
    render_overlay_layout(c->text, c->width, c->height, o, &lay);

    struct bounds b = scene_bounds(c, f);
    if (o->view == RENDER_VIEW_PERSPECTIVE && o->x_hi > o->x_lo && o->z_hi > o->z_lo) {
        /* A fixed window fixes the perspective camera too, so movies do not follow the shaking. */
        double hw = 0.5 * (o->x_hi - o->x_lo);
        b = (struct bounds){{o->x_lo, f->container.axis_y - hw, o->z_lo},
                            {o->x_hi, f->container.axis_y + hw, o->z_hi}};
    }
    double proj[16], view[16], win[4] = {0}, eye[3], scale = 1; /* [px/cm], section only */
    if (o->view == RENDER_VIEW_SECTION) {
        scale = camera_section(f, o, &b, lay.plot_w, lay.plot_h, proj, view, win);
        c->n_visible = count_visible(c, f, win);
    } else {
        camera_perspective(&b, lay.plot_w, lay.plot_h, proj, view, eye);
        c->n_visible = c->n_drawn; /* the perspective camera frames every drawn sphere */
    }
    mat_mul(proj, view, c->pv);
    c->vp_w = lay.plot_w;
    c->vp_h = lay.plot_h;
    c->have_camera = 1;

    glDisable(GL_SCISSOR_TEST);
    glViewport(0, 0, (GLsizei)c->width, (GLsizei)c->height);
    glClearColor(o->background[0] / 255.0f, o->background[1] / 255.0f, o->background[2] / 255.0f,
                 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glViewport(0, 0, lay.plot_w, lay.plot_h);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glShadeModel(GL_SMOOTH);
    glEnable(GL_RESCALE_NORMAL);
    glEnable(GL_LIGHTING);
    setup_light();
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, o->view == RENDER_VIEW_PERSPECTIVE);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(proj);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixd(view);

    if (o->view == RENDER_VIEW_PERSPECTIVE)
        draw_container_perspective(&f->container, &b);
    if (draw_spheres(c, f, o, lay.speed_max, n_layers) != RENDER_OK) {
        dem_error_set(c->err, RENDER_ERR_NOMEM, "draw: out of memory for %zu impostors",
                      c->n_drawn);
        return RENDER_ERR_NOMEM;
    }
    if (o->view == RENDER_VIEW_SECTION) {
        glDisable(GL_LIGHTING);
        glDisable(GL_DEPTH_TEST);
        double t = fmax(2.0, (double)c->width / 256.0) / scale;
        draw_container_section(&f->container, win, t);
    }
    glFinish();
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        dem_error_set(c->err, RENDER_ERR_GL, "draw: OpenGL error 0x%04x", (unsigned)e);
        return RENDER_ERR_GL;
    }
    render_overlay_draw(c->text, c->pixels, c->width, c->height, f, o, &lay);
    return RENDER_OK;
}
