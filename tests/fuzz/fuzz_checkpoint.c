/* libFuzzer harness: the checkpoint reader (--resume) on any bytes, against
 * a fixed identity. Every input ends in AM_OK with a blob of the size the
 * file says, or a clear error; never a crash or a leak. */
#include <assert.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "checkpoint.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char identity[] = "task_sha256: 00ff\nseed: 1\nplanner: {name: \"ga\"}\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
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
    return 0;
}
