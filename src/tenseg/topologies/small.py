r"""Small structures of the book and the six-bar tensegrity ball.

* :func:`clothesline` - the class-2 clothesline of Fig. 1.7 (ERRATA 1);
* :func:`two_bar_unit` - the two-bar four-string unit of Fig. 1.18;
* :func:`pinned_rod` - a rod on a ball joint held by three strings, Fig. 6.2
  (Example 6.1, ERRATA 26);
* :func:`class1_prism` - the class-1 prism with 3 rods and 12 strings of
  Fig. 5.3 (Example 5.4, ERRATA 23) in the book's numbering;
* :func:`six_bar_ball` - the expanded octahedron (6 bars, 24 strings), beyond
  the book.

Each carries force densities that put it in equilibrium (free nodes exactly;
supported nodes through their reactions).
"""

from __future__ import annotations

import numpy as np

from ..errors import StructureError
from ..formulas.clothesline import clothesline_forces, clothesline_pole_angle
from ..structure import Structure
from ..validation import check_positive, check_real
from .prism import regular_prism
from .registry import Param, register

__all__ = ["class1_prism", "clothesline", "clothesline_pole_angle", "pinned_rod",
           "six_bar_ball", "two_bar_unit"]


def _positive(**values: float) -> None:
    for name, v in values.items():
        check_positive(name, v)


@register("clothesline",
          Param("alpha-deg", float, 45.0, "guy wire angle from the vertical"),
          Param("beta-deg", float, None, "pole angle from the vertical (default: minimal mass)"),
          Param("h", float, 1.0, "height of the clothesline (m)"),
          Param("t", float, 1.0, "clothesline tension (N)"),
          summary="half clothesline: pole, guy wire and line, Fig. 1.7 (class 2)")
def clothesline(alpha: float = np.pi / 4, beta: float | None = None, *, h: float = 1.0,
                t: float = 1.0, span: float | None = None) -> Structure:
    r"""Half of the clothesline of Fig. 1.7 (book line 107), in the vertical xy-plane.

    The pole (a bar) stands on a ball joint at the origin and leans by
    :math:`\beta` from the vertical away from the line; its top, at height h,
    holds the horizontal clothesline (tension t, towards +x) and a guy wire at
    :math:`\alpha` from the vertical down to a ground anchor.  Both angles are
    measured from the vertical (ERRATA 1).  Nodes: 0 pole foot, 1 pole top,
    2 guy anchor, 3 far end of the line (pinned, standing for the other
    half).  Equilibrium of the pole top gives the pole compression and guy
    tension

    .. math:: C = \frac{t}{\cos\beta\tan\alpha + \sin\beta},\qquad
              T = C\,\frac{\cos\beta}{\cos\alpha},

    stored as force densities (C, T and t over the member lengths).

    Parameters
    ----------
    alpha : float
        Guy wire angle from the vertical (rad), in (0, pi/2).
    beta : float, optional
        Pole angle from the vertical (rad), in [0, pi/2); default the
        minimal-mass angle of :func:`clothesline_pole_angle`.
    h : float
        Height of the pole top (m).
    t : float
        Clothesline tension (N).
    span : float, optional
        Length of the line from the pole top to node 3 (m); default 2 h.
    """
    alpha = check_real("alpha", alpha, hint="the guy wire angle from the vertical, rad")
    if beta is None:
        beta = clothesline_pole_angle(alpha)
    elif not 0 < alpha < np.pi / 2:
        raise StructureError(f"guy wire angle alpha must lie in (0, 90) deg from the vertical; "
                             f"got {np.degrees(alpha):.6g} deg")
    beta = check_real("beta", beta, hint="the pole angle from the vertical, rad")
    if not 0 <= beta < np.pi / 2:
        raise StructureError(f"pole angle beta must lie in [0, 90) deg from the vertical; "
                             f"got {np.degrees(beta):.6g} deg")
    h = check_positive("h", h, "the pole height, m")
    span = 2.0 * h if span is None else span
    _positive(t=t, span=span)
    top = np.array([-h * np.tan(beta), h])
    anchor = np.array([top[0] - h * np.tan(alpha), 0.0])
    far = top + np.array([span, 0.0])
    nodes = np.column_stack([[0.0, 0.0], top, anchor, far])
    C, T = clothesline_forces(alpha, beta, t)
    sigma = np.array([-C * np.cos(beta) / h, T * np.cos(alpha) / h, t / span])
    return Structure(nodes, bars=[[0, 1]], strings=[[1, 2], [1, 3]], force_density=sigma,
                     supports=[(0, "xy"), (2, "xy"), (3, "xy")],
                     node_names=("foot", "top", "anchor", "line"), bar_names=("pole",),
                     string_names=("guy", "line"))


