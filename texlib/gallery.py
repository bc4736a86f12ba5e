"""The gallery: render every panel script and write an index page, rebuilding only what changed.

A panel is a Python script in ``gallery/`` that defines ``field`` (a :class:`~texlib.Field`
with values in [0, 1], grey or colour) or ``material`` (a :class:`~texlib.Material`, shown
as its base colour, its normal map and lit on a sphere, and its base colour tiled 2x2); its
docstring's first line is the title, the rest its definition.
Scripts are found in the installed package (``texlib/gallery``) or in a checkout's
``gallery/`` folder.

:func:`build_gallery` renders a panel only when its key changed (its script, the texlib
version, its kernels' generated source, the size or the device: see
:mod:`texlib.gallery_keys`), building the kernels of those panels in parallel processes;
:func:`watch_gallery` rebuilds whenever a script changes. The page is
:mod:`texlib.gallery_page`'s.
"""

from __future__ import annotations

import functools
import json
import os
import runpy
import subprocess
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace
from importlib.resources import files
from pathlib import Path
from typing import TYPE_CHECKING

from ._runtime.validate import check_int
from .errors import InvalidArgumentError, MissingFileError
from .gallery_keys import (
    MANIFEST,
    TIME_DIGITS,
    KeyInputs,
    Manifest,
    PanelRecord,
    code_fingerprint,
    device_description,
    fast_key,
    kernel_digests,
    panel_key,
    read_manifest,
    sheet_key,
    write_manifest,
    write_text,
)
from .gallery_page import Panel, ScriptText, index_html, script_text
from .graph.field import Field
from .graph.precompile import precompile
from .io import encode_srgb, write_image
from .surface.material import Material

if TYPE_CHECKING:
    import numpy as np

    from ._runtime.context import Runtime

__all__ = [
    "Panel",
    "build_gallery",
    "gallery_dir",
    "kernels_of",
    "load_field",
    "panels",
    "render_panel",
    "select_scripts",
    "watch_gallery",
]

Report = Callable[[str], None]
#: The contact sheet's file name in the output folder.
CONTACT_SHEET = "contact_sheet.png"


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


def select_scripts(
    source_dir: str | os.PathLike[str] | None = None, only: Iterable[str] | None = None
) -> list[Path]:
    """The panel scripts (``NN_name.py``) of ``source_dir`` (default :func:`gallery_dir`) in
    display order; with ``only``, just the panels of those names (script stems).

    Raises
    ------
    texlib.MissingFileError
        If the folder does not exist or holds no panel script.
    texlib.InvalidArgumentError
        If a name of ``only`` is not a panel of the folder (the message lists them).
    """
    folder = Path(source_dir) if source_dir is not None else gallery_dir()
    scripts = sorted(folder.glob("[0-9]*.py")) if folder.is_dir() else []
    if not scripts:
        raise MissingFileError(f"no panel scripts (NN_name.py) in {folder}")
    if only is None:
        return scripts
    wanted = {only} if isinstance(only, str) else set(only)
    unknown = sorted(wanted - {s.stem for s in scripts})
    if unknown:
        raise InvalidArgumentError(
            f"no panel named {', '.join(unknown)} in {folder}; its panels are "
            f"{', '.join(s.stem for s in scripts)}"
        )
    return [s for s in scripts if s.stem in wanted]


@dataclass(frozen=True, eq=False)  # eq=False: a Field's == builds a comparison node
class _Plan:
    """What a build does with one panel: its script, keys, and whether it renders."""

    script: Path
    text: ScriptText
    fast_key: str
    key: str
    subject: Field | Material | None  #: loaded only when the fast key did not match
    record: PanelRecord | None  #: the manifest's, when the panel is skipped
    why: str  #: why it renders ("new", "changed", ...), empty when skipped

    @property
    def name(self) -> str:
        """The panel's name (the script's stem)."""
        return self.script.stem


