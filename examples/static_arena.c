/* The smallest complete use of gentrack: a static arena sized at compile time
 * for a known configuration, no heap anywhere, and a step loop over a few
 * synthetic walkers. Exits 0 when every walker kept one id throughout. */
#include <stdio.h>

#include "gentrack/gentrack.h"

/* A small robot camera: 640x480, at most 32 targets and 64 detections. */
#define T 32
#define D 64
#define S 16
#define H 8
#define IMG_W 640
#define IMG_H 480
#define CELL 8
#define K 32 /* gentrack_solver_side(): min(T, 128) */

static uint64_t arena[GENTRACK_MEM_SIZE_BOUND(T, D, S, H, 0, IMG_W, IMG_H, CELL, K) / 8];

#define WALKERS 3
#define FRAMES 60

/* Walker w at frame f: straight lines, two of them crossing mid-way. */
static gentrack_detection walker(int w, int f)
{
    gentrack_detection d;
    d.w = 40.0f;
    d.h = 100.0f;
    d.x = w == 0 ? 50.0f + 6.0f * (float)f : (w == 1 ? 450.0f - 6.0f * (float)f : 300.0f);
    d.y = w == 0 ? 150.0f : (w == 1 ? 170.0f : 330.0f - 2.0f * (float)f);
    d.confidence = 0.9f;
    d.class_id = 0;
    return d;
}

int main(void)
{
    gentrack_config cfg;
    gentrack_tracker *trk;
    gentrack_status st;
    gentrack_result res;
    gentrack_diagnostics diag;
    uint32_t first_id[WALKERS] = {0, 0, 0};
    int f, w, switches = 0;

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
    for (f = 1; f <= FRAMES; f++) {
        gentrack_detection dets[WALKERS];
        uint32_t t;
        for (w = 0; w < WALKERS; w++)
            dets[w] = walker(w, f);
        st = gentrack_step(trk, dets, WALKERS, (uint32_t)f, &res);
        if (st != GENTRACK_OK) {
            fprintf(stderr, "gentrack_step: %s\n", gentrack_strerror(st));
            return 1;
        }
        /* det_index says which input each track matched: follow the ids */
        for (t = 0; t < res.n_tracks; t++) {
            const gentrack_track *tk = &res.tracks[t];
            if (!tk->reported || tk->det_index < 0)
                continue;
            if (first_id[tk->det_index] == 0)
                first_id[tk->det_index] = tk->id;
            else if (first_id[tk->det_index] != tk->id)
                switches++;
        }
    }
    if (gentrack_get_diagnostics(trk, &diag) != GENTRACK_OK) {
        fprintf(stderr, "gentrack_get_diagnostics failed\n");
        return 1;
    }
    printf("gentrack %s: %d frames, %u live tracks, %d id switches, arena %zu of %zu static bytes\n",
           gentrack_version(), FRAMES, (unsigned)res.n_tracks, switches, diag.arena_bytes, sizeof(arena));
    for (w = 0; w < WALKERS; w++)
        printf("  walker %d -> track %u\n", w, (unsigned)first_id[w]);
    return switches == 0 && res.n_tracks == WALKERS && gentrack_check(trk) == GENTRACK_OK ? 0 : 1;
}
