// noise/fractal.cl -- per-octave seeds and offsets of the fractal sums (digest section 3:
// "Multi-octave Perlin", "Inflected", "Ridged"). Definition: docs/noise_spec.md section 7.
//
// The octave loop itself is emitted by texlib/codegen.py around the base generator's device
// function (the loop bound is a kernel argument, so changing octaves never rebuilds):
//   n_k = base(p * freq_k + o_k; seed_k, P_k),   freq, amp, P multiplied per octave
//   fbm = sum amp_k n_k / sum amp_k;  turbulence = sum amp_k |n_k| / sum amp_k;
//   ridged: s_k = 1 - |n_k|, r_0 = s_0, r_k = s_k clamp(2 r_{k-1}, 0, 1), sum amp_k r_k / sum amp_k
// Octave 0 uses the base's own seed and no offset, so octaves = 1 is the base itself. Later
// octaves get a decorrelated seed and a fractional lattice offset: without the offset every
// octave of a gradient noise is 0 at the same integer points (e.g. the origin).

#include "common/hash.cl"

inline uint tl_octave_seed(uint seed, int k)
{
    return k == 0 ? seed : tl_hash_mix1(seed ^ ((uint)k * 0x9E3779B9u));
}

inline void tl_octave_offset(uint octave_seed, int k, coord_t *ox, coord_t *oy, coord_t *oz)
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
