// filter/convolve.cl -- separable correlation: gaussian and box (averaging) filters, the
// lecture notes' smoothing, blur and averaging as sources of procedural textures
// (docs/lectures.md, Filtering).
//
// Output pixel (r, c) of a plane is
//     mid(y, x)  = sum_k wy[k] * in(y - ry0 + k, x)        k in [0, ny)   (axis 0 first)
//     out(r, c)  = sum_k wx[k] * mid(r + oy, c + ox - rx0 + k)             k in [0, nx)
// with in(.) extended past the plane by the border mode (common/border.cl), as
// scipy.ndimage.correlate1d applied along axis 0 and then axis 1. The order and the
// float/double intermediate follow scipy (gaussian_filter, uniform_filter); in constant mode
// the intermediate is extended with cval again before the second pass, as scipy does, so
// mid(y, x) = cval for x outside the plane. (oy, ox) place the output inside the input: 0
// for plain arrays, the halo width when texlib/filters.py has rendered a field with its halo.
// Weights of any length work: the host folds taps that reach past a whole period of the
// extension (radius larger than the image) into one period first.
//
// Why local memory: a 25-tap pass reads each pixel 25 times. correlate_grid stages its
// input tile with both halos into local memory once (filter/tile.cl), the border mode
// applied only there, then runs the vertical pass (aligned vector loads) into a second
// local tile and the horizontal pass (unaligned vector loads) from it into the output; the
// intermediate image never touches global memory. Each work-item computes TL_W adjacent
// columns with explicit vectors (PoCL does not vectorise across work-items by itself). So
// every border mode runs at the same speed, and the kernel itself, not the page faults of a
// new output or the launch, takes most of the time end to end (measured:
// docs/performance.md).
//
// correlate1d_grid is the fallback for tiles that would not fit in local memory (weights
// longer than a few thousand taps): one axis per launch, taps read from global memory.

#include "filter/tile.cl"

// ---- kernels ------------------------------------------------------------------------------

#define _TL_CHAINS_FROM 8  // taps from which a pass sums 4 rows at once

