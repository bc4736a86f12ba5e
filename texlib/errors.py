"""Exceptions raised by texlib.

Every error texlib raises on purpose derives from :class:`TexlibError`, so a caller can catch
them all; bad arguments are plain ``ValueError``/``TypeError`` (they name the parameter).
"""

from __future__ import annotations


class TexlibError(Exception):
    """Base class of texlib's own errors."""


class DeviceError(TexlibError):
    """No usable OpenCL device: the message lists the platforms found and how to fix it."""


class KernelBuildError(TexlibError):
    """An OpenCL program failed to build.

    Attributes
    ----------
    origin : str
        The kernel file (or ``<generated ...>`` for codegen output) that was built.
    options : tuple of str
        The build options.
    device : str
        The device name.
    log : str
        The compiler's build log.
    source_path : str or None
        Where the full, include-inlined source was saved for inspection.
    """

    def __init__(self, origin, options, device, log, source_path=None):
        self.origin = origin
        self.options = tuple(options)
        self.device = device
        self.log = log
        self.source_path = source_path
        saved = f"\nfull source saved as {source_path}" if source_path else ""
        super().__init__(
            f"OpenCL build of {origin} failed on {device!r} with options "
            f"{' '.join(self.options) or '(none)'}:\n{log}{saved}"
        )


class GraphError(TexlibError):
    """A field node broke the node protocol: what it packs differs from what it declares in
    ``arity()``, or its generated code uses another node's kernel arguments."""
