/* Two trackers in two threads: each has its own arena and its own scene
 * (different seeds, different association modes, one with an appearance
 * callback), and both run a few hundred frames at the same time. Then the
 * same two runs again one after the other on the main thread. Every frame's
 * result (status, tracks, events, clusters, group events, counters) is
 * hashed; the hashes of each tracker must be bit-identical between the
 * threaded and the sequential run. That, and a clean ThreadSanitizer run
 * (tests/run_all.sh builds this test with -Db_sanitize=thread), shows the
 * library keeps no shared mutable state: separate trackers need no lock.
 *
 * The worker threads never call cmocka (it is not thread-safe): they record
 * what went wrong and the main thread asserts. */
#define _POSIX_C_SOURCE 200809L

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <pthread.h>

#include "gentrack/gentrack.h"
#include "scene.h"

#define FRAMES 300u
#define JOBS 2u
#define DESC_LEN 4u

typedef struct job {
    /* what to run */
    const char *name;
    uint64_t scene_seed;
    uint64_t tracker_seed;
    uint32_t assoc_mode;
    uint32_t n_targets;
    int appearance;
    /* what it did */
    uint64_t hash[FRAMES];
    uint64_t tracks;            /* live tracks summed over frames */
    gentrack_status failed;     /* first error status (GENTRACK_OK: none) */
    uint32_t failed_frame;
    const char *failed_what;
    pthread_barrier_t *start;   /* NULL: no barrier (sequential run) */
} job;

/* ---- hashing (FNV-1a, 64 bits) ------------------------------------------------ */

static uint64_t h_bytes(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= b[i];
        h *= UINT64_C(0x100000001B3);
    }
    return h;
}

static uint64_t h_u32(uint64_t h, uint32_t v) { return h_bytes(h, &v, sizeof(v)); }

/* floats by their bits: bit-identical means bit-identical */
static uint64_t h_f32(uint64_t h, float v)
{
    uint32_t u;
    memcpy(&u, &v, sizeof(u));
    return h_u32(h, u);
}

static uint64_t hash_result(gentrack_status st, const gentrack_result *r)
{
    uint64_t h = UINT64_C(0xCBF29CE484222325);
    uint32_t i;

    h = h_u32(h, (uint32_t)st);
    h = h_u32(h, r->frame);
    h = h_f32(h, r->dt_s);
    h = h_u32(h, r->n_tracks);
    for (i = 0; i < r->n_tracks; i++) {
        const gentrack_track *k = &r->tracks[i];
        h = h_u32(h, k->id);
        h = h_f32(h, k->x);
        h = h_f32(h, k->y);
        h = h_f32(h, k->w);
        h = h_f32(h, k->h);
        h = h_f32(h, k->vx);
        h = h_f32(h, k->vy);
        h = h_f32(h, k->vw);
        h = h_f32(h, k->vh);
        h = h_f32(h, k->penalty);
        h = h_f32(h, k->age);
        h = h_f32(h, k->confidence);
        h = h_u32(h, k->hits);
        h = h_u32(h, k->unmatched);
        h = h_f32(h, k->coast_s);
        h = h_u32(h, (uint32_t)k->det_index);
        h = h_u32(h, (uint32_t)k->class_id);
        h = h_u32(h, k->cluster_id);
        h = h_u32(h, (uint32_t)k->kind | (uint32_t)k->confirmed << 8 | (uint32_t)k->reported << 16);
    }
    h = h_u32(h, r->n_events);
    for (i = 0; i < r->n_events; i++) {
        const gentrack_event *e = &r->events[i];
        h = h_u32(h, e->id);
        h = h_u32(h, (uint32_t)e->kind | (uint32_t)e->reason << 16);
        h = h_f32(h, e->x);
        h = h_f32(h, e->y);
        h = h_f32(h, e->w);
        h = h_f32(h, e->h);
    }
    h = h_u32(h, r->n_clusters);
    for (i = 0; i < r->n_clusters; i++) {
        const gentrack_cluster *c = &r->clusters[i];
        h = h_u32(h, c->id);
        h = h_u32(h, c->n_tracks);
        h = h_u32(h, c->n_detections);
        h = h_f32(h, c->x);
        h = h_f32(h, c->y);
        h = h_f32(h, c->w);
        h = h_f32(h, c->h);
        h = h_u32(h, c->split);
        h = h_u32(h, c->group_id);
    }
    h = h_u32(h, r->n_group_events);
    for (i = 0; i < r->n_group_events; i++) {
        const gentrack_group_event *g = &r->group_events[i];
        h = h_u32(h, g->group_id);
        h = h_u32(h, g->kind);
        h = h_u32(h, g->other_group);
        h = h_u32(h, g->track_id);
    }
    /* every counter is a uint32_t */
    h = h_bytes(h, &r->counters, sizeof(r->counters));
    return h;
}

