r"""Regular tensegrity prisms, minimal (Secs. 3.5-3.6) and non-minimal (Sec. 3.9).

Node placement of Sec. 3.11.1 (book line 2463) with the sign of ERRATA 16:
with :math:`\phi = 2\pi/p` and :math:`\mathbf R(\phi)` the rotation about z,

.. math::
    \mathbf n_i = \mathbf R(\phi)^i \begin{pmatrix} r_b\\ 0\\ 0\end{pmatrix},\qquad
    \mathbf n_{p+i} = \mathbf R(\phi)^{i+1}
        \begin{pmatrix} r_t\cos\alpha\\ +r_t\sin\alpha\\ h\end{pmatrix},
    \qquad i = 0,\dots,p-1,

bars :math:`\mathbf b_i = \mathbf n_{p+i}-\mathbf n_i`, bottom strings
:math:`\mathbf n_{(i+1) \bmod p}-\mathbf n_i`, top strings
:math:`\mathbf n_{p+(i+1) \bmod p}-\mathbf n_{p+i}`, vertical strings
:math:`\mathbf n_{p+(i-1) \bmod p}-\mathbf n_i` and diagonal strings
:math:`\mathbf n_{p+(i-2) \bmod p}-\mathbf n_i`.  As printed (with
:math:`-r_t\sin\alpha`) the prism has no self-stress.  Seen from above, the top
polygon is turned counter-clockwise by :math:`\alpha` and the bars climb as a
right-handed helix: this is the *right-handed* prism; the left-handed one is its
mirror image in the xz-plane (:math:`y \mapsto -y`).
"""

from __future__ import annotations

import numpy as np

from ..errors import StructureError
from ..formulas.prism import PrismForceDensities as PrismForceDensities
from ..formulas.prism import check_bar_count as _check_p
from ..formulas.prism import (
    check_loaded_twist,
    prism_admissible_twist,
    prism_loaded_force_densities,
)
from ..formulas.prism import prism_force_densities as prism_force_densities
from ..formulas.prism import prism_twist as prism_twist
from ..materials import check_constant
from ..structure import Structure
from ..validation import check_choice
from .registry import Param, check_size, register

__all__ = ["PrismForceDensities", "loaded_prism", "prism_force_densities", "prism_twist",
           "regular_prism"]

def _size(p: float, diagonal: bool = False, **_: object) -> tuple[float, float]:
    """(nodes, members) of :func:`regular_prism`: 2p nodes, p bars, 3p strings (4p with
    diagonals)."""
    p = float(p)
    return 2 * p, (5 if diagonal else 4) * p


@register("prism",
          Param("p", int, 3, "number of bars p >= 2"),
          Param("rb", float, 1.0, "bottom radius r_b (m)"),
          Param("rt", float, None, "top radius r_t (m), default r_b"),
          Param("h", float, 1.0, "height (m)"),
          Param("alpha-deg", float, None, "twist, default 90 - 180/p (3.50)"),
          Param("handedness", str, "right", "right- or left-handed", ("right", "left")),
          Param("diagonal", bool, False, "add p diagonal strings (non-minimal prism, Sec. 3.9)"),
          size=_size, bytes_per_member=300,
          summary="regular p-bar tensegrity prism, minimal or with diagonals (Figs. 3.28, 3.43)")
