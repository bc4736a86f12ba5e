"""Tests for texlib.io: round trips, conversions, argument errors and atomic writes."""

from __future__ import annotations

import types
from pathlib import Path

import numpy as np
import OpenImageIO as oiio  # noqa: N813
import pytest

import texlib as tl
from texlib import io as tio

SHAPE = (13, 7)  # odd, non-square: catches swapped rows/cols
CHANNELS = [1, 2, 3, 4]


def _shape(channels: int) -> tuple[int, ...]:
    return SHAPE if channels == 1 else (*SHAPE, channels)


def _unit_floats(channels: int, seed: int = 0) -> np.ndarray:
    """Random float32 in [0, 1] including the exact end points."""
    a = np.random.default_rng(seed).random(_shape(channels), dtype=np.float32)
    a.flat[0], a.flat[-1] = 0.0, 1.0
    return a


def _uints(dtype: type[np.generic], channels: int, seed: int = 0) -> np.ndarray:
    top = np.iinfo(dtype).max
    a = np.random.default_rng(seed).integers(0, top, _shape(channels), endpoint=True)
    a.flat[0], a.flat[-1] = 0, top
    return a.astype(dtype)


def _only(directory: Path) -> list[str]:
    return sorted(p.name for p in directory.iterdir())


# --------------------------------------------------------------------------- round trips


@pytest.mark.parametrize("channels", CHANNELS)
def test_png8_uint8_exact(tmp_path, channels):
    a = _uints(np.uint8, channels)
    path = tio.write_image(tmp_path / "a.png", a)
    assert path == tmp_path / "a.png"
    b = tio.read_image(path)
    assert b.dtype == np.uint8
    np.testing.assert_array_equal(b, a)


@pytest.mark.parametrize("channels", CHANNELS)
def test_png8_float_rounds_to_nearest(tmp_path, channels):
    a = _unit_floats(channels)
    b = tio.read_image(tio.write_image(tmp_path / "a.png", a))
    assert b.dtype == np.uint8
    np.testing.assert_array_equal(b, np.rint(a.astype(np.float64) * 255))


@pytest.mark.parametrize("channels", CHANNELS)
def test_png16_float_within_half_lsb(tmp_path, channels):
    a = _unit_floats(channels)
    b = tio.read_image(tio.write_image(tmp_path / "a.png", a, bits=16))
    assert b.dtype == np.uint16
    assert b.shape == a.shape
    err = np.abs(b / 65535.0 - a.astype(np.float64))
    assert err.max() <= 0.5 / 65535 + 1e-12


@pytest.mark.parametrize("channels", CHANNELS)
def test_png16_uint16_exact(tmp_path, channels):
    a = _uints(np.uint16, channels)
    b = tio.read_image(tio.write_image(tmp_path / "a.png", a, bits=16))
    assert b.dtype == np.uint16
    np.testing.assert_array_equal(b, a)


@pytest.mark.parametrize("channels", CHANNELS)
def test_exr32_float_exact(tmp_path, channels):
    # Float formats store values unchanged: outside [0, 1], tiny, huge, inf and NaN too.
    a = (np.random.default_rng(1).standard_normal(_shape(channels)) * 100).astype(np.float32)
    a.flat[:4] = [np.inf, -np.inf, np.nan, 1e-40]
    b = tio.read_image(tio.write_image(tmp_path / "a.exr", a))  # default bits=32
    assert b.dtype == np.float32
    np.testing.assert_array_equal(b, a)


@pytest.mark.parametrize("channels", CHANNELS)
def test_exr16_half_precision(tmp_path, channels):
    a = (np.random.default_rng(2).standard_normal(_shape(channels)) * 10).astype(np.float32)
    b = tio.read_image(tio.write_image(tmp_path / "a.exr", a, bits=16))
    assert b.dtype == np.float32  # half files come back as float32
    np.testing.assert_array_equal(b, a.astype(np.float16).astype(np.float32))
    np.testing.assert_allclose(b, a, rtol=2.0**-11, atol=2.0**-24)


