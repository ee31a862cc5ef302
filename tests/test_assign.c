/* Tests of the rectangular assignment solver (src/assign.c).
 *
 * Optimality is checked against two independent references: exhaustive
 * enumeration of every partial matching for sides up to 7, and a textbook
 * Hungarian method (potentials form) in double on the explicitly built
 * extended matrix (square (r + c) x (r + c), or r x (r + c) for the largest
 * cases) for sides up to 150. Random instances come from a test-local
 * splitmix64 with fixed seeds. The solver computes in float, so objectives
 * are compared with a float-justified tolerance (objective_tol) and the
 * reported total with one for a compensated float sum (check_matching). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "assign.h"

/* ---- test-local PRNG ----------------------------------------------------- */

typedef struct test_rng {
    uint64_t s;
} test_rng;

static uint64_t rng_next(test_rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static uint32_t rng_below(test_rng *r, uint32_t n)
{
    return n == 0 ? 0 : (uint32_t)(rng_next(r) % n);
}

static double rng_unit(test_rng *r)
{
    return (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

static float rng_range(test_rng *r, double lo, double hi)
{
    return (float)(lo + (hi - lo) * rng_unit(r));
}

/* ---- instances ----------------------------------------------------------- */

typedef struct instance {
    uint32_t rows, cols, stride;
    float ceiling;
    float *cost;   /* rows * stride */
    uint8_t *mask; /* rows * stride, or NULL */
} instance;

enum { MODE_REAL, MODE_INT, MODE_EXTREME, MODE_COUNT };

/* Fills inst (buffers already allocated for rows * stride). Kinds of
 * entries: ordinary (some negative), masked, +inf, -inf, NaN, above the
 * ceiling, and exactly the ceiling. MODE_INT makes many exact ties;
 * MODE_EXTREME uses magnitudes up to FLT_MAX. */
static void fill_instance(test_rng *r, instance *inst, int mode)
{
    uint32_t i, j;
    const double p_forbid = (double)rng_below(r, 5) * 0.2; /* 0 .. 0.8 */
    switch (mode) {
    case MODE_INT:
        inst->ceiling = (float)(1 + rng_below(r, 4));
        break;
    case MODE_EXTREME:
        inst->ceiling = rng_below(r, 3) == 0 ? FLT_MAX : rng_range(r, 1e-30, 1e30);
        break;
    default:
        inst->ceiling = rng_range(r, 0.05, 2.0);
        break;
    }
    for (i = 0; i < inst->rows; i++) {
        for (j = 0; j < inst->stride; j++) {
            const size_t k = (size_t)i * inst->stride + j;
            float c;
            if (j >= inst->cols) {
                /* padding past cols: attractive, so reading it would show */
                inst->cost[k] = -1000.0f;
                if (inst->mask != NULL)
                    inst->mask[k] = 1;
                continue;
            }
            switch (mode) {
            case MODE_INT:
                c = (float)((int)rng_below(r, 9) - 3);
                break;
            case MODE_EXTREME: {
                const uint32_t pick = rng_below(r, 6);
                if (pick == 0)
                    c = FLT_MAX;
                else if (pick == 1)
                    c = -FLT_MAX;
                else
                    c = rng_range(r, -1.0, 1.0) * powf(10.0f, (float)rng_below(r, 61) - 30.0f);
                break;
            }
            default:
                c = rng_range(r, -0.5, 2.0);
                break;
            }
            if (rng_unit(r) < p_forbid) {
                switch (rng_below(r, 5)) {
                case 0: c = INFINITY; break;
                case 1: c = -INFINITY; break;
                case 2: c = NAN; break;
                case 3: c = inst->ceiling * 1.5f + 1.0f; break;
                default: c = inst->ceiling; break; /* allowed, on the edge */
                }
            }
            inst->cost[k] = c;
            if (inst->mask != NULL)
                inst->mask[k] = (uint8_t)(rng_unit(r) < p_forbid * 0.5 ? 0 : 1 + rng_below(r, 255));
        }
    }
}

static int pair_allowed(const instance *inst, uint32_t i, uint32_t j)
{
    const size_t k = (size_t)i * inst->stride + j;
    const float c = inst->cost[k];
    if (inst->mask != NULL && inst->mask[k] == 0)
        return 0;
    return isfinite(c) && c <= inst->ceiling;
}

/* Checks that the outputs form a valid matching of allowed pairs and that
 * the result fields agree with it; returns the objective in double. */
static double check_matching(const instance *inst, const int32_t *r2c, const int32_t *c2r,
                             const gentrack_assign_result *res)
{
    uint32_t i, j, matched = 0;
    double sum = 0.0, abs_sum = 0.0, objective;
    for (i = 0; i < inst->rows; i++) {
        const int32_t c = r2c[i];
        assert_true(c >= -1 && c < (int32_t)inst->cols);
        if (c >= 0) {
            const double x = (double)inst->cost[(size_t)i * inst->stride + (uint32_t)c];
            assert_int_equal(c2r[c], (int32_t)i);
            assert_true(pair_allowed(inst, i, (uint32_t)c));
            sum += x;
            abs_sum += fabs(x);
            matched++;
        }
    }
    for (j = 0; j < inst->cols; j++) {
        const int32_t rr = c2r[j];
        assert_true(rr >= -1 && rr < (int32_t)inst->rows);
        if (rr >= 0)
            assert_int_equal(r2c[rr], (int32_t)j);
    }
    assert_int_equal(res->matched, matched);
    {
        /* total is a Kahan-compensated float sum: off by at most
         * (2u + O(n u^2)) * sum |x| with u = 2^-24 (Higham, Accuracy and
         * Stability of Numerical Algorithms, 4.3), plus, when the solver
         * scales a huge problem by 2^-32, under 1e-35 per term lost to
         * subnormals. 2.5e-7 is just above 2u = 1.19e-7, tight enough that
         * an uncompensated sum fails. It is +-inf only when the exact sum
         * is (about) beyond float range. */
        const double tol = 2.5e-7 * abs_sum + 1e-30;
        const double got = (double)res->total;
        assert_false(isnan(res->total));
        if (isinf(res->total)) {
            assert_true((got > 0.0) == (sum > 0.0));
            assert_true(fabs(sum) >= (double)FLT_MAX - tol);
        } else {
            assert_true(fabs(got - sum) <= tol);
        }
    }
    objective = sum + (double)inst->ceiling * (double)(inst->rows - matched);
    return objective;
}

/* Tolerance for comparing an objective with a double-precision reference.
 * The solver works in float: its potentials and path lengths are sums of
 * costs, bounded in magnitude by S = sum over rows of max(ceiling, largest
 * allowed |cost| of the row), the largest magnitude any objective can have,
 * and every dual update rounds them by up to an ulp or so; alternatives
 * closer than the accumulated rounding may be ranked either way. The
 * tolerance 1e-6 * (1 + S) is about 17 ulps of S. Observed on these tests:
 * objectives identical to the references on every MODE_REAL and MODE_INT
 * instance, and at most about 1e-8 * S (a fraction of an ulp of S) on the
 * near-tie and MODE_EXTREME instances, so the margin is about 100x, while
 * a solver whose dual updates are off by 0.1% already fails. */
static double objective_tol(const instance *inst)
{
    double s = 0.0;
    uint32_t i, j;
    for (i = 0; i < inst->rows; i++) {
        double m = (double)inst->ceiling;
        for (j = 0; j < inst->cols; j++) {
            if (pair_allowed(inst, i, j)) {
                const double a = fabs((double)inst->cost[(size_t)i * inst->stride + j]);
                m = a > m ? a : m;
            }
        }
        s += m;
    }
    return 1e-6 * (1.0 + s);
}

/* ---- reference 1: exhaustive enumeration ------------------------------- */

typedef struct brute {
    const instance *inst;
    double best;
} brute;

static void brute_rec(brute *b, uint32_t row, uint32_t used, double acc)
{
    const instance *inst = b->inst;
    uint32_t j;
    if (row == inst->rows) {
        if (acc < b->best)
            b->best = acc;
        return;
    }
    brute_rec(b, row + 1, used, acc + (double)inst->ceiling);
    for (j = 0; j < inst->cols; j++)
        if (!(used & (1u << j)) && pair_allowed(inst, row, j))
            brute_rec(b, row + 1, used | (1u << j),
                      acc + (double)inst->cost[(size_t)row * inst->stride + j]);
}

static double brute_force(const instance *inst)
{
    brute b;
    b.inst = inst;
    b.best = INFINITY;
    brute_rec(&b, 0, 0, 0.0);
    return b.best;
}

/* ---- reference 2: Hungarian method on an explicit extended matrix ------ */

/* Builds the extended problem explicitly: the real block (BIG when
 * forbidden) and row i's dummy column c + i at the ceiling (BIG for every
 * other row). square = 1 adds c dummy rows that absorb unmatched columns at
 * cost 0, giving the textbook (r + c) x (r + c) reduction; square = 0 keeps
 * the r x (r + c) matrix, which the rectangular method below also solves
 * and is several times cheaper for the largest cases. The solver is the
 * classic O(n^2 m) potentials form for n <= m (1-based, column 0 is the
 * virtual start), in double. */
static double hungarian_reference(const instance *inst, int square, int *used_big)
{
    const double BIG = 1e15;
    const uint32_t r = inst->rows, c = inst->cols, m = r + c, n = square ? m : r;
    double *a = malloc(sizeof(double) * (size_t)n * m);
    double *u = calloc(n + 1, sizeof(double));
    double *v = calloc(m + 1, sizeof(double));
    double *minv = malloc(sizeof(double) * (m + 1));
    int *p = calloc(m + 1, sizeof(int));
    int *way = calloc(m + 1, sizeof(int));
    char *used = malloc(m + 1);
    uint32_t i, j;
    double total = 0.0;

    assert_non_null(a);
    assert_non_null(u);
    assert_non_null(v);
    assert_non_null(minv);
    assert_non_null(p);
    assert_non_null(way);
    assert_non_null(used);
    for (i = 0; i < n; i++) {
        for (j = 0; j < m; j++) {
            double x;
            if (i < r && j < c)
                x = pair_allowed(inst, i, j) ? (double)inst->cost[(size_t)i * inst->stride + j] : BIG;
            else if (i < r)
                x = (j - c == i) ? (double)inst->ceiling : BIG;
            else
                x = 0.0;
            a[(size_t)i * m + j] = x;
        }
    }
    for (i = 1; i <= n; i++) {
        int j0 = 0;
        p[0] = (int)i;
        for (j = 0; j <= m; j++) {
            minv[j] = INFINITY;
            used[j] = 0;
        }
        do {
            const int i0 = p[j0];
            double delta = INFINITY;
            int j1 = 0;
            used[j0] = 1;
            for (j = 1; j <= m; j++) {
                if (!used[j]) {
                    const double cur = a[(size_t)(i0 - 1) * m + (j - 1)] - u[i0] - v[j];
                    if (cur < minv[j]) {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if (minv[j] < delta) {
                        delta = minv[j];
                        j1 = (int)j;
                    }
                }
            }
            for (j = 0; j <= m; j++) {
                if (used[j]) {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
        } while (p[j0] != 0);
        do {
            const int j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
        } while (j0 != 0);
    }
    *used_big = 0;
    for (j = 1; j <= m; j++) {
        double x;
        if (p[j] == 0)
            continue; /* column left free (rectangular form only) */
        x = a[(size_t)(p[j] - 1) * m + (j - 1)];
        if (x >= BIG)
            *used_big = 1;
        total += x;
    }
    free(a);
    free(u);
    free(v);
    free(minv);
    free(p);
    free(way);
    free(used);
    return total;
}

/* ---- helpers ------------------------------------------------------------- */

typedef struct buffers {
    instance inst;
    void *ws;
    size_t ws_size;
    int32_t *r2c, *c2r;
} buffers;

static void buffers_alloc(buffers *b, uint32_t max_rows, uint32_t max_stride)
{
    const size_t cells = (size_t)(max_rows ? max_rows : 1) * (max_stride ? max_stride : 1);
    memset(b, 0, sizeof(*b));
    b->inst.cost = malloc(sizeof(float) * cells);
    b->inst.mask = malloc(cells);
    b->ws_size = gentrack_assign_workspace_size(max_rows ? max_rows : 1, max_stride ? max_stride : 1);
    b->ws = malloc(b->ws_size);
    b->r2c = malloc(sizeof(int32_t) * (max_rows + 1));
    b->c2r = malloc(sizeof(int32_t) * (max_stride + 1));
    assert_non_null(b->inst.cost);
    assert_non_null(b->inst.mask);
    assert_true(b->ws_size > 0);
    assert_non_null(b->ws);
    assert_non_null(b->r2c);
    assert_non_null(b->c2r);
}

static void buffers_free(buffers *b)
{
    free(b->inst.cost);
    free(b->inst.mask);
    free(b->ws);
    free(b->r2c);
    free(b->c2r);
}

static gentrack_status solve_inst(const instance *inst, void *ws, size_t ws_size, int32_t *r2c,
                                  int32_t *c2r, gentrack_assign_result *res)
{
    return gentrack_assign_solve(inst->cost, inst->mask, inst->rows, inst->cols, inst->stride,
                                 inst->ceiling, ws, ws_size, r2c, c2r, res);
}

/* ---- 1. brute-force optimality ----------------------------------------- */

static void test_brute_force_optimality(void **state)
{
    test_rng rng = {0x5EED0001u};
    buffers b;
    int n;
    (void)state;
    buffers_alloc(&b, 7, 9);
    for (n = 0; n < 5000; n++) {
        instance *inst = &b.inst;
        uint8_t *mask_buf = b.inst.mask;
        gentrack_assign_result res;
        double expect, got;
        const int mode = (int)rng_below(&rng, 10) < 6 ? MODE_REAL
                         : (rng_below(&rng, 3) != 0 ? MODE_INT : MODE_EXTREME);
        inst->rows = rng_below(&rng, 8);
        inst->cols = rng_below(&rng, 8);
        inst->stride = inst->cols + rng_below(&rng, 3);
        inst->mask = rng_below(&rng, 4) == 0 ? NULL : mask_buf;
        fill_instance(&rng, inst, mode);
        /* the workspace is scratch: stale garbage must not matter */
        memset(b.ws, (int)rng_below(&rng, 256), b.ws_size);
        assert_int_equal(solve_inst(inst, b.ws, b.ws_size, b.r2c, b.c2r, &res), GENTRACK_OK);
        got = check_matching(inst, b.r2c, b.c2r, &res);
        expect = brute_force(inst);
        assert_true(fabs(got - expect) <= objective_tol(inst));
        inst->mask = mask_buf;
    }
    buffers_free(&b);
}

/* ---- 2. larger instances against the Hungarian reference --------------- */

static void run_reference_case(test_rng *rng, buffers *b, uint32_t rows, uint32_t cols,
                               int square)
{
    instance *inst = &b->inst;
    uint8_t *mask_buf = b->inst.mask;
    gentrack_assign_result res;
    double expect, got;
    int used_big;
    const int mode = rng_below(rng, 4) == 0 ? MODE_INT : MODE_REAL;
    inst->rows = rows;
    inst->cols = cols;
    inst->stride = cols + rng_below(rng, 2);
    inst->mask = rng_below(rng, 3) == 0 ? NULL : mask_buf;
    fill_instance(rng, inst, mode);
    assert_int_equal(solve_inst(inst, b->ws, b->ws_size, b->r2c, b->c2r, &res), GENTRACK_OK);
    got = check_matching(inst, b->r2c, b->c2r, &res);
    expect = hungarian_reference(inst, square, &used_big);
    assert_false(used_big);
    assert_true(fabs(got - expect) <= objective_tol(inst));
    inst->mask = mask_buf;
}

static void test_reference_large(void **state)
{
    static const uint32_t fixed[][2] = {
        {150, 150}, {150, 150}, {40, 120}, {40, 120}, {40, 120},
        {120, 40}, {120, 40}, {120, 40}, {1, 150}, {150, 1}, {100, 100}};
    test_rng rng = {0x5EED0002u};
    buffers b;
    size_t k;
    int n;
    (void)state;
    buffers_alloc(&b, 150, 151);
    for (k = 0; k < sizeof(fixed) / sizeof(fixed[0]); k++)
        run_reference_case(&rng, &b, fixed[k][0], fixed[k][1], 0);
    run_reference_case(&rng, &b, 60, 60, 1);
    run_reference_case(&rng, &b, 30, 90, 1);
    run_reference_case(&rng, &b, 90, 30, 1);
    for (n = 0; n < 300; n++)
        run_reference_case(&rng, &b, 1 + rng_below(&rng, 32), 1 + rng_below(&rng, 32), 1);
    buffers_free(&b);
}

/* ---- 3. edge cases and bad input ----------------------------------------- */

static uint64_t ws_buf[4096]; /* 8-byte aligned scratch for small tests */

static void test_known_small(void **state)
{
    /* classic 3x3: optimum 1 + 2 + 2 = 5 */
    const float c3[9] = {4, 1, 3, 2, 0, 5, 3, 2, 2};
    /* greedy would take (0,0) and leave row 1 out; optimum crosses */
    const float c2[4] = {0.1f, 0.2f, 0.15f, INFINITY};
    /* one column, two rows: the cheaper row gets it */
    const float c21[2] = {0.4f, 0.1f};
    int32_t r2c[3], c2r[3];
    gentrack_assign_result res;
    (void)state;

    assert_int_equal(gentrack_assign_solve(c3, NULL, 3, 3, 3, 10.0f, ws_buf, sizeof(ws_buf), r2c,
                                           c2r, &res), GENTRACK_OK);
    assert_int_equal(res.matched, 3);
    assert_true(res.total == 5.0f);
    assert_int_equal(r2c[0], 1);
    assert_int_equal(r2c[1], 0);
    assert_int_equal(r2c[2], 2);

    assert_int_equal(gentrack_assign_solve(c2, NULL, 2, 2, 2, 1.0f, ws_buf, sizeof(ws_buf), r2c,
                                           c2r, &res), GENTRACK_OK);
    assert_int_equal(res.matched, 2);
    assert_int_equal(r2c[0], 1);
    assert_int_equal(r2c[1], 0);
    assert_true(fabsf(res.total - 0.35f) < 1e-6f);

    assert_int_equal(gentrack_assign_solve(c21, NULL, 2, 1, 1, 0.5f, ws_buf, sizeof(ws_buf), r2c,
                                           c2r, &res), GENTRACK_OK);
    assert_int_equal(res.matched, 1);
    assert_int_equal(r2c[0], -1);
    assert_int_equal(r2c[1], 0);
    assert_int_equal(c2r[0], 1);

    /* 0.9 is above the ceiling, so only column 0 can be used */
    {
        const float c[4] = {0.1f, 0.9f, 0.1f, 0.9f};
        assert_int_equal(gentrack_assign_solve(c, NULL, 2, 2, 2, 0.5f, ws_buf, sizeof(ws_buf), r2c,
                                               c2r, &res), GENTRACK_OK);
        assert_int_equal(res.matched, 1);
        assert_true(fabsf(res.total - 0.1f) < 1e-7f);
    }
}

static void test_all_forbidden(void **state)
{
    float cost[12];
    uint8_t mask[12];
    int32_t r2c[3], c2r[4];
    gentrack_assign_result res;
    int variant, k;
    (void)state;
    for (variant = 0; variant < 5; variant++) {
        const uint8_t *m = NULL;
        for (k = 0; k < 12; k++) {
            cost[k] = 0.1f;
            mask[k] = 1;
        }
        for (k = 0; k < 12; k++) {
            switch (variant) {
            case 0: mask[k] = 0; m = mask; break;
            case 1: cost[k] = 2.0f; break;
            case 2: cost[k] = NAN; break;
            case 3: cost[k] = INFINITY; break;
            default: cost[k] = -INFINITY; break;
            }
        }
        memset(r2c, 0x55, sizeof(r2c));
        memset(c2r, 0x55, sizeof(c2r));
        assert_int_equal(gentrack_assign_solve(cost, m, 3, 4, 4, 1.0f, ws_buf, sizeof(ws_buf), r2c,
                                               c2r, &res), GENTRACK_OK);
        assert_int_equal(res.matched, 0);
        assert_true(res.total == 0.0f);
        for (k = 0; k < 3; k++)
            assert_int_equal(r2c[k], -1);
        for (k = 0; k < 4; k++)
            assert_int_equal(c2r[k], -1);
    }
}

static void test_empty_sides(void **state)
{
    int32_t r2c[5], c2r[5];
    gentrack_assign_result res;
    int k;
    (void)state;

    /* rows == 0: cost may be NULL and the workspace may have size 0 */
    memset(c2r, 0x55, sizeof(c2r));
    res.total = 7.0f;
    res.matched = 7;
    assert_int_equal(gentrack_assign_solve(NULL, NULL, 0, 5, 0, 1.0f, ws_buf, 0, r2c, c2r, &res),
                     GENTRACK_OK);
    assert_int_equal(res.matched, 0);
    assert_true(res.total == 0.0f);
    for (k = 0; k < 5; k++)
        assert_int_equal(c2r[k], -1);

    /* cols == 0 */
    memset(r2c, 0x55, sizeof(r2c));
    res.matched = 7;
    assert_int_equal(gentrack_assign_solve(NULL, NULL, 5, 0, 0, 1.0f, ws_buf, 0, r2c, c2r, &res),
                     GENTRACK_OK);
    assert_int_equal(res.matched, 0);
    assert_true(res.total == 0.0f);
    for (k = 0; k < 5; k++)
        assert_int_equal(r2c[k], -1);

    /* both, and NULL outputs */
    assert_int_equal(gentrack_assign_solve(NULL, NULL, 0, 0, 0, 1.0f, ws_buf, 0, NULL, NULL, &res),
                     GENTRACK_OK);
    assert_int_equal(res.matched, 0);

    assert_int_equal(gentrack_assign_workspace_size(0, 5), 0);
    assert_int_equal(gentrack_assign_workspace_size(5, 0), 0);
    assert_int_equal(gentrack_assign_workspace_size(0, 0), 0);
}

/* Calls that must fail leave every output and the workspace untouched. */
static void expect_rejected(gentrack_status want, const float *cost, const uint8_t *mask,
                            uint32_t rows, uint32_t cols, uint32_t stride, float ceiling,
                            void *ws, size_t ws_size)
{
    int32_t r2c[8], c2r[8];
    gentrack_assign_result res;
    uint8_t ws_copy[512];
    size_t copy = ws != NULL && ws_size < sizeof(ws_copy) ? ws_size : 0;
    int k;
    memset(r2c, 0x5A, sizeof(r2c));
    memset(c2r, 0x5A, sizeof(c2r));
    res.total = 123.0f;
    res.matched = 77;
    if (copy)
        memcpy(ws_copy, ws, copy);
    assert_int_equal(gentrack_assign_solve(cost, mask, rows, cols, stride, ceiling, ws, ws_size,
                                           r2c, c2r, &res), want);
    for (k = 0; k < 8; k++) {
        assert_int_equal(r2c[k], (int32_t)0x5A5A5A5A);
        assert_int_equal(c2r[k], (int32_t)0x5A5A5A5A);
    }
    assert_true(res.total == 123.0f);
    assert_int_equal(res.matched, 77);
    if (copy)
        assert_memory_equal(ws_copy, ws, copy);
}

static void test_bad_arguments(void **state)
{
    const float cost[16] = {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f,
                            0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f};
    const size_t need = gentrack_assign_workspace_size(4, 4);
    uint8_t *ws = (uint8_t *)ws_buf;
    int32_t r2c[4];
    gentrack_assign_result res;
    (void)state;

    assert_true(need > 0 && need + 16 <= sizeof(ws_buf));
    memset(ws_buf, 0x3C, sizeof(ws_buf));

    /* NULL pointers */
    expect_rejected(GENTRACK_ERR_NULL, NULL, NULL, 4, 4, 4, 1.0f, ws, need);
    expect_rejected(GENTRACK_ERR_NULL, cost, NULL, 4, 4, 4, 1.0f, NULL, need);
    expect_rejected(GENTRACK_ERR_NULL, NULL, NULL, 0, 4, 4, 1.0f, NULL, 0);
    assert_int_equal(gentrack_assign_solve(cost, NULL, 4, 4, 4, 1.0f, ws, need, r2c, NULL, NULL),
                     GENTRACK_ERR_NULL);

    /* workspace one byte short, or sized for a smaller problem */
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, 1.0f, ws, need - 1);
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, 1.0f, ws,
                    gentrack_assign_workspace_size(3, 4));
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, 1.0f, ws,
                    gentrack_assign_workspace_size(4, 3));
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, 1.0f, ws, 0);

    /* misaligned workspace */
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, 1.0f, ws + 1, need);
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, 1.0f, ws + 4, need);

    /* stride */
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 3, 1.0f, ws, need);
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 0, 1.0f, ws, need);

    /* ceiling */
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, 0.0f, ws, need);
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, -0.0f, ws, need);
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, -1.0f, ws, need);
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, NAN, ws, need);
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, INFINITY, ws, need);
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, 4, 4, -INFINITY, ws, need);
    /* the ceiling check applies to empty problems as well */
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, NULL, NULL, 0, 4, 4, NAN, ws, need);

    /* sizes above the limit are rejected whatever the workspace */
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, GENTRACK_SOLVER_LIMIT * 8u + 1u, 4, 4,
                    1.0f, ws, SIZE_MAX);
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, cost, NULL, 4, GENTRACK_SOLVER_LIMIT * 8u + 1u,
                    GENTRACK_SOLVER_LIMIT * 8u + 1u, 1.0f, ws, SIZE_MAX);
    expect_rejected(GENTRACK_ERR_BAD_ARGUMENT, NULL, NULL, 0, UINT32_MAX, UINT32_MAX, 1.0f, ws,
                    SIZE_MAX);

    /* tiny and huge positive ceilings are fine */
    assert_int_equal(gentrack_assign_solve(cost, NULL, 4, 4, 4, FLT_MAX, ws, need, r2c, NULL, &res),
                     GENTRACK_OK);
    assert_int_equal(res.matched, 4);
    assert_int_equal(gentrack_assign_solve(cost, NULL, 4, 4, 4, 1e-30f, ws, need, r2c, NULL, &res),
                     GENTRACK_OK);
    assert_int_equal(res.matched, 0);
}

