/* Fixed-capacity rectangular linear assignment with forbidden pairs and a
 * cost ceiling, in a caller workspace (no allocation).
 *
 * Problem: rows r (tracks) and columns c (detections), cost[i*stride + j].
 * A pair is allowed when mask is NULL or mask[i*stride + j] != 0, and its
 * cost is finite and <= ceiling. The solver returns a matching M of allowed
 * pairs that minimises
 *
 *     sum_{(i,j) in M} cost_ij  +  ceiling * (number of rows left unmatched)
 *
 * i.e. every row may stay unmatched at price `ceiling`, so a pair is only
 * used when it pays for itself. This is solved exactly as an r x (c + r)
 * assignment in which row i also owns one private "unmatched" column of cost
 * `ceiling`; those columns are implicit, never stored. The algorithm is the
 * shortest augmenting path method (Jonker-Volgenant / Crouse 2016) with dual
 * potentials, O(r^2 (c + r)) time and O(r + c) workspace, computed entirely
 * in float32 (no double arithmetic, for single-precision MCU FPUs; see
 * assign.c for the precision analysis). */
#ifndef GENTRACK_ASSIGN_H
#define GENTRACK_ASSIGN_H

#include <stddef.h>
#include <stdint.h>

#include "gentrack/gentrack.h"

/* Workspace bytes for problems up to max_rows x max_cols; 0 on overflow or
 * when either is 0 or above GENTRACK_SOLVER_LIMIT * 8. */
size_t gentrack_assign_workspace_size(uint32_t max_rows, uint32_t max_cols);

typedef struct gentrack_assign_result {
    float total;        /* sum of costs of matched pairs */
    uint32_t matched;   /* number of matched pairs */
} gentrack_assign_result;

/*
 * Solves one problem. row_to_col[i] receives the matched column or -1;
 * col_to_row[j] the matched row or -1 (either may be NULL if not wanted).
 * Returns GENTRACK_ERR_NULL for a NULL cost (when rows and cols are both
 * non-zero), workspace or result; GENTRACK_ERR_BAD_ARGUMENT when stride <
 * cols, ceiling is not finite and > 0, rows or cols exceed
 * GENTRACK_SOLVER_LIMIT * 8, ws is not GENTRACK_ARENA_ALIGN-aligned, or
 * rows/cols exceed the capacities the workspace was sized for (ws_size <
 * gentrack_assign_workspace_size(rows, cols)). On any error nothing is
 * written (outputs and workspace are untouched). The workspace is scratch:
 * it needs no initialisation and is overwritten. rows == 0 or cols == 0 is
 * valid and matches nothing (ws_size may then be 0). Costs may be negative,
 * +-inf or NaN (NaN and +-inf count as forbidden); any finite magnitude up
 * to FLT_MAX is handled without overflow. total is a compensated float sum,
 * within about 2^-23 * (sum of |matched cost|) of the exact sum, and +-inf
 * only when that sum is (to within that error) beyond float range.
 * Precision: the objective is minimised up to the float rounding of the
 * dual potentials: alternatives closer than the accumulated rounding (an
 * ulp or so of the costs' magnitude per dual update) may be ranked either
 * way. With costs in [0, 1] and a few hundred rows that is far below any
 * meaningful cost difference.
 * Deterministic: the same input gives the same output. Among equally short
 * augmenting paths a free column beats an assigned one, then the lowest
 * index wins; the new row staying unmatched wins a tie against displacing
 * an earlier row. These tie rules are exact when the competing path lengths
 * are equal in float (e.g. equal costs, or small multiples of a common power
 * of two); near-ties within float rounding are resolved deterministically
 * but not necessarily by them.
 */
gentrack_status gentrack_assign_solve(const float *cost, const uint8_t *mask, uint32_t rows,
                                      uint32_t cols, uint32_t stride, float ceiling, void *ws,
                                      size_t ws_size, int32_t *row_to_col, int32_t *col_to_row,
                                      gentrack_assign_result *result);

#endif