@register("two-bar-unit",
          Param("length", float, 1.0, "length of the unit (m)"),
          Param("width", float, 1.0, "width of the unit (m)"),
          summary="two bars and four strings, Fig. 1.18")
def two_bar_unit(length: float = 1.0, width: float = 1.0, *, lambda_: float = 1.0,
                 dim: int = 2) -> Structure:
    r"""The two-bar four-string unit of Fig. 1.18 (book line 241): a rectangle with crossed bars.

    Nodes at the corners :math:`(0,0), (\ell,0), (\ell,w), (0,w)`; bars are the
    diagonals, strings the sides.  Equilibrium at a corner,
    :math:`\gamma_1(\ell,0) + \gamma_2(0,w) - \lambda(\ell,w) = 0`, gives every
    string the bar force density, :math:`\gamma = \lambda`, for any aspect
    ratio.  Also the unit of the columns of Figs. 1.38-1.39.

    Parameters
    ----------
    length, width : float
        Side lengths (m) along x and y (along x and z when ``dim = 3``).
    lambda_ : float
        Bar force density (N/m).
    dim : {2, 3}
        Plane structure, or the same unit in the xz-plane of space.
    """
    _positive(length=length, width=width, lambda_=lambda_)
    if dim not in (2, 3):
        raise StructureError(f"dim must be 2 or 3; got {dim}")
    xy = np.array([[0.0, length, length, 0.0], [0.0, 0.0, width, width]])
    nodes = xy if dim == 2 else np.vstack([xy[0], np.zeros(4), xy[1]])
    sigma = np.array([-lambda_, -lambda_, lambda_, lambda_, lambda_, lambda_])
    return Structure(nodes, bars=[[0, 2], [1, 3]], strings=[[0, 1], [1, 2], [2, 3], [3, 0]],
                     force_density=sigma)


@register("pinned-rod",
          Param("length", float, 1.0, "rod length l (m)"),
          Param("radius", float, 1.2, "radius of the string anchors (m)"),
          summary="rod on a ball joint held by three strings, Fig. 6.2 (Example 6.1)")
def pinned_rod(b: np.ndarray | None = None, *, length: float = 1.0, radius: float = 1.2,
               lambda_: float = 1.0) -> Structure:
    r"""A rod pinned at the origin and held by three strings (Fig. 6.2, Example 6.1, line 4144).

    Node 0 is the ball joint (fixed) at the origin, node 1 the rod's free
    end :math:`\ell\mathbf b` (the book's :math:`\mathbf n_1`), nodes 2-4 the
    fixed anchors :math:`\mathbf n_i = 1.2\,(\cos\tfrac{2\pi(i-2)}{3},
    \sin\tfrac{2\pi(i-2)}{3}, 0)` (ERRATA 26: radius 1.2).  Strings join
    :math:`\mathbf n_1` to each anchor (:math:`\mathbf C_S = [\mathbf 1\ -\mathbf I]`).

    Any direction :math:`\mathbf b` is an equilibrium with equal string force
    densities :math:`\gamma = \lambda/3`: at the free end
    :math:`\lambda\ell\mathbf b + \gamma\sum_i(\mathbf n_i - \ell\mathbf b) = \mathbf 0`
    because :math:`\sum_i\mathbf n_i = \mathbf 0`.  The default
    :math:`\mathbf b(0) = (0, -\sqrt2, 1)/\sqrt3` is the example's initial state.

    Parameters
    ----------
    b : array_like (3,), optional
        Rod direction (normalised here).
    length, radius : float
        Rod length and anchor radius (m).
    lambda_ : float
        Rod force density (N/m, compression positive).
    """
    _positive(length=length, radius=radius, lambda_=lambda_)
    b = np.array([0.0, -np.sqrt(2.0), 1.0]) / np.sqrt(3.0) if b is None else \
        np.asarray(b, dtype=float).reshape(-1)
    if b.shape != (3,) or not np.all(np.isfinite(b)) or np.linalg.norm(b) == 0:
        raise StructureError(f"b must be a non-zero 3-vector; got {b.tolist()}")
    b = b / np.linalg.norm(b)
    ang = 2 * np.pi * np.arange(3) / 3
    anchors = np.vstack([radius * np.cos(ang), radius * np.sin(ang), np.zeros(3)])
    tip = length * b
    if np.min(np.linalg.norm(anchors - tip[:, None], axis=0)) < 1e-9 * length:
        raise StructureError("the rod's end lies on a string anchor; choose another direction b")
    nodes = np.column_stack([np.zeros(3), tip, anchors])
    sigma = np.array([-lambda_, lambda_ / 3, lambda_ / 3, lambda_ / 3])
    return Structure(nodes, bars=[[0, 1]], strings=[[2, 1], [3, 1], [4, 1]],
                     force_density=sigma, supports=[(0, "xyz"), (2, "xyz"), (3, "xyz"),
                                                    (4, "xyz")],
                     node_names=("pin", "n1", "n2", "n3", "n4"), bar_names=("rod",),
                     string_names=("s1", "s2", "s3"))