/* ---- one tracker's run ---------------------------------------------------------- */

/* A deterministic "appearance": a pure function of the box, so both runs
 * see the same descriptors whatever the scheduling. */
static int describe(void *user, const gentrack_rect *boxes, uint32_t n, float *out)
{
    uint32_t i;
    (void)user;
    for (i = 0; i < n; i++) {
        const gentrack_rect *b = &boxes[i];
        out[i * DESC_LEN + 0] = 1.0f + b->x / 1920.0f;
        out[i * DESC_LEN + 1] = 1.0f + b->y / 1080.0f;
        out[i * DESC_LEN + 2] = b->w / 100.0f;
        out[i * DESC_LEN + 3] = b->h / 200.0f;
    }
    return 0;
}

static void job_fail(job *j, gentrack_status st, uint32_t f, const char *what)
{
    if (j->failed == GENTRACK_OK) {
        j->failed = st != GENTRACK_OK ? st : GENTRACK_ERR_CORRUPT;
        j->failed_frame = f;
        j->failed_what = what;
    }
}

static void job_config(const job *j, gentrack_config *cfg)
{
    gentrack_config_default(cfg);
    cfg->max_targets = 48;
    cfg->max_detections = 128;
    cfg->image_width = 1920;
    cfg->image_height = 1080;
    cfg->assoc_mode = j->assoc_mode;
    cfg->group_min_tracks = 2;
    cfg->seed = j->tracker_seed;
    if (j->appearance) {
        cfg->descriptor_len = DESC_LEN;
        cfg->appearance_weight = 0.2f;
    }
}

/* Runs the job in the arena mem (size bytes, zeroed by the caller). Touches
 * nothing but the job, the arena and the stack. */
static void job_run(job *j, void *mem, size_t size)
{
    gentrack_config cfg;
    gentrack_tracker *trk = NULL;
    scene_params p;
    scene sc;
    gentrack_detection d[SCENE_MAX_DETS];
    gentrack_result r;
    gentrack_status st;
    uint32_t f, nd;

    j->failed = GENTRACK_OK;
    j->tracks = 0;
    memset(j->hash, 0, sizeof(j->hash));

    job_config(j, &cfg);
    scene_params_default(&p);
    p.width = 1920;
    p.height = 1080;
    p.p_miss = 0.1f;
    p.fp_prob = 0.05f;
    p.noise_px = 3.0f;
    p.shuffle = 1;
    scene_init(&sc, j->scene_seed, &p);
    scene_add_random(&sc, j->n_targets * 2u / 3u, 1.0f, 0);
    scene_add_random(&sc, j->n_targets - j->n_targets * 2u / 3u, 0.0f, FRAMES / 2u);

    st = gentrack_init(&trk, &cfg, mem, size);
    if (st != GENTRACK_OK) {
        job_fail(j, st, 0, "gentrack_init");
        return;
    }
    if (j->appearance) {
        st = gentrack_set_appearance(trk, describe, NULL);
        if (st != GENTRACK_OK) {
            job_fail(j, st, 0, "gentrack_set_appearance");
            return;
        }
    }
    if (j->start)
        (void)pthread_barrier_wait(j->start);

    for (f = 0; f < FRAMES; f++) {
        scene_frame(&sc, f, d, &nd, NULL, NULL);
        st = gentrack_step(trk, d, nd, f + 1u, &r);
        if (st != GENTRACK_OK)
            job_fail(j, st, f, "gentrack_step");
        j->hash[f] = hash_result(st, &r);
        j->tracks += r.n_tracks;
        if (f % 50u == 49u) {
            st = gentrack_check(trk);
            if (st != GENTRACK_OK)
                job_fail(j, st, f, "gentrack_check");
        }
    }
}

