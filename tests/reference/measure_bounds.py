"""Measure the range and statistics of the reference noise (``tests/reference/noise.py``).

Run from the repository root::

    python tests/reference/measure_bounds.py            # full run, a few minutes on 2 cores
    python tests/reference/measure_bounds.py --quick    # smoke run, seconds

Not a test (no ``test_`` prefix, so pytest does not collect it). It prints, for every
generator, the extremes found over many random lattice positions (spread over ~10^8 cells and
several seeds), the extremes after a local maximisation (scipy L-BFGS-B) started from the best
50 samples, and the mean and standard deviation; then, for Perlin noise, the analytic supremum
over all gradient assignments (the per-corner maximisation is separable because the fade
weights are non-negative) and a scan of real lattice cells for a gradient configuration that
attains it; and for bicubic value noise the analytic supremum over all lattice values.
"""

from __future__ import annotations

import argparse
import functools
import itertools
import json
import math
import sys
import time
from pathlib import Path

import numpy as np
from scipy import optimize

SEEDS = (0, 1, 12345, 0xDEADBEEF, 0xFFFFFFFF)
SPAN = 1.0e4  # positions uniform in [-SPAN, SPAN) per axis: ~4e8 cells in 2D, ~8e12 in 3D
CHUNK = 250_000
TOP = 50


def _import_reference():
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
    from reference import noise

    return noise


ref = _import_reference()


def _generators():
    value = ref.value2
    value3 = ref.value3
    return {
        "perlin2": (ref.perlin2, 2),
        "perlin3": (ref.perlin3, 3),
        "value2 bilinear": (functools.partial(value, interp="bilinear"), 2),
        "value2 bicubic": (functools.partial(value, interp="bicubic"), 2),
        "value3 trilinear": (functools.partial(value3, interp="bilinear"), 3),
        "value3 tricubic": (functools.partial(value3, interp="bicubic"), 3),
        "white2": (ref.white2, 2),
        "white3": (ref.white3, 3),
    }


def _fractal_generators(octaves: int):
    out = {}
    for name, (base, dim) in _generators().items():
        if name.startswith("white"):
            continue
        out[f"fbm{octaves} {name}"] = (
            functools.partial(_fractal, base=base, kind="fbm", octaves=octaves),
            dim,
        )
    for kind in ("turbulence", "ridged"):
        out[f"{kind}{octaves} perlin2"] = (
            functools.partial(_fractal, base=ref.perlin2, kind=kind, octaves=octaves),
            2,
        )
    return out


def _fractal(*args, base, kind, octaves):
    *pos, seed = args
    return ref.fractal(base, tuple(pos), seed, octaves=octaves, kind=kind)


# --------------------------------------------------------------------------------------------
# random sampling + local maximisation
# --------------------------------------------------------------------------------------------


