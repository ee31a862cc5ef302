/* Tests for the occupancy grid (eq.11) and its 8-connected labelling:
 * every result is compared with a plain reference written here (flood fill
 * on a byte array, per-cell box intersection, brute-force rect queries). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "arena.h"
#include "gentrack/gentrack.h"
#include "grid.h"

/* ---- helpers --------------------------------------------------------------- */

typedef struct rng {
    uint64_t s;
} rng;

static uint64_t rng_next(rng *r)
{
    uint64_t z = (r->s += UINT64_C(0x9E3779B97F4A7C15));
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

/* [0, n), n > 0 (the tiny modulo bias does not matter here) */
static uint32_t rng_below(rng *r, uint32_t n)
{
    return (uint32_t)(rng_next(r) % n);
}

static double rng_unit(rng *r)
{
    return (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

static double rng_range(rng *r, double lo, double hi)
{
    return lo + (hi - lo) * rng_unit(r);
}

#define SENTINEL_BYTES 64u
#define SENTINEL 0x5Au

/* A grid placed in its own malloc'd arena, followed by sentinel bytes. */
typedef struct tgrid {
    gentrack_grid g;
    uint8_t *mem;
    size_t size;
    uint32_t width, height, cell;
} tgrid;

static void tgrid_make(tgrid *t, uint32_t width, uint32_t height, uint32_t cell)
{
    gentrack_layout l;
    gentrack_grid probe;
    size_t i;

    memset(t, 0, sizeof *t);
    memset(&probe, 0, sizeof probe);
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    gentrack_grid_layout(&l, &probe, width, height, cell);
    assert_null(probe.bits);
    assert_null(probe.labels);
    assert_null(probe.parent);
    t->size = gentrack_layout_end(&l);
    assert_true(t->size > 0);
    t->mem = malloc(t->size + SENTINEL_BYTES);
    assert_non_null(t->mem);
    assert_true(((uintptr_t)t->mem % GENTRACK_ARENA_ALIGN) == 0);
    /* garbage everywhere: PLACE must not rely on zeroed memory */
    memset(t->mem, 0xC3, t->size);
    for (i = 0; i < SENTINEL_BYTES; i++)
        t->mem[t->size + i] = SENTINEL;
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_PLACE, t->mem, t->size);
    gentrack_grid_layout(&l, &t->g, width, height, cell);
    assert_int_equal(gentrack_layout_end(&l), t->size);
    assert_false(l.overflow);
    assert_non_null(t->g.bits);
    assert_non_null(t->g.labels);
    assert_non_null(t->g.parent);
    t->width = width;
    t->height = height;
    t->cell = cell;
}

/* Sentinel after the arena and the arena's own guard bytes are intact, and a
 * CHECK walk finds the same pointers without touching the other fields. */
static void tgrid_check(const tgrid *t)
{
    gentrack_layout l;
    gentrack_grid copy = t->g;
    size_t i;

    for (i = 0; i < SENTINEL_BYTES; i++)
        assert_int_equal(t->mem[t->size + i], SENTINEL);
    copy.bits = NULL;
    copy.labels = NULL;
    copy.parent = NULL;
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_CHECK, t->mem, t->size);
    gentrack_grid_layout(&l, &copy, t->width, t->height, t->cell);
    assert_false(l.overflow);
    assert_false(l.corrupt);
    assert_int_equal(gentrack_layout_end(&l), t->size);
    assert_ptr_equal(copy.bits, t->g.bits);
    assert_ptr_equal(copy.labels, t->g.labels);
    assert_ptr_equal(copy.parent, t->g.parent);
    assert_int_equal(copy.n_labels, t->g.n_labels);
}

static void tgrid_free(tgrid *t)
{
    tgrid_check(t);
    free(t->mem);
    t->mem = NULL;
}

static uint32_t last_mask_for_test(uint32_t cols)
{
    return cols % 32u ? (UINT32_C(1) << (cols % 32u)) - 1u : UINT32_C(0xFFFFFFFF);
}

static uint32_t ceil_div(uint32_t a, uint32_t b)
{
    return a / b + (a % b != 0);
}

#define SMALL_CELLS 64u

/* Reference labelling: 8-connected flood fill from each unlabelled cell in
 * raster order, so its labels are 1..L in raster order of first appearance. */
static uint32_t ref_label(const uint8_t *occ, uint32_t cols, uint32_t rows, uint32_t *lab)
{
    size_t n = (size_t)cols * rows, i, top;
    size_t small[SMALL_CELLS];
    size_t *stack = n <= SMALL_CELLS ? small : malloc(n * sizeof *stack);
    uint32_t L = 0;

    assert_non_null(stack);
    memset(lab, 0, n * sizeof *lab);
    for (i = 0; i < n; i++) {
        if (!occ[i] || lab[i])
            continue;
        lab[i] = ++L;
        top = 0;
        stack[top++] = i;
        while (top) {
            size_t c = stack[--top];
            long cx = (long)(c % cols), cy = (long)(c / cols), dx, dy;
            for (dy = -1; dy <= 1; dy++) {
                for (dx = -1; dx <= 1; dx++) {
                    long nx = cx + dx, ny = cy + dy;
                    size_t k;
                    if (nx < 0 || ny < 0 || nx >= (long)cols || ny >= (long)rows)
                        continue;
                    k = (size_t)ny * cols + (size_t)nx;
                    if (occ[k] && !lab[k]) {
                        lab[k] = L;
                        stack[top++] = k;
                    }
                }
            }
        }
    }
    if (stack != small)
        free(stack);
    return L;
}

/* Loads occ into the grid through gentrack_grid_set. */
static void load(tgrid *t, const uint8_t *occ)
{
    uint32_t x, y;

    gentrack_grid_clear(&t->g);
    for (y = 0; y < t->g.rows; y++)
        for (x = 0; x < t->g.cols; x++)
            if (occ[(size_t)y * t->g.cols + x])
                gentrack_grid_set(&t->g, x, y);
}

static uint32_t max_provisional;

/* Labels the grid and compares with the reference; returns the number of
 * provisional labels the labeller used (found through a parent[] poisoned
 * with 0xFFFF: only entries 0..provisional are ever written). */
static uint32_t label_and_compare(tgrid *t, const uint8_t *occ)
{
    const uint32_t cols = t->g.cols, rows = t->g.rows;
    const size_t n = (size_t)cols * rows;
    uint32_t ref_small[SMALL_CELLS], a_small[SMALL_CELLS + 1], b_small[SMALL_CELLS + 1];
    uint32_t *ref = n <= SMALL_CELLS ? ref_small : malloc(n * sizeof *ref);
    uint32_t *map_a, *map_b;
    uint32_t L, Lref, i, seen = 0, prov;
    size_t k;

    assert_non_null(ref);
    for (i = 0; i < t->g.label_cap; i++)
        t->g.parent[i] = 0xFFFF;
    L = gentrack_grid_label(&t->g);
    assert_int_equal(L, t->g.n_labels);
    Lref = ref_label(occ, cols, rows, ref);
    assert_int_equal(L, Lref);

    if (n <= SMALL_CELLS) {
        /* the exhaustive tests label ~10^5 tiny grids: spare the allocator */
        map_a = a_small;
        map_b = b_small;
        memset(a_small, 0, sizeof a_small);
        memset(b_small, 0, sizeof b_small);
    } else {
        map_a = calloc((size_t)L + 1u, sizeof *map_a);
        map_b = calloc((size_t)L + 1u, sizeof *map_b);
    }
    assert_non_null(map_a);
    assert_non_null(map_b);
    for (k = 0; k < n; k++) {
        uint32_t x = (uint32_t)(k % cols), y = (uint32_t)(k / cols);
        uint32_t got = gentrack_grid_label_cell(&t->g, x, y);
        assert_int_equal(gentrack_grid_get(&t->g, x, y), occ[k] != 0);
        if (!occ[k]) {
            assert_int_equal(got, 0);
            continue;
        }
        /* compact, raster order of first appearance */
        assert_true(got >= 1 && got <= L);
        assert_true(got <= seen + 1u);
        if (got == seen + 1u)
            seen = got;
        /* same partition, both ways */
        if (map_a[ref[k]] == 0)
            map_a[ref[k]] = got;
        assert_int_equal(map_a[ref[k]], got);
        if (map_b[got] == 0)
            map_b[got] = ref[k];
        assert_int_equal(map_b[got], ref[k]);
        /* both number components by first cell, so they agree exactly */
        assert_int_equal(got, ref[k]);
    }
    assert_int_equal(seen, L);
    if (n > SMALL_CELLS) {
        free(map_a);
        free(map_b);
        free(ref);
    }

    prov = 0;
    for (i = t->g.label_cap; i-- > 0;) {
        if (t->g.parent[i] != 0xFFFF) {
            prov = i;
            break;
        }
    }
    assert_true(prov < t->g.label_cap);
    assert_true(prov >= L);
    if (prov > max_provisional)
        max_provisional = prov;
    return prov;
}

/* A grid of cols x rows cells with cell size 1. */
static void make_cells(tgrid *t, uint32_t cols, uint32_t rows)
{
    tgrid_make(t, cols, rows, 1);
    assert_int_equal(t->g.cols, cols);
    assert_int_equal(t->g.rows, rows);
}

/* ---- layout and capacity ------------------------------------------------------ */

static void test_capacity(void **state)
{
    (void)state;
    assert_int_equal(gentrack_grid_label_capacity(0, 0), 0);
    assert_int_equal(gentrack_grid_label_capacity(0, 7), 0);
    assert_int_equal(gentrack_grid_label_capacity(7, 0), 0);
    assert_int_equal(gentrack_grid_label_capacity(1, 1), 2);
    assert_int_equal(gentrack_grid_label_capacity(2, 2), 2);
    assert_int_equal(gentrack_grid_label_capacity(2, 1), 2);
    assert_int_equal(gentrack_grid_label_capacity(3, 3), 5);
    assert_int_equal(gentrack_grid_label_capacity(3, 1), 3);
    assert_int_equal(gentrack_grid_label_capacity(1, 7), 5);
    assert_int_equal(gentrack_grid_label_capacity(5, 4), 7);
    assert_int_equal(gentrack_grid_label_capacity(70, 70), 1226);
    assert_int_equal(gentrack_grid_label_capacity(384, 216), 192u * 108u + 1u);
    assert_int_equal(gentrack_grid_label_capacity(512, 512), 65537);
    assert_int_equal(gentrack_grid_label_capacity(511, 511), 65537);
    assert_int_equal(gentrack_grid_label_capacity(131070, 2), 65536);
    assert_int_equal(gentrack_grid_label_capacity(UINT32_MAX, UINT32_MAX), UINT32_MAX);
}

static void test_layout(void **state)
{
    gentrack_layout l;
    gentrack_grid g;
    tgrid t;
    uint32_t x, y;
    size_t i;

    (void)state;
    /* dimensions: ceil(width / cell), rows padded to whole words */
    tgrid_make(&t, 23, 11, 5);
    assert_int_equal(t.g.cols, 5);
    assert_int_equal(t.g.rows, 3);
    assert_int_equal(t.g.words_per_row, 1);
    assert_int_equal(t.g.cell, 5);
    assert_true(t.g.img_w == 23.0f && t.g.img_h == 11.0f);
    assert_int_equal(t.g.label_cap, gentrack_grid_label_capacity(5, 3));
    assert_int_equal(t.g.n_labels, 0);
    for (i = 0; i < (size_t)t.g.rows * t.g.words_per_row; i++)
        assert_int_equal(t.g.bits[i], 0);
    tgrid_free(&t);

    tgrid_make(&t, 1920, 1080, 5);
    assert_int_equal(t.g.cols, 384);
    assert_int_equal(t.g.rows, 216);
    assert_int_equal(t.g.words_per_row, 12);
    tgrid_free(&t);

    make_cells(&t, 33, 2);
    assert_int_equal(t.g.words_per_row, 2);
    tgrid_free(&t);
    make_cells(&t, 64, 1);
    assert_int_equal(t.g.words_per_row, 2);
    tgrid_free(&t);
    tgrid_make(&t, 7, 7, 7);
    assert_int_equal(t.g.cols, 1);
    assert_int_equal(t.g.rows, 1);
    tgrid_free(&t);

    /* CHECK leaves everything but the pointers alone */
    make_cells(&t, 40, 9);
    gentrack_grid_set(&t.g, 3, 3);
    (void)gentrack_grid_label(&t.g);
    g = t.g;
    g.cols = 999;
    g.bits = NULL;
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_CHECK, t.mem, t.size);
    gentrack_grid_layout(&l, &g, 40, 9, 1);
    assert_int_equal(g.cols, 999);
    assert_ptr_equal(g.bits, t.g.bits);
    assert_int_equal(gentrack_grid_get(&t.g, 3, 3), 1);
    assert_int_equal(g.n_labels, 1);
    /* a corrupted guard after the bitset is detected */
    t.mem[(size_t)t.g.rows * t.g.words_per_row * 4u] ^= 0xFF;
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_CHECK, t.mem, t.size);
    gentrack_grid_layout(&l, &g, 40, 9, 1);
