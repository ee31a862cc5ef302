/* Camera motion estimated from the boxes (camera_estimate, src/egomotion.c):
 * people standing still under a camera that pans back and forth or zooms,
 * with no motion given, keep their ids; a crowd walking one way on a still
 * camera is not taken for a moving camera; what a step applied is reported.
 * Scenes are drawn with the tests' own PRNG (fixed seeds). */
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

#define PEOPLE 6
#define MAX_PEOPLE 12
#define MAX_IDS 4096

/* One person in the world (image coordinates of a still camera at frame 0):
 * top-left x, y, size, and velocity in pixels per frame. */
typedef struct person {
    float x, y, w, h, vx;
} person;

/* The camera at frame f: the image is the world shifted by -shift and
 * zoomed by zoom about the image centre. */
typedef struct view {
    float shift, zoom;
} view;

typedef struct scene {
    person p[MAX_PEOPLE];
    uint32_t n;
    float noise;       /* detection noise: +-noise pixels on the corner, +-2 noise % on the sides */
    uint64_t rng;
} scene;

typedef struct run_stats {
    uint32_t ids;            /* distinct ids of confirmed tracks matched to a person */
    uint32_t estimated;      /* steps that applied an estimate (source FROM_BOXES) */
    uint32_t steps;
    uint32_t matched;        /* person-frames matched by a confirmed track */
} run_stats;

/* camera_min_shift of the scenes' trackers (test_settings changes it) */
static float min_shift = 0.05f;

static gentrack_config ego_config(uint32_t estimate)
{
    gentrack_config c = t_config(32, 64, 640, 480);
    c.frame_rate = 15.0f;
    c.seed = 11;
    c.camera_estimate = estimate;
    c.camera_min_shift = min_shift;
    return c;
}

/* Six people standing still in two rows across the middle of the view. */
static void still_people(scene *s, float noise, uint64_t seed)
{
    uint32_t k;
    memset(s, 0, sizeof(*s));
    s->n = PEOPLE;
    s->noise = noise;
    s->rng = seed;
    for (k = 0; k < PEOPLE; k++) {
        s->p[k].x = 180.0f + 90.0f * (float)(k % 3) + (k >= 3 ? 45.0f : 0.0f);
        s->p[k].y = k < 3 ? 110.0f : 260.0f;
        s->p[k].w = 40.0f;
        s->p[k].h = 100.0f;
    }
}

/* The detections of frame f seen through view v (person k is detection k). */
static uint32_t detect(scene *s, uint32_t f, const view *v, gentrack_detection *d)
{
    const float cx = 320.0f, cy = 240.0f;
    uint32_t k;
    for (k = 0; k < s->n; k++) {
        const person *p = &s->p[k];
        const float wx = p->x + p->vx * (float)f - v->shift, wy = p->y;
        d[k].x = cx + (wx - cx) * v->zoom + sm_range(&s->rng, -s->noise, s->noise);
        d[k].y = cy + (wy - cy) * v->zoom + sm_range(&s->rng, -s->noise, s->noise);
        d[k].w = p->w * v->zoom * (1.0f + 0.02f * sm_range(&s->rng, -s->noise, s->noise));
        d[k].h = p->h * v->zoom * (1.0f + 0.02f * sm_range(&s->rng, -s->noise, s->noise));
        d[k].confidence = 0.9f;
        d[k].class_id = 0;
    }
    return s->n;
}

/* A camera panning back and forth at speed pixels per frame from the first
 * frame, turning every `half` frames (a triangle wave about 0). */
static view pan_view(uint32_t f, float speed, uint32_t half)
{
    const uint32_t ph = f % (4u * half);
    view v;
    float steps = ph < half ? (float)ph : ph < 3u * half ? (float)(2u * half) - (float)ph : (float)ph - 4.0f * (float)half;
    v.shift = speed * steps;
    v.zoom = 1.0f;
    return v;
}

