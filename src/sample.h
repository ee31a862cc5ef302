/* Particle sampling by the random motion model (eq.1). */
#ifndef GENTRACK_SAMPLE_H
#define GENTRACK_SAMPLE_H

#include "gentrack/gentrack.h"
#include "prng.h"
#include "state.h"

/* Smallest box side a particle or weak track may shrink to, pixels. */
#define GENTRACK_MIN_SIDE 1.0f

/* Particles are processed in chunks of this many (the default S): the random
 * draws and per-particle terms of one chunk live on the stack. */
#define GENTRACK_PARTICLE_CHUNK 16u

/* Per-component bounds derived from a box's size: U_X^max, U_V^max, V^max. */
typedef struct gentrack_motion_bounds {
    float ux[4];    /* U_X^max = umax_x * (w, h, w, h) */
    float uv[4];    /* U_V^max = umax_v * (w, h, w, h) */
    float max_speed[4]; /* V^max per frame = max_speed / frame_rate * (w, h, w, h) */
} gentrack_motion_bounds;

void gentrack_motion_bounds_of(const gentrack_config *cfg, const gentrack_box *b,
                               gentrack_motion_bounds *out);

/* Clamps each velocity component to (-V^max, V^max) (eq.1 constraint). */
void gentrack_clamp_velocity(float v[4], const gentrack_motion_bounds *mb);

/*
 * eq.1 for track t: S particles around its previous state X with velocity V:
 *   V_s = clamp(V + eps_v * U_V),          U_V in (-U_V^max, U_V^max)
 *   X_s = X + lambda_v * V_s + lambda_x * eps_x * U_X,  U_X in (-U_X^max, U_X^max)
 * with both U^max scaled by spread (>= 1: 1 + coast_spread * seconds coasted,
 * so the particles of a coasting track cover its growing uncertainty).
 * Sizes are kept >= GENTRACK_MIN_SIDE. Writes positions only: the swarm
 * state starts in gentrack_pso_init.
 * U_V and U_X are draws of gentrack_lanes_symmetric scaled by their bounds
 * (|U| <= U^max: the product may round onto the bound). Constant time per
 * particle; eight lane draws per particle.
 */
void gentrack_sample_particles(const gentrack_config *cfg, gentrack_lanes *rng, const gentrack_box *x,
                               const float v[4], gentrack_particles *p, uint32_t t, float spread);

/* The same for a step of `steps` nominal frames (dt * frame_rate): the
 * velocity V, its bound V^max and its noise U_V^max are scaled by steps (a
 * velocity is per nominal frame); steps = 1 is gentrack_sample_particles. */
void gentrack_sample_particles_steps(const gentrack_config *cfg, gentrack_lanes *rng, const gentrack_box *x,
                                     const float v[4], gentrack_particles *p, uint32_t t, float spread, float steps);

#endif
