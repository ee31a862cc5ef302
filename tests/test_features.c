/* The compile-time switches of src/switches.h (meson -Dleave_out=...): the
 * linked library reports what it has, and a call or configuration that needs
 * a feature it was built without gets GENTRACK_ERR_UNSUPPORTED, leaving the
 * tracker as it was; one it has is accepted. Built in every build: meson
 * passes GENTRACK_EXPECT_LEFT_OUT, the GENTRACK_FEATURE_* bits the build's
 * leave_out option removed, so gentrack_features() is checked against the
 * build, not against itself. */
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

#ifndef GENTRACK_EXPECT_LEFT_OUT
#define GENTRACK_EXPECT_LEFT_OUT 0u
#endif

static int has(uint32_t feature)
{
    return (gentrack_features() & feature) != 0;
}

static gentrack_config small_config(void)
{
    gentrack_config c = t_config(8, 8, 320, 240);
    c.particles = 4;
    return c;
}

typedef struct rig {
    gentrack_tracker *trk;
    void *mem;
} rig;

static void rig_open(rig *r, const gentrack_config *c)
{
    const size_t need = gentrack_mem_size(c);
    assert_true(need > 0);
    r->mem = t_calloc(need); /* malloc's alignment is at least GENTRACK_ARENA_ALIGN on the test hosts */
    assert_int_equal(gentrack_init(&r->trk, c, r->mem, need), GENTRACK_OK);
}

static void rig_close(rig *r)
{
    t_free(r->mem);
}

/* One walker stepped for a few frames, so a refused step has state to keep. */
static void walk(rig *r, uint32_t frames)
{
    gentrack_detection d;
    gentrack_result res;
    uint32_t f;
    memset(&d, 0, sizeof(d));
    for (f = 1; f <= frames; f++) {
        d.x = 100.0f + 2.0f * (float)f;
        d.y = 80.0f;
        d.w = 30.0f;
        d.h = 70.0f;
        d.confidence = 0.9f;
        assert_int_equal(gentrack_step(r->trk, &d, 1, f, &res), GENTRACK_OK);
    }
}

static void test_reported_features(void **state)
{
    const uint32_t all = GENTRACK_FEATURE_APPEARANCE | GENTRACK_FEATURE_GROUPS | GENTRACK_FEATURE_CAMERA |
                         GENTRACK_FEATURE_GLOBAL_ASSOC | GENTRACK_FEATURE_STATUS_STRINGS |
                         GENTRACK_FEATURE_CAMERA_ESTIMATE;
    (void)state;
    assert_int_equal(gentrack_features(), all & ~(uint32_t)GENTRACK_EXPECT_LEFT_OUT);
    assert_non_null(gentrack_strerror(GENTRACK_ERR_UNSUPPORTED));
    assert_true(strlen(gentrack_strerror(GENTRACK_ERR_UNSUPPORTED)) > 5);
}

static int describe_ones(void *user, const gentrack_rect *boxes, uint32_t n, float *out)
{
    uint32_t i;
    (void)user;
    (void)boxes;
    for (i = 0; i < 4 * n; i++)
        out[i] = 1.0f;
    return 0;
}

static void test_appearance(void **state)
{
    gentrack_config c = small_config();
    rig r;
    (void)state;
    c.descriptor_len = 4;
    if (has(GENTRACK_FEATURE_APPEARANCE)) {
        assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    } else {
        assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_UNSUPPORTED);
        assert_int_equal(gentrack_mem_size(&c), 0);
    }
    /* the callback on a motion-only tracker */
    c.descriptor_len = 0;
    rig_open(&r, &c);
    assert_int_equal(gentrack_set_appearance(r.trk, describe_ones, NULL),
                     has(GENTRACK_FEATURE_APPEARANCE) ? GENTRACK_ERR_BAD_ARGUMENT : GENTRACK_ERR_UNSUPPORTED);
    assert_int_equal(gentrack_set_appearance(r.trk, NULL, NULL), GENTRACK_OK); /* clearing always works */
    rig_close(&r);
}

static void test_groups(void **state)
{
    gentrack_config c = small_config();
    (void)state;
    /* the default follows the build: groups of 2 with them, none without */
    assert_int_equal(c.group_min_tracks, has(GENTRACK_FEATURE_GROUPS) ? 2u : 0u);
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    c.group_min_tracks = 3;
    assert_int_equal(gentrack_config_validate(&c),
                     has(GENTRACK_FEATURE_GROUPS) ? GENTRACK_OK : GENTRACK_ERR_UNSUPPORTED);
    c.group_min_tracks = 0;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
}

static void test_global_assoc(void **state)
{
    gentrack_config c = small_config();
    (void)state;
    c.assoc_mode = GENTRACK_ASSOC_GLOBAL;
    c.group_min_tracks = 0;
    assert_int_equal(gentrack_config_validate(&c),
                     has(GENTRACK_FEATURE_GLOBAL_ASSOC) ? GENTRACK_OK : GENTRACK_ERR_UNSUPPORTED);
    c.assoc_mode = GENTRACK_ASSOC_CLUSTERED;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
}

