/* Configuration defaults and validation. Defaults and their paper symbols are
 * listed in docs/parameters.md. */
#include <math.h>
#include <string.h>

#include "gentrack/gentrack.h"
#include "switches.h"
#include "grid.h"

void gentrack_config_default(gentrack_config *cfg)
{
    if (!cfg)
        return;
    memset(cfg, 0, sizeof(*cfg));
    cfg->struct_size = (uint32_t)sizeof(*cfg);
    /* capacities: a host-sized default (MOTChallenge 1080p, crowds of a few
     * hundred); firmware lowers them (docs/memory.md). */
    cfg->max_targets = 256;
    cfg->max_detections = 512;
    cfg->particles = 16;
    cfg->pso_iterations = 1;
    cfg->history_len = 8; /* = regression_window: the regression reads no more */
    cfg->regression_window = 8;
    cfg->descriptor_len = 0;
    cfg->image_width = 1920;
    cfg->image_height = 1080;
    cfg->grid_cell = 8;
    cfg->solver_capacity = 0; /* follows max_targets: gentrack_solver_side() */
    cfg->weak_max_age_s = 1.0f; /* d_max: 30 frames at 30 fps */
    cfg->confirm_hits = 2;
    cfg->assoc_mode = GENTRACK_ASSOC_AUTO;
    cfg->region_cols = 3;
    cfg->region_rows = 2;
    cfg->shared_top_n = 1; /* the paper's mutual-best rule */

    /* time and motion: defaults in seconds, so they hold at any frame rate
     * (docs/parameters.md says which depart from the paper and why) */
    cfg->frame_rate = 30.0f;
    cfg->max_coast_s = 1.0f;
    cfg->report_coast_s = 0.17f;
    cfg->velocity_model = GENTRACK_VELOCITY_FILTER;
    cfg->coast_model = GENTRACK_COAST_VELOCITY;
    cfg->filter_gain_x = 0.5f;
    cfg->filter_gain_v = 0.1f;

    cfg->box_noise = 0.05f;
    cfg->velocity_noise = 0.02f;
    cfg->noise_share = 0.5f;
    cfg->velocity_share = 0.5f;
    cfg->box_noise_bound = 1.0f;
    cfg->velocity_noise_bound = 1.0f;
    cfg->max_speed = 7.5f; /* V^max: 0.25 box per frame at 30 fps */
    cfg->coast_spread = 9.0f;

    cfg->fitness_history_weight = 0.5f;
    cfg->fitness_personal_weight = 0.3f;
    cfg->fitness_social_weight = 0.2f;
    cfg->fitness_appearance_weight = 0.3f;
    cfg->fitness_motion_weight = 0.7f;
    cfg->fitness_motion_range = 1.0f;
    cfg->social_position_weight = 0.7f;
    cfg->social_velocity_weight = 0.3f;
    cfg->neighbour_radius = 1.0f;
    cfg->pso_cognitive = 2.05f;
    cfg->pso_social = 2.05f;

    cfg->cost_motion_weight = 0.5f;
    cfg->cost_confidence_weight = 0.45f;
    cfg->cost_penalty_weight = 0.05f;
    cfg->cost_iou_weight = 0.85f;
    cfg->cost_distance_weight = 0.15f;
    cfg->iou_height_weight = 0.1f;
    cfg->cost_ceiling = 0.45f;

    cfg->recovery_threshold = 0.5f;
    cfg->penalty_onset = 1.5f;
    cfg->entrance_penalty = 0.0f;
    cfg->neighbour_follow_cosine = 0.8f;
    cfg->global_best_trust = 0.3f;
    cfg->coast_min_speed = 15.0f; /* tau_V: 0.5 px per frame at 30 fps */

    cfg->grid_inflate = 0.25f;
    cfg->pair_radius = 1.5f;
    cfg->size_gate = 1.3f;
    cfg->min_match_iou = 0.3f; /* SORT's iou_threshold */

    cfg->birth_confidence = 0.8f;
    cfg->report_penalty = 0.0f;

    cfg->appearance_weight = 0.2f;
    cfg->appearance_distance = 0.3f;
    cfg->appearance_rate = 0.05f;
    cfg->reid_s = 3.0f;
    cfg->reid_similarity = 0.85f;
    cfg->reid_radius = 3.0f;

    cfg->n_entrances = 0;
    cfg->match_across_classes = 0;
    cfg->id_base = 1;
    cfg->id_stride = 1;
    cfg->group_min_tracks = GENTRACK_HAS_GROUPS ? 2u : 0u; /* a build without groups refuses > 0 */
    cfg->seed = 0x9e3779b97f4a7c15ull;
}

