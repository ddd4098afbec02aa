r"""The structure as a MuJoCo model (MJCF XML): rigid rods, one-sided string tendons.

:func:`to_mjcf` writes the rod model of Chapter 5 in MuJoCo's terms, so that a
tenseg structure can be simulated, controlled or put into a scene with other
MuJoCo models:

* **bars** are rigid bodies (``b0``, ``b1``, ... in bar order) of uniform mass,
  the thin rod of (5.11): mass :math:`m`, inertia :math:`J = m\ell^2/12` about
  the transverse axes and :math:`m(r^2 + r_i^2)/2` about the rod's axis, at
  most :math:`J` (a body needs a positive definite inertia that meets the
  triangle inequality; the strings act on the axis, so
  the spin stays zero and the axial value does not change the motion of the
  nodes).  A free rod has a ``freejoint`` (in the plane: two slide joints and
  a hinge about z).  A rod with a supported end has slide joints along the
  directions the node may move and a ball joint (a hinge in the plane) at
  the node: a pinned end (every coordinate fixed) is a ball joint to the
  world, an end on a plane (``z`` fixed) two slides and a ball.  A rod fixed
  at both ends is a body without joints.  A rod with two supported ends
  otherwise is refused (MuJoCo's joint tree holds one supported end).
* **nodes** are sites ``n0``, ``n1``, ... at the bar ends, in the world (a
  node on no bar fixed in every direction), or on a point-mass body ``p<i>``
  with slide joints along its free directions (a node on no bar that may
  move).  In a class-k structure (k bars at a node, Sec. 1.4.1) the node's
  site ``n<i>`` is on the lowest-numbered of its bars; each other bar has a
  site ``n<i>@b<r>`` joined to it by an equality constraint ``connect`` (a
  ball joint, soft as MuJoCo's constraints are: its time constant is two
  time steps, the stiffest the solver takes).
* **strings** are spatial tendons ``s0``, ``s1``, ... (string order) between
  the sites of their nodes.  By default each is a linear spring of stiffness
  :math:`\kappa` with the dead band ``springlength="0 l0"``: MuJoCo's spring
  force is zero while the length lies in :math:`[0, l^0]`, so the string
  pulls with :math:`\kappa(\ell - l^0)` when longer than its rest length and
  never pushes, (5.18).  With ``actuated=True`` the tendons carry no spring
  and each string's force comes from a general actuator ``a<k>`` whose
  control is the rest length: force :math:`\kappa(u - \ell) - c\dot\ell`,
  limited to :math:`(-\infty, 0]` (it pulls only), so that
  ``data.ctrl[k] = l0`` gives the same string and changing ``data.ctrl`` is
  a cable motor.
* **loads** of the structure are constant forces on their nodes: actuators
  ``load<i>`` (after the string actuators) with no gain and a constant bias,
  acting whatever the control, so that a loaded structure is in equilibrium
  too (a load on a node fixed in every direction goes to its support).

Member data come from the structure's elastic law
(:attr:`~tenseg.Structure.member_properties`): string stiffnesses (or the
``stiffness`` option); rest lengths as given, else from the force densities
through (2.7), :math:`l^0 = \ell(1 - \gamma/\kappa)`
(:func:`tenseg.rest_length_from_force_density`); rod masses (or
``rod_mass``).  A structure with its self-stress is then in equilibrium in
MuJoCo at its own geometry.  Strings are massless (assumption b of Chapter 5).

The model has no gravity unless asked (``gravity=True`` is 9.80665 m/s^2 along
-z, -y in the plane), a directional light for MuJoCo's viewer, and a keyframe
``equilibrium`` (the structure's configuration; with ``actuated=True`` also the
controls ``l0``: MuJoCo resets controls to zero, so start from
``mujoco.mj_resetDataKeyframe(model, data, model.key("equilibrium").id)``).
Rods do not collide with each other; they collide with geoms of MuJoCo's
default contact type that a user adds (a floor).  Rods are dark red and
tendons blue, the colours of :func:`tenseg.plot.draw` and ``tenseg view``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from typing import Any, NamedTuple
from xml.sax.saxutils import quoteattr

import numpy as np

from .._colors import BAR_COLOR, STRING_COLOR, rgba_text
from ..errors import StructureError
from ..io.problems import counted
from ..structure import Structure, as_structure
from ..validation import MAX_MAGNITUDE, check_choice, check_real

__all__ = ["INTEGRATORS", "MIN_INERTIA", "MIN_TIMESTEP", "STANDARD_GRAVITY", "to_mjcf",
           "write_mjcf"]

#: Gravitational acceleration of ``gravity=True`` (m/s^2).
STANDARD_GRAVITY = 9.80665

#: MuJoCo integrators accepted by ``integrator=``.
INTEGRATORS = ("RK4", "Euler", "implicit", "implicitfast")

#: Steps per period of the fastest string-rod oscillation in the automatic time step.
_STEPS_PER_PERIOD = 40.0
_MAX_TIMESTEP = 1e-3
#: The smallest time step written (s): MuJoCo's mjMINVAL.  Below it a second of motion takes
#: more than 1e15 steps, and a step rounds to nothing against the time.
MIN_TIMESTEP = 1e-15
#: The smallest mass (kg) and principal moment of inertia (kg m^2) of a moving body written:
#: MuJoCo refuses inertias whose eigenvalues it finds below about 1e-13 ("inertia must have
#: positive eigenvalues"), and masses below mjMINVAL = 1e-15.
MIN_INERTIA = 1e-12
# the member colours of draw and view
_BAR_RGBA = rgba_text(BAR_COLOR)
_STRING_RGBA = rgba_text(STRING_COLOR)


def _f(x: Any) -> str:
    """Numbers as MJCF text, each with repr precision (an exact round trip).

    ``repr`` prints every finite double as a finite number that reads back as
    itself (a nonzero value never as 0, a finite one never as inf); a value
    that is not finite is a bug of the caller, refused here rather than
    written as ``inf`` or ``nan`` that MuJoCo would load.
    """
    flat = np.ravel(np.asarray(x, dtype=float))
    if not np.isfinite(flat).all():
        raise StructureError("the MuJoCo model would hold a number that is not finite; "
                             "express the structure in other units (metres, kilograms, "
                             "newtons of ordinary size)")
    return " ".join(repr(float(v)) for v in flat.tolist())


# ------------------------------------------------------------------ member data
def _per_item(value: Any, count: int, name: str, what: str, label: Callable[[int], str],
              *, allow_zero: bool = False) -> np.ndarray:
    """One finite positive (or non-negative) value per item, a scalar repeated."""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be a number or one number per {what}; "
                             f"got {value!r}") from None
    if arr.ndim == 0:
        arr = np.full(count, float(arr))
    if arr.shape != (count,):
        raise StructureError(f"{name} has {counted(arr.size, 'values')}; expected one number "
                             f"or {count}, one per {what}")
    bad = np.flatnonzero(~np.isfinite(arr) | ((arr < 0) if allow_zero else (arr <= 0)))
    if bad.size:
        k = int(bad[0])
        sign = "non-negative" if allow_zero else "positive"
        raise StructureError(f"{name} of {label(k)} is {float(arr[k]):g}; it must be finite "
                             f"and {sign}")
    big = np.flatnonzero(np.abs(arr) > MAX_MAGNITUDE)
    if big.size:
        k = int(big[0])
        raise StructureError(f"{name} of {label(k)} is {float(arr[k]):g}, beyond 1e50, the "
                             "largest magnitude tenseg writes (so that every product MuJoCo "
                             "forms stays a finite float); express the structure in other units")
    return arr


def _string_law(s: Structure, stiffness: Any) -> tuple[np.ndarray, np.ndarray]:
    """(kappa, l0) of every string: the structure's, or ``stiffness`` with l0 from (2.7)."""
    from ..members import rest_length_from_force_density

    kb, ns = s.n_bars, s.n_strings
    props = s.member_properties

    def label(j: int) -> str:
        return s.member_label(kb + j)

    if stiffness is None:
        kappa = props.stiffness[kb:].copy()
        miss = np.flatnonzero(~np.isfinite(kappa))
        if miss.size:
            raise StructureError(
                f"stiffness of {label(int(miss[0]))} is unknown ({miss.size} of {ns} strings "
                "have none); give stiffness=... (N/m; tenseg export --stiffness K), store it "
                "with with_stiffness(bars=..., strings=...), or give materials and sections")
    else:
        kappa = _per_item(stiffness, ns, "stiffness", "string", label)
    l0 = np.full(ns, np.nan)
    given = s.rest_length
    if given is not None:
        # given rest lengths are the strings' own (a slack string keeps its l0 > l)
        l0[:] = given[kb:]
    sigma = np.where(np.isfinite(l0), np.nan, props.force_density[kb:])
    known = np.isfinite(sigma)
    if known.any():
        # Bars are rigid rods here: their entries only fill the arrays of the law's check
        # (a stiffness above any force density keeps (2.7) quiet for them).
        sig_b = np.nan_to_num(props.force_density[:kb])
        full = rest_length_from_force_density(
            s, force_density=np.r_[sig_b, np.where(known, sigma, 0.0)],
            stiffness=np.r_[np.abs(sig_b) + 1.0, kappa])
        l0[known] = full[kb:][known]
    miss = np.flatnonzero(~np.isfinite(l0))
    if miss.size:
        raise StructureError(
            f"rest length of {label(int(miss[0]))} is unknown ({miss.size} of {ns} strings); "
            "give the structure its prestress (force densities: tenseg.prestress, then "
            "with_force_density) or rest lengths (with_rest_length)")
    return kappa, l0