static void test_workspace_size(void **state)
{
    const uint32_t lim = GENTRACK_SOLVER_LIMIT * 8u;
    uint32_t r, c;
    (void)state;
    assert_true(gentrack_assign_workspace_size(1, 1) > 0);
    assert_true(gentrack_assign_workspace_size(lim, lim) > 0);
    assert_int_equal(gentrack_assign_workspace_size(lim + 1u, 1), 0);
    assert_int_equal(gentrack_assign_workspace_size(1, lim + 1u), 0);
    assert_int_equal(gentrack_assign_workspace_size(UINT32_MAX, UINT32_MAX), 0);
    assert_int_equal(gentrack_assign_workspace_size(UINT32_MAX, 1), 0);
    assert_int_equal(gentrack_assign_workspace_size(1, UINT32_MAX), 0);
    assert_int_equal(gentrack_assign_workspace_size(0x80000000u, 0x80000000u), 0);
    /* O(r + c), a multiple of 8, strictly monotone in both sides */
    for (r = 1; r < 40; r++) {
        for (c = 1; c < 40; c++) {
            const size_t s = gentrack_assign_workspace_size(r, c);
            assert_int_equal(s % 8u, 0);
            assert_true(s <= 64u + 40u * ((size_t)r + c));
            assert_true(gentrack_assign_workspace_size(r + 1, c) > s);
            assert_true(gentrack_assign_workspace_size(r, c + 1) > s);
        }
    }
    assert_true(gentrack_assign_workspace_size(lim, lim) <= 64u + 40u * 2u * (size_t)lim);
}

