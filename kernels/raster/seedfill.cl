// raster/seedfill.cl -- seed fill ("fill from a starting point") by connected-component
// labelling.
//
// The lecture notes' seed fill (docs/lectures.md, Seed fill). The region is the connected
// component, under 4- or 8-connectivity, of the seed in the set of "passable" pixels:
//   interior-defined (TL_BOUNDARY 0): pixels whose every channel lies in [lo_k, hi_k], the
//       seed's value minus / plus the tolerance (a whole-pixel, inclusive test; NaN fails it);
//   boundary-defined (TL_BOUNDARY 1): pixels that are neither boundary pixels (every channel
//       in [lo_k, hi_k] around the boundary value) nor already painted (every channel equal
//       to the fill value): exactly the pixels the notes' stack algorithm pushes. Inner
//       boundaries are never crossed.
// The seed itself is always in the region (the stack algorithm paints it first).
//
// The notes' stack algorithm is sequential, and the parallel alternative of propagating a
// flag one pixel per pass needs as many passes as the region is long (a spiral or a maze of
// N pixels needs O(N)). Instead a constant number of passes labels the components with a
// union-find forest over pixel indices (label[i] = parent, -1 for pixels the fill cannot
// enter; parents only ever decrease, so a root is the smallest index of its tree):
//   1. seedfill_runs_spans, one work-item per block of rows: every passable pixel points to
//      the first pixel of its horizontal run, and each run is united with the runs it touches
//      on the row above (above; above-left and above-right too for 8-connectivity) inside the
//      block. A block's labels are its own, so plain loads and stores do;
//   2. seedfill_stitch_spans, one work-item per block boundary: the same unions across it,
//      lock-free: roots are linked with atomic_min and a union retries when a root it saw has
//      been linked meanwhile, so the forest stays a forest whatever order the work-items run
//      in. Finds halve their paths, so trees stay shallow;
//   3. seedfill_paint_spans, one work-item per row: a pixel is painted when its root is the
//      seed's root. The component found does not depend on the order of the unions.
// Limits: rows * cols < 2^31. Comparisons in double (TL_RASTER_FP64), so integer pixels up to
// 2^53 compare exactly.
//
// Compile-time parameters: TL_PIX (pixel element type), TL_CH (channels), TL_BOUNDARY (0/1),
// TL_CONN (4 or 8).

#include "raster/common.cl"

// ---- public device functions -------------------------------------------------------------

// Root of x in the parent forest p (volatile: other work-items relink roots concurrently),
// halving the path on the way: every node visited is re-pointed to its grandparent. The
// store is a plain one; it only ever replaces a non-root's parent by one of its ancestors, so
// a concurrent union (which links roots, and retries when a root it saw has been linked) is
// never undone, and without it a corridor of single-pixel runs (a spiral's sides) becomes a
// chain that every find walks to the end.
static inline int tl_raster_find(volatile __global int* p, int x)
{
    for (;;) {
        int q = p[x];
        if (q == x) return x;
        int g = p[q];
        if (g == q) return q;
        p[x] = g;
        x = g;
    }
}

// Unites the trees of a and b: the larger root is linked below the smaller one.
static inline void tl_raster_union(volatile __global int* p, int a, int b)
{
    for (;;) {
        a = tl_raster_find(p, a);
        b = tl_raster_find(p, b);
        if (a == b) return;
        if (a > b) {
            int t = a;
            a = b;
            b = t;
        }
        int old = atomic_min(&p[b], a);
        if (old == b) return;  // b was still a root: linked
        b = old;               // b was relinked meanwhile: unite a with its new parent
    }
}

// The same for a forest only this work-item touches: plain stores, no atomics.
static inline int _tl_find_local(__global int* p, int x)
{
    for (;;) {
        int q = p[x];
        if (q == x) return x;
        int g = p[q];
        if (g == q) return q;
        p[x] = g;
        x = g;
    }
}

static inline void _tl_union_local(__global int* p, int a, int b)
{
    a = _tl_find_local(p, a);
    b = _tl_find_local(p, b);
    if (a < b) p[b] = a;
    else if (b < a) p[a] = b;
}

// ---- kernels ------------------------------------------------------------------------------

