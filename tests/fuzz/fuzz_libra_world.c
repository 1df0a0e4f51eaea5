/* libFuzzer harness: the LIBRA robot's reading of a task's world, start,
 * goal and sub-goals (robots/libra/libra_task.c), behind the core's task
 * loader, on any bytes. Every input ends in AM_OK or a clear error; never a
 * crash or a leak. */
#include <assert.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "../../robots/libra/libra_task.h"
#include "task.h"
#include "tree.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    am_task *task = NULL;
    am_error err;
    memset(&err, 0, sizeof err);
    if (am_task_parse("fuzz.yaml", (const char *)data, size, &task, &err) != AM_OK)
        return 0; /* fuzz_task covers the core's refusals */
    libra_task lt;
    memset(&lt, 0, sizeof lt);
    am_status st = libra_task_read(am_tree_reader(), &task->view, &lt, &err);
    assert(st == AM_OK || (st == AM_ERR_INPUT && err.msg[0]));
    if (st == AM_OK)
        assert(lt.n_pegs <= LIBRA_MAX_PEGS);
    am_task_free(task);
    return 0;
}
