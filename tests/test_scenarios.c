/* End-to-end scenarios through the public API only, on scenes from
 * scene.{h,c}: id consistency over crossings and occlusions, the track
 * lifecycle and its events, input validation and capacities, determinism,
 * independence of trackers, reset, the appearance callback contract, and a
 * busy random scene. Every step is followed by gentrack_check() and by a
 * validation of the result against its input and against an event ledger
 * (see tb_step). Seeds are fixed. */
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

#include "gentrack/gentrack.h"
#include "scene.h"

/* ---- allocations ------------------------------------------------------------ */

/* Test allocations are registered, so the teardown frees them when an
 * assertion leaves a test early (no leak reports after a failure). */

/* ---- tracker harness ------------------------------------------------------- */

#define LEDGER_IDS 8192u

typedef struct ranked {
    float conf;
    uint32_t idx;
} ranked;

enum { ID_NONE = 0, ID_LIVE = 1, ID_LOST = 2, ID_REMOVED = 3 };

/* What the events said so far, per track id. */
typedef struct ledger {
    uint8_t state[LEDGER_IDS];
    uint8_t confirmed[LEDGER_IDS];
    uint32_t max_id;
    uint32_t live;
    uint32_t born, confirmed_n, lost, recovered, removed;
    uint32_t first_born;
} ledger;

typedef struct tbox {
    gentrack_config cfg;
    uint8_t *mem;
    size_t size;
    gentrack_tracker *trk;
    ledger *lg;
    uint32_t live_before;       /* live tracks before the current step */
    uint32_t accepted;          /* detections accepted by the current step (computed here) */
    uint32_t steps;
    gentrack_track *prev;       /* the previous step's tracks */
    uint32_t n_prev;
    /* validation scratch */
    uint8_t *kept, *used, *born_now;
    struct ranked *rank;
} tbox;

#define TB_MAX_DETS 1024u

static gentrack_config cfg_small(void)
{
    gentrack_config c = t_config(32, 64, 640, 480);
    c.solver_capacity = 64;
    return c;
}

/* The coast limit in frames (documented: max_coast_s at frame_rate, rounded
 * up), and setting it from a frame count. */
static uint32_t coast_frames(const gentrack_config *c)
{
    return (uint32_t)ceilf(c->max_coast_s * c->frame_rate - 1e-3f);
}

static void set_coast_frames(gentrack_config *c, uint32_t n)
{
    c->max_coast_s = (float)n / c->frame_rate;
    if (c->report_coast_s > c->max_coast_s)
        c->report_coast_s = c->max_coast_s;
}

static gentrack_config cfg_hd(void)
{
    gentrack_config c;
    gentrack_config_default(&c);
    c.max_targets = 64;
    c.max_detections = 160;
    c.solver_capacity = 64;
    return c;
}

/* A matched track's box: the detection's (the paper, and a track's first or
 * second match), or with the velocity filter the prediction moved by
 * filter_gain_x of the way to the detection, coordinate by coordinate
 * (centre and size; the filter keeps no size velocity). */
static void check_matched_box(const gentrack_config *cfg, const gentrack_track *k, const gentrack_track *o,
                              const gentrack_detection *d, double steps)
{
    const double dc[4] = {d->x + 0.5 * d->w, d->y + 0.5 * d->h, d->w, d->h};
    const double kc[4] = {k->x + 0.5 * k->w, k->y + 0.5 * k->h, k->w, k->h};
    int c;
    if (cfg->velocity_model == GENTRACK_VELOCITY_REGRESSION || !o || k->hits <= 2) {
        for (c = 0; c < 4; c++)
            assert_true(fabs(kc[c] - dc[c]) <= 1e-3 * (fabs(dc[c]) + d->w + d->h));
    } else {
        /* the prediction: last frame's box carried by its velocity over the
         * step's nominal frames (dt_s x frame_rate: 1 for consecutive labels) */
        const double pc[4] = {o->x + 0.5 * o->w + o->vx * steps, o->y + 0.5 * o->h + o->vy * steps, o->w, o->h};
        for (c = 0; c < 4; c++) {
            const double want = pc[c] + cfg->filter_gain_x * (dc[c] - pc[c]);
            assert_true(fabs(kc[c] - want) <= 1e-3 * (fabs(dc[c]) + d->w + d->h));
        }
    }
}

static void tb_open(tbox *tb, const gentrack_config *cfg)
{
    memset(tb, 0, sizeof(*tb));
    tb->cfg = *cfg;
    /* the scenes' scores are probabilities, some out of range to test the
     * clamp: with the auto scale (score_scale 0) the first of those would
     * start a running quantile, which test_scores.c tests on its own */
    if (tb->cfg.score_scale == 0.0f)
        tb->cfg.score_scale = 1.0f;
    cfg = &tb->cfg;
    tb->size = gentrack_mem_size(cfg);
    assert_true(tb->size > 0);
    /* zeroed: whole-arena comparisons read only defined bytes */
    tb->mem = t_calloc(tb->size);
    assert_int_equal(gentrack_init(&tb->trk, cfg, tb->mem, tb->size), GENTRACK_OK);
    assert_int_equal(gentrack_check(tb->trk), GENTRACK_OK);
    tb->lg = t_calloc(sizeof(*tb->lg));
    tb->prev = t_calloc(cfg->max_targets * sizeof(gentrack_track));
    tb->kept = t_calloc(TB_MAX_DETS);
    tb->used = t_calloc(TB_MAX_DETS);
    tb->born_now = t_calloc(LEDGER_IDS);
    tb->rank = t_calloc(TB_MAX_DETS * sizeof(*tb->rank));
}

static void tb_close(tbox *tb)
{
    t_free(tb->mem);
    t_free(tb->lg);
    t_free(tb->prev);
    t_free(tb->kept);
    t_free(tb->used);
    t_free(tb->born_now);
    t_free(tb->rank);
    memset(tb, 0, sizeof(*tb));
}

static void tb_forget(tbox *tb)
{
    memset(tb->lg, 0, sizeof(*tb->lg));
    tb->n_prev = 0;
    tb->live_before = 0;
    tb->steps = 0;
}

static float clamp01(float c)
{
    return c < 0.0f ? 0.0f : (c > 1.0f ? 1.0f : c);
}

/* The documented validity rule: finite, positive size up to
 * GENTRACK_MAX_BOX_SIDE, confidence not NaN, and a centre that does not
 * overflow. */
static int det_valid(const gentrack_detection *d)
{
    const float u = d->x + d->w * 0.5f, v = d->y + d->h * 0.5f;
    return isfinite(d->x) && isfinite(d->y) && isfinite(d->w) && isfinite(d->h) && d->w > 0.0f &&
           d->h > 0.0f && d->w <= GENTRACK_MAX_BOX_SIDE && d->h <= GENTRACK_MAX_BOX_SIDE &&
           !isnan(d->confidence) && isfinite(u) && isfinite(v);
}


static int ranked_cmp(const void *a, const void *b)
{
    const ranked *x = a, *y = b;
    if (x->conf != y->conf)
        return x->conf > y->conf ? -1 : 1;
    return x->idx < y->idx ? -1 : (x->idx > y->idx ? 1 : 0);
}

/* kept[i] = 1 for the detections the tracker must keep: valid ones, the
 * max_detections highest scores (the scores rank, not the confidences they
 * clamp to). Returns how many. */
static uint32_t expected_kept(const tbox *tb, const gentrack_detection *dets, uint32_t n, uint8_t *kept,
                              uint32_t *n_valid)
{
    ranked *r = tb->rank;
    uint32_t i, nv = 0, nk;
    assert_true(n <= TB_MAX_DETS);
    for (i = 0; i < n; i++) {
        kept[i] = 0;
        if (det_valid(&dets[i])) {
            r[nv].conf = dets[i].confidence;
            r[nv].idx = i;
            nv++;
        }
    }
    qsort(r, nv, sizeof(*r), ranked_cmp);
    nk = nv < tb->cfg.max_detections ? nv : tb->cfg.max_detections;
    for (i = 0; i < nk; i++)
        kept[r[i].idx] = 1;
    *n_valid = nv;
    return nk;
}

static void ledger_apply(tbox *tb, const gentrack_result *res, uint8_t *born_now)
{
    ledger *lg = tb->lg;
    uint32_t e;
    for (e = 0; e < res->n_events; e++) {
        const uint32_t id = res->events[e].id;
        assert_true(id > 0 && id < LEDGER_IDS);
        switch (res->events[e].kind) {
        case GENTRACK_EVENT_BORN:
            /* ids are new and monotonic */
            assert_int_equal(lg->state[id], ID_NONE);
            assert_true(id > lg->max_id);
            lg->max_id = id;
            lg->state[id] = ID_LIVE;
            lg->live++;
            lg->born++;
            if (lg->first_born == 0)
                lg->first_born = id;
            born_now[id] = 1;
            break;
        case GENTRACK_EVENT_CONFIRMED:
            assert_int_equal(lg->state[id], ID_LIVE);
            assert_int_equal(lg->confirmed[id], 0);
            lg->confirmed[id] = 1;
            lg->confirmed_n++;
            break;
        case GENTRACK_EVENT_LOST:
            assert_int_equal(lg->state[id], ID_LIVE);
            assert_int_equal(lg->confirmed[id], 1);
            lg->state[id] = ID_LOST;
            lg->lost++;
            break;
        case GENTRACK_EVENT_RECOVERED:
            /* only a lost track recovers */
            assert_int_equal(lg->state[id], ID_LOST);
            lg->state[id] = ID_LIVE;
            lg->recovered++;
            break;
        case GENTRACK_EVENT_REMOVED:
            assert_true(lg->state[id] == ID_LIVE || lg->state[id] == ID_LOST);
            lg->state[id] = ID_REMOVED;
            lg->live--;
            lg->removed++;
            break;
        default:
            fail_msg("unknown event kind %u", (unsigned)res->events[e].kind);
        }
    }
}

static const gentrack_track *find_prev(const tbox *tb, uint32_t id)
{
    uint32_t t;
    for (t = 0; t < tb->n_prev; t++)
        if (tb->prev[t].id == id)
            return &tb->prev[t];
    return NULL;
}

