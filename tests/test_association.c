/* The cluster-aware association of the GenTrack3 paper (section 2.2) against
 * the exact masked global assignment:
 *   1. equality: when no detection is shared and every eq.12-valid pair lies
 *      inside one cluster, the clustered assignment is the global one, pair
 *      for pair, in the clustered, auto and region modes;
 *   2. the price of the approximation elsewhere (shared detections, valid
 *      pairs across cluster borders, split crowds, detection caps),
 *      measured on random, shared-detection and simulated crowd scenes, per
 *      mode, shared_top_n and solver_capacity, with bounds;
 *   3. the mask_tests / cost_evaluations counters against counts made here;
 *   4. arena sizes of the cluster modes against the global mode;
 *   5. edge cases through gentrack_step with the per-frame cluster summary
 *      checked against the previous frame's tracks;
 *   6. shared_top_n = 1 against 0 on a crafted scene where they differ;
 * and two crafted cases where a cluster mode loses an obvious match the
 * global mode makes (test_edge_wholly_outside, test_region_detection_cap).
 * The tests link the internal objects: a real tracker is placed with
 * gentrack_init and its internal state (tracker.h) is filled by hand; the
 * stage functions gentrack_cluster_build, gentrack_associate_clustered and
 * gentrack_associate_global are then called directly. Fixed seeds
 * throughout. Arenas come from malloc uninitialised, so valgrind sees any
 * read of arena memory the library did not write first. */
#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "test_util.h"

#include "associate.h"
#include "cluster.h"
#include "cost.h"
#include "gentrack/gentrack.h"
#include "scene.h"
#include "tracker.h"

/* ---- allocations ------------------------------------------------------------ */

/* Registered, so the teardown frees what a failed assertion left behind. */

/* ---- the test's own PRNG (splitmix64) --------------------------------------- */

typedef struct rng {
    uint64_t s;
} rng;

