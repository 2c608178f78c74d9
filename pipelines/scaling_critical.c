/* SPDX-License-Identifier: MIT
 * `regolith scaling critical-speed --from DIR [DIR...] -o FIG.png`: M14 Fig. 9 refitted from
 * collected sweep tables, no runs. Each DIR's summary.csv (what `regolith sweep collect` writes,
 * and what data/results/m14/PLAN/ keeps) gives every run's rise_cycle_first, rise_cycle_persist
 * and bed_depth_cm; the run's Ã and ω̃ come from its shaking.amplitude_ratio and
 * shaking.omega_ratio columns, or --set when the plan did not vary them. Rise speed of each kind
 * v = D ω / (2π k) with D = bed_depth_cm (2 z̄_s of the poured bed, M14 D6) and k the rise cycle
 * (scaling_rise_speed_of_cycle); the runs of one (bed, Ã, ω̃) make a point
 * (scaling_speed_point_compute) and each bed with >= 2 fitted points a ṽ_c ± se
 * (scaling_fit_critical_speed). The summary.csv is read rather than summary.h5 because the
 * published results keep only the CSV: a clean clone can refit the page's figure. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "convection_run.h"
#include "pipeline_util.h"
#include "scaling.h"

#define CS_MAX_DIRS 16
#define CS_MAX_BEDS 8
#define CS_MAX_KV 8
#define CS_MAX_ROWS 4096
#define CS_MAX_COLS 128
#define CS_LINE 16384

static void help(FILE *f)
{
    fputs("usage: regolith scaling critical-speed --from DIR [--bed NAME] [--where KEY=VALUE]\n"
          "           [--set KEY=VALUE] [--from DIR ...] -o FIG.png [--points CSV] [--fits CSV]\n"
          "           [--persist N]\n"
          "\n"
          "M14 Fig. 9 from collected sweep tables: the rise speed of every run against\n"
          "v~_osc = A~ w~, one symbol per bed, in two panels (left the first crossing\n"
          "z_l > 2 z_s, M14's definition; right the persistent rise), the Gamma~ = 1 line\n"
          "v~_osc = 1/w~ for each w~ shown and M14's v~_c = 1, and per bed v~_c +- se, the zero\n"
          "crossing of the weighted straight line through its points (2 or more; with 2 the\n"
          "se comes from the points' sigma alone). Nothing is run.\n"
          "\n"
          "Each --from DIR reads DIR/summary.csv (`regolith sweep collect DIR`, or a folder of\n"
          "data/results/m14/). The options after it apply to it:\n"
          "  --bed NAME        the bed its runs belong to (default: the folder's name); folders\n"
          "                    with the same NAME are one bed\n"
          "  --where KEY=VALUE keep only the rows whose column KEY equals VALUE (as numbers)\n"
          "  --set KEY=VALUE   the value of a scene key that is not a column: shaking.\n"
          "                    amplitude_ratio and shaking.omega_ratio must be a column or set;\n"
          "                    gravity.magnitude (cm/s^2) and particles.diameter (cm) default\n"
          "                    to M14's 980 and 1\n"
          "A run's rise speed is bed_depth_cm / (k 2 pi / omega), k its rise_cycle_first or\n"
          "rise_cycle_persist. A point (one bed, A~, w~) is the mean over its runs with\n"
          "sigma = sqrt(se^2 + floor^2), floor the counting resolution of a whole cycle; it is\n"
          "fitted only if every one of its runs rose (drawn hollow otherwise).\n"
          "\n"
          "output:\n"
          "  -o, --output FIG.png  the figure (PLplot)\n"
          "  --points CSV          one row per point: groups (Gamma~, Godoy's Gamma' and zeta'),\n"
          "                        speeds and sigma of both kinds\n"
          "  --fits CSV            one row per bed and kind: v~_c, se, the line, or why none\n"
          "  --persist N           the persistence the runs used, for the right panel's title\n"
          "\n"
          "exit codes: 0 ok, 1 a file could not be written, 2 usage error or a bad table\n",
          f);
}

struct kv {
    char key[64];
    double value;
};

struct source {
    const char *dir;
    char bed[64];
    struct kv where[CS_MAX_KV], set[CS_MAX_KV];
    size_t n_where, n_set;
};

/* the points of all beds */
struct point {
    size_t bed;
    double a, w, a_g, d_s;
    size_t n;
    double *speed[2], *cycle[2]; /* per run */
    size_t cap;
};