def _plan_panel(
    script: Path, old: PanelRecord | None, inputs: KeyInputs, rt: Runtime, out: Path, force: bool
) -> _Plan:
    """Decide whether ``script``'s panel renders: not when its fast key, or else its key,
    equals the manifest's ``old`` record and every file of that record exists."""
    data = script.read_bytes()
    text = script_text(data.decode("utf-8", errors="replace"))
    fast = fast_key(data, inputs)
    present = old is not None and all((out / image).is_file() for image in old.images)
    if old is not None and present and not force and old.fast_key == fast:
        return _Plan(script, text, fast, old.key, None, old, "")
    subject, _ = load_field(script)
    key = panel_key(data, kernel_digests(kernels_of(subject), rt), inputs)
    if old is not None and present and not force and old.key == key:
        return _Plan(script, text, fast, key, subject, replace(old, fast_key=fast), "")
    return _Plan(script, text, fast, key, subject, None, _why(old, key, present))


def _why(old: PanelRecord | None, key: str, present: bool) -> str:
    """Why a panel renders: "new" (not in the manifest), "changed" (its key), "missing
    file" or "forced"."""
    if old is None:
        return "new"
    if old.key != key:
        return "changed"
    return "forced" if present else "missing file"


# -- kernel builds ----------------------------------------------------------------------------

_POCL_NAME = "Portable Computing Language"
_BUILT = "texlib-gallery-built "  #: a worker's result lines start so (scripts may print)


def _build_kernels(
    todo: Sequence[_Plan], jobs: int | None, rt: Runtime, report: Report | None
) -> dict[str, float]:
    """Build the kernels of the panels ``todo``; return each panel's build time in seconds
    (about 0 for kernels this process has already).

    With PoCL and more than one panel to build, the panels are shared among ``jobs`` worker
    processes (default the CPU count) that time :func:`texlib.precompile` per panel; their
    programs land in PoCL's disk cache, from which this process then loads them. One panel,
    one job or another driver: :func:`texlib.precompile` here, per panel, with ``jobs``.
    """
    need = [p for p in todo if not _built(p, rt)]
    workers = min(jobs or os.cpu_count() or 1, len(need))
    parallel = workers > 1 and rt.queue.device.platform.name == _POCL_NAME
    if report and need:
        many = f" in {workers} processes" if parallel else ""
        report(f"building the kernels of {len(need)} panel{'s' * (len(need) > 1)}{many}")
    times = _build_in_workers(need, workers, rt, report) if parallel else {}
    for plan in todo:
        assert plan.subject is not None  # loaded: it renders
        start = time.perf_counter()
        # after the workers: loads from the disk cache (or builds what a worker did not)
        precompile(kernels_of(plan.subject), jobs=1 if parallel else jobs)
        if plan.name not in times:
            times[plan.name] = time.perf_counter() - start
            if report and any(p is plan for p in need):
                report(f"  {plan.name}: kernels built in {times[plan.name]:.2f} s")
    return times


def _built(plan: _Plan, rt: Runtime) -> bool:
    """Whether this process has every kernel of ``plan``'s panel built already."""
    import numpy as np

    from .graph.render import compile_field

    assert plan.subject is not None  # loaded: it renders
    for field in kernels_of(plan.subject):
        _, gen, _ = compile_field(field, rt, "float32", np.float32)
        if not rt.cache.built(gen.source, gen.options):
            return False
    return True


