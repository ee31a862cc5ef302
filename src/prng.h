/* PRNGs: PCG32 (O'Neill, "PCG: A Family of Simple Fast Space-Efficient
 * Statistically Good Algorithms", XSH-RR 64/32) for one-off draws and for
 * seeding, and the lane generator (gentrack_lanes, below) whose state lives
 * in the tracker and feeds the particle stages, so trackers never share a
 * sequence. */
#ifndef GENTRACK_PRNG_H
#define GENTRACK_PRNG_H

#include <stdint.h>

typedef struct gentrack_rng {
    uint64_t state;
    uint64_t inc; /* always odd */
} gentrack_rng;

/* Seeds a generator (the reference pcg32_srandom_r); the same (seed, stream)
 * gives the same sequence on every platform. Different streams give
 * independent sequences for one seed; as in the reference, the top bit of
 * stream is ignored. r == NULL is tolerated: seeding does nothing, u32 and
 * below return 0, and the float functions map a u32 of 0 as usual. */
void gentrack_rng_seed(gentrack_rng *r, uint64_t seed, uint64_t stream);

/* The 64-bit LCG multiplier of the PCG reference (pcg32_random_r). */
#define GENTRACK_PCG_MULT 6364136223846793005ull

/* Inline: cheap enough for one-off draws; the particle stages use the lane
 * generator below instead. */
static inline uint32_t gentrack_rng_u32(gentrack_rng *r)
{
    uint64_t old;
    uint32_t xorshifted, rot;

    if (r == 0)
        return 0u;
    old = r->state;
    /* | 1 keeps the full 2^64 period even if inc was overwritten with an even
     * value; it is a no-op for every seeded generator */
    r->state = old * GENTRACK_PCG_MULT + (r->inc | 1u);
    /* XSH-RR output function on the pre-step state */
    xorshifted = (uint32_t)(((old >> 18) ^ old) >> 27);
    rot = (uint32_t)(old >> 59);
    return (xorshifted >> rot) | (xorshifted << ((0u - rot) & 31u));
}

#if GENTRACK_TESTING /* only the tests call it */
/* Unbiased integer in [0, n); returns 0 when n == 0. */
uint32_t gentrack_rng_below(gentrack_rng *r, uint32_t n);
#endif

/* Float in [0, 1): the top 24 bits, so every value is exact in float32
 * (k * 2^-24 < 1). unit, uniform and symmetric consume exactly one u32 per
 * call whatever the arguments, so later draws do not depend on them. */
static inline float gentrack_rng_unit(gentrack_rng *r)
{
    return (float)(gentrack_rng_u32(r) >> 8) * 0x1p-24f;
}

#if GENTRACK_TESTING /* only the tests call it */
/* Float in [lo, hi). lo == hi returns lo; lo > hi is swapped; a non-finite
 * bound returns the other bound if it is finite, otherwise 0. The result is
 * clamped so it never reaches hi through rounding. */
float gentrack_rng_uniform(gentrack_rng *r, float lo, float hi);
#endif

#if GENTRACK_TESTING /* only the tests call it */
/* Float in (-a, a), the perturbation U of eq.1; a <= 0 or non-finite gives 0. */
float gentrack_rng_symmetric(gentrack_rng *r, float a);
#endif

/*
 * Lane generator for the particle stages: GENTRACK_RNG_LANES independent
 * xoshiro128+ generators (Blackman & Vigna) stepped together, so a block of
 * draws is a handful of 32-bit adds, shifts and xors per lane that the
 * compiler turns into SIMD on hosts and that a Cortex-M runs without the
 * 64-bit multiply PCG32 needs. Each output uses the top 24 bits of a lane's
 * sum (the low bits of xoshiro128+ are its weak ones). The lanes are seeded
 * from PCG32(seed, stream) and never all zero; one seed gives the same
 * sequence on every platform and in every build.
 */
#define GENTRACK_RNG_LANES 8u

typedef struct gentrack_lanes {
    uint32_t s[4][GENTRACK_RNG_LANES];
} gentrack_lanes;

/* Seeds every lane from PCG32(seed, stream). l == NULL is ignored. */
void gentrack_lanes_seed(gentrack_lanes *l, uint64_t seed, uint64_t stream);

/* n floats in [0, 1), multiples of 2^-24 (as gentrack_rng_unit). Steps the
 * lanes ceil(n / GENTRACK_RNG_LANES) times; lane j writes out[j], out[j + L],
 * ...; the draws of a last partial step beyond n are discarded. Cost: linear
 * in n. */
void gentrack_lanes_unit(gentrack_lanes *l, float *out, uint32_t n);

/* n floats in (-1, 1), odd multiples of 2^-24 (as gentrack_rng_symmetric
 * with a = 1), symmetric about 0; same stepping as gentrack_lanes_unit. */
void gentrack_lanes_symmetric(gentrack_lanes *l, float *out, uint32_t n);

#endif