static uint64_t r_next(rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static double r_unit(rng *r) { return (double)(r_next(r) >> 11) * 0x1p-53; }

static float r_range(rng *r, double lo, double hi) { return (float)(lo + (hi - lo) * r_unit(r)); }

static uint32_t r_below(rng *r, uint32_t n) { return (uint32_t)(r_next(r) % n); }

/* ---- run length ---------------------------------------------------------------- */

/* Under valgrind (detected by its preload library) the scene loops run a
 * prefix of 1 / VG_DIV of their scenes: every structural check still runs
 * on every scene, but the statistical bounds of test 2 (measured on the
 * full runs) are only asserted on the full runs. */
#define VG_DIV 8u
static int g_valgrind;

static uint32_t runs(uint32_t n)
{
    const uint32_t k = g_valgrind ? n / VG_DIV : n;
    return k > 0 ? k : 1u;
}

static void detect_valgrind(void)
{
    const char *p = getenv("LD_PRELOAD");
    g_valgrind = p != NULL && strstr(p, "vgpreload") != NULL;
}

/* ---- trackers ----------------------------------------------------------------- */

/* Capacities of every bench tracker: the crowd scenes (scene.c) have at most
 * SCENE_MAX_TARGETS targets and SCENE_MAX_DETS detections. */
#define B_T SCENE_MAX_TARGETS
#define B_D SCENE_MAX_DETS
#define B_S 4u

static gentrack_config cfg_bench(uint32_t mode, uint32_t top_n, uint32_t K)
{
    gentrack_config c;
    gentrack_config_default(&c);
    c.max_targets = B_T;
    c.max_detections = B_D;
    c.particles = B_S;
    c.image_width = 640;
    c.image_height = 480;
    c.solver_capacity = K;
    c.assoc_mode = mode;
    c.region_cols = 3;
    c.region_rows = 2;
    c.shared_top_n = top_n;
    c.seed = 2024;
    return c;
}

static gentrack_tracker *open_tracker(const gentrack_config *cfg, uint8_t **mem_out)
{
    const size_t need = gentrack_mem_size(cfg);
    uint8_t *mem;
    gentrack_tracker *trk = NULL;
    assert_true(need > 0);
    mem = t_alloc(need, 0); /* uninitialised on purpose (see the top comment) */
    assert_int_equal(gentrack_init(&trk, cfg, mem, need), GENTRACK_OK);
    assert_non_null(trk);
    *mem_out = mem;
    return trk;
}

/* ---- hand-filled association input -------------------------------------------- */

static gentrack_box mkbox(float u, float v, float w, float h)
{
    gentrack_box b;
    b.u = u;
    b.v = v;
    b.w = w;
    b.h = h;
    return b;
}

/* Track t of the state tracker: previous optimal state `box` (stage 1
 * groups by it), prediction `pred` (eq.12 tests it) and S particles drawn
 * around the prediction (eq.5 averages over them). */
static void put_track(gentrack_tracker *st, uint32_t t, gentrack_box box, gentrack_box pred, float pen, rng *r)
{
    gentrack_tracks *tr = &st->tracks;
    gentrack_particles *p = &st->particles;
    const uint32_t S = p->per_target;
    uint32_t s;
    tr->id[t] = t + 1u;
    tr->box[t] = box;
    tr->prev[t] = box;
    tr->pred[t] = pred;
    tr->pen[t] = pen;
    tr->unmatched[t] = 0; /* a track coasting past max_coast_s takes no part */
    tr->lost[t] = 0.0f;
    tr->cls[t] = 0;       /* the detections' class: a track matches its own class */
    tr->det[t] = -1;
    tr->cluster[t] = 0;
    for (s = 0; s < S; s++) {
        const uint32_t i = t * S + s;
        p->x[0][i] = pred.u + r_range(r, -0.1, 0.1) * pred.w;
        p->x[1][i] = pred.v + r_range(r, -0.1, 0.1) * pred.h;
        p->x[2][i] = pred.w * r_range(r, 0.92, 1.08);
        p->x[3][i] = pred.h * r_range(r, 0.92, 1.08);
    }
}

/* Every particle of track t exactly at b (crafted scenes: exact costs). */
static void put_track_exact(gentrack_tracker *st, uint32_t t, gentrack_box b, float pen)
{
    gentrack_tracks *tr = &st->tracks;
    gentrack_particles *p = &st->particles;
    const uint32_t S = p->per_target;
    uint32_t s;
    tr->id[t] = t + 1u;
    tr->box[t] = b;
    tr->prev[t] = b;
    tr->pred[t] = b;
    tr->pen[t] = pen;
    tr->unmatched[t] = 0; /* a track coasting past max_coast_s takes no part */
    tr->lost[t] = 0.0f;
    tr->cls[t] = 0;       /* the detections' class: a track matches its own class */
    tr->det[t] = -1;
    tr->cluster[t] = 0;
    for (s = 0; s < S; s++) {
        p->x[0][t * S + s] = b.u;
        p->x[1][t * S + s] = b.v;
        p->x[2][t * S + s] = b.w;
        p->x[3][t * S + s] = b.h;
    }
}

static void put_det(gentrack_tracker *st, uint32_t k, gentrack_box b, float conf)
{
    gentrack_dets *d = &st->dets;
    d->box[k] = b;
    d->conf[k] = conf;
    d->cls[k] = 0;
    d->src[k] = k;
    d->track[k] = -1;
    d->has_desc[k] = 0;
}

static void shuffle_dets(gentrack_tracker *st, rng *r)
{
    gentrack_dets *d = &st->dets;
    uint32_t i;
    for (i = d->n; i > 1; i--) {
        const uint32_t j = r_below(r, i);
        const gentrack_box b = d->box[i - 1];
        const float c = d->conf[i - 1];
        d->box[i - 1] = d->box[j];
        d->conf[i - 1] = d->conf[j];
        d->box[j] = b;
        d->conf[j] = c;
    }
}

/* Scene kinds of the random generator. */
enum { GEN_GROUPED = 0, GEN_RANDOM = 1 };

/*
 * A random scene on 640x480: T in 0..30 pedestrian-like tracks (w 14..30,
 * h = 2.2..2.6 w in GEN_GROUPED; w 16..44 in GEN_RANDOM) in a few groups,
 * each grown as a chain (a new member overlaps an earlier one's inflated
 * box in GEN_GROUPED, so a group is one grid cluster), centres inside the
 * image, predictions a few pixels off the boxes, and D <= 30 detections:
 * one near most tracks' predictions plus a few low-confidence false
 * positives near tracks. GEN_GROUPED: 1..4 groups, tight chains, so most
 * scenes qualify for the equality test. GEN_RANDOM: 2..9 groups, loose
 * chains, larger boxes: valid pairs across cluster borders are common
 * (shared detections are rare in the grid modes: see gen_shared).
 */
static void gen_scene(gentrack_tracker *st, rng *r, int kind)
{
    const uint32_t T = r_below(r, 31u);
    const uint32_t ng = kind == GEN_GROUPED ? 1u + r_below(r, 4u) : 2u + r_below(r, 8u);
    const double spread_x = kind == GEN_GROUPED ? 1.2 : 2.2, spread_y = kind == GEN_GROUPED ? 0.5 : 0.9;
    float ax[10], ay[10];
    uint32_t grp[31];
    uint32_t t, g, D = 0;
    gentrack_tracks *tr = &st->tracks;

    for (g = 0; g < ng; g++) {
        ax[g] = r_range(r, 40.0, 600.0);
        ay[g] = r_range(r, 60.0, 420.0);
    }
    for (t = 0; t < T; t++) {
        const float w = kind == GEN_GROUPED ? r_range(r, 14.0, 30.0) : r_range(r, 16.0, 44.0);
        const float h = w * r_range(r, 2.2, 2.6);
        float u, v;
        uint32_t m, cand[31], nc = 0;
        gentrack_box b, pr;
        g = t < ng ? t : r_below(r, ng);
        grp[t] = g;
        for (m = 0; m < t; m++)
            if (grp[m] == g)
                cand[nc++] = m;
        if (nc == 0) {
            u = ax[g];
            v = ay[g];
        } else {
            const gentrack_box *o = &tr->box[cand[r_below(r, nc)]];
            const float mw = w < o->w ? w : o->w, mh = h < o->h ? h : o->h;
            u = o->u + r_range(r, -spread_x, spread_x) * mw;
            v = o->v + r_range(r, -spread_y, spread_y) * mh;
        }
        /* centres stay inside the image (boxes may reach out): a track
         * wholly outside is the subject of test_edge_wholly_outside */
        u = u < 2.0f ? 2.0f : (u > 638.0f ? 638.0f : u);
        v = v < 2.0f ? 2.0f : (v > 478.0f ? 478.0f : v);
        b = mkbox(u, v, w, h);
        pr = mkbox(u + r_range(r, -3.0, 3.0), v + r_range(r, -3.0, 3.0), w * r_range(r, 0.97, 1.03),
                   h * r_range(r, 0.97, 1.03));
        put_track(st, t, b, pr, r_unit(r) < 0.3 ? r_range(r, 0.0, 0.4) : 0.0f, r);
    }
    tr->n = T;
    st->next_id = T + 1u; /* ids 1..T are taken */
    for (t = 0; t < T && D < 30u; t++) {
        const gentrack_box *p = &tr->pred[t];
        if (r_unit(r) < 0.15)
            continue; /* missed */
        put_det(st, D++,
                mkbox(p->u + r_range(r, -4.0, 4.0), p->v + r_range(r, -4.0, 4.0), p->w * r_range(r, 0.92, 1.08),
                      p->h * r_range(r, 0.92, 1.08)),
                r_range(r, 0.3, 1.0));
    }
    if (T > 0) {
        const uint32_t nfp = r_below(r, 4u);
        for (g = 0; g < nfp && D < 30u; g++) {
            const gentrack_box *p = &tr->pred[r_below(r, T)];
            put_det(st, D++,
                    mkbox(p->u + r_range(r, -0.6, 0.6) * p->w, p->v + r_range(r, -0.3, 0.3) * p->h,
                          p->w * r_range(r, 0.8, 1.2), p->h * r_range(r, 0.8, 1.2)),
                    r_range(r, 0.05, 0.6));
        }
    }
    st->dets.n = D;
    shuffle_dets(st, r);
}

/*
 * Shared detections on purpose: 1..3 pairs of track columns (1..4 tracks
 * stacked in each, w 20..34) whose inflated boxes are 0.4..1.1 w apart,
 * so a detection between the columns touches both clusters. Detections
 * scatter up to half a width sideways from their track's prediction, and
 * 0..2 false positives per pair (confidence 0.2..0.9) lie between the two
 * columns. T <= 30, D <= 30.
 */
static void gen_shared(gentrack_tracker *st, rng *r)
{
    const uint32_t npairs = 1u + r_below(r, 3u);
    float pu[3], pv[3], pw[3], ph[3], psep[3], pext[3];
    uint32_t T = 0, D = 0, p, side, j;
    gentrack_tracks *tr = &st->tracks;
    for (p = 0; p < npairs; p++) {
        const float w = r_range(r, 20.0, 34.0), h = w * r_range(r, 2.2, 2.6);
        const float u0 = r_range(r, 30.0, 540.0), v0 = r_range(r, 50.0, 300.0);
        const float sep = w * r_range(r, 1.9, 2.6);
        pu[p] = u0;
        pv[p] = v0;
        pw[p] = w;
        ph[p] = h;
        psep[p] = sep;
        pext[p] = 0.0f;
        for (side = 0; side < 2; side++) {
            const uint32_t n = 1u + r_below(r, 4u);
            float v = v0;
            for (j = 0; j < n && T < 30u; j++) {
                float u = u0 + (float)side * sep + r_range(r, -0.1, 0.1) * w;
                gentrack_box b, pr;
                u = u > 638.0f ? 638.0f : u;
                v = v > 478.0f ? 478.0f : v;
                b = mkbox(u, v, w * r_range(r, 0.95, 1.05), h * r_range(r, 0.95, 1.05));
                pr = mkbox(u + r_range(r, -3.0, 3.0), v + r_range(r, -3.0, 3.0), b.w, b.h);
                put_track(st, T++, b, pr, r_unit(r) < 0.3 ? r_range(r, 0.0, 0.4) : 0.0f, r);
                if (v - v0 > pext[p])
                    pext[p] = v - v0;
                v += h * r_range(r, 0.55, 0.75);
            }
        }
    }
    tr->n = T;
    st->next_id = T + 1u; /* ids 1..T are taken */
    for (j = 0; j < T && D < 30u; j++) {
        const gentrack_box *b = &tr->pred[j];
        if (r_unit(r) < 0.2)
            continue;
        put_det(st, D++,
                mkbox(b->u + r_range(r, -0.5, 0.5) * b->w, b->v + r_range(r, -0.1, 0.1) * b->h,
                      b->w * r_range(r, 0.92, 1.08), b->h * r_range(r, 0.92, 1.08)),
                r_range(r, 0.3, 1.0));
    }
    for (p = 0; p < npairs; p++) {
        const uint32_t nfp = r_below(r, 3u);
        for (j = 0; j < nfp && D < 30u; j++)
            put_det(st, D++,
                    mkbox(pu[p] + 0.5f * psep[p] + r_range(r, -0.2, 0.2) * pw[p], pv[p] + r_range(r, 0.0, 1.0) * pext[p],
                          pw[p] * r_range(r, 0.9, 1.1), ph[p] * r_range(r, 0.9, 1.1)),
                    r_range(r, 0.2, 0.9));
    }
    st->dets.n = D;
    shuffle_dets(st, r);
}

/*
 * A crowd scene from scene.c: the truth of frame f - 1 as the tracks'
 * previous states (a few pixels of estimation error), a constant-velocity
 * prediction from frames f - 2 and f - 1, and the detections of frame f
 * (misses, false positives, box noise). Returns 0 when f < 2.
 */
static int gen_crowd(gentrack_tracker *st, const scene *sc, uint32_t f, rng *r)
{
    static gentrack_detection dets[SCENE_MAX_DETS];
    static scene_truth truth[SCENE_MAX_TARGETS];
    uint32_t nd, nt, i, T = 0;
    if (f < 2)
        return 0;
    scene_frame(sc, f - 1, dets, &nd, truth, &nt);
    for (i = 0; i < nt; i++) {
        gentrack_rect a;
        gentrack_box b, pr;
        const scene_truth *g = &truth[i];
        float du = 0.0f, dv = 0.0f;
        if (scene_box(sc, g->id, f - 2, &a)) {
            du = (g->x - a.x);
            dv = (g->y - a.y);
        }
        b = mkbox(g->x + 0.5f * g->w + r_range(r, -2.0, 2.0), g->y + 0.5f * g->h + r_range(r, -2.0, 2.0),
                  g->w * r_range(r, 0.95, 1.05), g->h * r_range(r, 0.95, 1.05));
        pr = mkbox(b.u + du, b.v + dv, b.w, b.h);
        put_track(st, T++, b, pr, r_unit(r) < 0.2 ? r_range(r, 0.0, 0.3) : 0.0f, r);
    }
    st->tracks.n = T;
    st->next_id = T + 1u;
    scene_frame(sc, f, dets, &nd, NULL, NULL);
    assert_true(nd <= st->dets.cap);
    for (i = 0; i < nd; i++)
        put_det(st, i, gentrack_box_from_tlwh(dets[i].x, dets[i].y, dets[i].w, dets[i].h), dets[i].confidence);
    st->dets.n = nd;
    return 1;
}

static void crowd_scene(scene *sc, uint64_t seed)
{
    scene_params p;
    scene_params_default(&p);
    p.p_miss = 0.1f;
    p.fp_prob = 0.05f;
    scene_init(sc, seed, &p);
    scene_add_random(sc, 60, 1.0f, 0);
}

/* ---- running the stages ------------------------------------------------------- */

/* Global association of st's state with st's own (global-mode) scratch;
 * the matches go to out[0..T). */
static void run_global(gentrack_tracker *st, int32_t *out, gentrack_counters *ctr)
{
    uint32_t t;
    memset(ctr, 0, sizeof(*ctr));
    gentrack_associate_global(&st->cfg, &st->tracks, &st->particles, &st->dets, &st->assoc, ctr, NULL);
    for (t = 0; t < st->tracks.n; t++)
        out[t] = st->tracks.det[t];
}

/* Stage 1 and stages 2-4 of tracker ct's mode on st's state, with ct's grid,
 * cluster tables and scratch; ct->tracks.cluster receives each track's
 * cluster (1-based). */
static void run_clustered(gentrack_tracker *ct, gentrack_tracker *st, int32_t *out, gentrack_counters *ctr)
{
    uint32_t t;
    memset(ctr, 0, sizeof(*ctr));
    gentrack_cluster_build(&ct->cfg, &ct->grid, &st->tracks, ct->tracks.cluster, &st->dets, &ct->clusters, ctr);
    gentrack_associate_clustered(&ct->cfg, &st->tracks, &st->particles, &st->dets, &ct->clusters, &ct->assoc, ctr);
    for (t = 0; t < st->tracks.n; t++)
        out[t] = st->tracks.det[t];
}

/* Per-scene cache of the eq.12 mask and the eq.5 costs of every pair, made
 * once by scene_cache() after a scene is loaded (the weights are the same in
 * every bench configuration, so one cache serves all). */
static uint8_t g_valid[B_T * B_D];
static double g_cost[B_T * B_D];
static uint32_t g_valid_pairs;

static double pair_cost_raw(const gentrack_tracker *st, uint32_t t, uint32_t k)
{
    return (double)gentrack_pair_cost(&st->cfg, &st->particles, t, &st->dets.box[k], st->dets.conf[k],
                                      st->tracks.pen[t]);
}

/* The min_match_iou rule, by its words: a track matched in the previous
 * frame (lost 0) pairs only with detections overlapping its prediction by
 * IoU >= min_match_iou. */
static int overlap_valid(const gentrack_tracker *st, uint32_t t, uint32_t k)
{
    const gentrack_box *p = &st->tracks.pred[t], *d = &st->dets.box[k];
    const double ix = fmin(p->u + 0.5 * p->w, d->u + 0.5 * d->w) - fmax(p->u - 0.5 * p->w, d->u - 0.5 * d->w);
    const double iy = fmin(p->v + 0.5 * p->h, d->v + 0.5 * d->h) - fmax(p->v - 0.5 * p->h, d->v - 0.5 * d->h);
    const double inter = ix > 0.0 && iy > 0.0 ? ix * iy : 0.0;
    const double iou = inter / ((double)p->w * p->h + (double)d->w * d->h - inter);
    return st->tracks.lost[t] > 0.0f || iou >= (double)st->cfg.min_match_iou;
}

static void scene_cache(const gentrack_tracker *st)
{
    uint32_t t, k;
    g_valid_pairs = 0;
    for (t = 0; t < st->tracks.n; t++)
        for (k = 0; k < st->dets.n; k++) {
            const size_t i = (size_t)t * B_D + k;
            g_valid[i] = (uint8_t)(gentrack_pair_valid(&st->cfg, &st->tracks.pred[t], &st->dets.box[k]) &&
                                   overlap_valid(st, t, k));
            g_cost[i] = g_valid[i] ? pair_cost_raw(st, t, k) : INFINITY;
            g_valid_pairs += g_valid[i];
        }
}

static int pair_valid(uint32_t t, uint32_t k) { return g_valid[(size_t)t * B_D + k]; }

static double pair_cost(uint32_t t, uint32_t k) { return g_cost[(size_t)t * B_D + k]; }

/* Sum of matched eq.5 costs. */
static double matched_cost(const gentrack_tracker *st, const int32_t *m)
{
    double s = 0.0;
    uint32_t t;
    for (t = 0; t < st->tracks.n; t++)
        if (m[t] >= 0)
            s += pair_cost(t, (uint32_t)m[t]);
    return s;
}

/* The solver's objective: matched costs + cost_ceiling per unmatched track. */
static double objective(const gentrack_tracker *st, const int32_t *m)
{
    double s = matched_cost(st, m);
    uint32_t t;
    for (t = 0; t < st->tracks.n; t++)
        if (m[t] < 0)
            s += (double)st->cfg.cost_ceiling;
    return s;
}

/* A matching is one-to-one, uses eq.12-valid pairs only, each within the
 * cost ceiling, and d->track is its inverse. */
static void check_matching(const gentrack_tracker *st, const int32_t *m)
{
    const gentrack_dets *d = &st->dets;
    static uint8_t used[B_D];
    uint32_t t, k;
    memset(used, 0, sizeof(used));
    for (t = 0; t < st->tracks.n; t++) {
        if (m[t] < 0)
            continue;
        assert_true((uint32_t)m[t] < d->n);
        assert_int_equal(used[m[t]], 0);
        used[m[t]] = 1;
        assert_int_equal(d->track[m[t]], (int32_t)t);
        assert_true(pair_valid(t, (uint32_t)m[t]));
        assert_true(pair_cost(t, (uint32_t)m[t]) <= (double)st->cfg.cost_ceiling);
    }
    for (k = 0; k < d->n; k++)
        if (!used[k])
            assert_int_equal(d->track[k], -1);
}

typedef struct sep_stats {
    uint32_t shared;        /* scenes with a detection in more than one cluster */
    uint32_t crossing;      /* scenes with a valid pair outside its track's cluster */
    uint32_t capped;        /* scenes with a cluster keeping fewer detections than it received */
} sep_stats;

/* The equality conditions on the clusters ct built for st's state: every
 * detection in at most one cluster, no detection dropped by the K cap, and
 * every eq.12-valid pair (t, k) with k in t's cluster. */
static int separable(const gentrack_tracker *ct, const gentrack_tracker *st, sep_stats *why)
{
    const gentrack_clusters *c = &ct->clusters;
    const gentrack_dets *d = &st->dets;
    static uint8_t in_cl[B_D];
    int sh = 0, cr = 0, cp = 0;
    uint32_t k, i, j;
    for (k = 0; k < d->n; k++)
        if (c->det_ncl[k] > 1)
            sh = 1;
    for (i = 0; i < c->n; i++) {
        if (c->det_n[i] != c->det_off[i + 1] - c->det_off[i])
            cp = 1;
        memset(in_cl, 0, d->n);
        for (j = 0; j < c->det_n[i]; j++)
            in_cl[c->det_idx[c->det_off[i] + j]] = 1;
        for (j = c->trk_off[i]; j < c->trk_off[i + 1]; j++)
            for (k = 0; k < d->n; k++)
                if (pair_valid(c->trk_idx[j], k) && !in_cl[k])
                    cr = 1;
    }
    if (why) {
        why->shared += (uint32_t)sh;
        why->crossing += (uint32_t)cr;
        why->capped += (uint32_t)cp;
    }
    return !sh && !cr && !cp;
}

/* Structural checks of a stage-1 result: every track in exactly one
 * cluster, clusters of 1..K tracks, detection lists consistent. */
static void check_clusters_struct(const gentrack_tracker *ct, const gentrack_tracker *st)
{
    const gentrack_clusters *c = &ct->clusters;
    const uint32_t T = st->tracks.n, K = ct->cfg.solver_capacity;
    static uint32_t seen[B_T];
    uint32_t i, j, t, k;
    memset(seen, 0, sizeof(seen));
    if (T == 0) {
        assert_int_equal(c->n, 0);
        return;
    }
    assert_true(c->n >= 1 && c->n <= T);
    assert_int_equal(c->trk_off[0], 0);
    assert_int_equal(c->trk_off[c->n], T);
    for (i = 0; i < c->n; i++) {
        const uint32_t n = c->trk_off[i + 1] - c->trk_off[i];
        assert_true(n >= 1 && n <= K);
        assert_true(c->det_n[i] <= K);
        assert_true(c->det_n[i] <= c->det_off[i + 1] - c->det_off[i]);
        for (j = c->trk_off[i]; j < c->trk_off[i + 1]; j++) {
            t = c->trk_idx[j];
            assert_true(t < T);
            seen[t]++;
            assert_int_equal(ct->tracks.cluster[t], i + 1u);
        }
    }
    for (t = 0; t < T; t++)
        assert_int_equal(seen[t], 1);
    for (k = 0; k < st->dets.n; k++) {
        assert_true(c->det_ncl[k] <= GENTRACK_MAX_DET_CLUSTERS);
        for (j = 0; j < c->det_ncl[k]; j++)
            assert_true(c->det_cl[(size_t)k * GENTRACK_MAX_DET_CLUSTERS + j] < c->n);
    }
}

/* ---- 1. equality ----------------------------------------------------------------- */

#define EQ_SCENES 3000u

/* When no detection is shared and no valid pair crosses a cluster border,
 * the global problem decomposes along the clusters, so each cluster's
 * optimal assignment is the global one restricted to it. */
static void test_equality_separable(void **state)
{
    static const uint32_t modes[3] = {GENTRACK_ASSOC_CLUSTERED, GENTRACK_ASSOC_AUTO, GENTRACK_ASSOC_REGION};
    static const char *names[3] = {"clustered", "auto", "region 3x2"};
    gentrack_config gc = cfg_bench(GENTRACK_ASSOC_GLOBAL, 0, 64);
    uint8_t *gmem, *cmem[3];
    gentrack_tracker *st = open_tracker(&gc, &gmem), *ct[3];
    static int32_t mg[B_T], mc[B_T];
    uint32_t qualified[3] = {0, 0, 0}, nontrivial[3] = {0, 0, 0}, matched_pairs[3] = {0, 0, 0};
    sep_stats why[3];
    const uint32_t N = runs(EQ_SCENES);
    uint32_t n, m;
    rng r;
    (void)state;

    memset(why, 0, sizeof(why));
    for (m = 0; m < 3; m++) {
        const gentrack_config cc = cfg_bench(modes[m], 0, 64);
        ct[m] = open_tracker(&cc, &cmem[m]);
    }
    r.s = 0xe9a1u;
    for (n = 0; n < N; n++) {
        gentrack_counters ctr;
        gen_scene(st, &r, GEN_GROUPED);
        scene_cache(st);
        run_global(st, mg, &ctr);
        check_matching(st, mg);
        for (m = 0; m < 3; m++) {
            uint32_t t, matched = 0;
            run_clustered(ct[m], st, mc, &ctr);
            check_clusters_struct(ct[m], st);
            check_matching(st, mc);
            assert_int_equal(ctr.clusters_split, 0);
            assert_int_equal(ctr.solver_overflows, 0);
            if (!separable(ct[m], st, &why[m]))
                continue;
            qualified[m]++;
            for (t = 0; t < st->tracks.n; t++) {
                if (mc[t] != mg[t])
                    fail_msg("%s, scene %u (T %u, D %u): track %u matched %d, global %d", names[m], (unsigned)n,
                             (unsigned)st->tracks.n, (unsigned)st->dets.n, (unsigned)t, (int)mc[t], (int)mg[t]);
                matched += mg[t] >= 0;
            }
            /* the same pairs, so the same totals, exactly */
            assert_true(matched_cost(st, mc) == matched_cost(st, mg));
            assert_true(objective(st, mc) == objective(st, mg));
            if (st->tracks.n > 1 && st->dets.n > 1 && ct[m]->clusters.n > 1)
                nontrivial[m]++;
            matched_pairs[m] += matched;
        }
    }
    for (m = 0; m < 3; m++) {
        print_message("equality, %s: %u of %u scenes qualified (%u with T, D > 1 and several clusters, "
                      "%u matched pairs); rejected: %u shared, %u crossing pairs, %u capped\n",
                      names[m], (unsigned)qualified[m], (unsigned)N, (unsigned)nontrivial[m],
                      (unsigned)matched_pairs[m], (unsigned)why[m].shared, (unsigned)why[m].crossing,
                      (unsigned)why[m].capped);
    }
    /* measured on the 3000 scenes of seed 0xe9a1: clustered and auto 2641
     * qualified (1596 with several clusters and T, D > 1; 33102 matched
     * pairs), region 3x2 1621 (852); the floors keep the test meaningful */
    assert_true(qualified[0] >= N * 3u / 4u);
    assert_true(nontrivial[0] >= N * 2u / 5u);
    assert_true(qualified[1] == qualified[0]); /* auto = clustered without splits */
    assert_true(qualified[2] >= N * 2u / 5u);
    assert_true(nontrivial[2] >= N / 5u);
    for (m = 0; m < 3; m++)
        assert_int_equal(gentrack_check(ct[m]), GENTRACK_OK);
    assert_int_equal(gentrack_check(st), GENTRACK_OK);
    for (m = 0; m < 3; m++)
        t_free(cmem[m]);
    t_free(gmem);
}

/* ---- 2. the approximation where the conditions fail --------------------------------- */

typedef struct gap_stats {
    uint32_t scenes;
    uint32_t nonsep;        /* scenes failing the equality conditions */
    uint32_t differ;        /* scenes whose assignment differs from the global one */
    uint32_t worse;         /* scenes whose objective is higher by more than 1e-6 (relative) */
    uint64_t tracks;        /* tracks, summed over scenes */
    uint64_t tracks_differ; /* tracks matched differently */
    double sum_rel;         /* sum of relative objective gaps */
    double max_rel;
    double min_rel;         /* must stay >= -1e-4: the global is optimal */
    uint32_t splits;        /* scenes where a cluster was split */
    uint32_t shared;        /* scenes with a shared detection */
    uint32_t capped;        /* scenes where a cluster dropped detections beyond K */
    /* tracks matched differently, by the fate of their global match k:
     * k not among the detections the track's cluster received (crossing),
     * received but dropped by the K cap, received but kept by another
     * cluster in stage 3 (moved), or available and the local solution still
     * differs (local; follows from changes elsewhere in the cluster) */
    uint64_t why_cross, why_cap, why_moved, why_local, why_unmatched;
} gap_stats;

#define N_GAP_CFG 12u

typedef struct gap_cfg {
    uint32_t mode, top_n, K;
    const char *name;
} gap_cfg;

static const gap_cfg gap_cfgs[N_GAP_CFG] = {
    {GENTRACK_ASSOC_CLUSTERED, 0, 64, "clustered top_n=0 K=64"},
    {GENTRACK_ASSOC_CLUSTERED, 1, 64, "clustered top_n=1 K=64"},
    {GENTRACK_ASSOC_AUTO, 0, 64, "auto      top_n=0 K=64"},
    {GENTRACK_ASSOC_AUTO, 1, 64, "auto      top_n=1 K=64"},
    {GENTRACK_ASSOC_REGION, 0, 64, "region3x2 top_n=0 K=64"},
    {GENTRACK_ASSOC_REGION, 1, 64, "region3x2 top_n=1 K=64"},
    {GENTRACK_ASSOC_CLUSTERED, 0, 16, "clustered top_n=0 K=16"},
    {GENTRACK_ASSOC_CLUSTERED, 1, 16, "clustered top_n=1 K=16"},
    {GENTRACK_ASSOC_AUTO, 0, 16, "auto      top_n=0 K=16"},
    {GENTRACK_ASSOC_AUTO, 1, 16, "auto      top_n=1 K=16"},
    {GENTRACK_ASSOC_REGION, 0, 16, "region3x2 top_n=0 K=16"},
    {GENTRACK_ASSOC_REGION, 1, 16, "region3x2 top_n=1 K=16"},
};

typedef struct gap_bench {
    uint8_t *gmem, *cmem[N_GAP_CFG];
    gentrack_tracker *st, *ct[N_GAP_CFG];
    gap_stats s[N_GAP_CFG];
} gap_bench;

static void gap_open(gap_bench *b)
{
    const gentrack_config gc = cfg_bench(GENTRACK_ASSOC_GLOBAL, 0, 64);
    uint32_t i;
    memset(b, 0, sizeof(*b));
    b->st = open_tracker(&gc, &b->gmem);
    for (i = 0; i < N_GAP_CFG; i++) {
        const gentrack_config cc = cfg_bench(gap_cfgs[i].mode, gap_cfgs[i].top_n, gap_cfgs[i].K);
        b->ct[i] = open_tracker(&cc, &b->cmem[i]);
        b->s[i].min_rel = INFINITY;
    }
}

static void gap_close(gap_bench *b)
{
    uint32_t i;
    for (i = 0; i < N_GAP_CFG; i++) {
        assert_int_equal(gentrack_check(b->ct[i]), GENTRACK_OK);
        t_free(b->cmem[i]);
    }
    assert_int_equal(gentrack_check(b->st), GENTRACK_OK);
    t_free(b->gmem);
}

/* One scene (already in b->st) through the global and every clustered
 * configuration. */
static void gap_scene(gap_bench *b)
{
    static int32_t mg[B_T], mc[B_T];
    gentrack_tracker *st = b->st;
    gentrack_counters ctr;
    double og;
    uint32_t i, t;

    run_global(st, mg, &ctr);
    check_matching(st, mg);
    og = objective(st, mg);
    for (i = 0; i < N_GAP_CFG; i++) {
        gap_stats *s = &b->s[i];
        double oc, rel;
        uint32_t nd = 0;
        run_clustered(b->ct[i], st, mc, &ctr);
        check_clusters_struct(b->ct[i], st);
        check_matching(st, mc);
        s->scenes++;
        s->nonsep += !separable(b->ct[i], st, NULL);
        s->splits += ctr.clusters_split > 0;
        s->shared += ctr.shared_detections > 0;
        s->capped += ctr.solver_overflows > 0;
        for (t = 0; t < st->tracks.n; t++) {
            const gentrack_clusters *c = &b->ct[i]->clusters;
            const uint32_t cl = b->ct[i]->tracks.cluster[t] - 1u;
            uint32_t j, got = 0, kept = 0;
            if (mc[t] == mg[t])
                continue;
            nd++;
            if (mg[t] < 0) {
                s->why_unmatched++;
                continue;
            }
            for (j = c->det_off[cl]; j < c->det_off[cl + 1]; j++)
                if (c->det_idx[j] == (uint32_t)mg[t]) {
                    got = 1;
                    kept = j - c->det_off[cl] < c->det_n[cl];
                }
            if (!got)
                s->why_cross++;
            else if (!kept)
                s->why_cap++;
            else if (b->ct[i]->assoc.keep[mg[t]] != cl)
                s->why_moved++;
            else
                s->why_local++;
        }
        s->differ += nd > 0;
        s->tracks += st->tracks.n;
        s->tracks_differ += nd;
        oc = objective(st, mc);
        rel = (oc - og) / (fabs(og) > 1.0 ? fabs(og) : 1.0);
        if (rel < s->min_rel)
            s->min_rel = rel;
        if (rel > s->max_rel)
            s->max_rel = rel;
        s->sum_rel += rel;
        s->worse += rel > 1e-6;
        /* the clustered matching is feasible for the global problem, so it
         * cannot beat the global optimum (beyond float rounding) */
        if (!(oc >= og - 1e-4))
            fail_msg("%s: clustered objective %.9g below the global optimum %.9g", gap_cfgs[i].name, oc, og);
    }
}

static void gap_print(const gap_bench *b, const char *what)
{
    uint32_t i;
    print_message("%s: per configuration: scenes, failing the equality conditions, with a shared detection, "
                  "with a split; assignment differs (scenes, tracks); objective worse; relative objective "
                  "gap mean / max\n",
                  what);
    for (i = 0; i < N_GAP_CFG; i++) {
        const gap_stats *s = &b->s[i];
        print_message("  %s: %4u scenes, %4u non-separable, %4u shared, %4u split, %4u capped; differ %5.2f%% of "
                      "scenes, %6.3f%% of tracks (global match crossing %llu, capped %llu, moved %llu, local %llu, "
                      "none %llu); worse %5.2f%%; gap mean %.2e max %.2e (min %.1e)\n",
                      gap_cfgs[i].name, (unsigned)s->scenes, (unsigned)s->nonsep, (unsigned)s->shared,
                      (unsigned)s->splits, (unsigned)s->capped, 100.0 * s->differ / s->scenes,
                      100.0 * (double)s->tracks_differ / (double)(s->tracks ? s->tracks : 1),
                      (unsigned long long)s->why_cross, (unsigned long long)s->why_cap,
                      (unsigned long long)s->why_moved, (unsigned long long)s->why_local,
                      (unsigned long long)s->why_unmatched, 100.0 * s->worse / s->scenes, s->sum_rel / s->scenes,
                      s->max_rel, s->min_rel);
    }
}

/* Bounds per configuration: share of scenes whose assignment differs, mean
 * and max relative objective gap. */
typedef struct gap_bound {
    double differ, mean, max;
} gap_bound;

static void gap_assert(const gap_bench *b, const gap_bound *bound)
{
    uint32_t i;
    for (i = 0; i < N_GAP_CFG; i++)
        if (!(b->s[i].min_rel >= -1e-4))
            fail_msg("%s: clustered objective below the global optimum (%.3g)", gap_cfgs[i].name, b->s[i].min_rel);
    if (g_valgrind)
        return;
    for (i = 0; i < N_GAP_CFG; i++) {
        const gap_stats *s = &b->s[i];
        const double differ = (double)s->differ / s->scenes, mean = s->sum_rel / s->scenes;
        if (!(differ <= bound[i].differ))
            fail_msg("%s: differs in %.4f of scenes, bound %.4f", gap_cfgs[i].name, differ, bound[i].differ);
        if (!(mean <= bound[i].mean))
            fail_msg("%s: mean relative gap %.3g, bound %.3g", gap_cfgs[i].name, mean, bound[i].mean);
        if (!(s->max_rel <= bound[i].max))
            fail_msg("%s: max relative gap %.3g, bound %.3g", gap_cfgs[i].name, s->max_rel, bound[i].max);
    }
}

#define GAP_RANDOM_SCENES 3000u

static void test_gap_random(void **state)
{
    /* measured on the 3000 scenes of seed 0x9a9 (share of scenes whose
     * assignment differs, mean and max relative objective gap):
     *   clustered/auto K=64  0        0        0      (1596 non-separable)
     *   region 3x2     K=64  0.33%    6.2e-5   0.053  (top_n=1: 0.30%)
     *   clustered      K=16  0.60%    9.9e-5   0.047  (490 scenes split)
     *   auto           K=16  0.57%    9.4e-5   0.047
     *   region 3x2     K=16  1.57%    2.4e-4   0.053  (top_n=1: 1.53%)
     * bounds: about twice the share and the mean, max 0.1 */
    static const gap_bound bound[N_GAP_CFG] = {
        {0.005, 1e-4, 0.05}, {0.005, 1e-4, 0.05}, {0.005, 1e-4, 0.05}, {0.005, 1e-4, 0.05},
        {0.01, 3e-4, 0.1},   {0.01, 3e-4, 0.1},   {0.015, 3e-4, 0.1},  {0.015, 3e-4, 0.1},
        {0.015, 3e-4, 0.1},  {0.015, 3e-4, 0.1},  {0.03, 6e-4, 0.1},   {0.03, 6e-4, 0.1},
    };
    gap_bench b;
    uint32_t n;
    rng r;
    (void)state;
    gap_open(&b);
    r.s = 0x9a9u;
    for (n = 0; n < runs(GAP_RANDOM_SCENES); n++) {
        gen_scene(b.st, &r, GEN_RANDOM);
        scene_cache(b.st);
        gap_scene(&b);
    }
    gap_print(&b, "random scenes (T, D <= 30)");
    gap_assert(&b, bound);
    gap_close(&b);
}

#define GAP_SHARED_SCENES 2000u

static void test_gap_shared(void **state)
{
    /* measured on the 2000 scenes of seed 0x5ca4ed (1236 with a shared
     * detection in the grid modes, 1448 in region mode); share of scenes
     * whose assignment differs, mean and max relative objective gap:
     *   clustered/auto K=64  top_n=0 0.15%  4.5e-6  0.0052, top_n=1 0.10%  3.0e-6
     *   region 3x2     K=64  top_n=0 1.30%  9.1e-5  0.037,  top_n=1 1.20%  8.6e-5
     *   clustered      K=16  top_n=0 0.30%  1.5e-5  0.0082, top_n=1 0.25%
     *   auto           K=16  top_n=0 0.35%  2.4e-5  0.018,  top_n=1 0.30%
     *   region 3x2     K=16  top_n=0 1.35%  9.3e-5  0.037,  top_n=1 1.25%
     * bounds with margin */
    static const gap_bound bound[N_GAP_CFG] = {
        {0.006, 5e-5, 0.03}, {0.006, 5e-5, 0.03}, {0.006, 5e-5, 0.03}, {0.006, 5e-5, 0.03},
        {0.025, 3e-4, 0.08}, {0.025, 3e-4, 0.08}, {0.01, 1e-4, 0.04},  {0.01, 1e-4, 0.04},
        {0.01, 1e-4, 0.04},  {0.01, 1e-4, 0.04},  {0.025, 3e-4, 0.08}, {0.025, 3e-4, 0.08},
    };
    gap_bench b;
    uint32_t n;
    rng r;
    (void)state;
    gap_open(&b);
    r.s = 0x5ca4edull;
    for (n = 0; n < runs(GAP_SHARED_SCENES); n++) {
        gen_shared(b.st, &r);
        scene_cache(b.st);
        gap_scene(&b);
    }
    gap_print(&b, "shared-detection scenes (pairs of track columns a detection apart)");
    gap_assert(&b, bound);
    gap_close(&b);
}

#define CROWD_SEEDS 4u
#define COUNTER_SCENES 300u
#define COUNTER_CROWD 20u
#define GIANT_FRAMES 30u
#define COARSE_FRAMES 40u
#define CROWD_FRAMES 50u

static void test_gap_crowd(void **state)
{
    /* measured on 4 seeds x 50 frames (share of scenes whose assignment
     * differs, mean and max relative objective gap):
     *   clustered/auto K=64  0%     0        0       (no cluster exceeds K)
     *   region 3x2     K=64  0.50%  8.4e-5   0.017
     *   clustered      K=16  4.50%  6.7e-4   0.027   (every scene split)
     *   auto           K=16  1.50%  1.6e-4   0.022
     *   region 3x2     K=16  60.0%  2.43e-2  0.122   (tile detection caps)
     * top_n = 1 measured the same as 0 everywhere. Bounds with margin. */
    static const gap_bound bound[N_GAP_CFG] = {
        {0.01, 2e-4, 0.02}, {0.01, 2e-4, 0.02}, {0.01, 2e-4, 0.02}, {0.01, 2e-4, 0.02},
        {0.025, 5e-4, 0.04}, {0.025, 5e-4, 0.04}, {0.08, 1.5e-3, 0.05}, {0.08, 1.5e-3, 0.05},
        {0.04, 5e-4, 0.05}, {0.04, 5e-4, 0.05}, {0.75, 0.035, 0.2}, {0.75, 0.035, 0.2},
    };
    static scene sc;
    gap_bench b;
    uint32_t s, f;
    rng r;
    (void)state;
    gap_open(&b);
    r.s = 0xc40dull;
    for (s = 0; s < (g_valgrind ? 1u : CROWD_SEEDS); s++) {
        crowd_scene(&sc, 6060u + 17u * s);
        for (f = 2; f < 2 + (g_valgrind ? CROWD_FRAMES / 2u : CROWD_FRAMES); f++) {
            assert_true(gen_crowd(b.st, &sc, f, &r));
            scene_cache(b.st);
            gap_scene(&b);
        }
    }
    gap_print(&b, "crowd scenes (scene.c, 60 walkers in 640x480)");
    gap_assert(&b, bound);
    gap_close(&b);
}

/* ---- 3. counters ----------------------------------------------------------------- */

/* Connected components of the valid-pair graph holding a track and a
 * detection: the global mode's problems. */
static uint32_t global_problems(const gentrack_tracker *st)
{
    static uint32_t uf[B_T + B_D];
    static uint8_t has_t[B_T + B_D], has_d[B_T + B_D];
    const uint32_t T = st->tracks.n, D = st->dets.n;
    uint32_t i, t, k, n = 0;
    for (i = 0; i < T + D; i++) {
        uf[i] = i;
        has_t[i] = has_d[i] = 0;
    }
    for (t = 0; t < T; t++)
        for (k = 0; k < D; k++)
            if (pair_valid(t, k)) {
                uint32_t a = t, b = T + k;
                while (uf[a] != a)
                    a = uf[a];
                while (uf[b] != b)
                    b = uf[b];
                if (a != b)
                    uf[a > b ? a : b] = a > b ? b : a;
            }
    for (i = 0; i < T + D; i++) {
        uint32_t r = i;
        while (uf[r] != r)
            r = uf[r];
        if (i < T)
            has_t[r] = 1;
        else
            has_d[r] = 1;
    }
    for (i = 0; i < T + D; i++)
        n += has_t[i] && has_d[i];
    return n;
}

/* The counters of one clustered run against counts made from its cluster
 * lists: cost_evaluations = valid pairs (t, k) with k among the detections
 * t's cluster keeps, mask_tests = sum over clusters of T_l x D_l (D_l
 * capped at solver_capacity). */
static void check_cluster_counters(const gentrack_tracker *ct, const gentrack_tracker *st,
                                   const gentrack_counters *ctr, uint64_t *sum_mask, uint64_t *sum_evals)
{
    const gentrack_clusters *c = &ct->clusters;
    const uint32_t T = st->tracks.n, D = st->dets.n, K = ct->cfg.solver_capacity;
    uint64_t mask = 0, evals = 0;
    uint32_t i, j, jj, problems = 0;
    for (i = 0; i < c->n; i++) {
        const uint32_t nr = c->trk_off[i + 1] - c->trk_off[i], nc = c->det_n[i];
        uint32_t pairs = 0;
        assert_true(nc <= K);
        mask += (uint64_t)nr * nc;
        for (j = c->trk_off[i]; j < c->trk_off[i + 1]; j++)
            for (jj = 0; jj < nc; jj++)
                pairs += pair_valid(c->trk_idx[j], c->det_idx[c->det_off[i] + jj]);
        evals += pairs;
        problems += pairs > 0;
    }
    assert_int_equal(ctr->mask_tests, mask);
    assert_int_equal(ctr->cost_evaluations, evals);
    /* each pair is costed at most once: a track is in one cluster and a
     * cluster lists a detection at most once */
    assert_true(evals <= g_valid_pairs);
    assert_true(mask <= (uint64_t)T * D);
    /* a problem per cluster with a valid pair left after stage 3 */
    assert_true(ctr->problems <= problems);
    assert_true(ctr->largest_problem <= K);
    assert_int_equal(ctr->clusters, c->n);
    *sum_mask += mask;
    *sum_evals += evals;
}

static void test_counters(void **state)
{
    static int32_t mg[B_T], mc[B_T];
    static scene sc;
    gap_bench b;
    uint64_t mask[N_GAP_CFG], evals[N_GAP_CFG], all_pairs = 0, all_tests = 0;
    const uint32_t NR = runs(COUNTER_SCENES), NC = runs(COUNTER_CROWD);
    uint32_t n, i;
    rng r;
    (void)state;
    memset(mask, 0, sizeof(mask));
    memset(evals, 0, sizeof(evals));
    gap_open(&b);
    r.s = 0xc0de;
    crowd_scene(&sc, 777);
    for (n = 0; n < NR + NC; n++) {
        gentrack_counters ctr;
        if (n < NR)
            gen_scene(b.st, &r, GEN_RANDOM);
        else
            assert_true(gen_crowd(b.st, &sc, 2u + 3u * (n - NR), &r));
        scene_cache(b.st);
        run_global(b.st, mg, &ctr);
        /* global: one distance test per pair, one cost per valid pair, one
         * problem per component with a track and a detection */
        if (b.st->tracks.n > 0 && b.st->dets.n > 0) {
            assert_int_equal(ctr.mask_tests, b.st->tracks.n * b.st->dets.n);
            assert_int_equal(ctr.cost_evaluations, g_valid_pairs);
        } else {
            assert_int_equal(ctr.mask_tests, 0);
            assert_int_equal(ctr.cost_evaluations, 0);
        }
        assert_int_equal(ctr.problems, global_problems(b.st));
        assert_int_equal(ctr.solver_overflows, 0);
        assert_int_equal(ctr.clusters, 0);
        all_pairs += g_valid_pairs;
        all_tests += (uint64_t)b.st->tracks.n * b.st->dets.n;
        for (i = 0; i < N_GAP_CFG; i++) {
            run_clustered(b.ct[i], b.st, mc, &ctr);
            check_cluster_counters(b.ct[i], b.st, &ctr, &mask[i], &evals[i]);
        }
    }
    print_message("counters over %u random and %u crowd scenes: global %llu mask tests, %llu costs\n",
                  (unsigned)NR, (unsigned)NC, (unsigned long long)all_tests, (unsigned long long)all_pairs);
    for (i = 0; i < N_GAP_CFG; i++)
        print_message("  %s: %llu mask tests (%.1f%%), %llu costs (%.1f%%)\n", gap_cfgs[i].name,
                      (unsigned long long)mask[i], 100.0 * (double)mask[i] / (double)all_tests,
                      (unsigned long long)evals[i], 100.0 * (double)evals[i] / (double)all_pairs);
    gap_close(&b);
}

/* ---- 4. memory ----------------------------------------------------------------------- */

static void test_memory(void **state)
{
    static const char *names[4] = {"global", "clustered", "region", "auto"};
    size_t sz[4];
    uint32_t m;
    (void)state;
    for (m = 0; m < 4; m++) {
        gentrack_config c;
        gentrack_config_default(&c);
        c.max_targets = 256;
        c.max_detections = 512;
        c.solver_capacity = 64;
        c.assoc_mode = m;
        sz[m] = gentrack_mem_size(&c);
        assert_true(sz[m] > 0);
        /* the documented compile-time bound holds in every mode */
        assert_true(sz[m] <= (m == GENTRACK_ASSOC_GLOBAL
                                  ? GENTRACK_MEM_SIZE_BOUND_GLOBAL(256, 512, c.particles, c.history_len, 0,
                                                                   c.image_width, c.image_height, c.grid_cell)
                                  : GENTRACK_MEM_SIZE_BOUND(256, 512, c.particles, c.history_len, 0, c.image_width,
                                                            c.image_height, c.grid_cell, 64)));
    }
    for (m = 0; m < 4; m++)
        print_message("arena bytes, %-9s (256 targets, 512 detections, solver_capacity 64, 1920x1080): %zu%s\n",
                      names[m], sz[m], m == 0 ? "" : " (smaller than global)");
    assert_true(sz[GENTRACK_ASSOC_CLUSTERED] < sz[GENTRACK_ASSOC_GLOBAL]);
    assert_true(sz[GENTRACK_ASSOC_AUTO] < sz[GENTRACK_ASSOC_GLOBAL]);
    assert_true(sz[GENTRACK_ASSOC_REGION] < sz[GENTRACK_ASSOC_GLOBAL]);
    /* the cluster modes share one layout */
    assert_true(sz[GENTRACK_ASSOC_CLUSTERED] == sz[GENTRACK_ASSOC_AUTO]);
    assert_true(sz[GENTRACK_ASSOC_CLUSTERED] == sz[GENTRACK_ASSOC_REGION]);
}

/* ---- 5. edge cases through gentrack_step ------------------------------------------------ */

#define SP_MAX_T 128u

typedef struct stepper {
    gentrack_config cfg;
    uint8_t *mem;
    gentrack_tracker *trk;
    gentrack_track prev[SP_MAX_T];  /* the previous step's tracks */
    uint32_t n_prev;
    uint32_t frame;
    gentrack_result res;
    uint32_t born, removed;         /* events so far */
    uint32_t splits;                /* sum of clusters_split */
    uint32_t largest;               /* max of largest_cluster */
    uint32_t shared;                /* sum of shared_detections */
    uint32_t overflows;             /* sum of solver_overflows */
} stepper;

static const uint32_t cluster_modes[3] = {GENTRACK_ASSOC_CLUSTERED, GENTRACK_ASSOC_AUTO, GENTRACK_ASSOC_REGION};
static const char *cluster_mode_names[3] = {"clustered", "auto", "region"};

static gentrack_config cfg_step(uint32_t mode)
{
    gentrack_config c;
    gentrack_config_default(&c);
    c.max_targets = 96;
    c.max_detections = 160;
    c.particles = 8;
    c.image_width = 640;
    c.image_height = 480;
    c.solver_capacity = 64;
    c.assoc_mode = mode;
    c.region_cols = 3;
    c.region_rows = 2;
    c.seed = 99;
    return c;
}

static stepper *sp_open(const gentrack_config *cfg)
{
    stepper *sp = t_alloc(sizeof(*sp), 1);
    assert_true(cfg->max_targets <= SP_MAX_T);
    sp->cfg = *cfg;
    sp->trk = open_tracker(cfg, &sp->mem);
    return sp;
}

static void sp_close(stepper *sp)
{
    t_free(sp->mem);
    t_free(sp);
}

static const gentrack_track *sp_prev(const stepper *sp, uint32_t id)
{
    uint32_t t;
    for (t = 0; t < sp->n_prev; t++)
        if (sp->prev[t].id == id)
            return &sp->prev[t];
    return NULL;
}

#define BOX_TOL(v) (1e-4f * (fabsf(v) > 1.0f ? fabsf(v) : 1.0f))

/* The cluster summary of a step against the tracks that existed before it
 * (their boxes then were the previous optimal states stage 1 grouped), and
 * the internal cluster tables against the matches. */
static void sp_validate(const stepper *sp)
{
    const gentrack_result *r = &sp->res;
    const gentrack_tracker *trk = sp->trk;
    const gentrack_clusters *cl = &trk->clusters;
    const uint32_t T0 = sp->n_prev, K = sp->cfg.solver_capacity;
    static uint32_t count[SP_MAX_T + 1];
    static float ux0[SP_MAX_T + 1], uy0[SP_MAX_T + 1], ux1[SP_MAX_T + 1], uy1[SP_MAX_T + 1];
    uint32_t i, t, k, sum = 0, sum_det = 0, in_some = 0;

    assert_int_equal(r->n_clusters, r->counters.clusters);
    if (sp->cfg.assoc_mode == GENTRACK_ASSOC_GLOBAL) {
        assert_int_equal(r->n_clusters, 0);
        assert_null(r->clusters);
        for (t = 0; t < r->n_tracks; t++)
            assert_int_equal(r->tracks[t].cluster_id, 0);
        return;
    }
    if (T0 == 0) {
        assert_int_equal(r->n_clusters, 0);
        assert_null(r->clusters);
        assert_int_equal(r->counters.problems, 0);
    } else {
        assert_true(r->n_clusters >= 1 && r->n_clusters <= T0);
        assert_non_null(r->clusters);
    }
    for (i = 0; i <= r->n_clusters && i <= SP_MAX_T; i++) {
        count[i] = 0;
        ux0[i] = uy0[i] = INFINITY;
        ux1[i] = uy1[i] = -INFINITY;
    }
    for (i = 0; i < r->n_clusters; i++) {
        const gentrack_cluster *c = &r->clusters[i];
        assert_int_equal(c->id, i + 1u);
        assert_true(c->n_tracks <= K); /* its tracks still live after the update (0: all removed) */
        assert_true(c->n_detections <= K);
        assert_true(c->split <= 1);
        if (r->counters.clusters_split == 0)
            assert_int_equal(c->split, 0);
        assert_true(isfinite(c->x) && isfinite(c->y) && c->w >= 0.0f && c->h >= 0.0f);
        sum += c->n_tracks;
        sum_det += c->n_detections;
    }
    assert_true(sum <= T0);
    assert_true(r->counters.largest_cluster <= T0);
    if (r->counters.clusters_split == 0 && T0 > 0)
        assert_true(r->counters.largest_cluster <= K);
    /* every accepted detection stays in at most one cluster; without a cap
     * (solver_overflows) each one that met a cluster stays in exactly one */
    for (k = 0; k < trk->dets.n; k++)
        in_some += T0 > 0 && cl->det_ncl[k] > 0;
    assert_true(sum_det <= in_some);
    if (r->counters.solver_overflows == 0)
        assert_int_equal(sum_det, in_some);

    for (t = 0; t < r->n_tracks; t++) {
        const gentrack_track *o = &r->tracks[t];
        const gentrack_track *p = sp_prev(sp, o->id);
        if (!p) {
            /* born this frame */
            assert_int_equal(o->cluster_id, 0);
            assert_int_equal(o->kind, GENTRACK_TRACK_NEW);
            continue;
        }
        assert_true(o->cluster_id >= 1 && o->cluster_id <= r->n_clusters);
        {
            const gentrack_cluster *c = &r->clusters[o->cluster_id - 1u];
            const uint32_t id = o->cluster_id;
            /* the cluster's box holds the track's box after the step (the
             * summaries follow the update: they do not lag a frame) */
            assert_true(o->x >= c->x - BOX_TOL(c->x));
            assert_true(o->y >= c->y - BOX_TOL(c->y));
            assert_true(o->x + o->w <= c->x + c->w + BOX_TOL(c->x + c->w));
            assert_true(o->y + o->h <= c->y + c->h + BOX_TOL(c->y + c->h));
            count[id]++;
            ux0[id] = fminf(ux0[id], o->x);
            uy0[id] = fminf(uy0[id], o->y);
            ux1[id] = fmaxf(ux1[id], o->x + o->w);
            uy1[id] = fmaxf(uy1[id], o->y + o->h);
        }
    }
    for (i = 0; i < r->n_clusters; i++) {
        const gentrack_cluster *c = &r->clusters[i];
        assert_int_equal(count[i + 1u], c->n_tracks);
        if (c->n_tracks > 0) {
            /* the box is the union of its live tracks' boxes */
            assert_true(fabsf(ux0[i + 1u] - c->x) <= BOX_TOL(c->x));
            assert_true(fabsf(uy0[i + 1u] - c->y) <= BOX_TOL(c->y));
            assert_true(fabsf(ux1[i + 1u] - (c->x + c->w)) <= BOX_TOL(c->x + c->w));
            assert_true(fabsf(uy1[i + 1u] - (c->y + c->h)) <= BOX_TOL(c->y + c->h));
        }
    }
    /* a track that existed before is matched only to a detection its
     * cluster kept after the shared-detection stage */
    for (t = 0; t < trk->tracks.n; t++) {
        const uint32_t c = trk->tracks.cluster[t];
        int32_t k2 = trk->tracks.det[t];
        if (c == 0 || k2 < 0)
            continue;
        assert_true(c <= cl->n);
        assert_int_equal(trk->assoc.keep[k2], c - 1u);
        {
            uint32_t j, found = 0;
            for (j = 0; j < cl->det_n[c - 1u]; j++)
                found += cl->det_idx[cl->det_off[c - 1u] + j] == (uint32_t)k2;
            assert_int_equal(found, 1);
        }
    }
}

static const gentrack_result *sp_step(stepper *sp, const gentrack_detection *d, uint32_t n)
{
    uint32_t e;
    gentrack_status st = gentrack_step(sp->trk, d, n, sp->frame, &sp->res);
    if (st != GENTRACK_OK)
        fail_msg("frame %u: gentrack_step returned %d (%s)", (unsigned)sp->frame, (int)st, gentrack_strerror(st));
    sp->frame++;
    assert_int_equal(gentrack_check(sp->trk), GENTRACK_OK);
    sp_validate(sp);
    for (e = 0; e < sp->res.n_events; e++) {
        sp->born += sp->res.events[e].kind == GENTRACK_EVENT_BORN;
        sp->removed += sp->res.events[e].kind == GENTRACK_EVENT_REMOVED;
    }
    sp->splits += sp->res.counters.clusters_split;
    sp->shared += sp->res.counters.shared_detections;
    sp->overflows += sp->res.counters.solver_overflows;
    if (sp->res.counters.largest_cluster > sp->largest)
        sp->largest = sp->res.counters.largest_cluster;
    assert_true(sp->res.n_tracks <= SP_MAX_T);
    memcpy(sp->prev, sp->res.tracks, sp->res.n_tracks * sizeof(gentrack_track));
    sp->n_prev = sp->res.n_tracks;
    return &sp->res;
}

static gentrack_detection det_tlwh(float x, float y, float w, float h, float conf)
{
    gentrack_detection d;
    d.x = x;
    d.y = y;
    d.w = w;
    d.h = h;
    d.confidence = conf;
    d.class_id = 1;
    return d;
}

static gentrack_detection det_at(float u, float v, float w, float h, float conf)
{
    return det_tlwh(u - 0.5f * w, v - 0.5f * h, w, h, conf);
}

static uint32_t n_matched(const gentrack_result *r)
{
    uint32_t t, n = 0;
    for (t = 0; t < r->n_tracks; t++)
        n += r->tracks[t].det_index >= 0;
    return n;
}

/* No tracks, then no detections. */
static void test_edge_empty(void **state)
{
    uint32_t m, f, t;
    (void)state;
    for (m = 0; m < 3; m++) {
        const gentrack_config cfg = cfg_step(cluster_modes[m]);
        stepper *sp = sp_open(&cfg);
        gentrack_detection d[3];
        const gentrack_result *r;

        /* nothing at all */
        r = sp_step(sp, NULL, 0);
        assert_int_equal(r->n_tracks, 0);
        assert_int_equal(r->n_clusters, 0);
        /* detections but no tracks: no cluster, every confident detection is born */
        d[0] = det_at(100.0f, 120.0f, 40.0f, 100.0f, 0.9f);
        d[1] = det_at(320.0f, 240.0f, 40.0f, 100.0f, 0.9f);
        d[2] = det_at(540.0f, 360.0f, 40.0f, 100.0f, 0.9f);
        r = sp_step(sp, d, 3);
        assert_int_equal(r->n_clusters, 0);
        assert_int_equal(r->counters.mask_tests, 0);
        assert_int_equal(r->counters.cost_evaluations, 0);
        assert_int_equal(r->n_tracks, 3);
        for (f = 0; f < 3; f++) {
            for (t = 0; t < 3; t++)
                d[t].x += 1.0f;
            r = sp_step(sp, d, 3);
            assert_int_equal(r->n_tracks, 3);
            assert_int_equal(n_matched(r), 3);
            assert_int_equal(r->n_clusters, 3); /* far apart: one cluster each */
        }
        /* tracks but no detections: clusters without detections, no problem */
        r = sp_step(sp, NULL, 0);
        assert_int_equal(r->n_clusters, 3);
        assert_int_equal(r->counters.problems, 0);
        assert_int_equal(r->counters.mask_tests, 0);
        for (t = 0; t < r->n_clusters; t++)
            assert_int_equal(r->clusters[t].n_detections, 0);
        assert_int_equal(r->n_tracks, 3);
        for (t = 0; t < r->n_tracks; t++) {
            assert_int_equal(r->tracks[t].kind, GENTRACK_TRACK_WEAK);
            assert_int_equal(r->tracks[t].det_index, -1);
        }
        sp_close(sp);
    }
}

/* 60 walkers packed in 640x480 form one grid cluster far beyond a solver
 * of 8: it is split, no part exceeds 8 tracks, and tracking goes on. */
/* The clusters each detection is given equal the ones a scan of the grid
 * cells under the detection finds (gentrack_grid_labels_in_rect on the
 * frame's labelled grid): the window over the tracks' marked rectangles that
 * cluster.c uses finds the same labels. Random scenes with people entering
 * and leaving at the borders, boxes partly outside the image, two cell
 * sizes; groups are never split here (solver side 96). */
static void test_det_clusters_match_grid_scan(void **state)
{
    uint32_t cell, f, k, i, g, checked = 0, shared = 0;
    (void)state;
    for (cell = 4; cell <= 16; cell += 12) {
        gentrack_config cfg = cfg_step(GENTRACK_ASSOC_CLUSTERED);
        scene_params p;
        static scene sc;
        gentrack_detection d[SCENE_MAX_DETS];
        stepper *sp;
        uint32_t nd;
        cfg.grid_cell = cell;
        cfg.solver_capacity = 96;
        sp = sp_open(&cfg);
        scene_params_default(&p);
        p.fp_prob = 0.1f;
        scene_init(&sc, 0x5eedu + cell, &p);
        scene_add_random(&sc, 50, 0.8f, 60);
        for (f = 0; f < 60; f++) {
            const gentrack_clusters *cl = &sp->trk->clusters;
            const gentrack_grid *gr = &sp->trk->grid;
            uint8_t label_cluster[SP_MAX_T];
            scene_frame(&sc, f, d, &nd, NULL, NULL);
            (void)sp_step(sp, d, nd);
            memset(label_cluster, 0, sizeof label_cluster);
            for (g = 0; g < gr->n_labels; g++) {
                assert_true(cl->n_parts[g] <= 1u); /* no split */
                if (cl->n_parts[g] == 1u)
                    label_cluster[cl->first_part[g]] = 1;
            }
            for (k = 0; k < sp->trk->dets.n; k++) {
                const gentrack_box *x = &sp->trk->dets.box[k];
                uint16_t labs[GENTRACK_MAX_DET_CLUSTERS];
                uint32_t want[GENTRACK_MAX_DET_CLUSTERS], got[GENTRACK_MAX_DET_CLUSTERS];
                uint32_t nw = 0, ng = 0, nl;
                int trunc = 0;
                nl = gentrack_grid_labels_in_rect(gr, x->u - 0.5f * x->w, x->v - 0.5f * x->h, x->u + 0.5f * x->w,
                                                  x->v + 0.5f * x->h, labs, GENTRACK_MAX_DET_CLUSTERS, &trunc);
                for (i = 0; i < nl; i++)
                    if (cl->n_parts[labs[i] - 1u] == 1u)
                        want[nw++] = cl->first_part[labs[i] - 1u];
                for (i = 0; i < cl->det_ncl[k]; i++) {
                    const uint32_t c = cl->det_cl[(size_t)k * GENTRACK_MAX_DET_CLUSTERS + i];
                    if (label_cluster[c])
                        got[ng++] = c; /* orphans' clusters are not from the grid */
                }
                assert_int_equal(ng, nw);
                for (i = 0; i < nw; i++)
                    assert_int_equal(got[i], want[i]);
                checked++;
                shared += nw > 1;
            }
        }
        sp_close(sp);
    }
    print_message("detection clusters against the grid scan: %u detections, %u in several clusters\n",
                  (unsigned)checked, (unsigned)shared);
    assert_true(checked > 2000);
    assert_true(shared > 10);
}

static void test_edge_giant_cluster(void **state)
{
    uint32_t m, f, i, j;
    (void)state;
    for (m = 0; m < 4; m++) {
        gentrack_config cfg = cfg_step(m < 3 ? cluster_modes[m] : GENTRACK_ASSOC_GLOBAL);
        scene_params p;
        static scene sc;
        gentrack_detection d[SCENE_MAX_DETS];
        const gentrack_result *r = NULL;
        stepper *sp;
        uint32_t nd, matched = 0, tf = 0, confirmed = 0;

        cfg.solver_capacity = 8;
        sp = sp_open(&cfg);
        scene_params_default(&p);
        p.size_jitter = 0.0f;
        scene_init(&sc, 60u, &p);
        for (j = 0; j < 6; j++)
            for (i = 0; i < 10; i++)
                (void)scene_add(&sc, 40.0f + 62.0f * (float)i, 50.0f + 76.0f * (float)j, 1.0f, 0.0f, 0.0f, 0,
                                SCENE_FOREVER);
        for (f = 0; f < GIANT_FRAMES; f++) {
            scene_frame(&sc, f, d, &nd, NULL, NULL);
            r = sp_step(sp, d, nd);
            for (i = 0; i < r->n_clusters; i++)
                assert_true(r->clusters[i].n_tracks <= 8u);
            if (f >= 3) {
                tf += r->n_tracks;
                matched += n_matched(r);
            }
        }
        for (i = 0; i < r->n_tracks; i++)
            confirmed += r->tracks[i].confirmed;
        print_message("giant cluster, %s: largest cluster %u, %u splits, %u overflows, %u tracks at the end (%u confirmed), "
                      "%u born, %.1f%% of track-frames matched\n",
                      m < 3 ? cluster_mode_names[m] : "global", (unsigned)sp->largest, (unsigned)sp->splits, (unsigned)sp->overflows,
                      (unsigned)r->n_tracks, (unsigned)confirmed, (unsigned)sp->born,
                      100.0 * matched / (tf ? tf : 1));
        if (m == 3) {
            assert_int_equal(sp->born, 60);
            sp_close(sp);
            continue;
        }
        assert_true(sp->splits > 0);
        if (cluster_modes[m] != GENTRACK_ASSOC_REGION)
            assert_true(sp->largest >= 50u); /* one grid cluster holds (nearly) all */
        assert_true(sp->largest > 8u);
        /* tracking goes on. Measured (30 frames): clustered 60 born, 100% of
         * track-frames matched from frame 3; auto 66 born, 100%; region 97
         * born, 93.8% (tiles drop detections beyond K by confidence, see
         * test_region_detection_cap); global 60, 100% */
        assert_true(r->n_tracks >= 58u && r->n_tracks <= 64u);
        assert_true(confirmed >= 58u);
        assert_true((double)matched >= 0.9 * (double)tf);
        assert_true(sp->born <= (cluster_modes[m] == GENTRACK_ASSOC_CLUSTERED ? 62u
                                 : cluster_modes[m] == GENTRACK_ASSOC_AUTO ? 72u : 110u));
        sp_close(sp);
    }
}

/* Warm-up: `frames` steps with the same detections moved by (dx, 0) per
 * frame, so every one is born and confirmed. */
static void sp_warm(stepper *sp, gentrack_detection *d, uint32_t n, uint32_t frames, float dx)
{
    uint32_t f, k;
    for (f = 0; f < frames; f++) {
        const gentrack_result *r = sp_step(sp, d, n);
        if (f > 0)
            assert_int_equal(n_matched(r), n);
        for (k = 0; k < n; k++)
            d[k].x += dx;
    }
}

/* Two clusters of two tracks each; then a frame whose detections all lie
 * exactly between them, so each touches both clusters. */
static void test_edge_all_shared(void **state)
{
    uint32_t m, k, t;
    (void)state;
    for (m = 0; m < 3; m++) {
        const gentrack_config cfg = cfg_step(cluster_modes[m]);
        stepper *sp = sp_open(&cfg);
        gentrack_detection d[4];
        const gentrack_result *r;
        const gentrack_tracker *trk = sp->trk;

        /* A at u = 173 and B at u = 253: inflated regions [143, 203] and
         * [223, 283], grid cells 17..25 and 27..35 (cell 26 stays free);
         * in region mode A is in tile 0, B in tile 1 */
        d[0] = det_at(173.0f, 120.0f, 40.0f, 100.0f, 0.95f);
        d[1] = det_at(173.0f, 200.0f, 40.0f, 100.0f, 0.95f);
        d[2] = det_at(253.0f, 120.0f, 40.0f, 100.0f, 0.95f);
        d[3] = det_at(253.0f, 200.0f, 40.0f, 100.0f, 0.95f);
        sp_warm(sp, d, 4, 4, 0.0f);
        r = &sp->res;
        assert_int_equal(r->n_tracks, 4);
        assert_int_equal(r->n_clusters, 2);
        /* the shared frame: both detections at u = 213, boxes [193, 233] */
        d[0] = det_at(213.0f, 120.0f, 40.0f, 100.0f, 0.95f);
        d[1] = det_at(213.0f, 200.0f, 40.0f, 100.0f, 0.95f);
        r = sp_step(sp, d, 2);
        assert_int_equal(r->n_clusters, 2);
        assert_int_equal(r->counters.shared_detections, 2);
        for (k = 0; k < 2; k++)
            assert_int_equal(trk->clusters.det_ncl[k], 2);
        /* each kept by exactly one cluster */
        assert_int_equal(r->clusters[0].n_detections + r->clusters[1].n_detections, 2);
        /* each detection matched at most once, to a track of the cluster
         * that kept it (sp_validate checks the latter) */
        {
            uint32_t used[2] = {0, 0};
            for (t = 0; t < r->n_tracks; t++)
                if (r->tracks[t].det_index >= 0)
                    used[r->tracks[t].det_index]++;
            assert_true(used[0] <= 1 && used[1] <= 1);
        }
        sp_close(sp);
    }
}

/* Detections that touch no cluster are not matched and are birth
 * candidates: born when confident enough. */
static void test_edge_outside_clusters(void **state)
{
    uint32_t m, e, born;
    (void)state;
    for (m = 0; m < 3; m++) {
        const gentrack_config cfg = cfg_step(cluster_modes[m]);
        stepper *sp = sp_open(&cfg);
        gentrack_detection d[4];
        const gentrack_result *r;
        uint32_t t;

        d[0] = det_at(100.0f, 100.0f, 40.0f, 100.0f, 0.9f);
        d[1] = det_at(100.0f, 220.0f, 40.0f, 100.0f, 0.9f); /* inflated boxes overlap */
        sp_warm(sp, d, 2, 3, 0.0f);
        assert_int_equal(sp->res.n_clusters, 1);
        /* far from both tracks (and in region mode in tiles without a track) */
        d[2] = det_at(540.0f, 380.0f, 40.0f, 100.0f, 0.9f);                  /* confident */
        d[3] = det_at(540.0f, 110.0f, 40.0f, 100.0f, cfg.birth_confidence * 0.7f); /* not */
        r = sp_step(sp, d, 4);
        assert_int_equal(sp->trk->clusters.det_ncl[2], 0);
        assert_int_equal(sp->trk->clusters.det_ncl[3], 0);
        assert_int_equal(n_matched(r), 3); /* the two tracks and the birth */
        born = 0;
        for (e = 0; e < r->n_events; e++)
            born += r->events[e].kind == GENTRACK_EVENT_BORN;
        assert_int_equal(born, 1);
        assert_int_equal(r->n_tracks, 3);
        for (t = 0; t < r->n_tracks; t++) {
            if (r->tracks[t].kind != GENTRACK_TRACK_NEW)
                continue;
            assert_int_equal(r->tracks[t].det_index, 2);
            assert_int_equal(r->tracks[t].cluster_id, 0);
        }
        sp_close(sp);
    }
}

/* Tracks at the borders, partly outside the image, keep their cluster and
 * their detections. */
static void test_edge_border(void **state)
{
    uint32_t m, f, k;
    (void)state;
    for (m = 0; m < 3; m++) {
        const gentrack_config cfg = cfg_step(cluster_modes[m]);
        stepper *sp = sp_open(&cfg);
        gentrack_detection d[5];
        const gentrack_result *r = NULL;

        d[0] = det_tlwh(-15.0f, 190.0f, 40.0f, 100.0f, 0.9f);  /* left, centre inside */
        d[1] = det_tlwh(612.0f, -30.0f, 40.0f, 100.0f, 0.9f);  /* top-right corner */
        d[2] = det_tlwh(300.0f, 420.0f, 40.0f, 100.0f, 0.9f);  /* bottom, centre outside */
        d[3] = det_tlwh(-30.0f, 20.0f, 40.0f, 100.0f, 0.9f);   /* top-left, centre outside */
        d[4] = det_tlwh(450.0f, -70.0f, 40.0f, 100.0f, 0.9f);  /* top, centre outside */
        for (f = 0; f < 12; f++) {
            r = sp_step(sp, d, 5);
            assert_int_equal(r->n_tracks, 5);
            if (f > 0) {
                assert_int_equal(n_matched(r), 5);
                for (k = 0; k < 5; k++)
                    assert_true(r->tracks[k].cluster_id >= 1);
            }
            for (k = 0; k < 5; k++)
                d[k].y += 0.5f;
        }
        assert_int_equal(sp->born, 5);
        for (k = 0; k < 5; k++)
            assert_int_equal(r->tracks[k].confirmed, 1);
        sp_close(sp);
    }
}

/*
 * A track whose box lies wholly outside the image marks no grid cell, so
 * stage 1 gives it a cluster of its own (an "orphan"), whose region is its
 * inflated box like any cluster's. An isolated object there, with its
 * eq.12-valid detection, is matched by the global mode; the cluster modes
 * must match it too (nothing is shared, nothing crowded):
 *   1. through gentrack_step: the object's detections stay wholly outside
 *      (box [-70, -30] x [190, 290]) for six frames: global mode gives one
 *      track, matched every frame;
 *   2. through the stage functions: the track's box [-55, -15] lies wholly
 *      outside and its detection [-25, 15] reaches into the image.
 */
static void test_edge_wholly_outside(void **state)
{
    uint32_t m, f, failures = 0;
    (void)state;
    for (m = 0; m < 4; m++) {
        const uint32_t mode = m < 3 ? cluster_modes[m] : GENTRACK_ASSOC_GLOBAL;
        const gentrack_config cfg = cfg_step(mode);
        stepper *sp = sp_open(&cfg);
        gentrack_detection d[2];
        const gentrack_result *r = NULL;
        uint32_t matched = 0, t;

        d[0] = det_tlwh(200.0f, 200.0f, 40.0f, 100.0f, 0.9f); /* an ordinary object */
        d[1] = det_tlwh(-70.0f, 190.0f, 40.0f, 100.0f, 0.9f); /* wholly outside */
        r = sp_step(sp, d, 2);
        assert_int_equal(r->n_tracks, 2);
        for (f = 1; f < 6; f++) {
            r = sp_step(sp, d, 2);
            /* the outside object's first track is id 2 (born second) */
            for (t = 0; t < r->n_tracks; t++)
                matched += r->tracks[t].id == 2u && r->tracks[t].det_index == 1;
        }
        print_message("detection wholly outside the image, %s: %u born in 6 frames, its first track matched "
                      "in %u of 5 frames\n",
                      m < 3 ? cluster_mode_names[m] : "global", (unsigned)sp->born, (unsigned)matched);
        if (!(sp->born == 2 && matched == 5)) {
            print_error("%s: an object wholly outside the image is never matched: %u births in 6 frames "
                        "(global mode: 2), its track matched in %u of 5 frames (global: 5)\n",
                        cluster_mode_names[m], (unsigned)sp->born, (unsigned)matched);
            failures++;
        }
        sp_close(sp);
    }
    {
        static int32_t mg[B_T], mc[B_T];
        gentrack_config g = cfg_bench(GENTRACK_ASSOC_GLOBAL, 0, 64);
        uint8_t *gmem;
        gentrack_tracker *st;
        gentrack_counters ctr;
        /* eq.12 alone: the detection reaching in overlaps the outside
         * track's prediction by IoU 0.14 only; the clusters are under test */
        g.min_match_iou = 0.0f;
        st = open_tracker(&g, &gmem);
        put_track_exact(st, 0, mkbox(-35.0f, 240.0f, 40.0f, 100.0f), 0.0f);
        put_track_exact(st, 1, mkbox(320.0f, 240.0f, 40.0f, 100.0f), 0.0f);
        put_det(st, 0, mkbox(-5.0f, 240.0f, 40.0f, 100.0f), 0.9f);
        put_det(st, 1, mkbox(321.0f, 240.0f, 40.0f, 100.0f), 0.9f);
        st->tracks.n = 2;
        st->next_id = 3u;
        st->dets.n = 2;
        scene_cache(st);
        assert_true(pair_valid(0, 0));
        run_global(st, mg, &ctr);
        assert_int_equal(mg[0], 0);
        assert_int_equal(mg[1], 1);
        for (m = 0; m < 3; m++) {
            gentrack_config c = cfg_bench(cluster_modes[m], 0, 64);
            uint8_t *cmem;
            gentrack_tracker *ct;
            c.min_match_iou = 0.0f;
            ct = open_tracker(&c, &cmem);
            run_clustered(ct, st, mc, &ctr);
            check_clusters_struct(ct, st);
            if (cluster_modes[m] != GENTRACK_ASSOC_REGION)
                assert_int_equal(ct->clusters.n, 2); /* the orphan has its own cluster */
            print_message("track wholly outside, detection reaching in, %s: %u clusters, the detection in %u "
                          "cluster(s), matched to track %d (global: 0)\n",
                          cluster_mode_names[m], (unsigned)ct->clusters.n, (unsigned)ct->clusters.det_ncl[0],
                          (int)st->dets.track[0]);
            if (mc[0] != 0) {
                print_error("%s: the track wholly outside the image did not get its valid detection\n",
                            cluster_mode_names[m]);
                failures++;
            }
            assert_int_equal(mc[1], 1);
            t_free(cmem);
        }
        t_free(gmem);
    }
    assert_int_equal(failures, 0);
}

/* Grid cells larger than the boxes: 64-pixel cells, 30x60 pedestrians. */
static void test_edge_coarse_cells(void **state)
{
    uint32_t m, f, born[4];
    double share[4];
    (void)state;
    for (m = 0; m < 4; m++) {
        gentrack_config cfg = cfg_step(m < 3 ? cluster_modes[m] : GENTRACK_ASSOC_GLOBAL);
        scene_params p;
        static scene sc;
        gentrack_detection d[SCENE_MAX_DETS];
        const gentrack_result *r = NULL;
        stepper *sp;
        uint32_t nd, tf = 0, matched = 0, clusters = 0;

        cfg.grid_cell = 64;
        sp = sp_open(&cfg);
        assert_int_equal(sp->trk->grid.cols, 10);
        assert_int_equal(sp->trk->grid.rows, 8);
        scene_params_default(&p);
        p.box_w = 30.0f;
        p.box_h = 60.0f;
        scene_init(&sc, 64u, &p);
        scene_add_random(&sc, 10, 1.0f, 0);
        for (f = 0; f < COARSE_FRAMES; f++) {
            scene_frame(&sc, f, d, &nd, NULL, NULL);
            r = sp_step(sp, d, nd);
            clusters += r->n_clusters;
            if (f >= 2) {
                tf += r->n_tracks;
                matched += n_matched(r);
            }
        }
        print_message("64-pixel cells, %s: %u born, %.1f%% of track-frames matched, %.2f clusters per frame\n",
                      m < 3 ? cluster_mode_names[m] : "global", (unsigned)sp->born,
                      100.0 * matched / (tf ? tf : 1), (double)clusters / COARSE_FRAMES);
        born[m] = sp->born;
        share[m] = (double)matched / (tf ? tf : 1);
        sp_close(sp);
    }
    /* the cluster modes track this sparse scene as well as the global mode
     * (measured: identical, 10 born, 85.6% of track-frames matched; the rest
     * are walkers that left the image, coasting) */
    for (m = 0; m < 3; m++) {
        assert_true(born[m] <= born[3] + 1u);
        assert_true(share[m] >= share[3] - 0.02);
    }
    assert_true(born[3] <= 12u);
    assert_true(share[3] >= 0.80);
}

/* ---- 6. shared_top_n = 1 against 0 ---------------------------------------------------------- */

typedef struct topn_bench {
    uint8_t *gmem, *mem0, *mem1;
    gentrack_tracker *st, *c0, *c1;
} topn_bench;

static void topn_open(topn_bench *b)
{
    gentrack_config g = cfg_bench(GENTRACK_ASSOC_GLOBAL, 0, 64), c0 = cfg_bench(GENTRACK_ASSOC_CLUSTERED, 0, 64),
                    c1 = cfg_bench(GENTRACK_ASSOC_CLUSTERED, 1, 64);
    /* a ceiling high enough that every valid pair of the scene pays for itself */
    g.cost_ceiling = c0.cost_ceiling = c1.cost_ceiling = 0.9f;
    /* eq.12 alone: the construction's pairs barely overlap (X1-k has IoU 0),
     * and the rule under test is stage 3's, not min_match_iou's */
    g.min_match_iou = c0.min_match_iou = c1.min_match_iou = 0.0f;
    b->st = open_tracker(&g, &b->gmem);
    b->c0 = open_tracker(&c0, &b->mem0);
    b->c1 = open_tracker(&c1, &b->mem1);
}

static void topn_close(topn_bench *b)
{
    t_free(b->gmem);
    t_free(b->mem0);
    t_free(b->mem1);
}

/*
 * min_match_iou. One track at (300, 240), 40x100, its particles all on its
 * prediction; one detection of confidence 1 shifted right by dx, so their
 * IoU is (40 - dx) / (40 + dx): dx 24 gives 0.25, dx 20 gives 1/3. The eq.5 cost of dx 24 is
 * well under the ceiling, so eq.12 alone matches it; the rule decides.
 */
static int32_t overlap_match(uint32_t mode, float min_iou, float lost, float dx)
{
    static int32_t out[B_T];
    gentrack_config c = cfg_bench(mode, 1, 64);
    uint8_t *mem;
    gentrack_tracker *st;
    gentrack_counters ctr;
    c.min_match_iou = min_iou;
    st = open_tracker(&c, &mem);
    put_track_exact(st, 0, mkbox(300.0f, 240.0f, 40.0f, 100.0f), 0.0f);
    st->tracks.lost[0] = lost;
    st->tracks.n = 1;
    st->next_id = 2u;
    put_det(st, 0, mkbox(300.0f + dx, 240.0f, 40.0f, 100.0f), 1.0f);
    st->dets.n = 1;
    assert_true(gentrack_pair_cost(&c, &st->particles, 0, &st->dets.box[0], 1.0f, 0.0f) < 0.8f * c.cost_ceiling);
    if (mode == GENTRACK_ASSOC_GLOBAL) {
        run_global(st, out, &ctr);
    } else {
        uint8_t *cmem;
        gentrack_tracker *ct = open_tracker(&c, &cmem);
        run_clustered(ct, st, out, &ctr);
        t_free(cmem);
    }
    t_free(mem);
    return out[0];
}

static void test_min_match_iou(void **state)
{
    const uint32_t modes[4] = {GENTRACK_ASSOC_GLOBAL, GENTRACK_ASSOC_CLUSTERED, GENTRACK_ASSOC_AUTO,
                               GENTRACK_ASSOC_REGION};
    const gentrack_box p = mkbox(300.0f, 240.0f, 40.0f, 100.0f), d24 = mkbox(324.0f, 240.0f, 40.0f, 100.0f);
    const float iou24 = gentrack_box_iou(&p, &d24);
    uint32_t m;
    gentrack_config c;
    (void)state;
    assert_true(fabsf(iou24 - 0.25f) < 1e-6f);
    gentrack_config_default(&c);
    assert_true(c.min_match_iou == 0.3f); /* the documented default, SORT's iou_threshold */
    for (m = 0; m < 4; m++) {
        /* seen last frame: IoU 0.25 < 0.3 is no pair, 1/3 is */
        assert_int_equal(overlap_match(modes[m], 0.3f, 0.0f, 24.0f), -1);
        assert_int_equal(overlap_match(modes[m], 0.3f, 0.0f, 20.0f), 0);
        /* at the threshold exactly: a pair (>=); a float above it: none */
        assert_int_equal(overlap_match(modes[m], iou24, 0.0f, 24.0f), 0);
        assert_int_equal(overlap_match(modes[m], nextafterf(iou24, 1.0f), 0.0f, 24.0f), -1);
        /* 0: the paper's mask, eq.12 alone */
        assert_int_equal(overlap_match(modes[m], 0.0f, 0.0f, 24.0f), 0);
        /* a coasting track's prediction drifts: the rule does not hold it */
        assert_int_equal(overlap_match(modes[m], 0.3f, 1.0f, 24.0f), 0);
        assert_int_equal(overlap_match(modes[m], 1.0f, 2.5f, 24.0f), 0);
    }
}

/*
 * Cluster A holds X1 (300, 200) and X2 (300, 300), cluster B holds Y
 * (385, 330); all boxes 40x100. Detection k (340, 245) touches both clusters;
 * k1 (300, 180) only A. X1 prefers k1, X2 prefers k, X1 is k's lowest-cost
 * track in A, and X2 costs less for k than Y does:
 *   shared_top_n = 0 (all valid tracks): X2 is a track whose best is k, so
 *     A's representative cost is C(X2, k) < C(Y, k) = B's: k stays in A and
 *     X1-k1, X2-k are matched, Y is not (the global optimum);
 *   shared_top_n = 1 (mutual lowest cost): k's lowest-cost track in A, X1,
 *     prefers k1, so A has no representative (FLT_MAX) and k goes to B:
 *     X1-k1, Y-k, X2 unmatched.
 * With extra_y, a detection k2 next to Y makes Y prefer k2, so no cluster
 * has a mutual best for k under top_n = 1, and the documented tie rule
 * decides: the lowest plain cost, C(X1, k) in A.
 */
static void topn_scene(topn_bench *b, int extra_y)
{
    gentrack_tracker *st = b->st;
    put_track_exact(st, 0, mkbox(300.0f, 200.0f, 40.0f, 100.0f), 0.0f); /* X1 */
    put_track_exact(st, 1, mkbox(300.0f, 300.0f, 40.0f, 100.0f), 0.0f); /* X2 */
    put_track_exact(st, 2, mkbox(385.0f, 330.0f, 40.0f, 100.0f), 0.0f); /* Y */
    st->tracks.n = 3;
    st->next_id = 4u;
    put_det(st, 0, mkbox(340.0f, 245.0f, 40.0f, 100.0f), 1.0f); /* k */
    put_det(st, 1, mkbox(300.0f, 180.0f, 40.0f, 100.0f), 1.0f); /* k1 */
    st->dets.n = 2;
    if (extra_y) {
        put_det(st, 2, mkbox(390.0f, 335.0f, 40.0f, 100.0f), 1.0f); /* k2 */
        st->dets.n = 3;
    }
    scene_cache(st);
}

static void test_shared_top_n(void **state)
{
    static int32_t mg[B_T], m0[B_T], m1[B_T];
    topn_bench b;
    gentrack_counters ctr;
    uint32_t a, cb;
    (void)state;
    topn_open(&b);

    topn_scene(&b, 0);
    /* the preconditions of the construction, on the costs themselves */
    assert_true(pair_valid(0, 0) && pair_valid(0, 1) && pair_valid(1, 0) && pair_valid(1, 1) && pair_valid(2, 0));
    assert_false(pair_valid(2, 1));
    assert_true(pair_cost(0, 1) < pair_cost(0, 0)); /* X1 prefers k1 */
    assert_true(pair_cost(1, 0) < pair_cost(1, 1)); /* X2 prefers k */
    assert_true(pair_cost(0, 0) < pair_cost(1, 0)); /* X1 is k's best in A */
    assert_true(pair_cost(1, 0) < pair_cost(2, 0)); /* A's top_n=0 representative beats B's */
    assert_true(pair_cost(0, 1) + pair_cost(1, 0) < pair_cost(0, 0) + pair_cost(1, 1));
    assert_true(pair_cost(2, 0) < 0.9 && pair_cost(1, 0) < 0.9);

    run_global(b.st, mg, &ctr);
    run_clustered(b.c0, b.st, m0, &ctr);
    assert_int_equal(b.c0->clusters.n, 2);
    a = b.c0->tracks.cluster[0] - 1u;
    cb = b.c0->tracks.cluster[2] - 1u;
    assert_int_equal(b.c0->tracks.cluster[1] - 1u, a);
    assert_true(a != cb);
    assert_int_equal(b.c0->clusters.det_ncl[0], 2);
    assert_int_equal(b.c0->clusters.det_ncl[1], 1);
    assert_int_equal(ctr.shared_detections, 1);
    assert_int_equal(b.c0->assoc.keep[0], a);
    run_clustered(b.c1, b.st, m1, &ctr);
    assert_int_equal(b.c1->assoc.keep[0], cb);
    print_message("top_n crafted: costs X1-k %.4f X1-k1 %.4f X2-k %.4f X2-k1 %.4f Y-k %.4f; objective global "
                  "%.4f, top_n=0 %.4f, top_n=1 %.4f\n",
                  pair_cost(0, 0), pair_cost(0, 1), pair_cost(1, 0), pair_cost(1, 1), pair_cost(2, 0),
                  objective(b.st, mg), objective(b.st, m0), objective(b.st, m1));
    /* top_n = 0: the global optimum */
    assert_int_equal(m0[0], 1);
    assert_int_equal(m0[1], 0);
    assert_int_equal(m0[2], -1);
    assert_memory_equal(m0, mg, 3 * sizeof(int32_t));
    /* top_n = 1: k moved to B */
    assert_int_equal(m1[0], 1);
    assert_int_equal(m1[1], -1);
    assert_int_equal(m1[2], 0);
    assert_true(objective(b.st, m1) > objective(b.st, mg));

    /* no mutual best anywhere under top_n = 1: the lowest plain cost decides */
    topn_scene(&b, 1);
    assert_true(pair_cost(2, 2) < pair_cost(2, 0)); /* Y prefers k2 */
    assert_true(pair_cost(0, 0) < pair_cost(2, 0)); /* plain cost of k: A's is lower */
    run_clustered(b.c1, b.st, m1, &ctr);
    assert_int_equal(b.c1->clusters.det_ncl[0], 2);
    assert_int_equal(b.c1->assoc.keep[0], b.c1->tracks.cluster[0] - 1u);
    run_clustered(b.c0, b.st, m0, &ctr);
    assert_int_equal(b.c0->assoc.keep[0], b.c0->tracks.cluster[0] - 1u);
    assert_memory_equal(m0, m1, 3 * sizeof(int32_t));
    assert_int_equal(m1[0], 1);
    assert_int_equal(m1[1], 0);
    assert_int_equal(m1[2], 2);

    /* when k's lowest-cost track in a cluster also prefers k (drop k1), the
     * two settings agree: both find the mutual best X1 in A */
    topn_scene(&b, 0);
    b.st->dets.n = 1;
    scene_cache(b.st);
    run_clustered(b.c0, b.st, m0, &ctr);
    run_clustered(b.c1, b.st, m1, &ctr);
    assert_int_equal(b.c0->assoc.keep[0], b.c0->tracks.cluster[0] - 1u);
    assert_int_equal(b.c1->assoc.keep[0], b.c1->tracks.cluster[0] - 1u);
    assert_memory_equal(m0, m1, 3 * sizeof(int32_t));
    assert_int_equal(m0[0], 0);
    run_global(b.st, mg, &ctr);
    assert_memory_equal(m0, mg, 3 * sizeof(int32_t));
    topn_close(&b);
}

/* ---- the detection cap of a region tile ----------------------------------------------------- */

/*
 * Region mode, 2x1 tiles, solver_capacity 4. Tile 0 holds one track A
 * (100, 240) and its detection (confidence 0.7). Tile 1 holds four tracks
 * at u = 330, just right of the tile border x = 320, each with its own
 * detection (confidence 0.9) whose box [310, 350] also touches tile 0. Tile
 * 0 thus receives five detections for one track; the four from tile 1 are
 * not eq.12-valid for A (230 pixels and more away) and stage 3 keeps them in
 * tile 1 anyway. Every cluster holds at most K tracks, and the global
 * assignment matches all five tracks; so must the region mode.
 */
static void test_region_detection_cap(void **state)
{
    static int32_t mg[B_T], mc[B_T];
    gentrack_config g = cfg_bench(GENTRACK_ASSOC_GLOBAL, 0, 64), c = cfg_bench(GENTRACK_ASSOC_REGION, 0, 4);
    uint8_t *gmem, *cmem;
    gentrack_tracker *st, *ct;
    gentrack_counters ctr;
    uint32_t i, t;
    (void)state;
    c.region_cols = 2;
    c.region_rows = 1;
    st = open_tracker(&g, &gmem);
    ct = open_tracker(&c, &cmem);
    put_track_exact(st, 0, mkbox(100.0f, 240.0f, 40.0f, 100.0f), 0.0f);
    put_det(st, 0, mkbox(100.0f, 240.0f, 40.0f, 100.0f), 0.7f);
    for (i = 0; i < 4; i++) {
        put_track_exact(st, 1u + i, mkbox(330.0f, 60.0f + 120.0f * (float)i, 40.0f, 100.0f), 0.0f);
        put_det(st, 1u + i, mkbox(330.0f, 60.0f + 120.0f * (float)i, 40.0f, 100.0f), 0.9f);
    }
    st->tracks.n = 5;
    st->next_id = 6u;
    st->dets.n = 5;
    scene_cache(st);
    for (i = 1; i < 5; i++)
        assert_false(pair_valid(0, i));
    run_global(st, mg, &ctr);
    for (t = 0; t < 5; t++)
        assert_int_equal(mg[t], (int32_t)t);
    run_clustered(ct, st, mc, &ctr);
    assert_int_equal(ct->clusters.n, 2);
    print_message("region cap: tile of track A received %u detections, kept %u; solver_overflows %u; "
                  "A matched to %d (global: 0)\n",
                  (unsigned)(ct->clusters.det_off[ct->tracks.cluster[0]] - ct->clusters.det_off[ct->tracks.cluster[0] - 1u]),
                  (unsigned)ct->clusters.det_n[ct->tracks.cluster[0] - 1u], (unsigned)ctr.solver_overflows,
                  (int)mc[0]);
    for (t = 1; t < 5; t++)
        assert_int_equal(mc[t], (int32_t)t);
    /* the lone track of an uncrowded tile keeps its only valid detection */
    assert_int_equal(mc[0], 0);
    t_free(gmem);
    t_free(cmem);
}

int main(void)


{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_equality_separable, teardown),
        cmocka_unit_test_teardown(test_gap_random, teardown),
        cmocka_unit_test_teardown(test_gap_shared, teardown),
        cmocka_unit_test_teardown(test_gap_crowd, teardown),
        cmocka_unit_test_teardown(test_counters, teardown),
        cmocka_unit_test_teardown(test_memory, teardown),
        cmocka_unit_test_teardown(test_edge_empty, teardown),
        cmocka_unit_test_teardown(test_det_clusters_match_grid_scan, teardown),
        cmocka_unit_test_teardown(test_edge_giant_cluster, teardown),
        cmocka_unit_test_teardown(test_edge_all_shared, teardown),
        cmocka_unit_test_teardown(test_edge_outside_clusters, teardown),
        cmocka_unit_test_teardown(test_edge_border, teardown),
        cmocka_unit_test_teardown(test_edge_wholly_outside, teardown),
        cmocka_unit_test_teardown(test_edge_coarse_cells, teardown),
        cmocka_unit_test_teardown(test_shared_top_n, teardown),
        cmocka_unit_test_teardown(test_min_match_iou, teardown),
        cmocka_unit_test_teardown(test_region_detection_cap, teardown),
    };
    detect_valgrind();
    if (g_valgrind)
        print_message("under valgrind: the scene loops run 1/%u of their scenes, statistical bounds are "
                      "not asserted\n", VG_DIV);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
