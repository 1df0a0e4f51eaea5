/* The YAML tree (core/src/tree.c), the am_tree reader and the unit tables. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io_limits.h"
#include "tree.h"

#define FIXTURES AM_SRC_DIR "/tests/fixtures/tasks/"

static const am_tree *T(void) { return am_tree_reader(); }

static am_doc *parse_ok(const char *text)
{
    am_doc *doc = NULL;
    am_error err;
    memset(&err, 0, sizeof(err));
    am_status st = am_doc_parse("mem.yaml", text, strlen(text), &doc, &err);
    if (st != AM_OK) {
        char buf[2048];
        fail_msg("unexpected parse error: %s", am_error_format(&err, buf, sizeof(buf)));
    }
    assert_non_null(doc);
    return doc;
}

/* Parse text, expect failure with code and the exact formatted message. */
static void parse_fails(const char *text, size_t len, am_status code, const char *msg)
{
    am_doc *doc = (am_doc *)1;
    am_error err;
    char buf[2048];
    memset(&err, 0, sizeof(err));
    assert_int_equal(am_doc_parse("mem.yaml", text, len, &doc, &err), code);
    assert_null(doc);
    assert_int_equal(err.code, code);
    assert_string_equal(am_error_format(&err, buf, sizeof(buf)), msg);
}

static const char *formatted(const am_error *err)
{
    static char buf[2048]; /* test-only scratch; tests run one at a time */
    return am_error_format(err, buf, sizeof(buf));
}

/* ---- structure -------------------------------------------------------------- */

static void test_block_structure_and_positions(void **state)
{
    (void)state;
    am_doc *doc = parse_ok("task: ladder\n"
                           "pegs:\n"
                           "  - id: 1\n"
                           "    at: [-5, 0]\n"
                           "  - {id: 2, at: [5, 0]}\n");
    const am_node *root = am_doc_root(doc);
    assert_int_equal(T()->type(root), AM_NODE_MAP);
    assert_int_equal(T()->length(root), 2);
    assert_int_equal(T()->line(root), 1);
    assert_int_equal(T()->col(root), 1);
    assert_string_equal(T()->file(root), "mem.yaml");

    const am_node *k0 = T()->key(root, 0);
    assert_int_equal(T()->type(k0), AM_NODE_SCALAR);
    assert_string_equal(T()->text(k0), "task");
    assert_string_equal(T()->text(T()->item(root, 0)), "ladder");
    assert_int_equal(T()->col(T()->item(root, 0)), 7);

    const am_node *pegs = T()->get(root, "pegs");
    assert_ptr_equal(pegs, T()->item(root, 1));
    assert_int_equal(T()->type(pegs), AM_NODE_SEQ);
    assert_int_equal(T()->length(pegs), 2);
    assert_int_equal(T()->line(pegs), 3);
    assert_int_equal(T()->col(pegs), 3);

    const am_node *p0 = T()->item(pegs, 0);
    assert_int_equal(T()->type(p0), AM_NODE_MAP);
    assert_int_equal(T()->line(p0), 3);
    assert_int_equal(T()->col(p0), 5);
    const am_node *at = T()->get(p0, "at");
    assert_int_equal(T()->type(at), AM_NODE_SEQ);
    assert_int_equal(T()->line(at), 4);
    assert_int_equal(T()->col(at), 9);
    assert_string_equal(T()->text(T()->item(at, 0)), "-5");
    assert_int_equal(T()->col(T()->item(at, 0)), 10);

    const am_node *p1 = T()->item(pegs, 1);
    assert_int_equal(T()->type(p1), AM_NODE_MAP);
    assert_int_equal(T()->line(p1), 5);
    assert_int_equal(T()->col(p1), 5);
    assert_string_equal(T()->text(T()->get(p1, "id")), "2");

    /* Absent answers. */
    assert_null(T()->get(root, "nope"));
    assert_null(T()->item(pegs, 2));
    assert_null(T()->key(pegs, 0)); /* a SEQ has no keys */
    assert_null(T()->key(root, 2));
    assert_null(T()->text(root));
    assert_null(T()->get(pegs, "id"));
    assert_int_equal(T()->length(T()->item(root, 0)), 0);
    am_doc_free(doc);
}

