/* SPDX-License-Identifier: MIT
 * Safe writes of the pipelines' own files (pipeline_write.h). */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "pipeline_util.h"
#include "pipeline_write.h"

int pipeline_open_nofollow(const char *path, int append)
{
    int flags = O_WRONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC | (append ? O_APPEND : O_TRUNC);
    int fd = open(path, flags, 0666);
    if (fd < 0 && errno == ELOOP) { /* a link at the name: replace the link, not its target */
        if (unlink(path))
            return -1;
        fd = open(path, flags | O_EXCL, 0666);
    }
    return fd;
}

int pipeline_errno_is_space(int e)
{
    return e == ENOSPC || e == EDQUOT || e == EFBIG;
}

void pipeline_write_error(struct dem_error *err, const char *path, int e)
{
    if (e == ENOSPC)
        dem_error_set(err, DEM_ERR_IO, "no space left on device writing %s", path);
    else if (e == EDQUOT)
        dem_error_set(err, DEM_ERR_IO, "disk quota exceeded writing %s", path);
    else if (e == EFBIG)
        dem_error_set(err, DEM_ERR_IO, "file size limit exceeded writing %s (see ulimit -f)",
                      path);
    else
        dem_error_set(err, DEM_ERR_IO, "writing %s failed: %s", path, strerror(e ? e : EIO));
}

/* PATH.tmp into tmp (PIPELINE_PATH_EXT bytes): 0, or -1 if too long */
static int tmp_name(const char *path, char tmp[PIPELINE_PATH_EXT])
{
    return dem_format(tmp, PIPELINE_PATH_EXT, "%s.tmp", path) ? -1 : 0;
}

FILE *pipeline_tmp_open(const char *path, struct dem_error *err)
{
    char tmp[PIPELINE_PATH_EXT];
    if (tmp_name(path, tmp)) {
        dem_error_set(err, DEM_ERR_INVALID, "%s: path too long", path);
        return NULL;
    }
    if (unlink(tmp) && errno != ENOENT) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot remove the stale temporary file: %s", tmp,
                      strerror(errno));
        return NULL;
    }
    int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) {
        int e = errno;
        if (fd >= 0) {
            close(fd);
            unlink(tmp);
        }
        if (pipeline_errno_is_space(e))
            pipeline_write_error(err, tmp, e);
        else
            dem_error_set(err, DEM_ERR_IO, "%s: cannot create: %s", tmp, strerror(e));
    }
    return f;
}

void pipeline_tmp_abort(FILE *f, const char *path)
{
    char tmp[PIPELINE_PATH_EXT];
    if (f)
        fclose(f);
    if (!tmp_name(path, tmp))
        unlink(tmp);
}

/* fsync path's folder, so the rename survives a crash; failures are not errors (some file
 * systems refuse to sync a folder). */
static void sync_folder(const char *path)
{
    char dir[PIPELINE_PATH];
    pipeline_folder_of(path, &dir);
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
}

int pipeline_tmp_close(FILE *f, const char *path, struct dem_error *err)
{
    char tmp[PIPELINE_PATH_EXT];
    int e = tmp_name(path, tmp) ? ENAMETOOLONG : 0;
    errno = 0;
    if (!e && (fflush(f) || ferror(f)))
        e = errno ? errno : EIO;
    if (!e && fsync(fileno(f)))
        e = errno;
    if (fclose(f) && !e)
        e = errno ? errno : EIO;
    if (!e)
        return 0;
    unlink(tmp);
    pipeline_write_error(err, tmp, e);
    return -1;
}

int pipeline_tmp_rename(const char *path, struct dem_error *err)
{
    char tmp[PIPELINE_PATH_EXT];
    if (tmp_name(path, tmp) || rename(tmp, path)) {
        int e = errno;
        unlink(tmp);
        dem_error_set(err, DEM_ERR_IO, "cannot rename %s to %s: %s", tmp, path, strerror(e));
        return -1;
    }
    sync_folder(path);
    return 0;
}

int pipeline_tmp_commit(FILE *f, const char *path, struct dem_error *err)
{
    if (pipeline_tmp_close(f, path, err))
        return -1;
    return pipeline_tmp_rename(path, err);
}

int pipeline_write_tmp(const char *path, const void *data, size_t n, struct dem_error *err)
{
    FILE *f = pipeline_tmp_open(path, err);
    if (!f)
        return -1;
    errno = 0;
    if (n && fwrite(data, 1, n, f) != n) {
        int e = errno ? errno : EIO;
        char tmp[PIPELINE_PATH_EXT];
        pipeline_tmp_abort(f, path);
        pipeline_write_error(err, tmp_name(path, tmp) ? path : tmp, e);
        return -1;
    }
    return pipeline_tmp_close(f, path, err);
}
