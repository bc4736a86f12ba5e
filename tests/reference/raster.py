"""Float64 NumPy reference of texlib's raster fills, written from the lecture notes' filling.

Independent of the kernels' algorithms: the binary fill tests every pixel centre against every
edge (no scanline structure), coverage comes from Sutherland-Hodgman polygon clipping against
each pixel's square, triangles from barycentric coordinates, and the seed fill is the lecture
notes' stack algorithm (docs/lectures.md, Filling and Seed fill). Slow, clear and exact to
float64 rounding; meant for small canvases.

Conventions (as in ``texlib.raster``): pixel ``(r, c)`` covers ``[c, c+1) x [r, r+1)`` and its
centre is ``(c + 0.5, r + 0.5)``; vertices are ``(x, y)``.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np

__all__ = [
    "clip_area",
    "coverage_exact",
    "coverage_signed",
    "filled_trapezoids",
    "gouraud_triangles",
    "owned_by_triangle",
    "polygon_mask",
    "seed_fill_stack",
    "winding_numbers",
]


def _edges(contours):
    """All edges of the closed contours as arrays x0, y0, x1, y1."""
    cs = [np.asarray(c, np.float64) for c in contours]
    x0 = np.concatenate([c[:, 0] for c in cs])
    y0 = np.concatenate([c[:, 1] for c in cs])
    x1 = np.concatenate([np.roll(c[:, 0], -1) for c in cs])
    y1 = np.concatenate([np.roll(c[:, 1], -1) for c in cs])
    return x0, y0, x1, y1


def _oriented(contours):
    """Non-horizontal edges top to bottom (xt, yt, xb, yb) and direction d (+1 down)."""
    x0, y0, x1, y1 = _edges(contours)
    keep = y0 != y1
    x0, y0, x1, y1 = x0[keep], y0[keep], x1[keep], y1[keep]
    down = y1 > y0
    return (
        np.where(down, x0, x1),
        np.where(down, y0, y1),
        np.where(down, x1, x0),
        np.where(down, y1, y0),
        np.where(down, 1, -1),
    )


def _inside(w, rule):
    return (w % 2 == 1) if rule == "evenodd" else (w != 0)


# ------------------------------------------------------------------------------------------
# Binary fill: pixel centres, half-open (top-left) rule


def winding_numbers(shape, contours):
    """Winding number of every pixel centre (int64, (rows, cols)).

    An edge from its top (xt, yt) to its bottom (xb, yb) counts for the centre (cx, cy) when
    ``yt <= cy < yb`` and its crossing ``x = xt + (xb - xt) (cy - yt) / (yb - yt)`` is at or
    left of the centre, ``x <= cx``, decided exactly (in rational arithmetic where the float64
    crossing is within 1e-9 of the centre); it adds +1 when the contour runs down, -1 up.
    Horizontal edges never count. This is the top-left rule.
    """
    rows, cols = shape
    xt, yt, xb, yb, d = _oriented(contours)
    cy = np.arange(rows)[:, None] + 0.5
    cx = np.arange(cols)[None, :] + 0.5
    w = np.zeros(shape, np.int64)
    for k in range(len(d)):
        active = (yt[k] <= cy) & (cy < yb[k])  # (rows, 1)
        x = xt[k] + (xb[k] - xt[k]) * ((cy - yt[k]) / (yb[k] - yt[k]))
        left = x <= cx
        close = active & (np.abs(x - cx) <= 1e-9 * np.maximum(1.0, np.abs(cx)))
        for r, c in zip(*np.nonzero(close), strict=True):
            left[r, c] = _exactly_left(xt[k], yt[k], xb[k], yb[k], cx[0, c], cy[r, 0])
        w += d[k] * (active & left)
    return w


def _exactly_left(xt, yt, xb, yb, cx, cy) -> bool:
    """Whether the edge's crossing of row cy is at or left of cx, in exact arithmetic."""
    xt, yt, xb, yb, cx, cy = (Fraction(float(v)) for v in (xt, yt, xb, yb, cx, cy))
    return xt + (xb - xt) * (cy - yt) / (yb - yt) <= cx


