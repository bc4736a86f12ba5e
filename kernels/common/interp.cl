// common/interp.cl -- interpolation weights (docs/noise_spec.md sections 4 and 5).

#include "common/types.cl"

// Quintic fade 6t^5 - 15t^4 + 10t^3 (improved Perlin noise): C2, fade(0)=0, fade(1)=1.
// Near t = 1 the polynomial cancels (6 - 15 + 10 = 1) and loses ~20 bits of float; the fade
// is symmetric, fade(t) = 1 - fade(1 - t), and 1 - t is exact for t >= 0.5, so the upper half
// is evaluated from its mirror. This took 2D Perlin's max error from 1.6e-6 to ~3e-7. The
// Horner steps and the blend a + t (b - a) are fused multiply-adds where the hardware has them.
// tl_fade5 takes a vector, tl_fade5_1 one value (a uniform axis: common/lattice.cl).
#define _TL_DEFINE_FADE5(name, type)                                                          \
    static inline type name(type t)                                                                  \
    {                                                                                         \
        const type s = t > (real_t)0.5 ? (real_t)1 - t : t;                                   \
        const type six = (real_t)6, fifteen = (real_t)-15, ten = (real_t)10;                \
        const type f = s * s * s * TL_MAD(s, TL_MAD(s, six, fifteen), ten);                   \
        return t > (real_t)0.5 ? (real_t)1 - f : f;                                           \
    }

_TL_DEFINE_FADE5(tl_fade5, realv)
#if TL_W > 1
_TL_DEFINE_FADE5(tl_fade5_1, real_t)
#else
#define tl_fade5_1 tl_fade5
#endif

static inline realv tl_lerp(realv a, realv b, realv t)
{
    return TL_MAD(t, b - a, a);
}

// Catmull-Rom (Keys, a = -0.5) weights of the taps at -1, 0, 1, 2 for a fraction t in [0, 1).
// They sum to 1; sum |w| <= 1.25, with equality at t = 0.5 (the overshoot bound).
static inline void tl_catmull_rom(realv t, realv *wm, realv *w0, realv *w1, realv *w2)
{
    realv t2 = t * t;
    *wm = (t * ((real_t)2 - t) - (real_t)1) * t * (real_t)0.5;
    *w0 = (t2 * ((real_t)3 * t - (real_t)5) + (real_t)2) * (real_t)0.5;
    *w1 = (t * ((real_t)4 - (real_t)3 * t) + (real_t)1) * t * (real_t)0.5;
    *w2 = t2 * (t - (real_t)1) * (real_t)0.5;
}

// Hermite step between edge0 and edge1: 0 below, 1 above, 3t^2 - 2t^3 between.
static inline realv tl_smoothstep(realv edge0, realv edge1, realv x)
{
    const realv zero = (realv)((real_t)0), one = (realv)((real_t)1);
    realv t = TL_FMIN(TL_FMAX((x - edge0) / (edge1 - edge0), zero), one);
    return t * t * ((real_t)3 - (real_t)2 * t);
}
