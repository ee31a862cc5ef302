/*
 * gentrack: online multi-object tracking (GenTrack3) in C99, no heap.
 *
 * The caller owns all memory. The usual sequence is
 *
 *     gentrack_config cfg;
 *     gentrack_config_default(&cfg);
 *     cfg.max_targets = 32;                  (change capacities as needed)
 *     size_t need = gentrack_mem_size(&cfg); (0 means: invalid config)
 *     gentrack_tracker *trk;
 *     gentrack_init(&trk, &cfg, buffer, need);
 *
 * `buffer` must be aligned to GENTRACK_ARENA_ALIGN bytes. The library never
 * reads or writes outside it, keeps no global state and calls no allocator or
 * stdio function. Equation numbers refer to the GenTrack3 paper.
 */
#ifndef GENTRACK_GENTRACK_H
#define GENTRACK_GENTRACK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Building the Windows DLL exports (GENTRACK_SHARED_BUILD, set by the
 * build); using it imports (GENTRACK_DLL, set by the Meson dependency and
 * pkg-config); a static library needs neither. */
#if defined(_WIN32) && defined(GENTRACK_SHARED_BUILD)
#define GENTRACK_API __declspec(dllexport)
#elif defined(_WIN32) && defined(GENTRACK_DLL)
#define GENTRACK_API __declspec(dllimport)
#elif defined(__GNUC__) && (__GNUC__ >= 4)
#define GENTRACK_API __attribute__((visibility("default")))
#else
#define GENTRACK_API
#endif

/* Calls whose status must be looked at (nanopb's checkreturn): the compiler
 * warns when the result is dropped. Define GENTRACK_NODISCARD empty before
 * including this header to turn it off. */
#ifndef GENTRACK_NODISCARD
#if defined(__GNUC__) && (__GNUC__ >= 4)
#define GENTRACK_NODISCARD __attribute__((warn_unused_result))
#else
#define GENTRACK_NODISCARD
#endif
#endif

/* ---- version ----------------------------------------------------------- */

#define GENTRACK_VERSION_MAJOR 0
#define GENTRACK_VERSION_MINOR 2
#define GENTRACK_VERSION_PATCH 0
/* One integer for comparisons: 0xMMmmpp. */
#define GENTRACK_VERSION_NUMBER \
    ((GENTRACK_VERSION_MAJOR << 16) | (GENTRACK_VERSION_MINOR << 8) | GENTRACK_VERSION_PATCH)

/* "MAJOR.MINOR.PATCH" of the library that is linked (may differ from the header). */
GENTRACK_API const char *gentrack_version(void);
/* GENTRACK_VERSION_NUMBER of the library that is linked. */
GENTRACK_API uint32_t gentrack_version_number(void);

/* Features a build of the library may leave out (compile-time switches for
 * firmware, docs/porting.md): gentrack_features() has the bit of each one the
 * linked library has. A call or configuration that needs a missing one gets
 * GENTRACK_ERR_UNSUPPORTED. */
#define GENTRACK_FEATURE_APPEARANCE     0x01u /* descriptors, describe callback, appearance cost, re-identification */
#define GENTRACK_FEATURE_GROUPS         0x02u /* groups of tracks (group_min_tracks > 0) */
#define GENTRACK_FEATURE_CAMERA         0x04u /* camera motion in gentrack_frame */
#define GENTRACK_FEATURE_GLOBAL_ASSOC   0x08u /* GENTRACK_ASSOC_GLOBAL */
#define GENTRACK_FEATURE_STATUS_STRINGS 0x10u /* gentrack_strerror's sentences (else one generic string) */
#define GENTRACK_FEATURE_CAMERA_ESTIMATE 0x20u /* camera motion estimated from the boxes (camera_estimate) */
/* The GENTRACK_FEATURE_* bits of the linked library. Constant time, never fails. */
GENTRACK_API uint32_t gentrack_features(void);

/* ---- status codes -------------------------------------------------------- */

/* Every fallible call returns one of these. Configuration errors name the
 * field that is wrong, so a caller can report it without guessing. */
