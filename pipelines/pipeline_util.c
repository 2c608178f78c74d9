/* SPDX-License-Identifier: MIT
 * Shared helpers of the sub-commands: the data directory and a scene's gravity magnitude, with
 * named bodies resolved through the seismic module (a_g = G M / R^2 with the body's radius
 * rule; physics.md sec. 10.5). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "dem_runfile.h"

#include "cli.h"
#include "commands.h"
#include "pipeline_util.h"
#include "seismic.h"

#include <dirent.h>
#include <limits.h>

/* <prefix>/share/regolith, where `meson install` puts data/ (seismic/meson.build) */
#define REGOLITH_INSTALL_DATADIR SEISMIC_INSTALL_DATA_DIR
/* pipelines/meson.build sets these for the regolith binary; a test program that compiles this
 * file alone counts as a build-tree binary */
#ifndef REGOLITH_BUILD_ROOT
#define REGOLITH_BUILD_ROOT ""
#endif
#ifndef REGOLITH_EXE_TO_DATADIR
#define REGOLITH_EXE_TO_DATADIR "../share/regolith"
#endif

static int is_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* The folder of the running executable ("" if unknown), into buf. */
static const char *exe_dir(char *buf, size_t cap)
{
    ssize_t n = readlink("/proc/self/exe", buf, cap - 1);
    buf[n > 0 ? n : 0] = 0;
    char *slash = strrchr(buf, '/');
    if (slash)
        *slash = 0;
    else
        buf[0] = 0;
    return buf;
}

/* The data folders in search order; NULL entries are skipped:
 *  0. $REGOLITH_DATA;
 *  1. the source tree's data/, when this is the binary of its build tree (an installed copy
 *     uses its installed data, even while the source tree is still there);
 *  2. <folder of the executable>/REGOLITH_EXE_TO_DATADIR: the installed data of a prefix that
 *     was moved, or installed with DESTDIR (bin/../share/regolith);
 *  3. the install datadir compiled in (<prefix>/share/regolith). */
static void data_dirs(const char *dirs[4])
{
    static char rel[PIPELINE_PATH_EXT];
    char exe[PIPELINE_PATH];
    const char *env = getenv("REGOLITH_DATA");
    dirs[0] = env && env[0] ? env : NULL;
    exe_dir(exe, sizeof exe);
    size_t nb = strlen(REGOLITH_BUILD_ROOT);
    dirs[1] = !strncmp(exe, REGOLITH_BUILD_ROOT, nb) && (exe[nb] == '/' || !exe[nb])
                  ? SEISMIC_DATA_DIR : NULL;
    dirs[2] = NULL;
    if (exe[0] && !dirs[1]) {
        snprintf(rel, sizeof rel, "%.3900s/%s", exe, REGOLITH_EXE_TO_DATADIR);
        dirs[2] = rel;
    }
    dirs[3] = REGOLITH_INSTALL_DATADIR;
}

const char *pipeline_data_dir(void)
{
    const char *dirs[4];
    data_dirs(dirs);
    if (dirs[0])
        return dirs[0];
    for (int k = 1; k < 4; k++) {
        char path[PIPELINE_PATH_EXT];
        snprintf(path, sizeof path, "%s/bodies.csv", dirs[k] ? dirs[k] : "");
        if (dirs[k] && is_file(path))
            return dirs[k];
    }
    return dirs[1] ? dirs[1] : dirs[3]; /* the error will name this one */
}

