#include "camera.h"

#include <math.h>

#include "sample.h"

/* Jacobian j (row-major 2x2) of c at (x, y) and the mapped point; 0 when the
 * point is on or past a homography's horizon. */
static int map_point(const gentrack_camera_motion *c, float x, float y, float *ox, float *oy, float j[4])
{
    const float *m = c->m;
    if (c->kind == GENTRACK_CAMERA_AFFINE) {
        *ox = m[0] * x + m[1] * y + m[2];
        *oy = m[3] * x + m[4] * y + m[5];
        j[0] = m[0];
        j[1] = m[1];
        j[2] = m[3];
        j[3] = m[4];
    } else {
        const float w = m[6] * x + m[7] * y + m[8];
        float px, py;
        if (!(w > 0.0f))
            return 0;
        px = (m[0] * x + m[1] * y + m[2]) / w;
        py = (m[3] * x + m[4] * y + m[5]) / w;
        j[0] = (m[0] - px * m[6]) / w;
        j[1] = (m[1] - px * m[7]) / w;
        j[2] = (m[3] - py * m[6]) / w;
        j[3] = (m[4] - py * m[7]) / w;
        *ox = px;
        *oy = py;
    }
    return isfinite(*ox) && isfinite(*oy) && isfinite(j[0]) && isfinite(j[1]) && isfinite(j[2]) &&
           isfinite(j[3]);
}

int gentrack_camera_valid(const gentrack_camera_motion *c, float cx, float cy)
{
    float x, y, j[4];
    uint32_t i, n;
    if (c == NULL)
        return 0;
    if (c->kind == GENTRACK_CAMERA_NONE)
        return 1;
    if (c->kind != GENTRACK_CAMERA_AFFINE && c->kind != GENTRACK_CAMERA_HOMOGRAPHY)
        return 0;
    n = c->kind == GENTRACK_CAMERA_AFFINE ? 6u : 9u;
    for (i = 0; i < n; i++)
        if (!isfinite(c->m[i]) || fabsf(c->m[i]) > 1e12f)
            return 0;
    if (!map_point(c, cx, cy, &x, &y, j))
        return 0;
    return j[0] * j[3] - j[1] * j[2] > 1e-6f;
}

int gentrack_camera_map_box(const gentrack_camera_motion *c, gentrack_box *b, float v[4])
{
    float u, w, j[4], sx, sy, nw, nh;
    if (c->kind == GENTRACK_CAMERA_NONE)
        return 1;
    if (!map_point(c, b->u, b->v, &u, &w, j))
        return 0;
    /* the lengths of the image axes under the map: a rotation keeps them,
     * a zoom scales both */
    sx = sqrtf(j[0] * j[0] + j[2] * j[2]);
    sy = sqrtf(j[1] * j[1] + j[3] * j[3]);
    nw = b->w * sx;
    nh = b->h * sy;
    if (!isfinite(nw) || !isfinite(nh) || !(nw <= GENTRACK_MAX_BOX_SIDE) || !(nh <= GENTRACK_MAX_BOX_SIDE))
        return 0;
    if (v != NULL) {
        const float vu = j[0] * v[0] + j[1] * v[1], vv = j[2] * v[0] + j[3] * v[1];
        if (!isfinite(vu) || !isfinite(vv))
            return 0;
        v[0] = vu;
        v[1] = vv;
        v[2] *= sx;
        v[3] *= sy;
    }
    b->u = u;
    b->v = w;
    b->w = nw < GENTRACK_MIN_SIDE ? GENTRACK_MIN_SIDE : nw;
    b->h = nh < GENTRACK_MIN_SIDE ? GENTRACK_MIN_SIDE : nh;
    return 1;
}

/* Maps track t's boxes into copies first, so a failure leaves it whole. */
static int map_track(const gentrack_camera_motion *c, gentrack_tracks *tr, uint32_t t, uint32_t H)
{
    gentrack_box box = tr->box[t], prev = tr->prev[t];
    float v[4];
    uint32_t k;
    for (k = 0; k < 4; k++)
        v[k] = tr->vel[4 * t + k];
    if (!gentrack_camera_map_box(c, &box, v) || !gentrack_camera_map_box(c, &prev, NULL))
        return 0;
    for (k = 0; k < tr->hist_len[t]; k++) {
        gentrack_box h = tr->hist[(size_t)t * H + k];
        if (!gentrack_camera_map_box(c, &h, NULL))
            return 0;
    }
    for (k = 0; k < tr->hist_len[t]; k++)
        (void)gentrack_camera_map_box(c, &tr->hist[(size_t)t * H + k], NULL);
    tr->box[t] = box;
    tr->prev[t] = prev;
    for (k = 0; k < 4; k++)
        tr->vel[4 * t + k] = v[k];
    return 1;
}

uint32_t gentrack_camera_apply(const gentrack_camera_motion *c, gentrack_tracks *tr, uint32_t history_len)
{
    uint32_t t, skipped = 0;
    if (c == NULL || c->kind == GENTRACK_CAMERA_NONE)
        return 0;
    for (t = 0; t < tr->n; t++)
        if (!map_track(c, tr, t, history_len))
            skipped++;
    return skipped;
}