def regular_prism(p: int = 3, *, rb: float = 1.0, rt: float | None = None, h: float = 1.0,
                  alpha: float | None = None, handedness: str = "right",
                  diagonal: bool = False, lambda_: float = 1.0) -> Structure:
    r"""Regular p-bar tensegrity prism with its self-stress (Figs. 3.28, 3.29, 3.43).

    Minimal (``diagonal=False``): p bars and 3p strings, in equilibrium only at
    the twist :math:`\alpha = \pi/2 - \pi/p` (3.50), with the force densities
    (3.49) (book line 2156).  Non-minimal (``diagonal=True``): p more diagonal
    strings, in equilibrium for :math:`\pi/2 - \pi/p \le \alpha \le \pi/2`
    (3.67) with the force densities (3.66) (book line 2436); see
    :func:`prism_force_densities`.  Node placement and member numbering are
    those of Sec. 3.11.1 with the sign of ERRATA 16 (see the module docstring).

    Parameters
    ----------
    p : int
        Number of bars, p >= 2.  ``p = 2`` (minimal only) is the planar
        two-bar unit of Fig. 1.18 in the xz-plane: the two bottom (top)
        strings of the 2-gon join the same nodes and are one string carrying
        :math:`2\gamma_b` (:math:`2\gamma_t`), so it has 4 nodes, 2 bars and 4
        strings, and in 3-D it keeps an out-of-plane mechanism.
    rb, rt : float
        Bottom and top radii (m); ``rt`` defaults to ``rb``.
    h : float
        Height (m), h > 0.
    alpha : float, optional
        Twist (rad); default (3.50).  A minimal prism accepts only (3.50)
        (StructureError otherwise); with diagonals any twist in (3.67).
    handedness : {"right", "left"}
        The left-handed prism is the mirror image :math:`y\mapsto -y` of the
        right-handed one, with the same node and member numbering.
    diagonal : bool
        Add the p diagonal strings (non-minimal prism, Sec. 3.9).
    lambda_ : float
        Bar force density :math:`\lambda_b > 0` (N/m); every other force
        density scales with it.

    Returns
    -------
    Structure
        2p nodes ``n0..n{2p-1}`` (bottom first), bars ``b0..``, strings in the
        order bottom ``sb*``, top ``st*``, vertical ``sv*``, diagonal ``sd*``,
        carrying the force densities of (3.49) or (3.66).

    Examples
    --------
    >>> import numpy as np
    >>> from tenseg import nodal_forces
    >>> s = regular_prism(3)
    >>> s.n_bars, s.n_strings, round(float(np.degrees(prism_twist(3))), 6)
    (3, 9, 30.0)
    >>> bool(np.abs(nodal_forces(s)).max() < 1e-14)
    True
    """
    p = _check_p(p)
    rb, rt, h = _check_lengths(rb, rb if rt is None else rt, h)
    check_choice("handedness", handedness, ("right", "left"))
    if p == 2 and diagonal:
        raise StructureError("a 2-bar prism cannot have diagonal strings: each diagonal would "
                             "join the same nodes as a bar; use p >= 3")
    alpha = prism_admissible_twist(p, alpha, diagonal=bool(diagonal))
    fd = prism_force_densities(p, alpha, rho=rt / rb, lambda_=lambda_)
    strings, sigma, string_names = _prism_strings(p, fd, bool(diagonal))
    i = np.arange(p)
    return Structure(
        _prism_nodes(p, rb, rt, h, alpha, handedness), bars=np.column_stack([i, p + i]),
        strings=strings, force_density=np.concatenate([np.full(p, -lambda_), sigma]),
        node_names=tuple(f"n{k}" for k in range(2 * p)),
        bar_names=tuple(f"b{k}" for k in range(p)),
        string_names=string_names,
    )


def _check_lengths(rb: float, rt: float, h: float) -> tuple[float, float, float]:
    """(rb, rt, h) as lengths in range, within a factor 1e12 of each other."""
    rb, rt, h = (check_constant(name, v, "a length of the prism, m")
                 for name, v in (("rb", rb), ("rt", rt), ("h", h)))
    for name, v in (("rt", rt), ("h", h)):  # lengths 1e50 apart would lose one in rounding
        if not 1e-12 <= v / rb <= 1e12:
            raise StructureError(f"{name} = {v:g} m is {v / rb:.3g} times rb = {rb:g} m: the "
                                 "prism's lengths must lie within a factor 1e12 of each other "
                                 "(shorter members count as zero)")
    return rb, rt, h


def _prism_nodes(p: int, rb: float, rt: float, h: float, alpha: float,
                 handedness: str) -> np.ndarray:
    """The 2p nodes of Sec. 3.11.1 with the sign of ERRATA 16 (the module docstring):
    bottom ring first, the top ring turned by ``alpha``; mirrored in y if left-handed."""
    phi = 2 * np.pi / p
    i = np.arange(p)
    theta_t = (i + 1) * phi + alpha
    sign = 1.0 if handedness == "right" else -1.0
    nodes = np.vstack([
        np.concatenate([rb * np.cos(i * phi), rt * np.cos(theta_t)]),
        sign * np.concatenate([rb * np.sin(i * phi), rt * np.sin(theta_t)]),
        np.concatenate([np.zeros(p), np.full(p, h)]),
    ])
    if p == 2:
        # both sides of the 2-gon are one string (sin(alpha) = 0 keeps it planar)
        nodes[1] = 0.0
    return nodes


