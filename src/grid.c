#include "grid.h"

#include <limits.h>
#include <math.h>
#include <string.h>

#define ALL_ONES UINT32_C(0xFFFFFFFF)

/* 16-bit labels: provisional labels 1..65535, so parent[] has at most 65536
 * entries (index 0 is the background). */
#define LABEL_ENTRIES_MAX UINT32_C(65536)

/* Index of the lowest set bit; w != 0. GENTRACK_PORTABLE_CTZ forces the
 * fallback so the tests can exercise it with GCC too. */
static inline uint32_t ctz32(uint32_t w)
{
#if defined(__GNUC__) && !defined(GENTRACK_PORTABLE_CTZ)
#if UINT_MAX >= 0xFFFFFFFFu
    return (uint32_t)__builtin_ctz((unsigned int)w);
#else
    return (uint32_t)__builtin_ctzl((unsigned long)w);
#endif
#else
    /* binary search on the isolated lowest bit */
    uint32_t n = 0;
    w &= (uint32_t)(~w + 1u);
    if ((w & UINT32_C(0x0000FFFF)) == 0)
        n += 16;
    if ((w & UINT32_C(0x00FF00FF)) == 0)
        n += 8;
    if ((w & UINT32_C(0x0F0F0F0F)) == 0)
        n += 4;
    if ((w & UINT32_C(0x33333333)) == 0)
        n += 2;
    if ((w & UINT32_C(0x55555555)) == 0)
        n += 1;
    return n;
#endif
}

static uint32_t words_for(uint32_t cols)
{
    return cols / 32u + (cols % 32u != 0);
}

/* Row scanner: one row of the bitset. Padding bits past cols (normally
 * clear; set ones are never trusted) need no masking: every scan below
 * returns cols or more for a set bit there, a run that reaches them ends at
 * cols, and every caller takes a result >= cols as "none". */
typedef struct row_scan {
    const uint32_t *w;
    uint32_t nw;   /* words in the row */
    uint32_t cols;
} row_scan;

static inline uint32_t scan_word(const row_scan *r, uint32_t i)
{
    return r->w[i];
}

/* First set cell >= x; cols when there is none, or more for a set padding bit. */
static inline uint32_t next_set(const row_scan *r, uint32_t x)
{
    uint32_t i, w;

    if (x >= r->cols)
        return r->cols;
    i = x >> 5;
    w = scan_word(r, i) & (uint32_t)(ALL_ONES << (x & 31u));
    while (w == 0) {
        if (++i >= r->nw)
            return r->cols;
        w = scan_word(r, i);
    }
    return (i << 5) + ctz32(w);
}

/* First set cell in [x, hi] (hi < cols), or cols when there is none: the
 * scan stops at hi's word instead of running to the end of the row. */
static inline uint32_t next_set_within(const row_scan *r, uint32_t x, uint32_t hi)
{
    const uint32_t last = hi >> 5;
    uint32_t i, w;

    if (x > hi)
        return r->cols;
    i = x >> 5;
    w = scan_word(r, i) & (uint32_t)(ALL_ONES << (x & 31u));
    while (w == 0) {
        if (++i > last)
            return r->cols;
        w = scan_word(r, i);
    }
    x = (i << 5) + ctz32(w);
    return x <= hi ? x : r->cols;
}

/* Whether two rows hold the same cells (padding included: rows that differ
 * only there take the general path, which ignores it). */
static int same_row(const row_scan *a, const row_scan *b)
{
    uint32_t i, diff = 0;
    /* no early exit: one pass the compiler vectorises, no branch per word */
    for (i = 0; i < a->nw; i++)
        diff |= a->w[i] ^ b->w[i];
    return diff == 0;
}

/* First clear cell >= x (x < cols); cols when the run reaches the edge. The
 * masked padding reads as clear, so the result never exceeds cols. */
static inline uint32_t next_clear(const row_scan *r, uint32_t x)
{
    uint32_t i = x >> 5, w;

    w = (uint32_t)~scan_word(r, i) & (uint32_t)(ALL_ONES << (x & 31u));
    while (w == 0) {
        if (++i >= r->nw)
            return r->cols;
        w = (uint32_t)~scan_word(r, i);
    }
    x = (i << 5) + ctz32(w);
    return x < r->cols ? x : r->cols;
}

/* Largest float below 2^32: every float in [0, PIXEL_MAX] converts to
 * uint32_t without undefined behaviour. */
#define PIXEL_MAX 4294967040.0f

/* floor(v) as an integer for v in [0, +inf], saturating at PIXEL_MAX. The
 * clamp happens in float, before the conversion (an out-of-range float to
 * integer conversion is undefined); the conversion truncates, which is
 * floor for v >= 0. */
