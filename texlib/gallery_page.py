"""The gallery's text: a panel script's title, definition and code, and the index page.

:func:`script_text` splits a panel script into its docstring (title line, then the
definition, in reStructuredText) and its code; :func:`index_html` writes the page that shows
every :class:`Panel` with its image, its times and its real source. The page is one
self-contained HTML5 file (inline CSS, no script, no external resource) beside the PNGs it
links.
"""

from __future__ import annotations

import ast
import html
import re
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = ["Panel", "ScriptText", "index_html", "rst_inline", "script_text"]


@dataclass(frozen=True)
class ScriptText:
    """A panel script split for display.

    Attributes
    ----------
    title : str
        The docstring's first line (empty when the script has no docstring).
    definition : str
        The rest of the docstring, as written (reStructuredText; paragraphs split by blank
        lines).
    code : str
        The script's source without its docstring (comments before it kept).
    """

    title: str
    definition: str
    code: str


@dataclass(frozen=True)
class Panel:
    """One panel of a gallery build.

    Attributes
    ----------
    name : str
        The script's stem (``"01_pure_noise"``).
    title, definition, source : str
        The docstring's first line, its rest (reStructuredText) and the code without the
        docstring (see :class:`ScriptText`).
    image : str
        The PNG's file name in the output folder (a material: base colour, normal map and
        lit sphere side by side).
    seconds : float
        The fastest of ``repeats`` renders, in seconds (kernels already built).
    first_seconds : float
        The first of those renders, in seconds.
    build_seconds : float
        Building (or loading from the driver's disk cache) the panel's kernels, in seconds.
    repeats : int
        Renders timed.
    size : int
        Side of a square in pixels.
    wide : bool
        A material: three squares side by side, plus ``tiled``.
    tiled : str or None
        A material's base colour tiled 2x2 (its PNG's file name), else None.
    rendered : bool
        False when this build skipped the panel (unchanged): the times are those of the
        build that rendered it.
    """

    name: str
    title: str
    definition: str
    source: str
    image: str
    seconds: float
    first_seconds: float
    build_seconds: float
    repeats: int
    size: int
    wide: bool = False
    tiled: str | None = None
    rendered: bool = True


def script_text(source: str) -> ScriptText:
    """Split a panel script's ``source`` into its title, definition and code.

    A script that does not parse is all code (running it reports the error).
    """
    try:
        module = ast.parse(source)
    except SyntaxError:
        return ScriptText("", "", source.strip("\n"))
    doc = ast.get_docstring(module, clean=True)
    if doc is None or not module.body:
        return ScriptText("", "", source.strip("\n"))
    first = module.body[0]
    lines = source.splitlines()
    end = first.end_lineno if first.end_lineno is not None else first.lineno
    code = "\n".join([*lines[: first.lineno - 1], *lines[end:]]).strip("\n")
    title, _, definition = doc.partition("\n")
    return ScriptText(title.strip(), definition.strip(), code)


# Inline reStructuredText: ``literal``, :role:`text <target>` or :role:`~a.b`, `link <url>`_,
# `interpreted`, **strong**, *emphasis* (an asterisk needs a non-space after the opening one
# and before the closing one, so "2 * x" stays text).
_INLINE = re.compile(
    r"``(?P<literal>.+?)``"
    r"|:(?P<role>[\w:+.-]+):`(?P<role_text>[^`]+)`"
    r"|`(?P<link>[^`<]+?)\s*<[^`>]+>`__?"
    r"|`(?P<interpreted>[^`]+)`"
    r"|\*\*(?P<strong>\S(?:.*?\S)?)\*\*"
    r"|(?<![\w*])\*(?P<em>\S(?:.*?\S)?)\*(?![\w*])",
    re.S,
)


def _role_text(text: str) -> str:
    """What a role shows: ``text`` of ``text <target>``, the last part of ``~a.b``."""
    shown = re.match(r"(.*?)\s*<[^<>]*>$", text, re.S)
    if shown and shown.group(1):
        return shown.group(1)
    if text.startswith("~"):
        return text[1:].rsplit(".", 1)[-1]
    return text


def rst_inline(text: str) -> str:
    """HTML of one paragraph of reStructuredText (its inline markup only), escaped.

    Examples
    --------
    >>> rst_inline("``perlin(scale=4)`` and :func:`~texlib.fbm` of *x* < 1")
    '<code>perlin(scale=4)</code> and <code>fbm</code> of <em>x</em> &lt; 1'
    """
    out: list[str] = []
    last = 0
    for match in _INLINE.finditer(text):
        out.append(html.escape(text[last : match.start()]))
        last = match.end()
        kind = match.lastgroup
        value = match.group(kind) if kind else ""
        if kind == "role_text":
            role = match.group("role")
            shown = html.escape(_role_text(value))
            out.append(shown if role == "math" else f"<code>{shown}</code>")
        elif kind == "link":
            out.append(html.escape(value))
        elif kind == "strong":
            out.append(f"<strong>{html.escape(value)}</strong>")
        elif kind == "em":
            out.append(f"<em>{html.escape(value)}</em>")
        else:  # literal, interpreted
            out.append(f"<code>{html.escape(value)}</code>")
    out.append(html.escape(text[last:]))
    return "".join(out)