def _prism_strings(p: int, fd: PrismForceDensities, diagonal: bool
                   ) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """(strings, their force densities, their names): bottom ``sb*``, top ``st*``,
    vertical ``sv*`` and, with ``diagonal``, diagonal ``sd*`` strings; the 2-bar prism has
    one bottom and one top string carrying twice the force density."""
    i = np.arange(p)
    groups = [np.column_stack([i, (i + 1) % p]), np.column_stack([p + i, p + (i + 1) % p]),
              np.column_stack([i, p + (i - 1) % p])]
    sigmas = [fd.gamma_b, fd.gamma_t, fd.gamma_v]
    labels = ["sb", "st", "sv"]
    if diagonal:
        groups.append(np.column_stack([i, p + (i - 2) % p]))
        sigmas.append(fd.gamma_d)
        labels.append("sd")
    counts = [p] * len(groups)
    if p == 2:
        groups[0], groups[1] = groups[0][:1], groups[1][:1]
        counts[0] = counts[1] = 1
        sigmas[0], sigmas[1] = 2 * sigmas[0], 2 * sigmas[1]
    sigma = np.concatenate([np.full(c, g) for c, g in zip(counts, sigmas, strict=True)])
    names = tuple(f"{lab}{k}" for lab, c in zip(labels, counts, strict=True)
                  for k in range(c))
    return np.vstack(groups), sigma, names

def loaded_prism(p: int = 3, alpha: float | None = None, *, load: float = 1.0, r: float = 1.0,
                 h: float = 1.0) -> Structure:
    r"""Minimal regular prism crushed by :math:`f/p` on each of its 2p nodes (Sec. 1.4.1).

    The prism of Sec. 1.4.1 (book line 262) under a crushing load: equal radii
    r, height h, twist :math:`\alpha` anywhere in
    :math:`\pi/2 - \pi/p < \alpha \le \pi - 2\pi/p`, loads
    :math:`-f/p\,\mathbf e_z` on the top and :math:`+f/p\,\mathbf e_z` on
    the bottom nodes, and the force densities of
    :func:`tenseg.design.prism.prism_loaded_force_densities`, which balance
    them exactly.  Off the twist (3.50) the prism has no self-stress, so these
    are its only member forces under this load.  Nodes and members as in
    :func:`regular_prism` (``diagonal=False``).

    Parameters
    ----------
    p : int
        Number of bars, p >= 3.
    alpha : float, optional
        Twist (rad); default the middle of the range.
    load : float
        Total crushing load f > 0 (N).
    r, h : float
        Radius and height (m).

    Returns
    -------
    Structure
        With ``loads`` set and the loaded force densities.
    """
    p = _check_p(p, 3)
    check_size("loaded_prism", _size, 300, {"p": p})
    if alpha is None:
        alpha = 0.5 * (prism_twist(p) + np.pi - 2 * np.pi / p)
    alpha = float(check_loaded_twist(p, alpha))
    load = check_constant("load", load, "the crushing load f, N")
    fd = prism_loaded_force_densities(p, alpha, load, height=h)
    base = regular_prism(p, rb=r, h=h, alpha=prism_twist(p))
    # the geometry of regular_prism at another twist: turn the top ring
    phi = 2 * np.pi / p
    theta_t = (np.arange(p) + 1) * phi + alpha
    nodes = base.nodes.copy()
    nodes[0, p:], nodes[1, p:] = r * np.cos(theta_t), r * np.sin(theta_t)
    W = np.zeros((3, 2 * p))
    W[2, :p], W[2, p:] = load / p, -load / p
    sigma = np.concatenate([np.full(p, -fd.lambda_b), np.full(p, fd.gamma_b),
                            np.full(p, fd.gamma_t), np.full(p, fd.gamma_v)])
    return Structure(nodes, bars=base.bars, strings=base.strings, force_density=sigma, loads=W,
                     node_names=base.node_names, bar_names=base.bar_names,
                     string_names=base.string_names)
