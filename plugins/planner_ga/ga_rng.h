/* The GA's one random stream: xoshiro256** seeded through splitmix64.
 * Header-only and self-contained, so a run is a function of the seed on every
 * machine (rand() is neither portable nor reentrant). */
#ifndef PLANNER_GA_RNG_H
#define PLANNER_GA_RNG_H

#include <stdint.h>

typedef struct ga_rng {
    uint64_t s[4];
} ga_rng;

static inline uint64_t ga_splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* splitmix64 spreads any seed (0 included) over the whole state, which
 * xoshiro needs to be nonzero. */
static inline void ga_rng_seed(ga_rng *r, uint64_t seed)
{
    for (int i = 0; i < 4; i++)
        r->s[i] = ga_splitmix64(&seed);
}

static inline uint64_t ga_rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

static inline uint64_t ga_rng_next(ga_rng *r)
{
    uint64_t *s = r->s;
    uint64_t out = ga_rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = ga_rotl(s[3], 45);
    return out;
}

/* Uniform in [0, 1). */
static inline double ga_rng_unit(ga_rng *r)
{
    return (double)(ga_rng_next(r) >> 11) * 0x1.0p-53;
}

/* Uniform in [0, n), n > 0; rejection keeps small n unbiased. */
static inline uint64_t ga_rng_below(ga_rng *r, uint64_t n)
{
    uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    uint64_t x;
    do
        x = ga_rng_next(r);
    while (x >= limit);
    return x % n;
}

/* Uniform in [lo, hi], lo <= hi. */
static inline uint64_t ga_rng_range(ga_rng *r, uint64_t lo, uint64_t hi)
{
    return lo + ga_rng_below(r, hi - lo + 1);
}

#endif