def test_exr16_float16_input_exact(tmp_path):
    a = np.random.default_rng(3).random((*SHAPE, 3)).astype(np.float16)
    b = tio.read_image(tio.write_image(tmp_path / "a.exr", a, bits=16))
    np.testing.assert_array_equal(b, a.astype(np.float32))


@pytest.mark.parametrize("suffix", [".tif", ".tiff"])
@pytest.mark.parametrize("channels", CHANNELS)
def test_tiff32_float_exact(tmp_path, suffix, channels):
    a = (np.random.default_rng(4).standard_normal(_shape(channels)) * 3).astype(np.float32)
    b = tio.read_image(tio.write_image(tmp_path / f"a{suffix}", a, bits=32))
    assert b.dtype == np.float32
    np.testing.assert_array_equal(b, a)


@pytest.mark.parametrize("channels", CHANNELS)
@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
def test_tiff_uint_exact(tmp_path, channels, dtype):
    a = _uints(dtype, channels)
    b = tio.read_image(tio.write_image(tmp_path / "a.tif", a))  # default: the input's width
    assert b.dtype == dtype
    np.testing.assert_array_equal(b, a)


@pytest.mark.parametrize(
    ("name", "image", "stored"),
    [
        ("a.png", np.zeros(SHAPE, np.float32), np.uint8),
        ("a.png", np.zeros(SHAPE, np.uint16), np.uint8),
        ("a.tif", np.zeros(SHAPE, np.float32), np.uint16),
        ("a.tif", np.zeros(SHAPE, np.float64), np.uint16),
        ("a.tif", np.zeros(SHAPE, np.uint8), np.uint8),
        ("a.tif", np.zeros(SHAPE, np.uint16), np.uint16),
        ("a.exr", np.zeros(SHAPE, np.float16), np.float32),
        ("a.exr", np.zeros(SHAPE, np.uint8), np.float32),
    ],
)
def test_default_bits(tmp_path, name, image, stored):
    path = tio.write_image(tmp_path / name, image)
    inp = oiio.ImageInput.open(str(path))
    try:
        assert inp.spec().format == {np.uint8: "uint8", np.uint16: "uint16"}.get(stored, "float")
    finally:
        inp.close()
    assert tio.read_image(path).dtype == stored


def test_two_dim_and_single_channel_input_match(tmp_path):
    a = _uints(np.uint8, 1)
    b2 = tio.read_image(tio.write_image(tmp_path / "a.png", a))
    b3 = tio.read_image(tio.write_image(tmp_path / "b.png", a[:, :, None]))
    assert b2.shape == b3.shape == SHAPE
    np.testing.assert_array_equal(b2, a)
    np.testing.assert_array_equal(b3, a)


def test_alpha_is_not_premultiplied(tmp_path):
    # OIIO (un)premultiplies PNG alpha by default; the module must store channels verbatim.
    a = _uints(np.uint8, 4)
    a[..., 3] = np.arange(a[..., 3].size).reshape(SHAPE) % 3 * 60  # alpha 0, 60, 120
    la = _uints(np.uint16, 2)
    la[0, :, 1] = 0
    for name, img, bits in [("a.png", a, 8), ("la.png", la, 16), ("a.tif", a, 8)]:
        np.testing.assert_array_equal(
            tio.read_image(tio.write_image(tmp_path / name, img, bits=bits)), img
        )


def test_non_contiguous_input_and_input_untouched(tmp_path):
    base = np.linspace(-1.0, 2.0, 7 * 13 * 4, dtype=np.float32).reshape(7, 13, 4)
    a = base.transpose(1, 0, 2)[:, ::-1, :3]  # (13, 7, 3), strided view
    before = a.copy()
    b = tio.read_image(tio.write_image(tmp_path / "a.png", a, bits=16))
    np.testing.assert_array_equal(a, before)
    np.testing.assert_array_equal(b, np.rint(np.clip(before, 0, 1).astype(np.float64) * 65535))


def test_str_path_and_upper_case_suffix(tmp_path):
    a = _uints(np.uint8, 3)
    path = tio.write_image(str(tmp_path / "A.PNG"), a)
    assert isinstance(path, Path)
    np.testing.assert_array_equal(tio.read_image(str(path)), a)


