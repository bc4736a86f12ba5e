"""The OpenCL device texlib runs on, and what it can do.

Choice of the default device, in order: ``PYOPENCL_CTX`` (pyopencl's own variable), then
``TEXLIB_DEVICE`` (``"P:D"`` platform and device indices, or a case-insensitive substring of
"platform name / device name"), then PoCL (the CPU device installed from PyPI), then the first
device of the first platform. Where several PoCL builds are installed, one whose compiler knows
the host CPU comes first: a PoCL whose LLVM predates the CPU targets ``generic``, which its
compiler refuses on x86-64 (PoCL 3.0 from PyPI on AMD Zen 5, for one), so it cannot build
any kernel there.

:func:`simulate_device` makes code see another device profile (narrower vectors, no fp64, no
zero-copy outputs, ...) on the device at hand: the one supported way for tests to exercise
the code paths of devices they do not have.
"""

from __future__ import annotations

import contextlib
import contextvars
import dataclasses
import os
import threading
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, cast

import pyopencl as cl

from ..errors import ArgumentTypeError, DeviceError

__all__ = [
    "UNKNOWN_CPU_HINT",
    "DeviceFacts",
    "default_context",
    "device_facts",
    "list_devices",
    "simulate_device",
]

_POCL_NAME = "Portable Computing Language"
_FIX = (
    "Install the CPU OpenCL runtime with `pip install pocl-binary-distribution` (it is a "
    "dependency of texlib), or install your GPU vendor's OpenCL driver, then pick a device "
    "with PYOPENCL_CTX or TEXLIB_DEVICE (e.g. TEXLIB_DEVICE=0:0, or TEXLIB_DEVICE=pthread "
    "for PoCL's CPU device)."
)

UNKNOWN_CPU_HINT = (
    "PoCL's compiler does not know this CPU: its LLVM predates it, so it targets 'generic', "
    "which it refuses on x86-64 (PoCL 3.0 from PyPI on AMD Zen 5, for one). Install a newer "
    "PoCL beside it (Debian or Ubuntu: `apt install pocl-opencl-icd`); texlib then picks the "
    "PoCL that knows the CPU (its device name then carries the CPU, e.g. "
    "pthread-skylake-avx512-...). Or pick another device with TEXLIB_DEVICE (`texlib info` "
    "lists them)."
)

# LLVM triple environments (the optional fourth part of a triple), to tell them from a CPU
_TRIPLE_ENVIRONMENTS = ("gnu", "musl", "android", "eabi", "msvc", "itanium", "cygnus", "macabi")


def pocl_target_cpu(version: str) -> str | None:
    """The LLVM CPU a PoCL device compiles for, read off its version string, else None.

    PoCL ends the string with ``HSTR: <driver>-<LLVM triple>-<cpu>``, the triple
    ``<arch>-<vendor>-<os>[-<environment>]``: ``HSTR: pthread-x86_64-pc-linux-gnu-skylake-avx512``
    gives ``"skylake-avx512"``, ``HSTR: pthread-x86_64-apple-darwin19.6.0-haswell``
    ``"haswell"``.
    """
    _, marker, hstr = version.partition("HSTR:")
    parts = hstr.strip().split("-")
    if not marker or len(parts) < 5:
        return None
    cpu = parts[5:] if parts[4].startswith(_TRIPLE_ENVIRONMENTS) else parts[4:]
    return "-".join(cpu) or None


def pocl_can_compile(version: str) -> bool:
    """False for a PoCL device whose LLVM did not recognise the x86-64 host CPU."""
    return not ("x86_64" in version and pocl_target_cpu(version) == "generic")


