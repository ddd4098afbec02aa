"""The tenseg.io package itself: an acyclic import graph, lazy heavy imports, scale-free
round trips, and StructureError paths mapped to document paths."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import tenseg.io as tio
import tenseg.io.document as document
from tenseg import FileFormatError, Structure, StructureError
from tenseg.topologies import planar_cross, prism_tower

PACKAGE = Path(tio.__file__).parent


def _imports(path: Path, modules: set[str]) -> set[str]:
    """The modules of the package that ``path`` imports (anywhere, lazily too)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text("utf-8"))):
        if isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level == 1:  # from .x import y / from . import x
                names = [base] if base else [a.name for a in node.names]
                out |= {n.split(".")[0] if n in modules else "__init__" for n in names}
            elif node.level == 2 and base.split(".")[0] == "io":  # from ..io import x
                out.add(base.split(".")[1] if base.count(".") else "__init__")
            elif node.level == 0 and base.startswith("tenseg.io"):
                rest = base.split(".")[2:]
                out.add(rest[0] if rest else "__init__")
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("tenseg.io"):
                    rest = alias.name.split(".")[2:]
                    out.add(rest[0] if rest else "__init__")
    out.discard(path.stem)
    return out


def test_import_graph_is_acyclic() -> None:
    modules = {p.stem for p in PACKAGE.glob("*.py")}
    graph = {m: _imports(PACKAGE / f"{m}.py", modules) for m in modules}
    # No module of the package imports the package itself (its __init__).
    assert not [m for m, deps in graph.items() if m != "__init__" and "__init__" in deps]
    assert graph["__init__"] >= {"document", "files", "matlab", "json_schema", "validate"}
    done: set[str] = set()

    def visit(m: str, stack: tuple[str, ...]) -> None:
        assert m not in stack, f"import cycle: {' -> '.join((*stack, m))}"
        if m not in done:
            for dep in sorted(graph[m]):
                visit(dep, (*stack, m))
            done.add(m)

    for m in sorted(modules):
        visit(m, ())
    # the graph checker sees lazy imports too: matlab -> text, schema -> validate
    assert {"text", "atomic", "problems"} <= graph["matlab"]
    assert "validate" in graph["json_schema"]


def test_no_private_names_imported_across_modules() -> None:
    modules = {p.stem for p in PACKAGE.glob("*.py")}
    for path in PACKAGE.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text("utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level >= 1:
                private = [a.name for a in node.names if a.name.startswith("_")]
                assert not private, f"{path.name} imports {private}"
    assert "io" not in {p.stem for p in PACKAGE.parent.glob("io*.py")} and modules


def test_load_imports_neither_jsonschema_nor_scipy_io(tmp_path: Path) -> None:
    tower = prism_tower(3)
    path = tio.save(tower, tmp_path / "t.json")
    code = ("import sys, tenseg; s = tenseg.load(sys.argv[1]); "
            "print(s.n_members, 'jsonschema' in sys.modules, 'scipy.io' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True,
                         text=True, check=True).stdout.split()
    assert out == [str(tower.n_members), "False", "False"]


def test_validate_with_schema_imports_jsonschema_when_called() -> None:
    code = ("import sys, tenseg.io as t; a = 'jsonschema' in sys.modules; "
            "p = t.validate_with_schema({'format': 'tenseg/1'}); "
            "print(a, 'jsonschema' in sys.modules, len(p))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "True", "4"]  # dim, nodes, bars, strings missing


@pytest.mark.parametrize("make", [planar_cross, lambda: prism_tower(500)],
                         ids=["cross", "tower500"])
@pytest.mark.parametrize("scale", [1e-13, 1e13])
@pytest.mark.parametrize("suffix", [".json", ".yaml"])
def test_scaled_structures_save_and_load(tmp_path: Path, make, scale: float,
                                         suffix: str) -> None:
    """Zero length is judged by Structure, relative to the structure's size: a cross of
    1e-13 m used to save but not load (the loader's own check had a 1 m floor)."""
    s = make()
    s = s.with_nodes(s.nodes * scale)
    back = tio.load(tio.save(s, tmp_path / f"s{suffix}"))
    assert isinstance(back, Structure)
    assert np.array_equal(back.nodes, s.nodes)  # exactly: every float is written in full
    assert np.array_equal(back.bars, s.bars) and np.array_equal(back.strings, s.strings)


# ----------------------------------------- StructureError path -> document path
def _doc(**extra) -> dict:
    doc = json.loads(tio.dumps(planar_cross()))
    doc.update(extra)
    return doc


@pytest.mark.parametrize("path, extra, expected", [
    (("bars", 1), {}, "bars/1"),
    (("strings", 3), {}, "strings/3"),
    (("nodes", 2), {}, "nodes/2"),
    (("force_density", 4), {"force_density": [1.0] * 6}, "force_density/4"),
    (("stiffness", 1), {"bar_stiffness": [1.0, 2.0], "string_stiffness": 1.0}, "bar_stiffness/1"),
    (("stiffness", 3), {"bar_stiffness": 1.0, "string_stiffness": [1.0] * 4},
     "string_stiffness/1"),
    (("stiffness", 4), {"bar_stiffness": 1.0, "string_stiffness": 2.0}, "string_stiffness"),
    (("materials", 5), {"member_materials": [None] * 6}, "member_materials/5"),
    (("mass", 0), {}, ""),  # not in the document: the root
    ((), {}, ""),
])
def test_document_path(path: tuple, extra: dict, expected: str) -> None:
    assert document.document_path(path, _doc(**extra)) == expected


def test_structure_errors_are_reported_at_their_document_path(monkeypatch) -> None:
    doc = _doc()

    def refuse(*args, **kwargs):
        raise StructureError("string 2 is wrong", path=("strings", 2))

    monkeypatch.setattr(document, "Structure", refuse)
    with pytest.raises(FileFormatError) as exc:
        tio.from_dict(doc, source="c.json")
    assert str(exc.value) == "c.json: strings/2: string 2 is wrong"
    assert exc.value.problems == (("strings/2", "string 2 is wrong"),)

    def refuse_anywhere(*args, **kwargs):
        raise StructureError("the structure is wrong")

    monkeypatch.setattr(document, "Structure", refuse_anywhere)
    with pytest.raises(FileFormatError) as exc:
        tio.from_dict(doc, source="c.json")
    assert str(exc.value) == "c.json: the structure is wrong"
    assert exc.value.problems == (("", "the structure is wrong"),)


def test_member_checks_are_not_made_twice() -> None:
    """A document whose only problem is a member is refused by Structure, and with
    Structure's own words."""
    doc = _doc()
    doc["bars"][1] = [3, 3]
    with pytest.raises(StructureError) as direct:
        Structure(np.array(doc["nodes"], dtype=float).T, bars=doc["bars"],
                  strings=doc["strings"], node_names=doc.get("node_names"),
                  bar_names=doc.get("bar_names"), string_names=doc.get("string_names"))
    with pytest.raises(FileFormatError) as loaded:
        tio.from_dict(doc)
    assert str(direct.value) in str(loaded.value)
    assert isinstance(loaded.value.__cause__, StructureError)
