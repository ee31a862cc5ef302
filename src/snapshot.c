/* Saving, restoring and copying a tracker, and changing a live tracker's
 * weights (gentrack 0.2). An image is the tracker's state without any
 * pointer: a head (format, platform fingerprint, sizes, checksum), the
 * configuration, the scalar state, then the arena's bytes after the tracker
 * header. The arena's sub-objects hold numbers only, and the layout follows
 * from the configuration, so the bytes land in the same places of any arena
 * laid out for the same configuration, at any address. */
#include <string.h>

#include "tracker.h"

#define IMAGE_MAGIC 0x49535447u /* "GTSI" */
#define IMAGE_FORMAT 1u
#define IMAGE_ENDIAN 0x01020304u

typedef struct image_head {
    uint32_t magic;
    uint32_t format;
    uint32_t lib_version;   /* GENTRACK_VERSION_NUMBER of the writer */
    uint32_t endian;        /* IMAGE_ENDIAN as the writer stores it */
    uint32_t header_size;   /* sizeof(gentrack_tracker): word size and build of the writer */
    uint32_t guard_bytes;   /* GENTRACK_GUARD_BYTES of the writer */
    uint32_t config_size;   /* sizeof(gentrack_config) */
    uint32_t state_size;    /* sizeof(image_state) */
    uint64_t arena_size;
    uint64_t payload_size;  /* arena bytes after the tracker header */
    uint64_t checksum;      /* FNV-1a 64 of everything after the head */
} image_head;

typedef struct image_state {
    gentrack_lanes rng;
    uint32_t next_id, frames, last_frame, last_clock_ms, has_clock, n_tracks;
    float steps;
    uint32_t next_group_id, n_groups;
} image_state;

/* Where the first sub-object after the tracker header starts: the layout
 * takes the header first, rounded up to GENTRACK_ARENA_ALIGN, then its
 * guard bytes. */
static size_t payload_offset(void)
{
    return ((sizeof(gentrack_tracker) + GENTRACK_ARENA_ALIGN - 1u) & ~(size_t)(GENTRACK_ARENA_ALIGN - 1u)) +
           GENTRACK_GUARD_BYTES;
}

static uint64_t fnv1a(uint64_t h, const uint8_t *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        h ^= p[i];
        h *= UINT64_C(0x100000001b3);
    }
    return h;
}

#define FNV_BASIS UINT64_C(0xcbf29ce484222325)

/* The tracker's scalar state, the part of it the arena's payload lacks. */
static void state_of(const gentrack_tracker *trk, image_state *st)
{
    memset(st, 0, sizeof(*st));
    st->rng = trk->rng;
    st->next_id = trk->next_id;
    st->frames = trk->frames;
    st->last_frame = trk->last_frame;
    st->last_clock_ms = trk->last_clock_ms;
    st->has_clock = trk->has_clock;
    st->n_tracks = trk->tracks.n;
    st->steps = trk->steps;
    st->next_group_id = trk->groups.next_id;
    st->n_groups = trk->groups.n_prev;
}

static int tracker_ok(const gentrack_tracker *trk)
{
    return trk->magic == GENTRACK_MAGIC && trk->arena == (const void *)trk;
}

size_t gentrack_save_size(const gentrack_tracker *trk)
{
    if (!trk || !tracker_ok(trk) || trk->arena_size < payload_offset())
        return 0;
    return sizeof(image_head) + sizeof(gentrack_config) + sizeof(image_state) + (trk->arena_size - payload_offset());
}

