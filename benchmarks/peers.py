"""Peer noise libraries computing texlib's benchmark workloads, for same-run comparisons.

Every peer function has the signature ``fn(shape, *, scale, seed, threads) -> ndarray``
and returns a float32 ``(rows, cols)`` array of the field texlib computes over its default
region: pixel ``(r, c)`` is sampled at texture coordinates ``x = (c + 0.5) / cols``,
``y = (r + 0.5) / rows``, i.e. at lattice position ``(scale * x, scale * y)``; ``scale`` is
the number of lattice cells across the image (``scale / cols`` cells per pixel).

Workloads (``WORKLOADS``): ``perlin2d``; ``perlin3d`` (3D noise on the plane z = ``PLANE_Z``
lattice units, so texlib's side uses ``at = (x, y, PLANE_Z / scale)``); ``fbm2d`` and
``fbm3d`` (``OCTAVES`` octaves, ``LACUNARITY``, ``GAIN``, normalised by the sum of the
amplitudes); ``value2d``; ``white2d`` (one value per pixel; ``scale`` is ignored);
``cellular_f1`` (Euclidean distance to the nearest feature point, in lattice units).

No peer reproduces texlib's hash, so the fields match in kind, frequency, octave setup and
sampling positions, not in values. What differs is said in a comment above each peer's
functions. A peer whose package does not import is left out of ``PEERS``; ``SKIPPED`` says
why. ``fn.max_threads`` is the most threads a peer function accepts (``None``: any).
"""

from __future__ import annotations

import functools
import importlib
import itertools
import os
import subprocess
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

Shape = tuple[int, int]
PeerFn = Callable[..., np.ndarray]

WORKLOADS = ("perlin2d", "perlin3d", "fbm2d", "fbm3d", "value2d", "white2d", "cellular_f1")
OCTAVES = 8
LACUNARITY = 2.0
GAIN = 0.5
#: z of the plane the 3D workloads sample, in lattice units. 1/3 keeps every octave's plane
#: (z * 2**k) off the integer lattice, so no octave degenerates to a 2D slice.
PLANE_Z = 1.0 / 3.0

PEERS: dict[str, dict[str, PeerFn]] = {w: {} for w in WORKLOADS}
SKIPPED: dict[str, str] = {}
_MODULES: dict[str, ModuleType] = {}


def _import_fastnoisesimd() -> ModuleType:
    # pyfastnoisesimd 0.4.2 calls np.product, which NumPy 2 removed.
    vars(np).setdefault("product", np.prod)
    return importlib.import_module("pyfastnoisesimd")


def _import_opensimplex() -> ModuleType:
    # Without numba, opensimplex's array functions are pure-Python loops, orders of
    # magnitude too slow to benchmark at 2048^2, so the peer counts as missing.
    importlib.import_module("numba")
    return importlib.import_module("opensimplex")


_IMPORTERS: dict[str, Callable[[], ModuleType]] = {
    "fastnoisesimd": _import_fastnoisesimd,
    "fastnoiselite": lambda: importlib.import_module("pyfastnoiselite.pyfastnoiselite"),
    "opensimplex": _import_opensimplex,
    "pyvips": lambda: importlib.import_module("pyvips"),
}

for _name, _importer in _IMPORTERS.items():
    try:
        _MODULES[_name] = _importer()
    except Exception as exc:  # ImportError, OSError (libvips missing), ...
        SKIPPED[_name] = f"{type(exc).__name__}: {exc}"


def available() -> dict[str, ModuleType]:
    """Return ``{peer_name: module}`` for the peers that imported."""
    return dict(_MODULES)


def available_peers() -> dict[str, dict[str, PeerFn]]:
    """Return ``PEERS`` without the workloads that no available peer implements."""
    return {w: dict(fns_) for w, fns_ in PEERS.items() if fns_}