static void test_null_node_answers(void **state)
{
    (void)state;
    assert_int_equal(T()->type(NULL), AM_NODE_NULL);
    assert_int_equal(T()->length(NULL), 0);
    assert_null(T()->item(NULL, 0));
    assert_null(T()->key(NULL, 0));
    assert_null(T()->get(NULL, "a"));
    assert_null(T()->text(NULL));
    assert_null(T()->file(NULL));
    assert_int_equal(T()->line(NULL), 0);
    assert_int_equal(T()->col(NULL), 0);
    T()->release(NULL);
    am_doc_free(NULL);
    assert_null(am_doc_root(NULL));
}

static void test_flow_style(void **state)
{
    (void)state;
    am_doc *doc = parse_ok("{a: [1, 2, {b: c}], d: [], e: {}, 'q k': \"v\"}");
    const am_node *root = am_doc_root(doc);
    assert_int_equal(T()->type(root), AM_NODE_MAP);
    assert_int_equal(T()->length(root), 4);
    const am_node *a = T()->get(root, "a");
    assert_int_equal(T()->length(a), 3);
    assert_string_equal(T()->text(T()->item(a, 1)), "2");
    assert_string_equal(T()->text(T()->get(T()->item(a, 2), "b")), "c");
    assert_int_equal(T()->type(T()->get(root, "d")), AM_NODE_SEQ);
    assert_int_equal(T()->length(T()->get(root, "d")), 0);
    assert_int_equal(T()->type(T()->get(root, "e")), AM_NODE_MAP);
    assert_string_equal(T()->text(T()->get(root, "q k")), "v");
    am_doc_free(doc);
}

static void test_null_scalars(void **state)
{
    (void)state;
    am_doc *doc = parse_ok("a: ~\n"
                           "b: null\n"
                           "c:\n"
                           "d: \"~\"\n"
                           "e: ''\n"
                           "f: !!str ~\n"
                           "g: Null\n"
                           "h: nulls\n"
                           "~: key\n"
                           "legs: {1: 1, 3: ~}\n");
    const am_node *root = am_doc_root(doc);
    assert_int_equal(T()->type(T()->get(root, "a")), AM_NODE_NULL);
    assert_null(T()->text(T()->get(root, "a")));
    assert_int_equal(T()->type(T()->get(root, "b")), AM_NODE_NULL);
    assert_int_equal(T()->type(T()->get(root, "c")), AM_NODE_NULL);
    assert_non_null(T()->get(root, "c")); /* present, but empty */
    assert_int_equal(T()->line(T()->get(root, "c")), 3);
    assert_int_equal(T()->type(T()->get(root, "d")), AM_NODE_SCALAR);
    assert_string_equal(T()->text(T()->get(root, "d")), "~");
    assert_int_equal(T()->type(T()->get(root, "e")), AM_NODE_SCALAR);
    assert_string_equal(T()->text(T()->get(root, "e")), "");
    assert_int_equal(T()->type(T()->get(root, "f")), AM_NODE_SCALAR);
    assert_int_equal(T()->type(T()->get(root, "g")), AM_NODE_NULL);
    assert_int_equal(T()->type(T()->get(root, "h")), AM_NODE_SCALAR);
    /* A key is always a scalar, even `~`. */
    assert_string_equal(T()->text(T()->get(root, "~")), "key");
    const am_node *legs = T()->get(root, "legs");
    assert_string_equal(T()->text(T()->key(legs, 1)), "3");
    assert_int_equal(T()->type(T()->get(legs, "3")), AM_NODE_NULL);
    am_doc_free(doc);
}

/* [[[...7...]]] DEPTH deep. */
static char *nested(int depth)
{
    char *text = malloc(2 * (size_t)depth + 2);
    assert_non_null(text);
    for (int i = 0; i < depth; i++) {
        text[i] = '[';
        text[depth + 1 + i] = ']';
    }
    text[depth] = '7';
    text[2 * depth + 1] = '\0';
    return text;
}

/* Nesting up to the limit reads; one more is refused where it starts (libyaml
 * alone takes quadratic time: 160,000 levels took 76 s). */
static void test_deep_nesting(void **state)
{
    (void)state;
    char *text = nested(AM_YAML_MAX_DEPTH);
    am_doc *doc = parse_ok(text);
    const am_node *n = am_doc_root(doc);
    for (int i = 0; i < AM_YAML_MAX_DEPTH; i++)
        n = T()->item(n, 0);
    assert_string_equal(T()->text(n), "7");
    am_doc_free(doc);
    free(text);

    text = nested(160000);
    char want[128];
    snprintf(want, sizeof want,
             "mem.yaml:1:%d: nested deeper than %d sequences and mappings, the most amplan reads",
             AM_YAML_MAX_DEPTH + 1, AM_YAML_MAX_DEPTH);
    parse_fails(text, strlen(text), AM_ERR_INPUT, want);
    free(text);
    const char *block = "a:\n  - b:\n      - c: 1\n";
    doc = parse_ok(block); /* block style counts the same way, and this is shallow */
    am_doc_free(doc);
}

