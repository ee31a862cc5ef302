/* Tracker placement: size/placement agreement, bad arenas, the invariant
 * checker, reset, and the compile-time size bound. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "gentrack/gentrack.h"
#include "tracker.h"

#define SENTINEL 64u

/* An 8-aligned buffer of n bytes with SENTINEL pattern bytes after it. */
static uint8_t *arena_with_sentinel(size_t n)
{
    uint8_t *p = malloc(n + SENTINEL);
    assert_non_null(p);
    memset(p, 0x5c, n + SENTINEL);
    return p;
}

static void assert_sentinel(const uint8_t *p, size_t n)
{
    size_t i;
    for (i = 0; i < SENTINEL; i++)
        assert_int_equal(p[n + i], 0x5c);
}

static gentrack_config small_config(void)
{
    gentrack_config c;
    gentrack_config_default(&c);
    c.max_targets = 16;
    c.max_detections = 32;
    c.image_width = 640;
    c.image_height = 480;
    c.solver_capacity = 32;
    return c;
}

static void test_init_ok(void **state)
{
    gentrack_config c = small_config();
    gentrack_tracker *trk = (gentrack_tracker *)1;
    gentrack_diagnostics d;
    size_t need = gentrack_mem_size(&c);
    uint8_t *mem = arena_with_sentinel(need);
    (void)state;

    assert_true(need > sizeof(gentrack_tracker));
    assert_int_equal(gentrack_init(&trk, &c, mem, need), GENTRACK_OK);
    assert_ptr_equal(trk, mem);
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    assert_int_equal(gentrack_get_diagnostics(trk, &d), GENTRACK_OK);
    assert_int_equal(d.arena_bytes, need);
    assert_int_equal(d.guard_bytes, GENTRACK_GUARD_BYTES);
    assert_true(d.sub_objects >= 3);
    assert_memory_equal(gentrack_get_config(trk), &c, sizeof(c));
    assert_sentinel(mem, need);
    assert_int_equal(gentrack_reset(trk), GENTRACK_OK);
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    assert_sentinel(mem, need);
    free(mem);
}

static void test_init_bad_arguments(void **state)
{
    gentrack_config c = small_config();
    gentrack_tracker *trk = (gentrack_tracker *)1;
    size_t need = gentrack_mem_size(&c);
    uint8_t *mem = arena_with_sentinel(need + 8);
    uint8_t *copy = malloc(need + 8);
    (void)state;

    assert_non_null(copy);
    memcpy(copy, mem, need + 8);
    assert_int_equal(gentrack_init(NULL, &c, mem, need), GENTRACK_ERR_NULL);
    assert_int_equal(gentrack_init(&trk, NULL, mem, need), GENTRACK_ERR_NULL);
    assert_null(trk);
    trk = (gentrack_tracker *)1;
    assert_int_equal(gentrack_init(&trk, &c, NULL, need), GENTRACK_ERR_NULL);
    assert_null(trk);
    assert_int_equal(gentrack_init(&trk, &c, mem, need - 1), GENTRACK_ERR_MEM_TOO_SMALL);
    assert_int_equal(gentrack_init(&trk, &c, mem, 0), GENTRACK_ERR_MEM_TOO_SMALL);
    assert_int_equal(gentrack_init(&trk, &c, mem + 1, need), GENTRACK_ERR_MEM_MISALIGNED);
    assert_int_equal(gentrack_init(&trk, &c, mem + 4, need), GENTRACK_ERR_MEM_MISALIGNED);
    c.max_targets = 0;
    assert_int_equal(gentrack_init(&trk, &c, mem, need), GENTRACK_ERR_CFG_MAX_TARGETS);
    assert_null(trk);
    /* a failed init leaves the arena untouched */
    assert_memory_equal(mem, copy, need + 8);
    free(copy);
    free(mem);
}

static void test_null_tracker(void **state)
{
    gentrack_diagnostics d;
    (void)state;
    assert_int_equal(gentrack_check(NULL), GENTRACK_ERR_NULL);
    assert_int_equal(gentrack_reset(NULL), GENTRACK_ERR_NULL);
    assert_null(gentrack_get_config(NULL));
    assert_int_equal(gentrack_get_diagnostics(NULL, &d), GENTRACK_ERR_NULL);
}

