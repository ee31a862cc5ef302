/* Tracker lifecycle: size, placement, reset and the invariant checker. The
 * per-frame pipeline is orchestrated here too, stage by stage, but each stage
 * lives in its own module. */
#include "tracker.h"

#include <string.h>

#include "assign.h"

/*
 * The one routine that knows what the arena holds. In SIZE mode trk is NULL
 * and only the byte count is produced; in PLACE mode it fills the pointers;
 * in CHECK mode it recomputes them into a scratch copy and verifies guards.
 * The tracker header is always first, at the start of the arena.
 */
static void tracker_layout(gentrack_layout *l, const gentrack_config *cfg, gentrack_tracker *trk)
{
    gentrack_tracker *self = GENTRACK_TAKE(l, gentrack_tracker, 1);
    gentrack_grid scratch_grid;
    gentrack_grid *grid = trk ? &trk->grid : &scratch_grid;
    uint32_t side = cfg->solver_capacity;
    size_t ws_size = gentrack_assign_workspace_size(side, side);
    void *ws;

    (void)self;
    gentrack_grid_layout(l, grid, cfg->image_width, cfg->image_height, cfg->grid_cell);
    if (ws_size == 0)
        l->overflow = 1;
    ws = gentrack_layout_take(l, ws_size, 1);
    if (trk) {
        trk->assign_ws = ws;
        trk->assign_ws_size = ws_size;
    }
}

size_t gentrack_mem_size(const gentrack_config *cfg)
{
    gentrack_layout l;

    if (gentrack_config_validate(cfg) != GENTRACK_OK)
        return 0;
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    tracker_layout(&l, cfg, NULL);
    return gentrack_layout_end(&l);
}

static void tracker_clear_state(gentrack_tracker *trk)
{
    gentrack_rng_seed(&trk->rng, trk->cfg.seed, 0);
    gentrack_grid_clear(&trk->grid);
}

gentrack_status gentrack_init(gentrack_tracker **out, const gentrack_config *cfg, void *mem, size_t size)
{
    gentrack_status st;
    gentrack_layout l;
    gentrack_tracker tmp, *trk;
    size_t need;

    if (out)
        *out = NULL;
    if (!out || !cfg || !mem)
        return GENTRACK_ERR_NULL;
    st = gentrack_config_validate(cfg);
    if (st != GENTRACK_OK)
        return st;
    need = gentrack_mem_size(cfg);
    if (need == 0)
        return GENTRACK_ERR_OVERFLOW;
    if (((uintptr_t)mem & (GENTRACK_ARENA_ALIGN - 1u)) != 0)
        return GENTRACK_ERR_MEM_MISALIGNED;
    if (size < need)
        return GENTRACK_ERR_MEM_TOO_SMALL;

    /* Lay out into a local header first, then copy it to the start of the
     * arena, so a failure never leaves a half-written tracker behind. */
    memset(&tmp, 0, sizeof(tmp));
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_PLACE, mem, need);
    tracker_layout(&l, cfg, &tmp);
    if (gentrack_layout_end(&l) != need)
        return GENTRACK_ERR_OVERFLOW; /* unreachable: same routine as mem_size */
    tmp.magic = GENTRACK_MAGIC;
    tmp.sub_objects = l.objects;
    tmp.arena_size = need;
    tmp.arena = mem;
    tmp.cfg = *cfg;
    trk = (gentrack_tracker *)mem;
    memcpy(trk, &tmp, sizeof(tmp));
    tracker_clear_state(trk);
    *out = trk;
    return GENTRACK_OK;
}

gentrack_status gentrack_reset(gentrack_tracker *trk)
{
    gentrack_status st = gentrack_check(trk);

    if (st != GENTRACK_OK)
        return st;
    tracker_clear_state(trk);
    return GENTRACK_OK;
}

const gentrack_config *gentrack_get_config(const gentrack_tracker *trk)
{
    return trk ? &trk->cfg : NULL;
}

gentrack_status gentrack_check(const gentrack_tracker *trk)
{
    gentrack_layout l;
    gentrack_tracker expect;

    if (!trk)
        return GENTRACK_ERR_NULL;
    if (trk->magic != GENTRACK_MAGIC || trk->arena != (const void *)trk)
        return GENTRACK_ERR_CORRUPT;
    /* the size must follow from the stored config before any offset derived
     * from it is trusted, so the walk below never reads past the arena */
    if (gentrack_mem_size(&trk->cfg) != trk->arena_size)
        return GENTRACK_ERR_CORRUPT;
    memset(&expect, 0, sizeof(expect));
    /* CHECK mode only reads the arena: the cast drops const for the walk's
     * pointer arithmetic, nothing is written. */
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_CHECK, (void *)(uintptr_t)trk, trk->arena_size);
    tracker_layout(&l, &trk->cfg, &expect);
    if (l.overflow || l.corrupt || l.used != trk->arena_size || l.objects != trk->sub_objects)
        return GENTRACK_ERR_CORRUPT;
    if (expect.grid.bits != trk->grid.bits || expect.grid.labels != trk->grid.labels ||
        expect.grid.parent != trk->grid.parent || expect.assign_ws != trk->assign_ws ||
        expect.assign_ws_size != trk->assign_ws_size)
        return GENTRACK_ERR_CORRUPT;
    /* the grid's dimensions follow from the config */
    if (trk->grid.cell != trk->cfg.grid_cell ||
        trk->grid.cols != (trk->cfg.image_width + trk->cfg.grid_cell - 1u) / trk->cfg.grid_cell ||
        trk->grid.rows != (trk->cfg.image_height + trk->cfg.grid_cell - 1u) / trk->cfg.grid_cell ||
        trk->grid.words_per_row != (trk->grid.cols + 31u) / 32u)
        return GENTRACK_ERR_CORRUPT;
    return GENTRACK_OK;
}

gentrack_status gentrack_get_diagnostics(const gentrack_tracker *trk, gentrack_diagnostics *out)
{
    gentrack_status st;

    if (!out)
        return GENTRACK_ERR_NULL;
    st = gentrack_check(trk);
    if (st != GENTRACK_OK)
        return st;
    memset(out, 0, sizeof(*out));
    out->arena_bytes = trk->arena_size;
    out->guard_bytes = GENTRACK_GUARD_BYTES;
    out->sub_objects = trk->sub_objects;
    return GENTRACK_OK;
}