#if GENTRACK_GUARD_BYTES > 0
    assert_true(l.corrupt);
#endif
    t.mem[(size_t)t.g.rows * t.g.words_per_row * 4u] ^= 0xFF;
    tgrid_free(&t);

    /* too many labels for 16 bits: the walk fails instead of placing */
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    gentrack_grid_layout(&l, &g, 512, 511, 1);
    assert_int_equal(gentrack_layout_end(&l), 0);
    assert_null(g.bits);
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    gentrack_grid_layout(&l, &g, 131071, 1, 1);
    assert_int_equal(gentrack_layout_end(&l), 0);
    /* the largest 16-bit grids are fine */
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    gentrack_grid_layout(&l, &g, 512, 510, 1);
    assert_true(gentrack_layout_end(&l) > 0);
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    gentrack_grid_layout(&l, &g, 131070, 2, 1);
    assert_true(gentrack_layout_end(&l) > 0);
    /* an arena that is too small */
    {
        uint64_t aligned[8];
        gentrack_layout_begin(&l, GENTRACK_LAYOUT_PLACE, aligned, sizeof aligned);
        gentrack_grid_layout(&l, &g, 100, 100, 1);
        assert_int_equal(gentrack_layout_end(&l), 0);
        assert_null(g.bits);
        assert_null(g.labels);
        assert_null(g.parent);
        /* every operation on such a grid is a harmless no-op */
        gentrack_grid_set(&g, 1, 1);
        assert_int_equal(gentrack_grid_get(&g, 1, 1), 0);
        assert_int_equal(gentrack_grid_label(&g), 0);
        gentrack_grid_clear(&g);
        {
            gentrack_box b = {50, 50, 10, 10};
            assert_int_equal(gentrack_grid_mark_box(&g, &b, 0.0f), 0);
        }
        assert_int_equal(gentrack_grid_label_at(&g, 5, 5), 0);
        assert_int_equal(gentrack_grid_labels_in_rect(&g, 0, 0, 99, 99, NULL, 0, NULL), 0);
    }

    /* degenerate sizes give an empty grid on which everything is a no-op */
    {
        uint64_t buf[16];
        gentrack_box b = {1, 1, 4, 4};
        uint16_t out[4];
        int tr = 7;
        gentrack_layout_begin(&l, GENTRACK_LAYOUT_PLACE, buf, sizeof buf);
        gentrack_grid_layout(&l, &g, 0, 10, 1);
        assert_false(l.overflow);
        assert_int_equal(g.cols, 0);
        assert_int_equal(g.rows, 0);
        assert_int_equal(g.label_cap, 0);
        gentrack_grid_set(&g, 0, 0);
        assert_int_equal(gentrack_grid_get(&g, 0, 0), 0);
        assert_int_equal(gentrack_grid_mark_box(&g, &b, 0.0f), 0);
        assert_int_equal(gentrack_grid_label(&g), 0);
        assert_int_equal(gentrack_grid_labels_in_rect(&g, 0, 0, 5, 5, out, 4, &tr), 0);
        assert_int_equal(tr, 0);
        gentrack_layout_begin(&l, GENTRACK_LAYOUT_PLACE, buf, sizeof buf);
        gentrack_grid_layout(&l, &g, 10, 10, 0);
        assert_int_equal(g.cols, 0);
        assert_int_equal(gentrack_grid_mark_box(&g, &b, 0.0f), 0);
    }

    /* NULL arguments */
    gentrack_grid_layout(NULL, &g, 10, 10, 1);
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    gentrack_grid_layout(&l, NULL, 10, 10, 1);
    assert_int_equal(gentrack_grid_label(NULL), 0);
    gentrack_grid_clear(NULL);
    gentrack_grid_set(NULL, 0, 0);
    assert_int_equal(gentrack_grid_get(NULL, 0, 0), 0);
    assert_int_equal(gentrack_grid_mark_box(NULL, NULL, 0.0f), 0);
    assert_int_equal(gentrack_grid_label_at(NULL, 0, 0), 0);
    assert_int_equal(gentrack_grid_label_cell(NULL, 0, 0), 0);
    assert_int_equal(gentrack_grid_labels_in_rect(NULL, 0, 0, 1, 1, NULL, 0, NULL), 0);

    /* set/get bounds and clear */
    make_cells(&t, 37, 5);
    gentrack_grid_set(&t.g, 37, 0);
    gentrack_grid_set(&t.g, 0, 5);
    gentrack_grid_set(&t.g, UINT32_MAX, UINT32_MAX);
    for (i = 0; i < (size_t)t.g.rows * t.g.words_per_row; i++)
        assert_int_equal(t.g.bits[i], 0);
    gentrack_grid_set(&t.g, 36, 4);
    gentrack_grid_set(&t.g, 0, 0);
    gentrack_grid_set(&t.g, 31, 2);
    gentrack_grid_set(&t.g, 32, 2);
    for (y = 0; y < 5; y++)
        for (x = 0; x < 37; x++)
            assert_int_equal(gentrack_grid_get(&t.g, x, y),
                             (x == 36 && y == 4) || (x == 0 && y == 0) ||
                                 (y == 2 && (x == 31 || x == 32)));
    assert_int_equal(gentrack_grid_get(&t.g, 37, 4), 0);
    assert_int_equal(gentrack_grid_label(&t.g), 3);
    gentrack_grid_clear(&t.g);
    assert_int_equal(t.g.n_labels, 0);
    for (y = 0; y < 5; y++)
        for (x = 0; x < 37; x++)
            assert_int_equal(gentrack_grid_get(&t.g, x, y), 0);
    assert_int_equal(gentrack_grid_label(&t.g), 0);
    tgrid_free(&t);
}