// Work-group: (gx, gy) work-items computing a tile of tile_rows x (gx * TL_W) output pixels
// of plane get_global_id(2). stage: (tile_rows + ny - 1) x pitch, mid: tile_rows x pitch
// reals, pitch = TL_PITCH(gx * TL_W + nx - 1).
__kernel void correlate_grid(__global real_t *out, const int out_rows, const int out_cols,
                             __global const real_t *src, const int rows, const int cols,
                             const int oy, const int ox, __global const real_t *wy,
                             const int ry0, const int ny, __global const real_t *wx,
                             const int rx0, const int nx, const int mode, const real_t cval,
                             const int tile_rows, __local real_t *stage, __local real_t *mid)
{
    const long plane = get_global_id(2);
    src += plane * rows * cols;
    out += plane * out_rows * out_cols;
    const tl_filter_tile t = tl_filter_stage_tile(stage, src, rows, cols, oy - ry0, ox - rx0,
                                                  tile_rows, ny - 1, nx - 1, mode, cval);
    barrier(CLK_LOCAL_MEM_FENCE);

    // With _TL_CHAINS_FROM taps or more, both passes run 4 rows of a work-item at once:
    // each row's sum is one chain of multiply-adds (the same order, so the same bits, as one
    // row at a time), and independent chains let the core overlap their latencies where a
    // single chain waits on each add (a sigma-3 gaussian, 25 taps: 37% less time with AVX2,
    // up to 13% with AVX-512; a 5-tap box gains nothing; docs/performance.md).
    const int strips = t.pitch / TL_W;
    const int fix_cval = mode == TL_BORDER_CONSTANT && (t.sx0 < 0 || t.sx0 + t.scols > cols);
    const int down = t.gy * t.pitch;  // from a work-item's row to its next
    for (int s = t.lx; s < strips; s += t.gx) {
        const intv x = t.sx0 + s * TL_W + TL_IOTA;
        const intv beyond = x < 0 || x >= cols;  // constant mode: mid is cval there
        const rmaskv outside = TL_RMASK(fix_cval ? beyond : (intv)0);
        int r = t.ly;
        for (; ny >= _TL_CHAINS_FROM && r + 3 * t.gy < tile_rows; r += 4 * t.gy) {
            __local const real_t *p = stage + r * t.pitch + s * TL_W;
            realv a0 = wy[0] * TL_VLOAD_L(p), a1 = wy[0] * TL_VLOAD_L(p + down);
            realv a2 = wy[0] * TL_VLOAD_L(p + 2 * down), a3 = wy[0] * TL_VLOAD_L(p + 3 * down);
            for (int k = 1; k < ny; ++k) {
                const real_t w = wy[k];
                __local const real_t *q = p + k * t.pitch;
                a0 += w * TL_VLOAD_L(q);
                a1 += w * TL_VLOAD_L(q + down);
                a2 += w * TL_VLOAD_L(q + 2 * down);
                a3 += w * TL_VLOAD_L(q + 3 * down);
            }
            __local real_t *m = mid + r * t.pitch + s * TL_W;
            TL_VSTORE_L(TL_SELECT(a0, (realv)cval, outside), m);
            TL_VSTORE_L(TL_SELECT(a1, (realv)cval, outside), m + down);
            TL_VSTORE_L(TL_SELECT(a2, (realv)cval, outside), m + 2 * down);
            TL_VSTORE_L(TL_SELECT(a3, (realv)cval, outside), m + 3 * down);
        }
        for (; r < tile_rows; r += t.gy) {
            __local const real_t *p = stage + r * t.pitch + s * TL_W;
            realv acc = wy[0] * TL_VLOAD_L(p);
            for (int k = 1; k < ny; ++k)
                acc += wy[k] * TL_VLOAD_L(p + k * t.pitch);
            TL_VSTORE_L(TL_SELECT(acc, (realv)cval, outside), mid + r * t.pitch + s * TL_W);
        }
    }
    barrier(CLK_LOCAL_MEM_FENCE);

    const int c = t.c0 + t.lx * TL_W;
    if (c >= out_cols)
        return;
    const int rows_here = min(tile_rows, out_rows - t.r0);
    int r = t.ly;
    for (; nx >= _TL_CHAINS_FROM && r + 3 * t.gy < rows_here; r += 4 * t.gy) {
        __local const real_t *p = mid + r * t.pitch + t.lx * TL_W;
        realv a0 = wx[0] * TL_VLOAD_L(p), a1 = wx[0] * TL_VLOAD_L(p + down);
        realv a2 = wx[0] * TL_VLOAD_L(p + 2 * down), a3 = wx[0] * TL_VLOAD_L(p + 3 * down);
        for (int k = 1; k < nx; ++k) {
            const real_t w = wx[k];
            a0 += w * TL_VLOAD_L(p + k);
            a1 += w * TL_VLOAD_L(p + k + down);
            a2 += w * TL_VLOAD_L(p + k + 2 * down);
            a3 += w * TL_VLOAD_L(p + k + 3 * down);
        }
        __global real_t *o = out + (long)(t.r0 + r) * out_cols + c;
        const long next = (long)t.gy * out_cols;
        tl_filter_store(o, out_cols - c, a0);
        tl_filter_store(o + next, out_cols - c, a1);
        tl_filter_store(o + 2 * next, out_cols - c, a2);
        tl_filter_store(o + 3 * next, out_cols - c, a3);
    }
    for (; r < rows_here; r += t.gy) {
        __local const real_t *p = mid + r * t.pitch + t.lx * TL_W;
        realv acc = wx[0] * TL_VLOAD_L(p);
        for (int k = 1; k < nx; ++k)
            acc += wx[k] * TL_VLOAD_L(p + k);
        tl_filter_store(out + (long)(t.r0 + r) * out_cols + c, out_cols - c, acc);
    }
}

// One pass along `axis` (0: rows, 1: columns) without local memory: out(r, c) =
// sum_k w[k] in(r + oy - r0 + k, c + ox) (axis 0) or in(r + oy, c + ox - r0 + k) (axis 1).
// One work-item per output pixel of plane get_global_id(2).
__kernel void correlate1d_grid(__global real_t *out, const int out_rows, const int out_cols,
                               __global const real_t *src, const int rows, const int cols,
                               const int oy, const int ox, __global const real_t *w,
                               const int r0, const int n, const int axis, const int mode,
                               const real_t cval)
{
    const int c = get_global_id(0), r = get_global_id(1);
    if (c >= out_cols || r >= out_rows)
        return;
    const long plane = get_global_id(2);
    src += plane * rows * cols;
    out += plane * out_rows * out_cols;
    real_t acc = (real_t)0;
    if (axis == 0) {
        const int x = tl_border_index(c + ox, cols, mode);
        for (int k = 0; k < n; ++k) {
            const int y = tl_border_index(r + oy - r0 + k, rows, mode);
            acc += w[k] * (x < 0 || y < 0 ? cval : src[(long)y * cols + x]);
        }
    } else {
        const int y = tl_border_index(r + oy, rows, mode);
        for (int k = 0; k < n; ++k) {
            const int x = tl_border_index(c + ox - r0 + k, cols, mode);
            acc += w[k] * (x < 0 || y < 0 ? cval : src[(long)y * cols + x]);
        }
    }
    out[(long)r * out_cols + c] = acc;
}
