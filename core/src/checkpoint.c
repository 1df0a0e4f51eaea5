/* Checkpoint files (checkpoint.h). */
#include "checkpoint.h"

#include <errno.h>
#include <glib.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "atomic_file.h"
#include "io_limits.h"
#include "plan_file.h"
#include "tree.h"
#include "yaml_out.h"

/* SHA-256 of the files' bytes, in order, as hex into out (65 bytes). */
static am_status hash_files(const char *const *paths, size_t n, char out[65], am_error *err)
{
    GChecksum *sum = g_checksum_new(G_CHECKSUM_SHA256);
    am_status st = AM_OK;
    for (size_t i = 0; i < n && st == AM_OK; i++) {
        char *data, why[200];
        size_t len;
        if (am_read_input(paths[i], &data, &len, why, sizeof why) != 0) {
            st = am_fail(err, AM_ERR_IO, "%s: cannot read it to identify the run: %s", paths[i],
                         why);
            break;
        }
        g_checksum_update(sum, (const guchar *)data, (gssize)len);
        free(data);
    }
    snprintf(out, 65, "%s", g_checksum_get_string(sum));
    g_checksum_free(sum);
    return st;
}

am_status am_checkpoint_identity(const am_session *ses, uint64_t seed,
                                 const char *const *libraries, size_t n_libraries, char **out,
                                 am_error *err)
{
    *out = NULL;
    char task_hash[65], lib_hash[65];
    /* The task as parsed: a pipe (-t <(...)) cannot be read twice. */
    snprintf(task_hash, sizeof task_hash, "%s", am_doc_sha256(ses->task->doc));
    am_status st = AM_OK;
    if (n_libraries)
        st = hash_files(libraries, n_libraries, lib_hash, err);
    if (st != AM_OK)
        return st;
    am_yaml_out y;
    if ((st = am_yaml_out_start(&y, err)) != AM_OK)
        return st;
    am_yaml_map(&y, 0);
    am_yaml_plain(&y, "task_sha256");
    am_yaml_plain(&y, task_hash);
    am_yaml_kuint(&y, "seed", seed);
    am_yaml_plain(&y, "robot");
    am_plan_emit_params(&y, ses->robot_plugin);
    am_yaml_plain(&y, "sim");
    if (ses->sim_plugin)
        am_plan_emit_params(&y, ses->sim_plugin);
    else
        am_yaml_null(&y);
    am_yaml_plain(&y, "filters");
    am_yaml_seq(&y, 1);
    for (size_t i = 0; i < ses->n_filters; i++)
        am_plan_emit_params(&y, ses->filter_plugin[i]);
    am_yaml_end(&y);
    am_yaml_plain(&y, "planner");
    am_plan_emit_params(&y, ses->planner_plugin);
    am_yaml_plain(&y, "fitness");
    am_plan_emit_params(&y, ses->fitness_plugin);
    am_yaml_plain(&y, "modules_sha256");
    am_yaml_plain(&y, n_libraries ? lib_hash : "~");
    /* Another build of a plugin may search differently from the same state. */
    GString *v = g_string_new("amplan " AM_VERSION);
    const am_plugin *all[] = {ses->robot_plugin, ses->sim_plugin, ses->planner_plugin,
                              ses->fitness_plugin};
    for (size_t i = 0; i < sizeof all / sizeof *all; i++)
        if (all[i])
            g_string_append_printf(v, ", %s %s", all[i]->header->name, all[i]->header->version);
    for (size_t i = 0; i < ses->n_filters; i++)
        g_string_append_printf(v, ", %s %s", ses->filter_plugin[i]->header->name,
                               ses->filter_plugin[i]->header->version);
    am_yaml_plain(&y, "versions");
    am_yaml_plain(&y, v->str);
    g_string_free(v, TRUE);
    am_yaml_end(&y);
    size_t len;
    return am_yaml_out_finish(&y, out, &len, err);
}

static const char *const counter_keys[] = {"generation", "evaluations", "generations",
                                           "goal_generation", "goal_evaluations"};

static uint64_t *counter_field(am_checkpoint_counters *c, size_t i)
{
    uint64_t *fields[] = {&c->generation, &c->evaluations, &c->generations,
                          &c->goal_generation, &c->goal_evaluations};
    return fields[i];
}

typedef struct checkpoint_body {
    const char *identity;
    const am_checkpoint_counters *counters;
    const void *blob;
    size_t size;
} checkpoint_body;

/* The header lines, from the format to "blob: N", malloc'ed into *out: the
 * format line, the identity, then the counters and the blob's size. */
