#include "sort.h"

static int before(const float *key, uint32_t a, uint32_t b)
{
    return key[a] < key[b] || (key[a] == key[b] && a < b);
}

static void sift(uint32_t *idx, uint32_t n, uint32_t i, const float *key)
{
    for (;;) {
        uint32_t l = 2u * i + 1u, r = l + 1u, m = i, t;
        if (l < n && before(key, idx[m], idx[l]))
            m = l;
        if (r < n && before(key, idx[m], idx[r]))
            m = r;
        if (m == i)
            return;
        t = idx[i];
        idx[i] = idx[m];
        idx[m] = t;
        i = m;
    }
}

uint32_t gentrack_find_sorted(const uint32_t *a, uint32_t n, uint32_t key)
{
    uint32_t lo = 0, hi = n;
    while (lo < hi) {
        const uint32_t mid = lo + (hi - lo) / 2u;
        if (a[mid] < key)
            lo = mid + 1u;
        else
            hi = mid;
    }
    return lo < n && a[lo] == key ? lo : UINT32_MAX;
}

/* Up to this many entries an insertion sort is quicker than the heap (about
 * n^2 / 4 moves against 2 n log2 n sift steps); both give the one order. */
#define INSERTION_MAX 64u

static void insertion_sort(uint32_t *idx, uint32_t n, const float *key)
{
    uint32_t i, j;
    for (i = 1; i < n; i++) {
        const uint32_t x = idx[i];
        for (j = i; j > 0 && before(key, x, idx[j - 1]); j--)
            idx[j] = idx[j - 1];
        idx[j] = x;
    }
}

void gentrack_sort_by_key(uint32_t *idx, uint32_t n, const float *key)
{
    uint32_t i, t;
    if (n < 2)
        return;
    if (n <= INSERTION_MAX) {
        insertion_sort(idx, n, key);
        return;
    }
    for (i = n / 2u; i-- > 0;)
        sift(idx, n, i, key);
    for (i = n - 1u; i > 0; i--) {
        t = idx[0];
        idx[0] = idx[i];
        idx[i] = t;
        sift(idx, i, 0, key);
    }
}

