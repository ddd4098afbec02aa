r"""The Michell design family (Chapter 4): ``tenseg design michell`` and its check.

The minimal-volume Michell truss for a bending load (Secs. 4.4-4.5,
Theorem 4.3): :func:`michell_design` and its cross-validation against the
general machinery (:func:`check_michell`), with the family's record
:data:`FAMILY`.  The generator :func:`tenseg.topologies.michell_topology`
builds its structure.  The closed forms of Chapter 4 are in
:mod:`tenseg.formulas.michell` (geometry, spirals, the force recursion) and
:mod:`tenseg.formulas.michell_volume` (Theorem 4.2's signs, the volume (4.25),
its optimum, the joint mass); this module exports every one of their names.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import StructureError
from ..formulas.complexity import ComplexityCurve
from ..formulas.michell import (
    _DEG,
    MichellForces,
    MichellGeometry,
    _order,
    michell_angles,
    michell_band_matrices,
    michell_continuous_spiral,
    michell_forces,
    michell_geometry,
    michell_load_forces,
    michell_node_index,
    michell_node_number,
    michell_parameters,
    michell_spiral,
)
from ..formulas.michell_volume import (
    MichellOptimum,
    MichellSigns,
    _rho,
    michell_cost,
    michell_cost_limit,
    michell_joint_complexity,
    michell_joint_cost,
    michell_normalized_cost,
    michell_optimal_beta,
    michell_optimal_cost,
    michell_optimal_phi,
    michell_optimum,
    michell_overlap_rho,
    michell_sign_pattern,
    michell_total_angle,
    michell_total_angle_limit,
    michell_volume,
)
from ..materials import STEEL, Material, check_material
from ..structure import Structure
from ..topologies.michell import michell_topology
from ..validation import check_int, check_positive, check_real
from .family import Family
from .result import DesignResult, MemberGroup
from .sizing import size_members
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
    curve, notes = (None, []) if joint_mass is None else _joint_mass_curve(rho_, joint_mass, q,
                                                                           n_max)
    q_used = curve.optimal_n if q is None and curve is not None else _order(q)
    opt = michell_optimum(rho_, q_used)
    theta = _design_theta(theta_deg, opt)
    values = _optimum_values(opt, r0 * w * abs(math.sin(theta)) * opt.J_prime
                             / mat.yield_strength, mat, curve)
    notes += _optimum_notes(opt, rho_)
    parameters: dict[str, Any] = {"rho": rho_, "q": q_used, "r0": r0, "rq": rho_ * r0, "w": w,
                                  "theta_deg": math.degrees(theta), "material": mat.name}
    if joint_mass is not None:
        parameters["joint_mass"] = float(joint_mass)
    groups, structure = ((), None) if opt.overlaps else _sized_truss(opt, theta, r0, w, mat,
                                                                      build, notes)
    return DesignResult(family="michell", parameters=parameters, n=q_used,
                        mass_ratio=float(values.get("J_total", opt.J_prime)), curve=curve,
                        groups=groups, structure=structure, notes=tuple(notes), values=values,
                        quantity=("J_total = J'_q* + mu q (q + 1)" if joint_mass is not None
                                  else "normalised volume J'_q*"))


def _joint_mass_curve(rho: float, joint_mass: Any, q: Any, n_max: Any
                      ) -> tuple[ComplexityCurve, list[str]]:
    """The J_total curve of the joint mass (Sec. 4.5.2), reaching a given q, and its note."""
    mu = check_positive("joint_mass", joint_mass,
                        "joint mass ratio mu: > 0 for a finite optimal order")
    if n_max is not None:
        n_max = check_int("n_max", n_max, 2, "largest order of the J_total curve")
    curve = michell_joint_complexity(rho, mu, q_max=n_max)
    if q is not None and _order(q) > int(curve.n[-1]):
        curve = michell_joint_complexity(rho, mu, q_max=_order(q))
    return curve, [f"joint mass mu = {mu:g}: optimal order q* = {curve.optimal_n} of "
                   "J_total = J'_q* + mu q (q + 1) (Sec. 4.5.2; the book prints the first "
                   "term with its sign flipped, ERRATA 18)"]


def _optimum_values(opt: MichellOptimum, volume: float, mat: Material,
                    curve: ComplexityCurve | None) -> dict[str, Any]:
    """The values of the design: the optimum's angles and volume index, its volume and mass."""
    values: dict[str, Any] = {
        "phi": opt.phi, "beta": opt.beta, "phi_deg": opt.phi * _DEG, "beta_deg": opt.beta * _DEG,
        "a": opt.a, "c": opt.c, "J_prime": opt.J_prime, "J_prime_limit": opt.J_prime_limit,
        "J_prime_ratio": opt.J_prime / opt.J_prime_limit, "total_angle": opt.total_angle,
        "total_angle_deg": opt.total_angle * _DEG, "total_angle_limit": opt.total_angle_limit,
        "volume": volume, "mass": mat.density * volume}
    if opt.q >= 3:
        values["overlap_rho"] = float(michell_overlap_rho(opt.q))
    if curve is not None:
        values["optimal_q"] = curve.optimal_n
        values["J_total"] = curve.at(opt.q)
    return values


def _optimum_notes(opt: MichellOptimum, rho: float) -> list[str]:
    """The optimum's relations, the sizing rule and whether the truss overlaps itself."""
    notes = [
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
    elif rho <= math.exp(-math.pi):
        notes.append("rho <= e^-pi: the continuum (q -> inf) would overlap (Fig. 4.8)")
    return notes


def _sized_truss(opt: MichellOptimum, theta: float, r0: float, w: float, mat: Material,
                 build: bool, notes: list[str]) -> tuple[tuple[MemberGroup, ...],
                                                         Structure | None]:
    """The member groups from the recursion's forces and, when built, the sized truss.

    A truss too large to build is named in ``notes``.
    """
    load = {(0, 0): w * complex(math.cos(theta), math.sin(theta))}
    forces = michell_load_forces(opt.q, opt.phi, opt.beta, load, r0=r0)
    groups = _michell_groups(forces, mat)
    if build and opt.q <= MAX_BUILD_ORDER:
        s = michell_topology(opt.q, opt.phi, opt.beta, r0, theta=theta, w=w)
        return groups, size_members(s, mat, cases=[forces.member_force], bars="yield").apply(s)
    if build:
        notes.append(f"structure not built: q = {opt.q} > {MAX_BUILD_ORDER} "
                     f"({opt.q * (opt.q + 1)} members)")
    return groups, None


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
    from ..statics.forces import solve_member_forces  # SciPy: imported when it is solved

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


#: The Michell family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="michell", summary="Michell topologies under a bending load (Chapter 4)",
                design=michell_design, check=check_michell, generator=michell_topology,
                work_bytes_per_member=2200.0)
