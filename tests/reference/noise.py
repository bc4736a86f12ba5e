"""Float64 NumPy reference of texlib's noise, written from ``docs/noise_spec.md``.

This module is an independent re-implementation of the spec that the test suite compares the
OpenCL kernels against. It favours clarity over speed: every step of the spec appears once,
in the spec's own order and notation, vectorised over samples with NumPy (Python loops only
run over corners and octaves). All real arithmetic is float64 throughout; all hashing is on
unsigned 32-bit words, carried in ``uint64`` arrays and masked with ``0xFFFFFFFF`` so that no
NumPy overflow warning can ever fire.

Section numbers in the docstrings refer to ``docs/noise_spec.md``.

Lattice positions may be huge (1e9 and far beyond, negative too): ``floor`` is taken in
float64, cells are int64 and they are reduced modulo 2^32 only when hashed, exactly as in the
spec. Beyond ``|p| >= 2**62`` (where int64 would overflow) the cells returned by
:func:`lattice` are already reduced (modulo 2^32, or modulo the period), which the hash cannot
tell apart.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Sequence

import numpy as np

__all__ = [
    "PX",
    "PY",
    "PZ",
    "catmull_rom_weights",
    "fade",
    "fractal",
    "grad2",
    "grad3",
    "hash2",
    "hash3",
    "lattice",
    "lerp",
    "mix",
    "octave_offset",
    "octave_seed",
    "perlin2",
    "perlin3",
    "pixel_centres",
    "render_fractal",
    "render_perlin",
    "render_value",
    "render_white",
    "seed_word",
    "value2",
    "value3",
    "white2",
    "white3",
]

MASK32 = 0xFFFFFFFF
_MASK = np.uint64(MASK32)

PX = 0x9E3779B1
PY = 0x85EBCA77
PZ = 0xC2B2AE3D
# 3D Perlin is divided by its exact maximum, rounded up (spec section 4).
PERLIN3_NORM = 1.0 / 1.0363539

_OCTAVE_SEED_MUL = 0x9E3779B9
_OFFSET_SALT = 0x68E31DA4

SQRT2 = math.sqrt(2.0)

# Untiled lattice positions are clamped to +-(2**51 - 1) before the split (section 3).
SPLIT_LIMIT = float(2**51 - 1)
# Largest |floor(p)| that we convert to int64 directly (int64 holds up to 2**63 - 1).
_INT64_SAFE = float(2**62)


# --------------------------------------------------------------------------------------------
# Section 2: hash
# --------------------------------------------------------------------------------------------


def _u32(x) -> np.ndarray:
    """Reduce integers (Python ints, int/uint arrays, 0-d arrays) modulo 2^32, as uint64.

    Parameters
    ----------
    x : int or array_like of integers
        Any integer values, negative allowed.

    Returns
    -------
    numpy.ndarray
        ``uint64`` array (0-d for scalar input) holding ``x mod 2**32``.
    """
    if isinstance(x, (int, np.integer)) and not isinstance(x, bool):
        return np.array(int(x) % 2**32, dtype=np.uint64)
    a = np.asarray(x)
    if a.dtype.kind == "u":
        return a.astype(np.uint64) & _MASK
    if a.dtype.kind == "i":
        # int64 & 0xFFFFFFFF is non-negative and equals x mod 2^32 (two's complement).
        return (a.astype(np.int64) & np.int64(MASK32)).astype(np.uint64)
    if a.dtype.kind == "O":
        return np.vectorize(lambda v: int(v) % 2**32, otypes=[np.uint64])(a)
    raise TypeError(f"expected integers, got dtype {a.dtype}")


def _mul32(a: np.ndarray, c: int) -> np.ndarray:
    """``a * c mod 2^32`` for ``a`` a uint64 array of 32-bit words and ``c < 2^32``."""
    # Both factors are < 2^32, so the product is < 2^64 and exact in uint64.
    return (a * np.uint64(c)) & _MASK


def _mix_u64(h: np.ndarray) -> np.ndarray:
    """lowbias32 on 32-bit words held in a uint64 array (result also uint64)."""
    h = h ^ (h >> np.uint64(16))
    h = _mul32(h, 0x7FEB352D)
    h = h ^ (h >> np.uint64(15))
    h = _mul32(h, 0x846CA68B)
    h = h ^ (h >> np.uint64(16))
    return h


def mix(h) -> np.ndarray:
    """The "lowbias32" 32-bit finaliser of spec section 2.

    Parameters
    ----------
    h : int or array_like of integers
        Input words; reduced modulo 2^32 first (so negative ints and int64 arrays are fine).

    Returns
    -------
    numpy.ndarray
        ``uint32`` array of the same shape (0-d for scalar input).
    """
    return _mix_u64(_u32(h)).astype(np.uint32)


def seed_word(seed) -> np.ndarray:
    """``seed_word(seed) = mix(seed)`` (section 2), as a 0-d or n-d uint64 array."""
    return _mix_u64(_u32(seed))


def hash2(i, j, seed) -> np.ndarray:
    """``mix((i * PX) ^ (j * PY) ^ seed_word(seed))`` (section 2).

    Parameters
    ----------
    i, j : array_like of int
        Lattice cell indices (any integers; reduced modulo 2^32).
    seed : int
        Seed in ``[0, 2**32)``.

    Returns
    -------
    numpy.ndarray
        ``uint32`` hashes, broadcast shape of ``i`` and ``j``.
    """
    return _hash2_u64(i, j, seed).astype(np.uint32)


def hash3(i, j, k, seed) -> np.ndarray:
    """``mix((i * PX) ^ (j * PY) ^ (k * PZ) ^ seed_word(seed))`` (section 2).

    Parameters
    ----------
    i, j, k : array_like of int
        Lattice cell indices (any integers; reduced modulo 2^32).
    seed : int
        Seed in ``[0, 2**32)``.

    Returns
    -------
    numpy.ndarray
        ``uint32`` hashes, broadcast shape of ``i``, ``j`` and ``k``.
    """
    return _hash3_u64(i, j, k, seed).astype(np.uint32)


def _hash2_u64(i, j, seed) -> np.ndarray:
    h = _mul32(_u32(i), PX) ^ _mul32(_u32(j), PY) ^ seed_word(seed)
    return _mix_u64(h)


def _hash3_u64(i, j, k, seed) -> np.ndarray:
    h = _mul32(_u32(i), PX) ^ _mul32(_u32(j), PY) ^ _mul32(_u32(k), PZ) ^ seed_word(seed)
    return _mix_u64(h)


def _check_seed(seed) -> int:
    seed = int(seed)
    if not 0 <= seed < 2**32:
        raise ValueError(f"seed must be in [0, 2**32), got {seed}")
    return seed


# --------------------------------------------------------------------------------------------
# Section 1: pixel centres
# --------------------------------------------------------------------------------------------


def pixel_centres(
    shape: tuple[int, int], region: Sequence[float] = (0.0, 0.0, 1.0, 1.0)
) -> tuple[np.ndarray, np.ndarray]:
    """Pixel-centre coordinates of a render (section 1).

    Parameters
    ----------
    shape : (rows, cols)
        Render shape.
    region : (x0, y0, x1, y1)
        Region covered by the render.

    Returns
    -------
    x, y : numpy.ndarray
        float64 arrays of ``shape``: ``x = x0 + (c + 0.5) * ((x1 - x0) / cols)`` and
        ``y = y0 + (r + 0.5) * ((y1 - y0) / rows)``.
    """
    rows, cols = (int(n) for n in shape)
    x0, y0, x1, y1 = (float(v) for v in region)
    c = np.arange(cols, dtype=np.float64)
    r = np.arange(rows, dtype=np.float64)
    xs = x0 + (c + 0.5) * ((x1 - x0) / cols)
    ys = y0 + (r + 0.5) * ((y1 - y0) / rows)
    x = np.broadcast_to(xs[None, :], (rows, cols)).copy()
    y = np.broadcast_to(ys[:, None], (rows, cols)).copy()
    return x, y


# --------------------------------------------------------------------------------------------
# Section 3: lattice split
# --------------------------------------------------------------------------------------------


def _as_period(period) -> int | None:
    """Validate a tile period: None, or a positive integer (integral floats accepted)."""
    if period is None:
        return None
    p = float(period)
    if not (p.is_integer() and p >= 1):
        raise ValueError(f"tile period must be a positive integer, got {period!r}")
    return int(p)


def lattice(p, period=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split lattice positions into cell, next cell and fraction (section 3).

    Parameters
    ----------
    p : array_like of float
        Lattice positions (already multiplied by ``scale``), converted to float64.
    period : int or None
        Tile period ``P``; when given, ``cell = floor(p) mod P`` and ``next = (cell+1) mod P``.

    Returns
    -------
    cell, next : numpy.ndarray
        int64 arrays, ready for hashing (the hash reduces them modulo 2^32). Without a period
        ``cell = floor(clamp(p, -L, L))`` (``L = 2**51 - 1``) and ``next = cell + 1``; tiled, for
        ``|p| >= 2**62`` the cell is given already reduced modulo the period.
    f : numpy.ndarray
        float64 ``p - floor(p)``.
    """
    period = _as_period(period)
    p = np.asarray(p, dtype=np.float64)
    if period is None:
        p = np.clip(p, -SPLIT_LIMIT, SPLIT_LIMIT)  # untiled positions are clamped first
    fl = np.floor(p)
    f = p - fl

    flat = np.atleast_1d(fl)
    cell = np.empty(flat.shape, dtype=np.int64)
    small = np.abs(flat) < _INT64_SAFE
    cell[small] = flat[small].astype(np.int64)
    # Huge tiled cells: floor(p) is an exact integer in float64 and its mod is exact.
    # NaN (the only untiled value left here) takes cell 0, as in the kernel's split.
    huge = flat[~small]
    if period is not None:
        huge = np.where(np.isnan(huge), 0.0, np.mod(huge, float(period)))
    cell[~small] = np.where(np.isnan(huge), 0.0, huge).astype(np.int64)
    cell = cell.reshape(fl.shape)

    if period is None:
        nxt = cell + 1
    else:
        cell = np.mod(cell, period)
        nxt = np.mod(cell + 1, period)
    return cell, np.asarray(nxt), f


