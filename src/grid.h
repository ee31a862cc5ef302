/* Bitset occupancy grid (eq.11) and its 8-connected labelling.
 *
 * The grid covers the image with square cells of `cell` pixels: cols =
 * ceil(width / cell), rows = ceil(height / cell). Occupancy is one bit per
 * cell, rows padded to whole 32-bit words. Labelling is the classic two-pass
 * algorithm over the bitset: pass one walks the runs of set bits of each row
 * (word at a time), gives each run a provisional label or the label of an
 * 8-adjacent run in the row above, and records equivalences in a union-find
 * forest, which a sweep then flattens into compact labels 1..L in raster
 * order of first appearance. The second pass is done lazily: labels are kept
 * per 2x2 block of cells (set cells of one block are always 8-connected), a
 * quarter of a per-cell array, and a read resolves the label of the run that
 * holds the cell. Background cells read as label 0. */
#ifndef GENTRACK_GRID_H
#define GENTRACK_GRID_H

#include <stddef.h>
#include <stdint.h>

#include "arena.h"
#include "geometry.h"

typedef struct gentrack_grid {
    uint32_t cols, rows;        /* cells */
    uint32_t words_per_row;     /* ceil(cols / 32) */
    uint32_t cell;              /* pixels per cell side */
    float img_w, img_h;         /* image size in pixels, for clipping */
    uint32_t *bits;             /* rows * words_per_row; bit (x & 31) of word x >> 5 */
    uint16_t *labels;           /* ceil(rows/2) * ceil(cols/2) blocks: provisional label of
                                   the runs ending in the block, after label() */
    uint16_t *parent;           /* union-find forest; after label(): provisional -> final */
    uint32_t label_cap;         /* ceil(cols/2) * ceil(rows/2) + 1 provisional labels */
    uint32_t block_cols;        /* ceil(cols / 2) */
    uint32_t n_labels;          /* clusters found by the last label() */
    uint32_t n_prov;            /* provisional labels of the last label() */
} gentrack_grid;

/* Number of provisional labels the labeller may need for a grid of
 * cols x rows (an upper bound for 8-connectivity), or 0 for empty grids.
 * Saturates at UINT32_MAX. */
uint32_t gentrack_grid_label_capacity(uint32_t cols, uint32_t rows);

/* Places a grid for an image of width x height pixels with the given cell
 * size in a layout walk (SIZE, PLACE or CHECK mode; see arena.h). The caller
 * has validated width, height >= 1, cell >= 1 and the label capacity
 * (<= GENTRACK_GRID_LABEL_LIMIT). In PLACE mode the grid is cleared; in CHECK
 * mode only the pointers are set. A grid needing more than 65536 label
 * entries, or whose size overflows, sets l->overflow instead. */
void gentrack_grid_layout(gentrack_layout *l, gentrack_grid *g, uint32_t width, uint32_t height,
                          uint32_t cell);

/* Clears every bit; n_labels becomes 0. */
void gentrack_grid_clear(gentrack_grid *g);

#if GENTRACK_TESTING /* only the tests call it */
/*
 * eq.11: marks the cells covered by box b inflated by `inflate` * (w, h) on
 * each side, i.e. the closed box x in [x_lo, x_hi], y in [y_lo, y_hi] with
 * the edges computed in float (single precision, IEEE round-to-nearest, each
 * operation rounded to float, no fused multiply-add) as
 *     hw = (0.5f + inflate) * w,   x_lo = u - hw,   x_hi = u + hw,
 *     hh = (0.5f + inflate) * h,   y_lo = v - hh,   y_hi = v + hh
 * (an edge that overflows is +-inf and is clipped like any other), clipped
 * to the half-open image [0, img_w) x [0, img_h). Cell (x, y) holds the
 * pixels [x*cell, (x+1)*cell) x [y*cell, (y+1)*cell) and is marked when it
 * meets the clipped box; from the float edges on, the cell test is exact
 * (integer arithmetic after clamping, no further rounding). Returns the
 * number of rows touched (0 when the box is invalid, inflate is negative or
 * non-finite, or the inflated box lies wholly outside the image).
 */
uint32_t gentrack_grid_mark_box(gentrack_grid *g, const gentrack_box *b, float inflate);
#endif

/* Cells of a grid, inclusive: x0..x1, y0..y1. */
typedef struct gentrack_cell_rect {
    uint16_t x0, y0, x1, y1;
} gentrack_cell_rect;

/* gentrack_grid_mark_box that also gives the cells it marked (cells may be
 * NULL; left alone when nothing is marked). */
uint32_t gentrack_grid_mark_box_cells(gentrack_grid *g, const gentrack_box *b, float inflate,
                                      gentrack_cell_rect *cells);

/* The cells a pixel rectangle [x0, x1] x [y0, y1] meets, clipped to the
 * image, by the same rule as mark_box; 0 when it meets none or a value is
 * not finite. */
int gentrack_grid_cells_in(const gentrack_grid *g, float x0, float y0, float x1, float y1,
                           gentrack_cell_rect *cells);

/* Inserts v into the sorted label set out[0..*n) (no duplicates). When the
 * set already holds cap labels, keeps the cap smallest and sets *trunc. */
void gentrack_label_set_insert(uint16_t *out, uint32_t *n, uint32_t cap, uint16_t v, int *trunc);

#if GENTRACK_TESTING /* only the tests call it */
/* Sets or reads one cell (out of range: ignored / 0). */
void gentrack_grid_set(gentrack_grid *g, uint32_t x, uint32_t y);
#endif
int gentrack_grid_get(const gentrack_grid *g, uint32_t x, uint32_t y);

/* Two-pass 8-connected labelling; returns the number of clusters L. */
uint32_t gentrack_grid_label(gentrack_grid *g);

/* Label (1..L) of the cell holding pixel (px, py); 0 for background, for a
 * point outside the image, or a non-finite point. Valid after label(). */
uint32_t gentrack_grid_label_at(const gentrack_grid *g, float px, float py);

/* Label of cell (x, y); 0 for background or out of range. Valid for the
 * bits as the last label() saw them. Cost: one scan to the end of the
 * cell's run (a word at a time). */
uint32_t gentrack_grid_label_cell(const gentrack_grid *g, uint32_t x, uint32_t y);

#if GENTRACK_TESTING /* only the tests call it */
/*
 * Distinct labels of the occupied cells that intersect the closed pixel
 * rectangle [x0, x1] x [y0, y1] (clipped to the image as in mark_box),
 * written to out in increasing order. Returns how many were written (at most
 * cap; out may be NULL when cap is 0); *truncated (if not NULL) is set to 1
 * when more distinct labels exist than cap, else 0, and then out holds the
 * cap smallest. A non-finite or empty rectangle gives 0. Used to map a
 * detection to every cluster its expanded region touches.
 */
uint32_t gentrack_grid_labels_in_rect(const gentrack_grid *g, float x0, float y0, float x1,
                                      float y1, uint16_t *out, uint32_t cap, int *truncated);
#endif

#endif
