// raster/common.cl -- shared pieces of the raster kernels (scanline fill, triangles, seed fill).
//
// The lecture notes' filling (docs/lectures.md, Filling). Everything here is integer
// bookkeeping or plain arithmetic:
//   * the real type `rreal` of geometry (double where the device has fp64, else float; the
//     host passes TL_RASTER_FP64 and stores its arrays in the matching NumPy dtype),
//   * the active edge table of a band of rows (docs/lectures.md, Filling, steps 4-5 and 9)
//     that the scanline and triangle kernels share,
//   * an in-place sort of (key, id) pairs, O(n) on nearly sorted input, O(n log n) worst.
// FP contraction is off so that a*b + c rounds exactly like the float64 NumPy reference.

#pragma OPENCL FP_CONTRACT OFF

#if TL_RASTER_FP64
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double rreal;
typedef double4 rreal4;
#else
typedef float rreal;
typedef float4 rreal4;
#endif

// ---- private helpers (defined first: the public functions below use them) -----------

static inline int _tl_pair_less(int ka, int ia, int kb, int ib) { return ka < kb || (ka == kb && ia < ib); }

static inline void _tl_pair_sift(__global int* key, __global int* id, int root, int end)
{
    int vk = key[root], vi = id[root];
    for (;;) {
        int child = 2 * root + 1;
        if (child >= end) break;
        if (child + 1 < end && _tl_pair_less(key[child], id[child], key[child + 1], id[child + 1]))
            ++child;
        if (!_tl_pair_less(vk, vi, key[child], id[child])) break;
        key[root] = key[child];
        id[root] = id[child];
        root = child;
    }
    key[root] = vk;
    id[root] = vi;
}

// ---- public device functions -------------------------------------------------------------

// ceil(v) as an int for finite v in [-2^30, 2^30] (written out: PoCL calls ceil() out of line).
static inline int tl_raster_ceil_int(rreal v)
{
    int t = (int)v;  // truncates toward zero
    return t + (((rreal)t < v) ? 1 : 0);
}

// x where the edge from its top (xt, yt) to its bottom (xb, yb), yt < yb, crosses the row
// y = sy, as one quotient
//     x = (xt (yb - sy) + xb (sy - yt)) / (yb - yt)
// whose numerator is exact when the vertices lie on a 2^-m grid small enough for the
// products (integers and half-integers below about 2^24, 1/256ths below 2^16...): x is then
// the exact crossing rounded once, the same bits for every edge on the same line, so a
// zero-area (collinear) polygon owns no pixel and the top-left rule decides centres on an
// edge exactly. (x = xt + (xb - xt) u rounds u first, so collinear edges disagreed by an
// ulp and owned the pixel centres on their line.) A vertical edge gives xt itself.
static inline rreal tl_raster_cross_x(rreal xt, rreal yt, rreal xb, rreal yb, rreal sy)
{
    if (xt == xb)
        return xt;
    return (xt * (yb - sy) + xb * (sy - yt)) / (yb - yt);
}

// Sorts the pairs (key[i], id[i]), i < n, by key then id, moving both arrays: insertion sort
// when the list is nearly sorted (full == 0: an active edge list changes little from one row
// to the next), heapsort when it is not (full != 0), so the worst case is O(n log n).
static inline void tl_raster_sort_pairs(__global int* key, __global int* id, int n, int full)
{
    if (full && n > 24) {
        for (int s = n / 2 - 1; s >= 0; --s) _tl_pair_sift(key, id, s, n);
        for (int end = n - 1; end > 0; --end) {
            int tk = key[0], ti = id[0];
            key[0] = key[end];
            id[0] = id[end];
            key[end] = tk;
            id[end] = ti;
            _tl_pair_sift(key, id, 0, end);
        }
        return;
    }
    for (int i = 1; i < n; ++i) {
        int vk = key[i], vi = id[i];
        int j = i - 1;
        while (j >= 0 && _tl_pair_less(vk, vi, key[j], id[j])) {
            key[j + 1] = key[j];
            id[j + 1] = id[j];
            --j;
        }
        key[j + 1] = vk;
        id[j + 1] = vi;
    }
}

// The active edge table (docs/lectures.md, Filling, steps 4-5 and 9) of one band of rows.
// Items (edges, pieces or triangles) are numbered in the order of the table, sorted by their
// first row; item e covers rows [range[e].x, range[e].y); the items that start on row r are
// row_start[r] .. row_start[r + 1] - 1. A band starts from the items active on its first
// row that began above it (init list, built on the host); aet_advance then moves it to row r:
// it drops the items that ended (keeping the order of the rest and of their keys) and
// appends the items starting on r. Returns the new count; *appended gets how many came.
static inline int tl_raster_aet_advance(__global int* act, __global int* key, int n, int r,
                                 __global const int2* range, __global const int* row_start,
                                 int* appended)
{
    int m = 0;
    for (int q = 0; q < n; ++q) {
        int e = act[q];
        if (range[e].y > r) {
            key[m] = key[q];
            act[m++] = e;
        }
    }
    int s0 = row_start[r], s1 = row_start[r + 1];
    for (int e = s0; e < s1; ++e) {
        key[m] = 0x7FFFFFFF;
        act[m++] = e;
    }
    *appended = s1 - s0;
    return m;
}

// Loads the init list of a band into its active list; returns the count.
static inline int tl_raster_aet_begin(__global int* act, __global int* key, __global const int* init_ids,
                               int init_off, int init_cnt)
{
    for (int q = 0; q < init_cnt; ++q) {
        act[q] = init_ids[init_off + q];
        key[q] = 0x7FFFFFFF;
    }
    return init_cnt;
}
