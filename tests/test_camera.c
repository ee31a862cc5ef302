/* Ego-motion compensation (gentrack_frame.camera): the map of one box, the
 * validation of a motion, and a panning camera in a tracker, with and
 * without the motion given. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "camera.h"
#include "gentrack/gentrack.h"
#include "test_util.h"

static gentrack_camera_motion affine(float a, float b, float c, float d, float e, float f)
{
    gentrack_camera_motion m;
    memset(&m, 0, sizeof(m));
    m.kind = GENTRACK_CAMERA_AFFINE;
    m.m[0] = a;
    m.m[1] = b;
    m.m[2] = c;
    m.m[3] = d;
    m.m[4] = e;
    m.m[5] = f;
    return m;
}

static void assert_box_near(const gentrack_box *b, float u, float v, float w, float h)
{
    assert_true(fabsf(b->u - u) < 1e-3f);
    assert_true(fabsf(b->v - v) < 1e-3f);
    assert_true(fabsf(b->w - w) < 1e-3f);
    assert_true(fabsf(b->h - h) < 1e-3f);
}

/* Translation moves the centre only; a zoom about the origin scales centre,
 * sides and velocity; a rotation keeps the sides; a homography with the
 * last row (0, 0, 1) is its affine; the horizon refuses and leaves the box. */
static void test_map_box(void **state)
{
    gentrack_box b = {100.0f, 200.0f, 40.0f, 80.0f};
    float v[4] = {2.0f, -1.0f, 0.5f, 1.0f};
    gentrack_camera_motion m = affine(1, 0, 5, 0, 1, -7), h;
    const float c = cosf(0.3f), s = sinf(0.3f);
    (void)state;

    assert_int_equal(gentrack_camera_map_box(&m, &b, v), 1);
    assert_box_near(&b, 105.0f, 193.0f, 40.0f, 80.0f);
    assert_true(v[0] == 2.0f && v[1] == -1.0f && v[2] == 0.5f && v[3] == 1.0f);

    m = affine(2, 0, 0, 0, 2, 0);
    assert_int_equal(gentrack_camera_map_box(&m, &b, v), 1);
    assert_box_near(&b, 210.0f, 386.0f, 80.0f, 160.0f);
    assert_true(fabsf(v[0] - 4.0f) < 1e-6f && fabsf(v[1] + 2.0f) < 1e-6f);
    assert_true(fabsf(v[2] - 1.0f) < 1e-6f && fabsf(v[3] - 2.0f) < 1e-6f);

    m = affine(c, -s, 0, s, c, 0);
    b = (gentrack_box){100.0f, 0.0f, 40.0f, 80.0f};
    assert_int_equal(gentrack_camera_map_box(&m, &b, NULL), 1);
    assert_box_near(&b, 100.0f * c, 100.0f * s, 40.0f, 80.0f);

    m = affine(1.1f, 0.05f, 3, -0.02f, 0.95f, 4);
    memset(&h, 0, sizeof(h));
    h.kind = GENTRACK_CAMERA_HOMOGRAPHY;
    memcpy(h.m, m.m, 6 * sizeof(float));
    h.m[8] = 1.0f;
    {
        gentrack_box x = {300.0f, 150.0f, 30.0f, 60.0f}, y = x;
        float vx[4] = {1, 2, 0, 0}, vy[4] = {1, 2, 0, 0};
        int k;
        assert_int_equal(gentrack_camera_map_box(&m, &x, vx), 1);
        assert_int_equal(gentrack_camera_map_box(&h, &y, vy), 1);
        assert_box_near(&y, x.u, x.v, x.w, x.h);
        for (k = 0; k < 4; k++)
            assert_true(fabsf(vx[k] - vy[k]) < 1e-5f);
    }
    /* a homography whose horizon passes left of x = 100 */
    h.m[6] = -0.01f;
    h.m[8] = 1.0f;
    b = (gentrack_box){150.0f, 10.0f, 20.0f, 20.0f};
    assert_int_equal(gentrack_camera_map_box(&h, &b, NULL), 0);
    assert_box_near(&b, 150.0f, 10.0f, 20.0f, 20.0f);
}

