r"""Shared machinery of the compressive structures of Chapter 3 (private).

The self-similar generators (T-Bar, D-Bar, Box and their unit-self-similar
columns) are assembled member by member *force*: a bar carries a compressive
force :math:`f \ge 0`, a string a tension :math:`t \ge 0`.  The force
densities follow at the end from the member lengths,
:math:`\sigma_{bar} = -f/\ell` and :math:`\sigma_{string} = t/s`, so that the
book's force formulas appear literally in the generators.

Every structure carries its design load: a compressive force of magnitude
f(l0) at each end node, pointing into the structure, stored as
``Structure.loads`` so that :math:`\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C = \mathbf W`.

Their argument checks (the design case, the angles of the levels, the size cap
:data:`~tenseg.validation.MAX_BARS`) are in :mod:`tenseg.validation`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..structure import Structure

__all__ = ["Assembly", "end_loads", "perpendicular_frames"]


class Assembly:
    """Collects nodes and members (with their forces) level by level, vectorised."""

    def __init__(self, dim: int) -> None:
        self.dim = dim
        self._nodes: list[np.ndarray] = []
        self.n_nodes = 0
        self._bars: list[np.ndarray] = []
        self._bar_force: list[np.ndarray] = []
        self._strings: list[np.ndarray] = []
        self._string_force: list[np.ndarray] = []

    def add_nodes(self, X: ArrayLike) -> np.ndarray:
        """Append the columns of ``X`` (d, k) as nodes; return their indices."""
        X = np.asarray(X, dtype=float).reshape(self.dim, -1)
        idx = np.arange(self.n_nodes, self.n_nodes + X.shape[1])
        self._nodes.append(X)
        self.n_nodes += X.shape[1]
        return idx

    def add_bars(self, i: Any, j: Any, force: Any) -> None:
        """Bars ``i[k] -> j[k]`` with compressive forces ``force`` (N, >= 0)."""
        i, j = np.broadcast_arrays(np.atleast_1d(i), np.atleast_1d(j))
        self._bars.append(np.column_stack([i, j]))
        self._bar_force.append(np.broadcast_to(np.asarray(force, float), i.shape).ravel())

    def add_strings(self, i: Any, j: Any, tension: Any) -> None:
        """Strings ``i[k] -> j[k]`` with tensions ``tension`` (N, >= 0)."""
        i, j = np.broadcast_arrays(np.atleast_1d(i), np.atleast_1d(j))
        self._strings.append(np.column_stack([i, j]))
        self._string_force.append(np.broadcast_to(np.asarray(tension, float), i.shape).ravel())

    @property
    def nodes(self) -> np.ndarray:
        """All nodes so far, (d, n)."""
        return np.hstack(self._nodes) if self._nodes else np.zeros((self.dim, 0))

    def structure(self, loads: np.ndarray | None = None, supports: Any = None,
                  node_names: Sequence[str] | None = None,
                  bar_names: Sequence[str] | None = None,
                  string_names: Sequence[str] | None = None) -> Structure:
        """The Structure, with force densities -f/l (bars) and t/s (strings)."""
        N = self.nodes
        bars = np.vstack(self._bars).astype(np.intp) if self._bars else np.zeros((0, 2), np.intp)
        strings = (np.vstack(self._strings).astype(np.intp) if self._strings
                   else np.zeros((0, 2), np.intp))
        force = np.concatenate(
            [-np.concatenate(self._bar_force) if self._bars else np.zeros(0),
             np.concatenate(self._string_force) if self._strings else np.zeros(0)])
        s = Structure(N, bars=bars, strings=strings, supports=supports, loads=loads,
                      node_names=node_names, bar_names=bar_names, string_names=string_names)
        return s.with_force_density(force / s.lengths)


def end_loads(nodes: np.ndarray, left: Any, right: Any, f: float) -> np.ndarray:
    r"""Compressive loads: ``f`` at each ``left`` node towards +axis, at each ``right`` node back.

    The axis is the first coordinate in the plane and the third in space;
    the loads are :math:`\pm f\,\mathbf e_{axis}`, so they sum to zero.
    """
    W = np.zeros_like(nodes)
    axis = 0 if nodes.shape[0] == 2 else 2
    W[axis, np.atleast_1d(left)] += f
    W[axis, np.atleast_1d(right)] -= f
    return W


def perpendicular_frames(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors e1, e2 (each (d, k)) completing unit directions ``u`` (d, k).

    In the plane e1 is u turned by +90 degrees and e2 = -e1.  In space
    ``(e1, e2, u)`` is right-handed; e1 is built from the coordinate axis
    least aligned with u, so that a bar along z gets e1 = x, e2 = y.
    """
    if u.shape[0] == 2:
        e1 = np.vstack([-u[1], u[0]])
        return e1, -e1
    helper = np.zeros_like(u)
    least = np.argmin(np.abs(u), axis=0)
    helper[least, np.arange(u.shape[1])] = 1.0
    e2 = np.cross(u.T, helper.T).T
    e2 /= np.linalg.norm(e2, axis=0)
    e1 = np.cross(e2.T, u.T).T
    return e1, e2