static uint32_t pixel_floor(float v)
{
    return (uint32_t)(v < PIXEL_MAX ? v : PIXEL_MAX);
}

/*
 * Cells [*first, *last] met by the closed pixel interval [lo, hi] clipped to
 * the half-open image extent [0, extent); cell k spans [k*cell, (k+1)*cell).
 * Returns 0 when the clipped interval is empty.
 *
 * Exact, in integers: for v >= 0 and an integer cell >= 1, floor(v / cell) =
 * floor(v) / cell (integer division), so no division is rounded and a value
 * a hair below a cell edge never lands on it. lo and hi may be +-inf. The
 * clamps to n - 1 only matter if extent and n disagree (or extent > 2^32).
 */
static int cell_span(float lo, float hi, float extent, uint32_t cell, uint32_t n,
                     uint32_t *first, uint32_t *last)
{
    uint32_t f, e;

    /* written so that NaN fails every test */
    if (n == 0 || cell == 0 || !(extent > 0.0f) || !(lo <= hi) || !(hi >= 0.0f) ||
        !(lo < extent))
        return 0;
    if (lo < 0.0f)
        lo = 0.0f; /* also turns -0.0f and -inf into 0 */
    f = pixel_floor(lo) / cell;
    e = hi >= extent ? n - 1u : pixel_floor(hi) / cell;
    *first = f < n - 1u ? f : n - 1u;
    *last = e < n - 1u ? e : n - 1u;
    return 1;
}

/* ceil(n / 2): 2x2 blocks along one side. */
static uint32_t half_up(uint32_t n)
{
    return n / 2u + (n & 1u);
}

uint32_t gentrack_grid_label_capacity(uint32_t cols, uint32_t rows)
{
    uint64_t n;

    if (cols == 0 || rows == 0)
        return 0;
    n = (uint64_t)half_up(cols) * (uint64_t)half_up(rows) + 1u;
    return n > UINT32_MAX ? UINT32_MAX : (uint32_t)n;
}

void gentrack_grid_layout(gentrack_layout *l, gentrack_grid *g, uint32_t width, uint32_t height,
                          uint32_t cell)
{
    uint32_t cols = 0, rows = 0, wpr, cap;
    size_t nwords = 0, ncells = 0;
    uint32_t *bits;
    uint16_t *labels, *parent;

    if (l == NULL || g == NULL)
        return;
    if (cell != 0 && width != 0 && height != 0) {
        cols = width / cell + (width % cell != 0);
        rows = height / cell + (height % cell != 0);
    }
    wpr = words_for(cols);
    cap = gentrack_grid_label_capacity(cols, rows);
    /* A grid whose labels do not fit 16 bits, or whose size overflows, fails
     * the whole walk rather than being placed too small. */
    if (cap > LABEL_ENTRIES_MAX || !gentrack_size_mul(rows, wpr, &nwords) ||
        !gentrack_size_mul(half_up(rows), half_up(cols), &ncells))
        l->overflow = 1;
    bits = GENTRACK_TAKE(l, uint32_t, nwords);
    labels = GENTRACK_TAKE(l, uint16_t, ncells);
    parent = GENTRACK_TAKE(l, uint16_t, cap);
    if (l->overflow) {
        bits = NULL;
        labels = NULL;
        parent = NULL;
    }
    g->bits = bits;
    g->labels = labels;
    g->parent = parent;
    if (l->mode == GENTRACK_LAYOUT_CHECK)
        return;
    g->cols = cols;
    g->rows = rows;
    g->words_per_row = wpr;
    g->cell = cell;
    g->img_w = (float)width;
    g->img_h = (float)height;
    g->label_cap = cap;
    g->block_cols = half_up(cols);
    g->n_labels = 0;
    g->n_prov = 0;
    if (l->mode == GENTRACK_LAYOUT_PLACE && bits != NULL) {
        /* labels and parent need no clearing for correctness; clearing them
         * once keeps the whole arena deterministic */
        memset(bits, 0, nwords * sizeof *bits);
        memset(labels, 0, ncells * sizeof *labels);
        memset(parent, 0, (size_t)cap * sizeof *parent);
    }
}

/* The grid's fields are consistent enough to index bits[]. */
static int bits_ok(const gentrack_grid *g)
{
    return g != NULL && g->bits != NULL && g->cols != 0 && g->rows != 0 &&
           g->words_per_row == words_for(g->cols);
}

