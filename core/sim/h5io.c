/* SPDX-License-Identifier: MIT
 * Small HDF5 helpers shared by the core's writers and readers: datasets of numbers with
 * optional chunking, deflate and Fletcher-32 checksums, scalar and string attributes, and the
 * translation of HDF5's error stack into our messages (HDF5's automatic printing is off). */
#include <errno.h>
#include <fcntl.h>
#include <pwd.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/statvfs.h>
#include <time.h>
#include <unistd.h>

#include "dem_sim.h"
#include "h5io.h"
#include "runfile_layout.h"

void h5io_quiet(void)
{
    /* REGOLITH_HDF5_DEBUG=1 keeps HDF5's own error trace on stderr, for diagnosis */
    if (!getenv("REGOLITH_HDF5_DEBUG"))
        H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static herr_t walk_cb(unsigned n, const H5E_error2_t *e, void *data)
{
    char *buf = data;
    if (n == 0 && e->desc)
        snprintf(buf, 200, "%s", e->desc);
    return 0;
}

const char *h5io_last_error(char buf[200])
{
    buf[0] = 0;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk_cb, buf);
    if (!buf[0])
        snprintf(buf, 200, "unknown HDF5 error");
    return buf;
}

int h5io_append_detail(struct dem_error *e)
{
    char buf[200];
    h5io_last_error(buf);
    H5Eclear2(H5E_DEFAULT);
    if (strcmp(buf, "unknown HDF5 error") != 0)
        dem_error_append(e, e ? e->status : 0, " (HDF5: %s)", buf);
    return e ? e->status : 0;
}

hid_t h5io_group(hid_t parent, const char *name)
{
    return H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}

int h5io_write(hid_t parent, const char *name, hid_t type, int rank, const hsize_t *dims,
               const void *data, int compress)
{
    hsize_t total = 1;
    for (int i = 0; i < rank; i++)
        total *= dims[i];
    hid_t space = H5Screate_simple(rank, dims, NULL);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (space < 0 || dcpl < 0)
        goto fail;
    if (compress && total > 0) {
        hsize_t chunk[8];
        hsize_t budget = 1 << 16; /* ~64k elements per chunk */
        for (int i = rank - 1; i >= 0; i--) {
            chunk[i] = dims[i] < budget ? dims[i] : budget;
            if (chunk[i] == 0)
                chunk[i] = 1;
            budget = budget / chunk[i] ? budget / chunk[i] : 1;
        }
        H5Pset_chunk(dcpl, rank, chunk);
        H5Pset_fletcher32(dcpl);
        H5Pset_shuffle(dcpl);
        H5Pset_deflate(dcpl, 4);
    }
    hid_t d = H5Dcreate2(parent, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (d < 0)
        goto fail;
    herr_t st = total ? H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    return st < 0 ? -1 : 0;
fail:
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (space >= 0)
        H5Sclose(space);
    return -1;
}

/* Strings are written as variable-length UTF-8 (h5py reads them as str, not bytes); the
 * readers below also take the fixed-length strings of run files written before. */
static hid_t vlen_utf8(void)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t >= 0 && (H5Tset_size(t, H5T_VARIABLE) < 0 || H5Tset_cset(t, H5T_CSET_UTF8) < 0)) {
        H5Tclose(t);
        return -1;
    }
    return t;
}

int h5io_write_string(hid_t parent, const char *name, const char *text)
{
    hid_t t = vlen_utf8();
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t d = t >= 0 && space >= 0
                  ? H5Dcreate2(parent, name, t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)
                  : -1;
    herr_t st = d >= 0 ? H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &text) : -1;
    if (d >= 0)
        H5Dclose(d);
    if (space >= 0)
        H5Sclose(space);
    if (t >= 0)
        H5Tclose(t);
    return st < 0 ? -1 : 0;
}

/* A string of n bytes (its NUL apart) stored in obj's file: it must fit in the file and under
 * H5IO_MAX_STRING (issue 24 item 8: a corrupt size of 4 GB was allocated and filled). */
