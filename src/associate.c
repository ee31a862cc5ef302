#include "associate.h"

#include <float.h>
#include <math.h>

#include "assign.h"
#include "cost.h"
#include "switches.h"
#include "update.h"

static uint32_t uf_find(uint32_t *uf, uint32_t x)
{
    while (uf[x] != x) {
        uf[x] = uf[uf[x]]; /* path halving */
        x = uf[x];
    }
    return x;
}

static void uf_union(uint32_t *uf, uint32_t a, uint32_t b)
{
    a = uf_find(uf, a);
    b = uf_find(uf, b);
    /* the smaller index becomes the root, so components are visited in a
     * deterministic order */
    if (a < b)
        uf[b] = a;
    else if (b < a)
        uf[a] = b;
}

/* A track takes part in the association when its prediction is a valid box
 * and it has not coasted past max_coast_s (such a track is only kept for
 * re-identification). */
static int track_takes_part(const gentrack_tracks *tr, uint32_t coast_frames, uint32_t t)
{
    return tr->lost[t] < (float)coast_frames && gentrack_box_valid(&tr->pred[t]);
}

/*
 * eq.12 for a track that takes part and detection k, r the detection's mask
 * radius, with two rules beyond the paper: a track matches only its own
 * class unless match_across_classes is set, and a track matched in the
 * previous frame (lost 0) must overlap the detection by min_match_iou (its
 * prediction is one frame old, so a detection it barely overlaps is someone
 * else, however confident, and eq.5 alone would take it when the track's own
 * detection is weak; a coasting track's prediction drifts, so eq.12 alone
 * decides for it). What the test reads of the track is taken once per track
 * (track_gate); the cheap tests come first, the IoU last.
 */
typedef struct track_gate {
    gentrack_box p;   /* the prediction */
    int32_t cls;
    int any_class;    /* match_across_classes */
    int overlap;      /* overlap_ok applies: min_match_iou > 0 and lost 0 */
    float min_iou;
} track_gate;

static void gate_of(const gentrack_config *cfg, const gentrack_tracks *tr, uint32_t t, track_gate *g)
{
    g->p = tr->pred[t];
    g->cls = tr->cls[t];
    g->any_class = cfg->match_across_classes != 0;
    g->overlap = cfg->min_match_iou > 0.0f && !(tr->lost[t] > 0.0f);
    g->min_iou = cfg->min_match_iou;
}

static int pair_ok_gate(const gentrack_config *cfg, const track_gate *g, const gentrack_dets *d, uint32_t k, float r)
{
    const gentrack_box *det = &d->box[k];
    const gentrack_box *p = &g->p;
    if (!g->any_class && g->cls != d->cls[k])
        return 0;
    /* most pairs do not touch at all: IoU 0, refused without the division
     * (both boxes are finite here: a prediction that takes part is valid,
     * detections were validated on intake) */
    if (g->overlap &&
        (2.0f * fabsf(det->u - p->u) >= det->w + p->w || 2.0f * fabsf(det->v - p->v) >= det->h + p->h))
        return 0;
    if (g->overlap && !(gentrack_box_iou_valid(p, det) >= g->min_iou))
        return 0;
    return gentrack_pair_within(cfg, p, det, r);
}

/* The test above for one pair, the track's gate taken here. */
static int pair_ok(const gentrack_config *cfg, const gentrack_tracks *tr, uint32_t t, const gentrack_dets *d,
                   uint32_t k, float r)
{
    track_gate g;
    gate_of(cfg, tr, t, &g);
    return pair_ok_gate(cfg, &g, d, k, r);
}

static int pair_allowed(const gentrack_config *cfg, const gentrack_tracks *tr, uint32_t coast_frames, uint32_t t,
                        const gentrack_dets *d, uint32_t k, float r)
{
    return track_takes_part(tr, coast_frames, t) && pair_ok(cfg, tr, t, d, k, r);
}

/* The eq.12 radius of every detection, once per frame. */
static void mask_radii(const gentrack_config *cfg, const gentrack_dets *d, float *r)
{
    uint32_t k;
    for (k = 0; k < d->n; k++)
        r[k] = gentrack_mask_radius(cfg, &d->box[k]);
}

/* eq.5 of track t against the n detections idx[0..n) into out[], plus the
 * appearance term where the track has a reference descriptor and the
 * detection a descriptor this frame. */
