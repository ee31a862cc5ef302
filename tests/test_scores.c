/* A detector's scores as confidences (score_scale, score_quantile,
 * src/scores.c): probabilities pass as they are, a detector with its own
 * scale is read relative to its running quantile so that the scale does not
 * decide the result, a fixed scale divides, the state is saved, reset and
 * checked. Scenes use the tests' own PRNG with fixed seeds. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "gentrack/gentrack.h"
#include "test_util.h"
#include "tracker.h"

#define WALKERS 8
#define FRAMES 120
#define MAX_STEPS 200

static gentrack_config score_config(float scale)
{
    gentrack_config c = t_config(32, 32, 640, 480);
    c.frame_rate = 15.0f;
    c.seed = 21;
    c.score_scale = scale;
    return c;
}

/* Eight walkers; every frame's scores come from lo..hi (times mult), with a
 * walker now and then missed; the same seed gives the same scene. */
static uint32_t scene_frame(uint64_t *rng, uint32_t f, float lo, float hi, float mult, gentrack_detection *d)
{
    uint32_t k, n = 0;
    for (k = 0; k < WALKERS; k++) {
        const float s = sm_range(rng, lo, hi);
        const int missed = sm_next(rng) % 12u == 0u;
        if (missed)
            continue;
        d[n].x = 20.0f + 75.0f * (float)k + (k % 2 ? 1.5f : -1.5f) * (float)f * 0.5f;
        d[n].y = 100.0f + 40.0f * (float)(k % 3);
        d[n].w = 36.0f;
        d[n].h = 90.0f;
        d[n].confidence = s * mult;
        d[n].class_id = 0;
        n++;
    }
    return n;
}

typedef struct trace {
    gentrack_track tracks[MAX_STEPS][32];
    uint32_t n[MAX_STEPS];
} trace;

static void run(const gentrack_config *cfg, float lo, float hi, float mult, trace *out)
{
    const size_t need = gentrack_mem_size(cfg);
    uint8_t *mem = t_alloc(need, 1);
    gentrack_tracker *trk;
    uint64_t rng = 77;
    uint32_t f;
    assert_int_equal(gentrack_init(&trk, cfg, mem, need), GENTRACK_OK);
    for (f = 1; f <= FRAMES; f++) {
        gentrack_detection d[WALKERS];
        gentrack_result r;
        const uint32_t n = scene_frame(&rng, f, lo, hi, mult, d);
        assert_int_equal(gentrack_step(trk, d, n, f, &r), GENTRACK_OK);
        out->n[f - 1] = r.n_tracks;
        memcpy(out->tracks[f - 1], r.tracks, r.n_tracks * sizeof(gentrack_track));
    }
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    t_free(mem);
}

static void assert_same(const trace *a, const trace *b)
{
    uint32_t f;
    for (f = 0; f < FRAMES; f++) {
        assert_int_equal(a->n[f], b->n[f]);
        assert_memory_equal(a->tracks[f], b->tracks[f], a->n[f] * sizeof(gentrack_track));
    }
}

/* Scores that are probabilities: the auto scale is 1, bit for bit the
 * tracker of score_scale 1. */
static void test_probabilities_as_they_are(void **state)
{
    trace *a = t_alloc(sizeof(trace), 1), *b = t_alloc(sizeof(trace), 1);
    gentrack_config auto_cfg = score_config(0.0f), one = score_config(1.0f);
    (void)state;
    run(&auto_cfg, 0.05f, 1.0f, 1.0f, a);
    run(&one, 0.05f, 1.0f, 1.0f, b);
    assert_same(a, b);
    t_free(a);
    t_free(b);
}

/* A detector with its own scale (ACF's, -1 to 100): the same scene with
 * every score times 4 or a quarter gives the same tracks (powers of two:
 * every division and step of the running quantile is exact), and not the
 * tracks of clamping the scores to [0, 1]. */
static void test_scale_does_not_decide(void **state)
{
    trace *a = t_alloc(sizeof(trace), 1), *b = t_alloc(sizeof(trace), 1), *c = t_alloc(sizeof(trace), 1);
    gentrack_config cfg = score_config(0.0f), clamp = score_config(1.0f);
    uint32_t f, t, differ = 0;
    (void)state;
    run(&cfg, -1.0f, 100.0f, 1.0f, a);
    run(&cfg, -1.0f, 100.0f, 4.0f, b);
    assert_same(a, b);
    run(&cfg, -1.0f, 100.0f, 0.25f, b);
    assert_same(a, b);
    run(&clamp, -1.0f, 100.0f, 1.0f, c);
    for (f = 0; f < FRAMES && !differ; f++)
        for (t = 0; t < a->n[f] && t < c->n[f]; t++)
            differ |= a->tracks[f][t].confidence != c->tracks[f][t].confidence;
    assert_true(differ);
    t_free(a);
    t_free(b);
    t_free(c);
}

