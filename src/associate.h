/* Track-detection association with the masked cost (eq.5-6, 12).
 *
 * Global mode: the valid-pair mask (eq.12) defines a bipartite graph between
 * tracks and detections. An optimal assignment never uses a forbidden pair,
 * so it decomposes exactly over the connected components of that graph:
 * each component is one assignment problem on the fixed-capacity solver,
 * with the full cost computed for its valid pairs only. The result equals
 * one masked global problem; the solver is sized for max(T, D), so any
 * component fits. */
#ifndef GENTRACK_ASSOCIATE_H
#define GENTRACK_ASSOCIATE_H

#include "cluster.h"
#include "gentrack/gentrack.h"
#include "state.h"
#include "stopwatch.h"

/* One valid pair of a cluster, local indices (eq.12 passed, eq.5 cost). */
typedef struct gentrack_pair {
    uint16_t row, col;
    float cost;
} gentrack_pair;

typedef struct gentrack_assoc_scratch {
    uint32_t *uf;           /* union-find over tracks then detections, T + D */
    uint32_t *next;         /* component member chains, T + D */
    uint32_t *head;         /* first member per root, T + D */
    uint32_t *rows;         /* local track indices, K */
    uint32_t *cols;         /* local detection indices, K */
    int32_t *row_to_col;    /* K */
    float *cost;            /* K * K */
    float *det_r;           /* D: eq.12 radius of each detection this frame */
    uint32_t *row_det;      /* K: the detections one track is costed against */
    uint32_t *row_pos;      /* K: their columns (global mode) */
    float *row_cost;        /* K: their costs */
    void *ws;               /* solver workspace for K x K */
    size_t ws_size;
    uint32_t K;             /* largest problem side: solver_capacity, or max(T, D) in global mode */
    /* clustered modes only (NULL in global mode) */
    gentrack_pair *pairs;   /* T * solver_capacity: the sparse valid pairs of every cluster */
    uint32_t *pair_off;     /* T + 1: pairs of cluster c start at pairs[pair_off[c]] */
    float *rowmin;          /* solver_capacity: lowest cost of each local track */
    int32_t *rowarg;        /* solver_capacity: its detection, -2 when not unique */
    float *rep;             /* D * GENTRACK_MAX_DET_CLUSTERS: representative costs */
    float *plain;           /* the same: lowest plain cost of the detection in that cluster */
    uint32_t *keep;         /* D: the cluster a detection stays in */
} gentrack_assoc_scratch;

#if GENTRACK_TESTING /* only the tests call it */
/* Cluster-aware association (section 2.2, stages 2-4) over the clusters of
 * gentrack_cluster_build: eq.12 mask and sparse eq.5 costs per cluster,
 * shared detections resolved by representative costs, one assignment per
 * cluster. Fills tr->det, d->track, the cluster summaries and counters.
 * The same as gentrack_associate_costs then gentrack_associate_assign. */
void gentrack_associate_clustered(const gentrack_config *cfg, gentrack_tracks *tr,
                                  const gentrack_particles *p, gentrack_dets *d, gentrack_clusters *cl,
                                  gentrack_assoc_scratch *sc, gentrack_counters *ctr);
#endif

/* Stages 2-3: clears the matches, costs the valid pairs of every cluster
 * and resolves the shared detections. */
void gentrack_associate_costs(const gentrack_config *cfg, gentrack_tracks *tr, const gentrack_particles *p,
                              gentrack_dets *d, const gentrack_clusters *cl, gentrack_assoc_scratch *sc,
                              gentrack_counters *ctr);

/* Stage 4: one assignment per cluster on the costs of
 * gentrack_associate_costs; fills matches and cluster summaries. */
void gentrack_associate_assign(const gentrack_config *cfg, gentrack_tracks *tr, gentrack_dets *d,
                               gentrack_clusters *cl, gentrack_assoc_scratch *sc, gentrack_counters *ctr);

/* Matches tracks to detections: fills tr->det and d->track (-1 unmatched)
 * and the association counters. sw (may be NULL) times the mask and costs
 * of each component apart from its assignment. */
void gentrack_associate_global(const gentrack_config *cfg, gentrack_tracks *tr,
                               const gentrack_particles *p, gentrack_dets *d,
                               gentrack_assoc_scratch *sc, gentrack_counters *ctr, gentrack_stopwatch *sw);

/*
 * After an association that used appearance: a track and a detection both
 * left unmatched, whose predicted box and detection overlap by IoU >= 0.5
 * (each the other's best such partner) and whose eq.5 cost is within the
 * ceiling, are matched. Appearance decides between candidates; it does not
 * keep a track from the only detection it clearly sits on (a bad descriptor
 * would otherwise leave the track coasting and start a duplicate). r holds
 * the detections' eq.12 radii (the association stage left them in det_r).
 */
void gentrack_associate_leftovers(const gentrack_config *cfg, gentrack_tracks *tr, const gentrack_particles *p,
                                  gentrack_dets *d, const float *r, gentrack_counters *ctr);

#endif