/* Weights that must sum to one are compared with this tolerance, so values
 * typed as decimals (0.7 + 0.3) pass in float. */
#define SUM_TOL 1e-4f

static int finite_nonneg(float x)
{
    return isfinite(x) && x >= 0.0f;
}

static int in_unit(float x)
{
    return isfinite(x) && x >= 0.0f && x <= 1.0f;
}

static int sums_to_one(float a, float b, float c)
{
    return finite_nonneg(a) && finite_nonneg(b) && finite_nonneg(c) && fabsf(a + b + c - 1.0f) <= SUM_TOL;
}

static int in_range_u32(uint32_t x, uint32_t lo, uint32_t hi)
{
    return x >= lo && x <= hi;
}

static int in_range_f(float x, float lo, float hi)
{
    return isfinite(x) && x >= lo && x <= hi;
}

/* GENTRACK_ERR_UNSUPPORTED when a valid configuration needs a feature this
 * build left out (src/switches.h). */
static gentrack_status features_present(const gentrack_config *cfg)
{
    if ((!GENTRACK_HAS_APPEARANCE && cfg->descriptor_len > 0) ||
        (!GENTRACK_HAS_GROUPS && cfg->group_min_tracks > 0) ||
        (!GENTRACK_HAS_GLOBAL_ASSOC && cfg->assoc_mode == GENTRACK_ASSOC_GLOBAL))
        return GENTRACK_ERR_UNSUPPORTED;
    return GENTRACK_OK;
}