static int string_size_ok(hid_t obj, size_t n, struct dem_error *err)
{
    hid_t f = H5Iget_file_id(obj);
    hsize_t fsize = 0;
    if (f < 0 || H5Fget_filesize(f, &fsize) < 0)
        fsize = 0;
    if (f >= 0)
        H5Fclose(f);
    if (n > H5IO_MAX_STRING || n > fsize) {
        dem_error_set(err, DEM_ERR_FORMAT, "a string of %zu bytes: more than %s (%llu bytes)", n,
                     n > H5IO_MAX_STRING ? "the limit for a string" : "the file holds",
                     n > H5IO_MAX_STRING ? (unsigned long long)H5IO_MAX_STRING
                                         : (unsigned long long)fsize);
        return 0;
    }
    return 1;
}

int h5io_extent_ok(hid_t parent, const char *name, unsigned long long n, size_t size,
                   struct dem_error *err)
{
    hid_t d = H5Dopen2(parent, name, H5P_DEFAULT);
    if (d < 0)
        return dem_error_set(err, DEM_ERR_FORMAT, "%s: missing", name), 0;
    hid_t dcpl = H5Dget_create_plist(d);
    int nf = dcpl >= 0 ? H5Pget_nfilters(dcpl) : -1;
    if (dcpl >= 0)
        H5Pclose(dcpl);
    double stored = (double)H5Dget_storage_size(d);
    H5Dclose(d);
    double bytes = (double)n * (double)size, can = nf > 0 ? stored * H5IO_MAX_RATIO : stored;
    if (nf < 0 || bytes > can || bytes > (double)H5IO_MAX_BYTES) {
        dem_error_set(err, DEM_ERR_FORMAT,
                      "%s: %llu elements of %zu bytes: more than %s (%.0f bytes)", name, n, size,
                      bytes > (double)H5IO_MAX_BYTES ? "the limit for one dataset"
                      : nf > 0 ? "its stored bytes can hold, deflated at most 1032:1"
                               : "it stores",
                      bytes > (double)H5IO_MAX_BYTES ? (double)H5IO_MAX_BYTES : can);
        return 0;
    }
    return 1;
}

/* The string held by an attribute (is_attr) or scalar dataset of either string kind, in a
 * malloc'd buffer; NULL if it is missing, not a string or longer than the file or
 * H5IO_MAX_STRING (err, if not NULL, says which). */
static char *read_any_string(hid_t obj, int is_attr, struct dem_error *err)
{
    hid_t ft = is_attr ? H5Aget_type(obj) : H5Dget_type(obj);
    if (ft < 0)
        return NULL;
    char *out = NULL;
    if (H5Tget_class(ft) != H5T_STRING) {
        H5Tclose(ft);
        return NULL;
    }
    /* a variable-length string is read from the file's global heap, whose objects HDF5 bounds
     * by their collection in the file (H5Dvlen_get_buf_size, which could tell its size first,
     * writes past its own buffer on a scalar string in HDF5 1.10.8); a fixed-length one has
     * the size its type says, checked below before the allocation */
    if (H5Tis_variable_str(ft) > 0) {
        char *s = NULL;
        hid_t mt = vlen_utf8();
        H5Tset_cset(mt, H5Tget_cset(ft));
        herr_t st = is_attr ? H5Aread(obj, mt, &s)
                            : H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, &s);
        if (st >= 0 && s && string_size_ok(obj, strlen(s), err)) {
            size_t n = strlen(s);
            out = malloc(n + 1);
            if (out)
                memcpy(out, s, n + 1);
        }
        if (s)
            H5free_memory(s);
        H5Tclose(mt);
    } else {
        size_t n = H5Tget_size(ft);
        if (!string_size_ok(obj, n, err)) {
            H5Tclose(ft);
            return NULL;
        }
        out = calloc(n + 1, 1);
        hid_t mt = H5Tcopy(H5T_C_S1);
        H5Tset_size(mt, n + 1);
        H5Tset_strpad(mt, H5T_STR_NULLTERM);
        H5Tset_cset(mt, H5Tget_cset(ft));
        herr_t st = is_attr ? H5Aread(obj, mt, out)
                            : H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, out);
        if (out && st < 0) {
            free(out);
            out = NULL;
        }
        H5Tclose(mt);
    }
    H5Tclose(ft);
    return out;
}

char *h5io_read_string_e(hid_t parent, const char *name, struct dem_error *err)
{
    hid_t d = H5Dopen2(parent, name, H5P_DEFAULT);
    if (d < 0)
        return NULL;
    char *s = read_any_string(d, 0, err);
    H5Dclose(d);
    if (!s && err && err->message[0])
        dem_error_prefix(err, "%s: ", name);
    return s;
}

