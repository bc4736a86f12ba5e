"""Reliability: one exception hierarchy, allocations refused before they fail, OpenCL errors
wrapped, and the same bits in every process."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pyopencl as cl
import pytest
from numpy.testing import assert_array_equal

import texlib as tl
from texlib._runtime import memory
from texlib._runtime.context import runtime
from texlib._runtime.device import simulate_device

ROOT = Path(__file__).resolve().parents[1]
IMG = np.zeros((16, 16), np.float32)

# --------------------------------------------------------------------------- hierarchy

BAD_VALUES = {
    "perlin scale": lambda: tl.perlin(scale=-1),
    "fbm octaves": lambda: tl.fbm(tl.perlin(), octaves=0),
    "render shape": lambda: tl.perlin().render((0, 4)),
    "render region": lambda: tl.perlin().render((4, 4), region=(1, 0, 0, 1)),
    "render precision": lambda: tl.perlin().render((4, 4), precision="half"),
    "gaussian sigma": lambda: tl.gaussian(IMG, -1.0),
    "gaussian mode": lambda: tl.gaussian(IMG, 1.0, mode="bogus"),
    "resize shape": lambda: tl.resize_bilinear(IMG, (0, 3)),
    "polygon shape": lambda: tl.fill_polygon((4, 0), [(0, 0), (1, 0), (0, 1)]),
    "seed outside": lambda: tl.seed_fill(IMG, (99, 0), 1.0),
    "write extension": lambda: tl.io.write_image("x.bmp", IMG),
    "voronoi output": lambda: tl.voronoi(output="f9"),
}
BAD_TYPES = {
    "perlin seed": lambda: tl.perlin(seed="one"),
    "render dtype": lambda: tl.perlin().render((4, 4), dtype=np.int32),
    "gaussian image": lambda: tl.gaussian(np.zeros((4, 4), bool), 1.0),
    "stack item": lambda: tl.stack(tl.perlin(), "red"),
    "write dtype": lambda: tl.io.write_image("x.png", np.zeros((4, 4), np.int64)),
}


@pytest.mark.parametrize("call", BAD_VALUES.values(), ids=BAD_VALUES.keys())
def test_bad_values_raise_texlib_value_errors(call):
    with pytest.raises(tl.InvalidArgumentError) as caught:
        call()
    assert isinstance(caught.value, ValueError)
    assert isinstance(caught.value, tl.TexlibError)


@pytest.mark.parametrize("call", BAD_TYPES.values(), ids=BAD_TYPES.keys())
def test_bad_types_raise_texlib_type_errors(call):
    with pytest.raises(tl.ArgumentTypeError) as caught:
        call()
    assert isinstance(caught.value, TypeError)
    assert isinstance(caught.value, tl.TexlibError)


def test_file_errors_are_os_errors(tmp_path):
    with pytest.raises(tl.MissingFileError) as caught:
        tl.io.read_image(tmp_path / "missing.png")
    assert isinstance(caught.value, FileNotFoundError)
    assert caught.value.filename == str(tmp_path / "missing.png")
    (tmp_path / "junk.png").write_bytes(b"not a png")
    with pytest.raises(tl.FileError) as caught:
        tl.io.read_image(tmp_path / "junk.png")
    assert isinstance(caught.value, OSError)


def test_no_builtin_value_or_type_error_is_raised_on_purpose():
    # every raise in texlib names a texlib error class (the classes derive from the built-ins)
    offenders = []
    for path in (ROOT / "texlib").rglob("*.py"):
        for number, line in enumerate(path.read_text().splitlines(), 1):
            stripped = line.strip()
            for builtin in ("ValueError", "TypeError", "OSError", "FileNotFoundError"):
                if stripped.startswith(f"raise {builtin}("):
                    offenders.append(f"{path.relative_to(ROOT)}:{number}")
    assert offenders == []


# --------------------------------------------------------------------------- allocations


def test_renders_beyond_the_largest_allocation_go_in_bands_with_the_same_bits():
    x, _ = tl.coords()
    field = tl.stack(tl.fbm(tl.perlin(scale=5, seed=2), octaves=4), tl.voronoi(scale=7) + x)
    region = (np.pi, 0.1, 2 * np.pi, 1.3)  # a grid that is not exact for regions
    whole = field.render((300, 257), region=region)
    for rows_per_band in (1, 33, 64, 299):
        with simulate_device(max_alloc_bytes=257 * 2 * 4 * rows_per_band):
            assert_array_equal(field.render((300, 257), region=region), whole)
            out = np.empty_like(whole)
            assert field.render((300, 257), region=region, out=out) is out
            assert_array_equal(out, whole)
    # one row beyond the limit cannot be split
    with simulate_device(max_alloc_bytes=100), pytest.raises(tl.AllocationError) as caught:
        field.render((4, 257))
    assert isinstance(caught.value, MemoryError)
    assert caught.value.limit == 100


def test_host_memory_bounds_a_banded_render(monkeypatch):
    monkeypatch.setattr(memory, "available_host_bytes", lambda: 1 << 20)
    with pytest.raises(tl.AllocationError, match="host memory") as caught:
        tl.white_noise().render((1024, 1024))
    assert caught.value.requested == 1024 * 1024 * 4


CALLS = {
    "sample": lambda: tl.perlin().sample(np.zeros(300_000), np.zeros(300_000)),
    "gaussian": lambda: tl.gaussian(np.zeros((600, 600), np.float32), 2.0),
    "median": lambda: tl.median(np.zeros((600, 600), np.float32), 3),
    "resize": lambda: tl.resize_bilinear(IMG, (600, 600)),
    "mipmaps": lambda: tl.mipmaps(np.zeros((2048, 2048), np.float32)),
    "fill_polygon": lambda: tl.fill_polygon((600, 600), [(0, 0), (500, 0), (0, 500)]),
    "fill_triangles": lambda: tl.fill_triangles(
        (600, 600), [(0, 0), (500, 0), (0, 500)], [(0, 1, 2)], [1.0, 1.0, 1.0]
    ),
    "seed_fill": lambda: tl.seed_fill(np.zeros((600, 600), np.uint8), (0, 0), 1),
}


@pytest.mark.parametrize("call", CALLS.values(), ids=CALLS.keys())
def test_every_operation_checks_the_device_allocation_limit(call):
    with simulate_device(max_alloc_bytes=1 << 20), pytest.raises(tl.AllocationError):
        call()
    call()  # the same call fits the real device


@pytest.mark.parametrize("call", CALLS.values(), ids=CALLS.keys())
def test_every_operation_checks_the_device_memory(call):
    with simulate_device(global_mem_bytes=1 << 20), pytest.raises(tl.AllocationError):
        call()


def test_host_memory_is_checked_on_cpu_devices(monkeypatch):
    if not runtime().facts.host_unified_memory:
        pytest.skip("the device has its own memory")
    monkeypatch.setattr(memory, "available_host_bytes", lambda: 1 << 20)
    with pytest.raises(tl.AllocationError, match="host memory") as caught:
        tl.seed_fill(np.zeros((600, 600), np.uint8), (0, 0), 1)
    assert caught.value.limit == 1 << 20
    tl.seed_fill(np.zeros((100, 100), np.uint8), (0, 0), 1)  # 40 KB labels fit


def test_available_host_bytes_is_plausible():
    free = memory.available_host_bytes()
    assert free is None or 0 < free < 1 << 50


# --------------------------------------------------------------------------- OpenCL errors


def _failing_launch(code_name):
    def launch(self, queue, *args, **kwargs):
        # a real OpenCL error of the given kind, raised where a launch would raise it
        if code_name == "INVALID_BUFFER_SIZE":
            cl.Buffer(queue.context, cl.mem_flags.READ_WRITE, 0)
        raise cl.RuntimeError(f"clEnqueueNDRangeKernel failed: {code_name}")

    return launch


@pytest.mark.parametrize(
    ("code_name", "error"),
    [("INVALID_BUFFER_SIZE", tl.AllocationError), ("OUT_OF_ORDER", tl.DeviceError)],
)
@pytest.mark.parametrize(
    ("name", "call"),
    [
        ("Field.render", lambda: tl.perlin(seed=11).render((8, 8))),
        ("gaussian", lambda: tl.gaussian(IMG, 1.0)),
        ("fill_polygon", lambda: tl.fill_polygon((8, 8), [(0, 0), (5, 0), (0, 5)])),
    ],
)
def test_opencl_errors_become_texlib_errors_naming_the_operation(
    monkeypatch, code_name, error, name, call
):
    call()  # built and warm: the failure below is the launch's
    from texlib._runtime.launch import Kernel

    monkeypatch.setattr(Kernel, "launch", _failing_launch(code_name))
    with pytest.raises(error, match=name.replace(".", r"\.")) as caught:
        call()
    assert isinstance(caught.value.__cause__, cl.Error)


# --------------------------------------------------------------------------- determinism

_DETERMINISM = textwrap.dedent(
    """
    import hashlib, sys
    import numpy as np
    import texlib as tl
    x, y = tl.coords()
    f = tl.stack(
        tl.fbm(tl.perlin(scale=6, seed=3), octaves=5) + 0.1 * tl.voronoi(scale=7, seed=2),
        tl.value_noise(scale=9, seed=4, interp="bicubic") * x,
    )
    h = hashlib.sha256()
    for precision in ("float32", "fast", "float64"):
        h.update(f.render((64, 96), region=(0.25, 1e4, 0.75, 1e4 + 0.5),
                          precision=precision).tobytes())
    h.update(tl.gaussian(f.render((40, 40))[..., 0], 1.5).tobytes())
    sys.stdout.write(h.hexdigest())
    """
)


def test_fresh_processes_with_cold_and_warm_caches_give_the_same_bits(tmp_path):
    def run(cache):
        env = {"POCL_CACHE_DIR": str(cache), "PATH": "/usr/bin:/bin"}
        done = subprocess.run(
            [sys.executable, "-c", _DETERMINISM],
            capture_output=True,
            text=True,
            check=True,
            env=env,
            cwd=ROOT,
            timeout=300,
        )
        return done.stdout

    cold = run(tmp_path / "cache")  # an empty kernel cache
    warm = run(tmp_path / "cache")  # the cache the first process filled
    other = run(tmp_path / "other")  # another cold cache, another process
    assert cold == warm == other
    assert len(cold) == 64