/* Everything a result must satisfy, whatever the scene. */
static void validate(tbox *tb, const gentrack_detection *dets, uint32_t n, uint32_t frame,
                     const gentrack_result *res)
{
    const gentrack_config *cfg = &tb->cfg;
    const ledger *lg = tb->lg;
    uint8_t *kept = tb->kept, *used = tb->used, *born_now = tb->born_now;
    uint32_t nv, nk, t, n_new = 0, candidates = 0, i;

    assert_true(n <= TB_MAX_DETS);
    memset(used, 0, n);
    nk = expected_kept(tb, dets, n, kept, &nv);
    tb->accepted = nk;
    assert_int_equal(res->frame, frame);
    assert_int_equal(res->counters.detections_in, n);
    assert_int_equal(res->counters.detections_rejected, n - nv);
    assert_int_equal(res->counters.detections_dropped, nv - nk);
    assert_int_equal(res->counters.events_dropped, 0);
    assert_true(res->n_tracks <= cfg->max_targets);
    assert_true(res->n_tracks == 0 || res->tracks != NULL);
    assert_true(res->n_events == 0 || res->events != NULL);

    /* counters that follow from the sizes */
    {
        const gentrack_counters *c = &res->counters;
        const uint32_t T = tb->live_before, K = cfg->solver_capacity;
        assert_true(c->mask_tests <= T * nk);
        assert_true(c->largest_problem <= (T > nk ? T : nk));
        if (cfg->assoc_mode == GENTRACK_ASSOC_GLOBAL) {
            /* one masked problem: the solver is sized for every track and detection */
            assert_int_equal(c->solver_overflows, 0);
            assert_int_equal(c->clusters, 0);
            assert_int_equal(res->n_clusters, 0);
        } else {
            assert_true(c->largest_problem <= K);
            assert_int_equal(res->n_clusters, c->clusters);
            assert_true(c->clusters <= T);
        }
        assert_true(c->appearance_failures <= c->appearance_calls);
        assert_true(c->appearance_calls <= cfg->pso_iterations + 2);
        if (T == 0 || nk == 0)
            assert_int_equal(c->problems, 0);
    }

    ledger_apply(tb, res, born_now);
    assert_int_equal(res->n_tracks, lg->live);

    for (t = 0; t < res->n_tracks; t++) {
        const gentrack_track *k = &res->tracks[t];
        assert_true(k->id > 0 && k->id < LEDGER_IDS);
        if (t > 0)
            assert_true(k->id > res->tracks[t - 1].id); /* ordered by id */
        assert_true(lg->state[k->id] == ID_LIVE || lg->state[k->id] == ID_LOST);
        assert_int_equal(k->confirmed, lg->confirmed[k->id]);
        assert_true(isfinite(k->x) && isfinite(k->y) && k->w > 0.0f && k->h > 0.0f);
        assert_true(isfinite(k->w) && isfinite(k->h));
        assert_true(isfinite(k->vx) && isfinite(k->vy) && isfinite(k->vw) && isfinite(k->vh));
        assert_true(k->penalty >= 0.0f && k->penalty <= 1.0f);
        assert_true(k->age >= 0.0f && k->age <= (float)ceil(cfg->weak_max_age_s * cfg->frame_rate));
        assert_true(k->hits >= 1);
        assert_int_equal(k->reserved_, 0);
        /* weak tracks: reported while the penalty is below report_penalty or
         * for report_coast_s at frame_rate (rounded down) */
        assert_int_equal(k->reported,
                         k->confirmed && (k->kind != GENTRACK_TRACK_WEAK || k->penalty < cfg->report_penalty ||
                                          (double)k->unmatched <=
                                              floor((double)cfg->report_coast_s * cfg->frame_rate + 1e-3)));
        switch (k->kind) {
        case GENTRACK_TRACK_NEW:
            assert_int_equal(born_now[k->id], 1);
            assert_int_equal(k->hits, 1);
            n_new++;
            break;
        case GENTRACK_TRACK_STRONG:
            assert_int_equal(born_now[k->id], 0);
            assert_int_equal(lg->state[k->id], ID_LIVE);
            break;
        case GENTRACK_TRACK_WEAK:
            assert_int_equal(lg->state[k->id], ID_LOST);
            assert_int_equal(k->confirmed, 1); /* tentative tracks never coast */
            break;
        default:
            fail_msg("track %u has kind %u", (unsigned)k->id, (unsigned)k->kind);
        }
        /* velocities are clamped to +-vmax x size per frame */
        assert_true(fabsf(k->vx) <= cfg->max_speed / cfg->frame_rate * k->w * 1.0001f && fabsf(k->vw) <= cfg->max_speed / cfg->frame_rate * k->w * 1.0001f);
        assert_true(fabsf(k->vy) <= cfg->max_speed / cfg->frame_rate * k->h * 1.0001f && fabsf(k->vh) <= cfg->max_speed / cfg->frame_rate * k->h * 1.0001f);
        if (k->kind == GENTRACK_TRACK_WEAK) {
            const gentrack_track *o = find_prev(tb, k->id);
            assert_int_equal(k->det_index, -1);
            assert_true(k->unmatched >= 1 && k->unmatched < coast_frames(cfg));
            /* it coasted from the previous frame, keeping its size */
            assert_non_null(o);
            assert_int_equal(k->unmatched, o->unmatched + 1);
            assert_true(k->w == o->w && k->h == o->h);
            assert_int_equal(k->hits, o->hits);
            assert_true(k->confidence == o->confidence);
            assert_int_equal(k->class_id, o->class_id);
        } else {
            const gentrack_detection *d;
            assert_true(k->det_index >= 0 && (uint32_t)k->det_index < n);
            d = &dets[k->det_index];
            /* matched only to kept detections, at most one track each */
            assert_int_equal(kept[k->det_index], 1);
            assert_int_equal(used[k->det_index], 0);
            used[k->det_index] = 1;
            assert_int_equal(k->unmatched, 0);
            assert_true(k->penalty == 0.0f && k->age == 0.0f); /* a match resets both */
            assert_true(k->confidence == clamp01(d->confidence));
            assert_int_equal(k->class_id, d->class_id);
            check_matched_box(cfg, k, find_prev(tb, k->id), d, (double)res->dt_s * cfg->frame_rate);
            if (k->kind == GENTRACK_TRACK_NEW) {
                assert_true(clamp01(d->confidence) >= cfg->birth_confidence);
                assert_null(find_prev(tb, k->id));
            } else {
                /* eq.12: only pairs whose predicted centre lies within
                 * lambda_D detection diagonals are matched */
                const gentrack_track *o = find_prev(tb, k->id);
                double pu, pv, du, dv, r;
                assert_non_null(o);
                assert_int_equal(k->hits, o->hits + 1);
                pu = (double)o->x + 0.5 * o->w + o->vx;
                pv = (double)o->y + 0.5 * o->h + o->vy;
                du = (double)d->x + 0.5 * d->w - pu;
                dv = (double)d->y + 0.5 * d->h - pv;
                r = cfg->pair_radius * sqrt((double)d->w * d->w + (double)d->h * d->h);
                assert_true(sqrt(du * du + dv * dv) <= r * 1.0001 + 1e-3);
            }
        }
    }
    memcpy(tb->prev, res->tracks, res->n_tracks * sizeof(gentrack_track));
    tb->n_prev = res->n_tracks;
    /* every kept, unmatched detection at or above birth_confidence started a
     * track, or its birth was refused for capacity */
    for (i = 0; i < n; i++)
        if (kept[i] && !used[i] && clamp01(dets[i].confidence) >= cfg->birth_confidence)
            candidates++;
    for (t = 0; t < res->n_tracks; t++)
        if (res->tracks[t].kind == GENTRACK_TRACK_NEW)
            candidates++; /* they were unmatched candidates too */
    assert_int_equal(candidates, n_new + res->counters.births_refused);
    if (res->counters.births_refused > 0)
        assert_int_equal(res->n_tracks, cfg->max_targets);
    for (i = 0; i < res->n_events; i++)
        born_now[res->events[i].id] = 0;
}

/* One checked step. */
/* The previous result's tracks as the step saw them after its camera
 * motion (the estimate from the boxes, on by default, or none): each box
 * mapped as the library maps it (centre by the affine, sides by the lengths
 * it gives the image axes, velocity by its linear part), so the checks
 * below predict from where the step started. */
static void map_previous(tbox *tb, const gentrack_camera_report *cam)
{
    const float *m = cam->motion.m;
    uint32_t t;
    if (cam->motion.kind == GENTRACK_CAMERA_NONE)
        return;
    assert_int_equal(cam->motion.kind, GENTRACK_CAMERA_AFFINE);
    for (t = 0; t < tb->n_prev; t++) {
        gentrack_track *o = &tb->prev[t];
        const float u = o->x + 0.5f * o->w, v = o->y + 0.5f * o->h;
        const float sx = sqrtf(m[0] * m[0] + m[3] * m[3]), sy = sqrtf(m[1] * m[1] + m[4] * m[4]);
        const float nu = m[0] * u + m[1] * v + m[2], nv = m[3] * u + m[4] * v + m[5];
        const float vx = m[0] * o->vx + m[1] * o->vy, vy = m[3] * o->vx + m[4] * o->vy;
        o->w *= sx;
        o->h *= sy;
        o->x = nu - 0.5f * o->w;
        o->y = nv - 0.5f * o->h;
        o->vx = vx;
        o->vy = vy;
        o->vw *= sx;
        o->vh *= sy;
    }
}

static void tb_step(tbox *tb, const gentrack_detection *dets, uint32_t n, uint32_t frame, gentrack_result *res)
{
    gentrack_status st;
    tb->live_before = tb->lg->live;
    st = gentrack_step(tb->trk, dets, n, frame, res);
    if (st != GENTRACK_OK)
        fail_msg("frame %u: gentrack_step returned %d (%s)", (unsigned)frame, (int)st, gentrack_strerror(st));
    assert_int_equal(gentrack_check(tb->trk), GENTRACK_OK);
    map_previous(tb, &res->camera);
    validate(tb, dets, n, frame, res);
    tb->steps++;
}

static const gentrack_track *find_track(const gentrack_result *r, uint32_t id)
{
    uint32_t t;
    for (t = 0; t < r->n_tracks; t++)
        if (r->tracks[t].id == id)
            return &r->tracks[t];
    return NULL;
}

static int has_event(const gentrack_result *r, uint32_t id, uint32_t kind)
{
    uint32_t e;
    for (e = 0; e < r->n_events; e++)
        if (r->events[e].id == id && r->events[e].kind == kind)
            return 1;
    return 0;
}

static uint32_t count_events(const gentrack_result *r, uint32_t kind)
{
    uint32_t e, c = 0;
    for (e = 0; e < r->n_events; e++)
        c += r->events[e].kind == kind;
    return c;
}

