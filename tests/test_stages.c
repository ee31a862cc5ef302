/* The per-frame stages against the GenTrack3 paper, each checked with values
 * computed in this file by hand or by a plain reference formula:
 *   eq.1 particle sampling and the velocity clamp (sample.c),
 *   eq.2-4 PSO: constriction, motion fitness, cosine, social fitness,
 *          neighbour search, the eq.2 sum, moves and bests (pso.c),
 *   eq.5-6 and eq.12: pair cost, motion cost, valid-pair mask (cost.c),
 *   eq.7-10 weak-track updates, removal, births (update.c),
 *   velocity regression (velocity.c) and detection intake (detections.c).
 * Fixed seeds throughout; the SoA state is built by hand on the heap. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "test_util.h"

#include "cost.h"
#include "detections.h"
#include "geometry.h"
#include "prng.h"
#include "pso.h"
#include "sample.h"
#include "sort.h"
#include "state.h"
#include "update.h"
#include "velocity.h"

/* ---- helpers -------------------------------------------------------------- */



static gentrack_box box(float u, float v, float w, float h)
{
    gentrack_box b;
    b.u = u;
    b.v = v;
    b.w = w;
    b.h = h;
    return b;
}


/* ---- fixture: hand-built SoA state ------------------------------------------ */

#define FX_T 12u  /* track capacity */
#define FX_D 16u  /* detection capacity */
#define FX_S 16u  /* particles per track (allocated; tests may use fewer) */
#define FX_H 16u  /* history length (= the default history_len) */

typedef struct fixture {
    gentrack_config cfg;
    gentrack_tracks tr;
    gentrack_particles p;
    gentrack_dets d;
    uint8_t *remove;
    uint32_t *heap;
    gentrack_event ev[128];
    gentrack_counters ctr;
    uint32_t next_id;
    gentrack_update_ctx uc;
} fixture;

static void *zalloc(size_t n, size_t size)
{
    void *p = calloc(n, size);
    assert_non_null(p);
    return p;
}

static int fx_setup(void **state)
{
    fixture *f = calloc(1, sizeof(*f));
    int k;
    if (!f)
        return -1;
    gentrack_config_default(&f->cfg);
    /* pin the tunables the hand-computed values below depend on, so a
     * change of a default does not silently change what is tested */
    f->cfg.history_len = FX_H;
    f->cfg.regression_window = 8;
    f->cfg.weak_max_age_s = 1.0f; /* d_max = 30 frames at 30 fps */
    f->cfg.max_coast_s = 1.0f; /* 30 frames at the pinned 30 fps */
    f->cfg.frame_rate = 30.0f;
    /* the paper's form: velocity regression, eq.8-9 coasting, no size gate,
     * no coast spread; the extensions have tests of their own */
    f->cfg.velocity_model = GENTRACK_VELOCITY_REGRESSION;
    f->cfg.coast_model = GENTRACK_COAST_PAPER;
    f->cfg.size_gate = 0.0f;
    f->cfg.coast_spread = 0.0f;
    f->cfg.report_coast_s = 0.0f;
    f->cfg.confirm_hits = 2;
    f->cfg.box_noise = 0.05f;
    f->cfg.velocity_noise = 0.02f;
    f->cfg.noise_share = 0.5f;
    f->cfg.velocity_share = 0.5f;
    f->cfg.box_noise_bound = 1.0f;
    f->cfg.velocity_noise_bound = 1.0f;
    f->cfg.max_speed = 7.5f; /* 0.25 box per frame at 30 fps */
    f->cfg.fitness_history_weight = 0.5f;
    f->cfg.fitness_personal_weight = 0.3f;
    f->cfg.fitness_social_weight = 0.2f;
    f->cfg.fitness_motion_range = 1.0f;
    f->cfg.social_position_weight = 0.7f;
    f->cfg.social_velocity_weight = 0.3f;
    f->cfg.neighbour_radius = 1.0f;
    f->cfg.pso_cognitive = 2.05f;
    f->cfg.pso_social = 2.05f;
    f->cfg.recovery_threshold = 0.5f;
    f->cfg.penalty_onset = 1.5f;
    f->cfg.entrance_penalty = 0.0f;
    f->cfg.neighbour_follow_cosine = 0.8f;
    f->cfg.global_best_trust = 0.3f;
    f->cfg.coast_min_speed = 15.0f; /* 0.5 px per frame at 30 fps */
    f->cfg.birth_confidence = 0.6f;
    f->cfg.n_entrances = 0;
    if (gentrack_config_validate(&f->cfg) != GENTRACK_OK) {
        free(f);
        return -1;
    }

    f->tr.cap = FX_T;
    f->tr.id = zalloc(FX_T, sizeof(uint32_t));
    f->tr.box = zalloc(FX_T, sizeof(gentrack_box));
    f->tr.prev = zalloc(FX_T, sizeof(gentrack_box));
    f->tr.pred = zalloc(FX_T, sizeof(gentrack_box));
    f->tr.vel = zalloc(4 * FX_T, sizeof(float));
    f->tr.pen = zalloc(FX_T, sizeof(float));
    f->tr.age = zalloc(FX_T, sizeof(float));
    f->tr.conf = zalloc(FX_T, sizeof(float));
    f->tr.hits = zalloc(FX_T, sizeof(uint32_t));
    f->tr.unmatched = zalloc(FX_T, sizeof(uint32_t));
    f->tr.lost = zalloc(FX_T, sizeof(float));
    f->tr.det = zalloc(FX_T, sizeof(int32_t));
    f->tr.cls = zalloc(FX_T, sizeof(int32_t));
    f->tr.kind = zalloc(FX_T, sizeof(uint8_t));
    f->tr.confirmed = zalloc(FX_T, sizeof(uint8_t));
    f->tr.cluster = zalloc(FX_T, sizeof(uint32_t));
    f->tr.group = zalloc(FX_T, sizeof(uint32_t));
    f->tr.hist = zalloc((size_t)FX_T * FX_H, sizeof(gentrack_box));
    f->tr.hist_len = zalloc(FX_T, sizeof(uint32_t));
    f->tr.hist_head = zalloc(FX_T, sizeof(uint32_t));
    f->tr.gbest = zalloc(FX_T, sizeof(gentrack_box));
    f->tr.gbest_fit = zalloc(FX_T, sizeof(float));
    f->tr.ref_desc = NULL;
    f->tr.has_ref = zalloc(FX_T, sizeof(uint8_t));
    f->tr.nei = zalloc((size_t)FX_T * GENTRACK_MAX_NEIGHBOURS, sizeof(uint16_t));
    f->tr.n_nei = zalloc(FX_T, sizeof(uint8_t));
    f->tr.by_u = zalloc(FX_T, sizeof(uint32_t));
    f->tr.key_u = zalloc(FX_T, sizeof(float));

    f->p.per_target = FX_S;
    f->p.swarm_per_track = 1; /* every track's swarm state, as with appearance */
    for (k = 0; k < 4; k++) {
        f->p.x[k] = zalloc((size_t)FX_T * FX_S, sizeof(float));
        f->p.vx[k] = zalloc((size_t)FX_T * FX_S, sizeof(float));
        f->p.bx[k] = zalloc((size_t)FX_T * FX_S, sizeof(float));
        f->p.prev_x[k] = zalloc((size_t)FX_T * FX_S, sizeof(float));
    }
    f->p.bfit = zalloc((size_t)FX_T * FX_S, sizeof(float));
    f->p.chunk = zalloc(8u * GENTRACK_PARTICLE_CHUNK, sizeof(float));
    f->p.desc = NULL;
    f->p.prev_desc = NULL;

    f->d.cap = FX_D;
    f->d.box = zalloc(FX_D, sizeof(gentrack_box));
    f->d.conf = zalloc(FX_D, sizeof(float));
    f->d.cls = zalloc(FX_D, sizeof(int32_t));
    f->d.src = zalloc(FX_D, sizeof(uint32_t));
    f->d.track = zalloc(FX_D, sizeof(int32_t));
    f->d.desc = NULL;
    f->d.has_desc = zalloc(FX_D, sizeof(uint8_t));

    f->remove = zalloc(FX_T, sizeof(uint8_t));
    f->heap = zalloc(FX_D, sizeof(uint32_t));
    f->next_id = 1;
    *state = f;
    return 0;
}

static int fx_teardown(void **state)
{
    fixture *f = *state;
    int k;
    free(f->tr.id);
    free(f->tr.box);
    free(f->tr.prev);
    free(f->tr.pred);
    free(f->tr.vel);
    free(f->tr.pen);
    free(f->tr.age);
    free(f->tr.conf);
    free(f->tr.hits);
    free(f->tr.unmatched);
    free(f->tr.lost);
    free(f->tr.det);
    free(f->tr.cls);
    free(f->tr.kind);
    free(f->tr.confirmed);
    free(f->tr.cluster);
    free(f->tr.group);
    free(f->tr.hist);
    free(f->tr.hist_len);
    free(f->tr.hist_head);
    free(f->tr.gbest);
    free(f->tr.gbest_fit);
    free(f->tr.has_ref);
    free(f->tr.nei);
    free(f->tr.n_nei);
    free(f->tr.by_u);
    free(f->tr.key_u);
    for (k = 0; k < 4; k++) {
        free(f->p.x[k]);
        free(f->p.vx[k]);
        free(f->p.bx[k]);
        free(f->p.prev_x[k]);
    }
    free(f->p.bfit);
    free(f->p.chunk);
    free(f->d.box);
    free(f->d.conf);
    free(f->d.cls);
    free(f->d.src);
    free(f->d.track);
    free(f->d.has_desc);
    free(f->remove);
    free(f->heap);
    free(f);
    return 0;
}

/* Appends a live track with a one-entry history; returns its index. */
static uint32_t add_track(fixture *f, uint32_t id, gentrack_box b, int confirmed, uint8_t kind)
{
    gentrack_tracks *tr = &f->tr;
    const uint32_t t = tr->n++;
    assert_true(t < tr->cap);
    tr->id[t] = id;
    tr->box[t] = b;
    tr->prev[t] = b;
    tr->pred[t] = b;
    memset(&tr->vel[4 * t], 0, 4 * sizeof(float));
    tr->pen[t] = 0.0f;
    tr->age[t] = 0.0f;
    tr->conf[t] = 0.9f;
    tr->hits[t] = confirmed ? 5u : 1u;
    tr->unmatched[t] = 0;
    tr->lost[t] = (float)(tr->unmatched[t]);
    tr->det[t] = -1;
    tr->cls[t] = 3;
    tr->kind[t] = kind;
    tr->confirmed[t] = (uint8_t)(confirmed != 0);
    tr->cluster[t] = 0;
    tr->hist_len[t] = 1;
    tr->hist_head[t] = 0;
    tr->hist[(size_t)t * FX_H] = b;
    tr->gbest[t] = b;
    tr->gbest_fit[t] = 0.5f;
    tr->has_ref[t] = 0;
    tr->n_nei[t] = 0;
    if (id >= f->next_id)
        f->next_id = id + 1;
    return t;
}

static uint32_t add_det(fixture *f, gentrack_box b, float conf)
{
    gentrack_dets *d = &f->d;
    const uint32_t k = d->n++;
    assert_true(k < d->cap);
    d->box[k] = b;
    d->conf[k] = conf;
    d->cls[k] = 40 + (int32_t)k;
    d->src[k] = k;
    d->track[k] = -1;
    d->has_desc[k] = 0;
    return k;
}

static void match(fixture *f, uint32_t t, uint32_t k)
{
    f->tr.det[t] = (int32_t)k;
    f->d.track[k] = (int32_t)t;
}

static void set_neighbours(fixture *f, uint32_t t, const uint32_t *nei, uint32_t n)
{
    uint32_t k;
    assert_true(n <= GENTRACK_MAX_NEIGHBOURS);
    for (k = 0; k < n; k++)
        f->tr.nei[t * GENTRACK_MAX_NEIGHBOURS + k] = (uint16_t)nei[k];
    f->tr.n_nei[t] = (uint8_t)n;
}

static void run_update(fixture *f)
{
    gentrack_update_ctx *c = &f->uc;
    c->cfg = &f->cfg;
    c->tr = &f->tr;
    c->d = &f->d;
    c->events = f->ev;
    c->event_cap = (uint32_t)(sizeof(f->ev) / sizeof(f->ev[0]));
    c->n_events = 0;
    c->next_id = &f->next_id;
    c->ctr = &f->ctr;
    c->remove = f->remove;
    c->desc_len = 0;
    c->coast_frames = gentrack_coast_frames(&f->cfg);
    c->steps = 1.0f;
    gentrack_update_tracks(c);
}

static uint32_t count_events(const fixture *f, uint32_t id, gentrack_event_kind kind)
{
    uint32_t i, n = 0;
    for (i = 0; i < f->uc.n_events; i++)
        if (f->ev[i].id == id && f->ev[i].kind == (uint32_t)kind)
            n++;
    return n;
}

static uint32_t count_kind(const fixture *f, gentrack_event_kind kind)
{
    uint32_t i, n = 0;
    for (i = 0; i < f->uc.n_events; i++)
        if (f->ev[i].kind == (uint32_t)kind)
            n++;
    return n;
}

static void assert_box_eq(gentrack_box got, gentrack_box want)
{
    assert_feq(got.u, want.u);
    assert_feq(got.v, want.v);
    assert_feq(got.w, want.w);
    assert_feq(got.h, want.h);
}

/* ---- reference formulas (double, written from the paper) ------------------- */

/* eq.1 constraint: V in [-vmax, vmax], NaN -> 0. */
static double clamp_ref(double v, double m)
{
    if (v != v)
        return 0.0;
    return v > m ? m : (v < -m ? -m : v);
}

/* eq.3 f_m: 1 - min(|a - b| / d_om, 1) over (u, v, w, h). */
static double fm_ref(const double a[4], const double b[4], double d_om)
{
    double s = 0.0, d;
    int k;
    if (!(d_om > 0.0) || d_om - d_om != 0.0)
        return 0.0;
    for (k = 0; k < 4; k++)
        s += (a[k] - b[k]) * (a[k] - b[k]);
    d = sqrt(s) / d_om;
    return d >= 1.0 ? 0.0 : 1.0 - d;
}

static double diag_ref(const gentrack_box *b) { return sqrt((double)b->w * b->w + (double)b->h * b->h); }

/*
 * eq.4 for particle position x of track t with neighbours nei[0..n): the
 * position term uses centre distances against 2 * eps_nei, the velocity term
 * the particle's displacement x - X_{t-1} against each neighbour's velocity,
 * normalised by |V_s^max| = |V^max + U_V^max| of the centre components.
 */
static double social_ref(const gentrack_config *cfg, const gentrack_tracks *tr, uint32_t t,
                         const double x[4], const uint16_t *nei, uint32_t n)
{
    const gentrack_box *me = &tr->box[t];
    const double eps2 = 2.0 * cfg->neighbour_radius * diag_ref(me);
    const double vmu = (double)cfg->max_speed / cfg->frame_rate * me->w + (double)cfg->velocity_noise_bound * me->w;
    const double vmv = (double)cfg->max_speed / cfg->frame_rate * me->h + (double)cfg->velocity_noise_bound * me->h;
    const double vsmax = sqrt(vmu * vmu + vmv * vmv);
    const double pvu = x[0] - me->u, pvv = x[1] - me->v;
    double sp = 0.0, sv = 0.0;
    uint32_t k;
    if (n == 0)
        return 1.0;
    for (k = 0; k < n; k++) {
        const uint32_t j = nei[k];
        const double dp = hypot(x[0] - tr->box[j].u, x[1] - tr->box[j].v);
        const double dv = hypot(pvu - tr->vel[4 * j], pvv - tr->vel[4 * j + 1]);
        sp += (dp < eps2 ? dp : eps2) / eps2;
        sv += (dv < vsmax ? dv : vsmax) / vsmax;
    }
    return (cfg->social_position_weight * sp + cfg->social_velocity_weight * sv) / n;
}

/* eq.2 motion-only (lambda_s = 0, lambda_m = 1) for particle s of track t,
 * with f^h against ref_h and f^p against the particle's prior position. */
static double fitness_ref(const gentrack_config *cfg, const gentrack_tracks *tr, const gentrack_particles *p,
                          uint32_t t, uint32_t s, const gentrack_box *ref_h)
{
    const uint32_t i = t * p->per_target + s;
    const double d_om = cfg->fitness_motion_range * diag_ref(&tr->box[t]);
    double x[4], px[4], rh[4];
    int k;
    for (k = 0; k < 4; k++) {
        x[k] = p->x[k][i];
        px[k] = p->prev_x[k][i];
    }
    rh[0] = ref_h->u;
    rh[1] = ref_h->v;
    rh[2] = ref_h->w;
    rh[3] = ref_h->h;
    return cfg->fitness_history_weight * fm_ref(x, rh, d_om) + cfg->fitness_personal_weight * fm_ref(x, px, d_om) +
           cfg->fitness_social_weight * social_ref(cfg, tr, t, x, &tr->nei[t * GENTRACK_MAX_NEIGHBOURS], tr->n_nei[t]);
}

static double overlap_ref(double c1, double l1, double c2, double l2)
{
    const double lo = fmax(c1 - 0.5 * l1, c2 - 0.5 * l2), hi = fmin(c1 + 0.5 * l1, c2 + 0.5 * l2);
    return hi > lo ? hi - lo : 0.0;
}

