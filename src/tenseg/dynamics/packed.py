r"""The arrays of the compiled core, built once per model: index arrays and lane parameters.

:func:`pack` turns a :class:`~tenseg.dynamics.model.RodModel` into the flat arrays the
kernels of :mod:`tenseg.dynamics.compiled` take (numpy only; no numba needed here):
the two entries of :math:`\boldsymbol\Psi` in every node's row (5.17), the start and
end node of every string (the -1 and +1 of :math:`\mathbf C_S`, (5.18)), the CSR
arrays of :math:`\mathbf H` and :math:`\mathbf H^T` (5.42) in the constrained
formulation, the positions of the :math:`\mathbf b_j` in q, and the parameters: the
:math:`\eta` of (5.9), :math:`\mathbf Y`, :math:`\kappa`, :math:`l^0`, the damping, the
constant forces (5.21), the mass moments and :math:`\boldsymbol\Pi_j = \mathbf E_j
\mathbf E_j^T`.  The parameters have a last axis of lanes (copies integrated side by
side); :func:`concat` joins the lanes of packs of one topology, :func:`stack` puts them
into blocks of lanes.  (The rest lengths are not in the pack: the kernels take them as
an argument of each call, so that a controller can set them.)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ..errors import StructureError

__all__ = ["INDEX_FIELDS", "LANE_FIELDS", "Packed", "block", "concat", "in_blocks", "pack", "stack"]

#: The index arrays (uint64), shared by every copy of a topology.
INDEX_FIELDS = ("dims", "c1", "c2", "sa", "sb", "hp", "hi", "htp", "hti", "bidx")
#: The parameters, one column per lane.
LANE_FIELDS = ("psi1", "psi2", "Y", "kappa", "damping", "FQ0", "inv_m", "inv_J", "f",
               "f_over_J", "alpha", "beta", "inv_mp", "Pi", "q0", "hd", "htd")


class Packed(NamedTuple):
    """The kernels' arrays of a model (module notes); lane arrays (rows, lanes), or
    (blocks, rows, lanes) after :func:`stack`; the order is the kernels'."""

    dims: np.ndarray
    c1: np.ndarray
    c2: np.ndarray
    sa: np.ndarray
    sb: np.ndarray
    hp: np.ndarray
    hi: np.ndarray
    htp: np.ndarray
    hti: np.ndarray
    bidx: np.ndarray
    psi1: np.ndarray
    psi2: np.ndarray
    Y: np.ndarray
    kappa: np.ndarray
    damping: np.ndarray
    FQ0: np.ndarray
    inv_m: np.ndarray
    inv_J: np.ndarray
    f: np.ndarray
    f_over_J: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    inv_mp: np.ndarray
    Pi: np.ndarray
    q0: np.ndarray
    hd: np.ndarray
    htd: np.ndarray


def _u(a: Any) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(a).reshape(-1), dtype=np.uint64)


def _col(a: Any) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(a, dtype=float).reshape(-1, 1))


def _psi_entries(Psi: sp.csr_matrix) -> tuple[np.ndarray, ...]:
    """(c1, c2, psi1, psi2): the (at most two) entries of each row of Psi; zeros for a
    fixed node (an empty row)."""
    Psi = sp.csr_matrix(Psi)
    n = Psi.shape[0]
    count = np.diff(Psi.indptr)
    if np.any(count > 2):
        raise StructureError("a node of the rod model depends on more than two columns of Q")
    c = np.zeros((n, 2), dtype=np.int64)
    v = np.zeros((n, 2))
    for slot in (0, 1):
        has = count > slot
        at = Psi.indptr[:-1][has] + slot
        c[has, slot] = Psi.indices[at]
        v[has, slot] = Psi.data[at]
    return c[:, 0], c[:, 1], v[:, 0], v[:, 1]


def _string_ends(Cs: sp.csr_matrix) -> tuple[np.ndarray, np.ndarray]:
    """(start, end) node of every string: the -1 and the +1 of its row of C_S."""
    C = sp.coo_matrix(Cs)
    m = C.shape[0]
    start = np.zeros(m, dtype=np.int64)
    end = np.zeros(m, dtype=np.int64)
    start[C.row[C.data < 0]] = C.col[C.data < 0]
    end[C.row[C.data > 0]] = C.col[C.data > 0]
    return start, end