/* ---- labelling -------------------------------------------------------------------- */

static void test_label_fixed(void **state)
{
    static const uint32_t dims[][2] = {{1, 1},  {1, 2},  {2, 1},  {2, 2},  {3, 3},  {1, 70},
                                       {70, 1}, {31, 5}, {32, 5}, {33, 5}, {64, 3}, {65, 4},
                                       {63, 9}, {70, 70}, {96, 7}, {5, 64}};
    size_t d;

    (void)state;
    for (d = 0; d < sizeof dims / sizeof dims[0]; d++) {
        const uint32_t cols = dims[d][0], rows = dims[d][1];
        const size_t n = (size_t)cols * rows;
        uint8_t *occ = malloc(n);
        tgrid t;
        uint32_t x, y, prov, L;

        assert_non_null(occ);
        make_cells(&t, cols, rows);

        /* empty */
        memset(occ, 0, n);
        load(&t, occ);
        label_and_compare(&t, occ);
        assert_int_equal(t.g.n_labels, 0);

        /* full: one component */
        memset(occ, 1, n);
        load(&t, occ);
        prov = label_and_compare(&t, occ);
        assert_int_equal(t.g.n_labels, 1);
        assert_int_equal(prov, 1);

        /* one cell, at each corner and in the middle */
        {
            const uint32_t px[5] = {0, cols - 1, 0, cols - 1, cols / 2};
            const uint32_t py[5] = {0, 0, rows - 1, rows - 1, rows / 2};
            int k;
            for (k = 0; k < 5; k++) {
                memset(occ, 0, n);
                occ[(size_t)py[k] * cols + px[k]] = 1;
                load(&t, occ);
                label_and_compare(&t, occ);
                assert_int_equal(t.g.n_labels, 1);
            }
        }

        /* checkerboard: one component under 8-connectivity */
        for (y = 0; y < rows; y++)
            for (x = 0; x < cols; x++)
                occ[(size_t)y * cols + x] = (uint8_t)((x + y) % 2 == 0);
        load(&t, occ);
        label_and_compare(&t, occ);
        assert_int_equal(t.g.n_labels, (cols == 1 || rows == 1) && n > 1 ? ceil_div((uint32_t)n, 2)
                                                                          : 1u);
        for (y = 0; y < rows; y++)
            for (x = 0; x < cols; x++)
                occ[(size_t)y * cols + x] = (uint8_t)((x + y) % 2 == 1);
        load(&t, occ);
        label_and_compare(&t, occ);

        /* worst case for provisional labels: isolated cells at even (x, y) */
        for (y = 0; y < rows; y++)
            for (x = 0; x < cols; x++)
                occ[(size_t)y * cols + x] = (uint8_t)(x % 2 == 0 && y % 2 == 0);
        load(&t, occ);
        prov = label_and_compare(&t, occ);
        L = ceil_div(cols, 2) * ceil_div(rows, 2);
        assert_int_equal(t.g.n_labels, L);
        assert_int_equal(prov, L);
        assert_int_equal(t.g.label_cap, L + 1u);

        /* same, but every isolated cell joined by a bottom row: the maximum
         * of provisional labels, all merged at the very end */
        if (rows >= 2) {
            for (x = 0; x < cols; x++)
                occ[(size_t)(rows - 1) * cols + x] = 1;
            load(&t, occ);
            prov = label_and_compare(&t, occ);
            assert_true(prov < t.g.label_cap);
        }

        /* comb: teeth on even columns joined by the bottom row (merges late,
         * each merge links to the leftmost tooth) */
        memset(occ, 0, n);
        for (y = 0; y < rows; y++)
            for (x = 0; x < cols; x++)
                occ[(size_t)y * cols + x] = (uint8_t)(x % 2 == 0 || y == rows - 1);
        load(&t, occ);
        label_and_compare(&t, occ);
        assert_int_equal(t.g.n_labels, 1);
        /* the same comb upside down (teeth hanging from the top row) */
        for (y = 0; y < rows; y++)
            for (x = 0; x < cols; x++)
                occ[(size_t)y * cols + x] = (uint8_t)(x % 2 == 0 || y == 0);
        load(&t, occ);
        label_and_compare(&t, occ);
        assert_int_equal(t.g.n_labels, 1);
        /* teeth 3 apart, joined by a bottom row only under the last tooth's
         * right neighbour: merges run right to left */
        if (rows >= 3 && cols >= 4) {
            memset(occ, 0, n);
            for (y = 0; y + 1 < rows; y++)
                for (x = 0; x < cols; x += 3)
                    occ[(size_t)y * cols + x] = 1;
            for (x = 1; x < cols; x++)
                occ[(size_t)(rows - 1) * cols + x] = 1;
            load(&t, occ);
            label_and_compare(&t, occ);
        }

        /* diagonals: connected through corners only */
        memset(occ, 0, n);
        for (y = 0; y < rows && y < cols; y++)
            occ[(size_t)y * cols + y] = 1;
        load(&t, occ);
        label_and_compare(&t, occ);
        assert_int_equal(t.g.n_labels, 1);
        memset(occ, 0, n);
        for (y = 0; y < rows && y < cols; y++)
            occ[(size_t)y * cols + (cols - 1u - y)] = 1;
        load(&t, occ);
        label_and_compare(&t, occ);
        assert_int_equal(t.g.n_labels, 1);
        /* zig-zag and diagonal stripes */
        for (y = 0; y < rows; y++)
            for (x = 0; x < cols; x++)
                occ[(size_t)y * cols + x] = (uint8_t)((x + y) % 4 == 0);
        load(&t, occ);
        label_and_compare(&t, occ);
        for (y = 0; y < rows; y++)
            for (x = 0; x < cols; x++)
                occ[(size_t)y * cols + x] = (uint8_t)((x + 2 * rows - y) % 3 == 0);
        load(&t, occ);
        label_and_compare(&t, occ);

        /* a spiral of width 1 with a gap of 1 */
        memset(occ, 0, n);
        {
            long top = 0, left = 0, bottom = (long)rows - 1, right = (long)cols - 1, i;
            while (left <= right && top <= bottom) {
                for (i = left; i <= right; i++)
                    occ[(size_t)top * cols + (size_t)i] = 1;
                for (i = top; i <= bottom; i++)
                    occ[(size_t)i * cols + (size_t)right] = 1;
                for (i = left; i <= right && bottom > top + 1; i++)
                    occ[(size_t)bottom * cols + (size_t)i] = 1;
                for (i = top + 2; i <= bottom; i++)
                    occ[(size_t)i * cols + (size_t)left] = 1;
                if (left + 2 <= right && top + 2 <= bottom)
                    occ[(size_t)(top + 2) * cols + (size_t)(left + 1)] = 1;
                top += 2;
                left += 2;
                right -= 2;
                bottom -= 2;
            }
        }
        load(&t, occ);
        label_and_compare(&t, occ);

        /* U shapes nested inside each other (each closes only at its bottom) */
        memset(occ, 0, n);
        for (x = 0; 2 * x < cols && 2 * x < rows; x += 2) {
            uint32_t r = cols - 1u - x, b = rows - 1u - x, yy, xx;
            for (yy = 0; yy <= b; yy++) {
                occ[(size_t)yy * cols + x] = 1;
                occ[(size_t)yy * cols + r] = 1;
            }
            for (xx = x; xx <= r; xx++)
                occ[(size_t)b * cols + xx] = 1;
        }
        load(&t, occ);
        label_and_compare(&t, occ);

        tgrid_free(&t);
        free(occ);
    }
}

