/* The astar planner's open list: see astar_open.h. */
#include "astar_open.h"

#include <stdlib.h>

static int less(const astar_entry *a, const astar_entry *b)
{
    if (a->key != b->key)
        return a->key < b->key;
    if (a->tie != b->tie)
        return a->tie < b->tie;
    return a->node < b->node;
}

static void sift_down(astar_open *o, size_t i)
{
    for (;;) {
        size_t l = 2 * i + 1, r = l + 1, m = i;
        if (l < o->n && less(&o->e[l], &o->e[m]))
            m = l;
        if (r < o->n && less(&o->e[r], &o->e[m]))
            m = r;
        if (m == i)
            return;
        astar_entry t = o->e[i];
        o->e[i] = o->e[m];
        o->e[m] = t;
        i = m;
    }
}

int astar_open_push(astar_open *o, const astar_entry *x)
{
    if (o->n == o->cap) {
        size_t cap = o->cap ? o->cap * 2 : 1024;
        if (cap > SIZE_MAX / sizeof *o->e)
            return -1;
        astar_entry *p = realloc(o->e, cap * sizeof *p);
        if (!p)
            return -1;
        o->e = p;
        o->cap = cap;
    }
    size_t i = o->n++;
    o->e[i] = *x;
    while (i > 0) {
        size_t up = (i - 1) / 2;
        if (!less(&o->e[i], &o->e[up]))
            break;
        astar_entry t = o->e[i];
        o->e[i] = o->e[up];
        o->e[up] = t;
        i = up;
    }
    return 0;
}

astar_entry astar_open_pop(astar_open *o)
{
    astar_entry top = o->e[0];
    o->e[0] = o->e[--o->n];
    sift_down(o, 0);
    return top;
}

void astar_open_heapify(astar_open *o)
{
    for (size_t i = o->n / 2; i-- > 0;)
        sift_down(o, i);
}

void astar_open_free(astar_open *o)
{
    free(o->e);
    o->e = NULL;
    o->n = o->cap = 0;
}
