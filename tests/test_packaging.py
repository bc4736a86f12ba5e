"""The built wheel carries the kernels and gallery and renders from a fresh venv."""

from __future__ import annotations

import os
import site
import subprocess
import sys
import sysconfig
import venv
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_wheel_installs_into_a_fresh_venv_and_renders(tmp_path):
    wheels = tmp_path / "wheels"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "build",
            "--wheel",
            "--no-isolation",
            "--outdir",
            str(wheels),
            str(REPO),
        ],
        check=True,
        capture_output=True,
        text=True,
    )
    wheel = next(wheels.glob("texlib-*.whl"))
    import zipfile

    names = zipfile.ZipFile(wheel).namelist()
    assert "texlib/kernels/noise/gradient.cl" in names
    assert "texlib/kernels/field/entry.cl" in names
    assert any(n.startswith("texlib/gallery/") and n.endswith("12_marble.py") for n in names)

    env_dir = tmp_path / "env"
    venv.create(env_dir, with_pip=False)
    python = env_dir / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
    purelib = subprocess.run(
        [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    # the fresh venv sees this environment's dependencies (numpy, pyopencl, PoCL, OIIO) but
    # not its texlib: a .pth adds the site dirs without processing their .pth files
    deps = [p for p in {*site.getsitepackages(), sysconfig.get_paths()["purelib"]}]
    Path(purelib, "texlib_test_deps.pth").write_text("\n".join(deps) + "\n")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--no-deps",
            "--no-index",
            "--target",
            purelib,
            str(wheel),
        ],
        check=True,
        capture_output=True,
        text=True,
    )
    code = (
        "import texlib, numpy as np; from pathlib import Path\n"
        "p = Path(texlib.__file__).resolve()\n"
        "assert 'site-packages' in str(p) or 'env' in str(p), p\n"
        "from texlib._runtime.programs import kernels_dir; print(kernels_dir())\n"
        "img = texlib.marble(seed=7).render((64, 64))\n"
        "assert img.shape == (64, 64) and 0 <= img.min() and img.max() <= 1\n"
        "from texlib.gallery import gallery_dir; print(gallery_dir())\n"
        "print(texlib.__file__)\n"
    )
    run = subprocess.run(
        [str(python), "-c", code],
        check=True,
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"},
    )
    kernels, gallery, module = run.stdout.split()
    assert Path(module).is_relative_to(Path(purelib))
    assert Path(kernels).is_relative_to(Path(purelib))
    assert Path(gallery).is_relative_to(Path(purelib))
