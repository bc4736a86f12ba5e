"""Normal maps, ambient occlusion and curvature against NumPy and SciPy references."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import ndimage

import texlib as tl

N = 48


def height_field():
    return tl.fbm(tl.perlin(scale=4, seed=3, tileable=True), octaves=2) * 0.5 + 0.5


def reference_normals(hx, hy, strength, convention="opengl"):
    """The encoded tangent-space normal of z = strength h, from its slopes (float64)."""
    sx = -strength * hx
    sy = (strength if convention == "opengl" else -strength) * hy
    n = np.stack([sx, sy, np.ones_like(sx)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return 0.5 + 0.5 * n


def padded_height(h):
    """The height on the N x N grid with a one-pixel halo, float64."""
    return h.render((N, N), halo=1, precision="float64", dtype=np.float64)


# DirectX's green flip is also checked by test_directx_flips_only_green, by default
@pytest.mark.parametrize("convention", ["opengl", pytest.param("directx", marks=pytest.mark.slow)])
def test_sobel_normals_match_scipy_sobel(convention):
    h = height_field()
    p = 1.0 / N
    padded = padded_height(h)
    hx = ndimage.sobel(padded, axis=1)[1:-1, 1:-1] / (8 * p)
    hy = ndimage.sobel(padded, axis=0)[1:-1, 1:-1] / (8 * p)
    want = reference_normals(hx, hy, 0.05, convention)
    got = tl.normal_map(h, 0.05, convention=convention, method="sobel", pixel_size=p)
    assert_allclose(got.render((N, N)), want, atol=2e-6)


def test_central_normals_match_numpy_gradient():
    h = height_field()
    p = 1.0 / N
    padded = padded_height(h)
    hy, hx = (g[1:-1, 1:-1] for g in np.gradient(padded, p))
    want = reference_normals(hx, hy, 0.05)
    got = tl.normal_map(h, 0.05, method="central", pixel_size=p).render((N, N))
    assert_allclose(got, want, atol=2e-6)


def test_exact_normals_follow_the_exact_gradient_and_converge_with_differences():
    h = height_field()
    dx, dy = h.gradient()
    slopes = tl.stack(dx, dy).render((N, N)).astype(np.float64)
    want = reference_normals(slopes[..., 0], slopes[..., 1], 0.05)
    exact = tl.normal_map(h, 0.05).render((N, N))
    assert_allclose(exact, want, atol=2e-6)
    # a fine central difference comes close to the exact map
    fine = tl.normal_map(h, 0.05, method="central", pixel_size=1e-5).render((N, N))
    assert_allclose(fine, exact, atol=1e-3)


def test_strength_is_per_texture_unit_not_per_pixel():
    h = height_field()
    normals = tl.normal_map(h, 0.05)
    # renders at 64 and 192 pixels share every 64-grid centre ((i + 0.5) / 64 is pixel
    # 3i + 1 of the finer grid): the same normals there, not steeper ones per pixel
    coarse = normals.render((64, 64))
    fine = normals.render((192, 192))[1::3, 1::3]
    assert_allclose(coarse, fine, atol=1e-6)
    sobel = tl.normal_map(h, 0.05, method="sobel", pixel_size=1e-3)
    assert_allclose(sobel.render((64, 64)), sobel.render((192, 192))[1::3, 1::3], atol=1e-6)


def test_directx_flips_only_green():
    h = height_field()
    gl = tl.normal_map(h, 0.1).render((16, 16))
    dx = tl.normal_map(h, 0.1, convention="directx").render((16, 16))
    assert_allclose(dx[..., [0, 2]], gl[..., [0, 2]], atol=1e-7)
    assert_allclose(dx[..., 1], 1.0 - gl[..., 1], atol=1e-6)


def test_a_surface_falling_down_the_image_tilts_its_normal_down_the_image():
    # 1 - y is high at the top of the image (small y) and falls towards the bottom: its normal
    # leans downhill, down the image, which OpenGL's green (up) encodes below 0.5 and
    # DirectX's (down) above; at 45 degrees, n = (0, -+1/sqrt2, 1/sqrt2)
    _, y = tl.coords()
    gl = tl.normal_map(1.0 - y).render((1, 1))[0, 0]
    directx = tl.normal_map(1.0 - y, convention="directx").render((1, 1))[0, 0]
    assert gl[1] < 0.5 < directx[1]
    assert_allclose(gl, [0.5, 0.5 - 0.5 / math.sqrt(2), 0.5 + 0.5 / math.sqrt(2)], atol=1e-6)


def test_tileable_heights_give_tileable_normal_maps():
    nm = tl.normal_map(height_field(), 0.05)
    a = nm.render((8, 32), region=(0.0, 0.0, 1.0, 0.25))
    b = nm.render((8, 32), region=(1.0, 0.0, 2.0, 0.25))
    assert_allclose(a, b, atol=1e-5)


def test_unencoded_normals_have_unit_length():
    n = tl.normal_map(height_field(), 0.2, encoded=False).render((16, 16))
    assert_allclose(np.linalg.norm(n, axis=-1), 1.0, atol=1e-6)


def _analytic_height(x, y):
    return np.sin(6 * x) * np.cos(5 * y) * 0.5 + x * y


def test_ambient_occlusion_matches_the_horizon_formula():
    x, y = tl.coords()
    h = tl.sin(6 * x) * tl.cos(5 * y) * 0.5 + x * y
    strength, radius, directions, steps = 2.0, 0.1, 6, 3
    ao = tl.ambient_occlusion(
        h, strength, radius=radius, directions=directions, steps=steps
    ).render((N, N))
    X, Y = np.meshgrid((np.arange(N) + 0.5) / N, (np.arange(N) + 0.5) / N)
    centre = _analytic_height(X, Y)
    visible = []
    for k in range(directions):
        angle = 2 * math.pi * k / directions
        rises = [
            (_analytic_height(X + r * math.cos(angle), Y + r * math.sin(angle)) - centre)
            * strength
            / r
            for r in (radius * j / steps for j in range(1, steps + 1))
        ]
        up = np.maximum(np.max(rises, axis=0), 0)
        visible.append(1 - np.sin(np.arctan(up)))
    assert_allclose(ao, np.mean(visible, axis=0), atol=2e-6)
    assert ao.min() >= 0 and ao.max() <= 1


def test_flat_ground_is_unoccluded_and_a_pit_is_darker_than_its_rim():
    x, y = tl.coords()
    assert_allclose(tl.ambient_occlusion(0.3 + 0 * x).render((4, 4)), 1.0)
    pit = (x - 0.5) ** 2 + (y - 0.5) ** 2
    ao = tl.ambient_occlusion(pit, 4.0, radius=0.2).render((9, 9))
    assert ao[4, 4] < ao[4, 0] and ao[4, 4] < ao[0, 4]


def test_curvature_of_a_sphere_is_its_inverse_radius():
    x, y = tl.coords()
    for radius in (1.0, 2.5):
        cap = tl.sqrt(radius**2 - (x - 0.5) ** 2 - (y - 0.5) ** 2)
        k = tl.curvature(cap, radius=1e-3).render((5, 5), region=(0.3, 0.3, 0.7, 0.7))
        assert_allclose(k, 1.0 / radius, rtol=1e-3)
        bowl = -cap
        kb = tl.curvature(bowl, radius=1e-3).render((5, 5), region=(0.3, 0.3, 0.7, 0.7))
        assert_allclose(kb, -1.0 / radius, rtol=1e-3)


def test_curvature_matches_the_mean_curvature_of_numpy_derivatives():
    x, y = tl.coords()
    h = tl.sin(6 * x) * tl.cos(5 * y) * 0.5 + x * y
    r = 1e-3
    k = tl.curvature(h, 0.7, radius=r).render((N, N))
    X, Y = np.meshgrid((np.arange(N) + 0.5) / N, (np.arange(N) + 0.5) / N)
    # the analytic derivatives of 0.7 h
    zx = 0.7 * (3 * np.cos(6 * X) * np.cos(5 * Y) + Y)
    zy = 0.7 * (-2.5 * np.sin(6 * X) * np.sin(5 * Y) + X)
    zxx = 0.7 * (-18 * np.sin(6 * X) * np.cos(5 * Y))
    zyy = 0.7 * (-12.5 * np.sin(6 * X) * np.cos(5 * Y))
    zxy = 0.7 * (-15 * np.cos(6 * X) * np.sin(5 * Y) + 1)
    mean = ((1 + zy**2) * zxx - 2 * zx * zy * zxy + (1 + zx**2) * zyy) / (
        2 * (1 + zx**2 + zy**2) ** 1.5
    )
    assert_allclose(k, -mean, atol=1e-3)


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda h: tl.normal_map(h, -1.0), ValueError, "strength"),
        (lambda h: tl.normal_map(h, method="scharr"), ValueError, "method"),
        (lambda h: tl.normal_map(h, convention="vulkan"), ValueError, "convention"),
        (lambda h: tl.normal_map(h, method="sobel"), ValueError, "pixel_size"),
        (lambda h: tl.normal_map(h, method="central", pixel_size=0), ValueError, "pixel_size"),
        (lambda h: tl.normal_map(tl.stack(h, h)), ValueError, "1 channel"),
        (lambda h: tl.normal_map(np.zeros((4, 4))), TypeError, "height must be"),
        (lambda h: tl.ambient_occlusion(h, radius=0), ValueError, "radius"),
        (lambda h: tl.ambient_occlusion(h, directions=0), ValueError, "directions"),
        (lambda h: tl.ambient_occlusion(h, steps=33), ValueError, "steps"),
        (lambda h: tl.curvature(h, radius=-1), ValueError, "radius"),
    ],
)
def test_bad_parameters_are_refused_by_name(call, error, match):
    with pytest.raises(error, match=match):
        call(height_field())