/* bit-identical results */
static void assert_same_result(const gentrack_result *a, const gentrack_result *b)
{
    assert_int_equal(a->frame, b->frame);
    assert_int_equal(a->n_tracks, b->n_tracks);
    assert_int_equal(a->n_events, b->n_events);
    if (a->n_tracks)
        assert_memory_equal(a->tracks, b->tracks, a->n_tracks * sizeof(gentrack_track));
    if (a->n_events)
        assert_memory_equal(a->events, b->events, a->n_events * sizeof(gentrack_event));
    assert_memory_equal(&a->counters, &b->counters, sizeof(a->counters));
}

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const uint8_t *b = p;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= b[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

static uint64_t result_hash(const gentrack_result *r)
{
    uint64_t h = 0xcbf29ce484222325ull;
    h = fnv(h, &r->frame, sizeof(r->frame));
    h = fnv(h, &r->n_tracks, sizeof(r->n_tracks));
    h = fnv(h, &r->n_events, sizeof(r->n_events));
    h = fnv(h, r->tracks, r->n_tracks * sizeof(gentrack_track));
    h = fnv(h, r->events, r->n_events * sizeof(gentrack_event));
    return fnv(h, &r->counters, sizeof(r->counters));
}

/* Runs frames [f0, f1) of a scene; evaluates into ev when not NULL. */
static void run_scene(tbox *tb, const scene *sc, uint32_t f0, uint32_t f1, scene_eval *ev)
{
    gentrack_detection d[SCENE_MAX_DETS];
    scene_truth g[SCENE_MAX_TARGETS];
    gentrack_result res;
    uint32_t f, nd, ng;
    for (f = f0; f < f1; f++) {
        scene_frame(sc, f, d, &nd, g, &ng);
        tb_step(tb, d, nd, f, &res);
        if (ev)
            scene_eval_frame(ev, g, ng, &res);
    }
}

static scene_params params_640(void)
{
    scene_params p;
    scene_params_default(&p);
    return p;
}

static scene_params params_hd(void)
{
    scene_params p;
    scene_params_default(&p);
    p.width = 1920;
    p.height = 1080;
    return p;
}

/* ---- the scene generator itself -------------------------------------------- */

static void test_scene_generator(void **state)
{
    scene_params p = params_640();
    scene sc;
    gentrack_detection d1[SCENE_MAX_DETS], d2[SCENE_MAX_DETS];
    scene_truth g[SCENE_MAX_TARGETS];
    uint32_t n1, n2, ng, f, id, occluded = 0;
    gentrack_rect b;
    (void)state;

    p.noise_px = 0.0f;
    scene_init(&sc, 5, &p);
    id = scene_add(&sc, 60.0f, 240.0f, 4.0f, 0.0f, 0.0f, 0, SCENE_FOREVER);
    assert_int_equal(id, 1);
    assert_true(scene_add_occluder(&sc, 178.0f, 100.0f, 20.0f, 280.0f)); /* 5 frames */
    for (f = 0; f < 60; f++) {
        scene_frame(&sc, f, d1, &n1, g, &ng);
        scene_frame(&sc, f, d2, &n2, NULL, NULL); /* pure function of the frame */
        assert_int_equal(n1, n2);
        assert_memory_equal(d1, d2, n1 * sizeof(d1[0]));
        assert_int_equal(ng, 1);
        assert_true(scene_box(&sc, id, f, &b));
        assert_true(fabs(g[0].x - (60.0 + 4.0 * f - 20.0)) < 1e-3);
        assert_true(fabsf(g[0].x - b.x) < 1e-3f);
        occluded += g[0].occluded;
        assert_int_equal(g[0].occluded, f >= 30 && f < 35);
        assert_int_equal(n1, g[0].occluded ? 0u : 1u);
        if (!g[0].occluded) {
            assert_int_equal(g[0].det, 0);
            assert_true(fabsf(d1[0].x - g[0].x) < 1e-3f && fabsf(d1[0].w - 40.0f) < 1e-3f);
            assert_true(d1[0].confidence >= 0.6f && d1[0].confidence <= 0.95f);
        }
    }
    assert_int_equal(occluded, 5);
    /* a turning walker keeps its speed */
    scene_init(&sc, 5, &p);
    id = scene_add(&sc, 320.0f, 240.0f, 3.0f, 0.0f, 0.02f, 0, SCENE_FOREVER);
    for (f = 0; f < 50; f++) {
        gentrack_rect a, c;
        double step;
        assert_true(scene_box(&sc, id, f, &a));
        assert_true(scene_box(&sc, id, f + 1, &c));
        step = hypot(c.x - a.x, c.y - a.y);
        assert_true(fabs(step - 3.0) < 0.01);
    }
    assert_true(scene_box(&sc, id, 50, &b) && b.y + 50.0f > 240.0f + 10.0f); /* it turned */
}

/* ---- crossing ---------------------------------------------------------------- */

typedef struct crossing {
    uint32_t switches;          /* IoU-matched id changes of the two walkers */
    uint32_t det_switches;      /* association-level changes (scene_eval det_switches) */
    int kept;                   /* distinct ids, the same before and after the crossing */
} crossing;

/* Two walkers cross head-on, one 12 px above the other, at 3 and 3.2
 * px/frame; they meet near frame 84. */
static crossing run_crossing(uint64_t seed, float p_miss, float noise, float mutual)
{
    scene_params p = params_640();
    gentrack_config cfg = cfg_small();
    scene sc;
    scene_eval ev;
    tbox tb;
    crossing out;
    uint32_t a, b, before_a, before_b;

    p.p_miss = p_miss;
    p.noise_px = noise;
    p.mutual_occlusion = mutual;
    scene_init(&sc, seed, &p);
    a = scene_add(&sc, 60.0f, 240.0f, 3.0f, 0.0f, 0.0f, 0, SCENE_FOREVER);
    b = scene_add(&sc, 580.0f, 252.0f, -3.2f, 0.0f, 0.0f, 0, SCENE_FOREVER);
    tb_open(&tb, &cfg);
    scene_eval_init(&ev, 0.3, 1);
    run_scene(&tb, &sc, 0, 40, &ev);
    before_a = ev.last_track[a];
    before_b = ev.last_track[b];
    assert_true(before_a != 0 && before_b != 0);
    run_scene(&tb, &sc, 40, 150, &ev);
    out.kept = before_a != before_b && ev.last_track[a] == before_a && ev.last_track[b] == before_b;
    out.switches = ev.switches;
    out.det_switches = ev.det_switches;
    tb_close(&tb);
    return out;
}

static void test_crossing_keeps_ids(void **state)
{
    uint64_t seed;
    (void)state;
    /* 2 px noise, with and without 10% misses. Measured over seeds 1-30:
     * no IoU-level switch and no lasting swap in either; the association
     * itself never changes without misses, and with misses it made 4
     * one-frame changes in 3 of 30 runs (none in seeds 1-6). */
    for (seed = 1; seed <= 6; seed++) {
        crossing c = run_crossing(seed, 0.0f, 2.0f, 0.0f);
        assert_int_equal(c.switches, 0);
        assert_int_equal(c.det_switches, 0);
        assert_true(c.kept);
        c = run_crossing(seed, 0.1f, 2.0f, 0.0f);
        assert_int_equal(c.switches, 0);
        assert_int_equal(c.det_switches, 0);
        assert_true(c.kept);
    }
}

/* With 4 px noise the two boxes are ambiguous for a frame or two (the 12 px
 * vertical offset is 3 sigma), and the tracks sometimes swap for good: the
 * velocity regression adopts the wrong walker. Measured over seeds 1-20:
 * lasting swaps in 5 runs, association changes in 9 (seeds 1-30: 6 and
 * 11). The bounds catch a regression, not a flake. */
static void test_crossing_noisy_bound(void **state)
{
    uint64_t seed;
    uint32_t swapped = 0, changed = 0;
    (void)state;
    for (seed = 1; seed <= 20; seed++) {
        const crossing c = run_crossing(seed, 0.0f, 4.0f, 0.0f);
        swapped += !c.kept;
        changed += c.det_switches > 0;
    }
    print_message("noisy crossing: %u of 20 swapped, %u of 20 changed\n", (unsigned)swapped, (unsigned)changed);
    assert_true(swapped <= 8);
    assert_true(changed <= 13);
}

/* The farther walker is not detected while the nearer one covers it (IoU >
 * 0.3), for about 6 frames. Measured over seeds 1-30: one run (seed 6) has a
 * one-frame swap (the weak track takes the visible walker's detection and
 * gives it back); the ids are the same after the crossing in all 30. */
static void test_crossing_with_mutual_occlusion(void **state)
{
    uint64_t seed;
    uint32_t changes = 0;
    (void)state;
    for (seed = 1; seed <= 8; seed++) {
        const crossing c = run_crossing(seed, 0.0f, 2.0f, 0.3f);
        assert_true(c.kept);
        changes += c.det_switches;
    }
    assert_true(changes <= 4);
}

/* ---- occlusion and coasting ------------------------------------------------ */

/* A walker at 4 px/frame, hidden for frames [30, 30 + k), by a static
 * occluder (use_occluder) or by dropping its detections; a second walker far
 * away keeps the scene busy. Returns the track id matched before the gap and
 * the one matched after it in *after. */
static uint32_t run_gap(uint32_t k, int use_occluder, uint32_t max_coast, float turn, uint32_t *after,
                        tbox *tb_out)
{
    scene_params p = params_640();
    gentrack_config cfg = cfg_small();
    scene sc;
    scene_eval ev;
    gentrack_detection d[SCENE_MAX_DETS];
    scene_truth g[SCENE_MAX_TARGETS];
    gentrack_result res;
    uint32_t id, f, nd, ng, before, hidden = 0;
    tbox tb;

    set_coast_frames(&cfg, max_coast);
    scene_init(&sc, 77 + k, &p);
    id = scene_add(&sc, 60.0f, 200.0f, 4.0f, 0.0f, turn, 0, SCENE_FOREVER);
    (void)scene_add(&sc, 580.0f, 400.0f, -1.0f, -0.5f, 0.0f, 0, SCENE_FOREVER);
    if (use_occluder) /* the centre is inside for exactly k frames */
        assert_true(scene_add_occluder(&sc, 178.0f, 0.0f, 4.0f * (float)k, 330.0f));
    else
        scene_drop(&sc, id, 30, 30 + k);
    tb_open(&tb, &cfg);
    scene_eval_init(&ev, 0.3, 1);
    run_scene(&tb, &sc, 0, 30, &ev);
    before = ev.cur_track[id];
    assert_true(before != 0);
    for (f = 30; f < 30 + k; f++) {
        const gentrack_track *t;
        scene_frame(&sc, f, d, &nd, g, &ng);
        assert_true(g[0].id == id && g[0].occluded);
        hidden++;
        tb_step(&tb, d, nd, f, &res);
        scene_eval_frame(&ev, g, ng, &res);
        t = find_track(&res, before);
        if (f - 30 + 1 < max_coast) {
            /* coasting: weak, counting its misses */
            assert_non_null(t);
            assert_int_equal(t->kind, GENTRACK_TRACK_WEAK);
            assert_int_equal(t->unmatched, f - 30 + 1);
            assert_int_equal(has_event(&res, before, GENTRACK_EVENT_LOST), f == 30);
        } else {
            /* the max_coast-th miss removes it */
            assert_null(t);
            assert_int_equal(has_event(&res, before, GENTRACK_EVENT_REMOVED), f - 30 + 1 == max_coast);
        }
        assert_int_equal(count_events(&res, GENTRACK_EVENT_BORN), 0);
    }
    assert_int_equal(hidden, k);
    /* back in view */
    scene_frame(&sc, 30 + k, d, &nd, g, &ng);
    assert_true(g[0].id == id && !g[0].occluded && g[0].detected);
    tb_step(&tb, d, nd, 30 + k, &res);
    scene_eval_frame(&ev, g, ng, &res);
    if (k < max_coast)
        assert_true(has_event(&res, before, GENTRACK_EVENT_RECOVERED));
    run_scene(&tb, &sc, 31 + k, 50 + k, &ev);
    *after = ev.cur_track[id];
    if (tb_out)
        *tb_out = tb;
    else
        tb_close(&tb);
    return before;
}

static void test_occlusion_same_id(void **state)
{
    /* the default max_coast, and a short one */
    const gentrack_config cfg_default = cfg_small();
    const uint32_t coasts[2] = {coast_frames(&cfg_default), 10};
    uint32_t c;
    (void)state;
    for (c = 0; c < 2; c++) {
        const uint32_t mc = coasts[c];
        const uint32_t ks[3] = {5, 15, mc - 1};
        uint32_t i;
        for (i = 0; i < 3; i++) {
            uint32_t after, before;
            if (ks[i] >= mc)
                continue;
            before = run_gap(ks[i], 1, mc, 0.0f, &after, NULL);
            assert_int_equal(after, before);
            before = run_gap(ks[i], 0, mc, 0.0f, &after, NULL);
            assert_int_equal(after, before);
        }
    }
}

/* A slowly turning walker behind a short occluder. */
static void test_occlusion_turning_walker(void **state)
{
    uint32_t after, before;
    (void)state;
    const gentrack_config c = cfg_small();
    before = run_gap(5, 0, coast_frames(&c), 0.01f, &after, NULL);
    assert_int_equal(after, before);
}

static void test_gone_too_long_new_id(void **state)
{
    const gentrack_config cfg_default = cfg_small();
    const uint32_t coasts[2] = {coast_frames(&cfg_default), 10};
    uint32_t c;
    (void)state;
    for (c = 0; c < 2; c++) {
        const uint32_t mc = coasts[c];
        const uint32_t ks[2] = {mc, mc + 10};
        uint32_t i;
        for (i = 0; i < 2; i++) {
            tbox tb;
            uint32_t after, before = run_gap(ks[i], 0, mc, 0.0f, &after, &tb);
            assert_true(after != 0);
            assert_true(after > before); /* new, and ids are never reused */
            assert_int_equal(tb.lg->state[before], ID_REMOVED);
            tb_close(&tb);
        }
    }
}

/*
 * A walker's own detection turns weak for one frame (confidence 0.05: the
 * person half hidden) just as somebody steps out beside it, detected at
 * 0.78 (below birth_confidence) 26 px to its left, IoU 0.21 with its
 * prediction. eq.5's confidence term prices the walker's own detection out
 * and leaves the stranger's under the ceiling: without min_match_iou the
 * track jumps onto the stranger (an identity switch, MOT17-04's worst); with
 * it the track coasts one frame and takes its own person back.
 */
static void run_weak_own_detection(float min_iou, int32_t *took, int32_t *next)
{
    gentrack_config cfg = cfg_small();
    gentrack_detection d[2];
    gentrack_result res;
    const gentrack_track *k;
    uint32_t f, id;
    tbox tb;
    cfg.min_match_iou = min_iou;
    tb_open(&tb, &cfg);
    memset(d, 0, sizeof(d));
    for (f = 1; f <= 20; f++) {
        d[0].x = 280.0f + 2.0f * (float)f;
        d[0].y = 190.0f;
        d[0].w = 40.0f;
        d[0].h = 100.0f;
        d[0].confidence = 0.9f;
        tb_step(&tb, d, 1, f, &res);
    }
    assert_int_equal(res.n_tracks, 1);
    id = res.tracks[0].id;
    /* frame 21: its own detection where it is heading, weak; the stranger's
     * to the left */
    d[0].x = 280.0f + 2.0f * 21.0f;
    d[0].confidence = 0.05f;
    d[1] = d[0];
    d[1].x -= 26.0f;
    d[1].confidence = 0.78f;
    tb_step(&tb, d, 2, 21, &res);
    k = find_track(&res, id);
    assert_non_null(k);
    *took = k->det_index;
    /* frame 22: both detected well */
    d[0].x += 2.0f;
    d[0].confidence = 0.9f;
    d[1].confidence = 0.9f;
    tb_step(&tb, d, 2, 22, &res);
    k = find_track(&res, id);
    *next = k ? k->det_index : -2;
    tb_close(&tb);
}

static void test_weak_own_detection(void **state)
{
    int32_t took, next;
    (void)state;
    run_weak_own_detection(0.3f, &took, &next);
    assert_int_equal(took, -1); /* coasted */
    assert_int_equal(next, 0);  /* its own person again */
    run_weak_own_detection(0.0f, &took, &next);
    assert_int_equal(took, 1); /* eq.5 alone: the stranger */
}

/* ---- entering and leaving ----------------------------------------------------- */

static void test_enter_leave_events(void **state)
{
    scene_params p = params_640();
    gentrack_config cfg = cfg_small();
    scene sc;
    scene_eval ev;
    gentrack_detection d[SCENE_MAX_DETS];
    scene_truth g[SCENE_MAX_TARGETS];
    gentrack_result res;
    uint32_t ids[3], track_of[3] = {0, 0, 0}, removed_at[3] = {0, 0, 0}, left_at[3] = {0, 0, 0};
    uint32_t birthable_at[3] = {0, 0, 0}, born_at[64];
    uint8_t birthable[3] = {0, 0, 0};
    memset(born_at, 0xff, sizeof(born_at));
    uint32_t f, nd, ng, i, e, last_frame;
    tbox tb;
    (void)state;

    scene_init(&sc, 3, &p);
    ids[0] = scene_add(&sc, 0.5f, 150.0f, 5.0f, 0.0f, 0.0f, 5, SCENE_FOREVER);    /* left, leaves ~133 */
    ids[1] = scene_add(&sc, 639.5f, 330.0f, -6.0f, 0.0f, 0.0f, 20, SCENE_FOREVER); /* right, ~127 */
    ids[2] = scene_add(&sc, 320.0f, 0.5f, 0.5f, 4.0f, 0.0f, 40, SCENE_FOREVER);    /* top, ~160 */
    tb_open(&tb, &cfg);
    scene_eval_init(&ev, 0.3, 0);
    last_frame = 0;
    for (f = 0; f < 400; f++) {
        uint8_t present[3] = {0, 0, 0};
        scene_frame(&sc, f, d, &nd, g, &ng);
        tb_step(&tb, d, nd, f, &res);
        scene_eval_frame(&ev, g, ng, &res);
        for (e = 0; e < res.n_events; e++)
            if (res.events[e].kind == GENTRACK_EVENT_BORN) {
                assert_true(res.events[e].id < 64);
                born_at[res.events[e].id] = f;
            }
        for (i = 0; i < ng; i++) {
            const uint32_t k = g[i].id - 1;
            present[k] = 1;
            if (!birthable[k] && g[i].det >= 0 && d[g[i].det].confidence >= cfg.birth_confidence) {
                birthable[k] = 1;
                birthable_at[k] = f;
            }
        }
        for (i = 0; i < 3; i++) {
            const uint32_t m = ev.cur_track[ids[i]];
            if (present[i] && track_of[i] == 0 && m != 0) {
                /* the first track on a target was born on the first frame
                 * its detection could start one */
                track_of[i] = m;
                assert_true(birthable[i]);
                assert_int_equal(born_at[m], birthable_at[i]);
            }
            if (present[i])
                left_at[i] = f + 1;
            if (track_of[i] && has_event(&res, track_of[i], GENTRACK_EVENT_REMOVED))
                removed_at[i] = f;
        }
        if (ng > 0)
            last_frame = f;
        if (f > last_frame + coast_frames(&cfg))
            break;
    }
    for (i = 0; i < 3; i++) {
        assert_true(track_of[i] != 0);
        assert_int_equal(ev.switches_of[ids[i]], 0);
        assert_true(removed_at[i] >= left_at[i]);
        /* removed at the max_coast-th miss at the latest */
        assert_true(removed_at[i] <= left_at[i] + coast_frames(&cfg) - 1);
    }
    /* one track per target, all born, confirmed and removed (measured: 3) */
    assert_int_equal(tb.lg->born, 3);
    assert_int_equal(tb.lg->confirmed_n, 3);
    assert_int_equal(tb.lg->removed, 3);
    assert_int_equal(res.n_tracks, 0);
    tb_close(&tb);
}

/* ---- false positives ---------------------------------------------------------- */

static void test_false_positives(void **state)
{
    scene_params p = params_640();
    gentrack_config cfg = cfg_small();
    scene sc;
    gentrack_detection d[SCENE_MAX_DETS + 4];
    scene_truth g[SCENE_MAX_TARGETS];
    gentrack_result res;
    uint32_t f, nd, ng, fp_id = 0;
    tbox tb;
    (void)state;

    /* one walker, and in every frame a false positive below
     * birth_confidence (0.05-0.3), a fixed one just below it, and in frame
     * 60 one far from the walker at exactly birth_confidence (>= starts a
     * track) */
    p.fp_prob = 1.0f;
    p.fp_conf_lo = 0.05f;
    p.fp_conf_hi = 0.3f;
    p.conf_lo = 0.8f; /* the walker's track starts in frame 0 */
    scene_init(&sc, 21, &p);
    (void)scene_add(&sc, 60.0f, 240.0f, 2.0f, 0.0f, 0.0f, 0, SCENE_FOREVER);
    tb_open(&tb, &cfg);
    for (f = 0; f < 100; f++) {
        scene_frame(&sc, f, d, &nd, g, &ng);
        assert_int_equal(nd, 2);
        d[nd].x = 500.0f;
        d[nd].y = 40.0f;
        d[nd].w = 40.0f;
        d[nd].h = 100.0f;
        d[nd].confidence = nextafterf(cfg.birth_confidence, 0.0f);
        d[nd].class_id = 2;
        nd++;
        if (f == 60) {
            /* an isolated high-confidence false positive, one frame only */
            d[nd].x = 560.0f;
            d[nd].y = 360.0f;
            d[nd].w = 40.0f;
            d[nd].h = 100.0f;
            d[nd].confidence = cfg.birth_confidence;
            d[nd].class_id = 3;
            nd++;
        }
        tb_step(&tb, d, nd, f, &res);
        if (f == 60) {
            const gentrack_track *t;
            assert_int_equal(count_events(&res, GENTRACK_EVENT_BORN), 1);
            fp_id = res.events[res.n_events - 1].id;
            t = find_track(&res, fp_id);
            assert_non_null(t);
            assert_int_equal(t->kind, GENTRACK_TRACK_NEW);
            assert_int_equal(t->confirmed, 0);
            assert_int_equal(t->reported, 0);
            assert_int_equal(t->class_id, 3);
        } else if (f == 61) {
            /* its first miss removes the tentative track, unconfirmed */
            assert_true(has_event(&res, fp_id, GENTRACK_EVENT_REMOVED));
            assert_null(find_track(&res, fp_id));
        }
        if (f > 0 && f != 60)
            assert_int_equal(count_events(&res, GENTRACK_EVENT_BORN), 0);
    }
    assert_int_equal(tb.lg->confirmed[fp_id], 0);
    /* the walker's track and the one-frame false positive: nothing else */
    assert_int_equal(tb.lg->born, 2);
    assert_int_equal(res.n_tracks, 1);
    assert_int_equal(res.tracks[0].id, 1);
    tb_close(&tb);
}

/* ---- detection capacity and validation ----------------------------------------- */

static void test_max_detections(void **state)
{
    gentrack_config cfg = cfg_small();
    gentrack_detection d[16];
    const float conf[12] = {0.71f, 0.93f, 0.62f, 0.88f, 0.65f, 0.99f, 0.74f, 0.61f, 0.9f, 0.8f, 0.66f, 0.77f};
    gentrack_result res;
    uint8_t want[12];
    ranked r[12];
    uint32_t i, t;
    scene_params p = params_640();
    scene sc;
    scene_truth g[SCENE_MAX_TARGETS];
    gentrack_detection sd[SCENE_MAX_DETS];
    uint32_t f, nd, ng, dropped = 0;
    tbox tb;
    (void)state;

    cfg.max_detections = 8;
    cfg.birth_confidence = 0.6f; /* every kept detection starts a track */
    tb_open(&tb, &cfg);
    for (i = 0; i < 12; i++) {
        /* a 4x3 lattice of well separated boxes */
        d[i].x = 20.0f + 150.0f * (float)(i % 4);
        d[i].y = 20.0f + 150.0f * (float)(i / 4);
        d[i].w = 40.0f;
        d[i].h = 100.0f;
        d[i].confidence = conf[i];
        d[i].class_id = (int32_t)i;
        r[i].conf = conf[i];
        r[i].idx = i;
    }
    qsort(r, 12, sizeof(r[0]), ranked_cmp);
    memset(want, 0, sizeof(want));
    for (i = 0; i < 8; i++)
        want[r[i].idx] = 1;
    tb_step(&tb, d, 12, 1, &res);
    assert_int_equal(res.counters.detections_dropped, 4);
    assert_int_equal(res.counters.detections_rejected, 0);
    assert_int_equal(res.n_tracks, 8);
    for (t = 0; t < res.n_tracks; t++) {
        const int32_t k = res.tracks[t].det_index;
        assert_true(k >= 0 && k < 12);
        assert_int_equal(want[k], 1);
        assert_int_equal(res.tracks[t].class_id, k);
    }
    /* invalid detections are rejected, not dropped */
    d[12] = d[0];
    d[12].w = -1.0f;
    d[13] = d[0];
    d[13].x = NAN;
    tb_step(&tb, d, 14, 2, &res);
    assert_int_equal(res.counters.detections_rejected, 2);
    assert_int_equal(res.counters.detections_dropped, 4);
    tb_close(&tb);

    /* equal scores: the earlier input ranks higher (detections.c), so the
     * kept set is the first eight; scores that clamp to the same
     * confidence still rank by score (1.5 above 1.0) */
    tb_open(&tb, &cfg);
    for (i = 0; i < 12; i++)
        d[i].confidence = 1.0f;
    tb_step(&tb, d, 12, 1, &res);
    assert_int_equal(res.counters.detections_dropped, 4);
    assert_int_equal(res.n_tracks, 8);
    for (t = 0; t < res.n_tracks; t++)
        assert_int_equal(res.tracks[t].det_index, (int32_t)t);
    tb_close(&tb);
    tb_open(&tb, &cfg);
    for (i = 0; i < 12; i++)
        d[i].confidence = i % 2 ? 1.0f : 1.5f;
    tb_step(&tb, d, 12, 1, &res);
    assert_int_equal(res.n_tracks, 8);
    {
        /* the six 1.5s and the first two 1.0s, born in input order */
        static const int32_t kept_idx[8] = {0, 1, 2, 3, 4, 6, 8, 10};
        for (t = 0; t < res.n_tracks; t++)
            assert_int_equal(res.tracks[t].det_index, kept_idx[t]);
    }
    tb_close(&tb);

    /* a scene with more people than max_detections, every frame */
    scene_init(&sc, 4, &p);
    scene_add_random(&sc, 14, 1.0f, 0);
    tb_open(&tb, &cfg);
    for (f = 0; f < 40; f++) {
        scene_frame(&sc, f, sd, &nd, g, &ng);
        tb_step(&tb, sd, nd, f, &res); /* validate() checks which ones were kept */
        assert_int_equal(res.counters.detections_dropped, nd > 8 ? nd - 8 : 0);
        dropped += res.counters.detections_dropped;
    }
    assert_true(dropped > 0);
    tb_close(&tb);
}

static void test_invalid_detections(void **state)
{
    gentrack_config cfg = cfg_small();
    gentrack_detection d[12];
    gentrack_result res;
    uint32_t i, f, t;
    tbox tb;
    (void)state;

    for (i = 0; i < 12; i++) {
        d[i].x = 20.0f + 150.0f * (float)(i % 4);
        d[i].y = 20.0f + 150.0f * (float)(i / 4);
        d[i].w = 40.0f;
        d[i].h = 100.0f;
        d[i].confidence = 0.9f;
        d[i].class_id = (int32_t)i;
    }
    d[0].x = NAN;
    d[1].w = INFINITY;
    d[2].w = 0.0f;
    d[3].w = -10.0f;
    d[4].h = 0.0f;
    d[5].h = -1.0f;
    d[6].confidence = NAN;
    d[7].y = -INFINITY;
    d[8].x = FLT_MAX; /* centre overflows */
    d[8].w = FLT_MAX;
    /* valid: clamped confidences */
    d[9].confidence = 1.5f;  /* -> 1: starts a track */
    d[10].confidence = -1.0f; /* -> 0: cannot */
    d[11].confidence = 0.9f;
    tb_open(&tb, &cfg);
    for (f = 0; f < 10; f++) {
        tb_step(&tb, d, 12, f, &res);
        assert_int_equal(res.counters.detections_rejected, 9);
        assert_int_equal(res.counters.detections_dropped, 0);
        assert_int_equal(res.n_tracks, 2);
        for (t = 0; t < res.n_tracks; t++)
            assert_true(res.tracks[t].det_index == 9 || res.tracks[t].det_index == 11);
        assert_true(res.tracks[0].det_index == 9 && res.tracks[0].confidence == 1.0f);
    }
    assert_int_equal(tb.lg->born, 2);
    /* only invalid detections: nothing new, the two tracks coast */
    tb_step(&tb, d, 9, 10, &res);
    assert_int_equal(res.counters.detections_rejected, 9);
    assert_int_equal(res.n_tracks, 2);
    assert_int_equal(res.tracks[0].kind, GENTRACK_TRACK_WEAK);
    tb_close(&tb);
}

/* ---- frame numbers and bad arguments ------------------------------------------ */

static void assert_zeroed(const gentrack_result *r)
{
    gentrack_result z;
    memset(&z, 0, sizeof(z));
    assert_memory_equal(r, &z, sizeof(z));
}

/* The tracks of two results, ignoring the frame labels and dt. */
static void assert_same_tracks(const gentrack_result *a, const gentrack_result *b)
{
    assert_int_equal(a->n_tracks, b->n_tracks);
    if (a->n_tracks)
        assert_memory_equal(a->tracks, b->tracks, a->n_tracks * sizeof(gentrack_track));
}

/* Time from frame labels (gentrack_step): labels may start anywhere, wrap
 * at 2^32, skip frames (the tracks advance by the frames skipped), repeat
 * or go back (a restart after a driver reset): a discontinuity, counted,
 * that counts as one frame and never locks the tracker. A NULL argument is
 * still refused with the arena untouched. */
static void test_frame_order(void **state)
{
    scene_params p = params_640();
    gentrack_config cfg = cfg_small();
    scene sc;
    gentrack_detection d[SCENE_MAX_DETS];
    gentrack_result ra, rb, rc;
    uint32_t f, nd, jumps = 0;
    uint8_t *snap;
    tbox a, b, c;
    (void)state;

    p.p_miss = 0.1f;
    p.fp_prob = 0.05f;
    scene_init(&sc, 8, &p);
    scene_add_random(&sc, 8, 0.7f, 40);
    tb_open(&a, &cfg);
    tb_open(&b, &cfg);
    tb_open(&c, &cfg);
    snap = t_calloc(a.size);
    assert_non_null(snap);

    for (f = 0; f < 40; f++) {
        /* a: 1, 2, 3...; b: 100, 101, ..., then restarts at 1 at frame 20 and
         * repeats label 10 at frame 30; c: starts 5 below 2^32 and wraps */
        const uint32_t lb = f < 20 ? 100u + f : (f < 30 ? f - 19u : f - 20u);
        scene_frame(&sc, f, d, &nd, NULL, NULL);
        tb_step(&a, d, nd, f + 1u, &ra);
        tb_step(&b, d, nd, lb, &rb);
        tb_step(&c, d, nd, UINT32_MAX - 5u + f, &rc);
        assert_same_tracks(&ra, &rb);
        assert_same_tracks(&ra, &rc);
        assert_int_equal(ra.counters.time_discontinuities, 0);
        assert_int_equal(rc.counters.time_discontinuities, 0);
        assert_int_equal(rb.counters.time_discontinuities, f == 20 || f == 30);
        jumps += rb.counters.time_discontinuities;
        assert_true(rb.dt_s == 1.0f / cfg.frame_rate);
        assert_true(rc.dt_s == 1.0f / cfg.frame_rate);
        if (f % 7 == 0) {
            memcpy(snap, a.mem, a.size);
            assert_int_equal(gentrack_step(a.trk, NULL, 3, f + 2u, &ra), GENTRACK_ERR_NULL);
            assert_zeroed(&ra);
            assert_int_equal(gentrack_check(a.trk), GENTRACK_OK);
            assert_memory_equal(snap, a.mem, a.size);
        }
    }
    assert_int_equal(jumps, 2);
    assert_true(ra.n_tracks > 3);
    /* a skipped label: two frames of time, not a discontinuity */
    scene_frame(&sc, 41, d, &nd, NULL, NULL);
    tb_step(&a, d, nd, 42u, &ra);
    assert_int_equal(ra.counters.time_discontinuities, 0);
    assert_true(ra.dt_s == 2.0f / cfg.frame_rate);
    t_free(snap);
    tb_close(&a);
    tb_close(&b);
    tb_close(&c);
}

/* A step of two frames of time moves a walker's prediction two frames: the
 * tracker that skips a frame (label gap) keeps every walker's id and ends
 * within a pixel of the one that saw every frame, while a tracker told the
 * gap was one frame is further off. Also the clock kinds: a millisecond
 * clock that wraps is continuous, one that goes back is a discontinuity; a
 * dt_s that is not a positive number is one too; unknown kinds and a bad
 * struct_size are refused. */
static void test_time_steps(void **state)
{
    gentrack_config cfg = cfg_small();
    gentrack_detection d[1];
    gentrack_result r;
    gentrack_frame fr;
    tbox all, skip, wrong;
    uint32_t f;
    float x_all = 0.0f, x_skip = 0.0f, x_wrong = 0.0f;
    (void)state;
    cfg.confirm_hits = 1;
    tb_open(&all, &cfg);
    tb_open(&skip, &cfg);
    tb_open(&wrong, &cfg);
    for (f = 0; f < 30; f++) {
        d[0] = (gentrack_detection){50.0f + 6.0f * (float)f, 200.0f, 40.0f, 100.0f, 0.9f, 0};
        if (f < 29) {
            tb_step(&all, d, 1, f + 1u, &r);
            if (r.n_tracks == 1)
                x_all = r.tracks[0].x;
        }
        if (f % 2 == 0 || f == 29) {
            tb_step(&skip, d, 1, f + 1u, &r);
            assert_int_equal(r.n_tracks, 1);
            assert_int_equal(r.tracks[0].id, 1);
            x_skip = r.tracks[0].x;
            tb_step(&wrong, d, 1, f / 2u + 1u + (f == 29), &r);
            x_wrong = r.tracks[0].x;
        }
    }
    /* the last step (frame 30) from 29 (all), 29 -> 30 after 28 (skip) */
    tb_step(&all, d, 1, 30u, &r);
    x_all = r.tracks[0].x;
    assert_true(fabsf(x_skip - x_all) < 1.0f);
    assert_true(fabsf(x_wrong - x_all) > fabsf(x_skip - x_all));

    /* clocks */
    gentrack_frame_init(&fr);
    assert_int_equal(fr.struct_size, sizeof(gentrack_frame));
    fr.dets = d;
    fr.n_dets = 1;
    fr.time_kind = GENTRACK_TIME_CLOCK_MS;
    fr.clock_ms = UINT32_MAX - 40u;
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_OK);
    assert_int_equal(r.counters.time_discontinuities, 1); /* the first clock reading */
    fr.clock_ms += 100u;                                    /* wraps: 100 ms later */
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_OK);
    assert_int_equal(r.counters.time_discontinuities, 0);
    assert_true(fabsf(r.dt_s - 0.1f) < 1e-6f);
    fr.clock_ms -= 500u; /* back: a reset */
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_OK);
    assert_int_equal(r.counters.time_discontinuities, 1);
    assert_true(r.dt_s == 1.0f / cfg.frame_rate);
    fr.time_kind = GENTRACK_TIME_DT;
    fr.dt_s = 0.25f;
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_OK);
    assert_int_equal(r.counters.time_discontinuities, 0);
    assert_true(fabsf(r.dt_s - 0.25f) < 1e-6f);
    fr.dt_s = NAN;
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_OK);
    assert_int_equal(r.counters.time_discontinuities, 1);
    fr.dt_s = 1e-9f; /* clamped to 0.05 frames */
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_OK);
    assert_true(fabsf(r.dt_s - 0.05f / cfg.frame_rate) < 1e-7f);
    /* any positive finite dt_s is a step, clamped, not a discontinuity: one
     * whose frames underflow to 0 (a denormal) and one past 1e9 s (0.2 counted
     * both as discontinuities; found by fuzzing) */
    fr.dt_s = 1e-44f;
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_OK);
    assert_int_equal(r.counters.time_discontinuities, 0);
    assert_true(fabsf(r.dt_s - 0.05f / cfg.frame_rate) < 1e-7f);
    fr.dt_s = 2e9f; /* clamped to 10^6 frames */
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_OK);
    assert_int_equal(r.counters.time_discontinuities, 0);
    assert_true(fabsf(r.dt_s - 1e6f / cfg.frame_rate) <= 1e-6f * (1e6f / cfg.frame_rate));
    fr.dt_s = INFINITY;
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_OK);
    assert_int_equal(r.counters.time_discontinuities, 1);
    fr.time_kind = 3;
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_ERR_BAD_ARGUMENT);
    assert_zeroed(&r);
    fr.time_kind = GENTRACK_TIME_DT;
    fr.struct_size = 8;
    assert_int_equal(gentrack_step_frame(all.trk, &fr, &r), GENTRACK_ERR_BAD_ARGUMENT);
    assert_int_equal(gentrack_step_frame(all.trk, NULL, &r), GENTRACK_ERR_NULL);
    assert_int_equal(gentrack_check(all.trk), GENTRACK_OK);
    tb_close(&all);
    tb_close(&skip);
    tb_close(&wrong);
}

