/* Track-detection association with the masked cost (eq.5-6, 12).
 *
 * Global mode: the valid-pair mask (eq.12) defines a bipartite graph between
 * tracks and detections. An optimal assignment never uses a forbidden pair,
 * so it decomposes exactly over the connected components of that graph:
 * each component is one assignment problem on the fixed-capacity solver,
 * with the full cost computed for its valid pairs only. The result equals
 * one masked global problem, while memory stays at solver_capacity^2 costs.
 * A component with more than solver_capacity tracks or detections is matched
 * greedily by lowest cost instead (defined, counted in solver_overflows). */
#ifndef GENTRACK_ASSOCIATE_H
#define GENTRACK_ASSOCIATE_H

#include "gentrack/gentrack.h"
#include "state.h"

typedef struct gentrack_assoc_scratch {
    uint32_t *uf;           /* union-find over tracks then detections, T + D */
    uint32_t *next;         /* component member chains, T + D */
    uint32_t *head;         /* first member per root, T + D */
    uint32_t *rows;         /* local track indices, K */
    uint32_t *cols;         /* local detection indices, K */
    int32_t *row_to_col;    /* K */
    float *cost;            /* K * K */
    void *ws;               /* solver workspace for K x K */
    size_t ws_size;
    uint32_t K;             /* solver_capacity */
} gentrack_assoc_scratch;

/* Matches tracks to detections: fills tr->det and d->track (-1 unmatched)
 * and the association counters. */
void gentrack_associate_global(const gentrack_config *cfg, gentrack_tracks *tr,
                               const gentrack_particles *p, gentrack_dets *d,
                               gentrack_assoc_scratch *sc, gentrack_counters *ctr);

#endif
