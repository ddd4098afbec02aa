r"""The compiled core of the rod model: one fused right-hand side and the RK4 loop, in numba.

This module imports :mod:`numba` (the ``fast`` extra); nothing else of tenseg does
at import time, and :mod:`tenseg.dynamics.fast` falls back to the numpy reference
(:mod:`tenseg.dynamics.equations`) when it is missing.  The arrays it works on
are :class:`tenseg.dynamics.packed.Packed` (index arrays and per-copy parameters,
built once per model).

Every array but the index arrays has a last axis of *lanes*: independent
copies of one topology (different states, rest lengths, stiffnesses, masses,
loads) integrated side by side, so that the innermost loops run over the lanes
and compile to SIMD instructions; a single model is one lane.  Indices are
unsigned (``uint64``) so that numba emits no negative-index wraparound, which
would keep LLVM from vectorising the lane loops.

The right-hand side is the book's, fused into one pass per stage
((5.17)-(5.21), (5.37)-(5.40), (5.49)-(5.51)):

1. constrained: :math:`\operatorname{vec}\mathbf Q^T = \mathbf H\mathbf q + \mathbf q_0`
   and :math:`\operatorname{vec}\dot{\mathbf Q}^T = \mathbf H\dot{\mathbf q}` (5.42)
   (free: :math:`\mathbf q = \operatorname{vec}\mathbf Q^T`);
2. the nodes :math:`\mathbf N = \mathbf Q\boldsymbol\Psi^T + \mathbf Y` (5.17), two
   entries of :math:`\boldsymbol\Psi` per node (the rod's :math:`\mathbf r` and
   :math:`\eta\,\mathbf b`, or a point mass);
3. every string :math:`\mathbf s_i = \mathbf n_{b_i} - \mathbf n_{a_i}` (5.18), its
   tension :math:`\max\{0, \kappa_i(\|\mathbf s_i\| - l^0_i) + c\,\dot\ell_i\}` (5.20),
   the damper only while taut, scattered as :math:`\pm\gamma_i\mathbf s_i` onto
   the node forces :math:`\mathbf F = -\mathbf S\boldsymbol\Gamma\mathbf C_S` (5.19);
4. :math:`\mathbf F_{\mathbf Q} = \mathbf F\boldsymbol\Psi + \mathbf F^0_{\mathbf Q}`
   (5.21), the constant part holding the loads and gravity;
5. the accelerations per rod: Theorem 5.1 with (5.40), or the closed form of
   (5.49)-(5.51) (Sherman-Morrison, see :mod:`tenseg.dynamics.model`), and
   :math:`\mathbf f_{\mathbf p}/m_p` per point mass; constrained:
   :math:`\ddot{\mathbf q} = \mathbf H^T\ddot{\mathbf Q}`.

The kernels are compiled per dimension d (2 or 3, a compile-time constant) and per
lane count (one lane, or many), selected by :func:`kernels`, and cached on disk
(``cache=True``): the first run on a machine compiles them (10-30 s), later processes
load them (about 1 s).  They release the GIL (``nogil``): a batch runs its blocks of
lanes on Python threads.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np
from numba import njit

__all__ = ["KERNEL_OPTIONS", "kernels"]

#: numba options of every kernel: compiled once per machine and cached; division by
#: zero gives inf/nan as in numpy (the state check stops such a run) instead of raising,
#: which also lets LLVM vectorise the lane loops; no reference counting (``_nrt``): the
#: kernels allocate nothing (the work arrays come from :func:`work_arrays`), and the
#: counts of the arrays they pass on cost more than the arithmetic of a small structure.
KERNEL_OPTIONS: dict[str, Any] = {"cache": True, "error_model": "numpy", "nogil": True,
                                  "_nrt": False}

_U0 = np.uint64(0)
_U1 = np.uint64(1)
_U2 = np.uint64(2)

# The fields of Packed.dims (uint64): rods, point masses, columns of Q, length of q,
# strings, nodes, constrained (0/1), damped (0/1).
_K, _P, _NC, _NQ, _MS, _N, _CON, _DAMP = range(8)



def kernels(d: int) -> Any:
    """The compiled functions for dimension ``d`` (2 or 3)."""
    return _Kernels(d)


class _Kernels:
    """The kernels with the dimension and the lanes fixed at compile time: each kernel
    takes ``spec = (dd, single)``, ``len(dd) = d`` and ``single`` non-empty for one lane,
    tuples whose lengths numba knows when it compiles (so that the loops over the axes
    unroll, and a single lane runs scalar code), while every function stays at module
    level (a closure over other kernels would not load from the disk cache)."""

    def __init__(self, d: int) -> None:
        self.one = ((0,) * d, (0,))
        self.many = ((0,) * d, ())

    def rhs(self, x: Any, out: Any, l0: Any, P: Any) -> None:
        """One right-hand side of every lane of x into out."""
        buf = work_arrays(P, *x.shape)[0]
        _eval_rhs(x, out, l0, P, buf, self.one if x.shape[1] == 1 else self.many)

    def run(self, x: Any, l0: Any, P: Any, *args: Any) -> int:
        """RK4 steps of one lane (:func:`_run_block`)."""
        return int(_run_block(x, l0, P, work_arrays(P, *x.shape), *args, self.one))

    def run_lanes(self, x: Any, l0: Any, P: Any, *args: Any) -> int:
        """RK4 steps of a block of lanes (:func:`_run_block`; it releases the GIL, so that
        blocks run in parallel on Python threads)."""
        return int(_run_block(x, l0, P, work_arrays(P, *x.shape), *args, self.many))


def work_arrays(P: Any, n_state: int, lanes: int) -> tuple[Any, ...]:
    """The work arrays of the kernels for ``lanes`` lanes: (the right-hand side's (Q of
    the constrained formulation, nodes, node velocities, node forces, F_Q, accelerations,
    stretches), and RK4's stage, state, sum and the state sums)."""
    dims = P.dims
    n = P.Y.shape[-2]  # n d rows
    ncd = int(dims[_NC]) * (n // int(dims[_N]))
    e = np.empty
    buf = (e((2 * ncd, lanes)), e((n, lanes)), e((n, lanes)), e((n, lanes)),
           e((ncd, lanes)), e((ncd, lanes)), e((int(dims[_MS]), lanes)))
    return buf, e((n_state, lanes)), e((n_state, lanes)), e((n_state, lanes)), e(lanes)


@njit(inline="always", **KERNEL_OPTIONS)
def _csr_lanes(indptr: Any, indices: Any, data: Any, src: Any, src0: Any, dst: Any,
               dst0: Any, spec: Any) -> None:
    """dst[dst0 + r] = sum_jj data[jj] src[src0 + indices[jj]], lanes wise."""
    W = _U1 if len(spec[1]) else np.uint64(dst.shape[1])
    for r in range(np.uint64(indptr.shape[0] - 1)):
        for ll in range(W):
            dst[dst0 + r, ll] = 0.0
        for jj in range(indptr[r], indptr[r + _U1]):
            c = src0 + indices[jj]
            for ll in range(W):
                dst[dst0 + r, ll] += data[jj, ll] * src[c, ll]


@njit(inline="always", **KERNEL_OPTIONS)
def _nodes(Z: Any, off: Any, c1: Any, c2: Any, psi1: Any, psi2: Any, Y: Any, N: Any,
          with_y: bool, spec: Any) -> None:
    """N = Q Psi^T (+ Y) from the rows off.. of Z (5.17)."""
    D = np.uint64(len(spec[0]))
    W = _U1 if len(spec[1]) else np.uint64(N.shape[1])
    for i in range(np.uint64(c1.shape[0])):
        a1 = off + c1[i] * D
        a2 = off + c2[i] * D
        for a in range(D):
            row = i * D + a
            for ll in range(W):
                v = psi1[i, ll] * Z[a1 + a, ll] + psi2[i, ll] * Z[a2 + a, ll]
                N[row, ll] = v + Y[row, ll] if with_y else v


@njit(inline="always", **KERNEL_OPTIONS)
def _strings(N: Any, Nd: Any, sa: Any, sb: Any, kappa: Any, l0: Any, damping: Any,
            damped: bool, F: Any, stretch: Any, spec: Any) -> None:
    """The string tensions (5.20) and the node forces F = -S Gamma C_S (5.19)."""
    D = np.uint64(len(spec[0]))
    W = _U1 if len(spec[1]) else np.uint64(F.shape[1])
    for r in range(np.uint64(F.shape[0])):
        for ll in range(W):
            F[r, ll] = 0.0
    for j in range(np.uint64(sa.shape[0])):
        ia = sa[j] * D
        ib = sb[j] * D
        for ll in range(W):
            ss = 0.0
            for a in range(D):
                sv = N[ib + a, ll] - N[ia + a, ll]
                ss += sv * sv
            length = math.sqrt(ss)
            st = length - l0[j, ll]
            stretch[j, ll] = st
            t = kappa[j, ll] * st
            if damped:
                sd = 0.0
                for a in range(D):
                    sd += (N[ib + a, ll] - N[ia + a, ll]) * (Nd[ib + a, ll] - Nd[ia + a, ll])
                t += damping[0, ll] * sd / length
                if not st > 0.0:
                    t = 0.0
            if t < 0.0:
                t = 0.0
            g = t / length
            for a in range(D):
                sv = N[ib + a, ll] - N[ia + a, ll]
                F[ia + a, ll] += g * sv
                F[ib + a, ll] -= g * sv


@njit(inline="always", **KERNEL_OPTIONS)
def _generalized(F: Any, c1: Any, c2: Any, psi1: Any, psi2: Any, FQ0: Any, FQ: Any,
                 spec: Any) -> None:
    """F_Q = F Psi + F_Q0 (5.21), row-major (2k + p, d)."""
    D = np.uint64(len(spec[0]))
    W = _U1 if len(spec[1]) else np.uint64(FQ.shape[1])
    for r in range(np.uint64(FQ.shape[0])):
        for ll in range(W):
            FQ[r, ll] = FQ0[r, ll]
    for i in range(np.uint64(c1.shape[0])):
        a1 = c1[i] * D
        a2 = c2[i] * D
        for a in range(D):
            row = i * D + a
            for ll in range(W):
                FQ[a1 + a, ll] += psi1[i, ll] * F[row, ll]
                FQ[a2 + a, ll] += psi2[i, ll] * F[row, ll]


@njit(inline="always", **KERNEL_OPTIONS)
def _squares(Z: Any, br: Any, vo: Any, ll: Any, D: Any) -> tuple[float, float]:
    """(||b||^2, ||b'||^2) of the rod whose b is at rows br.. of Z (b' at vo + br..)."""
    bb = 0.0
    w2 = 0.0
    for a in range(D):
        b = Z[br + a, ll]
        bd = Z[vo + br + a, ll]
        bb += b * b
        w2 += bd * bd
    return bb, w2


@njit(inline="always", **KERNEL_OPTIONS)
def _free_rods(Z: Any, nq: Any, k: Any, FQ: Any, inv_m: Any, inv_J: Any, out: Any,
              o: Any, spec: Any) -> None:
    """Theorem 5.1: r'' = f_r / m, b'' = f_b / J - xi b with (5.40)."""
    D = np.uint64(len(spec[0]))
    W = _U1 if len(spec[1]) else np.uint64(out.shape[1])
    for j in range(k):
        rr = j * D
        br = (k + j) * D
        for ll in range(W):
            bb, w2 = _squares(Z, br, nq, ll, D)
            bf = 0.0
            for a in range(D):
                bf += Z[br + a, ll] * FQ[br + a, ll]
            xi = w2 / bb + bf * inv_J[j, ll] / bb
            for a in range(D):
                out[o + rr + a, ll] = FQ[rr + a, ll] * inv_m[j, ll]
                out[o + br + a, ll] = FQ[br + a, ll] * inv_J[j, ll] - xi * Z[br + a, ll]


@njit(inline="always", **KERNEL_OPTIONS)
def _constrained_rods(Z: Any, ncd: Any, k: Any, FQ: Any, rp: Any, out: Any,
                      spec: Any) -> None:
    """(5.49)-(5.51) per rod in closed form (module notes of tenseg.dynamics.model)."""
    D = np.uint64(len(spec[0]))
    W = _U1 if len(spec[1]) else np.uint64(out.shape[1])
    DD = D * D
    inv_J, f, f_over_J, alpha, beta, Pi = rp
    for j in range(k):
        rr = j * D
        br = (k + j) * D
        pj = j * DD
        for ll in range(W):
            bb, w2 = _squares(Z, br, ncd, ll, D)
            w2 /= bb
            nb = math.sqrt(bb)
            ufb = 0.0
            for a in range(D):
                ufb += Z[br + a, ll] / nb * FQ[br + a, ll]
            # rho = f_r - (f/J) P f_b + w2 f b, kept in out's r rows for now
            for a in range(D):
                u = Z[br + a, ll] / nb
                pfb = FQ[br + a, ll] - u * ufb
                out[rr + a, ll] = (FQ[rr + a, ll] - f_over_J[j, ll] * pfb
                                   + (w2 * f[j, ll]) * Z[br + a, ll])
            pur = 0.0
            pupu = 0.0
            for a in range(D):
                pu = 0.0
                for c in range(D):
                    pu += Pi[pj + a * D + c, ll] * (Z[br + c, ll] / nb)
                pur += pu * out[rr + a, ll]
                pupu += pu * pu
            coef = beta[j, ll] * pur / (alpha[j, ll] + beta[j, ll] * pupu)
            ug = 0.0
            for a in range(D):  # r'' = (Pi rho - coef Pi u) / alpha, into the b rows first
                pr = 0.0
                pu = 0.0
                for c in range(D):
                    pr += Pi[pj + a * D + c, ll] * out[rr + c, ll]
                    pu += Pi[pj + a * D + c, ll] * (Z[br + c, ll] / nb)
                r2 = (pr - coef * pu) / alpha[j, ll]
                out[br + a, ll] = r2
            for a in range(D):
                r2 = out[br + a, ll]
                out[rr + a, ll] = r2
                g = FQ[br + a, ll] - f[j, ll] * r2
                out[br + a, ll] = g
                ug += Z[br + a, ll] / nb * g
            for a in range(D):
                g = out[br + a, ll] - Z[br + a, ll] / nb * ug
                out[br + a, ll] = g * inv_J[j, ll] - w2 * Z[br + a, ll]


@njit(inline="always", **KERNEL_OPTIONS)
def _rhs(x: Any, out: Any, l0: Any, P: Any, buf: Any, spec: Any) -> None:
    """The state derivative (q', q'') of every lane of x into out."""
    D = np.uint64(len(spec[0]))
    (dims, c1, c2, sa, sb, hp, hi, htp, hti, _, psi1, psi2, Y, kappa, damping, FQ0,
     inv_m, inv_J, f, f_over_J, alpha, beta, inv_mp, Pi, q0, hd, htd) = P
    Zb, N, Nd, F, FQ, acc, stretch = buf
    W = _U1 if len(spec[1]) else np.uint64(x.shape[1])
    k, p, nc, nq = dims[_K], dims[_P], dims[_NC], dims[_NQ]
    ncd = nc * D
    con = dims[_CON] != _U0
    damped = dims[_DAMP] != _U0
    Z = x
    if con:
        _csr_lanes(hp, hi, hd, x, _U0, Zb, _U0, spec)
        for r in range(ncd):
            for ll in range(W):
                Zb[r, ll] += q0[r, ll]
        _csr_lanes(hp, hi, hd, x, nq, Zb, ncd, spec)
        Z = Zb
    _nodes(Z, _U0, c1, c2, psi1, psi2, Y, N, True, spec)
    if damped:
        _nodes(Z, ncd, c1, c2, psi1, psi2, Y, Nd, False, spec)
    _strings(N, Nd, sa, sb, kappa, l0, damping, damped, F, stretch, spec)
    _generalized(F, c1, c2, psi1, psi2, FQ0, FQ, spec)
    for r in range(nq):
        for ll in range(W):
            out[r, ll] = x[nq + r, ll]
    if con:
        _constrained_rods(Z, ncd, k, FQ, (inv_J, f, f_over_J, alpha, beta, Pi), acc,
                          spec)
    else:
        _free_rods(Z, nq, k, FQ, inv_m, inv_J, out, nq, spec)
    dst = acc if con else out
    o = _U0 if con else nq
    for i in range(p):
        for a in range(D):
            row = (_U2 * k + i) * D + a
            for ll in range(W):
                dst[o + row, ll] = FQ[row, ll] * inv_mp[i, ll]
    if con:
        _csr_lanes(htp, hti, htd, acc, _U0, out, nq, spec)


@njit(inline="always", **KERNEL_OPTIONS)
def _norm_b(x: Any, bidx: Any, j: Any, ll: Any, D: Any) -> float:
    """||b_j|| of lane ll, b_j at the rows bidx[j d ..] of x."""
    bb = 0.0
    for a in range(D):
        b = x[bidx[j * D + a], ll]
        bb += b * b
    return math.sqrt(bb)


@njit(inline="always", **KERNEL_OPTIONS)
def _unit_error(x: Any, bidx: Any, k: Any, out: Any, spec: Any) -> None:
    """max_j | ||b_j|| - 1 | per lane (5.6)."""
    D = np.uint64(len(spec[0]))
    W = _U1 if len(spec[1]) else np.uint64(x.shape[1])
    for ll in range(W):
        out[ll] = 0.0
    for j in range(k):
        for ll in range(W):
            e = abs(_norm_b(x, bidx, j, ll, D) - 1.0)
            if not e <= out[ll]:  # nan propagates
                out[ll] = e


@njit(inline="always", **KERNEL_OPTIONS)
def _project(x: Any, bidx: Any, k: Any, nq: Any, spec: Any) -> None:
    """b <- b/||b||, b' <- P(b) b' (5.25), (5.27), as RodModel.project."""
    D = np.uint64(len(spec[0]))
    W = _U1 if len(spec[1]) else np.uint64(x.shape[1])
    for j in range(k):
        for ll in range(W):
            nb = _norm_b(x, bidx, j, ll, D)
            bbd = 0.0
            for a in range(D):
                r = bidx[j * D + a]
                x[r, ll] = x[r, ll] / nb
                bbd += x[r, ll] * x[nq + r, ll]
            for a in range(D):
                r = bidx[j * D + a]
                x[nq + r, ll] -= x[r, ll] * bbd


@njit(inline="always", **KERNEL_OPTIONS)
def _combine(x: Any, kk: Any, acc: Any, st: Any, c: float, stage: int, total: Any,
             spec: Any) -> None:
    """One stage of RK4 in :meth:`RK4.step`'s order: stage 0 starts acc = k1 and
    st = x + c k1; stage 1 adds 2 k and sets st = x + c k; stage 2 adds k4 and sets
    x += c acc, with the sum of each lane's new state in ``total`` (finite or not)."""
    ns = np.uint64(x.shape[0])
    W = _U1 if len(spec[1]) else np.uint64(x.shape[1])
    if stage == 0:
        for r in range(ns):
            for ll in range(W):
                acc[r, ll] = kk[r, ll]
                st[r, ll] = kk[r, ll] * c + x[r, ll]
    elif stage == 1:
        for r in range(ns):
            for ll in range(W):
                acc[r, ll] += kk[r, ll]
                acc[r, ll] += kk[r, ll]
                st[r, ll] = kk[r, ll] * c + x[r, ll]
    else:
        for ll in range(W):
            total[ll] = 0.0
        for r in range(ns):
            for ll in range(W):
                acc[r, ll] += kk[r, ll]
                y = x[r, ll] + acc[r, ll] * c
                x[r, ll] = y
                total[ll] += y


@njit(**KERNEL_OPTIONS)
def _run_block(x: Any, l0: Any, P: Any, work: Any, h: float, nsteps: int, k0: int, n_total: int,
              save_every: int, check_every: int, limit: float, proj: bool,
              prev: Any, events: Any, fail: Any, drift: Any, saved: Any, spec: Any) -> int:
    """RK4 steps k0 + 1 .. k0 + nsteps of every lane of x (in place), as
    :meth:`tenseg.dynamics.integrators.RK4.step` orders them; returns how many states
    went into ``saved`` (every save_every-th step, and step n_total).

    ``prev`` holds each string's slack flag of the previous state; ``events``
    gains the taut -> slack switches seen at each step's first stage.  A lane whose
    state stops being finite (fail code 1) or whose drift exceeds ``limit`` (code 2)
    gets ``fail[:, lane] = (step, code, value)`` and is left out from then on; the loop
    stops when every lane has failed.  ``drift`` is the largest drift projected
    away (``proj``).
    """
    W = _U1 if len(spec[1]) else np.uint64(x.shape[1])
    k, nq, ms = P[0][_K], P[0][_NQ], P[0][_MS]
    buf, kk, st, acc, err = work
    stretch = buf[6]
    n_saved = 0
    alive = 0
    for ll in range(W):
        alive += fail[1, ll] == 0
    for s in range(nsteps):
        if alive == 0:
            break
        step = k0 + s + 1
        for stage in range(4):  # one call site of the right-hand side: inlined once
            _rhs(x if stage == 0 else st, kk, l0, P, buf, spec)
            if stage == 0:
                for j in range(ms):  # the slack switches of the step's start state
                    for ll in range(W):
                        flag = stretch[j, ll] < 0.0
                        if flag and not prev[j, ll] and fail[1, ll] == 0:
                            events[ll] += 1
                        prev[j, ll] = flag
            c = h / 6.0 if stage == 3 else h if stage == 2 else 0.5 * h
            _combine(x, kk, acc, st, c, 2 if stage == 3 else min(stage, 1), err, spec)
        for ll in range(W):
            if fail[1, ll] == 0 and not math.isfinite(err[ll]):
                fail[0, ll], fail[1, ll], fail[2, ll] = step, 1, err[ll]
                alive -= 1
        due = step % save_every == 0 or step == n_total
        if step % check_every == 0 or due:
            _unit_error(x, P[9], k, err, spec)
            for ll in range(W):
                if fail[1, ll] == 0 and not err[ll] <= limit:
                    fail[0, ll], fail[1, ll], fail[2, ll] = step, 2, err[ll]
                    alive -= 1
                elif proj and fail[1, ll] == 0 and err[ll] > drift[ll]:
                    drift[ll] = err[ll]
        if proj:
            _project(x, P[9], k, nq, spec)
        if due:
            for r in range(np.uint64(x.shape[0])):
                for ll in range(W):
                    saved[n_saved, r, ll] = x[r, ll]
            n_saved += 1
    return n_saved


@njit(**KERNEL_OPTIONS)
def _eval_rhs(x: Any, out: Any, l0: Any, P: Any, buf: Any, spec: Any) -> None:
    """One right-hand side of every lane (the callable of tenseg.dynamics.fast.CompiledRHS)."""
    _rhs(x, out, l0, P, buf, spec)


NUMBA_VERSION = numba.__version__
