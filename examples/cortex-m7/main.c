/* gentrack on a Cortex-M7 (and, the same program, on the host).
 *
 * A deterministic built-in scene: 6 to 10 people walking for 300 frames in a
 * 640x480 image, some crossing, some hidden for a few frames (behind someone
 * nearer the camera, or behind something), a missed detection now and then,
 * a stray low-confidence box once in a while. Everything comes from a
 * 32-bit xorshift generator and integer arithmetic (positions in 1/16
 * pixel), so the host and the target feed the tracker the same floats.
 *
 * After every gentrack_step it prints
 *     frame <n> crc <FNV-1a 32 of the reported tracks> live <tracks> shown <reported>
 * where the checksum covers the raw bits of every reported track's id, box,
 * velocities, penalty and age, then the live track count. At the end:
 *     total crc <FNV-1a 32 of the frame checksums> frames 300
 * Then the tracker is reset and a second scene is seen by a camera that
 * pans back and forth, its motion not given, so the tracker estimates it
 * from the boxes (camera_estimate); after each of its 60 steps
 *     pan <n> crc <checksum> camera <source> <pairs>
 * where the checksum also covers the camera motion the step applied.
 * tests/run_all.sh runs it under QEMU and on the host and fails when a line
 * differs (the pan lines only for a build with the estimate). On the target (platform_measures()) it also prints the stack
 * high-water mark of every public call it makes and the instructions per
 * gentrack_step. No heap, no stdio: the platform layer (platform.h) writes
 * the strings this file formats. */
#include <stdint.h>
#include <string.h>

#include "gentrack/gentrack.h"
#include "platform.h"

/* The tracker: capacities only, every other field keeps its default. */
#define T 32       /* max_targets */
#define D 64       /* max_detections */
#define S 16       /* particles */
#define IMG_W 640
#define IMG_H 480
#define H 8        /* history_len (the default) */
#define CELL 8     /* grid_cell (the default) */
#define K 32       /* gentrack_solver_side(): solver_capacity 0 gives min(T, 128) */

static uint64_t arena[GENTRACK_MEM_SIZE_BOUND(T, D, S, H, 0, IMG_W, IMG_H, CELL, K) / 8];

#define FRAMES 300u
#define MAX_PEOPLE 10u
#define SUB 16 /* positions are in 1/SUB pixel */

/* ---- output: a line buffer and integer formatting ------------------------ */

static char line[160];
static uint32_t line_len;

static void out_str(const char *s)
{
    while (*s && line_len + 1u < sizeof(line))
        line[line_len++] = *s++;
}