/* ---- parse errors -------------------------------------------------------------- */

static void test_syntax_error(void **state)
{
    (void)state;
    const char *t = "a: [1, 2\nb: 3\n";
    parse_fails(t, strlen(t), AM_ERR_INPUT, "mem.yaml:2:2: did not find expected ',' or ']'");
    t = "a: 1\n b: 2\n";
    parse_fails(t, strlen(t), AM_ERR_INPUT,
                "mem.yaml:2:3: mapping values are not allowed in this context");
}

static void test_invalid_utf8(void **state)
{
    (void)state;
    const char t[] = "a: \xff\n";
    parse_fails(t, sizeof(t) - 1, AM_ERR_INPUT, "mem.yaml: invalid leading UTF-8 octet (at byte 3)");
}

static void test_duplicate_key(void **state)
{
    (void)state;
    const char *t = "a: 1\nb:\n  x: 1\n  y: 2\n  x: 3\n";
    parse_fails(t, strlen(t), AM_ERR_INPUT, "mem.yaml:5:3: duplicate key 'x' (first at line 3)");
    t = "{a: 1, a: 2}";
    parse_fails(t, strlen(t), AM_ERR_INPUT, "mem.yaml:1:8: duplicate key 'a' (first at line 1)");
    /* The same key in different maps is fine. */
    am_doc_free(parse_ok("a: {x: 1}\nb: {x: 2}\n"));
}

static void test_aliases_refused(void **state)
{
    (void)state;
    const char *t = "a: &base {x: 1}\nb: *base\n";
    parse_fails(t, strlen(t), AM_ERR_INPUT, "mem.yaml:1:4: aliases are not supported (anchor '&base')");
    t = "a: 1\nb: *nowhere\n";
    parse_fails(t, strlen(t), AM_ERR_INPUT,
                "mem.yaml:2:4: aliases are not supported (alias '*nowhere')");
    t = "- &s text\n";
    parse_fails(t, strlen(t), AM_ERR_INPUT, "mem.yaml:1:3: aliases are not supported (anchor '&s')");
}

static void test_empty_and_multiple_documents(void **state)
{
    (void)state;
    parse_fails("", 0, AM_ERR_INPUT, "mem.yaml: empty file");
    const char *t = "# only a comment\n\n";
    parse_fails(t, strlen(t), AM_ERR_INPUT, "mem.yaml: empty file");
    t = "---\n";
    parse_fails(t, strlen(t), AM_ERR_INPUT, "mem.yaml: empty file");
    t = "a: 1\n---\nb: 2\n";
    parse_fails(t, strlen(t), AM_ERR_INPUT, "mem.yaml:2:1: only one YAML document is supported");
    /* A single `~` is a document, just a null one. */
    am_doc *doc = parse_ok("~\n");
    assert_int_equal(T()->type(am_doc_root(doc)), AM_NODE_NULL);
    am_doc_free(doc);
}

static void test_complex_key_refused(void **state)
{
    (void)state;
    const char *t = "? [a, b]\n: 1\n";
    parse_fails(t, strlen(t), AM_ERR_INPUT, "mem.yaml:1:3: mapping keys must be scalars");
}

static void test_load_missing_file_and_directory(void **state)
{
    (void)state;
    am_doc *doc = (am_doc *)1;
    am_error err;
    assert_int_equal(am_doc_load(FIXTURES "no_such_file.yaml", &doc, &err), AM_ERR_IO);
    assert_null(doc);
    assert_int_equal(err.code, AM_ERR_IO);
    assert_string_equal(formatted(&err),
                        FIXTURES "no_such_file.yaml: cannot open: No such file or directory");
    assert_int_equal(am_doc_load(AM_SRC_DIR "/tests/fixtures/tasks", &doc, &err), AM_ERR_IO);
    assert_string_equal(formatted(&err),
                        AM_SRC_DIR "/tests/fixtures/tasks: cannot read: Is a directory");
}

