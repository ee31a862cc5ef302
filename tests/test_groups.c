/* Groups across frames: ids that stay while the same people walk together,
 * and the events when groups form, merge, split, lose or gain a member and
 * dissolve. Scripted scenes of people walking, stepped through the tracker. */
#include <float.h>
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

#define PEOPLE 7

typedef struct run {
    gentrack_tracker *trk;
    uint8_t *mem;
    uint32_t events[6];          /* per kind, over the phase */
    uint32_t last_other;         /* other_group of the last SPLIT or MERGED */
} run;

static void run_open(run *r, uint32_t assoc_mode)
{
    gentrack_config c;
    size_t need;
    gentrack_config_default(&c);
    c.max_targets = 16;
    c.max_detections = 16;
    c.image_width = 640;
    c.image_height = 480;
    c.assoc_mode = assoc_mode;
    c.confirm_hits = 1;
    need = gentrack_mem_size(&c);
    r->mem = t_alloc(need, 0);
    assert_int_equal(gentrack_init(&r->trk, &c, r->mem, need), GENTRACK_OK);
    memset(r->events, 0, sizeof(r->events));
}

/* One frame with people at x[i], y[i] (x < 0: not seen); returns the
 * result after counting its group events. */
static const gentrack_result *frame(run *r, uint32_t f, const float *x, const float *y, gentrack_result *res)
{
    gentrack_detection d[PEOPLE];
    uint32_t n = 0, i, e;
    for (i = 0; i < PEOPLE; i++)
        if (x[i] >= 0.0f)
            d[n++] = (gentrack_detection){x[i], y[i], 40.0f, 100.0f, 0.9f, 0};
    assert_int_equal(gentrack_step(r->trk, d, n, f, res), GENTRACK_OK);
    for (e = 0; e < res->n_group_events; e++) {
        const gentrack_group_event *g = &res->group_events[e];
        assert_true(g->kind <= GENTRACK_GROUP_DISSOLVED);
        assert_true(g->group_id != 0);
        r->events[g->kind]++;
        if (g->kind == GENTRACK_GROUP_SPLIT || g->kind == GENTRACK_GROUP_MERGED) {
            assert_true(g->other_group != 0 && g->other_group != g->group_id);
            r->last_other = g->other_group;
        }
        if (g->kind == GENTRACK_GROUP_JOINED || g->kind == GENTRACK_GROUP_LEFT)
            assert_true(g->track_id != 0);
    }
    return res;
}

/* The group ids of this frame's clusters, sorted, into ids; returns how many. */
static uint32_t group_ids(const gentrack_result *res, uint32_t *ids)
{
    uint32_t c, n = 0, i, j;
    for (c = 0; c < res->n_clusters; c++)
        if (res->clusters[c].group_id != 0)
            ids[n++] = res->clusters[c].group_id;
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && ids[j - 1] > ids[j]; j--) {
            const uint32_t t = ids[j];
            ids[j] = ids[j - 1];
            ids[j - 1] = t;
        }
    return n;
}

static void phase_reset(run *r)
{
    memset(r->events, 0, sizeof(r->events));
}

/* Two groups of three and a person alone: two groups form and keep their
 * ids; the groups walk into each other and merge; walk apart and split;
 * one member walks off (left), the lone person comes over (joined); then
 * everyone scatters (dissolved). */
