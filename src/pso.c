#include "pso.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "switches.h"
#include "sample.h"
#include "sort.h"

float gentrack_pso_constriction(float c1, float c2)
{
    const float phi = c1 + c2;
    /* validated phi > 4, so the root is real and chi in (0, 1) */
    return 2.0f / fabsf(2.0f - phi - sqrtf(phi * phi - 4.0f * phi));
}

static float centre_dist(float du, float dv)
{
    return sqrtf(du * du + dv * dv);
}

/* Keeps the GENTRACK_MAX_NEIGHBOURS nearest candidates in best[]/nei[],
 * sorted by (distance, index): the same list whatever order the candidates
 * come in. */
static void keep_nearest(float *best, uint16_t *nei, uint32_t *n, float d, uint32_t j)
{
    uint32_t k;
    if (*n == GENTRACK_MAX_NEIGHBOURS &&
        (d > best[*n - 1] || (d == best[*n - 1] && j > nei[*n - 1])))
        return;
    k = *n < GENTRACK_MAX_NEIGHBOURS ? (*n)++ : *n - 1;
    while (k > 0 && (best[k - 1] > d || (best[k - 1] == d && nei[k - 1] > j))) {
        best[k] = best[k - 1];
        nei[k] = nei[k - 1];
        k--;
    }
    best[k] = d;
    nei[k] = (uint16_t)j;
}

/* Candidates of track i on one side of it in the u order (step +1 or -1
 * from rank r): the scan stops at the first track whose |du| alone reaches
 * eps, since the centre distance is at least |du|. */
static void scan_side(const gentrack_tracks *tr, uint32_t r, int step, float eps, float *best, uint16_t *nei,
                      uint32_t *n)
{
    const uint32_t i = tr->by_u[r];
    const gentrack_box *a = &tr->box[i];
    uint32_t q = r;
    while (step > 0 ? q + 1u < tr->n : q > 0u) {
        uint32_t j;
        float d;
        q = step > 0 ? q + 1u : q - 1u;
        j = tr->by_u[q];
        if (!(fabsf(tr->box[j].u - a->u) < eps))
            return;
        d = centre_dist(tr->box[j].u - a->u, tr->box[j].v - a->v);
        if (d < eps)
            keep_nearest(best, nei, n, d, j);
    }
}

void gentrack_find_neighbours(const gentrack_config *cfg, gentrack_tracks *tr)
{
    uint32_t i, r;
    /* order by centre u (non-finite last, where no scan reaches them), then
     * scan outwards from each track while |du| < eps: O(T log T) plus the
     * tracks within eps in u, instead of every pair */
    for (i = 0; i < tr->n; i++) {
        tr->by_u[i] = i;
        tr->key_u[i] = isfinite(tr->box[i].u) ? tr->box[i].u : HUGE_VALF;
    }
    gentrack_sort_by_key(tr->by_u, tr->n, tr->key_u);
    for (r = 0; r < tr->n; r++) {
        const uint32_t t = tr->by_u[r];
        const gentrack_box *a = &tr->box[t];
        const float eps = cfg->neighbour_radius * gentrack_box_diag(a);
        float best[GENTRACK_MAX_NEIGHBOURS];
        uint32_t n = 0;
        if (isfinite(a->u)) {
            scan_side(tr, r, -1, eps, best, &tr->nei[t * GENTRACK_MAX_NEIGHBOURS], &n);
            scan_side(tr, r, +1, eps, best, &tr->nei[t * GENTRACK_MAX_NEIGHBOURS], &n);
        }
        tr->n_nei[t] = (uint8_t)n;
    }
}

/* eq.3 f_m from a squared distance: 1 - min(|e| / d_om, 1); 0 for NaN. */
static inline float motion_fit(float e2, float d_om)
{
    /* both operands computed, then a select: vectorises (and NaN gives 0) */
    const float f = 1.0f - sqrtf(e2) / d_om;
    return f > 0.0f ? f : 0.0f;
}

static int norm_ok(float d_om)
{
    return d_om > 0.0f && isfinite(d_om);
}