/* eq.6: sigma_u * (1 - IoU_comb) + sigma_d * C_d with IoU_comb = (1 - wh)
 * IoU_2D + wh IoU_height and C_d = min(1, |c_a - c_b| / mean diagonal). */
static double motion_cost_ref(const gentrack_config *cfg, const gentrack_box *a, const gentrack_box *b)
{
    const double ix = overlap_ref(a->u, a->w, b->u, b->w), iy = overlap_ref(a->v, a->h, b->v, b->h);
    const double inter = ix * iy;
    const double iou = inter / ((double)a->w * a->h + (double)b->w * b->h - inter);
    const double iouh = iy / ((double)a->h + b->h - iy);
    const double wh = cfg->iou_height_weight;
    const double comb = (1.0 - wh) * iou + wh * iouh;
    const double dist = hypot((double)a->u - b->u, (double)a->v - b->v);
    double cd = dist / (0.5 * (diag_ref(a) + diag_ref(b)));
    if (cd > 1.0)
        cd = 1.0;
    return cfg->cost_iou_weight * (1.0 - comb) + cfg->cost_distance_weight * cd;
}

/* eq.7 Delta_t with sigma = eta * max_age. */
static double weak_delta_ref(const gentrack_config *cfg, uint32_t l, double f_g, double de)
{
    /* sigma = eta d_max, d_max = weak_max_age_s in frames (rounded up) */
    const double sigma = (double)cfg->penalty_onset * ceil((double)cfg->weak_max_age_s * cfg->frame_rate - 1e-3);
    return (1.0 - exp(-(double)l * l / (2.0 * sigma * sigma))) * (1.0 - f_g + de);
}

/* ====================================================================== */
/* eq.1: sampling                                                          */
/* ====================================================================== */

static void test_clamp_velocity(void **state)
{
    gentrack_config cfg;
    gentrack_motion_bounds mb;
    const gentrack_box b = box(100.0f, 100.0f, 40.0f, 80.0f);
    float v[4];
    (void)state;
    gentrack_config_default(&cfg);
    cfg.max_speed = 7.5f; /* 0.25 box per frame at 30 fps */
    cfg.box_noise_bound = 0.5f;
    cfg.velocity_noise_bound = 2.0f;
    gentrack_motion_bounds_of(&cfg, &b, &mb);
    /* bounds scale with (w, h, w, h) */
    assert_feq(mb.max_speed[0], 10.0f);
    assert_feq(mb.max_speed[1], 20.0f);
    assert_feq(mb.max_speed[2], 10.0f);
    assert_feq(mb.max_speed[3], 20.0f);
    assert_feq(mb.ux[0], 20.0f);
    assert_feq(mb.ux[1], 40.0f);
    assert_feq(mb.uv[2], 80.0f);
    assert_feq(mb.uv[3], 160.0f);

    /* NaN -> 0, +inf -> +vmax, -inf -> -vmax */
    v[0] = NAN;
    v[1] = INFINITY;
    v[2] = -INFINITY;
    v[3] = -NAN;
    gentrack_clamp_velocity(v, &mb);
    assert_feq(v[0], 0.0f);
    assert_feq(v[1], 20.0f);
    assert_feq(v[2], -10.0f);
    assert_feq(v[3], 0.0f);

    /* in range: unchanged, bit for bit (incl. the bounds themselves) */
    v[0] = 9.99f;
    v[1] = -19.5f;
    v[2] = 0.0f;
    v[3] = 20.0f;
    gentrack_clamp_velocity(v, &mb);
    assert_feq(v[0], 9.99f);
    assert_feq(v[1], -19.5f);
    assert_feq(v[2], 0.0f);
    assert_feq(v[3], 20.0f);

    /* out of range: onto the bound */
    v[0] = 10.5f;
    v[1] = -1e30f;
    v[2] = -10.001f;
    v[3] = FLT_MAX;
    gentrack_clamp_velocity(v, &mb);
    assert_feq(v[0], 10.0f);
    assert_feq(v[1], -20.0f);
    assert_feq(v[2], -10.0f);
    assert_feq(v[3], 20.0f);
}

static void pso_ctx_motion_only(fixture *f, gentrack_pso_ctx *c);

/* Over many seeds, every particle of eq.1 lies in the box the equation
 * allows: V_s = clamp(V + eps_v U_V) with |U_V| < U_V^max, so V_s lies in
 * [clamp(V - eps_v U_V^max), clamp(V + eps_v U_V^max)] (clamp is monotone),
 * and X_s - X - lambda_v V_s is within lambda_x eps_x U_X^max. */
static void test_sample_bounds_many_seeds(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box X = box(320.0f, 240.0f, 40.0f, 80.0f);
    /* in range, and out of range on u and v (clamping active) */
    const float Vs[2][4] = {{3.0f, -2.0f, 0.5f, -1.0f}, {50.0f, -19.5f, -9.0f, 25.0f}};
    uint32_t seed, s, vi;
    int k;
    cfg->box_noise = 0.2f;
    cfg->velocity_noise = 0.1f;
    cfg->noise_share = 0.4f;
    cfg->velocity_share = 0.6f;
    for (vi = 0; vi < 2; vi++) {
        const float *V = Vs[vi];
        double lo[4], hi[4];
        for (k = 0; k < 4; k++) {
            const double vm = (double)(cfg->max_speed / cfg->frame_rate) * (k % 2 ? X.h : X.w);
            const double uv = cfg->velocity_noise_bound * (k % 2 ? X.h : X.w);
            const double ux = cfg->box_noise_bound * (k % 2 ? X.h : X.w);
            const double sx = (double)cfg->noise_share * cfg->box_noise * ux;
            lo[k] = cfg->velocity_share * clamp_ref(V[k] - cfg->velocity_noise * uv, vm) - sx - 1e-3;
            hi[k] = cfg->velocity_share * clamp_ref(V[k] + cfg->velocity_noise * uv, vm) + sx + 1e-3;
        }
        for (seed = 0; seed < 300; seed++) {
            gentrack_lanes rng;
            gentrack_lanes_seed(&rng, 1000u + seed, 7u);
            /* sentinel in track 0's slots: sampling track 1 must not touch
             * them; stale PSO state in track 1's */
            for (s = 0; s < FX_S; s++) {
                f->p.x[0][s] = -12345.0f;
                for (k = 0; k < 4; k++) {
                    f->p.vx[k][FX_S + s] = 3.0f;
                    f->p.bx[k][FX_S + s] = -1.0f;
                    f->p.prev_x[k][FX_S + s] = -2.0f;
                }
            }
            gentrack_sample_particles(cfg, &rng, &X, V, &f->p, 1, 1.0f);
            for (s = 0; s < FX_S; s++) {
                const uint32_t i = FX_S + s;
                const float base[4] = {X.u, X.v, X.w, X.h};
                assert_feq(f->p.x[0][s], -12345.0f);
                for (k = 0; k < 4; k++) {
                    const double dx = (double)f->p.x[k][i] - base[k];
                    if (!(dx >= lo[k] && dx <= hi[k])) {
                        print_error("seed %u particle %u comp %d: X_s - X = %g outside [%g, %g]\n",
                                    (unsigned)seed, (unsigned)s, k, dx, lo[k], hi[k]);
                        fail();
                    }
                    /* sampling writes positions only; the swarm starts in pso_init */
                    assert_feq(f->p.bx[k][i], -1.0f);
                    assert_feq(f->p.prev_x[k][i], -2.0f);
                    assert_feq(f->p.vx[k][i], 3.0f);
                }
                assert_true(f->p.x[2][i] >= GENTRACK_MIN_SIDE);
                assert_true(f->p.x[3][i] >= GENTRACK_MIN_SIDE);
            }
            if (seed == 0) {
                /* personal best = position, prior = position, PSO velocity 0 */
                gentrack_pso_ctx c;
                pso_ctx_motion_only(f, &c);
                f->tr.n = 2;
                f->tr.box[1] = X;
                f->tr.pred[1] = X;
                gentrack_pso_init(&c, 1);
                for (s = 0; s < FX_S; s++)
                    for (k = 0; k < 4; k++) {
                        const uint32_t i = FX_S + s;
                        assert_feq(f->p.bx[k][i], f->p.x[k][i]);
                        assert_feq(f->p.prev_x[k][i], f->p.x[k][i]);
                        assert_feq(f->p.vx[k][i], 0.0f);
                    }
                f->tr.n = 0;
            }
        }
    }
}

/* eps_x = 0 makes V_s observable: V_s = (X_s - X) / lambda_v. Then
 * |V_s - V| <= eps_v U_V^max before clamping, and |V_s| <= V^max. */
static void test_sample_velocity_bounds(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box X = box(320.0f, 240.0f, 40.0f, 80.0f);
    /* u, v well inside; w, h next to V^max = (10, 20) so the clamp engages */
    const float V[4] = {3.0f, -2.0f, 9.0f, -19.0f};
    double vmin[4] = {1e9, 1e9, 1e9, 1e9}, vmax_seen[4] = {-1e9, -1e9, -1e9, -1e9};
    uint32_t seed, s, clamped = 0;
    int k;
    cfg->box_noise = 0.0f;
    cfg->velocity_noise = 0.1f;
    for (seed = 0; seed < 300; seed++) {
        gentrack_lanes rng;
        gentrack_lanes_seed(&rng, 77u * seed + 5u, 1u);
        gentrack_sample_particles(cfg, &rng, &X, V, &f->p, 0, 1.0f);
        for (s = 0; s < FX_S; s++) {
            const float base[4] = {X.u, X.v, X.w, X.h};
            for (k = 0; k < 4; k++) {
                const double sz = k % 2 ? X.h : X.w;
                const double vs = ((double)f->p.x[k][s] - base[k]) / cfg->velocity_share;
                const double vm = (double)(cfg->max_speed / cfg->frame_rate) * sz;
                assert_true(fabs(vs - V[k]) <= cfg->velocity_noise * cfg->velocity_noise_bound * sz + 1e-3);
                assert_true(fabs(vs) <= vm + 1e-3);
                if (fabs(fabs(vs) - vm) <= 1e-3)
                    clamped++;
                vmin[k] = fmin(vmin[k], vs);
                vmax_seen[k] = fmax(vmax_seen[k], vs);
            }
        }
    }
    /* the exploration really explores, and the clamp was exercised */
    for (k = 0; k < 2; k++)
        assert_true(vmax_seen[k] - vmin[k] > cfg->velocity_noise * cfg->velocity_noise_bound * (k % 2 ? X.h : X.w));
    assert_true(clamped > 0);
}

/* eps_v = 0: V_s = clamp(V) exactly, so |X_s - X - lambda_v clamp(V)| is
 * within lambda_x eps_x U_X^max. */
static void test_sample_state_bounds(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box X = box(500.0f, 300.0f, 60.0f, 120.0f);
    const float V[4] = {4.0f, -100.0f, 1.0f, 0.0f}; /* v is clamped to -30 */
    double spread = 0.0;
    uint32_t seed, s;
    int k;
    cfg->box_noise = 0.3f;
    cfg->velocity_noise = 0.0f;
    for (seed = 0; seed < 300; seed++) {
        gentrack_lanes rng;
        gentrack_lanes_seed(&rng, 0xabcdefu + seed, 3u);
        gentrack_sample_particles(cfg, &rng, &X, V, &f->p, 0, 1.0f);
        for (s = 0; s < FX_S; s++) {
            const float base[4] = {X.u, X.v, X.w, X.h};
            for (k = 0; k < 4; k++) {
                const double sz = k % 2 ? X.h : X.w;
                const double vs = clamp_ref(V[k], (double)(cfg->max_speed / cfg->frame_rate) * sz);
                const double r = (double)f->p.x[k][s] - base[k] - cfg->velocity_share * vs;
                assert_true(fabs(r) <= (double)cfg->noise_share * cfg->box_noise * cfg->box_noise_bound * sz + 1e-3);
                spread = fmax(spread, fabs(r));
            }
        }
    }
    assert_true(spread > 1.0); /* the perturbation is not identically zero */
}

/* eps_x = eps_v = 0: X_s = X + lambda_v * clamp(V), bit for bit. */
static void test_sample_zero_exploration(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box X = box(320.0f, 240.0f, 40.0f, 80.0f);
    const float V[4] = {100.0f, -100.0f, 0.5f, NAN};
    gentrack_lanes rng;
    uint32_t s;
    cfg->box_noise = 0.0f;
    cfg->velocity_noise = 0.0f;
    cfg->noise_share = 0.5f;
    cfg->velocity_share = 0.5f;
    gentrack_lanes_seed(&rng, 42u, 0u);
    gentrack_sample_particles(cfg, &rng, &X, V, &f->p, 2, 1.0f);
    /* V^max = 0.25 * (40, 80, 40, 80): clamp(V) = (10, -20, 0.5, 0) */
    for (s = 0; s < FX_S; s++) {
        const uint32_t i = 2 * FX_S + s;
        assert_feq(f->p.x[0][i], 325.0f);
        assert_feq(f->p.x[1][i], 230.0f);
        assert_feq(f->p.x[2][i], 40.25f);
        assert_feq(f->p.x[3][i], 80.0f);
    }
}

/* Sizes never go below GENTRACK_MIN_SIDE, even for a shrinking tiny box. */
static void test_sample_min_side(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box X = box(50.0f, 50.0f, 1.5f, 1.2f);
    const float V[4] = {0.0f, 0.0f, -10.0f, -10.0f};
    uint32_t seed, s, at_floor = 0;
    cfg->box_noise = 1.0f;
    cfg->velocity_noise = 1.0f;
    for (seed = 0; seed < 100; seed++) {
        gentrack_lanes rng;
        gentrack_lanes_seed(&rng, seed, 9u);
        gentrack_sample_particles(cfg, &rng, &X, V, &f->p, 0, 1.0f);
        for (s = 0; s < FX_S; s++) {
            assert_true(f->p.x[2][s] >= GENTRACK_MIN_SIDE);
            assert_true(f->p.x[3][s] >= GENTRACK_MIN_SIDE);
            at_floor += f->p.x[2][s] == GENTRACK_MIN_SIDE;
            at_floor += f->p.x[3][s] == GENTRACK_MIN_SIDE;
        }
    }
    assert_true(at_floor > 0);
}

static void test_sample_deterministic(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box X = box(320.0f, 240.0f, 40.0f, 80.0f);
    const float V[4] = {1.0f, 2.0f, 0.0f, 0.0f};
    float first[4][FX_S];
    gentrack_lanes r1, r2, r3;
    int k, differs = 0;
    cfg->box_noise = 0.2f;
    cfg->velocity_noise = 0.1f;
    gentrack_lanes_seed(&r1, 2024u, 0u);
    gentrack_sample_particles(cfg, &r1, &X, V, &f->p, 0, 1.0f);
    for (k = 0; k < 4; k++)
        memcpy(first[k], f->p.x[k], sizeof(first[k]));
    gentrack_lanes_seed(&r2, 2024u, 0u);
    gentrack_sample_particles(cfg, &r2, &X, V, &f->p, 0, 1.0f);
    for (k = 0; k < 4; k++)
        assert_memory_equal(first[k], f->p.x[k], sizeof(first[k]));
    /* both generators advanced identically */
    assert_memory_equal(&r1, &r2, sizeof(r1));
    gentrack_lanes_seed(&r3, 2025u, 0u);
    gentrack_sample_particles(cfg, &r3, &X, V, &f->p, 0, 1.0f);
    for (k = 0; k < 4; k++)
        differs |= memcmp(first[k], f->p.x[k], sizeof(first[k])) != 0;
    assert_true(differs);
}

/* ====================================================================== */
/* eq.2-4: PSO                                                             */
/* ====================================================================== */

static void test_pso_constriction(void **state)
{
    const float cs[][2] = {{2.05f, 2.05f}, {2.5f, 2.0f}, {3.0f, 3.0f}, {2.1f, 2.0f}};
    size_t i;
    (void)state;
    /* the Clerc-Kennedy value */
    assert_near(gentrack_pso_constriction(2.05f, 2.05f), 0.72984, 1e-4);
    for (i = 0; i < sizeof(cs) / sizeof(cs[0]); i++) {
        const double phi = (double)cs[i][0] + cs[i][1];
        const double chi = 2.0 / fabs(2.0 - phi - sqrt(phi * phi - 4.0 * phi));
        const float got = gentrack_pso_constriction(cs[i][0], cs[i][1]);
        assert_near(got, chi, 1e-5);
        assert_true(got > 0.0f && got < 1.0f);
    }
}

