"""Border modes: how images extend past their edges, with one meaning everywhere in texlib.

The names are scipy.ndimage's (:class:`Border`; kernels ``kernels/common/border.cl``).
Extending ``a b c d``:

============  ======================  ==============  =======================  ==========
texlib        extension               numpy.pad       OpenCV                   GL sampler
============  ======================  ==============  =======================  ==========
``reflect``   ``d c b a | a b c d``   ``symmetric``   ``BORDER_REFLECT``       MIRRORED_REPEAT
``mirror``    ``d c b | a b c d``     ``reflect``     ``BORDER_REFLECT_101``   --
``nearest``   ``a a a | a b c d``     ``edge``        ``BORDER_REPLICATE``     CLAMP_TO_EDGE
``wrap``      ``b c d | a b c d``     ``wrap``        ``BORDER_WRAP``          REPEAT
``constant``  ``k k k | a b c d``     ``constant``    ``BORDER_CONSTANT``      CLAMP_TO_BORDER
============  ======================  ==============  =======================  ==========

scikit-image's filters use scipy's names; ``skimage.transform`` uses numpy's (its
``reflect`` is texlib's ``mirror``). OpenCV's default is ``mirror``, scipy's and texlib's is
``reflect``. OpenCV refuses ``BORDER_WRAP`` in GaussianBlur and Sobel; here ``wrap`` runs at
the speed of every other mode, so tileable textures stay tileable.
"""

from __future__ import annotations

import enum

import numpy as np

from ..errors import InvalidArgumentError

__all__ = ["MODES", "Border", "border_index", "border_mode"]


class Border(enum.IntEnum):
    """Border modes (the ``TL_BORDER_*`` values of ``kernels/common/border.cl``).

    Names and meanings are scipy.ndimage's; see the module docstring for the equivalents in
    numpy, OpenCV and GL.
    """

    REFLECT = 0  #: ``d c b a | a b c d | d c b a`` (edge sample repeated)
    MIRROR = 1  #: ``d c b | a b c d | c b a`` (edge sample not repeated)
    NEAREST = 2  #: ``a a a | a b c d | d d d``
    WRAP = 3  #: ``b c d | a b c d | a b c`` (periodic)
    CONSTANT = 4  #: ``k k k | a b c d | k k k`` (``cval``)


#: The accepted mode names, in :class:`Border` order.
MODES = tuple(m.name.lower() for m in Border)

_ALIASES = {
    "symmetric": "reflect (numpy's 'symmetric', OpenCV's BORDER_REFLECT)",
    "edge": "nearest (numpy's 'edge', OpenCV's BORDER_REPLICATE)",
    "replicate": "nearest (OpenCV's BORDER_REPLICATE)",
    "reflect_101": "mirror (OpenCV's BORDER_REFLECT_101, numpy's 'reflect')",
    "reflect101": "mirror (OpenCV's BORDER_REFLECT_101, numpy's 'reflect')",
    "grid-wrap": "wrap",
    "grid-mirror": "reflect",
    "grid-constant": "constant",
    "periodic": "wrap",
    "clamp": "nearest",
}


def border_mode(mode: object) -> Border:
    """Return ``mode`` (a name from :data:`MODES` or a :class:`Border`) as a :class:`Border`.

    Raises
    ------
    ValueError
        If ``mode`` is not one of scipy.ndimage's names; another library's name for a mode
        gets a message naming texlib's.
    """
    if isinstance(mode, Border):
        return mode
    if isinstance(mode, str):
        key = mode.lower()
        if key in MODES:
            return Border[key.upper()]
        if key in _ALIASES:
            raise InvalidArgumentError(
                f"mode={mode!r} is not a texlib mode name; texlib uses scipy.ndimage's names: "
                f"use {_ALIASES[key]}"
            )
    listed = ", ".join(repr(m) for m in MODES)
    raise InvalidArgumentError(f"mode must be one of {listed}, got {mode!r}")


def border_index(index: np.typing.ArrayLike, n: int, mode: object) -> np.ndarray:
    """NumPy twin of ``tl_border_index``: map indices to ``[0, n)`` under ``mode``.

    Parameters
    ----------
    index : array_like of int
        Any integers.
    n : int
        Length of the axis, >= 1.
    mode : str or Border

    Returns
    -------
    numpy.ndarray of int64
        The index each one reads; -1 where ``mode`` is ``constant`` and the index lies
        outside ``[0, n)``.
    """
    mode = border_mode(mode)
    i = np.asarray(index, dtype=np.int64)
    inside = (i >= 0) & (i < n)
    if mode == Border.NEAREST or (mode == Border.MIRROR and n == 1):
        out = np.clip(i, 0, n - 1)
    elif mode == Border.CONSTANT:
        out = np.where(inside, i, -1)
    elif mode == Border.WRAP:
        out = np.mod(i, n)
    elif mode == Border.MIRROR:
        p = 2 * n - 2
        m = np.mod(i, p)
        out = np.where(m >= n, p - m, m)
    else:
        p = 2 * n
        m = np.mod(i, p)
        out = np.where(m >= n, p - 1 - m, m)
    return np.where(inside, i, out)
