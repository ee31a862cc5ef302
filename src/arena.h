/* Arena placement: one routine computes sizes and places sub-objects.
 *
 * A layout walk runs in one of three modes over the same code path:
 *   SIZE  - base is NULL; only the byte count is accumulated;
 *   PLACE - sub-objects are placed at base + offset, guard bytes written;
 *   CHECK - the same offsets are recomputed and guard bytes verified.
 * Because the caller's layout function is the only place that lists the
 * sub-objects, the size and the placement cannot disagree (the Opus
 * get_size/init pattern). All size arithmetic is overflow-checked. */
#ifndef GENTRACK_ARENA_H
#define GENTRACK_ARENA_H

#include <stddef.h>
#include <stdint.h>

/* Guards follow assertions unless the build forces them on or off:
 * -DGENTRACK_GUARDS=1 on, -DGENTRACK_GUARDS=0 or -DGENTRACK_NO_GUARDS off
 * (0.1 tested the name with #ifdef, so =0 turned them on). */
#if !defined(GENTRACK_GUARDS)
#if !defined(NDEBUG) && !defined(GENTRACK_NO_GUARDS)
#define GENTRACK_GUARDS 1
#else
#define GENTRACK_GUARDS 0
#endif
#endif

#if GENTRACK_GUARDS
#define GENTRACK_GUARD_BYTES 16u /* a multiple of 8: checked a 64-bit word at a time */
#else
#define GENTRACK_GUARD_BYTES 0u
#endif
#define GENTRACK_GUARD_PATTERN 0xA5u

typedef enum gentrack_layout_mode {
    GENTRACK_LAYOUT_SIZE,
    GENTRACK_LAYOUT_PLACE,
    GENTRACK_LAYOUT_CHECK
} gentrack_layout_mode;

typedef struct gentrack_layout {
    uint8_t *base;          /* NULL in SIZE mode */
    size_t used;            /* bytes laid out so far */
    size_t limit;           /* PLACE/CHECK: arena size; SIZE: SIZE_MAX */
    uint32_t objects;       /* sub-objects taken */
    uint8_t mode;           /* gentrack_layout_mode */
    uint8_t overflow;       /* set once any arithmetic overflowed or limit was passed */
    uint8_t corrupt;        /* CHECK: a guard byte differed */
} gentrack_layout;

void gentrack_layout_begin(gentrack_layout *l, gentrack_layout_mode mode, void *base, size_t limit);

/* Reserves count * elem_size bytes at the next GENTRACK_ARENA_ALIGN boundary
 * (enough for every type the library stores), followed by guard bytes in
 * guarded builds. Returns the placed pointer in PLACE and CHECK modes, NULL in
 * SIZE mode or after an overflow. count == 0 reserves no payload but still
 * returns a valid, aligned pointer in PLACE mode (callers never dereference
 * it). */
void *gentrack_layout_take(gentrack_layout *l, size_t count, size_t elem_size);

/* Total size, or 0 when the walk overflowed. */
size_t gentrack_layout_end(const gentrack_layout *l);

/* Overflow-checked helpers: return 0 and leave *out untouched on overflow. */
int gentrack_size_mul(size_t a, size_t b, size_t *out);
int gentrack_size_add(size_t a, size_t b, size_t *out);

#define GENTRACK_TAKE(l, type, count) ((type *)gentrack_layout_take((l), (count), sizeof(type)))

#endif
