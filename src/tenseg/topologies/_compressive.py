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
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ..errors import StructureError
from ..materials import check_constant as check_constant
from ..structure import Structure
from ..validation import check_int as check_int
from ..validation import check_positive as check_positive

__all__: list[str] = []

CASES = ("loaded", "unloaded")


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


#: Largest number of bars a self-similar generator builds: (2N)^n and (N + 1) 2^n grow
#: so fast that a few more levels exhaust the memory.
MAX_BARS = 2_000_000


def check_order(n: int, bars: Callable[[int], int], what: str) -> None:
    """Refuse an order ``n`` whose structure has more than :data:`MAX_BARS` bars.

    ``bars(k)`` is the number of bars of order k (increasing in k); the message
    names the largest admissible order, without ever forming ``bars(n)`` for a
    huge ``n`` (a (2N)^n with thousands of digits).
    """
    n_max = 0
    while bars(n_max + 1) <= MAX_BARS:
        n_max += 1
    if n_max == 0:
        raise StructureError(f"{what} has {bars(1)} bars already at order 1, more than "
                             f"{MAX_BARS:,}: choose fewer bars per node")
    if n > n_max:
        raise StructureError(
            f"n must be at most {n_max} for {what}; got n = {n} (order {n_max + 1} already "
            f"has {bars(n_max + 1)} bars, more than {MAX_BARS:,}): choose a smaller order")


def check_case(case: str) -> bool:
    """True for the unloaded (prestressed) case, False for the loaded case."""
    if case not in CASES:
        raise StructureError(f"case must be 'loaded' or 'unloaded'; got {case!r}")
    return case == "unloaded"


def check_angles(name: str, value: Any, n: int, lo: float = 0.0, hi: float = math.pi / 2
                 ) -> np.ndarray:
    """One angle per level: a scalar (repeated) or a sequence of length ``n``, in (lo, hi)."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be an angle in radians or a sequence of them; "
                             f"got {value!r}") from None
    if a.ndim == 0:
        a = np.full(n, float(a))
    if a.shape != (n,):
        raise StructureError(f"{name} must be one angle or {n} angles (one per level); "
                             f"got shape {a.shape}")
    bad = np.flatnonzero(~(np.isfinite(a) & (a > lo) & (a < hi)))
    if bad.size:
        k = int(bad[0])
        raise StructureError(
            f"{name}[{k}] (level {k + 1}) is {a[k]:.6g} rad = {math.degrees(a[k]):.6g} deg; "
            f"it must lie strictly between {math.degrees(lo):g} and {math.degrees(hi):g} deg "
            f"({lo:.6g} and {hi:.6g} rad)")
    return a