/* Uniform scores in [0, 200] and a probe of 75 (an eighth of the scores):
 * the running quantile settles near their 75th percentile, 143, so the
 * probe reads as a confidence near 0.52 (the reported confidences are those
 * of the matched detections; the estimate wanders by a few per cent). */
static void test_running_quantile_settles(void **state)
{
    gentrack_config cfg = score_config(0.0f);
    const size_t need = gentrack_mem_size(&cfg);
    uint8_t *mem = t_alloc(need, 1);
    gentrack_tracker *trk;
    uint64_t rng = 5;
    cfg.birth_confidence = 0.3f; /* the probe (about 0.5) starts a track */
    cfg.score_floor = 0.0f;      /* the quantile alone */
    uint32_t f, t;
    float seen = -1.0f;
    (void)state;
    assert_int_equal(gentrack_init(&trk, &cfg, mem, need), GENTRACK_OK);
    for (f = 1; f <= 400; f++) {
        gentrack_detection d[WALKERS + 1];
        gentrack_result r;
        uint32_t n = scene_frame(&rng, f % 100u, 0.0f, 200.0f, 1.0f, d);
        /* a probe of score 75 at a place of its own */
        d[n] = (gentrack_detection){560.0f, 380.0f, 36.0f, 90.0f, 75.0f, 0};
        n++;
        assert_int_equal(gentrack_step(trk, d, n, f, &r), GENTRACK_OK);
        for (t = 0; t < r.n_tracks; t++)
            if (r.tracks[t].det_index == (int32_t)(n - 1u))
                seen = r.tracks[t].confidence;
    }
    print_message("a score of 75 among uniform 0..200: confidence %.3f\n", (double)seen);
    assert_true(seen > 0.44f && seen < 0.62f);
    t_free(mem);
}

/* Five boxes apart with these scores, one step in which every box starts a
 * track: each track's confidence must be want[] of its box. The tracker
 * lives in *mem (the caller frees it). */
static gentrack_tracker *step_five(gentrack_config cfg, const float *scores, const float *want, uint8_t **mem)
{
    size_t need;
    gentrack_tracker *trk;
    gentrack_detection d[5];
    gentrack_result r;
    uint32_t k, t;
    cfg.birth_confidence = 0.0f; /* every box starts a track */
    need = gentrack_mem_size(&cfg);
    *mem = t_alloc(need, 1);
    assert_int_equal(gentrack_init(&trk, &cfg, *mem, need), GENTRACK_OK);
    for (k = 0; k < 5; k++)
        d[k] = (gentrack_detection){20.0f + 120.0f * (float)k, 100.0f, 40.0f, 100.0f, scores[k], 0};
    assert_int_equal(gentrack_step(trk, d, 5, 1, &r), GENTRACK_OK);
    assert_int_equal(r.n_tracks, 5);
    for (t = 0; t < r.n_tracks; t++)
        assert_near(r.tracks[t].confidence, want[r.tracks[t].det_index], 1e-6);
    return trk;
}

/* A fixed scale divides and clamps. */
static void test_fixed_scale(void **state)
{
    static const float scores[] = {25.0f, 100.0f, -3.0f, 50.0f, 12.5f};
    static const float want[] = {0.5f, 1.0f, 0.0f, 1.0f, 0.25f};
    uint8_t *mem;
    gentrack_tracker *trk = step_five(score_config(50.0f), scores, want, &mem);
    /* a box from another sensor is read the same way */
    const gentrack_detection box = {20.0f, 300.0f, 40.0f, 100.0f, 10.0f, 0};
    gentrack_result r;
    uint32_t id, t;
    (void)state;
    assert_int_equal(gentrack_add_track(trk, &box, &id), GENTRACK_OK);
    assert_int_equal(gentrack_step(trk, &box, 0, 2, &r), GENTRACK_OK);
    for (t = 0; t < r.n_tracks; t++)
        if (r.tracks[t].id == id)
            assert_feq(r.tracks[t].confidence, 0.2f);
    t_free(mem);
}

/* Scores on their own scale: a score of 0 reads as score_floor, the running
 * quantile as 1, in between linearly. The first such frame starts the
 * quantile at the mean of its positive scores, 20 here. */