/* Bounded reads: a device, a file over the limit, a FIFO nobody writes. */
static void test_load_bounded(void **state)
{
    (void)state;
    am_doc *doc = NULL;
    am_error err;
    assert_int_equal(am_doc_load("/dev/zero", &doc, &err), AM_ERR_IO);
    assert_string_equal(formatted(&err),
                        "/dev/zero: cannot read: it is a character device; amplan reads only "
                        "files and pipes");

    char big[256];
    snprintf(big, sizeof big, "%s/amplan_tree_%ld_big.yaml", P_tmpdir, (long)getpid());
    FILE *f = fopen(big, "w");
    assert_non_null(f);
    assert_int_equal(ftruncate(fileno(f), (off_t)AM_INPUT_MAX_BYTES + 1), 0); /* sparse */
    fclose(f);
    assert_int_equal(am_doc_load(big, &doc, &err), AM_ERR_IO);
    char want[512];
    snprintf(want, sizeof want,
             "%s: cannot read: it is larger than 16 MiB, the most amplan reads from one input",
             big);
    assert_string_equal(formatted(&err), want);
    unlink(big);

    /* A pipe without a size: cut off at the limit as it is read. */
    int p[2];
    assert_int_equal(pipe(p), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(p[0]);
        static char zeros[65536];
        for (;;)
            if (write(p[1], zeros, sizeof zeros) < 0)
                _exit(0);
    }
    close(p[1]);
    char path[64];
    snprintf(path, sizeof path, "/proc/self/fd/%d", p[0]);
    assert_int_equal(am_doc_load(path, &doc, &err), AM_ERR_IO);
    assert_non_null(strstr(formatted(&err), ": cannot read: it is larger than 16 MiB"));
    close(p[0]);
    waitpid(pid, NULL, 0);

    char fifo[256];
    snprintf(fifo, sizeof fifo, "%s/amplan_tree_%ld_fifo", P_tmpdir, (long)getpid());
    unlink(fifo);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    assert_int_equal(am_doc_load(fifo, &doc, &err), AM_ERR_INPUT); /* no hang */
    snprintf(want, sizeof want, "%s: empty file", fifo);
    assert_string_equal(formatted(&err), want);
    unlink(fifo);
}

/* ---- numbers --------------------------------------------------------------------- */

static void test_number_and_units(void **state)
{
    (void)state;
    am_doc *doc = parse_ok("x: -5\ny: \"2.5\"\nz: 1e-3\nw: +.5\n");
    const am_node *root = am_doc_root(doc);
    am_error err;
    double v = 0.0;
    /* Task-file defaults: m and deg. */
    assert_int_equal(T()->number(T()->get(root, "x"), AM_Q_LENGTH, &v, &err), AM_OK);
    assert_true(v == -5.0);
    assert_int_equal(T()->number(T()->get(root, "x"), AM_Q_ANGLE, &v, &err), AM_OK);
    assert_true(fabs(v - (-5.0 * M_PI / 180.0)) < 1e-15);
    assert_int_equal(T()->number(T()->get(root, "y"), AM_Q_NONE, &v, &err), AM_OK);
    assert_true(v == 2.5);
    assert_int_equal(T()->number(T()->get(root, "z"), AM_Q_TORQUE, &v, &err), AM_OK);
    assert_true(v == 1e-3);
    assert_int_equal(T()->number(T()->get(root, "w"), AM_Q_NONE, &v, &err), AM_OK);
    assert_true(v == 0.5);

    am_units u;
    am_units_default(&u);
    assert_int_equal(am_units_set(&u, AM_Q_LENGTH, "in"), AM_OK);
    assert_int_equal(am_units_set(&u, AM_Q_TORQUE, "oz-in"), AM_OK);
    am_doc_set_units(doc, &u);
    assert_int_equal(T()->number(T()->get(root, "x"), AM_Q_LENGTH, &v, &err), AM_OK);
    assert_true(fabs(v - (-0.127)) < 1e-15);
    assert_int_equal(T()->number(T()->get(root, "x"), AM_Q_TORQUE, &v, &err), AM_OK);
    assert_true(fabs(v / (-5.0 * 0.0070615518) - 1.0) < 1e-8);
    am_doc_free(doc);
}

static void expect_number_error(const char *text, const char *msg)
{
    am_doc *doc = parse_ok(text);
    am_error err;
    double v = 42.0;
    assert_int_equal(T()->number(T()->get(am_doc_root(doc), "v"), AM_Q_LENGTH, &v, &err),
                     AM_ERR_INPUT);
    assert_int_equal(err.code, AM_ERR_INPUT);
    assert_true(v == 42.0); /* untouched */
    assert_string_equal(formatted(&err), msg);
    am_doc_free(doc);
}

