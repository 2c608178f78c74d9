/* SPDX-License-Identifier: MIT
 * The three plots of the scaling pipeline are written as PNGs and are not trivial: each file is
 * decoded (libpng) and must have the requested size, a share of drawn (non-white) pixels between
 * 0.5 % and 50 %, and pixels in the colours of what it must show (each run's curve; the fitted
 * law and the √ line; the fitted line and the ṽ_c band). Bad input is refused before PLplot is
 * called. Files go to argv[1] (the build directory) for a look. Exit 77 if PLplot cannot plot. */
#include <stdlib.h>
#include <string.h>

#include <png.h>
#include <plplotP.h> /* plexit(), exported by libplplot but declared only in its private header */

#include "scaling.h"
#include "test.h"

#define TWO_PI 6.283185307179586476925286766559

struct image {
    unsigned w, h;
    unsigned char *rgb;
};

static int load(const char *path, struct image *im)
{
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        return 0;
    img.format = PNG_FORMAT_RGB;
    im->rgb = malloc(PNG_IMAGE_SIZE(img));
    if (!im->rgb || !png_image_finish_read(&img, NULL, im->rgb, 0, NULL)) {
        free(im->rgb);
        png_image_free(&img);
        return 0;
    }
    im->w = img.width;
    im->h = img.height;
    return 1;
}

/* Pixels within tol of (r, g, b) per channel. */
static size_t count_colour(const struct image *im, int r, int g, int b, int tol)
{
    size_t n = 0;
    for (size_t i = 0; i < (size_t)im->w * im->h; i++) {
        const unsigned char *p = im->rgb + 3 * i;
        n += abs(p[0] - r) <= tol && abs(p[1] - g) <= tol && abs(p[2] - b) <= tol;
    }
    return n;
}

static double drawn_fraction(const struct image *im)
{
    size_t white = count_colour(im, 255, 255, 255, 3);
    return 1.0 - (double)white / ((double)im->w * im->h);
}

static char path_[3][512];

static void test_heights(const char *dir)
{
    enum { N = 1501 };
    static double cyc[3][N], zl[3][N], zs[3][N];
    const char *label[3] = {"Earth", "Moon", "Itokawa"};
    struct scaling_plot_curve curves[3];
    for (int c = 0; c < 3; c++) {
        for (int i = 0; i < N; i++) {
            double k = i / 10.0;
            cyc[c][i] = k;
            zs[c][i] = 10.5 - 0.004 * k;
            zl[c][i] = 1.5 + 25.0 / (1 + exp(-(k - 60 - 15 * c) / 8)) + 0.8 * sin(TWO_PI * k);
        }
        curves[c] = (struct scaling_plot_curve){label[c], N, cyc[c], zl[c], zs[c]};
    }
    snprintf(path_[0], sizeof path_[0], "%s/scaling_plot_heights.png", dir);
    remove(path_[0]);
    struct dem_error err = {0};
    enum scaling_status rc = scaling_plot_heights(path_[0], 0, 0, curves, 3, &err);
    CHECK(rc == SCALING_OK);
    if (rc)
        fprintf(stderr, "  %s\n", err.message);
    struct image im;
    CHECK(load(path_[0], &im));
    if (!im.rgb)
        return;
    CHECK(im.w == 1000 && im.h == 750);
    double f = drawn_fraction(&im);
    MEASURE("heights plot: drawn fraction", f, "");
    CHECK(f > 0.005 && f < 0.5);
    size_t blue = count_colour(&im, 31, 119, 180, 40), red = count_colour(&im, 214, 39, 40, 40),
           green = count_colour(&im, 44, 160, 44, 40);
    MEASURE("heights plot: pixels of curve 1, 2, 3 (min)", fmin(blue, fmin(red, green)), "px");
    CHECK(blue > 500 && red > 500 && green > 500);
    free(im.rgb);
}

static void test_speed_gravity(const char *dir)
{
    const double a[6] = {980, 162, 28, 6.5, 0.59, 0.0086};
    double v[6], s[6];
    for (int i = 0; i < 6; i++) {
        v[i] = 0.1 * pow(a[i], 0.5) * (1 + 0.04 * sin(3.0 * i));
        s[i] = 0.05 * v[i];
    }
    struct scaling_power_law law;
    CHECK(scaling_fit_power_law(a, v, s, 6, 1.0, &law, NULL) == SCALING_OK);
    snprintf(path_[1], sizeof path_[1], "%s/scaling_plot_speed_gravity.png", dir);
    remove(path_[1]);
    struct dem_error err = {0};
    enum scaling_status rc = scaling_plot_speed_gravity(path_[1], 800, 600, a, v, s, 6, &law, &err);
    CHECK(rc == SCALING_OK);
    if (rc)
        fprintf(stderr, "  %s\n", err.message);
    struct image im;
    CHECK(load(path_[1], &im));
    if (!im.rgb)
        return;
    CHECK(im.w == 800 && im.h == 600);
    double f = drawn_fraction(&im);
    MEASURE("gravity plot: drawn fraction", f, "");
    CHECK(f > 0.005 && f < 0.5);
    size_t fit = count_colour(&im, 214, 39, 40, 40), sq = count_colour(&im, 44, 160, 44, 40),
           pts = count_colour(&im, 31, 119, 180, 40);
    MEASURE("gravity plot: pixels of the fitted law", fit, "px");
    MEASURE("gravity plot: pixels of the sqrt line", sq, "px");
    MEASURE("gravity plot: pixels of the points", pts, "px");
    CHECK(fit > 300 && sq > 100 && pts > 100);
    free(im.rgb);
    /* Without a law: points and reference lines only. */
    CHECK(scaling_plot_speed_gravity(path_[1], 800, 600, a, v, NULL, 6, NULL, &err) == SCALING_OK);
    /* and with it again, for the file left to look at */
    CHECK(scaling_plot_speed_gravity(path_[1], 800, 600, a, v, s, 6, &law, &err) == SCALING_OK);
}

