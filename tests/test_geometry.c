/* Box geometry: hand-computed IoU, height IoU, eq.6 combination, C_d and
 * diagonal cases; symmetry, ranges and an independent double-precision
 * reference on random boxes, including degenerate and extreme ones. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include <cmocka.h>

#include "test_util.h"

#include "geometry.h"

/* ---- helpers -------------------------------------------------------------- */

/* The smallest subnormal float (FLT_TRUE_MIN is C11). */
#define SUBMIN 0x1p-149f



static gentrack_box box(float u, float v, float w, float h)
{
    gentrack_box b;
    b.u = u;
    b.v = v;
    b.w = w;
    b.h = h;
    return b;
}


/* Values that break naive code. */
static float special_value(uint64_t *s)
{
    static const float pal[] = {
        0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 100.0f, -100.0f, 1e-30f, -1e-30f,
        SUBMIN, -SUBMIN, FLT_MIN, 3e38f, -3e38f, FLT_MAX, -FLT_MAX,
        1e20f, -1e20f, 16777216.0f, INFINITY, -INFINITY, NAN,
    };
    return pal[sm_next(s) % (sizeof(pal) / sizeof(pal[0]))];
}

/* A field: half the time a special value, else a pixel-range number. */
static float wild_value(uint64_t *s, int size)
{
    if (sm_next(s) & 1u)
        return special_value(s);
    return size ? sm_range(s, 0.0, 300.0) : sm_range(s, -500.0, 1500.0);
}

static gentrack_box wild_box(uint64_t *s)
{
    return box(wild_value(s, 0), wild_value(s, 0), wild_value(s, 1), wild_value(s, 1));
}

/* Pixel boxes on a quarter-pixel grid: tlwh <-> centre form is exact. */
static gentrack_box pixel_box(uint64_t *s, int *tl)
{
    const float x = (float)(sm_next(s) % 2400) * 0.25f;
    const float y = (float)(sm_next(s) % 2400) * 0.25f;
    const float w = (float)(1 + sm_next(s) % 800) * 0.25f;
    const float h = (float)(1 + sm_next(s) % 800) * 0.25f;
    if (tl != NULL) {
        tl[0] = (int)(x * 4.0f);
        tl[1] = (int)(y * 4.0f);
        tl[2] = (int)(w * 4.0f);
        tl[3] = (int)(h * 4.0f);
    }
    return gentrack_box_from_tlwh(x, y, w, h);
}

static int finite_d(double x) { return x == x && x - x == 0.0; }

static int valid_ref(const gentrack_box *b)
{
    return finite_d(b->u) && finite_d(b->v) && finite_d(b->w) && finite_d(b->h) && b->w > 0 &&
           b->h > 0;
}

/* Reference overlap of [a0, a1] and [b0, b1] in double. */
static double overlap_ref(double a0, double a1, double b0, double b1)
{
    const double lo = a0 > b0 ? a0 : b0, hi = a1 < b1 ? a1 : b1;
    return hi > lo ? hi - lo : 0.0;
}

/* IoU from top-left/bottom-right corners, in double, in a frame centred on
 * a (absolute corners would lose a subnormal half-width next to a centre of
 * 100 even in double). Every float box value and every product of two is
 * exact or nearly so in double, and nothing overflows: the corners stay
 * below 2e39 and w*h below 2e77. */
static void corners_ref(const gentrack_box *a, const gentrack_box *b, double *ax0, double *ax1,
                        double *bx0, double *bx1, int vertical)
{
    const double ca = vertical ? a->v : a->u, la = vertical ? a->h : a->w;
    const double cb = vertical ? b->v : b->u, lb = vertical ? b->h : b->w;
    *ax0 = -0.5 * la;
    *ax1 = 0.5 * la;
    *bx0 = (cb - ca) - 0.5 * lb;
    *bx1 = (cb - ca) + 0.5 * lb;
}

static double iou_ref(const gentrack_box *a, const gentrack_box *b)
{
    double ax0, ay0, ax1, ay1, bx0, by0, bx1, by1, inter, uni;
    if (!valid_ref(a) || !valid_ref(b))
        return 0.0;
    corners_ref(a, b, &ax0, &ax1, &bx0, &bx1, 0);
    corners_ref(a, b, &ay0, &ay1, &by0, &by1, 1);
    inter = overlap_ref(ax0, ax1, bx0, bx1) * overlap_ref(ay0, ay1, by0, by1);
    uni = (double)a->w * a->h + (double)b->w * b->h - inter;
    return uni > 0 ? inter / uni : 0.0;
}

