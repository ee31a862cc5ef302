/* Tracker lifecycle: size, placement, reset and the invariant checker. The
 * per-frame pipeline is orchestrated here too, stage by stage, but each stage
 * lives in its own module. */
#include "tracker.h"

#include <float.h>
#include <string.h>

#include "assign.h"
#include "camera.h"
#include "cost.h"
#include "detections.h"
#include "egomotion.h"
#include "switches.h"
#include "pso.h"
#include "sample.h"
#include "scores.h"
#include "update.h"

/* GENTRACK_MEM_SIZE_BOUND (gentrack.h) spells the layout below out with
 * literal sizes; these fail to compile when the two drift apart. */
typedef char bound_header[sizeof(gentrack_tracker) <= GENTRACK_HEADER_BOUND ? 1 : -1];
typedef char bound_box[sizeof(gentrack_box) == 16 && sizeof(gentrack_pair) == 8 && sizeof(gentrack_cell_rect) == 8
                            ? 1
                            : -1];
typedef char bound_neighbours[GENTRACK_MAX_NEIGHBOURS == 8u ? 1 : -1];
typedef char bound_chunk[GENTRACK_PARTICLE_CHUNK == 16u ? 1 : -1];
typedef char bound_ego_bins[GENTRACK_EGO_BINS * GENTRACK_EGO_BINS <= 8u * GENTRACK_PARTICLE_CHUNK ? 1 : -1];
typedef char bound_det_clusters[GENTRACK_MAX_DET_CLUSTERS == 8u ? 1 : -1];
typedef char bound_groups[GENTRACK_CLUSTER_GROUPS(1u) == 256u && GENTRACK_CLUSTER_GROUPS(200u) == 400u ? 1 : -1];

/* Events one frame can produce: each live track is at most lost or
 * recovered, confirmed and removed, and each birth adds born (+ confirmed). */
static uint32_t event_capacity(const gentrack_config *cfg)
{
    /* a track that was live emits at most two (recovered and confirmed, or
     * lost and removed), a birth two (born, confirmed), and births fill at
     * most the slots the removals and the survivors leave: 4 T */
    return 4u * cfg->max_targets;
}

/*
 * The one routine that knows what the arena holds, run in three modes over
 * the same code (arena.h). No header is built on the stack in any of them:
 * SIZE mode only counts bytes; PLACE mode writes each pointer and constant
 * straight into the header at the start of the arena (init has zeroed it);
 * CHECK mode compares each one with the live header, member by member, and
 * marks the walk corrupt on the first difference (so padding is never
 * compared). Sub-objects that only appearance needs take no space when
 * descriptor_len is 0; those only the cluster modes need take none in
 * global mode.
 */
typedef struct layout_ctx {
    gentrack_layout *l;
    gentrack_tracker *dst;       /* PLACE: the header being filled */
    const gentrack_tracker *chk; /* CHECK: the header to compare with */
} layout_ctx;

/* Writes (PLACE) or compares (CHECK) the n bytes of one header member at
 * offset off: the bytes of a value of the member's own type, so both are
 * plain copies of an object representation, and padding is never read. */
static void layout_member(layout_ctx *c, size_t off, const void *value, size_t n)
{
    if (c->dst)
        memcpy((unsigned char *)c->dst + off, value, n);
    else if (c->chk && memcmp((const unsigned char *)c->chk + off, value, n) != 0)
        c->l->corrupt = 1;
}

static void layout_u32(layout_ctx *c, size_t off, uint32_t v)
{
    layout_member(c, off, &v, sizeof(v));
}

static void layout_size(layout_ctx *c, size_t off, size_t v)
{
    layout_member(c, off, &v, sizeof(v));
}

/* How many elements a sub-object holds, by name (count_of). The limits
 * keep every product far from overflow. */
enum layout_count {
    N_T, N_4T, N_3T, N_T1, N_TH, N_TA, N_TNEI, N_TK, N_GROUPS,      /* per track */
    N_D, N_DA, N_DCL, N_TD, N_MAXTD,                                 /* per detection */
    N_S, N_TS, N_SW, N_TSA, N_MAXTSD, N_CHUNK, N_SWARM_FLAG,         /* particles */
    N_K, N_KA, N_KAKA, N_WS, N_GROUP_EVENTS, N_EVENTS,               /* association, events */
    N_SCORE,                                                         /* the score scale's state */
    N_COUNTS
};

/* When a sub-object exists (else it takes no space and its member is NULL). */
enum layout_cond { C_ALWAYS, C_DESC, C_GLOBAL, C_CLUSTER };

/* What a member holds: a pointer to elements of one type (so each pointer
 * is stored as a pointer of its member's own type), or a constant. */
enum layout_elem {
    E_F32, E_U32, E_I32, E_U16, E_U8, E_U64, E_BOX, E_RECT, E_PAIR, E_CELL_RECT, E_CLUSTER, E_GROUP_EVENT,
    E_TRACK, E_EVENT,
    E_BYTES,    /* the solver workspace: bytes, held as void * */
    E_CONST_U32, E_CONST_SIZE
};

/* One member of the header: where it is, what it holds, how many, when. */
typedef struct layout_item {
    uint16_t at;  /* offsetof(gentrack_tracker, member) */
    uint8_t elem; /* enum layout_elem */
    uint8_t count_cond; /* enum layout_count | enum layout_cond << 6 */
} layout_item;

typedef char header_offsets_fit[sizeof(gentrack_tracker) <= 0xffffu && N_COUNTS <= 64 ? 1 : -1];

#define AT(member) offsetof(gentrack_tracker, member)
#define ITEM(member, elem, count, cond) {(uint16_t)AT(member), (uint8_t)(elem), (uint8_t)((count) | (cond) << 6)}
#define ALL(member, elem, count) ITEM(member, elem, count, C_ALWAYS)
#define CL(member, elem, count) ITEM(member, elem, count, C_CLUSTER)
#define PARTICLE_STATE(k)                                                                                    \
    ALL(particles.x[k], E_F32, N_TS), ALL(particles.vx[k], E_F32, N_SW), ALL(particles.bx[k], E_F32, N_SW),  \
        ALL(particles.prev_x[k], E_F32, N_SW)

