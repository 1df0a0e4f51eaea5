/* The position-annotated YAML tree, built from libyaml's event stream, and the
 * am_tree reader plugins use to read it.
 *
 * Why events and not libyaml's document API: the document API resolves
 * aliases silently and loses the difference between a plain `~` and a quoted
 * "~"; with events we see both, and we check duplicate keys as they come. */
#include "tree.h"
#include "paths.h"

#include <glib.h>
#include <yaml.h>

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io_limits.h"

struct am_node {
    am_node_type type;
    int line, col;     /* 1-based */
    am_doc *doc;       /* for the file name and the units number() uses */
    char *text;        /* SCALAR text (kept for NULL nodes too), owned */
    size_t n;          /* items (SEQ) or pairs (MAP) */
    size_t cap, kcap;  /* capacities of items and keys */
    am_node **items;   /* SEQ items, or MAP values */
    am_node **keys;    /* MAP keys, parallel to items */
};

struct am_doc {
    char *file;
    am_node *root;
    am_units units;
    am_node **all; /* every node, so freeing needs no recursion */
    size_t n_all, cap_all;
    char sha256[65]; /* of the bytes parsed */
};

/* ---- errors ---------------------------------------------------------------- */

__attribute__((format(printf, 6, 0))) static am_status
vfail_at(am_error *err, am_status code, const char *file, int line, int col, const char *fmt,
         va_list ap)
{
    if (!err)
        return code;
    err->code = code;
    err->line = file ? line : 0;
    err->col = file ? col : 0;
    snprintf(err->file, sizeof(err->file), "%s", file ? file : "");
    vsnprintf(err->msg, sizeof(err->msg), fmt, ap);
    return code;
}

__attribute__((format(printf, 6, 7))) static am_status
fail_at(am_error *err, am_status code, const char *file, int line, int col, const char *fmt,
        ...)
{
    va_list ap;
    va_start(ap, fmt);
    am_status st = vfail_at(err, code, file, line, col, fmt, ap);
    va_end(ap);
    return st;
}

am_status am_fail(am_error *err, am_status code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    am_status st = vfail_at(err, code, NULL, 0, 0, fmt, ap);
    va_end(ap);
    return st;
}

const char *am_error_format(const am_error *err, char *buf, size_t size)
{
    if (!buf || size == 0)
        return buf;
    if (!err)
        buf[0] = '\0';
    else if (err->file[0] && err->line > 0 && err->col > 0)
        snprintf(buf, size, "%s:%d:%d: %s", err->file, err->line, err->col, err->msg);
    else if (err->file[0] && err->line > 0)
        snprintf(buf, size, "%s:%d: %s", err->file, err->line, err->msg);
    else if (err->file[0])
        snprintf(buf, size, "%s: %s", err->file, err->msg);
    else
        snprintf(buf, size, "%s", err->msg);
    am_escape_controls(buf, size);
    return buf;
}

void am_escape_controls(char *s, size_t size)
{
    size_t n = strlen(s), extra = 0;
    for (size_t i = 0; i < n; i++)
        if ((unsigned char)s[i] < 0x20 || s[i] == 0x7f)
            extra += 3;
    if (!extra)
        return;
    char *copy = strdup(s);
    if (!copy) { /* no memory for the escapes: at least no raw control character */
        for (size_t i = 0; i < n; i++)
            if ((unsigned char)s[i] < 0x20 || s[i] == 0x7f)
                s[i] = '?';
        return;
    }
    size_t o = 0;
    for (size_t i = 0; i < n && o + 1 < size; i++) {
        unsigned char c = (unsigned char)copy[i];
        char esc[8];
        if (c == '\n')
            snprintf(esc, sizeof esc, "\\n");
        else if (c == '\t')
            snprintf(esc, sizeof esc, "\\t");
        else if (c == '\r')
            snprintf(esc, sizeof esc, "\\r");
        else if (c < 0x20 || c == 0x7f)
            snprintf(esc, sizeof esc, "\\x%02x", c);
        else
            esc[0] = (char)c, esc[1] = '\0';
        size_t k = strlen(esc);
        if (o + k + 1 > size)
            break; /* cut, never half an escape */
        memcpy(s + o, esc, k);
        o += k;
    }
    s[o] = '\0';
    free(copy);
}

static am_status nomem(am_error *err) { return am_fail(err, AM_ERR_NOMEM, "out of memory"); }

/* ---- building ------------------------------------------------------------- */

/* Grow the array p (capacity *cap items of elem bytes) to hold at least
 * need items. Returns the (possibly moved) array, or NULL when out of memory
 * (p is then still valid and still the caller's). */
