// common/lattice.cl -- split lattice positions into integer cells and fractions.
//
// docs/noise_spec.md section 3: cell = floor(p) (modulo 2^32, or modulo the tile period P),
// f = p - floor(p) in [0, 1). The split happens in coord_t (double on fp64 devices) and only
// the fraction is rounded to real_t, so a lattice position of 1e9 keeps as many fraction bits
// as one near the origin (DESIGN decision 3). floor(p) goes to a cell index via a saturating
// long conversion (never an out-of-range float-to-int cast, which is undefined) and then to
// uint, which wraps modulo 2^32 as C99 integer conversions do: the untiled lattice has period
// 2^32 cells. Tiled cells are reduced modulo P in exact integer-valued coord_t arithmetic.

#include "common/types.cl"

// v mod P in [0, P) for integer-valued v (exact while |v| < 2^53 in double).
inline coordv _tl_wrap(coordv v, coord_t period)
{
    coordv w = v - period * floor(v / period);
    w = TL_SELECT(w, w + period, w < (coord_t)0);
    return TL_SELECT(w, w - period, w >= period);
}

inline uintv _tl_cell(coordv integral)
{
    return TL_CONVERT(uint, TL_CONVERT_SAT(long, integral));
}

// Cells cell and cell+1 of p (wrapped when period > 0) and the fraction.
inline void tl_lattice2(coordv p, coord_t period, uintv *c0, uintv *c1, realv *f)
{
    coordv fl = floor(p);
    *f = TL_REAL(p - fl);
    if (period > (coord_t)0) {
        fl = _tl_wrap(fl, period);
        *c0 = _tl_cell(fl);
        *c1 = _tl_cell(_tl_wrap(fl + (coord_t)1, period));
    } else {
        *c0 = _tl_cell(fl);
        *c1 = *c0 + 1u;
    }
}

// Cells cell-1 .. cell+2 of p (wrapped when period > 0) and the fraction, for 4-tap kernels.
inline void tl_lattice4(coordv p, coord_t period, uintv *cm, uintv *c0, uintv *c1, uintv *c2,
                        realv *f)
{
    coordv fl = floor(p);
    *f = TL_REAL(p - fl);
    if (period > (coord_t)0) {
        fl = _tl_wrap(fl, period);
        *cm = _tl_cell(_tl_wrap(fl - (coord_t)1, period));
        *c0 = _tl_cell(fl);
        *c1 = _tl_cell(_tl_wrap(fl + (coord_t)1, period));
        *c2 = _tl_cell(_tl_wrap(fl + (coord_t)2, period));
    } else {
        *c0 = _tl_cell(fl);
        *cm = *c0 - 1u;
        *c1 = *c0 + 1u;
        *c2 = *c0 + 2u;
    }
}