#if GENTRACK_TESTING
float gentrack_fitness_motion(const float a[4], const float b[4], float d_om)
{
    float s = 0.0f;
    int k;
    if (!norm_ok(d_om))
        return 0.0f;
    for (k = 0; k < 4; k++) {
        const float e = a[k] - b[k];
        s += e * e;
    }
    return motion_fit(s, d_om);
}
#endif

float gentrack_cosine(const float *a, const float *b, uint32_t n)
{
    float ab = 0.0f, aa = 0.0f, bb = 0.0f, c;
    uint32_t k;
    for (k = 0; k < n; k++) {
        ab += a[k] * b[k];
        aa += a[k] * a[k];
        bb += b[k] * b[k];
    }
    if (!(aa > 0.0f) || !(bb > 0.0f))
        return 0.0f;
    c = ab / sqrtf(aa * bb);
    /* non-negative inputs give c >= 0; rounding can step past 1 */
    return c > 1.0f ? 1.0f : (c > 0.0f ? c : 0.0f);
}

/* Per-track constants of the fitness, computed once per track and frame
 * instead of once per particle evaluation. */
typedef struct track_consts {
    float d_om;     /* eq.3 motion normaliser */
    float eps2;     /* 2 * epsilon_nei of eq.4 */
    float vs_max;   /* |V_s^max| of eq.4 (centre components) */
} track_consts;

static void consts_of(const gentrack_pso_ctx *c, uint32_t t, track_consts *k)
{
    const gentrack_config *cfg = c->cfg;
    const gentrack_box *me = &c->tr->box[t];
    const float diag = gentrack_box_diag(me);
    gentrack_motion_bounds mb;
    gentrack_motion_bounds_of(cfg, me, &mb);
    k->d_om = cfg->fitness_motion_range * diag;
    k->eps2 = 2.0f * cfg->neighbour_radius * diag;
    /* V_s^max = V^max + U_V^max, as a magnitude of the centre velocity */
    k->vs_max = centre_dist(mb.max_speed[0] + mb.uv[0], mb.max_speed[1] + mb.uv[1]) * c->steps;
}

/* The four component arrays of m particle positions. */
typedef struct chunk_pos {
    const float *x[4];
} chunk_pos;

/*
 * eq.4 for m positions (u, v of pos) of track t, into out[]. The loops run
 * over the positions for each neighbour, so they vectorise; each position
 * still sums its neighbours in order, as a scalar loop would.
 */
static void social_chunk(const gentrack_pso_ctx *c, uint32_t t, const chunk_pos *pos, uint32_t m,
                         const track_consts *kc, float *out)
{
    const gentrack_tracks *tr = c->tr;
    const gentrack_config *cfg = c->cfg;
    const uint32_t n = tr->n_nei[t];
    const uint16_t *nei = &tr->nei[t * GENTRACK_MAX_NEIGHBOURS];
    const float mu = tr->box[t].u, mv = tr->box[t].v, steps = c->steps;
    /* min(d, bound) / bound as min(d / bound, 1), with the reciprocal taken
     * once per track. |V_s^max| = 0 makes every velocity term 1: a zero
     * reciprocal and a floor of 1 give max(0, 1) = 1 without a division by 0 */
    const float ie = 1.0f / kc->eps2;
    const int vzero = !(kc->vs_max > 0.0f);
    const float iv = vzero ? 0.0f : 1.0f / kc->vs_max, q_min = vzero ? 1.0f : 0.0f;
    const float *xu = pos->x[0], *xv = pos->x[1];
    float *sp = out, sv[GENTRACK_PARTICLE_CHUNK]; /* the position sums in out: less stack */
    uint32_t k, s;

    if (n == 0) {
        GENTRACK_VECTOR_LOOP
        for (s = 0; s < m; s++)
            out[s] = 1.0f;
        return;
    }
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++)
        sp[s] = sv[s] = 0.0f;
    for (k = 0; k < n; k++) {
        const uint32_t j = nei[k];
        const float ju = tr->box[j].u, jv = tr->box[j].v;
        const float ku = tr->vel[4 * j] * steps, kv = tr->vel[4 * j + 1] * steps;
        GENTRACK_VECTOR_LOOP
        for (s = 0; s < m; s++) {
            const float du = xu[s] - ju, dv = xv[s] - jv;
            const float wu = (xu[s] - mu) - ku, wv = (xv[s] - mv) - kv;
            const float p = sqrtf(du * du + dv * dv) * ie, qr = sqrtf(wu * wu + wv * wv) * iv;
            const float q = qr > q_min ? qr : q_min;
            sp[s] += p < 1.0f ? p : 1.0f;
            sv[s] += q < 1.0f ? q : 1.0f;
        }
    }
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++)
        out[s] = (cfg->social_position_weight * sp[s] + cfg->social_velocity_weight * sv[s]) / (float)n;
}