static void out_u32(uint32_t v)
{
    char digits[10];
    int n = 0;
    do {
        digits[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u);
    while (n > 0 && line_len + 1u < sizeof(line))
        line[line_len++] = digits[--n];
}

static void out_hex(uint32_t v)
{
    int i;
    for (i = 28; i >= 0 && line_len + 1u < sizeof(line); i -= 4)
        line[line_len++] = "0123456789abcdef"[(v >> i) & 0xFu];
}

static void out_end(void)
{
    line[line_len++] = '\n'; /* out_* always leave room for it */
    line[line_len] = '\0';
    platform_write(line);
    line_len = 0;
}

static void fail(const char *what, const char *why)
{
    out_str("FAIL: ");
    out_str(what);
    if (why) {
        out_str(": ");
        out_str(why);
    }
    out_end();
    platform_exit(1);
}

/* ---- the scene ----------------------------------------------------------- */

static uint32_t rng_state = 0x2545F491u;

static uint32_t rng_next(void) /* xorshift32 */
{
    uint32_t x = rng_state;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    rng_state = x;
    return x;
}

static uint32_t rng_below(uint32_t n)
{
    return rng_next() % n;
}

/* A signed value in [-r, r]. */
static int32_t rng_pm(uint32_t r)
{
    return (int32_t)rng_below(2u * r + 1u) - (int32_t)r;
}

typedef struct person {
    int32_t x, y;               /* top-left, 1/SUB pixel */
    int32_t vx, vy;             /* 1/SUB pixel per frame */
    int32_t w, h;               /* 1/SUB pixel */
    uint32_t enter, leave;      /* in view for frames [enter, leave) */
    uint32_t hidden_from, hidden_len; /* behind something for these frames */
} person;

static person people[MAX_PEOPLE];
static uint32_t n_people;
static gentrack_detection dets[MAX_PEOPLE + 1u];

static int32_t clamp_i32(int32_t v, int32_t lo, int32_t hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

static void scene_init(void)
{
    uint32_t i;
    n_people = 6u + rng_below(5u);
    for (i = 0; i < n_people; i++) {
        person *p = &people[i];
        int32_t speed = 16 + (int32_t)rng_below(40u); /* 1 to 3.4 pixels per frame */
        p->w = (28 + (int32_t)rng_below(24u)) * SUB;
        p->h = 2 * p->w + (20 + (int32_t)rng_below(30u)) * SUB;
        if (i % 2u == 1u) {
            /* the odd ones walk against the one before, in its lane: they cross */
            p->y = clamp_i32(people[i - 1u].y + rng_pm(24u) * SUB, 0, IMG_H * SUB - p->h);
            p->x = IMG_W * SUB - p->w - (int32_t)rng_below(IMG_W / 3u) * SUB;
            p->vx = -speed;
        } else {
            p->y = (40 + (int32_t)rng_below((uint32_t)(IMG_H - 80 - p->h / SUB))) * SUB;
            p->x = (int32_t)rng_below(IMG_W / 3u) * SUB;
            p->vx = speed;
        }
        p->vy = rng_pm(4u);
        p->enter = i < 4u ? 1u : 1u + rng_below(120u);
        p->leave = rng_below(3u) == 0u ? 150u + rng_below(150u) : FRAMES + 1u;
        p->hidden_from = 30u + rng_below(220u);
        p->hidden_len = 3u + rng_below(6u);
    }
}

/* Moves everyone one frame on; they turn at the image border. */
static void scene_move(void)
{
    uint32_t i;
    for (i = 0; i < n_people; i++) {
        person *p = &people[i];
        int32_t max_x = IMG_W * SUB - p->w, max_y = IMG_H * SUB - p->h;
        p->x += p->vx;
        p->y += p->vy;
        if (p->x < 0 || p->x > max_x) {
            p->x = p->x < 0 ? -p->x : 2 * max_x - p->x;
            p->vx = -p->vx;
        }
        if (p->y < 0 || p->y > max_y) {
            p->y = p->y < 0 ? -p->y : 2 * max_y - p->y;
            p->vy = -p->vy;
        }
    }
}

static int in_view(const person *p, uint32_t f)
{
    return f >= p->enter && f < p->leave;
}

/* Person i is hidden by someone nearer the camera (lower feet in the image)
 * who covers at least 60% of it. */
static int covered(uint32_t i, uint32_t f)
{
    const person *a = &people[i];
    uint32_t j;
    for (j = 0; j < n_people; j++) {
        const person *b = &people[j];
        int32_t ix, iy;
        if (j == i || !in_view(b, f))
            continue;
        if (b->y + b->h < a->y + a->h || (b->y + b->h == a->y + a->h && j > i))
            continue;
        ix = (a->x + a->w < b->x + b->w ? a->x + a->w : b->x + b->w) - (a->x > b->x ? a->x : b->x);
        iy = (a->y + a->h < b->y + b->h ? a->y + a->h : b->y + b->h) - (a->y > b->y ? a->y : b->y);
        if (ix > 0 && iy > 0 && 5 * ix * iy >= 3 * a->w * a->h)
            return 1;
    }
    return 0;
}

static float px(int32_t sub)
{
    return (float)sub * (1.0f / (float)SUB); /* exact: small integers, a power of two */
}

/* This frame's detections; the generator is drawn from in the same order
 * whatever is detected. */
static uint32_t scene_detect(uint32_t f)
{
    uint32_t i, n = 0;
    for (i = 0; i < n_people; i++) {
        const person *p = &people[i];
        int32_t jx = rng_pm(16u), jy = rng_pm(16u), jw = rng_pm(8u), jh = rng_pm(12u);
        uint32_t conf = 55u + rng_below(41u);
        int missed = rng_below(40u) == 0u;
        if (!in_view(p, f) || missed || (f >= p->hidden_from && f < p->hidden_from + p->hidden_len) ||
            covered(i, f))
            continue;
        dets[n].x = px(p->x + jx);
        dets[n].y = px(p->y + jy);
        dets[n].w = px(p->w + jw);
        dets[n].h = px(p->h + jh);
        dets[n].confidence = (float)conf / 100.0f;
        dets[n].class_id = 0;
        n++;
    }
    if (rng_below(25u) == 0u) { /* a stray box */
        dets[n].x = (float)rng_below(IMG_W - 40u);
        dets[n].y = (float)rng_below(IMG_H - 90u);
        dets[n].w = 30.0f + (float)rng_below(10u);
        dets[n].h = 60.0f + (float)rng_below(30u);
        dets[n].confidence = (float)(30u + rng_below(20u)) / 100.0f;
        dets[n].class_id = 0;
        n++;
    }
    return n;
}

/* ---- checksums ------------------------------------------------------------ */

#define FNV_BASIS 2166136261u
#define FNV_PRIME 16777619u

static uint32_t fnv_u32(uint32_t h, uint32_t v) /* the 4 bytes, little-endian */
{
    int i;
    for (i = 0; i < 4; i++) {
        h ^= (v >> (8 * i)) & 0xFFu;
        h *= FNV_PRIME;
    }
    return h;
}

static uint32_t fnv_f32(uint32_t h, float f)
{
    uint32_t bits;
    memcpy(&bits, &f, sizeof(bits));
    return fnv_u32(h, bits);
}

static uint32_t frame_crc(const gentrack_result *res, uint32_t *shown)
{
    uint32_t h = FNV_BASIS, t;
    *shown = 0;
    for (t = 0; t < res->n_tracks; t++) {
        const gentrack_track *k = &res->tracks[t];
        if (!k->reported)
            continue;
        h = fnv_u32(h, k->id);
        h = fnv_f32(h, k->x);
        h = fnv_f32(h, k->y);
        h = fnv_f32(h, k->w);
        h = fnv_f32(h, k->h);
        h = fnv_f32(h, k->vx);
        h = fnv_f32(h, k->vy);
        h = fnv_f32(h, k->vw);
        h = fnv_f32(h, k->vh);
        h = fnv_f32(h, k->penalty);
        h = fnv_f32(h, k->age);
        (*shown)++;
    }
    return fnv_u32(h, res->n_tracks);
}

/* The camera motion a step applied, into a frame checksum. */
static uint32_t camera_crc(uint32_t h, const gentrack_result *res)
{
    uint32_t i;
    h = fnv_u32(h, res->camera.source);
    h = fnv_u32(h, res->camera.pairs);
    h = fnv_f32(h, res->camera.residual);
    for (i = 0; i < 6u; i++)
        h = fnv_f32(h, res->camera.motion.m[i]);
    return h;
}

/* ---- measurements (target only) ------------------------------------------ */

enum {
    CALL_CONFIG_DEFAULT,
    CALL_SOLVER_SIDE,
    CALL_CONFIG_VALIDATE,
    CALL_MEM_SIZE,
    CALL_INIT,
    CALL_STEP,
    CALL_CHECK,
    CALL_DIAGNOSTICS,
    CALL_COUNT
};

static const char *const call_name[CALL_COUNT] = {
    "gentrack_config_default", "gentrack_solver_side", "gentrack_config_validate",
    "gentrack_mem_size",       "gentrack_init",        "gentrack_step",
    "gentrack_check",          "gentrack_get_diagnostics",
};

static uint32_t stack_max[CALL_COUNT];
static uint32_t step_insns[FRAMES];

static void note_stack(int call, uint32_t used)
{
    if (used == 0xFFFFFFFFu)
        fail(call_name[call], "the stack overflowed its region");
    if (used > stack_max[call])
        stack_max[call] = used;
}

/* Paints the stack, makes the call, records its high-water mark. Expanded in
 * main, so the call is made from the frame that painted. */
#define MEASURED(which, call)                           \
    do {                                                \
        platform_stack_paint();                         \
        call;                                           \
        note_stack((which), platform_stack_used());     \
    } while (0)

static void sort_u32(uint32_t *a, uint32_t n)
{
    uint32_t i, j;
    for (i = 1; i < n; i++) {
        uint32_t v = a[i];
        for (j = i; j > 0 && a[j - 1u] > v; j--)
            a[j] = a[j - 1u];
        a[j] = v;
    }
}

static void report_measurements(size_t arena_used)
{
    uint32_t expected, measured, i, max_frame = 0;
    int c;
    for (i = 1; i < FRAMES; i++)
        if (step_insns[i] > step_insns[max_frame])
            max_frame = i;
    for (c = 0; c < CALL_COUNT; c++) {
        out_str("stack ");
        out_str(call_name[c]);
        out_str(" ");
        out_u32(stack_max[c]);
        out_end();
    }
    out_str("clock ");
    out_str(platform_clock_source());
    out_end();
    if (platform_calibrate(&expected, &measured)) {
        uint32_t diff = measured > expected ? measured - expected : expected - measured;
        out_str("calibration loop of ");
        out_u32(expected);
        out_str(" instructions measured ");
        out_u32(measured);
        out_str(diff <= expected / 100u ? " ok" : " MISMATCH (not run with -icount shift=0?)");
        out_end();
    }
    out_str("insns_per_step max ");
    out_u32(step_insns[max_frame]);
    out_str(" at frame ");
    out_u32(max_frame + 1u);
    sort_u32(step_insns, FRAMES);
    out_str(" median ");
    out_u32((uint32_t)(((uint64_t)step_insns[FRAMES / 2u - 1u] + step_insns[FRAMES / 2u]) / 2u));
    out_str(" min ");
    out_u32(step_insns[0]);
    out_end();
    out_str("arena bytes ");
    out_u32((uint32_t)arena_used);
    out_str(" of ");
    out_u32((uint32_t)sizeof(arena));
    out_str(" static");
    out_end();
}

/* ---- the run ----------------------------------------------------------------- */

#define PAN_FRAMES 60u
#define PAN_SPEED (10 * SUB) /* 1/SUB pixel per frame */
#define PAN_HALF 6u          /* frames each way: +-60 pixels */

/* The camera's offset at frame f, 1/SUB pixel: a triangle wave. */
static int32_t pan_offset(uint32_t f)
{
    const uint32_t ph = f % (4u * PAN_HALF);
    const int32_t steps = ph < PAN_HALF ? (int32_t)ph
                        : ph < 3u * PAN_HALF ? (int32_t)(2u * PAN_HALF) - (int32_t)ph
                                             : (int32_t)ph - (int32_t)(4u * PAN_HALF);
    return PAN_SPEED * steps;
}

/* The second scene: everyone seen through the panning camera. */
static void pan_run(gentrack_tracker *trk)
{
    gentrack_result res;
    gentrack_status st;
    uint32_t f, i;
    if (gentrack_reset(trk) != GENTRACK_OK)
        fail("gentrack_reset", NULL);
    rng_state = 0x9E3779B9u;
    scene_init();
    for (f = 1; f <= PAN_FRAMES; f++) {
        uint32_t n, crc, shown;
        scene_move();
        n = scene_detect(f);
        for (i = 0; i < n; i++)
            dets[i].x -= px(pan_offset(f));
        st = gentrack_step(trk, dets, n, f, &res);
        if (st != GENTRACK_OK)
            fail("gentrack_step (pan)", gentrack_strerror(st));
        crc = camera_crc(frame_crc(&res, &shown), &res);
        out_str("pan ");
        out_u32(f);
        out_str(" crc ");
        out_hex(crc);
        out_str(" camera ");
        out_u32(res.camera.source);
        out_str(" ");
        out_u32(res.camera.pairs);
        out_end();
    }
}

int main(void)
{
    gentrack_config cfg;
    gentrack_tracker *trk = NULL;
    gentrack_result res;
    gentrack_diagnostics diag;
    gentrack_status st = GENTRACK_OK;
    size_t need = 0;
    uint32_t f, side = 0, total = FNV_BASIS;

    platform_init();
    scene_init();

    MEASURED(CALL_CONFIG_DEFAULT, gentrack_config_default(&cfg));
    cfg.max_targets = T;
    cfg.max_detections = D;
    cfg.particles = S;
    cfg.image_width = IMG_W;
    cfg.image_height = IMG_H;
    MEASURED(CALL_SOLVER_SIDE, side = gentrack_solver_side(&cfg));
    if (cfg.history_len != H || cfg.grid_cell != CELL || side != K)
        fail("arena", "the defaults changed: update H, CELL and K");

    MEASURED(CALL_CONFIG_VALIDATE, st = gentrack_config_validate(&cfg));
    if (st != GENTRACK_OK)
        fail("gentrack_config_validate", gentrack_strerror(st));
    MEASURED(CALL_MEM_SIZE, need = gentrack_mem_size(&cfg));
    if (need == 0 || need > sizeof(arena))
        fail("gentrack_mem_size", need == 0 ? "invalid configuration" : "larger than GENTRACK_MEM_SIZE_BOUND");
    MEASURED(CALL_INIT, st = gentrack_init(&trk, &cfg, arena, sizeof(arena)));
    if (st != GENTRACK_OK)
        fail("gentrack_init", gentrack_strerror(st));

    out_str("scene ");
    out_u32(n_people);
    out_str(" people, ");
    out_u32(FRAMES);
    out_str(" frames, ");
    out_u32(IMG_W);
    out_str("x");
    out_u32(IMG_H);
    out_end();

    for (f = 1; f <= FRAMES; f++) {
        uint32_t n, t0, t1, crc, shown;
        scene_move();
        n = scene_detect(f);
        platform_stack_paint();
        t0 = platform_instructions();
        st = gentrack_step(trk, dets, n, f, &res);
        t1 = platform_instructions();
        note_stack(CALL_STEP, platform_stack_used());
        if (st != GENTRACK_OK)
            fail("gentrack_step", gentrack_strerror(st));
        step_insns[f - 1u] = t1 - t0;
        MEASURED(CALL_CHECK, st = gentrack_check(trk));
        if (st != GENTRACK_OK)
            fail("gentrack_check", gentrack_strerror(st));

        crc = frame_crc(&res, &shown);
        total = fnv_u32(total, crc);
        out_str("frame ");
        out_u32(f);
        out_str(" crc ");
        out_hex(crc);
        out_str(" live ");
        out_u32(res.n_tracks);
        out_str(" shown ");
        out_u32(shown);
        out_end();
    }

    MEASURED(CALL_DIAGNOSTICS, st = gentrack_get_diagnostics(trk, &diag));
    if (st != GENTRACK_OK)
        fail("gentrack_get_diagnostics", gentrack_strerror(st));
    out_str("total crc ");
    out_hex(total);
    out_str(" frames ");
    out_u32(FRAMES);
    out_end();
    if (platform_measures())
        report_measurements(diag.arena_bytes);
    pan_run(trk);
    return 0;
}
