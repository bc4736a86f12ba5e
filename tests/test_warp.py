"""Domain warps against sampling the field at the displaced coordinates."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import texlib as tl
from texlib.graph.codegen import topo_order
from texlib.graph.grid import axis_grid

SHAPE = (24, 32)


def _positions(shape=SHAPE):
    return np.meshgrid(
        axis_grid(0.0, 1.0, shape[1]).positions(shape[1]),
        axis_grid(0.0, 1.0, shape[0]).positions(shape[0]),
    )


def test_warp_equals_the_field_sampled_at_displaced_coordinates():
    x, _ = tl.coords()
    f = tl.stack(tl.fbm(tl.perlin(scale=4, seed=1), octaves=4), tl.voronoi(scale=5, seed=2) + x)
    by = tl.stack(tl.perlin(scale=3, seed=7), tl.perlin(scale=3, seed=8))
    X, Y = _positions()
    d = by.render(SHAPE).astype(np.float64)
    for amount in (0.0, 0.05, 0.3):
        got = tl.warp(f, by, amount).render(SHAPE)
        want = f.sample(X + amount * d[..., 0], Y + amount * d[..., 1])
        assert_allclose(got, want, rtol=0, atol=2e-5)
    pair = tl.warp(f, (by[0], by[1]), 0.3).render(SHAPE)
    assert_allclose(pair, tl.warp(f, by, 0.3).render(SHAPE), rtol=0, atol=0)


@pytest.mark.parametrize("angle", [0.0, 90.0, 30.0, -135.0])
def test_directional_warp_moves_along_its_angle(angle):
    f = tl.perlin(scale=6, seed=3)
    by = tl.value_noise(scale=4, seed=4)
    X, Y = _positions()
    b = by.render(SHAPE).astype(np.float64)
    t = math.radians(angle)
    got = tl.directional_warp(f, by, angle=angle, amount=0.2).render(SHAPE)
    want = f.sample(X + 0.2 * math.cos(t) * b, Y + 0.2 * math.sin(t) * b)
    assert_allclose(got, want, rtol=0, atol=2e-5)


def test_warps_of_tileable_fields_stay_tileable():
    base = tl.fbm(tl.perlin(scale=4, seed=1, tileable=True), octaves=3)
    by = tl.stack(
        tl.perlin(scale=2, seed=5, tileable=True), tl.perlin(scale=2, seed=6, tileable=True)
    )
    warped = tl.warp(base, by, 0.2)
    here = warped.render((16, 16), region=(0, 0, 1, 1))
    there = warped.render((16, 16), region=(2, -1, 3, 0))
    assert_allclose(there, here, rtol=0, atol=1e-5)


def test_substitution_keeps_shared_nodes_shared():
    n = tl.perlin(scale=3, seed=1)
    f = n * n + tl.sin(n)
    warped = tl.warp(f, tl.stack(0.1, 0.2), 1.0)
    noises = [node for node in topo_order(warped) if node.describe() == n.describe()]
    assert len(noises) == 1  # one warped copy of n, used three times
    assert noises[0] is not n and n.inputs[0] is tl.coords()[0]  # the original is untouched


def test_bad_warps_are_refused_by_name():
    f = tl.perlin()
    with pytest.raises(ValueError, match="by must have 2 channels"):
        tl.warp(f, tl.stack(0.1, 0.2, 0.3))
    with pytest.raises(ValueError, match="by must have 1 channel"):
        tl.directional_warp(f, tl.stack(0.1, 0.2))
    with pytest.raises(ValueError, match="angle"):
        tl.directional_warp(f, 0.1, angle=float("inf"))