#if GENTRACK_TESTING
float gentrack_fitness_social(const gentrack_pso_ctx *c, uint32_t t, const float x[4])
{
    const chunk_pos pos = {{&x[0], &x[1], &x[2], &x[3]}};
    track_consts k;
    float out;
    consts_of(c, t, &k);
    social_chunk(c, t, &pos, 1, &k, &out);
    return out;
}
#endif

/* eq.3 f_m of m positions against one reference box, into out[]. */
static void motion_to_box(const chunk_pos *pos, uint32_t m, const gentrack_box *ref, float d_om, float *out)
{
    const float r0 = ref->u, r1 = ref->v, r2 = ref->w, r3 = ref->h;
    uint32_t s;
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++) {
        const float e0 = pos->x[0][s] - r0, e1 = pos->x[1][s] - r1;
        const float e2 = pos->x[2][s] - r2, e3 = pos->x[3][s] - r3;
        out[s] = motion_fit(((e0 * e0 + e1 * e1) + e2 * e2) + e3 * e3, d_om);
    }
}

/* eq.3 f_m of m positions against m other positions, into out[]. */
static void motion_to_each(const chunk_pos *pos, const chunk_pos *ref, uint32_t m, float d_om, float *out)
{
    uint32_t s;
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++) {
        const float e0 = pos->x[0][s] - ref->x[0][s], e1 = pos->x[1][s] - ref->x[1][s];
        const float e2 = pos->x[2][s] - ref->x[2][s], e3 = pos->x[3][s] - ref->x[3][s];
        out[s] = motion_fit(((e0 * e0 + e1 * e1) + e2 * e2) + e3 * e3, d_om);
    }
}

/* eq.3's appearance terms of m particles from index i0, added to fh, fp. */
static void appearance_chunk(const gentrack_pso_ctx *c, uint32_t t, uint32_t i0, uint32_t m, float *fh, float *fp)
{
    const gentrack_particles *p = c->p;
    const uint32_t A = c->desc_len;
    uint32_t s;
    for (s = 0; s < m; s++) {
        const float *dx = &p->desc[(size_t)(i0 + s) * A];
        if (c->tr->has_ref[t])
            fh[s] += c->fitness_appearance_weight * gentrack_cosine(dx, &c->tr->ref_desc[(size_t)t * A], A);
        fp[s] += c->fitness_appearance_weight * gentrack_cosine(dx, &p->prev_desc[(size_t)(i0 + s) * A], A);
    }
}

/* eq.2 fitness of the m particles of track t from its particle s0, into f[]. */
static void fitness_chunk(const gentrack_pso_ctx *c, uint32_t t, uint32_t s0, uint32_t m, const track_consts *kc,
                          int at_prior, float *f)
{
    const gentrack_config *cfg = c->cfg;
    const gentrack_particles *p = c->p;
    const uint32_t i0 = t * p->per_target + s0, w0 = gentrack_swarm_base(p, t) + s0;
    const chunk_pos pos = {{p->x[0] + i0, p->x[1] + i0, p->x[2] + i0, p->x[3] + i0}};
    const chunk_pos prev = {{p->prev_x[0] + w0, p->prev_x[1] + w0, p->prev_x[2] + w0, p->prev_x[3] + w0}};
    const float lm = c->fitness_motion_weight, sh = cfg->fitness_history_weight, sp = cfg->fitness_personal_weight, si = cfg->fitness_social_weight;
    float fh[GENTRACK_PARTICLE_CHUNK], fp[GENTRACK_PARTICLE_CHUNK];
    uint32_t s;

    /* eq.3 for the history term (against the track's prediction) and the
     * exploration term (against the particle's prior position) */
    if (norm_ok(kc->d_om)) {
        motion_to_box(&pos, m, &c->tr->pred[t], kc->d_om, fh);
        /* a fresh swarm sits on its prior positions: f_m(0) = 1 exactly */
        if (at_prior) {
            GENTRACK_VECTOR_LOOP
            for (s = 0; s < m; s++)
                fp[s] = 1.0f;
        } else {
            motion_to_each(&pos, &prev, m, kc->d_om, fp);
        }
    } else {
        GENTRACK_VECTOR_LOOP
        for (s = 0; s < m; s++)
            fh[s] = fp[s] = 0.0f;
    }
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++) {
        fh[s] *= lm;
        fp[s] *= lm;
    }
    if (GENTRACK_HAS_APPEARANCE && c->fitness_appearance_weight > 0.0f)
        appearance_chunk(c, t, i0, m, fh, fp);
    social_chunk(c, t, &pos, m, kc, f); /* f_PSO^i first, in f: less stack */
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++)
        f[s] = sh * fh[s] + sp * fp[s] + si * f[s];
}

