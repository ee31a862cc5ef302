/* The smallest complete use of gentrack: a static arena sized at compile time
 * for a known configuration, no heap anywhere. Returns 0 on success. */
#include <stdio.h>

#include "gentrack/gentrack.h"

/* A small robot camera: 640x480, at most 32 targets and 64 detections. */
#define T 32
#define D 64
#define S 16
#define H 16
#define IMG_W 640
#define IMG_H 480
#define CELL 8
#define K 64

static uint64_t arena[GENTRACK_MEM_SIZE_BOUND(T, D, S, H, 0, IMG_W, IMG_H, CELL, K) / 8];

int main(void)
{
    gentrack_config cfg;
    gentrack_tracker *trk;
    gentrack_status st;
    gentrack_diagnostics diag;

    gentrack_config_default(&cfg);
    cfg.max_targets = T;
    cfg.max_detections = D;
    cfg.particles = S;
    cfg.history_len = H;
    cfg.image_width = IMG_W;
    cfg.image_height = IMG_H;
    cfg.grid_cell = CELL;
    cfg.solver_capacity = K;

    st = gentrack_init(&trk, &cfg, arena, sizeof(arena));
    if (st != GENTRACK_OK) {
        fprintf(stderr, "gentrack_init: %s\n", gentrack_strerror(st));
        return 1;
    }
    gentrack_get_diagnostics(trk, &diag);
    printf("gentrack %s: tracker placed in a static arena of %zu bytes (%zu used, %u sub-objects)\n",
           gentrack_version(), sizeof(arena), diag.arena_bytes, (unsigned)diag.sub_objects);
    return gentrack_check(trk) == GENTRACK_OK ? 0 : 1;
}
