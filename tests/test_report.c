/* --report end to end: the files a planning run and a replay write, what the
 * page holds (self-contained; the fitness curve, or a note on a replay; the
 * --compare curve), a robot that cannot draw, the usage errors, and the page
 * in headless Chromium: no console message, the slider (moved through the
 * URL's #step=N) changes the drawn robot, and a screenshot. Chromium comes
 * from `make deps`; without it the browser test fails and says so. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <ftw.h>
#include <glob.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "support/run.h"

static am_test_result r;

#define RUN(...) am_test_amplan_run((const char *const[]){__VA_ARGS__, NULL}, &r)

/* The planning run's report folder, made once by planned_report(). */
static char plan_dir[256];

static char *slurp(const char *dir, const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *text = am_test_slurp(path);
    if (!text)
        fail_msg("%s was not written", path);
    return text;
}

static int exists(const char *dir, const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return access(path, F_OK) == 0;
}

/* The number of times needle occurs in text. */
static size_t count(const char *text, const char *needle)
{
    size_t n = 0;
    for (const char *p = strstr(text, needle); p; p = strstr(p + 1, needle))
        n++;
    return n;
}

/* The ladder planned by the complete search (quick, and it reports per
 * depth, so there is a fitness curve), with --report. */
static const char *planned_report(void)
{
    if (plan_dir[0])
        return plan_dir;
    char out[256];
    am_test_tmp_path(out, sizeof out, "report_ladder.plan.yaml");
    am_test_tmp_path(plan_dir, sizeof plan_dir, "report_plan");
    int st = RUN("-t", "tasks/ladder.yaml", "--planner", "bfs", "--no-lcm", "--quiet", "--out",
                 out, "--report", plan_dir);
    if (st != 0)
        fail_msg("amplan exited %d: %s", st, r.err);
    return plan_dir;
}

/* The fixture robot "toy", which has no draw hook: a replay of three body
 * moves, with --report (made once). */
static char toy_dir[256];

static const char *toy_report(void)
{
    if (toy_dir[0])
        return toy_dir;
    char plan[256], out[256];
    am_test_tmp_path(plan, sizeof plan, "report_toy.plan.yaml");
    am_test_tmp_path(out, sizeof out, "report_toy.trace.yaml");
    am_test_tmp_path(toy_dir, sizeof toy_dir, "report_toy");
    FILE *f = fopen(plan, "w");
    assert_non_null(f);
    fputs("format: amplan-plan/1\nrobot: toy\ntask: toy_good\nmodules: [\"001\", \"001\", "
          "\"001\"]\n",
          f);
    fclose(f);
    const char *const argv[] = {am_test_amplan(), "-t", "tests/fixtures/tasks/toy_good.yaml",
                                "--replay", plan, "--no-lcm", "--out", out, "--report",
                                toy_dir, NULL};
    assert_int_equal(am_test_run(argv, AM_BUILD_DIR "/tests/fixtures/plugins", &r), 0);
    /* 1: three moves fall short of the goal; the report is written all the same. */
    if (r.status != 1)
        fail_msg("amplan exited %d: %s", r.status, r.err);
    return toy_dir;
}

/* Nothing the page loads comes from elsewhere: no external script, style,
 * font or image (the only URL is SVG's namespace name). */
static void assert_self_contained(const char *html)
{
    assert_null(strstr(html, "<link"));
    assert_null(strstr(html, "src="));
    assert_null(strstr(html, "@import"));
    assert_null(strstr(html, "url("));
    size_t urls = count(html, "://"), ns = count(html, "http://www.w3.org/2000/svg");
    assert_int_equal(urls, ns);
}