def _build_in_workers(
    todo: Sequence[_Plan], workers: int, rt: Runtime, report: Report | None
) -> dict[str, float]:
    """Build the panels' kernels in ``workers`` processes (round-robin shares); return the
    build time each reported, by panel name (a panel whose build failed is left out)."""
    from ._runtime.warm import device_index

    platform, device = device_index(rt.queue.device)
    root = str(Path(__file__).resolve().parents[1])
    code = (
        f"import sys; sys.path.insert(0, {root!r}); "
        "from texlib.gallery import _serve_build; _serve_build()"
    )
    names = {str(p.script): p.name for p in todo}
    procs = []
    times: dict[str, float] = {}
    try:
        for i in range(workers):
            share = [str(p.script) for p in todo[i::workers]]
            proc = subprocess.Popen(
                [sys.executable, "-c", code],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                stderr=subprocess.DEVNULL,
                text=True,
            )
            procs.append(proc)
            assert proc.stdin is not None
            proc.stdin.write(json.dumps({"platform": platform, "device": device, "scripts": share}))
            proc.stdin.close()
        for proc in procs:
            assert proc.stdout is not None
            for line in proc.stdout:
                if not line.startswith(_BUILT):
                    continue
                done = json.loads(line[len(_BUILT) :])
                name = names[done["script"]]
                times[name] = float(done["seconds"])
                if report:
                    report(f"  {name}: kernels built in {times[name]:.2f} s")
            proc.wait()
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            if proc.stdout is not None:
                proc.stdout.close()
    return times


def _serve_build() -> None:
    """A worker process: read ``{"platform", "device", "scripts"}`` (JSON) on stdin, build
    each script's kernels on that device with :func:`texlib.precompile` and print its time.
    A script that fails is skipped: the calling process builds it again and reports why."""
    import pyopencl as cl

    request = json.load(sys.stdin)
    device = cl.get_platforms()[request["platform"]].get_devices()[request["device"]]
    context = cl.Context([device])
    for script in request["scripts"]:
        try:
            subject, _ = load_field(script)
            start = time.perf_counter()
            precompile(kernels_of(subject), jobs=1, ctx=context)
            seconds = time.perf_counter() - start
        except Exception:  # any error of the script: the calling process reports it
            continue
        print(_BUILT + json.dumps({"script": script, "seconds": seconds}), flush=True)


# -- renders ----------------------------------------------------------------------------------


def _render_files(
    plan: _Plan, out: Path, size: int, repeats: int, build_seconds: float
) -> PanelRecord:
    """Render ``plan``'s panel ``repeats`` times (timing each) and write its PNGs: the
    panel's image, and for a material its base colour tiled 2x2."""
    import numpy as np

    subject = plan.subject
    assert subject is not None  # loaded: it renders
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        image = render_panel(subject, (size, size))
        times.append(time.perf_counter() - start)
    images = [f"{plan.name}.png"]
    write_image(out / images[0], image)
    material = isinstance(subject, Material)
    if material:
        images.append(f"{plan.name}_tiled.png")
        write_image(out / images[1], np.tile(image[:, :size], (2, 2, 1)))
    # times rounded as the manifest stores them, so that this run's page and the page of a
    # later run that skips the panel read the same numbers (and the page is not rewritten)
    return PanelRecord(
        key=plan.key,
        fast_key=plan.fast_key,
        kind="material" if material else "field",
        images=tuple(images),
        seconds=round(min(times), TIME_DIGITS),
        first_seconds=round(times[0], TIME_DIGITS),
        build_seconds=round(build_seconds, TIME_DIGITS),
        repeats=repeats,
    )


def _panel(plan: _Plan, record: PanelRecord, size: int, rendered: bool) -> Panel:
    """The :class:`Panel` of a planned panel and its (new or recorded) record."""
    wide = record.kind == "material"
    return Panel(
        name=plan.name,
        title=plan.text.title,
        definition=plan.text.definition,
        source=plan.text.code,
        image=record.images[0],
        seconds=record.seconds,
        first_seconds=record.first_seconds,
        build_seconds=record.build_seconds,
        repeats=record.repeats,
        size=size,
        wide=wide,
        tiled=record.images[1] if wide and len(record.images) > 1 else None,
        rendered=rendered,
    )


