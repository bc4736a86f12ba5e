"""``texlib atlas SPEC -o DIR``: build an atlas from a Python file.

The file defines ``items`` (a dict of name to a field with its size ``(field, (rows,
cols))``, an array, an image path relative to the file, or :func:`texlib.atlas.item`) and
optionally ``settings``: keywords of :func:`texlib.atlas.pack`, and of
:meth:`texlib.atlas.Atlas.save` (``formats``, ``image_format``, ``bits``, ``colorspace``),
and ``name`` (the files' prefix; default the spec's file name without ``.py``).
"""

from __future__ import annotations

import argparse
import inspect
import os
import runpy
import sys
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TextIO

from ..errors import ArgumentTypeError, InvalidArgumentError
from .items import Item
from .pages import Atlas, pack

__all__ = ["add_command", "build_from_spec", "progress_bar"]

_SAVE_KEYS = ("formats", "image_format", "bits", "colorspace")


def build_from_spec(
    spec: str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    *,
    progress: Callable[[str, int, int], None] | None = None,
    jobs: int | None = None,
) -> tuple[Atlas, list[str]]:
    """Run the spec file, pack its items and save the atlas into ``out_dir``; returns the
    atlas and the files written.

    Raises
    ------
    texlib.InvalidArgumentError
        If the file defines no ``items`` dict, or ``settings`` is not a dict or has a key
        that neither ``pack`` nor ``save`` takes (naming the allowed keys).
    """
    path = Path(spec)
    namespace = runpy.run_path(str(path), run_name="__texlib_atlas__")
    items = namespace.get("items")
    pairs: list[tuple[object, object]]
    if isinstance(items, Mapping):
        pairs = list(items.items())
    elif isinstance(items, list | tuple) and all(
        isinstance(p, tuple) and len(p) == 2 for p in items
    ):  # (name, entry) pairs, whose names pack() checks for repeats
        pairs = list(items)
    else:
        raise InvalidArgumentError(
            f"{path}: define the atlas as a dict named `items` (name -> (field, (rows, cols)),"
            f" array or image path), got {type(items).__name__}"
        )
    raw = namespace.get("settings", {})
    if not isinstance(raw, Mapping):
        raise ArgumentTypeError(f"{path}: `settings` must be a dict of pack/save keywords")
    settings = dict(raw)
    pack_keys = [k for k in inspect.signature(pack).parameters if k not in ("items", "progress")]
    allowed = {*pack_keys, *_SAVE_KEYS, "name"}
    unknown = sorted(set(settings) - allowed)
    if unknown:
        raise InvalidArgumentError(
            f"{path}: unknown settings {unknown}; allowed: {sorted(allowed)}"
        )
    name = str(settings.pop("name", path.stem))
    save_kw = {k: settings.pop(k) for k in _SAVE_KEYS if k in settings}
    if jobs is not None:
        settings.setdefault("jobs", jobs)
    resolved = [(name, _relative_to(path.parent, entry)) for name, entry in pairs]
    atlas = pack(resolved, progress=progress, **settings)
    written = atlas.save(Path(out_dir) / name, progress=progress, **save_kw)
    return atlas, written


def _relative_to(folder: Path, entry: object) -> object:
    """Image paths in a spec are relative to the spec's folder."""
    if isinstance(entry, Item) and isinstance(entry.source, str | os.PathLike):
        return Item(folder / entry.source, entry.shape, entry.tileable)
    if isinstance(entry, str | os.PathLike):
        return folder / entry
    return entry


def progress_bar(stream: TextIO | None = None, width: int = 30) -> Callable[[str, int, int], None]:
    """A ``progress(stage, done, total)`` that draws one bar per stage on ``stream``
    (default stderr), with the stage's elapsed time when it completes."""
    out = sys.stderr if stream is None else stream
    started: dict[str, float] = {}

    def show(stage: str, done: int, total: int) -> None:
        start = started.setdefault(stage, time.perf_counter())
        filled = width * done // max(total, 1)
        bar = "#" * filled + "-" * (width - filled)
        tail = f" {time.perf_counter() - start:.2f} s\n" if done >= total else ""
        out.write(f"\r{stage:8s} [{bar}] {done}/{total}{tail}")
        out.flush()

    return show


def add_command(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``texlib atlas SPEC -o DIR`` to the ``texlib`` command's subcommands."""
    atlas = sub.add_parser(
        "atlas",
        help="pack the items a Python file defines into atlas pages with metadata",
        description=__doc__.split("\n\n", 1)[1] if __doc__ else None,
    )
    atlas.add_argument("spec", help="a Python file that defines `items` (and `settings`)")
    atlas.add_argument("-o", "--out", default="atlas-out", help="output folder (atlas-out)")
    atlas.add_argument("--jobs", type=int, default=None, help="kernel build processes")
    atlas.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    atlas.set_defaults(run=_run_command)


def _run_command(args: argparse.Namespace) -> int:
    bar = None if args.quiet else progress_bar()
    start = time.perf_counter()
    atlas, files = build_from_spec(args.spec, args.out, progress=bar, jobs=args.jobs)
    if not args.quiet:
        sizes = ", ".join(f"{w}x{h}" for w, h in atlas.sizes)
        report = atlas.check_bleed()
        print(
            f"{len(atlas.entries)} items on {len(atlas)} page(s) ({sizes}), occupancy "
            f"{atlas.occupancy:.1%}, packer {atlas.layout.method}, bleed-checked levels "
            f"0-{report.levels - 1}: {report.contaminated} contaminated texels; "
            f"{time.perf_counter() - start:.2f} s"
        )
        for path in files:
            print(f"  wrote {path}")
    return 0