static double iou_height_ref(const gentrack_box *a, const gentrack_box *b)
{
    double a0, a1, b0, b1, ov;
    if (!valid_ref(a) || !valid_ref(b))
        return 0.0;
    corners_ref(a, b, &a0, &a1, &b0, &b1, 1);
    ov = overlap_ref(a0, a1, b0, b1);
    return ov / ((double)a->h + b->h - ov);
}

static double dist_ref(const gentrack_box *a, const gentrack_box *b)
{
    const double du = (double)b->u - a->u, dv = (double)b->v - a->v;
    return sqrt(du * du + dv * dv);
}

static double diag_ref(const gentrack_box *b)
{
    return sqrt((double)b->w * b->w + (double)b->h * b->h);
}

static double dist_cost_ref(const gentrack_box *a, const gentrack_box *b)
{
    double c;
    if (!valid_ref(a) || !valid_ref(b))
        return 1.0;
    c = dist_ref(a, b) / (0.5 * (diag_ref(a) + diag_ref(b)));
    return c < 1.0 ? c : 1.0;
}

/* A float result against a double reference that may exceed FLT_MAX: inf
 * is then the right answer; near the boundary either is accepted. */
static void check_overflowing(float got, double want)
{
    assert_false(isnan(got));
    if (want > (double)FLT_MAX * (1.0 + 1e-6)) {
        assert_true(isinf(got) && got > 0);
    } else if (want < (double)FLT_MAX * (1.0 - 1e-6)) {
        assert_true(isfinite(got));
        assert_near(got, want, want * 1e-6 + 1e-44);
    } else {
        assert_true(got > 0);
    }
}

/* The documented values for an invalid box, against every function. */
static void check_invalid_pair(const gentrack_box *a, const gentrack_box *b)
{
    const float inf = INFINITY;
    assert_feq(gentrack_box_iou(a, b), 0.0f);
    assert_feq(gentrack_box_iou(b, a), 0.0f);
    assert_feq(gentrack_box_iou_height(a, b), 0.0f);
    assert_feq(gentrack_box_iou_height(b, a), 0.0f);
    assert_feq(gentrack_box_iou_combined(a, b, 0.0f), 0.0f);
    assert_feq(gentrack_box_iou_combined(a, b, 0.5f), 0.0f);
    assert_feq(gentrack_box_iou_combined(b, a, 1.0f), 0.0f);
    assert_feq(gentrack_box_center_dist(a, b), inf);
    assert_feq(gentrack_box_center_dist(b, a), inf);
    assert_feq(gentrack_box_dist_cost(a, b), 1.0f);
    assert_feq(gentrack_box_dist_cost(b, a), 1.0f);
}

/* ---- validity and conversions -------------------------------------------- */

static void test_valid(void **state)
{
    const float bad[] = {NAN, INFINITY, -INFINITY};
    gentrack_box b = box(10.0f, 20.0f, 5.0f, 6.0f);
    size_t i;
    int f;
    (void)state;

    assert_true(gentrack_box_valid(&b));
    b = box(-1e30f, 1e30f, SUBMIN, FLT_MAX);
    assert_true(gentrack_box_valid(&b));
    b = box(0.0f, 0.0f, 0.0f, 1.0f);
    assert_false(gentrack_box_valid(&b));
    b = box(0.0f, 0.0f, -0.0f, 1.0f);
    assert_false(gentrack_box_valid(&b));
    b = box(0.0f, 0.0f, 1.0f, 0.0f);
    assert_false(gentrack_box_valid(&b));
    b = box(0.0f, 0.0f, -2.0f, 1.0f);
    assert_false(gentrack_box_valid(&b));
    b = box(0.0f, 0.0f, 1.0f, -SUBMIN);
    assert_false(gentrack_box_valid(&b));
    for (f = 0; f < 4; f++) {
        for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
            float *field;
            b = box(1.0f, 2.0f, 3.0f, 4.0f);
            field = f == 0 ? &b.u : f == 1 ? &b.v : f == 2 ? &b.w : &b.h;
            *field = bad[i];
            assert_false(gentrack_box_valid(&b));
        }
    }
    assert_false(gentrack_box_valid(NULL));
}