def test_overwrite_replaces_contents(tmp_path):
    target = tmp_path / "a.exr"
    tio.write_image(target, np.zeros(SHAPE, np.float32))
    tio.write_image(target, np.ones((5, 3, 2), np.float32))
    np.testing.assert_array_equal(tio.read_image(target), np.ones((5, 3, 2), np.float32))


# --------------------------------------------------------------------------- conversions


def test_float_out_of_range_is_clipped(tmp_path):
    values = np.array([-1.0, -0.0, 0.0, 0.5, 1.0, 1.5, 1e30, np.inf, -np.inf], np.float64)
    image = np.tile(values, (3, 1))
    b8 = tio.read_image(tio.write_image(tmp_path / "a.png", image))
    np.testing.assert_array_equal(b8[0], [0, 0, 0, 128, 255, 255, 255, 255, 0])
    b16 = tio.read_image(tio.write_image(tmp_path / "a.tif", image))
    np.testing.assert_array_equal(b16[0], [0, 0, 0, 32768, 65535, 65535, 65535, 65535, 0])


@pytest.mark.parametrize(
    ("name", "bits"), [("a.png", 8), ("a.png", 16), ("a.tif", 8), ("a.tif", 16)]
)
def test_nan_rejected_for_integer_formats(tmp_path, name, bits):
    image = np.zeros(SHAPE, np.float32)
    image[3, 4] = np.nan
    with pytest.raises(ValueError, match="image"):
        tio.write_image(tmp_path / name, image, bits=bits)
    assert _only(tmp_path) == []


def test_uint8_to_16_bits_is_exact_times_257(tmp_path):
    a = np.arange(256, dtype=np.uint8).reshape(16, 16)
    b = tio.read_image(tio.write_image(tmp_path / "a.png", a, bits=16))
    np.testing.assert_array_equal(b, a.astype(np.uint16) * 257)


def test_uint16_to_8_bits_rounds_every_value(tmp_path):
    a = np.arange(65536, dtype=np.uint32).astype(np.uint16).reshape(256, 256)
    b = tio.read_image(tio.write_image(tmp_path / "a.tif", a, bits=8))
    assert b.dtype == np.uint8
    np.testing.assert_array_equal(b, np.round(a / 257.0).astype(np.uint8))


@pytest.mark.parametrize(("dtype", "top"), [(np.uint8, 255.0), (np.uint16, 65535.0)])
@pytest.mark.parametrize(("name", "bits"), [("a.exr", 32), ("a.tif", 32)])
def test_integers_scaled_to_unit_in_float_formats(tmp_path, dtype, top, name, bits):
    a = _uints(dtype, 3)
    b = tio.read_image(tio.write_image(tmp_path / name, a, bits=bits))
    np.testing.assert_array_equal(b, (a / top).astype(np.float32))


@pytest.mark.parametrize(("dtype", "top"), [(np.uint8, 255), (np.uint16, 65535)])
def test_read_as_float32_scales_integers(tmp_path, dtype, top):
    a = _uints(dtype, 4)
    path = tio.write_image(tmp_path / "a.png", a, bits=np.dtype(dtype).itemsize * 8)
    for requested in (np.float32, "float32", np.dtype(np.float32)):
        b = tio.read_image(path, dtype=requested)
        assert b.dtype == np.float32
        np.testing.assert_allclose(b, a / top, rtol=1e-7, atol=0)
    assert b.min() == 0.0
    assert b.max() == 1.0


def test_read_as_float32_keeps_float_files(tmp_path):
    a = np.random.default_rng(5).standard_normal((*SHAPE, 2)).astype(np.float32) * 7
    b = tio.read_image(tio.write_image(tmp_path / "a.exr", a), dtype=np.float32)
    np.testing.assert_array_equal(b, a)


# --------------------------------------------------------------------------- argument errors


@pytest.mark.parametrize("dtype", [bool, np.int8, np.int16, np.int64, np.uint32, np.complex128])
def test_bad_dtype(tmp_path, dtype):
    with pytest.raises(TypeError, match=r"image.*uint8.*uint16.*float32"):
        tio.write_image(tmp_path / "a.png", np.zeros(SHAPE, dtype))
    assert _only(tmp_path) == []


