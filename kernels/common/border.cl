// common/border.cl -- border (boundary extension) modes, one meaning everywhere in texlib.
//
// The names and meanings are scipy.ndimage's (filters), extending "a b c d" past its ends:
//   TL_BORDER_REFLECT   d c b a | a b c d | d c b a   edge sample repeated (half-sample
//                       symmetric): numpy.pad "symmetric", OpenCV BORDER_REFLECT, GL
//                       MIRRORED_REPEAT. Period 2n.
//   TL_BORDER_MIRROR    d c b | a b c d | c b a       edge sample not repeated (whole-sample
//                       symmetric): numpy.pad "reflect", OpenCV BORDER_REFLECT_101 (its
//                       BORDER_DEFAULT). Period 2n - 2; a single sample (n = 1) repeats.
//   TL_BORDER_NEAREST   a a a | a b c d | d d d       numpy.pad "edge", OpenCV BORDER_REPLICATE,
//                       GL CLAMP_TO_EDGE.
//   TL_BORDER_WRAP      b c d | a b c d | a b c       periodic: numpy.pad "wrap", OpenCV
//                       BORDER_WRAP, GL REPEAT (scipy's interpolation functions call it
//                       "grid-wrap"). Tileable textures stay tileable.
//   TL_BORDER_CONSTANT  k k k | a b c d | k k k       the value cval: numpy.pad "constant",
//                       OpenCV BORDER_CONSTANT (scipy's interpolation "grid-constant").
// The periodic extensions hold for every index, however far outside (a kernel radius larger
// than the image is handled exactly as scipy.ndimage does; measured for n = 1..6 and offsets
// up to 20). texlib/filters.py mirrors these values in the IntEnum ``Border``.

#define TL_BORDER_REFLECT 0
#define TL_BORDER_MIRROR 1
#define TL_BORDER_NEAREST 2
#define TL_BORDER_WRAP 3
#define TL_BORDER_CONSTANT 4

// ---- public device functions --------------------------------------------------------------

// The sample index in [0, n) that index i (any int) reads under `mode`, or -1 where the mode
// is TL_BORDER_CONSTANT and i lies outside [0, n) (the caller then uses cval). n >= 1.
static inline int tl_border_index(int i, int n, int mode)
{
    if (i >= 0 && i < n)
        return i;
    if (mode == TL_BORDER_NEAREST)
        return i < 0 ? 0 : n - 1;
    if (mode == TL_BORDER_CONSTANT)
        return -1;
    if (mode == TL_BORDER_WRAP) {
        int m = i % n;
        return m < 0 ? m + n : m;
    }
    if (mode == TL_BORDER_MIRROR) {
        if (n == 1)
            return 0;
        int p = 2 * n - 2;
        int m = i % p;
        m = m < 0 ? m + p : m;
        return m >= n ? p - m : m;
    }
    // TL_BORDER_REFLECT
    int p = 2 * n;
    int m = i % p;
    m = m < 0 ? m + p : m;
    return m >= n ? p - 1 - m : m;
}
