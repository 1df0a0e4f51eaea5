/* libFuzzer harness: the checkpoint reader (--resume) and the GA planner's
 * blob reader behind it. The first byte chooses:
 *   even: the bytes are a checkpoint file, read against a fixed identity;
 *         every input ends in AM_OK with a blob of the size the file says,
 *         or a clear error (a changed byte almost always fails the checksum);
 *   odd:  the rest is a blob, wrapped in a checkpoint with a valid checksum
 *         (am_checkpoint_text), read back, which must give the same bytes,
 *         and restored by planner ga into a run of 4 plans of at most 8 of
 *         75 modules (the ladder's), as --resume does; that ends in AM_OK or
 *         an input error with a message.
 * Never a crash or a leak. */
#include <assert.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "checkpoint.h"
#include "../../plugins/planner_ga/ga_restore.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char identity[] = "task_sha256: 00ff\nseed: 1\nplanner: {name: \"ga\"}\n";

static void read_checkpoint(const uint8_t *data, size_t size)
{
    am_checkpoint ck;
    am_error err;
    memset(&err, 0, sizeof err);
    am_status st = am_checkpoint_parse("fuzz.ckpt", (const char *)data, size, identity, &ck, &err);
    if (st == AM_OK) {
        assert(ck.size <= size && (ck.blob || ck.size == 0));
        am_checkpoint_free(&ck);
    } else {
        assert(st == AM_ERR_INPUT && err.msg[0] && !ck.blob);
    }
}

static void restore_blob(const uint8_t *blob, size_t size)
{
    am_checkpoint_counters c = {3, 12, 3, 0, 0};
    char *text;
    size_t len;
    am_error err;
    memset(&err, 0, sizeof err);
    if (am_checkpoint_text(identity, &c, blob, size, &text, &len, &err) != AM_OK)
        return; /* out of memory */
    am_checkpoint ck;
    am_status st = am_checkpoint_parse("fuzz.ckpt", text, len, identity, &ck, &err);
    assert(st == AM_OK && ck.size == size && (size == 0 || memcmp(ck.blob, blob, size) == 0));
    free(text);
    memset(&err, 0, sizeof err);
    st = ga_restore_blob(ck.blob, ck.size, 4, 8, 75, &err);
    assert(st == AM_OK || (st == AM_ERR_INPUT && err.msg[0]));
    am_checkpoint_free(&ck);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size && (data[0] & 1))
        restore_blob(data + 1, size - 1);
    else
        read_checkpoint(data, size);
    return 0;
}
