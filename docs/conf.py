"""Sphinx configuration of the aerovib documentation site (``make docs``).

Sources are MyST markdown (the pages that were already here: user guide, architecture, the
generated model reference and verification manual) and MyST notebooks executed at build time
(myst-nb: the tutorial chapters and the gallery pages, which run the shipped examples).
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE / "_ext"))

import aerovib  # noqa: E402

project = "aerovib"
author = "the aerovib developers"
copyright = "2026, the aerovib developers"
release = aerovib.__version__
version = release

extensions = [
    "myst_nb",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.intersphinx",
    "sphinx_copybutton",
    "aerovib_api",
    "aerovib_notebooks",
]

exclude_patterns = ["_build", "**.ipynb_checkpoints", "README.md"]
source_suffix = {".md": "myst-nb", ".rst": "restructuredtext"}
root_doc = "index"

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_timeout = 300

autosummary_generate = True
numpydoc_show_class_members = False
autodoc_typehints = "none"  # the numpydoc Parameters sections give the types, in words


def setup(app):
    # docs/architecture.md draws its layers as a Mermaid flowchart (GitHub renders it); the
    # site shows its text as a plain code block (no script is loaded from the network)
    from pygments.lexers.special import TextLexer

    app.add_lexer("mermaid", TextLexer)


html_theme = "pydata_sphinx_theme"
html_title = f"aerovib {release}"
html_theme_options = {"navigation_with_keys": False, "show_toc_level": 2}
intersphinx_mapping: dict[str, tuple[str, str | None]] = {}  # offline: no inventories fetched
extensions.append("aerovib_gallery")

# a change to aerovib's sources reads every page again (the notebooks and the API run on them)
from aerovib_gallery import package_digest  # noqa: E402

aerovib_sources = package_digest()