const char *pipeline_find_scene(const char *name, char *buf, size_t cap)
{
    if (is_file(name) || strchr(name, '/'))
        return name;
    const char *dirs[4];
    data_dirs(dirs);
    size_t n = strlen(name);
    int has_ini = n > 4 && !strcmp(name + n - 4, ".ini");
    for (int k = 0; k < 4; k++) {
        if (!dirs[k])
            continue;
        snprintf(buf, cap, "%s/scenes/%s%s", dirs[k], name, has_ini ? "" : ".ini");
        if (is_file(buf))
            return buf;
    }
    return name;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

int pipeline_list_scenes(FILE *out)
{
    const char *dirs[4];
    data_dirs(dirs);
    int found = 0;
    for (int k = 0; k < 4 && !found; k++) {
        char dir[PIPELINE_PATH];
        if (!dirs[k])
            continue;
        snprintf(dir, sizeof dir, "%s/scenes", dirs[k]);
        char canon[PATH_MAX];
        if (realpath(dir, canon) && strlen(canon) < sizeof dir)
            memcpy(dir, canon, strlen(canon) + 1); /* bin/../share/regolith -> share/regolith */
        DIR *d = opendir(dir);
        if (!d)
            continue;
        char *names[256];
        size_t n = 0;
        for (struct dirent *e; (e = readdir(d)) && n < 256;) {
            size_t len = strlen(e->d_name);
            if (len > 4 && !strcmp(e->d_name + len - 4, ".ini") && (names[n] = strdup(e->d_name)))
                n++;
        }
        closedir(d);
        if (!n)
            continue;
        found = 1;
        qsort(names, n, sizeof *names, by_name);
        fprintf(out, "scenes in %s (regolith run NAME finds them from any folder):\n", dir);
        for (size_t i = 0; i < n; i++) {
            char path[4400], line[512], first[512] = "";
            snprintf(path, sizeof path, "%s/%s", dir, names[i]);
            FILE *f = fopen(path, "r");
            while (f && fgets(line, sizeof line, f)) {
                char *t = line + strspn(line, " \t");
                if (*t == '#' || *t == ';') {
                    t += 1 + strspn(t + 1, " \t#;");
                    t[strcspn(t, "\r\n")] = 0;
                    if (*t) {
                        snprintf(first, sizeof first, "%s", t);
                        break;
                    }
                } else if (*t != '\n' && *t != '\r') {
                    break; /* the first non-comment line: no description */
                }
            }
            if (f)
                fclose(f);
            names[i][strlen(names[i]) - 4] = 0;
            fprintf(out, "  %-14s %s\n", names[i], first);
            free(names[i]);
        }
    }
    if (!found)
        fprintf(stderr, "regolith scene: no scenes found in $REGOLITH_DATA/scenes, the source "
                        "tree's or the installed data folder (%s/scenes)\n",
                REGOLITH_INSTALL_DATADIR);
    return found ? 0 : -1;
}

/* The name in folder dir (and, with depth 1, in its subfolders: "m14/gravity") nearest to want
 * by edit distance, without ".ini", into best if nearer than *bd. */
static void nearest_ini(const char *dir, const char *prefix, int depth, const char *want,
                        int *bd, char *best, size_t cap)
{
    DIR *d = opendir(dir);
    for (struct dirent *e; d && (e = readdir(d));) {
        char name[512], sub[PIPELINE_PATH_EXT];
        size_t len = strlen(e->d_name);
        snprintf(sub, sizeof sub, "%.4000s/%.90s", dir, e->d_name);
        struct stat st;
        if (e->d_name[0] == '.' || stat(sub, &st))
            continue;
        if (S_ISDIR(st.st_mode) && depth > 0) {
            snprintf(name, sizeof name, "%s%.200s/", prefix, e->d_name);
            nearest_ini(sub, name, depth - 1, want, bd, best, cap);
            continue;
        }
        if (len <= 4 || strcmp(e->d_name + len - 4, ".ini") || !S_ISREG(st.st_mode))
            continue;
        snprintf(name, sizeof name, "%.*s", (int)(len - 4), e->d_name);
        int dist = cli_edit_distance(want, name);
        if (dist < *bd)
            *bd = dist, snprintf(best, cap, "%.100s%.150s", prefix, name);
    }
    if (d)
        closedir(d);
}

int pipeline_explain_missing(const char *what, const char *name, const char *subdir,
                             int searched, struct dem_error *err)
{
    if (!name || access(name, F_OK) == 0)
        return 0;
    size_t n = strlen(name), used = 0;
    char where[2048] = "", best[600] = "", shipped[600] = "", want[256];
    char sub[PIPELINE_PATH_EXT];
    const char *slash = strrchr(name, '/');
    snprintf(want, sizeof want, "%s", slash ? slash + 1 : name);
    if (strlen(want) > 4 && !strcmp(want + strlen(want) - 4, ".ini"))
        want[strlen(want) - 4] = 0;
    int bd = 99, has_ini = n > 4 && !strcmp(name + n - 4, ".ini");
    const char *dirs[4];
    data_dirs(dirs);
    for (int k = 0; k < 4; k++) {
        char canon[PATH_MAX];
        snprintf(sub, sizeof sub, "%s/%s", dirs[k] ? dirs[k] : "", subdir);
        if (!dirs[k] || !realpath(sub, canon) || strstr(where, canon))
            continue; /* bin/../share/regolith -> share/regolith, each folder once */
        if (searched && !strchr(name, '/'))
            used += (size_t)snprintf(where + used, used < sizeof where ? sizeof where - used : 0,
                                     "%s%s/%s%s", used ? ", " : "", canon, name,
                                     has_ini ? "" : ".ini");
        char cand[300] = "";
        int before = bd;
        nearest_ini(canon, "", 1, want, &bd, cand, sizeof cand);
        if (bd < before && searched) /* found by name: suggest the name */
            snprintf(best, sizeof best, "%s", cand);
        else if (bd < before) /* given by path: suggest the path */
            snprintf(best, sizeof best, "%.290s/%s.ini", canon, cand);
        if (!shipped[0])
            snprintf(shipped, sizeof shipped, "%.590s", canon);
    }
    int limit = (int)strlen(want) / 3 < 2 ? 2 : (int)strlen(want) / 3;
    char near[700] = "", more[700] = "";
    if (best[0] && bd <= limit)
        snprintf(near, sizeof near, "; did you mean %s?", best);
    if (searched)
        snprintf(more, sizeof more, " (regolith scene --list lists them)");
    else if (shipped[0])
        snprintf(more, sizeof more, " (the %ss shipped with regolith are in %s)", what, shipped);
    dem_error_set(err, DEM_ERR_IO, "%s '%s' not found: looked for %s%s%s%s%s%s", what, name,
                  slash ? "" : "./", name, where[0] ? " and " : "", where, near, more);
    return 1;
}

int pipeline_gravity(const struct dem_scene *s, double *a_g, struct dem_error *err)
{
    if (s->gravity.kind != DEM_SCENE_GRAVITY_BODY) {
        *a_g = dem_scene_gravity_magnitude(s);
        if (!(*a_g > 0) || !isfinite(*a_g)) {
            dem_error_set(err, DEM_ERR_INVALID, "[gravity]: the gravity magnitude must be > 0");
            return -1;
        }
        return 0;
    }
    char path[PIPELINE_PATH];
    snprintf(path, sizeof path, "%s/bodies.csv", pipeline_data_dir());
    struct seismic_bodies table = {0};
    struct dem_error e = {0};
    const struct seismic_body *b;
    if (seismic_bodies_load(&table, path, &e) ||
        seismic_bodies_find(&table, s->gravity.body, &b, &e)) {
        dem_error_set(err, DEM_ERR_INVALID, "[gravity] body: %s", e.message);
        seismic_bodies_free(&table);
        return -1;
    }
    *a_g = seismic_body_gravity(b);
    seismic_bodies_free(&table);
    return 0;
}

static volatile sig_atomic_t stop_flag;

static void on_stop(int sig)
{
    (void)sig;
    stop_flag = 1;
}

void pipeline_catch_stop_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int pipeline_stop_requested(void)
{
    return stop_flag;
}

void pipeline_stop_reset(void)
{
    stop_flag = 0;
}

double pipeline_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void pipeline_format_duration(double s, char *buf, size_t n)
{
    if (!isfinite(s) || s < 0)
        snprintf(buf, n, "--");
    else if (s < 120)
        snprintf(buf, n, "%.0f s", s);
    else if (s < 7200)
        snprintf(buf, n, "%.1f min", s / 60);
    else
        snprintf(buf, n, "%.1f h", s / 3600);
}

int pipeline_parse_u64(const char *option, const char *text, uint64_t min, uint64_t max,
                       uint64_t *out, struct dem_error *err)
{
    const char *t = text ? text : "";
    /* digits only: strtoull itself would skip blanks and take "-1" as 2^64 - 1 */
    size_t nd = strspn(t, "0123456789");
    char *end = NULL;
    errno = 0;
    unsigned long long x = nd ? strtoull(t, &end, 10) : 0;
    if (!nd || t[nd] || end != t + nd || errno == ERANGE) {
        if (nd && !t[nd])
            dem_error_set(err, DEM_ERR_INVALID, "%s: %s is too large (at most %" PRIu64 ")", option,
                          t, max);
        else
            dem_error_set(err, DEM_ERR_INVALID,
                          "%s: expects a whole number from %" PRIu64 " to %" PRIu64 ", got '%s'",
                          option, min, max, t);
        return -1;
    }
    if (x < min || x > max) {
        dem_error_set(err, DEM_ERR_INVALID, "%s: %llu is out of range (%" PRIu64 " to %" PRIu64 ")",
                      option, x, min, max);
        return -1;
    }
    *out = (uint64_t)x;
    return 0;
}

int pipeline_parse_double(const char *option, const char *text, double min, double max, double *out,
                          struct dem_error *err)
{
    const char *t = text ? text : "";
    /* a decimal number: optional sign, digits with at most one point (at least one digit),
     * optional exponent; no blanks, no hex, no inf or nan (strtod takes all of those) */
    const char *c = t + (t[0] == '-' || t[0] == '+');
    size_t mant = strspn(c, "0123456789"), frac = 0;
    if (c[mant] == '.')
        frac = 1 + strspn(c + mant + 1, "0123456789");
    int ok = mant + (frac ? frac - 1 : 0) > 0;
    const char *e = c + mant + frac;
    if (ok && (*e == 'e' || *e == 'E')) {
        const char *d = e + 1 + (e[1] == '-' || e[1] == '+');
        size_t nd = strspn(d, "0123456789");
        ok = nd > 0;
        e = d + nd;
    }
    ok = ok && !*e;
    char *end = NULL;
    errno = 0;
    double x = ok ? strtod(t, &end) : 0.0;
    if (!ok || *end || !isfinite(x) || (errno == ERANGE && fabs(x) > 1)) {
        if (ok)
            dem_error_set(err, DEM_ERR_INVALID, "%s: %s is too large (%g to %g)", option, t, min,
                          max);
        else
            dem_error_set(err, DEM_ERR_INVALID, "%s: expects a number from %g to %g, got '%s'",
                          option, min, max, t);
        return -1;
    }
    if (!(x >= min && x <= max)) {
        dem_error_set(err, DEM_ERR_INVALID, "%s: %s is out of range (%g to %g)", option, t, min,
                      max);
        return -1;
    }
    *out = x;
    return 0;
}

enum pipeline_file_kind pipeline_file_kind(const char *path)
{
    struct stat st;
    if (stat(path, &st))
        return lstat(path, &st) ? PIPELINE_FILE_NONE : PIPELINE_FILE_NOT_REGULAR;
    if (!S_ISREG(st.st_mode))
        return PIPELINE_FILE_NOT_REGULAR;
    switch (dem_file_kind(path)) { /* core's files: core knows their layout */
    case DEM_FILE_RUN:
        return PIPELINE_FILE_RUN;
    case DEM_FILE_BED:
        return PIPELINE_FILE_BED;
    case DEM_FILE_CHECKPOINT:
        return PIPELINE_FILE_CHECKPOINT;
    default:
        return PIPELINE_FILE_OTHER;
    }
}

const char *pipeline_file_kind_name(enum pipeline_file_kind k)
{
    switch (k) {
    case PIPELINE_FILE_RUN:
        return "a regolith run file";
    case PIPELINE_FILE_BED:
        return "a regolith bed file";
    case PIPELINE_FILE_CHECKPOINT:
        return "a regolith checkpoint";
    case PIPELINE_FILE_NOT_REGULAR:
        return "not a regular file";
    case PIPELINE_FILE_OTHER:
        return "not a file regolith wrote";
    default:
        return "absent";
    }
}

int pipeline_same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    return a && b && !stat(a, &sa) && !stat(b, &sb) && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}

