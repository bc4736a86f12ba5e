"""Rectangle packing for texture atlases: slots of given sizes placed on as few, as small
pages as the packers can make.

The packers follow the algorithms of J. Jylänki, *A Thousand Ways to Pack the Bin - A
Practical Approach to Two-Dimensional Rectangle Bin Packing* (2010):

``maxrects-bssf``, ``maxrects-bl``, ``maxrects-baf``
    MaxRects: the free space is kept as the list of every maximal free rectangle (they may
    overlap). A slot goes to the top-left corner of the free rectangle that scores best:
    the smallest leftover along its shorter side (*best short side fit*, ties by the longer
    side), the smallest bottom edge ``y + height`` (*bottom-left*, ties by ``x``), or the
    smallest leftover area (*best area fit*, ties by the short side). Every free rectangle
    the slot overlaps is split into the up to four maximal pieces around it, and pieces
    contained in another free rectangle are dropped. The free rectangles live in NumPy
    arrays: scoring, splitting and the containment pruning are vectorised.
``skyline-bl``
    Skyline bottom-left with a waste map: the packed region is bounded by a skyline (the
    filled depth of every column span); a slot rests on it where its bottom edge
    ``y + height`` is smallest (ties by ``x``), and the gaps it leaves under itself are kept
    as free rectangles (the waste map, a guillotine sub-packer) that later slots try first.
``guillotine-bssf``
    Guillotine: disjoint free rectangles; a slot goes to the best short side fit, and the
    rest of that free rectangle is cut in two along its shorter axis (a free rectangle
    wider than tall is cut vertically, else horizontally); free rectangles are not merged.

Each packer places the slots one by one in one of the orders of :data:`SORT_ORDERS`, into
a bin of a given size; :func:`pack_page` is one such run. :func:`pack_rects` searches the
bin sizes (and the packers and orders), crops every page to its slots and keeps the
smallest total page area.

Coordinates are texels with the origin at a page's top-left corner, ``x`` to the right and
``y`` down. Every choice (the free rectangle, the orientation, the order of the slots, the
packer) is broken by fixed rules and by name, so equal inputs give equal layouts.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

# absolute imports: pytest --doctest-modules may import this file without its package
from texlib._runtime.validate import check_choice, check_int, check_items
from texlib.errors import ArgumentTypeError, InvalidArgumentError

__all__ = ["HEURISTICS", "SORT_ORDERS", "Layout", "Placement", "pack_page", "pack_rects"]

#: Every accepted ``heuristic``: ``"best"`` (all packers, the smallest result) and the packers.
HEURISTICS: tuple[str, ...] = (
    "best",
    "maxrects-bssf",
    "maxrects-bl",
    "maxrects-baf",
    "skyline-bl",
    "guillotine-bssf",
)
_PACKERS = HEURISTICS[1:]

#: The slot orders the packers are fed in, largest first by: area, longer side, perimeter,
#: width, height, shorter side (ties by the other measures, then by name).
SORT_ORDERS: tuple[str, ...] = ("area", "max-side", "perimeter", "width", "height", "min-side")

MAX_SIDE = 1 << 16  # the largest max_size, texels

_Size = tuple[int, int]
_Slot = tuple[int, int, int, int, bool]  # x, y, width, height, rotated
_Int64s = npt.NDArray[np.int64]


@dataclass(frozen=True)
class Placement:
    """Where one slot lies.

    Attributes
    ----------
    name : str
        The slot's name (a key of ``sizes``).
    page : int
        Index of its page in :attr:`Layout.pages`.
    x, y : int
        Column of its left edge and row of its top edge on the page, texels (``y`` down).
    width, height : int
        Its size as placed (after any rotation), texels.
    rotated : bool
        Whether it is turned by 90 degrees: ``width`` and ``height`` are the input's
        height and width.
    """

    name: str
    page: int
    x: int
    y: int
    width: int
    height: int
    rotated: bool


@dataclass(frozen=True)
class Layout:
    """Pages and the place of every slot on them.

    Attributes
    ----------
    pages : tuple of (int, int)
        ``(width, height)`` of every page, texels.
    placements : dict of str to Placement
        Every input name, in sorted-name order.
    method : str
        The packer and slot order that made it, ``"<packer>/<order>"`` (for example
        ``"maxrects-bssf/area"``); pages made by different ones list theirs in page order,
        joined by ``"+"``.
    """

    pages: tuple[tuple[int, int], ...]
    placements: dict[str, Placement]
    method: str

    @property
    def occupancy(self) -> float:
        """The slots' total area over the pages' total area, in (0, 1]."""
        used = sum(p.width * p.height for p in self.placements.values())
        return used / sum(w * h for w, h in self.pages)


# ---- MaxRects ----------------------------------------------------------------------------------


def _needs(sizes: Sequence[_Size], fill: bool) -> list[int]:
    """Per position in ``sizes``, the free area below which packing can stop there: the
    least slot area from there on (``fill``), else the total (or it cannot succeed)."""
    need = [0] * (len(sizes) + 1)
    if fill:
        need[-1] = 1 << 40
    for j in range(len(sizes) - 1, -1, -1):
        w, h = sizes[j]
        need[j] = min(need[j + 1], w * h) if fill else need[j + 1] + w * h
    return need


_BIG = 1 << 17  # weight of a primary score over a secondary one (sides are <= 2**16)
_DEAD = 1 << 24  # the x of a removed free rectangle: it fits, overlaps and contains nothing
# free rectangles are columns (x0, y0, -x1, -y1); _KEEP[j, c]: coordinate j of child c
# (left, top, right, bottom of the placed slot) is its parent's, else the slot's edge
_KEEP = np.array([[j != p for p in (2, 3, 0, 1)] for j in range(4)])[:, :, None]
_MAXRECTS_SCORES = {"maxrects-bssf": 0, "maxrects-bl": 1, "maxrects-baf": 2}


def _maxrects(
    sizes: Sequence[_Size], width: int, height: int, kind: int, rotate: bool, fill: bool
) -> list[_Slot | None]:
    """MaxRects into one ``width`` x ``height`` page; ``kind``: 0 BSSF, 1 BL, 2 BAF.

    Returns the slot of every size in order, ``None`` for one that does not fit; without
    ``fill`` it stops at the first that does not fit (a shorter list).
    """
    cap = 64
    g: _Int64s = np.full((4, cap), _DEAD, dtype=np.int64)
    g[:, 0] = (0, 0, -width, -height)
    x0s = g[0]
    n = live = 1  # columns in use, and those not removed
    out: list[_Slot | None] = []
    and_reduce, or_reduce = np.logical_and.reduce, np.logical_or.reduce
    max_reduce, maximum, minimum, where = np.maximum.reduce, np.maximum, np.minimum, np.where
    array, u64 = np.array, np.uint64
    # every size as given and turned, (2 orientations, 2, 1), to add to the free sizes
    shapes = np.empty((len(sizes), 2, 2, 1), dtype=np.int64)
    if sizes:
        shapes[:, 0, :, 0] = sizes
        shapes[:, 1, :, 0] = shapes[:, 0, ::-1, 0]
    need, free = _needs(sizes, fill), width * height
    for j, (w, h) in enumerate(sizes):
        if free < need[j]:  # nothing more fits (fill), or not all that is left
            if fill:
                out.extend([None] * (len(sizes) - j))
            return out
        t = g[:2, :n] + g[2:, :n]  # minus the free widths and heights
        both = rotate and w != h
        # how much the slot overhangs each free rectangle: it fits where both are <= 0
        if both:  # row 0 as given, row 1 turned; ties prefer row 0
            d = t + shapes[j]
            d0, d1 = d[:, 0], d[:, 1]
        else:
            d = t + shapes[j, 0]
            d0, d1 = d[0], d[1]
        over = maximum(d0, d1)
        if kind == 0:  # short side leftover, then long side leftover (negative: no fit)
            key = over * -_BIG
            key -= minimum(d0, d1)
        elif kind == 1:  # bottom edge, then x
            base = g[1, :n] * _BIG + g[0, :n]
            bottom = shapes[j, :, 1] * _BIG if both else h * _BIG
            key = where(over <= 0, base + bottom, -1)
        else:  # leftover area, then short side leftover
            key = where(over <= 0, (t[0] * t[1] - w * h) * _BIG - over, -1)
        flat = key.ravel()
        best = int(flat.view(u64).argmin())  # a negative key is a huge unsigned one
        if flat[best] < 0:
            if not fill:
                return out
            out.append(None)
            continue
        if best >= n:
            i, pw, ph, turned = best - n, h, w, True
        else:
            i, pw, ph, turned = best, w, h, False
        x, y = g.item(0, i), g.item(1, i)
        out.append((x, y, pw, ph, turned))
        free -= w * h
        x1, y1 = x + pw, y + ph
        edges = array((x1, y1, -x, -y, x, y, -x1, -y1))
        q = edges[:4, None]
        # per free rectangle, the largest of (x0 - x1', y0 - y1', x' - x1, y' - y1): < 0 where
        # it overlaps the slot; == 0 where it only touches it, the only old rectangles that
        # can contain a child (a child spans its parent's rows or columns across the slot)
        gap = max_reduce(g[:, :n] - q, axis=0)
        hit = (gap < 0).nonzero()[0]
        k = hit.shape[0]
        parents = g.take(hit, axis=1)
        x0s[hit] = _DEAD
        live -= k
        # the four children of each parent (kind-major), and which are not empty
        valid = (parents < edges[4:, None]).ravel()
        kids = where(_KEEP, parents[:, None, :], q[:, :, None]).reshape(4, 4 * k)
        touch = (gap == 0).nonzero()[0]
        t_count = touch.shape[0]
        others = np.concatenate((g.take(touch, axis=1), kids), axis=1) if t_count else kids
        # inside[i, j]: kid i lies in rectangle j; children of distinct parents are never
        # equal (the parents would contain one another), so only the diagonal is trivial
        inside = and_reduce(kids[:, :, None] >= others[:, None, :], axis=0)
        inside.reshape(-1)[t_count :: t_count + 4 * k + 1] = False
        kids = kids.compress(valid > or_reduce(inside, axis=1), axis=1)
        m = kids.shape[1]
        if n + m > cap:
            kept = g[:, :n].compress(g[0, :n] != _DEAD, axis=1)
            n = kept.shape[1]
            cap = max(64, 2 * (n + m))
            g = np.full((4, cap), _DEAD, dtype=np.int64)
            g[:, :n] = kept
            x0s = g[0]
        g[:, n : n + m] = kids
        n += m
        live += m
        if n > 2 * live + 16:  # drop the removed columns
            kept = g[:, :n].compress(g[0, :n] != _DEAD, axis=1)
            n = kept.shape[1]
            g[:, :n] = kept
            g[0, n:] = _DEAD
    return out


# ---- Guillotine --------------------------------------------------------------------------------


class _Guillotine:
    """Disjoint free rectangles, columns ``(x, y, width, height)``; a removed one has width
    ``-_DEAD``. Best short side fit; the rest of the chosen rectangle is cut along its
    shorter axis."""

    __slots__ = ("g", "live", "n")

    def __init__(self) -> None:
        self.g: _Int64s = np.full((4, 32), -_DEAD, dtype=np.int64)
        self.n = 0
        self.live = 0

    def add(self, x: int, y: int, w: int, h: int) -> None:
        """Add the free rectangle ``(x, y, w, h)``."""
        if self.n == self.g.shape[1]:
            kept = self.g[:, : self.n].compress(self.g[2, : self.n] != -_DEAD, axis=1)
            self.n = kept.shape[1]
            self.g = np.full((4, max(32, 2 * (self.n + 1))), -_DEAD, dtype=np.int64)
            self.g[:, : self.n] = kept
        self.g[:, self.n] = (x, y, w, h)
        self.n += 1
        self.live += 1

    def insert(self, w: int, h: int, rotate: bool) -> _Slot | None:
        """Place a ``w`` x ``h`` slot (or turned, with ``rotate``), else ``None``."""
        if not self.live:
            return None
        g, n = self.g, self.n
        if rotate and w != h:
            d = g[None, 2:, :n] - np.array((w, h, h, w)).reshape(2, 2, 1)
            lo, hi = np.minimum(d[:, 0], d[:, 1]), np.maximum(d[:, 0], d[:, 1])
        else:
            dw, dh = g[2, :n] - w, g[3, :n] - h
            lo, hi = np.minimum(dw, dh), np.maximum(dw, dh)
        key = lo * _BIG
        key += hi  # negative where it does not fit
        flat = key.ravel()
        best = int(flat.view(np.uint64).argmin())
        if flat[best] < 0:
            return None
        i, pw, ph, turned = (best - n, h, w, True) if best >= n else (best, w, h, False)
        fx, fy, fw, fh = g[:, i].tolist()
        cut_across = fw <= fh  # the cut runs across the shorter axis
        bw, bh = (fw if cut_across else pw), fh - ph
        rw, rh = fw - pw, (ph if cut_across else fh)
        if bw > 0 and bh > 0:
            g[:, i] = (fx, fy + ph, bw, bh)
        else:
            g[2, i] = -_DEAD
            self.live -= 1
        if rw > 0 and rh > 0:
            self.add(fx + pw, fy, rw, rh)
        if self.n > 2 * self.live + 16:
            kept = self.g[:, : self.n].compress(self.g[2, : self.n] != -_DEAD, axis=1)
            self.n = kept.shape[1]
            self.g[:, : self.n] = kept
            self.g[2, self.n :] = -_DEAD
        return fx, fy, pw, ph, turned


def _guillotine(
    sizes: Sequence[_Size], width: int, height: int, rotate: bool, fill: bool
) -> list[_Slot | None]:
    """Guillotine BSSF with shorter-axis cuts into one page (returns as :func:`_maxrects`)."""
    rects = _Guillotine()
    rects.add(0, 0, width, height)
    out: list[_Slot | None] = []
    need, free = _needs(sizes, fill), width * height
    for j, (w, h) in enumerate(sizes):
        if free < need[j]:  # nothing more fits (fill), or not all that is left
            if fill:
                out.extend([None] * (len(sizes) - j))
            return out
        slot = rects.insert(w, h, rotate)
        if slot is None and not fill:
            return out
        out.append(slot)
        if slot is not None:
            free -= w * h
    return out


# ---- Skyline -----------------------------------------------------------------------------------


def _skyline(
    sizes: Sequence[_Size], width: int, height: int, rotate: bool, fill: bool
) -> list[_Slot | None]:
    """Skyline bottom-left with a waste map into one page (returns as :func:`_maxrects`).

    The skyline is a list of segments ``xs[i] .. xs[i] + ws[i]`` filled down to row
    ``ys[i]``; a slot rests on the deepest segment under it.
    """
    xs, ys, ws = [0], [0], [width]
    waste = _Guillotine()
    out: list[_Slot | None] = []
    need, free = _needs(sizes, fill), width * height
    for j, (w, h) in enumerate(sizes):
        if free < need[j]:  # nothing more fits (fill), or not all that is left
            if fill:
                out.extend([None] * (len(sizes) - j))
            return out
        slot = waste.insert(w, h, rotate)
        if slot is not None:
            out.append(slot)
            free -= w * h
            continue
        best_far = height + 1  # the best slot's bottom edge; it must be <= height
        best = (0, 0, 0, 0, 0, False)  # segment, x, y, width, height, turned
        shapes = ((w, h, False), (h, w, True)) if rotate and w != h else ((w, h, False),)
        count = len(xs)
        for sw, sh, turned in shapes:
            if sw > width:
                continue
            for i in range(count):
                x = xs[i]
                end = x + sw
                if end > width:
                    break
                y = ys[i]
                reach = x + ws[i]
                j = i + 1
                while reach < end and y + sh < best_far:
                    if ys[j] > y:
                        y = ys[j]
                    reach += ws[j]
                    j += 1
                if y + sh < best_far:
                    best_far = y + sh
                    best = (i, x, y, sw, sh, turned)
        if best_far > height:
            if not fill:
                return out
            out.append(None)
            continue
        i, x, y, sw, sh, turned = best
        out.append((x, y, sw, sh, turned))
        free -= w * h
        end = x + sw
        j = i
        while j < len(xs) and xs[j] < end:  # the gaps under the slot go to the waste map
            seg_end = min(xs[j] + ws[j], end)
            if ys[j] < y:
                waste.add(xs[j], ys[j], seg_end - xs[j], y - ys[j])
            j += 1
        last = j - 1  # the last segment under the slot; its part right of the slot stays
        tail_x, tail_w = end, xs[last] + ws[last] - end
        new_x, new_y, new_w = [x], [y + sh], [sw]
        if tail_w > 0:
            new_x.append(tail_x)
            new_y.append(ys[last])
            new_w.append(tail_w)
        xs[i:j], ys[i:j], ws[i:j] = new_x, new_y, new_w
        # merge neighbours at the same depth
        k = max(i - 1, 0)
        stop = min(i + 2, len(xs) - 1)
        while k < stop:
            if ys[k] == ys[k + 1]:
                ws[k] += ws[k + 1]
                del xs[k + 1], ys[k + 1], ws[k + 1]
                stop -= 1
            else:
                k += 1
    return out


_Packer = Callable[[Sequence[_Size], int, int, bool, bool], "list[_Slot | None]"]


def _packer(name: str) -> _Packer:
    """The function packing one page with the packer ``name``."""
    if name in _MAXRECTS_SCORES:
        kind = _MAXRECTS_SCORES[name]
        return lambda s, w, h, r, f: _maxrects(s, w, h, kind, r, f)
    return _skyline if name == "skyline-bl" else _guillotine


_PACK = {name: _packer(name) for name in _PACKERS}
# packers whose layout does not depend on the page height while the slots fit
_HEIGHT_FREE = frozenset({"maxrects-bl", "skyline-bl"})


# ---- slot orders and page sides ----------------------------------------------------------------

_ORDER_KEYS: dict[str, Callable[[int, int], tuple[int, ...]]] = {
    "area": lambda w, h: (-w * h, -max(w, h), -min(w, h)),
    "max-side": lambda w, h: (-max(w, h), -min(w, h)),
    "perimeter": lambda w, h: (-(w + h), -max(w, h)),
    "width": lambda w, h: (-w, -h),
    "height": lambda w, h: (-h, -w),
    "min-side": lambda w, h: (-min(w, h), -max(w, h)),
}


@dataclass(frozen=True)
class _Sides:
    """The page sides allowed: multiples of ``step`` (powers of two with ``pot``), up to
    ``top``, the largest allowed side."""

    pot: bool
    step: int
    top: int

    def up(self, v: int) -> int:
        """The smallest allowed side >= ``v`` (may exceed ``top``)."""
        if self.pot:
            return max(self.step, 1 << max(v - 1, 0).bit_length())
        return -(-v // self.step) * self.step

    def down(self, v: int) -> int:
        """The largest allowed side <= ``v``, or 0 if none."""
        if self.pot:
            side = 1 << (v.bit_length() - 1) if v > 0 else 0
            return side if side >= self.step else 0
        return v // self.step * self.step


def _sides(max_size: int, power_of_two: bool, multiple_of: int) -> _Sides:
    if power_of_two and multiple_of & (multiple_of - 1):
        raise InvalidArgumentError(
            f"multiple_of must be a power of two when power_of_two is True (no other divides "
            f"a power of two), got {multiple_of}"
        )
    sides = _Sides(power_of_two, multiple_of, 0)
    top = sides.down(max_size)
    if top == 0:
        raise InvalidArgumentError(
            f"no page side up to max_size={max_size} is a multiple of multiple_of="
            f"{multiple_of}{' and a power of two' if power_of_two else ''}"
        )
    return _Sides(power_of_two, multiple_of, top)


# ---- the search over packers, orders and page sizes --------------------------------------------

# the (packer, order) pairs "best" tries without and with rotation, in this order: the best
# page so far bounds the bins the later ones try, so the strongest go first (measured on
# sprites, glyphs, power-of-two tiles and long thin slots; the other pairs rarely won)
_BEST: dict[bool, tuple[tuple[str, str], ...]] = {
    False: (
        ("maxrects-bl", "height"),
        ("maxrects-baf", "area"),
        ("maxrects-bssf", "perimeter"),
        ("maxrects-bssf", "max-side"),
        ("skyline-bl", "height"),
        ("guillotine-bssf", "max-side"),
        ("maxrects-baf", "max-side"),
        ("skyline-bl", "max-side"),
        ("guillotine-bssf", "height"),
    ),
    True: (
        ("maxrects-bssf", "max-side"),
        ("maxrects-bl", "min-side"),
        ("guillotine-bssf", "height"),
        ("maxrects-bl", "max-side"),
        ("maxrects-bssf", "perimeter"),
        ("maxrects-baf", "max-side"),
        ("skyline-bl", "min-side"),
        ("guillotine-bssf", "max-side"),
        ("skyline-bl", "max-side"),
    ),
}

# a named packer tries every order, the strongest first (the same measurements)
_ORDERS: dict[bool, dict[str, tuple[str, ...]]] = {
    False: {
        "maxrects-bssf": ("max-side", "perimeter", "area", "height", "width", "min-side"),
        "maxrects-bl": ("height", "max-side", "perimeter", "area", "min-side", "width"),
        "maxrects-baf": ("max-side", "perimeter", "area", "height", "min-side", "width"),
        "skyline-bl": ("height", "max-side", "perimeter", "area", "min-side", "width"),
        "guillotine-bssf": ("max-side", "perimeter", "area", "height", "width", "min-side"),
    },
    True: {
        "maxrects-bssf": ("max-side", "perimeter", "area", "width", "height", "min-side"),
        "maxrects-bl": ("min-side", "max-side", "height", "perimeter", "width", "area"),
        "maxrects-baf": ("max-side", "perimeter", "area", "min-side", "width", "height"),
        "skyline-bl": ("min-side", "max-side", "perimeter", "height", "width", "area"),
        "guillotine-bssf": ("max-side", "perimeter", "area", "height", "min-side", "width"),
    },
}

# widths tried for a page with free aspect, as multiples of the square root of the slot area
_WIDTH_FACTORS = (1.0, 1.2, 0.85)
# the first bin heights tried, over the area bound; the bisection stops at this fraction
_SLACKS = (1.08, 1.2, 1.5, 2.0, 3.0, None)  # None: the largest page
_TOLERANCE = 0.004
# a combo that fails to beat the best page, leaving more than this fraction of the slot area
# unplaced, is not tried at the other widths nor in the second pass
_CLOSE = 0.015


@dataclass
class _Page:
    """A packed page: its size, the packer and order, and (item index, slot) pairs."""

    width: int
    height: int
    combo: int
    slots: list[tuple[int, _Slot]]


class _Search:
    """Packs ``items`` (``(w, h)`` in name order) with the ``(packer, order)`` combos."""

    def __init__(
        self,
        items: Sequence[_Size],
        combos: Sequence[tuple[str, str]],
        sides: _Sides,
        rotate: bool,
        square: bool,
    ) -> None:
        self.items, self.combos, self.sides = items, combos, sides
        self.rotate, self.square = rotate, square
        self.left = 0  # the slot area the last failed run left unplaced
        self.orders: dict[str, list[int]] = {}
        for _, order in combos:
            if order not in self.orders:
                key = _ORDER_KEYS[order]
                self.orders[order] = sorted(range(len(items)), key=lambda i: key(*items[i]))
        self._subset: Sequence[int] = ()
        self._queues: dict[str, tuple[list[int], list[_Size]]] = {}

    def _queue(self, order: str, subset: Sequence[int]) -> tuple[list[int], list[_Size]]:
        """The items of ``subset`` in ``order``: their indices and sizes."""
        if subset is not self._subset:
            self._subset, self._queues = subset, {}
        if order not in self._queues:
            chosen = set(subset)
            idx = [i for i in self.orders[order] if i in chosen]
            self._queues[order] = idx, [self.items[i] for i in idx]
        return self._queues[order]

    def run(
        self, combo: int, subset: Sequence[int], width: int, height: int, fill: bool
    ) -> list[tuple[int, _Slot]] | None:
        """``(item, slot)`` of the items of ``subset`` packed into ``width`` x ``height``
        with ``combo``: all of them (else ``None``), or with ``fill`` those that fit."""
        packer, order = self.combos[combo]
        idx, sizes = self._queue(order, subset)
        slots = _PACK[packer](sizes, width, height, self.rotate, fill)
        if len(slots) < len(idx):  # stopped at a slot that did not fit
            self.left = sum(w * h for w, h in sizes[len(slots) :])
            return None
        return [(i, s) for i, s in zip(idx, slots, strict=True) if s is not None]

    def _page(self, combo: int, slots: list[tuple[int, _Slot]]) -> _Page:
        """The page holding ``slots``: their bounding box rounded up to allowed sides."""
        bw = max(s[0] + s[2] for _, s in slots)
        bh = max(s[1] + s[3] for _, s in slots)
        pw, ph = self.sides.up(bw), self.sides.up(bh)
        if self.square:
            pw = ph = max(pw, ph)
        return _Page(pw, ph, combo, slots)

    def _bounds(self, subset: Sequence[int]) -> tuple[int, int, int]:
        """Total area, and the least page width and height that can hold ``subset``."""
        area = sum(self.items[i][0] * self.items[i][1] for i in subset)
        if self.rotate:
            least = max(min(self.items[i]) for i in subset)
            return area, least, least
        return (
            area,
            max(self.items[i][0] for i in subset),
            max(self.items[i][1] for i in subset),
        )

    def one_page(self, subset: Sequence[int]) -> _Page | None:
        """The smallest single page found for ``subset``, or ``None`` if none holds it.

        Two passes over the combos: square bins, then (unless the page is square) bins of
        three widths around the square root of the slot area, so a free page is never larger
        than the square one. Every combo, for every bin width (a square's side), bisects the
        bin height: the first bin is the largest that could beat the best page so far
        (before there is one: the first of a few growing slacks over the area bound that
        holds the slots), and the bisection stops within ``_TOLERANCE`` of the height. A
        combo tries the width of the best page first; the other widths, and the second pass,
        only if it came close to the best page (within ``_CLOSE`` of the slot area).
        """
        sides, top, square = self.sides, self.sides.top, self.square
        area, min_w, min_h = self._bounds(subset)
        if max(sides.up(min_w), sides.up(min_h)) > top or area > top * top:
            return None
        least = sides.up(max(min_w, min_h, math.isqrt(area - 1) + 1))  # a square's side
        passes = [[0]]  # 0: a square bin, its side bisected
        if not square:  # then bins of widths around the square root of the area
            root = math.sqrt(area)
            widths = []
            for f in _WIDTH_FACTORS:
                w = min(max(sides.up(math.ceil(root * f)), sides.up(min_w)), top)
                if w not in widths:
                    widths.append(w)
            passes.append(widths)
        best: _Page | None = None
        best_width = 0  # the bin width that gave the best page

        def attempt(combo: int, width: int, height: int) -> _Page | None:
            nonlocal best, best_width
            slots = self.run(combo, subset, width if width else height, height, False)
            if slots is None:
                return None
            page = self._page(combo, slots)
            if best is None or page.width * page.height < best.width * best.height:
                best, best_width = page, width
            return page

        far: set[int] = set()  # the combos far from the best page: not tried again
        for combo, widths in ((c, ws) for ws in passes for c in range(len(self.combos))):
            if combo in far:
                continue
            height_free = self.combos[combo][0] in _HEIGHT_FREE
            tried = sorted(widths, key=lambda w: w != best_width)
            for width in tried:
                lo = sides.up(max(min_h, -(-area // width))) if width else least
                if lo > top:
                    continue
                if best is not None:
                    limit = best.width * best.height - 1
                    hi = min(top, sides.down(limit // width if width else math.isqrt(limit)))
                    if hi < lo:
                        continue
                    page = attempt(combo, width, hi)
                    if page is None and self.left > _CLOSE * area:
                        far.add(combo)  # the other widths are not tried
                        break
                else:  # the first page: growing slacks up to the largest page
                    page = None
                    for slack in _SLACKS:
                        hi = top if slack is None else min(top, sides.up(math.ceil(lo * slack)))
                        page = attempt(combo, width, hi)
                        if page is not None or hi == top:
                            break
                if page is None or (height_free and width):
                    continue
                hi = sides.down(min(page.height if width else max(page.width, page.height), hi) - 1)
                while lo <= hi and hi - lo > _TOLERANCE * hi:
                    mid = max(sides.down((lo + hi) // 2), lo)
                    page = attempt(combo, width, mid)
                    if page is None:
                        lo = sides.up(mid + 1)
                    else:
                        hi = sides.down(
                            min(page.height if width else max(page.width, page.height), mid) - 1
                        )
        if best is None and not square:  # the widths tried were too narrow
            for combo in range(len(self.combos)):
                if attempt(combo, top, top) is not None:
                    break
        return best

    def full_page(self, subset: Sequence[int]) -> _Page:
        """A largest page holding as much slot area of ``subset`` as a combo fits on it."""
        best: _Page | None = None
        best_area = -1
        top = self.sides.top
        for combo in range(len(self.combos)):
            slots = self.run(combo, subset, top, top, True)
            assert slots  # with fill, the slots that do not fit are left out
            placed = sum(s[2] * s[3] for _, s in slots)
            if placed > best_area:
                best, best_area = self._page(combo, slots), placed
        assert best is not None
        return best

    def pages(self) -> list[_Page]:
        """Every item on pages: full pages while they do not fit one, then the smallest."""
        left = list(range(len(self.items)))
        pages: list[_Page] = []
        while left:
            page = self.one_page(left)
            if page is None:
                page = self.full_page(left)
            pages.append(page)
            placed = {i for i, _ in page.slots}
            left = [i for i in left if i not in placed]
        return pages


# ---- the public functions ----------------------------------------------------------------------


def _check_flag(name: str, value: object) -> bool:
    if not isinstance(value, bool):
        raise ArgumentTypeError(f"{name} must be True or False, got {value!r}")
    return value


def _check_sizes(sizes: object) -> tuple[list[str], list[_Size]]:
    """Names in sorted order and their ``(width, height)``, checked."""
    if not isinstance(sizes, Mapping):
        raise ArgumentTypeError(
            f"sizes must be a mapping of name to (width, height), got {type(sizes).__name__}"
        )
    if not sizes:
        raise InvalidArgumentError("sizes must hold at least one slot, got an empty mapping")
    for name in sizes:
        if not isinstance(name, str):
            raise ArgumentTypeError(
                f"sizes must be keyed by str names, got {type(name).__name__} {name!r}"
            )
    names = sorted(sizes)
    items = []
    for name in names:
        pair = check_items(
            f"sizes[{name!r}]", sizes[name], 2, "a pair (width, height) of positive integers"
        )
        w = check_int(f"sizes[{name!r}] width", pair[0], low=1)
        h = check_int(f"sizes[{name!r}] height", pair[1], low=1)
        items.append((w, h))
    return names, items


def _layout(names: Sequence[str], pages: Sequence[_Page], methods: Sequence[str]) -> Layout:
    by_name: dict[str, Placement] = {}
    for number, page in enumerate(pages):
        for i, (x, y, w, h, turned) in page.slots:
            by_name[names[i]] = Placement(names[i], number, x, y, w, h, turned)
    used = list(dict.fromkeys(methods))
    return Layout(
        pages=tuple((p.width, p.height) for p in pages),
        placements={name: by_name[name] for name in names},
        method="+".join(used),
    )


def pack_rects(
    sizes: Mapping[str, tuple[int, int]],
    *,
    max_size: int = 4096,
    heuristic: str = "best",
    rotate: bool = False,
    power_of_two: bool = False,
    multiple_of: int = 1,
    square: bool = False,
) -> Layout:
    """Pack named slots onto the fewest, smallest pages.

    Each packer is run into bins of searched sizes: square bins whose side is bisected,
    then (unless ``square``) bins three widths around the square root of the slot area wide
    whose height is bisected; a page is the bounding box of the slots in its bin, rounded
    up to the allowed sides, and the smallest page area wins (a free page is never larger
    than the square one). Slots that do not fit one ``max_size`` page go on several: every
    page but the last holds as much slot area as a packer fits on a largest page, the last
    is made as small as its slots allow.

    Parameters
    ----------
    sizes : mapping of str to (int, int)
        ``(width, height)`` of every slot in texels, each >= 1. Slots may touch each other
        and the page edges: add gutters and alignment to the sizes beforehand.
    max_size : int
        The largest page side in texels, in [1, 65536].
    heuristic : str
        One of :data:`HEURISTICS`. ``"best"`` tries every packer with the slot orders of
        :data:`SORT_ORDERS` that served it best on measured slot sets (nine pairs, with
        and without rotation) and keeps the smallest total page area, then the pair tried
        first. A packer's name tries that packer with all six orders (so it may now and then
        find a slightly smaller page than ``"best"``, and takes longer).
    rotate : bool
        Allow slots turned by 90 degrees (:attr:`Placement.rotated`).
    power_of_two : bool
        Page sides are powers of two.
    multiple_of : int
        Page sides are multiples of this, texels, in [1, ``max_size``] (a power of two with
        ``power_of_two``).
    square : bool
        Pages are square.

    Returns
    -------
    Layout
        The pages and every slot's place, the same for the same ``sizes`` in any order.

    Raises
    ------
    texlib.InvalidArgumentError
        For an empty ``sizes``, a size < 1, a slot larger than the largest allowed page
        side, or a parameter out of range.
    texlib.ArgumentTypeError
        For a name that is no str, a size that is no pair of integers, or a flag no bool.

    Examples
    --------
    >>> from texlib.atlas.packing import pack_rects
    >>> layout = pack_rects({"a": (64, 32), "b": (32, 32), "c": (32, 32)})
    >>> layout.pages
    ((64, 64),)
    >>> layout.occupancy
    1.0
    >>> sorted((p.name, p.x, p.y) for p in layout.placements.values())
    [('a', 0, 0), ('b', 0, 32), ('c', 32, 32)]
    """
    max_size = check_int("max_size", max_size, low=1, high=MAX_SIDE)
    check_choice("heuristic", heuristic, HEURISTICS)
    rotate = _check_flag("rotate", rotate)
    power_of_two = _check_flag("power_of_two", power_of_two)
    square = _check_flag("square", square)
    multiple_of = check_int("multiple_of", multiple_of, low=1, high=max_size)
    sides = _sides(max_size, power_of_two, multiple_of)
    names, items = _check_sizes(sizes)
    for name, (w, h) in zip(names, items, strict=True):
        if max(w, h) > sides.top:
            raise InvalidArgumentError(
                f"sizes[{name!r}] = ({w}, {h}) does not fit the largest page, {sides.top} x "
                f"{sides.top} texels (max_size={max_size}, power_of_two={power_of_two}, "
                f"multiple_of={multiple_of})"
            )
    if heuristic == "best":
        combos = list(_BEST[rotate])
    else:
        combos = [(heuristic, order) for order in _ORDERS[rotate][heuristic]]
    search = _Search(items, combos, sides, rotate, square)
    pages = search.pages()
    return _layout(names, pages, [f"{p}/{o}" for p, o in (combos[pg.combo] for pg in pages)])


def pack_page(
    sizes: Mapping[str, tuple[int, int]],
    width: int,
    height: int,
    *,
    heuristic: str = "maxrects-bssf",
    order: str = "area",
    rotate: bool = False,
) -> Layout | None:
    """Pack named slots onto one page of a fixed size with one packer and slot order.

    Parameters
    ----------
    sizes : mapping of str to (int, int)
        ``(width, height)`` of every slot in texels, each >= 1.
    width, height : int
        The page size in texels, each in [1, 65536].
    heuristic : str
        A packer: one of :data:`HEURISTICS` but ``"best"``.
    order : str
        The order the slots are placed in, one of :data:`SORT_ORDERS`.
    rotate : bool
        Allow slots turned by 90 degrees.

    Returns
    -------
    Layout or None
        The layout on the one ``width`` x ``height`` page, or ``None`` if the slots do not
        all fit it.

    Examples
    --------
    >>> from texlib.atlas.packing import pack_page
    >>> pack_page({"a": (3, 2), "b": (3, 2)}, 3, 4).pages
    ((3, 4),)
    >>> pack_page({"a": (3, 2), "b": (3, 2)}, 3, 3) is None
    True
    """
    width = check_int("width", width, low=1, high=MAX_SIDE)
    height = check_int("height", height, low=1, high=MAX_SIDE)
    check_choice("heuristic", heuristic, _PACKERS)
    check_choice("order", order, SORT_ORDERS)
    rotate = _check_flag("rotate", rotate)
    names, items = _check_sizes(sizes)
    search = _Search(items, [(heuristic, order)], _Sides(False, 1, MAX_SIDE), rotate, False)
    slots = search.run(0, range(len(items)), width, height, False)
    if slots is None:
        return None
    page = _Page(width, height, 0, slots)
    return _layout(names, [page], [f"{heuristic}/{order}"])
