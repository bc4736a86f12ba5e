"""Tiled rendering: one whole render against Dask blocks (threads, worker processes) and
streamed tiled files, for an fbm-8 material.

Reports Msamples/s (median of repeated runs) and the overhead of tiling against one whole
render of the same pixels in the same run, then the streamed writes (a tiled EXR pyramid,
no compression, so the disk is not the compressor's bottleneck) with their peak resident
memory measured in a fresh process. Writes ``benchmarks/results/tiles.md``.

Run: ``python benchmarks/bench_tiles.py [--sizes 8192,32768,65536] [--repeats 3]`` (the
65536^2 pyramid needs about 22 GiB of free disk in the temporary folder).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import textwrap
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import numpy as np  # noqa: E402
from timing import cpu_model, median_time  # noqa: E402

import texlib as tl  # noqa: E402

CHUNK = 2048


def material(seed: int = 1) -> tl.Field:
    """fbm-8 of Perlin, cut by Voronoi edges, coloured by arithmetic (one channel)."""
    x, _ = tl.coords()
    fbm = tl.fbm(tl.perlin(scale=16, seed=seed), octaves=8)
    edges = tl.smoothstep(0.0, 0.05, tl.voronoi(scale=24, seed=seed + 1, output="edge"))
    return tl.mix(0.2, 0.9, fbm * 0.5 + 0.5) * edges + 0.05 * x


def _machine() -> str:
    return f"{cpu_model()}, {os.cpu_count()} cores, Python {platform.python_version()}"


def in_memory(side: int, repeats: int) -> dict[str, float]:
    """Seconds per render of side^2: whole, Dask threads (1 and 2), 2 worker processes."""
    import dask
    import distributed

    field = material()
    shape = (side, side)
    out = np.empty(shape, np.float32)
    lazy = field.to_dask(shape, chunks=CHUNK)
    seeds = iter(range(1000, 2000))

    def fresh():
        # a graph of new keys (another seed, the same kernel): the cluster keeps the results
        # of a persisted graph, so repeating one would time nothing
        return material(seed=next(seeds)).to_dask(shape, chunks=CHUNK)

    times = {
        "whole render into a reused array": median_time(
            lambda: field.render(shape, out=out), repeats=repeats
        ),
        "whole render into a new array": median_time(lambda: field.render(shape), repeats=repeats),
    }
    for threads in (1, 2):
        with dask.config.set(scheduler="threads", num_workers=threads):
            times[f"dask, {threads} thread(s)"] = median_time(lazy.compute, repeats=repeats)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        # the blocks stay on the workers (persist) or come back to this process (compute)
        def kept():
            blocks = client.persist(fresh())
            distributed.wait(blocks)
            del blocks  # released on the workers

        times["2 worker processes, kept on workers"] = median_time(kept, repeats=repeats)
        times["2 worker processes, gathered here"] = median_time(
            lambda: client.compute(fresh()).result(), repeats=repeats
        )
    return times


_STREAM = textwrap.dedent(
    """
    import json, resource, sys, time
    sys.path.insert(0, sys.argv[4])
    from bench_tiles import material
    import texlib as tl
    side, path, how = int(sys.argv[1]), sys.argv[2], sys.argv[3]
    field = material()
    field.render((64, 64))
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    if how == "field":
        tl.io.write_tiled(path, field, shape=(side, side), tile=512, pyramid=True,
                          compression="none", progress=False)
    else:
        import distributed
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster, \\
                distributed.Client(cluster):
            lazy = field.to_dask((side, side), chunks=2048)
            t0 = time.perf_counter()
            tl.io.write_tiled(path, lazy, tile=512, pyramid=True, compression="none",
                              progress=False)
    seconds = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print(json.dumps({"seconds": seconds, "grown_mib": (peak - before) / 1024,
                      "peak_mib": peak / 1024}))
    """
)


def streamed(side: int, how: str, folder: Path) -> dict[str, float]:
    path = folder / f"stream-{side}-{how}.exr"
    done = subprocess.run(
        [sys.executable, "-c", _STREAM, str(side), str(path), how, str(HERE)],
        capture_output=True,
        text=True,
        check=True,
        timeout=3600,
    )
    result = json.loads(done.stdout.strip().splitlines()[-1])
    result["file_mib"] = path.stat().st_size / 2**20
    path.unlink()
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--sizes", default="8192,32768,65536", help="sides streamed to disk ('' for none)"
    )
    parser.add_argument("--memory-side", type=int, default=8192, help="side rendered in memory")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument(
        "--cluster-max", type=int, default=32768, help="largest side also streamed from a cluster"
    )
    parser.add_argument("--out", type=Path, default=HERE / "results" / "tiles.md")
    args = parser.parse_args(argv)
    side = args.memory_side
    lines = [
        f"Tiled rendering, {_machine()}; texlib {tl.__version__}. An fbm-8 material "
        f"(`bench_tiles.material`), float32, Dask blocks of {CHUNK}^2.",
        "",
        f"In memory, {side}^2 (median of {args.repeats}):",
        "",
        "| how | Msamples/s | time against one whole render into a new array |",
        "|---|---:|---:|",
    ]
    times = in_memory(side, args.repeats)
    base = times["whole render into a new array"]  # what compute() returns: a new array
    for how, seconds in times.items():
        lines.append(f"| {how} | {side * side / seconds / 1e6:.1f} | {seconds / base:.2f} |")
    lines += [
        "",
        "Streamed to a tiled EXR pyramid on disk (no compression; one run each, a fresh "
        "process; memory is the peak resident size, and its growth over the process before "
        "the write):",
        "",
        "| side | source | Msamples/s (level 0) | seconds | file MiB | peak MiB | grown MiB |",
        "|---:|---|---:|---:|---:|---:|---:|",
    ]
    with tempfile.TemporaryDirectory() as folder:
        for stream_side in (int(s) for s in args.sizes.split(",") if s):
            for how in ("field", "cluster") if stream_side <= args.cluster_max else ("field",):
                r = streamed(stream_side, how, Path(folder))
                rate = stream_side * stream_side / r["seconds"] / 1e6
                source = "field, 1 process" if how == "field" else "dask, 2 workers"
                cells = [
                    f"{stream_side}",
                    source,
                    f"{rate:.1f}",
                    f"{r['seconds']:.1f}",
                    f"{r['file_mib']:.0f}",
                    f"{r['peak_mib']:.0f}",
                    f"{r['grown_mib']:.0f}",
                ]
                lines.append("| " + " | ".join(cells) + " |")
                print(lines[-1], flush=True)
    text = "\n".join(lines) + "\n"
    print(text)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
