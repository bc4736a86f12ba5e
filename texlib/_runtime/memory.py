"""Memory checks before allocating, and OpenCL failures turned into texlib errors.

An allocation that cannot succeed is refused before anything is allocated, with the size
asked and the limit: a buffer beyond the device's largest allocation would otherwise fail
inside pyopencl (``INVALID_BUFFER_SIZE``), and on CPU devices a buffer beyond the free host
memory can kill the process when the device first touches it (PoCL allocates lazily and does
not survive a failed allocation). Any other OpenCL failure of a public operation is raised as
a :class:`~texlib.DeviceError` that names the operation.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, ParamSpec, TypeVar

import pyopencl as cl

from ..errors import AllocationError, DeviceError, TexlibError

if TYPE_CHECKING:
    from .device import DeviceFacts

__all__ = ["available_host_bytes", "check_memory", "opencl_operation"]

_P = ParamSpec("_P")
_R = TypeVar("_R")

_SMALLER = "use a smaller image or shape (a large field renders in parts with region=...)"


def available_host_bytes() -> int | None:
    """Bytes of host memory the kernel says can be allocated without swapping, or None."""
    try:
        with open("/proc/meminfo", encoding="ascii") as meminfo:
            for line in meminfo:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(
    facts: DeviceFacts,
    what: str,
    *,
    outputs: Sequence[int] = (),
    scratch: Sequence[int] = (),
    inputs: Sequence[int] = (),
    host: Sequence[int] = (),
) -> None:
    """Refuse an operation whose buffers cannot all be allocated.

    Parameters
    ----------
    facts : DeviceFacts
        The device the operation launches on (``Runtime.facts``, so simulations apply).
    what : str
        The operation, for the message (``"white_noise render"``).
    outputs : sequence of int
        Bytes of each new host array the device writes (a buffer over host memory).
    scratch : sequence of int
        Bytes of each buffer the device allocates itself.
    inputs : sequence of int
        Bytes of each existing host array (or part of one) the device sees as a buffer.
    host : sequence of int
        Bytes of each new host array the device sees only in parts (given in ``inputs``).

    Raises
    ------
    texlib.AllocationError
        If one buffer exceeds the device's largest allocation, all of them its global
        memory, or the new host memory (outputs, and scratch on CPU devices) the memory
        the host has free.
    """
    buffers = [int(n) for n in (*outputs, *scratch, *inputs)]
    if not buffers and not host:
        return
    largest = max(buffers, default=0)
    if largest > facts.max_alloc_bytes:
        raise AllocationError(
            f"{what} (one buffer)",
            largest,
            facts.max_alloc_bytes,
            f"that is more than {facts.name!r} allocates at once; {_SMALLER}",
        )
    if sum(buffers) > facts.global_mem_bytes:
        raise AllocationError(
            what,
            sum(buffers),
            facts.global_mem_bytes,
            f"that is more than the memory of {facts.name!r}; {_SMALLER}",
        )
    new_host = sum(int(n) for n in (*outputs, *host))
    if facts.host_unified_memory:
        new_host += sum(int(n) for n in scratch)
    free = available_host_bytes()
    if free is not None and new_host > free:
        raise AllocationError(
            what, new_host, free, f"that is more host memory than is free now; {_SMALLER}"
        )


_ALLOCATION_CODES = frozenset(
    {
        cl.status_code.MEM_OBJECT_ALLOCATION_FAILURE,
        cl.status_code.OUT_OF_RESOURCES,
        cl.status_code.OUT_OF_HOST_MEMORY,
        cl.status_code.INVALID_BUFFER_SIZE,
    }
)


def opencl_operation(name: str) -> Callable[[Callable[_P, _R]], Callable[_P, _R]]:
    """Decorate a public operation so that OpenCL and allocation failures inside it reach the
    caller as texlib errors naming ``name`` (texlib's own errors pass unchanged)."""

    def decorate(func: Callable[_P, _R]) -> Callable[_P, _R]:
        @functools.wraps(func)
        def wrapped(*args: _P.args, **kwargs: _P.kwargs) -> _R:
            try:
                return func(*args, **kwargs)
            except TexlibError:
                raise
            except cl.Error as err:
                raise _translate(name, err) from err
            except MemoryError as err:
                raise AllocationError(
                    f"{name} (host memory)", None, None, f"{err}; {_SMALLER}"
                ) from err

        return wrapped

    return decorate


def _translate(name: str, err: cl.Error) -> DeviceError:
    """The texlib error for an OpenCL error ``err`` raised inside operation ``name``."""
    code = getattr(err, "code", None)
    detail = str(err).strip() or f"error code {code}"
    if code in _ALLOCATION_CODES:
        return AllocationError(f"{name} (OpenCL: {detail})", None, None, _SMALLER)
    return DeviceError(
        f"{name} failed in OpenCL: {detail}. If the device is a GPU, its driver may have "
        "reset; `texlib info` shows the device, and TEXLIB_DEVICE picks another"
    )