@dataclass(frozen=True)
class DeviceFacts:
    """What texlib needs to know about a device to generate and launch its kernels.

    Attributes
    ----------
    name, platform, version : str
        Device name, platform name and OpenCL version string.
    fp64 : bool
        Whether ``double`` is supported (``cl_khr_fp64`` or a double-precision config).
    vector_width : int
        Pixels per work-item for float kernels (the preferred float vector width, one of
        1, 2, 4, 8, 16): 16 on AVX-512 PoCL, 8 on AVX2, usually 1 on GPUs.
    vector_width_double : int
        The same for ``precision="float64"`` kernels.
    host_unified_memory : bool
        True on CPU devices; texlib then lets kernels write straight into NumPy arrays.
    correctly_rounded_divide_sqrt : bool
        Whether ``-cl-fp32-correctly-rounded-divide-sqrt`` is supported (float32 mode uses it).
    grid_local_size, points_local_size : tuple of int or None
        Work-group shapes for 2D grid and 1D points kernels. PoCL compiles a kernel once
        per work-group shape, so CPU devices get one fixed shape for every render size;
        other devices let the driver choose (None). The field kernels run such a shape as
        one work-item looping over its cells, in work-groups of one
        (``kernels/field/entry.cl``).
    grid_rows : int
        Pixel rows per work-item of the grid kernel: 4 on CPU devices, 1 elsewhere. On a CPU
        the rows share their x-only work and give the out-of-order core independent
        evaluations to overlap (figures in ``docs/performance.md``).
    max_alloc_bytes, global_mem_bytes : int
        The largest single buffer and the total memory of the device, in bytes; texlib
        refuses larger operations before allocating anything.
    int64_double_detour : bool or None
        Whether field kernels split lattice positions through exact 32-bit conversions
        instead of int64 <-> double vector conversions, which x86-64 lacks below AVX-512DQ
        (``TL_SCALAR_INT64_DOUBLE``, ``kernels/common/types.cl``). None (the default): each
        kernel decides from the CPU it is compiled for. Tests set it both ways to check that
        the two paths give the same bits.
    """

    name: str
    platform: str
    version: str
    fp64: bool
    vector_width: int
    vector_width_double: int
    host_unified_memory: bool
    correctly_rounded_divide_sqrt: bool
    grid_local_size: tuple[int, int] | None
    points_local_size: tuple[int] | None
    grid_rows: int
    max_alloc_bytes: int
    global_mem_bytes: int
    int64_double_detour: bool | None = None


def list_devices() -> list[tuple[int, int, str, str]]:
    """Return ``[(platform_index, device_index, platform_name, device_name), ...]``."""
    found: list[tuple[int, int, str, str]] = []
    try:
        platforms = cl.get_platforms()
    except cl.Error:
        return found
    for p_index, platform in enumerate(platforms):
        try:
            devices = platform.get_devices()
        except cl.Error:
            continue
        for d_index, device in enumerate(devices):
            found.append((p_index, d_index, platform.name, device.name))
    return found


def no_device_error(reason: str) -> DeviceError:
    """A :class:`DeviceError` that lists the devices found and says how to fix it."""
    listed = list_devices()
    if listed:
        table = "\n".join(f"  {p}:{d}  {pn} / {dn}" for p, d, pn, dn in listed)
        found = f"OpenCL devices found:\n{table}"
    else:
        found = "No OpenCL platform was found."
    return DeviceError(f"{reason}\n{found}\n{_FIX}")


def _pick_device() -> cl.Device:
    wanted = os.environ.get("TEXLIB_DEVICE", "").strip()
    listed = list_devices()
    if not listed:
        raise no_device_error("texlib found no OpenCL device.")
    platforms = cl.get_platforms()

    def device(p: int, d: int) -> cl.Device:
        return platforms[p].get_devices()[d]

    if wanted:
        if ":" in wanted and all(part.strip().isdigit() for part in wanted.split(":", 1)):
            p, d = (int(part) for part in wanted.split(":", 1))
            if (p, d) not in {(pp, dd) for pp, dd, _, _ in listed}:
                raise no_device_error(f"TEXLIB_DEVICE={wanted!r} names no device.")
            return device(p, d)
        matches = [
            device(p, d) for p, d, pn, dn in listed if wanted.lower() in f"{pn} / {dn}".lower()
        ]
        if not matches:
            raise no_device_error(f"TEXLIB_DEVICE={wanted!r} matches no device.")
        return _first_usable(matches)  # "pthread" matches every PoCL
    pocl = [device(p, d) for p, d, pn, _ in listed if pn == _POCL_NAME]
    if pocl:
        return _first_usable(pocl)
    p, d, _, _ = listed[0]
    return device(p, d)


