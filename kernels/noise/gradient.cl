// noise/gradient.cl -- improved Perlin gradient noise in 2D and 3D (Perlin 2002, "Improving
// Noise"; the lecture notes' "10x10 Gradient (Perlin)" panel and the "noise(5x, 5y)" of their
// formula panels, docs/lectures.md, Noise and Formula panels).
//
// Definition: docs/noise_spec.md section 4. Inputs are lattice positions (scale * at) in
// coord_t; the split into cell and fraction is common/lattice.cl. Corner gradients come from
// the top bits of hash2/hash3, blended with the quintic fade, so the noise is C2 and exactly 0
// at lattice points.
//   2D: 8 gradients of length sqrt(2), (+-1, +-1) and sqrt(2) (+-1, 0), sqrt(2) (0, +-1);
//       |n| <= 1 (reached at cell centres when all four corner gradients point inward).
//   3D: Perlin's 12 cube-edge gradients (16 with repeats). The raw sum reaches 1.0363538112
//       (exact maximum over all gradient choices, at f = (0.5, 0.6447, 0.4815) and mirror
//       images; tests/reference/measure_bounds.py), so it is divided by 1.0363539 (rounded
//       up): |n| <= 1.
// Precision: a float32 kernel matches the float64 reference to a few 1e-7 at any lattice
// position representable in coord_t with fraction bits to spare (up to ~1e9 with fp64).

#include "common/hash.cl"
#include "common/interp.cl"
#include "common/lattice.cl"

// ---- public ---------------------------------------------------------------------------------

TL_INLINE realv tl_perlin2(coordv px, coordv py, uint seed, coord_t period);
TL_INLINE realv tl_perlin3(coordv px, coordv py, coordv pz, uint seed, coord_t period);
// The noise (the same bits as above) and its partial derivatives with respect to the
// lattice position, into d[0..1] (d[0..2]).
TL_INLINE realv tl_perlin2_d(coordv px, coordv py, uint seed, coord_t period, realv *d);
TL_INLINE realv tl_perlin3_d(coordv px, coordv py, coordv pz, uint seed, coord_t period,
                             realv *d);

// ---- private --------------------------------------------------------------------------------

// The gradients as coefficient tables indexed by g (2D: g = h >> 29, 3D: g = h >> 28): the
// noise's corner term is cx fx + cy fy (+ cz fz). Products by +-1 and 0 are exact and the
// select form below flips sqrt2 fx, so both forms give the same bits (up to the sign of a
// zero). The tables serve corners that every lane shares (lanes in one cell: a scalar load
// and two or three vector multiplies) and, where lanes permute (16 with AVX-512, 8 with AVX2),
// the per-lane gradients (one permute per coefficient instead of a chain of selects, which
// is faster; measured: docs/performance.md).
//   2D: g & 4 == 0: (+-1, +-1); g & 4: sqrt2 (+-1, 0) and sqrt2 (0, +-1); sign of the first
//       nonzero component from bit 0, of the second from bit 1. Entries 8-15 repeat 0-7 (a
//       vector permute reads 16).
//   3D: u = x (g < 8) or y; v = y (g < 4), x (g = 12, 14) or z; signs of u and v from bits 0
//       and 1 (Perlin's 12 cube-edge gradients, 4 of them twice).
#define _TL_R2 ((real_t)1.41421356237309504880)
#define _TL_TABLE __constant real_t __attribute__((aligned(16 * sizeof(real_t))))
_TL_TABLE _TL_G2X[16] = {1, -1, 1, -1, _TL_R2, -_TL_R2, 0, 0,
                         1, -1, 1, -1, _TL_R2, -_TL_R2, 0, 0};
_TL_TABLE _TL_G2Y[16] = {1, 1, -1, -1, 0, 0, _TL_R2, -_TL_R2,
                         1, 1, -1, -1, 0, 0, _TL_R2, -_TL_R2};
_TL_TABLE _TL_G3X[16] = {1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0, 1, 0, -1, 0};
_TL_TABLE _TL_G3Y[16] = {1, 1, -1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1};
_TL_TABLE _TL_G3Z[16] = {0, 0, 0, 0, 1, 1, -1, -1, 1, 1, -1, -1, 0, 1, 0, -1};

// One corner shared by every lane (hash h).
static inline realv _tl_grad2_1(uint h, realv fx, realv fy)
{
    const uint g = h >> 29;
    return _TL_G2X[g] * fx + _TL_G2Y[g] * fy;
}

