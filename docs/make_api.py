"""Write the API reference: docs/api.md and the autodoc pages docs/reference/*.md.

Run from the repository root: ``.venv/bin/python docs/make_api.py``.
``tests/test_docs.py`` checks that the pages are up to date and that they cover
every public name of the modules below.

``docs/api.md`` is the one-page summary (a signature and a line per name, readable
without Sphinx).  ``docs/reference/<module>.md`` holds the full docstrings: autodoc
fills them when ``make docs`` builds the site.  Every object is documented once,
under ``tenseg`` when the package exports it (``tenseg.self_stress``, not
``tenseg.statics.self_stress``), otherwise under its own package or module of
``MODULES`` (``tenseg.design.tbar.tbar_design``); the closed forms of
``tenseg.formulas`` under the design family module that exports them
(``tenseg.design.tbar.tbar_unit_forces``, which ``tenseg.topologies`` re-exports
too).  Each page groups its objects by the module that defines them, whose
docstring (the "module notes" that the function docstrings point to) comes
first.
"""

from __future__ import annotations

import importlib
import inspect
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Any

#: The design family modules: each has a page of its own (its design, its check and the
#: closed forms of tenseg.formulas it exports).
DESIGN_FAMILIES = ["tenseg.design.tbar", "tenseg.design.dbar", "tenseg.design.selfsimilar",
                   "tenseg.design.prism", "tenseg.design.column", "tenseg.design.plate",
                   "tenseg.design.clothesline", "tenseg.design.michell"]

MODULES = ["tenseg", "tenseg.structure", "tenseg.resolved", "tenseg.topology", "tenseg.supports",
           "tenseg.sections", "tenseg.elastic", "tenseg.members", "tenseg.member_model",
           "tenseg.resources", "tenseg.materials",
           "tenseg.kernels", "tenseg.transforms", "tenseg.statics", "tenseg.topologies",
           "tenseg.design", *DESIGN_FAMILIES, "tenseg.dynamics", "tenseg.control",
           "tenseg.formfind", "tenseg.io", "tenseg.results",
           "tenseg.validation", "tenseg.geometry", "tenseg.plot", "tenseg.view",
           "tenseg.export", "tenseg.report", "tenseg.errors"]

#: Modules of the package left out of the reference, and where they are described.
NOT_IN_REFERENCE = {"tenseg.cli": "the command line, docs/cli.md",
                    "tenseg.formulas": "the closed forms, documented under the design family "
                                       "modules that export them (tenseg.design.tbar, ...)"}

DOCS = Path(__file__).resolve().parent
REFERENCE = DOCS / "reference"


@dataclass(frozen=True)
class Entry:
    """One public name: where it is documented and where it is defined."""

    module: str        # the public module it is documented under
    name: str
    obj: Any
    home: str          # the module that defines it (whose docstring are the notes)

    @property
    def qualname(self) -> str:
        return f"{self.module}.{self.name}"

    @property
    def kind(self) -> str:
        if inspect.isclass(self.obj):
            return "exception" if issubclass(self.obj, BaseException) else "class"
        return "function" if callable(self.obj) else "data"


def _public(module: ModuleType) -> list[str]:
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n in vars(module) if not n.startswith("_")]
    return sorted(n for n in names if not inspect.ismodule(getattr(module, n)))


_ROLE = re.compile(r":(?:py:)?(?:func|class|mod|meth|attr|data|exc|obj):`~?([^`]+)`")


def _summary(obj: Any) -> str:
    """The first paragraph of a docstring, its reST written as Markdown for api.md."""
    doc = inspect.getdoc(obj) or ""
    text = doc.strip().split("\n\n")[0].replace("\n", " ")
    text = re.sub(r":math:`([^`]+)`", r"$\1$", text)
    text = _ROLE.sub(r"`\1`", text)
    return re.sub(r"``([^`]+)``", r"`\1`", text)


def _data_home(module: ModuleType, name: str, obj: Any) -> tuple[str, str]:
    """The module whose ``#:`` comment documents a constant, and that comment."""
    from sphinx.pycode import ModuleAnalyzer

    defining = sorted(m for m, mod in sys.modules.items()
                      if m.startswith("tenseg.") and mod is not None
                      and vars(mod).get(name) is obj)
    candidates = [module.__name__, *defining]
    for modname in candidates:
        try:
            docs = ModuleAnalyzer.for_module(modname).find_attr_docs()
        except Exception:  # a module without source (never in a checkout)
            continue
        if ("", name) in docs:
            return modname, " ".join(docs[("", name)]).strip()
    return module.__name__, ""


#: Packages whose objects are documented under another that exports them: the closed forms
#: of tenseg.formulas under the design family module that exports them
#: (tenseg.design.tbar), or else under tenseg.design itself (optimal_complexity).
DOCUMENTED_UNDER = {"tenseg.formulas": "tenseg.design"}


def _owner(exporters: list[str], home: str) -> str:
    """The page of an object: ``tenseg`` for the main names, else its own package."""
    if "tenseg" in exporters:
        return "tenseg"
    for package, page in DOCUMENTED_UNDER.items():
        pages = [m for m in exporters if m == page or m.startswith(page + ".")]
        if (home == package or home.startswith(package + ".")) and pages:
            # a family module before the package, then in the order of MODULES
            return min(pages, key=lambda m: (m == page, MODULES.index(m)))
    own = [m for m in exporters if home == m or home.startswith(m + ".")]
    return max(own, key=len) if own else exporters[0]


