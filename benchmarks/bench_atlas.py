"""Texture-atlas rectangle packing: texlib.atlas.packing against rectpack, occupancy and speed.

Four slot sets, each drawn with ``--seeds`` seeds of a fixed generator
(``numpy.random.default_rng(seed)``):

- **sprites**: 150 slots, width and height uniform in 16..256 texels;
- **glyphs**: 400 slots, 6..40 texels;
- **pot tiles**: 60 slots, sides powers of two in 32..512;
- **long thin**: 150 slots, one side 8..32 and the other 128..512, half of them standing.

Each set is packed without and with 90-degree rotation. Occupancy is the slot area over the
page area. rectpack 0.2.2 (MaxRects-BSSF, MaxRects-BAF, Skyline-BL with waste map,
Guillotine-BSSF with shorter-axis split; slots sorted by area, offline) packs into the
smallest square bin its bisection finds; texlib's ``pack_rects(heuristic="best")`` is shown
with a square page (``square=True``, like for like) and with a free page aspect (its
default). Times: one pack of the 400 glyphs into a fixed page (the square side rectpack's
MaxRects-BSSF needed) with one MaxRects heuristic, texlib's page search with one heuristic and
with ``"best"``, median of ``--repeats`` (texlib and rectpack take turns). Writes
``benchmarks/results/atlas.md``. Last, the same sets as atlases (``tl.atlas.pack``):
occupancy with gutters, and with mip-safe alignment, with the bleed check's count.

Run: ``python benchmarks/bench_atlas.py [--seeds 3] [--repeats 7] [--no-peer]`` (rectpack:
``pip install rectpack==0.2.2``; its bisections take several minutes).
"""

from __future__ import annotations

import argparse
import datetime
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import numpy as np  # noqa: E402
from timing import alternating_medians, cpu_model, median_time  # noqa: E402

import texlib  # noqa: E402
from texlib.atlas.packing import pack_page, pack_rects  # noqa: E402

SETS = ("sprites", "glyphs", "pot tiles", "long thin")
PEER_ALGOS = ("MaxRectsBssf", "MaxRectsBaf", "SkylineBlWm", "GuillotineBssfSas")
PEER_LABELS = {
    "MaxRectsBssf": "MaxRects-BSSF",
    "MaxRectsBaf": "MaxRects-BAF",
    "SkylineBlWm": "Skyline-BL-WM",
    "GuillotineBssfSas": "Guillotine-BSSF-SAS",
}

Sizes = dict[str, tuple[int, int]]


def slot_set(kind: str, seed: int) -> Sizes:
    """The named slot sizes of one set, ``(width, height)`` in texels."""
    rng = np.random.default_rng(seed)
    if kind == "sprites":
        sizes = rng.integers(16, 257, (150, 2))
    elif kind == "glyphs":
        sizes = rng.integers(6, 41, (400, 2))
    elif kind == "pot tiles":
        sizes = 2 ** rng.integers(5, 10, (60, 2))
    elif kind == "long thin":
        short, long = rng.integers(8, 33, 150), rng.integers(128, 513, 150)
        standing = rng.random(150) < 0.5
        sizes = np.stack([np.where(standing, short, long), np.where(standing, long, short)], 1)
    else:
        raise ValueError(f"unknown set {kind!r}")
    return {f"{kind[:5]}{i:03d}": (int(w), int(h)) for i, (w, h) in enumerate(sizes)}


def area(sizes: Sizes) -> int:
    return sum(w * h for w, h in sizes.values())


# ---- rectpack ----------------------------------------------------------------------------------


def peer_pack(sizes: Sizes, algo: str, side: int, rotate: bool) -> bool:
    """Whether rectpack's ``algo`` packs every slot into one ``side`` x ``side`` bin."""
    import rectpack

    packer = rectpack.newPacker(
        mode=rectpack.PackingMode.Offline,
        bin_algo=rectpack.PackingBin.BFF,
        pack_algo=getattr(rectpack, algo),
        sort_algo=rectpack.SORT_AREA,
        rotation=rotate,
    )
    packer.add_bin(side, side, count=1)
    for name, (w, h) in sizes.items():
        packer.add_rect(w, h, rid=name)
    packer.pack()
    return len(packer.rect_list()) == len(sizes)


def smallest_square(fits: Callable[[int], bool], sizes: Sizes, rotate: bool) -> int:
    """The smallest square side that ``fits``, by bisection (from the area bound up)."""
    least = max(min(s) if rotate else max(s) for s in sizes.values())
    lo = max(least, math.isqrt(area(sizes) - 1) + 1)
    hi = max(lo, math.ceil(lo / 0.93))
    while not fits(hi):
        lo, hi = hi + 1, math.ceil(hi * 1.15)
    while lo < hi:
        mid = (lo + hi) // 2
        if fits(mid):
            hi = mid
        else:
            lo = mid + 1
    return hi


