/* Plugin loader: search path, dlopen, descriptor checks, reference counts. */
#include "loader.h"
#include "paths.h"

#include <amplan/filter.h>
#include <amplan/fitness.h>
#include <amplan/planner.h>
#include <amplan/robot.h>
#include <amplan/sim.h>

#include <dirent.h>
#include <dlfcn.h>
#include <link.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "robot_words.h"
#include "tree.h"

#define LOADER_MAX_DIRS 64

struct am_library {
    am_loader *loader;
    void *dl;
    int fd; /* the file dl was loaded from (its name), or -1: see release_fd */
    char *path;
    int refs;
    am_library *next;
};

struct am_loader {
    char *dirs[LOADER_MAX_DIRS + 1];
    size_t n_dirs;
    am_library *libs; /* every library opened and not yet closed */
    am_loader_hook before_load; /* tests only: between the checks and the load */
    void *before_load_ctx;
};

static am_status loader_fail(am_error *err, am_status code, const char *path,
                             const char *fmt, ...) __attribute__((format(printf, 4, 5)));

static am_status loader_fail(am_error *err, am_status code, const char *path,
                             const char *fmt, ...)
{
    if (err) {
        memset(err, 0, sizeof *err);
        err->code = code;
        if (path)
            snprintf(err->file, sizeof err->file, "%s", path);
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}

const char *am_kind_name(am_kind kind)
{
    switch (kind) {
    case AM_KIND_ROBOT: return "robot";
    case AM_KIND_SIM: return "sim";
    case AM_KIND_FILTER: return "filter";
    case AM_KIND_FITNESS: return "fitness";
    case AM_KIND_PLANNER: return "planner";
    }
    return "unknown";
}

/* The sizes of the ABI 1.0 descriptors. When a minor version appends fields,
 * these stay: older plugins with shorter descriptors remain loadable. */
size_t am_kind_min_size(am_kind kind)
{
    switch (kind) {
    case AM_KIND_ROBOT: return offsetof(am_robot_def, draw); /* 1.1 appended draw */
    case AM_KIND_SIM: return offsetof(am_sim_def, replay_drive_ff); /* 1.4 appended it */
    case AM_KIND_FILTER: return offsetof(am_filter_def, reads); /* 1.6 appended reads */
    case AM_KIND_FITNESS: return sizeof(am_fitness_def);
    case AM_KIND_PLANNER: return offsetof(am_planner_def, caps); /* caps came in 1.2 */
    }
    return 0;
}

uint32_t am_planner_caps(const am_plugin *p)
{
    const am_planner_def *d = (const am_planner_def *)p->header;
    return d->header.size >= offsetof(am_planner_def, caps) + sizeof d->caps ? d->caps : 0;
}

uint32_t am_filter_reads(const am_filter_def *d)
{
    return d->header.size >= offsetof(am_filter_def, reads) + sizeof d->reads ? d->reads : 0;
}

static int add_dir(am_loader *l, const char *dir)
{
    if (!dir || !*dir || l->n_dirs >= LOADER_MAX_DIRS)
        return 0;
    char *copy = strdup(dir);
    if (!copy)
        return -1;
    l->dirs[l->n_dirs++] = copy;
    l->dirs[l->n_dirs] = NULL;
    return 0;
}

am_status am_loader_new(const char *plugin_path, am_loader **out, am_error *err)
{
    am_loader *l = calloc(1, sizeof *l);
    if (!l)
        return loader_fail(err, AM_ERR_NOMEM, NULL, "out of memory");
    int rc = 0;
    if (plugin_path) {
        char *copy = strdup(plugin_path);
        if (!copy)
            rc = -1;
        for (char *save = NULL, *tok = copy ? strtok_r(copy, ":", &save) : NULL; tok;
             tok = strtok_r(NULL, ":", &save))
            rc |= add_dir(l, tok);
        free(copy);
    }
    /* The installed amplan loads its own plugins, never a build tree's
     * (which may be gone, or of another version). */
    if (!am_paths_installed()) {
        rc |= add_dir(l, AM_BUILD_DIR "/plugins");
        rc |= add_dir(l, AM_BUILD_DIR "/robots");
    }
    rc |= add_dir(l, AM_PLUGIN_INSTALL_DIR);
    if (rc) {
        am_loader_free(l);
        return loader_fail(err, AM_ERR_NOMEM, NULL, "out of memory");
    }
    *out = l;
    return AM_OK;
}

void am_loader_free(am_loader *l)
{
    if (!l)
        return;
    /* Libraries still referenced by live plugins stay open; they are the
     * caller's leak, but closing them here would be worse. */
    for (am_library *lib = l->libs; lib; lib = lib->next)
        lib->loader = NULL;
    for (size_t i = 0; i < l->n_dirs; i++)
        free(l->dirs[i]);
    free(l);
}

void am_loader_set_hook(am_loader *l, am_loader_hook fn, void *ctx)
{
    l->before_load = fn;
    l->before_load_ctx = ctx;
}

const char *const *am_loader_dirs(const am_loader *l)
{
    return (const char *const *)l->dirs;
}

/* ---- libraries --------------------------------------------------------- */

/* A library loaded from /proc/self/fd/N answers to that name for as long as
 * it stays loaded, and dlopen matches names before files: were N closed and
 * reused for another file, dlopen would hand out the old library for it. So
 * the descriptor is closed only once nothing loaded answers to its name (a
 * library marked NODELETE keeps it for the process's life). */
static void release_fd(int fd)
{
    char proc[64];
    snprintf(proc, sizeof proc, "/proc/self/fd/%d", fd);
    void *still = dlopen(proc, RTLD_LAZY | RTLD_NOLOAD);
    if (still)
        dlclose(still);
    else
        close(fd);
}

/* Find a loaded object whose file is (dev, ino), by its name. */
typedef struct loaded_match {
    dev_t dev;
    ino_t ino;
    char name[4096];
    int found;
} loaded_match;

static int match_loaded(struct dl_phdr_info *info, size_t size, void *vctx)
{
    (void)size;
    loaded_match *m = vctx;
    struct stat st;
    if (info->dlpi_name && info->dlpi_name[0] == '/' && stat(info->dlpi_name, &st) == 0 &&
        st.st_dev == m->dev && st.st_ino == m->ino) {
        snprintf(m->name, sizeof m->name, "%s", info->dlpi_name);
        m->found = 1;
        return 1;
    }
    return 0;
}

static void library_release(am_library *lib)
{
    if (!lib || --lib->refs > 0)
        return;
    am_loader *l = lib->loader;
    if (l) {
        for (am_library **pp = &l->libs; *pp; pp = &(*pp)->next)
            if (*pp == lib) {
                *pp = lib->next;
                break;
            }
    }
    dlclose(lib->dl);
    if (lib->fd >= 0)
        release_fd(lib->fd);
    free(lib->path);
    free(lib);
}

/* A plugin runs as the user: whoever can change its file, or a folder on the
 * way to it, chooses that code. Refuse a file or folder writable by others
 * than its owner, or owned by someone but root or this user. A sticky
 * folder (like /tmp) lets others add only files of their own, which the
 * owner check refuses, so it passes. what is "the plugin file" or "its
 * folder DIR"; path is the name the chmod advice gives. */
static am_status check_mode(const char *file, const struct stat *st, const char *path,
                            const char *what, am_error *err)
{
    if (st->st_uid != 0 && st->st_uid != geteuid())
        return loader_fail(err, AM_ERR_PLUGIN, file,
                           "refused: %s is owned by uid %u, neither root nor you (uid %u); a "
                           "plugin runs as you, so only you or root may own it and its folders",
                           what, (unsigned)st->st_uid, (unsigned)geteuid());
    mode_t w = st->st_mode & (S_IWGRP | S_IWOTH);
    if (w && !(S_ISDIR(st->st_mode) && (st->st_mode & S_ISVTX)))
        return loader_fail(err, AM_ERR_PLUGIN, file,
                           "refused: %s is writable by %s (mode %04o), and whoever can change "
                           "it chooses the code amplan runs; make it writable by its owner "
                           "only (chmod go-w %s)",
                           what,
                           w == (S_IWGRP | S_IWOTH) ? "its group and others"
                           : w == S_IWGRP           ? "its group"
                                                    : "others",
                           (unsigned)(st->st_mode & 07777), path);
    return AM_OK;
}

static am_status check_owner_only(const char *file, const char *path, const char *what,
                                  am_error *err)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return loader_fail(err, AM_ERR_PLUGIN, file, "refused: cannot check %s: %s", what,
                           strerror(errno));
    return check_mode(file, &st, path, what, err);
}