/* Every pattern of some small grids, exhaustively. */
static void test_label_exhaustive(void **state)
{
    static const uint32_t dims[][2] = {{4, 4}, {5, 3}, {3, 5}, {6, 2}, {2, 6}, {12, 1}, {1, 12}};
    size_t d;
    uint32_t total = 0;

    (void)state;
    for (d = 0; d < sizeof dims / sizeof dims[0]; d++) {
        const uint32_t cols = dims[d][0], rows = dims[d][1], n = cols * rows;
        uint32_t mask, i;
        uint8_t occ[16];
        tgrid t;

        make_cells(&t, cols, rows);
        for (mask = 0; mask < (UINT32_C(1) << n); mask++) {
            for (i = 0; i < n; i++)
                occ[i] = (uint8_t)((mask >> i) & 1u);
            load(&t, occ);
            label_and_compare(&t, occ);
            total++;
        }
        tgrid_free(&t);
    }
    print_message("exhaustive: %u grids\n", (unsigned)total);
}

static uint32_t pick_dim(rng *r)
{
    static const uint32_t special[] = {1, 2, 31, 32, 33, 63, 64, 65, 70};
    switch (rng_below(r, 4)) {
    case 0:
        return special[rng_below(r, sizeof special / sizeof special[0])];
    case 1:
        return 1u + rng_below(r, 8);
    default:
        return 1u + rng_below(r, 70);
    }
}

/* Random occupancy: independent cells at a density, optionally plus blobs. */
static void random_occ(rng *r, uint8_t *occ, uint32_t cols, uint32_t rows)
{
    const size_t n = (size_t)cols * rows;
    const double density = rng_below(r, 21) / 20.0;
    size_t k;

    for (k = 0; k < n; k++)
        occ[k] = (uint8_t)(rng_unit(r) < density);
    if (rng_below(r, 3) == 0) {
        uint32_t blobs = rng_below(r, 12), b;
        for (b = 0; b < blobs; b++) {
            uint32_t x0 = rng_below(r, cols), y0 = rng_below(r, rows);
            uint32_t x1 = x0 + rng_below(r, 1u + cols / 3u), y1 = y0 + rng_below(r, 1u + rows / 3u);
            uint32_t x, y;
            for (y = y0; y <= y1 && y < rows; y++)
                for (x = x0; x <= x1 && x < cols; x++)
                    occ[(size_t)y * cols + x] = 1;
        }
    }
}

static void test_label_random(void **state)
{
    rng r = {UINT64_C(0x6E1D5EED)};
    uint32_t grids = 0, iter;

    (void)state;
    for (iter = 0; iter < 1500; iter++) {
        const uint32_t cols = pick_dim(&r), rows = pick_dim(&r);
        const size_t n = (size_t)cols * rows;
        uint8_t *occ = malloc(n);
        uint32_t frame, frames = 1u + rng_below(&r, 3);
        tgrid t;

        assert_non_null(occ);
        make_cells(&t, cols, rows);
        /* several frames on one grid: stale labels must not leak through */
        for (frame = 0; frame < frames; frame++) {
            random_occ(&r, occ, cols, rows);
            load(&t, occ);
            label_and_compare(&t, occ);
            grids++;
        }
        tgrid_free(&t);
        free(occ);
    }
    print_message("random labelling: %u grids, max provisional labels %u\n", (unsigned)grids,
                  (unsigned)max_provisional);
}

/* The largest grid 16-bit labels allow, at its worst case: 65535 isolated
 * cells, the last one labelled 0xFFFF; then all of them merged. */
static void test_label_limit(void **state)
{
    const uint32_t cols = 131069, rows = 2;
    tgrid t;
    uint32_t x;
    uint16_t out[4];
    int tr;

    (void)state;
    make_cells(&t, cols, rows);
    assert_int_equal(t.g.label_cap, 65536);
    for (x = 0; x < cols; x += 2)
        gentrack_grid_set(&t.g, x, 0);
    assert_int_equal(gentrack_grid_label(&t.g), 65535);
    assert_int_equal(gentrack_grid_label_cell(&t.g, 0, 0), 1);
    assert_int_equal(gentrack_grid_label_cell(&t.g, 2, 0), 2);
    assert_int_equal(gentrack_grid_label_cell(&t.g, cols - 1u, 0), 65535);
    assert_int_equal(gentrack_grid_label_at(&t.g, (float)cols - 0.5f, 0.5f), 65535);
    assert_int_equal(gentrack_grid_labels_in_rect(&t.g, (float)cols - 3.0f, 0, 1e9f, 1e9f, out, 4,
                                                  &tr),
                     2);
    assert_int_equal(out[0], 65534);
    assert_int_equal(out[1], 65535);
    assert_int_equal(tr, 0);
    for (x = 1; x < cols; x += 2)
        gentrack_grid_set(&t.g, x, 1);
    assert_int_equal(gentrack_grid_label(&t.g), 1);
    assert_int_equal(gentrack_grid_label_cell(&t.g, cols - 1u, 0), 1);
    assert_int_equal(gentrack_grid_label_cell(&t.g, cols - 2u, 1), 1);
    tgrid_free(&t);
}

/* Random grids built to push the provisional-label count: isolated cells at
 * even positions, random extra cells that only ever merge them. */
static void test_label_capacity_stress(void **state)
{
    rng r = {UINT64_C(0xCAFEF00D)};
    uint32_t iter;

    (void)state;
    for (iter = 0; iter < 400; iter++) {
        const uint32_t cols = 1u + rng_below(&r, 40), rows = 1u + rng_below(&r, 40);
        const size_t n = (size_t)cols * rows;
        uint8_t *occ = malloc(n);
        const double extra = rng_unit(&r) * 0.5;
        uint32_t x, y, prov;
        tgrid t;

        assert_non_null(occ);
        make_cells(&t, cols, rows);
        for (y = 0; y < rows; y++)
            for (x = 0; x < cols; x++)
                occ[(size_t)y * cols + x] =
                    (uint8_t)((x % 2 == 0 && y % 2 == 0) || rng_unit(&r) < extra);
        load(&t, occ);
        prov = label_and_compare(&t, occ);
        assert_true(prov <= ceil_div(cols, 2) * ceil_div(rows, 2));
        tgrid_free(&t);
        free(occ);
    }
}

/* ---- rasterisation (eq.11) --------------------------------------------------- */

/* Reference: cell (x, y) is marked when some pixel point lies in the closed
 * inflated box, in the half-open image and in the half-open cell. */
static int ref_axis(double lo, double hi, double extent, uint32_t cell, uint32_t k)
{
    double a = lo;
    const double c0 = (double)k * cell, c1 = (double)(k + 1u) * cell;
    if (a < 0.0)
        a = 0.0;
    if (a < c0)
        a = c0;
    return a <= hi && a < extent && a < c1;
}

static int box_valid(const gentrack_box *b)
{
    return isfinite(b->u) && isfinite(b->v) && isfinite(b->w) && isfinite(b->h) && b->w > 0 &&
           b->h > 0;
}

/* Marks the reference array for box b; returns rows touched. The edges are
 * the float values grid.h documents (one float rounding per operation);
 * from there on ref_axis tests every cell exactly, in double. */
static uint32_t ref_mark(uint8_t *occ, const tgrid *t, const gentrack_box *b, float inflate)
{
    float hw, hh, x_lo, x_hi, y_lo, y_hi;
    uint32_t x, y, touched = 0;
    uint8_t *colhit;

    if (!box_valid(b) || !(inflate >= 0.0f) || !isfinite(inflate))
        return 0;
    hw = (0.5f + inflate) * b->w;
    hh = (0.5f + inflate) * b->h;
    x_lo = b->u - hw;
    x_hi = b->u + hw;
    y_lo = b->v - hh;
    y_hi = b->v + hh;
    colhit = malloc(t->g.cols);
    assert_non_null(colhit);
    for (x = 0; x < t->g.cols; x++)
        colhit[x] = (uint8_t)ref_axis(x_lo, x_hi, t->width, t->cell, x);
    for (y = 0; y < t->g.rows; y++) {
        int any = 0;
        if (!ref_axis(y_lo, y_hi, t->height, t->cell, y))
            continue;
        for (x = 0; x < t->g.cols; x++) {
            if (colhit[x]) {
                occ[(size_t)y * t->g.cols + x] = 1;
                any = 1;
            }
        }
        touched += (uint32_t)any;
    }
    free(colhit);
    return touched;
}

