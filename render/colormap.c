/* SPDX-License-Identifier: MIT
 * render/colormap.c: the viridis perceptual colour map (S. van der Walt and N. Smith, 2015,
 * released CC0), tabulated at eleven evenly spaced points (the published sRGB values #440154,
 * #482475, #414487, #355f8d, #2a788e, #21918c, #22a884, #44bf70, #7ad151, #bddf26, #fde725) and
 * interpolated linearly in sRGB between them. Lightness rises monotonically along the table, so
 * a faster sphere always looks brighter. */
#include <math.h>

#include "render_internal.h"

static const unsigned char viridis_table[11][3] = {
    {0x44, 0x01, 0x54}, {0x48, 0x24, 0x75}, {0x41, 0x44, 0x87}, {0x35, 0x5f, 0x8d},
    {0x2a, 0x78, 0x8e}, {0x21, 0x91, 0x8c}, {0x22, 0xa8, 0x84}, {0x44, 0xbf, 0x70},
    {0x7a, 0xd1, 0x51}, {0xbd, 0xdf, 0x26}, {0xfd, 0xe7, 0x25},
};

void render_colormap_viridis(double s, double rgb[3])
{
    if (!(s > 0.0)) /* also NaN */
        s = 0.0;
    if (s > 1.0)
        s = 1.0;
    double u = s * 10.0;
    int i = (int)floor(u);
    if (i > 9)
        i = 9;
    double f = u - i;
    for (int c = 0; c < 3; c++)
        rgb[c] = ((1.0 - f) * viridis_table[i][c] + f * viridis_table[i + 1][c]) / 255.0;
}
