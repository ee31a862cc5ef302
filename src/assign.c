/* Rectangular assignment by shortest augmenting paths (Jonker-Volgenant as
 * laid out by Crouse 2016, the scheme of scipy's linear_sum_assignment).
 *
 * Rows are augmented one at a time. Each augmentation is a Dijkstra search
 * over reduced costs cost_ij - u_i - v_j, which the dual updates keep >= 0
 * on every edge out of an already assigned row, so the search is exact even
 * with negative costs (only the source row's edges can be negative, and every
 * path uses exactly one of them).
 *
 * The private "unmatched" column c + k of row k is never stored. Only row k
 * reaches it, so while k is scanned it is free, and its tentative distance
 * is fixed the moment k is scanned: the search keeps one best such candidate
 * instead of r extra columns. It is only ever popped as the sink, whose
 * potential update is zero, so its v stays 0 and needs no storage either. A
 * row that takes its own column is never entered again (no other column
 * leads to it), which matches the optimum: leaving a row out is final.
 *
 * Single precision. All arithmetic is float (the library targets MCUs with
 * a single-precision FPU, where double would be soft-float library calls).
 * What that takes:
 *
 * - Range. Let M = max(ceiling, -lowest allowed cost). Every finalised path
 *   length lies in [-M, ceiling] (the current row starts at u = 0 and its
 *   private column is at distance `ceiling`), so every dual change is in
 *   [0, 2M]; v_j starts at 0 and only falls, and a column once assigned
 *   stays assigned with u_i + v_j = cost_ij and u_i <= ceiling, so all
 *   potentials stay within about 2M and the sums formed in a scan within
 *   about 6M. When M > 2^100 (costs or a ceiling near the ends of the float
 *   range) every cost and the ceiling are multiplied by 2^-32 as they are
 *   read. A power of two scales exactly except for magnitudes below 2^-94,
 *   which turn subnormal, far below the resolution of such a problem; so even
 *   +-FLT_MAX costs cannot overflow. Which pairs are allowed is always
 *   decided on the unscaled values.
 * - Rounding. In float the reduced cost of an edge out of an assigned row
 *   can come out a few ulps below 0, i.e. a path length a little below the
 *   distance of the row it leaves. Such path lengths (and the row's private
 *   column) are clamped up to that distance: the reduced cost is clamped to
 *   0. Then columns are finalised in non-decreasing distance exactly, every
 *   dual change min_val - dist_j is >= 0, and the invariants the search and
 *   the augmentation rely on hold whatever the rounding; only the values of
 *   the potentials carry error.
 * - Termination does not depend on the arithmetic either: each pass of the
 *   search finalises a column or ends it; the current row's private column
 *   always has a finite distance (the scaled ceiling), so the search ends at
 *   a finite distance; a column finalised at a finite distance has a
 *   predecessor row scanned earlier in the same search, so the augmentation
 *   walks strictly back to the current row. A forbidden pair's candidate is
 *   +inf or NaN and never enters a distance (it fails the `<` test), so no
 *   distance is ever NaN.
 * - Precision. Each dual update adds an error of an ulp or so of the
 *   potentials (about 2^-24 * 2M), so the objective is optimal to within an
 *   amount of order r^2 * 2^-24 * M in the worst case, and in practice far
 *   less: on random problems up to 300 x 300 with costs in [0, 1] this
 *   solver returns the same matching as the former double version; only
 *   alternatives closer than float resolution come out differently (costs
 *   of order 10 with 1e-5 noise: objective within 2e-7 relative). The
 *   tracker's costs are in [0, 1] with at most a few hundred rows, so float
 *   potentials are ample. Two matchings whose objectives differ by less than
 *   the rounding error may be ranked either way (deterministically), so the
 *   tie rules in assign.h are exact only when the competing path lengths
 *   come out bit-identical, as they do for instance when all costs are small
 *   multiples of a common power of two (equal costs, small integers).
 * - The total is a Kahan-compensated float sum (of the scaled costs, scaled
 *   back at the end, so it is +-inf only when the sum is beyond float range),
 *   accurate to about 2^-23 * (sum of |matched cost|). A build with
 *   -ffast-math may drop the compensation; the solver itself needs no
 *   particular floating-point mode beyond IEEE single precision. */
#include "assign.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#define ASSIGN_MAX_SIDE (GENTRACK_SOLVER_LIMIT * 8u)

