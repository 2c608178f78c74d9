/* SPDX-License-Identifier: MIT
 * One writer at a time in a sweep folder (issue 24, item 2): DIR/sweep.lock holds two
 * open-file-description locks (fcntl F_OFD_SETLK, NFS-safe, released when the process dies,
 * SIGKILL included): byte 0 "the runs" (`sweep run` exclusive, each `sweep task` shared, so the
 * Slurm array's tasks run side by side but never beside a local run) and byte 1 "the tables"
 * (`sweep run` and `sweep collect` exclusive). The file's text names the last exclusive holder
 * ("HOST PID COMMAND"), so a refusal says who holds the folder. The lock is kept until the process
 * exits (sw_lock_release drops what sw_lock_take took, for collect). Forked workers inherit the
 * description: a worker that outlives its parent keeps the folder locked until it ends. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sweep_dir.h"

static struct {
    int fd;
    dev_t dev;
    ino_t ino;
    short held[2]; /* F_UNLCK, F_RDLCK or F_WRLCK per byte */
    int wait;
} lk = {.fd = -1};

void sw_lock_set_wait(int wait)
{
    lk.wait = wait;
}

static int lock_byte(int fd, int byte, short type, int wait)
{
    struct flock fl = {.l_type = type, .l_whence = SEEK_SET, .l_start = byte, .l_len = 1};
    int rc;
    while ((rc = fcntl(fd, wait ? F_OFD_SETLKW : F_OFD_SETLK, &fl)) && errno == EINTR)
        ;
    return rc;
}

/* Why byte cannot be locked as type: who holds it. */
static void holder(int fd, int byte, short type, char *out, size_t n)
{
    struct flock fl = {.l_type = type, .l_whence = SEEK_SET, .l_start = byte, .l_len = 1};
    if (!fcntl(fd, F_OFD_GETLK, &fl) && fl.l_type == F_RDLCK) {
        snprintf(out, n, "`regolith sweep task` processes (a Slurm array?)");
        return;
    }
    char text[320] = "";
    ssize_t got = pread(fd, text, sizeof text - 1, 0);
    text[got > 0 ? got : 0] = '\0';
    text[strcspn(text, "\n")] = '\0';
    char host[256] = "", cmd[32] = "";
    long pid = 0;
    if (sscanf(text, "%255s %ld %31s", host, &pid, cmd) == 3)
        snprintf(out, n, "`regolith sweep %s` (pid %ld on %s)", cmd, pid, host);
    else
        snprintf(out, n, "another regolith process");
}

static const char *const mode_name[3] = {"run", "task", "collect"};

int sw_lock_take(const char *dir, enum sw_lock_mode mode, int *took, struct dem_error *err)
{
    *took = 0;
    char path[SP_PATH + 16];
    snprintf(path, sizeof path, "%.*s/sweep.lock", SP_PATH, dir);
    int fd = open(path, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
    struct stat st;
    if (fd < 0 || fstat(fd, &st) || !S_ISREG(st.st_mode)) {
        dem_error_set(err, DEM_ERR_IO, "%s: cannot open the folder's lock: %s", path,
                      fd < 0 ? strerror(errno) : "not a regular file");
        if (fd >= 0)
            close(fd);
        return -1;
    }
    if (lk.fd >= 0 && lk.dev == st.st_dev && lk.ino == st.st_ino) {
        close(fd); /* this process holds it already: add to its locks */
        fd = lk.fd;
    } else if (lk.fd >= 0) {
        close(fd);
        dem_error_set(err, DEM_ERR_INVALID, "%s: this process already locks another sweep folder",
                      path);
        return -1;
    }
    short want[2] = {mode == SW_LOCK_COLLECT ? F_UNLCK : mode == SW_LOCK_TASK ? F_RDLCK : F_WRLCK,
                     mode == SW_LOCK_TASK ? F_UNLCK : F_WRLCK};
    for (int b = 0; b < 2; b++) {
        if (want[b] == F_UNLCK || lk.held[b] == F_WRLCK || lk.held[b] == want[b])
            continue;
        if (!lock_byte(fd, b, want[b], lk.wait)) {
            *took |= 1 << b;
            continue;
        }
        int e = errno;
        if (e == EAGAIN || e == EACCES) {
            char who[400];
            holder(fd, b, want[b], who, sizeof who);
            dem_error_set(err, DEM_ERR_INVALID,
                          "%s is in use by %s; two processes never write one sweep folder: wait "
                          "for it to end (or add --wait to queue behind it)",
                          dir, who);
        } else if (e == ENOLCK || e == ENOSYS || e == EOPNOTSUPP || e == EINVAL) {
            /* a file system without locks (Lustre mounted without flock): go on unguarded */
            fprintf(stderr, "regolith sweep: warning: %s cannot be locked (%s); make sure no other "
                            "process writes this folder\n", path, strerror(e));
            continue;
        } else {
            dem_error_set(err, DEM_ERR_IO, "%s: cannot lock: %s", path, strerror(e));
        }
        struct flock un = {.l_type = F_UNLCK, .l_whence = SEEK_SET, .l_start = 0, .l_len = 1};
        for (int u = 0; u < b; u++)
            if (*took & (1 << u)) {
                un.l_start = u;
                fcntl(fd, F_OFD_SETLK, &un);
            }
        *took = 0;
        if (fd != lk.fd)
            close(fd);
        return -1;
    }
    for (int b = 0; b < 2; b++)
        if (*took & (1 << b))
            lk.held[b] = want[b];
    lk.fd = fd;
    lk.dev = st.st_dev;
    lk.ino = st.st_ino;
    if (mode != SW_LOCK_TASK && *took) { /* name the holder for whoever is refused */
        char host[256] = "", text[320];
        gethostname(host, sizeof host - 1);
        int n = snprintf(text, sizeof text, "%s %ld %s\n", host, (long)getpid(), mode_name[mode]);
        if (ftruncate(fd, 0) || pwrite(fd, text, (size_t)n, 0) != n)
            fprintf(stderr, "regolith sweep: warning: %s: cannot note the lock's holder\n", path);
    }
    return 0;
}

void sw_lock_release(int took)
{
    if (lk.fd < 0)
        return;
    for (int b = 0; b < 2; b++)
        if (took & (1 << b)) {
            struct flock un = {.l_type = F_UNLCK, .l_whence = SEEK_SET, .l_start = b, .l_len = 1};
            fcntl(lk.fd, F_OFD_SETLK, &un);
            lk.held[b] = F_UNLCK;
        }
    if (lk.held[0] == F_UNLCK && lk.held[1] == F_UNLCK) {
        close(lk.fd);
        lk.fd = -1;
    }
}
