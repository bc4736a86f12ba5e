"""The gallery: render every panel script and write an index page.

A panel is a Python script in ``gallery/`` that defines ``field`` (a :class:`~texlib.Field`
with values in [0, 1], grey or colour) or ``material`` (a :class:`~texlib.Material`, shown
as its base colour, its normal map and lit on a sphere); its docstring's first line is the
title, the rest its definition.
Scripts are found in the installed package (``texlib/gallery``) or in a checkout's
``gallery/`` folder.
"""

from __future__ import annotations

import html
import os
import runpy
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from importlib.resources import files
from pathlib import Path
from typing import TYPE_CHECKING

from .errors import InvalidArgumentError, MissingFileError
from .graph.field import Field
from .graph.precompile import precompile
from .io import encode_srgb, write_image
from .surface.material import Material

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "Panel",
    "build_gallery",
    "gallery_dir",
    "kernels_of",
    "load_field",
    "panels",
    "render_panel",
]


def gallery_dir() -> Path:
    """Return the folder of panel scripts (checkout first, then the installed copy)."""
    repo = Path(__file__).resolve().parents[1] / "gallery"
    installed = Path(str(files("texlib") / "gallery"))
    for candidate in (repo, installed):
        if candidate.is_dir() and any(candidate.glob("[0-9]*.py")):
            return candidate
    raise MissingFileError(f"gallery scripts not found in {repo} or {installed}")


def load_field(path: str | os.PathLike[str]) -> tuple[Field | Material, str]:
    """Run the script at ``path`` and return ``(subject, docstring)``: its ``material`` if
    it defines one, else its ``field``.

    Raises
    ------
    ValueError
        If the script defines neither a Material ``material`` nor a Field ``field``.
    """
    namespace = runpy.run_path(str(path), run_name="__texlib_panel__")
    doc = (namespace.get("__doc__") or "").strip()
    material = namespace.get("material")
    if isinstance(material, Material):
        return material, doc
    return field_of(namespace, path), doc


def kernels_of(subject: Field | Material) -> list[Field]:
    """The fields whose kernels render the panel (for precompiling): a field itself, or a
    material's maps and its lit preview."""
    if isinstance(subject, Material):
        from .preview import preview_field

        maps = subject.render_field()
        return [preview_field(subject), *([maps] if maps is not None else [])]
    return [subject]


def render_panel(
    subject: Field | Material,
    shape: tuple[int, int],
    *,
    region: tuple[float, float, float, float] | None = None,
    precision: str = "float32",
) -> np.ndarray:
    """The panel's image: a field's render, or a material's sRGB-encoded base colour, its
    normal map and its lit preview on a sphere side by side (``(rows, 3 cols, 3)``)."""
    import numpy as np

    if not isinstance(subject, Material):
        return subject.render(shape, region=region, precision=precision)
    from .preview import preview_field

    maps = subject.render(shape, region=region)
    colour = encode_srgb(maps["base_color"]).astype(np.float32)
    lit = encode_srgb(np.clip(preview_field(subject).render(shape), 0.0, 1.0)).astype(np.float32)
    return np.concatenate([colour, maps["normal"], lit], axis=1)


def field_of(namespace: dict[str, object], path: str | os.PathLike[str]) -> Field:
    """The ``field`` a script at ``path`` defined in ``namespace`` (what it ran into).

    Raises
    ------
    texlib.InvalidArgumentError
        If there is no ``field`` (naming the Fields the script does define), or it is not a
        texlib Field (naming its type).
    """
    if "field" not in namespace:
        found = sorted(k for k, v in namespace.items() if isinstance(v, Field))
        hint = f" (Fields it defines: {', '.join(found)})" if found else ""
        raise InvalidArgumentError(f"{path}: define the texture as a variable named `field`{hint}")
    field = namespace["field"]
    if not isinstance(field, Field):
        raise InvalidArgumentError(
            f"{path}: `field` must be a texlib Field, got {type(field).__name__}"
        )
    return field


@dataclass(frozen=True)
class Panel:
    """One rendered panel."""

    name: str
    title: str
    definition: str
    expression: str
    image: str
    seconds: float
    wide: bool = False  #: three squares side by side (a material's colour, normal, preview)


def build_progress(
    report: Callable[[str], None] | None,
) -> Callable[[int, int], None] | None:
    """A ``progress(done, total)`` for :func:`texlib.precompile` that reports through
    ``report`` (a function of one line of text, or None): "compiling N kernels" first, then
    every kernel done."""
    if report is None:
        return None
    start = time.perf_counter()

    def progress(done: int, total: int) -> None:
        if done == 1:
            report(f"compiling {total} kernel{'s' if total > 1 else ''}")
        report(f"  {done}/{total} compiled ({time.perf_counter() - start:.1f} s)")

    return progress


