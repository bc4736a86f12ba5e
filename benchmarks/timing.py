"""Small timing helpers shared by the benchmarks."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any


def median_time(fn: Callable[[], Any], *, repeats: int = 7, warmup: int = 1) -> float:
    """Return the median wall time of ``fn()`` in seconds (``time.perf_counter``).

    ``fn`` is called ``warmup`` times untimed (JIT, caches, thread pools), then
    ``repeats`` times timed one call at a time.
    """
    if repeats < 1:
        raise ValueError("repeats must be >= 1")
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def msamples_per_s(n_samples: int, seconds: float) -> float:
    """Throughput in millions of samples per second."""
    return n_samples / seconds / 1e6
