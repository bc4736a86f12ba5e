"""Host and device buffers: aligned NumPy outputs that CPU devices write in place, inputs.

``aligned_empty`` allocates an array whose data starts on a 128-byte boundary, so PoCL can
use it directly as the storage of a ``USE_HOST_PTR`` buffer; ``OutputBuffer`` wraps an output
array for one kernel launch: zero-copy on host-unified devices (CPUs), a device buffer and a
copy back elsewhere.
"""

from __future__ import annotations

from types import TracebackType
from typing import TYPE_CHECKING, Literal

import numpy as np
import pyopencl as cl

from .memory import check_memory

if TYPE_CHECKING:
    from .context import Runtime

__all__ = ["OutputBuffer", "aligned_empty", "copied_buffer", "host_buffer", "new_output"]


def aligned_empty(
    shape: tuple[int, ...], dtype: np.typing.DTypeLike, align: int = 128, *, zeroed: bool = False
) -> np.ndarray:
    """A C-contiguous array whose data starts on an ``align``-byte boundary (PoCL then uses
    it in place for a host-pointer buffer): uninitialised, or zeros when ``zeroed`` (from
    calloc, so pages a kernel never touches are never faulted in)."""
    dtype = np.dtype(dtype)
    nbytes = int(np.prod(shape)) * dtype.itemsize
    raw = (np.zeros if zeroed else np.empty)(nbytes + align, np.uint8)
    start = -raw.ctypes.data % align
    return raw[start : start + nbytes].view(dtype).reshape(shape)


def new_output(
    rt: Runtime,
    what: str,
    shape: tuple[int, ...],
    dtype: np.typing.DTypeLike,
    *,
    zeroed: bool = False,
) -> np.ndarray:
    """:func:`aligned_empty` for an operation's output, refused with an
    :class:`~texlib.AllocationError` first when the device or the host cannot hold it."""
    nbytes = int(np.prod(shape, dtype=np.int64)) * np.dtype(dtype).itemsize
    check_memory(rt.facts, what, outputs=[nbytes])
    return aligned_empty(shape, dtype, zeroed=zeroed)


def host_buffer(context: cl.Context, array: np.ndarray) -> cl.Buffer:
    """A read-only buffer over a C-contiguous array (used in place on CPU devices)."""
    return cl.Buffer(context, cl.mem_flags.READ_ONLY | cl.mem_flags.USE_HOST_PTR, hostbuf=array)


def copied_buffer(context: cl.Context, array: np.ndarray) -> cl.Buffer:
    """A read-only buffer holding a copy of ``array`` (one element if it is empty)."""
    data = np.ascontiguousarray(array) if array.size else np.zeros(1, array.dtype)
    return cl.Buffer(context, cl.mem_flags.READ_ONLY | cl.mem_flags.COPY_HOST_PTR, hostbuf=data)


class OutputBuffer:
    """A device buffer that ends up in the NumPy array ``out``.

    On host-unified devices (CPUs) the kernel writes straight into ``out`` through a
    host-pointer buffer, which a map/unmap makes coherent: no copy. Elsewhere the result is
    copied back. With ``keep_contents`` the kernels read ``out``'s current contents too (a
    canvas they update): it is copied to the device first where there is no zero-copy.
    """

    def __init__(self, rt: Runtime, out: np.ndarray, *, keep_contents: bool = False) -> None:
        self.queue, self.out = rt.queue, out
        mf = cl.mem_flags
        self.zero_copy = rt.facts.host_unified_memory
        access = mf.READ_WRITE if keep_contents else mf.WRITE_ONLY
        if self.zero_copy:
            self.buffer = cl.Buffer(rt.context, access | mf.USE_HOST_PTR, hostbuf=out)
        elif keep_contents:
            self.buffer = cl.Buffer(rt.context, access | mf.COPY_HOST_PTR, hostbuf=out)
        else:
            self.buffer = cl.Buffer(rt.context, access, out.nbytes)

    def __enter__(self) -> OutputBuffer:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> Literal[False]:
        if exc_type is None:
            if self.zero_copy:
                mapped, _ = cl.enqueue_map_buffer(
                    self.queue,
                    self.buffer,
                    cl.map_flags.READ,
                    0,
                    self.out.shape,
                    self.out.dtype,
                    is_blocking=True,
                )
                mapped.base.release(self.queue)
            else:
                cl.enqueue_copy(self.queue, self.out, self.buffer)
        self.buffer.release()
        return False