static void test_camera(void **state)
{
    const gentrack_config c = small_config();
    gentrack_result res, ref;
    gentrack_frame f;
    rig r, plain;
    (void)state;
    rig_open(&r, &c);
    rig_open(&plain, &c);
    walk(&r, 5);
    walk(&plain, 5);
    gentrack_frame_init(&f);
    f.frame = 6;
    f.camera.kind = GENTRACK_CAMERA_AFFINE; /* a 3-pixel pan */
    f.camera.m[0] = 1.0f;
    f.camera.m[2] = 3.0f;
    f.camera.m[4] = 1.0f;
    if (has(GENTRACK_FEATURE_CAMERA)) {
        assert_int_equal(gentrack_step_frame(r.trk, &f, &res), GENTRACK_OK);
    } else {
        assert_int_equal(gentrack_step_frame(r.trk, &f, &res), GENTRACK_ERR_UNSUPPORTED);
        /* refused before anything moved: the next step is the one a
         * tracker that never saw the call makes */
        f.camera.kind = GENTRACK_CAMERA_NONE;
        assert_int_equal(gentrack_step_frame(r.trk, &f, &res), GENTRACK_OK);
        assert_int_equal(gentrack_step_frame(plain.trk, &f, &ref), GENTRACK_OK);
        assert_int_equal(res.n_tracks, ref.n_tracks);
        assert_true(res.n_tracks == 1);
        assert_memory_equal(res.tracks, ref.tracks, res.n_tracks * sizeof(gentrack_track));
    }
    assert_int_equal(gentrack_check(r.trk), GENTRACK_OK);
    rig_close(&r);
    rig_close(&plain);
}

/* The camera estimate from the boxes: on by default where the build has it
 * (off where it does not, so the default config validates in every build);
 * asked for in a build without it, the config is refused. A build without
 * camera motion has no estimate either. */
static void test_camera_estimate(void **state)
{
    gentrack_config c = small_config();
    (void)state;
    assert_int_equal(c.camera_estimate, has(GENTRACK_FEATURE_CAMERA_ESTIMATE) ? GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE
                                                                               : GENTRACK_CAMERA_ESTIMATE_OFF);
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    if (!has(GENTRACK_FEATURE_CAMERA))
        assert_false(has(GENTRACK_FEATURE_CAMERA_ESTIMATE));
    c.camera_estimate = GENTRACK_CAMERA_ESTIMATE_SHIFT_SCALE;
    assert_int_equal(gentrack_config_validate(&c),
                     has(GENTRACK_FEATURE_CAMERA_ESTIMATE) ? GENTRACK_OK : GENTRACK_ERR_UNSUPPORTED);
    c.camera_estimate = GENTRACK_CAMERA_ESTIMATE_OFF;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
}

/* The result's cluster summaries follow the update in every build (with
 * groups left out they once came from before it: a frame stale, counting
 * tracks removed in the step). Two walkers far apart and a third whose
 * detections stop, so that tracks move and one is eventually removed. */
static void test_cluster_summaries(void **state)
{
    const gentrack_config c = small_config();
    gentrack_detection d[3];
    gentrack_result res;
    uint32_t f, i, k, removed = 0;
    rig r;
    (void)state;
    rig_open(&r, &c);
    memset(d, 0, sizeof(d));
    for (f = 1; f <= 60; f++) {
        const uint32_t n = f <= 12 ? 3u : 2u; /* the third walker vanishes after frame 12 */
        for (k = 0; k < 3; k++) {
            d[k].x = 20.0f + 110.0f * (float)k + 3.0f * (float)f;
            d[k].y = 60.0f + 1.5f * (float)f;
            d[k].w = 24.0f;
            d[k].h = 60.0f;
            d[k].confidence = 0.9f;
        }
        assert_int_equal(gentrack_step(r.trk, d, n, f, &res), GENTRACK_OK);
        for (i = 0; i < res.n_events; i++)
            removed += res.events[i].kind == GENTRACK_EVENT_REMOVED;
        for (i = 0; i < res.n_clusters; i++) {
            const gentrack_cluster *cl = &res.clusters[i];
            float x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
            uint32_t members = 0;
            for (k = 0; k < res.n_tracks; k++) {
                const gentrack_track *t = &res.tracks[k];
                if (t->cluster_id != cl->id)
                    continue;
                members++;
                x0 = t->x < x0 ? t->x : x0;
                y0 = t->y < y0 ? t->y : y0;
                x1 = t->x + t->w > x1 ? t->x + t->w : x1;
                y1 = t->y + t->h > y1 ? t->y + t->h : y1;
            }
            assert_int_equal(cl->n_tracks, members);
            if (members > 0) {
                assert_true(fabsf(cl->x - x0) <= 1e-3f && fabsf(cl->y - y0) <= 1e-3f);
                assert_true(fabsf(cl->x + cl->w - x1) <= 1e-3f && fabsf(cl->y + cl->h - y1) <= 1e-3f);
            }
        }
    }
    assert_true(removed >= 1); /* the scene did remove a track */
    rig_close(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_reported_features, teardown),
        cmocka_unit_test_teardown(test_appearance, teardown),
        cmocka_unit_test_teardown(test_groups, teardown),
        cmocka_unit_test_teardown(test_global_assoc, teardown),
        cmocka_unit_test_teardown(test_camera, teardown),
        cmocka_unit_test_teardown(test_camera_estimate, teardown),
        cmocka_unit_test_teardown(test_cluster_summaries, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