def entries() -> list[Entry]:
    """Every public name of ``MODULES``, each once, in the order of the pages."""
    exporters: dict[object, list[str]] = {}
    found: dict[object, tuple[str, Any, str]] = {}
    for modname in MODULES:
        module = importlib.import_module(modname)
        for name in _public(module):
            obj = getattr(module, name)
            # a constant is keyed by its name too: two names may share one small value
            key = id(obj) if callable(obj) else (name, id(obj))
            exporters.setdefault(key, []).append(modname)
            if key not in found:
                home = (getattr(obj, "__module__", None) or modname if callable(obj)
                        else _data_home(module, name, obj)[0])
                found[key] = (name, obj, home)
    out = [Entry(_owner(exporters[key], home), name, obj, home)
           for key, (name, obj, home) in found.items()]
    order = {m: i for i, m in enumerate(MODULES)}
    return sorted(out, key=lambda e: (order[e.module], e.name))


def _signature(obj: Any) -> str:
    if inspect.isclass(obj):
        return ""  # classes are listed by name: their fields are in their docstrings
    try:
        return str(inspect.signature(obj))
    except (TypeError, ValueError):
        return ""


def _value(obj: Any) -> str | None:
    """A short repr of a constant, or None where it would not fit a line."""
    text = repr(obj)
    return text if len(text) <= 60 else None


def render() -> str:
    """The text of docs/api.md."""
    out = ["# API reference", "",
           "Generated by `docs/make_api.py` from the docstrings.  Read a docstring",
           "(`help(tenseg.self_stress)`) for the maths, the book's equations and every",
           "parameter; the module pages linked below hold every docstring in full.", ""]
    by_module: dict[str, list[Entry]] = {}
    for e in entries():
        by_module.setdefault(e.module, []).append(e)
    for modname, group in by_module.items():
        module = importlib.import_module(modname)
        out += [f"## `{modname}`", "", _summary(module), "",
                f"Full docstrings: [{modname}](reference/{modname}.md).", ""]
        for e in group:
            if e.kind == "data":
                doc = _data_home(module, e.name, e.obj)[1]
                value = _value(e.obj)
                head = f"= `{value}`" if value else f"(`{type(e.obj).__name__}`)"
                out.append(f"- **`{e.name}`** {head}" + (f": {doc}" if doc else ""))
            else:
                kind = "class " if inspect.isclass(e.obj) else ""
                out.append(f"- **{kind}`{e.name}{_signature(e.obj)}`**: {_summary(e.obj)}")
        out.append("")
    return "\n".join(out)


def _directive(e: Entry) -> list[str]:
    if e.kind == "data":
        doc = _data_home(importlib.import_module(e.module), e.name, e.obj)[1]
        value = _value(e.obj)
        # py:data takes no module from a dotted name: it would nest it in the current one
        lines = [f".. py:data:: {e.name}", f"   :module: {e.module}",
                 f"   :value: {value}" if value else f"   :type: {type(e.obj).__name__}"]
        return lines + (["", f"   {doc}"] if doc else [])
    if e.kind in ("class", "exception"):
        return [f".. auto{e.kind}:: {e.qualname}", "   :members:", "   :show-inheritance:"]
    return [f".. autofunction:: {e.qualname}"]


def render_reference() -> dict[str, str]:
    """The autodoc pages: file name -> text."""
    documented = {e.qualname for e in entries()}
    pages: dict[str, str] = {}
    by_module: dict[str, list[Entry]] = {}
    for e in entries():
        by_module.setdefault(e.module, []).append(e)
    # a module with a page of its own shows its notes there
    notes_shown = set(by_module)
    for modname, group in by_module.items():
        out = [f"# `{modname}`", "", "```{eval-rst}", f".. automodule:: {modname}",
               "   :no-members:", "```", ""]
        homes: dict[str, list[Entry]] = {}
        for e in group:
            homes.setdefault(e.home, []).append(e)
        for home in sorted(homes):
            rst: list[str] = []
            if home != modname:
                out += [f"## `{home}`", ""]
                if home not in notes_shown:
                    rst += [f".. automodule:: {home}", "   :no-members:"]
                    # a function of the same name would be a second object of that name
                    if home in documented:
                        rst.append("   :no-index:")
                    rst.append("")
                    notes_shown.add(home)
                else:
                    rst += [f"Module notes: :py:mod:`{home}`.", ""]
            for e in homes[home]:
                rst += [*_directive(e), ""]
            out += ["```{eval-rst}", *rst[:-1], "```", ""]
        pages[f"{modname}.md"] = "\n".join(out)
    return pages


def main() -> None:
    (DOCS / "api.md").write_text(render())
    REFERENCE.mkdir(exist_ok=True)
    pages = render_reference()
    for old in REFERENCE.glob("*.md"):
        if old.name not in pages:
            old.unlink()
    for name, text in pages.items():
        (REFERENCE / name).write_text(text)


if __name__ == "__main__":
    main()
