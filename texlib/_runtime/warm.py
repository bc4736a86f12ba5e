"""Build many programs in parallel processes, for a disk-caching OpenCL driver such as PoCL.

A program's cold build runs single-threaded in the driver's compiler (and PoCL compiles each
kernel again, per work-group shape, at its first launch). PoCL keeps both results in its disk
cache, keyed by the preprocessed source and the options, so programs built in worker processes
load in the calling process in a few tens of milliseconds. :func:`build_programs` spreads the
programs over ``jobs`` processes (the calling process takes its share in-process), then loads
the workers' programs from the cache.
"""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, cast

import pyopencl as cl

from ..errors import InvalidArgumentError
from .context import Runtime
from .launch import Kernel, LaunchArgs
from .programs import build_program

if TYPE_CHECKING:
    import numpy as np

__all__ = ["ProgramSpec", "build_programs", "device_index"]

_POCL_NAME = "Portable Computing Language"


@dataclass(frozen=True)
class ProgramSpec:
    """A program to build: its source, options, typedef'd scalar types, and the kernels to
    launch once (name and work-group shape), so that their first-launch compile is done too."""

    source: str
    options: tuple[str, ...]
    origin: str
    scalar_types: Mapping[str, type]
    launches: tuple[tuple[str, tuple[int, ...] | None], ...]


def device_index(device: cl.Device) -> tuple[int, int]:
    """``(platform, device)`` indices of ``device``, for another process to find it."""
    for p, platform in enumerate(cl.get_platforms()):
        for d, other in enumerate(platform.get_devices()):
            if other == device:
                return p, d
    raise InvalidArgumentError(f"device {device.name!r} is not among the platforms' devices")


def _dummy(kernel: Kernel, context: cl.Context) -> LaunchArgs:
    """Arguments for a launch that does no work: empty sizes, tiny buffers."""
    args: LaunchArgs = {}
    for p in kernel.params:
        if p.kind == "buffer":
            args[p.name] = cl.Buffer(context, cl.mem_flags.READ_WRITE, 64)
        elif p.kind == "local":
            args[p.name] = cl.LocalMemory(16)
        else:
            # _params gives every scalar Param its dtype
            args[p.name] = cast("np.dtype", p.dtype).type(0)
    return args


def _launch_once(queue: cl.CommandQueue, kernels: Mapping[str, Kernel], spec: ProgramSpec) -> None:
    """Launch the kernels ``spec`` names once with every size 0: they do no work, but the
    driver compiles them for the work-group shape."""
    for name, local in spec.launches:
        kernel = kernels[name]
        size = tuple(1 for _ in local) if local else (1,)
        kernel.launch(queue, size, local_size=local, **_dummy(kernel, queue.context))


def serve() -> None:
    """A worker process: read ``(platform, device, specs)`` pickled on stdin, build the specs
    on that device and launch their kernels once (filling the driver's disk cache)."""
    platform, device, specs = pickle.load(sys.stdin.buffer)
    dev = cl.get_platforms()[platform].get_devices()[device]
    queue = cl.CommandQueue(cl.Context([dev]))
    for spec in specs:
        built = build_program(queue.context, spec.source, spec.options, origin=spec.origin)
        _launch_once(queue, {k.function_name: Kernel(k, spec.scalar_types) for k in built}, spec)


def _start_worker(
    platform: int, device: int, specs: Sequence[ProgramSpec]
) -> subprocess.Popen[bytes]:
    """A worker process of this Python, importing this texlib (a subprocess, not
    multiprocessing: nothing of the caller's ``__main__`` is run again)."""
    root = str(Path(__file__).resolve().parents[2])
    # this texlib first, whatever the working directory holds
    code = (
        f"import sys; sys.path.insert(0, {root!r}); from texlib._runtime.warm import serve; serve()"
    )
    worker = subprocess.Popen(
        [sys.executable, "-c", code],
        stdin=subprocess.PIPE,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    assert worker.stdin is not None
    worker.stdin.write(pickle.dumps((platform, device, list(specs))))
    worker.stdin.close()
    return worker


def build_programs(
    rt: Runtime,
    specs: Sequence[ProgramSpec],
    *,
    jobs: int | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> int:
    """Build every program of ``specs`` for ``rt`` and put its kernels in ``rt``'s cache.

    Parameters
    ----------
    rt : Runtime
        Where the kernels go.
    specs : sequence of ProgramSpec
        Programs not yet built (duplicates are built once).
    jobs : int, optional
        Processes to use, the calling one included; default the CPU count. Only devices
        whose driver caches builds on disk (PoCL) use more than one.
    progress : callable, optional
        Called with ``(done, total)`` after each program.

    Returns
    -------
    int
        How many programs were built.
    """
    todo = list({(s.source, s.options): s for s in specs}.values())
    total = len(todo)
    jobs = max(1, min(jobs or os.cpu_count() or 1, total))
    done = 0

    def finish(spec: ProgramSpec) -> None:
        nonlocal done
        kernels = rt.program(
            spec.source, spec.options, origin=spec.origin, scalar_types=spec.scalar_types
        )
        _launch_once(rt.queue, kernels, spec)
        done += 1
        if progress:
            progress(done, total)

    disk_cache = rt.queue.device.platform.name == _POCL_NAME
    if jobs == 1 or not disk_cache:
        for spec in todo:
            finish(spec)
        return total
    shares = [todo[i::jobs] for i in range(jobs)]
    platform, device = device_index(rt.queue.device)
    workers = [(_start_worker(platform, device, share), share) for share in shares[1:]]
    for spec in shares[0]:  # this process builds its own share meanwhile
        finish(spec)
    for worker, share in workers:
        # disk-cache hits; if the worker failed, the build here reports why
        worker.wait()
        for spec in share:
            finish(spec)
    return total
