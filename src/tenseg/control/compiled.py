r"""The fused pass of the closed loop compiled with numba: the same arithmetic, no numpy calls.

:class:`~tenseg.control.fused.FusedLaw` evaluates V, beta, f of Theorem 6.1 and
the accelerations (6.10) in some forty numpy operations per state, each of which
costs a microsecond or more in Python overhead at the sizes of Chapter 6; here
the same steps (the module notes of :mod:`tenseg.control.fused`) run as two
compiled loops over the rods and the strings:

- :func:`law_pass`: :math:`\mathbf z = \mathbf A(\mathbf e, \dot{\mathbf q}) + \mathbf c`
  (CSR), 2V and :math:`\gamma`, per rod the unit vector, :math:`\mathbf T` (the
  Sherman-Morrison solve of (6.10) as one symmetric 2d x 2d matrix), the input-free
  accelerations :math:`\mathbf k` and :math:`\mathbf L\mathbf H^T\mathbf a`, then
  :math:`\mathbf f` (6.20) and :math:`\beta = \gamma + \mathbf w^T\mathbf k`;
- :func:`accelerations`: the accelerations under the inputs u,
  :math:`\ddot{\mathbf q} = \mathbf L^T(\mathbf k - \mathbf T\boldsymbol\Psi^T\mathbf C_S^T
  \operatorname{diag}(\mathbf u)\mathbf S^T)`.

This module imports :mod:`numba` (the ``fast`` extra); :mod:`tenseg.control.fused`
imports it only when a law is built and uses its numpy path where numba is missing
(the same numbers to 1e-12).  The kernels are compiled once per machine and cached
on disk (``cache=True``).  Indices are int64 and every float array float64, so each
kernel has one signature.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, TypeVar, cast

import numpy as np
from numba import njit

__all__ = ["KERNEL_OPTIONS", "accelerations", "law_pass"]

#: numba options of the kernels: compiled once per machine and cached; division as in numpy.
KERNEL_OPTIONS: dict[str, Any] = {"cache": True, "error_model": "numpy"}

_Fn = TypeVar("_Fn", bound=Callable[..., Any])


def _kernel(fn: _Fn) -> _Fn:
    """``fn`` compiled with :data:`KERNEL_OPTIONS` (typed for mypy as ``fn``)."""
    return cast(_Fn, njit(**KERNEL_OPTIONS)(fn))

# The fields of ``dims``: n_q, rods, d, strings, and where z holds B and Bdot, S^T and the
# external forces followed by L w (FusedLaw's pass map).
_NQ, _K, _D, _MS, _AT_B, _AT_S, _AT_R = range(7)
# The columns of ``rod``: beta = f^2/J, alpha^2, alpha beta, g = f/J, 1/J, f.
_BETA, _AA, _AB, _G, _INV_J, _F = range(6)


@_kernel
def _csr_times(ptr: Any, idx: Any, val: Any, v: Any, out: Any) -> None:  # pragma: no cover
    """out += A v for A in CSR."""
    for i in range(out.size):
        s = 0.0
        for p in range(ptr[i], ptr[i + 1]):
            s += val[p] * v[idx[p]]
        out[i] += s


@_kernel
def _rod_operator(u: Any, Pi: Any, Pi_alpha: Any, rod: Any, T: Any, work: Any
                  ) -> None:  # pragma: no cover
    r"""T (2d, 2d) of one rod: [[S, -g S P], [-g P S, P/J + g^2 P S P]], S = Pi/alpha - c Pu Pu^T
    (``work``: scratch of shape (4, d, d))."""
    d = u.size
    Pu = work[0, 0]
    for i in range(d):
        Pu[i] = 0.0
        for j in range(d):
            Pu[i] += Pi[i, j] * u[j]
    s = 0.0
    for i in range(d):
        s += Pu[i] * Pu[i]
    c = rod[_BETA] / (rod[_AA] + rod[_AB] * s)
    g, inv_J = rod[_G], rod[_INV_J]
    S, P, SP = work[1], work[2], work[3]
    for i in range(d):
        for j in range(d):
            S[i, j] = Pi_alpha[i, j] - c * Pu[i] * Pu[j]
            P[i, j] = (1.0 if i == j else 0.0) - u[i] * u[j]
    for i in range(d):
        for j in range(d):
            SP[i, j] = 0.0
            for m in range(d):
                SP[i, j] += S[i, m] * P[m, j]
    for i in range(d):
        for j in range(d):
            PSP = 0.0
            for m in range(d):
                PSP += P[i, m] * SP[m, j]
            T[i, j] = S[i, j]
            T[i, d + j] = -g * SP[i, j]
            T[d + j, i] = -g * SP[i, j]
            T[d + i, d + j] = P[i, j] * inv_J + g * g * PSP


@_kernel
def law_pass(x: Any, x_d: Any, A_ptr: Any, A_idx: Any, A_val: Any, c: Any, dims: Any,
             rod: Any, Pis: Any, CP_ptr: Any, CP_idx: Any, CP_val: Any
             ) -> Any:  # pragma: no cover
    """(V, beta, f, T, k0, S^T) at the state x: the pass of FusedLaw.terms."""
    nq, k, d, ms = dims[_NQ], dims[_K], dims[_D], dims[_MS]
    at_b, at_s, at_r = dims[_AT_B], dims[_AT_S], dims[_AT_R]
    xe = x - x_d
    z = c.copy()
    _csr_times(A_ptr, A_idx, A_val, xe, z)
    twice_V = 0.0
    for i in range(2 * nq):
        twice_V += xe[i] * z[i]
    gamma = 0.0
    for i in range(nq):
        gamma += xe[nq + i] * z[3 * nq + i]
    d2 = 2 * d
    T = np.zeros((k, d2, d2))
    k0 = np.empty((k, d2))
    Ht = np.empty((2 * k, d))
    drift = 0.0
    u = np.empty(d)
    r0 = np.empty(d2)
    work = np.empty((4, d, d))
    for j in range(k):
        B = z[at_b + j * d: at_b + (j + 1) * d]
        Bd = z[at_b + (k + j) * d: at_b + (k + j + 1) * d]
        bb = 0.0
        bdbd = 0.0
        for i in range(d):
            bb += B[i] * B[i]
            bdbd += Bd[i] * Bd[i]
        w2 = bdbd / bb
        norm = math.sqrt(bb)
        for i in range(d):
            u[i] = B[i] / norm
        _rod_operator(u, Pis[0, j], Pis[1, j], rod[j], T[j], work)
        ext = z[at_r + j * d2: at_r + (j + 1) * d2]
        Lw = z[at_r + (k + j) * d2: at_r + (k + j + 1) * d2]
        for i in range(d2):
            r0[i] = ext[i]
        for i in range(d):
            r0[i] += w2 * rod[j, _F] * B[i]
        for m in range(d2):
            s0 = 0.0
            s1 = 0.0
            for i in range(d2):
                s0 += r0[i] * T[j, i, m]
                s1 += Lw[i] * T[j, i, m]
            if m >= d:
                s0 -= w2 * B[m - d]
            k0[j, m] = s0
            Ht[2 * j + m // d, m % d] = s1
            drift += s0 * Lw[m]
    St = z[at_s: at_s + ms * d].reshape((ms, d))
    f = np.empty(ms)
    for i in range(ms):
        s = 0.0
        for a in range(d):
            h = 0.0
            for p in range(CP_ptr[i], CP_ptr[i + 1]):
                h += CP_val[p] * Ht[CP_idx[p], a]
            s += St[i, a] * h
        f[i] = s
    return 0.5 * twice_V, gamma + drift, f, T, k0, St


@_kernel
def accelerations(u: Any, T: Any, k0: Any, St: Any, CPT_ptr: Any, CPT_idx: Any, CPT_val: Any,
                  LT_ptr: Any, LT_idx: Any, LT_val: Any) -> Any:  # pragma: no cover
    """qddot of (6.10) under the inputs u at the pass's state."""
    k, d2 = k0.shape
    d = d2 // 2
    F = np.zeros(k * d2)
    for r in range(2 * k):
        for p in range(CPT_ptr[r], CPT_ptr[r + 1]):
            i = CPT_idx[p]
            w = CPT_val[p] * u[i]
            for a in range(d):
                F[r * d + a] += w * St[i, a]
    acc = np.empty(k * d2)
    for j in range(k):
        for m in range(d2):
            s = 0.0
            for i in range(d2):
                s += F[j * d2 + i] * T[j, i, m]
            acc[j * d2 + m] = k0[j, m] - s
    out = np.zeros(LT_ptr.size - 1)
    _csr_times(LT_ptr, LT_idx, LT_val, acc, out)
    return out