gentrack_status gentrack_save(const gentrack_tracker *trk, void *buf, size_t cap, size_t *written)
{
    const size_t need = gentrack_save_size(trk);
    uint8_t *out = buf;
    image_head head;
    image_state st;
    gentrack_status s;

    if (written)
        *written = 0;
    if (!trk || !buf)
        return GENTRACK_ERR_NULL;
    s = gentrack_check(trk);
    if (s != GENTRACK_OK)
        return s;
    if (cap < need)
        return GENTRACK_ERR_MEM_TOO_SMALL;
    memset(&head, 0, sizeof(head));
    state_of(trk, &st);
    head.magic = IMAGE_MAGIC;
    head.format = IMAGE_FORMAT;
    head.lib_version = GENTRACK_VERSION_NUMBER;
    head.endian = IMAGE_ENDIAN;
    head.header_size = (uint32_t)sizeof(gentrack_tracker);
    head.guard_bytes = GENTRACK_GUARD_BYTES;
    head.config_size = (uint32_t)sizeof(gentrack_config);
    head.state_size = (uint32_t)sizeof(image_state);
    head.arena_size = trk->arena_size;
    head.payload_size = trk->arena_size - payload_offset();
    memcpy(out + sizeof(head), &trk->cfg, sizeof(gentrack_config));
    memcpy(out + sizeof(head) + sizeof(gentrack_config), &st, sizeof(st));
    memcpy(out + sizeof(head) + sizeof(gentrack_config) + sizeof(st), (const uint8_t *)trk + payload_offset(),
           (size_t)head.payload_size);
    head.checksum = fnv1a(FNV_BASIS, out + sizeof(head), need - sizeof(head));
    memcpy(out, &head, sizeof(head));
    if (written)
        *written = need;
    return GENTRACK_OK;
}

/* The image's head describes this platform's images and its sizes add up. */
static int head_ok(const image_head *h, size_t size)
{
    /* every head field is checked: the checksum covers what follows the head */
    return h->magic == IMAGE_MAGIC && h->format == IMAGE_FORMAT && h->endian == IMAGE_ENDIAN &&
           h->lib_version == GENTRACK_VERSION_NUMBER &&
           h->header_size == sizeof(gentrack_tracker) && h->guard_bytes == GENTRACK_GUARD_BYTES &&
           h->config_size == sizeof(gentrack_config) && h->state_size == sizeof(image_state) &&
           h->arena_size >= payload_offset() && h->payload_size == h->arena_size - payload_offset() &&
           h->payload_size <= size && size - h->payload_size == sizeof(image_head) + sizeof(gentrack_config) +
                                                                  sizeof(image_state);
}

/* Fills a freshly initialised tracker with src's state and bytes. */
static void transplant(gentrack_tracker *dst, const image_state *st, const uint8_t *payload, size_t n)
{
    memcpy((uint8_t *)dst + payload_offset(), payload, n);
    dst->rng = st->rng;
    dst->next_id = st->next_id;
    dst->frames = st->frames;
    dst->last_frame = st->last_frame;
    dst->last_clock_ms = st->last_clock_ms;
    dst->has_clock = st->has_clock ? 1u : 0u;
    dst->steps = st->steps;
    dst->tracks.n = st->n_tracks;
    dst->groups.next_id = st->next_group_id;
    dst->groups.n_prev = st->n_groups;
}

/* One member of the image's (possibly unaligned) scalar state, read where
 * it lies instead of copying the whole state to the stack. */
#define IMAGE_STATE_READ(dst, state, member) \
    memcpy(&(dst), (state) + offsetof(image_state, member), sizeof(((image_state *)0)->member))

/* transplant() from the image bytes: the scalar state lands in the tracker
 * member by member (restore keeps its stack small). */
static void transplant_image(gentrack_tracker *dst, const uint8_t *state, const uint8_t *payload, size_t n)
{
    uint32_t has_clock;
    memcpy((uint8_t *)dst + payload_offset(), payload, n);
    IMAGE_STATE_READ(dst->rng, state, rng);
    IMAGE_STATE_READ(dst->next_id, state, next_id);
    IMAGE_STATE_READ(dst->frames, state, frames);
    IMAGE_STATE_READ(dst->last_frame, state, last_frame);
    IMAGE_STATE_READ(dst->last_clock_ms, state, last_clock_ms);
    IMAGE_STATE_READ(has_clock, state, has_clock);
    dst->has_clock = has_clock ? 1u : 0u;
    IMAGE_STATE_READ(dst->steps, state, steps);
    IMAGE_STATE_READ(dst->tracks.n, state, n_tracks);
    IMAGE_STATE_READ(dst->groups.next_id, state, next_group_id);
    IMAGE_STATE_READ(dst->groups.n_prev, state, n_groups);
}

