// voronoi/minkowski_edge.cl -- distance to the border between two Voronoi sites under a
// Minkowski norm rho(v) = (|vx|^e + |vy|^e)^(1/e), 1 < e <= 32 (cells.cl calls it).
//
// The problem: p is nearer to s_1 than to s_k; find min rho(q - p) over the region
// R_k = {q : rho(q - s_k) <= rho(q - s_1)}. Its border, the bisector, is a curve with no
// closed form, so the distance is a one-dimensional minimisation along it. What makes it
// tractable:
//
// 1. Lines parallel to d = s_k - s_1 cross the bisector exactly once. Along q(s) = c + s d,
//    g(s) = rho(q - s_1) - rho(q - s_k) = phi(s) - phi(s - 1) with phi(s) = rho(c - s_1 + s d)
//    convex, so g never decreases (strictly, for 1 < e < inf). In the frame of the midpoint,
//    s along u = d / |d| and w along n = (-uy, ux), the bisector is the graph s = beta(w), and
//    beta(w) is the root of a monotone function of s on the line w: Newton steps kept inside
//    a bracket that every evaluation narrows (bisection when a step leaves it). The sign test
//    uses G = sum_i |A_i|^e - |B_i|^e (A = q - s_1, B = q - s_k) scaled by their largest
//    component: it has g's sign, and rho(A) - rho(B) itself cancels to rounding noise at
//    large e. The Newton value is g ~ M G (rho_A + rho_B) / (e (S_A + S_B)) (first order in
//    G, exact at the root), its slope g_s = (grad rho(A) - grad rho(B)) . u.
// 2. H(w) = rho(q(w) - p) with q(w) = (beta(w), w) is the distance to the bisector point on
//    line w, and H'(w) = grad rho(q - p) . (beta' u + n) with beta' = -g_w / g_s (implicit
//    function theorem). Only lines with |w - w_p| <= sqrt(2) E can hold a point nearer than
//    the current bound E (rho >= L-inf >= L2 / sqrt(2)), and only s within sqrt(2) E of p.
// 3. The minimum: a coarse sweep of N lines over that range (N grows as e nears 1, where the
//    bisector's bends sharpen: N = clamp(8 / (e - 1), 16, 128) rounded up to odd, so that the
//    middle line passes through p), then a fine sweep of 9 lines over the two coarse intervals
//    beside the best line (it separates pairs of nearby minima that one interval can hide),
//    and for e < 2 a sweep of 9 lines around each place where the bisector crosses one of
//    the axis-parallel lines through s_1 and s_k (the bends lie near those crossings:
//    _tl_mk_kink_w). From each sweep the two most promising brackets that provably hold a
//    minimum of H (_tl_mk_holds_min; ranked by where the end tangents cross) are refined:
//    Illinois steps on H' (regula falsi that halves a stale end) while H' changes sign,
//    bisection otherwise, to 1e-6 cells in w.
//
// Every value returned is rho(q - p) for a q found on the bisector (or E), so the answer is
// never below the true distance by more than the root's rounding; it can be above it only
// if the sweeps miss a minimum. That is a sampling argument, not a proof. Against a float64
// brute force that solves 1025 lines per site pair and refines every sampled local minimum
// (tests/reference/voronoi.py), over 1500 random points for each of exponents 1.02, 1.1,
// 1.2, 1.25, 1.5, 2.5, 6, 20, 32 at jitter 1 and 0.5: max error 2e-6 (float32). Each sweep
// and refinement above was added for a miss that those runs found (up to 2e-3 cells at
// exponent 1.1 with the coarse sweep alone). Cost: pow() dominates (about 1000 calls per
// point), so this edge is far slower than the euclidean one (measured: docs/performance.md).