typedef enum gentrack_status {
    GENTRACK_OK = 0,
    GENTRACK_ERR_NULL = 1,              /* a required pointer argument is NULL */
    GENTRACK_ERR_MEM_TOO_SMALL = 2,     /* arena smaller than gentrack_mem_size() */
    GENTRACK_ERR_MEM_MISALIGNED = 3,    /* arena not aligned to GENTRACK_ARENA_ALIGN */
    GENTRACK_ERR_OVERFLOW = 4,          /* the configuration's arena size overflows size_t */
    GENTRACK_ERR_CORRUPT = 5,           /* invariant check failed: memory was overwritten */
    GENTRACK_ERR_BAD_ARGUMENT = 6,      /* a non-config argument is out of its documented range */
    /* configuration: capacities */
    GENTRACK_ERR_CFG_MAX_TARGETS = 7,   /* max_targets not in [1, GENTRACK_MAX_TARGETS_LIMIT] */
    GENTRACK_ERR_CFG_MAX_DETECTIONS = 8,/* max_detections not in [1, GENTRACK_MAX_DETECTIONS_LIMIT] */
    GENTRACK_ERR_CFG_PARTICLES = 9,     /* particles not in [1, GENTRACK_PARTICLES_LIMIT] */
    GENTRACK_ERR_CFG_PSO_ITERATIONS = 10,/* pso_iterations > GENTRACK_PSO_ITERATIONS_LIMIT */
    GENTRACK_ERR_CFG_HISTORY = 11,       /* history_len not in [2, LIMIT] or regression_window not in [1, history_len] */
    GENTRACK_ERR_CFG_DESCRIPTOR = 12,    /* descriptor_len > GENTRACK_DESCRIPTOR_LIMIT */
    GENTRACK_ERR_CFG_IMAGE_SIZE = 13,    /* image_width/height not in [1, GENTRACK_IMAGE_LIMIT] */
    GENTRACK_ERR_CFG_GRID_CELL = 14,     /* grid_cell is 0, larger than the image, or makes the grid too large */
    GENTRACK_ERR_CFG_SOLVER_CAPACITY = 15,/* solver_capacity > GENTRACK_SOLVER_LIMIT */
    GENTRACK_ERR_CFG_MAX_AGE = 16,       /* weak_max_age_s not in (0, GENTRACK_MAX_COAST_S_LIMIT] */
    GENTRACK_ERR_CFG_CONFIRM_HITS = 17,  /* confirm_hits not in [1, GENTRACK_CONFIRM_HITS_LIMIT] */
    GENTRACK_ERR_CFG_MAX_COAST = 18,     /* max_coast_s not in (0, GENTRACK_MAX_COAST_S_LIMIT] */
    GENTRACK_ERR_CFG_ASSOC_MODE = 19,    /* assoc_mode unknown, region grid not in [1, 16] x [1, 16], or
                                       shared_top_n > gentrack_solver_side() */
    /* configuration: weights and thresholds (each finite and within the range its field comment gives,
     * so that the arithmetic stays finite) */
    GENTRACK_ERR_CFG_SAMPLING = 20,      /* eq.1: box_noise, velocity_noise, *_noise_bound not in [0, 10], max_speed
                                       not in [0, 1000], coast_spread not in [0, 1000], or noise_share +
                                       velocity_share != 1 */
    GENTRACK_ERR_CFG_PSO_WEIGHTS = 21,   /* eq.2: the fitness_*_weight (history, personal, social) do not sum to 1
                                       or one is negative */
    GENTRACK_ERR_CFG_FITNESS_WEIGHTS = 22,/* eq.3: fitness_appearance_weight + fitness_motion_weight != 1 or one is
                                       negative, or fitness_motion_range not in (0, 100] */
    GENTRACK_ERR_CFG_SOCIAL = 23,        /* eq.4: social_position_weight + social_velocity_weight != 1, or
                                       neighbour_radius not in (0, 100] */
    GENTRACK_ERR_CFG_PSO_COEFFS = 24,    /* PSO: pso_cognitive, pso_social not in [0, 10] or their sum not above 4
                                       (Clerc-Kennedy constriction) */
    GENTRACK_ERR_CFG_COST_WEIGHTS = 25,  /* eq.5: the cost_*_weight (motion, confidence, penalty) do not sum to 1
                                       or one is negative */
    GENTRACK_ERR_CFG_MOTION_COST = 26,   /* eq.6: cost_iou_weight + cost_distance_weight != 1, or
                                       iou_height_weight not in [0,1] */
    GENTRACK_ERR_CFG_COST_CEILING = 27,  /* cost_ceiling not in (0, 1] */
    GENTRACK_ERR_CFG_WEAK_UPDATE = 28,   /* eq.7-9: recovery_threshold, global_best_trust, entrance_penalty not in
                                       [0,1], penalty_onset not in (1, 1000], neighbour_follow_cosine not in
                                       [-1,1], coast_min_speed not in [0, 1e6] */
    GENTRACK_ERR_CFG_GRID_INFLATE = 29,  /* eq.11: grid_inflate not in [0, 4] */
    GENTRACK_ERR_CFG_MASK_RADIUS = 30,   /* eq.12: pair_radius not in (1, 100], size_gate neither 0 nor in
                                       [1, 100], or min_match_iou not in [0, 1] */
    GENTRACK_ERR_CFG_LIFECYCLE = 31,     /* birth_confidence / report_penalty not in [0,1], or report_coast_s
                                       not in [0, max_coast_s] */
    GENTRACK_ERR_CFG_ENTRANCES = 32,     /* n_entrances > GENTRACK_MAX_ENTRANCES, or an area is not finite
                                       or has a negative side */
    GENTRACK_ERR_CFG_FRAME_RATE = 33,    /* frame_rate not in [GENTRACK_FRAME_RATE_MIN, GENTRACK_FRAME_RATE_MAX] */
    GENTRACK_ERR_CFG_MOTION_MODEL = 34,  /* velocity_model / coast_model unknown, or filter_gain_x not in (0, 1]
                                       or filter_gain_v not in [0, 1] */
    GENTRACK_ERR_CFG_APPEARANCE = 35,    /* appearance_weight not in [0, 1], appearance_distance not in (0, 2],
                                       appearance_rate not in (0, 1], reid_s not in [0, GENTRACK_MAX_COAST_S_LIMIT],
                                       reid_similarity not in [0, 1] or reid_radius not in (0, 100] */
    GENTRACK_ERR_CFG_VERSION = 36,     /* cfg->struct_size is not sizeof(gentrack_config): the caller was built
                                       against another gentrack.h (or did not call gentrack_config_default) */
    GENTRACK_ERR_CFG_IDS = 37,         /* id_base or id_stride is 0 */
    GENTRACK_ERR_NOT_FOUND = 38,       /* no live track has this id */
    GENTRACK_ERR_FULL = 39,            /* max_targets tracks live, or no track id is left */
    GENTRACK_ERR_BAD_IMAGE = 40,       /* a saved image that is truncated, corrupt (checksum), from another
                                          platform or build, or describes an impossible tracker */
    GENTRACK_ERR_CFG_LAYOUT = 41,      /* gentrack_set_config: the new config changes a capacity, the image
                                          or grid size, the solver side, global vs cluster association,
                                          or the id lattice */
    GENTRACK_ERR_UNSUPPORTED = 42,     /* the library was built without the feature this call or
                                          configuration needs (see gentrack_features()) */
    GENTRACK_ERR_CFG_CAMERA_ESTIMATE = 43, /* camera_estimate unknown, camera_search not in (0, 10] or
                                          camera_min_shift not in [0, 1] */
    GENTRACK_ERR_CFG_SCORES = 44,       /* score_scale not in [0, 1e6], score_quantile not in (0, 1] or
                                          score_floor not in [0, 1) */
    GENTRACK_STATUS_COUNT_ = 45         /* not a status: number of codes */
} gentrack_status;

/* A short English sentence for a status; never NULL (unknown codes get a
 * generic text). The strings are static and constant. */
GENTRACK_API const char *gentrack_strerror(gentrack_status status);

/* ---- limits ------------------------------------------------------------------ */

/* Hard ceilings on the capacities. They keep every index inside the integer
 * types the library uses and keep the size arithmetic far from overflow on
 * 32-bit targets; gentrack_config_validate() enforces them. */
#define GENTRACK_MAX_TARGETS_LIMIT      4096u
#define GENTRACK_MAX_DETECTIONS_LIMIT   8192u
#define GENTRACK_PARTICLES_LIMIT        1024u
#define GENTRACK_PSO_ITERATIONS_LIMIT   64u
#define GENTRACK_HISTORY_LIMIT          256u
#define GENTRACK_DESCRIPTOR_LIMIT       4096u
#define GENTRACK_IMAGE_LIMIT            16384u
#define GENTRACK_SOLVER_LIMIT           1024u
#define GENTRACK_CONFIRM_HITS_LIMIT     1000u
/* Durations are seconds at the nominal frame_rate; these bound them so that
 * every frame count derived from them fits 32 bits. */
#define GENTRACK_MAX_COAST_S_LIMIT      3600.0f
#define GENTRACK_FRAME_RATE_MIN         0.1f
#define GENTRACK_FRAME_RATE_MAX         1000.0f
/* Grid labels are 16-bit: a grid may have at most this many provisional
 * labels, ceil(cols/2) * ceil(rows/2) for 8-connectivity. */
#define GENTRACK_GRID_LABEL_LIMIT       65535u
#define GENTRACK_MAX_ENTRANCES          4u

/* ---- configuration ---------------------------------------------------------- */

/* Association modes (the paper's section 2.2). */
typedef enum gentrack_assoc_mode {
    GENTRACK_ASSOC_GLOBAL = 0,    /* one masked problem over all tracks and detections (solved
                                     exactly per connected component of the valid-pair graph) */
    GENTRACK_ASSOC_CLUSTERED = 1, /* occupancy grid clusters, sparse costs, shared detections,
                                     one problem per cluster; an oversized cluster is bisected */
    GENTRACK_ASSOC_REGION = 2,    /* clusters are the region_cols x region_rows image regions */
    GENTRACK_ASSOC_AUTO = 3       /* clustered; an oversized cluster is split by the region grid */
} gentrack_assoc_mode;

/* How a track's velocity is estimated (the end of the paper's section 2.1). */
typedef enum gentrack_velocity_model {
    GENTRACK_VELOCITY_FILTER = 0,     /* a constant-velocity alpha-beta filter on the matched detections:
                                         the box takes filter_gain_x of the innovation, the centre
                                         velocity filter_gain_v (a steady-state Kalman filter) */
    GENTRACK_VELOCITY_REGRESSION = 1  /* the paper: least-squares slope over the newest
                                         regression_window states; a strong track adopts its detection */
} gentrack_velocity_model;

/* How a weak (unmatched) track moves. */
typedef enum gentrack_coast_model {
    GENTRACK_COAST_VELOCITY = 0,      /* its own velocity, size kept (constant-velocity coasting) */
    GENTRACK_COAST_PAPER = 1          /* eq.8-9: the median displacement of its strong neighbours, or a
                                         blend of the velocity prediction and the PSO global best,
                                         gated by tau_v */
} gentrack_coast_model;

/* Camera motion estimated from the boxes when a step is given none
 * (gentrack_result.camera says what was applied). */
typedef enum gentrack_camera_estimate_mode {
    GENTRACK_CAMERA_ESTIMATE_OFF = 0,        /* no camera motion unless the caller gives one */
    GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE = 1 /* a shift and a scale, x' = s x + tx, y' = s y + ty */
} gentrack_camera_estimate_mode;

