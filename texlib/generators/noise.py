"""Lattice noises as field generators: Perlin gradient noise, value noise, white noise.

Every generator evaluates at the lattice position ``scale * at`` (``at`` defaults to the
texture coordinates ``(x, y)``, so ``scale`` is the number of lattice cells across the unit
square: the lecture notes' ``noise(5x, 5y)`` is ``perlin(scale=5)``). Hashing, interpolation
and octave rules are defined exactly in ``docs/noise_spec.md``; ``tests/reference/noise.py``
is a float64 NumPy implementation of that page and the tests hold the kernels to it.
"""

from __future__ import annotations

from .._runtime.validate import check_choice
from ..graph.field import Field
from .lattice import Generator, check_at, check_lattice

__all__ = ["perlin", "value_noise", "white_noise"]


def perlin(
    *,
    scale: float = 1.0,
    seed: int = 0,
    tileable: bool = False,
    at: tuple[Field | float, ...] | None = None,
) -> Field:
    """Improved Perlin gradient noise (quintic fade), 2D or 3D.

    Parameters
    ----------
    scale : float
        Lattice cells per unit of ``at`` (> 0); the lattice position is ``scale * at``.
    seed : int
        In [0, 2**32 - 1].
    tileable : bool
        Periodic with period 1 in each component of ``at`` (``scale`` must be an integer).
    at : tuple of 2 or 3 fields or numbers, optional
        Where to evaluate, in texture coordinates; default ``(x, y)``. Three components give
        3D noise (e.g. ``at=(x, y, 0.5)`` is a slice).

    Returns
    -------
    Field
        1 channel, signed, in [-1, 1]. 2D: the exact maximum is 1 (eight gradients of length
        sqrt(2), all four corners pointing at the cell centre), mean 0, standard deviation
        0.305. 3D: the raw sum's exact maximum, 1.0363538, is divided out, so ``|n| <= 1``;
        standard deviation 0.261. 0 at every lattice point, C2 everywhere.

    Raises
    ------
    ValueError, TypeError
        For a non-finite or non-positive scale, a seed outside [0, 2**32 - 1], a non-integer
        scale with ``tileable=True``, or an ``at`` that is not 2 or 3 one-channel values.

    Notes
    -----
    Improved Perlin noise (Perlin 2002, "Improving Noise"), the lecture notes' "10x10
    Gradient (Perlin)" panel and the ``noise(5x, 5y)`` of their formula panels
    (docs/lectures.md, Noise and Formula panels); definition ``docs/noise_spec.md`` section
    4. Measured max error against the float64 reference with ``precision="float32"`` (5
    seeds, 5 scales, near the origin and at lattice positions near 1e9): 3.0e-7 (2D),
    2.1e-7 (3D).

    Examples
    --------
    >>> import texlib as tl
    >>> tl.perlin(scale=10, seed=1).render((64, 64)).shape
    (64, 64)
    """
    scale, seed = check_lattice(scale, seed, tileable)
    return Generator(
        "perlin", "tl_perlin{d}", "noise/gradient.cl", check_at(at), scale, seed, tileable
    )


def value_noise(
    *,
    scale: float = 1.0,
    seed: int = 0,
    interp: str = "bilinear",
    tileable: bool = False,
    at: tuple[Field | float, ...] | None = None,
) -> Field:
    """Value noise: hashed lattice values in [-1, 1) interpolated between cells.

    Parameters
    ----------
    scale, seed, tileable, at
        As in :func:`perlin`.
    interp : {"bilinear", "bicubic"}
        ``"bilinear"`` (trilinear in 3D): linear weights, C0, exactly linear along lattice
        lines, output in [-1, 1). ``"bicubic"`` (tricubic in 3D): Catmull-Rom (Keys, a = -0.5)
        convolution over the 4x4 (4x4x4) surrounding lattice values, C1 and interpolating;
        its overshoot bound is 1.25 per axis (sum of ``|weights|`` at t = 0.5), and the sum is
        divided by 1.25**2 (1.25**3) so the output lies in [-1, 1].

    Returns
    -------
    Field
        1 channel, signed, in [-1, 1].

    Notes
    -----
    The lecture notes' "10x10 Bilinear" and "10x10 Bicubic"
    panels (docs/lectures.md, Noise; bicubic: Catmull-Rom, Keys 1981 cubic convolution);
    ``docs/noise_spec.md`` section 5. Measured max error against the float64 reference
    (float32 mode, near the origin and near 1e9): 2.1e-7 (bilinear), 2.4e-7 (bicubic),
    1.8e-7 (trilinear), 2.1e-7 (tricubic).

    Examples
    --------
    >>> import texlib as tl
    >>> tl.value_noise(scale=10, interp="bicubic").render((8, 8)).dtype
    dtype('float32')
    """
    check_choice("interp", interp, ("bilinear", "bicubic"))
    scale, seed = check_lattice(scale, seed, tileable)
    function = "tl_value{d}_linear" if interp == "bilinear" else "tl_value{d}_cubic"
    return Generator("value", function, "noise/value.cl", check_at(at), scale, seed, tileable)


def white_noise(
    *,
    scale: float = 1.0,
    seed: int = 0,
    tileable: bool = False,
    at: tuple[Field | float, ...] | None = None,
) -> Field:
    """White ("pure") noise: one uniform value in [0, 1) per lattice cell.

    ``scale`` equal to the render's side gives one independent value per pixel. The values
    are multiples of 2**-24, so float32 results equal the float64 reference exactly (max
    error 0, also near 1e9).

    Parameters
    ----------
    scale, seed, tileable, at
        As in :func:`perlin`.

    Returns
    -------
    Field
        1 channel in [0, 1), constant inside each lattice cell.

    Notes
    -----
    The lecture notes' "Pure noise" panel
    (docs/lectures.md, Noise); ``docs/noise_spec.md`` section 6.

    Examples
    --------
    >>> import texlib as tl
    >>> img = tl.white_noise(scale=16).render((16, 16))
    >>> bool(img.min() >= 0 and img.max() < 1)
    True
    """
    scale, seed = check_lattice(scale, seed, tileable)
    return Generator("white", "tl_white{d}", "noise/white.cl", check_at(at), scale, seed, tileable)
