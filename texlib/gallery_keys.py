"""What a gallery panel's output depends on, and the manifest that records it.

A panel is rendered again only when its **key** changes: the SHA-256 of its script's bytes,
the texlib version, the panel size, the device and the generated OpenCL source, build options
and packed numbers of every kernel it renders (the generated source has the ``.cl`` files it
includes inlined, so editing one re-renders exactly the panels whose kernels use it).

Computing a key runs the script and generates its kernels' source (about 10 ms a kernel), so
each panel also records a **fast key** that needs neither: the script's bytes, the version,
size and device, plus a fingerprint of every file the generated source is made from (texlib's
Python modules and the ``.cl`` files) and of the Python, NumPy and PyOpenCL versions. Equal
inputs generate equal source, so an equal fast key implies an equal key and the panel is
skipped without running anything; when the fast key differs (texlib's code was edited, say)
the key is computed and compared, and only a changed key re-renders.

The manifest (``.texlib-gallery.json`` in the output folder) maps each panel to its keys,
its files and the times of the run that rendered it; it is replaced atomically.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import platform
import sys
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .errors import ArgumentTypeError

if TYPE_CHECKING:
    from ._runtime.context import Runtime
    from .graph.field import Field

__all__ = [
    "MANIFEST",
    "TIME_DIGITS",
    "KeyInputs",
    "Manifest",
    "PanelRecord",
    "code_fingerprint",
    "device_description",
    "fast_key",
    "kernel_digests",
    "panel_key",
    "read_manifest",
    "sheet_key",
    "write_manifest",
    "write_text",
]

#: The manifest's file name in the output folder.
MANIFEST = ".texlib-gallery.json"
#: The manifest's layout (a manifest of another format is ignored: every panel re-renders).
FORMAT = 1
#: Decimals of the seconds a record keeps (microseconds).
TIME_DIGITS = 6
#: The precision and dtype the gallery renders with (part of every key).
PRECISION = "float32"


@dataclass(frozen=True)
class KeyInputs:
    """What every panel's keys share.

    Attributes
    ----------
    version : str
        ``texlib.__version__``.
    size : int
        Side of a panel's square in pixels.
    device : str
        :func:`device_description` of the rendering device.
    code : str
        :func:`code_fingerprint` (fast keys only).
    """

    version: str
    size: int
    device: str
    code: str


@dataclass(frozen=True)
class PanelRecord:
    """A rendered panel, as the manifest stores it.

    Attributes
    ----------
    key, fast_key : str
        The panel's keys when it was rendered (hex SHA-256).
    kind : str
        ``"field"`` or ``"material"``.
    images : tuple of str
        The files written (names in the output folder), the panel's image first.
    seconds, first_seconds : float
        The fastest and the first of ``repeats`` renders, in seconds.
    build_seconds : float
        Building the panel's kernels, in seconds.
    repeats : int
        Renders timed.
    """

    key: str
    fast_key: str
    kind: str
    images: tuple[str, ...]
    seconds: float
    first_seconds: float
    build_seconds: float
    repeats: int

    def to_json(self) -> dict[str, Any]:
        """The record as JSON values (times rounded to microseconds)."""
        value = {**dataclasses.asdict(self), "images": list(self.images)}
        for time in ("seconds", "first_seconds", "build_seconds"):
            value[time] = round(value[time], TIME_DIGITS)
        return value

    @classmethod
    def from_json(cls, value: object) -> PanelRecord | None:
        """The record ``value`` stores, or None if it is not a well-formed record."""
        if not isinstance(value, dict):
            return None
        try:
            record = cls(
                key=_typed(value["key"], str),
                fast_key=_typed(value["fast_key"], str),
                kind=_typed(value["kind"], str),
                images=tuple(_typed(v, str) for v in _typed(value["images"], list)),
                seconds=float(_typed(value["seconds"], (int, float))),
                first_seconds=float(_typed(value["first_seconds"], (int, float))),
                build_seconds=float(_typed(value["build_seconds"], (int, float))),
                repeats=_typed(value["repeats"], int),
            )
        except (KeyError, TypeError):
            return None
        return record if record.images and record.kind in ("field", "material") else None


def _typed(value: Any, kind: type | tuple[type, ...]) -> Any:
    """``value`` if it is a ``kind`` (not a bool), else raise ArgumentTypeError (a TypeError:
    the manifest's reader takes a record of the wrong shape as absent)."""
    if isinstance(value, bool) or not isinstance(value, kind):
        raise ArgumentTypeError(f"expected {kind}, got {type(value).__name__}")
    return value


@dataclass
class Manifest:
    """The manifest's content: a record per panel name, and the contact sheet's key."""

    panels: dict[str, PanelRecord] = dataclasses.field(default_factory=dict)
    sheet: str = ""

    def to_text(self) -> str:
        """The manifest file's text (stable: equal manifests give equal bytes)."""
        value = {
            "format": FORMAT,
            "panels": {name: r.to_json() for name, r in sorted(self.panels.items())},
            "sheet": self.sheet,
        }
        return json.dumps(value, indent=1, sort_keys=True) + "\n"


def _sha256(*parts: bytes | str) -> str:
    """Hex SHA-256 of ``parts``, each length-prefixed (no two part lists hash alike)."""
    digest = hashlib.sha256()
    for part in parts:
        data = part.encode("utf-8") if isinstance(part, str) else part
        digest.update(len(data).to_bytes(8, "little"))
        digest.update(data)
    return digest.hexdigest()


def device_description(rt: Runtime) -> str:
    """A stable description of ``rt``'s device: platform, name, OpenCL and driver versions
    and every fact code generation reads (vector widths, fp64, ...). It changes when the
    device or its driver does, not from run to run (the memory sizes are left out)."""
    facts = dataclasses.asdict(rt.facts)
    for varying in ("max_alloc_bytes", "global_mem_bytes"):
        facts.pop(varying, None)
    facts["driver_version"] = str(rt.queue.device.driver_version).strip()
    return json.dumps(facts, sort_keys=True, default=str)


def _files_under(root: Path, suffixes: tuple[str, ...], skip: Path | None) -> Iterable[Path]:
    """Files below ``root`` with one of ``suffixes`` (outside ``skip`` and caches), sorted."""
    for path in sorted(root.rglob("*")):
        if path.suffix not in suffixes or "__pycache__" in path.parts or not path.is_file():
            continue
        if skip is not None and path.is_relative_to(skip):
            continue
        yield path


def code_fingerprint(skip: Path | None = None) -> str:
    """SHA-256 of what generated kernel source is made from: texlib's Python modules and
    the ``.cl`` sources (paths and bytes), and the Python, NumPy and PyOpenCL versions.

    About 15 ms for the 90-odd files of a checkout. ``skip`` is a folder left out (the
    panel scripts, when they are installed inside the package: each panel's own bytes are
    in its keys already).
    """
    import numpy as np
    import pyopencl as cl

    from ._runtime.programs import kernels_dir

    package = Path(__file__).resolve().parent
    parts: list[bytes | str] = [sys.version, platform.machine(), np.__version__, cl.VERSION_TEXT]
    for root, suffixes in ((package, (".py",)), (kernels_dir(), (".cl", ".h"))):
        for path in _files_under(root, suffixes, skip):
            parts += [path.relative_to(root).as_posix(), path.read_bytes()]
    return _sha256(*parts)


def fast_key(script: bytes, inputs: KeyInputs) -> str:
    """The panel's fast key: its script's bytes and ``inputs`` (code fingerprint included)."""
    return _sha256(
        "fast", str(FORMAT), script, inputs.version, str(inputs.size), inputs.device, inputs.code
    )


def _packed_numbers(order: Iterable[Field]) -> bytes:
    """The kernel arguments of the graph's nodes ``order`` (reals, uints, image bytes)."""
    parts: list[bytes] = []
    for node in order:
        packed = node.pack()
        parts.append(repr((packed.reals, packed.uints)).encode())
        for image in packed.buffers:
            parts += [repr((image.shape, image.dtype.str)).encode(), image.tobytes()]
    return b"\0".join(parts)


def kernel_digests(fields: Iterable[Field], rt: Runtime) -> list[str]:
    """SHA-256 of each field's kernel as the gallery renders it: generated source (with its
    includes inlined), build options and packed numbers. Generates code, builds nothing."""
    import numpy as np

    from .graph.render import compile_field

    digests = []
    for field in fields:
        _, gen, order = compile_field(field, rt, PRECISION, np.float32)
        digests.append(_sha256(gen.source, "\0".join(gen.options), _packed_numbers(order)))
    return digests


def panel_key(script: bytes, kernels: Iterable[str], inputs: KeyInputs) -> str:
    """The panel's key: its script's bytes, its :func:`kernel_digests`, and ``inputs``'s
    version, size and device (not the code fingerprint: the digests stand for the code)."""
    return _sha256(
        "key",
        str(FORMAT),
        script,
        inputs.version,
        str(inputs.size),
        inputs.device,
        PRECISION,
        *kernels,
    )


def read_manifest(path: Path, report: Callable[[str], None] | None = None) -> Manifest:
    """The manifest at ``path``; an empty one if it is missing, unreadable, of another
    format or not a manifest (said through ``report``); malformed records are dropped."""
    try:
        value = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        return Manifest()
    except (OSError, UnicodeDecodeError, ValueError) as err:
        if report:
            report(f"ignoring the unreadable manifest {path} ({err}): rendering every panel")
        return Manifest()
    if not isinstance(value, dict) or value.get("format") != FORMAT:
        if report:
            report(f"ignoring {path}: not a gallery manifest of format {FORMAT}")
        return Manifest()
    panels = value.get("panels")
    records = panels.items() if isinstance(panels, dict) else ()
    found = {name: PanelRecord.from_json(r) for name, r in records}
    sheet = value.get("sheet")
    return Manifest(
        {name: r for name, r in found.items() if r is not None},
        sheet if isinstance(sheet, str) else "",
    )


def write_manifest(path: Path, manifest: Manifest) -> bool:
    """Write ``manifest`` to ``path`` atomically unless the file holds it already; returns
    whether it wrote."""
    return write_text(path, manifest.to_text())


def write_text(path: Path, text: str) -> bool:
    """Write ``text`` to ``path`` atomically (a temporary file in the same folder, then
    :func:`os.replace`), unless the file already holds exactly ``text``; returns whether it
    wrote. A reader sees the old file or the new one, never a part."""
    try:
        if path.read_text(encoding="utf-8") == text:
            return False
    except (OSError, UnicodeDecodeError):
        pass
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return True


def sheet_key(records: Mapping[str, PanelRecord], names: Iterable[str]) -> str:
    """The contact sheet's key: the keys of the panels ``names``, in order."""
    return _sha256("sheet", *(f"{n}={records[n].key}" for n in names if n in records))
