// resample/mip.cl -- exact 2x2 area averages: the mip level of an even-sized image, and
// every exact 2x downscale (bilinear with half-pixel centres samples the middle of each 2x2
// block with weights 1/2, 1/2: the same number). The lecture notes' resampling of textures
// (docs/lectures.md, Resampling).
//
//     out(r, c) = ((in(2r, 2c) + in(2r, 2c+1)) + (in(2r+1, 2c) + in(2r+1, 2c+1))) / 4
//
// which is bit for bit what the bilinear formula gives with weights 1/2 (products by 1/2 are
// exact), and what cv2.INTER_AREA gives for a factor of 2. Odd sizes take the table kernel
// (resample/bilinear.cl resize_grid with exact area weights). Each input pixel is read once:
// a step loads 2 TL_W adjacent pixels of two rows as vectors and splits even and odd lanes
// in registers (no local memory needed).
//
// The kernel streams memory (4 input floats per output, no reuse), so what matters is the
// launch: a work-item walks `span` vectors along one output row. The host gives CPU devices
// a whole row per work-item (one work-group per row: on PoCL faster than 16-wide vectors in
// work-groups of 16; measured: docs/performance.md) and GPUs one vector (span = 1, a
// work-item per pixel when TL_W = 1).

#include "common/types.cl"

#if TL_W > 1
typedef realv __attribute__((aligned(sizeof(real_t)))) _tl_mip_u;
#define _TL_MIP_LOAD(p) (*(__global const _tl_mip_u *)(p))
#define _TL_MIP_STORE(v, p) (*(__global _tl_mip_u *)(p) = (v))
#endif

// ---- kernels ------------------------------------------------------------------------------

// Plane get_global_id(2), output row get_global_id(1), output columns from
// get_global_id(0) * span * TL_W (span * TL_W of them, fewer at the row's end);
// in: rows x cols with rows = 2 out_rows, cols = 2 out_cols.
__kernel void mip2_grid(__global real_t *out, const int out_rows, const int out_cols,
                        __global const real_t *src, const int rows, const int cols,
                        const int span)
{
    const int r = get_global_id(1);
    const int c_begin = get_global_id(0) * span * TL_W;
    if (r >= out_rows || c_begin >= out_cols)
        return;
    const int c_end = out_cols - c_begin > span * TL_W ? c_begin + span * TL_W : out_cols;
    const long plane = get_global_id(2);
    __global const real_t *s0 = src + plane * rows * cols + (long)(2 * r) * cols;
    __global const real_t *s1 = s0 + cols;
    __global real_t *o = out + plane * out_rows * out_cols + (long)r * out_cols;
    const real_t quarter = (real_t)0.25;
    int c = c_begin;
#if TL_W > 1
    for (; c + TL_W <= c_end; c += TL_W) {
        const realv a0 = _TL_MIP_LOAD(s0 + 2 * c), a1 = _TL_MIP_LOAD(s0 + 2 * c + TL_W);
        const realv b0 = _TL_MIP_LOAD(s1 + 2 * c), b1 = _TL_MIP_LOAD(s1 + 2 * c + TL_W);
        const realv top = (realv)(a0.even, a1.even) + (realv)(a0.odd, a1.odd);
        const realv bottom = (realv)(b0.even, b1.even) + (realv)(b0.odd, b1.odd);
        _TL_MIP_STORE((top + bottom) * quarter, o + c);
    }
#endif
    for (; c < c_end; ++c)
        o[c] = ((s0[2 * c] + s0[2 * c + 1]) + (s1[2 * c] + s1[2 * c + 1])) * quarter;
}