/* A camera zooming in by rate per frame for `half` frames, then out again. */
static view zoom_view(uint32_t f, float rate, uint32_t half)
{
    const uint32_t ph = f % (2u * half);
    view v;
    v.shift = 0.0f;
    v.zoom = powf(1.0f + rate, (float)(ph < half ? ph : 2u * half - ph));
    return v;
}

typedef view (*view_fn)(uint32_t f, float a, uint32_t half);

static void run_scene(scene *s, uint32_t estimate, view_fn vf, float a, uint32_t half, uint32_t frames,
                      run_stats *st)
{
    const gentrack_config cfg = ego_config(estimate);
    const size_t need = gentrack_mem_size(&cfg);
    uint8_t *mem = t_alloc(need, 1), *seen = t_alloc(MAX_IDS, 1);
    gentrack_tracker *trk;
    uint32_t f, t;
    memset(st, 0, sizeof(*st));
    assert_int_equal(gentrack_init(&trk, &cfg, mem, need), GENTRACK_OK);
    for (f = 1; f <= frames; f++) {
        gentrack_detection d[MAX_PEOPLE];
        gentrack_result r;
        const view v = vf(f, a, half);
        const uint32_t n = detect(s, f, &v, d);
        assert_int_equal(gentrack_step(trk, d, n, f, &r), GENTRACK_OK);
        st->steps++;
        st->estimated += r.camera.source == GENTRACK_CAMERA_FROM_BOXES;
        /* what the report says holds together */
        assert_true(r.camera.pairs <= r.camera.tracks && r.camera.tracks <= 32u);
        if (r.camera.source == GENTRACK_CAMERA_FROM_BOXES) {
            assert_int_equal(estimate, GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE);
            assert_int_equal(r.camera.motion.kind, GENTRACK_CAMERA_AFFINE);
            assert_true(r.camera.motion.m[1] == 0.0f && r.camera.motion.m[3] == 0.0f);
            assert_true(r.camera.motion.m[0] == r.camera.motion.m[4]);
            assert_true(r.camera.pairs >= 3u);
        } else {
            assert_int_equal(r.camera.source, GENTRACK_CAMERA_FROM_NONE);
            assert_int_equal(r.camera.motion.kind, GENTRACK_CAMERA_NONE);
        }
        if (estimate == GENTRACK_CAMERA_ESTIMATE_OFF)
            assert_int_equal(r.camera.tracks, 0);
        for (t = 0; t < r.n_tracks; t++) {
            const gentrack_track *k = &r.tracks[t];
            if (!k->confirmed || k->det_index < 0)
                continue;
            assert_true(k->id < MAX_IDS);
            st->ids += !seen[k->id];
            seen[k->id] = 1;
            st->matched++;
        }
    }
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    t_free(seen);
    t_free(mem);
}

/* Six people standing still, the camera panning back and forth at 10, 20
 * and 40 pixels per frame (40: the whole width of a person each frame),
 * nobody telling the tracker: at most one id more than the six people. */
static void test_pan_back_and_forth(void **state)
{
    static const float speeds[] = {10.0f, 20.0f, 40.0f};
    static const uint32_t halves[] = {12u, 6u, 3u}; /* turns at +-120 pixels */
    run_stats on, off;
    uint32_t i;
    scene s;
    (void)state;
    for (i = 0; i < 3; i++) {
        still_people(&s, 1.0f, 100u + i);
        run_scene(&s, GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE, pan_view, speeds[i], halves[i], 150, &on);
        still_people(&s, 1.0f, 100u + i);
        run_scene(&s, GENTRACK_CAMERA_ESTIMATE_OFF, pan_view, speeds[i], halves[i], 150, &off);
        print_message("pan %.0f px/frame: %u ids, %u of %u steps estimated, %u matched (off: %u ids, %u matched)\n",
                      (double)speeds[i], (unsigned)on.ids, (unsigned)on.estimated, (unsigned)on.steps,
                      (unsigned)on.matched, (unsigned)off.ids, (unsigned)off.matched);
        assert_true(on.ids <= PEOPLE + 1u);
        assert_true(on.matched >= (150u - 10u) * PEOPLE);
        /* without the estimate the pan breaks them: new ids, or never confirmed */
        assert_true(off.ids > PEOPLE + 1u || off.matched < on.matched / 2u);
    }
}

