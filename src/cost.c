#include "cost.h"

#include "geometry.h"

int gentrack_pair_valid(const gentrack_config *cfg, const gentrack_box *track, const gentrack_box *det)
{
    const float r = cfg->lambda_D * gentrack_box_diag(det);
    const float du = track->u - det->u, dv = track->v - det->v;
    /* squared distances avoid a sqrt per test; invalid boxes give r = 0 or
     * NaN and fail the comparison */
    return gentrack_box_valid(track) && r > 0.0f && du * du + dv * dv <= r * r;
}

float gentrack_motion_cost(const gentrack_config *cfg, const gentrack_box *particle, const gentrack_box *det)
{
    const float iou = gentrack_box_iou_combined(particle, det, cfg->iou_height_weight);
    return cfg->sigma_u * (1.0f - iou) + cfg->sigma_d * gentrack_box_dist_cost(particle, det);
}

float gentrack_pair_cost(const gentrack_config *cfg, const gentrack_particles *p, uint32_t t,
                         const gentrack_box *det, float conf, float penalty)
{
    const uint32_t S = p->per_target, base = t * S;
    float sum = 0.0f;
    uint32_t s;
    for (s = 0; s < S; s++) {
        gentrack_box b;
        b.u = p->x[0][base + s];
        b.v = p->x[1][base + s];
        b.w = p->x[2][base + s];
        b.h = p->x[3][base + s];
        sum += gentrack_motion_cost(cfg, &b, det);
    }
    return cfg->lambda_p * (sum / (float)S) + cfg->lambda_d * (1.0f - conf) + cfg->lambda_h * penalty;
}