def rst_paragraphs(text: str) -> str:
    """``<p>`` elements of the paragraphs of ``text`` (split by blank lines)."""
    paragraphs = [" ".join(p.split()) for p in re.split(r"\n\s*\n", text) if p.strip()]
    return "\n".join(f"<p>{rst_inline(p)}</p>" for p in paragraphs)


def _times(p: Panel) -> str:
    """The card's line of times."""
    runs = f"fastest of {p.repeats}" if p.repeats > 1 else "one run"
    return (
        f"{p.size}x{p.size}: render {p.seconds * 1e3:.1f} ms ({runs}; first "
        f"{p.first_seconds * 1e3:.1f} ms); kernel build {p.build_seconds:.2f} s"
    )


def _image(src: str, alt: str, width: int, height: int) -> str:
    """An image linked to its full-size PNG."""
    return (
        f'<a href="{html.escape(src)}"><img src="{html.escape(src)}" width="{width}" '
        f'height="{height}" alt="{html.escape(alt)}"></a>'
    )


def _card(p: Panel) -> str:
    """One panel's ``<article>``."""
    side = p.size
    text = (
        f"<h2>{html.escape(p.title or p.name)}</h2>\n"
        f"{rst_paragraphs(p.definition)}\n"
        f'<p class="times">{_times(p)}</p>\n'
        f'<pre><code class="language-python">{html.escape(p.source)}</code></pre>'
    )
    if not p.wide:
        return (
            f'<article class="card" id="{html.escape(p.name)}">\n'
            f"<figure>{_image(p.image, p.title, side, side)}</figure>\n{text}\n</article>"
        )
    tiled = ""
    if p.tiled:
        tiled = (
            f'<figure class="tiled">{_image(p.tiled, f"{p.title}, tiled 2x2", 2 * side, 2 * side)}'
            "<figcaption>base colour tiled 2x2</figcaption></figure>\n"
        )
    return (
        f'<article class="card wide" id="{html.escape(p.name)}">\n'
        f"<figure>{_image(p.image, p.title, 3 * side, side)}"
        "<figcaption>base colour | normal map | lit sphere</figcaption></figure>\n"
        f'<div class="below">\n{tiled}<div class="text">\n{text}\n</div>\n</div>\n</article>'
    )


# cards at least 240 px wide, as many as the window holds; a material spans the whole row on
# narrow windows (up to 3 columns), 2 columns on 4-5 and 3 columns on 6 or more.
_CSS = """\
:root { color-scheme: light dark; }
body { font-family: system-ui, sans-serif; margin: 2rem; line-height: 1.45; }
.grid { display: grid; grid-template-columns: repeat(auto-fill, minmax(240px, 1fr));
  gap: 1.5rem 1rem; }
.card { min-width: 0; }
.card h2 { font-size: 1.05rem; margin: 0.4rem 0; }
.card p { margin: 0.3rem 0; }
figure { margin: 0; }
figcaption { font-size: 0.8rem; opacity: 0.75; }
img { display: block; width: 100%; height: auto; }
.wide { grid-column: 1 / -1; }
@media (min-width: 1100px) { .wide { grid-column: span 2; } }
@media (min-width: 1600px) { .wide { grid-column: span 3; } }
.below { display: grid; grid-template-columns: minmax(0, 1fr) minmax(0, 2fr); gap: 1rem;
  margin-top: 0.5rem; }
.times { font-size: 0.85rem; opacity: 0.8; }
pre { overflow-x: auto; font-size: 0.8rem; padding: 0.5rem; background: rgba(128,128,128,.12);
  border-radius: 4px; }
code { font-size: 0.9em; }
"""


def index_html(panels: Sequence[Panel], *, device: str, version: str, sheet: str | None) -> str:
    """The gallery's index page.

    Parameters
    ----------
    panels : sequence of Panel
        The cards, in order.
    device : str
        The OpenCL device that rendered them (for the introduction).
    version : str
        The texlib version.
    sheet : str or None
        The contact sheet's file name, linked from the introduction.

    Returns
    -------
    str
        A complete HTML5 document.
    """
    cards = "\n".join(_card(p) for p in panels)
    sizes = sorted({p.size for p in panels})
    size = " and ".join(f"{s}x{s}" for s in sizes) or "no"
    contact = f' (<a href="{html.escape(sheet)}">contact sheet</a>)' if sheet else ""
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>texlib gallery</title>
<style>
{_CSS}</style>
</head>
<body>
<h1>texlib gallery</h1>
<p>The noise and formula panels of the lecture notes (docs/lectures.md), then texlib's
materials (base colour, normal map, lit on a sphere, and the base colour tiled 2x2), each
rendered by one fused OpenCL kernel per image: {len(panels)} panels at {size} pixels{contact},
texlib {html.escape(version)} on {html.escape(device)}. Each image links to its full-size PNG.
A render time is the fastest of several renders after the kernels were built; the kernel
build (or the load from the driver's disk cache) is timed apart. Panels that did not change
since they were rendered keep the times of that run.</p>
<main class="grid">
{cards}
</main>
</body>
</html>
"""