def _offset_cell(cell: np.ndarray, d: int, period: int | None) -> np.ndarray:
    """``cell + d`` (mod ``period`` when tileable), used for the bicubic neighbours."""
    out = cell + d
    return out if period is None else np.mod(out, period)


# --------------------------------------------------------------------------------------------
# Section 4: gradient noise
# --------------------------------------------------------------------------------------------


def fade(t):
    """Quintic fade ``t^3 (t (6 t - 15) + 10)`` (section 4)."""
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0)


def lerp(a, b, t):
    """``a + t (b - a)`` (section 4)."""
    return a + t * (b - a)


# Gradient table of the 2D noise, indexed by g = h >> 29 (section 4).
_G2X = np.array([1.0, -1.0, 1.0, -1.0, SQRT2, -SQRT2, 0.0, 0.0])
_G2Y = np.array([1.0, 1.0, -1.0, -1.0, 0.0, 0.0, SQRT2, -SQRT2])


def grad2(h, dx, dy) -> np.ndarray:
    """Dot product of the 2D gradient picked by ``g = h >> 29`` with ``(dx, dy)``.

    Parameters
    ----------
    h : array_like of uint
        Corner hashes (32-bit words).
    dx, dy : array_like of float
        Offsets from the corner, ``(fx - a, fy - b)``.

    Returns
    -------
    numpy.ndarray
        float64 ``dot(grad(h), (dx, dy))``.
    """
    g = (_u32(h) >> np.uint64(29)).astype(np.intp)
    return _G2X[g] * dx + _G2Y[g] * dy


