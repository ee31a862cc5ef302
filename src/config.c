/* Configuration defaults and validation. Defaults and their paper symbols are
 * listed in docs/parameters.md. */
#include <math.h>
#include <stddef.h>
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
    cfg->max_coast_s = 1.5f;
    cfg->report_coast_s = 0.17f;
    cfg->velocity_model = GENTRACK_VELOCITY_FILTER;
    cfg->coast_model = GENTRACK_COAST_VELOCITY;
    cfg->filter_gain_x = 0.6f;
    cfg->filter_gain_v = 0.1f;
    /* a build without the estimate refuses it on */
    cfg->camera_estimate = GENTRACK_HAS_CAMERA_ESTIMATE ? GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE : GENTRACK_CAMERA_ESTIMATE_OFF;
    cfg->camera_search = 1.0f;
    cfg->camera_min_shift = 0.05f;

    cfg->box_noise = 0.05f;
    cfg->velocity_noise = 0.02f;
    cfg->noise_share = 0.5f;
    cfg->velocity_share = 0.5f;
    cfg->box_noise_bound = 1.0f;
    cfg->velocity_noise_bound = 1.0f;
    cfg->max_speed = 7.5f; /* V^max: 0.25 box per frame at 30 fps */
    cfg->coast_spread = 15.0f;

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
    cfg->score_scale = 0.0f; /* auto: probabilities as they are, other scales by their running quantile */
    cfg->score_quantile = 0.75f;
    cfg->score_floor = 0.3f;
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

/*
 * The rules on the float (and enum) fields, in the order
 * gentrack_config_validate checks them: the first one broken gives its code
 * (docs/errors.md). A table of 4-byte rules read by one loop instead of a
 * chain of calls: about 700 bytes less code on a Cortex-M7. Fields are
 * named by their index in 4-byte words from the struct's start.
 */
enum rule_kind {
    RULE_RANGE = 0,     /* a within [bound b, bound c], with the flags of b */
    RULE_SUM_ONE = 1,   /* a, b (and c unless NO_FIELD) non-negative, summing to 1 */
    RULE_ENUM = 2,      /* the uint32_t field a at most b */
    RULE_SUM_ABOVE = 3  /* a + b above bound c */
};
#define RULE_CODE 0x3fu /* the status, below the kind */
#define OPEN_LO 0x80u   /* RANGE: lo itself refused */
#define ZERO_OK 0x40u   /* RANGE: 0 accepted besides [lo, hi] */
#define HI_FIELD 0x20u  /* RANGE: c is the field holding hi, not a bound */
#define BOUND 0x1fu
#define NO_FIELD 0xffu

typedef struct cfg_rule {
    uint8_t kind_code; /* kind << 6 | status */
    uint8_t a, b, c;
} cfg_rule;

enum { B_0, B_1, B_2, B_4, B_10, B_100, B_1000, B_1E6, B_M1, B_COAST, B_FPS_MIN, B_FPS_MAX };
static const float rule_bounds[] = {
    0.0f, 1.0f, 2.0f, 4.0f, 10.0f, 100.0f, 1000.0f, 1e6f, -1.0f,
    GENTRACK_MAX_COAST_S_LIMIT, GENTRACK_FRAME_RATE_MIN, GENTRACK_FRAME_RATE_MAX,
};

/* every field a rule names has an index below NO_FIELD, every code fits RULE_CODE */
typedef char rule_fields_fit[sizeof(gentrack_config) / 4u <= NO_FIELD ? 1 : -1];
typedef char rule_bounds_fit[sizeof rule_bounds / sizeof rule_bounds[0] <= BOUND + 1u ? 1 : -1];
typedef char rule_codes_fit[GENTRACK_STATUS_COUNT_ <= RULE_CODE + 1 ? 1 : -1];

