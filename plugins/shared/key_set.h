/* A growing set of fixed-size keys for the complete planners' duplicate
 * detection (bfs, astar), header-only: plugins link nothing shared (-z defs),
 * so each one that includes it gets its own static copy.
 *
 * Keys live in one arena, in insertion order, so a key's index is the number
 * of keys added before it: a planner uses that index as the state's node
 * number. The table is open addressing with linear probing over 32-bit key
 * indices, kept at most half full. */
#ifndef AMPLAN_PLUGINS_KEY_SET_H
#define AMPLAN_PLUGINS_KEY_SET_H

#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define KEY_SET_NONE UINT32_MAX /* an empty slot; also "no such key" */
#define KEY_SET_MAX (UINT32_MAX - 1u) /* indices fit in 32 bits, KEY_SET_NONE excluded */

typedef struct key_set {
    size_t key_size;
    size_t count;     /* keys held */
    size_t key_cap;   /* keys the arena can hold */
    unsigned char *keys;
    size_t n_slots;   /* a power of two */
    uint32_t *slot;
} key_set;

/* Returns 0, or -1 when out of memory (or when a size would overflow). */
static inline int key_set_init(key_set *set, size_t key_size);
static inline void key_set_free(key_set *set); /* leaves an empty set; init() again to reuse */

/* Make room for one more key (table and arena grow geometrically); 0 or -1. */
static inline int key_set_reserve(key_set *set);

/* The index of key, or KEY_SET_NONE; *slot receives the slot where put() would
 * place it. Valid until the next reserve(). */
static inline uint32_t key_set_find(const key_set *set, const void *key, size_t *slot);

/* Add key (absent, with room reserved) at the slot find() gave; returns its
 * index, which equals the count before the call. */
static inline uint32_t key_set_put(key_set *set, size_t slot, const void *key);


#define KEY_SET_FIRST_KEYS 1024u

/* FNV-1a over the key bytes, then a final mix so that the low bits (the
 * slot) depend on every byte. */
static inline uint64_t key_set_hash(const void *key, size_t n)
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

static const unsigned char *key_set_key(const key_set *set, uint32_t index)
{
    return set->keys + (size_t)index * set->key_size;
}

static uint32_t *key_set_new_table(size_t n_slots)
{
    if (n_slots > SIZE_MAX / sizeof(uint32_t))
        return NULL;
    uint32_t *t = malloc(n_slots * sizeof *t);
    if (t)
        memset(t, 0xff, n_slots * sizeof *t); /* every slot KEY_SET_NONE */
    return t;
}

static inline int key_set_init(key_set *set, size_t key_size)
{
    memset(set, 0, sizeof *set);
    set->key_size = key_size;
    /* malloc(0) may return NULL; an arena of at least one byte avoids it. */
    size_t per = key_size ? key_size : 1;
    if (per > SIZE_MAX / KEY_SET_FIRST_KEYS)
        return -1;
    set->keys = malloc(per * KEY_SET_FIRST_KEYS);
    set->slot = key_set_new_table(2 * KEY_SET_FIRST_KEYS);
    if (!set->keys || !set->slot) {
        key_set_free(set);
        return -1;
    }
    set->key_cap = KEY_SET_FIRST_KEYS;
    set->n_slots = 2 * KEY_SET_FIRST_KEYS;
    return 0;
}

static inline void key_set_free(key_set *set)
{
    free(set->keys);
    free(set->slot);
    memset(set, 0, sizeof *set);
}

static inline int key_set_grow_keys(key_set *set)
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

static inline int key_set_grow_table(key_set *set)
{
    if (set->n_slots > SIZE_MAX / 2)
        return -1;
    size_t n = set->n_slots * 2;
    uint32_t *t = key_set_new_table(n);
    if (!t)
        return -1;
    for (size_t i = 0; i < set->count; i++) {
        size_t j = (size_t)key_set_hash(key_set_key(set, (uint32_t)i), set->key_size) & (n - 1);
        while (t[j] != KEY_SET_NONE)
            j = (j + 1) & (n - 1);
        t[j] = (uint32_t)i;
    }
    free(set->slot);
    set->slot = t;
    set->n_slots = n;
    return 0;
}

static inline int key_set_reserve(key_set *set)
{
    if (set->count >= KEY_SET_MAX)
        return -1;
    if (set->count + 1 > set->key_cap && key_set_grow_keys(set) != 0)
        return -1;
    /* At most half full keeps linear probes short. */
    if (2 * (set->count + 1) > set->n_slots && key_set_grow_table(set) != 0)
        return -1;
    return 0;
}

static inline uint32_t key_set_find(const key_set *set, const void *key, size_t *slot)
{
    size_t mask = set->n_slots - 1;
    size_t j = (size_t)key_set_hash(key, set->key_size) & mask;
    for (;; j = (j + 1) & mask) {
        uint32_t i = set->slot[j];
        if (i == KEY_SET_NONE)
            break;
        if (set->key_size == 0 || memcmp(key_set_key(set, i), key, set->key_size) == 0) {
            *slot = j;
            return i;
        }
    }
    *slot = j;
    return KEY_SET_NONE;
}

static inline uint32_t key_set_put(key_set *set, size_t slot, const void *key)
{
    uint32_t i = (uint32_t)set->count++;
    if (set->key_size)
        memcpy(set->keys + (size_t)i * set->key_size, key, set->key_size);
    set->slot[slot] = i;
    return i;
}

#endif