static void test_fitness_motion(void **state)
{
    const float z[4] = {0, 0, 0, 0};
    const float a[4] = {10.0f, 20.0f, 30.0f, 40.0f};
    const float half[4] = {3.0f, 4.0f, 0.0f, 0.0f};    /* |.| = 5 */
    const float far[4] = {9.0f, 12.0f, 0.0f, 0.0f};    /* |.| = 15 */
    const float edge[4] = {6.0f, 8.0f, 0.0f, 0.0f};    /* |.| = 10 */
    const float all4a[4] = {1.0f, 2.0f, 3.0f, 4.0f};
    const float all4b[4] = {2.0f, 3.0f, 4.0f, 5.0f};   /* |.| = 2 */
    (void)state;
    assert_feq(gentrack_fitness_motion(a, a, 10.0f), 1.0f);
    assert_near(gentrack_fitness_motion(z, half, 10.0f), 0.5, 1e-6);
    assert_near(gentrack_fitness_motion(half, z, 10.0f), 0.5, 1e-6);
    assert_near(gentrack_fitness_motion(all4a, all4b, 8.0f), 0.75, 1e-6);
    assert_feq(gentrack_fitness_motion(z, far, 10.0f), 0.0f);
    assert_feq(gentrack_fitness_motion(z, edge, 10.0f), 0.0f);
    /* d_om <= 0 or not finite: 0, even for equal inputs */
    assert_feq(gentrack_fitness_motion(a, a, 0.0f), 0.0f);
    assert_feq(gentrack_fitness_motion(a, a, -1.0f), 0.0f);
    assert_feq(gentrack_fitness_motion(a, a, NAN), 0.0f);
    assert_feq(gentrack_fitness_motion(a, a, INFINITY), 0.0f);
}

static void test_cosine(void **state)
{
    const float e1[3] = {1, 0, 0}, e2[3] = {0, 1, 0}, zero[3] = {0, 0, 0};
    const float p[3] = {1, 2, 3}, p2[3] = {2, 4, 6}, q[3] = {3, 0, 1};
    uint64_t rs = 99;
    int it;
    (void)state;
    assert_feq(gentrack_cosine(e1, e2, 3), 0.0f);
    assert_near(gentrack_cosine(p, p, 3), 1.0, 1e-6);
    assert_near(gentrack_cosine(p, p2, 3), 1.0, 1e-6);
    assert_near(gentrack_cosine(p, q, 3), 6.0 / (sqrt(14.0) * sqrt(10.0)), 1e-6);
    assert_feq(gentrack_cosine(p, zero, 3), 0.0f);
    assert_feq(gentrack_cosine(zero, p, 3), 0.0f);
    assert_feq(gentrack_cosine(zero, zero, 3), 0.0f);
    assert_feq(gentrack_cosine(p, p, 0), 0.0f);
    for (it = 0; it < 200; it++) {
        float a[16], b[16];
        double ab = 0, aa = 0, bb = 0;
        uint32_t n = 1 + (uint32_t)(sm_next(&rs) % 16), k;
        float c;
        for (k = 0; k < n; k++) {
            a[k] = sm_next(&rs) % 4 ? sm_range(&rs, 0.0, 10.0) : 0.0f;
            b[k] = sm_next(&rs) % 4 ? sm_range(&rs, 0.0, 10.0) : 0.0f;
            ab += (double)a[k] * b[k];
            aa += (double)a[k] * a[k];
            bb += (double)b[k] * b[k];
        }
        c = gentrack_cosine(a, b, n);
        assert_true(c >= 0.0f && c <= 1.0f);
        assert_near(c, aa > 0 && bb > 0 ? ab / sqrt(aa * bb) : 0.0, 1e-5);
    }
}

/* Hand case: track 0 of size 30 x 40 (diagonal 50, eps_nei = 50 with
 * nei_radius 1) at (100, 100); neighbours sorted by distance. */
static void test_find_neighbours_hand(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    uint32_t k;
    f->cfg.neighbour_radius = 1.0f;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);  /* 0: the target */
    add_track(f, 2, box(130, 141, 30, 40), 1, GENTRACK_TRACK_STRONG);  /* 1: d = 50.6: outside */
    add_track(f, 3, box(110, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);  /* 2: d = 10 */
    add_track(f, 4, box(100, 70, 30, 40), 1, GENTRACK_TRACK_STRONG);   /* 3: d = 30 */
    add_track(f, 5, box(200, 200, 30, 40), 1, GENTRACK_TRACK_STRONG);  /* 4: far */
    add_track(f, 6, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);  /* 5: d = 0 (same centre) */
    add_track(f, 7, box(80, 120, 30, 40), 1, GENTRACK_TRACK_STRONG);   /* 6: d = 28.28 */
    add_track(f, 8, box(100, 149.9f, 2, 2), 1, GENTRACK_TRACK_STRONG); /* 7: d = 49.9 */
    gentrack_find_neighbours(&f->cfg, tr);
    {
        const uint32_t want[] = {5, 2, 6, 3, 7};
        assert_int_equal(tr->n_nei[0], 5);
        for (k = 0; k < 5; k++)
            assert_int_equal(tr->nei[k], want[k]);
    }
    /* track 7 is tiny (diagonal 2.83): it sees nobody; track 0 sees it */
    assert_int_equal(tr->n_nei[7], 0);
    /* no track lists itself */
    for (k = 0; k < tr->n; k++) {
        uint32_t j;
        for (j = 0; j < tr->n_nei[k]; j++)
            assert_int_not_equal(tr->nei[k * GENTRACK_MAX_NEIGHBOURS + j], k);
    }
}

/* Random scenes against a brute-force reference: only tracks within
 * nei_radius * own diagonal, nearest first, at most GENTRACK_MAX_NEIGHBOURS. */
static void test_find_neighbours_reference(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    uint64_t rs = 12345;
    int scene, full_lists = 0;
    f->cfg.neighbour_radius = 1.5f;
    for (scene = 0; scene < 200; scene++) {
        uint32_t i, j;
        tr->n = 0;
        f->next_id = 1;
        for (i = 0; i < FX_T; i++)
            add_track(f, i + 1,
                      box(sm_range(&rs, 0, 160), sm_range(&rs, 0, 160), sm_range(&rs, 5, 60),
                          sm_range(&rs, 5, 60)),
                      1, GENTRACK_TRACK_STRONG);
        gentrack_find_neighbours(&f->cfg, tr);
        for (i = 0; i < tr->n; i++) {
            const double eps = f->cfg.neighbour_radius * diag_ref(&tr->box[i]);
            uint32_t cand[FX_T], nc = 0, a, b, want_n, ambiguous = 0;
            double dist[FX_T] = {0};
            for (j = 0; j < tr->n; j++) {
                const double d = hypot((double)tr->box[j].u - tr->box[i].u, (double)tr->box[j].v - tr->box[i].v);
                if (j == i)
                    continue;
                if (fabs(d - eps) < 1e-3)
                    ambiguous = 1;
                if (d < eps) {
                    cand[nc] = j;
                    dist[j] = d;
                    nc++;
                }
            }
            if (ambiguous)
                continue;
            /* sort candidates by distance */
            for (a = 1; a < nc; a++)
                for (b = a; b > 0 && dist[cand[b - 1]] > dist[cand[b]]; b--) {
                    const uint32_t t = cand[b];
                    cand[b] = cand[b - 1];
                    cand[b - 1] = t;
                }
            want_n = nc < GENTRACK_MAX_NEIGHBOURS ? nc : GENTRACK_MAX_NEIGHBOURS;
            full_lists += nc > GENTRACK_MAX_NEIGHBOURS;
            assert_int_equal(tr->n_nei[i], want_n);
            for (a = 0; a < want_n; a++) {
                const uint32_t got = tr->nei[i * GENTRACK_MAX_NEIGHBOURS + a];
                assert_int_not_equal(got, i);
                /* equal distances may come in either order */
                if (got != cand[a]) {
                    const double dg = hypot((double)tr->box[got].u - tr->box[i].u,
                                            (double)tr->box[got].v - tr->box[i].v);
                    assert_near(dg, dist[cand[a]], 1e-4);
                }
            }
        }
    }
    assert_true(full_lists > 0); /* the cap of 8 was exercised */
}

/* The sorted, windowed search gives exactly the lists of the all-pairs
 * search in the same float arithmetic (kept here as the reference), on
 * lattice scenes full of equal distances and with non-finite boxes. */
static void test_find_neighbours_same_as_all_pairs(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    uint64_t rs = 777;
    int scene, ties = 0;
    f->cfg.neighbour_radius = 2.0f;
    for (scene = 0; scene < 2000; scene++) {
        uint32_t i, j, k;
        tr->n = 0;
        f->next_id = 1;
        for (i = 0; i < FX_T; i++) {
            gentrack_box b = box(10.0f * (float)(int)sm_range(&rs, 0, 8), 10.0f * (float)(int)sm_range(&rs, 0, 8),
                                 sm_range(&rs, 0, 1) < 0.5 ? 6.0f : 8.0f, 8.0f);
            const double odd = sm_range(&rs, 0, 1);
            if (odd < 0.03)
                b.u = NAN;
            else if (odd < 0.06)
                b.v = INFINITY;
            else if (odd < 0.08)
                b.w = INFINITY; /* eps = inf: every finite track is a neighbour */
            else if (odd < 0.10)
                b.u = -INFINITY;
            add_track(f, i + 1, b, 1, GENTRACK_TRACK_STRONG);
        }
        gentrack_find_neighbours(&f->cfg, tr);
        for (i = 0; i < tr->n; i++) {
            const gentrack_box *a = &tr->box[i];
            const float eps = f->cfg.neighbour_radius * gentrack_box_diag(a);
            float best[GENTRACK_MAX_NEIGHBOURS];
            uint32_t want[GENTRACK_MAX_NEIGHBOURS], n = 0;
            for (j = 0; j < tr->n; j++) {
                const float du = tr->box[j].u - a->u, dv = tr->box[j].v - a->v;
                const float d = sqrtf(du * du + dv * dv);
                if (j == i || !(d < eps))
                    continue;
                if (n == GENTRACK_MAX_NEIGHBOURS && d >= best[n - 1])
                    continue;
                k = n < GENTRACK_MAX_NEIGHBOURS ? n++ : n - 1;
                while (k > 0 && best[k - 1] > d) {
                    best[k] = best[k - 1];
                    want[k] = want[k - 1];
                    k--;
                }
                if (k > 0 && best[k - 1] == d)
                    ties++;
                best[k] = d;
                want[k] = j;
            }
            assert_int_equal(tr->n_nei[i], n);
            for (k = 0; k < n; k++)
                assert_int_equal(tr->nei[i * GENTRACK_MAX_NEIGHBOURS + k], want[k]);
        }
    }
    assert_true(ties > 100); /* the scenes did exercise equal distances */
}

static void pso_ctx_motion_only(fixture *f, gentrack_pso_ctx *c)
{
    c->cfg = &f->cfg;
    c->tr = &f->tr;
    c->p = &f->p;
    c->desc_len = 0;
    c->fitness_appearance_weight = 0.0f;
    c->fitness_motion_weight = 1.0f;
    c->chi = gentrack_pso_constriction(f->cfg.pso_cognitive, f->cfg.pso_social);
    c->steps = 1.0f;
}

/* eq.4 by hand. Target 0: (100, 100, 30, 40): diagonal 50, eps_nei = 50,
 * 2 eps_nei = 100; V^max + U_V^max = (0.25 + 1) * (30, 40) = (37.5, 50),
 * |V_s^max| = 62.5 (default vmax 0.25, umax_v 1, xi_p 0.7, xi_v 0.3). */
static void test_fitness_social_hand(void **state)
{
    fixture *f = *state;
    gentrack_pso_ctx c;
    const float x[4] = {110.0f, 100.0f, 30.0f, 40.0f}; /* displacement (10, 0) */
    const float x2[4] = {100.0f, 100.0f, 30.0f, 40.0f}; /* at X_{t-1} */
    uint32_t nei[2];
    double want;
    assert_near(f->cfg.social_position_weight, 0.7, 1e-7);
    assert_near(f->cfg.max_speed / f->cfg.frame_rate, 0.25, 1e-7);
    assert_near(f->cfg.velocity_noise_bound, 1.0, 1e-7);
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 2, box(130, 140, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 3, box(70, 60, 20, 20), 1, GENTRACK_TRACK_STRONG);
    f->tr.vel[4 * 1 + 0] = 2.0f;
    f->tr.vel[4 * 1 + 1] = -1.0f;
    f->tr.vel[4 * 2 + 0] = -40.0f;
    f->tr.vel[4 * 2 + 1] = -50.0f;
    pso_ctx_motion_only(f, &c);

    /* N = 0: 1 */
    assert_feq(gentrack_fitness_social(&c, 0, x), 1.0f);

    /* N = 1, neighbour 1 at (130, 140), velocity (2, -1):
     * |p - X_j| = |(-20, -40)| = sqrt(2000); |v - V_j| = |(8, 1)| = sqrt(65) */
    nei[0] = 1;
    set_neighbours(f, 0, nei, 1);
    want = 0.7 * sqrt(2000.0) / 100.0 + 0.3 * sqrt(65.0) / 62.5;
    assert_near(gentrack_fitness_social(&c, 0, x), want, 1e-6);

    /* N = 2, neighbour 2 at (70, 60), velocity (-40, -50):
     * |p - X_j| = |(40, 40)| = sqrt(3200); |v - V_j| = |(50, 50)| = 70.7 > 62.5 -> 1 */
    nei[1] = 2;
    set_neighbours(f, 0, nei, 2);
    want = (0.7 * (sqrt(2000.0) + sqrt(3200.0)) / 100.0 + 0.3 * (sqrt(65.0) / 62.5 + 1.0)) / 2.0;
    assert_near(gentrack_fitness_social(&c, 0, x), want, 1e-6);

    /* position term saturates at 2 eps_nei: particle at X_{t-1}, neighbour
     * 2 moved 150 px away -> min(|.|, 100) / 100 = 1 */
    f->tr.box[2].u = 100.0f;
    f->tr.box[2].v = 250.0f;
    nei[0] = 2;
    set_neighbours(f, 0, nei, 1);
    /* |v - V_j| = |(0, 0) - (-40, -50)| = 64.03 > 62.5 -> 1 */
    assert_near(gentrack_fitness_social(&c, 0, x2), 0.7 * 1.0 + 0.3 * 1.0, 1e-6);

    /* and against the reference formula with the same inputs */
    {
        const double xd[4] = {110, 100, 30, 40};
        nei[0] = 1;
        nei[1] = 2;
        set_neighbours(f, 0, nei, 2);
        assert_near(gentrack_fitness_social(&c, 0, x), social_ref(&f->cfg, &f->tr, 0, xd, &f->tr.nei[0], 2), 1e-6);
    }
}

/* eq.2 with lambda_s = 0, lambda_m = 1: sigma_h f_m(x, ref) + sigma_p
 * f_m(x, prior) + sigma_i f_i. The prediction equals X_{t-1} here, so the
 * history reference is the paper's "previous optimal state" either way. */
static void test_fitness_eq2_motion_only(void **state)
{
    fixture *f = *state;
    gentrack_pso_ctx c;
    const uint32_t nei[2] = {1, 2};
    uint64_t rs = 4242;
    uint32_t s;
    f->p.per_target = 6;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 2, box(120, 110, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 3, box(90, 80, 25, 50), 1, GENTRACK_TRACK_STRONG);
    f->tr.vel[4] = 1.0f;
    f->tr.vel[9] = -2.0f;
    set_neighbours(f, 0, nei, 2);
    pso_ctx_motion_only(f, &c);

    /* hand case: particle 0 on X_{t-1} and on its prior position:
     * f_h = f_p = 1; f_i as in the social test's formula */
    for (s = 0; s < 6; s++) {
        const uint32_t i = s;
        int k;
        for (k = 0; k < 4; k++) {
            const float base[4] = {100, 100, 30, 40};
            f->p.x[k][i] = s == 0 ? base[k] : base[k] + sm_range(&rs, -15, 15);
            f->p.prev_x[k][i] = s == 0 ? base[k] : f->p.x[k][i] + sm_range(&rs, -10, 10);
        }
    }
    {
        /* social for x = X_{t-1}: displacement 0; neighbour 1 at (120, 110)
         * vel (1, 0): dp = sqrt(500), dv = 1; neighbour 2 at (90, 80) vel
         * (0, -2): dp = sqrt(500), dv = 2; 2 eps = 100, |V_s^max| = 62.5 */
        const double fi = (0.7 * 2.0 * sqrt(500.0) / 100.0 + 0.3 * (1.0 + 2.0) / 62.5) / 2.0;
        const double want = 0.5 * 1.0 + 0.3 * 1.0 + 0.2 * fi;
        assert_near(gentrack_fitness(&c, 0, 0), want, 1e-6);
    }
    for (s = 0; s < 6; s++)
        assert_near(gentrack_fitness(&c, 0, s), fitness_ref(&f->cfg, &f->tr, &f->p, 0, s, &f->tr.box[0]), 1e-5);
    /* a track without neighbours: f_i = 1 */
    f->tr.n_nei[0] = 0;
    assert_near(gentrack_fitness(&c, 0, 0), 0.5 + 0.3 + 0.2, 1e-6);
}

/* The history term is measured against tr->pred (the track's
 * constant-velocity prediction X_{t-1} + V), as pso.c documents. */
static void test_fitness_history_reference(void **state)
{
    fixture *f = *state;
    gentrack_pso_ctx c;
    int k;
    f->p.per_target = 1;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    f->tr.pred[0] = box(105, 100, 30, 40);
    pso_ctx_motion_only(f, &c);
    for (k = 0; k < 4; k++) {
        const float pos[4] = {105, 100, 30, 40};
        f->p.x[k][0] = pos[k];
        f->p.prev_x[k][0] = pos[k];
    }
    /* on the prediction: f_h = 1, f_p = 1, f_i = 1 */
    assert_near(gentrack_fitness(&c, 0, 0), 1.0, 1e-6);
    assert_near(gentrack_fitness(&c, 0, 0), fitness_ref(&f->cfg, &f->tr, &f->p, 0, 0, &f->tr.pred[0]), 1e-6);
}