// rho(v) and its gradient (gx, gy), from M = max |v_i| and r = min / M: rho = M (1 + r^e)^(1/e),
// d rho / d v_big = (1 + r^e)^(1/e - 1), d rho / d v_small = r^(e-1) (1 + r^e)^(1/e - 1).
static inline realv _tl_mk_rho_grad(realv vx, realv vy, real_t e, realv *gx, realv *gy)
{
    realv ax = TL_FABS(vx), ay = TL_FABS(vy);
    rmaskv xbig = ax >= ay;
    realv big = TL_SELECT(ay, ax, xbig), small = TL_SELECT(ax, ay, xbig);
    realv r = TL_SELECT(small / big, (realv)((real_t)0), big == (real_t)0);
    realv t = tl_pow_pos(r, e);
    realv s = (real_t)1 + t;
    realv root = tl_pow_pos(s, (real_t)1 / e);
    realv dbig = root / s;
    realv dsmall = TL_SELECT(t / r, (realv)((real_t)0), r == (real_t)0) * dbig;
    realv mx = TL_SELECT(dsmall, dbig, xbig), my = TL_SELECT(dbig, dsmall, xbig);
    *gx = TL_SELECT(mx, -mx, vx < (real_t)0);
    *gy = TL_SELECT(my, -my, vy < (real_t)0);
    return big * root;
}

// sign(v) |v|^(e-1) / rho^(e-1) for one component, from P = (|v| / M)^e, a = |v| / M and
// rho / M = S^(1/e) (so rho^(e-1) / M^(e-1) = S / S^(1/e)).
static inline realv _tl_mk_grad1(realv v, realv P, realv a, realv S, realv root)
{
    realv m = TL_SELECT((P / a) * (root / S), (realv)((real_t)0), a == (real_t)0);
    return TL_SELECT(m, -m, v < (real_t)0);
}

typedef struct {
    realv L, ux, uy;   // |d| and u = d / |d|
    realv cx, cy;      // p relative to the midpoint of the two sites
    realv sp, wp;      // p in the (s, w) frame
    realv lo, hi;      // s bracket of the relevant points: sp -+ sqrt(2) E
    realv cx0, cy0;    // the midpoint relative to s_1
    real_t e;
} _tl_mk_pair;

// At q = (s, w): sign function G, Newton value g, and the slopes g_s, g_w of point 1.
static inline void _tl_mk_eval(const _tl_mk_pair *k, realv s, realv w, realv *G, realv *g, realv *gs,
                        realv *gw)
{
    const real_t e = k->e;
    realv h = (real_t)0.5 * k->L;
    realv Ax = (s + h) * k->ux - w * k->uy, Ay = (s + h) * k->uy + w * k->ux;
    realv Bx = (s - h) * k->ux - w * k->uy, By = (s - h) * k->uy + w * k->ux;
    realv M = TL_FMAX(TL_FMAX(TL_FABS(Ax), TL_FABS(Ay)), TL_FMAX(TL_FABS(Bx), TL_FABS(By)));
    realv aAx = TL_FABS(Ax) / M, aAy = TL_FABS(Ay) / M, aBx = TL_FABS(Bx) / M,
          aBy = TL_FABS(By) / M;
    realv pAx = tl_pow_pos(aAx, e), pAy = tl_pow_pos(aAy, e);
    realv pBx = tl_pow_pos(aBx, e), pBy = tl_pow_pos(aBy, e);
    realv SA = pAx + pAy, SB = pBx + pBy;
    realv rA = tl_pow_pos(SA, (real_t)1 / e), rB = tl_pow_pos(SB, (real_t)1 / e);
    *G = (pAx - pBx) + (pAy - pBy);
    *g = M * *G * (rA + rB) / (e * (SA + SB));
    realv dx = _tl_mk_grad1(Ax, pAx, aAx, SA, rA) - _tl_mk_grad1(Bx, pBx, aBx, SB, rB);
    realv dy = _tl_mk_grad1(Ay, pAy, aAy, SA, rA) - _tl_mk_grad1(By, pBy, aBy, SB, rB);
    *gs = dx * k->ux + dy * k->uy;
    *gw = dy * k->ux - dx * k->uy;
}

#if TL_REAL_DOUBLE
#define _TL_MK_TOL 1e-12
#else
#define _TL_MK_TOL 1e-6f
#endif