static void test_planning_run_report(void **state)
{
    (void)state;
    const char *dir = planned_report();
    char want[320];
    snprintf(want, sizeof want, "report: %s/index.html\n", dir);
    assert_non_null(strstr(r.out, want));
    char *html = slurp(dir, "index.html");
    assert_self_contained(html);
    static const char *const must[] = {
        /* the pictures, inline */
        "<svg xmlns=\"http://www.w3.org/2000/svg\" id=\"scene\"", "id=\"strobe\"",
        "id=\"fitness\"", "id=\"torque\"",
        /* axes say their units */
        ">x (in)<", ">y (in)<", "peak joint torque (oz-in)", "the task's limit, 3000 oz-in",
        /* the slider spans the plan's 41 modules; the summary says it reaches */
        "max=\"41\"", "reaches the goal</b>, 41 modules",
        /* the inventory and filter table */
        "<td>workspace</td><td>task filter (once)</td>",
    };
    for (size_t i = 0; i < sizeof must / sizeof must[0]; i++)
        if (!strstr(html, must[i]))
            fail_msg("index.html lacks %s", must[i]);
    assert_null(strstr(html, "id=\"no-fitness\""));
    free(html);
    const char *const files[] = {"plan.svg", "fitness.svg", "torque.svg"};
    for (size_t i = 0; i < 3; i++) {
        char *svg = slurp(dir, files[i]);
        assert_true(strncmp(svg, "<svg xmlns=\"http://www.w3.org/2000/svg\"", 39) == 0);
        assert_non_null(strstr(svg, "</svg>\n"));
        free(svg);
    }
    char *fit = slurp(dir, "fitness.svg");
    assert_non_null(strstr(fit, "generation (planner bfs)"));
    assert_non_null(strstr(fit, ">best<"));
    assert_non_null(strstr(fit, ">mean<"));
    free(fit);
}

/* A replay has no fitness curve and says so; --compare adds a second
 * torque curve; an old fitness.svg in the folder is removed. */
static void test_replay_report_with_compare(void **state)
{
    (void)state;
    char dir[256], out[256], old[300];
    am_test_tmp_path(dir, sizeof dir, "report_replay");
    am_test_tmp_path(out, sizeof out, "report_replay.plan.yaml");
    mkdir(dir, 0777);
    snprintf(old, sizeof old, "%s/fitness.svg", dir);
    FILE *f = fopen(old, "w");
    assert_non_null(f);
    fputs("<svg/>", f);
    fclose(f);
    int st = RUN("-t", "tasks/ladder.yaml", "--replay", "tests/fixtures/plans/ladder_bfs.plan.yaml",
                 "--no-lcm", "--out", out, "--report", dir, "--compare",
                 "tests/fixtures/plans/rotates.plan.yaml");
    assert_int_equal(st, 0);
    char *html = slurp(dir, "index.html");
    assert_self_contained(html);
    assert_non_null(strstr(html, "id=\"no-fitness\""));
    assert_non_null(strstr(html, "replay (--replay), which runs no search"));
    assert_null(strstr(html, "fitness.svg"));
    free(html);
    assert_false(exists(dir, "fitness.svg"));
    char *tq = slurp(dir, "torque.svg");
    assert_non_null(strstr(tq, ">ladder_bfs.plan.yaml<"));
    assert_non_null(strstr(tq, ">rotates.plan.yaml"));
    free(tq);
}

/* A --compare plan that fails: its failing step's torque is drawn (a red
 * cross above the task's limit, inside the axes) and the caption says where
 * and why, so the peak a reader looks for is not left out. */
static void test_compare_draws_the_failing_step(void **state)
{
    (void)state;
    char dir[256], out[256];
    am_test_tmp_path(dir, sizeof dir, "report_compare_fails");
    am_test_tmp_path(out, sizeof out, "report_compare_fails.plan.yaml");
    /* The comparison plan the first reconstruction has, on its model. */
    int st = RUN("-t", "tasks/reconstruction/h_task.yaml", "--param", "libra.model=reconstruction",
                 "--planner", "bfs", "--param", "bfs.max_states=300", "--no-lcm", "--quiet", "--out",
                 out, "--report", dir, "--compare", "tasks/reconstruction/h_task_human.plan.yaml");
    assert_int_equal(st, 1);
    char *tq = slurp(dir, "torque.svg");
    assert_non_null(strstr(tq, ">h_task_human.plan.yaml (fails at step 88)<"));
    const char *g = strstr(tq, "<g class=\"fail\" data-x=\"88\" data-y=\"");
    assert_non_null(g);
    double y = strtod(g + strlen("<g class=\"fail\" data-x=\"88\" data-y=\""), NULL);
    assert_true(y > 1500); /* over the task's limit: the torque that failed */
    assert_non_null(strstr(tq, ">step 88 fails: "));
    /* The y axis reaches it: a tick label above it exists. */
    char tick[32];
    snprintf(tick, sizeof tick, ">%d<", ((int)y / 500 + 1) * 500);
    assert_non_null(strstr(tq, tick));
    free(tq);
    char *html = slurp(dir, "index.html");
    assert_non_null(strstr(html, "<figcaption class=\"fail\">h_task_human.plan.yaml fails at "
                                 "step 88 (module 300, peak joint torque "));
    assert_non_null(strstr(html, "exceeds the limit"));
    free(html);
}