void gentrack_grid_clear(gentrack_grid *g)
{
    if (g == NULL)
        return;
    g->n_labels = 0;
    g->n_prov = 0;
    if (bits_ok(g))
        memset(g->bits, 0, (size_t)g->rows * g->words_per_row * sizeof *g->bits);
}

#if GENTRACK_TESTING
uint32_t gentrack_grid_mark_box(gentrack_grid *g, const gentrack_box *b, float inflate)
{
    return gentrack_grid_mark_box_cells(g, b, inflate, NULL);
}
#endif

uint32_t gentrack_grid_mark_box_cells(gentrack_grid *g, const gentrack_box *b, float inflate,
                                      gentrack_cell_rect *cells)
{
    float hw, hh, x_lo, x_hi, y_lo, y_hi;
    uint32_t x0, x1, y0, y1, y, wa, wb, i, stride;
    uint32_t lo_mask, hi_mask, *row;

    if (!bits_ok(g) || b == NULL)
        return 0;
    if (!isfinite(b->u) || !isfinite(b->v) || !isfinite(b->w) || !isfinite(b->h) ||
        !(b->w > 0.0f) || !(b->h > 0.0f) || !isfinite(inflate) || !(inflate >= 0.0f))
        return 0;
    /* eq.11: the box grown by inflate * (w, h) on each side, in float, one
     * rounding per operation exactly as documented in grid.h. hw > 0 (it may
     * overflow to +inf) and u is finite, so the edges are never NaN; an
     * infinite edge is clipped like any other. Separate statements, and the
     * build's -ffp-contract=off, keep u - hw from becoming an FMA. */
    hw = (0.5f + inflate) * b->w;
    hh = (0.5f + inflate) * b->h;
    x_lo = b->u - hw;
    x_hi = b->u + hw;
    y_lo = b->v - hh;
    y_hi = b->v + hh;
    if (!cell_span(x_lo, x_hi, g->img_w, g->cell, g->cols, &x0, &x1) ||
        !cell_span(y_lo, y_hi, g->img_h, g->cell, g->rows, &y0, &y1))
        return 0;
    if (cells != NULL) {
        /* cols, rows <= GENTRACK_IMAGE_LIMIT (validated), so they fit */
        cells->x0 = (uint16_t)x0;
        cells->y0 = (uint16_t)y0;
        cells->x1 = (uint16_t)x1;
        cells->y1 = (uint16_t)y1;
    }
    /* eq.11 rasterised: the same run of bits in every row, set a word at a
     * time. The stride and the first word are locals: the stores through a
     * uint32_t pointer could otherwise alias the grid's own fields, which
     * would then be read again on every row */
    wa = x0 >> 5;
    wb = x1 >> 5;
    lo_mask = (uint32_t)(ALL_ONES << (x0 & 31u));
    hi_mask = (uint32_t)(ALL_ONES >> (31u - (x1 & 31u)));
    stride = g->words_per_row;
    row = g->bits + (size_t)y0 * stride + wa;
    if (wa == wb) {
        /* a box within one word of the row: one OR per row */
        const uint32_t mask = lo_mask & hi_mask;
        for (y = y0; y <= y1; y++, row += stride)
            *row |= mask;
    } else {
        const uint32_t last = wb - wa;
        for (y = y0; y <= y1; y++, row += stride) {
            row[0] |= lo_mask;
            for (i = 1u; i < last; i++)
                row[i] = ALL_ONES;
            row[last] |= hi_mask;
        }
    }
    return y1 - y0 + 1u;
}

#if GENTRACK_TESTING
void gentrack_grid_set(gentrack_grid *g, uint32_t x, uint32_t y)
{
    if (!bits_ok(g) || x >= g->cols || y >= g->rows)
        return;
    g->bits[(size_t)y * g->words_per_row + (x >> 5)] |= UINT32_C(1) << (x & 31u);
}
#endif

int gentrack_grid_get(const gentrack_grid *g, uint32_t x, uint32_t y)
{
    if (!bits_ok(g) || x >= g->cols || y >= g->rows)
        return 0;
    return (int)((g->bits[(size_t)y * g->words_per_row + (x >> 5)] >> (x & 31u)) & 1u);
}

/* Root of a provisional label, halving the path on the way. Links always go
 * from a larger root to a smaller one, so parent[i] <= i and every root is
 * the smallest label of its set. */