static void match_costs(const gentrack_config *cfg, const gentrack_particles *p, const gentrack_tracks *tr,
                        const gentrack_dets *d, uint32_t t, const uint32_t *idx, uint32_t n, float *out)
{
    const uint32_t A = cfg->descriptor_len;
    uint32_t i;
    if (n == 0)
        return;
    gentrack_pair_costs(cfg, p, t, d->box, d->conf, idx, n, tr->pen[t], out);
    if (!GENTRACK_HAS_APPEARANCE || A == 0 || !(cfg->appearance_weight > 0.0f) || !tr->has_ref[t])
        return;
    for (i = 0; i < n; i++)
        if (d->has_desc[idx[i]])
            out[i] += gentrack_appearance_cost(cfg, &tr->ref_desc[(size_t)t * A], &d->desc[(size_t)idx[i] * A], A);
}

static void solve_component(const gentrack_config *cfg, gentrack_tracks *tr, const gentrack_particles *p,
                            gentrack_dets *d, gentrack_assoc_scratch *sc, uint32_t first,
                            gentrack_counters *ctr, gentrack_stopwatch *sw)
{
    const uint32_t T = tr->n;
    const uint32_t coast_frames = gentrack_coast_frames(cfg);
    uint32_t nr = 0, nc = 0, a, i, j;
    gentrack_assign_result res;

    for (a = first; a != UINT32_MAX; a = sc->next[a]) {
        if (a < T) {
            if (nr < sc->K)
                sc->rows[nr] = a;
            nr++;
        } else {
            if (nc < sc->K)
                sc->cols[nc] = a - T;
            nc++;
        }
    }
    if (nr == 0 || nc == 0)
        return;
    ctr->problems++;
    if (nr > ctr->largest_problem)
        ctr->largest_problem = nr;
    if (nc > ctr->largest_problem)
        ctr->largest_problem = nc;
    if (nr > sc->K || nc > sc->K)
        return; /* unreachable: global mode sizes the solver for max(T, D) */
    for (i = 0; i < nr; i++) {
        const uint32_t t = sc->rows[i];
        const int part = track_takes_part(tr, coast_frames, t);
        float *row = &sc->cost[(size_t)i * nc];
        uint32_t m = 0, e;
        track_gate g;
        gate_of(cfg, tr, t, &g);
        for (j = 0; j < nc; j++) {
            const uint32_t k = sc->cols[j];
            row[j] = INFINITY;
            if (part && pair_ok_gate(cfg, &g, d, k, sc->det_r[k])) {
                sc->row_pos[m] = j;
                sc->row_det[m++] = k;
            }
        }
        match_costs(cfg, p, tr, d, t, sc->row_det, m, sc->row_cost);
        for (e = 0; e < m; e++)
            row[sc->row_pos[e]] = sc->row_cost[e];
        ctr->cost_evaluations += m;
    }
    gentrack_lap(sw, GENTRACK_STAGE_COST);
    if (gentrack_assign_solve(sc->cost, NULL, nr, nc, nc, cfg->cost_ceiling, sc->ws, sc->ws_size,
                              sc->row_to_col, NULL, &res) != GENTRACK_OK)
        return; /* unreachable: sizes are within the workspace's capacity */
    gentrack_lap(sw, GENTRACK_STAGE_ASSIGN);
    for (i = 0; i < nr; i++) {
        if (sc->row_to_col[i] >= 0) {
            const uint32_t t = sc->rows[i], k = sc->cols[sc->row_to_col[i]];
            tr->det[t] = (int32_t)k;
            d->track[k] = (int32_t)t;
        }
    }
}