/* The arena in order, after the header and before the grid. Global mode
 * solves one masked problem, so its solver takes every track and every
 * detection; the cluster modes take solver_capacity plus the sparse pair
 * pool and the cluster tables. The swarm state covers every track only when
 * the batched describe callback needs it (see state.h). Groups: each kept
 * per cluster (<= T) or per previous group (<= T); group events: formed +
 * split <= groups <= T / 2, merged + dissolved <= previous groups <= T / 2,
 * joined and left <= one each per track: 3 T. */
static const layout_item items_before_grid[] = {
    /* tracks */
    ALL(tracks.cap, E_CONST_U32, N_T), ALL(tracks.id, E_U32, N_T), ALL(tracks.box, E_BOX, N_T),
    ALL(tracks.prev, E_BOX, N_T), ALL(tracks.pred, E_BOX, N_T), ALL(tracks.vel, E_F32, N_4T),
    ALL(tracks.pen, E_F32, N_T), ALL(tracks.age, E_F32, N_T), ALL(tracks.conf, E_F32, N_T),
    ALL(tracks.hits, E_U32, N_T), ALL(tracks.unmatched, E_U32, N_T), ALL(tracks.lost, E_F32, N_T),
    ALL(tracks.det, E_I32, N_T), ALL(tracks.cls, E_I32, N_T), ALL(tracks.kind, E_U8, N_T),
    ALL(tracks.confirmed, E_U8, N_T), ALL(tracks.cluster, E_U32, N_T), ALL(tracks.group, E_U32, N_T),
    ALL(tracks.hist, E_BOX, N_TH), ALL(tracks.hist_len, E_U32, N_T), ALL(tracks.hist_head, E_U32, N_T),
    ALL(tracks.gbest, E_BOX, N_T), ALL(tracks.gbest_fit, E_F32, N_T), ITEM(tracks.ref_desc, E_F32, N_TA, C_DESC),
    ALL(tracks.has_ref, E_U8, N_T), ALL(tracks.nei, E_U16, N_TNEI), ALL(tracks.n_nei, E_U8, N_T),
    ALL(tracks.by_u, E_U32, N_T), ALL(tracks.key_u, E_F32, N_T),
    /* particles */
    ALL(particles.per_target, E_CONST_U32, N_S), ALL(particles.swarm_per_track, E_CONST_U32, N_SWARM_FLAG),
    PARTICLE_STATE(0), PARTICLE_STATE(1), PARTICLE_STATE(2), PARTICLE_STATE(3),
    ALL(particles.bfit, E_F32, N_SW), ALL(particles.chunk, E_F32, N_CHUNK),
    ITEM(particles.desc, E_F32, N_TSA, C_DESC), ITEM(particles.prev_desc, E_F32, N_TSA, C_DESC),
    ITEM(boxes, E_RECT, N_MAXTSD, C_DESC),
    /* detections */
    ALL(dets.cap, E_CONST_U32, N_D), ALL(dets.box, E_BOX, N_D), ALL(dets.conf, E_F32, N_D),
    ALL(dets.cls, E_I32, N_D), ALL(dets.src, E_U32, N_D), ALL(dets.track, E_I32, N_D),
    ITEM(dets.desc, E_F32, N_DA, C_DESC), ALL(dets.has_desc, E_U8, N_D), ALL(det_heap, E_U32, N_D),
    ALL(score_state, E_F32, N_SCORE),
    /* association */
    ALL(assoc.K, E_CONST_U32, N_KA), ITEM(assoc.uf, E_U32, N_TD, C_GLOBAL), ITEM(assoc.next, E_U32, N_TD, C_GLOBAL),
    ITEM(assoc.head, E_U32, N_TD, C_GLOBAL), ALL(assoc.rows, E_U32, N_KA), ALL(assoc.cols, E_U32, N_KA),
    ALL(assoc.row_to_col, E_I32, N_KA), ALL(assoc.cost, E_F32, N_KAKA), ALL(assoc.det_r, E_F32, N_D),
    ALL(assoc.row_det, E_U32, N_KA), ALL(assoc.row_pos, E_U32, N_KA), ALL(assoc.row_cost, E_F32, N_KA),
    ALL(assoc.ws, E_BYTES, N_WS), ALL(assoc.ws_size, E_CONST_SIZE, N_WS), CL(assoc.pairs, E_PAIR, N_TK),
    CL(assoc.pair_off, E_U32, N_T1), CL(assoc.rowmin, E_F32, N_K), CL(assoc.rowarg, E_I32, N_K),
    CL(assoc.rep, E_F32, N_DCL), CL(assoc.plain, E_F32, N_DCL), CL(assoc.keep, E_U32, N_D),
    /* clusters */
    ALL(clusters.cap, E_CONST_U32, N_T), ALL(clusters.K, E_CONST_U32, N_K), CL(clusters.trk_off, E_U32, N_T1),
    CL(clusters.trk_idx, E_U32, N_T), CL(clusters.det_off, E_U32, N_T1), CL(clusters.det_n, E_U32, N_T),
    CL(clusters.det_idx, E_U32, N_DCL), CL(clusters.det_cl, E_U32, N_DCL), CL(clusters.det_ncl, E_U8, N_D),
    CL(clusters.rect, E_F32, N_4T), CL(clusters.split, E_U8, N_T), CL(clusters.first_part, E_U32, N_GROUPS),
    CL(clusters.n_parts, E_U32, N_GROUPS), CL(clusters.key, E_U32, N_T), CL(clusters.cells, E_CELL_RECT, N_T),
    CL(clusters.trk_label, E_U32, N_T), CL(clusters.by_x, E_U32, N_T), CL(clusters.coord, E_F32, N_MAXTD),
    CL(clusters.out, E_CLUSTER, N_T),
    /* groups */
    CL(groups.prev, E_U32, N_T), CL(groups.kept, E_U8, N_T), CL(groups.fate, E_U32, N_T),
    CL(groups.keys, E_U64, N_T), CL(groups.best, E_U32, N_T), CL(groups.best_n, E_U32, N_T),
    CL(groups.gid, E_U32, N_T), ALL(group_event_cap, E_CONST_U32, N_GROUP_EVENTS),
    CL(out_group_events, E_GROUP_EVENT, N_3T),
};

/* ... and after it: events one frame can produce (event_capacity). */
static const layout_item items_after_grid[] = {
    ALL(remove, E_U8, N_T), ALL(out_tracks, E_TRACK, N_T), ALL(event_cap, E_CONST_U32, N_EVENTS),
    ALL(out_events, E_EVENT, N_EVENTS),
};