void pipeline_folder_of(const char *path, char (*dir)[PIPELINE_PATH])
{
    snprintf(*dir, sizeof *dir, "%s", path);
    char *slash = strrchr(*dir, '/');
    if (slash)
        slash[slash == *dir ? 1 : 0] = '\0';
    else
        snprintf(*dir, sizeof *dir, ".");
}

/* path's folder made absolute (realpath) and its last component beside it: the name a file would
 * have, whether or not it exists. 0, or -1 when the folder cannot be resolved. */
static int canonical_name(const char *path, char *out, size_t cap)
{
    char dir[PIPELINE_PATH], real[PIPELINE_PATH];
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    pipeline_folder_of(path, &dir);
    if (!*base || !realpath(dir, real))
        return -1;
    return dem_format(out, cap, "%s/%s", strcmp(real, "/") ? real : "", base) ? -1 : 0;
}

long pipeline_input_of(const char *path, const char *const *inputs, size_t n_inputs)
{
    char a[PIPELINE_PATH_EXT], b[PIPELINE_PATH_EXT];
    int have_a = path && !canonical_name(path, a, sizeof a);
    for (size_t i = 0; i < n_inputs; i++) {
        if (!inputs[i] || !path)
            continue;
        if (pipeline_same_file(path, inputs[i]) ||
            (have_a && !canonical_name(inputs[i], b, sizeof b) && !strcmp(a, b)))
            return (long)i;
    }
    return -1;
}