/* An axis-aligned image rectangle in pixels (top-left x, y, width, height). */
typedef struct gentrack_rect {
    float x, y, w, h;
} gentrack_rect;

/* Every capacity and every tunable of the tracker. gentrack_config_default()
 * fills all fields; docs/parameters.md maps each to the paper's symbol. */
typedef struct gentrack_config {
    uint32_t struct_size;       /* sizeof(gentrack_config) of the caller's header, set by
                                   gentrack_config_default(): a library built from another header
                                   refuses the struct (GENTRACK_ERR_CFG_VERSION) instead of misreading it */
    /* capacities: they fix the arena size */
    uint32_t max_targets;       /* live tracks at once (k) */
    uint32_t max_detections;    /* detections per frame (D); more are dropped by lowest confidence */
    uint32_t particles;         /* particles per target (S) */
    uint32_t pso_iterations;    /* PSO iterations per frame (0 disables PSO refinement) */
    uint32_t history_len;       /* past states kept per track for velocity regression (H) */
    uint32_t regression_window; /* frames used by the velocity regression (F, 0 < F <= H) */
    uint32_t descriptor_len;    /* appearance descriptor floats per box (0: motion only) */
    uint32_t image_width;       /* largest image the tracker sees (I_w), pixels */
    uint32_t image_height;      /* (I_h) */
    uint32_t grid_cell;         /* occupancy grid cell size g_x = g_y, pixels (eq.11) */
    uint32_t solver_capacity;   /* largest tracks-or-detections side of one assignment problem
                                   (K); 0, the default: min(max_targets, GENTRACK_SOLVER_AUTO_MAX),
                                   see gentrack_solver_side() */
    float weak_max_age_s;       /* d_max (eq.7, eq.10), seconds: a weak track's age limit in the paper's
                                   penalty model, and eq.7's sigma = penalty_onset x d_max. Not SORT's
                                   max_age: that is max_coast_s. (0, GENTRACK_MAX_COAST_S_LIMIT] */
    uint32_t confirm_hits;      /* matches before a track is reported (tentative stage) */
    uint32_t assoc_mode;        /* gentrack_assoc_mode (section 2.2) */
    uint32_t region_cols;       /* region mode (and auto's split): image split into cols x rows */
    uint32_t region_rows;
    uint32_t shared_top_n;      /* shared detections (section 2.2.3): a track counts for a cluster's
                                   representative cost only if it is among the detection's top_n
                                   lowest-cost tracks there. 1, the default: the paper's mutual-best
                                   rule; n > 1: looser; 0: any valid track (not the paper's rule) */

    /* time and motion (beyond the paper; velocity_model = REGRESSION and coast_model = PAPER give
     * the paper's form, see docs/parameters.md) */
    float frame_rate;           /* nominal frames per second; durations below are seconds;
                                   [GENTRACK_FRAME_RATE_MIN, GENTRACK_FRAME_RATE_MAX] */
    float max_coast_s;          /* a weak track is removed after coasting this long, whatever eq.7 says,
                                   (0, GENTRACK_MAX_COAST_S_LIMIT] */
    float report_coast_s;       /* a confirmed weak track is still reported while it has coasted at most
                                   this long (0: weak tracks are reported only by report_penalty),
                                   [0, max_coast_s] */
    uint32_t velocity_model;    /* gentrack_velocity_model */
    uint32_t coast_model;       /* gentrack_coast_model */
    float filter_gain_x;        /* velocity filter alpha: share of the innovation the box takes, (0, 1] */
    float filter_gain_v;        /* velocity filter beta: share the centre velocity takes, [0, 1] */
    uint32_t camera_estimate;   /* gentrack_camera_estimate_mode: when a step gets no camera motion, estimate
                                   it from the tracks and detections (GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE,
                                   the default where the build has it) or not (_OFF) */
    float camera_search;        /* the largest camera shift per step the estimate looks for, in mean box
                                   heights of the tracks, (0, 10] */
    float camera_min_shift;     /* an estimate is applied only when it moves the tracks by at least this
                                   (root mean square over their box edges), in mean box heights, [0, 1] */

    /* eq.1: random motion model */
    float box_noise;            /* epsilon_X: gain of the random box perturbation U_X, [0, 10] */
    float velocity_noise;       /* epsilon_V: gain of the random velocity perturbation U_V, [0, 10] */
    float noise_share;          /* lambda_X: share of a particle's step that is box noise;
                                   noise_share + velocity_share = 1, each >= 0 */
    float velocity_share;       /* lambda_V: share of a particle's step that follows its velocity */
    float box_noise_bound;      /* U_X^max as a fraction of the previous box size, [0, 10] */
    float velocity_noise_bound; /* U_V^max as a fraction of the previous box size, [0, 10] */
    float max_speed;            /* V^max: velocity bound in box sizes per second, [0, 1000] */
    float coast_spread;         /* U_X^max and U_V^max grow by this fraction per second a track has
                                   coasted (its position grows uncertain; 0: the paper's fixed bounds),
                                   [0, 1000] */

    /* eq.2-4: PSO fitness */
    float fitness_history_weight;  /* sigma_h (eq.2): fitness against the previous optimal state;
                                      the three fitness weights are >= 0 and sum to 1 */
    float fitness_personal_weight; /* sigma_p: fitness against the particle's previous PSO update */
    float fitness_social_weight;   /* sigma_i: social fitness, away from neighbours (eq.4) */
    float fitness_appearance_weight; /* lambda_s (eq.3): appearance share of f (treated as 0 without
                                      descriptors); >= 0, + fitness_motion_weight = 1 */
    float fitness_motion_weight;   /* lambda_m (eq.3): motion share of f */
    float fitness_motion_range;    /* d_{o,m} (eq.3) as a multiple of the target's box diagonal, (0, 100] */
    float social_position_weight;  /* xi_p (eq.4); >= 0, + social_velocity_weight = 1 */
    float social_velocity_weight;  /* xi_V (eq.4) */
    float neighbour_radius;     /* epsilon_nei (eq.4) as a multiple of the target's box diagonal, (0, 100] */
    float pso_cognitive;        /* PSO c1 (Clerc-Kennedy constriction, c1 + c2 > 4), [0, 10] */
    float pso_social;           /* PSO c2, [0, 10] */

    /* eq.5-6: matching cost */
    float cost_motion_weight;   /* lambda_p (eq.5): weight of the particles' motion cost C_m; the three
                                   cost weights are >= 0 and sum to 1 */
    float cost_confidence_weight; /* lambda_d (eq.5): weight of 1 - detection confidence */
    float cost_penalty_weight;  /* lambda_h (eq.5): weight of the track's penalty */
    float cost_iou_weight;      /* sigma_u (eq.6): IoU share of C_m; >= 0, + cost_distance_weight = 1 */
    float cost_distance_weight; /* sigma_d (eq.6): centre distance share of C_m */
    float iou_height_weight;    /* eq.6 IoU: weight of the height-interval IoU against 2-D IoU, [0, 1] */
    float cost_ceiling;         /* pairs costing more stay unmatched, in (0, 1] */

    /* eq.7-9: weak tracks */
    float recovery_threshold;   /* rho_re (eq.7): global-best fitness above which a weak track with
                                   strong neighbours recovers (its penalty falls), [0, 1] */
    float penalty_onset;        /* eta (eq.7): sigma = eta x d_max; the larger, the later a weak track's
                                   penalty grows, (1, 1000] */
    float entrance_penalty;     /* Delta_e (eq.7) inside entrance areas, [0, 1] */
    float neighbour_follow_cosine; /* delta_d (eq.8): a weak track follows its strong neighbours when
                                   its velocity and theirs agree to this cosine, [-1, 1] */
    float global_best_trust;    /* sigma_g (eq.8): share of the PSO global best in a weak track's box,
                                   [0, 1] */
    float coast_min_speed;      /* tau_V (eq.9): weak tracks slower than this stay put, pixels per
                                   second, [0, 1e6] */

    /* eq.11-12: association */
    float grid_inflate;         /* epsilon: box inflation ratio on the grid, [0, 4] */
    float pair_radius;          /* lambda_D (eq.12): valid-pair radius as a multiple of the detection
                                   diagonal, (1, 100] */
    float size_gate;            /* a pair is valid only when the larger of the predicted and the detected
                                   height is at most size_gate times the smaller (0: no size test);
                                   0 or [1, 100] */
    float min_match_iou;        /* a track matched in the previous frame pairs only with detections whose
                                   IoU with its prediction is at least this (SORT's iou_threshold; coasting
                                   tracks are not held to it; 0: the paper's mask, eq.12 alone), [0, 1] */

    /* lifecycle */
    float birth_confidence;     /* unmatched detections below this confidence do not start tracks, [0, 1] */
    float score_scale;          /* how a detection's score becomes its confidence: clamp(score / scale, 0, 1),
                                   scale = score_scale, the score that counts as certain; 0 (the default):
                                   1 while every score seen lies in [0, 1] (probabilities), else a running
                                   score_quantile of the scores (docs/parameters.md), [0, 1e6] */
    float score_quantile;       /* score_scale 0: the quantile of a non-probability detector's scores that
                                   counts as certain, (0, 1] */
    float score_floor;          /* score_scale 0, scores not probabilities: the confidence of a score of 0;
                                   the running score_quantile reads as 1, a score in between linearly,
                                   [0, 1) */
    float report_penalty;       /* weak tracks are also reported while penalty < this (report_coast_s),
                                   [0, 1] */

    /* appearance where identity is decided (beyond the paper, whose appearance is eq.3's f_s in the
     * PSO fitness only); active when detections have descriptors, from the callback or from
     * gentrack_step_with_descriptors(). appearance_weight = 0 and reid_s = 0 give the paper's form. */
    float appearance_weight;    /* lambda_a: eq.5 cost + lambda_a * min(1, (1 - cos) / appearance_distance),
                                   [0, 1] */
    float appearance_distance;  /* cosine distance at which the appearance cost saturates, (0, 2] */
    float appearance_rate;      /* share a matched detection's descriptor takes in the track's reference,
                                   (0, 1] */
    float reid_s;               /* a weak track past max_coast_s stays this long, matchable only by
                                   re-identification (0: no re-identification),
                                   [0, GENTRACK_MAX_COAST_S_LIMIT] */
    float reid_similarity;      /* cosine a new detection needs to re-identify such a track, [0, 1] */
    float reid_radius;          /* ... and its centre within reid_radius detection diagonals x
                                   (1 + seconds lost) of the track's last position, (0, 100] */

    /* identity */
    uint32_t match_across_classes; /* 0 (default): a track matches only detections of the class it was
                                   last matched to, so one tracker follows people and carts apart;
                                   1: class_id is carried, not used for matching */
    uint32_t id_base;           /* the first track id (>= 1) */
    uint32_t group_min_tracks;  /* clusters of at least this many tracks are groups with ids stable across
                                   frames and events (cluster modes; 0: no groups) */
    uint32_t id_stride;         /* ids go id_base, id_base + id_stride, ... (>= 1): trackers for several
                                   cameras with bases 1..n and stride n never share an id. When the next
                                   id would pass 2^32 - 1, births stop (counters.ids_exhausted): ids
                                   are never reused */

    uint32_t n_entrances;       /* entrance areas in use (<= GENTRACK_MAX_ENTRANCES) */
    gentrack_rect entrances[GENTRACK_MAX_ENTRANCES];

    uint64_t seed;              /* PRNG seed: same seed and input give bit-identical output */
} gentrack_config;

