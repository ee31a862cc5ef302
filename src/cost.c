#include "cost.h"

#include <math.h>

#include "geometry.h"
#include "pso.h"
#include "sample.h"

float gentrack_appearance_cost(const gentrack_config *cfg, const float *ref, const float *desc, uint32_t A)
{
    const float d = (1.0f - gentrack_cosine(ref, desc, A)) / cfg->appearance_distance;
    return cfg->appearance_weight * (d < 1.0f ? d : 1.0f);
}

float gentrack_mask_radius(const gentrack_config *cfg, const gentrack_box *det)
{
    return cfg->pair_radius * gentrack_box_diag(det);
}

int gentrack_pair_within(const gentrack_config *cfg, const gentrack_box *track, const gentrack_box *det, float r)
{
    const float g = cfg->size_gate;
    if (!(r > 0.0f))
        return 0; /* also every invalid detection: its diagonal is 0 */
    /* size gate: people do not change height by a large factor between two
     * frames; a box much taller or shorter is someone else (or several) */
    if (g > 0.0f && (det->h > g * track->h || track->h > g * det->h))
        return 0;
    /* the overflow-safe distance: squared distances of absurd (finite) boxes
     * would overflow to inf <= inf or underflow to 0 <= 0 */
    return gentrack_hypotf(det->u - track->u, det->v - track->v) <= r;
}

#if GENTRACK_TESTING
int gentrack_pair_valid(const gentrack_config *cfg, const gentrack_box *track, const gentrack_box *det)
{
    return gentrack_box_valid(track) && gentrack_pair_within(cfg, track, det, gentrack_mask_radius(cfg, det));
}
#endif

float gentrack_motion_cost(const gentrack_config *cfg, const gentrack_box *particle, const gentrack_box *det)
{
    const float iou = gentrack_box_iou_combined(particle, det, cfg->iou_height_weight);
    return cfg->cost_iou_weight * (1.0f - iou) + cfg->cost_distance_weight * gentrack_box_dist_cost(particle, det);
}

/* The eq.6 particle terms of one pair for m particles, into out[]: the
 * loop has no reduction, so it vectorises. Edges are relative to the
 * detection centre, so small boxes far from the image origin keep their
 * overlap exact. */
typedef struct det_consts {
    float u, v, dx1, dy1, area, diag;
} det_consts;

/* What the particle terms need of m particles besides their centres, the
 * same for every detection: half sizes, area, diagonal. Four chunks of the
 * particles' arena scratch (gentrack_particles.chunk), not stack. */
typedef struct chunk_sizes {
    float *restrict hw, *restrict hh, *restrict area, *restrict diag;
} chunk_sizes;

static void sizes_of(const float *restrict pw, const float *restrict ph, uint32_t m, chunk_sizes *restrict z)
{
    uint32_t s;
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++) {
        z->hw[s] = 0.5f * pw[s];
        z->hh[s] = 0.5f * ph[s];
        z->area[s] = pw[s] * ph[s];
        z->diag[s] = sqrtf(pw[s] * pw[s] + ph[s] * ph[s]);
    }
}

static void particle_terms(const float *restrict pu, const float *restrict pv, const chunk_sizes *restrict z,
                           uint32_t m, const det_consts *dc, float wh, float su, float sd, float *restrict out)
{
    const float du0 = dc->u, dv0 = dc->v, dx1 = dc->dx1, dx0 = -dx1, dy1 = dc->dy1, dy0 = -dy1;
    const float darea = dc->area, ddiag = dc->diag;
    uint32_t s;
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++) {
        const float du = pu[s] - du0, dv = pv[s] - dv0;
        const float x0 = du - z->hw[s], x1 = du + z->hw[s];
        const float y0 = dv - z->hh[s], y1 = dv + z->hh[s];
        const float iwr = (x1 < dx1 ? x1 : dx1) - (x0 > dx0 ? x0 : dx0);
        const float ihr = (y1 < dy1 ? y1 : dy1) - (y0 > dy0 ? y0 : dy0);
        const float iw = iwr > 0.0f ? iwr : 0.0f, ih = ihr > 0.0f ? ihr : 0.0f;
        const float inter = iw * ih;
        const float iou2 = inter / (z->area[s] + darea - inter);
        const float hunion = (y1 > dy1 ? y1 : dy1) - (y0 < dy0 ? y0 : dy0);
        const float iou = (1.0f - wh) * iou2 + wh * (ih / hunion);
        const float dm = 0.5f * (z->diag[s] + ddiag);
        const float cd = sqrtf(du * du + dv * dv) / dm;
        const float cdc = cd < 1.0f ? cd : 1.0f;
        out[s] = su * (1.0f - iou) + sd * cdc;
    }
}

