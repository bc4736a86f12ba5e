// common/lattice.cl -- split lattice positions into integer cells and fractions.
//
// docs/noise_spec.md section 3: untiled positions clamped to +-L (L = 2^51 - 1, far beyond
// the promised 1e9), cell = floor(p) modulo 2^32 (or modulo the tile period P), f = p -
// floor(p) in [0, 1].
//
// Precision (a tested promise: noise far from the origin is as accurate as near it): the split
// happens in coord_t (double on fp64 devices) and only the fraction is rounded to real_t, so a
// lattice position of 1e9 keeps as many fraction bits as one near the origin.
//
// Speed: PoCL's floor() and fabs() are out-of-line library calls that run at a fraction of the
// vector rate. Where the compiler has clang's __builtin_elementwise_floor (PoCL's does), the
// split is floor(p) in one vector instruction, f = p - floor(p) (exact), cell = the low 32
// bits of floor(p). Otherwise double coordinates round by the magic number M = 1.5 2^52: for
// |p| <= L, s = p + M lies in [2^52, 2^53), where doubles are spaced 1 and the mantissa bits
// hold 2^51 + round(p), so bits(s) - bits(M) is r = round(p) as an int64 (taken from the bits
// because relaxed math would fold s - M back to p), d = p - r is exact, and where r > p,
// floor is r - 1 and f = d + 1. Both give fl64(p - floor(p)) and the same cell, bit for bit;
// a NaN position gives a NaN fraction and cell 0. Float coordinates (devices without fp64)
// take a truncation: i = trunc(p), d = p - i exact, negative d means floor = i - 1 and f =
// d + 1. The cell wraps modulo 2^32: the untiled lattice has period 2^32. Tiled positions
// are first reduced to (-P, P) by an exact p - P trunc(p / P) (|p| < 2^53), then the cells
// are wrapped in integer arithmetic.
//
// Axes (tl_axis): on a render's grid, y is the same in all TL_W lanes of a work-item, and so
// is a numeric z. Where the compiler can prove that, the axis is split, hashed and faded once,
// in scalar code, by twins of the vector functions that perform the same operations (so the
// same bits): 20-40 vector instructions off every 2D (3D) noise evaluation. Other axes are
// split per lane and flagged when all lanes share one cell, as neighbouring pixels do when a
// noise's cells span many pixels: a noise then hashes its corners once, not per lane.

#include "common/hash.cl"
#include "common/interp.cl"

// 2^51 - 1: p + M then keeps the exponent of M, 2^52 (its bits minus M's are round(p))
#define _TL_SPLIT_LIMIT 0x1.ffffffffffffcp50

// Floor split of p (|p| <= 2^51 - 1, or NaN): cell (as a wrapping uint) and fraction.
#if defined(__has_builtin)
#if __has_builtin(__builtin_elementwise_floor)
#define _TL_HAS_FLOOR 1
#endif
#if __has_builtin(__builtin_floor)
#define _TL_FLOOR1(x) __builtin_floor(x)  // inline, where PoCL's floor() is a library call
#define _TL_FLOORF1(x) __builtin_floorf(x)
#endif
#endif
#ifndef _TL_FLOOR1
#define _TL_FLOOR1(x) floor(x)
#define _TL_FLOORF1(x) floor(x)
#endif

#if TL_COORD_DOUBLE && _TL_HAS_FLOOR
TL_INLINE void _tl_split(coordv p, uintv *cell, realv *f)
{
    const coordv fl = __builtin_elementwise_floor(p);
    *f = TL_REAL(p - fl);
#if TL_SCALAR_INT64_DOUBLE
    // fl mod 2^32 in double, m = fl - 2^32 floor(fl 2^-32) in [0, 2^32): every step is exact
    // for |fl| <= 2^51 (integers below 2^53, scaling by powers of 2), and m - 2^31 fits an
    // int, which AVX2 converts in one instruction; xor 2^31 adds it back modulo 2^32
    const coordv m = fl - (coord_t)0x1p32 * __builtin_elementwise_floor(fl * (coord_t)0x1p-32);
    const uintv low = TL_AS(uint, TL_CONVERT(int, m - (coord_t)0x1p31)) ^ 0x80000000u;
#else
    const uintv low = TL_CONVERT(uint, TL_CONVERT(long, fl));
#endif
    *cell = TL_SELECT(low, (uintv)0u, TL_CONVERT(int, p != p));  // NaN: cell 0
}
#elif TL_COORD_DOUBLE
TL_INLINE void _tl_split(coordv p, uintv *cell, realv *f)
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
TL_INLINE void _tl_split(coordv p, uintv *cell, realv *f)
{
    longv i = TL_CONVERT_SAT(long, p);
    realv d = TL_REAL(p - TL_COORD(i));
    intv neg = d < (real_t)0;  // float coordinates: real_t is float too
    *cell = TL_SELECT(TL_CONVERT(uint, i), TL_CONVERT(uint, i) - 1u, neg);
    *f = TL_SELECT(d, d + (real_t)1, TL_RMASK(neg));
}
#endif

