/* GA islands over MPI ranks (`mpirun -n N amplan -t TASK --islands`): rank r
 * searches with seed S + r, in a ring: every --migrate-every generations
 * each island sends its best plan to island r + 1 and takes island r - 1's
 * in place of one of its plans (the search API's migrate, planner.h). The
 * exchange is synchronous, so the result is a function of S and N.
 *
 * A round is collective: every rank first says whether it still searches
 * (MPI_Allreduce), then, while any does, passes a plan on round the ring. An
 * island whose search ended takes part in the rounds the others still make,
 * sending nothing, so no rank waits for one that has stopped. At the end
 * rank 0 gathers each island's plan file and writes the best, once, to
 * --out: reaching the goal first, then the larger fitness, then the lower
 * rank. */
#include <mpi.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "atomic_file.h"
#include "islands_mpi.h"
#include "mpi_files.h"
#include "run.h"
#include "session.h"
#include "tree.h"

enum { TAG_PLAN = 11 };

typedef struct island {
    int rank, size;
    uint64_t every;
    size_t cap;     /* the largest migrant taken */
    uint32_t *recv; /* cap + 1 */
    uint32_t *send;
} island;

/* One round. Returns whether any island still searched; *got the length of
 * the plan received (0: none). */
static int round_trip(island *I, int active, const uint32_t *best, size_t n, size_t *got)
{
    int any = 0;
    *got = 0;
    MPI_Allreduce(&active, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (!any)
        return 0;
    if (n > I->cap)
        n = I->cap;
    if (n)
        memcpy(I->send, best, n * sizeof *best);
    int to = (I->rank + 1) % I->size, from = (I->rank + I->size - 1) % I->size;
    MPI_Status st;
    MPI_Sendrecv(I->send, (int)n, MPI_UINT32_T, to, TAG_PLAN, I->recv, (int)I->cap, MPI_UINT32_T,
                 from, TAG_PLAN, MPI_COMM_WORLD, &st);
    int count = 0;
    MPI_Get_count(&st, MPI_UINT32_T, &count);
    *got = count > 0 ? (size_t)count : 0;
    return 1;
}

static size_t migrate(void *ctx, uint64_t generation, const uint32_t *best, size_t best_len,
                      uint32_t *in, size_t cap)
{
    island *I = ctx;
    if (I->size < 2 || generation % I->every != 0)
        return 0;
    size_t got;
    round_trip(I, 1, best, best_len, &got);
    if (got > cap)
        got = 0;
    if (got)
        memcpy(in, I->recv, got * sizeof *in);
    return got;
}

/* An island's plan file: reached and fitness from its result: line. */
static int plan_score(const char *name, const char *text, size_t len, int *reached,
                      double *fitness)
{
    am_doc *doc;
    am_error err = {0};
    if (!text || am_doc_parse(name, text, len, &doc, &err) != AM_OK)
        return 0;
    const am_tree *t = am_tree_reader();
    const am_node *res = t->get(am_doc_root(doc), "result");
    const am_node *r = t->get(res, "reached");
    int ok = t->number(t->get(res, "fitness"), AM_Q_NONE, fitness, &err) == AM_OK;
    *reached = r && t->text(r) && !strcmp(t->text(r), "true");
    am_doc_free(doc);
    return ok;
}

int am_islands_main(const am_options *opts, int rank, int size, volatile sig_atomic_t *stop)
{
    am_options o = *opts;
    am_error err = {0};
    char line[AM_ERROR_FILE_MAX + AM_ERROR_MSG_MAX + 64];
    am_session s;
    am_status st = am_session_open(&s, &o, &err);
    if (st == AM_OK)
        st = am_session_planner(&s, &o, &err);
    if (st == AM_OK)
        st = am_session_check_params(&s, &o, &err);
    /* The island's seed and its own plan file; only rank 0 shows its run. */
    long base = o.seed >= 0 ? o.seed : st == AM_OK && s.task->seed >= 0 ? s.task->seed : 1;
    o.seed = base + rank;
    char out[4096], mine[4200];
    if (o.out)
        snprintf(out, sizeof out, "%s", o.out);
    else if (st == AM_OK)
        snprintf(out, sizeof out, "%s.plan.yaml", s.task->name);
    const char *slash = strrchr(out, '/');
    snprintf(mine, sizeof mine, "%.*s.%s.island-%d", slash ? (int)(slash - out) + 1 : 0, out,
             slash ? slash + 1 : out, rank);
    o.out = mine;
    if (rank > 0) {
        o.quiet = 1;
        o.no_lcm = 1;
        if (!freopen("/dev/null", "w", stdout))
            fclose(stdout);
    }
    island I = {rank, size, (uint64_t)o.migrate_every, 4096, NULL, NULL};
    I.recv = malloc((I.cap + 1) * sizeof *I.recv);
    I.send = malloc((I.cap + 1) * sizeof *I.send);
    int opened = st == AM_OK;
    if (opened && (!I.recv || !I.send))
        st = am_fail(&err, AM_ERR_NOMEM, "out of memory");
    if (st == AM_OK)
        st = am_run_search_island(&s, &o, stop, migrate, &I, &err);
    int searched = st == AM_OK || st == AM_NO_PLAN;
    if (!searched)
        fprintf(stderr, "amplan: island %d: %s\n", rank, am_error_format(&err, line, sizeof line));
    /* This island's search is over: take part in the others' rounds. */
    size_t got;
    while (round_trip(&I, 0, NULL, 0, &got))
        ;
    if (opened)
        am_session_close(&s);
    fflush(stdout);

    /* Rank 0 gathers the islands' plan files and writes the best. */
    size_t len = 0;
    char *text = searched ? am_mpi_slurp(mine, &len) : NULL;
    unlink(mine);
    int n = text ? (int)len : 0;
    int *lens = rank == 0 ? calloc((size_t)size, sizeof *lens) : NULL;
    MPI_Gather(&n, 1, MPI_INT, lens, 1, MPI_INT, 0, MPI_COMM_WORLD);
    int *offs = NULL;
    char *all = NULL;
    if (rank == 0) {
        offs = calloc((size_t)size, sizeof *offs);
        size_t total = 0;
        for (int r = 0; r < size; r++) {
            offs[r] = (int)total;
            total += (size_t)lens[r];
        }
        all = malloc(total ? total : 1);
    }
    MPI_Gatherv(text, n, MPI_CHAR, all, lens, offs, MPI_CHAR, 0, MPI_COMM_WORLD);
    free(text);
    free(I.recv);
    free(I.send);
    int rc = searched ? 0 : 3;
    if (rank == 0) {
        int best = -1, best_reached = 0;
        double best_fit = 0;
        printf("islands: %d, seeds %ld..%ld, migration every %ld generations\n", size, base,
               base + size - 1, o.migrate_every);
        for (int r = 0; r < size; r++) {
            int reached;
            double fit;
            if (!lens[r] || !plan_score(out, all + offs[r], (size_t)lens[r], &reached, &fit)) {
                printf("  island %d: no plan\n", r);
                continue;
            }
            printf("  island %d (seed %ld): %s, fitness %.6g\n", r, base + r,
                   reached ? "reaches the goal" : "does not reach the goal", fit);
            if (best < 0 || reached > best_reached ||
                (reached == best_reached && fit > best_fit)) {
                best = r;
                best_reached = reached;
                best_fit = fit;
            }
        }
        if (best < 0) {
            fprintf(stderr, "amplan: no island made a plan\n");
            rc = 3;
        } else {
            if (am_write_atomic_bytes(out, "plan file", all + offs[best], (size_t)lens[best],
                                      &err) != AM_OK) {
                fprintf(stderr, "amplan: %s\n", am_error_format(&err, line, sizeof line));
                rc = 2;
            } else {
                printf("islands: the best plan is island %d's; plan file: %s\n", best, out);
                rc = best_reached ? 0 : 1;
            }
        }
        fflush(stdout);
    }
    free(all);
    free(offs);
    free(lens);
    /* Every rank ends with rank 0's verdict. */
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return rc;
}
