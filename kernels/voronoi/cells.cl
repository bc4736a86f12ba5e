// voronoi/cells.cl -- Voronoi (Worley) cell textures, exact at every jitter.
//
// The lecture notes' Voronoi diagram (docs/lectures.md, Voronoi diagrams): a cell is
// V_i = {p : rho(p, P_i) = min_k rho(p, P_k)} for a metric rho; Worley's cellular texture
// (Worley 1996, "A Cellular Texture Basis Function") puts the sites on a lattice. Sites: one
// per lattice cell (i, j), at (i + ox, j + oy) with o = 0.5 + jitter (u - 0.5),
// u, v = the low and high 16 bits of hash2(i, j, seed) / 65536 (docs/noise_spec.md section 8).
// Distances are in lattice-cell units; metrics: euclidean, manhattan, chebyshev, minkowski(e).
//
// Exactness (why the search is provably complete). Let p lie in cell c with fraction f and
// m = min(fx, 1 - fx, fy, 1 - fy). A site of a cell in ring r >= 1 (max(|a|, |b|) = r around
// c) lies at least (r - 1) + m + (1 - jitter) / 2 from p along x or y, and every metric here
// is at least the Chebyshev distance (Lp norms decrease with p, and p < 1 only adds), so all
// its sites are at distance >= B(r) = (r - 1) + m + (1 - jitter) / 2. The search scans rings
// 0 and 1 (the 3x3 block), then ring after ring while some point of the vector still has its
// target distance >= B(r): F1 for f1/cell outputs, F2 for f2 outputs, F1 + 2 edge for the edge
// pass (a point q that s_k is as near to as s_1 has 2 rho(p, q) >= d_k - d_1 by the triangle
// inequality, so rho(p, q) >= (d_k - d_1) / 2), F1 + 12 s for smooth_f1. Anything not
// scanned is provably farther. At full jitter ring 2 is needed for about 2e-4 of points (F2).
//
// Ties (jitter 0 puts many sites at equal distances): the nearest site is the one with the
// smallest distance, then the smaller lattice row, then the smaller column. It depends only on
// p, so it never differs between renders or tiles.
//
// Outputs: f1, f2, f2 - f1, edge (distance under the metric to the border of the nearest
// site's cell: the smallest distance from p to a point that another site s_k is at least as
// near to, found per s_k in closed form; below), cell
// value (a hash of the nearest cell in [0, 1)), cell id ((j mod 4096) 4096 + (i mod 4096), an
// integer below 2^24), position (the nearest site, in lattice units; texlib/voronoi.py divides
// by scale), smooth f1 (-s log sum_k exp(-d_k / s) over the sites with d_k < d_1 + 12 s).

#include "common/hash.cl"
#include "common/lattice.cl"
#include "common/powpos.cl"

#define TL_VORONOI_EUCLIDEAN 0
#define TL_VORONOI_MANHATTAN 1
#define TL_VORONOI_CHEBYSHEV 2
#define TL_VORONOI_MINKOWSKI 3

#define TL_VORONOI_F1 0
#define TL_VORONOI_F2 1
#define TL_VORONOI_F2_MINUS_F1 2
#define TL_VORONOI_EDGE 3
#define TL_VORONOI_CELL_VALUE 4
#define TL_VORONOI_CELL_ID 5
#define TL_VORONOI_POSITION 6
#define TL_VORONOI_SMOOTH_F1 7

// Rings needed in the worst case: F1 <= 2^(1/e) (the own cell's site) and F2 <= 2^(1 + 1/e)
// under minkowski(e), texlib/voronoi.py allows e >= 0.25 (F2 <= 32) and smoothness <= 4
// (F1 + 12 s <= 64), and B(r) >= r - 1, so 128 rings always suffice; the loops stop as soon
// as every point of the vector is settled, which is almost always after the 3x3 block.
#define _TL_VOR_MAX_RING 128

#if TL_W == 1
#define _TL_ANY(m) (m)
#else
#define _TL_ANY(m) any(m)
#endif

#include "voronoi/minkowski_edge.cl"

// ---- private --------------------------------------------------------------------------------

