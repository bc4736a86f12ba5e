"""Sphinx configuration of texlib's documentation site (``sphinx-build -W -b html docs
docs/_build/html``)."""

from __future__ import annotations

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))
sys.path.insert(0, str(DOCS.parent))

import texlib  # noqa: E402

project = "texlib"
author = "the texlib maintainers"
release = version = texlib.__version__
extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "texlib_gallery",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_generated/gallery/*.png"]
autosummary_generate = True
autodoc_typehints = "none"  # the numpydoc sections state the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
myst_heading_anchors = 3
html_theme = "alabaster"
html_static_path: list[str] = []
html_title = f"texlib {release}"
# the pages link to files of the repository (kernels, tests, benchmarks); those are not
# documents of the site
suppress_warnings = ["myst.xref_missing"]
