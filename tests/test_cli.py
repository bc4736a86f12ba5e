"""The texlib command: info, gallery and render."""

from __future__ import annotations

import numpy as np
import pytest

import texlib as tl
from texlib import cli
from texlib.io import read_image


def test_info_names_the_device_fp64_and_cache(capsys):
    assert cli.main(["info"]) == 0
    out = capsys.readouterr().out
    for word in ("platform", "device", "OpenCL version", "fp64", "kernel cache"):
        assert word in out


def test_render_writes_the_field_a_file_defines(tmp_path, capsys):
    script = tmp_path / "tex.py"
    script.write_text("import texlib as tl\nfield = tl.marble(seed=3)\n")
    out = tmp_path / "out.png"
    assert cli.main(["render", str(script), "-o", str(out), "--size", "96x64"]) == 0
    img = read_image(out, dtype=np.float32)
    assert img.shape == (64, 96)
    want = tl.marble(seed=3).render((64, 96))
    assert np.abs(img - want).max() <= 0.5 / 255 + 1e-6
    assert "wrote" in capsys.readouterr().out


def test_render_16_bit_region_and_errors(tmp_path, capsys):
    script = tmp_path / "tex.py"
    script.write_text("import texlib as tl\nnoise = tl.perlin()\n")
    out = tmp_path / "out.png"
    assert cli.main(["render", str(script), "-o", str(out)]) == 1
    assert "`field`" in capsys.readouterr().err and not out.exists()
    script.write_text("import texlib as tl\nfield = (tl.perlin(scale=4) + 1) / 2\n")
    args = [
        "render",
        str(script),
        "-o",
        str(out),
        "--size",
        "16x8",
        "--bits",
        "16",
        "--region",
        "1,2,3,4",
    ]
    assert cli.main(args) == 0
    img = read_image(out)
    assert img.dtype == np.uint16 and img.shape == (8, 16)
    want = ((tl.perlin(scale=4) + 1) / 2).render((8, 16), region=(1, 2, 3, 4))
    assert np.abs(img / 65535 - want).max() < 1e-4
    with pytest.raises(SystemExit):
        cli.main(["render", str(script), "-o", str(out), "--size", "0x8"])


def test_render_tiled_pyramid(tmp_path, capsys):
    import OpenImageIO as oiio  # noqa: N813

    script = tmp_path / "tex.py"
    script.write_text("import texlib as tl\nfield = tl.fbm(tl.perlin(scale=6, seed=2))\n")
    out = tmp_path / "big.exr"
    args = ["render", str(script), "-o", str(out), "--size", "300x200", "--tiled"]
    assert cli.main([*args, "--pyramid", "--tile", "64"]) == 0
    assert "MIP levels" in capsys.readouterr().out
    want = tl.mipmaps(tl.fbm(tl.perlin(scale=6, seed=2)).render((200, 300)))
    inp = oiio.ImageInput.open(str(out))
    for k, level in enumerate(want):
        assert inp.seek_subimage(0, k) and inp.spec().tile_width == 64
        np.testing.assert_array_equal(inp.read_image(0, k, 0, 1, "float")[..., 0], level)
    inp.close()
    assert cli.main([*args, "--bits", "16"]) == 1
    assert "--bits" in capsys.readouterr().err


def test_gallery_renders_every_panel_and_an_index(tmp_path, capsys):
    from texlib.gallery import panels

    assert cli.main(["gallery", "--out", str(tmp_path), "--size", "32"]) == 0
    names = [p.stem for p in panels()]
    assert len(names) == 18
    for name in names:
        img = read_image(tmp_path / f"{name}.png")
        assert img.shape[:2] == (32, 32)
        assert img.max() > img.min()  # not blank
    index = (tmp_path / "index.html").read_text()
    for title in (
        "Pure noise",
        "10x10 Gradient (Perlin)",
        "Multi-octave Perlin",
        "10x10 Bicubic",
        "10x10 Inflected Perlin",
        "Multi-octave Inflected",
        "10x10 Bilinear",
        "10x10 Ridged Perlin",
        "Multi-octave Ridged",
        "Bands",
        "noise(5x, 5y)",
        "Marble",
        "Voronoi F1",
        "Voronoi F2 - F1",
        "Voronoi edge lines",
        "Voronoi cell colours",
        "Manhattan and Chebyshev cells",
        "Cellular fBm",
    ):
        assert title in index
    assert " ms" in index
    out = capsys.readouterr().out
    assert "[18/18]" in out
    assert not list(tmp_path.glob(".*tmp"))