static am_status header_text(const checkpoint_body *b, char **out, size_t *len, am_error *err)
{
    am_checkpoint_counters copy = *b->counters;
    am_yaml_out y;
    char *counters = NULL;
    size_t n = 0;
    am_status st = am_yaml_out_start(&y, err);
    if (st != AM_OK)
        return st;
    am_yaml_map(&y, 0);
    for (size_t i = 0; i < sizeof counter_keys / sizeof *counter_keys; i++)
        am_yaml_kuint(&y, counter_keys[i], *counter_field(&copy, i));
    am_yaml_kuint(&y, "blob", b->size);
    am_yaml_end(&y);
    if ((st = am_yaml_out_finish(&y, &counters, &n, err)) != AM_OK)
        return st;
    size_t nf = strlen(AM_CHECKPOINT_FORMAT "\n"), ni = strlen(b->identity);
    if (!(*out = malloc(nf + ni + n + 1))) {
        free(counters);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    memcpy(*out, AM_CHECKPOINT_FORMAT "\n", nf);
    memcpy(*out + nf, b->identity, ni);
    memcpy(*out + nf + ni, counters, n + 1);
    free(counters);
    *len = nf + ni + n;
    return AM_OK;
}

/* SHA-256 (hex) of the header bytes and the blob, into out. */
static void checksum(const void *head, size_t head_len, const void *blob, size_t size,
                     char out[65])
{
    GChecksum *sum = g_checksum_new(G_CHECKSUM_SHA256);
    g_checksum_update(sum, head, (gssize)head_len);
    if (size)
        g_checksum_update(sum, blob, (gssize)size);
    snprintf(out, 65, "%s", g_checksum_get_string(sum));
    g_checksum_free(sum);
}

am_status am_checkpoint_text(const char *identity, const am_checkpoint_counters *c,
                             const void *blob, size_t size, char **out, size_t *len,
                             am_error *err)
{
    checkpoint_body b = {identity, c, blob, size};
    char *head = NULL, sum[65];
    size_t head_len = 0;
    *out = NULL;
    *len = 0;
    am_status st = header_text(&b, &head, &head_len, err);
    if (st != AM_OK)
        return st;
    checksum(head, head_len, blob, size, sum);
    size_t n = head_len + 8 + 64 + 1 + size;
    char *text = malloc(n);
    if (!text) {
        free(head);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    memcpy(text, head, head_len);
    memcpy(text + head_len, "sha256: ", 8);
    memcpy(text + head_len + 8, sum, 64);
    text[head_len + 72] = '\n';
    if (size)
        memcpy(text + head_len + 73, blob, size);
    free(head);
    *out = text;
    *len = n;
    return AM_OK;
}

am_status am_checkpoint_write(const char *path, const char *identity,
                              const am_checkpoint_counters *c, const void *blob, size_t size,
                              am_error *err)
{
    char *text;
    size_t len;
    am_status st = am_checkpoint_text(identity, c, blob, size, &text, &len, err);
    if (st != AM_OK)
        return st;
    st = am_write_atomic_bytes(path, "checkpoint", text, len, err);
    free(text);
    return st;
}

/* ---- reading ------------------------------------------------------------- */

typedef struct reader {
    const char *name, *p, *end;
    int line;
    am_error *err;
} reader;

static am_status at_line(const reader *r, am_error *err, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static am_status at_line(const reader *r, am_error *err, const char *fmt, ...)
{
    memset(err, 0, sizeof *err);
    err->code = AM_ERR_INPUT;
    snprintf(err->file, sizeof err->file, "%s", r->name);
    err->line = r->line;
    err->col = 1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    return AM_ERR_INPUT;
}

/* The next line (without its newline) as [*s, *s + *n); 0 at the end. */
static int next_line(reader *r, const char **s, size_t *n)
{
    if (r->p >= r->end)
        return 0;
    const char *nl = memchr(r->p, '\n', (size_t)(r->end - r->p));
    if (!nl)
        return 0; /* a header line always ends in a newline */
    *s = r->p;
    *n = (size_t)(nl - r->p);
    r->p = nl + 1;
    r->line++;
    return 1;
}

/* "key: digits" into *v. */
static int read_number(const char *s, size_t n, const char *key, uint64_t *v)
{
    size_t k = strlen(key);
    if (n < k + 3 || memcmp(s, key, k) != 0 || s[k] != ':' || s[k + 1] != ' ')
        return 0;
    uint64_t x = 0;
    for (size_t i = k + 2; i < n; i++) {
        if (s[i] < '0' || s[i] > '9' || x > (UINT64_MAX - 9) / 10)
            return 0;
        x = x * 10 + (uint64_t)(s[i] - '0');
    }
    *v = x;
    return 1;
}

am_status am_checkpoint_parse(const char *name, const char *text, size_t len,
                              const char *identity, am_checkpoint *out, am_error *err)
{
    memset(out, 0, sizeof *out);
    reader r = {name, text, text + len, 0, err};
    const char *s = "";
    size_t n = 0;
    if (!next_line(&r, &s, &n) || n != strlen(AM_CHECKPOINT_FORMAT) ||
        memcmp(s, AM_CHECKPOINT_FORMAT, n) != 0) {
        r.line = 1;
        if (n == strlen(AM_CHECKPOINT_FORMAT_1) && memcmp(s, AM_CHECKPOINT_FORMAT_1, n) == 0)
            return at_line(&r, err,
                           "the checkpoint is in the older format %s, without a checksum; "
                           "start the run again",
                           AM_CHECKPOINT_FORMAT_1);
        return at_line(&r, err, "not an amplan checkpoint (expected '%s' on its first line)",
                       AM_CHECKPOINT_FORMAT);
    }
    /* The identity, line for line. */
    for (const char *want = identity; *want;) {
        const char *nl = strchr(want, '\n');
        size_t wn = nl ? (size_t)(nl - want) : strlen(want);
        if (!next_line(&r, &s, &n))
            return at_line(&r, err, "the checkpoint is truncated (it ends before '%.*s')",
                           (int)wn, want);
        if (n != wn || memcmp(s, want, n) != 0)
            return at_line(&r, err,
                           "the checkpoint was made with '%.*s', this run has '%.*s'; resume "
                           "with the same task file, plugins, parameters, seed and --modules",
                           (int)(n < 300 ? n : 300), s, (int)(wn < 300 ? wn : 300), want);
        want += wn + (nl ? 1 : 0);
    }
    for (size_t i = 0; i < sizeof counter_keys / sizeof *counter_keys; i++)
        if (!next_line(&r, &s, &n) ||
            !read_number(s, n, counter_keys[i], counter_field(&out->counters, i)))
            return at_line(&r, err, "expected '%s: N' (a whole number)", counter_keys[i]);
    const am_checkpoint_counters *k = &out->counters;
    /* What a run can have written: the goal is found in a generation the
     * run has had (the first at the least), after evaluations it has made. */
    if (k->goal_generation > (k->generations > 0 ? k->generations : 1) ||
        k->goal_evaluations > k->evaluations)
        return at_line(&r, err,
                       "the checkpoint's counters do not fit together (goal_generation %llu of "
                       "%llu generations, goal_evaluations %llu of %llu evaluations)",
                       (unsigned long long)k->goal_generation,
                       (unsigned long long)k->generations,
                       (unsigned long long)k->goal_evaluations,
                       (unsigned long long)k->evaluations);
    uint64_t size;
    if (!next_line(&r, &s, &n) || !read_number(s, n, "blob", &size))
        return at_line(&r, err, "expected 'blob: N' (its size in bytes)");
    size_t head_len = (size_t)(r.p - text);
    if (!next_line(&r, &s, &n) || n != 8 + 64 || memcmp(s, "sha256: ", 8) != 0)
        return at_line(&r, err, "expected 'sha256: ' and 64 hex digits (the checksum)");
    char want_sum[65];
    memcpy(want_sum, s + 8, 64);
    want_sum[64] = '\0';
    size_t left = (size_t)(r.end - r.p);
    if (size != left)
        return at_line(&r, err, "the checkpoint is %s: the blob should have %llu bytes, %zu follow",
                       size > left ? "truncated" : "malformed", (unsigned long long)size, left);
    char sum[65];
    checksum(text, head_len, r.p, left, sum);
    if (strcmp(sum, want_sum) != 0)
        return at_line(&r, err,
                       "the checkpoint is damaged: its content does not match its SHA-256 "
                       "checksum");
    out->blob = malloc(left ? left : 1);
    if (!out->blob)
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    memcpy(out->blob, r.p, left);
    out->size = left;
    return AM_OK;
}

am_status am_checkpoint_read(const char *path, const char *identity, am_checkpoint *out,
                             am_error *err)
{
    memset(out, 0, sizeof *out);
    char *data, why[200];
    size_t len;
    if (am_read_input(path, &data, &len, why, sizeof why) != 0)
        return am_fail(err, AM_ERR_IO, "%s: cannot read the checkpoint: %s", path, why);
    am_status st = am_checkpoint_parse(path, data, len, identity, out, err);
    free(data);
    return st;
}

void am_checkpoint_free(am_checkpoint *c)
{
    free(c->blob);
    memset(c, 0, sizeof *c);
}

/* ---- the consumer ----------------------------------------------------------- */

static am_status on_checkpoint(void *ctx, const am_event *e, am_error *err)
{
    (void)err;
    am_checkpoint_writer *w = ctx;
    if (e->kind != AM_EVENT_CHECKPOINT)
        return AM_OK;
    am_error werr = {0};
    if (am_checkpoint_write(w->path, w->identity, e->counters, e->blob, e->size, &werr) !=
            AM_OK &&
        !w->warned) {
        fprintf(stderr, "%samplan: warning: %s; the run goes on\n", w->progress_line ? "\n" : "",
                werr.msg);
        w->warned = 1;
    }
    return AM_OK;
}

am_consumer am_checkpoint_consumer(am_checkpoint_writer *w)
{
    return (am_consumer){"checkpoint", on_checkpoint, w};
}