static void test_tlwh(void **state)
{
    gentrack_box b = gentrack_box_from_tlwh(10.0f, 20.0f, 30.0f, 40.0f);
    float x = -1, y = -1, w = -1, h = -1;
    uint64_t s = 7;
    int i;
    (void)state;

    assert_feq(b.u, 25.0f);
    assert_feq(b.v, 40.0f);
    assert_feq(b.w, 30.0f);
    assert_feq(b.h, 40.0f);
    gentrack_box_to_tlwh(&b, &x, &y, &w, &h);
    assert_feq(x, 10.0f);
    assert_feq(y, 20.0f);
    assert_feq(w, 30.0f);
    assert_feq(h, 40.0f);

    b = gentrack_box_from_tlwh(-3.0f, 1.5f, 5.0f, 1.0f);
    assert_feq(b.u, -0.5f);
    assert_feq(b.v, 2.0f);

    /* round trip: exact on the quarter-pixel grid, within rounding elsewhere */
    for (i = 0; i < 2000; i++) {
        int tl[4];
        b = pixel_box(&s, tl);
        gentrack_box_to_tlwh(&b, &x, &y, &w, &h);
        assert_feq(x, (float)tl[0] * 0.25f);
        assert_feq(y, (float)tl[1] * 0.25f);
        assert_feq(w, (float)tl[2] * 0.25f);
        assert_feq(h, (float)tl[3] * 0.25f);
    }
    for (i = 0; i < 2000; i++) {
        const float x0 = sm_range(&s, -2000.0, 2000.0), y0 = sm_range(&s, -2000.0, 2000.0);
        const float w0 = sm_range(&s, 0.01, 500.0), h0 = sm_range(&s, 0.01, 500.0);
        b = gentrack_box_from_tlwh(x0, y0, w0, h0);
        assert_near(b.u, (double)x0 + 0.5 * w0, 2.5e-4);
        gentrack_box_to_tlwh(&b, &x, &y, &w, &h);
        assert_near(x, x0, 5e-4);
        assert_near(y, y0, 5e-4);
        assert_feq(w, w0);
        assert_feq(h, h0);
    }

    /* NULL outputs are skipped, a NULL box reads as zeros */
    x = 5.0f;
    b = box(4.0f, 6.0f, 2.0f, 4.0f);
    gentrack_box_to_tlwh(&b, NULL, &y, NULL, NULL);
    assert_feq(x, 5.0f);
    assert_feq(y, 4.0f);
    gentrack_box_to_tlwh(NULL, &x, &y, &w, &h);
    assert_feq(x, 0.0f);
    assert_feq(y, 0.0f);
    assert_feq(w, 0.0f);
    assert_feq(h, 0.0f);
}

/* ---- IoU ---------------------------------------------------------------- */

static void test_iou_hand(void **state)
{
    const gentrack_box a = gentrack_box_from_tlwh(0.0f, 0.0f, 10.0f, 10.0f);
    gentrack_box b;
    (void)state;

    assert_feq(gentrack_box_iou(&a, &a), 1.0f);

    b = gentrack_box_from_tlwh(20.0f, 0.0f, 10.0f, 10.0f); /* disjoint in x */
    assert_feq(gentrack_box_iou(&a, &b), 0.0f);
    b = gentrack_box_from_tlwh(30.0f, 40.0f, 5.0f, 5.0f); /* disjoint in both */
    assert_feq(gentrack_box_iou(&a, &b), 0.0f);

    /* shifted by half a width: 50 / (100 + 100 - 50) */
    b = gentrack_box_from_tlwh(5.0f, 0.0f, 10.0f, 10.0f);
    assert_near(gentrack_box_iou(&a, &b), 1.0 / 3.0, 1e-6);
    b = gentrack_box_from_tlwh(0.0f, -5.0f, 10.0f, 10.0f);
    assert_near(gentrack_box_iou(&a, &b), 1.0 / 3.0, 1e-6);

    /* corner overlap 5x5: 25 / 175 */
    b = gentrack_box_from_tlwh(5.0f, 5.0f, 10.0f, 10.0f);
    assert_near(gentrack_box_iou(&a, &b), 1.0 / 7.0, 1e-6);

    /* contained 4x4 inside 10x10: 16 / 100, wherever it sits inside */
    b = gentrack_box_from_tlwh(2.0f, 2.0f, 4.0f, 4.0f);
    assert_near(gentrack_box_iou(&a, &b), 0.16, 1e-6);
    b = gentrack_box_from_tlwh(6.0f, 0.0f, 4.0f, 4.0f);
    assert_near(gentrack_box_iou(&a, &b), 0.16, 1e-6);

    /* different sizes, partial: a [0,10]^2, b [8,12]x[2,4] -> 2*2 = 4 of 100 + 8 - 4 */
    b = gentrack_box_from_tlwh(8.0f, 2.0f, 4.0f, 2.0f);
    assert_near(gentrack_box_iou(&a, &b), 4.0 / 104.0, 1e-6);

    /* touching edges and corners: zero area */
    b = gentrack_box_from_tlwh(10.0f, 0.0f, 10.0f, 10.0f);
    assert_feq(gentrack_box_iou(&a, &b), 0.0f);
    b = gentrack_box_from_tlwh(0.0f, 10.0f, 10.0f, 10.0f);
    assert_feq(gentrack_box_iou(&a, &b), 0.0f);
    b = gentrack_box_from_tlwh(-3.0f, -10.0f, 3.0f, 10.0f);
    assert_feq(gentrack_box_iou(&a, &b), 0.0f);
    b = gentrack_box_from_tlwh(10.0f, 10.0f, 1.0f, 1.0f);
    assert_feq(gentrack_box_iou(&a, &b), 0.0f);
}

