/* Atomic file writes (atomic_file.h). */
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tree.h"

/* Write body into an already open stream; 0 or the errno of the failure. */
static int write_body(FILE *f, void (*body)(FILE *f, void *ctx), void *ctx, int sync)
{
    body(f, ctx);
    int e = 0;
    if (fflush(f) != 0 || ferror(f))
        e = errno ? errno : EIO;
    /* On disk before the rename, so a crash cannot leave the new name on an
     * empty file. */
    if (sync && !e && fsync(fileno(f)) != 0)
        e = errno;
    if (fclose(f) != 0 && !e)
        e = errno;
    return e;
}

/* A device or FIFO: written through, never replaced. O_NONBLOCK for the open
 * only: a FIFO nobody reads fails (ENXIO) instead of hanging. */
static am_status write_through(const char *path, const char *what,
                               void (*body)(FILE *f, void *ctx), void *ctx, am_error *err)
{
    int fd = open(path, O_WRONLY | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
    int flags = fd >= 0 ? fcntl(fd, F_GETFL) : -1;
    FILE *f = flags >= 0 && fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) == 0 ? fdopen(fd, "w") : NULL;
    int e = errno;
    if (!f) {
        if (fd >= 0)
            close(fd);
        return am_fail(err, AM_ERR_IO, "%s: cannot write the %s: %s", path, what,
                       e == ENXIO ? "no process reads this FIFO" : strerror(e));
    }
    e = write_body(f, body, ctx, 0);
    if (e)
        return am_fail(err, AM_ERR_IO, "%s: cannot write the %s: %s", path, what, strerror(e));
    return AM_OK;
}

am_status am_output_target(const char *path, const char *what, am_output *out, am_error *err)
{
    memset(out, 0, sizeof *out);
    struct stat st;
    if (lstat(path, &st) != 0) {
        if (errno != ENOENT)
            return am_fail(err, AM_ERR_IO, "%s: cannot write the %s: %s", path, what,
                           strerror(errno));
        out->kind = AM_OUTPUT_NEW;
        return AM_OK;
    }
    if (S_ISLNK(st.st_mode)) {
        /* The link stays; the file it names is replaced (or written through). */
        char *real = realpath(path, NULL);
        if (!real || stat(real, &st) != 0) {
            free(real);
            return am_fail(err, AM_ERR_IO,
                           "%s: cannot write the %s: it is a symbolic link to nothing", path,
                           what);
        }
        out->real = real;
    }
    if (S_ISDIR(st.st_mode))
        return am_fail(err, AM_ERR_IO, "%s: cannot write the %s: it is a folder", path, what);
    if (S_ISBLK(st.st_mode))
        return am_fail(err, AM_ERR_IO,
                       "%s: cannot write the %s: it is a block device, which amplan does not "
                       "write over",
                       path, what);
    out->kind = S_ISREG(st.st_mode) ? AM_OUTPUT_REPLACE : AM_OUTPUT_THROUGH;
    out->mode = st.st_mode & 0777; /* not set-id bits */
    out->dev = st.st_dev;
    out->ino = st.st_ino;
    return AM_OK;
}

void am_output_free(am_output *out)
{
    free(out->real);
    out->real = NULL;
}

/* The hidden temporary name beside path: in the same folder (rename never
 * crosses a file system), one per process; widest: the longest a pid gives. */
static char *temp_name(const char *path, int widest)
{
    const char *slash = strrchr(path, '/');
    size_t dir_len = slash ? (size_t)(slash - path) + 1 : 0;
    size_t size = strlen(path) + 48;
    char *tmp = malloc(size);
    if (tmp)
        snprintf(tmp, size, "%.*s.%s.tmp.%0*ld", (int)dir_len, path, path + dir_len,
                 widest ? 7 : 0, (long)getpid());
    return tmp;
}

am_status am_output_probe(const char *path, const char *what, am_error *err)
{
    char *tmp = temp_name(path, 1);
    if (!tmp)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    int fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    int e = errno;
    if (fd >= 0) {
        close(fd);
        unlink(tmp);
    }
    free(tmp);
    if (fd < 0 && e != EEXIST)
        return am_fail(err, AM_ERR_IO, "%s: cannot write the %s: %s", path, what,
                       e == ENAMETOOLONG ? "the name is too long (with the temporary suffix "
                                           "amplan writes first)"
                                         : strerror(e));
    return AM_OK;
}

am_status am_write_atomic(const char *path, const char *what, void (*body)(FILE *f, void *ctx),
                          void *ctx, am_error *err)
{
    am_output target;
    am_status st = am_output_target(path, what, &target, err);
    if (st != AM_OK)
        return st;
    if (target.kind == AM_OUTPUT_THROUGH) {
        st = write_through(target.real ? target.real : path, what, body, ctx, err);
        am_output_free(&target);
        return st;
    }
    const char *dest = target.real ? target.real : path;
    char *tmp = temp_name(dest, 0);
    if (!tmp) {
        am_output_free(&target);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    /* No O_EXCL: a file left by a killed run of the same pid is replaced.
     * O_NOFOLLOW: a link planted under that name is not followed. Mode 0666
     * less the umask, as fopen would give, or the replaced file's. */
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0 && target.kind == AM_OUTPUT_REPLACE)
        (void)fchmod(fd, target.mode); /* best effort: the content matters more */
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) {
        int e = errno;
        if (fd >= 0) {
            close(fd);
            unlink(tmp);
        }
        free(tmp);
        am_output_free(&target);
        return am_fail(err, AM_ERR_IO, "%s: cannot write the %s: %s", path, what, strerror(e));
    }
    int e = write_body(f, body, ctx, 1);
    if (!e && rename(tmp, dest) != 0)
        e = errno;
    if (e)
        unlink(tmp);
    free(tmp);
    am_output_free(&target);
    if (e)
        return am_fail(err, AM_ERR_IO, "%s: cannot write the %s: %s", path, what, strerror(e));
    return AM_OK;
}

typedef struct bytes {
    const void *p;
    size_t n;
} bytes;

static void put_bytes(FILE *f, void *ctx)
{
    const bytes *b = ctx;
    fwrite(b->p, 1, b->n, f);
}

am_status am_write_atomic_bytes(const char *path, const char *what, const void *data, size_t n,
                                am_error *err)
{
    bytes b = {data, n};
    return am_write_atomic(path, what, put_bytes, &b, err);
}
