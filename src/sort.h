/* Index sort by a float key, shared by the neighbour search and the
 * cluster stage, and the search of ascending ids. */
#ifndef GENTRACK_SORT_H
#define GENTRACK_SORT_H

#include <stdint.h>

/*
 * Sorts idx[0..n) by key[idx[i]] ascending, equal keys by index ascending,
 * so the order is total for non-NaN keys and does not depend on the input
 * order. In place, no recursion, no allocation: an insertion sort up to 64
 * entries, heapsort (O(n log n)) above. NaN
 * keys give some order but break nothing; callers that care map them first.
 */
void gentrack_sort_by_key(uint32_t *idx, uint32_t n, const float *key);

/* Index of key in the ascending a[0..n), or UINT32_MAX: a binary search
 * (track ids and group ids are kept ascending). */
uint32_t gentrack_find_sorted(const uint32_t *a, uint32_t n, uint32_t key);

#endif
