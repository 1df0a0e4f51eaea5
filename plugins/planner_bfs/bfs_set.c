/* The bfs planner's key set: see bfs_set.h. */
#include "bfs_set.h"

#include <stdlib.h>
#include <string.h>

#define BFS_SET_FIRST_KEYS 1024u

/* FNV-1a over the key bytes, then a final mix so that the low bits (the
 * slot) depend on every byte. */
static uint64_t bfs_set_hash(const void *key, size_t n)
{
    const unsigned char *p = key;
    uint64_t h = 14695981039346656037ull;
    for (size_t i = 0; i < n; i++)
        h = (h ^ p[i]) * 1099511628211ull;
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    return h;
}

static const unsigned char *bfs_set_key(const bfs_set *set, uint32_t index)
{
    return set->keys + (size_t)index * set->key_size;
}

static uint32_t *bfs_set_new_table(size_t n_slots)
{
    if (n_slots > SIZE_MAX / sizeof(uint32_t))
        return NULL;
    uint32_t *t = malloc(n_slots * sizeof *t);
    if (t)
        memset(t, 0xff, n_slots * sizeof *t); /* every slot BFS_NONE */
    return t;
}

int bfs_set_init(bfs_set *set, size_t key_size)
{
    memset(set, 0, sizeof *set);
    set->key_size = key_size;
    /* malloc(0) may return NULL; an arena of at least one byte avoids it. */
    size_t per = key_size ? key_size : 1;
    if (per > SIZE_MAX / BFS_SET_FIRST_KEYS)
        return -1;
    set->keys = malloc(per * BFS_SET_FIRST_KEYS);
    set->slot = bfs_set_new_table(2 * BFS_SET_FIRST_KEYS);
    if (!set->keys || !set->slot) {
        bfs_set_free(set);
        return -1;
    }
    set->key_cap = BFS_SET_FIRST_KEYS;
    set->n_slots = 2 * BFS_SET_FIRST_KEYS;
    return 0;
}

void bfs_set_free(bfs_set *set)
{
    free(set->keys);
    free(set->slot);
    memset(set, 0, sizeof *set);
}

static int bfs_set_grow_keys(bfs_set *set)
{
    size_t per = set->key_size ? set->key_size : 1;
    if (set->key_cap > SIZE_MAX / 2 / per)
        return -1;
    size_t cap = set->key_cap * 2;
    unsigned char *k = realloc(set->keys, cap * per);
    if (!k)
        return -1;
    set->keys = k;
    set->key_cap = cap;
    return 0;
}

static int bfs_set_grow_table(bfs_set *set)
{
    if (set->n_slots > SIZE_MAX / 2)
        return -1;
    size_t n = set->n_slots * 2;
    uint32_t *t = bfs_set_new_table(n);
    if (!t)
        return -1;
    for (size_t i = 0; i < set->count; i++) {
        size_t j = (size_t)bfs_set_hash(bfs_set_key(set, (uint32_t)i), set->key_size) & (n - 1);
        while (t[j] != BFS_NONE)
            j = (j + 1) & (n - 1);
        t[j] = (uint32_t)i;
    }
    free(set->slot);
    set->slot = t;
    set->n_slots = n;
    return 0;
}

int bfs_set_reserve(bfs_set *set)
{
    if (set->count >= BFS_SET_MAX)
        return -1;
    if (set->count + 1 > set->key_cap && bfs_set_grow_keys(set) != 0)
        return -1;
    /* At most half full keeps linear probes short. */
    if (2 * (set->count + 1) > set->n_slots && bfs_set_grow_table(set) != 0)
        return -1;
    return 0;
}

uint32_t bfs_set_find(const bfs_set *set, const void *key, size_t *slot)
{
    size_t mask = set->n_slots - 1;
    size_t j = (size_t)bfs_set_hash(key, set->key_size) & mask;
    for (;; j = (j + 1) & mask) {
        uint32_t i = set->slot[j];
        if (i == BFS_NONE)
            break;
        if (set->key_size == 0 || memcmp(bfs_set_key(set, i), key, set->key_size) == 0) {
            *slot = j;
            return i;
        }
    }
    *slot = j;
    return BFS_NONE;
}

uint32_t bfs_set_put(bfs_set *set, size_t slot, const void *key)
{
    uint32_t i = (uint32_t)set->count++;
    if (set->key_size)
        memcpy(set->keys + (size_t)i * set->key_size, key, set->key_size);
    set->slot[slot] = i;
    return i;
}
