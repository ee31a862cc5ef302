/* A detector's scores as the confidences the tracker works with (gentrack
 * 0.3): the matching cost (eq.5's 1 - det^conf), births (birth_confidence)
 * and what a track reports all take a confidence in [0, 1]. A detector whose
 * scores are probabilities gives them as they are; one with scores on its
 * own scale (ACF's, about -1 to 100, a network's logits) is divided by a
 * scale first:
 *
 *   confidence = clamp(floor + (1 - floor) score / scale, 0, 1)
 *
 * scale is cfg->score_scale when it is positive (the score that counts as
 * certain), floor 0; with score_scale 0 (auto, the default) scale is 1 and
 * floor 0 while every score the tracker has seen lies in [0, 1], and from
 * the first one outside, scale is a running cfg->score_quantile q of the
 * scores and floor cfg->score_floor: a detector's score relative to its own
 * usual ones, so that multiplying every score by a constant changes nothing,
 * a score of 0 (such a detector's usual threshold) reading as score_floor. The running quantile starts from the mean of the positive
 * scores of that first frame and moves by a factor 1 + GENTRACK_SCORE_RATE q
 * for each score above it, 1 - GENTRACK_SCORE_RATE (1 - q) for each at most
 * it (a stochastic approximation: it settles where a fraction q lies below),
 * within [GENTRACK_SCORE_REF_MIN, GENTRACK_SCORE_REF_MAX]. Non-finite scores
 * count as certain (+inf) or as nothing (-inf) and leave the running
 * quantile alone. The state, two floats, lives in the arena. */
#ifndef GENTRACK_SCORES_H
#define GENTRACK_SCORES_H

#include "gentrack/gentrack.h"

#define GENTRACK_SCORE_RATE 0.01f
#define GENTRACK_SCORE_REF_MIN 1e-20f
#define GENTRACK_SCORE_REF_MAX 1e20f

/* The state of the auto scale: [0] the running quantile (0: none yet),
 * [1] 1 once a score outside [0, 1] was seen, else 0. */
#define GENTRACK_SCORE_STATE 2u

/* How this step reads scores, before its scores update the state: scale (at
 * least GENTRACK_SCORE_REF_MIN) and floor. Constant time. */
typedef struct gentrack_score_map {
    float scale, floor;
} gentrack_score_map;

gentrack_score_map gentrack_scores_map(const gentrack_config *cfg, const float *state);

/* A score as a confidence under map m. */
float gentrack_scores_confidence(float score, const gentrack_score_map *m);

/* Starts the auto scale at the first frame with a score outside [0, 1] (so
 * that frame is scaled too). Linear in n. */
void gentrack_scores_start(const gentrack_config *cfg, float *state, const gentrack_detection *in, uint32_t n);

/* Moves the running quantile by this frame's scores, in input order (the
 * usable detections only). Linear in n. */
void gentrack_scores_update(const gentrack_config *cfg, float *state, const gentrack_detection *in, uint32_t n);

/* 1 when the state is one the functions above can have written. */
int gentrack_scores_state_ok(const float *state);

#endif
