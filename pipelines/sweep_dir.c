/* SPDX-License-Identifier: MIT
 * A sweep's output folder. DIR/sweep.tsv (the manifest) lists the plan, its axes, every bed and
 * every run (index, id, point, seed, bed, gravity, planned cost, axis values), so a Slurm task,
 * `sweep status` and `sweep collect` need only DIR; DIR/scenes/ID.ini is each run's and bed's
 * full scene (`regolith run DIR/scenes/ID.ini --bed DIR/beds/BED.h5` reruns it by hand);
 * runs/, beds/, logs/, state/ (ID.running, ID.failed). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "pipeline_util.h"
#include "pipeline_write.h"
#include "sweep_dir.h"

int sw_make_dir(const char *path)
{
    return pipeline_make_dirs(path);
}

int sw_refuse_plan_inside(const char *plan_path, const char *dir, struct dem_error *err)
{
    static const char *const files[] = {"sweep.tsv", "sweep.tsv.tmp", "summary.csv",
                                        "summary.h5", "points.csv", "plot.png", "sweep.sbatch",
                                        "beds.sbatch", "slurm-jobs.txt", "sweep.lock"};
    static const char *const subs[] = {"runs", "beds", "scenes", "logs", "state"};
    enum { NF = sizeof files / sizeof files[0], NS = sizeof subs / sizeof subs[0] };
    static char names[NF + NS][PIPELINE_PATH_EXT];
    const char *in[NF + NS];
    for (size_t i = 0; i < NF + NS; i++) {
        if (dem_format(names[i], sizeof names[i], "%s/%s", dir, i < NF ? files[i] : subs[i - NF])) {
            dem_error_set(err, DEM_ERR_INVALID, "-o %.200s...: path too long", dir);
            return -1;
        }
        in[i] = names[i];
    }
    long hit = pipeline_input_of(plan_path, in, NF);
    char plan_dir[PIPELINE_PATH];
    pipeline_folder_of(plan_path, &plan_dir);
    long sub = hit < 0 ? pipeline_input_of(plan_dir, in + NF, NS) : -1;
    if (hit < 0 && sub < 0)
        return 0;
    dem_error_set(err, DEM_ERR_INVALID,
                  "the plan %s is %s %s, which the sweep writes; keep the plan outside its "
                  "output folder (or give another -o)",
                  plan_path, hit >= 0 ? "the file" : "in the folder",
                  hit >= 0 ? in[hit] : in[NF + sub]);
    return -1;
}

int sw_check_outputs(const char *const *opts, const char *const *outs, size_t n_outs,
                     const char *const *dirs, size_t n_dirs, struct dem_error *err)
{
    static const char *const tables[4] = {"summary.csv", "summary.h5", "points.csv", "sweep.tsv"};
    static char names[4 * SW_MAX_FOLDERS][PIPELINE_PATH_EXT];
    const char *in[4 * SW_MAX_FOLDERS];
    size_t n = 0;
    for (size_t d = 0; d < n_dirs && d < SW_MAX_FOLDERS; d++)
        for (size_t t = 0; t < 4; t++, n++) {
            if (dem_format(names[n], sizeof names[n], "%s/%s", dirs[d], tables[t])) {
                dem_error_set(err, DEM_ERR_INVALID, "%.200s...: path too long", dirs[d]);
                return -1;
            }
            in[n] = names[n];
        }
    for (size_t o = 0; o < n_outs; o++) {
        if (!outs[o])
            continue;
        if (pipeline_check_not_input(opts[o], outs[o], in, n, err))
            return -1;
        for (size_t q = 0; q < o; q++)
            if (outs[q] && pipeline_input_of(outs[o], &outs[q], 1) == 0) {
                dem_error_set(err, DEM_ERR_INVALID, "%s and %s name one file; give each its own",
                              opts[q], opts[o]);
                return -1;
            }
    }
    return 0;
}

int sw_manifest_write(const char *dir, const struct sw_plan *p, const struct sw_expansion *x,
                      struct dem_error *err)
{
    char path[SP_PATH + 32];
    snprintf(path, sizeof path, "%.*s/sweep.tsv", SP_PATH, dir);
    FILE *f = pipeline_tmp_open(path, err);
    if (!f)
        return -1;
    fprintf(f, "# regolith sweep manifest 1\n");
    fprintf(f, "plan\t%s\t%s\t%d\n", p->name, p->path, p->test_size);
    for (size_t a = 0; a < p->n_axes; a++) {
        fprintf(f, "axis\t%s\t", p->axes[a].name);
        for (size_t k = 0; k < p->axes[a].n_keys; k++)
            fprintf(f, "%s%s.%s", k ? "," : "", p->axes[a].section[k], p->axes[a].key[k]);
        fprintf(f, "\n");
    }
    for (size_t b = 0; b < x->n_beds; b++)
        fprintf(f, "bed\t%zu\t%s\t%llu\t%.17g\t%.17g\n", b, x->beds[b].id,
                (unsigned long long)x->beds[b].seed, x->beds[b].a_g, x->beds[b].cost);
    for (size_t i = 0; i < x->n_runs; i++) {
        const struct sw_run *r = &x->runs[i];
        fprintf(f, "run\t%zu\t%s\t%zu\t%llu\t%zu\t%.17g\t%.17g\t%d\t%zu", i, r->id, r->point,
                (unsigned long long)r->seed, r->bed, r->a_g, r->cost, r->rescale, r->seed_index);
        for (size_t a = 0; a < p->n_axes; a++)
            fprintf(f, "\t%s", p->axes[a].values[sw_point_value(p, r->point, a)]);
        fprintf(f, "\n");
    }
    return pipeline_tmp_commit(f, path, err);
}

static char *field(char **s)
{
    char *f = *s;
    if (!f)
        return NULL;
    char *t = strchr(f, '\t');
    if (t) {
        *t = '\0';
        *s = t + 1;
    } else {
        *s = NULL;
    }
    return f;
}

/* A manifest index: digits only, at most max. 0 ok. */
static int index_field(const char *s, uint64_t max, size_t *out)
{
    if (!s || !*s || strspn(s, "0123456789") != strlen(s) || strlen(s) > 19)
        return -1;
    uint64_t v = strtoull(s, NULL, 10);
    if (v > max)
        return -1;
    *out = (size_t)v;
    return 0;
}

