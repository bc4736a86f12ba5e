// resample/bilinear.cl -- bilinear texture lookup and separable resizing (docs/lectures.md,
// Resampling: abstract vs pixel texture coordinates and the lecture notes' bilinear formula
//     T(a, b) = (1-dx)(1-dy) T[i,j] + dx(1-dy) T[i+1,j] + (1-dx) dy T[i,j+1] + dx dy T[i+1,j+1]).
//
// Coordinates: texture coordinates (u, v), u to the right (columns), v down (rows), the unit
// square covering the image, and pixel (r, c) centred at ((c + 0.5) / cols, (r + 0.5) / rows)
// as everywhere in texlib (half-pixel centres, as OpenCV, scikit-image, Pillow, OpenImageIO
// and GPU samplers). So a = u cols - 0.5, i = floor(a), dx = a - i, and T[i, j] is the pixel
// of column i and row j; taps outside the image read what the border mode says
// (common/border.cl), cval in constant mode.
//
// The program defines TL_W, TL_REAL_DOUBLE, TL_COORD_DOUBLE (coordinates and weights in
// double, for fp64 devices) and TL_FAST (common/types.cl). A program that wants only the
// device functions (the field codegen's texture node) defines TL_BILINEAR_DEVICE_ONLY
// before including this file: the kernels below are then left out. The FP_CONTRACT
// pragmas below leave contraction OFF at the end of the file, as codegen sets it.

#include "common/types.cl"
#include "common/border.cl"

// ---- private helpers ----------------------------------------------------------------------

// tl_border_index for a 64-bit index: periodic modes reduce it modulo their period first.
static inline int _tl_bilinear_index(const long k, const int n, const int mode)
{
    if (k >= 0 && k < n)
        return (int)k;
    if (mode == TL_BORDER_NEAREST)
        return k < 0 ? 0 : n - 1;
    if (mode == TL_BORDER_CONSTANT)
        return -1;
    const long period = mode == TL_BORDER_WRAP      ? (long)n
                        : mode == TL_BORDER_REFLECT ? 2 * (long)n
                                                    : 2 * (long)n - 2;
    if (period <= 0) // mirror of a single sample
        return 0;
    long m = k % period;
    m = m < 0 ? m + period : m;
    return tl_border_index((int)m, n, mode);
}

// ---- public device functions --------------------------------------------------------------

// Bilinear lookup of one channel at texture coordinates (u, v), by the lecture notes' formula.
//   img           pixel (r, c) of the channel at img[r * row_stride + c * pixel_stride]
//                 (interleaved channels: pixel_stride = channels, img offset by the channel)
//   rows, cols    image size, >= 1
//   u, v          texture coordinates, any finite value: the pixel position a = u cols - 0.5
//                 is split into floor(a) (reduced modulo the mode's period in 64-bit
//                 integers) and its fraction, so with coord_t = double a lookup at
//                 u = 1e6 + f equals one at f to ~1e-9 pixel
//   mode, cval    border mode (TL_BORDER_*) and the constant-mode value
// Returns the interpolated value; NaN for a NaN or infinite coordinate. The weights are
// computed in coord_t, the sum of the four terms too, then rounded once to float: within
// 0.5 ulp (plus the coordinate's rounding) of the float64 formula on fp64 devices.
static inline float tl_bilinear_tap(__global const float *img, const int rows, const int cols,
                             const int row_stride, const int pixel_stride, const coord_t u,
                             const coord_t v, const int mode, const float cval)
{
    if (!(u - u == (coord_t)0) || !(v - v == (coord_t)0))
        return NAN;
    const coord_t a = u * (coord_t)cols - (coord_t)0.5, b = v * (coord_t)rows - (coord_t)0.5;
    const coord_t fa = floor(a), fb = floor(b);
    const coord_t dx = a - fa, dy = b - fb;
    const coord_t big = (coord_t)4.0e18; // keeps the conversions to long defined
    const long ia = (long)(fa < -big ? -big : (fa > big ? big : fa));
    const long ib = (long)(fb < -big ? -big : (fb > big ? big : fb));
    const int i0 = _tl_bilinear_index(ia, cols, mode), i1 = _tl_bilinear_index(ia + 1, cols, mode);
    const int j0 = _tl_bilinear_index(ib, rows, mode), j1 = _tl_bilinear_index(ib + 1, rows, mode);
#define TL_TEXEL(i, j)                                                                       \
    ((i) < 0 || (j) < 0 ? (coord_t)cval                                                      \
                        : (coord_t)img[(long)(j) * row_stride + (long)(i) * pixel_stride])
    const coord_t t00 = TL_TEXEL(i0, j0), t10 = TL_TEXEL(i1, j0);
    const coord_t t01 = TL_TEXEL(i0, j1), t11 = TL_TEXEL(i1, j1);
#undef TL_TEXEL
    const coord_t ex = (coord_t)1 - dx, ey = (coord_t)1 - dy;
    // A tap of weight 0 contributes nothing, not 0 * NaN: a NaN texel stays in its own pixel.
#define TL_TERM(w, t) ((w) == (coord_t)0 ? (coord_t)0 : (w) * (t))
    return (float)(TL_TERM(ex * ey, t00) + TL_TERM(dx * ey, t10) + TL_TERM(ex * dy, t01) +
                   TL_TERM(dx * dy, t11));
#undef TL_TERM
}