/* Fills every field with the documented defaults (docs/parameters.md).
 * Does nothing when cfg is NULL. */
GENTRACK_API void gentrack_config_default(gentrack_config *cfg);

/* GENTRACK_OK, or the code naming the first field that is wrong; a valid
 * configuration that needs a feature the library was built without
 * (descriptor_len > 0, group_min_tracks > 0, GENTRACK_ASSOC_GLOBAL; see
 * gentrack_features()) gives GENTRACK_ERR_UNSUPPORTED. */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_config_validate(const gentrack_config *cfg);

/* ---- memory ------------------------------------------------------------------ */

/* Required alignment of the arena passed to gentrack_init(). */
#define GENTRACK_ARENA_ALIGN 8u

/* The assignment solver's side K in the cluster modes: solver_capacity, or,
 * when it is 0 (the default), min(max_targets, GENTRACK_SOLVER_AUTO_MAX), so
 * a small tracker gets a small solver. A cluster with more tracks is split
 * spatially; one with more detections keeps the K nearest. Constant time;
 * cfg must not be NULL. */
#define GENTRACK_SOLVER_AUTO_MAX 128u
GENTRACK_API uint32_t gentrack_solver_side(const gentrack_config *cfg);

/* Arena bytes for cfg, computed by the same routine that lays the tracker out.
 * Returns 0 when cfg is NULL or invalid (gentrack_config_validate() says why). */
GENTRACK_API size_t gentrack_mem_size(const gentrack_config *cfg);

/*
 * Compile-time upper bound on gentrack_mem_size() for a configuration whose
 * capacities are the arguments (the weights do not change the size), so
 * firmware can declare a static arena:
 *
 *   static uint64_t arena[GENTRACK_MEM_SIZE_BOUND(32, 64, 16, 8, 0, 640, 480, 8, 32) / 8];
 *
 * T max_targets, D max_detections, S particles, H history_len, A descriptor_len,
 * W, HI image size, C grid_cell, K the solver side gentrack_solver_side()
 * gives (solver_capacity, or min(T, GENTRACK_SOLVER_AUTO_MAX) when it is 0).
 * That is for the cluster modes (auto, clustered, region); for
 * GENTRACK_ASSOC_GLOBAL use GENTRACK_MEM_SIZE_BOUND_GLOBAL (no K: its one
 * problem takes every track and detection).
 *
 * The bound mirrors the layout object by object: with guard bytes (debug
 * builds) it exceeds gentrack_mem_size() only by the slack of the tracker
 * header's size (GENTRACK_HEADER_BOUND); without them by 16 bytes per
 * sub-object as well (1,600 bytes for the 100 sub-objects at 32 targets /
 * 640x480; 2,088 with the header's slack, 3.2%, on x86-64). It is
 * always a multiple of 8, so "/ 8" sizes a uint64_t array exactly. The
 * tests check it against gentrack_mem_size() on thousands of configurations.
 */
#define GENTRACK_MEM_SIZE_BOUND(T, D, S, H, A, W, HI, C, K) \
    (GENTRACK_SZ_COMMON_(T, D, S, H, A, W, HI, C, K) + GENTRACK_SZ_CLUSTER_(T, D, K))
#define GENTRACK_MEM_SIZE_BOUND_GLOBAL(T, D, S, H, A, W, HI, C) \
    (GENTRACK_SZ_COMMON_(T, D, S, H, A, W, HI, C, GENTRACK_SZ_MAX_(T, D)) + 3u * GENTRACK_SZ_OBJ_(4u * ((T) + (D))))

/* Bytes reserved for the tracker header (checked at compile time). */
#define GENTRACK_HEADER_BOUND 2048u

/* The terms of the bound (not for direct use): one sub-object of n bytes
 * (rounded up to 8, plus 16 guard bytes), ceil(a / b), max(a, b). */