def _peer(workload: str, peer: str, *, max_threads: int | None = None):
    """Register ``fn`` as ``peer``'s implementation of ``workload`` if ``peer`` imported."""

    def deco(fn: PeerFn) -> PeerFn:
        @functools.wraps(fn)
        def wrapper(shape: Shape, *, scale: float, seed: int, threads: int = 1) -> np.ndarray:
            if threads < 1 or (max_threads is not None and threads > max_threads):
                raise ValueError(f"{peer}/{workload}: threads must be in [1, {max_threads}]")
            rows, cols = (int(n) for n in shape)
            return fn((rows, cols), scale=float(scale), seed=int(seed), threads=int(threads))

        wrapper.max_threads = max_threads  # type: ignore[attr-defined]
        wrapper.peer = peer  # type: ignore[attr-defined]
        wrapper.workload = workload  # type: ignore[attr-defined]
        if peer in _MODULES:
            PEERS[workload][peer] = wrapper
        return wrapper

    return deco


def _int32(seed: int) -> int:
    """Map a texlib seed (any int, used mod 2^32) onto a signed 32-bit int."""
    return ((seed & 0xFFFFFFFF) ^ 0x80000000) - 0x80000000


def _amplitudes() -> np.ndarray:
    """Octave amplitudes, GAIN**k for k < OCTAVES."""
    return GAIN ** np.arange(OCTAVES, dtype=np.float64)


def _centres(n: int, scale: float) -> np.ndarray:
    """Lattice positions of n pixel centres along an axis: scale * (i + 0.5) / n (float64)."""
    return scale * (np.arange(n, dtype=np.float64) + 0.5) / n


_POOLS: dict[int, ThreadPoolExecutor] = {}


def _pool(threads: int) -> ThreadPoolExecutor:
    """A process-wide thread pool with ``threads`` workers (created once per size)."""
    if threads not in _POOLS:
        _POOLS[threads] = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="peers")
    return _POOLS[threads]


# --------------------------------------------------------------------------------------------
# FastNoiseSIMD (pyfastnoisesimd 0.4.2, AVX-512 on this CPU when available).
#
# Mapping: frequency = scale / cols, axesScales = (plane, cols / rows, 1), so rows and cols
# both span `scale` cells. The array is laid out (1, rows, cols): FastNoiseSIMD's innermost
# axis is cols (its fast SIMD path needs the innermost size to be a multiple of the vector
# width; cols is padded up to one and the padding cropped). Fractal: FBM, octaves 8,
# lacunarity 2, gain 0.5; FastNoiseSIMD divides by sum(gain**k) ("fractal bounding"), as
# texlib does. Differences from texlib:
# - everything is 3D: the "2D" workloads are the plane axis0 = 0 (a lattice plane, so Perlin
#   reduces exactly to 2D Perlin with the 8 projected gradients and value noise to 2D value
#   noise), computed at 3D cost; perlin3d/fbm3d use the plane axis0 = PLANE_Z (start 1 times
#   axis scale PLANE_Z / frequency).
# - genAsGrid samples integer grid indices: pixel (r, c) is at lattice (c, r) * frequency, half a
#   pixel from texlib's centres. Its start is an int, so this shift cannot be removed
#   (a pure translation: statistics and cost are unchanged).
# - 3D Perlin uses the 12 edge gradients and the quintic fade (like texlib); output is
#   roughly [-1, 1] but not exactly bounded.
# - fBm: octave k uses seed + k and no per-octave offset (texlib offsets each octave).
# - value: quintic-faded interpolation (texlib: bilinear or Catmull-Rom); range [-1, 1].
# - white: one hash per integer grid point, range [-1, 1) (texlib: [0, 1)); scale ignored.
# - cellular: the z = 0 slice of 3D cellular noise (feature points jittered in 3D, 27 cells
#   searched), distance Euclidean, return type Distance, which is F1 *squared*; a numpy
#   sqrt (in each worker, on its rows) makes it F1. Feature points sit at distance `jitter`
#   from the cell centre; 0.45 (the library default) is the largest jitter that showed no
#   discontinuities (|grad F1| <= 1) in our scan: 0.47+ already shows missed points.
# Threads: genAsGrid only splits axis 0, which is 1 here, so the rows are split by hand into
# `threads` bands, each filled by the extension's FillNoiseSet (releases the GIL) from a
# shared ThreadPoolExecutor into one aligned array (no copies).
# --------------------------------------------------------------------------------------------
_FNS_CELL_JITTER = 0.45