/* Extreme but finite magnitudes: no overflow, no NaN, the right value. */
static void test_iou_extreme(void **state)
{
    gentrack_box a, b;
    (void)state;

    /* 3e38-wide boxes: w*h overflows float, the IoU must not */
    a = box(0.0f, 0.0f, 3e38f, 3e38f);
    assert_feq(gentrack_box_iou(&a, &a), 1.0f);
    b = box(1.5e38f, 0.0f, 3e38f, 3e38f); /* half a width to the right */
    assert_near(gentrack_box_iou(&a, &b), 1.0 / 3.0, 1e-6);
    b = box(0.0f, 0.0f, 1.5e38f, 3e38f); /* contained, half the area */
    assert_near(gentrack_box_iou(&a, &b), 0.5, 1e-6);

    /* centres at -FLT_MAX and FLT_MAX: the difference overflows, disjoint */
    a = box(-FLT_MAX, 0.0f, FLT_MAX, 1.0f);
    b = box(FLT_MAX, 0.0f, FLT_MAX, 1.0f);
    assert_feq(gentrack_box_iou(&a, &b), 0.0f);
    assert_feq(gentrack_box_iou(&b, &a), 0.0f);
    /* the same, but wide enough to overlap by one FLT_MAX of 3 */
    a = box(-0.5f * FLT_MAX, 0.0f, FLT_MAX * 1.0f, 1.0f);
    b = box(0.5f * FLT_MAX, 0.0f, FLT_MAX, 1.0f);
    assert_feq(gentrack_box_iou(&a, &b), 0.0f); /* touching at 0 */
    a = box(-0.25f * FLT_MAX, 0.0f, FLT_MAX, 1.0f);
    b = box(0.25f * FLT_MAX, 0.0f, FLT_MAX, 1.0f); /* overlap 0.5 of 1.5 */
    assert_near(gentrack_box_iou(&a, &b), 1.0 / 3.0, 1e-6);

    /* identical small boxes far from the origin: float edges would collapse */
    a = box(1e8f, -1e8f, 1.0f, 1.0f);
    assert_feq(gentrack_box_iou(&a, &a), 1.0f);
    a = box(1e30f, 1e30f, 1e20f, 3e21f);
    assert_feq(gentrack_box_iou(&a, &a), 1.0f);
    /* half overlap at 2^24, where the float spacing is 2 */
    a = box(16777216.0f, 16777216.0f, 8.0f, 8.0f);
    b = box(16777220.0f, 16777216.0f, 8.0f, 8.0f);
    assert_near(gentrack_box_iou(&a, &b), 1.0 / 3.0, 1e-6);

    /* subnormal sizes */
    a = box(0.0f, 0.0f, SUBMIN, SUBMIN);
    assert_feq(gentrack_box_iou(&a, &a), 1.0f);
    b = box(0.0f, 0.0f, 2.0f * SUBMIN, 2.0f * SUBMIN); /* a inside b */
    assert_near(gentrack_box_iou(&a, &b), 0.25, 1e-6);
    /* a tiny box against a huge one: ~1e-83, zero in float */
    b = box(0.0f, 0.0f, FLT_MAX, FLT_MAX);
    assert_true(gentrack_box_iou(&a, &b) >= 0.0f && gentrack_box_iou(&a, &b) < 1e-30f);
    /* crossed slivers */
    a = box(0.0f, 0.0f, SUBMIN, FLT_MAX);
    b = box(0.0f, 0.0f, FLT_MAX, SUBMIN);
    assert_true(gentrack_box_iou(&a, &b) >= 0.0f && gentrack_box_iou(&a, &b) < 1e-30f);
}