#define GENTRACK_SZ_OBJ_(n) ((((size_t)(n) + 7u) & ~(size_t)7u) + 16u)
#define GENTRACK_SZ_DIV_(a, b) (((size_t)(a) + (size_t)(b) - 1u) / (size_t)(b))
#define GENTRACK_SZ_MAX_(a, b) ((size_t)(a) > (size_t)(b) ? (size_t)(a) : (size_t)(b))
/* header, tracks, particles, detections, solver, grid, outputs */
#define GENTRACK_SZ_COMMON_(T, D, S, H, A, W, HI, C, K)                                                      \
    (GENTRACK_SZ_OBJ_(GENTRACK_HEADER_BOUND)                                                                 \
     + 16u * GENTRACK_SZ_OBJ_(4u * (size_t)(T)) + 5u * GENTRACK_SZ_OBJ_(16u * (size_t)(T))                   \
     + 5u * GENTRACK_SZ_OBJ_(T) + GENTRACK_SZ_OBJ_(16u * (size_t)(T) * (H)) + GENTRACK_SZ_OBJ_(16u * (size_t)(T)) \
     + ((A) ? GENTRACK_SZ_OBJ_(4u * (size_t)(T) * (A)) : 0u)                                                 \
     + 4u * GENTRACK_SZ_OBJ_(4u * (size_t)(T) * (S))                                                         \
     + 13u * GENTRACK_SZ_OBJ_(4u * (size_t)(S) * ((A) ? (size_t)(T) : 1u)) + GENTRACK_SZ_OBJ_(512u)           \
     + ((A) ? 2u * GENTRACK_SZ_OBJ_(4u * (size_t)(T) * (S) * (A))                                            \
              + GENTRACK_SZ_OBJ_(16u * GENTRACK_SZ_MAX_((size_t)(T) * (S), D)) : 0u)                         \
     + GENTRACK_SZ_OBJ_(16u * (size_t)(D)) + 6u * GENTRACK_SZ_OBJ_(4u * (size_t)(D)) + GENTRACK_SZ_OBJ_(D)    \
     + GENTRACK_SZ_OBJ_(8u)                                                                                  \
     + ((A) ? GENTRACK_SZ_OBJ_(4u * (size_t)(D) * (A)) : 0u)                                                 \
     + 6u * GENTRACK_SZ_OBJ_(4u * (size_t)(K)) + GENTRACK_SZ_OBJ_(4u * (size_t)(K) * (K))                    \
     + GENTRACK_SZ_OBJ_(28u * (size_t)(K))                                                                   \
     + GENTRACK_SZ_OBJ_(4u * GENTRACK_SZ_DIV_(HI, C) * GENTRACK_SZ_DIV_(GENTRACK_SZ_DIV_(W, C), 32u))         \
     + GENTRACK_SZ_OBJ_(2u * GENTRACK_SZ_DIV_(GENTRACK_SZ_DIV_(W, C), 2u) * GENTRACK_SZ_DIV_(GENTRACK_SZ_DIV_(HI, C), 2u)) \
     + GENTRACK_SZ_OBJ_(2u * (GENTRACK_SZ_DIV_(GENTRACK_SZ_DIV_(W, C), 2u)                                   \
                              * GENTRACK_SZ_DIV_(GENTRACK_SZ_DIV_(HI, C), 2u) + 1u))                         \
     + GENTRACK_SZ_OBJ_((size_t)(T) * sizeof(gentrack_track))                                                \
     + GENTRACK_SZ_OBJ_(4u * (size_t)(T) * sizeof(gentrack_event)))
/* sparse pairs, their solver rows, the cluster tables */
#define GENTRACK_SZ_CLUSTER_(T, D, K)                                                                         \
    (GENTRACK_SZ_OBJ_(8u * (size_t)(T) * (K)) + 3u * GENTRACK_SZ_OBJ_(4u * ((size_t)(T) + 1u))               \
     + 2u * GENTRACK_SZ_OBJ_(4u * (size_t)(K)) + 4u * GENTRACK_SZ_OBJ_(32u * (size_t)(D))                    \
     + GENTRACK_SZ_OBJ_(4u * (size_t)(D)) + 5u * GENTRACK_SZ_OBJ_(4u * (size_t)(T)) + GENTRACK_SZ_OBJ_(D)    \
     + GENTRACK_SZ_OBJ_(8u * (size_t)(T))                                                                    \
     + GENTRACK_SZ_OBJ_(16u * (size_t)(T)) + GENTRACK_SZ_OBJ_(T)                                            \
     + 2u * GENTRACK_SZ_OBJ_(4u * GENTRACK_SZ_MAX_(2u * (size_t)(T), 256u))                                  \
     + GENTRACK_SZ_OBJ_(4u * GENTRACK_SZ_MAX_(T, D)) + GENTRACK_SZ_OBJ_((size_t)(T) * sizeof(gentrack_cluster)) \
     + 5u * GENTRACK_SZ_OBJ_(4u * (size_t)(T)) + GENTRACK_SZ_OBJ_(T) + GENTRACK_SZ_OBJ_(8u * (size_t)(T))      \
     + GENTRACK_SZ_OBJ_(3u * (size_t)(T) * sizeof(gentrack_group_event)))

/* The tracker. Opaque: it lives inside the caller's arena. */
typedef struct gentrack_tracker gentrack_tracker;

/*
 * Validates cfg, checks that mem is large enough and aligned, and places the
 * tracker inside mem. On success *trk points into mem; on failure *trk is set
 * to NULL (when trk is not NULL) and mem is left untouched. The arena may be
 * reused by calling gentrack_init() again; there is nothing to free.
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_init(gentrack_tracker **trk, const gentrack_config *cfg,
                                           void *mem, size_t size);

/* Forgets every track, ids and frame numbers, and re-seeds the PRNG with the
 * configured seed, so the tracker behaves exactly as after gentrack_init()
 * except that an installed appearance callback stays installed. Runs
 * gentrack_check() first: a corrupt tracker gives GENTRACK_ERR_CORRUPT and
 * is left as it is (re-initialise the arena instead). */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_reset(gentrack_tracker *trk);

/* The configuration the tracker was initialised with (NULL for NULL). */
GENTRACK_API const gentrack_config *gentrack_get_config(const gentrack_tracker *trk);

/*
 * Invariant checker (in the spirit of o1heap): verifies the tracker header,
 * that every internal pointer lies where the layout puts it, what the tracks
 * mean (ids ascending and below the next id, kinds and flags in range,
 * history rings within history_len, detection indices and neighbour counts
 * within their capacities, counts within capacities) and, in builds with
 * guards (GENTRACK_GUARDS, on when assertions are), that no guard byte
 * between sub-objects was overwritten. Pointers and constants are compared
 * member by member, never padding. GENTRACK_OK or GENTRACK_ERR_CORRUPT.
 * Linear in the live tracks (and the arena's sub-objects); a few hundred
 * bytes of stack.
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_check(const gentrack_tracker *trk);

/* Facts about the arena, fixed at init (the per-frame counters are in
 * gentrack_result.counters). */
typedef struct gentrack_diagnostics {
    size_t arena_bytes;         /* bytes of the arena in use (= gentrack_mem_size()) */
    uint32_t guard_bytes;       /* guard bytes per sub-object (0 in release builds) */
    uint32_t sub_objects;       /* sub-objects placed in the arena */
} gentrack_diagnostics;

GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_get_diagnostics(const gentrack_tracker *trk,
                                                      gentrack_diagnostics *out);


/* ---- tracking ---------------------------------------------------------------- */

/* Detections with a side above this many pixels are rejected as degenerate:
 * no camera produces them, and bounding every box keeps all geometry far
 * from float overflow. */
#define GENTRACK_MAX_BOX_SIDE 1.0e6f

/* One detection, MOTChallenge style: top-left x, y and size in pixels. */
typedef struct gentrack_detection {
    float x, y, w, h;
    float confidence;           /* the detector's score: a probability in [0, 1], or on the detector's own
                                   scale (see score_scale); the tracker's confidence is clamped to [0, 1] */
    int32_t class_id;           /* carried to the track; a track matches only its own class unless
                                   match_across_classes is set */
} gentrack_detection;

