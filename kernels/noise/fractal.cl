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
// fractals"). An fBm octave is w_k n_k. Turbulence and ridged octaves take the mean of |n|
// over the pixel instead of |n| at its centre, in a Gaussian model: over the footprint the
// octave is X ~ N(m, s^2) with m = w n (the part the pixel keeps) and
//   s^2 = w^2 |grad n|^2 f^2 / 12 + (1 - w)^2 var,
// the first term a linear ramp across a square pixel (what dominates while the pixel is
// small against a cell), the second the variance of the detail the filter removed, which
// takes over as the footprint grows; the (1 - w)^2 blend was chosen by the measurements
// (a (1 - w^2) share counts the ramp twice and doubles the error at a pixel per cell), and
//   E|X| = s sqrt(2/pi) exp(-u^2) + m erf(u),  u = m / (s sqrt 2),
// erf by Abramowitz and Stegun 7.1.26 (|error| < 1.5e-7), sharing the exponential. As the
// footprint grows E|X| tends to s sqrt(2/pi) = E|n| (var is chosen so: pi/2 E|n|^2), so the
// octaves fade to their mean, not to 0. Octaves whose weight is below TL_AA_CUTOFF in every
// lane are not evaluated: their term is m = 0, E|X| = E|n|.

#define TL_AA_CUTOFF ((real_t)1e-3)

// Weights and the Gaussian model need a few digits, not every bit: the native exponential,
// reciprocal square root and reciprocal (float only; double keeps the exact ones).
#if TL_REAL_DOUBLE
#define _TL_AA_EXP exp
#define _TL_AA_RSQRT rsqrt
#define _TL_AA_RECIP(x) ((real_t)1 / (x))
#else
#define _TL_AA_EXP native_exp
#define _TL_AA_RSQRT native_rsqrt
#define _TL_AA_RECIP native_recip
#endif

TL_INLINE realv tl_aa_weight(realv footprint, real_t c)
{
    return _TL_AA_EXP(-c * footprint * footprint);
}

// 1 when some lane's weight is worth evaluating the octave for (a reduction of the lanes'
// mask where the compiler has one: any() is an out-of-line call in PoCL).
TL_INLINE int tl_aa_needed(realv w)
{
#if TL_W == 1
    return w >= TL_AA_CUTOFF;
#elif defined(__has_builtin) && __has_builtin(__builtin_reduce_or)
    return __builtin_reduce_or(w >= TL_AA_CUTOFF) != 0;
#else
    return any(w >= TL_AA_CUTOFF);
#endif
}

// The mean of |n| over a pixel (the Gaussian model above); grad2 = |grad n|^2 in the
// octave's cells, footprint in its cells, var the base's.
TL_INLINE realv tl_aa_abs(realv n, realv grad2, realv footprint, realv w, real_t var)
{
    const realv m = w * n, w2 = w * w;
    const realv lost = (real_t)1 - w;
    const realv s2 = w2 * grad2 * footprint * footprint * (real_t)(1.0 / 12.0) + lost * lost * var;
    const realv s2_safe = TL_FMAX(s2, (realv)((real_t)1e-30));
    const realv inverse_s = _TL_AA_RSQRT(s2_safe), s = s2_safe * inverse_s;
    const realv u = TL_FABS(m) * inverse_s * (real_t)0.707106781186547524;
    const realv e = _TL_AA_EXP(-u * u);
    const realv t = _TL_AA_RECIP((real_t)1 + (real_t)0.3275911 * u);
    const realv poly =
        t * ((real_t)0.254829592 +
             t * ((real_t)-0.284496736 +
                  t * ((real_t)1.421413741 + t * ((real_t)-1.453152027 + t * (real_t)1.061405429))));
    const realv erf_u = (real_t)1 - poly * e;  // erf(|u|)
    return s * ((real_t)0.797884560802865356 * e) + TL_FABS(m) * erf_u;
}

TL_INLINE void tl_fbm_step_aa(realv *acc, realv n, real_t amp, realv w)
{
    *acc += amp * (w * n);
}

// a: the octave's filtered |n| (tl_aa_abs)
TL_INLINE void tl_turbulence_step_aa(realv *acc, realv a, real_t amp)
{
    *acc += amp * a;
}

TL_INLINE void tl_ridged_step_aa(realv *acc, realv *prev, realv a, real_t amp, int k)
{
    realv s = (real_t)1 - a;
    if (k > 0)
        s *= TL_FMIN(TL_FMAX((real_t)2 * *prev, (realv)0), (realv)((real_t)1));
    *prev = s;
    *acc += amp * s;
}
