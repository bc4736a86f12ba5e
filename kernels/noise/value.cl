// noise/value.cl -- value noise: hashed lattice values, interpolated (digest section 3:
// "10x10 Bilinear", "10x10 Bicubic").
//
// Definition: docs/noise_spec.md section 5. Lattice value val(h) = (h >> 8) 2^-23 - 1 in
// [-1, 1).
//   linear: bilinear (trilinear in 3D) weights f, no fade: C0, exactly linear along lattice
//           lines, output in [-1, 1).
//   cubic:  Catmull-Rom (Keys a = -0.5) over the 4x4 (4x4x4) cells around p: C1 and
//           interpolating. Its overshoot bound is 1.25 per axis (sum |w| at t = 0.5), so the sum
//           is divided by 1.25^2 (1.25^3) and the output lies in [-1, 1].

#include "common/hash.cl"
#include "common/interp.cl"
#include "common/lattice.cl"

// ---- public ---------------------------------------------------------------------------------

TL_INLINE realv tl_value2_linear(coordv px, coordv py, uint seed, coord_t period);
TL_INLINE realv tl_value2_cubic(coordv px, coordv py, uint seed, coord_t period);
TL_INLINE realv tl_value3_linear(coordv px, coordv py, coordv pz, uint seed, coord_t period);
TL_INLINE realv tl_value3_cubic(coordv px, coordv py, coordv pz, uint seed, coord_t period);

// ---- private --------------------------------------------------------------------------------

// One row of 4 taps along x: sum_i w_i val(hash(x_i, row)).
inline realv _tl_cubic_row(uintv hm, uintv h0, uintv h1, uintv h2, uintv row, realv wm,
                           realv w0, realv w1, realv w2)
{
    return wm * tl_hash_signed(tl_hash_mixv(hm ^ row)) +
           w0 * tl_hash_signed(tl_hash_mixv(h0 ^ row)) +
           w1 * tl_hash_signed(tl_hash_mixv(h1 ^ row)) +
           w2 * tl_hash_signed(tl_hash_mixv(h2 ^ row));
}

// ---- implementation -------------------------------------------------------------------------

TL_INLINE realv tl_value2_linear(coordv px, coordv py, uint seed, coord_t period)
{
    const tl_axis_t x = tl_axis(px, period, TL_PX, 0u, 0);
    const tl_axis_t y = tl_axis(py, period, TL_PY, tl_hash_mix1(seed), 0);
    realv v[4];  // corner (i, j) at v[i + 2j]
    if (x.one_cell & y.one_cell) {
#define _TL_V2(i, j) (realv)(tl_hash_signed1(tl_hash_rest1(x.s##i ^ y.s##j)))
        v[0] = _TL_V2(0, 0), v[1] = _TL_V2(1, 0), v[2] = _TL_V2(0, 1), v[3] = _TL_V2(1, 1);
#undef _TL_V2
    } else {
#define _TL_V2(i, j) tl_hash_signed(tl_hash_restv(x.h##i ^ y.h##j))
        v[0] = _TL_V2(0, 0), v[1] = _TL_V2(1, 0), v[2] = _TL_V2(0, 1), v[3] = _TL_V2(1, 1);
#undef _TL_V2
    }
    return tl_lerp(tl_lerp(v[0], v[1], x.w), tl_lerp(v[2], v[3], x.w), y.w);
}

TL_INLINE realv tl_value2_cubic(coordv px, coordv py, uint seed, coord_t period)
{
    uintv hm, h0, h1, h2, ym, y0, y1, y2;
    realv fx, fy, ax, a0, a1, a2, bm, b0, b1, b2;
    tl_lattice4h(px, period, TL_PX, &hm, &h0, &h1, &h2, &fx);
    tl_lattice4h(py, period, TL_PY, &ym, &y0, &y1, &y2, &fy);
    tl_catmull_rom(fx, &ax, &a0, &a1, &a2);
    tl_catmull_rom(fy, &bm, &b0, &b1, &b2);
    uint s = tl_hash_mix1(seed);
    if (tl_lanes_equal(h0) & tl_lanes_equal(y0)) {
        // every lane in one cell: the 16 lattice values once, in scalar code (the same sums)
        realv rows[4];
#if TL_W == 16
        // the 16 taps as the lanes of one vector: one vector hash, then a broadcast per tap
        const uint xm = hm.s0, x0 = h0.s0, x1 = h1.s0, x2 = h2.s0;
        const uint r0 = ym.s0 ^ s, r1 = y0.s0 ^ s, r2 = y1.s0 ^ s, r3 = y2.s0 ^ s;
        const uintv taps = (uintv)(xm, x0, x1, x2, xm, x0, x1, x2, xm, x0, x1, x2, xm, x0, x1, x2) ^
                           (uintv)(r0, r0, r0, r0, r1, r1, r1, r1, r2, r2, r2, r2, r3, r3, r3, r3);
        const realv v = tl_hash_signed(tl_hash_mixv(taps));
        rows[0] = ax * v.s0 + a0 * v.s1 + a1 * v.s2 + a2 * v.s3;
        rows[1] = ax * v.s4 + a0 * v.s5 + a1 * v.s6 + a2 * v.s7;
        rows[2] = ax * v.s8 + a0 * v.s9 + a1 * v.sa + a2 * v.sb;
        rows[3] = ax * v.sc + a0 * v.sd + a1 * v.se + a2 * v.sf;
#else
        const uintv ys[4] = {ym, y0, y1, y2};
        for (int j = 0; j < 4; ++j) {
            const uint r = _TL_LANE0(ys[j]) ^ s;
            rows[j] = ax * tl_hash_signed1(tl_hash_mix1(_TL_LANE0(hm) ^ r)) +
                      a0 * tl_hash_signed1(tl_hash_mix1(_TL_LANE0(h0) ^ r)) +
                      a1 * tl_hash_signed1(tl_hash_mix1(_TL_LANE0(h1) ^ r)) +
                      a2 * tl_hash_signed1(tl_hash_mix1(_TL_LANE0(h2) ^ r));
        }
#endif
        return (bm * rows[0] + b0 * rows[1] + b1 * rows[2] + b2 * rows[3]) * (real_t)0.64;
    }
    realv sum = bm * _tl_cubic_row(hm, h0, h1, h2, ym ^ s, ax, a0, a1, a2) +
                b0 * _tl_cubic_row(hm, h0, h1, h2, y0 ^ s, ax, a0, a1, a2) +
                b1 * _tl_cubic_row(hm, h0, h1, h2, y1 ^ s, ax, a0, a1, a2) +
                b2 * _tl_cubic_row(hm, h0, h1, h2, y2 ^ s, ax, a0, a1, a2);
    return sum * (real_t)0.64;  // 1 / 1.25^2
}