@register("class1-prism",
          Param("h", float, 0.8, "height (m)"),
          Param("length", float, 1.0, "rod length (m)"),
          Param("alpha-deg", float, None, "twist, 30 to 90 deg (default 30)"),
          summary="class-1 prism with 3 rods and 12 strings, Fig. 5.3 (Example 5.4)")
def class1_prism(h: float = 0.8, length: float = 1.0, *, alpha: float | None = None,
                 lambda_: float = 1.0) -> Structure:
    r"""The class-1 prism of Fig. 5.3 with 3 rods and 12 strings (Example 5.4, book line 3596).

    Nodes :math:`\mathbf n_1..\mathbf n_6` (0-based here: node k is
    :math:`\mathbf n_{k+1}`) pair up as bottom and top of the rods
    :math:`\mathbf n_1\mathbf n_2`, :math:`\mathbf n_3\mathbf n_4`,
    :math:`\mathbf n_5\mathbf n_6`.  Strings in the order of the printed
    :math:`\mathbf C_S`: bottom triangle 1-3, 3-5, 5-1, top triangle 2-4, 4-6,
    6-2, verticals 2-3, 4-5, 6-1, then the three diagonals 2-5, 4-1, 6-3 that
    the printed matrix lacks (ERRATA 23): every pair of nodes on different
    rods is a string.

    Geometry: the right-handed regular prism with :math:`r_t = r_b = r`,
    height h, twist :math:`\alpha` and rods of the given length,
    :math:`\ell^2 = h^2 + 4r^2\sin^2((\alpha + 2\pi/3)/2)` (1.2), placed as in
    Example 5.8 (rod 1's bottom at the origin, rod 3's bottom on the +y axis).
    The defaults give Example 6.2's initial state (ERRATA 27: exact
    30 deg prism, side 0.5379, :math:`\mathbf b_1 = (0.4243, 0.4243, 0.8)`);
    ``h = 0.6`` gives its target.  Force densities: (3.66) at :math:`\alpha`
    (the diagonals carry none at 30 deg).
    """
    _positive(h=h, length=length)
    if length <= h:
        raise StructureError(f"rod length {length} must exceed the height h = {h}")
    a = np.pi / 6 if alpha is None else check_real("alpha", alpha, hint="the twist, rad")
    r = np.sqrt(length ** 2 - h ** 2) / (2 * np.sin((a + 2 * np.pi / 3) / 2))
    s = regular_prism(3, rb=r, h=h, alpha=a, diagonal=True, lambda_=lambda_)
    # book node 2k-1 / 2k (1-based) = bottom / top of rod k = prism nodes k-1 / 3+k-1
    perm = np.array([0, 3, 1, 4, 2, 5])
    inv = np.argsort(perm)
    N = s.nodes[:, perm]
    d = N[:, 4] - N[:, 0]  # rod 1 bottom -> rod 3 bottom, onto +y
    th = np.pi / 2 - np.arctan2(d[1], d[0])
    R = np.array([[np.cos(th), -np.sin(th), 0.0], [np.sin(th), np.cos(th), 0.0], [0, 0, 1.0]])
    N = R @ (N - N[:, :1])
    pairs = np.array([[1, 3], [3, 5], [5, 1], [2, 4], [4, 6], [6, 2], [2, 3], [4, 5], [6, 1],
                      [2, 5], [4, 1], [6, 3]]) - 1
    lookup = {tuple(sorted(inv[m].tolist())): k for k, m in enumerate(s.strings)}
    src = np.array([lookup[tuple(sorted(pq.tolist()))] for pq in pairs])
    gamma = s.gamma
    assert gamma is not None  # regular_prism sets the force densities
    sigma = np.concatenate([np.full(3, -lambda_), gamma[src]])
    return Structure(N, bars=[[0, 1], [2, 3], [4, 5]], strings=pairs, force_density=sigma,
                     node_names=tuple(f"n{k}" for k in range(1, 7)),
                     bar_names=("b1", "b2", "b3"),
                     string_names=tuple(f"s{k}" for k in range(1, 13)))