static uint32_t label_root(uint16_t *parent, uint32_t x)
{
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

/*
 * Why label_cap = ceil(cols/2) * ceil(rows/2) + 1 provisional labels always
 * suffice (label 0 is the background, hence the + 1):
 *
 * A run gets a new label only when no cell of the row above lies in
 * [a - 1, b + 1]. Tile the grid with 2x2 blocks (columns 2i, 2i+1, rows 2j,
 * 2j+1; edge blocks may be partial): there are ceil(cols/2) * ceil(rows/2)
 * blocks. Charge every new-label run to the block holding its first cell
 * (a, y). No block is charged twice:
 *  - two runs of one row start at least 2 columns apart (a clear cell
 *    separates them), so they never share a column pair;
 *  - if runs start at (a, 2j) and (a', 2j+1) with a, a' in one column pair,
 *    then |a - a'| <= 1, so (a, 2j) is a set cell of the row above the
 *    second run inside [a' - 1, a' + 1]; the second run touches it and does
 *    not get a new label.
 * The bound is tight: cells at every even (x, y) are all isolated.
 */
uint32_t gentrack_grid_label(gentrack_grid *g)
{
    uint32_t cols, rows, cap, bc, next = 0, y, i, x, a, e, n = 0;
    uint16_t *parent, *labels;
    row_scan cur, prev;

    if (g == NULL)
        return 0;
    g->n_labels = 0;
    g->n_prov = 0;
    if (!bits_ok(g) || g->labels == NULL || g->parent == NULL)
        return 0;
    cols = g->cols;
    rows = g->rows;
    cap = g->label_cap;
    bc = g->block_cols;
    /* a grid whose label_cap disagrees with its size is not labelled */
    if (cap < gentrack_grid_label_capacity(cols, rows) || cap > LABEL_ENTRIES_MAX || bc != half_up(cols))
        return 0;
    parent = g->parent;
    labels = g->labels;
    parent[0] = 0;
    cur.nw = prev.nw = g->words_per_row;
    cur.cols = prev.cols = cols;

    /* pass one: a provisional label per run, kept in the 2x2 block holding
     * the run's last cell (any cell of a run finds its end with one
     * next_clear); the equivalences go to parent[]. Two set cells of one
     * block are 8-adjacent, so a block never holds two components: when a
     * run overwrites the entry of a run of the row above (same block row),
     * the two were already merged. */
    for (y = 0; y < rows; y++) {
        uint16_t *lrow = labels + (size_t)(y >> 1) * bc;
        cur.w = g->bits + (size_t)y * g->words_per_row;
        prev.w = cur.w - (y ? g->words_per_row : 0u);
        if (y > 0 && same_row(&cur, &prev)) {
            /* the inside of boxes: every run lies under the same run of the
             * row above and touches no other (the cells beside both are
             * clear), so it takes that run's label and merges nothing. In
             * the same block row the entries are already there; a new block
             * row copies the one above whole: its entries at this row's run
             * ends are those runs' labels (the others are never read) */
            if ((y & 1u) == 0)
                memcpy(lrow, lrow - bc, (size_t)bc * sizeof *lrow);
            continue;
        }
        for (x = 0; (a = next_set(&cur, x)) < cols; x = e + 1u) {
            uint32_t lab = 0, lo, hi, s, pe;
            e = next_clear(&cur, a); /* run is [a, e - 1] */
            if (y > 0) {
                /* 8-adjacency: runs of the row above meeting [a - 1, e] */
                const uint16_t *lprev = labels + (size_t)((y - 1u) >> 1) * bc;
                lo = a ? a - 1u : 0u;
                hi = e < cols ? e : cols - 1u;
                for (s = next_set_within(&prev, lo, hi); s <= hi; s = next_set_within(&prev, pe, hi)) {
                    uint32_t r;
                    pe = next_clear(&prev, s);
                    r = label_root(parent, lprev[(pe - 1u) >> 1]);
                    if (lab == 0) {
                        lab = r;
                    } else if (r < lab) {
                        parent[lab] = (uint16_t)r;
                        lab = r;
                    } else if (r > lab) {
                        parent[r] = (uint16_t)lab;
                    }
                    if (pe >= cols)
                        break;
                }
            }
            if (lab == 0) {
                if (next + 1u < cap) {
                    lab = ++next;
                    parent[lab] = (uint16_t)lab;
                } else {
                    /* unreachable by the bound above; keeps parent[] in range */
                    lab = label_root(parent, next);
                }
            }
            lrow[(e - 1u) >> 1] = (uint16_t)lab;
            if (e >= cols)
                break;
        }
    }

    /* flatten: parent[i] < i is already final, so one increasing sweep turns
     * every entry into a compact label. Roots are the smallest label of their
     * set, created at the component's first cell in raster order, so final
     * labels follow raster order of first appearance. There is no second
     * pass over the cells: a reader resolves a run's label through parent[]. */
    for (i = 1; i <= next; i++) {
        if (parent[i] == i)
            parent[i] = (uint16_t)++n;
        else
            parent[i] = parent[parent[i]];
    }
    g->n_prov = next;
    g->n_labels = n;
    return n;
}

/* Final label of the run of row y whose last cell is e - 1 (0 when the
 * stored entry is not one of the last label()'s provisional labels). */
static uint32_t run_label(const gentrack_grid *g, uint32_t y, uint32_t e)
{
    const uint32_t v = g->labels[(size_t)(y >> 1) * g->block_cols + ((e - 1u) >> 1)];
    return v != 0 && v <= g->n_prov ? g->parent[v] : 0u;
}

uint32_t gentrack_grid_label_cell(const gentrack_grid *g, uint32_t x, uint32_t y)
{
    row_scan r;

    if (!gentrack_grid_get(g, x, y) || g->labels == NULL || g->parent == NULL || g->n_prov == 0)
        return 0;
    r.w = g->bits + (size_t)y * g->words_per_row;
    r.nw = g->words_per_row;
    r.cols = g->cols;
    return run_label(g, y, next_clear(&r, x));
}

uint32_t gentrack_grid_label_at(const gentrack_grid *g, float px, float py)
{
    uint32_t x0, x1, y0, y1;

    if (g == NULL || !isfinite(px) || !isfinite(py))
        return 0;
    if (!cell_span(px, px, g->img_w, g->cell, g->cols, &x0, &x1) ||
        !cell_span(py, py, g->img_h, g->cell, g->rows, &y0, &y1))
        return 0;
    return gentrack_grid_label_cell(g, x0, y0);
}

int gentrack_grid_cells_in(const gentrack_grid *g, float x0, float y0, float x1, float y1,
                           gentrack_cell_rect *cells)
{
    uint32_t cx0, cx1, cy0, cy1;

    if (!bits_ok(g) || cells == NULL || !isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1))
        return 0;
    if (!cell_span(x0, x1, g->img_w, g->cell, g->cols, &cx0, &cx1) ||
        !cell_span(y0, y1, g->img_h, g->cell, g->rows, &cy0, &cy1))
        return 0;
    cells->x0 = (uint16_t)cx0;
    cells->y0 = (uint16_t)cy0;
    cells->x1 = (uint16_t)cx1;
    cells->y1 = (uint16_t)cy1;
    return 1;
}