static inline realv _tl_grad3_1(uint h, realv x, realv y, realv z)
{
    const uint g = h >> 28;
    return _TL_G3X[g] * x + _TL_G3Y[g] * y + _TL_G3Z[g] * z;
}

// table[i] per lane, where lanes permute (common/lattice.cl); otherwise the select forms.
// An 8-lane permute reads entries 0-7, all that 2D indices (g < 8) need; 3D indices (g < 16)
// take two such permutes and pick by bit 3 (_TL_LOOKUP16).
#ifdef TL_PERMUTE
#define _TL_LOOKUP(table, i) TL_PERMUTE(*(__constant realv *)(table), i)
#if TL_W == 16
#define _TL_LOOKUP16 _TL_LOOKUP
#else
#define _TL_LOOKUP16(table, i)                                                                 \
    TL_SELECT(_TL_LOOKUP(table, i), _TL_LOOKUP((table) + 8, i), ((i) & 8u) != 0u)
#endif
#endif

// v with its sign flipped where bit `bit` of h is set. Float values flip by XOR-ing that bit,
// moved to the sign position, into their bits: two instructions where a select takes three.
static inline realv _tl_flip(realv v, uintv h, uint bit)
{
#if TL_REAL_DOUBLE
    return TL_SELECT(v, -v, TL_RMASK(((h >> bit) & 1u) != 0u));
#else
    return TL_AS(float, TL_AS(uint, v) ^ ((h << (31u - bit)) & 0x80000000u));
#endif
}

// g = h >> 29: axis = g & 4 (bit 31), bit1 = g & 2 (bit 30), sign of a = g & 1 (bit 29).
static inline realv _tl_grad2(uintv h, realv fx, realv fy)
{
    uintv g = h >> 29;
#ifdef _TL_LOOKUP
    return _TL_LOOKUP(_TL_G2X, g) * fx + _TL_LOOKUP(_TL_G2Y, g) * fy;
#else
    rmaskv axis = TL_RMASK((g & 4u) != 0u);
    rmaskv bit1 = TL_RMASK((g & 2u) != 0u);
    realv a = TL_SELECT(fx, _TL_R2 * TL_SELECT(fx, fy, bit1), axis);
    realv b = TL_SELECT(fy, (realv)((real_t)0), axis);
    a = _tl_flip(a, h, 29u);
    b = TL_SELECT(b, -b, bit1);
    return a + b;
#endif
}

// g = h >> 28: the signs of u and v are g & 1 (bit 28) and g & 2 (bit 29).
static inline realv _tl_grad3(uintv h, realv x, realv y, realv z)
{
    uintv g = h >> 28;
#ifdef _TL_LOOKUP
    return _TL_LOOKUP16(_TL_G3X, g) * x + _TL_LOOKUP16(_TL_G3Y, g) * y +
           _TL_LOOKUP16(_TL_G3Z, g) * z;
#else
    realv u = TL_SELECT(y, x, TL_RMASK(g < 8u));
    realv v = TL_SELECT(TL_SELECT(z, x, TL_RMASK((g == 12u) | (g == 14u))), y,
                        TL_RMASK(g < 4u));
    return _tl_flip(u, h, 28u) + _tl_flip(v, h, 29u);
#endif
}

// ---- implementation -------------------------------------------------------------------------

