"""A ``tenseg/1`` document (the parsed file: dicts, lists, numbers) to a Structure and back.

:func:`from_dict` validates in three passes, each reporting every problem it
finds at once, with its path in the document:

1. :func:`.validate.validate_document`: version, non-finite numbers, the
   JSON Schema's rules;
2. :func:`structure_from_doc`: the checks between keys that a schema cannot
   make and that a :class:`~tenseg.Structure` is not given in the document's
   terms: coordinate counts against ``dim``, per-member list lengths,
   stiffness and section groups, support letters and nodes, rollers (their
   directions checked by :class:`~tenseg.supports.Roller` itself), one load
   per node, the materials table;
3. the :class:`~tenseg.Structure` constructor, which checks the members
   (indices in range, self-joining, duplicate and zero-length members) and
   the numbers.  Its :class:`~tenseg.StructureError` carries the place of
   the offending item (``("bars", 3)``), reported as the document path
   ``bars/3`` (:func:`document_path`).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..errors import FileFormatError, StructureError
from ..materials import Material
from ..sections import Sections
from ..structure import Structure
from ..supports import Roller
from .problems import Problems, counted, fail, join_path
from .validate import AXES, FORMAT, validate_document

__all__ = ["META_KEYS", "document_path", "from_dict", "metadata_of", "structure_from_doc",
           "to_dict"]

#: Top-level text keys that are metadata, not part of a Structure (with ``x-`` keys).
META_KEYS = ("name", "description")


def metadata_of(doc: Mapping[str, Any]) -> dict[str, Any]:
    """The metadata of a document: ``name``, ``description`` and ``x-`` keys (copies)."""
    return {k: copy.deepcopy(v) for k, v in doc.items() if k in META_KEYS or k.startswith("x-")}


def from_dict(doc: Mapping[str, Any], *, with_metadata: bool = False,
              source: str | None = None) -> Structure | tuple[Structure, dict[str, Any]]:
    """Build a Structure from a parsed ``tenseg/1`` document, validating it fully.

    Parameters
    ----------
    doc : mapping
        The document, as :func:`json.load` or :func:`yaml.safe_load` returns it.
    with_metadata : bool
        Also return the metadata: ``name``, ``description`` and ``x-`` keys.
    source : str, optional
        A name (e.g. the file name) to put in front of error messages.

    Returns
    -------
    Structure, or (Structure, dict) when ``with_metadata``.

    Raises
    ------
    FileFormatError
        Listing every problem with its path in the document.
    """
    validate_document(doc, source)
    s = structure_from_doc(doc, source)
    return (s, metadata_of(doc)) if with_metadata else s


# ----------------------------------------------------- document -> Structure
def document_path(path: Sequence[str | int], doc: Mapping[str, Any]) -> str:
    """The document path of the item a :class:`~tenseg.StructureError` names.

    ``("bars", 3)`` -> ``"bars/3"``.  A Structure has one stiffness and one
    material list over all members where the document has ``bar_stiffness``
    and ``string_stiffness`` (one number or a list each) and
    ``member_materials``; and one array of sections where the document has
    ``sections/bars`` and ``sections/strings``: those are translated.  An
    empty path, or one whose first item is not a key of the document, gives
    the root ``""``.
    """
    if not path:
        return ""
    head, *rest = path
    if head == "sections" and "sections" in doc:
        if rest and isinstance(rest[0], int):
            group = "bars" if rest[0] < len(doc["bars"]) else "strings"
            return f"sections/{group}" if group in doc["sections"] else "sections"
        return "sections"
    if head == "stiffness" and rest and isinstance(rest[0], int):
        mb = len(doc["bars"])
        k = rest[0]
        key, j = ("bar_stiffness", k) if k < mb else ("string_stiffness", k - mb)
        return join_path((key, j)) if isinstance(doc.get(key), list) else key
    if head == "materials":
        return join_path(("member_materials", *rest)) if "member_materials" in doc else ""
    return join_path(path) if head in doc else ""


def _counted(doc: Mapping[str, Any], key: str, count: int, what: str,
             problems: Problems) -> Any:
    value = doc.get(key)
    if isinstance(value, list) and len(value) != count:
        problems.add(key, f"{counted(len(value), 'values')} for {counted(count, what)}")
    return value


def _index_array(doc: Mapping[str, Any], key: str, n: int, problems: Problems) -> np.ndarray:
    try:
        return np.array(doc[key], dtype=np.intp).reshape(-1, 2)
    except OverflowError:
        problems.add(key, f"a node index is too large (nodes 0..{n - 1})")
        return np.zeros((0, 2), np.intp)


def _node_array(doc: Mapping[str, Any], problems: Problems) -> np.ndarray | None:
    try:
        return np.array(doc["nodes"], dtype=float)
    except OverflowError:
        for i, point in enumerate(doc["nodes"]):
            for c, x in enumerate(point):
                if isinstance(x, int) and abs(x) > 1e308:
                    problems.add(f"nodes/{i}/{c}", f"{x:.3e} is too large for a coordinate")
        return None


def _stiffness(doc: Mapping[str, Any], mb: int, ms: int, problems: Problems
               ) -> np.ndarray | None:
    kb, ks = doc.get("bar_stiffness"), doc.get("string_stiffness")
    if kb is None and ks is None:
        return None
    parts = []
    for key, other, value, count, what in (("bar_stiffness", "string_stiffness", kb, mb, "bars"),
                                           ("string_stiffness", "bar_stiffness", ks, ms,
                                            "strings")):
        if value is None:
            if count:
                problems.add(key, f"missing: {other} is given, and every member needs a "
                                  f"stiffness once one has (the {count} {what} have none)")
            parts.append(np.zeros(0))
        elif isinstance(value, list):
            if len(value) != count:
                problems.add(key, f"{counted(len(value), 'values')} for {counted(count, what)}")
            parts.append(np.asarray(value, dtype=float).reshape(-1))
        else:
            parts.append(np.full(count, float(value)))
    return np.concatenate(parts)


def _group_array(value: Any, count: int, path: str, noun: str, problems: Problems
                 ) -> np.ndarray | None:
    """One number for a group of ``count`` members, or a list of one per member."""
    try:
        if isinstance(value, list):
            if len(value) != count:
                problems.add(path, f"{counted(len(value), 'values')} for {counted(count, noun)}")
                return None
            return np.asarray(value, dtype=float).reshape(-1)
        return np.full(count, float(value))
    except OverflowError:
        problems.add(path, "a value is too large for a number")
        return None


def _sections(doc: Mapping[str, Any], mb: int, ms: int, problems: Problems
              ) -> Sections | None:
    """``sections``: per group, ``radius`` and ``inner_radius`` (one number or one each)."""
    spec = doc.get("sections")
    if spec is None:
        return None
    radius, inner = [], []
    ok = True
    for group, count, noun in (("bars", mb, "bars"), ("strings", ms, "strings")):
        path = f"sections/{group}"
        radii = spec.get(group)
        if radii is None:
            if count:
                problems.add(path, f"missing: sections are given, and every member needs one "
                                   f"once one has (the {count} {noun} have none)")
                ok = False
            continue
        r = _group_array(radii["radius"], count, f"{path}/radius", noun, problems)
        ri = _group_array(radii.get("inner_radius", 0.0), count, f"{path}/inner_radius", noun,
                          problems)
        if r is None or ri is None:
            ok = False
            continue
        # at the list that names member j (inner radii first), else the group's one number
        key = ("radius" if isinstance(radii["radius"], list)
               and not isinstance(radii.get("inner_radius"), list) else "inner_radius")
        listed = isinstance(radii.get(key), list)
        for j in np.flatnonzero(~(ri < r)).tolist():
            problems.add(f"{path}/{key}/{j}" if listed else f"{path}/{key}",
                         f"inner radius {float(ri[j])!r} of {noun[:-1]} {j} is not less than its "
                         f"radius {float(r[j])!r} (0 <= inner_radius < radius; 0 is solid)")
            ok = False
            if not listed:
                break  # one number for the whole group: one problem
        radius.append(r)
        inner.append(ri)
    if not ok:
        return None
    return Sections(np.concatenate([np.zeros(0), *radius]),
                    np.concatenate([np.zeros(0), *inner]))


_ROLLER_MAKERS = {"normal": Roller.plane, "line": Roller.line, "fixed": Roller}


def _roller(entry: Mapping[str, Any], k: int, dim: int, n: int, problems: Problems
            ) -> Roller | None:
    """A roller entry ``{"node": i, "normal" | "line" | "fixed": ...}`` (the schema has
    checked its keys and types), its directions checked by :class:`Roller` itself."""
    path = f"supports/{k}"
    node = entry["node"]
    (key,) = (kk for kk in entry if kk != "node")
    if node >= n:
        problems.add(f"{path}/node", f"node {node} does not exist (nodes 0..{n - 1})")
        return None
    value = entry[key]
    rows = value if key == "fixed" else [value]
    bad = False
    for j, row in enumerate(rows):
        if len(row) != dim:
            where = f"{path}/{key}/{j}" if key == "fixed" else f"{path}/{key}"
            problems.add(where, f"{len(row)} components, but dim is {dim}")
            bad = True
    if not bad and len(rows) > dim:
        problems.add(f"{path}/{key}", f"{len(rows)} fixed directions, but a node of a {dim}-D "
                                      f"structure has at most {dim}")
        bad = True
    if bad:
        return None
    try:
        return _ROLLER_MAKERS[key](int(node), value)
    except OverflowError:
        problems.add(f"{path}/{key}", "a component is too large for a number")
    except StructureError as exc:
        problems.add(f"{path}/{key}", str(exc))
    return None


def _supports(doc: Mapping[str, Any], dim: int, n: int, problems: Problems
              ) -> list[tuple[int, str] | Roller]:
    """Axis pairs and rollers, one per entry and in the document's order (a
    StructureError's ``("supports", k)`` is then the entry's path)."""
    allowed = AXES[:dim]
    entries = doc.get("supports", [])
    if entries and set(map(type, entries)) == {list}:
        # the common case at once: axis pairs of existing nodes, with the structure's letters
        nodes = [e[0] for e in entries]
        letters = [e[1] for e in entries]
        if max(nodes) < n and set("".join(letters)) <= set(allowed):
            return list(zip(map(int, nodes), letters, strict=True))
    spec: list[tuple[int, str] | Roller] = []
    for k, entry in enumerate(entries):
        if isinstance(entry, Mapping):
            roller = _roller(entry, k, dim, n, problems)
            if roller is not None:
                spec.append(roller)
            continue
        node, letters = entry
        if node >= n:
            problems.add(f"supports/{k}", f"node {node} does not exist (nodes 0..{n - 1})")
        elif set(letters) - set(allowed):
            extra = "".join(sorted(set(letters) - set(allowed)))
            problems.add(f"supports/{k}/1", f"{letters!r}: a {dim}-D structure has no "
                                            f"coordinate {extra!r} (use letters from {allowed!r})")
        else:
            spec.append((int(node), letters))
    return spec


def _loads(doc: Mapping[str, Any], dim: int, n: int, problems: Problems) -> np.ndarray | None:
    if "loads" not in doc:
        return None
    W = np.zeros((dim, n))
    entries = doc["loads"]
    if entries:
        # the common case at once: every node exists, once, with dim components
        nodes = np.array([e[0] for e in entries], dtype=float)
        if (nodes.max() < n and set(map(len, [e[1] for e in entries])) == {dim}
                and np.unique(nodes).size == nodes.size):
            W[:, nodes.astype(np.intp)] = np.array([e[1] for e in entries], dtype=float).T
            return W
    seen: dict[int, int] = {}
    for k, (node, force) in enumerate(entries):
        if node >= n:
            problems.add(f"loads/{k}", f"node {node} does not exist (nodes 0..{n - 1})")
        elif len(force) != dim:
            problems.add(f"loads/{k}/1", f"{len(force)} components, but dim is {dim}")
        elif node in seen:
            problems.add(f"loads/{k}", f"node {node} already has a load (loads/{seen[node]}); "
                                       "give one load per node")
        else:
            W[:, int(node)] = force
            seen[node] = k
    return W


def _materials(doc: Mapping[str, Any], m: int, problems: Problems
               ) -> tuple[Material | None, ...] | None:
    table = doc.get("materials")
    names = _counted(doc, "member_materials", m, "members", problems)
    if names is None:
        if table is not None:
            problems.add("materials", "a materials table needs member_materials: the material "
                                      "name of every member (bars first), or null")
        return None
    table = table or {}
    objs: dict[str | None, Material | None] = {None: None}
    for name, props in table.items():
        try:
            # floats, as the arrays are: an integer beyond int64 would stay a Python int
            objs[name] = Material(name, **{k: float(v) for k, v in props.items()})
        except StructureError as exc:
            problems.add(f"materials/{name}", str(exc))
    if not set(names) <= {*table, None}:
        for k, name in enumerate(names):
            if name is not None and name not in table:
                known = f" (it has {', '.join(map(repr, table))})" if table else ""
                problems.add(f"member_materials/{k}",
                             f"material {name!r} is not in the materials table{known}")
    return tuple(map(objs.get, names))


def structure_from_doc(doc: Mapping[str, Any], source: str | None) -> Structure:
    """The Structure of a document that :func:`.validate.validate_document` accepted.

    Raises
    ------
    FileFormatError
        Every problem between keys at once; then the Structure's own first
        problem, at its document path.
    """
    problems = Problems()
    dim = doc["dim"]
    nodes = doc["nodes"]
    lens = np.fromiter(map(len, nodes), dtype=np.intp, count=len(nodes))
    for i in np.flatnonzero(lens != dim).tolist():
        problems.add(f"nodes/{i}", f"{lens[i]} coordinates, but dim is {dim}")
    problems.raise_if_any(source)  # the checks below need a rectangular array
    X = _node_array(doc, problems)
    problems.raise_if_any(source)
    assert X is not None
    n = len(X)
    bars = _index_array(doc, "bars", n, problems)
    strings = _index_array(doc, "strings", n, problems)
    mb, ms = len(bars), len(strings)
    m = mb + ms
    what = f"members ({mb} bars first, then {ms} strings)"
    for key in ("force_density", "rest_length", "mass"):
        _counted(doc, key, m, what, problems)
    for key, count, noun in (("node_names", n, "nodes"), ("bar_names", mb, "bars"),
                             ("string_names", ms, "strings")):
        value = doc.get(key)
        if value is not None and len(value) != count:
            problems.add(key, f"{len(value)} names for {count} {noun}")
    stiffness = _stiffness(doc, mb, ms, problems)
    supports = _supports(doc, int(dim), n, problems)
    W = _loads(doc, int(dim), n, problems)
    materials = _materials(doc, m, problems)
    sections = _sections(doc, mb, ms, problems)
    problems.raise_if_any(source)

    def names(key: str) -> tuple[str, ...] | None:
        return None if doc.get(key) is None else tuple(doc[key])

    try:
        return Structure(
            X.T, bars=bars, strings=strings, supports=supports or None, loads=W,
            force_density=doc.get("force_density"), stiffness=stiffness,
            rest_length=doc.get("rest_length"), mass=doc.get("mass"), materials=materials,
            node_names=names("node_names"), bar_names=names("bar_names"),
            string_names=names("string_names"), sections=sections,
        )
    except StructureError as exc:
        path = document_path(getattr(exc, "path", ()), doc)
        raise fail(path, str(exc), source) from exc


# ----------------------------------------------------- Structure -> document
def _check_metadata(metadata: Mapping[str, Any] | None) -> dict[str, Any]:
    meta = dict(metadata or {})
    for key, value in meta.items():
        if not isinstance(key, str) or not (key in META_KEYS or key.startswith("x-")):
            raise FileFormatError(f"metadata key {key!r} is not one tenseg/1 files hold; use "
                                  "'name', 'description' or a key starting with 'x-'")
        if key in META_KEYS and not isinstance(value, str):
            raise FileFormatError(f"metadata {key!r} must be text; got {type(value).__name__}")
    return meta


def _group_values(k: np.ndarray) -> float | list[float]:
    # One number when the whole group shares it: the common case, and easier to read.
    if k.size and np.all(k == k[0]):
        return float(k[0])
    values: list[float] = k.tolist()
    return values


def _section_group(radius: np.ndarray, inner: np.ndarray) -> dict[str, Any]:
    group: dict[str, Any] = {"radius": _group_values(radius)}
    if inner.any():  # solid members: no inner radius written
        group["inner_radius"] = _group_values(inner)
    return group


def _supports_doc(s: Structure) -> list[Any]:
    """Axis pairs ``[node, "xz"]`` and rollers ``{"node": i, "fixed": [...]}``, by node."""
    fixed = s.supports
    entries: list[tuple[int, int, Any]] = [
        (int(i), 0, [int(i), "".join(AXES[c] for c in np.flatnonzero(fixed[:, i]))])
        for i in np.flatnonzero(fixed.any(axis=0))]
    # the stored directions exactly: loading gives back the same Roller
    entries += [(r.node, 1, r.to_dict()) for r in s.rollers]
    entries.sort(key=lambda e: (e[0], e[1]))
    return [e[2] for e in entries]


def to_dict(structure: Structure, *, metadata: Mapping[str, Any] | None = None
            ) -> dict[str, Any]:
    """The ``tenseg/1`` document of a structure: only the keys that are set.

    Parameters
    ----------
    structure : Structure
    metadata : mapping, optional
        ``name``, ``description`` (text) and ``x-`` keys (any JSON value).
    """
    if not isinstance(structure, Structure):
        raise StructureError(f"expected a Structure; got {type(structure).__name__}")
    s = structure
    meta = _check_metadata(metadata)
    doc: dict[str, Any] = {"format": FORMAT}
    doc.update({k: meta[k] for k in META_KEYS if k in meta})
    doc.update(dim=s.dim, nodes=s.nodes.T.tolist(), bars=s.bars.tolist(),
               strings=s.strings.tolist())
    if s.supports.any() or s.rollers:
        doc["supports"] = _supports_doc(s)
    if s.loads is not None:
        cols = np.flatnonzero(np.any(s.loads != 0, axis=0))
        doc["loads"] = [[int(i), f] for i, f in zip(cols.tolist(), s.loads[:, cols].T.tolist(),
                                                      strict=True)]
    if s.force_density is not None:
        doc["force_density"] = s.force_density.tolist()
    if s.stiffness is not None:
        doc["bar_stiffness"] = _group_values(s.stiffness[: s.n_bars])
        doc["string_stiffness"] = _group_values(s.stiffness[s.n_bars:])
    for key in ("rest_length", "mass"):
        if getattr(s, key) is not None:
            doc[key] = getattr(s, key).tolist()
    if s.materials is not None:
        table: dict[str, Material] = {}
        for mat in s.materials:
            if mat is not None and table.setdefault(mat.name, mat) != mat:
                raise FileFormatError(f"two different materials are both named {mat.name!r}; "
                                      "give them distinct names to save them")
        if table:
            doc["materials"] = {name: {"density": float(m.density),
                                       "youngs_modulus": float(m.youngs_modulus),
                                       "yield_strength": float(m.yield_strength)}
                                for name, m in table.items()}
        doc["member_materials"] = [None if m is None else m.name for m in s.materials]
    if s.sections is not None:
        sec, mb = s.sections, s.n_bars
        doc["sections"] = {"bars": _section_group(sec.radius[:mb], sec.inner_radius[:mb]),
                           "strings": _section_group(sec.radius[mb:], sec.inner_radius[mb:])}
    for key in ("node_names", "bar_names", "string_names"):
        if getattr(s, key) is not None:
            doc[key] = list(getattr(s, key))
    doc.update({k: v for k, v in meta.items() if k.startswith("x-")})
    return doc