/* Random pixel boxes against the double reference, then the same pairs with
 * each axis scaled by its own power of two (exact, and IoU is invariant). */
static void test_iou_reference(void **state)
{
    uint64_t s = 12345;
    int i, overlapping = 0;
    (void)state;

    for (i = 0; i < 20000; i++) {
        gentrack_box a = pixel_box(&s, NULL), b;
        double ref, href;
        const int kx = (int)(sm_next(&s) % 216) - 100, ky = (int)(sm_next(&s) % 216) - 100;
        if (i & 1) {
            /* a nearby box so that most pairs overlap */
            b = box(a.u + sm_range(&s, -1.0, 1.0) * a.w, a.v + sm_range(&s, -1.0, 1.0) * a.h,
                    a.w * sm_range(&s, 0.3, 3.0), a.h * sm_range(&s, 0.3, 3.0));
        } else {
            b = pixel_box(&s, NULL);
        }
        ref = iou_ref(&a, &b);
        href = iou_height_ref(&a, &b);
        overlapping += ref > 0.0;
        assert_near(gentrack_box_iou(&a, &b), ref, 2e-6);
        assert_near(gentrack_box_iou_height(&a, &b), href, 2e-6);

        a.u = ldexpf(a.u, kx);
        a.w = ldexpf(a.w, kx);
        b.u = ldexpf(b.u, kx);
        b.w = ldexpf(b.w, kx);
        a.v = ldexpf(a.v, ky);
        a.h = ldexpf(a.h, ky);
        b.v = ldexpf(b.v, ky);
        b.h = ldexpf(b.h, ky);
        assert_true(valid_ref(&a) && valid_ref(&b));
        assert_near(iou_ref(&a, &b), ref, 1e-9); /* the scaling was exact but for subnormal centres */
        assert_near(gentrack_box_iou(&a, &b), ref, 2e-6);
        assert_near(gentrack_box_iou_height(&a, &b), href, 2e-6);
    }
    assert_true(overlapping > 8000);
}

/* Thousands of pairs with NaN, infinities, zero, negative, subnormal and
 * huge values: every result in its documented range, symmetric, and equal to
 * the reference where the boxes are valid. */
static void test_wild_boxes(void **state)
{
    uint64_t s = 99;
    int i, valid_pairs = 0;
    (void)state;

    for (i = 0; i < 30000; i++) {
        const gentrack_box a = wild_box(&s), b = (i % 3 == 0) ? a : wild_box(&s);
        const float wh = (i % 5 == 0) ? special_value(&s) : sm_range(&s, -0.5, 1.5);
        const float iou = gentrack_box_iou(&a, &b), hiou = gentrack_box_iou_height(&a, &b);
        const float comb = gentrack_box_iou_combined(&a, &b, wh);
        const float cd = gentrack_box_dist_cost(&a, &b), dist = gentrack_box_center_dist(&a, &b);
        const float da = gentrack_box_diag(&a);

        assert_true(iou >= 0.0f && iou <= 1.0f);
        assert_true(hiou >= 0.0f && hiou <= 1.0f);
        assert_true(comb >= 0.0f && comb <= 1.0f);
        assert_true(cd >= 0.0f && cd <= 1.0f);
        assert_true(dist >= 0.0f); /* false for NaN */
        assert_true(da >= 0.0f);

        /* bitwise symmetric */
        assert_true(gentrack_box_iou(&b, &a) == iou);
        assert_true(gentrack_box_iou_height(&b, &a) == hiou);
        assert_true(gentrack_box_iou_combined(&b, &a, wh) == comb);
        assert_true(gentrack_box_dist_cost(&b, &a) == cd);
        assert_true(gentrack_box_center_dist(&b, &a) == dist);

        if (!valid_ref(&a) || !valid_ref(&b)) {
            check_invalid_pair(valid_ref(&a) ? &b : &a, valid_ref(&a) ? &a : &b);
            if (!valid_ref(&a))
                assert_feq(da, 0.0f);
            continue;
        }
        valid_pairs++;
        {
            const double w = isnan(wh) ? 0.0 : wh < 0 ? 0.0 : wh > 1 ? 1.0 : wh;
            const double r = iou_ref(&a, &b), hr = iou_height_ref(&a, &b);
            assert_near(iou, r, 1e-5);
            assert_near(hiou, hr, 1e-5);
            assert_near(comb, (1.0 - w) * r + w * hr, 1e-5);
            assert_near(cd, dist_cost_ref(&a, &b), 1e-5);
            check_overflowing(dist, dist_ref(&a, &b));
            check_overflowing(da, diag_ref(&a));
        }
        if (i % 3 == 0)
            assert_feq(iou, 1.0f); /* a box with itself */
    }
    assert_true(valid_pairs > 1000);
}

