"""Sphinx configuration of the freightdyn documentation (``sphinx-build -W -b html docs docs/_build``).

The API reference is built by autodoc from the installed package's docstrings (Google/numpy
sections read by ``sphinx.ext.napoleon``); Markdown pages (this guide, the validation notes) by
MyST. Install with ``pip install -e ".[docs]"``.
"""

from __future__ import annotations

import freightdyn

project = "freightdyn"
author = "The freightdyn developers"
copyright = "the freightdyn developers, MIT licence"  # noqa: A001
release = freightdyn.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store"]

myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3
# The validation notes link to source files of the repository (crates/..., tests/...): those are
# not documents of this site, so MyST leaves them as plain links.
suppress_warnings = ["myst.xref_missing"]

napoleon_google_docstring = True
napoleon_numpy_docstring = True
napoleon_use_ivar = True
napoleon_use_rtype = False

autodoc_member_order = "bysource"
autodoc_typehints = "description"
autodoc_default_options = {"members": True, "show-inheritance": False}
autodoc_preserve_defaults = True

html_theme = "alabaster"
html_static_path: list[str] = []
html_title = f"freightdyn {release}"
