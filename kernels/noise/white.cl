// noise/white.cl -- white noise: one uniform value per lattice cell (the lecture notes'
// "Pure noise" panel, docs/lectures.md, Noise). Definition: docs/noise_spec.md section 6:
// (hash >> 8) 2^-24 in [0, 1), constant inside a cell; with scale equal to the render's side,
// one value per pixel.

#include "common/hash.cl"
#include "common/lattice.cl"

TL_INLINE realv tl_white2(coordv px, coordv py, uint seed, coord_t period)
{
    const tl_axis_t x = tl_axis(px, period, TL_PX, 0u, 0);
    const tl_axis_t y = tl_axis(py, period, TL_PY, tl_hash_mix1(seed), 0);
    if (x.one_cell & y.one_cell)
        return (realv)(tl_hash_unit1(tl_hash_rest1(x.s0 ^ y.s0)));
    return tl_hash_unit(tl_hash_restv(x.h0 ^ y.h0));
}

TL_INLINE realv tl_white3(coordv px, coordv py, coordv pz, uint seed, coord_t period)
{
    const tl_axis_t x = tl_axis(px, period, TL_PX, 0u, 0);
    const tl_axis_t y = tl_axis(py, period, TL_PY, 0u, 0);
    const tl_axis_t z = tl_axis(pz, period, TL_PZ, tl_hash_mix1(seed), 0);
    if (x.one_cell & y.one_cell & z.one_cell)
        return (realv)(tl_hash_unit1(tl_hash_rest1(x.s0 ^ y.s0 ^ z.s0)));
    return tl_hash_unit(tl_hash_restv(x.h0 ^ y.h0 ^ z.h0));
}
