#include "associate.h"

#include <math.h>

#include "assign.h"
#include "cost.h"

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

/* Lowest-cost-first matching for a component too large for the solver. */
static void greedy_component(const gentrack_config *cfg, gentrack_tracks *tr, const gentrack_particles *p,
                             gentrack_dets *d, const gentrack_assoc_scratch *sc, uint32_t first,
                             gentrack_counters *ctr)
{
    const uint32_t T = tr->n;
    for (;;) {
        float best = INFINITY;
        uint32_t bi = 0, bj = 0, a, b;
        for (a = first; a != UINT32_MAX; a = sc->next[a]) {
            if (a >= T || tr->det[a] >= 0)
                continue;
            for (b = first; b != UINT32_MAX; b = sc->next[b]) {
                float c;
                if (b < T || d->track[b - T] >= 0 ||
                    !gentrack_pair_valid(cfg, &tr->pred[a], &d->box[b - T]))
                    continue;
                c = gentrack_pair_cost(cfg, p, a, &d->box[b - T], d->conf[b - T], tr->pen[a]);
                ctr->cost_evaluations++;
                if (c < best) {
                    best = c;
                    bi = a;
                    bj = b - T;
                }
            }
        }
        if (!(best <= cfg->cost_ceiling))
            return;
        tr->det[bi] = (int32_t)bj;
        d->track[bj] = (int32_t)bi;
    }
}

static void solve_component(const gentrack_config *cfg, gentrack_tracks *tr, const gentrack_particles *p,
                            gentrack_dets *d, gentrack_assoc_scratch *sc, uint32_t first,
                            gentrack_counters *ctr)
{
    const uint32_t T = tr->n;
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
    if (nr > sc->K || nc > sc->K) {
        ctr->solver_overflows++;
        greedy_component(cfg, tr, p, d, sc, first, ctr);
        return;
    }
    for (i = 0; i < nr; i++) {
        const uint32_t t = sc->rows[i];
        float *row = &sc->cost[(size_t)i * nc];
        for (j = 0; j < nc; j++) {
            const uint32_t k = sc->cols[j];
            if (gentrack_pair_valid(cfg, &tr->pred[t], &d->box[k])) {
                row[j] = gentrack_pair_cost(cfg, p, t, &d->box[k], d->conf[k], tr->pen[t]);
                ctr->cost_evaluations++;
            } else {
                row[j] = INFINITY;
            }
        }
    }
    if (gentrack_assign_solve(sc->cost, NULL, nr, nc, nc, cfg->cost_ceiling, sc->ws, sc->ws_size,
                              sc->row_to_col, NULL, &res) != GENTRACK_OK)
        return; /* unreachable: sizes are within the workspace's capacity */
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
                               gentrack_assoc_scratch *sc, gentrack_counters *ctr)
{
    const uint32_t T = tr->n, D = d->n, N = T + D;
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
    for (i = 0; i < T; i++)
        for (j = 0; j < D; j++)
            if (gentrack_pair_valid(cfg, &tr->pred[i], &d->box[j]))
                uf_union(sc->uf, i, T + j);
    ctr->mask_tests += T * D;
    /* chain members of each component, in index order, from its root */
    for (i = N; i-- > 0;) {
        const uint32_t r = uf_find(sc->uf, i);
        sc->next[i] = sc->head[r];
        sc->head[r] = i;
    }
    for (i = 0; i < N; i++)
        if (sc->uf[i] == i && sc->next[i] != UINT32_MAX)
            solve_component(cfg, tr, p, d, sc, sc->head[i], ctr);
}