// A monotone "key" of the distance: d^2 (euclidean), d itself (the others). Minkowski is
// evaluated as d = M (1 + (m / M)^e)^(1/e) with M = max(|dx|, |dy|), m = min
// (minkowski_edge.cl): the same two powers per site as |dx|^e + |dy|^e, but nothing
// underflows (0.05^30 is below float's range, and F1 came out 0 at exponent 30).
static inline realv _tl_vor_key(realv dx, realv dy, int metric, real_t e)
{
    realv ax = TL_FABS(dx), ay = TL_FABS(dy);
    if (metric == TL_VORONOI_EUCLIDEAN)
        return dx * dx + dy * dy;
    if (metric == TL_VORONOI_MANHATTAN)
        return ax + ay;
    if (metric == TL_VORONOI_CHEBYSHEV)
        return TL_SELECT(ax, ay, ay > ax);
    realv gx, gy;  // unused: the compiler drops the gradient
    return _tl_mk_rho_grad(dx, dy, e, &gx, &gy);
}

static inline realv _tl_vor_key_of(realv d, int metric)
{
    return metric == TL_VORONOI_EUCLIDEAN ? d * d : d;
}

static inline realv _tl_vor_dist_of(realv key, int metric)
{
    return metric == TL_VORONOI_EUCLIDEAN ? sqrt(key) : key;
}

// The hash term of cell c + a along one axis (wrapped modulo the period when tiled). The ...1
// forms here take a cell every lane shares and do the same operations (the same values).
#define _TL_DEFINE_VOR_TERM(name, utype, itype, as_i, as_u)                                   \
    static inline utype name(utype c, int a, coord_t period, uint prime)                      \
    {                                                                                         \
        if (period > (coord_t)0) {                                                            \
            int per = (int)period;                                                            \
            itype w = (as_i(c) + a) % per;                                                    \
            w = TL_SELECT(w, w + per, w < 0);                                                 \
            return as_u(w) * prime;                                                           \
        }                                                                                     \
        return (c + (uint)a) * prime;                                                         \
    }
#define _TL_AS_INTV(x) TL_AS(int, x)
#define _TL_AS_UINTV(x) TL_AS(uint, x)
_TL_DEFINE_VOR_TERM(_tl_vor_term, uintv, intv, _TL_AS_INTV, _TL_AS_UINTV)
#if TL_W > 1
_TL_DEFINE_VOR_TERM(_tl_vor_term1, uint, int, as_int, as_uint)
#endif

typedef struct {
    uintv cx, cy;  // the point's cell (wrapped when tiled)
    realv fx, fy;  // its fraction
    realv m;       // min(fx, 1 - fx, fy, 1 - fy)
    uint s;        // mix(seed)
    coord_t period;
    real_t jitter;
    int track_second;  // keep the second nearest site's position (for F2's derivatives)
} _tl_vor_point;

// Site of the cell whose hash terms are tx, ty, at offset (a, b) from the point's cell,
// relative to the point's cell origin, and its hash.
#define _TL_DEFINE_VOR_SITE(name, utype, rtype, mix, to_real)                                 \
    static inline void name(const _tl_vor_point *q, utype tx, utype ty, int a, int b,         \
                            rtype *sx, rtype *sy, utype *h)                                   \
    {                                                                                         \
        *h = mix(tx ^ ty ^ q->s);                                                             \
        rtype u = to_real(*h & 0xFFFFu) * (real_t)0x1p-16;                                    \
        rtype v = to_real(*h >> 16) * (real_t)0x1p-16;                                        \
        *sx = (real_t)a + ((real_t)0.5 + q->jitter * (u - (real_t)0.5));                      \
        *sy = (real_t)b + ((real_t)0.5 + q->jitter * (v - (real_t)0.5));                      \
    }
_TL_DEFINE_VOR_SITE(_tl_vor_site_h, uintv, realv, tl_hash_mixv, _TL_TO_REALV)
#if TL_W > 1
_TL_DEFINE_VOR_SITE(_tl_vor_site_h1, uint, real_t, tl_hash_mix1, _TL_TO_REAL1)
#endif

// Site of cell (cx + a, cy + b) relative to the point's cell origin, and its hash.
static inline void _tl_vor_site(const _tl_vor_point *q, int a, int b, realv *sx, realv *sy,
                         uintv *h)
{
    _tl_vor_site_h(q, _tl_vor_term(q->cx, a, q->period, TL_PX),
                   _tl_vor_term(q->cy, b, q->period, TL_PY), a, b, sx, sy, h);
}

// Lower bound B(r) on the distance from p to any site in ring r >= 1.
static inline realv _tl_vor_bound(const _tl_vor_point *q, int r)
{
    return (real_t)(r - 1) + q->m + ((real_t)1 - q->jitter) * (real_t)0.5;
}

typedef struct {
    realv k1, k2;     // keys of the nearest and second nearest sites
    realv s1x, s1y;   // nearest site, relative to the point's cell origin
    realv s2x, s2y;   // second nearest site (kept only with the point's track_second)
    uintv h1;         // its hash
    intv t1;          // its tie key: 64 b + a (smaller row, then column, wins)
    intv a1, b1;      // its cell offset
} _tl_vor_best;

