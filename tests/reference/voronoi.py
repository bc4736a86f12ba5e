"""Brute-force float64 reference for texlib's Voronoi textures (docs/noise_spec.md section 8).

It enumerates every site of a generous (2R+1)^2 window of cells around each point, and takes
the true nearest and second nearest under the metric, with texlib's tie rule (smaller
distance, then smaller lattice row, then column). It checks that the window provably holds
everything it needs (every site outside it lies at least R cells away along x or y).
Vectorised NumPy, chunked over points; clarity over speed.
"""

from __future__ import annotations

import numpy as np

from . import noise as ref

__all__ = ["METRICS", "OUTPUTS", "sites", "voronoi"]

METRICS = ("euclidean", "manhattan", "chebyshev", "minkowski")
OUTPUTS = ("f1", "f2", "f2-f1", "edge", "cell_value", "cell_id", "position", "smooth_f1")


def sites(ci, cj, seed, jitter, period=None):
    """Site of cells ``(ci, cj)`` (int64, unwrapped) in absolute lattice coordinates, and the
    cell's hash."""
    wi = ci if period is None else np.mod(ci, period)
    wj = cj if period is None else np.mod(cj, period)
    h = ref.hash2(wi, wj, seed).astype(np.uint64)
    ox, oy = _site_offsets(h, jitter)
    return ci + ox, cj + oy, h


def _hash_offsets(h):
    """The 16-bit offsets u, v (int64 in [0, 65535]) that place a cell's site."""
    return (h & 0xFFFF).astype(np.int64), (h >> 16).astype(np.int64)


def _site_offsets(h, jitter):
    """Where in its cell the site of hash ``h`` lies: 0.5 + jitter (u / 2^16 - 0.5), per axis."""
    u, v = _hash_offsets(h)
    return 0.5 + jitter * (u / 65536.0 - 0.5), 0.5 + jitter * (v / 65536.0 - 0.5)


def _key(dx, dy, metric, exponent):
    ax, ay = np.abs(dx), np.abs(dy)
    if metric == "euclidean":
        return dx * dx + dy * dy
    if metric == "manhattan":
        return ax + ay
    if metric == "chebyshev":
        return np.maximum(ax, ay)
    return ax**exponent + ay**exponent


def _dist(key, metric, exponent):
    if metric == "euclidean":
        return np.sqrt(key)
    if metric == "minkowski":
        return key ** (1.0 / exponent)
    return key


# Unit balls of the polygonal metrics, as polygons (corners in order), and the lines along which
# rho(q - c) stops being linear in q: the axes through c (manhattan), the diagonals (chebyshev).
_BALL = {
    "manhattan": ((1, 0), (0, 1), (-1, 0), (0, -1)),
    "chebyshev": ((1, 1), (-1, 1), (-1, -1), (1, -1)),
}
_KINKS = {"manhattan": ((1, 0), (0, 1)), "chebyshev": ((1, 1), (1, -1))}
_EDGE_CANDIDATES = 8  # nearest other sites tried; asserted to be enough


def _flat(h, ci, cj, order, metric, jitter):
    """Which sites tie with the nearest one on whole wedges, decided exactly from integers:
    offset d = s - s1 with a zero component (chebyshev) or |dx| = |dy| (manhattan), where
    dx 2^16 = (i - i1) 2^16 + jitter (u - u1) with u the 16-bit hash offset."""
    rows = np.arange(order.shape[0])[:, None]
    first = order[:, :1]
    u, v = _hash_offsets(h)
    di, dj = ci - ci[rows, first], cj - cj[rows, first]
    du, dv = u - u[rows, first], v - v[rows, first]

    def zero(n, m):  # n 2^16 + jitter m == 0, one rounding (none when the value is 0)
        return n * 65536.0 + jitter * m.astype(np.float64) == 0

    if metric == "chebyshev":
        return zero(di, du) | zero(dj, dv)
    return zero(di + dj, du + dv) | zero(di - dj, du - dv)


