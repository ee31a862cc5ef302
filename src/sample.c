#include "sample.h"

void gentrack_motion_bounds_of(const gentrack_config *cfg, const gentrack_box *b,
                               gentrack_motion_bounds *out)
{
    const float size[4] = {b->w, b->h, b->w, b->h};
    int k;
    for (k = 0; k < 4; k++) {
        out->ux[k] = cfg->umax_x * size[k];
        out->uv[k] = cfg->umax_v * size[k];
        out->vmax[k] = cfg->vmax * size[k];
    }
}

void gentrack_clamp_velocity(float v[4], const gentrack_motion_bounds *mb)
{
    int k;
    for (k = 0; k < 4; k++) {
        if (!(v[k] <= mb->vmax[k]))
            v[k] = v[k] != v[k] ? 0.0f : mb->vmax[k]; /* NaN -> 0 */
        if (v[k] < -mb->vmax[k])
            v[k] = -mb->vmax[k];
    }
}

void gentrack_sample_particles(const gentrack_config *cfg, gentrack_rng *rng, const gentrack_box *x,
                               const float v[4], gentrack_particles *p, uint32_t t, float spread)
{
    const uint32_t S = p->per_target;
    const float base[4] = {x->u, x->v, x->w, x->h};
    const float gx = cfg->lambda_x * cfg->eps_x;
    gentrack_motion_bounds mb;
    uint32_t s;
    int k;

    gentrack_motion_bounds_of(cfg, x, &mb);
    for (k = 0; k < 4; k++) {
        mb.ux[k] *= spread;
        mb.uv[k] *= spread;
    }
    for (s = 0; s < S; s++) {
        const uint32_t i = t * S + s;
        float vs[4];
        for (k = 0; k < 4; k++)
            vs[k] = v[k] + cfg->eps_v * gentrack_rng_symmetric(rng, mb.uv[k]);
        gentrack_clamp_velocity(vs, &mb);
        for (k = 0; k < 4; k++) {
            float xs = base[k] + cfg->lambda_v * vs[k] + gx * gentrack_rng_symmetric(rng, mb.ux[k]);
            if (k >= 2 && xs < GENTRACK_MIN_SIDE)
                xs = GENTRACK_MIN_SIDE;
            p->x[k][i] = xs;
            p->bx[k][i] = xs;
            p->prev_x[k][i] = xs;
            p->vx[k][i] = 0.0f;
        }
    }
}
