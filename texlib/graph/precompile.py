"""Build the kernels of many fields at once, in parallel processes (atlases, galleries)."""

from __future__ import annotations

from collections.abc import Callable, Iterable

import numpy as np

from .._runtime.context import ContextArg, runtime
from .._runtime.memory import opencl_operation
from .._runtime.validate import check_int
from .._runtime.warm import build_programs
from ..errors import ArgumentTypeError
from . import codegen
from .field import Field
from .render import compile_field

__all__ = ["precompile"]


@opencl_operation("precompile")
def precompile(
    fields: Iterable[Field],
    *,
    jobs: int | None = None,
    precision: str = "float32",
    dtype: np.typing.DTypeLike = np.float32,
    ctx: ContextArg = None,
    progress: Callable[[int, int], None] | None = None,
) -> int:
    """Build the kernels that rendering ``fields`` needs, several programs at a time.

    A cold build takes a few hundred milliseconds of one CPU core per graph structure. With
    PoCL, programs are built in ``jobs`` processes at once (this one included) and land in
    PoCL's disk cache, from which this process then loads them in tens of milliseconds; on
    other devices they are built here, one after another. Either way, later renders of these
    fields (with these ``precision`` and ``dtype``) build nothing.

    Parameters
    ----------
    fields : iterable of Field
        The fields to prepare. Fields of equal structure share one program; programs this
        context already has are skipped.
    jobs : int, optional
        Processes, in [1, 256]; default the CPU count.
    precision, dtype, ctx
        As in :meth:`texlib.Field.render`.
    progress : callable, optional
        Called as ``progress(done, total)`` after each program is ready.

    Returns
    -------
    int
        How many programs were built.

    Raises
    ------
    TypeError
        If an item of ``fields`` is not a Field.
    KernelBuildError
        If a program fails to build.

    Examples
    --------
    >>> import texlib as tl
    >>> fields = [tl.fbm(tl.perlin(scale=4, seed=s), octaves=5) for s in range(3)]
    >>> tl.precompile(fields, jobs=1) <= 1  # one structure: at most one program
    True
    """
    jobs = None if jobs is None else check_int("jobs", jobs, low=1, high=256)
    rt = runtime(ctx)
    specs = []
    for i, field in enumerate(fields):
        if not isinstance(field, Field):
            raise ArgumentTypeError(
                f"fields[{i}] must be a texlib Field, got {type(field).__name__}"
            )
        _, gen, _ = compile_field(field, rt, precision, dtype)
        if not rt.cache.built(gen.source, gen.options):
            specs.append(codegen.program_spec(gen))
    return build_programs(rt, specs, jobs=jobs, progress=progress)
