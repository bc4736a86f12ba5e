// noise/gradient.cl -- improved Perlin gradient noise in 2D and 3D (digest section 3:
// "10x10 Gradient (Perlin)", and the "noise(5x, 5y)" of the formula panels).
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

// ---- private --------------------------------------------------------------------------------

// v with its sign flipped where bit `bit` of h is set. Float values flip by XOR-ing that bit,
// moved to the sign position, into their bits: two instructions where a select takes three.
inline realv _tl_flip(realv v, uintv h, uint bit)
{
#if TL_REAL_DOUBLE
    return TL_SELECT(v, -v, TL_RMASK(((h >> bit) & 1u) != 0u));
#else
    return TL_AS(float, TL_AS(uint, v) ^ ((h << (31u - bit)) & 0x80000000u));
#endif
}

// g = h >> 29: axis = g & 4 (bit 31), bit1 = g & 2 (bit 30), sign of a = g & 1 (bit 29).
inline realv _tl_grad2(uintv h, realv fx, realv fy)
{
    uintv g = h >> 29;
    rmaskv axis = TL_RMASK((g & 4u) != 0u);
    rmaskv bit1 = TL_RMASK((g & 2u) != 0u);
    realv a = TL_SELECT(fx, (real_t)1.41421356237309504880 * TL_SELECT(fx, fy, bit1), axis);
    realv b = TL_SELECT(fy, (realv)((real_t)0), axis);
    a = _tl_flip(a, h, 29u);
    b = TL_SELECT(b, -b, bit1);
    return a + b;
}

// g = h >> 28: the signs of u and v are g & 1 (bit 28) and g & 2 (bit 29).
inline realv _tl_grad3(uintv h, realv x, realv y, realv z)
{
    uintv g = h >> 28;
    realv u = TL_SELECT(y, x, TL_RMASK(g < 8u));
    realv v = TL_SELECT(TL_SELECT(z, x, TL_RMASK((g == 12u) | (g == 14u))), y,
                        TL_RMASK(g < 4u));
    return _tl_flip(u, h, 28u) + _tl_flip(v, h, 29u);
}

// ---- implementation -------------------------------------------------------------------------

TL_INLINE realv tl_perlin2(coordv px, coordv py, uint seed, coord_t period)
{
    uintv hx0, hx1, hy0, hy1;
    realv fx, fy, u, v;
    tl_axis(px, period, TL_PX, 0u, 1, &hx0, &hx1, &fx, &u);
    tl_axis(py, period, TL_PY, tl_hash_mix1(seed), 1, &hy0, &hy1, &fy, &v);
    realv gx = fx - (real_t)1, gy = fy - (real_t)1;
    realv d00 = _tl_grad2(tl_hash_restv(hx0 ^ hy0), fx, fy);
    realv d10 = _tl_grad2(tl_hash_restv(hx1 ^ hy0), gx, fy);
    realv d01 = _tl_grad2(tl_hash_restv(hx0 ^ hy1), fx, gy);
    realv d11 = _tl_grad2(tl_hash_restv(hx1 ^ hy1), gx, gy);
    return tl_lerp(tl_lerp(d00, d10, u), tl_lerp(d01, d11, u), v);
}

TL_INLINE realv tl_perlin3(coordv px, coordv py, coordv pz, uint seed, coord_t period)
{
    uintv hx0, hx1, hy0, hy1, hz0, hz1;
    realv fx, fy, fz, u, v, w;
    tl_axis(px, period, TL_PX, 0u, 1, &hx0, &hx1, &fx, &u);
    tl_axis(py, period, TL_PY, 0u, 1, &hy0, &hy1, &fy, &v);
    tl_axis(pz, period, TL_PZ, tl_hash_mix1(seed), 1, &hz0, &hz1, &fz, &w);
    realv gx = fx - (real_t)1, gy = fy - (real_t)1, gz = fz - (real_t)1;
#define _TL_G3(hx, hy, hz, x, y, z) _tl_grad3(tl_hash_restv((hx) ^ (hy) ^ (hz)), x, y, z)
    realv lo = tl_lerp(tl_lerp(_TL_G3(hx0, hy0, hz0, fx, fy, fz),
                               _TL_G3(hx1, hy0, hz0, gx, fy, fz), u),
                       tl_lerp(_TL_G3(hx0, hy1, hz0, fx, gy, fz),
                               _TL_G3(hx1, hy1, hz0, gx, gy, fz), u),
                       v);
    realv hi = tl_lerp(tl_lerp(_TL_G3(hx0, hy0, hz1, fx, fy, gz),
                               _TL_G3(hx1, hy0, hz1, gx, fy, gz), u),
                       tl_lerp(_TL_G3(hx0, hy1, hz1, fx, gy, gz),
                               _TL_G3(hx1, hy1, hz1, gx, gy, gz), u),
                       v);
#undef _TL_G3
    return tl_lerp(lo, hi, w) * (real_t)(1.0 / 1.0363539);
}
