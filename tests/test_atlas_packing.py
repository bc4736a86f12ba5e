"""The rectangle packer: layouts are valid (no overlap, inside their pages, every name once),
honour the page constraints, are deterministic, and fill their pages well."""

from __future__ import annotations

import random

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from texlib.atlas.packing import (
    HEURISTICS,
    SORT_ORDERS,
    Layout,
    Placement,
    pack_page,
    pack_rects,
)
from texlib.errors import ArgumentTypeError, InvalidArgumentError

PACKERS = [h for h in HEURISTICS if h != "best"]


def random_sizes(seed: int, n: int, low: int, high: int) -> dict[str, tuple[int, int]]:
    rng = np.random.default_rng(seed)
    return {
        f"r{i:03d}": (int(w), int(h))
        for i, (w, h) in enumerate(rng.integers(low, high + 1, (n, 2)))
    }


def assert_valid(layout: Layout, sizes, *, max_size: int = 4096, rotate: bool = False) -> None:
    """Every name placed once, inside its page, sized as given (or turned), no overlaps."""
    assert list(layout.placements) == sorted(sizes)
    assert layout.pages
    for w, h in layout.pages:
        assert 1 <= w <= max_size and 1 <= h <= max_size
    for name, p in layout.placements.items():
        assert isinstance(p, Placement) and p.name == name
        assert 0 <= p.page < len(layout.pages)
        pw, ph = layout.pages[p.page]
        assert p.x >= 0 and p.x + p.width <= pw and p.y >= 0 and p.y + p.height <= ph, p
        w, h = sizes[name]
        assert (p.width, p.height) == ((h, w) if p.rotated else (w, h))
        assert rotate or not p.rotated
    for page in range(len(layout.pages)):
        on = [p for p in layout.placements.values() if p.page == page]
        assert on, "an empty page"
        x0 = np.array([p.x for p in on])
        y0 = np.array([p.y for p in on])
        x1 = x0 + [p.width for p in on]
        y1 = y0 + [p.height for p in on]
        overlap = (
            (x0[:, None] < x1[None, :])
            & (x0[None, :] < x1[:, None])
            & (y0[:, None] < y1[None, :])
            & (y0[None, :] < y1[:, None])
        )
        np.fill_diagonal(overlap, False)
        assert not overlap.any(), "overlapping slots"


def occupancy(layout: Layout) -> float:
    used = sum(p.width * p.height for p in layout.placements.values())
    return used / sum(w * h for w, h in layout.pages)


# ---- validity ----------------------------------------------------------------------------------


@pytest.mark.parametrize("heuristic", PACKERS)
@pytest.mark.parametrize("rotate", [False, True])
def test_each_packer_gives_a_valid_tight_layout(heuristic, rotate):
    sizes = random_sizes(3, 60, 4, 48)
    layout = pack_rects(sizes, heuristic=heuristic, rotate=rotate)
    assert_valid(layout, sizes, rotate=rotate)
    assert len(layout.pages) == 1
    assert layout.method.startswith(heuristic + "/")
    assert layout.method.split("/")[1] in SORT_ORDERS
    assert layout.occupancy > 0.85


@pytest.mark.parametrize("heuristic", PACKERS)
def test_each_packer_turns_long_thin_slots(heuristic):
    """Long thin slots of both orientations pack better when they may turn (about 0.89
    against 0.79 here), and the turned ones report swapped sizes (checked in assert_valid)."""
    rng = np.random.default_rng(5)
    sizes = {}
    for i in range(40):
        short, long = int(rng.integers(4, 12)), int(rng.integers(60, 120))
        sizes[f"t{i:02d}"] = (short, long) if i % 2 else (long, short)
    turned = pack_rects(sizes, heuristic=heuristic, rotate=True)
    assert_valid(turned, sizes, rotate=True)
    assert any(p.rotated for p in turned.placements.values())
    straight = pack_rects(sizes, heuristic=heuristic)
    assert_valid(straight, sizes)
    assert turned.occupancy > straight.occupancy + 0.04


def test_best_fills_random_sprites():
    sizes = random_sizes(11, 150, 16, 256)
    layout = pack_rects(sizes)
    assert_valid(layout, sizes)
    assert len(layout.pages) == 1
    assert layout.occupancy >= 0.90
    square = pack_rects(sizes, square=True)
    assert_valid(square, sizes)
    assert square.pages[0][0] == square.pages[0][1]
    assert square.occupancy >= 0.85


def test_best_is_about_as_good_as_any_packer():
    """The "best" heuristic tries the strongest (packer, order) pairs, a packer's name all
    six orders of that packer: a named one may win by a little, never by much."""
    sizes = random_sizes(8, 50, 8, 64)
    best = pack_rects(sizes)
    for heuristic in PACKERS:
        assert best.occupancy >= pack_rects(sizes, heuristic=heuristic).occupancy - 0.02