# ---- measurements ------------------------------------------------------------------------------


def occupancies(seeds: int, peer: bool) -> dict[tuple[str, bool], dict[str, list[Any]]]:
    """Per (set, rotate), over the seeds: the occupancy of texlib's best (free and square
    pages) and of every rectpack algorithm, texlib's seconds and winning methods."""
    table: dict[tuple[str, bool], dict[str, list[Any]]] = {}
    for kind in SETS:
        for rotate in (False, True):
            row: dict[str, list[Any]] = {}
            for seed in range(seeds):
                sizes = slot_set(kind, seed)
                total = area(sizes)
                t0 = time.perf_counter()
                free = pack_rects(sizes, rotate=rotate)
                row.setdefault("texlib seconds", []).append(time.perf_counter() - t0)
                row.setdefault("texlib", []).append(free.occupancy)
                row.setdefault("methods", []).append(free.method)
                square = pack_rects(sizes, rotate=rotate, square=True)
                row.setdefault("texlib square", []).append(square.occupancy)
                if peer:
                    best = 0.0
                    for algo in PEER_ALGOS:

                        def fits(
                            side: int, a: str = algo, z: Sizes = sizes, r: bool = rotate
                        ) -> bool:
                            return peer_pack(z, a, side, r)

                        side = smallest_square(fits, sizes, rotate)
                        occ = total / side**2
                        row.setdefault(algo, []).append(occ)
                        best = max(best, occ)
                    row.setdefault("rectpack best", []).append(best)
                print(f"{kind}, rotate={rotate}, seed {seed}: done", file=sys.stderr, flush=True)
            table[kind, rotate] = row
    return table


