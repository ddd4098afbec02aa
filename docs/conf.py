"""Sphinx configuration of the tenseg documentation site (``make docs``).

The pages are the Markdown files of this folder (MyST); the API reference
pages under ``reference/`` are written by ``docs/make_api.py`` and filled by
autodoc from the numpydoc docstrings.  The build runs with ``-W``: a warning
is an error, so a broken link, a missing page or a malformed docstring stops it.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path
from typing import Any

# the package is installed editable in .venv; the path makes a plain checkout build too
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

import tenseg

project = "tenseg"
author = "the tenseg authors"
copyright = "tenseg authors"
version = release = getattr(tenseg, "__version__", "")

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
]

source_suffix = {".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "build", "gallery/**.py", "**/__pycache__", ".DS_Store"]

# MyST: $...$ and $$...$$ maths, amsmath environments; anchors for ## headings so that
# links such as cli.md#tenseg-design resolve
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3

# numpydoc docstrings.  Attributes become :ivar: fields, so that a dataclass field listed
# under "Attributes" is not described a second time by :members:.
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_ivar = True
napoleon_use_rtype = False

autodoc_default_options = {"members": False}
autodoc_typehints = "signature"
autodoc_member_order = "bysource"
# signatures as written in the source (the annotations are strings: "from __future__")
autodoc_preserve_defaults = True

html_theme = "alabaster"
html_title = "tenseg"
html_theme_options = {
    "description": "Tensegrity systems after Skelton and de Oliveira (2009)",
    "fixed_sidebar": True,
    "page_width": "1180px",
    "sidebar_width": "240px",
}
html_sidebars = {"**": ["about.html", "navigation.html", "relations.html", "searchbox.html"]}
html_static_path: list[str] = []


# Two numpydoc habits that napoleon reads differently from numpydoc (and ``help()``):
# - the result classes end their "Attributes" section with a paragraph about
#   ``.plot()``; napoleon keeps every line up to the next section header in the section
#   and would make the paragraph's lines attributes.  A paragraph that starts, after a
#   blank line, with something that is not a field name ("name : type") gets a "Notes"
#   header, so it stays a paragraph;
# - "C_s1, C_s2 : csr_matrix" under "Attributes" would become one variable called
#   "C_s1, C_s2"; it is split into one entry per name, each with the description.
_FIELD_SECTIONS = {"attributes", "parameters", "other parameters"}
_FIELD = re.compile(r"^\*{0,2}[A-Za-z_][\w.]*(\s*,\s*\*{0,2}[A-Za-z_][\w.]*)*(\s+:.*)?$")
_RULE = re.compile(r"-{3,}")


def _description_end(lines: list[str], j: int) -> int:
    """Index after the indented description starting at ``j`` (blank lines inside it too)."""
    while j < len(lines) and (lines[j][:1].isspace() or (
            not lines[j] and j + 1 < len(lines) and lines[j + 1][:1].isspace())):
        j += 1
    return j


def _sections_as_numpydoc(app: Any, what: str, name: str, obj: Any, options: Any,
                          lines: list[str]) -> None:
    out: list[str] = []
    section = None
    i = 0
    while i < len(lines):
        line = lines[i]
        if i + 1 < len(lines) and _RULE.fullmatch(lines[i + 1].strip()):
            section = line.strip().lower()
        elif (section in _FIELD_SECTIONS and line and not line[0].isspace()
              and not _RULE.fullmatch(line)):
            if i > 0 and not lines[i - 1].strip() and not _FIELD.match(line):
                out += ["Notes", "-----"]
                section = "notes"
            elif section == "attributes" and _FIELD.match(line):
                names, sep, kind = line.partition(" : ")
                if "," in names:
                    j = _description_end(lines, i + 1)
                    for one in names.split(","):
                        out += [f"{one.strip()}{sep}{kind}", *lines[i + 1:j]]
                    i = j
                    continue
        out.append(line)
        i += 1
    lines[:] = out


def _signature_as_python(app: Any, what: str, name: str, obj: Any, options: Any,
                         signature: str | None, return_annotation: str | None
                         ) -> tuple[str | None, str | None]:
    # a dataclass field with a default_factory shows "= <factory>", which is not Python:
    # Sphinx would then print the whole signature as plain text
    if signature and "<factory>" in signature:
        signature = signature.replace("<factory>", "...")
    return signature, return_annotation


def setup(app: Any) -> dict[str, Any]:
    # before napoleon (priority 500), which turns the sections into fields
    app.connect("autodoc-process-docstring", _sections_as_numpydoc, priority=400)
    app.connect("autodoc-process-signature", _signature_as_python)
    return {"parallel_read_safe": True}
