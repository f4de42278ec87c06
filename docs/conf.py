"""Sphinx configuration of the afsmc_pin documentation (Sphinx + MyST, ``docs/developer/docs.md``).

Built with warnings as errors by ``tests/test_docs_build.py``::

    sphinx-build -W --keep-going -b html docs build/docs

Nothing here runs an experiment or a notebook: the API reference is generated from the
docstrings (autosummary, ``:recursive:`` over the package, so a moved module regenerates its
page) and the configuration reference from the pydantic schema (``_ext/config_reference.py``).
"""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS.parent))
sys.path.insert(0, str(DOCS / "_ext"))

# Stubs of the API reference are generated at every build: stale ones of a moved module
# would be orphan pages (a warning, so an error here).
shutil.rmtree(DOCS / "api" / "generated", ignore_errors=True)

project = "afsmc_pin"
author = "the afsmc_pin developers"
copyright = "2026, the afsmc_pin developers"  # noqa: A001

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "config_reference",
    "house_docstrings",
    "navigation_once",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "Thumbs.db", ".DS_Store", "api/generated/*.rst.orig"]
templates_path = ["_templates"]

myst_enable_extensions = ["dollarmath", "amsmath", "deflist", "colon_fence"]
myst_heading_anchors = 3

# Objects are not toc entries: the navigation of ~170 API pages would dominate the build.
toc_object_entries = False
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {
    "members": True,
    "undoc-members": False,
    "show-inheritance": True,
    "ignore-module-all": True,
}
autodoc_typehints = "signature"
autodoc_typehints_format = "short"
autodoc_member_order = "bysource"
autodoc_class_signature = "separated"
napoleon_numpy_docstring = True
napoleon_google_docstring = False
napoleon_use_rtype = False
# Attributes as a field list like Parameters: no attribute entries that would duplicate the
# fields autodoc finds, no cross-reference attempted on a field's name.
napoleon_custom_sections = [("Attributes", "params_style")]

# "more than one target found" for a name in a signature (``type``, a field called ``q``):
# the API pages resolve annotations by fuzzy search, and many sections share field names.
# Hand-written pages give full paths (``house_docstrings`` fails the build on a miss).
suppress_warnings = ["ref.python"]

html_theme = "furo"
html_title = "afsmc_pin"
html_static_path: list[str] = []