def _first_usable(devices: list[cl.Device]) -> cl.Device:
    """The first device that is not a PoCL unable to compile for this CPU, else the first one
    (its first build then says why it fails: UNKNOWN_CPU_HINT)."""
    for candidate in devices:
        if candidate.platform.name != _POCL_NAME or pocl_can_compile(candidate.version):
            return candidate
    return devices[0]


_lock = threading.Lock()
_default: cl.Context | None = None


def default_context() -> cl.Context:
    """Return texlib's default ``pyopencl.Context``, created on first use.

    Raises
    ------
    DeviceError
        If no OpenCL device is available, or the environment names one that does not exist.
    """
    global _default
    with _lock:
        if _default is None:
            if os.environ.get("PYOPENCL_CTX"):
                try:
                    _default = cl.create_some_context(interactive=False)
                except (cl.Error, RuntimeError, ValueError) as err:
                    raise no_device_error(
                        f"PYOPENCL_CTX={os.environ['PYOPENCL_CTX']!r}: {err}"
                    ) from err
            else:
                _default = cl.Context([_pick_device()])
        return _default


def device_facts(device: cl.Device) -> DeviceFacts:
    """Return the :class:`DeviceFacts` of a ``pyopencl.Device`` (as it is, not simulated)."""
    fp64 = "cl_khr_fp64" in device.extensions or bool(device.double_fp_config)
    rounded = cl.device_fp_config.CORRECTLY_ROUNDED_DIVIDE_SQRT
    cpu = bool(device.type & cl.device_type.CPU)
    return DeviceFacts(
        name=device.name.strip(),
        platform=device.platform.name.strip(),
        version=device.version.strip(),
        fp64=fp64,
        vector_width=_width(device.preferred_vector_width_float),
        vector_width_double=_width(device.preferred_vector_width_double) if fp64 else 1,
        host_unified_memory=bool(device.host_unified_memory),
        correctly_rounded_divide_sqrt=bool(device.single_fp_config & rounded),
        grid_local_size=(4, 4) if cpu else None,
        points_local_size=(16,) if cpu else None,
        grid_rows=4 if cpu else 1,
        max_alloc_bytes=int(device.max_mem_alloc_size),
        global_mem_bytes=int(device.global_mem_size),
    )


def _width(preferred: int) -> int:
    preferred = max(int(preferred or 1), 1)
    return max(w for w in (1, 2, 4, 8, 16) if w <= preferred)


# -- simulated profiles -------------------------------------------------------------------------

_simulated: contextvars.ContextVar[dict[str, object] | None] = contextvars.ContextVar(
    "texlib_simulated_device", default=None
)


@contextlib.contextmanager
def simulate_device(**changes: object) -> Iterator[None]:
    """Within the ``with`` block, texlib sees the device with some facts changed.

    For tests: run, on the device at hand, the code a device with another profile gets,
    e.g. ``simulate_device(vector_width=1, grid_rows=1, host_unified_memory=False,
    grid_local_size=None, points_local_size=None)`` for a GPU's layout or
    ``simulate_device(fp64=False)`` for float coordinates. Only the calling thread (or
    asyncio task) is affected; blocks nest, inner changes winning.

    Parameters
    ----------
    **changes
        Attributes of :class:`DeviceFacts` and their simulated values.

    Raises
    ------
    TypeError
        If a name is not a :class:`DeviceFacts` attribute.
    """
    fields = {f.name for f in dataclasses.fields(DeviceFacts)}
    unknown = sorted(set(changes) - fields)
    if unknown:
        raise ArgumentTypeError(
            f"simulate_device: {', '.join(unknown)} not DeviceFacts attributes "
            f"({', '.join(sorted(fields))})"
        )
    outer = _simulated.get() or {}
    token = _simulated.set({**outer, **changes})
    try:
        yield
    finally:
        _simulated.reset(token)


def apply_simulation(facts: DeviceFacts) -> DeviceFacts:
    """``facts`` with the changes of the enclosing :func:`simulate_device` blocks."""
    changes = _simulated.get()
    # simulate_device checked the names; the values are the caller's, of each field's type
    return dataclasses.replace(facts, **cast("dict[str, Any]", changes)) if changes else facts