/* The bitset equals occ, and no padding bit is set. */
static void compare_bits(const tgrid *t, const uint8_t *occ)
{
    uint32_t x, y;

    for (y = 0; y < t->g.rows; y++) {
        const uint32_t *row = t->g.bits + (size_t)y * t->g.words_per_row;
        for (x = 0; x < t->g.cols; x++)
            assert_int_equal(gentrack_grid_get(&t->g, x, y), occ[(size_t)y * t->g.cols + x]);
        for (x = t->g.cols; x < 32u * t->g.words_per_row; x++)
            assert_int_equal((row[x >> 5] >> (x & 31u)) & 1u, 0);
    }
}

/* A coordinate: often on a cell edge or half-way, to hit the boundaries. */
static float rand_coord(rng *r, double lo, double hi, uint32_t cell)
{
    double v = rng_range(r, lo, hi);
    switch (rng_below(r, 4)) {
    case 0:
        return (float)(floor(v / cell) * cell);
    case 1:
        return (float)(floor(v * 2.0) / 2.0);
    default:
        return (float)v;
    }
}

static float rand_size(rng *r, double scale, uint32_t cell)
{
    switch (rng_below(r, 8)) {
    case 0:
        return (float)rng_range(r, 1e-6, 0.5);
    case 1:
        return (float)(scale * rng_range(r, 2.0, 40.0)); /* covers everything */
    case 2:
        return (float)(cell * (1u + rng_below(r, 6))); /* edges on cell lines */
    case 3:
        return (float)(2u * (1u + rng_below(r, 20)));
    default:
        return (float)(scale * rng_range(r, 0.01, 0.6));
    }
}

static float rand_inflate(rng *r)
{
    static const float fixed[] = {0.0f, -0.0f, 0.1f, 0.25f, 0.5f, 1.0f, 4.0f};
    switch (rng_below(r, 12)) {
    case 0:
        return -0.1f;
    case 1:
        return (float)NAN;
    case 2:
        return (float)INFINITY;
    case 3:
    case 4:
        return (float)rng_unit(r);
    default:
        return fixed[rng_below(r, sizeof fixed / sizeof fixed[0])];
    }
}

static void test_mark_random(void **state)
{
    rng r = {UINT64_C(0xB0B5EED5)};
    uint32_t iter, boxes = 0, nonempty = 0, outside = 0;

    (void)state;
    for (iter = 0; iter < 400; iter++) {
        const uint32_t cell = 1u + rng_below(&r, 12);
        const uint32_t width = 1u + rng_below(&r, cell * 60u), height = 1u + rng_below(&r, cell * 60u);
        tgrid t;
        uint8_t *occ, *acc;
        size_t n;
        uint32_t k, nbox = 1u + rng_below(&r, 30);

        tgrid_make(&t, width, height, cell);
        n = (size_t)t.g.cols * t.g.rows;
        occ = malloc(n);
        acc = calloc(n, 1);
        assert_non_null(occ);
        assert_non_null(acc);
        for (k = 0; k < nbox; k++) {
            gentrack_box b;
            const float inflate = rand_inflate(&r);
            uint32_t got, want;
            b.u = rand_coord(&r, -0.6 * width, 1.6 * width, cell);
            b.v = rand_coord(&r, -0.6 * height, 1.6 * height, cell);
            b.w = rand_size(&r, width, cell);
            b.h = rand_size(&r, height, cell);
            /* one box in one frame, alone */
            memset(occ, 0, n);
            gentrack_grid_clear(&t.g);
            got = gentrack_grid_mark_box(&t.g, &b, inflate);
            want = ref_mark(occ, &t, &b, inflate);
            assert_int_equal(got, want);
            compare_bits(&t, occ);
            boxes++;
            nonempty += got != 0;
            outside += got == 0 && box_valid(&b) && inflate >= 0.0f && isfinite(inflate);
            (void)ref_mark(acc, &t, &b, inflate);
        }
        gentrack_grid_clear(&t.g);
        for (k = 0; k < n; k++)
            if (acc[k])
                gentrack_grid_set(&t.g, (uint32_t)(k % t.g.cols), (uint32_t)(k / t.g.cols));
        compare_bits(&t, acc);
        label_and_compare(&t, acc);
        tgrid_free(&t);
        free(occ);
        free(acc);
    }
    print_message("rasterisation: %u boxes, %u marked, %u valid but outside\n", (unsigned)boxes,
                  (unsigned)nonempty, (unsigned)outside);
    assert_true(outside > 100);
    assert_true(nonempty > boxes / 3u);
}

/* Marks accumulate (OR) across boxes without clearing. */
static void test_mark_union(void **state)
{
    rng r = {UINT64_C(0x0123456789)};
    uint32_t iter;

    (void)state;
    for (iter = 0; iter < 60; iter++) {
        const uint32_t cell = 1u + rng_below(&r, 8);
        const uint32_t width = 1u + rng_below(&r, 500), height = 1u + rng_below(&r, 300);
        tgrid t;
        uint8_t *occ;
        uint32_t k;

        tgrid_make(&t, width, height, cell);
        occ = calloc((size_t)t.g.cols * t.g.rows, 1);
        assert_non_null(occ);
        for (k = 0; k < 25; k++) {
            gentrack_box b;
            const float inflate = rand_inflate(&r);
            b.u = rand_coord(&r, -0.2 * width, 1.2 * width, cell);
            b.v = rand_coord(&r, -0.2 * height, 1.2 * height, cell);
            b.w = rand_size(&r, width * 0.3, cell);
            b.h = rand_size(&r, height * 0.3, cell);
            assert_int_equal(gentrack_grid_mark_box(&t.g, &b, inflate), ref_mark(occ, &t, &b, inflate));
        }
        compare_bits(&t, occ);
        label_and_compare(&t, occ);
        tgrid_free(&t);
        free(occ);
    }
}