static void test_null_arguments(void **state)
{
    gentrack_config cfg = cfg_small();
    gentrack_detection d[1] = {{100.0f, 100.0f, 40.0f, 100.0f, 0.9f, 0}};
    gentrack_result res;
    uint8_t *snap;
    tbox tb;
    (void)state;

    tb_open(&tb, &cfg);
    snap = t_calloc(tb.size);
    assert_non_null(snap);
    memcpy(snap, tb.mem, tb.size);
    memset(&res, 0xab, sizeof(res));
    assert_int_equal(gentrack_step(NULL, d, 1, 1, &res), GENTRACK_ERR_NULL);
    assert_zeroed(&res);
    assert_int_equal(gentrack_step(tb.trk, d, 1, 1, NULL), GENTRACK_ERR_NULL);
    assert_int_equal(gentrack_step(NULL, NULL, 0, 1, NULL), GENTRACK_ERR_NULL);
    memset(&res, 0xab, sizeof(res));
    assert_int_equal(gentrack_step(tb.trk, NULL, 1, 1, &res), GENTRACK_ERR_NULL);
    assert_zeroed(&res);
    assert_memory_equal(snap, tb.mem, tb.size);
    /* no detections: NULL is fine */
    tb_step(&tb, NULL, 0, 1, &res);
    assert_int_equal(res.n_tracks, 0);
    tb_step(&tb, d, 1, 2, &res);
    assert_int_equal(res.n_tracks, 1);
    tb_step(&tb, NULL, 0, 3, &res);
    assert_int_equal(res.n_tracks, 0); /* the tentative track missed */
    t_free(snap);
    tb_close(&tb);
}

