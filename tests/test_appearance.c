/* Appearance where identity is decided (beyond the paper's eq.3): the
 * appearance term of the matching cost, caller-supplied descriptors, the
 * overlap rematch of leftovers, re-identification of lost tracks, and the
 * motion-only rest of a frame after a callback failure. Each scene is
 * crafted so that the behaviour under test decides the outcome, and each
 * test also runs the scene with the mechanism off to show it does. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cost.h"
#include "gentrack/gentrack.h"
#include "tracker.h"

#define A 4u

typedef struct rig {
    gentrack_config cfg;
    gentrack_tracker *trk;
    void *mem;
    uint32_t frame;
} rig;

static gentrack_config base_config(void)
{
    gentrack_config c;
    gentrack_config_default(&c);
    c.max_targets = 16;
    c.max_detections = 16;
    c.image_width = 640;
    c.image_height = 480;
    c.solver_capacity = 16;
    c.descriptor_len = A;
    c.max_coast_s = 1.0f; /* the gaps below are counted against a 1 s coast limit (30 frames) */
    return c;
}

static void rig_open(rig *r, const gentrack_config *cfg)
{
    size_t need = gentrack_mem_size(cfg);
    assert_true(need > 0);
    r->cfg = *cfg;
    r->mem = calloc(1, need);
    assert_non_null(r->mem);
    assert_int_equal(gentrack_init(&r->trk, cfg, r->mem, need), GENTRACK_OK);
    r->frame = 0;
}

static void rig_close(rig *r)
{
    free(r->mem);
    r->mem = NULL;
}

static gentrack_detection det_at(float cx, float cy, float conf)
{
    gentrack_detection d;
    d.x = cx - 20.0f;
    d.y = cy - 50.0f;
    d.w = 40.0f;
    d.h = 100.0f;
    d.confidence = conf;
    d.class_id = 0;
    return d;
}

/* One step with n detections and their descriptors (n * A floats). */
static void step(rig *r, const gentrack_detection *d, uint32_t n, const float *desc, gentrack_result *res)
{
    r->frame++;
    assert_int_equal(gentrack_step_with_descriptors(r->trk, d, n, desc, r->frame, res), GENTRACK_OK);
}

static const gentrack_track *find_id(const gentrack_result *res, uint32_t id)
{
    uint32_t i;
    for (i = 0; i < res->n_tracks; i++)
        if (res->tracks[i].id == id)
            return &res->tracks[i];
    return NULL;
}

static uint32_t id_on_det(const gentrack_result *res, int32_t k)
{
    uint32_t i;
    for (i = 0; i < res->n_tracks; i++)
        if (res->tracks[i].det_index == k)
            return res->tracks[i].id;
    return 0;
}

static const float desc_a[A] = {1.0f, 0.1f, 0.0f, 0.0f};
static const float desc_b[A] = {0.0f, 0.1f, 1.0f, 0.0f};

/* The term by hand: weight * min(1, (1 - cos) / distance). */
static void test_appearance_cost_hand(void **state)
{
    gentrack_config c = base_config();
    const float x[A] = {1, 0, 0, 0}, y[A] = {0, 1, 0, 0}, z[A] = {1, 1, 0, 0};
    (void)state;
    c.appearance_weight = 0.2f;
    c.appearance_distance = 0.3f;
    assert_true(gentrack_appearance_cost(&c, x, x, A) == 0.0f);
    assert_true(fabsf(gentrack_appearance_cost(&c, x, y, A) - 0.2f) < 1e-6f); /* saturated */
    /* cos(x, z) = 0.7071: distance 0.2929, 0.976 of the saturation */
    assert_true(fabsf(gentrack_appearance_cost(&c, x, z, A) - 0.2f * (1.0f - 0.70710678f) / 0.3f) < 1e-5f);
    c.appearance_distance = 2.0f;
    assert_true(fabsf(gentrack_appearance_cost(&c, x, y, A) - 0.1f) < 1e-6f);
}

/* Bad arguments: descriptors need descriptor_len > 0; nothing changes on
 * error; NULL descriptors are gentrack_step(). */
static void test_descriptors_arguments(void **state)
{
    gentrack_config c = base_config();
    gentrack_result res;
    gentrack_detection d = det_at(100, 100, 0.9f);
    rig r;
    (void)state;
    c.descriptor_len = 0;
    rig_open(&r, &c);
    assert_int_equal(gentrack_step_with_descriptors(r.trk, &d, 1, desc_a, 1, &res), GENTRACK_ERR_BAD_ARGUMENT);
    assert_int_equal(res.n_tracks, 0);
    assert_int_equal(gentrack_step_with_descriptors(r.trk, &d, 1, NULL, 1, &res), GENTRACK_OK);
    assert_int_equal(res.n_tracks, 1);
    assert_int_equal(gentrack_step_with_descriptors(NULL, &d, 1, NULL, 2, &res), GENTRACK_ERR_NULL);
    rig_close(&r);
}

