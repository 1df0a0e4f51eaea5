/* libFuzzer harness: the core's task loader on any bytes. It must answer
 * every input with AM_OK or an error record that says file:line:col and
 * what is wrong, never crash, leak or print. */
#include <assert.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "task.h"
#include "tree.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    am_task *task = NULL;
    am_error err;
    memset(&err, 0, sizeof err);
    am_status st = am_task_parse("fuzz.yaml", (const char *)data, size, &task, &err);
    if (st == AM_OK) {
        assert(task && task->robot && task->view.world && task->view.start);
        am_task_free(task);
    } else {
        /* A refusal is a message, with a position unless it is about the
         * whole file ("empty file"). */
        assert(!task && err.msg[0] && st == AM_ERR_INPUT);
    }
    return 0;
}