def polygon_mask(shape, contours, rule="nonzero"):
    """Boolean mask of the pixels whose centres are inside under ``rule``."""
    return _inside(winding_numbers(shape, contours), rule)


# ------------------------------------------------------------------------------------------
# Coverage: exact area by polygon clipping


def _compact(pts, valid):
    """Move each row's valid points to the front (order kept) and pad with its last one."""
    order = np.argsort(~valid, axis=1, kind="stable")
    pts = np.take_along_axis(pts, order[..., None], axis=1)
    n = valid.sum(axis=1)
    width = max(int(n.max()), 1)
    pts = pts[:, :width]
    idx = np.minimum(np.arange(width)[None, :], np.maximum(n - 1, 0)[:, None])
    pts = np.take_along_axis(pts, idx[..., None], axis=1)
    pts[n == 0] = 0.0
    return pts


def _clip_halfplane(pts, axis, bound, keep_greater):
    """One Sutherland-Hodgman step: every polygon (row of pts) against its half-plane."""
    a = pts[..., axis]
    b = bound[:, None]
    inside = a >= b if keep_greater else a <= b
    s, e = pts, np.roll(pts, -1, axis=1)
    s_in, e_in = inside, np.roll(inside, -1, axis=1)
    sa, ea = s[..., axis], e[..., axis]
    with np.errstate(invalid="ignore", divide="ignore"):
        t = (b - sa) / (ea - sa)
    cross = s + (e - s) * np.where(np.isfinite(t), t, 0.0)[..., None]
    cross[..., axis] = np.broadcast_to(b, sa.shape)  # exactly on the line
    out = np.stack([cross, e], axis=2).reshape(pts.shape[0], -1, 2)
    ok = np.stack([s_in != e_in, e_in], axis=2).reshape(pts.shape[0], -1)
    return _compact(out, ok)


def _shoelace(pts):
    x, y = pts[..., 0], pts[..., 1]
    return 0.5 * (x * np.roll(y, -1, axis=1) - np.roll(x, -1, axis=1) * y).sum(axis=1)


def clip_area(polys, boxes):
    """Signed area of each polygon clipped to its box (Sutherland-Hodgman).

    Parameters
    ----------
    polys : (B, M, 2) float64
        B polygons of M vertices (repeat a vertex to pad shorter ones).
    boxes : (B, 4) float64
        ``(x0, y0, x1, y1)`` of each clipping box.
    """
    pts = np.asarray(polys, np.float64)
    boxes = np.asarray(boxes, np.float64)
    for axis, col, greater in ((0, 0, True), (0, 2, False), (1, 1, True), (1, 3, False)):
        pts = _clip_halfplane(pts, axis, boxes[:, col], greater)
    return _shoelace(pts)


def coverage_signed(shape, contours, chunk=4096):
    """Per-pixel sum over the contours of their signed areas clipped to the pixel
    (Sutherland-Hodgman), i.e. the integral of the winding number over the pixel, up to
    the sign of the orientation. For a simple polygon its absolute value is the coverage."""
    rows, cols = shape
    rr, cc = np.mgrid[0:rows, 0:cols]
    boxes = np.stack([cc, rr, cc + 1, rr + 1], axis=-1).reshape(-1, 4).astype(np.float64)
    total = np.zeros(rows * cols)
    for contour in contours:
        poly = np.asarray(contour, np.float64)
        for s in range(0, len(boxes), chunk):
            b = boxes[s : s + chunk]
            total[s : s + chunk] += clip_area(np.broadcast_to(poly, (len(b), *poly.shape)), b)
    return total.reshape(shape)