TL_INLINE realv tl_perlin2(coordv px, coordv py, uint seed, coord_t period)
{
    const tl_axis_t x = tl_axis(px, period, TL_PX, 0u, 1);
    const tl_axis_t y = tl_axis(py, period, TL_PY, tl_hash_mix1(seed), 1);
    const realv gx = x.f - (real_t)1, gy = y.f - (real_t)1;
    realv d00, d10, d01, d11;
#ifdef TL_PERMUTE
    uintv hx, o;
#endif
    if (x.one_cell & y.one_cell) {
        d00 = _tl_grad2_1(tl_hash_rest1(x.s0 ^ y.s0), x.f, y.f);
        d10 = _tl_grad2_1(tl_hash_rest1(x.s1 ^ y.s0), gx, y.f);
        d01 = _tl_grad2_1(tl_hash_rest1(x.s0 ^ y.s1), x.f, gy);
        d11 = _tl_grad2_1(tl_hash_rest1(x.s1 ^ y.s1), gx, gy);
#ifdef TL_PERMUTE
    } else if (y.uniform && tl_axis_table(&x, period, TL_PX, 0u, &hx, &o)) {
        // a uniform y: each cell's corner is cx fx + t with t = cy fy the same in all lanes
        // of the cell, so both are tabulated per cell and permuted to the lanes
        const uintv o1 = o + 1u;
        const uintv g0 = tl_hash_restv(hx ^ y.s0) >> 29, g1 = tl_hash_restv(hx ^ y.s1) >> 29;
        const realv cx0 = _TL_LOOKUP(_TL_G2X, g0), t0 = _TL_LOOKUP(_TL_G2Y, g0) * y.f;
        const realv cx1 = _TL_LOOKUP(_TL_G2X, g1), t1 = _TL_LOOKUP(_TL_G2Y, g1) * gy;
        d00 = TL_PERMUTE(cx0, o) * x.f + TL_PERMUTE(t0, o);
        d10 = TL_PERMUTE(cx0, o1) * gx + TL_PERMUTE(t0, o1);
        d01 = TL_PERMUTE(cx1, o) * x.f + TL_PERMUTE(t1, o);
        d11 = TL_PERMUTE(cx1, o1) * gx + TL_PERMUTE(t1, o1);
#endif
    } else {
        d00 = _tl_grad2(tl_hash_restv(x.h0 ^ y.h0), x.f, y.f);
        d10 = _tl_grad2(tl_hash_restv(x.h1 ^ y.h0), gx, y.f);
        d01 = _tl_grad2(tl_hash_restv(x.h0 ^ y.h1), x.f, gy);
        d11 = _tl_grad2(tl_hash_restv(x.h1 ^ y.h1), gx, gy);
    }
    return tl_lerp(tl_lerp(d00, d10, x.w), tl_lerp(d01, d11, x.w), y.w);
}

// The 8 corners d[i + 2j + 4k] = G(i, j, k, corner offsets): fractions x.f, y.f, z.f at 0 and
// gx, gy, gz (f - 1) at 1.
#define _TL_CORNERS3(G)                                                                       \
    d[0] = G(0, 0, 0, x.f, y.f, z.f), d[1] = G(1, 0, 0, gx, y.f, z.f),                        \
    d[2] = G(0, 1, 0, x.f, gy, z.f), d[3] = G(1, 1, 0, gx, gy, z.f),                          \
    d[4] = G(0, 0, 1, x.f, y.f, gz), d[5] = G(1, 0, 1, gx, y.f, gz),                          \
    d[6] = G(0, 1, 1, x.f, gy, gz), d[7] = G(1, 1, 1, gx, gy, gz)

TL_INLINE realv tl_perlin3(coordv px, coordv py, coordv pz, uint seed, coord_t period)
{
    const tl_axis_t x = tl_axis(px, period, TL_PX, 0u, 1);
    const tl_axis_t y = tl_axis(py, period, TL_PY, 0u, 1);
    const tl_axis_t z = tl_axis(pz, period, TL_PZ, tl_hash_mix1(seed), 1);
    const realv gx = x.f - (real_t)1, gy = y.f - (real_t)1, gz = z.f - (real_t)1;
    realv d[8];  // corner (i, j, k) at d[i + 2j + 4k]
#ifdef TL_PERMUTE
    uintv hx, o;
#endif
    if (x.one_cell & y.one_cell & z.one_cell) {
#define _TL_G3(i, j, k, fx, fy, fz) _tl_grad3_1(tl_hash_rest1(x.s##i ^ y.s##j ^ z.s##k), fx, fy, fz)
        _TL_CORNERS3(_TL_G3);
#undef _TL_G3
#ifdef TL_PERMUTE
    } else if (y.uniform && z.uniform && tl_axis_table(&x, period, TL_PX, 0u, &hx, &o)) {
        // uniform y and z: per cell, cx and t = cy fy + cz fz (the same bits as the per-lane
        // sum: two of the three terms are nonzero), permuted to the lanes
        const uintv o1 = o + 1u;
        for (int jk = 0; jk < 4; ++jk) {
            const int j = jk & 1, k = jk >> 1;
            const uint hyz = (j ? y.s1 : y.s0) ^ (k ? z.s1 : z.s0);
            const uintv g = tl_hash_restv(hx ^ hyz) >> 28;
            const realv cx = _TL_LOOKUP16(_TL_G3X, g);
            const realv t = _TL_LOOKUP16(_TL_G3Y, g) * (j ? gy : y.f) +
                            _TL_LOOKUP16(_TL_G3Z, g) * (k ? gz : z.f);
            d[2 * jk] = TL_PERMUTE(cx, o) * x.f + TL_PERMUTE(t, o);
            d[2 * jk + 1] = TL_PERMUTE(cx, o1) * gx + TL_PERMUTE(t, o1);
        }
#endif
    } else {
#define _TL_G3(i, j, k, fx, fy, fz) _tl_grad3(tl_hash_restv(x.h##i ^ y.h##j ^ z.h##k), fx, fy, fz)
        _TL_CORNERS3(_TL_G3);
#undef _TL_G3
    }
    const realv lo = tl_lerp(tl_lerp(d[0], d[1], x.w), tl_lerp(d[2], d[3], x.w), y.w);
    const realv hi = tl_lerp(tl_lerp(d[4], d[5], x.w), tl_lerp(d[6], d[7], x.w), y.w);
    return tl_lerp(lo, hi, z.w) * (real_t)(1.0 / 1.0363539);
}
#undef _TL_CORNERS3

