// filter/median.cl -- median filter over a ky x kx window (small sizes, ky * kx <= 49), as
// scipy.ndimage.median_filter: the window of output (y, x) is rows [y - ky/2, y - ky/2 + ky)
// and columns [x - kx/2, x - kx/2 + kx) (integer division, so even sizes reach one further
// back), and the result is the element of rank (ky * kx) / 2 (0-based) of the sorted window,
// i.e. the upper median for an even count: always one of the inputs. Borders: `mode`
// (common/border.cl). A window holding a NaN gives NaN (scipy's result is then undefined).
// The lecture notes' filtering (smoothing) as a source of procedural textures
// (docs/lectures.md, Filtering).
//
// Algorithm: each work-item takes TL_W adjacent outputs as vectors, and keeps, per lane, the
// m + 1 smallest values seen so far (m = n / 2) in a sorted list: each new window value is
// inserted by one pass of compare-exchanges (vector min/max as ?:). n (m + 1) exchanges in
// all, branch-free across lanes; for the 3x3 window median3_grid unrolls everything into
// registers.
//
// Memory: the work-group stages its (tile_rows + ky - 1) x (gx * TL_W + kx - 1) input tile
// in local memory once (filter/tile.cl); every window value is read from there.

#include "filter/tile.cl"

#define TL_MEDIAN_MAX 49

// ---- private helpers ------------------------------------------------------------------------

static inline __attribute__((always_inline)) realv _tl_median_window(__local const real_t *p,
                                                               const int pitch, const int ky,
                                                               const int kx)
{
    const int m = (ky * kx) / 2;
    realv best[TL_MEDIAN_MAX / 2 + 1];
    for (int j = 0; j <= m; ++j)
        best[j] = (realv)INFINITY;
    rmaskv nan = (rmaskv)0;
    for (int i = 0; i < ky; ++i) {
        for (int k = 0; k < kx; ++k) {
            realv v = TL_VLOAD_L(p + i * pitch + k);
            nan = nan | (v != v);
            for (int j = 0; j <= m; ++j) {
                const realv b = best[j];
                const rmaskv lower = v < b;
                best[j] = TL_SELECT(b, v, lower);
                v = TL_SELECT(v, b, lower);
            }
        }
    }
    return TL_SELECT(best[m], (realv)NAN, nan);
}

static inline __attribute__((always_inline)) void
_tl_median_tile(__global real_t *out, const int out_rows, const int out_cols,
                __global const real_t *src, const int rows, const int cols, const int oy,
                const int ox, const int ky, const int kx, const int mode, const real_t cval,
                const int tile_rows, __local real_t *stage)
{
    const long plane = get_global_id(2);
    src += plane * rows * cols;
    out += plane * out_rows * out_cols;
    const tl_filter_tile t = tl_filter_stage_tile(stage, src, rows, cols, oy - ky / 2,
                                                  ox - kx / 2, tile_rows, ky - 1, kx - 1, mode,
                                                  cval);
    barrier(CLK_LOCAL_MEM_FENCE);
    const int c = t.c0 + t.lx * TL_W;
    if (c >= out_cols)
        return;
    for (int r = t.ly; r < tile_rows && t.r0 + r < out_rows; r += t.gy) {
        const realv v = _tl_median_window(stage + r * t.pitch + t.lx * TL_W, t.pitch, ky, kx);
        tl_filter_store(out + (long)(t.r0 + r) * out_cols + c, out_cols - c, v);
    }
}

// ---- kernels ------------------------------------------------------------------------------

// stage: (tile_rows + ky - 1) x TL_PITCH(gx * TL_W + kx - 1) reals.
__kernel void median_grid(__global real_t *out, const int out_rows, const int out_cols,
                          __global const real_t *src, const int rows, const int cols,
                          const int oy, const int ox, const int ky, const int kx,
                          const int mode, const real_t cval, const int tile_rows,
                          __local real_t *stage)
{
    _tl_median_tile(out, out_rows, out_cols, src, rows, cols, oy, ox, ky, kx, mode, cval,
                    tile_rows, stage);
}

// The same for ky = kx = 3, with the window size known to the compiler.
__kernel void median3_grid(__global real_t *out, const int out_rows, const int out_cols,
                           __global const real_t *src, const int rows, const int cols,
                           const int oy, const int ox, const int mode, const real_t cval,
                           const int tile_rows, __local real_t *stage)
{
    _tl_median_tile(out, out_rows, out_cols, src, rows, cols, oy, ox, 3, 3, mode, cval,
                    tile_rows, stage);
}