static inline void _tl_vor_consider(const _tl_vor_point *q, _tl_vor_best *best, int a, int b,
                             realv sx, realv sy, uintv h, int metric, real_t e)
{
    realv key = _tl_vor_key(sx - q->fx, sy - q->fy, metric, e);
    int tie = 64 * b + a;
    rmaskv closer = key < best->k1 || (key == best->k1 && TL_RMASK(tie < best->t1));
    intv icloser = TL_CONVERT(int, closer);
    rmaskv second = key < best->k2;
    if (q->track_second) {
        best->s2x = TL_SELECT(TL_SELECT(best->s2x, sx, second), best->s1x, closer);
        best->s2y = TL_SELECT(TL_SELECT(best->s2y, sy, second), best->s1y, closer);
    }
    best->k2 = TL_SELECT(TL_SELECT(best->k2, key, second), best->k1, closer);
    best->k1 = TL_SELECT(best->k1, key, closer);
    best->s1x = TL_SELECT(best->s1x, sx, closer);
    best->s1y = TL_SELECT(best->s1y, sy, closer);
    best->h1 = TL_SELECT(best->h1, h, icloser);
    best->t1 = TL_SELECT(best->t1, (intv)tie, icloser);
    best->a1 = TL_SELECT(best->a1, (intv)a, icloser);
    best->b1 = TL_SELECT(best->b1, (intv)b, icloser);
}

static inline void _tl_vor_visit(const _tl_vor_point *q, _tl_vor_best *best, int a, int b,
                          int metric, real_t e)
{
    realv sx, sy;
    uintv h;
    _tl_vor_site(q, a, b, &sx, &sy, &h);
    _tl_vor_consider(q, best, a, b, sx, sy, h, metric, e);
}

// The 3x3 block (rings 0 and 1), fully unrolled, each axis' hash terms computed once.
static inline void _tl_vor_block3(const _tl_vor_point *q, _tl_vor_best *best, int metric, real_t e)
{
#if TL_W > 1
    // Lanes in one cell (neighbouring pixels, where cells are wider than a vector): the 9
    // sites are every lane's, so they are hashed and placed once, in scalar code doing the
    // vector code's operations (the ...1 twins: the same bits); only the distances are per
    // lane.
    if (tl_lanes_equal(q->cx) && tl_lanes_equal(q->cy)) {
        uint tx1[3], ty1[3];
        for (int k = 0; k < 3; ++k) {
            tx1[k] = _tl_vor_term1(_TL_LANE0(q->cx), k - 1, q->period, TL_PX);
            ty1[k] = _tl_vor_term1(_TL_LANE0(q->cy), k - 1, q->period, TL_PY);
        }
#pragma unroll
        for (int b = -1; b <= 1; ++b) {
#pragma unroll
            for (int a = -1; a <= 1; ++a) {
                real_t sx, sy;
                uint h;
                _tl_vor_site_h1(q, tx1[a + 1], ty1[b + 1], a, b, &sx, &sy, &h);
                _tl_vor_consider(q, best, a, b, (realv)(sx), (realv)(sy), (uintv)(h), metric,
                                 e);
            }
        }
        return;
    }
#endif
    uintv tx[3], ty[3];
    for (int k = 0; k < 3; ++k) {
        tx[k] = _tl_vor_term(q->cx, k - 1, q->period, TL_PX);
        ty[k] = _tl_vor_term(q->cy, k - 1, q->period, TL_PY);
    }
#pragma unroll
    for (int b = -1; b <= 1; ++b) {
#pragma unroll
        for (int a = -1; a <= 1; ++a) {
            realv sx, sy;
            uintv h;
            _tl_vor_site_h(q, tx[a + 1], ty[b + 1], a, b, &sx, &sy, &h);
            _tl_vor_consider(q, best, a, b, sx, sy, h, metric, e);
        }
    }
}

// for each cell (a, b) of ring r (max(|a|, |b|) = r; r = 0: the point's own cell): the top
// and bottom rows whole, the rows between only at a = -r and a = r.
#define _TL_VOR_FOR_RING(r, a, b)                                                              \
    for (int b = -(r); b <= (r); ++b)                                                          \
        for (int a = -(r), _step = (b == -(r) || b == (r) || (r) == 0) ? 1 : 2 * (r);           \
             a <= (r); a += _step)