void gentrack_label_set_insert(uint16_t *out, uint32_t *n, uint32_t cap, uint16_t v, int *trunc)
{
    uint32_t lo = 0, hi = *n, k;

    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2u;
        if (out[mid] < v)
            lo = mid + 1u;
        else
            hi = mid;
    }
    if (lo < *n && out[lo] == v)
        return;
    if (*n == cap) {
        *trunc = 1;
        if (lo == cap)
            return;
        k = cap - 1u; /* drop the largest */
    } else {
        k = (*n)++;
    }
    for (; k > lo; k--)
        out[k] = out[k - 1u];
    out[lo] = v;
}

#if GENTRACK_TESTING
uint32_t gentrack_grid_labels_in_rect(const gentrack_grid *g, float x0, float y0, float x1,
                                      float y1, uint16_t *out, uint32_t cap, int *truncated)
{
    uint32_t cx0, cx1, cy0, cy1, y, s, n = 0;
    int trunc = 0;
    row_scan r;

    if (truncated != NULL)
        *truncated = 0;
    if (out == NULL)
        cap = 0;
    if (!bits_ok(g) || g->labels == NULL || g->parent == NULL || g->n_prov == 0 || !isfinite(x0) ||
        !isfinite(y0) || !isfinite(x1) || !isfinite(y1))
        return 0;
    if (!cell_span(x0, x1, g->img_w, g->cell, g->cols, &cx0, &cx1) ||
        !cell_span(y0, y1, g->img_h, g->cell, g->rows, &cy0, &cy1))
        return 0;
    r.nw = g->words_per_row;
    r.cols = g->cols;
    for (y = cy0; y <= cy1; y++) {
        r.w = g->bits + (size_t)y * g->words_per_row;
        /* one label per run met by the range */
        for (s = next_set(&r, cx0); s <= cx1; s = next_set(&r, s)) {
            uint32_t v;
            s = next_clear(&r, s);
            v = run_label(g, y, s);
            if (v != 0)
                gentrack_label_set_insert(out, &n, cap, (uint16_t)v, &trunc);
            if (s >= g->cols)
                break;
        }
    }
    if (truncated != NULL)
        *truncated = trunc;
    return n;
}
#endif