void gentrack_associate_global(const gentrack_config *cfg, gentrack_tracks *tr,
                               const gentrack_particles *p, gentrack_dets *d,
                               gentrack_assoc_scratch *sc, gentrack_counters *ctr, gentrack_stopwatch *sw)
{
    const uint32_t T = tr->n, D = d->n, N = T + D;
    const uint32_t coast_frames = gentrack_coast_frames(cfg);
    uint32_t i, j;

    for (i = 0; i < T; i++)
        tr->det[i] = -1;
    for (j = 0; j < D; j++)
        d->track[j] = -1;
    if (T == 0 || D == 0)
        return;
    for (i = 0; i < N; i++) {
        sc->uf[i] = i;
        sc->head[i] = UINT32_MAX;
        sc->next[i] = UINT32_MAX;
    }
    /* eq.12 mask: one cheap centre-distance test per pair */
    mask_radii(cfg, d, sc->det_r);
    for (i = 0; i < T; i++) {
        track_gate g;
        if (!track_takes_part(tr, coast_frames, i))
            continue;
        gate_of(cfg, tr, i, &g);
        for (j = 0; j < D; j++)
            if (pair_ok_gate(cfg, &g, d, j, sc->det_r[j]))
                uf_union(sc->uf, i, T + j);
    }
    ctr->mask_tests += T * D;
    /* chain members of each component, in index order, from its root */
    for (i = N; i-- > 0;) {
        const uint32_t r = uf_find(sc->uf, i);
        sc->next[i] = sc->head[r];
        sc->head[r] = i;
    }
    for (i = 0; i < N; i++)
        if (sc->uf[i] == i && sc->next[i] != UINT32_MAX)
            solve_component(cfg, tr, p, d, sc, sc->head[i], ctr, sw);
}

/* Stage 2: the eq.12 mask and the eq.5 costs of the valid pairs of every
 * cluster, stored sparse. Each track is in one cluster, so every valid pair
 * is costed exactly once. */
static void cluster_costs(const gentrack_config *cfg, const gentrack_tracks *tr, const gentrack_particles *p,
                          const gentrack_dets *d, const gentrack_clusters *cl, gentrack_assoc_scratch *sc,
                          gentrack_counters *ctr)
{
    const uint32_t coast_frames = gentrack_coast_frames(cfg);
    uint32_t c, a, b, n = 0;
    for (c = 0; c < cl->n; c++) {
        const uint32_t *rows = &cl->trk_idx[cl->trk_off[c]], *cols = &cl->det_idx[cl->det_off[c]];
        const uint32_t nr = cl->trk_off[c + 1] - cl->trk_off[c], nc = cl->det_n[c];
        sc->pair_off[c] = n;
        ctr->mask_tests += nr * nc;
        for (a = 0; a < nr; a++) {
            const uint32_t t = rows[a], first = n;
            track_gate g;
            uint32_t e;
            if (!track_takes_part(tr, coast_frames, t))
                continue;
            gate_of(cfg, tr, t, &g);
            for (b = 0; b < nc; b++) {
                const uint32_t k = cols[b];
                if (!pair_ok_gate(cfg, &g, d, k, sc->det_r[k]))
                    continue;
                sc->pairs[n].row = (uint16_t)a;
                sc->pairs[n].col = (uint16_t)b;
                sc->row_det[n - first] = k;
                n++;
            }
            match_costs(cfg, p, tr, d, t, sc->row_det, n - first, sc->row_cost);
            for (e = first; e < n; e++)
                sc->pairs[e].cost = sc->row_cost[e - first];
        }
        ctr->cost_evaluations += n - sc->pair_off[c];
    }
    sc->pair_off[cl->n] = n;
}

/* The slot of cluster c in detection k's cluster list. */
static uint32_t det_slot(const gentrack_clusters *cl, uint32_t k, uint32_t c)
{
    const uint32_t *row = &cl->det_cl[(size_t)k * GENTRACK_MAX_DET_CLUSTERS];
    uint32_t i;
    for (i = 0; i + 1 < cl->det_ncl[k]; i++)
        if (row[i] == c)
            return i;
    return i;
}

/*
 * Stage 3: representative cost of each shared detection in each of its
 * clusters. A track X is the detection's best match in a cluster when the
 * detection is X's unique lowest-cost detection there and X is among the
 * detection's shared_top_n lowest-cost tracks (all valid tracks when 0; with
 * 1 this is the direct mutual lowest cost). The representative cost is the
 * lowest such cost, or FLT_MAX when no track qualifies. The detection stays in
 * the cluster with the lowest representative cost (then the lowest plain cost,
 * then the lowest cluster index) and is forbidden in the others.
 */