#define F(f) (uint8_t)(offsetof(gentrack_config, f) / 4u)
#define RANGE(code, f, lo, hi) {(uint8_t)GENTRACK_ERR_CFG_##code, F(f), (uint8_t)(lo), (uint8_t)(hi)}
#define SUM3(code, f1, f2, f3) {(uint8_t)(RULE_SUM_ONE << 6 | GENTRACK_ERR_CFG_##code), F(f1), F(f2), F(f3)}
#define SUM2(code, f1, f2) {(uint8_t)(RULE_SUM_ONE << 6 | GENTRACK_ERR_CFG_##code), F(f1), F(f2), NO_FIELD}
#define ENUM(code, f, max) {(uint8_t)(RULE_ENUM << 6 | GENTRACK_ERR_CFG_##code), F(f), (uint8_t)(max), 0}

static const cfg_rule rules[] = {
    RANGE(FRAME_RATE, frame_rate, B_FPS_MIN, B_FPS_MAX),
    RANGE(MAX_COAST, max_coast_s, B_0 | OPEN_LO, B_COAST),
    ENUM(MOTION_MODEL, velocity_model, GENTRACK_VELOCITY_REGRESSION),
    ENUM(MOTION_MODEL, coast_model, GENTRACK_COAST_PAPER),
    RANGE(MOTION_MODEL, filter_gain_x, B_0 | OPEN_LO, B_1),
    RANGE(MOTION_MODEL, filter_gain_v, B_0, B_1),
    ENUM(CAMERA_ESTIMATE, camera_estimate, GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE),
    RANGE(CAMERA_ESTIMATE, camera_search, B_0 | OPEN_LO, B_10),
    RANGE(CAMERA_ESTIMATE, camera_min_shift, B_0, B_1),
    /* eq.1 */
    RANGE(SAMPLING, box_noise, B_0, B_10),
    RANGE(SAMPLING, velocity_noise, B_0, B_10),
    RANGE(SAMPLING, box_noise_bound, B_0, B_10),
    RANGE(SAMPLING, velocity_noise_bound, B_0, B_10),
    RANGE(SAMPLING, max_speed, B_0, B_1000),
    SUM2(SAMPLING, noise_share, velocity_share),
    RANGE(SAMPLING, coast_spread, B_0, B_1000),
    /* eq.2-4 */
    SUM3(PSO_WEIGHTS, fitness_history_weight, fitness_personal_weight, fitness_social_weight),
    SUM2(FITNESS_WEIGHTS, fitness_appearance_weight, fitness_motion_weight),
    RANGE(FITNESS_WEIGHTS, fitness_motion_range, B_0 | OPEN_LO, B_100),
    SUM2(SOCIAL, social_position_weight, social_velocity_weight),
    RANGE(SOCIAL, neighbour_radius, B_0 | OPEN_LO, B_100),
    RANGE(PSO_COEFFS, pso_cognitive, B_0, B_10),
    RANGE(PSO_COEFFS, pso_social, B_0, B_10),
    {(uint8_t)(RULE_SUM_ABOVE << 6 | GENTRACK_ERR_CFG_PSO_COEFFS), F(pso_cognitive), F(pso_social), B_4},
    /* eq.5-6 */
    SUM3(COST_WEIGHTS, cost_motion_weight, cost_confidence_weight, cost_penalty_weight),
    SUM2(MOTION_COST, cost_iou_weight, cost_distance_weight),
    RANGE(MOTION_COST, iou_height_weight, B_0, B_1),
    RANGE(COST_CEILING, cost_ceiling, B_0 | OPEN_LO, B_1),
    /* eq.7-9 */
    RANGE(WEAK_UPDATE, recovery_threshold, B_0, B_1),
    RANGE(WEAK_UPDATE, global_best_trust, B_0, B_1),
    RANGE(WEAK_UPDATE, entrance_penalty, B_0, B_1),
    RANGE(WEAK_UPDATE, penalty_onset, B_1 | OPEN_LO, B_1000),
    RANGE(WEAK_UPDATE, neighbour_follow_cosine, B_M1, B_1),
    RANGE(WEAK_UPDATE, coast_min_speed, B_0, B_1E6),
    /* eq.11-12 */
    RANGE(GRID_INFLATE, grid_inflate, B_0, B_4),
    RANGE(MASK_RADIUS, pair_radius, B_1 | OPEN_LO, B_100),
    RANGE(MASK_RADIUS, size_gate, B_1 | ZERO_OK, B_100),
    RANGE(MASK_RADIUS, min_match_iou, B_0, B_1),
    RANGE(LIFECYCLE, birth_confidence, B_0, B_1),
    RANGE(LIFECYCLE, report_penalty, B_0, B_1),
    RANGE(LIFECYCLE, report_coast_s, B_0 | HI_FIELD, F(max_coast_s)),
    RANGE(SCORES, score_scale, B_0, B_1E6),
    RANGE(SCORES, score_quantile, B_0 | OPEN_LO, B_1),
    RANGE(SCORES, score_floor, B_0, B_1),
    RANGE(APPEARANCE, appearance_weight, B_0, B_1),
    RANGE(APPEARANCE, appearance_distance, B_0 | OPEN_LO, B_2),
    RANGE(APPEARANCE, appearance_rate, B_0 | OPEN_LO, B_1),
    RANGE(APPEARANCE, reid_s, B_0, B_COAST),
    RANGE(APPEARANCE, reid_similarity, B_0, B_1),
    RANGE(APPEARANCE, reid_radius, B_0 | OPEN_LO, B_100),
};