def panels() -> list[Path]:
    """Return the panel scripts in display order."""
    return sorted(gallery_dir().glob("[0-9]*.py"))


def build_gallery(
    out_dir: str | os.PathLike[str],
    *,
    size: int = 512,
    progress: Callable[[str], None] | None = print,
    jobs: int | None = None,
) -> list[Panel]:
    """Render every panel to ``out_dir/<name>.png`` and write ``out_dir/index.html``.

    Parameters
    ----------
    out_dir : path-like
        Output folder (created if missing).
    size : int
        Side of each square panel in pixels.
    progress : callable or None
        Called with one line of text per panel, and with the kernel builds' progress.
    jobs : int, optional
        Processes that build the panels' kernels (:func:`texlib.precompile`); default the
        CPU count.

    Returns
    -------
    list of Panel
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    scripts = panels()
    loaded = [load_field(script) for script in scripts]
    kernels = [f for subject, _ in loaded for f in kernels_of(subject)]
    precompile(kernels, jobs=jobs, progress=build_progress(progress))
    done = []
    for i, (script, (subject, doc)) in enumerate(zip(scripts, loaded, strict=True), 1):
        title, _, definition = doc.partition("\n")
        start = time.perf_counter()
        image = render_panel(subject, (size, size))
        seconds = time.perf_counter() - start
        name = script.stem
        write_image(out / f"{name}.png", image)
        done.append(
            Panel(
                name,
                title.strip(),
                " ".join(definition.split()),
                _describe(subject),
                f"{name}.png",
                seconds,
                wide=isinstance(subject, Material),
            )
        )
        if progress:
            progress(f"[{i:2d}/{len(scripts)}] {title.strip():24s} {seconds * 1e3:8.1f} ms")
    write_image(out / "contact_sheet.png", _contact_sheet([out / p.image for p in done]))
    _write_text(out / "index.html", _index_html(done, size))
    return done


def _describe(subject: Field | Material) -> str:
    if isinstance(subject, Material):
        return f"material(base_color={subject.base_color.describe()}, ...)"
    return subject.describe()


def _contact_sheet(
    images: Sequence[Path], columns: int = 4, side: int = 160, gap: int = 4
) -> np.ndarray:
    """Tile the panels (downsampled by area averaging) into one grey image."""
    import numpy as np

    from .io import read_image

    rows = -(-len(images) // columns)
    sheet = np.ones((rows * (side + gap) + gap, columns * (side + gap) + gap), np.float32)
    for i, path in enumerate(images):
        img = read_image(path, dtype=np.float32)
        img = img if img.ndim == 2 else img[..., :3].mean(axis=-1)
        step = max(min(img.shape[:2]) // side, 1)
        n = min(side, min(img.shape[:2]) // step)
        small = img[: n * step, : n * step].reshape(n, step, n, step).mean((1, 3))
        r, c = divmod(i, columns)
        top, left = gap + r * (side + gap), gap + c * (side + gap)
        sheet[top : top + n, left : left + n] = small
    return sheet


def _index_html(done: Sequence[Panel], size: int) -> str:
    cards = "\n".join(
        f"""  <figure{' class="wide"' if p.wide else ""}>
    <img src="{html.escape(p.image)}" width="{768 if p.wide else 256}" height="256"
      alt="{html.escape(p.title)}">
    <figcaption><b>{html.escape(p.title)}</b><br>{html.escape(p.definition)}<br>
    <code>{html.escape(p.expression)}</code><br>
    {size}x{size} in {p.seconds * 1e3:.1f} ms</figcaption>
  </figure>"""
        for p in done
    )
    return f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>texlib gallery</title>
<style>body{{font-family:sans-serif;margin:2em}} figure{{display:inline-block;width:280px;
vertical-align:top;margin:0 1em 2em 0}} figure.wide{{width:792px}}
code{{font-size:75%}}</style></head>
<body><h1>texlib gallery</h1>
<p>The noise and formula panels of the lecture notes (docs/lectures.md), then texlib's
materials (base colour, normal map, lit on a sphere), each rendered by one fused OpenCL kernel;
times are one {size}x{size} render after the kernel was built.</p>
{cards}
</body></html>
"""


def _write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` atomically (temp file in the same folder, then replace)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