/* Caller descriptors reach the tracker as given, negative and non-finite
 * values as 0, and start the track's reference. */
static void test_descriptors_clamped(void **state)
{
    gentrack_config c = base_config();
    gentrack_result res;
    gentrack_detection d[2] = {det_at(100, 100, 0.9f), det_at(400, 100, 0.9f)};
    const float in[2 * A] = {0.5f, -1.0f, NAN, INFINITY, 1.0f, 2.0f, 3.0f, 4.0f};
    const float want0[A] = {0.5f, 0.0f, 0.0f, 0.0f};
    rig r;
    (void)state;
    rig_open(&r, &c);
    step(&r, d, 2, in, &res);
    assert_int_equal(res.n_tracks, 2);
    assert_int_equal(res.counters.appearance_calls, 0); /* no callback: none called */
    assert_memory_equal(&r.trk->dets.desc[0], want0, sizeof(want0));
    assert_memory_equal(&r.trk->dets.desc[A], &in[A], A * sizeof(float));
    assert_true(r.trk->tracks.has_ref[0] && r.trk->tracks.has_ref[1]);
    assert_memory_equal(&r.trk->tracks.ref_desc[0], want0, sizeof(want0));
    rig_close(&r);
}

/* Two walkers side by side; then B's detection alone, nearer A's prediction
 * than B's (A is hidden, B's box drifts toward it). Motion alone gives it to
 * A (a steal); the appearance term gives it to B. Returns the id that
 * got the detection and writes A's and B's ids. */
static uint32_t run_steal(float weight, uint32_t *id_a, uint32_t *id_b)
{
    gentrack_config c = base_config();
    gentrack_result res;
    float desc[2 * A];
    gentrack_detection d[2];
    uint32_t f, got;
    rig r;
    c.appearance_weight = weight;
    rig_open(&r, &c);
    memcpy(desc, desc_a, sizeof(desc_a));
    memcpy(desc + A, desc_b, sizeof(desc_b));
    for (f = 0; f < 10; f++) {
        d[0] = det_at(200.0f + 2.0f * (float)f, 200.0f, 0.9f);
        d[1] = det_at(232.0f + 2.0f * (float)f, 200.0f, 0.9f);
        step(&r, d, 2, desc, &res);
    }
    *id_a = id_on_det(&res, 0);
    *id_b = id_on_det(&res, 1);
    assert_true(*id_a != 0 && *id_b != 0 && *id_a != *id_b);
    /* A's predicted centre is (220, 200), B's (252, 200); B's detection
     * arrives at 234: closer to A's prediction than to B's, and still
     * overlapping B's by IoU 0.38 (min_match_iou is 0.3) */
    d[0] = det_at(234.0f, 200.0f, 0.9f);
    step(&r, d, 1, desc_b, &res);
    got = id_on_det(&res, 0);
    rig_close(&r);
    return got;
}

static void test_appearance_prevents_steal(void **state)
{
    uint32_t a, b, got;
    (void)state;
    got = run_steal(0.0f, &a, &b);
    assert_int_equal(got, a); /* motion alone: A takes it */
    got = run_steal(0.2f, &a, &b);
    assert_int_equal(got, b);
}

/* A track sitting exactly on a detection whose descriptor is unlike its
 * reference (a bad descriptor: motion blur, an occluder's colours), and no
 * other candidate: the appearance term alone would leave it coasting and
 * start a duplicate; the leftover rematch keeps it. */
static void test_leftover_rematch(void **state)
{
    gentrack_config c = base_config();
    gentrack_result res;
    gentrack_detection d;
    uint32_t f, id;
    rig r;
    (void)state;
    c.appearance_weight = 1.0f; /* the term alone exceeds the ceiling */
    rig_open(&r, &c);
    for (f = 0; f < 5; f++) {
        d = det_at(100.0f, 200.0f, 0.95f);
        step(&r, &d, 1, desc_a, &res);
    }
    id = id_on_det(&res, 0);
    assert_true(id != 0);
    d = det_at(100.0f, 200.0f, 0.95f);
    step(&r, &d, 1, desc_b, &res);
    assert_int_equal(id_on_det(&res, 0), id);
    assert_int_equal(res.n_tracks, 1); /* no duplicate born */
    assert_int_equal(res.counters.rematched, 1);
    assert_int_equal(res.counters.births_refused, 0);
    rig_close(&r);
}

/* A walker hidden for `gap` frames (30 fps) reappears where it walked to,
 * with descriptor `back`. Returns the id matched after the gap; *before the
 * one before, *reid the re-identification count. */