def _cross(ax, ay, bx, by):
    return ax * by - ay * bx


def _edge_polygonal(x, y, sx, sy, flat, order, metric, check):
    """Distance under ``metric`` from each point to the nearest point q where some other site
    is at least as near as the nearest site s1: for each candidate site s, the smallest t
    whose ball around p holds a q with g(q) = rho(q - s1) - rho(q - s) >= 0, by bisection on
    t. g is linear between the kink lines of its two terms, so its maximum over the ball (a
    polygon) is at a vertex of the arrangement of the ball's sides and those lines: a ball
    corner, a side crossing a line, or two lines crossing inside the ball.

    Positions are relative to each point's cell (small numbers, few rounding errors).
    ``flat`` marks the sites that tie with s1 on whole wedges in exact arithmetic (g = 0
    there); for them g >= -1e-12 counts as reached, so that rounding cannot lose a wedge."""
    rows = np.arange(order.shape[0])[:, None]
    first = order[:, :1]
    s1x, s1y = sx[rows, first], sy[rows, first]
    pick = order[:, 1 : _EDGE_CANDIDATES + 1]
    cx, cy = sx[rows, pick], sy[rows, pick]  # (n, K) candidate sites
    floor = np.where(flat[rows, pick], -1e-12, 0.0)  # what g must reach
    rest = order[:, _EDGE_CANDIDATES + 1 : _EDGE_CANDIDATES + 2]
    rx, ry = sx[rows, rest], sy[rows, rest]
    px, py = np.broadcast_to(x, cx.shape), np.broadcast_to(y, cy.shape)

    def rho(dx, dy):
        return _key(dx, dy, metric, 1.0)

    def g(qx, qy):
        return rho(qx - s1x[..., None], qy - s1y[..., None]) - rho(
            qx - cx[..., None], qy - cy[..., None]
        )

    lines = [(ox, oy, ux, uy) for ox, oy in ((s1x, s1y), (cx, cy)) for ux, uy in _KINKS[metric]]
    lines = [
        (np.broadcast_to(ox, cx.shape), np.broadcast_to(oy, cx.shape), ux, uy)
        for ox, oy, ux, uy in lines
    ]
    crossings = []  # (qx, qy) where two non-parallel kink lines meet: independent of t
    for i, (ax, ay, aux, auy) in enumerate(lines):
        for bx, by, bux, buy in lines[i + 1 :]:
            det = _cross(aux, auy, bux, buy)
            if det != 0:
                lam = _cross(bx - ax, by - ay, bux, buy) / det
                crossings.append((ax + lam * aux, ay + lam * auy))
    kx = np.stack([c[0] for c in crossings], -1)
    ky = np.stack([c[1] for c in crossings], -1)

    def best_in_ball(t):
        corners = [(px + t * bx, py + t * by) for bx, by in _BALL[metric]]
        qx = [c[0][..., None] for c in corners]
        qy = [c[1][..., None] for c in corners]
        for (ax, ay), (bx, by) in zip(corners, corners[1:] + corners[:1], strict=True):
            ex, ey = bx - ax, by - ay
            for ox, oy, ux, uy in lines:
                det = _cross(ex, ey, ux, uy)  # 0 once t is below the rounding of p
                with np.errstate(divide="ignore", invalid="ignore"):
                    lam = _cross(ox - ax, oy - ay, ux, uy) / det
                    ok = (lam >= 0) & (lam <= 1)
                    qx.append(np.where(ok, ax + lam * ex, px)[..., None])
                    qy.append(np.where(ok, ay + lam * ey, py)[..., None])
        inside = rho(kx - px[..., None], ky - py[..., None]) <= t[..., None]
        values = np.concatenate(
            [
                g(np.concatenate(qx, -1), np.concatenate(qy, -1)),
                np.where(inside, g(kx, ky), -np.inf),
            ],
            -1,
        )
        return values.max(-1)

    lo = np.zeros(cx.shape)
    hi = rho(cx - px, cy - py)  # the ball of this radius holds the site itself
    for _ in range(48):  # hi - lo ends below 4e-15 of the site distance
        mid = (lo + hi) / 2
        reach = best_in_ball(mid) >= floor
        hi, lo = np.where(reach, mid, hi), np.where(reach, lo, mid)
    res = np.where(g(px[..., None], py[..., None])[..., 0] >= floor, 0.0, hi).min(axis=1)
    f1 = rho(s1x - x, s1y - y)[:, 0]
    untried = rho(rx - x, ry - y)[:, 0]
    assert not check or ((untried - f1) / 2 > res).all(), "too few edge candidates"
    return res


