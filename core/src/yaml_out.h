/* Writing YAML through libyaml's emitter, into memory: the plan file, the
 * macro-module libraries and the checkpoint header are made with it, so
 * quoting and escaping (control characters, 0x7F, invalid UTF-8) are
 * libyaml's, and what it writes its parser reads back.
 *
 * Calls after the first failure do nothing; am_yaml_out_finish says what
 * went wrong. Strings that are not valid UTF-8 are written with U+FFFD in
 * place of the bad bytes (libyaml refuses them).
 */
#ifndef AMPLAN_CORE_YAML_OUT_H
#define AMPLAN_CORE_YAML_OUT_H

#include <amplan/plugin.h>
#include <stdint.h>
#include <stdio.h>

#define AM_YAML_OUT_DEPTH 16

typedef struct am_yaml_out {
    void *emitter;  /* yaml_emitter_t, owned */
    FILE *f;        /* an open_memstream */
    char *text;     /* its buffer, owned until am_yaml_out_finish */
    size_t len;
    int failed;     /* 0, or AM_ERR_NOMEM / AM_ERR_INTERNAL */
    char problem[128];
    int depth;
    char open[AM_YAML_OUT_DEPTH]; /* 'm' or 's' for each open collection */
} am_yaml_out;

/* Start a document (a stream of one, implicit start and end, no line
 * width limit). Returns AM_OK or AM_ERR_NOMEM; on failure nothing is held. */
am_status am_yaml_out_start(am_yaml_out *y, am_error *err);

/* The collections: flow is 1 for {a: 1} / [1, 2], 0 for block style. */
void am_yaml_map(am_yaml_out *y, int flow);
void am_yaml_seq(am_yaml_out *y, int flow);
void am_yaml_end(am_yaml_out *y); /* closes the innermost */

/* Scalars: a key or other plain word, a string (double-quoted), a number
 * ("%.9g", 0 for |v| < 1e-12), integers, a boolean, null (~). */
void am_yaml_plain(am_yaml_out *y, const char *s);
void am_yaml_str(am_yaml_out *y, const char *s);
void am_yaml_num(am_yaml_out *y, double v);
void am_yaml_uint(am_yaml_out *y, unsigned long long v);
void am_yaml_int(am_yaml_out *y, long long v);
void am_yaml_bool(am_yaml_out *y, int v);
void am_yaml_null(am_yaml_out *y);
/* key: value pairs, for brevity. */
void am_yaml_kstr(am_yaml_out *y, const char *key, const char *s);
void am_yaml_knum(am_yaml_out *y, const char *key, double v);
void am_yaml_kuint(am_yaml_out *y, const char *key, unsigned long long v);
void am_yaml_kbool(am_yaml_out *y, const char *key, int v);

/* A comment line "# text" before what comes next (the emitter writes no
 * comments: this one goes between two block-mapping entries, or before
 * the document). */
void am_yaml_comment(am_yaml_out *y, const char *text);

/* End the document and hand its text (malloc'ed, NUL-terminated, *len
 * bytes without the NUL) to the caller, or free everything and fail with
 * what the emitter said (AM_ERR_NOMEM, or AM_ERR_INTERNAL for misuse). */
am_status am_yaml_out_finish(am_yaml_out *y, char **text, size_t *len, am_error *err);
/* Drop a document begun, after a failure elsewhere. */
void am_yaml_out_abandon(am_yaml_out *y);

/* Write s as one YAML double-quoted scalar into f (what the emitter
 * writes for it, without a line break). */
void am_yaml_quote(FILE *f, const char *s);

#endif /* AMPLAN_CORE_YAML_OUT_H */