/* The config's sizes every count is made of, computed once per walk. */
typedef struct layout_dims {
    size_t T, D, S, A, H, K, KA, ws, events;
    int global;
} layout_dims;

static void dims_of(const gentrack_config *cfg, layout_dims *d)
{
    d->T = cfg->max_targets;
    d->D = cfg->max_detections;
    d->S = cfg->particles;
    d->A = cfg->descriptor_len;
    d->H = cfg->history_len;
    d->K = gentrack_solver_side(cfg);
    d->global = cfg->assoc_mode == GENTRACK_ASSOC_GLOBAL;
    d->KA = d->global ? (d->T > d->D ? d->T : d->D) : d->K;
    d->ws = gentrack_assign_workspace_size((uint32_t)d->KA, (uint32_t)d->KA);
    d->events = event_capacity(cfg);
}

/* The number of elements one count names. */
static size_t count_of(const layout_dims *d, uint32_t count)
{
    const size_t T = d->T, D = d->D, TS = d->T * d->S;
    switch (count) {
    case N_T: return T;
    case N_4T: return 4u * T;
    case N_EVENTS: return d->events;
    case N_3T: return 3u * T;
    case N_T1: return T + 1u;
    case N_TH: return T * d->H;
    case N_TA: return T * d->A;
    case N_TNEI: return T * GENTRACK_MAX_NEIGHBOURS;
    case N_TK: return T * d->K;
    case N_GROUPS: return GENTRACK_CLUSTER_GROUPS(T);
    case N_D: return D;
    case N_DA: return D * d->A;
    case N_DCL: return D * GENTRACK_MAX_DET_CLUSTERS;
    case N_TD: return T + D;
    case N_MAXTD: return T > D ? T : D;
    case N_S: return d->S;
    case N_TS: return TS;
    case N_SW: return d->A ? TS : d->S;
    case N_TSA: return TS * d->A;
    case N_MAXTSD: return TS > D ? TS : D;
    case N_CHUNK: return 8u * GENTRACK_PARTICLE_CHUNK;
    case N_SWARM_FLAG: return d->A ? 1u : 0u;
    case N_K: return d->K;
    case N_KA: return d->KA;
    case N_KAKA: return d->KA * d->KA;
    case N_WS: return d->ws;
    case N_SCORE: return GENTRACK_SCORE_STATE;
    default: return d->global ? 0u : 3u * T; /* N_GROUP_EVENTS */
    }
}

static const uint8_t elem_size[] = {
    sizeof(float), sizeof(uint32_t), sizeof(int32_t), sizeof(uint16_t), sizeof(uint8_t), sizeof(uint64_t),
    sizeof(gentrack_box), sizeof(gentrack_rect), sizeof(gentrack_pair), sizeof(gentrack_cell_rect),
    sizeof(gentrack_cluster), sizeof(gentrack_group_event), sizeof(gentrack_track), sizeof(gentrack_event), 1u,
};
typedef char elem_sizes_fit[sizeof elem_size / sizeof elem_size[0] == E_BYTES + 1 && sizeof(gentrack_track) <= 255u &&
                                    sizeof(gentrack_event) <= 255u && sizeof(gentrack_group_event) <= 255u &&
                                    sizeof(gentrack_cluster) <= 255u
                                ? 1
                                : -1];

/* Stores a taken pointer as a pointer of its member's own type (the union
 * holds one of each), so the bytes written are that type's representation. */
#define STORE_AS(e, field)                                                                                   \
    case e:                                                                                                  \
        q.field = p;                                                                                         \
        layout_member(c, off, &q.field, sizeof(q.field));                                                    \
        return;
static void store_pointer(layout_ctx *c, size_t off, uint32_t elem, void *p)
{
    union {
        float *f32;
        uint32_t *u32;
        int32_t *i32;
        uint16_t *u16;
        uint8_t *u8;
        uint64_t *u64;
        gentrack_box *box;
        gentrack_rect *rect;
        gentrack_pair *pair;
        gentrack_cell_rect *cell_rect;
        gentrack_cluster *cluster;
        gentrack_group_event *group_event;
        gentrack_track *track;
        gentrack_event *event;
        void *bytes;
    } q;
    switch (elem) {
        STORE_AS(E_F32, f32)
        STORE_AS(E_U32, u32)
        STORE_AS(E_I32, i32)
        STORE_AS(E_U16, u16)
        STORE_AS(E_U8, u8)
        STORE_AS(E_U64, u64)
        STORE_AS(E_BOX, box)
        STORE_AS(E_RECT, rect)
        STORE_AS(E_PAIR, pair)
        STORE_AS(E_CELL_RECT, cell_rect)
        STORE_AS(E_CLUSTER, cluster)
        STORE_AS(E_GROUP_EVENT, group_event)
        STORE_AS(E_TRACK, track)
        STORE_AS(E_EVENT, event)
    default:
        STORE_AS(E_BYTES, bytes) /* the solver workspace: void * */
    }
}

static void layout_items(layout_ctx *c, const layout_dims *d, const layout_item *it, size_t n_items)
{
    const int holds[4] = {1, d->A > 0, d->global, !d->global}; /* by enum layout_cond */
    size_t i;
    for (i = 0; i < n_items; i++) {
        const size_t off = it[i].at, count = count_of(d, it[i].count_cond & 63u);
        const uint32_t elem = it[i].elem;
        if (elem == E_CONST_U32) {
            layout_u32(c, off, (uint32_t)count);
        } else if (elem == E_CONST_SIZE) {
            layout_size(c, off, count);
        } else {
            void *p = holds[it[i].count_cond >> 6] ? gentrack_layout_take(c->l, count, elem_size[elem]) : NULL;
            if (c->dst || c->chk) /* SIZE mode only counts */
                store_pointer(c, off, elem, p);
        }
    }
}

/* The grid places into a small scratch in CHECK mode (it writes only its
 * pointers there), compared member by member with the live grid. */
