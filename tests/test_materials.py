"""PBR materials: the maps, the engine presets' packing, and the material library."""

from __future__ import annotations

import numpy as np
import OpenImageIO as oiio  # noqa: N813 (its documented alias)
import pytest
from numpy.testing import assert_allclose

import texlib as tl

SHAPE = (24, 32)
# every material is a large kernel to build: three (bricks, turbulence, metal) run by
# default, the others with the slow tests (CI runs both)
_DEFAULT_MATERIALS = {"brick_wall", "marble", "rust"}
LIBRARY_CASES = [
    name if name in _DEFAULT_MATERIALS else pytest.param(name, marks=pytest.mark.slow)
    for name in sorted(tl.materials.LIBRARY)
]


def srgb_encode(v):
    v = np.clip(v, 0, 1)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)


def simple_material():
    h = tl.fbm(tl.perlin(scale=4, seed=1, tileable=True), octaves=4) * 0.5 + 0.5
    return tl.material(
        base_color=tl.ramp(h, [(0, (0.1, 0.05, 0.02)), (1, (0.8, 0.6, 0.4))]),
        height=h,
        roughness=0.2 + 0.6 * h,
        metallic=tl.step(0.6, h),
        ao=0.5 + 0.5 * h,
        normal_strength=0.05,
    ), h


def test_render_gives_every_map_with_the_fields_values():
    mat, h = simple_material()
    maps = mat.render(SHAPE)
    assert list(maps) == list(tl.surface.material.MAPS)
    for name in ("base_color", "roughness"):  # each alone: the same values
        assert_allclose(maps[name], mat.maps()[name].render(SHAPE), atol=0, err_msg=name)
    assert maps["base_color"].shape == (*SHAPE, 3) and maps["height"].shape == SHAPE
    # the default normal is the exact normal map of the height
    assert_allclose(maps["normal"], tl.normal_map(h, 0.05).render(SHAPE), atol=0)


def test_constant_maps_are_broadcast():
    mat = tl.material(base_color="#808080", height=0.5)
    maps = mat.render(SHAPE)
    assert_allclose(maps["base_color"], 128 / 255, rtol=1e-6)
    assert_allclose(maps["normal"], np.broadcast_to([0.5, 0.5, 1.0], (*SHAPE, 3)), atol=1e-7)
    assert_allclose(maps["roughness"], 0.5) and assert_allclose(maps["ao"], 1.0)


def _read(path):
    """The stored values (alpha not associated: a mask map's A is data) and the header."""
    pixels = tl.io.read_image(path, dtype=np.float32)
    header = oiio.ImageInput.open(str(path))
    spec = header.spec()
    header.close()
    return (pixels if pixels.ndim == 3 else pixels[..., None]), spec


@pytest.mark.parametrize("preset", ["gltf", "unreal", "unity", "separate"])
def test_presets_pack_the_channels_as_their_engines_expect(tmp_path, preset):
    mat, _ = simple_material()
    maps = mat.render(SHAPE)
    files = mat.save(tmp_path, SHAPE, preset=preset, name="rock")
    q = 1 / 255 + 1e-6  # 8-bit rounding
    base, spec = _read(files["base_color"])
    assert_allclose(base, srgb_encode(maps["base_color"]), atol=q)
    assert "srgb" in spec.get_string_attribute("oiio:ColorSpace").lower()
    normal, _ = _read(files["normal"])
    green = 1 - maps["normal"][..., 1] if preset == "unreal" else maps["normal"][..., 1]
    assert_allclose(normal[..., 1], green, atol=q)
    assert_allclose(normal[..., [0, 2]], maps["normal"][..., [0, 2]], atol=q)
    height, _ = _read(files["height"])
    assert_allclose(height[..., 0], maps["height"], atol=1 / 65535 + 1e-6)  # 16 bits
    if preset in ("gltf", "unreal"):
        orm, _ = _read(files["orm"])
        want = np.stack([maps["ao"], maps["roughness"], maps["metallic"]], axis=-1)
        assert_allclose(orm, want, atol=q)
    elif preset == "unity":
        mask, _ = _read(files["mask"])
        assert mask.shape[-1] == 4
        assert_allclose(mask[..., 0], maps["metallic"], atol=q)
        assert_allclose(mask[..., 1], maps["ao"], atol=q)
        assert_allclose(mask[..., 3], 1 - maps["roughness"], atol=q)
    else:
        for role in ("roughness", "metallic", "ao"):
            plane, _ = _read(files[role])
            assert_allclose(plane[..., 0], maps[role], atol=q)
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == sorted(p.name for p in files.values())  # nothing else, no temp files
    assert all("rock" in n for n in names)