// Visit every cell of ring r.
static inline void _tl_vor_ring(const _tl_vor_point *q, _tl_vor_best *best, int r, int metric,
                         real_t e)
{
    _TL_VOR_FOR_RING(r, a, b) {
        _tl_vor_visit(q, best, a, b, metric, e);
    }
}

// Distance under L-infinity from p to the closed region where s_k is at least as near as s_1,
// with (px, py) = p - s_1 and (dx, dy) = s_k - s_1. The plane's symmetries (swapping the axes,
// mirroring them) keep L-infinity and bring d to dx >= |dy|, dx > 0, dy >= 0. There the
// bisector max(|x|, |y|) = max(|x - dx|, |y - dy|) is a polyline: the vertical segment
// x = dx/2, dy - dx/2 <= y <= dx/2 (where both distances are horizontal), the ray from
// (dx/2, dx/2) along (-1, 1) and the ray from (dx/2, dy - dx/2) along (1, -1) (where one
// distance is vertical: on them it grows as fast as the other). The distance to a segment
// x = h, y in [lo, hi] is max(|px - h|, distance of py to [lo, hi]); to a 45-degree ray it is
// |px + py - c| / 2 (c the ray's x + y) when the nearest point of its line is on the ray, and
// never less than to the ray's start (a segment end) otherwise. When dy = 0 the two sites tie
// on two whole wedges |y| >= max(|x|, |x - dx|), bounded by both mirror images of the rays:
// both are taken, and points inside a wedge are at distance 0 (tested geometrically: their
// two float distances may round apart). `flat` says whether the smaller component of d is 0
// in exact arithmetic (the caller decides it exactly; rounded positions may miss it).
static inline realv _tl_vor_edge_linf(realv px, realv py, realv dx, realv dy, rmaskv flat)
{
    rmaskv swap = TL_FABS(dy) > TL_FABS(dx);
    realv t = px;
    px = TL_SELECT(px, py, swap);
    py = TL_SELECT(py, t, swap);
    t = dx;
    dx = TL_SELECT(dx, dy, swap);
    dy = TL_SELECT(dy, t, swap);
    px = TL_SELECT(px, -px, dx < (real_t)0);
    py = TL_SELECT(py, -py, dy < (real_t)0);
    dx = TL_FABS(dx);
    dy = TL_SELECT(TL_FABS(dy), (realv)((real_t)0), flat);
    const realv inf = (realv)((real_t)INFINITY);
    realv h = (real_t)0.5 * dx;
    realv off = TL_FMAX(TL_FMAX(dy - h - py, py - h), (realv)((real_t)0));
    realv dist = TL_FMAX(TL_FABS(px - h), off);
    realv s = px + py, m = px - py;
    dist = TL_FMIN(dist, TL_SELECT(inf, (real_t)0.5 * TL_FABS(s - dx), py > px));
    dist = TL_FMIN(dist, TL_SELECT(inf, (real_t)0.5 * TL_FABS(s - dy), m > dx - dy));
    dist = TL_FMIN(dist, TL_SELECT(inf, (real_t)0.5 * TL_FABS(m - dx), flat && -py > px));
    dist = TL_FMIN(dist, TL_SELECT(inf, (real_t)0.5 * TL_FABS(m), flat && s > dx));
    rmaskv wedge = flat && TL_FABS(py) >= TL_FMAX(TL_FABS(px), TL_FABS(px - dx));
    return TL_SELECT(dist, (realv)((real_t)0), wedge);
}

// Distance under the metric from p to the region where s_k is at least as near as s_1 (the
// border of s_1's cell is where the nearest of these regions begins). Euclidean: the bisector
// is a line, (|p - s_k|^2 - |p - s_1|^2) / (2 |s_k - s_1|) away. Manhattan: u = x + y,
// v = x - y maps L1 isometrically onto L-infinity (|x| + |y| = max(|u|, |v|)).
static inline realv _tl_vor_edge_distance(realv px, realv py, realv dx, realv dy, realv key_k,
                                   realv key_1, int metric, rmaskv flat)
{
    if (metric == TL_VORONOI_EUCLIDEAN)
        return (key_k - key_1) / ((real_t)2 * sqrt(dx * dx + dy * dy));
    if (metric == TL_VORONOI_MANHATTAN)
        return _tl_vor_edge_linf(px + py, px - py, dx + dy, dx - dy, flat);
    return _tl_vor_edge_linf(px, py, dx, dy, flat);
}