static void test_number_errors(void **state)
{
    (void)state;
    expect_number_error("v: abc\n", "mem.yaml:1:4: expected a number, got 'abc'");
    expect_number_error("v: 12abc\n", "mem.yaml:1:4: expected a number, got '12abc'");
    expect_number_error("v: 1e999\n", "mem.yaml:1:4: expected a number, got '1e999'");
    expect_number_error("v: nan\n", "mem.yaml:1:4: expected a number, got 'nan'");
    expect_number_error("v: -inf\n", "mem.yaml:1:4: expected a number, got '-inf'");
    expect_number_error("v: ' 5'\n", "mem.yaml:1:4: expected a number, got ' 5'");
    expect_number_error("v: \"\"\n", "mem.yaml:1:4: expected a number, got ''");
    expect_number_error("v: ~\n", "mem.yaml:1:4: expected a number, got an empty value");
    expect_number_error("v: [1]\n", "mem.yaml:1:4: expected a number, got a sequence");
    expect_number_error("v: {a: 1}\n", "mem.yaml:1:4: expected a number, got a mapping");
    expect_number_error("w: 1\n", "expected a number, got nothing");
    /* "Finite decimal": strtod's hexadecimal is not one. */
    expect_number_error("v: -0x1.4p3\n", "mem.yaml:1:4: expected a number, got '-0x1.4p3'");
    expect_number_error("v: 0x20\n", "mem.yaml:1:4: expected a number, got '0x20'");
    expect_number_error("v: 1e\n", "mem.yaml:1:4: expected a number, got '1e'");
    assert_true(am_is_decimal("+.5") && am_is_decimal("-12.") && am_is_decimal("2E-3"));
    assert_false(am_is_decimal(".") || am_is_decimal("") || am_is_decimal("infinity"));
}

static void expect_integer(const char *text, long min, long max, am_status st, long want,
                           const char *msg)
{
    am_doc *doc = parse_ok(text);
    am_error err;
    long v = -7;
    assert_int_equal(T()->integer(T()->get(am_doc_root(doc), "v"), min, max, &v, &err), st);
    if (st == AM_OK) {
        assert_int_equal(v, want);
    } else {
        assert_int_equal(v, -7);
        assert_string_equal(formatted(&err), msg);
    }
    am_doc_free(doc);
}

static void test_integer(void **state)
{
    (void)state;
    expect_integer("v: 42\n", 1, 90, AM_OK, 42, NULL);
    expect_integer("v: 1\n", 1, 90, AM_OK, 1, NULL);
    expect_integer("v: 90\n", 1, 90, AM_OK, 90, NULL);
    expect_integer("v: -3\n", LONG_MIN, LONG_MAX, AM_OK, -3, NULL);
    expect_integer("v: 91\n", 1, 90, AM_ERR_INPUT, 0,
                   "mem.yaml:1:4: '91' must be an integer between 1 and 90");
    expect_integer("v: 0\n", 1, 90, AM_ERR_INPUT, 0,
                   "mem.yaml:1:4: '0' must be an integer between 1 and 90");
    expect_integer("v: x\n", 1, 90, AM_ERR_INPUT, 0,
                   "mem.yaml:1:4: 'x' must be an integer between 1 and 90");
    expect_integer("v: 1.5\n", 1, 90, AM_ERR_INPUT, 0,
                   "mem.yaml:1:4: '1.5' must be an integer between 1 and 90");
    expect_integer("v: -1\n", 0, LONG_MAX, AM_ERR_INPUT, 0,
                   "mem.yaml:1:4: '-1' must be an integer >= 0");
    expect_integer("v: 5\n", LONG_MIN, 4, AM_ERR_INPUT, 0,
                   "mem.yaml:1:4: '5' must be an integer <= 4");
    expect_integer("v: 99999999999999999999\n", LONG_MIN, LONG_MAX, AM_ERR_INPUT, 0,
                   "mem.yaml:1:4: '99999999999999999999' must be an integer");
    expect_integer("v: [3]\n", 1, 90, AM_ERR_INPUT, 0,
                   "mem.yaml:1:4: expected an integer between 1 and 90, got a sequence");
    expect_integer("w: 3\n", 1, 90, AM_ERR_INPUT, 0,
                   "expected an integer between 1 and 90, got nothing");
}