int pipeline_check_not_input(const char *option, const char *path, const char *const *inputs,
                             size_t n_inputs, struct dem_error *err)
{
    long i = pipeline_input_of(path, inputs, n_inputs);
    if (i < 0)
        return 0;
    dem_error_set(err, DEM_ERR_INVALID, "%s %s: is the input %s; writing it would destroy it",
                  option, path, inputs[i]);
    return -1;
}

int pipeline_check_output(const char *option, const char *path, enum pipeline_file_kind replaceable,
                          int force, const char *const *inputs, size_t n_inputs,
                          struct dem_error *err)
{
    if (!path || !path[0]) {
        dem_error_set(err, DEM_ERR_INVALID, "%s: the output path is empty", option);
        return -1;
    }
    size_t n = strlen(path);
    struct stat st;
    if (path[n - 1] == '/' || (!stat(path, &st) && S_ISDIR(st.st_mode))) {
        dem_error_set(err, DEM_ERR_INVALID, "%s %s: is a folder; give a file name in it", option,
                      path);
        return -1;
    }
    char dir[PIPELINE_PATH];
    pipeline_folder_of(path, &dir);
    if (stat(dir, &st) || !S_ISDIR(st.st_mode)) {
        dem_error_set(err, DEM_ERR_INVALID, "%s %s: the folder %s does not exist", option, path,
                      dir);
        return -1;
    }
    if (access(dir, W_OK | X_OK)) {
        dem_error_set(err, DEM_ERR_INVALID, "%s %s: the folder %s cannot be written (%s)", option,
                      path, dir, strerror(errno));
        return -1;
    }
    if (pipeline_check_not_input(option, path, inputs, n_inputs, err))
        return -1;
    enum pipeline_file_kind k = pipeline_file_kind(path);
    if (k == PIPELINE_FILE_NOT_REGULAR) {
        dem_error_set(err, DEM_ERR_INVALID, "%s %s: exists and is not a regular file", option,
                      path);
        return -1;
    }
    if (k != PIPELINE_FILE_NONE && k != replaceable && !force) {
        dem_error_set(err, DEM_ERR_INVALID,
                      "%s %s: exists and is %s; it is not replaced without --force", option, path,
                      pipeline_file_kind_name(k));
        return -1;
    }
    return 0;
}

