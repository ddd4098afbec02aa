r"""Michell topologies and minimal-volume bending design (Chapter 4, book lines 2591-3230).

The closed forms of Chapter 4 as pure, validated, vectorised functions, the
design of an optimal Michell truss (:func:`michell_design`) and its
cross-validation against the general machinery (:func:`check_michell`).
The generator :func:`tenseg.topologies.michell_topology` builds its
structure from :func:`michell_geometry` and :func:`michell_load_forces`.

Geometry (Sec. 4.1, lines 2597-2680)
    :func:`michell_parameters` (4.2) and its inverse :func:`michell_angles`
    ((4.3)-(4.4)); :func:`michell_geometry`, the topology of order q: nodes
    (4.5)-(4.8), members :math:`\mathbf m_{ik}` (4.7), conjugates (4.9), lengths
    (4.10); :func:`michell_spiral`, one discrete spiral (Definition 4.1);
    :func:`michell_continuous_spiral`, the logarithmic spiral of Sec. 4.7.5.
Statics (Secs. 4.2-4.3, lines 2682-2820)
    :func:`michell_load_forces`, every member force for loads at any nodes by
    the node recursion (4.14)-(4.17), vectorised band by band;
    :func:`michell_band_matrices`, the banded linear recursion
    :math:`\mathbf x_{\alpha+1} = \mathbf A_\alpha\mathbf x_\alpha
    + \mathbf B_\alpha\mathbf u_\alpha` (4.18)-(4.23); :func:`michell_forces`, a single load at
    :math:`\mathbf n_{00}`; :func:`michell_sign_pattern`, Theorem 4.2.
Volume (Secs. 4.4-4.5, lines 2822-3010, 3088-3168)
    :func:`michell_cost` :math:`J_q` (4.25) (:math:`J_q = qJ_1`, Lemma 4.1),
    :func:`michell_normalized_cost` :math:`J'_q`, :func:`michell_volume`;
    the optimum :func:`michell_optimal_phi` (4.26), :func:`michell_optimal_beta`
    (4.33), :func:`michell_optimal_cost` :math:`J'^*_q`,
    :func:`michell_total_angle` :math:`q\phi^*`, :func:`michell_optimum` (all of
    them), :func:`michell_overlap_rho` :math:`\rho_\pi` (4.27, ERRATA 20); the
    limits :func:`michell_cost_limit` :math:`J'^*_\infty = 2\ln\rho^{-1}` and
    :func:`michell_total_angle_limit` :math:`\lim q\phi^* = \ln\rho^{-1}`; the
    joint-mass penalty :func:`michell_joint_cost` (ERRATA 18) and its integer
    optimum :func:`michell_joint_complexity`.

Conventions: complex (phasor) node coordinates as in the book; member forces
:math:`f_{ik}` (spiral :math:`\mathbf m_{ik}`) and :math:`t_{ik}` (conjugate
:math:`\bar{\mathbf m}_{ik}`) positive in *compression* (Example 4.1); the
tension-positive member forces of tenseg are their negatives.  Angles in
radians; ``*_deg`` parameters in degrees.

Misprints met on the way (besides ERRATA 18-20): the last block row of
:math:`\mathbf A_\alpha` in (4.22) reads "J 1" where it is
:math:`[\,0\ \cdots\ 0\ \mathbf J_1]`; the double sums of Sec. 4.4.2 and the
index ranges of Theorem 4.2 ("i <= q, k <= i") stand for :math:`i + k \le q - 1`;
Theorem 4.1 says :math:`\mathbf u_\alpha` holds the loads at radius
:math:`r_\alpha`, (4.21) puts those at :math:`r_{\alpha+1}`; after (4.33)
"which yields (4.29)" means :math:`\beta^* = \arctan\rho^{1/q}`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import StructureError
from ..formulas.michell import (
    _DEG,
    MichellForces,
    MichellGeometry,
    _angle_arrays,
    _check_angles,
    _omega,
    _order,
    _plain,
    _triangle_rows,
    michell_angles,
    michell_forces,
    michell_geometry,
    michell_load_forces,
    michell_node_index,
    michell_node_number,
    michell_parameters,
)
from ..materials import STEEL, Material
from ..results import Result
from ..topologies.michell import michell_topology as _generator
from ..validation import check_int, check_positive, check_real
from ._checks import check_counts, check_material, check_real_values
from .complexity import ComplexityCurve, optimal_complexity
from .family import Family
from .result import DesignResult, MemberGroup
from .verification import DesignCheck

__all__ = [
    "FAMILY",
    "MAX_BUILD_ORDER",
    "MichellForces",
    "MichellGeometry",
    "MichellOptimum",
    "MichellSigns",
    "check_michell",
    "michell_angles",
    "michell_band_matrices",
    "michell_continuous_spiral",
    "michell_cost",
    "michell_cost_limit",
    "michell_design",
    "michell_forces",
    "michell_geometry",
    "michell_joint_complexity",
    "michell_joint_cost",
    "michell_load_forces",
    "michell_node_index",
    "michell_node_number",
    "michell_normalized_cost",
    "michell_optimal_beta",
    "michell_optimal_cost",
    "michell_optimal_phi",
    "michell_optimum",
    "michell_overlap_rho",
    "michell_parameters",
    "michell_sign_pattern",
    "michell_spiral",
    "michell_total_angle",
    "michell_total_angle_limit",
    "michell_volume",
]

#: Largest order whose structure :func:`michell_design` builds (q (q + 1) members).
MAX_BUILD_ORDER = 40


# ---------------------------------------------------------------------------
# Argument checks (private)
# ---------------------------------------------------------------------------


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


# ---------------------------------------------------------------------------
# Geometry (Sec. 4.1)
# ---------------------------------------------------------------------------


def michell_spiral(q: int, phi: float, beta: float, r0: float = 1.0, *, i: int = 0,
                   conjugate: bool = False) -> np.ndarray:
    r"""The nodes of one discrete Michell spiral (Definition 4.1, Fig. 4.1-4.2, line 2609).

    The spiral starting at :math:`\mathbf n_{i0}` runs through
    :math:`\mathbf n_{i0}, \mathbf n_{i1}, \dots, \mathbf n_{i,q-i}`: a Michell
    spiral of order :math:`q - i` whose lines
    :math:`\mathbf m_{ik} = \mathbf n_{ik} - \mathbf n_{i,k+1}` have length
    :math:`p_{i+k}` (4.1); ``conjugate=True`` gives its mirror image
    :math:`\mathbf n_{0i}, \mathbf n_{1i}, \dots` (4.9).

    Parameters
    ----------
    q : int
        Order of the topology, q >= 1.
    phi, beta, r0 : float
        As :func:`michell_geometry`.
    i : int
        Which spiral, 0 <= i <= q (i = q is the single node of order 0).
    conjugate : bool
        The conjugate spiral.

    Returns
    -------
    numpy.ndarray, shape (2, q - i + 1)
        Node coordinates (m) from the start node outwards.
    """
    q = _order(q)
    i = check_int("i", i, 0, f"which spiral, 0 <= i <= q = {q}", maximum=q)
    phi, beta = _check_angles(phi, beta)
    r0 = check_positive("r0", r0, "radius of the tip node n_00, m")
    a, _ = michell_parameters(phi, beta)
    k = np.arange(q - i + 1)
    phase = (i - k) * phi * (-1.0 if conjugate else 1.0)
    z = r0 * a ** (i + k) * np.exp(1j * phase)
    return np.vstack([z.real, z.imag])


def michell_continuous_spiral(beta: float, r0: float = 1.0, *, angle: float,
                              num: int = 200, family: str = "spiral") -> np.ndarray:
    r"""The logarithmic spiral, the limit :math:`q\to\infty` of the discrete ones (Sec. 4.7.5).

    Book lines 3168-3225: the normalised secants of a discrete spiral are
    :math:`(a e^{j\phi} - 1)/c = -e^{-j\beta}`, independent of :math:`\phi`, so
    the continuum curve solves :math:`\dot{\mathbf x} = -e^{-j\beta}\mathbf x/\|\mathbf x\|`,
    :math:`r(s) = r(0) - s\cos\beta`, i.e.

    .. math:: \mathbf x(\psi) = r(0)\, e^{-\psi\cot\beta} e^{j\psi},\qquad
              \bar{\mathbf x}(\eta) = r(0)\, e^{-\eta\cot\beta} e^{-j\eta}.

    The spirals :math:`\mathbf m_{ik}` (phase :math:`(i-k)\phi` falling along
    a spiral, :func:`michell_spiral`) tend to the book's conjugate curve
    :math:`\bar{\mathbf x}(\eta)`; the conjugates :math:`\bar{\mathbf m}_{ik}` to
    :math:`\mathbf x(\psi)`.  A discrete spiral of order q with
    :math:`q\phi` = ``angle`` is compared with this curve on
    :math:`0 \le \eta \le` ``angle``.

    Parameters
    ----------
    beta : float
        Angle between the curve and the radial line (rad), in (0, pi/2).
    r0 : float
        Radius at the start, :math:`r(0)` (m).
    angle : float
        Total angle swept (rad), > 0 (the discrete spiral's :math:`q\phi`).
    num : int
        Number of points, >= 2.
    family : {"spiral", "conjugate"}
        Which family: ``"spiral"`` (:math:`\bar{\mathbf x}`, clockwise like
        :math:`\mathbf n_{00}, \mathbf n_{01}, \dots`) or ``"conjugate"``
        (:math:`\mathbf x`).

    Returns
    -------
    numpy.ndarray, shape (2, num)
        Points (m) from radius r0 inwards.
    """
    beta = check_real("beta", beta, low=0.0, high=math.pi / 2, low_open=True, high_open=True,
                      hint="rad, the angle between the spiral and the radius")
    r0 = check_positive("r0", r0, "radius at the start, m")
    angle = check_positive("angle", angle, "total angle swept, rad")
    num = check_int("num", num, 2, "number of points")
    if family not in ("spiral", "conjugate"):
        raise StructureError(f"family must be 'spiral' or 'conjugate'; got {family!r}")
    psi = np.linspace(0.0, angle, num)
    sign = -1.0 if family == "spiral" else 1.0
    z = r0 * np.exp(-psi / math.tan(beta)) * np.exp(1j * sign * psi)
    return np.vstack([z.real, z.imag])


# ---------------------------------------------------------------------------
# Statics: force propagation (Secs. 4.2-4.3, 4.7.1)
# ---------------------------------------------------------------------------


def michell_band_matrices(alpha: int, phi: float, beta: float,
                          theta: Any = math.pi / 2) -> tuple[np.ndarray, np.ndarray]:
    r"""The matrices of the linear force propagation (4.20)-(4.23), band alpha to alpha + 1.

    Book lines 2760-2786:
    :math:`\mathbf x_{\alpha+1} = \mathbf A_\alpha\mathbf x_\alpha
    + \mathbf B_\alpha\mathbf u_\alpha` with :math:`\mathbf x_\alpha` ordered as (4.18)
    (:meth:`MichellForces.band`), :math:`\mathbf u_\alpha = [w_{\alpha+1,0},
    w_{\alpha,1}, \dots, w_{0,\alpha+1}]^T` the load magnitudes at radius
    :math:`r_{\alpha+1}` (4.21), and with
    :math:`\mathbf J = \boldsymbol\Omega\left[\begin{smallmatrix}0&1\\1&0\end{smallmatrix}\right]
    = [\mathbf J_1\ \mathbf J_2]` (4.23)

    .. math:: \mathbf A_\alpha = \begin{bmatrix}\mathbf J_2 & & & \\ & \mathbf J & & \\
              & & \ddots & \\ & & & \mathbf J\\ & & & \mathbf J_1\end{bmatrix},\qquad
              \mathbf B_\alpha = \operatorname{diag}(\boldsymbol\Phi_{\alpha+1,0},
              \boldsymbol\Phi_{\alpha,1}, \dots, \boldsymbol\Phi_{0,\alpha+1}),

    where each :math:`\mathbf J` spans the columns of :math:`f` of one node and
    :math:`t` of the next (block row k takes :math:`f_{\alpha-k+1,k-1}` and
    :math:`t_{k,\alpha-k}`), and the last block row is :math:`\mathbf J_1`
    (printed "J 1" in (4.22)).

    Parameters
    ----------
    alpha : int
        Band, >= 0.
    phi, beta : float
        Angles (rad), (4.24).
    theta : float or array_like, shape (alpha + 2,)
        Directions :math:`\theta_{ik}` of the loads at the nodes of band
        alpha + 1 from their radial lines (rad), in the order of
        :math:`\mathbf u_\alpha`.

    Returns
    -------
    A : numpy.ndarray, shape (2 (alpha + 2), 2 (alpha + 1))
    B : numpy.ndarray, shape (2 (alpha + 2), alpha + 2)
        For the normalisation :math:`p_{\alpha+1} = 1` of :math:`\boldsymbol\Phi`
        (scale B by :math:`p_{\alpha+1}`).
    """
    alpha = check_int("alpha", alpha, 0, "band index")
    phi, beta = _check_angles(phi, beta)
    th = check_real_values("theta", np.broadcast_to(np.asarray(theta, dtype=float)
                                                    if _plain(theta) else np.nan,
                                                    (alpha + 2,)),
                           hint="load directions of band alpha + 1, rad")
    J = _omega(phi, beta)[:, ::-1]
    A = np.zeros((2 * (alpha + 2), 2 * (alpha + 1)))
    A[0:2, 0] = J[:, 1]                                     # J_2 on t of node 0
    k = np.arange(1, alpha + 1)[:, None, None]              # J on (f of node k-1, t of node k)
    r, c = np.meshgrid(np.arange(2), np.arange(2), indexing="ij")
    A[2 * k + r, 2 * k - 1 + c] = J
    A[2 * alpha + 2:, 2 * alpha + 1] = J[:, 0]              # J_1 on f of the last node
    B = np.zeros((2 * (alpha + 2), alpha + 2))
    node = np.arange(alpha + 2)
    B[2 * node, node] = np.sin(th - beta) / math.sin(2 * beta)
    B[2 * node + 1, node] = -np.sin(th + beta) / math.sin(2 * beta)
    return A, B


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
        # the triangular arrays as ragged rows: JSON has no NaN to pad them with
        data = super()._export()
        data["spiral"] = _triangle_rows(self.spiral)
        data["conjugate"] = _triangle_rows(self.conjugate)
        return data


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


# ---------------------------------------------------------------------------
# Volume (Secs. 4.4-4.5, 4.7.3-4.7.5)
# ---------------------------------------------------------------------------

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

    :func:`~tenseg.design.complexity.optimal_complexity` over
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


# ---------------------------------------------------------------------------
# The design and its check
# ---------------------------------------------------------------------------

def _design_rho(rho: Any, r0: float, rq: Any) -> float:
    if rho is not None and rq is not None:
        raise StructureError("give rho (= r_q / r_0) or rq (with r0), not both")
    if rho is None and rq is None:
        raise StructureError("give rho = r_q / r_0 in (0, 1), or rq (the foundation radius, m, "
                             "with r0)")
    if rho is not None:
        return float(_rho(rho))
    rq = check_positive("rq", rq, "foundation radius r_q, m")
    if not rq < r0:
        raise StructureError(f"rq = {rq:g} m must be below r0 = {r0:g} m: rho = rq / r0 = "
                             f"{rq / r0:g} is outside (0, 1)")
    return rq / r0


def _design_theta(theta_deg: Any, opt: MichellOptimum) -> float:
    deg = check_real("theta_deg", theta_deg, low=-180.0, high=180.0,
                     hint="load direction from the radial line at n_00, deg")
    theta = math.radians(deg)
    b = opt.beta * _DEG
    if not opt.beta < abs(theta) < math.pi - opt.beta:
        signs = michell_sign_pattern(opt.q, opt.phi, opt.beta, theta) \
            if opt.q * opt.phi < math.pi else None
        which = "" if signs is None else (
            f"; at this load {len(signs.changed)} of {opt.q * (opt.q + 1)} members change sign "
            f"({', '.join(signs.changed[:6])}{' ...' if len(signs.changed) > 6 else ''})")
        raise StructureError(
            f"theta_deg = {deg:g} deg: |theta| is outside ({b:.6g}, {180 - b:.6g}) deg = "
            f"(beta*, 180 - beta*), where Theorem 4.2 makes every member force "
            f"unidirectional and (4.25) the volume{which}")
    return theta


def _michell_groups(forces: MichellForces, material: Material) -> tuple[MemberGroup, ...]:
    """One row per band and family: mean force and mean yield mass (both linear in |F|)."""
    q = forces.q
    groups = []
    for F, label in ((forces.spiral, "spirals m_ik"),
                     (forces.conjugate, "conjugates mbar_ik")):
        for alpha in range(q):
            i = np.arange(alpha + 1)
            vals = F[i, alpha - i]
            kind = "bar" if np.all(vals > 0) else "string" if np.all(vals < 0) else "mixed"
            mean = float(np.mean(np.abs(vals)))
            p = float(forces.lengths[alpha])
            area = mean / material.yield_strength
            groups.append(MemberGroup(
                name=f"{label}, i+k = {alpha}", kind=kind, count=alpha + 1,
                length=p, force=mean, radius=math.sqrt(area / math.pi),
                mass=material.density * area * p))
    return tuple(groups)


def michell_design(*, rho: float | None = None, q: int | None = None,
                   joint_mass: float | None = None, r0: float = 1.0, rq: float | None = None,
                   w: float = 1.0, theta_deg: float = 90.0, material: Material = STEEL,
                   n_max: int | None = None, build: bool = True) -> DesignResult:
    r"""The minimal-volume Michell truss for a bending load (Secs. 4.4-4.5, Theorem 4.3).

    A load :math:`w e^{j\theta}` at :math:`\mathbf n_{00}` (radius
    :math:`r_0`) carried to a circular foundation of radius
    :math:`r_q = \rho r_0` by the Michell topology of order q with the
    optimal angles :math:`\phi^*` (4.26) and :math:`\beta^*` (4.33).  Members
    are sized by yield (Sec. 4.4: (4.25) is the yield volume, one material
    for bars and strings): the volume is
    :math:`V = r_0 w\sin|\theta| J'^*_q/\sigma`, the mass :math:`\rho_m V`.
    With ``joint_mass`` :math:`\mu` the order is the integer argmin of
    :math:`J^*_{total} = J'^*_q + \mu q(q+1)` (Sec. 4.5.2, ERRATA 18),
    unless q is given too.  The structure is built
    (:func:`tenseg.topologies.michell_topology`: conjugates bars and spirals
    strings for :math:`\theta > 0`), loaded, its members sized with
    :func:`~tenseg.design.sizing.size_members` (``bars="yield"``) from the
    forces of the recursion (4.14)-(4.17); :func:`check_michell` solves it
    with the general solver instead.

    Parameters
    ----------
    rho : float, optional
        :math:`r_q/r_0`, in (0, 1); or give ``rq``.
    q : int, optional
        Order, >= 1; or give ``joint_mass``.
    joint_mass : float, optional
        :math:`\mu > 0`: choose the order.
    r0 : float
        Radius of the loaded node (m).
    rq : float, optional
        Foundation radius (m), below r0.
    w : float
        Load magnitude (N).
    theta_deg : float
        Load direction from the radial line at n_00 (deg), with
        :math:`\beta^* < |\theta| < 180^\circ - \beta^*` (Theorem 4.2).
    material : Material
        Bars and strings (yield strength, density).
    n_max : int, optional
        Largest order of the joint-mass curve.
    build : bool
        Build and size the structure (when q <= :data:`MAX_BUILD_ORDER`
        and the bands do not overlap).

    Returns
    -------
    DesignResult
        ``n`` = q, ``mass_ratio`` = :math:`J'^*_q` (or :math:`J^*_{total}`
        with joint mass), ``curve`` the :math:`J^*_{total}` curve (None
        without joint mass: :math:`J'^*_q` falls with q towards the
        continuum), ``values``: ``phi``, ``beta`` (rad), ``phi_deg``,
        ``beta_deg``, ``a``, ``c``, ``J_prime``, ``J_prime_limit``,
        ``J_prime_ratio``, ``total_angle`` (rad), ``total_angle_deg``,
        ``total_angle_limit``, ``volume`` (m^3), ``mass`` (kg),
        ``overlap_rho`` (q >= 3), and with joint mass ``optimal_q``,
        ``J_total``.

    Raises
    ------
    StructureError
        rho outside (0, 1) (or rq >= r0), q < 1, neither q nor joint_mass,
        joint_mass <= 0, a load direction outside Theorem 4.2's range
        (naming the members that would change sign), bad material.

    Examples
    --------
    >>> import math
    >>> r = michell_design(rho=math.exp(-math.pi), joint_mass=0.001, build=False)
    >>> r.n, round(r.values["J_prime"], 4)
    (10, 6.3871)
    """
    r0 = check_positive("r0", r0, "radius of the loaded node n_00, m")
    rho_ = _design_rho(rho, r0, rq)
    w = check_positive("w", w, "load magnitude, N")
    mat = check_material("material", material)
    if q is None and joint_mass is None:
        raise StructureError("give q (the order, >= 1) or joint_mass (mu > 0, to choose q)")
    curve = None
    notes: list[str] = []
    if joint_mass is not None:
        mu = check_positive("joint_mass", joint_mass,
                            "joint mass ratio mu: > 0 for a finite optimal order")
        if n_max is not None:
            n_max = check_int("n_max", n_max, 2, "largest order of the J_total curve")
        curve = michell_joint_complexity(rho_, mu, q_max=n_max)
        if q is not None and _order(q) > int(curve.n[-1]):
            curve = michell_joint_complexity(rho_, mu, q_max=_order(q))
        notes.append(f"joint mass mu = {mu:g}: optimal order q* = {curve.optimal_n} of "
                     "J_total = J'_q* + mu q (q + 1) (Sec. 4.5.2; the book prints the first "
                     "term with its sign flipped, ERRATA 18)")
    q_used = curve.optimal_n if q is None and curve is not None else _order(q)
    opt = michell_optimum(rho_, q_used)
    theta = _design_theta(theta_deg, opt)
    volume = r0 * w * abs(math.sin(theta)) * opt.J_prime / mat.yield_strength
    values: dict[str, Any] = {
        "phi": opt.phi, "beta": opt.beta, "phi_deg": opt.phi * _DEG, "beta_deg": opt.beta * _DEG,
        "a": opt.a, "c": opt.c, "J_prime": opt.J_prime, "J_prime_limit": opt.J_prime_limit,
        "J_prime_ratio": opt.J_prime / opt.J_prime_limit, "total_angle": opt.total_angle,
        "total_angle_deg": opt.total_angle * _DEG, "total_angle_limit": opt.total_angle_limit,
        "volume": volume, "mass": mat.density * volume}
    if q_used >= 3:
        values["overlap_rho"] = float(michell_overlap_rho(q_used))
    mass_ratio = opt.J_prime
    if curve is not None:
        values["optimal_q"] = curve.optimal_n
        values["J_total"] = curve.at(q_used)
        mass_ratio = curve.at(q_used)
    notes += [
        f"phi* = {opt.phi * _DEG:.6g} deg (4.26), beta* = arctan(rho^(1/q)) = "
        f"{opt.beta * _DEG:.6g} deg (4.33), tan(phi*) tan(2 beta*) = 1 (4.28)",
        f"J'_q* = q (rho^(-1/q) - rho^(1/q)) = {opt.J_prime:.6g}, "
        f"{opt.J_prime / opt.J_prime_limit:.4g} times the continuum's 2 ln(1/rho) = "
        f"{opt.J_prime_limit:.6g} (Sec. 4.5.1)",
        "members sized by yield, one material for bars and strings (lambda_bar = gamma_bar, "
        "Theorem 4.3): V = r0 w sin|theta| J'_q* / sigma",
        "the member rows give each band's mean force and mass (the forces differ along a band; "
        "the yield mass is linear in the force, so count x mass is the band's mass)"]
    if opt.overlaps:
        notes.append(f"q phi* = {opt.total_angle * _DEG:.6g} deg >= 180 deg: the optimal truss "
                     f"overlaps itself (rho <= rho_pi (4.27)); structure not built")
    elif rho_ <= math.exp(-math.pi):
        notes.append("rho <= e^-pi: the continuum (q -> inf) would overlap (Fig. 4.8)")
    parameters: dict[str, Any] = {"rho": rho_, "q": q_used, "r0": r0, "rq": rho_ * r0, "w": w,
                                  "theta_deg": math.degrees(theta), "material": mat.name}
    if joint_mass is not None:
        parameters["joint_mass"] = float(joint_mass)
    groups: tuple[MemberGroup, ...] = ()
    structure = None
    if not opt.overlaps:
        load = {(0, 0): w * complex(math.cos(theta), math.sin(theta))}
        forces = michell_load_forces(q_used, opt.phi, opt.beta, load, r0=r0)
        groups = _michell_groups(forces, mat)
        if build and q_used <= MAX_BUILD_ORDER:
            from ..topologies.michell import michell_topology
            from .sizing import size_members

            s = michell_topology(q_used, opt.phi, opt.beta, r0, theta=theta, w=w)
            structure = size_members(s, mat, cases=[forces.member_force],
                                     bars="yield").apply(s)
        elif build:
            notes.append(f"structure not built: q = {q_used} > {MAX_BUILD_ORDER} "
                         f"({q_used * (q_used + 1)} members)")
    return DesignResult(family="michell", parameters=parameters, n=q_used,
                        mass_ratio=float(mass_ratio), curve=curve, groups=groups,
                        structure=structure, notes=tuple(notes), values=values,
                        quantity=("J_total = J'_q* + mu q (q + 1)" if joint_mass is not None
                                  else "normalised volume J'_q*"))


def check_michell(rho: float | None = None, q: int | None = None, *,
                  joint_mass: float | None = None, r0: float = 1.0, rq: float | None = None,
                  w: float = 1.0, theta_deg: float = 90.0, material: Material = STEEL,
                  rtol: float = 1e-9) -> DesignCheck:
    r"""Build the optimal Michell truss, solve it with the general solver, size it, compare masses.

    The closed form is the yield mass
    :math:`\rho_m r_0 w\sin|\theta| J'^*_q/\sigma` ((4.25) at (4.26), (4.33));
    the numerical side builds :func:`tenseg.topologies.michell_topology` at
    :math:`(\phi^*, \beta^*)`, solves the loaded case with
    :func:`~tenseg.statics.solve_member_forces` (foundation nodes as
    supports; the truss is statically determinate, so the forces are unique),
    sizes every member by yield with
    :func:`~tenseg.design.sizing.size_members` and sums the masses.  They
    agree to rounding.

    Parameters
    ----------
    rho, q, joint_mass, r0, rq, w, theta_deg, material
        As :func:`michell_design` (default: :math:`\rho = e^{-\pi}`, q = 4).
    rtol : float
        Agreement asked for.

    Returns
    -------
    DesignCheck
    """
    from ..statics.forces import solve_member_forces
    from ..topologies.michell import michell_topology
    from .sizing import size_members

    if rho is None and rq is None:
        rho = math.exp(-math.pi)
    if q is None and joint_mass is None:
        q = 4
    d = michell_design(rho=rho, q=q, joint_mass=joint_mass, r0=r0, rq=rq, w=w,
                       theta_deg=theta_deg, material=material, build=False)
    q_used = int(d.n or 1)
    if q_used * d.values["phi"] >= math.pi:
        raise StructureError(f"q phi* = {q_used * d.values['phi'] * _DEG:.6g} deg >= 180 deg: "
                             "the optimal truss overlaps itself and cannot be built; take a "
                             "larger rho or a smaller q")
    theta = math.radians(d.parameters["theta_deg"])
    s = michell_topology(q_used, d.values["phi"], d.values["beta"], r0, theta=theta, w=w)
    case = solve_member_forces(s)
    sized = size_members(s, material, cases=[case], bars="yield")
    params = {k: v for k, v in d.parameters.items()}
    return DesignCheck.compare("michell", params, closed_form=d.values["mass"],
                               numerical=sized.total_mass, residuals=[case.residual],
                               members=s.n_members, cases=1, rtol=rtol)


#: The michell family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="michell", summary="Michell topologies under a bending load (Chapter 4)",
                design=michell_design, check=check_michell, generator=_generator,
                work_bytes_per_member=2200.0)