/* ---- fail, check_keys, closest, error format -------------------------------------- */

static void test_fail_at_node(void **state)
{
    (void)state;
    am_doc *doc = parse_ok("a:\n  b: 7\n");
    am_error err;
    const am_node *b = T()->get(T()->get(am_doc_root(doc), "a"), "b");
    assert_int_equal((T()->fail)(b, &err, "peg %d is %s", 7, "odd"), AM_ERR_INPUT);
    assert_int_equal(err.code, AM_ERR_INPUT);
    assert_int_equal(err.line, 2);
    assert_int_equal(err.col, 6);
    assert_string_equal(err.file, "mem.yaml");
    assert_string_equal(formatted(&err), "mem.yaml:2:6: peg 7 is odd");
    assert_int_equal((T()->fail)(NULL, &err, "no node"), AM_ERR_INPUT);
    assert_string_equal(formatted(&err), "no node");
    am_doc_free(doc);
}

static void test_check_keys(void **state)
{
    (void)state;
    static const char *const allowed[] = {"planner", "fitness", "task", NULL};
    am_doc *doc = parse_ok("good: {planner: 1, task: 2}\n"
                           "typo: {task: 1, plannr: 2}\n"
                           "far: {zzz: 1}\n"
                           "seq: [planner]\n");
    const am_node *root = am_doc_root(doc);
    am_error err;
    assert_int_equal(T()->check_keys(T()->get(root, "good"), allowed, &err), AM_OK);
    assert_int_equal(T()->check_keys(T()->get(root, "typo"), allowed, &err), AM_ERR_INPUT);
    assert_string_equal(formatted(&err),
                        "mem.yaml:2:17: unknown key 'plannr' (did you mean 'planner'?)");
    assert_int_equal(T()->check_keys(T()->get(root, "far"), allowed, &err), AM_ERR_INPUT);
    assert_string_equal(formatted(&err), "mem.yaml:3:7: unknown key 'zzz'");
    assert_int_equal(T()->check_keys(T()->get(root, "seq"), allowed, &err), AM_ERR_INPUT);
    assert_string_equal(formatted(&err), "mem.yaml:4:6: expected a mapping");
    assert_int_equal(T()->check_keys(NULL, allowed, &err), AM_ERR_INPUT);
    assert_string_equal(formatted(&err), "expected a mapping");
    am_doc_free(doc);
}

static void test_closest(void **state)
{
    (void)state;
    static const char *const words[] = {"planner", "fitness", "joint_torque", "sim", NULL};
    assert_string_equal(am_closest("plannr", words), "planner");
    assert_string_equal(am_closest("planner", words), "planner");
    assert_string_equal(am_closest("fitnes", words), "fitness");
    assert_string_equal(am_closest("joint_torq", words), "joint_torque");
    assert_string_equal(am_closest("sm", words), "sim");
    assert_null(am_closest("zzz", words));
    assert_null(am_closest("planning", words)); /* 3 edits, limit max(2, 8/3) = 2 */
    /* Long words get a larger budget: 12 / 3 = 4 edits. */
    assert_string_equal(am_closest("jont_trqque", words), "joint_torque");
    assert_null(am_closest("x", NULL));
    static const char *const none[] = {NULL};
    assert_null(am_closest("planner", none));
}

static void test_error_format(void **state)
{
    (void)state;
    am_error err;
    char buf[64];
    memset(&err, 0, sizeof(err));
    snprintf(err.file, sizeof(err.file), "t.yaml");
    snprintf(err.msg, sizeof(err.msg), "bad");
    err.line = 3;
    err.col = 4;
    assert_string_equal(am_error_format(&err, buf, sizeof(buf)), "t.yaml:3:4: bad");
    err.col = 0;
    assert_string_equal(am_error_format(&err, buf, sizeof(buf)), "t.yaml:3: bad");
    err.line = 0;
    assert_string_equal(am_error_format(&err, buf, sizeof(buf)), "t.yaml: bad");
    err.file[0] = '\0';
    assert_string_equal(am_error_format(&err, buf, sizeof(buf)), "bad");
    /* Truncates, never overflows. */
    char small[5];
    snprintf(err.file, sizeof(err.file), "t.yaml");
    assert_string_equal(am_error_format(&err, small, sizeof(small)), "t.ya");

    assert_int_equal(am_fail(&err, AM_ERR_PLUGIN, "no %s", "plugin"), AM_ERR_PLUGIN);
    assert_int_equal(err.code, AM_ERR_PLUGIN);
    assert_int_equal(err.line, 0);
    assert_string_equal(am_error_format(&err, buf, sizeof(buf)), "no plugin");
}