/* Check the folders of path from its own up to root (a search-path folder),
 * or only its own folder when root is NULL (a path from the command line),
 * or every folder up to "/" when all is set (the real path of the file). */
static am_status check_folders(const char *file, const char *path, const char *root, int all,
                               am_error *err)
{
    am_status st = AM_OK;
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", path);
    size_t stop = root ? strlen(root) : 0;
    while (st == AM_OK) {
        char *slash = strrchr(dir, '/');
        if (!slash) {
            snprintf(dir, sizeof dir, ".");
        } else if (slash == dir) {
            dir[1] = '\0';
        } else {
            *slash = '\0';
        }
        char what[4200];
        snprintf(what, sizeof what, "its folder %s", dir);
        st = check_owner_only(file, dir, what, err);
        if ((!all && (!root || strlen(dir) <= stop)) || !slash || slash == dir)
            break;
    }
    return st;
}

/* Every symbolic link on the path as written must be root's or this user's:
 * in a sticky folder others may plant links of their own, pointing anywhere. */
static am_status check_links(const char *path, am_error *err)
{
    char prefix[4096];
    size_t n = strlen(path);
    if (n >= sizeof prefix)
        return loader_fail(err, AM_ERR_PLUGIN, path, "refused: the path is too long");
    for (size_t i = 1; i <= n; i++) {
        if (i < n && path[i] != '/')
            continue;
        memcpy(prefix, path, i);
        prefix[i] = '\0';
        struct stat st;
        if (lstat(prefix, &st) != 0 || !S_ISLNK(st.st_mode))
            continue; /* a missing part: open() below says so */
        if (st.st_uid != 0 && st.st_uid != geteuid())
            return loader_fail(err, AM_ERR_PLUGIN, path,
                               "refused: the symbolic link %s is owned by uid %u, neither root "
                               "nor you (uid %u); whoever owns a link chooses where it leads",
                               prefix, (unsigned)st.st_uid, (unsigned)geteuid());
    }
    return AM_OK;
}