static void resolve_shared(const gentrack_config *cfg, const gentrack_dets *d, const gentrack_clusters *cl,
                           gentrack_assoc_scratch *sc)
{
    uint32_t c, k, e, i;
    for (k = 0; k < d->n; k++) {
        sc->keep[k] = cl->det_ncl[k] > 0 ? cl->det_cl[(size_t)k * GENTRACK_MAX_DET_CLUSTERS] : UINT32_MAX;
        for (i = 0; i < GENTRACK_MAX_DET_CLUSTERS; i++) {
            sc->rep[(size_t)k * GENTRACK_MAX_DET_CLUSTERS + i] = FLT_MAX;
            sc->plain[(size_t)k * GENTRACK_MAX_DET_CLUSTERS + i] = FLT_MAX;
        }
    }
    for (c = 0; c < cl->n; c++) {
        const uint32_t nr = cl->trk_off[c + 1] - cl->trk_off[c];
        const uint32_t *cols = &cl->det_idx[cl->det_off[c]];
        const gentrack_pair *pr = &sc->pairs[sc->pair_off[c]];
        const uint32_t np = sc->pair_off[c + 1] - sc->pair_off[c];
        for (i = 0; i < nr; i++) {
            sc->rowmin[i] = FLT_MAX;
            sc->rowarg[i] = -1;
        }
        for (e = 0; e < np; e++) {
            if (pr[e].cost < sc->rowmin[pr[e].row]) {
                sc->rowmin[pr[e].row] = pr[e].cost;
                sc->rowarg[pr[e].row] = pr[e].col;
            } else if (pr[e].cost == sc->rowmin[pr[e].row]) {
                sc->rowarg[pr[e].row] = -2; /* a tie is not a unique best */
            }
        }
        for (e = 0; e < np; e++) {
            const uint32_t kk = cols[pr[e].col];
            float *rep, *plain;
            if (cl->det_ncl[kk] < 2)
                continue;
            rep = &sc->rep[(size_t)kk * GENTRACK_MAX_DET_CLUSTERS + det_slot(cl, kk, c)];
            plain = &sc->plain[(size_t)kk * GENTRACK_MAX_DET_CLUSTERS + det_slot(cl, kk, c)];
            if (pr[e].cost < *plain)
                *plain = pr[e].cost;
            if (sc->rowarg[pr[e].row] != (int32_t)pr[e].col || !(pr[e].cost < *rep))
                continue;
            if (cfg->shared_top_n > 0) {
                /* rank of this track among the detection's valid tracks */
                uint32_t better = 0, f;
                for (f = 0; f < np; f++)
                    if (pr[f].col == pr[e].col && pr[f].cost < pr[e].cost)
                        better++;
                if (better >= cfg->shared_top_n)
                    continue;
            }
            *rep = pr[e].cost;
        }
    }
    for (k = 0; k < d->n; k++) {
        const uint32_t *row = &cl->det_cl[(size_t)k * GENTRACK_MAX_DET_CLUSTERS];
        const float *rep = &sc->rep[(size_t)k * GENTRACK_MAX_DET_CLUSTERS];
        const float *plain = &sc->plain[(size_t)k * GENTRACK_MAX_DET_CLUSTERS];
        uint32_t best = 0;
        if (cl->det_ncl[k] < 2)
            continue;
        for (i = 1; i < cl->det_ncl[k]; i++)
            if (rep[i] < rep[best] || (rep[i] == rep[best] && (plain[i] < plain[best] ||
                                                              (plain[i] == plain[best] && row[i] < row[best]))))
                best = i;
        sc->keep[k] = row[best];
    }
}

void gentrack_associate_costs(const gentrack_config *cfg, gentrack_tracks *tr, const gentrack_particles *p,
                              gentrack_dets *d, const gentrack_clusters *cl, gentrack_assoc_scratch *sc,
                              gentrack_counters *ctr)
{
    uint32_t i, j;
    for (i = 0; i < tr->n; i++)
        tr->det[i] = -1;
    for (j = 0; j < d->n; j++)
        d->track[j] = -1;
    mask_radii(cfg, d, sc->det_r);
    cluster_costs(cfg, tr, p, d, cl, sc, ctr);
    resolve_shared(cfg, d, cl, sc);
}

#if GENTRACK_TESTING
void gentrack_associate_clustered(const gentrack_config *cfg, gentrack_tracks *tr,
                                  const gentrack_particles *p, gentrack_dets *d, gentrack_clusters *cl,
                                  gentrack_assoc_scratch *sc, gentrack_counters *ctr)
{
    gentrack_associate_costs(cfg, tr, p, d, cl, sc, ctr);
    gentrack_associate_assign(cfg, tr, d, cl, sc, ctr);
}
#endif

/* Is pair e of a cluster (its detection kept there) one the solver may
 * take: finite and not above the ceiling (NaN is neither). */
