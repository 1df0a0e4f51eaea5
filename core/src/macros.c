/* Macro-module libraries: loading, finding repeated sequences, learning. */
#include "macros.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomic_file.h"
#include "tree.h"
#include "yaml_out.h"

/* One library entry as written: ids as text, so a library made on one task
 * can be rewritten on another. */
typedef struct raw_macro {
    char id[AM_MODULE_ID_MAX];
    char name[AM_MODULE_NAME_MAX];
    char from[128];
    size_t n;
    char mod[AM_MACRO_MAX_LENGTH][AM_MODULE_ID_MAX];
    const am_node *node, *mod_node[AM_MACRO_MAX_LENGTH];
} raw_macro;

/* Read a library file's entries. *doc keeps the nodes alive for messages. */
static am_status read_raw(const char *path, const char *robot, am_doc **doc, raw_macro **out,
                          size_t *n_out, am_error *err)
{
    const am_tree *t = am_tree_reader();
    *out = NULL;
    *n_out = 0;
    am_status st = am_doc_load(path, doc, err);
    if (st != AM_OK)
        return st;
    const am_node *root = am_doc_root(*doc);
    const am_node *fmt = t->get(root, "format"), *rb = t->get(root, "robot"),
                  *mods = t->get(root, "modules");
    if (t->type(root) != AM_NODE_MAP || !fmt || t->type(fmt) != AM_NODE_SCALAR ||
        strcmp(t->text(fmt), AM_MACRO_FORMAT) != 0)
        return t->fail(fmt ? fmt : root, err, "not a module library: expected 'format: %s'",
                       AM_MACRO_FORMAT);
    if (!rb || t->type(rb) != AM_NODE_SCALAR || strcmp(t->text(rb), robot) != 0)
        return t->fail(rb ? rb : root, err, "the library is for robot '%s', this run's is '%s'",
                       rb && t->text(rb) ? t->text(rb) : "?", robot);
    if (!mods || t->type(mods) != AM_NODE_SEQ)
        return t->fail(mods ? mods : root, err, "'modules' must be a sequence of macros");
    size_t n = t->length(mods);
    raw_macro *r = calloc(n ? n : 1, sizeof *r);
    if (!r)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    *out = r;
    static const char *const keys[] = {"id", "name", "learned_from", "modules", NULL};
    for (size_t i = 0; i < n; i++) {
        const am_node *e = t->item(mods, i);
        if (t->type(e) != AM_NODE_MAP)
            return t->fail(e, err, "a macro is a map with id, name and modules");
        if ((st = t->check_keys(e, keys, err)) != AM_OK)
            return st;
        const am_node *id = t->get(e, "id"), *name = t->get(e, "name"),
                      *from = t->get(e, "learned_from"), *seq = t->get(e, "modules");
        if (!id || t->type(id) != AM_NODE_SCALAR || !t->text(id)[0] ||
            strlen(t->text(id)) >= AM_MODULE_ID_MAX)
            return t->fail(id ? id : e, err, "a macro needs an 'id' of 1 to %d characters",
                           AM_MODULE_ID_MAX - 1);
        if (!seq || t->type(seq) != AM_NODE_SEQ || t->length(seq) < 1 ||
            t->length(seq) > AM_MACRO_MAX_LENGTH)
            return t->fail(seq ? seq : e, err, "'modules' must list 1 to %d module ids",
                           AM_MACRO_MAX_LENGTH);
        r[i].node = e;
        snprintf(r[i].id, sizeof r[i].id, "%s", t->text(id));
        snprintf(r[i].name, sizeof r[i].name, "%s",
                 name && t->type(name) == AM_NODE_SCALAR ? t->text(name) : t->text(id));
        snprintf(r[i].from, sizeof r[i].from, "%s",
                 from && t->type(from) == AM_NODE_SCALAR ? t->text(from) : "");
        for (size_t k = 0; k < t->length(seq); k++) {
            const am_node *m = t->item(seq, k);
            if (t->type(m) != AM_NODE_SCALAR || strlen(t->text(m)) >= AM_MODULE_ID_MAX)
                return t->fail(m, err, "a module id must be a short scalar, e.g. \"003\"");
            snprintf(r[i].mod[k], sizeof r[i].mod[k], "%s", t->text(m));
            r[i].mod_node[k] = m;
        }
        r[i].n = t->length(seq);
        for (size_t j = 0; j < i; j++)
            if (strcmp(r[j].id, r[i].id) == 0)
                return t->fail(id, err, "macro id '%s' appears twice in the library", r[i].id);
    }
    *n_out = n;
    return AM_OK;
}

static long inventory_index(const am_session *ses, const char *id)
{
    for (size_t m = 0; m < ses->n_modules; m++)
        if (strcmp(ses->modules[m].id, id) == 0)
            return (long)m;
    return -1;
}