#if GENTRACK_TESTING
float gentrack_fitness(const gentrack_pso_ctx *c, uint32_t t, uint32_t s)
{
    track_consts k;
    float f;
    consts_of(c, t, &k);
    fitness_chunk(c, t, s, 1, &k, 0, &f);
    return f;
}
#endif

/* The first of one chunk's GENTRACK_PARTICLE_CHUNK fitness values that
 * compares highest, the same index as the scan in update_gbest, without its
 * unpredictable branches: a NaN first value is the answer (nothing compares
 * above it); later NaNs never are, so they count as -inf; the maximum of the
 * rest does not depend on the order it is taken in (only +-0 may come out
 * either way, and they compare equal), and the answer is the first index
 * holding a value equal to it. */
typedef char gentrack_chunk_is_16_[GENTRACK_PARTICLE_CHUNK == 16u ? 1 : -1];

static uint32_t first_best_chunk(const float *f)
{
    float v[GENTRACK_PARTICLE_CHUNK];
    uint32_t s, bits = 0, b = 0;
    float m;
    if (!(f[0] == f[0]))
        return 0;
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < GENTRACK_PARTICLE_CHUNK; s++)
        v[s] = f[s] == f[s] ? f[s] : -INFINITY;
    /* the maximum by halves (the chunk is 16) */
    for (s = 0; s < 8u; s++)
        v[s] = v[s + 8u] > v[s] ? v[s + 8u] : v[s];
    for (s = 0; s < 4u; s++)
        v[s] = v[s + 4u] > v[s] ? v[s + 4u] : v[s];
    for (s = 0; s < 2u; s++)
        v[s] = v[s + 2u] > v[s] ? v[s + 2u] : v[s];
    m = v[1] > v[0] ? v[1] : v[0];
    for (s = 0; s < GENTRACK_PARTICLE_CHUNK; s++)
        bits |= (uint32_t)(f[s] == m) << s;
#if defined(__GNUC__)
    b = (uint32_t)__builtin_ctz(bits); /* bits != 0: m is f[0] or above it */
#else
    while (!(bits & 1u)) {
        bits >>= 1;
        b++;
    }
#endif
    return b;
}

static void update_gbest(const gentrack_pso_ctx *c, uint32_t t, uint32_t S)
{
    const gentrack_particles *p = c->p;
    const uint32_t base = gentrack_swarm_base(p, t);
    const float *f = p->bfit + base;
    float best = f[0];
    uint32_t s, b = 0;
    /* the first particle with the highest fitness: one scan keeping the
     * strictly better (NaN never replaces the best; a NaN first particle
     * stays, as nothing compares above it) */
    if (GENTRACK_CHUNK_COPY && S == GENTRACK_PARTICLE_CHUNK)
        b = first_best_chunk(f);
    else
        for (s = 1; s < S; s++)
            if (f[s] > best) {
                best = f[s];
                b = s;
            }
    b += base;
    c->tr->gbest[t].u = p->bx[0][b];
    c->tr->gbest[t].v = p->bx[1][b];
    c->tr->gbest[t].w = p->bx[2][b];
    c->tr->gbest[t].h = p->bx[3][b];
    c->tr->gbest_fit[t] = p->bfit[b];
}

