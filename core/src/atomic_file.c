/* Atomic file writes (atomic_file.h). */
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tree.h"

am_status am_write_atomic(const char *path, const char *what, void (*body)(FILE *f, void *ctx),
                          void *ctx, am_error *err)
{
    const char *slash = strrchr(path, '/');
    size_t dir_len = slash ? (size_t)(slash - path) + 1 : 0;
    size_t size = strlen(path) + 48;
    char *tmp = malloc(size);
    if (!tmp)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    /* Hidden, in the same folder (rename never crosses a file system), one
     * per process. */
    snprintf(tmp, size, "%.*s.%s.tmp.%ld", (int)dir_len, path, path + dir_len, (long)getpid());
    /* No O_EXCL: a file left by a killed run of the same pid is replaced.
     * O_NOFOLLOW: a link planted under that name is not followed. Mode 0666
     * less the umask, as fopen would give. */
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
    FILE *f = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!f) {
        int e = errno;
        if (fd >= 0) {
            close(fd);
            unlink(tmp);
        }
        free(tmp);
        return am_fail(err, AM_ERR_IO, "%s: cannot write the %s: %s", path, what, strerror(e));
    }
    body(f, ctx);
    int e = 0;
    if (fflush(f) != 0 || ferror(f))
        e = errno ? errno : EIO;
    /* On disk before the rename, so a crash cannot leave the new name on an
     * empty file. */
    if (!e && fsync(fileno(f)) != 0)
        e = errno;
    if (fclose(f) != 0 && !e)
        e = errno;
    if (!e && rename(tmp, path) != 0)
        e = errno;
    if (e)
        unlink(tmp);
    free(tmp);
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