/* A run or bed id as sw_hash_id makes them: prefix and 12 lower-case hex digits (it names
 * files: never a '/' or ".."). */
static int id_field(const char *s, char prefix)
{
    return s && s[0] == prefix && strlen(s) == SW_ID - 3 &&
                   strspn(s + 1, "0123456789abcdef") == SW_ID - 4
               ? 0
               : -1;
}

/* What a manifest line must hold beyond its count of fields (issue 24 item 4): ids, indices in
 * range, names and values without control characters or quotes. NULL ok, else the reason. */
static const char *check_run(const struct sw_manifest *m, const char *i, const char *id,
                             const char *pt, const char *si, const char *bed, struct sw_mrun *r)
{
    size_t idx;
    if (index_field(i, SW_MAX_RUNS, &idx) || idx != m->n_runs)
        return "the run index is not the next one";
    if (id_field(id, 'r'))
        return "the run id is not r and 12 hex digits";
    /* a point's runs are consecutive: point <= index */
    if (index_field(pt, idx, &r->point))
        return "the point index is not a whole number up to the run index";
    if (index_field(si, idx, &r->seed_index))
        return "the seed index is not a whole number up to the run index";
    if (index_field(bed, m->n_beds ? m->n_beds - 1 : 0, &r->bed) || !m->n_beds)
        return "the bed index names no bed above";
    return NULL;
}

