/* The astar planner's open list: a binary min-heap of entries, each a node
 * with the priority it was pushed with. Entries are never updated in place:
 * a node whose cost improves is pushed again, and the stale entry is known
 * by its g when popped (the planner checks). Ties are broken by the second
 * key, then by node number, so the order is a function of the search only. */
#ifndef PLANNER_ASTAR_OPEN_H
#define PLANNER_ASTAR_OPEN_H

#include <stddef.h>
#include <stdint.h>

typedef struct astar_entry {
    double key;   /* f = g + w * h; with objective peak, the path's peak */
    double tie;   /* h; with objective peak, g + h */
    uint32_t node;
    uint32_t g;   /* the node's g when pushed: stale if it has changed */
} astar_entry;

typedef struct astar_open {
    astar_entry *e;
    size_t n, cap;
} astar_open;

/* 0, or -1 when out of memory. */
int astar_open_push(astar_open *o, const astar_entry *x);
/* The least entry (n > 0). */
astar_entry astar_open_pop(astar_open *o);
/* Restore the heap order after the entries were rewritten in place. */
void astar_open_heapify(astar_open *o);
void astar_open_free(astar_open *o);

#endif
