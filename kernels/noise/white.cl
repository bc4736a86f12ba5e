// noise/white.cl -- white noise: one uniform value per lattice cell (digest section 3:
// "Pure noise"). Definition: docs/noise_spec.md section 6: (hash >> 8) 2^-24 in [0, 1),
// constant inside a cell; with scale equal to the render's side, one value per pixel.

#include "common/hash.cl"
#include "common/lattice.cl"

TL_INLINE realv tl_white2(coordv px, coordv py, uint seed, coord_t period)
{
    uintv hx0, hx1, hy0, hy1;
    realv fx, fy, wx, wy;
    tl_axis(px, period, TL_PX, 0u, 0, &hx0, &hx1, &fx, &wx);
    tl_axis(py, period, TL_PY, tl_hash_mix1(seed), 0, &hy0, &hy1, &fy, &wy);
    return tl_hash_unit(tl_hash_restv(hx0 ^ hy0));
}

TL_INLINE realv tl_white3(coordv px, coordv py, coordv pz, uint seed, coord_t period)
{
    uintv hx0, hx1, hy0, hy1, hz0, hz1;
    realv fx, fy, fz, wx, wy, wz;
    tl_axis(px, period, TL_PX, 0u, 0, &hx0, &hx1, &fx, &wx);
    tl_axis(py, period, TL_PY, 0u, 0, &hy0, &hy1, &fy, &wy);
    tl_axis(pz, period, TL_PZ, tl_hash_mix1(seed), 0, &hz0, &hz1, &fz, &wz);
    return tl_hash_unit(tl_hash_restv(hx0 ^ hy0 ^ hz0));
}