/*
 * Optional appearance callback (f_s of eq.3). Called with n boxes (top-left
 * x, y, w, h in pixels) and must write n * descriptor_len non-negative floats
 * to out, box after box (negative or non-finite values are clamped to 0). It
 * returns 0 on success; any other value makes the tracker treat the rest of
 * this frame as motion-only (lambda_s = 0) and count it in
 * gentrack_counters.appearance_failures.
 * Contract per gentrack_step, in this order: once with the frame's accepted
 * detections (n <= max_detections; skipped when there are none), then, when
 * there are live tracks, once with all freshly sampled particles of all live
 * tracks and once after each of the pso_iterations moves (n = live tracks *
 * particles <= max_targets * particles). So at most pso_iterations + 2 calls
 * per frame, never re-entrant, never otherwise. Boxes may extend beyond the
 * image or have been clamped to a side of 1 pixel.
 */
typedef int (*gentrack_describe_fn)(void *user, const gentrack_rect *boxes, uint32_t n, float *out);

/*
 * A monotonic clock for per-stage times: returns ticks in any unit (a cycle
 * counter such as DWT->CYCCNT on a Cortex-M, nanoseconds on a host). Called
 * GENTRACK_STAGE_COUNT + 1 times per successful step in the cluster modes
 * (GENTRACK_STAGE_COUNT + 2 per assignment problem in global mode, which has
 * no grid stage), never on an error return, never re-entrant. Unsigned
 * wrap-around between two calls is handled (differences are taken modulo
 * 2^64), so a 32-bit counter widened to uint64_t works while one stage takes
 * less than one wrap.
 */
typedef uint64_t (*gentrack_clock_fn)(void *user);

/* Installs (fn != NULL) or removes (fn == NULL) the clock; without one,
 * gentrack_step reads no clock and result.stage_ticks are 0. Constant time.
 * GENTRACK_ERR_NULL for trk == NULL, GENTRACK_ERR_CORRUPT for a tracker
 * that fails the magic check. */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_set_clock(gentrack_tracker *trk, gentrack_clock_fn fn, void *user);

/* Installs (fn != NULL) or removes (fn == NULL) the appearance callback.
 * Constant time. GENTRACK_ERR_UNSUPPORTED when fn != NULL and the library
 * was built without appearance (gentrack_features()); else
 * GENTRACK_ERR_BAD_ARGUMENT when fn != NULL but the tracker was configured
 * with descriptor_len == 0. */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_set_appearance(gentrack_tracker *trk, gentrack_describe_fn fn,
                                                     void *user);

typedef enum gentrack_track_kind {
    GENTRACK_TRACK_NEW = 0,     /* born this frame from an unmatched detection */
    GENTRACK_TRACK_STRONG = 1,  /* matched to a detection this frame */
    GENTRACK_TRACK_WEAK = 2     /* not matched this frame; coasting (eq.7-9) */
} gentrack_track_kind;

/* One live track in a step result. */
typedef struct gentrack_track {
    uint32_t id;                /* per tracker, from id_base in steps of id_stride, monotonic, never reused */
    float x, y, w, h;           /* box, top-left form, pixels */
    float vx, vy, vw, vh;       /* velocity of centre and size, pixels/frame: filtered (vw, vh 0) or regressed,
                                   as velocity_model says */
    float penalty;              /* X^pen in [0, 1] */
    float age;                  /* X^age (eq.7) in [0, d_max], d_max = weak_max_age_s in frames */
    float confidence;           /* confidence of the last matched detection */
    uint32_t hits;              /* frames matched in total */
    uint32_t unmatched;         /* consecutive unmatched steps (l of eq.7) */
    float coast_s;              /* seconds since its last match (0 when matched this step) */
    int32_t det_index;          /* index into this frame's input detections, or -1 */
    int32_t class_id;           /* class of the last matched detection */
    uint32_t cluster_id;        /* this frame's cluster (gentrack_result.clusters[id - 1]); 0 in global mode
                                   or for a track born this frame */
    uint8_t kind;               /* gentrack_track_kind */
    uint8_t confirmed;          /* 1 once it has had confirm_hits matches */
    uint8_t reported;           /* 1 when it should be shown: confirmed, and if weak, coasted at most
                                   report_coast_s or penalty < report_penalty */
    uint8_t reserved_;
} gentrack_track;

typedef enum gentrack_event_kind {
    GENTRACK_EVENT_BORN = 0,      /* a new track started */
    GENTRACK_EVENT_CONFIRMED = 1, /* a track reached confirm_hits */
    GENTRACK_EVENT_LOST = 2,      /* a strong track became weak */
    GENTRACK_EVENT_RECOVERED = 3, /* a weak track was matched again */
    GENTRACK_EVENT_REMOVED = 4    /* a track was removed; reason says why */
} gentrack_event_kind;

/* Why a track was removed (gentrack_event.reason of a REMOVED event). */
typedef enum gentrack_removal_reason {
    GENTRACK_REMOVED_NONE = 0,           /* not a REMOVED event */
    GENTRACK_REMOVED_EXPIRED = 1,        /* eq.10: its age reached d_max (weak_max_age_s) */
    GENTRACK_REMOVED_TENTATIVE_MISS = 2, /* missed before it was confirmed */
    GENTRACK_REMOVED_COAST_LIMIT = 3,    /* coasted max_coast_s */
    GENTRACK_REMOVED_REID_TIMEOUT = 4,   /* kept reid_s more for re-identification, not found */
    GENTRACK_REMOVED_BY_CALLER = 5       /* gentrack_remove_track (no event: the call returns) */
} gentrack_removal_reason;

typedef struct gentrack_event {
    uint32_t id;
    uint16_t kind;              /* gentrack_event_kind */
    uint16_t reason;            /* gentrack_removal_reason (REMOVED events; 0 otherwise) */
    float x, y, w, h;           /* the track's box at the event, top-left form; for REMOVED its last box */
} gentrack_event;

/* Per-frame counters: what the step did, including everything it refused. */
typedef struct gentrack_counters {
    uint32_t detections_in;         /* n_dets passed in */
    uint32_t detections_rejected;   /* non-finite, non-positive or > GENTRACK_MAX_BOX_SIDE sides, NaN confidence */
    uint32_t detections_dropped;    /* valid but beyond max_detections (lowest confidence first) */
    uint32_t births_refused;        /* birth candidates refused because max_targets tracks live */
    uint32_t mask_tests;            /* eq.12 distance tests */
    uint32_t cost_evaluations;      /* full eq.5 costs computed (valid pairs) */
    uint32_t problems;              /* assignment problems solved */
    uint32_t largest_problem;       /* max(rows, cols) of the largest one */
    uint32_t solver_overflows;      /* cluster modes: what had to be left out, counted once per cluster
                                       with more detections than gentrack_solver_side() and once per detection
                                       touching more than GENTRACK_MAX_DET_CLUSTERS clusters */
    uint32_t appearance_calls;      /* descriptor callback invocations */
    uint32_t appearance_failures;   /* callback returned non-zero */
    uint32_t events_dropped;        /* events beyond the event buffer (never with the default sizing) */
    uint32_t clusters;              /* association clusters (clustered, region, auto modes) */
    uint32_t largest_cluster;       /* tracks in the largest cluster before any split */
    uint32_t shared_detections;     /* detections that fell in more than one cluster */
    uint32_t clusters_split;        /* clusters too large for the solver, split spatially */
    uint32_t reidentified;          /* lost tracks matched again by re-identification */
    uint32_t rematched;             /* pairs matched after the association by overlap alone (see
                                       appearance_weight) */
    uint32_t time_discontinuities;  /* 1 when this step's time did not follow the previous step's
                                       (see gentrack_frame): the step counted as one nominal frame */
    uint32_t camera_skipped;        /* tracks the camera motion could not map (their centre left the
                                       homography's valid side): left as they were */
    uint32_t ids_exhausted;         /* birth candidates refused because no track id is left */
} gentrack_counters;