char *h5io_read_string(hid_t parent, const char *name)
{
    return h5io_read_string_e(parent, name, NULL);
}

int h5io_read_attr_string(hid_t obj, const char *name, char *buf, size_t cap)
{
    if (H5Aexists(obj, name) <= 0)
        return -1;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    char *s = a >= 0 ? read_any_string(a, 1, NULL) : NULL;
    if (a >= 0)
        H5Aclose(a);
    if (!s)
        return -1;
    int fits = strlen(s) < cap;
    if (fits)
        memcpy(buf, s, strlen(s) + 1);
    free(s);
    return fits ? 0 : -1;
}

int h5io_attr(hid_t obj, const char *name, hid_t type, const void *value)
{
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    herr_t st = a >= 0 ? H5Awrite(a, type, value) : -1;
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(space);
    return st < 0 ? -1 : 0;
}

int h5io_attr_array(hid_t obj, const char *name, hid_t type, hsize_t n, const void *value)
{
    hid_t space = H5Screate_simple(1, &n, NULL);
    hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    herr_t st = a >= 0 ? H5Awrite(a, type, value) : -1;
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(space);
    return st < 0 ? -1 : 0;
}

int h5io_attr_string(hid_t obj, const char *name, const char *text)
{
    return h5io_attr_strings(obj, name, 0, &text);
}

int h5io_attr_strings(hid_t obj, const char *name, hsize_t n, const char *const *texts)
{
    hid_t t = vlen_utf8();
    hid_t space = n ? H5Screate_simple(1, &n, NULL) : H5Screate(H5S_SCALAR);
    hid_t a = t >= 0 && space >= 0 ? H5Acreate2(obj, name, t, space, H5P_DEFAULT, H5P_DEFAULT)
                                   : -1;
    herr_t st = a >= 0 ? H5Awrite(a, t, texts) : -1;
    if (a >= 0)
        H5Aclose(a);
    if (space >= 0)
        H5Sclose(space);
    if (t >= 0)
        H5Tclose(t);
    return st < 0 ? -1 : 0;
}

/* Does a file's datatype convert to the memory type without surprises? The same class, and for
 * numbers the same size: a corrupt file can declare a float of millions of bits, which HDF5
 * converts by reading past its own buffers. */
static int type_ok(hid_t ftype, hid_t mtype)
{
    H5T_class_t fc = H5Tget_class(ftype), mc = H5Tget_class(mtype);
    if (fc != mc)
        return 0;
    return fc == H5T_STRING || H5Tget_size(ftype) == H5Tget_size(mtype);
}

/* Is the data stored as written? Every chunk went through every filter (a corrupt chunk index
 * can mark deflate and the Fletcher-32 check as skipped for a chunk, and HDF5 then copies the
 * compressed bytes as if they were the data, past their end); without filters the data must be
 * stored whole. With every filter applied, Fletcher-32 checks what is decoded. */
static int storage_ok(hid_t d, size_t bytes)
{
    hid_t dcpl = H5Dget_create_plist(d);
    if (dcpl < 0)
        return 0;
    int nf = H5Pget_nfilters(dcpl);
    H5D_layout_t layout = H5Pget_layout(dcpl);
    hsize_t chunk[H5S_MAX_RANK], dims[H5S_MAX_RANK], maxdims[H5S_MAX_RANK];
    int crank = layout == H5D_CHUNKED ? H5Pget_chunk(dcpl, H5S_MAX_RANK, chunk) : 0;
    H5Pclose(dcpl);
    if (nf < 0 || crank < 0)
        return 0;
    hid_t space = H5Dget_space(d);
    int rank = space >= 0 ? H5Sget_simple_extent_dims(space, dims, maxdims) : -1;
    /* HDF5 never writes a chunk larger than a fixed dimension; a corrupt one is read past */
    int ok = rank >= 0 && (layout != H5D_CHUNKED || crank == rank);
    for (int i = 0; ok && layout == H5D_CHUNKED && i < rank; i++)
        ok = maxdims[i] == H5S_UNLIMITED || chunk[i] <= maxdims[i];
    if (ok && nf == 0)
        ok = !bytes || (size_t)H5Dget_storage_size(d) >= bytes;
    else if (ok && layout != H5D_CHUNKED)
        ok = 0;
    hsize_t n_chunks = 0;
    if (ok && nf > 0)
        ok = H5Dget_num_chunks(d, space, &n_chunks) >= 0;
    for (hsize_t i = 0; ok && nf > 0 && i < n_chunks; i++) {
        hsize_t offset[H5S_MAX_RANK];
        unsigned mask = 1;
        haddr_t addr;
        hsize_t size;
        ok = H5Dget_chunk_info(d, space, i, offset, &mask, &addr, &size) >= 0 && mask == 0;
    }
    if (space >= 0)
        H5Sclose(space);
    return ok;
}