def grad3(h, dx, dy, dz) -> np.ndarray:
    """Perlin's 2002 3D gradient of ``g = h >> 28`` dotted with ``(dx, dy, dz)`` (section 4).

    Parameters
    ----------
    h : array_like of uint
        Corner hashes (32-bit words).
    dx, dy, dz : array_like of float
        Offsets from the corner.

    Returns
    -------
    numpy.ndarray
        float64 ``(±u) + (±v)`` as in the spec.
    """
    g = (_u32(h) >> np.uint64(28)).astype(np.int64)
    dx, dy, dz = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in (dx, dy, dz)))
    u = np.where(g < 8, dx, dy)
    v = np.where(g < 4, dy, np.where((g == 12) | (g == 14), dx, dz))
    u = np.where(g & 1, -u, u)
    v = np.where(g & 2, -v, v)
    return u + v


def perlin2(px, py, seed, period=None) -> np.ndarray:
    """2D improved Perlin (gradient) noise at lattice positions (section 4).

    Parameters
    ----------
    px, py : array_like of float
        Lattice positions (``scale * x``, ``scale * y``).
    seed : int
        Seed in ``[0, 2**32)``.
    period : int or None
        Tile period in lattice units.

    Returns
    -------
    numpy.ndarray
        float64 noise values.
    """
    seed = _check_seed(seed)
    ci, ni, fx = lattice(px, period)
    cj, nj, fy = lattice(py, period)
    u, v = fade(fx), fade(fy)
    d00 = grad2(_hash2_u64(ci, cj, seed), fx, fy)
    d10 = grad2(_hash2_u64(ni, cj, seed), fx - 1.0, fy)
    d01 = grad2(_hash2_u64(ci, nj, seed), fx, fy - 1.0)
    d11 = grad2(_hash2_u64(ni, nj, seed), fx - 1.0, fy - 1.0)
    return lerp(lerp(d00, d10, u), lerp(d01, d11, u), v)


