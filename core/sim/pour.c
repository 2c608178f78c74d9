/* SPDX-License-Identifier: MIT
 * Pouring a bed (M14 sec. 2.2) and bed files.
 *
 * The intruder starts on the floor at the centre; the small particles are placed without
 * overlap at uniformly random positions between z_min and z_max above the floor (M14: 10-130
 * cm) inside the container, from a seeded GSL mt19937 stream (diameters Gaussian when
 * diameter_sigma > 0, cut at +-4 sigma), and fall under gravity until the rms speed of the
 * particles drops below rest_speed (after at least one free-fall time from z_max). The bed is
 * then cut into equal horizontal layers by height for the mixing tags (M14: 11 layers).
 * Bed depth is 2 x the median small-particle height, M14's definition (sec. 3.3).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_randist.h>

#include "sim_internal.h"
#include "h5io.h"

/* Is (x, y, z) with radius r inside the container (touching no wall)? */
static int inside(const struct dem_scene *s, const double *x, double r)
{
    if (x[2] - r < 0)
        return 0;
    double rho = sqrt(x[0] * x[0] + x[1] * x[1]);
    switch (s->container.kind) {
    case DEM_CONTAINER_CYLINDER:
        return rho + r < s->container.radius;
    case DEM_CONTAINER_BOX:
        return fabs(x[0]) + r < 0.5 * s->container.size_x &&
               fabs(x[1]) + r < 0.5 * s->container.size_y;
    case DEM_CONTAINER_BOWL: {
        double rb = s->container.bowl_radius, cap = s->container.bowl_cap;
        double rim = cap < rb ? sqrt(rb * rb - fmax(cap, 0) * fmax(cap, 0)) : rb;
        if (rho + r >= rim)
            return 0;
        double dz = x[2] - rb;
        if (dz < cap) /* below the rim: inside the sphere */
            return sqrt(rho * rho + dz * dz) + r < rb;
        return 1;
    }
    case DEM_CONTAINER_FLOOR:
        return fabs(x[0]) + r < 0.5 * s->container.size_x &&
               fabs(x[1]) + r < 0.5 * s->container.size_y;
    }
    return 0;
}

static void footprint(const struct dem_scene *s, double *hx, double *hy)
{
    switch (s->container.kind) {
    case DEM_CONTAINER_CYLINDER:
        *hx = *hy = s->container.radius;
        return;
    case DEM_CONTAINER_BOWL:
        *hx = *hy = s->container.bowl_radius;
        return;
    default:
        *hx = 0.5 * s->container.size_x;
        *hy = 0.5 * s->container.size_y;
    }
}

/* A uniform grid over the pour region for overlap checks while placing. */
struct place_grid {
    double lo[3], cell;
    int n[3];
    int *head, *next;
};

static int cell_of(const struct place_grid *g, const double *x, int c[3])
{
    for (int k = 0; k < 3; k++) {
        c[k] = (int)floor((x[k] - g->lo[k]) / g->cell);
        if (c[k] < 0)
            c[k] = 0;
        if (c[k] >= g->n[k])
            c[k] = g->n[k] - 1;
    }
    return (c[2] * g->n[1] + c[1]) * g->n[0] + c[0];
}

static int overlaps(const struct place_grid *g, double (*pos)[4], const double *x, double r)
{
    int c[3];
    cell_of(g, x, c);
    for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                int cc[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
                if (cc[0] < 0 || cc[1] < 0 || cc[2] < 0 || cc[0] >= g->n[0] ||
                    cc[1] >= g->n[1] || cc[2] >= g->n[2])
                    continue;
                for (int j = g->head[(cc[2] * g->n[1] + cc[1]) * g->n[0] + cc[0]]; j >= 0;
                     j = g->next[j]) {
                    double d[3] = {pos[j][0] - x[0], pos[j][1] - x[1], pos[j][2] - x[2]};
                    double rr = pos[j][3] + r;
                    if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < rr * rr)
                        return 1;
                }
            }
    return 0;
}

static double median_inplace(double *a, size_t n);

