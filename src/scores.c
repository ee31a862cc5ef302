#include "scores.h"

#include <math.h>

#include "detections.h"

static int auto_scale(const gentrack_config *cfg)
{
    return !(cfg->score_scale > 0.0f);
}

gentrack_score_map gentrack_scores_map(const gentrack_config *cfg, const float *state)
{
    gentrack_score_map m;
    m.scale = 1.0f;
    m.floor = 0.0f;
    if (!auto_scale(cfg)) {
        m.scale = cfg->score_scale;
    } else if (state[1] != 0.0f && state[0] > 0.0f) {
        m.scale = state[0];
        m.floor = cfg->score_floor;
    }
    return m;
}

float gentrack_scores_confidence(float score, const gentrack_score_map *m)
{
    /* scale >= GENTRACK_SCORE_REF_MIN; +-inf scores stay +-inf; floor 0 and
     * scale 1 give the score itself, bit for bit */
    const float c = m->floor + (1.0f - m->floor) * (score / m->scale);
    return c < 0.0f ? 0.0f : (c > 1.0f ? 1.0f : c);
}

void gentrack_scores_start(const gentrack_config *cfg, float *state, const gentrack_detection *in, uint32_t n)
{
    float sum = 0.0f, ref;
    uint32_t i, pos = 0;
    int beyond = 0;
    if (!auto_scale(cfg) || state[1] != 0.0f)
        return;
    for (i = 0; i < n; i++) /* probabilities, the usual case, need no box test */
        if (!(in[i].confidence >= 0.0f && in[i].confidence <= 1.0f) && gentrack_det_usable(&in[i]))
            beyond = 1;
    if (!beyond)
        return;
    for (i = 0; i < n; i++) {
        const float s = in[i].confidence;
        if (!gentrack_det_usable(&in[i]))
            continue;
        if (s > 0.0f && s <= GENTRACK_SCORE_REF_MAX) {
            sum += s;
            pos++;
        }
    }
    ref = pos > 0 ? sum / (float)pos : 1.0f;
    state[0] = ref < GENTRACK_SCORE_REF_MIN ? GENTRACK_SCORE_REF_MIN : (ref > GENTRACK_SCORE_REF_MAX ? GENTRACK_SCORE_REF_MAX : ref);
    state[1] = 1.0f;
}

void gentrack_scores_update(const gentrack_config *cfg, float *state, const gentrack_detection *in, uint32_t n)
{
    const float up = 1.0f + GENTRACK_SCORE_RATE * cfg->score_quantile;
    const float down = 1.0f - GENTRACK_SCORE_RATE * (1.0f - cfg->score_quantile);
    float ref = state[0];
    uint32_t i;
    if (!auto_scale(cfg) || state[1] == 0.0f)
        return;
    for (i = 0; i < n; i++) {
        const float s = in[i].confidence;
        if (!gentrack_det_usable(&in[i]) || !isfinite(s))
            continue;
        ref *= s > ref ? up : down;
    }
    state[0] = ref < GENTRACK_SCORE_REF_MIN ? GENTRACK_SCORE_REF_MIN : (ref > GENTRACK_SCORE_REF_MAX ? GENTRACK_SCORE_REF_MAX : ref);
}

int gentrack_scores_state_ok(const float *state)
{
    return (state[1] == 0.0f && state[0] == 0.0f) ||
           (state[1] == 1.0f && state[0] >= GENTRACK_SCORE_REF_MIN && state[0] <= GENTRACK_SCORE_REF_MAX);
}
