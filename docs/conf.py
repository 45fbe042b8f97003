"""Sphinx configuration of dqdrake's documentation.

Build it from the repository's root (warnings are errors, as in CI)::

    pip install -e '.[docs]'
    sphinx-build -W -b html docs docs/_build/html
"""

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "dqdrake"
author = "the dqdrake authors"
copyright = "dqdrake authors"
try:
    from dqdrake import __version__ as release
except ImportError:  # pragma: no cover - the package is installed to build the API pages
    release = ""
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.graphviz",
    "sphinx.ext.mathjax",
    "pydrake_system",
    "definition_tables",
]

templates_path = ["_templates"]
exclude_patterns = ["_build"]
html_static_path = ["_static"]
html_theme = "alabaster"
html_theme_options = {"description": "Dual-quaternion pose estimation and control as Drake systems"}

# API reference: one page per module, generated on each build under api/generated/ (not
# committed), recursive over the dqdrake package so that it follows whatever modules exist.
# A package's page lists the names of its __all__ (its public names); a module's page holds
# the docstrings of what it defines.
autosummary_generate = True
autosummary_ignore_module_all = False
autodoc_member_order = "bysource"
add_module_names = False

# Graphs are drawn from their .dot files when the site is built (Graphviz's `dot`), as SVG.
graphviz_output_format = "svg"
