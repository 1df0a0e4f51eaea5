/* Bounded reads of input files (io_limits.h). */
#include "io_limits.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *kind_name(mode_t m)
{
    return S_ISCHR(m) ? "a character device" : S_ISBLK(m) ? "a block device" : S_ISSOCK(m) ? "a socket" : "not a file";
}

static int fail(int rc, char *why, size_t size, const char *text, int fd, char *data)
{
    snprintf(why, size, "%s", text);
    if (fd >= 0)
        close(fd);
    free(data);
    return rc;
}

int am_read_input(const char *path, char **data, size_t *len, char *why, size_t size)
{
    *data = NULL;
    *len = 0;
    /* O_NONBLOCK for the open only: a FIFO does not wait for a writer. */
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
    if (fd < 0)
        return fail(1, why, size, strerror(errno), -1, NULL);
    struct stat st;
    int flags = fcntl(fd, F_GETFL);
    if (fstat(fd, &st) != 0 || flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0)
        return fail(2, why, size, strerror(errno), fd, NULL);
    if (S_ISDIR(st.st_mode))
        return fail(2, why, size, strerror(EISDIR), fd, NULL);
    char text[160];
    if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode)) {
        snprintf(text, sizeof text, "it is %s; amplan reads only files and pipes",
                 kind_name(st.st_mode));
        return fail(2, why, size, text, fd, NULL);
    }
    snprintf(text, sizeof text, "it is larger than " AM_INPUT_MAX_TEXT
                                ", the most amplan reads from one input");
    if (S_ISREG(st.st_mode) && (size_t)st.st_size > AM_INPUT_MAX_BYTES)
        return fail(2, why, size, text, fd, NULL);
    size_t cap = S_ISREG(st.st_mode) ? (size_t)st.st_size + 1 : 65536, n = 0;
    char *buf = malloc(cap + 1);
    if (!buf)
        return fail(2, why, size, strerror(ENOMEM), fd, NULL);
    for (;;) {
        if (n == cap) {
            if (cap > AM_INPUT_MAX_BYTES)
                return fail(2, why, size, text, fd, buf);
            size_t ncap = 2 * cap;
            char *grown = realloc(buf, ncap + 1);
            if (!grown)
                return fail(2, why, size, strerror(ENOMEM), fd, buf);
            buf = grown;
            cap = ncap;
        }
        ssize_t got = read(fd, buf + n, cap - n);
        if (got < 0 && errno == EINTR)
            continue;
        if (got < 0)
            return fail(2, why, size, strerror(errno), fd, buf);
        if (got == 0)
            break;
        n += (size_t)got;
    }
    close(fd);
    if (n > AM_INPUT_MAX_BYTES)
        return fail(2, why, size, text, -1, buf);
    buf[n] = '\0';
    *data = buf;
    *len = n;
    return 0;
}
