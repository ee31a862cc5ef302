/* Tracklet updates after association: strong, weak (eq.7-9) and new tracks,
 * removal (eq.10), history and velocity regression. */
#ifndef GENTRACK_UPDATE_H
#define GENTRACK_UPDATE_H

#include "gentrack/gentrack.h"
#include "state.h"

typedef struct gentrack_update_ctx {
    const gentrack_config *cfg;
    gentrack_tracks *tr;
    gentrack_dets *d;
    gentrack_event *events;
    uint32_t event_cap;
    uint32_t n_events;
    uint32_t *next_id;
    gentrack_counters *ctr;
    uint8_t *remove;        /* scratch flag per track */
    uint32_t desc_len;      /* A when appearance ran this frame, else 0 */
    uint32_t coast_frames;  /* gentrack_coast_frames(cfg) */
    uint32_t reid_frames;   /* reid_s at frame_rate: frames a lost track waits for re-identification */
    float steps;            /* nominal frames this step advanced (1 at the nominal rate) */
} gentrack_update_ctx;

/* Recovery trust zeta of eq.7: sign(rho_re - f_g + Delta_e) with strong
 * neighbours, 1 otherwise (sign(0) = 0). */
float gentrack_recovery_trust(const gentrack_config *cfg, int has_strong_neighbour, float f_g, float delta_e);

/* exp(x) for x <= 0 without the platform's libm: the same float on every
 * platform (1 for x >= 0, 0 below -87 and for NaN). Within 2 ulp of exp. */
float gentrack_exp_neg(float x);

/* Delta_t of eq.7 for l consecutive unmatched frames. */
float gentrack_weak_delta(const gentrack_config *cfg, float l, float f_g, float delta_e);

/* Delta_e: entrance_penalty when (u, v) lies in a configured entrance area. */
float gentrack_entrance_penalty(const gentrack_config *cfg, float u, float v);

/* Unmatched frames after which a weak track is removed: max_coast_s at
 * frame_rate, rounded up, at least 1. */
uint32_t gentrack_coast_frames(const gentrack_config *cfg);

/* eq.7's d_max in frames: weak_max_age_s at frame_rate, at least 1. */
uint32_t gentrack_weak_age_frames(const gentrack_config *cfg);

/* A confirmed weak track is reported while it has coasted at most this many
 * frames: report_coast_s at frame_rate, rounded down (0: never by time). */
uint32_t gentrack_report_frames(const gentrack_config *cfg);

/* Frames a track lost past max_coast_s waits for re-identification: reid_s
 * at frame_rate, rounded down. */
uint32_t gentrack_reid_frames(const gentrack_config *cfg);

/* Median of n floats (sorted in place; n >= 1). */
float gentrack_median(float *x, uint32_t n);

/* Applies the whole update; births come last so new tracks append in id
 * order. Events go to ctx->events. */
void gentrack_update_tracks(gentrack_update_ctx *ctx);

/* Removes the live track with this id at once (the others keep their
 * order); 1, or 0 when there is none. c needs cfg, tr, remove, events
 * (event_cap 0 is fine) and ctr. Linear in the live tracks. */
int gentrack_update_remove(gentrack_update_ctx *c, uint32_t id);

/* Starts a confirmed, strong track at box b (another sensor's box): its id,
 * or 0 when max_targets tracks live or no id is left (counted in c->ctr). */
uint32_t gentrack_update_start(gentrack_update_ctx *c, const gentrack_box *b, float conf, int32_t cls);

/* The newest min(cap, kept) history boxes of track id, oldest first, top-left
 * form, into out; *n gets the count. 1, or 0 (and *n = 0) when there is no
 * such track. */
int gentrack_update_history(const gentrack_tracks *tr, uint32_t H, uint32_t id, gentrack_rect *out, uint32_t cap,
                            uint32_t *n);

#endif
