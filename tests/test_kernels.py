"""Kernel loader, build errors, device choice."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pyopencl as cl
import pytest

import texlib as tl
from texlib._runtime import device as _device
from texlib._runtime import programs as _kernels
from texlib._runtime.context import runtime
from texlib._runtime.device import simulate_device
from texlib.errors import DeviceError, KernelBuildError


def test_includes_are_inlined_once_with_line_markers():
    source = _kernels.load_source("noise/gradient.cl")
    assert "#include" not in source
    # common/types.cl is included by hash.cl, interp.cl and lattice.cl but appears once
    assert source.count('#line 1 "common/types.cl"') == 1
    assert source.count("typedef TL_V(float) floatv;") == 1
    assert '#line 1 "noise/gradient.cl"' in source
    # after an inlined include, the marker returns to the including file's next line
    lines = (_kernels.kernels_dir() / "noise/gradient.cl").read_text().splitlines()
    first_include = next(i for i, line in enumerate(lines) if line.startswith("#include"))
    assert f'#line {first_include + 2} "noise/gradient.cl"' in source


def test_missing_include_names_the_file():
    with pytest.raises(tl.TexlibError, match=r"nope/missing\.cl"):
        _kernels.inline_includes('#include "nope/missing.cl"\n', "<test>")


def test_build_error_carries_origin_options_device_and_log():
    ctx = _device.default_context()
    bad = "__kernel void broken(__global float *out) { out[0] = undefined_name; }"
    with pytest.raises(KernelBuildError) as info:
        _kernels.build_program(ctx, bad, ("-cl-mad-enable",), origin="raster/broken.cl")
    err = info.value
    assert err.origin == "raster/broken.cl"
    assert err.options == (*_kernels.BUILD_OPTIONS, "-cl-mad-enable")
    assert err.device == ctx.devices[0].name.strip()
    assert "undefined_name" in err.log
    assert os.path.exists(err.source_path)
    with open(err.source_path) as saved:
        assert saved.read() == bad
    message = str(err)
    assert "raster/broken.cl" in message and "-cl-mad-enable" in message
    assert "undefined_name" in message


def test_programs_are_memoised_per_context():
    ctx = _device.default_context()
    src = "__kernel void ok(__global float *out) { out[0] = 1.0f; }"
    types = {}
    first = runtime(ctx).program(src, (), origin="<test>", scalar_types=types)
    count = _kernels.build_count()
    assert runtime(ctx).program(src, (), origin="<test>", scalar_types=types) is first
    assert _kernels.build_count() == count
    other = cl.Context(ctx.devices)
    assert runtime(other).program(src, (), origin="<test>", scalar_types=types) is not first
    assert _kernels.build_count() == count + 1


def test_kernel_arguments_are_bound_by_name_with_their_declared_types():
    rt = runtime()
    src = "__kernel void axpb(__global float *o, const float a, const int b) {o[0] = a + b;}"
    kernel = rt.program(src, (), origin="<test>", scalar_types={})["axpb"]
    assert [(p.name, p.kind) for p in kernel.params] == [
        ("o", "buffer"),
        ("a", "scalar"),
        ("b", "scalar"),
    ]
    out = np.zeros(1, np.float32)
    buf = cl.Buffer(rt.context, cl.mem_flags.WRITE_ONLY, out.nbytes)

    def run(**scalars):
        kernel.launch(rt.queue, (1,), o=buf, **scalars)
        cl.enqueue_copy(rt.queue, out, buf)
        return float(out[0])

    assert run(a=np.float32(1.5), b=np.int32(2)) == 3.5
    assert run(b=7, a=-1.0) == 6.0  # plain numbers, any order: converted by the declared types
    with pytest.raises(TypeError, match="missing b"):
        run(a=1.0)
    with pytest.raises(TypeError, match="unknown c"):
        run(a=1.0, b=2, c=3)
    with pytest.raises(TypeError, match="o must be a buffer"):
        kernel.launch(rt.queue, (1,), o=out, a=1.0, b=2)
    with pytest.raises(ValueError, match="b="):
        run(a=1.0, b=2**40)


def test_render_on_an_explicit_context_and_queue():
    ctx = cl.Context(_device.default_context().devices)
    queue = cl.CommandQueue(ctx)
    field = tl.perlin(scale=3, seed=2)
    want = field.render((8, 8))
    assert (field.render((8, 8), ctx=ctx) == want).all()
    assert (field.render((8, 8), ctx=queue) == want).all()


def _run(code, **env):
    full = {key: v for key, v in os.environ.items() if key != "PYOPENCL_CTX"} | env
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=full, check=False
    )


def test_texlib_device_selects_by_index_and_name():
    code = "import texlib._runtime.device as d; print(d.default_context().devices[0].name)"
    name = _device.default_context().devices[0].name
    p, d = next((p, d) for p, d, _, dn in _device.list_devices() if dn == name)
    assert _run(code, TEXLIB_DEVICE=f"{p}:{d}").stdout.strip() == name
    assert _run(code, TEXLIB_DEVICE="pthread").stdout.strip() == name


def test_unknown_device_is_a_device_error_listing_platforms_and_the_fix():
    code = (
        "import texlib as tl\n"
        "try:\n    tl.perlin().render((2, 2))\n"
        "except tl.DeviceError as e:\n    print('DeviceError:', e)\n"
    )
    out = _run(code, TEXLIB_DEVICE="no-such-device").stdout
    assert "DeviceError" in out
    assert "no-such-device" in out
    assert "Portable Computing Language" in out  # the platforms found
    assert "pocl-binary-distribution" in out  # how to fix it


def test_no_platform_is_a_device_error(monkeypatch):
    def no_platforms():
        raise cl.LogicError("clGetPlatformIDs failed: PLATFORM_NOT_FOUND_KHR")

    monkeypatch.setattr(cl, "get_platforms", no_platforms)
    with pytest.raises(DeviceError, match="No OpenCL platform was found"):
        _device._pick_device()


def test_device_facts_of_the_default_device():
    facts = runtime().facts
    assert facts.vector_width in (1, 2, 4, 8, 16)
    assert isinstance(facts.fp64, bool)
    assert facts.name


def test_float_coordinate_fallback_without_fp64():
    # a device without fp64 carries coordinates in float: still correct near the origin
    from reference import noise as ref

    with simulate_device(fp64=False):
        got = tl.fbm(tl.perlin(scale=8, seed=3), octaves=4).render((32, 32))
        want = ref.render_fractal(
            "fbm", "perlin", (32, 32), scale=8.0, seed=3, octaves=4, lacunarity=2.0, gain=0.5
        )
        assert abs(got - want).max() < 2e-5
        # positions beyond the split limit clamp to the same cells as with double coordinates
        xs = np.array([2.0**51, -(2.0**51), 2.0**70, -(2.0**70), np.inf, -np.inf])
        ys = np.full_like(xs, 3.0)
        white = tl.white_noise(scale=1, seed=2)
        np.testing.assert_array_equal(
            white.sample(xs, ys), ref.white2(xs, ys, 2).astype(np.float32)
        )
        assert "#define TL_COORD_DOUBLE 0" in tl.show_source(tl.perlin())
        with pytest.raises(ValueError, match="fp64"):
            tl.perlin().render((4, 4), precision="float64")


def test_pyopencl_ctx_is_honoured_first():
    code = "import texlib._runtime.device as d; print(d.default_context().devices[0].name)"
    name = _device.default_context().devices[0].name
    out = _run(code, PYOPENCL_CTX="0:0", TEXLIB_DEVICE="no-such-device")
    assert out.stdout.strip() == name, out.stderr
    bad = _run(
        "import texlib as tl\ntry:\n    tl.perlin().render((2, 2))\n"
        "except tl.DeviceError as e:\n    print('DeviceError:', e)\n",
        PYOPENCL_CTX="7:7",
    )
    assert "DeviceError" in bad.stdout and "PYOPENCL_CTX" in bad.stdout


#: What a GPU gets besides narrow vectors: no zero-copy outputs, groups the driver chooses.
GPU_LAYOUT = {"host_unified_memory": False, "grid_local_size": None, "points_local_size": None}


@pytest.mark.parametrize("width", [1, 4, 8])
def test_gpu_style_code_paths(width):
    from reference import noise as ref

    shape = (19, 37)  # odd sizes exercise the tails
    rgb = tl.stack(tl.voronoi(scale=5, output="cell_value"), tl.value_noise(scale=4), 0.5)
    rgb_want = rgb.render(shape)
    with simulate_device(vector_width=width, vector_width_double=min(width, 4), **GPU_LAYOUT):
        got = tl.fbm(tl.perlin(scale=6, seed=2), octaves=3).render(shape)
        want = ref.render_fractal(
            "fbm", "perlin", shape, scale=6.0, seed=2, octaves=3, lacunarity=2.0, gain=0.5
        )
        assert abs(got - want).max() < 1e-6
        assert abs(rgb.render(shape) - rgb_want).max() < 1e-6  # the same as the PoCL layout
        xs = np.linspace(-3, 3, 29)
        perlin = tl.perlin(scale=2, seed=4)
        assert abs(perlin.sample(xs, xs) - ref.perlin2(2 * xs, 2 * xs, 4)).max() < 1e-6
        f64 = tl.perlin(scale=6, seed=2).render(shape, precision="float64", dtype=np.float64)
        assert abs(f64 - ref.render_perlin(shape, scale=6.0, seed=2)).max() < 1e-12


def test_simulated_devices_refuse_unknown_facts():
    with pytest.raises(TypeError, match="warp_size"), simulate_device(warp_size=32):
        pass


@pytest.mark.parametrize(
    ("version", "cpu"),
    [
        ("OpenCL 3.0 PoCL HSTR: pthread-x86_64-pc-linux-gnu-skylake-avx512", "skylake-avx512"),
        ("OpenCL 3.0 PoCL HSTR: pthread-x86_64-unknown-linux-gnu-znver3", "znver3"),
        ("OpenCL 3.0 PoCL HSTR: pthread-x86_64-unknown-linux-gnu-generic", "generic"),
        ("OpenCL 3.0 PoCL HSTR: pthread-x86_64-apple-darwin19.6.0-haswell", "haswell"),
        ("OpenCL 3.0 PoCL HSTR: pthread-aarch64-unknown-linux-gnu-cortex-a72", "cortex-a72"),
        ("OpenCL 3.0 CUDA", None),
        ("OpenCL 3.0 PoCL HSTR: pthread-x86_64", None),
    ],
)
def test_pocl_target_cpu_is_read_off_the_version_string(version, cpu):
    assert _device.pocl_target_cpu(version) == cpu


class _FakeDevice:
    def __init__(self, name, version):
        self.name, self.version = name, version


class _FakePlatform:
    def __init__(self, name, devices):
        self.name, self._devices = name, devices
        for device in devices:
            device.platform = self

    def get_devices(self):
        return self._devices


def test_the_pocl_that_knows_the_cpu_is_picked_over_one_that_targets_generic(monkeypatch):
    generic = _FakeDevice("pthread-AMD EPYC", "PoCL HSTR: pthread-x86_64-unknown-linux-gnu-generic")
    known = _FakeDevice("pthread-EPYC", "PoCL HSTR: pthread-x86_64-pc-linux-gnu-skylake-avx512")
    other = _FakeDevice("gpu", "OpenCL 3.0 CUDA")
    pocl = _device._POCL_NAME
    for order in ([generic, known], [known, generic]):
        platforms = [_FakePlatform("NVIDIA CUDA", [other])]
        platforms += [_FakePlatform(pocl, [d]) for d in order]
        monkeypatch.setattr(cl, "get_platforms", lambda platforms=platforms: platforms)
        monkeypatch.delenv("TEXLIB_DEVICE", raising=False)
        assert _device._pick_device() is known
    # a name that matches both PoCLs ("pthread") picks the one that can compile
    platforms = [_FakePlatform(pocl, [generic]), _FakePlatform(pocl, [known])]
    monkeypatch.setattr(cl, "get_platforms", lambda: platforms)
    monkeypatch.setenv("TEXLIB_DEVICE", "pthread")
    assert _device._pick_device() is known
    monkeypatch.setenv("TEXLIB_DEVICE", "0:0")  # an index is taken as it is
    assert _device._pick_device() is generic
    monkeypatch.delenv("TEXLIB_DEVICE")
    # the only PoCL is still picked (its first build explains the failure), not another device
    platforms = [_FakePlatform("NVIDIA CUDA", [other]), _FakePlatform(pocl, [generic])]
    monkeypatch.setattr(cl, "get_platforms", lambda: platforms)
    assert _device._pick_device() is generic
    assert not _device.pocl_can_compile(generic.version)
    assert "pocl-opencl-icd" in _device.UNKNOWN_CPU_HINT
