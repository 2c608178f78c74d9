/* SPDX-License-Identifier: MIT
 * The renderer checked pixel by pixel on a known scene (fixture.h), in the section view:
 *  - the pixel at each drawn sphere's projected centre has that sphere's colour, shaded as the
 *    lighting model of render.h predicts at that pixel, within SHADE_TOL levels;
 *  - every pixel inside the container farther than 2 px from every drawn sphere's disc is exactly
 *    the background;
 *  - the sphere outside the slab is culled (not sent to OpenGL) and leaves no trace: the frame is
 *    byte-identical to the frame without it; a sphere whose centre is outside the slab but which
 *    cuts it is drawn as its largest circle inside the slab; the count of drawn spheres is of
 *    those in the window;
 *  - the walls and floor are drawn at the container's shaken offset;
 *  - the caption is drawn (dark text pixels in the caption strip), the speed colour bar holds the
 *    ends of the viridis map, the same input gives the same bytes, and bad input is an error. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fixture.h"
#include "render.h"
#include "test.h"

#define W 360
#define H 300
/* [8-bit levels] per channel. The test predicts the lit colour at the pixel's own sample point
 * and the impostor shader lights that very point, so what remains is float arithmetic and 8-bit
 * rounding (0 levels measured). The palette's colours differ from each other by > 50 levels. */
#define SHADE_TOL 2.0

/* What render.h's lighting gives on a sphere at the point (dx, dy) from its centre, in radii, eye
 * space (x right, y up, the viewer at +z): the shade at the pixel's own sample point. */
static void shade_at(const double base[3], double dx, double dy, uint8_t out[3])
{
    const double l0[3] = RENDER_LIGHT_DIR;
    double ll = sqrt(l0[0] * l0[0] + l0[1] * l0[1] + l0[2] * l0[2]), l[3], hv[3];
    for (int k = 0; k < 3; k++)
        l[k] = l0[k] / ll, hv[k] = l[k] + (k == 2);
    double hl = sqrt(hv[0] * hv[0] + hv[1] * hv[1] + hv[2] * hv[2]);
    double n[3] = {dx, dy, sqrt(fmax(0.0, 1.0 - dx * dx - dy * dy))};
    double nl = fmax(0.0, n[0] * l[0] + n[1] * l[1] + n[2] * l[2]);
    double nh = fmax(0.0, (n[0] * hv[0] + n[1] * hv[1] + n[2] * hv[2]) / hl);
    double spec = RENDER_LIGHT_SPECULAR * pow(nh, RENDER_LIGHT_SHININESS);
    for (int c = 0; c < 3; c++) {
        double v = base[c] * (RENDER_LIGHT_AMBIENT + RENDER_LIGHT_DIFFUSE * nl) + spec;
        out[c] = (uint8_t)lround(255.0 * (v > 1 ? 1 : v));
    }
}

/* The pixel under the projected centre (cx, cy) of a sphere of rpx pixels: its deviation from the
 * predicted shade of base, printed when over the tolerance. */
static double centre_dev(const uint8_t *img, double cx, double cy, double rpx, const double base[3],
                         const char *what);

static const uint8_t *pixel(const uint8_t *img, int x, int y) { return img + ((size_t)y * W + x) * 4; }

static double max_dev(const uint8_t *p, const uint8_t want[3])
{
    double d = 0;
    for (int c = 0; c < 3; c++)
        d = fmax(d, fabs((double)p[c] - want[c]));
    return d;
}

static int is_bg(const uint8_t *p) { return p[0] == 255 && p[1] == 255 && p[2] == 255; }

/* Dark grey: text and ticks (ink 25, 25, 30), not a colour of the viridis bar. */
static int is_ink(const uint8_t *p)
{
    static const double wall[3] = RENDER_RGB_WALL;
    int is_wall = 1;
    for (int c = 0; c < 3; c++)
        is_wall &= abs(p[c] - (int)lround(wall[c] * 255)) <= 1;
    return !is_wall && p[0] < 128 && abs(p[0] - p[1]) <= 8 && abs(p[2] - p[1]) <= 12;
}