/* A "bed" line's fields after its kind (s) into m. NULL, or what is wrong with it. */
static const char *read_bed(struct sw_manifest *m, char *s, size_t *cap)
{
    if (m->n_beds == *cap) {
        void *q = realloc(m->beds, (*cap ? 2 * *cap : 64) * sizeof *m->beds);
        if (!q)
            return "out of memory";
        m->beds = q;
        *cap = *cap ? 2 * *cap : 64;
    }
    struct sw_mbed *b = &m->beds[m->n_beds];
    char *i = field(&s), *id = field(&s), *seed = field(&s), *ag = field(&s), *cost = field(&s);
    size_t bi;
    if (!i || !id || !seed || !ag || !cost)
        return "too few fields";
    if (index_field(i, SW_MAX_RUNS, &bi) || bi != m->n_beds || id_field(id, 'b'))
        return "the bed index is not the next one, or its id is not b and 12 hex digits";
    snprintf(b->id, sizeof b->id, "%s", id);
    b->seed = strtoull(seed, NULL, 10);
    b->a_g = strtod(ag, NULL);
    b->cost = strtod(cost, NULL);
    m->n_beds++;
    return NULL;
}

/* A "run" line's fields after its kind (s) into m. NULL, or what is wrong with it. */
static const char *read_run(struct sw_manifest *m, char *s, size_t *cap)
{
    if (m->n_runs == *cap) {
        void *q = realloc(m->runs, (*cap ? 2 * *cap : 64) * sizeof *m->runs);
        if (!q)
            return "out of memory";
        m->runs = q;
        *cap = *cap ? 2 * *cap : 64;
    }
    struct sw_mrun *r = &m->runs[m->n_runs];
    memset(r, 0, sizeof *r);
    char *i = field(&s), *id = field(&s), *pt = field(&s), *seed = field(&s), *bed = field(&s),
         *ag = field(&s), *cost = field(&s), *rs = field(&s), *si = field(&s);
    if (!i || !id || !pt || !seed || !bed || !ag || !cost || !rs || !si)
        return "too few fields";
    const char *why = check_run(m, i, id, pt, si, bed, r);
    if (why)
        return why;
    snprintf(r->id, sizeof r->id, "%s", id);
    r->seed = strtoull(seed, NULL, 10);
    r->a_g = strtod(ag, NULL);
    r->cost = strtod(cost, NULL);
    r->rescale = atoi(rs);
    for (size_t a = 0; a < m->n_axes; a++) {
        char *v = field(&s);
        if (!v || sw_text_bad(v, "\""))
            return v ? "an axis value with a control character or quote" : "fewer values than axes";
        snprintf(r->values[a], SW_VALUE, "%s", v);
    }
    if (r->seed_index + 1 > m->n_seeds)
        m->n_seeds = r->seed_index + 1;
    m->n_runs++;
    return NULL;
}