void pipeline_format_shortest(double x, char *buf, size_t n)
{
    /* no fewer digits than the integer part has, so 20 is "20", not "2e+01" */
    int prec = fabs(x) >= 1 && fabs(x) < 1e15 ? (int)floor(log10(fabs(x))) + 1 : 1;
    for (; prec <= 17; prec++) {
        snprintf(buf, n, "%.*g", prec, x);
        if (strtod(buf, NULL) == x || !isfinite(x))
            return;
    }
}

char *pipeline_scene_text_for_people(const char *text)
{
    size_t cap = 2 * strlen(text) + 64, used = 0;
    char *out = malloc(cap);
    if (!out)
        return NULL;
    for (const char *line = text; *line;) {
        size_t len = strcspn(line, "\n");
        char buf[512];
        const char *eq = memchr(line, '=', len);
        int done = 0;
        if (eq && len < sizeof buf) {
            /* "key = value": a value that is one whole finite number is rewritten */
            const char *v = eq + 1;
            while (*v == ' ')
                v++;
            size_t vl = len - (size_t)(v - line);
            char num[64];
            if (vl > 0 && vl < sizeof num) {
                memcpy(num, v, vl);
                num[vl] = 0;
                char *end;
                double x = strtod(num, &end);
                /* only decimals: a whole number (a seed such as 2^53 + 1) is shown as stored */
                if (end != num && !*end && isfinite(x) && strpbrk(num, ".eE") &&
                    strspn(num, "0123456789+-.eE") == vl) {
                    char shortest[40];
                    pipeline_format_shortest(x, shortest, sizeof shortest);
                    used += (size_t)snprintf(out + used, cap - used, "%.*s%s", (int)(v - line),
                                             line, shortest);
                    done = 1;
                }
            }
        }
        if (!done) {
            memcpy(out + used, line, len);
            used += len;
        }
        if (line[len] == '\n')
            out[used++] = '\n';
        out[used] = 0;
        line += len + (line[len] == '\n');
    }
    return out;
}

