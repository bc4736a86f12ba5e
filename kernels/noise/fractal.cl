// noise/fractal.cl -- fractal sums of a base noise: the octave loop's state and each sum's
// step (the lecture notes' multi-octave, inflected and ridged panels, docs/lectures.md
// "Noise"; exact definition in docs/noise_spec.md section 7; the ridged weighting is
// Musgrave's ridged multifractal, "Texturing and Modeling: A Procedural Approach", ch. 16).
//
//   n_k = base(p * freq_k + o_k; seed_k, period_k),  freq_k = lacunarity^k, amp_k = gain^k
//   fbm        = sum amp_k n_k / sum amp_k
//   turbulence = sum amp_k |n_k| / sum amp_k
//   ridged:      s_k = 1 - |n_k|, r_0 = s_0, r_k = s_k clamp(2 r_{k-1}, 0, 1),
//                sum amp_k r_k / sum amp_k
// Octave 0 uses the base's own seed and no offset, so octaves = 1 is the base itself. Later
// octaves get a decorrelated seed and a fractional lattice offset: without the offset every
// octave of a gradient noise is 0 at the same integer points (e.g. the origin).
//
// texlib/generators/fractal.py glues these around the base noise's call, once per fused row:
//   tl_octave_t o = tl_octave_first(seed, period);
//   realv acc = 0, prev = 1;
//   for (; o.k < octaves; tl_octave_next(&o, seed, gain, lacunarity, TILED)) {
//       const realv n = base(p * o.freq + o.ox, ..., o.seed, o.period);
//       tl_fbm_step(&acc, n, o.amp);   // or turbulence, or ridged (with &prev, o.k)
//   }
//   result = acc / o.norm;
// The octave count is a kernel argument (changing it never rebuilds). TILED is a literal:
// untiled, the period stays the literal 0 and the noises' tiled branches fold away.

#include "common/hash.cl"

TL_INLINE uint tl_octave_seed(uint seed, int k)
{
    return k == 0 ? seed : tl_hash_mix1(seed ^ ((uint)k * 0x9E3779B9u));
}

TL_INLINE void tl_octave_offset(uint octave_seed, int k, coord_t *ox, coord_t *oy, coord_t *oz)
{
    if (k == 0) {
        *ox = *oy = *oz = (coord_t)0;
        return;
    }
    uint q = tl_hash_mix1(octave_seed ^ 0x68E31DA4u);
    *ox = (coord_t)(q & 0xFFFFu) * (coord_t)0x1p-16;
    *oy = (coord_t)(q >> 16) * (coord_t)0x1p-16;
    *oz = (coord_t)(tl_hash_mix1(q) & 0xFFFFu) * (coord_t)0x1p-16;
}

// ---- the octave loop ---------------------------------------------------------------------

typedef struct {
    int k;                // the octave
    uint seed;            // its seed
    coord_t freq;         // lacunarity^k
    coord_t period;       // the tile period at this octave (0: untiled)
    coord_t ox, oy, oz;   // its lattice offset
    real_t amp;           // amp0 gain^k
    real_t norm;          // sum of the amplitudes of the octaves before k
} tl_octave_t;

// amp0 is the first octave's amplitude: 1, or for gain > 1 the host's gain^-(octaves-1)
// (at least the smallest normal float), so the largest amplitude stays near 1 and no sum
// overflows; the sums are ratios, the same for any common scale of the amplitudes.
TL_INLINE tl_octave_t tl_octave_first(uint seed, coord_t period, real_t amp0)
{
    tl_octave_t o;
    o.k = 0;
    o.seed = seed;
    o.freq = (coord_t)1;
    o.period = period;
    o.ox = o.oy = o.oz = (coord_t)0;
    o.amp = amp0;
    o.norm = (real_t)0;
    return o;
}

// After octave k: its amplitude joins the norm, and octave k + 1's numbers are set.
TL_INLINE void tl_octave_next(tl_octave_t *o, uint seed, real_t gain, coord_t lacunarity,
                              const int tiled)
{
    o->norm += o->amp;
    o->amp *= gain;
    o->freq *= lacunarity;
    if (tiled)
        o->period *= lacunarity;
    o->k += 1;
    o->seed = tl_octave_seed(seed, o->k);
    tl_octave_offset(o->seed, o->k, &o->ox, &o->oy, &o->oz);
}