static void test_mark_fixed(void **state)
{
    tgrid t;
    gentrack_box b;
    uint8_t occ[5 * 3];
    uint32_t x, y;
    const float bad[] = {(float)NAN, (float)INFINITY, -(float)INFINITY};
    size_t i;

    (void)state;
    /* 23 x 11 image, 5 px cells: 5 x 3 grid; the last column holds x in
     * [20, 23) and the last row y in [10, 11) */
    tgrid_make(&t, 23, 11, 5);

    /* edges on cell lines: [5, 15] x [0, 5] meets columns 1..3, rows 0..1 */
    b.u = 10;
    b.v = 2.5f;
    b.w = 10;
    b.h = 5;
    assert_int_equal(gentrack_grid_mark_box(&t.g, &b, 0.0f), 2);
    for (y = 0; y < 3; y++)
        for (x = 0; x < 5; x++)
            assert_int_equal(gentrack_grid_get(&t.g, x, y), x >= 1 && x <= 3 && y <= 1);

    /* just below a cell line stays in the cell */
    gentrack_grid_clear(&t.g);
    b.u = 7.5f;
    b.w = nextafterf(5.0f, 0.0f);
    b.v = 7.5f;
    b.h = 4.0f; /* [5.5, 9.5] */
    assert_int_equal(gentrack_grid_mark_box(&t.g, &b, 0.0f), 1);
    memset(occ, 0, sizeof occ);
    (void)ref_mark(occ, &t, &b, 0.0f);
    compare_bits(&t, occ);

    /* a box touching the right image edge from outside: [23, 30] is outside
     * the half-open image; [22.9, 30] marks the last column */
    gentrack_grid_clear(&t.g);
    b.u = 26.5f;
    b.w = 7.0f;
    b.v = 5.0f;
    b.h = 4.0f;
    assert_int_equal(gentrack_grid_mark_box(&t.g, &b, 0.0f), 0);
    b.u = 26.45f;
    b.w = 7.1f;
    assert_int_equal(gentrack_grid_mark_box(&t.g, &b, 0.0f), 2);
    for (y = 0; y < 3; y++)
        for (x = 0; x < 5; x++)
            assert_int_equal(gentrack_grid_get(&t.g, x, y), x == 4 && y <= 1);

    /* a box ending exactly at 0 still touches column 0 (closed interval) */
    gentrack_grid_clear(&t.g);
    b.u = -5.0f;
    b.w = 10.0f;
    b.v = -3.0f;
    b.h = 6.0f;
    assert_int_equal(gentrack_grid_mark_box(&t.g, &b, 0.0f), 1);
    assert_int_equal(gentrack_grid_get(&t.g, 0, 0), 1);
    b.u = -5.01f;
    gentrack_grid_clear(&t.g);
    assert_int_equal(gentrack_grid_mark_box(&t.g, &b, 0.0f), 0);
    /* ... unless inflated: [-5.01 - 7.5, -5.01 + 7.5] */
    assert_int_equal(gentrack_grid_mark_box(&t.g, &b, 0.25f), 1);
    assert_int_equal(gentrack_grid_get(&t.g, 0, 0), 1);
    assert_int_equal(gentrack_grid_get(&t.g, 1, 0), 0);

    /* huge box covers everything */
    gentrack_grid_clear(&t.g);
    b.u = -1e30f;
    b.v = 1e30f;
    b.w = 3e38f;
    b.h = 3e38f;
    assert_int_equal(gentrack_grid_mark_box(&t.g, &b, 4.0f), 3);
    for (y = 0; y < 3; y++)
        for (x = 0; x < 5; x++)
            assert_int_equal(gentrack_grid_get(&t.g, x, y), 1);
    assert_int_equal(gentrack_grid_label(&t.g), 1);

    /* enormous coordinates: edges overflow to +-inf or land far outside,
     * and nothing converts an out-of-range float to an integer */
    {
        static const struct {
            float u, w, inflate;
            int cols; /* -1: nothing; 0: only column 0; 5: all */
        } huge[] = {
            {1e30f, 1e30f, 4.0f, 5},      /* [-3.5e30, 5.5e30] */
            {-1e30f, 1e30f, 4.0f, 5},     /* [-5.5e30, 3.5e30] */
            {1e30f, 2e30f, 0.0f, 5},      /* [0, 2e30] */
            {-1e30f, 1e30f, 0.0f, -1},    /* [-1.5e30, -0.5e30] */
            {1e30f, 1.0f, 4.0f, -1},      /* far right */
            {-1e30f, 1.0f, 4.0f, -1},     /* far left */
            {FLT_MAX, FLT_MAX, 4.0f, 5},  /* hw = inf: [-inf, inf] */
            {FLT_MAX, FLT_MAX, 0.0f, -1}, /* [FLT_MAX / 2, inf] */
            {-FLT_MAX, FLT_MAX, 0.5f, 0}, /* [-inf, 0]: closed at 0 */
            {-FLT_MAX, FLT_MAX, 0.0f, -1},
            {3e38f, 1e-30f, 4.0f, -1},
            {-3e38f, 1e-30f, 4.0f, -1},
        };
        for (i = 0; i < sizeof huge / sizeof huge[0]; i++) {
            gentrack_box c;
            c.u = huge[i].u;
            c.w = huge[i].w;
            c.v = 5.0f;
            c.h = 1.0f; /* rows 0..1 */
            gentrack_grid_clear(&t.g);
            memset(occ, 0, sizeof occ);
            assert_int_equal(gentrack_grid_mark_box(&t.g, &c, huge[i].inflate),
                             huge[i].cols < 0 ? 0 : 2);
            assert_int_equal(ref_mark(occ, &t, &c, huge[i].inflate), huge[i].cols < 0 ? 0 : 2);
            compare_bits(&t, occ);
            for (x = 0; x < 5; x++)
                assert_int_equal(gentrack_grid_get(&t.g, x, 0),
                                 huge[i].cols == 5 || (huge[i].cols == 0 && x == 0));
            /* the same along y */
            c.v = c.u;
            c.h = c.w;
            c.u = 12.0f;
            c.w = 1.0f; /* column 2 */
            gentrack_grid_clear(&t.g);
            memset(occ, 0, sizeof occ);
            assert_int_equal(gentrack_grid_mark_box(&t.g, &c, huge[i].inflate),
                             huge[i].cols < 0 ? 0 : huge[i].cols == 0 ? 1 : 3);
            (void)ref_mark(occ, &t, &c, huge[i].inflate);
            compare_bits(&t, occ);
        }
    }

    /* invalid boxes and inflation set nothing */
    gentrack_grid_clear(&t.g);
    for (i = 0; i < 3; i++) {
        gentrack_box base = {10, 5, 4, 4}, c;
        c = base;
        c.u = bad[i];
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.1f), 0);
        c = base;
        c.v = bad[i];
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.1f), 0);
        c = base;
        c.w = bad[i];
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.1f), 0);
        c = base;
        c.h = bad[i];
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.1f), 0);
        assert_int_equal(gentrack_grid_mark_box(&t.g, &base, bad[i]), 0);
    }
    {
        const float sizes[] = {0.0f, -0.0f, -1.0f, -1e30f};
        gentrack_box c = {10, 5, 4, 4};
        for (i = 0; i < 4; i++) {
            c.w = sizes[i];
            c.h = 4;
            assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.1f), 0);
            c.w = 4;
            c.h = sizes[i];
            assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.1f), 0);
        }
        c.h = 4;
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, -0.001f), 0);
        assert_int_equal(gentrack_grid_mark_box(&t.g, NULL, 0.1f), 0);
    }
    for (y = 0; y < 3; y++)
        for (x = 0; x < 5; x++)
            assert_int_equal(gentrack_grid_get(&t.g, x, y), 0);
    /* -0.0 inflation is 0 */
    {
        gentrack_box c = {12, 7, 1, 1};
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, -0.0f), 1);
        assert_int_equal(gentrack_grid_get(&t.g, 2, 1), 1);
    }
    tgrid_free(&t);

    /* Edges are rounded to float before the (exact) cell test. Above 2^24
     * floats are 2 apart: with 2^20-pixel cells, column 17 starts at
     * 17825792. u = 17825794, hw = 3 gives x_lo = 17825791 exactly, which
     * rounds (tie to even) to 17825792, so column 16 is NOT marked; u =
     * 17825790, hw = 1 gives x_hi = 17825791 -> 17825792, so column 17 IS. */
    tgrid_make(&t, UINT32_C(1) << 25, 5, UINT32_C(1) << 20);
    assert_int_equal(t.g.cols, 32);
    assert_int_equal(t.g.rows, 1);
    {
        gentrack_box c = {17825794.0f, 2.0f, 6.0f, 2.0f};
        uint8_t row[32];
        assert_true(c.u - (0.5f + 0.0f) * c.w == 17825792.0f);
        gentrack_grid_clear(&t.g);
        memset(row, 0, sizeof row);
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.0f), 1);
        assert_int_equal(ref_mark(row, &t, &c, 0.0f), 1);
        compare_bits(&t, row);
        for (x = 0; x < 32; x++)
            assert_int_equal(gentrack_grid_get(&t.g, x, 0), x == 17);

        c.u = 17825790.0f;
        c.w = 2.0f;
        assert_true(c.u + (0.5f + 0.0f) * c.w == 17825792.0f);
        gentrack_grid_clear(&t.g);
        memset(row, 0, sizeof row);
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.0f), 1);
        assert_int_equal(ref_mark(row, &t, &c, 0.0f), 1);
        compare_bits(&t, row);
        for (x = 0; x < 32; x++)
            assert_int_equal(gentrack_grid_get(&t.g, x, 0), x == 16 || x == 17);

        /* the last column, and the image edge at 2^25 */
        c.u = 33554430.0f;
        c.w = 4.0f; /* [33554428, 33554432]: 2^25 itself is outside */
        gentrack_grid_clear(&t.g);
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.0f), 1);
        for (x = 0; x < 32; x++)
            assert_int_equal(gentrack_grid_get(&t.g, x, 0), x == 31);
        c.u = 33554436.0f; /* [33554434, 33554438] */
        gentrack_grid_clear(&t.g);
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.0f), 0);
        c.u = 33554440.0f; /* floats are 4 apart here */
        c.w = 16.0f;       /* [33554432, 33554448]: starts on the edge */
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.0f), 0);
        c.w = 17.0f; /* x_lo = 33554431.5 exactly, rounded to float: 2^25 */
        assert_true(c.u - (0.5f + 0.0f) * c.w == 33554432.0f);
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.0f), 0);
        c.w = 20.0f; /* x_lo = 33554430 */
        assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.0f), 1);
        for (x = 0; x < 32; x++)
            assert_int_equal(gentrack_grid_get(&t.g, x, 0), x == 31);
    }
    tgrid_free(&t);

    /* word boundaries: runs ending and starting at bits 31/32/63/64 */
    make_cells(&t, 100, 2);
    {
        static const float spans[][2] = {{0, 31}, {31, 32}, {32, 32}, {0, 99}, {63, 64},
                                         {31.5f, 95.5f}, {64, 64}, {33, 62}, {99, 99}};
        for (i = 0; i < sizeof spans / sizeof spans[0]; i++) {
            uint8_t row[200];
            gentrack_box c;
            c.u = (spans[i][0] + spans[i][1]) / 2;
            c.w = spans[i][1] - spans[i][0];
            if (c.w == 0)
                c.w = 1e-3f;
            c.v = 0.5f;
            c.h = 0.25f;
            gentrack_grid_clear(&t.g);
            memset(row, 0, sizeof row);
            assert_int_equal(gentrack_grid_mark_box(&t.g, &c, 0.0f), ref_mark(row, &t, &c, 0.0f));
            compare_bits(&t, row);
        }
    }
    tgrid_free(&t);
}