void dem_bed_depth(const struct dem_world *w, double *depth, double *surface)
{
    const struct dem_particles *p = &w->p;
    double floor_z = w->cfg.n_walls ? w->wall_off[0][2] : 0;
    double *z = malloc((p->n ? p->n : 1) * sizeof *z);
    size_t m = 0;
    double top = 0;
    for (size_t i = 0; i < p->n; i++)
        if (!(p->tags[i] & DEM_TAG_INTRUDER)) {
            z[m++] = p->x[i][2] - floor_z;
            top = fmax(top, p->x[i][2] - floor_z + p->x[i][3]);
        }
    *depth = m && z ? 2 * median_inplace(z, m) : 0;
    *surface = top;
    free(z);
}

/* Quickselect median (averaging the two middle values for even n); reorders a. */
static double select_k(double *a, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        double pivot = a[lo + (hi - lo) / 2];
        size_t i = lo, j = hi;
        while (i <= j) {
            while (a[i] < pivot)
                i++;
            while (a[j] > pivot)
                j--;
            if (i <= j) {
                double t = a[i];
                a[i] = a[j];
                a[j] = t;
                i++;
                if (j == 0)
                    break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            return a[k];
    }
    return a[k];
}

static double median_inplace(double *a, size_t n)
{
    double hi = select_k(a, n, n / 2);
    if (n % 2)
        return hi;
    double lo = -INFINITY;
    for (size_t i = 0; i < n / 2; i++)
        lo = fmax(lo, a[i]);
    return 0.5 * (lo + hi);
}

double dem_median(double *a, size_t n)
{
    return n ? median_inplace(a, n) : NAN;
}

static void assign_layers(struct dem_world *w, uint64_t n_layers)
{
    struct dem_particles *p = &w->p;
    double floor_z = w->cfg.n_walls ? w->wall_off[0][2] : 0, top = 0;
    for (size_t i = 0; i < p->n; i++)
        if (!(p->tags[i] & DEM_TAG_INTRUDER))
            top = fmax(top, p->x[i][2] - floor_z + p->x[i][3]);
    for (size_t i = 0; i < p->n; i++) {
        if (p->tags[i] & DEM_TAG_INTRUDER) {
            p->layer[i] = -1;
            continue;
        }
        double u = (p->x[i][2] - floor_z) / top;
        int64_t l = (int64_t)floor(u * (double)n_layers);
        p->layer[i] = (int32_t)(l < 0 ? 0 : (l >= (int64_t)n_layers ? (int64_t)n_layers - 1 : l));
    }
}

enum dem_status dem_pour(const struct dem_scene *s, const struct dem_scene_derived *d,
                         uint64_t seed, dem_progress_fn fn, void *ctx, struct dem_world **out,
                         struct dem_error *err)
{
    *out = NULL;
    const double a_g = d->a_g;
    struct dem_config cfg;
    enum dem_status st = dem_scene_derived_check(s, d, err);
    if (st || (st = dem_scene_config(s, d, &cfg, err)))
        return st;
    /* pour under steady gravity: the scene's vector, or |g| downwards for the other laws */
    if (s->gravity.kind != DEM_SCENE_GRAVITY_VECTOR) {
        memset(&cfg.gravity, 0, sizeof cfg.gravity);
        cfg.gravity.kind = DEM_GRAVITY_CONSTANT;
        cfg.gravity.g[2] = -a_g;
    }
    size_t n = (size_t)s->particles.count + (size_t)s->intruder.count;
    struct dem_world *w = dem_world_create(n);
    double (*pos)[4] = malloc(n * sizeof *pos);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    struct place_grid g = {0};
    if (!w || !pos || !rng)
        goto nomem;
    gsl_rng_set(rng, (unsigned long)seed);
    if ((st = dem_world_configure(w, &cfg))) {
        dem_error_set(err, st, "%s", dem_world_error(w));
        goto fail;
    }
    double hx, hy;
    footprint(s, &hx, &hy);
    double ds = s->particles.diameter, dmax = ds + 4 * s->particles.diameter_sigma;
    double dl = s->intruder.count ? s->intruder.diameter : 0;
    g.cell = fmax(dmax, dl);
    g.lo[0] = -hx;
    g.lo[1] = -hy;
    g.lo[2] = 0;
    double nd[3] = {ceil(2 * hx / g.cell) + 1, ceil(2 * hy / g.cell) + 1,
                    ceil((s->pour.z_max + g.cell) / g.cell) + 1};
    if (!(nd[0] * nd[1] * nd[2] <= DEM_POUR_MAX_CELLS)) { /* dem_scene_validate refuses it too */
        dem_error_set(
            err, DEM_ERR_INVALID,
            "[container] / [pour] z_max: the pour's grid would need %.3g cells of %g cm; at "
            "most %d",
            nd[0] * nd[1] * nd[2], g.cell, DEM_POUR_MAX_CELLS);
        st = DEM_ERR_INVALID;
        goto fail;
    }
    g.n[0] = (int)nd[0];
    g.n[1] = (int)nd[1];
    g.n[2] = (int)nd[2];
    size_t n_cells = (size_t)g.n[0] * g.n[1] * g.n[2];
    g.head = malloc(n_cells * sizeof *g.head);
    g.next = malloc(n * sizeof *g.next);
    if (!g.head || !g.next)
        goto nomem;
    for (size_t c = 0; c < n_cells; c++)
        g.head[c] = -1;
    size_t placed = 0;
    if (s->intruder.count) {
        double r = 0.5 * dl, m = 4.0 / 3.0 * M_PI * r * r * r * s->intruder.density;
        struct dem_particle q = {.x = {0, 0, r}, .radius = r, .mass = m, .material = 0,
                                 .tags = DEM_TAG_INTRUDER, .layer = -1};
        if ((st = dem_world_add_particle(w, &q)))
            goto world_err;
        memcpy(pos[0], (double[4]){0, 0, r, r}, sizeof pos[0]);
        int c[3];
        int ci = cell_of(&g, pos[0], c);
        g.next[0] = g.head[ci];
        g.head[ci] = 0;
        placed = 1;
    }
    for (uint64_t k = 0; k < s->particles.count; k++) {
        double dia = ds;
        if (s->particles.diameter_sigma > 0)
            do
                dia = ds + gsl_ran_gaussian(rng, s->particles.diameter_sigma);
            while (fabs(dia - ds) > 4 * s->particles.diameter_sigma);
        double r = 0.5 * dia, x[3];
        int ok = 0;
        for (int tries = 0; tries < 100000 && !ok; tries++) {
            x[0] = (2 * gsl_rng_uniform(rng) - 1) * hx;
            x[1] = (2 * gsl_rng_uniform(rng) - 1) * hy;
            x[2] = s->pour.z_min + (s->pour.z_max - s->pour.z_min) * gsl_rng_uniform(rng);
            ok = inside(s, x, r) && !overlaps(&g, pos, x, r);
        }
        if (!ok) {
            dem_error_set(err, DEM_ERR_INVALID,
                          "[pour]: could not place particle %llu of %llu without overlap between "
                          "z_min = %g and z_max = %g cm; raise z_max",
                          (unsigned long long)k + 1, (unsigned long long)s->particles.count,
                          s->pour.z_min, s->pour.z_max);
            st = DEM_ERR_INVALID;
            goto fail;
        }
        double m = 4.0 / 3.0 * M_PI * r * r * r * s->particles.density;
        struct dem_particle q = {.x = {x[0], x[1], x[2]}, .radius = r, .mass = m, .material = 0,
                                 .layer = -1};
        if ((st = dem_world_add_particle(w, &q)))
            goto world_err;
        memcpy(pos[placed], (double[4]){x[0], x[1], x[2], r}, sizeof pos[0]);
        int c[3];
        int ci = cell_of(&g, pos[placed], c);
        g.next[placed] = g.head[ci];
        g.head[ci] = (int)placed;
        placed++;
    }
    free(g.head);
    free(g.next);
    g.head = NULL;
    g.next = NULL;
    gsl_rng_free(rng);
    rng = NULL;
    free(pos);
    pos = NULL;
    if ((st = dem_world_start(w, 0.0)))
        goto world_err;
    double t_fall = sqrt(2 * s->pour.z_max / a_g);
    double rest = s->pour.rest_speed > 0 ? s->pour.rest_speed : 0.01 * sqrt(a_g * ds);
    double t_max = s->pour.max_time > 0 ? s->pour.max_time : 10 * t_fall;
    uint64_t check = 1000;
    double wall0 = dem_monotonic_seconds(), v_rms = INFINITY;
    for (;;) {
        if ((st = dem_world_advance(w, check)))
            goto world_err;
        double t = dem_world_time(w), v2 = 0;
        struct dem_particles_view v = dem_world_particles(w);
        for (size_t i = 0; i < v.n; i++)
            v2 += v.v[i][0] * v.v[i][0] + v.v[i][1] * v.v[i][1] + v.v[i][2] * v.v[i][2];
        v_rms = sqrt(v2 / (double)v.n);
        if (fn) {
            double wall = dem_monotonic_seconds() - wall0;
            struct dem_progress pr = {
                .phase = "pour", .time = t, .fraction = fmin(1, t / t_max),
                .rate = wall > 0 ? (double)v.n * (double)dem_world_step_count(w) / wall : 0,
                .eta = NAN, .intruder_z = s->intruder.count ? v.x[0][2] : NAN, .v_rms = v_rms,
                .rise_cycle = NAN, .step = dem_world_step_count(w)};
            if (fn(ctx, &pr)) {
                dem_error_set(err, DEM_INTERRUPTED, "pour interrupted at t = %.4g s", t);
                st = DEM_INTERRUPTED;
                goto fail;
            }
        }
        if (t > t_fall && v_rms < rest)
            break;
        if (t > t_max) {
            dem_error_set(err, DEM_ERR_UNSTABLE,
                          "[pour] max_time: the bed did not come to rest within %.4g s (rms speed "
                          "%.4g cm/s, rest_speed %.4g cm/s)",
                          t_max, v_rms, rest);
            st = DEM_ERR_UNSTABLE;
            goto fail;
        }
    }
    assign_layers(w, s->pour.n_layers);
    *out = w;
    return DEM_OK;
nomem:
    dem_error_set(err, DEM_ERR_NOMEM, "pour: out of memory for %zu particles", n);
    st = DEM_ERR_NOMEM;
    goto fail;
world_err:
    dem_error_set(err, st, "%s", dem_world_error(w));
fail:
    free(g.head);
    free(g.next);
    if (rng)
        gsl_rng_free(rng);
    free(pos);
    dem_world_free(w);
    return st;
}

/* ---------------------------------------------------------------------- bed files ----- */

enum dem_status dem_bed_write(const char *path, const struct dem_world *w,
                              const struct dem_scene *s, const struct dem_scene_derived *d,
                              uint64_t seed, struct dem_error *err)
{
    h5io_quiet();
    char tmp[DEM_PATH_EXT_LEN];
    if (strlen(path) >= DEM_PATH_LEN || dem_format(tmp, sizeof tmp, "%s.tmp", path))
        return dem_error_set(err, DEM_ERR_INVALID, "%.200s...: path too long", path);
    hid_t f = h5io_mem_create(); /* written whole by h5io_mem_commit: a full disk is clean */
    char e[200];
    if (f < 0) {
        return dem_error_set(err, DEM_ERR_IO, "%s: cannot create: %s", tmp, h5io_last_error(e));
    }
    size_t len = dem_scene_format(s, NULL, 0);
    char *text = malloc(len);
    if (!text) {
        H5Fclose(f);
        return DEM_ERR_NOMEM;
    }
    dem_scene_format(s, text, len);
    double depth, surface;
    dem_bed_depth(w, &depth, &surface);
    hid_t g = h5io_group(f, "state");
    enum dem_status st = g >= 0 ? dem_world_save_state(w, g, err) : DEM_ERR_IO;
    int bad = st != DEM_OK || h5io_write_string(f, "scene", text) ||
              h5io_attr_string(f, "kind", "regolith bed") || h5io_provenance(f) ||
              h5io_attr_string(f, "program_version", REGOLITH_VERSION) ||
              h5io_attr(f, "seed", H5T_NATIVE_UINT64, &seed) ||
              h5io_attr(f, "a_g", H5T_NATIVE_DOUBLE, &d->a_g) ||
              h5io_attr(f, "bed_depth", H5T_NATIVE_DOUBLE, &depth) ||
              h5io_attr(f, "bed_surface", H5T_NATIVE_DOUBLE, &surface);
    free(text);
    if (g >= 0)
        H5Gclose(g);
    if (bad) {
        if (st == DEM_OK)
            dem_error_set(err, DEM_ERR_IO, "%s: writing failed: %s", tmp, h5io_last_error(e));
        H5Fclose(f);
        return st ? st : DEM_ERR_IO;
    }
    if (h5io_mem_commit(f, tmp, err))
        return DEM_ERR_IO;
    if (rename(tmp, path)) {
        return dem_error_set(err, DEM_ERR_IO, "%s: cannot rename the finished bed into place",
                             path);
    }
    return DEM_OK;
}

struct cmp_ctx {
    const struct dem_scene *other;
    const char *path;
    struct dem_error *err;
    int mismatch;
};

struct key_value {
    const char *section, *key;
    char value[DEM_TEXT_LEN];
    int found;
};

static int find_cb(void *ctx, const struct dem_scene_key *k)
{
    struct key_value *kv = ctx;
    if (!strcmp(k->section, kv->section) && !strcmp(k->key, kv->key)) {
        snprintf(kv->value, sizeof kv->value, "%s", k->value);
        kv->found = 1;
        return 1;
    }
    return 0;
}

static int compare_cb(void *ctx, const struct dem_scene_key *k)
{
    struct cmp_ctx *c = ctx;
    /* only the keys that define a bed (the scene's descriptor table says which); materials,
     * shaking and gravity act during the run (a run may shake a bed poured with another mu_s) */
    if (!k->defines_bed)
        return 0;
    struct key_value kv = {.section = k->section, .key = k->key};
    dem_scene_each(c->other, find_cb, &kv);
    if (strcmp(kv.value, k->value)) {
        dem_error_set(c->err, DEM_ERR_IO,
                      "%s: the bed was poured with [%s] %s = %s, the scene has %s; pour a new bed",
                      c->path, k->section, k->key, kv.value, k->value);
        c->mismatch = 1;
        return 1;
    }
    return 0;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return (x > y) - (x < y);
}

enum dem_status dem_bed_check_state(const struct dem_world *w, uint64_t n_layers,
                                    struct dem_error *err)
{
    struct dem_particles_view v = dem_world_particles(w);
    double t = dem_world_time(w);
    if (!isfinite(t) || t < 0) {
        return dem_error_set(err, DEM_ERR_FORMAT,
                             "state: the clock reads %g s (must be finite and >= 0)", t);
    }
    for (size_t i = 0; i < v.n; i++) {
        int ok = isfinite(v.mass[i]) && isfinite(v.x[i][3]);
        for (int k = 0; k < 3; k++)
            ok &= isfinite(v.x[i][k]) && fabs(v.x[i][k]) <= DEM_MAX_COORD &&
                  isfinite(v.v[i][k]) && isfinite(v.w[i][k]);
        if (!ok) {
            return dem_error_set(
                err, DEM_ERR_FORMAT,
                "state: particle %zu has a non-finite or absurd position (%g, %g, %g cm; at "
                "most %g), velocity, spin, mass or radius",
                i, v.x[i][0], v.x[i][1], v.x[i][2], DEM_MAX_COORD);
        }
        if (v.layer[i] < -1 || (int64_t)v.layer[i] >= (int64_t)n_layers) {
            return dem_error_set(err, DEM_ERR_FORMAT,
                                 "state: particle %zu has layer tag %d, out of range [-1, %llu]", i,
                                 (int)v.layer[i], (unsigned long long)n_layers - 1);
        }
    }
    uint64_t *ids = malloc((v.n ? v.n : 1) * sizeof *ids);
    if (!ids) {
        return dem_error_set(err, DEM_ERR_NOMEM, "state: out of memory");
    }
    memcpy(ids, v.id, v.n * sizeof *ids);
    qsort(ids, v.n, sizeof *ids, cmp_u64);
    for (size_t i = 1; i < v.n; i++)
        if (ids[i] == ids[i - 1]) {
            dem_error_set(err, DEM_ERR_FORMAT, "state: particle id %llu is used twice",
                          (unsigned long long)ids[i]);
            free(ids);
            return DEM_ERR_FORMAT;
        }
    free(ids);
    return DEM_OK;
}

static enum dem_status bed_read_file(hid_t f, const char *path, const struct dem_scene *s,
                                     const struct dem_scene_derived *d, struct dem_world **out,
                                     struct dem_error *err);

enum dem_status dem_bed_read(const char *path, const struct dem_scene *s,
                             const struct dem_scene_derived *d, struct dem_world **out,
                             struct dem_error *err)
{
    *out = NULL;
    h5io_quiet();
    char e[200];
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        return dem_error_set(err, DEM_ERR_FORMAT, "%s: not a readable HDF5 bed file (%s)", path,
                             h5io_last_error(e));
    }
    return bed_read_file(f, path, s, d, out, err);
}