def _rod_masses(s: Structure, rod_mass: Any, moving: np.ndarray) -> np.ndarray:
    kb = s.n_bars
    if rod_mass is not None:
        return _per_item(rod_mass, kb, "rod_mass", "bar", s.member_label)
    mass = s.member_properties.mass[:kb].copy()
    bad = np.flatnonzero(moving & ~(mass > 0))
    if bad.size:
        k = int(bad[0])
        state = "unknown" if not np.isfinite(mass[k]) else f"{float(mass[k]):g} kg"
        raise StructureError(
            f"mass of {s.member_label(k)} is {state}: a rod needs a mass > 0; give "
            "rod_mass=... (kg; tenseg export --rod-mass M), store masses with with_mass, or "
            "give materials and sections (rho A l)")
    return np.where(mass > 0, mass, 0.0)


def _check_rod_inertia(s: Structure, mass: np.ndarray, J: np.ndarray, length: np.ndarray,
                       moving: np.ndarray, given: bool) -> None:
    """Refuse a moving rod whose mass or inertia m l^2/12 is below MuJoCo's smallest."""
    bad = np.flatnonzero(moving & ((mass < MIN_INERTIA) | (J < MIN_INERTIA)))
    if not bad.size:
        return
    k = int(bad[0])
    need = max(MIN_INERTIA, 12.0 * MIN_INERTIA / float(length[k]) ** 2)
    name = "rod_mass" if given else "mass"
    raise StructureError(
        f"{name} of {s.member_label(k)} is {float(mass[k]):g} kg: with its length "
        f"{float(length[k]):g} m its inertia m l^2/12 is {float(J[k]):.3g} kg m^2, below "
        f"{MIN_INERTIA:g}, the smallest MuJoCo accepts; give rods of at least {need:.3g} kg "
        "(rod_mass=..., tenseg export --rod-mass M) or express the structure in other units")


