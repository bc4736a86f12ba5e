// resample/mip.cl -- exact 2x2 area averages: the mip level of an even-sized image, and
// every exact 2x downscale (bilinear with half-pixel centres samples the middle of each 2x2
// block with weights 1/2, 1/2: the same number). Digest section 3 (resampling textures).
//
//     out(r, c) = ((in(2r, 2c) + in(2r, 2c+1)) + (in(2r+1, 2c) + in(2r+1, 2c+1))) / 4
//
// which is bit for bit what the bilinear formula gives with weights 1/2 (products by 1/2 are
// exact), and what cv2.INTER_AREA gives for a factor of 2. Odd sizes take the table kernel
// (resample/bilinear.cl resize_grid with exact area weights). Each input pixel is read once:
// a work-item loads 2 TL_W adjacent pixels of two rows as vectors and splits even and odd
// lanes in registers (no local memory needed).

#include "common/types.cl"

#if TL_W > 1
typedef realv __attribute__((aligned(sizeof(real_t)))) _tl_mip_u;
#define _TL_MIP_LOAD(p) (*(__global const _tl_mip_u *)(p))
#define _TL_MIP_STORE(v, p) (*(__global _tl_mip_u *)(p) = (v))
#endif

// ---- kernels ------------------------------------------------------------------------------

// Plane get_global_id(2); in: rows x cols with rows = 2 out_rows, cols = 2 out_cols.
__kernel void mip2_grid(__global real_t *out, const int out_rows, const int out_cols,
                        __global const real_t *src, const int rows, const int cols)
{
    const int r = get_global_id(1);
    const int c0 = get_global_id(0) * TL_W;
    if (r >= out_rows || c0 >= out_cols)
        return;
    const long plane = get_global_id(2);
    __global const real_t *s0 = src + plane * rows * cols + (long)(2 * r) * cols + 2 * c0;
    __global const real_t *s1 = s0 + cols;
    __global real_t *o = out + plane * out_rows * out_cols + (long)r * out_cols + c0;
    const real_t quarter = (real_t)0.25;
#if TL_W > 1
    if (c0 + TL_W <= out_cols) {
        const realv a0 = _TL_MIP_LOAD(s0), a1 = _TL_MIP_LOAD(s0 + TL_W);
        const realv b0 = _TL_MIP_LOAD(s1), b1 = _TL_MIP_LOAD(s1 + TL_W);
        const realv top = (realv)(a0.even, a1.even) + (realv)(a0.odd, a1.odd);
        const realv bottom = (realv)(b0.even, b1.even) + (realv)(b0.odd, b1.odd);
        _TL_MIP_STORE((top + bottom) * quarter, o);
        return;
    }
#endif
    const int valid = out_cols - c0 < TL_W ? out_cols - c0 : TL_W;
    for (int l = 0; l < valid; ++l)
        o[l] = ((s0[2 * l] + s0[2 * l + 1]) + (s1[2 * l] + s1[2 * l + 1])) * quarter;
}
