r"""Checks before a control run: the states keep the rod constraints, the target is an equilibrium.

Theorem 6.1 assumes that :math:`\mathbf q_d` is an equilibrium of (6.18):
there is :math:`\mathbf u_d \ge \mathbf 0` with :math:`\mathbf H(\mathbf q_d)\boldsymbol\Phi^T
(\mathbf B(\mathbf q_d)\mathbf u_d - \mathbf w) = \mathbf 0` at rest (book line 4063; the
examples also ask :math:`\mathbf u_d \ne \mathbf 0`, line 4083), and
:math:`\|\mathbf b_j\| = 1` for every rod.  :math:`\mathbf H\mathbf t = \mathbf 0` means
:math:`\mathbf t_{\mathbf z} = \mathbf 0` and :math:`\mathbf P(\mathbf b)\mathbf t_{\mathbf b} =
\mathbf 0` per rod (the force along the rod is the rod's own compression, the
multiplier that (6.4) eliminates), so the test is the small linear program

.. math:: \min_{\mathbf u}\ \mathbf 1^T\mathbf u\quad\text{s.t.}\quad
          \mathbf E_j^T\mathbf f_{\mathbf r_j}(\mathbf u) = \mathbf 0,\ \
          \mathbf P(\mathbf b_j)\mathbf f_{\mathbf b_j}(\mathbf u) = \mathbf 0\ \ (j = 1..k),
          \quad \mathbf u \ge \mathbf u_{\min},

with :math:`\mathbf 1^T\mathbf u \ge 1` added when there are no loads (the equations
are then homogeneous and :math:`\mathbf u = \mathbf 0` would pass): the rod-model form
of the prestress LP of the statics (Sec. 2.6), solved by SciPy's HiGHS.  When
it has no solution a second LP finds the least residual
:math:`\min\|\mathbf A\mathbf u - \mathbf b\|_1` over the admissible inputs, which the
error reports.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..dynamics import RodModel
from ..errors import StructureError
from ..structure import Structure
from .affine import AffineDynamics
from .errors import ControlError

__all__ = ["STATE_TOL", "check_state", "equilibrium_inputs", "resolve_state"]

#: Largest admissible :math:`|\|\mathbf b_j\| - 1|` and relative
#: :math:`\mathbf b_j^T\dot{\mathbf b}_j` of a given initial or target state.
STATE_TOL = 1e-9
#: Relative residual of the equilibrium equations below which a target is an equilibrium.
EQUILIBRIUM_RTOL = 1e-8


def resolve_state(model: RodModel, value: Any, name: str) -> np.ndarray:
    r"""A state :math:`(\mathbf q, \dot{\mathbf q})` of the model from what the caller gave.

    ``value`` is a :class:`~tenseg.Structure` of the model's topology (its nodes,
    at rest), a node array (d, n) (at rest), a configuration q (n_q,) (at
    rest) or a state (n_state,).  Node positions must keep every rod length
    and support (:meth:`~tenseg.dynamics.RodModel.initial_state` checks them);
    a state is checked by :func:`check_state`.

    Raises
    ------
    ControlError
        Naming ``name`` ("the target", "the initial state") and what fails.
    """
    nq = model.n_coordinates
    s = model.structure
    if isinstance(value, Structure):
        _same_topology(s, value, name)
        value = value.nodes
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ControlError(f"{name} must be a Structure, a node array ({s.dim}, {s.n_nodes}), "
                           f"a configuration q ({nq},) or a state ({2 * nq},)") from None
    if a.shape == (s.dim, s.n_nodes):
        try:
            return model.initial_state(a)
        except StructureError as exc:
            raise ControlError(f"{name} violates the rod constraints: {exc}") from None
    a = a.reshape(-1)
    if a.size == nq:
        a = np.concatenate([a, np.zeros(nq)])
    if a.size != 2 * nq:
        raise ControlError(f"{name} has {a.size} numbers; give a Structure, nodes ({s.dim}, "
                           f"{s.n_nodes}), q ({nq},) or a state ({2 * nq},)")
    check_state(model, a, name)
    return a


def _same_topology(mine: Structure, other: Structure, name: str) -> None:
    checks = (("dimension", mine.dim, other.dim), ("nodes", mine.n_nodes, other.n_nodes),
              ("bars", mine.n_bars, other.n_bars), ("strings", mine.n_strings, other.n_strings))
    for what, a, b in checks:
        if a != b:
            raise ControlError(f"{name} has a different topology: {b} {what}, the controlled "
                               f"structure {a}; the target must be the same structure moved")
    if not np.array_equal(np.sort(mine.bars, axis=1), np.sort(other.bars, axis=1)):
        raise ControlError(f"{name} has a different topology: its bars join other nodes")
    if not np.array_equal(np.sort(mine.strings, axis=1), np.sort(other.strings, axis=1)):
        raise ControlError(f"{name} has a different topology: its strings join other nodes")
    if not np.array_equal(mine.supports, other.supports) or \
            len(mine.rollers) != len(other.rollers):
        raise ControlError(f"{name} has different supports from the controlled structure")


def check_state(model: RodModel, x: np.ndarray, name: str) -> None:
    r"""Raise when ``x`` is not finite or breaks :math:`\|\mathbf b_j\| = 1`,
    :math:`\mathbf b_j^T\dot{\mathbf b}_j = 0` by more than :data:`STATE_TOL`."""
    if not np.all(np.isfinite(x)):
        raise ControlError(f"{name} is not finite")
    B, Bd = model.rod_coordinates(x)[1], model.rod_velocities(x)[1]
    norm = np.linalg.norm(B, axis=0)
    err = np.abs(norm - 1.0)
    j = int(np.argmax(err))
    label = model.structure.member_label(int(model.rod_bars[j]))
    if err[j] > STATE_TOL:
        raise ControlError(
            f"{name} violates the rod constraint ||b_j|| = 1 (5.6) by {err[j]:.3g} at rod {j} "
            f"({label}, ||b|| = {norm[j]:.9g}); give exact states (rounded printed values are "
            "not, ERRATA 27), e.g. from node positions")
    dot = np.abs(np.einsum("ij,ij->j", B, Bd)) / (np.linalg.norm(Bd, axis=0) + 1e-300)
    j = int(np.argmax(dot))
    if dot[j] > STATE_TOL and np.linalg.norm(Bd[:, j]) > 0:
        label = model.structure.member_label(int(model.rod_bars[j]))
        raise ControlError(f"{name} stretches rod {j} ({label}): b^T bdot / ||bdot|| = "
                           f"{dot[j]:.3g}; rod velocities must keep the rod length")


def _equilibrium_system(dyn: AffineDynamics, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r"""(A, b) of :math:`\mathbf A\mathbf u = \mathbf b`: the forces :math:`\mathbf E^T\mathbf f_r`,
    :math:`\mathbf P\mathbf f_b` of every rod, linear in u, at the configuration of x."""
    kin = dyn.kinematics(x)
    k, m = dyn.n_rods, dyn.n_strings

    def reduced(FQt: np.ndarray) -> np.ndarray:
        parts = []
        for j in range(k):
            parts.append(dyn.E[j].T @ FQt[j])
            ub = kin.unit[j]
            parts.append(FQt[k + j] - ub * (ub @ FQt[k + j]))
        return np.concatenate(parts)

    zero = np.zeros(m)
    b = -reduced(dyn.generalized_forces(kin, zero))
    A = np.empty((b.size, m))
    for i in range(m):  # once per check
        e = zero.copy()
        e[i] = 1.0
        A[:, i] = reduced(dyn.generalized_forces(kin, e)) + b
    return A, b


def equilibrium_inputs(dyn: AffineDynamics, x: np.ndarray, u_min: np.ndarray,
                       name: str = "the target") -> np.ndarray:
    r"""Force densities :math:`\mathbf u_d \ge \mathbf u_{\min}` that hold the configuration of x
    at rest (the least :math:`\mathbf 1^T\mathbf u_d`), by the LP of the module notes.

    Raises
    ------
    ControlError
        When there are none, with the least residual of the equilibrium
        equations (N) and the rod where it is largest.
    """
    from scipy.optimize import linprog  # lazily: SciPy's optimizer only for this check

    A, b = _equilibrium_system(dyn, x)
    m = dyn.n_strings
    scale = max(float(np.abs(A).max(initial=0.0)), 1e-300)
    homogeneous = not np.abs(b).max(initial=0.0) > 1e-12 * scale
    if homogeneous:
        b = np.zeros_like(b)
    a_ub = -np.ones((1, m)) if homogeneous else None
    b_ub = -np.ones(1) if homogeneous else None
    bounds = [(float(lo), None) for lo in u_min]
    res = linprog(np.ones(m), A_ub=a_ub, b_ub=b_ub, A_eq=A, b_eq=b, bounds=bounds,
                  method="highs")
    if res.status == 0:
        u = np.maximum(np.asarray(res.x, dtype=float), u_min)
        resid = float(np.abs(A @ u - b).max(initial=0.0))
        size = scale * float(np.abs(u).sum()) + float(np.abs(b).max(initial=0.0))
        if resid <= EQUILIBRIUM_RTOL * size:
            return u
    raise ControlError(_no_equilibrium(dyn, A, b, u_min, homogeneous, name))


def _no_equilibrium(dyn: AffineDynamics, A: np.ndarray, b: np.ndarray, u_min: np.ndarray,
                    homogeneous: bool, name: str) -> str:
    """The message of a target that no admissible input holds: the least residual, where."""
    from scipy.optimize import linprog

    rows, m = A.shape
    # variables (u, s+, s-): A u - s+ + s- = b, minimise 1^T (s+ + s-)
    c = np.concatenate([np.zeros(m), np.ones(2 * rows)])
    A_eq = np.hstack([A, -np.eye(rows), np.eye(rows)])
    a_ub = np.concatenate([-np.ones(m), np.zeros(2 * rows)])[None, :] if homogeneous else None
    bounds = [(float(lo), None) for lo in u_min] + [(0.0, None)] * (2 * rows)
    res = linprog(c, A_ub=a_ub, b_ub=-np.ones(1) if homogeneous else None, A_eq=A_eq, b_eq=b,
                  bounds=bounds, method="highs")
    floor = "u >= 0, u != 0" if not np.any(u_min) else f"u >= u_min (largest {u_min.max():g} N/m)"
    if res.status != 0:
        return f"{name} is no equilibrium for any string force densities {floor}"
    u = np.asarray(res.x[:m])
    resid = A @ u - b
    worst = np.abs(resid)
    # the rows are rod by rod: (d - c_j) translation rows, then d rotation rows
    ends = np.cumsum([zc.size + dyn.dim for zc, _ in dyn.rod_columns])
    j = int(np.searchsorted(ends, int(np.argmax(worst)), side="right"))
    label = dyn.model.structure.member_label(int(dyn.model.rod_bars[j]))
    per = " per N/m of the total force density" if homogeneous else ""
    return (f"{name} is no equilibrium for any string force densities {floor}: the equilibrium "
            f"equations H Phi^T (B u - w) = 0 keep a residual of at least "
            f"{float(worst.sum()):.3g} N{per} (largest {float(worst.max()):.3g} N at rod {j}, "
            f"{label}); move the target to an equilibrium of the strings (a prestressable "
            "configuration)")
