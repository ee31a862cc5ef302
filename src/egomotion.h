/* Camera motion estimated from the boxes (gentrack 0.3, beyond the paper).
 *
 * When the caller passes no camera motion and camera_estimate is on, the
 * step estimates the frame's global image motion from what it has: the
 * tracks matched in the previous step, carried one step by their own
 * velocity, against this frame's detections. People move on their own and
 * the camera moves them all, so the estimate is the motion most of them
 * agree on, not their mean:
 *
 *   1. vote: every pair of such a track and a detection of its class whose
 *      centre lies within camera_search mean box heights of the track's
 *      prediction (and whose heights pass size_gate) votes, with the
 *      detection's confidence, for the shift between the two in a
 *      GENTRACK_EGO_BINS x GENTRACK_EGO_BINS histogram; the best 2 x 2 window
 *      of bins is the first guess;
 *   2. refine, twice: each track takes the detection nearest to where the
 *      guess puts it, within a tolerance (1.5 bins, then
 *      GENTRACK_EGO_TOLERANCE of its height), and a shift and scale
 *      x' = s x + tx, y' = s y + ty is fitted to those pairs by least squares
 *      on their box corners (so sizes as well as positions say the scale);
 *   3. decide: the fit is applied when at least GENTRACK_EGO_MIN_PAIRS pairs
 *      agree with it, when it divides the tracks' truncated-quadratic loss
 *      of no motion by n / (n - 2) over n tracks, when it moves them by at
 *      least camera_min_shift mean box heights and when its scale is within
 *      [GENTRACK_EGO_SCALE_MIN, GENTRACK_EGO_SCALE_MAX] (the scale kept only
 *      where it earns its place); otherwise no motion is applied.
 *
 * Before all of it, a still-frame test: when half the tracks have a
 * detection within camera_min_shift of their height of where they are,
 * nothing moved that far and nothing more is done. The loss of no motion
 * and the vote share one pass.
 *
 * Because the tracks are carried by their own velocity first, a crowd that
 * walks one way on a still camera agrees on no shift: only a change that
 * moves everyone at once (the camera) is estimated. Deterministic, float
 * only, no libm beyond sqrtf; linear in tracks x detections per pass.
 */
#ifndef GENTRACK_EGOMOTION_H
#define GENTRACK_EGOMOTION_H

#include "gentrack/gentrack.h"
#include "state.h"

/* Side of the vote histogram; its GENTRACK_EGO_BINS^2 floats are scratch the
 * caller provides. */
#define GENTRACK_EGO_BINS 11u
/* Tracks unmatched for longer take no part (nominal frames). */
#define GENTRACK_EGO_MAX_LOST 2.0f
/* Detections less confident take no part (the junk boxes a detector gives
 * down to 0.01 say nothing about the camera, and cost time). */
#define GENTRACK_EGO_MIN_CONFIDENCE 0.1f
/* Boxes within this many pixels of the image's edge take no part. */
#define GENTRACK_EGO_EDGE 2.0f
/* Fewest agreeing track-detection pairs for an estimate to be applied. */
#define GENTRACK_EGO_MIN_PAIRS 3u
/* The last refinement's tolerance, in the track's box heights. */
#define GENTRACK_EGO_TOLERANCE 0.25f
/* Scales outside these are not a camera between two frames. */
#define GENTRACK_EGO_SCALE_MIN 0.8f
#define GENTRACK_EGO_SCALE_MAX 1.25f
/* An estimate is applied when it divides the pairs' squared residual against
 * no motion by at least this (and the scale is kept when it divides what the
 * shift alone leaves by as much). */
#define GENTRACK_EGO_GAIN 1.0f
/* ... and moves the tracks by at least camera_min_shift mean box heights,
 * or by at least this where it rests on tracks without a velocity yet
 * (a shift association cannot bridge: people walking do not move that far
 * in a frame). */
#define GENTRACK_EGO_MIN_SHIFT_NEW 0.15f

/* Estimates the camera motion of this step (steps nominal frames since the
 * last) from the live tracks and this frame's accepted detections. Writes
 * rep: motion (an affine x' = s x + tx, y' = s y + ty, or kind NONE when
 * the estimate is not applied), source (GENTRACK_CAMERA_FROM_BOXES or
 * _FROM_NONE), the tracks that took part, the pairs that agree and their
 * residual. scratch holds GENTRACK_EGO_BINS^2 floats, order and key d->n
 * entries each (detection scratch: overwritten). Reads the tracks and
 * detections only. */
void gentrack_egomotion_estimate(const gentrack_config *cfg, const gentrack_tracks *tr, const gentrack_dets *d,
                                 float steps, float *scratch, uint32_t *order, float *key,
                                 gentrack_camera_report *rep);

#endif