/* The same people, the camera zooming in and out by 6% and 10% a frame:
 * at most one id more (without the estimate the 10% zoom breaks them). */
static void test_zoom(void **state)
{
    static const float rates[] = {0.06f, 0.10f};
    run_stats on, off;
    uint32_t i;
    scene s;
    (void)state;
    for (i = 0; i < 2; i++) {
        still_people(&s, 1.0f, 200u + i);
        run_scene(&s, GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE, zoom_view, rates[i], 6u, 150, &on);
        still_people(&s, 1.0f, 200u + i);
        run_scene(&s, GENTRACK_CAMERA_ESTIMATE_OFF, zoom_view, rates[i], 6u, 150, &off);
        print_message("zoom %.0f%%/frame: %u ids, %u of %u steps estimated (off: %u ids)\n", 100.0 * rates[i],
                      (unsigned)on.ids, (unsigned)on.estimated, (unsigned)on.steps, (unsigned)off.ids);
        assert_true(on.ids <= PEOPLE + 1u);
        assert_true(on.matched >= (150u - 10u) * PEOPLE);
        if (i == 1)
            assert_true(off.ids > PEOPLE + 1u);
    }
}

static view still_view(uint32_t f, float a, uint32_t half)
{
    view v;
    (void)f;
    (void)a;
    (void)half;
    v.shift = 0.0f;
    v.zoom = 1.0f;
    return v;
}

/* A still camera and a crowd of which most walk the same way (eight of ten
 * at 5 pixels a frame, a twentieth of their height), two standing: no step
 * takes that for the camera, and everyone keeps an id. */
static void test_crowd_walking_one_way(void **state)
{
    run_stats on;
    scene s;
    uint32_t k;
    (void)state;
    memset(&s, 0, sizeof(s));
    s.n = 10;
    s.noise = 1.0f;
    s.rng = 300u;
    for (k = 0; k < s.n; k++) {
        s.p[k].x = 20.0f + 55.0f * (float)k;
        s.p[k].y = k % 2 ? 80.0f : 280.0f;
        s.p[k].w = 40.0f;
        s.p[k].h = 100.0f;
        s.p[k].vx = k < 8 ? 5.0f : 0.0f;
    }
    s.p[8].x = 300.0f; /* the two who stand */
    s.p[9].x = 420.0f;
    s.p[9].y = 160.0f;
    run_scene(&s, GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE, still_view, 0.0f, 1u, 40, &on);
    print_message("crowd walking one way: %u ids, %u of %u steps estimated\n", (unsigned)on.ids,
                  (unsigned)on.estimated, (unsigned)on.steps);
    assert_true(on.estimated <= 1u);
    assert_int_equal(on.ids, 10u);
}

/* camera_search and camera_min_shift out of range are refused; with a
 * large camera_min_shift the 20 px pan (a fifth of a height) is never
 * estimated. */
static void test_settings(void **state)
{
    /* camera_min_shift, camera_search, camera_estimate: one out of range each */
    static const struct {
        float min_shift, search;
        uint32_t mode;
    } bad[] = {{-0.01f, 1.0f, GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE}, {1.5f, 1.0f, GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE},
               {0.05f, 0.0f, GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE}, {0.05f, 11.0f, GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE},
               {0.05f, 1.0f, 2u}};
    gentrack_config c = ego_config(GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE);
    run_stats on;
    scene s;
    uint32_t i;
    (void)state;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    for (i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        c.camera_min_shift = bad[i].min_shift;
        c.camera_search = bad[i].search;
        c.camera_estimate = bad[i].mode;
        assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_CAMERA_ESTIMATE);
    }
    still_people(&s, 1.0f, 600u);
    min_shift = 0.5f;
    run_scene(&s, GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE, pan_view, 20.0f, 6u, 60, &on);
    min_shift = 0.05f;
    assert_int_equal(on.estimated, 0);
}

