// common/lattice.cl -- split lattice positions into integer cells and fractions.
//
// docs/noise_spec.md section 3: untiled positions clamped to +-L (L = 2^51 - 1, far beyond
// the promised 1e9), cell = floor(p) modulo 2^32 (or modulo the tile period P), f = p -
// floor(p) in [0, 1].
//
// Precision (DESIGN decision 3): the split happens in coord_t (double on fp64 devices) and
// only the fraction is rounded to real_t, so a lattice position of 1e9 keeps as many fraction
// bits as one near the origin.
//
// Speed: PoCL's double floor() and fabs() are out-of-line library calls that run at a
// fraction of the vector rate. With double coordinates the split rounds by the magic number
// M = 1.5 2^52: for |p| <= L, s = p + M lies in [2^52, 2^53), where doubles are spaced 1 and
// the mantissa bits hold 2^51 + round(p), so bits(s) - bits(M) is r = round(p) as an int64
// (taken from the bits because relaxed math would fold s - M back to p), d = p - r is exact,
// and where r > p, floor is r - 1 and f = d + 1. A few vector instructions, no int64
// saturation: fBm-8 ran 12-17% faster than with the saturating truncation this replaced (2D
// Perlin 0-5%; A/B in one process on PoCL, identical output). A NaN position gives a NaN
// fraction. Float coordinates (devices without fp64) take a truncation: i = trunc(p), d = p -
// i exact, negative d means floor = i - 1 and f = d + 1. The cell wraps modulo 2^32: the
// untiled lattice has period 2^32. Tiled positions are first reduced to (-P, P) by an exact
// p - P trunc(p / P) (|p| < 2^53), then the cells are wrapped in integer arithmetic.

#include "common/hash.cl"

// 2^51 - 1: p + M then keeps the exponent of M, 2^52 (its bits minus M's are round(p))
#define _TL_SPLIT_LIMIT 0x1.ffffffffffffcp50

// Floor split of p (|p| <= 2^51 - 1, or NaN): cell (as a wrapping uint) and fraction.
#if TL_COORD_DOUBLE
inline void _tl_split(coordv p, uintv *cell, realv *f)
{
    const coord_t magic = 0x1.8p52;
    // r from the bits, not as s - M, which relaxed math would fold back to p
    longv rounded = TL_AS(long, p + magic) - (long)0x4338000000000000l;
    coordv r = TL_COORD(rounded);
    const longv up = r > p;  // rounded up: floor is r - 1 (-1 per lane, 1 for a scalar)
    coordv d = p - r;
    d = TL_SELECT(d, d + (coord_t)1, up);
    uintv low = TL_CONVERT(uint, rounded);
    *cell = TL_SELECT(low, low - 1u, TL_CONVERT(int, up));
    *f = TL_REAL(d);
}
#else
inline void _tl_split(coordv p, uintv *cell, realv *f)
{
    longv i = TL_CONVERT_SAT(long, p);
    realv d = TL_REAL(p - TL_COORD(i));
    intv neg = d < (real_t)0;  // float coordinates: real_t is float too
    *cell = TL_SELECT(TL_CONVERT(uint, i), TL_CONVERT(uint, i) - 1u, neg);
    *f = TL_SELECT(d, d + (real_t)1, TL_RMASK(neg));
}
#endif

// Positions clamped to +-(2^51 - 1) (NaN passes), then split.
inline void _tl_split_clamped(coordv p, uintv *cell, realv *f)
{
#if TL_COORD_DOUBLE
    p = TL_SELECT(p, (coordv)_TL_SPLIT_LIMIT, p > (coord_t)_TL_SPLIT_LIMIT);
    p = TL_SELECT(p, (coordv)(-_TL_SPLIT_LIMIT), p < (coord_t)(-_TL_SPLIT_LIMIT));
    _tl_split(p, cell, f);
#else
    // 2^51 - 1 is no float: lanes beyond 2^51 (floats have nothing between 2^51 - 1 and 2^51)
    // take the limit's cell, (2^51 - 1) mod 2^32 = 0xFFFFFFFF, or (1 - 2^51) mod 2^32 = 1
    intv high = p >= 0x1p51f, low = p <= -0x1p51f;
    _tl_split(TL_SELECT(p, (coordv)0.0f, high | low), cell, f);
    *cell = TL_SELECT(*cell, (uintv)0xFFFFFFFFu, high);
    *cell = TL_SELECT(*cell, (uintv)1u, low);
#endif
}