static int pair_allowed_in(const gentrack_assoc_scratch *sc, const uint32_t *cols, const gentrack_pair *pe,
                           uint32_t c, float ceiling)
{
    return sc->keep[cols[pe->col]] == c && pe->cost <= ceiling && pe->cost >= -FLT_MAX;
}

/*
 * Isolated pairs need no solver: a pair that is the only allowed pair of its
 * track and of its detection, and below the ceiling (strictly, so no tie
 * with leaving both unmatched), is in every optimal assignment, and nothing
 * else competes for either side. With min_match_iou most pairs are like
 * this. Assigns them, and writes the local tracks and detections left for
 * the solver (those with an allowed pair that is not isolated) as their
 * position in the solver's problem, UINT32_MAX for the others: tracks in
 * sub_row[] (scratch row_det), detections in sub_col[] (scratch row_pos);
 * rowarg[] lists the problem's rows. Returns its rows and *n_cols its
 * columns. rows[] and cols[] of the scratch count the allowed pairs.
 */
static uint32_t assign_isolated(const gentrack_config *cfg, gentrack_tracks *tr, gentrack_dets *d,
                                gentrack_assoc_scratch *sc, const uint32_t *rows, const uint32_t *cols, uint32_t nr,
                                uint32_t nc, const gentrack_pair *pr, uint32_t np, uint32_t c, uint32_t *n_cols)
{
    const float ceiling = cfg->cost_ceiling;
    uint32_t *cnt_r = sc->rows, *cnt_c = sc->cols, *sub_row = sc->row_det, *sub_col = sc->row_pos;
    uint32_t i, e, n_sub = 0;
    for (i = 0; i < nr; i++) {
        cnt_r[i] = 0;
        sub_row[i] = UINT32_MAX;
    }
    for (i = 0; i < nc; i++) {
        cnt_c[i] = 0;
        sub_col[i] = UINT32_MAX;
    }
    for (e = 0; e < np; e++)
        if (pair_allowed_in(sc, cols, &pr[e], c, ceiling)) {
            cnt_r[pr[e].row]++;
            cnt_c[pr[e].col]++;
        }
    *n_cols = 0;
    for (e = 0; e < np; e++) {
        const uint32_t r = pr[e].row, k = pr[e].col;
        if (!pair_allowed_in(sc, cols, &pr[e], c, ceiling))
            continue;
        if (cnt_r[r] == 1 && cnt_c[k] == 1 && pr[e].cost < ceiling) {
            tr->det[rows[r]] = (int32_t)cols[k];
            d->track[cols[k]] = (int32_t)rows[r];
            continue;
        }
        if (sub_row[r] == UINT32_MAX) {
            sc->rowarg[n_sub] = (int32_t)r;
            sub_row[r] = n_sub++;
        }
        if (sub_col[k] == UINT32_MAX)
            sub_col[k] = (*n_cols)++;
    }
    return n_sub;
}

/* The solver on what assign_isolated left of cluster c: its rows in the
 * order they first appear among the pairs, likewise its columns. */
static void assign_rest(const gentrack_config *cfg, gentrack_tracks *tr, gentrack_dets *d,
                        gentrack_assoc_scratch *sc, const uint32_t *rows, const uint32_t *cols, uint32_t nc,
                        const gentrack_pair *pr, uint32_t np, uint32_t c, uint32_t n_sub, uint32_t n_cols)
{
    const uint32_t *sub_row = sc->row_det, *sub_col = sc->row_pos;
    gentrack_assign_result res;
    uint32_t i, j, e;
    for (i = 0; i < n_sub * n_cols; i++)
        sc->cost[i] = INFINITY;
    for (e = 0; e < np; e++)
        if (sc->keep[cols[pr[e].col]] == c && sub_row[pr[e].row] != UINT32_MAX && sub_col[pr[e].col] != UINT32_MAX)
            sc->cost[(size_t)sub_row[pr[e].row] * n_cols + sub_col[pr[e].col]] = pr[e].cost;
    if (gentrack_assign_solve(sc->cost, NULL, n_sub, n_cols, n_cols, cfg->cost_ceiling, sc->ws, sc->ws_size,
                              sc->row_to_col, NULL, &res) != GENTRACK_OK)
        return; /* unreachable: n_sub, n_cols <= K */
    for (i = 0; i < n_sub; i++) {
        const int32_t s = sc->row_to_col[i];
        if (s < 0)
            continue;
        for (j = 0; j < nc && sub_col[j] != (uint32_t)s; j++)
            ;
        tr->det[rows[sc->rowarg[i]]] = (int32_t)cols[j];
        d->track[cols[j]] = (int32_t)rows[sc->rowarg[i]];
    }
}

