"""Filters and resampling against OpenCV, scipy.ndimage, scikit-image and pyvips, same run.

Workloads: gaussian sigma=3, box 5 and Sobel magnitude on 2048x2048 float32;
resize 2048 -> 1024 and 2048 -> 4096; the mip chain of a 4096x4096 float32 image. Every
library computes into a new array; Msamples/s = output pixels per second (the mip chain
counts levels 1..12), the median of ``repeats`` timed calls after a warm-up call. Each peer
library runs in blocks of its own (interleaving libraries call by call let OpenCV's spinning
thread pool steal the cores from the next library); texlib's variants (reflect and wrap) are
interleaved call by call, so that their ratio sees the same machine, and alternate with the
OpenCV row the ratios divide by in short blocks (an untimed call first), so that the ratio
sees the same machine too (this shared VM drifts up to 2x within a minute).
``max_err`` is the largest difference from the float64 reference of the same definition
(scipy.ndimage in float64 for the filters, in the row's mode; the half-pixel bilinear or
exact area formula for resampling, level 1 for the mip chain; "-" where a peer defines the
operation differently, e.g. pyvips' Gaussian radius or skimage's Sobel scaling). The ratio
column is against the workload's first OpenCV row at OpenCV's default thread count; texlib
runs on PoCL with all cores. ``wrap`` rows show texlib's speed in the mode OpenCV refuses.

Run ``python benchmarks/bench_filters.py [--repeats N]``; it prints a Markdown table.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import alternating_medians, median_time

from texlib import filters, resample

try:
    import cv2
except ImportError:  # pragma: no cover - peers are optional
    cv2 = None
try:
    import scipy.ndimage as ndi
except ImportError:  # pragma: no cover
    ndi = None
try:
    import skimage.filters
    import skimage.transform
except ImportError:  # pragma: no cover
    skimage = None
try:
    import pyvips

    pyvips.cache_set_max(0)  # no operation cache: every call recomputes
except (ImportError, OSError):  # pragma: no cover
    pyvips = None

SIDE = 2048
MIP_SIDE = 4096


def _vips(array):
    return pyvips.Image.new_from_array(np.ascontiguousarray(array))


def _vips_out(image):
    return image.numpy()  # evaluates the lazy pipeline into a new array


def _sobel_ref(x, mode):
    return np.hypot(ndi.sobel(x, 0, mode=mode), ndi.sobel(x, 1, mode=mode))


def _mip_pixels(side):
    total, n = 0, side
    while n > 1:
        n //= 2
        total += n * n
    return total


ONE_THREAD = "(1 thread)"


def _one_thread(fn):
    """``fn`` run with OpenCV limited to one thread."""

    def call():
        threads = cv2.getNumThreads()
        cv2.setNumThreads(1)
        try:
            return fn()
        finally:
            cv2.setNumThreads(threads)

    return call


def workloads():
    """``[(name, output_pixels, reference(mode) -> float64 array, {label: fn}, comparable)]``;
    ``comparable``: label prefixes of the libraries whose definition the reference is
    (labels with "wrap" are compared with the wrap-mode reference, the rest with reflect)."""
    rng = np.random.default_rng(0)
    img = rng.random((SIDE, SIDE)).astype(np.float32)
    big = rng.random((MIP_SIDE, MIP_SIDE)).astype(np.float32)
    n = SIDE * SIDE
    out = []

    gauss = {
        "texlib reflect": lambda: filters.gaussian(img, 3.0),
        "texlib wrap": lambda: filters.gaussian(img, 3.0, mode="wrap"),
    }
    box = {
        "texlib reflect": lambda: filters.box(img, 5),
        "texlib wrap": lambda: filters.box(img, 5, mode="wrap"),
    }
    sob = {
        "texlib reflect": lambda: filters.sobel(img),
        "texlib wrap": lambda: filters.sobel(img, mode="wrap"),
    }
    down = {
        "texlib antialias=False": lambda: resample.resize_bilinear(
            img, (1024, 1024), antialias=False
        ),
        "texlib antialias=True": lambda: resample.resize_bilinear(img, (1024, 1024)),
    }
    up = {"texlib": lambda: resample.resize_bilinear(img, (4096, 4096), antialias=False)}
    mips = {"texlib": lambda: resample.mipmaps(big)}
    if cv2 is not None:
        reflect = cv2.BORDER_REFLECT  # scipy's "reflect"
        gauss["cv2 GaussianBlur"] = lambda: cv2.GaussianBlur(img, (0, 0), 3.0, borderType=reflect)
        box["cv2 blur"] = lambda: cv2.blur(img, (5, 5), borderType=reflect)
        sob["cv2 Sobel x2 + magnitude"] = lambda: cv2.magnitude(
            cv2.Sobel(img, cv2.CV_32F, 0, 1, borderType=reflect),
            cv2.Sobel(img, cv2.CV_32F, 1, 0, borderType=reflect),
        )
        down["cv2 INTER_LINEAR"] = lambda: cv2.resize(img, (1024, 1024))
        down["cv2 INTER_AREA"] = lambda: cv2.resize(img, (1024, 1024), interpolation=cv2.INTER_AREA)
        up["cv2 INTER_LINEAR"] = lambda: cv2.resize(img, (4096, 4096))

        def cv2_mips():
            level, chain = big, [big]
            while max(level.shape) > 1:
                h, w = level.shape
                level = cv2.resize(
                    level, (max(w // 2, 1), max(h // 2, 1)), interpolation=cv2.INTER_AREA
                )
                chain.append(level)
            return chain

        mips["cv2 INTER_AREA chain"] = cv2_mips
        # the project's bar for filters is OpenCV on one thread: the same calls with
        # cv2.setNumThreads(1)
        for table in (gauss, box, sob, down, up, mips):
            label = next(label for label in table if label.startswith("cv2"))
            table[f"{label} {ONE_THREAD}"] = _one_thread(table[label])
    if ndi is not None:
        gauss["scipy gaussian_filter"] = lambda: ndi.gaussian_filter(img, 3.0)
        box["scipy uniform_filter"] = lambda: ndi.uniform_filter(img, 5)
        sob["scipy sobel x2 + hypot"] = lambda: np.hypot(ndi.sobel(img, 0), ndi.sobel(img, 1))
        down["scipy zoom(order=1)"] = lambda: ndi.zoom(
            img, 0.5, order=1, mode="nearest", grid_mode=True
        )
        up["scipy zoom(order=1)"] = lambda: ndi.zoom(
            img, 2.0, order=1, mode="nearest", grid_mode=True
        )
    if skimage is not None:
        gauss["skimage gaussian"] = lambda: skimage.filters.gaussian(
            img, 3.0, mode="reflect", preserve_range=True
        )
        sob["skimage sobel (scaled /4)"] = lambda: skimage.filters.sobel(img)
        down["skimage resize(order=1)"] = lambda: skimage.transform.resize(
            img, (1024, 1024), order=1, anti_aliasing=False, mode="edge"
        )
        up["skimage resize(order=1)"] = lambda: skimage.transform.resize(
            img, (4096, 4096), order=1, anti_aliasing=False, mode="edge"
        )

        def sk_mips():
            level, chain = big, [big]
            while max(level.shape) > 1:
                level = skimage.transform.downscale_local_mean(level, (2, 2))
                chain.append(level)
            return chain

        mips["skimage downscale_local_mean chain"] = sk_mips
    if pyvips is not None:
        vimg, vbig = _vips(img), _vips(big)
        # min_ampl = 0.001 (its minimum): radius ~3.7 sigma (the others: 4; its default 0.2: 1.8)
        gauss["pyvips gaussblur"] = lambda: _vips_out(
            vimg.gaussblur(3.0, min_ampl=0.001, precision="float")
        )
        mask = pyvips.Image.new_from_array([[1.0] * 5], scale=5.0)
        box["pyvips convsep"] = lambda: _vips_out(vimg.convsep(mask, precision="float"))
        sob["pyvips sobel"] = lambda: _vips_out(vimg.sobel())
        down["pyvips resize(linear)"] = lambda: _vips_out(vimg.resize(0.5, kernel="linear"))
        up["pyvips resize(linear)"] = lambda: _vips_out(vimg.resize(2.0, kernel="linear"))

        def vips_mips():
            level, chain = vbig, [big]
            while max(level.width, level.height) > 1:
                level = level.shrink(2, 2)
                chain.append(_vips_out(level))
            return chain

        mips["pyvips shrink chain"] = vips_mips

    same = ("texlib", "cv2", "scipy", "skimage")  # libraries with the reference's definition
    x = img.astype(np.float64)

    def mip_ref(mode):
        return big.astype(np.float64).reshape(2048, 2, 2048, 2).mean(axis=(1, 3))

    out += [
        ("gaussian sigma=3, 2048^2", n, lambda m: ndi.gaussian_filter(x, 3.0, mode=m), gauss, same),
        ("box 5, 2048^2", n, lambda m: ndi.uniform_filter(x, 5, mode=m), box, same),
        ("sobel magnitude, 2048^2", n, lambda m: _sobel_ref(x, m), sob, same[:3]),
        ("resize 2048->1024", 1024 * 1024, lambda m: _down_ref(img), down, same),
        ("resize 2048->4096", 4096 * 4096, lambda m: _linear_ref_up(img), up, same),
        ("mip chain 4096^2", _mip_pixels(MIP_SIDE), mip_ref, mips, same),
    ]
    return out


def _down_ref(img):
    # 2x: bilinear at half-pixel centres and the exact area average are both the 2x2 mean
    return img.astype(np.float64).reshape(1024, 2, 1024, 2).mean(axis=(1, 3))


def _linear_ref_up(img):
    # separable float64 bilinear, row pass then column pass (the formula, half-pixel centres)
    iy, fy = resample.linear_weights(SIDE, 4096)
    ix, fx = iy, fy
    h = img[:, ix[:, 0]] * (1 - fx) + img[:, ix[:, 1]] * fx
    return h[iy[:, 0]] * (1 - fy)[:, None] + h[iy[:, 1]] * fy[:, None]


def _max_err(result, want):
    if isinstance(result, list):  # a mip chain: level 1
        result = result[1]
    return float(np.abs(np.asarray(result, np.float64) - want).max())


def run(repeats=15):
    """Time every workload and library; return one dict per row.

    Keys: ``workload``, ``library``, ``msamples_s``, ``ms`` (median), ``ratio_cv2`` (speed
    relative to the workload's first cv2 row, None without one), ``max_err`` (None where
    not comparable).
    """
    rows = []
    for name, pixels, reference, fns, comparable in workloads():
        wants = {}
        errors = {}
        for label, fn in fns.items():
            result = fn()  # warm-up: builds kernels, fills caches, starts thread pools
            if ndi is not None and label.startswith(comparable):
                mode = "wrap" if "wrap" in label else "reflect"
                if mode not in wants:
                    wants[mode] = reference(mode)
                errors[label] = _max_err(result, wants[mode])
            else:
                errors[label] = None
            del result
        cv2_label = next((label for label in fns if label.startswith("cv2")), None)
        ours = {label: fn for label, fn in fns.items() if label.startswith("texlib")}
        bar = {cv2_label: fns[cv2_label]} if cv2_label else {}
        # texlib and its cv2 bar in turns; every other peer in a block of its own
        medians = alternating_medians(  # every function was warmed up above
            [ours, bar] if bar else [ours], repeats=repeats, warmup=False
        )
        for label, fn in fns.items():
            if label not in medians:
                medians[label] = median_time(fn, repeats=repeats, warmup=1)
        for label in fns:
            ratio = medians[cv2_label] / medians[label] if cv2_label else None
            rows.append(
                {
                    "workload": name,
                    "library": label,
                    "msamples_s": pixels / medians[label] / 1e6,
                    "ms": medians[label] * 1e3,
                    "ratio_cv2": ratio,
                    "max_err": errors[label],
                }
            )
    return rows


def markdown(rows):
    """The rows as a Markdown table, plus the wrap/reflect speed ratios."""
    lines = [
        "| workload | library | Msamples/s | ms | x cv2 | max err |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        ratio = "-" if r["ratio_cv2"] is None else f"{r['ratio_cv2']:.2f}"
        err = "-" if r["max_err"] is None else f"{r['max_err']:.1e}"
        lines.append(
            f"| {r['workload']} | {r['library']} | {r['msamples_s']:.0f} | {r['ms']:.2f} | "
            f"{ratio} | {err} |"
        )
    lines.append("")
    for w in dict.fromkeys(r["workload"] for r in rows):
        speeds = {r["library"]: r["msamples_s"] for r in rows if r["workload"] == w}
        if "texlib wrap" in speeds:
            ratio = speeds["texlib wrap"] / speeds["texlib reflect"]
            lines.append(f"- {w}: texlib wrap / reflect speed = {ratio:.2f}")
        single = next((v for k, v in speeds.items() if k.endswith(ONE_THREAD)), None)
        if single:
            ours = ", ".join(
                f"{k[len('texlib ') :] or 'texlib'} {v / single:.2f}"
                for k, v in speeds.items()
                if k.startswith("texlib")
            )
            lines.append(f"- {w}: x cv2 on one thread: {ours}")
    return "\n".join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args(argv)
    rows = run(args.repeats)
    threads = cv2.getNumThreads() if cv2 is not None else "-"
    print(
        f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs; "
        f"cv2 threads: {threads}; repeats: {args.repeats}\n"
    )
    print(markdown(rows))


if __name__ == "__main__":
    main()
