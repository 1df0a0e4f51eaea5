/* Plugins load only from where they belong: a plugin file or folder others
 * may write is refused before it is opened, with a message saying why; tasks
 * name plugins and never paths; -r PATH is the one way to load a file. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "loader.h"
#include "support/run.h"
#include "tree.h"

#define TOY AM_BUILD_DIR "/tests/fixtures/plugins/toy_robot.so"

typedef struct scratch {
    char dir[256];  /* a private folder: mode 0700 */
    char sub[300];  /* dir/sub */
    char file[350]; /* dir/sub/toy_robot.so */
} scratch;

static void copy_file(const char *from, const char *to)
{
    FILE *in = fopen(from, "rb"), *out = fopen(to, "wb");
    assert_non_null(in);
    assert_non_null(out);
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        assert_int_equal(fwrite(buf, 1, n, out), n);
    fclose(in);
    assert_int_equal(fclose(out), 0);
}

static int setup(void **state)
{
    scratch *s = calloc(1, sizeof *s);
    if (!s)
        return -1;
    snprintf(s->dir, sizeof s->dir, "%s/amplan-perm-XXXXXX", P_tmpdir);
    if (!mkdtemp(s->dir))
        return -1;
    snprintf(s->sub, sizeof s->sub, "%s/sub", s->dir);
    snprintf(s->file, sizeof s->file, "%s/toy_robot.so", s->sub);
    if (mkdir(s->sub, 0755) != 0)
        return -1;
    copy_file(TOY, s->file);
    chmod(s->file, 0644);
    *state = s;
    return 0;
}

static int teardown(void **state)
{
    scratch *s = *state;
    chmod(s->dir, 0700);
    unlink(s->file);
    rmdir(s->sub);
    rmdir(s->dir);
    free(s);
    return 0;
}

/* Open path as a robot; returns the status, the message rendered into msg. */
static am_status open_robot(const char *path, char *msg, size_t size)
{
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(NULL, &l, &err), AM_OK);
    am_plugin *p = NULL;
    am_status st = am_loader_open(l, path, AM_KIND_ROBOT, &p, &err);
    am_error_format(&err, msg, size);
    if (st == AM_OK)
        assert_string_equal(p->header->name, "toy");
    am_plugin_release(p);
    am_loader_free(l);
    return st;
}

static void test_private_copy_loads(void **state)
{
    scratch *s = *state;
    char msg[2048];
    assert_int_equal(open_robot(s->file, msg, sizeof msg), AM_OK);
}

static void test_group_writable_file(void **state)
{
    scratch *s = *state;
    assert_int_equal(chmod(s->file, 0664), 0);
    char msg[2048], want[2048];
    assert_int_equal(open_robot(s->file, msg, sizeof msg), AM_ERR_PLUGIN);
    snprintf(want, sizeof want,
             "%s: refused: the plugin file is writable by its group (mode 0664), and whoever "
             "can change it chooses the code amplan runs; make it writable by its owner only "
             "(chmod go-w %s)",
             s->file, s->file);
    assert_string_equal(msg, want);
}

static void test_world_writable_file(void **state)
{
    scratch *s = *state;
    assert_int_equal(chmod(s->file, 0646), 0);
    char msg[2048];
    assert_int_equal(open_robot(s->file, msg, sizeof msg), AM_ERR_PLUGIN);
    assert_non_null(strstr(msg, ": refused: the plugin file is writable by others (mode 0646)"));
}

static void test_writable_folder(void **state)
{
    scratch *s = *state;
    assert_int_equal(chmod(s->sub, 0777), 0);
    char msg[2048], want[2048];
    assert_int_equal(open_robot(s->file, msg, sizeof msg), AM_ERR_PLUGIN);
    snprintf(want, sizeof want,
             "%s: refused: its folder %s is writable by its group and others (mode 0777), and "
             "whoever can change it chooses the code amplan runs; make it writable by its owner "
             "only (chmod go-w %s)",
             s->file, s->sub, s->sub);
    assert_string_equal(msg, want);
}

