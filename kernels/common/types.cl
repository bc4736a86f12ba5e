// common/types.cl -- the vector types every texlib field kernel is written in.
//
// texlib kernels evaluate TL_W pixels per work-item with explicit OpenCL vector types:
// PoCL's implicit vectoriser does not vectorise noise code (across work-items), so the
// device functions take and return vectors. The program that includes this file defines:
//   TL_W             pixels per work-item: 1, 2, 4, 8 or 16 (1 on most GPUs)
//   TL_REAL_DOUBLE   1: field values are double (precision="float64"); 0: float
//   TL_COORD_DOUBLE  1: coordinates and lattice positions are double (fp64 devices), so a
//                    lattice position of 1e9 keeps its fraction (noise far from the origin
//                    is as accurate as near it); 0: float
//   TL_FAST          1: native_* transcendental functions (precision="fast")
// Names: realv/real_t are field values, coordv/coord_t coordinates, uintv hashes; rmaskv is
// the integer vector that comparisons of realv yield (what a vector ?: condition wants).

#if TL_REAL_DOUBLE || TL_COORD_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#endif

// Public device functions are forced inline: PoCL's inliner gives up on the larger noise
// functions, and a call that passes 16-wide vectors through memory is slow (measured:
// docs/performance.md).
#define TL_INLINE static inline __attribute__((always_inline))

#define TL_CAT_(a, b) a##b
#define TL_CAT(a, b) TL_CAT_(a, b)

#if TL_W == 1
#define TL_V(t) t
#define TL_IOTA 0
#elif TL_W == 2
#define TL_V(t) TL_CAT(t, 2)
#define TL_IOTA ((int2)(0, 1))
#elif TL_W == 4
#define TL_V(t) TL_CAT(t, 4)
#define TL_IOTA ((int4)(0, 1, 2, 3))
#elif TL_W == 8
#define TL_V(t) TL_CAT(t, 8)
#define TL_IOTA ((int8)(0, 1, 2, 3, 4, 5, 6, 7))
#elif TL_W == 16
#define TL_V(t) TL_CAT(t, 16)
#define TL_IOTA ((int16)(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15))
#else
#error "TL_W must be 1, 2, 4, 8 or 16"
#endif

// Element-wise conversion of a vector (or scalar when TL_W == 1) to element type t.
#define TL_CONVERT(t, x) TL_CAT(convert_, TL_V(t))(x)
#define TL_CONVERT_SAT(t, x) TL_CAT(TL_CAT(convert_, TL_V(t)), _sat)(x)
// Reinterpretation of the bits as element type t (same size).
#define TL_AS(t, x) TL_CAT(as_, TL_V(t))(x)

typedef TL_V(float) floatv;
typedef TL_V(int) intv;
typedef TL_V(uint) uintv;
typedef TL_V(long) longv;

#if TL_REAL_DOUBLE
typedef double real_t;
typedef TL_V(double) realv;
typedef TL_V(long) rmaskv;
#define TL_REAL(x) TL_CONVERT(double, x)
#define TL_RMASK(m) TL_CONVERT(long, m)
#else
typedef float real_t;
typedef floatv realv;
typedef intv rmaskv;
#define TL_REAL(x) TL_CONVERT(float, x)
#define TL_RMASK(m) (m)
#endif

// x86-64 without AVX-512DQ (AVX2 and older) has no vector conversion between int64 and double:
// the compiler converts such a vector lane by lane, in scalar instructions. The lattice split
// takes an exact detour through 32-bit conversions there (lattice.cl), with the same bits;
// the host may choose (tests force both). field/entry.cl avoids the conversion everywhere.
#ifndef TL_SCALAR_INT64_DOUBLE
#if defined(__x86_64__) && !defined(__AVX512DQ__)
#define TL_SCALAR_INT64_DOUBLE 1
#else
#define TL_SCALAR_INT64_DOUBLE 0
#endif
#endif

// a * b + c rounded once where the hardware fuses them (x86 FMA3, GPUs), else a multiply and
// an add. Each use is one fixed operation, so every path and lane width that evaluates the
// same expression gets the same bits; the interpolation weights and blends take it
// (common/interp.cl).
#if TL_REAL_DOUBLE
#if defined(__FMA__) || defined(FP_FAST_FMA)
#define TL_MAD(a, b, c) fma(a, b, c)
#endif
#elif defined(__FMA__) || defined(FP_FAST_FMAF)
#define TL_MAD(a, b, c) fma(a, b, c)
#endif
#ifndef TL_MAD
#define TL_MAD(a, b, c) ((a) * (b) + (c))
#endif

#if TL_COORD_DOUBLE
typedef double coord_t;
typedef TL_V(double) coordv;
#define TL_COORD(x) TL_CONVERT(double, x)
#else
typedef float coord_t;
typedef floatv coordv;
#define TL_COORD(x) TL_CONVERT(float, x)
#endif

// select(a, b, m): b where m is set (the mask's MSB for vectors, non-zero for scalars).
// Written as the conditional operator, which OpenCL C applies per component to vectors:
// PoCL compiles its select() builtin as an out-of-line call, which made the noise kernels much
// slower (measured: docs/performance.md), whereas ?: becomes one blend instruction. For
// the same reason fabs/fmin/fmax of realv/coordv values are written out below instead of
// calling the builtins.
#define TL_SELECT(a, b, m) ((m) ? (b) : (a))

// |x| by clearing the sign bit (exactly fabs, including -0 and NaN).
#if TL_REAL_DOUBLE
#define TL_FABS(x) TL_AS(double, TL_AS(ulong, x) & 0x7FFFFFFFFFFFFFFFul)
#else
#define TL_FABS(x) TL_AS(float, TL_AS(uint, x) & 0x7FFFFFFFu)
#endif
// fmin/fmax semantics (a NaN operand yields the other operand), for realv operands.
#define TL_FMIN(a, b) TL_SELECT((a), (b), (b) < (a) || (a) != (a))
#define TL_FMAX(a, b) TL_SELECT((a), (b), (b) > (a) || (a) != (a))

#if TL_FAST && !TL_REAL_DOUBLE
#define TL_SIN native_sin
#define TL_COS native_cos
#define TL_TAN native_tan
#define TL_SQRT native_sqrt
#define TL_EXP native_exp
#define TL_LOG native_log
#else
#define TL_SIN sin
#define TL_COS cos
#define TL_TAN tan
#define TL_SQRT sqrt
#define TL_EXP exp
#define TL_LOG log
#endif
