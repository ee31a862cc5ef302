/* Velocity regression over a track's past states (end of section 2.1). */
#ifndef GENTRACK_VELOCITY_H
#define GENTRACK_VELOCITY_H

#include "gentrack/gentrack.h"
#include "state.h"

/* Appends box as the newest of track t's H history entries (a ring). */
void gentrack_history_push(gentrack_tracks *tr, uint32_t t, uint32_t H, const gentrack_box *box);

/*
 * Least-squares slope of (u, v, w, h) against frame index over the newest
 * min(F, entries) states of track t, written to v[4] (pixels per frame);
 * zeros with fewer than two entries.
 */
void gentrack_velocity_regress(const gentrack_tracks *tr, uint32_t t, uint32_t H, uint32_t F, float v[4]);

/*
 * GENTRACK_VELOCITY_FILTER: one constant-velocity alpha-beta filter step for
 * a track matched to detection z (the steady state of a Kalman filter on the
 * centre, with the size smoothed and no size velocity). pred is the track's
 * prediction for this frame (its box carried by its velocity), prev its box
 * before this frame, steps the nominal frames since its last match (the
 * time that passed, 1 at the nominal rate without misses) and hits its
 * matches so far (1 for a track born on the previous match).
 *   second match (hits == 1): box = z, centre velocity = (z - prev) / steps;
 *   later:  r = z - pred, box = pred + alpha r (centre and size),
 *           centre velocity += beta r / steps.
 * alpha = filter_gain_x, beta = filter_gain_v. The size velocity is zero.
 */
void gentrack_velocity_filter(const gentrack_config *cfg, const gentrack_box *prev, const gentrack_box *pred,
                              const gentrack_box *z, uint32_t hits, float steps, gentrack_box *box, float v[4]);

#endif
