/* SPDX-License-Identifier: MIT
 * `regolith export RUN.h5 --format lammps-dump|vtk`: a run's snapshots in the formats OVITO,
 * LAMMPS's tools and ParaView open, read through core's run-file reader (dem_runfile.h).
 *
 * lammps-dump: one multi-frame text file (LAMMPS `dump custom` layout, `units cgs`), as
 * `dump_modify units yes time yes` writes it: "ITEM: UNITS" (cgs) once, then per snapshot
 * "ITEM: TIME" [s], "ITEM: TIMESTEP" (the run's step), "ITEM: NUMBER OF ATOMS", "ITEM: BOX
 * BOUNDS ff ff ff" and "ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz", the
 * column names OVITO maps to its particle properties. One file, because OVITO and LAMMPS's
 * read_dump both page through a multi-frame dump. The box is not a simulation box (nothing is
 * periodic, hence ff): the container's walls across (a cylinder's or a box's; the spheres'
 * extent for a bowl or a bare floor) and, in z, from the floor at that snapshot's position (or
 * the lowest sphere bottom, if lower) to the highest sphere top.
 *
 * vtk: a folder with one VTK XML PolyData file per snapshot (frame_KKKKK.vtp, K the snapshot's
 * number in the run file; points = sphere centres, one vertex cell each, point data id, type,
 * radius, velocity, angular_velocity) and STEM.pvd, the collection giving each one's time [s].
 *
 * In both, id is the run file's /particles/all/id (from 0) and type = species + 1 (1 small,
 * 2 intruder: LAMMPS types start at 1). Units CGS: cm, s, cm s^-1, rad s^-1; numbers are
 * written with 17 significant digits, so they read back to the run file's doubles exactly.
 * Every output is checked before any is written and written whole to "<file>.tmp", then renamed.
 * Exit codes: 0 ok, 1 run error (writing), 2 usage or input error. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "commands.h"
#include "dem_runfile.h"
#include "frames.h"
#include "pipeline_util.h"

enum format { FORMAT_NONE, FORMAT_DUMP, FORMAT_VTK };

struct args {
    const char *input, *output;
    enum format format;
    int force, quiet;
    struct frames_selection sel;
};

/* The run file, read through core's reader. */
struct run {
    const char *path;
    char stem[256];
    struct dem_runfile *f;
    size_t n, n_frames;
    int64_t *step;                  /* [F] */
    double *time, *cycles;          /* [F] [s], shaking cycles */
    struct dem_runfile_particles p; /* id, species, radius [cm] */
    struct frames_series cz;        /* container_z: the floor's offset [cm] */
    char kind[32];                  /* [container] kind */
    double floor_z, radius, size_x, size_y, omega; /* [cm], [rad s^-1] */
    double (*x)[3], (*v)[3], (*w)[3];              /* one snapshot's rows */
    struct dem_error err;
};

static void usage(FILE *out)
{
    fprintf(out,
            "usage: regolith export RUN.h5 --format lammps-dump|vtk [-o FILE|DIR]\n"
            "                       [--time T | --cycle C | --frame K | --all] [--force] [--quiet]\n"
            "\n"
            "Write a run's snapshots for other tools, in CGS units (LAMMPS `units cgs`: cm, s,\n"
            "cm/s, rad/s), every number with 17 significant digits:\n"
            "  lammps-dump  one multi-frame LAMMPS text dump (OVITO, LAMMPS read_dump): per snapshot\n"
            "               ITEM: TIME, TIMESTEP, NUMBER OF ATOMS, BOX BOUNDS ff ff ff (the\n"
            "               container's walls across, floor to highest sphere top in z) and\n"
            "               ATOMS id type radius x y z vx vy vz omegax omegay omegaz\n"
            "  vtk          a folder of VTK PolyData files, frame_KKKKK.vtp per snapshot K (points\n"
            "               with id, type, radius, velocity, angular_velocity) and STEM.pvd, the\n"
            "               time series ParaView opens\n"
            "id is the run file's particle id (from 0); type is 1 for small spheres, 2 for the intruder.\n"
            "\n"
            "  --format F       lammps-dump or vtk (required)\n"
            "  -o PATH          lammps-dump: the file (default ./STEM.dump; a folder: STEM.dump in\n"
            "                   it); vtk: the folder, created in an existing one (default ./STEM_vtk)\n"
            "  --time T         the snapshot nearest to time T [s]\n"
            "  --cycle C        the snapshot nearest to shaking cycle C\n"
            "  --frame K        snapshot number K (0 = first)\n"
            "  --all            every snapshot (the default)\n"
            "  --force          replace files that export did not write\n"
            "  -q, --quiet      no summary line on stderr\n"
            "  -h, --help       this help\n"
            "Options take --opt VALUE or --opt=VALUE, spelled out in full.\n"
            "\n"
            "examples:\n"
            "  regolith export quick.h5 --format lammps-dump -o quick.dump   # ovito quick.dump\n"
            "  regolith export quick.h5 --format vtk -o quick_vtk   # paraview quick_vtk/quick.pvd\n"
            "  regolith export quick.h5 --format vtk --frame 0 -o first\n"
            "\n"
            "exit codes: 0 ok, 1 run error (writing), 2 usage or input error\n");
}