// lo, hi: per-channel bounds of the matching test (the seed's value or the boundary value,
// minus / plus the tolerance); paint: the fill value in the pixel type. block_rows rows per
// work-item.
__kernel void seedfill_runs_spans(__global const TL_PIX* restrict img, int rows, int cols,
                                  int block_rows, int seed, __global const rreal* lo,
                                  __global const rreal* hi, __global const TL_PIX* paint,
                                  __global int* restrict label)
{
    int b = get_global_id(0);
    int r0 = b * block_rows;
    if (r0 >= rows) return;
    int r1 = min(r0 + block_rows, rows);
    rreal plo[TL_CH], phi[TL_CH];
    TL_PIX pv[TL_CH];
    for (int k = 0; k < TL_CH; ++k) {
        plo[k] = lo[k];
        phi[k] = hi[k];
        pv[k] = paint[k];
    }
    for (int r = r0; r < r1; ++r) {
        int base = r * cols;
        int run = -1, last_above = -1;
        for (int c = 0; c < cols; ++c) {
            int i = base + c;
            __global const TL_PIX* px = img + (size_t)i * TL_CH;
            int in_range = 1;
#if TL_BOUNDARY
            int painted = 1;
#endif
            for (int k = 0; k < TL_CH; ++k) {
                rreal v = (rreal)px[k];
                in_range &= (plo[k] <= v && v <= phi[k]) ? 1 : 0;
#if TL_BOUNDARY
                painted &= (px[k] == pv[k]) ? 1 : 0;
#endif
            }
#if TL_BOUNDARY
            int ok = !in_range && !painted;
#else
            int ok = in_range;
#endif
            if (!(ok || i == seed)) {
                run = -1;
                label[i] = -1;
                continue;
            }
            if (run < 0) {
                run = i;
                last_above = -1;
            }
            label[i] = run;
            if (r == r0) continue;
#if TL_CONN == 8
            int c0 = c > 0 ? c - 1 : 0, c1 = c < cols - 1 ? c + 1 : cols - 1;
#else
            int c0 = c, c1 = c;
#endif
            for (int cc = c0; cc <= c1; ++cc) {
                int up = label[base - cols + cc];
                if (up < 0 || up == last_above) continue;
                _tl_union_local(label, run, up);
                last_above = up;
            }
        }
    }
}

// One work-item per block boundary: unites the runs of row (g + 1) * block_rows with the row
// above it.
__kernel void seedfill_stitch_spans(volatile __global int* label, int rows, int cols,
                                    int block_rows)
{
    int r = (get_global_id(0) + 1) * block_rows;
    if (r >= rows) return;
    int base = r * cols, up = base - cols;
    int last_a = -1, last_b = -1;
    for (int c = 0; c < cols; ++c) {
        int a = label[base + c];
        if (a < 0) continue;
#if TL_CONN == 8
        int c0 = c > 0 ? c - 1 : 0, c1 = c < cols - 1 ? c + 1 : cols - 1;
#else
        int c0 = c, c1 = c;
#endif
        for (int cc = c0; cc <= c1; ++cc) {
            int b = label[up + cc];
            if (b < 0 || (a == last_a && b == last_b)) continue;
            tl_raster_union(label, a, b);
            last_a = a;
            last_b = b;
        }
    }
}

__kernel void seedfill_paint_spans(__global const TL_PIX* restrict img,
                                   __global TL_PIX* restrict out, volatile __global int* label,
                                   int rows, int cols, int seed, __global const TL_PIX* paint)
{
    int r = get_global_id(0);
    if (r >= rows) return;
    TL_PIX pv[TL_CH];
    for (int k = 0; k < TL_CH; ++k) pv[k] = paint[k];
    int root = tl_raster_find(label, seed);
    int base = r * cols;
    int last = -2, inside = 0;
    for (int c = 0; c < cols; ++c) {
        int i = base + c;
        int l = label[i];
        if (l != last) {
            inside = (l >= 0) && tl_raster_find(label, l) == root;
            last = l;
        }
        size_t o = (size_t)i * TL_CH;
        for (int k = 0; k < TL_CH; ++k) out[o + k] = inside ? pv[k] : img[o + k];
    }
}