static void test_valid(void **state)
{
    gentrack_camera_motion m;
    (void)state;
    memset(&m, 0, sizeof(m));
    assert_int_equal(gentrack_camera_valid(&m, 320, 240), 1); /* NONE */
    assert_int_equal(gentrack_camera_valid(NULL, 320, 240), 0);
    m = affine(1, 0, 10, 0, 1, -3);
    assert_int_equal(gentrack_camera_valid(&m, 320, 240), 1);
    m.m[2] = NAN;
    assert_int_equal(gentrack_camera_valid(&m, 320, 240), 0);
    m = affine(0, 0, 0, 0, 0, 0); /* singular */
    assert_int_equal(gentrack_camera_valid(&m, 320, 240), 0);
    m = affine(-1, 0, 640, 0, 1, 0); /* a mirror */
    assert_int_equal(gentrack_camera_valid(&m, 320, 240), 0);
    m = affine(1, 0, 0, 0, 1, 0);
    m.kind = 3;
    assert_int_equal(gentrack_camera_valid(&m, 320, 240), 0);
    memset(&m, 0, sizeof(m));
    m.kind = GENTRACK_CAMERA_HOMOGRAPHY;
    m.m[0] = m.m[4] = 1.0f;
    m.m[8] = -1.0f; /* the image centre behind the camera */
    assert_int_equal(gentrack_camera_valid(&m, 320, 240), 0);
    m.m[8] = 1.0f;
    assert_int_equal(gentrack_camera_valid(&m, 320, 240), 1);
    m.m[3] = INFINITY;
    assert_int_equal(gentrack_camera_valid(&m, 320, 240), 0);
}

#define WALKERS 6
#define FRAMES 90

static gentrack_config cam_config(void)
{
    gentrack_config c = t_config(32, 64, 640, 480);
    c.frame_rate = 15.0f;
    c.seed = 7;
    return c;
}

/* Camera pan at frame f (pixels): a robot turning its head, up to 23 pixels
 * per frame (345 px/s at 15 fps), direction changing every few frames; the
 * people stay in view. */
static float pan(int f)
{
    return 60.0f * sinf(0.2f * (float)f) + 20.0f * sinf(0.55f * (float)f);
}

/* How run_pan's tracker learns the camera's motion. */
enum pan_mode { PAN_GIVEN, PAN_ESTIMATED, PAN_NONE };

/* Six people walking slowly across a 640x480 view in two rows, seen by the
 * panning camera, its motion given, estimated from the boxes
 * (camera_estimate) or neither; returns identity switches (a person's
 * matched track id changing) and how many person-frames were matched. */
static uint32_t run_pan(enum pan_mode mode, uint32_t *matched)
{
    gentrack_config cfg = cam_config();
    const size_t need = gentrack_mem_size(&cfg);
    uint8_t *mem = t_alloc(need, 1);
    gentrack_tracker *trk;
    uint32_t ids[WALKERS] = {0}, switches = 0;
    int f, w;
    *matched = 0;
    cfg.camera_estimate = mode == PAN_ESTIMATED ? GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE : GENTRACK_CAMERA_ESTIMATE_OFF;
    assert_int_equal(gentrack_init(&trk, &cfg, mem, need), GENTRACK_OK);
    for (f = 1; f <= FRAMES; f++) {
        gentrack_detection d[WALKERS];
        gentrack_frame fr;
        gentrack_result r;
        uint32_t t;
        const float p = pan(f);
        for (w = 0; w < WALKERS; w++) {
            const float wx = 170.0f + 60.0f * (float)w + 0.5f * (float)f * (w % 2 ? 1.0f : -1.0f);
            d[w] = (gentrack_detection){wx - p, w < 3 ? 120.0f : 280.0f, 40.0f, 100.0f, 0.9f, 0};
        }
        gentrack_frame_init(&fr);
        fr.dets = d;
        fr.n_dets = WALKERS;
        fr.frame = (uint32_t)f;
        if (mode == PAN_GIVEN && f > 1)
            fr.camera = affine(1, 0, -(pan(f) - pan(f - 1)), 0, 1, 0);
        assert_int_equal(gentrack_step_frame(trk, &fr, &r), GENTRACK_OK);
        assert_int_equal(r.counters.camera_skipped, 0);
        for (t = 0; t < r.n_tracks; t++) {
            const gentrack_track *k = &r.tracks[t];
            if (k->det_index < 0 || !k->confirmed)
                continue;
            (*matched)++;
            if (ids[k->det_index] != 0 && ids[k->det_index] != k->id)
                switches++;
            ids[k->det_index] = k->id;
        }
    }
    assert_int_equal(gentrack_check(trk), GENTRACK_OK);
    t_free(mem);
    return switches;
}