/* Magnitude above which costs are scaled down by 2^-32 (see above). */
#define ASSIGN_SCALE_ABOVE 0x1p100f
#define ASSIGN_SCALE_DOWN 0x1p-32f
#define ASSIGN_SCALE_UP 0x1p32f

/* Every workspace array holds 4-byte elements. */
typedef char assign_float_is_32_bits[(sizeof(float) == 4 && FLT_MANT_DIG == 24) ? 1 : -1];

/* Byte offsets of the workspace arrays, packed at 4-byte granularity (every
 * element is 4 bytes, so all are aligned whenever ws is). */
typedef struct assign_layout {
    size_t u;         /* float[rows]: row potentials */
    size_t v;         /* float[cols]: column potentials */
    size_t dist;      /* float[cols]: shortest path lengths of this search */
    size_t path;      /* int32[cols]: predecessor row of each column */
    size_t row4col;   /* int32[cols]: row holding each column, -1 when free */
    size_t col4row;   /* int32[rows]: column of each row; cols + i = unmatched */
    size_t remaining; /* int32[cols]: open columns first, finalised ones after */
    size_t total;     /* rounded up to a multiple of 8 */
} assign_layout;

static size_t take(size_t *offset, size_t count)
{
    size_t at = *offset;
    *offset += count * 4u;
    return at;
}

/* Sides are at most ASSIGN_MAX_SIDE, so the total (8 bytes per row and 20
 * per column) cannot overflow even a 32-bit size_t. */
static void assign_layout_compute(assign_layout *l, size_t rows, size_t cols)
{
    size_t off = 0;
    l->u = take(&off, rows);
    l->v = take(&off, cols);
    l->dist = take(&off, cols);
    l->path = take(&off, cols);
    l->row4col = take(&off, cols);
    l->col4row = take(&off, rows);
    l->remaining = take(&off, cols);
    l->total = (off + 7u) & ~(size_t)7u;
}

size_t gentrack_assign_workspace_size(uint32_t max_rows, uint32_t max_cols)
{
    assign_layout l;
    if (max_rows == 0 || max_cols == 0 || max_rows > ASSIGN_MAX_SIDE || max_cols > ASSIGN_MAX_SIDE)
        return 0;
    assign_layout_compute(&l, max_rows, max_cols);
    return l.total;
}

/* Finite and not above the ceiling; NaN fails both comparisons. */
static int cost_allowed(float c, float ceiling)
{
    return (c <= ceiling) & (c >= -FLT_MAX);
}

/* 1 when the problem's magnitude M (see the header comment) exceeds
 * ASSIGN_SCALE_ABOVE: the ceiling does, or some allowed cost is below
 * -ASSIGN_SCALE_ABOVE (such a cost is always <= ceiling). One cheap pass. */
static int assign_needs_scaling(const float *cost, const uint8_t *mask, uint32_t rows,
                                uint32_t cols, uint32_t stride, float ceiling)
{
    uint32_t i, j;
    if (ceiling > ASSIGN_SCALE_ABOVE)
        return 1;
    for (i = 0; i < rows; i++) {
        const float *crow = cost + (size_t)i * stride;
        int big = 0;
        if (mask == NULL) {
            for (j = 0; j < cols; j++)
                big |= (crow[j] < -ASSIGN_SCALE_ABOVE) & (crow[j] >= -FLT_MAX);
        } else {
            const uint8_t *mrow = mask + (size_t)i * stride;
            for (j = 0; j < cols; j++)
                big |= (crow[j] < -ASSIGN_SCALE_ABOVE) & (crow[j] >= -FLT_MAX) & (mrow[j] != 0);
        }
        if (big)
            return 1;
    }
    return 0;
}

