// common/hash.cl -- the integer hash behind every lattice value.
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

// mix(h) = rest(fold(h)) with fold(h) = h ^ (h >> 16). fold is linear over XOR, fold(a ^ b) =
// fold(a) ^ fold(b), so a noise folds each axis's hash terms once (common/lattice.cl, tl_axis)
// and each corner costs rest(fold(hx) ^ fold(hy)): the same value as mix(hx ^ hy).
#define _TL_DEFINE_MIX(suffix, type)                                                          \
    static inline type tl_hash_fold##suffix(type h)                                                  \
    {                                                                                         \
        return h ^ (h >> 16);                                                                 \
    }                                                                                         \
    static inline type tl_hash_rest##suffix(type h)                                                  \
    {                                                                                         \
        h *= 0x7FEB352Du;                                                                     \
        h ^= h >> 15;                                                                         \
        h *= 0x846CA68Bu;                                                                     \
        h ^= h >> 16;                                                                         \
        return h;                                                                             \
    }                                                                                         \
    static inline type tl_hash_mix##suffix(type h)                                                   \
    {                                                                                         \
        return tl_hash_rest##suffix(tl_hash_fold##suffix(h));                                 \
    }

// Scalar mix, for seeds (uniform across the work-item).
_TL_DEFINE_MIX(1, uint)

#if TL_W > 1
// Vector mix, for per-pixel lattice hashes.
_TL_DEFINE_MIX(v, uintv)
#else
#define tl_hash_foldv tl_hash_fold1
#define tl_hash_restv tl_hash_rest1
#define tl_hash_mixv tl_hash_mix1
#endif

// ---- lattice values derived from a hash ----------------------------------------------------

// Uniform in [0, 1) (unit) and in [-1, 1) (signed): the top 24 bits, exact in float and
// double. The ...1 forms take one hash (a corner every lane shares) and give the same values.
#define _TL_DEFINE_VALUES(suffix, type, rtype, convert)                                       \
    static inline rtype tl_hash_unit##suffix(type h)                                                 \
    {                                                                                         \
        return convert(h >> 8) * (real_t)0x1p-24;                                             \
    }                                                                                         \
    static inline rtype tl_hash_signed##suffix(type h)                                               \
    {                                                                                         \
        return convert(h >> 8) * (real_t)0x1p-23 - (real_t)1;                                 \
    }

#define _TL_TO_REALV(x) TL_REAL(x)
#define _TL_TO_REAL1(x) ((real_t)(x))
_TL_DEFINE_VALUES(, uintv, realv, _TL_TO_REALV)
#if TL_W > 1
_TL_DEFINE_VALUES(1, uint, real_t, _TL_TO_REAL1)
#else
#define tl_hash_unit1 tl_hash_unit
#define tl_hash_signed1 tl_hash_signed
#endif