int sw_manifest_read(const char *dir, struct sw_manifest *m, struct dem_error *err)
{
    memset(m, 0, sizeof *m);
    snprintf(m->dir, sizeof m->dir, "%s", dir);
    char path[SP_PATH + 32];
    snprintf(path, sizeof path, "%s/sweep.tsv", dir);
    FILE *f = fopen(path, "r");
    if (!f) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot read (%s): not a sweep folder?", path,
                      strerror(errno));
        return -2;
    }
    size_t cap_r = 0, cap_b = 0;
    static char line[65536];
    int lineno = 0, bad = 0;
    const char *why = "too few fields or an unknown kind";
    while (fgets(line, sizeof line, f)) {
        lineno++;
        line[strcspn(line, "\n")] = '\0';
        if (line[0] == '#' || !line[0])
            continue;
        char *s = line, *kind = field(&s);
        if (!strcmp(kind, "plan")) {
            char *n = field(&s), *pp = field(&s), *ts = field(&s);
            if (!n || !pp || !ts || !*n || sw_text_bad(n, "\"'/,")) {
                bad = lineno;
                if (n && pp && ts)
                    why = "the plan name is empty or has a control character, quote, '/' or ','";
                break;
            }
            snprintf(m->name, sizeof m->name, "%s", n);
            snprintf(m->plan_path, sizeof m->plan_path, "%s", pp);
            m->test_size = atoi(ts);
        } else if (!strcmp(kind, "axis")) {
            char *n = field(&s), *k = field(&s);
            if (!n || !k || m->n_axes == SW_MAX_AXES || sw_text_bad(n, "\"'") ||
                sw_text_bad(k, "\"' ")) {
                bad = lineno;
                why = "an axis name or key list with a control character, quote or blank, or "
                      "too many axes";
                break;
            }
            snprintf(m->axis_name[m->n_axes], 64, "%s", n);
            snprintf(m->axis_keys[m->n_axes], 512, "%s", k);
            m->n_axes++;
        } else if (!strcmp(kind, "bed") || !strcmp(kind, "run")) {
            const char *w = kind[0] == 'b' ? read_bed(m, s, &cap_b) : read_run(m, s, &cap_r);
            if (w) {
                bad = lineno;
                why = w;
                break;
            }
        } else {
            bad = lineno;
            break;
        }
    }
    fclose(f);
    if (bad || !m->name[0]) {
        if (!bad)
            dem_error_set(err, DEM_ERR_FORMAT, "%s: malformed manifest: no plan line", path);
        else
            dem_error_set(err, DEM_ERR_FORMAT, "%s:%d: malformed manifest line: %s", path, bad,
                          why);
        sw_manifest_free(m);
        return -1;
    }
    for (size_t i = 0; i < m->n_runs; i++)
        if (m->runs[i].point + 1 > m->n_points)
            m->n_points = m->runs[i].point + 1;
    return 0;
}

void sw_manifest_free(struct sw_manifest *m)
{
    free(m->runs);
    free(m->beds);
    m->runs = NULL;
    m->beds = NULL;
}

void sw_paths(const char *dir, const char *id, int bed, struct sw_paths *out)
{
    snprintf(out->scene, sizeof out->scene, "%.900s/scenes/%s.ini", dir, id);
    snprintf(out->out, sizeof out->out, "%.900s/%s/%s.h5", dir, bed ? "beds" : "runs", id);
}

int sw_write_scene(const char *path, const struct dem_scene *s)
{
    size_t need = dem_scene_format(s, NULL, 0);
    char *text = malloc(need);
    if (!text)
        return -1;
    dem_scene_format(s, text, need);
    int same = 0;
    FILE *f = fopen(path, "r");
    if (f) {
        char *old = malloc(need + 1);
        if (old) {
            size_t n = fread(old, 1, need + 1, f);
            same = n == need - 1 && !memcmp(old, text, need - 1);
        }
        free(old);
        fclose(f);
    }
    int rc = 0;
    if (!same) {
        struct dem_error e = {0};
        rc = pipeline_write_tmp(path, text, need - 1, &e) || pipeline_tmp_rename(path, &e);
        if (rc)
            fprintf(stderr, "regolith sweep: %s\n", e.message);
    }
    free(text);
    return rc ? -1 : 0;
}

