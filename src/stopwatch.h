/* Per-stage times of one step from the caller's clock (gentrack_set_clock).
 * Without a clock every call is a test of one pointer. */
#ifndef GENTRACK_STOPWATCH_H
#define GENTRACK_STOPWATCH_H

#include "gentrack/gentrack.h"

typedef struct gentrack_stopwatch {
    gentrack_clock_fn fn;   /* NULL: no clock, nothing is read */
    void *user;
    uint64_t last;          /* clock at the previous lap */
    uint64_t *ticks;        /* GENTRACK_STAGE_COUNT sums (the result's stage_ticks) */
} gentrack_stopwatch;

static inline void gentrack_stopwatch_start(gentrack_stopwatch *w, gentrack_clock_fn fn, void *user,
                                            uint64_t *ticks)
{
    w->fn = fn;
    w->user = user;
    w->ticks = ticks;
    w->last = fn ? fn(user) : 0u;
}

/* The time since the previous lap goes to stage; differences wrap modulo
 * 2^64, so a wrapping counter is fine. */
static inline void gentrack_lap(gentrack_stopwatch *w, gentrack_stage stage)
{
    if (w != NULL && w->fn != NULL) {
        const uint64_t now = w->fn(w->user);
        w->ticks[stage] += now - w->last;
        w->last = now;
    }
}

#endif