// ---- the sums' steps ---------------------------------------------------------------------

TL_INLINE void tl_fbm_step(realv *acc, realv n, real_t amp)
{
    *acc += amp * n;
}

TL_INLINE void tl_turbulence_step(realv *acc, realv n, real_t amp)
{
    *acc += amp * TL_FABS(n);
}

// Each octave damped where the previous one is low: fine ridges only on coarse ones.
TL_INLINE void tl_ridged_step(realv *acc, realv *prev, realv n, real_t amp, int k)
{
    realv s = (real_t)1 - TL_FABS(n);
    if (k > 0)
        s *= TL_FMIN(TL_FMAX((real_t)2 * *prev, (realv)0), (realv)((real_t)1));
    *prev = s;
    *acc += amp * s;
}

// ---- the sums' derivatives ----------------------------------------------------------------
// For gradients (texlib/graph/derivatives.py): dn[a] is the octave's partial derivative with
// respect to axis a of octave 0's lattice position (the base's partial times freq_k), dacc
// the sum's; d|n| = sign(n) dn (0 at n = 0), and clamp(2r, 0, 1)' = 2 r' strictly inside.
// w is the octave's band-limiting weight (1 without antialias; taken as locally constant)
// and a the octave's |n| term (|n| itself, or its mean over the pixel: tl_aa_abs below).

TL_INLINE void tl_fbm_step_d(realv *dacc, const realv *dn, int dims, real_t amp, realv w)
{
    for (int a = 0; a < dims; ++a)
        dacc[a] += amp * (w * dn[a]);
}

TL_INLINE void tl_turbulence_step_d(realv *dacc, realv n, const realv *dn, int dims, real_t amp,
                                    realv w)
{
    const realv s = w * sign(n);
    for (int a = 0; a < dims; ++a)
        dacc[a] += amp * s * dn[a];
}

// prev and dprev: the previous octave's r and dr (r's derivative along each axis).
TL_INLINE void tl_ridged_step_d(realv *prev, realv *dprev, realv *dacc, realv n, const realv *dn,
                                int dims, real_t amp, int k, realv w, realv a)
{
    const realv s = (real_t)1 - a, ds = -w * sign(n);
    const realv two_prev = (real_t)2 * *prev;
    // the ridged weighting clamp(2 r_{k-1}, 0, 1) and its derivative
    const realv weight = k > 0 ? TL_FMIN(TL_FMAX(two_prev, (realv)0), (realv)((real_t)1))
                               : (realv)((real_t)1);
    const realv inside = TL_SELECT((realv)((real_t)0), (realv)((real_t)2),
                                   TL_RMASK((two_prev > (real_t)0) & (two_prev < (real_t)1)));
    for (int a = 0; a < dims; ++a) {
        const realv dweight = k > 0 ? inside * dprev[a] : (realv)((real_t)0);
        dprev[a] = ds * dn[a] * weight + s * dweight;
        dacc[a] += amp * dprev[a];
    }
    *prev = s * weight;
}