static float field_f(const gentrack_config *cfg, uint32_t i)
{
    float v;
    memcpy(&v, (const char *)cfg + 4u * i, sizeof v);
    return v;
}

static int rule_holds(const gentrack_config *cfg, const cfg_rule *r)
{
    const float a = field_f(cfg, r->a);
    uint32_t u;
    switch (r->kind_code >> 6) {
    case RULE_RANGE: {
        const float lo = rule_bounds[r->b & BOUND];
        const float hi = (r->b & HI_FIELD) ? field_f(cfg, r->c) : rule_bounds[r->c];
        if ((r->b & ZERO_OK) && a == 0.0f)
            return 1;
        return in_range_f(a, lo, hi) && !((r->b & OPEN_LO) && a == lo);
    }
    case RULE_SUM_ONE:
        return sums_to_one(a, field_f(cfg, r->b), r->c == NO_FIELD ? 0.0f : field_f(cfg, r->c));
    case RULE_ENUM:
        memcpy(&u, (const char *)cfg + 4u * r->a, sizeof u);
        return u <= r->b;
    default:
        return a + field_f(cfg, r->b) > rule_bounds[r->c];
    }
}

/* GENTRACK_ERR_UNSUPPORTED when a valid configuration needs a feature this
 * build left out (src/switches.h). */
static gentrack_status features_present(const gentrack_config *cfg)
{
    if ((!GENTRACK_HAS_APPEARANCE && cfg->descriptor_len > 0) ||
        (!GENTRACK_HAS_GROUPS && cfg->group_min_tracks > 0) ||
        (!GENTRACK_HAS_GLOBAL_ASSOC && cfg->assoc_mode == GENTRACK_ASSOC_GLOBAL) ||
        (!GENTRACK_HAS_CAMERA_ESTIMATE && cfg->camera_estimate != GENTRACK_CAMERA_ESTIMATE_OFF))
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

    for (i = 0; i < sizeof rules / sizeof rules[0]; i++)
        if (!rule_holds(cfg, &rules[i]))
            return (gentrack_status)(rules[i].kind_code & RULE_CODE);
    if (cfg->score_floor == 1.0f) /* the rule above admits [0, 1]: 1 would make every score certain */
        return GENTRACK_ERR_CFG_SCORES;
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
