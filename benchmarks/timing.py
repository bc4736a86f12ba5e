"""Small timing helpers shared by the benchmarks."""

from __future__ import annotations

import platform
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


def alternating_medians(
    groups: list[dict[str, Callable[[], Any]]],
    *,
    repeats: int = 7,
    block: int = 3,
    warmup: bool = True,
) -> dict[str, float]:
    """Median wall time (seconds) of every function of ``groups``, measured in turns.

    The groups take turns, ``block`` timed rounds each, until every function has
    ``repeats`` timings; within a group the functions run call by call. Each turn starts
    with an untimed call of the group's first function, which absorbs whatever the previous
    group left running (OpenCV's spinning thread pool steals the cores for a while after a
    call). Taking turns lets two libraries' ratio see the same machine: this shared VM
    drifts up to 2x within a minute, so timing one library's block after the other's
    measured the same code at 0.40x and 0.81x of its peer in two runs. ``warmup``: call
    every function once first (builds, caches, thread pools), unless the caller has. A
    function with a true attribute ``self_timed`` returns its own duration in seconds
    (a peer that times itself in another process), which is used instead of the wall time.
    """
    if repeats < 1 or block < 1:
        raise ValueError("repeats and block must be >= 1")
    times: dict[str, list[float]] = {label: [] for group in groups for label in group}
    for group in groups if warmup else ():
        for fn in group.values():
            fn()
    for _ in range(-(-repeats // block)):
        for group in groups:
            next(iter(group.values()))()
            for _ in range(block):
                for label, fn in group.items():
                    t0 = time.perf_counter()
                    got = fn()
                    elapsed = time.perf_counter() - t0
                    # a self-timed function (a peer timed in its own process) returns seconds
                    times[label].append(got if getattr(fn, "self_timed", False) else elapsed)
    return {label: statistics.median(t) for label, t in times.items()}


def msamples_per_s(n_samples: int, seconds: float) -> float:
    """Throughput in millions of samples per second."""
    return n_samples / seconds / 1e6


def cpu_model() -> str:
    """The CPU's model name from ``/proc/cpuinfo`` (else what ``platform`` knows), for the
    header of every result table: figures are only comparable on one machine."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as info:
            cpu = next(
                line.split(":", 1)[1].strip() for line in info if line.startswith("model name")
            )
    except (OSError, StopIteration):
        pass
    return cpu


def cpu_flags() -> set[str]:
    """The CPU's feature flags from ``/proc/cpuinfo`` (empty where there is none)."""
    try:
        with open("/proc/cpuinfo") as info:
            return set(
                next(line for line in info if line.startswith("flags")).split(":", 1)[1].split()
            )
    except (OSError, StopIteration):
        return set()


def vector_isa(flags: set[str] | None = None) -> str:
    """The widest x86 vector ISA the CPU reports (``AVX-512``, ``AVX2``, ``AVX``, ``SSE4.2``,
    ...), from ``/proc/cpuinfo``'s flags; the machine name elsewhere."""
    flags = cpu_flags() if flags is None else flags
    for flag, name in (
        ("avx512f", "AVX-512"),
        ("avx2", "AVX2"),
        ("avx", "AVX"),
        ("sse4_2", "SSE4.2"),
        ("sse2", "SSE2"),
        ("asimd", "NEON"),
    ):
        if flag in flags:
            if name == "AVX-512":
                extras = [f for f in ("avx512vl", "avx512bw", "avx512dq") if f in flags]
                return name + (f" ({', '.join(extras)})" if extras else "")
            return name + (" + FMA" if name == "AVX2" and "fma" in flags else "")
    return platform.machine() or "?"
