"""What texlib keeps per OpenCL context, and the :class:`Runtime` every operation runs with.

Each context gets one :class:`ContextCache`: its in-order queue, the device's facts, the
kernels of every program built for it (by source and options) and reusable scratch buffers.
The cache lives exactly as long as the context the caller passed: it is held by a weak
mapping keyed by that ``pyopencl.Context`` (or attached to the ``pyopencl.CommandQueue``
passed instead), and it references no Python context itself, so dropping a context frees it
with everything built for it. (A ``pyopencl.Program`` references its context; the cache keeps
only kernels, which do not.) :func:`clear_caches` empties every cache.

Thread safety: the maps are guarded by locks, a program is built once even when threads ask
for it together, and kernels lock their argument setting (``texlib/_runtime/launch.py``).
"""

from __future__ import annotations

import contextlib
import threading
import weakref
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TypeAlias

import numpy as np
import pyopencl as cl

from ..errors import ArgumentTypeError
from .device import DeviceFacts, apply_simulation, default_context, device_facts
from .launch import Kernel
from .memory import check_memory
from .programs import build_program, load_source

__all__ = ["ContextArg", "ContextCache", "Runtime", "clear_caches", "on_clear_caches", "runtime"]

# bytes of one scratch buffer kept per name and context; larger ones are not kept
_SCRATCH_KEEP = 256 << 20


class _Entry:
    """One program of a cache: built once, by the first thread that asks for it."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.kernels: dict[str, Kernel] | None = None


class ContextCache:
    """The kernels, scratch buffers, queue and device facts of one OpenCL context."""

    def __init__(self, context: cl.Context) -> None:
        self.facts: DeviceFacts = device_facts(context.devices[0])
        # no reference to the caller's Python context is kept (see the module docstring)
        self.queue = cl.CommandQueue(context)
        self._lock = threading.Lock()
        self._programs: dict[tuple[str, tuple[str, ...]], _Entry] = {}
        self._scratch: dict[str, cl.Buffer] = {}
        #: held by operations that use the scratch buffers, for the whole operation
        self.scratch_lock = threading.Lock()

    def program(
        self,
        source: str,
        options: tuple[str, ...],
        *,
        origin: str,
        scalar_types: Mapping[str, type],
    ) -> dict[str, Kernel]:
        """The kernels of ``source`` built with ``options``, by name (built on first use)."""
        key = (source, options)
        with self._lock:
            entry = self._programs.get(key)
            if entry is None:
                entry = self._programs[key] = _Entry()
        with entry.lock:
            if entry.kernels is None:
                try:
                    built = build_program(self.queue.context, source, options, origin=origin)
                except BaseException:
                    with self._lock:
                        if self._programs.get(key) is entry:
                            del self._programs[key]
                    raise
                entry.kernels = {k.function_name: Kernel(k, scalar_types) for k in built}
            return entry.kernels

    def built(self, source: str, options: tuple[str, ...]) -> bool:
        """Whether the program of ``source`` and ``options`` is built (its kernels cached)."""
        with self._lock:
            entry = self._programs.get((source, options))
        return entry is not None and entry.kernels is not None

    def scratch(self, name: str, nbytes: int) -> cl.Buffer:
        """A device buffer of at least ``nbytes``, reused across calls (a new buffer costs a
        page fault per 4 KiB on CPU devices); callers hold :attr:`scratch_lock`. Buffers
        above 256 MiB are not kept."""
        nbytes = max(int(nbytes), 16)
        check_memory(apply_simulation(self.facts), f"scratch buffer {name!r}", scratch=[nbytes])
        context = self.queue.context
        if nbytes > _SCRATCH_KEEP:
            return cl.Buffer(context, cl.mem_flags.READ_WRITE, nbytes)
        buf = self._scratch.get(name)
        if buf is None or buf.size < nbytes:
            if buf is not None:
                buf.release()
            buf = cl.Buffer(context, cl.mem_flags.READ_WRITE, nbytes + nbytes // 4)
            self._scratch[name] = buf
        return buf

    def clear(self) -> None:
        """Drop every kernel and scratch buffer (the queue and facts stay)."""
        with self._lock:
            self._programs.clear()
        with self.scratch_lock:
            for buf in self._scratch.values():
                buf.release()
            self._scratch.clear()

    def __len__(self) -> int:
        return len(self._programs)


@dataclass(frozen=True)
class Runtime:
    """A queue and the cache of its context: what one texlib operation runs with."""

    queue: cl.CommandQueue
    cache: ContextCache

    @property
    def context(self) -> cl.Context:
        """The queue's context (a new Python wrapper of it)."""
        return self.queue.context

    @property
    def facts(self) -> DeviceFacts:
        """The device's facts, as :func:`~texlib._runtime.device.simulate_device` shows them."""
        return apply_simulation(self.cache.facts)

    def kernels(self, file: str, **defines: int | str) -> dict[str, Kernel]:
        """The kernels of ``kernels/<file>`` built with ``-D`` ``defines``.

        ``TL_REAL_DOUBLE`` and ``TL_COORD_DOUBLE`` (0 when absent) also say what the
        ``real_t`` and ``coord_t`` parameters are (``kernels/common/types.cl``).
        """
        options = tuple(f"-D{k}={v}" for k, v in sorted(defines.items()))
        return self.program(
            load_source(file),
            options,
            origin=file,
            scalar_types=scalar_types(
                real_double=bool(defines.get("TL_REAL_DOUBLE", 0)),
                coord_double=bool(defines.get("TL_COORD_DOUBLE", 0)),
            ),
        )

    def program(
        self,
        source: str,
        options: tuple[str, ...],
        *,
        origin: str,
        scalar_types: Mapping[str, type],
    ) -> dict[str, Kernel]:
        """The kernels of ``source`` (see :meth:`ContextCache.program`)."""
        return self.cache.program(source, options, origin=origin, scalar_types=scalar_types)