/* 0 to go on, 1 after --help, -1 after a message. */
static int parse_args(int argc, char **argv, struct args *a)
{
    memset(a, 0, sizeof *a);
    struct cli_parser cp;
    const struct cli_command *table = cli_find("export");
    const char *v;
    int c, took;
    cli_begin(&cp, "export", argc, argv);
    while ((c = cli_next(&cp, &v)) != CLI_END) {
        if (c == CLI_ERROR) {
            cli_end(&cp);
            return -1;
        }
        char o[64] = "";
        for (const struct cli_option *t = table->opts; t->name; t++)
            if (t->id == c)
                snprintf(o, sizeof o, "--%s", t->name);
        struct dem_error perr = {0};
        if (!strcmp(o, "--help")) {
            cli_end(&cp);
            usage(stdout);
            return 1;
        } else if (!strcmp(o, "--output")) {
            a->output = v;
        } else if (!strcmp(o, "--format")) {
            a->format = !strcmp(v, "lammps-dump") ? FORMAT_DUMP
                        : !strcmp(v, "vtk")       ? FORMAT_VTK
                                                  : FORMAT_NONE;
            if (a->format == FORMAT_NONE) {
                fprintf(stderr, "regolith export: --format: '%s' is not lammps-dump or vtk\n", v);
                cli_end(&cp);
                return -1;
            }
        } else if (!strcmp(o, "--force") || !strcmp(o, "--quiet")) {
            *(o[2] == 'f' ? &a->force : &a->quiet) = 1;
        } else if ((took = frames_take_option(&a->sel, o, v, &perr)) < 0) {
            fprintf(stderr, "regolith export: %s\n", perr.message);
            cli_end(&cp);
            return -1;
        }
    }
    cli_end(&cp);
    if (optind < argc)
        a->input = argv[optind];
    const char *why = !a->input           ? "no run file given"
                      : optind + 1 < argc ? "one run file at a time"
                      : !a->format        ? "give --format lammps-dump or --format vtk"
                      : a->sel.n_given > 1 ? "choose one of --time, --cycle, --frame, --all"
                                           : NULL;
    if (why) {
        fprintf(stderr, "regolith export: %s; see regolith export --help\n", why);
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------- the run file */

static int fail(struct run *r)
{
    dem_error_set(&r->err, DEM_ERR_FORMAT, "%s", dem_runfile_error(r->f));
    return -1;
}

static void run_close(struct run *r)
{
    dem_runfile_close(r->f);
    free(r->step);
    free(r->time);
    free(r->cycles);
    dem_runfile_particles_free(&r->p);
    frames_series_free(&r->cz);
    free(r->x);
    free(r->v);
    free(r->w);
}

/* A /parameters number when the run has it (else *out keeps its value). */
static int parameter(struct run *r, const char *section, const char *key, double *out)
{
    if (!dem_runfile_has_parameter(r->f, section, key))
        return 0;
    return dem_runfile_parameter(r->f, section, key, out) ? fail(r) : 0;
}

static int run_open(struct run *r, const char *path)
{
    memset(r, 0, sizeof *r);
    r->path = path;
    const char *base = strrchr(path, '/');
    snprintf(r->stem, sizeof r->stem, "%s", base ? base + 1 : path);
    char *dot = strrchr(r->stem, '.');
    if (dot && dot != r->stem)
        *dot = 0;
    if (dem_runfile_open(&r->f, path, &r->err)) {
        if (r->err.status == DEM_ERR_FORMAT) /* not HDF5 */
            dem_error_set(&r->err, DEM_ERR_FORMAT, "%s: not a run file (not HDF5; regolith run "
                          "writes run files)", path);
        return -1;
    }
    enum dem_file_kind k = dem_file_kind(path);
    if (k != DEM_FILE_RUN)
        return dem_error_set(&r->err, DEM_ERR_FORMAT, "%s: is %s, not a run file (regolith run "
                             "writes run files)", path,
                             k == DEM_FILE_BED          ? "a bed file"
                             : k == DEM_FILE_CHECKPOINT ? "a checkpoint"
                                                        : "an HDF5 file of another kind"),
               -1;
    if (dem_runfile_snapshots(r->f, &r->step, &r->time, &r->n_frames) ||
        dem_runfile_read_particles(r->f, &r->p) ||
        frames_series_read(r->f, "container_z", &r->cz, &r->err) < 0 ||
        dem_runfile_parameter_text(r->f, "container", "kind", r->kind, sizeof r->kind) ||
        dem_runfile_parameter(r->f, "container", "floor_z", &r->floor_z))
        return r->err.status ? -1 : fail(r);
    if (parameter(r, "container", "radius", &r->radius) ||
        parameter(r, "container", "size_x", &r->size_x) ||
        parameter(r, "container", "size_y", &r->size_y) ||
        parameter(r, "shaking", "omega", &r->omega))
        return -1;
    r->n = r->p.n;
    size_t rows = r->n ? r->n : 1;
    r->cycles = malloc(r->n_frames * sizeof *r->cycles);
    r->x = malloc(rows * sizeof *r->x);
    r->v = malloc(rows * sizeof *r->v);
    r->w = malloc(rows * sizeof *r->w);
    if (!r->cycles || !r->x || !r->v || !r->w)
        return dem_error_set(&r->err, DEM_ERR_NOMEM, "%s: out of memory", path), -1;
    return frames_cycles(r->f, r->n_frames, r->step, r->time, r->omega, r->cycles, &r->err);
}

/* Snapshot k's position, velocity and angular velocity into r->x, r->v, r->w. */
static int read_snapshot(struct run *r, size_t k)
{
    if (dem_runfile_snapshot(r->f, DEM_RUNFILE_POSITION, k, r->n, r->x) ||
        dem_runfile_snapshot(r->f, DEM_RUNFILE_VELOCITY, k, r->n, r->v) ||
        dem_runfile_snapshot(r->f, DEM_RUNFILE_ANGULAR_VELOCITY, k, r->n, r->w))
        return fail(r);
    return 0;
}

static uint64_t particle_id(const struct run *r, size_t i)
{
    return r->p.id ? r->p.id[i] : (uint64_t)i;
}

/* ---------------------------------------------------------------- writing */

/* How the files export writes start: one found at an output path is replaced without --force. */
static const char dump_head[] = "ITEM: UNITS\ncgs\n";
static const char vtk_head[] = "<?xml version=\"1.0\"?>\n<VTKFile ";

static int own_file(const char *path, enum format fmt)
{
    const char *want = fmt == FORMAT_DUMP ? dump_head : vtk_head;
    char head[64] = "";
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    size_t n = fread(head, 1, sizeof head - 1, f);
    fclose(f);
    head[n] = 0;
    return !strncmp(head, want, strlen(want));
}

static int check_file(const char *path, const struct args *a, struct dem_error *err)
{
    const char *inputs[] = {a->input};
    enum pipeline_file_kind ok =
        own_file(path, a->format) ? PIPELINE_FILE_OTHER : PIPELINE_FILE_NONE;
    return pipeline_check_output("-o", path, ok, a->force, inputs, 1, err);
}

/* What one output file holds: snapshots first ... last of r (a .vtp: first == last). */
struct job {
    struct run *r;
    size_t first, last;
    const char *const *names; /* the .pvd's files, [last - first + 1] */
};

/* Write path via "<path>.tmp", its content by body(out, job). */
static int write_file(const char *path, int (*body)(FILE *, const struct job *),
                      const struct job *j, struct dem_error *err)
{
    char tmp[PIPELINE_PATH_EXT + 8];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *out = fopen(tmp, "w");
    if (!out)
        return dem_error_set(err, DEM_ERR_IO, "%s: cannot write: %s", tmp, strerror(errno)), -1;
    int bad = body(out, j);
    int saved = errno;
    if (ferror(out))
        bad = 1;
    if (fclose(out))
        bad = 1, saved = errno;
    if (!bad && rename(tmp, path))
        bad = 1, saved = errno;
    if (!bad)
        return 0;
    remove(tmp);
    if (j->r->err.status)
        return dem_error_set(err, DEM_ERR_FORMAT, "%s", j->r->err.message), -1;
    return dem_error_set(err, DEM_ERR_IO, "%s: cannot write: %s", path, strerror(saved)), -1;
}

/* Snapshot k's box [xlo, xhi, ylo, yhi, zlo, zhi] [cm] (see the file's comment); r->x holds
 * the snapshot. */
static void dump_box(const struct run *r, size_t k, double b[6])
{
    for (int d = 0; d < 3; d++)
        b[2 * d] = r->n ? DBL_MAX : 0, b[2 * d + 1] = r->n ? -DBL_MAX : 0;
    for (size_t i = 0; i < r->n; i++)
        for (int d = 0; d < 3; d++) {
            b[2 * d] = fmin(b[2 * d], r->x[i][d] - r->p.radius[i]);
            b[2 * d + 1] = fmax(b[2 * d + 1], r->x[i][d] + r->p.radius[i]);
        }
    double hx = 0, hy = 0;
    if (!strcmp(r->kind, "cylinder"))
        hx = hy = r->radius;
    else if (!strcmp(r->kind, "box"))
        hx = 0.5 * r->size_x, hy = 0.5 * r->size_y;
    if (hx > 0 && hy > 0) { /* the container's axis is the z axis */
        b[0] = fmin(b[0], -hx), b[1] = fmax(b[1], hx);
        b[2] = fmin(b[2], -hy), b[3] = fmax(b[3], hy);
    }
    double floor = r->floor_z + frames_series_at(&r->cz, r->step[k]);
    if (isfinite(floor))
        b[4] = fmin(b[4], floor);
}

static int dump_body(FILE *out, const struct job *j)
{
    struct run *r = j->r;
    fputs(dump_head, out);
    for (size_t k = j->first; k <= j->last; k++) {
        if (read_snapshot(r, k))
            return -1;
        double b[6];
        dump_box(r, k, b);
        fprintf(out, "ITEM: TIME\n%.17g\nITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\n",
                r->time[k], (long long)r->step[k], r->n);
        fprintf(out, "ITEM: BOX BOUNDS ff ff ff\n%.17g %.17g\n%.17g %.17g\n%.17g %.17g\n", b[0],
                b[1], b[2], b[3], b[4], b[5]);
        fprintf(out, "ITEM: ATOMS id type radius x y z vx vy vz omegax omegay omegaz\n");
        for (size_t i = 0; i < r->n; i++)
            fprintf(out, "%llu %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                    (unsigned long long)particle_id(r, i), r->p.species[i] + 1, r->p.radius[i],
                    r->x[i][0], r->x[i][1], r->x[i][2], r->v[i][0], r->v[i][1], r->v[i][2],
                    r->w[i][0], r->w[i][1], r->w[i][2]);
    }
    return 0;
}

/* One VTK DataArray of n tuples of rows (3 components) or of a column (rows NULL). */
static void vtk_array(FILE *out, const char *name, size_t n, const double (*rows)[3],
                      const double *col)
{
    fprintf(out, "        <DataArray type=\"Float64\" Name=\"%s\"%s format=\"ascii\">\n", name,
            rows ? " NumberOfComponents=\"3\"" : "");
    for (size_t i = 0; i < n; i++)
        if (rows)
            fprintf(out, "          %.17g %.17g %.17g\n", rows[i][0], rows[i][1], rows[i][2]);
        else
            fprintf(out, "          %.17g\n", col[i]);
    fprintf(out, "        </DataArray>\n");
}

static int vtp_body(FILE *out, const struct job *j)
{
    struct run *r = j->r;
    size_t k = j->first, n = r->n;
    if (read_snapshot(r, k))
        return -1;
    fprintf(out, "%sversion=\"1.0\" type=\"PolyData\" byte_order=\"LittleEndian\">\n", vtk_head);
    fprintf(out, "  <!-- regolith export: snapshot %zu, step %lld; CGS units: position and radius "
                 "cm, velocity cm/s, angular_velocity rad/s, TimeValue s; type 1 small sphere, "
                 "2 intruder -->\n  <PolyData>\n    <FieldData>\n      <DataArray type=\"Float64\" "
                 "Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">%.17g</DataArray>\n"
                 "    </FieldData>\n",
            k, (long long)r->step[k], r->time[k]);
    fprintf(out, "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\">\n      <PointData "
                 "Scalars=\"radius\" Vectors=\"velocity\">\n        <DataArray type=\"Int64\" "
                 "Name=\"id\" format=\"ascii\">\n", n, n);
    for (size_t i = 0; i < n; i++)
        fprintf(out, "          %llu\n", (unsigned long long)particle_id(r, i));
    fprintf(out, "        </DataArray>\n        <DataArray type=\"Int32\" Name=\"type\" "
                 "format=\"ascii\">\n");
    for (size_t i = 0; i < n; i++)
        fprintf(out, "          %d\n", r->p.species[i] + 1);
    fprintf(out, "        </DataArray>\n");
    vtk_array(out, "radius", n, NULL, r->p.radius);
    vtk_array(out, "velocity", n, (const double(*)[3])r->v, NULL);
    vtk_array(out, "angular_velocity", n, (const double(*)[3])r->w, NULL);
    fprintf(out, "      </PointData>\n      <Points>\n");
    vtk_array(out, "position", n, (const double(*)[3])r->x, NULL);
    fprintf(out, "      </Points>\n      <Verts>\n        <DataArray type=\"Int64\" "
                 "Name=\"connectivity\" format=\"ascii\">\n");
    for (size_t i = 0; i < n; i++)
        fprintf(out, "          %zu\n", i);
    fprintf(out, "        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" "
                 "format=\"ascii\">\n");
    for (size_t i = 0; i < n; i++)
        fprintf(out, "          %zu\n", i + 1);
    fprintf(out, "        </DataArray>\n      </Verts>\n    </Piece>\n  </PolyData>\n"
                 "</VTKFile>\n");
    return 0;
}

static int pvd_body(FILE *out, const struct job *j)
{
    fprintf(out, "%stype=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "  <!-- regolith export: each snapshot's file and its time [s] -->\n"
                 "  <Collection>\n", vtk_head);
    for (size_t k = j->first; k <= j->last; k++)
        fprintf(out, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"%s\"/>\n",
                j->r->time[k], j->names[k - j->first]);
    fprintf(out, "  </Collection>\n</VTKFile>\n");
    return 0;
}

/* ---------------------------------------------------------------- the command */

static int export_dump(struct run *r, const struct args *a, size_t first, size_t last,
                       char *where, struct dem_error *err)
{
    struct stat st;
    if (!a->output)
        snprintf(where, PIPELINE_PATH, "%s.dump", r->stem);
    else if (!stat(a->output, &st) && S_ISDIR(st.st_mode))
        snprintf(where, PIPELINE_PATH, "%s/%s.dump", a->output, r->stem);
    else
        snprintf(where, PIPELINE_PATH, "%s", a->output);
    if (check_file(where, a, err))
        return EXIT_USAGE;
    struct job j = {r, first, last, NULL};
    return write_file(where, dump_body, &j, err) ? EXIT_RUN_ERROR : EXIT_OK;
}

/* The folder: an existing one, or one created in an existing writable folder; its files are
 * checked before the first is written. */
static int export_vtk(struct run *r, const struct args *a, size_t first, size_t last,
                      char *where, struct dem_error *err)
{
    char dir[PIPELINE_PATH], file[PIPELINE_PATH_EXT];
    snprintf(dir, sizeof dir, "%s", a->output ? a->output : "");
    if (!a->output)
        snprintf(dir, sizeof dir, "%s_vtk", r->stem);
    size_t n_out = last - first + 1, len = strlen(dir);
    while (len > 1 && dir[len - 1] == '/')
        dir[--len] = 0;
    struct stat st;
    int exists = !stat(dir, &st);
    if (exists && !S_ISDIR(st.st_mode))
        return dem_error_set(err, DEM_ERR_INVALID, "-o %s: exists and is not a folder (--format "
                             "vtk writes a folder of files)", dir), EXIT_USAGE;
    if (!exists && check_file(dir, a, err))
        return EXIT_USAGE;
    char(*names)[32] = malloc(n_out * sizeof *names);
    const char **list = malloc(n_out * sizeof *list);
    int rc = !names || !list ? EXIT_RUN_ERROR : EXIT_OK;
    if (rc)
        dem_error_set(err, DEM_ERR_NOMEM, "out of memory for %zu file names", n_out);
    for (size_t k = first; !rc && k <= last; k++) {
        snprintf(names[k - first], sizeof names[0], "frame_%05zu.vtp", k);
        list[k - first] = names[k - first];
        snprintf(file, sizeof file, "%s/%s", dir, names[k - first]);
        if (exists && check_file(file, a, err))
            rc = EXIT_USAGE;
    }
    snprintf(where, PIPELINE_PATH, "%s/%s.pvd", dir, r->stem);
    if (!rc && exists && check_file(where, a, err))
        rc = EXIT_USAGE;
    if (!rc && !exists && mkdir(dir, 0777))
        rc = EXIT_RUN_ERROR,
        dem_error_set(err, DEM_ERR_IO, "cannot create folder %s: %s", dir, strerror(errno));
    for (size_t k = first; !rc && k <= last; k++) {
        struct job j = {r, k, k, NULL};
        snprintf(file, sizeof file, "%s/%s", dir, names[k - first]);
        rc = write_file(file, vtp_body, &j, err) ? EXIT_RUN_ERROR : EXIT_OK;
    }
    struct job all = {r, first, last, list};
    if (!rc && write_file(where, pvd_body, &all, err))
        rc = EXIT_RUN_ERROR;
    free(names);
    free(list);
    return rc;
}

int cmd_export(int argc, char **argv)
{
    struct args a;
    int pa = parse_args(argc, argv, &a);
    if (pa)
        return pa > 0 ? EXIT_OK : EXIT_USAGE;
    struct run r;
    struct dem_error err = {0};
    char where[PIPELINE_PATH];
    size_t first = 0, last = 0;
    int rc = EXIT_USAGE;
    if (run_open(&r, a.input)) {
        fprintf(stderr, "regolith export: %s\n", r.err.message);
        goto done;
    }
    if (frames_resolve(&a.sel, r.path, r.n_frames, r.time, r.cycles, r.omega, 1, &first, &last,
                       &err)) {
        fprintf(stderr, "regolith export: %s\n", err.message);
        goto done;
    }
    rc = a.format == FORMAT_DUMP ? export_dump(&r, &a, first, last, where, &err)
                                 : export_vtk(&r, &a, first, last, where, &err);
    if (rc)
        fprintf(stderr, "regolith export: %s\n", err.message);
    else if (!a.quiet)
        fprintf(stderr, "export: %zu snapshot%s of %zu spheres to %s (%s; %s)\n",
                last - first + 1, last > first ? "s" : "", r.n, where,
                a.format == FORMAT_DUMP ? "LAMMPS dump, units cgs" : "VTK PolyData, CGS",
                a.format == FORMAT_DUMP ? "OVITO opens it" : "ParaView opens the .pvd");
done:
    run_close(&r);
    return rc;
}
