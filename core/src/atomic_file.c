/* Atomic file writes: temporary file in the same folder, then rename(2). */
#include "atomic_file.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tree.h"

am_status am_write_atomic(const char *path, const char *what, void (*body)(FILE *f, void *ctx),
                          void *ctx, am_error *err)
{
    size_t len = strlen(path);
    char *tmp = malloc(len + 32);
    if (!tmp)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    /* Same folder, so rename() never crosses a file system. */
    snprintf(tmp, len + 32, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) {
        am_status st = am_fail(err, AM_ERR_IO, "%s: cannot write the %s: %s", path, what,
                               strerror(errno));
        free(tmp);
        return st;
    }
    body(f, ctx);
    int bad = ferror(f);
    bad |= fclose(f) != 0;
    if (bad || rename(tmp, path) != 0) {
        am_status st = am_fail(err, AM_ERR_IO, "%s: cannot write the %s: %s", path, what,
                               strerror(errno ? errno : EIO));
        unlink(tmp);
        free(tmp);
        return st;
    }
    free(tmp);
    return AM_OK;
}
