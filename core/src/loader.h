/* The plugin loader: finds plugins by name on the search path, opens them,
 * checks their descriptors against the ABI, and keeps typed, reference-counted
 * handles (after lilv: a library stays open until the last plugin handle and
 * the last instance made from it are gone).
 *
 * Search path, in order: each folder of $AMPLAN_PLUGIN_PATH (colon-separated),
 * the build tree (AM_BUILD_DIR: its plugins/ and robots/ folders; not for the
 * installed amplan, paths.h), then the installed plugin folder
 * (AM_PLUGIN_INSTALL_DIR). A folder is searched for
 * *.so files in it and in its direct sub-folders.
 *
 * Permissions: before a file is opened (dlopen runs its code), the file and
 * every folder from its own up to the search-path folder (only its own
 * folder for an explicit path) must be owned by root or this user and
 * writable by no one but the owner (a sticky folder such as /tmp passes).
 * A refusal says "refused: ..." with the file or folder, its mode and the
 * chmod that fixes it. The file is opened once and what was opened is
 * checked and loaded (dlopen of /proc/self/fd/N), so swapping the name
 * between check and load changes nothing: the open file must be a regular
 * file, root's or this user's, writable by its owner only, and every folder
 * of its real path (up to "/") must pass the folder check; a symbolic link on
 * the way must be root's or this user's.
 */
#ifndef AMPLAN_CORE_LOADER_H
#define AMPLAN_CORE_LOADER_H

#include <amplan/plugin.h>

typedef struct am_loader am_loader;
typedef struct am_library am_library;

/* A loaded plugin descriptor: which library, which entry, the header and
 * the parameter values in effect. Created by the loader, released with
 * am_plugin_release(). */
typedef struct am_plugin {
    am_library *lib;
    const am_plugin_header *header; /* points into the library */
    const char *path;               /* the library's file, owned by lib */
    uint32_t index;                 /* amplan_plugin(index) */
    am_param_value *values;         /* header->n_params entries */
    char **strings;                 /* owned copies of STRING values */
    int refs;
} am_plugin;

/* A new loader. plugin_path is a colon-separated list of folders searched
 * first (normally getenv("AMPLAN_PLUGIN_PATH"), may be NULL). The caller
 * frees it with am_loader_free() after releasing every plugin. */
am_status am_loader_new(const char *plugin_path, am_loader **out, am_error *err);
void am_loader_free(am_loader *loader); /* NULL is a no-op */

/* Tests only: fn(ctx, path) runs after a file's checks and before its load,
 * to show that replacing the file then changes nothing. */
typedef void (*am_loader_hook)(void *ctx, const char *path);
void am_loader_set_hook(am_loader *loader, am_loader_hook fn, void *ctx);

/* The folders searched, in order (borrowed, NULL-terminated). */
const char *const *am_loader_dirs(const am_loader *loader);

/* Find the plugin of the given kind and name on the search path. Returns
 * AM_ERR_PLUGIN with "no KIND plugin named 'NAME' (found: a, b; search path:
 * ...)" when there is none (followed by "; FILE was refused: why" if a file
 * was skipped for its permissions), or the refusal of a file that does
 * provide the name but fails its checks. *out is the caller's to release. */
am_status am_loader_find(am_loader *loader, am_kind kind, const char *name,
                         am_plugin **out, am_error *err);

/* Open the file at path (an explicit path from the command line) and take its
 * first descriptor of kind. Refuses (AM_ERR_PLUGIN, "refused: ...") a file
 * or folder others may write, as above. */
am_status am_loader_open(am_loader *loader, const char *path, am_kind kind,
                         am_plugin **out, am_error *err);

/* Check one library file without keeping it: calls fn for every descriptor
 * that passes (with a handle the callee may retain) or once with the refusal.
 * Used by --list-plugins. */
typedef void (*am_loader_visit_fn)(void *ctx, const char *path, am_plugin *plugin,
                                   const am_error *refusal);
void am_loader_scan(am_loader *loader, am_loader_visit_fn fn, void *ctx);

/* Reference counting: every instance created from a plugin holds one. */
am_plugin *am_plugin_retain(am_plugin *p);
void am_plugin_release(am_plugin *p); /* NULL is a no-op */

/* A planner plugin's AM_PLANNER_* caps (0 for a descriptor older than ABI 1.2). */
uint32_t am_planner_caps(const am_plugin *planner);
/* A filter's AM_FILTER_READS_* flags (filter.h; 0, "reads everything", for
 * a descriptor older than ABI 1.6). */
struct am_filter_def;
uint32_t am_filter_reads(const struct am_filter_def *filter);

/* The kind's name ("robot", ...) and the minimum descriptor size the ABI
 * needs for it (0 for an unknown kind). */
const char *am_kind_name(am_kind kind);
size_t am_kind_min_size(am_kind kind);

/* Set one parameter from text (the command line's --param NAME.P=VALUE or a
 * task key). where is the message prefix ("--param ga.seed=x" or
 * "file:line:col"). Refuses unknown names (suggesting the closest), wrong
 * types and values outside the range, naming the range and unit. */
am_status am_plugin_set_param(am_plugin *p, const char *name, const char *text,
                              const char *where, am_error *err);
/* v (a default or a bound of s) as text into buf: whole for an integer or a
 * boolean ("4294967295", not %g's "4.29497e+09"), %g for a real. */
const char *am_param_number(const am_param_spec *s, double v, char *buf, size_t size);
/* The values as the plugin's create() takes them (borrowed from p). */
am_params am_plugin_params(const am_plugin *p);
/* Index of the parameter called name, or -1. */
int am_plugin_param_index(const am_plugin *p, const char *name);

#endif /* AMPLAN_CORE_LOADER_H */
