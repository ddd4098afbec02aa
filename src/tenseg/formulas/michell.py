r"""Closed forms of Michell topologies (Chapter 4, Secs. 4.1-4.3, book lines 2591-2820).

Geometry (Sec. 4.1, lines 2597-2680)
    :func:`michell_parameters` (4.2) and its inverse :func:`michell_angles`
    ((4.3)-(4.4)); :func:`michell_geometry`, the topology of order q: nodes
    (4.5)-(4.8), members :math:`\mathbf m_{ik}` (4.7), conjugates (4.9),
    lengths (4.10), with the node numbers in closed form
    (:func:`michell_node_number`, :func:`michell_node_index`);
    :func:`michell_spiral`, one discrete spiral (Definition 4.1);
    :func:`michell_continuous_spiral`, the logarithmic spiral of Sec. 4.7.5.
Statics (Secs. 4.2-4.3, lines 2682-2820)
    :func:`michell_load_forces`, every member force for loads at any nodes by
    the node recursion (4.14)-(4.17), vectorised band by band;
    :func:`michell_band_matrices`, the banded linear recursion
    :math:`\mathbf x_{\alpha+1} = \mathbf A_\alpha\mathbf x_\alpha
    + \mathbf B_\alpha\mathbf u_\alpha` (4.18)-(4.23); :func:`michell_forces`, a
    single load at :math:`\mathbf n_{00}`.

The sign pattern of Theorem 4.2, the volume (4.25) and its optimum are in
:mod:`tenseg.formulas.michell_volume`.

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

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.michell` exports every name.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import StructureError
from ..resources import check_memory
from ..results import Result
from ..validation import check_int, check_positive, check_real, check_real_values

__all__ = ["MichellForces", "MichellGeometry", "michell_angles", "michell_band_matrices",
           "michell_continuous_spiral", "michell_forces", "michell_geometry",
           "michell_load_forces", "michell_node_index", "michell_node_number",
           "michell_parameters", "michell_spiral"]


_DEG = 180.0 / math.pi


def _order(q: Any) -> int:
    return check_int("q", q, 1, "order of the Michell topology")


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float | np.integer | np.floating) and not isinstance(v, bool)


def _check_angles(phi: Any, beta: Any, q: int | None = None) -> tuple[float, float]:
    """(phi, beta) with (4.24) and, given q, q phi < pi (no overlapping band)."""
    for name, v in (("phi", phi), ("beta", beta)):
        if not (_is_number(v) and math.isfinite(v) and v > 0):
            # The CLI passes --phi-deg/--beta-deg in radians: show degrees too.
            shown = f"{math.degrees(v):.6g} deg" if _is_number(v) else repr(v)
            raise StructureError(f"{name} must be a positive angle in (0, 180) deg (given in "
                                 f"radians to the function); got {shown}")
    phi, beta = float(phi), float(beta)
    if not phi + 2 * beta < math.pi:
        raise StructureError(
            f"phi + 2 beta = {math.degrees(phi + 2 * beta):.6g} deg; (4.24) needs "
            "phi > 0, beta > 0 and phi + 2 beta < 180 deg (a < 1, spirals towards the origin)")
    if q is not None and not q * phi < math.pi:
        raise StructureError(
            f"q phi = {math.degrees(q * phi):.6g} deg must be below 180 deg, otherwise nodes of "
            f"the outer band overlap; take phi < {180 / q:.6g} deg for q = {q}")
    return phi, beta


def _angle_arrays(phi: Any, beta: Any) -> tuple[Any, Any]:
    """Broadcast (phi, beta) arrays with (4.24): phi > 0, beta > 0, phi + 2 beta < pi."""
    phi = check_real_values("phi", phi, low=0.0, low_open=True, hint="rad, > 0 (4.24)")
    beta = check_real_values("beta", beta, low=0.0, low_open=True, hint="rad, > 0 (4.24)")
    bad = ~(np.asarray(phi) + 2 * np.asarray(beta) < math.pi)
    if np.any(bad):
        s = np.broadcast_to(np.asarray(phi) + 2 * np.asarray(beta), np.shape(bad))
        k = int(np.flatnonzero(np.ravel(bad))[0])
        raise StructureError(f"phi + 2 beta = {float(np.ravel(s)[k]) * _DEG:.6g} deg is outside "
                             "(0, 180) deg: (4.24) needs a < 1 (spirals towards the origin)")
    return phi, beta


def michell_parameters(phi: Any, beta: Any) -> tuple[Any, Any]:
    r"""(a, c) of a Michell spiral from (phi, beta), eq. (4.2) (book line 2616).

    .. math:: a = \frac{\sin\beta}{\sin(\beta+\phi)},\qquad c = \frac{\sin\phi}{\sin(\beta+\phi)}

    so that :math:`r_{\ell+1} = a r_\ell` and :math:`p_\ell = c r_\ell` (4.1).

    Parameters
    ----------
    phi, beta : float or array_like
        Angles (rad) with (4.24): :math:`\phi > 0`, :math:`\beta > 0`,
        :math:`\phi + 2\beta < \pi`; arrays broadcast.

    Returns
    -------
    a, c : float or numpy.ndarray
    """
    if np.ndim(phi) == 0 and np.ndim(beta) == 0:
        phi, beta = _check_angles(phi, beta)
        s = math.sin(beta + phi)
        return math.sin(beta) / s, math.sin(phi) / s
    phi, beta = _angle_arrays(phi, beta)
    s = np.sin(beta + phi)
    return np.sin(beta) / s, np.sin(phi) / s


def michell_angles(a: float, c: float) -> tuple[float, float]:
    r"""(phi, beta) from (a, c): the inverse of (4.2), from (4.3)-(4.4) (book line 2620).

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


