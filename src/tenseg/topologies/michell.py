r"""Michell topology of order q, Sec. 4.1-4.3 (book lines 2597-2760) and 4.7.

Nodes (4.8), in complex (phasor) notation, for :math:`i, k \ge 0`, :math:`i + k \le q`:

.. math:: \mathbf n_{ik} = r_{i+k}\, e^{j(i-k)\phi},\qquad r_{\ell+1} = a\, r_\ell,\qquad
          p_\ell = c\, r_\ell,

with (4.2) :math:`a = \sin\beta/\sin(\beta+\phi)`, :math:`c = \sin\phi/\sin(\beta+\phi)`.
Members: the spirals :math:`\mathbf m_{ik} = \mathbf n_{ik} - \mathbf n_{i,k+1}` (4.7)
and their conjugates :math:`\bar{\mathbf m}_{ik} = \mathbf n_{ki} - \mathbf n_{k+1,i}`
(4.9), for :math:`i + k \le q - 1`; all have length :math:`p_{i+k}` (4.10).
Node :math:`\mathbf n_{00}` (radius :math:`r_0`, on the x axis) is the tip;
the q + 1 *foundation* nodes :math:`i + k = q` (radius :math:`r_q`, phases
:math:`-q\phi .. q\phi`, a support span of :math:`2q\phi`, ERRATA 19) are
fixed supports.  The truss has :math:`q(q+1)` members and :math:`q(q+1)/2`
free nodes: it is statically determinate.

Forces (Sec. 4.2): :math:`f_{ik}` is the force in :math:`\mathbf m_{ik}` and
:math:`t_{ik}` the force in :math:`\bar{\mathbf m}_{ik}`, positive in
*compression* (Example 4.1: negative values are tension).  With a single load
:math:`\mathbf w = w e^{j\theta}` at :math:`\mathbf n_{00}` they follow from
(4.14)-(4.17), band by band outwards from the tip:

.. math:: \begin{pmatrix} t_{ki}\\ f_{ik}\end{pmatrix} p_{i+k}
          = \boldsymbol\Omega \begin{pmatrix} t_{k,i-1}\\ f_{i,k-1}\end{pmatrix} p_{i+k-1}
          + \boldsymbol\Phi_{ik} w_{ik},\qquad
          \boldsymbol\Phi_{ik} = \frac{p_{i+k}}{\sin 2\beta}
          \begin{bmatrix}\sin(\theta_{ik}-\beta)\\ -\sin(\theta_{ik}+\beta)\end{bmatrix},

.. math:: \boldsymbol\Omega = \frac12\begin{bmatrix} g & -h\\ -h & g\end{bmatrix},\qquad
          g = 1 + \frac{\tan\beta}{\tan(\beta+\phi)},\qquad
          h = \frac{\sin\phi}{\cos\beta\,\sin(\beta+\phi)},

where a force missing at the boundary of the index triangle is zero.
Theorem 4.2: for :math:`\beta < |\theta| < \pi - \beta` every
:math:`t_{ik} f_{ik} < 0`; for :math:`\beta < \theta < \pi-\beta` all
:math:`t_{ik} > 0` (conjugates are bars, spirals strings).

Indexing: :func:`michell_node_index` maps (i, k) to the node index, and the
members are named ``"m_i_k"`` (spiral) and ``"mbar_i_k"`` (conjugate), nodes
``"n_i_k"``, so :meth:`Structure.bar_names` / ``string_names`` locate a member
whichever of bars or strings it became.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import StructureError
from ..structure import Structure
from ..validation import check_real
from ._compressive import check_int, check_positive
from .registry import Param, register

__all__ = ["michell_angles", "michell_forces", "michell_node_index", "michell_parameters",
           "michell_topology"]


def michell_parameters(phi: float, beta: float) -> tuple[float, float]:
    r"""(a, c) of a Michell spiral from (phi, beta), eq. (4.2) (line 2616).

    .. math:: a = \frac{\sin\beta}{\sin(\beta+\phi)},\qquad c = \frac{\sin\phi}{\sin(\beta+\phi)}
    """
    _check_angles(phi, beta, 1)
    s = math.sin(beta + phi)
    return math.sin(beta) / s, math.sin(phi) / s


def michell_angles(a: float, c: float) -> tuple[float, float]:
    r"""(phi, beta) from (a, c): the inverse of (4.2), from (4.3)-(4.4).

    The triangle (origin, node at :math:`r_\ell`, node at :math:`r_{\ell+1}`)
    has sides 1, a, c (in units of :math:`r_\ell`), so

    .. math:: \cos\phi = \frac{1 + a^2 - c^2}{2a},\qquad
              \tan\beta = \frac{a\sin\phi}{1 - a\cos\phi}.

    Raises
    ------
    StructureError
        Unless a, c > 0 and :math:`|1 - a| < c < 1 + a` (a real triangle).
    """
    a = check_positive("a", a)
    c = check_positive("c", c)
    if not abs(1 - a) < c < 1 + a:
        raise StructureError(f"a = {a:g}, c = {c:g} is no Michell spiral: (4.3)-(4.4) need "
                             f"|1 - a| < c < 1 + a, i.e. {abs(1 - a):g} < c < {1 + a:g}")
    phi = math.acos((1 + a * a - c * c) / (2 * a))
    beta = math.atan2(a * math.sin(phi), 1 - a * math.cos(phi))
    return phi, beta


def _check_angles(phi: float, beta: float, q: int) -> None:
    for name, v in (("phi", phi), ("beta", beta)):
        if not (isinstance(v, int | float | np.floating) and math.isfinite(v) and v > 0):
            # The CLI passes --phi-deg/--beta-deg in radians: show degrees too.
            shown = f"{math.degrees(v):.6g} deg" if isinstance(v, int | float | np.floating) \
                else repr(v)
            raise StructureError(f"{name} must be a positive angle in (0, 180) deg (given in "
                                 f"radians to the function); got {shown}")
    if not phi + 2 * beta < math.pi:
        raise StructureError(
            f"phi + 2 beta = {math.degrees(phi + 2 * beta):.6g} deg; (4.24) needs "
            "phi > 0, beta > 0 and phi + 2 beta < 180 deg (a < 1, spirals towards the origin)")
    if not q * phi < math.pi:
        raise StructureError(
            f"q phi = {math.degrees(q * phi):.6g} deg must be below 180 deg, otherwise nodes of "
            f"the outer band overlap; take phi < {180 / q:.6g} deg for q = {q}")


def michell_node_index(q: int) -> np.ndarray:
    r"""Node index of :math:`\mathbf n_{ik}` in :func:`michell_topology` of order q.

    Nodes are stored band by band, :math:`\alpha = i + k = 0..q`, and within a
    band by k: index :math:`\alpha(\alpha+1)/2 + k`.

    Returns
    -------
    numpy.ndarray of int, shape (q + 1, q + 1)
        ``index[i, k]``; -1 where :math:`i + k > q`.
    """
    q = check_int("q", q, 1, "order of the Michell topology")
    i, k = np.meshgrid(np.arange(q + 1), np.arange(q + 1), indexing="ij")
    band = i + k
    return np.where(band <= q, band * (band + 1) // 2 + k, -1)


def michell_forces(q: int, phi: float, beta: float, theta: float = math.pi / 2,
                   w: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    r"""Member forces :math:`f_{ik}`, :math:`t_{ik}` for a single load at n_00, (4.14)-(4.17).

    Parameters
    ----------
    q : int
        Order, q >= 1.
    phi, beta : float
        Spiral angles (rad), (4.24).
    theta : float
        Direction of the load from the radial line at n_00 (rad); pi/2 is
        pure bending.
    w : float
        Magnitude of the load (N).

    Returns
    -------
    f, t : numpy.ndarray, shape (q, q)
        ``f[i, k]`` (spiral :math:`\mathbf m_{ik}`) and ``t[i, k]`` (conjugate
        :math:`\bar{\mathbf m}_{ik}`), compression positive; NaN where
        :math:`i + k \ge q`.  These do not depend on :math:`r_0`.
    """
    q = check_int("q", q, 1, "order of the Michell topology")
    _check_angles(phi, beta, q)
    theta = check_real("theta", theta, hint="the load direction from the radial line, rad")
    w = check_positive("w", w)
    a, c = michell_parameters(phi, beta)
    g = 1 + math.tan(beta) / math.tan(beta + phi)
    h = math.sin(phi) / (math.cos(beta) * math.sin(beta + phi))
    Omega = 0.5 * np.array([[g, -h], [-h, g]])
    # work with normalised forces x = force * p, so that the book's recursion is literal;
    # p_l = c r0 a^l, and r0 drops out of the forces (Example 4.1)
    p = c * a ** np.arange(q)
    fp = np.full((q, q), np.nan)
    tp = np.full((q, q), np.nan)
    Phi00 = p[0] / math.sin(2 * beta) * np.array([math.sin(theta - beta),
                                                 -math.sin(theta + beta)])
    for band in range(q):
        for i in range(band + 1):
            k = band - i
            if band == 0:
                t_new, f_new = Phi00 * w
            else:
                t_in = tp[k, i - 1] if i >= 1 else 0.0   # member n_{i-1,k} -> n_ik
                f_in = fp[i, k - 1] if k >= 1 else 0.0   # member n_{i,k-1} -> n_ik
                t_new, f_new = Omega @ np.array([t_in, f_in])
            tp[k, i] = t_new    # t_ki: conjugate member n_ik -> n_{i+1,k}
            fp[i, k] = f_new    # f_ik: spiral member n_ik -> n_{i,k+1}
    bands = np.add.outer(np.arange(q), np.arange(q))
    pb = np.where(bands < q, p[np.minimum(bands, q - 1)], np.nan)
    return fp / pb, tp / pb


@register("michell",
          Param("q", int, 4, "order of the Michell topology"),
          Param("phi-deg", float, 180.0 / 16, "spiral angle phi (deg)"),
          Param("beta-deg", float, 30.0, "spiral angle beta (deg)"),
          Param("r0", float, 1.0, "radius of the tip node n_00 (m)"),
          Param("theta-deg", float, 90.0, "load direction from the radial line at n_00 (deg)"),
          Param("w", float, 1.0, "load magnitude at n_00 (N)"),
          summary="Michell topology of order q with a single load at n_00, Fig. 4.3, 4.6")
def michell_topology(q: int = 4, phi: float | None = None, beta: float | None = None,
                     r0: float = 1.0, *, a: float | None = None, c: float | None = None,
                     theta: float = math.pi / 2, w: float = 1.0) -> Structure:
    r"""Michell topology of order q under a single load at n_00 (Definition 4.2, Fig. 4.3).

    Book: Definition 4.1-4.2 (lines 2608, 2660), equilibrium (4.13)-(4.17)
    (line 2680), Theorem 4.2 (line 2760).  Give either (phi, beta) or (a, c);
    the default is Fig. 4.3: q = 4, :math:`\phi = \pi/16`, :math:`\beta = \pi/6`.

    Parameters
    ----------
    q : int
        Order, q >= 1.
    phi, beta : float, optional
        Angles (rad) with (4.24): :math:`\phi>0`, :math:`\beta>0`,
        :math:`\phi+2\beta<\pi`; also :math:`q\phi < \pi` so that the
        nodes of a band do not overlap.
    r0 : float
        Radius of the tip node (m).
    a, c : float, optional
        Instead of (phi, beta), the ratios of (4.1), converted by :func:`michell_angles`.
    theta : float
        Load direction measured from the radial line at n_00 (rad).
    w : float
        Load magnitude (N).

    Returns
    -------
    Structure
        Planar; nodes ordered as :func:`michell_node_index`; supports at the
        foundation nodes (x and y fixed); ``loads`` holds
        :math:`w(\cos\theta, \sin\theta)` at n_00; members in compression
        (force > 0 in the book's sign) are bars, the others strings, with
        force densities :math:`-f_{ik}/p_{i+k}` and :math:`-t_{ik}/p_{i+k}`.
    """
    q = check_int("q", q, 1, "order of the Michell topology")
    if (a is None) != (c is None):
        raise StructureError("give both a and c, or neither (then phi and beta)")
    if a is not None and c is not None:  # both or neither (checked above)
        if phi is not None or beta is not None:
            raise StructureError("give either (phi, beta) or (a, c), not both")
        phi, beta = michell_angles(a, c)
    phi = math.pi / 16 if phi is None else phi
    beta = math.pi / 6 if beta is None else beta
    _check_angles(phi, beta, q)
    r0 = check_positive("r0", r0)
    f, t = michell_forces(q, phi, beta, theta, w)
    a_, c_ = michell_parameters(phi, beta)
    idx = michell_node_index(q)
    i_all, k_all = np.nonzero(idx >= 0)
    order = np.argsort(idx[i_all, k_all])
    i_all, k_all = i_all[order], k_all[order]
    z = r0 * a_ ** (i_all + k_all) * np.exp(1j * (i_all - k_all) * phi)
    nodes = np.vstack([z.real, z.imag])
    ii, kk = np.nonzero(np.add.outer(np.arange(q), np.arange(q)) < q)
    spiral = np.column_stack([idx[ii, kk], idx[ii, kk + 1]])        # m_ik: n_ik - n_{i,k+1}
    conj = np.column_stack([idx[kk, ii], idx[kk + 1, ii]])          # mbar_ik: n_ki - n_{k+1,i}
    pairs = np.vstack([spiral, conj])
    force = np.concatenate([f[ii, kk], t[ii, kk]])
    names = np.array([f"m_{i}_{k}" for i, k in zip(ii, kk, strict=True)]
                     + [f"mbar_{i}_{k}" for i, k in zip(ii, kk, strict=True)])
    length = c_ * r0 * a_ ** np.concatenate([ii + kk, ii + kk])
    is_bar = force > 0
    sigma = -force / length
    supports = np.zeros((2, nodes.shape[1]), dtype=bool)
    supports[:, idx[i_all, k_all][i_all + k_all == q]] = True
    loads = np.zeros_like(nodes)
    loads[:, 0] = w * math.cos(theta), w * math.sin(theta)
    return Structure(
        nodes, bars=pairs[is_bar], strings=pairs[~is_bar], supports=supports, loads=loads,
        force_density=np.concatenate([sigma[is_bar], sigma[~is_bar]]),
        node_names=tuple(f"n_{i}_{k}" for i, k in zip(i_all, k_all, strict=True)),
        bar_names=tuple(names[is_bar]), string_names=tuple(names[~is_bar]))
