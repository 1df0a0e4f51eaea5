/* A growing set of fixed-size keys for the bfs planner's duplicate detection.
 *
 * Keys live in one arena, in insertion order, so a key's index is the number
 * of keys added before it: the planner uses that index as the state's node
 * number. The table is open addressing with linear probing over 32-bit key
 * indices, kept at most half full. */
#ifndef PLANNER_BFS_SET_H
#define PLANNER_BFS_SET_H

#include <stddef.h>
#include <stdint.h>

#define BFS_NONE UINT32_MAX /* an empty slot; also "no such key" */
#define BFS_SET_MAX (UINT32_MAX - 1u) /* indices fit in 32 bits, BFS_NONE excluded */

typedef struct bfs_set {
    size_t key_size;
    size_t count;     /* keys held */
    size_t key_cap;   /* keys the arena can hold */
    unsigned char *keys;
    size_t n_slots;   /* a power of two */
    uint32_t *slot;
} bfs_set;

/* Returns 0, or -1 when out of memory (or when a size would overflow). */
int bfs_set_init(bfs_set *set, size_t key_size);
void bfs_set_free(bfs_set *set); /* leaves an empty set; init() again to reuse */

/* Make room for one more key (table and arena grow geometrically); 0 or -1. */
int bfs_set_reserve(bfs_set *set);

/* The index of key, or BFS_NONE; *slot receives the slot where put() would
 * place it. Valid until the next reserve(). */
uint32_t bfs_set_find(const bfs_set *set, const void *key, size_t *slot);

/* Add key (absent, with room reserved) at the slot find() gave; returns its
 * index, which equals the count before the call. */
uint32_t bfs_set_put(bfs_set *set, size_t slot, const void *key);

#endif