def _point_masses(s: Structure, point_mass: Any, nodes: np.ndarray) -> np.ndarray:
    """Masses of the moving nodes on no bar: given, else half the mass of their strings."""
    if nodes.size == 0:
        return np.zeros(0)
    label = s.topology.node_label
    if point_mass is not None:
        pm = _per_item(point_mass, nodes.size, "point_mass", "node on no bar",
                       lambda k: label(int(nodes[k])))
        _check_point_masses(pm, nodes, label, "point_mass")
        return pm
    kb = s.n_bars
    ms = s.member_properties.mass[kb:]
    strings = s.strings
    half = 0.5 * (np.bincount(strings[:, 0], weights=np.nan_to_num(ms), minlength=s.n_nodes)
                  + np.bincount(strings[:, 1], weights=np.nan_to_num(ms), minlength=s.n_nodes))
    unknown = np.zeros(s.n_nodes, dtype=bool)
    unknown[strings[~np.isfinite(ms)].ravel()] = True
    bad = np.flatnonzero(unknown[nodes] | ~(half[nodes] > 0))
    if bad.size:
        i = int(nodes[bad[0]])
        raise StructureError(
            f"{label(i)} is on no bar and may move, but has no mass (half the mass of its "
            "strings, which are massless or of unknown mass): give point_mass=... (kg; "
            "tenseg export --point-mass M), string masses (with_mass), or fix the node")
    _check_point_masses(half[nodes], nodes, label, "mass")
    return half[nodes]


def _check_point_masses(pm: np.ndarray, nodes: np.ndarray, label: Callable[[int], str],
                        name: str) -> None:
    """Refuse a point mass below MuJoCo's smallest (MIN_INERTIA kg)."""
    bad = np.flatnonzero(pm < MIN_INERTIA)
    if bad.size:
        k = int(bad[0])
        raise StructureError(
            f"{name} of {label(int(nodes[k]))} (on no bar) is {float(pm[k]):g} kg, below "
            f"{MIN_INERTIA:g} kg, the smallest MuJoCo accepts; give point_mass=... (kg; "
            "tenseg export --point-mass M) or express the structure in other units")


# ------------------------------------------------------------------ supports
def _fixed_directions(s: Structure) -> dict[int, np.ndarray]:
    """Orthonormal fixed directions (rows, d columns) of every supported node."""
    d = s.dim
    parts: dict[int, list[np.ndarray]] = {}
    mask = s.supports
    for i in np.flatnonzero(mask.any(axis=0)).tolist():
        parts.setdefault(i, []).append(np.eye(d)[mask[:, i]])
    for roller in s.rollers:
        parts.setdefault(roller.node, []).append(roller.fixed)
    out: dict[int, np.ndarray] = {}
    for i, rows in parts.items():
        _, sv, Vt = np.linalg.svd(np.vstack(rows))
        out[i] = Vt[: int(np.count_nonzero(sv > 1e-12 * sv[0]))]
    return out


def _free_directions(D: np.ndarray | None, d: int) -> np.ndarray:
    """Orthonormal directions (rows, padded to 3-D) along which a node may move."""
    if D is None or D.shape[0] == 0:
        E = np.eye(d)
    elif D.shape[0] == d:
        E = np.zeros((0, d))
    else:
        _, _, Vt = np.linalg.svd(D)
        E = Vt[D.shape[0]:]
        # axis-aligned supports give axis-aligned slides (clean numbers in the file)
        E[np.abs(E) < 1e-15] = 0.0
    out = np.zeros((E.shape[0], 3))
    out[:, :d] = E
    return out


