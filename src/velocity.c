#include "velocity.h"

void gentrack_velocity_filter(const gentrack_config *cfg, const gentrack_box *prev, const gentrack_box *pred,
                              const gentrack_box *z, uint32_t hits, float steps, gentrack_box *box, float v[4])
{
    if (hits <= 1u) {
        *box = *z;
        v[0] = (z->u - prev->u) / steps;
        v[1] = (z->v - prev->v) / steps;
    } else {
        const float a = cfg->filter_gain_x, b = cfg->filter_gain_v;
        const float ru = z->u - pred->u, rv = z->v - pred->v;
        box->u = pred->u + a * ru;
        box->v = pred->v + a * rv;
        box->w = pred->w + a * (z->w - pred->w);
        box->h = pred->h + a * (z->h - pred->h);
        v[0] += b * ru / steps;
        v[1] += b * rv / steps;
    }
    v[2] = 0.0f;
    v[3] = 0.0f;
}

void gentrack_history_push(gentrack_tracks *tr, uint32_t t, uint32_t H, const gentrack_box *box)
{
    uint32_t head = tr->hist_len[t] == 0 ? 0 : (tr->hist_head[t] + 1u) % H;
    tr->hist[(size_t)t * H + head] = *box;
    tr->hist_head[t] = head;
    if (tr->hist_len[t] < H)
        tr->hist_len[t]++;
}

void gentrack_velocity_regress(const gentrack_tracks *tr, uint32_t t, uint32_t H, uint32_t F, float v[4])
{
    const uint32_t n = tr->hist_len[t] < F ? tr->hist_len[t] : F;
    const gentrack_box *h = &tr->hist[(size_t)t * H];
    float mean[4] = {0, 0, 0, 0}, sxy[4] = {0, 0, 0, 0}, sxx = 0.0f, tm;
    uint32_t k, idx;
    int c;

    for (c = 0; c < 4; c++)
        v[c] = 0.0f;
    if (n < 2)
        return;
    /* x = 0 for the oldest used entry .. n-1 for the newest; values are
     * taken relative to the newest box so float keeps its precision far
     * from the image origin */
    idx = (tr->hist_head[t] + H - (n - 1u)) % H;
    tm = 0.5f * (float)(n - 1u);
    for (k = 0; k < n; k++) {
        const gentrack_box *b = &h[(idx + k) % H];
        const gentrack_box *z = &h[tr->hist_head[t]];
        const float y[4] = {b->u - z->u, b->v - z->v, b->w - z->w, b->h - z->h};
        for (c = 0; c < 4; c++)
            mean[c] += y[c];
    }
    for (c = 0; c < 4; c++)
        mean[c] /= (float)n;
    for (k = 0; k < n; k++) {
        const gentrack_box *b = &h[(idx + k) % H];
        const gentrack_box *z = &h[tr->hist_head[t]];
        const float y[4] = {b->u - z->u, b->v - z->v, b->w - z->w, b->h - z->h};
        const float dx = (float)k - tm;
        sxx += dx * dx;
        for (c = 0; c < 4; c++)
            sxy[c] += dx * (y[c] - mean[c]);
    }
    for (c = 0; c < 4; c++)
        v[c] = sxy[c] / sxx;
}
