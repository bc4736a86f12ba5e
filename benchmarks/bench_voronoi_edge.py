"""The Voronoi ``edge`` output per metric: speed and error against the brute-force reference.

The minkowski edge is a one-dimensional minimisation along every bisector near a point
(kernels/voronoi/minkowski_edge.cl), far slower than the closed forms of the other metrics,
so it gets its own run at a smaller size than ``run.py``'s 2048x2048: texlib renders
SIZE x SIZE (scale 64 over the unit square, as in run.py), float32, Msamples/s = median of
``repeats`` renders after one warm-up; the error is the max |texlib - reference| over
``--points`` random points of the same texture (float64 brute force, tests/reference). No
peer library computes this distance (FastNoise's "distance2sub" is F2 - F1).

Run ``python benchmarks/bench_voronoi_edge.py [--size N] [--repeats N] [--points N]``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent / "tests")]
from reference import voronoi as vref  # noqa: E402
from timing import median_time, msamples_per_s  # noqa: E402

import texlib as tl  # noqa: E402

SCALE, SEED = 64, 1
CASES = [
    ("euclidean", 3.0),
    ("manhattan", 3.0),
    ("chebyshev", 3.0),
    ("minkowski", 1.1),
    ("minkowski", 1.5),
    ("minkowski", 3.0),
    ("minkowski", 8.0),
    ("minkowski", 30.0),
]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=512)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--points", type=int, default=1000)
    args = parser.parse_args()
    g = np.random.default_rng(0)
    xs, ys = g.uniform(0, 1, args.points), g.uniform(0, 1, args.points)
    print(f"{args.size}x{args.size}, scale {SCALE}, {args.points} reference points")
    print(f"{'metric':<10} {'exponent':>8} {'Msamples/s':>11} {'max error':>10}")
    for metric, exponent in CASES:
        field = tl.voronoi(scale=SCALE, seed=SEED, metric=metric, exponent=exponent, output="edge")
        shape = (args.size, args.size)
        seconds = median_time(lambda f=field, s=shape: f.render(s), repeats=args.repeats)
        got = field.sample(xs, ys)
        want = vref.voronoi(
            SCALE * xs, SCALE * ys, SEED, metric=metric, exponent=exponent, output="edge"
        )
        shown = f"{exponent:g}" if metric == "minkowski" else "-"
        rate = msamples_per_s(args.size * args.size, seconds)
        print(f"{metric:<10} {shown:>8} {rate:>11.3f} {np.abs(got - want).max():>10.1e}")


if __name__ == "__main__":
    main()
