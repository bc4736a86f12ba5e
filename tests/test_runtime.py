"""The runtime: per-context caches that free their context, clear_caches, thread-safe
launches; the node protocol's checks; halo renders."""

from __future__ import annotations

import gc
import sys
import threading
import time
import weakref

import numpy as np
import pyopencl as cl
import pytest
from numpy.testing import assert_array_equal

import texlib as tl
from texlib._runtime import context as rt_context
from texlib._runtime.context import runtime
from texlib._runtime.programs import build_count
from texlib.graph.codegen import Val
from texlib.graph.field import Arity, Field, Packed
from texlib.graph.grid import AxisGrid, axis_grid


def _work(ctx):
    """One of each kind of operation on ``ctx``; returns the results."""
    x, _ = tl.coords()
    field = tl.fbm(tl.perlin(scale=4, seed=1), octaves=3) + 0.1 * x
    image = field.render((24, 20), ctx=ctx)
    return [
        image,
        field.sample([0.1, 0.7], [0.3, 0.2], ctx=ctx),
        tl.gaussian(image, 1.5, ctx=ctx),
        tl.resize_bilinear(image, (11, 9), ctx=ctx),
        tl.fill_polygon((16, 16), [(1, 1), (14, 3), (7, 15)], antialias=True, ctx=ctx),
        tl.seed_fill((image > 0).astype(np.uint8), (0, 0), 2, ctx=ctx),
    ]


def test_a_dropped_context_frees_its_cache():
    device = runtime().context.devices[0]
    gc.collect()
    before = rt_context.live_caches()
    ctx = cl.Context([device])
    alive = weakref.ref(ctx)
    for got, want in zip(_work(ctx), _work(None), strict=True):
        assert_array_equal(got, want)
    assert rt_context.live_caches() == before + 1
    del ctx
    gc.collect()
    assert alive() is None
    assert rt_context.live_caches() == before


def test_a_queue_keeps_its_contexts_cache_while_it_lives():
    device = runtime().context.devices[0]
    gc.collect()
    before = rt_context.live_caches()
    queue = cl.CommandQueue(cl.Context([device]))
    want = _work(None)
    for got, expected in zip(_work(queue), want, strict=True):
        assert_array_equal(got, expected)
    builds = build_count()
    _work(queue)  # the second time everything comes from the queue's cache
    assert build_count() == builds
    assert rt_context.live_caches() == before + 1
    del queue
    gc.collect()
    assert rt_context.live_caches() == before


def test_clear_caches_drops_kernels_and_keeps_working():
    want = _work(None)
    builds = build_count()
    _work(None)
    assert build_count() == builds
    tl.clear_caches()
    assert len(runtime().cache) == 0
    for got, expected in zip(_work(None), want, strict=True):
        assert_array_equal(got, expected)
    assert build_count() > builds


def _thread_jobs(t):
    """Jobs of thread ``t``: the same kernels in every thread, with arguments of its own (a
    race on a shared kernel's arguments would give one thread another's result)."""
    x, _ = tl.coords()
    noise = tl.fbm(tl.perlin(scale=5 + t, seed=2 + t), octaves=3 + t)
    cells = tl.voronoi(scale=6, seed=4 + t, output="f2-f1")
    image = noise.render((64, 48))
    angles = np.linspace(0, 2 * np.pi, 10, endpoint=False)
    radius = (20 + 2 * t) * (1 + np.arange(10) % 2)
    star = np.c_[32 + radius * np.cos(angles), 32 + radius * np.sin(angles)]
    points = np.random.default_rng(3 + t).uniform(-2, 2, (2, 500))
    return [
        lambda: noise.render((64, 48), region=(0.1 * t, 0.0, 1.0, 1.0)),
        lambda: (cells * x).render((33, 71), region=(0.2, 0.1 * t, 0.9, 0.5 + t)),
        lambda: noise.sample(*points),
        lambda: tl.gaussian(image, 1.0 + 0.5 * t, mode="wrap"),
        lambda: tl.gaussian(noise, 1.0, shape=(32, 32), region=(0.25, 0.25, 0.75, 0.75)),
        lambda: tl.sobel(image, axis=t % 2),
        lambda: tl.median(image, 3 + 2 * (t % 2)),
        lambda: tl.resize_bilinear(image, (100 + t, 90)),
        lambda: tl.mipmaps(image)[-2],
        lambda: tl.fill_polygon((64, 64), star, value=t + 1.0),
        lambda: tl.fill_polygon((64, 64), star, antialias=True),
        lambda: tl.seed_fill((image > 0).astype(np.uint8), (5 + t, 5), 9),
    ]


