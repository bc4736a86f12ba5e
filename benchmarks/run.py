"""texlib benchmarks: speed against error, and against peer libraries in the same run.

For each workload (2048x2048 float32 by default) and each precision mode it reports:
Msamples/s end to end into a new NumPy array (median of ``--repeats`` renders after a
warm-up that builds the kernel), the max and RMS error against the float64 NumPy reference
(``tests/reference``) on a 512x512 tile of the same pixel grid (a region render equals the
same pixels of the whole, bit for bit), and the same work done by the peers in
``benchmarks/peers.py`` (FastNoise2 through its prebuilt driver where present) with
``--threads-peer`` threads (default 2: texlib uses every core, so do the peers) and with 1
thread, as ratios (texlib's float32 renders and the peers take turns in short blocks, so
that a ratio sees the same machine: this VM drifts up to 2x within a minute). A write-only
kernel gives the roof, a frequency sweep times Perlin 2D and fBm-8 2D at 2 to 512 pixels
per cell against every peer that can set its frequency, and fresh processes measure the
cold and warm (PoCL cache) build latency. The header names the CPU, its vector ISA
(``/proc/cpuinfo`` flags) and the vector width texlib picked (``texlib info``).

Run ``python benchmarks/run.py`` (peers: ``bash benchmarks/setup_peers.sh`` first;
``--quick``: 512x512, 3 repeats, no build latency, Voronoi study or filter/raster sections).
It writes ``benchmarks/results/results.md`` and ``benchmarks/results/speed_vs_error.png``.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent / "tests")]

import peers  # noqa: E402
from reference import noise as ref  # noqa: E402
from reference import voronoi as vref  # noqa: E402
from timing import (  # noqa: E402
    alternating_medians,
    cpu_model,
    median_time,
    msamples_per_s,
    vector_isa,
)

import texlib as tl  # noqa: E402

MODES = ("float32", "fast", "float64")
SCALE = 10.0
SEED = 1
#: pixels per lattice cell of the frequency sweep
SWEEP_PIXELS_PER_CELL = (2, 8, 32, 128, 512)


@dataclass
class Workload:
    """A texlib field, its float64 reference on a tile, and the peers' name for it."""

    name: str
    field: tl.Field
    reference: object  # callable(shape, region) -> float64 array
    peer: str | None
    tile: int | None = None  # error tile side when the reference is too slow for --tile


def _positions(shape, region):
    x, y = ref.pixel_centres(shape, region)
    return SCALE * x, SCALE * y


