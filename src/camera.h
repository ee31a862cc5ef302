/* Ego-motion compensation (gentrack 0.2, beyond the paper): the caller's
 * camera motion between two frames applied to the tracks before anything
 * else, as BoT-SORT's camera-motion compensation, but supplied by the caller
 * (a robot knows its odometry; the demo estimates it from images). */
#ifndef GENTRACK_CAMERA_H
#define GENTRACK_CAMERA_H

#include "gentrack/gentrack.h"
#include "state.h"

/* 1 when c is a motion the tracker can apply: a known kind, finite values,
 * and (affine, or a homography at the image centre cx, cy) a linear part
 * with determinant above 1e-6 (not singular, not a mirror) and, for a
 * homography, a positive denominator there. GENTRACK_CAMERA_NONE is valid.
 * Constant time. */
int gentrack_camera_valid(const gentrack_camera_motion *c, float cx, float cy);

/* Maps one box through c (centre mapped, sides scaled by the lengths the
 * map's Jacobian gives the image axes at the centre) and, when v is not
 * NULL, its velocity (centre by the Jacobian, sizes by the same scales).
 * Returns 0, leaving both alone, when the centre is on or past a
 * homography's horizon or a result is not finite. */
int gentrack_camera_map_box(const gentrack_camera_motion *c, gentrack_box *b, float v[4]);

/* Applies c to every live track: box, previous box, velocity and history.
 * A track one of whose boxes cannot be mapped is left whole and counted.
 * Returns the number of such tracks. Linear in tracks x history. */
uint32_t gentrack_camera_apply(const gentrack_camera_motion *c, gentrack_tracks *tr, uint32_t history_len);

#endif
