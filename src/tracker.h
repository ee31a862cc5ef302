/* The tracker object as laid out in the caller's arena. Internal. */
#ifndef GENTRACK_TRACKER_H
#define GENTRACK_TRACKER_H

#include <stddef.h>
#include <stdint.h>

#include "arena.h"
#include "gentrack/gentrack.h"
#include "grid.h"
#include "prng.h"

#define GENTRACK_MAGIC 0x47544b33u /* "GTK3" */

struct gentrack_tracker {
    uint32_t magic;
    uint32_t sub_objects;
    size_t arena_size;          /* bytes laid out, = gentrack_mem_size(&cfg) */
    const void *arena;          /* the caller's buffer; the tracker starts there */
    gentrack_config cfg;
    gentrack_rng rng;
    gentrack_grid grid;         /* eq.11 occupancy grid and labels */
    void *assign_ws;            /* linear assignment workspace */
    size_t assign_ws_size;
};

#endif
