"""The import graph of tenseg's source, read with :mod:`ast` (used by ``tests/test_layers.py``).

Every ``import`` and ``from ... import`` is counted, those inside functions too,
with relative imports resolved.  The nodes of the graph are tenseg's *units*: its
top-level modules (``tenseg.structure``) and its subpackages (``tenseg.design``).
An import of :mod:`tenseg.plot` or :mod:`tenseg.view` made inside a presentation
method (``plot``, ``draw``, ``_repr_html_``, ...) or a thin presentation helper
(``plot_...``, ``draw_...``) is the one allowed upward import, as scikit-fem's
``Mesh.draw`` does; it is kept apart.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

SOURCE = Path(__file__).resolve().parent.parent / "src" / "tenseg"

#: Functions whose lazy import of the presentation packages is allowed.
PRESENTATION_FUNCTIONS = frozenset({"plot", "draw", "show", "_repr_html_", "_repr_png_",
                                    "_repr_svg_", "_ipython_display_", "_repr_mimebundle_"})
PRESENTATION_UNITS = frozenset({"tenseg.plot", "tenseg.view"})
PRESENTATION_PREFIXES = ("plot_", "draw_")


@dataclass(frozen=True)
class Import:
    """One import statement: who imports what, where, and from which function."""

    module: str  # the importing module, e.g. "tenseg.topologies.prism"
    target: str  # the imported module, e.g. "tenseg.design.prism"
    line: int
    function: str | None  # the innermost enclosing function, None at module level

    @property
    def source_unit(self) -> str:
        return unit(self.module)

    @property
    def target_unit(self) -> str:
        return unit(self.target)

    @property
    def presentation(self) -> bool:
        """A lazy import of the plot or view package inside a presentation method or a
        thin presentation helper (``plot_displacement``, ``draw_mode``)."""
        return self.target_unit in PRESENTATION_UNITS and self.function is not None and (
            self.function in PRESENTATION_FUNCTIONS
            or self.function.startswith(PRESENTATION_PREFIXES))


def unit(module: str) -> str:
    """``tenseg.design.prism`` -> ``tenseg.design``; ``tenseg.structure`` stays."""
    return ".".join(module.split(".")[:2])


def is_cli(module: str) -> bool:
    """The command-line modules: ``tenseg.cli`` and a ``cli`` module of a package."""
    return module == "tenseg.cli" or module.startswith("tenseg.cli.") or \
        module.rsplit(".", 1)[-1] == "cli"


def _module_name(path: Path) -> tuple[str, str]:
    parts = list(path.relative_to(SOURCE.parent).with_suffix("").parts)
    package = parts[:-1]  # a package's __init__ and its modules import relative to it
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts), ".".join(package)


class _Visitor(ast.NodeVisitor):
    def __init__(self, module: str, package: str) -> None:
        self.module, self.package = module, package
        self.functions: list[str] = []
        self.found: list[Import] = []

    def _add(self, target: str, line: int) -> None:
        if target == "tenseg" or target.startswith("tenseg."):
            self.found.append(Import(self.module, target, line,
                                     self.functions[-1] if self.functions else None))

    def visit_FunctionDef(self, node: ast.FunctionDef | ast.AsyncFunctionDef) -> None:
        self.functions.append(node.name)
        self.generic_visit(node)
        self.functions.pop()

    visit_AsyncFunctionDef = visit_FunctionDef  # type: ignore[assignment]

    def visit_Import(self, node: ast.Import) -> None:
        for alias in node.names:
            self._add(alias.name, node.lineno)

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        if node.level:
            base = self.package.split(".")
            base = base[:len(base) - node.level + 1]
            prefix = ".".join(base)
            if node.module:
                self._add(f"{prefix}.{node.module}", node.lineno)
            else:  # from . import x: each name is a module of the package (or a name in it)
                for alias in node.names:
                    self._add(f"{prefix}.{alias.name}", node.lineno)
        elif node.module:
            self._add(node.module, node.lineno)


#: The layers of docs/architecture.md, lowest first: a unit imports only units of its own
#: layer or below (presentation imports aside).  A new unit must be placed here.
LAYERS: tuple[tuple[str, frozenset[str]], ...] = tuple(
    (name, frozenset(f"tenseg.{u}" for u in units.split())) for name, units in (
        ("foundation", "errors validation resources _progress _threads _optional _colors"),
        ("model", "structure topology members elastic sections supports transforms kernels "
                  "materials io results resolved _fields _field_checks"),
        ("analysis", "statics dynamics formfind member_model export geometry"),
        ("formulas", "formulas"),
        ("generators", "topologies"),
        ("design", "design"),
        ("control", "control"),
        ("presentation", "report plot view"),
        ("command line", "cli"),
    ))


def layer_of(unit_name: str) -> int | None:
    """The index in :data:`LAYERS` of a unit, None for one not placed (``tenseg`` itself,
    the package namespace, imports everything lazily and is no layer)."""
    for k, (_, units) in enumerate(LAYERS):
        if unit_name in units:
            return k
    return None


def upward_edges(edges: dict[tuple[str, str], list[Import]]
                 ) -> dict[tuple[str, str], list[Import]]:
    """The edges of :func:`unit_edges` from a unit to one of a higher layer (the package
    namespace ``tenseg``, which re-exports every layer lazily, left out)."""
    return {(a, b): imps for (a, b), imps in edges.items() if a != "tenseg"
            and (layer_of(b) or 0) > (layer_of(a) or 0)}


def imports(source: Path = SOURCE) -> Iterator[Import]:
    """Every import of a tenseg module in tenseg's source."""
    for path in sorted(source.rglob("*.py")):
        module, package = _module_name(path)
        visitor = _Visitor(module, package)
        visitor.visit(ast.parse(path.read_text(encoding="utf-8"), str(path)))
        yield from visitor.found


def unit_edges(found: list[Import]) -> dict[tuple[str, str], list[Import]]:
    """(importing unit, imported unit) -> the imports that make the edge; presentation
    imports and imports within a unit left out."""
    edges: dict[tuple[str, str], list[Import]] = {}
    for imp in found:
        a, b = imp.source_unit, imp.target_unit
        if a != b and b != "tenseg" and not imp.presentation:
            edges.setdefault((a, b), []).append(imp)
    return edges


def cycle_edges(edges: dict[tuple[str, str], list[Import]]) -> set[tuple[str, str]]:
    """The edges that lie on a cycle: both ends in one strongly connected component."""
    graph: dict[str, set[str]] = {}
    for a, b in edges:
        graph.setdefault(a, set()).add(b)
        graph.setdefault(b, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    component: dict[str, int] = {}
    counter = 0

    def connect(v: str) -> None:  # Tarjan's algorithm; the graph has some 30 nodes
        nonlocal counter
        index[v] = low[v] = counter
        counter += 1
        stack.append(v)
        on_stack.add(v)
        for w in graph[v]:
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component[w] = index[v]
                if w == v:
                    break

    for v in sorted(graph):
        if v not in index:
            connect(v)
    return {(a, b) for a, b in edges if component[a] == component[b]}
