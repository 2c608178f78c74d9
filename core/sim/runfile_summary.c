/* SPDX-License-Identifier: MIT
 * A measured group in a finished run file's /summary (dem_runfile_put_summary_group): numbers a
 * caller measured from the run file itself (the pipelines' convection pattern, issue 14), kept
 * beside the run's own summary. Core stores them and does not interpret them. The run file is
 * never changed in place: it is copied to "<path>.tmp", the group written there, the copy
 * flushed (fsync) and renamed over path, so an interruption leaves the old file whole. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "sim_internal.h"
#include "dem_runfile.h"
#include "h5io.h"

/* Copy src to dst byte for byte and fsync it. 0 ok, else errno. */
static int copy_file(const char *src, const char *dst)
{
    int in = open(src, O_RDONLY), out = -1, e = 0;
    if (in < 0)
        return errno;
    out = open(dst, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0) {
        e = errno;
        close(in);
        return e;
    }
    char buf[1 << 16];
    for (;;) {
        ssize_t n = read(in, buf, sizeof buf);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            e = n < 0 ? errno : 0;
            break;
        }
        for (ssize_t done = 0; done < n && !e;) {
            ssize_t w = write(out, buf + done, (size_t)(n - done));
            if (w < 0 && errno != EINTR)
                e = errno;
            else if (w > 0)
                done += w;
        }
        if (e)
            break;
    }
    if (!e && fsync(out))
        e = errno;
    if (close(out) && !e)
        e = errno;
    close(in);
    return e;
}

enum dem_status dem_runfile_put_summary_group(const char *path, const char *group, size_t n,
                                              const char *const *names, const double *values,
                                              const char *note, struct dem_error *err)
{
    if (!path || !group || !*group || strchr(group, '/') || (n && (!names || !values))) {
        return dem_error_set(err, DEM_ERR_INVALID,
                             "put_summary_group: a path, a group name without '/', and n names "
                             "and values are needed");
    }
    h5io_quiet();
    char tmp[DEM_PATH_EXT_LEN], e[200];
    if (strlen(path) >= DEM_PATH_LEN || dem_format(tmp, sizeof tmp, "%s.tmp", path))
        return dem_error_set(err, DEM_ERR_INVALID, "%.200s...: path too long", path);
    int ce = copy_file(path, tmp);
    if (ce) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot copy the run file to %s: %s", path, tmp,
                      strerror(ce));
        remove(tmp);
        return DEM_ERR_IO;
    }
    hid_t f = H5Fopen(tmp, H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t s = f < 0 ? -1 : H5Gopen2(f, "summary", H5P_DEFAULT);
    int bad = s < 0;
    if (!bad && H5Lexists(s, group, H5P_DEFAULT) > 0)
        bad = H5Ldelete(s, group, H5P_DEFAULT) < 0;
    hid_t g = bad ? -1 : h5io_group(s, group);
    bad |= g < 0;
    for (size_t i = 0; i < n && !bad; i++)
        bad = h5io_attr(g, names[i], H5T_NATIVE_DOUBLE, &values[i]);
    if (!bad && note)
        bad = h5io_attr_string(g, "note", note);
    if (g >= 0)
        H5Gclose(g);
    if (s >= 0)
        H5Gclose(s);
    if (f >= 0 && H5Fclose(f) < 0)
        bad = 1;
    if (bad) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot write /summary/%s: %s", path, group,
                      h5io_last_error(e));
        remove(tmp);
        return DEM_ERR_IO;
    }
    int fd = open(tmp, O_RDONLY);
    int synced = fd >= 0 && !fsync(fd);
    if (fd >= 0)
        close(fd);
    if (!synced || rename(tmp, path)) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot put the run file with /summary/%s in place: %s",
                      path, group, strerror(errno));
        remove(tmp);
        return DEM_ERR_IO;
    }
    return DEM_OK;
}
