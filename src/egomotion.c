#include "egomotion.h"

#include <math.h>
#include <string.h>

#include "geometry.h"
#include "sort.h"
/* The model x' = s x + tx, y' = s y + ty in coordinates relative to the
 * image centre (so the sums of squares stay far inside float precision). */
typedef struct ego_model {
    float s, tx, ty;
} ego_model;

/* What every pass needs. */
typedef struct ego_ctx {
    const gentrack_config *cfg;
    const gentrack_tracks *tr;
    const gentrack_dets *d;
    float steps;
    float cx, cy;   /* image centre; coordinates below are relative to it */
    int moving_only; /* only tracks matched twice or more (with a velocity) take part */
    const uint32_t *order; /* the detections that take part, by centre x (key, image coordinates) */
    const float *key;
    uint32_t n_order;
    float max_w;    /* the widest of them */
} ego_ctx;

/* A box as its four edges, x0 < x1 and y0 < y1, and which of them are
 * inside the image: an edge on the image's border is where the picture
 * ends, not where the person does, and does not follow the camera. */
typedef struct ego_edges {
    float e[4];     /* x0, y0, x1, y1 */
    uint8_t in[4];
} ego_edges;

/* One track-detection pair: the edges both boxes have inside the image
 * (at least one along each axis, else the pair takes no part). */
typedef struct ego_pair {
    const ego_edges *p, *q;
    uint8_t use[4];
} ego_pair;

/* One refinement pass: least-squares sums over the used edges of its pairs,
 * per axis (x edges, y edges): weight, sums of track and detection edges,
 * of their squares and products; their squared residual against no motion
 * (still); the residual of the pairs in box heights (r2); and the robust
 * loss of the model the pass used (see ego_loss_of). */
typedef struct ego_sums {
    float w[2], p[2], q[2], pp[2], pq[2];
    float still, r2, wr, loss;
    uint32_t n;
} ego_sums;

/* A track takes part when it was matched at most GENTRACK_EGO_MAX_LOST
 * nominal frames ago (its box is near where its person was) and, with
 * moving_only, twice or more (it has a velocity: a track born in the
 * previous step cannot tell a person who walks from a camera that moves). */
static int ego_takes_part(const gentrack_tracks *tr, uint32_t t, int moving_only)
{
    return tr->lost[t] <= GENTRACK_EGO_MAX_LOST && (!moving_only || tr->hits[t] >= 2u) &&
           gentrack_box_valid(&tr->box[t]);
}

static void ego_edges_of(const ego_ctx *c, const gentrack_box *b, ego_edges *out)
{
    const float u = b->u - c->cx, v = b->v - c->cy;
    out->e[0] = u - 0.5f * b->w;
    out->e[1] = v - 0.5f * b->h;
    out->e[2] = u + 0.5f * b->w;
    out->e[3] = v + 0.5f * b->h;
    out->in[0] = out->e[0] > GENTRACK_EGO_EDGE - c->cx;
    out->in[1] = out->e[1] > GENTRACK_EGO_EDGE - c->cy;
    out->in[2] = out->e[2] < c->cx - GENTRACK_EGO_EDGE;
    out->in[3] = out->e[3] < c->cy - GENTRACK_EGO_EDGE;
}

/* Track t's box carried by its velocity over the step (image coordinates);
 * 0 when the track takes no part. */
static int ego_prediction(const ego_ctx *c, uint32_t t, gentrack_box *b)
{
    const float *v = &c->tr->vel[4 * t];
    if (!ego_takes_part(c->tr, t, c->moving_only))
        return 0;
    *b = c->tr->box[t];
    b->u += v[0] * c->steps;
    b->v += v[1] * c->steps;
    b->w = b->w + v[2] * c->steps < 1.0f ? 1.0f : b->w + v[2] * c->steps;
    b->h = b->h + v[3] * c->steps < 1.0f ? 1.0f : b->h + v[3] * c->steps;
    return 1;
}

/* The same as edges. */
static int ego_track(const ego_ctx *c, uint32_t t, ego_edges *p)
{
    gentrack_box b;
    if (!ego_prediction(c, t, &b))
        return 0;
    ego_edges_of(c, &b, p);
    return 1;
}

/* Track t (edges p) and detection k may be one person: the class (unless
 * match_across_classes) and the heights (size_gate, after the model's scale
 * s). Tested before the detection's edges are computed. */