/* Like /tmp: others may add files of their own, not replace ours. */
static void test_sticky_folder_passes(void **state)
{
    scratch *s = *state;
    assert_int_equal(chmod(s->sub, 01777), 0);
    char msg[2048];
    assert_int_equal(open_robot(s->file, msg, sizeof msg), AM_OK);
}

static void test_foreign_owner(void **state)
{
    scratch *s = *state;
    if (geteuid() != 0)
        skip(); /* only root can give a file away */
    assert_int_equal(chown(s->file, 4242, 4242), 0);
    char msg[2048];
    assert_int_equal(open_robot(s->file, msg, sizeof msg), AM_ERR_PLUGIN);
    assert_non_null(strstr(msg, ": refused: the plugin file is owned by uid 4242, neither root "
                                "nor you (uid 0)"));
}

/* On the search path every folder from the file's up to the search folder
 * counts; a name lookup that then fails says which file it skipped. */
static void test_search_path_folders(void **state)
{
    scratch *s = *state;
    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(s->dir, &l, &err), AM_OK);
    am_plugin *p = NULL;
    assert_int_equal(am_loader_find(l, AM_KIND_ROBOT, "toy", &p, &err), AM_OK);
    am_plugin_release(p);
    p = NULL;
    am_loader_free(l);

    assert_int_equal(chmod(s->dir, 0770), 0);
    assert_int_equal(am_loader_new(s->dir, &l, &err), AM_OK);
    assert_int_equal(am_loader_find(l, AM_KIND_ROBOT, "toy", &p, &err), AM_ERR_PLUGIN);
    assert_null(p);
    char want[2048];
    snprintf(want, sizeof want,
             "; %s was refused: its folder %s is writable by its group (mode 0770)", s->file,
             s->dir);
    assert_non_null(strstr(err.msg, "no robot plugin named 'toy' ("));
    assert_non_null(strstr(err.msg, want));
    am_loader_free(l);
}

/* End to end: a task that names a file instead of a plugin is an input
 * error at its line and column; -r with a refused path is a plugin error. */
static void test_amplan_refuses(void **state)
{
    scratch *s = *state;
    am_test_result *r = malloc(sizeof *r);
    assert_non_null(r);
    const char *args[] = {"-t", "tests/fixtures/tasks/bad_robot_path.yaml", "--no-lcm", NULL};
    assert_int_equal(am_test_amplan_run(args, r), 2);
    assert_string_equal(r->err, "amplan: tests/fixtures/tasks/bad_robot_path.yaml:3:8: 'robot' "
                                "must be a plugin name, not a path ('./evil.so'); tasks name "
                                "plugins, and only -r on the command line takes a path\n");

    assert_int_equal(chmod(s->file, 0666), 0);
    const char *args2[] = {"-r", s->file, "-t", "tests/fixtures/tasks/good_minimal.yaml",
                           "--no-lcm", "--list-modules", NULL};
    assert_int_equal(am_test_amplan_run(args2, r), 3);
    assert_non_null(strstr(r->err, ": refused: the plugin file is writable by its group and "
                                   "others (mode 0666)"));
    free(r);
}

/* The three ways round the check that stat()ed a name dlopen() looked up
 * again: each is refused, or loads what was checked. */

/* A link planted by another user in a sticky search folder (others may add
 * files there) pointing at a file that itself passes. */
static void test_foreign_link_in_sticky_folder(void **state)
{
    scratch *s = *state;
    if (geteuid() != 0)
        skip(); /* only root can give a link away */
    char sticky[400], link[450];
    snprintf(sticky, sizeof sticky, "%s/sticky", s->dir);
    snprintf(link, sizeof link, "%s/planted.so", sticky);
    assert_int_equal(mkdir(sticky, 0755), 0);
    assert_int_equal(chmod(sticky, 01777), 0);
    assert_int_equal(symlink(s->file, link), 0);
    assert_int_equal(lchown(link, 65534, 65534), 0);

    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(sticky, &l, &err), AM_OK);
    am_plugin *p = NULL;
    /* The toy is also in the build tree's fixtures, which is not searched. */
    assert_int_equal(am_loader_find(l, AM_KIND_ROBOT, "toy", &p, &err), AM_ERR_PLUGIN);
    assert_null(p);
    char want[2048];
    snprintf(want, sizeof want,
             "; %s was refused: the symbolic link %s is owned by uid 65534, neither root nor "
             "you (uid 0); whoever owns a link chooses where it leads",
             link, link);
    assert_non_null(strstr(err.msg, want));
    am_loader_free(l);

    char msg[2048];
    assert_int_equal(open_robot(link, msg, sizeof msg), AM_ERR_PLUGIN);
    snprintf(want, sizeof want, "%s: refused: the symbolic link %s is owned by uid 65534", link,
             link);
    assert_non_null(strstr(msg, want));
    unlink(link);
    rmdir(sticky);
}