typedef struct worker {
    job *j;
    void *mem;
    size_t size;
} worker;

static void *worker_main(void *arg)
{
    worker *w = (worker *)arg;
    job_run(w->j, w->mem, w->size);
    return NULL;
}

/* ---- the test ------------------------------------------------------------------- */

static void jobs_default(job *jobs)
{
    memset(jobs, 0, JOBS * sizeof(*jobs));
    jobs[0].name = "clustered";
    jobs[0].scene_seed = 101;
    jobs[0].tracker_seed = 7;
    jobs[0].assoc_mode = GENTRACK_ASSOC_CLUSTERED;
    jobs[0].n_targets = 30;
    jobs[1].name = "global+appearance";
    jobs[1].scene_seed = 202;
    jobs[1].tracker_seed = 9;
    jobs[1].assoc_mode = GENTRACK_ASSOC_GLOBAL;
    jobs[1].n_targets = 24;
    jobs[1].appearance = 1;
}

static void check_job(const job *j, const char *run)
{
    if (j->failed != GENTRACK_OK) {
        print_error("%s run, tracker %s: %s failed at frame %u: %s\n", run, j->name, j->failed_what,
                    (unsigned)j->failed_frame, gentrack_strerror(j->failed));
        fail();
    }
    /* the scenes are busy: the trackers really track */
    assert_true(j->tracks > (uint64_t)FRAMES * 5u);
}

static void test_two_threads(void **state)
{
    static job threaded[JOBS], sequential[JOBS];
    worker w[JOBS];
    pthread_t th[JOBS];
    pthread_barrier_t start;
    void *mem[JOBS];
    size_t size[JOBS];
    uint32_t i, f;
    (void)state;

    jobs_default(threaded);
    jobs_default(sequential);
    for (i = 0; i < JOBS; i++) {
        gentrack_config cfg;
        job_config(&threaded[i], &cfg);
        size[i] = gentrack_mem_size(&cfg);
        assert_true(size[i] > 0);
        mem[i] = calloc(1, size[i]);
        assert_non_null(mem[i]);
        assert_true(((uintptr_t)mem[i] % GENTRACK_ARENA_ALIGN) == 0);
    }

    /* both at once, released together by the barrier */
    assert_int_equal(pthread_barrier_init(&start, NULL, JOBS), 0);
    for (i = 0; i < JOBS; i++) {
        threaded[i].start = &start;
        w[i].j = &threaded[i];
        w[i].mem = mem[i];
        w[i].size = size[i];
        assert_int_equal(pthread_create(&th[i], NULL, worker_main, &w[i]), 0);
    }
    for (i = 0; i < JOBS; i++)
        assert_int_equal(pthread_join(th[i], NULL), 0);
    assert_int_equal(pthread_barrier_destroy(&start), 0);

    /* then one after the other, each in a fresh arena */
    for (i = 0; i < JOBS; i++) {
        memset(mem[i], 0, size[i]);
        job_run(&sequential[i], mem[i], size[i]);
    }

    for (i = 0; i < JOBS; i++) {
        check_job(&threaded[i], "threaded");
        check_job(&sequential[i], "sequential");
        assert_true(threaded[i].tracks == sequential[i].tracks);
        for (f = 0; f < FRAMES; f++) {
            if (threaded[i].hash[f] != sequential[i].hash[f]) {
                print_error("tracker %s: frame %u differs between the threaded and the sequential run "
                            "(%016llx vs %016llx)\n",
                            threaded[i].name, (unsigned)f, (unsigned long long)threaded[i].hash[f],
                            (unsigned long long)sequential[i].hash[f]);
                fail();
            }
        }
    }
    /* different inputs, different outputs: the comparison is not vacuous */
    assert_true(threaded[0].hash[FRAMES - 1u] != threaded[1].hash[FRAMES - 1u]);

    for (i = 0; i < JOBS; i++)
        free(mem[i]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_two_threads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
