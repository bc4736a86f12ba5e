"""The illumination model and the shadow test against the lecture notes' worked examples and
float64 NumPy references."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import texlib as tl

METAL = {"Ir": 1.0, "Pr": 0.15, "Ip": 10.0, "Pd": 0.15, "Ks": 0.8, "n": 5}


def test_the_notes_worked_example():
    # N = j, L = -i + 2j - k, V = i + 1.5j + 0.5k (R = i + 2j + k follows from N and L)
    exact = tl.light.shade_point((0, 1, 0), (-1, 2, -1), (1, 1.5, 0.5), **METAL)
    # the notes give 8.67: they take the angles in whole degrees (theta 35, phi 11); the
    # exact vectors (cos phi = 9 / (2 sqrt 21)) give 8.6795
    assert round(exact, 2) == 8.68
    assert round(_at_angles(35, 11), 2) == 8.67


def _at_angles(theta_deg: float, phi_deg: float) -> float:
    """The model at given angles: the light at theta from N, the view at phi from R, both in
    the plane of N and L (so R is L mirrored about N)."""
    theta, phi = math.radians(theta_deg), math.radians(phi_deg)
    light = (-math.sin(theta), math.cos(theta), 0.0)
    reflected_angle = theta  # R makes theta with N on the other side
    view_angle = reflected_angle - phi  # rotate from R towards N by phi
    view = (math.sin(view_angle), math.cos(view_angle), 0.0)
    return tl.light.shade_point((0, 1, 0), light, view, **METAL)


# The notes' table of I for theta (rows) and phi (columns), in degrees
TABLE = {
    (10, 11): 8.92, (10, 45): 3.04, (10, 85): 1.63,
    (35, 11): 8.67, (35, 45): 2.80, (35, 85): 1.38,
    (60, 11): 8.19, (60, 45): 2.32, (60, 85): 0.90,
}  # fmt: skip


@pytest.mark.parametrize(("angles", "want"), sorted(TABLE.items()))
def test_the_notes_table(angles, want):
    got = _at_angles(*angles)
    # the notes round to two decimals; in the phi = 45 column they round cos(theta) to two
    # decimals first (0.82 for 35 degrees), which puts 2.80 and 2.32 where the exact angles
    # give 2.793 and 2.314
    tolerance = 0.015 if angles[1] == 45 else 0.005
    assert abs(got - want) <= tolerance, (angles, got, want)


def test_the_nodes_evaluate_the_same_formula():
    rng = np.random.default_rng(7)
    normals = rng.normal(size=(64, 3))
    lights = rng.normal(size=(64, 3))
    views = rng.normal(size=(64, 3))
    for model in ("phong", "blinn"):
        for k in range(0, 64, 9):
            want = tl.light.shade_point(normals[k], lights[k], views[k], **METAL, model=model)
            sun = tl.light.directional(lights[k], intensity=10.0)
            node = tl.shade(
                tuple(normals[k]),
                lights=[sun],
                view=tuple(views[k]),
                ambient=1.0,
                ambient_reflectance=0.15,
                diffuse=0.15,
                specular=0.8,
                shininess=5,
                model=model,
            )
            got = node.render((1, 1), precision="float64", dtype=np.float64)[0, 0]
            assert_allclose(got, want, rtol=1e-12, atol=1e-12)


def _reference_shade(n, p, lights, v, ambient, pd, ks, shininess, model):
    """A float64 NumPy evaluation of the model over arrays of points (independent code)."""
    n = n / np.linalg.norm(n, axis=-1, keepdims=True)
    v = np.broadcast_to(np.asarray(v, float) / np.linalg.norm(v), n.shape)
    total = ambient * pd * np.ones(n.shape)
    for light in lights:
        if light.kind == "directional":
            to_light = np.broadcast_to(np.asarray(light.vector), n.shape)
            att = light.intensity / light.K
        else:
            offset = np.asarray(light.vector) - p
            dist = np.linalg.norm(offset, axis=-1, keepdims=True)
            to_light = offset / dist
            att = light.intensity / (dist + light.K)
        cos_t = np.sum(n * to_light, axis=-1, keepdims=True)
        if model == "phong":
            r = 2 * cos_t * n - to_light
            cos_p = np.sum(r * v, axis=-1, keepdims=True)
        else:
            h = to_light + v
            h /= np.linalg.norm(h, axis=-1, keepdims=True)
            cos_p = np.sum(n * h, axis=-1, keepdims=True)
        bracket = pd * np.maximum(cos_t, 0) + ks * np.maximum(cos_p, 0) ** shininess
        total = total + np.where(cos_t > 0, bracket, 0) * att * np.asarray(light.color)
    return total


@pytest.mark.parametrize("model", ["phong", "blinn"])
def test_shaded_fields_match_the_numpy_reference(model):
    x, y = tl.coords()
    bump = tl.perlin(scale=3, seed=1)
    normal = tl.stack(0.6 * bump, 0.3 * (x - 0.5), 1.0)
    position = tl.stack(x, y, 0.2 * bump)
    colour = (0.8, 0.5, 0.2)
    lights = [
        tl.light.directional((0.3, 0.8, 1.0), intensity=1.5, color=(1.0, 0.9, 0.8)),
        tl.light.point((0.2, 0.4, 1.5), intensity=4.0, color=(0.3, 0.5, 1.0), K=0.5),
    ]
    lit = tl.shade(
        normal,
        lights=lights,
        position=position,
        view=(0.1, 0.2, 1.0),
        ambient=0.2,
        diffuse=colour,
        specular=0.6,
        shininess=12,
        model=model,
    )
    shape = (24, 32)
    got = lit.render(shape, precision="float64", dtype=np.float64)
    n_arr = normal.render(shape, precision="float64", dtype=np.float64)
    p_arr = position.render(shape, precision="float64", dtype=np.float64)
    want = _reference_shade(
        n_arr, p_arr, lights, (0.1, 0.2, 1.0), 0.2, np.array(colour), 0.6, 12, model
    )
    assert_allclose(got, want, rtol=1e-10, atol=1e-10)


def test_negative_cosines_clamp_and_lights_below_the_surface_add_nothing():
    behind = tl.light.directional((0, 0, -1), intensity=5.0)
    lit = tl.shade((0, 0, 1), lights=[behind], ambient=0.1, diffuse=0.5, specular=1.0)
    assert_allclose(lit.render((1, 1))[0, 0], 0.05)
    assert tl.light.shade_point((0, 0, 1), (0, 0, -1), (0, 0, 1), **METAL) == pytest.approx(0.15)


def test_point_lights_need_positions_and_attenuate():
    lamp = tl.light.point((0, 0, 2), intensity=3.0, K=1.0)
    with pytest.raises(ValueError, match="position"):
        tl.shade((0, 0, 1), lights=[lamp])
    lit = tl.shade((0, 0, 1), lights=[lamp], position=(0, 0, 0), diffuse=1.0)
    assert_allclose(lit.render((1, 1))[0, 0], 3.0 / (2 + 1), rtol=1e-6)


def test_ray_circle_worked_example():
    t1, t2 = tl.light.ray_sphere((0, 0), (4, 3), (2, 2), 1)
    # 25 t^2 - 28 t + 7 = 0
    assert_allclose([25 * t * t - 28 * t + 7 for t in (t1, t2)], 0, atol=1e-12)
    assert round(t1, 2) == 0.38 and round(t2, 2) == 0.74
    pa, pb = np.array([4, 3]) * t1, np.array([4, 3]) * t2
    # the notes' PA(1.52, 1.14), PB(2.96, 2.22) come from the rounded t 0.38 and 0.74
    assert_allclose(pa, (1.52, 1.14), atol=0.02) and assert_allclose(pb, (2.96, 2.22), atol=0.02)


def test_ray_sphere_3d_and_misses():
    t = tl.light.ray_sphere((0, 0, -5), (0, 0, -4), (0, 0, 0), 2)
    assert_allclose(t, (3.0, 7.0))
    assert tl.light.ray_sphere((0, 3, -5), (0, 3, -4), (0, 0, 0), 2) == ()


def test_tangent_rays_have_one_root():
    assert tl.light.ray_sphere((-2, 1), (2, 1), (0, 0), 1) == (0.5,)
    assert tl.light.ray_sphere((-3, 0, 2), (3, 0, 2), (0, 0, 0), 2) == (0.5,)


def test_roots_do_not_cancel_when_k2_squared_dwarfs_4_k1_k3():
    # a ray from far away: the small root by the naive formula loses every digit
    p0, p1 = (0.0, 0.0), (1e-9, 0.0)
    t = tl.light.ray_sphere(p0, p1, (1.0, 0.0), 0.5)
    assert_allclose(t, (0.5e9, 1.5e9), rtol=1e-15)
    residual = [(t_ * 1e-9 - 1.0) ** 2 - 0.25 for t_ in t]
    assert_allclose(residual, 0, atol=1e-15)


def test_a_small_sphere_far_away_keeps_its_discriminant():
    # k2^2 - 4 k1 k3 cancels in float64 here (k3 ~ 1e16): from the ray's distance it does not
    t = tl.light.ray_sphere((0, 0, 0), (1, 0, 0), (1e8, 0.4, 0), 0.5)
    assert len(t) == 2
    assert_allclose(t, (1e8 - 0.3, 1e8 + 0.3), rtol=0, atol=1e-7)
    naive_disc = (2 * -1e8) ** 2 - 4 * 1 * ((1e8) ** 2 + 0.16 - 0.25)
    assert naive_disc != pytest.approx(4 * 0.09, rel=0.1)  # what the naive form would lose


@pytest.mark.parametrize(
    ("call", "error", "match"),
    [
        (lambda: tl.light.ray_sphere((0, 0), (0, 0), (1, 1), 1), ValueError, "no direction"),
        (lambda: tl.light.ray_sphere((0, 0), (1, 0, 0), (1, 1), 1), ValueError, "p1"),
        (lambda: tl.light.ray_sphere((0, 0), (1, 0), (1, 1), -1), ValueError, "radius"),
        (lambda: tl.light.directional((0, 0, 0)), ValueError, "zero vector"),
        (lambda: tl.light.point((0, 0, 1), K=0), ValueError, "K"),
        (lambda: tl.light.point((0, 0), intensity=1), TypeError, "position"),
        (
            lambda: tl.shade((0, 0, 1), lights=[tl.light.directional()], model="cook"),
            ValueError,
            "model",
        ),
        (lambda: tl.shade((0, 1), lights=[]), ValueError, "normal"),
        (lambda: tl.shade((0, 0, 1), lights=tl.light.directional()), TypeError, "lights"),
        (
            lambda: tl.light.shade_point((0, 0, 0), (0, 0, 1), (0, 0, 1), **METAL),
            ValueError,
            "normal",
        ),
    ],
)
def test_bad_arguments_are_refused_by_name(call, error, match):
    with pytest.raises(error, match=match):
        call()