// beta(w) by bracketed Newton from s0; *ok is false where the root lies outside [lo, hi]
// (such lines hold no point nearer than E). Also returns g_s and g_w there.
static inline realv _tl_mk_beta(const _tl_mk_pair *k, realv w, realv s0, realv *gs, realv *gw,
                         rmaskv *ok)
{
    realv lo = k->lo, hi = k->hi;
    realv s = TL_FMIN(TL_FMAX(s0, lo), hi);
    rmaskv lo_seen = (rmaskv)0, hi_seen = (rmaskv)0, done = (rmaskv)0;
    *ok = ~(rmaskv)0;
    *gs = *gw = (realv)((real_t)1);
    for (int it = 0; it < 48 && _TL_ANY(!done); ++it) {
        realv G, g, ds, dw;
        _tl_mk_eval(k, s, w, &G, &g, &ds, &dw);
        rmaskv neg = G < (real_t)0;
        lo = TL_SELECT(lo, s, neg && !done);
        hi = TL_SELECT(hi, s, !neg && !done);
        lo_seen = lo_seen | (neg && !done);
        hi_seen = hi_seen | (!neg && !done);
        *gs = TL_SELECT(*gs, ds, !done);
        *gw = TL_SELECT(*gw, dw, !done);
        // at a bound never evaluated before, the sign there says whether the root is inside
        rmaskv outside = !done && ((neg && s >= k->hi) || (!neg && s <= k->lo));
        *ok = *ok && !outside;
        done = done || outside;
        realv next = s - g / ds;
        rmaskv wild = !(next > lo && next < hi) || !(ds > (real_t)0);
        // a wild step from inside tries the unvisited bound first, then bisects
        realv fallback = TL_SELECT((real_t)0.5 * (lo + hi), k->hi, neg && !hi_seen);
        fallback = TL_SELECT(fallback, k->lo, !neg && !lo_seen);
        next = TL_SELECT(next, fallback, wild);
        rmaskv conv = TL_FABS(next - s) <= (realv)_TL_MK_TOL || hi - lo <= (realv)_TL_MK_TOL;
        s = TL_SELECT(s, next, !done);
        done = done || conv;
    }
    return s;
}

typedef struct {
    realv w, s, H, dH;
    rmaskv ok;
} _tl_mk_sample;

// The bisector point on line w and the distance H to it, with H'(w).
static inline _tl_mk_sample _tl_mk_sample_at(const _tl_mk_pair *k, realv w, realv s0)
{
    _tl_mk_sample r;
    realv gs, gw, hx, hy;
    r.w = w;
    r.s = _tl_mk_beta(k, w, s0, &gs, &gw, &r.ok);
    realv ds = r.s - k->sp, dw = w - k->wp;
    r.H = _tl_mk_rho_grad(ds * k->ux - dw * k->uy, ds * k->uy + dw * k->ux, k->e, &hx, &hy);
    realv slope = -gw / gs;
    r.dH = hx * (slope * k->ux - k->uy) + hy * (slope * k->uy + k->ux);
    r.H = TL_SELECT((realv)((real_t)INFINITY), r.H, r.ok);
    return r;
}

// Whether [a, b] provably holds a local minimum of H inside: H falls after a and is back at
// H(a) or above by b (or rises again before b), or the mirror image. A sign change of H' is
// one case; a sharp bend followed by a bump inside one interval is the other.
static inline rmaskv _tl_mk_holds_min(const _tl_mk_sample *a, const _tl_mk_sample *b)
{
    return a->ok && b->ok &&
           ((a->dH < (real_t)0 && (b->dH >= (real_t)0 || b->H >= a->H)) ||
            (b->dH > (real_t)0 && a->H >= b->H));
}

// The two most promising brackets [a, b] that hold a minimum.
typedef struct {
    _tl_mk_sample a1, b1, a2, b2;
    realv score1, score2;
} _tl_mk_brackets;

static inline void _tl_mk_no_brackets(_tl_mk_brackets *br)
{
    _tl_mk_sample none;
    none.w = none.s = none.H = none.dH = (realv)((real_t)0);
    none.ok = (rmaskv)0;
    br->a1 = br->b1 = br->a2 = br->b2 = none;
    br->score1 = br->score2 = (realv)((real_t)INFINITY);
}

