"""Float64 references for texlib.filters and texlib.resample.

Border modes are defined here independently of texlib, through ``numpy.pad`` (whose names
differ: scipy's ``reflect`` is numpy's ``symmetric``, scipy's ``mirror`` numpy's
``reflect``, ``nearest`` is ``edge``). The filters are scipy.ndimage applied channel by
channel in float64 (texlib promises scipy's results); resampling is written from the
formulas (half-pixel centres, the lecture notes' bilinear formula of docs/lectures.md,
Resampling, exact area averages).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import scipy.ndimage as ndi

__all__ = [
    "NUMPY_MODE",
    "area_matrix",
    "area_resize",
    "bilinear",
    "border_map",
    "correlate_separable",
    "linear_resize",
    "per_channel",
    "reach",
    "scipy_gaussian",
]

#: scipy.ndimage mode name -> numpy.pad mode name (constant handled with cval).
NUMPY_MODE = {
    "reflect": "symmetric",
    "mirror": "reflect",
    "nearest": "edge",
    "wrap": "wrap",
    "constant": "constant",
}


def border_map(index, n, mode):
    """The sample each index in ``index`` reads on an axis of ``n`` (-1: cval), via np.pad."""
    index = np.asarray(index, dtype=np.int64)
    width = int(max(0, -index.min(), index.max() - n + 1)) + 1
    if mode == "constant":
        padded = np.pad(np.arange(n), width, mode="constant", constant_values=-1)
    elif mode == "mirror" and n == 1:
        padded = np.zeros(n + 2 * width, np.int64)  # numpy refuses to reflect one sample
    else:
        padded = np.pad(np.arange(n), width, mode=NUMPY_MODE[mode])
    return padded[index + width]


def per_channel(fn, image, *args, **kwargs):
    """Apply a 2-D float64 function to each channel of a (rows, cols[, channels]) array."""
    image = np.asarray(image, dtype=np.float64)
    if image.ndim == 2:
        return fn(image, *args, **kwargs)
    return np.stack([fn(image[..., k], *args, **kwargs) for k in range(image.shape[2])], -1)


def _correlate_axis(image, weights, origin, axis, mode, cval):
    n = image.shape[axis]
    out = np.zeros(image.shape, np.float64)
    for k, w in enumerate(weights):
        src = border_map(np.arange(n) + k - origin, n, mode)
        taken = np.take(image, np.maximum(src, 0), axis=axis)
        if mode == "constant":
            shape = [1, 1]
            shape[axis] = n
            taken = np.where((src < 0).reshape(shape), cval, taken)
        out += w * taken
    return out


def correlate_separable(image, wy, ry0, wx, rx0, mode, cval=0.0):
    """scipy's two 1-D passes (axis 0, then axis 1, each extended by ``mode``), from np.pad
    border maps: out = sum_k wx[k] mid(., x - rx0 + k), mid = sum_k wy[k] in(y - ry0 + k, .)."""
    mid = _correlate_axis(np.asarray(image, np.float64), wy, ry0, 0, mode, cval)
    return _correlate_axis(mid, wx, rx0, 1, mode, cval)


def reach(mask, taps, mode):
    """Pixels whose window (offsets ``taps = ((dy0, dy1), (dx0, dx1))``) holds a True of
    ``mask``, the window extended by ``mode`` (constant mode never reaches outside)."""
    rows, cols = mask.shape
    out = np.zeros_like(mask)
    for dy in range(taps[0][0], taps[0][1] + 1):
        iy = border_map(np.arange(rows) + dy, rows, mode)
        for dx in range(taps[1][0], taps[1][1] + 1):
            ix = border_map(np.arange(cols) + dx, cols, mode)
            hit = mask[np.maximum(iy, 0)][:, np.maximum(ix, 0)]
            hit = hit & (iy >= 0)[:, None] & (ix >= 0)[None, :]
            out |= hit
    return out


def bilinear(image, u, v, mode, cval=0.0):
    """The lecture notes' bilinear formula at texture coordinates (u, v), float64.

    a = u cols - 1/2, i = floor(a), dx = a - i (b, j, dy from v and rows);
    T(a, b) = (1-dx)(1-dy) T[i,j] + dx(1-dy) T[i+1,j] + (1-dx) dy T[i,j+1] + dx dy T[i+1,j+1]
    with T[i, j] = image[j, i] and out-of-range taps mapped by ``mode``.
    """
    image = np.asarray(image, np.float64)
    rows, cols = image.shape[:2]
    a = np.asarray(u, np.float64) * cols - 0.5
    b = np.asarray(v, np.float64) * rows - 0.5
    i, j = np.floor(a).astype(np.int64), np.floor(b).astype(np.int64)
    dx, dy = a - i, b - j
    if image.ndim == 3:
        dx, dy = dx[..., None], dy[..., None]

    def tex(ii, jj):
        ci, cj = border_map(ii.ravel(), cols, mode), border_map(jj.ravel(), rows, mode)
        vals = image[np.maximum(cj, 0), np.maximum(ci, 0)]
        out = np.where(((ci < 0) | (cj < 0)).reshape((-1,) + (1,) * (image.ndim - 2)), cval, vals)
        return out.reshape(ii.shape + image.shape[2:])

    return (
        (1 - dx) * (1 - dy) * tex(i, j)
        + dx * (1 - dy) * tex(i + 1, j)
        + (1 - dx) * dy * tex(i, j + 1)
        + dx * dy * tex(i + 1, j + 1)
    )


def area_matrix(n, m):
    """(m, n) matrix of exact area weights: output i covers input [i n/m, (i+1) n/m)."""
    mat = np.zeros((m, n))
    for i in range(m):
        lo, hi = Fraction(i * n, m), Fraction((i + 1) * n, m)
        for j in range(int(lo), min(n, int(np.ceil(hi)))):
            overlap = min(hi, j + 1) - max(lo, Fraction(j))
            if overlap > 0:
                mat[i, j] = float(overlap / (hi - lo))
    return mat


def area_resize(image, shape):
    """Exact area-average resize (cv2 INTER_AREA, skimage resize_local_mean), float64."""
    image = np.asarray(image, np.float64)
    ay, ax = area_matrix(image.shape[0], shape[0]), area_matrix(image.shape[1], shape[1])
    return np.einsum("ri,ij...,cj->rc...", ay, image, ax)


def linear_resize(image, shape, mode="nearest", cval=0.0):
    """Bilinear resize with half-pixel centres, float64: output (r, c) is the bilinear formula
    at texture coordinates ((c + 0.5)/out_cols, (r + 0.5)/out_rows); "nearest" clamps the
    sample position into [first centre, last centre] (OpenCV/skimage "edge")."""
    image = np.asarray(image, np.float64)
    rows, cols = image.shape[:2]
    v = (np.arange(shape[0]) + 0.5) / shape[0]
    u = (np.arange(shape[1]) + 0.5) / shape[1]
    if mode == "nearest":
        u = np.clip(u, 0.5 / cols, (cols - 0.5) / cols)
        v = np.clip(v, 0.5 / rows, (rows - 0.5) / rows)
    uu, vv = np.meshgrid(u, v)
    return bilinear(image, uu, vv, mode, cval)


def scipy_gaussian(image, sigma, mode, cval=0.0, truncate=4.0):
    """scipy.ndimage.gaussian_filter per channel in float64."""
    return per_channel(ndi.gaussian_filter, image, sigma, mode=mode, cval=cval, truncate=truncate)
