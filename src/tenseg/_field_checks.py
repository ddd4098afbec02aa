"""The checks of a structure's fields, each run once when the field is set (private).

:class:`~tenseg.Structure` calls these when it is built and when a copy
changes a field (``with_*``, ``replace``): the node matrix, the per-member data
(force density, stiffness, rest length, mass), the materials and sections, and
what the elastic law derives from them.  Each raises
:class:`~tenseg.errors.StructureError` naming the node or member and carrying
the document path of the offending value.  The primitive checks (shapes,
finiteness, ranges) are :mod:`tenseg.validation`'s.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .elastic import MemberProperties
from .errors import StructureError
from .materials import Material
from .sections import Sections
from .validation import (
    check_extent,
    check_magnitudes,
    check_member_signs,
    check_member_values,
    check_prestress_level,
)

__all__ = ["MEMBER_FIELDS", "by_group", "check_affine_map", "check_derived", "check_materials",
           "check_member_field", "check_nodes", "check_sections", "check_zero_lengths",
           "frozen"]

#: The per-member numeric fields, in the order they are checked.
MEMBER_FIELDS = ("force_density", "stiffness", "rest_length", "mass")

_AXES = "xyz"

Label = Callable[[int], str]


def frozen(a: np.ndarray) -> np.ndarray:
    """``a``, made read-only (shared by the structure's copies)."""
    a.flags.writeable = False
    return a


def check_nodes(value: Any, node_label: Label | None = None) -> np.ndarray:
    """The node matrix (d, n), d in {2, 3}, finite and in range, as a read-only C-order array."""
    try:
        # C order whatever the input's layout (a loaded file gives the transpose of a
        # row list): the same numbers then give bit-identical statics results.
        nodes = np.array(value, dtype=float, order="C")
    except (TypeError, ValueError) as exc:
        raise StructureError(f"nodes must be a numeric array of shape (d, n): {exc}",
                             path=("nodes",)) from None
    if nodes.ndim != 2 or nodes.shape[0] not in (2, 3):
        raise StructureError(
            f"nodes has shape {nodes.shape}; expected (d, n) with d = 2 or 3 "
            "(one node per column; transpose a list of points)", path=("nodes",))
    if nodes.shape[1] < 1:
        raise StructureError("a structure needs at least one node", path=("nodes",))
    if np.isfinite(nodes).all():
        check_extent(nodes, node_label)
        return frozen(nodes)
    bad = np.flatnonzero(~np.isfinite(nodes).all(axis=0))
    if bad.size:
        i = int(bad[0])
        c = int(np.flatnonzero(~np.isfinite(nodes[:, i]))[0])
        name = node_label(i) if node_label is not None else f"node {i}"
        raise StructureError(f"{name} has a non-finite coordinate {_AXES[c]} = {nodes[c, i]}",
                             path=("nodes", i))
    return frozen(nodes)


def check_zero_lengths(nodes: np.ndarray, length: np.ndarray, members: np.ndarray,
                       member_label: Label, member_path: Callable[[int], Any]) -> None:
    """Zero-length members, relative to the size of the structure (nanometre models work)."""
    scale = float(np.ptp(nodes, axis=1).max())
    if length.min() > 1e-12 * scale:
        return
    zero = np.flatnonzero(length <= 1e-12 * scale)
    if zero.size:
        k = int(zero[0])
        raise StructureError(
            f"{member_label(k)} has zero length: nodes {members[k].tolist()} "
            "coincide (merge them or move one)", path=member_path(k))


def check_member_field(name: str, value: Any, n_members: int, label: Label
                       ) -> np.ndarray | None:
    """One of :data:`MEMBER_FIELDS`: one finite value per member, in range, signs checked."""
    if value is None:
        return None
    what = name.replace("_", " ")
    try:
        arr = check_member_values(value, n_members, what, label)
    except StructureError as exc:
        raise StructureError(str(exc), path=(name,)) from None
    if name != "force_density":
        check_member_signs(arr, what, label, allow_zero=name == "mass", path=name)
    check_magnitudes(arr, what, label, tiny=name != "force_density", path=name)
    if name == "force_density":
        check_prestress_level(arr, label)
    return frozen(arr)


def check_materials(value: Any, n_members: int, label: Label
                    ) -> tuple[Material | None, ...] | None:
    """One Material (or None) per member, or one for all; each material's constants in range."""
    if value is None:
        return None
    mats = (value,) * n_members if isinstance(value, Material) else tuple(value)
    if len(mats) != n_members:
        raise StructureError(f"materials has {len(mats)} entries; expected {n_members}",
                             path=("materials",))
    if not set(map(type, mats)) <= {Material, type(None)}:
        for k, mat in enumerate(mats):
            if mat is not None and not isinstance(mat, Material):
                raise StructureError(f"material of {label(k)} is not a Material",
                                     path=("materials", k))
    first: dict[int, int] = {}
    for k, mat in enumerate(mats):  # one check per distinct material
        if mat is not None and first.setdefault(id(mat), k) == k:
            for what, const in (("density", mat.density),
                                ("Young's modulus", mat.youngs_modulus),
                                ("yield strength", mat.yield_strength)):
                try:
                    check_magnitudes(np.full(1, const), what,
                                     lambda _, name=mat.name: f"material {name!r}",
                                     tiny=True)
                except StructureError as exc:
                    raise StructureError(f"{exc} (the material of {label(k)})",
                                         path=("materials", k)) from None
    return mats


def check_sections(value: Any, n_members: int, label: Label) -> Sections | None:
    """Cross-sections of every member (:meth:`Sections.of`), radii in range."""
    if value is None:
        return None
    sections = Sections.of(value, n_members, label)
    # before any area (pi r^2) or E A is formed
    check_magnitudes(sections.radius, "section radius", label, tiny=True, path="sections")
    check_magnitudes(sections.inner_radius, "inner section radius", label, tiny=True,
                     path="sections")
    return sections


def check_derived(props: MemberProperties, label: Label) -> None:
    """What the elastic law derived (E A / l0, rho A l, sigma from kappa and l0) stays in range.

    Given values were checked as given; only too large is refused: what the law
    derives is small only where the given values are (a tiny area, or a rest
    length close to the length).
    """
    for name in MEMBER_FIELDS:
        source = props.sources.get(name, "given")
        if source in ("given", "unknown"):
            continue
        # unknown entries are nan (0 here); an overflow to inf is refused as too large
        values = np.nan_to_num(getattr(props, name), nan=0.0)
        check_magnitudes(values, f"{name.replace('_', ' ')} ({source})", label,
                         path="sections" if " A " in f" {source} " else "rest_length")


def check_affine_map(T: Any, t: Any, d: int) -> tuple[np.ndarray, np.ndarray]:
    """The matrix and the shift of an affine node map (Sec. 2.4.1), nonsingular and finite.

    ``None`` stands for the identity and for no shift.
    """
    Tm = np.eye(d) if T is None else np.asarray(T, dtype=float)
    if Tm.shape != (d, d):
        raise StructureError(f"T has shape {Tm.shape}; expected ({d}, {d})")
    if not np.all(np.isfinite(Tm)):
        raise StructureError("T has non-finite entries")
    cond = np.linalg.cond(Tm)
    if not np.isfinite(cond) or cond > 1e12:
        raise StructureError(
            f"T is singular (condition number {cond:.3g}); an affine map must be "
            "nonsingular to keep the structure"
        )
    tv = np.zeros(d) if t is None else np.asarray(t, dtype=float).reshape(-1)
    if tv.shape != (d,) or not np.all(np.isfinite(tv)):
        raise StructureError(f"t must be a finite vector of length {d}")
    return Tm, tv


def by_group(what: str, value: Any, bars: Any, strings: Any, n_bars: int, n_strings: int
             ) -> Any:
    """The argument of ``with_<what>``: ``value`` for all members, or the two groups joined.

    ``what`` is ``"stiffness"``, ``"materials"`` or ``"sections"``; ``bars=`` and
    ``strings=`` give one value (or one per member) for each group, bars first.
    """
    if value is not None:
        if bars is not None or strings is not None:
            raise StructureError(f"give either {what} or bars=/strings=, not both")
        return value
    if bars is None or strings is None:
        raise StructureError(f"with_{what} needs both bars= and strings= (or one {what} "
                             "for all members)")
    if what == "materials":
        return (bars,) * n_bars + (strings,) * n_strings
    if what == "stiffness":
        try:
            kb = np.broadcast_to(np.asarray(bars, dtype=float), (n_bars,))
            ks = np.broadcast_to(np.asarray(strings, dtype=float), (n_strings,))
        except (TypeError, ValueError):
            raise StructureError("bars= and strings= stiffness must be numbers or one per "
                                 "member of the group") from None
        return np.concatenate([kb, ks])
    b = Sections.of(bars, n_bars) if n_bars else None
    s = Sections.of(strings, n_strings) if n_strings else None
    parts = [p for p in (b, s) if p is not None]
    return Sections(np.concatenate([p.radius for p in parts]),
                    np.concatenate([p.inner_radius for p in parts]))
