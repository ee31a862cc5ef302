#include "gentrack/gentrack.h"

#include "switches.h"

#define GENTRACK_STR2(x) #x
#define GENTRACK_STR(x) GENTRACK_STR2(x)

const char *gentrack_version(void)
{
    return GENTRACK_STR(GENTRACK_VERSION_MAJOR) "." GENTRACK_STR(GENTRACK_VERSION_MINOR) "." GENTRACK_STR(
        GENTRACK_VERSION_PATCH);
}

uint32_t gentrack_version_number(void)
{
    return GENTRACK_VERSION_NUMBER;
}

uint32_t gentrack_features(void)
{
    return (GENTRACK_HAS_APPEARANCE ? GENTRACK_FEATURE_APPEARANCE : 0u) |
           (GENTRACK_HAS_GROUPS ? GENTRACK_FEATURE_GROUPS : 0u) | (GENTRACK_HAS_CAMERA ? GENTRACK_FEATURE_CAMERA : 0u) |
           (GENTRACK_HAS_GLOBAL_ASSOC ? GENTRACK_FEATURE_GLOBAL_ASSOC : 0u) |
           (GENTRACK_HAS_STATUS_STRINGS ? GENTRACK_FEATURE_STATUS_STRINGS : 0u) |
           (GENTRACK_HAS_CAMERA_ESTIMATE ? GENTRACK_FEATURE_CAMERA_ESTIMATE : 0u);
}

#ifdef GENTRACK_NO_STATUS_STRINGS
/* Built without the status sentences (-Dstatus_strings=false): a few KB of
 * flash saved; the codes are the documented numbers in gentrack.h. */