// ---- band-limited sums ---------------------------------------------------------------------
// With antialias (texlib/generators/fractal.py), octave k is weighted by how much of it a
// pixel's footprint keeps: w_k = exp(-c f_k^2), f_k the footprint in octave k's cells (the
// pixel's side times the lattice's stretch times freq_k), a Gaussian filter's response to
// noise of unit cell size (c and the measurements: docs/texturing.md, "Band-limited
// fractals"). An fBm octave is w_k n_k.
//
// Turbulence and ridged octaves take the mean of |n| over the pixel instead of |n| at its
// centre, in a Gaussian model: over the footprint the octave is X ~ N(m, s^2) with m = w n
// (the part the pixel keeps) and
//   s^2 = alpha w^2 G f^2 / 12 + (1 - w)^2 var,
// the first term a linear ramp of squared slope G across a square pixel (what dominates while
// the pixel is small against a cell), the second the variance of the detail the filter
// removed, which takes over as the footprint grows; var = pi/2 E|n|^2, so that the octave
// fades to the base's mean E|n|, not to 0. G is the octave's own |grad n|^2 (the analytic
// gradient) where it tells the most, for weights in [0.25, 0.99); kept more (a pixel under
// 1/8 of a cell: a small spread) or less (mostly the detail's variance), the octave takes the
// base's mean E|grad n|^2 instead, which costs no gradient (measured: the same errors). Then
//   E|X| = |m| + s g(|m| / s),   g(t) = E|Z + t| - t for Z ~ N(0, 1) (= 2 phi(t) - 2 t Q(t)),
// with g taken as g0 (1 - t / (3 g0))^3 for t < 3 g0 and 0 beyond, g0 = g(0) = sqrt(2/pi):
// the same value and slope at 0 (g'(0) = -1), within 0.013 of g everywhere (at most 1.3% of s
// off E|X|), and no exponential, erf or division (the measured errors are those of the exact
// erf form). Ridged sums also need the pixel's spread of |n|, Var|X| = m^2 + s^2 - E|X|^2.
//
// Octaves whose weight is below a cutoff are not evaluated: fBm's below 0.1 (a footprint over
// 1.8 cells), whose term is then 0 (an octave that weak changed its errors by 0.3%); the
// nonlinear sums' below 0.25 (a footprint over 1.5 cells), whose term is then the model's mean
// over the pixels (tl_aa_faded: it changed no error). Where every lane keeps
// an octave whole (w >= TL_AA_KEEP: a footprint under 1/25 of a cell, and every octave of a
// sample at a point, whose footprint is 0) it is the point sum's own step, the same bits.
// With a footprint that is the same in every pixel (no warp), the weights are scalars, the
// octaves past the last one a pixel can show are counted before the loop (tl_aa_octaves), and
// after it only their amplitudes (and means) are added, with no noise, seed or offset.

#define TL_AA_KEEP ((real_t)0.999)
#define _TL_AA_G0 ((real_t)0.797884560802865356)        // sqrt(2/pi)
#define _TL_AA_INV_3G0 ((real_t)0.417771379105166309)   // 1 / (3 sqrt(2/pi))
// max(a, b) and min(a, b) as one instruction each: TL_FMAX and TL_FMIN without their NaN rule
// (the same bits for numbers)
#define _TL_AA_MAX(a, b) ((a) > (b) ? (a) : (b))
#define _TL_AA_MIN(a, b) ((a) < (b) ? (a) : (b))

// exp(x) for x <= 0 and 1/sqrt(x) for x > 0 to a few parts in 1e6 (the weights and the
// Gaussian model need a few digits), written out: PoCL's exp, native_exp, sqrt and rsqrt are
// out-of-line calls, which in the octave loop also spill every live vector register. Double
// keeps the library functions.
//   exp: 2^y, y = x log2(e) clamped to -126, as 2^i 2^r with i = round(y) (from the bits of
//        y + 1.5 2^23) and 2^r, r in [-1/2, 1/2], by a degree-5 polynomial fitted to a
//        relative error of 1.9e-7; exp(0) = 1 exactly.
//   rsqrt: the bit-shift estimate 0x5F375A86 - (bits >> 1) (Lomont, "Fast inverse square
//        root", 2003) and one Newton step y (3/2 - x y^2 / 2): relative error 1.8e-3 (E|X|
//        then moves by at most 1.5e-3 s, far below the model's own error); _fine: two
//        steps, 5e-6, for the means of the octaves that are not evaluated.
#if TL_REAL_DOUBLE
#define _tl_aa_exp exp
#define _tl_aa_exp1 exp
#define _tl_aa_rsqrt rsqrt
#define _tl_aa_rsqrt1 rsqrt
#define _tl_aa_rsqrt_fine rsqrt
#define _tl_aa_rsqrt_fine1 rsqrt
#else
#define _TL_AA_DEFINE(suffix, ftype, itype, as_int, as_float, to_float)                       \
    static inline ftype _tl_aa_exp##suffix(ftype x)                                           \
    {                                                                                         \
        const ftype y = _TL_AA_MAX(x * 1.44269504f, (ftype)(-126.0f));                         \
        const itype i = as_int(y + 0x1.8p23f) - 0x4B400000;                                   \
        const ftype r = y - to_float(i);                                                      \
        const ftype p =                                                                       \
            1.0f + r * (0.693147004f +                                                        \
                        r * (0.240222424f +                                                   \
                             r * (0.0555073358f + r * (0.00967151299f + r * 0.00132647273f))));  \
        return p * as_float((i + 127) << 23);                                                 \
    }                                                                                         \
    static inline ftype _tl_aa_rsqrt##suffix(ftype x)                                         \
    {                                                                                         \
        const ftype y = as_float(0x5F375A86 - (as_int(x) >> 1));                              \
        return y * (1.5f - (0.5f * x) * y * y);                                               \
    }                                                                                         \
    static inline ftype _tl_aa_rsqrt_fine##suffix(ftype x)                                    \
    {                                                                                         \
        const ftype y = _tl_aa_rsqrt##suffix(x);                                              \
        return y * (1.5f - (0.5f * x) * y * y);                                               \
    }
