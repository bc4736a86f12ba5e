"""Field algebra: comparisons, step, select, channels, colours and integer powers, against
NumPy on the same pixel positions."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

import texlib as tl
from texlib.graph.grid import axis_grid

SHAPE = (24, 40)


def _positions(shape=SHAPE, region=(0.0, 0.0, 1.0, 1.0)):
    """The float64 pixel positions a render uses (texlib/graph/grid.py)."""
    x0, y0, x1, y1 = region
    xs = axis_grid(x0, x1, shape[1]).positions(shape[1])
    ys = axis_grid(y0, y1, shape[0]).positions(shape[0])
    return np.meshgrid(xs, ys)


def _noise():
    return tl.perlin(scale=5, seed=11)


@pytest.mark.parametrize(
    ("op", "ref"),
    [
        (lambda a, b: a < b, np.less),
        (lambda a, b: a <= b, np.less_equal),
        (lambda a, b: a > b, np.greater),
        (lambda a, b: a >= b, np.greater_equal),
    ],
)
def test_comparisons_are_masks_equal_to_numpy(op, ref):
    x, y = tl.coords()
    n = _noise()
    values = n.render(SHAPE).astype(np.float64)
    X, Y = _positions()
    assert_array_equal(op(n, 0.1).render(SHAPE), ref(values, np.float32(0.1)).astype(np.float32))
    assert_array_equal(op(x, y).render(SHAPE), ref(X, Y))
    assert_array_equal(op(0.5, x).render(SHAPE), ref(0.5, X))  # reflected operand
    # ties: pixel centres exactly on the threshold
    assert_array_equal(op(x, 0.3125).render((1, 16)), ref(_positions((1, 16))[0], 0.3125))


def test_comparisons_of_coordinates_keep_coordinate_precision():
    # at 1e8 a float32 comparison could not tell neighbouring pixels apart
    x, _ = tl.coords()
    region = (1e8, 0.0, 1e8 + 0.001, 1.0)
    X, _ = _positions((1, 64), region)
    threshold = X[0, 40]
    assert_array_equal((x >= threshold).render((1, 64), region=region), threshold <= X)


def test_nan_compares_false_and_step_gives_zero_selects_a():
    x, _ = tl.coords()
    nan = tl.sqrt(x - 0.5)  # NaN on the left half
    for mask in (nan < 0, nan >= 0, nan > -1, tl.step(0.0, nan)):
        got = mask.render((1, 8))[0]
        assert (got[:4] == 0).all()
    assert (tl.select(nan, 1.0, 2.0).render((1, 8))[0, :4] == 1).all()  # NaN is non-zero


def test_step_and_select_equal_numpy():
    x, y = tl.coords()
    X, Y = _positions()
    assert_array_equal(tl.step(0.375, x).render(SHAPE), (X >= 0.375).astype(np.float32))
    assert_array_equal(tl.step(x, y).render(SHAPE), (Y >= X).astype(np.float32))
    n = _noise()
    values = n.render(SHAPE)
    got = tl.select(n > 0, x, y * 2).render(SHAPE)
    want = np.where(values > 0, X, Y * 2).astype(np.float32)
    assert_array_equal(got, want)
    assert tl.where is tl.select


def test_channels_split_and_iteration():
    x, y = tl.coords()
    rgba = tl.stack(x, y, x * y, 0.25)
    whole = rgba.render(SHAPE)
    assert_array_equal(rgba[0].render(SHAPE), whole[..., 0])
    assert_array_equal(rgba[-1].render(SHAPE), whole[..., 3])
    assert_array_equal(rgba[1:3].render(SHAPE), whole[..., 1:3])
    assert_array_equal(rgba[::-1].render(SHAPE), whole[..., ::-1])
    assert rgba[:] is rgba
    r, _, b, _ = rgba
    assert_array_equal(tl.stack(b, r).render(SHAPE), whole[..., [2, 0]])
    assert [c.channels for c in tl.split(rgba)] == [1, 1, 1, 1]
    assert x[0] is x  # a 1-channel field is its own channel 0
    with pytest.raises(IndexError):
        rgba[4]
    with pytest.raises(TypeError):
        rgba["red"]
    with pytest.raises(ValueError, match="selects none"):
        rgba[2:2]


@pytest.mark.parametrize(
    ("colour", "want"),
    [
        ("#5b3a1e", (0x5B / 255, 0x3A / 255, 0x1E / 255)),
        ("#fff", (1.0, 1.0, 1.0)),
        ("#00000080", (0.0, 0.0, 0.0, 128 / 255)),
        ((0.9, 0.7, 0.4), (0.9, 0.7, 0.4)),
        ([0.1, 0.2], (0.1, 0.2)),
    ],
)
def test_colours_are_accepted_wherever_a_field_is(colour, want):
    x, _ = tl.coords()
    X, _ = _positions()
    got = tl.mix(colour, 0.0, x).render(SHAPE)
    ref = np.asarray(want, np.float64)[None, None, :] * (1 - X[..., None])
    assert_allclose(got, ref, rtol=0, atol=1e-6)
    assert_allclose((x * 0 + colour).render((1, 1))[0, 0], want, rtol=0, atol=1e-7)


@pytest.mark.parametrize("bad", ["#12345", "#gggggg", "#", (1.0,), (1, 2, 3, 4, 5)])
def test_bad_colours_are_refused_by_name(bad):
    with pytest.raises(ValueError, match="colour"):
        tl.mix(bad, 0.0, 0.5)
    with pytest.raises(TypeError, match="colour"):  # not a colour at all
        tl.mix("red", 0.0, 0.5)


@pytest.mark.parametrize("n", [0, 1, 2, 3, 5, 8, 16, -1, -3])
def test_small_integer_powers_are_multiplications(n):
    n_field = _noise() * 0.5 + 1.0  # in [0.5, 1.5]: no overflow, no division by zero
    values = n_field.render(SHAPE).astype(np.float64)
    got = (n_field**n).render(SHAPE)
    assert_allclose(got, values**n, rtol=3e-6 * max(1, abs(n)), atol=0)
    assert "pow(" not in tl.show_source(n_field**n).split("tl_field")[-1]
    x, _ = tl.coords()
    X, _ = _positions()
    assert_allclose((x**n).render(SHAPE), X**n, rtol=3e-6 * max(1, abs(n)), atol=0)


def test_other_exponents_stay_kernel_arguments():
    from texlib._runtime.context import runtime

    x, _ = tl.coords()
    X, _ = _positions()
    (x**2.5).render(SHAPE)
    built = len(runtime().cache)
    for e in (2.75, 0.5, 17.0):  # 17 is past the multiplication limit: still pow
        assert_allclose((x**e).render(SHAPE), X**e, rtol=2e-6, atol=0)
    assert len(runtime().cache) == built  # no rebuild: the exponent is an argument
