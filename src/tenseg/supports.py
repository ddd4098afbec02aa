r"""Supports: coordinates fixed along the axes, and oblique rollers.

A support removes the motion of a node along one or more directions; the
support then supplies whatever force along those directions is needed (the
*reaction*).  Two kinds exist:

* **axis supports**, the common case: coordinate x, y or z of a node fixed,
  written ``(node, "xz")`` and stored as a boolean ``(d, n)`` mask;
* **rollers** (:class:`Roller`): a node that may slide on an oblique plane
  (one fixed direction, the plane's normal) or along an oblique line (the
  ``d - 1`` directions normal to the line fixed), or any set of fixed
  directions.

For a node with fixed directions spanned by the orthonormal columns of
:math:`\mathbf F_i \in \mathbb R^{d\times k_i}`, the admissible displacements
are :math:`\mathbf u_i = \mathbf G_i\mathbf z_i` with :math:`\mathbf G_i` an
orthonormal basis of the complement.  Stacking the :math:`\mathbf G_i` of all
nodes gives the *free basis* :math:`\mathbf T` (``d n x n_f``, orthonormal
columns): every statics quantity on the free coordinates is the full one
projected, :math:`\mathbf A_f = \mathbf T^T\mathbf A`,
:math:`\mathbf K_f = \mathbf T^T\mathbf K\mathbf T`,
:math:`\mathbf w_f = \mathbf T^T\operatorname{vec}\mathbf W`, and a free
displacement :math:`\mathbf z` is the nodal one :math:`\mathbf T\mathbf z`.
With axis supports only, :math:`\mathbf T` selects the free coordinates and
the free coordinates are indexed by :attr:`Structure.free_dofs`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import StructureError

__all__ = ["Roller", "parse_supports", "split_supports"]

_AXES = "xyz"


@dataclass(frozen=True, eq=False)
class Roller:
    """A node constrained along oblique directions.

    Parameters
    ----------
    node : int
        0-based node index.
    fixed : array_like, shape (k, d)
        The directions along which the node cannot move (one per row; they
        need not be unit or orthogonal, but must be independent).

    Examples
    --------
    >>> Roller.plane(3, normal=[1.0, 1.0, 0.0]).fixed.shape    # slides on a plane
    (1, 3)
    >>> Roller.line(3, direction=[0.0, 1.0, 1.0]).fixed.shape  # slides along a line
    (2, 3)
    """

    node: int
    fixed: np.ndarray

    def __post_init__(self) -> None:
        node = self.node
        if isinstance(node, bool) or not isinstance(node, int | np.integer):
            raise StructureError(f"roller node {node!r} is not an integer index")
        try:
            F = np.array(self.fixed, dtype=float, ndmin=2)
        except (TypeError, ValueError):
            raise StructureError(
                f"roller on node {node}: fixed directions must be numbers, one direction per "
                f"row; got {self.fixed!r}") from None
        if F.ndim != 2 or F.shape[1] not in (2, 3) or not 1 <= F.shape[0] <= F.shape[1]:
            raise StructureError(
                f"roller on node {node}: fixed directions have shape {F.shape}; expected "
                "(k, d) with d = 2 or 3 and 1 <= k <= d")
        if not np.all(np.isfinite(F)):
            raise StructureError(f"roller on node {node}: fixed directions must be finite")
        sv = np.linalg.svd(F, compute_uv=False)
        if sv[-1] <= 1e-12 * max(sv[0], 1e-300) or sv[0] == 0.0:
            raise StructureError(
                f"roller on node {node}: the fixed directions {F.tolist()} are zero or "
                "dependent; give independent directions")
        F.flags.writeable = False
        object.__setattr__(self, "node", int(node))
        object.__setattr__(self, "fixed", F)

    @classmethod
    def plane(cls, node: int, normal: Any) -> Roller:
        """A node that slides on the plane (line in 2-D) with the given normal."""
        return cls(node, np.atleast_2d(np.asarray(normal, dtype=float)))

    @classmethod
    def line(cls, node: int, direction: Any) -> Roller:
        """A node that slides along a line with the given direction (3-D or 2-D)."""
        try:
            e = np.asarray(direction, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise StructureError(f"roller on node {node}: direction must be numbers") from None
        if e.size not in (2, 3) or not np.all(np.isfinite(e)) or not np.any(e):
            raise StructureError(
                f"roller on node {node}: direction {direction!r} must be a finite nonzero "
                "vector of length 2 or 3")
        # The fixed directions are the complement of the line.
        _, _, Vt = np.linalg.svd(e[None, :])
        return cls(node, Vt[1:])

    @property
    def dim(self) -> int:
        """Spatial dimension of the directions."""
        return int(self.fixed.shape[1])

    def to_dict(self) -> dict[str, Any]:
        """``{"node": i, "fixed": [[...], ...]}`` (the file format's form)."""
        return {"node": self.node, "fixed": self.fixed.tolist()}

    def __repr__(self) -> str:
        return f"Roller(node={self.node}, fixed={self.fixed.tolist()})"


def _roller_from_mapping(node: Any, spec: Mapping[str, Any], k: int) -> Roller:
    keys = set(spec)
    if keys == {"normal"}:
        return Roller.plane(node, spec["normal"])
    if keys == {"line"}:
        return Roller.line(node, spec["line"])
    if keys == {"fixed"}:
        return Roller(node, spec["fixed"])
    raise StructureError(
        f"support {k} on node {node}: a roller is written {{'normal': [...]}} (slides on a "
        f"plane), {{'line': [...]}} (slides along a line) or {{'fixed': [[...]]}}; got "
        f"keys {sorted(keys)}")


def split_supports(spec: Any, dim: int, n_nodes: int) -> tuple[np.ndarray, tuple[Roller, ...]]:
    """Normalise a support specification to an axis mask and a tuple of rollers.

    Parameters
    ----------
    spec : None, bool array (dim, n), mapping or sequence
        ``None``; a boolean array whose ``[c, i]`` entry fixes coordinate c of
        node i; a mapping ``{node: "xyz"}``; or a sequence whose items are
        pairs ``(node, "xz")``, :class:`Roller` objects, or pairs
        ``(node, {"normal": [...]})`` / ``(node, {"line": [...]})`` /
        ``(node, {"fixed": [[...]]})``.
    dim, n_nodes : int

    Returns
    -------
    mask : numpy.ndarray of bool, shape (dim, n)
    rollers : tuple of Roller
        At most one per node (several given for one node are merged).
    """
    fixed = np.zeros((dim, n_nodes), dtype=bool)
    if spec is None:
        return fixed, ()
    if isinstance(spec, np.ndarray) and spec.dtype == bool:
        if spec.shape != (dim, n_nodes):
            raise StructureError(
                f"supports array has shape {spec.shape}; expected ({dim}, {n_nodes}), "
                "one row per coordinate and one column per node", path=("supports",))
        return spec.copy(), ()
    if isinstance(spec, Roller):
        spec = [spec]
    items = spec.items() if isinstance(spec, Mapping) else spec
    allowed = _AXES[:dim]
    rollers: dict[int, list[np.ndarray]] = {}
    try:
        iterator = iter(items)
    except TypeError:
        raise StructureError(
            f"supports must be a list of (node, 'xyz') pairs or Rollers; got {spec!r}",
            path=("supports",)) from None
    for k, item in enumerate(iterator):
        if isinstance(item, Roller):
            node, roller = item.node, item
        else:
            try:
                node, axes = item
            except (TypeError, ValueError):
                raise StructureError(
                    f"support {k} is {item!r}; write it as a pair (node, 'xyz') or a Roller",
                    path=("supports", k)) from None
            roller = None
        if not isinstance(node, int | np.integer) or isinstance(node, bool):
            raise StructureError(f"support {k}: node {node!r} is not an integer index",
                                 path=("supports", k))
        if not 0 <= int(node) < n_nodes:
            raise StructureError(
                f"support {k} names node {node}, but the structure has nodes 0..{n_nodes - 1}",
                path=("supports", k))
        node = int(node)
        if roller is None and isinstance(axes, Mapping):
            roller = _roller_from_mapping(node, axes, k)
        if roller is not None:
            if roller.dim != dim:
                raise StructureError(
                    f"support {k} on node {node}: roller directions are {roller.dim}-D in a "
                    f"{dim}-D structure", path=("supports", k))
            rollers.setdefault(node, []).append(roller.fixed)
            continue
        if not isinstance(axes, str) or not axes or set(axes) - set(allowed):
            raise StructureError(
                f"support {k} on node {node}: {axes!r} must be a non-empty string of the "
                f"letters {allowed!r}", path=("supports", k))
        for ch in axes:
            fixed[allowed.index(ch), node] = True
    out = []
    for node in sorted(rollers):
        F = np.vstack(rollers[node])
        if len(rollers[node]) > 1:
            # merge: an orthonormal basis of all the fixed directions given for the node
            _, sv, Vt = np.linalg.svd(F)
            F = Vt[: int(np.count_nonzero(sv > 1e-12 * sv[0]))]
        out.append(Roller(node, F))
    return fixed, tuple(out)


def parse_supports(spec: Any, dim: int, n_nodes: int) -> np.ndarray:
    """Normalise an axis-support specification to a boolean ``(dim, n)`` array.

    See :func:`split_supports`; rollers are not allowed here.
    """
    mask, rollers = split_supports(spec, dim, n_nodes)
    if rollers:
        raise StructureError("parse_supports takes axis supports only; use split_supports "
                             "for rollers")
    return mask