/* ---- determinism, independence, reset ------------------------------------------- */

static void busy_scene(scene *sc, uint64_t seed, uint32_t n, float p_miss, float fp)
{
    scene_params p = params_hd();
    p.p_miss = p_miss;
    p.fp_prob = fp;
    p.noise_px = 3.0f;
    scene_init(sc, seed, &p);
    scene_add_random(sc, n * 2u / 3u, 1.0f, 0);
    scene_add_random(sc, n - n * 2u / 3u, 0.0f, 200);
}

static void test_determinism(void **state)
{
    gentrack_config cfg = cfg_hd();
    scene sc;
    gentrack_detection d[SCENE_MAX_DETS];
    gentrack_result ra, rb;
    uint32_t f, nd;
    uint64_t tracks = 0;
    tbox a, b;
    (void)state;

    busy_scene(&sc, 1234, 30, 0.1f, 0.05f);
    tb_open(&a, &cfg);
    tb_open(&b, &cfg);
    for (f = 0; f < 200; f++) {
        scene_frame(&sc, f, d, &nd, NULL, NULL);
        tb_step(&a, d, nd, f, &ra);
        tb_step(&b, d, nd, f, &rb);
        assert_same_result(&ra, &rb);
        tracks += ra.n_tracks;
    }
    print_message("determinism: %.1f tracks per frame\n", (double)tracks / 200.0);
    assert_true(tracks > 200u * 15u); /* a busy scene, not an empty one */
    tb_close(&a);
    tb_close(&b);
}