// ---- derivatives ------------------------------------------------------------------------------
// n = sum over corners c of W_c(f) (g_c . (f - c)), W_c the product of the axes' fades (w or
// 1 - w), so by the product rule
//   dn/df_a = sum_c W_c g_c[a] + w_a' * (the same blend over the other axes of the corner
//             differences along a),
// with w' = 30 f^2 (1 - f)^2 the quintic fade's derivative. The 2D noise takes each corner's
// gradient g_c as its two coefficients (_tl_grad2_coeffs) and its term as g_c[x] fx + g_c[y]
// fy, the same bits as _tl_grad2 (a product by +-1 or 0 is exact, and -(sqrt2 f) is
// (-sqrt2) f), with the value's one-cell path: lanes in one cell hash their corners once and
// read the coefficients from the tables (band-limited turbulence and ridged sums take the
// gradient in every octave they filter). The 3D noise takes the per-lane path.

static inline realv _tl_fade5_d(realv f)
{
    const realv g = f * ((real_t)1 - f);
    return (real_t)30 * g * g;
}

// The gradient (cx, cy) of corner hash h, g = h >> 29 as in _tl_grad2: (+-1, +-1) with the
// signs from bits 29 and 30 of h; sqrt2 (+-1, 0) or sqrt2 (0, +-1) (bit 30) with the sign
// from bit 29. Read from the tables by a permute where lanes permute (_TL_LOOKUP: AVX-512
// or AVX2): two instructions per corner where the select form takes about 18.
static inline void _tl_grad2_coeffs(uintv h, realv *cx, realv *cy)
{
#ifdef _TL_LOOKUP
    const uintv g = h >> 29;
    *cx = _TL_LOOKUP(_TL_G2X, g);
    *cy = _TL_LOOKUP(_TL_G2Y, g);
#else
    const rmaskv axis = TL_RMASK((h & 0x80000000u) != 0u), bit1 = TL_RMASK((h & 0x40000000u) != 0u);
    const realv one = (realv)((real_t)1), zero = (realv)((real_t)0), r2 = (realv)_TL_R2;
    const realv x = TL_SELECT(one, TL_SELECT(r2, zero, bit1), axis);
    const realv y = TL_SELECT(one, TL_SELECT(zero, r2, bit1), axis);
    *cx = _tl_flip(x, h, 29u);
    *cy = TL_SELECT(_tl_flip(y, h, 30u), _tl_flip(y, h, 29u), axis);
#endif
}