// tl_bilinear_tap for the TL_W lanes of (u, v) (the field codegen's coordv); returns realv.
static inline realv tl_bilinear_v(__global const float *img, const int rows, const int cols,
                           const int row_stride, const int pixel_stride, const coordv u,
                           const coordv v, const int mode, const float cval)
{
#if TL_W == 1
    return (realv)tl_bilinear_tap(img, rows, cols, row_stride, pixel_stride, u, v, mode, cval);
#else
    coord_t us[TL_W], vs[TL_W];
    real_t res[TL_W];
    *(coordv *)us = u;
    *(coordv *)vs = v;
    for (int l = 0; l < TL_W; ++l)
        res[l] = (real_t)tl_bilinear_tap(img, rows, cols, row_stride, pixel_stride, us[l], vs[l],
                                         mode, cval);
    return *(realv *)res;
#endif
}

// ---- kernels ------------------------------------------------------------------------------
#ifndef TL_BILINEAR_DEVICE_ONLY

// sample_bilinear: point i of n samples all `channels` channels of the interleaved image
// (rows x cols x channels) at (us[i], vs[i]); out[i * channels + ch].
__kernel void sample_points(__global float *out, const int n, __global const coord_t *us,
                            __global const coord_t *vs, __global const float *img,
                            const int rows, const int cols, const int channels, const int mode,
                            const float cval)
{
    const int i = get_global_id(0);
    if (i >= n)
        return;
    const coord_t u = us[i], v = vs[i];
    for (int ch = 0; ch < channels; ++ch)
        out[(long)i * channels + ch] = tl_bilinear_tap(img + ch, rows, cols, cols * channels,
                                                       channels, u, v, mode, cval);
}

// Bilinear resize by per-axis tables: output (r, c) of plane get_global_id(2) is
//     h_k = in(y_k, x0[c]) + (in(y_k, x1[c]) - in(y_k, x0[c])) fx[c]     k = 0, 1
//     out = h_0 + (h_1 - h_0) fy[r]                with y_0 = y0[r], y_1 = y1[r]
// i.e. the lecture notes' formula with the horizontal interpolation first, each lerp one fused
// multiply-add: the order OpenCV's INTER_LINEAR uses for float images, so the results are
// equal to cv2.resize bit for bit (measured). Index -1 reads cval (constant mode). The host
// builds the tables (texlib/resample.py linear_weights: half-pixel centres) and pads the
// column tables to a multiple of TL_W.
//
// A work-item computes a strip of TL_W adjacent columns over `strip_rows` output rows. Its
// column taps and fractions are loaded once, as vectors; down the strip, an input row's
// horizontal interpolation h is gathered and computed once and reused while consecutive
// output rows read it (an upscale by 2 gathers each input row once, not four times).
// Everything stays in vector registers: building the vectors through private arrays was
// several times slower (measured: docs/performance.md).
//
// The gathers (2 x TL_W scalar loads per input row) are most of the kernel's time. On
// AVX-512 (float, TL_W = 16) a strip whose taps all lie in 2 TL_W consecutive input pixels
// (any upscale, shrinks by less than about 2, away from wrapped or constant edges) reads
// those with two contiguous vector loads and picks its lanes with the two-source permute
// vpermi2ps, which brings an upscale close to the speed of plain contiguous loads in place
// of the gathers (measured: docs/performance.md). OpenCL's shuffle2 is no substitute (out of
// line on PoCL, slower than the gathers). Other strips and devices gather.