/* ---- height IoU and eq.6 ---------------------------------------------------- */

static void test_iou_height_hand(void **state)
{
    const gentrack_box a = gentrack_box_from_tlwh(0.0f, 0.0f, 10.0f, 20.0f);
    gentrack_box b;
    (void)state;

    /* same vertical extent, horizontally disjoint: height IoU 1, 2-D IoU 0 */
    b = gentrack_box_from_tlwh(100.0f, 0.0f, 4.0f, 20.0f);
    assert_feq(gentrack_box_iou_height(&a, &b), 1.0f);
    assert_feq(gentrack_box_iou(&a, &b), 0.0f);

    /* [0,20] vs [10,30]: 10 / 30 */
    b = gentrack_box_from_tlwh(50.0f, 10.0f, 10.0f, 20.0f);
    assert_near(gentrack_box_iou_height(&a, &b), 1.0 / 3.0, 1e-6);
    /* [0,20] vs [5,10]: 5 / 20 */
    b = gentrack_box_from_tlwh(0.0f, 5.0f, 10.0f, 5.0f);
    assert_near(gentrack_box_iou_height(&a, &b), 0.25, 1e-6);
    /* widths play no part */
    b = gentrack_box_from_tlwh(-7.0f, 5.0f, 1000.0f, 5.0f);
    assert_near(gentrack_box_iou_height(&a, &b), 0.25, 1e-6);
    /* touching and disjoint vertically */
    b = gentrack_box_from_tlwh(0.0f, 20.0f, 10.0f, 20.0f);
    assert_feq(gentrack_box_iou_height(&a, &b), 0.0f);
    b = gentrack_box_from_tlwh(0.0f, -50.0f, 10.0f, 20.0f);
    assert_feq(gentrack_box_iou_height(&a, &b), 0.0f);
    /* huge heights */
    b = box(0.0f, 0.0f, 1.0f, 3e38f);
    assert_feq(gentrack_box_iou_height(&b, &b), 1.0f);
}

static void test_iou_combined(void **state)
{
    /* a [0,10]x[0,10]; b [5,15]x[0,20]: 2-D 50 / (100 + 200 - 50) = 0.2,
     * height 10 / 20 = 0.5 */
    const gentrack_box a = gentrack_box_from_tlwh(0.0f, 0.0f, 10.0f, 10.0f);
    const gentrack_box b = gentrack_box_from_tlwh(5.0f, 0.0f, 10.0f, 20.0f);
    const gentrack_box c = gentrack_box_from_tlwh(40.0f, 0.0f, 10.0f, 10.0f);
    const gentrack_box bad = box(5.0f, 5.0f, NAN, 10.0f);
    const float i2 = gentrack_box_iou(&a, &b), ih = gentrack_box_iou_height(&a, &b);
    (void)state;

    assert_near(i2, 0.2, 1e-6);
    assert_near(ih, 0.5, 1e-6);
    /* the weights 0 and 1 reduce exactly to the parts */
    assert_feq(gentrack_box_iou_combined(&a, &b, 0.0f), i2);
    assert_feq(gentrack_box_iou_combined(&a, &b, 1.0f), ih);
    /* 0.75 * 0.2 + 0.25 * 0.5 = 0.275 */
    assert_near(gentrack_box_iou_combined(&a, &b, 0.25f), 0.275, 1e-6);
    assert_near(gentrack_box_iou_combined(&a, &b, 0.5f), 0.35, 1e-6);
    /* clamping, and NaN counts as 0 */
    assert_feq(gentrack_box_iou_combined(&a, &b, -1.0f), i2);
    assert_feq(gentrack_box_iou_combined(&a, &b, -INFINITY), i2);
    assert_feq(gentrack_box_iou_combined(&a, &b, NAN), i2);
    assert_feq(gentrack_box_iou_combined(&a, &b, 2.0f), ih);
    assert_feq(gentrack_box_iou_combined(&a, &b, INFINITY), ih);
    /* horizontally disjoint, same height: only the height term survives */
    assert_near(gentrack_box_iou_combined(&a, &c, 0.3f), 0.3, 1e-6);
    assert_feq(gentrack_box_iou_combined(&a, &a, 0.3f), 1.0f);
    assert_feq(gentrack_box_iou_combined(&a, &bad, 0.3f), 0.0f);
    assert_feq(gentrack_box_iou_combined(&bad, &a, 1.0f), 0.0f);
}