def _intersection_ys(xt, yt, xb, yb):
    """Y of every proper crossing of two edges."""
    n = len(xt)
    if n < 2:
        return np.zeros(0)
    i, j = np.triu_indices(n, 1)
    px, py, rx, ry = xt[i], yt[i], xb[i] - xt[i], yb[i] - yt[i]
    qx, qy, sx, sy = xt[j], yt[j], xb[j] - xt[j], yb[j] - yt[j]
    den = rx * sy - ry * sx
    with np.errstate(invalid="ignore", divide="ignore"):
        t = ((qx - px) * sy - (qy - py) * sx) / den
        u = ((qx - px) * ry - (qy - py) * rx) / den
    ok = (den != 0) & (t > 0) & (t < 1) & (u > 0) & (u < 1)
    return (py + t * ry)[ok]


def filled_trapezoids(contours, rule="nonzero", cuts=()):
    """The filled region as non-overlapping trapezoids, shape (T, 4, 2).

    The plane is cut into horizontal slabs at every vertex, every crossing of two edges and
    every y in ``cuts``; inside a slab no edges cross, so the edges are ordered by x, the
    winding number between neighbours is the running sum of their directions, and each gap
    that passes ``rule`` is one trapezoid (corners listed around it).
    """
    xt, yt, xb, yb, d = _oriented(contours)
    ys = np.unique(np.concatenate([yt, yb, _intersection_ys(xt, yt, xb, yb), np.asarray(cuts)]))
    traps = []
    for a, b in itertools.pairwise(ys):
        active = np.flatnonzero((yt <= a) & (yb >= b))
        if len(active) < 2:
            continue

        def x_at(y, k=active):
            return xt[k] + (xb[k] - xt[k]) * ((y - yt[k]) / (yb[k] - yt[k]))

        xa, xm, xz = x_at(a), x_at(0.5 * (a + b)), x_at(b)
        order = np.argsort(xm, kind="stable")
        w = np.cumsum(d[active][order])
        for q in range(len(order) - 1):
            if _inside(w[q], rule):
                left, right = order[q], order[q + 1]
                traps.append([(xa[left], a), (xa[right], a), (xz[right], b), (xz[left], b)])
    return np.array(traps, np.float64).reshape(-1, 4, 2)


def coverage_exact(shape, contours, rule="nonzero"):
    """Exact area of every pixel covered by the region ``rule`` fills (float64 in [0, 1]):
    the trapezoids of :func:`filled_trapezoids` (cut at every row boundary) clipped to each
    pixel they meet."""
    rows, cols = shape
    traps = filled_trapezoids(contours, rule, cuts=np.arange(rows + 1))
    cov = np.zeros(shape)
    if len(traps) == 0:
        return cov
    ymid = traps[:, :, 1].mean(axis=1)
    r = np.floor(ymid).astype(np.int64)
    c0 = np.floor(traps[:, :, 0].min(axis=1)).astype(np.int64)
    c1 = np.floor(traps[:, :, 0].max(axis=1)).astype(np.int64)
    keep = (r >= 0) & (r < rows)
    c0, c1 = np.clip(c0, 0, cols - 1), np.clip(c1, 0, cols - 1)
    # clip to the canvas first: parts of trapezoids left or right of it are ignored
    reps = (c1 - c0 + 1) * keep
    tid = np.repeat(np.arange(len(traps)), reps)
    if tid.size == 0:
        return cov
    col = c0[tid] + np.arange(tid.size) - np.repeat(np.cumsum(reps) - reps, reps)
    boxes = np.stack([col, r[tid], col + 1, r[tid] + 1], axis=1).astype(np.float64)
    area = np.abs(clip_area(traps[tid], boxes))
    np.add.at(cov, (r[tid], col), area)
    return cov


# ------------------------------------------------------------------------------------------
# Triangles: barycentric interpolation, ownership by the binary rule


def owned_by_triangle(shape, vertices, triangles):
    """Index of the triangle that owns each pixel (-1 for none; the largest index where
    triangles overlap), by the binary fill's centre rule."""
    owner = np.full(shape, -1, np.int64)
    vertices = np.asarray(vertices, np.float64)
    for t, tri in enumerate(np.asarray(triangles)):
        owner[polygon_mask(shape, [vertices[tri]])] = t
    return owner


