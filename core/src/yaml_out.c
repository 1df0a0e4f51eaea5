/* YAML through libyaml's emitter (yaml_out.h). */
#include "yaml_out.h"

#include <glib.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "tree.h"

static void fail(am_yaml_out *y, int code, const char *why)
{
    if (y->failed)
        return;
    y->failed = code;
    snprintf(y->problem, sizeof y->problem, "%s", why ? why : "the YAML emitter failed");
}

static void emit(am_yaml_out *y, yaml_event_t *ev, int made)
{
    if (y->failed) {
        if (made)
            yaml_event_delete(ev);
        return;
    }
    if (!made) {
        fail(y, AM_ERR_NOMEM, "out of memory");
        return;
    }
    yaml_emitter_t *e = y->emitter;
    if (!yaml_emitter_emit(e, ev)) /* the emitter frees the event either way */
        fail(y, e->error == YAML_MEMORY_ERROR ? AM_ERR_NOMEM : AM_ERR_INTERNAL, e->problem);
}

am_status am_yaml_out_start(am_yaml_out *y, am_error *err)
{
    memset(y, 0, sizeof *y);
    yaml_emitter_t *e = calloc(1, sizeof *e);
    if (!e || !(y->f = open_memstream(&y->text, &y->len)) || !yaml_emitter_initialize(e)) {
        if (y->f)
            fclose(y->f);
        free(y->text);
        free(e);
        memset(y, 0, sizeof *y);
        return am_fail(err, AM_ERR_NOMEM, "out of memory");
    }
    y->emitter = e;
    yaml_emitter_set_output_file(e, y->f);
    yaml_emitter_set_width(e, -1);  /* one entry, one line: line-based readers rely on it */
    yaml_emitter_set_unicode(e, 1); /* UTF-8 as it is, not \u escapes */
    yaml_event_t ev;
    emit(y, &ev, yaml_stream_start_event_initialize(&ev, YAML_UTF8_ENCODING));
    emit(y, &ev, yaml_document_start_event_initialize(&ev, NULL, NULL, NULL, 1));
    return AM_OK;
}

static void push(am_yaml_out *y, char kind)
{
    if (y->depth >= AM_YAML_OUT_DEPTH)
        fail(y, AM_ERR_INTERNAL, "YAML nested too deep");
    else
        y->open[y->depth++] = kind;
}

void am_yaml_map(am_yaml_out *y, int flow)
{
    yaml_event_t ev;
    push(y, 'm');
    emit(y, &ev,
         yaml_mapping_start_event_initialize(
             &ev, NULL, NULL, 1, flow ? YAML_FLOW_MAPPING_STYLE : YAML_BLOCK_MAPPING_STYLE));
}

void am_yaml_seq(am_yaml_out *y, int flow)
{
    yaml_event_t ev;
    push(y, 's');
    emit(y, &ev,
         yaml_sequence_start_event_initialize(
             &ev, NULL, NULL, 1, flow ? YAML_FLOW_SEQUENCE_STYLE : YAML_BLOCK_SEQUENCE_STYLE));
}

void am_yaml_end(am_yaml_out *y)
{
    yaml_event_t ev;
    if (y->depth == 0) {
        fail(y, AM_ERR_INTERNAL, "YAML: an end without a start");
        return;
    }
    if (y->open[--y->depth] == 'm')
        emit(y, &ev, yaml_mapping_end_event_initialize(&ev));
    else
        emit(y, &ev, yaml_sequence_end_event_initialize(&ev));
}

static void scalar(am_yaml_out *y, const char *s, yaml_scalar_style_t style)
{
    yaml_event_t ev;
    char *valid = NULL;
    if (!g_utf8_validate(s, -1, NULL))
        s = valid = g_utf8_make_valid(s, -1);
    emit(y, &ev,
         yaml_scalar_event_initialize(&ev, NULL, NULL, (yaml_char_t *)s, (int)strlen(s), 1, 1,
                                      style));
    g_free(valid);
}