static void test_check_detects_corruption(void **state)
{
    gentrack_config c = small_config();
    gentrack_tracker *trk;
    gentrack_diagnostics d;
    size_t need = gentrack_mem_size(&c);
    uint8_t *mem = arena_with_sentinel(need);
    (void)state;

    assert_int_equal(gentrack_init(&trk, &c, mem, need), GENTRACK_OK);
    assert_int_equal(gentrack_get_diagnostics(trk, NULL), GENTRACK_ERR_NULL);
    /* a clobbered magic number */
    trk->magic ^= 1u;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    assert_int_equal(gentrack_reset(trk), GENTRACK_ERR_CORRUPT);
    assert_int_equal(gentrack_get_diagnostics(trk, &d), GENTRACK_ERR_CORRUPT);
    trk->magic ^= 1u;
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    /* a clobbered size or pointer */
    trk->arena_size += 8;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->arena_size -= 8;
    trk->grid.bits += 1;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->grid.bits -= 1;
    trk->cfg.max_targets = 0;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->cfg.max_targets = c.max_targets;
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
#if GENTRACK_GUARD_BYTES > 0
    /* one byte written past the occupancy bitset is caught by its guard */
    {
        size_t words = (size_t)trk->grid.rows * trk->grid.words_per_row;
        uint8_t *end = (uint8_t *)(trk->grid.bits + words);
        uint8_t keep = end[0];
        end[0] ^= 0xff;
        assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
        end[0] = keep;
        assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    }
#endif
    free(mem);
}

/* A copied arena is not a tracker: the self pointer no longer matches. */
static void test_moved_arena_rejected(void **state)
{
    gentrack_config c = small_config();
    gentrack_tracker *trk;
    size_t need = gentrack_mem_size(&c);
    uint8_t *a = arena_with_sentinel(need), *b = arena_with_sentinel(need);
    (void)state;
    assert_int_equal(gentrack_init(&trk, &c, a, need), GENTRACK_OK);
    memcpy(b, a, need);
    assert_int_equal(gentrack_check((gentrack_tracker *)b), GENTRACK_ERR_CORRUPT);
    free(a);
    free(b);
}

static void test_two_trackers_independent(void **state)
{
    gentrack_config c1 = small_config(), c2 = small_config();
    gentrack_tracker *t1, *t2;
    size_t n1, n2;
    uint8_t *m1, *m2;
    (void)state;
    c2.max_targets = 24;
    c2.seed = 7;
    n1 = gentrack_mem_size(&c1);
    n2 = gentrack_mem_size(&c2);
    m1 = arena_with_sentinel(n1);
    m2 = arena_with_sentinel(n2);
    assert_int_equal(gentrack_init(&t1, &c1, m1, n1), GENTRACK_OK);
    assert_int_equal(gentrack_init(&t2, &c2, m2, n2), GENTRACK_OK);
    assert_int_equal(gentrack_get_config(t1)->max_targets, 16);
    assert_int_equal(gentrack_get_config(t2)->max_targets, 24);
    assert_true(memcmp(&t1->rng, &t2->rng, sizeof(t1->rng)) != 0);
    assert_int_equal(gentrack_check(t1), GENTRACK_OK);
    assert_int_equal(gentrack_check(t2), GENTRACK_OK);
    assert_sentinel(m1, n1);
    assert_sentinel(m2, n2);
    free(m1);
    free(m2);
}

/* Reset brings the PRNG back to its seeded state. */
static void test_reset_reseeds(void **state)
{
    gentrack_config c = small_config();
    gentrack_tracker *trk;
    gentrack_lanes fresh;
    float draw;
    size_t need = gentrack_mem_size(&c);
    uint8_t *mem = arena_with_sentinel(need);
    (void)state;
    assert_int_equal(gentrack_init(&trk, &c, mem, need), GENTRACK_OK);
    fresh = trk->rng;
    gentrack_lanes_unit(&trk->rng, &draw, 1);
    assert_true(memcmp(&fresh, &trk->rng, sizeof(fresh)) != 0);
    assert_int_equal(gentrack_reset(trk), GENTRACK_OK);
    assert_memory_equal(&fresh, &trk->rng, sizeof(fresh));
    free(mem);
}