// Positions clamped to +-(2^51 - 1) (NaN passes), then split.
TL_INLINE void _tl_split_clamped(coordv p, uintv *cell, realv *f)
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
static inline coordv tl_floor_coord(coordv p)
{
    coordv t = TL_COORD(TL_CONVERT_SAT(long, p));
    return TL_SELECT(t, t - (coord_t)1, t > p);
}

// Tiled: cell of p modulo period (an integer in [1, 2^31]) in [0, period).
//
// Where every lane is finite and below 2^52 in magnitude (the lattice positions renders
// make), the cell is floor(p) - period floor(floor(p) / period) in double, the quotient by a
// multiply with the reciprocal, which may be one off, corrected by a period either way;
// the integers are exact in double and the cell fits an int, which AVX2 converts in one
// instruction (double to long it cannot). The same cell and fraction p - floor(p) as the
// general path below, which is 3.5 times slower on AVX2 (a vector divide and saturating
// double-to-long conversions, done lane by lane).
TL_INLINE void _tl_split_tiled(coordv p, coord_t period, uintv *cell, realv *f)
{
#if TL_COORD_DOUBLE && _TL_HAS_FLOOR && defined(__has_builtin)
#if __has_builtin(__builtin_reduce_and) || TL_W == 1
    const coordv magnitude = TL_AS(double, TL_AS(ulong, p) & 0x7FFFFFFFFFFFFFFFul);
#if TL_W == 1
    const int small = magnitude < (coord_t)0x1p52;
#else
    const int small = __builtin_reduce_and(magnitude < (coord_t)0x1p52) != 0;
#endif
    if (small) {
        const coordv fl = __builtin_elementwise_floor(p);
        const coord_t inverse = (coord_t)1 / period;
        coordv c = fl - period * __builtin_elementwise_floor(fl * inverse);
        c = TL_SELECT(c, c - period, c >= period);
        c = TL_SELECT(c, c + period, c < (coord_t)0);
        *f = TL_REAL(p - fl);
        *cell = TL_AS(uint, TL_CONVERT(int, c));
        return;
    }
#endif
#endif
    coordv q = TL_COORD(TL_CONVERT_SAT(long, p / period));
    // clamped: beyond the supported |p| < 2^53 the quotient may saturate, and the reduced
    // position must still split to a fraction in [0, 1)
    _tl_split_clamped(p - period * q, cell, f);
    // the reduced position lies in (-period, period): negative cells move up one period
    uint per = (uint)period;
    *cell = TL_SELECT(*cell, *cell + per, TL_AS(int, *cell) < 0);
}

static inline uintv _tl_next(uintv cell, coord_t period)
{
    uintv next = cell + 1u;
    return period > (coord_t)0 ? TL_SELECT(next, (uintv)0u, next == (uint)period) : next;
}

// Cells cell and cell+1 of p (wrapped when period > 0) and the fraction.
TL_INLINE void tl_lattice2(coordv p, coord_t period, uintv *c0, uintv *c1, realv *f)
{
    if (period > (coord_t)0)
        _tl_split_tiled(p, period, c0, f);
    else
        _tl_split_clamped(p, c0, f);
    *c1 = _tl_next(*c0, period);
}