def sample(gen, dim: int, n_total: int, rng: np.random.Generator) -> dict:
    """Sample ``gen`` at ``n_total`` random positions; moments, extremes and the top points."""
    count = 0
    s1 = 0.0
    s2 = 0.0
    lo, hi = math.inf, -math.inf
    top_abs = np.empty(0)
    top_pos = np.empty((0, dim))
    top_seed = np.empty(0, dtype=np.int64)
    per_seed = -(-n_total // len(SEEDS))
    for seed in SEEDS:
        done = 0
        while done < per_seed:
            m = min(CHUNK, per_seed - done)
            pos = rng.uniform(-SPAN, SPAN, (dim, m))
            v = gen(*pos, seed)
            count += m
            s1 += float(v.sum())
            s2 += float((v * v).sum())
            lo = min(lo, float(v.min()))
            hi = max(hi, float(v.max()))
            a = np.abs(v)
            k = min(TOP, m)
            idx = np.argpartition(a, m - k)[m - k :]
            top_abs = np.concatenate([top_abs, a[idx]])
            top_pos = np.concatenate([top_pos, pos[:, idx].T])
            top_seed = np.concatenate([top_seed, np.full(k, seed)])
            keep = np.argsort(top_abs)[-TOP:]
            top_abs, top_pos, top_seed = top_abs[keep], top_pos[keep], top_seed[keep]
            done += m
    mean = s1 / count
    std = math.sqrt(max(s2 / count - mean * mean, 0.0))
    return {
        "n": count,
        "min": lo,
        "max": hi,
        "max_abs": max(abs(lo), abs(hi)),
        "mean": mean,
        "std": std,
        "top": list(zip(top_pos, top_seed.tolist(), strict=True)),
    }


def local_max(gen, top) -> float:
    """Maximise |gen| locally (L-BFGS-B in a box of +-1 lattice unit) from each top point."""
    best = 0.0
    for x0, seed in top:
        base = np.floor(x0)
        u0 = x0 - base
        sign = 1.0 if float(gen(*(x0[:, None]), seed)[0]) >= 0 else -1.0

        def neg(u, base=base, seed=seed, sign=sign):
            p = base + u
            return -sign * float(gen(*(p[:, None]), seed)[0])

        res = optimize.minimize(
            neg,
            u0,
            method="L-BFGS-B",
            bounds=[(c - 1.0, c + 1.0) for c in u0],
            options={"ftol": 1e-15, "gtol": 1e-12, "maxiter": 500},
        )
        best = max(best, -float(res.fun), abs(float(gen(*(x0[:, None]), seed)[0])))
    return best


# --------------------------------------------------------------------------------------------
# Perlin: analytic supremum over gradient assignments, and a scan of real cells
# --------------------------------------------------------------------------------------------

R2 = math.sqrt(2.0)
GRAD2 = np.array([(1, 1), (-1, 1), (1, -1), (-1, -1), (R2, 0), (-R2, 0), (0, R2), (0, -R2)])
GRAD3 = np.array(
    [
        (1, 1, 0), (-1, 1, 0), (1, -1, 0), (-1, -1, 0),
        (1, 0, 1), (-1, 0, 1), (1, 0, -1), (-1, 0, -1),
        (0, 1, 1), (0, -1, 1), (0, 1, -1), (0, -1, -1),
        (1, 1, 0), (0, -1, 1), (-1, 1, 0), (0, -1, -1),
    ],
    dtype=np.float64,
)  # fmt: skip
CORNERS2 = list(itertools.product((0, 1), repeat=2))  # (a, b) with x first
CORNERS3 = list(itertools.product((0, 1), repeat=3))


def envelope(f: np.ndarray, grads: np.ndarray) -> np.ndarray:
    """``sum_c w_c(f) max_g g . (f - c)``: the largest Perlin value at ``f`` over all gradients.

    ``f`` has shape (n, d). Fade weights are non-negative, so each corner picks its own best
    gradient independently.
    """
    d = f.shape[1]
    fw = ref.fade(f)
    total = np.zeros(len(f))
    for c in itertools.product((0, 1), repeat=d):
        cv = np.array(c)
        w = np.prod(np.where(cv == 1, fw, 1.0 - fw), axis=1)
        total += w * np.max((f - cv) @ grads.T, axis=1)
    return total


def envelope_sup(grads: np.ndarray, dim: int, grid: int) -> tuple[float, np.ndarray]:
    """Supremum of :func:`envelope` over the unit cell: a grid search then Nelder-Mead."""
    t = np.linspace(0.0, 1.0, grid + 1)
    pts = np.stack(np.meshgrid(*([t] * dim), indexing="ij"), -1).reshape(-1, dim)
    e = envelope(pts, grads)
    starts = pts[np.argsort(e)[-8:]]
    best, arg = -math.inf, None
    for s in starts:
        res = optimize.minimize(
            lambda x: -envelope(np.clip(x, 0, 1)[None], grads)[0],
            s,
            method="Nelder-Mead",
            options={"xatol": 1e-13, "fatol": 1e-16, "maxiter": 20000},
        )
        if -res.fun > best:
            best, arg = -float(res.fun), np.clip(res.x, 0, 1)
    return best, arg


def _cube_images(f: np.ndarray) -> list[np.ndarray]:
    """All images of ``f`` under the symmetries of the unit cube (axis permutations, flips)."""
    out = []
    for perm in itertools.permutations(range(len(f))):
        for flips in itertools.product((False, True), repeat=len(f)):
            g = np.array([1.0 - f[p] if fl else f[p] for p, fl in zip(perm, flips, strict=True)])
            if not any(np.allclose(g, h, atol=1e-9) for h in out):
                out.append(g)
    return out


def _target_keys(f: np.ndarray, grads: np.ndarray, corners, bits: int) -> set[int]:
    """Packed gradient-code keys of every configuration whose value at ``f`` is the envelope."""
    per_corner = []
    for c in corners:
        dots = grads @ (f - np.array(c))
        per_corner.append(np.flatnonzero(dots > dots.max() - 1e-9).tolist())
    keys = set()
    for choice in itertools.product(*per_corner):
        keys.add(sum(g << (bits * n) for n, g in enumerate(choice)))
    return keys


def scan_perlin2(seed: int, size: int, f_star: np.ndarray) -> dict:
    """Scan ``size x size`` cells for gradient configurations attaining the 2D supremum."""
    targets = set()
    for f in _cube_images(f_star):
        targets |= _target_keys(f, GRAD2, CORNERS2, 3)
    i, j = np.meshgrid(np.arange(size + 1), np.arange(size + 1), indexing="ij")
    g = (ref.hash2(i, j, seed) >> 29).astype(np.int64)
    key = np.zeros((size, size), dtype=np.int64)
    for n, (a, b) in enumerate(CORNERS2):
        key |= g[a : a + size, b : b + size] << (3 * n)
    hits = np.argwhere(np.isin(key, list(targets)))
    values = [
        float(ref.perlin2(np.array([ci + f_star[0]]), np.array([cj + f_star[1]]), seed)[0])
        for ci, cj in hits[:20]
    ]
    return {"cells": size * size, "hits": len(hits), "values_at_fstar": values}


def scan_perlin3(seed: int, size: int, f_star: np.ndarray, max_planes: int) -> dict:
    """Scan ``size^2 x planes`` cells for configurations attaining the 3D supremum.

    Stops at the first z plane that contains a hit; polishes the hits with L-BFGS-B.
    """
    images = _cube_images(f_star)
    targets = {}
    for f in images:
        for key in _target_keys(f, GRAD3, CORNERS3, 4):
            targets[key] = f
    tkeys = np.array(sorted(targets))
    i, j = np.meshgrid(np.arange(size + 1), np.arange(size + 1), indexing="ij")

    def plane(k: int) -> np.ndarray:
        return (ref.hash3(i, j, np.full_like(i, k), seed) >> 28).astype(np.int64)

    below = plane(0)
    hits = []
    for k in range(max_planes):
        above = plane(k + 1)
        key = np.zeros((size, size), dtype=np.int64)
        for n, (a, b, c) in enumerate(CORNERS3):
            gp = above if c else below
            key |= gp[a : a + size, b : b + size] << (4 * n)
        for ci, cj in np.argwhere(np.isin(key, tkeys)):
            hits.append((int(ci), int(cj), k, targets[int(key[ci, cj])]))
        below = above
        if hits:
            break
    polished = []
    for ci, cj, ck, f in hits:
        base = np.array([ci, cj, ck], dtype=np.float64)

        def neg(u, base=base):
            p = base + u
            return -float(ref.perlin3(*(p[:, None]), seed)[0])

        res = optimize.minimize(
            neg, f, method="L-BFGS-B", bounds=[(0, 1)] * 3, options={"ftol": 1e-16}
        )
        polished.append(
            {"cell": [ci, cj, ck], "value_at_fstar": -neg(f), "local_max": -float(res.fun)}
        )
    return {"cells": size * size * (k + 1), "hits": len(hits), "polished": polished}


# --------------------------------------------------------------------------------------------
# bicubic value noise: analytic supremum over lattice values
# --------------------------------------------------------------------------------------------


def bicubic_sup(dim: int, grid: int = 2001) -> dict:
    """Sup/inf of Catmull-Rom value noise over all lattice values in ``[-1, 1 - 2^-23]``.

    The extremes are separable in the lattice values: positive weight products take the
    largest value and negative ones the smallest (and conversely for the infimum).
    """
    vmax = 1.0 - 2.0**-23
    vmin = -1.0
    t = np.linspace(0.0, 1.0, grid)
    w = np.stack(ref.catmull_rom_weights(t))  # (4, grid)
    # The tensor-product weights' positive and negative sums over the 4^d cells, along the
    # diagonal t_x = t_y (= t_z); the sum of |w| is maximal at t = 0.5 on each axis.
    prod = w
    for _ in range(dim - 1):
        prod = (prod[:, None, :] * w[None, :, :]).reshape(-1, grid)
    pos = np.where(prod > 0, prod, 0.0).sum(0)
    neg = np.where(prod < 0, prod, 0.0).sum(0)
    norm = 1.25**dim
    sup = (pos * vmax + neg * vmin) / norm
    inf = (pos * vmin + neg * vmax) / norm
    return {
        "sup": float(sup.max()),
        "t_sup": float(t[np.argmax(sup)]),
        "inf": float(inf.min()),
        "t_inf": float(t[np.argmin(inf)]),
    }


# --------------------------------------------------------------------------------------------


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=float, default=1e7, help="samples per base generator")
    ap.add_argument("--fractal-points", type=float, default=2e6, help="samples per fractal")
    ap.add_argument("--octaves", type=int, default=8)
    ap.add_argument("--quick", action="store_true", help="tiny smoke run")
    ap.add_argument("--json", type=Path, help="also write the results as JSON here")
    args = ap.parse_args(argv)
    if args.quick:
        args.points, args.fractal_points = 2e4, 5e3
    rng = np.random.default_rng(20240601)
    results: dict = {"bases": {}, "fractals": {}}
    t_start = time.time()

    print(f"# reference noise bounds ({', '.join(map(str, SEEDS))} seeds, |p| < {SPAN:g})\n")
    print(
        "| generator | samples | sampled min | sampled max | local max of abs"
        " | mean | std |\n|---|---|---|---|---|---|---|"
    )
    tables = [("bases", _generators(), int(args.points), True)]
    tables.append(("fractals", _fractal_generators(args.octaves), int(args.fractal_points), False))
    for section, gens, n, polish in tables:
        for name, (gen, dim) in gens.items():
            t0 = time.time()
            s = sample(gen, dim, n, rng)
            lm = local_max(gen, s["top"]) if polish and not name.startswith("white") else None
            row = {k: v for k, v in s.items() if k != "top"}
            row["local_max_abs"] = lm
            row["seconds"] = time.time() - t0
            results[section][name] = row
            lm_s = "-" if lm is None else f"{lm:.10f}"
            print(
                f"| {name} | {s['n']:.0e} | {s['min']:.10f} | {s['max']:.10f} | {lm_s}"
                f" | {s['mean']:+.6f} | {s['std']:.6f} |",
                flush=True,
            )

    print("\n# Perlin: supremum over all gradient assignments\n")
    grid2, grid3 = (200, 40) if args.quick else (1000, 100)
    sup2, f2 = envelope_sup(GRAD2, 2, grid2)
    sup3, f3 = envelope_sup(GRAD3[:12], 3, grid3)
    print(f"perlin2: sup = {sup2!r} at f = {f2.tolist()}")
    print(f"perlin3: sup = {sup3!r} at f = {f3.tolist()} (and its 24 cube images)")
    size2 = 256 if args.quick else 1024
    sc2 = scan_perlin2(0, size2, np.array([0.5, 0.5]))
    print(
        f"perlin2 scan, seed 0: {sc2['cells']} cells, {sc2['hits']} with the maximising"
        f" configuration; perlin2 at their centres: {sorted(set(sc2['values_at_fstar']))}"
    )
    size3, planes = (128, 4) if args.quick else (512, 1200)
    sc3 = scan_perlin3(0, size3, f3, planes)
    print(f"perlin3 scan, seed 0: {sc3['cells']} cells, {sc3['hits']} hit(s)")
    for h in sc3["polished"]:
        print(
            f"  cell {h['cell']}: value at f* {h['value_at_fstar']!r}, local max {h['local_max']!r}"
        )
    results["perlin_sup"] = {
        "perlin2": {"sup": sup2, "f": f2.tolist(), "scan": sc2},
        "perlin3": {"sup": sup3, "f": f3.tolist(), "scan": sc3},
    }

    print("\n# bicubic value noise: extremes over all lattice values\n")
    for dim in (2, 3):
        b = bicubic_sup(dim)
        results[f"value{dim}_cubic_sup"] = b
        print(
            f"value{dim} cubic: sup = {b['sup']!r} (t = {b['t_sup']}),"
            f" inf = {b['inf']!r} (t = {b['t_inf']})"
        )
    print(f"\n(total {time.time() - t_start:.0f} s)")
    if args.json:
        args.json.write_text(json.dumps(results, indent=1, default=str))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