static uint64_t splitmix(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static uint32_t pick(uint64_t *s, uint32_t lo, uint32_t hi)
{
    return lo + (uint32_t)(splitmix(s) % (uint64_t)(hi - lo + 1u));
}

/* The compile-time bound for a configuration's capacities. */
static size_t bound_of(const gentrack_config *c)
{
    if (c->assoc_mode == GENTRACK_ASSOC_GLOBAL)
        return GENTRACK_MEM_SIZE_BOUND_GLOBAL(c->max_targets, c->max_detections, c->particles, c->history_len,
                                              c->descriptor_len, c->image_width, c->image_height, c->grid_cell);
    return GENTRACK_MEM_SIZE_BOUND(c->max_targets, c->max_detections, c->particles, c->history_len,
                                   c->descriptor_len, c->image_width, c->image_height, c->grid_cell,
                                   gentrack_solver_side(c));
}

/* GENTRACK_MEM_SIZE_BOUND is never below the real size, is a multiple of 8,
 * exceeds it by at most the header slack and 16 bytes per sub-object (within
 * 10% once the arena passes 32 KiB), and the size grows with every capacity. */
static void test_size_bound_and_monotone(void **state)
{
    const size_t slack = (GENTRACK_HEADER_BOUND - 256u) + 16u * 128u;
    uint64_t seed = 12345;
    double worst = 0.0;
    int i, tight = 0;
    (void)state;
    for (i = 0; i < 4000; i++) {
        gentrack_config c;
        size_t need, bound;
        gentrack_config_default(&c);
        c.max_targets = pick(&seed, 1, 512);
        c.max_detections = pick(&seed, 1, 1024);
        c.particles = pick(&seed, 1, 64);
        c.history_len = pick(&seed, 2, 64);
        c.regression_window = pick(&seed, 1, c.history_len);
        c.descriptor_len = pick(&seed, 0, 1) ? pick(&seed, 1, 512) : 0;
        c.image_width = pick(&seed, 16, 4096);
        c.image_height = pick(&seed, 16, 4096);
        c.grid_cell = pick(&seed, 4, 16);
        c.solver_capacity = pick(&seed, 0, 1) ? pick(&seed, 1, 512) : 0;
        c.assoc_mode = pick(&seed, 0, 3);
        if (gentrack_config_validate(&c) != GENTRACK_OK)
            continue; /* grids too large for 16-bit labels */
        need = gentrack_mem_size(&c);
        assert_true(need > 0);
        bound = bound_of(&c);
        assert_true(bound >= need);
        assert_true(bound % 8u == 0);
        assert_true(bound - need <= slack);
        if (need >= 32768u) {
            const double over = (double)(bound - need) / (double)need;
            assert_true(over <= 0.10);
            worst = over > worst ? over : worst;
            tight++;
        }
        c.max_targets++;
        if (c.max_targets <= GENTRACK_MAX_TARGETS_LIMIT)
            assert_true(gentrack_mem_size(&c) >= need);
        c.max_targets--;
        /* a set solver side that grows (0 means "follow max_targets") */
        if (c.solver_capacity != 0 && c.solver_capacity < GENTRACK_SOLVER_LIMIT)
            c.solver_capacity++;
        assert_true(gentrack_mem_size(&c) >= need);
    }
    assert_true(tight > 1000);
    print_message("bound over gentrack_mem_size: at most %.2f%% (arenas >= 32 KiB)\n", 100.0 * worst);
}

/* The bound is a constant expression a static array can use. */
static uint64_t static_arena[GENTRACK_MEM_SIZE_BOUND(8, 16, 8, 8, 0, 320, 240, 8, 8) / 8];

static void test_static_arena(void **state)
{
    gentrack_config c;
    gentrack_tracker *trk;
    (void)state;
    gentrack_config_default(&c);
    c.max_targets = 8;
    c.max_detections = 16;
    c.particles = 8;
    c.history_len = 8;
    c.regression_window = 4;
    c.image_width = 320;
    c.image_height = 240;
    c.grid_cell = 8; /* solver side: min(8, 128) = 8 */
    assert_int_equal(gentrack_init(&trk, &c, static_arena, sizeof(static_arena)), GENTRACK_OK);
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
}

/* The largest legal capacities give a size, not a wrapped-around small one. */
static void test_absurd_capacities(void **state)
{
    gentrack_config c;
    size_t need;
    (void)state;
    gentrack_config_default(&c);
    c.max_targets = GENTRACK_MAX_TARGETS_LIMIT;
    c.max_detections = GENTRACK_MAX_DETECTIONS_LIMIT;
    c.particles = GENTRACK_PARTICLES_LIMIT;
    c.history_len = GENTRACK_HISTORY_LIMIT;
    c.descriptor_len = GENTRACK_DESCRIPTOR_LIMIT;
    c.solver_capacity = GENTRACK_SOLVER_LIMIT;
    need = gentrack_mem_size(&c);
    if (sizeof(size_t) >= 8) {
        assert_true(need >= (size_t)GENTRACK_SOLVER_LIMIT * 8u);
    } else {
        /* on 32-bit hosts this either fits or is refused as overflow */
        gentrack_tracker *trk;
        uint64_t small[64];
        if (need == 0)
            assert_int_equal(gentrack_init(&trk, &c, small, sizeof(small)), GENTRACK_ERR_OVERFLOW);
    }
}

/* ---- per-stage clock ---------------------------------------------------- */

/* A clock that advances one tick per call, counting its calls. */
typedef struct tick_clock {
    uint64_t now;
    uint32_t calls;
} tick_clock;

static uint64_t tick(void *user)
{
    tick_clock *c = user;
    c->calls++;
    return c->now++;
}

/* Steps ten frames of three walkers; returns the last result. */
static void step_walkers(gentrack_tracker *trk, uint32_t frame, gentrack_result *res)
{
    gentrack_detection d[3];
    uint32_t k;
    memset(d, 0, sizeof(d));
    for (k = 0; k < 3; k++) {
        d[k].x = 50.0f + 120.0f * (float)k + 2.0f * (float)frame;
        d[k].y = 100.0f;
        d[k].w = 30.0f;
        d[k].h = 80.0f;
        d[k].confidence = 0.9f;
        d[k].class_id = 0;
    }
    assert_int_equal(gentrack_step(trk, d, 3, frame, res), GENTRACK_OK);
}

/* Each stage of a cluster-mode step is timed by exactly one lap, so a
 * one-tick-per-call clock gives every stage 1 tick, also with no track to
 * sample (0.2 skipped that lap, one clock read short of the header's
 * count); global mode laps costs and assignment once per problem more. Without a clock nothing is read and the ticks are 0. A clock about
 * to wrap still gives whole ticks (differences modulo 2^64). */
static void test_stage_clock(void **state)
{
    const uint32_t modes[2] = {GENTRACK_ASSOC_AUTO, GENTRACK_ASSOC_GLOBAL};
    uint32_t m;
    (void)state;
    assert_int_equal(gentrack_set_clock(NULL, tick, NULL), GENTRACK_ERR_NULL);
    for (m = 0; m < 2; m++) {
        gentrack_config c = small_config();
        gentrack_tracker *trk;
        gentrack_result res;
        tick_clock clk = {UINT64_MAX - 20u, 0};
        size_t need;
        uint8_t *mem;
        uint32_t f, k;
        c.assoc_mode = modes[m];
        need = gentrack_mem_size(&c);
        mem = arena_with_sentinel(need);
        assert_int_equal(gentrack_init(&trk, &c, mem, need), GENTRACK_OK);
        step_walkers(trk, 1, &res);
        for (k = 0; k < GENTRACK_STAGE_COUNT; k++)
            assert_true(res.stage_ticks[k] == 0);
        assert_int_equal(gentrack_set_clock(trk, tick, &clk), GENTRACK_OK);
        for (f = 2; f <= 10; f++) {
            const uint32_t before = clk.calls;
            uint64_t sum = 0;
            step_walkers(trk, f, &res);
            assert_true(res.n_tracks > 0);
            for (k = 0; k < GENTRACK_STAGE_COUNT; k++)
                sum += res.stage_ticks[k];
            assert_true(sum == (uint64_t)(clk.calls - before - 1u));
            assert_true(res.stage_ticks[GENTRACK_STAGE_INGEST] == 1);
            assert_true(res.stage_ticks[GENTRACK_STAGE_PREDICT] == 1);
            assert_true(res.stage_ticks[GENTRACK_STAGE_SAMPLE] == 1);
            assert_true(res.stage_ticks[GENTRACK_STAGE_PSO] == 1);
            assert_true(res.stage_ticks[GENTRACK_STAGE_UPDATE] == 1);
            if (modes[m] == GENTRACK_ASSOC_GLOBAL) {
                const uint64_t p = res.counters.problems;
                assert_true(p > 0);
                assert_true(res.stage_ticks[GENTRACK_STAGE_GRID] == 0);
                assert_true(res.stage_ticks[GENTRACK_STAGE_COST] == p + 1u);
                assert_true(res.stage_ticks[GENTRACK_STAGE_ASSIGN] == p + 1u);
                assert_int_equal(clk.calls - before, GENTRACK_STAGE_COUNT + 2u * res.counters.problems);
            } else {
                assert_true(res.stage_ticks[GENTRACK_STAGE_GRID] == 1);
                assert_true(res.stage_ticks[GENTRACK_STAGE_COST] == 1);
                assert_true(res.stage_ticks[GENTRACK_STAGE_ASSIGN] == 1);
                assert_int_equal(clk.calls - before, GENTRACK_STAGE_COUNT + 1u);
            }
        }
        /* no tracks, no detections: every stage still gets its lap */
        if (modes[m] != GENTRACK_ASSOC_GLOBAL) {
            uint32_t before;
            assert_int_equal(gentrack_reset(trk), GENTRACK_OK);
            before = clk.calls;
            assert_int_equal(gentrack_step(trk, NULL, 0, 1, &res), GENTRACK_OK);
            assert_int_equal(res.n_tracks, 0);
            assert_int_equal(clk.calls - before, GENTRACK_STAGE_COUNT + 1u);
            assert_true(res.stage_ticks[GENTRACK_STAGE_SAMPLE] == 1);
        }
        /* an error return reads no clock */
        {
            const uint32_t before = clk.calls;
            gentrack_frame f;
            gentrack_frame_init(&f);
            f.time_kind = 99; /* unknown */
            assert_int_equal(gentrack_step_frame(trk, &f, &res), GENTRACK_ERR_BAD_ARGUMENT);
            assert_int_equal(clk.calls, before);
        }
        assert_int_equal(gentrack_set_clock(trk, NULL, &clk), GENTRACK_OK);
        step_walkers(trk, 11, &res);
        for (k = 0; k < GENTRACK_STAGE_COUNT; k++)
            assert_true(res.stage_ticks[k] == 0);
        assert_sentinel(mem, need);
        free(mem);
    }
}


/* A small tracker for the identity tests. */
static gentrack_tracker *open_small(gentrack_config *c, void **mem)
{
    gentrack_tracker *trk;
    size_t need;
    c->max_targets = 8;
    c->max_detections = 8;
    c->image_width = 640;
    c->image_height = 480;
    c->confirm_hits = 1;
    need = gentrack_mem_size(c);
    *mem = malloc(need);
    assert_non_null(*mem);
    assert_int_equal(gentrack_init(&trk, c, *mem, need), GENTRACK_OK);
    return trk;
}

/* Detections of another class never match a track by default (a person
 * and a cart in the same place), unless match_across_classes is set. */
static void test_classes(void **state)
{
    int across;
    (void)state;
    for (across = 0; across <= 1; across++) {
        gentrack_config c;
        gentrack_result r;
        gentrack_detection d = {200, 150, 40, 100, 0.9f, 0};
        void *mem;
        gentrack_tracker *trk;
        uint32_t f;
        gentrack_config_default(&c);
        c.match_across_classes = (uint32_t)across;
        trk = open_small(&c, &mem);
        for (f = 1; f <= 3; f++)
            assert_int_equal(gentrack_step(trk, &d, 1, f, &r), GENTRACK_OK);
        assert_int_equal(r.n_tracks, 1);
        d.class_id = 7; /* the same box, another class */
        assert_int_equal(gentrack_step(trk, &d, 1, 4, &r), GENTRACK_OK);
        if (across) {
            assert_int_equal(r.n_tracks, 1);
            assert_int_equal(r.tracks[0].det_index, 0);
            assert_int_equal(r.tracks[0].class_id, 7);
        } else {
            assert_int_equal(r.n_tracks, 2); /* the person coasts, the cart is born */
            assert_int_equal(r.tracks[0].id, 1);
            assert_int_equal(r.tracks[0].det_index, -1);
            assert_int_equal(r.tracks[1].det_index, 0);
            assert_int_equal(r.tracks[1].class_id, 7);
        }
        free(mem);
    }
}

/* Ids follow id_base + k id_stride; when the next one would pass 2^32 - 1,
 * births stop and are counted, ids are never reused, the tracker goes on. */
static void test_id_base_stride(void **state)
{
    gentrack_config c;
    gentrack_result r;
    gentrack_detection d[3] = {{50, 50, 40, 100, 0.9f, 0}, {250, 50, 40, 100, 0.9f, 0}, {450, 50, 40, 100, 0.9f, 0}};
    void *mem;
    gentrack_tracker *trk;
    (void)state;
    gentrack_config_default(&c);
    c.id_base = 3;
    c.id_stride = 4;
    trk = open_small(&c, &mem);
    assert_int_equal(gentrack_step(trk, d, 3, 1, &r), GENTRACK_OK);
    assert_int_equal(r.n_tracks, 3);
    assert_int_equal(r.tracks[0].id, 3);
    assert_int_equal(r.tracks[1].id, 7);
    assert_int_equal(r.tracks[2].id, 11);
    free(mem);

    gentrack_config_default(&c);
    c.id_base = UINT32_MAX - 5u;
    c.id_stride = 4;
    trk = open_small(&c, &mem);
    assert_int_equal(gentrack_step(trk, d, 3, 1, &r), GENTRACK_OK);
    assert_int_equal(r.n_tracks, 2);
    assert_int_equal(r.tracks[0].id, UINT32_MAX - 5u);
    assert_int_equal(r.tracks[1].id, UINT32_MAX - 1u);
    assert_int_equal(r.counters.ids_exhausted, 1);
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    assert_int_equal(gentrack_step(trk, d, 3, 2, &r), GENTRACK_OK);
    assert_int_equal(r.n_tracks, 2); /* the two keep their ids, the third finds none */
    assert_int_equal(r.tracks[0].id, UINT32_MAX - 5u);
    assert_int_equal(r.tracks[1].id, UINT32_MAX - 1u);
    assert_int_equal(r.counters.ids_exhausted, 1);
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    assert_int_equal(gentrack_reset(trk), GENTRACK_OK); /* reset gives the ids back from id_base */
    assert_int_equal(gentrack_step(trk, d, 1, 1, &r), GENTRACK_OK);
    assert_int_equal(r.tracks[0].id, UINT32_MAX - 5u);
    free(mem);
}


/* A track's history: the newest boxes, oldest first, the last one its
 * current box; cap limits it; unknown ids and NULL arguments are refused. */
static void test_track_history(void **state)
{
    gentrack_config c;
    gentrack_result r;
    gentrack_rect h[16];
    uint32_t n, f;
    void *mem;
    gentrack_tracker *trk;
    (void)state;
    gentrack_config_default(&c);
    trk = open_small(&c, &mem);
    for (f = 1; f <= 5; f++) {
        gentrack_detection d = {100.0f + 10.0f * (float)f, 150, 40, 100, 0.9f, 0};
        assert_int_equal(gentrack_step(trk, &d, 1, f, &r), GENTRACK_OK);
    }
    assert_int_equal(gentrack_track_history(trk, r.tracks[0].id, h, 16, &n), GENTRACK_OK);
    assert_int_equal(n, 5);
    assert_true(h[4].x == r.tracks[0].x && h[4].y == r.tracks[0].y && h[4].w == r.tracks[0].w);
    assert_true(fabsf(h[0].x - 110.0f) < 1e-3f); /* born on the first detection */
    for (f = 1; f < 5; f++)
        assert_true(h[f].x > h[f - 1].x); /* walking right */
    {
        gentrack_rect g[3];
        assert_int_equal(gentrack_track_history(trk, r.tracks[0].id, g, 3, &n), GENTRACK_OK);
        assert_int_equal(n, 3);
        assert_memory_equal(g, &h[2], 3 * sizeof(gentrack_rect));
    }
    for (f = 6; f <= 20; f++) {
        gentrack_detection d = {100.0f + 10.0f * (float)f, 150, 40, 100, 0.9f, 0};
        assert_int_equal(gentrack_step(trk, &d, 1, f, &r), GENTRACK_OK);
    }
    assert_int_equal(gentrack_track_history(trk, r.tracks[0].id, h, 16, &n), GENTRACK_OK);
    assert_int_equal(n, c.history_len); /* the ring holds history_len */
    assert_true(h[n - 1].x == r.tracks[0].x);
    assert_int_equal(gentrack_track_history(trk, 999, h, 16, &n), GENTRACK_ERR_NOT_FOUND);
    assert_int_equal(n, 0);
    assert_int_equal(gentrack_track_history(trk, r.tracks[0].id, NULL, 4, &n), GENTRACK_ERR_NULL);
    assert_int_equal(gentrack_track_history(trk, r.tracks[0].id, h, 4, NULL), GENTRACK_ERR_NULL);
    assert_int_equal(gentrack_track_history(trk, r.tracks[0].id, NULL, 0, &n), GENTRACK_OK);
    assert_int_equal(n, 0);
    free(mem);
}

/* REMOVED events say why and carry the last box. */
static void test_removed_reasons(void **state)
{
    gentrack_config c;
    gentrack_result r;
    gentrack_detection d = {200, 150, 40, 100, 0.9f, 0};
    void *mem;
    gentrack_tracker *trk;
    uint32_t f, e, removed = 0;
    float last_x = 0.0f;
    (void)state;
    gentrack_config_default(&c);
    trk = open_small(&c, &mem); /* confirm_hits 1 */
    trk->cfg.confirm_hits = 3;  /* a tentative track (not a size field) */
    assert_int_equal(gentrack_step(trk, &d, 1, 1, &r), GENTRACK_OK);
    assert_int_equal(gentrack_step(trk, NULL, 0, 2, &r), GENTRACK_OK);
    for (e = 0; e < r.n_events; e++)
        if (r.events[e].kind == GENTRACK_EVENT_REMOVED) {
            assert_int_equal(r.events[e].reason, GENTRACK_REMOVED_TENTATIVE_MISS);
            assert_true(r.events[e].x == 200.0f && r.events[e].w == 40.0f && r.events[e].h == 100.0f);
            removed++;
        } else {
            assert_int_equal(r.events[e].reason, GENTRACK_REMOVED_NONE);
        }
    assert_int_equal(removed, 1);
    trk->cfg.confirm_hits = 1;
    for (f = 3; f <= 6; f++)
        assert_int_equal(gentrack_step(trk, &d, 1, f, &r), GENTRACK_OK);
    for (f = 7; f < 200 && removed < 2; f++) {
        assert_int_equal(gentrack_step(trk, NULL, 0, f, &r), GENTRACK_OK);
        for (e = 0; e < r.n_events; e++)
            if (r.events[e].kind == GENTRACK_EVENT_REMOVED) {
                assert_true(r.events[e].reason == GENTRACK_REMOVED_COAST_LIMIT ||
                            r.events[e].reason == GENTRACK_REMOVED_EXPIRED);
                assert_true(r.events[e].x == last_x);
                removed++;
            }
        if (r.n_tracks == 1)
            last_x = r.tracks[0].x;
    }
    assert_int_equal(removed, 2);
    free(mem);
}

/* Removing one track keeps the others and their order; adding one from
 * another sensor's box gives a confirmed track the next detection matches. */
static void test_remove_and_add(void **state)
{
    gentrack_config c;
    gentrack_result r;
    gentrack_detection d[3] = {{50, 50, 40, 100, 0.9f, 0}, {250, 50, 40, 100, 0.9f, 0}, {450, 50, 40, 100, 0.9f, 0}};
    gentrack_detection bad = {NAN, 0, 40, 100, 0.9f, 0}, other = {300, 300, 40, 100, 0.7f, 2};
    void *mem;
    gentrack_tracker *trk;
    uint32_t id = 123, k;
    (void)state;
    gentrack_config_default(&c);
    trk = open_small(&c, &mem);
    assert_int_equal(gentrack_step(trk, d, 3, 1, &r), GENTRACK_OK);
    assert_int_equal(gentrack_remove_track(trk, 2), GENTRACK_OK);
    assert_int_equal(gentrack_remove_track(trk, 2), GENTRACK_ERR_NOT_FOUND);
    assert_int_equal(gentrack_remove_track(NULL, 2), GENTRACK_ERR_NULL);
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    assert_int_equal(gentrack_step(trk, d, 3, 2, &r), GENTRACK_OK);
    assert_int_equal(r.n_tracks, 3); /* 1 and 3 matched, the middle one born again as 4 */
    assert_int_equal(r.tracks[0].id, 1);
    assert_int_equal(r.tracks[1].id, 3);
    assert_int_equal(r.tracks[2].id, 4);
    assert_int_equal(r.tracks[2].det_index, 1);

    assert_int_equal(gentrack_add_track(trk, &bad, &id), GENTRACK_ERR_BAD_ARGUMENT);
    assert_int_equal(id, 0);
    assert_int_equal(gentrack_add_track(trk, &other, &id), GENTRACK_OK);
    assert_int_equal(id, 5);
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    {
        gentrack_detection all[4] = {d[0], d[1], d[2], other};
        all[3].x += 3.0f;
        assert_int_equal(gentrack_step(trk, all, 4, 3, &r), GENTRACK_OK);
    }
    assert_int_equal(r.n_tracks, 4);
    assert_int_equal(r.tracks[3].id, 5);
    assert_int_equal(r.tracks[3].det_index, 3);
    assert_int_equal(r.tracks[3].class_id, 2);
    assert_true(r.tracks[3].confirmed && r.tracks[3].reported);
    for (k = 0; k < 4; k++) { /* fill the tracker: max_targets 8 */
        gentrack_detection x = {20.0f + 150.0f * (float)k, 400, 30, 60, 0.9f, 0};
        assert_int_equal(gentrack_add_track(trk, &x, NULL), GENTRACK_OK);
    }
    assert_int_equal(gentrack_add_track(trk, &other, &id), GENTRACK_ERR_FULL);
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    free(mem);
}


/* gentrack_check checks what the tracks mean, not only where they are:
 * ids out of order, a kind or a history head out of range, a detection
 * index past its capacity are each CORRUPT, and putting them back is OK. */
static void test_check_meaning(void **state)
{
    gentrack_config c;
    gentrack_result r;
    gentrack_detection d[3] = {{50, 50, 40, 100, 0.9f, 0}, {250, 50, 40, 100, 0.9f, 0}, {450, 50, 40, 100, 0.9f, 0}};
    void *mem;
    gentrack_tracker *trk;
    gentrack_tracks *tr;
    uint32_t keep;
    (void)state;
    gentrack_config_default(&c);
    trk = open_small(&c, &mem);
    assert_int_equal(gentrack_step(trk, d, 3, 1, &r), GENTRACK_OK);
    assert_int_equal(gentrack_step(trk, d, 3, 2, &r), GENTRACK_OK);
    tr = &trk->tracks;
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    keep = tr->id[1];
    tr->id[1] = tr->id[0];
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    tr->id[1] = 1000; /* at or above the next id */
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    tr->id[1] = keep;
    tr->kind[2] = 7;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    tr->kind[2] = GENTRACK_TRACK_STRONG;
    tr->hist_head[0] = c.history_len;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    tr->hist_head[0] = 0;
    tr->det[0] = (int32_t)c.max_detections;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    tr->det[0] = 0;
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    assert_int_equal(gentrack_step(trk, d, 3, 3, &r), GENTRACK_OK);
    free(mem);
}

/* gentrack_check compares the header member by member with what the layout
 * puts there: every pointer (the groups' too, which 0.1's memcmp of a few
 * sub-structs never saw), every constant and every count, and never the
 * padding between them. */
static void test_check_members(void **state)
{
    gentrack_config c;
    gentrack_result r;
    gentrack_detection d[2] = {{50, 50, 40, 100, 0.9f, 0}, {100, 60, 40, 100, 0.9f, 0}};
    void *mem;
    gentrack_tracker *trk;
    uint32_t keep;
    float *fkeep;
    (void)state;
    gentrack_config_default(&c);
    trk = open_small(&c, &mem);
    assert_int_equal(gentrack_step(trk, d, 2, 1, &r), GENTRACK_OK);
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    trk->groups.gid += 1;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->groups.gid -= 1;
    fkeep = trk->particles.x[3];
    trk->particles.x[3] = trk->particles.x[2];
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->particles.x[3] = fkeep;
    trk->out_group_events = NULL;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->out_group_events = (gentrack_group_event *)(void *)trk->out_events; /* wrong, not NULL */
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    assert_int_equal(gentrack_reset(trk), GENTRACK_ERR_CORRUPT);
    free(mem);

    trk = open_small(&c, &mem);
    assert_int_equal(gentrack_step(trk, d, 2, 1, &r), GENTRACK_OK);
    keep = trk->event_cap;
    trk->event_cap = keep + 1;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->event_cap = keep;
    trk->assoc.ws_size += 1;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->assoc.ws_size -= 1;
    trk->grid.label_cap += 1;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->grid.label_cap -= 1;
    keep = trk->clusters.n;
    trk->clusters.n = trk->clusters.cap + 1;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->clusters.n = keep;
    keep = trk->grid.n_labels;
    trk->grid.n_labels = trk->grid.label_cap + 1;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->grid.n_labels = keep;
    keep = trk->groups.n_prev;
    trk->groups.n_prev = trk->tracks.cap + 1;
    assert_int_equal(gentrack_check(trk), GENTRACK_ERR_CORRUPT);
    trk->groups.n_prev = keep;
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    /* put back, the tracker steps on */
    assert_int_equal(gentrack_step(trk, d, 2, 2, &r), GENTRACK_OK);
    free(mem);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_ok),
        cmocka_unit_test(test_init_bad_arguments),
        cmocka_unit_test(test_null_tracker),
        cmocka_unit_test(test_check_detects_corruption),
        cmocka_unit_test(test_moved_arena_rejected),
        cmocka_unit_test(test_two_trackers_independent),
        cmocka_unit_test(test_reset_reseeds),
        cmocka_unit_test(test_stage_clock),
        cmocka_unit_test(test_size_bound_and_monotone),
        cmocka_unit_test(test_static_arena),
        cmocka_unit_test(test_absurd_capacities),
        cmocka_unit_test(test_classes),
        cmocka_unit_test(test_id_base_stride),
        cmocka_unit_test(test_track_history),
        cmocka_unit_test(test_removed_reasons),
        cmocka_unit_test(test_remove_and_add),
        cmocka_unit_test(test_check_meaning),
        cmocka_unit_test(test_check_members),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