const char *gentrack_strerror(gentrack_status status)
{
    return status == GENTRACK_OK ? "success" : "gentrack error (status strings left out of this build)";
}
#else
const char *gentrack_strerror(gentrack_status status)
{
    switch (status) {
    case GENTRACK_OK: return "success";
    case GENTRACK_ERR_NULL: return "a required pointer argument is NULL";
    case GENTRACK_ERR_MEM_TOO_SMALL: return "arena is smaller than gentrack_mem_size()";
    case GENTRACK_ERR_MEM_MISALIGNED: return "arena is not aligned to GENTRACK_ARENA_ALIGN";
    case GENTRACK_ERR_OVERFLOW: return "arena size for this configuration overflows size_t";
    case GENTRACK_ERR_CORRUPT: return "tracker memory was overwritten (invariant check failed)";
    case GENTRACK_ERR_BAD_ARGUMENT: return "an argument is outside its documented range";
    case GENTRACK_ERR_CFG_MAX_TARGETS: return "config: max_targets must be in [1, GENTRACK_MAX_TARGETS_LIMIT]";
    case GENTRACK_ERR_CFG_MAX_DETECTIONS:
        return "config: max_detections must be in [1, GENTRACK_MAX_DETECTIONS_LIMIT]";
    case GENTRACK_ERR_CFG_PARTICLES: return "config: particles must be in [1, GENTRACK_PARTICLES_LIMIT]";
    case GENTRACK_ERR_CFG_PSO_ITERATIONS:
        return "config: pso_iterations must be at most GENTRACK_PSO_ITERATIONS_LIMIT";
    case GENTRACK_ERR_CFG_HISTORY:
        return "config: history_len must be in [2, GENTRACK_HISTORY_LIMIT] and regression_window in [1, history_len]";
    case GENTRACK_ERR_CFG_DESCRIPTOR: return "config: descriptor_len must be at most GENTRACK_DESCRIPTOR_LIMIT";
    case GENTRACK_ERR_CFG_IMAGE_SIZE:
        return "config: image_width and image_height must be in [1, GENTRACK_IMAGE_LIMIT]";
    case GENTRACK_ERR_CFG_GRID_CELL:
        return "config: grid_cell must be in [1, image size] and the grid within GENTRACK_GRID_LABEL_LIMIT labels";
    case GENTRACK_ERR_CFG_SOLVER_CAPACITY:
        return "config: solver_capacity must be 0 (follow max_targets) or at most GENTRACK_SOLVER_LIMIT";
    case GENTRACK_ERR_CFG_MAX_AGE: return "config: weak_max_age_s must be in (0, GENTRACK_MAX_COAST_S_LIMIT] seconds";
    case GENTRACK_ERR_CFG_CONFIRM_HITS: return "config: confirm_hits must be in [1, GENTRACK_CONFIRM_HITS_LIMIT]";
    case GENTRACK_ERR_CFG_MAX_COAST: return "config: max_coast_s must be in (0, GENTRACK_MAX_COAST_S_LIMIT] seconds";
    case GENTRACK_ERR_CFG_ASSOC_MODE:
        return "config: assoc_mode must be a gentrack_assoc_mode, region_cols/rows in [1, 16], shared_top_n <= gentrack_solver_side()";
    case GENTRACK_ERR_CFG_SAMPLING:
        return "config: eq.1 needs box_noise, velocity_noise, box_noise_bound, velocity_noise_bound in [0, 10], "
               "max_speed and coast_spread in [0, 1000], noise_share + velocity_share = 1";
    case GENTRACK_ERR_CFG_PSO_WEIGHTS: return "config: eq.2 needs fitness_history_weight, fitness_personal_weight, fitness_social_weight >= 0 summing to 1";
    case GENTRACK_ERR_CFG_FITNESS_WEIGHTS:
        return "config: eq.3 needs fitness_appearance_weight, fitness_motion_weight >= 0 summing to 1 and "
               "fitness_motion_range in (0, 100]";
    case GENTRACK_ERR_CFG_SOCIAL: return "config: eq.4 needs social_position_weight, social_velocity_weight >= 0 summing to 1 and "
               "neighbour_radius in (0, 100]";
    case GENTRACK_ERR_CFG_PSO_COEFFS: return "config: PSO needs pso_cognitive, pso_social in [0, 10] summing to more than 4";
    case GENTRACK_ERR_CFG_COST_WEIGHTS:
        return "config: eq.5 needs cost_motion_weight, cost_confidence_weight, cost_penalty_weight >= 0 summing to 1";
    case GENTRACK_ERR_CFG_MOTION_COST:
        return "config: eq.6 needs cost_iou_weight, cost_distance_weight >= 0 summing to 1 and iou_height_weight "
               "in [0, 1]";
    case GENTRACK_ERR_CFG_COST_CEILING: return "config: cost_ceiling must be in (0, 1]";
    case GENTRACK_ERR_CFG_WEAK_UPDATE:
        return "config: eq.7-9 need recovery_threshold, global_best_trust, entrance_penalty in [0, 1], penalty_onset "
               "in (1, 1000], neighbour_follow_cosine in [-1, 1], coast_min_speed in [0, 1e6]";
    case GENTRACK_ERR_CFG_GRID_INFLATE: return "config: eq.11 needs grid_inflate in [0, 4]";
    case GENTRACK_ERR_CFG_MASK_RADIUS: return "config: eq.12 needs pair_radius in (1, 100], size_gate 0 or in [1, 100], min_match_iou in [0, 1]";
    case GENTRACK_ERR_CFG_LIFECYCLE:
        return "config: birth_confidence and report_penalty must be in [0, 1], report_coast_s in [0, max_coast_s]";
    case GENTRACK_ERR_CFG_ENTRANCES:
        return "config: n_entrances must be at most GENTRACK_MAX_ENTRANCES with finite, non-negative areas";
    case GENTRACK_ERR_CFG_FRAME_RATE:
        return "config: frame_rate must be in [GENTRACK_FRAME_RATE_MIN, GENTRACK_FRAME_RATE_MAX] frames per second";
    case GENTRACK_ERR_CFG_MOTION_MODEL:
        return "config: velocity_model and coast_model must be known, filter_gain_x in (0, 1], filter_gain_v in [0, 1]";
    case GENTRACK_ERR_CFG_APPEARANCE:
        return "config: appearance_weight in [0, 1], appearance_distance in (0, 2], appearance_rate in (0, 1], "
               "reid_s in [0, 3600], reid_similarity in [0, 1], reid_radius in (0, 100]";
    case GENTRACK_ERR_CFG_VERSION:
        return "config: struct_size is not sizeof(gentrack_config) (built against another gentrack.h, or not "
               "filled by gentrack_config_default)";
    case GENTRACK_ERR_CFG_IDS: return "config: id_base and id_stride must be at least 1";
    case GENTRACK_ERR_NOT_FOUND: return "no live track has this id";
    case GENTRACK_ERR_FULL: return "max_targets tracks are live, or no track id is left";
    case GENTRACK_ERR_BAD_IMAGE:
        return "saved image is truncated, corrupt, from another platform or build, or breaks the invariants";
    case GENTRACK_ERR_CFG_LAYOUT:
        return "config: changes a capacity, the image or grid size, the solver side, global vs cluster "
               "association or the ids, which a live tracker cannot";
    case GENTRACK_ERR_UNSUPPORTED:
        return "the library was built without the feature this needs (see gentrack_features())";
    case GENTRACK_ERR_CFG_SCORES: return "config: score_scale must be 0 (auto) or in (0, 1e6], score_quantile in (0, 1], score_floor in [0, 1)";
    case GENTRACK_ERR_CFG_CAMERA_ESTIMATE:
        return "config: camera_estimate must be a gentrack_camera_estimate_mode, camera_search in (0, 10], camera_min_shift in [0, 1]";
    case GENTRACK_STATUS_COUNT_: break;
    }
    return "unknown gentrack status code";
}
#endif