int h5io_read_attr_n(hid_t obj, const char *name, hid_t type, size_t n_expected, void *value)
{
    if (H5Aexists(obj, name) <= 0)
        return -1;
    hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
    if (a < 0)
        return -1;
    hid_t space = H5Aget_space(a), ftype = H5Aget_type(a);
    hssize_t n = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
    herr_t st = -1;
    if (n >= 0 && (size_t)n == n_expected && ftype >= 0 && type_ok(ftype, type))
        st = H5Aread(a, type, value);
    if (ftype >= 0)
        H5Tclose(ftype);
    if (space >= 0)
        H5Sclose(space);
    H5Aclose(a);
    return st < 0 ? -1 : 0;
}

int h5io_read_attr(hid_t obj, const char *name, hid_t type, void *value)
{
    return h5io_read_attr_n(obj, name, type, 1, value);
}

int h5io_read(hid_t parent, const char *name, hid_t type, size_t n_expected, void *data)
{
    hid_t d = H5Dopen2(parent, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    hid_t space = H5Dget_space(d), ftype = H5Dget_type(d);
    hssize_t n = H5Sget_simple_extent_npoints(space);
    herr_t st = -1;
    if (n >= 0 && (size_t)n == n_expected && ftype >= 0 && type_ok(ftype, type) &&
        storage_ok(d, (size_t)n * H5Tget_size(ftype)))
        st = n ? H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
    if (ftype >= 0)
        H5Tclose(ftype);
    H5Sclose(space);
    H5Dclose(d);
    return st < 0 ? -1 : 0;
}

long long h5io_count(hid_t parent, const char *name)
{
    hid_t d = H5Dopen2(parent, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    hid_t space = H5Dget_space(d);
    hssize_t n = H5Sget_simple_extent_npoints(space);
    H5Sclose(space);
    H5Dclose(d);
    return (long long)n;
}

hid_t h5io_mem_create(void)
{
    static unsigned serial;
    char name[64];
    snprintf(name, sizeof name, "regolith-memory-file-%u", serial++);
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0)
        return -1;
    hid_t f = -1;
    if (H5Pset_fapl_core(fapl, (size_t)1 << 22, 0) >= 0)
        f = H5Fcreate(name, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    return f;
}

void h5io_dir_of(const char *path, char *dir, size_t n)
{
    snprintf(dir, n, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash)
        slash[slash == dir ? 1 : 0] = 0; /* "/x" -> "/" */
    else
        snprintf(dir, n, ".");
}

static double free_bytes_of_dir(const char *path)
{
    char dir[DEM_PATH_EXT_LEN];
    h5io_dir_of(path, dir, sizeof dir);
    struct statvfs v;
    if (statvfs(dir, &v))
        return 0;
    return (double)v.f_bavail * (double)v.f_frsize;
}

static void fmt_size(double bytes, char *buf, size_t n)
{
    if (bytes < 1e6)
        snprintf(buf, n, "%.0f kB", ceil(bytes / 1e3));
    else
        snprintf(buf, n, "%.1f MB", bytes / 1e6);
}

int h5io_mem_commit(hid_t f, const char *path, struct dem_error *err)
{
    char e[200];
    /* the flush writes the superblock's end-of-file address into the image */
    ssize_t size = H5Fflush(f, H5F_SCOPE_GLOBAL) < 0 ? -1 : H5Fget_file_image(f, NULL, 0);
    void *image = size > 0 ? malloc((size_t)size) : NULL;
    int got = image && H5Fget_file_image(f, image, (size_t)size) == size;
    if (!got)
        dem_error_set(err, DEM_ERR_IO, "%s: assembling the file failed: %s", path,
                      image || size <= 0 ? h5io_last_error(e) : "out of memory");
    if (H5Fclose(f) < 0 && got) {
        dem_error_set(err, DEM_ERR_IO, "%s: assembling the file failed: %s", path,
                      h5io_last_error(e));
        got = 0;
    }
    if (!got) {
        free(image);
        return -1;
    }
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd < 0) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
        free(image);
        return -1;
    }
    const char *p = image;
    size_t left = (size_t)size;
    int bad = 0;
    while (left && !bad) {
        ssize_t w = write(fd, p, left);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0) {
            bad = w < 0 ? errno : ENOSPC;
            break;
        }
        p += w;
        left -= (size_t)w;
    }
    if (!bad && fsync(fd))
        bad = errno;
    if (close(fd) && !bad)
        bad = errno;
    free(image);
    if (!bad)
        return 0;
    remove(path);
    char need[32], avail[32];
    fmt_size((double)size, need, sizeof need);
    fmt_size(free_bytes_of_dir(path), avail, sizeof avail);
    if (bad == ENOSPC || bad == EDQUOT)
        dem_error_set(err, DEM_ERR_IO, "%s writing %s (needs ~%s, %s free)",
                      bad == ENOSPC ? "no space left on device" : "disk quota exceeded", path, need,
                      avail);
    else if (bad == EFBIG)
        dem_error_set(err, DEM_ERR_IO,
                      "file size limit exceeded writing %s (needs ~%s; see ulimit -f)", path, need);
    else
        dem_error_set(err, DEM_ERR_IO, "writing %s failed: %s", path, strerror(bad));
    return -1;
}

