/* The fuzz harnesses' checks (tests/fuzz/fuzz_*.c, compiled in here under
 * other names) on every committed input: the seed corpora and the
 * regression fixtures of tests/fixtures/fuzz/<harness>/, where each finding
 * of make fuzz is kept. Any crash, sanitizer report, leak or unclear
 * refusal fails make test. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <dirent.h>
#include <stdio.h>
#include <string.h>

#define LLVMFuzzerTestOneInput fuzz_task_input
#include "fuzz/fuzz_task.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_libra_world_input
#include "fuzz/fuzz_libra_world.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_checkpoint_input
#include "fuzz/fuzz_checkpoint.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_plan_input
#define LLVMFuzzerInitialize fuzz_plan_init
#include "fuzz/fuzz_plan.c"
#undef LLVMFuzzerTestOneInput
#undef LLVMFuzzerInitialize

typedef int (*input_fn)(const uint8_t *data, size_t size);

/* Feed every file of folder to fn; returns how many. */
static size_t feed(const char *folder, input_fn fn)
{
    DIR *d = opendir(folder);
    if (!d)
        return 0;
    size_t n = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (e->d_name[0] == '.')
            continue;
        char path[1024];
        snprintf(path, sizeof path, "%s/%s", folder, e->d_name);
        FILE *f = fopen(path, "rb");
        assert_non_null(f);
        static uint8_t buf[1 << 20];
        size_t len = fread(buf, 1, sizeof buf, f);
        fclose(f);
        fn(buf, len);
        n++;
    }
    closedir(d);
    return n;
}

static void run_harness(const char *name, input_fn fn)
{
    char corpus[512], fixtures[512];
    snprintf(corpus, sizeof corpus, "%s/tests/fuzz/corpus/%s", AM_SRC_DIR, name);
    snprintf(fixtures, sizeof fixtures, "%s/tests/fixtures/fuzz/%s", AM_SRC_DIR, name);
    size_t n = feed(corpus, fn);
    size_t k = feed(fixtures, fn);
    assert_true(n > 0);
    print_message("%s: %zu seeds, %zu regression fixtures\n", name, n, k);
}

static void test_task_inputs(void **state)
{
    (void)state;
    run_harness("fuzz_task", fuzz_task_input);
}

static void test_libra_world_inputs(void **state)
{
    (void)state;
    run_harness("fuzz_libra_world", fuzz_libra_world_input);
}

static void test_checkpoint_inputs(void **state)
{
    (void)state;
    run_harness("fuzz_checkpoint", fuzz_checkpoint_input);
    /* The GA seed is a blob this build's planner ga restores, so the fuzzer
     * starts inside the blob reader, not at its first refusal. A change to
     * the blob (or to am_eval) needs the seed remade: see tests/fuzz/README.md. */
    FILE *f = fopen(AM_SRC_DIR "/tests/fuzz/corpus/fuzz_checkpoint/ga_blob_4x8.bin", "rb");
    assert_non_null(f);
    static uint8_t buf[1 << 16];
    size_t len = fread(buf, 1, sizeof buf, f);
    fclose(f);
    am_error err = {0};
    assert_true(len > 1 && (buf[0] & 1));
    if (ga_restore_blob(buf + 1, len - 1, 4, 8, 75, &err) != AM_OK)
        fail_msg("the GA seed does not restore: %s", err.msg);
}

static void test_plan_inputs(void **state)
{
    (void)state;
    fuzz_plan_init(NULL, NULL);
    run_harness("fuzz_plan", fuzz_plan_input);
    am_session_close(&ses);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_task_inputs),
        cmocka_unit_test(test_libra_world_inputs),
        cmocka_unit_test(test_checkpoint_inputs),
        cmocka_unit_test(test_plan_inputs),
    };
    return cmocka_run_group_tests_name("fuzz_inputs", tests, NULL, NULL);
}