/* ---- units ------------------------------------------------------------------------ */

static void test_unit_tables(void **state)
{
    (void)state;
    am_units u;
    am_units_si(&u);
    assert_string_equal(u.name[AM_Q_LENGTH], "m");
    assert_string_equal(u.name[AM_Q_ANGLE], "rad");
    assert_string_equal(u.name[AM_Q_TORQUE], "N*m");
    assert_string_equal(u.name[AM_Q_FORCE], "N");
    assert_string_equal(u.name[AM_Q_MASS], "kg");
    assert_string_equal(u.name[AM_Q_TIME], "s");
    for (int q = AM_Q_NONE; q <= AM_Q_TIME; q++)
        assert_true(u.factor[q] == 1.0);
    am_units_default(&u);
    assert_string_equal(u.name[AM_Q_ANGLE], "deg");
    assert_true(fabs(u.factor[AM_Q_ANGLE] * 90.0 - M_PI / 2) < 1e-15);

    static const struct {
        am_quantity q;
        const char *name;
        double factor;
    } cases[] = {
        {AM_Q_LENGTH, "cm", 0.01},         {AM_Q_LENGTH, "mm", 0.001},
        {AM_Q_LENGTH, "in", 0.0254},       {AM_Q_LENGTH, "ft", 0.3048},
        {AM_Q_LENGTH, "m", 1.0},           {AM_Q_ANGLE, "rad", 1.0},
        {AM_Q_TORQUE, "N*mm", 0.001},      {AM_Q_TORQUE, "oz-in", 0.0070615518},
        {AM_Q_TORQUE, "lbf-in", 0.1129848290}, {AM_Q_FORCE, "lbf", 4.4482216152605},
        {AM_Q_FORCE, "ozf", 0.27801385},   {AM_Q_MASS, "g", 0.001},
        {AM_Q_MASS, "lb", 0.45359237},     {AM_Q_TIME, "ms", 0.001},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        assert_int_equal(am_units_set(&u, cases[i].q, cases[i].name), AM_OK);
        assert_string_equal(u.name[cases[i].q], cases[i].name);
        assert_true(fabs(u.factor[cases[i].q] / cases[i].factor - 1.0) < 1e-8);
    }
    /* One spelling each. */
    assert_int_equal(am_units_set(&u, AM_Q_TORQUE, "Nm"), AM_ERR_INPUT);
    assert_int_equal(am_units_set(&u, AM_Q_TORQUE, "N m"), AM_ERR_INPUT);
    assert_int_equal(am_units_set(&u, AM_Q_LENGTH, "deg"), AM_ERR_INPUT);
    assert_int_equal(am_units_set(&u, AM_Q_NONE, ""), AM_ERR_INPUT);
    assert_string_equal(u.name[AM_Q_LENGTH], "m"); /* unchanged by a refusal */

    const char *const *t = am_units_names(AM_Q_TORQUE);
    assert_string_equal(t[0], "N*m");
    assert_string_equal(t[2], "oz-in");
    assert_null(t[4]);
    assert_string_equal(am_quantity_name(AM_Q_TORQUE), "torque");
    assert_string_equal(am_quantity_name(AM_Q_NONE), "");
}

static void expect_units_error(const char *text, const char *msg)
{
    am_doc *doc = parse_ok(text);
    am_units u;
    am_error err;
    am_units_default(&u);
    assert_int_equal(am_units_read(&u, T()->get(am_doc_root(doc), "units"), &err),
                     AM_ERR_INPUT);
    assert_string_equal(formatted(&err), msg);
    am_doc_free(doc);
}

