"""texlib's OpenCL runtime: devices, programs, launches, buffers and argument checks.

Nothing here is public API except what ``texlib`` re-exports (``clear_caches``); tests use
:func:`~texlib._runtime.device.simulate_device` to run other devices' code paths.
"""

from .context import Runtime, clear_caches, runtime
from .device import DeviceFacts, default_context, simulate_device

__all__ = [
    "DeviceFacts",
    "Runtime",
    "clear_caches",
    "default_context",
    "runtime",
    "simulate_device",
]
