// noise/white.cl -- white noise: one uniform value per lattice cell (digest section 3:
// "Pure noise"). Definition: docs/noise_spec.md section 6: (hash >> 8) 2^-24 in [0, 1),
// constant inside a cell; with scale equal to the render's side, one value per pixel.

#include "common/hash.cl"
#include "common/lattice.cl"

TL_INLINE realv tl_white2(coordv px, coordv py, uint seed, coord_t period)
{
    uintv hx0, hx1, hy0, hy1;
    realv fx, fy;
    tl_corner_terms2(px, py, seed, period, &hx0, &hx1, &hy0, &hy1, &fx, &fy);
    return tl_hash_unit(tl_hash_mixv(hx0 ^ hy0));
}

TL_INLINE realv tl_white3(coordv px, coordv py, coordv pz, uint seed, coord_t period)
{
    uintv hx0, hx1, hy0, hy1, hz0, hz1;
    realv fx, fy, fz;
    tl_corner_terms3(px, py, pz, seed, period, &hx0, &hx1, &hy0, &hy1, &hz0, &hz1, &fx, &fy,
                     &fz);
    return tl_hash_unit(tl_hash_mixv(hx0 ^ hy0 ^ hz0));
}