// Cells cell-1 .. cell+2 of p (wrapped when period > 0) and the fraction, for 4-tap kernels.
static inline void tl_lattice4(coordv p, coord_t period, uintv *cm, uintv *c0, uintv *c1, uintv *c2,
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

// The terms of cells c0 and c0 + 1 (wrapped when tiled) of p; also c0 itself.
TL_INLINE void tl_lattice2h(coordv p, coord_t period, uint prime, uintv *c0, uintv *h0,
                            uintv *h1, realv *f)
{
    uintv c1;
    tl_lattice2(p, period, c0, &c1, f);
    *h0 = *c0 * prime;
    *h1 = period > (coord_t)0 ? c1 * prime : *h0 + prime;
}

static inline void tl_lattice4h(coordv p, coord_t period, uint prime, uintv *hm, uintv *h0, uintv *h1,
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

// ---- one axis of a noise ----------------------------------------------------------------------

#if TL_W == 1
#define _TL_LANE0(v) (v)
#else
#define _TL_LANE0(v) ((v).s0)
#endif

// 1 when every lane of the bits d is 0 (an OR tree over halves: any() would be an out-of-line
// library call).
#if TL_W > 1
#define _TL_DEFINE_NONE(name, type)                                                           \
    static inline int name(TL_V(type) d)                                                             \
    {                                                                                         \
        _TL_NONE_TREE(type)                                                                   \
        return (d2.s0 | d2.s1) == 0;                                                          \
    }
#if TL_W == 16
#define _TL_NONE_TREE(t)                                                                      \
    const t##8 d8 = d.lo | d.hi;                                                              \
    const t##4 d4 = d8.lo | d8.hi;                                                            \
    const t##2 d2 = d4.lo | d4.hi;
#elif TL_W == 8
#define _TL_NONE_TREE(t)                                                                      \
    const t##4 d4 = d.lo | d.hi;                                                              \
    const t##2 d2 = d4.lo | d4.hi;
#elif TL_W == 4
#define _TL_NONE_TREE(t) const t##2 d2 = d.lo | d.hi;
#else
#define _TL_NONE_TREE(t) const t##2 d2 = d;
#endif
_TL_DEFINE_NONE(_tl_none32, uint)
_TL_DEFINE_NONE(_tl_none64, ulong)
#endif

// 1 when the compiler proves that every lane of p has lane 0's bits (a splat: the grid's y):
// the test folds to a constant there, and elsewhere the code for uniform lanes is left out
// (lanes that happen to be equal take the one-cell path, with the same bits). Without
// __builtin_constant_p, never. Its argument must be a variable: on an expression with a call
// clang answers 0 before inlining.
static inline int _tl_known_uniform(coordv p)
{
#if TL_W == 1
    return 1;
#elif defined(__has_builtin) && __has_builtin(__builtin_constant_p)
#if TL_COORD_DOUBLE
    const int uniform = _tl_none64(TL_AS(ulong, p) ^ as_ulong(_TL_LANE0(p)));
#else
    const int uniform = _tl_none32(TL_AS(uint, p) ^ as_uint(_TL_LANE0(p)));
#endif
    return __builtin_constant_p(uniform) && uniform;
#else
    return 0;
#endif
}

// 1 when every lane of h has lane 0's value: a compare into a mask register and one test of
// it where the compiler has __builtin_reduce_and (an OR tree of the lanes made fractals
// slower; measured: docs/performance.md).
static inline int tl_lanes_equal(uintv h)
{
#if TL_W == 1
    return 1;
#elif defined(__has_builtin) && __has_builtin(__builtin_reduce_and)
    return __builtin_reduce_and(h == (uintv)(_TL_LANE0(h))) != 0;
#else
    return _tl_none32(h ^ _TL_LANE0(h));
#endif
}

// The scalar twin of _tl_split_clamped, for uniform axes. Any exact floor gives its bits: the
// vector splits all return fl(p - floor(p)) and the low 32 bits of floor(p), with the same
// clamping, and NaN gives cell 0 and a NaN fraction.
static inline void _tl_split_clamped1(coord_t p, uint *cell, real_t *f)
{
#if TL_COORD_DOUBLE
    p = p > (coord_t)_TL_SPLIT_LIMIT ? (coord_t)_TL_SPLIT_LIMIT : p;
    p = p < (coord_t)(-_TL_SPLIT_LIMIT) ? (coord_t)(-_TL_SPLIT_LIMIT) : p;
    const coord_t fl = _TL_FLOOR1(p);
    *f = (real_t)(p - fl);
    *cell = p != p ? 0u : (uint)(long)fl;
#else
    const int high = p >= 0x1p51f, low = p <= -0x1p51f;
    const coord_t q = high || low ? 0.0f : p;
    const coord_t fl = _TL_FLOORF1(q);
    *f = q - fl;
    *cell = high ? 0xFFFFFFFFu : low ? 1u : q != q ? 0u : (uint)(long)fl;
#endif
}

// One axis of a lattice position for the noises (tl_axis).
//   h0, h1    the hash terms of the cells either side of p: cell * prime ^ salt through mix's
//             first step (common/hash.cl), per lane
//   f, w      the fraction in [0, 1] and its weight: Perlin's quintic fade when fade is 1,
//             else f (a compile-time constant)
//   one_cell  1 when every lane lies in one cell; then s0 and s1 are h0 and h1 as scalars, and
//             a noise can hash its corners once instead of per lane
//   uniform   1 where the compiler proved every lane equal (a compile-time constant)
//   cell      each lane's cell
typedef struct {
    uintv h0, h1;
    realv f, w;
    uint s0, s1;
    int one_cell, uniform;
    uintv cell;
} tl_axis_t;

// An untiled p known to be uniform takes the scalar twins; otherwise every lane is split. The
// one-cell test needs no second comparison: h1 is a function of h0 (the next cell, wrapped
// when tiled).
TL_INLINE tl_axis_t tl_axis(coordv p, coord_t period, uint prime, uint salt, int fade)
{
    tl_axis_t a;
    if (period <= (coord_t)0 && _tl_known_uniform(p)) {
        uint cell;
        real_t f1;
        _tl_split_clamped1(_TL_LANE0(p), &cell, &f1);
        const uint h = cell * prime;
        a.s0 = tl_hash_fold1(h ^ salt);
        a.s1 = tl_hash_fold1((h + prime) ^ salt);
        a.h0 = (uintv)(a.s0);
        a.h1 = (uintv)(a.s1);
        a.f = (realv)(f1);
        a.w = (realv)(fade ? tl_fade5_1(f1) : f1);
        a.one_cell = a.uniform = 1;
        a.cell = (uintv)(cell);
        return a;
    }
    uintv h0, h1;
    tl_lattice2h(p, period, prime, &a.cell, &h0, &h1, &a.f);
    a.h0 = tl_hash_foldv(h0 ^ salt);
    a.h1 = tl_hash_foldv(h1 ^ salt);
    a.uniform = 0;
    a.w = fade ? tl_fade5(a.f) : a.f;
    a.s0 = _TL_LANE0(a.h0);
    a.s1 = _TL_LANE0(a.h1);
    a.one_cell = tl_lanes_equal(a.h0);
    return a;
}

// ---- a table of cells ------------------------------------------------------------------------
// Lanes of an untiled axis that span at most TL_W - 1 cells, from lane 0's cell c
// (neighbouring pixels of a noise whose cells are wider than a pixel) need the hash terms of
// cells c .. c + TL_W - 1 only: one vector of them, terms[m] = fold((c + m) prime ^ salt),
// that each lane indexes by its offset o = cell - c (o and o + 1 <= TL_W - 1). A noise then
// hashes its corners once per cell (a vector over cells) and gives each lane its own by a
// permute (TL_PERMUTE: AVX-512's vpermps over 16 float lanes, or AVX2's over 8). Returns 1
// when every lane's o <= TL_W - 2.
#if !TL_REAL_DOUBLE && defined(__has_builtin)
#if __has_builtin(__builtin_reduce_and)
#if TL_W == 16 && defined(__AVX512F__) && __has_builtin(__builtin_ia32_permvarsf512)
#define TL_PERMUTE(v, i) __builtin_ia32_permvarsf512(v, TL_AS(int, i))
#elif TL_W == 8 && defined(__AVX2__) && __has_builtin(__builtin_ia32_permvarsf256)
#define TL_PERMUTE(v, i) __builtin_ia32_permvarsf256(v, TL_AS(int, i))
#endif
#endif
#endif

#ifdef TL_PERMUTE
static inline int tl_axis_table(const tl_axis_t *a, coord_t period, uint prime, uint salt,
                         uintv *terms, uintv *o)
{
    const uint c = _TL_LANE0(a->cell);
    *o = a->cell - c;
    *terms = tl_hash_foldv(((uintv)(c) + TL_CONVERT(uint, TL_IOTA)) * prime ^ salt);
    return period <= (coord_t)0 && __builtin_reduce_and(*o <= (uint)(TL_W - 2)) != 0;
}
#endif
