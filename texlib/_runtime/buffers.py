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

from ..errors import InvalidArgumentError
from .memory import check_memory

if TYPE_CHECKING:
    from .context import Runtime

__all__ = [
    "OutputBuffer",
    "aligned_empty",
    "copied_buffer",
    "host_buffer",
    "new_output",
    "row_pitch",
    "row_span",
]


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


def row_pitch(out: np.ndarray) -> int:
    """Elements of ``out``'s first axis apart, in units of one row's pixel, for an array whose
    rows are each contiguous (a C-contiguous array, or rows of a larger one: a view such as
    ``page[r0:r1, c0:c1]``).

    Raises
    ------
    InvalidArgumentError
        If a row of ``out`` is not contiguous, or its rows are not a whole number of pixels
        apart, or overlap.
    """
    if out.flags.c_contiguous or out.ndim < 2:
        return int(out.shape[1]) if out.ndim >= 2 else 0
    packed: list[int] = []  # the strides of a C-contiguous row
    step = out.itemsize
    for n in reversed(out.shape[1:]):
        packed.insert(0, step)
        step *= n
    pixel = packed[0]
    pitch, rest = divmod(out.strides[0], pixel)
    if list(out.strides[1:]) != packed or rest or pitch < out.shape[1]:
        raise InvalidArgumentError(
            "out must be C-contiguous or rows of a C-contiguous array (each row contiguous, "
            f"rows a whole number of pixels apart), got strides {out.strides}"
        )
    return int(pitch)


def row_span(out: np.ndarray) -> np.ndarray:
    """The contiguous 1-D span of memory from ``out``'s first element to its last, for
    rows of a larger array (see :func:`row_pitch`): a kernel writes the rows at their pitch."""
    row_pitch(out)
    count = (out.shape[0] - 1) * out.strides[0] // out.itemsize + out[0].size
    return np.lib.stride_tricks.as_strided(out, shape=(count,), strides=(out.itemsize,))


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
        # a view of rows in a larger array (an atlas page's rect) is handed over as the
        # contiguous span from its first to its last element: the kernel writes the rows at
        # their pitch, and the elements between them go to the device and back unchanged
        if not out.flags.c_contiguous:
            out, keep_contents = row_span(out), True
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