/* The chunks of track t's particles: chunk_len(S, s) particles from s. */
static uint32_t chunk_len(uint32_t S, uint32_t s)
{
    return S - s < GENTRACK_PARTICLE_CHUNK ? S - s : GENTRACK_PARTICLE_CHUNK;
}

/* A fresh swarm for track t: PSO velocities 0, personal bests and prior
 * positions at the sampled positions. */
static void swarm_start(gentrack_particles *p, uint32_t t, uint32_t S)
{
    const uint32_t i0 = t * S, w0 = gentrack_swarm_base(p, t);
    int k;
    for (k = 0; k < 4; k++) {
        const float *x = p->x[k] + i0;
        float *vx = p->vx[k] + w0;
        memcpy(p->bx[k] + w0, x, S * sizeof(float));
        memcpy(p->prev_x[k] + w0, x, S * sizeof(float));
        memset(vx, 0, S * sizeof(float)); /* +0.0f */
    }
}

/* The body of gentrack_pso_init for S particles per track. */
static inline void pso_init_s(const gentrack_pso_ctx *c, uint32_t t, uint32_t S)
{
    const uint32_t w0 = gentrack_swarm_base(c->p, t);
    track_consts k;
    uint32_t s;
    swarm_start(c->p, t, S);
    consts_of(c, t, &k);
    for (s = 0; s < S; s += GENTRACK_PARTICLE_CHUNK)
        fitness_chunk(c, t, s, chunk_len(S, s), &k, 1, &c->p->bfit[w0 + s]);
    update_gbest(c, t, S);
}

/* The body of gentrack_pso_init (cloned: see GENTRACK_PARTICLE_KERNEL);
 * one chunk per track (the default) gets its own copy with the loop bounds
 * known to the compiler. */
GENTRACK_PARTICLE_KERNEL static void pso_init_k(const gentrack_pso_ctx *c, uint32_t t)
{
    if (GENTRACK_CHUNK_COPY && c->p->per_target == GENTRACK_PARTICLE_CHUNK)
        pso_init_s(c, t, GENTRACK_PARTICLE_CHUNK);
    else
        pso_init_s(c, t, c->p->per_target);
}

void gentrack_pso_init(const gentrack_pso_ctx *c, uint32_t t)
{
    pso_init_k(c, t);
}

/* The constants of one PSO move (eq. of the constriction-factor update). */
typedef struct move_consts {
    float chi, c1, c2;
} move_consts;

/* One component of m particles: velocity, position and prior position;
 * g is the global best's component, l the velocity bound, lo the floor. */
static void move_component(float *restrict x, float *restrict vx, const float *restrict bx, float *restrict px,
                           const float *restrict r1, const float *restrict r2, uint32_t m, const move_consts *mc,
                           float g, float l, float lo)
{
    const float chi = mc->chi, c1 = mc->c1, c2 = mc->c2;
    uint32_t s;
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++) {
        const float xs = x[s];
        float v = chi * (vx[s] + c1 * r1[s] * (bx[s] - xs) + c2 * r2[s] * (g - xs));
        float xn;
        v = v > l ? l : v;
        v = v < -l ? -l : v;
        xn = xs + v;
        vx[s] = v;
        px[s] = xs;
        x[s] = xn < lo ? lo : xn;
    }
}

/* One constriction-factor move of m particles: positions from index i0,
 * swarm state from w0; r holds 4m draws for the cognitive term then 4m for
 * the social term. */
static void move_chunk(const gentrack_pso_ctx *c, gentrack_particles *p, const float gb[4], const float lim[4],
                       const float *r, uint32_t i0, uint32_t w0, uint32_t m)
{
    const move_consts mc = {c->chi, c->cfg->pso_cognitive, c->cfg->pso_social};
    uint32_t k;
    for (k = 0; k < 4; k++)
        move_component(p->x[k] + i0, p->vx[k] + w0, p->bx[k] + w0, p->prev_x[k] + w0, r + k * m, r + (4u + k) * m, m,
                       &mc, gb[k], lim[k], k >= 2 ? GENTRACK_MIN_SIDE : -FLT_MAX);
}

