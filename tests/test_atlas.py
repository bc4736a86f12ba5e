"""Atlas pages: items placed with gutters, mip-safe alignment, the bleed check, metadata."""

import json
import re
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_array_equal

import texlib as tl
from texlib.atlas.pages import Atlas


def _random_items(rng, n, low=4, high=40, channels=3):
    return {
        f"item{i:03d}": rng.random(
            (int(rng.integers(low, high)), int(rng.integers(low, high)), channels), dtype=np.float32
        )
        for i in range(n)
    }


def _stored(atlas: Atlas, name: str) -> np.ndarray:
    """The item's texels as the page holds them, turned back upright."""
    e = atlas.entries[name]
    page = atlas.images[e.page].reshape(*atlas.images[e.page].shape[:2], -1)
    texels = page[e.y : e.y + e.height, e.x : e.x + e.width]
    return np.rot90(texels, k=1) if e.rotated else texels


def _slot(atlas: Atlas, name: str) -> np.ndarray:
    e = atlas.entries[name]
    x, y, w, h = e.slot
    page = atlas.images[e.page].reshape(*atlas.images[e.page].shape[:2], -1)
    slot = page[y : y + h, x : x + w]
    return np.rot90(slot, k=1) if e.rotated else slot


def _box_mips(image: np.ndarray, levels: int) -> list[np.ndarray]:
    """Reference mip chain by 2x2 box averages in float64 (even sides)."""
    out = [image.astype(np.float64)]
    for _ in range(levels):
        a = out[-1]
        out.append(a.reshape(a.shape[0] // 2, 2, a.shape[1] // 2, 2, -1).mean(axis=(1, 3)))
    return out


@pytest.mark.parametrize("rotate", [False, True])
def test_every_item_is_on_its_page_as_given(rotate):
    rng = np.random.default_rng(1)
    items = _random_items(rng, 30)
    atlas = tl.atlas.pack(items, padding=2, rotate=rotate, max_size=512)
    for name, image in items.items():
        assert_array_equal(_stored(atlas, name), image)
    if rotate:
        thin = {"bar": rng.random((3, 200, 3), dtype=np.float32)}
        thin.update({f"col{i}": rng.random((200, 10, 3), dtype=np.float32) for i in range(6)})
        turned = tl.atlas.pack(thin, rotate=True, padding=1)
        assert any(e.rotated for e in turned.entries.values())
        for name, image in thin.items():
            assert_array_equal(_stored(turned, name), image)


@pytest.mark.parametrize("tileable", [False, True])
def test_gutters_continue_the_item(tileable):
    # clamp items repeat their edge, tileable ones wrap: numpy's pad modes say the same
    rng = np.random.default_rng(2)
    image = rng.random((9, 13, 3), dtype=np.float32)
    atlas = tl.atlas.pack({"a": tl.atlas.item(image, tileable=tileable)}, padding=5)
    g = atlas.gutter
    slot = _slot(atlas, "a")
    want = np.pad(image, ((g, g), (g, g), (0, 0)), mode="wrap" if tileable else "edge")
    assert_array_equal(slot[: want.shape[0], : want.shape[1]], want)


def test_channels_spread_to_the_pages():
    grey = np.linspace(0, 1, 64, dtype=np.float32).reshape(8, 8)
    rgba = np.full((5, 6, 4), 0.25, np.float32)
    atlas = tl.atlas.pack({"grey": grey, "rgba": rgba, "rgb": np.ones((4, 4, 3))})
    assert atlas.channels == 4
    stored = _stored(atlas, "grey")
    assert_array_equal(stored[..., :3], np.repeat(grey[..., None], 3, axis=2))
    assert_array_equal(stored[..., 3], 1.0)
    assert_array_equal(_stored(atlas, "rgba"), rgba)
    grey_only = tl.atlas.pack({"g": grey})
    assert grey_only.images[0].ndim == 2
    u8 = tl.atlas.pack({"u": np.full((3, 3), 255, np.uint8)})
    assert_array_equal(_stored(u8, "u"), 1.0)


@pytest.mark.parametrize("seed", [3, 4, 5])
def test_mip_safe_layouts_never_bleed(seed):
    rng = np.random.default_rng(seed)
    levels = int(rng.integers(1, 5))
    items = _random_items(rng, 25, low=3, high=50)
    tileable = {k for k in list(items)[::3]}
    entries = {k: tl.atlas.item(v, tileable=k in tileable) for k, v in items.items()}
    atlas = tl.atlas.pack(entries, mip_levels=levels, rotate=bool(seed % 2), padding=1)
    grid = 1 << levels
    assert atlas.gutter >= grid
    for e in atlas.entries.values():
        x, y, w, h = e.slot
        assert x % grid == y % grid == w % grid == h % grid == 0
    assert all(w % grid == 0 and h % grid == 0 for w, h in atlas.sizes)
    report = atlas.check_bleed()
    assert report.contaminated == 0 and not report and report.levels == levels + 1
    # independently: every level's texels in an item's slot are the 2x2 box chain of the
    # slot alone (the page's chain is texlib.mipmaps, checked here in float64)
    for name in list(items)[:8]:
        e = atlas.entries[name]
        x, y, w, h = e.slot
        chain = atlas.mip_chain(e.page)
        alone = _box_mips(atlas.images[e.page][y : y + h, x : x + w], levels)
        for level, want in enumerate(alone):
            s = 1 << level
            got = chain[level][y // s : (y + h) // s, x // s : (x + w) // s]
            np.testing.assert_allclose(got, want, rtol=0, atol=2e-6)


def test_the_bleed_check_finds_bleeding():
    rng = np.random.default_rng(6)
    items = _random_items(rng, 20, low=6, high=30)
    tight = tl.atlas.pack(items, padding=0)
    assert tight.check_bleed().contaminated > 0  # bilinear at level 0 reads the neighbours
    padded = tl.atlas.pack(items, padding=1)
    assert not padded.check_bleed()
    report = padded.check_bleed(levels=4)  # padding alone is not mip-safe
    assert report.contaminated > 0 and sum(report.by_item[report.worst(1)[0][0]]) > 0
    safe = tl.atlas.pack(items, mip_levels=3)
    assert not safe.check_bleed()
    e = safe.entries["item004"]
    safe.images[e.page][e.y - 1, e.x + 1] += 0.5  # one wrong gutter texel
    safe._mips.clear()
    assert safe.check_bleed().by_item["item004"][0] >= 1


def test_fields_render_straight_into_the_page(monkeypatch):
    marble = tl.marble(seed=3)
    colour = tl.mix("#5b3a1e", (0.9, 0.7, 0.4), tl.perlin(scale=4, seed=1) * 0.5 + 0.5)
    tile = tl.perlin(scale=4, seed=2, tileable=True) * 0.5 + 0.5
    views = []
    original = tl.Field.render

    def spy(self, shape, **kw):
        if kw.get("out") is not None:
            views.append(kw["out"])
        return original(self, shape, **kw)

    monkeypatch.setattr(tl.Field, "render", spy)
    atlas = tl.atlas.pack(
        {
            "colour": (colour, (40, 56)),
            "grey": (marble, (33, 21)),
            "tile": tl.atlas.item(tile, (32, 32), tileable=True),
        },
        padding=3,
        mip_levels=2,
    )
    monkeypatch.setattr(tl.Field, "render", original)
    page = atlas.images[0]
    assert any(np.shares_memory(v, page) for v in views)  # the colour field, in place
    assert_array_equal(_stored(atlas, "colour"), colour.render((40, 56)))
    grey = marble.render((33, 21))
    assert_array_equal(_stored(atlas, "grey"), np.repeat(grey[..., None], 3, axis=2))
    # a tileable field's gutters continue its tiling: equal to a wider render's texels
    g = atlas.gutter
    wide = tile.render((32 + 2 * g, 32 + 2 * g), region=(-g / 32, -g / 32, 1 + g / 32, 1 + g / 32))
    np.testing.assert_allclose(
        _slot(atlas, "tile")[: 32 + 2 * g, : 32 + 2 * g, 0], wide, rtol=0, atol=2e-6
    )
    assert not atlas.check_bleed()


def test_occupancy_counts_item_texels_once():
    a = np.zeros((10, 10))
    atlas = tl.atlas.pack({"a": a, "b": a.copy(), "c": np.ones((20, 5))}, padding=2)
    assert atlas.entries["b"].alias_of == "a" and atlas.entries["b"].slot == atlas.entries["a"].slot
    pages_area = sum(w * h for w, h in atlas.sizes)
    assert atlas.occupancy == pytest.approx((100 + 100) / pages_area)
    apart = tl.atlas.pack({"a": a, "b": a.copy()}, alias=False)
    assert apart.entries["a"].slot != apart.entries["b"].slot


def test_trim_cuts_transparent_borders():
    sprite = np.zeros((20, 30, 4), np.float32)
    sprite[4:11, 7:25] = (1, 0.5, 0.25, 1)
    sprite[10, 24, 3] = 0.5
    atlas = tl.atlas.pack({"s": sprite}, trim=True)
    e = atlas.entries["s"]
    got = (e.width, e.height, e.offset, e.source_size, e.trimmed)
    assert got == (18, 7, (7, 4), (30, 20), True)
    assert_array_equal(_stored(atlas, "s"), sprite[4:11, 7:25])
    assert not tl.atlas.pack({"s": sprite}).entries["s"].trimmed


def test_same_items_same_layout_and_bytes(tmp_path):
    rng = np.random.default_rng(7)
    items = _random_items(rng, 40)
    shuffled = dict(reversed(list(items.items())))
    a, b = tl.atlas.pack(items, padding=1), tl.atlas.pack(shuffled, padding=1)
    assert a.entries == b.entries
    files_a = a.save(tmp_path / "a" / "atlas")
    files_b = b.save(tmp_path / "b" / "atlas")
    for fa, fb in zip(files_a, files_b, strict=True):
        assert Path(fa).read_bytes() == Path(fb).read_bytes()


def _parse_libgdx(text):
    pages, regions, page = [], {}, None
    for block in text.strip().split("\n\n"):
        lines = block.splitlines()
        page = {"image": lines[0]}
        pages.append(page)
        name = None
        for line in lines[1:]:
            if not line.startswith(" ") and ":" in line:
                key, value = line.split(":", 1)
                page[key] = value.strip()
            elif not line.startswith(" "):
                name = line
                regions[name] = {"page": len(pages) - 1}
            else:
                key, value = line.strip().split(":", 1)
                regions[name][key] = value.strip()
    return pages, regions


def test_metadata_describes_the_pages(tmp_path):
    rng = np.random.default_rng(8)
    items = _random_items(rng, 12, channels=4)
    items["thin"] = rng.random((4, 120, 4), dtype=np.float32)
    atlas = tl.atlas.pack(items, rotate=True, padding=2, trim=True)
    files = atlas.save(tmp_path / "out" / "sprites")
    assert [p.rsplit("/", 1)[1] for p in files] == [
        "sprites.png",
        "sprites.json",
        "sprites.atlas",
        "sprites.texlib.json",
    ]
    page = tl.io.read_image(tmp_path / "out" / "sprites.png", dtype=np.float32)
    tp = json.loads((tmp_path / "out" / "sprites.json").read_text())
    assert tp["meta"]["image"] == "sprites.png"
    assert tp["meta"]["size"] == {"w": page.shape[1], "h": page.shape[0]}
    _, regions = _parse_libgdx((tmp_path / "out" / "sprites.atlas").read_text())
    own = json.loads((tmp_path / "out" / "sprites.texlib.json").read_text())
    for name, image in items.items():
        f = tp["frames"][name]
        w, h = f["frame"]["w"], f["frame"]["h"]
        rect = page[f["frame"]["y"] :, f["frame"]["x"] :]
        rect = rect[:w, :h] if f["rotated"] else rect[:h, :w]
        upright = np.rot90(rect, k=1) if f["rotated"] else rect
        s = f["spriteSourceSize"]
        np.testing.assert_allclose(
            upright, image[s["y"] : s["y"] + h, s["x"] : s["x"] + w], atol=0.5 / 255
        )
        assert f["sourceSize"] == {"w": image.shape[1], "h": image.shape[0]}
        bounds = [int(v) for v in regions[name]["bounds"].split(",")]
        assert bounds == [f["frame"]["x"], f["frame"]["y"], w, h]
        assert ("rotate" in regions[name]) == f["rotated"]
        u0, _, _, v1 = own["items"][name]["uv"]
        e = atlas.entries[name]
        assert (u0 * page.shape[1], v1 * page.shape[0]) == pytest.approx((e.x, e.y + e.height))
    assert any(f["rotated"] for f in tp["frames"].values())


def test_several_pages_get_numbered_files(tmp_path):
    items = {f"big{i}": np.full((100, 100), i / 5, np.float32) for i in range(5)}
    atlas = tl.atlas.pack(items, max_size=128, padding=2)
    assert len(atlas) == 5
    files = atlas.save(tmp_path / "p", formats=("texturepacker", "libgdx"))
    names = sorted(p.rsplit("/", 1)[1] for p in files)
    assert names == sorted(
        [f"p-{i}.png" for i in range(5)] + [f"p-{i}.json" for i in range(5)] + ["p.atlas"]
    )
    meta = json.loads((tmp_path / "p-2.json").read_text())["meta"]
    assert meta["image"] == "p-2.png" and "p-0.json" in meta["related_multi_packs"]
    pages, regions = _parse_libgdx((tmp_path / "p.atlas").read_text())
    assert [p["image"] for p in pages] == [f"p-{i}.png" for i in range(5)]
    assert {r["page"] for r in regions.values()} == set(range(5))


def test_a_failed_save_leaves_nothing(tmp_path, monkeypatch):
    import texlib.io

    items = {f"big{i}": np.full((100, 100), i / 5, np.float32) for i in range(3)}
    atlas = tl.atlas.pack(items, max_size=128)
    (tmp_path / "keep.json").write_text("old")
    calls = []
    original = texlib.io.write_image

    def failing(path, image, **kw):
        calls.append(path)
        if len(calls) == 2:
            raise tl.FileError("disk full")
        return original(path, image, **kw)

    monkeypatch.setattr(texlib.io, "write_image", failing)
    with pytest.raises(tl.FileError):
        atlas.save(tmp_path / "keep")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.json"]
    assert (tmp_path / "keep.json").read_text() == "old"


@pytest.mark.parametrize("image_format", ["exr-mip", "tiff-mip"])
def test_mip_mapped_files_hold_the_checked_chain(tmp_path, image_format):
    import OpenImageIO as oiio  # noqa: N813 (its usual name)

    rng = np.random.default_rng(9)
    atlas = tl.atlas.pack(_random_items(rng, 10), mip_levels=2)
    (path,) = atlas.save(tmp_path / "t", image_format=image_format, formats=())
    chain = atlas.mip_chain(0, levels=3)
    reader = oiio.ImageInput.open(path)
    try:
        for level in range(3):  # MIP levels, in EXR and TIFF alike
            assert reader.seek_subimage(0, level)
            assert_array_equal(reader.read_image("float"), chain[level])
    finally:
        reader.close()


def test_texture_array_stacks_layers(tmp_path):
    field = tl.perlin(scale=3, seed=1) * 0.5 + 0.5
    arr = tl.atlas.texture_array({"n": (field, (16, 16)), "a": np.zeros((16, 16))})
    assert arr.names == ("a", "n") and arr.layers.shape == (2, 16, 16)
    assert_array_equal(arr.layers[arr.layer("n")], field.render((16, 16)))
    image, meta = arr.save(tmp_path / "layers")
    assert tl.io.read_image(image).shape == (32, 16)
    assert json.loads(Path(meta).read_text())["layers"] == ["a", "n"]
    with pytest.raises(ValueError, match="share one size"):
        tl.atlas.texture_array({"a": np.zeros((4, 4)), "b": np.zeros((4, 5))})


@pytest.mark.parametrize(
    ("items", "kw", "match"),
    [
        ({}, {}, "empty"),
        ({"a": np.zeros((0, 4))}, {}, "non-empty"),
        ({"a": np.full((4, 4), np.nan)}, {}, "NaN"),
        ({"a": np.zeros((4, 4, 2))}, {}, "channels"),
        ({"a": np.zeros((300, 10))}, {"max_size": 256}, "larger than max_size"),
        ({"a": np.zeros((250, 10))}, {"max_size": 256, "padding": 4}, "gutters"),
        ([("a", np.zeros((4, 4))), ("a", np.ones((4, 4)))], {}, "twice"),
        ({"a": tl.perlin()}, {}, "rows, cols"),
        ({"a": np.zeros((4, 4))}, {"padding": -1}, "padding"),
        ({"a": np.zeros((4, 4))}, {"mip_levels": 13}, "mip_levels"),
        ({"a": np.zeros((4, 4))}, {"multiple_of": 0}, "multiple_of"),
    ],
)
def test_bad_items_are_refused_by_name(items, kw, match):
    with pytest.raises(ValueError, match=match):
        tl.atlas.pack(items, **kw)


@pytest.mark.parametrize(
    ("items", "kw"),
    [
        ({"a": "not an image"}, {}),
        ({1: np.zeros((2, 2))}, {}),
        ({"a": [[0.0]]}, {}),
        ({"a": np.zeros((2, 2))}, {"rotate": 1}),
        ("items", {}),
    ],
)
def test_wrong_types_are_refused(items, kw):
    with pytest.raises((TypeError, tl.FileError)):
        tl.atlas.pack(items, **kw)


def test_page_constraints(tmp_path):
    rng = np.random.default_rng(10)
    items = _random_items(rng, 15)
    for kw in (
        {"power_of_two": True},
        {"multiple_of": 4},
        {"square": True},
        {"mip_levels": 2, "multiple_of": 12},
    ):
        atlas = tl.atlas.pack(items, **kw)
        for w, h in atlas.sizes:
            if kw.get("power_of_two"):
                assert w & (w - 1) == 0 and h & (h - 1) == 0
            if "multiple_of" in kw:
                assert w % kw["multiple_of"] == 0 and h % kw["multiple_of"] == 0
            if kw.get("square"):
                assert w == h


def test_atlas_spec_builds_with_progress(tmp_path):
    from texlib.atlas.spec import build_from_spec

    tl.io.write_image(tmp_path / "logo.png", np.full((12, 20, 3), 0.5, np.float32))
    spec = tmp_path / "atlas_spec.py"
    spec.write_text(
        "import numpy as np\nimport texlib as tl\n"
        "items = {\n"
        "    'marble': (tl.marble(seed=1), (32, 32)),\n"
        "    'logo': 'logo.png',\n"
        "    'ramp': np.linspace(0, 1, 64, dtype=np.float32).reshape(8, 8),\n"
        "}\n"
        "settings = {'padding': 4, 'mip_levels': 2, 'name': 'mats'}\n"
    )
    seen = []
    atlas, _ = build_from_spec(spec, tmp_path / "out", progress=lambda *a: seen.append(a))
    assert {s for s, _, _ in seen} >= {"render", "write"}
    assert all(d <= t for _, d, t in seen) and seen[-1][1] == seen[-1][2]
    assert (tmp_path / "out" / "mats.png").is_file() and not atlas.check_bleed()
    assert sorted(atlas.entries) == ["logo", "marble", "ramp"]
    bad = tmp_path / "bad_spec.py"
    bad.write_text("items = {'a': __import__('numpy').zeros((2, 2))}\nsettings = {'colour': 1}\n")
    with pytest.raises(ValueError, match=re.escape("unknown settings ['colour']")):
        build_from_spec(bad, tmp_path / "out2")


def test_texlib_atlas_command(tmp_path, capsys):
    from texlib import cli

    spec = tmp_path / "sprites.py"
    spec.write_text(
        "import numpy as np\n"
        "items = {f's{i}': np.full((8 + i, 12, 4), i / 10, np.float32) for i in range(6)}\n"
        "settings = {'rotate': True, 'formats': ('texlib',)}\n"
    )
    assert cli.main(["atlas", str(spec), "-o", str(tmp_path / "out")]) == 0
    out = capsys.readouterr()
    assert "6 items on 1 page(s)" in out.out and "0 contaminated texels" in out.out
    assert "render" in out.err  # the progress bar
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == [
        "sprites.png",
        "sprites.texlib.json",
    ]
    spec.write_text("fields = {}\n")
    assert cli.main(["atlas", str(spec), "-o", str(tmp_path / "bad"), "-q"]) == 1
    assert "`items`" in capsys.readouterr().err
    assert not (tmp_path / "bad").exists()


def test_tileable_keyword_marks_items_and_pages_index():
    rng = np.random.default_rng(11)
    items = _random_items(rng, 3)
    atlas = tl.atlas.pack(items, padding=3, tileable=["item001"])
    assert [e.tileable for e in atlas.entries.values()] == [False, True, False]
    g = atlas.gutter
    want = np.pad(items["item001"], ((g, g), (g, g), (0, 0)), mode="wrap")
    assert_array_equal(_slot(atlas, "item001")[: want.shape[0], : want.shape[1]], want)
    assert all(e.tileable for e in tl.atlas.pack(items, tileable=True).entries.values())
    assert atlas[0] is atlas.images[0] and len(list(atlas)) == len(atlas) == 1
    with pytest.raises(ValueError, match="do not exist"):
        tl.atlas.pack(items, tileable=["nope"])
    with pytest.raises(TypeError, match="tileable"):
        tl.atlas.pack(items, tileable="item001")
