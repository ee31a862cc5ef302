/* Configuration defaults and validation: each problem has its own code. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "gentrack/gentrack.h"

static gentrack_config base(void)
{
    gentrack_config c;
    gentrack_config_default(&c);
    return c;
}

static void test_defaults_valid(void **state)
{
    gentrack_config c = base();
    (void)state;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    assert_true(gentrack_mem_size(&c) > 0);
    gentrack_config_default(NULL); /* defined: does nothing */
    assert_int_equal(gentrack_config_validate(NULL), GENTRACK_ERR_NULL);
    assert_int_equal(gentrack_mem_size(NULL), 0);
}

/* The defaults' weight groups sum to one, as the paper requires. */
static void test_defaults_sum_to_one(void **state)
{
    gentrack_config c = base();
    (void)state;
    assert_float_equal(c.noise_share + c.velocity_share, 1.0f, 1e-6f);
    assert_float_equal(c.fitness_history_weight + c.fitness_personal_weight + c.fitness_social_weight, 1.0f, 1e-6f);
    assert_float_equal(c.fitness_appearance_weight + c.fitness_motion_weight, 1.0f, 1e-6f);
    assert_float_equal(c.social_position_weight + c.social_velocity_weight, 1.0f, 1e-6f);
    assert_float_equal(c.cost_motion_weight + c.cost_confidence_weight + c.cost_penalty_weight, 1.0f, 1e-6f);
    assert_float_equal(c.cost_iou_weight + c.cost_distance_weight, 1.0f, 1e-6f);
    assert_true(c.pso_cognitive + c.pso_social > 4.0f);
    assert_true(c.penalty_onset > 1.0f);
    assert_true(c.pair_radius > 1.0f);
}

#define EXPECT(field, value, code)                                                   \
    do {                                                                             \
        gentrack_config c_ = base();                                                 \
        c_.field = value;                                                            \
        assert_int_equal(gentrack_config_validate(&c_), code);                       \
        assert_int_equal(gentrack_mem_size(&c_), 0);                                 \
    } while (0)

/* Two fields broken at once: the code of the one checked first. */
#define EXPECT2(field1, value1, field2, value2, code)                                \
    do {                                                                             \
        gentrack_config c_ = base();                                                 \
        c_.field1 = value1;                                                          \
        c_.field2 = value2;                                                          \
        assert_int_equal(gentrack_config_validate(&c_), code);                       \
    } while (0)

#define EXPECT_VALID(field, value)                                                   \
    do {                                                                             \
        gentrack_config c_ = base();                                                 \
        c_.field = value;                                                            \
        assert_int_equal(gentrack_config_validate(&c_), GENTRACK_OK);                \
        assert_true(gentrack_mem_size(&c_) > 0);                                     \
    } while (0)

