"""Patterns built from the field API: the lecture notes' formula panels.

The formulas are stated in docs/lectures.md, Formula panels. Each is an ordinary field
expression (see its ``describe()``), so it fuses with anything else.
"""

from __future__ import annotations

from .._runtime.validate import check_real
from ..graph.field import Field
from ..graph.ops import coords, sin
from .lattice import check_seed
from .noise import perlin

__all__ = ["bands", "marble"]


def bands(*, frequency: float = 50.0) -> Field:
    """Sine bands across x: ``(1 + sin(frequency * x)) / 2``, in [0, 1].

    Parameters
    ----------
    frequency : float
        Angular frequency in radians per unit of x (finite); the lecture notes' panel uses 50.

    Examples
    --------
    >>> import texlib as tl
    >>> img = tl.bands(frequency=50).render((4, 256))
    >>> bool(img.min() >= 0 and img.max() <= 1)
    True
    """
    frequency = check_real("frequency", frequency)
    x, _ = coords()
    return (1 + sin(frequency * x)) / 2


def marble(*, frequency: float = 50.0, scale: float = 5.0, seed: int = 0) -> Field:
    """Marble: ``(1 + sin(frequency * ((x + noise(scale x, scale y)) / 2))) / 2``, in [0, 1].

    The lecture notes' marble (docs/lectures.md, Formula panels) with
    ``noise = perlin(scale=scale, seed=seed)``: bands across x whose phase the noise bends.

    Parameters
    ----------
    frequency : float
        Angular frequency of the bands (finite); the lecture notes use 50.
    scale : float
        Lattice cells of the distorting noise across the unit square (> 0); the lecture notes
        use 5.
    seed : int
        Seed of the noise, in [0, 2**32 - 1].

    Examples
    --------
    >>> import texlib as tl
    >>> tl.marble(seed=7).render((32, 32)).shape
    (32, 32)
    """
    frequency = check_real("frequency", frequency)
    seed = check_seed(seed)
    x, _ = coords()
    return (1 + sin(frequency * ((x + perlin(scale=scale, seed=seed)) / 2))) / 2
