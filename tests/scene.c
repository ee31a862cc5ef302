/* Seeded scene generator and ground-truth evaluator for the scenario tests
 * (see scene.h). Deterministic: same seed and calls, same output. */
#include "scene.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SCENE_PI 3.14159265358979323846

/* ---- PRNG: splitmix64 ----------------------------------------------------- */

typedef struct scene_rng {
    uint64_t s;
} scene_rng;

static uint64_t rng_next(scene_rng *r)
{
    uint64_t z = (r->s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* [0, 1) with 53 bits */
static double rng_unit(scene_rng *r)
{
    return (double)(rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

static double rng_range(scene_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * rng_unit(r);
}

/* standard normal (Box-Muller; always two draws) */
static double rng_gauss(scene_rng *r)
{
    const double u1 = 1.0 - rng_unit(r); /* (0, 1] */
    const double u2 = rng_unit(r);
    return sqrt(-2.0 * log(u1)) * cos(2.0 * SCENE_PI * u2);
}

static void rng_seed(scene_rng *r, uint64_t seed, uint64_t stream)
{
    r->s = seed ^ (stream * 0xd1b54a32d192ed03ull);
    (void)rng_next(r);
}

/* ---- scene -------------------------------------------------------------- */

void scene_params_default(scene_params *p)
{
    memset(p, 0, sizeof(*p));
    p->width = 640;
    p->height = 480;
    p->box_w = 40.0f;
    p->box_h = 100.0f;
    p->size_jitter = 0.15f;
    p->speed_min = 1.5f;
    p->speed_max = 4.0f;
    p->turn_max = 0.01f;
    p->turn_fraction = 0.5f;
    p->p_miss = 0.0f;
    p->fp_prob = 0.0f;
    p->fp_conf_lo = 0.05f;
    p->fp_conf_hi = 0.3f;
    p->conf_lo = 0.6f;
    p->conf_hi = 0.95f;
    p->noise_px = 2.0f;
    p->mutual_occlusion = 0.0f;
    p->shuffle = 1;
}

void scene_init(scene *sc, uint64_t seed, const scene_params *p)
{
    memset(sc, 0, sizeof(*sc));
    sc->seed = seed;
    sc->p = *p;
}

static void fill_desc(const scene *sc, uint32_t id, float desc[8])
{
    scene_rng r;
    int k;
    rng_seed(&r, sc->seed, 0x5eed0000u + id);
    for (k = 0; k < 8; k++)
        desc[k] = (float)rng_unit(&r);
    /* one dominant channel: distinct targets are clearly distinct */
    desc[id % 8u] += 2.0f;
}

static uint32_t add_target(scene *sc, const scene_target *t)
{
    scene_target *d;
    if (sc->n_targets >= SCENE_MAX_TARGETS)
        return 0;
    d = &sc->targets[sc->n_targets++];
    *d = *t;
    fill_desc(sc, sc->n_targets, d->desc);
    return sc->n_targets;
}

uint32_t scene_add(scene *sc, float cx, float cy, float vx, float vy, float turn, uint32_t first,
                   uint32_t last)
{
    scene_target t;
    memset(&t, 0, sizeof(t));
    t.x = cx;
    t.y = cy;
    t.vx = vx;
    t.vy = vy;
    t.turn = turn;
    t.w = sc->p.box_w;
    t.h = sc->p.box_h;
    t.first = first;
    t.last = last;
    t.drop_from = t.drop_to = 0;
    return add_target(sc, &t);
}

void scene_add_random(scene *sc, uint32_t n, float inside, uint32_t horizon)
{
    const scene_params *p = &sc->p;
    const double W = p->width, H = p->height;
    scene_rng r;
    uint32_t i;

    rng_seed(&r, sc->seed, 0xa11u + sc->n_targets);
    for (i = 0; i < n; i++) {
        scene_target t;
        const double scale = 1.0 + p->size_jitter * rng_range(&r, -1.0, 1.0);
        const double speed = rng_range(&r, p->speed_min, p->speed_max);
        const int turns = rng_unit(&r) < p->turn_fraction;
        const double turn = turns ? rng_range(&r, -p->turn_max, p->turn_max) : 0.0;
        const int in = rng_unit(&r) < inside;
        const uint32_t side = (uint32_t)(rng_next(&r) % 4u);
        const double a = rng_unit(&r), b = rng_unit(&r), c = rng_unit(&r);
        double heading;

        memset(&t, 0, sizeof(t));
        t.w = (float)(p->box_w * scale);
        t.h = (float)(p->box_h * scale);
        t.turn = (float)turn;
        t.last = SCENE_FOREVER;
        if (in || horizon == 0) {
            t.first = 0;
            t.x = (float)(t.w + a * (W - 2.0 * t.w));
            t.y = (float)(t.h * 0.5 + b * (H - t.h));
            heading = 2.0 * SCENE_PI * c;
        } else {
            /* on a border, heading inward within +-60 degrees of the normal */
            const double spread = (c - 0.5) * (2.0 * SCENE_PI / 3.0);
            t.first = (uint32_t)(rng_next(&r) % horizon);
            switch (side) {
            case 0: /* left */
                t.x = 0.5f;
                t.y = (float)(t.h * 0.5 + a * (H - t.h));
                heading = spread;
                break;
            case 1: /* right */
                t.x = (float)(W - 0.5);
                t.y = (float)(t.h * 0.5 + a * (H - t.h));
                heading = SCENE_PI + spread;
                break;
            case 2: /* top */
                t.x = (float)(t.w + a * (W - 2.0 * t.w));
                t.y = 0.5f;
                heading = 0.5 * SCENE_PI + spread;
                break;
            default: /* bottom */
                t.x = (float)(t.w + a * (W - 2.0 * t.w));
                t.y = (float)(H - 0.5);
                heading = -0.5 * SCENE_PI + spread;
                break;
            }
        }
        t.vx = (float)(speed * cos(heading));
        t.vy = (float)(speed * sin(heading));
        if (!add_target(sc, &t))
            return;
    }
}

int scene_add_occluder(scene *sc, float x, float y, float w, float h)
{
    gentrack_rect *o;
    if (sc->n_occluders >= SCENE_MAX_OCCLUDERS)
        return 0;
    o = &sc->occluders[sc->n_occluders++];
    o->x = x;
    o->y = y;
    o->w = w;
    o->h = h;
    return 1;
}

void scene_drop(scene *sc, uint32_t id, uint32_t from, uint32_t to)
{
    if (id == 0 || id > sc->n_targets)
        return;
    sc->targets[id - 1].drop_from = from;
    sc->targets[id - 1].drop_to = to;
}

/* centre of target t at frame f (f >= t->first) */
static void target_centre(const scene_target *t, uint32_t f, double *cx, double *cy)
{
    const double dt = (double)(f - t->first);
    const double vx = t->vx, vy = t->vy, w = t->turn;
    if (fabs(w) < 1e-12) {
        *cx = t->x + vx * dt;
        *cy = t->y + vy * dt;
    } else {
        const double s = sqrt(vx * vx + vy * vy), th = atan2(vy, vx);
        *cx = t->x + s / w * (sin(th + w * dt) - sin(th));
        *cy = t->y - s / w * (cos(th + w * dt) - cos(th));
    }
}

int scene_box(const scene *sc, uint32_t id, uint32_t frame, gentrack_rect *out)
{
    const scene_target *t;
    double cx, cy;
    if (id == 0 || id > sc->n_targets)
        return 0;
    t = &sc->targets[id - 1];
    if (frame < t->first)
        return 0;
    target_centre(t, frame, &cx, &cy);
    out->x = (float)(cx - 0.5 * t->w);
    out->y = (float)(cy - 0.5 * t->h);
    out->w = t->w;
    out->h = t->h;
    return 1;
}

double scene_iou(float ax, float ay, float aw, float ah, float bx, float by, float bw, float bh)
{
    const double x0 = ax > bx ? ax : bx, y0 = ay > by ? ay : by;
    const double x1 = (double)ax + aw < (double)bx + bw ? (double)ax + aw : (double)bx + bw;
    const double y1 = (double)ay + ah < (double)by + bh ? (double)ay + ah : (double)by + bh;
    double inter, uni;
    if (!(aw > 0.0f) || !(ah > 0.0f) || !(bw > 0.0f) || !(bh > 0.0f))
        return 0.0;
    if (!(x1 > x0) || !(y1 > y0))
        return 0.0;
    inter = (x1 - x0) * (y1 - y0);
    uni = (double)aw * ah + (double)bw * bh - inter;
    return uni > 0.0 ? inter / uni : 0.0;
}

static int in_rect(const gentrack_rect *r, double x, double y)
{
    return x >= r->x && x < (double)r->x + r->w && y >= r->y && y < (double)r->y + r->h;
}

void scene_frame(const scene *sc, uint32_t frame, gentrack_detection *dets, uint32_t *n_dets,
                 scene_truth *truth, uint32_t *n_truth)
{
    const scene_params *p = &sc->p;
    const double W = p->width, H = p->height;
    scene_truth tr[SCENE_MAX_TARGETS];
    gentrack_detection out[SCENE_MAX_DETS];
    int32_t perm[SCENE_MAX_DETS];
    uint32_t n = 0, nt = 0, i, j;
    scene_rng r;

    rng_seed(&r, sc->seed, 0xf00000000ull + frame);
    /* who is in the image */
    for (i = 0; i < sc->n_targets; i++) {
        const scene_target *t = &sc->targets[i];
        double cx, cy;
        if (frame < t->first || frame > t->last)
            continue;
        target_centre(t, frame, &cx, &cy);
        if (!(cx >= 0.0 && cx < W && cy >= 0.0 && cy < H))
            continue;
        memset(&tr[nt], 0, sizeof(tr[nt]));
        tr[nt].id = i + 1u;
        tr[nt].x = (float)(cx - 0.5 * t->w);
        tr[nt].y = (float)(cy - 0.5 * t->h);
        tr[nt].w = t->w;
        tr[nt].h = t->h;
        tr[nt].det = -1;
        for (j = 0; j < sc->n_occluders; j++)
            if (in_rect(&sc->occluders[j], cx, cy))
                tr[nt].occluded = 1;
        if (frame >= t->drop_from && frame < t->drop_to)
            tr[nt].occluded = 1;
        nt++;
    }
    if (p->mutual_occlusion > 0.0f) {
        for (i = 0; i < nt; i++) {
            const double bi = (double)tr[i].y + tr[i].h;
            for (j = 0; j < nt; j++) {
                const double bj = (double)tr[j].y + tr[j].h;
                if (j == i || !(bj > bi || (bj == bi && j < i)))
                    continue;
                if (scene_iou(tr[i].x, tr[i].y, tr[i].w, tr[i].h, tr[j].x, tr[j].y, tr[j].w, tr[j].h) >
                    p->mutual_occlusion)
                    tr[i].occluded = 1;
            }
        }
    }
    /* Detections. Every target slot of the scene draws the same numbers
     * whether or not it is visible, so changing one target (a drop window)
     * does not change the noise of the others. */
    j = 0;
    for (i = 0; i < sc->n_targets; i++) {
        const scene_target *t = &sc->targets[i];
        const double u_miss = rng_unit(&r), conf = rng_range(&r, p->conf_lo, p->conf_hi);
        const double nx = rng_gauss(&r), ny = rng_gauss(&r), nw = rng_gauss(&r), nh = rng_gauss(&r);
        const double u_fp = rng_unit(&r), fx = rng_unit(&r), fy = rng_unit(&r);
        const double fs = rng_range(&r, 0.7, 1.3), fc = rng_range(&r, p->fp_conf_lo, p->fp_conf_hi);
        scene_truth *g;
        if (j >= nt || tr[j].id != i + 1u)
            continue; /* not in the image */
        g = &tr[j++];
        if (!g->occluded && !(u_miss < p->p_miss)) {
            gentrack_detection *d = &out[n];
            double w = t->w + 0.5 * p->noise_px * nw, h = t->h + 0.5 * p->noise_px * nh;
            if (w < 2.0)
                w = 2.0;
            if (h < 2.0)
                h = 2.0;
            d->x = (float)(g->x + 0.5 * g->w + p->noise_px * nx - 0.5 * w);
            d->y = (float)(g->y + 0.5 * g->h + p->noise_px * ny - 0.5 * h);
            d->w = (float)w;
            d->h = (float)h;
            d->confidence = (float)conf;
            d->class_id = 1;
            g->detected = 1;
            g->det = (int32_t)n;
            n++;
        }
        if (u_fp < p->fp_prob) {
            gentrack_detection *d = &out[n++];
            const double w = p->box_w * fs, h = p->box_h * fs;
            d->x = (float)(fx * W - 0.5 * w);
            d->y = (float)(fy * H - 0.5 * h);
            d->w = (float)w;
            d->h = (float)h;
            d->confidence = (float)fc;
            d->class_id = 1;
        }
    }
    /* shuffle the detection order; perm[new] = old */
    for (i = 0; i < n; i++)
        perm[i] = (int32_t)i;
    if (p->shuffle) {
        for (i = n; i > 1; i--) {
            const uint32_t k = (uint32_t)(rng_next(&r) % i);
            const int32_t tmp = perm[i - 1];
            perm[i - 1] = perm[k];
            perm[k] = tmp;
        }
    }
    for (i = 0; i < n; i++)
        dets[i] = out[perm[i]];
    for (j = 0; j < nt; j++) {
        if (tr[j].det >= 0) {
            for (i = 0; i < n; i++)
                if (perm[i] == tr[j].det) {
                    tr[j].det = (int32_t)i;
                    break;
                }
        }
    }
    *n_dets = n;
    if (truth)
        memcpy(truth, tr, nt * sizeof(tr[0]));
    if (n_truth)
        *n_truth = nt;
}

/* ---- evaluation ----------------------------------------------------------- */

void scene_eval_init(scene_eval *e, double iou_thr, int reported_only)
{
    memset(e, 0, sizeof(*e));
    e->iou_thr = iou_thr;
    e->reported_only = reported_only;
}

typedef struct eval_pair {
    double iou;
    uint32_t g, t;
} eval_pair;

static int pair_cmp(const void *a, const void *b)
{
    const eval_pair *x = a, *y = b;
    if (x->iou != y->iou)
        return x->iou > y->iou ? -1 : 1;
    if (x->g != y->g)
        return x->g < y->g ? -1 : 1;
    return x->t < y->t ? -1 : (x->t > y->t ? 1 : 0);
}

void scene_eval_frame(scene_eval *e, const scene_truth *truth, uint32_t n_truth, const gentrack_result *r)
{
    eval_pair *pairs = NULL;
    uint8_t gused[SCENE_MAX_TARGETS];
    uint8_t *tused = NULL;
    uint32_t np = 0, g, t, k;

    e->frames++;
    for (g = 0; g <= SCENE_MAX_TARGETS; g++)
        e->cur_track[g] = 0;
    if (n_truth > 0 && r->n_tracks > 0) {
        pairs = malloc((size_t)n_truth * r->n_tracks * sizeof(*pairs));
        tused = calloc(r->n_tracks, 1);
        if (!pairs || !tused)
            abort();
    }
    for (g = 0; g < n_truth; g++) {
        gused[g] = 0;
        if (!truth[g].occluded)
            e->visible++;
    }
    for (t = 0; t < r->n_tracks; t++) {
        const gentrack_track *tk = &r->tracks[t];
        if (e->reported_only && !tk->reported)
            continue;
        e->tracks++;
        for (g = 0; g < n_truth; g++) {
            const scene_truth *gt = &truth[g];
            const double iou = scene_iou(gt->x, gt->y, gt->w, gt->h, tk->x, tk->y, tk->w, tk->h);
            if (iou > e->iou_thr) {
                pairs[np].iou = iou;
                pairs[np].g = g;
                pairs[np].t = t;
                np++;
            }
        }
    }
    if (np > 1)
        qsort(pairs, np, sizeof(*pairs), pair_cmp);
    /* greedy one-to-one, visible truth first: occluded truth may only claim
     * tracks that no visible truth wanted (so a coasting track is not a
     * false track) */
    for (k = 0; k < np; k++) {
        const eval_pair *pp = &pairs[k];
        const scene_truth *gt = &truth[pp->g];
        uint32_t id;
        if (gt->occluded || gused[pp->g] || tused[pp->t])
            continue;
        gused[pp->g] = 1;
        tused[pp->t] = 1;
        id = r->tracks[pp->t].id;
        e->covered++;
        e->cur_track[gt->id] = id;
        if (e->first_track[gt->id] == 0)
            e->first_track[gt->id] = id;
        if (e->last_track[gt->id] != 0 && e->last_track[gt->id] != id) {
            e->switches++;
            e->switches_of[gt->id]++;
        }
        e->last_track[gt->id] = id;
    }
    for (k = 0; k < np; k++) {
        const eval_pair *pp = &pairs[k];
        if (!truth[pp->g].occluded || gused[pp->g] || tused[pp->t])
            continue;
        gused[pp->g] = 1;
        tused[pp->t] = 1;
    }
    for (t = 0; t < r->n_tracks; t++) {
        if (e->reported_only && !r->tracks[t].reported)
            continue;
        if (!tused || !tused[t])
            e->false_tracks++;
    }
    /* association-level identity: follow the truth's detection */
    for (g = 0; g < n_truth; g++) {
        const scene_truth *gt = &truth[g];
        if (gt->det < 0)
            continue;
        for (t = 0; t < r->n_tracks; t++) {
            const uint32_t id = r->tracks[t].id;
            if (r->tracks[t].det_index != gt->det)
                continue;
            if (e->last_det_track[gt->id] != 0 && e->last_det_track[gt->id] != id) {
                e->det_switches++;
                e->det_switches_of[gt->id]++;
            }
            e->last_det_track[gt->id] = id;
            break;
        }
    }
    free(pairs);
    free(tused);
}

uint32_t scene_eval_match(const scene_eval *e, uint32_t id)
{
    return id <= SCENE_MAX_TARGETS ? e->cur_track[id] : 0;
}