gentrack_status gentrack_assign_solve(const float *cost, const uint8_t *mask, uint32_t rows,
                                      uint32_t cols, uint32_t stride, float ceiling, void *ws,
                                      size_t ws_size, int32_t *row_to_col, int32_t *col_to_row,
                                      gentrack_assign_result *result)
{
    /* Added to a path length: a forbidden pair becomes +inf (or NaN for a
     * -inf cost), which never relaxes anything, without a branch. */
    const float penalty[2] = {INFINITY, 0.0f};
    assign_layout l;
    uint8_t *base;
    float *u, *v, *dist;
    int32_t *path, *row4col, *col4row, *remaining;
    float scale, unscale, ceiling_s;
    float sum = 0.0f, comp = 0.0f; /* Kahan sum of the matched costs */
    uint32_t matched = 0;
    uint32_t cur, i, j, k;

    /* Everything is validated before anything is written, so a failed call
     * leaves the outputs and the workspace untouched. */
    if (result == NULL || ws == NULL)
        return GENTRACK_ERR_NULL;
    if (rows != 0 && cols != 0 && cost == NULL)
        return GENTRACK_ERR_NULL;
    if (rows > ASSIGN_MAX_SIDE || cols > ASSIGN_MAX_SIDE)
        return GENTRACK_ERR_BAD_ARGUMENT;
    if (((uintptr_t)ws & (uintptr_t)(GENTRACK_ARENA_ALIGN - 1u)) != 0)
        return GENTRACK_ERR_BAD_ARGUMENT;
    if (!(ceiling > 0.0f && ceiling <= FLT_MAX))
        return GENTRACK_ERR_BAD_ARGUMENT;
    if (rows != 0 && cols != 0 && stride < cols)
        return GENTRACK_ERR_BAD_ARGUMENT;
    if (ws_size < gentrack_assign_workspace_size(rows, cols))
        return GENTRACK_ERR_BAD_ARGUMENT;

    if (rows == 0 || cols == 0) {
        if (row_to_col != NULL)
            for (i = 0; i < rows; i++)
                row_to_col[i] = -1;
        if (col_to_row != NULL)
            for (j = 0; j < cols; j++)
                col_to_row[j] = -1;
        result->total = 0.0f;
        result->matched = 0;
        return GENTRACK_OK;
    }

    if (assign_needs_scaling(cost, mask, rows, cols, stride, ceiling)) {
        scale = ASSIGN_SCALE_DOWN;
        unscale = ASSIGN_SCALE_UP;
    } else {
        scale = 1.0f;
        unscale = 1.0f;
    }
    ceiling_s = ceiling * scale;

    assign_layout_compute(&l, rows, cols);
    base = (uint8_t *)ws;
    u = (float *)(void *)(base + l.u);
    v = (float *)(void *)(base + l.v);
    dist = (float *)(void *)(base + l.dist);
    path = (int32_t *)(void *)(base + l.path);
    row4col = (int32_t *)(void *)(base + l.row4col);
    col4row = (int32_t *)(void *)(base + l.col4row);
    remaining = (int32_t *)(void *)(base + l.remaining);

    for (j = 0; j < cols; j++) {
        v[j] = 0.0f;
        row4col[j] = -1;
    }

    for (cur = 0; cur < rows; cur++) {
        float min_val = 0.0f;
        float dummy_dist = INFINITY; /* best private column of a scanned row */
        uint32_t dummy_row = cur;
        uint32_t n_open = cols;
        uint32_t row = cur;
        int32_t sink;

        u[cur] = 0.0f;
        col4row[cur] = -1;
        /* Ascending order keeps the scans close to sequential. */
        for (j = 0; j < cols; j++) {
            dist[j] = INFINITY;
            remaining[j] = (int32_t)j;
        }

        for (;;) {
            const float *crow = cost + (size_t)row * stride;
            const uint8_t *mrow = mask != NULL ? mask + (size_t)row * stride : NULL;
            const float row_base = min_val - u[row];
            /* Paths out of an assigned row are never shorter than the row
             * itself (reduced costs >= 0); what rounding pushes below is
             * clamped to it. The source row cur, scanned first and only
             * then, may have negative edges; they are left alone. */
            const float at_least = row == cur ? -INFINITY : min_val;
            float lowest = INFINITY;
            int32_t best = -1;
            uint32_t best_k = 0;
            int best_free = 0;
            float d;

            /* The private column is fixed once its row is scanned. On a tie
             * the earlier scanned row keeps it; cur is scanned first, so the
             * new row stays out rather than pushing an earlier row out at
             * equal cost. */
            d = row_base + ceiling_s;
            d = d < at_least ? at_least : d;
            if (d < dummy_dist) {
                dummy_dist = d;
                dummy_row = row;
            }

            /* Relax this row's edges and find the shortest open distance.
             * Written without data-dependent branches: the allowed test and
             * the comparisons are close to random and would mispredict. */
            for (k = 0; k < n_open; k++) {
                const uint32_t jj = (uint32_t)remaining[k];
                const float cij = crow[jj];
                const float old = dist[jj];
                float s;
                uint32_t s_bits, old_bits;
                int32_t closer;
                int ok = cost_allowed(cij, ceiling);
                if (mrow != NULL)
                    ok &= mrow[jj] != 0;
                d = row_base + cij * scale - v[jj] + penalty[ok];
                /* (a < b ? a : b) compiles to a min instruction. The path
                 * store is blended with a mask taken from the bits, so the
                 * compiler does not turn the comparison back into a branch. */
                s = d < old ? d : old;
                memcpy(&s_bits, &s, sizeof(s_bits));
                memcpy(&old_bits, &old, sizeof(old_bits));
                closer = -(int32_t)(s_bits != old_bits);
                path[jj] = (path[jj] & ~closer) | ((int32_t)row & closer);
                dist[jj] = s;
                lowest = s < lowest ? s : lowest;
            }

            /* The clamp to at_least (see the header comment), kept out of
             * the loop above because it is needed only when rounding has
             * made a reduced cost negative. Every open distance was >=
             * at_least before this scan (at_least is the last finalised
             * distance), so this gives the same distances as clamping each
             * candidate before taking the min; at most the predecessor of
             * a column already at exactly at_least may switch to this row,
             * an equally short path. */
            if (lowest < at_least) {
                for (k = 0; k < n_open; k++) {
                    const uint32_t jj = (uint32_t)remaining[k];
                    dist[jj] = dist[jj] < at_least ? at_least : dist[jj];
                }
                lowest = at_least;
            }

            /* Among the open columns at that distance a free one wins (it
             * ends the search), then the lowest index. Ties are rare, so
             * this second pass is cheap and predictable. */
            if (lowest <= dummy_dist) {
                for (k = 0; k < n_open; k++) {
                    const int32_t jj = remaining[k];
                    if (dist[jj] == lowest) {
                        const int is_free = row4col[jj] < 0;
                        if (best < 0 || (is_free && !best_free) ||
                            (is_free == best_free && jj < best)) {
                            best = jj;
                            best_k = k;
                            best_free = is_free;
                        }
                    }
                }
            }

            /* The private column is free and has a higher index than every
             * real one, so it wins ties only against an assigned column. */
            if (best < 0 || dummy_dist < lowest || (dummy_dist == lowest && !best_free)) {
                min_val = dummy_dist;
                sink = (int32_t)(cols + dummy_row);
                break;
            }
            /* Finalise: move it behind the open part of the list. */
            min_val = lowest;
            n_open--;
            remaining[best_k] = remaining[n_open];
            remaining[n_open] = best;
            if (best_free) {
                sink = best;
                break;
            }
            row = (uint32_t)row4col[best];
        }

        /* Dual update (as in Crouse 2016) over the finalised columns. Each
         * assigned one led to exactly one scanned row, its holder; a real
         * sink is still free here and its change would be zero. Columns are
         * finalised in non-decreasing distance, so delta >= 0. */
        u[cur] += min_val;
        for (k = n_open; k < cols; k++) {
            const int32_t jj = remaining[k];
            const int32_t holder = row4col[jj];
            if (holder >= 0) {
                const float delta = min_val - dist[jj];
                v[jj] -= delta;
                u[holder] += delta;
            }
        }

        /* Augment back along the path to cur. */
        for (;;) {
            int32_t prev;
            uint32_t r;
            if (sink >= (int32_t)cols) {
                r = (uint32_t)sink - cols;
            } else {
                r = (uint32_t)path[sink];
                row4col[sink] = (int32_t)r;
            }
            prev = col4row[r];
            col4row[r] = sink;
            sink = prev;
            if (r == cur)
                break;
        }
    }

    for (i = 0; i < rows; i++) {
        const int32_t c = col4row[i];
        const int32_t out = c < (int32_t)cols ? c : -1;
        if (out >= 0) {
            /* Kahan step. At most 8192 scaled costs of magnitude at most
             * 2^100: nothing here can overflow. */
            const float y = cost[(size_t)i * stride + (uint32_t)out] * scale - comp;
            const float t = sum + y;
            comp = (t - sum) - y;
            sum = t;
            matched++;
        }
        if (row_to_col != NULL)
            row_to_col[i] = out;
    }
    if (col_to_row != NULL)
        for (j = 0; j < cols; j++)
            col_to_row[j] = row4col[j];
    result->total = sum * unscale; /* exact, or +-inf beyond float range */
    result->matched = matched;
    return GENTRACK_OK;
}