/* ---- queries ------------------------------------------------------------------------ */

static void test_label_at(void **state)
{
    rng r = {UINT64_C(0xA7A7A7)};
    uint32_t iter;

    (void)state;
    for (iter = 0; iter < 80; iter++) {
        const uint32_t cell = 1u + rng_below(&r, 9);
        const uint32_t width = 1u + rng_below(&r, cell * 50u), height = 1u + rng_below(&r, cell * 50u);
        tgrid t;
        uint8_t *occ;
        uint32_t k, x, y;
        const float W = (float)width, H = (float)height;

        tgrid_make(&t, width, height, cell);
        occ = malloc((size_t)t.g.cols * t.g.rows);
        assert_non_null(occ);
        random_occ(&r, occ, t.g.cols, t.g.rows);
        load(&t, occ);
        label_and_compare(&t, occ);
        for (k = 0; k < 400; k++) {
            float px = (float)rng_range(&r, -0.2 * width - 2, 1.2 * width + 2);
            float py = (float)rng_range(&r, -0.2 * height - 2, 1.2 * height + 2);
            uint32_t want = 0;
            if (rng_below(&r, 4) == 0)
                px = (float)floor(px);
            if (px >= 0 && px < W && py >= 0 && py < H)
                want = gentrack_grid_label_cell(&t.g, (uint32_t)floor((double)px / cell),
                                                (uint32_t)floor((double)py / cell));
            assert_int_equal(gentrack_grid_label_at(&t.g, px, py), want);
        }
        /* edges */
        assert_int_equal(gentrack_grid_label_at(&t.g, W, 0), 0);
        assert_int_equal(gentrack_grid_label_at(&t.g, 0, H), 0);
        assert_int_equal(gentrack_grid_label_at(&t.g, -1e-30f, 0), 0);
        assert_int_equal(gentrack_grid_label_at(&t.g, 0, -1e-30f), 0);
        assert_int_equal(gentrack_grid_label_at(&t.g, -0.0f, -0.0f), gentrack_grid_label_cell(&t.g, 0, 0));
        assert_int_equal(gentrack_grid_label_at(&t.g, nextafterf(W, 0), nextafterf(H, 0)),
                         gentrack_grid_label_cell(&t.g, t.g.cols - 1u, t.g.rows - 1u));
        assert_int_equal(gentrack_grid_label_at(&t.g, (float)NAN, 0), 0);
        assert_int_equal(gentrack_grid_label_at(&t.g, 0, (float)NAN), 0);
        assert_int_equal(gentrack_grid_label_at(&t.g, (float)INFINITY, 0), 0);
        assert_int_equal(gentrack_grid_label_at(&t.g, 0, -(float)INFINITY), 0);
        assert_int_equal(gentrack_grid_label_at(&t.g, 1e30f, 1e30f), 0);
        assert_int_equal(gentrack_grid_label_cell(&t.g, t.g.cols, 0), 0);
        assert_int_equal(gentrack_grid_label_cell(&t.g, 0, t.g.rows), 0);
        assert_int_equal(gentrack_grid_label_cell(&t.g, UINT32_MAX, UINT32_MAX), 0);
        /* labels are only trusted where the bit is set and label() ran */
        for (y = 0; y < t.g.rows; y++)
            for (x = 0; x < t.g.cols; x++)
                if (!occ[(size_t)y * t.g.cols + x])
                    assert_int_equal(gentrack_grid_label_cell(&t.g, x, y), 0);
        gentrack_grid_clear(&t.g);
        for (y = 0; y < t.g.rows; y++)
            for (x = 0; x < t.g.cols; x++)
                assert_int_equal(gentrack_grid_label_cell(&t.g, x, y), 0);
        tgrid_free(&t);
        free(occ);
    }
}

/* Brute-force distinct labels in a pixel rectangle. */
static uint32_t ref_rect(const tgrid *t, float x0, float y0, float x1, float y1, uint16_t *all)
{
    uint32_t x, y, n = 0, L = t->g.n_labels, v;
    uint8_t *seen;

    if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1))
        return 0;
    seen = calloc((size_t)L + 1u, 1);
    assert_non_null(seen);
    for (y = 0; y < t->g.rows; y++) {
        if (!ref_axis(y0, y1, t->height, t->cell, y))
            continue;
        for (x = 0; x < t->g.cols; x++)
            if (ref_axis(x0, x1, t->width, t->cell, x))
                seen[gentrack_grid_label_cell(&t->g, x, y)] = 1;
    }
    for (v = 1; v <= L; v++)
        if (seen[v])
            all[n++] = (uint16_t)v;
    free(seen);
    return n;
}

static void test_labels_in_rect(void **state)
{
    rng r = {UINT64_C(0x5EC7)};
    uint32_t iter, queries = 0, truncs = 0;

    (void)state;
    for (iter = 0; iter < 120; iter++) {
        const uint32_t cell = 1u + rng_below(&r, 6);
        const uint32_t width = 1u + rng_below(&r, cell * 70u), height = 1u + rng_below(&r, cell * 70u);
        tgrid t;
        uint8_t *occ;
        uint16_t *all, *out;
        uint32_t k;

        tgrid_make(&t, width, height, cell);
        occ = malloc((size_t)t.g.cols * t.g.rows);
        assert_non_null(occ);
        random_occ(&r, occ, t.g.cols, t.g.rows);
        load(&t, occ);
        label_and_compare(&t, occ);
        all = malloc(((size_t)t.g.n_labels + 1u) * sizeof *all);
        out = malloc(((size_t)t.g.n_labels + 3u) * sizeof *out);
        assert_non_null(all);
        assert_non_null(out);
        for (k = 0; k < 60; k++) {
            float x0 = rand_coord(&r, -0.3 * width, 1.3 * width, cell);
            float y0 = rand_coord(&r, -0.3 * height, 1.3 * height, cell);
            float x1 = x0 + (float)rng_range(&r, -0.1 * width, 0.7 * width);
            float y1 = y0 + (float)rng_range(&r, -0.1 * height, 0.7 * height);
            uint32_t want, cap, got, i;
            int tr = -1;
            if (rng_below(&r, 10) == 0)
                x1 = x0;
            if (rng_below(&r, 10) == 0)
                y1 = y0;
            want = ref_rect(&t, x0, y0, x1, y1, all);
            cap = rng_below(&r, 2) ? want : rng_below(&r, t.g.n_labels + 3u);
            got = gentrack_grid_labels_in_rect(&t.g, x0, y0, x1, y1, out, cap, &tr);
            assert_int_equal(got, want < cap ? want : cap);
            assert_int_equal(tr, want > cap);
            /* the smallest labels, increasing */
            for (i = 0; i < got; i++)
                assert_int_equal(out[i], all[i]);
            /* truncated may be NULL; cap 0 writes nothing */
            assert_int_equal(gentrack_grid_labels_in_rect(&t.g, x0, y0, x1, y1, out, cap, NULL), got);
            tr = -1;
            assert_int_equal(gentrack_grid_labels_in_rect(&t.g, x0, y0, x1, y1, NULL, 0, &tr), 0);
            assert_int_equal(tr, want > 0);
            queries++;
            truncs += want > cap;
        }
        /* whole image */
        {
            uint32_t want = ref_rect(&t, -1e9f, -1e9f, 1e9f, 1e9f, all);
            int tr = -1;
            assert_int_equal(want, t.g.n_labels);
            assert_int_equal(gentrack_grid_labels_in_rect(&t.g, -1e9f, -1e9f, 1e9f, 1e9f, out,
                                                          t.g.n_labels + 2u, &tr),
                             want);
            assert_int_equal(tr, 0);
        }
        /* non-finite and empty rectangles */
        {
            const float nan = (float)NAN, inf = (float)INFINITY;
            int tr = -1;
            assert_int_equal(gentrack_grid_labels_in_rect(&t.g, nan, 0, 10, 10, out, 4, &tr), 0);
            assert_int_equal(tr, 0);
            assert_int_equal(gentrack_grid_labels_in_rect(&t.g, 0, 0, inf, 10, out, 4, &tr), 0);
            assert_int_equal(gentrack_grid_labels_in_rect(&t.g, -inf, 0, 10, 10, out, 4, &tr), 0);
            assert_int_equal(gentrack_grid_labels_in_rect(&t.g, 0, nan, 10, nan, out, 4, &tr), 0);
            assert_int_equal(gentrack_grid_labels_in_rect(&t.g, 10, 0, 9, 10, out, 4, &tr), 0);
            assert_int_equal(gentrack_grid_labels_in_rect(&t.g, 0, 10, 10, 9, out, 4, &tr), 0);
            assert_int_equal(gentrack_grid_labels_in_rect(&t.g, (float)width, 0, 1e9f, 1e9f, out,
                                                          4, &tr),
                             0);
            assert_int_equal(tr, 0);
        }
        tgrid_free(&t);
        free(occ);
        free(all);
        free(out);
    }
    print_message("rect queries: %u, %u truncated\n", (unsigned)queries, (unsigned)truncs);
    assert_true(truncs > 100);
}

