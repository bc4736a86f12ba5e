"""Mesh shading: a tessellated sphere against the analytic lit sphere, shared edges, depth."""

from __future__ import annotations

import numpy as np
import pytest

import texlib as tl
from texlib.light.mesh import Surface, light_at

N = 192
R = 0.9
LIGHTS = [tl.light.directional((-0.5, 0.6, 1.0), intensity=1.0)]
SHADING = {"specular": 0.5, "shininess": 30.0}


def sphere_mesh(n_lon=48, n_lat=24, r=R):
    """A UV sphere whose seam and poles share their vertices (so no normal is split)."""
    verts = [(0.0, r, 0.0)]
    for i in range(1, n_lat):
        theta = np.pi * i / n_lat
        for j in range(n_lon):
            phi = 2 * np.pi * j / n_lon
            verts.append(
                (
                    r * np.sin(theta) * np.sin(phi),
                    r * np.cos(theta),
                    r * np.sin(theta) * np.cos(phi),
                )
            )
    verts.append((0.0, -r, 0.0))
    bottom = len(verts) - 1

    def ring(i, j):
        return 1 + (i - 1) * n_lon + j % n_lon

    tris = []
    for j in range(n_lon):
        tris.append((0, ring(1, j), ring(1, j + 1)))
        tris.append((bottom, ring(n_lat - 1, j + 1), ring(n_lat - 1, j)))
    for i in range(1, n_lat - 1):
        for j in range(n_lon):
            a, b = ring(i, j), ring(i, j + 1)
            c, d = ring(i + 1, j), ring(i + 1, j + 1)
            tris += [(a, c, b), (b, c, d)]
    return np.array(verts), np.array(tris)


def analytic():
    """The lit sphere per pixel from its exact normals, and the interior the test judges."""
    c = (np.arange(N) + 0.5) / N * 2 - 1
    x, y = np.meshgrid(c, -c)
    r2 = x * x + y * y
    z = np.sqrt(np.maximum(R * R - r2, 0))
    interior = r2 < (0.85 * R) ** 2  # away from the polygonal silhouette
    points = np.stack([x, y, z], axis=-1)[interior]
    surface = Surface(0.1, np.full(3, 0.8), SHADING["specular"], SHADING["shininess"], "phong")
    return light_at(points / R, points, LIGHTS, surface), interior


# max error inside 0.85 R against the analytic sphere (48 x 24 sphere, 192^2), measured
# flat 0.29, Gouraud 0.147 (it misses the highlight's peak between vertices), Phong 0.0056
BOUNDS = {"flat": 0.35, "gouraud": 0.2, "phong": 0.01}


def test_phong_is_closest_to_the_analytic_sphere_then_gouraud_then_flat():
    v, t = sphere_mesh()
    want, interior = analytic()
    errors = {}
    for mode in ("flat", "gouraud", "phong"):
        img = tl.shade_mesh((N, N), v, t, v / R, lights=LIGHTS, mode=mode, **SHADING)
        errors[mode] = np.abs(img[interior] - want).max()
        assert errors[mode] < BOUNDS[mode], (mode, errors[mode])
    assert errors["phong"] < errors["gouraud"] < errors["flat"]


def test_flat_shading_is_constant_per_triangle():
    v, t = sphere_mesh(12, 6)
    img = tl.shade_mesh((N, N), v, t, lights=LIGHTS, mode="flat", **SHADING)
    distinct = np.unique(img.reshape(-1, 3), axis=0)
    assert len(distinct) <= len(t) + 1  # one colour per triangle, and the background


def test_a_mesh_covers_its_square_without_gaps():
    # a 7 x 5 grid of quads over the whole canvas, at varying depths: every pixel is painted
    xs, ys = np.linspace(-1, 1, 8), np.linspace(-1, 1, 6)
    gx, gy = np.meshgrid(xs, ys)
    gz = 0.1 * np.sin(3 * gx) * np.cos(2 * gy)
    v = np.stack([gx.ravel(), gy.ravel(), gz.ravel()], axis=1)
    tris = []
    for i in range(5):
        for j in range(7):
            a = i * 8 + j
            tris += [(a, a + 1, a + 8), (a + 1, a + 9, a + 8)]
    img = tl.shade_mesh((61, 83), v, np.array(tris), lights=LIGHTS, mode="gouraud", background=-1.0)
    assert (img > -1).all()


def test_nearer_triangles_hide_farther_ones_whatever_their_order():
    square = np.array([(-1, -1), (1, -1), (1, 1), (-1, 1)], float)
    near = np.c_[square * 0.5, np.full(4, 0.5)]  # z towards the viewer: nearer
    far = np.c_[square * 0.9, np.full(4, -0.5)]
    quads = np.array([(0, 1, 2), (0, 2, 3)])
    lights = [tl.light.directional((0, 0, 1))]
    for first, second in ((near, far), (far, near)):
        v = np.vstack([first, second])
        t = np.vstack([quads, quads + 4])
        img = tl.shade_mesh(
            (40, 40), v, t, lights=lights, mode="flat", ambient=0.0, specular=0.0, diffuse=0.5
        )
        assert img[20, 20, 0] == pytest.approx(0.5, abs=1e-6)  # the near square's centre
        depth_order = tl.fill_triangles(
            (40, 40),
            (v[:, :2] + 1) * 20,
            t,
            np.r_[np.zeros(4), np.ones(4)],
            depth=-v[:, 2],
        )
        near_index = 0.0 if first is near else 1.0
        assert depth_order[20, 20] == near_index
        assert depth_order[2, 2] == 1.0 - near_index  # only the far square reaches there


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"mode": "wireframe"}, ValueError, "mode"),
        ({"extent": 0}, ValueError, "extent"),
        ({"lights": tl.light.directional()}, TypeError, "lights"),
        ({"normals": np.zeros((2, 3))}, ValueError, "normals"),
    ],
)
def test_bad_arguments_are_refused(kwargs, error, match):
    v, t = sphere_mesh(6, 4)
    args = {"lights": LIGHTS, **kwargs}
    with pytest.raises(error, match=match):
        tl.shade_mesh((16, 16), v, t, **args)


def test_fill_triangles_depth_needs_matching_arrays():
    v = np.array([(0, 0), (4, 0), (0, 4)], float)
    with pytest.raises(ValueError, match="depth"):
        tl.fill_triangles((4, 4), v, [(0, 1, 2)], [1.0, 1.0, 1.0], depth=[1.0, 2.0])
    with pytest.raises(ValueError, match="zbuffer needs depth"):
        tl.fill_triangles((4, 4), v, [(0, 1, 2)], [1.0, 1.0, 1.0], zbuffer=np.zeros((4, 4)))
