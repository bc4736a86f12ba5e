"""Exceptions raised by texlib.

Every error texlib raises on purpose derives from :class:`TexlibError`, so a caller can catch
them all, and is also the built-in exception a Python user expects, so ``except ValueError``
keeps working:

======================  ====================  ==============================================
texlib error            also a                raised for
======================  ====================  ==============================================
InvalidArgumentError    ValueError            a value out of range (the message names the
                                              parameter and the allowed range)
ArgumentTypeError       TypeError             an argument of the wrong type
FileError               OSError               a file that cannot be read or written
MissingFileError        FileNotFoundError     a missing input file or output directory
DeviceError             (TexlibError only)    no usable OpenCL device, or an OpenCL call that
                                              failed (the message says what to do)
AllocationError         MemoryError (and      an output or buffer larger than the device or
                        DeviceError)          the host can hold (gives the size and limit)
KernelBuildError        (TexlibError only)    an OpenCL program that failed to build
GraphError              (TexlibError only)    a field node that breaks the node protocol
======================  ====================  ==============================================
"""

from __future__ import annotations

from collections.abc import Iterable


class TexlibError(Exception):
    """Base class of texlib's own errors."""


class InvalidArgumentError(TexlibError, ValueError):
    """An argument's value is out of range; the message names the parameter and the range."""


class ArgumentTypeError(TexlibError, TypeError):
    """An argument has the wrong type; the message names the parameter and the types allowed."""


class FileError(TexlibError, OSError):
    """A file could not be read or written (for images, the message carries OpenImageIO's)."""


class MissingFileError(FileError, FileNotFoundError):
    """A file to read, or the directory to write one into, does not exist."""


class DeviceError(TexlibError):
    """No usable OpenCL device, or an OpenCL call failed: the message says how to fix it."""


class AllocationError(DeviceError, MemoryError):
    """A buffer larger than the device or the host can hold; the message gives both sizes.

    Attributes
    ----------
    what : str
        What was to be allocated (e.g. ``"render output"``).
    requested : int or None
        Bytes asked for (``None`` when only the allocator's failure is known).
    limit : int or None
        The limit it exceeds, in bytes (``None`` when the allocator only failed).
    """

    def __init__(
        self, what: str, requested: int | None, limit: int | None, advice: str = ""
    ) -> None:
        self.what = what
        self.requested = None if requested is None else int(requested)
        self.limit = None if limit is None else int(limit)
        size = "memory" if self.requested is None else _size(self.requested)
        bound = f" (limit {_size(self.limit)})" if self.limit is not None else ""
        text = f"cannot allocate {size} for the {what}{bound}"
        super().__init__(text + (f": {advice}" if advice else ""))


def _size(count: int) -> str:
    """``count`` bytes in the largest binary unit that keeps it at least 1."""
    value = float(count)
    for unit in ("bytes", "KiB", "MiB", "GiB"):
        if value < 1024 or unit == "GiB":
            return f"{value:.0f} bytes" if unit == "bytes" else f"{value:.2f} {unit}"
        value /= 1024
    raise AssertionError("unreachable")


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

    def __init__(
        self,
        origin: str,
        options: Iterable[str],
        device: str,
        log: str,
        source_path: str | None = None,
    ) -> None:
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
