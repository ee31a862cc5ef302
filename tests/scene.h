/* A small seeded scene generator for the scenario tests: pedestrian-like
 * boxes walking at constant velocity or turning, entering and leaving at the
 * borders, static occluders, missed detections, low-confidence false
 * positives and box noise. It has its own PRNG (splitmix64), independent of
 * the library's.
 *
 * scene_frame() is a pure function of the scene and the frame number: the
 * random draws of a frame come from a generator seeded with (seed, frame),
 * so frames may be generated in any order and twice with the same result.
 *
 * Also here: a ground-truth evaluator (greedy one-to-one IoU matching of
 * truth boxes to reported tracks, id switches, coverage). */
#ifndef GENTRACK_TESTS_SCENE_H
#define GENTRACK_TESTS_SCENE_H

#include <stdint.h>

#include "gentrack/gentrack.h"

#define SCENE_MAX_TARGETS 64u
#define SCENE_MAX_OCCLUDERS 8u
/* every target detected once plus false positives (at most one per target
 * and frame, plus SCENE_MAX_EXTRA_FP) */
#define SCENE_MAX_EXTRA_FP 16u
#define SCENE_MAX_DETS (2u * SCENE_MAX_TARGETS + SCENE_MAX_EXTRA_FP)
#define SCENE_FOREVER 0xffffffffu

typedef struct scene_params {
    uint32_t width, height;     /* image size, pixels */
    float box_w, box_h;         /* mean target size (random targets) */
    float size_jitter;          /* relative size spread of random targets */
    float speed_min, speed_max; /* px/frame (random targets) */
    float turn_max;             /* |turn rate| of random targets, rad/frame */
    float turn_fraction;        /* share of random targets that turn */
    float p_miss;               /* probability that a visible target is not detected */
    float fp_prob;              /* per visible target and frame: probability of one false positive */
    float fp_conf_lo, fp_conf_hi;
    float conf_lo, conf_hi;     /* confidence of true detections */
    float noise_px;             /* standard deviation of the box noise (x, y; half of it on w, h) */
    float mutual_occlusion;     /* > 0: a target whose box overlaps a nearer one (lower bottom
                                   edge) with IoU above this is not detected */
    int shuffle;                /* shuffle the detection order of a frame */
} scene_params;

/* One target. Its centre at frame f >= first is the closed-form path of a
 * walker starting at (x, y) with velocity (vx, vy) whose heading turns by
 * `turn` rad per frame. It exists in [first, last] while its centre is inside
 * the image; it is not detected while its centre is inside an occluder, or
 * in [drop_from, drop_to). */
typedef struct scene_target {
    float x, y;
    float vx, vy;
    float turn;
    float w, h;
    uint32_t first, last;
    uint32_t drop_from, drop_to;
    float desc[8];              /* "colour" for appearance tests */
} scene_target;

typedef struct scene {
    uint64_t seed;
    scene_params p;
    uint32_t n_targets;
    scene_target targets[SCENE_MAX_TARGETS];
    uint32_t n_occluders;
    gentrack_rect occluders[SCENE_MAX_OCCLUDERS];
} scene;

/* Ground truth of one target present in the image at a frame. */
typedef struct scene_truth {
    uint32_t id;                /* 1-based target index */
    float x, y, w, h;           /* true box, top-left form */
    uint8_t occluded;           /* hidden (occluder, drop window or mutual occlusion) */
    uint8_t detected;           /* a detection was emitted for it */
    int32_t det;                /* index of its detection in the frame's output, or -1 */
} scene_truth;

/* 640x480, 40x100 boxes, no misses, no false positives, 2 px noise. */
void scene_params_default(scene_params *p);
/* An empty scene. */
void scene_init(scene *sc, uint64_t seed, const scene_params *p);
/* A scripted target with the given motion (desc filled from the seed).
 * Returns its id (1-based), or 0 when the scene is full. */
uint32_t scene_add(scene *sc, float cx, float cy, float vx, float vy, float turn, uint32_t first,
                   uint32_t last);
/* n random targets: a share `inside` start inside the image at frame 0, the
 * others enter from a border at a random frame in [0, horizon). */
void scene_add_random(scene *sc, uint32_t n, float inside, uint32_t horizon);
/* A static occluder. Returns 0 when the scene is full. */
int scene_add_occluder(scene *sc, float x, float y, float w, float h);
/* No detection of target id in frames [from, to). */
void scene_drop(scene *sc, uint32_t id, uint32_t from, uint32_t to);

/* Detections (at most SCENE_MAX_DETS) and ground truth (at most
 * SCENE_MAX_TARGETS) of a frame. truth may be NULL. */
void scene_frame(const scene *sc, uint32_t frame, gentrack_detection *dets, uint32_t *n_dets,
                 scene_truth *truth, uint32_t *n_truth);
/* True box of a target at a frame (ignores visibility); 0 when the target
 * has not started. */
int scene_box(const scene *sc, uint32_t id, uint32_t frame, gentrack_rect *out);

/* IoU of two top-left boxes, in double. */
double scene_iou(float ax, float ay, float aw, float ah, float bx, float by, float bw, float bh);

/* ---- evaluation --------------------------------------------------------- */

typedef struct scene_eval {
    double iou_thr;             /* a truth is covered by a track with IoU above this */
    int reported_only;          /* match only tracks with reported = 1 */
    uint32_t last_track[SCENE_MAX_TARGETS + 1]; /* last track id matched to each truth (0: none) */
    uint32_t first_track[SCENE_MAX_TARGETS + 1];
    uint32_t cur_track[SCENE_MAX_TARGETS + 1];  /* match in the last frame evaluated (0: none) */
    uint32_t switches;          /* times a truth was matched to a different track than before */
    uint32_t switches_of[SCENE_MAX_TARGETS + 1];
    /* the same through the association itself: the track whose det_index
     * is the truth's detection (exact, no IoU ambiguity when boxes overlap) */
    uint32_t last_det_track[SCENE_MAX_TARGETS + 1];
    uint32_t det_switches;
    uint32_t det_switches_of[SCENE_MAX_TARGETS + 1];
    uint64_t visible;           /* truth-frames not occluded */
    uint64_t covered;           /* of those, matched to a track */
    uint64_t tracks;            /* tracks considered, summed over frames */
    uint64_t false_tracks;      /* of those, matched to no truth (occluded truth included) */
    uint32_t frames;
} scene_eval;

void scene_eval_init(scene_eval *e, double iou_thr, int reported_only);
/* Matches the frame's visible truth to the result's tracks. */
void scene_eval_frame(scene_eval *e, const scene_truth *truth, uint32_t n_truth, const gentrack_result *r);
/* Track currently matched to truth id in the last frame evaluated (0: none). */
uint32_t scene_eval_match(const scene_eval *e, uint32_t id);

#endif
