/* Compile-time switches that leave features out of the library, for
 * firmware that does not use them (docs/porting.md, "Leaving features out").
 * Define them when compiling the library's sources (meson: -Dleave_out=...):
 *
 *   GENTRACK_NO_APPEARANCE   descriptors, the describe callback, the
 *                            appearance cost, re-identification
 *   GENTRACK_NO_GROUPS       groups of tracks (group_min_tracks must be 0)
 *   GENTRACK_NO_CAMERA       camera motion in gentrack_frame
 *   GENTRACK_NO_GLOBAL_ASSOC GENTRACK_ASSOC_GLOBAL
 *   GENTRACK_NO_CAMERA_ESTIMATE camera motion estimated from the boxes
 *                            (camera_estimate must be off); a build without
 *                            camera motion has no estimate either
 *
 * A call or configuration that needs a feature left out gets
 * GENTRACK_ERR_UNSUPPORTED; gentrack_features() says what a build has. The
 * public structs do not change, so an application needs none of the macros.
 * Code tests GENTRACK_HAS_* in ordinary if statements: every branch is still
 * compiled (and checked by the compiler) in every build, and the optimiser
 * drops what a switch leaves out.
 */
#ifndef GENTRACK_SWITCHES_H
#define GENTRACK_SWITCHES_H

#ifdef GENTRACK_NO_APPEARANCE
#define GENTRACK_HAS_APPEARANCE 0
#else
#define GENTRACK_HAS_APPEARANCE 1
#endif

#ifdef GENTRACK_NO_GROUPS
#define GENTRACK_HAS_GROUPS 0
#else
#define GENTRACK_HAS_GROUPS 1
#endif

#ifdef GENTRACK_NO_CAMERA
#define GENTRACK_HAS_CAMERA 0
#else
#define GENTRACK_HAS_CAMERA 1
#endif

#ifdef GENTRACK_NO_GLOBAL_ASSOC
#define GENTRACK_HAS_GLOBAL_ASSOC 0
#else
#define GENTRACK_HAS_GLOBAL_ASSOC 1
#endif

#if defined(GENTRACK_NO_CAMERA_ESTIMATE) || defined(GENTRACK_NO_CAMERA)
#define GENTRACK_HAS_CAMERA_ESTIMATE 0
#else
#define GENTRACK_HAS_CAMERA_ESTIMATE 1
#endif

#ifdef GENTRACK_NO_STATUS_STRINGS
#define GENTRACK_HAS_STATUS_STRINGS 0
#else
#define GENTRACK_HAS_STATUS_STRINGS 1
#endif

#endif