static void layout_grid(layout_ctx *c, const gentrack_config *cfg)
{
    gentrack_grid g;
    const gentrack_grid *live;
    memset(&g, 0, sizeof(g));
    gentrack_grid_layout(c->l, c->dst ? &c->dst->grid : &g, cfg->image_width, cfg->image_height, cfg->grid_cell);
    if (!c->chk)
        return;
    live = &c->chk->grid;
    if (g.bits != live->bits || g.labels != live->labels || g.parent != live->parent ||
        live->cell != cfg->grid_cell || live->cols != (cfg->image_width + cfg->grid_cell - 1u) / cfg->grid_cell ||
        live->rows != (cfg->image_height + cfg->grid_cell - 1u) / cfg->grid_cell ||
        live->words_per_row != (live->cols + 31u) / 32u || live->block_cols != (live->cols + 1u) / 2u ||
        live->label_cap != gentrack_grid_label_capacity(live->cols, live->rows))
        c->l->corrupt = 1;
}

static void tracker_layout(gentrack_layout *l, const gentrack_config *cfg, gentrack_tracker *dst,
                           const gentrack_tracker *chk)
{
    layout_ctx c;
    layout_dims d;
    c.l = l;
    c.dst = dst;
    c.chk = chk;
    dims_of(cfg, &d);
    if (d.ws == 0)
        l->overflow = 1;
    /* the header comes first, at the start of the arena */
    (void)GENTRACK_TAKE(l, gentrack_tracker, 1);
    layout_items(&c, &d, items_before_grid, sizeof items_before_grid / sizeof items_before_grid[0]);
    layout_grid(&c, cfg);
    layout_items(&c, &d, items_after_grid, sizeof items_after_grid / sizeof items_after_grid[0]);
}

size_t gentrack_mem_size(const gentrack_config *cfg)
{
    gentrack_layout l;

    if (gentrack_config_validate(cfg) != GENTRACK_OK)
        return 0;
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, NULL, 0);
    tracker_layout(&l, cfg, NULL, NULL);
    return gentrack_layout_end(&l);
}

static void tracker_clear_state(gentrack_tracker *trk)
{
    gentrack_lanes_seed(&trk->rng, trk->cfg.seed, 0);
    gentrack_grid_clear(&trk->grid);
    trk->tracks.n = 0;
    trk->dets.n = 0;
    trk->next_id = trk->cfg.id_base;
    trk->groups.next_id = 1;
    trk->groups.n_prev = 0;
    trk->frames = 0;
    trk->last_frame = 0;
    trk->last_clock_ms = 0;
    trk->has_clock = 0;
    trk->steps = 1.0f;
    memset(trk->score_state, 0, GENTRACK_SCORE_STATE * sizeof(float));
}

gentrack_status gentrack_init(gentrack_tracker **out, const gentrack_config *cfg, void *mem, size_t size)
{
    gentrack_status st;
    gentrack_layout l;
    gentrack_tracker *trk;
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

    /* The arena starts all zero: its bytes then depend on nothing but the
     * inputs, so saved images and copies of equal trackers are equal. The
     * layout writes the header in place; the magic comes last, so a tracker
     * is never valid half-written. */
    memset(mem, 0, need);
    trk = (gentrack_tracker *)mem;
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_PLACE, mem, need);
    tracker_layout(&l, cfg, trk, NULL);
    if (gentrack_layout_end(&l) != need)
        return GENTRACK_ERR_OVERFLOW; /* unreachable: same routine as mem_size; magic still 0 */
    trk->sub_objects = l.objects;
    trk->arena_size = need;
    trk->arena = mem;
    trk->cfg = *cfg;
    trk->magic = GENTRACK_MAGIC;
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

/* What the tracks must mean, beyond where they are: ids ascending and below
 * the next id, kinds and flags in range, history rings within the history
 * length, detection indices and neighbour counts within their capacities.
 * Linear in the live tracks. */
static int tracks_ok(const gentrack_tracker *trk)
{
    const gentrack_tracks *tr = &trk->tracks;
    const uint32_t H = trk->cfg.history_len;
    uint32_t t;
    for (t = 0; t < tr->n; t++) {
        if ((t > 0 && tr->id[t] <= tr->id[t - 1]) || (trk->next_id != 0 && tr->id[t] >= trk->next_id) ||
            tr->kind[t] > GENTRACK_TRACK_WEAK || tr->confirmed[t] > 1 || tr->hist_len[t] > H ||
            tr->hist_head[t] >= H || tr->det[t] < -1 || (tr->det[t] >= 0 && (uint32_t)tr->det[t] >= trk->dets.cap) ||
            tr->n_nei[t] > GENTRACK_MAX_NEIGHBOURS)
            return 0;
    }
    return 1;
}

gentrack_status gentrack_check(const gentrack_tracker *trk)
{
    gentrack_layout l;

    if (!trk)
        return GENTRACK_ERR_NULL;
    if (trk->magic != GENTRACK_MAGIC || trk->arena != (const void *)trk)
        return GENTRACK_ERR_CORRUPT;
    /* the size must follow from the stored config before any offset derived
     * from it is trusted: the walk below reads guard bytes at offsets the
     * config gives, within arena_size, and both are header fields that a
     * stray write may have changed; only when they agree is arena_size the
     * arena the tracker was given */
    if (gentrack_mem_size(&trk->cfg) != trk->arena_size)
        return GENTRACK_ERR_CORRUPT;
    /* every pointer and constant must be what the layout puts there, member
     * by member; CHECK mode only reads the arena (the cast drops const for
     * the walk's pointer arithmetic, nothing is written) */
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_CHECK, (void *)(uintptr_t)trk, trk->arena_size);
    tracker_layout(&l, &trk->cfg, NULL, trk);
    if (l.overflow || l.corrupt || l.used != trk->arena_size || l.objects != trk->sub_objects)
        return GENTRACK_ERR_CORRUPT;
    /* next_id 0 means every id was given (births stop); otherwise it lies
     * on the id_base + k * id_stride lattice */
    if (trk->tracks.n > trk->tracks.cap || trk->dets.n > trk->dets.cap || !tracks_ok(trk) ||
        (trk->next_id != 0 && (trk->next_id < trk->cfg.id_base ||
                               (trk->next_id - trk->cfg.id_base) % trk->cfg.id_stride != 0)))
        return GENTRACK_ERR_CORRUPT;
    /* the other counts within their capacities */
    if (trk->clusters.n > trk->clusters.cap || trk->groups.n_prev > trk->tracks.cap ||
        trk->grid.n_labels > trk->grid.label_cap || !gentrack_scores_state_ok(trk->score_state))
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