static int usage(const char *fmt, const char *a, const char *b)
{
    fprintf(stderr, "regolith scaling critical-speed: ");
    fprintf(stderr, fmt, a, b);
    fprintf(stderr, "\n(see regolith scaling critical-speed --help)\n");
    return EXIT_USAGE;
}

static int parse_kv(const char *s, struct kv *kv)
{
    const char *eq = strchr(s, '=');
    if (!eq || eq == s || (size_t)(eq - s) >= sizeof kv->key)
        return -1;
    memcpy(kv->key, s, (size_t)(eq - s));
    kv->key[eq - s] = '\0';
    char *end;
    errno = 0;
    kv->value = strtod(eq + 1, &end);
    return eq[1] && !*end && !errno && isfinite(kv->value) ? 0 : -1;
}

/* Split a CSV line in place (no quoted fields: the sweep tables have none). */
static size_t split(char *line, char **field, size_t cap)
{
    size_t n = 0;
    line[strcspn(line, "\r\n")] = '\0';
    for (char *p = line; n < cap;) {
        field[n++] = p;
        char *c = strchr(p, ',');
        if (!c)
            break;
        *c = '\0';
        p = c + 1;
    }
    return n;
}

static double num(const char *s)
{
    char *end;
    double v = strtod(s, &end);
    return end != s && !*end ? v : NAN;
}

static int col_of(char **head, size_t n, const char *name)
{
    for (size_t i = 0; i < n; i++)
        if (!strcmp(head[i], name))
            return (int)i;
    return -1;
}

static struct point *point_of(struct point **pts, size_t *n_pts, size_t bed, double a, double w,
                              double a_g, double d_s)
{
    for (size_t i = 0; i < *n_pts; i++) {
        struct point *p = &(*pts)[i];
        if (p->bed == bed && p->a == a && p->w == w && p->a_g == a_g && p->d_s == d_s)
            return p;
    }
    struct point *grown = realloc(*pts, (*n_pts + 1) * sizeof *grown);
    if (!grown)
        return NULL;
    *pts = grown;
    struct point *p = &grown[(*n_pts)++];
    memset(p, 0, sizeof *p);
    p->bed = bed;
    p->a = a;
    p->w = w;
    p->a_g = a_g;
    p->d_s = d_s;
    return p;
}

static int add_run(struct point *p, const double speed[2], const double cycle[2])
{
    if (p->n == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 4;
        for (int k = 0; k < 2; k++) {
            double *s = realloc(p->speed[k], cap * sizeof *s);
            if (s)
                p->speed[k] = s;
            double *c = realloc(p->cycle[k], cap * sizeof *c);
            if (c)
                p->cycle[k] = c;
            if (!s || !c)
                return -1;
        }
        p->cap = cap;
    }
    for (int k = 0; k < 2; k++) {
        p->speed[k][p->n] = speed[k];
        p->cycle[k][p->n] = cycle[k];
    }
    p->n++;
    return 0;
}