/* One move: |PSO velocity| <= V_s^max = V^max + U_V^max per component, the
 * new position is old + velocity (sizes floored), the prior is remembered;
 * then evaluate never lowers a personal best and gbest is the best one. */
/* S particles per track: 8 is one partial chunk, 20 a whole chunk of
 * GENTRACK_PARTICLE_CHUNK (16) and a partial one. */
#define MOVE_MAX_S 20u

static void check_pso_move_and_evaluate(fixture *f, const uint32_t S)
{
    gentrack_pso_ctx c;
    gentrack_lanes rng;
    uint64_t rs = 777;
    float old[4][MOVE_MAX_S], oldb[4][MOVE_MAX_S], oldf[MOVE_MAX_S];
    uint32_t round, s, t;
    int k;
    f->p.per_target = S;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 2, box(140, 120, 20, 60), 1, GENTRACK_TRACK_STRONG);
    gentrack_find_neighbours(&f->cfg, &f->tr);
    pso_ctx_motion_only(f, &c);
    gentrack_lanes_seed(&rng, 31337u, 0u);
    for (round = 0; round < 40; round++) {
        for (t = 0; t < 2; t++) {
            const gentrack_box *X = &f->tr.box[t];
            const double lim[4] = {(0.25 + 1.0) * X->w, (0.25 + 1.0) * X->h, (0.25 + 1.0) * X->w,
                                   (0.25 + 1.0) * X->h};
            /* scatter particles, personal bests and the global best, some far
             * enough that the velocity limit must engage */
            for (s = 0; s < S; s++) {
                const uint32_t i = t * S + s;
                const float base[4] = {X->u, X->v, X->w, X->h};
                for (k = 0; k < 4; k++) {
                    f->p.x[k][i] = base[k] + sm_range(&rs, -20, 20);
                    if (k >= 2 && f->p.x[k][i] < 1.0f)
                        f->p.x[k][i] = 1.0f;
                    f->p.vx[k][i] = sm_range(&rs, -5, 5);
                    f->p.bx[k][i] = base[k] + sm_range(&rs, -300, 300);
                }
                f->p.bfit[i] = sm_range(&rs, 0, 1);
            }
            f->tr.gbest[t] = box(X->u + sm_range(&rs, -500, 500), X->v + sm_range(&rs, -500, 500),
                                 X->w + sm_range(&rs, -20, 200), X->h + sm_range(&rs, -30, 200));
            for (s = 0; s < S; s++)
                for (k = 0; k < 4; k++)
                    old[k][s] = f->p.x[k][t * S + s];
            gentrack_pso_move(&c, &rng, t);
            for (s = 0; s < S; s++) {
                const uint32_t i = t * S + s;
                for (k = 0; k < 4; k++) {
                    const double v = f->p.vx[k][i];
                    if (!(fabs(v) <= lim[k] * (1 + 1e-6))) {
                        print_error("round %u track %u particle %u comp %d: |v| = %g > %g\n", (unsigned)round,
                                    (unsigned)t, (unsigned)s, k, v, lim[k]);
                        fail();
                    }
                    assert_feq(f->p.prev_x[k][i], old[k][s]);
                    if (k < 2 || old[k][s] + f->p.vx[k][i] >= GENTRACK_MIN_SIDE)
                        assert_feq(f->p.x[k][i], old[k][s] + f->p.vx[k][i]);
                    else
                        assert_feq(f->p.x[k][i], GENTRACK_MIN_SIDE);
                }
            }
            /* evaluate: pbest = max(old pbest, fitness(new position)) */
            for (s = 0; s < S; s++) {
                oldf[s] = f->p.bfit[t * S + s];
                for (k = 0; k < 4; k++)
                    oldb[k][s] = f->p.bx[k][t * S + s];
            }
            gentrack_pso_evaluate(&c, t);
            {
                float best = -1.0f;
                uint32_t bs = 0;
                for (s = 0; s < S; s++) {
                    const uint32_t i = t * S + s;
                    const double fr = fitness_ref(&f->cfg, &f->tr, &f->p, t, s, &f->tr.pred[t]);
                    assert_true(f->p.bfit[i] >= oldf[s]);
                    if (f->p.bfit[i] > oldf[s]) {
                        assert_near(f->p.bfit[i], fr, 1e-5);
                        for (k = 0; k < 4; k++)
                            assert_feq(f->p.bx[k][i], f->p.x[k][i]);
                    } else {
                        assert_true(fr <= oldf[s] + 1e-5);
                        for (k = 0; k < 4; k++)
                            assert_feq(f->p.bx[k][i], oldb[k][s]);
                    }
                    if (f->p.bfit[i] > best) {
                        best = f->p.bfit[i];
                        bs = i;
                    }
                }
                assert_feq(f->tr.gbest_fit[t], best);
                assert_feq(f->tr.gbest[t].u, f->p.bx[0][bs]);
                assert_feq(f->tr.gbest[t].v, f->p.bx[1][bs]);
                assert_feq(f->tr.gbest[t].w, f->p.bx[2][bs]);
                assert_feq(f->tr.gbest[t].h, f->p.bx[3][bs]);
            }
        }
    }
}

static void test_pso_move_and_evaluate(void **state)
{
    check_pso_move_and_evaluate(*state, 8u);
}

static void test_pso_move_and_evaluate_chunks(void **state)
{
    check_pso_move_and_evaluate(*state, MOVE_MAX_S);
}

/* One track's swarm at a time with the swarm state of one track
 * (swarm_per_track = 0, the motion-only layout) gives bit for bit the
 * positions and global bests of per-track swarm state, and never touches the
 * swarm arrays past the first S entries. */
static void test_pso_shared_swarm_same_result(void **state)
{
    fixture *f = *state;
    gentrack_pso_ctx c;
    gentrack_lanes rng;
    const uint32_t S = FX_S, T = 3;
    float x_ref[4][3 * FX_S];
    gentrack_box gb_ref[3];
    float gf_ref[3];
    uint32_t t, it, i;
    int mode, k;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 2, box(125, 105, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 3, box(400, 300, 50, 120), 1, GENTRACK_TRACK_STRONG);
    f->tr.vel[0] = 3.0f;
    f->tr.vel[9] = 1.5f;
    for (t = 0; t < T; t++) {
        f->tr.pred[t] = f->tr.box[t];
        f->tr.pred[t].u += f->tr.vel[4 * t];
    }
    gentrack_find_neighbours(&f->cfg, &f->tr);
    assert_int_equal(f->tr.n_nei[0], 1);
    pso_ctx_motion_only(f, &c);
    for (mode = 1; mode >= 0; mode--) {
        f->p.swarm_per_track = (uint32_t)mode;
        for (k = 0; k < 4; k++)
            for (i = S; i < FX_T * S; i++)
                f->p.bx[k][i] = f->p.vx[k][i] = f->p.prev_x[k][i] = f->p.bfit[i] = 777.0f;
        gentrack_lanes_seed(&rng, 9u, 0u);
        for (t = 0; t < T; t++)
            gentrack_sample_particles(&f->cfg, &rng, &f->tr.box[t], &f->tr.vel[4 * t], &f->p, t, 1.0f);
        for (t = 0; t < T; t++) {
            gentrack_pso_init(&c, t);
            for (it = 0; it < 5; it++) {
                gentrack_pso_move(&c, &rng, t);
                gentrack_pso_evaluate(&c, t);
            }
        }
        if (mode == 1) {
            for (k = 0; k < 4; k++)
                memcpy(x_ref[k], f->p.x[k], sizeof x_ref[k]);
            memcpy(gb_ref, f->tr.gbest, sizeof gb_ref);
            memcpy(gf_ref, f->tr.gbest_fit, sizeof gf_ref);
            continue;
        }
        for (k = 0; k < 4; k++) {
            assert_memory_equal(x_ref[k], f->p.x[k], sizeof x_ref[k]);
            for (i = S; i < FX_T * S; i++) {
                assert_feq(f->p.bx[k][i], 777.0f);
                assert_feq(f->p.vx[k][i], 777.0f);
                assert_feq(f->p.prev_x[k][i], 777.0f);
            }
        }
        for (i = S; i < FX_T * S; i++)
            assert_feq(f->p.bfit[i], 777.0f);
        assert_memory_equal(gb_ref, f->tr.gbest, sizeof gb_ref);
        assert_memory_equal(gf_ref, f->tr.gbest_fit, sizeof gf_ref);
    }
}

/* The whole refinement of a frame: sample, init, iterate. Personal bests
 * never fall, gbest_fit never falls and always equals the best one. */
static void test_pso_full_refinement(void **state)
{
    fixture *f = *state;
    gentrack_pso_ctx c;
    gentrack_lanes rng;
    const uint32_t S = 16;
    uint32_t t, it, s;
    f->p.per_target = S;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 2, box(125, 105, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 3, box(400, 300, 50, 120), 1, GENTRACK_TRACK_STRONG);
    f->tr.vel[0] = 3.0f;
    f->tr.vel[4] = -2.0f;
    f->tr.vel[9] = 1.5f;
    for (t = 0; t < 3; t++) {
        f->tr.pred[t] = f->tr.box[t];
        f->tr.pred[t].u += f->tr.vel[4 * t];
        f->tr.pred[t].v += f->tr.vel[4 * t + 1];
    }
    gentrack_find_neighbours(&f->cfg, &f->tr);
    assert_int_equal(f->tr.n_nei[0], 1);
    assert_int_equal(f->tr.n_nei[2], 0);
    pso_ctx_motion_only(f, &c);
    gentrack_lanes_seed(&rng, 5u, 0u);
    for (t = 0; t < 3; t++)
        gentrack_sample_particles(&f->cfg, &rng, &f->tr.box[t], &f->tr.vel[4 * t], &f->p, t, 1.0f);
    for (t = 0; t < 3; t++) {
        float best = -1.0f;
        gentrack_pso_init(&c, t);
        for (s = 0; s < S; s++) {
            const uint32_t i = t * S + s;
            assert_near(f->p.bfit[i], fitness_ref(&f->cfg, &f->tr, &f->p, t, s, &f->tr.pred[t]), 1e-5);
            if (f->p.bfit[i] > best)
                best = f->p.bfit[i];
        }
        assert_feq(f->tr.gbest_fit[t], best);
    }
    for (it = 0; it < 10; it++) {
        float before[3], pb[3 * 16];
        for (t = 0; t < 3; t++)
            before[t] = f->tr.gbest_fit[t];
        memcpy(pb, f->p.bfit, sizeof(pb));
        for (t = 0; t < 3; t++)
            gentrack_pso_move(&c, &rng, t);
        for (t = 0; t < 3; t++)
            gentrack_pso_evaluate(&c, t);
        for (t = 0; t < 3; t++) {
            float best = -1.0f;
            for (s = 0; s < S; s++) {
                assert_true(f->p.bfit[t * S + s] >= pb[t * S + s]);
                if (f->p.bfit[t * S + s] > best)
                    best = f->p.bfit[t * S + s];
            }
            assert_feq(f->tr.gbest_fit[t], best);
            assert_true(f->tr.gbest_fit[t] >= before[t]);
            assert_true(f->tr.gbest_fit[t] <= 1.0f + 1e-6f);
        }
    }
}

/* ====================================================================== */
/* eq.5-6, eq.12: cost and mask                                            */
/* ====================================================================== */

static void put_particle(fixture *f, uint32_t t, uint32_t s, gentrack_box b)
{
    const uint32_t i = t * f->p.per_target + s;
    f->p.x[0][i] = b.u;
    f->p.x[1][i] = b.v;
    f->p.x[2][i] = b.w;
    f->p.x[3][i] = b.h;
}

static void test_pair_cost_terms(void **state)
{
    fixture *f = *state;
    const gentrack_config *cfg = &f->cfg;
    const gentrack_box det = box(200, 150, 40, 90);
    uint32_t s;
    double mean;
    f->p.per_target = 5;
    for (s = 0; s < 5; s++)
        put_particle(f, 1, s, det);
    /* every particle on the detection, conf 1, penalty 0: 0 */
    assert_near(gentrack_motion_cost(cfg, &det, &det), 0.0, 1e-6);
    assert_near(gentrack_pair_cost(cfg, &f->p, 1, &det, 1.0f, 0.0f), 0.0, 1e-6);
    /* the confidence and penalty terms add exactly */
    assert_near(gentrack_pair_cost(cfg, &f->p, 1, &det, 0.4f, 0.0f), cfg->cost_confidence_weight * 0.6, 1e-6);
    assert_near(gentrack_pair_cost(cfg, &f->p, 1, &det, 1.0f, 0.3f), cfg->cost_penalty_weight * 0.3, 1e-6);
    assert_near(gentrack_pair_cost(cfg, &f->p, 1, &det, 0.0f, 1.0f), cfg->cost_confidence_weight + cfg->cost_penalty_weight, 1e-6);

    /* spread particles: lambda_p * mean C_m + the two terms */
    put_particle(f, 1, 0, box(210, 150, 40, 90));
    put_particle(f, 1, 1, box(200, 170, 44, 80));
    put_particle(f, 1, 2, box(150, 100, 20, 30));
    put_particle(f, 1, 3, box(400, 400, 40, 90)); /* disjoint: C_m = sigma_u + sigma_d */
    mean = 0.0;
    for (s = 0; s < 5; s++) {
        const uint32_t i = 5 + s;
        const gentrack_box b = box(f->p.x[0][i], f->p.x[1][i], f->p.x[2][i], f->p.x[3][i]);
        mean += motion_cost_ref(cfg, &b, &det) / 5.0;
    }
    assert_near(gentrack_pair_cost(cfg, &f->p, 1, &det, 0.7f, 0.2f),
                cfg->cost_motion_weight * mean + cfg->cost_confidence_weight * (1.0 - 0.7) + cfg->cost_penalty_weight * 0.2, 1e-5);
    {
        const gentrack_box far = box(400, 400, 40, 90);
        assert_near(gentrack_motion_cost(cfg, &far, &det), cfg->cost_iou_weight + cfg->cost_distance_weight, 1e-6);
    }
    /* track 0's particles are not read for track 1 */
    for (s = 0; s < 5; s++)
        put_particle(f, 0, s, box(NAN, NAN, NAN, NAN));
    assert_near(gentrack_pair_cost(cfg, &f->p, 1, &det, 0.7f, 0.2f),
                cfg->cost_motion_weight * mean + cfg->cost_confidence_weight * (1.0 - 0.7) + cfg->cost_penalty_weight * 0.2, 1e-5);
}

/* eq.6 by hand: particle (110, 100, 20, 40), detection (100, 100, 20, 40):
 * x overlap 10, IoU_2D = 400 / 1200 = 1/3, IoU_h = 1, C_d = 10 / sqrt(2000). */
static void test_motion_cost_hand_and_reference(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box a = box(110, 100, 20, 40), b = box(100, 100, 20, 40);
    uint64_t rs = 2718;
    int it;
    double comb = (1.0 - cfg->iou_height_weight) / 3.0 + cfg->iou_height_weight;
    assert_near(gentrack_motion_cost(cfg, &a, &b), cfg->cost_iou_weight * (1.0 - comb) + cfg->cost_distance_weight * 10.0 / sqrt(2000.0),
                1e-6);
    for (it = 0; it < 2000; it++) {
        const gentrack_box p = box(sm_range(&rs, 0, 300), sm_range(&rs, 0, 300), sm_range(&rs, 1, 120),
                                   sm_range(&rs, 1, 120));
        const gentrack_box d = it % 3 ? box(p.u + sm_range(&rs, -60, 60), p.v + sm_range(&rs, -60, 60),
                                            sm_range(&rs, 1, 120), sm_range(&rs, 1, 120))
                                      : box(sm_range(&rs, 0, 300), sm_range(&rs, 0, 300), sm_range(&rs, 1, 120),
                                            sm_range(&rs, 1, 120));
        float c;
        cfg->iou_height_weight = (float)(it % 5) * 0.25f;
        cfg->cost_iou_weight = (float)(it % 4) * 0.25f;
        cfg->cost_distance_weight = 1.0f - cfg->cost_iou_weight;
        c = gentrack_motion_cost(cfg, &p, &d);
        assert_true(c >= 0.0f && c <= 1.0f);
        assert_near(c, motion_cost_ref(cfg, &p, &d), 1e-5);
    }
}

/* eq.5 over random particle sets at image scale: lambda_p * mean_s C_m +
 * lambda_d (1 - conf) + lambda_h pen, with C_m from the reference formula,
 * for random valid weights. */
