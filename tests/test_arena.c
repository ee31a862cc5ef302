/* Arena placement: overflow-checked arithmetic, alignment, guard bytes, and
 * the SIZE/PLACE/CHECK walks agreeing. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "arena.h"
#include "gentrack/gentrack.h"

static void test_size_mul_add_overflow(void **state)
{
    size_t out = 123;
    (void)state;
    assert_true(gentrack_size_mul(0, SIZE_MAX, &out));
    assert_int_equal(out, 0);
    assert_true(gentrack_size_mul(SIZE_MAX, 1, &out));
    assert_true(out == SIZE_MAX);
    out = 7;
    assert_false(gentrack_size_mul(SIZE_MAX / 2 + 1, 2, &out));
    assert_int_equal(out, 7); /* untouched on overflow */
    assert_false(gentrack_size_add(SIZE_MAX, 1, &out));
    assert_int_equal(out, 7);
    assert_true(gentrack_size_add(SIZE_MAX - 1, 1, &out));
    assert_true(out == SIZE_MAX);
}

/* A layout with objects of awkward sizes, walked the same way in each mode. */
static const size_t sizes[] = {1, 3, 8, 0, 17, 64, 5};

static void walk(gentrack_layout *l, void **ptrs)
{
    size_t i;
    for (i = 0; i < sizeof(sizes) / sizeof(sizes[0]); i++)
        ptrs[i] = gentrack_layout_take(l, sizes[i], 1);
}

static void test_size_place_check_agree(void **state)
{
    gentrack_layout l;
    void *ptrs[7], *again[7];
    size_t size, i;
    uint8_t *mem;
    (void)state;

    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    walk(&l, ptrs);
    size = gentrack_layout_end(&l);
    assert_true(size > 0);
    assert_int_equal(l.objects, 7);
    for (i = 0; i < 7; i++)
        assert_null(ptrs[i]);

    mem = malloc(size);
    assert_non_null(mem);
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_PLACE, mem, size);
    walk(&l, ptrs);
    assert_int_equal(gentrack_layout_end(&l), size);
    for (i = 0; i < 7; i++) {
        assert_non_null(ptrs[i]);
        assert_int_equal(((uintptr_t)ptrs[i] - (uintptr_t)mem) % GENTRACK_ARENA_ALIGN, 0);
        assert_true((uint8_t *)ptrs[i] >= mem && (uint8_t *)ptrs[i] <= mem + size);
        /* objects never overlap and every one ends inside the arena */
        assert_true((uint8_t *)ptrs[i] + sizes[i] <= mem + size);
        if (i > 0)
            assert_true((uint8_t *)ptrs[i] >= (uint8_t *)ptrs[i - 1] + sizes[i - 1] + GENTRACK_GUARD_BYTES);
    }
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_CHECK, mem, size);
    walk(&l, again);
    assert_false(l.corrupt);
    assert_false(l.overflow);
    assert_memory_equal(ptrs, again, sizeof(ptrs));
    free(mem);
}

static void test_place_refuses_too_small(void **state)
{
    gentrack_layout l;
    void *ptrs[7];
    size_t size;
    uint8_t *mem;
    (void)state;

    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    walk(&l, ptrs);
    size = gentrack_layout_end(&l);
    mem = malloc(size);
    assert_non_null(mem);
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_PLACE, mem, size - 1);
    walk(&l, ptrs);
    assert_true(l.overflow);
    assert_int_equal(gentrack_layout_end(&l), 0);
    assert_null(ptrs[6]); /* the object that did not fit was not placed */
    free(mem);
}

static void test_take_overflow(void **state)
{
    gentrack_layout l;
    (void)state;
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    assert_null(gentrack_layout_take(&l, SIZE_MAX / 4, 8));
    assert_true(l.overflow);
    assert_int_equal(gentrack_layout_end(&l), 0);
    /* once overflowed, every later take fails too */
    assert_null(gentrack_layout_take(&l, 1, 1));
    assert_int_equal(gentrack_layout_end(&l), 0);

    /* the running offset plus a huge object wraps around */
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    (void)gentrack_layout_take(&l, 3, 1);
    assert_int_equal(l.overflow, 0);
    assert_null(gentrack_layout_take(&l, 1, SIZE_MAX - 3));
    assert_true(l.overflow);
    assert_int_equal(gentrack_layout_end(&l), 0);
}

#if GENTRACK_GUARD_BYTES > 0
static void test_guards_detect_overrun(void **state)
{
    gentrack_layout l;
    void *ptrs[7];
    size_t size, i;
    uint8_t *mem;
    (void)state;

    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    walk(&l, ptrs);
    size = gentrack_layout_end(&l);
    mem = malloc(size);
    assert_non_null(mem);
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_PLACE, mem, size);
    walk(&l, ptrs);
    /* writing inside an object leaves the guards alone */
    memset(ptrs[4], 0, 17);
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_CHECK, mem, size);
    walk(&l, ptrs);
    assert_false(l.corrupt);
    /* a one-bit change in any of the guard bytes after the 17-byte object
     * is caught (the guard is compared a word at a time: each byte of each
     * word counts) */
    for (i = 0; i < GENTRACK_GUARD_BYTES; i++) {
        uint8_t *g = (uint8_t *)ptrs[4] + 17 + i;
        *g ^= 0x10u;
        gentrack_layout_begin(&l, GENTRACK_LAYOUT_CHECK, mem, size);
        walk(&l, ptrs);
        assert_true(l.corrupt);
        *g ^= 0x10u;
        gentrack_layout_begin(&l, GENTRACK_LAYOUT_CHECK, mem, size);
        walk(&l, ptrs);
        assert_false(l.corrupt);
    }
    free(mem);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_size_mul_add_overflow),
        cmocka_unit_test(test_size_place_check_agree),
        cmocka_unit_test(test_place_refuses_too_small),
        cmocka_unit_test(test_take_overflow),
#if GENTRACK_GUARD_BYTES > 0
        cmocka_unit_test(test_guards_detect_overrun),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
