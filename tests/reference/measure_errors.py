"""Measure the kernels' max error against the float64 reference (the docstrings' numbers).

Run ``python tests/reference/measure_errors.py``: for each generator, many seeds and scales,
renders near the origin and near 1e8 (lattice positions near 1e9), and random samples, it
prints the max |float32 kernel - float64 reference|. Not collected by pytest.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import texlib as tl
from reference import noise as ref

REGIONS = [
    None,
    (1e8, 1e8, 1e8 + 1, 1e8 + 1),
    (-3e7, 5e7, -3e7 + 1, 5e7 + 1),
    (-3.0, -2.0, 1.0, 1.0),
]


def _render_cases(shape, scale, seed, region):
    """(name, texlib field, float64 reference render) for the 2D generators."""
    kw = {"scale": scale, "seed": seed, "region": region}
    return [
        ("perlin 2D", tl.perlin(scale=scale, seed=seed), ref.render_perlin(shape, **kw)),
        (
            "value bilinear 2D",
            tl.value_noise(scale=scale, seed=seed),
            ref.render_value(shape, interp="bilinear", **kw),
        ),
        (
            "value bicubic 2D",
            tl.value_noise(scale=scale, seed=seed, interp="bicubic"),
            ref.render_value(shape, interp="bicubic", **kw),
        ),
        (
            "fbm-8 perlin 2D",
            tl.fbm(tl.perlin(scale=scale, seed=seed)),
            ref.render_fractal("fbm", "perlin", shape, octaves=8, lacunarity=2.0, gain=0.5, **kw),
        ),
    ]


def _sample_cases(xs, ys, seed, z):
    x, y = tl.coords()
    zs = np.full_like(xs, 2.5 * z)
    return [
        (
            "perlin 3D",
            tl.perlin(scale=2.5, seed=seed, at=(x, y, z)),
            ref.perlin3(2.5 * xs, 2.5 * ys, zs, seed),
        ),
        (
            "value trilinear 3D",
            tl.value_noise(scale=2.5, seed=seed, at=(x, y, z)),
            ref.value3(2.5 * xs, 2.5 * ys, zs, seed, "bilinear"),
        ),
        (
            "value tricubic 3D",
            tl.value_noise(scale=2.5, seed=seed, interp="bicubic", at=(x, y, z)),
            ref.value3(2.5 * xs, 2.5 * ys, zs, seed, "bicubic"),
        ),
    ]


def main():
    shape = (128, 128)
    rng = np.random.default_rng(7)
    worst = {}
    for seed in [0, 1, 99, 2376609660, 2**32 - 1]:
        for scale in (0.37, 3.0, 10.0, 37.5, 1234.5):
            for region in REGIONS:
                for name, field, want in _render_cases(shape, scale, seed, region):
                    err = float(np.abs(field.render(shape, region=region) - want).max())
                    worst[name] = max(worst.get(name, 0.0), err)
        xs, ys = rng.uniform(-40, 40, 20000), rng.uniform(-40, 40, 20000)
        for z in (0.3, -7.7):
            for name, field, want in _sample_cases(xs, ys, seed, z):
                err = float(np.abs(field.sample(xs, ys) - want).max())
                worst[name] = max(worst.get(name, 0.0), err)
    for name, err in worst.items():
        print(f"{name:22s} max |error| {err:.2e}")


if __name__ == "__main__":
    main()
