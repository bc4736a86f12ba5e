"""Tiles: fields as Dask arrays, filters on them, streamed tiled files, a local cluster."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import dask
import dask.array as da
import numpy as np
import OpenImageIO as oiio  # noqa: N813
import pytest
import zarr
from numpy.testing import assert_array_equal

import texlib as tl
from texlib.graph.render import render_window

ROOT = Path(__file__).resolve().parents[1]


def _material():
    x, _ = tl.coords()
    return tl.stack(
        tl.fbm(tl.perlin(scale=5, seed=2), octaves=4) * 0.5 + 0.5,
        tl.voronoi(scale=7, seed=3, output="edge"),
        tl.value_noise(scale=9, seed=4) * x,
    )


# --------------------------------------------------------------------------- to_dask


@pytest.mark.parametrize(
    ("region", "chunks"),
    [
        (None, 64),
        ((np.pi, 0.1, 2 * np.pi, 1.3), (50, 33)),  # a grid that is not exact for regions
        ((1e8, -3.0, 1e8 + 0.5, -2.5), (128, 300)),
    ],
)
@pytest.mark.parametrize("precision", ["float32", "float64"])
def test_to_dask_blocks_have_the_bits_of_the_whole_render(region, chunks, precision):
    field = _material()
    shape = (300, 257)
    whole = field.render(shape, region=region, precision=precision)
    lazy = field.to_dask(shape, chunks=chunks, region=region, precision=precision)
    assert lazy.shape == whole.shape and lazy.dtype == whole.dtype
    with dask.config.set(scheduler="threads"):
        assert_array_equal(lazy.compute(), whole)
    assert_array_equal(lazy[100:200, 7:150].compute(scheduler="sync"), whole[100:200, 7:150])


def test_to_dask_float64_and_one_channel():
    field = tl.fbm(tl.perlin(scale=3, seed=1), octaves=3)
    lazy = field.to_dask((65, 70), chunks=16, dtype=np.float64, precision="float64")
    assert lazy.ndim == 2 and lazy.dtype == np.float64
    assert_array_equal(
        lazy.compute(), field.render((65, 70), dtype=np.float64, precision="float64")
    )


def test_to_dask_beyond_one_render_computes_only_the_blocks_asked_for():
    field = tl.perlin(scale=1000, seed=5)
    side = 1 << 17  # 64 GiB, twice the largest single render: only blocks exist
    lazy = field.to_dask((side, side), chunks=1024)
    block = lazy[5 * 1024 : 5 * 1024 + 16, -16:].compute()
    want = render_window(field, (side, side), (5 * 1024, 5 * 1024 + 16, side - 16, side))
    assert_array_equal(block, want)
    # the unit square at 2**20 pixels: an exact grid, so a region render agrees too
    pitch = 1.0 / side
    region = (1 - 16 * pitch, 5 * 1024 * pitch, 1.0, (5 * 1024 + 16) * pitch)
    assert_array_equal(block, field.render((16, 16), region=region))


def test_to_dask_graphs_pickle_without_opencl_objects():
    import pickle

    lazy = _material().to_dask((64, 64), chunks=32)
    lazy.compute()  # builds kernels in this process; the graph must still hold none
    restored = pickle.loads(pickle.dumps(lazy))
    assert_array_equal(restored.compute(), lazy.compute())


@pytest.mark.parametrize(
    ("kwargs", "error"),
    [
        ({"shape": (0, 4)}, ValueError),
        ({"shape": (4, 4), "chunks": 0}, ValueError),
        ({"shape": (4, 4), "chunks": "big"}, TypeError),
        ({"shape": (4, 4), "precision": "half"}, ValueError),
        ({"shape": (4, 4), "dtype": np.int32}, TypeError),
        ({"shape": (4, 4), "region": (1, 0, 0, 1)}, ValueError),
    ],
)
def test_to_dask_refuses_bad_arguments(kwargs, error):
    with pytest.raises(error):
        tl.perlin().to_dask(**kwargs)


# --------------------------------------------------------------------------- filters

FILTERS = {
    "gaussian": lambda a, m: tl.gaussian(a, 2.5, mode=m, cval=0.3),
    "box": lambda a, m: tl.box(a, (5, 4), mode=m, cval=0.3),
    "sharpen": lambda a, m: tl.sharpen(a, 1.5, 0.7, mode=m, cval=0.3),
    "sobel": lambda a, m: tl.sobel(a, mode=m),
    "sobel axis 0": lambda a, m: tl.sobel(a, axis=0, mode=m),
    "laplacian": lambda a, m: tl.laplacian(a, mode=m),
    "median": lambda a, m: tl.median(a, 5, mode=m),
}


@pytest.mark.parametrize("mode", ["reflect", "mirror", "nearest", "wrap", "constant"])
@pytest.mark.parametrize("name", FILTERS)
def test_filters_on_dask_arrays_equal_the_whole_image_filter(name, mode):
    rng = np.random.default_rng(7)
    rgb = rng.random((103, 77, 3)).astype(np.float32)
    gray = (rng.random((61, 90)) * 255).astype(np.uint8)
    for image, chunks in ((rgb, (40, 30, 3)), (gray, (20, 7))):  # chunks below the halo too
        lazy = FILTERS[name](da.from_array(image, chunks=chunks), mode)
        assert_array_equal(lazy.compute(), FILTERS[name](image, mode))


def test_filters_on_a_field_as_dask_equal_the_field_filter():
    field = tl.fbm(tl.perlin(scale=4, seed=1, tileable=True), octaves=5)
    lazy = tl.gaussian(field.to_dask((128, 128), chunks=48), 3.0, mode="wrap")
    assert_array_equal(lazy.compute(), tl.gaussian(field, 3.0, mode="wrap", shape=(128, 128)))


# --------------------------------------------------------------------------- tiled files


def _levels(path: Path, count: int) -> list[np.ndarray]:
    if path.suffix == ".zarr":
        group = zarr.open_group(str(path), mode="r")
        return [np.asarray(group[str(k)]) for k in range(count)]
    inp = oiio.ImageInput.open(str(path))
    assert inp is not None, oiio.geterror()
    levels = []
    try:
        for k in range(count):
            subimage, miplevel = 0, k  # MIP levels, in EXR and TIFF alike
            assert inp.seek_subimage(subimage, miplevel)
            assert inp.spec().tile_width > 0  # tiled
            levels.append(inp.read_image(subimage, miplevel, 0, inp.spec().nchannels, "float"))
    finally:
        inp.close()
    return levels


@pytest.mark.parametrize("suffix", [".exr", ".tif", ".zarr"])
def test_tiled_pyramids_are_the_mip_chain_of_the_whole_render(tmp_path, suffix):
    field = _material()
    shape = (300, 257)
    chain = tl.mipmaps(field.render(shape))
    path = tl.io.write_tiled(tmp_path / f"m{suffix}", field, shape=shape, tile=64, pyramid=True)
    levels = _levels(path, len(chain))
    for got, want in zip(levels, chain, strict=True):
        assert_array_equal(got.reshape(want.shape), want)
    assert sorted(p.name for p in tmp_path.iterdir()) == [f"m{suffix}"]  # no temporaries


@pytest.mark.parametrize("suffix", [".tif", ".zarr"])
def test_tiled_files_of_arrays_and_dask_arrays_in_their_own_dtype(tmp_path, suffix):
    image = (np.random.default_rng(3).random((130, 70)) * 65535).astype(np.uint16)
    for source in (image, da.from_array(image, chunks=(32, 64))):
        path = tl.io.write_tiled(tmp_path / f"a{suffix}", source, tile=32, pyramid=True)
        chain = tl.mipmaps(image)
        if suffix == ".zarr":
            levels = _levels(path, len(chain))
            assert levels[0].dtype == np.uint16
        else:
            levels = [lvl * 65535 for lvl in _levels(path, len(chain))]
        for got, want in zip(levels, chain, strict=True):
            assert_array_equal(np.rint(got.reshape(want.shape)), want)


def test_tiled_write_converts_like_write_image(tmp_path):
    field = tl.perlin(scale=3, seed=1) * 0.5 + 0.5
    path = tl.io.write_tiled(tmp_path / "a.tif", field, shape=(40, 50), tile=16, dtype=np.uint8)
    want = np.rint(np.clip(field.render((40, 50)).astype(np.float64), 0, 1) * 255)
    assert_array_equal(tl.io.read_image(path), want.astype(np.uint8))
    half = tl.io.write_tiled(tmp_path / "h.exr", field, shape=(40, 50), dtype=np.float16)
    assert_array_equal(tl.io.read_image(half), field.render((40, 50)).astype(np.float16))


def test_a_failed_tiled_write_keeps_the_old_file(tmp_path, monkeypatch):
    from texlib.tiles import writers

    target = tmp_path / "a.exr"
    tl.io.write_image(target, np.zeros((8, 8), np.float32))
    old = target.read_bytes()
    calls = []

    def failing(self, r0, band):
        calls.append(r0)
        if len(calls) == 3:
            raise tl.FileError("simulated failure midway")
        return real(self, r0, band)

    real = writers._OiioSink.write
    monkeypatch.setattr(writers._OiioSink, "write", failing)
    with pytest.raises(tl.FileError, match="midway"):
        tl.io.write_tiled(target, tl.perlin(), shape=(200, 64), tile=32, pyramid=True)
    assert target.read_bytes() == old
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.exr"]


@pytest.mark.parametrize(
    ("kwargs", "error"),
    [
        ({"path": "a.png"}, ValueError),
        ({"tile": 20}, ValueError),
        ({"tile": 8}, ValueError),
        ({"dtype": np.int32}, ValueError),
        ({"shape": None}, ValueError),
        ({"pyramid": "yes"}, TypeError),
    ],
)
def test_tiled_write_refuses_bad_arguments(tmp_path, kwargs, error):
    options = {"path": "a.exr", "shape": (16, 16), "tile": 16, **kwargs}
    path = tmp_path / options.pop("path")
    with pytest.raises(error):
        tl.io.write_tiled(path, tl.perlin(), **options)
    with pytest.raises(FileNotFoundError):
        tl.io.write_tiled(tmp_path / "missing" / "a.exr", tl.perlin(), shape=(16, 16))


_BOUNDED = textwrap.dedent(
    """
    import resource, sys
    import texlib as tl
    field = tl.fbm(tl.perlin(scale=64, seed=1), octaves=3) * 0.5 + 0.5
    field.render((64, 64))
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    tl.io.write_tiled(sys.argv[1], field, shape=(8192, 8192), tile=512, pyramid=True,
                      compression="none", progress=False)
    after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    print((after - before) // 1024)
    """
)


def test_streamed_pyramids_keep_memory_at_a_few_bands(tmp_path):
    # 8192^2 float32 is 256 MiB (341 MiB with its levels); a band of 512 rows is 16 MiB
    done = subprocess.run(
        [sys.executable, "-c", _BOUNDED, str(tmp_path / "big.exr")],
        capture_output=True,
        text=True,
        check=True,
        cwd=ROOT,
        timeout=600,
    )
    grown_mib = int(done.stdout.split()[-1])
    assert grown_mib < 160, f"peak resident memory grew by {grown_mib} MiB"


# --------------------------------------------------------------------------- a local cluster


def test_a_local_cluster_renders_and_writes_the_same_bits(tmp_path):
    distributed = pytest.importorskip("distributed")
    field = _material()
    shape = (256, 200)
    whole = field.render(shape)
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        lazy = field.to_dask(shape, chunks=(64, 100))
        assert_array_equal(client.compute(lazy).result(), whole)
        workers = client.run(lambda: __import__("os").getpid())
        assert len(set(workers.values())) == 2  # two processes did the work
        path = tl.io.write_tiled(tmp_path / "c.exr", lazy, tile=64, pyramid=True)
    chain = tl.mipmaps(whole)
    for got, want in zip(_levels(path, len(chain)), chain, strict=True):
        assert_array_equal(got.reshape(want.shape), want)