#if TL_W == 1
#define _TL_GATHER(p, i) ((p)[i])
#define _TL_LOAD_G(t, p) (*(p))
#elif TL_W == 2
#define _TL_GATHER(p, i) ((realv)((p)[(i).s0], (p)[(i).s1]))
#elif TL_W == 4
#define _TL_GATHER(p, i) ((realv)((p)[(i).s0], (p)[(i).s1], (p)[(i).s2], (p)[(i).s3]))
#elif TL_W == 8
#define _TL_GATHER(p, i)                                                                     \
    ((realv)((p)[(i).s0], (p)[(i).s1], (p)[(i).s2], (p)[(i).s3], (p)[(i).s4], (p)[(i).s5],   \
             (p)[(i).s6], (p)[(i).s7]))
#else
#define _TL_GATHER(p, i)                                                                     \
    ((realv)((p)[(i).s0], (p)[(i).s1], (p)[(i).s2], (p)[(i).s3], (p)[(i).s4], (p)[(i).s5],   \
             (p)[(i).s6], (p)[(i).s7], (p)[(i).s8], (p)[(i).s9], (p)[(i).sa], (p)[(i).sb],   \
             (p)[(i).sc], (p)[(i).sd], (p)[(i).se], (p)[(i).sf]))
#endif
#if TL_W > 1
typedef realv __attribute__((aligned(sizeof(real_t)))) _tl_bilinear_u;
typedef intv __attribute__((aligned(sizeof(int)))) _tl_bilinear_iu;
#define _TL_LOAD_G(t, p) (*(__global const t *)(p))
#endif

#if TL_W == 16 && !TL_REAL_DOUBLE && defined(__AVX512F__)
#define _TL_PERMUTE 1
#else
#define _TL_PERMUTE 0
#endif

// Where a strip's taps are: x0, x1 (cval lanes read pixel 0), and with _TL_PERMUTE, whether
// they all lie in [base, base + 2 TL_W) and their offsets p0, p1 from base there.
typedef struct {
    intv x0, x1;
#if _TL_PERMUTE
    int window, base;
    intv p0, p1;
#endif
} _tl_taps;

// h of one input row at the strip's TL_W columns; lanes of cx0 < 0 (cx1 < 0) read cval.
TL_INLINE realv _tl_lerp_row(__global const real_t *row, const _tl_taps t, const intv cx0,
                             const intv cx1, const realv fx, const int use_cval,
                             const real_t cval)
{
    realv a, b;
#if _TL_PERMUTE
    if (t.window) {
        const realv lo = _TL_LOAD_G(_tl_bilinear_u, row + t.base);
        const realv hi = _TL_LOAD_G(_tl_bilinear_u, row + t.base + TL_W);
        a = __builtin_ia32_vpermi2varps512(lo, t.p0, hi);
        b = __builtin_ia32_vpermi2varps512(lo, t.p1, hi);
    } else
#endif
    {
        a = _TL_GATHER(row, t.x0);
        b = _TL_GATHER(row, t.x1);
    }
    if (use_cval) {
        a = TL_SELECT(a, (realv)cval, TL_RMASK(cx0 < 0));
        b = TL_SELECT(b, (realv)cval, TL_RMASK(cx1 < 0));
    }
    // fx == 0 gives a itself, so a NaN in b (weight 0) does not leak into this pixel
    return TL_SELECT(a + (b - a) * fx, a, TL_RMASK(fx == (realv)0));
}

