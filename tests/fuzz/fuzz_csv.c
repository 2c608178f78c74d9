/* SPDX-License-Identifier: MIT
 * Fuzz harness: the CSV table readers of seismic/ (bodies, disruption thresholds, rise
 * estimates) on one input. The bytes are handed over as an in-memory file (memfd), so the
 * harness needs no temporary file. */
#define _GNU_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "seismic.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    int fd = memfd_create("fuzz.csv", 0);
    if (fd < 0)
        return 0;
    size_t off = 0;
    while (off < size) {
        ssize_t n = write(fd, data + off, size - off);
        if (n <= 0)
            break;
        off += (size_t)n;
    }
    char path[64];
    snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    struct dem_error err = {0};
    struct seismic_bodies bodies;
    memset(&bodies, 0, sizeof bodies);
    if (seismic_bodies_load(&bodies, path, &err) == SEISMIC_OK) {
        const struct seismic_body *b;
        (void)seismic_bodies_find(&bodies, "x", &b, &err);
    }
    seismic_bodies_free(&bodies);
    struct seismic_threshold_sets sets;
    memset(&sets, 0, sizeof sets);
    if (seismic_threshold_sets_load(&sets, path, &err) == SEISMIC_OK) {
        const struct seismic_threshold_set *set;
        (void)seismic_threshold_sets_find(&sets, NULL, &set, &err);
    }
    seismic_threshold_sets_free(&sets);
    struct seismic_rise_cases cases;
    memset(&cases, 0, sizeof cases);
    (void)seismic_rise_cases_load(&cases, path, &err);
    seismic_rise_cases_free(&cases);
    close(fd);
    return 0;
}
