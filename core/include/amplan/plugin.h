/* amplan plugin ABI: the part every plugin kind shares.
 *
 * This header stands alone (it includes only the C standard library). A plugin
 * is a shared object that exports exactly one symbol, amplan_plugin(), which
 * returns a pointer to a static const descriptor for index 0, 1, ... and NULL
 * past the last. Every descriptor begins with an am_plugin_header; the rest of
 * the descriptor is specific to its kind (robot.h, sim.h, filter.h, fitness.h,
 * planner.h).
 *
 * Compatibility: the core accepts a descriptor only if its abi_major equals
 * AM_ABI_MAJOR, its abi_minor is <= AM_ABI_MINOR, and its size is at least the
 * size that the kind needs. Descriptors and the host table only ever grow at
 * the end, so an older plugin keeps working with a newer core of the same
 * major version.
 */
#ifndef AMPLAN_PLUGIN_H
#define AMPLAN_PLUGIN_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Minor versions: 1.0 the first; 1.1 appended am_robot_def.draw (robot.h);
 * 1.2 appended checkpoints: am_search_api's checkpoint_due, checkpoint and
 * resume_blob, and am_planner_def's caps (planner.h); 1.3 appended informed
 * search: am_robot_def.heuristic (robot.h), am_search_api's heuristic and
 * step_peak (planner.h); 1.4 appended am_sim_def.replay_drive_ff (sim.h, a
 * torque-commanded drive) and am_robot_def.dynamic_replay_detail (robot.h);
 * 1.5 appended am_search_api's migrate (GA islands, planner.h); 1.6 appended
 * am_robot_def's output words (limb_name .. output_flags, robot.h), the hot
 * path's cheaper calls (am_robot_def's apply_quiet and describe_geometry,
 * robot.h; am_filter_def's reads, filter.h), and the search API's grow and
 * simplify (planner.h). */
#define AM_ABI_MAJOR 1
#define AM_ABI_MINOR 6

/* Mark the one exported symbol; build plugins with -fvisibility=hidden. */
#define AM_PLUGIN_EXPORT __attribute__((visibility("default")))

/* ---- status codes and the error record ---------------------------------- */

/* Functions that can fail return one of these and fill a caller-owned
 * am_error. The numeric values of the user-facing ones match the exit codes of
 * the amplan command (DESIGN.md): 2 input error, 3 plugin error. */
typedef enum am_status {
    AM_OK = 0,
    AM_NO_PLAN = 1,    /* searched, found no plan reaching the goal */
    AM_ERR_INPUT = 2,  /* bad task file, plan file, parameter or usage */
    AM_ERR_PLUGIN = 3, /* plugin missing, refused, or failed */
    AM_ERR_NOMEM = 4,  /* out of memory */
    AM_ERR_IO = 5,     /* a file could not be read or written */
    AM_ERR_INTERNAL = 6
} am_status;

#define AM_ERROR_FILE_MAX 512
#define AM_ERROR_MSG_MAX 1024

/* A caller-owned error record. line and col are 1-based; 0 means "no
 * position". am_error_format() in the core renders it as
 * "file:line:col: message", or "file: message", or "message". */
typedef struct am_error {
    am_status code;
    int line;
    int col;
    char file[AM_ERROR_FILE_MAX];
    char msg[AM_ERROR_MSG_MAX];
} am_error;

/* ---- plugin kinds -------------------------------------------------------- */

typedef enum am_kind {
    AM_KIND_ROBOT = 1,
    AM_KIND_SIM = 2,
    AM_KIND_FILTER = 3,
    AM_KIND_FITNESS = 4,
    AM_KIND_PLANNER = 5
} am_kind;

/* ---- parameters ---------------------------------------------------------- */

typedef enum am_param_type {
    AM_PARAM_BOOL = 1,
    AM_PARAM_INT = 2,
    AM_PARAM_REAL = 3,
    AM_PARAM_STRING = 4
} am_param_type;

/* One declared parameter. For BOOL, INT and REAL the default is def and the
 * inclusive range is [min, max]; for STRING the default is def_str and the
 * range is not used. unit is a display string in SI ("m", "N*m", "rad", "")
 * or "" for a dimensionless value; values are given and stored in that unit. */
typedef struct am_param_spec {
    const char *name;
    am_param_type type;
    double def;
    const char *def_str;
    double min;
    double max;
    const char *unit;
    const char *help;
} am_param_spec;

/* The value of one parameter, in the order of the plugin's spec. For BOOL the
 * number is 0 or 1, for INT it is integral. str is set only for STRING; it is
 * owned by the core and lives as long as the plugin instance. */
typedef struct am_param_value {
    double num;
    const char *str;
} am_param_value;

typedef struct am_params {
    size_t count;                /* == the spec's n_params */
    const am_param_value *value; /* value[i] belongs to params[i] */
} am_params;

/* ---- the common descriptor header --------------------------------------- */

/* abi_major, abi_minor, size, kind and name keep this layout in every ABI
 * version, so a loader can always say what it refuses and why. */
typedef struct am_plugin_header {
    uint16_t abi_major;   /* AM_ABI_MAJOR at build time */
    uint16_t abi_minor;   /* AM_ABI_MINOR at build time */
    uint32_t size;        /* sizeof the whole kind descriptor */
    am_kind kind;
    const char *name;     /* the name tasks and the command line use */
    const char *version;  /* the plugin's own version, e.g. "0.1.0" */
    const char *description; /* one line */
    const am_param_spec *params;
    uint32_t n_params;
} am_plugin_header;

