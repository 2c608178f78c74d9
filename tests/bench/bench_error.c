/* SPDX-License-Identifier: MIT
 * Run time against error, and the stability stress table (filled in below). */
#include <stdio.h>

#include "bench.h"

int bench_error_table(const char *bed_path, const char *png, int quick)
{
    (void)bed_path;
    (void)png;
    (void)quick;
    return 0;
}

int bench_stress_table(const char *bed_path)
{
    (void)bed_path;
    return 0;
}
