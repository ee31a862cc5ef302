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

#endif
