#include "prng.h"

#include <float.h>
#include <math.h>
#include <stddef.h>

#include <string.h>

#include "state.h" /* GENTRACK_PARTICLE_KERNEL */

#if defined(__SSE2__) && !defined(GENTRACK_NO_SIMD)
#include <emmintrin.h>
#endif

#if GENTRACK_TESTING
static int finite_f(float x) { return fabsf(x) <= FLT_MAX; }
#endif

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

#if GENTRACK_TESTING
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
#endif

#if GENTRACK_TESTING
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
#endif

#if GENTRACK_TESTING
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
#endif

void gentrack_lanes_seed(gentrack_lanes *l, uint64_t seed, uint64_t stream)
{
    gentrack_rng r;
    uint32_t j, k;
    if (l == NULL)
        return;
    gentrack_rng_seed(&r, seed, stream);
    for (j = 0; j < GENTRACK_RNG_LANES; j++) {
        uint32_t any = 0;
        for (k = 0; k < 4; k++) {
            l->s[k][j] = gentrack_rng_u32(&r);
            any |= l->s[k][j];
        }
        if (any == 0)
            l->s[0][j] = 1u; /* xoshiro's one forbidden state */
    }
}

/* Steps every lane n / GENTRACK_RNG_LANES times (n a multiple of it) and
 * writes each output's top 24 bits k as a float, lane j's at out[i + j]:
 * k * 2^-24 in [0, 1), or with sym (2k - (2^24 - 1)) * 2^-24, an odd
 * multiple of 2^-24 in (-1, 1) (exact in float, symmetric about 0). With
 * SSE2 the eight lanes are two vectors per state word; otherwise plain
 * 32-bit code. Both compute the same integers and the same exact floats,
 * so results do not depend on the build. */
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(GENTRACK_NO_SIMD)
/* x86-64 with GCC or clang: the eight lanes as one 256-bit vector of each
 * state word (GCC vector extensions). The AVX2 clone does a step in one
 * instruction per operation, the baseline one in two SSE2 instructions. */
typedef uint32_t lanes_u32 __attribute__((vector_size(32)));
typedef int32_t lanes_i32 __attribute__((vector_size(32)));
typedef float lanes_f32 __attribute__((vector_size(32)));

GENTRACK_PARTICLE_KERNEL static void lanes_fill(gentrack_lanes *l, float *out, uint32_t n, int sym)
{
    lanes_u32 a, b, c, d;
    uint32_t i;
    memcpy(&a, l->s[0], sizeof(a));
    memcpy(&b, l->s[1], sizeof(b));
    memcpy(&c, l->s[2], sizeof(c));
    memcpy(&d, l->s[3], sizeof(d));
    for (i = 0; i < n; i += GENTRACK_RNG_LANES) {
        const lanes_u32 t = b << 9;
        lanes_i32 k = (lanes_i32)((a + d) >> 8);
        lanes_f32 f;
        if (sym)
            k = (k << 1) - 0xFFFFFF;
        f = __builtin_convertvector(k, lanes_f32) * 0x1p-24f;
        memcpy(&out[i], &f, sizeof(f));
        c ^= a;
        d ^= b;
        b ^= c;
        a ^= d;
        c ^= t;
        d = (d << 11) | (d >> 21);
    }
    memcpy(l->s[0], &a, sizeof(a));
    memcpy(l->s[1], &b, sizeof(b));
    memcpy(l->s[2], &c, sizeof(c));
    memcpy(l->s[3], &d, sizeof(d));
}
#elif defined(__SSE2__) && !defined(GENTRACK_NO_SIMD)
static __m128i lanes_out(__m128i sum, int sym)
{
    const __m128i k = _mm_srli_epi32(sum, 8);
    return sym ? _mm_sub_epi32(_mm_slli_epi32(k, 1), _mm_set1_epi32(0xFFFFFF)) : k;
}