/* A robot without a draw hook still gets a report: the plots and tables,
 * and a note where the pictures of the robot would be. */
static void test_robot_that_cannot_draw(void **state)
{
    (void)state;
    const char *dir = toy_report();
    char *html = slurp(dir, "index.html");
    assert_self_contained(html);
    assert_non_null(strstr(html, "id=\"no-scene\">No picture of the robot: robot plugin 'toy' "
                                 "offers no drawing"));
    assert_null(strstr(html, "id=\"frames\""));
    assert_null(strstr(html, "id=\"strobe\""));
    assert_non_null(strstr(html, "id=\"torque\""));
    free(html);
    assert_false(exists(dir, "plan.svg"));
    assert_true(exists(dir, "torque.svg"));
}

static void test_usage_errors(void **state)
{
    (void)state;
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--compare", "x.plan.yaml"), 2);
    assert_string_equal(r.err,
                        "amplan: --compare PLAN draws into a report: it needs --report DIR\n");
    /* A --compare plan of another robot is refused before the search. */
    char dir[256], out[256];
    am_test_tmp_path(dir, sizeof dir, "report_refused");
    am_test_tmp_path(out, sizeof out, "report_refused.plan.yaml");
    unlink(out);
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--no-lcm", "--quiet", "--out", out, "--report",
                         dir, "--compare", "tests/fixtures/plans/other_robot.plan.yaml"),
                     2);
    assert_non_null(strstr(r.err, "tests/fixtures/plans/other_robot.plan.yaml:"));
    assert_int_equal(access(out, F_OK), -1);
    /* A folder that cannot be made: refused before the replay (output_check.c). */
    assert_int_equal(RUN("-t", "tasks/ladder.yaml", "--replay",
                         "tests/fixtures/plans/ladder_bfs.plan.yaml", "--no-lcm", "--out", out,
                         "--report", "/proc/no/such/report"),
                     2);
    assert_string_equal(r.err, "amplan: /proc/no/such/report: cannot write the report folder: No "
                               "such file or directory\n");
}

/* ---- the page in headless Chromium ------------------------------------------------ */

static const char *find_chromium(void)
{
    static const char *const paths[] = {"/usr/bin/chromium", "/usr/bin/chromium-browser", NULL};
    for (size_t i = 0; paths[i]; i++)
        if (access(paths[i], X_OK) == 0)
            return paths[i];
    return NULL;
}

static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw)
{
    (void)sb;
    (void)flag;
    (void)ftw;
    return remove(path);
}

/* Run chromium headless on dir/index.html#step=N with one more option
 * (--dump-dom or --screenshot=FILE); stdout to out_path, stderr to
 * err_path. Its profile is a fresh folder, so runs in parallel never share
 * one. */
