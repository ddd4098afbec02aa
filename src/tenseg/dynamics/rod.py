r"""A single rigid rod: mass distributions, moments and equations of motion (Sec. 5.2).

A rod of mass :math:`m > 0` and length :math:`\ell > 0` between the nodes
:math:`\mathbf n_i` and :math:`\mathbf n_j` has the normalised rod vector
:math:`\mathbf b = \ell^{-1}(\mathbf n_j - \mathbf n_i)`, :math:`\|\mathbf b\| = 1`
(5.6, book line 3285), and its points are
:math:`\mathbf v(\mu) = \mu\mathbf n_j + (1-\mu)\mathbf n_i`, :math:`\mu\in[0,1]`
(5.7).  The reference point :math:`\mathbf r = \mathbf v(\sigma)` and
:math:`\eta = \ell(\mu - \sigma)` give :math:`\mathbf v = \mathbf r + \eta\mathbf b`
(5.9).  A mass density :math:`\rho(\mu)` with :math:`\int_0^1\rho\,d\mu = m`
has the moments about :math:`\mathbf r` (book line 3309)

.. math::

    f(\sigma) = \ell^{-1}\int_{-\sigma\ell}^{(1-\sigma)\ell}\rho(\sigma + \eta/\ell)\,\eta\,d\eta,
    \qquad
    J(\sigma) = \ell^{-1}\int_{-\sigma\ell}^{(1-\sigma)\ell}\rho(\sigma + \eta/\ell)\,\eta^2\,d\eta,

and the kinetic energy :math:`T = \tfrac12\dot{\mathbf q}^T(\mathbf J(\sigma)\otimes\mathbf I)
\dot{\mathbf q}` with the kinetic matrix (5.10)-(5.11)

.. math:: \mathbf J(\sigma) = \begin{bmatrix} m & f(\sigma)\\ f(\sigma) & J(\sigma)\end{bmatrix}
          \succeq 0 .

:func:`uniform_rod` (Example 5.1, ERRATA 21: the density is :math:`\rho(\mu) = m`
on :math:`[0, 1]`, not :math:`m/\ell`) and :func:`lumped_rod` (Example 5.2)
build :class:`RodMass` distributions; :meth:`RodMass.moments` gives the
:class:`RodInertia` :math:`(m, f, J)` at a reference point.  The rotational
equations of the free rod are given in both of the book's forms, Newtonian
(5.26)/(5.28) (:func:`newton_b_acceleration`) and Lagrangian (5.30)-(5.32)
(:func:`lagrange_b_acceleration`), and the constrained rod's matrices
(5.49)-(5.50) by :func:`constrained_mass_matrix`,
:func:`constrained_input_matrix` and :func:`constrained_bias`.

Every function works in the plane (:math:`\mathbf b\in\mathbb R^2`) as in space,
except the Newtonian form with explicit torques, which uses cross products.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..validation import check_positive, check_real

__all__ = [
    "RodInertia",
    "RodMass",
    "constrained_acceleration",
    "constrained_bias",
    "constrained_input_matrix",
    "constrained_mass_matrix",
    "kinetic_matrix",
    "lagrange_b_acceleration",
    "lagrange_multiplier",
    "lumped_rod",
    "newton_b_acceleration",
    "projection",
    "skew",
    "uniform_rod",
]

#: Relative tolerance of the definiteness checks: a Schur complement
#: m - f^2/J below this fraction of m counts as zero (rounding of the moments).
PD_RTOL = 1e-12


class RodInertia(NamedTuple):
    r"""The mass moments of a rod about its reference point: :math:`(m, f(\sigma), J(\sigma))`.

    Attributes
    ----------
    m : float
        Mass (kg).
    f : float
        First moment :math:`f(\sigma)` (kg m); 0 when :math:`\mathbf r` is the
        centre of mass.
    J : float
        Second moment :math:`J(\sigma)` (kg m^2).
    """

    m: float
    f: float
    J: float

    def kinetic_matrix(self) -> np.ndarray:
        r"""The 2 x 2 kinetic matrix :math:`\mathbf J(\sigma)` of (5.11)."""
        return kinetic_matrix(self.m, self.f, self.J)

    def is_positive_definite(self, rtol: float = PD_RTOL) -> bool:
        r""":math:`\mathbf J(\sigma)\succ 0`: :math:`J > 0` and the Schur complement
        :math:`m - f^2/J > 0` (5.14, Example 5.1, book line 3354)."""
        return bool(self.J > 0 and self.m > 0
                    and self.m - self.f ** 2 / self.J > rtol * self.m)

    def schur_complement(self) -> float:
        r""":math:`m - f^2/J` (Examples 5.1-5.2); ``nan`` when :math:`J = 0`."""
        return float(self.m - self.f ** 2 / self.J) if self.J > 0 else float("nan")


def kinetic_matrix(m: float, f: float, J: float) -> np.ndarray:
    r"""The kinetic matrix of a rod, (5.11) (book line 3320).

    .. math:: \mathbf J(\sigma) = \begin{bmatrix} m & f\\ f & J\end{bmatrix},
              \qquad T = \tfrac12\dot{\mathbf q}^T(\mathbf J\otimes\mathbf I)\dot{\mathbf q}
              \quad (5.10)
    """
    return np.array([[float(m), float(f)], [float(f), float(J)]])


@dataclass(frozen=True, eq=False)
class RodMass:
    r"""A mass distribution along a rod: uniform (Example 5.1) or lumped masses (Example 5.2).

    Build it with :func:`uniform_rod` or :func:`lumped_rod`.

    Attributes
    ----------
    mass : float
        Total mass m (kg).
    length : float
        Rod length :math:`\ell` (m).
    kind : {"uniform", "lumped"}
    point_masses, positions : numpy.ndarray
        For ``"lumped"``: the masses :math:`m_k` and their positions
        :math:`\mu_k\in[0,1]`; empty for ``"uniform"``.
    """

    mass: float
    length: float
    kind: str
    point_masses: np.ndarray
    positions: np.ndarray

    @property
    def center_of_mass(self) -> float:
        r"""The :math:`\sigma = \int_0^1\rho(\mu)\,\mu\,d\mu / m` of the centre of mass
        (book line 3336: there :math:`f(\sigma) = 0`)."""
        if self.kind == "uniform":
            return 0.5
        return float(self.point_masses @ self.positions / self.mass)

    def moments(self, sigma: float) -> RodInertia:
        r"""The moments :math:`(m, f(\sigma), J(\sigma))` about :math:`\mathbf r=\mathbf v(\sigma)`.

        Uniform (Example 5.1, book line 3340, density :math:`\rho = m`, ERRATA 21):

        .. math:: f(\sigma) = \tfrac12 m\ell(1 - 2\sigma),\qquad
                  J(\sigma) = \tfrac13 m\ell^2(1 - 3\sigma + 3\sigma^2).

        Lumped masses (Example 5.2, book line 3370):

        .. math:: f(\sigma) = \ell\sum_k m_k(\mu_k - \sigma),\qquad
                  J(\sigma) = \ell^2\sum_k m_k(\mu_k - \sigma)^2.

        Parameters
        ----------
        sigma : float
            Reference point, in [0, 1] (0: node i, 1: node j, 1/2: the middle).
        """
        s = check_real("sigma", sigma, low=0.0, high=1.0,
                       hint="the reference point r = v(sigma) on the rod")
        m, ell = self.mass, self.length
        if self.kind == "uniform":
            return RodInertia(m, 0.5 * m * ell * (1.0 - 2.0 * s),
                              m * ell ** 2 * (1.0 - 3.0 * s + 3.0 * s ** 2) / 3.0)
        d = self.positions - s
        return RodInertia(m, float(ell * (self.point_masses @ d)),
                          float(ell ** 2 * (self.point_masses @ d ** 2)))

    def kinetic_matrix(self, sigma: float) -> np.ndarray:
        r"""The kinetic matrix :math:`\mathbf J(\sigma)` (5.11) at the reference point sigma."""
        return self.moments(sigma).kinetic_matrix()

    def is_positive_definite(self, sigma: float) -> bool:
        r""":math:`\mathbf J(\sigma)\succ 0` (Examples 5.1-5.2): always for a uniform rod;
        for lumped masses when they are not all at one point."""
        return self.moments(sigma).is_positive_definite()


def uniform_rod(m: float, l: float) -> RodMass:
    r"""A rod of mass ``m`` spread uniformly over its length ``l`` (Example 5.1, book line 3334).

    The density is :math:`\rho(\mu) = m` on :math:`\mu\in[0,1]` (ERRATA 21: the
    book prints :math:`m\ell^{-1}`, which does not integrate to m).

    >>> rod = uniform_rod(2.0, 3.0)
    >>> rod.moments(0.5)   # f(1/2) = 0, J(1/2) = m l^2 / 12
    RodInertia(m=2.0, f=0.0, J=1.5)
    """
    m = check_positive("m", m, "the rod mass, kg")
    ell = check_positive("l", l, "the rod length, m")
    return RodMass(m, ell, "uniform", np.zeros(0), np.zeros(0))


def lumped_rod(masses: Any, mu: Any, l: float) -> RodMass:
    r"""A rod whose mass is in point masses ``masses`` at positions ``mu`` (Example 5.2).

    :math:`\rho(\mu) = \sum_k m_k\delta(\mu - \mu_k)`, :math:`m_k > 0`,
    :math:`\mu_k\in[0,1]` (book line 3366).

    Parameters
    ----------
    masses : array_like, shape (K,)
        The point masses (kg), each > 0.
    mu : array_like, shape (K,)
        Their positions along the rod, each in [0, 1].
    l : float
        Rod length (m).
    """
    ell = check_positive("l", l, "the rod length, m")
    try:
        mk = np.array(masses, dtype=float).reshape(-1)
        pk = np.array(mu, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise StructureError(f"masses and mu must be numbers; got {masses!r} and {mu!r}") from None
    if mk.size == 0 or mk.shape != pk.shape:
        raise StructureError(
            f"masses ({mk.size}) and mu ({pk.size}) must be non-empty and of one length, one "
            "position per point mass")
    bad = np.flatnonzero(~(np.isfinite(mk) & (mk > 0)))
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"masses[{k}] = {float(mk[k])!r} is outside (0, inf) kg: point masses "
                             "must be positive")
    bad = np.flatnonzero(~(np.isfinite(pk) & (pk >= 0) & (pk <= 1)))
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"mu[{k}] = {float(pk[k])!r} is outside [0, 1]: positions are "
                             "fractions of the rod from node i (0) to node j (1)")
    mk.flags.writeable = False
    pk.flags.writeable = False
    return RodMass(float(mk.sum()), ell, "lumped", mk, pk)


# --------------------------------------------------------------------- single-rod algebra
def _vector(name: str, value: Any, dims: tuple[int, ...] = (2, 3)) -> np.ndarray:
    try:
        v = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be a vector of numbers; got {value!r}") from None
    if v.size not in dims or not np.all(np.isfinite(v)):
        raise StructureError(f"{name} must be a finite vector of length "
                             f"{' or '.join(map(str, dims))}; got {value!r}")
    return v


def _rod_vector(b: Any) -> np.ndarray:
    v = _vector("b", b)
    if not np.any(v):
        raise StructureError("b = 0 is not a rod vector: ||b|| must be > 0 (5.6)")
    return v


def skew(b: Any) -> np.ndarray:
    r"""The cross-product matrix :math:`\tilde{\mathbf b}` of (5.5) (book line 3272),
    :math:`\tilde{\mathbf b}\mathbf f = \mathbf b\times\mathbf f`."""
    v = _vector("b", b, (3,))
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def projection(b: Any) -> np.ndarray:
    r"""The projection
    :math:`\mathbf P(\mathbf b) = \mathbf I - \mathbf b\mathbf b^T/\|\mathbf b\|^2`
    (5.27, book line 3479) onto the plane normal to the rod."""
    v = _rod_vector(b)
    return np.eye(v.size) - np.outer(v, v) / (v @ v)


def newton_b_acceleration(b: Any, bdot: Any, J: float, torque: Any) -> np.ndarray:
    r"""Rotational acceleration of a free rod from its torques, Newtonian form (5.26).

    .. math:: \ddot{\mathbf b} = -(\|\dot{\mathbf b}\|/\|\mathbf b\|)^2\,\mathbf b
              - J^{-1}\,\tilde{\mathbf b}\,\boldsymbol\tau/\|\mathbf b\|^2,
              \qquad \boldsymbol\tau = \sum_i \eta_i\,\tilde{\mathbf b}\,\mathbf f_i,

    the unique solution of (5.53) (book line 3789), :math:`\mathbf r` at the centre of
    mass.  3-D only (torques are cross products).
    """
    bv, bd = _rod_vector(b), _vector("bdot", bdot, (3,))
    tau = _vector("torque", torque, (3,))
    if bv.size != 3:
        raise StructureError("the Newtonian form (5.26) uses torques, defined in 3-D only")
    J = check_positive("J", J, "the rod's second mass moment, kg m^2")
    bb = bv @ bv
    return np.asarray(-(bd @ bd) / bb * bv - np.cross(bv, tau) / (J * bb))


def lagrange_multiplier(b: Any, bdot: Any, J: float, f_b: Any) -> float:
    r"""The Lagrange multiplier of the rod-length constraint, (5.31) and (5.40).

    .. math:: \xi = (\|\dot{\mathbf b}\|/\|\mathbf b\|)^2
              + J^{-1}\mathbf b^T\mathbf f_{\mathbf b}/\|\mathbf b\|^2
    """
    bv = _rod_vector(b)
    bd = _vector("bdot", bdot, (bv.size,))
    fb = _vector("f_b", f_b, (bv.size,))
    J = check_positive("J", J, "the rod's second mass moment, kg m^2")
    bb = bv @ bv
    return float((bd @ bd) / bb + (bv @ fb) / (J * bb))


def lagrange_b_acceleration(b: Any, bdot: Any, J: float, f_b: Any) -> np.ndarray:
    r"""Rotational acceleration of a free rod from its generalized force, (5.30)-(5.32).

    .. math:: \ddot{\mathbf b} = J^{-1}\mathbf f_{\mathbf b} - \xi\mathbf b
              = J^{-1}\mathbf P(\mathbf b)\mathbf f_{\mathbf b}
              - (\|\dot{\mathbf b}\|/\|\mathbf b\|)^2\mathbf b

    with :math:`\xi` of (5.31) (book line 3508), :math:`\mathbf r` at the centre of mass.
    """
    xi = lagrange_multiplier(b, bdot, J, f_b)
    bv = _rod_vector(b)
    return np.asarray(_vector("f_b", f_b) / float(J) - xi * bv)


def _constraint_basis(E: Any, d: int) -> np.ndarray:
    try:
        Em = np.array(E, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"E must be a matrix of numbers; got {E!r}") from None
    if Em.ndim == 1:
        Em = Em.reshape(d, -1) if Em.size % d == 0 and Em.size else Em.reshape(-1, 1)
    if Em.ndim != 2 or Em.shape[0] != d or Em.shape[1] > d or not np.all(np.isfinite(Em)):
        raise StructureError(f"E has shape {Em.shape}; expected ({d}, p) with p <= {d}: an "
                             "orthonormal basis of the directions the reference point may move")
    if not np.allclose(Em.T @ Em, np.eye(Em.shape[1]), atol=1e-10):
        raise StructureError("E must have orthonormal columns (E^T E = I, Sec. 5.4.1)")
    return Em


def constrained_mass_matrix(inertia: RodInertia, b: Any, E: Any) -> np.ndarray:
    r"""The mass matrix :math:`\mathbf M(\mathbf q)` of a constrained rod, (5.50) (book line 3700).

    .. math:: \mathbf M(\mathbf q) = \begin{bmatrix}
              m\mathbf I - f^2J^{-1}\mathbf E^T\mathbf P(\mathbf b)\mathbf E & \mathbf 0\\
              fJ^{-1}\mathbf P(\mathbf b)\mathbf E & \mathbf I\end{bmatrix}

    for :math:`\mathbf q = (\mathbf z, \mathbf b)`,
    :math:`\mathbf r = \mathbf D^\dagger\bar{\mathbf r} + \mathbf E\mathbf z` (5.46).
    Lemma 5.1: nonsingular for every unit :math:`\mathbf b` when :math:`\mathbf J\succ 0`.

    Parameters
    ----------
    inertia : RodInertia
    b : array_like, shape (d,)
    E : array_like, shape (d, p)
        Orthonormal basis of the free directions of :math:`\mathbf r`
        (p = 0: :math:`\mathbf r` fixed, (5.48)).
    """
    bv = _rod_vector(b)
    d = bv.size
    Em = _constraint_basis(E, d)
    m, f, J = (float(v) for v in inertia)
    if not J > 0:
        raise StructureError(f"J = {J!r} is outside (0, inf): M(q) of (5.50) needs J^-1")
    P = projection(bv)
    p = Em.shape[1]
    M = np.zeros((p + d, p + d))
    M[:p, :p] = m * np.eye(p) - f * f / J * (Em.T @ P @ Em)
    M[p:, :p] = f / J * (P @ Em)
    M[p:, p:] = np.eye(d)
    return M


def constrained_input_matrix(inertia: RodInertia, b: Any, E: Any) -> np.ndarray:
    r"""The matrix :math:`\mathbf H(\mathbf q)` of (5.50),
    :math:`\begin{bmatrix}\mathbf I & -fJ^{-1}\mathbf E^T\mathbf P(\mathbf b)\\
    \mathbf 0 & J^{-1}\mathbf P(\mathbf b)\end{bmatrix}`, acting on
    :math:`\mathbf f_{\mathbf q} = (\mathbf E^T\mathbf f_{\mathbf r}, \mathbf f_{\mathbf b})`."""
    bv = _rod_vector(b)
    d = bv.size
    Em = _constraint_basis(E, d)
    _, f, J = (float(v) for v in inertia)
    if not J > 0:
        raise StructureError(f"J = {J!r} is outside (0, inf): H(q) of (5.50) needs J^-1")
    P = projection(bv)
    p = Em.shape[1]
    H = np.zeros((p + d, p + d))
    H[:p, :p] = np.eye(p)
    H[:p, p:] = -f / J * (Em.T @ P)
    H[p:, p:] = P / J
    return H


def constrained_bias(inertia: RodInertia, b: Any, bdot: Any, E: Any) -> np.ndarray:
    r"""The velocity term :math:`\mathbf g(\mathbf q, \dot{\mathbf q})
    = (\|\dot{\mathbf b}\|/\|\mathbf b\|)^2(-f\mathbf E^T\mathbf b,\ \mathbf b)` of (5.50)."""
    bv = _rod_vector(b)
    d = bv.size
    bd = _vector("bdot", bdot, (d,))
    Em = _constraint_basis(E, d)
    f = float(inertia.f)
    w2 = (bd @ bd) / (bv @ bv)
    return np.concatenate([-f * w2 * (Em.T @ bv), w2 * bv])


def constrained_acceleration(inertia: RodInertia, b: Any, bdot: Any, E: Any,
                             f_z: Any, f_b: Any) -> np.ndarray:
    r"""Solve (5.49), :math:`\mathbf M(\mathbf q)\ddot{\mathbf q} + \mathbf g
    = \mathbf H(\mathbf q)\mathbf f_{\mathbf q}`, for :math:`\ddot{\mathbf q}
    = (\ddot{\mathbf z}, \ddot{\mathbf b})` of one rod (a dense reference solve).

    ``f_z`` is :math:`\mathbf E^T\mathbf f_{\mathbf r}` (shape (p,)), ``f_b`` the
    rotational generalized force (shape (d,)).
    """
    bv = _rod_vector(b)
    Em = _constraint_basis(E, bv.size)
    fz = np.array(f_z, dtype=float).reshape(-1)
    if fz.size != Em.shape[1]:
        raise StructureError(f"f_z has {fz.size} entries; expected {Em.shape[1]} (one per "
                             "column of E)")
    fq = np.concatenate([fz, _vector("f_b", f_b, (bv.size,))])
    M = constrained_mass_matrix(inertia, bv, Em)
    rhs = constrained_input_matrix(inertia, bv, Em) @ fq - constrained_bias(inertia, bv, bdot, Em)
    return np.asarray(np.linalg.solve(M, rhs))