// Keep [a, b] among the two best if its score (INFINITY: not a bracket) is low enough.
static inline void _tl_mk_keep(_tl_mk_brackets *br, const _tl_mk_sample *a, const _tl_mk_sample *b,
                        realv score)
{
    rmaskv first = score < br->score1, second = !first && score < br->score2;
#define _TL_MK_SHIFT(f)                                                                        \
    br->a2.f = TL_SELECT(TL_SELECT(br->a2.f, a->f, second), br->a1.f, first);                  \
    br->b2.f = TL_SELECT(TL_SELECT(br->b2.f, b->f, second), br->b1.f, first);                  \
    br->a1.f = TL_SELECT(br->a1.f, a->f, first);                                               \
    br->b1.f = TL_SELECT(br->b1.f, b->f, first);
    _TL_MK_SHIFT(w)
    _TL_MK_SHIFT(s)
    _TL_MK_SHIFT(H)
    _TL_MK_SHIFT(dH)
    _TL_MK_SHIFT(ok)
#undef _TL_MK_SHIFT
    br->score2 = TL_SELECT(TL_SELECT(br->score2, score, second), br->score1, first);
    br->score1 = TL_SELECT(br->score1, score, first);
}

static inline void _tl_mk_offer(_tl_mk_brackets *br, const _tl_mk_sample *a, const _tl_mk_sample *b)
{
    rmaskv is = _tl_mk_holds_min(a, b);
    // score: where the tangents at the two ends cross, the least a convex H (or a V-shaped
    // bend, whose sides are those tangents) can reach inside; ranking by the ends' values
    // instead lost sharp bends to shallow minima nearby
    realv t = (b->H - a->H + a->dH * a->w - b->dH * b->w) / (a->dH - b->dH);
    t = TL_FMIN(TL_FMAX(t, a->w), b->w);
    realv low = TL_FMAX(a->H + a->dH * (t - a->w), b->H + b->dH * (t - b->w));
    realv score = TL_SELECT((realv)((real_t)INFINITY), TL_FMIN(low, TL_FMIN(a->H, b->H)), is);
    _tl_mk_keep(br, a, b, score);
}

// Sweep n lines evenly over [w0, w1], continuing beta from line to line; track the best
// sample and offer each neighbouring pair as a bracket.
static inline void _tl_mk_sweep(const _tl_mk_pair *k, realv w0, realv w1, int n, realv s_start,
                         _tl_mk_brackets *br, realv *best, realv *best_w, realv *best_s)
{
    _tl_mk_sample prev, cur;
    realv s1 = s_start, s2 = s_start;
    for (int i = 0; i < n; ++i) {
        realv w = w0 + (w1 - w0) * ((real_t)i / (real_t)(n - 1));
        realv guess = i < 2 ? s1 : (real_t)2 * s1 - s2;  // linear extrapolation
        cur = _tl_mk_sample_at(k, w, guess);
        rmaskv better = cur.H < *best;
        *best = TL_SELECT(*best, cur.H, better);
        *best_w = TL_SELECT(*best_w, w, better);
        *best_s = TL_SELECT(*best_s, cur.s, better);
        if (i > 0)
            _tl_mk_offer(br, &prev, &cur);
        s2 = s1;
        s1 = TL_SELECT(s1, cur.s, cur.ok);
        prev = cur;
    }
}