static void test_capacities(void **state)
{
    (void)state;
    EXPECT(struct_size, 0, GENTRACK_ERR_CFG_VERSION);
    EXPECT(struct_size, sizeof(gentrack_config) - 8u, GENTRACK_ERR_CFG_VERSION);
    EXPECT(id_base, 0, GENTRACK_ERR_CFG_IDS);
    EXPECT(id_stride, 0, GENTRACK_ERR_CFG_IDS);
    EXPECT(max_targets, 0, GENTRACK_ERR_CFG_MAX_TARGETS);
    EXPECT(max_targets, GENTRACK_MAX_TARGETS_LIMIT + 1, GENTRACK_ERR_CFG_MAX_TARGETS);
    EXPECT(max_targets, UINT32_MAX, GENTRACK_ERR_CFG_MAX_TARGETS);
    EXPECT(max_detections, 0, GENTRACK_ERR_CFG_MAX_DETECTIONS);
    EXPECT(max_detections, UINT32_MAX, GENTRACK_ERR_CFG_MAX_DETECTIONS);
    EXPECT(particles, 0, GENTRACK_ERR_CFG_PARTICLES);
    EXPECT(particles, GENTRACK_PARTICLES_LIMIT + 1, GENTRACK_ERR_CFG_PARTICLES);
    EXPECT(pso_iterations, GENTRACK_PSO_ITERATIONS_LIMIT + 1, GENTRACK_ERR_CFG_PSO_ITERATIONS);
    EXPECT(history_len, 1, GENTRACK_ERR_CFG_HISTORY);
    EXPECT(history_len, GENTRACK_HISTORY_LIMIT + 1, GENTRACK_ERR_CFG_HISTORY);
    EXPECT(regression_window, 0, GENTRACK_ERR_CFG_HISTORY);
    EXPECT(regression_window, 17, GENTRACK_ERR_CFG_HISTORY); /* > history_len 16 */
    EXPECT(descriptor_len, GENTRACK_DESCRIPTOR_LIMIT + 1, GENTRACK_ERR_CFG_DESCRIPTOR);
    EXPECT(image_width, 0, GENTRACK_ERR_CFG_IMAGE_SIZE);
    EXPECT(image_height, GENTRACK_IMAGE_LIMIT + 1, GENTRACK_ERR_CFG_IMAGE_SIZE);
    EXPECT(grid_cell, 0, GENTRACK_ERR_CFG_GRID_CELL);
    EXPECT(grid_cell, 1081, GENTRACK_ERR_CFG_GRID_CELL); /* larger than the image */
    EXPECT(grid_cell, 1, GENTRACK_ERR_CFG_GRID_CELL);    /* 1920x1080 cells: too many labels */
    {
        /* the limit is GENTRACK_GRID_LABEL_LIMIT labels, not one fewer:
         * 255 x 257 2x2 blocks = 65,535 labels fit, 256 x 256 do not */
        gentrack_config g = base();
        g.grid_cell = 1;
        g.image_width = 510;
        g.image_height = 514;
        assert_int_equal(gentrack_config_validate(&g), GENTRACK_OK);
        assert_true(gentrack_mem_size(&g) > 0); /* and the grid places it */
        g.image_width = 512;
        g.image_height = 512;
        assert_int_equal(gentrack_config_validate(&g), GENTRACK_ERR_CFG_GRID_CELL);
    }
    EXPECT(solver_capacity, GENTRACK_SOLVER_LIMIT + 1, GENTRACK_ERR_CFG_SOLVER_CAPACITY);
    EXPECT(weak_max_age_s, 0.0f, GENTRACK_ERR_CFG_MAX_AGE);
    EXPECT(weak_max_age_s, -1.0f, GENTRACK_ERR_CFG_MAX_AGE);
    EXPECT(weak_max_age_s, NAN, GENTRACK_ERR_CFG_MAX_AGE);
    EXPECT(weak_max_age_s, GENTRACK_MAX_COAST_S_LIMIT * 1.01f, GENTRACK_ERR_CFG_MAX_AGE);
    EXPECT(confirm_hits, 0, GENTRACK_ERR_CFG_CONFIRM_HITS);
    EXPECT(confirm_hits, GENTRACK_CONFIRM_HITS_LIMIT + 1, GENTRACK_ERR_CFG_CONFIRM_HITS);
    EXPECT(assoc_mode, 4, GENTRACK_ERR_CFG_ASSOC_MODE);
    EXPECT(region_cols, 0, GENTRACK_ERR_CFG_ASSOC_MODE);
    EXPECT(region_rows, 17, GENTRACK_ERR_CFG_ASSOC_MODE);
    EXPECT(shared_top_n, 129, GENTRACK_ERR_CFG_ASSOC_MODE); /* > solver side 128 */
}

/* solver_capacity 0 (the default) follows max_targets up to
 * GENTRACK_SOLVER_AUTO_MAX; a set value is kept; shared_top_n is checked
 * against the side in use. */