def test_occupancy_is_the_area_ratio():
    sizes = random_sizes(4, 30, 1, 40)
    layout = pack_rects(sizes, heuristic="skyline-bl", multiple_of=16)
    assert layout.occupancy == pytest.approx(occupancy(layout), rel=1e-15)
    assert sum(w * h for w, h in sizes.values()) == sum(
        p.width * p.height for p in layout.placements.values()
    )


def test_small_exact_fits():
    assert pack_rects({"a": (7, 5)}).pages == ((7, 5),)
    layout = pack_rects({f"q{i}": (16, 16) for i in range(16)}, heuristic="maxrects-bl")
    assert layout.occupancy == 1.0
    assert layout.pages[0][0] * layout.pages[0][1] == 64 * 64
    assert pack_rects({"big": (4096, 4096)}).pages == ((4096, 4096),)


def test_rotation_makes_a_slot_fit_a_narrow_page():
    """A tall slot next to a wide one on a page limited to 64 texels: turned they stack."""
    sizes = {"tall": (8, 64), "wide": (64, 8)}
    layout = pack_rects(sizes, max_size=64, rotate=True)
    assert_valid(layout, sizes, max_size=64, rotate=True)
    assert layout.occupancy == 1.0
    assert layout.placements["tall"].rotated != layout.placements["wide"].rotated


# ---- page constraints --------------------------------------------------------------------------


def is_power_of_two(v: int) -> bool:
    return v & (v - 1) == 0


@pytest.mark.parametrize(
    ("power_of_two", "multiple_of", "square"),
    [(True, 1, False), (False, 12, False), (False, 1, True), (True, 8, True), (False, 5, True)],
)
def test_page_sides_honour_the_constraints(power_of_two, multiple_of, square):
    sizes = random_sizes(6, 40, 3, 70)
    layout = pack_rects(
        sizes,
        heuristic="maxrects-bssf",
        power_of_two=power_of_two,
        multiple_of=multiple_of,
        square=square,
        rotate=True,
    )
    assert_valid(layout, sizes, rotate=True)
    for w, h in layout.pages:
        assert w % multiple_of == 0 and h % multiple_of == 0
        if power_of_two:
            assert is_power_of_two(w) and is_power_of_two(h)
        if square:
            assert w == h


def test_power_of_two_pages_on_many_pages():
    sizes = {f"s{i:02d}": (300 + 7 * i, 200 + 5 * i) for i in range(24)}
    layout = pack_rects(sizes, max_size=1000, power_of_two=True)
    assert_valid(layout, sizes, max_size=512)
    assert all(is_power_of_two(w) and is_power_of_two(h) for w, h in layout.pages)
    assert all(max(page) <= 512 for page in layout.pages)  # the largest power of two <= 1000


def test_multi_page_when_slots_do_not_fit_one():
    sizes = {f"big{i}": (3000, 3000) for i in range(5)}
    layout = pack_rects(sizes, max_size=4096)
    assert_valid(layout, sizes)
    assert layout.pages == ((3000, 3000),) * 5
    assert sorted(p.page for p in layout.placements.values()) == [0, 1, 2, 3, 4]


def test_multi_page_fills_pages_then_shrinks_the_last():
    sizes = {f"m{i:02d}": (100, 100) for i in range(10)}  # 4 on a 256 page
    layout = pack_rects(sizes, max_size=256, heuristic="maxrects-bl")
    assert_valid(layout, sizes, max_size=256)
    assert len(layout.pages) == 3
    counts = [sum(p.page == k for p in layout.placements.values()) for k in range(3)]
    assert counts == [4, 4, 2]
    assert layout.pages[:2] == ((200, 200), (200, 200))
    assert layout.pages[2][0] * layout.pages[2][1] == 200 * 100


def test_multi_page_with_mixed_sizes():
    sizes = random_sizes(9, 50, 100, 700)
    for heuristic in ("best", "skyline-bl", "guillotine-bssf"):
        layout = pack_rects(sizes, max_size=1024, heuristic=heuristic, rotate=True)
        assert_valid(layout, sizes, max_size=1024, rotate=True)
        assert len(layout.pages) >= sum(w * h for w, h in sizes.values()) / 1024**2


# ---- determinism -------------------------------------------------------------------------------


@pytest.mark.parametrize("heuristic", HEURISTICS)
def test_insertion_order_does_not_matter(heuristic):
    sizes = random_sizes(2, 40, 2, 30)
    # equal sizes under different names: the ties go by name
    sizes.update({f"same{i}": (9, 9) for i in range(6)})
    first = pack_rects(sizes, heuristic=heuristic, rotate=True)
    names = list(sizes)
    for seed in range(2):
        random.Random(seed).shuffle(names)
        again = pack_rects({n: sizes[n] for n in names}, heuristic=heuristic, rotate=True)
        assert again == first
        assert list(again.placements) == list(first.placements)


def test_numpy_integers_and_lists_are_accepted():
    layout = pack_rects({"a": [np.int64(4), np.int32(6)], "b": (np.uint8(6), 4)})
    assert_valid(layout, {"a": (4, 6), "b": (6, 4)})