def _gravity(gravity: Any, d: int) -> np.ndarray:
    if gravity is None or gravity is False:
        return np.zeros(3)
    down = np.zeros(3)
    down[d - 1] = -1.0
    if gravity is True:
        return STANDARD_GRAVITY * down
    if np.ndim(gravity) == 0:
        return check_real("gravity", gravity, low=0.0, high=MAX_MAGNITUDE,
                          hint="magnitude in m/s^2, pointing along -z (-y in the plane)") * down
    try:
        v = np.array(gravity, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        v = np.zeros(0)
    if v.shape != (d,) or not np.isfinite(v).all() or (np.abs(v) > MAX_MAGNITUDE).any():
        raise StructureError(f"gravity must be False, True, a magnitude or a finite vector of "
                             f"{d} numbers (m/s^2); got {gravity!r}")
    out = np.zeros(3)
    out[:d] = v
    return out


# ------------------------------------------------------------------ the model
def to_mjcf(structure: Structure, *, stiffness: Any = None, rod_mass: Any = None,
            point_mass: Any = None, damping: Any = 0.0, gravity: Any = False,
            timestep: float | None = None, integrator: str = "RK4", actuated: bool = False,
            radius: float | None = None, model_name: str = "tenseg") -> str:
    r"""The structure as MJCF text for MuJoCo (see the module notes for the model).

    Parameters
    ----------
    structure : Structure
        Class 1 or class k (shared nodes become ``connect`` constraints), 2-D
        (in the plane z = 0, with planar joints) or 3-D.
    stiffness : float or array_like (strings,), optional
        String stiffness :math:`\kappa` (N/m); default the structure's.  Given
        rest lengths stay; otherwise they follow from the force densities
        and this stiffness, (2.7), so that the prestress is kept.
    rod_mass : float or array_like (bars,), optional
        Rod masses (kg); default the structure's (given, or :math:`\rho A\ell`).
    point_mass : float or array_like, optional
        Mass (kg) of every node on no bar that may move, one value or one per
        such node (in node order); default half the mass of its strings.
    damping : float or array_like (strings,)
        String damping c (N s/m).  MuJoCo's tendon damping acts whether the
        string is taut or slack; with ``actuated=True`` it is part of the
        actuator force and pulls only.
    gravity : bool, float or array_like (d,)
        False (default): none; True: 9.80665 m/s^2 along -z (-y in the plane);
        a magnitude along that direction; or a vector.
    timestep : float, optional
        MuJoCo's time step (s).  Default: 1/40 of the period of the fastest
        string-rod oscillation (:math:`2\pi\sqrt{m_e/k_n}` with the
        effective mass :math:`m/4` of a rod end, the point masses, and the
        summed string stiffness :math:`k_n` at each node), and as short beside
        the damping rate :math:`c_n/m_e` (unless MuJoCo takes the damping
        implicitly: ``implicit`` or ``implicitfast`` with passive strings), at
        most 1e-3 s.  Given or automatic, it is at least :data:`MIN_TIMESTEP`
        (1e-15 s, MuJoCo's mjMINVAL); members that need a shorter step are
        refused, naming the stiffness and the rod masses.  A given step must
        be stable: :math:`\omega\,dt \le 2` and, where the damping is explicit,
        :math:`(c_n/m_e)\,dt \le 2`, or it is refused naming ``timestep``.
    integrator : {"RK4", "Euler", "implicit", "implicitfast"}
    actuated : bool
        Strings as actuators whose controls are the rest lengths (see the
        module notes); default passive dead-band springs.
    radius : float, optional
        Capsule radius of the rods (m), for pictures and contacts with added
        geoms; default the bars' section radius, else 1/50 of the longest bar.
    model_name : str

    Returns
    -------
    str
        The MJCF document.  Load it with ``mujoco.MjModel.from_xml_string``.

    Raises
    ------
    StructureError
        Missing data (a string without stiffness or rest length, a rod
        without mass, a movable node on no bar without mass), a rod with two
        supported ends that are not both fixed, bad options; a value beyond
        1e50; a moving rod or point mass whose mass or inertia is below
        :data:`MIN_INERTIA` (1e-12, the smallest MuJoCo's eigenvalue test of
        the inertia takes); a time step below :data:`MIN_TIMESTEP`.

    Examples
    --------
    >>> from tenseg.topologies import regular_prism
    >>> xml = to_mjcf(regular_prism(3), stiffness=100.0, rod_mass=1.0)
    >>> xml.count("<freejoint/>"), xml.count("<spatial ")
    (3, 9)
    """
    s = as_structure(structure)
    integrator = check_choice("integrator", integrator, INTEGRATORS)
    if not isinstance(actuated, bool | np.bool_):
        raise StructureError(f"actuated must be True or False; got {actuated!r}")
    if not isinstance(model_name, str):
        raise StructureError(f"model_name must be text; got {model_name!r}")
    grav = _gravity(gravity, s.dim)
    kappa, l0, c = _string_data(s, stiffness, damping)
    nodes = _node_roles(s)
    mass = _rod_masses(s, rod_mass, ~nodes.still)
    pm = _point_masses(s, point_mass, nodes.loose)
    rods = _rod_bodies(s, mass, nodes.still, radius, rod_mass is not None)
    omega, rate = _rates(s, kappa, c, rods.mass, nodes.still, nodes.loose, pm)
    # MuJoCo's implicit integrators take a passive tendon's damping implicitly (not an
    # actuator's, whose force is clamped to pull only: measured, it diverges as RK4 does);
    # every integrator takes the springs explicitly
    explicit = integrator in ("RK4", "Euler") or bool(actuated)
    dt = _time_step(timestep, omega, rate, explicit, integrator)
    out = _preamble(model_name, dt, integrator, grav, rods)
    equality: list[str] = []
    out += _worldbody(s, nodes, rods, pm, equality)
    out += _equalities(equality, dt)
    out += _tendons(s, kappa, l0, c, bool(actuated), rods.site_size)
    loaded = _loaded_nodes(s, ~nodes.full)
    out += _actuators(s, kappa, c, bool(actuated), loaded)
    out += _keyframe(l0, loaded, bool(actuated))
    return "\n".join(out) + "\n"


def _keyframe(l0: np.ndarray, loaded: np.ndarray, actuated: bool) -> list[str]:
    """The keyframe ``equilibrium`` (with the rest lengths as controls when actuated) and the
    end of the document."""
    ctrl = np.r_[l0, np.zeros(loaded.size)] if actuated else np.zeros(0)
    key = f' ctrl="{_f(ctrl)}"' if ctrl.size else ""
    return ["  <keyframe>", f'    <key name="equilibrium"{key}/>', "  </keyframe>", "</mujoco>"]


def _string_data(s: Structure, stiffness: Any, damping: Any
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(kappa, l0, damping c) of every string (see :func:`_string_law`)."""
    kb, ns = s.n_bars, s.n_strings
    if not ns:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    kappa, l0 = _string_law(s, stiffness)
    c = _per_item(damping, ns, "damping", "string", lambda j: s.member_label(kb + j),
                  allow_zero=True)
    return kappa, l0, c


class _Nodes(NamedTuple):
    """What the supports make of the nodes and bars."""

    fixed: dict[int, np.ndarray]   # the fixed directions of every supported node
    full: np.ndarray               # (n,) fixed in every direction
    still: np.ndarray              # (bars,) both ends fixed in every direction
    owner: np.ndarray              # (n,) the lowest-numbered bar at the node (bars: none)
    loose: np.ndarray              # the nodes on no bar that may move (point masses)


class _Rods(NamedTuple):
    """The bodies of the rods, padded to 3-D: geometry, inertia, capsule radii."""

    P: np.ndarray                  # (3, n) the nodes
    centre: np.ndarray             # (3, bars)
    u: np.ndarray                  # (3, bars) unit rod vectors
    length: np.ndarray
    mass: np.ndarray               # 0 for a rod held still with an inertia below MuJoCo's
    J: np.ndarray                  # m l^2 / 12
    Ja: np.ndarray                 # axial inertia, at most J
    radius: np.ndarray             # capsule radius
    site_size: float


def _node_roles(s: Structure) -> _Nodes:
    """Fixed directions, nodes fixed in every direction, bars held still, the bar that holds
    each node's site, and the nodes on no bar that may move."""
    n, kb = s.n_nodes, s.n_bars
    fixed = _fixed_directions(s)
    full = np.array([i in fixed and fixed[i].shape[0] == s.dim for i in range(n)], dtype=bool)
    bars = s.bars
    still = full[bars[:, 0]] & full[bars[:, 1]] if kb else np.zeros(0, dtype=bool)
    # the node's site is on its lowest-numbered bar; other bars connect to it
    owner = np.full(n, kb, dtype=np.intp)
    np.minimum.at(owner, bars.ravel(), np.repeat(np.arange(kb), 2))
    loose = np.flatnonzero(~(owner < kb) & ~full)
    return _Nodes(fixed, full, still, owner, loose)


def _rod_bodies(s: Structure, mass: np.ndarray, still: np.ndarray, radius: float | None,
                given: bool) -> _Rods:
    """The rods as thin uniform bodies (5.11): centre, axis, inertia J = m l^2/12 and an axial
    inertia kept below J, capsule radii.

    Raises
    ------
    StructureError
        A bad ``radius``; a moving rod whose mass or inertia is below :data:`MIN_INERTIA`.
    """
    d, kb = s.dim, s.n_bars
    bars = s.bars
    P = np.zeros((3, s.n_nodes))
    P[:d] = s.nodes
    vec = P[:, bars[:, 1]] - P[:, bars[:, 0]] if kb else np.zeros((3, 0))
    length = np.linalg.norm(vec, axis=0)
    centre = 0.5 * (P[:, bars[:, 0]] + P[:, bars[:, 1]]) if kb else np.zeros((3, 0))
    sections = s.sections
    if radius is None:
        r_show = (sections.radius[:kb].copy() if sections is not None
                  else np.full(kb, 0.02 * float(length.max(initial=1.0))))
    else:
        r_show = np.full(kb, check_real("radius", radius, low=0.0, low_open=True,
                                        hint="capsule radius of the rods, m"))
    r_in = sections.inner_radius[:kb] if sections is not None else np.zeros(kb)
    r_axial = sections.radius[:kb] if sections is not None else r_show
    J = mass * length**2 / 12.0
    _check_rod_inertia(s, mass, J, length, ~still, given)
    # a fixed rod's inertia plays no part: none is written where it would be below MuJoCo's
    mass = np.where(still & (J < MIN_INERTIA), 0.0, mass)
    J = np.where(mass > 0, J, 0.0)
    # a thin rod's axial inertia, kept below J: MuJoCo checks the triangle inequality
    # J + J >= J_a of the principal moments, which a short thick section would break.  It is
    # kept above 1e-6 J and MIN_INERTIA too (the spin about the axis stays zero: no string
    # acts off the axis, so the value does not change the motion), or MuJoCo's eigenvalue
    # test of the full inertia matrix fails for a slender or light rod.
    Ja = np.minimum(np.maximum(0.5 * mass * (r_axial**2 + r_in**2),
                               np.maximum(1e-6 * J, MIN_INERTIA)), J)
    u = vec / np.where(length > 0, length, 1.0)
    site_size = float(np.median(r_show)) if kb else 0.02 * float(np.ptp(P, axis=1).max() or 1.0)
    return _Rods(P, centre, u, length, mass, J, Ja, r_show, site_size)


def _time_step(timestep: float | None, omega: float, rate: float, explicit: bool,
               integrator: str) -> float:
    """The given time step, checked for stability, or the automatic one (see :func:`to_mjcf`).

    Raises
    ------
    StructureError
        A step below :data:`MIN_TIMESTEP` (automatic: the members are too stiff for
        the rods), or a given step on which the strings diverge.
    """
    if timestep is None:
        dt = _auto_timestep(omega, rate if explicit else 0.0)
        if not dt >= MIN_TIMESTEP:
            shown = f"{dt:.2g} s" if math.isfinite(dt) and dt > 0 else "0 s (it underflows)"
            raise StructureError(
                f"the MuJoCo time step these members need (1/40 of the fastest string-rod "
                f"period) is {shown}, below {MIN_TIMESTEP:g} s, the smallest MuJoCo steps "
                "meaningfully; soften the strings (stiffness=..., tenseg export --stiffness) "
                "or make the rods heavier (rod_mass=..., tenseg export --rod-mass)")
        return dt
    dt = check_real("timestep", timestep, low=MIN_TIMESTEP, high=1.0,
                    hint="MuJoCo's time step in s, from 1e-15, MuJoCo's smallest, to 1")
    _check_stable_step(dt, omega, rate, explicit, integrator)
    return dt


# ------------------------------------------------------------------ the XML
def _preamble(model_name: str, dt: float, integrator: str, grav: np.ndarray,
              rods: _Rods) -> list[str]:
    """The lines up to the world body's own sites: compiler, options, visual, defaults, light."""
    P, site_size = rods.P, rods.site_size
    top = 0.5 * (P.min(axis=1) + P.max(axis=1))
    top[2] = P[2].max() + float(np.ptp(P, axis=1).max() or 1.0)
    return [f"<mujoco model={quoteattr(model_name)}>",
            '  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>',
            f'  <option timestep="{_f(dt)}" integrator="{integrator}" gravity="{_f(grav)}"/>',
            "  <visual>",
            f'    <scale forcewidth="{_f(site_size)}" contactwidth="{_f(site_size)}"/>',
            "  </visual>",
            "  <default>",
            f'    <site size="{_f(site_size)}" rgba="0.2 0.2 0.2 1"/>',
            "  </default>",
            "  <worldbody>",
            # a sun above the structure, for MuJoCo's viewer and renderer (no effect on motion)
            f'    <light name="sun" directional="true" castshadow="false" pos="{_f(top)}" '
            'dir="0 0 -1"/>',
            '    <site name="world" pos="0 0 0" size="1e-9" rgba="0 0 0 0"/>']


def _worldbody(s: Structure, nodes: _Nodes, rods: _Rods, pm: np.ndarray,
               equality: list[str]) -> list[str]:
    """The world's node sites, the rod bodies and the point-mass bodies, to ``</worldbody>``;
    ``equality`` gains the ``connect`` constraints of shared nodes."""
    d, P, site_size = s.dim, rods.P, rods.site_size
    out = [f'    <site name="n{i}" pos="{_f(P[:, i])}"/>'
           for i in np.flatnonzero(~(nodes.owner < s.n_bars) & nodes.full).tolist()]
    for r in range(s.n_bars):
        out += _rod_body(r, s.bars[r], nodes.owner, nodes.fixed, nodes.full, d, P,
                         rods.centre[:, r], rods.u[:, r], rods.length[r], rods.mass[r],
                         rods.J[r], rods.Ja[r], rods.radius[r], bool(nodes.still[r]), s,
                         equality)
    for i, m_i in zip(nodes.loose.tolist(), pm.tolist(), strict=True):
        E = _free_directions(nodes.fixed.get(i), d)
        # the body only slides: its inertia plays no part, but MuJoCo checks it
        inertia = max(0.4 * m_i * site_size**2, MIN_INERTIA)
        out += [f'    <body name="p{i}" pos="{_f(P[:, i])}">',
                *(f'      <joint name="p{i}.slide{a}" type="slide" axis="{_f(e)}"/>'
                  for a, e in enumerate(E)),
                f'      <inertial pos="0 0 0" mass="{_f(m_i)}" '
                f'diaginertia="{_f(inertia)} {_f(inertia)} {_f(inertia)}"/>',
                f'      <geom type="sphere" size="{_f(site_size)}" contype="2" conaffinity="1" '
                'rgba="0.2 0.2 0.2 1"/>',
                f'      <site name="n{i}"/>',
                "    </body>"]
    out.append("  </worldbody>")
    return out


def _equalities(equality: list[str], dt: float) -> list[str]:
    """The ``connect`` constraints of the nodes that bars share, as stiff as the step allows."""
    if not equality:
        return []
    # the stiffest time constant MuJoCo's solver takes at this step (2 dt): joints that
    # give a hundred times less than with the default 0.02 s
    return ["  <equality>",
            *(e.replace("<connect ", f'<connect solref="{_f(2 * dt)} 1" ') for e in equality),
            "  </equality>"]


def _tendons(s: Structure, kappa: np.ndarray, l0: np.ndarray, c: np.ndarray, actuated: bool,
             site_size: float) -> list[str]:
    """The strings as spatial tendons: dead-band springs (5.18), or bare when actuated."""
    if not s.n_strings:
        return []
    sections = s.sections
    width = (float(np.median(sections.radius[s.n_bars:])) if sections is not None
             else 0.3 * site_size)
    out = ["  <tendon>"]
    for j, (a, b) in enumerate(s.strings.tolist()):
        law = ("" if actuated else
               f' stiffness="{_f(kappa[j])}" damping="{_f(c[j])}" springlength="0 {_f(l0[j])}"')
        out += [f'    <spatial name="s{j}"{law} width="{_f(width)}" rgba="{_STRING_RGBA}">',
                f'      <site site="n{a}"/>', f'      <site site="n{b}"/>', "    </spatial>"]
    out.append("  </tendon>")
    return out


def _actuators(s: Structure, kappa: np.ndarray, c: np.ndarray, actuated: bool,
               loaded: np.ndarray) -> list[str]:
    """The string actuators (controls = rest lengths) and the constant loads."""
    ns = s.n_strings
    if not ((actuated and ns) or loaded.size):
        return []
    out = ["  <actuator>"]
    if actuated:
        for j in range(ns):
            # force = kappa (u - l) - c ldot: the string of (5.18) with rest length
            # u = ctrl; the force range keeps it pulling only
            out.append(f'    <general name="a{j}" tendon="s{j}" gainprm="{_f(kappa[j])}" '
                       f'biastype="affine" biasprm="0 {_f(-kappa[j])} {_f(-c[j])}" '
                       'forcelimited="true" forcerange="-inf 0"/>')
    W = np.zeros((3, s.n_nodes))
    W[:s.dim] = s.loads if s.loads is not None else 0.0
    for i in loaded.tolist():
        # a constant force: no gain, a bias of 1 times the gear, the load in the frame of
        # the world site (refsite), whatever the control
        out.append(f'    <general name="load{i}" site="n{i}" refsite="world" '
                   f'gear="{_f(W[:, i])} 0 0 0" gainprm="0" biastype="affine" '
                   'biasprm="1 0 0"/>')
    out.append("  </actuator>")
    return out


def _rod_body(r: int, ends: np.ndarray, owner: np.ndarray, fixed: dict[int, np.ndarray],
              full: np.ndarray, d: int, P: np.ndarray, centre: np.ndarray, u: np.ndarray,
              length: float, mass: float, J: float, Ja: float, radius: float, still: bool,
              s: Structure, equality: list[str]) -> list[str]:
    """The body of rod r: joints for its supports, inertia, capsule and end sites."""
    i, j = (int(e) for e in ends)
    own = [e for e in (i, j) if owner[e] == r]
    held = [e for e in own if e in fixed]
    joints: list[str] = []
    if still:
        pass  # both ends fixed in every direction: a body without joints
    elif len(held) == 2:
        raise StructureError(
            f"{s.member_label(r)} has supports at both nodes {[i, j]} and they are not both "
            "fixed in every direction: MuJoCo's joints hold one supported end per rod; fix "
            "both ends (xyz) or free one")
    elif held:
        e = held[0]
        for a, axis in enumerate(_free_directions(fixed[e], d)):
            joints.append(f'      <joint name="b{r}.slide{a}" type="slide" axis="{_f(axis)}"/>')
        at = _f(P[:, e] - centre)
        joints.append(f'      <joint name="b{r}.ball" type="ball" pos="{at}"/>' if d == 3 else
                      f'      <joint name="b{r}.hinge" type="hinge" axis="0 0 1" pos="{at}"/>')
    elif d == 3:
        joints.append("      <freejoint/>")
    else:
        joints += [f'      <joint name="b{r}.x" type="slide" axis="1 0 0"/>',
                   f'      <joint name="b{r}.y" type="slide" axis="0 1 0"/>',
                   f'      <joint name="b{r}.hinge" type="hinge" axis="0 0 1"/>']
    # thin-rod inertia in the world-aligned body frame: J (I - u u^T) + J_a u u^T
    inertia = J * (np.eye(3) - np.outer(u, u)) + Ja * np.outer(u, u)
    fi = inertia[[0, 1, 2, 0, 0, 1], [0, 1, 2, 1, 2, 2]]
    lines = [f'    <body name="b{r}" pos="{_f(centre)}">', *joints,
             f'      <inertial pos="0 0 0" mass="{_f(mass)}" fullinertia="{_f(fi)}"/>',
             f'      <geom type="capsule" size="{_f(radius)}" fromto="{_f(-0.5 * length * u)} '
             f'{_f(0.5 * length * u)}" contype="2" conaffinity="1" rgba="{_BAR_RGBA}"/>']
    for e in (i, j):
        pos = _f(P[:, e] - centre)
        if owner[e] == r:
            lines.append(f'      <site name="n{e}" pos="{pos}"/>')
        else:
            lines.append(f'      <site name="n{e}@b{r}" pos="{pos}"/>')
            equality.append(f'    <connect name="n{e}@b{r}" site1="n{e}@b{r}" site2="n{e}"/>')
    lines.append("    </body>")
    return lines


def _loaded_nodes(s: Structure, movable: np.ndarray) -> np.ndarray:
    """Nodes with a nonzero load that can move (a fixed node's load goes to its support)."""
    if s.loads is None:
        return np.zeros(0, dtype=np.intp)
    return np.flatnonzero(np.any(s.loads != 0, axis=0) & movable)


def _rates(s: Structure, kappa: np.ndarray, c: np.ndarray, mass: np.ndarray,
           still: np.ndarray, loose: np.ndarray, pm: np.ndarray) -> tuple[float, float]:
    """(fastest string-rod frequency sqrt(k_n / m_e) in rad/s, fastest damping rate
    c_n / m_e in 1/s) over the moving nodes; 0 where there is none, inf on overflow."""
    n = s.n_nodes
    if kappa.size == 0:
        return 0.0, 0.0
    strings = s.strings

    def at_nodes(w: np.ndarray) -> np.ndarray:
        return (np.bincount(strings[:, 0], weights=w, minlength=n)
                + np.bincount(strings[:, 1], weights=w, minlength=n))

    m_eff = np.full(n, np.inf)
    bars = s.bars
    moving = np.flatnonzero(~still)
    # a free rod's end moves as a mass m/4 (translation m and rotation J = m l^2/12)
    np.minimum.at(m_eff, bars[moving].ravel(), np.repeat(0.25 * mass[moving], 2))
    m_eff[loose] = pm
    ok = np.isfinite(m_eff) & (m_eff > 0)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        omega2 = np.where(ok, at_nodes(kappa) / m_eff, 0.0)
        rate = np.where(ok, at_nodes(c) / m_eff, 0.0)
    top = float(omega2.max(initial=0.0))
    return (math.sqrt(top) if math.isfinite(top) else math.inf,
            float(rate.max(initial=0.0)))


def _auto_timestep(omega: float, rate: float) -> float:
    """1/40 of the shortest period 2 pi / omega, and as short beside the damping rate
    (omega dt = rate dt = 2 pi / 40), at most 1e-3 s (see :func:`to_mjcf`)."""
    fastest = max(omega, rate)
    if not fastest > 0:
        return _MAX_TIMESTEP
    if not math.isfinite(fastest):
        return 0.0  # refused by the caller, naming the options
    step = 2.0 * math.pi / fastest / _STEPS_PER_PERIOD
    return min(_MAX_TIMESTEP, float(f"{step:.2g}"))


#: Largest omega dt (and, for the explicit integrators, damping rate times dt) of a given
#: time step: explicit Euler is stable to 2 on an oscillation, RK4 to 2.8; beyond, the
#: model blows up within a few steps.
_MAX_STEP_RATE = 2.0


def _check_stable_step(dt: float, omega: float, rate: float, explicit: bool,
                       integrator: str) -> None:
    """Refuse a given time step on which MuJoCo's integration of these strings diverges."""
    def bound(x: float) -> str:
        return f"{_MAX_STEP_RATE / x:.2g} s" if x > 0 and math.isfinite(x) else "0 s"

    if omega * dt > _MAX_STEP_RATE:
        raise StructureError(
            f"timestep {dt:g} s is too long for these strings: the fastest string-rod "
            f"oscillation ({omega:.3g} rad/s) needs a step below {bound(omega)} or "
            f"{integrator} diverges; give a shorter step (timestep=..., tenseg export "
            "--timestep) or leave it out (1/40 of the period is chosen), or soften the strings "
            "(--stiffness)")
    if explicit and rate * dt > _MAX_STEP_RATE:
        raise StructureError(
            f"timestep {dt:g} s is too long for the string damping: its fastest rate "
            f"({rate:.3g} 1/s) needs a step below {bound(rate)} with {integrator}; give a "
            "shorter step (timestep=..., tenseg export --timestep) or leave it out"
            + ("" if integrator in ("implicit", "implicitfast") else
               ", or use --integrator implicit (which takes a passive string's damping "
               "implicitly)"))


def write_mjcf(structure: Structure, path: str | os.PathLike[str], **options: Any) -> None:
    """Write :func:`to_mjcf` of the structure (with ``options``) to ``path``, atomically.

    Raises
    ------
    StructureError
        As :func:`to_mjcf`.
    tenseg.errors.OutputError
        When the file cannot be written.
    """
    from ..io.atomic import atomic_write

    atomic_write(path, to_mjcf(structure, **options).encode())