gentrack_status gentrack_restore(gentrack_tracker **out, const void *image, size_t size, void *mem, size_t mem_size)
{
    const uint8_t *in = image, *state;
    image_head head;
    gentrack_config cfg;
    gentrack_tracker *trk;
    gentrack_status s;
    uint32_t n_tracks, n_groups;
    float steps;

    if (out)
        *out = NULL;
    if (!out || !image || !mem)
        return GENTRACK_ERR_NULL;
    if (size < sizeof(head))
        return GENTRACK_ERR_BAD_IMAGE;
    memcpy(&head, in, sizeof(head));
    if (!head_ok(&head, size) || fnv1a(FNV_BASIS, in + sizeof(head), size - sizeof(head)) != head.checksum)
        return GENTRACK_ERR_BAD_IMAGE;
    memcpy(&cfg, in + sizeof(head), sizeof(cfg));
    state = in + sizeof(head) + sizeof(cfg);
    IMAGE_STATE_READ(n_tracks, state, n_tracks);
    IMAGE_STATE_READ(n_groups, state, n_groups);
    IMAGE_STATE_READ(steps, state, steps);
    if (gentrack_config_validate(&cfg) != GENTRACK_OK || gentrack_mem_size(&cfg) != head.arena_size ||
        n_tracks > cfg.max_targets || !(steps > 0.0f) || n_groups > cfg.max_targets ||
        (cfg.assoc_mode == GENTRACK_ASSOC_GLOBAL && n_groups != 0))
        return GENTRACK_ERR_BAD_IMAGE;
    s = gentrack_init(&trk, &cfg, mem, mem_size);
    if (s != GENTRACK_OK)
        return s;
    transplant_image(trk, state, state + sizeof(image_state), (size_t)head.payload_size);
    if (gentrack_check(trk) != GENTRACK_OK) {
        trk->magic = 0; /* not a tracker: every call refuses it */
        return GENTRACK_ERR_BAD_IMAGE;
    }
    *out = trk;
    return GENTRACK_OK;
}

gentrack_status gentrack_copy(gentrack_tracker **out, const gentrack_tracker *src, void *mem, size_t mem_size)
{
    image_state st;
    gentrack_tracker *trk;
    gentrack_status s;

    if (out)
        *out = NULL;
    if (!out || !src || !mem)
        return GENTRACK_ERR_NULL;
    s = gentrack_check(src);
    if (s != GENTRACK_OK)
        return s;
    if ((const void *)mem == (const void *)src)
        return GENTRACK_ERR_BAD_ARGUMENT;
    s = gentrack_init(&trk, &src->cfg, mem, mem_size);
    if (s != GENTRACK_OK)
        return s;
    state_of(src, &st);
    transplant(trk, &st, (const uint8_t *)src + payload_offset(), src->arena_size - payload_offset());
    trk->describe = src->describe;
    trk->describe_user = src->describe_user;
    trk->clock = src->clock;
    trk->clock_user = src->clock_user;
    *out = trk;
    return GENTRACK_OK;
}

/* The fields that decide the arena's layout, or the meaning of what it
 * holds (ids), may not change on a live tracker. */
static int same_layout(const gentrack_config *a, const gentrack_config *b)
{
    const int ga = a->assoc_mode == GENTRACK_ASSOC_GLOBAL, gb = b->assoc_mode == GENTRACK_ASSOC_GLOBAL;
    return a->max_targets == b->max_targets && a->max_detections == b->max_detections &&
           a->particles == b->particles && a->history_len == b->history_len &&
           a->descriptor_len == b->descriptor_len && a->image_width == b->image_width &&
           a->image_height == b->image_height && a->grid_cell == b->grid_cell &&
           gentrack_solver_side(a) == gentrack_solver_side(b) && ga == gb && a->id_base == b->id_base &&
           a->id_stride == b->id_stride;
}

gentrack_status gentrack_set_config(gentrack_tracker *trk, const gentrack_config *cfg)
{
    gentrack_status s;
    if (!trk || !cfg)
        return GENTRACK_ERR_NULL;
    if (!tracker_ok(trk))
        return GENTRACK_ERR_CORRUPT;
    s = gentrack_config_validate(cfg);
    if (s != GENTRACK_OK)
        return s;
    if (!same_layout(&trk->cfg, cfg) || gentrack_mem_size(cfg) != trk->arena_size)
        return GENTRACK_ERR_CFG_LAYOUT;
    trk->cfg = *cfg;
    return GENTRACK_OK;
}