#define _TL_AS_INTV(x) TL_AS(int, x)
#define _TL_AS_FLOATV(x) TL_AS(float, x)
#define _TL_TO_FLOATV(x) TL_CONVERT(float, x)
_TL_AA_DEFINE(, floatv, intv, _TL_AS_INTV, _TL_AS_FLOATV, _TL_TO_FLOATV)
#if TL_W > 1
_TL_AA_DEFINE(1, float, int, as_int, as_float, (float))
#else
#define _tl_aa_exp1 _tl_aa_exp
#define _tl_aa_rsqrt1 _tl_aa_rsqrt
#define _tl_aa_rsqrt_fine1 _tl_aa_rsqrt_fine
#endif
#endif

// The weight of an octave whose cells the footprint spans fp times (per lane, and for a
// footprint shared by every pixel).
TL_INLINE realv tl_aa_weight(realv fp, real_t c)
{
    return _tl_aa_exp(-c * fp * fp);
}

TL_INLINE real_t tl_aa_weight1(real_t fp, real_t c)
{
    return _tl_aa_exp1(-c * fp * fp);
}

// 1 when some lane's weight is worth evaluating the octave for, and when some lane does not
// keep it whole (reductions of the lanes' masks where the compiler has one: any() is an
// out-of-line call in PoCL).
#if TL_W == 1
#define _TL_AA_ANY(m) (m)
#elif defined(__has_builtin) && __has_builtin(__builtin_reduce_or)
#define _TL_AA_ANY(m) (__builtin_reduce_or(m) != 0)
#else
#define _TL_AA_ANY(m) any(m)
#endif

TL_INLINE int tl_aa_needed(realv w, real_t cutoff)
{
    return _TL_AA_ANY(w >= cutoff);
}

TL_INLINE int tl_aa_partial(realv w)
{
    return _TL_AA_ANY(w < TL_AA_KEEP);
}

// A footprint shared by every pixel: the octaves before the first whose weight is below the
// cutoff, for footprints that grow with the octave (lacunarity > 1); otherwise all of them.
// fp: octave 0's footprint in its cells.
TL_INLINE int tl_aa_octaves(real_t fp, coord_t lacunarity, real_t c, int octaves,
                            real_t cutoff)
{
    if (!(lacunarity > (coord_t)1))
        return octaves;
    int k = 0;
    for (real_t f = fp; k < octaves && tl_aa_weight1(f, c) >= cutoff; f *= (real_t)lacunarity)
        ++k;
    return k;
}

// s^2 of the model above for an octave of weight w, footprint fp (in its cells) and squared
// gradient grad2 (per its cells); alpha and the base's var from the host.
TL_INLINE realv tl_aa_spread2(realv w, realv fp, realv grad2, real_t alpha, real_t var)
{
    const realv wf = w * fp, lost = (real_t)1 - w;
    return (alpha * (real_t)(1.0 / 12.0)) * (wf * wf) * grad2 + (lost * lost) * var;
}

TL_INLINE real_t tl_aa_spread2_1(real_t w, real_t fp, real_t grad2, real_t alpha, real_t var)
{
    const real_t wf = w * fp, lost = (real_t)1 - w;
    return (alpha * (real_t)(1.0 / 12.0)) * (wf * wf) * grad2 + (lost * lost) * var;
}

// E|X| for X ~ N(m, s2), and Var|X| into *spread.
TL_INLINE realv tl_aa_abs(realv m, realv s2, realv *spread)
{
    const realv s2_safe = _TL_AA_MAX(s2, (realv)((real_t)1e-30));
    const realv inverse_s = _tl_aa_rsqrt(s2_safe);
    const realv am = TL_FABS(m);
    const realv u = _TL_AA_MAX((real_t)1 - am * inverse_s * _TL_AA_INV_3G0, (realv)((real_t)0));
    const realv e = am + s2_safe * inverse_s * (_TL_AA_G0 * (u * u * u));
    *spread = _TL_AA_MAX(m * m + s2 - e * e, (realv)((real_t)0));
    return e;
}

