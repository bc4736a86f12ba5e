// field/texture.cl -- bilinear image lookup inside the field graph (digest section 3).
//
// An image of rows x cols x channels float32 samples (row-major, channels interleaved) is
// sampled at texture coordinates (u, v), pixel (r, c) having its centre at
// ((c + 0.5) / cols, (r + 0.5) / rows) as in every texlib render. With a = u cols - 0.5,
// b = v rows - 0.5, i = floor(a), j = floor(b), dx = a - i, dy = b - j, the digest's formula
//   T(a, b) = (1-dx)(1-dy) T[i,j] + dx(1-dy) T[i+1,j] + (1-dx) dy T[i,j+1] + dx dy T[i+1,j+1]
// (T[column, row]) with out-of-range taps resolved by the border mode (common/border.cl:
// scipy.ndimage's names; constant reads cval). a and b are computed in coordinate precision
// and periodic modes reduce the index in 64-bit integers first, so lookups far outside the
// image (a tiled texture at u = 1e6) stay exact. The four taps are gathered lane by lane:
// OpenCL C has no vector gather.

#include "common/border.cl"
#include "common/lattice.cl"

inline int _tl_tex_index(long k, int n, int mode)
{
    if (k >= 0 && k < n)
        return (int)k;
    if (mode == TL_BORDER_NEAREST)
        return k < 0 ? 0 : n - 1;
    if (mode == TL_BORDER_CONSTANT)
        return -1;
    long period = mode == TL_BORDER_WRAP ? n : (mode == TL_BORDER_REFLECT ? 2 * n : 2 * n - 2);
    if (period <= 0)  // mirror of a single sample
        return 0;
    long m = k % period;
    return tl_border_index((int)(m < 0 ? m + period : m), n, mode);
}

// out[k] for k < channels: the bilinear lookup of channel k at (u, v).
TL_INLINE void tl_texture_bilinear(__global const float *img, int rows, int cols, int channels,
                                   int mode, real_t cval, coordv u, coordv v, realv *out)
{
    coordv a = u * (coord_t)cols - (coord_t)0.5, b = v * (coord_t)rows - (coord_t)0.5;
    coordv fa = tl_floor_coord(a), fb = tl_floor_coord(b);
    realv dx = TL_REAL(a - fa), dy = TL_REAL(b - fb);
    longv ia = TL_CONVERT_SAT(long, fa), ib = TL_CONVERT_SAT(long, fb);
    long ias[TL_W], ibs[TL_W];
    real_t dxs[TL_W], dys[TL_W], res[4][TL_W];
#if TL_W == 1
    ias[0] = ia;
    ibs[0] = ib;
    dxs[0] = dx;
    dys[0] = dy;
#else
    TL_CAT(vstore, TL_W)(ia, 0, ias);
    TL_CAT(vstore, TL_W)(ib, 0, ibs);
    TL_CAT(vstore, TL_W)(dx, 0, dxs);
    TL_CAT(vstore, TL_W)(dy, 0, dys);
#endif
    for (int lane = 0; lane < TL_W; ++lane) {
        int c0 = _tl_tex_index(ias[lane], cols, mode), c1 = _tl_tex_index(ias[lane] + 1, cols, mode);
        int r0 = _tl_tex_index(ibs[lane], rows, mode), r1 = _tl_tex_index(ibs[lane] + 1, rows, mode);
        real_t wx = dxs[lane], wy = dys[lane];
        for (int k = 0; k < channels; ++k) {
            real_t t00 = (c0 < 0 || r0 < 0) ? cval : img[((long)r0 * cols + c0) * channels + k];
            real_t t10 = (c1 < 0 || r0 < 0) ? cval : img[((long)r0 * cols + c1) * channels + k];
            real_t t01 = (c0 < 0 || r1 < 0) ? cval : img[((long)r1 * cols + c0) * channels + k];
            real_t t11 = (c1 < 0 || r1 < 0) ? cval : img[((long)r1 * cols + c1) * channels + k];
            res[k][lane] = ((real_t)1 - wx) * ((real_t)1 - wy) * t00 + wx * ((real_t)1 - wy) * t10 +
                           ((real_t)1 - wx) * wy * t01 + wx * wy * t11;
        }
    }
    for (int k = 0; k < channels; ++k) {
#if TL_W == 1
        out[k] = res[k][0];
#else
        out[k] = TL_CAT(vload, TL_W)(0, res[k]);
#endif
    }
}