gentrack_status gentrack_config_validate(const gentrack_config *cfg)
{
    uint32_t i, cols, rows;

    if (!cfg)
        return GENTRACK_ERR_NULL;
    if (cfg->struct_size != sizeof(gentrack_config))
        return GENTRACK_ERR_CFG_VERSION;
    if (!in_range_u32(cfg->max_targets, 1, GENTRACK_MAX_TARGETS_LIMIT))
        return GENTRACK_ERR_CFG_MAX_TARGETS;
    if (!in_range_u32(cfg->max_detections, 1, GENTRACK_MAX_DETECTIONS_LIMIT))
        return GENTRACK_ERR_CFG_MAX_DETECTIONS;
    if (!in_range_u32(cfg->particles, 1, GENTRACK_PARTICLES_LIMIT))
        return GENTRACK_ERR_CFG_PARTICLES;
    if (cfg->pso_iterations > GENTRACK_PSO_ITERATIONS_LIMIT)
        return GENTRACK_ERR_CFG_PSO_ITERATIONS;
    if (!in_range_u32(cfg->history_len, 2, GENTRACK_HISTORY_LIMIT) ||
        !in_range_u32(cfg->regression_window, 1, cfg->history_len))
        return GENTRACK_ERR_CFG_HISTORY;
    if (cfg->descriptor_len > GENTRACK_DESCRIPTOR_LIMIT)
        return GENTRACK_ERR_CFG_DESCRIPTOR;
    if (!in_range_u32(cfg->image_width, 1, GENTRACK_IMAGE_LIMIT) ||
        !in_range_u32(cfg->image_height, 1, GENTRACK_IMAGE_LIMIT))
        return GENTRACK_ERR_CFG_IMAGE_SIZE;
    if (cfg->grid_cell == 0 || cfg->grid_cell > cfg->image_width || cfg->grid_cell > cfg->image_height)
        return GENTRACK_ERR_CFG_GRID_CELL;
    cols = (cfg->image_width + cfg->grid_cell - 1) / cfg->grid_cell;
    rows = (cfg->image_height + cfg->grid_cell - 1) / cfg->grid_cell;
    /* the capacity counts entry 0 too: labels are 1 .. capacity - 1 */
    if (gentrack_grid_label_capacity(cols, rows) - 1u > GENTRACK_GRID_LABEL_LIMIT)
        return GENTRACK_ERR_CFG_GRID_CELL;
    if (cfg->solver_capacity > GENTRACK_SOLVER_LIMIT)
        return GENTRACK_ERR_CFG_SOLVER_CAPACITY;
    if (!in_range_f(cfg->weak_max_age_s, 0.0f, GENTRACK_MAX_COAST_S_LIMIT) || cfg->weak_max_age_s == 0.0f)
        return GENTRACK_ERR_CFG_MAX_AGE;
    if (!in_range_u32(cfg->confirm_hits, 1, GENTRACK_CONFIRM_HITS_LIMIT))
        return GENTRACK_ERR_CFG_CONFIRM_HITS;
    if (cfg->assoc_mode > GENTRACK_ASSOC_AUTO || !in_range_u32(cfg->region_cols, 1, 16) ||
        !in_range_u32(cfg->region_rows, 1, 16) || cfg->shared_top_n > gentrack_solver_side(cfg))
        return GENTRACK_ERR_CFG_ASSOC_MODE;

    if (!in_range_f(cfg->frame_rate, GENTRACK_FRAME_RATE_MIN, GENTRACK_FRAME_RATE_MAX))
        return GENTRACK_ERR_CFG_FRAME_RATE;
    if (!in_range_f(cfg->max_coast_s, 0.0f, GENTRACK_MAX_COAST_S_LIMIT) || cfg->max_coast_s == 0.0f)
        return GENTRACK_ERR_CFG_MAX_COAST;
    if (cfg->velocity_model > GENTRACK_VELOCITY_REGRESSION || cfg->coast_model > GENTRACK_COAST_PAPER ||
        !in_range_f(cfg->filter_gain_x, 0.0f, 1.0f) || cfg->filter_gain_x == 0.0f ||
        !in_range_f(cfg->filter_gain_v, 0.0f, 1.0f))
        return GENTRACK_ERR_CFG_MOTION_MODEL;
    if (!in_range_f(cfg->box_noise, 0.0f, 10.0f) || !in_range_f(cfg->velocity_noise, 0.0f, 10.0f) ||
        !in_range_f(cfg->box_noise_bound, 0.0f, 10.0f) || !in_range_f(cfg->velocity_noise_bound, 0.0f, 10.0f) ||
        !in_range_f(cfg->max_speed, 0.0f, 1000.0f) || !sums_to_one(cfg->noise_share, cfg->velocity_share, 0.0f) ||
        !in_range_f(cfg->coast_spread, 0.0f, 1000.0f))
        return GENTRACK_ERR_CFG_SAMPLING;
    if (!sums_to_one(cfg->fitness_history_weight, cfg->fitness_personal_weight, cfg->fitness_social_weight))
        return GENTRACK_ERR_CFG_PSO_WEIGHTS;
    if (!sums_to_one(cfg->fitness_appearance_weight, cfg->fitness_motion_weight, 0.0f) ||
        !in_range_f(cfg->fitness_motion_range, 0.0f, 100.0f) || cfg->fitness_motion_range == 0.0f)
        return GENTRACK_ERR_CFG_FITNESS_WEIGHTS;
    if (!sums_to_one(cfg->social_position_weight, cfg->social_velocity_weight, 0.0f) ||
        !in_range_f(cfg->neighbour_radius, 0.0f, 100.0f) || cfg->neighbour_radius == 0.0f)
        return GENTRACK_ERR_CFG_SOCIAL;
    if (!in_range_f(cfg->pso_cognitive, 0.0f, 10.0f) || !in_range_f(cfg->pso_social, 0.0f, 10.0f) ||
        !(cfg->pso_cognitive + cfg->pso_social > 4.0f))
        return GENTRACK_ERR_CFG_PSO_COEFFS;
    if (!sums_to_one(cfg->cost_motion_weight, cfg->cost_confidence_weight, cfg->cost_penalty_weight))
        return GENTRACK_ERR_CFG_COST_WEIGHTS;
    if (!sums_to_one(cfg->cost_iou_weight, cfg->cost_distance_weight, 0.0f) || !in_unit(cfg->iou_height_weight))
        return GENTRACK_ERR_CFG_MOTION_COST;
    if (!in_unit(cfg->cost_ceiling) || cfg->cost_ceiling == 0.0f)
        return GENTRACK_ERR_CFG_COST_CEILING;
    if (!in_unit(cfg->recovery_threshold) || !in_unit(cfg->global_best_trust) || !in_unit(cfg->entrance_penalty) ||
        !in_range_f(cfg->penalty_onset, 1.0f, 1000.0f) || cfg->penalty_onset == 1.0f ||
        !in_range_f(cfg->neighbour_follow_cosine, -1.0f, 1.0f) || !in_range_f(cfg->coast_min_speed, 0.0f, 1e6f))
        return GENTRACK_ERR_CFG_WEAK_UPDATE;
    if (!in_range_f(cfg->grid_inflate, 0.0f, 4.0f))
        return GENTRACK_ERR_CFG_GRID_INFLATE;
    if (!in_range_f(cfg->pair_radius, 1.0f, 100.0f) || cfg->pair_radius == 1.0f ||
        !(cfg->size_gate == 0.0f || in_range_f(cfg->size_gate, 1.0f, 100.0f)) || !in_unit(cfg->min_match_iou))
        return GENTRACK_ERR_CFG_MASK_RADIUS;
    if (!in_unit(cfg->birth_confidence) || !in_unit(cfg->report_penalty) ||
        !in_range_f(cfg->report_coast_s, 0.0f, cfg->max_coast_s))
        return GENTRACK_ERR_CFG_LIFECYCLE;
    if (!in_range_f(cfg->appearance_weight, 0.0f, 1.0f) || !in_range_f(cfg->appearance_distance, 0.0f, 2.0f) ||
        cfg->appearance_distance == 0.0f || !in_range_f(cfg->appearance_rate, 0.0f, 1.0f) ||
        cfg->appearance_rate == 0.0f || !in_range_f(cfg->reid_s, 0.0f, GENTRACK_MAX_COAST_S_LIMIT) ||
        !in_unit(cfg->reid_similarity) || !in_range_f(cfg->reid_radius, 0.0f, 100.0f) || cfg->reid_radius == 0.0f)
        return GENTRACK_ERR_CFG_APPEARANCE;
    if (cfg->n_entrances > GENTRACK_MAX_ENTRANCES)
        return GENTRACK_ERR_CFG_ENTRANCES;
    for (i = 0; i < cfg->n_entrances; i++) {
        const gentrack_rect *r = &cfg->entrances[i];
        if (!isfinite(r->x) || !isfinite(r->y) || !finite_nonneg(r->w) || !finite_nonneg(r->h))
            return GENTRACK_ERR_CFG_ENTRANCES;
    }
    if (cfg->id_base == 0 || cfg->id_stride == 0)
        return GENTRACK_ERR_CFG_IDS;
    return features_present(cfg);
}

uint32_t gentrack_solver_side(const gentrack_config *cfg)
{
    if (cfg->solver_capacity != 0)
        return cfg->solver_capacity;
    return cfg->max_targets < GENTRACK_SOLVER_AUTO_MAX ? cfg->max_targets : GENTRACK_SOLVER_AUTO_MAX;
}
