r"""Member constitutive laws of Secs. 2.2-2.3: linear springs and strings.

A member k with axial stiffness :math:`\kappa_k` and rest length
:math:`l^0_k` stores :math:`V_k = \tfrac12\kappa_k(\|\mathbf m_k\| - l^0_k)^2`;
its force density is (2.6)

.. math:: \sigma_k = \kappa_k\left(1 - \frac{l^0_k}{\|\mathbf m_k\|}\right),

inverted as :math:`l^0 = \|\mathbf m\|(1 - \sigma/\kappa)`, which needs
:math:`\kappa > \sigma` (2.7).  A string is slack (:math:`\sigma = 0`) when
it is shorter than its rest length.  The internal nodal forces are
:math:`\mathbf F = -\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C`
(Sec. 2.2 with the sign of ERRATA 3).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.sparse as sp

from .errors import StructureError
from .kernels import force_density_law, internal_forces, rest_length_law
from .structure import Structure
from .validation import check_member_signs, check_member_values

__all__ = [
    "force_density_from_rest_length",
    "lumped_node_masses",
    "mass_matrix",
    "member_force_densities",
    "member_stiffness",
    "nodal_forces",
    "rest_length_from_force_density",
]


def _own(structure: Structure, name: str) -> np.ndarray | None:
    """The structure's given value of ``name``, else the law's when known for every member."""
    given = getattr(structure, name)
    if given is not None:
        return np.asarray(given)
    props = structure.member_properties
    return getattr(props, name) if props.known(name) else None


def force_density_from_rest_length(
    structure: Structure, rest_length: Any = None, stiffness: Any = None
) -> np.ndarray:
    r"""Force densities of linear members at the current geometry, eq. (2.6).

    .. math:: \sigma_k = \kappa_k (1 - l^0_k / \|\mathbf m_k\|)

    Strings shorter than their rest length are slack and get
    :math:`\sigma = 0` (Sec. 2.3); bars act in tension and compression.

    Parameters
    ----------
    structure : Structure
    rest_length, stiffness : array_like, shape (m,), optional
        Default to the structure's own ``rest_length`` and ``stiffness``.

    Returns
    -------
    numpy.ndarray, shape (m,)

    Raises
    ------
    StructureError
        When rest lengths or stiffnesses are missing, not finite or not
        positive (naming the first such member).
    """
    m = structure.n_members
    l0 = _own(structure, "rest_length") if rest_length is None else rest_length
    kappa = _own(structure, "stiffness") if stiffness is None else stiffness
    if l0 is None or kappa is None:
        raise StructureError(
            "force densities from rest lengths need both rest_length and stiffness; "
            "set them with with_rest_length / with_stiffness"
        )
    l0 = check_member_values(l0, m, "rest length", structure.member_label)
    kappa = check_member_values(kappa, m, "stiffness", structure.member_label)
    check_member_signs(l0, "rest length", structure.member_label)
    check_member_signs(kappa, "stiffness", structure.member_label)
    return force_density_law(kappa, l0, structure.lengths, structure.is_bar)


def rest_length_from_force_density(
    structure: Structure, force_density: Any = None, stiffness: Any = None
) -> np.ndarray:
    r"""Rest lengths that give the force densities at the current geometry.

    .. math:: l^0_k = \|\mathbf m_k\| (1 - \sigma_k / \kappa_k), \qquad \kappa_k > \sigma_k \ (2.7)

    Raises
    ------
    StructureError
        Naming the first member with :math:`\kappa \le \sigma` (the rest
        length would be zero or negative), or a string in compression.
    """
    m = structure.n_members
    sigma = _own(structure, "force_density") if force_density is None else force_density
    kappa = _own(structure, "stiffness") if stiffness is None else stiffness
    if sigma is None or kappa is None:
        raise StructureError(
            "rest lengths need force densities and stiffnesses; compute a prestress first "
            "(tenseg.prestress) and set stiffness with with_stiffness"
        )
    sigma = check_member_values(sigma, m, "force density", structure.member_label)
    kappa = check_member_values(kappa, m, "stiffness", structure.member_label)
    check_member_signs(kappa, "stiffness", structure.member_label)
    push = np.flatnonzero(~structure.is_bar & (sigma < 0))
    if push.size:
        k = int(push[0])
        raise StructureError(
            f"force density of {structure.member_label(k)} is {sigma[k]:.6g}: strings cannot push"
        )
    bad = np.flatnonzero(kappa <= sigma)
    if bad.size:
        k = int(bad[0])
        raise StructureError(
            f"rest length would be non-positive: stiffness {kappa[k]:.6g} <= force density "
            f"{sigma[k]:.6g} for {structure.member_label(k)} (2.7); use a stiffer member or "
            "less prestress"
        )
    return rest_length_law(kappa, sigma, structure.lengths)


def _own_or_fail(structure: Structure, name: str, message: str) -> np.ndarray:
    own = _own(structure, name)
    if own is None:
        raise StructureError(message)
    return own


def member_force_densities(structure: Structure, force_density: Any = None) -> np.ndarray:
    """The force densities to use: the argument, else the structure's own.

    The structure's own are the given ones or, without them, those of the
    elastic law (rest lengths with stiffnesses, :mod:`tenseg.elastic`).
    Raises :class:`StructureError` when neither is available.
    """
    if force_density is None:
        return _own_or_fail(structure, "force_density", (
            "no force densities: pass force_density=... or store them with "
            "with_force_density (tenseg.prestress finds a feasible set)"))
    return check_member_values(force_density, structure.n_members, "force density",
                               structure.member_label)


def member_stiffness(structure: Structure, stiffness: Any = None) -> np.ndarray:
    """The axial stiffnesses to use: the argument, else the structure's own.

    The structure's own are the given ones or those of the elastic law
    (E A / l0 from materials and sections, :mod:`tenseg.elastic`).
    """
    if stiffness is None:
        return _own_or_fail(structure, "stiffness", (
            "no stiffness: pass stiffness=... (N/m), store it with "
            "with_stiffness(bars=..., strings=...), or give materials and sections "
            "(with_materials, with_sections) for E A / l0"))
    kappa = check_member_values(stiffness, structure.n_members, "stiffness",
                                structure.member_label)
    check_member_signs(kappa, "stiffness", structure.member_label, allow_zero=True)
    return kappa


def nodal_forces(structure: Structure, force_density: Any = None) -> np.ndarray:
    r"""Internal nodal forces :math:`\mathbf F = -\mathbf N\mathbf C^T\boldsymbol\Sigma\mathbf C`.

    Vectorised over members: member k adds :math:`+\sigma_k\mathbf m_k` at its
    start node and :math:`-\sigma_k\mathbf m_k` at its end node.  A tension
    member pulls its two nodes together.

    Returns
    -------
    numpy.ndarray, shape (d, n)
    """
    sigma = member_force_densities(structure, force_density)
    return internal_forces(structure.nodes, structure.members, sigma)


def _member_masses(structure: Structure, mass: Any) -> np.ndarray:
    if mass is None:
        return structure.member_properties.require(
            "mass", "give masses (with_mass), or materials and sections (with_materials, "
            "with_sections) for rho A l")
    arr = check_member_values(mass, structure.n_members, "mass", structure.member_label)
    check_member_signs(arr, "mass", structure.member_label, allow_zero=True)
    return arr


def lumped_node_masses(structure: Structure, mass: Any = None) -> np.ndarray:
    r"""Node masses of the lumped model: half of every member's mass at each of its nodes.

    .. math:: \mu_i = \tfrac12\sum_{k \ni i} \text{mass}_k,
              \qquad \sum_i \mu_i = \sum_k \text{mass}_k

    Returns
    -------
    numpy.ndarray, shape (n,), kg
    """
    ms = _member_masses(structure, mass)
    mem = structure.members
    n = structure.n_nodes
    return 0.5 * (np.bincount(mem[:, 0], weights=ms, minlength=n)
                  + np.bincount(mem[:, 1], weights=ms, minlength=n))


def mass_matrix(structure: Structure, kind: str = "lumped", *, mass: Any = None,
                keep_supports: bool = False) -> sp.csr_matrix:
    r"""Mass matrix of the members, sparse and symmetric, on the nodal displacements.

    A member of mass :math:`\mu_k` between nodes i and j contributes, with
    displacements ordered like ``vec(H)`` (node-major),

    * ``"lumped"``: :math:`\tfrac12\mu_k\mathbf I_d` to each of its two nodes
      (a diagonal matrix);
    * ``"consistent"``: the uniform rod with linear interpolation along its
      length, :math:`\frac{\mu_k}{6}\begin{bmatrix}2 & 1\\ 1 & 2\end{bmatrix}\otimes\mathbf I_d`
      (kinetic energy :math:`\tfrac12\int_0^1 \mu_k\|(1-s)\dot{\mathbf n}_i
      + s\dot{\mathbf n}_j\|^2 ds`).

    Both give the total mass along every axis: :math:`\mathbf e^T\mathbf M\mathbf e
    = \sum_k\mu_k` for a rigid translation :math:`\mathbf e` of unit speed.

    Parameters
    ----------
    structure : Structure
    kind : {"lumped", "consistent"}
    mass : array_like, shape (m,), optional
        Member masses (kg); default the structure's (given, or rho A l).
    keep_supports : bool
        Return the full ``d n x d n`` matrix; by default it is restricted to the
        free coordinates like the stiffness matrix (:math:`\mathbf T^T\mathbf M\mathbf T`).

    Returns
    -------
    scipy.sparse.csr_matrix
    """
    if kind not in ("lumped", "consistent"):
        raise StructureError(f"kind must be 'lumped' or 'consistent'; got {kind!r}")
    ms = _member_masses(structure, mass)
    d, n = structure.dim, structure.n_nodes
    if kind == "lumped":
        node = lumped_node_masses(structure, ms)
        M = sp.diags(np.repeat(node, d), format="csr")
    else:
        mem = structure.members
        c = np.arange(d)
        ri = (d * mem[:, 0])[:, None] + c  # (m, d)
        rj = (d * mem[:, 1])[:, None] + c
        w = np.broadcast_to(ms[:, None], ri.shape)
        rows = np.concatenate([ri, rj, ri, rj]).ravel()
        cols = np.concatenate([ri, rj, rj, ri]).ravel()
        vals = np.concatenate([w / 3, w / 3, w / 6, w / 6]).ravel()
        M = sp.csr_matrix((vals, (rows, cols)), shape=(d * n, d * n))
    if keep_supports:
        return M
    return structure.topology.restrict_matrix(M)