static void test_panning_camera(void **state)
{
    uint32_t m_on, m_est, m_off, s_on, s_est, s_off;
    (void)state;
    s_on = run_pan(PAN_GIVEN, &m_on);
    s_est = run_pan(PAN_ESTIMATED, &m_est);
    s_off = run_pan(PAN_NONE, &m_off);
    print_message("panning camera: with the motion %u switches, %u matched; estimated %u, %u; without %u, %u\n",
                  (unsigned)s_on, (unsigned)m_on, (unsigned)s_est, (unsigned)m_est, (unsigned)s_off, (unsigned)m_off);
    assert_int_equal(s_on, 0);
    assert_true(m_on >= (FRAMES - 4) * WALKERS);
    /* the estimate from the boxes keeps every person matched and removes
     * most of the switches (two identical boxes crossing are decided by a
     * pixel, and it is a pixel or so off) */
    assert_true(m_est >= (FRAMES - 4) * WALKERS);
    assert_true(s_est * 4u <= s_off);
    assert_true(s_off > 0 || m_off + WALKERS * 10u < m_on);
}

/* An invalid motion is refused before anything changes. */
static void test_refused_motion(void **state)
{
    const gentrack_config cfg = cam_config();
    const size_t need = gentrack_mem_size(&cfg);
    uint8_t *mem = t_alloc(need, 1), *snap = t_alloc(need, 1);
    gentrack_tracker *trk;
    gentrack_detection d = {100, 100, 40, 100, 0.9f, 0};
    gentrack_frame fr;
    gentrack_result r;
    (void)state;
    assert_int_equal(gentrack_init(&trk, &cfg, mem, need), GENTRACK_OK);
    assert_int_equal(gentrack_step(trk, &d, 1, 1, &r), GENTRACK_OK);
    memcpy(snap, mem, need);
    gentrack_frame_init(&fr);
    fr.dets = &d;
    fr.n_dets = 1;
    fr.frame = 2;
    fr.camera = affine(1, 0, NAN, 0, 1, 0);
    assert_int_equal(gentrack_step_frame(trk, &fr, &r), GENTRACK_ERR_BAD_ARGUMENT);
    fr.camera = affine(0, 1, 0, 1, 0, 0); /* a mirror (det -1) */
    assert_int_equal(gentrack_step_frame(trk, &fr, &r), GENTRACK_ERR_BAD_ARGUMENT);
    fr.camera.kind = 7;
    assert_int_equal(gentrack_step_frame(trk, &fr, &r), GENTRACK_ERR_BAD_ARGUMENT);
    assert_memory_equal(snap, mem, need);
    t_free(mem);
    t_free(snap);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_map_box, teardown),
        cmocka_unit_test_teardown(test_valid, teardown),
        cmocka_unit_test_teardown(test_panning_camera, teardown),
        cmocka_unit_test_teardown(test_refused_motion, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
