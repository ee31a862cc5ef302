#include "cost.h"

#include <math.h>

#include "geometry.h"
#include "pso.h"

float gentrack_appearance_cost(const gentrack_config *cfg, const float *ref, const float *desc, uint32_t A)
{
    const float d = (1.0f - gentrack_cosine(ref, desc, A)) / cfg->appearance_distance;
    return cfg->appearance_weight * (d < 1.0f ? d : 1.0f);
}

int gentrack_pair_valid(const gentrack_config *cfg, const gentrack_box *track, const gentrack_box *det)
{
    const float r = cfg->lambda_D * gentrack_box_diag(det);
    const float g = cfg->size_gate;
    if (!gentrack_box_valid(track) || !(r > 0.0f))
        return 0;
    /* size gate: people do not change height by a large factor between two
     * frames; a box much taller or shorter is someone else (or several) */
    if (g > 0.0f && (det->h > g * track->h || track->h > g * det->h))
        return 0;
    /* the overflow-safe distance: squared distances of absurd (finite) boxes
     * would overflow to inf <= inf or underflow to 0 <= 0; invalid boxes
     * give r = 0 or an infinite distance and fail */
    return gentrack_box_center_dist(track, det) <= r;
}

float gentrack_motion_cost(const gentrack_config *cfg, const gentrack_box *particle, const gentrack_box *det)
{
    const float iou = gentrack_box_iou_combined(particle, det, cfg->iou_height_weight);
    return cfg->sigma_u * (1.0f - iou) + cfg->sigma_d * gentrack_box_dist_cost(particle, det);
}

/*
 * The hot loop of the tracker: S particle costs per valid pair. Particles
 * always have finite centres and sides >= GENTRACK_MIN_SIDE, detections were
 * validated on intake (sides <= GENTRACK_MAX_BOX_SIDE, so areas and squared
 * sides cannot overflow), so this kernel skips the invalid-box handling of
 * geometry.c and works on the particle arrays directly (it vectorises). It
 * computes the same eq.6 quantities as gentrack_motion_cost; the tests hold
 * the two to 1e-5 of each other.
 */
float gentrack_pair_cost(const gentrack_config *cfg, const gentrack_particles *p, uint32_t t,
                         const gentrack_box *det, float conf, float penalty)
{
    const uint32_t S = p->per_target, base = t * S;
    const float *pu = p->x[0] + base, *pv = p->x[1] + base, *pw = p->x[2] + base, *ph = p->x[3] + base;
    /* edges relative to the detection centre, so small boxes far from the
     * image origin keep their overlap exact */
    const float dx1 = 0.5f * det->w, dx0 = -dx1;
    const float dy1 = 0.5f * det->h, dy0 = -dy1;
    const float darea = det->w * det->h, ddiag = sqrtf(det->w * det->w + det->h * det->h);
    const float wh = cfg->iou_height_weight, su = cfg->sigma_u, sd = cfg->sigma_d;
    float sum = 0.0f;
    uint32_t s;

    for (s = 0; s < S; s++) {
        const float du = pu[s] - det->u, dv = pv[s] - det->v;
        const float x0 = du - 0.5f * pw[s], x1 = du + 0.5f * pw[s];
        const float y0 = dv - 0.5f * ph[s], y1 = dv + 0.5f * ph[s];
        const float iw = (x1 < dx1 ? x1 : dx1) - (x0 > dx0 ? x0 : dx0);
        const float ihr = (y1 < dy1 ? y1 : dy1) - (y0 > dy0 ? y0 : dy0);
        const float ih = ihr > 0.0f ? ihr : 0.0f;
        const float inter = iw > 0.0f ? iw * ih : 0.0f;
        const float iou2 = inter / (pw[s] * ph[s] + darea - inter);
        const float hunion = (y1 > dy1 ? y1 : dy1) - (y0 < dy0 ? y0 : dy0);
        const float iou = (1.0f - wh) * iou2 + wh * (ih / hunion);
        const float dm = 0.5f * (sqrtf(pw[s] * pw[s] + ph[s] * ph[s]) + ddiag);
        const float cd = sqrtf(du * du + dv * dv) / dm;
        sum += su * (1.0f - iou) + sd * (cd < 1.0f ? cd : 1.0f);
    }
    return cfg->lambda_p * (sum / (float)S) + cfg->lambda_d * (1.0f - conf) + cfg->lambda_h * penalty;
}
