"""The ``texlib`` command: ``info``, ``gallery`` and ``render``."""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

__all__ = ["main"]


def _size(text):
    try:
        cols, rows = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must look like 1024x768, got {text!r}") from None
    if cols < 1 or rows < 1:
        raise argparse.ArgumentTypeError(f"size must be positive, got {text!r}")
    return rows, cols


def _region(text):
    try:
        values = tuple(float(v) for v in text.split(","))
    except ValueError:
        values = ()
    if len(values) != 4:
        raise argparse.ArgumentTypeError(f"region must be x0,y0,x1,y1, got {text!r}")
    return values


def _pocl_cache_dir():
    if os.environ.get("POCL_CACHE_DIR"):
        return os.environ["POCL_CACHE_DIR"]
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "pocl", "kcache")


def cmd_info(_args):
    """Print the device texlib uses and what it can do."""
    from ._runtime.context import runtime
    from ._runtime.device import list_devices
    from ._runtime.programs import kernels_dir

    facts = runtime().facts
    print(f"platform        {facts.platform}")
    print(f"device          {facts.name}")
    print(f"OpenCL version  {facts.version}")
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
    return 0


def cmd_gallery(args):
    """Render every gallery panel and the index page."""
    from .gallery import build_gallery

    start = time.perf_counter()
    done = build_gallery(args.out, size=args.size)
    print(
        f"wrote {len(done)} panels and {Path(args.out) / 'index.html'} "
        f"in {time.perf_counter() - start:.1f} s"
    )
    return 0


def cmd_render(args):
    """Render the field a Python file defines."""
    from .errors import InvalidArgumentError
    from .gallery import build_progress, load_field
    from .graph.precompile import precompile
    from .io import write_image

    field, _ = load_field(args.file)
    precompile([field], precision=args.precision, jobs=1, progress=build_progress(print))
    start = time.perf_counter()
    if args.tiled or args.pyramid:
        from .io import write_tiled

        if args.bits is not None:
            raise InvalidArgumentError("--bits applies to plain images; --tiled stores float")
        write_tiled(
            args.output,
            field,
            shape=args.size,
            region=args.region,
            tile=args.tile,
            pyramid=args.pyramid,
            precision=args.precision,
        )
        seconds = time.perf_counter() - start
        what = "tiled, with MIP levels" if args.pyramid else "tiled"
        print(f"wrote {args.output} ({args.size[1]}x{args.size[0]} {what}, {seconds:.1f} s)")
        return 0
    image = field.render(args.size, region=args.region, precision=args.precision)
    seconds = time.perf_counter() - start
    write_image(args.output, image, bits=args.bits)
    print(f"wrote {args.output} ({args.size[1]}x{args.size[0]}, {seconds * 1e3:.1f} ms)")
    return 0


def build_parser():
    """The argument parser of the ``texlib`` command."""
    parser = argparse.ArgumentParser(
        prog="texlib", description="Procedural textures as fused OpenCL kernels."
    )
    sub = parser.add_subparsers(dest="command", required=True)
    info = sub.add_parser("info", help="show the OpenCL device and its capabilities")
    info.set_defaults(run=cmd_info)
    gallery = sub.add_parser("gallery", help="render the gallery panels and index.html")
    gallery.add_argument("--out", default="gallery-out", help="output folder (gallery-out)")
    gallery.add_argument("--size", type=int, default=512, help="panel side in pixels (512)")
    gallery.set_defaults(run=cmd_gallery)
    render = sub.add_parser("render", help="render the `field` a Python file defines")
    render.add_argument("file", help="a Python file that defines `field`")
    render.add_argument(
        "-o", "--output", required=True, help="image file: .png, .tif/.tiff or .exr"
    )
    render.add_argument(
        "--size", type=_size, default=(1024, 1024), help="WIDTHxHEIGHT in pixels (1024x1024)"
    )
    render.add_argument(
        "--region",
        type=_region,
        default=None,
        help="x0,y0,x1,y1 in texture coordinates (the unit square)",
    )
    render.add_argument("--precision", choices=("float32", "fast", "float64"), default="float32")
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
    render.set_defaults(run=cmd_render)
    return parser


def main(argv=None):
    """Run the ``texlib`` command; returns the exit status."""
    from .errors import TexlibError

    args = build_parser().parse_args(argv)
    try:
        return args.run(args)
    except (TexlibError, ValueError, TypeError, OSError) as err:
        print(f"texlib {args.command}: error: {err}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