def workloads():
    """The benchmark workloads (the project's list plus value-noise interpolations)."""
    x, y = tl.coords()
    z = peers.PLANE_Z / SCALE
    oct_kw = {"octaves": peers.OCTAVES, "lacunarity": peers.LACUNARITY, "gain": peers.GAIN}

    def fractal_ref(base, three_d):
        def run(shape, region):
            px, py = _positions(shape, region)
            pos = (px, py, np.full_like(px, SCALE * z)) if three_d else (px, py)
            return ref.fractal(base, pos, SEED, kind="fbm", **oct_kw)

        return run

    def plain_ref(base, three_d=False):
        def run(shape, region):
            px, py = _positions(shape, region)
            if three_d:
                return base(px, py, np.full_like(px, SCALE * z), SEED)
            return base(px, py, SEED)

        return run

    def white_ref(shape, region):
        x_, y_ = ref.pixel_centres(shape, region)
        return ref.white2(2048 * x_, 2048 * y_, SEED)

    def marble_ref(shape, region):
        x_, y_ = ref.pixel_centres(shape, region)
        n = ref.perlin2(5 * x_, 5 * y_, SEED)
        return (1 + np.sin(50 * ((x_ + n) / 2))) / 2

    def voronoi_ref(output, **kw):
        def run(shape, region):
            px, py = _positions(shape, region)
            return vref.voronoi(px, py, SEED, output=output, **kw)

        return run

    return [
        Workload(
            "perlin 2D", tl.perlin(scale=SCALE, seed=SEED), plain_ref(ref.perlin2), "perlin2d"
        ),
        Workload(
            "perlin 3D",
            tl.perlin(scale=SCALE, seed=SEED, at=(x, y, z)),
            plain_ref(ref.perlin3, True),
            "perlin3d",
        ),
        Workload(
            "fbm-8 2D",
            tl.fbm(tl.perlin(scale=SCALE, seed=SEED), **oct_kw),
            fractal_ref(ref.perlin2, False),
            "fbm2d",
        ),
        Workload(
            "fbm-8 3D",
            tl.fbm(tl.perlin(scale=SCALE, seed=SEED, at=(x, y, z)), **oct_kw),
            fractal_ref(ref.perlin3, True),
            "fbm3d",
        ),
        Workload(
            "value bilinear",
            tl.value_noise(scale=SCALE, seed=SEED),
            plain_ref(lambda a, b, s: ref.value2(a, b, s, "bilinear")),
            "value2d",
        ),
        Workload(
            "value bicubic",
            tl.value_noise(scale=SCALE, seed=SEED, interp="bicubic"),
            plain_ref(lambda a, b, s: ref.value2(a, b, s, "bicubic")),
            None,
        ),
        Workload("white", tl.white_noise(scale=2048, seed=SEED), white_ref, "white2d"),
        Workload("marble", tl.marble(seed=SEED), marble_ref, None),
        Workload(
            "voronoi F1", tl.voronoi(scale=SCALE, seed=SEED), voronoi_ref("f1"), "cellular_f1"
        ),
        Workload(
            "voronoi edge",
            tl.voronoi(scale=SCALE, seed=SEED, output="edge"),
            voronoi_ref("edge"),
            "cellular_f1",
        ),
        Workload(
            "voronoi edge manhattan",
            tl.voronoi(scale=SCALE, seed=SEED, metric="manhattan", output="edge"),
            voronoi_ref("edge", metric="manhattan"),
            None,
            tile=128,  # the reference bisects every bisector: ~1 ms a point
        ),
        Workload(
            "voronoi F1 minkowski 3",
            tl.voronoi(scale=SCALE, seed=SEED, metric="minkowski", exponent=3.0),
            voronoi_ref("f1", metric="minkowski", exponent=3.0),
            None,
        ),
    ]


def _time_render(field, shape, mode, repeats, out=None):
    return median_time(
        lambda: field.render(shape, precision=mode, out=out), repeats=repeats, warmup=1
    )


def _errors(workload, size, mode, tile):
    """Max and RMS error on the top-left tile x tile block of the size x size grid."""
    frac = tile / size
    region = (0.0, 0.0, frac, frac)
    got = workload.field.render(
        (tile, tile),
        region=region,
        precision=mode,
        dtype=np.float64 if mode == "float64" else np.float32,
    )
    want = workload.reference((tile, tile), region)
    err = np.abs(got.astype(np.float64) - want)
    return float(err.max()), float(np.sqrt((err**2).mean()))


def build_latency():
    """Cold (empty PoCL cache) and warm (second process) time to the first 64x64 render."""
    code = (
        "import time, texlib as tl\n"
        "t = time.perf_counter()\n"
        "tl.fbm(tl.perlin(scale=7, seed=3, tileable=True), octaves=5).render((64, 64))\n"
        "print(time.perf_counter() - t)\n"
    )
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "POCL_CACHE_DIR": cache}
        runs = [
            float(
                subprocess.run(
                    [sys.executable, "-c", code],
                    env=env,
                    check=True,
                    capture_output=True,
                    text=True,
                ).stdout
            )
            for _ in range(2)
        ]
    return runs[0], runs[1]


def _fastnoise2(size, enabled):
    """The FastNoise2 driver for size x size fills, or None (with a printed note)."""
    if not enabled:
        return None
    path = peers.fastnoise2_path()
    if path is None:
        print(
            f"note: FastNoise2 skipped: no driver at ${peers.FASTNOISE2_ENV} or "
            f"{peers.FASTNOISE2_DEFAULT} (from the repository root)",
            flush=True,
        )
        return None
    return peers.FastNoise2(path, size)


def _peer_threads(threads_peer):
    """The peer thread counts timed: 1 and ``threads_peer``."""
    return sorted({1, threads_peer})