def _csr(M: sp.csr_matrix | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if M is None:
        return _u([0]), _u([]), np.zeros((0, 1))
    M = sp.csr_matrix(M)
    M.sort_indices()
    return _u(M.indptr), _u(M.indices), _col(M.data)


def pack(model: Any) -> Packed:
    """The kernels' arrays of one rod model, one lane.

    ``model`` is a :class:`~tenseg.dynamics.model.RodModel` (its
    :attr:`~tenseg.dynamics.model.RodModel.equations`, ``Psi``, ``Y`` and ``C_s``).
    """
    eq = model.equations
    d, k, p = eq.d, eq.k, eq.p
    c1, c2, v1, v2 = _psi_entries(model.Psi)
    sa, sb = _string_ends(model.C_s)
    n = c1.size
    con = eq.H is not None
    hp, hi, hd = _csr(eq.H)
    htp, hti, htd = _csr(eq.HT)
    dims = _u([k, p, eq.nc, eq.nq, eq.m_s, n, int(con), int(eq.damping > 0)])
    Pi = np.zeros((k, d, d)) if eq.Pi is None else np.asarray(eq.Pi, dtype=float)
    if con and eq.Pi is None:  # every rod free in the constrained formulation: E = I
        Pi = np.broadcast_to(np.eye(d), (k, d, d)).copy()
    return Packed(
        dims=dims, c1=_u(c1), c2=_u(c2), sa=_u(sa), sb=_u(sb), hp=hp, hi=hi, htp=htp,
        hti=hti, bidx=_u(eq.b_idx), psi1=_col(v1), psi2=_col(v2),
        Y=_col(np.asarray(model.Y, dtype=float).T), kappa=_col(eq.kappa), damping=_col(
            [eq.damping]), FQ0=_col(eq.FQ0), inv_m=_col(eq.inv_m), inv_J=_col(eq.inv_J),
        f=_col(eq.f), f_over_J=_col(eq.f_over_J), alpha=_col(eq.alpha), beta=_col(eq.beta),
        inv_mp=_col(eq.inv_mp), Pi=_col(Pi), q0=_col(eq.q0), hd=hd, htd=htd)


def concat(packs: Sequence[Packed]) -> Packed:
    """One pack whose lanes are those of ``packs`` (one topology), side by side.

    Raises
    ------
    StructureError
        Packs of different topologies (their index arrays differ).
    """
    first = packs[0]
    for i, other in enumerate(packs[1:], start=1):
        for name in INDEX_FIELDS:
            a, b = getattr(first, name), getattr(other, name)
            if name == "dims":  # the damped flag may differ: set below where any copy is
                a, b = a[:7], b[:7]
            if not np.array_equal(a, b):
                raise StructureError(
                    f"copy {i} of the batch has another topology than copy 0 ({name} "
                    "differs): a batch integrates copies of one structure (same nodes, "
                    "members, supports and formulation); run the others in a batch of their own")
    out: dict[str, np.ndarray] = {name: getattr(first, name) for name in INDEX_FIELDS}
    for name in LANE_FIELDS:
        out[name] = np.concatenate([getattr(p, name) for p in packs], axis=1)
    if any(int(p.dims[7]) for p in packs):  # damped where any copy is
        out["dims"] = first.dims.copy()
        out["dims"][7] = 1
    return Packed(**out)


def in_blocks(lanes: np.ndarray, width: int) -> np.ndarray:
    """(rows, B) lane columns as (blocks, rows, width), the last block padded with copies
    of the last lane."""
    rows, count = lanes.shape
    blocks = -(-count // width)
    if blocks * width > count:
        lanes = np.concatenate([lanes, np.repeat(lanes[:, -1:], blocks * width - count,
                                                 axis=1)], axis=1)
    return np.ascontiguousarray(lanes.reshape(rows, blocks, width).transpose(1, 0, 2))


def stack(pack_: Packed, width: int) -> Packed:
    """The lane arrays of ``pack_`` (rows, B) in blocks of ``width`` lanes (:func:`in_blocks`)."""
    out: dict[str, np.ndarray] = {name: getattr(pack_, name) for name in INDEX_FIELDS}
    for name in LANE_FIELDS:
        out[name] = in_blocks(getattr(pack_, name), width)
    return Packed(**out)


def block(pack_: Packed, b: int) -> Packed:
    """Block b of a stacked pack (:func:`stack`): index arrays shared, lane arrays (rows,
    lanes)."""
    out: dict[str, np.ndarray] = {name: getattr(pack_, name) for name in INDEX_FIELDS}
    for name in LANE_FIELDS:
        out[name] = getattr(pack_, name)[b]
    return Packed(**out)
