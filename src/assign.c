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
 * Potentials and path lengths are double: float costs convert exactly and
 * the sums of up to r + c of them stay far from the precision where near
 * ties would be misjudged. */
#include "assign.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#define ASSIGN_MAX_SIDE (GENTRACK_SOLVER_LIMIT * 8u)

/* Byte offsets of the workspace arrays. Every array starts on an 8-byte
 * boundary, so the doubles are aligned whenever ws is. */
typedef struct assign_layout {
    size_t u;         /* double[rows]: row potentials */
    size_t v;         /* double[cols]: column potentials */
    size_t dist;      /* double[cols]: shortest path lengths of this search */
    size_t path;      /* int32[cols]: predecessor row of each column */
    size_t row4col;   /* int32[cols]: row holding each column, -1 when free */
    size_t col4row;   /* int32[rows]: column of each row; cols + i = unmatched */
    size_t remaining; /* int32[cols]: open columns first, finalised ones after */
    size_t total;
} assign_layout;

static size_t take(size_t *offset, size_t bytes)
{
    size_t at = *offset;
    *offset += (bytes + 7u) & ~(size_t)7u;
    return at;
}

/* Sides are at most ASSIGN_MAX_SIDE, so the total (about 28 * 8192 bytes
 * per side) cannot overflow even a 32-bit size_t. */
static void assign_layout_compute(assign_layout *l, size_t rows, size_t cols)
{
    size_t off = 0;
    l->u = take(&off, rows * sizeof(double));
    l->v = take(&off, cols * sizeof(double));
    l->dist = take(&off, cols * sizeof(double));
    l->path = take(&off, cols * sizeof(int32_t));
    l->row4col = take(&off, cols * sizeof(int32_t));
    l->col4row = take(&off, rows * sizeof(int32_t));
    l->remaining = take(&off, cols * sizeof(int32_t));
    l->total = off;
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

gentrack_status gentrack_assign_solve(const float *cost, const uint8_t *mask, uint32_t rows,
                                      uint32_t cols, uint32_t stride, float ceiling, void *ws,
                                      size_t ws_size, int32_t *row_to_col, int32_t *col_to_row,
                                      gentrack_assign_result *result)
{
    /* Added to a path length: a forbidden pair becomes +inf (or NaN for a
     * -inf cost), which never relaxes anything, without a branch. */
    const double penalty[2] = {INFINITY, 0.0};
    assign_layout l;
    uint8_t *base;
    double *u, *v, *dist;
    int32_t *path, *row4col, *col4row, *remaining;
    double total = 0.0;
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

    assign_layout_compute(&l, rows, cols);
    base = (uint8_t *)ws;
    u = (double *)(void *)(base + l.u);
    v = (double *)(void *)(base + l.v);
    dist = (double *)(void *)(base + l.dist);
    path = (int32_t *)(void *)(base + l.path);
    row4col = (int32_t *)(void *)(base + l.row4col);
    col4row = (int32_t *)(void *)(base + l.col4row);
    remaining = (int32_t *)(void *)(base + l.remaining);

    for (j = 0; j < cols; j++) {
        v[j] = 0.0;
        row4col[j] = -1;
    }

    for (cur = 0; cur < rows; cur++) {
        double min_val = 0.0;
        double dummy_dist = INFINITY; /* best private column of a scanned row */
        uint32_t dummy_row = 0;
        uint32_t n_open = cols;
        uint32_t row = cur;
        int32_t sink;

        u[cur] = 0.0;
        col4row[cur] = -1;
        /* Ascending order keeps the scans close to sequential. */
        for (j = 0; j < cols; j++) {
            dist[j] = INFINITY;
            remaining[j] = (int32_t)j;
        }

        for (;;) {
            const float *crow = cost + (size_t)row * stride;
            const uint8_t *mrow = mask != NULL ? mask + (size_t)row * stride : NULL;
            const double row_base = min_val - u[row];
            double lowest = INFINITY;
            int32_t best = -1;
            uint32_t best_k = 0;
            int best_free = 0;
            double d;

            /* The private column is fixed once its row is scanned. On a tie
             * the earlier scanned row keeps it; cur is scanned first, so the
             * new row stays out rather than pushing an earlier row out at
             * equal cost. */
            d = row_base + (double)ceiling;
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
                const double old = dist[jj];
                double s;
                uint64_t s_bits, old_bits;
                int32_t closer;
                int ok = cost_allowed(cij, ceiling);
                if (mrow != NULL)
                    ok &= mrow[jj] != 0;
                d = row_base + (double)cij - v[jj] + penalty[ok];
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
         * sink is still free here and its change would be zero. */
        u[cur] += min_val;
        for (k = n_open; k < cols; k++) {
            const int32_t jj = remaining[k];
            const int32_t holder = row4col[jj];
            if (holder >= 0) {
                const double delta = min_val - dist[jj];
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
            total += (double)cost[(size_t)i * stride + (uint32_t)out];
            matched++;
        }
        if (row_to_col != NULL)
            row_to_col[i] = out;
    }
    if (col_to_row != NULL)
        for (j = 0; j < cols; j++)
            col_to_row[j] = row4col[j];
    result->total = (float)total;
    result->matched = matched;
    return GENTRACK_OK;
}