static void test_capacity_reuse(void **state)
{
    /* a workspace sized for 6 x 9 solves every smaller problem */
    test_rng rng = {0x5EED0003u};
    buffers b;
    const size_t need = gentrack_assign_workspace_size(6, 9);
    uint32_t r, c;
    (void)state;
    buffers_alloc(&b, 6, 9);
    assert_int_equal(b.ws_size, need);
    for (r = 1; r <= 6; r++) {
        for (c = 1; c <= 9; c++) {
            gentrack_assign_result res;
            double got;
            b.inst.rows = r;
            b.inst.cols = c;
            b.inst.stride = c;
            fill_instance(&rng, &b.inst, MODE_REAL);
            assert_int_equal(solve_inst(&b.inst, b.ws, need, b.r2c, b.c2r, &res), GENTRACK_OK);
            got = check_matching(&b.inst, b.r2c, b.c2r, &res);
            assert_true(fabs(got - brute_force(&b.inst)) <= objective_tol(&b.inst));
        }
    }
    buffers_free(&b);
}

static void test_cost_equal_ceiling(void **state)
{
    /* Objective ties are broken towards a free real column, so a pair
     * costing exactly the ceiling is used in the 1x1 case (either answer has
     * the same objective; this pins the deterministic choice). */
    const float cost = 0.5f;
    int32_t r2c, c2r;
    gentrack_assign_result res;
    (void)state;
    assert_int_equal(gentrack_assign_solve(&cost, NULL, 1, 1, 1, 0.5f, ws_buf, sizeof(ws_buf), &r2c,
                                           &c2r, &res), GENTRACK_OK);
    assert_int_equal(res.matched, 1);
    assert_int_equal(r2c, 0);
    assert_int_equal(c2r, 0);
    assert_true(res.total == 0.5f);
    /* just above the ceiling: forbidden */
    {
        const float above = nextafterf(0.5f, 1.0f);
        assert_int_equal(gentrack_assign_solve(&above, NULL, 1, 1, 1, 0.5f, ws_buf, sizeof(ws_buf),
                                               &r2c, &c2r, &res), GENTRACK_OK);
        assert_int_equal(res.matched, 0);
        assert_int_equal(r2c, -1);
    }
}