static void test_solver_side(void **state)
{
    gentrack_config c;
    (void)state;
    gentrack_config_default(&c);
    assert_int_equal(c.solver_capacity, 0);
    assert_int_equal(gentrack_solver_side(&c), GENTRACK_SOLVER_AUTO_MAX); /* 256 targets */
    c.max_targets = 32;
    assert_int_equal(gentrack_solver_side(&c), 32);
    c.max_targets = GENTRACK_SOLVER_AUTO_MAX;
    assert_int_equal(gentrack_solver_side(&c), GENTRACK_SOLVER_AUTO_MAX);
    c.max_targets = 1;
    assert_int_equal(gentrack_solver_side(&c), 1);
    c.max_targets = 32;
    c.shared_top_n = 33;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_ASSOC_MODE);
    c.shared_top_n = 32;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    c.solver_capacity = 200;
    assert_int_equal(gentrack_solver_side(&c), 200);
    c.shared_top_n = 33;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    /* a smaller solver is a smaller arena */
    c.solver_capacity = 0;
    c.shared_top_n = 0;
    {
        const size_t auto_size = gentrack_mem_size(&c);
        c.solver_capacity = 128;
        assert_true(auto_size > 0 && auto_size < gentrack_mem_size(&c));
    }
}

/* Time and motion fields: every bad value gets its own code. */
static void test_time_and_motion(void **state)
{
    (void)state;
    EXPECT(frame_rate, 0.0f, GENTRACK_ERR_CFG_FRAME_RATE);
    EXPECT(frame_rate, 0.05f, GENTRACK_ERR_CFG_FRAME_RATE);
    EXPECT(frame_rate, 1000.5f, GENTRACK_ERR_CFG_FRAME_RATE);
    EXPECT(frame_rate, NAN, GENTRACK_ERR_CFG_FRAME_RATE);
    EXPECT(frame_rate, -30.0f, GENTRACK_ERR_CFG_FRAME_RATE);
    EXPECT(max_coast_s, 0.0f, GENTRACK_ERR_CFG_MAX_COAST);
    EXPECT(max_coast_s, -1.0f, GENTRACK_ERR_CFG_MAX_COAST);
    EXPECT(max_coast_s, 3601.0f, GENTRACK_ERR_CFG_MAX_COAST);
    EXPECT(max_coast_s, INFINITY, GENTRACK_ERR_CFG_MAX_COAST);
    EXPECT(report_coast_s, -0.1f, GENTRACK_ERR_CFG_LIFECYCLE);
    EXPECT(report_coast_s, 2.0f, GENTRACK_ERR_CFG_LIFECYCLE); /* > max_coast_s 1.5 */
    EXPECT(report_coast_s, NAN, GENTRACK_ERR_CFG_LIFECYCLE);
    EXPECT(velocity_model, 2, GENTRACK_ERR_CFG_MOTION_MODEL);
    EXPECT(coast_model, 2, GENTRACK_ERR_CFG_MOTION_MODEL);
    EXPECT(filter_gain_x, 0.0f, GENTRACK_ERR_CFG_MOTION_MODEL);
    EXPECT(filter_gain_x, 1.01f, GENTRACK_ERR_CFG_MOTION_MODEL);
    EXPECT(filter_gain_v, -0.1f, GENTRACK_ERR_CFG_MOTION_MODEL);
    EXPECT(filter_gain_v, NAN, GENTRACK_ERR_CFG_MOTION_MODEL);
    EXPECT(coast_spread, -1.0f, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT(coast_spread, 1001.0f, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT(size_gate, 0.5f, GENTRACK_ERR_CFG_MASK_RADIUS); /* 0 or >= 1 */
    EXPECT(size_gate, 101.0f, GENTRACK_ERR_CFG_MASK_RADIUS);
    EXPECT(size_gate, NAN, GENTRACK_ERR_CFG_MASK_RADIUS);
    EXPECT(min_match_iou, -0.01f, GENTRACK_ERR_CFG_MASK_RADIUS);
    EXPECT(min_match_iou, 1.01f, GENTRACK_ERR_CFG_MASK_RADIUS);
    EXPECT(min_match_iou, NAN, GENTRACK_ERR_CFG_MASK_RADIUS);
    EXPECT(min_match_iou, INFINITY, GENTRACK_ERR_CFG_MASK_RADIUS);
    /* the edges of each range are valid */
    EXPECT_VALID(frame_rate, GENTRACK_FRAME_RATE_MIN);
    EXPECT_VALID(frame_rate, GENTRACK_FRAME_RATE_MAX);
    EXPECT_VALID(max_coast_s, GENTRACK_MAX_COAST_S_LIMIT);
    EXPECT_VALID(report_coast_s, 0.0f);
    EXPECT_VALID(report_coast_s, 1.0f);
    EXPECT_VALID(filter_gain_x, 1.0f);
    EXPECT_VALID(filter_gain_v, 0.0f);
    EXPECT_VALID(size_gate, 0.0f);
    EXPECT_VALID(size_gate, 1.0f);
    EXPECT_VALID(min_match_iou, 0.0f);
    EXPECT_VALID(min_match_iou, 1.0f);
    EXPECT_VALID(velocity_model, GENTRACK_VELOCITY_REGRESSION);
    EXPECT_VALID(coast_model, GENTRACK_COAST_PAPER);
}

static void test_weights(void **state)
{
    (void)state;
    EXPECT(box_noise, -0.1f, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT(velocity_noise, NAN, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT(max_speed, INFINITY, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT(noise_share, 0.9f, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT(fitness_history_weight, 0.9f, GENTRACK_ERR_CFG_PSO_WEIGHTS);
    EXPECT(fitness_social_weight, -0.2f, GENTRACK_ERR_CFG_PSO_WEIGHTS);
    EXPECT(fitness_appearance_weight, NAN, GENTRACK_ERR_CFG_FITNESS_WEIGHTS);
    EXPECT(fitness_motion_range, 0.0f, GENTRACK_ERR_CFG_FITNESS_WEIGHTS);
    EXPECT(social_position_weight, 0.2f, GENTRACK_ERR_CFG_SOCIAL);
    EXPECT(neighbour_radius, -1.0f, GENTRACK_ERR_CFG_SOCIAL);
    EXPECT(pso_cognitive, 1.0f, GENTRACK_ERR_CFG_PSO_COEFFS); /* 1 + 2.05 <= 4 */
    EXPECT(pso_social, NAN, GENTRACK_ERR_CFG_PSO_COEFFS);
    EXPECT(cost_motion_weight, 0.9f, GENTRACK_ERR_CFG_COST_WEIGHTS);
    EXPECT(cost_penalty_weight, INFINITY, GENTRACK_ERR_CFG_COST_WEIGHTS);
    EXPECT(cost_iou_weight, 0.2f, GENTRACK_ERR_CFG_MOTION_COST);
    EXPECT(iou_height_weight, 1.5f, GENTRACK_ERR_CFG_MOTION_COST);
    EXPECT(cost_ceiling, 0.0f, GENTRACK_ERR_CFG_COST_CEILING);
    EXPECT(cost_ceiling, 1.01f, GENTRACK_ERR_CFG_COST_CEILING);
    EXPECT(cost_ceiling, NAN, GENTRACK_ERR_CFG_COST_CEILING);
    EXPECT(recovery_threshold, 2.0f, GENTRACK_ERR_CFG_WEAK_UPDATE);
    EXPECT(penalty_onset, 1.0f, GENTRACK_ERR_CFG_WEAK_UPDATE);
    EXPECT(neighbour_follow_cosine, -1.5f, GENTRACK_ERR_CFG_WEAK_UPDATE);
    EXPECT(global_best_trust, NAN, GENTRACK_ERR_CFG_WEAK_UPDATE);
    EXPECT(coast_min_speed, -1.0f, GENTRACK_ERR_CFG_WEAK_UPDATE);
    EXPECT(entrance_penalty, -0.5f, GENTRACK_ERR_CFG_WEAK_UPDATE);
    EXPECT(grid_inflate, -0.1f, GENTRACK_ERR_CFG_GRID_INFLATE);
    EXPECT(grid_inflate, 5.0f, GENTRACK_ERR_CFG_GRID_INFLATE);
    EXPECT(pair_radius, 1.0f, GENTRACK_ERR_CFG_MASK_RADIUS);
    EXPECT(pair_radius, INFINITY, GENTRACK_ERR_CFG_MASK_RADIUS);
    EXPECT(birth_confidence, 1.5f, GENTRACK_ERR_CFG_LIFECYCLE);
    EXPECT(report_penalty, NAN, GENTRACK_ERR_CFG_LIFECYCLE);
    EXPECT(n_entrances, GENTRACK_MAX_ENTRANCES + 1, GENTRACK_ERR_CFG_ENTRANCES);
}

/* Finite is not enough: a gain of 3e38 makes particles, then weak tracks,
 * infinite, and a PSO coefficient of 3e38 makes every cost NaN. Every
 * weight has an upper bound where the arithmetic stays finite (issue 11);
 * the bound itself is accepted. */
static void test_weight_upper_bounds(void **state)
{
    (void)state;
    EXPECT(box_noise, 3e38f, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT(box_noise, 10.5f, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT_VALID(box_noise, 10.0f);
    EXPECT(velocity_noise, 11.0f, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT(box_noise_bound, 11.0f, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT(velocity_noise_bound, 3e38f, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT(max_speed, 1001.0f, GENTRACK_ERR_CFG_SAMPLING);
    EXPECT_VALID(max_speed, 1000.0f);
    EXPECT(pso_cognitive, 3e38f, GENTRACK_ERR_CFG_PSO_COEFFS);
    EXPECT(pso_social, 10.5f, GENTRACK_ERR_CFG_PSO_COEFFS);
    EXPECT_VALID(pso_social, 10.0f);
    EXPECT(fitness_motion_range, 101.0f, GENTRACK_ERR_CFG_FITNESS_WEIGHTS);
    EXPECT(neighbour_radius, 3e38f, GENTRACK_ERR_CFG_SOCIAL);
    EXPECT(penalty_onset, 1001.0f, GENTRACK_ERR_CFG_WEAK_UPDATE);
    EXPECT(coast_min_speed, 2e6f, GENTRACK_ERR_CFG_WEAK_UPDATE);
    EXPECT(pair_radius, 101.0f, GENTRACK_ERR_CFG_MASK_RADIUS);
    EXPECT_VALID(pair_radius, 100.0f);
}

static void test_entrances(void **state)
{
    gentrack_config c = base();
    (void)state;
    c.n_entrances = 1;
    c.entrances[0].x = 0;
    c.entrances[0].y = 0;
    c.entrances[0].w = 100;
    c.entrances[0].h = 1080;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    c.entrances[0].w = NAN;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_ENTRANCES);
    c.entrances[0].w = -1;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_ENTRANCES);
    /* unused slots are not looked at */
    c.n_entrances = 0;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
}

/* Weights given as decimal fractions still sum to one in float. */
static void test_sum_tolerance(void **state)
{
    gentrack_config c = base();
    (void)state;
    c.cost_motion_weight = 0.7f;
    c.cost_confidence_weight = 0.2f;
    c.cost_penalty_weight = 0.1f;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    c.cost_penalty_weight = 0.10005f; /* within 1e-4 */
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    c.cost_penalty_weight = 0.102f;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_COST_WEIGHTS);
}

/*
 * Every float field with a range of its own, as gentrack.h documents it
 * (written out here, not taken from the library): the edges, the floats
 * just outside them, NaN and both infinities. A field whose low edge is
 * excluded has lo_ok 0; pso_cognitive and pso_social at 0 break their
 * documented sum above 4, so theirs is 0 too.
 */
typedef struct float_rule {
    const char *name;
    size_t off;
    float lo, hi;
    int lo_ok;
    gentrack_status code;
} float_rule;

#define RULE(f, lo, hi, lo_ok, code) {#f, offsetof(gentrack_config, f), lo, hi, lo_ok, GENTRACK_ERR_CFG_##code}

static const float_rule float_rules[] = {
    RULE(weak_max_age_s, 0.0f, GENTRACK_MAX_COAST_S_LIMIT, 0, MAX_AGE),
    RULE(frame_rate, GENTRACK_FRAME_RATE_MIN, GENTRACK_FRAME_RATE_MAX, 1, FRAME_RATE),
    RULE(filter_gain_x, 0.0f, 1.0f, 0, MOTION_MODEL),
    RULE(filter_gain_v, 0.0f, 1.0f, 1, MOTION_MODEL),
    RULE(box_noise, 0.0f, 10.0f, 1, SAMPLING),
    RULE(velocity_noise, 0.0f, 10.0f, 1, SAMPLING),
    RULE(box_noise_bound, 0.0f, 10.0f, 1, SAMPLING),
    RULE(velocity_noise_bound, 0.0f, 10.0f, 1, SAMPLING),
    RULE(max_speed, 0.0f, 1000.0f, 1, SAMPLING),
    RULE(coast_spread, 0.0f, 1000.0f, 1, SAMPLING),
    RULE(fitness_motion_range, 0.0f, 100.0f, 0, FITNESS_WEIGHTS),
    RULE(neighbour_radius, 0.0f, 100.0f, 0, SOCIAL),
    RULE(pso_cognitive, 0.0f, 10.0f, 0, PSO_COEFFS),
    RULE(pso_social, 0.0f, 10.0f, 0, PSO_COEFFS),
    RULE(iou_height_weight, 0.0f, 1.0f, 1, MOTION_COST),
    RULE(cost_ceiling, 0.0f, 1.0f, 0, COST_CEILING),
    RULE(recovery_threshold, 0.0f, 1.0f, 1, WEAK_UPDATE),
    RULE(global_best_trust, 0.0f, 1.0f, 1, WEAK_UPDATE),
    RULE(entrance_penalty, 0.0f, 1.0f, 1, WEAK_UPDATE),
    RULE(penalty_onset, 1.0f, 1000.0f, 0, WEAK_UPDATE),
    RULE(neighbour_follow_cosine, -1.0f, 1.0f, 1, WEAK_UPDATE),
    RULE(coast_min_speed, 0.0f, 1e6f, 1, WEAK_UPDATE),
    RULE(grid_inflate, 0.0f, 4.0f, 1, GRID_INFLATE),
    RULE(pair_radius, 1.0f, 100.0f, 0, MASK_RADIUS),
    RULE(min_match_iou, 0.0f, 1.0f, 1, MASK_RADIUS),
    RULE(birth_confidence, 0.0f, 1.0f, 1, LIFECYCLE),
    RULE(report_penalty, 0.0f, 1.0f, 1, LIFECYCLE),
    RULE(appearance_weight, 0.0f, 1.0f, 1, APPEARANCE),
    RULE(appearance_distance, 0.0f, 2.0f, 0, APPEARANCE),
    RULE(appearance_rate, 0.0f, 1.0f, 0, APPEARANCE),
    RULE(reid_s, 0.0f, GENTRACK_MAX_COAST_S_LIMIT, 1, APPEARANCE),
    RULE(reid_similarity, 0.0f, 1.0f, 1, APPEARANCE),
    RULE(reid_radius, 0.0f, 100.0f, 0, APPEARANCE),
};

static gentrack_status validate_with(const float_rule *r, float v)
{
    gentrack_config c = base();
    memcpy((char *)&c + r->off, &v, sizeof v);
    return gentrack_config_validate(&c);
}

static void expect_rule(const float_rule *r, float v, gentrack_status want)
{
    const gentrack_status got = validate_with(r, v);
    if (got != want)
        fail_msg("%s = %g: status %d, want %d", r->name, (double)v, (int)got, (int)want);
}

static void test_every_float_range(void **state)
{
    size_t i;
    (void)state;
    for (i = 0; i < sizeof float_rules / sizeof float_rules[0]; i++) {
        const float_rule *r = &float_rules[i];
        expect_rule(r, r->hi, GENTRACK_OK);
        expect_rule(r, nextafterf(r->hi, HUGE_VALF), r->code);
        expect_rule(r, r->lo, r->lo_ok ? GENTRACK_OK : r->code);
        expect_rule(r, nextafterf(r->lo, HUGE_VALF), r->code == GENTRACK_ERR_CFG_PSO_COEFFS ? r->code : GENTRACK_OK);
        expect_rule(r, nextafterf(r->lo, -HUGE_VALF), r->code);
        expect_rule(r, NAN, r->code);
        expect_rule(r, INFINITY, r->code);
        expect_rule(r, -INFINITY, r->code);
    }
}

/* The edges the table above cannot state: -0.0 (0 for the closed and
 * size_gate's bounds, refused where 0 is), the sum of the PSO coefficients,
 * size_gate's band, report_coast_s against max_coast_s, and which of two
 * problems is reported (the first in the header's order, docs/errors.md).
 * nextafterf(0, +inf) is the smallest denormal: a build that flushes
 * denormals to zero would see it as 0. */
static void test_range_corners(void **state)
{
    gentrack_config c;
    (void)state;
    EXPECT(max_coast_s, -0.0f, GENTRACK_ERR_CFG_MAX_COAST);
    EXPECT(weak_max_age_s, -0.0f, GENTRACK_ERR_CFG_MAX_AGE);
    EXPECT(cost_ceiling, -0.0f, GENTRACK_ERR_CFG_COST_CEILING);
    EXPECT(reid_radius, -0.0f, GENTRACK_ERR_CFG_APPEARANCE);
    EXPECT_VALID(box_noise, -0.0f);
    EXPECT_VALID(min_match_iou, -0.0f);
    EXPECT_VALID(size_gate, -0.0f);
    EXPECT(size_gate, nextafterf(0.0f, 1.0f), GENTRACK_ERR_CFG_MASK_RADIUS);
    EXPECT(size_gate, nextafterf(1.0f, 0.0f), GENTRACK_ERR_CFG_MASK_RADIUS);
    EXPECT(size_gate, -1.0f, GENTRACK_ERR_CFG_MASK_RADIUS);

    c = base();
    c.pso_cognitive = 2.0f;
    c.pso_social = 2.0f; /* the sum must be above 4 */
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_PSO_COEFFS);
    c.pso_social = nextafterf(2.0f, 3.0f); /* the float sum still rounds to 4 */
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_PSO_COEFFS);
    c.pso_cognitive = nextafterf(2.0f, 3.0f); /* the float after 4 */
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);

    c = base();
    c.max_coast_s = 2.0f;
    c.report_coast_s = 2.0f;
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
    c.report_coast_s = nextafterf(2.0f, 3.0f);
    assert_int_equal(gentrack_config_validate(&c), GENTRACK_ERR_CFG_LIFECYCLE);

    /* two problems: the earlier one's code */
    EXPECT2(max_targets, 0, frame_rate, NAN, GENTRACK_ERR_CFG_MAX_TARGETS);
    EXPECT2(frame_rate, NAN, box_noise, -1.0f, GENTRACK_ERR_CFG_FRAME_RATE);
    EXPECT2(cost_ceiling, 0.0f, reid_radius, 0.0f, GENTRACK_ERR_CFG_COST_CEILING);
    EXPECT2(velocity_model, 9, coast_spread, -1.0f, GENTRACK_ERR_CFG_MOTION_MODEL);
    EXPECT2(reid_radius, 0.0f, id_stride, 0, GENTRACK_ERR_CFG_APPEARANCE);
}

/* The weight groups that must sum to one: each member non-negative and
 * finite, the sum within 1e-4 of one. */
static void test_every_sum_group(void **state)
{
    static const struct {
        size_t off[3];
        int n;
        gentrack_status code;
    } groups[] = {
        {{offsetof(gentrack_config, noise_share), offsetof(gentrack_config, velocity_share)}, 2, GENTRACK_ERR_CFG_SAMPLING},
        {{offsetof(gentrack_config, fitness_history_weight), offsetof(gentrack_config, fitness_personal_weight),
          offsetof(gentrack_config, fitness_social_weight)}, 3, GENTRACK_ERR_CFG_PSO_WEIGHTS},
        {{offsetof(gentrack_config, fitness_appearance_weight), offsetof(gentrack_config, fitness_motion_weight)}, 2,
         GENTRACK_ERR_CFG_FITNESS_WEIGHTS},
        {{offsetof(gentrack_config, social_position_weight), offsetof(gentrack_config, social_velocity_weight)}, 2,
         GENTRACK_ERR_CFG_SOCIAL},
        {{offsetof(gentrack_config, cost_motion_weight), offsetof(gentrack_config, cost_confidence_weight),
          offsetof(gentrack_config, cost_penalty_weight)}, 3, GENTRACK_ERR_CFG_COST_WEIGHTS},
        {{offsetof(gentrack_config, cost_iou_weight), offsetof(gentrack_config, cost_distance_weight)}, 2,
         GENTRACK_ERR_CFG_MOTION_COST},
    };
    size_t g;
    int m, k;
    (void)state;
    for (g = 0; g < sizeof groups / sizeof groups[0]; g++) {
        for (m = 0; m < groups[g].n; m++) {
            const float bad[] = {NAN, INFINITY, -INFINITY, -0.25f};
            gentrack_config c = base();
            float *w[3];
            for (k = 0; k < groups[g].n; k++)
                w[k] = (float *)((char *)&c + groups[g].off[k]);
            /* all the weight on member m: valid */
            for (k = 0; k < groups[g].n; k++)
                *w[k] = k == m ? 1.0f : 0.0f;
            assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
            *w[m] = 1.00005f; /* within 1e-4 */
            assert_int_equal(gentrack_config_validate(&c), GENTRACK_OK);
            *w[m] = 1.001f;
            assert_int_equal(gentrack_config_validate(&c), groups[g].code);
            *w[m] = 0.999f;
            assert_int_equal(gentrack_config_validate(&c), groups[g].code);
            for (k = 0; k < 4; k++) {
                *w[m] = bad[k];
                assert_int_equal(gentrack_config_validate(&c), groups[g].code);
            }
            /* a negative member balanced by another is still refused */
            *w[m] = 1.25f;
            *w[(m + 1) % groups[g].n] = -0.25f;
            assert_int_equal(gentrack_config_validate(&c), groups[g].code);
        }
    }
}

static void test_strerror(void **state)
{
    int s;
    (void)state;
    for (s = 0; s < GENTRACK_STATUS_COUNT_; s++) {
        const char *msg = gentrack_strerror((gentrack_status)s);
        assert_non_null(msg);
        assert_true(strlen(msg) > 5);
        assert_string_not_equal(msg, "unknown gentrack status code");
    }
    assert_string_equal(gentrack_strerror(GENTRACK_STATUS_COUNT_), "unknown gentrack status code");
    assert_string_equal(gentrack_strerror((gentrack_status)-1), "unknown gentrack status code");
    assert_string_equal(gentrack_strerror((gentrack_status)9999), "unknown gentrack status code");
}

static void test_version(void **state)
{
    (void)state;
    /* the header, the library and meson.build agree on the version */
    assert_string_equal(gentrack_version(), GENTRACK_EXPECTED_VERSION);
    assert_int_equal(gentrack_version_number(), GENTRACK_VERSION_NUMBER);
    assert_int_equal(GENTRACK_VERSION_NUMBER, 0x000200);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_solver_side),
        cmocka_unit_test(test_defaults_valid),   cmocka_unit_test(test_defaults_sum_to_one),
        cmocka_unit_test(test_capacities),       cmocka_unit_test(test_weights),
        cmocka_unit_test(test_weight_upper_bounds),
        cmocka_unit_test(test_time_and_motion),
        cmocka_unit_test(test_entrances),        cmocka_unit_test(test_sum_tolerance),
        cmocka_unit_test(test_every_float_range), cmocka_unit_test(test_every_sum_group),
        cmocka_unit_test(test_range_corners),
        cmocka_unit_test(test_strerror),         cmocka_unit_test(test_version),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
