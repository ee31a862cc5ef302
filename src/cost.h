/* Valid-pair mask (eq.12) and the particle matching cost (eq.5-6). */
#ifndef GENTRACK_COST_H
#define GENTRACK_COST_H

#include "gentrack/gentrack.h"
#include "state.h"

#if GENTRACK_TESTING /* only the tests call it */
/* eq.12: 1 when the track's reference centre lies within lambda_D * diagonal
 * of the detection from the detection's centre and (size_gate > 0) neither
 * height exceeds size_gate times the other, else 0 (also for invalid boxes).
 * The reference is the track's prediction for this frame. */
int gentrack_pair_valid(const gentrack_config *cfg, const gentrack_box *track, const gentrack_box *det);
#endif

/* The two halves of gentrack_pair_valid, for a mask over many pairs: the
 * detection's radius lambda_D * diagonal (0 for an invalid detection),
 * computed once per detection, and the test of one pair given that radius
 * and a track box the caller has checked with gentrack_box_valid. Together
 * they give exactly gentrack_pair_valid. */
float gentrack_mask_radius(const gentrack_config *cfg, const gentrack_box *det);
int gentrack_pair_within(const gentrack_config *cfg, const gentrack_box *track, const gentrack_box *det, float r);

/* eq.6: C_m = sigma_u * (1 - IoU_comb) + sigma_d * C_d, in [0, 1]. */
float gentrack_motion_cost(const gentrack_config *cfg, const gentrack_box *particle, const gentrack_box *det);

/*
 * eq.5: C = lambda_p * mean_s C_m(particle_s, det) + lambda_d * (1 - conf)
 *         + lambda_h * penalty, over the S particles of track t.
 */
float gentrack_pair_cost(const gentrack_config *cfg, const gentrack_particles *p, uint32_t t,
                         const gentrack_box *det, float conf, float penalty);

/*
 * eq.5 of track t against n detections at once: out[i] is exactly
 * gentrack_pair_cost(cfg, p, t, &boxes[idx[i]], conf[idx[i]], penalty). The
 * particles' sizes, areas and diagonals are computed once per chunk of
 * particles for all n. Linear in S * n.
 */
void gentrack_pair_costs(const gentrack_config *cfg, const gentrack_particles *p, uint32_t t,
                         const gentrack_box *boxes, const float *conf, const uint32_t *idx, uint32_t n,
                         float penalty, float *out);

/*
 * Appearance term of the matching cost (beyond the paper):
 * appearance_weight * min(1, (1 - cos(ref, desc)) / appearance_distance),
 * cos the clamped cosine similarity of the two A-float descriptors.
 */
float gentrack_appearance_cost(const gentrack_config *cfg, const float *ref, const float *desc, uint32_t A);

#endif