gentrack_status gentrack_set_clock(gentrack_tracker *trk, gentrack_clock_fn fn, void *user)
{
    if (!trk)
        return GENTRACK_ERR_NULL;
    if (trk->magic != GENTRACK_MAGIC)
        return GENTRACK_ERR_CORRUPT;
    trk->clock = fn;
    trk->clock_user = fn ? user : NULL;
    return GENTRACK_OK;
}

gentrack_status gentrack_set_appearance(gentrack_tracker *trk, gentrack_describe_fn fn, void *user)
{
    if (!trk)
        return GENTRACK_ERR_NULL;
    if (trk->magic != GENTRACK_MAGIC)
        return GENTRACK_ERR_CORRUPT;
    if (fn && !GENTRACK_HAS_APPEARANCE)
        return GENTRACK_ERR_UNSUPPORTED;
    if (fn && trk->cfg.descriptor_len == 0)
        return GENTRACK_ERR_BAD_ARGUMENT;
    trk->describe = fn;
    trk->describe_user = fn ? user : NULL;
    return GENTRACK_OK;
}

/* Calls the appearance callback for n boxes; clamps what it wrote to
 * non-negative finite values. Returns 1 on success. */
static int describe_boxes(gentrack_tracker *trk, uint32_t n, float *out, gentrack_counters *ctr)
{
    const size_t len = (size_t)n * trk->cfg.descriptor_len;
    size_t i;
    ctr->appearance_calls++;
    if (trk->describe(trk->describe_user, trk->boxes, n, out) != 0) {
        ctr->appearance_failures++;
        return 0;
    }
    for (i = 0; i < len; i++)
        if (!(out[i] >= 0.0f) || !(out[i] <= 3.0e38f))
            out[i] = 0.0f;
    return 1;
}

static void particle_boxes(gentrack_tracker *trk)
{
    const gentrack_particles *p = &trk->particles;
    const uint32_t n = trk->tracks.n * p->per_target;
    uint32_t i;
    for (i = 0; i < n; i++) {
        gentrack_box b;
        b.u = p->x[0][i];
        b.v = p->x[1][i];
        b.w = p->x[2][i];
        b.h = p->x[3][i];
        gentrack_box_to_tlwh(&b, &trk->boxes[i].x, &trk->boxes[i].y, &trk->boxes[i].w, &trk->boxes[i].h);
    }
}

/* Particle descriptors for the current positions; 0 when the callback
 * failed (the frame continues on motion alone). */
static int describe_particles(gentrack_tracker *trk, gentrack_counters *ctr)
{
    particle_boxes(trk);
    return describe_boxes(trk, trk->tracks.n * trk->particles.per_target, trk->particles.desc, ctr);
}

static void save_particle_descriptors(gentrack_tracker *trk)
{
    const size_t n = (size_t)trk->tracks.n * trk->particles.per_target * trk->cfg.descriptor_len;
    memcpy(trk->particles.prev_desc, trk->particles.desc, n * sizeof(float));
}

/* The camera motion of this step, applied to every track: the caller's, or,
 * when it gives none and camera_estimate is on, the estimate from the
 * tracks and this frame's detections (egomotion.h). Its scratch is what no
 * stage uses yet: the particles' chunk holds its vote, the intake's heap
 * and the mask radii (computed again by the association) its detection
 * order. */
static void move_with_camera(gentrack_tracker *trk, const gentrack_camera_motion *given, gentrack_counters *ctr,
                             gentrack_camera_report *rep)
{
    if (!GENTRACK_HAS_CAMERA)
        return;
    if (given->kind != GENTRACK_CAMERA_NONE) {
        rep->motion = *given;
        rep->source = GENTRACK_CAMERA_FROM_CALLER;
    } else if (GENTRACK_HAS_CAMERA_ESTIMATE && trk->cfg.camera_estimate != GENTRACK_CAMERA_ESTIMATE_OFF) {
        gentrack_egomotion_estimate(&trk->cfg, &trk->tracks, &trk->dets, trk->steps, trk->particles.chunk,
                                    trk->det_heap, trk->assoc.det_r, rep);
    } else {
        return;
    }
    ctr->camera_skipped = gentrack_camera_apply(&rep->motion, &trk->tracks, trk->cfg.history_len);
}

/* Constant-velocity prediction of every live track for this frame. */
static void predict(gentrack_tracker *trk)
{
    gentrack_tracks *tr = &trk->tracks;
    uint32_t t;
    for (t = 0; t < tr->n; t++) {
        const float *v = &tr->vel[4 * t];
        gentrack_box b = tr->box[t];
        const float s = trk->steps;
        b.u += v[0] * s;
        b.v += v[1] * s;
        b.w = b.w + v[2] * s < GENTRACK_MIN_SIDE ? GENTRACK_MIN_SIDE : b.w + v[2] * s;
        b.h = b.h + v[3] * s < GENTRACK_MIN_SIDE ? GENTRACK_MIN_SIDE : b.h + v[3] * s;
        tr->pred[t] = b;
    }
}

/* Sampling (eq.1) for every live track; a coasting track's position grows
 * uncertain, so its particles spread. */
static void sample_all(gentrack_tracker *trk)
{
    const gentrack_config *cfg = &trk->cfg;
    gentrack_tracks *tr = &trk->tracks;
    uint32_t t;
    for (t = 0; t < tr->n; t++) {
        const float spread = 1.0f + cfg->coast_spread * tr->lost[t] / cfg->frame_rate;
        gentrack_sample_particles_steps(cfg, &trk->rng, &tr->box[t], &tr->vel[4 * t], &trk->particles, t, spread,
                                        trk->steps);
    }
}

/* PSO (eq.2-4) on motion alone, one track's swarm after the other. */
static void swarm_each_track(gentrack_tracker *trk, const gentrack_pso_ctx *c)
{
    uint32_t t, it;
    for (t = 0; t < trk->tracks.n; t++) {
        gentrack_pso_init(c, t);
        for (it = 0; it < trk->cfg.pso_iterations; it++) {
            gentrack_pso_move(c, &trk->rng, t);
            gentrack_pso_evaluate(c, t);
        }
    }
}

/* PSO with appearance: iteration by iteration over all tracks, since the
 * describe callback takes every particle of the frame at once. Returns 0
 * when the callback failed (the rest of the frame is motion only). */
