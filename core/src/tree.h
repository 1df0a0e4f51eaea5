/* The position-annotated YAML tree the task loader builds with libyaml, and
 * the am_tree reader (plugin.h) that plugins use to read it.
 *
 * A tree is owned by its am_doc: every node, key and string lives until
 * am_doc_free(). Nodes carry the file name and the 1-based line and column
 * where they start. Scalars keep their text; numbers are parsed on demand.
 */
#ifndef AMPLAN_CORE_TREE_H
#define AMPLAN_CORE_TREE_H

#include <amplan/plugin.h>

/* Unit factors to SI for each am_quantity, chosen by the task's `units:`. */
typedef struct am_units {
    double factor[7]; /* indexed by am_quantity; AM_Q_NONE is 1 */
    const char *name[7]; /* the unit as written, e.g. "in" */
} am_units;

/* The SI units (m, rad, N*m, N, kg, s); angles default to deg in task files,
 * see am_units_default(). */
void am_units_si(am_units *u);
/* The task-file defaults: m, deg, N*m, N, kg, s. */
void am_units_default(am_units *u);
/* Set quantity q's unit by name ("in", "oz-in", ...). Returns AM_OK, or
 * AM_ERR_INPUT if the unit does not exist for q. */
am_status am_units_set(am_units *u, am_quantity q, const char *unit);
/* The unit names known for q, NULL-terminated, static (for messages). */
const char *const *am_units_names(am_quantity q);
/* "length", "angle", ... as written in a `units:` map; "" for AM_Q_NONE. */
const char *am_quantity_name(am_quantity q);
/* Apply a `units:` map node ({length: in, torque: oz-in}) on top of *u.
 * Fails (AM_ERR_INPUT, with the node's position) on an unknown quantity key,
 * a non-scalar value or an unknown unit; *u may then be partly updated. */
am_status am_units_read(am_units *u, const am_node *map, am_error *err);

typedef struct am_doc am_doc;

/* Parse path (YAML, one document) into a tree. On a syntax error, returns
 * AM_ERR_INPUT with "path:line:col: message"; AM_ERR_IO if it cannot be read.
 * *out is the caller's to free with am_doc_free(). */
am_status am_doc_load(const char *path, am_doc **out, am_error *err);
/* Parse a string as if it were the file named name (for tests and --param). */
am_status am_doc_parse(const char *name, const char *text, size_t len, am_doc **out,
                       am_error *err);
void am_doc_free(am_doc *doc); /* NULL is a no-op */

const am_node *am_doc_root(const am_doc *doc);
/* The SHA-256 (64 hex digits) of the bytes the document was parsed from. */
const char *am_doc_sha256(const am_doc *doc);
/* The units am_tree's number() converts with; set by the task loader. */
void am_doc_set_units(am_doc *doc, const am_units *u);

/* The reader handed to plugins in am_host.tree. Static, shared, thread-safe. */
const am_tree *am_tree_reader(void);

/* Fill err with a position-less message and return AM_ERR_INPUT (or code). */
am_status am_fail(am_error *err, am_status code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Render err as "file:line:col: message" into buf, with control characters
 * escaped (am_escape_controls): a message is one line, whatever it quotes. */
const char *am_error_format(const am_error *err, char *buf, size_t size);
/* Rewrite control characters and DEL in s (a buffer of size bytes) as \n,
 * \t, \r or \xNN, so text from a file cannot forge lines or send terminal
 * escapes; cut to fit, never inside an escape. */
void am_escape_controls(char *s, size_t size);
/* Whether s is a whole decimal number as the README promises ("-1.5",
 * "+.5", "2e-3"): no hexadecimal ("0x20", "-0x1.4p3"), inf, nan or spaces. */
int am_is_decimal(const char *s);

/* The closest of the NULL-terminated candidates to word (Levenshtein distance
 * at most max(2, len/3)), or NULL. */
const char *am_closest(const char *word, const char *const *candidates);

#endif /* AMPLAN_CORE_TREE_H */