static void lanes_fill(gentrack_lanes *l, float *out, uint32_t n, int sym)
{
    __m128i a0 = _mm_loadu_si128((const __m128i *)&l->s[0][0]), a1 = _mm_loadu_si128((const __m128i *)&l->s[0][4]);
    __m128i b0 = _mm_loadu_si128((const __m128i *)&l->s[1][0]), b1 = _mm_loadu_si128((const __m128i *)&l->s[1][4]);
    __m128i c0 = _mm_loadu_si128((const __m128i *)&l->s[2][0]), c1 = _mm_loadu_si128((const __m128i *)&l->s[2][4]);
    __m128i d0 = _mm_loadu_si128((const __m128i *)&l->s[3][0]), d1 = _mm_loadu_si128((const __m128i *)&l->s[3][4]);
    const __m128 scale = _mm_set1_ps(0x1p-24f);
    uint32_t i;
    for (i = 0; i < n; i += GENTRACK_RNG_LANES) {
        const __m128i r0 = lanes_out(_mm_add_epi32(a0, d0), sym), r1 = lanes_out(_mm_add_epi32(a1, d1), sym);
        const __m128i t0 = _mm_slli_epi32(b0, 9), t1 = _mm_slli_epi32(b1, 9);
        c0 = _mm_xor_si128(c0, a0);
        c1 = _mm_xor_si128(c1, a1);
        d0 = _mm_xor_si128(d0, b0);
        d1 = _mm_xor_si128(d1, b1);
        b0 = _mm_xor_si128(b0, c0);
        b1 = _mm_xor_si128(b1, c1);
        a0 = _mm_xor_si128(a0, d0);
        a1 = _mm_xor_si128(a1, d1);
        c0 = _mm_xor_si128(c0, t0);
        c1 = _mm_xor_si128(c1, t1);
        d0 = _mm_or_si128(_mm_slli_epi32(d0, 11), _mm_srli_epi32(d0, 21));
        d1 = _mm_or_si128(_mm_slli_epi32(d1, 11), _mm_srli_epi32(d1, 21));
        _mm_storeu_ps(&out[i], _mm_mul_ps(_mm_cvtepi32_ps(r0), scale));
        _mm_storeu_ps(&out[i + 4], _mm_mul_ps(_mm_cvtepi32_ps(r1), scale));
    }
    _mm_storeu_si128((__m128i *)&l->s[0][0], a0);
    _mm_storeu_si128((__m128i *)&l->s[0][4], a1);
    _mm_storeu_si128((__m128i *)&l->s[1][0], b0);
    _mm_storeu_si128((__m128i *)&l->s[1][4], b1);
    _mm_storeu_si128((__m128i *)&l->s[2][0], c0);
    _mm_storeu_si128((__m128i *)&l->s[2][4], c1);
    _mm_storeu_si128((__m128i *)&l->s[3][0], d0);
    _mm_storeu_si128((__m128i *)&l->s[3][4], d1);
}
#else
static void lanes_fill(gentrack_lanes *l, float *out, uint32_t n, int sym)
{
    uint32_t i, j;
    for (i = 0; i < n; i += GENTRACK_RNG_LANES) {
        for (j = 0; j < GENTRACK_RNG_LANES; j++) {
            const uint32_t a = l->s[0][j], b = l->s[1][j], c = l->s[2][j] ^ a, d = l->s[3][j] ^ b;
            const int32_t k = (int32_t)((a + l->s[3][j]) >> 8);
            out[i + j] = (float)(sym ? 2 * k - (int32_t)0xFFFFFF : k) * 0x1p-24f;
            l->s[0][j] = a ^ d;
            l->s[1][j] = b ^ c;
            l->s[2][j] = c ^ (b << 9);
            l->s[3][j] = (d << 11) | (d >> 21);
        }
    }
}
#endif

/* n draws: whole steps straight into out, a last partial one through a
 * buffer (its extra draws are discarded). */
static void lanes_draw(gentrack_lanes *l, float *out, uint32_t n, int sym)
{
    const uint32_t whole = n / GENTRACK_RNG_LANES * GENTRACK_RNG_LANES;
    float tail[GENTRACK_RNG_LANES];
    uint32_t j;
    if (l == NULL)
        return;
    lanes_fill(l, out, whole, sym);
    if (whole == n)
        return;
    lanes_fill(l, tail, GENTRACK_RNG_LANES, sym);
    for (j = 0; whole + j < n; j++)
        out[whole + j] = tail[j];
}

void gentrack_lanes_unit(gentrack_lanes *l, float *out, uint32_t n)
{
    lanes_draw(l, out, n, 0);
}

void gentrack_lanes_symmetric(gentrack_lanes *l, float *out, uint32_t n)
{
    lanes_draw(l, out, n, 1);
}
