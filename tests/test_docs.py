"""The docstring examples run and print what they claim."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import texlib

# every module of the package (the examples of re-exported names run where they are defined)
MODULES = sorted(
    ["texlib"]
    + [
        m.name
        for m in pkgutil.walk_packages(texlib.__path__, "texlib.")
        if m.name not in ("texlib.filters", "texlib.resample")  # re-exports only
    ]
)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # examples that write files write them here
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed"


@pytest.mark.slow  # renders materials and previews: run with the slow tests (CI runs both)
def test_readme_python_blocks_run_in_order(tmp_path, monkeypatch):
    """The README's tour is true: its Python blocks run, one after the other."""
    import re
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, flags=re.S)
    assert blocks
    monkeypatch.chdir(tmp_path)
    namespace = {}
    for block in blocks:
        exec(compile(block, "README.md", "exec"), namespace)