def gouraud_triangles(shape, vertices, triangles, values):
    """Per-vertex values interpolated over each triangle at pixel centres (float64); pixels
    no triangle owns are 0. ``values`` (V,) gives (rows, cols), (V, C) gives (rows, cols, C).
    """
    rows, cols = shape
    vertices = np.asarray(vertices, np.float64)
    values = np.asarray(values, np.float64)
    vals = values[:, None] if values.ndim == 1 else values
    out = np.zeros((rows, cols, vals.shape[1]))
    owner = owned_by_triangle(shape, vertices, triangles)
    for t, tri in enumerate(np.asarray(triangles)):
        rr, cc = np.nonzero(owner == t)
        if rr.size == 0:
            continue
        p = np.stack([cc + 0.5, rr + 0.5], axis=1)
        a, b, c = vertices[tri]
        m = np.array([b - a, c - a]).T  # columns: edges
        lam = np.linalg.solve(m, (p - a).T).T  # (n, 2): weights of b and c
        w = np.column_stack([1 - lam.sum(axis=1), lam])
        out[rr, cc] = w @ vals[tri]
    return out[..., 0] if values.ndim == 1 else out


# ------------------------------------------------------------------------------------------
# Seed fill: the lecture notes' stack algorithm


def seed_fill_stack(image, seed, value, *, boundary=None, connectivity=4, tolerance=0.0):
    """The lecture notes' iterative seed fill on a copy of ``image`` (2-D, or 3-D with channels).

    Boundary-defined (``boundary`` given): push the seed; while the stack is not empty, pop a
    pixel and paint it; push every neighbour (right, up, left, down; then the diagonals for
    8-connectivity) that is neither a boundary pixel (every channel within ``tolerance`` of
    ``boundary``) nor painted (every channel equal to ``value``). Interior-defined: the
    pixels reachable from the seed through pixels within ``tolerance`` of the seed's value
    (NaN never is), visited once each, are painted.
    """
    img = np.array(image, copy=True)
    rows, cols = img.shape[:2]
    pix = img.reshape(rows, cols, -1)
    fill = np.broadcast_to(np.asarray(value, img.dtype), pix.shape[2:]).copy()
    steps = [(0, 1), (-1, 0), (0, -1), (1, 0)]
    if connectivity == 8:
        steps += [(-1, 1), (-1, -1), (1, -1), (1, 1)]
    r0, c0 = seed
    as64 = pix.astype(np.float64)
    if boundary is not None:
        bnd = np.broadcast_to(np.asarray(boundary, np.float64), pix.shape[2:])

        def blocked(r, c):
            is_boundary = bool(np.all(np.abs(as64[r, c] - bnd) <= tolerance))
            painted = bool(np.all(pix[r, c] == fill))
            return is_boundary or painted

        stack = [(r0, c0)]
        while stack:
            r, c = stack.pop()
            pix[r, c] = fill
            for dr, dc in steps:
                rn, cn = r + dr, c + dc
                if 0 <= rn < rows and 0 <= cn < cols and not blocked(rn, cn):
                    stack.append((rn, cn))
        return img
    ref = as64[r0, c0].copy()
    lo, hi = ref - tolerance, ref + tolerance
    if img.dtype.kind in "iub":
        lo, hi = np.ceil(lo), np.floor(hi)
    else:  # the bounds in the image's precision
        lo, hi = lo.astype(img.dtype).astype(np.float64), hi.astype(img.dtype).astype(np.float64)
    match = np.all((as64 >= lo) & (as64 <= hi), axis=2)
    seen = np.zeros((rows, cols), bool)
    seen[r0, c0] = True
    stack = [(r0, c0)]
    while stack:
        r, c = stack.pop()
        pix[r, c] = fill
        for dr, dc in steps:
            rn, cn = r + dr, c + dc
            if 0 <= rn < rows and 0 <= cn < cols and not seen[rn, cn] and match[rn, cn]:
                seen[rn, cn] = True
                stack.append((rn, cn))
    return img