void am_yaml_plain(am_yaml_out *y, const char *s) { scalar(y, s, YAML_PLAIN_SCALAR_STYLE); }
void am_yaml_str(am_yaml_out *y, const char *s)
{
    scalar(y, s ? s : "", YAML_DOUBLE_QUOTED_SCALAR_STYLE);
}

/* Enough digits to be exact for what is compared, no more. */
void am_yaml_num(am_yaml_out *y, double v)
{
    char buf[40];
    if (fabs(v) < 1e-12)
        v = 0; /* no "-0", no rounding dust like 6.1e-18 */
    snprintf(buf, sizeof buf, "%.9g", v);
    am_yaml_plain(y, buf);
}

void am_yaml_uint(am_yaml_out *y, unsigned long long v)
{
    char buf[24];
    snprintf(buf, sizeof buf, "%llu", v);
    am_yaml_plain(y, buf);
}

void am_yaml_int(am_yaml_out *y, long long v)
{
    char buf[24];
    snprintf(buf, sizeof buf, "%lld", v);
    am_yaml_plain(y, buf);
}

void am_yaml_bool(am_yaml_out *y, int v) { am_yaml_plain(y, v ? "true" : "false"); }
void am_yaml_null(am_yaml_out *y) { am_yaml_plain(y, "~"); }

void am_yaml_kstr(am_yaml_out *y, const char *key, const char *s)
{
    am_yaml_plain(y, key);
    am_yaml_str(y, s);
}
void am_yaml_knum(am_yaml_out *y, const char *key, double v)
{
    am_yaml_plain(y, key);
    am_yaml_num(y, v);
}
void am_yaml_kuint(am_yaml_out *y, const char *key, unsigned long long v)
{
    am_yaml_plain(y, key);
    am_yaml_uint(y, v);
}
void am_yaml_kbool(am_yaml_out *y, const char *key, int v)
{
    am_yaml_plain(y, key);
    am_yaml_bool(y, v);
}

void am_yaml_comment(am_yaml_out *y, const char *text)
{
    if (y->failed)
        return;
    if (!yaml_emitter_flush(y->emitter)) {
        fail(y, AM_ERR_NOMEM, "cannot flush the YAML emitter");
        return;
    }
    /* Before the document the emitter has written nothing; inside it, the
     * last value ends the line it is on and the emitter starts a new one. */
    if (ftell(y->f) == 0)
        fprintf(y->f, "# %s\n", text);
    else
        fprintf(y->f, "\n# %s", text);
}

static void release(am_yaml_out *y)
{
    if (y->emitter) {
        yaml_emitter_delete(y->emitter);
        free(y->emitter);
    }
    if (y->f)
        fclose(y->f);
    y->emitter = NULL;
    y->f = NULL;
}

am_status am_yaml_out_finish(am_yaml_out *y, char **text, size_t *len, am_error *err)
{
    *text = NULL;
    *len = 0;
    yaml_event_t ev;
    if (y->depth)
        fail(y, AM_ERR_INTERNAL, "YAML: a collection left open");
    emit(y, &ev, yaml_document_end_event_initialize(&ev, 1));
    emit(y, &ev, yaml_stream_end_event_initialize(&ev));
    if (!y->failed && !yaml_emitter_flush(y->emitter))
        fail(y, AM_ERR_NOMEM, "cannot flush the YAML emitter");
    release(y);
    if (y->failed) {
        free(y->text);
        y->text = NULL;
        return am_fail(err, (am_status)y->failed, "writing YAML: %s", y->problem);
    }
    *text = y->text;
    *len = y->len;
    y->text = NULL;
    return AM_OK;
}

void am_yaml_out_abandon(am_yaml_out *y)
{
    release(y);
    free(y->text);
    y->text = NULL;
}

void am_yaml_quote(FILE *f, const char *s)
{
    am_yaml_out y;
    am_error err = {0};
    char *text = NULL;
    size_t len = 0;
    if (am_yaml_out_start(&y, &err) == AM_OK) {
        am_yaml_str(&y, s);
        am_yaml_out_finish(&y, &text, &len, &err);
    }
    while (len && text[len - 1] == '\n')
        len--;
    if (text)
        fwrite(text, 1, len, f);
    else
        fputs("\"\"", f);
    free(text);
}
