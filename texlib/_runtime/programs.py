"""OpenCL sources: find them, inline their includes, build them silently.

``#include "family/name.cl"`` lines are resolved here rather than with ``-I`` (not portable,
and PoCL has had bugs with it): each file is inlined once, framed by ``#line`` markers so
compiler messages cite the real file and line. The complete source string and the options
are what a build is cached by (``texlib/_runtime/context.py`` keeps the results per context).

Builds are silent: ``-w`` keeps the compiler's warnings out of the build log, so neither the
OpenCL driver (PoCL prints a non-empty log to stderr) nor pyopencl (a ``CompilerWarning``)
reports anything for a program that builds. A program that fails raises
:class:`~texlib.errors.KernelBuildError` with the full log, and its source is saved for
inspection.
"""

from __future__ import annotations

import functools
import hashlib
import re
import tempfile
import threading
from collections.abc import Sequence
from importlib.resources import files
from pathlib import Path

import pyopencl as cl

from ..errors import KernelBuildError, TexlibError
from .device import UNKNOWN_CPU_HINT

__all__ = [
    "BUILD_OPTIONS",
    "build_count",
    "build_program",
    "inline_includes",
    "kernels_dir",
    "load_source",
]

#: Options of every build: no warnings (a silent build), and the kernels' argument names and
#: types, which :class:`~texlib._runtime.launch.Kernel` binds arguments by.
BUILD_OPTIONS = ("-w", "-cl-kernel-arg-info")

_INCLUDE = re.compile(r'^[ \t]*#[ \t]*include[ \t]*"([^"]+)"[ \t]*$', re.MULTILINE)


@functools.cache
def kernels_dir() -> Path:
    """Return the folder of ``.cl`` sources (found once per process).

    An installed wheel carries them as ``texlib/kernels``; a checkout or an editable install
    reads ``<repo>/kernels`` (the editable wheel's copy would be a stale snapshot).
    """
    repo = Path(__file__).resolve().parents[2] / "kernels"
    installed = Path(str(files("texlib") / "kernels"))
    for candidate in (repo, installed):
        if (candidate / "common").is_dir():
            return candidate
    raise TexlibError(
        f"OpenCL sources not found in {installed} or {repo}; reinstall texlib (pip install .)"
    )


def inline_includes(text: str, origin: str, *, _seen: set[str] | None = None) -> str:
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


@functools.cache
def load_source(name: str) -> str:
    """Return ``kernels/<name>`` with its includes inlined.

    Read once per process (every filter or resize call asks for its source, and reading and
    inlining the files took longer than a small resize): :func:`texlib.clear_caches` drops
    the copies, so an edited kernel file is read again after it.
    """
    path = kernels_dir() / name
    if not path.is_file():
        raise TexlibError(f"kernel file {name} not found under {kernels_dir()}")
    return f'#line 1 "{name}"\n' + inline_includes(path.read_text(), name)


_count_lock = threading.Lock()
_builds = 0


def build_count() -> int:
    """Number of programs built (cache misses) in this process; tests use it."""
    return _builds


def build_program(
    context: cl.Context, source: str, options: Sequence[str] = (), *, origin: str = "<generated>"
) -> Sequence[cl.Kernel]:
    """Build ``source`` for ``context`` and return its kernels.

    The ``pyopencl.Program`` is dropped: it references its Python context, which a cache of
    programs would then keep alive; its kernels do not.

    Raises
    ------
    KernelBuildError
        With the origin, options, device and the compiler's build log; the full source is
        saved to a temporary file whose path the message gives.
    """
    global _builds
    options = (*BUILD_OPTIONS, *options)
    program = cl.Program(context, source)
    try:
        program.build(options=list(options))
    except cl.Error as err:
        device = context.devices[0]
        try:
            # pyopencl leaves Program.get_build_info unannotated; the LOG query is a str
            log: str = program.get_build_info(  # type: ignore[no-untyped-call]
                device, cl.program_build_info.LOG
            )
        except cl.Error:
            log = ""
        digest = hashlib.sha1(source.encode()).hexdigest()[:12]
        with tempfile.NamedTemporaryFile(
            "w", prefix=f"texlib-{digest}-", suffix=".cl", delete=False
        ) as saved:
            saved.write(source)
        log = log.strip() or str(err)
        if "unknown target CPU 'generic'" in log:
            log = f"{log}\n{UNKNOWN_CPU_HINT}"
        raise KernelBuildError(origin, options, device.name.strip(), log, saved.name) from err
    with _count_lock:
        _builds += 1
    return program.all_kernels()