/* A link in a trusted folder pointing into a folder others may write: the
 * folder that counts is the real one. */
static void test_link_into_writable_folder(void **state)
{
    scratch *s = *state;
    char open_dir[400], target[450], link[450];
    snprintf(open_dir, sizeof open_dir, "%s/open", s->dir);
    snprintf(target, sizeof target, "%s/toy_robot.so", open_dir);
    snprintf(link, sizeof link, "%s/link.so", s->sub);
    assert_int_equal(mkdir(open_dir, 0755), 0);
    copy_file(TOY, target);
    assert_int_equal(chmod(target, 0644), 0);
    assert_int_equal(chmod(open_dir, 0777), 0);
    assert_int_equal(symlink(target, link), 0);

    char msg[2048], want[2048];
    assert_int_equal(open_robot(link, msg, sizeof msg), AM_ERR_PLUGIN);
    snprintf(want, sizeof want,
             "%s: refused: its folder %s is writable by its group and others (mode 0777)", link,
             open_dir);
    assert_non_null(strstr(msg, want));
    unlink(link);
    unlink(target);
    rmdir(open_dir);
}

typedef struct swap_ctx {
    const char *with; /* renamed over the checked name */
    int calls;
} swap_ctx;

static void swap_file(void *ctx, const char *path)
{
    swap_ctx *c = ctx;
    c->calls++;
    assert_int_equal(rename(c->with, path), 0);
}

/* The file is replaced after its checks and before its load (what a
 * renameat2(RENAME_EXCHANGE) loop does by chance): what loads is the file
 * that was checked, not the one now under its name. */
static void test_swap_between_check_and_load(void **state)
{
    scratch *s = *state;
    char other[400];
    snprintf(other, sizeof other, "%s/other.so", s->sub);
    copy_file(AM_BUILD_DIR "/tests/fixtures/plugins/abi10_robot.so", other);
    assert_int_equal(chmod(other, 0666), 0); /* would be refused */

    am_loader *l;
    am_error err = {0};
    assert_int_equal(am_loader_new(NULL, &l, &err), AM_OK);
    swap_ctx c = {other, 0};
    am_loader_set_hook(l, swap_file, &c);
    am_plugin *p = NULL;
    assert_int_equal(am_loader_open(l, s->file, AM_KIND_ROBOT, &p, &err), AM_OK);
    assert_int_equal(c.calls, 1);
    assert_string_equal(p->header->name, "toy"); /* not "older" */
    am_plugin_release(p);
    am_loader_free(l);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_private_copy_loads, setup, teardown),
        cmocka_unit_test_setup_teardown(test_group_writable_file, setup, teardown),
        cmocka_unit_test_setup_teardown(test_world_writable_file, setup, teardown),
        cmocka_unit_test_setup_teardown(test_writable_folder, setup, teardown),
        cmocka_unit_test_setup_teardown(test_sticky_folder_passes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_foreign_owner, setup, teardown),
        cmocka_unit_test_setup_teardown(test_search_path_folders, setup, teardown),
        cmocka_unit_test_setup_teardown(test_amplan_refuses, setup, teardown),
        cmocka_unit_test_setup_teardown(test_foreign_link_in_sticky_folder, setup, teardown),
        cmocka_unit_test_setup_teardown(test_link_into_writable_folder, setup, teardown),
        cmocka_unit_test_setup_teardown(test_swap_between_check_and_load, setup, teardown),
    };
    return cmocka_run_group_tests_name("plugin_permissions", tests, NULL, NULL);
}
