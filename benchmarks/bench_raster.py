"""Raster benchmarks: texlib's scanline polygon fill and seed fill against scikit-image and
OpenCV, in the same run.

Workloads:

- ``star``: a 1000-vertex star (outer radius 0.48 N, inner 0.24 N, N = 4096) on 4096x4096;
- ``triangles``: 10,000 small triangles (centres uniform on the canvas, vertices within 16 px
  of them, seed 0) on 4096x4096, all in one call;
  each binary and anti-aliased (AA). texlib fills with ``rule="evenodd"`` (OpenCV's rule);
  ``cv2.fillPoly`` gets the vertices shifted by half a pixel (its pixel centres are integers)
  in 24.8 fixed point (``shift=8``), ``LINE_8`` for binary and ``LINE_AA`` for AA (OpenCV's
  AA is not area-exact: it draws a filtered anti-aliased outline over the spans);
  ``skimage.draw.polygon`` (binary only) gets
  the same half-pixel shift, one call per polygon (it has no batched form) and one repeat on
  the star (it tests every pixel against every edge: tens of seconds).
- ``maze`` and ``spiral``: seed fill of a 2048x2048 float32 image (corridors 0, walls 1; a
  binary-tree maze, seed 0, and a one-pixel spiral corridor, the worst case for flag
  propagation), 4-connected, from (1, 1), with ``skimage.segmentation.flood_fill``
  (``connectivity=1``) and ``cv2.floodFill`` (flags 4, on a copy) as peers.

Every library writes a new float32 canvas (OpenCV and skimage get a fresh ``np.zeros`` or
copy inside the timed call). Msamples/s = canvas pixels per second, median of ``repeats``
timed calls after one warm-up. ``same`` says whether a peer's output equals texlib's (seed
fills) or how many pixels differ (binary fills: the conventions differ on centres exactly
on edges; OpenCV also draws the outline).

Run ``python benchmarks/bench_raster.py [--repeats N] [--quick]`` (``--quick`` skips
skimage on the star).
"""

from __future__ import annotations

import argparse
import platform
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE)]

from timing import median_time, msamples_per_s  # noqa: E402

from texlib.raster import fill_polygon, seed_fill  # noqa: E402

POLY_SIZE = 4096
SEED_SIZE = 2048


def star(n=1000, size=POLY_SIZE):
    """The star workload: ``n`` vertices alternating between two radii, centred."""
    t = np.arange(n) * 2 * np.pi / n
    r = np.where(np.arange(n) % 2 == 0, 0.48 * size, 0.24 * size)
    return np.stack([size / 2 + r * np.cos(t), size / 2 + r * np.sin(t)], axis=1)


def small_triangles(n=10_000, size=POLY_SIZE, extent=16.0, seed=0):
    """The triangles workload, shape (n, 3, 2)."""
    rng = np.random.default_rng(seed)
    centres = rng.uniform(0, size, (n, 1, 2))
    return centres + rng.uniform(-extent, extent, (n, 3, 2))


def maze(size=SEED_SIZE, seed=0):
    """A perfect maze (binary-tree algorithm) of one-pixel corridors (0) and walls (1)."""
    rng = np.random.default_rng(seed)
    n = (size - 1) // 2
    img = np.ones((size, size), np.float32)
    img[1 : 2 * n : 2, 1 : 2 * n : 2] = 0
    east = rng.random((n, n)) < 0.5
    east[n - 1, :] = True
    east[:, n - 1] = False
    i, j = np.nonzero(east & (np.arange(n)[None, :] < n - 1))
    img[2 * i + 1, 2 * j + 2] = 0
    i, j = np.nonzero(~east & (np.arange(n)[:, None] < n - 1))
    img[2 * i + 2, 2 * j + 1] = 0
    return img


