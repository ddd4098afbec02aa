r"""Closed forms of the Michell truss's volume and its optimum (Chapter 4, Secs. 4.2-4.5).

Where the member forces are unidirectional (Theorem 4.2,
:func:`michell_sign_pattern`, book line 2798) the yield volume of the Michell
topology of order q is (4.25) (Theorem 4.3): :func:`michell_cost`
:math:`J_q` (:math:`J_q = qJ_1`, Lemma 4.1), :func:`michell_normalized_cost`
:math:`J'_q`, :func:`michell_volume`.  Its optimum over the angles:
:func:`michell_optimal_phi` (4.26), :func:`michell_optimal_beta` (4.33),
:func:`michell_optimal_cost` :math:`J'^*_q`, :func:`michell_total_angle`
:math:`q\phi^*`, :func:`michell_optimum` (all of them),
:func:`michell_overlap_rho` :math:`\rho_\pi` (4.27, ERRATA 20); the limits
:func:`michell_cost_limit` :math:`J'^*_\infty = 2\ln\rho^{-1}` and
:func:`michell_total_angle_limit` :math:`\lim q\phi^* = \ln\rho^{-1}`; the
joint-mass penalty :func:`michell_joint_cost` (ERRATA 18) and its integer
optimum :func:`michell_joint_complexity`.  The geometry and the forces are
in :mod:`tenseg.formulas.michell`; the conventions are that module's.

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.michell` exports every name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import StructureError
from ..materials import STEEL, Material, check_material
from ..results import Result
from ..validation import check_counts, check_int, check_positive, check_real, check_real_values
from .complexity import ComplexityCurve, optimal_complexity
from .michell import (
    _DEG,
    _angle_arrays,
    _check_angles,
    _order,
    _ragged_spirals,
    michell_forces,
)

__all__ = ["MichellOptimum", "MichellSigns", "michell_cost", "michell_cost_limit",
           "michell_joint_complexity", "michell_joint_cost", "michell_normalized_cost",
           "michell_optimal_beta", "michell_optimal_cost", "michell_optimal_phi",
           "michell_optimum", "michell_overlap_rho", "michell_sign_pattern",
           "michell_total_angle", "michell_total_angle_limit", "michell_volume"]


def _rho(rho: Any) -> Any:
    return check_real_values("rho", rho, low=0.0, high=1.0, low_open=True, high_open=True,
                             hint="r_q / r_0, the inverse aspect ratio, in (0, 1)")


def _orders(q: Any, minimum: int = 1) -> Any:
    return check_counts("q", q, minimum, "order of the Michell topology")


def _theta(theta: Any, beta: Any, name: str = "theta") -> Any:
    """Load directions with beta < |theta| < pi - beta (Theorem 4.2, (4.25))."""
    th = check_real_values(name, theta, low=-math.pi, high=math.pi,
                           hint="load direction from the radial line at n_00, rad")
    a = np.abs(th)
    bad = ~((a > beta) & (a < math.pi - beta))
    if np.any(bad):
        k = int(np.flatnonzero(np.ravel(bad))[0])
        t = float(np.ravel(np.broadcast_to(th, np.shape(bad)))[k])
        b = float(np.ravel(np.broadcast_to(beta, np.shape(bad)))[k])
        raise StructureError(
            f"|{name}| = {abs(t) * _DEG:.6g} deg is outside ({b * _DEG:.6g}, "
            f"{180 - b * _DEG:.6g}) deg = (beta, 180 deg - beta): (4.25) holds only where the "
            "member forces are unidirectional (Theorem 4.2); see michell_sign_pattern")
    return th


@dataclass(frozen=True, eq=False)
class MichellSigns(Result):
    r"""Theorem 4.2 for a single load at :math:`\mathbf n_{00}`: which members push, which pull.

    Attributes
    ----------
    q : int
    phi, beta, theta : float
    theorem_applies : bool
        :math:`\beta < |\theta| < \pi - \beta` (the shaded region of Fig. 4.6).
    bending : bool
        Every :math:`t_{ik} f_{ik} < 0` (computed).
    compressed : str
        ``"conjugates"`` (all :math:`t_{ik} > 0`, all :math:`f_{ik} < 0`),
        ``"spirals"`` (the reverse) or ``"mixed"``.
    reference : str
        The pattern compared with: ``"conjugates"`` for :math:`\theta \ge 0`
        (:math:`\beta < \theta < \pi-\beta`), ``"spirals"`` for
        :math:`\theta < 0`.
    changed : tuple of str
        Members whose force does not have the reference sign (names
        ``"m_i_k"``, ``"mbar_i_k"``; a slack member counts as changed).
    spiral, conjugate : numpy.ndarray, shape (q, q)
        :math:`f_{ik}`, :math:`t_{ik}` (N, compression positive, NaN outside
        the triangle).
    """

    q: int
    phi: float
    beta: float
    theta: float
    theorem_applies: bool
    bending: bool
    compressed: str
    reference: str
    changed: tuple[str, ...]
    spiral: np.ndarray
    conjugate: np.ndarray

    def _export(self) -> dict[str, Any]:
        return _ragged_spirals(super()._export(), self)


def michell_sign_pattern(q: int, phi: float, beta: float, theta: float,
                         w: float = 1.0) -> MichellSigns:
    r"""Theorem 4.2 (book line 2798): the sign of every member force, one load at n_00.

    If :math:`\phi > 0`, :math:`0 < \beta < |\theta| < \pi - \beta`,
    :math:`\phi + 2\beta < \pi`, then :math:`t_{ik} f_{ik} < 0` for all
    members; for :math:`\beta < \theta < \pi - \beta` every conjugate
    :math:`\bar{\mathbf m}_{ik}` is in compression (:math:`t_{ik} > 0`) and
    every spiral in tension, for :math:`\beta - \pi < \theta < -\beta` the
    reverse.  Outside that range the signs mix (Example 4.1 for q = 1: both
    members pull for :math:`|\theta| < \beta`, both push for
    :math:`|\theta - \pi| < \beta`); the result names the members whose sign
    differs from the bending pattern of the same sign of :math:`\theta`.

    Parameters
    ----------
    q : int
    phi, beta : float
        Angles (rad), (4.24).
    theta : float
        Load direction from the radial line at n_00 (rad), in [-pi, pi].
    w : float
        Load magnitude (N), > 0 (the signs do not depend on it).

    Returns
    -------
    MichellSigns
    """
    q = _order(q)
    phi, beta = _check_angles(phi, beta, q)
    theta = check_real("theta", theta, low=-math.pi, high=math.pi,
                       hint="load direction from the radial line at n_00, rad")
    f, t = michell_forces(q, phi, beta, theta, w)
    tri = np.add.outer(np.arange(q), np.arange(q)) < q
    scale = max(float(np.abs(f[tri]).max()), float(np.abs(t[tri]).max()))
    tol = 1e-12 * scale
    sf = np.where(f > tol, 1, np.where(f < -tol, -1, 0))[tri]
    st = np.where(t > tol, 1, np.where(t < -tol, -1, 0))[tri]
    bending = bool(np.all(sf * st < 0))
    if bending and np.all(st > 0):
        compressed = "conjugates"
    elif bending and np.all(sf > 0):
        compressed = "spirals"
    else:
        compressed = "mixed"
    reference = "conjugates" if theta >= 0 else "spirals"
    want = 1 if reference == "conjugates" else -1
    ii, kk = np.nonzero(tri)
    changed = tuple([f"m_{i}_{k}" for i, k, s in zip(ii, kk, sf, strict=True) if s != -want]
                    + [f"mbar_{i}_{k}" for i, k, s in zip(ii, kk, st, strict=True) if s != want])
    return MichellSigns(q=q, phi=phi, beta=beta, theta=theta,
                        theorem_applies=beta < abs(theta) < math.pi - beta, bending=bending,
                        compressed=compressed, reference=reference, changed=changed, spiral=f,
                        conjugate=t)


def michell_normalized_cost(q: Any, phi: Any, beta: Any) -> Any:
    r""":math:`J'_q`, the volume index of Sec. 4.5 (book line 2901), vectorised.

    .. math:: J'_q = \frac{J_q}{r_0 w (\bar\lambda+\bar\gamma)\sin|\theta|}
              = \frac{q\sin\phi}{\sin\beta\,\sin(\beta+\phi)}

    Parameters
    ----------
    q : int or array of int
        Order(s), >= 1.
    phi, beta : float or array_like
        Angles (rad) with (4.24); q, phi and beta broadcast.
    """
    q = _orders(q)
    phi, beta = _angle_arrays(phi, beta)
    return q * np.sin(phi) / (np.sin(beta) * np.sin(beta + phi))


def michell_cost(q: Any, phi: Any, beta: Any, *, r0: float = 1.0, w: float = 1.0,
                 theta: Any = math.pi / 2, lambda_bar: float = 1.0,
                 gamma_bar: float = 1.0) -> Any:
    r""":math:`J_q` of Theorem 4.3, (4.25) (book line 2890), vectorised.

    .. math:: J_q = q\,r_0 w (\bar\lambda+\bar\gamma)\frac{\sin|\theta|}{\sin\beta}
              \frac{\sin\phi}{\sin(\beta+\phi)} = q J_1,

    :math:`J_1` of Example 4.2 (line 2864), :math:`J_q = qJ_1` by Lemma 4.1
    (line 3100).  It equals
    :math:`(\bar\lambda+\bar\gamma)\sum_{i+k<q}(t_{ik} - f_{ik})p_{i+k}`, i.e.
    :math:`(\bar\lambda+\bar\gamma)\sum|F|\ell` over all members, only where
    the signs are those of Theorem 4.2: :math:`\beta < |\theta| < \pi-\beta`.

    Parameters
    ----------
    q : int or array of int
    phi, beta : float or array_like
        Angles (rad) with (4.24).
    r0 : float
        Radius of the tip node (m).
    w : float
        Load magnitude (N).
    theta : float or array_like
        Load direction (rad), :math:`\beta < |\theta| < \pi - \beta`.
    lambda_bar, gamma_bar : float
        The yield stresses :math:`\bar\lambda`, :math:`\bar\gamma` of (2.10) (Pa).
    """
    jp = michell_normalized_cost(q, phi, beta)
    r0 = check_positive("r0", r0, "radius of the tip node n_00, m")
    w = check_positive("w", w, "load magnitude, N")
    lb = check_positive("lambda_bar", lambda_bar, "bar yield stress, Pa")
    gb = check_positive("gamma_bar", gamma_bar, "string yield stress, Pa")
    th = _theta(theta, beta)
    return r0 * w * (lb + gb) * np.abs(np.sin(th)) * jp


def michell_volume(q: Any, phi: Any, beta: Any, *, r0: float = 1.0, w: float = 1.0,
                   theta: Any = math.pi / 2, material: Material = STEEL) -> Any:
    r"""Material volume (m^3) of the yield-sized Michell truss, from (4.25).

    Every member of area :math:`|F|/\sigma` (yield, one material for bars
    and strings, :math:`\bar\lambda = \bar\gamma = \sigma`, Sec. 4.4):

    .. math:: V = \frac{1}{\sigma}\sum|F_k|\ell_k = \frac{J_q}{2\sigma^2}
              = \frac{r_0 w\sin|\theta|}{\sigma} J'_q .

    Parameters
    ----------
    q, phi, beta, r0, w, theta
        As :func:`michell_cost`.
    material : Material
        Its yield strength :math:`\sigma` (Pa).
    """
    mat = check_material("material", material)
    return michell_cost(q, phi, beta, r0=r0, w=w, theta=theta) / 2.0 / mat.yield_strength


def _shrink(rho: Any, q: Any) -> tuple[Any, Any]:
    """s = ln(1/rho)/q and x = rho^(1/q) = e^-s."""
    s = -np.log(rho) / q
    return s, np.exp(-s)


def michell_optimal_phi(rho: Any, q: Any) -> Any:
    r""":math:`\phi^*`, the optimal angle (4.26) (book line 2917), vectorised.

    .. math:: \phi^* = \arccos\frac{2}{\rho^{-1/q} + \rho^{1/q}}
              = \arctan\frac{\rho^{-1/q} - \rho^{1/q}}{2}\quad (4.32)

    (computed as :math:`\arctan\sinh(q^{-1}\ln\rho^{-1})`, exact for
    :math:`\rho \to 1`).

    Parameters
    ----------
    rho : float or array_like
        :math:`\rho = r_q/r_0 = a^q`, in (0, 1).
    q : int or array of int
        Order(s), >= 1 (broadcast with rho).
    """
    rho = _rho(rho)
    s, _ = _shrink(rho, _orders(q))
    return np.arctan(np.sinh(s))


def michell_optimal_beta(rho: Any, q: Any) -> Any:
    r""":math:`\beta^* = \arctan\rho^{1/q}` (4.33) (book lines 2935, 3160), vectorised.

    With :math:`\phi^*` it satisfies :math:`\tan\phi^*\tan 2\beta^* = 1`
    (4.28); :math:`\beta^* \to \pi/4` as :math:`q\to\infty`.
    """
    rho = _rho(rho)
    _, x = _shrink(rho, _orders(q))
    return np.arctan(x)


def michell_optimal_cost(rho: Any, q: Any) -> Any:
    r""":math:`J'^*_q = q(\rho^{-1/q} - \rho^{1/q})`, the optimal volume index (line 2940).

    .. math:: J'^*_q = q\rho^{1/q}\sin\phi^*\Big(1 + \frac{1}{\tan^2\beta^*}\Big)
              = q(\rho^{-1/q} - \rho^{1/q}) = 2q\sinh(q^{-1}\ln\rho^{-1}),

    decreasing in q towards :math:`J'^*_\infty = 2\ln\rho^{-1}`
    (:func:`michell_cost_limit`).
    """
    rho = _rho(rho)
    q = _orders(q)
    s, _ = _shrink(rho, q)
    return 2.0 * q * np.sinh(s)


def michell_total_angle(rho: Any, q: Any) -> Any:
    r""":math:`q\phi^*`, the part of the foundation circle used on each side (Fig. 4.8, line 2922).

    Below :math:`\ln\rho^{-1}` (:func:`michell_total_angle_limit`) for every q.
    The optimal truss's bands do not overlap while :math:`q\phi^* < \pi`,
    i.e. :math:`\rho > \rho_\pi` (:func:`michell_overlap_rho`).
    """
    return _orders(q) * michell_optimal_phi(rho, q)


def michell_cost_limit(rho: Any) -> Any:
    r"""The continuum's volume index :math:`J'^*_\infty = 2\ln\rho^{-1}` (book line 2978).

    .. math:: J'^*_\infty = \lim_{q\to\infty} q(\rho^{-1/q} - \rho^{1/q}) = 2\ln\rho^{-1}


    The volume of Michell's continuum (1904): the discrete optimum
    :math:`J'^*_q` exceeds it by the factor :math:`\sinh s/s`,
    :math:`s = q^{-1}\ln\rho^{-1}` (Fig. 4.12).
    """
    return 2.0 * -np.log(_rho(rho))


def michell_total_angle_limit(rho: Any) -> Any:
    r""":math:`\lim_{q\to\infty} q\phi^* = \ln\rho^{-1}` (book lines 2925, 2970).

    At most :math:`\pi` (no overlap for any q) for :math:`\rho \ge e^{-\pi} \approx 0.0432`.
    """
    return -np.log(_rho(rho))


def michell_overlap_rho(q: Any) -> Any:
    r""":math:`\rho_\pi`, the :math:`\rho` at which :math:`q\phi^* = \pi` (4.27) (line 2930).

    .. math:: \rho_\pi = \Big(\frac{1}{\cos(\pi/q)} - \tan(\pi/q)\Big)^q

    solves :math:`1/x - x = 2\tan(\pi/q)`, :math:`x = \rho^{1/q}`.  The book
    says "for :math:`q \ge 2`"; it has a solution only for :math:`q \ge 3`
    (ERRATA 20): :math:`\phi^* < \pi/2` so :math:`q\phi^* < \pi` for q = 1, 2
    whatever :math:`\rho` (at q = 2, :math:`\tan(\pi/2)` is infinite; at q = 1
    the formula's :math:`\rho = 1` is spurious).  The optimal truss of order q
    overlaps itself for :math:`\rho \le \rho_\pi`; :math:`\rho_\pi` rises
    towards :math:`e^{-\pi}` as q grows.

    Parameters
    ----------
    q : int or array of int
        Order(s), >= 3.
    """
    q = check_counts("q", q, 3, "order; rho_pi exists only for q >= 3 (ERRATA 20)")
    x = np.pi / q
    return (1.0 / np.cos(x) - np.tan(x)) ** q


def michell_joint_cost(rho: Any, q: Any, mu: Any) -> Any:
    r""":math:`J^*_{total} = q(\rho^{-1/q} - \rho^{1/q}) + \mu q(q+1)` (Sec. 4.5.2, line 2996).

    The optimal volume index plus a joint volume proportional to the q(q+1)
    members.  The book prints :math:`q(\rho^{1/q} - \rho^{-1/q}) + \mu q(q+1)`,
    whose first term is negative (ERRATA 18); this is the corrected form
    :math:`J'^*_q + \mu q(q+1)` of its own definition.

    Parameters
    ----------
    rho : float or array_like
        In (0, 1).
    q : int or array of int
        Order(s), >= 1.
    mu : float or array_like
        Joint-to-member normalised volume ratio, >= 0.
    """
    mu = check_real_values("mu", mu, low=0.0, hint="joint mass ratio, >= 0")
    q = _orders(q)
    return michell_optimal_cost(rho, q) + mu * q * (q + 1)


def michell_joint_complexity(rho: float, mu: float, *, q_max: int | None = None
                             ) -> ComplexityCurve:
    r"""The optimal order with joint mass: the integer argmin of :math:`J^*_{total}` (Fig. 4.13).

    :func:`~tenseg.formulas.complexity.optimal_complexity` over
    q = 1..``q_max`` of :func:`michell_joint_cost`; the curve's
    ``mass_ratio`` holds :math:`J^*_{total}` (a normalised volume, not a
    mass ratio).  For large q, :math:`J'^*_q \approx 2L + L^3/(3q^2)`,
    :math:`L = \ln\rho^{-1}`, so the optimum is near :math:`(L^3/3\mu)^{1/4}`;
    at :math:`\rho = e^{-\pi}` it is q = 10, 6, 4 for :math:`\mu` = 0.001,
    0.01, 0.05 (book line 3003: "around q = 10", ":math:`q \le 6`").

    Parameters
    ----------
    rho : float
        In (0, 1).
    mu : float
        Joint mass ratio, > 0.
    q_max : int, optional
        Largest order of the curve (default: three times the estimate, at
        least 20).
    """
    rho = float(_rho(rho))
    mu = check_positive("mu", mu, "joint mass ratio: > 0 for a finite optimal order")
    L = -math.log(rho)
    guess = (L**3 / (3 * mu)) ** 0.25
    if q_max is None:
        q_max = max(20, math.ceil(3 * guess))
    q_max = check_int("q_max", q_max, 2, "largest order of the curve")
    return optimal_complexity(lambda q: michell_joint_cost(rho, q, mu), n_max=q_max, n_min=1,
                              formula="J_total = q (rho^(-1/q) - rho^(1/q)) + mu q (q + 1) "
                                      "(Sec. 4.5.2, ERRATA 18); the curve holds J_total, a "
                                      "normalised volume")


@dataclass(frozen=True, eq=False)
class MichellOptimum(Result):
    r"""The optimal Michell truss of order q for :math:`\rho = r_q/r_0` (Sec. 4.5).

    Attributes
    ----------
    rho : float
    q : int
    phi, beta : float
        :math:`\phi^*` (4.26), :math:`\beta^*` (4.33) (rad).
    a, c : float
        (4.2) at the optimum; :math:`a^q = \rho`.
    J_prime : float
        :math:`J'^*_q`.
    J_prime_limit : float
        :math:`J'^*_\infty = 2\ln\rho^{-1}`.
    total_angle : float
        :math:`q\phi^*` (rad).
    total_angle_limit : float
        :math:`\ln\rho^{-1}` (rad).
    overlaps : bool
        :math:`q\phi^* \ge \pi`: the bands overlap (no buildable truss).
    """

    rho: float
    q: int
    phi: float
    beta: float
    a: float
    c: float
    J_prime: float
    J_prime_limit: float
    total_angle: float
    total_angle_limit: float
    overlaps: bool


def michell_optimum(rho: float, q: int) -> MichellOptimum:
    r"""Everything about the optimal truss of order q: (4.26), (4.28), (4.33), :math:`J'^*_q`.

    Minimising :math:`J'_q` under :math:`a^q = \rho` (Sec. 4.7.4, line 3117):
    (4.31) gives :math:`\tan\beta = \sin\phi/(\rho^{-1/q} - \cos\phi)`, so
    :math:`J'_q = q(\rho^{-1/q} + \rho^{1/q} - 2\cos\phi)/\sin\phi`, stationary
    at :math:`\cos\phi^* = 2/(\rho^{-1/q}+\rho^{1/q})`.
    """
    rho = float(_rho(rho))
    q = _order(q)
    phi = float(michell_optimal_phi(rho, q))
    beta = float(michell_optimal_beta(rho, q))
    s = math.sin(beta + phi)
    return MichellOptimum(rho=rho, q=q, phi=phi, beta=beta, a=math.sin(beta) / s,
                          c=math.sin(phi) / s, J_prime=float(michell_optimal_cost(rho, q)),
                          J_prime_limit=float(michell_cost_limit(rho)), total_angle=q * phi,
                          total_angle_limit=float(michell_total_angle_limit(rho)),
                          overlaps=not q * phi < math.pi)
