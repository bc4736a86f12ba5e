"""Bounds by interval arithmetic: proofs that renders never leave, tight where exact."""

from __future__ import annotations

import math

import numpy as np
import pytest

import texlib as tl


def _fields():
    x, _ = tl.coords()
    n = tl.perlin(scale=4, seed=2)
    v = tl.value_noise(scale=5, seed=3, interp="bicubic")
    return {
        "perlin": n,
        "value": v,
        "white": tl.white_noise(scale=16, seed=1),
        "fbm": tl.fbm(n, octaves=6),
        "fbm-gain-above-1": tl.fbm(n, octaves=4, gain=1.5),
        "turbulence": tl.turbulence(v, octaves=5),
        "ridged": tl.ridged(n, octaves=5),
        "unrolled-fbm": tl.fbm(n * 0.5 + tl.sin(9 * x), octaves=3),
        "arithmetic": 3 * n - 2 * v * n + 1,
        "quotient": n / (2 + v),
        "powers": n**2 + n**3 - tl.abs(v) ** 0.5,
        "functions": tl.exp(n) + tl.sqrt(v + 1) + tl.log(n + 2) + tl.sin(x * 40) * tl.cos(n),
        "clamp-mix": tl.mix(n, v, tl.clamp(n + v, 0, 1)) + tl.smoothstep(-1, 1, n),
        "voronoi-f1": tl.voronoi(scale=3, seed=2, jitter=0.8),
        "voronoi-manhattan": tl.voronoi(scale=3, seed=2, metric="manhattan"),
        "colour": tl.ramp(n * 0.5 + 0.5, [(0, "#203040"), (1, (0.9, 0.5, 0.1))]),
        "select": tl.select(n > 0, v, 2 * n),
        "inverse-trig": tl.asin(0.9 * n) + tl.acos(v) + tl.atan(5 * n) + tl.atan2(n, v),
        "material-height": tl.materials.rock(seed=1).height,
    }


# a kernel per graph: these run by default, the other graphs with the slow tests
_DEFAULT_FIELDS = {"perlin", "fbm", "ridged", "arithmetic", "powers", "functions", "colour"}


@pytest.mark.parametrize(
    "name",
    [
        n if n in _DEFAULT_FIELDS else pytest.param(n, marks=pytest.mark.slow)
        for n in sorted(_fields())
    ],
)
def test_renders_stay_within_the_proven_bounds(name):
    f = _fields()[name]
    got = f.render((256, 256), region=(-3.0, 5.0, 2.0, 10.0)).reshape(-1, f.channels)
    for k, (lo, hi) in enumerate(f.bounds()):
        assert lo <= got[:, k].min() and got[:, k].max() <= hi, (name, k, lo, hi)


def test_bounds_are_exact_where_they_can_be():
    x, _ = tl.coords()
    n = tl.perlin(scale=4)
    assert tl.bounds(n) == [(-1.0, 1.0)]
    assert tl.bounds(tl.fbm(n, octaves=8)) == [(-1.0, 1.0)]  # a weighted mean of octaves
    assert tl.bounds(tl.turbulence(n)) == [(0.0, 1.0)]
    assert tl.bounds(3 * n + 1) == [(-2.0, 4.0)]
    assert tl.bounds(n**2) == [(0.0, 1.0)]
    assert tl.bounds(tl.clamp(x, 0.25, 0.5)) == [(0.25, 0.5)]
    assert tl.bounds(tl.mix(0.2, 0.8, tl.step(0.5, x))) == [(0.2, 0.8)]
    assert tl.bounds(tl.voronoi(scale=2, jitter=1.0)) == [(0.0, math.sqrt(2))]
    assert tl.bounds(tl.sin(x)) == [(-1.0, 1.0)]
    assert tl.bounds(tl.sin(0.1 * tl.clamp(x, 0, 1))) == [(0.0, math.sin(0.1))]


def test_coordinates_and_tan_are_unbounded():
    x, _ = tl.coords()
    assert tl.bounds(x) == [(-math.inf, math.inf)]
    assert tl.bounds(tl.tan(tl.perlin())) == [(-math.inf, math.inf)]
    assert tl.bounds(1 / tl.perlin()) == [(-math.inf, math.inf)]


def test_normalize_maps_the_proven_bounds_to_the_unit_interval():
    n = tl.perlin(scale=4, seed=1)
    f = tl.fbm(n, octaves=6) * 3 + 2
    norm = tl.normalize(f)
    assert tl.bounds(norm) == [(0.0, 1.0)]
    got = norm.render((64, 64))
    np.testing.assert_allclose(got, (f.render((64, 64)) + 1) / 6, atol=1e-6)
    colour = tl.normalize(tl.stack(n, 2 * n + 4, tl.white_noise(scale=8)))
    assert tl.bounds(colour) == [(0.0, 1.0)] * 3


def test_normalize_refuses_unbounded_or_constant_fields():
    x, _ = tl.coords()
    with pytest.raises(ValueError, match="no finite"):
        tl.normalize(x)
    with pytest.raises(ValueError, match="no finite"):
        tl.normalize(tl.perlin() * 0 + 3)