#define N_FRAMES_IND 100u

static void run_alone(const gentrack_config *cfg, const scene *sc, uint64_t *hash)
{
    gentrack_detection d[SCENE_MAX_DETS];
    gentrack_result r;
    uint32_t f, nd;
    tbox tb;
    tb_open(&tb, cfg);
    for (f = 0; f < N_FRAMES_IND; f++) {
        scene_frame(sc, f, d, &nd, NULL, NULL);
        tb_step(&tb, d, nd, f, &r);
        hash[f] = result_hash(&r);
    }
    assert_int_equal(tb.lg->first_born, 1);
    tb_close(&tb);
}

static void test_two_trackers_interleaved(void **state)
{
    gentrack_config ca = cfg_hd(), cb = cfg_hd();
    scene sa, sb;
    uint64_t *ha = t_calloc(N_FRAMES_IND * sizeof(uint64_t)), *hb = t_calloc(N_FRAMES_IND * sizeof(uint64_t));
    gentrack_detection d[SCENE_MAX_DETS];
    gentrack_result ra, rb;
    uint32_t f, nd;
    tbox a, b;
    (void)state;

    assert_non_null(ha);
    assert_non_null(hb);
    cb.seed = 99;
    cb.max_targets = 48;
    busy_scene(&sa, 11, 24, 0.1f, 0.05f);
    busy_scene(&sb, 22, 24, 0.1f, 0.05f);
    run_alone(&ca, &sa, ha);
    run_alone(&cb, &sb, hb);
    tb_open(&a, &ca);
    tb_open(&b, &cb);
    for (f = 0; f < N_FRAMES_IND; f++) {
        scene_frame(&sa, f, d, &nd, NULL, NULL);
        tb_step(&a, d, nd, f, &ra);
        scene_frame(&sb, f, d, &nd, NULL, NULL);
        tb_step(&b, d, nd, f, &rb);
        /* a's arrays stay valid until a's next step, whatever b does */
        assert_true(result_hash(&ra) == ha[f]);
        assert_true(result_hash(&rb) == hb[f]);
    }
    assert_int_equal(a.lg->first_born, 1);
    assert_int_equal(b.lg->first_born, 1);
    tb_close(&a);
    tb_close(&b);
    t_free(ha);
    t_free(hb);
}

static void test_reset(void **state)
{
    gentrack_config cfg = cfg_hd();
    scene sc;
    gentrack_detection d[SCENE_MAX_DETS];
    gentrack_result ra, rb;
    uint32_t f, nd;
    tbox a, b;
    (void)state;

    busy_scene(&sc, 5150, 20, 0.1f, 0.05f);
    tb_open(&a, &cfg);
    run_scene(&a, &sc, 0, 60, NULL);
    assert_true(a.lg->max_id > 10);
    assert_int_equal(gentrack_reset(a.trk), GENTRACK_OK);
    assert_int_equal(gentrack_check(a.trk), GENTRACK_OK);
    tb_forget(&a);
    tb_open(&b, &cfg);
    /* the frame counter restarts too: frame 0 is valid again */
    for (f = 0; f < 60; f++) {
        scene_frame(&sc, f, d, &nd, NULL, NULL);
        tb_step(&a, d, nd, f, &ra);
        tb_step(&b, d, nd, f, &rb);
        assert_same_result(&ra, &rb);
    }
    assert_int_equal(a.lg->first_born, 1);
    tb_close(&a);
    tb_close(&b);
}

/* ---- capacity -------------------------------------------------------------------- */

static void test_capacity(void **state)
{
    gentrack_config cfg = cfg_small();
    scene_params p = params_640();
    scene sc;
    gentrack_detection d[SCENE_MAX_DETS];
    gentrack_result res;
    uint32_t f, nd, refused = 0;
    tbox tb;
    (void)state;

    cfg.max_targets = 8;
    scene_init(&sc, 31, &p);
    scene_add_random(&sc, 20, 1.0f, 0);
    tb_open(&tb, &cfg);
    for (f = 0; f < 60; f++) {
        scene_frame(&sc, f, d, &nd, NULL, NULL);
        tb_step(&tb, d, nd, f, &res);
        assert_true(res.n_tracks <= 8);
        if (f == 0) {
            uint32_t i, can = 0;
            for (i = 0; i < nd; i++)
                can += d[i].confidence >= cfg.birth_confidence;
            assert_true(can > 8);
            assert_int_equal(res.counters.births_refused, can - 8);
        }
        refused += res.counters.births_refused;
    }
    assert_true(refused > 0);
    tb_close(&tb);
}