def perlin3(px, py, pz, seed, period=None) -> np.ndarray:
    """3D improved Perlin (gradient) noise at lattice positions (section 4).

    Parameters
    ----------
    px, py, pz : array_like of float
        Lattice positions.
    seed : int
        Seed in ``[0, 2**32)``.
    period : int or None
        Tile period in lattice units.

    Returns
    -------
    numpy.ndarray
        float64 noise values (trilinear ``lerp`` with fade weights, x innermost).
    """
    seed = _check_seed(seed)
    ci, ni, fx = lattice(px, period)
    cj, nj, fy = lattice(py, period)
    ck, nk, fz = lattice(pz, period)
    u, v, w = fade(fx), fade(fy), fade(fz)

    def d(a: int, b: int, c: int) -> np.ndarray:
        h = _hash3_u64(ni if a else ci, nj if b else cj, nk if c else ck, seed)
        return grad3(h, fx - a, fy - b, fz - c)

    z0 = lerp(lerp(d(0, 0, 0), d(1, 0, 0), u), lerp(d(0, 1, 0), d(1, 1, 0), u), v)
    z1 = lerp(lerp(d(0, 0, 1), d(1, 0, 1), u), lerp(d(0, 1, 1), d(1, 1, 1), u), v)
    return lerp(z0, z1, w) * PERLIN3_NORM


# --------------------------------------------------------------------------------------------
# Section 5: value noise
# --------------------------------------------------------------------------------------------

_VAL_SCALE = 2.0**-23
_WHITE_SCALE = 2.0**-24


def _val(h: np.ndarray) -> np.ndarray:
    """Lattice value ``(h >> 8) * 2^-23 - 1`` in ``[-1, 1)``."""
    return (h >> np.uint64(8)).astype(np.float64) * _VAL_SCALE - 1.0