// Whether the chebyshev (or, for manhattan, the rotated) offset d = s_k - s_1 has a zero
// component in exact arithmetic: the tie wedges exist exactly then. Chebyshev: dx = 0 only
// for a site in the same column with the same hash offset, and both then round alike, so the
// float test is exact. Manhattan: |dx| = |dy| with dx = da + j du / 2^16 (da the cell offset,
// du the 16-bit hash offset), decided as n 2^16 + j m = 0 (n = da +- db, m = du +- dv): one
// rounding never turns 0 into anything else, so exact ties always pass; only a nonzero
// |dx| - |dy| below that rounding (1.2e-7 cells in float, 2e-16 in double) could pass too.
// Rounded site positions missed ties at non-dyadic jitter (the edge jumped by up to 0.03
// cells across a lattice line, caught in review).
static inline rmaskv _tl_vor_flat(const _tl_vor_point *q, const _tl_vor_best *best, int a, int b,
                           uintv h, realv ex, realv ey, int metric)
{
    if (metric != TL_VORONOI_MANHATTAN)
        return ex == (real_t)0 || ey == (real_t)0;
    intv da = (intv)a - best->a1, db = (intv)b - best->b1;
    intv du = TL_AS(int, h & 0xFFFFu) - TL_AS(int, best->h1 & 0xFFFFu);
    intv dv = TL_AS(int, h >> 16) - TL_AS(int, best->h1 >> 16);
    realv along = TL_REAL(da + db) * (real_t)65536 + q->jitter * TL_REAL(du + dv);
    realv across = TL_REAL(da - db) * (real_t)65536 + q->jitter * TL_REAL(du - dv);
    return TL_RMASK(along == (real_t)0 || across == (real_t)0);
}

// Edge pass: the smallest distance from p to the region of the nearest site and another
// site of ring r (0 where they tie at p: p is on the border).
static inline void _tl_vor_edge_ring(const _tl_vor_point *q, const _tl_vor_best *best, int r,
                              int metric, realv *edge)
{
    _TL_VOR_FOR_RING(r, a, b) {
        realv sx, sy;
        uintv h;
        _tl_vor_site(q, a, b, &sx, &sy, &h);
        rmaskv other = TL_RMASK((intv)(64 * b + a) != best->t1);
        realv key = _tl_vor_key(sx - q->fx, sy - q->fy, metric, (real_t)1);
        realv ex = sx - best->s1x, ey = sy - best->s1y;
        realv bis = _tl_vor_edge_distance(q->fx - best->s1x, q->fy - best->s1y, ex, ey, key,
                                          best->k1, metric,
                                          _tl_vor_flat(q, best, a, b, h, ex, ey, metric));
        bis = TL_SELECT(bis, (realv)((real_t)0), key <= best->k1);
        *edge = TL_SELECT(*edge, bis, other && bis < *edge);
    }
}

// One site of the minkowski edge pass: its offset from s_1, the distance from p to the
// midpoint of the two (on their bisector), and its lower bound (d_k - d_1) / 2 (INFINITY for
// s_1 itself); a tie at p (d_k <= d_1) sets E to 0, since p is then on the border.
static inline realv _tl_vor_mink_site(const _tl_vor_point *q, const _tl_vor_best *best, int a, int b,
                               real_t e, realv d1, realv *dx, realv *dy, realv *mid, realv *E)
{
    realv sx, sy;
    uintv h;
    _tl_vor_site(q, a, b, &sx, &sy, &h);
    rmaskv other = TL_RMASK((intv)(64 * b + a) != best->t1);
    realv dk = _tl_vor_key(sx - q->fx, sy - q->fy, TL_VORONOI_MINKOWSKI, e);
    realv mx = (real_t)0.5 * (sx + best->s1x), my = (real_t)0.5 * (sy + best->s1y);
    *mid = _tl_vor_key(mx - q->fx, my - q->fy, TL_VORONOI_MINKOWSKI, e);
    *E = TL_SELECT(*E, (realv)((real_t)0), other && dk <= d1);
    *dx = sx - best->s1x;
    *dy = sy - best->s1y;
    return TL_SELECT((realv)((real_t)INFINITY), (real_t)0.5 * (dk - d1), other);
}

// Lower E to the distance to the border with the site at offset (dx, dy) where `need`.
static inline void _tl_vor_mink_search(const _tl_vor_point *q, const _tl_vor_best *best, real_t e,
                                realv dx, realv dy, rmaskv need, realv *E)
{
    realv bound = TL_SELECT((realv)((real_t)1), *E, *E > (real_t)0);  // E = 0: not needed
    realv dist = _tl_vor_edge_minkowski(q->fx - best->s1x, q->fy - best->s1y, dx, dy, e,
                                        bound);
    *E = TL_SELECT(*E, TL_FMIN(*E, dist), need);
}