/* Fill the first fields of a descriptor: AM_PLUGIN_HEADER(AM_KIND_ROBOT,
 * am_robot_def, "libra", "0.1.0", "...", specs, n). */
#define AM_PLUGIN_HEADER(kind_, type_, name_, version_, desc_, params_, n_params_) \
    { AM_ABI_MAJOR, AM_ABI_MINOR, (uint32_t)sizeof(type_), (kind_), (name_),       \
      (version_), (desc_), (params_), (n_params_) }

/* The one exported entry point. */
typedef const am_plugin_header *(*am_plugin_entry_fn)(uint32_t index);
#define AM_PLUGIN_ENTRY_NAME "amplan_plugin"

/* ---- the parsed task tree ------------------------------------------------ */

/* A node of the task file, annotated with its position. Opaque: plugins read
 * it only through the am_tree functions in the host table. Nodes are owned by
 * the core and live as long as the task. */
typedef struct am_node am_node;

typedef enum am_node_type {
    AM_NODE_NULL = 0, /* ~, null, or an empty value */
    AM_NODE_SCALAR = 1,
    AM_NODE_SEQ = 2,
    AM_NODE_MAP = 3
} am_node_type;

/* Physical quantities the host converts from the task's declared units to SI. */
typedef enum am_quantity {
    AM_Q_NONE = 0,   /* a plain number */
    AM_Q_LENGTH = 1, /* to m */
    AM_Q_ANGLE = 2,  /* to rad */
    AM_Q_TORQUE = 3, /* to N*m */
    AM_Q_FORCE = 4,  /* to N */
    AM_Q_MASS = 5,   /* to kg */
    AM_Q_TIME = 6    /* to s */
} am_quantity;

/* Read-only access to the tree. Every function accepts NULL for a missing node
 * and then returns the "absent" answer (type NULL, length 0, NULL pointer).
 * Functions that return am_status fill err with the node's file:line:col. */
typedef struct am_tree {
    am_node_type (*type)(const am_node *n);
    /* Number of items of a SEQ or pairs of a MAP; 0 otherwise. */
    size_t (*length)(const am_node *n);
    /* Item i of a SEQ, or the value of pair i of a MAP. */
    const am_node *(*item)(const am_node *n, size_t i);
    /* Key of pair i of a MAP (a scalar node), NULL otherwise. */
    const am_node *(*key)(const am_node *n, size_t i);
    /* Value for key in a MAP, NULL if absent. */
    const am_node *(*get)(const am_node *map, const char *key);
    /* Text of a SCALAR, NULL otherwise. */
    const char *(*text)(const am_node *n);
    /* Position: file name, 1-based line and column. */
    const char *(*file)(const am_node *n);
    int (*line)(const am_node *n);
    int (*col)(const am_node *n);
    /* Read a number and convert it from the task's units of q to SI. Fails
     * (AM_ERR_INPUT) if n is not a scalar number. */
    am_status (*number)(const am_node *n, am_quantity q, double *out, am_error *err);
    /* Read an integer; fails unless n is an integral scalar in [min, max]. */
    am_status (*integer)(const am_node *n, long min, long max, long *out, am_error *err);
    /* Fill err with "file:line:col: message" at n and return AM_ERR_INPUT. */
    am_status (*fail)(const am_node *n, am_error *err, const char *fmt, ...)
        __attribute__((format(printf, 3, 4)));
    /* Fail if map has a key not in the NULL-terminated list allowed; the
     * message suggests the closest allowed key. Also fails if map is not a
     * MAP. */
    am_status (*check_keys)(const am_node *map, const char *const *allowed, am_error *err);
    /* Load another YAML file (e.g. a robot's model parameters) as a tree.
     * A relative path that names no file from the current folder is looked
     * up in amplan's data folder (the source tree, or an installed amplan's
     * share/amplan), so a plugin names its model "robots/NAME/NAME.yaml".
     * number() converts with the file's own top-level `units:` map if it has
     * one, else with the task-file defaults (m, deg, N*m, N, kg, s). *root is
     * the caller's; free it with release(). Errors say file:line:col. */
    am_status (*load)(const char *path, const am_node **root, am_error *err);
    void (*release)(const am_node *root); /* NULL is a no-op */
} am_tree;

/* ---- host services -------------------------------------------------------- */

typedef enum am_log_level {
    AM_LOG_DEBUG = 0,
    AM_LOG_INFO = 1,
    AM_LOG_WARN = 2
} am_log_level;

struct am_sim_api; /* sim.h */

/* The services the core offers a plugin, handed to create() and valid until
 * destroy(). size is sizeof(am_host) as the core was built; the table only
 * grows at the end, so a plugin checks size before using a field newer than
 * those of AM_ABI_MINOR 0. Plugins never print and never exit: they log
 * through the host and return errors. */
typedef struct am_host {
    uint32_t size;
    uint16_t abi_major;
    uint16_t abi_minor;
    void *ctx; /* the first argument of every callback below */

    void (*log)(void *ctx, am_log_level level, const char *fmt, ...)
        __attribute__((format(printf, 3, 4)));

    /* The task tree reader. */
    const am_tree *tree;

    /* The simulation plugin chosen for this run (may be NULL for plugins that
     * need none); see sim.h. */
    const struct am_sim_api *sim;
} am_host;

#ifdef __cplusplus
}
#endif

#endif /* AMPLAN_PLUGIN_H */
