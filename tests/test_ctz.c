/* The portable count-trailing-zeros of src/grid.c (GENTRACK_PORTABLE_CTZ,
 * what a compiler without __builtin_ctz gets), tested directly: grid.c is
 * compiled into this test with the fallback forced, so its static ctz32()
 * is reachable. Every single-bit word, every bit under every lower bit
 * pattern of a few sizes, and random words (fixed seed) are compared with a
 * bit-by-bit reference and, with GCC or Clang, with __builtin_ctz (what the
 * library uses there). The grid suite itself also runs on this fallback:
 * test grid-portable-ctz in tests/meson.build. */
#define GENTRACK_PORTABLE_CTZ 1

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

/* the library's own grid.c, fallback path (this object replaces the archive's grid.o) */
#include "grid.c"

static uint32_t ref_ctz(uint32_t w)
{
    uint32_t n = 0;
    while (!(w & 1u)) {
        w >>= 1;
        n++;
    }
    return n;
}

static void check_one(uint32_t w)
{
    const uint32_t got = ctz32(w), want = ref_ctz(w);
    if (got != want) {
        print_error("ctz32(0x%08lx) = %lu, expected %lu\n", (unsigned long)w, (unsigned long)got,
                    (unsigned long)want);
        fail();
    }
#if defined(__GNUC__)
    if (got != (uint32_t)__builtin_ctz((unsigned int)w)) {
        print_error("ctz32(0x%08lx) = %lu, __builtin_ctz says %d\n", (unsigned long)w, (unsigned long)got,
                    __builtin_ctz((unsigned int)w));
        fail();
    }
#endif
}

static void test_single_bits(void **state)
{
    uint32_t b;
    (void)state;
    for (b = 0; b < 32u; b++) {
        assert_int_equal(ctz32(UINT32_C(1) << b), b);
        check_one(UINT32_C(1) << b);
        /* every bit above set too: only the lowest counts */
        check_one(ALL_ONES << b);
    }
}

/* Bit b set, the bits above it any of a set of patterns: the bits above
 * the lowest one must not matter. */
static void test_upper_bits_ignored(void **state)
{
    static const uint32_t above[] = {0u, 1u, 0x5u, 0xAu, 0xFFu, 0x8001u, 0x12345678u, 0xDEADBEEFu,
                                     0x55555555u, 0xAAAAAAAAu, 0xFFFFFFFFu};
    uint32_t b, i;
    (void)state;
    for (b = 0; b < 32u; b++)
        for (i = 0; i < sizeof(above) / sizeof(above[0]); i++) {
            const uint32_t w = (UINT32_C(1) << b) | (b < 31u ? above[i] << (b + 1u) : 0u);
            assert_int_equal(ctz32(w), b);
            check_one(w);
        }
}

/* Every 16-bit value, shifted to every position it fits. */
static void test_shifted_halfwords(void **state)
{
    uint32_t x, s;
    (void)state;
    for (x = 1; x <= 0xFFFFu; x++)
        for (s = 0; s <= 16u; s++)
            check_one(x << s);
}

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

static void test_random(void **state)
{
    uint64_t s = 20240611u;
    uint32_t i;
    (void)state;
    for (i = 0; i < 1000000u; i++) {
        const uint64_t z = splitmix(&s);
        /* shift the low bits away so every ctz is about equally likely */
        uint32_t w = (uint32_t)(z >> 32) << (uint32_t)(z & 31u);
        if (w == 0)
            w = UINT32_C(1) << 31;
        check_one(w);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_bits),
        cmocka_unit_test(test_upper_bits_ignored),
        cmocka_unit_test(test_shifted_halfwords),
        cmocka_unit_test(test_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