/* Read one source's rows into the points. 0, or EXIT_USAGE after a message. */
static int read_source(const struct source *src, size_t bed, struct point **pts, size_t *n_pts,
                       size_t *n_rows)
{
    char path[PIPELINE_PATH_EXT];
    if (dem_format(path, sizeof path, "%s/summary.csv", src->dir)) {
        fprintf(stderr, "regolith scaling critical-speed: %.200s...: path too long\n", src->dir);
        return EXIT_USAGE;
    }
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr,
                "regolith scaling critical-speed: %s: cannot read: %s (collect the sweep "
                "first: regolith sweep collect %s)\n",
                path, strerror(errno), src->dir);
        return EXIT_USAGE;
    }
    static char hline[CS_LINE], line[CS_LINE];
    char *head[CS_MAX_COLS], *field[CS_MAX_COLS];
    size_t nh = fgets(hline, sizeof hline, f) ? split(hline, head, CS_MAX_COLS) : 0;
    static const char *const need[] = {"run_id", "rise_cycle_first", "rise_cycle_persist",
                                       "bed_depth_cm"};
    int c_need[4];
    for (int i = 0; i < 4; i++)
        if ((c_need[i] = col_of(head, nh, need[i])) < 0) {
            fprintf(stderr,
                    "regolith scaling critical-speed: %s:1: no column '%s' (a table of "
                    "`regolith sweep collect` has it)\n",
                    path, need[i]);
            fclose(f);
            return EXIT_USAGE;
        }
    /* the scene keys: a column, else --set, else M14's value (gravity, diameter only) */
    static const char *const keys[4] = {"shaking.amplitude_ratio", "shaking.omega_ratio",
                                        "gravity.magnitude", "particles.diameter"};
    const double m14[4] = {NAN, NAN, 980, 1};
    int c_key[4];
    double fixed[4];
    for (int i = 0; i < 4; i++) {
        c_key[i] = col_of(head, nh, keys[i]);
        fixed[i] = m14[i];
        for (size_t s = 0; s < src->n_set; s++)
            if (!strcmp(src->set[s].key, keys[i]))
                fixed[i] = src->set[s].value;
        if (c_key[i] >= 0 && !isnan(fixed[i]) && i < 2)
            for (size_t s = 0; s < src->n_set; s++)
                if (!strcmp(src->set[s].key, keys[i])) {
                    fprintf(stderr,
                            "regolith scaling critical-speed: %s: --set %s: it is a "
                            "column of the table (use --where to pick rows)\n",
                            path, keys[i]);
                    fclose(f);
                    return EXIT_USAGE;
                }
        if (c_key[i] < 0 && isnan(fixed[i])) {
            fprintf(stderr,
                    "regolith scaling critical-speed: %s: no column '%s': give "
                    "--set %s=VALUE after --from %s\n",
                    path, keys[i], keys[i], src->dir);
            fclose(f);
            return EXIT_USAGE;
        }
    }
    int c_where[CS_MAX_KV];
    for (size_t i = 0; i < src->n_where; i++)
        if ((c_where[i] = col_of(head, nh, src->where[i].key)) < 0) {
            fprintf(stderr, "regolith scaling critical-speed: %s: --where %s: no such column\n",
                    path, src->where[i].key);
            fclose(f);
            return EXIT_USAGE;
        }
    for (unsigned lineno = 2; fgets(line, sizeof line, f); lineno++) {
        if (line[0] == '\n' || line[0] == '\0')
            continue;
        size_t nf = split(line, field, CS_MAX_COLS);
        if (nf != nh) {
            fprintf(stderr,
                    "regolith scaling critical-speed: %s:%u: %zu fields, the header has "
                    "%zu\n",
                    path, lineno, nf, nh);
            fclose(f);
            return EXIT_USAGE;
        }
        int keep = 1;
        for (size_t i = 0; i < src->n_where; i++)
            keep &= num(field[c_where[i]]) == src->where[i].value;
        if (!keep)
            continue;
        double v[4];
        for (int i = 0; i < 4; i++) {
            v[i] = c_key[i] >= 0 ? num(field[c_key[i]]) : fixed[i];
            if (!(isfinite(v[i]) && v[i] > 0)) {
                fprintf(stderr,
                        "regolith scaling critical-speed: %s:%u: %s = '%s' (a number > 0 "
                        "needed)\n",
                        path, lineno, keys[i], c_key[i] >= 0 ? field[c_key[i]] : "?");
                fclose(f);
                return EXIT_USAGE;
            }
        }
        double depth = num(field[c_need[3]]), cycle[2], speed[2];
        for (int k = 0; k < 2; k++) {
            cycle[k] = num(field[c_need[1 + k]]);
            speed[k] = scaling_rise_speed_of_cycle(depth, cycle[k], v[1], v[2], v[3]);
        }
        struct point *p = point_of(pts, n_pts, bed, v[0], v[1], v[2], v[3]);
        if (!p || add_run(p, speed, cycle)) {
            fprintf(stderr, "regolith scaling critical-speed: out of memory\n");
            fclose(f);
            return EXIT_RUN_ERROR;
        }
        ++*n_rows;
    }
    fclose(f);
    return 0;
}

static const char *const kind_name[2] = {"first crossing", "persistent rise"};
static const char *const kind_key[2] = {"first", "persist"};