def _contenders(workload, shape, scale, thread_counts, fn2):
    """{(peer, threads): fn} of every available peer computing ``workload`` at ``scale``."""
    out = {}
    for peer_name, fn in peers.available_peers().get(workload, {}).items():
        for threads in thread_counts:
            if fn.max_threads is None or threads <= fn.max_threads:
                out[peer_name, threads] = partial(
                    fn, shape, scale=scale, seed=SEED, threads=threads
                )
    if fn2 is not None:
        case = peers.fastnoise2_case(workload, scale)
        label = "FastNoise2"
        if case is None and workload == "cellular_f1":  # the driver's cellular: 64 cells only
            case, label = peers.FASTNOISE2_CASES[workload][64], "FastNoise2 (64 cells)"
        if case is not None:
            for threads in thread_counts:
                out[label, threads] = fn2.timer(case, threads)
    return out


def run(args):
    shape = (args.size, args.size)
    n = args.size * args.size
    machine = _machine()
    print(machine["header"], flush=True)
    fn2 = _fastnoise2(args.size, not args.no_peers)
    if fn2 is not None:
        machine["header"] += f"; FastNoise2 1.1.1 driver ({fn2.simd})"
        print(f"FastNoise2 driver: {peers.fastnoise2_path()} ({fn2.simd})", flush=True)
    thread_counts = _peer_threads(args.threads_peer)
    x, _ = tl.coords()
    roof_field = x * 0 + 1
    roof = _time_render(roof_field, shape, "float32", args.repeats)
    rows = []
    for w in workloads():
        if args.only and w.name not in args.only:
            continue
        entry = {"workload": w.name, "modes": {}, "peers": {}}
        # texlib's default mode and the peers take turns, so that their ratios see the same
        # machine (timing.alternating_medians)
        contenders = {}
        if w.peer and not args.no_peers:
            contenders = _contenders(w.peer, shape, SCALE, thread_counts, fn2)
        ours = {"texlib": lambda w=w: w.field.render(shape, precision=MODES[0])}
        turns = [ours] + [{key: fn} for key, fn in contenders.items()]
        if w.name == "white":
            # the roof in the same turns: the standalone figure drifts with the machine
            turns.append({"roof": lambda: roof_field.render(shape, precision=MODES[0])})
        medians = alternating_medians(turns, repeats=args.repeats)
        if "roof" in medians:
            entry["roof_in_turns"] = msamples_per_s(n, medians["roof"])
        for mode in MODES:
            if mode == MODES[0]:
                seconds = medians["texlib"]
            else:
                seconds = _time_render(w.field, shape, mode, args.repeats)
            # into a reused out= array: no allocation or first-touch page faults
            reused = np.empty(shape, np.float32)
            seconds_out = _time_render(w.field, shape, mode, args.repeats, out=reused)
            max_err, rms_err = _errors(w, args.size, mode, min(w.tile or args.tile, args.size))
            entry["modes"][mode] = {
                "msps": msamples_per_s(n, seconds),
                "msps_out": msamples_per_s(n, seconds_out),
                "max_err": max_err,
                "rms_err": rms_err,
            }
            print(
                f"{w.name:16s} {mode:8s} {msamples_per_s(n, seconds):9.1f} Ms/s  "
                f"max err {max_err:.2e}  rms {rms_err:.2e}",
                flush=True,
            )
        for peer_name, threads in contenders:
            msps = msamples_per_s(n, medians[peer_name, threads])
            entry["peers"].setdefault(peer_name, {})[str(threads)] = msps
            print(f"{'':16s} {peer_name} ({threads}t) {msps:9.1f} Ms/s", flush=True)
        rows.append(entry)
    sweep = None
    if not args.no_sweep:
        sweep = frequency_sweep(args.size, args.repeats, args.threads_peer, fn2, args.no_peers)
    if fn2 is not None:
        fn2.close()
    latency = None if args.no_build_latency else build_latency()
    wants_voronoi = not args.quick and (
        not args.only or any("voronoi" in name for name in args.only)
    )
    return {
        "size": args.size,
        "threads_peer": args.threads_peer,
        "tile": min(args.tile, args.size),
        "roof": msamples_per_s(n, roof),
        "rows": rows,
        "sweep": sweep,
        "latency": latency,
        "machine": machine,
        "voronoi": voronoi_study(shape, args.repeats) if wants_voronoi else None,
        "sections": {} if args.only or args.quick else other_sections(args.repeats),
    }