#: What an operation's ``ctx`` argument may be: a context, a queue, None (the default device),
#: or, within texlib, the Runtime of the operation already running
ContextArg: TypeAlias = cl.Context | cl.CommandQueue | Runtime | None


def scalar_types(*, real_double: bool, coord_double: bool) -> dict[str, type]:
    """The NumPy types of the typedef'd scalars of ``kernels/common/types.cl``."""
    return {
        "real_t": np.float64 if real_double else np.float32,
        "coord_t": np.float64 if coord_double else np.float32,
    }


_lock = threading.Lock()
_by_context: weakref.WeakKeyDictionary[cl.Context, ContextCache] = weakref.WeakKeyDictionary()
_by_handle: weakref.WeakValueDictionary[int, ContextCache] = weakref.WeakValueDictionary()
_QUEUE_ATTRIBUTE = "_texlib_cache"


def _cache_of(context: cl.Context) -> ContextCache:
    cache = _by_context.get(context) or _by_handle.get(context.int_ptr)
    if cache is None:
        cache = ContextCache(context)
        _by_handle[context.int_ptr] = cache
    return cache


def runtime(ctx: ContextArg = None) -> Runtime:
    """The :class:`Runtime` for a user's ``ctx`` argument.

    Parameters
    ----------
    ctx : pyopencl.Context, pyopencl.CommandQueue, Runtime or None
        ``None`` is texlib's default context; a context runs on its cached in-order queue; a
        queue is used as it is.

    Raises
    ------
    TypeError
        For anything else.
    DeviceError
        If ``ctx`` is None and there is no usable device.
    """
    if isinstance(ctx, Runtime):
        return ctx
    if ctx is None:
        ctx = default_context()
    if isinstance(ctx, cl.CommandQueue):
        cache = getattr(ctx, _QUEUE_ATTRIBUTE, None)
        if cache is None:
            with _lock:
                cache = _cache_of(ctx.context)
            # the queue holds its context's cache for as long as it lives
            with contextlib.suppress(AttributeError):
                setattr(ctx, _QUEUE_ATTRIBUTE, cache)
        return Runtime(ctx, cache)
    if not isinstance(ctx, cl.Context):
        raise ArgumentTypeError(
            f"ctx must be a pyopencl.Context, a pyopencl.CommandQueue or None, "
            f"got {type(ctx).__name__}"
        )
    with _lock:
        cache = _by_context.get(ctx)
        if cache is None:
            cache = _by_context[ctx] = _cache_of(ctx)
    return Runtime(cache.queue, cache)


_clear_hooks: list[Callable[[], None]] = []


def on_clear_caches(hook: Callable[[], None]) -> Callable[[], None]:
    """Register ``hook`` to run in :func:`clear_caches` (for module-level caches)."""
    _clear_hooks.append(hook)
    return hook


on_clear_caches(load_source.cache_clear)


def clear_caches() -> None:
    """Drop every built kernel, generated source and scratch buffer texlib holds.

    The next render or filter builds its kernels again (PoCL reads them from its disk cache).
    Contexts themselves are not touched.
    """
    with _lock:
        caches = list(_by_handle.values())
    for cache in caches:
        cache.clear()
    for hook in _clear_hooks:
        hook()


def live_caches() -> int:
    """How many context caches are alive (tests check that dropped contexts free theirs)."""
    with _lock:
        return len(_by_handle)