static int swarm_all_tracks(gentrack_tracker *trk, gentrack_pso_ctx *c, gentrack_counters *ctr)
{
    const uint32_t n = trk->tracks.n;
    int appearance = describe_particles(trk, ctr);
    uint32_t t, it;

    if (appearance)
        save_particle_descriptors(trk);
    /* eq.3 without appearance: lambda_s counts as 0, so f = f_m */
    c->fitness_appearance_weight = appearance ? trk->cfg.fitness_appearance_weight : 0.0f;
    c->fitness_motion_weight = appearance ? trk->cfg.fitness_motion_weight : 1.0f;
    for (t = 0; t < n; t++)
        gentrack_pso_init(c, t);
    for (it = 0; it < trk->cfg.pso_iterations; it++) {
        for (t = 0; t < n; t++)
            gentrack_pso_move(c, &trk->rng, t);
        if (appearance) {
            save_particle_descriptors(trk);
            appearance = describe_particles(trk, ctr);
            if (!appearance) {
                c->fitness_appearance_weight = 0.0f;
                c->fitness_motion_weight = 1.0f;
            }
        }
        for (t = 0; t < n; t++)
            gentrack_pso_evaluate(c, t);
    }
    return appearance;
}

/* Stages 1-2: sampling (eq.1) and PSO (eq.2-4) for every live track.
 * Returns 0 when appearance was asked for and the callback failed. */
static int refine_particles(gentrack_tracker *trk, int appearance, gentrack_counters *ctr, gentrack_stopwatch *sw)
{
    const gentrack_config *cfg = &trk->cfg;
    gentrack_pso_ctx c;

    c.cfg = cfg;
    c.tr = &trk->tracks;
    c.p = &trk->particles;
    c.desc_len = cfg->descriptor_len;
    c.chi = gentrack_pso_constriction(cfg->pso_cognitive, cfg->pso_social);
    c.steps = trk->steps;
    c.fitness_appearance_weight = 0.0f;
    c.fitness_motion_weight = 1.0f;
    sample_all(trk);
    gentrack_lap(sw, GENTRACK_STAGE_SAMPLE);
    if (appearance)
        return swarm_all_tracks(trk, &c, ctr);
    swarm_each_track(trk, &c);
    return 1;
}

static int describe_detections(gentrack_tracker *trk, gentrack_counters *ctr)
{
    gentrack_dets *d = &trk->dets;
    uint32_t k;
    for (k = 0; k < d->n; k++)
        gentrack_box_to_tlwh(&d->box[k], &trk->boxes[k].x, &trk->boxes[k].y, &trk->boxes[k].w,
                             &trk->boxes[k].h);
    if (!describe_boxes(trk, d->n, d->desc, ctr))
        return 0;
    for (k = 0; k < d->n; k++)
        d->has_desc[k] = 1;
    return 1;
}

static void write_result(gentrack_tracker *trk, uint32_t frame, uint32_t n_events, gentrack_result *out)
{
    const gentrack_config *cfg = &trk->cfg;
    const gentrack_tracks *tr = &trk->tracks;
    const uint32_t report_frames = gentrack_report_frames(cfg);
    uint32_t t;
    for (t = 0; t < tr->n; t++) {
        gentrack_track *o = &trk->out_tracks[t];
        const float *v = &tr->vel[4 * t];
        o->id = tr->id[t];
        gentrack_box_to_tlwh(&tr->box[t], &o->x, &o->y, &o->w, &o->h);
        o->vx = v[0];
        o->vy = v[1];
        o->vw = v[2];
        o->vh = v[3];
        o->penalty = tr->pen[t];
        o->age = tr->age[t];
        o->confidence = tr->conf[t];
        o->hits = tr->hits[t];
        o->unmatched = tr->unmatched[t];
        o->coast_s = tr->lost[t] / cfg->frame_rate;
        o->det_index = tr->det[t] >= 0 ? (int32_t)trk->dets.src[tr->det[t]] : -1;
        o->class_id = tr->cls[t];
        o->cluster_id = tr->cluster[t];
        o->kind = tr->kind[t];
        o->confirmed = tr->confirmed[t];
        o->reported = tr->confirmed[t] && (tr->kind[t] != GENTRACK_TRACK_WEAK || tr->pen[t] < cfg->report_penalty ||
                                           tr->lost[t] <= (float)report_frames);
        o->reserved_ = 0;
    }
    out->frame = frame;
    out->n_tracks = tr->n;
    out->tracks = trk->out_tracks;
    out->n_events = n_events;
    out->events = trk->out_events;
}

/* Descriptors of this frame's detections, from the caller or the callback.
 * Returns 1 when they have descriptors; *failed is set when the callback
 * failed (the rest of the frame is then motion-only for the callback). */
static int detection_descriptors(gentrack_tracker *trk, const float *descriptors, gentrack_counters *ctr,
                                 int *failed)
{
    const gentrack_config *cfg = &trk->cfg;
    const int wanted = cfg->fitness_appearance_weight > 0.0f || cfg->appearance_weight > 0.0f || cfg->reid_s > 0.0f;
    *failed = 0;
    if (!GENTRACK_HAS_APPEARANCE || cfg->descriptor_len == 0 || trk->dets.n == 0)
        return 0;
    if (descriptors) {
        gentrack_dets_set_descriptors(&trk->dets, descriptors, cfg->descriptor_len);
        return 1;
    }
    if (!trk->describe || !wanted)
        return 0;
    if (describe_detections(trk, ctr))
        return 1;
    *failed = 1;
    return 0;
}

/* A callback failure later in the frame: the association uses no appearance
 * the callback gave. */
static void forget_described(gentrack_dets *d)
{
    uint32_t k;
    for (k = 0; k < d->n; k++)
        d->has_desc[k] = 0;
}

void gentrack_frame_init(gentrack_frame *f)
{
    if (f == NULL)
        return;
    memset(f, 0, sizeof(*f));
    f->struct_size = (uint32_t)sizeof(*f);
    f->time_kind = GENTRACK_TIME_LABEL;
    f->camera.kind = GENTRACK_CAMERA_NONE;
}

gentrack_status gentrack_step(gentrack_tracker *trk, const gentrack_detection *dets, uint32_t n_dets,
                              uint32_t frame, gentrack_result *out)
{
    return gentrack_step_with_descriptors(trk, dets, n_dets, NULL, frame, out);
}