enum dem_status dem_bed_read_image(const void *image, size_t len, const char *name,
                                   const struct dem_scene *s, const struct dem_scene_derived *d,
                                   struct dem_world **out, struct dem_error *err)
{
    *out = NULL;
    h5io_quiet();
    char e[200];
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    hid_t f = -1;
    if (fapl >= 0 && H5Pset_fapl_core(fapl, 65536, 0) >= 0 &&
        H5Pset_file_image(fapl, (void *)image, len) >= 0)
        f = H5Fopen(name, H5F_ACC_RDONLY, fapl);
    if (fapl >= 0)
        H5Pclose(fapl);
    if (f < 0) {
        return dem_error_set(err, DEM_ERR_FORMAT, "%s: not a readable HDF5 bed file (%s)", name,
                             h5io_last_error(e));
    }
    return bed_read_file(f, name, s, d, out, err);
}

/* dem_bed_read on an open file, which it closes. */
static enum dem_status bed_read_file(hid_t f, const char *path, const struct dem_scene *s,
                                     const struct dem_scene_derived *d, struct dem_world **out,
                                     struct dem_error *err)
{
    const double a_g = d->a_g;
    enum dem_status st = DEM_ERR_FORMAT;
    struct dem_world *w = NULL;
    struct dem_error why = {0}; /* a refused size */
    char *text = h5io_read_string_e(f, "scene", &why);
    double bed_ag = 0;
    char kind[32] = "";
    if (!text || h5io_read_attr_string(f, "kind", kind, sizeof kind) || strcmp(kind, "regolith bed") ||
        h5io_read_attr(f, "a_g", H5T_NATIVE_DOUBLE, &bed_ag)) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: not a regolith bed file (no scene, kind or a_g)",
                      path);
        if (why.message[0])
            dem_error_append(err, DEM_ERR_FORMAT, ": /%s", why.message);
        goto out;
    }
    struct dem_scene bed_scene;
    struct dem_error msg = {0};
    if (dem_scene_load_string(&bed_scene, text, path, &msg)) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: the bed's own scene does not load: %.400s", path,
                      msg.message);
        goto out;
    }
    struct cmp_ctx c = {.other = &bed_scene, .path = path, .err = err};
    dem_scene_each(s, compare_cb, &c);
    if (c.mismatch)
        goto out;
    if (fabs(bed_ag / a_g - 1) > 1e-12) {
        dem_error_set(err, DEM_ERR_FORMAT,
                      "%s: the bed was poured in gravity %g cm s^-2, the scene has %g", path,
                      bed_ag, a_g);
        goto out;
    }
    struct dem_config cfg;
    if ((st = dem_scene_derived_check(s, d, err)) || (st = dem_scene_config(s, d, &cfg, err)))
        goto out;
    if (s->gravity.kind != DEM_SCENE_GRAVITY_VECTOR) {
        /* the state was poured under steady gravity; the run installs its own law */
        memset(&cfg.gravity, 0, sizeof cfg.gravity);
        cfg.gravity.kind = DEM_GRAVITY_CONSTANT;
        cfg.gravity.g[2] = -a_g;
    }
    hid_t g = H5Gopen2(f, "state", H5P_DEFAULT);
    long long n = g >= 0 ? dem_state_particle_count(g) : -1;
    if (n < 0) {
        dem_error_set(err, DEM_ERR_FORMAT, "%s: no particle state in the bed file", path);
        st = DEM_ERR_FORMAT;
        if (g >= 0)
            H5Gclose(g);
        goto out;
    }
    w = dem_world_create((size_t)n);
    if (!w) {
        st = DEM_ERR_NOMEM;
        H5Gclose(g);
        goto out;
    }
    if ((st = dem_world_configure(w, &cfg))) {
        dem_error_set(err, st, "%s", dem_world_error(w));
        H5Gclose(g);
        goto out;
    }
    st = dem_world_load_state(w, g, err);
    H5Gclose(g);
    if (st || (st = dem_bed_check_state(w, bed_scene.pour.n_layers, err))) {
        dem_error_prefix(err, "%s: ", path);
        goto out;
    }
    *out = w;
    w = NULL;
out:
    free(text);
    dem_world_free(w);
    H5Fclose(f);
    return st;
}
