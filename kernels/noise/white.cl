// noise/white.cl -- white noise: one uniform value per lattice cell (digest section 3:
// "Pure noise"). Definition: docs/noise_spec.md section 6: (hash >> 8) 2^-24 in [0, 1),
// constant inside a cell; with scale equal to the render's side, one value per pixel.

#include "common/hash.cl"
#include "common/lattice.cl"

realv tl_white2(coordv px, coordv py, uint seed, coord_t period)
{
    uintv x0, x1, y0, y1;
    realv fx, fy;
    tl_lattice2(px, period, &x0, &x1, &fx);
    tl_lattice2(py, period, &y0, &y1, &fy);
    return tl_hash_unit(tl_hash_mixv((x0 * TL_PX) ^ (y0 * TL_PY) ^ tl_hash_mix1(seed)));
}

realv tl_white3(coordv px, coordv py, coordv pz, uint seed, coord_t period)
{
    uintv x0, x1, y0, y1, z0, z1;
    realv fx, fy, fz;
    tl_lattice2(px, period, &x0, &x1, &fx);
    tl_lattice2(py, period, &y0, &y1, &fy);
    tl_lattice2(pz, period, &z0, &z1, &fz);
    return tl_hash_unit(
        tl_hash_mixv((x0 * TL_PX) ^ (y0 * TL_PY) ^ (z0 * TL_PZ) ^ tl_hash_mix1(seed)));
}
