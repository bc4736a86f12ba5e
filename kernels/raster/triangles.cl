// raster/triangles.cl -- triangles with per-vertex values, Gouraud-interpolated.
//
// The lecture notes' Gouraud interpolation on their scanline fill (docs/lectures.md, Gouraud
// shading and Filling): the value at the crossing of sample row sy = r + 0.5 with an edge
// from its top vertex V_t to its bottom vertex V_b is interpolated along the edge,
//     u = (sy - yt) / (yb - yt),   x = xt + (xb - xt) u,   I = (1 - u) I_t + u I_b
// (x computed as the one quotient of tl_raster_cross_x, raster/common.cl)
// (the notes' I_U = (1 - u) I_A + u I_B), and along the span between the left and right
// crossings (xl, I_l), (xr, I_r) at each pixel centre cx = c + 0.5,
//     v = (cx - xl) / (xr - xl),   I = (1 - v) I_l + v I_r
// (the notes' I_W = (1 - v) I_U + v I_V). Over a triangle this is the linear
// (barycentric) interpolation of the vertex values.
//
// Ownership is the binary fill's top-left rule (see raster/scanline.cl): a pixel belongs to a
// triangle when its centre satisfies yt <= sy < yb for the two crossing edges and
// k_l <= c < k_r with k = ceil(x - 0.5), x computed exactly as in scanline_crossings_spans,
// so triangles sharing an edge own every pixel on it once, and agree with fill_polygon.
// Where triangles overlap, the one with the larger index wins (painter's order): the band's
// active triangle list (the AET of raster/common.cl, with triangles for edges) is kept sorted
// by triangle index and painted in that order, so the result is deterministic. Values: up to 4 channels, geometry and interpolation in double
// (TL_RASTER_FP64), output float32.

#include "raster/common.cl"

// With TL_DEPTH_TEST, val.w is each vertex's depth, interpolated like the values, and a pixel
// is painted only where it is nearer than the depth buffer holds (which it then updates): a
// z-buffer. A band's rows belong to one work-item, so the test and the write need no atomics.
#ifndef TL_DEPTH_TEST
#define TL_DEPTH_TEST 0
#endif

// ---- kernels ------------------------------------------------------------------------------

// One work-item per band of rows (arguments as in raster/scanline.cl): paints the active
// triangles of each row in index order. vxy: (V, 2) vertex positions; tri: (T, 3) vertex
// indices and tid: the triangle's index, both in table order (sorted by first row); val:
// (V, 4) values (the first ch used). Pixels no triangle owns are left as they are.
__kernel void triangle_gouraud_spans(__global float* canvas, int rows, int cols, int ch,
                                     int band_rows, int band0, int nbands,
                                     __global const int2* range, __global const int* row_start,
                                     __global const int* init_off, __global const int* init_cnt,
                                     __global const int* init_ids, __global const int* act_off,
                                     __global int* act, __global int* key,
                                     __global const rreal* vxy, __global const int* tri,
                                     __global const int* tid, __global const rreal4* val
#if TL_DEPTH_TEST
                                     , __global float* depth
#endif
                                     )
{
    int b = get_global_id(0);
    if (b >= nbands) return;
    int band = band0 + b;
    int r0 = band * band_rows, r1 = min(r0 + band_rows, rows);
    act += act_off[band];
    key += act_off[band];
    int n = tl_raster_aet_begin(act, key, init_ids, init_off[band], init_cnt[band]);
    int full = 1;
    rreal lo = (rreal)-1, hi = (rreal)(cols + 1);
    for (int r = r0; r < r1; ++r) {
        int appended;
        n = tl_raster_aet_advance(act, key, n, r, range, row_start, &appended);
        if (n == 0) continue;
        if (appended || full) {
            for (int q = 0; q < n; ++q) key[q] = tid[act[q]];
            tl_raster_sort_pairs(key, act, n, full || appended > 16);
            full = 0;
        }
        rreal sy = (rreal)r + (rreal)0.5;
        __global float* row = canvas + (size_t)r * (size_t)cols * (size_t)ch;
        for (int q = 0; q < n; ++q) {
            int t = act[q];
            int vi[3] = {tri[3 * t], tri[3 * t + 1], tri[3 * t + 2]};
            rreal cx[2];
            rreal4 cv[2];
            int found = 0;
            for (int k = 0; k < 3; ++k) {
                int a = vi[k], bb = vi[k == 2 ? 0 : k + 1];
                rreal ya = vxy[2 * a + 1], yb = vxy[2 * bb + 1];
                if (ya == yb) continue;  // horizontal edges never cross a sample row
                int top = ya < yb ? a : bb, bot = ya < yb ? bb : a;
                rreal yt = vxy[2 * top + 1], ybt = vxy[2 * bot + 1];
                if (!(yt <= sy && sy < ybt) || found == 2) continue;
                rreal xt = vxy[2 * top], xb = vxy[2 * bot];
                rreal u = (sy - yt) / (ybt - yt);
                cx[found] = tl_raster_cross_x(xt, yt, xb, ybt, sy);
                cv[found] = ((rreal)1 - u) * val[top] + u * val[bot];
                ++found;
            }
            if (found != 2) continue;
            int l = cx[0] <= cx[1] ? 0 : 1;
            rreal xl = cx[l], xr = cx[1 - l];
            rreal4 il = cv[l], ir = cv[1 - l];
            rreal xlc = xl < lo ? lo : (xl > hi ? hi : xl);
            rreal xrc = xr < lo ? lo : (xr > hi ? hi : xr);
            int kl = tl_raster_ceil_int(xlc - (rreal)0.5);
            int kr = tl_raster_ceil_int(xrc - (rreal)0.5);
            kl = kl < 0 ? 0 : (kl > cols ? cols : kl);
            kr = kr < 0 ? 0 : (kr > cols ? cols : kr);
            rreal span = xr - xl;
            for (int c = kl; c < kr; ++c) {
                rreal v = ((rreal)c + (rreal)0.5 - xl) / span;
                rreal4 iv = ((rreal)1 - v) * il + v * ir;
#if TL_DEPTH_TEST
                __global float* dz = depth + (size_t)r * (size_t)cols + (size_t)c;
                const float z = (float)iv.w;
                if (!(z < *dz)) continue;  // farther, or as far: the one painted first stays
                *dz = z;
#endif
                __global float* px = row + (size_t)c * (size_t)ch;
                px[0] = (float)iv.x;
                if (ch > 1) px[1] = (float)iv.y;
                if (ch > 2) px[2] = (float)iv.z;
                if (ch > 3) px[3] = (float)iv.w;
            }
        }
    }
}
