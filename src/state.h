/* Per-track and per-particle state, structure of arrays, placed in the arena.
 * Tracks are dense: indices 0..n-1 are live, ordered by id (births append,
 * removals compact in place), so every per-frame loop runs over live tracks
 * only. Particle arrays are indexed track * S + s. */
#ifndef GENTRACK_STATE_H
#define GENTRACK_STATE_H

#include <stdint.h>

#include "geometry.h"

/* Neighbours kept per track for the social term (eq.4) and eq.8: the nearest
 * ones within epsilon_nei. */
#define GENTRACK_MAX_NEIGHBOURS 8u

typedef struct gentrack_tracks {
    uint32_t n;                 /* live tracks */
    uint32_t cap;               /* max_targets */
    uint32_t *id;
    gentrack_box *box;          /* X_t: current optimal state */
    gentrack_box *prev;         /* X_{t-1}: state before this frame's update */
    gentrack_box *pred;         /* constant-velocity prediction for this frame */
    float *vel;                 /* V: 4 per track (du, dv, dw, dh) per frame */
    float *pen;                 /* X^pen */
    float *age;                 /* X^age */
    float *conf;                /* last matched detection confidence */
    uint32_t *hits;
    uint32_t *unmatched;        /* l: steps unmatched in a row */
    float *lost;                /* nominal frames (time x frame_rate) since the last match */
    int32_t *det;               /* matched detection this frame (accepted index) or -1 */
    int32_t *cls;
    uint8_t *kind;              /* gentrack_track_kind */
    uint8_t *confirmed;
    uint32_t *cluster;
    uint32_t *group;            /* the track's group id (0: none), kept across frames */
    /* history ring for velocity regression: H boxes per track */
    gentrack_box *hist;
    uint32_t *hist_len;         /* entries in use (<= H) */
    uint32_t *hist_head;        /* index of the newest entry */
    /* PSO global best (eq.2) */
    gentrack_box *gbest;
    float *gbest_fit;
    /* appearance reference descriptor, A per track (A = 0: none) */
    float *ref_desc;
    uint8_t *has_ref;
    /* neighbours (indices into the live tracks), found once per frame */
    uint16_t *nei;              /* GENTRACK_MAX_NEIGHBOURS per track (indices < GENTRACK_MAX_TARGETS_LIMIT) */
    uint8_t *n_nei;
    uint32_t *by_u;             /* scratch of the search: tracks ordered by centre u */
    float *key_u;               /* scratch of the search: the sort key per track */
} gentrack_tracks;

/*
 * The particle kernels (sampling, PSO, the eq.6 pair cost) get an AVX2 clone
 * beside the baseline x86-64 one where the toolchain picks one at load time
 * (GCC or clang on x86-64 ELF systems with ifunc: the C library calls a
 * resolver once); elsewhere, and with -DGENTRACK_NO_CLONES, there is one
 * version. Both clones compute the same floats: IEEE single precision
 * operations, nothing fused (-ffp-contract=off, and AVX2 does not imply FMA),
 * fixed-order sums. The clone only runs the same loops eight lanes wide.
 */
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define GENTRACK_SANITIZED_ 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define GENTRACK_SANITIZED_ 1
#endif
/* (sanitizer runtimes start after ifunc resolvers run: no clones there) */
#if defined(__x86_64__) && defined(__ELF__) && defined(__linux__) && defined(__GNUC__) && \
    !defined(GENTRACK_NO_CLONES) && !defined(GENTRACK_SANITIZED_)
#define GENTRACK_PARTICLE_KERNEL __attribute__((target_clones("avx2", "default"), flatten))
#define GENTRACK_CHUNK_COPY 1
#else
#define GENTRACK_PARTICLE_KERNEL
#define GENTRACK_CHUNK_COPY 0
#endif

/*
 * Where the kernels are cloned (GENTRACK_CHUNK_COPY), the default swarm of
 * one chunk per track (particles = GENTRACK_PARTICLE_CHUNK) also gets its own
 * copy of each kernel with the chunk length a constant: memcpy and memset of
 * a known 64 bytes inline, no loop tails. GCC would then unroll the 16
 * iterations of a particle loop completely before its vectoriser sees the
 * loop, and a select such as bx = f > bfit ? x : bx becomes 16 unpredictable
 * branches; GENTRACK_VECTOR_LOOP before such a loop keeps it a loop, which
 * the vectoriser then runs two 8-lane steps at a time. Same floats either
 * way.
 */
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 8
#define GENTRACK_VECTOR_LOOP _Pragma("GCC unroll 1")
#else
#define GENTRACK_VECTOR_LOOP
#endif

/*
 * Particle positions are kept for every track (the costs of eq.6 read them
 * after PSO). The swarm state (PSO velocity, personal best and its fitness,
 * prior position) lives only while a track's swarm runs: with appearance
 * (descriptor_len > 0) the PSO runs iteration by iteration over all tracks,
 * because the describe callback takes every track's particles at once, so the
 * swarm state is kept per track; without it the PSO runs one track at a time
 * and one track's worth of swarm state is reused (swarm_per_track = 0).
 */
typedef struct gentrack_particles {
    uint32_t per_target;        /* S */
    uint32_t swarm_per_track;   /* 1: swarm arrays hold T * S entries; 0: S */
    float *x[4];                /* position u, v, w, h (T * S) */
    float *vx[4];               /* PSO velocity (swarm) */
    float *bx[4];               /* personal best (swarm) */
    float *bfit;                /* personal best fitness (swarm) */
    float *chunk;               /* 8 x GENTRACK_PARTICLE_CHUNK floats of one chunk's temporaries, in the
                                   arena rather than on the stack: the random draws of sampling and of
                                   the PSO move, the particle sizes of the pair costs (one stage at a
                                   time uses it) */
    float *prev_x[4];           /* position before the last PSO move, f^p (swarm) */
    float *desc;                /* current descriptors, S * A per track */
    float *prev_desc;           /* descriptors at prev_x */
} gentrack_particles;

/* Index of track t's first particle in the swarm arrays. */
static inline uint32_t gentrack_swarm_base(const gentrack_particles *p, uint32_t t)
{
    return p->swarm_per_track ? t * p->per_target : 0u;
}

/* This frame's accepted detections (validated, capped, centre form). */
typedef struct gentrack_dets {
    uint32_t n;
    uint32_t cap;               /* max_detections */
    gentrack_box *box;
    float *conf;
    int32_t *cls;
    uint32_t *src;              /* index into the caller's array */
    int32_t *track;             /* matched track (live index) or -1 */
    float *desc;                /* A per detection */
    uint8_t *has_desc;
} gentrack_dets;

#endif