// The same for an s2 shared by every lane (the mean ramp of a footprint the same in every
// pixel): one scalar reciprocal square root.
TL_INLINE realv tl_aa_abs1(realv m, real_t s2, realv *spread)
{
    const real_t s2_safe = _TL_AA_MAX(s2, (real_t)1e-30);
    const real_t inverse_s = _tl_aa_rsqrt1(s2_safe), s = s2_safe * inverse_s;
    const realv am = TL_FABS(m);
    const realv u = _TL_AA_MAX((real_t)1 - am * (inverse_s * _TL_AA_INV_3G0), (realv)((real_t)0));
    const realv e = am + (s * _TL_AA_G0) * (u * u * u);
    *spread = _TL_AA_MAX(m * m + s2 - e * e, (realv)((real_t)0));
    return e;
}

// An octave filtered away (weight below the cutoff), not evaluated: the pixels' mean of
// the model's E|X|. Over the pixels m = w n is N(0, w^2 var), so X is N(0, w^2 var + s^2)
// and its mean |X| is g0 sqrt(w^2 var + s^2) (s^2 with the base's mean ramp grad2), which
// tends to g0 sqrt(var) = E|n| as the footprint grows; its spread over the pixel is that of
// m = 0, s^2 (1 - g0^2). Per lane, and for a footprint the same in every pixel.
TL_INLINE realv tl_aa_faded(realv w, realv fp, real_t grad2, real_t alpha, real_t var,
                            realv *spread)
{
    const realv s2 = tl_aa_spread2(w, fp, (realv)(grad2), alpha, var);
    const realv total = w * w * var + s2;
    *spread = s2 * ((real_t)1 - _TL_AA_G0 * _TL_AA_G0);
    return _TL_AA_G0 * total * _tl_aa_rsqrt_fine(total);
}

TL_INLINE real_t tl_aa_faded1(real_t w, real_t fp, real_t grad2, real_t alpha, real_t var,
                              real_t *spread)
{
    const real_t s2 = tl_aa_spread2_1(w, fp, grad2, alpha, var);
    const real_t total = w * w * var + s2;
    *spread = s2 * ((real_t)1 - _TL_AA_G0 * _TL_AA_G0);
    return _TL_AA_G0 * total * _tl_aa_rsqrt_fine1(total);
}

TL_INLINE void tl_fbm_step_aa(realv *acc, realv n, real_t amp, realv w)
{
    *acc += amp * (w * n);
}

// With a footprint shared by every pixel: the amplitude times the octave's weight, a scalar.
TL_INLINE void tl_fbm_step_aa1(realv *acc, realv n, real_t amp, real_t w)
{
    *acc += (amp * w) * n;
}

// a: the octave's filtered |n| (tl_aa_abs)
TL_INLINE void tl_turbulence_step_aa(realv *acc, realv a, real_t amp)
{
    *acc += amp * a;
}

// A band-limited ridged sum carries, instead of the previous octave's r, the pixel's mean of
// the next octave's weighting, W = E clamp(2 r, 0, 1) (1 before octave 0): over the pixel r
// is taken as N(r, v) with v = W_r^2 Var|X| (the spread of its octave's |n| through its own
// weighting W_r), and then, with y = 1 - 2 r ~ N(mu, tau^2), mu = 1 - 2 r, tau = 2 sqrt(v),
//   E min(2 r, 1) = 1 - E max(Y, 0) = min(2 r, 1) - tau g(|mu| / tau) / 2
// (E max(Y, 0) = (mu + E|Y|) / 2; g as above; r >= 0, so the clamp at 0 does not bind): below
// min(2 r, 1), the weighting being concave there (Jensen's inequality). The weighting of the
// means alone overestimated ridged sums: docs/texturing.md. One vector of state per row, as
// the point sum's prev (the spread of W itself, where 2 r < 1, is left out: measured, it
// changes the errors by 2%).
TL_INLINE realv tl_aa_clamp_mean(realv r, realv v)
{
    const realv two_r = (real_t)2 * r, mu = (real_t)1 - two_r;
    const realv clamped = _TL_AA_MIN(_TL_AA_MAX(two_r, (realv)0), (realv)((real_t)1));
    // tau g(|mu| / tau) / 2 = sqrt(v) g0 u^3 with u = 1 - |mu| / (6 g0 sqrt(v)): 0 at v = 0,
    // where the weighting is the point sum's, bit for bit
    const realv inverse_root = _tl_aa_rsqrt(_TL_AA_MAX(v, (realv)((real_t)1e-30)));
    const realv t = TL_FABS(mu) * inverse_root * ((real_t)0.5 * _TL_AA_INV_3G0);
    const realv u = _TL_AA_MAX((real_t)1 - t, (realv)((real_t)0));
    return clamped - (v * inverse_root) * (_TL_AA_G0 * (u * u * u));
}