def spiral(size=SEED_SIZE):
    """A one-pixel spiral corridor (0) between walls (1), entered at (1, 1)."""
    img = np.zeros((size, size), np.float32)
    for k in range(0, size // 2, 2):
        img[k, k : size - k] = img[size - 1 - k, k : size - k] = 1
        img[k : size - k, k] = img[k : size - k, size - 1 - k] = 1
    for k in range(1, size // 2 - 2, 2):
        if k + 2 < size - 2 - k:
            img[k + 1, k] = 1
            img[k + 2, k + 1] = 0
    return img


def _row(workload, mode, library, seconds, pixels, same=""):
    return {
        "workload": workload,
        "mode": mode,
        "library": library,
        "seconds": seconds,
        "msamples_per_s": msamples_per_s(pixels, seconds),
        "same": same,
    }


def _polygon_rows(name, polys, repeats, quick):
    import cv2
    from skimage.draw import polygon as sk_polygon

    size = POLY_SIZE
    shape = (size, size)
    contours = [polys] if polys.ndim == 2 else list(polys)
    fixed = [np.round((c - 0.5) * 256).astype(np.int32) for c in contours]
    rows = []
    for mode, aa in (("binary", False), ("AA", True)):

        def tex(aa=aa):
            return fill_polygon(shape, polys, rule="evenodd", antialias=aa)

        def ocv(aa=aa):
            canvas = np.zeros(shape, np.float32)
            line = cv2.LINE_AA if aa else cv2.LINE_8
            cv2.fillPoly(canvas, fixed, 1.0, lineType=line, shift=8)
            return canvas

        ours = tex()
        rows.append(_row(name, mode, "texlib", median_time(tex, repeats=repeats), size * size))
        theirs = ocv()
        diff = int((ours != theirs).sum()) if not aa else ""
        rows.append(
            _row(
                name,
                mode,
                "cv2.fillPoly",
                median_time(ocv, repeats=repeats),
                size * size,
                f"{diff} px differ" if diff != "" else "",
            )
        )
        if aa or (quick and name == "star"):
            continue

        def ski():
            canvas = np.zeros(shape, np.float32)
            for c in contours:
                rr, cc = sk_polygon(c[:, 1] - 0.5, c[:, 0] - 0.5, shape)
                canvas[rr, cc] = 1.0
            return canvas

        slow = name == "star"
        theirs = ski() if not slow else None
        seconds = median_time(ski, repeats=1 if slow else repeats, warmup=0 if slow else 1)
        same = "" if theirs is None else f"{int((ours != theirs).sum())} px differ"
        rows.append(_row(name, mode, "skimage.draw.polygon", seconds, size * size, same))
    return rows


def _seed_rows(name, img, repeats):
    import cv2
    from skimage.segmentation import flood_fill

    seed = (1, 1)
    pixels = img.size

    def tex():
        return seed_fill(img, seed, 2.0)

    def ski():
        return flood_fill(img, seed, 2.0, connectivity=1)

    def ocv():
        canvas = img.copy()
        cv2.floodFill(canvas, None, (seed[1], seed[0]), 2.0, 0, 0, 4)
        return canvas

    ours = tex()
    rows = [_row(name, "seed fill", "texlib", median_time(tex, repeats=repeats), pixels)]
    for library, fn in (("skimage flood_fill", ski), ("cv2.floodFill", ocv)):
        same = "equal" if np.array_equal(fn(), ours) else "DIFFERS"
        rows.append(
            _row(name, "seed fill", library, median_time(fn, repeats=repeats), pixels, same)
        )
    return rows


def run(repeats=5, quick=False):
    """Run every workload; returns one dict per (workload, mode, library) with keys
    ``workload, mode, library, seconds, msamples_per_s, same`` (and ``vs_texlib``, the
    texlib speed divided by the peer's)."""
    rows = []
    rows += _polygon_rows("star", star(), repeats, quick)
    rows += _polygon_rows("triangles", small_triangles(), repeats, quick)
    rows += _seed_rows("maze", maze(), repeats)
    rows += _seed_rows("spiral", spiral(), repeats)
    ours = {(r["workload"], r["mode"]): r for r in rows if r["library"] == "texlib"}
    for r in rows:
        base = ours[(r["workload"], r["mode"])]
        r["vs_texlib"] = base["msamples_per_s"] / r["msamples_per_s"]
    return rows


def markdown(rows):
    lines = [
        "| workload | mode | library | Msamples/s | ms | texlib speed-up | output |",
        "|---|---|---|---:|---:|---:|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['workload']} | {r['mode']} | {r['library']} | {r['msamples_per_s']:.1f} "
            f"| {r['seconds'] * 1e3:.1f} | {r['vs_texlib']:.2f}x | {r['same']} |"
        )
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="skip skimage on the star")
    args = parser.parse_args(argv)
    rows = run(args.repeats, quick=args.quick)
    print(f"Machine: {platform.processor() or platform.machine()}, {platform.python_version()}")
    print(markdown(rows))


if __name__ == "__main__":
    main()