// floor(p) in coordinate precision (exact while |p| < 2^63).
inline coordv tl_floor_coord(coordv p)
{
    coordv t = TL_COORD(TL_CONVERT_SAT(long, p));
    return TL_SELECT(t, t - (coord_t)1, t > p);
}

// Tiled: cell of p modulo period (an integer in [1, 2^31]) in [0, period).
inline void _tl_split_tiled(coordv p, coord_t period, uintv *cell, realv *f)
{
    coordv q = TL_COORD(TL_CONVERT_SAT(long, p / period));
    // clamped: beyond the supported |p| < 2^53 the quotient may saturate, and the reduced
    // position must still split to a fraction in [0, 1)
    _tl_split_clamped(p - period * q, cell, f);
    // the reduced position lies in (-period, period): negative cells move up one period
    uint per = (uint)period;
    *cell = TL_SELECT(*cell, *cell + per, TL_AS(int, *cell) < 0);
}

inline uintv _tl_next(uintv cell, coord_t period)
{
    uintv next = cell + 1u;
    return period > (coord_t)0 ? TL_SELECT(next, (uintv)0u, next == (uint)period) : next;
}

// Cells cell and cell+1 of p (wrapped when period > 0) and the fraction.
inline void tl_lattice2(coordv p, coord_t period, uintv *c0, uintv *c1, realv *f)
{
    if (period > (coord_t)0)
        _tl_split_tiled(p, period, c0, f);
    else
        _tl_split_clamped(p, c0, f);
    *c1 = _tl_next(*c0, period);
}

// Cells cell-1 .. cell+2 of p (wrapped when period > 0) and the fraction, for 4-tap kernels.
inline void tl_lattice4(coordv p, coord_t period, uintv *cm, uintv *c0, uintv *c1, uintv *c2,
                        realv *f)
{
    tl_lattice2(p, period, c0, c1, f);
    *c2 = _tl_next(*c1, period);
    *cm = *c0 - 1u;
    if (period > (coord_t)0)
        *cm = TL_SELECT(*cm, (uintv)((uint)period - 1u), *c0 == 0u);
}

// ---- cells as hash terms ---------------------------------------------------------------------
// The hashes take cell * prime (mod 2^32). Untiled, (cell + k) * prime = cell * prime + k prime,
// so neighbours cost an add instead of a multiply (vector integer multiplies are the slowest
// instructions in these kernels); tiled cells wrap, so they are multiplied.

inline void tl_lattice2h(coordv p, coord_t period, uint prime, uintv *h0, uintv *h1, realv *f)
{
    uintv c0, c1;
    tl_lattice2(p, period, &c0, &c1, f);
    *h0 = c0 * prime;
    *h1 = period > (coord_t)0 ? c1 * prime : *h0 + prime;
}

inline void tl_lattice4h(coordv p, coord_t period, uint prime, uintv *hm, uintv *h0, uintv *h1,
                         uintv *h2, realv *f)
{
    uintv cm, c0, c1, c2;
    tl_lattice4(p, period, &cm, &c0, &c1, &c2, f);
    *h0 = c0 * prime;
    if (period > (coord_t)0) {
        *hm = cm * prime;
        *h1 = c1 * prime;
        *h2 = c2 * prime;
    } else {
        *hm = *h0 - prime;
        *h1 = *h0 + prime;
        *h2 = *h1 + prime;
    }
}

// The corner hash terms of a 2D (3D) lattice position and its fractions, mix(seed) folded
// into the last axis' terms, so a corner's hash2 (hash3) is mix(hx ^ hy (^ hz)) (spec 2).
inline void tl_corner_terms2(coordv px, coordv py, uint seed, coord_t period, uintv *hx0,
                             uintv *hx1, uintv *hy0, uintv *hy1, realv *fx, realv *fy)
{
    tl_lattice2h(px, period, TL_PX, hx0, hx1, fx);
    tl_lattice2h(py, period, TL_PY, hy0, hy1, fy);
    uint s = tl_hash_mix1(seed);
    *hy0 ^= s;
    *hy1 ^= s;
}

inline void tl_corner_terms3(coordv px, coordv py, coordv pz, uint seed, coord_t period,
                             uintv *hx0, uintv *hx1, uintv *hy0, uintv *hy1, uintv *hz0,
                             uintv *hz1, realv *fx, realv *fy, realv *fz)
{
    tl_lattice2h(px, period, TL_PX, hx0, hx1, fx);
    tl_lattice2h(py, period, TL_PY, hy0, hy1, fy);
    tl_lattice2h(pz, period, TL_PZ, hz0, hz1, fz);
    uint s = tl_hash_mix1(seed);
    *hz0 ^= s;
    *hz1 ^= s;
}
