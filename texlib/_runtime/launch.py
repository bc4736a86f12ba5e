"""Kernels that any thread may launch, with their arguments bound by name.

A kernel's argument list is declared once, in its OpenCL C signature: :class:`Kernel` reads
the names and types back from the built program (``clGetKernelArgInfo``), declares the
scalar types to pyopencl once (an undeclared scalar costs a conversion per call), and binds
each launch's keyword arguments to them. A missing, unknown or mistyped argument is an
error that names it, never a shifted argument list.

``clSetKernelArg`` on one kernel object is not thread-safe (OpenCL 1.2, appendix A.2), so
setting the arguments and enqueueing happen under the kernel's own lock; waiting for the
result does not hold it.
"""

from __future__ import annotations

import threading
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeAlias, cast

import numpy as np
import pyopencl as cl

from ..errors import ArgumentTypeError, InvalidArgumentError, TexlibError

if TYPE_CHECKING:
    from pyopencl.typing import KernelArg

__all__ = ["Kernel", "LaunchArgs", "Param"]

#: Keyword arguments of :meth:`Kernel.launch` collected in a dict, by parameter name: buffers,
#: ``LocalMemory`` and numbers, which :meth:`Kernel.bind` checks at the launch. The values are
#: ``Any`` so that the dict can be passed as ``**args``: typed ``object``, mypy would have to
#: assume that it might fill ``launch``'s own ``local_size`` and ``wait`` (it never does).
LaunchArgs: TypeAlias = dict[str, Any]

_SCALARS = {
    "char": np.int8,
    "uchar": np.uint8,
    "short": np.int16,
    "ushort": np.uint16,
    "int": np.int32,
    "uint": np.uint32,
    "long": np.int64,
    "ulong": np.uint64,
    "float": np.float32,
    "double": np.float64,
}
_ADDRESS = cl.kernel_arg_address_qualifier


@dataclass(frozen=True)
class Param:
    """One kernel parameter: its name, and ``"buffer"``, ``"local"`` or a NumPy scalar type."""

    name: str
    kind: str
    dtype: np.dtype | None = None


def _params(kernel: cl.Kernel, scalar_types: Mapping[str, type]) -> tuple[Param, ...]:
    params = []
    info = cl.kernel_arg_info
    # pyopencl types the info queries as object: NUM_ARGS is an int, the others str
    for i in range(cast(int, kernel.get_info(cl.kernel_info.NUM_ARGS))):
        name = cast(str, kernel.get_arg_info(i, info.NAME))
        type_name = cast(str, kernel.get_arg_info(i, info.TYPE_NAME)).strip()
        if type_name.endswith("*"):
            local = kernel.get_arg_info(i, info.ADDRESS_QUALIFIER) == _ADDRESS.LOCAL
            params.append(Param(name, "local" if local else "buffer"))
            continue
        scalar = _SCALARS.get(type_name) or scalar_types.get(type_name)
        if scalar is None:
            raise TexlibError(
                f"kernel {kernel.function_name}: parameter {name} has type {type_name!r}, "
                f"which texlib cannot pass (known: {', '.join([*_SCALARS, *scalar_types])})"
            )
        params.append(Param(name, "scalar", np.dtype(scalar)))
    return tuple(params)


class Kernel:
    """A built kernel: launch it with ``kernel.launch(queue, global_size, name=value, ...)``.

    Parameters
    ----------
    kernel : pyopencl.Kernel
        From a program built with ``-cl-kernel-arg-info``.
    scalar_types : mapping of str to NumPy scalar type
        What the program's typedef'd scalar parameter types (``coord_t``, ``real_t``) are.
    """

    def __init__(self, kernel: cl.Kernel, scalar_types: Mapping[str, type] = {}):
        self.name = kernel.function_name
        self.params = _params(kernel, scalar_types)
        self._kernel = kernel
        self._lock = threading.Lock()
        kernel.set_arg_types([p.dtype.type if p.dtype is not None else None for p in self.params])

    def __repr__(self) -> str:
        return f"<texlib kernel {self.name}({', '.join(p.name for p in self.params)})>"

    def bind(self, args: Mapping[str, object]) -> list[object]:
        """The positional argument list for ``args`` (one value per parameter name).

        Raises
        ------
        TypeError
            If a parameter is missing, a name is unknown, or a value has the wrong kind.
        ValueError
            If a number does not fit its parameter's type.
        """
        names = {p.name for p in self.params}
        missing = [p.name for p in self.params if p.name not in args]
        unknown = sorted(set(args) - names)
        if missing or unknown:
            raise ArgumentTypeError(
                f"kernel {self.name}: "
                + "; ".join(
                    part
                    for part in (
                        f"missing {', '.join(missing)}" if missing else "",
                        f"unknown {', '.join(unknown)}" if unknown else "",
                    )
                    if part
                )
                + f" (parameters: {', '.join(p.name for p in self.params)})"
            )
        values = []
        for p in self.params:
            value = args[p.name]
            if p.kind == "buffer":
                if not isinstance(value, cl.MemoryObjectHolder):
                    raise ArgumentTypeError(
                        f"kernel {self.name}: {p.name} must be a buffer, got {type(value).__name__}"
                    )
            elif p.kind == "local":
                if not isinstance(value, cl.LocalMemory):
                    raise ArgumentTypeError(
                        f"kernel {self.name}: {p.name} must be pyopencl.LocalMemory, got "
                        f"{type(value).__name__}"
                    )
            else:
                try:
                    with np.errstate(over="raise"):
                        # _params gives every scalar Param its dtype
                        value = cast("np.dtype", p.dtype).type(value)
                except (OverflowError, TypeError, ValueError, FloatingPointError) as err:
                    raise InvalidArgumentError(
                        f"kernel {self.name}: {p.name}={value!r} is not a {p.dtype}: {err}"
                    ) from None
            values.append(value)
        return values

    def launch(
        self,
        queue: cl.CommandQueue,
        global_size: tuple[int, ...],
        *,
        local_size: tuple[int, ...] | None = None,
        wait: bool = True,
        **args: object,
    ) -> cl.Event:
        """Enqueue the kernel over ``global_size`` work-items and (by default) wait for it.

        ``global_size`` is rounded up to a multiple of ``local_size`` when one is given
        (every kernel guards its own bounds). Returns the event.
        """
        values = self.bind(args)
        if local_size is not None:
            global_size = tuple(
                -(-g // n) * n for g, n in zip(global_size, local_size, strict=True)
            )
        global_size = tuple(int(g) for g in global_size)
        with self._lock:
            # bind() checked each value; pyopencl's KernelArg omits LocalMemory
            event = self._kernel(queue, global_size, local_size, *cast("list[KernelArg]", values))
        if wait:
            event.wait()
        return event