static void test_pair_cost_reference(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    uint64_t rs = 1618;
    int it;
    for (it = 0; it < 500; it++) {
        const uint32_t S = 1 + (uint32_t)(sm_next(&rs) % FX_S);
        const gentrack_box det = box(sm_range(&rs, 0, 640), sm_range(&rs, 0, 480), sm_range(&rs, 10, 200),
                                     sm_range(&rs, 10, 300));
        const float conf = sm_range(&rs, 0, 1), pen = sm_range(&rs, 0, 1);
        double mean = 0.0, want;
        uint32_t s;
        cfg->cost_motion_weight = sm_range(&rs, 0, 1);
        cfg->cost_confidence_weight = (1.0f - cfg->cost_motion_weight) * sm_range(&rs, 0, 1);
        cfg->cost_penalty_weight = 1.0f - cfg->cost_motion_weight - cfg->cost_confidence_weight;
        cfg->cost_iou_weight = sm_range(&rs, 0, 1);
        cfg->cost_distance_weight = 1.0f - cfg->cost_iou_weight;
        cfg->iou_height_weight = sm_range(&rs, 0, 1);
        f->p.per_target = S;
        for (s = 0; s < S; s++) {
            const gentrack_box b = box(det.u + sm_range(&rs, -0.7 * det.w, 0.7 * det.w),
                                       det.v + sm_range(&rs, -0.7 * det.h, 0.7 * det.h),
                                       det.w * sm_range(&rs, 0.5, 1.5), det.h * sm_range(&rs, 0.5, 1.5));
            put_particle(f, 2, s, b);
            mean += motion_cost_ref(cfg, &b, &det) / S;
        }
        want = cfg->cost_motion_weight * mean + cfg->cost_confidence_weight * (1.0 - conf) + cfg->cost_penalty_weight * pen;
        assert_near(gentrack_pair_cost(cfg, &f->p, 2, &det, conf, pen), want, 1e-5);
    }
}

/* cost.c promises that its particle kernel in gentrack_pair_cost gives the
 * same eq.6 values as gentrack_motion_cost to 1e-5. Particles can be as
 * small as GENTRACK_MIN_SIDE and boxes lie anywhere in an image of up to
 * GENTRACK_IMAGE_LIMIT pixels; there the kernel's absolute-coordinate box
 * edges (u -+ w/2 rounded at the magnitude of u) lose the overlap of small
 * boxes, while gentrack_motion_cost (relative coordinates) stays at ~1e-7. */
static void test_pair_cost_kernel_precision(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    uint64_t rs = 4711;
    double worst = 0.0, worst_u = 0.0, worst_geo = 0.0;
    int it;
    cfg->cost_motion_weight = 1.0f;
    cfg->cost_confidence_weight = 0.0f;
    cfg->cost_penalty_weight = 0.0f;
    cfg->iou_height_weight = 0.3f;
    f->p.per_target = 1;
    for (it = 0; it < 20000; it++) {
        const float c = sm_range(&rs, 1000, 16000);
        const gentrack_box det = box(c, c * 0.5f, (float)(1 + sm_next(&rs) % 50), (float)(1 + sm_next(&rs) % 60));
        const gentrack_box b = box(c + (float)((int)(sm_next(&rs) % 101) - 50) * 0.03f,
                                   c * 0.5f + (float)((int)(sm_next(&rs) % 101) - 50) * 0.03f,
                                   1.0f + (float)(sm_next(&rs) % 4) * 0.37f, 1.0f + (float)(sm_next(&rs) % 4) * 0.63f);
        const double ref = motion_cost_ref(cfg, &b, &det);
        double e;
        put_particle(f, 0, 0, b);
        e = fabs((double)gentrack_pair_cost(cfg, &f->p, 0, &det, 1.0f, 0.0f) - ref);
        worst_geo = fmax(worst_geo, fabs((double)gentrack_motion_cost(cfg, &b, &det) - ref));
        if (e > worst) {
            worst = e;
            worst_u = c;
        }
    }
    assert_true(worst_geo <= 1e-6); /* the geometry path is accurate here */
    if (!(worst <= 1e-5)) {
        print_error("gentrack_pair_cost deviates from eq.6 by %.3g (at u = %.0f; motion_cost: %.3g)\n", worst,
                    worst_u, worst_geo);
        fail();
    }
}

/* eq.12: |X - det| <= lambda_D * sqrt(w^2 + h^2), the boundary included. */
static void test_pair_valid(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box det = box(100, 200, 3, 4); /* diagonal 5 */
    gentrack_box t;
    cfg->pair_radius = 2.0f;                         /* radius 10 */
    t = box(106, 208, 30, 40);                    /* distance exactly 10 */
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 1);
    t = box(94, 192, 1, 1);
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 1);
    t = box(90, 200, 1, 1);
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 1);
    t = box(100, 200, 1, 1);
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 1);
    /* slightly more: invalid */
    t = box(106, 208.001f, 30, 40);
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 0);
    t = box(89.999f, 200, 1, 1);
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 0);
    /* the radius follows the detection's size, not the track's */
    t = box(100, 215, 1000, 1000);
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 0);
    cfg->pair_radius = 3.0f; /* radius 15 */
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 1);
    cfg->pair_radius = 2.0f;

    /* invalid boxes are never valid pairs */
    t = box(NAN, 200, 30, 40);
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 0);
    t = box(100, INFINITY, 30, 40);
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 0);
    t = box(100, 200, 0, 40);
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 0);
    t = box(100, 200, 30, NAN);
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 0);
    t = box(100, 200, 30, 40);
    {
        const gentrack_box bad[] = {box(NAN, 200, 3, 4), box(100, NAN, 3, 4), box(100, 200, 0, 4),
                                    box(100, 200, 3, -4), box(100, 200, NAN, 4), box(100, 200, 3, INFINITY),
                                    box(INFINITY, 200, 3, 4)};
        size_t i;
        for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++)
            assert_int_equal(gentrack_pair_valid(cfg, &t, &bad[i]), 0);
    }
}

/* eq.12 for large but finite boxes: a detection of side 1e20 has radius
 * 1.5 * 1.41e20 = 2.1e20; a track 1e22 away is far outside it. The squared
 * comparison overflows both sides to +inf and accepts the pair. */
static void test_pair_valid_no_overflow(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box det = box(0, 0, 1e20f, 1e20f);
    const gentrack_box near_t = box(1e20f, 0, 1, 1);  /* inside: 1e20 < 2.1e20 */
    const gentrack_box far_t = box(1e22f, 0, 1, 1);   /* 47x the radius */
    const gentrack_box tiny = box(0, 0, 1e-30f, 1e-30f); /* radius 2.1e-30 */
    const gentrack_box off_tiny = box(1e-25f, 0, 1, 1);   /* 47000x the radius */
    const gentrack_box on_tiny = box(1e-30f, 0, 1, 1);    /* inside */
    cfg->pair_radius = 1.5f;
    assert_int_equal(gentrack_pair_valid(cfg, &near_t, &det), 1);
    assert_int_equal(gentrack_pair_valid(cfg, &on_tiny, &tiny), 1);
    assert_int_equal(gentrack_pair_valid(cfg, &far_t, &det), 0);
    /* the same comparison underflows to 0 <= 0 for sub-pixel boxes */
    assert_int_equal(gentrack_pair_valid(cfg, &off_tiny, &tiny), 0);
}

/* ====================================================================== */
/* eq.7: weak-track helpers                                                */
/* ====================================================================== */

static void test_recovery_trust(void **state)
{
    gentrack_config cfg;
    (void)state;
    gentrack_config_default(&cfg);
    cfg.recovery_threshold = 0.5f;
    /* no strong neighbour: 1 whatever f_g */
    assert_feq(gentrack_recovery_trust(&cfg, 0, 0.0f, 0.0f), 1.0f);
    assert_feq(gentrack_recovery_trust(&cfg, 0, 0.99f, 0.0f), 1.0f);
    assert_feq(gentrack_recovery_trust(&cfg, 0, 0.5f, 0.0f), 1.0f);
    /* with: sign(rho_re - f_g + Delta_e) */
    assert_feq(gentrack_recovery_trust(&cfg, 1, 0.2f, 0.0f), 1.0f);
    assert_feq(gentrack_recovery_trust(&cfg, 1, 0.8f, 0.0f), -1.0f);
    assert_feq(gentrack_recovery_trust(&cfg, 1, 0.5f, 0.0f), 0.0f);      /* sign(0) = 0 */
    assert_feq(gentrack_recovery_trust(&cfg, 1, 0.75f, 0.25f), 0.0f);    /* 0.5 - 0.75 + 0.25 */
    assert_feq(gentrack_recovery_trust(&cfg, 1, 0.8f, 0.5f), 1.0f);      /* entrance flips it */
    assert_feq(gentrack_recovery_trust(&cfg, 1, 0.75f, 0.125f), -1.0f);
    cfg.recovery_threshold = 0.0f;
    assert_feq(gentrack_recovery_trust(&cfg, 1, 0.0f, 0.0f), 0.0f);
    assert_feq(gentrack_recovery_trust(&cfg, 1, 0.25f, 0.0f), -1.0f);
    cfg.recovery_threshold = 1.0f;
    assert_feq(gentrack_recovery_trust(&cfg, 1, 1.0f, 0.0f), 0.0f);
    assert_feq(gentrack_recovery_trust(&cfg, 1, 0.999f, 0.0f), 1.0f);
}

static void test_weak_delta(void **state)
{
    gentrack_config cfg;
    const float fgs[] = {0.0f, 0.3f, 0.6f, 0.95f};
    const float des[] = {0.0f, 0.2f};
    size_t a, b;
    uint32_t l;
    (void)state;
    gentrack_config_default(&cfg);
    cfg.penalty_onset = 1.5f;
    cfg.weak_max_age_s = 1.0f; /* d_max 30 frames at 30 fps: sigma = 45 */
    /* hand value: l = 45 (= sigma): (1 - e^-0.5) * (1 - 0.4) */
    assert_near(gentrack_weak_delta(&cfg, 45, 0.4f, 0.0f), (1.0 - exp(-0.5)) * 0.6, 1e-6);
    /* l = 0: exactly 0 */
    assert_feq(gentrack_weak_delta(&cfg, 0, 0.3f, 0.2f), 0.0f);
    for (a = 0; a < sizeof(fgs) / sizeof(fgs[0]); a++)
        for (b = 0; b < sizeof(des) / sizeof(des[0]); b++) {
            float prev = 0.0f;
            for (l = 0; l <= 200; l++) {
                const float got = gentrack_weak_delta(&cfg, l, fgs[a], des[b]);
                assert_near(got, weak_delta_ref(&cfg, l, fgs[a], des[b]), 1e-6);
                if (l > 0)
                    assert_true(got > prev); /* strictly increasing in l */
                prev = got;
            }
        }
    /* sigma follows eta and max_age */
    cfg.penalty_onset = 2.0f;
    cfg.weak_max_age_s = 10.0f / 30.0f; /* 10 frames */
    assert_near(gentrack_weak_delta(&cfg, 5, 0.0f, 0.0f), 1.0 - exp(-25.0 / 800.0), 1e-6);
    assert_near(gentrack_weak_delta(&cfg, 20, 0.5f, 0.1f), (1.0 - exp(-0.5)) * 0.6, 1e-6);
}

static void test_entrance_penalty(void **state)
{
    gentrack_config cfg;
    (void)state;
    gentrack_config_default(&cfg);
    cfg.entrance_penalty = 0.25f;
    /* no areas: 0 */
    assert_feq(gentrack_entrance_penalty(&cfg, 15.0f, 30.0f), 0.0f);
    cfg.n_entrances = 2;
    cfg.entrances[0].x = 10.0f;
    cfg.entrances[0].y = 20.0f;
    cfg.entrances[0].w = 30.0f;
    cfg.entrances[0].h = 40.0f;
    cfg.entrances[1].x = 500.0f;
    cfg.entrances[1].y = 0.0f;
    cfg.entrances[1].w = 100.0f;
    cfg.entrances[1].h = 50.0f;
    /* inside either area */
    assert_feq(gentrack_entrance_penalty(&cfg, 25.0f, 40.0f), 0.25f);
    assert_feq(gentrack_entrance_penalty(&cfg, 550.0f, 25.0f), 0.25f);
    /* edges and corners belong to the area */
    assert_feq(gentrack_entrance_penalty(&cfg, 10.0f, 20.0f), 0.25f);
    assert_feq(gentrack_entrance_penalty(&cfg, 40.0f, 60.0f), 0.25f);
    assert_feq(gentrack_entrance_penalty(&cfg, 10.0f, 45.0f), 0.25f);
    assert_feq(gentrack_entrance_penalty(&cfg, 600.0f, 0.0f), 0.25f);
    /* outside */
    assert_feq(gentrack_entrance_penalty(&cfg, 9.99f, 40.0f), 0.0f);
    assert_feq(gentrack_entrance_penalty(&cfg, 25.0f, 60.01f), 0.0f);
    assert_feq(gentrack_entrance_penalty(&cfg, 40.01f, 20.0f), 0.0f);
    assert_feq(gentrack_entrance_penalty(&cfg, 300.0f, 25.0f), 0.0f);
    assert_feq(gentrack_entrance_penalty(&cfg, 550.0f, -0.01f), 0.0f);
    /* areas beyond n_entrances are ignored */
    cfg.n_entrances = 1;
    assert_feq(gentrack_entrance_penalty(&cfg, 550.0f, 25.0f), 0.0f);
}

/* gentrack_sort_by_key: ascending keys, ties by index, whatever the input
 * order, on both sides of its insertion-sort / heapsort switch (64): checked
 * against qsort with the documented comparison, on random keys with many
 * ties and infinities (fixed seed). */
static const float *g_sort_key;
static int sort_ref_cmp(const void *a, const void *b)
{
    const uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
    if (g_sort_key[x] != g_sort_key[y])
        return g_sort_key[x] < g_sort_key[y] ? -1 : 1;
    return x < y ? -1 : (x > y);
}

static void test_sort_by_key(void **state)
{
    static float key[300];
    static uint32_t got[300], want[300];
    uint64_t r = 0x5eed;
    uint32_t n, i, trial;
    (void)state;
    for (n = 0; n <= 300; n += (n < 70 ? 1u : 23u))
        for (trial = 0; trial < 4; trial++) {
            for (i = 0; i < n; i++) {
                const uint64_t u = sm_next(&r);
                key[i] = (u & 7u) == 0 ? INFINITY : (float)(u >> 40 & 15u) - 4.0f; /* ties */
                got[i] = i;
            }
            /* the indices in a random order */
            for (i = n; i > 1; i--) {
                const uint32_t j = (uint32_t)(sm_next(&r) % i), t = got[i - 1];
                got[i - 1] = got[j];
                got[j] = t;
            }
            memcpy(want, got, n * sizeof(uint32_t));
            gentrack_sort_by_key(got, n, key);
            g_sort_key = key;
            qsort(want, n, sizeof(uint32_t), sort_ref_cmp);
            assert_memory_equal(got, want, n * sizeof(uint32_t));
        }
}

static void test_median(void **state)
{
    float one[1] = {7.0f};
    float odd[5] = {3.0f, -1.0f, 9.0f, 2.0f, 2.5f};
    float even[4] = {4.0f, 1.0f, 3.0f, 2.0f};
    float two[2] = {10.0f, -4.0f};
    float dup[6] = {5, 5, 1, 5, 1, 1};
    (void)state;
    assert_feq(gentrack_median(one, 1), 7.0f);
    assert_feq(gentrack_median(odd, 5), 2.5f);
    assert_feq(gentrack_median(even, 4), 2.5f);
    assert_feq(gentrack_median(two, 2), 3.0f);
    assert_feq(gentrack_median(dup, 6), 3.0f);
    {
        /* two middle values near the float range's edge: their sum would
         * overflow, the median must not (a weak track follows it) */
        float big[2] = {3e38f, 3e38f}, low[4] = {-3e38f, -3e38f, -3e38f, 1.0f};
        assert_true(gentrack_median(big, 2) == 3e38f);
        assert_true(gentrack_median(low, 4) == -3e38f);
    }
}

/* ====================================================================== */
/* eq.7-10: gentrack_update_tracks                                         */
/* ====================================================================== */

/* A matched track adopts the detection box; penalty and age reset; hits + 1;
 * RECOVERED when it was weak; CONFIRMED once at confirm_hits. */