/* Padding bits past the last column (never set by the grid itself, but the
 * bitset is plain memory) are ignored by every reader and never make the
 * labeller write past a row. */
static void test_padding_ignored(void **state)
{
    static const uint32_t widths[] = {1, 5, 31, 33, 37, 63, 65};
    rng r = {UINT64_C(0xDADA)};
    size_t d;

    (void)state;
    for (d = 0; d < sizeof widths / sizeof widths[0]; d++) {
        const uint32_t cols = widths[d], rows = 6;
        uint8_t occ[65 * 6];
        uint16_t out[16];
        tgrid t;
        uint32_t y, want;
        int tr;

        make_cells(&t, cols, rows);
        random_occ(&r, occ, cols, rows);
        occ[cols - 1u] = 1;
        occ[(size_t)(rows - 1u) * cols + cols - 1u] = 1;
        load(&t, occ);
        for (y = 0; y < rows; y++)
            t.g.bits[(size_t)y * t.g.words_per_row + t.g.words_per_row - 1u] |=
                (uint32_t)~last_mask_for_test(cols);
        label_and_compare(&t, occ);
        want = t.g.n_labels;
        assert_int_equal(gentrack_grid_labels_in_rect(&t.g, -10, -10, 1e6f, 1e6f, out,
                                                      16, &tr),
                         want < 16 ? want : 16);
        assert_int_equal(gentrack_grid_label_cell(&t.g, cols, 0), 0);
        assert_int_equal(gentrack_grid_label_at(&t.g, (float)cols + 0.5f, 0.5f), 0);
        tgrid_free(&t);
    }
}

/* ---- guards -------------------------------------------------------------------------- */

static void test_guards(void **state)
{
    rng r = {UINT64_C(0x600DF00D)};
    uint32_t iter;

    (void)state;
    for (iter = 0; iter < 40; iter++) {
        const uint32_t cell = 1u + rng_below(&r, 6);
        const uint32_t width = 1u + rng_below(&r, 400), height = 1u + rng_below(&r, 300);
        tgrid t;
        uint32_t op;
        uint16_t out[8];
        int tr;

        tgrid_make(&t, width, height, cell);
        for (op = 0; op < 300; op++) {
            switch (rng_below(&r, 7)) {
            case 0: {
                gentrack_box b;
                b.u = rand_coord(&r, -2.0 * width, 3.0 * width, cell);
                b.v = rand_coord(&r, -2.0 * height, 3.0 * height, cell);
                b.w = rand_size(&r, width, cell);
                b.h = rand_size(&r, height, cell);
                (void)gentrack_grid_mark_box(&t.g, &b, rand_inflate(&r));
                break;
            }
            case 1:
                gentrack_grid_set(&t.g, rng_below(&r, t.g.cols + 40u), rng_below(&r, t.g.rows + 40u));
                break;
            case 2:
                (void)gentrack_grid_label(&t.g);
                break;
            case 3:
                (void)gentrack_grid_labels_in_rect(&t.g, (float)rng_range(&r, -100, width + 100.0),
                                                   (float)rng_range(&r, -100, height + 100.0),
                                                   (float)rng_range(&r, -100, width + 100.0),
                                                   (float)rng_range(&r, -100, height + 100.0), out,
                                                   rng_below(&r, 9), &tr);
                break;
            case 4:
                (void)gentrack_grid_label_at(&t.g, (float)rng_range(&r, -100, width + 100.0),
                                             (float)rng_range(&r, -100, height + 100.0));
                break;
            case 5:
                if (rng_below(&r, 8) == 0)
                    gentrack_grid_clear(&t.g);
                break;
            default:
                (void)gentrack_grid_label_cell(&t.g, rng_below(&r, t.g.cols + 40u),
                                               rng_below(&r, t.g.rows + 40u));
                break;
            }
        }
        (void)gentrack_grid_label(&t.g);
        tgrid_free(&t); /* checks sentinel and guard bytes */
    }
}

/* ---- realistic size ------------------------------------------------------------------ */

static void test_realistic(void **state)
{
    rng r = {UINT64_C(0x1920108005)};
    tgrid t;
    uint8_t *occ;
    uint16_t out[64], all[2048];
    uint32_t frame, clusters = 0;
    size_t n;

    (void)state;
    tgrid_make(&t, 1920, 1080, 5);
    assert_int_equal(t.g.cols, 384);
    assert_int_equal(t.g.rows, 216);
    n = (size_t)t.g.cols * t.g.rows;
    occ = malloc(n);
    assert_non_null(occ);
    for (frame = 0; frame < 6; frame++) {
        gentrack_box boxes[60];
        const float inflate = 0.1f + 0.05f * (float)frame;
        uint32_t k;

        memset(occ, 0, n);
        gentrack_grid_clear(&t.g);
        for (k = 0; k < 60; k++) {
            gentrack_box *b = &boxes[k];
            b->w = (float)rng_range(&r, 15.0, 110.0);
            b->h = b->w * (float)rng_range(&r, 2.0, 3.0);
            /* some partly outside the frame, as real detectors emit */
            b->u = (float)rng_range(&r, -40.0, 1960.0);
            b->v = (float)rng_range(&r, -60.0, 1140.0);
            assert_int_equal(gentrack_grid_mark_box(&t.g, b, inflate), ref_mark(occ, &t, b, inflate));
        }
        compare_bits(&t, occ);
        label_and_compare(&t, occ);
        clusters += t.g.n_labels;
        /* each detection's expanded region maps to the clusters it touches */
        for (k = 0; k < 60; k++) {
            const gentrack_box *b = &boxes[k];
            const float hw = (0.5f + inflate) * b->w, hh = (0.5f + inflate) * b->h;
            float qx0 = b->u - hw, qy0 = b->v - hh, qx1 = b->u + hw, qy1 = b->v + hh;
            uint32_t want, got, i, pass;
            int tr;
            for (pass = 0; pass < 2; pass++) {
                want = ref_rect(&t, qx0, qy0, qx1, qy1, all);
                got = gentrack_grid_labels_in_rect(&t.g, qx0, qy0, qx1, qy1, out, 64, &tr);
                assert_int_equal(got, want);
                assert_int_equal(tr, 0);
                for (i = 0; i < got; i++)
                    assert_int_equal(out[i], all[i]);
                /* shrunk a little, the region lies inside what the box marked:
                 * exactly one cluster when it meets the image */
                qx0 += 0.01f;
                qy0 += 0.01f;
                qx1 -= 0.01f;
                qy1 -= 0.01f;
            }
            assert_true(got <= 1);
            /* its centre, when inside the image, reads that cluster */
            if (b->u >= 0 && b->u < 1920 && b->v >= 0 && b->v < 1080) {
                assert_int_equal(got, 1);
                assert_int_equal(gentrack_grid_label_at(&t.g, b->u, b->v), out[0]);
            }
        }
    }
    print_message("realistic: 6 frames of 60 boxes on 384x216, %u clusters\n", (unsigned)clusters);
    tgrid_free(&t);
    free(occ);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_capacity),
        cmocka_unit_test(test_layout),
        cmocka_unit_test(test_label_fixed),
        cmocka_unit_test(test_label_exhaustive),
        cmocka_unit_test(test_label_random),
        cmocka_unit_test(test_label_capacity_stress),
        cmocka_unit_test(test_label_limit),
        cmocka_unit_test(test_mark_fixed),
        cmocka_unit_test(test_mark_random),
        cmocka_unit_test(test_mark_union),
        cmocka_unit_test(test_label_at),
        cmocka_unit_test(test_labels_in_rect),
        cmocka_unit_test(test_padding_ignored),
        cmocka_unit_test(test_guards),
        cmocka_unit_test(test_realistic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