def _mink_rho(vx, vy, e):
    """(|vx|^e + |vy|^e)^(1/e), scaled by the larger component so nothing underflows."""
    ax, ay = np.abs(vx), np.abs(vy)
    big, small = np.maximum(ax, ay), np.minimum(ax, ay)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(big > 0, small / big, 0.0)
    return big * (1 + ratio**e) ** (1 / e)


def _mink_farther_from_first(qx, qy, s1x, s1y, skx, sky, e):
    """Whether rho(q - s1) >= rho(q - sk) (q in sk's region), from the sign of
    sum_i |q_i - s1_i|^e - |q_i - sk_i|^e over a common scale (no cancellation at large e)."""
    comps = [np.abs(qx - s1x), np.abs(qy - s1y), np.abs(qx - skx), np.abs(qy - sky)]
    scale = np.maximum(np.maximum(comps[0], comps[1]), np.maximum(comps[2], comps[3]))
    a, b, c, d = ((v / scale) ** e for v in comps)
    return (a - c) + (b - d) >= 0


_MINK_LINES = 1025  # lines per site pair; each sampled local minimum is then refined


def _edge_minkowski(x, y, sx, sy, order, e, check):
    """Distance under minkowski(e) from each point to the nearest point q that some other site
    is at least as near to as the nearest site s1, by brute force along the bisectors.

    For each candidate site s (those whose lower bound (d_s - d_1) / 2 is below the nearest
    midpoint bound, which every bisector passes), lines parallel to s - s1 cross its
    bisector exactly once (rho(q - s1) - rho(q - s) never decreases along them, by
    convexity), so bisection on each line finds the crossing. 1025 lines span every offset
    at which a crossing can be nearer than the bound; every sampled local minimum of the
    distance is refined by golden-section search over its two neighbouring intervals."""
    rows = np.arange(order.shape[0])[:, None]
    s1x, s1y = sx[rows, order[:, :1]], sy[rows, order[:, :1]]
    pick = order[:, 1 : _EDGE_CANDIDATES + 1]
    cx, cy = sx[rows, pick], sy[rows, pick]
    d1 = _mink_rho(s1x - x, s1y - y, e)[:, 0]
    dk = _mink_rho(cx - x, cy - y, e)
    bound = _mink_rho((s1x + cx) / 2 - x, (s1y + cy) / 2 - y, e).min(axis=1)
    res = bound.copy()
    need_r, need_c = np.nonzero((dk - d1[:, None]) / 2 < bound[:, None])
    if need_r.size:
        px, py = x[need_r, 0], y[need_r, 0]
        ax, ay = s1x[need_r, 0], s1y[need_r, 0]
        bx, by = cx[need_r, need_c], cy[need_r, need_c]
        reach = np.sqrt(2) * bound[need_r]  # rho >= L-inf >= L2 / sqrt(2)
        dist = _edge_minkowski_pairs(px, py, ax, ay, bx, by, reach, e)
        np.minimum.at(res, need_r, dist)
    ties = (dk <= d1[:, None]).any(axis=1)  # p is on a border
    res = np.where(ties, 0.0, res)
    rest = order[:, _EDGE_CANDIDATES + 1 : _EDGE_CANDIDATES + 2]
    untried = _mink_rho(sx[rows, rest] - x, sy[rows, rest] - y, e)[:, 0]
    assert not check or ((untried - d1) / 2 > res).all(), "too few edge candidates"
    return res


