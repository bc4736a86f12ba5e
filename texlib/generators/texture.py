"""Images inside the field graph: bilinear texture lookup as a field node."""

from __future__ import annotations

from collections.abc import Sequence
from typing import cast

import numpy as np

from .._runtime.validate import check_real
from ..errors import ArgumentTypeError, InvalidArgumentError
from ..graph.codegen import Emitter, Val
from ..graph.field import Arity, Field, Packed, Refs
from ..graph.ops import as_field, coords
from ..image.border import Border, border_mode

__all__ = ["texture"]


class Texture(Field):
    """Bilinear lookup of an image at texture coordinates (``kernels/field/texture.cl``)."""

    includes = ("field/texture.cl",)

    def __init__(
        self, image: np.ndarray, mode: Border, cval: float, at: tuple[Field, Field]
    ) -> None:
        self.image = image
        self.mode, self.cval = mode, cval
        self.inputs = at
        self.channels = image.shape[2]
        # differentiated numerically (bilinear taps have no derivative at texel edges): a
        # quarter texel, inside the texel a point lies in more often than not
        self.derivative_step = 0.25 / max(image.shape[0], image.shape[1])

    def key(self) -> tuple[object, ...]:
        # the image's shape is compiled in (its sizes index the taps); its values are not
        return ("texture", self.image.shape, int(self.mode))

    def arity(self) -> Arity:
        return Arity(reals=1, buffers=1)  # cval, the image

    def pack(self) -> Packed:
        return Packed(reals=(self.cval,), buffers=(self.image,))

    def emit(self, em: Emitter, inputs: Sequence[Val], refs: Refs) -> Val:
        rows, cols, channels = self.image.shape
        u, v = (em.as_coord(a.kind, a.exprs[0]) for a in inputs)
        out = em.fresh()
        em.line(f"realv {out}[{channels}];")
        em.line(
            f"tl_texture_bilinear({refs.buffers[0]}, {rows}, {cols}, {channels}, "
            f"{int(self.mode)}, (real_t){refs.reals[0]}, {u}, {v}, {out});"
        )
        return Val("real", tuple(f"{out}[{k}]" for k in range(channels)))

    def interval(
        self, inputs: Sequence[Sequence[tuple[float, float]]]
    ) -> list[tuple[float, float]]:
        # bilinear taps are convex weights of texels (and of cval, outside the image)
        planes = self.image.reshape(-1, self.image.shape[2]).astype(np.float64)
        lows, highs = np.nanmin(planes, axis=0), np.nanmax(planes, axis=0)
        if self.mode == Border.CONSTANT:
            lows, highs = np.minimum(lows, self.cval), np.maximum(highs, self.cval)
        return [(float(lo), float(hi)) for lo, hi in zip(lows, highs, strict=True)]

    def describe(self) -> str:
        rows, cols, channels = self.image.shape
        return f"texture({rows}x{cols}x{channels}, mode={self.mode.name.lower()!r})"


def texture(
    image: np.typing.ArrayLike,
    *,
    mode: str | Border = "wrap",
    cval: float = 0.0,
    at: tuple[Field | float, ...] | None = None,
) -> Field:
    """An image as a field: bilinear lookup at texture coordinates (docs/lectures.md, Resampling).

    Pixel ``(r, c)`` of the image sits at texture coordinates ``((c + 0.5) / cols,
    (r + 0.5) / rows)``, the convention of every texlib render, so ``texture(img).render(
    img.shape[:2])`` returns ``img``. Between pixel centres the lecture notes' bilinear formula
    ``T(a,b) = (1-dx)(1-dy)T[i,j] + dx(1-dy)T[i+1,j] + (1-dx)dy T[i,j+1] + dx dy T[i+1,j+1]``
    interpolates.

    Parameters
    ----------
    image : array_like
        ``(rows, cols)`` or ``(rows, cols, channels)`` with 1-4 channels; float (used as is)
        or uint8/uint16 (scaled to [0, 1]).
    mode : {"wrap", "reflect", "mirror", "nearest", "constant"}
        Border mode outside the image, with scipy.ndimage's meanings (``wrap`` tiles; see
        :mod:`texlib.filters` for the other libraries' names).
    cval : float
        The value outside the image for ``mode="constant"``.
    at : tuple of 2 fields or numbers, optional
        Where to look up (texture coordinates), default ``(x, y)``: pass a warped position
        to distort the image, e.g. ``at=(x + 0.05 * perlin(scale=8), y)``.

    Returns
    -------
    Field
        ``channels`` channels (1 for a 2-D image).

    Notes
    -----
    A lookup gathers its four taps pixel by pixel, so it costs more than a noise octave.
    The image is a kernel argument: a new image of the same
    shape does not rebuild.

    Examples
    --------
    >>> import numpy as np, texlib as tl
    >>> img = np.random.default_rng(0).random((8, 8)).astype(np.float32)
    >>> bool(np.allclose(tl.texture(img).render((8, 8)), img))
    True
    """
    array = np.asarray(image)
    if array.dtype.kind not in "fu":
        raise ArgumentTypeError(f"image must be a float, uint8 or uint16 array, got {array.dtype}")
    if array.ndim == 2:
        array = array[:, :, None]
    if array.ndim != 3 or not 1 <= array.shape[2] <= 4 or 0 in array.shape:
        raise InvalidArgumentError(
            f"image must be (rows, cols) or (rows, cols, 1-4 channels) and non-empty, got "
            f"shape {np.shape(image)}"
        )
    if array.dtype.kind == "u":
        if array.dtype not in (np.uint8, np.uint16):
            raise ArgumentTypeError(
                f"image must be a float, uint8 or uint16 array, got {array.dtype}"
            )
        array = array.astype(np.float32) / np.iinfo(array.dtype).max
    array = np.ascontiguousarray(array, dtype=np.float32)
    mode = border_mode(mode)
    cval = check_real("cval", cval)
    if at is None:
        at = coords()
    else:
        if not isinstance(at, (tuple, list)) or len(at) != 2:
            raise InvalidArgumentError(f"at must be a pair (u, v) of fields or numbers, got {at!r}")
        at = tuple(as_field(a, f"at[{i}]") for i, a in enumerate(at))
        for i, a in enumerate(at):
            if a.channels != 1:
                raise InvalidArgumentError(f"at[{i}] must be a 1-channel field, got {a.channels}")
    # at is coords() or the checked pair above
    return Texture(array, mode, cval, cast("tuple[Field, Field]", tuple(at)))