int sw_plan_jobs(const struct sw_manifest *m, size_t run_lo, size_t run_hi, int with_beds,
                 struct sp_plan *plan, struct dem_error *err)
{
    /* beds first (every bed when with_beds, else those of the chosen runs), then the runs */
    size_t n_beds = m->n_beds;
    long *bed_job = malloc((n_beds ? n_beds : 1) * sizeof *bed_job);
    size_t cap = (run_hi - run_lo) + n_beds;
    plan->jobs = calloc(cap ? cap : 1, sizeof *plan->jobs);
    plan->cap_jobs = cap;
    plan->n_jobs = 0;
    if (!bed_job || !plan->jobs) {
        free(bed_job);
        dem_error_set(err, DEM_ERR_NOMEM, "out of memory");
        return -1;
    }
    for (size_t b = 0; b < n_beds; b++)
        bed_job[b] = -1;
    struct dem_error e = {0};
    for (size_t b = 0; b < n_beds; b++) {
        int needed = with_beds;
        for (size_t i = run_lo; i < run_hi && !needed; i++)
            needed = m->runs[i].bed == b;
        if (!needed)
            continue;
        struct sp_job *j = &plan->jobs[plan->n_jobs];
        memset(j, 0, sizeof *j);
        struct sw_paths ps;
        sw_paths(m->dir, m->beds[b].id, 1, &ps);
        snprintf(j->name, sizeof j->name, "%s", m->beds[b].id);
        snprintf(j->scene_path, sizeof j->scene_path, "%s", ps.scene);
        snprintf(j->out_path, sizeof j->out_path, "%s", ps.out);
        j->kind = SP_POUR;
        j->dep = -1;
        j->group = -1;
        j->fd = -1;
        j->a_g = m->beds[b].a_g;
        j->cost = m->beds[b].cost;
        if (dem_scene_load(&j->scene, ps.scene, &e)) {
            dem_error_copy(err, &e);
            dem_error_prefix(err, "bed %s: ", m->beds[b].id);
            free(bed_job);
            return -1;
        }
        bed_job[b] = (long)plan->n_jobs++;
    }
    for (size_t i = run_lo; i < run_hi; i++) {
        const struct sw_mrun *r = &m->runs[i];
        struct sp_job *j = &plan->jobs[plan->n_jobs];
        memset(j, 0, sizeof *j);
        struct sw_paths ps, pb;
        sw_paths(m->dir, r->id, 0, &ps);
        sw_paths(m->dir, m->beds[r->bed].id, 1, &pb);
        snprintf(j->name, sizeof j->name, "%s", r->id);
        snprintf(j->scene_path, sizeof j->scene_path, "%s", ps.scene);
        snprintf(j->out_path, sizeof j->out_path, "%s", ps.out);
        snprintf(j->bed_path, sizeof j->bed_path, "%s", pb.out);
        if (r->rescale) { /* its own copy of the bed in its gravity's units */
            j->rescale = 1;
            snprintf(j->bed_path, sizeof j->bed_path, "%.900s/beds/%s.h5", m->dir, r->id);
        }
        j->seed_index = (int)r->seed_index;
        j->kind = SP_RUN;
        j->dep = (int)bed_job[r->bed];
        j->group = (int)r->point;
        j->fd = -1;
        j->a_g = r->a_g;
        j->cost = r->cost;
        if (dem_scene_load(&j->scene, ps.scene, &e)) {
            dem_error_copy(err, &e);
            dem_error_prefix(err, "run %s: ", r->id);
            free(bed_job);
            return -1;
        }
        plan->n_jobs++;
    }
    free(bed_job);
    return 0;
}

/* DIR/state/ID.row of the run whose output is DIR/runs/ID.h5; 0, or -1 if run_out is not of
 * that form. */
int sw_row_path(const char *run_out, char (*out)[SP_PATH + 16])
{
    const char *slash = strrchr(run_out, '/');
    size_t n = strlen(run_out);
    if (!slash || n < 3 || strcmp(run_out + n - 3, ".h5") || slash - run_out < 5 ||
        strncmp(slash - 5, "/runs", 5))
        return -1;
    int dir_len = (int)(slash - 5 - run_out), id_len = (int)(n - 3 - (size_t)(slash + 1 - run_out));
    int w = snprintf(*out, sizeof *out, "%.*s/state/%.*s.row", dir_len, run_out, id_len, slash + 1);
    return w < 0 || (size_t)w >= sizeof *out ? -1 : 0;
}

int sw_row_exists(const char *run_out)
{
    char p[SP_PATH + 16];
    struct stat st;
    return !sw_row_path(run_out, &p) && lstat(p, &st) == 0 && S_ISREG(st.st_mode);
}