am_status am_macro_lib_load(am_macro_lib *lib, const am_session *ses, const char *const *paths,
                            size_t n_paths, am_error *err)
{
    memset(lib, 0, sizeof *lib);
    const am_tree *t = am_tree_reader();
    for (size_t p = 0; p < n_paths; p++) {
        am_doc *doc = NULL;
        raw_macro *raw = NULL;
        size_t n = 0;
        am_status st = read_raw(paths[p], ses->robot_def->header.name, &doc, &raw, &n, err);
        am_macro *grown = st == AM_OK ? realloc(lib->macro, (lib->n + n + 1) * sizeof *grown) : NULL;
        if (st == AM_OK && !grown)
            st = am_fail(err, AM_ERR_NOMEM, "out of memory");
        if (grown)
            lib->macro = grown;
        for (size_t i = 0; i < n && st == AM_OK; i++) {
            if (inventory_index(ses, raw[i].id) >= 0) {
                st = t->fail(raw[i].node, err, "macro id '%s' is also a module of the inventory",
                             raw[i].id);
                break;
            }
            for (size_t j = 0; j < lib->n; j++)
                if (strcmp(lib->macro[j].id, raw[i].id) == 0)
                    st = t->fail(raw[i].node, err, "macro id '%s' is defined twice", raw[i].id);
            if (st != AM_OK)
                break;
            uint32_t *mods = calloc(raw[i].n, sizeof *mods);
            if (!mods) {
                st = am_fail(err, AM_ERR_NOMEM, "out of memory");
                break;
            }
            int all = 1;
            for (size_t k = 0; k < raw[i].n && all; k++) {
                long m = inventory_index(ses, raw[i].mod[k]);
                all = m >= 0;
                mods[k] = (uint32_t)(m >= 0 ? m : 0);
            }
            if (!all) {
                free(mods);
                lib->skipped++;
                continue;
            }
            am_macro *m = &lib->macro[lib->n++];
            memset(m, 0, sizeof *m);
            snprintf(m->id, sizeof m->id, "%s", raw[i].id);
            snprintf(m->name, sizeof m->name, "%s", raw[i].name);
            m->n = raw[i].n;
            m->module = mods;
        }
        free(raw);
        am_doc_free(doc);
        if (st != AM_OK) {
            am_macro_lib_free(lib);
            return st;
        }
    }
    return AM_OK;
}

void am_macro_lib_free(am_macro_lib *lib)
{
    for (size_t i = 0; i < lib->n; i++)
        free(lib->macro[i].module);
    free(lib->macro);
    memset(lib, 0, sizeof *lib);
}

/* ---- finding repeated sequences ---------------------------------------------------- */

/* Occurrences of plan[at..at+len) in plan, left to right without overlap,
 * skipping positions already taken. */
static size_t occurrences(const uint32_t *plan, size_t n, size_t at, size_t len,
                          const uint8_t *taken)
{
    size_t count = 0;
    for (size_t i = 0; i + len <= n;) {
        int match = 1;
        for (size_t k = 0; k < len && match; k++)
            match = !taken[i + k] && plan[i + k] == plan[at + k];
        if (match) {
            count++;
            i += len;
        } else {
            i++;
        }
    }
    return count;
}

size_t am_macro_find(const uint32_t *plan, size_t n, size_t max, size_t *starts, size_t *lengths)
{
    uint8_t *taken = calloc(n ? n : 1, 1);
    if (!taken)
        return 0;
    size_t found = 0;
    while (found < max) {
        size_t best_cover = 0, best_at = 0, best_len = 0;
        for (size_t len = 2; len <= AM_MACRO_MAX_LENGTH && 2 * len <= n; len++)
            for (size_t at = 0; at + len <= n; at++) {
                int free_run = 1;
                for (size_t k = 0; k < len && free_run; k++)
                    free_run = !taken[at + k];
                if (!free_run)
                    continue;
                size_t c = occurrences(plan, n, at, len, taken);
                /* Strictly more coverage wins; on a tie the shorter (the
                 * cycle, not two cycles glued together) was seen first. */
                if (c >= 2 && c * len > best_cover) {
                    best_cover = c * len;
                    best_at = at;
                    best_len = len;
                }
            }
        if (best_cover == 0)
            break;
        starts[found] = best_at;
        lengths[found] = best_len;
        found++;
        /* Take its occurrences so the next macro is a different sequence. */
        for (size_t i = 0; i + best_len <= n;) {
            int match = 1;
            for (size_t k = 0; k < best_len && match; k++)
                match = !taken[i + k] && plan[i + k] == plan[best_at + k];
            if (match) {
                memset(taken + i, 1, best_len);
                i += best_len;
            } else {
                i++;
            }
        }
    }
    free(taken);
    return found;
}

/* ---- learning ---------------------------------------------------------------------- */

