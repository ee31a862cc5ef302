#include "detections.h"

#include <math.h>

#include "scores.h"

/* Also rejects boxes whose centre overflows float (x + w/2 = inf) and sides
 * above GENTRACK_MAX_BOX_SIDE, so every box the pipeline sees has areas and
 * squared sides far inside float range. */
int gentrack_det_usable(const gentrack_detection *d)
{
    gentrack_box b = gentrack_box_from_tlwh(d->x, d->y, d->w, d->h);
    return isfinite(d->x) && isfinite(d->y) && gentrack_box_valid(&b) && b.w <= GENTRACK_MAX_BOX_SIDE &&
           b.h <= GENTRACK_MAX_BOX_SIDE && !isnan(d->confidence);
}

/* "a ranks below b": a lower score, or an equal one and a later index, so
 * the kept set is deterministic (scores, not the confidences they become:
 * those tie at 1 for every score above the scale). */
static int below(const gentrack_detection *in, uint32_t a, uint32_t b)
{
    const float ca = in[a].confidence, cb = in[b].confidence; /* not NaN: usable */
    return ca < cb || (ca == cb && a > b);
}

/* Min-heap on rank: the root is the weakest detection kept so far. */
static void sift_down(uint32_t *h, uint32_t n, uint32_t i, const gentrack_detection *in)
{
    for (;;) {
        uint32_t l = 2u * i + 1u, r = l + 1u, m = i, t;
        if (l < n && below(in, h[l], h[m]))
            m = l;
        if (r < n && below(in, h[r], h[m]))
            m = r;
        if (m == i)
            return;
        t = h[i];
        h[i] = h[m];
        h[m] = t;
        i = m;
    }
}

static void sift_up(uint32_t *h, uint32_t i, const gentrack_detection *in)
{
    while (i > 0) {
        uint32_t p = (i - 1u) / 2u, t;
        if (!below(in, h[i], h[p]))
            return;
        t = h[i];
        h[i] = h[p];
        h[p] = t;
        i = p;
    }
}

static void sort_u32(uint32_t *a, uint32_t n)
{
    uint32_t i, j;
    /* heap order to input order; an insertion sort is enough because this
     * only runs on frames that overflow the capacity */
    for (i = 1; i < n; i++) {
        uint32_t v = a[i];
        for (j = i; j > 0 && a[j - 1] > v; j--)
            a[j] = a[j - 1];
        a[j] = v;
    }
}

void gentrack_dets_set_descriptors(gentrack_dets *d, const float *descriptors, uint32_t A)
{
    uint32_t i, a;
    for (i = 0; i < d->n; i++) {
        const float *in = &descriptors[(size_t)d->src[i] * A];
        float *out = &d->desc[(size_t)i * A];
        for (a = 0; a < A; a++)
            out[a] = in[a] >= 0.0f && in[a] <= 3.0e38f ? in[a] : 0.0f; /* NaN, inf, negative -> 0 */
        d->has_desc[i] = 1;
    }
}

/* The usable detections of in[] in input order into idx[], when there are
 * at most cap of them: returns how many, or UINT32_MAX at the first one
 * past cap. */
static uint32_t usable_in_order(const gentrack_detection *in, uint32_t n, uint32_t cap, uint32_t *idx,
                                uint32_t *rejected)
{
    uint32_t i, k = 0;
    *rejected = 0;
    for (i = 0; i < n; i++) {
        if (!gentrack_det_usable(&in[i])) {
            (*rejected)++;
            continue;
        }
        if (k == cap)
            return UINT32_MAX;
        idx[k++] = i;
    }
    return k;
}

/* More usable detections than cap: the cap most confident (ties to the
 * earlier), through a min-heap, then back in input order. */
static uint32_t most_confident(const gentrack_detection *in, uint32_t n, uint32_t cap, uint32_t *heap,
                               uint32_t *rejected, uint32_t *dropped)
{
    uint32_t i, kept = 0, usable = 0;
    *rejected = 0;
    for (i = 0; i < n; i++) {
        if (!gentrack_det_usable(&in[i])) {
            (*rejected)++;
            continue;
        }
        usable++;
        if (kept < cap) {
            heap[kept] = i;
            sift_up(heap, kept, in);
            kept++;
        } else if (below(in, heap[0], i)) {
            heap[0] = i;
            sift_down(heap, kept, 0, in);
        }
    }
    *dropped = usable - kept;
    sort_u32(heap, kept);
    return kept;
}

void gentrack_dets_ingest(gentrack_dets *d, const gentrack_detection *in, uint32_t n, const gentrack_score_map *map,
                          uint32_t *heap, uint32_t *rejected, uint32_t *dropped)
{
    uint32_t i, kept;

    *dropped = 0;
    /* the usual frame fits: one pass keeps the usable ones in input order */
    kept = usable_in_order(in, n, d->cap, heap, rejected);
    if (kept == UINT32_MAX)
        kept = most_confident(in, n, d->cap, heap, rejected, dropped);
    for (i = 0; i < kept; i++) {
        const gentrack_detection *s = &in[heap[i]];
        d->box[i] = gentrack_box_from_tlwh(s->x, s->y, s->w, s->h);
        d->conf[i] = gentrack_scores_confidence(s->confidence, map);
        d->cls[i] = s->class_id;
        d->src[i] = heap[i];
        d->track[i] = -1;
        d->has_desc[i] = 0;
    }
    d->n = kept;
}
