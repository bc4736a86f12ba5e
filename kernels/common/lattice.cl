// common/lattice.cl -- split lattice positions into integer cells and fractions.
//
// docs/noise_spec.md section 3: cell = floor(p) (saturated to int64, then modulo 2^32, or
// modulo the tile period P), f = p - floor(p) in [0, 1].
//
// Precision (DESIGN decision 3): the split happens in coord_t (double on fp64 devices) and
// only the fraction is rounded to real_t, so a lattice position of 1e9 keeps as many fraction
// bits as one near the origin.
//
// Speed: PoCL's double floor() and fabs() are out-of-line library calls that run at a
// fraction of the vector rate, so floor is built from a saturating truncation (one vector
// instruction): i = trunc(p), d = p - i is exact in coord_t (the fractional bits of p),
// rounded once to real_t; a negative d means floor = i - 1 and f = d + 1. Saturation (never
// an out-of-range float-to-int cast, which is undefined) pins |p| >= 2^63 to the int64 limits,
// where the difference exceeds 1 and the fraction is 0 (p is an integer there). The cell
// wraps modulo 2^32 by the C99 long-to-uint conversion: the untiled lattice has period 2^32.
// Tiled positions are first reduced to (-P, P) by an exact p - P trunc(p / P) (|p| < 2^53),
// then the cells are wrapped in integer arithmetic.

#include "common/hash.cl"

#if TL_REAL_DOUBLE
#define _TL_IMASK(m) TL_CONVERT(int, m)
#else
#define _TL_IMASK(m) (m)
#endif

// floor split of p: cell (as a wrapping uint) and fraction.
inline void _tl_split(coordv p, uintv *cell, realv *f)
{
    longv i = TL_CONVERT_SAT(long, p);
    realv d = TL_REAL(p - TL_COORD(i));
    intv huge = _TL_IMASK(d > (real_t)1 || d < (real_t)-1);
    intv neg = _TL_IMASK(d < (real_t)0) & ~huge;
    *cell = TL_SELECT(TL_CONVERT(uint, i), TL_CONVERT(uint, i) - 1u, neg);
    d = TL_SELECT(d, d + (real_t)1, TL_RMASK(neg));
    *f = TL_SELECT(d, (realv)((real_t)0), TL_RMASK(huge));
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
    _tl_split(p - period * q, cell, f);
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
        _tl_split(p, c0, f);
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