/* A tracker with the estimate on, in *mem (the caller frees it). */
static gentrack_tracker *estimating_tracker(uint8_t **mem)
{
    const gentrack_config cfg = ego_config(GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE);
    const size_t need = gentrack_mem_size(&cfg);
    gentrack_tracker *trk;
    *mem = t_alloc(need, 1);
    assert_int_equal(gentrack_init(&trk, &cfg, *mem, need), GENTRACK_OK);
    return trk;
}

/* A motion the caller gives is applied as given and reported as such; with
 * it, nothing is estimated. */
static void test_given_motion_reported(void **state)
{
    uint8_t *mem;
    gentrack_tracker *trk = estimating_tracker(&mem);
    gentrack_detection d[MAX_PEOPLE];
    gentrack_frame fr;
    gentrack_result r;
    scene s;
    view v;
    uint32_t f;
    (void)state;
    still_people(&s, 0.0f, 400u);
    for (f = 1; f <= 5; f++) {
        v = pan_view(f, 8.0f, 100u);
        gentrack_frame_init(&fr);
        fr.dets = d;
        fr.n_dets = detect(&s, f, &v, d);
        fr.frame = f;
        if (f > 1) {
            fr.camera.kind = GENTRACK_CAMERA_AFFINE;
            fr.camera.m[0] = fr.camera.m[4] = 1.0f;
            fr.camera.m[2] = -8.0f;
        }
        assert_int_equal(gentrack_step_frame(trk, &fr, &r), GENTRACK_OK);
        if (f > 1) {
            assert_int_equal(r.camera.source, GENTRACK_CAMERA_FROM_CALLER);
            assert_memory_equal(&r.camera.motion, &fr.camera, sizeof(fr.camera));
            assert_int_equal(r.camera.tracks, 0);
            assert_int_equal(r.camera.pairs, 0);
        }
    }
    t_free(mem);
}

/* Exact boxes of a pure pan: the estimate is the pan, shift alone. */
static void test_estimate_is_the_pan(void **state)
{
    uint8_t *mem;
    gentrack_tracker *trk = estimating_tracker(&mem);
    gentrack_detection d[MAX_PEOPLE];
    gentrack_result r;
    scene s;
    uint32_t f, seen = 0;
    (void)state;
    still_people(&s, 0.0f, 500u);
    for (f = 1; f <= 12; f++) {
        /* still for four frames (the tracks learn they stand), then 15 px a frame */
        view v;
        v.zoom = 1.0f;
        v.shift = f <= 4 ? 0.0f : 15.0f * (float)(f - 4u);
        assert_int_equal(gentrack_step(trk, d, detect(&s, f, &v, d), f, &r), GENTRACK_OK);
        if (f <= 4) {
            assert_int_equal(r.camera.source, GENTRACK_CAMERA_FROM_NONE);
        } else {
            assert_int_equal(r.camera.source, GENTRACK_CAMERA_FROM_BOXES);
            assert_int_equal(r.camera.pairs, PEOPLE);
            assert_true(r.camera.motion.m[0] == 1.0f);
            assert_near(r.camera.motion.m[2], -15.0f, 0.05);
            assert_near(r.camera.motion.m[5], 0.0f, 0.05);
            seen++;
        }
    }
    assert_int_equal(seen, 8);
    t_free(mem);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_pan_back_and_forth, teardown),
        cmocka_unit_test_teardown(test_zoom, teardown),
        cmocka_unit_test_teardown(test_crowd_walking_one_way, teardown),
        cmocka_unit_test_teardown(test_settings, teardown),
        cmocka_unit_test_teardown(test_given_motion_reported, teardown),
        cmocka_unit_test_teardown(test_estimate_is_the_pan, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