static void test_tie_breaking(void **state)
{
    /* every pair costs the same: the search prefers a free column, then the
     * lowest index, so row i takes column i and later rows stay out */
    float cost[6 * 6];
    int32_t r2c[6], c2r[6];
    gentrack_assign_result res;
    int k;
    (void)state;
    for (k = 0; k < 36; k++)
        cost[k] = 0.25f;
    assert_int_equal(gentrack_assign_solve(cost, NULL, 4, 6, 6, 1.0f, ws_buf, sizeof(ws_buf), r2c,
                                           c2r, &res), GENTRACK_OK);
    for (k = 0; k < 4; k++)
        assert_int_equal(r2c[k], k);
    assert_int_equal(c2r[4], -1);
    assert_int_equal(c2r[5], -1);
    assert_int_equal(gentrack_assign_solve(cost, NULL, 6, 4, 4, 1.0f, ws_buf, sizeof(ws_buf), r2c,
                                           c2r, &res), GENTRACK_OK);
    for (k = 0; k < 4; k++)
        assert_int_equal(r2c[k], k);
    assert_int_equal(r2c[4], -1);
    assert_int_equal(r2c[5], -1);
    assert_int_equal(res.matched, 4);
}

static void test_negative_costs(void **state)
{
    const float cost[6] = {-3.0f, -1.0f, -2.0f, -0.5f, -4.0f, -10.0f};
    int32_t r2c[2], c2r[3];
    gentrack_assign_result res;
    (void)state;
    /* 2 x 3: best is (0,0) + (1,2) = -13 */
    assert_int_equal(gentrack_assign_solve(cost, NULL, 2, 3, 3, 0.25f, ws_buf, sizeof(ws_buf), r2c,
                                           c2r, &res), GENTRACK_OK);
    assert_int_equal(res.matched, 2);
    assert_int_equal(r2c[0], 0);
    assert_int_equal(r2c[1], 2);
    assert_int_equal(c2r[1], -1);
    assert_true(res.total == -13.0f);
    /* 3 x 2 (transposed): best is (2,1) + (0,0) = -13, row 1 unmatched */
    {
        const float t[6] = {-3.0f, -0.5f, -1.0f, -4.0f, -2.0f, -10.0f};
        int32_t r3[3], c3[2];
        assert_int_equal(gentrack_assign_solve(t, NULL, 3, 2, 2, 0.25f, ws_buf, sizeof(ws_buf), r3,
                                               c3, &res), GENTRACK_OK);
        assert_int_equal(res.matched, 2);
        assert_int_equal(r3[0], 0);
        assert_int_equal(r3[1], -1);
        assert_int_equal(r3[2], 1);
        assert_true(res.total == -13.0f);
    }
}

