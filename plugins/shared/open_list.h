/* The best-first searches' open list (astar, and the GA's extension search),
 * header-only: plugins link nothing shared (-z defs), so each one that
 * includes it gets its own static copy.
 *
 * A binary min-heap of entries, each a node with the priority it was pushed
 * with. Entries are never updated in place: a node whose cost improves is
 * pushed again, and the stale entry is known by its g when popped (the
 * search checks). Ties are broken by the second key, then by node number, so
 * the order is a function of the search only. */
#ifndef AMPLAN_PLUGINS_OPEN_LIST_H
#define AMPLAN_PLUGINS_OPEN_LIST_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

typedef struct open_entry {
    double key;   /* f = g + w * h; astar with objective peak: the path's peak */
    double tie;   /* h; astar with objective peak: g + h */
    uint32_t node;
    uint32_t g;   /* the node's g when pushed: stale if it has changed */
} open_entry;

typedef struct open_list {
    open_entry *e;
    size_t n, cap;
} open_list;

static inline int open_list_less(const open_entry *a, const open_entry *b)
{
    if (a->key != b->key)
        return a->key < b->key;
    if (a->tie != b->tie)
        return a->tie < b->tie;
    return a->node < b->node;
}

static inline void open_list_sift_down(open_list *o, size_t i)
{
    for (;;) {
        size_t l = 2 * i + 1, r = l + 1, m = i;
        if (l < o->n && open_list_less(&o->e[l], &o->e[m]))
            m = l;
        if (r < o->n && open_list_less(&o->e[r], &o->e[m]))
            m = r;
        if (m == i)
            return;
        open_entry t = o->e[i];
        o->e[i] = o->e[m];
        o->e[m] = t;
        i = m;
    }
}

/* 0, or -1 when out of memory. */
static inline int open_list_push(open_list *o, const open_entry *x)
{
    if (o->n == o->cap) {
        size_t cap = o->cap ? o->cap * 2 : 1024;
        if (cap > SIZE_MAX / sizeof *o->e)
            return -1;
        open_entry *p = realloc(o->e, cap * sizeof *p);
        if (!p)
            return -1;
        o->e = p;
        o->cap = cap;
    }
    size_t i = o->n++;
    o->e[i] = *x;
    while (i > 0) {
        size_t up = (i - 1) / 2;
        if (!open_list_less(&o->e[i], &o->e[up]))
            break;
        open_entry t = o->e[i];
        o->e[i] = o->e[up];
        o->e[up] = t;
        i = up;
    }
    return 0;
}

/* The least entry (n > 0). */
static inline open_entry open_list_pop(open_list *o)
{
    open_entry top = o->e[0];
    o->e[0] = o->e[--o->n];
    open_list_sift_down(o, 0);
    return top;
}

/* Restore the heap order after the entries were rewritten in place. */
static inline void open_list_heapify(open_list *o)
{
    for (size_t i = o->n / 2; i-- > 0;)
        open_list_sift_down(o, i);
}

static inline void open_list_free(open_list *o)
{
    free(o->e);
    o->e = NULL;
    o->n = o->cap = 0;
}

#endif
