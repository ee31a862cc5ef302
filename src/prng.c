#include "prng.h"

#include <float.h>
#include <math.h>
#include <stddef.h>

static int finite_f(float x) { return fabsf(x) <= FLT_MAX; }

void gentrack_rng_seed(gentrack_rng *r, uint64_t seed, uint64_t stream)
{
    if (r == NULL)
        return;
    /* pcg32_srandom_r, step for step, so the reference test vectors apply */
    r->state = 0u;
    r->inc = (stream << 1) | 1u;
    (void)gentrack_rng_u32(r);
    r->state += seed;
    (void)gentrack_rng_u32(r);
}

uint32_t gentrack_rng_below(gentrack_rng *r, uint32_t n)
{
    uint64_t m;
    uint32_t low;

    if (n == 0u || r == NULL)
        return 0u; /* NULL would otherwise loop forever on u32() == 0 */
    /* Lemire's multiply-shift with rejection: unbiased, and the modulo is
     * only computed in the rare case the low word could be biased */
    m = (uint64_t)gentrack_rng_u32(r) * n;
    low = (uint32_t)m;
    if (low < n) {
        const uint32_t threshold = (uint32_t)(0u - n) % n; /* 2^32 mod n */
        while (low < threshold) {
            m = (uint64_t)gentrack_rng_u32(r) * n;
            low = (uint32_t)m;
        }
    }
    return (uint32_t)(m >> 32);
}

float gentrack_rng_uniform(gentrack_rng *r, float lo, float hi)
{
    /* draw first so every call consumes exactly one output */
    const float t = gentrack_rng_unit(r);
    float span, x;

    if (!finite_f(lo))
        return finite_f(hi) ? hi : 0.0f;
    if (!finite_f(hi))
        return lo;
    if (lo > hi) {
        x = lo;
        lo = hi;
        hi = x;
    }
    if (lo == hi)
        return lo;
    span = hi - lo;
    if (finite_f(span))
        x = lo + span * t; /* >= lo: a non-negative term is added */
    else
        x = lo * (1.0f - t) + hi * t; /* lo < 0 < hi here, so no overflow; 1 - t is exact */
    if (x < lo)
        x = lo;
    /* rounding can land on hi; the float just below hi is still >= lo */
    if (x >= hi)
        x = nextafterf(hi, lo);
    return x;
}

float gentrack_rng_symmetric(gentrack_rng *r, float a)
{
    const uint32_t k = gentrack_rng_u32(r) >> 8; /* one draw, whatever a is */
    /* odd multiples of 2^-24 in [-(1 - 2^-24), 1 - 2^-24]: exact in float and
     * symmetric about 0, so the perturbation has no bias */
    const float s = (float)((int32_t)(k << 1) - (int32_t)0xFFFFFF) * 0x1p-24f;
    float x;

    if (!(a > 0.0f) || !finite_f(a))
        return 0.0f;
    x = a * s;
    /* a * s rounds onto +-a only for subnormal a */
    if (x >= a)
        x = nextafterf(a, 0.0f);
    else if (x <= -a)
        x = -nextafterf(a, 0.0f);
    return x;
}
