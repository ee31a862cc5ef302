#include "arena.h"

#include <string.h>

#include "gentrack/gentrack.h"

int gentrack_size_mul(size_t a, size_t b, size_t *out)
{
    if (a != 0 && b > SIZE_MAX / a)
        return 0;
    *out = a * b;
    return 1;
}

int gentrack_size_add(size_t a, size_t b, size_t *out)
{
    if (b > SIZE_MAX - a)
        return 0;
    *out = a + b;
    return 1;
}

void gentrack_layout_begin(gentrack_layout *l, gentrack_layout_mode mode, void *base, size_t limit)
{
    l->base = mode == GENTRACK_LAYOUT_SIZE ? NULL : (uint8_t *)base;
    l->used = 0;
    l->limit = mode == GENTRACK_LAYOUT_SIZE ? SIZE_MAX : limit;
    l->objects = 0;
    l->mode = (uint8_t)mode;
    l->overflow = 0;
    l->corrupt = 0;
}

#if GENTRACK_GUARD_BYTES > 0
/* The guard after a sub-object still holds its pattern: compared a word at
 * a time (gentrack_check runs this for every sub-object; a byte loop was a
 * tenth of a fuzz execution). */
typedef char gentrack_guard_bytes_are_words[GENTRACK_GUARD_BYTES % 8u == 0 ? 1 : -1];

static int guard_intact(const uint8_t *g)
{
    const uint64_t pattern = (uint64_t)GENTRACK_GUARD_PATTERN * 0x0101010101010101u;
    uint64_t w, diff = 0;
    size_t i;
    for (i = 0; i < GENTRACK_GUARD_BYTES; i += sizeof(w)) {
        memcpy(&w, g + i, sizeof(w));
        diff |= w ^ pattern;
    }
    return diff == 0;
}
#endif

void *gentrack_layout_take(gentrack_layout *l, size_t count, size_t elem_size)
{
    const size_t align = GENTRACK_ARENA_ALIGN;
    size_t bytes, start, end, total;
    uint8_t *p;

    if (l->overflow)
        return NULL;
    /* the arena base is GENTRACK_ARENA_ALIGN-aligned, so aligning the
     * offset aligns the address */
    if (!gentrack_size_mul(count, elem_size, &bytes) ||
        !gentrack_size_add(l->used, align - 1u, &start) ||
        !gentrack_size_add(start & ~(align - 1u), bytes, &end) ||
        !gentrack_size_add(end, GENTRACK_GUARD_BYTES, &total) || total > l->limit) {
        l->overflow = 1;
        return NULL;
    }
    start &= ~(align - 1u);
    l->used = total;
    l->objects++;
    if (l->mode == GENTRACK_LAYOUT_SIZE)
        return NULL;
    p = l->base + start;
#if GENTRACK_GUARD_BYTES > 0
    if (l->mode == GENTRACK_LAYOUT_PLACE) {
        memset(p + bytes, GENTRACK_GUARD_PATTERN, GENTRACK_GUARD_BYTES);
    } else if (!guard_intact(p + bytes)) {
        l->corrupt = 1;
    }
#endif
    return p;
}

size_t gentrack_layout_end(const gentrack_layout *l)
{
    return l->overflow ? 0 : l->used;
}
