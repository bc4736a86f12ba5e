"""texture(): bilinear image lookup inside the field graph, against scipy.ndimage."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy import ndimage

import texlib as tl
from texlib.generators.texture import texture

ATOL = 2e-6  # float32 bilinear blend of values in [0, 1]
SCIPY_MODE = {
    "wrap": "grid-wrap",
    "reflect": "reflect",
    "mirror": "mirror",
    "nearest": "nearest",
    "constant": "grid-constant",
}


def _scipy_lookup(img, u, v, mode, cval=0.0):
    """float64 bilinear lookup: pixel (r, c) at ((c + .5) / cols, (r + .5) / rows)."""
    rows, cols = img.shape[:2]
    a, b = u * cols - 0.5, v * rows - 0.5
    chans = img[..., None] if img.ndim == 2 else img
    out = [
        ndimage.map_coordinates(
            chans[..., k].astype(np.float64), [b, a], order=1, mode=SCIPY_MODE[mode], cval=cval
        )
        for k in range(chans.shape[2])
    ]
    return np.stack(out, -1) if len(out) > 1 else out[0]  # 1 channel: a 1-channel field


@pytest.mark.parametrize("mode", list(SCIPY_MODE))
@pytest.mark.parametrize("channels", [0, 1, 3, 4])
def test_lookup_matches_scipy_map_coordinates(mode, channels):
    g = np.random.default_rng(channels * 10 + len(mode))
    shape = (13, 17) if channels == 0 else (13, 17, channels)
    img = g.random(shape).astype(np.float32)
    u, v = g.uniform(-2, 3, 5000), g.uniform(-2, 3, 5000)
    got = texture(img, mode=mode, cval=0.25).sample(u, v)
    assert_allclose(got, _scipy_lookup(img, u, v, mode, 0.25), rtol=0, atol=ATOL)


def test_render_at_the_image_grid_returns_the_image_exactly():
    img = np.random.default_rng(1).random((31, 23, 2)).astype(np.float32)
    assert_array_equal(texture(img).render((31, 23)), img)


def test_small_images_and_one_pixel():
    for shape in [(1, 1), (1, 5), (4, 1)]:
        img = np.random.default_rng(2).random(shape).astype(np.float32)
        u, v = np.linspace(-1, 2, 50), np.linspace(2, -1, 50)
        for mode in SCIPY_MODE:
            assert_allclose(
                texture(img, mode=mode).sample(u, v),
                _scipy_lookup(img, u, v, mode),
                atol=ATOL,
                err_msg=f"{shape} {mode}",
            )


def test_wrap_is_periodic_and_exact_far_away():
    img = np.random.default_rng(3).random((16, 16)).astype(np.float32)
    g = np.random.default_rng(4)
    u, v = g.uniform(0, 1, 2000), g.uniform(0, 1, 2000)
    base = texture(img).sample(u, v)
    assert_allclose(texture(img).sample(u + 1e6, v - 3e5), base, atol=1e-5)


def test_integer_images_are_scaled_and_fields_compose():
    img8 = np.arange(64, dtype=np.uint8).reshape(8, 8) * 4
    got = texture(img8).render((8, 8))
    assert_allclose(got, img8 / 255.0, atol=1e-7)
    x, y = tl.coords()
    warped = texture(img8, at=(x + 0.1 * tl.perlin(scale=3, seed=2), y))
    noise = tl.perlin(scale=3, seed=2).render((8, 8)).astype(np.float64)
    xs, ys = np.meshgrid((np.arange(8) + 0.5) / 8, (np.arange(8) + 0.5) / 8)
    want = _scipy_lookup(img8 / 255.0, xs + 0.1 * noise, ys, "wrap")
    assert_allclose(warped.render((8, 8)), want, atol=1e-5)
    rgb = tl.stack(texture(img8), x, y) * 0.5
    assert rgb.render((4, 4)).shape == (4, 4, 3)


def test_a_new_image_of_the_same_shape_does_not_rebuild():
    from texlib._runtime import programs as _kernels

    a = np.zeros((8, 8), np.float32)
    texture(a).render((4, 4))
    count = _kernels.build_count()
    b = np.ones((8, 8), np.float32)
    assert_allclose(texture(b).render((4, 4)), 1.0)
    assert _kernels.build_count() == count


def test_bad_input():
    with pytest.raises(ValueError, match="mode"):
        texture(np.zeros((4, 4)), mode="repeat")
    with pytest.raises(ValueError, match="image"):
        texture(np.zeros((4, 4, 5)))
    with pytest.raises(ValueError, match="image"):
        texture(np.zeros((0, 4)))
    with pytest.raises(TypeError, match="image"):
        texture(np.zeros((4, 4), dtype=bool))
    with pytest.raises(ValueError, match="cval"):
        texture(np.zeros((4, 4)), cval=float("nan"))
    with pytest.raises(ValueError, match="at"):
        texture(np.zeros((4, 4)), at=(0.5,))