static void test_stride_padding(void **state)
{
    /* 2 x 2 inside a stride of 4; the padding holds cheap costs that would
     * win if they were read */
    const float cost[8] = {0.5f, 0.6f, -9.0f, -9.0f, 0.6f, 0.5f, -9.0f, -9.0f};
    const uint8_t mask[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    int32_t r2c[2], c2r[4];
    gentrack_assign_result res;
    (void)state;
    c2r[2] = c2r[3] = 0x7777;
    assert_int_equal(gentrack_assign_solve(cost, mask, 2, 2, 4, 1.0f, ws_buf, sizeof(ws_buf), r2c,
                                           c2r, &res), GENTRACK_OK);
    assert_int_equal(res.matched, 2);
    assert_int_equal(r2c[0], 0);
    assert_int_equal(r2c[1], 1);
    assert_true(res.total == 1.0f);
    assert_int_equal(c2r[2], 0x7777); /* only cols entries are written */
    assert_int_equal(c2r[3], 0x7777);
}

static void test_determinism_and_null_outputs(void **state)
{
    test_rng rng = {0x5EED0004u};
    buffers b;
    int32_t *r2c2, *c2r2;
    int n;
    (void)state;
    buffers_alloc(&b, 60, 60);
    r2c2 = malloc(sizeof(int32_t) * 61);
    c2r2 = malloc(sizeof(int32_t) * 61);
    assert_non_null(r2c2);
    assert_non_null(c2r2);
    for (n = 0; n < 100; n++) {
        gentrack_assign_result res1, res2, res3;
        b.inst.rows = 1 + rng_below(&rng, 60);
        b.inst.cols = 1 + rng_below(&rng, 60);
        b.inst.stride = b.inst.cols;
        /* integer costs make many optimal matchings: the choice must still
         * be the same every time */
        fill_instance(&rng, &b.inst, n % 2 ? MODE_INT : MODE_REAL);
        memset(b.ws, 0x00, b.ws_size);
        assert_int_equal(solve_inst(&b.inst, b.ws, b.ws_size, b.r2c, b.c2r, &res1), GENTRACK_OK);
        memset(b.ws, 0xFF, b.ws_size); /* NaN floats, -1 indices */
        assert_int_equal(solve_inst(&b.inst, b.ws, b.ws_size, r2c2, c2r2, &res2), GENTRACK_OK);
        assert_memory_equal(b.r2c, r2c2, sizeof(int32_t) * b.inst.rows);
        assert_memory_equal(b.c2r, c2r2, sizeof(int32_t) * b.inst.cols);
        assert_memory_equal(&res1, &res2, sizeof(res1));

        /* either output may be NULL; the others are unchanged */
        assert_int_equal(solve_inst(&b.inst, b.ws, b.ws_size, NULL, c2r2, &res3), GENTRACK_OK);
        assert_memory_equal(&res1, &res3, sizeof(res1));
        assert_memory_equal(b.c2r, c2r2, sizeof(int32_t) * b.inst.cols);
        assert_int_equal(solve_inst(&b.inst, b.ws, b.ws_size, r2c2, NULL, &res3), GENTRACK_OK);
        assert_memory_equal(&res1, &res3, sizeof(res1));
        assert_memory_equal(b.r2c, r2c2, sizeof(int32_t) * b.inst.rows);
        assert_int_equal(solve_inst(&b.inst, b.ws, b.ws_size, NULL, NULL, &res3), GENTRACK_OK);
        assert_memory_equal(&res1, &res3, sizeof(res1));
    }
    free(r2c2);
    free(c2r2);
    buffers_free(&b);
}

/* Costs near the ends of the float range: the solver scales such problems
 * down internally, so nothing overflows in the search, and the total is
 * +-inf only when the exact sum is beyond float range. */
static void test_float_range(void **state)
{
    int32_t r2c[3], c2r[3];
    gentrack_assign_result res;
    (void)state;
    {
        /* sum -2 * FLT_MAX: below the float range */
        const float c[4] = {-FLT_MAX, 0.0f, 0.0f, -FLT_MAX};
        assert_int_equal(gentrack_assign_solve(c, NULL, 2, 2, 2, FLT_MAX, ws_buf, sizeof(ws_buf),
                                               r2c, c2r, &res), GENTRACK_OK);
        assert_int_equal(res.matched, 2);
        assert_int_equal(r2c[0], 0);
        assert_int_equal(r2c[1], 1);
        assert_true(res.total == -INFINITY);
    }
    {
        /* FLT_MAX + FLT_MAX - FLT_MAX is in range, although a plain float
         * sum in row order would overflow; rows 0 and 1 tie between their
         * column and staying out, and a free real column wins the tie */
        const float c[9] = {FLT_MAX, NAN, NAN, NAN, FLT_MAX, NAN, NAN, NAN, -FLT_MAX};
        assert_int_equal(gentrack_assign_solve(c, NULL, 3, 3, 3, FLT_MAX, ws_buf, sizeof(ws_buf),
                                               r2c, c2r, &res), GENTRACK_OK);
        assert_int_equal(res.matched, 3);
        assert_int_equal(r2c[0], 0);
        assert_int_equal(r2c[1], 1);
        assert_int_equal(r2c[2], 2);
        assert_true(res.total == FLT_MAX);
    }
    {
        /* a huge ceiling turns the scaling on; small costs still come out
         * exactly (the scaling is by a power of two) */
        const float c[4] = {1.0f, 2.0f, 2.0f, 1.5f};
        assert_int_equal(gentrack_assign_solve(c, NULL, 2, 2, 2, FLT_MAX, ws_buf, sizeof(ws_buf),
                                               r2c, c2r, &res), GENTRACK_OK);
        assert_int_equal(res.matched, 2);
        assert_int_equal(r2c[0], 0);
        assert_int_equal(r2c[1], 1);
        assert_true(res.total == 2.5f);
    }
    {
        /* the same with a huge negative cost elsewhere: row 2 takes it */
        const float c[9] = {1.0f, 2.0f, 5.0f, 2.0f, 1.5f, 5.0f, 5.0f, 5.0f, -3e38f};
        assert_int_equal(gentrack_assign_solve(c, NULL, 3, 3, 3, 10.0f, ws_buf, sizeof(ws_buf),
                                               r2c, c2r, &res), GENTRACK_OK);
        assert_int_equal(res.matched, 3);
        assert_int_equal(r2c[0], 0);
        assert_int_equal(r2c[1], 1);
        assert_int_equal(r2c[2], 2);
        assert_true(res.total == -3e38f);
    }
}

/* Near-ties at the edge of float resolution, where rounding makes reduced
 * costs come out slightly negative (the solver clamps them): the result
 * must stay a valid matching, deterministic, and optimal within
 * objective_tol of the double-precision reference. */
static void test_rounding_near_ties(void **state)
{
    test_rng rng = {0x5EED0006u};
    buffers b;
    int32_t *r2c2, *c2r2;
    int n;
    (void)state;
    buffers_alloc(&b, 60, 61);
    r2c2 = malloc(sizeof(int32_t) * 61);
    c2r2 = malloc(sizeof(int32_t) * 62);
    assert_non_null(r2c2);
    assert_non_null(c2r2);
    for (n = 0; n < 240; n++) {
        instance *inst = &b.inst;
        uint8_t *mask_buf = b.inst.mask;
        gentrack_assign_result res, res2;
        double got, expect;
        int used_big;
        uint32_t i, j;
        const int kind = n % 3;
        inst->rows = n < 12 ? 60 : 1 + rng_below(&rng, 60);
        inst->cols = n < 12 ? 60 : 1 + rng_below(&rng, 60);
        inst->stride = inst->cols + rng_below(&rng, 2);
        inst->mask = rng_below(&rng, 3) == 0 ? mask_buf : NULL;
        inst->ceiling = kind == 0 ? 20.0f : (kind == 1 ? 1.0f : 1000.0f);
        for (i = 0; i < inst->rows; i++) {
            for (j = 0; j < inst->stride; j++) {
                const size_t k = (size_t)i * inst->stride + j;
                double x;
                switch (kind) {
                case 0: /* small integers, noise near their float resolution */
                    x = (double)rng_below(&rng, 10) + 1e-5 * rng_unit(&rng);
                    break;
                case 1: /* quarters, noise below float resolution at 1 */
                    x = 0.25 * (double)rng_below(&rng, 4) + 3e-7 * rng_unit(&rng);
                    break;
                default: /* hundreds, some negative, noise 1e-3 */
                    x = 100.0 * (double)rng_below(&rng, 10) - 300.0 + 1e-3 * rng_unit(&rng);
                    break;
                }
                inst->cost[k] = (float)x;
                mask_buf[k] = (uint8_t)(rng_below(&rng, 8) != 0);
            }
        }
        assert_int_equal(solve_inst(inst, b.ws, b.ws_size, b.r2c, b.c2r, &res), GENTRACK_OK);
        got = check_matching(inst, b.r2c, b.c2r, &res);
        expect = hungarian_reference(inst, 1, &used_big);
        assert_false(used_big);
        assert_true(fabs(got - expect) <= objective_tol(inst));
        memset(b.ws, 0xA5, b.ws_size);
        assert_int_equal(solve_inst(inst, b.ws, b.ws_size, r2c2, c2r2, &res2), GENTRACK_OK);
        assert_memory_equal(b.r2c, r2c2, sizeof(int32_t) * inst->rows);
        assert_memory_equal(&res, &res2, sizeof(res));
        inst->mask = mask_buf;
    }
    free(r2c2);
    free(c2r2);
    buffers_free(&b);
}

/* ---- 4. nothing is written past the workspace --------------------------- */

static void test_workspace_guard(void **state)
{
    enum { MAXR = 24, MAXC = 31, SENT = 64 };
    test_rng rng = {0x5EED0005u};
    buffers b;
    uint8_t *big;
    int n, k;
    (void)state;
    buffers_alloc(&b, MAXR, MAXC + 2);
    big = malloc(gentrack_assign_workspace_size(MAXR, MAXC) + SENT);
    assert_non_null(big);
    for (n = 0; n < 1000; n++) {
        gentrack_assign_result res;
        size_t need;
        double got;
        /* every size in turn, each with a workspace of exactly its size */
        b.inst.rows = 1 + (uint32_t)n % MAXR;
        b.inst.cols = 1 + (uint32_t)(n / MAXR) % MAXC;
        b.inst.stride = b.inst.cols + rng_below(&rng, 3);
        need = gentrack_assign_workspace_size(b.inst.rows, b.inst.cols);
        memset(big, 0xC3, need + SENT);
        fill_instance(&rng, &b.inst, (int)rng_below(&rng, MODE_COUNT));
        assert_int_equal(solve_inst(&b.inst, big, need, b.r2c, b.c2r, &res), GENTRACK_OK);
        for (k = 0; k < SENT; k++)
            assert_int_equal(big[need + k], 0xC3);
        got = check_matching(&b.inst, b.r2c, b.c2r, &res);
        assert_true(isfinite(got));
    }
    free(big);
    buffers_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_small),
        cmocka_unit_test(test_all_forbidden),
        cmocka_unit_test(test_empty_sides),
        cmocka_unit_test(test_bad_arguments),
        cmocka_unit_test(test_workspace_size),
        cmocka_unit_test(test_capacity_reuse),
        cmocka_unit_test(test_cost_equal_ceiling),
        cmocka_unit_test(test_tie_breaking),
        cmocka_unit_test(test_negative_costs),
        cmocka_unit_test(test_stride_padding),
        cmocka_unit_test(test_determinism_and_null_outputs),
        cmocka_unit_test(test_float_range),
        cmocka_unit_test(test_rounding_near_ties),
        cmocka_unit_test(test_workspace_guard),
        cmocka_unit_test(test_brute_force_optimality),
        cmocka_unit_test(test_reference_large),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