/* ---- distances ---------------------------------------------------------- */

static void test_center_dist(void **state)
{
    gentrack_box a = box(1.0f, 2.0f, 3.0f, 3.0f), b = box(4.0f, 6.0f, 1.0f, 9.0f);
    (void)state;

    assert_feq(gentrack_box_center_dist(&a, &b), 5.0f);
    assert_feq(gentrack_box_center_dist(&a, &a), 0.0f);
    /* squares would overflow or underflow in float */
    a = box(0.0f, 0.0f, 1.0f, 1.0f);
    b = box(3e20f, -4e20f, 1.0f, 1.0f);
    assert_near(gentrack_box_center_dist(&a, &b), 5e20, 5e20 * 1e-6);
    b = box(3e-30f, 4e-30f, 1.0f, 1.0f);
    assert_near(gentrack_box_center_dist(&a, &b), 5e-30, 5e-30 * 1e-6);
    b = box(3.0f * SUBMIN, 4.0f * SUBMIN, 1.0f, 1.0f);
    assert_feq(gentrack_box_center_dist(&a, &b), 5.0f * SUBMIN);
    /* above FLT_MAX: inf */
    a = box(-FLT_MAX, 0.0f, 1.0f, 1.0f);
    b = box(FLT_MAX, 0.0f, 1.0f, 1.0f);
    assert_feq(gentrack_box_center_dist(&a, &b), INFINITY);
    /* invalid: inf */
    b = box(0.0f, 0.0f, 0.0f, 1.0f);
    assert_feq(gentrack_box_center_dist(&a, &b), INFINITY);
    assert_feq(gentrack_box_center_dist(NULL, &a), INFINITY);
}

static void test_dist_cost(void **state)
{
    gentrack_box a = box(0.0f, 0.0f, 3.0f, 4.0f), b; /* diagonal 5 */
    (void)state;

    b = box(0.0f, 0.0f, 30.0f, 40.0f);
    assert_feq(gentrack_box_dist_cost(&a, &b), 0.0f); /* same centre */
    b = box(1000.0f, -1000.0f, 3.0f, 4.0f);
    assert_feq(gentrack_box_dist_cost(&a, &b), 1.0f); /* far apart */
    /* distance 2.5, mean diagonal 5 */
    b = box(2.5f, 0.0f, 4.0f, 3.0f);
    assert_near(gentrack_box_dist_cost(&a, &b), 0.5, 1e-6);
    /* distance 5, diagonals 5 and 10: 5 / 7.5 */
    b = box(3.0f, 4.0f, 6.0f, 8.0f);
    assert_near(gentrack_box_dist_cost(&a, &b), 2.0 / 3.0, 1e-6);
    /* exactly one mean diagonal away: the clamp boundary */
    b = box(-3.0f, 4.0f, 3.0f, 4.0f);
    assert_near(gentrack_box_dist_cost(&a, &b), 1.0, 1e-6);

    /* huge: distance 3e38, diagonals 3e38 * sqrt(2) */
    a = box(0.0f, 0.0f, 3e38f, 3e38f);
    b = box(3e38f, 0.0f, 3e38f, 3e38f);
    assert_near(gentrack_box_dist_cost(&a, &b), 1.0 / sqrt(2.0), 1e-6);
    /* the centre difference overflows float yet the cost is below 1:
     * 1.2 FLT_MAX / (sqrt(2) FLT_MAX) */
    a = box(-0.6f * FLT_MAX, 0.0f, FLT_MAX, FLT_MAX);
    b = box(0.6f * FLT_MAX, 0.0f, FLT_MAX, FLT_MAX);
    assert_near(gentrack_box_dist_cost(&a, &b), 1.2 / sqrt(2.0), 1e-6);
    /* subnormal: distance 5 ulp, diagonals 5 ulp and 10 ulp */
    a = box(0.0f, 0.0f, 3.0f * SUBMIN, 4.0f * SUBMIN);
    b = box(3.0f * SUBMIN, 4.0f * SUBMIN, 6.0f * SUBMIN, 8.0f * SUBMIN);
    assert_near(gentrack_box_dist_cost(&a, &b), 2.0 / 3.0, 1e-6);
    /* tiny boxes far apart */
    b = box(1e30f, 0.0f, SUBMIN, SUBMIN);
    assert_feq(gentrack_box_dist_cost(&a, &b), 1.0f);
    /* invalid: 1 */
    b = box(0.0f, 0.0f, -1.0f, 1.0f);
    assert_feq(gentrack_box_dist_cost(&a, &b), 1.0f);
    assert_feq(gentrack_box_dist_cost(&a, NULL), 1.0f);
}