/* A cluster larger than solver_capacity is split spatially and counted; the
 * group is still tracked whole, in every cluster mode. */
static void test_solver_overflow(void **state)
{
    static const uint32_t modes[3] = {GENTRACK_ASSOC_CLUSTERED, GENTRACK_ASSOC_AUTO, GENTRACK_ASSOC_REGION};
    uint32_t m;
    (void)state;
    for (m = 0; m < 3; m++) {
    gentrack_config cfg = cfg_small();
    scene_params p = params_640();
    scene sc;
    gentrack_detection d[SCENE_MAX_DETS];
    gentrack_result res;
    uint32_t f, nd, overflows = 0;
    tbox tb;

    cfg.assoc_mode = modes[m];
    cfg.region_cols = 1;
    cfg.region_rows = 1;
    cfg.solver_capacity = 2;
    scene_init(&sc, 41, &p);
    /* a tight group walking together */
    for (f = 0; f < 6; f++)
        (void)scene_add(&sc, 100.0f + 25.0f * (float)f, 200.0f + 8.0f * (float)(f % 2), 2.0f, 0.0f, 0.0f, 0,
                        SCENE_FOREVER);
    tb_open(&tb, &cfg);
    for (f = 0; f < 60; f++) {
        scene_frame(&sc, f, d, &nd, NULL, NULL);
        tb_step(&tb, d, nd, f, &res);
        overflows += res.counters.clusters_split;
    }
    assert_true(overflows > 0);
    assert_int_equal(res.n_tracks, 6);
    tb_close(&tb);
    }
}

/* ---- appearance callback --------------------------------------------------------- */

#define APP_MAX_CALLS 80u

typedef struct app_ctx {
    const scene_truth *truth;
    uint32_t n_truth;
    const scene *sc;
    uint32_t calls;             /* this frame */
    uint32_t n_of[APP_MAX_CALLS];
    uint32_t fail_on;           /* 0: never; k: the k-th call of each frame; APP_MAX_CALLS: every call */
    int garbage;                /* write negative and non-finite values */
    int bad;                    /* a contract violation seen */
    int in_call;
    const gentrack_detection *dets; /* this frame's input (all valid, none dropped) */
    uint32_t n_dets;
} app_ctx;

static int describe(void *user, const gentrack_rect *boxes, uint32_t n, float *out)
{
    app_ctx *c = user;
    uint32_t i, k;
    if (c->in_call)
        c->bad = 1; /* never re-entrant */
    c->in_call = 1;
    if (c->calls < APP_MAX_CALLS)
        c->n_of[c->calls] = n;
    c->calls++;
    if (!boxes || !out || n == 0)
        c->bad = 1;
    if (c->calls == 1 && c->n_dets > 0) {
        /* the detection call: the accepted detections in input order */
        if (n != c->n_dets)
            c->bad = 1;
        for (i = 0; i < n && i < c->n_dets; i++) {
            const gentrack_detection *d = &c->dets[i];
            if (fabsf(boxes[i].x - d->x) > 1e-3f || fabsf(boxes[i].y - d->y) > 1e-3f ||
                fabsf(boxes[i].w - d->w) > 1e-3f || fabsf(boxes[i].h - d->h) > 1e-3f)
                c->bad = 2;
        }
    } else {
        /* particles: finite, sides of at least one pixel */
        for (i = 0; i < n; i++)
            if (!isfinite(boxes[i].x) || !isfinite(boxes[i].y) || !isfinite(boxes[i].w) ||
                !isfinite(boxes[i].h) || !(boxes[i].w >= 1.0f) || !(boxes[i].h >= 1.0f))
                c->bad = 3;
    }
    for (i = 0; i < n; i++) {
        const gentrack_rect *b = &boxes[i];
        double best = 0.0;
        const float *col = NULL;
        for (k = 0; k < c->n_truth; k++) {
            const scene_truth *g = &c->truth[k];
            const double iou = scene_iou(g->x, g->y, g->w, g->h, b->x, b->y, b->w, b->h);
            if (iou > best) {
                best = iou;
                col = c->sc->targets[g->id - 1].desc;
            }
        }
        for (k = 0; k < 8; k++) {
            /* the target's colour where it overlaps, background elsewhere */
            const double bg = 0.3 + 0.05 * (double)k;
            out[(size_t)i * 8 + k] = (float)(col ? best * col[k] + (1.0 - best) * bg : bg);
        }
        if (c->garbage && i % 3 == 0) {
            out[(size_t)i * 8] = -1.0f;
            out[(size_t)i * 8 + 1] = NAN;
            out[(size_t)i * 8 + 2] = INFINITY;
        }
    }
    c->in_call = 0;
    if (c->fail_on == APP_MAX_CALLS || c->fail_on == c->calls)
        return c->calls; /* non-zero */
    return 0;
}

/* A walker, a crossing pair and detections missing now and then, with the
 * callback installed. Checks the call count of every frame. */
static void run_appearance(uint32_t fail_on, int garbage, uint32_t pso_iterations, uint32_t *switches,
                           uint32_t *failures)
{
    gentrack_config cfg = cfg_small();
    scene_params p = params_640();
    scene sc;
    scene_eval ev;
    gentrack_detection d[SCENE_MAX_DETS];
    scene_truth g[SCENE_MAX_TARGETS];
    gentrack_result res;
    uint32_t f, nd, ng, both = 0, fails = 0;
    app_ctx ctx;
    tbox tb;

    cfg.descriptor_len = 8;
    cfg.pso_iterations = pso_iterations;
    p.p_miss = 0.1f;
    scene_init(&sc, 61, &p);
    (void)scene_add(&sc, 60.0f, 240.0f, 3.0f, 0.0f, 0.0f, 0, SCENE_FOREVER);
    (void)scene_add(&sc, 580.0f, 252.0f, -3.2f, 0.0f, 0.0f, 0, SCENE_FOREVER);
    (void)scene_add(&sc, 300.0f, 100.0f, 0.5f, 1.0f, 0.0f, 20, SCENE_FOREVER);
    tb_open(&tb, &cfg);
    memset(&ctx, 0, sizeof(ctx));
    ctx.sc = &sc;
    ctx.fail_on = fail_on;
    ctx.garbage = garbage;
    assert_int_equal(gentrack_set_appearance(tb.trk, describe, &ctx), GENTRACK_OK);
    scene_eval_init(&ev, 0.3, 1);
    for (f = 0; f < 150; f++) {
        uint32_t expect, c, live, accepted;
        scene_frame(&sc, f, d, &nd, g, &ng);
        if (f == 100)
            nd = 0; /* a frame without detections but with live tracks */
        ctx.truth = g;
        ctx.n_truth = ng;
        ctx.dets = d;
        ctx.n_dets = nd;
        ctx.calls = 0;
        tb_step(&tb, d, nd, f, &res);
        scene_eval_frame(&ev, g, ng, &res);
        live = tb.live_before;
        accepted = tb.accepted;
        assert_int_equal(res.counters.appearance_calls, ctx.calls);
        assert_true(ctx.calls <= cfg.pso_iterations + 2);
        /* once with the detections, once with the fresh particles, once per
         * PSO iteration */
        expect = (accepted > 0 ? 1u : 0u) + (live > 0 ? 1u + cfg.pso_iterations : 0u);
        if (fail_on > 0 && expect >= (fail_on == APP_MAX_CALLS ? 1u : fail_on)) {
            /* the rest of the frame is motion-only: no more calls */
            expect = fail_on == APP_MAX_CALLS ? 1u : fail_on;
            assert_int_equal(res.counters.appearance_failures, 1);
            fails++;
        } else {
            assert_int_equal(res.counters.appearance_failures, 0);
        }
        assert_int_equal(ctx.calls, expect);
        if (accepted > 0 && live > 0 && fail_on == 0) {
            assert_int_equal(ctx.calls, cfg.pso_iterations + 2);
            both++;
        }
        for (c = 0; c < ctx.calls && c < APP_MAX_CALLS; c++) {
            if (c == 0 && accepted > 0)
                assert_int_equal(ctx.n_of[c], accepted);
            else
                assert_int_equal(ctx.n_of[c], live * cfg.particles);
        }
        assert_int_equal(ctx.bad, 0);
    }
    if (fail_on == 0)
        assert_true(both > 100);
    else
        assert_true(fails > 100);
    *switches = ev.switches;
    *failures = fails;
    /* removing the callback stops the calls */
    assert_int_equal(gentrack_set_appearance(tb.trk, NULL, NULL), GENTRACK_OK);
    ctx.calls = 0;
    scene_frame(&sc, 150, d, &nd, g, &ng);
    tb_step(&tb, d, nd, 150, &res);
    assert_int_equal(ctx.calls, 0);
    assert_int_equal(res.counters.appearance_calls, 0);
    tb_close(&tb);
}

static void test_appearance_callback(void **state)
{
    uint32_t sw, fails;
    (void)state;
    run_appearance(0, 0, 3, &sw, &fails);
    assert_int_equal(sw, 0); /* the crossing pair keeps its ids (measured: 0) */
    run_appearance(0, 1, 3, &sw, &fails); /* negative and non-finite descriptors */
    assert_int_equal(sw, 0);
    run_appearance(0, 0, 0, &sw, &fails); /* no PSO: detections and sampled particles only */
    assert_int_equal(sw, 0);
    run_appearance(0, 0, 6, &sw, &fails);
    assert_int_equal(sw, 0);
}

static void test_appearance_failures(void **state)
{
    const uint32_t modes[4] = {APP_MAX_CALLS, 1, 2, 3};
    uint32_t i, sw, fails;
    (void)state;
    for (i = 0; i < 4; i++) {
        run_appearance(modes[i], 0, 3, &sw, &fails);
        assert_true(fails > 0);
        assert_int_equal(sw, 0); /* tracking continues on motion */
    }
}

static void test_appearance_bad_argument(void **state)
{
    gentrack_config cfg = cfg_small();
    app_ctx ctx;
    tbox tb;
    (void)state;
    memset(&ctx, 0, sizeof(ctx));
    tb_open(&tb, &cfg); /* descriptor_len 0 */
    assert_int_equal(gentrack_set_appearance(tb.trk, describe, &ctx), GENTRACK_ERR_BAD_ARGUMENT);
    assert_int_equal(gentrack_set_appearance(tb.trk, NULL, NULL), GENTRACK_OK);
    assert_int_equal(gentrack_set_appearance(NULL, describe, &ctx), GENTRACK_ERR_NULL);
    assert_int_equal(gentrack_check(tb.trk), GENTRACK_OK);
    tb_close(&tb);
}

/* ---- event consistency and the busy scene ------------------------------------------ */

/* Mutual occlusion and misses make tracks get lost and recover; the ledger
 * in tb_step checks every event of every frame. */