@register("ball",
          Param("length", float, 2.0, "bar length 2a (m)"),
          summary="six-bar tensegrity ball (expanded octahedron, 24 strings)")
def six_bar_ball(length: float = 2.0, *, gamma: float = 1.0) -> Structure:
    r"""The six-bar tensegrity ball (expanded octahedron): 12 nodes, 6 bars, 24 strings.

    With :math:`a = \ell/2` the nodes are the cyclic permutations of
    :math:`(0, \pm a/2, \pm a)`: three pairs of parallel bars of length 2a
    along x, y and z, each pair a apart.  Strings are the 24 edges of the
    (distorted) icosahedron that do not join the ends of two parallel bars,
    4 per node.  By symmetry all strings carry one force density
    :math:`\gamma` and all bars :math:`\lambda`; equilibrium at the node
    :math:`(0, b, a)`, with string neighbours :math:`(\pm b, a, 0)`,
    :math:`(\pm a, 0, b)` and bar end :math:`(0, b, -a)`,

    .. math:: \gamma\,(0,\ 2a - 4b,\ 2b - 4a) + \lambda\,(0, 0, 2a) = \mathbf 0,

    holds exactly when :math:`b = a/2` and :math:`\lambda = \tfrac32\gamma`
    (bars 2a long, a apart).  Beyond the book: the benchmark structure of
    TsgFEM and MuJoCo comparisons.

    Parameters
    ----------
    length : float
        Bar length 2a (m).
    gamma : float
        String force density (N/m); bars get :math:`-1.5\gamma`.

    Returns
    -------
    Structure
        Nodes 0-3: the pair of bars along z (x = 0), 4-7 along x, 8-11 along
        y; bars (0, 2), (1, 3), (4, 6), (5, 7), (8, 10), (9, 11); the 24
        strings (each :math:`a\sqrt{3/2}` long) in increasing order of their
        node pairs; force densities :math:`-1.5\gamma` (bars), :math:`\gamma`.
    """
    _positive(length=length, gamma=gamma)
    a = length / 2
    base = np.array([[0.0, 0.0, 0.0, 0.0], [a / 2, -a / 2, a / 2, -a / 2], [a, a, -a, -a]])
    # x-y-z cyclic: pair along z (x = 0), along x (y = 0), along y (z = 0)
    nodes = np.hstack([base, np.roll(base, 1, axis=0), np.roll(base, 2, axis=0)])
    bars = np.array([[0, 2], [1, 3], [4, 6], [5, 7], [8, 10], [9, 11]])
    diff = nodes[:, :, None] - nodes[:, None, :]
    dist = np.sqrt(np.einsum("cij,cij->ij", diff, diff))
    near = np.isclose(dist, a * np.sqrt(1.5), rtol=1e-9)
    strings = np.argwhere(np.triu(near, 1))
    sigma = np.concatenate([np.full(6, -1.5 * gamma), np.full(len(strings), gamma)])
    return Structure(nodes, bars=bars, strings=strings, force_density=sigma)
