/* The tracker object as laid out in the caller's arena. Internal. */
#ifndef GENTRACK_TRACKER_H
#define GENTRACK_TRACKER_H

#include <stddef.h>
#include <stdint.h>

#include "arena.h"
#include "associate.h"
#include "cluster.h"
#include "gentrack/gentrack.h"
#include "grid.h"
#include "groups.h"
#include "prng.h"
#include "state.h"

#define GENTRACK_MAGIC 0x47544b33u /* "GTK3" */

struct gentrack_tracker {
    uint32_t magic;
    uint32_t sub_objects;
    size_t arena_size;          /* bytes laid out, = gentrack_mem_size(&cfg) */
    const void *arena;          /* the caller's buffer; the tracker starts there */
    gentrack_config cfg;
    gentrack_lanes rng;
    uint32_t next_id;           /* the next track id (id_base + k id_stride); 0: none left. Never reused */
    uint32_t frames;            /* steps since init or reset */
    uint32_t last_frame;        /* label of the last step */
    uint32_t last_clock_ms;     /* clock of the last step that gave one */
    uint32_t has_clock;         /* 1 when last_clock_ms holds one */
    float steps;                /* nominal frames the current step advances */
    gentrack_describe_fn describe;
    void *describe_user;
    gentrack_clock_fn clock;        /* per-stage times (NULL: none) */
    void *clock_user;

    gentrack_tracks tracks;
    gentrack_particles particles;
    gentrack_dets dets;
    gentrack_assoc_scratch assoc;
    gentrack_clusters clusters;
    gentrack_grid grid;         /* eq.11 occupancy grid and labels */
    gentrack_groups groups;     /* groups across frames (cluster modes) */
    gentrack_group_event *out_group_events; /* group_event_cap (cluster modes) */
    uint32_t group_event_cap;
    uint32_t *det_heap;         /* max_detections: top-confidence selection */
    float *score_state;         /* GENTRACK_SCORE_STATE: the auto score scale (scores.h) */
    uint8_t *remove;            /* max_targets */
    gentrack_rect *boxes;       /* max_targets * particles boxes for the callback (A > 0) */
    gentrack_track *out_tracks; /* max_targets */
    gentrack_event *out_events; /* event_cap */
    uint32_t event_cap;
};

#endif
