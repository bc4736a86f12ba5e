"""The ``texlib`` command: ``info``, ``gallery``, ``render`` and ``atlas``."""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, cast

from .errors import InvalidArgumentError

if TYPE_CHECKING:
    from .graph.field import Field
    from .surface.material import Material

__all__ = ["main"]


def _size(text: str) -> tuple[int, int]:
    try:
        cols, rows = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 1024x768, got {text!r}") from None
    if cols < 1 or rows < 1:
        raise argparse.ArgumentTypeError(f"size must be positive, got {text!r}")
    return rows, cols


def _region(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 4:
        raise argparse.ArgumentTypeError(f"region must be x0,y0,x1,y1, got {text!r}")
    return values


def _pocl_cache_dir() -> str:
    if os.environ.get("POCL_CACHE_DIR"):
        return os.environ["POCL_CACHE_DIR"]
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "pocl", "kcache")


def cmd_info(args: argparse.Namespace) -> int:
    """Print the device texlib uses and what it can do; with --check, build a kernel on it."""
    from ._runtime.context import runtime
    from ._runtime.device import list_devices, pocl_target_cpu
    from ._runtime.programs import kernels_dir

    rt = runtime()
    facts = rt.facts
    print(f"platform        {facts.platform} ({rt.context.devices[0].platform.version.strip()})")
    print(f"device          {facts.name}")
    print(f"OpenCL version  {facts.version}")
    target = pocl_target_cpu(facts.version)
    if target:
        print(f"compiles for    {target} (the LLVM CPU name of PoCL's kernels)")
    print(
        f"fp64            {'yes' if facts.fp64 else 'no'} (coordinates in "
        f"{'double' if facts.fp64 else 'float: no huge-coordinate guarantee'})"
    )
    print(
        f"vector width    {facts.vector_width} pixels per work-item (float), "
        f"{facts.vector_width_double} (double), {facts.grid_rows} rows per grid work-item"
    )
    print(f"zero-copy       {'yes' if facts.host_unified_memory else 'no'}")
    if facts.platform == "Portable Computing Language":
        print(f"kernel cache    {_pocl_cache_dir()} (PoCL's; set POCL_CACHE_DIR to move it)")
    else:
        print("kernel cache    the OpenCL driver's own (texlib memoises programs per context)")
    print(f"kernel sources  {kernels_dir()}")
    others = [f"{p}:{d} {pn} / {dn}" for p, d, pn, dn in list_devices()]
    print("devices         " + "\n                ".join(others))
    if args.check:
        return _check_build()
    return 0


def _check_build() -> int:
    """Build and run one small field on the default device: 0 when it works, else 1."""
    import numpy as np

    from .errors import TexlibError
    from .generators.noise import perlin

    try:
        values = perlin(scale=4.0, seed=1).render((8, 8))
    except TexlibError as err:
        print(f"check           FAILED\n{err}", file=sys.stderr)
        return 1
    if not np.all(np.isfinite(values)):
        print("check           FAILED: the kernel ran but wrote non-finite values", file=sys.stderr)
        return 1
    print("check           ok (built and ran a Perlin field)")
    return 0


def _reporter(args: argparse.Namespace) -> Callable[[str], None] | None:
    """Progress lines for a long command: printed on a terminal, silent when piped or with
    ``--quiet`` (the result line is printed either way, unless ``--quiet``)."""
    if args.quiet or not sys.stdout.isatty():
        return None
    return print


def cmd_gallery(args: argparse.Namespace) -> int:
    """Render the gallery panels that changed (all with ``--force``) and the index page;
    with ``--watch``, again whenever a panel script changes, until Ctrl-C."""
    from .gallery import build_gallery, watch_gallery

    if args.watch:
        # a watch is looked at: its lines are printed even when piped (not with --quiet)
        report = None if args.quiet else print
        watch_gallery(args.out, size=args.size, progress=report, jobs=args.jobs, force=args.force)
        return 0
    start = time.perf_counter()
    done = build_gallery(
        args.out, size=args.size, progress=_reporter(args), jobs=args.jobs, force=args.force
    )
    if not args.quiet:
        rendered = sum(p.rendered for p in done)
        print(
            f"wrote {rendered} panels ({len(done) - rendered} unchanged, skipped) and "
            f"{Path(args.out) / 'index.html'} in {time.perf_counter() - start:.2f} s"
        )
    return 0