def test_four_threads_at_once_give_the_serial_bits():
    jobs = [_thread_jobs(t) for t in range(4)]
    want = [[job() for job in own] for own in jobs]
    errors, mismatches, runs = [], [], [0] * 4
    stop = time.monotonic() + 3.0

    def worker(t):
        k = 0
        try:
            while time.monotonic() < stop:
                j = k % len(jobs[t])
                if not np.array_equal(jobs[t][j](), want[t][j], equal_nan=True):
                    mismatches.append((t, j))
                k += 1
            runs[t] = k
        except Exception as err:  # reported below
            errors.append(err)

    threads = [threading.Thread(target=worker, args=(t,)) for t in range(4)]
    switch = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)  # interleave the threads as finely as Python allows
    try:
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
    finally:
        sys.setswitchinterval(switch)
    assert not errors, errors
    assert not mismatches, sorted(set(mismatches))
    assert min(runs) >= len(jobs[0]), runs  # every thread really ran every job


def test_threads_building_the_same_new_program_build_it_once():
    seed = int(time.time_ns() % 1_000_000)
    src = f"__kernel void k{seed}(__global float *o) {{ o[0] = {seed}.0f; }}"
    rt = runtime()
    builds = build_count()
    got = []
    barrier = threading.Barrier(4)

    def build():
        barrier.wait()
        got.append(rt.program(src, (), origin="<test>", scalar_types={}))

    threads = [threading.Thread(target=build) for _ in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(got) == 4 and all(g is got[0] for g in got)
    assert build_count() == builds + 1


# ---- the node protocol ---------------------------------------------------------------------


class _Offset(Field):
    """A node adding its number to its input: a correct one, or broken on purpose."""

    def __init__(self, a, value, *, packs=None, uses=None):
        self.inputs = (a,)
        self.value, self.packs, self.uses = value, packs, uses

    def key(self):
        return ("test-offset", self.packs, self.uses)

    def arity(self):
        return Arity(reals=1)

    def pack(self):
        return Packed(reals=(self.value,) * (self.packs or 1))

    def emit(self, em, inputs, refs):
        (a,) = inputs
        ref = self.uses or refs.reals[0]
        value = f"{em.as_real(a.kind, a.exprs[0])} + (real_t){ref}"
        return Val("real", (em.declare("real", value),))


def test_a_correct_custom_node_fuses_with_the_rest():
    x, _ = tl.coords()
    field = _Offset(x * 2, 0.25) + _Offset(x, -1.0)
    got = field.render((1, 8))
    want = 3 * (np.arange(8) + 0.5) / 8 - 0.75
    np.testing.assert_allclose(got[0], want, rtol=0, atol=1e-6)


def test_a_node_that_packs_other_than_it_declares_fails_loudly():
    x, _ = tl.coords()
    with pytest.raises(tl.GraphError, match=r"packed 2 reals but declared 1"):
        (_Offset(x, 0.5, packs=2) + 1).render((4, 4))


def test_a_node_that_uses_another_nodes_argument_fails_loudly():
    x, _ = tl.coords()
    with pytest.raises(tl.GraphError, match=r"uses P\[0\], which is not one of its own"):
        (x * 3 + _Offset(x, 0.5, uses="P[0]")).render((4, 4))


# ---- halo renders ----------------------------------------------------------------------------

HALO_FIELDS = {
    "fbm": tl.fbm(tl.perlin(scale=6, seed=3), octaves=4),
    "voronoi rgb": tl.stack(tl.voronoi(scale=5, output="position"), tl.value_noise(scale=3)),
    "tileable": tl.perlin(scale=4, seed=2, tileable=True) * tl.coords()[1],
}


@pytest.mark.parametrize("name", HALO_FIELDS)
@pytest.mark.parametrize("precision", ["float32", "fast", "float64"])
@pytest.mark.parametrize("halo", [1, 5])
def test_a_halo_render_is_the_grown_region_of_the_whole_render(name, precision, halo):
    field = HALO_FIELDS[name]
    # a grid whose regions share its bits: a simple pitch (3/80, 1/32), origin on multiples of it
    whole = field.render((96, 80), region=(-1.5, -0.75, 1.5, 2.25), precision=precision)
    # rows 32..63, cols 20..59 of the whole grid
    region = (-1.5 + 20 * 3 / 80, -0.75 + 32 / 32, -1.5 + 60 * 3 / 80, -0.75 + 64 / 32)
    got = field.render((32, 40), region=region, halo=halo, precision=precision)
    assert got.shape[:2] == (32 + 2 * halo, 40 + 2 * halo)
    assert_array_equal(got, whole[32 - halo : 64 + halo, 20 - halo : 60 + halo])


def test_a_halo_render_on_an_off_grid_region_and_into_out():
    field = tl.perlin(scale=7, seed=5)
    region = (0.1234, 0.4321, 0.7, 0.9)  # not on any simple pitch
    plain = field.render((20, 30), region=region)
    out = np.empty((26, 36), np.float32)
    assert field.render((20, 30), region=region, halo=3, out=out) is out
    assert_array_equal(out[3:-3, 3:-3], plain)
    # the halo continues the same pixel grid: its pixels are the field at those centres
    gx, gy = axis_grid(region[0], region[2], 30), axis_grid(region[1], region[3], 20)
    xs = AxisGrid(gx.origin, gx.offset - 3, gx.pitch).positions(36)
    ys = AxisGrid(gy.origin, gy.offset - 3, gy.pitch).positions(26)
    X, Y = np.meshgrid(xs, ys)
    assert_array_equal(field.sample(X, Y), out)


def test_halo_arguments_are_checked():
    field = tl.perlin()
    for bad in (-1, 2**16 + 1):
        with pytest.raises(ValueError, match="halo"):
            field.render((4, 4), halo=bad)
    with pytest.raises(TypeError, match="halo"):
        field.render((4, 4), halo=1.5)
    with pytest.raises(ValueError, match=r"shape \(10, 10\)"):
        field.render((4, 4), halo=3, out=np.empty((4, 4), np.float32))


# ---- precompile ------------------------------------------------------------------------------


@pytest.mark.parametrize("jobs", [1, 2])
def test_precompile_builds_each_structure_once_and_renders_then_build_nothing(jobs):
    x, y = tl.coords()
    fields = [tl.fbm(tl.perlin(scale=3, seed=s), octaves=3) + s for s in range(3)] + [
        tl.voronoi(scale=4, output="f2-f1") * (1 + x),
        tl.ridged(tl.value_noise(scale=3, at=(x, y, 0.25)), octaves=2),
    ]  # three structures
    want = [field.render((16, 24)) for field in fields]
    ctx = cl.Context(runtime().context.devices)  # a context with nothing built yet
    seen = []
    assert tl.precompile(fields, jobs=jobs, ctx=ctx, progress=lambda *a: seen.append(a)) == 3
    assert seen == [(1, 3), (2, 3), (3, 3)]
    builds = build_count()
    for field, expected in zip(fields, want, strict=True):
        assert_array_equal(field.render((16, 24), ctx=ctx), expected)
    assert build_count() == builds
    assert tl.precompile(fields, ctx=ctx) == 0


def test_precompile_checks_its_arguments():
    with pytest.raises(TypeError, match=r"fields\[1\]"):
        tl.precompile([tl.perlin(), 3.0])
    with pytest.raises(ValueError, match="jobs"):
        tl.precompile([tl.perlin()], jobs=0)