gentrack_status gentrack_step_with_descriptors(gentrack_tracker *trk, const gentrack_detection *dets,
                                               uint32_t n_dets, const float *descriptors, uint32_t frame,
                                               gentrack_result *out)
{
    gentrack_frame f;
    gentrack_frame_init(&f);
    f.dets = dets;
    f.n_dets = n_dets;
    f.descriptors = descriptors;
    f.frame = frame;
    return gentrack_step_frame(trk, &f, out);
}

/* Differences of a 32-bit counter that count as forward: below 2^31. */
#define FORWARD_LIMIT UINT32_C(0x80000000)
#define STEPS_MIN 0.05f
#define STEPS_MAX 1.0e6f

/* Nominal frames since the previous step (see gentrack_frame), or 0 for a
 * discontinuity. Reads the tracker's last label and clock, writes nothing. */
static float elapsed_frames(const gentrack_tracker *trk, const gentrack_frame *f)
{
    const float rate = trk->cfg.frame_rate;
    uint32_t d;
    switch (f->time_kind) {
    case GENTRACK_TIME_LABEL:
        d = f->frame - trk->last_frame;
        return trk->frames > 0 && d > 0 && d < FORWARD_LIMIT ? (float)d : 0.0f;
    case GENTRACK_TIME_CLOCK_MS:
        d = f->clock_ms - trk->last_clock_ms;
        return trk->has_clock && d > 0 && d < FORWARD_LIMIT ? (float)d * 0.001f * rate : 0.0f;
    default: /* GENTRACK_TIME_DT: any positive finite dt_s is a step (clamped by the caller), even one
              * whose product with the rate underflows or overflows */
        if (!(f->dt_s > 0.0f && f->dt_s <= FLT_MAX))
            return 0.0f;
        return f->dt_s * rate > 0.0f ? f->dt_s * rate : STEPS_MIN;
    }
}

/* The step's length in nominal frames, clamped; a discontinuity (but not the
 * very first step) is counted. */
static float step_frames(const gentrack_tracker *trk, const gentrack_frame *f, gentrack_counters *ctr)
{
    const float s = elapsed_frames(trk, f);
    if (!(s > 0.0f)) {
        if (trk->frames > 0)
            ctr->time_discontinuities = 1;
        return 1.0f;
    }
    return s < STEPS_MIN ? STEPS_MIN : (s > STEPS_MAX ? STEPS_MAX : s);
}

/* The checks of gentrack_step_frame that need no tracker state. */
static gentrack_status frame_valid(const gentrack_tracker *trk, const gentrack_frame *f)
{
    if (f->struct_size != sizeof(gentrack_frame) || f->time_kind > GENTRACK_TIME_DT)
        return GENTRACK_ERR_BAD_ARGUMENT;
    if (f->descriptors && trk->cfg.descriptor_len == 0)
        return GENTRACK_ERR_BAD_ARGUMENT;
    if (!GENTRACK_HAS_CAMERA && f->camera.kind != GENTRACK_CAMERA_NONE)
        return GENTRACK_ERR_UNSUPPORTED;
    if (!gentrack_camera_valid(&f->camera, 0.5f * (float)trk->cfg.image_width, 0.5f * (float)trk->cfg.image_height))
        return GENTRACK_ERR_BAD_ARGUMENT;
    return GENTRACK_OK;
}