@pytest.mark.parametrize(
    "shape", [(5,), (2, 3, 4, 1), (), (0, 5), (5, 0), (0, 5, 3), (4, 4, 0), (4, 4, 5)]
)
def test_bad_shape(tmp_path, shape):
    with pytest.raises(ValueError, match="image"):
        tio.write_image(tmp_path / "a.exr", np.zeros(shape, np.float32))
    assert _only(tmp_path) == []


@pytest.mark.parametrize("name", ["a.jpg", "a", "a.png.bak", "a.tga"])
def test_bad_extension(tmp_path, name):
    with pytest.raises(ValueError, match=r"\.exr, \.png, \.tif, \.tiff"):
        tio.write_image(tmp_path / name, np.zeros(SHAPE, np.float32))
    assert _only(tmp_path) == []


@pytest.mark.parametrize(
    ("name", "bits", "allowed"),
    [
        ("a.png", 32, r"\[8, 16\]"),
        ("a.png", 4, r"\[8, 16\]"),
        ("a.tif", 12, r"\[8, 16, 32\]"),
        ("a.exr", 8, r"\[16, 32\]"),
        ("a.exr", "32", r"\[16, 32\]"),
        ("a.png", True, r"\[8, 16\]"),
        ("a.png", [8], r"\[8, 16\]"),
        ("a.tif", 16.0, r"\[8, 16, 32\]"),
    ],
)
def test_bad_bits(tmp_path, name, bits, allowed):
    with pytest.raises(ValueError, match=rf"bits.*{allowed}"):
        tio.write_image(tmp_path / name, np.zeros(SHAPE, np.float32), bits=bits)
    assert _only(tmp_path) == []


def test_missing_directory_is_not_created(tmp_path):
    target = tmp_path / "missing" / "a.png"
    with pytest.raises(FileNotFoundError, match="directory"):
        tio.write_image(target, np.zeros(SHAPE, np.uint8))
    assert not target.parent.exists()


def test_read_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError):
        tio.read_image(tmp_path / "nope.png")


def test_read_unreadable_file(tmp_path):
    path = tmp_path / "bad.png"
    path.write_bytes(b"this is not a PNG file")
    with pytest.raises(OSError, match=r"bad\.png") as info:
        tio.read_image(path)
    assert not isinstance(info.value, FileNotFoundError)


def test_read_as_float64_scales_integers_like_skimage(tmp_path):
    from skimage.util import img_as_float64

    for dtype in (np.uint8, np.uint16):
        a = _uints(dtype, 3, seed=4)
        back = tio.read_image(tio.write_image(tmp_path / "a.tif", a), dtype=np.float64)
        assert back.dtype == np.float64
        np.testing.assert_allclose(back, img_as_float64(a), rtol=0, atol=1e-15)
    f = _unit_floats(2)
    back = tio.read_image(tio.write_image(tmp_path / "f.exr", f), dtype=np.float64)
    np.testing.assert_array_equal(back, f.astype(np.float64))


@pytest.mark.parametrize("dtype", [np.float16, np.uint8, "nonsense"])
def test_read_bad_dtype(tmp_path, dtype):
    path = tio.write_image(tmp_path / "a.png", np.zeros(SHAPE, np.uint8))
    with pytest.raises(ValueError, match="dtype"):
        tio.read_image(path, dtype=dtype)


# --------------------------------------------------------------------------- atomicity


@pytest.mark.parametrize("name", ["a.png", "a.tif", "a.exr"])
def test_success_leaves_no_temp_file(tmp_path, name):
    tio.write_image(tmp_path / name, _unit_floats(3))
    tio.write_image(tmp_path / name, _unit_floats(4))  # overwrite too
    assert _only(tmp_path) == [name]


