// field/texture.cl -- bilinear image lookup inside the field graph (docs/lectures.md,
// Resampling).
//
// An image of rows x cols x channels float32 samples (row-major, channels interleaved) is
// sampled at texture coordinates (u, v), pixel (r, c) having its centre at
// ((c + 0.5) / cols, (r + 0.5) / rows) as in every texlib render, by the lecture notes' formula
//   T(a, b) = (1-dx)(1-dy) T[i,j] + dx(1-dy) T[i+1,j] + (1-dx) dy T[i,j+1] + dx dy T[i+1,j+1]
// with a = u cols - 0.5, b = v rows - 0.5 and the border mode of common/border.cl. The tap is
// resample/bilinear.cl's (shared with sample_bilinear and resize_bilinear): it splits a and b
// in coordinate precision and reduces periodic indices in 64-bit integers, so lookups far
// outside the image (a tiled texture at u = 1e6) stay exact.

#define TL_BILINEAR_DEVICE_ONLY
#include "resample/bilinear.cl"

// out[k] for k < channels: the bilinear lookup of channel k at (u, v).
TL_INLINE void tl_texture_bilinear(__global const float *img, int rows, int cols, int channels,
                                   int mode, real_t cval, coordv u, coordv v, realv *out)
{
    for (int k = 0; k < channels; ++k)
        out[k] = tl_bilinear_v(img + k, rows, cols, cols * channels, channels, u, v, mode,
                               (float)cval);
}
