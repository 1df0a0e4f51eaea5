/* A small fixed-seed PRNG (splitmix64) for tests and benchmarks: the same
 * seed gives the same numbers on every machine. Header-only. */
#ifndef AMPLAN_TEST_RNG_H
#define AMPLAN_TEST_RNG_H

#include <stdint.h>

static inline uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static inline double uniform(uint64_t *s, double lo, double hi)
{
    return lo + (hi - lo) * ((double)(splitmix64(s) >> 11) * 0x1.0p-53);
}

#endif