def michell_node_index(q: int) -> np.ndarray:
    r"""Node index of :math:`\mathbf n_{ik}` in the Michell topology of order q, as a table.

    Nodes are stored band by band, :math:`\alpha = i + k = 0..q`, and within a
    band by k: index :math:`\alpha(\alpha+1)/2 + k` (:func:`michell_node_number`
    computes it for given (i, k) without the table; tenseg's own code uses that).

    Returns
    -------
    numpy.ndarray of int, shape (q + 1, q + 1)
        ``index[i, k]``; -1 where :math:`i + k > q`.

    Raises
    ------
    ResourceLimitError
        When the table, :math:`8 (q + 1)^2` bytes, exceeds the memory limit
        (:mod:`tenseg.resources`).
    """
    q = _order(q)
    check_memory(3 * 8.0 * (q + 1) ** 2, f"michell_node_index({q}): a ({q + 1} x {q + 1}) table",
                 "lower q (michell_node_number gives single indices)")
    i, k = np.meshgrid(np.arange(q + 1), np.arange(q + 1), indexing="ij")
    band = i + k
    return np.where(band <= q, band * (band + 1) // 2 + k, -1)


def michell_node_number(i: Any, k: Any) -> np.ndarray:
    r"""The node index of :math:`\mathbf n_{ik}`: :math:`(i+k)(i+k+1)/2 + k`, elementwise.

    The order of :func:`michell_node_index`, for arrays of (i, k) of any shape,
    in memory proportional to them.

    >>> michell_node_number([0, 1, 0], [0, 0, 1]).tolist()
    [0, 1, 2]
    """
    i = np.asarray(i, dtype=np.int64)
    k = np.asarray(k, dtype=np.int64)
    band = i + k
    out: np.ndarray = band * (band + 1) // 2 + k
    return out


#: Peak memory of the arrays of a Michell topology of order q, bytes per member (q (q + 1)
#: members): coordinates, indices, the member names, the forces of every band (measured
#: with tests/test_resources.py: about 170).
MICHELL_BYTES_PER_MEMBER = 250.0


def _check_michell_size(q: int, what: str) -> None:
    """Refuse, before allocating, an order whose arrays exceed the memory limit."""
    members = float(q) * (q + 1)
    check_memory(MICHELL_BYTES_PER_MEMBER * members,
                 f"{what} of order q = {q}: {(q + 1) * (q + 2) // 2:,} nodes and "
                 f"{q * (q + 1):,} members", "lower q")


@dataclass(frozen=True, eq=False)
class MichellGeometry(Result):
    r"""The Michell topology of order q (Definition 4.2, book line 2674).

    Nodes (4.8) :math:`\mathbf n_{ik} = r_{i+k} e^{j(i-k)\phi}`,
    :math:`i, k \ge 0`, :math:`i + k \le q`, with :math:`r_\ell = r_0 a^\ell`
    (4.1); spirals :math:`\mathbf m_{ik} = \mathbf n_{ik} - \mathbf n_{i,k+1}`
    (4.7) and conjugates :math:`\bar{\mathbf m}_{ik} = \mathbf n_{ki} - \mathbf n_{k+1,i}`
    (4.9), :math:`i + k \le q - 1`, all of length :math:`p_{i+k} = c\,r_{i+k}`
    (4.10).

    Attributes
    ----------
    q : int
    phi, beta, r0, a, c : float
    radii : numpy.ndarray, shape (q + 1,)
        :math:`r_\ell` (m).
    lengths : numpy.ndarray, shape (q,)
        :math:`p_\ell` (m), the length of every member of band :math:`\ell`.
    nodes : numpy.ndarray, shape (2, q (q + 1) / 2 + q + 1)
        Coordinates (m), ordered as :func:`michell_node_index`.
    node_i, node_k : numpy.ndarray of int
        (i, k) of each node.
    member_i, member_k : numpy.ndarray of int, shape (q (q + 1) / 2,)
        (i, k) of the spirals :math:`\mathbf m_{ik}` and, in the same order,
        of the conjugates :math:`\bar{\mathbf m}_{ik}` (i-major).
    spiral, conjugate : numpy.ndarray of int, shape (q (q + 1) / 2, 2)
        Node pairs: :math:`(\mathbf n_{ik}, \mathbf n_{i,k+1})` and
        :math:`(\mathbf n_{ki}, \mathbf n_{k+1,i})`; the member vector is
        start minus end, as (4.7), (4.9).
    member_names : tuple of str
        ``"m_i_k"`` then ``"mbar_i_k"`` (the natural member order: spirals,
        then conjugates).
    member_lengths : numpy.ndarray, shape (q (q + 1),)
        In the natural order.
    foundation : numpy.ndarray of int, shape (q + 1,)
        The nodes :math:`i + k = q` (radius :math:`r_q`), the supports.
    """

    q: int
    phi: float
    beta: float
    r0: float
    a: float
    c: float
    radii: np.ndarray
    lengths: np.ndarray
    nodes: np.ndarray
    node_i: np.ndarray
    node_k: np.ndarray
    member_i: np.ndarray
    member_k: np.ndarray
    spiral: np.ndarray
    conjugate: np.ndarray
    member_names: tuple[str, ...]
    member_lengths: np.ndarray
    foundation: np.ndarray

    @property
    def complex_nodes(self) -> np.ndarray:
        """Node coordinates as complex numbers (phasors), x + j y."""
        z: np.ndarray = self.nodes[0] + 1j * self.nodes[1]
        return z

    @property
    def members(self) -> np.ndarray:
        """Node pairs of all members in the natural order (spirals, then conjugates)."""
        return np.vstack([self.spiral, self.conjugate])

    @property
    def node_names(self) -> tuple[str, ...]:
        """``"n_i_k"`` per node."""
        return tuple(f"n_{i}_{k}" for i, k in zip(self.node_i, self.node_k, strict=True))


def michell_geometry(q: int, phi: float, beta: float, r0: float = 1.0) -> MichellGeometry:
    r"""Nodes, members and lengths of the Michell topology of order q, (4.5)-(4.10).

    Book: Definitions 4.1-4.2 (lines 2609, 2674), (4.5)-(4.10) (lines 2640-2668).

    .. math:: \mathbf n_{ik} = r_0 a^{i+k} e^{j(i-k)\phi},\qquad
              \mathbf n_{i+m,k-m} = e^{j2m\phi}\mathbf n_{ik},\qquad
              \mathbf m_{ik} = p_{i+k} e^{j[\beta + (i-k)\phi]}

    Parameters
    ----------
    q : int
        Order, q >= 1.
    phi, beta : float
        Angles (rad) with (4.24) and :math:`q\phi < \pi` (no overlapping band).
    r0 : float
        Radius of the tip node :math:`\mathbf n_{00}` (m).

    Returns
    -------
    MichellGeometry
    """
    q = _order(q)
    phi, beta = _check_angles(phi, beta, q)
    r0 = check_positive("r0", r0, "radius of the tip node n_00, m")
    _check_michell_size(q, "the Michell geometry")
    a, c = michell_parameters(phi, beta)
    band = np.repeat(np.arange(q + 1), np.arange(1, q + 2))
    node_k = np.arange(band.size) - band * (band + 1) // 2
    node_i = band - node_k
    radii = r0 * a ** np.arange(q + 1)
    z = radii[band] * np.exp(1j * (node_i - node_k) * phi)
    ii, kk = np.nonzero(np.add.outer(np.arange(q), np.arange(q)) < q)
    spiral = np.column_stack([michell_node_number(ii, kk), michell_node_number(ii, kk + 1)])
    conj = np.column_stack([michell_node_number(kk, ii), michell_node_number(kk + 1, ii)])
    lengths = c * radii[:q]
    names = tuple([f"m_{i}_{k}" for i, k in zip(ii, kk, strict=True)]
                  + [f"mbar_{i}_{k}" for i, k in zip(ii, kk, strict=True)])
    return MichellGeometry(
        q=q, phi=phi, beta=beta, r0=r0, a=float(a), c=float(c), radii=radii, lengths=lengths,
        nodes=np.vstack([z.real, z.imag]), node_i=node_i, node_k=node_k, member_i=ii,
        member_k=kk, spiral=spiral, conjugate=conj, member_names=names,
        member_lengths=np.concatenate([lengths[ii + kk], lengths[ii + kk]]),
        foundation=np.flatnonzero(band == q))


def _omega(phi: float, beta: float) -> np.ndarray:
    r""":math:`\boldsymbol\Omega` of (4.17)."""
    g = 1 + math.tan(beta) / math.tan(beta + phi)
    h = math.sin(phi) / (math.cos(beta) * math.sin(beta + phi))
    return 0.5 * np.array([[g, -h], [-h, g]])


def _triangle_rows(x: np.ndarray) -> list[list[float]]:
    """A (q, q) array defined on i + k < q as its rows ``x[i, :q - i]`` (no NaN padding)."""
    q = x.shape[0]
    return [[float(v) for v in x[i, : q - i]] for i in range(q)]


def _ragged_spirals(data: dict[str, Any], result: Any) -> dict[str, Any]:
    """``data`` with the (q, q) ``spiral`` and ``conjugate`` arrays of ``result`` (defined
    on i + k < q) as ragged rows: JSON has no NaN to pad them with."""
    data["spiral"] = _triangle_rows(result.spiral)
    data["conjugate"] = _triangle_rows(result.conjugate)
    return data


@dataclass(frozen=True, eq=False)
class MichellForces(Result):
    r"""Member forces of a loaded Michell topology (Theorem 4.1, (4.14)-(4.23)).

    Attributes
    ----------
    q : int
    phi, beta, r0 : float
    spiral : numpy.ndarray, shape (q, q)
        :math:`f_{ik}`, the force in :math:`\mathbf m_{ik}` (N, compression
        positive); NaN where :math:`i + k \ge q`.
    conjugate : numpy.ndarray, shape (q, q)
        :math:`t_{ik}`, the force in :math:`\bar{\mathbf m}_{ik}` (N,
        compression positive); NaN where :math:`i + k \ge q`.
    loads : numpy.ndarray, shape (2, n_nodes)
        The external loads (N) in the node order of :func:`michell_node_index`;
        loads on the foundation nodes (:math:`i + k = q`) go straight into
        the supports and load no member.
    natural_force : numpy.ndarray, shape (q (q + 1),)
        Member forces, *tension positive* (tenseg's sign), in the natural
        order of :class:`MichellGeometry` (spirals, then conjugates).
    member_names : tuple of str
        Natural order.
    is_bar : numpy.ndarray of bool, shape (q (q + 1),)
        Natural order: the members in compression (force > 0 in the book's
        sign) are bars, the others strings.
    order : numpy.ndarray of int, shape (q (q + 1),)
        The generator's member order (bars first, then strings, each in the
        natural order) as indices into the natural order.
    member_force : numpy.ndarray, shape (q (q + 1),)
        Tension-positive member forces in the generator's order
        (``natural_force[order]``): the force densities of
        :func:`tenseg.topologies.michell_topology` times its member lengths.
    lengths : numpy.ndarray, shape (q,)
        :math:`p_\ell` (m) for :math:`r_0`.
    """

    q: int
    phi: float
    beta: float
    r0: float
    spiral: np.ndarray
    conjugate: np.ndarray
    loads: np.ndarray
    natural_force: np.ndarray
    member_names: tuple[str, ...]
    is_bar: np.ndarray
    order: np.ndarray
    member_force: np.ndarray
    lengths: np.ndarray

    def _export(self) -> dict[str, Any]:
        return _ragged_spirals(super()._export(), self)

    @property
    def bar_names(self) -> tuple[str, ...]:
        """Names of the members in compression (the generator's bars, in its order)."""
        return tuple(self.member_names[int(k)] for k in self.order[: int(self.is_bar.sum())])

    @property
    def string_names(self) -> tuple[str, ...]:
        """Names of the members in tension or slack (the generator's strings)."""
        return tuple(self.member_names[int(k)] for k in self.order[int(self.is_bar.sum()):])

    def band(self, alpha: int) -> np.ndarray:
        r""":math:`\mathbf x_\alpha` of (4.18): the normalised forces of band alpha.

        .. math:: \mathbf x_\alpha = [t_{0\alpha}, f_{\alpha 0}, t_{1,\alpha-1},
                  f_{\alpha-1,1}, \dots, t_{\alpha 0}, f_{0\alpha}]^T p_\alpha

        (book line 2750): pair j is the conjugate and the spiral leaving
        node :math:`\mathbf n_{\alpha-j,j}`.
        """
        alpha = check_int("alpha", alpha, 0, f"band index, 0 <= alpha <= q - 1 = {self.q - 1}",
                          maximum=self.q - 1)
        j = np.arange(alpha + 1)
        x = np.empty(2 * (alpha + 1))
        x[0::2] = self.conjugate[j, alpha - j]
        x[1::2] = self.spiral[alpha - j, j]
        out: np.ndarray = x * self.lengths[alpha]
        return out

    def total_cost(self) -> float:
        r""":math:`\sum (|t_{ik}| + |f_{ik}|) p_{i+k}` (N m): :math:`J/(\bar\lambda+\bar\gamma)`
        of Sec. 4.4.1 (book line 2836), whatever the signs."""
        tri = np.add.outer(np.arange(self.q), np.arange(self.q)) < self.q
        p = self.lengths[np.add.outer(np.arange(self.q), np.arange(self.q))[tri]]
        return float(np.sum((np.abs(self.spiral[tri]) + np.abs(self.conjugate[tri])) * p))


def _triangle(q: int) -> tuple[np.ndarray, np.ndarray]:
    """(i, k) of every node, i + k <= q, in the order of :func:`michell_node_index`."""
    band = np.repeat(np.arange(q + 1), np.arange(1, q + 2))
    k = np.arange(band.size) - band * (band + 1) // 2
    return band - k, k


def _complex_loads(q: int, loads: Any) -> np.ndarray:
    """Loads as a complex (q + 1, q + 1) array w[i, k] (0 where i + k > q)."""
    n_nodes = (q + 1) * (q + 2) // 2
    w = np.zeros((q + 1, q + 1), dtype=complex)
    if isinstance(loads, Mapping):
        for key, value in loads.items():
            try:
                i, k = (int(v) for v in key)
                ok = i >= 0 and k >= 0 and i + k <= q and all(
                    float(v).is_integer() for v in key)
            except (TypeError, ValueError):
                ok = False
            if not ok:
                raise StructureError(f"loads key {key!r} is no node (i, k) of the Michell "
                                     f"topology of order {q}: need i, k >= 0, i + k <= {q}")
            if isinstance(value, complex | np.complexfloating):
                v = complex(value)
            else:
                arr = np.asarray(value, dtype=float) if _plain(value) else None
                if arr is None or arr.shape not in ((), (2,)):
                    raise StructureError(f"load at n_{i}_{k} must be a complex number or a "
                                         f"2-vector (N); got {value!r}")
                v = complex(float(arr), 0.0) if arr.shape == () else complex(arr[0], arr[1])
            if not (math.isfinite(v.real) and math.isfinite(v.imag)):
                raise StructureError(f"load at n_{i}_{k} is not finite: {value!r}")
            w[i, k] += v
        return w
    try:
        arr = np.asarray(loads)
    except (TypeError, ValueError):
        arr = np.asarray(None)
    if arr.dtype.kind == "c" and arr.shape == (q + 1, q + 1):
        outside = np.add.outer(np.arange(q + 1), np.arange(q + 1)) > q
        if np.any(arr[outside] != 0):
            raise StructureError(f"loads[i, k] must be 0 where i + k > q = {q} (no such node)")
        w = arr.astype(complex)
    elif arr.dtype.kind in "iuf" and arr.shape == (2, n_nodes):
        i_all, k_all = _triangle(q)
        w[i_all, k_all] = (arr[0] + 1j * arr[1])[michell_node_number(i_all, k_all)]
    else:
        raise StructureError(
            f"loads must be a mapping {{(i, k): complex or (wx, wy)}}, a complex array of shape "
            f"({q + 1}, {q + 1}) indexed [i, k], or a real array of shape (2, {n_nodes}) in the "
            f"node order of michell_node_index; got shape {arr.shape} of {arr.dtype}")
    if not np.all(np.isfinite(w)):
        raise StructureError("loads must be finite (N)")
    return w


def _plain(value: Any) -> bool:
    try:
        np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return False
    return True


def michell_load_forces(q: int, phi: float, beta: float, loads: Any, *,
                        r0: float = 1.0) -> MichellForces:
    r"""Every member force of a Michell topology under loads at any nodes (Theorem 4.1).

    Book: (4.13)-(4.17) (lines 2700-2722), (4.18)-(4.23) (lines 2745-2786),
    derivation Sec. 4.7.1 (line 3044).  At node :math:`\mathbf n_{ik}`, with
    the load :math:`\mathbf w_{ik} = w_{ik}e^{j[\theta_{ik} + (i-k)\phi]}`
    (4.11)-(4.12), the two members leaving the node outwards carry

    .. math:: \begin{pmatrix} t_{ki}\\ f_{ik}\end{pmatrix} p_{i+k}
              = \boldsymbol\Omega \begin{pmatrix} t_{k,i-1}\\ f_{i,k-1}\end{pmatrix} p_{i+k-1}
              + \boldsymbol\Phi_{ik} w_{ik},\qquad
              \boldsymbol\Phi_{ik} = \frac{p_{i+k}}{\sin 2\beta}
              \begin{bmatrix}\sin(\theta_{ik}-\beta)\\ -\sin(\theta_{ik}+\beta)\end{bmatrix},

    .. math:: \boldsymbol\Omega = \frac12\begin{bmatrix} g & -h\\ -h & g\end{bmatrix},\quad
              g = 1 + \frac{\tan\beta}{\tan(\beta+\phi)},\quad
              h = \frac{\sin\phi}{\cos\beta\,\sin(\beta+\phi)},

    a force missing at the edge of the index triangle being zero.  The
    recursion runs outwards band by band (:math:`\alpha = i + k = 0..q-1`),
    each band in one vectorised step: it is (4.20),
    :math:`\mathbf x_{\alpha+1} = \mathbf A_\alpha\mathbf x_\alpha
    + \mathbf B_\alpha\mathbf u_\alpha` (see :func:`michell_band_matrices`), without
    forming the matrices.  The truss is statically determinate (q(q+1) members,
    q(q+1)/2 free nodes), so these are *the* member forces; the foundation nodes :math:`i + k = q`
    are supports and take the reactions (and any load put on them).  The
    forces do not depend on :math:`r_0` (Example 4.1).

    Parameters
    ----------
    q : int
        Order, q >= 1.
    phi, beta : float
        Angles (rad) with (4.24) and :math:`q\phi < \pi`.
    loads : mapping, complex array or real array
        ``{(i, k): w}`` with w complex (:math:`w_x + j w_y`, N) or a 2-vector;
        or a complex array ``w[i, k]`` of shape (q + 1, q + 1) (zero where
        :math:`i + k > q`); or a real array (2, n_nodes) in the node order of
        :func:`michell_node_index` (like ``Structure.loads``).
    r0 : float
        Radius of :math:`\mathbf n_{00}` (m): only for the member lengths.

    Returns
    -------
    MichellForces

    Examples
    --------
    Example 4.1 (line 2724): q = 1, pure bending :math:`\theta = \pi/2`:
    :math:`t_{00} = -f_{00} = w\cos\beta/\sin 2\beta = w/(2\sin\beta)`.

    >>> import math
    >>> r = michell_load_forces(1, 0.3, math.pi / 6, {(0, 0): 1j})
    >>> round(float(r.conjugate[0, 0]), 12), round(float(r.spiral[0, 0]), 12)
    (1.0, -1.0)
    """
    q = _order(q)
    phi, beta = _check_angles(phi, beta, q)
    r0 = check_positive("r0", r0, "radius of the tip node n_00, m")
    _check_michell_size(q, "the forces of the Michell truss")
    w = _complex_loads(q, loads)
    a, c = michell_parameters(phi, beta)
    Omega = _omega(phi, beta) / a      # forces, not normalised forces: p_{l-1}/p_l = 1/a
    s2b = math.sin(2 * beta)
    eb = np.exp(1j * beta)
    f = np.full((q, q), np.nan)
    t = np.full((q, q), np.nan)
    prev_t = np.zeros(0)
    prev_f = np.zeros(0)
    for alpha in range(q):
        k = np.arange(alpha + 1)          # node (i, k) = (alpha - k, k), the book's x_alpha order
        i = alpha - k
        wl = w[i, k] * np.exp(-1j * (i - k) * phi)   # the load in the node's radial frame
        in_t = np.concatenate([prev_t, [0.0]])       # t_{k,i-1}: conjugate from n_{i-1,k}
        in_f = np.concatenate([[0.0], prev_f])       # f_{i,k-1}: spiral from n_{i,k-1}
        out_t = Omega[0, 0] * in_t + Omega[0, 1] * in_f + (wl * np.conj(eb)).imag / s2b
        out_f = Omega[1, 0] * in_t + Omega[1, 1] * in_f - (wl * eb).imag / s2b
        t[k, i] = out_t                    # t_ki: conjugate n_ik -> n_{i+1,k}
        f[i, k] = out_f                    # f_ik: spiral n_ik -> n_{i,k+1}
        prev_t, prev_f = out_t, out_f
    ii, kk = np.nonzero(np.add.outer(np.arange(q), np.arange(q)) < q)
    compression = np.concatenate([f[ii, kk], t[ii, kk]])
    is_bar = compression > 0
    order = np.concatenate([np.flatnonzero(is_bar), np.flatnonzero(~is_bar)])
    natural = -compression
    i_all, k_all = _triangle(q)
    number = michell_node_number(i_all, k_all)
    W = np.zeros((2, (q + 1) * (q + 2) // 2))
    W[0, number] = w[i_all, k_all].real
    W[1, number] = w[i_all, k_all].imag
    names = tuple([f"m_{i}_{k}" for i, k in zip(ii, kk, strict=True)]
                  + [f"mbar_{i}_{k}" for i, k in zip(ii, kk, strict=True)])
    return MichellForces(q=q, phi=phi, beta=beta, r0=r0, spiral=f, conjugate=t, loads=W,
                         natural_force=natural, member_names=names, is_bar=is_bar, order=order,
                         member_force=natural[order],
                         lengths=c * r0 * a ** np.arange(q))


def michell_forces(q: int, phi: float, beta: float, theta: float = math.pi / 2,
                   w: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    r"""Member forces :math:`f_{ik}`, :math:`t_{ik}` for a single load at n_00, (4.14)-(4.17).

    The load :math:`\mathbf w = w e^{j\theta}` at :math:`\mathbf n_{00}`
    (Sec. 4.3, line 2788); :func:`michell_load_forces` with that one load.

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
    q = _order(q)
    _check_angles(phi, beta, q)
    theta = check_real("theta", theta, hint="the load direction from the radial line, rad")
    w = check_positive("w", w)
    r = michell_load_forces(q, phi, beta, {(0, 0): w * complex(math.cos(theta),
                                                                 math.sin(theta))})
    return r.spiral, r.conjugate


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