static void *grow(void *p, size_t *cap, size_t need, size_t elem)
{
    if (need <= *cap)
        return p;
    size_t c = *cap ? *cap * 2 : 4;
    while (c < need)
        c *= 2;
    void *q = realloc(p, c * elem);
    if (q)
        *cap = c;
    return q;
}

static int mark_int(size_t v) { return v >= (size_t)INT_MAX ? INT_MAX : (int)v + 1; }

typedef struct frame {
    am_node *node; /* an open SEQ or MAP */
    am_node *key;  /* MAP: the key waiting for its value */
} frame;

typedef struct builder {
    am_doc *doc;
    frame *stack;
    size_t depth, cap;
    int docs; /* documents seen */
    am_error *err;
} builder;

static am_node *new_node(builder *b, am_node_type type, yaml_mark_t m)
{
    am_doc *doc = b->doc;
    void *all = grow(doc->all, &doc->cap_all, doc->n_all + 1, sizeof(*doc->all));
    if (!all)
        return NULL;
    doc->all = all;
    am_node *n = calloc(1, sizeof(*n));
    if (!n)
        return NULL;
    doc->all[doc->n_all++] = n;
    n->type = type;
    n->line = mark_int(m.line);
    n->col = mark_int(m.column);
    n->doc = doc;
    return n;
}

/* Hang a new node under the innermost open SEQ or MAP (or make it the root). */
static am_status attach(builder *b, am_node *n)
{
    if (b->depth == 0) {
        assert(!b->doc->root);
        b->doc->root = n;
        return AM_OK;
    }
    frame *f = &b->stack[b->depth - 1];
    am_node *parent = f->node;
    if (parent->type == AM_NODE_MAP && !f->key) {
        if (n->type != AM_NODE_SCALAR && n->type != AM_NODE_NULL)
            return fail_at(b->err, AM_ERR_INPUT, b->doc->file, n->line, n->col,
                           "mapping keys must be scalars");
        n->type = AM_NODE_SCALAR; /* a key `~` is the text "~" */
        for (size_t i = 0; i < parent->n; i++) {
            const am_node *k = parent->keys[i];
            if (strcmp(k->text, n->text) == 0)
                return fail_at(b->err, AM_ERR_INPUT, b->doc->file, n->line, n->col,
                               "duplicate key '%s' (first at line %d)", n->text, k->line);
        }
        f->key = n;
        return AM_OK;
    }
    void *items = grow(parent->items, &parent->cap, parent->n + 1, sizeof(*parent->items));
    if (!items)
        return nomem(b->err);
    parent->items = items;
    if (parent->type == AM_NODE_MAP) {
        void *keys = grow(parent->keys, &parent->kcap, parent->n + 1, sizeof(*parent->keys));
        if (!keys)
            return nomem(b->err);
        parent->keys = keys;
        parent->keys[parent->n] = f->key;
        f->key = NULL;
    }
    parent->items[parent->n++] = n;
    return AM_OK;
}

static int plain_null(const yaml_event_t *ev)
{
    const char *s = (const char *)ev->data.scalar.value;
    if (ev->data.scalar.style != YAML_PLAIN_SCALAR_STYLE || ev->data.scalar.tag)
        return 0;
    return !*s || !strcmp(s, "~") || !strcmp(s, "null") || !strcmp(s, "Null") ||
           !strcmp(s, "NULL");
}

static am_status refuse_anchor(builder *b, const yaml_event_t *ev, const yaml_char_t *anchor)
{
    if (!anchor)
        return AM_OK;
    return fail_at(b->err, AM_ERR_INPUT, b->doc->file, mark_int(ev->start_mark.line),
                   mark_int(ev->start_mark.column), "aliases are not supported (anchor '&%s')",
                   (const char *)anchor);
}