static int ego_may_pair(const ego_ctx *c, uint32_t t, uint32_t k, const ego_edges *p, float s)
{
    const float g = c->cfg->size_gate, h = c->d->box[k].h, ph = s * (p->e[3] - p->e[1]);
    if (!c->cfg->match_across_classes && c->tr->cls[t] != c->d->cls[k])
        return 0;
    return !(g > 0.0f) || (h <= g * ph && ph <= g * h);
}

/* The pair of track edges p and detection edges q: the edges inside the
 * image in both; it takes part with one such edge along each axis. */
static int ego_pair_of(const ego_edges *p, const ego_edges *q, ego_pair *out)
{
    uint32_t i;
    out->p = p;
    out->q = q;
    for (i = 0; i < 4; i++)
        out->use[i] = p->in[i] && q->in[i];
    return (out->use[0] || out->use[2]) && (out->use[1] || out->use[3]);
}

/* The pair's residual under model m along axis a (0: x, 1: y): the mean over
 * its used edges of detection minus mapped track. */
static float ego_residual(const ego_pair *pr, const ego_model *m, uint32_t a)
{
    const float t = a ? m->ty : m->tx;
    float sum = 0.0f;
    uint32_t i, n = 0;
    for (i = a; i < 4; i += 2)
        if (pr->use[i]) {
            sum += pr->q->e[i] - (m->s * pr->p->e[i] + t);
            n++;
        }
    return sum / (float)n;
}

/* One track's share of a model's robust loss: its nearest detection's
 * squared residual in box heights (dd / h^2), at most
 * GENTRACK_EGO_TOLERANCE^2, which is also what a track with no detection
 * there pays (a truncated quadratic: outliers cost the same however far). */
static float ego_loss_of(float dd, float h)
{
    const float tau2 = GENTRACK_EGO_TOLERANCE * GENTRACK_EGO_TOLERANCE, e = dd / (h * h);
    return e < tau2 ? e : tau2;
}

/* Adds pair pr (weight w) to the sums, edge by edge. */
static void ego_add(ego_sums *z, const ego_pair *pr, float w)
{
    uint32_t i;
    for (i = 0; i < 4; i++)
        if (pr->use[i]) {
            const float p = pr->p->e[i], q = pr->q->e[i];
            const uint32_t a = i & 1u;
            z->w[a] += w;
            z->p[a] += w * p;
            z->q[a] += w * q;
            z->pp[a] += w * p * p;
            z->pq[a] += w * p * q;
            z->still += w * (q - p) * (q - p);
        }
}

/* Pair pr's residual under m votes, with the detection's confidence, in the
 * GENTRACK_EGO_BINS^2 histogram over shifts in (-R, R)^2. */
static void ego_vote(float *bins, float R, float dx, float dy, float conf)
{
    const uint32_t B = GENTRACK_EGO_BINS;
    const float bin = 2.0f * R / (float)B;
    uint32_t ix, iy;
    if (!(fabsf(dx) < R && fabsf(dy) < R))
        return;
    ix = (uint32_t)((dx + R) / bin);
    iy = (uint32_t)((dy + R) / bin);
    bins[(iy < B ? iy : B - 1u) * B + (ix < B ? ix : B - 1u)] += conf;
}

/* The centre of the histogram's best 2 x 2 window of bins: of equals, the
 * one nearest no motion, then the first in row order. */
static void ego_mode(const float *bins, float R, float *gx, float *gy)
{
    const uint32_t B = GENTRACK_EGO_BINS;
    float best = -1.0f;
    uint32_t ix, iy, bx = 0, by = 0, bd = 0;
    for (iy = 0; iy + 1u < B; iy++)
        for (ix = 0; ix + 1u < B; ix++) {
            const float *r = &bins[iy * B + ix];
            const float sum = (r[0] + r[1]) + (r[B] + r[B + 1u]);
            /* windows are named by their lower bin; B / 2 - 1 and B / 2 hold
             * no motion (B odd: its bin is B / 2) */
            const uint32_t ox = ix + 1u > B / 2u ? ix + 1u - B / 2u : B / 2u - ix;
            const uint32_t oy = iy + 1u > B / 2u ? iy + 1u - B / 2u : B / 2u - iy;
            if (sum > best || (sum == best && ox + oy < bd)) {
                best = sum;
                bx = ix;
                by = iy;
                bd = ox + oy;
            }
        }
    *gx = -R + (float)(bx + 1u) * 2.0f * R / (float)B;
    *gy = -R + (float)(by + 1u) * 2.0f * R / (float)B;
}

/* The detections that take part (confidence at least
 * GENTRACK_EGO_MIN_CONFIDENCE) in order[], sorted by their centre's x in
 * key[] (both scratch of the detections' count), so a pass visits only
 * those near each track. */
