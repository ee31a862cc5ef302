/* Detection intake: validation, confidence clamp and the max_detections cap. */
#ifndef GENTRACK_DETECTIONS_H
#define GENTRACK_DETECTIONS_H

#include "gentrack/gentrack.h"
#include "scores.h"
#include "state.h"

/*
 * Copies the usable detections of in[0..n) into d (centre form). A detection
 * is rejected (counted in *rejected) when any of x, y, w, h is non-finite, w
 * or h is <= 0 or above GENTRACK_MAX_BOX_SIDE, or the confidence is NaN; a score becomes the confidence
 * under map (scores.h). When more than d->cap remain, the d->cap highest scores are kept (ties: the
 * lower input index) and the rest counted in *dropped. Kept detections stay
 * in input order. heap is scratch of d->cap uint32 entries.
 */
/* 1 when the steps accept d: finite, positive sides up to
 * GENTRACK_MAX_BOX_SIDE, a centre that does not overflow, a confidence that
 * is not NaN. */
int gentrack_det_usable(const gentrack_detection *d);

void gentrack_dets_ingest(gentrack_dets *d, const gentrack_detection *in, uint32_t n, const gentrack_score_map *map,
                          uint32_t *heap, uint32_t *rejected, uint32_t *dropped);

/* The caller's descriptors of the kept detections: A floats per input
 * detection (descriptors[src * A]); negative and non-finite values become 0.
 * Sets has_desc. */
void gentrack_dets_set_descriptors(gentrack_dets *d, const float *descriptors, uint32_t A);

#endif