// Edge pass under minkowski(e), 1 < e <= 32. Every bisector holds the midpoint of its two
// sites, so the nearest midpoint of s_1 and a 3x3 site bounds the edge from above (E). Then
// the 3x3 sites get the one-dimensional search of minkowski_edge.cl in the order of their
// lower bounds (d_k - d_1) / 2, each point of the vector taking its own next site, until no
// point has a site left below its E; then the rings beyond, while B(r) < d_1 + 2 E.
static inline realv _tl_vor_edge_minkowski_pass(const _tl_vor_point *q, const _tl_vor_best *best,
                                         real_t e, realv d1)
{
    const realv inf = (realv)((real_t)INFINITY);
    realv E = inf;
    realv ox[9], oy[9], low[9];
    for (int i = 0; i < 9; ++i) {  // the 3x3 block
        realv mid;
        low[i] =
            _tl_vor_mink_site(q, best, i % 3 - 1, i / 3 - 1, e, d1, &ox[i], &oy[i], &mid, &E);
        E = TL_SELECT(E, TL_FMIN(E, mid), low[i] < inf);
    }
    for (int j = 0; j < 9; ++j) {
        realv lb = low[0], dx = ox[0], dy = oy[0];
        intv at = (intv)0;
        for (int i = 1; i < 9; ++i) {
            rmaskv lower = low[i] < lb;
            lb = TL_SELECT(lb, low[i], lower);
            dx = TL_SELECT(dx, ox[i], lower);
            dy = TL_SELECT(dy, oy[i], lower);
            at = TL_SELECT(at, (intv)i, TL_CONVERT(int, lower));
        }
        rmaskv need = lb < E;
        if (!_TL_ANY(need))
            break;
        for (int i = 0; i < 9; ++i)
            low[i] = TL_SELECT(low[i], inf, TL_RMASK(at == i));
        _tl_vor_mink_search(q, best, e, dx, dy, need, &E);
    }
    for (int r = 2; r < _TL_VOR_MAX_RING; ++r) {
        if (!_TL_ANY(d1 + (real_t)2 * E >= _tl_vor_bound(q, r)))
            break;
        _TL_VOR_FOR_RING(r, a, b) {
            realv dx, dy, mid;  // mid: unused here, dropped by the compiler
            realv lb = _tl_vor_mink_site(q, best, a, b, e, d1, &dx, &dy, &mid, &E);
            rmaskv need = lb < E;
            if (_TL_ANY(need))
                _tl_vor_mink_search(q, best, e, dx, dy, need, &E);
        }
    }
    return E;
}

// Smooth-F1 pass: sum of exp(-(d_k - d1) / s) over the sites of ring r with d_k < cut.
static inline void _tl_vor_smooth_ring(const _tl_vor_point *q, int r, int metric, real_t e,
                                real_t smoothness, realv d1, realv cut, realv *sum)
{
    _TL_VOR_FOR_RING(r, a, b) {
        realv sx, sy;
        uintv h;
        _tl_vor_site(q, a, b, &sx, &sy, &h);
        realv dk = _tl_vor_dist_of(_tl_vor_key(sx - q->fx, sy - q->fy, metric, e), metric);
        realv term = TL_EXP(-(dk - d1) / smoothness);
        *sum += TL_SELECT((realv)((real_t)0), term, dk < cut);
    }
}

// The exact nearest (and second nearest) site search of the header; with track_second it
// also keeps the second nearest site's position.
static inline void _tl_vor_search(coordv px, coordv py, uint seed, coord_t period, real_t jitter,
                           real_t exponent, int metric, int need_f2, int track_second,
                           _tl_vor_point *q, _tl_vor_best *best)
{
    q->track_second = track_second;
    uintv n0, n1;
    tl_lattice2(px, period, &q->cx, &n0, &q->fx);
    tl_lattice2(py, period, &q->cy, &n1, &q->fy);
    q->m = TL_FMIN(TL_FMIN(q->fx, (real_t)1 - q->fx), TL_FMIN(q->fy, (real_t)1 - q->fy));
    q->s = tl_hash_mix1(seed);
    q->period = period;
    q->jitter = jitter;
    const realv inf = (realv)((real_t)INFINITY);
    best->k1 = best->k2 = inf;
    best->s1x = best->s1y = best->s2x = best->s2y = (realv)((real_t)0);
    best->h1 = (uintv)0u;
    best->t1 = (intv)(1 << 20);
    best->a1 = best->b1 = (intv)0;
    _tl_vor_block3(q, best, metric, exponent);
    for (int r = 2; r < _TL_VOR_MAX_RING; ++r) {
        realv target = need_f2 ? best->k2 : best->k1;
        if (!_TL_ANY(target >= _tl_vor_key_of(_tl_vor_bound(q, r), metric)))
            break;
        _tl_vor_ring(q, best, r, metric, exponent);
    }
}