static void test_speed_vosc(const char *dir)
{
    double x[7], y[7], s[7];
    for (int i = 0; i < 7; i++) {
        x[i] = 1.5 + 0.5 * i;
        s[i] = 0.04 + 0.02 * x[i];
        y[i] = 0.8 * (x[i] - 1.0) + 0.5 * s[i] * sin(2.0 * i + 1);
    }
    struct scaling_crossing cr;
    CHECK(scaling_fit_crossing(x, y, s, 7, &cr, NULL) == SCALING_OK);
    snprintf(path_[2], sizeof path_[2], "%s/scaling_plot_speed_vosc.png", dir);
    remove(path_[2]);
    struct dem_error err = {0};
    enum scaling_status rc = scaling_plot_speed_vosc(path_[2], 0, 0, x, y, s, 7, &cr, &err);
    CHECK(rc == SCALING_OK);
    if (rc)
        fprintf(stderr, "  %s\n", err.message);
    struct image im;
    CHECK(load(path_[2], &im));
    if (!im.rgb)
        return;
    double f = drawn_fraction(&im);
    MEASURE("v_osc plot: drawn fraction", f, "");
    CHECK(f > 0.005 && f < 0.5);
    /* orange at alpha 0.3 over white: (255, 228, 178) */
    size_t band = count_colour(&im, 255, 228, 178, 12), fit = count_colour(&im, 214, 39, 40, 40);
    MEASURE("v_osc plot: band pixels", band, "px");
    CHECK(band > 2000 && fit > 300);
    free(im.rgb);
}

static void test_refusals(const char *dir)
{
    double x[3] = {1, 2, 3}, y[3] = {1, 2, 3}, bad[3] = {1, NAN, 3}, zero[3] = {1, 0, 3};
    struct dem_error err = {0};
    char p[512];
    snprintf(p, sizeof p, "%s/scaling_plot_refused.png", dir);
    CHECK(scaling_plot_speed_vosc("/nonexistent-dir/x.png", 0, 0, x, y, NULL, 3, NULL, &err) ==
          SCALING_ERR_IO);
    CHECK(strstr(err.message, "/nonexistent-dir/x.png") != NULL);
    CHECK(scaling_plot_speed_vosc(p, 0, 0, x, bad, NULL, 3, NULL, &err) == SCALING_ERR_INVALID);
    CHECK(scaling_plot_speed_gravity(p, 0, 0, x, zero, NULL, 3, NULL, &err) == SCALING_ERR_DOMAIN);
    CHECK(scaling_plot_speed_gravity(p, 0, 0, x, y, NULL, 0, NULL, &err) == SCALING_ERR_TOO_FEW);
    CHECK(scaling_plot_speed_vosc(p, 50, 40, x, y, NULL, 3, NULL, &err) == SCALING_ERR_INVALID);
    CHECK(scaling_plot_speed_vosc(NULL, 0, 0, x, y, NULL, 3, NULL, &err) == SCALING_ERR_NULL);
    struct scaling_plot_curve c = {"x", 3, x, bad, NULL};
    CHECK(scaling_plot_heights(p, 0, 0, &c, 1, &err) == SCALING_ERR_INVALID);
    CHECK(scaling_plot_heights(p, 0, 0, &c, 0, &err) == SCALING_ERR_INVALID);
    c.n = 1;
    CHECK(scaling_plot_heights(p, 0, 0, &c, 1, &err) == SCALING_ERR_TOO_FEW);
    remove(p);
}

/* scaling_plot_guard, the program's one PLplot error handler: plexit() (which would exit the
 * process) comes back as 1 with its message, the rest of draw is not run, and the next guarded
 * call works. */
static void boom(void *c)
{
    (*(int *)c)++;
    plexit("boom from test_plot");
    (*(int *)c)++;
}

static void calm(void *c) { (*(int *)c) = 7; }

static void test_guard(void)
{
    int n = 0;
    struct dem_error msg = {0};
    CHECK(scaling_plot_guard(boom, &n, &msg) == 1);
    CHECK(n == 1 && strstr(msg.message, "boom from test_plot") != NULL);
    n = 0;
    CHECK(scaling_plot_guard(calm, &n, &msg) == 0 && n == 7 && msg.message[0] == '\0' &&
          msg.status == 0);
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : ".";
    if (!scaling_plot_available()) {
        double x[3] = {1, 2, 3};
        struct dem_error err = {0};
        CHECK(scaling_plot_speed_vosc("/tmp/x.png", 0, 0, x, x, NULL, 3, NULL, &err) ==
              SCALING_ERR_UNSUPPORTED);
        printf("PLplot with the pngcairo driver is not available: skipped\n");
        return 77;
    }
    test_heights(dir);
    test_speed_gravity(dir);
    test_speed_vosc(dir);
    test_refusals(dir);
    test_guard(); /* last: it leaves PLplot after a plexit */
    for (int i = 0; i < 3; i++)
        printf("wrote %s\n", path_[i]);
    return test_exit();
}