static void ego_sort_detections(ego_ctx *c, uint32_t *order, float *key)
{
    uint32_t k, n = 0;
    c->max_w = 0.0f;
    for (k = 0; k < c->d->n; k++) {
        if (!(c->d->conf[k] >= GENTRACK_EGO_MIN_CONFIDENCE))
            continue;
        order[n++] = k;
        key[k] = c->d->box[k].u;
        if (c->d->box[k].w > c->max_w)
            c->max_w = c->d->box[k].w;
    }
    gentrack_sort_by_key(order, n, key);
    c->order = order;
    c->key = key;
    c->n_order = n;
}

/* The first place in the sorted detections whose centre x is at least x. */
static uint32_t ego_first_at(const ego_ctx *c, float x)
{
    uint32_t lo = 0, hi = c->n_order;
    while (lo < hi) {
        const uint32_t mid = lo + (hi - lo) / 2u;
        if (c->key[c->order[mid]] < x)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return lo;
}

/* Whether half the n tracks that take part have a detection of their class
 * whose centre lies within camera_min_shift of their height of where
 * they are, along both axes: then there is no motion to estimate (a camera
 * that moved that far would have taken them away from theirs). The cheap
 * test of a still frame, before anything is sorted; it stops as soon as the
 * answer is known. */
static int ego_mostly_still(const ego_ctx *c, uint32_t n)
{
    uint32_t t, k, close = 0, seen = 0;
    /* half are close, or too few are left to make half: the answer is known */
    for (t = 0; t < c->tr->n && 2u * close < n && 2u * (close + n - seen) >= n; t++) {
        gentrack_box p;
        float lim;
        if (!ego_prediction(c, t, &p))
            continue;
        seen++;
        lim = c->cfg->camera_min_shift * p.h;
        for (k = 0; k < c->d->n; k++) {
            if (fabsf(c->d->box[k].u - p.u) <= lim && fabsf(c->d->box[k].v - p.v) <= lim &&
                c->d->conf[k] >= GENTRACK_EGO_MIN_CONFIDENCE &&
                (c->cfg->match_across_classes || c->tr->cls[t] == c->d->cls[k])) {
                close++;
                break;
            }
        }
    }
    return 2u * close >= n;
}

/* Whether detection k's sorted key (its centre x) lies in the window a pass
 * over a track predicted at pu (relative to the image centre) scans for
 * win: the bounds of ego_pass's loop, for a window narrower than the loop's. */
static int ego_in_window(const ego_ctx *c, uint32_t k, float pu, float win)
{
    const float key = c->key[k];
    return !(key < pu + c->cx - win - c->max_w) && key <= pu + c->cx + win + c->max_w;
}

/* Whether detection k's centre can be within win of a track predicted at
 * (pu, pv): along both axes within win plus the detection's own size. */
static int ego_within(const ego_ctx *c, uint32_t k, float pu, float pv, float win)
{
    return fabsf(c->d->box[k].u - c->cx - pu) <= win + c->d->box[k].w &&
           fabsf(c->d->box[k].v - c->cy - pv) <= win + c->d->box[k].h;
}

/* One pass over the tracks that take part and the detections near where
 * model m puts them: each track takes its nearest detection within tol
 * pixels plus frac of its height, and the pair goes into the sums, weighted
 * by the detection's confidence; every track adds its share of m's robust
 * loss. With bins (the first pass, m no motion), every pair within R also
 * votes (step 1), in the same scan. */
static void ego_pass(const ego_ctx *c, const ego_model *m, float tol, float frac, float *bins, float R,
                     ego_sums *z)
{
    uint32_t t, k, i;
    memset(z, 0, sizeof(*z));
    for (t = 0; t < c->tr->n; t++) {
        ego_edges p, q;
        ego_pair pr;
        float lim, win, h, pu, pv, bd = FLT_MAX;
        int32_t bk = -1;
        if (!ego_track(c, t, &p))
            continue;
        h = m->s * (p.e[3] - p.e[1]);
        lim = tol + frac * h;
        win = bins && R > lim ? R : lim;
        pu = m->s * 0.5f * (p.e[0] + p.e[2]) + m->tx;
        pv = m->s * 0.5f * (p.e[1] + p.e[3]) + m->ty;
        /* the detections whose centre x can be within win + their width */
        for (i = ego_first_at(c, pu + c->cx - win - c->max_w);
             i < c->n_order && c->key[c->order[i]] <= pu + c->cx + win + c->max_w; i++) {
            float dx, dy, dd;
            int votes, near;
            k = c->order[i];
            /* the loop's bounds are those of the wider window */
            votes = bins && (win == R || ego_in_window(c, k, pu, R)) && ego_within(c, k, pu, pv, R);
            near = (win == lim || ego_in_window(c, k, pu, lim)) && ego_within(c, k, pu, pv, lim);
            if (!(votes || near) || !ego_may_pair(c, t, k, &p, m->s))
                continue;
            ego_edges_of(c, &c->d->box[k], &q);
            if (!ego_pair_of(&p, &q, &pr))
                continue;
            dx = ego_residual(&pr, m, 0);
            dy = ego_residual(&pr, m, 1);
            if (votes)
                ego_vote(bins, R, dx, dy, c->d->conf[k]);
            dd = dx * dx + dy * dy;
            if (near && dd <= lim * lim && dd < bd) {
                bk = (int32_t)k;
                bd = dd;
            }
        }
        z->loss += ego_loss_of(bd, h);
        if (bk >= 0) {
            /* the pair again (its edges were the loop's) */
            const float w = c->d->conf[bk] > 0.0f ? c->d->conf[bk] : 0.0f;
            ego_edges_of(c, &c->d->box[bk], &q);
            (void)ego_pair_of(&p, &q, &pr);
            ego_add(z, &pr, w);
            z->r2 += w * bd / (h * h);
            z->wr += w;
            z->n++;
        }
    }
}

/* The spread of the track edges the scale rests on, and their product with
 * the detection edges, both about each axis's means. */
static void ego_moments(const ego_sums *z, float *sxx, float *sxy)
{
    uint32_t a;
    *sxx = 0.0f;
    *sxy = 0.0f;
    for (a = 0; a < 2; a++) {
        *sxx += z->pp[a] - z->p[a] * z->p[a] / z->w[a];
        *sxy += z->pq[a] - z->p[a] * z->q[a] / z->w[a];
    }
}

/* The least-squares shift and scale of the sums (the scale 1 when
 * fixed_scale); 0 when they hold no weight along an axis. */
static int ego_fit(const ego_sums *z, int fixed_scale, ego_model *m)
{
    float sxx, sxy;
    if (!(z->w[0] > 0.0f) || !(z->w[1] > 0.0f))
        return 0;
    ego_moments(z, &sxx, &sxy);
    m->s = sxx > 0.0f && !fixed_scale ? sxy / sxx : 1.0f;
    m->tx = (z->q[0] - m->s * z->p[0]) / z->w[0];
    m->ty = (z->q[1] - m->s * z->p[1]) / z->w[1];
    return isfinite(m->s) && isfinite(m->tx) && isfinite(m->ty);
}

/* The gain a model must show over n tracks: GENTRACK_EGO_GAIN, raised for
 * few tracks (n / (n - 2), n >= 3), where a shift fits by chance what their
 * own motion does. */
static float ego_gain(uint32_t n)
{
    return GENTRACK_EGO_GAIN * (float)n / (float)(n - 2u);
}

/* Whether the scale earns its place: it divides the squared residual the
 * shift alone leaves on the pairs by at least ego_gain(pairs). By least
 * squares on the same edges, still - shift = sum over the axes of
 * w |mean shift|^2, and shift - fit = sxx (s - 1)^2 (the shifts optimal for
 * each scale). */
static int ego_scale_earns(const ego_sums *z, const ego_model *m)
{
    float sxx, sxy, shift_left = z->still, scale_gain, fit_left;
    uint32_t a;
    ego_moments(z, &sxx, &sxy);
    for (a = 0; a < 2; a++) {
        const float d = (z->q[a] - z->p[a]) / z->w[a];
        shift_left -= z->w[a] * d * d;
    }
    scale_gain = sxx > 0.0f ? sxx * (m->s - 1.0f) * (m->s - 1.0f) : 0.0f;
    fit_left = shift_left - scale_gain;
    return scale_gain > 0.0f && shift_left >= ego_gain(z->n) * (fit_left > 0.0f ? fit_left : 0.0f);
}

/* Whether model m moves the pairs' edges by at least min_shift pixels, root
 * mean square: a smaller estimate is within what people's own motion and
 * the detections' noise make of a still camera, and a track a few pixels off
 * still finds its detection. Per axis the mean square of (s - 1) e + t over
 * the edges e is (s - 1)^2 <e^2> + 2 (s - 1) t <e> + t^2. */
static int ego_moves_enough(const ego_sums *z, const ego_model *m, float min_shift)
{
    const float ds = m->s - 1.0f, t[2] = {m->tx, m->ty};
    float ms = 0.0f;
    uint32_t a;
    for (a = 0; a < 2; a++)
        ms += (ds * ds * z->pp[a] + 2.0f * ds * t[a] * z->p[a]) / z->w[a] + t[a] * t[a];
    return ms >= min_shift * min_shift;
}

void gentrack_egomotion_estimate(const gentrack_config *cfg, const gentrack_tracks *tr, const gentrack_dets *d,
                                 float steps, float *scratch, uint32_t *order, float *key,
                                 gentrack_camera_report *rep)
{
    ego_ctx c;
    ego_model m;
    ego_sums z;
    float hsum = 0.0f, R, still;
    uint32_t t, n = 0;

    memset(rep, 0, sizeof(*rep));
    rep->motion.kind = GENTRACK_CAMERA_NONE;
    rep->source = GENTRACK_CAMERA_FROM_NONE;
    c.cfg = cfg;
    c.tr = tr;
    c.d = d;
    c.steps = steps;
    c.cx = 0.5f * (float)cfg->image_width;
    c.cy = 0.5f * (float)cfg->image_height;
    /* the tracks with a velocity, or, when there are too few (a start, or
     * every track lost to a camera that moved more than association
     * bridges), every recent one, holding the estimate to a shift that large */
    for (c.moving_only = 1; c.moving_only >= 0 && n < GENTRACK_EGO_MIN_PAIRS; c.moving_only--) {
        hsum = 0.0f;
        n = 0;
        for (t = 0; t < tr->n; t++) {
            gentrack_box p;
            if (ego_prediction(&c, t, &p)) {
                hsum += p.h;
                n++;
            }
        }
    }
    c.moving_only = c.moving_only + 1;
    rep->tracks = n;
    R = n > 0 ? cfg->camera_search * hsum / (float)n : 0.0f;
    if (n < GENTRACK_EGO_MIN_PAIRS || d->n == 0 || !(R > 0.0f) || !isfinite(R))
        return;
    /* a still step ends here (ego_mostly_still); else the robust loss of no
     * motion and the vote (step 1) in one pass, then step 2 twice */
    if (ego_mostly_still(&c, n))
        return;
    ego_sort_detections(&c, order, key);
    m.s = 1.0f;
    m.tx = 0.0f;
    m.ty = 0.0f;
    memset(scratch, 0, (size_t)GENTRACK_EGO_BINS * GENTRACK_EGO_BINS * sizeof(float));
    ego_pass(&c, &m, 0.0f, GENTRACK_EGO_TOLERANCE, scratch, R, &z);
    still = z.loss;
    ego_mode(scratch, R, &m.tx, &m.ty);
    ego_pass(&c, &m, 3.0f * R / (float)GENTRACK_EGO_BINS, 0.0f, NULL, R, &z);
    if (!ego_fit(&z, 0, &m))
        return;
    ego_pass(&c, &m, 0.0f, GENTRACK_EGO_TOLERANCE, NULL, R, &z);
    if (!ego_fit(&z, 0, &m))
        return;
    rep->pairs = z.n;
    rep->residual = z.wr > 0.0f ? sqrtf(z.r2 / z.wr) : 0.0f;
    /* step 3: enough pairs, a model that divides the robust loss of no
     * motion by ego_gain (the loss of the model that chose the pairs: the
     * fit to them only lowers it), the scale only where it earns its place,
     * and a plausible one */
    if (z.n < GENTRACK_EGO_MIN_PAIRS || !(ego_gain(n) * z.loss <= still))
        return;
    if (!ego_scale_earns(&z, &m) && !ego_fit(&z, 1, &m))
        return;
    if (!(m.s >= GENTRACK_EGO_SCALE_MIN) || !(m.s <= GENTRACK_EGO_SCALE_MAX))
        return;
    if (!ego_moves_enough(&z, &m, (c.moving_only || cfg->camera_min_shift > GENTRACK_EGO_MIN_SHIFT_NEW ? cfg->camera_min_shift
                                                                                  : GENTRACK_EGO_MIN_SHIFT_NEW) * hsum / (float)n))
        return;
    /* back to image coordinates: x' - cx = s (x - cx) + tx */
    rep->motion.kind = GENTRACK_CAMERA_AFFINE;
    rep->motion.m[0] = m.s;
    rep->motion.m[1] = 0.0f;
    rep->motion.m[2] = m.tx + c.cx - m.s * c.cx;
    rep->motion.m[3] = 0.0f;
    rep->motion.m[4] = m.s;
    rep->motion.m[5] = m.ty + c.cy - m.s * c.cy;
    rep->source = GENTRACK_CAMERA_FROM_BOXES;
}
