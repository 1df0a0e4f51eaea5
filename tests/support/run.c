/* Run a child process, capturing stdout and stderr through pipes. */
#include "run.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

const char *am_test_amplan(void) { return AM_BUILD_DIR "/amplan"; }

static void drain(int fd, char *buf, size_t cap, size_t *used, int *open_)
{
    char tmp[4096];
    ssize_t n = read(fd, tmp, sizeof tmp);
    if (n <= 0) {
        if (n == 0 || errno != EINTR)
            *open_ = 0;
        return;
    }
    size_t take = (size_t)n;
    if (*used + take > cap - 1)
        take = cap - 1 - *used;
    memcpy(buf + *used, tmp, take);
    *used += take;
}

int am_test_run(const char *const *argv, const char *plugin_path, am_test_result *r)
{
    int po[2], pe[2];
    if (pipe(po) || pipe(pe))
        return -1;
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        dup2(po[1], 1);
        dup2(pe[1], 2);
        close(po[0]), close(po[1]), close(pe[0]), close(pe[1]);
        if (chdir(AM_SRC_DIR) != 0)
            _exit(126);
        if (plugin_path)
            setenv("AMPLAN_PLUGIN_PATH", plugin_path, 1);
        else
            unsetenv("AMPLAN_PLUGIN_PATH");
        execv(argv[0], (char *const *)argv);
        _exit(127);
    }
    close(po[1]), close(pe[1]);
    size_t no = 0, ne = 0;
    int oo = 1, oe = 1;
    while (oo || oe) {
        struct pollfd fds[2] = {{po[0], POLLIN, 0}, {pe[0], POLLIN, 0}};
        if (poll(fds, 2, -1) < 0 && errno != EINTR)
            break;
        if (oo && (fds[0].revents & (POLLIN | POLLHUP)))
            drain(po[0], r->out, sizeof r->out, &no, &oo);
        if (oe && (fds[1].revents & (POLLIN | POLLHUP)))
            drain(pe[0], r->err, sizeof r->err, &ne, &oe);
    }
    r->out[no] = r->err[ne] = '\0';
    close(po[0]), close(pe[0]);
    r->status = am_test_wait((int)pid);
    return r->status < 0 ? -1 : 0;
}

/* argv for the amplan under test: its path, then args. */
static void amplan_argv(const char *const *args, const char *argv[32])
{
    size_t n = 0;
    argv[n++] = am_test_amplan();
    for (size_t i = 0; args[i] && n < 31; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
}

int am_test_amplan_run(const char *const *args, am_test_result *r)
{
    const char *argv[32];
    amplan_argv(args, argv);
    return am_test_run(argv, NULL, r) == 0 ? r->status : -1;
}

int am_test_amplan_spawn(const char *const *args)
{
    const char *argv[32];
    amplan_argv(args, argv);
    pid_t pid = fork();
    if (pid != 0)
        return (int)pid;
    int null = open("/dev/null", O_RDWR);
    if (null < 0 || dup2(null, 0) < 0 || dup2(null, 1) < 0 || dup2(null, 2) < 0 ||
        chdir(AM_SRC_DIR) != 0)
        _exit(126);
    unsetenv("AMPLAN_PLUGIN_PATH");
    execv(argv[0], (char *const *)argv);
    _exit(127);
}

int am_test_wait(int pid)
{
    int ws;
    while (waitpid((pid_t)pid, &ws, 0) < 0)
        if (errno != EINTR)
            return -1;
    return WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
}

char *am_test_plan_body(const char *path)
{
    char *text = am_test_slurp(path);
    char *run = text ? strstr(text, "\n# What measures the machine") : NULL;
    if (!run) {
        free(text);
        return NULL;
    }
    run[1] = '\0';
    return text;
}

int am_test_plan_exit(const char *path)
{
    static const char key[] = "\nresult: {reached: ";
    char *text = am_test_slurp(path);
    const char *res = text ? strstr(text, key) : NULL;
    int st = -1;
    if (res && strncmp(res + strlen(key), "true,", 5) == 0)
        st = 0;
    else if (res && strncmp(res + strlen(key), "false,", 6) == 0)
        st = 1;
    free(text);
    return st;
}

char *am_test_slurp(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return NULL;
    size_t cap = 4 << 20;
    char *buf = malloc(cap);
    size_t n = buf ? fread(buf, 1, cap - 1, f) : 0;
    fclose(f);
    if (buf)
        buf[n] = '\0';
    return buf;
}

void am_test_tmp_path(char *buf, size_t size, const char *name)
{
    snprintf(buf, size, "%s/amplan_test_%ld_%s", P_tmpdir, (long)getpid(), name);
}