gentrack_status gentrack_step_frame(gentrack_tracker *trk, const gentrack_frame *f, gentrack_result *out)
{
    const gentrack_config *cfg;
    const gentrack_detection *dets;
    const float *descriptors;
    gentrack_counters ctr;
    gentrack_update_ctx uc;
    gentrack_stopwatch sw;
    gentrack_score_map score_map;
    gentrack_status st;
    uint32_t n_clusters = 0, n_dets, frame;
    int det_app, pso_app, failed;

    if (out)
        memset(out, 0, sizeof(*out));
    if (!trk || !out || !f || (f->n_dets > 0 && !f->dets))
        return GENTRACK_ERR_NULL;
#if GENTRACK_GUARDS
    /* debug builds verify the whole arena every frame */
    if (gentrack_check(trk) != GENTRACK_OK)
        return GENTRACK_ERR_CORRUPT;
#else
    if (trk->magic != GENTRACK_MAGIC || trk->arena != (const void *)trk)
        return GENTRACK_ERR_CORRUPT;
#endif
    st = frame_valid(trk, f);
    if (st != GENTRACK_OK)
        return st;
    dets = f->dets;
    n_dets = f->n_dets;
    descriptors = f->descriptors;
    frame = f->frame;
    cfg = &trk->cfg;
    memset(&ctr, 0, sizeof(ctr));
    ctr.detections_in = n_dets;
    gentrack_stopwatch_start(&sw, trk->clock, trk->clock_user, out->stage_ticks);
    trk->steps = step_frames(trk, f, &ctr);
    /* the detector's scores as confidences (scores.h): the scale of this
     * step, then this frame's scores move the running one */
    gentrack_scores_start(cfg, trk->score_state, dets, n_dets);
    score_map = gentrack_scores_map(cfg, trk->score_state);
    gentrack_dets_ingest(&trk->dets, dets, n_dets, &score_map, trk->det_heap, &ctr.detections_rejected,
                         &ctr.detections_dropped);
    gentrack_scores_update(cfg, trk->score_state, dets, n_dets);
    det_app = detection_descriptors(trk, descriptors, &ctr, &failed);
    /* eq.3's f_s needs the callback for the particles */
    pso_app = GENTRACK_HAS_APPEARANCE && trk->describe != NULL && cfg->descriptor_len > 0 && cfg->fitness_appearance_weight > 0.0f && !failed;
    gentrack_lap(&sw, GENTRACK_STAGE_INGEST);
    move_with_camera(trk, &f->camera, &ctr, &out->camera);
    gentrack_lap(&sw, GENTRACK_STAGE_CAMERA);

    predict(trk);
    gentrack_find_neighbours(cfg, &trk->tracks);
    gentrack_lap(&sw, GENTRACK_STAGE_PREDICT);
    if (trk->tracks.n == 0) {
        gentrack_lap(&sw, GENTRACK_STAGE_SAMPLE); /* nothing to sample: every stage still gets its lap */
    } else if (!refine_particles(trk, pso_app, &ctr, &sw) && pso_app && !descriptors) {
        /* the particle callback failed: the rest of the frame is motion-only */
        forget_described(&trk->dets);
        det_app = 0;
    }
    gentrack_lap(&sw, GENTRACK_STAGE_PSO);

    if (GENTRACK_HAS_GLOBAL_ASSOC && cfg->assoc_mode == GENTRACK_ASSOC_GLOBAL) {
        gentrack_associate_global(cfg, &trk->tracks, &trk->particles, &trk->dets, &trk->assoc, &ctr, &sw);
        gentrack_lap(&sw, GENTRACK_STAGE_COST); /* the mask work after the last component */
    } else {
        gentrack_cluster_build(cfg, &trk->grid, &trk->tracks, trk->tracks.cluster, &trk->dets, &trk->clusters,
                               &ctr);
        gentrack_lap(&sw, GENTRACK_STAGE_GRID);
        gentrack_associate_costs(cfg, &trk->tracks, &trk->particles, &trk->dets, &trk->clusters, &trk->assoc,
                                 &ctr);
        gentrack_lap(&sw, GENTRACK_STAGE_COST);
        gentrack_associate_assign(cfg, &trk->tracks, &trk->dets, &trk->clusters, &trk->assoc, &ctr);
        n_clusters = trk->clusters.n;
    }
    if (GENTRACK_HAS_APPEARANCE && det_app && cfg->appearance_weight > 0.0f)
        gentrack_associate_leftovers(cfg, &trk->tracks, &trk->particles, &trk->dets, trk->assoc.det_r, &ctr);
    gentrack_lap(&sw, GENTRACK_STAGE_ASSIGN);

    uc.cfg = cfg;
    uc.tr = &trk->tracks;
    uc.d = &trk->dets;
    uc.events = trk->out_events;
    uc.event_cap = trk->event_cap;
    uc.n_events = 0;
    uc.next_id = &trk->next_id;
    uc.ctr = &ctr;
    uc.remove = trk->remove;
    uc.desc_len = det_app ? cfg->descriptor_len : 0;
    uc.coast_frames = gentrack_coast_frames(cfg);
    uc.reid_frames = gentrack_reid_frames(cfg);
    uc.steps = trk->steps;
    gentrack_update_tracks(&uc);

    trk->frames++;
    trk->last_frame = frame;
    if (f->time_kind == GENTRACK_TIME_CLOCK_MS) {
        trk->last_clock_ms = f->clock_ms;
        trk->has_clock = 1;
    }
    out->dt_s = trk->steps / cfg->frame_rate;
    write_result(trk, frame, uc.n_events, out);
    if (cfg->assoc_mode != GENTRACK_ASSOC_GLOBAL)
        gentrack_cluster_summarise(&trk->tracks, &trk->clusters);
    if (GENTRACK_HAS_GROUPS && cfg->assoc_mode != GENTRACK_ASSOC_GLOBAL) {
        out->n_group_events = gentrack_groups_update(cfg, &trk->tracks, &trk->clusters, &trk->groups,
                                                     trk->out_group_events, trk->group_event_cap, &ctr);
        out->group_events = out->n_group_events > 0 ? trk->out_group_events : NULL;
    }
    out->n_clusters = n_clusters;
    out->clusters = n_clusters > 0 ? trk->clusters.out : NULL;
    out->counters = ctr;
    gentrack_lap(&sw, GENTRACK_STAGE_UPDATE);
    return GENTRACK_OK;
}

/* An update context for the calls between steps: no events (their effect is
 * the call's return), counters into *ctr. */
static void between_steps_ctx(gentrack_tracker *trk, gentrack_update_ctx *uc, gentrack_counters *ctr)
{
    memset(uc, 0, sizeof(*uc));
    memset(ctr, 0, sizeof(*ctr));
    uc->cfg = &trk->cfg;
    uc->tr = &trk->tracks;
    uc->d = &trk->dets;
    uc->events = trk->out_events;
    uc->event_cap = 0;
    uc->next_id = &trk->next_id;
    uc->ctr = ctr;
    uc->remove = trk->remove;
    uc->steps = 1.0f;
}

gentrack_status gentrack_track_history(const gentrack_tracker *trk, uint32_t id, gentrack_rect *out, uint32_t cap,
                                       uint32_t *n)
{
    if (n)
        *n = 0;
    if (!trk || !n || (cap > 0 && !out))
        return GENTRACK_ERR_NULL;
    if (trk->magic != GENTRACK_MAGIC || trk->arena != (const void *)trk)
        return GENTRACK_ERR_CORRUPT;
    return gentrack_update_history(&trk->tracks, trk->cfg.history_len, id, out, cap, n) ? GENTRACK_OK
                                                                                         : GENTRACK_ERR_NOT_FOUND;
}

gentrack_status gentrack_remove_track(gentrack_tracker *trk, uint32_t id)
{
    gentrack_update_ctx uc;
    gentrack_counters ctr;
    if (!trk)
        return GENTRACK_ERR_NULL;
    if (trk->magic != GENTRACK_MAGIC || trk->arena != (const void *)trk)
        return GENTRACK_ERR_CORRUPT;
    between_steps_ctx(trk, &uc, &ctr);
    return gentrack_update_remove(&uc, id) ? GENTRACK_OK : GENTRACK_ERR_NOT_FOUND;
}

gentrack_status gentrack_add_track(gentrack_tracker *trk, const gentrack_detection *box, uint32_t *id)
{
    gentrack_update_ctx uc;
    gentrack_counters ctr;
    gentrack_score_map map;
    gentrack_box b;
    uint32_t got;
    if (id)
        *id = 0;
    if (!trk || !box)
        return GENTRACK_ERR_NULL;
    if (trk->magic != GENTRACK_MAGIC || trk->arena != (const void *)trk)
        return GENTRACK_ERR_CORRUPT;
    if (!gentrack_det_usable(box))
        return GENTRACK_ERR_BAD_ARGUMENT;
    between_steps_ctx(trk, &uc, &ctr);
    b = gentrack_box_from_tlwh(box->x, box->y, box->w, box->h);
    map = gentrack_scores_map(&trk->cfg, trk->score_state);
    got = gentrack_update_start(&uc, &b, gentrack_scores_confidence(box->confidence, &map), box->class_id);
    if (got == 0)
        return GENTRACK_ERR_FULL;
    if (id)
        *id = got;
    return GENTRACK_OK;
}
