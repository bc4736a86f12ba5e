// common/powpos.cl -- x^e for x >= 0, written out so that it vectorises.
//
// PoCL compiles pow() as an out-of-line call per lane, which made Minkowski Voronoi (two pow
// per site visited) far slower than the Euclidean metric; this inline version is much faster
// (measured: docs/performance.md). tl_pow_pos computes exp2(e log2 x) inline in the field's
// vector type:
//   log2 x = k + log2 m with x = 2^k m, m in [sqrt(1/2), sqrt(2)), and
//   log2 m = (2 / ln 2) atanh(z), z = (m - 1) / (m + 1), |z| < 0.172, by its series to z^9
//   (the next term is below 1e-9 of the sum);
//   2^t = 2^n 2^f with n = round(t), |f| <= 1/2, 2^f by its Taylor series to f^7.
// In the Minkowski kernel its errors against a float64 reference stay within 3e-8 of those
// with PoCL's pow (exponents 0.5 to 8: the distances' own conditioning dominates). x = 0
// gives 0; +inf and NaN give themselves; results below 2^-126 flush to 0 (no denormals).
// precision="float64" keeps the builtin pow.

#if TL_REAL_DOUBLE
TL_INLINE realv tl_pow_pos(realv x, real_t e)
{
    return pow(x, (realv)e);
}
#else
TL_INLINE realv tl_pow_pos(realv x, real_t e)
{
    const uintv bits = TL_AS(uint, x);
    intv k = TL_AS(int, bits >> 23) - 127;
    realv m = TL_AS(float, (bits & 0x007FFFFFu) | 0x3F800000u);  // [1, 2)
    const rmaskv high = m > 1.41421356f;
    m = TL_SELECT(m, 0.5f * m, high);
    k = TL_SELECT(k, k + 1, high);
    const realv z = (m - 1.0f) / (m + 1.0f), z2 = z * z;
    const realv series =
        2.8853900817779268f +
        z2 * (0.9617966939259757f +
              z2 * (0.5770780163555853f + z2 * (0.4121985831111324f + z2 * 0.3205988980f)));
    realv t = e * (TL_REAL(k) + z * series);
    const rmaskv tiny = t < -126.0f;
    t = TL_SELECT(t, (realv)127.0f, t > 127.0f);
    t = TL_SELECT(t, (realv)0.0f, tiny);
    // n = round(t) from the bits of t + 1.5 2^23 (relaxed math would fold (t + M) - M to t)
    const intv n = TL_AS(int, t + 0x1.8p23f) - 0x4B400000;
    const realv f = t - TL_REAL(n);
    const realv p =
        1.0f +
        f * (0.6931471805599453f +
             f * (0.2402265069591007f +
                  f * (0.05550410866482158f +
                       f * (0.009618129107628477f +
                            f * (0.0013333558146428443f +
                                 f * (1.5403530393381606e-4f + f * 1.5252733804059840e-5f))))));
    realv r = p * TL_AS(float, (n + 127) << 23);
    r = TL_SELECT(r, (realv)0.0f, tiny || x == 0.0f);
    return TL_SELECT(r, x, bits >= 0x7F800000u);  // +inf, NaN
}
#endif
