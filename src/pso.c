#include "pso.h"

#include <math.h>

#include "sample.h"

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

void gentrack_find_neighbours(const gentrack_config *cfg, gentrack_tracks *tr)
{
    uint32_t i, j;
    for (i = 0; i < tr->n; i++) {
        const gentrack_box *a = &tr->box[i];
        const float eps = cfg->nei_radius * gentrack_box_diag(a);
        float best[GENTRACK_MAX_NEIGHBOURS];
        uint32_t *nei = &tr->nei[i * GENTRACK_MAX_NEIGHBOURS];
        uint32_t n = 0;
        for (j = 0; j < tr->n; j++) {
            float d;
            uint32_t k;
            if (j == i)
                continue;
            d = centre_dist(tr->box[j].u - a->u, tr->box[j].v - a->v);
            if (!(d < eps))
                continue;
            /* insertion into a short sorted list keeps the nearest ones */
            if (n == GENTRACK_MAX_NEIGHBOURS && d >= best[n - 1])
                continue;
            k = n < GENTRACK_MAX_NEIGHBOURS ? n++ : n - 1;
            while (k > 0 && best[k - 1] > d) {
                best[k] = best[k - 1];
                nei[k] = nei[k - 1];
                k--;
            }
            best[k] = d;
            nei[k] = j;
        }
        tr->n_nei[i] = (uint8_t)n;
    }
}

float gentrack_fitness_motion(const float a[4], const float b[4], float d_om)
{
    float s = 0.0f, d;
    int k;
    if (!(d_om > 0.0f) || !isfinite(d_om))
        return 0.0f;
    for (k = 0; k < 4; k++) {
        const float e = a[k] - b[k];
        s += e * e;
    }
    d = sqrtf(s) / d_om;
    return d >= 1.0f || d != d ? 0.0f : 1.0f - d;
}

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
    k->d_om = cfg->motion_norm * diag;
    k->eps2 = 2.0f * cfg->nei_radius * diag;
    /* V_s^max = V^max + U_V^max, as a magnitude of the centre velocity */
    k->vs_max = centre_dist(mb.vmax[0] + mb.uv[0], mb.vmax[1] + mb.uv[1]);
}

static float social_k(const gentrack_pso_ctx *c, uint32_t t, const float x[4], const track_consts *kc)
{
    const gentrack_tracks *tr = c->tr;
    const gentrack_config *cfg = c->cfg;
    const uint32_t n = tr->n_nei[t];
    const gentrack_box *me = &tr->box[t];
    const uint32_t *nei = &tr->nei[t * GENTRACK_MAX_NEIGHBOURS];
    const float eps2 = kc->eps2, vs_max = kc->vs_max;
    const float pvu = x[0] - me->u, pvv = x[1] - me->v;
    float sp = 0.0f, sv = 0.0f;
    uint32_t k;

    if (n == 0)
        return 1.0f;
    for (k = 0; k < n; k++) {
        const uint32_t j = nei[k];
        const float dp = centre_dist(x[0] - tr->box[j].u, x[1] - tr->box[j].v);
        const float dv = centre_dist(pvu - tr->vel[4 * j], pvv - tr->vel[4 * j + 1]);
        sp += (dp < eps2 ? dp : eps2) / eps2;
        sv += vs_max > 0.0f ? (dv < vs_max ? dv : vs_max) / vs_max : 1.0f;
    }
    return (cfg->xi_p * sp + cfg->xi_v * sv) / (float)n;
}

float gentrack_fitness_social(const gentrack_pso_ctx *c, uint32_t t, const float x[4])
{
    track_consts k;
    consts_of(c, t, &k);
    return social_k(c, t, x, &k);
}

static void particle_pos(const gentrack_particles *p, uint32_t i, float out[4])
{
    int k;
    for (k = 0; k < 4; k++)
        out[k] = p->x[k][i];
}