def timings(repeats: int, peer: bool) -> dict[str, float]:
    """Seconds (median): fixed-page packs of 400 glyphs, texlib's page searches."""
    sizes = slot_set("glyphs", 0)
    side = math.isqrt(area(sizes) * 100 // 93)  # about 93 % full
    if peer:
        side = smallest_square(lambda s: peer_pack(sizes, "MaxRectsBssf", s, False), sizes, False)
    assert pack_page(sizes, side, side) is not None, "texlib does not fit the fixed page"
    times: dict[str, float] = {"side": side}
    groups: list[dict[str, Callable[[], object]]] = [
        {
            "texlib maxrects-bssf, fixed page": lambda: pack_page(sizes, side, side),
            "texlib maxrects-bssf, fixed page, rotate": lambda: pack_page(
                sizes, side, side, rotate=True
            ),
            "texlib skyline-bl, fixed page": lambda: pack_page(
                sizes, side, side, heuristic="skyline-bl"
            ),
        }
    ]
    if peer:
        groups.append(
            {
                "rectpack MaxRectsBssf, fixed page": lambda: peer_pack(
                    sizes, "MaxRectsBssf", side, False
                )
            }
        )
    times.update(alternating_medians(groups, repeats=repeats, block=1))
    few = max(1, repeats // 2)
    times["texlib pack_rects maxrects-bssf"] = median_time(
        lambda: pack_rects(sizes, heuristic="maxrects-bssf"), repeats=few
    )
    times["texlib pack_rects best"] = median_time(lambda: pack_rects(sizes), repeats=few)
    times["texlib pack_rects best, rotate"] = median_time(
        lambda: pack_rects(sizes, rotate=True), repeats=few
    )
    times["texlib pack_rects best, square"] = median_time(
        lambda: pack_rects(sizes, square=True), repeats=few
    )
    return times


#: the atlas settings compared: gutters only, and mip-safe for levels 0-2 and 0-4
ATLAS_SETTINGS = (
    ("padding 0", {"padding": 0}),
    ("padding 2", {"padding": 2}),
    ("mip-safe, 3 levels", {"padding": 2, "mip_levels": 2}),
    ("mip-safe, 5 levels", {"padding": 2, "mip_levels": 4}),
)


def atlas_occupancies(seed: int = 0) -> dict[str, dict[str, tuple[float, int, int]]]:
    """Per set and setting: tl.atlas.pack's occupancy (item texels over page area), the
    bleed check's contaminated texels (at the levels the setting makes safe, level 0 for
    the others) and the pages' count, for the set's sizes as items (no rotation)."""
    table: dict[str, dict[str, tuple[float, int, int]]] = {}
    for kind in SETS:
        items = {n: np.zeros((h, w), np.float32) for n, (w, h) in slot_set(kind, seed).items()}
        row = table.setdefault(kind, {})
        for label, settings in ATLAS_SETTINGS:
            atlas = texlib.atlas.pack(items, alias=False, **settings)  # type: ignore[arg-type]
            report = atlas.check_bleed()
            row[label] = (atlas.occupancy, report.contaminated, len(atlas))
    return table


# ---- report ------------------------------------------------------------------------------------


def _pct(values: list[float]) -> str:
    return f"{100 * statistics.mean(values):.1f}"


def markdown(
    table: dict, times: dict[str, float], seeds: int, peer: bool, atlases: dict | None = None
) -> str:
    machine = f"{cpu_model()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    today = datetime.date.today().isoformat()
    peers = ""
    if peer:
        import importlib.metadata

        peers = f", rectpack {importlib.metadata.version('rectpack')}"
    lines = [
        f"Rectangle packing, {machine}; texlib {texlib.__version__}{peers}; {today}.",
        "",
        f"Occupancy (slot area / page area, %), mean of {seeds} seeds. rectpack: the smallest "
        "square bin its bisection finds, slots sorted by area; texlib: `pack_rects` with "
        '`heuristic="best"`, on a square page and on a page of free aspect.',
        "",
    ]
    head = ["set", "rotation"]
    if peer:
        head += [f"rectpack {PEER_LABELS[a]}" for a in PEER_ALGOS] + ["rectpack best"]
    head += ["texlib best, square", "texlib best", "texlib best, s (one run)", "texlib winners"]
    lines += ["| " + " | ".join(head) + " |", "|---|---|" + "---:|" * (len(head) - 3) + "---|"]
    for (kind, rotate), row in table.items():
        cells = [kind, "yes" if rotate else "no"]
        if peer:
            cells += [_pct(row[a]) for a in PEER_ALGOS] + [_pct(row["rectpack best"])]
        cells += [_pct(row["texlib square"]), _pct(row["texlib"])]
        cells.append(f"{statistics.mean(row['texlib seconds']):.2f}")
        cells.append(", ".join(sorted(set(row["methods"]))))
        lines.append("| " + " | ".join(cells) + " |")
    side = int(times["side"])
    lines += [
        "",
        f"Time to pack the 400 glyphs (seed 0), median, ms; the fixed page is {side} x {side} "
        "texels"
        + (" (the smallest square rectpack's MaxRects-BSSF fits)" if peer else "")
        + (". The fixed-page packs of both libraries take turns;" if peer else ".")
        + " the page searches ran alone, minutes from the one-run seconds above (times on a "
        "shared machine drift):",
        "",
        "| what | ms |" + (" rectpack / texlib |" if peer else ""),
        "|---|---:|" + ("---:|" if peer else ""),
    ]
    ref = times.get("rectpack MaxRectsBssf, fixed page")
    for label, seconds in times.items():
        if label == "side":
            continue
        ratio = ""
        if peer:
            texlib_fixed = "fixed page" in label and label.startswith("texlib")
            ratio = f" {ref / seconds:.0f} |" if texlib_fixed and ref else " |"
        lines.append(f"| {label} | {seconds * 1e3:.1f} |{ratio}")
    if atlases:
        labels = [label for label, _ in ATLAS_SETTINGS]
        lines += [
            "",
            "Atlases with gutters (`tl.atlas.pack`, the sets' sizes as items, seed 0, no "
            "rotation): occupancy = item texels / page area (gutters and alignment count as "
            "waste), then the bleed check's contaminated texels (levels 0-2 and 0-4 for the "
            "mip-safe settings, level 0 otherwise), then pages:",
            "",
            "| set | " + " | ".join(labels) + " |",
            "|---|" + "---:|" * len(labels),
        ]
        for kind, row in atlases.items():
            cells = [f"{100 * row[k][0]:.1f}% / {row[k][1]} / {row[k][2]}" for k in labels]
            lines.append(f"| {kind} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3, help="seeds per slot set (3)")
    parser.add_argument("--repeats", type=int, default=7, help="timed repeats (7)")
    parser.add_argument("--no-peer", action="store_true", help="leave rectpack out")
    parser.add_argument("--out", type=Path, default=HERE / "results" / "atlas.md")
    args = parser.parse_args(argv)
    peer = not args.no_peer
    if peer:
        try:
            import rectpack  # noqa: F401
        except ImportError:
            print("rectpack is not installed (pip install rectpack==0.2.2)", file=sys.stderr)
            return 1
    times = timings(args.repeats, peer)
    table = occupancies(args.seeds, peer)
    text = markdown(table, times, args.seeds, peer, atlas_occupancies())
    print(text)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