def frequency_sweep(size, repeats, threads, fn2, no_peers=False):
    """Perlin 2D and fBm-8 2D at SWEEP_PIXELS_PER_CELL pixels per cell: texlib (all cores)
    against every peer at ``threads`` threads (fewer where a peer allows fewer), taking
    turns; FastNoise2 only where one of its fixed frequencies is the sweep's."""
    shape = (size, size)
    n = size * size
    oct_kw = {"octaves": peers.OCTAVES, "lacunarity": peers.LACUNARITY, "gain": peers.GAIN}
    fields = {
        "perlin 2D": ("perlin2d", lambda s: tl.perlin(scale=s, seed=SEED)),
        "fbm-8 2D": ("fbm2d", lambda s: tl.fbm(tl.perlin(scale=s, seed=SEED), **oct_kw)),
    }
    out = []
    for name, (workload, make) in fields.items():
        for ppc in SWEEP_PIXELS_PER_CELL:
            scale = size / ppc
            field = make(scale)
            groups = [{"texlib": lambda f=field: f.render(shape)}]
            if not no_peers:
                # each peer at ``threads`` threads, or at the most it allows (FastNoise Lite: 1)
                best_threads = {}
                found = _contenders(workload, shape, scale, sorted({1, threads}), fn2)
                for peer_name, t in found:
                    best_threads[peer_name] = max(t, best_threads.get(peer_name, 0))
                for peer_name, t in best_threads.items():
                    groups.append({f"{peer_name} ({t}t)": found[peer_name, t]})
            medians = alternating_medians(groups, repeats=repeats)
            msps = {label: msamples_per_s(n, secs) for label, secs in medians.items()}
            ours = msps.pop("texlib")
            best = max(msps, key=msps.get) if msps else None
            row = {
                "workload": name,
                "pixels_per_cell": ppc,
                "cells": scale,
                "texlib": ours,
                "peers": msps,
                "fastest": best,
            }
            out.append(row)
            vs = (
                f"  fastest peer {best} {msps[best]:8.1f}  ratio {ours / msps[best]:5.2f}"
                if best
                else ""
            )
            print(f"sweep {name:9s} {ppc:4d} px/cell  texlib {ours:8.1f} Ms/s{vs}", flush=True)
    return out


def _ring2_needed(d, px, py, jitter):
    """Fraction of points whose target distance d a site of ring 2 could beat (there the 3x3
    block is not provably enough)."""
    fx, fy = px - np.floor(px), py - np.floor(py)
    m = np.minimum(np.minimum(fx, 1 - fx), np.minimum(fy, 1 - fy))
    return float((d >= 1 + m + (1 - jitter) / 2).mean())


def voronoi_study(shape, repeats):
    """How often the exact search needs more than 3x3 cells, and how often a 3x3-only search
    (what the peers do at jitter 1) is wrong, measured on texlib's own sites; and F1 speed
    by jitter."""
    g = np.random.default_rng(5)
    px, py = g.uniform(0, 1000, 400000), g.uniform(0, 1000, 400000)
    f1 = vref.voronoi(px, py, SEED, output="f1")
    out = {}
    for name in ("f1", "f2", "edge"):
        exact = vref.voronoi(px, py, SEED, output=name)
        only3 = vref.voronoi(px, py, SEED, output=name, window=1, check=False)
        if name == "f1":
            target = f1
        elif name == "f2":
            target = exact
        else:
            target = f1 + 2 * exact
        out[name] = {
            "ring2_rate": _ring2_needed(target, px, py, 1.0),
            "mismatch_3x3": float((np.abs(exact - only3) > 1e-9).mean()),
            "max_err_3x3": float(np.abs(exact - only3).max()),
        }
    n = shape[0] * shape[1]
    out["speed"] = {
        f"jitter {j:g}": msamples_per_s(
            n, _time_render(tl.voronoi(scale=SCALE, seed=SEED, jitter=j), shape, "float32", repeats)
        )
        for j in (0.0, 0.45, 1.0)
    }
    return out


def other_sections(repeats):
    """The materialising families' benchmarks (benchmarks/bench_*.py), in the same run."""
    sections = {}
    for title, module in (
        ("Filters and resampling", "bench_filters"),
        ("Raster fills", "bench_raster"),
    ):
        try:
            bench = __import__(module)
        except ImportError as err:  # a peer library missing
            print(f"skipping {module}: {err}")
            continue
        rows = bench.run(max(3, repeats))
        sections[title] = bench.markdown(rows)
        print(sections[title], flush=True)
    return sections