static void chromium(const char *browser, const char *dir, int step, const char *what,
                     const char *out_path, const char *err_path)
{
    char profile[256], cmd[2048];
    am_test_tmp_path(profile, sizeof profile, "report_chromium_profile");
    snprintf(cmd, sizeof cmd,
             "'%s' --headless --disable-gpu --no-sandbox --no-first-run --hide-scrollbars "
             "--user-data-dir='%s' --enable-logging=stderr --v=0 --window-size=1280,800 %s "
             "'file://%s/index.html#step=%d' >'%s' 2>'%s'",
             browser, profile, what, dir, step, out_path, err_path);
    const char *const argv[] = {"/bin/sh", "-c", cmd, NULL};
    assert_int_equal(am_test_run(argv, NULL, &r), 0);
    if (r.status != 0)
        fail_msg("chromium exited %d: %s", r.status, am_test_slurp(err_path));
    nftw(profile, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* The page's console output as Chromium logged it: any line is a failure,
 * since the page logs nothing when all is well. */
static void assert_no_console(const char *err_path)
{
    char *log = am_test_slurp(err_path);
    assert_non_null(log);
    const char *line = strstr(log, ":CONSOLE");
    char first[512] = "";
    if (line) {
        const char *end = strchr(line, '\n');
        snprintf(first, sizeof first, "%.*s", end ? (int)(end - line) : 200, line);
    }
    free(log);
    if (first[0])
        fail_msg("the page wrote to the console: %s", first);
}

/* The markup of <g id="robot" ...> in a DOM dump, and its data-step. */
static char *robot_group(const char *dom, int *step)
{
    const char *g = strstr(dom, "<g id=\"robot\"");
    assert_non_null(g);
    const char *ds = strstr(g, "data-step=\"");
    assert_non_null(ds);
    *step = atoi(ds + 11);
    const char *open_end = strchr(g, '>');
    const char *end = strstr(g, "</g>");
    assert_non_null(open_end);
    assert_non_null(end);
    size_t n = (size_t)(end - open_end - 1);
    char *inner = malloc(n + 1);
    assert_non_null(inner);
    memcpy(inner, open_end + 1, n);
    inner[n] = '\0';
    return inner;
}

static char *dump_at(const char *browser, const char *dir, int step)
{
    char out[256], err[256];
    am_test_tmp_path(out, sizeof out, "report_dom.html");
    am_test_tmp_path(err, sizeof err, "report_dom.err");
    chromium(browser, dir, step, "--dump-dom", out, err);
    assert_no_console(err);
    char *dom = am_test_slurp(out);
    assert_non_null(dom);
    /* The script ran to its end and caught no error. */
    assert_non_null(strstr(dom, "data-ready=\"1\""));
    assert_non_null(strstr(dom, "<div id=\"errors\" hidden=\"\"></div>"));
    return dom;
}

static void test_page_in_chromium(void **state)
{
    (void)state;
    const char *browser = find_chromium();
    if (!browser)
        fail_msg("chromium is not installed; `make deps` installs it (the report test needs a "
                 "headless browser)");
    const char *dir = planned_report();

    char *dom0 = dump_at(browser, dir, 0), *dom20 = dump_at(browser, dir, 20);
    int s0 = -1, s20 = -1;
    char *g0 = robot_group(dom0, &s0), *g20 = robot_group(dom20, &s20);
    assert_int_equal(s0, 0);
    assert_int_equal(s20, 20);
    /* The robot is drawn (body and links are paths, held pegs ringed), and
     * at step 20 it is drawn elsewhere. */
    assert_true(count(g0, "<path") >= 7);
    assert_true(count(g20, "<path") >= 7);
    assert_true(strcmp(g0, g20) != 0);
    assert_non_null(strstr(dom20, "id=\"stepno\">step 20 of 41<"));
    assert_non_null(strstr(dom20, "module "));
    free(g0);
    free(g20);
    free(dom0);
    free(dom20);
    /* The page without an animation runs its script without error too. */
    free(dump_at(browser, toy_report(), 0));

    /* The screenshot: AM_BUILD/tests/report_screenshot.png (the README's
     * picture is one of these). */
    const char *build = getenv("AM_BUILD");
    char png[512], err[256], opt[600];
    snprintf(png, sizeof png, "%s/%s/tests/report_screenshot.png", AM_SRC_DIR,
             build && *build ? build : "build");
    unlink(png);
    snprintf(opt, sizeof opt, "--screenshot='%s'", png);
    am_test_tmp_path(err, sizeof err, "report_shot.err");
    char out[256];
    am_test_tmp_path(out, sizeof out, "report_shot.out");
    chromium(browser, dir, 20, opt, out, err);
    assert_no_console(err);
    FILE *f = fopen(png, "rb");
    if (!f)
        fail_msg("chromium wrote no screenshot to %s", png);
    unsigned char sig[8] = {0};
    assert_int_equal(fread(sig, 1, 8, f), 8);
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fclose(f);
    assert_memory_equal(sig, "\x89PNG\r\n\x1a\n", 8);
    assert_true(size > 20000); /* a drawn page, not a blank one */
}

/* Remove this process's scratch files and folders (all named report_*). */
static int remove_scratch(void **state)
{
    (void)state;
    char pattern[256];
    am_test_tmp_path(pattern, sizeof pattern, "report_*");
    glob_t g;
    if (glob(pattern, 0, NULL, &g) == 0)
        for (size_t i = 0; i < g.gl_pathc; i++)
            nftw(g.gl_pathv[i], remove_entry, 16, FTW_DEPTH | FTW_PHYS);
    globfree(&g);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_planning_run_report),
        cmocka_unit_test(test_replay_report_with_compare),
        cmocka_unit_test(test_compare_draws_the_failing_step),
        cmocka_unit_test(test_robot_that_cannot_draw),
        cmocka_unit_test(test_usage_errors),
        cmocka_unit_test(test_page_in_chromium),
    };
    return cmocka_run_group_tests(tests, NULL, remove_scratch);
}
