/* SPDX-License-Identifier: MIT
 * Fuzz harness: the `--body key=val,...` parser (seismic_body_parse) and, for a body it
 * accepts, validation and every derived quantity. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "seismic.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *spec = malloc(size + 1);
    if (!spec)
        return 0;
    memcpy(spec, data, size);
    spec[size] = 0;
    struct seismic_body b;
    struct dem_error err = {0};
    if (seismic_body_parse(spec, &b, &err) == SEISMIC_OK &&
        seismic_body_validate(&b, &err) == SEISMIC_OK) {
        volatile double sink = seismic_body_radius(&b) + seismic_body_volume(&b) +
                               seismic_body_gravity(&b) + seismic_body_escape_speed(&b) +
                               seismic_body_shortest_semiaxis(&b);
        (void)sink;
    }
    free(spec);
    return 0;
}
