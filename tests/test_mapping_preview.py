"""Two-stage mapping against NumPy formulas, seams, and the lit preview's geometry."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import texlib as tl
from texlib.preview import _CUBE_YAW, _EYE, _FOV, _TARGET, _ZOOM

RNG = np.random.default_rng(5)


def _points(n=200):
    return RNG.normal(size=(n, 3))


def _sample_uv(uv, pts):
    """Evaluate (u, v) fields at 3D points, by feeding the points as fields of (x, y)."""
    u, v = uv
    return tl.stack(u, v).sample(pts[:, 0], pts[:, 1], precision="float64")


def test_spherical_mapping_matches_the_formula():
    pts = _points()
    # positions (x, y, z) with z a function of x and y: z = 0.7 x - 0.2 y + 0.3
    z = 0.7 * pts[:, 0] - 0.2 * pts[:, 1] + 0.3
    x, y = tl.coords()
    uv = tl.map.spherical(tl.stack(x, y, 0.7 * x - 0.2 * y + 0.3), centre=(0.1, -0.2, 0.05))
    got = _sample_uv(uv, pts)
    d = np.stack([pts[:, 0] - 0.1, pts[:, 1] + 0.2, z - 0.05], axis=1)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    want_u = 0.5 + np.arctan2(d[:, 0], d[:, 2]) / (2 * np.pi)
    want_v = 0.5 - np.arcsin(d[:, 1]) / np.pi
    assert_allclose(got[:, 0], want_u, atol=1e-6)
    assert_allclose(got[:, 1], want_v, atol=1e-6)


def test_cylindrical_and_planar_mappings_match_the_formulas():
    pts = _points()
    x, y = tl.coords()
    position = tl.stack(x, y, 0.5 * x + 1.0)
    u, v = tl.map.cylindrical(position, height=3.0, top=1.5)
    got = tl.stack(u, v).sample(pts[:, 0], pts[:, 1])
    zs = 0.5 * pts[:, 0] + 1.0
    assert_allclose(got[:, 0], 0.5 + np.arctan2(pts[:, 0], zs) / (2 * np.pi), atol=1e-6)
    assert_allclose(got[:, 1], (1.5 - pts[:, 1]) / 3.0, atol=1e-6)
    pu, pv = tl.map.planar(position, u_axis=(0, 0, 1), v_axis=(1, 0, 0), origin=(1, 0, 0), size=2)
    got = tl.stack(pu, pv).sample(pts[:, 0], pts[:, 1])
    assert_allclose(got[:, 0], zs / 2, atol=1e-6)
    assert_allclose(got[:, 1], (pts[:, 0] - 1) / 2, atol=1e-6)


@pytest.mark.parametrize("mapping", ["spherical", "cylindrical"])
def test_tileable_textures_stay_seamless_where_the_surface_closes(mapping):
    texture = tl.fbm(tl.perlin(scale=4, seed=2, tileable=True), octaves=5)
    x, y = tl.coords()
    # points on the seam's two sides: behind the axis (z < 0), x just below and above 0
    eps = 1e-5
    xs = np.array([-eps, eps, -eps, eps])
    ys = np.array([0.3, 0.3, -0.4, -0.4])
    position = tl.stack(x, y, -1.0 + 0 * x)
    uv = getattr(tl.map, mapping)(position)
    values_u = uv[0].sample(xs, ys)
    assert values_u[0] < 0.01 and values_u[1] > 0.99  # u jumps by a whole period
    mapped = tl.map.apply(texture, uv).sample(xs, ys)
    assert_allclose(mapped[0], mapped[1], atol=1e-3)
    assert_allclose(mapped[2], mapped[3], atol=1e-3)


def test_box_mapping_takes_the_dominant_face_and_blends_at_the_seams():
    x, y = tl.coords()
    texture = tl.perlin(scale=3, seed=4)
    position = tl.stack(x, y, 0.25)
    z_face = tl.map.box(texture, position, (0.1, 0.2, 1.0), blend=0.0)
    want = tl.map.apply(texture, (x, -y)).render((8, 8))  # z faces map (x, -y)
    assert_allclose(z_face.render((8, 8)), want, atol=1e-6)
    x_face = tl.map.box(texture, position, (-1.0, 0.1, 0.3), blend=0.0)
    want_x = tl.map.apply(texture, (0.25 + 0 * x, -y)).render((8, 8))
    assert_allclose(x_face.render((8, 8)), want_x, atol=1e-6)
    # at an edge between the x and z faces the blend weighs both halves equally
    edge = tl.map.box(texture, position, (1.0, 0.0, 1.0), blend=0.3).render((8, 8))
    assert_allclose(edge, 0.5 * (want + want_x), atol=1e-6)


def _camera_rays(size, zoom=1.0):
    forward = np.subtract(_TARGET, _EYE)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, (0.0, 1.0, 0.0))
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    c = (np.arange(size) + 0.5) / size
    sx, sy = np.meshgrid(2 * c - 1, 1 - 2 * c)
    k = math.tan(_FOV / 2) * zoom
    d = forward + k * (sx[..., None] * right + sy[..., None] * up)
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def test_the_sphere_covers_exactly_the_pixels_whose_rays_hit_it():
    size = 64
    d = _camera_rays(size)
    eye = np.asarray(_EYE)
    # a ray hits the unit sphere where its distance to the centre is below 1
    along = -(d @ eye)
    closest = eye + along[..., None] * d
    hits = np.linalg.norm(closest, axis=-1) < 1.0
    colour = (0.9, 0.1, 0.1)
    lights = [tl.light.directional((0, 0, 1), intensity=1.0)]
    img = tl.preview(tl.stack(*colour), size=size, lights=lights, background=(0, 0, 1))
    blue = img[..., 2] > 0.99  # the sky
    margin = np.abs(np.linalg.norm(closest, axis=-1) - 1.0) < 0.02
    assert not (hits & blue & ~margin).any()
    redder = img[..., 0] > img[..., 2]
    assert (redder[hits & ~margin]).all()


def test_the_sphere_is_lit_by_the_model_at_its_centre():
    # the ray through the image centre meets the sphere where the normal faces the eye
    size = 65
    lights = [tl.light.directional((0, 0, 1), intensity=1.0)]
    flat = tl.material(base_color=(0.5, 0.5, 0.5), height=0.0, roughness=1.0)
    img = tl.preview(flat, size=size, lights=lights)
    d = _camera_rays(size)[size // 2, size // 2]
    eye = np.asarray(_EYE)
    b = d @ eye
    t = -b - math.sqrt(b * b - (eye @ eye - 1.0))
    n = eye + t * d
    cos_theta = max(n[2], 0.0)
    # roughness 1: alpha 1, n = 0 (a flat highlight of Ks = 0.04 * 8 / (8 pi) for N.H >= 0)
    h = (np.array([0, 0, 1.0]) - d) / np.linalg.norm(np.array([0, 0, 1.0]) - d)
    highlight = 0.04 / math.pi * (1.0 if n @ h > 0 else 0.0)
    want = 0.2 * 1.0 * 0.5 + (0.5 * cos_theta + highlight) * (cos_theta > 0)
    assert_allclose(img[size // 2, size // 2], want, rtol=2e-3)


def test_the_sphere_shadows_the_ground_away_from_the_light():
    size = 96
    lights = [tl.light.directional((-1.0, 1.0, 0.0), intensity=2.0)]
    img = tl.preview(tl.stack(0.5, 0.5, 0.5), size=size, lights=lights)
    d = _camera_rays(size)
    eye = np.asarray(_EYE)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (-1.0 - eye[1]) / d[..., 1]
    ground = eye + t[..., None] * d
    # ground points whose way to the light crosses the sphere
    towards = np.array([-1.0, 1.0, 0.0]) / math.sqrt(2)
    along = -(ground @ towards)
    closest = ground + along[..., None] * towards
    shadowed = (np.linalg.norm(closest, axis=-1) < 0.97) & (along > 0) & (d[..., 1] < 0)
    lit = (np.linalg.norm(closest, axis=-1) > 1.03) & (d[..., 1] < 0)
    along_ray = -(d @ eye)
    miss = np.linalg.norm(eye + along_ray[..., None] * d, axis=-1) > 1.02
    shadowed &= miss & (np.hypot(ground[..., 0], ground[..., 2]) < 4)
    lit &= miss & (np.hypot(ground[..., 0], ground[..., 2]) < 4)
    assert shadowed.sum() > 20 and lit.sum() > 20
    assert img[shadowed].mean() < 0.5 * img[lit].mean()


def _reference_box_hits(d, eye):
    """Slab test of every ray against the turned cube, in float64 NumPy."""
    c, s = math.cos(-_CUBE_YAW), math.sin(-_CUBE_YAW)
    turn = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    o, v = turn @ eye, d @ turn.T
    with np.errstate(divide="ignore"):
        t1, t2 = (-1 - o) / v, (1 - o) / v
    near = np.minimum(t1, t2).max(axis=-1)
    far = np.maximum(t1, t2).min(axis=-1)
    return (far >= np.maximum(near, 0)) & (far > 0), far - np.maximum(near, 0)


def _reference_cylinder_hits(d, eye):
    a = d[..., 0] ** 2 + d[..., 2] ** 2
    b = eye[0] * d[..., 0] + eye[2] * d[..., 2]
    c = eye[0] ** 2 + eye[2] ** 2 - 1
    disc = b * b - a * c
    with np.errstate(invalid="ignore"):
        t = (-b - np.sqrt(disc)) / a
    side = (disc >= 0) & (np.abs(eye[1] + t * d[..., 1]) <= 1)
    t_top = (1 - eye[1]) / d[..., 1]
    top = (t_top > 0) & ((eye[0] + t_top * d[..., 0]) ** 2 + (eye[2] + t_top * d[..., 2]) ** 2 <= 1)
    return side | top


@pytest.mark.slow  # two preview kernels to build; CI runs the slow tests too
@pytest.mark.parametrize("shape", ["cube", "cylinder"])
def test_cube_and_cylinder_cover_the_pixels_whose_rays_hit_them(shape):
    size = 64
    d = _camera_rays(size, _ZOOM[shape])
    eye = np.asarray(_EYE)
    if shape == "cube":
        hits, chord = _reference_box_hits(d, eye)
        sure_hit, sure_miss = hits & (chord > 0.05), ~hits
    else:
        hits = _reference_cylinder_hits(d, eye)
        sure_hit, sure_miss = hits, ~hits
    lights = [tl.light.directional((0.2, 0.5, 1), intensity=1.0)]
    img = tl.preview(tl.stack(0.9, 0.1, 0.1), shape, size=size, lights=lights, background=(0, 0, 1))
    red = img[..., 0] > img[..., 2]
    # leave out the pixels along the silhouette, whose centre rays graze the edges
    edge = np.zeros_like(hits)
    for axis in (0, 1):
        edge |= np.diff(hits, axis=axis, prepend=hits.take([0], axis=axis)) != 0
        edge |= np.roll(edge, 1, axis=axis)
    sky = (~edge) & sure_miss & (d[..., 1] > -0.05)  # rays that go up miss the ground too
    assert red[sure_hit & ~edge].all() and not red[sky].any()


def test_the_cube_faces_are_textured_upright():
    # a texture dark in its top half: each side face shows it dark above, bright below
    _, y = tl.coords()
    top_dark = tl.stack(*(tl.step(0.5, y),) * 3)
    size = 96
    img = tl.preview(top_dark, "cube", size=size, lights=[tl.light.directional((0, 0.3, 1))])
    d = _camera_rays(size, _ZOOM["cube"])
    eye = np.asarray(_EYE)
    hits, _ = _reference_box_hits(d, eye)
    c, s = math.cos(-_CUBE_YAW), math.sin(-_CUBE_YAW)
    turn = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    o, v = turn @ eye, d @ turn.T
    with np.errstate(divide="ignore"):
        near = np.minimum((-1 - o) / v, (1 - o) / v).max(axis=-1)
    p = o + near[..., None] * v  # the hit in the cube's frame
    side = hits & (np.abs(p[..., 1]) < 0.999)  # not the top face
    upper, lower = side & (p[..., 1] > 0.2), side & (p[..., 1] < -0.2)
    assert upper.sum() > 50 and lower.sum() > 50
    assert img[upper, 0].mean() < 0.2 * img[lower, 0].mean()  # dark above, bright below


def test_preview_refuses_bad_arguments():
    with pytest.raises(ValueError, match="shape"):
        tl.preview(tl.materials.clouds(), "teapot")
    with pytest.raises(TypeError, match="subject"):
        tl.preview(np.zeros((4, 4)))
    with pytest.raises(ValueError, match="size"):
        tl.preview(tl.materials.clouds(), size=0)


def test_an_orthographic_sphere_covers_a_disc_of_its_radius():
    size = 64
    lights = [tl.light.directional((0, 0, 1), intensity=1.0)]
    img = tl.preview(
        tl.stack(0.9, 0.1, 0.1), size=size, lights=lights, background=(0, 0, 1),
        camera="orthographic",
    )  # fmt: skip
    forward = np.subtract(_TARGET, _EYE)
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, (0.0, 1.0, 0.0))
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    width = math.tan(_FOV / 2) * math.dist(_EYE, _TARGET)
    c = (np.arange(size) + 0.5) / size
    sx, sy = np.meshgrid(2 * c - 1, 1 - 2 * c)
    origins = np.asarray(_EYE) + width * (sx[..., None] * right + sy[..., None] * up)
    along = -(origins @ forward)
    distance = np.linalg.norm(origins + along[..., None] * forward, axis=-1)
    red = img[..., 0] > img[..., 2]
    assert red[distance < 0.97].all() and not red[(distance > 1.03) & (sy > 0.2)].any()
    with pytest.raises(ValueError, match="camera"):
        tl.preview(tl.stack(0.5, 0.5, 0.5), size=8, camera="fisheye")