// Shrink a bracket that holds a minimum, keeping that property: Illinois steps (regula
// falsi on H' that halves a stale end) while H' changes sign across it, bisection
// otherwise. Returns the smallest H seen.
static inline realv _tl_mk_refine(const _tl_mk_pair *k, _tl_mk_sample a, _tl_mk_sample b,
                           realv score)
{
    realv best = (realv)((real_t)INFINITY);
    rmaskv live = score < (real_t)INFINITY;
    realv side = (realv)((real_t)0), last = a.w;
    for (int it = 0; it < 40 && _TL_ANY(live); ++it) {
        realv t = a.w - a.dH * (b.w - a.w) / (b.dH - a.dH);
        rmaskv secant = a.dH < (real_t)0 && b.dH >= (real_t)0 && t > a.w && t < b.w;
        t = TL_SELECT((real_t)0.5 * (a.w + b.w), t, secant);
        rmaskv moved = TL_FABS(t - last) > (realv)_TL_MK_TOL;
        last = t;
        realv lam = (t - a.w) / (b.w - a.w);
        _tl_mk_sample c = _tl_mk_sample_at(k, t, a.s + lam * (b.s - a.s));
        best = TL_SELECT(best, TL_FMIN(best, c.H), live);
        // [a, c] holds a minimum, else [c, b] does (case analysis on the signs at a and c)
        rmaskv left = live && c.ok && _tl_mk_holds_min(&a, &c);
        rmaskv right = live && c.ok && !left;
        a.dH = TL_SELECT(a.dH, (real_t)0.5 * a.dH, left && side > (real_t)0);
        b.dH = TL_SELECT(b.dH, (real_t)0.5 * b.dH, right && side < (real_t)0);
#define _TL_MK_TAKE(end, m)                                                                    \
    end.w = TL_SELECT(end.w, c.w, m);                                                          \
    end.s = TL_SELECT(end.s, c.s, m);                                                          \
    end.H = TL_SELECT(end.H, c.H, m);                                                          \
    end.dH = TL_SELECT(end.dH, c.dH, m);
        _TL_MK_TAKE(b, left)
        _TL_MK_TAKE(a, right)
#undef _TL_MK_TAKE
        side = TL_SELECT(side, (realv)((real_t)1), left);
        side = TL_SELECT(side, (realv)((real_t)-1), right);
        live = live && c.ok && moved && b.w - a.w > (realv)_TL_MK_TOL;
    }
    return best;
}

// dir (|t|^e - |t - b|^e - rhs): increasing in t once dir = sign(b)
static inline realv _tl_mk_kink_f(realv t, realv b, realv rhs, realv dir, real_t e)
{
    return dir * (tl_pow_pos(TL_FABS(t), e) - tl_pow_pos(TL_FABS(t - b), e) - rhs);
}

// Below e = 2 the norm's curvature gathers where a component of its argument is 0, so the
// bisector bends sharply where it crosses the four lines through s_1 and s_k parallel to the
// axes (manhattan's bisector has its corners there), and a bend can hide between two lines
// of the sweep. On such a line, with t along it and the sites' offsets b (along it) and c
// (across), the crossing solves |t|^e - |t - b|^e = +-|c|^e: the left side is monotone in t
// (u -> sign(u) |u|^(e-1) increases), so bisection finds it. This returns the crossing's w,
// and *found is false where it lies beyond +-R of the point tp along the line (too far to
// matter). (A flag, not NaN: relaxed math may assume no NaN.)
static inline realv _tl_mk_kink_w(const _tl_mk_pair *k, realv b, realv c, real_t sign, realv tp,
                           realv R, realv ox, realv oy, realv tx, realv ty, realv *s_at,
                           rmaskv *found)
{
    const real_t e = k->e;
    realv rhs = sign * tl_pow_pos(TL_FABS(c), e);
    realv lo = tp - R, hi = tp + R;
    realv dir = TL_SELECT((realv)((real_t)1), (realv)((real_t)-1), b < (real_t)0);
    *found = _tl_mk_kink_f(lo, b, rhs, dir, e) < (real_t)0 &&
             _tl_mk_kink_f(hi, b, rhs, dir, e) >= (real_t)0;
    for (int it = 0; it < 26; ++it) {
        realv mid = (real_t)0.5 * (lo + hi);
        rmaskv below = _tl_mk_kink_f(mid, b, rhs, dir, e) < (real_t)0;
        lo = TL_SELECT(lo, mid, below);
        hi = TL_SELECT(mid, hi, below);
    }
    realv t = (real_t)0.5 * (lo + hi);
    // the crossing o + t (tx, ty), in the frame of the midpoint
    realv qx = ox + t * tx - k->cx0, qy = oy + t * ty - k->cy0;
    realv w = qy * k->ux - qx * k->uy;
    *s_at = qx * k->ux + qy * k->uy;
    return w;
}

