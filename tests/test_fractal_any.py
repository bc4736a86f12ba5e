"""Fractal sums over any field: the octaves sampled at scaled, offset coordinates."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import texlib as tl
from texlib.graph.grid import axis_grid

SHAPE = (20, 28)
STEPS = ((math.sqrt(5) - 1) / 2 * 7.0, (math.sqrt(2) - 1) * 5.0)


def _reference(kind, base, octaves, lacunarity, gain):
    X, Y = np.meshgrid(
        axis_grid(0.0, 1.0, SHAPE[1]).positions(SHAPE[1]),
        axis_grid(0.0, 1.0, SHAPE[0]).positions(SHAPE[0]),
    )
    amps = np.array([gain**k for k in range(octaves)])
    total, previous = 0.0, None
    for k in range(octaves):
        freq = lacunarity**k
        ox, oy = (k * s % 1.0 * 16.0 for s in STEPS) if k else (0.0, 0.0)
        n = base.sample(X * freq + ox, Y * freq + oy).astype(np.float64)
        if kind == "turbulence":
            n = np.abs(n)
        elif kind == "ridged":
            r = 1 - np.abs(n)
            n = r if previous is None else r * np.clip(2 * previous, 0, 1)
            previous = n
        total = total + amps[k] * n
    return total / amps.sum()


@pytest.mark.parametrize("kind", ["fbm", "turbulence", "ridged"])
def test_fractals_over_compositions_equal_the_octave_sum(kind):
    x, _ = tl.coords()
    base = tl.perlin(scale=3, seed=2) * 0.8 + 0.1 * tl.sin(9 * x)
    got = getattr(tl, kind)(base, octaves=4, lacunarity=2.0, gain=0.5).render(SHAPE)
    assert_allclose(got, _reference(kind, base, 4, 2.0, 0.5), rtol=0, atol=2e-5)


def test_fbm_of_a_marble_and_of_a_colour_field():
    marble = tl.marble(seed=7)
    got = tl.fbm(marble, octaves=3, gain=0.6).render(SHAPE)
    assert_allclose(got, _reference("fbm", marble, 3, 2.0, 0.6), rtol=0, atol=2e-5)
    rgb = tl.stack(tl.perlin(scale=2, seed=1), 0.5, tl.value_noise(scale=3, seed=2))
    assert tl.fbm(rgb, octaves=2).render(SHAPE).shape == (*SHAPE, 3)
    with pytest.raises(ValueError, match="1-channel"):
        tl.ridged(rgb)


def test_fractals_of_tileable_compositions_stay_tileable():
    base = tl.perlin(scale=4, seed=3, tileable=True) ** 2
    f = tl.fbm(base, octaves=3)
    here = f.render((16, 16), region=(0, 0, 1, 1))
    assert_allclose(f.render((16, 16), region=(1, 2, 2, 3)), here, rtol=0, atol=1e-5)
