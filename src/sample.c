#include "sample.h"

#include <float.h>

void gentrack_motion_bounds_of(const gentrack_config *cfg, const gentrack_box *b,
                               gentrack_motion_bounds *out)
{
    const float size[4] = {b->w, b->h, b->w, b->h};
    int k;
    for (k = 0; k < 4; k++) {
        out->ux[k] = cfg->box_noise_bound * size[k];
        out->uv[k] = cfg->velocity_noise_bound * size[k];
        out->max_speed[k] = cfg->max_speed / cfg->frame_rate * size[k]; /* per second -> per frame */
    }
}

void gentrack_clamp_velocity(float v[4], const gentrack_motion_bounds *mb)
{
    int k;
    for (k = 0; k < 4; k++) {
        if (!(v[k] <= mb->max_speed[k]))
            v[k] = v[k] != v[k] ? 0.0f : mb->max_speed[k]; /* NaN -> 0 */
        if (v[k] < -mb->max_speed[k])
            v[k] = -mb->max_speed[k];
    }
}

/* eq.1 bounds of one component: velocity noise scale, velocity bound,
 * position noise scale and the floor (GENTRACK_MIN_SIDE for sizes). */
typedef struct component_bounds {
    float v, au, vm, ax, base, lo;
} component_bounds;

/* One component of m particles; rv and rx are the velocity and position
 * draws in (-1, 1). The loop vectorises. */
static void sample_component(float *restrict x, const float *restrict rv, const float *restrict rx, uint32_t m,
                             float lambda_v, const component_bounds *cb)
{
    const float vk = cb->v, au = cb->au, vm = cb->vm, ax = cb->ax, bk = cb->base, lo = cb->lo;
    uint32_t s;
    GENTRACK_VECTOR_LOOP
    for (s = 0; s < m; s++) {
        const float vr = vk + au * rv[s];
        const float vc = vr > vm ? vm : vr;
        const float vs = vc < -vm ? -vm : vc;
        const float xr = bk + lambda_v * vs + ax * rx[s];
        x[s] = xr < lo ? lo : xr;
    }
}

/* Sampling one chunk of m <= GENTRACK_PARTICLE_CHUNK particles starting at
 * index i0; r holds 4m velocity draws then 4m position draws. */
static void sample_chunk(const gentrack_config *cfg, const float base[4], const float v[4],
                         const gentrack_motion_bounds *mb, const float *r, gentrack_particles *p, uint32_t i0,
                         uint32_t m)
{
    const float gx = cfg->noise_share * cfg->box_noise;
    uint32_t k;
    for (k = 0; k < 4; k++) {
        /* a NaN track velocity counts as 0, as in gentrack_clamp_velocity */
        const component_bounds cb = {v[k] == v[k] ? v[k] : 0.0f, cfg->velocity_noise * mb->uv[k], mb->max_speed[k],
                                     gx * mb->ux[k], base[k], k >= 2 ? GENTRACK_MIN_SIDE : -FLT_MAX};
        sample_component(p->x[k] + i0, r + k * m, r + (4u + k) * m, m, cfg->velocity_share, &cb);
    }
}

/* The body of gentrack_sample_particles for S particles per track. */
static inline void sample_particles_s(const gentrack_config *cfg, gentrack_lanes *rng, const gentrack_box *x,
                                      const float v_frame[4], gentrack_particles *p, uint32_t t, float spread,
                                      float steps, uint32_t S)
{
    const float base[4] = {x->u, x->v, x->w, x->h};
    const float v[4] = {v_frame[0] * steps, v_frame[1] * steps, v_frame[2] * steps, v_frame[3] * steps};
    float *r = p->chunk;
    gentrack_motion_bounds mb;
    uint32_t s;
    int k;

    gentrack_motion_bounds_of(cfg, x, &mb);
    for (k = 0; k < 4; k++) {
        mb.ux[k] *= spread;
        mb.uv[k] *= spread * steps; /* velocities over the step's nominal frames */
        mb.max_speed[k] *= steps;
    }
    for (s = 0; s < S; s += GENTRACK_PARTICLE_CHUNK) {
        const uint32_t m = S - s < GENTRACK_PARTICLE_CHUNK ? S - s : GENTRACK_PARTICLE_CHUNK;
        gentrack_lanes_symmetric(rng, r, 8u * m);
        sample_chunk(cfg, base, v, &mb, r, p, t * S + s, m);
    }
}

/* The body of gentrack_sample_particles (cloned: see GENTRACK_PARTICLE_KERNEL);
 * one chunk per track (the default) gets its own copy with the loop bounds
 * known to the compiler. */
GENTRACK_PARTICLE_KERNEL static void sample_particles_k(const gentrack_config *cfg, gentrack_lanes *rng,
                                                        const gentrack_box *x, const float v_frame[4],
                                                        gentrack_particles *p, uint32_t t, float spread, float steps)
{
    if (GENTRACK_CHUNK_COPY && p->per_target == GENTRACK_PARTICLE_CHUNK)
        sample_particles_s(cfg, rng, x, v_frame, p, t, spread, steps, GENTRACK_PARTICLE_CHUNK);
    else
        sample_particles_s(cfg, rng, x, v_frame, p, t, spread, steps, p->per_target);
}

void gentrack_sample_particles(const gentrack_config *cfg, gentrack_lanes *rng, const gentrack_box *x,
                               const float v[4], gentrack_particles *p, uint32_t t, float spread)
{
    sample_particles_k(cfg, rng, x, v, p, t, spread, 1.0f);
}

void gentrack_sample_particles_steps(const gentrack_config *cfg, gentrack_lanes *rng, const gentrack_box *x,
                                     const float v[4], gentrack_particles *p, uint32_t t, float spread, float steps)
{
    sample_particles_k(cfg, rng, x, v, p, t, spread, steps);
}