// ---- public ---------------------------------------------------------------------------------

// The gradient, with respect to the point, of its distance under `metric` to a site at
// (dx, dy) = point - site and distance d: euclidean (dx, dy) / d; manhattan the signs;
// chebyshev the sign along the dominant axis; minkowski(e) sign |.|^(e-1) / d^(e-1) (each
// component of grad (|dx|^e + |dy|^e)^(1/e)). 0 where d = 0, where it is not defined.
static inline void _tl_vor_distance_gradient(realv dx, realv dy, realv d, int metric, real_t e,
                                             realv *gx, realv *gy)
{
    const realv zero = (realv)((real_t)0), one = (realv)((real_t)1);
    const realv sx = TL_SELECT(TL_SELECT(zero, one, dx > zero), -one, dx < zero);
    const realv sy = TL_SELECT(TL_SELECT(zero, one, dy > zero), -one, dy < zero);
    const realv ax = TL_FABS(dx), ay = TL_FABS(dy);
    const rmaskv defined = d > zero;
    const realv safe_d = TL_SELECT(one, d, defined);
    if (metric == TL_VORONOI_EUCLIDEAN) {
        *gx = dx / safe_d;
        *gy = dy / safe_d;
    } else if (metric == TL_VORONOI_MANHATTAN) {
        *gx = sx;
        *gy = sy;
    } else if (metric == TL_VORONOI_CHEBYSHEV) {
        const rmaskv along_x = ax >= ay;
        *gx = TL_SELECT(zero, sx, along_x);
        *gy = TL_SELECT(sy, zero, along_x);
    } else {
        // (|c| / d)^(e - 1), with |c| <= d, so nothing overflows; 0 where c = 0 (for
        // e < 1 a cusp there, where the distance has no derivative)
        *gx = TL_SELECT(zero, sx * tl_pow_pos(ax / safe_d, e - (real_t)1), ax > zero);
        *gy = TL_SELECT(zero, sy * tl_pow_pos(ay / safe_d, e - (real_t)1), ay > zero);
    }
    *gx = TL_SELECT(zero, *gx, defined);
    *gy = TL_SELECT(zero, *gy, defined);
}

// A scalar Voronoi output (everything but position) at lattice positions (px, py).
// Distances (F1, F2, F2 - F1, edge, smooth F1) are NaN at a NaN position, like the noises'
// values; the cell's hash and id take the cell the lattice gives a NaN (cell 0).
#define _TL_VOR_LOST(q) ((q).fx != (q).fx || (q).fy != (q).fy)
#define _TL_VOR_NAN_AT_NAN(q, v) TL_SELECT((v), (realv)((real_t)NAN), _TL_VOR_LOST(q))
TL_INLINE realv _tl_voronoi2_value(const _tl_vor_point *qp, const _tl_vor_best *bp,
                                   coord_t period, real_t exponent, real_t smoothness,
                                   int metric, int output)
{
    const _tl_vor_point q = *qp;
    const _tl_vor_best best = *bp;
    realv d1 = _tl_vor_dist_of(best.k1, metric);
    if (output == TL_VORONOI_F1)
        return d1;
    if (output == TL_VORONOI_F2)
        return _tl_vor_dist_of(best.k2, metric);
    if (output == TL_VORONOI_F2_MINUS_F1)
        return _tl_vor_dist_of(best.k2, metric) - d1;
    if (output == TL_VORONOI_CELL_VALUE)
        return tl_hash_unit(tl_hash_mixv(best.h1 ^ 0x5BD1E995u));
    if (output == TL_VORONOI_CELL_ID) {
        // the point's cell is already wrapped when tiled; its neighbour may step outside
        uintv ci = q.cx + TL_AS(uint, best.a1), cj = q.cy + TL_AS(uint, best.b1);
        if (period > (coord_t)0) {
            int per = (int)period;
            intv wi = TL_AS(int, ci) % per, wj = TL_AS(int, cj) % per;
            ci = TL_AS(uint, TL_SELECT(wi, wi + per, wi < 0));
            cj = TL_AS(uint, TL_SELECT(wj, wj + per, wj < 0));
        }
        return TL_REAL(((cj & 0xFFFu) << 12) | (ci & 0xFFFu));
    }
    if (output == TL_VORONOI_EDGE && metric == TL_VORONOI_MINKOWSKI)
        return _tl_vor_edge_minkowski_pass(&q, &best, exponent, d1);
    if (output == TL_VORONOI_EDGE) {
        realv edge = (realv)((real_t)INFINITY);
        for (int r = 0; r < _TL_VOR_MAX_RING; ++r) {
            if (r >= 2 && !_TL_ANY(d1 + (real_t)2 * edge >= _tl_vor_bound(&q, r)))
                break;
            _tl_vor_edge_ring(&q, &best, r, metric, &edge);
        }
        return edge;
    }
    // smooth f1: d1 - s log sum_k exp(-(d_k - d1) / s) over the sites with d_k < d1 + 12 s
    if (smoothness <= (real_t)0)
        return d1;
    realv sum = (realv)((real_t)0), cut = d1 + (real_t)12 * smoothness;
    for (int r = 0; r < _TL_VOR_MAX_RING; ++r) {
        if (r >= 2 && !_TL_ANY(cut >= _tl_vor_bound(&q, r)))
            break;
        _tl_vor_smooth_ring(&q, r, metric, exponent, smoothness, d1, cut, &sum);
    }
    return d1 - smoothness * TL_LOG(sum);
}