static void test_group_story(void **state)
{
    static const float gy = 100.0f;
    float x[PEOPLE], y[PEOPLE];
    gentrack_result res;
    uint32_t ids[8], first[8], n, f = 1, i, k;
    run r;
    (void)state;
    run_open(&r, GENTRACK_ASSOC_AUTO);
    for (i = 0; i < 3; i++) {
        x[i] = 100.0f + 30.0f * (float)i; /* group A */
        x[3 + i] = 420.0f + 30.0f * (float)i; /* group B */
        y[i] = y[3 + i] = gy;
    }
    x[6] = 250.0f; /* alone, far below */
    y[6] = 340.0f;
    for (k = 0; k < 6; k++)
        frame(&r, f++, x, y, &res);
    assert_int_equal(r.events[GENTRACK_GROUP_FORMED], 2);
    n = group_ids(&res, first);
    assert_int_equal(n, 2);
    phase_reset(&r);
    for (k = 0; k < 10; k++) /* nobody moves: the ids stay, no events */
        frame(&r, f++, x, y, &res);
    assert_int_equal(group_ids(&res, ids), 2);
    assert_memory_equal(ids, first, 2 * sizeof(uint32_t));
    for (i = 0; i < 6; i++)
        assert_int_equal(r.events[i], 0);

    /* B walks left into A: 4 px per frame over 200 px */
    for (k = 0; k < 60; k++) {
        for (i = 3; i < 6; i++)
            x[i] = x[i] > 190.0f + 30.0f * (float)(i - 3) ? x[i] - 4.0f : x[i];
        frame(&r, f++, x, y, &res);
    }
    assert_int_equal(r.events[GENTRACK_GROUP_MERGED], 1);
    assert_int_equal(group_ids(&res, ids), 1);
    assert_true(ids[0] == first[0] || ids[0] == first[1]); /* one of the two goes on */
    assert_true(r.last_other == ids[0]);
    assert_int_equal(r.events[GENTRACK_GROUP_JOINED], 3); /* the other group's three */
    phase_reset(&r);

    /* and back out to the right: the merged group splits */
    for (k = 0; k < 60; k++) {
        for (i = 3; i < 6; i++)
            x[i] = x[i] < 420.0f + 30.0f * (float)(i - 3) ? x[i] + 4.0f : x[i];
        frame(&r, f++, x, y, &res);
    }
    assert_int_equal(r.events[GENTRACK_GROUP_SPLIT], 1);
    assert_int_equal(r.events[GENTRACK_GROUP_LEFT], 3);
    assert_int_equal(group_ids(&res, ids), 2);
    phase_reset(&r);

    /* person 0 walks off downwards and the lone person walks up to B */
    for (k = 0; k < 40; k++) {
        y[0] = y[0] < 330.0f ? y[0] + 6.0f : y[0];
        x[0] = x[0] > 20.0f ? x[0] - 2.0f : x[0];
        y[6] = y[6] > gy ? y[6] - 6.0f : gy;
        x[6] = x[6] < 390.0f ? x[6] + 4.0f : 390.0f;
        frame(&r, f++, x, y, &res);
    }
    assert_true(r.events[GENTRACK_GROUP_LEFT] >= 1);
    assert_true(r.events[GENTRACK_GROUP_JOINED] >= 1);
    phase_reset(&r);

    /* everyone scatters: no group is left */
    for (k = 0; k < 40; k++) {
        for (i = 0; i < PEOPLE; i++) {
            const float dx = (float)((int)(i % 4) - 2) * 3.0f, dy = (float)((int)(i / 2) - 2) * 3.0f;
            x[i] += dx;
            y[i] += dy;
            if (x[i] < 0.0f || x[i] > 600.0f || y[i] < 0.0f || y[i] > 380.0f)
                x[i] -= dx, y[i] -= dy;
        }
        frame(&r, f++, x, y, &res);
    }
    assert_true(r.events[GENTRACK_GROUP_DISSOLVED] + r.events[GENTRACK_GROUP_MERGED] >= 1);
    assert_int_equal(gentrack_check(r.trk), GENTRACK_OK);
    t_free(r.mem);
}

/* Global mode has no clusters and no groups; group_min_tracks 0 turns them off. */
static void test_no_groups(void **state)
{
    float x[PEOPLE] = {100, 130, 160, 420, 450, 480, 250}, y[PEOPLE] = {100, 100, 100, 100, 100, 100, 340};
    gentrack_result res;
    uint32_t f, c;
    run r;
    (void)state;
    run_open(&r, GENTRACK_ASSOC_GLOBAL);
    for (f = 1; f <= 5; f++) {
        frame(&r, f, x, y, &res);
        assert_int_equal(res.n_group_events, 0);
        assert_int_equal(res.n_clusters, 0);
    }
    t_free(r.mem);
    run_open(&r, GENTRACK_ASSOC_CLUSTERED);
    {
        gentrack_config c2 = *gentrack_get_config(r.trk);
        c2.group_min_tracks = 0;
        assert_int_equal(gentrack_set_config(r.trk, &c2), GENTRACK_OK);
    }
    for (f = 1; f <= 5; f++) {
        frame(&r, f, x, y, &res);
        assert_int_equal(res.n_group_events, 0);
        for (c = 0; c < res.n_clusters; c++)
            assert_int_equal(res.clusters[c].group_id, 0);
    }
    t_free(r.mem);
}

/* Tracks at x = -3e38 and +3e38 (finite boxes the library accepts) in one
 * cluster (region mode, one tile): the cluster's extent exceeds FLT_MAX and
 * saturates there; every cluster box in the result stays finite (0.2
 * returned a width of +inf; found by fuzzing). */
static void test_cluster_box_finite(void **state)
{
    const uint32_t modes[3] = {GENTRACK_ASSOC_REGION, GENTRACK_ASSOC_AUTO, GENTRACK_ASSOC_CLUSTERED};
    const gentrack_detection d[3] = {{-3e38f, 100.0f, 40.0f, 100.0f, 0.9f, 0},
                                     {3e38f, 100.0f, 40.0f, 100.0f, 0.9f, 0},
                                     {300.0f, 200.0f, 40.0f, 100.0f, 0.9f, 0}};
    gentrack_result res;
    uint32_t m, f, c, seen = 0;
    (void)state;
    for (m = 0; m < 3; m++) {
        gentrack_config c2;
        run r;
        run_open(&r, modes[m]);
        c2 = *gentrack_get_config(r.trk);
        c2.region_cols = 1;
        c2.region_rows = 1;
        assert_int_equal(gentrack_set_config(r.trk, &c2), GENTRACK_OK);
        for (f = 1; f <= 4; f++) {
            assert_int_equal(gentrack_step(r.trk, d, 3, f, &res), GENTRACK_OK);
            for (c = 0; c < res.n_clusters; c++) {
                const gentrack_cluster *k = &res.clusters[c];
                assert_true(isfinite(k->x) && isfinite(k->y) && isfinite(k->w) && isfinite(k->h));
                assert_true(k->w >= 0.0f && k->h >= 0.0f);
                if (k->w == FLT_MAX)
                    seen++;
            }
        }
        t_free(r.mem);
    }
    assert_true(seen > 0); /* the saturated case did happen */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_group_story, teardown),
        cmocka_unit_test_teardown(test_no_groups, teardown),
        cmocka_unit_test(test_cluster_box_finite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