/* Sum of n values in a fixed order (four running sums, then their sum), the
 * same on every platform and build. */
static float fixed_order_sum(const float *v, uint32_t n)
{
    float a0 = 0.0f, a1 = 0.0f, a2 = 0.0f, a3 = 0.0f;
    uint32_t s = 0;
    for (; s + 4u <= n; s += 4u) {
        a0 += v[s];
        a1 += v[s + 1u];
        a2 += v[s + 2u];
        a3 += v[s + 3u];
    }
    for (; s < n; s++)
        a0 += v[s];
    return (a0 + a1) + (a2 + a3);
}

/*
 * The hot loop of the tracker: S particle costs per valid pair, for one
 * track against n detections. Particles always have finite centres and sides
 * >= GENTRACK_MIN_SIDE, detections were validated on intake (sides <=
 * GENTRACK_MAX_BOX_SIDE, so areas and squared sides cannot overflow), so this
 * kernel skips the invalid-box handling of geometry.c and works on the
 * particle arrays directly, a chunk at a time: the chunk's sizes once, then
 * every detection. It computes the same eq.6 quantities as
 * gentrack_motion_cost; the tests hold the two to 1e-5 of each other.
 */
/* The body of gentrack_pair_costs for S particles per track. */
static inline void pair_costs_s(const gentrack_config *cfg, const gentrack_particles *p, uint32_t t,
                                const gentrack_box *boxes, const float *conf, const uint32_t *idx, uint32_t n,
                                float penalty, float *out, uint32_t S)
{
    const uint32_t base = t * S;
    float terms[GENTRACK_PARTICLE_CHUNK];
    chunk_sizes z;
    uint32_t s, i;

    z.hw = p->chunk;
    z.hh = p->chunk + GENTRACK_PARTICLE_CHUNK;
    z.area = p->chunk + 2u * GENTRACK_PARTICLE_CHUNK;
    z.diag = p->chunk + 3u * GENTRACK_PARTICLE_CHUNK;
    for (i = 0; i < n; i++)
        out[i] = 0.0f;
    for (s = 0; s < S; s += GENTRACK_PARTICLE_CHUNK) {
        const uint32_t m = S - s < GENTRACK_PARTICLE_CHUNK ? S - s : GENTRACK_PARTICLE_CHUNK, j = base + s;
        sizes_of(p->x[2] + j, p->x[3] + j, m, &z);
        for (i = 0; i < n; i++) {
            const gentrack_box *det = &boxes[idx[i]];
            const det_consts dc = {det->u, det->v, 0.5f * det->w, 0.5f * det->h, det->w * det->h,
                                   sqrtf(det->w * det->w + det->h * det->h)};
            particle_terms(p->x[0] + j, p->x[1] + j, &z, m, &dc, cfg->iou_height_weight, cfg->cost_iou_weight,
                           cfg->cost_distance_weight, terms);
            out[i] += fixed_order_sum(terms, m);
        }
    }
    for (i = 0; i < n; i++)
        out[i] = cfg->cost_motion_weight * (out[i] / (float)S) + cfg->cost_confidence_weight * (1.0f - conf[idx[i]]) + cfg->cost_penalty_weight * penalty;
}

/* The body of gentrack_pair_costs (cloned: see GENTRACK_PARTICLE_KERNEL);
 * one chunk per track (the default) gets its own copy with the loop bounds
 * known to the compiler. */
GENTRACK_PARTICLE_KERNEL static void pair_costs_k(const gentrack_config *cfg, const gentrack_particles *p, uint32_t t,
                                                  const gentrack_box *boxes, const float *conf, const uint32_t *idx,
                                                  uint32_t n, float penalty, float *out)
{
    if (GENTRACK_CHUNK_COPY && p->per_target == GENTRACK_PARTICLE_CHUNK)
        pair_costs_s(cfg, p, t, boxes, conf, idx, n, penalty, out, GENTRACK_PARTICLE_CHUNK);
    else
        pair_costs_s(cfg, p, t, boxes, conf, idx, n, penalty, out, p->per_target);
}

void gentrack_pair_costs(const gentrack_config *cfg, const gentrack_particles *p, uint32_t t,
                         const gentrack_box *boxes, const float *conf, const uint32_t *idx, uint32_t n,
                         float penalty, float *out)
{
    pair_costs_k(cfg, p, t, boxes, conf, idx, n, penalty, out);
}

float gentrack_pair_cost(const gentrack_config *cfg, const gentrack_particles *p, uint32_t t,
                         const gentrack_box *det, float conf, float penalty)
{
    const uint32_t zero = 0;
    float out;
    pair_costs_k(cfg, p, t, det, &conf, &zero, 1, penalty, &out);
    return out;
}