// Distance under minkowski(e) from p to the region where s_k is at least as near as s_1,
// or E where that is E or more; (px, py) = p - s_1, (dx, dy) = s_k - s_1, E > 0 finite.
static inline realv _tl_vor_edge_minkowski(realv px, realv py, realv dx, realv dy, real_t e, realv E)
{
    _tl_mk_pair k;
    k.e = e;
    k.L = sqrt(dx * dx + dy * dy);
    k.ux = dx / k.L;
    k.uy = dy / k.L;
    k.cx0 = (real_t)0.5 * dx;
    k.cy0 = (real_t)0.5 * dy;
    k.cx = px - k.cx0;
    k.cy = py - k.cy0;
    k.sp = k.cx * k.ux + k.cy * k.uy;
    k.wp = k.cy * k.ux - k.cx * k.uy;
    const realv W = (real_t)1.41421356237309515 * E;
    k.lo = k.sp - W;
    k.hi = k.sp + W;
    int n = (int)clamp((real_t)8 / (e - (real_t)1), (real_t)16, (real_t)128);
    n = n | 1;
    // the fine sweep keeps its own brackets: they repeat the best coarse one, and would
    // push the runner-up (often a sharp bend elsewhere) out of the coarse pair
    _tl_mk_brackets coarse, fine;
    _tl_mk_no_brackets(&coarse);
    _tl_mk_no_brackets(&fine);
    realv best = E, best_w = k.wp, best_s = k.sp;
    _tl_mk_sweep(&k, k.wp - W, k.wp + W, n, k.sp, &coarse, &best, &best_w, &best_s);
    const realv step = (real_t)2 * W / (real_t)(n - 1);
    _tl_mk_sweep(&k, best_w - step, best_w + step, 9, best_s, &fine, &best, &best_w, &best_s);
    best = TL_FMIN(best, _tl_mk_refine(&k, coarse.a1, coarse.b1, coarse.score1));
    best = TL_FMIN(best, _tl_mk_refine(&k, coarse.a2, coarse.b2, coarse.score2));
    best = TL_FMIN(best, _tl_mk_refine(&k, fine.a1, fine.b1, fine.score1));
    best = TL_FMIN(best, _tl_mk_refine(&k, fine.a2, fine.b2, fine.score2));
    if (e < (real_t)2) {
        // nine lines over two coarse intervals each side of every crossing of the lines
        // x = s_1x, y = s_1y, x = s_kx, y = s_ky (the bends lie near, not on, them); the two
        // best brackets among them are refined
        _tl_mk_brackets bends;
        _tl_mk_no_brackets(&bends);
        const realv zero = (realv)((real_t)0), one = (realv)((real_t)1);
        realv wk[4], sk[4];
        rmaskv has[4];
        wk[0] = _tl_mk_kink_w(&k, dy, dx, 1, py, W, zero, zero, zero, one, &sk[0], &has[0]);
        wk[1] = _tl_mk_kink_w(&k, dx, dy, 1, px, W, zero, zero, one, zero, &sk[1], &has[1]);
        wk[2] = _tl_mk_kink_w(&k, dy, dx, -1, py, W, dx, zero, zero, one, &sk[2], &has[2]);
        wk[3] = _tl_mk_kink_w(&k, dx, dy, -1, px, W, zero, dy, one, zero, &sk[3], &has[3]);
        const realv d = (real_t)2 * step;
        for (int j = 0; j < 4; ++j) {
            rmaskv ok = has[j];
            if (!_TL_ANY(ok))
                continue;
            realv wc = TL_SELECT(k.wp, wk[j], ok), sc = TL_SELECT(k.sp, sk[j], ok);
            realv here_best = (realv)((real_t)INFINITY), here_w = wc, here_s = sc;
            _tl_mk_brackets here;
            _tl_mk_no_brackets(&here);
            _tl_mk_sweep(&k, wc - d, wc + d, 9, sc, &here, &here_best, &here_w, &here_s);
            best = TL_SELECT(best, TL_FMIN(best, here_best), ok);
            _tl_mk_keep(&bends, &here.a1, &here.b1,
                        TL_SELECT((realv)((real_t)INFINITY), here.score1, ok));
        }
        best = TL_FMIN(best, _tl_mk_refine(&k, bends.a1, bends.b1, bends.score1));
        best = TL_FMIN(best, _tl_mk_refine(&k, bends.a2, bends.b2, bends.score2));
    }
    return best;
}
