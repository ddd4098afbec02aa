r"""Transforms of whole structures: affine maps, duals, rigid motions, mirrors, merges.

Every function takes :class:`~tenseg.Structure` objects and returns a new
one (structures are immutable); nothing here edits members.  The editing
tools (joining coincident nodes, splitting strings) live in
:mod:`tenseg.topologies.geometry`.

Affine maps (Sec. 2.4.1): with a nonsingular :math:`\mathbf T`,

.. math:: \tilde{\mathbf N} = \mathbf T\mathbf N + \mathbf t\mathbf 1^T,\qquad
          \tilde{\mathbf N}\mathbf C^T\boldsymbol\Sigma\mathbf C
          = \mathbf T\,\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C = \mathbf 0

(:math:`\mathbf C\mathbf 1 = \mathbf 0` removes the translation), so every
stored force density stays valid.  Rotations, translations and mirrors are
special cases; a mirror (:math:`\det\mathbf T = -1`) turns a right-handed
prism into a left-handed one.  Duals (Sec. 2.4.2) swap bars and strings and
reverse :math:`\boldsymbol\Sigma`.

Per-member and per-node data are carried *generically*: every field of
:class:`~tenseg.Structure` is classified once (see :func:`field_layout`) as
per-member (its first axis, or its length, is m, bars first), per-node (an
axis of length n; nodes are columns, so ``(d, n)`` arrays are per-node) or
global, and each transform moves it accordingly.  A field added to
:class:`~tenseg.Structure` is carried without a change here; where a field's
sizes are ambiguous (n = m), its dataclass metadata ``{"per": "member"}``,
``{"per": "node"}`` or ``{"per": "structure"}`` decides.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any, cast

import numpy as np

from ._fields import Layout, data_fields
from ._fields import field_layout as _field_layout
from ._fields import take as _take
from .errors import StructureError
from .structure import Structure

__all__ = [
    "affine",
    "dual",
    "field_layout",
    "merge",
    "mirror",
    "rotate",
    "rotation_matrix",
    "translate",
]

# ---------------------------------------------------------------- helpers
def _check(s: Any, what: str = "structure") -> Structure:
    if not isinstance(s, Structure):
        raise StructureError(f"{what} must be a tenseg Structure; got {type(s).__name__}")
    return s


def _vector(v: Any, d: int, name: str) -> np.ndarray:
    try:
        arr = np.asarray(v, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be a vector of {d} numbers; got {v!r}") from None
    if arr.shape != (d,) or not np.all(np.isfinite(arr)):
        raise StructureError(f"{name} must be a finite vector of {d} numbers; got {v!r}")
    return arr


def _data_fields() -> list[dataclasses.Field[Any]]:
    """The fields of Structure that its constructor takes, apart from the topology."""
    return data_fields(Structure)


def field_layout(name: str, *structures: Structure) -> Layout:
    """How field ``name`` of Structure is indexed.

    ``"member"``: one entry per member, bars first (an array along its first
    axis, a tuple, or an object with ``len`` and ``take`` such as
    :class:`~tenseg.sections.Sections`); ``"node"``: one entry per node
    along an axis of length n (nodes are columns: ``(d, n)``);
    ``"node_ref"``: a tuple of entries that each name a node by index in
    ``entry.node`` (the rollers); ``"structure"``: anything else.

    Decided, in this order, by the field's dataclass metadata ``"per"``; by
    the fields of today's :class:`~tenseg.Structure` (supports, loads and
    node names per node; force density, stiffness, rest length, mass,
    materials and sections per member; rollers refer to nodes); and
    otherwise by the values in ``structures``.  A value that fits both one
    entry per member and one per node in every structure (n = m) is per
    node when its name starts with ``node`` or mentions ``support``, per
    member otherwise; give the field metadata to decide it for good.

    Raises
    ------
    StructureError
        When the values in different structures fit no common layout.
    """
    return _field_layout(name, Structure, *structures)


def _items(value: Any) -> list[Any]:
    """The entries of a per-member value, one per member."""
    if isinstance(value, np.ndarray):
        return list(value)
    return [value[i] for i in range(len(value))]


def _renumber(value: Any, node_map: Any) -> tuple[Any, ...]:
    """Node-referring entries with ``entry.node`` replaced by ``node_map[entry.node]``."""
    out = []
    for x in value:
        if not dataclasses.is_dataclass(x) or isinstance(x, type):
            raise StructureError(f"cannot renumber the nodes of {x!r}: not a dataclass")
        out.append(dataclasses.replace(x, node=int(node_map[cast(Any, x).node])))
    return tuple(out)


def _node_axis(value: np.ndarray, n: int) -> int:
    """The node axis of a per-node array: the last one of length n (nodes are columns)."""
    return max(k for k, size in enumerate(value.shape) if size == n)


def take_fields(s: Structure, *, members: np.ndarray | None = None,
                nodes: np.ndarray | None = None, node_map: np.ndarray | None = None,
                skip: Sequence[str] = ()) -> dict[str, Any]:
    """The data fields of ``s`` re-indexed for an edited structure (for editing tools).

    Per-member fields take the entries ``members`` (new member k gets the
    value of old member ``members[k]``; kept as they are when ``None``),
    per-node fields the entries ``nodes`` along their node axis, entries
    that refer to nodes (rollers) move to node ``node_map[old]``, global
    fields are kept.  Fields named in ``skip`` (those the caller computes
    itself) and absent fields are left out; the topology and names are
    never included.
    """
    out: dict[str, Any] = {}
    for f in _data_fields():
        value = getattr(s, f.name)
        if f.name in skip or value is None:
            continue
        layout = field_layout(f.name, s)
        if layout == "member" and members is not None:
            value = _take(value, members)
        elif layout == "node" and nodes is not None:
            if isinstance(value, np.ndarray):
                value = np.take(value, nodes, axis=_node_axis(value, s.n_nodes))
            else:
                value = _take(value, nodes)
        elif layout == "node_ref" and node_map is not None:
            value = _renumber(value, node_map)
        out[f.name] = value
    return out


def _same(a: Any, b: Any) -> bool:
    if a is b:
        return True
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return bool(np.array_equal(np.asarray(a), np.asarray(b)))
    try:
        return bool(a == b)
    except (TypeError, ValueError):
        return False


def _label(name: str) -> str:
    return name.replace("_", " ")


# ------------------------------------------------------------- affine maps
def affine(structure: Structure, T: Any = None, t: Any = None) -> Structure:
    r"""Apply the affine node map N -> T N + t 1^T of Sec. 2.4.1.

    A nonsingular :math:`\mathbf T` keeps equilibrium and the force densities
    :math:`\boldsymbol\Sigma` (member forces change with the lengths):

    .. math:: (\mathbf T\mathbf N + \mathbf t\mathbf 1^T)\mathbf C^T\boldsymbol\Sigma\mathbf C
              = \mathbf T(\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C),

    since :math:`\mathbf C\mathbf 1 = \mathbf 0`.  Loads, which a general
    affine map does not preserve, are dropped unless :math:`\mathbf T` is
    orthogonal, in which case they turn with the structure.  The fixed
    directions of rollers map with :math:`\mathbf T^{-T}` (a roller stays on
    the image of its plane or line); axis supports, per-member data and
    names are kept as they are.  Where stiffness and rest length are both
    given, the elastic law (2.6) decides the force densities at the new
    lengths.

    Parameters
    ----------
    structure : Structure
    T : array_like, shape (d, d), optional
        Nonsingular matrix; identity when omitted.
    t : array_like, shape (d,), optional
        Translation; zero when omitted.

    Raises
    ------
    StructureError
        When T has the wrong shape, non-finite entries or is singular
        (condition number above 1e12), or t is not a finite d-vector.

    Examples
    --------
    Example 2.3 (book line 871, with ERRATA 5):

    >>> from tenseg.topologies import planar_cross
    >>> affine(planar_cross(), [[1, 1], [0, 1]], [1, 1]).nodes.tolist()
    [[2.0, 2.0, 0.0, 0.0], [1.0, 2.0, 1.0, 0.0]]
    """
    return _check(structure).affine(T, t)


def _check_supports_kept(s: Structure, T: np.ndarray, what: str) -> None:
    """A partly fixed node (a roller) keeps its meaning only if T keeps its fixed axes."""
    fixed = s.supports
    partial = np.flatnonzero(fixed.any(axis=0) & ~fixed.all(axis=0))
    for i in partial:
        f = fixed[:, i]
        # the span of the fixed axes (and so of the free ones) must be invariant
        if np.abs(T[np.ix_(~f, f)]).max() > 1e-12 or np.abs(T[np.ix_(f, ~f)]).max() > 1e-12:
            raise StructureError(
                f"cannot {what}: node {int(i)} is fixed in only some coordinates, and the map "
                "turns its fixed directions; fix it fully or re-apply its supports after the "
                "map (with_supports)"
            )


def translate(structure: Structure, t: Any) -> Structure:
    r"""Translate every node by ``t``: :math:`\mathbf N \mapsto \mathbf N + \mathbf t\mathbf 1^T`.

    Force densities, supports and loads are unchanged.
    """
    s = _check(structure)
    return affine(s, None, _vector(t, s.dim, "t"))


def rotation_matrix(angle: float, axis: Any = None) -> np.ndarray:
    r"""Rotation by ``angle`` (rad) about ``axis`` (3-D), or in the plane when ``axis`` is None.

    Rodrigues' formula for a unit axis :math:`\mathbf k`:

    .. math:: \mathbf R = \mathbf I + \sin\theta\,\tilde{\mathbf k}
              + (1-\cos\theta)\,\tilde{\mathbf k}^2 .
    """
    if not np.isfinite(angle):
        raise StructureError(f"rotation angle must be finite; got {angle}")
    c, s = np.cos(angle), np.sin(angle)
    if axis is None:
        return np.array([[c, -s], [s, c]])
    k = _vector(axis, 3, "axis")
    norm = np.linalg.norm(k)
    if norm == 0:
        raise StructureError("rotation axis is the zero vector; give a direction")
    k = k / norm
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    R: np.ndarray = np.eye(3) + s * K + (1 - c) * K @ K
    return R


def rotate(structure: Structure, R: Any = None, *, angle: float | None = None,
           axis: Any = None, center: Any = None) -> Structure:
    r"""Rotate a structure about ``center``.

    .. math:: \mathbf n \mapsto \mathbf R(\mathbf n - \mathbf c) + \mathbf c

    Give either a rotation matrix ``R`` (orthogonal, determinant +1) or an
    ``angle`` in radians (with an ``axis`` in 3-D; about z when omitted).
    Loads rotate with the structure; force densities are unchanged.
    """
    s = _check(structure)
    d = s.dim
    if (R is None) == (angle is None):
        raise StructureError("rotate needs exactly one of R= (a matrix) or angle= (radians)")
    if angle is not None:
        if d == 2:
            if axis is not None:
                raise StructureError("a planar structure rotates in its plane; do not give axis")
            Rm = rotation_matrix(angle)
        else:
            Rm = rotation_matrix(angle, (0.0, 0.0, 1.0) if axis is None else axis)
    else:
        Rm = np.asarray(R, dtype=float)
        if Rm.shape != (d, d) or not np.all(np.isfinite(Rm)):
            raise StructureError(f"R must be a finite {d} x {d} matrix; got shape {Rm.shape}")
        if not np.allclose(Rm.T @ Rm, np.eye(d), atol=1e-10) or np.linalg.det(Rm) < 0:
            raise StructureError(
                "R is not a rotation (R^T R = I and det R = +1 are required); use mirror() "
                "for reflections and affine() for general maps"
            )
    _check_supports_kept(s, Rm, "rotate")
    c = np.zeros(d) if center is None else _vector(center, d, "center")
    return affine(s, Rm, c - Rm @ c)


def mirror(structure: Structure, normal: Any, *, point: Any = None) -> Structure:
    r"""Reflect a structure in the plane (line in 2-D) through ``point`` with normal ``normal``.

    .. math:: \mathbf H = \mathbf I - 2\,\frac{\mathbf a\mathbf a^T}{\mathbf a^T\mathbf a},
              \qquad \mathbf n \mapsto \mathbf H(\mathbf n - \mathbf p) + \mathbf p .

    A reflection keeps equilibrium with the same force densities (Sec. 2.4.1,
    :math:`\det\mathbf H = -1 \ne 0`) and reverses handedness: the mirror
    image of a right-handed prism is a left-handed prism.
    """
    s = _check(structure)
    d = s.dim
    a = _vector(normal, d, "normal")
    aa = float(a @ a)
    if aa == 0:
        raise StructureError("mirror normal is the zero vector; give the plane's normal direction")
    H = np.eye(d) - 2.0 * np.outer(a, a) / aa
    _check_supports_kept(s, H, "mirror")
    p = np.zeros(d) if point is None else _vector(point, d, "point")
    return affine(s, H, p - H @ p)


# -------------------------------------------------------------------- dual
def dual(structure: Structure) -> Structure:
    r"""The dual structure (Sec. 2.4.2): bars become strings and strings bars.

    Equilibrium is kept with reversed force densities,
    :math:`\mathbf N \mathbf C^T (-\boldsymbol\Sigma)\mathbf C = \mathbf 0`,
    so the stored force densities change sign.  Per-member data follow
    their members into the new order (the old strings first); bar and
    string names swap.  Loads are reversed with the force densities; other
    per-node data are kept.  Where force density, rest length and stiffness
    (or sections and materials) are all given, the rest lengths are dropped:
    with :math:`-\boldsymbol\Sigma` they would contradict the elastic law
    (2.6), and :attr:`~tenseg.Structure.member_properties` gives the ones
    that agree.  Otherwise ``dual(dual(s))`` gives ``s`` back.
    """
    return _check(structure).dual()


# ------------------------------------------------------------------- merge
def _merge_field(parts: Sequence[Structure], name: str, order: np.ndarray) -> Any:
    """Field ``name`` of the merged structure, following its layout."""
    vals = [getattr(s, name) for s in parts]
    present = [v is not None for v in vals]
    if not any(present):
        return None
    layout = field_layout(name, *parts)
    if layout == "structure":
        if not all(_same(v, vals[0]) for v in vals[1:]):
            k = next(k for k, v in enumerate(vals) if not _same(v, vals[0]))
            raise StructureError(f"cannot merge: structure {k} has another {_label(name)} than "
                                 f"structure 0; give every part the same {_label(name)}")
        return vals[0]
    if name == "loads":
        # a part without loads is unloaded
        return np.hstack([np.zeros((s.dim, s.n_nodes)) if v is None else v
                          for s, v in zip(parts, vals, strict=True)])
    if not all(present):
        if name.endswith("_names"):
            return None
        k = present.index(False)
        raise StructureError(
            f"cannot merge: structure {k} has no {_label(name)} while others do; "
            f"give every part a {_label(name)} (or none)"
        )
    if layout == "node_ref":
        offsets = np.cumsum([0] + [p.n_nodes for p in parts[:-1]])
        return tuple(x for p, v, o in zip(parts, vals, offsets, strict=True)
                     for x in _renumber(v, np.arange(p.n_nodes) + o))
    if layout == "member":
        if all(isinstance(v, np.ndarray) for v in vals):
            return np.concatenate(vals)[order]
        flat = [x for v in vals for x in _items(v)]
        return tuple(flat[i] for i in order)
    if all(isinstance(v, np.ndarray) for v in vals):
        axes = {_node_axis(v, s.n_nodes) for s, v in zip(parts, vals, strict=True)}
        if len(axes) != 1:
            raise StructureError(f"cannot merge: the {_label(name)} of the parts have their "
                                 "nodes along different axes")
        return np.concatenate(vals, axis=axes.pop())
    return tuple(x for v in vals for x in v)


def merge(*structures: Structure | Sequence[Structure]) -> Structure:
    r"""Put several structures together into one, without connecting them.

    Nodes are concatenated in order (node i of part k becomes node
    :math:`o_k + i`, :math:`o_k` the number of nodes before it); members are
    ordered bars of every part, then strings of every part.  Per-member data
    (force density, stiffness, rest length, mass, materials and any other
    per-member field) follow their members, per-node data their nodes; a
    field is kept only when every part has it (mixing raises), and a global
    field only when all parts agree.  Loads missing in some parts are zero
    there; names are kept only when every part has them.  Runs in time
    linear in the total size (one concatenation per array), so 500 prisms
    merge in milliseconds.

    Use :func:`~tenseg.topologies.geometry.merge_coincident_nodes` afterwards
    to join parts that touch.
    """
    items: tuple[Any, ...] = structures
    if len(items) == 1 and isinstance(items[0], list | tuple):
        items = tuple(items[0])
    if not items:
        raise StructureError("merge needs at least one structure")
    parts = [_check(s, f"argument {k} of merge") for k, s in enumerate(items)]
    d = parts[0].dim
    for k, s in enumerate(parts):
        if s.dim != d:
            raise StructureError(
                f"cannot merge: structure {k} is {s.dim}-D but structure 0 is {d}-D"
            )
    n_nodes = np.array([s.n_nodes for s in parts])
    offsets = np.concatenate([[0], np.cumsum(n_nodes)[:-1]])
    nb = np.array([s.n_bars for s in parts])
    ns = np.array([s.n_strings for s in parts])
    bars = np.vstack([s.bars + o for s, o in zip(parts, offsets, strict=True)])
    strings = np.vstack([s.strings + o for s, o in zip(parts, offsets, strict=True)])
    # per-member arrays are stored part by part as [bars_k, strings_k]; reorder to
    # [bars_0, bars_1, ..., strings_0, strings_1, ...]
    m_off = np.concatenate([[0], np.cumsum(nb + ns)[:-1]])
    bar_idx = np.concatenate([np.arange(b) + o for b, o in zip(nb, m_off, strict=True)])
    str_idx = np.concatenate([np.arange(c) + o + b
                              for b, c, o in zip(nb, ns, m_off, strict=True)])
    order = np.concatenate([bar_idx, str_idx]).astype(np.intp)

    def names(attr: str) -> tuple[str, ...] | None:
        vals = [getattr(s, attr) for s in parts]
        return None if any(v is None for v in vals) else tuple(x for v in vals for x in v)

    fields = {f.name: _merge_field(parts, f.name, order) for f in _data_fields()}
    return Structure(
        np.hstack([s.nodes for s in parts]),
        bars=bars,
        strings=strings,
        bar_names=names("bar_names"),
        string_names=names("string_names"),
        **fields,
    )