TL_INLINE realv tl_value3_linear(coordv px, coordv py, coordv pz, uint seed, coord_t period)
{
    const tl_axis_t x = tl_axis(px, period, TL_PX, 0u, 0);
    const tl_axis_t y = tl_axis(py, period, TL_PY, 0u, 0);
    const tl_axis_t z = tl_axis(pz, period, TL_PZ, tl_hash_mix1(seed), 0);
    realv v[8];  // corner (i, j, k) at v[i + 2j + 4k]
    if (x.one_cell & y.one_cell & z.one_cell) {
#define _TL_V3(i, j, k) (realv)(tl_hash_signed1(tl_hash_rest1(x.s##i ^ y.s##j ^ z.s##k)))
        v[0] = _TL_V3(0, 0, 0), v[1] = _TL_V3(1, 0, 0), v[2] = _TL_V3(0, 1, 0);
        v[3] = _TL_V3(1, 1, 0), v[4] = _TL_V3(0, 0, 1), v[5] = _TL_V3(1, 0, 1);
        v[6] = _TL_V3(0, 1, 1), v[7] = _TL_V3(1, 1, 1);
#undef _TL_V3
    } else {
#define _TL_V3(i, j, k) tl_hash_signed(tl_hash_restv(x.h##i ^ y.h##j ^ z.h##k))
        v[0] = _TL_V3(0, 0, 0), v[1] = _TL_V3(1, 0, 0), v[2] = _TL_V3(0, 1, 0);
        v[3] = _TL_V3(1, 1, 0), v[4] = _TL_V3(0, 0, 1), v[5] = _TL_V3(1, 0, 1);
        v[6] = _TL_V3(0, 1, 1), v[7] = _TL_V3(1, 1, 1);
#undef _TL_V3
    }
    const realv lo = tl_lerp(tl_lerp(v[0], v[1], x.w), tl_lerp(v[2], v[3], x.w), y.w);
    const realv hi = tl_lerp(tl_lerp(v[4], v[5], x.w), tl_lerp(v[6], v[7], x.w), y.w);
    return tl_lerp(lo, hi, z.w);
}

TL_INLINE realv tl_value3_cubic(coordv px, coordv py, coordv pz, uint seed, coord_t period)
{
    uintv hm, h0, h1, h2, hy[4], hzs[4];
    realv fx, fy, fz, ax, a0, a1, a2, by[4], cz[4];
    tl_lattice4h(px, period, TL_PX, &hm, &h0, &h1, &h2, &fx);
    tl_lattice4h(py, period, TL_PY, &hy[0], &hy[1], &hy[2], &hy[3], &fy);
    tl_lattice4h(pz, period, TL_PZ, &hzs[0], &hzs[1], &hzs[2], &hzs[3], &fz);
    tl_catmull_rom(fx, &ax, &a0, &a1, &a2);
    tl_catmull_rom(fy, &by[0], &by[1], &by[2], &by[3]);
    tl_catmull_rom(fz, &cz[0], &cz[1], &cz[2], &cz[3]);
    uint s = tl_hash_mix1(seed);
    realv sum = (realv)((real_t)0);
    for (int k = 0; k < 4; ++k) {
        uintv hz = hzs[k] ^ s;
        realv plane = (realv)((real_t)0);
        for (int j = 0; j < 4; ++j)
            plane += by[j] * _tl_cubic_row(hm, h0, h1, h2, hy[j] ^ hz, ax, a0, a1, a2);
        sum += cz[k] * plane;
    }
    return sum * (real_t)0.512;  // 1 / 1.25^3
}