static void test_floor(void **state)
{
    static const float scores[] = {10.0f, 30.0f, 0.0f, -10.0f, 20.0f};
    static const float want[] = {0.65f, 1.0f, 0.3f, 0.0f, 1.0f};
    uint8_t *mem;
    (void)state;
    assert_near(score_config(0.0f).score_floor, 0.3f, 0.0);
    (void)step_five(score_config(0.0f), scores, want, &mem);
    t_free(mem);
}

/* Out-of-range settings are refused with their code. */
static void test_bad_settings(void **state)
{
    static const float scales[] = {-1.0f, 2e6f, NAN, INFINITY, -0.0f};
    static const float quantiles[] = {0.0f, 1.0001f, -0.5f, NAN, 1.5f};
    gentrack_config c = score_config(0.0f);
    uint32_t i;
    (void)state;
    for (i = 0; i < 4; i++) {
        c = score_config(scales[i]);
        assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_SCORES);
    }
    c = score_config(scales[4]); /* -0 is 0: auto */
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    c = score_config(1e6f);
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    for (i = 0; i < 5; i++) {
        c = score_config(0.0f);
        c.score_quantile = quantiles[i];
        assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_SCORES);
    }
    c.score_quantile = 1.0f; /* (0, 1]: 1 follows the highest scores */
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    c.score_floor = 1.0f; /* [0, 1): 1 would make every score certain */
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_SCORES);
    c.score_floor = -0.01f;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_SCORES);
    c.score_floor = NAN;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_SCORES);
    c.score_floor = 0.0f;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    assert_non_null(strstr(gentrack_strerror(GENTRACK_ERR_CFG_SCORES), "score_scale"));
}

/* The running quantile is state: a tracker saved half-way and restored goes
 * on exactly as the one that ran through; reset forgets it; a damaged state
 * fails the check. */
static void test_state_saved_reset_checked(void **state)
{
    gentrack_config cfg = score_config(0.0f);
    const size_t need = gentrack_mem_size(&cfg);
    uint8_t *m1 = t_alloc(need, 1), *m2 = t_alloc(need, 1), *img;
    gentrack_tracker *a, *b;
    gentrack_detection d[WALKERS];
    gentrack_result ra, rb;
    uint64_t rng = 9, rng2;
    size_t size, written;
    uint32_t f, n;
    (void)state;
    assert_int_equal(gentrack_init(&a, &cfg, m1, need), GENTRACK_OK);
    for (f = 1; f <= 40; f++) {
        n = scene_frame(&rng, f, -1.0f, 90.0f, 1.0f, d);
        assert_int_equal(gentrack_step(a, d, n, f, &ra), GENTRACK_OK);
    }
    assert_true(a->score_state[1] == 1.0f && a->score_state[0] > 1.0f);
    size = gentrack_save_size(a);
    img = t_alloc(size, 0);
    assert_int_equal(gentrack_save(a, img, size, &written), GENTRACK_OK);
    assert_int_equal(gentrack_restore(&b, img, written, m2, need), GENTRACK_OK);
    rng2 = rng;
    for (f = 41; f <= 80; f++) {
        n = scene_frame(&rng, f, -1.0f, 90.0f, 1.0f, d);
        assert_int_equal(gentrack_step(a, d, n, f, &ra), GENTRACK_OK);
        n = scene_frame(&rng2, f, -1.0f, 90.0f, 1.0f, d);
        assert_int_equal(gentrack_step(b, d, n, f, &rb), GENTRACK_OK);
        assert_int_equal(ra.n_tracks, rb.n_tracks);
        assert_memory_equal(ra.tracks, rb.tracks, ra.n_tracks * sizeof(gentrack_track));
    }
    assert_int_equal(gentrack_reset(a), GENTRACK_OK);
    assert_true(a->score_state[0] == 0.0f && a->score_state[1] == 0.0f);
    a->score_state[0] = -5.0f; /* a stray write */
    a->score_state[1] = 1.0f;
    assert_int_equal(gentrack_check(a), GENTRACK_ERR_CORRUPT);
    t_free(img);
    t_free(m1);
    t_free(m2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_probabilities_as_they_are, teardown),
        cmocka_unit_test_teardown(test_scale_does_not_decide, teardown),
        cmocka_unit_test_teardown(test_running_quantile_settles, teardown),
        cmocka_unit_test_teardown(test_fixed_scale, teardown),
        cmocka_unit_test_teardown(test_floor, teardown),
        cmocka_unit_test_teardown(test_bad_settings, teardown),
        cmocka_unit_test_teardown(test_state_saved_reset_checked, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
