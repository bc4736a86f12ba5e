"""Colour: blend modes, gradient maps and the sRGB transfer functions against NumPy."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import texlib as tl
from texlib.graph.grid import axis_grid

SHAPE = (16, 48)
ATOL = 2e-6


def _x(shape=SHAPE):
    return np.broadcast_to(axis_grid(0.0, 1.0, shape[1]).positions(shape[1]), shape)


def _unit_noise(seed):
    return tl.perlin(scale=4, seed=seed) * 0.5 + 0.5


def _soft_light(a, b):
    d = np.where(a <= 0.25, ((16 * a - 12) * a + 4) * a, np.sqrt(np.maximum(a, 0)))
    return np.where(b <= 0.5, a - (1 - 2 * b) * a * (1 - a), a + (2 * b - 1) * (d - a))


REFERENCE = {
    "normal": lambda a, b: b,
    "add": lambda a, b: a + b,
    "subtract": lambda a, b: a - b,
    "multiply": lambda a, b: a * b,
    "screen": lambda a, b: 1 - (1 - a) * (1 - b),
    "overlay": lambda a, b: np.where(a < 0.5, 2 * a * b, 1 - 2 * (1 - a) * (1 - b)),
    "soft light": _soft_light,
    "max": np.maximum,
    "min": np.minimum,
    "divide": lambda a, b: a / b,
    "difference": lambda a, b: np.abs(a - b),
}


@pytest.mark.parametrize("mode", tl.colour.BLEND_MODES)
def test_blend_modes_equal_their_formulas_with_opacity_and_mask(mode):
    assert set(REFERENCE) == set(tl.colour.BLEND_MODES)
    base, layer = _unit_noise(1), _unit_noise(2) * 0.9 + 0.05  # no division by zero
    a = base.render(SHAPE).astype(np.float64)
    b = layer.render(SHAPE).astype(np.float64)
    x, _ = tl.coords()
    X = _x()
    mask = (x > 0.3).render(SHAPE).astype(np.float64)
    got = tl.blend(base, layer, mode, opacity=0.7, mask=x > 0.3).render(SHAPE)
    want = a + (REFERENCE[mode](a, b) - a) * (0.7 * mask)
    assert_allclose(got, want, rtol=1e-5, atol=ATOL)
    full = tl.blend(base, layer, mode, opacity=x).render(SHAPE)
    assert_allclose(full, a + (REFERENCE[mode](a, b) - a) * X, rtol=1e-5, atol=ATOL)


def test_blend_broadcasts_a_gray_layer_over_colours_and_checks_the_mode():
    rgb = tl.stack(_unit_noise(1), _unit_noise(2), _unit_noise(3))
    gray = _unit_noise(4)
    got = tl.blend(rgb, gray, "multiply").render(SHAPE)
    assert_allclose(got, rgb.render(SHAPE) * gray.render(SHAPE)[..., None], rtol=1e-6, atol=1e-7)
    with pytest.raises(ValueError, match="mode"):
        tl.blend(rgb, gray, "burn")


def _ramp_reference(t, stops, interp):
    positions = np.array([p for p, _ in stops])
    colours = np.array([c for _, c in stops], np.float64)
    out = np.empty(t.shape + colours.shape[1:])
    for idx in np.ndindex(t.shape):
        v = t[idx]
        if v <= positions[0]:
            out[idx] = colours[0]
        elif v >= positions[-1]:
            out[idx] = colours[-1]
        else:
            i = np.searchsorted(positions, v, side="right") - 1
            s = (v - positions[i]) / (positions[i + 1] - positions[i])
            if interp == "constant":
                out[idx] = colours[i]
                continue
            if interp == "ease":
                s = s * s * (3 - 2 * s)
            out[idx] = colours[i] + (colours[i + 1] - colours[i]) * s
    return out


@pytest.mark.parametrize("interp", ["linear", "ease", "constant"])
@pytest.mark.parametrize("count", [1, 2, 5])
def test_ramps_equal_the_piecewise_reference(interp, count):
    rng = np.random.default_rng(count)
    positions = np.sort(rng.uniform(0.1, 0.9, count))
    stops = [(float(p), tuple(rng.random(3))) for p in positions]
    t = _unit_noise(5)
    values = t.render(SHAPE).astype(np.float64)
    got = tl.ramp(t, stops, interp=interp).render(SHAPE)
    want = _ramp_reference(values, stops, interp)
    # a value within float rounding of a stop may take either side of a constant ramp
    near = np.min(np.abs(values[..., None] - positions), axis=-1) < 1e-6
    assert_allclose(got[~near], want[~near], rtol=0, atol=1e-5)


def test_ramp_colours_are_kernel_arguments_and_hex_works():
    from texlib._runtime.context import runtime

    x, _ = tl.coords()
    tl.ramp(x, [(0.0, "#000000"), (1.0, "#ffffff")]).render(SHAPE)
    built = len(runtime().cache)
    got = tl.ramp(x, [(0.2, "#102030"), (0.8, (0.5, 0.25, 1.0))]).render(SHAPE)
    assert len(runtime().cache) == built  # new positions and colours: no rebuild
    want = _ramp_reference(
        _x(), [(0.2, (16 / 255, 32 / 255, 48 / 255)), (0.8, (0.5, 0.25, 1.0))], "linear"
    )
    assert_allclose(got, want, rtol=0, atol=1e-6)


@pytest.mark.parametrize(
    ("stops", "error"),
    [
        ([], ValueError),
        ([(0.5, "#000000"), (0.5, "#ffffff")], ValueError),
        ([(0.0, (1, 0, 0)), (1.0, (1, 0))], ValueError),
        ([(float("nan"), 1.0)], ValueError),
        ([0.5], TypeError),
        (3, TypeError),
    ],
)
def test_bad_stops_are_refused_by_name(stops, error):
    with pytest.raises(error, match="stop"):
        tl.ramp(0.5, stops)


def test_srgb_transfer_functions_equal_the_standard_and_invert():
    x, _ = tl.coords()
    c = _x().astype(np.float64)
    want = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    assert_allclose(tl.srgb_to_linear(x).render(SHAPE), want, rtol=2e-6, atol=1e-7)
    back = np.where(want <= 0.0031308, 12.92 * want, 1.055 * want ** (1 / 2.4) - 0.055)
    assert_allclose(tl.linear_to_srgb(tl.srgb_to_linear(x)).render(SHAPE), back, atol=2e-6)
    assert_allclose(back, c, atol=1e-12)


def test_remap_levels_and_curve_equal_their_formulas():
    x, _ = tl.coords()
    X = _x().astype(np.float64)
    assert_allclose(
        tl.remap(x, (0.2, 0.6), (3, -1)).render(SHAPE), 3 + (X - 0.2) * (-4 / 0.4), atol=5e-6
    )
    s = np.clip((X - 0.1) / 0.7, 0, 1)
    want = 0.2 + 0.6 * s ** (1 / 1.8)
    assert_allclose(tl.levels(x, 0.1, 0.8, 1.8, 0.2, 0.8).render(SHAPE), want, atol=2e-6)
    points = [(0.1, 0.0), (0.4, 0.9), (0.7, 0.5), (0.9, 1.0)]
    want = np.interp(X, [p for p, _ in points], [v for _, v in points])
    assert_allclose(tl.curve(x, points).render(SHAPE), want, atol=2e-6)
    with pytest.raises(ValueError, match="in_lo"):
        tl.levels(x, 0.5, 0.5)
    with pytest.raises(ValueError, match="gamma"):
        tl.levels(x, gamma=0)
    with pytest.raises(ValueError, match="source"):
        tl.remap(x, (1, 1))
    with pytest.raises(TypeError, match="points"):
        tl.curve(x, [(0.1, 0.2, 0.3)])


# -- B-spline ramps, Oklab blending, HSV adjustments -----------------------------------------


def _bspline_reference(t, positions, colours):
    """Uniform cubic B-spline of the colours per segment (ends repeated), float64."""
    c = np.array([colours[0], *colours, colours[-1]], dtype=np.float64)
    p = np.array(positions, dtype=np.float64)
    i = np.clip(np.searchsorted(p, t, side="right") - 1, 0, len(p) - 2)
    s = np.clip((t - p[i]) / (p[i + 1] - p[i]), 0, 1)[..., None]
    basis = [
        (1 - s) ** 3 / 6,
        (3 * s**3 - 6 * s**2 + 4) / 6,
        (-3 * s**3 + 3 * s**2 + 3 * s + 1) / 6,
        s**3 / 6,
    ]
    return sum(b * c[i + k] for k, b in enumerate(basis))


def test_bspline_ramp_matches_the_reference():
    positions = [0.1, 0.3, 0.35, 0.8, 0.9]
    colours = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (0.2, 0.2, 0.2)]
    x, _ = tl.coords()
    got = tl.ramp(x, list(zip(positions, colours, strict=True)), interp="bspline").render(SHAPE)
    assert_allclose(got, _bspline_reference(_x(), positions, colours), atol=ATOL)


def test_bspline_ramp_is_smooth_across_stops():
    x, _ = tl.coords()
    r = tl.ramp(x, [(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)], interp="bspline")
    v = r.render((1, 4001), precision="float64", dtype=np.float64)[0]
    second = np.diff(v, 2)
    assert np.abs(np.diff(second)).max() < 1e-6  # C2: no jump in the second difference


def _oklab_reference(rgb):
    m1 = np.array(
        [
            [0.4122214708, 0.5363325363, 0.0514459929],
            [0.2119034982, 0.6806995451, 0.1073969566],
            [0.0883024619, 0.2817188376, 0.6299787005],
        ]
    )
    m2 = np.array(
        [
            [0.2104542553, 0.7936177850, -0.0040720468],
            [1.9779984951, -2.4285922050, 0.4505937099],
            [0.0259040371, 0.7827717662, -0.8086757660],
        ]
    )
    return np.cbrt(rgb @ m1.T) @ m2.T


def test_oklab_ramp_blends_in_oklab_and_keeps_the_stops():
    a, b = np.array([0.9, 0.1, 0.05]), np.array([0.05, 0.3, 0.8])
    x, _ = tl.coords()
    r = tl.ramp(x, [(0.0, tuple(a)), (1.0, tuple(b))], space="oklab")
    got = r.render(SHAPE).astype(np.float64)
    s = _x()[..., None]
    want_lab = _oklab_reference(a) * (1 - s) + _oklab_reference(b) * s
    assert_allclose(_oklab_reference(np.clip(got, 0, None)), want_lab, atol=2e-5)
    ends = tl.ramp(x, [(0.0, tuple(a)), (1.0, tuple(b))], space="oklab").sample([-1.0, 2.0], [0, 0])
    assert_allclose(ends, [a, b], atol=2e-5)
    # a field colour converts in the kernel, to the same colour
    field_stop = tl.stack(0.9 + 0 * x, 0.1, 0.05)
    mixed = tl.ramp(x, [(0.0, field_stop), (1.0, tuple(b))], space="oklab").render(SHAPE)
    assert_allclose(mixed, got, atol=2e-5)


def test_oklab_ramps_need_rgb_stops():
    x, _ = tl.coords()
    with pytest.raises(ValueError, match="3-channel"):
        tl.ramp(x, [(0, 0.0), (1, 1.0)], space="oklab")
    with pytest.raises(ValueError, match="space"):
        tl.ramp(x, [(0, 0.0), (1, 1.0)], space="lab")


def _random_rgb():
    rng = np.random.default_rng(42)
    img = rng.random((24, 24, 3)).astype(np.float32)
    img[0, :3] = 0.5  # greys: hue 0, saturation 0
    img[1, :3] = 0.0  # black
    img[2, 0], img[2, 1], img[2, 2] = (1, 0, 0), (0, 1, 0), (0, 0, 1)
    img[3, 0], img[3, 1] = (1, 1, 0), (1, 0, 1)  # ties between the largest channels
    return img


def test_rgb_to_hsv_matches_scikit_image():
    from skimage.color import rgb2hsv

    img = _random_rgb()
    got = tl.rgb_to_hsv(tl.texture(img, mode="nearest")).render(img.shape[:2])
    assert_allclose(got, rgb2hsv(img.astype(np.float64)), atol=ATOL)


def test_hsv_adjust_matches_scikit_image():
    from skimage.color import hsv2rgb, rgb2hsv

    img = _random_rgb()
    for hue, saturation, value in ((0.3, 0.7, 0.9), (-1.25, 1.5, 1.0), (0.5, 0.0, 0.5)):
        got = tl.hsv_adjust(
            tl.texture(img, mode="nearest"), hue=hue, saturation=saturation, value=value
        ).render(img.shape[:2])
        hsv = rgb2hsv(img.astype(np.float64))
        hsv[..., 0] = (hsv[..., 0] + hue) % 1.0
        hsv[..., 1] = np.clip(hsv[..., 1] * saturation, 0, 1)
        hsv[..., 2] *= value
        assert_allclose(got, hsv2rgb(hsv), atol=5e-6)


def test_hsv_adjust_refuses_bad_arguments():
    with pytest.raises(ValueError, match="saturation"):
        tl.hsv_adjust("#ff0000", saturation=-1)
    with pytest.raises(ValueError, match="3 channels"):
        tl.hsv_adjust(0.5)