def _edge_minkowski_pairs(px, py, ax, ay, bx, by, reach, e):
    """min rho(q - p) over the bisector of sites a and b, within L2 distance ``reach`` of p
    (else reach / sqrt(2)); one row per point."""
    length = np.hypot(bx - ax, by - ay)
    ux, uy = (bx - ax) / length, (by - ay) / length
    mx, my = (ax + bx) / 2, (ay + by) / 2
    s_p = (px - mx) * ux + (py - my) * uy  # p in the frame (along u, along the normal)
    w_p = (py - my) * ux - (px - mx) * uy

    def distance(w, rows):
        """H at lines w (one row per pair in ``rows``): bisect each line for the crossing."""
        s0, u, v, cx, cy, r = (a[rows, None] for a in (s_p, ux, uy, mx, my, reach))
        lo, hi = s0 - r, s0 + r
        for _ in range(56):  # the bracket ends below 2^-54 of its width
            mid = (lo + hi) / 2
            qx, qy = cx + mid * u - w * v, cy + mid * v + w * u
            inside = _mink_farther_from_first(
                qx, qy, ax[rows, None], ay[rows, None], bx[rows, None], by[rows, None], e
            )
            lo, hi = np.where(inside, lo, mid), np.where(inside, mid, hi)
        qx, qy = cx + hi * u - w * v, cy + hi * v + w * u
        return _mink_rho(qx - px[rows, None], qy - py[rows, None], e)

    offsets = np.linspace(-1, 1, _MINK_LINES)
    w = w_p[:, None] + reach[:, None] * offsets
    h = distance(w, slice(None))
    best = h.min(axis=1)
    local = np.zeros(h.shape, bool)
    local[:, 1:-1] = (h[:, 1:-1] <= h[:, :-2]) & (h[:, 1:-1] <= h[:, 2:])
    r, c = np.nonzero(local)
    if r.size:
        step = 2 * reach[r] / (_MINK_LINES - 1)
        lo, hi = w[r, c] - step, w[r, c] + step
        golden = (np.sqrt(5) - 1) / 2
        x1, x2 = hi - golden * (hi - lo), lo + golden * (hi - lo)
        f1, f2 = distance(x1[:, None], r)[:, 0], distance(x2[:, None], r)[:, 0]
        for _ in range(60):  # the interval shrinks to 3e-13 of its width
            left = f1 < f2
            lo, hi = np.where(left, lo, x1), np.where(left, x2, hi)
            n1 = np.where(left, hi - golden * (hi - lo), x2)
            n2 = np.where(left, x1, lo + golden * (hi - lo))
            fn = distance(np.where(left, n1, n2)[:, None], r)[:, 0]
            f1, f2 = np.where(left, fn, f2), np.where(left, f1, fn)
            x1, x2 = n1, n2
        np.minimum.at(best, r, np.minimum(f1, f2))
    return np.minimum(best, reach / np.sqrt(2))