/* One association cluster of this frame: a group of nearby tracks (group
 * tracking). Ids are per frame, 1..n_clusters. */
typedef struct gentrack_cluster {
    uint32_t id;
    uint32_t n_tracks;
    uint32_t n_detections;          /* detections kept in it after shared-detection handling */
    float x, y, w, h;               /* bounding box of the member tracks' boxes */
    uint32_t split;                 /* 1 when it is a part of an oversized cluster that was split */
    uint32_t group_id;              /* its group, stable across frames (0: fewer than group_min_tracks
                                       tracks); see gentrack_group_event */
} gentrack_cluster;

/* What happened to a group this step (cluster modes; a group is a cluster
 * of at least group_min_tracks tracks, its id stable across frames). */
typedef enum gentrack_group_event_kind {
    GENTRACK_GROUP_FORMED = 0,      /* a new group, none of whose tracks was in a group that continues */
    GENTRACK_GROUP_JOINED = 1,      /* track_id entered the group */
    GENTRACK_GROUP_LEFT = 2,        /* track_id left the group (it goes on without it) */
    GENTRACK_GROUP_SPLIT = 3,       /* a new group split off other_group (which goes on) */
    GENTRACK_GROUP_MERGED = 4,      /* the group merged into other_group and ends */
    GENTRACK_GROUP_DISSOLVED = 5    /* the group ends: its tracks are alone, gone or in no group */
} gentrack_group_event_kind;

typedef struct gentrack_group_event {
    uint32_t group_id;
    uint32_t kind;                  /* gentrack_group_event_kind */
    uint32_t other_group;           /* SPLIT: the group it split from; MERGED: the group it merged into */
    uint32_t track_id;              /* JOINED, LEFT: the track */
} gentrack_group_event;

/* A camera motion from the previous frame's pixels to this frame's (the
 * caller's odometry or image registration): ego-motion compensation. */
typedef enum gentrack_camera_kind {
    GENTRACK_CAMERA_NONE = 0,       /* a still camera (or no estimate) */
    GENTRACK_CAMERA_AFFINE = 1,     /* m[0..5]: x' = m0 x + m1 y + m2, y' = m3 x + m4 y + m5 */
    GENTRACK_CAMERA_HOMOGRAPHY = 2  /* m[0..8] row-major 3x3: x' = (m0 x + m1 y + m2) / (m6 x + m7 y + m8),
                                       y' = (m3 x + m4 y + m5) / (m6 x + m7 y + m8) */
} gentrack_camera_kind;

typedef struct gentrack_camera_motion {
    uint32_t kind;                  /* gentrack_camera_kind */
    float m[9];
} gentrack_camera_motion;

/* Where the camera motion a step applied came from (gentrack_result.camera). */
typedef enum gentrack_camera_source {
    GENTRACK_CAMERA_FROM_NONE = 0,   /* none applied: a still camera, or an estimate that was not sure */
    GENTRACK_CAMERA_FROM_CALLER = 1, /* gentrack_frame.camera */
    GENTRACK_CAMERA_FROM_BOXES = 2   /* estimated from the tracks and detections (camera_estimate) */
} gentrack_camera_source;

/* The camera motion of one step: what moved the tracks and, for an estimate
 * (also one that was not applied), what it rests on. */
typedef struct gentrack_camera_report {
    gentrack_camera_motion motion;  /* applied this step (kind GENTRACK_CAMERA_NONE: nothing) */
    uint32_t source;                /* gentrack_camera_source */
    uint32_t tracks;                /* estimate: tracks that took part (confirmed, matched in the previous
                                       step); 0 when there was no estimate */
    uint32_t pairs;                 /* estimate: track-detection pairs that agree with it */
    float residual;                 /* estimate: rms distance of those pairs from it, in box heights */
} gentrack_camera_report;

/* The result of one step. Arrays live in the tracker's arena and stay valid
 * until the next gentrack_step or gentrack_reset. */
/* The stages of gentrack_step, for the per-stage times of gentrack_set_clock. */
typedef enum gentrack_stage {
    GENTRACK_STAGE_INGEST = 0,  /* detections validated and capped, their descriptors */
    GENTRACK_STAGE_CAMERA,      /* camera motion: the caller's or the estimate from the boxes, applied */
    GENTRACK_STAGE_PREDICT,     /* constant-velocity prediction, neighbour search (eq.4's Psi) */
    GENTRACK_STAGE_SAMPLE,      /* particle sampling (eq.1) */
    GENTRACK_STAGE_PSO,         /* PSO moves and fitness (eq.2-4), particle descriptors */
    GENTRACK_STAGE_GRID,        /* occupancy grid, labelling, clusters (eq.11; cluster modes) */
    GENTRACK_STAGE_COST,        /* eq.12 mask, eq.5-6 costs, shared detections */
    GENTRACK_STAGE_ASSIGN,      /* assignment per cluster or component, leftover matches */
    GENTRACK_STAGE_UPDATE,      /* eq.7-10 updates, velocities, births, removals, the result */
    GENTRACK_STAGE_COUNT
} gentrack_stage;

typedef struct gentrack_result {
    uint32_t frame;                 /* the caller's label of this step */
    float dt_s;                     /* seconds this step advanced the tracks by (see gentrack_frame) */
    uint32_t n_tracks;              /* every live track, reported or not */
    const gentrack_track *tracks;   /* ordered by id */
    uint32_t n_events;
    const gentrack_event *events;
    uint32_t n_clusters;            /* 0 in global mode */
    const gentrack_cluster *clusters; /* their boxes and track counts after this step's update */
    uint32_t n_group_events;        /* 0 in global mode */
    const gentrack_group_event *group_events;
    gentrack_counters counters;
    gentrack_camera_report camera;  /* the camera motion applied before predicting */
    /* ticks of the clock set by gentrack_set_clock spent in each stage of
     * this step (all 0 without a clock); they add up to the whole step but
     * for the few calls that read the clock */
    uint64_t stage_ticks[GENTRACK_STAGE_COUNT];
} gentrack_result;

/* How a step says how much time passed since the previous one. */
typedef enum gentrack_time_kind {
    GENTRACK_TIME_LABEL = 0,        /* frame labels count nominal frames (1 / frame_rate s each): label
                                       f after label g is f - g frames later (modulo 2^32) */
    GENTRACK_TIME_CLOCK_MS = 1,     /* clock_ms is a millisecond clock (modulo 2^32: a 32-bit tick that
                                       wraps after 49.7 days is fine) */
    GENTRACK_TIME_DT = 2            /* dt_s is the seconds since the previous step */
} gentrack_time_kind;

/*
 * One step's input. gentrack_frame_init() fills the defaults (no
 * detections, label time, no camera motion); then set what you have.
 *
 * Time. The step advances every track by dt seconds: predictions, coasting
 * and the velocity filter follow the time that passed, so dropped frames and
 * uneven rates are handled (velocities stay in pixels per nominal frame,
 * 1 / frame_rate s). dt comes from time_kind: label differences, a
 * millisecond clock, or dt_s. A time that does not follow the previous
 * step's is a discontinuity, never an error: a label or clock that did not
 * move or went backwards (a difference of 0 or of 2^31 and more, modulo
 * 2^32: a driver reset, a restarted sequence), a dt_s that is not a positive
 * finite number, or the first clock reading. The step then counts as one
 * nominal frame and counters.time_discontinuities is 1; the tracks go on.
 * dt is clamped to [0.05, 10^6] nominal frames.
 *
 * Camera motion. Applied first, to every track's box, previous box,
 * velocity and history: the box's centre is mapped, its size scaled by the
 * lengths the map gives the image axes there (for a homography, its
 * Jacobian at the centre), its velocity by the map's linear part. The matrix
 * must be finite; an affine or a homography whose linear part is singular
 * (|det| < 1e-6) or flips the image, or a kind out of range, gives
 * GENTRACK_ERR_BAD_ARGUMENT (the tracker is then unchanged). A track whose
 * centre maps through a homography's horizon (denominator <= 0) is left as
 * it was and counted in counters.camera_skipped.
 */
