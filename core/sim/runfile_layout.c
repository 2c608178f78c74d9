/* SPDX-License-Identifier: MIT
 * The run file's layout as JSON, from runfile_layout.h's names and the observables table: what
 * `regolith info --layout` prints and what the Python package reads (layout.json, generated at
 * build time and installed beside it), so that the layout is spelled in one place. */
#include <stdarg.h>
#include <stdio.h>

#include "dem_runfile.h"
#include "runfile_layout.h"

struct out {
    char *buf;
    size_t len, used;
};

__attribute__((format(printf, 2, 3))) static void put(struct out *o, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(o->used < o->len ? o->buf + o->used : NULL,
                      o->used < o->len ? o->len - o->used : 0, fmt, ap);
    va_end(ap);
    if (n > 0)
        o->used += (size_t)n;
}

size_t dem_runfile_layout_json(char *buf, size_t len)
{
    struct out o = {buf, buf ? len : 0, 0};
    put(&o, "{\n  \"format\": \"regolith run file (H5MD 1.1)\",\n");
    put(&o,
        "  \"groups\": {\"h5md\": \"%s\", \"author\": \"%s/%s\", \"creator\": \"%s/%s\", "
        "\"provenance\": \"%s\", \"particles\": \"%s/%s\", \"observables\": \"%s\", "
        "\"parameters\": \"%s\", \"summary\": \"%s\", \"bed\": \"%s\", \"xdmf\": \"%s\"},\n",
        RF_H5MD, RF_H5MD, RF_AUTHOR, RF_H5MD, RF_CREATOR, RF_PROVENANCE, RF_PARTICLES, RF_ALL,
        RF_OBSERVABLES, RF_PARAMETERS, RF_SUMMARY, RF_BED, RF_XDMF);
    put(&o, "  \"attributes\": {\"name\": \"%s\", \"unit\": \"%s\"},\n", RF_NAME, RF_UNIT);
    put(&o, "  \"element\": {\"step\": \"%s\", \"time\": \"%s\", \"value\": \"%s\"},\n", RF_STEP,
        RF_TIME, RF_VALUE);
    put(&o,
        "  \"per_particle\": {\"id\": \"%s\", \"species\": \"%s\", \"radius\": \"%s\", "
        "\"mass\": \"%s\", \"layer\": \"%s\"},\n",
        RF_ID, RF_SPECIES, RF_RADIUS, RF_MASS, RF_LAYER);
    put(&o, "  \"elements\": {");
    for (int e = 0; e < DEM_RUNFILE_N_ELEMENTS; e++)
        put(&o, "%s\"%s\": {\"name\": \"%s\", \"unit\": \"%s\"}", e ? ", " : "",
            rf_elements[e].name, rf_elements[e].name, rf_elements[e].unit);
    put(&o, "},\n  \"parameters_scene\": \"%s\",\n  \"observables\": [", RF_SCENE_INI);
    for (size_t i = 0; i <= DEM_N_OBSERVABLES; i++) {
        const struct dem_observable_desc *d =
            i < DEM_N_OBSERVABLES ? &dem_observables[i] : &dem_observable_local_surface;
        put(&o, "%s{\"name\": \"%s\", \"unit\": %s%s%s}", i ? ", " : "", d->name,
            d->unit ? "\"" : "", d->unit ? d->unit : "null", d->unit ? "\"" : "");
    }
    put(&o, "],\n  \"summary_attributes\": [");
    for (size_t i = 0; i < RF_N_SUMMARY; i++)
        put(&o, "%s\"%s\"", i ? ", " : "", rf_summary[i].name);
    put(&o, "]\n}\n");
    if (buf && len)
        buf[o.used < len ? o.used : len - 1] = '\0';
    return o.used + 1;
}