def _machine():
    """The machine facts every result table is labelled with."""
    from texlib._runtime.context import runtime
    from texlib._runtime.device import pocl_target_cpu

    facts = runtime().facts
    isa = vector_isa()
    target = pocl_target_cpu(facts.version)
    header = (
        f"CPU {cpu_model()}, {os.cpu_count()} cores, vector ISA {isa} (/proc/cpuinfo); "
        f"texlib vector width {facts.vector_width} float / {facts.vector_width_double} double "
        f"pixels per work-item; {facts.platform} / {facts.name} ({facts.version}"
        f"{f', kernels compiled for {target}' if target else ''}); "
        f"peers {peers._versions()}"
    )
    return {
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "isa": isa,
        "vector_width": facts.vector_width,
        "vector_width_double": facts.vector_width_double,
        "opencl": f"{facts.platform} / {facts.name} ({facts.version})",
        "header": header,
    }


def markdown(result):
    """The results as Markdown tables."""
    size = result["size"]
    tp = result.get("threads_peer", 2)
    lines = [
        f"Measured on {result['machine']['header']}.",
        "",
        f"{size}x{size} float32 renders end to end into a new "
        "NumPy array (median), error vs the float64 reference on a "
        f"{result.get('tile', 512)}x{result.get('tile', 512)} tile of the grid.",
        "",
        "| workload | mode | Msamples/s (new array) | Msamples/s (into out=) | max error "
        "| RMS error |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for row in result["rows"]:
        for mode, m in row["modes"].items():
            lines.append(
                f"| {row['workload']} | {mode} | {m['msps']:.0f} | {m['msps_out']:.0f} | "
                f"{m['max_err']:.1e} | {m['rms_err']:.1e} |"
            )
    lines += ["", f"Write-only roof (a constant field): {result['roof']:.0f} Msamples/s."]
    for row in result["rows"]:
        if "roof_in_turns" in row:
            white = row["modes"][MODES[0]]["msps"]
            lines.append(
                f"White noise taking turns with the roof: {white:.0f} against "
                f"{row['roof_in_turns']:.0f} Msamples/s ({row['roof_in_turns'] / white:.2f}x "
                "below it)."
            )
    lines.append("")
    peer_rows = [r for r in result["rows"] if r["peers"]]
    if peer_rows:
        lines += [
            "Peers in the same run, texlib on all cores (each returns a new array, like "
            "texlib's first column, except FastNoise2, which fills a reused buffer and times "
            "itself):",
            "",
            f"| workload | texlib float32 | peer | peer {tp}t Msamples/s | texlib / peer {tp}t "
            "| peer 1t Msamples/s | texlib / peer 1t |",
            "|---|---:|---|---:|---:|---:|---:|",
        ]

        def cells(ours, theirs):
            return ("-", "-") if theirs is None else (f"{theirs:.0f}", f"{ours / theirs:.2f}")

        for row in peer_rows:
            ours = row["modes"]["float32"]["msps"]
            for name, by_threads in row["peers"].items():
                many = cells(ours, by_threads.get(str(tp)))
                one = cells(ours, by_threads.get("1"))
                lines.append(
                    f"| {row['workload']} | {ours:.0f} | {name} | {many[0]} | {many[1]} | "
                    f"{one[0]} | {one[1]} |"
                )
        lines.append("")
    if result.get("sweep"):
        lines += [
            f"Frequency sweep ({size}x{size}, texlib float32 on all cores, each peer on {tp} "
            "threads or its maximum; FastNoise2 only where its fixed 10 or 64 cells across "
            "is the sweep's frequency):",
            "",
            "| workload | pixels per cell | texlib Msamples/s | fastest peer | its Msamples/s "
            "| texlib / fastest | all peers |",
            "|---|---:|---:|---|---:|---:|---|",
        ]
        for row in result["sweep"]:
            best = row["fastest"]
            others = ", ".join(f"{k} {v:.0f}" for k, v in row["peers"].items())
            if best:
                theirs = row["peers"][best]
                tail = f"{best} | {theirs:.0f} | {row['texlib'] / theirs:.2f}"
            else:
                tail = "- | - | -"
            lines.append(
                f"| {row['workload']} | {row['pixels_per_cell']} | {row['texlib']:.0f} | "
                f"{tail} | {others} |"
            )
        lines.append("")
    for title, table in result.get("sections", {}).items():
        lines += ["", f"### {title}", "", table.rstrip(), ""]
    study = result.get("voronoi")
    if study:
        lines += [
            "",
            "Voronoi at full jitter (400,000 random points): how often the exact "
            "search must look beyond 3x3 cells, and how often a 3x3-only search (what the "
            "peers do at jitter 1) is wrong, on texlib's sites:",
            "",
            "| output | needs ring 2 | 3x3-only mismatch rate | 3x3-only max error |",
            "|---|---:|---:|---:|",
        ]
        for name in ("f1", "f2", "edge"):
            row = study[name]
            lines.append(
                f"| {name} | {row['ring2_rate']:.2e} | {row['mismatch_3x3']:.2e} | "
                f"{row['max_err_3x3']:.3f} |"
            )
        speeds = ", ".join(f"{k}: {v:.0f}" for k, v in study["speed"].items())
        lines += ["", f"texlib F1 Msamples/s by jitter ({speeds}).", ""]
    if result["latency"]:
        cold, warm = result["latency"]
        lines.append(
            f"Build latency to a first 64x64 fbm render in a fresh process: cold "
            f"(empty PoCL cache) {cold * 1e3:.0f} ms, warm {warm * 1e3:.0f} ms."
        )
    return "\n".join(lines) + "\n"


def plot(result, path):
    """Speed against max error, one panel per workload."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result["rows"]
    cols = 4
    fig, axes = plt.subplots(
        -(-len(rows) // cols), cols, figsize=(14, 3.2 * -(-len(rows) // cols)), squeeze=False
    )
    for ax, row in zip(axes.flat, rows, strict=False):
        for mode, m in row["modes"].items():
            ax.scatter(max(m["max_err"], 1e-17), m["msps"], label=mode)
        for name, by_threads in row["peers"].items():
            threads = str(result.get("threads_peer", 2))
            theirs = by_threads.get(threads) or by_threads.get("1")
            if theirs is None:
                continue
            ax.axhline(theirs, ls=":", lw=1, color="grey")
            ax.annotate(name, (1e-16, theirs), fontsize=6, color="grey")
        ax.set_xscale("log")
        ax.set_xlim(1e-17, 1e-1)
        ax.set_title(row["workload"], fontsize=9)
        ax.set_xlabel("max |error| vs float64 reference", fontsize=7)
        ax.set_ylabel("Msamples/s", fontsize=7)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(rows) :]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=2048)
    parser.add_argument("--tile", type=int, default=512)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--only", nargs="*", help="workload names to run")
    parser.add_argument("--no-peers", action="store_true")
    parser.add_argument("--no-plot", action="store_true")
    parser.add_argument("--no-build-latency", action="store_true")
    parser.add_argument(
        "--threads-peer",
        type=int,
        default=2,
        help="peer threads of the headline comparison (default 2; 1 thread is also timed)",
    )
    parser.add_argument("--no-sweep", action="store_true", help="skip the frequency sweep")
    parser.add_argument(
        "--quick",
        action="store_true",
        help="512x512, 3 repeats, 64x64 error tile; no build latency, Voronoi study, "
        "filter/raster sections",
    )
    parser.add_argument(
        "--lanes",
        type=int,
        choices=(1, 2, 4, 8, 16),
        help="render with this many float lanes per work-item (and half as many double "
        "ones) instead of the device's: with POCL_KERNELLIB_NAME=avx2 on a PoCL built with "
        "CPU variants, an AVX-512 machine runs the kernels an AVX2 machine gets (--lanes 8)",
    )
    parser.add_argument("--out", default=str(HERE / "results"))
    args = parser.parse_args(argv)
    if args.quick:
        args.size, args.repeats, args.tile = 512, 3, 64
        args.no_build_latency = True
    lanes = contextlib.nullcontext()
    if args.lanes:
        from texlib._runtime.device import simulate_device

        lanes = simulate_device(
            vector_width=args.lanes, vector_width_double=max(args.lanes // 2, 1)
        )
    with lanes:
        result = run(args)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(json.dumps(result, indent=1))
    (out / "results.md").write_text(markdown(result))
    if not args.no_plot:
        plot(result, out / "speed_vs_error.png")
    print(markdown(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
