/* SPDX-License-Identifier: MIT
 * png_check: decode PNG files with libpng and say whether each holds a picture.
 * usage: png_check [--min-ink F] [--min-colours N] [--min-size WxH] FILE...
 * For each file prints "measure: FILE: W x H, ink F, colours N", where ink is the fraction of
 * pixels that differ from the top-left (background) pixel and colours counts distinct RGB
 * values (to 4096). Exit 0 when every file decodes and passes the thresholds, 1 otherwise. */
#include <png.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int check(const char *path, double min_ink, unsigned min_colours, unsigned min_w,
                 unsigned min_h)
{
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path)) {
        fprintf(stderr, "%s: cannot decode: %s\n", path, img.message);
        return 1;
    }
    img.format = PNG_FORMAT_RGB;
    size_t size = PNG_IMAGE_SIZE(img);
    unsigned char *px = malloc(size);
    if (!px || !png_image_finish_read(&img, NULL, px, 0, NULL)) {
        fprintf(stderr, "%s: cannot decode: %s\n", path, img.message);
        free(px);
        png_image_free(&img);
        return 1;
    }
    size_t n = (size_t)img.width * img.height, ink = 0;
    unsigned colours = 0;
    enum { CAP = 4096 };
    static uint32_t seen[CAP];
    for (size_t i = 0; i < n; i++) {
        const unsigned char *p = px + 3 * i;
        if (p[0] != px[0] || p[1] != px[1] || p[2] != px[2])
            ink++;
        uint32_t c = (uint32_t)p[0] << 16 | (uint32_t)p[1] << 8 | p[2];
        unsigned k;
        for (k = 0; k < colours && seen[k] != c; k++)
            ;
        if (k == colours && colours < CAP)
            seen[colours++] = c;
    }
    double frac = n ? (double)ink / (double)n : 0.0;
    printf("measure: %s: %u x %u, ink %.4f, colours %u\n", path, img.width, img.height, frac,
           colours);
    int bad = 0;
    if (img.width < min_w || img.height < min_h) {
        fprintf(stderr, "%s: %u x %u is smaller than %u x %u\n", path, img.width, img.height,
                min_w, min_h);
        bad = 1;
    }
    if (frac < min_ink) {
        fprintf(stderr, "%s: looks blank (ink %.4f < %.4f)\n", path, frac, min_ink);
        bad = 1;
    }
    if (colours < min_colours) {
        fprintf(stderr, "%s: only %u colours (< %u)\n", path, colours, min_colours);
        bad = 1;
    }
    free(px);
    png_image_free(&img);
    return bad;
}

int main(int argc, char **argv)
{
    double min_ink = 0.01;
    unsigned min_colours = 2, min_w = 1, min_h = 1;
    int bad = 0, n_files = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--min-ink") && i + 1 < argc)
            min_ink = atof(argv[++i]);
        else if (!strcmp(argv[i], "--min-colours") && i + 1 < argc)
            min_colours = (unsigned)atoi(argv[++i]);
        else if (!strcmp(argv[i], "--min-size") && i + 1 < argc) {
            if (sscanf(argv[++i], "%ux%u", &min_w, &min_h) != 2) {
                fprintf(stderr, "png_check: --min-size needs WxH\n");
                return 2;
            }
        } else {
            bad |= check(argv[i], min_ink, min_colours, min_w, min_h);
            n_files++;
        }
    }
    if (n_files == 0) {
        fprintf(stderr, "usage: png_check [--min-ink F] [--min-colours N] [--min-size WxH] "
                        "FILE...\n");
        return 2;
    }
    return bad;
}