static double centre_dev(const uint8_t *img, double cx, double cy, double rpx, const double base[3],
                         const char *what)
{
    int x = (int)cx, y = (int)cy;
    uint8_t want[3];
    shade_at(base, (x + 0.5 - cx) / rpx, (cy - (y + 0.5)) / rpx, want);
    const uint8_t *p = pixel(img, x, y);
    double d = max_dev(p, want);
    if (d > SHADE_TOL)
        fprintf(stderr, "%s at (%d, %d): got %d %d %d, want %d %d %d\n", what, x, y, p[0], p[1],
                p[2], want[0], want[1], want[2]);
    return d;
}

/* The last draw's scale [px/cm], from two projected points 1 cm apart. */
static double px_per_cm(const struct render_context *ctx)
{
    const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0};
    double ax, ay, bx, by;
    render_context_project(ctx, a, &ax, &ay);
    render_context_project(ctx, b, &bx, &by);
    return bx - ax;
}

/* Project every sphere's centre and radius with the last draw's camera (the layout, hence the
 * camera, depends on the legend's width, so this follows every draw). */
static void project_all(const struct render_context *ctx, const struct fixture *fx, double *px,
                        double *py, double *rpx)
{
    for (int i = 0; i < FIX_N; i++) {
        CHECK(render_context_project(ctx, fx->x[i], &px[i], &py[i]));
        double edge[3] = {fx->x[i][0] + fx->r[i], fx->x[i][1], fx->x[i][2]}, ex, ey;
        render_context_project(ctx, edge, &ex, &ey);
        rpx[i] = ex - px[i];
    }
}