typedef struct gentrack_frame {
    uint32_t struct_size;           /* sizeof(gentrack_frame), set by gentrack_frame_init() */
    const gentrack_detection *dets; /* may be NULL when n_dets is 0 */
    uint32_t n_dets;
    const float *descriptors;       /* NULL, or n_dets * descriptor_len floats (see
                                       gentrack_step_with_descriptors) */
    uint32_t frame;                 /* the caller's label, reported back in the result */
    uint32_t time_kind;             /* gentrack_time_kind */
    uint32_t clock_ms;              /* with GENTRACK_TIME_CLOCK_MS */
    float dt_s;                     /* with GENTRACK_TIME_DT */
    gentrack_camera_motion camera;
} gentrack_frame;

/* Defaults for a gentrack_frame (does nothing for NULL). Constant time. */
GENTRACK_API void gentrack_frame_init(gentrack_frame *f);

/*
 * Runs one step on the frame's input; see gentrack_frame for time and
 * camera motion. GENTRACK_ERR_NULL for a NULL trk, f or out, or NULL dets
 * with n_dets > 0; GENTRACK_ERR_BAD_ARGUMENT for a struct_size other than
 * sizeof(gentrack_frame), an unknown time_kind, an invalid camera motion, or
 * descriptors without descriptor_len; GENTRACK_ERR_UNSUPPORTED for a camera
 * motion when the library was built without it (gentrack_features());
 * GENTRACK_ERR_CORRUPT for a damaged tracker. On error the tracker is
 * unchanged and out is zeroed. Cost: linear
 * in the live tracks and detections at a fixed density (docs/performance.md).
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_step_frame(gentrack_tracker *trk, const gentrack_frame *f,
                                                 gentrack_result *out);

/*
 * Runs one frame: particles (eq.1), PSO (eq.2-4), association (eq.5-6, 12),
 * updates (eq.7-10) and the velocity filter or regression. dets may be NULL when n_dets is
 * 0. frame labels count nominal frames (GENTRACK_TIME_LABEL of
 * gentrack_frame): a label that skips frames advances the tracks by the
 * frames skipped; one that repeats or goes back is a discontinuity (counted,
 * the step counts as one frame; never an error). Invalid detections are
 * skipped and counted, never fatal. On error the tracker is unchanged and
 * out is zeroed. The same as gentrack_step_frame with only dets, n_dets and
 * frame set.
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_step(gentrack_tracker *trk, const gentrack_detection *dets,
                                           uint32_t n_dets, uint32_t frame, gentrack_result *out);

/*
 * gentrack_step() with one appearance descriptor per input detection: an
 * embedding from the caller's re-identification network, say. descriptors
 * holds n_dets * descriptor_len floats, detection after detection in the
 * order of dets (NULL: as gentrack_step()). They take the place of the
 * callback's call for the detections (the callback, when installed, still
 * describes particles for eq.3); like the callback's, negative or non-finite
 * values count as 0. GENTRACK_ERR_BAD_ARGUMENT when descriptors is not NULL
 * but the tracker was configured with descriptor_len == 0.
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_step_with_descriptors(gentrack_tracker *trk, const gentrack_detection *dets,
                                                            uint32_t n_dets, const float *descriptors,
                                                            uint32_t frame, gentrack_result *out);

/* ---- tracks as a user sees them (0.2) ---------------------------------------- */

/*
 * The newest min(cap, history_len) boxes of live track id (top-left form,
 * oldest first; the last one is its current box) into out[0..*n). out may be
 * NULL when cap is 0. GENTRACK_ERR_NOT_FOUND (and *n = 0) when no live track
 * has this id, GENTRACK_ERR_NULL for a NULL trk or n, or out with cap > 0.
 * Reads only; linear in cap.
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_track_history(const gentrack_tracker *trk, uint32_t id,
                                                                       gentrack_rect *out, uint32_t cap,
                                                                       uint32_t *n);

/*
 * Removes live track id now (a person the robot knows left, a false track
 * the operator dismissed); the others keep their ids and order.
 * GENTRACK_ERR_NOT_FOUND when there is none. The last gentrack_result's
 * arrays no longer describe the tracker. Linear in the live tracks.
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_remove_track(gentrack_tracker *trk, uint32_t id);

/*
 * Starts a track from another sensor's box (a lidar cluster projected into
 * the image, a person a second camera handed over): confirmed at once, zero
 * velocity, class and confidence from box; it is predicted and matched from
 * the next step on and reported then. *id gets its id (id may be NULL).
 * GENTRACK_ERR_BAD_ARGUMENT for a box the steps would reject (non-finite,
 * non-positive or too large sides, NaN confidence), GENTRACK_ERR_FULL when
 * max_targets tracks live or no id is left. The last gentrack_result's
 * arrays no longer describe the tracker. Constant time.
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_add_track(gentrack_tracker *trk,
                                                                   const gentrack_detection *box, uint32_t *id);

/* ---- state: save, restore, copy, live configuration (0.2) ---------------------- */

/* Bytes gentrack_save() writes for this tracker (0 for NULL or a damaged
 * one): about its arena size (the arena less its header, plus the
 * configuration and a small head). Constant time. */
GENTRACK_API size_t gentrack_save_size(const gentrack_tracker *trk);

/*
 * Writes the whole tracker (configuration, tracks, particles, PRNG, time)
 * into buf as an image that holds no pointer: it restores into any arena at
 * any address. The image is versioned and checksummed; it restores on the
 * same platform and build (word size, byte order, guard setting), which it
 * records. The callbacks are not saved. *written (may be NULL) gets the
 * size. GENTRACK_ERR_MEM_TOO_SMALL when cap < gentrack_save_size(),
 * GENTRACK_ERR_CORRUPT for a damaged tracker. Linear in the arena size.
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_save(const gentrack_tracker *trk, void *buf, size_t cap,
                                                              size_t *written);

/*
 * Restores an image into mem (GENTRACK_ARENA_ALIGN-aligned, at least
 * gentrack_mem_size() of the image's configuration: the saved tracker's
 * arena size): the tracker then steps on exactly as the saved one would
 * have. GENTRACK_ERR_BAD_IMAGE for a truncated, corrupt or foreign image
 * (another platform, build or image format) or one whose tracks break the
 * invariants (ids not ascending, ...); the init errors for mem. Install the
 * callbacks again. Linear in the image size.
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_restore(gentrack_tracker **trk, const void *image,
                                                                 size_t size, void *mem, size_t mem_size);

/* A copy of src in another arena (mem may not be src's), callbacks
 * included: both then step on identically. The init errors for mem. */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_copy(gentrack_tracker **dst, const gentrack_tracker *src,
                                                              void *mem, size_t mem_size);

/*
 * Changes a live tracker's configuration without losing its tracks: every
 * weight, threshold, duration, mode within the cluster modes, and the
 * frame rate. The capacities, image size, grid cell, solver side, global
 * against cluster association and id_base / id_stride decide the arena's
 * layout or its ids and may not change: GENTRACK_ERR_CFG_LAYOUT. An invalid
 * config gets its validation code. seed takes effect at the next reset.
 * Constant time but for the validation.
 */
GENTRACK_API GENTRACK_NODISCARD gentrack_status gentrack_set_config(gentrack_tracker *trk, const gentrack_config *cfg);

#ifdef __cplusplus
}
#endif

#endif /* GENTRACK_GENTRACK_H */
