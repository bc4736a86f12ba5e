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
    # a non-square size keeps cells square: the region grows on the long axis
    want = tl.marble(seed=3).render((64, 96), region=(0, 0, 1.5, 1))
    assert np.abs(img - want).max() <= 0.5 / 255 + 1e-6
    assert "wrote" in capsys.readouterr().out
    assert cli.main(["render", str(script), "-o", str(out), "--size", "64x96", "--stretch"]) == 0
    want = tl.marble(seed=3).render((96, 64))  # the unit square, stretched
    assert np.abs(read_image(out, dtype=np.float32) - want).max() <= 0.5 / 255 + 1e-6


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
    field = tl.fbm(tl.perlin(scale=6, seed=2))
    want = tl.mipmaps(field.render((200, 300), region=(0, 0, 1.5, 1)))  # square cells
    inp = oiio.ImageInput.open(str(out))
    for k, level in enumerate(want):
        assert inp.seek_subimage(0, k) and inp.spec().tile_width == 64
        np.testing.assert_array_equal(inp.read_image(0, k, 0, 1, "float")[..., 0], level)
    inp.close()
    assert cli.main([*args, "--bits", "16"]) == 1
    assert "--bits" in capsys.readouterr().err


@pytest.mark.slow  # 44 kernels to build: run with the slow tests (CI runs both)
def test_gallery_renders_every_panel_and_an_index(tmp_path, capsys):
    from texlib.gallery import panels

    assert cli.main(["gallery", "--out", str(tmp_path), "--size", "32"]) == 0
    names = [p.stem for p in panels()]
    assert len(names) == 26
    for name in names:
        img = read_image(tmp_path / f"{name}.png")
        # materials: the base colour, the normal map and the lit sphere, in colour
        assert img.shape[:2] == ((32, 96) if "_material_" in name else (32, 32))
        assert img.max() > img.min()  # not blank
        if "_material_" in name:
            colour, normal = img[:, :32].astype(float), img[:, 32:64].astype(float)
            lit = img[:, 64:].astype(float)
            assert np.ptp(colour, axis=-1).max() > 0  # not grey
            assert abs(normal[..., 2].mean() - 255) < abs(normal[..., 0].mean() - 255)  # z up
            assert lit[16, 16].mean() > lit[1, 1].mean()  # the sphere is lit, the sky dark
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
        *(f"Material: {m.replace('_', ' ')}" for m in tl.materials.LIBRARY),
    ):
        assert title in index
    assert " ms" in index
    out = capsys.readouterr().out
    assert "[26/26]" not in out and "wrote 26 panels" in out  # piped: the result line only
    assert not list(tmp_path.glob(".*tmp"))


# --------------------------------------------------------------------------- as a user runs it


def _texlib(*args, cwd):
    import subprocess
    import sys

    return subprocess.run(
        [sys.executable, "-m", "texlib.cli", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def test_version_and_help_for_every_option(tmp_path):
    done = _texlib("--version", cwd=tmp_path)
    assert done.returncode == 0 and done.stdout.strip() == f"texlib {tl.__version__}"
    for command in ("render", "gallery"):
        text = _texlib(command, "--help", cwd=tmp_path).stdout
        options = cli.build_parser()._subparsers._group_actions[0].choices[command]._actions
        for action in options:
            assert action.help, f"{command} {action.option_strings or action.dest} has no help"
            for flag in action.option_strings:
                assert flag in text
    assert "WIDTHxHEIGHT" in _texlib("render", "--help", cwd=tmp_path).stdout


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        ("import texlib as tl\nfield = tl.perlin(\n", "tex.py:2: SyntaxError"),
        (
            "import texlib as tl\nx = 1\nfield = tl.perlin(scale=-1)\n",
            "tex.py:3: InvalidArgumentError",
        ),
        ("field = 3.0\n", "`field` must be a texlib Field, got float"),
        ("import texlib as tl\nnoise = tl.perlin()\n", "variable named `field`"),
    ],
)
def test_errors_in_a_field_file_point_at_its_own_line(tmp_path, source, expected):
    (tmp_path / "tex.py").write_text(source)
    done = _texlib("render", "tex.py", "-o", "out.png", cwd=tmp_path)
    assert done.returncode == 1
    assert expected in done.stderr
    assert "Traceback" not in done.stderr and "texlib/" not in done.stderr
    assert not (tmp_path / "out.png").exists()
    if "SyntaxError" in expected:
        full = _texlib("render", "tex.py", "-o", "out.png", "--traceback", cwd=tmp_path)
        assert "Traceback" in full.stderr


def test_missing_files_and_bad_outputs_are_one_line_errors(tmp_path):
    (tmp_path / "tex.py").write_text("import texlib as tl\nfield = tl.perlin()\n")
    (tmp_path / "folder").mkdir()
    (tmp_path / "taken.png").mkdir()
    cases = [
        (("render", "nope.py", "-o", "out.png"), "nope.py: no such file"),
        (("render", "folder", "-o", "out.png"), "folder: is a directory"),
        (("render", "tex.py", "-o", "missing/out.png", "--size", "8x8"), "missing"),
        (("render", "tex.py", "-o", "taken.png", "--size", "8x8"), "taken.png"),
    ]
    for args, expected in cases:
        done = _texlib(*args, cwd=tmp_path)
        assert done.returncode == 1, args
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and expected in lines[0], done.stderr
        assert ".tmp" not in done.stderr  # never the hidden temporary name


def test_piped_runs_print_the_result_only_and_quiet_nothing(tmp_path):
    (tmp_path / "tex.py").write_text("import texlib as tl\nfield = tl.value_noise(seed=81)\n")
    done = _texlib("render", "tex.py", "-o", "a.png", "--size", "16x8", cwd=tmp_path)
    assert done.returncode == 0
    assert done.stdout.startswith("wrote a.png") and "compiling" not in done.stdout
    quiet = _texlib("render", "tex.py", "-o", "b.png", "--size", "16x8", "-q", cwd=tmp_path)
    assert quiet.returncode == 0 and quiet.stdout == "" and (tmp_path / "b.png").exists()


def test_a_field_panel_and_a_material_panel_render():
    from texlib.gallery import gallery_dir, kernels_of, load_field, render_panel

    field, doc = load_field(gallery_dir() / "12_marble.py")
    assert doc.startswith("Marble") and render_panel(field, (16, 16)).shape == (16, 16)
    material, doc = load_field(gallery_dir() / "19_material_marble.py")
    assert isinstance(material, tl.Material) and doc.startswith("Material: marble")
    assert len(kernels_of(material)) == 2  # its maps and its lit preview
    panel = render_panel(material, (16, 16))
    assert panel.shape == (16, 48, 3) and panel.min() >= 0 and panel.max() <= 1


def test_render_writes_a_material_panel(tmp_path):
    from texlib.gallery import gallery_dir

    out = tmp_path / "marble.png"
    script = gallery_dir() / "19_material_marble.py"  # the panel test's: its kernels shared
    assert cli.main(["render", str(script), "-o", str(out), "--size", "16x16", "-q"]) == 0
    assert read_image(out).shape == (16, 48, 3)  # colour, normal map, lit sphere
    tiled = ["render", str(script), "-o", str(tmp_path / "w.exr"), "--tiled", "-q"]
    assert cli.main(tiled) == 1  # a material is no tiled field: refused with a message