/* The body of gentrack_pso_move for S particles per track. */
static inline void pso_move_s(const gentrack_pso_ctx *c, gentrack_lanes *rng, uint32_t t, uint32_t S)
{
    gentrack_particles *p = c->p;
    const gentrack_box *g = &c->tr->gbest[t];
    const float gb[4] = {g->u, g->v, g->w, g->h};
    float lim[4], *r = p->chunk;
    gentrack_motion_bounds mb;
    uint32_t s;
    int k;

    gentrack_motion_bounds_of(c->cfg, &c->tr->box[t], &mb);
    for (k = 0; k < 4; k++)
        lim[k] = (mb.max_speed[k] + mb.uv[k]) * c->steps; /* V_s^max per component, over the step */
    for (s = 0; s < S; s += GENTRACK_PARTICLE_CHUNK) {
        const uint32_t m = chunk_len(S, s);
        gentrack_lanes_unit(rng, r, 8u * m);
        move_chunk(c, p, gb, lim, r, t * S + s, gentrack_swarm_base(p, t) + s, m);
    }
}

/* The body of gentrack_pso_move (cloned: see GENTRACK_PARTICLE_KERNEL). */
GENTRACK_PARTICLE_KERNEL static void pso_move_k(const gentrack_pso_ctx *c, gentrack_lanes *rng, uint32_t t)
{
    if (GENTRACK_CHUNK_COPY && c->p->per_target == GENTRACK_PARTICLE_CHUNK)
        pso_move_s(c, rng, t, GENTRACK_PARTICLE_CHUNK);
    else
        pso_move_s(c, rng, t, c->p->per_target);
}

void gentrack_pso_move(const gentrack_pso_ctx *c, gentrack_lanes *rng, uint32_t t)
{
    pso_move_k(c, rng, t);
}

/* One component of m personal bests: bx[s] takes x[s] where f[s] beats
 * bfit[s]. Every element is loaded and stored (a select, not a branch), with
 * restrict so that the loop vectorises also when m is a constant. */
static void keep_component(float *restrict bx, const float *restrict x, const float *restrict f,
                           const float *restrict bfit, uint32_t m)
{
    uint32_t s;
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++) {
        const float xs = x[s], bs = bx[s];
        bx[s] = f[s] > bfit[s] ? xs : bs;
    }
}

/* Personal bests (swarm index w0) of m particles (position index i0)
 * given their fitness f[]. */
static void keep_better(gentrack_particles *p, const float *f, uint32_t i0, uint32_t w0, uint32_t m)
{
    float *bfit = p->bfit + w0;
    uint32_t s;
    int k;
    for (k = 0; k < 4; k++)
        keep_component(p->bx[k] + w0, p->x[k] + i0, f, bfit, m);
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++)
        bfit[s] = f[s] > bfit[s] ? f[s] : bfit[s];
}

/* The body of gentrack_pso_evaluate for S particles per track. */
static inline void pso_evaluate_s(const gentrack_pso_ctx *c, uint32_t t, uint32_t S)
{
    float f[GENTRACK_PARTICLE_CHUNK];
    track_consts kc;
    uint32_t s;
    consts_of(c, t, &kc);
    for (s = 0; s < S; s += GENTRACK_PARTICLE_CHUNK) {
        const uint32_t m = chunk_len(S, s);
        fitness_chunk(c, t, s, m, &kc, 0, f);
        keep_better(c->p, f, t * S + s, gentrack_swarm_base(c->p, t) + s, m);
    }
    update_gbest(c, t, S);
}

/* The body of gentrack_pso_evaluate (cloned: see GENTRACK_PARTICLE_KERNEL). */
GENTRACK_PARTICLE_KERNEL static void pso_evaluate_k(const gentrack_pso_ctx *c, uint32_t t)
{
    if (GENTRACK_CHUNK_COPY && c->p->per_target == GENTRACK_PARTICLE_CHUNK)
        pso_evaluate_s(c, t, GENTRACK_PARTICLE_CHUNK);
    else
        pso_evaluate_s(c, t, c->p->per_target);
}

void gentrack_pso_evaluate(const gentrack_pso_ctx *c, uint32_t t)
{
    pso_evaluate_k(c, t);
}