static am_status on_event(builder *b, const yaml_event_t *ev)
{
    const char *file = b->doc->file;
    int line = mark_int(ev->start_mark.line), col = mark_int(ev->start_mark.column);
    am_node *n;
    am_status st;
    switch (ev->type) {
    case YAML_DOCUMENT_START_EVENT:
        if (b->docs++ > 0)
            return fail_at(b->err, AM_ERR_INPUT, file, line, col,
                           "only one YAML document is supported");
        return AM_OK;
    case YAML_ALIAS_EVENT:
        return fail_at(b->err, AM_ERR_INPUT, file, line, col,
                       "aliases are not supported (alias '*%s')",
                       (const char *)ev->data.alias.anchor);
    case YAML_SCALAR_EVENT:
        if ((st = refuse_anchor(b, ev, ev->data.scalar.anchor)) != AM_OK)
            return st;
        n = new_node(b, plain_null(ev) ? AM_NODE_NULL : AM_NODE_SCALAR, ev->start_mark);
        /* A NUL would cut the text short unseen ("libra\0/evil" read as
         * "libra"): no amplan value holds one. */
        if (memchr(ev->data.scalar.value, 0, ev->data.scalar.length))
            return fail_at(b->err, AM_ERR_INPUT, b->doc->file, mark_int(ev->start_mark.line),
                           mark_int(ev->start_mark.column),
                           "a NUL character (\\0) is not allowed in a value");
        if (!n || !(n->text = malloc(ev->data.scalar.length + 1)))
            return nomem(b->err);
        memcpy(n->text, ev->data.scalar.value, ev->data.scalar.length);
        n->text[ev->data.scalar.length] = '\0';
        return attach(b, n);
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT: {
        int seq = ev->type == YAML_SEQUENCE_START_EVENT;
        st = refuse_anchor(b, ev, seq ? ev->data.sequence_start.anchor
                                      : ev->data.mapping_start.anchor);
        if (st != AM_OK)
            return st;
        if (b->depth >= AM_YAML_MAX_DEPTH)
            return fail_at(b->err, AM_ERR_INPUT, b->doc->file, mark_int(ev->start_mark.line),
                           mark_int(ev->start_mark.column),
                           "nested deeper than %d sequences and mappings, the most amplan reads",
                           AM_YAML_MAX_DEPTH);
        n = new_node(b, seq ? AM_NODE_SEQ : AM_NODE_MAP, ev->start_mark);
        if (!n)
            return nomem(b->err);
        if ((st = attach(b, n)) != AM_OK)
            return st;
        void *stack = grow(b->stack, &b->cap, b->depth + 1, sizeof(*b->stack));
        if (!stack)
            return nomem(b->err);
        b->stack = stack;
        b->stack[b->depth++] = (frame){n, NULL};
        return AM_OK;
    }
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT:
        assert(b->depth > 0);
        b->depth--;
        return AM_OK;
    default: /* stream start/end, document end, no event */
        return AM_OK;
    }
}

static am_status syntax_error(const yaml_parser_t *p, const char *file, am_error *err)
{
    const char *problem = p->problem ? p->problem : "invalid YAML";
    switch (p->error) {
    case YAML_MEMORY_ERROR:
        return nomem(err);
    case YAML_READER_ERROR: /* no line/column for these, only a byte offset */
        return fail_at(err, AM_ERR_INPUT, file, 0, 0, "%s (at byte %zu)", problem,
                       p->problem_offset);
    default:
        return fail_at(err, AM_ERR_INPUT, file, mark_int(p->problem_mark.line),
                       mark_int(p->problem_mark.column), "%s", problem);
    }
}

am_status am_doc_parse(const char *name, const char *text, size_t len, am_doc **out,
                       am_error *err)
{
    assert(name && (text || len == 0) && out);
    *out = NULL;
    am_doc *doc = calloc(1, sizeof(*doc));
    if (!doc || !(doc->file = strdup(name))) {
        free(doc);
        return nomem(err);
    }
    am_units_default(&doc->units);
    /* What was parsed, not what a second read of the path would give (a
     * pipe gives nothing the second time). */
    gchar *sum = g_compute_checksum_for_data(G_CHECKSUM_SHA256,
                                             (const guchar *)(text ? text : ""), len);
    if (!sum) {
        am_doc_free(doc);
        return nomem(err);
    }
    snprintf(doc->sha256, sizeof doc->sha256, "%s", sum);
    g_free(sum);

    yaml_parser_t p;
    if (!yaml_parser_initialize(&p)) {
        am_doc_free(doc);
        return nomem(err);
    }
    yaml_parser_set_input_string(&p, (const unsigned char *)(text ? text : ""), len);
    builder b = {.doc = doc, .err = err};
    am_status st = AM_OK;
    for (int done = 0; !done && st == AM_OK;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&p, &ev)) {
            st = syntax_error(&p, doc->file, err);
            break;
        }
        st = on_event(&b, &ev);
        done = ev.type == YAML_STREAM_END_EVENT;
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&p);
    free(b.stack);

    /* A file with nothing but comments, or a bare `---`, has no content. */
    if (st == AM_OK && (!doc->root || (doc->root->type == AM_NODE_NULL && !doc->root->text[0])))
        st = fail_at(err, AM_ERR_INPUT, doc->file, 0, 0, "empty file");
    if (st != AM_OK) {
        am_doc_free(doc);
        return st;
    }
    *out = doc;
    return AM_OK;
}

