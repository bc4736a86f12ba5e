"""Bricks against a NumPy reference of the running bond, on the render's pixel positions."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

import texlib as tl
from texlib.graph.grid import axis_grid

SHAPE = (48, 64)


def _reference(rows, cols, offset, shape=SHAPE, region=(0.0, 0.0, 1.0, 1.0)):
    x0, y0, x1, y1 = region
    X, Y = np.meshgrid(
        axis_grid(x0, x1, shape[1]).positions(shape[1]),
        axis_grid(y0, y1, shape[0]).positions(shape[0]),
    )
    v = Y * rows
    r = np.floor(v)
    u = X * cols + offset * r
    c = np.floor(u)
    fu, fv = u - c, v - r
    d = np.minimum(np.minimum(fu, 1 - fu) / cols, np.minimum(fv, 1 - fv) / rows)
    return r, c, fu, fv, d


@pytest.mark.parametrize(("rows", "cols", "offset"), [(8, 4, 0.5), (6, 3, 0.0), (4, 7, 0.25)])
def test_bricks_outputs_equal_the_running_bond_reference(rows, cols, offset):
    mortar, bevel = 0.02, 0.015
    r, c, fu, fv, d = _reference(rows, cols, offset)
    inside = d - mortar / 2
    common = {"offset": offset, "mortar": mortar}
    dist = tl.bricks(rows, cols, output="distance", **common).render(SHAPE)
    assert_allclose(dist, inside, rtol=0, atol=2e-6)
    hard = tl.bricks(rows, cols, **common).render(SHAPE)
    clear = np.abs(inside) > 1e-5  # pixels not within rounding of the joint's edge
    assert_array_equal(hard[clear], (inside > 0)[clear].astype(np.float32))
    soft = tl.bricks(rows, cols, bevel=bevel, **common).render(SHAPE)
    s = np.clip(inside / bevel, 0, 1)
    assert_allclose(soft, s * s * (3 - 2 * s), rtol=0, atol=5e-4)
    uv = tl.bricks(rows, cols, output="uv", **common).render(SHAPE)
    assert_allclose(uv, np.stack([fu, fv], axis=-1), rtol=0, atol=2e-6)
    ids = tl.bricks(rows, cols, output="tile_id", **common).render(SHAPE)
    assert_array_equal(ids, (r % rows) * cols + (c % cols))


def test_tile_values_are_random_per_brick_and_the_wall_tiles():
    wall = tl.bricks(8, 4, output="tile_value", seed=5)
    img = wall.render((64, 64))
    ids = tl.bricks(8, 4, output="tile_id").render((64, 64))
    for brick in np.unique(ids):
        values = img[ids == brick]
        assert values.min() == values.max()  # one value per brick (its halves too)
        assert 0 <= values.min() < 1
    assert len(np.unique(img)) > 20  # 32 bricks, distinct values
    other = tl.bricks(8, 4, output="tile_value", seed=6).render((64, 64))
    assert not np.array_equal(img, other)
    # tileable: the next unit square repeats this one, outputs and values alike
    for output in ("mask", "tile_id", "tile_value", "distance"):
        field = tl.bricks(8, 4, output=output, seed=5, mortar=0.02)
        here = field.render((32, 32), region=(0.0, 0.0, 1.0, 1.0))
        there = field.render((32, 32), region=(1.0, 3.0, 2.0, 4.0))
        assert_allclose(there, here, rtol=0, atol=1e-5, err_msg=output)


@pytest.mark.parametrize(
    ("kwargs", "error"),
    [
        ({"rows": 0}, ValueError),
        ({"cols": 1.5}, TypeError),
        ({"mortar": -0.1}, ValueError),
        ({"bevel": float("nan")}, ValueError),
        ({"output": "height"}, ValueError),
        ({"rows": 3, "offset": 0.5}, ValueError),  # 1.5 rows of offset: does not tile
        ({"seed": -1}, ValueError),
    ],
)
def test_bad_brick_parameters_are_refused_by_name(kwargs, error):
    with pytest.raises(error):
        tl.bricks(**kwargs)
    tl.bricks(rows=3, offset=0.5, tileable=False)  # fine when it need not tile