static void test_units_read(void **state)
{
    (void)state;
    am_doc *doc = parse_ok("units: {length: in, angle: rad, torque: lbf-in, force: ozf, "
                           "mass: g, time: ms}\n");
    am_units u;
    am_error err;
    am_units_default(&u);
    assert_int_equal(am_units_read(&u, T()->get(am_doc_root(doc), "units"), &err), AM_OK);
    assert_string_equal(u.name[AM_Q_LENGTH], "in");
    assert_string_equal(u.name[AM_Q_ANGLE], "rad");
    assert_string_equal(u.name[AM_Q_TORQUE], "lbf-in");
    assert_string_equal(u.name[AM_Q_FORCE], "ozf");
    assert_string_equal(u.name[AM_Q_MASS], "g");
    assert_string_equal(u.name[AM_Q_TIME], "ms");
    am_doc_free(doc);

    expect_units_error("units: {torque: oz-inch}\n",
                       "mem.yaml:1:17: unknown torque unit 'oz-inch' (did you mean 'oz-in'?)");
    expect_units_error("units: {length: furlong}\n",
                       "mem.yaml:1:17: unknown length unit 'furlong' (known: m, cm, mm, in, ft)");
    expect_units_error("units: {angle: [deg]}\n", "mem.yaml:1:16: 'units.angle' must be a scalar");
    expect_units_error("units: {lenght: in}\n",
                       "mem.yaml:1:9: unknown key 'lenght' (did you mean 'length'?)");
    expect_units_error("units: in\n", "mem.yaml:1:8: expected a mapping");
}

/* ---- load / release: a file with its own units ------------------------------------ */

static void test_reader_load_with_units(void **state)
{
    (void)state;
    const am_node *root = NULL;
    am_error err;
    double v = 0.0;
    assert_int_equal(T()->load(FIXTURES "good_model_units.yaml", &root, &err), AM_OK);
    assert_non_null(root);
    assert_string_equal(T()->file(root), FIXTURES "good_model_units.yaml");
    assert_int_equal(T()->number(T()->get(root, "arm"), AM_Q_LENGTH, &v, &err), AM_OK);
    assert_true(fabs(v - 0.1) < 1e-15);
    assert_int_equal(T()->number(T()->get(root, "mass"), AM_Q_MASS, &v, &err), AM_OK);
    assert_true(fabs(v - 0.25) < 1e-15);
    /* Not named in its units: the task-file default (deg). */
    assert_int_equal(T()->number(T()->get(root, "angle"), AM_Q_ANGLE, &v, &err), AM_OK);
    assert_true(fabs(v - M_PI) < 1e-15);
    T()->release(root);

    /* No units: map at all: defaults. */
    assert_int_equal(T()->load(FIXTURES "good_minimal.yaml", &root, &err), AM_OK);
    const am_node *theta = T()->get(T()->get(T()->get(root, "start"), "body"), "theta");
    assert_int_equal(T()->number(theta, AM_Q_ANGLE, &v, &err), AM_OK);
    assert_true(fabs(v - M_PI / 2) < 1e-15);
    T()->release(root);
}

static void test_reader_load_errors(void **state)
{
    (void)state;
    const am_node *root = (const am_node *)1;
    am_error err;
    assert_int_equal(T()->load(FIXTURES "bad_model_units.yaml", &root, &err), AM_ERR_INPUT);
    assert_null(root);
    assert_string_equal(formatted(&err),
                        FIXTURES "bad_model_units.yaml:1:15: unknown mass unit 'stone' "
                                 "(known: kg, g, lb)");
    assert_int_equal(T()->load(FIXTURES "missing.yaml", &root, &err), AM_ERR_IO);
    assert_string_equal(formatted(&err),
                        FIXTURES "missing.yaml: cannot open: No such file or directory");
    assert_int_equal(T()->load(FIXTURES "bad_syntax.yaml", &root, &err), AM_ERR_INPUT);
    assert_int_equal(err.line, 10);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_block_structure_and_positions),
        cmocka_unit_test(test_null_node_answers),
        cmocka_unit_test(test_flow_style),
        cmocka_unit_test(test_null_scalars),
        cmocka_unit_test(test_deep_nesting),
        cmocka_unit_test(test_syntax_error),
        cmocka_unit_test(test_invalid_utf8),
        cmocka_unit_test(test_duplicate_key),
        cmocka_unit_test(test_aliases_refused),
        cmocka_unit_test(test_empty_and_multiple_documents),
        cmocka_unit_test(test_complex_key_refused),
        cmocka_unit_test(test_load_missing_file_and_directory),
        cmocka_unit_test(test_load_bounded),
        cmocka_unit_test(test_number_and_units),
        cmocka_unit_test(test_number_errors),
        cmocka_unit_test(test_integer),
        cmocka_unit_test(test_fail_at_node),
        cmocka_unit_test(test_check_keys),
        cmocka_unit_test(test_closest),
        cmocka_unit_test(test_error_format),
        cmocka_unit_test(test_unit_tables),
        cmocka_unit_test(test_units_read),
        cmocka_unit_test(test_reader_load_with_units),
        cmocka_unit_test(test_reader_load_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
