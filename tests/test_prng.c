/* PCG32 and the lane generator: the reference test vectors, determinism, streams, unbiased bounded
 * integers, and the float mappings with their edge cases. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include <cmocka.h>

#include "test_util.h"

#include "prng.h"

/* The smallest subnormal float (FLT_TRUE_MIN is C11). */
#define SUBMIN 0x1p-149f



/* The generator advanced by exactly one u32 since *before was copied. */
static void assert_one_step(const gentrack_rng *r, gentrack_rng before)
{
    (void)gentrack_rng_u32(&before);
    assert_true(r->state == before.state);
    assert_true(r->inc == before.inc);
}

/* ---- the raw generator ------------------------------------------------------ */

/* pcg32-demo (pcg-c-basic) seeds with pcg32_srandom_r(&rng, 42u, 54u) and
 * prints these as its first six 32-bit outputs. */
static void test_reference_vector(void **state)
{
    static const uint32_t expect[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u,
                                      0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
    gentrack_rng r;
    size_t i;
    (void)state;

    gentrack_rng_seed(&r, 42u, 54u);
    for (i = 0; i < sizeof(expect) / sizeof(expect[0]); i++)
        assert_int_equal(gentrack_rng_u32(&r), expect[i]);
}

static void test_determinism_and_streams(void **state)
{
    gentrack_rng a, b, c, d;
    int i, same_stream = 0, same_seed = 0;
    (void)state;

    gentrack_rng_seed(&a, 2024u, 7u);
    gentrack_rng_seed(&b, 2024u, 7u);
    gentrack_rng_seed(&c, 2024u, 8u);
    gentrack_rng_seed(&d, 2025u, 7u);
    assert_true(a.inc & 1u);
    assert_true(c.inc & 1u);
    for (i = 0; i < 10000; i++) {
        const uint32_t x = gentrack_rng_u32(&a);
        assert_int_equal(x, gentrack_rng_u32(&b));
        same_stream += x == gentrack_rng_u32(&c);
        same_seed += x == gentrack_rng_u32(&d);
    }
    /* unrelated sequences agree by chance about 10000 / 2^32 times */
    assert_true(same_stream <= 1);
    assert_true(same_seed <= 1);

    /* re-seeding restarts the sequence */
    gentrack_rng_seed(&a, 2024u, 7u);
    gentrack_rng_seed(&b, 2024u, 7u);
    (void)gentrack_rng_u32(&b);
    gentrack_rng_seed(&b, 2024u, 7u);
    for (i = 0; i < 100; i++)
        assert_int_equal(gentrack_rng_u32(&a), gentrack_rng_u32(&b));

    /* every stream has an odd increment; the top bit of stream is dropped,
     * as in the reference */
    gentrack_rng_seed(&a, 1u, 0u);
    assert_true(a.inc & 1u);
    gentrack_rng_seed(&a, 1u, UINT64_MAX);
    assert_true(a.inc & 1u);
    gentrack_rng_seed(&b, 1u, UINT64_MAX >> 1);
    assert_true(a.state == b.state && a.inc == b.inc);
}

/* ---- bounded integers ------------------------------------------------------- */

static void test_below_edges(void **state)
{
    static const uint32_t ns[] = {2u, 3u, 7u, 1000u, 0x80000001u, 0xC0000000u, UINT32_MAX};
    gentrack_rng r;
    size_t k;
    int i;
    (void)state;

    gentrack_rng_seed(&r, 5u, 1u);
    for (i = 0; i < 1000; i++) {
        assert_int_equal(gentrack_rng_below(&r, 0u), 0);
        assert_int_equal(gentrack_rng_below(&r, 1u), 0);
    }
    for (k = 0; k < sizeof(ns) / sizeof(ns[0]); k++) {
        uint32_t lo = UINT32_MAX, hi = 0;
        for (i = 0; i < 20000; i++) {
            const uint32_t x = gentrack_rng_below(&r, ns[k]);
            assert_true(x < ns[k]);
            lo = x < lo ? x : lo;
            hi = x > hi ? x : hi;
        }
        /* both ends of the range are reached (loosely: within 1/1000) */
        assert_true(lo <= ns[k] / 1000u);
        assert_true(hi >= ns[k] - 1u - ns[k] / 1000u);
    }
}

/* Chi-square over n = 10 and n = 7 on a fixed seed; 9 and 6 degrees of
 * freedom have p < 1e-5 beyond 40 and 34. */
static void test_below_uniform(void **state)
{
    gentrack_rng r;
    uint32_t n;
    (void)state;

    gentrack_rng_seed(&r, 42u, 54u);
    for (n = 7; n <= 10; n += 3) {
        long count[10] = {0};
        const long draws = 100000;
        double chi2 = 0.0;
        uint32_t k;
        long i;
        for (i = 0; i < draws; i++)
            count[gentrack_rng_below(&r, n)]++;
        for (k = 0; k < n; k++) {
            const double e = (double)draws / n, dlt = (double)count[k] - e;
            chi2 += dlt * dlt / e;
        }
        assert_true(chi2 < (n == 10 ? 40.0 : 34.0));
    }
}

/* n = 3 * 2^30 makes the two usual biased shortcuts visible: u32 % n gives
 * values below 2^30 half the time instead of a third, and an unrejected
 * multiply-shift gives multiples of 3 half the time instead of a third. */
static void test_below_unbiased(void **state)
{
    const uint32_t n = 0xC0000000u;
    const long draws = 200000;
    long low = 0, mult3 = 0, i;
    gentrack_rng r;
    (void)state;

    gentrack_rng_seed(&r, 7u, 3u);
    for (i = 0; i < draws; i++) {
        const uint32_t x = gentrack_rng_below(&r, n);
        assert_true(x < n);
        low += x < 0x40000000u;
        mult3 += x % 3u == 0u;
    }
    assert_near((double)low / draws, 1.0 / 3.0, 0.01);
    assert_near((double)mult3 / draws, 1.0 / 3.0, 0.01);
}

/* ---- floats -------------------------------------------------------------- */

static void test_unit(void **state)
{
    gentrack_rng r, twin;
    double sum = 0.0, sum2 = 0.0;
    float lo = 1.0f, hi = 0.0f;
    const long draws = 1000000;
    long i;
    (void)state;

    gentrack_rng_seed(&r, 99u, 0u);
    for (i = 0; i < draws; i++) {
        const float x = gentrack_rng_unit(&r);
        const float scaled = x * 16777216.0f;
        assert_true(x >= 0.0f && x < 1.0f);
        assert_true(scaled == floorf(scaled)); /* a multiple of 2^-24 */
        sum += x;
        sum2 += (double)x * x;
        lo = x < lo ? x : lo;
        hi = x > hi ? x : hi;
    }
    /* mean 1/2 and variance 1/12; the standard error of the mean is 3e-4 */
    assert_near(sum / draws, 0.5, 0.002);
    assert_near(sum2 / draws - (sum / draws) * (sum / draws), 1.0 / 12.0, 0.002);
    assert_true(lo < 1e-5f && hi > 1.0f - 1e-5f);

    /* the top 24 bits of the next u32, one draw per call */
    gentrack_rng_seed(&r, 123u, 4u);
    twin = r;
    for (i = 0; i < 1000; i++) {
        const uint32_t u = gentrack_rng_u32(&twin);
        gentrack_rng before = r;
        assert_feq(gentrack_rng_unit(&r), (float)((double)(u >> 8) / 16777216.0));
        assert_one_step(&r, before);
    }
}

static void check_uniform_range(gentrack_rng *r, float lo, float hi, long draws)
{
    double sum = 0.0;
    long i;
    for (i = 0; i < draws; i++) {
        const float x = gentrack_rng_uniform(r, lo, hi);
        assert_true(x >= lo && x < hi);
        sum += x;
    }
    /* the mean of a uniform [lo, hi) is the midpoint, checked at 1% of the width */
    assert_near(sum / draws, 0.5 * (double)lo + 0.5 * (double)hi,
                0.01 * ((double)hi - (double)lo));
}

static void test_uniform(void **state)
{
    gentrack_rng r, before;
    float x;
    int i, seen_neg = 0, seen_pos = 0;
    (void)state;

    gentrack_rng_seed(&r, 31337u, 2u);
    check_uniform_range(&r, 0.0f, 1.0f, 100000);
    check_uniform_range(&r, -3.0f, 5.0f, 100000);
    check_uniform_range(&r, 1e6f, 1e6f + 1.0f, 100000);
    check_uniform_range(&r, -1e30f, -1e29f, 100000);
    /* the width overflows float */
    check_uniform_range(&r, -FLT_MAX, FLT_MAX, 100000);
    for (i = 0; i < 1000; i++) {
        x = gentrack_rng_uniform(&r, -FLT_MAX, FLT_MAX);
        seen_neg += x < -1e37f;
        seen_pos += x > 1e37f;
    }
    assert_true(seen_neg > 400 && seen_pos > 400);

    /* swapped bounds: the same distribution on [2, 5) */
    {
        double sum = 0.0;
        for (i = 0; i < 10000; i++) {
            x = gentrack_rng_uniform(&r, 5.0f, 2.0f);
            assert_true(x >= 2.0f && x < 5.0f);
            sum += x;
        }
        assert_near(sum / 10000.0, 3.5, 0.05);
    }
    /* lo == hi */
    for (i = 0; i < 100; i++) {
        assert_feq(gentrack_rng_uniform(&r, 2.5f, 2.5f), 2.5f);
        assert_feq(gentrack_rng_uniform(&r, -FLT_MAX, -FLT_MAX), -FLT_MAX);
        assert_feq(gentrack_rng_uniform(&r, 0.0f, -0.0f), 0.0f);
    }
    /* non-finite bounds */
    assert_feq(gentrack_rng_uniform(&r, NAN, 3.0f), 3.0f);
    assert_feq(gentrack_rng_uniform(&r, 3.0f, NAN), 3.0f);
    assert_feq(gentrack_rng_uniform(&r, INFINITY, 3.0f), 3.0f);
    assert_feq(gentrack_rng_uniform(&r, -INFINITY, 3.0f), 3.0f);
    assert_feq(gentrack_rng_uniform(&r, 3.0f, INFINITY), 3.0f);
    assert_feq(gentrack_rng_uniform(&r, 3.0f, -INFINITY), 3.0f);
    assert_feq(gentrack_rng_uniform(&r, NAN, NAN), 0.0f);
    assert_feq(gentrack_rng_uniform(&r, -INFINITY, INFINITY), 0.0f);
    assert_feq(gentrack_rng_uniform(&r, INFINITY, INFINITY), 0.0f);
    assert_feq(gentrack_rng_uniform(&r, NAN, -INFINITY), 0.0f);

    /* one draw per call, whatever the bounds */
    before = r;
    (void)gentrack_rng_uniform(&r, NAN, NAN);
    assert_one_step(&r, before);
    before = r;
    (void)gentrack_rng_uniform(&r, 1.0f, 1.0f);
    assert_one_step(&r, before);
    before = r;
    (void)gentrack_rng_uniform(&r, 1.0f, 2.0f);
    assert_one_step(&r, before);
}

/* Ranges one or a few floats wide, where lo + (hi - lo) * t rounds to hi for
 * about half of all t: the result must still be below hi. */
static void test_uniform_never_hi(void **state)
{
    const float one_up = nextafterf(1.0f, 2.0f);
    gentrack_rng r;
    int i, k;
    (void)state;

    gentrack_rng_seed(&r, 8u, 8u);
    for (i = 0; i < 20000; i++) {
        assert_feq(gentrack_rng_uniform(&r, 1.0f, one_up), 1.0f);
        assert_feq(gentrack_rng_uniform(&r, one_up, 1.0f), 1.0f);
        assert_feq(gentrack_rng_uniform(&r, -1.0f, nextafterf(-1.0f, 0.0f)), -1.0f);
        assert_feq(gentrack_rng_uniform(&r, 0.0f, SUBMIN), 0.0f);
        assert_feq(gentrack_rng_uniform(&r, nextafterf(FLT_MAX, 0.0f), FLT_MAX),
                   nextafterf(FLT_MAX, 0.0f));
        assert_feq(gentrack_rng_uniform(&r, 16777216.0f, 16777218.0f), 16777216.0f);
    }
    /* four floats wide: [1, 1 + 4 ulp) holds exactly four values, all hit
     * (rounding to nearest gives the ends 1/8 and 3/8 of the draws) */
    {
        const float ulp = one_up - 1.0f;
        int hits[4] = {0, 0, 0, 0};
        for (i = 0; i < 20000; i++) {
            const float x = gentrack_rng_uniform(&r, 1.0f, 1.0f + 4.0f * ulp);
            k = (int)((x - 1.0f) / ulp);
            assert_true(x >= 1.0f && k >= 0 && k < 4 && x == 1.0f + (float)k * ulp);
            hits[k]++;
        }
        for (k = 0; k < 4; k++)
            assert_true(hits[k] > 1500);
    }
}

static void test_symmetric(void **state)
{
    static const float as[] = {1.0f, 3.5f, 1e-30f, FLT_MIN, SUBMIN, 3.0f * SUBMIN,
                               1e30f, FLT_MAX};
    gentrack_rng r, before;
    size_t k;
    int i;
    (void)state;

    gentrack_rng_seed(&r, 77u, 1u);
    for (k = 0; k < sizeof(as) / sizeof(as[0]); k++) {
        const float a = as[k];
        double sum = 0.0;
        int neg = 0, pos = 0;
        for (i = 0; i < 100000; i++) {
            const float x = gentrack_rng_symmetric(&r, a);
            assert_true(x > -a && x < a);
            sum += (double)x / a;
            neg += x < 0.0f;
            pos += x > 0.0f;
        }
        if (a >= FLT_MIN) {
            /* uniform on (-a, a): mean 0, both signs about equally often */
            assert_near(sum / 100000.0, 0.0, 0.01);
            assert_true(neg > 48000 && pos > 48000);
        }
    }
    /* the largest magnitudes reach close to a */
    {
        float m = 0.0f;
        for (i = 0; i < 100000; i++) {
            const float x = fabsf(gentrack_rng_symmetric(&r, 2.0f));
            m = x > m ? x : m;
        }
        assert_true(m > 1.999f && m < 2.0f);
    }
    assert_feq(gentrack_rng_symmetric(&r, 0.0f), 0.0f);
    assert_feq(gentrack_rng_symmetric(&r, -0.0f), 0.0f);
    assert_feq(gentrack_rng_symmetric(&r, -1.0f), 0.0f);
    assert_feq(gentrack_rng_symmetric(&r, -FLT_MAX), 0.0f);
    assert_feq(gentrack_rng_symmetric(&r, NAN), 0.0f);
    assert_feq(gentrack_rng_symmetric(&r, INFINITY), 0.0f);
    assert_feq(gentrack_rng_symmetric(&r, -INFINITY), 0.0f);
    /* one draw per call, including the degenerate ones */
    before = r;
    (void)gentrack_rng_symmetric(&r, NAN);
    assert_one_step(&r, before);
    before = r;
    (void)gentrack_rng_symmetric(&r, 1.0f);
    assert_one_step(&r, before);
}

static void test_null(void **state)
{
    float x;
    (void)state;

    gentrack_rng_seed(NULL, 1u, 2u);
    assert_int_equal(gentrack_rng_u32(NULL), 0);
    assert_int_equal(gentrack_rng_below(NULL, 10u), 0);
    assert_int_equal(gentrack_rng_below(NULL, 0u), 0);
    assert_feq(gentrack_rng_unit(NULL), 0.0f);
    assert_feq(gentrack_rng_uniform(NULL, 2.0f, 3.0f), 2.0f);
    assert_feq(gentrack_rng_uniform(NULL, NAN, 3.0f), 3.0f);
    x = gentrack_rng_symmetric(NULL, 1.0f);
    assert_true(x > -1.0f && x < 1.0f);
    assert_feq(gentrack_rng_symmetric(NULL, NAN), 0.0f);
}

/* ---- the lane generator ----------------------------------------------------- */

/* xoshiro128+ as published (Blackman & Vigna, xoshiro128plus.c), one lane. */
static uint32_t ref_xoshiro128p(uint32_t s[4])
{
    const uint32_t result = s[0] + s[3], t = s[1] << 9;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = (s[3] << 11) | (s[3] >> 21);
    return result;
}

/* Every lane follows the published algorithm from its seeded state, and the
 * floats are the documented maps of its top 24 bits, whatever the build
 * (SIMD or not). n = 37 covers whole steps and a discarded partial one. */
static void test_lanes_reference(void **state)
{
    gentrack_lanes l, copy;
    uint32_t ref[GENTRACK_RNG_LANES][4], j, k, i;
    float u[37], v[37];
    (void)state;
    gentrack_lanes_seed(&l, 2026u, 5u);
    copy = l;
    for (j = 0; j < GENTRACK_RNG_LANES; j++)
        for (k = 0; k < 4; k++)
            ref[j][k] = l.s[k][j];
    gentrack_lanes_unit(&l, u, 37);
    gentrack_lanes_symmetric(&l, v, 37);
    /* unit: steps 0..4 (the last one's lanes 5..7 discarded) */
    for (i = 0; i < 5u * GENTRACK_RNG_LANES; i++) {
        const uint32_t x = ref_xoshiro128p(ref[i % GENTRACK_RNG_LANES]) >> 8;
        if (i < 37)
            assert_feq(u[i], (float)x * 0x1p-24f);
    }
    for (i = 0; i < 5u * GENTRACK_RNG_LANES; i++) {
        const int32_t x = (int32_t)(ref_xoshiro128p(ref[i % GENTRACK_RNG_LANES]) >> 8);
        if (i < 37)
            assert_feq(v[i], (float)(2 * x - 0xFFFFFF) * 0x1p-24f);
    }
    for (j = 0; j < GENTRACK_RNG_LANES; j++)
        for (k = 0; k < 4; k++)
            assert_int_equal(l.s[k][j], ref[j][k]);
    /* the same seed gives the same draws; another seed or stream does not */
    gentrack_lanes_unit(&copy, v, 37);
    assert_memory_equal(u, v, sizeof(u));
    gentrack_lanes_seed(&copy, 2026u, 6u);
    gentrack_lanes_unit(&copy, v, 37);
    assert_true(memcmp(u, v, sizeof(u)) != 0);
}

/* Range, the odd-multiple grid and symmetry of the maps over many draws;
 * the lanes are never all zero after seeding. */
static void test_lanes_ranges(void **state)
{
    gentrack_lanes l;
    static float u[4096], v[4096];
    double su = 0.0, sv = 0.0;
    uint32_t i, j, k, seed;
    (void)state;
    for (seed = 0; seed < 64; seed++) {
        gentrack_lanes_seed(&l, seed, seed * 3u);
        for (j = 0; j < GENTRACK_RNG_LANES; j++) {
            uint32_t any = 0;
            for (k = 0; k < 4; k++)
                any |= l.s[k][j];
            assert_true(any != 0);
        }
    }
    gentrack_lanes_seed(&l, 1u, 0u);
    gentrack_lanes_unit(&l, u, 4096);
    gentrack_lanes_symmetric(&l, v, 4096);
    for (i = 0; i < 4096; i++) {
        const float odd = v[i] * 0x1p24f;
        assert_true(u[i] >= 0.0f && u[i] < 1.0f);
        assert_feq(u[i] * 0x1p24f, floorf(u[i] * 0x1p24f));
        assert_true(v[i] > -1.0f && v[i] < 1.0f);
        assert_feq(odd, floorf(odd));
        assert_true(fmodf(fabsf(odd), 2.0f) == 1.0f);
        su += u[i];
        sv += v[i];
    }
    /* means of 4096 uniform draws: within 5 standard errors */
    assert_true(fabs(su / 4096.0 - 0.5) < 5.0 * 0.2887 / 64.0);
    assert_true(fabs(sv / 4096.0) < 5.0 * 0.5774 / 64.0);
    /* n = 0 draws nothing; NULL is ignored */
    {
        gentrack_lanes before = l;
        gentrack_lanes_unit(&l, u, 0);
        assert_memory_equal(&before, &l, sizeof(l));
        gentrack_lanes_seed(NULL, 1u, 1u);
        gentrack_lanes_unit(NULL, u, 8);
        gentrack_lanes_symmetric(NULL, u, 8);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_vector),
        cmocka_unit_test(test_determinism_and_streams),
        cmocka_unit_test(test_below_edges),
        cmocka_unit_test(test_below_uniform),
        cmocka_unit_test(test_below_unbiased),
        cmocka_unit_test(test_unit),
        cmocka_unit_test(test_uniform),
        cmocka_unit_test(test_uniform_never_hi),
        cmocka_unit_test(test_symmetric),
        cmocka_unit_test(test_null),
        cmocka_unit_test(test_lanes_reference),
        cmocka_unit_test(test_lanes_ranges),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