def _line(i: int, total: int, panel: Panel, why: str) -> str:
    """The progress line of the ``i``-th of ``total`` panels (rendered because ``why``)."""
    head = f"[{i:2d}/{total}] {panel.title or panel.name:30s}"
    if not panel.rendered:
        return f"{head} unchanged, skipped"
    return (
        f"{head} {panel.seconds * 1e3:8.2f} ms (fastest of {panel.repeats}), "
        f"kernels {panel.build_seconds:.2f} s ({why})"
    )


def build_gallery(
    out_dir: str | os.PathLike[str],
    *,
    size: int = 512,
    progress: Report | None = print,
    jobs: int | None = None,
    force: bool = False,
    source_dir: str | os.PathLike[str] | None = None,
    only: Iterable[str] | None = None,
    repeats: int = 3,
) -> list[Panel]:
    """Render the panels that changed to ``out_dir`` and write its ``index.html``.

    Each panel ``NN_name`` becomes ``NN_name.png`` (a material also ``NN_name_tiled.png``);
    ``contact_sheet.png`` and ``index.html`` show them all. A panel whose key (script,
    texlib version, kernel sources, size, device: :mod:`texlib.gallery_keys`) equals the
    one the manifest ``.texlib-gallery.json`` recorded, with its files present, is skipped;
    a build with nothing changed builds no kernel and writes no file.

    Parameters
    ----------
    out_dir : path-like
        Output folder (created if missing).
    size : int
        Side of each square panel in pixels, in [1, 16384].
    progress : callable or None
        Called with one line of text per panel ("unchanged, skipped" or its times), and
        with the kernel builds' progress.
    jobs : int, optional
        Processes that build the kernels of the panels to render, in [1, 256]; default the
        CPU count.
    force : bool
        Render every panel, changed or not.
    source_dir : path-like, optional
        The folder of panel scripts; default :func:`gallery_dir`.
    only : iterable of str, optional
        Render and show just these panels (script stems, e.g. ``"12_marble"``).
    repeats : int
        Renders timed per panel, in [1, 100]; the page shows the fastest.

    Returns
    -------
    list of Panel
        Every panel shown, in order (``rendered`` False for the skipped ones).

    Raises
    ------
    texlib.MissingFileError
        If ``source_dir`` holds no panel script.
    texlib.InvalidArgumentError
        If an argument is out of range, or a name of ``only`` is no panel.
    """
    from ._runtime.context import runtime

    size = check_int("size", size, low=1, high=16384)
    repeats = check_int("repeats", repeats, low=1, high=100)
    jobs = None if jobs is None else check_int("jobs", jobs, low=1, high=256)
    scripts = select_scripts(source_dir, only)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rt = runtime(None)
    inputs = _key_inputs(scripts[0].parent, size, rt)
    manifest = read_manifest(out / MANIFEST, progress)
    plans = [_plan_panel(s, manifest.panels.get(s.stem), inputs, rt, out, force) for s in scripts]
    todo = [p for p in plans if p.record is None]
    build_times = _build_kernels(todo, jobs, rt, progress)
    done = []
    for i, plan in enumerate(plans, 1):
        record = plan.record
        if record is None:
            record = _render_files(plan, out, size, repeats, build_times[plan.name])
            manifest.panels[plan.name] = record
            write_manifest(out / MANIFEST, manifest)  # a stop loses no finished panel
        else:
            manifest.panels[plan.name] = record  # a refreshed fast key
        done.append(_panel(plan, record, size, rendered=plan.record is None))
        if progress:
            progress(_line(i, len(plans), done[-1], plan.why))
    _finish(out, done, manifest, rt)
    return done


def _key_inputs(folder: Path, size: int, rt: Runtime) -> KeyInputs:
    """The inputs every key of a build shares (scripts of ``folder``, ``size`` pixels)."""
    inside = folder.resolve()
    package = Path(__file__).resolve().parent
    return KeyInputs(
        version=_version(),
        size=size,
        device=device_description(rt),
        # installed scripts lie inside the package: their bytes are in their own keys
        code=code_fingerprint(skip=inside if inside.is_relative_to(package) else None),
    )