def _square_cells(
    size: tuple[int, int], region: tuple[float, float, float, float] | None, stretch: bool
) -> tuple[float, float, float, float] | None:
    """The region of a render of ``size = (rows, cols)``: ``region`` if given; else the unit
    square on the short axis, grown on the long one so cells stay square (``stretch``: the
    unit square whatever the shape)."""
    if region is not None or stretch:
        return region
    rows, cols = size
    if cols >= rows:
        return (0.0, 0.0, cols / rows, 1.0)
    return (0.0, 0.0, 1.0, rows / cols)


def cmd_render(args: argparse.Namespace) -> int:
    """Render the field a Python file defines."""
    from .gallery import build_progress, kernels_of, render_panel
    from .graph.precompile import precompile
    from .io import write_image
    from .surface.material import Material

    subject = _load_user_field(args.file, args.traceback)
    report = _reporter(args)
    precompile(
        kernels_of(subject), precision=args.precision, jobs=1, progress=build_progress(report)
    )
    region = _square_cells(args.size, args.region, args.stretch)
    start = time.perf_counter()
    if isinstance(subject, Material):
        if args.tiled or args.pyramid:
            raise InvalidArgumentError(
                "a material renders to a plain image (its colour, normal map and lit sphere); "
                "save its maps with Material.save"
            )
        field: Field | None = None
    else:
        field = subject
    if field is not None and (args.tiled or args.pyramid):
        from .io import write_tiled

        if args.bits is not None:
            raise InvalidArgumentError("--bits applies to plain images; --tiled stores float")
        write_tiled(
            args.output,
            field,
            shape=args.size,
            region=region,
            tile=args.tile,
            pyramid=args.pyramid,
            precision=args.precision,
            progress=report is not None,
        )
        seconds = time.perf_counter() - start
        what = "tiled, with MIP levels" if args.pyramid else "tiled"
        if not args.quiet:
            print(f"wrote {args.output} ({args.size[1]}x{args.size[0]} {what}, {seconds:.1f} s)")
        return 0
    image = render_panel(subject, args.size, region=region, precision=args.precision)
    seconds = time.perf_counter() - start
    write_image(args.output, image, bits=args.bits)
    if not args.quiet:
        print(f"wrote {args.output} ({args.size[1]}x{args.size[0]}, {seconds * 1e3:.1f} ms)")
    return 0


class UserFileError(Exception):
    """An error in the user's field file, already worded for the terminal."""