def _fns_noise(
    noise_type: str,
    shape: Shape,
    scale: float,
    seed: int,
    plane_z: float | None,
    fractal: bool = False,
) -> Any:
    """A configured pyfastnoisesimd.Noise."""
    fns = _MODULES["fastnoisesimd"]
    rows, cols = shape
    freq = scale / cols
    noise = fns.Noise(seed=_int32(seed), numWorkers=1)
    noise.noiseType = fns.NoiseType[noise_type]
    noise.frequency = freq
    noise.axesScales = (1.0 if plane_z is None else plane_z / freq, cols / rows, 1.0)
    if fractal:
        noise.fractal.fractalType = fns.FractalType.FBM
        noise.fractal.octaves = OCTAVES
        noise.fractal.lacunarity = LACUNARITY
        noise.fractal.gain = GAIN
    return noise


def _fns_fill(
    noise: Any,
    shape: Shape,
    threads: int,
    plane_index: int,
    post: Callable[[np.ndarray], Any] | None = None,
) -> np.ndarray:
    """Fill a (rows, cols) grid with ``noise``, splitting rows across ``threads`` threads."""
    fns = _MODULES["fastnoisesimd"]
    rows, cols = shape
    lanes = fns.extension.SIMD_ALIGNMENT // 4
    padded = -(-cols // lanes) * lanes  # every band then starts on an aligned address
    out = fns.empty_aligned((1, rows, padded))

    def band(r0: int, r1: int) -> None:
        chunk = out[:, r0:r1]
        noise._fns.FillNoiseSet(chunk, plane_index, r0, 0, 1, r1 - r0, padded)
        if post is not None:
            post(chunk)

    if threads == 1 or rows < 2:
        band(0, rows)
    else:
        edges = np.linspace(0, rows, min(threads, rows) + 1).astype(int)
        futures = [
            _pool(threads).submit(band, int(a), int(b)) for a, b in itertools.pairwise(edges)
        ]
        for f in futures:
            f.result()
    return out[0] if padded == cols else out[0, :, :cols]


@_peer("perlin2d", "fastnoisesimd")
def fns_perlin2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoiseSIMD Perlin on the lattice plane axis0 = 0."""
    return _fns_fill(_fns_noise("Perlin", shape, scale, seed, None), shape, threads, 0)


@_peer("perlin3d", "fastnoisesimd")
def fns_perlin3d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoiseSIMD Perlin on the plane axis0 = PLANE_Z."""
    return _fns_fill(_fns_noise("Perlin", shape, scale, seed, PLANE_Z), shape, threads, 1)


@_peer("fbm2d", "fastnoisesimd")
def fns_fbm2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoiseSIMD PerlinFractal (FBM) on the plane axis0 = 0."""
    noise = _fns_noise("PerlinFractal", shape, scale, seed, None, fractal=True)
    return _fns_fill(noise, shape, threads, 0)


@_peer("fbm3d", "fastnoisesimd")
def fns_fbm3d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoiseSIMD PerlinFractal (FBM) on the plane axis0 = PLANE_Z."""
    noise = _fns_noise("PerlinFractal", shape, scale, seed, PLANE_Z, fractal=True)
    return _fns_fill(noise, shape, threads, 1)


@_peer("value2d", "fastnoisesimd")
def fns_value2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoiseSIMD Value (quintic fade) on the plane axis0 = 0."""
    return _fns_fill(_fns_noise("Value", shape, scale, seed, None), shape, threads, 0)


@_peer("white2d", "fastnoisesimd")
def fns_white2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoiseSIMD WhiteNoise: one value in [-1, 1) per grid index."""
    return _fns_fill(_fns_noise("WhiteNoise", shape, scale, seed, None), shape, threads, 0)


@_peer("cellular_f1", "fastnoisesimd")
def fns_cellular_f1(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoiseSIMD Cellular Euclidean Distance (F1 squared), square-rooted."""
    fns = _MODULES["fastnoisesimd"]
    noise = _fns_noise("Cellular", shape, scale, seed, None)
    noise.cell.distanceFunc = fns.CellularDistanceFunction.Euclidean
    noise.cell.returnType = fns.CellularReturnType.Distance
    noise.cell.jitter = _FNS_CELL_JITTER
    return _fns_fill(noise, shape, threads, 0, post=lambda a: np.sqrt(a, out=a))


# --------------------------------------------------------------------------------------------
# FastNoise Lite (pyfastnoiselite, Cython; gen_from_coords holds the GIL: threads=1 only).
#
# Mapping: gen_from_coords on float32 coordinates already in lattice units, the exact pixel
# centres (scale * (c + 0.5) / cols, scale * (r + 0.5) / rows [, PLANE_Z]), with frequency 1
# (the same as frequency = scale / cols on pixel-centre coordinates). The coordinate array
# is built once per (shape, scale) and cached, so timings cover noise evaluation only.
# Fractal: FBm, octaves 8, lacunarity 2, gain 0.5, weighted strength 0; divided by
# sum(gain**k) ("fractal bounding"), as texlib does. Differences from texlib:
# - true 2D and 3D noise. Perlin: quintic fade; 2D is scaled by 1.4248 and 3D by 0.9649 to
#   about [-1, 1] (not a hard bound); 3D rotation type None.
# - fBm: octave k uses seed + k and no per-octave offset.
# - value: Hermite (smoothstep) interpolation (texlib: bilinear or Catmull-Rom).
# - no white noise: no entry.
# - cellular: 2D, 3x3 search, Euclidean, return type Distance, which is F1 - 1; 1 is added
#   back in place. Jitter 1.0, the library's default and documented maximum (it scales the
#   offsets by 0.437 internally): 1.0 is discontinuity-free, 1.1+ is not.
# --------------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=8)
def _lattice_coords(shape: Shape, scale: float, z: float | None) -> np.ndarray:
    """A (2 or 3, rows * cols) float32 array of pixel-centre lattice positions, x fastest."""
    rows, cols = shape
    ys, xs = np.meshgrid(_centres(rows, scale), _centres(cols, scale), indexing="ij")
    axes = [xs.ravel(), ys.ravel()]
    if z is not None:
        axes.append(np.full(rows * cols, z))
    # Left writeable: gen_from_coords takes a writeable typed memoryview (it only reads).
    return np.ascontiguousarray(np.stack(axes), dtype=np.float32)


def _lite(noise_type: str, seed: int, fractal: bool = False) -> Any:
    """A configured FastNoiseLite with frequency 1."""
    fnl = _MODULES["fastnoiselite"]
    noise = fnl.FastNoiseLite(_int32(seed))
    noise.noise_type = getattr(fnl.NoiseType, f"NoiseType_{noise_type}")
    noise.frequency = 1.0
    noise.fractal_type = fnl.FractalType.FractalType_None
    if fractal:
        noise.fractal_type = fnl.FractalType.FractalType_FBm
        noise.fractal_octaves = OCTAVES
        noise.fractal_lacunarity = LACUNARITY
        noise.fractal_gain = GAIN
        noise.fractal_weighted_strength = 0.0
    return noise


def _lite_eval(noise: Any, shape: Shape, scale: float, z: float | None) -> np.ndarray:
    """Evaluate ``noise`` at texlib's pixel centres."""
    out = noise.gen_from_coords(_lattice_coords(shape, scale, z))
    return np.asarray(out, dtype=np.float32).reshape(shape)


@_peer("perlin2d", "fastnoiselite", max_threads=1)
def lite_perlin2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoise Lite 2D Perlin."""
    return _lite_eval(_lite("Perlin", seed), shape, scale, None)


@_peer("perlin3d", "fastnoiselite", max_threads=1)
def lite_perlin3d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoise Lite 3D Perlin on z = PLANE_Z."""
    return _lite_eval(_lite("Perlin", seed), shape, scale, PLANE_Z)


@_peer("fbm2d", "fastnoiselite", max_threads=1)
def lite_fbm2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoise Lite 2D Perlin FBm."""
    return _lite_eval(_lite("Perlin", seed, fractal=True), shape, scale, None)


@_peer("fbm3d", "fastnoiselite", max_threads=1)
def lite_fbm3d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoise Lite 3D Perlin FBm on z = PLANE_Z."""
    return _lite_eval(_lite("Perlin", seed, fractal=True), shape, scale, PLANE_Z)


@_peer("value2d", "fastnoiselite", max_threads=1)
def lite_value2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoise Lite 2D Value (Hermite interpolation)."""
    return _lite_eval(_lite("Value", seed), shape, scale, None)


@_peer("cellular_f1", "fastnoiselite", max_threads=1)
def lite_cellular_f1(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """FastNoise Lite 2D cellular Euclidean F1 (its Distance output + 1)."""
    fnl = _MODULES["fastnoiselite"]
    noise = _lite("Cellular", seed)
    dist, ret = fnl.CellularDistanceFunction, fnl.CellularReturnType
    noise.cellular_distance_function = dist.CellularDistanceFunction_Euclidean
    noise.cellular_return_type = ret.CellularReturnType_Distance
    noise.cellular_jitter = 1.0
    out = _lite_eval(noise, shape, scale, None)
    out += 1.0
    return out


# --------------------------------------------------------------------------------------------
# opensimplex 0.4.5 (numba-jitted; noise2array/noise3array evaluate a tensor grid).
#
# Mapping: x = scale * (c + 0.5) / cols and y = scale * (r + 0.5) / rows (exact pixel
# centres; the library has no frequency), seed -> OpenSimplex(seed). Differences:
# - it is OpenSimplex (2014) noise, a simplex-lattice gradient noise, not Perlin; used for
#   the perlin/fbm workloads as the nearest gradient noise. Range about [-0.87, 0.87] (2D).
# - float64 throughout; the float32 cast is part of the timing.
# - 3D: noise3array's numba prange parallelises only its outer (z) loop, so a single z plane
#   would run on one thread. We pass the rows as its z array and PLANE_Z as its y: the plane
#   y = PLANE_Z of the same 3D noise, with the rows spread over the threads.
# - no fractal support: fbm is composed in NumPy from OCTAVES calls, octave k at
#   frequency LACUNARITY**k with OpenSimplex(seed + k), amplitude GAIN**k, divided by the sum
#   of the amplitudes; the NumPy accumulation is single-threaded and part of the timing.
# - no value, white or cellular noise: no entries.
# Threads: numba.set_num_threads(threads) (at most numba's NUMBA_NUM_THREADS).
# --------------------------------------------------------------------------------------------


@functools.lru_cache(maxsize=64)
def _os_gen(seed: int) -> Any:
    """An opensimplex.OpenSimplex generator (its permutation is built in Python, so cached)."""
    return _MODULES["opensimplex"].OpenSimplex(seed)


def _os_threads(threads: int) -> None:
    """Set numba's thread count for the following opensimplex calls."""
    numba = importlib.import_module("numba")
    if threads > numba.config.NUMBA_NUM_THREADS:
        raise ValueError(f"opensimplex: numba has only {numba.config.NUMBA_NUM_THREADS} threads")
    numba.set_num_threads(threads)


def _os_octave(gen: Any, shape: Shape, scale: float, z: float | None) -> np.ndarray:
    """One opensimplex octave at texlib's pixel centres, float64 (rows, cols)."""
    rows, cols = shape
    x, y = _centres(cols, scale), _centres(rows, scale)
    if z is None:
        return gen.noise2array(x, y)
    return gen.noise3array(x, np.array([z]), y)[:, 0, :]


def _os_fbm(shape: Shape, scale: float, seed: int, z: float | None) -> np.ndarray:
    """fBm composed from OCTAVES opensimplex octaves."""
    amps = _amplitudes()
    acc = np.zeros(shape, dtype=np.float64)
    for k, amp in enumerate(amps):
        freq = LACUNARITY**k
        octave = _os_octave(_os_gen(seed + k), shape, scale * freq, None if z is None else z * freq)
        acc += amp * octave
    acc *= 1.0 / amps.sum()
    return acc.astype(np.float32)


@_peer("perlin2d", "opensimplex")
def os_perlin2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """OpenSimplex 2D (stands in for Perlin)."""
    _os_threads(threads)
    return _os_octave(_os_gen(seed), shape, scale, None).astype(np.float32)


@_peer("perlin3d", "opensimplex")
def os_perlin3d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """OpenSimplex 3D on the plane y = PLANE_Z."""
    _os_threads(threads)
    return _os_octave(_os_gen(seed), shape, scale, PLANE_Z).astype(np.float32)


@_peer("fbm2d", "opensimplex")
def os_fbm2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """OpenSimplex 2D fBm composed in NumPy."""
    _os_threads(threads)
    return _os_fbm(shape, scale, seed, None)


@_peer("fbm3d", "opensimplex")
def os_fbm3d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """OpenSimplex 3D fBm on y = PLANE_Z, composed in NumPy."""
    _os_threads(threads)
    return _os_fbm(shape, scale, seed, PLANE_Z)


# --------------------------------------------------------------------------------------------
# libvips (pyvips + pyvips-binary): perlin, worley and gaussnoise are lazy "create"
# operations evaluated by vips's own thread pool when the image is written to memory.
#
# Mapping: cell_size (integer pixels) = round(cols / scale), so at 2048 px and scale 10 the
# cells are 205 px (9.99 cells across, not 10); both axes use the same cell size. Threads:
# pyvips.concurrency_set(threads) before each evaluation (process-wide). The operation
# cache is disabled (cache_set_max(0)) so a repeated call really recomputes. Differences:
# - samples at integer pixel positions x / cell_size (no half-pixel offset; no parameter for
#   it) and tiles with period ceil(width / cell_size) cells.
# - perlin: 2D, unit gradients at 256 angles, quintic fade; range about [-0.71, 0.71],
#   not [-1, 1] as its docs say. No 3D noise: no perlin3d/fbm3d entries.
# - fbm2d: no fractal operation; composed as a lazy vips expression of OCTAVES perlin images
#   with cell_size round(cols / (scale * 2**k)) (at least 1), seed + k, amplitude GAIN**k,
#   divided by the sum of amplitudes, and evaluated in one threaded pass. The integer cell
#   sizes make the lacunarity only approximately 2 (205, 102, 51, 26, 13, 6, 3, 2 px).
# - value: none, no entry.
# - white2d: gaussnoise (per-pixel hash, then 12 uniform draws summed: Gaussian, not uniform,
#   and ~12x the generator work of one uniform value); mean 0.5 and sigma 1/sqrt(12) match
#   the mean and variance of texlib's U[0, 1). scale ignored.
# - cellular_f1: worley, Euclidean F1 in pixels (divided by cell_size in the same vips
#   pipeline to give lattice units), but with 1 to 9 feature points per cell at integer
#   pixel positions uniform in the cell (no jitter parameter): ~5x texlib's point density.
# --------------------------------------------------------------------------------------------


def _vips_cell(cols: int, scale: float) -> int:
    """vips cell size in pixels for ``scale`` cells across ``cols`` pixels."""
    return max(1, round(cols / scale))


def _vips_eval(image: Any, shape: Shape, threads: int) -> np.ndarray:
    """Evaluate a lazy one-band float vips image with ``threads`` threads."""
    pyvips = _MODULES["pyvips"]
    pyvips.cache_set_max(0)
    pyvips.concurrency_set(threads)
    if image.format != "float":
        image = image.cast("float")
    out = np.frombuffer(image.write_to_memory(), dtype=np.float32)
    return out.reshape(shape)


@_peer("perlin2d", "pyvips")
def vips_perlin2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """vips_perlin with cell_size = round(cols / scale)."""
    rows, cols = shape
    image = _MODULES["pyvips"].Image.perlin(
        cols, rows, cell_size=_vips_cell(cols, scale), seed=_int32(seed)
    )
    return _vips_eval(image, shape, threads)


@_peer("fbm2d", "pyvips")
def vips_fbm2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """fBm as one lazy vips expression over OCTAVES vips_perlin images."""
    rows, cols = shape
    perlin = _MODULES["pyvips"].Image.perlin
    amps = _amplitudes()
    acc = None
    for k, amp in enumerate(amps):
        cell = _vips_cell(cols, scale * LACUNARITY**k)
        term = perlin(cols, rows, cell_size=cell, seed=_int32(seed + k)) * float(amp)
        acc = term if acc is None else acc + term
    return _vips_eval(acc * float(1.0 / amps.sum()), shape, threads)


@_peer("white2d", "pyvips")
def vips_white2d(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """vips_gaussnoise with U[0, 1)'s mean and variance (Gaussian, not uniform)."""
    rows, cols = shape
    image = _MODULES["pyvips"].Image.gaussnoise(
        cols, rows, mean=0.5, sigma=12**-0.5, seed=_int32(seed)
    )
    return _vips_eval(image, shape, threads)


@_peer("cellular_f1", "pyvips")
def vips_cellular_f1(shape: Shape, *, scale: float, seed: int, threads: int) -> np.ndarray:
    """vips_worley F1 in lattice units (pixels / cell_size)."""
    rows, cols = shape
    cell = _vips_cell(cols, scale)
    image = _MODULES["pyvips"].Image.worley(cols, rows, cell_size=cell, seed=_int32(seed))
    return _vips_eval(image / float(cell), shape, threads)


# --------------------------------------------------------------------------------------------
# FastNoise2 1.1.1 (C++, runtime SIMD dispatch): no Python package, so a prebuilt driver,
# ../shared/peers/fastnoise2/bench from the repository root (TEXLIB_FASTNOISE2 overrides the
# path; see that folder's README.md). `bench --serve --n N --plane-z Z` reads lines
# "<case> <threads> <warmup> <runs>" on stdin and answers "RES <ms>,<ms>,...": it times its
# fills itself (threads started and joined inside the timing, into one prefaulted N x N
# buffer reused by every call: no allocation, unlike the peers above), so these peers are
# self-timed functions returning seconds (``fn.self_timed``), not arrays.
#
# Mapping: the driver's cases fix the frequency: 10 cells across N (perlin2d, perlin3d, fbm2d,
# fbm3d) or 64 (fbm2d_f64, fbm3d_f64, cell2d_f64, cell3d_f64); it has --n (the side) but no
# frequency option, so at a given N it offers N / 10 and N / 64 pixels per cell only.
# Seed 1337 (fixed); FBm 8 octaves, lacunarity 2, gain 0.5; 3D on the plane z = PLANE_Z
# lattice units (--plane-z); cellular: Euclidean F1 (distance), jitter 1.0 (0.437 of a cell
# in 2D), 3x3 search. Samples at integer pixel positions (half a pixel from texlib's centres).
# --------------------------------------------------------------------------------------------
FASTNOISE2_ENV = "TEXLIB_FASTNOISE2"
FASTNOISE2_DEFAULT = "../shared/peers/fastnoise2/bench"  # from the repository root
#: workload -> {cells across: driver case}
FASTNOISE2_CASES: dict[str, dict[int, str]] = {
    "perlin2d": {10: "perlin2d"},
    "perlin3d": {10: "perlin3d"},
    "fbm2d": {10: "fbm2d", 64: "fbm2d_f64"},
    "fbm3d": {10: "fbm3d", 64: "fbm3d_f64"},
    "cellular_f1": {64: "cell2d_f64"},
}


def fastnoise2_path() -> Path | None:
    """The FastNoise2 driver ($TEXLIB_FASTNOISE2, else FASTNOISE2_DEFAULT from the repository
    root), or None when it is not an executable file."""
    path = Path(os.environ.get(FASTNOISE2_ENV) or FASTNOISE2_DEFAULT)
    if not path.is_absolute():
        path = Path(__file__).resolve().parent.parent / path
    return path if path.is_file() and os.access(path, os.X_OK) else None


class FastNoise2:
    """One ``bench --serve`` process for N x N fills (3D cases on z = ``plane_z``)."""

    def __init__(self, path: Path, n: int, plane_z: float = PLANE_Z) -> None:
        self.n = n
        self._proc = subprocess.Popen(
            [str(path), "--serve", "--n", str(n), "--plane-z", repr(float(plane_z))],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            bufsize=1,
        )
        self.simd = self._ask("simd").split()[-1]

    def _ask(self, line: str) -> str:
        assert self._proc.stdin is not None
        assert self._proc.stdout is not None
        self._proc.stdin.write(line + "\n")
        self._proc.stdin.flush()
        return self._proc.stdout.readline().strip()

    def times(self, case: str, threads: int, warmup: int = 0, runs: int = 1) -> list[float]:
        """``runs`` timed fills of ``case`` (after ``warmup`` untimed ones), in seconds."""
        answer = self._ask(f"{case} {threads} {warmup} {runs}")
        if not answer.startswith("RES"):
            raise RuntimeError(f"FastNoise2 {case}: {answer!r}")
        fields = answer.split()
        return [float(ms) / 1e3 for ms in fields[1].split(",")] if runs else []

    def timer(self, case: str, threads: int) -> Callable[[], float]:
        """A self-timed function: one fill, returning its duration in seconds."""

        def fill() -> float:
            return self.times(case, threads)[0]

        fill.self_timed = True  # type: ignore[attr-defined]
        return fill

    def close(self) -> None:
        """End the driver (EOF on its stdin)."""
        if self._proc.poll() is None:
            assert self._proc.stdin is not None
            self._proc.stdin.close()
            self._proc.wait(timeout=10)


def fastnoise2_case(workload: str, scale: float) -> str | None:
    """The driver case computing ``workload`` at ``scale`` cells across N, if there is one."""
    return FASTNOISE2_CASES.get(workload, {}).get(int(scale)) if scale == int(scale) else None


# --------------------------------------------------------------------------------------------


def _versions() -> dict[str, str]:
    """Installed versions of the available peers (and numba)."""
    from importlib import metadata

    dists = {
        "fastnoisesimd": "pyfastnoisesimd",
        "fastnoiselite": "pyfastnoiselite",
        "opensimplex": "opensimplex",
        "pyvips": "pyvips",
    }
    out = {}
    for peer in _MODULES:
        try:
            out[peer] = metadata.version(dists[peer])
        except metadata.PackageNotFoundError:
            out[peer] = "?"
    if "fastnoisesimd" in _MODULES:
        out["fastnoisesimd"] += f" ({_MODULES['fastnoisesimd'].extension.SIMD_LEVEL})"
    if "pyvips" in _MODULES:
        v = _MODULES["pyvips"].version
        out["pyvips"] += f" (libvips {v(0)}.{v(1)}.{v(2)})"
    if "opensimplex" in _MODULES:
        out["opensimplex"] += f" (numba {metadata.version('numba')})"
    return out


def main(argv: list[str] | None = None) -> int:
    """Time every available peer/workload and print Msamples/s."""
    import argparse
    import os

    try:
        from benchmarks import timing
    except ImportError:  # run as a script: benchmarks/ is sys.path[0]
        import timing  # type: ignore[no-redef]

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=2048, help="rows = cols (default 2048)")
    parser.add_argument("--scale", type=float, default=10.0, help="cells across (default 10)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--threads", default="1,2", help="comma-separated (default 1,2)")
    parser.add_argument("--only", default="", help="comma-separated workloads (default: all)")
    parser.add_argument("--list", action="store_true", help="list available peers and exit")
    args = parser.parse_args(argv)

    print(f"peers: {_versions()}")
    for peer, why in SKIPPED.items():
        print(f"skipped {peer}: {why}")
    fn2 = fastnoise2_path()
    print(
        f"FastNoise2 driver: {fn2}" if fn2 else f"skipped FastNoise2: no driver (${FASTNOISE2_ENV})"
    )
    if args.list:
        return 0
    thread_counts = [int(t) for t in args.threads.split(",")]
    shape = (args.size, args.size)
    n = args.size * args.size
    print(
        f"shape {shape}, scale {args.scale}, seed {args.seed}, median of {args.repeats}, "
        f"{os.cpu_count()} CPUs; Msamples/s per thread count; range at threads=1"
    )
    head = "".join(f"{f't={t}':>9}" for t in thread_counts)
    print(f"{'workload':<12}{'peer':<15}{head}{'min':>9}{'max':>9}  same")
    only = [w for w in args.only.split(",") if w]
    for workload, peers in available_peers().items():
        if only and workload not in only:
            continue
        for peer, fn in peers.items():
            cells, ref, same = [], None, ""
            for t in thread_counts:
                if fn.max_threads is not None and t > fn.max_threads:  # type: ignore[attr-defined]
                    cells.append(f"{'-':>9}")
                    continue
                call = functools.partial(fn, shape, scale=args.scale, seed=args.seed, threads=t)
                out = call()
                if out.dtype != np.float32 or out.shape != shape:
                    raise TypeError(f"{peer}/{workload}: got {out.dtype} {out.shape}")
                if ref is None:
                    ref = out
                else:
                    same = "yes" if np.array_equal(ref, out) else "NO"
                secs = timing.median_time(call, repeats=args.repeats)
                cells.append(f"{timing.msamples_per_s(n, secs):9.1f}")
            lo, hi = (float(ref.min()), float(ref.max())) if ref is not None else (np.nan,) * 2
            print(f"{workload:<12}{peer:<15}{''.join(cells)}{lo:9.3f}{hi:9.3f}  {same}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