def voronoi(
    px,
    py,
    seed,
    *,
    jitter=1.0,
    metric="euclidean",
    exponent=3.0,
    output="f1",
    smoothness=0.0,
    period=None,
    window=4,
    chunk=20000,
    check=True,
):
    """Voronoi ``output`` at lattice positions ``(px, py)`` (float64 arrays).

    Returns float64 values (``position``: a ``(..., 2)`` array in lattice units, wrapped into
    ``[0, period)`` when tiled). Raises AssertionError if ``window`` is too small to be exact,
    unless ``check=False`` (used to measure what a too-small window gets wrong).
    """
    px, py = np.broadcast_arrays(np.asarray(px, np.float64), np.asarray(py, np.float64))
    shape = px.shape
    fx_all, fy_all = px.reshape(-1), py.reshape(-1)
    r = window
    chunk = max(1, min(chunk, 2_000_000 // (2 * r + 1) ** 2))  # keep each block ~16 MB
    offs = np.arange(-r, r + 1)
    ob, oa = (g.reshape(-1) for g in np.meshgrid(offs, offs, indexing="ij"))  # rows b, cols a
    tie = 64 * ob + oa
    out = []
    for start in range(0, fx_all.size, chunk):
        x = fx_all[start : start + chunk, None]
        y = fy_all[start : start + chunk, None]
        cx, cy = np.floor(x), np.floor(y)
        ci = cx.astype(np.int64) + oa[None, :]
        cj = cy.astype(np.int64) + ob[None, :]
        sx, sy, h = sites(ci, cj, seed, jitter, period)
        key = _key(sx - x, sy - y, metric, exponent)
        order = np.lexsort((np.broadcast_to(tie, key.shape), key), axis=1)
        first, second = order[:, 0], order[:, 1]
        rows = np.arange(key.shape[0])
        k1, k2 = key[rows, first], key[rows, second]
        d1, d2 = _dist(k1, metric, exponent), _dist(k2, metric, exponent)
        m = np.minimum(np.minimum(x - cx, 1 - (x - cx)), np.minimum(y - cy, 1 - (y - cy)))[:, 0]
        bound = r + m + (1 - jitter) / 2  # every site outside the window is at least this far
        need = d2 if output in ("f2", "f2-f1") else d1
        assert not check or (need < bound).all(), "reference window too small"
        if output == "f1":
            res = d1
        elif output == "f2":
            res = d2
        elif output == "f2-f1":
            res = d2 - d1
        elif output == "cell_value":
            res = ref._white(ref.mix(h[rows, first] ^ 0x5BD1E995).astype(np.uint64))
        elif output == "cell_id":
            i = ci[rows, first] if period is None else np.mod(ci[rows, first], period)
            j = cj[rows, first] if period is None else np.mod(cj[rows, first], period)
            res = (np.mod(j, 4096) * 4096 + np.mod(i, 4096)).astype(np.float64)
        elif output == "position":
            pos = np.stack([sx[rows, first], sy[rows, first]], axis=-1)
            res = pos if period is None else np.mod(pos, period)
        elif output == "edge":
            if metric == "euclidean":
                s1x, s1y = sx[rows, first][:, None], sy[rows, first][:, None]
                sep = np.sqrt((sx - s1x) ** 2 + (sy - s1y) ** 2)
                with np.errstate(divide="ignore", invalid="ignore"):
                    bis = (key - k1[:, None]) / (2 * sep)
                bis[rows, first] = np.inf
                res = bis.min(axis=1)
            elif metric in ("manhattan", "chebyshev"):
                ox, oy = _site_offsets(h, jitter)  # relative to the point's cell
                res = _edge_polygonal(
                    x - cx,
                    y - cy,
                    oa[None, :] + ox,
                    ob[None, :] + oy,
                    _flat(h, ci, cj, order, metric, jitter),
                    order,
                    metric,
                    check,
                )
            else:
                ox, oy = _site_offsets(h, jitter)  # relative to the point's cell
                res = _edge_minkowski(
                    x - cx, y - cy, oa[None, :] + ox, ob[None, :] + oy, order, exponent, check
                )
            assert not check or (d1 + 2 * res < bound).all(), "window too small for edge"
        elif output == "smooth_f1":
            if smoothness == 0:
                res = d1
            else:
                dk = _dist(key, metric, exponent)
                cut = d1 + 12 * smoothness
                assert not check or (cut < bound).all(), "window too small for smooth_f1"
                terms = np.where(dk < cut[:, None], np.exp(-(dk - d1[:, None]) / smoothness), 0)
                res = d1 - smoothness * np.log(terms.sum(axis=1))
        else:
            raise ValueError(f"unknown output {output!r}")
        out.append(res)
    result = np.concatenate(out)
    return result.reshape(shape + ((2,) if output == "position" else ()))