/* ---- units and provenance ---- */

int h5io_unit(hid_t obj, const char *unit)
{
    /* H5MD 1.1's units module asks for a scalar ASCII string; it is written variable-length
     * (ASCII) like every other string here, because h5py returns fixed-length strings as bytes
     * and H5MD readers that compare the attribute with str (MDAnalysis 2.4) then know no unit
     * at all, not even "s". */
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    int rc = h5io_attr(obj, RF_UNIT, t, &unit);
    H5Tclose(t);
    return rc;
}

static struct {
    char author[256];
    char *command_line;
    char start[40];
} prov;

static void iso_now(char *buf, size_t n)
{
    time_t t = time(NULL);
    struct tm tm;
    if (!gmtime_r(&t, &tm) || !strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm))
        snprintf(buf, n, "unknown");
}

void dem_provenance_set(const char *author, const char *command_line)
{
    const char *a = author && *author ? author : getenv("USER");
    if (!a || !*a) {
        struct passwd *pw = getpwuid(getuid());
        a = pw && pw->pw_name ? pw->pw_name : "unknown";
    }
    snprintf(prov.author, sizeof prov.author, "%s", a);
    free(prov.command_line);
    prov.command_line = NULL;
    if (command_line) {
        size_t n = strlen(command_line);
        prov.command_line = malloc(n + 1);
        if (prov.command_line)
            memcpy(prov.command_line, command_line, n + 1);
    }
    iso_now(prov.start, sizeof prov.start);
}

const char *h5io_author(void)
{
    if (!prov.author[0])
        dem_provenance_set(NULL, NULL);
    return prov.author;
}

int h5io_provenance(hid_t file)
{
    char host[256] = "unknown", end[40];
    if (gethostname(host, sizeof host - 1))
        snprintf(host, sizeof host, "unknown");
    host[sizeof host - 1] = 0;
    const char *author = h5io_author();
    iso_now(end, sizeof end);
    hid_t g = h5io_group(file, RF_PROVENANCE);
    int bad = g < 0 || h5io_attr_string(g, RF_AUTHOR, author) ||
              h5io_attr_string(g, "command_line", prov.command_line ? prov.command_line : "") ||
              h5io_attr_string(g, "host", host) || h5io_attr_string(g, "start_time", prov.start) ||
              h5io_attr_string(g, "end_time", end) ||
              h5io_attr_string(g, "program_version", REGOLITH_VERSION) ||
              h5io_attr_string(g, "git_revision", dem_git_revision());
    if (g >= 0)
        H5Gclose(g);
    return bad ? -1 : 0;
}