static void test_events_consistency(void **state)
{
    gentrack_config cfg = cfg_small();
    scene_params p = params_640();
    scene sc;
    tbox tb;
    (void)state;

    p.p_miss = 0.2f;
    p.fp_prob = 0.05f;
    p.fp_conf_hi = 0.9f; /* some false positives start tentative tracks */
    p.mutual_occlusion = 0.3f;
    scene_init(&sc, 404, &p);
    scene_add_random(&sc, 12, 0.5f, 150);
    (void)scene_add_occluder(&sc, 250.0f, 150.0f, 60.0f, 200.0f);
    tb_open(&tb, &cfg);
    run_scene(&tb, &sc, 0, 250, NULL);
    print_message("events: born %u confirmed %u lost %u recovered %u removed %u\n", (unsigned)tb.lg->born,
                  (unsigned)tb.lg->confirmed_n, (unsigned)tb.lg->lost, (unsigned)tb.lg->recovered,
                  (unsigned)tb.lg->removed);
    /* not vacuous: every kind of event happened, often. Measured at seed
     * 404: born 32, confirmed 13, lost 193, recovered 184, removed 27; the
     * bounds are about half of that. */
    assert_true(tb.lg->born >= 16);
    assert_true(tb.lg->confirmed_n >= 10);
    assert_true(tb.lg->lost >= 100);
    assert_true(tb.lg->recovered >= 90);
    assert_true(tb.lg->removed >= 13);
    tb_close(&tb);
}

static void test_busy_scene(void **state)
{
    gentrack_config cfg = cfg_hd();
    scene sc;
    scene_eval ev;
    tbox tb;
    double coverage, false_ratio;
    (void)state;

    busy_scene(&sc, 2024, 30, 0.1f, 0.05f);
    tb_open(&tb, &cfg);
    scene_eval_init(&ev, 0.5, 1);
    run_scene(&tb, &sc, 0, 300, &ev);
    coverage = (double)ev.covered / (double)ev.visible;
    false_ratio = (double)ev.false_tracks / (double)(ev.tracks ? ev.tracks : 1);
    print_message("busy scene: coverage %.4f (%llu/%llu), switches %u, false tracks %.4f, born %u\n", coverage,
                  (unsigned long long)ev.covered, (unsigned long long)ev.visible, (unsigned)ev.switches,
                  false_ratio, (unsigned)tb.lg->born);
    /* 30 walkers in 1920x1080 (20 from frame 0, 10 entering by frame 200,
     * some leaving), 21.5 visible per frame on average; 10% misses, 5% low
     * confidence false positives, 3 px noise. Measured at seed 2024:
     * coverage 0.8904 (IoU > 0.5 with a reported track; weak tracks are not
     * reported with the default report_penalty 0, so each miss uncovers its
     * target for a frame: about 0.9 is the ceiling), 2 IoU-level switches,
     * 8 association-level changes, false-track share 0, 32 tracks born.
     * Seeds 1-10 gave coverage 0.883-0.896, 1-12 association changes.
     * The bounds sit a little below (above) that. */
    assert_true(coverage >= 0.85);
    assert_true(false_ratio <= 0.01);
    assert_true(ev.det_switches <= 20);
    assert_true(tb.lg->born <= 45);
    tb_close(&tb);
}

/* A dense crowd: 60 walkers in 640x480, clusters of many tracks and
 * detections for the assignment. Validation only, plus a loose coverage
 * floor. */
static void test_dense_crowd(void **state)
{
    gentrack_config cfg = cfg_small();
    scene_params p = params_640();
    scene sc;
    scene_eval ev;
    tbox tb;
    double coverage;
    (void)state;

    cfg.max_targets = 96;
    cfg.max_detections = 160;
    p.p_miss = 0.1f;
    p.fp_prob = 0.05f;
    scene_init(&sc, 6060, &p);
    scene_add_random(&sc, 60, 1.0f, 0);
    tb_open(&tb, &cfg);
    scene_eval_init(&ev, 0.5, 1);
    run_scene(&tb, &sc, 0, 80, &ev);
    coverage = (double)ev.covered / (double)ev.visible;
    print_message("dense crowd: coverage %.4f, switches %u, association changes %u, born %u\n", coverage,
                  (unsigned)ev.switches, (unsigned)ev.det_switches, (unsigned)tb.lg->born);
    /* measured at seed 6060 with the 0.2 defaults: coverage 0.960, 25
     * IoU-level switches (boxes overlap a lot here), 39 association changes,
     * 65 tracks born. The paper's form (regression velocity, adopted
     * detection boxes) measured 0.882, 22, 15 and 61: the velocity filter
     * smooths boxes, so in this random-walk crowd the track holding a
     * truth's detection changes more often while the reported boxes cover
     * far more of the truth (TrackEval on gentrack-sim's crowd preset:
     * 31 identity switches against 106, docs/accuracy.md). */
    assert_true(coverage >= 0.90);
    assert_true(ev.switches <= 35);
    assert_true(ev.det_switches <= 50);
    assert_true(tb.lg->born <= 75);
    tb_close(&tb);
}

/* ---- configurations off the defaults ------------------------------------------- */

/* The lifecycle and capacity edges under a rough scene: misses, false
 * positives confident enough to start tentative tracks, mutual occlusion.
 * Only the per-frame validation and the event ledger are asserted. */
static void test_config_variants(void **state)
{
    scene_params p = params_640();
    scene sc;
    uint32_t v;
    (void)state;

    p.p_miss = 0.15f;
    p.fp_prob = 0.1f;
    p.fp_conf_hi = 0.9f;
    p.mutual_occlusion = 0.4f;
    scene_init(&sc, 909, &p);
    scene_add_random(&sc, 15, 0.6f, 60);
    for (v = 0; v < 6; v++) {
        gentrack_config cfg = cfg_small();
        tbox tb;
        switch (v) {
        case 0: /* confirmed at birth, removed on the first miss */
            cfg.confirm_hits = 1;
            set_coast_frames(&cfg, 1);
            break;
        case 1: /* long tentative stage, short life, eq.10 age removal */
            cfg.confirm_hits = 3;
            set_coast_frames(&cfg, 5);
            cfg.weak_max_age_s = 0.1f; /* 3 frames at 30 fps */
            break;
        case 2: /* every capacity tight */
            cfg.max_targets = 10;
            cfg.max_detections = 12;
            cfg.solver_capacity = 3;
            break;
        case 3: /* minimal particles, no PSO, shortest history */
            cfg.particles = 1;
            cfg.pso_iterations = 0;
            cfg.history_len = 2;
            cfg.regression_window = 1;
            break;
        case 4: /* entrance areas along the left and right borders */
            cfg.n_entrances = 2;
            cfg.entrance_penalty = 0.5f;
            cfg.entrances[0].x = 0.0f;
            cfg.entrances[0].y = 0.0f;
            cfg.entrances[0].w = 60.0f;
            cfg.entrances[0].h = 480.0f;
            cfg.entrances[1] = cfg.entrances[0];
            cfg.entrances[1].x = 580.0f;
            break;
        default: /* weak tracks reported, birth from any confidence */
            cfg.report_penalty = 1.0f;
            cfg.birth_confidence = 0.0f;
            break;
        }
        tb_open(&tb, &cfg);
        run_scene(&tb, &sc, 0, 100, NULL);
        assert_true(tb.lg->born >= 10);
        tb_close(&tb);
    }
}

/* A detection is valid when it is finite with positive sides, however
 * large. A huge box standing still must keep one track like any static box
 * (geometry.c's IoU and distance cost are scale-free up to FLT_MAX). */
/* Sides up to GENTRACK_MAX_BOX_SIDE are tracked like any box; larger ones
 * are rejected as degenerate and counted, and never disturb other tracks. */
static void test_huge_static_box(void **state)
{
    gentrack_config cfg = cfg_small();
    const float sides[3] = {1.0e6f, 1.0e18f, 1.0e20f};
    uint32_t i, f;
    (void)state;
    for (i = 0; i < 3; i++) {
        const int accepted = sides[i] <= GENTRACK_MAX_BOX_SIDE;
        gentrack_detection d[2];
        gentrack_result res;
        tbox tb;
        tb_open(&tb, &cfg);
        for (f = 0; f < 6; f++) {
            d[0].x = 320.0f - 0.5f * sides[i];
            d[0].y = 240.0f - 0.5f * sides[i];
            d[0].w = sides[i];
            d[0].h = sides[i];
            d[0].confidence = 0.9f;
            d[0].class_id = 0;
            d[1].x = 100.0f + 3.0f * (float)f; /* and an ordinary walker */
            d[1].y = 100.0f;
            d[1].w = 40.0f;
            d[1].h = 100.0f;
            d[1].confidence = 0.9f;
            d[1].class_id = 0;
            tb_step(&tb, d, 2, f, &res);
            assert_int_equal(res.counters.detections_rejected, accepted ? 0 : 1);
        }
        if (tb.lg->born != (accepted ? 2u : 1u))
            print_message("side %g: %u tracks born\n", (double)sides[i], (unsigned)tb.lg->born);
        assert_int_equal(tb.lg->born, accepted ? 2 : 1);
        assert_int_equal(res.n_tracks, accepted ? 2 : 1);
        assert_int_equal(res.tracks[0].kind, GENTRACK_TRACK_STRONG);
        if (accepted)
            assert_int_equal(res.tracks[1].kind, GENTRACK_TRACK_STRONG);
        tb_close(&tb);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_scene_generator, teardown),
        cmocka_unit_test_teardown(test_crossing_keeps_ids, teardown),
        cmocka_unit_test_teardown(test_crossing_noisy_bound, teardown),
        cmocka_unit_test_teardown(test_crossing_with_mutual_occlusion, teardown),
        cmocka_unit_test_teardown(test_occlusion_same_id, teardown),
        cmocka_unit_test_teardown(test_occlusion_turning_walker, teardown),
        cmocka_unit_test_teardown(test_gone_too_long_new_id, teardown),
        cmocka_unit_test_teardown(test_weak_own_detection, teardown),
        cmocka_unit_test_teardown(test_enter_leave_events, teardown),
        cmocka_unit_test_teardown(test_false_positives, teardown),
        cmocka_unit_test_teardown(test_max_detections, teardown),
        cmocka_unit_test_teardown(test_invalid_detections, teardown),
        cmocka_unit_test_teardown(test_frame_order, teardown),
        cmocka_unit_test_teardown(test_time_steps, teardown),
        cmocka_unit_test_teardown(test_null_arguments, teardown),
        cmocka_unit_test_teardown(test_determinism, teardown),
        cmocka_unit_test_teardown(test_two_trackers_interleaved, teardown),
        cmocka_unit_test_teardown(test_reset, teardown),
        cmocka_unit_test_teardown(test_capacity, teardown),
        cmocka_unit_test_teardown(test_solver_overflow, teardown),
        cmocka_unit_test_teardown(test_appearance_callback, teardown),
        cmocka_unit_test_teardown(test_appearance_failures, teardown),
        cmocka_unit_test_teardown(test_appearance_bad_argument, teardown),
        cmocka_unit_test_teardown(test_events_consistency, teardown),
        cmocka_unit_test_teardown(test_busy_scene, teardown),
        cmocka_unit_test_teardown(test_dense_crowd, teardown),
        cmocka_unit_test_teardown(test_config_variants, teardown),
        cmocka_unit_test_teardown(test_huge_static_box, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
