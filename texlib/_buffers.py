"""Host buffers: aligned NumPy outputs that CPU devices write in place.

``aligned_empty`` allocates an array whose data starts on a 128-byte boundary, so PoCL can
use it directly as the storage of a ``USE_HOST_PTR`` buffer; ``OutputBuffer`` wraps an output
array for one kernel launch: zero-copy on host-unified devices (CPUs), a device buffer and a
copy back elsewhere.
"""

from __future__ import annotations

import numpy as np
import pyopencl as cl

from ._device import context_facts

__all__ = ["OutputBuffer", "aligned_empty"]


def aligned_empty(shape, dtype, align=128, *, zeroed=False):
    """A C-contiguous array whose data starts on an ``align``-byte boundary (PoCL then uses
    it in place for a host-pointer buffer): uninitialised, or zeros when ``zeroed`` (from
    calloc, so pages a kernel never touches are never faulted in)."""
    dtype = np.dtype(dtype)
    nbytes = int(np.prod(shape)) * dtype.itemsize
    raw = (np.zeros if zeroed else np.empty)(nbytes + align, np.uint8)
    start = -raw.ctypes.data % align
    return raw[start : start + nbytes].view(dtype).reshape(shape)


class OutputBuffer:
    """A device buffer that ends up in the NumPy array ``out``.

    On host-unified devices (CPUs) the kernel writes straight into ``out`` through a
    host-pointer buffer, which a map/unmap makes coherent: no copy. Elsewhere the result is
    copied back. With ``keep_contents`` the kernels read ``out``'s current contents too (a
    canvas they update): it is copied to the device first where there is no zero-copy.
    """

    def __init__(self, queue, out, *, keep_contents=False):
        self.queue, self.out = queue, out
        mf = cl.mem_flags
        self.zero_copy = context_facts(queue.context).host_unified_memory
        access = mf.READ_WRITE if keep_contents else mf.WRITE_ONLY
        if self.zero_copy:
            self.buffer = cl.Buffer(queue.context, access | mf.USE_HOST_PTR, hostbuf=out)
        elif keep_contents:
            self.buffer = cl.Buffer(queue.context, access | mf.COPY_HOST_PTR, hostbuf=out)
        else:
            self.buffer = cl.Buffer(queue.context, access, out.nbytes)

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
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
