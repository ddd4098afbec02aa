"""The layers of the code (docs/architecture.md), held by a ratchet.

Issue 19 asks for an import graph without cycles between tenseg's units and no
library package importing the command line.  Until that work is done, the
imports that break those rules today are listed here, each to be removed by it:
a *new* cycle edge, command-line import, over-long module or function fails,
and so does an entry here that the code no longer needs (remove it: the lists
only shrink).  ``tests/layers.py`` reads the graph with :mod:`ast`, imports
inside functions included; a lazy import of ``tenseg.plot`` or ``tenseg.view``
inside a presentation method (``plot``, ``_repr_html_``, ...) is allowed.
"""

from __future__ import annotations

import ast

import pytest

import layers

#: Unit edges on a cycle of the import graph (none).  Gone under issue 19: topologies ->
#: design (the closed forms are in tenseg.formulas), every cycle through the command line
#: (now the tenseg.cli package), the figures' cycle (statics.modal's plot_displacement is a
#: lazy presentation helper), Structure <-> transforms (Structure.dual and .affine are
#: its own methods, the field layouts in tenseg._fields).  A new cycle fails.
KNOWN_CYCLE_EDGES: frozenset[tuple[str, str]] = frozenset()

#: Command-line modules that live inside library packages (none: every command is in the
#: tenseg.cli package).
KNOWN_CLI_MODULES: frozenset[str] = frozenset()

#: Library modules (not command-line ones) that import a command-line module (none).
KNOWN_LIBRARY_CLI_IMPORTS: frozenset[tuple[str, str]] = frozenset()

#: Modules over 800 lines and functions over 100 lines today (issue 19 splits them).
MAX_MODULE_LINES = 800
MAX_FUNCTION_LINES = 100
LONG_MODULES: frozenset[str] = frozenset()
LONG_FUNCTIONS: frozenset[str] = frozenset()


@pytest.fixture(scope="module")
def found() -> list[layers.Import]:
    return list(layers.imports())


def _where(imps: list[layers.Import]) -> str:
    return ", ".join(sorted({f"{i.module}:{i.line}" for i in imps})[:6])


def _ratchet(now: set, known: frozenset, what: str, detail=lambda item: "") -> None:
    new = sorted(now - known)
    gone = sorted(known - now)
    assert not new, f"new {what} (fix the import, do not list it): " + "; ".join(
        f"{item} {detail(item)}" for item in new)
    assert not gone, f"{what} no longer there: remove from the list in tests/test_layers.py " \
        f"(it only shrinks): {gone}"


def test_no_new_cycle_between_units(found):
    edges = layers.unit_edges(found)
    _ratchet(layers.cycle_edges(edges), KNOWN_CYCLE_EDGES, "import cycle edges",
             lambda e: f"({_where(edges[e])})")


def test_every_unit_has_a_layer(found):
    units = {i.source_unit for i in found} - {"tenseg"}
    assert sorted(u for u in units if layers.layer_of(u) is None) == [], \
        "place the new unit in tests/layers.py LAYERS and the table of docs/architecture.md"


def test_imports_go_down_the_layers(found):
    # unit_edges leaves out the presentation imports (a .plot() importing tenseg.plot)
    up = layers.upward_edges(layers.unit_edges(found))
    assert not up, "imports of a higher layer: " + "; ".join(
        f"{a} -> {b} ({_where(imps)})" for (a, b), imps in sorted(up.items()))


def test_the_layer_test_sees_an_upward_import():
    statics_to_design = layers.Import("tenseg.statics.x", "tenseg.design.y", 1, "f")
    lazy_plot = layers.Import("tenseg.statics.x", "tenseg.plot.y", 2, "plot")
    down = layers.Import("tenseg.design.y", "tenseg.statics.x", 3, None)
    edges = layers.unit_edges([statics_to_design, lazy_plot, down])
    assert set(layers.upward_edges(edges)) == {("tenseg.statics", "tenseg.design")}


def test_no_library_module_imports_the_command_line(found):
    now = {(i.module, layers.unit(i.target) if i.target.startswith("tenseg.cli") else i.target)
           for i in found if layers.is_cli(i.target) and not layers.is_cli(i.module)}
    _ratchet(now, KNOWN_LIBRARY_CLI_IMPORTS, "library imports of the command line")


def test_command_line_modules_stay_where_they_are(found):
    modules = {i.module for i in found} | {i.target for i in found}
    now = {m for m in modules if layers.is_cli(m) and not m.startswith("tenseg.cli")
           and m.startswith("tenseg.")}
    _ratchet(now, KNOWN_CLI_MODULES, "command-line modules inside library packages")


def _lengths() -> tuple[set[str], set[str]]:
    modules, functions = set(), set()
    for path in sorted(layers.SOURCE.rglob("*.py")):
        name, _ = layers._module_name(path)
        text = path.read_text(encoding="utf-8")
        if len(text.splitlines()) > MAX_MODULE_LINES:
            modules.add(name)
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef) and \
                    node.end_lineno is not None and \
                    node.end_lineno - node.lineno + 1 > MAX_FUNCTION_LINES:
                functions.add(f"{name}.{node.name}")
    return modules, functions


def test_no_new_long_module_or_function():
    modules, functions = _lengths()
    _ratchet(modules, LONG_MODULES, f"modules over {MAX_MODULE_LINES} lines")
    _ratchet(functions, LONG_FUNCTIONS, f"functions over {MAX_FUNCTION_LINES} lines")


def test_the_graph_reader_sees_relative_and_function_imports():
    # topologies/prism.py imports the closed forms of formulas/prism.py at module level
    # (from ..formulas.prism import ...), and Structure.plot imports tenseg.plot lazily
    found = list(layers.imports())
    assert any(i.module == "tenseg.topologies.prism" and i.target == "tenseg.formulas.prism"
               and i.function is None for i in found)
    assert not any(i.source_unit == "tenseg.topologies" and i.target_unit == "tenseg.design"
                   for i in found), "the generators never import the design package"
    lazy = [i for i in found if i.module == "tenseg.structure" and i.target_unit == "tenseg.plot"]
    assert lazy and all(i.function is not None for i in lazy)
    assert all(i.presentation for i in lazy if i.function in layers.PRESENTATION_FUNCTIONS)