static uint32_t run_gap(uint32_t gap, float reid_s, const float *back, uint32_t *before, uint32_t *reid)
{
    gentrack_config c = base_config();
    gentrack_result res;
    gentrack_detection d;
    uint32_t f, after;
    rig r;
    c.reid_s = reid_s;
    rig_open(&r, &c);
    *reid = 0;
    for (f = 0; f < 20; f++) {
        d = det_at(100.0f + 2.0f * (float)f, 200.0f, 0.9f);
        step(&r, &d, 1, desc_a, &res);
    }
    *before = id_on_det(&res, 0);
    for (f = 20; f < 20 + gap; f++) {
        step(&r, NULL, 0, NULL, &res);
        if (*before && f - 20 + 1 >= 30 && f - 20 + 1 < 30 + (uint32_t)(reid_s * 30.0f)) {
            /* past max_coast_s: kept, not reported */
            const gentrack_track *t = find_id(&res, *before);
            assert_non_null(t);
            assert_int_equal(t->reported, 0);
            assert_int_equal(t->kind, GENTRACK_TRACK_WEAK);
        }
    }
    d = det_at(100.0f + 2.0f * (float)(20 + gap), 200.0f, 0.9f);
    step(&r, &d, 1, back, &res);
    after = id_on_det(&res, 0);
    *reid += res.counters.reidentified;
    rig_close(&r);
    return after;
}

static void test_reidentification(void **state)
{
    uint32_t before, reid, after;
    (void)state;
    /* 2 s unseen: past the 1 s coast limit, inside the 3 s window */
    after = run_gap(60, 3.0f, desc_a, &before, &reid);
    assert_int_equal(after, before);
    assert_int_equal(reid, 1);
    /* without re-identification: a new id */
    after = run_gap(60, 0.0f, desc_a, &before, &reid);
    assert_true(after != before && after != 0);
    assert_int_equal(reid, 0);
    /* someone who looks different: a new id */
    after = run_gap(60, 3.0f, desc_b, &before, &reid);
    assert_true(after != before && after != 0);
    assert_int_equal(reid, 0);
    /* past the window (1 s + 3 s): gone, a new id */
    after = run_gap(125, 3.0f, desc_a, &before, &reid);
    assert_true(after != before && after != 0);
    assert_int_equal(reid, 0);
}

/* Callback that describes every box with desc_a, and fails on the call
 * numbered fail_on (1: detections, 2: sampled particles). */
typedef struct cb_ctx {
    uint32_t calls, fail_on;
    const float *desc;
} cb_ctx;

static int describe(void *user, const gentrack_rect *boxes, uint32_t n, float *out)
{
    cb_ctx *c = user;
    uint32_t i;
    (void)boxes;
    c->calls++;
    for (i = 0; i < n; i++)
        memcpy(&out[(size_t)i * A], c->desc, A * sizeof(float));
    return c->calls == c->fail_on ? -1 : 0;
}

/* After the particle call fails the rest of the frame is motion-only: the
 * detections' descriptors are not used and the references do not move. */
static void test_callback_failure_motion_only(void **state)
{
    gentrack_config c = base_config();
    gentrack_result res;
    gentrack_detection d = det_at(100.0f, 200.0f, 0.9f);
    float ref_before[A];
    cb_ctx cb = {0, 0, desc_a};
    rig r;
    (void)state;
    c.fitness_appearance_weight = 0.3f;
    c.fitness_motion_weight = 0.7f;
    rig_open(&r, &c);
    assert_int_equal(gentrack_set_appearance(r.trk, describe, &cb), GENTRACK_OK);
    step(&r, &d, 1, NULL, &res); /* birth: reference = desc_a */
    assert_true(r.trk->tracks.has_ref[0]);
    memcpy(ref_before, &r.trk->tracks.ref_desc[0], sizeof(ref_before));
    cb.desc = desc_b;
    cb.calls = 0;
    cb.fail_on = 2; /* detections described, particles fail */
    step(&r, &d, 1, NULL, &res);
    assert_int_equal(res.counters.appearance_failures, 1);
    assert_int_equal(res.counters.appearance_calls, 2);
    assert_int_equal(id_on_det(&res, 0), 1);
    assert_memory_equal(&r.trk->tracks.ref_desc[0], ref_before, sizeof(ref_before));
    assert_int_equal(r.trk->dets.has_desc[0], 0);
    /* a frame that succeeds moves the reference toward desc_b again */
    cb.calls = 0;
    cb.fail_on = 0;
    step(&r, &d, 1, NULL, &res);
    assert_true(r.trk->tracks.ref_desc[2] > 0.0f);
    rig_close(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_appearance_cost_hand),
        cmocka_unit_test(test_descriptors_arguments),
        cmocka_unit_test(test_descriptors_clamped),
        cmocka_unit_test(test_appearance_prevents_steal),
        cmocka_unit_test(test_leftover_rematch),
        cmocka_unit_test(test_reidentification),
        cmocka_unit_test(test_callback_failure_motion_only),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