int cmd_scaling_critical_from(int argc, char **argv)
{
    static struct source src[CS_MAX_DIRS];
    size_t n_src = 0;
    const char *out = NULL, *points_csv = NULL, *fits_csv = NULL;
    unsigned persist = 0;
    memset(src, 0, sizeof src);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            help(stdout);
            return EXIT_OK;
        }
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (!val)
            return usage("%s needs a value%s", a, "");
        i++;
        if (!strcmp(a, "--from")) {
            if (n_src == CS_MAX_DIRS)
                return usage("at most 16 --from folders (got more at '%s')%s", val, "");
            src[n_src].dir = val;
            const char *base = strrchr(val, '/');
            while (base && !base[1] && base > val) { /* a trailing slash */
                const char *q = base - 1;
                while (q > val && *q != '/')
                    q--;
                base = q;
            }
            snprintf(src[n_src].bed, sizeof src[n_src].bed, "%s",
                     base && *base == '/' ? base + 1
                     : base               ? base
                                          : val);
            src[n_src].bed[strcspn(src[n_src].bed, "/")] = '\0';
            n_src++;
        } else if (!strcmp(a, "--bed") || !strcmp(a, "--where") || !strcmp(a, "--set")) {
            if (!n_src)
                return usage("%s '%s' must follow the --from it applies to", a, val);
            struct source *s = &src[n_src - 1];
            if (!strcmp(a, "--bed")) {
                if (!*val || strlen(val) >= sizeof s->bed)
                    return usage("--bed needs a name of 1 to 63 characters, got '%s'%s", val, "");
                snprintf(s->bed, sizeof s->bed, "%s", val);
            } else {
                int w = !strcmp(a, "--where");
                size_t *n = w ? &s->n_where : &s->n_set;
                if (*n == CS_MAX_KV)
                    return usage("at most 8 %s per --from (at '%s')", a, val);
                if (parse_kv(val, (w ? s->where : s->set) + *n))
                    return usage("%s needs KEY=NUMBER, got '%s'", a, val);
                ++*n;
            }
        } else if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
            out = val;
        } else if (!strcmp(a, "--points")) {
            points_csv = val;
        } else if (!strcmp(a, "--fits")) {
            fits_csv = val;
        } else if (!strcmp(a, "--persist")) {
            char *end;
            long p = strtol(val, &end, 10);
            if (*end || p < 1 || p > 1000)
                return usage("--persist needs a whole number in 1..1000, got '%s'%s", val, "");
            persist = (unsigned)p;
        } else {
            return usage("unknown option '%s'%s", a, "");
        }
    }
    if (!n_src)
        return usage("give at least one --from DIR%s%s", "", "");
    if (!out)
        return usage("give -o FIG.png%s%s", "", "");
    /* beds, in order of first appearance */
    char beds[CS_MAX_BEDS][64];
    size_t n_beds = 0, src_bed[CS_MAX_DIRS];
    for (size_t s = 0; s < n_src; s++) {
        size_t b = 0;
        while (b < n_beds && strcmp(beds[b], src[s].bed))
            b++;
        if (b == n_beds) {
            if (n_beds == CS_MAX_BEDS)
                return usage("at most 8 beds (at '%s')%s", src[s].bed, "");
            snprintf(beds[n_beds++], 64, "%s", src[s].bed);
        }
        src_bed[s] = b;
    }
    struct point *pts = NULL;
    size_t n_pts = 0, n_rows = 0;
    int rc = 0;
    for (size_t s = 0; s < n_src && !rc; s++)
        rc = read_source(&src[s], src_bed[s], &pts, &n_pts, &n_rows);
    /* points and fits */
    struct scaling_speed_point *sp = calloc(n_pts ? 2 * n_pts : 1, sizeof *sp);
    double *arr = calloc(n_pts ? 7 * n_pts : 1, sizeof *arr);
    int *fitted = calloc(n_pts ? 2 * n_pts : 1, sizeof *fitted);
    static struct scaling_crossing cross[CS_MAX_BEDS][2];
    int have[CS_MAX_BEDS][2] = {{0}};
    size_t n_fit[CS_MAX_BEDS][2] = {{0}};
    char why[CS_MAX_BEDS][2][320];
    if (!rc && (!sp || !arr || !fitted)) {
        fprintf(stderr, "regolith scaling critical-speed: out of memory\n");
        rc = EXIT_RUN_ERROR;
    }
    if (!rc && !n_rows) {
        fprintf(stderr, "regolith scaling critical-speed: no rows in the tables (check --where)\n");
        rc = EXIT_USAGE;
    }
    /* arr: v_osc, omega, speed[2], sigma[2], scratch */
    double *vosc = arr, *omg = arr + n_pts, *spd[2] = {arr + 2 * n_pts, arr + 3 * n_pts},
           *sig[2] = {arr + 4 * n_pts, arr + 5 * n_pts};
    for (size_t i = 0; !rc && i < n_pts; i++) {
        vosc[i] = pts[i].a * pts[i].w;
        omg[i] = pts[i].w;
        for (int k = 0; k < 2; k++) {
            struct dem_error e = {0};
            if (scaling_speed_point_compute(pts[i].speed[k], pts[i].cycle[k], pts[i].n,
                                            &sp[2 * i + k], &e)) {
                fprintf(stderr, "regolith scaling critical-speed: bed %s, A~ %g w~ %g: %s\n",
                        beds[pts[i].bed], pts[i].a, pts[i].w, e.message);
                rc = EXIT_USAGE;
                break;
            }
            spd[k][i] = sp[2 * i + k].mean;
            sig[k][i] = sp[2 * i + k].sigma;
            fitted[k * n_pts + i] = sp[2 * i + k].fitted;
        }
    }
    double *fx = malloc((n_pts ? n_pts : 1) * sizeof *fx),
           *fy = malloc((n_pts ? n_pts : 1) * sizeof *fy),
           *fs = malloc((n_pts ? n_pts : 1) * sizeof *fs);
    if (!rc && (!fx || !fy || !fs))
        rc = EXIT_RUN_ERROR;
    if (!rc)
        printf(
            "critical speed from %zu runs in %zu folder%s: rise speed = bed_depth_cm / (k 2 pi / "
            "omega)\n",
            n_rows, n_src, n_src == 1 ? "" : "s");
    for (size_t b = 0; !rc && b < n_beds; b++)
        for (int k = 0; k < 2; k++) {
            size_t m = 0, n_with = 0;
            for (size_t i = 0; i < n_pts; i++) {
                if (pts[i].bed != b)
                    continue;
                n_with += sp[2 * i + k].n_rose > 0;
                if (!fitted[k * n_pts + i])
                    continue;
                fx[m] = vosc[i];
                fy[m] = spd[k][i];
                fs[m] = sig[k][i];
                m++;
            }
            n_fit[b][k] = m;
            struct dem_error e = {0};
            if (m >= 2 && !scaling_fit_critical_speed(fx, fy, fs, m, &cross[b][k], &e)) {
                have[b][k] = 1;
                why[b][k][0] = '\0';
                printf("  %s, %s: v~_c = %.4g +- %.2g (%zu points%s)\n", beds[b], kind_name[k],
                       cross[b][k].value, cross[b][k].se_scaled, m,
                       m == 2 ? "; a line through 2 points, se from their sigma only"
                       : cross[b][k].line.chisq_dof > 1 ? "; se Birge-scaled"
                                                        : "");
            } else {
                if (m >= 2)
                    snprintf(why[b][k], sizeof why[b][k], "the fit failed: %.250s", e.message);
                else
                    snprintf(why[b][k], sizeof why[b][k],
                             "%zu point%s where every run rose (%zu with any rise); a line "
                             "needs 2",
                             m, m == 1 ? "" : "s", n_with);
                printf("  %s, %s: no v~_c: %s\n", beds[b], kind_name[k], why[b][k]);
            }
        }
    /* the figure */
    if (!rc) {
        struct scaling_plot_bed pb[CS_MAX_BEDS];
        double *bx = malloc((n_pts ? n_pts : 1) * 7 * sizeof *bx);
        int *bf = malloc((n_pts ? n_pts : 1) * 2 * sizeof *bf);
        /* lay each bed's points out contiguously: columns of n_pts each */
        size_t at = 0;
        for (size_t b = 0; bx && bf && b < n_beds; b++) {
            pb[b].label = beds[b];
            pb[b].n = 0;
            pb[b].v_osc = bx + at;
            pb[b].omega_t = bx + n_pts + at;
            pb[b].speed[0] = bx + 2 * n_pts + at;
            pb[b].speed[1] = bx + 3 * n_pts + at;
            pb[b].sigma[0] = bx + 4 * n_pts + at;
            pb[b].sigma[1] = bx + 5 * n_pts + at;
            pb[b].fitted[0] = bf + at;
            pb[b].fitted[1] = bf + n_pts + at;
            for (size_t i = 0; i < n_pts; i++) {
                if (pts[i].bed != b)
                    continue;
                bx[at] = vosc[i];
                bx[n_pts + at] = omg[i];
                for (int k = 0; k < 2; k++) {
                    bx[(2 + k) * n_pts + at] = spd[k][i];
                    bx[(4 + k) * n_pts + at] = sig[k][i];
                    bf[k * n_pts + at] = fitted[k * n_pts + i];
                }
                at++;
                pb[b].n++;
            }
            for (int k = 0; k < 2; k++)
                pb[b].crossing[k] = have[b][k] ? &cross[b][k] : NULL;
        }
        struct dem_error e = {0};
        if (!bx || !bf) {
            fprintf(stderr, "regolith scaling critical-speed: out of memory\n");
            rc = EXIT_RUN_ERROR;
        } else if (scaling_plot_critical_speed(out, 0, 0, pb, n_beds, persist, &e)) {
            fprintf(stderr, "regolith scaling critical-speed: %s\n", e.message);
            rc = EXIT_RUN_ERROR;
        } else {
            printf("figure: %s\n", out);
        }
        free(bx);
        free(bf);
    }
    if (!rc && points_csv) {
        FILE *f = fopen(points_csv, "w");
        if (!f) {
            fprintf(stderr, "regolith scaling critical-speed: %s: cannot write: %s\n", points_csv,
                    strerror(errno));
            rc = EXIT_RUN_ERROR;
        } else {
            fputs("bed,amplitude_ratio,omega_ratio,v_osc,gamma,gamma_godoy,zeta_godoy,runs", f);
            for (int k = 0; k < 2; k++)
                fprintf(f, ",%s_rose,%s_speed_cm_s,%s_se_cm_s,%s_sigma_cm_s,%s_fitted", kind_key[k],
                        kind_key[k], kind_key[k], kind_key[k], kind_key[k]);
            fputc('\n', f);
            for (size_t i = 0; i < n_pts; i++) {
                struct scaling_groups g;
                const struct point *p = &pts[i];
                if (scaling_groups_compute(p->a * p->d_s, p->w * sqrt(p->a_g / p->d_s), p->a_g,
                                           p->d_s, &g, NULL))
                    g.gamma_t = g.gamma_godoy = g.zeta_godoy = NAN;
                fprintf(f, "%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%zu", beds[p->bed], p->a, p->w,
                        vosc[i], g.gamma_t, g.gamma_godoy, g.zeta_godoy, p->n);
                for (int k = 0; k < 2; k++) {
                    const struct scaling_speed_point *q = &sp[2 * i + k];
                    fprintf(f, ",%zu,%.17g,%.17g,%.17g,%d", q->n_rose, q->mean, q->se, q->sigma,
                            q->fitted);
                }
                fputc('\n', f);
            }
            if (fclose(f)) {
                fprintf(stderr, "regolith scaling critical-speed: %s: write failed\n", points_csv);
                rc = EXIT_RUN_ERROR;
            }
        }
    }
    if (!rc && fits_csv) {
        FILE *f = fopen(fits_csv, "w");
        if (!f) {
            fprintf(stderr, "regolith scaling critical-speed: %s: cannot write: %s\n", fits_csv,
                    strerror(errno));
            rc = EXIT_RUN_ERROR;
        } else {
            fputs("bed,kind,points,v_c,se,se_scaled,c0,c1,chisq_dof,weak_slope,why\n", f);
            for (size_t b = 0; b < n_beds; b++)
                for (int k = 0; k < 2; k++) {
                    const struct scaling_crossing *c = &cross[b][k];
                    if (have[b][k])
                        fprintf(f, "%s,%s,%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,\n", beds[b],
                                kind_key[k], c->line.n, c->value, c->se, c->se_scaled, c->line.c0,
                                c->line.c1, c->line.chisq_dof, c->weak_slope);
                    else
                        fprintf(f, "%s,%s,%zu,nan,nan,nan,nan,nan,nan,0,\"%s\"\n", beds[b],
                                kind_key[k], n_fit[b][k], why[b][k]);
                }
            if (fclose(f)) {
                fprintf(stderr, "regolith scaling critical-speed: %s: write failed\n", fits_csv);
                rc = EXIT_RUN_ERROR;
            }
        }
    }
    for (size_t i = 0; i < n_pts; i++)
        for (int k = 0; k < 2; k++) {
            free(pts[i].speed[k]);
            free(pts[i].cycle[k]);
        }
    free(pts);
    free(sp);
    free(arr);
    free(fitted);
    free(fx);
    free(fy);
    free(fs);
    return rc;
}