def _failing_oiio(mode: str, seen: list[str]) -> types.ModuleType:
    """OpenImageIO stand-in whose write_image fails after writing one scanline."""

    class FailingOutput:
        def __init__(self, real):
            self._real = real

        def open(self, name, spec):
            seen.append(name)
            return self._real.open(name, spec)

        def write_image(self, data):
            assert Path(seen[-1]).is_file()  # the temporary file exists by now
            self._real.write_scanline(0, 0, data[0])
            if mode == "raise":
                raise RuntimeError("simulated failure midway")
            return False

        def __getattr__(self, attr):
            return getattr(self._real, attr)

    class FailingImageOutput:
        @staticmethod
        def create(name):
            return FailingOutput(oiio.ImageOutput.create(name))

    fake = types.ModuleType("failing_oiio")
    fake.__dict__.update(vars(oiio))
    fake.ImageOutput = FailingImageOutput
    return fake


@pytest.mark.parametrize(("mode", "error"), [("raise", RuntimeError), ("false", OSError)])
@pytest.mark.parametrize("name", ["a.png", "a.tif", "a.exr"])
def test_failed_write_keeps_old_file(tmp_path, monkeypatch, mode, error, name):
    target = tmp_path / name
    tio.write_image(target, _uints(np.uint8, 3, seed=7))
    old, old_pixels = target.read_bytes(), tio.read_image(target)
    seen: list[str] = []
    monkeypatch.setattr(tio, "oiio", _failing_oiio(mode, seen))
    with pytest.raises(error):
        tio.write_image(target, _uints(np.uint8, 3, seed=8))
    monkeypatch.undo()

    (tmp,) = seen
    assert Path(tmp).parent == tmp_path
    assert Path(tmp).name.startswith(f".{name}.")
    assert Path(tmp).name.endswith(".tmp")
    assert target.read_bytes() == old
    assert _only(tmp_path) == [name]
    np.testing.assert_array_equal(tio.read_image(target), old_pixels)


def test_failed_replace_keeps_old_file(tmp_path, monkeypatch):
    target = tmp_path / "a.png"
    target.write_bytes(b"old bytes")

    def broken_replace(src, dst):
        raise PermissionError("simulated rename failure")

    monkeypatch.setattr(tio.os, "replace", broken_replace)
    with pytest.raises(tl.FileError) as caught:
        tio.write_image(target, np.zeros(SHAPE, np.uint8))
    assert caught.value.filename == str(target)  # the user's path, not the temporary
    assert isinstance(caught.value.__cause__, PermissionError)
    monkeypatch.undo()
    assert target.read_bytes() == b"old bytes"
    assert _only(tmp_path) == ["a.png"]


def test_target_is_directory(tmp_path):
    (tmp_path / "d.png").mkdir()
    with pytest.raises(OSError, match=r"d\.png"):
        tio.write_image(tmp_path / "d.png", np.zeros(SHAPE, np.uint8))
    assert _only(tmp_path) == ["d.png"]
    assert (tmp_path / "d.png").is_dir()


# --------------------------------------------------------------------------- full disks


@pytest.fixture
def small_disk(tmp_path):
    """A 256 KiB tmpfs mounted at a fresh folder (needs root; skipped elsewhere)."""
    import subprocess

    mount_point = tmp_path / "small"
    mount_point.mkdir()
    done = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(mount_point)],
        capture_output=True,
        check=False,
    )
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.decode().strip()}")
    try:
        yield mount_point
    finally:
        subprocess.run(["umount", str(mount_point)], check=False)


@pytest.mark.parametrize("name", ["a.png", "a.tif", "a.exr"])
def test_full_disk_keeps_old_file(small_disk, name):
    target = small_disk / name
    tio.write_image(target, _uints(np.uint8, 3, seed=7))
    old = target.read_bytes()
    noise = np.random.default_rng(1).random((400, 400, 3)).astype(np.float32)
    with pytest.raises(OSError, match=r"a\.(png|tif|exr)"):
        tio.write_image(target, noise, bits=16 if name.endswith(".png") else None)
    assert target.read_bytes() == old
    assert _only(small_disk) == [name]