def _load_user_field(path: str, traceback_wanted: bool) -> Field | Material:
    """Run the user's Python file and return its ``material`` if it defines one, else its
    ``field``; its own errors are reported at its own line (``--traceback`` lets them
    through whole)."""
    import runpy
    import traceback

    from .gallery import field_of
    from .surface.material import Material

    source = Path(path)
    if not source.exists():
        raise UserFileError(f"{path}: no such file")
    if source.is_dir():
        raise UserFileError(f"{path}: is a directory, not a Python file")
    try:
        namespace = runpy.run_path(str(source), run_name="__texlib_field__")
    except SyntaxError as err:
        if traceback_wanted:
            raise
        line = (err.text or "").rstrip()
        where = f"{path}:{err.lineno}" if err.lineno else str(path)
        shown = f"\n    {line.strip()}" if line else ""
        raise UserFileError(f"{where}: SyntaxError: {err.msg}{shown}") from None
    except Exception as err:
        if traceback_wanted:
            raise
        frames = [f for f in traceback.extract_tb(err.__traceback__) if f.filename == str(source)]
        where = f"{path}:{frames[-1].lineno}" if frames else str(path)
        shown = f"\n    {frames[-1].line}" if frames and frames[-1].line else ""
        raise UserFileError(f"{where}: {type(err).__name__}: {err}{shown}") from None
    material = namespace.get("material")
    if isinstance(material, Material):
        return material
    return field_of(namespace, path)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``texlib`` command."""
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="texlib", description="Procedural textures as fused OpenCL kernels."
    )
    parser.add_argument("--version", action="version", version=f"texlib {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    info = sub.add_parser("info", help="show the OpenCL device and its capabilities")
    info.add_argument(
        "--check",
        action="store_true",
        help="also build and run a small kernel; exit 1 if the device cannot",
    )
    info.set_defaults(run=cmd_info)
    gallery = sub.add_parser(
        "gallery",
        help="render the gallery panels and index.html",
        description="Render the gallery panels and index.html. Only the panels whose script, "
        "kernel sources, size, device or texlib version changed are rendered again (the keys "
        "are in OUT/.texlib-gallery.json).",
    )
    gallery.add_argument("--out", default="gallery-out", help="output folder (gallery-out)")
    gallery.add_argument("--size", type=int, default=512, help="panel side in pixels (512)")
    gallery.add_argument("--force", action="store_true", help="render every panel, changed or not")
    gallery.add_argument(
        "--jobs",
        type=int,
        default=None,
        help="processes that build the kernels of the panels to render (the CPU count)",
    )
    gallery.add_argument(
        "--watch",
        action="store_true",
        help="keep running: render a panel again whenever its script changes (Ctrl-C stops)",
    )
    gallery.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    gallery.set_defaults(run=cmd_gallery)
    render = sub.add_parser(
        "render",
        help="render the `field` a Python file defines",
        description="Render the `field` a Python file defines into an image file. Sizes are "
        "WIDTHxHEIGHT, as image tools write them; the Python API takes (rows, cols).",
    )
    render.add_argument("file", help="a Python file that defines `field`")
    render.add_argument(
        "-o", "--output", required=True, help="image file: .png, .tif/.tiff or .exr"
    )
    render.add_argument(
        "--size",
        type=_size,
        default=(1024, 1024),
        help="WIDTHxHEIGHT in pixels (1024x1024); a non-square size keeps cells square: the "
        "region is the unit square on the short axis and grows on the long one",
    )
    render.add_argument(
        "--region",
        type=_region,
        default=None,
        help="x0,y0,x1,y1 in texture coordinates (default: see --size)",
    )
    render.add_argument(
        "--stretch",
        action="store_true",
        help="map the unit square onto any size (cells stretch with the aspect ratio)",
    )
    render.add_argument(
        "--precision",
        choices=("float32", "fast", "float64"),
        default="float32",
        help="float32 (default; exact rounding, coordinates in double), fast (relaxed math, "
        "about 1e-6) or float64 (everything in double)",
    )
    render.add_argument(
        "--bits",
        type=int,
        default=None,
        help="bits per channel (PNG 8/16, TIFF 8/16/32, EXR 16/32)",
    )
    render.add_argument(
        "--tiled",
        action="store_true",
        help="stream a tiled file in bands (.exr, .tif or .zarr; sizes beyond memory)",
    )
    render.add_argument(
        "--pyramid", action="store_true", help="with --tiled: add the MIP levels down to 1x1"
    )
    render.add_argument("--tile", type=int, default=512, help="with --tiled: tile side (512)")
    render.add_argument("-q", "--quiet", action="store_true", help="print nothing but errors")
    render.add_argument(
        "--traceback",
        action="store_true",
        help="show the whole traceback of an error in the field file",
    )
    render.set_defaults(run=cmd_render)
    from .atlas.spec import add_command as add_atlas_command

    add_atlas_command(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``texlib`` command; returns the exit status."""
    from .errors import TexlibError

    args = build_parser().parse_args(argv)
    try:
        # run: the cmd_* function the subcommand's set_defaults stored (each returns an int)
        return cast(int, args.run(args))
    except UserFileError as err:
        print(f"texlib {args.command}: error: {err}", file=sys.stderr)
        return 1
    except (TexlibError, ValueError, TypeError, OSError) as err:
        if getattr(args, "traceback", False):
            raise
        print(f"texlib {args.command}: error: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