#pragma OPENCL FP_CONTRACT ON
__kernel void resize_linear_grid(__global real_t *out, const int out_rows, const int out_cols,
                                 __global const real_t *src, const int rows, const int cols,
                                 __global const int *y0s, __global const int *y1s,
                                 __global const real_t *fys, __global const int *x0s,
                                 __global const int *x1s, __global const real_t *fxs,
                                 const real_t cval, const int strip_rows, const int use_cval)
{
    const int c0 = get_global_id(0) * TL_W;
    const int r0 = get_global_id(1) * strip_rows;
    if (r0 >= out_rows || c0 >= out_cols)
        return;
    const int r1 = r0 + strip_rows < out_rows ? r0 + strip_rows : out_rows;
    const long plane = get_global_id(2);
    src += plane * rows * cols;
    out += plane * out_rows * out_cols;
    const intv cx0 = _TL_LOAD_G(_tl_bilinear_iu, x0s + c0);
    const intv cx1 = _TL_LOAD_G(_tl_bilinear_iu, x1s + c0);
    const realv fx = _TL_LOAD_G(_tl_bilinear_u, fxs + c0);
    _tl_taps t;
    t.x0 = cx0 < 0 ? (intv)0 : cx0;
    t.x1 = cx1 < 0 ? (intv)0 : cx1;
#if _TL_PERMUTE
    // base: the first lane's tap, moved left where the two loads would pass the row's end
    t.base = t.x0.s0 < cols - 2 * TL_W ? t.x0.s0 : cols - 2 * TL_W;
    t.p0 = t.x0 - t.base;
    t.p1 = t.x1 - t.base;
    t.window = cols >= 2 * TL_W && !any(((t.p0 | t.p1) & ~(2 * TL_W - 1)) != 0);
#endif
    const int whole = out_cols - c0 >= TL_W;
    int py0 = -2, py1 = -2;
    realv h0 = (realv)0, h1 = (realv)0;
    for (int r = r0; r < r1; ++r) {
        const int y0 = y0s[r], y1 = y1s[r];
        if (y0 != py0 || y1 != py1) {
            if (y0 == py1)
                h0 = h1;
            else if (y0 < 0)
                h0 = (realv)cval;
            else
                h0 = _tl_lerp_row(src + (long)y0 * cols, t, cx0, cx1, fx, use_cval, cval);
            if (y1 == y0)
                h1 = h0;
            else if (y1 < 0)
                h1 = (realv)cval;
            else
                h1 = _tl_lerp_row(src + (long)y1 * cols, t, cx0, cx1, fx, use_cval, cval);
            py0 = y0;
            py1 = y1;
        }
        const real_t fy = fys[r];
        const realv v = fy == (real_t)0 ? h0 : h0 + (h1 - h0) * fy; // no 0 * NaN, as above
        __global real_t *o = out + (long)r * out_cols + c0;
#if TL_W == 1
        *o = v;
#else
        if (whole) {
            *(__global _tl_bilinear_u *)o = v;
        } else {
            real_t res[TL_W];
            *(realv *)res = v;
            for (int l = 0; c0 + l < out_cols; ++l)
                o[l] = res[l];
        }
#endif
    }
}

// General separable resampling by tables: output (r, c) of plane get_global_id(2) is
//     sum_a wy[r ky + a] * (sum_b wx[c kx + b] * in(iy[r ky + a], ix[c kx + b]))
// with in(-1, .) = in(., -1) = cval, terms of weight 0 left out (a NaN pixel spreads only to
// the outputs that weigh it): exact area averages (cv2.INTER_AREA; texlib/resample.py
// area_weights) on an axis that shrinks, 2-tap bilinear weights on one that does not. One
// work-item per TL_W adjacent outputs of a row.
#pragma OPENCL FP_CONTRACT OFF
__kernel void resize_grid(__global real_t *out, const int out_rows, const int out_cols,
                          __global const real_t *src, const int rows, const int cols,
                          __global const int *iy, __global const real_t *wy, const int ky,
                          __global const int *ix, __global const real_t *wx, const int kx,
                          const real_t cval)
{
    const int r = get_global_id(1);
    const int c0 = get_global_id(0) * TL_W;
    if (r >= out_rows || c0 >= out_cols)
        return;
    const long plane = get_global_id(2);
    src += plane * rows * cols;
    out += plane * out_rows * out_cols;
    const int valid = out_cols - c0 < TL_W ? out_cols - c0 : TL_W;
    real_t acc[TL_W];
    for (int l = 0; l < TL_W; ++l)
        acc[l] = (real_t)0;
    for (int a = 0; a < ky; ++a) {
        const int y = iy[r * ky + a];
        const real_t w = wy[r * ky + a];
        if (w == (real_t)0) // padding or an empty overlap: no 0 * NaN (nor wasted work)
            continue;
        __global const real_t *row = src + (long)(y < 0 ? 0 : y) * cols;
        for (int l = 0; l < valid; ++l) {
            const int c = c0 + l;
            real_t h = (real_t)0;
            for (int b = 0; b < kx; ++b) {
                const int x = ix[c * kx + b];
                const real_t wb = wx[c * kx + b];
                if (wb != (real_t)0)
                    h += wb * (x < 0 || y < 0 ? cval : row[x]);
            }
            acc[l] += w * h;
        }
    }
    for (int l = 0; l < valid; ++l)
        out[(long)r * out_cols + c0 + l] = acc[l];
}

#endif // TL_BILINEAR_DEVICE_ONLY