def test_truncating_writer_that_reports_success_keeps_old_file(tmp_path, monkeypatch):
    # what OpenImageIO's PNG writer does on a full disk: success, and half a file
    target = tmp_path / "a.png"
    tio.write_image(target, _uints(np.uint8, 3, seed=7))
    old = target.read_bytes()
    real = tio._write_oiio

    def truncating(final, tmp, data, *label):
        real(final, tmp, data, *label)
        size = tmp.stat().st_size
        with open(tmp, "r+b") as f:
            f.truncate(size // 2)

    monkeypatch.setattr(tio, "_write_oiio", truncating)
    with pytest.raises(tl.FileError, match="read back") as caught:
        tio.write_image(target, _uints(np.uint8, 3, seed=8))
    assert isinstance(caught.value, OSError)
    monkeypatch.undo()
    assert target.read_bytes() == old
    assert _only(tmp_path) == ["a.png"]


def test_writer_that_writes_other_pixels_keeps_old_file(tmp_path, monkeypatch):
    target = tmp_path / "a.tif"
    tio.write_image(target, _uints(np.uint8, 3, seed=7))
    old = target.read_bytes()
    real = tio._write_oiio
    monkeypatch.setattr(
        tio, "_write_oiio", lambda final, tmp, data, *label: real(final, tmp, data ^ 1, *label)
    )
    with pytest.raises(tl.FileError, match="differ"):
        tio.write_image(target, _uints(np.uint8, 3, seed=8))
    monkeypatch.undo()
    assert target.read_bytes() == old


def test_failed_flush_keeps_old_file(tmp_path, monkeypatch):
    import errno
    import os

    target = tmp_path / "a.exr"
    tio.write_image(target, _unit_floats(3))
    old = target.read_bytes()

    def no_space(fd):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(tio.os, "fsync", no_space)
    with pytest.raises(OSError, match="No space"):
        tio.write_image(target, _unit_floats(4))
    monkeypatch.undo()
    assert target.read_bytes() == old
    assert _only(tmp_path) == ["a.exr"]


# --------------------------------------------------------------------------- colour spaces


def _stored_colorspace(path):
    inp = oiio.ImageInput.open(str(path))
    try:
        return str(inp.spec().getattribute("oiio:ColorSpace") or "").lower()
    finally:
        inp.close()


def _srgb(v):
    v = np.clip(np.asarray(v, np.float64), 0, 1)
    return np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055)


@pytest.mark.parametrize(("name", "bits"), [("a.png", 8), ("a.png", 16), ("a.tif", 16)])
@pytest.mark.parametrize("channels", [1, 2, 3, 4])
def test_linear_data_is_encoded_to_srgb_in_integer_files(tmp_path, name, bits, channels):
    linear = _unit_floats(channels, seed=9)
    path = tio.write_image(tmp_path / name, linear, bits=bits, colorspace="linear")
    top = 2**bits - 1
    want = _srgb(linear)
    if channels in (2, 4):  # alpha stays linear
        want[..., -1] = linear[..., -1]
    np.testing.assert_array_equal(tio.read_image(path), np.rint(want * top).astype(f"uint{bits}"))
    assert "srgb" in _stored_colorspace(path)


def test_float_files_keep_linear_values_and_say_so(tmp_path):
    linear = _unit_floats(3, seed=10)
    path = tio.write_image(tmp_path / "a.exr", linear, colorspace="linear")
    np.testing.assert_array_equal(tio.read_image(path), linear)
    assert "lin" in _stored_colorspace(path)
    encoded = tio.write_image(tmp_path / "s.exr", linear, colorspace="srgb")
    np.testing.assert_array_equal(tio.read_image(encoded), linear)  # already encoded: as is
    assert "srgb" in _stored_colorspace(encoded)


def test_srgb_data_is_stored_as_is_and_bad_colorspaces_are_refused(tmp_path):
    values = _unit_floats(3, seed=11)
    plain = tio.read_image(tio.write_image(tmp_path / "p.png", values))
    labelled = tio.read_image(tio.write_image(tmp_path / "s.png", values, colorspace="srgb"))
    np.testing.assert_array_equal(plain, labelled)
    with pytest.raises(ValueError, match="colorspace"):
        tio.write_image(tmp_path / "x.png", values, colorspace="rec2020")
