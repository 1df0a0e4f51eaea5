/* libFuzzer harness: the plan-file loader (--replay) on any bytes, against
 * the ladder task's session (the LIBRA robot and the release plugins of the
 * build tree, opened once). Every input ends in AM_OK with module indices
 * inside the inventory, or a clear error; never a crash or a leak. */
#include <assert.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plan_file.h"
#include "session.h"
#include "tree.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The harness's one session, for every input (a harness is not the core:
 * it may keep state between the fuzzer's calls). */
static am_session ses;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    am_options o;
    memset(&o, 0, sizeof o);
    o.task = AM_SRC_DIR "/tasks/ladder.yaml";
    o.quiet = 1;
    am_error err = {0};
    if (am_session_open(&ses, &o, &err) != AM_OK) {
        char line[2048];
        fprintf(stderr, "fuzz_plan: %s\n", am_error_format(&err, line, sizeof line));
        abort();
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    am_plan_in in;
    am_error err;
    memset(&err, 0, sizeof err);
    am_status st = am_plan_parse("fuzz.plan.yaml", (const char *)data, size, &ses, &in, &err);
    if (st == AM_OK) {
        for (size_t i = 0; i < in.n; i++)
            assert(in.module[i] < ses.n_modules);
        am_plan_in_free(&in);
    } else {
        assert(st == AM_ERR_INPUT && err.msg[0] && !in.module);
    }
    return 0;
}