// The same for a v shared by every lane.
TL_INLINE realv tl_aa_clamp_mean1(realv r, real_t v)
{
    const realv two_r = (real_t)2 * r, mu = (real_t)1 - two_r;
    const realv clamped = _TL_AA_MIN(_TL_AA_MAX(two_r, (realv)0), (realv)((real_t)1));
    const real_t inverse_root = _tl_aa_rsqrt1(_TL_AA_MAX(v, (real_t)1e-30));
    const realv t = TL_FABS(mu) * (inverse_root * ((real_t)0.5 * _TL_AA_INV_3G0));
    const realv u = _TL_AA_MAX((real_t)1 - t, (realv)((real_t)0));
    return clamped - (v * inverse_root * _TL_AA_G0) * (u * u * u);
}

// a: the octave's mean |n| over the pixel, spread: its Var|X| (tl_aa_abs); weight: W above.
TL_INLINE void tl_ridged_step_aa(realv *acc, realv *weight, realv a, realv spread, real_t amp)
{
    const realv r = ((real_t)1 - a) * *weight;
    *acc += amp * r;
    *weight = tl_aa_clamp_mean(r, *weight * *weight * spread);
}

// An octave every lane keeps whole: the point sum's step, the same bits (its r has no spread).
TL_INLINE void tl_ridged_step_kept(realv *acc, realv *weight, realv n, real_t amp)
{
    const realv r = ((real_t)1 - TL_FABS(n)) * *weight;
    *acc += amp * r;
    *weight = TL_FMIN(TL_FMAX((real_t)2 * r, (realv)0), (realv)((real_t)1));
}

// An octave kept nearly whole (w >= 0.99, the base's mean ramp: a pixel under 1/8 of a cell):
// the next weighting is the clamp of r itself, its spread too small to count (measured: the
// same errors).
TL_INLINE void tl_ridged_step_sharp(realv *acc, realv *weight, realv a, real_t amp)
{
    const realv r = ((real_t)1 - a) * *weight;
    *acc += amp * r;
    *weight = _TL_AA_MIN(_TL_AA_MAX((real_t)2 * r, (realv)0), (realv)((real_t)1));
}

// An octave filtered away in every pixel (a footprint the same in every pixel): a and its
// spread are scalars, and so is the spread of r taken (W near 1 there: r sits near its steady
// state (1 - E|n|) > 1/2; measured, the same errors).
TL_INLINE void tl_ridged_step_faded(realv *acc, realv *weight, real_t a, real_t spread,
                                    real_t amp)
{
    const realv r = ((real_t)1 - a) * *weight;
    *acc += amp * r;
    *weight = tl_aa_clamp_mean1(r, spread);
}

// The same per lane (an octave filtered away in every lane of a warped footprint).
TL_INLINE void tl_ridged_step_faded_lanes(realv *acc, realv *weight, realv a, realv spread,
                                          real_t amp)
{
    const realv r = ((real_t)1 - a) * *weight;
    *acc += amp * r;
    *weight = tl_aa_clamp_mean(r, spread);
}

// Octaves past the last one a pixel can show (a footprint shared by every pixel): no seeds
// or offsets; their amplitudes join the norm (and the nonlinear sums add their means).
TL_INLINE void tl_octave_skip(tl_octave_t *o, real_t gain, coord_t lacunarity)
{
    o->norm += o->amp;
    o->amp *= gain;
    o->freq *= lacunarity;
    o->k += 1;
}