def catmull_rom_weights(t) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Catmull-Rom (Keys, a = -0.5) weights for cells ``-1, 0, 1, 2`` at fraction ``t``.

    Parameters
    ----------
    t : array_like of float
        Fraction in ``[0, 1)``.

    Returns
    -------
    w_m1, w_0, w_1, w_2 : numpy.ndarray
        float64 weights (they sum to 1).
    """
    t = np.asarray(t, dtype=np.float64)
    t2 = t * t
    t3 = t2 * t
    return (
        (-t3 + 2.0 * t2 - t) / 2.0,
        (3.0 * t3 - 5.0 * t2 + 2.0) / 2.0,
        (-3.0 * t3 + 4.0 * t2 + t) / 2.0,
        (t3 - t2) / 2.0,
    )


_CUBIC_OFFSETS = (-1, 0, 1, 2)
_BICUBIC_NORM = 1.25


def _check_interp(interp: str) -> None:
    if interp not in ("bilinear", "bicubic"):
        raise ValueError(f"interp must be 'bilinear' or 'bicubic', got {interp!r}")


def value2(px, py, seed, interp: str = "bilinear", period=None) -> np.ndarray:
    """2D value noise at lattice positions (section 5).

    Parameters
    ----------
    px, py : array_like of float
        Lattice positions.
    seed : int
        Seed in ``[0, 2**32)``.
    interp : {"bilinear", "bicubic"}
        Bilinear (plain ``fx, fy`` weights, C0) or Catmull-Rom bicubic over cells
        ``cell-1 .. cell+2`` divided by ``1.25**2`` (C1).
    period : int or None
        Tile period in lattice units.

    Returns
    -------
    numpy.ndarray
        float64 noise values in ``[-1, 1]``.
    """
    _check_interp(interp)
    seed = _check_seed(seed)
    period = _as_period(period)
    ci, ni, fx = lattice(px, period)
    cj, nj, fy = lattice(py, period)
    if interp == "bilinear":
        v00 = _val(_hash2_u64(ci, cj, seed))
        v10 = _val(_hash2_u64(ni, cj, seed))
        v01 = _val(_hash2_u64(ci, nj, seed))
        v11 = _val(_hash2_u64(ni, nj, seed))
        return lerp(lerp(v00, v10, fx), lerp(v01, v11, fx), fy)

    wx = catmull_rom_weights(fx)
    wy = catmull_rom_weights(fy)
    xs = [_offset_cell(ci, d, period) for d in _CUBIC_OFFSETS]
    ys = [_offset_cell(cj, d, period) for d in _CUBIC_OFFSETS]
    total = np.zeros(np.broadcast_shapes(fx.shape, fy.shape))
    for b in range(4):
        row = np.zeros_like(total)
        for a in range(4):
            row = row + wx[a] * _val(_hash2_u64(xs[a], ys[b], seed))
        total = total + wy[b] * row
    return total / _BICUBIC_NORM**2


def value3(px, py, pz, seed, interp: str = "bilinear", period=None) -> np.ndarray:
    """3D value noise at lattice positions (section 5).

    Parameters
    ----------
    px, py, pz : array_like of float
        Lattice positions.
    seed : int
        Seed in ``[0, 2**32)``.
    interp : {"bilinear", "bicubic"}
        Trilinear (``"bilinear"``) or Catmull-Rom tricubic divided by ``1.25**3``.
    period : int or None
        Tile period in lattice units.

    Returns
    -------
    numpy.ndarray
        float64 noise values in ``[-1, 1]``.
    """
    _check_interp(interp)
    seed = _check_seed(seed)
    period = _as_period(period)
    ci, ni, fx = lattice(px, period)
    cj, nj, fy = lattice(py, period)
    ck, nk, fz = lattice(pz, period)
    if interp == "bilinear":

        def v(a: int, b: int, c: int) -> np.ndarray:
            return _val(_hash3_u64(ni if a else ci, nj if b else cj, nk if c else ck, seed))

        z0 = lerp(lerp(v(0, 0, 0), v(1, 0, 0), fx), lerp(v(0, 1, 0), v(1, 1, 0), fx), fy)
        z1 = lerp(lerp(v(0, 0, 1), v(1, 0, 1), fx), lerp(v(0, 1, 1), v(1, 1, 1), fx), fy)
        return lerp(z0, z1, fz)

    wx = catmull_rom_weights(fx)
    wy = catmull_rom_weights(fy)
    wz = catmull_rom_weights(fz)
    xs = [_offset_cell(ci, d, period) for d in _CUBIC_OFFSETS]
    ys = [_offset_cell(cj, d, period) for d in _CUBIC_OFFSETS]
    zs = [_offset_cell(ck, d, period) for d in _CUBIC_OFFSETS]
    total = np.zeros(np.broadcast_shapes(fx.shape, fy.shape, fz.shape))
    for c in range(4):
        plane = np.zeros_like(total)
        for b in range(4):
            row = np.zeros_like(total)
            for a in range(4):
                row = row + wx[a] * _val(_hash3_u64(xs[a], ys[b], zs[c], seed))
            plane = plane + wy[b] * row
        total = total + wz[c] * plane
    return total / _BICUBIC_NORM**3


# --------------------------------------------------------------------------------------------
# Section 6: white noise
# --------------------------------------------------------------------------------------------


def _white(h: np.ndarray) -> np.ndarray:
    return (h >> np.uint64(8)).astype(np.float64) * _WHITE_SCALE


def white2(px, py, seed, period=None) -> np.ndarray:
    """2D white noise ``(hash2(cell) >> 8) * 2^-24`` in ``[0, 1)``, constant per cell.

    Parameters
    ----------
    px, py : array_like of float
        Lattice positions.
    seed : int
        Seed in ``[0, 2**32)``.
    period : int or None
        Tile period in lattice units.

    Returns
    -------
    numpy.ndarray
        float64 values in ``[0, 1)``.
    """
    seed = _check_seed(seed)
    ci, _, _ = lattice(px, period)
    cj, _, _ = lattice(py, period)
    return _white(_hash2_u64(ci, cj, seed))


def white3(px, py, pz, seed, period=None) -> np.ndarray:
    """3D white noise ``(hash3(cell) >> 8) * 2^-24`` in ``[0, 1)``, constant per cell.

    Parameters
    ----------
    px, py, pz : array_like of float
        Lattice positions.
    seed : int
        Seed in ``[0, 2**32)``.
    period : int or None
        Tile period in lattice units.

    Returns
    -------
    numpy.ndarray
        float64 values in ``[0, 1)``.
    """
    seed = _check_seed(seed)
    ci, _, _ = lattice(px, period)
    cj, _, _ = lattice(py, period)
    ck, _, _ = lattice(pz, period)
    return _white(_hash3_u64(ci, cj, ck, seed))


# --------------------------------------------------------------------------------------------
# Section 7: fractal sums
# --------------------------------------------------------------------------------------------


def octave_seed(seed: int, k: int) -> int:
    """``seed_0 = seed``, ``seed_k = mix(seed ^ (k * 0x9E3779B9))`` for ``k >= 1``."""
    if k == 0:
        return int(seed)
    return int(mix((int(seed) ^ (k * _OCTAVE_SEED_MUL)) % 2**32))


def octave_offset(seed_k: int, k: int) -> tuple[float, float, float]:
    """Per-axis offset ``o_k = (ox, oy, oz)`` of octave ``k`` (``o_0 = 0``), section 7."""
    if k == 0:
        return (0.0, 0.0, 0.0)
    q = int(mix(int(seed_k) ^ _OFFSET_SALT))
    return ((q & 0xFFFF) / 65536.0, (q >> 16) / 65536.0, (int(mix(q)) & 0xFFFF) / 65536.0)


def fractal(
    base: Callable[..., np.ndarray],
    positions: Sequence,
    seed: int,
    *,
    octaves: int,
    lacunarity: float = 2.0,
    gain: float = 0.5,
    kind: str = "fbm",
    period=None,
) -> np.ndarray:
    """Fractal sum of a base generator (section 7).

    Parameters
    ----------
    base : callable
        A generator of this module, called as ``base(*positions_k, seed_k, period=period_k)``
        (period by keyword, so that ``functools.partial(value2, interp=...)`` works although
        ``interp`` comes before ``period`` in :func:`value2`).
    positions : tuple of 2 or 3 array_like
        Lattice positions per axis (x, y[, z]).
    seed : int
        Seed in ``[0, 2**32)``.
    octaves : int
        Number of octaves (>= 1).
    lacunarity, gain : float
        Frequency and amplitude ratio between octaves (float64 products in order).
    kind : {"fbm", "turbulence", "ridged"}
        The sum.
    period : int or None
        Tile period ``P_0``; ``P_{k+1} = P_k * lacunarity`` (must stay integral).

    Returns
    -------
    numpy.ndarray
        float64 sum normalised by ``sum_k amp_k``.
    """
    if kind not in ("fbm", "turbulence", "ridged"):
        raise ValueError(f"kind must be 'fbm', 'turbulence' or 'ridged', got {kind!r}")
    octaves = int(octaves)
    if octaves < 1:
        raise ValueError("octaves must be >= 1")
    if len(positions) not in (2, 3):
        raise ValueError("positions must hold 2 or 3 arrays")
    seed = _check_seed(seed)
    pos = [np.asarray(p, dtype=np.float64) for p in positions]

    freq = 1.0
    amp = 1.0
    per = None if period is None else float(period)
    acc = None
    amp_sum = 0.0
    r_prev = None
    for k in range(octaves):
        seed_k = octave_seed(seed, k)
        o_k = octave_offset(seed_k, k)
        pos_k = [p * freq + o_k[axis] for axis, p in enumerate(pos)]
        n_k = base(*pos_k, seed_k, period=_as_period(per))
        if kind == "fbm":
            term = n_k
        elif kind == "turbulence":
            term = np.abs(n_k)
        else:
            s_k = 1.0 - np.abs(n_k)
            r_k = s_k if r_prev is None else s_k * np.clip(2.0 * r_prev, 0.0, 1.0)
            r_prev = r_k
            term = r_k
        acc = amp * term if acc is None else acc + amp * term
        amp_sum = amp_sum + amp
        freq = freq * lacunarity
        amp = amp * gain
        if per is not None:
            per = per * lacunarity
    return acc / amp_sum


# --------------------------------------------------------------------------------------------
# Render wrappers (2D, at = (x, y))
# --------------------------------------------------------------------------------------------

_DEFAULT_REGION = (0.0, 0.0, 1.0, 1.0)


def _render_positions(shape, scale, region) -> tuple[np.ndarray, np.ndarray]:
    x, y = pixel_centres(shape, _DEFAULT_REGION if region is None else region)
    return scale * x, scale * y


def _tile_period(scale, tileable: bool) -> int | None:
    return _as_period(scale) if tileable else None


def render_perlin(shape, *, scale, seed, tileable=False, region=None) -> np.ndarray:
    """Render 2D Perlin noise at ``p = scale * (x, y)`` of the pixel centres.

    Parameters
    ----------
    shape : (rows, cols)
        Render shape.
    scale : float
        Lattice cells per unit of ``x``/``y`` (an integer when ``tileable``).
    seed : int
        Seed.
    tileable : bool
        Use period ``P = scale``.
    region : (x0, y0, x1, y1) or None
        Region (default ``(0, 0, 1, 1)``).

    Returns
    -------
    numpy.ndarray
        float64 image of ``shape``.
    """
    px, py = _render_positions(shape, scale, region)
    return perlin2(px, py, seed, _tile_period(scale, tileable))


def render_value(shape, *, scale, seed, interp, tileable=False, region=None) -> np.ndarray:
    """Render 2D value noise (``interp`` "bilinear" or "bicubic"); see :func:`render_perlin`.

    Returns
    -------
    numpy.ndarray
        float64 image of ``shape``.
    """
    px, py = _render_positions(shape, scale, region)
    return value2(px, py, seed, interp=interp, period=_tile_period(scale, tileable))


def render_white(shape, *, scale, seed, region=None, tileable=False) -> np.ndarray:
    """Render 2D white noise; see :func:`render_perlin`.

    Returns
    -------
    numpy.ndarray
        float64 image of ``shape`` in ``[0, 1)``.
    """
    px, py = _render_positions(shape, scale, region)
    return white2(px, py, seed, _tile_period(scale, tileable))


_BASES_2D = {"perlin": perlin2, "value": value2, "white": white2}


def render_fractal(
    kind,
    base_name,
    shape,
    *,
    scale,
    seed,
    octaves,
    lacunarity,
    gain,
    tileable=False,
    region=None,
    interp="bilinear",
) -> np.ndarray:
    """Render a 2D fractal sum (section 7) of a named base generator.

    Parameters
    ----------
    kind : {"fbm", "turbulence", "ridged"}
        The sum.
    base_name : {"perlin", "value", "white"}
        Base generator (``interp`` applies to "value").
    shape, scale, seed, tileable, region
        As in :func:`render_perlin`; with ``tileable`` the period is ``P_0 = scale``.
    octaves : int
        Number of octaves.
    lacunarity, gain : float
        Octave frequency and amplitude ratios.
    interp : {"bilinear", "bicubic"}
        Value-noise interpolation.

    Returns
    -------
    numpy.ndarray
        float64 image of ``shape``.
    """
    if base_name not in _BASES_2D:
        raise ValueError(f"base_name must be one of {sorted(_BASES_2D)}, got {base_name!r}")
    base = _BASES_2D[base_name]
    if base_name == "value":
        _check_interp(interp)
        base = functools.partial(value2, interp=interp)
    px, py = _render_positions(shape, scale, region)
    return fractal(
        base,
        (px, py),
        seed,
        octaves=octaves,
        lacunarity=lacunarity,
        gain=gain,
        kind=kind,
        period=_tile_period(scale, tileable),
    )