TL_INLINE realv tl_voronoi2(coordv px, coordv py, uint seed, coord_t period, real_t jitter,
                            real_t exponent, real_t smoothness, int metric, int output)
{
    _tl_vor_point q;
    _tl_vor_best best;
    int need_f2 = output == TL_VORONOI_F2 || output == TL_VORONOI_F2_MINUS_F1;
    _tl_vor_search(px, py, seed, period, jitter, exponent, metric, need_f2, 0, &q, &best);
    const realv v = _tl_voronoi2_value(&q, &best, period, exponent, smoothness, metric, output);
    if (output == TL_VORONOI_CELL_VALUE || output == TL_VORONOI_CELL_ID)
        return v;
    return _TL_VOR_NAN_AT_NAN(q, v);
}

// The nearest site's position in lattice units (coordinate precision): floor(p) + offset.
TL_INLINE void tl_voronoi2_position(coordv px, coordv py, uint seed, coord_t period,
                                    real_t jitter, real_t exponent, int metric, coordv *sx,
                                    coordv *sy)
{
    _tl_vor_point q;
    _tl_vor_best best;
    _tl_vor_search(px, py, seed, period, jitter, exponent, metric, 0, 0, &q, &best);
    *sx = tl_floor_coord(px) + TL_COORD(_TL_VOR_NAN_AT_NAN(q, best.s1x));
    *sy = tl_floor_coord(py) + TL_COORD(_TL_VOR_NAN_AT_NAN(q, best.s1y));
}

// F1, F2 or F2 - F1 at lattice positions (px, py) with the bits of tl_voronoi2, and into
// d[0], d[1] its partial derivatives with respect to px and py (lattice units): each
// distance is differentiable where its site is unique (away from the cells' borders for F1,
// and from the borders of the second-order cells for F2), with the gradient of the metric's
// distance to that site (_tl_vor_distance_gradient).
TL_INLINE realv tl_voronoi2_d(coordv px, coordv py, uint seed, coord_t period, real_t jitter,
                              real_t exponent, real_t smoothness, int metric, int output,
                              realv *d)
{
    _tl_vor_point q;
    _tl_vor_best best;
    const int need_f2 = output != TL_VORONOI_F1;
    _tl_vor_search(px, py, seed, period, jitter, exponent, metric, need_f2, need_f2, &q, &best);
    const realv v = _tl_voronoi2_value(&q, &best, period, exponent, smoothness, metric, output);
    realv g1x, g1y, g2x, g2y;
    _tl_vor_distance_gradient(q.fx - best.s1x, q.fy - best.s1y,
                              _tl_vor_dist_of(best.k1, metric), metric, exponent, &g1x, &g1y);
    _tl_vor_distance_gradient(q.fx - best.s2x, q.fy - best.s2y,
                              _tl_vor_dist_of(best.k2, metric), metric, exponent, &g2x, &g2y);
    if (output == TL_VORONOI_F1) {
        d[0] = g1x;
        d[1] = g1y;
    } else if (output == TL_VORONOI_F2) {
        d[0] = g2x;
        d[1] = g2y;
    } else {
        d[0] = g2x - g1x;
        d[1] = g2y - g1y;
    }
    d[0] = _TL_VOR_NAN_AT_NAN(q, d[0]);
    d[1] = _TL_VOR_NAN_AT_NAN(q, d[1]);
    return _TL_VOR_NAN_AT_NAN(q, v);
}
