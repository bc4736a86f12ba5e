// common/hash.cl -- the integer hash behind every lattice value (DESIGN decision 2).
//
// Unsigned 32-bit arithmetic only (defined modulo 2^32, no tables), so one seed gives the same
// lattice on every device and in the NumPy reference. Definition: docs/noise_spec.md section 2.
//   mix(h): h ^= h >> 16; h *= 0x7FEB352D; h ^= h >> 15; h *= 0x846CA68B; h ^= h >> 16
//           ("lowbias32", C. Wellons: a bijection with low avalanche bias)
//   hash2(i, j, s)    = mix(i*PX ^ j*PY ^ mix(s))
//   hash3(i, j, k, s) = mix(i*PX ^ j*PY ^ k*PZ ^ mix(s))

#include "common/types.cl"

#define TL_PX 0x9E3779B1u
#define TL_PY 0x85EBCA77u
#define TL_PZ 0xC2B2AE3Du

#define _TL_DEFINE_MIX(name, type)                                                            \
    inline type name(type h)                                                                  \
    {                                                                                         \
        h ^= h >> 16;                                                                         \
        h *= 0x7FEB352Du;                                                                     \
        h ^= h >> 15;                                                                         \
        h *= 0x846CA68Bu;                                                                     \
        h ^= h >> 16;                                                                         \
        return h;                                                                             \
    }

// Scalar mix, for seeds (uniform across the work-item).
_TL_DEFINE_MIX(tl_hash_mix1, uint)

#if TL_W > 1
// Vector mix, for per-pixel lattice hashes.
_TL_DEFINE_MIX(tl_hash_mixv, uintv)
#else
#define tl_hash_mixv tl_hash_mix1
#endif

// ---- lattice values derived from a hash ----------------------------------------------------

// Uniform in [0, 1): the top 24 bits, exact in float and double.
inline realv tl_hash_unit(uintv h)
{
    return TL_REAL(h >> 8) * (real_t)0x1p-24;
}

// Uniform in [-1, 1): the top 24 bits, exact in float and double.
inline realv tl_hash_signed(uintv h)
{
    return TL_REAL(h >> 8) * (real_t)0x1p-23 - (real_t)1;
}
