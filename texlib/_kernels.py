"""Find the OpenCL sources, inline their includes, build and memoise programs per context.

``#include "family/name.cl"`` lines are resolved here rather than with ``-I`` (not portable,
and PoCL has had bugs with it): each file is inlined once, framed by ``#line`` markers so
compiler messages cite the real file and line. The complete source string is then the cache
key, per context (a weak mapping, so caches die with their context).
"""

from __future__ import annotations

import hashlib
import re
import tempfile
import threading
import weakref
from importlib.resources import files
from pathlib import Path

import pyopencl as cl

from .errors import KernelBuildError, TexlibError

__all__ = [
    "build_count",
    "build_program",
    "inline_includes",
    "kernels_dir",
    "launch",
    "load_source",
]

_INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*"([^"]+)"[ \t]*$', re.MULTILINE)


def kernels_dir() -> Path:
    """Return the folder of ``.cl`` sources.

    An installed wheel carries them as ``texlib/kernels``; a checkout or an editable install
    reads ``<repo>/kernels`` (the editable wheel's copy would be a stale snapshot).
    """
    repo = Path(__file__).resolve().parents[1] / "kernels"
    installed = Path(str(files("texlib") / "kernels"))
    for candidate in (repo, installed):
        if (candidate / "common").is_dir():
            return candidate
    raise TexlibError(
        f"OpenCL sources not found in {installed} or {repo}; reinstall texlib (pip install .)"
    )


def inline_includes(text: str, origin: str, *, _seen=None) -> str:
    """Return ``text`` with every ``#include "..."`` replaced by that file, each file once.

    Parameters
    ----------
    text : str
        OpenCL C source.
    origin : str
        Its name for ``#line`` markers (a path relative to ``kernels/`` or ``<generated>``).
    """
    seen = set() if _seen is None else _seen
    root = kernels_dir()
    out = []
    pos = 0
    for match in _INCLUDE.finditer(text):
        out.append(text[pos : match.start()])
        name = match.group(1)
        line_after = text.count("\n", 0, match.end()) + 2
        if name not in seen:
            seen.add(name)
            path = root / name
            if not path.is_file():
                raise TexlibError(f'{origin}: #include "{name}" not found under {root}')
            body = inline_includes(path.read_text(), name, _seen=seen)
            out.append(f'#line 1 "{name}"\n{body}\n')
        out.append(f'#line {line_after} "{origin}"')
        pos = match.end()
    out.append(text[pos:])
    return "".join(out)


def load_source(name: str) -> str:
    """Return ``kernels/<name>`` with its includes inlined."""
    path = kernels_dir() / name
    if not path.is_file():
        raise TexlibError(f"kernel file {name} not found under {kernels_dir()}")
    return f'#line 1 "{name}"\n' + inline_includes(path.read_text(), name)


_lock = threading.Lock()
_programs: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
_builds = 0


def build_count() -> int:
    """Number of programs built (cache misses) in this process; tests use it."""
    return _builds


def build_program(context, source: str, options=(), *, origin="<generated>"):
    """Build ``source`` for ``context`` once and return the cached ``pyopencl.Program``.

    Raises
    ------
    KernelBuildError
        With the origin, options, device and the compiler's build log; the full source is
        saved to a temporary file whose path the message gives.
    """
    global _builds
    options = tuple(options)
    key = (source, options)
    with _lock:
        per_context = _programs.setdefault(context, {})
        program = per_context.get(key)
        if program is not None:
            return program
        program = cl.Program(context, source)
        try:
            program.build(options=list(options))
        except cl.Error as err:
            device = context.devices[0]
            try:
                log = program.get_build_info(device, cl.program_build_info.LOG)
            except cl.Error:
                log = ""
            digest = hashlib.sha1(source.encode()).hexdigest()[:12]
            with tempfile.NamedTemporaryFile(
                "w", prefix=f"texlib-{digest}-", suffix=".cl", delete=False
            ) as saved:
                saved.write(source)
            raise KernelBuildError(
                origin, options, device.name.strip(), log.strip() or str(err), saved.name
            ) from err
        per_context[key] = program
        _builds += 1
        return program


def _declare_arg_types(kernel, args):
    """Declare the kernel's scalar argument types from the NumPy scalars passed (once per
    kernel object and signature): pyopencl converts an undeclared scalar in ~12 us a call on
    PoCL (measured), a declared one is packed by ``struct``. Arguments other than buffers
    and NumPy scalars (e.g. a Python number) leave the declaration as it is."""
    signature = tuple(
        None if isinstance(a, cl.MemoryObjectHolder) else getattr(a, "dtype", False)
        for a in args
    )
    if False in signature or getattr(kernel, "_tl_signature", None) == signature:
        return
    kernel.set_arg_types(list(signature))
    kernel._tl_signature = signature


def launch(queue, kernel, global_size, *args, local_size=None, wait=True):
    """Enqueue ``kernel`` over ``global_size`` work-items (rounded up to a multiple of
    ``local_size`` when one is given: every kernel guards its own bounds) and, by default,
    wait for it. Returns the event."""
    _declare_arg_types(kernel, args)
    if local_size is not None:
        global_size = tuple(-(-g // n) * n for g, n in zip(global_size, local_size, strict=True))
    event = kernel(queue, tuple(int(g) for g in global_size), local_size, *args)
    if wait:
        event.wait()
    return event