/* Open path once and check what was opened, not a name that can change
 * between the check and the load: the links on the way, the open file
 * (regular, owner, mode) and every folder of its real path. On success *fd
 * is the caller's to close; dlopen of /proc/self/fd/N loads that same file. */
static am_status open_checked(const am_loader *l, const char *path, const char *root, int *fd,
                              am_error *err)
{
    am_status st = check_links(path, err);
    if (st == AM_OK)
        st = check_owner_only(path, path, "the plugin file", err);
    if (st == AM_OK)
        st = check_folders(path, path, root, 0, err);
    if (st != AM_OK)
        return st;
    /* O_NONBLOCK: a FIFO planted under the name does not hang the open. */
    int f = open(path, O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
    if (f < 0)
        return loader_fail(err, AM_ERR_PLUGIN, path, "cannot load: %s", strerror(errno));
    struct stat fst;
    char real[4096];
    char proc[64];
    snprintf(proc, sizeof proc, "/proc/self/fd/%d", f);
    ssize_t rn = -1;
    if (fstat(f, &fst) != 0)
        st = loader_fail(err, AM_ERR_PLUGIN, path, "refused: cannot check the plugin file: %s",
                         strerror(errno));
    else if (!S_ISREG(fst.st_mode))
        st = loader_fail(err, AM_ERR_PLUGIN, path, "refused: the plugin file is not a regular file");
    else if ((st = check_mode(path, &fst, path, "the plugin file", err)) == AM_OK &&
             ((rn = readlink(proc, real, sizeof real - 1)) <= 0 || (size_t)rn >= sizeof real - 1))
        st = loader_fail(err, AM_ERR_PLUGIN, path,
                         "refused: cannot find the real path of the plugin file (%s)", proc);
    if (st == AM_OK) {
        real[rn] = '\0';
        st = check_folders(path, real, NULL, 1, err);
    }
    if (st == AM_OK && l->before_load)
        l->before_load(l->before_load_ctx, path);
    if (st != AM_OK) {
        close(f);
        return st;
    }
    *fd = f;
    return AM_OK;
}

static am_status library_open(am_loader *l, const char *path, const char *root, am_library **out,
                              am_error *err)
{
    for (am_library *lib = l->libs; lib; lib = lib->next)
        if (strcmp(lib->path, path) == 0) {
            lib->refs++;
            *out = lib;
            return AM_OK;
        }
    /* Before dlopen: opening a file runs its constructors. */
    int fd = -1;
    am_status st = open_checked(l, path, root, &fd, err);
    if (st != AM_OK)
        return st;
    /* The same file already loaded (by another loader, or kept by the
     * runtime): take it by the name it has, which adds no new name. */
    struct stat fst;
    loaded_match m = {0, 0, "", 0};
    if (fstat(fd, &fst) == 0) {
        m.dev = fst.st_dev;
        m.ino = fst.st_ino;
        dl_iterate_phdr(match_loaded, &m);
    }
    void *dl = m.found ? dlopen(m.name, RTLD_NOW | RTLD_LOCAL | RTLD_NOLOAD) : NULL;
    if (dl) {
        release_fd(fd);
        fd = -1;
    } else {
        char proc[64];
        snprintf(proc, sizeof proc, "/proc/self/fd/%d", fd);
        dl = dlopen(proc, RTLD_NOW | RTLD_LOCAL);
        if (!dl) {
            close(fd);
            return loader_fail(err, AM_ERR_PLUGIN, path, "cannot load: %s", dlerror());
        }
    }
    am_library *lib = calloc(1, sizeof *lib);
    char *copy = strdup(path);
    if (!lib || !copy) {
        free(lib);
        free(copy);
        dlclose(dl);
        if (fd >= 0)
            release_fd(fd);
        return loader_fail(err, AM_ERR_NOMEM, path, "out of memory");
    }
    lib->loader = l;
    lib->dl = dl;
    lib->fd = fd;
    lib->path = copy;
    lib->refs = 1;
    lib->next = l->libs;
    l->libs = lib;
    *out = lib;
    return AM_OK;
}

static am_plugin_entry_fn library_entry(am_library *lib, am_error *err)
{
    dlerror();
    void *sym = dlsym(lib->dl, AM_PLUGIN_ENTRY_NAME);
    if (!sym) {
        loader_fail(err, AM_ERR_PLUGIN, lib->path,
                    "no '" AM_PLUGIN_ENTRY_NAME "' symbol: not an amplan plugin");
        return NULL;
    }
    am_plugin_entry_fn fn;
    memcpy(&fn, &sym, sizeof fn); /* object-to-function pointer, as POSIX allows */
    return fn;
}

/* ---- descriptor checks --------------------------------------------------- */

static int is_integral(double v) { return isfinite(v) && floor(v) == v; }

static am_status check_params(const char *path, const am_plugin_header *h, am_error *err)
{
    if (h->n_params && !h->params)
        return loader_fail(err, AM_ERR_PLUGIN, path,
                           "%s plugin '%s' declares %u parameters but 'params' is NULL",
                           am_kind_name(h->kind), h->name, (unsigned)h->n_params);
    for (uint32_t i = 0; i < h->n_params; i++) {
        const am_param_spec *s = &h->params[i];
        if (!s->name || !*s->name)
            return loader_fail(err, AM_ERR_PLUGIN, path,
                               "%s plugin '%s' parameter %u has no name",
                               am_kind_name(h->kind), h->name, (unsigned)i);
        for (uint32_t j = 0; j < i; j++)
            if (strcmp(h->params[j].name, s->name) == 0)
                return loader_fail(err, AM_ERR_PLUGIN, path,
                                   "%s plugin '%s' declares parameter '%s' twice",
                                   am_kind_name(h->kind), h->name,
                                   s->name);
        const char *unit = s->unit ? s->unit : "";
        switch (s->type) {
        case AM_PARAM_STRING:
            if (!s->def_str)
                return loader_fail(err, AM_ERR_PLUGIN, path,
                                   "%s plugin '%s' parameter '%s' is a string without a default",
                                   am_kind_name(h->kind), h->name, s->name);
            break;
        case AM_PARAM_BOOL:
        case AM_PARAM_INT:
        case AM_PARAM_REAL:
            if (!(s->min <= s->max))
                return loader_fail(err, AM_ERR_PLUGIN, path,
                                   "%s plugin '%s' parameter '%s' has an empty range [%g, %g]",
                                   am_kind_name(h->kind), h->name, s->name, s->min, s->max);
            if (!(s->def >= s->min && s->def <= s->max))
                return loader_fail(err, AM_ERR_PLUGIN, path,
                                   "%s plugin '%s' parameter '%s' default %g%s%s is outside its "
                                   "range [%g, %g]",
                                   am_kind_name(h->kind), h->name, s->name, s->def, *unit ? " " : "", unit, s->min,
                                   s->max);
            if (s->type != AM_PARAM_REAL && !is_integral(s->def))
                return loader_fail(err, AM_ERR_PLUGIN, path,
                                   "%s plugin '%s' parameter '%s' default %g is not an integer",
                                   am_kind_name(h->kind), h->name, s->name, s->def);
            break;
        default:
            return loader_fail(err, AM_ERR_PLUGIN, path,
                               "%s plugin '%s' parameter '%s' has unknown type %d",
                               am_kind_name(h->kind), h->name,
                               s->name, (int)s->type);
        }
    }
    return AM_OK;
}

/* The kind-specific functions every descriptor must provide. */
static const char *missing_function(const am_plugin_header *h)
{
    switch (h->kind) {
    case AM_KIND_ROBOT: {
        const am_robot_def *d = (const am_robot_def *)h;
        if (!d->create) return "create";
        if (!d->destroy) return "destroy";
        if (!d->n_modules) return "n_modules";
        if (!d->module_info) return "module_info";
        if (!d->state_size) return "state_size";
        if (!d->start_state) return "start_state";
        if (!d->apply) return "apply";
        if (!d->n_stages) return "n_stages";
        if (!d->progress) return "progress";
        if (!d->key_size) return "key_size";
        if (!d->state_key) return "state_key";
        if (!d->describe) return "describe";
        return NULL;
    }
    case AM_KIND_SIM: {
        const am_sim_def *d = (const am_sim_def *)h;
        if (!d->create) return "create";
        if (!d->destroy) return "destroy";
        if (!d->overlaps) return "overlaps";
        if (!d->distance) return "distance";
        return NULL;
    }
    case AM_KIND_FILTER: {
        const am_filter_def *d = (const am_filter_def *)h;
        if (!d->create) return "create";
        if (!d->destroy) return "destroy";
        if (d->stage == AM_FILTER_TASK && !d->task) return "task";
        if (d->stage == AM_FILTER_CONFIG && !d->configure) return "configure";
        if (d->stage != AM_FILTER_TASK && d->stage != AM_FILTER_CONFIG) return "stage";
        return NULL;
    }
    case AM_KIND_FITNESS: {
        const am_fitness_def *d = (const am_fitness_def *)h;
        if (!d->create) return "create";
        if (!d->destroy) return "destroy";
        if (!d->score) return "score";
        return NULL;
    }
    case AM_KIND_PLANNER: {
        const am_planner_def *d = (const am_planner_def *)h;
        if (!d->create) return "create";
        if (!d->destroy) return "destroy";
        if (!d->run) return "run";
        return NULL;
    }
    }
    return NULL;
}

/* Check descriptor h from path against this core's ABI. */
static am_status check_header(const char *path, uint32_t index, const am_plugin_header *h,
                              am_error *err)
{
    if (h->abi_major != AM_ABI_MAJOR)
        return loader_fail(err, AM_ERR_PLUGIN, path,
                           "%s plugin '%s' (descriptor %u) was built for amplan ABI %u.%u; this "
                           "amplan has ABI %d.%d (major versions must match)",
                           am_kind_name(h->kind), h->name ? h->name : "?", (unsigned)index,
                           (unsigned)h->abi_major, (unsigned)h->abi_minor, AM_ABI_MAJOR,
                           AM_ABI_MINOR);
    if (h->abi_minor > AM_ABI_MINOR)
        return loader_fail(err, AM_ERR_PLUGIN, path,
                           "%s plugin '%s' (descriptor %u) was built for amplan ABI %u.%u; this "
                           "amplan has ABI %d.%d (the plugin needs a newer amplan)",
                           am_kind_name(h->kind), h->name ? h->name : "?", (unsigned)index,
                           (unsigned)h->abi_major, (unsigned)h->abi_minor, AM_ABI_MAJOR,
                           AM_ABI_MINOR);
    size_t need = am_kind_min_size(h->kind);
    if (need == 0)
        return loader_fail(err, AM_ERR_PLUGIN, path, "descriptor %u has unknown kind %d",
                           (unsigned)index, (int)h->kind);
    if (!h->name || !*h->name)
        return loader_fail(err, AM_ERR_PLUGIN, path, "descriptor %u has no name",
                           (unsigned)index);
    if (h->size < need)
        return loader_fail(err, AM_ERR_PLUGIN, path,
                           "%s plugin '%s': descriptor size %u is smaller than the %zu bytes "
                           "an ABI %d.%d %s descriptor needs",
                           am_kind_name(h->kind), h->name, (unsigned)h->size, need,
                           AM_ABI_MAJOR, AM_ABI_MINOR, am_kind_name(h->kind));
    const char *missing = missing_function(h);
    if (missing)
        return loader_fail(err, AM_ERR_PLUGIN, path, "%s plugin '%s': descriptor field '%s' is NULL",
                           am_kind_name(h->kind), h->name, missing);
    char why[160]; /* the words outputs write as keys (ABI 1.6) */
    if (h->kind == AM_KIND_ROBOT &&
        am_robot_words_check((const am_robot_def *)h, why, sizeof why) != AM_OK)
        return loader_fail(err, AM_ERR_PLUGIN, path, "robot plugin '%s': %s", h->name, why);
    return check_params(path, h, err);
}

/* ---- plugin handles ------------------------------------------------------ */

static am_status plugin_new(am_library *lib, uint32_t index, const am_plugin_header *h,
                            am_plugin **out, am_error *err)
{
    am_plugin *p = calloc(1, sizeof *p);
    am_param_value *values = calloc(h->n_params ? h->n_params : 1, sizeof *values);
    char **strings = calloc(h->n_params ? h->n_params : 1, sizeof *strings);
    if (!p || !values || !strings) {
        free(p);
        free(values);
        free(strings);
        return loader_fail(err, AM_ERR_NOMEM, lib->path, "out of memory");
    }
    for (uint32_t i = 0; i < h->n_params; i++) {
        values[i].num = h->params[i].def;
        values[i].str = h->params[i].type == AM_PARAM_STRING ? h->params[i].def_str : NULL;
    }
    lib->refs++;
    p->lib = lib;
    p->header = h;
    p->path = lib->path;
    p->index = index;
    p->values = values;
    p->strings = strings;
    p->refs = 1;
    *out = p;
    return AM_OK;
}

am_plugin *am_plugin_retain(am_plugin *p)
{
    if (p)
        p->refs++;
    return p;
}

void am_plugin_release(am_plugin *p)
{
    if (!p || --p->refs > 0)
        return;
    for (uint32_t i = 0; i < p->header->n_params; i++)
        free(p->strings[i]);
    free(p->strings);
    free(p->values);
    library_release(p->lib);
    free(p);
}

am_params am_plugin_params(const am_plugin *p)
{
    am_params params = {p->header->n_params, p->values};
    return params;
}

int am_plugin_param_index(const am_plugin *p, const char *name)
{
    for (uint32_t i = 0; i < p->header->n_params; i++)
        if (strcmp(p->header->params[i].name, name) == 0)
            return (int)i;
    return -1;
}

/* Walk the descriptors of lib, calling fn for each with its refusal (NULL if
 * it passed the checks); fn returns nonzero to stop. Fails only if the file
 * has no entry point or no descriptor at all. */
typedef int (*descriptor_fn)(void *ctx, am_library *lib, uint32_t index,
                             const am_plugin_header *h, const am_error *refusal);

static am_status library_walk(am_library *lib, descriptor_fn fn, void *ctx, am_error *err)
{
    am_plugin_entry_fn entry = library_entry(lib, err);
    if (!entry)
        return AM_ERR_PLUGIN;
    const am_plugin_header *h = entry(0);
    if (!h)
        return loader_fail(err, AM_ERR_PLUGIN, lib->path,
                           AM_PLUGIN_ENTRY_NAME "(0) returned no descriptor");
    for (uint32_t i = 0; h && i < 1024; h = entry(++i)) {
        am_error refusal;
        int stop = check_header(lib->path, i, h, &refusal) == AM_OK
                       ? fn(ctx, lib, i, h, NULL)
                       : fn(ctx, lib, i, h, &refusal);
        if (stop)
            break;
    }
    return AM_OK;
}

static int has_suffix(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

/* Every *.so in dir and its direct sub-folders, sorted, for a stable order. */
typedef void (*file_fn)(void *ctx, const char *root, const char *path);

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void for_each_so(const char *root, const char *dir, int depth, file_fn fn, void *ctx)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    char *names[512];
    size_t n = 0;
    for (struct dirent *e; (e = readdir(d)) && n < 512;) {
        if (e->d_name[0] == '.')
            continue;
        names[n] = strdup(e->d_name);
        if (names[n])
            n++;
    }
    closedir(d);
    qsort(names, n, sizeof names[0], cmp_str);
    for (size_t i = 0; i < n; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        struct stat st;
        if (stat(path, &st) == 0) {
            if (S_ISREG(st.st_mode) && has_suffix(names[i], ".so"))
                fn(ctx, root, path);
            else if (S_ISDIR(st.st_mode) && depth > 0)
                for_each_so(root, path, depth - 1, fn, ctx);
        }
        free(names[i]);
    }
}

/* ---- find by name ------------------------------------------------------------ */

typedef struct find_ctx {
    am_loader *loader;
    am_kind kind;
    const char *name;
    am_plugin *found;
    am_status status;
    am_error *err;
    char seen[1024]; /* names of this kind, for the "no plugin" message */
    am_error refused; /* the first file refused for its permissions */
} find_ctx;

static int find_descriptor(void *vctx, am_library *lib, uint32_t index,
                           const am_plugin_header *h, const am_error *refusal)
{
    find_ctx *c = vctx;
    if (h->kind != c->kind || !h->name)
        return 0;
    if (refusal) {
        /* A file that offers the name but fails its checks is the answer: say
         * why it was refused rather than "not found". */
        if (strcmp(h->name, c->name) == 0) {
            *c->err = *refusal;
            c->status = refusal->code;
            return 1;
        }
        return 0;
    }
    if (strcmp(h->name, c->name) != 0) {
        if (!strstr(c->seen, h->name)) {
            size_t used = strlen(c->seen);
            snprintf(c->seen + used, sizeof c->seen - used, "%s%s", used ? ", " : "", h->name);
        }
        return 0;
    }
    c->status = plugin_new(lib, index, h, &c->found, c->err);
    return 1;
}

static void find_in_file(void *vctx, const char *root, const char *path)
{
    find_ctx *c = vctx;
    if (c->found || c->status != AM_OK)
        return;
    am_library *lib;
    am_error ignored;
    if (library_open(c->loader, path, root, &lib, &ignored) != AM_OK) {
        /* Not loadable: --list-plugins says why; a name lookup skips it, but
         * says so if the name is then not found, as the file may hold it. */
        if (!c->refused.msg[0] && strncmp(ignored.msg, "refused: ", 9) == 0)
            c->refused = ignored;
        return;
    }
    /* A file without an entry point cannot provide the name; skip it. */
    (void)library_walk(lib, find_descriptor, c, &ignored);
    library_release(lib);
}

am_status am_loader_find(am_loader *l, am_kind kind, const char *name, am_plugin **out,
                         am_error *err)
{
    find_ctx c = {l, kind, name, NULL, AM_OK, err, "", {0}};
    for (size_t i = 0; i < l->n_dirs && !c.found && c.status == AM_OK; i++)
        for_each_so(l->dirs[i], l->dirs[i], 1, find_in_file, &c);
    if (c.status != AM_OK)
        return c.status;
    if (!c.found) {
        char dirs[2048] = "";
        for (size_t i = 0; i < l->n_dirs; i++) {
            size_t used = strlen(dirs);
            snprintf(dirs + used, sizeof dirs - used, "%s%s", i ? ":" : "", l->dirs[i]);
        }
        char refused[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 32] = "";
        if (c.refused.msg[0])
            snprintf(refused, sizeof refused, "; %s was %s", c.refused.file,
                     c.refused.msg); /* "refused: why" */
        if (!*c.seen)
            return loader_fail(err, AM_ERR_PLUGIN, NULL,
                               "no %s plugin named '%s' (no %s plugin found; search path: %s)%s",
                               am_kind_name(kind), name, am_kind_name(kind), dirs, refused);
        return loader_fail(err, AM_ERR_PLUGIN, NULL,
                           "no %s plugin named '%s' (found: %s; search path: %s)%s",
                           am_kind_name(kind), name, c.seen, dirs, refused);
    }
    *out = c.found;
    return AM_OK;
}

/* ---- open by path ----------------------------------------------------------- */

typedef struct open_ctx {
    am_kind kind;
    am_plugin *found;
    am_status status;
    am_error *err;
} open_ctx;

static int open_descriptor(void *vctx, am_library *lib, uint32_t index,
                           const am_plugin_header *h, const am_error *refusal)
{
    open_ctx *c = vctx;
    if (refusal) {
        /* The user named this file: any refusal in it is the answer. */
        *c->err = *refusal;
        c->status = refusal->code;
        return 1;
    }
    if (h->kind != c->kind)
        return 0;
    c->status = plugin_new(lib, index, h, &c->found, c->err);
    return 1;
}

am_status am_loader_open(am_loader *l, const char *path, am_kind kind, am_plugin **out,
                         am_error *err)
{
    am_library *lib;
    am_status st = library_open(l, path, NULL, &lib, err);
    if (st != AM_OK)
        return st;
    open_ctx c = {kind, NULL, AM_OK, err};
    st = library_walk(lib, open_descriptor, &c, err);
    library_release(lib);
    if (st != AM_OK)
        return st;
    if (c.status != AM_OK)
        return c.status;
    if (!c.found)
        return loader_fail(err, AM_ERR_PLUGIN, path, "has no %s plugin", am_kind_name(kind));
    *out = c.found;
    return AM_OK;
}

/* ---- scan (for --list-plugins) --------------------------------------------------- */

typedef struct scan_ctx {
    am_loader *loader;
    am_loader_visit_fn fn;
    void *ctx;
    am_error err;
} scan_ctx;

static int scan_descriptor(void *vctx, am_library *lib, uint32_t index,
                           const am_plugin_header *h, const am_error *refusal)
{
    scan_ctx *c = vctx;
    if (refusal) {
        c->fn(c->ctx, lib->path, NULL, refusal);
        return 0;
    }
    am_plugin *p;
    if (plugin_new(lib, index, h, &p, &c->err) == AM_OK) {
        c->fn(c->ctx, lib->path, p, NULL);
        am_plugin_release(p);
    }
    return 0;
}

static void scan_file(void *vctx, const char *root, const char *path)
{
    scan_ctx *c = vctx;
    am_library *lib;
    if (library_open(c->loader, path, root, &lib, &c->err) != AM_OK) {
        c->fn(c->ctx, path, NULL, &c->err);
        return;
    }
    if (library_walk(lib, scan_descriptor, c, &c->err) != AM_OK)
        c->fn(c->ctx, path, NULL, &c->err);
    library_release(lib);
}

void am_loader_scan(am_loader *l, am_loader_visit_fn fn, void *ctx)
{
    scan_ctx c = {l, fn, ctx, {0}};
    for (size_t i = 0; i < l->n_dirs; i++)
        for_each_so(l->dirs[i], l->dirs[i], 1, scan_file, &c);
}

/* ---- parameters -------------------------------------------------------------------- */

const char *am_param_number(const am_param_spec *s, double v, char *buf, size_t size)
{
    if (s->type != AM_PARAM_REAL && is_integral(v) && fabs(v) < 1e18)
        snprintf(buf, size, "%.0f", v);
    else
        snprintf(buf, size, "%g", v);
    return buf;
}

static const char *type_name(am_param_type t)
{
    switch (t) {
    case AM_PARAM_BOOL: return "a boolean (true or false)";
    case AM_PARAM_INT: return "an integer";
    case AM_PARAM_REAL: return "a number";
    case AM_PARAM_STRING: return "a string";
    }
    return "?";
}

am_status am_plugin_set_param(am_plugin *p, const char *name, const char *text,
                              const char *where, am_error *err)
{
    const am_plugin_header *h = p->header;
    int i = am_plugin_param_index(p, name);
    if (i < 0) {
        const char *names[257];
        uint32_t n = h->n_params < 256 ? h->n_params : 256;
        for (uint32_t k = 0; k < n; k++)
            names[k] = h->params[k].name;
        names[n] = NULL;
        const char *close = am_closest(name, names);
        if (close)
            return loader_fail(err, AM_ERR_INPUT, NULL,
                               "%s: %s '%s' has no parameter '%s' (did you mean '%s'?)", where,
                               am_kind_name(h->kind), h->name, name, close);
        return loader_fail(err, AM_ERR_INPUT, NULL, "%s: %s '%s' has no parameter '%s'", where,
                           am_kind_name(h->kind), h->name, name);
    }
    const am_param_spec *s = &h->params[i];
    const char *unit = s->unit ? s->unit : "";
    const char *sp = *unit ? " " : "";
    if (s->type == AM_PARAM_STRING) {
        char *copy = strdup(text);
        if (!copy)
            return loader_fail(err, AM_ERR_NOMEM, NULL, "out of memory");
        free(p->strings[i]);
        p->strings[i] = copy;
        p->values[i].str = copy;
        return AM_OK;
    }
    double v;
    int ok = 0;
    if (s->type == AM_PARAM_BOOL) {
        if (!strcmp(text, "true") || !strcmp(text, "yes") || !strcmp(text, "1"))
            v = 1, ok = 1;
        else if (!strcmp(text, "false") || !strcmp(text, "no") || !strcmp(text, "0"))
            v = 0, ok = 1;
    } else {
        char *end = NULL;
        errno = 0;
        v = am_is_decimal(text) ? strtod(text, &end) : NAN;
        ok = isfinite(v) && end && *end == '\0' && errno == 0 &&
             (s->type == AM_PARAM_REAL || is_integral(v));
    }
    char lo[32], hi[32];
    am_param_number(s, s->min, lo, sizeof lo);
    am_param_number(s, s->max, hi, sizeof hi);
    if (!ok)
        return loader_fail(err, AM_ERR_INPUT, NULL,
                           "%s: parameter '%s' of %s '%s' must be %s in [%s, %s]%s%s, got '%s'",
                           where, s->name, am_kind_name(h->kind), h->name, type_name(s->type),
                           lo, hi, sp, unit, text);
    if (!(v >= s->min && v <= s->max))
        return loader_fail(err, AM_ERR_INPUT, NULL,
                           "%s: parameter '%s' of %s '%s' must be in [%s, %s]%s%s, got %s", where,
                           s->name, am_kind_name(h->kind), h->name, lo, hi, sp, unit, text);
    p->values[i].num = v;
    return AM_OK;
}
