"""Texturing and lighting: normal maps by each method against a SciPy pipeline, materials,
lit previews and mesh shading, each with its error against a float64 reference.

- Normal maps of 8-octave Perlin fBm at 1024^2 (strength 0.05): texlib's exact, central and
  Sobel methods (one fused kernel each) against the SciPy pipeline a user would write
  (render the height with a 1-pixel halo, ``scipy.ndimage.sobel`` on both axes, normalise
  in NumPy), in the same run. Error: max |n - n_ref| of the unit normals, ``n_ref`` from a
  fourth-order central difference of the float64 render.
- The eight library materials, all maps at 1024^2; sphere previews at 512^2; a 48 x 24 UV
  sphere shaded at 512^2 (flat, Gouraud, Phong) with its max error against the analytic lit
  sphere.

Speeds are Msamples/s (median of repeated runs) on all cores. Writes
``benchmarks/results/texturing.md``. Run: ``python benchmarks/bench_texturing.py``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import numpy as np  # noqa: E402
from timing import cpu_model, median_time  # noqa: E402

import texlib as tl  # noqa: E402

SIDE, STRENGTH = 1024, 0.05


def _unit(n: np.ndarray) -> np.ndarray:
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def _normals_from_slopes(hx: np.ndarray, hy: np.ndarray) -> np.ndarray:
    return _unit(np.stack([-STRENGTH * hx, STRENGTH * hy, np.ones_like(hx)], axis=-1))


def _reference_normals(height: tl.Field, side: int) -> np.ndarray:
    """Unit normals from a fourth-order difference of float64 renders (0.01 pixel apart)."""
    h = 0.01 / side
    x, y = tl.coords()
    slopes = []
    for dx, dy in ((1, 0), (0, 1)):
        taps = [
            tl.graph.substitute.at_coordinates(height, x + k * dx * h, y + k * dy * h)
            for k in (-2, -1, 1, 2)
        ]
        v = [t.render((side, side), precision="float64", dtype=np.float64) for t in taps]
        slopes.append((8 * (v[2] - v[1]) - (v[3] - v[0])) / (12 * h))
    return _normals_from_slopes(*slopes)


def normal_rows(repeats: int) -> list[tuple[str, float, float]]:
    from scipy import ndimage

    height = tl.fbm(tl.perlin(scale=8, seed=1), octaves=8)
    want = _reference_normals(height, SIDE)
    rows = []
    p = 1.0 / SIDE
    for method in ("exact", "central", "sobel"):
        field = tl.normal_map(height, STRENGTH, method=method, pixel_size=p, encoded=False)
        out = np.empty((SIDE, SIDE, 3), np.float32)
        seconds = median_time(lambda f=field, o=out: f.render(o.shape[:2], out=o), repeats=repeats)
        error = float(np.abs(field.render((SIDE, SIDE)) - want).max())
        rows.append((f"texlib {method}", SIDE * SIDE / 1e6 / seconds, error))

    def scipy_pipeline() -> np.ndarray:
        padded = height.render((SIDE, SIDE), halo=1)
        hx = ndimage.sobel(padded, axis=1)[1:-1, 1:-1] / (8 * p)
        hy = ndimage.sobel(padded, axis=0)[1:-1, 1:-1] / (8 * p)
        return _normals_from_slopes(hx, hy)

    seconds = median_time(scipy_pipeline, repeats=repeats)
    error = float(np.abs(scipy_pipeline() - want).max())
    rows.append(("render + scipy.ndimage.sobel", SIDE * SIDE / 1e6 / seconds, error))
    return rows


def material_rows(repeats: int) -> list[tuple[str, float, float]]:
    rows = []
    for name, make in sorted(tl.materials.LIBRARY.items()):
        mat = make(seed=1)
        maps = median_time(lambda m=mat: m.render((SIDE, SIDE)), repeats=repeats)
        lit = median_time(lambda m=mat: tl.preview(m, size=512), repeats=repeats)
        rows.append((name, maps * 1e3, lit * 1e3))
    return rows


def mesh_rows(repeats: int) -> list[tuple[str, float, float]]:
    sys.path.insert(0, str(HERE.parent / "tests"))
    from test_mesh import LIGHTS, SHADING, sphere_mesh

    from texlib.light.mesh import Surface, light_at

    side, r = 512, 0.9
    v, t = sphere_mesh(r=r)
    c = (np.arange(side) + 0.5) / side * 2 - 1
    x, y = np.meshgrid(c, -c)
    r2 = x * x + y * y
    interior = r2 < (0.85 * r) ** 2
    points = np.stack([x, y, np.sqrt(np.maximum(r * r - r2, 0))], axis=-1)[interior]
    surface = Surface(0.1, np.full(3, 0.8), SHADING["specular"], SHADING["shininess"], "phong")
    want = light_at(points / r, points, LIGHTS, surface)
    rows = []
    for mode in ("flat", "gouraud", "phong"):

        def run(m: str = mode) -> np.ndarray:
            return tl.shade_mesh((side, side), v, t, v / r, lights=LIGHTS, mode=m, **SHADING)

        seconds = median_time(run, repeats=repeats)
        rows.append((mode, seconds * 1e3, float(np.abs(run()[interior] - want).max())))
    return rows


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args(argv)
    lines = [
        "# Texturing and lighting",
        "",
        f"CPU: {cpu_model()}, all cores (PoCL). Generated by `benchmarks/bench_texturing.py`.",
        "",
        f"## Normal maps, 8-octave Perlin fBm, {SIDE}^2",
        "",
        "| method | Msamples/s | max error of the unit normal |",
        "|---|---:|---:|",
    ]
    lines += [f"| {n} | {s:.1f} | {e:.2e} |" for n, s, e in normal_rows(args.repeats)]
    lines += [
        "",
        f"## Materials: all maps at {SIDE}^2, sphere preview at 512^2 (ms, median)",
        "",
        "| material | maps | preview |",
        "|---|---:|---:|",
    ]
    lines += [f"| {n} | {a:.1f} | {b:.1f} |" for n, a, b in material_rows(args.repeats)]
    lines += [
        "",
        "## Mesh shading: 48 x 24 UV sphere at 512^2",
        "",
        "| mode | ms (median) | max error vs the analytic sphere (inside 0.85 R) |",
        "|---|---:|---:|",
    ]
    lines += [f"| {n} | {ms:.1f} | {e:.4f} |" for n, ms, e in mesh_rows(args.repeats)]
    out = HERE / "results" / "texturing.md"
    out.write_text("\n".join(lines) + "\n")
    print(out.read_text())


if __name__ == "__main__":
    main()
