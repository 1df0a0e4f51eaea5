/* The checkpoint file on its own (checkpoint.c): what it writes reads back;
 * any single flipped bit, in the header or the blob, is refused by its
 * SHA-256 checksum; counters no run writes are refused with a checksum that
 * matches; the older format without a checksum is named. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "checkpoint.h"
#include "support/run.h"

static const char identity[] = "task_sha256: 00ff\nseed: 1\nplanner: {name: \"ga\"}\n";

/* A checkpoint written to path and read back whole; *len its size. */
static char *written(const char *path, const am_checkpoint_counters *c, const void *blob,
                     size_t size, size_t *len)
{
    am_error err = {0};
    assert_int_equal(am_checkpoint_write(path, identity, c, blob, size, &err), AM_OK);
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    char *text = malloc(1 << 16);
    assert_non_null(text);
    *len = fread(text, 1, 1 << 16, f);
    fclose(f);
    return text;
}

static void test_round_trip_and_every_bit_flip(void **state)
{
    (void)state;
    char path[256];
    am_test_tmp_path(path, sizeof path, "flip.ckpt");
    unsigned char blob[64];
    for (size_t i = 0; i < sizeof blob; i++)
        blob[i] = (unsigned char)(i * 37 + 1);
    am_checkpoint_counters c = {4, 400, 4, 3, 250};
    size_t len;
    char *text = written(path, &c, blob, sizeof blob, &len);
    am_checkpoint ck;
    am_error err = {0};
    assert_int_equal(am_checkpoint_parse("flip.ckpt", text, len, identity, &ck, &err), AM_OK);
    assert_int_equal(ck.size, sizeof blob);
    assert_memory_equal(ck.blob, blob, sizeof blob);
    assert_int_equal(ck.counters.goal_evaluations, 250);
    am_checkpoint_free(&ck);

    /* Every bit of every byte: none may read as a checkpoint. */
    size_t accepted = 0;
    for (size_t i = 0; i < len; i++)
        for (int b = 0; b < 8; b++) {
            text[i] ^= (char)(1 << b);
            if (am_checkpoint_parse("flip.ckpt", text, len, identity, &ck, &err) == AM_OK) {
                accepted++;
                am_checkpoint_free(&ck);
            }
            text[i] ^= (char)(1 << b);
        }
    assert_int_equal(accepted, 0);

    /* Where the damage is past the identity, the checksum says so. */
    text[len - 1] ^= 1;
    assert_int_equal(am_checkpoint_parse("flip.ckpt", text, len, identity, &ck, &err),
                     AM_ERR_INPUT);
    assert_string_equal(err.msg, "the checkpoint is damaged: its content does not match its "
                                 "SHA-256 checksum");
    free(text);
    remove(path);
}

/* Counters a run cannot have written, under a checksum that matches. */
static void test_counters_out_of_range(void **state)
{
    (void)state;
    char path[256];
    am_test_tmp_path(path, sizeof path, "range.ckpt");
    const am_checkpoint_counters bad[] = {
        {5, 500, 5, 9, 100}, /* the goal after the last generation */
        {5, 500, 5, 2, 900}, /* after more evaluations than were made */
    };
    for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
        size_t len;
        char *text = written(path, &bad[i], "x", 1, &len);
        am_checkpoint ck;
        am_error err = {0};
        assert_int_equal(am_checkpoint_parse("range.ckpt", text, len, identity, &ck, &err),
                         AM_ERR_INPUT);
        assert_non_null(strstr(err.msg, "the checkpoint's counters do not fit together"));
        free(text);
    }
    remove(path);
}

static void test_older_format_named(void **state)
{
    (void)state;
    const char *old = "amplan-checkpoint/1\ntask_sha256: 00ff\n";
    am_checkpoint ck;
    am_error err = {0};
    assert_int_equal(am_checkpoint_parse("old.ckpt", old, strlen(old), identity, &ck, &err),
                     AM_ERR_INPUT);
    assert_string_equal(err.msg, "the checkpoint is in the older format amplan-checkpoint/1, "
                                 "without a checksum; start the run again");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_and_every_bit_flip),
        cmocka_unit_test(test_counters_out_of_range),
        cmocka_unit_test(test_older_format_named),
    };
    return cmocka_run_group_tests_name("checkpoint", tests, NULL, NULL);
}