def test_save_refuses_bad_arguments(tmp_path):
    mat, _ = simple_material()
    with pytest.raises(ValueError, match="preset"):
        mat.save(tmp_path, SHAPE, preset="blender")
    with pytest.raises(ValueError, match="name"):
        mat.save(tmp_path, SHAPE, name="../escape")
    (tmp_path / "a-file").write_text("")
    with pytest.raises(OSError, match="not a directory"):
        mat.save(tmp_path / "a-file", SHAPE)
    assert sorted(mat.save(tmp_path / "new" / "deeper", SHAPE)) == [
        "base_color",
        "height",
        "normal",
        "orm",
    ]


def test_material_refuses_maps_of_the_wrong_shape():
    x, y = tl.coords()
    with pytest.raises(ValueError, match="base_color must have 3 channels"):
        tl.material(base_color=tl.stack(x, y), height=x)
    with pytest.raises(ValueError, match="height must have 1 channel"):
        tl.material(base_color=x, height=tl.stack(x, y))
    with pytest.raises(TypeError, match="normal must be a Field"):
        tl.material(base_color=x, height=x, normal="#8080ff")
    with pytest.raises(ValueError, match="normal_strength"):
        tl.material(base_color=x, height=x, normal_strength=-1)
    with pytest.raises(TypeError, match="roughness"):
        tl.material(base_color=x, height=x, roughness=object())


@pytest.mark.parametrize("name", LIBRARY_CASES)
def test_library_materials_are_valid_and_tileable(name):
    make = tl.materials.LIBRARY[name]
    mat = make(seed=5)
    maps = mat.render((32, 32))
    for key in ("base_color", "roughness", "metallic", "ao", "height"):
        assert maps[key].min() >= 0 and maps[key].max() <= 1, key
    assert maps["normal"][..., 2].min() >= 0.5  # facing out of the surface
    assert np.ptp(maps["base_color"]) > 0.02 and np.ptp(maps["height"]) > 0  # not flat
    # tileable: the tile's neighbours repeat it (every map, the normals included)
    a = mat.render((8, 32), region=(0.0, 0.0, 1.0, 0.25))
    b = mat.render((8, 32), region=(1.0, 0.0, 2.0, 0.25))
    c = mat.render((8, 32), region=(0.0, 1.0, 1.0, 1.25))
    for key in a:
        assert_allclose(a[key], b[key], atol=2e-4, err_msg=f"{name}.{key} across x")
        assert_allclose(a[key], c[key], atol=2e-4, err_msg=f"{name}.{key} across y")


@pytest.mark.parametrize("name", LIBRARY_CASES)
def test_library_materials_depend_on_their_seed(name):
    make = tl.materials.LIBRARY[name]
    a = make(seed=1).render((16, 16))["base_color"]
    b = make(seed=2).render((16, 16))["base_color"]
    assert not np.array_equal(a, b)
    assert np.array_equal(a, make(seed=1).render((16, 16))["base_color"])


def test_library_parameters_are_checked():
    with pytest.raises(ValueError, match="seed"):
        tl.materials.marble(seed=-1)
    with pytest.raises(ValueError, match="veins"):
        tl.materials.marble(veins=0)
    with pytest.raises(TypeError, match="scale"):
        tl.materials.granite(scale=2.5)
    with pytest.raises(ValueError, match="cover"):
        tl.materials.clouds(cover=1.5)
    with pytest.raises(ValueError, match="colour"):
        tl.materials.marble(colours=((0.0, "white"), (1.0, "#000000")))
