"""Brick (running bond) tiles, composed from graph nodes.

With ``rows`` x ``cols`` bricks across the unit square and each row shifted by ``offset``
bricks more than the row above, a point ``(x, y)`` lies in row ``r = floor(y rows)`` and
brick ``c = floor(x cols + offset r)``, at ``(fu, fv)`` within it (both in [0, 1)). Its
distance to the brick's edge, in texture units, is
``d = min(fu / cols, (1 - fu) / cols, fv / rows, (1 - fv) / rows)``; the mortar is the band
``d < mortar / 2`` along every edge.
"""

from __future__ import annotations

from .._runtime.validate import check_choice, check_int, check_real
from ..errors import InvalidArgumentError
from ..graph import ops
from ..graph.field import Field
from .lattice import check_seed
from .noise import white_noise

__all__ = ["BRICK_OUTPUTS", "bricks"]

BRICK_OUTPUTS = ("mask", "distance", "tile_id", "tile_value", "uv")


def bricks(
    rows: int = 8,
    cols: int = 4,
    *,
    offset: float = 0.5,
    mortar: float = 0.01,
    bevel: float = 0.0,
    seed: int = 0,
    tileable: bool = True,
    output: str = "mask",
) -> Field:
    """Bricks in a running bond: masks, distances, ids, random values or UVs per brick.

    Parameters
    ----------
    rows, cols : int
        Bricks across the unit square vertically and horizontally, each in [1, 65536].
    offset : float
        How many bricks each row is shifted from the row above (0.5: the common running
        bond, 0: stacked). With ``tileable``, ``offset * rows`` must be an integer so the
        pattern repeats over the unit square.
    mortar : float
        Width of the mortar joints in texture units, >= 0 (0.01: a hundredth of the tile).
    bevel : float
        Width in texture units over which ``mask`` rises from 0 at the mortar to 1, >= 0
        (0: a hard edge).
    seed : int
        Seed of ``tile_value``, in [0, 2**32 - 1].
    tileable : bool
        Brick ids and values repeat with the unit square (the ids count bricks modulo
        ``cols`` and rows modulo ``rows``).
    output : {"mask", "distance", "tile_id", "tile_value", "uv"}
        ``mask``: 1 on bricks, 0 in the mortar (bevelled); ``distance``: the signed
        distance to the mortar in texture units (positive on bricks); ``tile_id``: the
        brick's index ``row * cols + column``; ``tile_value``: a uniform random value in
        [0, 1) per brick; ``uv``: the 2-channel position ``(fu, fv)`` within the brick.

    Returns
    -------
    Field

    Raises
    ------
    texlib.InvalidArgumentError, texlib.ArgumentTypeError
        For parameters out of range, or a tileable pattern whose rows do not repeat.

    Examples
    --------
    >>> import texlib as tl
    >>> wall = tl.bricks(2, 2, mortar=0.2)  # 2 x 2 bricks, joints a fifth of the square
    >>> wall.render((8, 8))[2].tolist()  # a row through the first course of bricks
    [0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0]
    >>> tl.bricks(2, 2, output="tile_id").render((4, 8))[:, ::2].tolist()
    [[0.0, 0.0, 1.0, 1.0], [0.0, 0.0, 1.0, 1.0], [2.0, 3.0, 3.0, 2.0], [2.0, 3.0, 3.0, 2.0]]
    """
    rows = check_int("rows", rows, low=1, high=1 << 16)
    cols = check_int("cols", cols, low=1, high=1 << 16)
    offset = check_real("offset", offset)
    mortar = check_real("mortar", mortar, low=0.0)
    bevel = check_real("bevel", bevel, low=0.0)
    seed = check_seed(seed)
    check_choice("output", output, BRICK_OUTPUTS)
    if not isinstance(tileable, bool):
        raise InvalidArgumentError(f"tileable must be True or False, got {tileable!r}")
    if tileable and not (offset * rows).is_integer():
        raise InvalidArgumentError(
            f"offset * rows must be an integer for a tileable wall (the rows repeat over the "
            f"unit square), got offset={offset!r}, rows={rows}"
        )
    x, y = ops.coords()
    v = y * rows
    r = ops.floor(v)
    u = x * cols + offset * r
    c = ops.floor(u)
    fu, fv = u - c, v - r
    if output == "uv":
        return ops.stack(fu, fv)
    if output in ("tile_id", "tile_value"):
        if tileable:  # the brick's place in the repeating unit square
            c = c - cols * ops.floor(c / cols)
            r = r - rows * ops.floor(r / rows)
        if output == "tile_id":
            return r * cols + c
        return white_noise(scale=1.0, seed=seed, at=(c + 0.5, r + 0.5))
    d = ops.minimum(ops.minimum(fu, 1 - fu) * (1.0 / cols), ops.minimum(fv, 1 - fv) * (1.0 / rows))
    inside = d - mortar / 2
    if output == "distance":
        return inside
    if bevel > 0:
        return ops.smoothstep(0.0, bevel, inside)
    return inside > 0