# ---- pack_page ---------------------------------------------------------------------------------


def test_pack_page_fixed_size():
    sizes = random_sizes(1, 100, 6, 40)
    area = sum(w * h for w, h in sizes.values())
    side = int((area / 0.85) ** 0.5)
    for heuristic in PACKERS:
        for order in SORT_ORDERS[:2]:
            layout = pack_page(sizes, side, side, heuristic=heuristic, order=order)
            assert layout is not None
            assert layout.pages == ((side, side),)
            assert layout.method == f"{heuristic}/{order}"
            assert_valid(layout, sizes)
    assert pack_page(sizes, side // 2, side // 2) is None


# ---- errors ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "error", "words"),
    [
        ({"sizes": {}}, InvalidArgumentError, "sizes"),
        ({"sizes": [("a", (1, 1))]}, ArgumentTypeError, "mapping"),
        ({"sizes": {1: (1, 1)}}, ArgumentTypeError, "str"),
        ({"sizes": {"a": (1, 0)}}, InvalidArgumentError, "sizes['a'] height"),
        ({"sizes": {"a": (-3, 2)}}, InvalidArgumentError, "sizes['a'] width"),
        ({"sizes": {"a": (True, 2)}}, ArgumentTypeError, "sizes['a'] width"),
        ({"sizes": {"a": (2.0, 2)}}, ArgumentTypeError, "sizes['a'] width"),
        ({"sizes": {"a": (2, 2, 2)}}, ArgumentTypeError, "pair"),
        ({"sizes": {"a": 2}}, ArgumentTypeError, "pair"),
        ({"sizes": {"a": (5000, 2)}}, InvalidArgumentError, "sizes['a']"),
        ({"sizes": {"a": (2, 5000)}, "rotate": True}, InvalidArgumentError, "sizes['a']"),
        ({"max_size": 0}, InvalidArgumentError, "max_size"),
        ({"max_size": 65537}, InvalidArgumentError, "max_size"),
        ({"max_size": 64.0}, ArgumentTypeError, "max_size"),
        ({"heuristic": "maxrects"}, InvalidArgumentError, "'maxrects-bssf'"),
        ({"heuristic": "maxrects"}, InvalidArgumentError, "heuristic"),
        ({"multiple_of": 0}, InvalidArgumentError, "multiple_of"),
        ({"multiple_of": 5000}, InvalidArgumentError, "multiple_of"),
        ({"multiple_of": 3, "power_of_two": True}, InvalidArgumentError, "power of two"),
        ({"rotate": 1}, ArgumentTypeError, "rotate"),
        ({"square": None}, ArgumentTypeError, "square"),
        ({"power_of_two": "yes"}, ArgumentTypeError, "power_of_two"),
    ],
)
def test_errors_name_the_parameter(kwargs, error, words):
    kwargs = {"sizes": {"a": (4, 4)}, **kwargs}
    with pytest.raises(error, match=None) as info:
        pack_rects(**kwargs)
    assert words in str(info.value)


def test_an_oversized_slot_is_named_with_the_page_limit():
    with pytest.raises(ValueError, match=r"sizes\['huge'\].*512") as info:
        pack_rects({"ok": (8, 8), "huge": (600, 8)}, max_size=600, power_of_two=True)
    assert isinstance(info.value, InvalidArgumentError)


def test_pack_page_errors():
    with pytest.raises(InvalidArgumentError, match="heuristic"):
        pack_page({"a": (1, 1)}, 4, 4, heuristic="best")
    with pytest.raises(InvalidArgumentError, match="order"):
        pack_page({"a": (1, 1)}, 4, 4, order="name")
    with pytest.raises(InvalidArgumentError, match="width"):
        pack_page({"a": (1, 1)}, 0, 4)


# ---- random layouts ----------------------------------------------------------------------------


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    sizes=st.lists(st.tuples(st.integers(1, 32), st.integers(1, 32)), min_size=1, max_size=25),
    heuristic=st.sampled_from(HEURISTICS),
    rotate=st.booleans(),
    power_of_two=st.booleans(),
    square=st.booleans(),
    max_size=st.integers(48, 160),
)
def test_random_layouts_are_valid(sizes, heuristic, rotate, power_of_two, square, max_size):
    named = {f"n{i:02d}": s for i, s in enumerate(sizes)}
    top = 1 << (max_size.bit_length() - 1) if power_of_two else max_size
    layout = pack_rects(
        named,
        max_size=max_size,
        heuristic=heuristic,
        rotate=rotate,
        power_of_two=power_of_two,
        square=square,
    )
    assert_valid(layout, named, max_size=top, rotate=rotate)
    for w, h in layout.pages:
        assert not power_of_two or (is_power_of_two(w) and is_power_of_two(h))
        assert not square or w == h
    assert layout.occupancy == pytest.approx(occupancy(layout))
    if sum(w * h for w, h in sizes) * 2 <= top * top // 3:  # one page holds them easily
        assert len(layout.pages) == 1
