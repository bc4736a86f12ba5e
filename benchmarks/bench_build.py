"""Build latency: cold and warm time to a graph's first render, per graph.

For each graph, in fresh processes with an empty PoCL cache (``POCL_CACHE_DIR``), it times:

- **cold**: the first 64x64 render of the graph (its program's build plus the compile of
  ``field_grid`` at the first launch), in a process where PoCL is already started (a trivial
  field was rendered first: PoCL loads its kernel library once per process, and that cost is
  reported on its own as *first build in a process*);
- **warm**: the same in a second process, with the cache the first one filled;
- **memoised**: a second render in the same process.

``--compare PATH`` times another source tree (e.g. a checkout of an older commit) the same
way in the same run, taking turns, so the before/after ratio sees the same machine. Figures
are the median (and min) of ``--repeats`` process pairs per graph. Only the public API is
used, so any texlib version can be compared. Writes ``benchmarks/results/build.md``.

Run: ``python benchmarks/bench_build.py [--compare /path/to/old/checkout]``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from timing import cpu_model  # benchmarks/ is the script's folder

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

# name: the expression of the graph (x, y = tl.coords(); np is numpy)
GRAPHS = {
    "perlin 2D": "tl.perlin(scale=10, seed=1)",
    "fbm-8 2D": "tl.fbm(tl.perlin(scale=10, seed=1), octaves=8)",
    "fbm-8 3D": "tl.fbm(tl.perlin(scale=10, seed=1, at=(x, y, 0.5)), octaves=8)",
    "voronoi F1": "tl.voronoi(scale=10, seed=1)",
    "marble": "tl.marble(seed=7)",
    "material (fbm + voronoi edge + arithmetic)": (
        "tl.mix(0.2, 0.9, tl.fbm(tl.perlin(scale=4, seed=1), octaves=6))"
        " * tl.smoothstep(0.0, 0.1, tl.voronoi(scale=8, output='edge')) + 0.1 * x"
    ),
    "stone (3 channels, warped fbm, cells)": (
        "tl.stack(*(tl.fbm(tl.value_noise(scale=6, seed=k, at=(x + 0.1 * tl.perlin(scale=3),"
        " y)), octaves=5) * 0.5 + 0.5 * tl.voronoi(scale=5, output='f2-f1') for k in range(3)))"
    ),
}

_CHILD = """
import json, sys, time
t0 = time.perf_counter()
import numpy as np
import texlib as tl
t1 = time.perf_counter()
x, y = tl.coords()
(x + 0.5).render((8, 8))
t2 = time.perf_counter()
graph = {expr}
graph.render((64, 64))
t3 = time.perf_counter()
graph.render((64, 64))
t4 = time.perf_counter()
times = {{"import": t1 - t0, "first": t2 - t1, "graph": t3 - t2, "again": t4 - t3}}
print(json.dumps({{**times, "file": tl.__file__}}))
"""


def _run(tree: Path, expr: str, cache: str) -> dict[str, float]:
    env = dict(os.environ, POCL_CACHE_DIR=cache)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(tree), env.get("PYTHONPATH")) if p)
    out = subprocess.run(
        [sys.executable, "-c", _CHILD.format(expr=expr)],
        env=env,
        cwd=cache,  # not a directory holding a texlib: PYTHONPATH's tree is imported
        capture_output=True,
        text=True,
        check=True,
    )
    result = json.loads(out.stdout.strip().splitlines()[-1])
    if not Path(result.pop("file")).resolve().is_relative_to(tree):
        raise RuntimeError(f"the child imported another texlib than {tree}")
    return result


def measure(trees: dict[str, Path], repeats: int) -> dict:
    """``{tree: {graph: {"cold": [...], "warm": [...], "again": [...]}, "first": [...]}}``."""
    results: dict = {label: {"first": [], "import": []} for label in trees}
    for name, expr in GRAPHS.items():
        for _ in range(repeats):
            for label, tree in trees.items():  # taking turns: the same machine for both
                with tempfile.TemporaryDirectory(prefix="texlib-bench-cache-") as cache:
                    cold = _run(tree, expr, cache)
                    warm = _run(tree, expr, cache)
                r = results[label].setdefault(name, {"cold": [], "warm": [], "again": []})
                r["cold"].append(cold["graph"])
                r["warm"].append(warm["graph"])
                r["again"].append(cold["again"])
                results[label]["first"].append(cold["first"])
                results[label]["import"].append(warm["import"])
            print(f"{name}: done", file=sys.stderr, flush=True)
    return results


def _ms(values: list[float]) -> str:
    return f"{statistics.median(values) * 1e3:.0f} ({min(values) * 1e3:.0f})"


def markdown(results: dict, machine: str) -> str:
    labels = list(results)
    head = ["graph"] + [f"{label}: cold" for label in labels] + [f"{labels[0]}: warm"]
    head += [f"{labels[0]}: memoised"]
    if len(labels) > 1:
        head.append(f"cold {labels[0]} / {labels[1]}")
    lines = [
        f"Build latency, {machine}. Median (min) of the process pairs, in ms: time to the",
        "first 64x64 render of a graph from an empty PoCL cache (cold), from the cache the",
        "cold process filled (warm), and a second render in the same process (memoised).",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" + "---:|" * (len(head) - 1),
    ]
    for name in GRAPHS:
        row = [name] + [_ms(results[label][name]["cold"]) for label in labels]
        row += [_ms(results[labels[0]][name]["warm"]), _ms(results[labels[0]][name]["again"])]
        if len(labels) > 1:
            a, b = (statistics.median(results[label][name]["cold"]) for label in labels[:2])
            row.append(f"{a / b:.2f}")
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    for label in labels:
        lines.append(
            f"- {label}: `import texlib` {_ms(results[label]['import'])} ms; first build in a "
            f"process (PoCL loads its kernel library, then a trivial field) "
            f"{_ms(results[label]['first'])} ms."
        )
    return "\n".join(lines) + "\n"


def _machine() -> str:
    return f"{cpu_model()}, {os.cpu_count()} cores, Python {platform.python_version()}"


def _tree_label(tree: Path) -> str:
    """A tree's commit (with ``+`` when its work tree differs), else its folder name."""
    try:
        head = subprocess.run(
            ["git", "-C", str(tree), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(tree), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return tree.resolve().name
    return head + ("+" if dirty else "")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3, help="process pairs per graph (3)")
    parser.add_argument("--compare", type=Path, help="another texlib source tree to time too")
    parser.add_argument("--out", type=Path, default=HERE / "results" / "build.md")
    args = parser.parse_args(argv)
    trees = {_tree_label(ROOT): ROOT}
    if args.compare:
        trees[_tree_label(args.compare)] = args.compare.resolve()
    results = measure(trees, args.repeats)
    text = markdown(results, _machine())
    print(text)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    (args.out.with_suffix(".json")).write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