int pipeline_make_dirs(const char *path)
{
    char buf[PIPELINE_MSG];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf) {
        errno = ENAMETOOLONG;
        return -1;
    }
    for (char *q = buf + 1; *q; q++)
        if (*q == '/') {
            *q = '\0';
            if (mkdir(buf, 0777) && errno != EEXIST)
                return -1;
            *q = '/';
        }
    if (mkdir(buf, 0777) && errno != EEXIST)
        return -1;
    struct stat st;
    if (stat(buf, &st) || !S_ISDIR(st.st_mode)) {
        errno = ENOTDIR;
        return -1;
    }
    return 0;
}

/* ------------------------------------------------- shared by pour, run and scene ----- */

int pipeline_load_scene(const char *name, struct dem_scene *s, struct dem_scene_derived *d)
{
    static struct dem_error err;
    static char found[PIPELINE_PATH_EXT];
    dem_error_clear(&err);
    const char *path = pipeline_find_scene(name, found, sizeof found);
    if (pipeline_explain_missing("scene", path, "scenes", 1, &err)) {
        fprintf(stderr, "%s\n", err.message);
        return EXIT_USAGE;
    }
    enum dem_status st = dem_scene_load(s, path, &err);
    if (st) {
        fprintf(stderr, "%s", err.message);
        return EXIT_USAGE;
    }
    double a_g;
    if (pipeline_gravity(s, &a_g, &err)) {
        fprintf(stderr, "%s: %s\n", path, err.message);
        return EXIT_USAGE;
    }
    if (dem_scene_derive(s, a_g, d, &err)) {
        fprintf(stderr, "%s: %s", path, err.message);
        return EXIT_USAGE;
    }
    if (s->gravity.kind == DEM_SCENE_GRAVITY_BODY && dem_scene_check_numerics(s, a_g, path, &err)) {
        fprintf(stderr, "%s", err.message);
        return EXIT_USAGE;
    }
    return EXIT_OK;
}

/* Strict option values (pipeline_parse_*), the message prefixed with the command. */
int pipeline_opt_u64(const char *cmd, const char *opt, const char *v, uint64_t min,
                     uint64_t max, uint64_t *out)
{
    struct dem_error err = {0};
    if (pipeline_parse_u64(opt, v, min, max, out, &err)) {
        fprintf(stderr, "regolith %s: %s\n", cmd, err.message);
        return -1;
    }
    return 0;
}

/* A number in [min, max], or in (0, max] when positive is set. */
int pipeline_opt_double(const char *cmd, const char *opt, const char *v, double min,
                        double max, int positive, double *out)
{
    struct dem_error err = {0};
    double x;
    if (pipeline_parse_double(opt, v, min, max, &x, &err)) {
        fprintf(stderr, "regolith %s: %s\n", cmd, err.message);
        return -1;
    }
    if (positive && !(x > 0)) {
        fprintf(stderr, "regolith %s: %s: must be > 0, got '%s'\n", cmd, opt, v);
        return -1;
    }
    *out = x;
    return 0;
}

void pipeline_print_bed(const struct dem_world *w, const char *path)
{
    double depth, surface;
    dem_bed_depth(w, &depth, &surface);
    printf("bed: %zu particles at rest after %.3f s; depth 2 x median height = %.2f cm, "
           "top surface %.2f cm (M14: just under 22 cm for the default)\n",
           dem_world_particles(w).n, dem_world_time(w), depth, surface);
    if (path)
        printf("bed written to %s\n", path);
}

