/* Whole-or-nothing file replacement (atomic_file.h). */
#include "atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tree.h"

static void atomic_free(am_atomic_file *af)
{
    free(af->path);
    free(af->tmp);
    memset(af, 0, sizeof *af);
}

am_status am_atomic_open(am_atomic_file *af, const char *path, const char *what, am_error *err)
{
    memset(af, 0, sizeof *af);
    const char *slash = strrchr(path, '/');
    size_t dir_len = slash ? (size_t)(slash - path) + 1 : 0;
    size_t size = strlen(path) + 48;
    af->path = strdup(path);
    af->tmp = malloc(size);
    af->what = what;
    if (!af->path || !af->tmp) {
        atomic_free(af);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    /* Hidden, in the same folder (rename does not cross file systems), one
     * per process. */
    snprintf(af->tmp, size, "%.*s.%s.tmp.%ld", (int)dir_len, path, path + dir_len,
             (long)getpid());
    /* No O_EXCL: a file left by a killed run of the same pid is replaced.
     * O_NOFOLLOW: a link planted under that name is not followed. Mode 0666
     * less the umask, as fopen would give the target. */
    int fd = open(af->tmp, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0 && !(af->f = fdopen(fd, "w")))
        close(fd);
    if (!af->f) {
        am_status st = am_fail(err, AM_ERR_IO, "%s: cannot write %s: %s", path, what,
                               strerror(errno));
        if (fd >= 0)
            unlink(af->tmp);
        atomic_free(af);
        return st;
    }
    return AM_OK;
}

am_status am_atomic_commit(am_atomic_file *af, am_error *err)
{
    int e = 0;
    if (fflush(af->f) != 0 || ferror(af->f))
        e = errno ? errno : EIO;
    /* On disk before the rename, so a crash cannot leave the new name on
     * an empty file. */
    if (!e && fsync(fileno(af->f)) != 0)
        e = errno;
    if (fclose(af->f) != 0 && !e)
        e = errno;
    af->f = NULL;
    if (!e && rename(af->tmp, af->path) != 0)
        e = errno;
    if (!e) {
        atomic_free(af);
        return AM_OK;
    }
    am_status st = am_fail(err, AM_ERR_IO, "%s: cannot write %s: %s", af->path, af->what,
                           strerror(e));
    unlink(af->tmp);
    atomic_free(af);
    return st;
}

void am_atomic_abort(am_atomic_file *af)
{
    if (af->f)
        fclose(af->f);
    if (af->tmp)
        unlink(af->tmp);
    atomic_free(af);
}
