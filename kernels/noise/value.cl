// noise/value.cl -- value noise: hashed lattice values, interpolated (the lecture notes'
// "10x10 Bilinear" and "10x10 Bicubic" panels, docs/lectures.md, Noise).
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
static inline realv _tl_cubic_row(uintv hm, uintv h0, uintv h1, uintv h2, uintv row, realv wm,
                           realv w0, realv w1, realv w2)
{
    return wm * tl_hash_signed(tl_hash_mixv(hm ^ row)) +
           w0 * tl_hash_signed(tl_hash_mixv(h0 ^ row)) +
           w1 * tl_hash_signed(tl_hash_mixv(h1 ^ row)) +
           w2 * tl_hash_signed(tl_hash_mixv(h2 ^ row));
}

// The 4 rows of taps of a cell that every lane shares: rows[j] = sum_i w_i val(hash(x_i, r[j]))
// in _tl_cubic_row's order. With 16 lanes the 16 lattice values are one vector hash whose
// lanes are the taps (i + 4j), each then broadcast; otherwise 16 scalar hashes.
static inline void _tl_cubic_rows1(uint xm, uint x0, uint x1, uint x2, const uint *r, realv wm,
                            realv w0, realv w1, realv w2, realv *rows)
{
#if TL_W == 16
    const uintv taps = (uintv)(xm, x0, x1, x2, xm, x0, x1, x2, xm, x0, x1, x2, xm, x0, x1, x2) ^
                       (uintv)(r[0], r[0], r[0], r[0], r[1], r[1], r[1], r[1], r[2], r[2], r[2],
                               r[2], r[3], r[3], r[3], r[3]);
    const realv v = tl_hash_signed(tl_hash_mixv(taps));
    rows[0] = wm * v.s0 + w0 * v.s1 + w1 * v.s2 + w2 * v.s3;
    rows[1] = wm * v.s4 + w0 * v.s5 + w1 * v.s6 + w2 * v.s7;
    rows[2] = wm * v.s8 + w0 * v.s9 + w1 * v.sa + w2 * v.sb;
    rows[3] = wm * v.sc + w0 * v.sd + w1 * v.se + w2 * v.sf;
#else
    for (int j = 0; j < 4; ++j)
        rows[j] = wm * tl_hash_signed1(tl_hash_mix1(xm ^ r[j])) +
                  w0 * tl_hash_signed1(tl_hash_mix1(x0 ^ r[j])) +
                  w1 * tl_hash_signed1(tl_hash_mix1(x1 ^ r[j])) +
                  w2 * tl_hash_signed1(tl_hash_mix1(x2 ^ r[j]));
#endif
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
        // every lane in one cell: the 16 lattice values once (the same sums, so the same bits)
        const uint r[4] = {_TL_LANE0(ym) ^ s, _TL_LANE0(y0) ^ s, _TL_LANE0(y1) ^ s,
                           _TL_LANE0(y2) ^ s};
        realv rows[4];
        _tl_cubic_rows1(_TL_LANE0(hm), _TL_LANE0(h0), _TL_LANE0(h1), _TL_LANE0(h2), r, ax, a0,
                        a1, a2, rows);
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
#define _TL_VALUE_CORNERS3(V)                                                                 \
    v[0] = V(0, 0, 0), v[1] = V(1, 0, 0), v[2] = V(0, 1, 0), v[3] = V(1, 1, 0),               \
    v[4] = V(0, 0, 1), v[5] = V(1, 0, 1), v[6] = V(0, 1, 1), v[7] = V(1, 1, 1)
    if (x.one_cell & y.one_cell & z.one_cell) {
#define _TL_V3(i, j, k) (realv)(tl_hash_signed1(tl_hash_rest1(x.s##i ^ y.s##j ^ z.s##k)))
        _TL_VALUE_CORNERS3(_TL_V3);
#undef _TL_V3
    } else {
#define _TL_V3(i, j, k) tl_hash_signed(tl_hash_restv(x.h##i ^ y.h##j ^ z.h##k))
        _TL_VALUE_CORNERS3(_TL_V3);
#undef _TL_V3
    }
#undef _TL_VALUE_CORNERS3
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
    if (tl_lanes_equal(h0) & tl_lanes_equal(hy[1]) & tl_lanes_equal(hzs[1])) {
        // every lane in one cell: each plane's 16 lattice values once
        for (int k = 0; k < 4; ++k) {
            const uint hz = _TL_LANE0(hzs[k]) ^ s;
            const uint r[4] = {_TL_LANE0(hy[0]) ^ hz, _TL_LANE0(hy[1]) ^ hz,
                               _TL_LANE0(hy[2]) ^ hz, _TL_LANE0(hy[3]) ^ hz};
            realv rows[4];
            _tl_cubic_rows1(_TL_LANE0(hm), _TL_LANE0(h0), _TL_LANE0(h1), _TL_LANE0(h2), r, ax,
                            a0, a1, a2, rows);
            realv plane = (realv)((real_t)0);
            for (int j = 0; j < 4; ++j)
                plane += by[j] * rows[j];
            sum += cz[k] * plane;
        }
        return sum * (real_t)0.512;
    }
    for (int k = 0; k < 4; ++k) {
        uintv hz = hzs[k] ^ s;
        realv plane = (realv)((real_t)0);
        for (int j = 0; j < 4; ++j)
            plane += by[j] * _tl_cubic_row(hm, h0, h1, h2, hy[j] ^ hz, ax, a0, a1, a2);
        sum += cz[k] * plane;
    }
    return sum * (real_t)0.512;  // 1 / 1.25^3
}