static float fitness_k(const gentrack_pso_ctx *c, uint32_t t, uint32_t s, const track_consts *kc)
{
    const gentrack_config *cfg = c->cfg;
    const gentrack_particles *p = c->p;
    const gentrack_tracks *tr = c->tr;
    const uint32_t i = t * p->per_target + s;
    const gentrack_box *pred = &tr->pred[t];
    const float ref[4] = {pred->u, pred->v, pred->w, pred->h};
    float x[4], px[4], fh, fp;
    int k;

    particle_pos(p, i, x);
    for (k = 0; k < 4; k++)
        px[k] = p->prev_x[k][i];
    /* eq.3 for the history term (against the track's prediction) and the
     * exploration term (against the particle's prior position) */
    fh = c->lambda_m * gentrack_fitness_motion(x, ref, kc->d_om);
    fp = c->lambda_m * gentrack_fitness_motion(x, px, kc->d_om);
    if (c->lambda_s > 0.0f) {
        const uint32_t A = c->desc_len;
        const float *dx = &p->desc[(size_t)i * A];
        if (tr->has_ref[t])
            fh += c->lambda_s * gentrack_cosine(dx, &tr->ref_desc[(size_t)t * A], A);
        fp += c->lambda_s * gentrack_cosine(dx, &p->prev_desc[(size_t)i * A], A);
    }
    /* eq.2 */
    return cfg->sigma_h * fh + cfg->sigma_p * fp + cfg->sigma_i * social_k(c, t, x, kc);
}

float gentrack_fitness(const gentrack_pso_ctx *c, uint32_t t, uint32_t s)
{
    track_consts k;
    consts_of(c, t, &k);
    return fitness_k(c, t, s, &k);
}

static void update_gbest(const gentrack_pso_ctx *c, uint32_t t)
{
    const gentrack_particles *p = c->p;
    const uint32_t S = p->per_target, base = t * S;
    uint32_t s, b = base;
    for (s = 1; s < S; s++)
        if (p->bfit[base + s] > p->bfit[b])
            b = base + s;
    c->tr->gbest[t].u = p->bx[0][b];
    c->tr->gbest[t].v = p->bx[1][b];
    c->tr->gbest[t].w = p->bx[2][b];
    c->tr->gbest[t].h = p->bx[3][b];
    c->tr->gbest_fit[t] = p->bfit[b];
}

void gentrack_pso_init(const gentrack_pso_ctx *c, uint32_t t)
{
    const uint32_t S = c->p->per_target;
    track_consts k;
    uint32_t s;
    consts_of(c, t, &k);
    for (s = 0; s < S; s++)
        c->p->bfit[t * S + s] = fitness_k(c, t, s, &k);
    update_gbest(c, t);
}

void gentrack_pso_move(const gentrack_pso_ctx *c, gentrack_rng *rng, uint32_t t)
{
    const gentrack_config *cfg = c->cfg;
    gentrack_particles *p = c->p;
    const uint32_t S = p->per_target;
    const gentrack_box *g = &c->tr->gbest[t];
    const float gb[4] = {g->u, g->v, g->w, g->h};
    gentrack_motion_bounds mb;
    float lim[4];
    uint32_t s;
    int k;

    gentrack_motion_bounds_of(cfg, &c->tr->box[t], &mb);
    for (k = 0; k < 4; k++)
        lim[k] = mb.vmax[k] + mb.uv[k]; /* V_s^max per component */
    for (s = 0; s < S; s++) {
        const uint32_t i = t * S + s;
        for (k = 0; k < 4; k++) {
            const float x = p->x[k][i];
            const float r1 = gentrack_rng_unit(rng), r2 = gentrack_rng_unit(rng);
            float v = c->chi * (p->vx[k][i] + cfg->pso_c1 * r1 * (p->bx[k][i] - x) +
                                cfg->pso_c2 * r2 * (gb[k] - x));
            v = v > lim[k] ? lim[k] : (v < -lim[k] ? -lim[k] : v);
            p->vx[k][i] = v;
            p->prev_x[k][i] = x;
            p->x[k][i] = x + v;
        }
        if (p->x[2][i] < GENTRACK_MIN_SIDE)
            p->x[2][i] = GENTRACK_MIN_SIDE;
        if (p->x[3][i] < GENTRACK_MIN_SIDE)
            p->x[3][i] = GENTRACK_MIN_SIDE;
    }
}

void gentrack_pso_evaluate(const gentrack_pso_ctx *c, uint32_t t)
{
    gentrack_particles *p = c->p;
    const uint32_t S = p->per_target;
    track_consts kc;
    uint32_t s;
    int k;
    consts_of(c, t, &kc);
    for (s = 0; s < S; s++) {
        const uint32_t i = t * S + s;
        const float f = fitness_k(c, t, s, &kc);
        if (f > p->bfit[i]) {
            p->bfit[i] = f;
            for (k = 0; k < 4; k++)
                p->bx[k][i] = p->x[k][i];
        }
    }
    update_gbest(c, t);
}