void gentrack_associate_assign(const gentrack_config *cfg, gentrack_tracks *tr, gentrack_dets *d,
                               gentrack_clusters *cl, gentrack_assoc_scratch *sc, gentrack_counters *ctr)
{
    uint32_t c, j;

    /* stage 4: one assignment per cluster on its final local costs */
    for (c = 0; c < cl->n; c++) {
        const uint32_t *rows = &cl->trk_idx[cl->trk_off[c]], *cols = &cl->det_idx[cl->det_off[c]];
        const uint32_t nr = cl->trk_off[c + 1] - cl->trk_off[c], nc = cl->det_n[c];
        const gentrack_pair *pr = &sc->pairs[sc->pair_off[c]];
        const uint32_t np = sc->pair_off[c + 1] - sc->pair_off[c];
        gentrack_cluster *o = &cl->out[c];
        uint32_t kept = 0, n_sub, n_cols;

        for (j = 0; j < nc; j++)
            kept += sc->keep[cols[j]] == c;
        o->id = c + 1u;
        o->n_detections = kept;
        o->split = cl->split[c];
        /* its tracks and their box: gentrack_cluster_summarise, after the update */
        if (np == 0 || kept == 0)
            continue;
        ctr->problems++;
        if (nr > ctr->largest_problem)
            ctr->largest_problem = nr;
        if (nc > ctr->largest_problem)
            ctr->largest_problem = nc;
        n_sub = assign_isolated(cfg, tr, d, sc, rows, cols, nr, nc, pr, np, c, &n_cols);
        if (n_sub > 0)
            assign_rest(cfg, tr, d, sc, rows, cols, nc, pr, np, c, n_sub, n_cols);
    }
}

/* The leftover track with the highest IoU between its prediction and
 * detection k, among those whose pair the mask allows and whose eq.5 cost is
 * within the ceiling; -1 when none reaches min_iou. */
static int32_t best_leftover_track(const gentrack_config *cfg, const gentrack_tracks *tr, const gentrack_particles *p,
                                   const gentrack_dets *d, const float *r, uint32_t coast_frames, uint32_t k,
                                   float min_iou)
{
    int32_t best = -1;
    float bi = min_iou;
    uint32_t t;
    for (t = 0; t < tr->n; t++) {
        float iou;
        if (tr->det[t] >= 0 || !pair_allowed(cfg, tr, coast_frames, t, d, k, r[k]))
            continue;
        iou = gentrack_box_iou(&tr->pred[t], &d->box[k]);
        if (iou >= bi && gentrack_pair_cost(cfg, p, t, &d->box[k], d->conf[k], tr->pen[t]) <= cfg->cost_ceiling) {
            if (iou > bi || best < 0)
                best = (int32_t)t;
            bi = iou;
        }
    }
    return best;
}

void gentrack_associate_leftovers(const gentrack_config *cfg, gentrack_tracks *tr, const gentrack_particles *p,
                                  gentrack_dets *d, const float *r, gentrack_counters *ctr)
{
    const uint32_t coast_frames = gentrack_coast_frames(cfg);
    const float min_iou = 0.5f;
    uint32_t k;
    for (k = 0; k < d->n; k++) {
        int32_t t;
        uint32_t j;
        int mutual = 1;
        if (d->track[k] >= 0)
            continue;
        t = best_leftover_track(cfg, tr, p, d, r, coast_frames, k, min_iou);
        if (t < 0)
            continue;
        /* the detection must be the track's best leftover as well */
        for (j = 0; j < d->n && mutual; j++)
            if (j != k && d->track[j] < 0 && pair_allowed(cfg, tr, coast_frames, (uint32_t)t, d, j, r[j]) &&
                gentrack_box_iou(&tr->pred[t], &d->box[j]) > gentrack_box_iou(&tr->pred[t], &d->box[k]))
                mutual = 0;
        if (!mutual)
            continue;
        tr->det[t] = (int32_t)k;
        d->track[k] = t;
        ctr->rematched++;
    }
}