/* The library's text, malloc'ed into *text (*len bytes). */
static am_status lib_text(const char *robot, const raw_macro *r, size_t n, char **text,
                          size_t *len, am_error *err)
{
    am_yaml_out y;
    am_status st = am_yaml_out_start(&y, err);
    if (st != AM_OK)
        return st;
    am_yaml_comment(&y, "amplan macro-module library; the format is documented in "
                        "tasks/README.md.");
    am_yaml_map(&y, 0);
    am_yaml_plain(&y, "format");
    am_yaml_plain(&y, AM_MACRO_FORMAT);
    am_yaml_kstr(&y, "robot", robot);
    am_yaml_plain(&y, "modules");
    /* An empty library is an empty sequence, not a null the reader refuses. */
    am_yaml_seq(&y, n == 0);
    for (size_t i = 0; i < n; i++) {
        am_yaml_map(&y, 0);
        am_yaml_kstr(&y, "id", r[i].id);
        am_yaml_kstr(&y, "name", r[i].name);
        if (r[i].from[0])
            am_yaml_kstr(&y, "learned_from", r[i].from);
        am_yaml_plain(&y, "modules");
        am_yaml_seq(&y, 1);
        for (size_t k = 0; k < r[i].n; k++)
            am_yaml_str(&y, r[i].mod[k]);
        am_yaml_end(&y);
        am_yaml_end(&y);
    }
    am_yaml_end(&y);
    am_yaml_end(&y);
    return am_yaml_out_finish(&y, text, len, err);
}

am_status am_macro_learn(const char *path, const am_session *ses, const uint32_t *plan, size_t n,
                         size_t *added, am_error *err)
{
    *added = 0;
    am_doc *doc = NULL;
    raw_macro *old = NULL;
    size_t n_old = 0;
    am_status st = AM_OK;
    if (access(path, F_OK) == 0 &&
        (st = read_raw(path, ses->robot_def->header.name, &doc, &old, &n_old, err)) != AM_OK) {
        free(old);
        am_doc_free(doc);
        return st;
    }
    size_t starts[8], lengths[8];
    size_t found = am_macro_find(plan, n, 8, starts, lengths);
    raw_macro *all = calloc(n_old + found + 1, sizeof *all);
    if (!all) {
        free(old);
        am_doc_free(doc);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    if (n_old)
        memcpy(all, old, n_old * sizeof *all);
    size_t total = n_old;
    for (size_t i = 0; i < found; i++) {
        raw_macro m;
        memset(&m, 0, sizeof m);
        m.n = lengths[i];
        for (size_t k = 0; k < m.n; k++)
            snprintf(m.mod[k], sizeof m.mod[k], "%s", ses->modules[plan[starts[i] + k]].id);
        int dup = 0;
        for (size_t j = 0; j < total && !dup; j++) {
            dup = all[j].n == m.n;
            for (size_t k = 0; k < m.n && dup; k++)
                dup = strcmp(all[j].mod[k], m.mod[k]) == 0;
        }
        if (dup)
            continue;
        /* The first free id M1, M2, ... */
        for (unsigned k = 1;; k++) {
            snprintf(m.id, sizeof m.id, "M%u", k);
            int taken = inventory_index(ses, m.id) >= 0;
            for (size_t j = 0; j < total && !taken; j++)
                taken = strcmp(all[j].id, m.id) == 0;
            if (!taken)
                break;
        }
        size_t used = (size_t)snprintf(m.name, sizeof m.name, "macro:");
        for (size_t k = 0; k < m.n && used < sizeof m.name; k++)
            used += (size_t)snprintf(m.name + used, sizeof m.name - used, " %s", m.mod[k]);
        snprintf(m.from, sizeof m.from, "%s", ses->task->name);
        all[total++] = m;
        (*added)++;
    }
    free(old);
    am_doc_free(doc);

    char *text = NULL;
    size_t len = 0;
    st = lib_text(ses->robot_def->header.name, all, total, &text, &len, err);
    free(all);
    if (st == AM_OK)
        st = am_write_atomic_bytes(path, "module library", text, len, err);
    free(text);
    return st;
}

/* ---- the consumer ---------------------------------------------------------------- */

static am_status on_event(void *ctx, const am_event *e, am_error *err)
{
    am_macro_learner *l = ctx;
    if (e->kind != AM_EVENT_FINISHED || e->result->meta->replay)
        return AM_OK;
    const am_trace *t = e->result->trace;
    size_t n = t->failed ? t->n - 1 : t->n, added = 0;
    uint32_t *plan = calloc(n ? n : 1, sizeof *plan);
    if (!plan)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < n; i++)
        plan[i] = t->step[i].module;
    am_status st = am_macro_learn(l->path, e->result->ses, plan, n, &added, err);
    free(plan);
    if (st == AM_OK)
        fprintf(l->out, "learned: %zu macro module%s appended to %s\n", added,
                added == 1 ? "" : "s", l->path);
    return st;
}

am_consumer am_macro_learn_consumer(am_macro_learner *l)
{
    return (am_consumer){"learned macros", on_event, l};
}
