// filter/edges.cl -- edge detection (the lecture notes' filtering, docs/lectures.md, Filtering):
// Sobel derivatives and magnitude, and the 5-point Laplacian, as scipy.ndimage defines them.
//
//   sobel axis 0: d(y, x) = in(y + 1, x) - in(y - 1, x); out = 2 d(y, x) + (d(y, x+1) + d(y, x-1))
//   sobel axis 1: d(y, x) = in(y, x + 1) - in(y, x - 1); out = 2 d(y, x) + (d(y+1, x) + d(y-1, x))
//   magnitude:    sqrt(sobel0^2 + sobel1^2)  (numpy.hypot of scipy's two derivatives)
//   laplace:      (in(y-1, x) + in(y+1, x) - 2 in) + (in(y, x-1) + in(y, x+1) - 2 in)
// Unnormalised weights ([1, 2, 1] x [-1, 0, 1]: a slope-1 ramp gives 8, like scipy and
// cv2.Sobel). The centre tap of the derivative is skipped, as scipy's antisymmetric
// correlate1d does, so a NaN there does not reach its own derivative. Borders: `mode`
// (common/border.cl); scipy runs the derivative and the smoothing as two 1-D passes, so in
// constant mode the smoothing pass sees cval, not a derivative of cval, beyond the edge, and
// so does this kernel.
//
// Memory: the work-group stages its (tile_rows + 2) x (gx * TL_W + 2) input tile in local
// memory once (filter/tile.cl); the 9 taps of each output are read from there.

#include "filter/tile.cl"

#define TL_EDGE_SOBEL0 0
#define TL_EDGE_SOBEL1 1
#define TL_EDGE_MAGNITUDE 2
#define TL_EDGE_LAPLACE 3

// ---- kernels ------------------------------------------------------------------------------

// stage: (tile_rows + 2) x TL_PITCH(gx * TL_W + 2) reals.
__kernel void edges_grid(__global real_t *out, const int out_rows, const int out_cols,
                         __global const real_t *src, const int rows, const int cols,
                         const int oy, const int ox, const int op, const int mode,
                         const real_t cval, const int tile_rows, __local real_t *stage)
{
    const long plane = get_global_id(2);
    src += plane * rows * cols;
    out += plane * out_rows * out_cols;
    const tl_filter_tile t =
        tl_filter_stage_tile(stage, src, rows, cols, oy - 1, ox - 1, tile_rows, 2, 2, mode, cval);
    barrier(CLK_LOCAL_MEM_FENCE);

    const int c = t.c0 + t.lx * TL_W;
    if (c >= out_cols)
        return;
    const int is_const = mode == TL_BORDER_CONSTANT;
    // Columns x - 1 and x + 1 of each lane outside the plane (constant mode only).
    const intv xin = t.sx0 + t.lx * TL_W + TL_IOTA;
    const rmaskv left_out = TL_RMASK(xin < 0 || xin >= cols);
    const rmaskv right_out = TL_RMASK(xin + 2 < 0 || xin + 2 >= cols);
    for (int r = t.ly; r < tile_rows && t.r0 + r < out_rows; r += t.gy) {
        __local const real_t *p = stage + r * t.pitch + t.lx * TL_W;
        const realv a01 = TL_VLOAD_L(p + 1);
        const realv a10 = TL_VLOAD_L(p + t.pitch), a11 = TL_VLOAD_L(p + t.pitch + 1);
        const realv a12 = TL_VLOAD_L(p + t.pitch + 2);
        const realv a21 = TL_VLOAD_L(p + 2 * t.pitch + 1);
        realv v;
        if (op == TL_EDGE_LAPLACE) {
            const realv l0 = (a21 + a01) - (real_t)2 * a11;
            const realv l1 = (a12 + a10) - (real_t)2 * a11;
            v = l0 + l1;
        } else {
            const realv a00 = TL_VLOAD_L(p), a02 = TL_VLOAD_L(p + 2);
            const realv a20 = TL_VLOAD_L(p + 2 * t.pitch), a22 = TL_VLOAD_L(p + 2 * t.pitch + 2);
            realv s0 = (realv)0, s1 = (realv)0;
            if (op != TL_EDGE_SOBEL1) {
                realv dl = a20 - a00, dr = a22 - a02;
                if (is_const) {
                    dl = TL_SELECT(dl, (realv)cval, left_out);
                    dr = TL_SELECT(dr, (realv)cval, right_out);
                }
                s0 = (real_t)2 * (a21 - a01) + (dr + dl);
            }
            if (op != TL_EDGE_SOBEL0) {
                realv du = a02 - a00, dd = a22 - a20;
                if (is_const) {
                    const int up = t.sy0 + r, down = t.sy0 + r + 2;
                    du = (up < 0 || up >= rows) ? (realv)cval : du;
                    dd = (down < 0 || down >= rows) ? (realv)cval : dd;
                }
                s1 = (real_t)2 * (a12 - a10) + (dd + du);
            }
            v = op == TL_EDGE_SOBEL0   ? s0
                : op == TL_EDGE_SOBEL1 ? s1
                                       : sqrt(s0 * s0 + s1 * s1);
        }
        tl_filter_store(out + (long)(t.r0 + r) * out_cols + c, out_cols - c, v);
    }
}