TL_INLINE realv tl_perlin2_d(coordv px, coordv py, uint seed, coord_t period, realv *d)
{
    const tl_axis_t x = tl_axis(px, period, TL_PX, 0u, 1);
    const tl_axis_t y = tl_axis(py, period, TL_PY, tl_hash_mix1(seed), 1);
    const realv gx = x.f - (real_t)1, gy = y.f - (real_t)1;
    realv cx[4], cy[4];  // corner (i, j) at [i + 2j]
    if (x.one_cell & y.one_cell) {
        const uint g[4] = {tl_hash_rest1(x.s0 ^ y.s0) >> 29, tl_hash_rest1(x.s1 ^ y.s0) >> 29,
                           tl_hash_rest1(x.s0 ^ y.s1) >> 29, tl_hash_rest1(x.s1 ^ y.s1) >> 29};
        for (int i = 0; i < 4; ++i) {
            cx[i] = (realv)(_TL_G2X[g[i]]);
            cy[i] = (realv)(_TL_G2Y[g[i]]);
        }
    } else {
        _tl_grad2_coeffs(tl_hash_restv(x.h0 ^ y.h0), &cx[0], &cy[0]);
        _tl_grad2_coeffs(tl_hash_restv(x.h1 ^ y.h0), &cx[1], &cy[1]);
        _tl_grad2_coeffs(tl_hash_restv(x.h0 ^ y.h1), &cx[2], &cy[2]);
        _tl_grad2_coeffs(tl_hash_restv(x.h1 ^ y.h1), &cx[3], &cy[3]);
    }
    // blended along x per row of corners first, each row's terms then dead (fewer live
    // vectors where the fused rows of a render evaluate several noises at once)
    const realv fx_d = _tl_fade5_d(x.f);
    const realv v00 = cx[0] * x.f + cy[0] * y.f, v10 = cx[1] * gx + cy[1] * y.f;
    const realv a0 = tl_lerp(v00, v10, x.w), ex0 = v10 - v00;
    const realv gx0 = tl_lerp(cx[0], cx[1], x.w), gy0 = tl_lerp(cy[0], cy[1], x.w);
    const realv v01 = cx[2] * x.f + cy[2] * gy, v11 = cx[3] * gx + cy[3] * gy;
    const realv a1 = tl_lerp(v01, v11, x.w), ex1 = v11 - v01;
    const realv gx1 = tl_lerp(cx[2], cx[3], x.w), gy1 = tl_lerp(cy[2], cy[3], x.w);
    d[0] = tl_lerp(gx0, gx1, y.w) + fx_d * tl_lerp(ex0, ex1, y.w);
    d[1] = tl_lerp(gy0, gy1, y.w) + _tl_fade5_d(y.f) * (a1 - a0);
    return tl_lerp(a0, a1, y.w);
}

// Trilinear blend of eight corner values v[i + 2j + 4k].
static inline realv _tl_blend3(const realv *v, realv wx, realv wy, realv wz)
{
    const realv lo = tl_lerp(tl_lerp(v[0], v[1], wx), tl_lerp(v[2], v[3], wx), wy);
    const realv hi = tl_lerp(tl_lerp(v[4], v[5], wx), tl_lerp(v[6], v[7], wx), wy);
    return tl_lerp(lo, hi, wz);
}

TL_INLINE realv tl_perlin3_d(coordv px, coordv py, coordv pz, uint seed, coord_t period,
                             realv *d)
{
    const tl_axis_t x = tl_axis(px, period, TL_PX, 0u, 1);
    const tl_axis_t y = tl_axis(py, period, TL_PY, 0u, 1);
    const tl_axis_t z = tl_axis(pz, period, TL_PZ, tl_hash_mix1(seed), 1);
    const realv zero = (realv)((real_t)0), one = (realv)((real_t)1);
    realv v[8], cx[8], cy[8], cz[8];
    for (int c = 0; c < 8; ++c) {
        const int i = c & 1, j = (c >> 1) & 1, k = c >> 2;
        const uintv h = tl_hash_restv((i ? x.h1 : x.h0) ^ (j ? y.h1 : y.h0) ^ (k ? z.h1 : z.h0));
        v[c] = _tl_grad3(h, i ? x.f - (real_t)1 : x.f, j ? y.f - (real_t)1 : y.f,
                         k ? z.f - (real_t)1 : z.f);
        cx[c] = _tl_grad3(h, one, zero, zero);
        cy[c] = _tl_grad3(h, zero, one, zero);
        cz[c] = _tl_grad3(h, zero, zero, one);
    }
    // differences along x (blended over y, z), along y (over x, z), along z (over x, y)
    const realv ax = tl_lerp(tl_lerp(v[1] - v[0], v[3] - v[2], y.w),
                             tl_lerp(v[5] - v[4], v[7] - v[6], y.w), z.w);
    const realv ay = tl_lerp(tl_lerp(v[2] - v[0], v[3] - v[1], x.w),
                             tl_lerp(v[6] - v[4], v[7] - v[5], x.w), z.w);
    const realv az = tl_lerp(tl_lerp(v[4] - v[0], v[5] - v[1], x.w),
                             tl_lerp(v[6] - v[2], v[7] - v[3], x.w), y.w);
    const real_t norm = (real_t)(1.0 / 1.0363539);
    d[0] = (_tl_blend3(cx, x.w, y.w, z.w) + _tl_fade5_d(x.f) * ax) * norm;
    d[1] = (_tl_blend3(cy, x.w, y.w, z.w) + _tl_fade5_d(y.f) * ay) * norm;
    d[2] = (_tl_blend3(cz, x.w, y.w, z.w) + _tl_fade5_d(z.f) * az) * norm;
    return _tl_blend3(v, x.w, y.w, z.w) * norm;
}