static void test_update_matched(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    uint32_t t0, t1, t2;
    f->cfg.confirm_hits = 2;
    t0 = add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);
    tr->pen[t0] = 0.4f;
    tr->age[t0] = 12.0f;
    tr->unmatched[t0] = 3;
    tr->lost[t0] = (float)(tr->unmatched[t0]);
    tr->hits[t0] = 5;
    t1 = add_track(f, 2, box(300, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    t2 = add_track(f, 3, box(500, 100, 30, 40), 0, GENTRACK_TRACK_NEW); /* hits 1 */
    add_det(f, box(102, 99, 32, 42), 0.85f);
    add_det(f, box(300, 100, 30, 40), 0.7f);
    add_det(f, box(510, 100, 30, 40), 0.65f);
    match(f, t0, 0);
    match(f, t1, 1);
    match(f, t2, 2);
    run_update(f);

    assert_int_equal(tr->n, 3);
    assert_box_eq(tr->box[0], box(102, 99, 32, 42));
    assert_box_eq(tr->prev[0], box(100, 100, 30, 40));
    assert_feq(tr->pen[0], 0.0f);
    assert_feq(tr->age[0], 0.0f);
    assert_int_equal(tr->unmatched[0], 0);
    assert_int_equal(tr->hits[0], 6);
    assert_int_equal(tr->kind[0], GENTRACK_TRACK_STRONG);
    assert_feq(tr->conf[0], 0.85f);
    assert_int_equal(tr->cls[0], 40);
    /* velocity regressed over the two history entries: det - prev */
    assert_near(tr->vel[0], 2.0, 1e-6);
    assert_near(tr->vel[1], -1.0, 1e-6);
    assert_near(tr->vel[2], 2.0, 1e-6);
    assert_near(tr->vel[3], 2.0, 1e-6);
    assert_int_equal(tr->hist_len[0], 2);
    assert_int_equal(count_events(f, 1, GENTRACK_EVENT_RECOVERED), 1);

    assert_int_equal(tr->hits[1], 6);
    assert_int_equal(count_events(f, 2, GENTRACK_EVENT_RECOVERED), 0);

    /* the tentative track reaches confirm_hits = 2 */
    assert_int_equal(tr->hits[2], 2);
    assert_int_equal(tr->confirmed[2], 1);
    assert_int_equal(tr->kind[2], GENTRACK_TRACK_STRONG);
    assert_int_equal(count_events(f, 3, GENTRACK_EVENT_CONFIRMED), 1);
    /* 10 px in one frame exceeds V^max = 0.25 * 30: the regressed velocity
     * is clamped to it */
    assert_feq(tr->vel[8], 7.5f);

    assert_int_equal(count_kind(f, GENTRACK_EVENT_LOST), 0);
    assert_int_equal(count_kind(f, GENTRACK_EVENT_REMOVED), 0);
    assert_int_equal(count_kind(f, GENTRACK_EVENT_BORN), 0);
    assert_int_equal(f->uc.n_events, 2);
}

/* An unmatched confirmed track without neighbours: weak, LOST once,
 * unmatched + 1, and eq.7 with zeta = 1 on penalty and age. */
static void test_update_unmatched_eq7(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    const gentrack_config *cfg = &f->cfg;
    double pen = 0.1, age = 3.0;
    uint32_t frame;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    tr->pen[0] = 0.1f;
    tr->age[0] = 3.0f;
    tr->gbest_fit[0] = 0.6f;
    for (frame = 1; frame <= 5; frame++) {
        const double dt = weak_delta_ref(cfg, frame, 0.6, 0.0);
        tr->gbest_fit[0] = 0.6f; /* the PSO would set it each frame */
        run_update(f);
        pen += dt;
        age += dt * gentrack_weak_age_frames(cfg);
        assert_int_equal(tr->n, 1);
        assert_int_equal(tr->kind[0], GENTRACK_TRACK_WEAK);
        assert_int_equal(tr->unmatched[0], frame);
        assert_near(tr->pen[0], pen, 1e-6);
        assert_near(tr->age[0], age, 1e-5);
        assert_int_equal(count_events(f, 1, GENTRACK_EVENT_LOST), frame == 1 ? 1 : 0);
        assert_int_equal(count_kind(f, GENTRACK_EVENT_REMOVED), 0);
        /* zero velocity: it stays where it was, size and all */
        assert_box_eq(tr->box[0], box(100, 100, 30, 40));
        assert_int_equal(tr->hits[0], 5);
    }
    /* the penalty is capped at 1 */
    tr->pen[0] = 0.999f;
    tr->gbest_fit[0] = 0.0f;
    tr->unmatched[0] = 20;
    tr->lost[0] = (float)(tr->unmatched[0]);
    run_update(f);
    assert_int_equal(tr->n, 1);
    assert_feq(tr->pen[0], 1.0f);
    assert_near(tr->age[0], age + weak_delta_ref(cfg, 21, 0.0, 0.0) * gentrack_weak_age_frames(cfg), 1e-5);
}

/* eq.7 with a strong neighbour: zeta = sign(rho_re - f_g + Delta_e). */
static void test_update_trust_with_strong_neighbour(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    gentrack_config *cfg = &f->cfg;
    const float fgs[] = {0.9f, 0.2f, 0.5f};
    const double zetas[] = {-1.0, 1.0, 0.0};
    const uint32_t nei[1] = {1};
    size_t c;
    for (c = 0; c < 3; c++) {
        double dt;
        tr->n = 0;
        f->d.n = 0;
        add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);
        add_track(f, 2, box(120, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
        tr->pen[0] = 0.1f;
        tr->age[0] = 3.0f;
        tr->unmatched[0] = 2;
        tr->lost[0] = (float)(tr->unmatched[0]);
        tr->gbest_fit[0] = fgs[c];
        set_neighbours(f, 0, nei, 1);
        add_det(f, box(121, 100, 30, 40), 0.9f);
        match(f, 1, 0);
        run_update(f);
        dt = weak_delta_ref(cfg, 3, fgs[c], 0.0);
        assert_int_equal(tr->unmatched[0], 3);
        assert_near(tr->pen[0], 0.1 + zetas[c] * dt, 1e-6);
        assert_near(tr->age[0], 3.0 + zetas[c] * dt * gentrack_weak_age_frames(cfg), 1e-5);
        /* already weak: no second LOST */
        assert_int_equal(count_events(f, 1, GENTRACK_EVENT_LOST), 0);
    }
    /* zeta = -1 cannot take penalty or age below 0 */
    tr->n = 0;
    f->d.n = 0;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);
    add_track(f, 2, box(120, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    tr->pen[0] = 1e-6f;
    tr->age[0] = 1e-5f;
    tr->unmatched[0] = 10;
    tr->lost[0] = (float)(tr->unmatched[0]);
    tr->gbest_fit[0] = 0.95f; /* zeta = -1 */
    set_neighbours(f, 0, nei, 1);
    add_det(f, box(121, 100, 30, 40), 0.9f);
    match(f, 1, 0);
    run_update(f);
    assert_true(weak_delta_ref(cfg, 11, 0.95, 0.0) > 1e-4);
    assert_feq(tr->pen[0], 0.0f);
    assert_feq(tr->age[0], 0.0f);

    /* an entrance penalty enters both zeta and Delta_t: f_g = 0.75 with
     * Delta_e = 0.25 gives zeta = 0 (no change); f_g = 0.6 gives zeta = 1
     * and Delta_t (1 - 0.6 + 0.25) */
    cfg->entrance_penalty = 0.25f;
    cfg->n_entrances = 1;
    cfg->entrances[0].x = 50.0f;
    cfg->entrances[0].y = 50.0f;
    cfg->entrances[0].w = 100.0f;
    cfg->entrances[0].h = 100.0f;
    for (c = 0; c < 2; c++) {
        const float fg = c == 0 ? 0.75f : 0.6f;
        const double z = c == 0 ? 0.0 : 1.0;
        double dt;
        tr->n = 0;
        f->d.n = 0;
        add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);
        add_track(f, 2, box(120, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
        tr->pen[0] = 0.1f;
        tr->age[0] = 3.0f;
        tr->unmatched[0] = 2;
        tr->lost[0] = (float)(tr->unmatched[0]);
        tr->gbest_fit[0] = fg;
        set_neighbours(f, 0, nei, 1);
        add_det(f, box(121, 100, 30, 40), 0.9f);
        match(f, 1, 0);
        run_update(f);
        dt = weak_delta_ref(cfg, 3, fg, 0.25);
        assert_near(tr->pen[0], 0.1 + z * dt, 1e-6);
        assert_near(tr->age[0], 3.0 + z * dt * gentrack_weak_age_frames(cfg), 1e-5);
    }
    /* a weak neighbour is no strong neighbour: zeta = 1 despite f_g = 0.9 */
    cfg->n_entrances = 0;
    tr->n = 0;
    f->d.n = 0;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);
    add_track(f, 2, box(120, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);
    tr->pen[0] = 0.1f;
    tr->unmatched[0] = 2;
    tr->lost[0] = (float)(tr->unmatched[0]);
    tr->gbest_fit[0] = 0.9f;
    set_neighbours(f, 0, nei, 1);
    run_update(f);
    assert_near(tr->pen[0], 0.1 + weak_delta_ref(cfg, 3, 0.9, 0.0), 1e-6);
}

/* Removal: eq.10 (age reaches max_age), the coast limit, a tentative miss;
 * REMOVED events; compaction keeps id order and remaps d->track. */
static void test_update_removal_and_compaction(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    gentrack_config *cfg = &f->cfg;
    uint32_t k;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG); /* 0: matched det 1 */
    add_track(f, 2, box(200, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);   /* 1: age expires */
    add_track(f, 3, box(300, 100, 30, 40), 0, GENTRACK_TRACK_NEW);    /* 2: tentative miss */
    add_track(f, 4, box(400, 100, 30, 40), 1, GENTRACK_TRACK_STRONG); /* 3: matched det 0 */
    add_track(f, 5, box(500, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);   /* 4: coast limit */
    add_track(f, 6, box(600, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);   /* 5: survives */
    tr->age[1] = 29.9f;
    tr->gbest_fit[1] = 0.0f;
    tr->unmatched[1] = 5; /* l = 6: Delta_t * 30 = 0.265 -> age 30.17 -> 30 */
    tr->lost[1] = (float)(tr->unmatched[1]);
    tr->unmatched[4] = gentrack_coast_frames(cfg) - 1;
    tr->lost[4] = (float)(tr->unmatched[4]);
    tr->gbest_fit[4] = 1.0f; /* Delta_t = 0: only the coast limit removes it */
    tr->unmatched[5] = 3;
    tr->lost[5] = (float)(tr->unmatched[5]);
    /* track 3's history: a second entry so its velocity is known */
    tr->hist[3 * FX_H + 1] = box(402, 100, 30, 40);
    tr->hist_len[3] = 2;
    tr->hist_head[3] = 1;
    tr->box[3] = box(402, 100, 30, 40);
    add_det(f, box(404, 101, 30, 40), 0.9f);
    add_det(f, box(101, 100, 30, 40), 0.9f);
    match(f, 3, 0);
    match(f, 0, 1);
    assert_true(gentrack_weak_age_frames(cfg) == 30 && gentrack_coast_frames(cfg) == 30);
    run_update(f);

    assert_int_equal(tr->n, 3);
    assert_int_equal(tr->id[0], 1);
    assert_int_equal(tr->id[1], 4);
    assert_int_equal(tr->id[2], 6);
    assert_int_equal(f->d.track[0], 1);
    assert_int_equal(f->d.track[1], 0);
    assert_int_equal(tr->det[1], 0);
    assert_int_equal(tr->det[0], 1);
    assert_int_equal(tr->det[2], -1);
    /* fields moved with the track */
    assert_box_eq(tr->box[1], box(404, 101, 30, 40));
    assert_box_eq(tr->prev[1], box(402, 100, 30, 40));
    assert_int_equal(tr->hist_len[1], 3);
    assert_near(tr->vel[4], 2.0, 1e-5); /* u: 400, 402, 404 */
    assert_near(tr->vel[5], 0.5, 1e-5); /* v: 100, 100, 101 */
    assert_box_eq(tr->box[2], box(600, 100, 30, 40));
    assert_int_equal(tr->unmatched[2], 4);
    assert_int_equal(tr->kind[2], GENTRACK_TRACK_WEAK);
    assert_true(tr->age[2] < 30.0f);

    assert_int_equal(count_events(f, 2, GENTRACK_EVENT_REMOVED), 1);
    assert_int_equal(count_events(f, 3, GENTRACK_EVENT_REMOVED), 1);
    assert_int_equal(count_events(f, 5, GENTRACK_EVENT_REMOVED), 1);
    assert_int_equal(count_kind(f, GENTRACK_EVENT_REMOVED), 3);
    /* the tentative one was never lost; the others were already weak */
    assert_int_equal(count_kind(f, GENTRACK_EVENT_LOST), 0);
    for (k = 0; k < f->uc.n_events; k++)
        assert_int_not_equal(f->ev[k].kind, GENTRACK_EVENT_BORN);
}

/* A confirmed strong track expiring in its first weak frame reports LOST
 * then REMOVED; eq.10 removes exactly when age reaches max_age. */
static void test_update_age_limit(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    gentrack_config *cfg = &f->cfg;
    double dt;
    cfg->weak_max_age_s = 10.0f / 30.0f; /* 10 frames */
    cfg->max_coast_s = 100.0f / 30.0f;
    cfg->penalty_onset = 1.5f;
    dt = weak_delta_ref(cfg, 1, 0.0, 0.0); /* 1 - exp(-1/450) */
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 2, box(300, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    tr->gbest_fit[0] = 0.0f;
    tr->gbest_fit[1] = 0.0f;
    /* track 0 just reaches 10, track 1 stays just below */
    tr->age[0] = (float)(10.0 - dt * 10.0 * 0.5);
    tr->age[1] = (float)(10.0 - dt * 10.0 * 1.5);
    run_update(f);
    assert_int_equal(tr->n, 1);
    assert_int_equal(tr->id[0], 2);
    assert_near(tr->age[0], 10.0 - dt * 10.0 * 0.5, 1e-4);
    assert_int_equal(count_events(f, 1, GENTRACK_EVENT_LOST), 1);
    assert_int_equal(count_events(f, 1, GENTRACK_EVENT_REMOVED), 1);
    assert_int_equal(count_events(f, 2, GENTRACK_EVENT_LOST), 1);
    assert_int_equal(count_events(f, 2, GENTRACK_EVENT_REMOVED), 0);
}

/* eq.8 first case: strong neighbours whose median displacement is parallel
 * to the weak track's velocity move it by that displacement; the size stays;
 * a weak neighbour takes no part in the median. */
static void test_update_eq8_neighbours(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    const uint32_t nei[4] = {1, 2, 3, 4};
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);
    add_track(f, 2, box(150, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 3, box(160, 110, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 4, box(170, 120, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 5, box(155, 105, 30, 40), 1, GENTRACK_TRACK_WEAK); /* weak, stays */
    tr->vel[0] = 2.0f;
    tr->vel[1] = 0.2f;
    tr->vel[2] = 3.0f; /* a size velocity must not change the size */
    tr->vel[3] = -3.0f;
    tr->gbest[0] = box(500, 500, 80, 80); /* must not be used */
    tr->gbest_fit[0] = 0.5f;
    set_neighbours(f, 0, nei, 4);
    /* strong displacements (4, 1), (5, 1), (3, 1): median of new u
     * {154, 165, 173} = 165 minus median of old u {150, 160, 170} = 160 -> 5;
     * v: 111 - 110 = 1. With the weak one the medians would give (2.5, 0.5). */
    add_det(f, box(154, 101, 30, 40), 0.9f);
    add_det(f, box(165, 111, 32, 44), 0.9f);
    add_det(f, box(173, 121, 30, 40), 0.9f);
    match(f, 1, 0);
    match(f, 2, 1);
    match(f, 3, 2);
    /* cos((2, 0.2), (5, 1)) = 10.2 / (2.0100 * 5.0990) = 0.995 >= delta_d 0.8 */
    assert_true(f->cfg.neighbour_follow_cosine <= 0.99f);
    run_update(f);
    assert_box_eq(tr->box[0], box(105, 101, 30, 40));
    assert_box_eq(tr->box[4], box(155, 105, 30, 40));
}

/* eq.8 second case when the neighbours move across the weak track's
 * velocity (cosine < delta_d): (1 - sigma_g) (prev + V) + sigma_g gbest. */
static void test_update_eq8_cosine_below_threshold(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    const gentrack_config *cfg = &f->cfg;
    const uint32_t nei[1] = {1};
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);
    add_track(f, 2, box(140, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    tr->vel[0] = 3.0f;
    tr->vel[1] = 0.0f;
    tr->gbest[0] = box(110, 90, 50, 60);
    set_neighbours(f, 0, nei, 1);
    add_det(f, box(140, 105, 30, 40), 0.9f); /* displacement (0, 5): cosine 0 */
    match(f, 1, 0);
    run_update(f);
    assert_near(tr->box[0].u, (1.0 - cfg->global_best_trust) * (100.0 + 3.0) + cfg->global_best_trust * 110.0, 1e-4);
    assert_near(tr->box[0].v, (1.0 - cfg->global_best_trust) * (100.0 + 0.0) + cfg->global_best_trust * 90.0, 1e-4);
    assert_feq(tr->box[0].w, 30.0f);
    assert_feq(tr->box[0].h, 40.0f);
}

/* eq.8 second case with eq.9 and no neighbours: centre (1 - sigma_g)
 * (prev + V) + sigma_g gbest, size unchanged. */
static void test_update_eq9_no_neighbours(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    gentrack_config *cfg = &f->cfg;
    cfg->global_best_trust = 0.3f;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    tr->vel[0] = 4.0f;
    tr->vel[1] = -3.0f;
    tr->vel[2] = 1.0f;
    tr->vel[3] = 2.0f;
    tr->gbest[0] = box(110, 90, 50, 60);
    run_update(f);
    /* 0.7 * 104 + 0.3 * 110 = 105.8; 0.7 * 97 + 0.3 * 90 = 94.9 */
    assert_near(tr->box[0].u, 105.8, 1e-4);
    assert_near(tr->box[0].v, 94.9, 1e-4);
    assert_feq(tr->box[0].w, 30.0f);
    assert_feq(tr->box[0].h, 40.0f);
    /* sigma_g = 0: pure constant velocity; 1: the global best's centre */
    cfg->global_best_trust = 0.0f;
    tr->box[0] = box(100, 100, 30, 40);
    tr->vel[0] = 4.0f;
    tr->vel[1] = -3.0f;
    run_update(f);
    assert_near(tr->box[0].u, 104.0, 1e-5);
    assert_near(tr->box[0].v, 97.0, 1e-5);
    cfg->global_best_trust = 1.0f;
    tr->box[0] = box(100, 100, 30, 40);
    tr->vel[0] = 4.0f;
    tr->vel[1] = -3.0f;
    run_update(f);
    assert_near(tr->box[0].u, 110.0, 1e-5);
    assert_near(tr->box[0].v, 90.0, 1e-5);
    assert_feq(tr->box[0].w, 30.0f);
}

/* The tau_v gate: a weak track slower than tau_v stays put; at tau_v it
 * moves (the paper: updated only if |V| >= tau_V). */
static void test_update_tau_gate(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    gentrack_config *cfg = &f->cfg;
    cfg->coast_min_speed = 15.0f; /* 0.5 px per frame at 30 fps */
    cfg->global_best_trust = 0.3f;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    tr->vel[0] = 0.3f;
    tr->vel[1] = 0.2f; /* speed 0.36 */
    tr->gbest[0] = box(150, 150, 30, 40);
    run_update(f);
    assert_box_eq(tr->box[0], box(100, 100, 30, 40));

    tr->vel[0] = 0.5f;
    tr->vel[1] = 0.0f; /* speed exactly tau_v */
    run_update(f);
    assert_near(tr->box[0].u, 0.7 * 100.5 + 0.3 * 150.0, 1e-4);
    assert_near(tr->box[0].v, 0.7 * 100.0 + 0.3 * 150.0, 1e-4);

    /* zero velocity with a parallel-moving strong neighbour: no update */
    tr->n = 0;
    f->d.n = 0;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);
    add_track(f, 2, box(130, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    tr->gbest[0] = box(150, 150, 30, 40);
    {
        const uint32_t nei[1] = {1};
        set_neighbours(f, 0, nei, 1);
    }
    add_det(f, box(135, 100, 30, 40), 0.9f);
    match(f, 1, 0);
    run_update(f);
    assert_box_eq(tr->box[0], box(100, 100, 30, 40));
}

/* Births: an unmatched detection with conf >= birth_confidence starts a
 * track with the next id, in detection order; below it, nothing. */
static void test_update_births(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    gentrack_config *cfg = &f->cfg;
    cfg->birth_confidence = 0.6f;
    cfg->confirm_hits = 2;
    add_track(f, 7, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    f->next_id = 10;
    add_det(f, box(300, 300, 20, 50), 0.9f);   /* 0: born, id 10 */
    add_det(f, box(101, 100, 30, 40), 0.95f);  /* 1: matched */
    add_det(f, box(500, 300, 20, 50), 0.59f);  /* 2: too weak */
    add_det(f, box(700, 300, 24, 60), 0.6f);   /* 3: born at the threshold, id 11 */
    match(f, 0, 1);
    run_update(f);
    assert_int_equal(tr->n, 3);
    assert_int_equal(tr->id[0], 7);
    assert_int_equal(tr->id[1], 10);
    assert_int_equal(tr->id[2], 11);
    assert_int_equal(f->next_id, 12);
    assert_box_eq(tr->box[1], box(300, 300, 20, 50));
    assert_box_eq(tr->box[2], box(700, 300, 24, 60));
    assert_int_equal(tr->kind[1], GENTRACK_TRACK_NEW);
    assert_int_equal(tr->hits[1], 1);
    assert_int_equal(tr->confirmed[1], 0);
    assert_feq(tr->pen[1], 0.0f);
    assert_feq(tr->age[1], 0.0f);
    assert_feq(tr->vel[4], 0.0f);
    assert_feq(tr->conf[2], 0.6f);
    assert_int_equal(tr->cls[2], 43);
    assert_int_equal(tr->det[1], 0);
    assert_int_equal(tr->det[2], 3);
    assert_int_equal(f->d.track[0], 1);
    assert_int_equal(f->d.track[2], -1);
    assert_int_equal(f->d.track[3], 2);
    assert_int_equal(tr->hist_len[1], 1);
    assert_int_equal(count_events(f, 10, GENTRACK_EVENT_BORN), 1);
    assert_int_equal(count_events(f, 11, GENTRACK_EVENT_BORN), 1);
    assert_int_equal(count_kind(f, GENTRACK_EVENT_BORN), 2);
    assert_int_equal(count_kind(f, GENTRACK_EVENT_CONFIRMED), 0);
    assert_int_equal(f->ctr.births_refused, 0);

    /* confirm_hits = 1: born confirmed */
    cfg->confirm_hits = 1;
    tr->n = 0;
    f->d.n = 0;
    add_det(f, box(300, 300, 20, 50), 0.9f);
    run_update(f);
    assert_int_equal(tr->n, 1);
    assert_int_equal(tr->id[0], 12);
    assert_int_equal(tr->confirmed[0], 1);
    assert_int_equal(count_events(f, 12, GENTRACK_EVENT_CONFIRMED), 1);
}

/* Births beyond max_targets are refused and counted. */
static void test_update_births_refused(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    uint32_t k;
    tr->cap = 3;
    add_track(f, 1, box(100, 100, 30, 40), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 2, box(200, 100, 30, 40), 1, GENTRACK_TRACK_WEAK);
    tr->unmatched[1] = gentrack_coast_frames(&f->cfg) - 1; /* removed this frame: frees a slot */
    tr->lost[1] = (float)(tr->unmatched[1]);
    add_det(f, box(100, 100, 30, 40), 0.9f);
    for (k = 0; k < 4; k++)
        add_det(f, box(400 + 100 * (float)k, 300, 20, 50), 0.9f);
    match(f, 0, 0);
    run_update(f);
    assert_int_equal(tr->n, 3);
    assert_int_equal(tr->id[0], 1);
    assert_int_equal(tr->id[1], 3);
    assert_int_equal(tr->id[2], 4);
    assert_int_equal(f->next_id, 5);
    assert_int_equal(f->ctr.births_refused, 2);
    assert_int_equal(f->d.track[1], 1);
    assert_int_equal(f->d.track[2], 2);
    assert_int_equal(f->d.track[3], -1);
    assert_int_equal(f->d.track[4], -1);
    assert_int_equal(count_kind(f, GENTRACK_EVENT_BORN), 2);
}

/* ====================================================================== */
/* velocity regression                                                     */
/* ====================================================================== */

static void push_n(fixture *f, uint32_t t, uint32_t H, uint32_t from, uint32_t n)
{
    uint32_t k;
    for (k = from; k < from + n; k++) {
        const gentrack_box b = box(3.0f + 2.0f * (float)k, 10.0f - 0.5f * (float)k, 20.0f + 0.25f * (float)k, 40.0f);
        gentrack_history_push(&f->tr, t, H, &b);
    }
}

static void test_velocity_linear(void **state)
{
    fixture *f = *state;
    float v[4];
    f->tr.n = 2;
    push_n(f, 1, FX_H, 0, 10);
    assert_int_equal(f->tr.hist_len[1], 10);
    assert_int_equal(f->tr.hist_head[1], 9);
    gentrack_velocity_regress(&f->tr, 1, FX_H, 8, v);
    assert_feq(v[0], 2.0f);
    assert_feq(v[1], -0.5f);
    assert_feq(v[2], 0.25f);
    assert_feq(v[3], 0.0f);
    /* F larger than the entries: all entries */
    gentrack_velocity_regress(&f->tr, 1, FX_H, 16, v);
    assert_feq(v[0], 2.0f);
    /* two entries: the difference */
    gentrack_velocity_regress(&f->tr, 1, FX_H, 2, v);
    assert_feq(v[0], 2.0f);
    assert_feq(v[1], -0.5f);
}

/* Least squares, not end points: u_k = k^2 over k = 0..4 has slope
 * sum (k - 2)(k^2 - 6) / sum (k - 2)^2 = 40 / 10 = 4. */
static void test_velocity_least_squares(void **state)
{
    fixture *f = *state;
    float v[4];
    uint32_t k;
    f->tr.n = 1;
    for (k = 0; k < 5; k++) {
        const gentrack_box b = box((float)(k * k), k == 2 ? 7.0f : 5.0f, 10.0f, 10.0f);
        gentrack_history_push(&f->tr, 0, FX_H, &b);
    }
    gentrack_velocity_regress(&f->tr, 0, FX_H, 5, v);
    assert_near(v[0], 4.0, 1e-6);
    assert_near(v[1], 0.0, 1e-6); /* symmetric bump: no trend */
    assert_feq(v[2], 0.0f);
}

/* Window F: only the newest F entries count; older ones can be anything. */
static void test_velocity_window(void **state)
{
    fixture *f = *state;
    float v[4], w[4];
    uint32_t k;
    f->tr.n = 1;
    for (k = 0; k < 6; k++) {
        const gentrack_box junk = box(1000.0f * (float)k, -500.0f, 99.0f, 1.0f);
        gentrack_history_push(&f->tr, 0, FX_H, &junk);
    }
    push_n(f, 0, FX_H, 6, 4);
    gentrack_velocity_regress(&f->tr, 0, FX_H, 4, v);
    assert_feq(v[0], 2.0f);
    assert_feq(v[1], -0.5f);
    assert_feq(v[2], 0.25f);
    assert_feq(v[3], 0.0f);
    /* change the older entries in place: no effect */
    for (k = 0; k < 6; k++)
        f->tr.hist[k] = box(-7.0f * (float)k, 3e4f, 1.0f, 5e3f);
    gentrack_velocity_regress(&f->tr, 0, FX_H, 4, w);
    assert_memory_equal(v, w, sizeof(v));
    /* but a window of 5 reaches one of them */
    gentrack_velocity_regress(&f->tr, 0, FX_H, 5, w);
    assert_true(w[0] != 2.0f);
}

static void test_velocity_few_entries(void **state)
{
    fixture *f = *state;
    float v[4] = {9, 9, 9, 9};
    const gentrack_box b = box(5, 5, 5, 5);
    f->tr.n = 1;
    gentrack_velocity_regress(&f->tr, 0, FX_H, 8, v); /* no entries */
    assert_feq(v[0], 0.0f);
    assert_feq(v[3], 0.0f);
    gentrack_history_push(&f->tr, 0, FX_H, &b);
    v[0] = v[1] = v[2] = v[3] = 9.0f;
    gentrack_velocity_regress(&f->tr, 0, FX_H, 8, v); /* one entry */
    assert_feq(v[0], 0.0f);
    assert_feq(v[1], 0.0f);
    assert_feq(v[2], 0.0f);
    assert_feq(v[3], 0.0f);
    push_n(f, 0, FX_H, 0, 3);
    v[0] = 9.0f;
    gentrack_velocity_regress(&f->tr, 0, FX_H, 1, v); /* F = 1: one entry used */
    assert_feq(v[0], 0.0f);
}

/* After more than H pushes the ring wraps and the slope is still exact. */
static void test_velocity_ring_wrap(void **state)
{
    fixture *f = *state;
    const uint32_t H = 5;
    float v[4];
    uint32_t n;
    f->tr.n = 3;
    for (n = 1; n <= 23; n++) {
        push_n(f, 2, H, n - 1, 1);
        assert_int_equal(f->tr.hist_len[2], n < H ? n : H);
        assert_int_equal(f->tr.hist_head[2], (n - 1) % H);
        if (n >= 2) {
            gentrack_velocity_regress(&f->tr, 2, H, H, v);
            assert_feq(v[0], 2.0f);
            assert_feq(v[1], -0.5f);
            assert_feq(v[2], 0.25f);
            gentrack_velocity_regress(&f->tr, 2, H, 3, v);
            assert_feq(v[0], 2.0f);
        }
    }
    /* the ring of track 2 occupies slots 2H .. 3H-1 only */
    assert_int_equal(f->tr.hist_len[1], 0);
    assert_int_equal(f->tr.hist_len[0], 0);
    for (n = 0; n < FX_T * FX_H; n++)
        if (n < 2 * H || n >= 3 * H)
            assert_feq(f->tr.hist[n].w, 0.0f);
}

/* ====================================================================== */
/* detection intake                                                        */
/* ====================================================================== */

static gentrack_detection mkdet(float x, float y, float w, float h, float conf, int32_t cls)
{
    gentrack_detection d;
    d.x = x;
    d.y = y;
    d.w = w;
    d.h = h;
    d.confidence = conf;
    d.class_id = cls;
    return d;
}

/* Scores as they are (probabilities) and scores on a scale of 4. */
static const gentrack_score_map as_is = {1.0f, 0.0f}, by4 = {4.0f, 0.0f};

static void test_dets_reject_and_clamp(void **state)
{
    fixture *f = *state;
    gentrack_detection in[14];
    uint32_t rej = 99, drop = 99;
    in[0] = mkdet(10, 20, 30, 40, 0.5f, 1);            /* kept */
    in[1] = mkdet(NAN, 20, 30, 40, 0.5f, 2);           /* rejected */
    in[2] = mkdet(10, 20, INFINITY, 40, 0.5f, 3);      /* rejected */
    in[3] = mkdet(10, 20, 0, 40, 0.5f, 4);             /* rejected */
    in[4] = mkdet(10, 20, 30, -1, 0.5f, 5);            /* rejected */
    in[5] = mkdet(10, 20, 30, 40, NAN, 6);             /* rejected */
    in[6] = mkdet(10, 20, 30, 40, 1.7f, 7);            /* kept, conf 1 */
    in[7] = mkdet(10, 20, 30, 40, -0.3f, 8);           /* kept, conf 0 */
    in[8] = mkdet(-INFINITY, 20, 30, 40, 0.5f, 9);     /* rejected */
    in[9] = mkdet(FLT_MAX, 20, FLT_MAX, 40, 0.5f, 10); /* centre overflows: rejected */
    in[10] = mkdet(-5, -6, 2, 4, INFINITY, 11);        /* kept, conf 1 */
    in[11] = mkdet(0, 0, 1, 1, -INFINITY, 12);         /* kept, conf 0 */
    in[12] = mkdet(1, 2, 3, NAN, 0.9f, 13);            /* rejected */
    in[13] = mkdet(1, 2, 3, 4, 0.25f, 14);             /* kept */
    gentrack_dets_ingest(&f->d, in, 14, &as_is, f->heap, &rej, &drop);
    assert_int_equal(rej, 8);
    assert_int_equal(drop, 0);
    assert_int_equal(f->d.n, 6);
    {
        const uint32_t src[6] = {0, 6, 7, 10, 11, 13};
        const float conf[6] = {0.5f, 1.0f, 0.0f, 1.0f, 0.0f, 0.25f};
        uint32_t k;
        for (k = 0; k < 6; k++) {
            assert_int_equal(f->d.src[k], src[k]);
            assert_feq(f->d.conf[k], conf[k]);
            assert_int_equal(f->d.cls[k], (int32_t)src[k] + 1);
            assert_int_equal(f->d.track[k], -1);
            assert_int_equal(f->d.has_desc[k], 0);
        }
    }
    /* centre form */
    assert_box_eq(f->d.box[0], box(25, 40, 30, 40));
    assert_box_eq(f->d.box[3], box(-4, -4, 2, 4));
    /* nothing in: nothing out */
    gentrack_dets_ingest(&f->d, in, 0, &as_is, f->heap, &rej, &drop);
    assert_int_equal(f->d.n, 0);
    assert_int_equal(rej, 0);
    assert_int_equal(drop, 0);
}

/* Over capacity: the cap most confident (ties: lower index; ranking on the
 * clamped confidence), kept in input order. */
static void test_dets_cap_selection(void **state)
{
    fixture *f = *state;
    gentrack_detection in[10];
    uint32_t rej, drop, k;
    const float conf[10] = {0.5f, 0.9f, 0.5f, NAN, 0.5f, 0.9f, 0.1f, 0.5f, 0.95f, 0.2f};
    for (k = 0; k < 10; k++)
        in[k] = mkdet((float)k * 10.0f, 0, 4, 8, conf[k], (int32_t)k);
    f->d.cap = 4;
    gentrack_dets_ingest(&f->d, in, 10, &as_is, f->heap, &rej, &drop);
    /* usable: 9; kept 0.95@8, 0.9@1, 0.9@5, then 0.5 tie -> index 0 */
    assert_int_equal(rej, 1);
    assert_int_equal(drop, 5);
    assert_int_equal(f->d.n, 4);
    assert_int_equal(f->d.src[0], 0);
    assert_int_equal(f->d.src[1], 1);
    assert_int_equal(f->d.src[2], 5);
    assert_int_equal(f->d.src[3], 8);
    assert_feq(f->d.box[3].u, 82.0f);
    assert_int_equal(f->d.cls[2], 5);

    /* the scores rank, not the confidences they clamp to (1.0, 1.5 and 2.0
     * all become 1): the two highest scores stay, in input order */
    in[0] = mkdet(0, 0, 4, 8, 1.0f, 0);
    in[1] = mkdet(10, 0, 4, 8, 1.5f, 1);
    in[2] = mkdet(20, 0, 4, 8, 2.0f, 2);
    in[3] = mkdet(30, 0, 4, 8, -1.0f, 3);
    in[4] = mkdet(40, 0, 4, 8, 0.0f, 4);
    f->d.cap = 2;
    gentrack_dets_ingest(&f->d, in, 5, &as_is, f->heap, &rej, &drop);
    assert_int_equal(f->d.n, 2);
    assert_int_equal(drop, 3);
    assert_int_equal(f->d.src[0], 1);
    assert_int_equal(f->d.src[1], 2);
    assert_feq(f->d.conf[0], 1.0f);
    assert_feq(f->d.conf[1], 1.0f);
    f->d.cap = 4;
    gentrack_dets_ingest(&f->d, in, 5, &as_is, f->heap, &rej, &drop);
    /* -1 and 0 both clamp to 0, but 0 is the higher score: index 3 goes */
    assert_int_equal(f->d.src[3], 4);
    assert_feq(f->d.conf[3], 0.0f);
    /* a scale: scores of 2 and 3 against 4 are confidences 0.5 and 0.75 */
    in[0] = mkdet(0, 0, 4, 8, 2.0f, 0);
    in[1] = mkdet(10, 0, 4, 8, 3.0f, 1);
    f->d.cap = 5;
    gentrack_dets_ingest(&f->d, in, 2, &by4, f->heap, &rej, &drop);
    assert_feq(f->d.conf[0], 0.5f);
    assert_feq(f->d.conf[1], 0.75f);

    /* exactly at capacity: nothing dropped */
    f->d.cap = 5;
    gentrack_dets_ingest(&f->d, in, 5, &as_is, f->heap, &rej, &drop);
    assert_int_equal(f->d.n, 5);
    assert_int_equal(drop, 0);
    for (k = 0; k < 5; k++)
        assert_int_equal(f->d.src[k], k);
}

/* Random frames against a sort-based reference. */
static void test_dets_reference(void **state)
{
    fixture *f = *state;
    uint64_t rs = 8080;
    int it;
    for (it = 0; it < 300; it++) {
        gentrack_detection in[40];
        uint32_t n = (uint32_t)(sm_next(&rs) % 41), cap = 1 + (uint32_t)(sm_next(&rs) % FX_D);
        uint32_t idx[40], nu = 0, k, a, b, rej, drop, want_n;
        float cl[40];
        for (k = 0; k < n; k++) {
            /* quantised confidences make ties common; some out of range */
            const float c = (float)(sm_next(&rs) % 7) * 0.25f - 0.25f;
            in[k] = mkdet(sm_range(&rs, 0, 600), sm_range(&rs, 0, 400), sm_range(&rs, 1, 80), sm_range(&rs, 1, 80), c,
                          (int32_t)k);
            if (sm_next(&rs) % 9 == 0)
                in[k].w = -in[k].w;
            if (!(in[k].w > 0)) {
                cl[k] = 0;
                continue;
            }
            cl[k] = c < 0 ? 0.0f : (c > 1 ? 1.0f : c);
            idx[nu++] = k;
        }
        /* rank: score desc, index asc (the scores, not their clamped confidences) */
        for (a = 1; a < nu; a++)
            for (b = a; b > 0 && (in[idx[b - 1]].confidence < in[idx[b]].confidence); b--) {
                const uint32_t t = idx[b];
                idx[b] = idx[b - 1];
                idx[b - 1] = t;
            }
        want_n = nu < cap ? nu : cap;
        /* back to input order */
        for (a = 1; a < want_n; a++)
            for (b = a; b > 0 && idx[b - 1] > idx[b]; b--) {
                const uint32_t t = idx[b];
                idx[b] = idx[b - 1];
                idx[b - 1] = t;
            }
        f->d.cap = cap;
        gentrack_dets_ingest(&f->d, in, n, &as_is, f->heap, &rej, &drop);
        assert_int_equal(rej, n - nu);
        assert_int_equal(drop, nu - want_n);
        assert_int_equal(f->d.n, want_n);
        for (k = 0; k < want_n; k++) {
            assert_int_equal(f->d.src[k], idx[k]);
            assert_feq(f->d.conf[k], cl[idx[k]]);
        }
    }
}

/* ---- main ----------------------------------------------------------------- */

/* ====================================================================== */
/* extensions beyond the paper: velocity filter, coasting, size gate,      */
/* coast spread, time conversions                                           */
/* ====================================================================== */

/* The alpha-beta filter, by hand: the second match takes the detection and
 * the displacement per frame; later ones move the prediction by alpha of the
 * innovation and the centre velocity by beta of it per frame of the gap. */
static void test_velocity_filter_hand(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box prev = box(100, 200, 40, 80), z = box(110, 196, 44, 76);
    gentrack_box pred = box(104, 200, 40, 80), out;
    float v[4] = {4.0f, 0.0f, 1.5f, -2.0f};
    cfg->filter_gain_x = 0.5f;
    cfg->filter_gain_v = 0.25f;
    /* second match, after a gap of one frame: two frames of displacement */
    gentrack_velocity_filter(cfg, &prev, &pred, &z, 1, 2.0f, &out, v);
    assert_box_eq(out, z);
    assert_near(v[0], 5.0, 1e-6);  /* (110 - 100) / 2 */
    assert_near(v[1], -2.0, 1e-6); /* (196 - 200) / 2 */
    assert_true(v[2] == 0.0f && v[3] == 0.0f);
    /* a later match: innovation (6, -4, 4, -4) */
    v[0] = 4.0f;
    v[1] = 0.0f;
    gentrack_velocity_filter(cfg, &prev, &pred, &z, 7, 1.0f, &out, v);
    assert_box_eq(out, box(107, 198, 42, 78));
    assert_near(v[0], 4.0 + 0.25 * 6.0, 1e-6);
    assert_near(v[1], -1.0, 1e-6);
    assert_true(v[2] == 0.0f && v[3] == 0.0f);
    /* the same innovation after three missed frames moves the velocity by a
     * quarter as much: the error spread over four frames */
    v[0] = 4.0f;
    v[1] = 0.0f;
    gentrack_velocity_filter(cfg, &prev, &pred, &z, 7, 4.0f, &out, v);
    assert_box_eq(out, box(107, 198, 42, 78));
    assert_near(v[0], 4.0 + 0.25 * 6.0 / 4.0, 1e-6);
    /* alpha 1, beta 0: the detection, the velocity unchanged */
    cfg->filter_gain_x = 1.0f;
    cfg->filter_gain_v = 0.0f;
    v[0] = 4.0f;
    v[1] = 0.5f;
    pred = box(90, 210, 30, 60);
    gentrack_velocity_filter(cfg, &prev, &pred, &z, 3, 1.0f, &out, v);
    assert_box_eq(out, z);
    assert_true(v[0] == 4.0f && v[1] == 0.5f);
}

/* A constant-velocity walker seen with noise: the filter's velocity settles
 * on the true one and its boxes are closer to the truth than the raw
 * detections (the reason it is the default). Fixed seed. */
static void test_velocity_filter_converges(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    gentrack_rng rng;
    gentrack_box b = box(100, 300, 40, 100), prev;
    float v[4] = {0, 0, 0, 0};
    double err_raw = 0.0, err_filt = 0.0;
    uint32_t k;
    (void)f;
    gentrack_rng_seed(&rng, 77u, 1u);
    cfg->filter_gain_x = 0.5f;
    cfg->filter_gain_v = 0.1f;
    for (k = 1; k <= 200; k++) {
        const gentrack_box truth = box(100.0f + 3.0f * (float)k, 300.0f - 1.0f * (float)k, 40, 100);
        const gentrack_box z = box(truth.u + gentrack_rng_symmetric(&rng, 4.0f),
                                   truth.v + gentrack_rng_symmetric(&rng, 4.0f), 40, 100);
        gentrack_box pred = b;
        pred.u += v[0];
        pred.v += v[1];
        prev = b;
        gentrack_velocity_filter(cfg, &prev, &pred, &z, k, 1.0f, &b, v);
        if (k > 50) {
            err_raw += fabs(z.u - truth.u) + fabs(z.v - truth.v);
            err_filt += fabs(b.u - truth.u) + fabs(b.v - truth.v);
        }
    }
    assert_near(v[0], 3.0, 0.5);
    assert_near(v[1], -1.0, 0.5);
    assert_true(err_filt < 0.8 * err_raw);
}

/* The update with the filter: a strong track gets the filtered box and
 * velocity; the regression is not run over it. */
static void test_update_filter_strong(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    gentrack_config *cfg = &f->cfg;
    uint32_t t;
    cfg->velocity_model = GENTRACK_VELOCITY_FILTER;
    cfg->filter_gain_x = 0.5f;
    cfg->filter_gain_v = 0.1f;
    t = add_track(f, 1, box(100, 100, 30, 60), 1, GENTRACK_TRACK_STRONG);
    tr->vel[0] = 2.0f;
    tr->pred[t] = box(102, 100, 30, 60);
    match(f, t, add_det(f, box(106, 104, 34, 56), 0.9f));
    run_update(f);
    assert_box_eq(tr->box[0], box(104, 102, 32, 58));
    assert_near(tr->vel[0], 2.4, 1e-6);
    assert_near(tr->vel[1], 0.4, 1e-6);
    assert_true(tr->vel[2] == 0.0f && tr->vel[3] == 0.0f);
    assert_int_equal(tr->unmatched[0], 0);
}

/* coast_model VELOCITY: a weak track moves by its own velocity, keeps its
 * size and velocity, whatever its neighbours and global best say. */
static void test_update_coast_velocity(void **state)
{
    fixture *f = *state;
    gentrack_tracks *tr = &f->tr;
    gentrack_config *cfg = &f->cfg;
    const uint32_t nei[1] = {1};
    cfg->coast_model = GENTRACK_COAST_VELOCITY;
    cfg->velocity_model = GENTRACK_VELOCITY_FILTER;
    add_track(f, 1, box(100, 100, 30, 60), 1, GENTRACK_TRACK_STRONG);
    add_track(f, 2, box(300, 100, 30, 60), 1, GENTRACK_TRACK_STRONG);
    tr->vel[0] = 0.2f; /* below tau_v: the paper would hold it */
    tr->vel[1] = -0.1f;
    tr->gbest[0] = box(500, 500, 30, 60);
    set_neighbours(f, 0, nei, 1);
    match(f, 1, add_det(f, box(320, 100, 30, 60), 0.9f));
    run_update(f);
    assert_int_equal(tr->kind[0], GENTRACK_TRACK_WEAK);
    assert_near(tr->box[0].u, 100.2, 1e-4);
    assert_near(tr->box[0].v, 99.9, 1e-4);
    assert_true(tr->box[0].w == 30.0f && tr->box[0].h == 60.0f);
    assert_true(tr->vel[0] == 0.2f && tr->vel[1] == -0.1f);
}

/* The size gate of the valid-pair mask: heights may differ by at most the
 * ratio, both ways; 0 switches it off. */
static void test_pair_valid_size_gate(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box det = box(100, 200, 40, 100);
    gentrack_box t = box(100, 200, 40, 130);
    cfg->pair_radius = 1.5f;
    cfg->size_gate = 1.3f;
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 1); /* exactly 1.3 */
    t.h = 131.0f;
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 0);
    t.h = 100.0f / 1.3f + 0.01f;
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 1);
    t.h = 100.0f / 1.3f - 0.5f;
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 0);
    t.h = 300.0f; /* the width plays no part; the centre is close */
    t.w = 40.0f;
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 0);
    cfg->size_gate = 0.0f;
    assert_int_equal(gentrack_pair_valid(cfg, &t, &det), 1);
}

/* coast_spread: the state perturbation grows with the spread factor the
 * tracker passes (1 + coast_spread * seconds coasted). */
static void test_sample_spread(void **state)
{
    fixture *f = *state;
    gentrack_config *cfg = &f->cfg;
    const gentrack_box X = box(500.0f, 300.0f, 60.0f, 120.0f);
    const float V[4] = {0, 0, 0, 0};
    double widest = 0.0;
    uint32_t seed, s;
    cfg->box_noise = 0.1f;
    cfg->velocity_noise = 0.0f;
    for (seed = 0; seed < 100; seed++) {
        gentrack_lanes rng;
        gentrack_lanes_seed(&rng, 0x5eedu + seed, 9u);
        gentrack_sample_particles(cfg, &rng, &X, V, &f->p, 0, 3.0f);
        for (s = 0; s < FX_S; s++) {
            const double r = fabs((double)f->p.x[0][s] - X.u);
            /* three times the paper's bound, and no more */
            assert_true(r <= 3.0 * cfg->noise_share * cfg->box_noise * cfg->box_noise_bound * X.w + 1e-3);
            widest = fmax(widest, r);
        }
    }
    assert_true(widest > 1.5 * cfg->noise_share * cfg->box_noise * cfg->box_noise_bound * X.w);
}

/* Seconds to frames: the coast limit rounds up (at least 1), the report
 * window down; a product a hair above an integer is that integer. */
static void test_time_frames(void **state)
{
    gentrack_config c;
    (void)state;
    gentrack_config_default(&c);
    c.frame_rate = 30.0f;
    c.max_coast_s = 1.0f;
    c.report_coast_s = 0.17f;
    assert_int_equal(gentrack_coast_frames(&c), 30);
    assert_int_equal(gentrack_report_frames(&c), 5);
    c.frame_rate = 14.0f;
    assert_int_equal(gentrack_coast_frames(&c), 14);
    assert_int_equal(gentrack_report_frames(&c), 2); /* 2.38 */
    c.frame_rate = 25.0f;
    c.max_coast_s = 0.61f;                           /* 15.25 frames */
    assert_int_equal(gentrack_coast_frames(&c), 16);
    c.max_coast_s = 0.001f;
    assert_int_equal(gentrack_coast_frames(&c), 1);
    c.frame_rate = 29.97f;
    c.max_coast_s = 10.0f / 29.97f;
    assert_int_equal(gentrack_coast_frames(&c), 10);
    c.report_coast_s = 0.0f;
    assert_int_equal(gentrack_report_frames(&c), 0);
    c.frame_rate = GENTRACK_FRAME_RATE_MAX;
    c.max_coast_s = GENTRACK_MAX_COAST_S_LIMIT;
    c.report_coast_s = GENTRACK_MAX_COAST_S_LIMIT;
    assert_int_equal(gentrack_coast_frames(&c), 3600000u);
    assert_int_equal(gentrack_report_frames(&c), 3600000u);
}

#define FX(t) cmocka_unit_test_setup_teardown(t, fx_setup, fx_teardown)


/* The libm-free exp of eq.7: within 3 ulp of exp over [-87, 0] (checked in
 * double), exact at 0, defined at the edges. */
static void test_exp_neg(void **state)
{
    uint64_t rs = 99;
    double worst = 0.0;
    int i;
    (void)state;
    assert_true(gentrack_exp_neg(0.0f) == 1.0f);
    assert_true(gentrack_exp_neg(-0.0f) == 1.0f);
    assert_true(gentrack_exp_neg(3.0f) == 1.0f);
    assert_true(gentrack_exp_neg(-INFINITY) == 0.0f);
    assert_true(gentrack_exp_neg(NAN) == 0.0f);
    assert_true(gentrack_exp_neg(-90.0f) == 0.0f);
    for (i = 0; i < 200000; i++) {
        const float x = i < 1000 ? -(float)i * 0.087f : sm_range(&rs, -87.0, 0.0);
        const double want = exp((double)x), got = gentrack_exp_neg(x);
        const double ulp = (double)nextafterf((float)want, INFINITY) - (double)(float)want;
        const double err = fabs(got - want) / ulp;
        worst = err > worst ? err : worst;
        assert_true(err <= 3.0);
    }
    print_message("gentrack_exp_neg: at most %.2f ulp from exp over [-87, 0]\n", worst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clamp_velocity),
        FX(test_sample_bounds_many_seeds),
        FX(test_sample_velocity_bounds),
        FX(test_sample_state_bounds),
        FX(test_sample_zero_exploration),
        FX(test_sample_min_side),
        FX(test_sample_deterministic),
        cmocka_unit_test(test_pso_constriction),
        cmocka_unit_test(test_fitness_motion),
        cmocka_unit_test(test_cosine),
        cmocka_unit_test(test_exp_neg),
        FX(test_find_neighbours_hand),
        FX(test_find_neighbours_reference),
        FX(test_find_neighbours_same_as_all_pairs),
        FX(test_fitness_social_hand),
        FX(test_fitness_eq2_motion_only),
        FX(test_fitness_history_reference),
        FX(test_pso_move_and_evaluate),
        FX(test_pso_move_and_evaluate_chunks),
        FX(test_pso_full_refinement),
        FX(test_pso_shared_swarm_same_result),
        FX(test_pair_cost_terms),
        FX(test_motion_cost_hand_and_reference),
        FX(test_pair_cost_reference),
        FX(test_pair_cost_kernel_precision),
        FX(test_pair_valid),
        FX(test_pair_valid_no_overflow),
        cmocka_unit_test(test_recovery_trust),
        cmocka_unit_test(test_weak_delta),
        cmocka_unit_test(test_entrance_penalty),
        cmocka_unit_test(test_median),
        cmocka_unit_test(test_sort_by_key),
        FX(test_update_matched),
        FX(test_update_unmatched_eq7),
        FX(test_update_trust_with_strong_neighbour),
        FX(test_update_removal_and_compaction),
        FX(test_update_age_limit),
        FX(test_update_eq8_neighbours),
        FX(test_update_eq8_cosine_below_threshold),
        FX(test_update_eq9_no_neighbours),
        FX(test_update_tau_gate),
        FX(test_update_births),
        FX(test_update_births_refused),
        FX(test_velocity_linear),
        FX(test_velocity_least_squares),
        FX(test_velocity_window),
        FX(test_velocity_few_entries),
        FX(test_velocity_ring_wrap),
        FX(test_dets_reject_and_clamp),
        FX(test_dets_cap_selection),
        FX(test_dets_reference),
        FX(test_velocity_filter_hand),
        FX(test_velocity_filter_converges),
        FX(test_update_filter_strong),
        FX(test_update_coast_velocity),
        FX(test_pair_valid_size_gate),
        FX(test_sample_spread),
        cmocka_unit_test(test_time_frames),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