am_status am_doc_load(const char *path, am_doc **out, am_error *err)
{
    assert(path && out);
    *out = NULL;
    char *buf, why[200];
    size_t len;
    int rc = am_read_input(path, &buf, &len, why, sizeof why);
    if (rc)
        return fail_at(err, AM_ERR_IO, path, 0, 0, "%s: %s", rc == 1 ? "cannot open" : "cannot read",
                       why);
    am_status st = am_doc_parse(path, buf, len, out, err);
    free(buf);
    return st;
}

void am_doc_free(am_doc *doc)
{
    if (!doc)
        return;
    for (size_t i = 0; i < doc->n_all; i++) {
        am_node *n = doc->all[i];
        free(n->text);
        free(n->items);
        free(n->keys);
        free(n);
    }
    free(doc->all);
    free(doc->file);
    free(doc);
}

const am_node *am_doc_root(const am_doc *doc) { return doc ? doc->root : NULL; }

const char *am_doc_sha256(const am_doc *doc) { return doc->sha256; }

void am_doc_set_units(am_doc *doc, const am_units *u)
{
    assert(doc && u);
    doc->units = *u;
}

/* ---- nearest word ---------------------------------------------------------- */

/* Levenshtein distance of a and b; SIZE_MAX if out of memory. */
static size_t edit_distance(const char *a, size_t la, const char *b, size_t lb)
{
    size_t *row = malloc((lb + 1) * sizeof(*row));
    if (!row)
        return SIZE_MAX;
    for (size_t j = 0; j <= lb; j++)
        row[j] = j;
    for (size_t i = 1; i <= la; i++) {
        size_t diag = row[0]; /* row[i-1][j-1] */
        row[0] = i;
        for (size_t j = 1; j <= lb; j++) {
            size_t up = row[j];
            size_t best = diag + (a[i - 1] != b[j - 1]);
            if (up + 1 < best)
                best = up + 1;
            if (row[j - 1] + 1 < best)
                best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    size_t d = row[lb];
    free(row);
    return d;
}

const char *am_closest(const char *word, const char *const *candidates)
{
    if (!word || !candidates)
        return NULL;
    size_t lw = strlen(word);
    size_t limit = lw / 3 > 2 ? lw / 3 : 2;
    const char *best = NULL;
    size_t best_d = limit + 1;
    for (size_t i = 0; candidates[i]; i++) {
        size_t lc = strlen(candidates[i]);
        if ((lc > lw ? lc - lw : lw - lc) >= best_d)
            continue; /* the length difference alone is too far */
        size_t d = edit_distance(word, lw, candidates[i], lc);
        if (d < best_d) {
            best_d = d;
            best = candidates[i];
        }
    }
    return best;
}

/* ---- the reader ------------------------------------------------------------- */

static int is_container(const am_node *n)
{
    return n && (n->type == AM_NODE_SEQ || n->type == AM_NODE_MAP);
}

static am_node_type r_type(const am_node *n) { return n ? n->type : AM_NODE_NULL; }
static size_t r_length(const am_node *n) { return is_container(n) ? n->n : 0; }

static const am_node *r_item(const am_node *n, size_t i)
{
    return is_container(n) && i < n->n ? n->items[i] : NULL;
}

static const am_node *r_key(const am_node *n, size_t i)
{
    return n && n->type == AM_NODE_MAP && i < n->n ? n->keys[i] : NULL;
}

static const am_node *r_get(const am_node *map, const char *key)
{
    if (!map || map->type != AM_NODE_MAP || !key)
        return NULL;
    for (size_t i = 0; i < map->n; i++)
        if (strcmp(map->keys[i]->text, key) == 0)
            return map->items[i];
    return NULL;
}

static const char *r_text(const am_node *n)
{
    return n && n->type == AM_NODE_SCALAR ? n->text : NULL;
}

static const char *r_file(const am_node *n) { return n ? n->doc->file : NULL; }
static int r_line(const am_node *n) { return n ? n->line : 0; }
static int r_col(const am_node *n) { return n ? n->col : 0; }

__attribute__((format(printf, 3, 4))) static am_status r_fail(const am_node *n, am_error *err,
                                                              const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    am_status st = n ? vfail_at(err, AM_ERR_INPUT, n->doc->file, n->line, n->col, fmt, ap)
                     : vfail_at(err, AM_ERR_INPUT, NULL, 0, 0, fmt, ap);
    va_end(ap);
    return st;
}

/* What a node is, for "expected ..., got <this>" messages. */
static const char *describe(const am_node *n)
{
    if (!n)
        return "nothing";
    switch (n->type) {
    case AM_NODE_NULL: return "an empty value";
    case AM_NODE_SEQ: return "a sequence";
    case AM_NODE_MAP: return "a mapping";
    case AM_NODE_SCALAR: break;
    }
    return "a scalar";
}

int am_is_decimal(const char *s)
{
    size_t i = 0, digits = 0;
    if (s[i] == '+' || s[i] == '-')
        i++;
    for (; isdigit((unsigned char)s[i]); i++)
        digits++;
    if (s[i] == '.')
        for (i++; isdigit((unsigned char)s[i]); i++)
            digits++;
    if (!digits)
        return 0;
    if (s[i] == 'e' || s[i] == 'E') {
        i++;
        if (s[i] == '+' || s[i] == '-')
            i++;
        if (!isdigit((unsigned char)s[i]))
            return 0;
        while (isdigit((unsigned char)s[i]))
            i++;
    }
    return s[i] == '\0';
}

static am_status r_number(const am_node *n, am_quantity q, double *out, am_error *err)
{
    assert(out && (unsigned)q <= AM_Q_TIME);
    if (!n || n->type != AM_NODE_SCALAR)
        return r_fail(n, err, "expected a number, got %s", describe(n));
    const char *s = n->text;
    char *end = NULL;
    double v = 0.0;
    if (am_is_decimal(s)) /* not strtod's hexadecimal, inf or nan */
        v = strtod(s, &end);
    if (!end || end == s || *end || !isfinite(v))
        return r_fail(n, err, "expected a number, got '%s'", s);
    v *= n->doc->units.factor[q];
    if (!isfinite(v))
        return r_fail(n, err, "expected a number, got '%s'", s);
    *out = v;
    return AM_OK;
}

static am_status r_integer(const am_node *n, long min, long max, long *out, am_error *err)
{
    assert(out && min <= max);
    char range[96];
    if (min == LONG_MIN && max == LONG_MAX)
        snprintf(range, sizeof(range), "an integer");
    else if (max == LONG_MAX)
        snprintf(range, sizeof(range), "an integer >= %ld", min);
    else if (min == LONG_MIN)
        snprintf(range, sizeof(range), "an integer <= %ld", max);
    else
        snprintf(range, sizeof(range), "an integer between %ld and %ld", min, max);
    if (!n || n->type != AM_NODE_SCALAR)
        return r_fail(n, err, "expected %s, got %s", range, describe(n));
    const char *s = n->text;
    char *end = NULL;
    long v = 0;
    errno = 0;
    if (*s && !isspace((unsigned char)*s))
        v = strtol(s, &end, 10);
    if (!end || end == s || *end || errno == ERANGE || v < min || v > max)
        return r_fail(n, err, "'%s' must be %s", s, range);
    *out = v;
    return AM_OK;
}

static am_status r_check_keys(const am_node *map, const char *const *allowed, am_error *err)
{
    assert(allowed);
    if (!map || map->type != AM_NODE_MAP)
        return r_fail(map, err, "expected a mapping");
    for (size_t i = 0; i < map->n; i++) {
        const am_node *k = map->keys[i];
        size_t j = 0;
        while (allowed[j] && strcmp(allowed[j], k->text) != 0)
            j++;
        if (allowed[j])
            continue;
        const char *close = am_closest(k->text, allowed);
        if (close)
            return r_fail(k, err, "unknown key '%s' (did you mean '%s'?)", k->text, close);
        return r_fail(k, err, "unknown key '%s'", k->text);
    }
    return AM_OK;
}

static am_status r_load(const char *path, const am_node **root, am_error *err)
{
    assert(path && root);
    *root = NULL;
    am_doc *doc;
    char data[4096];
    am_status st = am_doc_load(am_paths_data_file(path, data, sizeof data), &doc, err);
    if (st != AM_OK)
        return st;
    const am_node *units = r_get(doc->root, "units");
    if (units && (st = am_units_read(&doc->units, units, err)) != AM_OK) {
        am_doc_free(doc);
        return st;
    }
    *root = doc->root;
    return AM_OK;
}

static void r_release(const am_node *root)
{
    if (!root)
        return;
    assert(root == root->doc->root); /* only roots that load() returned */
    am_doc_free(root->doc);
}

const am_tree *am_tree_reader(void)
{
    static const am_tree reader = {
        .type = r_type,
        .length = r_length,
        .item = r_item,
        .key = r_key,
        .get = r_get,
        .text = r_text,
        .file = r_file,
        .line = r_line,
        .col = r_col,
        .number = r_number,
        .integer = r_integer,
        .fail = r_fail,
        .check_keys = r_check_keys,
        .load = r_load,
        .release = r_release,
    };
    return &reader;
}