static void test_diag(void **state)
{
    gentrack_box b = box(100.0f, 100.0f, 3.0f, 4.0f);
    (void)state;

    assert_feq(gentrack_box_diag(&b), 5.0f);
    b = box(0.0f, 0.0f, 5.0f, 12.0f);
    assert_feq(gentrack_box_diag(&b), 13.0f);
    b = box(0.0f, 0.0f, 3e20f, 4e20f);
    assert_near(gentrack_box_diag(&b), 5e20, 5e20 * 1e-6);
    b = box(0.0f, 0.0f, 0.5f * FLT_MAX, 0.5f * FLT_MAX);
    assert_near(gentrack_box_diag(&b), sqrt(0.5) * FLT_MAX, FLT_MAX * 1e-6);
    b = box(0.0f, 0.0f, FLT_MAX, FLT_MAX); /* sqrt(2) FLT_MAX */
    assert_feq(gentrack_box_diag(&b), INFINITY);
    b = box(0.0f, 0.0f, 3.0f * SUBMIN, 4.0f * SUBMIN);
    assert_feq(gentrack_box_diag(&b), 5.0f * SUBMIN);
    b = box(0.0f, 0.0f, 0.0f, 4.0f);
    assert_feq(gentrack_box_diag(&b), 0.0f);
    b = box(0.0f, 0.0f, -3.0f, 4.0f);
    assert_feq(gentrack_box_diag(&b), 0.0f);
    b = box(NAN, 0.0f, 3.0f, 4.0f);
    assert_feq(gentrack_box_diag(&b), 0.0f);
    b = box(0.0f, 0.0f, INFINITY, 4.0f);
    assert_feq(gentrack_box_diag(&b), 0.0f);
    assert_feq(gentrack_box_diag(NULL), 0.0f);
}

/* Every kind of invalid box against a valid one and against itself. */
static void test_invalid_values(void **state)
{
    const gentrack_box good = box(5.0f, 5.0f, 10.0f, 10.0f);
    const gentrack_box bad[] = {
        box(5.0f, 5.0f, 0.0f, 10.0f),       box(5.0f, 5.0f, 10.0f, 0.0f),
        box(5.0f, 5.0f, -0.0f, 10.0f),      box(5.0f, 5.0f, -10.0f, 10.0f),
        box(5.0f, 5.0f, 10.0f, -10.0f),     box(5.0f, 5.0f, -10.0f, -10.0f),
        box(NAN, 5.0f, 10.0f, 10.0f),       box(5.0f, NAN, 10.0f, 10.0f),
        box(5.0f, 5.0f, NAN, 10.0f),        box(5.0f, 5.0f, 10.0f, NAN),
        box(INFINITY, 5.0f, 10.0f, 10.0f),  box(5.0f, -INFINITY, 10.0f, 10.0f),
        box(5.0f, 5.0f, INFINITY, 10.0f),   box(5.0f, 5.0f, 10.0f, INFINITY),
        box(5.0f, 5.0f, -INFINITY, 10.0f),  box(NAN, NAN, NAN, NAN),
    };
    size_t i;
    (void)state;

    for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        assert_false(gentrack_box_valid(&bad[i]));
        check_invalid_pair(&bad[i], &good);
        check_invalid_pair(&bad[i], &bad[i]);
        assert_feq(gentrack_box_diag(&bad[i]), 0.0f);
    }
    check_invalid_pair(NULL, &good);
    check_invalid_pair(NULL, NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_valid),
        cmocka_unit_test(test_tlwh),
        cmocka_unit_test(test_iou_hand),
        cmocka_unit_test(test_iou_extreme),
        cmocka_unit_test(test_iou_reference),
        cmocka_unit_test(test_wild_boxes),
        cmocka_unit_test(test_iou_height_hand),
        cmocka_unit_test(test_iou_combined),
        cmocka_unit_test(test_center_dist),
        cmocka_unit_test(test_dist_cost),
        cmocka_unit_test(test_diag),
        cmocka_unit_test(test_invalid_values),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