int main(void)
{
    struct render_context *ctx = NULL;
    struct dem_error msg = {0};
    enum render_status st = render_context_create(W, H, NULL, &ctx, &msg);
    if (st != RENDER_OK) {
        fprintf(stderr, "render_context_create: %s: %s\n", render_status_str(st), msg.message);
        return 1;
    }
    struct fixture fx;
    fixture_init(&fx);
    struct render_options opt;
    render_options_init(&opt);
    opt.color = RENDER_COLOR_LAYER;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    CHECK(render_context_n_drawn(ctx) == FIX_N - 1);
    size_t w, h;
    const uint8_t *img = render_context_pixels(ctx, &w, &h);
    CHECK(w == W && h == H);

    /* Colour at each projected centre. */
    const double blue[3] = RENDER_RGB_BOTTOM, red[3] = RENDER_RGB_TOP, cyan[3] = RENDER_RGB_INTRUDER,
                 grey[3] = RENDER_RGB_NEUTRAL, sand[3] = RENDER_RGB_SMALL;
    const double *want_layer[4] = {blue, red, cyan, grey};
    double px[FIX_N], py[FIX_N], rpx[FIX_N], worst = 0;
    project_all(ctx, &fx, px, py, rpx);
    CHECK(rpx[0] > 8); /* the scene is big enough for the checks to mean something */
    for (int i = 0; i < 4; i++) {
        double d = centre_dev(img, px[i], py[i], rpx[i], want_layer[i], "layer mode");
        worst = fmax(worst, d);
        CHECK(d <= SHADE_TOL);
    }
    MEASURE("layer mode: worst centre colour deviation", worst, "levels");

    /* Across the intruder's face the shade follows the normal (these pixels include the
     * highlight), and its outline is a circle of the projected radius. */
    double worst_face = 0;
    int n_rim_bad = 0;
    for (int k = 0; k < 16; k++) {
        double a = k * acos(-1.0) / 8, ca = cos(a), sa = sin(a);
        for (int ring = 1; ring <= 3; ring++) {
            double rr = 0.3 * ring * rpx[2];
            int x = (int)(px[2] + rr * ca), y = (int)(py[2] - rr * sa);
            uint8_t want[3];
            shade_at(cyan, (x + 0.5 - px[2]) / rpx[2], (py[2] - (y + 0.5)) / rpx[2], want);
            worst_face = fmax(worst_face, max_dev(pixel(img, x, y), want));
        }
        int xo = (int)floor(px[2] + (rpx[2] + 1.5) * ca), yo = (int)floor(py[2] - (rpx[2] + 1.5) * sa);
        int xi = (int)floor(px[2] + (rpx[2] - 1.5) * ca), yi = (int)floor(py[2] - (rpx[2] - 1.5) * sa);
        n_rim_bad += !is_bg(pixel(img, xo, yo)) || is_bg(pixel(img, xi, yi));
    }
    MEASURE("intruder face: worst deviation from the predicted shade (48 pixels)", worst_face,
            "levels");
    CHECK(worst_face <= SHADE_TOL);
    CHECK(n_rim_bad == 0);
    const char *dump = getenv("RENDER_TEST_PNG"); /* look at the picture: RENDER_TEST_PNG=x.png */
    if (dump)
        render_png_write(dump, img, W, H, 3, -1, NULL, NULL);

    /* Background everywhere well away from the spheres, inside the container. */
    double in_lo[3] = {-4.8, 0, 0.5}, in_hi[3] = {4.8, 0, 8.8}, x0, y0, x1, y1;
    render_context_project(ctx, in_lo, &x0, &y0);
    render_context_project(ctx, in_hi, &x1, &y1);
    long n_far = 0, n_far_bad = 0;
    for (int y = (int)y1; y <= (int)y0; y++)
        for (int x = (int)x0; x <= (int)x1; x++) {
            int far = 1;
            for (int i = 0; i < 4 && far; i++)
                far = hypot(x + 0.5 - px[i], y + 0.5 - py[i]) > rpx[i] + 2;
            if (!far)
                continue;
            n_far++;
            n_far_bad += !is_bg(pixel(img, x, y));
        }
    MEASURE("background pixels checked", n_far, "px");
    MEASURE("non-background pixels away from spheres", n_far_bad, "px");
    CHECK(n_far > 10000);
    CHECK(n_far_bad == 0);

    /* The sphere outside the slab: its disc is background, and removing it changes no byte. */
    long n_disc = 0, n_disc_bad = 0;
    for (int y = (int)(py[FIX_OUTSIDE] - rpx[FIX_OUTSIDE]); y <= py[FIX_OUTSIDE] + rpx[FIX_OUTSIDE];
         y++)
        for (int x = (int)(px[FIX_OUTSIDE] - rpx[FIX_OUTSIDE]);
             x <= px[FIX_OUTSIDE] + rpx[FIX_OUTSIDE]; x++)
            if (hypot(x + 0.5 - px[FIX_OUTSIDE], y + 0.5 - py[FIX_OUTSIDE]) <= rpx[FIX_OUTSIDE]) {
                n_disc++;
                n_disc_bad += !is_bg(pixel(img, x, y));
            }
    CHECK(n_disc > 100);
    CHECK(n_disc_bad == 0);
    uint8_t *first = malloc(W * H * 4);
    memcpy(first, img, W * H * 4);
    fx.frame.n = FIX_N - 1;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    CHECK(memcmp(first, render_context_pixels(ctx, NULL, NULL), W * H * 4) == 0);
    fx.frame.n = FIX_N;

    /* Same input, same bytes. */
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    CHECK(memcmp(first, render_context_pixels(ctx, NULL, NULL), W * H * 4) == 0);

    /* Walls at the shaken position: the floor band spans [0.3 - t, 0.3] cm. */
    const double wall[3] = RENDER_RGB_WALL;
    uint8_t wall8[3] = {(uint8_t)lround(wall[0] * 255), (uint8_t)lround(wall[1] * 255),
                        (uint8_t)lround(wall[2] * 255)};
    double scale = rpx[0] / fx.r[0], t = fmax(2.0, W / 256.0) / scale;
    double fl_in[3] = {3.5, 0, 0.3 - 0.5 * t}, fl_below[3] = {3.5, 0, 0.3 - t - 2.0 / scale},
           fl_above[3] = {3.5, 0, 0.3 + 2.0 / scale}, rw[3] = {5.0 + 0.5 * t, 0, 5.0};
    double qx, qy;
    render_context_project(ctx, fl_in, &qx, &qy);
    CHECK(max_dev(pixel(img, (int)qx, (int)qy), wall8) == 0);
    render_context_project(ctx, fl_below, &qx, &qy);
    CHECK(is_bg(pixel(img, (int)qx, (int)qy)));
    render_context_project(ctx, fl_above, &qx, &qy);
    CHECK(is_bg(pixel(img, (int)qx, (int)qy)));
    render_context_project(ctx, rw, &qx, &qy);
    CHECK(max_dev(pixel(img, (int)qx, (int)qy), wall8) == 0);
    fx.frame.container.offset_z = 0.0; /* unshaken: the band moves down to [-t, 0] */
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    render_context_project(ctx, fl_in, &qx, &qy);
    CHECK(is_bg(render_context_pixels(ctx, NULL, NULL) + ((size_t)qy * W + (size_t)qx) * 4));
    fx.frame.container.offset_z = 0.3;

    /* A box's side walls stand at +-size_x/2; a bowl's lowest point is on the shaken floor. */
    fx.frame.container.kind = RENDER_CONTAINER_BOX;
    fx.frame.container.size_x = 9.0, fx.frame.container.size_y = 9.0;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    scale = px_per_cm(ctx), t = fmax(2.0, W / 256.0) / scale; /* the window follows the box */
    double bw[3] = {-4.5 - 0.5 * t, 0, 5.0}, bin[3] = {-4.5 + 2.0 / scale, 0, 5.0};
    render_context_project(ctx, bw, &qx, &qy);
    CHECK(max_dev(pixel(img, (int)qx, (int)qy), wall8) == 0);
    render_context_project(ctx, bin, &qx, &qy);
    CHECK(is_bg(pixel(img, (int)qx, (int)qy)));
    fx.frame.container.kind = RENDER_CONTAINER_BOWL;
    fx.frame.container.bowl_radius = 20.0;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    scale = px_per_cm(ctx), t = fmax(2.0, W / 256.0) / scale;
    double bl[3] = {0.0, 0, 0.3 - 0.5 * t}, ba[3] = {0.0, 0, 0.3 + 2.0 / scale};
    render_context_project(ctx, bl, &qx, &qy);
    CHECK(max_dev(pixel(img, (int)qx, (int)qy), wall8) == 0);
    render_context_project(ctx, ba, &qx, &qy);
    CHECK(is_bg(pixel(img, (int)qx, (int)qy)));
    /* Above its rim the bowl is a cylinder of the rim's radius (core/engine/wall.c): a 3 cm
     * sphere cut 1 cm below its centre has its rim at z = 2 cm (+0.3 shaken), radius sqrt(8). */
    fx.frame.container.bowl_radius = 3.0, fx.frame.container.bowl_cap = -1.0;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    scale = px_per_cm(ctx), t = fmax(2.0, W / 256.0) / scale;
    for (int side = -1; side <= 1; side += 2) {
        double rho = sqrt(8.0), cw[3] = {side * (rho + 0.5 * t), 0, 5.0};
        double ci[3] = {side * (rho - 2.0 / scale), 0, 5.0};
        render_context_project(ctx, cw, &qx, &qy);
        CHECK(qx >= 0 && qx < W && qy >= 0 && qy < H);
        if (qx >= 0 && qx < W && qy >= 0 && qy < H)
            CHECK(max_dev(pixel(img, (int)qx, (int)qy), wall8) == 0);
        render_context_project(ctx, ci, &qx, &qy);
        if (qx >= 0 && qx < W && qy >= 0 && qy < H)
            CHECK(is_bg(pixel(img, (int)qx, (int)qy)));
    }
    fx.frame.container.bowl_cap = 0.0;
    fx.frame.container.kind = RENDER_CONTAINER_CYLINDER;

    /* Caption: text pixels in the top strip, left of the legend. */
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    long n_ink = 0;
    for (int y = 0; y < (int)(py[2] - rpx[2]) && y < 20; y++)
        for (int x = 0; x < W / 2; x++)
            n_ink += pixel(img, x, y)[0] < 100;
    MEASURE("caption: dark pixels", n_ink, "px");
    CHECK(n_ink > 40);

    /* Kind mode: small spheres sand, the intruder cyan. */
    opt.color = RENDER_COLOR_KIND;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    project_all(ctx, &fx, px, py, rpx);
    CHECK(centre_dev(img, px[0], py[0], rpx[0], sand, "kind, small") <= SHADE_TOL);
    CHECK(centre_dev(img, px[2], py[2], rpx[2], cyan, "kind, intruder") <= SHADE_TOL);

    /* The intruder 1 cm off the plane has its centre outside the slab (|y| <= 0.5 cm) but cuts
     * it: it is drawn as its largest circle inside the slab, of radius sqrt(1.5^2 - 0.5^2) cm,
     * shaded as a sphere of that radius (before: it vanished). */
    fx.x[2][1] = 1.0;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    CHECK(render_context_n_drawn(ctx) == FIX_N - 1);
    project_all(ctx, &fx, px, py, rpx);
    double rclip = sqrt(1.5 * 1.5 - 0.5 * 0.5) / 1.5 * rpx[2]; /* [px] */
    CHECK(centre_dev(img, px[2], py[2], rclip, cyan, "clipped intruder") <= SHADE_TOL);
    int n_clip_bad = 0;
    for (int k = 0; k < 16; k++) {
        double a = k * acos(-1.0) / 8, ca = cos(a), sa = sin(a);
        int xo = (int)floor(px[2] + (rclip + 1.5) * ca), yo = (int)floor(py[2] - (rclip + 1.5) * sa);
        int xi = (int)floor(px[2] + (rclip - 1.5) * ca), yi = (int)floor(py[2] - (rclip - 1.5) * sa);
        n_clip_bad += !is_bg(pixel(img, xo, yo)) || is_bg(pixel(img, xi, yi));
    }
    CHECK(n_clip_bad == 0);
    MEASURE("clipped intruder: outline pixels off the circle of radius sqrt(r^2 - (|dy| - h)^2)",
            (double)n_clip_bad, "of 16");
    /* 1.6 cm off the plane it misses the slab (1.6 - 0.5 > 1.5 cm) and is not drawn. */
    fx.x[2][1] = 2.1;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    CHECK(render_context_n_drawn(ctx) == FIX_N - 2);
    CHECK(is_bg(pixel(img, (int)px[2], (int)py[2])));
    fx.x[2][1] = 0.0;
    /* The count is of what is in the picture: a window around sphere 1 alone shows one sphere. */
    opt.x_lo = 1.9, opt.x_hi = 2.1, opt.z_lo = 2.9, opt.z_hi = 3.1;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    CHECK(render_context_n_drawn(ctx) == 1);
    opt.x_lo = opt.x_hi = opt.z_lo = opt.z_hi = 0;

    /* Speed mode with a fixed top of 10 cm/s: sphere 3 at 2.5 cm/s is viridis(0.25). */
    opt.color = RENDER_COLOR_SPEED;
    opt.speed_max = 10.0;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    project_all(ctx, &fx, px, py, rpx);
    double v[3];
    render_colormap_viridis(0.25, v);
    CHECK(centre_dev(img, px[3], py[3], rpx[3], v, "speed 0.25") <= SHADE_TOL);
    render_colormap_viridis(1.0, v);
    CHECK(centre_dev(img, px[1], py[1], rpx[1], v, "speed 1") <= SHADE_TOL);
    /* The colour bar, right of the plot: both ends of viridis appear unshaded. */
    int found_lo = 0, found_hi = 0;
    uint8_t lo8[3], hi8[3];
    render_colormap_viridis(0.0, v);
    for (int c = 0; c < 3; c++)
        lo8[c] = (uint8_t)lround(v[c] * 255);
    render_colormap_viridis(1.0, v);
    for (int c = 0; c < 3; c++)
        hi8[c] = (uint8_t)lround(v[c] * 255);
    for (int y = 0; y < H; y++)
        for (int x = W * 3 / 4; x < W; x++) {
            found_lo |= max_dev(pixel(img, x, y), lo8) <= 1;
            found_hi |= max_dev(pixel(img, x, y), hi8) <= 1;
        }
    CHECK(found_lo && found_hi);
    /* The colour bar says what its top is: "top = A*omega" adds text (the image has no other
     * text-coloured pixels but the caption, the bar's tick labels and the container's walls,
     * which are excluded). */
    int n_dark_plain = 0, n_dark_label = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            n_dark_plain += is_ink(pixel(img, x, y));
    opt.speed_max_label = "A*omega";
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            n_dark_label += is_ink(pixel(img, x, y));
    MEASURE("colour bar: text pixels in the legend without the top's label", (double)n_dark_plain,
            "px");
    MEASURE("colour bar: text pixels in the legend with it", (double)n_dark_label, "px");
    CHECK(n_dark_label > n_dark_plain + 20);
    opt.speed_max_label = NULL;
    /* The colour map itself: ends and monotone lightness (luma) along it. */
    render_colormap_viridis(0.0, v);
    CHECK_ABS(v[0], 0x44 / 255.0, 1e-12);
    render_colormap_viridis(0.5, v);
    CHECK_ABS(v[1], 0x91 / 255.0, 1e-12);
    double prev = -1;
    int monotone = 1;
    for (int i = 0; i <= 100; i++) {
        render_colormap_viridis(i / 100.0, v);
        double luma = 0.2126 * v[0] + 0.7152 * v[1] + 0.0722 * v[2];
        monotone &= luma > prev;
        prev = luma;
    }
    CHECK(monotone);

    /* Perspective: everything behind the slab's front face is drawn, including sphere 4. */
    opt.view = RENDER_VIEW_PERSPECTIVE;
    opt.color = RENDER_COLOR_KIND;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    CHECK(render_context_n_drawn(ctx) == FIX_N);
    double cx, cy;
    CHECK(render_context_project(ctx, fx.x[2], &cx, &cy));
    const uint8_t *pc = pixel(img, (int)cx, (int)cy);
    CHECK(pc[2] > pc[0] + 60); /* the intruder's centre is cyan-ish, seen at an angle */

    /* Errors are reported, never a crash. */
    opt.view = RENDER_VIEW_SECTION;
    fx.frame.x = NULL;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_ERR_ARG);
    CHECK(strstr(render_context_error(ctx), "NULL") != NULL);
    fx.frame.x = &fx.x[0][0];
    fx.frame.speed = NULL;
    opt.color = RENDER_COLOR_SPEED;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_ERR_ARG);
    CHECK(strstr(render_context_error(ctx), "speed") != NULL);
    fx.frame.speed = fx.speed;
    fx.r[1] = -1;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_ERR_ARG);
    CHECK(strstr(render_context_error(ctx), "sphere 1") != NULL);
    fx.r[1] = 0.5;
    struct render_context *bad = (struct render_context *)1;
    CHECK(render_context_create(0, 10, NULL, &bad, &msg) == RENDER_ERR_ARG && !bad);
    CHECK(render_context_create(20000, 10, NULL, &bad, &msg) == RENDER_ERR_ARG);
    CHECK(render_context_create(10, 10, "/nonexistent/font.ttf", &bad, &msg) == RENDER_ERR_FONT);
    CHECK(strstr(msg.message, "/nonexistent/font.ttf") != NULL);
    render_context_free(NULL);

    /* An empty frame is just the container; odd and extreme sizes work. */
    fx.frame.n = 0;
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK && render_context_n_drawn(ctx) == 0);
    fx.frame.n = FIX_N;
    struct render_context *odd = NULL;
    CHECK(render_context_create(333, 77, NULL, &odd, &msg) == RENDER_OK);
    CHECK(odd && render_context_draw(odd, &fx.frame, &opt) == RENDER_OK);
    render_context_free(odd);
    odd = NULL;
    CHECK(render_context_create(16384, 2, NULL, &odd, &msg) == RENDER_OK);
    CHECK(odd && render_context_draw(odd, &fx.frame, &opt) == RENDER_OK);
    render_context_free(odd);

    /* Two contexts of different sizes live side by side. */
    struct render_context *tiny = NULL;
    CHECK(render_context_create(1, 1, NULL, &tiny, &msg) == RENDER_OK);
    opt.color = RENDER_COLOR_KIND;
    CHECK(tiny && render_context_draw(tiny, &fx.frame, &opt) == RENDER_OK);
    CHECK(render_context_draw(ctx, &fx.frame, &opt) == RENDER_OK);
    render_context_free(tiny);
    free(first);
    render_context_free(ctx);
    return test_exit();
}