def _version() -> str:
    """``texlib.__version__`` (imported late: the package imports this module's users)."""
    from . import __version__

    return __version__


def _finish(out: Path, done: Sequence[Panel], manifest: Manifest, rt: Runtime) -> None:
    """Write the contact sheet (when a panel of it changed), the manifest and the page
    (each only when its content changed)."""
    sheet = sheet_key(manifest.panels, [p.name for p in done])
    if sheet != manifest.sheet or not (out / CONTACT_SHEET).is_file():
        write_image(out / CONTACT_SHEET, _contact_sheet([out / p.image for p in done]))
        manifest.sheet = sheet
    write_manifest(out / MANIFEST, manifest)
    facts = rt.facts
    page = index_html(
        done, device=f"{facts.name} ({facts.platform})", version=_version(), sheet=CONTACT_SHEET
    )
    write_text(out / "index.html", page)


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


# -- watching ---------------------------------------------------------------------------------


def _snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    """``(mtime in ns, size in bytes)`` of every panel script in ``folder``, by path."""
    found = {}
    for script in sorted(folder.glob("[0-9]*.py")):
        try:
            stat = script.stat()
        except FileNotFoundError:  # removed meanwhile
            continue
        found[str(script)] = (stat.st_mtime_ns, stat.st_size)
    return found


def watch_gallery(
    out_dir: str | os.PathLike[str],
    *,
    size: int = 512,
    progress: Report | None = print,
    jobs: int | None = None,
    force: bool = False,
    source_dir: str | os.PathLike[str] | None = None,
    only: Iterable[str] | None = None,
    repeats: int = 3,
    stop: Callable[[], bool] | None = None,
    poll: float = 0.5,
) -> int:
    """Build the gallery, then build it again whenever a panel script changes (its
    modification time or size), until ``stop()`` returns True or Ctrl-C.

    A build renders only the panels whose key changed (:func:`build_gallery`). An error in
    a script (one being edited, say) is reported and the watch goes on.

    Parameters
    ----------
    out_dir, size, progress, jobs, source_dir, only, repeats
        As in :func:`build_gallery`.
    force : bool
        Render every panel in the first build.
    stop : callable, optional
        Called before every poll; True ends the watch. Default: watch until Ctrl-C.
    poll : float
        Seconds between two looks at the scripts' modification times, in (0, 60].

    Returns
    -------
    int
        How many builds ran (the first included).
    """
    if not 0 < poll <= 60:
        raise InvalidArgumentError(f"poll must be in (0, 60] seconds, got {poll!r}")
    folder = Path(source_dir) if source_dir is not None else gallery_dir()
    only = None if only is None else ([only] if isinstance(only, str) else list(only))
    build = functools.partial(
        build_gallery,
        out_dir,
        size=size,
        progress=progress,
        jobs=jobs,
        source_dir=folder,
        only=only,
        repeats=repeats,
    )
    builds = 0
    seen: dict[str, tuple[int, int]] | None = None
    try:
        while True:
            current = _snapshot(folder)
            if current != seen:
                seen = current
                _watched_build(functools.partial(build, force=force and builds == 0), progress)
                builds += 1
                if progress:
                    progress(f"watching {len(current)} scripts in {folder} (Ctrl-C stops)")
            if stop is not None and stop():
                break
            time.sleep(poll)
    except KeyboardInterrupt:
        if progress:
            progress("stopped")
    return builds


def _watched_build(build: Callable[[], list[Panel]], report: Report | None) -> None:
    """Run one build of :func:`watch_gallery` and report its result line, or its error."""
    start = time.perf_counter()
    try:
        done = build()
    except Exception as err:  # a script being edited may raise anything: report, go on
        if report:
            report(f"error: {type(err).__name__}: {err}")
        return
    if report:
        rendered = sum(p.rendered for p in done)
        report(f"rendered {rendered} of {len(done)} panels in {time.perf_counter() - start:.1f} s")
