r"""One simulation of a structure, summed up: :class:`SimulationRun` and :func:`simulation_run`.

:func:`simulation_run` is the whole of a run from a structure: the rod model
(:func:`~tenseg.dynamics.rod_model`, Chapter 5), the start (the structure's
configuration, or a reproducible random displacement of relative size ``perturb``),
the integration (:func:`~tenseg.dynamics.simulate` with the integrator given) and the
summary of it: the settings, the cost, the energies (kinetic, string potential,
gravity) at the start and the end and their drift, the largest
:math:`|\|b_j\| - 1|`, the slack events and the largest motion of a node.  That
summary is a :class:`SimulationRun`, a :class:`~tenseg.results.Result` (strict JSON,
text, ``.plot()``); ``tenseg simulate`` (:mod:`tenseg.cli.simulate`) checks its
options, calls it and prints it.

The structure's member data are used as they are: complete them first (the
commands use :data:`tenseg.member_model.DEFAULT_MEMBERS`) and pass what was
assumed as ``assumed``, so that the summary says it.

>>> from tenseg.dynamics import RK4
>>> from tenseg.topologies import class1_prism
>>> run = simulation_run(class1_prism(), 0.001, RK4(1e-4), perturb=1e-4)
>>> run.steps, run.formulation, bool(run.max_unit_error < 1e-9)
(10, 'free', True)
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..results import Result, strict_data

if TYPE_CHECKING:
    from ..structure import Structure
    from . import RK4, Adaptive, RodModel, SimulationResult

__all__ = ["SimulationRun", "energy_parts", "saved_state_bytes", "simulation_batch",
           "simulation_run", "structure_size"]


# --------------------------------------------------------------------------- the summary
@dataclass(frozen=True, eq=False)
class SimulationRun(Result):
    r"""One simulation summed up (what ``tenseg simulate`` reports): settings, cost, energies.

    Attributes
    ----------
    label : str
        The structure (file name, or generator with its parameters).
    dim, nodes, rods, strings : int
        Dimension and counts of the structure.
    formulation : str
        ``"free"`` (Theorem 5.1, :math:`(\ddot Q + Q \Xi) M = F_Q`, (5.37)) or
        ``"constrained"`` (:math:`M(q)\ddot q + g = H f_q`, (5.49)-(5.51)).
    n_state : int
        Length of the state :math:`x = (q, \dot q)`.
    integrator : str
        As the simulation names it (``"RK4(dt=0.0001)"``, ``"DOP853"`` ...).
    t_end : float
        Simulated time (s).
    dt : float or None
        RK4 step (s); the largest step of an adaptive run, or None.
    steps : int
        Integrator steps taken.
    saved : int
        States kept in the result (``save_every``).
    wall_s : float
        Wall time of the integration (s), without building the model.
    steps_per_s, simulated_per_wall_s : float
        ``steps / wall_s`` and ``t_end / wall_s``.
    perturb : float
        Relative size of the initial displacement (0: none).
    seed : int
    gravity : tuple of float
        The gravity vector used (zeros without ``--gravity``).
    damping : float
        Linear string damping (N s/m).
    energy_initial, energy_final : float
        Total energy T + V_strings + V_gravity at the start and the end (J).
    energy_parts_initial, energy_parts_final : dict
        ``{"kinetic": T, "strings": V_s, "gravity": V_g}`` (J).
    energy_change : float
        ``energy_final - energy_initial`` (J).  Zero up to the integration
        error when there is no damping (the strings are conservative, slack
        or not); negative with damping (dissipation, not an error).
    energy_drift : float
        :meth:`SimulationResult.energy_drift`: the largest
        :math:`|E(t) - E(0)|` over the run relative to the energy in motion
        (kinetic + string + gravity exchanged).
    max_unit_error : float
        Largest :math:`\max_j |\|b_j\| - 1|` over the saved states: how far
        the integration left the rod-length constraint (5.6).
    slack_events : int
        Number of taut-to-slack switches of any string over the saved states.
    slack_final : int
        Strings slack at the end.
    tension_final_min, tension_final_max : float
        Smallest and largest string tension at the end (N).
    max_motion : float
        Largest displacement of a node from its starting position over the
        saved states (m): how much the structure moved.
    max_motion_node : str
        The node that moved most.
    size : float
        The structure's size (the diagonal of its bounding box, m), the scale
        of ``--perturb`` and of ``max_motion``.
    assumed : tuple of str
        What the member model (:mod:`tenseg.member_model`) assumed for member
        data the structure does not give.
    notes : tuple of str
        The defaults the model applied (member data the structure lacks) and
        remarks on the run.
    output : str or None
        The ``.npz`` file written, if any.
    core : str
        ``"compiled"`` (:class:`~tenseg.dynamics.CompiledRK4`, numba) or ``"numpy"``
        (the reference path, also where the compiled core was asked for and numba is
        missing: the notes then say so once).
    """

    label: str
    dim: int
    nodes: int
    rods: int
    strings: int
    formulation: str
    n_state: int
    integrator: str
    t_end: float
    dt: float | None
    steps: int
    saved: int
    wall_s: float
    steps_per_s: float
    simulated_per_wall_s: float
    perturb: float
    seed: int
    gravity: tuple[float, ...]
    damping: float
    energy_initial: float
    energy_final: float
    energy_parts_initial: dict[str, float]
    energy_parts_final: dict[str, float]
    energy_change: float
    energy_drift: float
    max_unit_error: float
    slack_events: int
    slack_final: int
    tension_final_min: float
    tension_final_max: float
    max_motion: float = 0.0
    max_motion_node: str = ""
    size: float = 0.0
    assumed: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    output: str | None = None
    extra: dict[str, Any] = field(default_factory=dict)
    core: str = "numpy"

    def _export(self) -> dict[str, Any]:
        data = super()._export()
        extra = data.pop("extra")
        # the simulation's own summary keys that this one does not already hold
        for key, value in extra.items():
            data.setdefault(key, value)
        return data

    def to_dict(self) -> dict[str, Any]:
        """Strict JSON data (see :class:`tenseg.results.Result`)."""
        return strict_data(self._export())

    def to_text(self) -> str:
        """The text summary ``tenseg simulate`` prints."""
        g = "none" if not any(self.gravity) else "(" + ", ".join(
            f"{v:.6g}" for v in self.gravity) + ") m/s^2"
        lines = [f"tenseg simulate: {self.label}", ""]
        lines.append(f"  structure           {self.dim}-D, {_count(self.nodes, 'node')}, "
                     f"{_count(self.rods, 'rod')}, {_count(self.strings, 'string')}")
        form = {"free": "free rods, Theorem 5.1 (5.37)",
                "constrained": "constrained rods, (5.49)-(5.51)"}.get(self.formulation,
                                                                    self.formulation)
        lines.append(f"  formulation         {form}; {self.n_state} state variables")
        lines.append(f"  integrator          {self.integrator}")
        core = {"compiled": "compiled (numba)", "numpy": "numpy (the reference)"}.get(
            self.core, self.core)
        lines.append(f"  core                {core}")
        start = ("the structure's configuration, at rest" if self.perturb == 0 else
                 f"perturbed, eps = {self.perturb:g} (seed {self.seed}), at rest")
        lines.append(f"  initial state       {start}")
        lines.append(f"  gravity, damping    {g}; {self.damping:g} N s/m")
        if self.assumed:
            lines.append("")
            lines.append("Assumed (member data the structure does not give)")
            lines.extend(f"  - {n}" for n in self.assumed)
        lines.append("")
        lines.append("Run")
        lines.append(f"  time span           0 .. {self.t_end:g} s")
        lines.append(f"  steps               {self.steps} ({self.saved} states saved)")
        lines.append(f"  wall time           {self.wall_s:.3g} s: {self.steps_per_s:,.0f} steps/s, "
                     f"{self.simulated_per_wall_s:.3g} simulated s per wall s")
        rel = self.max_motion / self.size if self.size > 0 else 0.0
        lines.append(f"  largest motion      {self.max_motion:.3g} m ({self.max_motion_node}), "
                     f"{rel:.3g} of the structure's size {self.size:.3g} m")
        lines.append("")
        lines.append(f"Energy (J)            {'initial':>13} {'final':>13}")
        for key, name in (("kinetic", "kinetic"), ("strings", "string potential"),
                          ("gravity", "gravity")):
            a = self.energy_parts_initial.get(key, math.nan)
            b = self.energy_parts_final.get(key, math.nan)
            lines.append(f"  {name:<19} {a + 0.0:>13.6g} {b + 0.0:>13.6g}")  # no "-0"
        lines.append(f"  {'total':<19} {self.energy_initial + 0.0:>13.6g} "
                     f"{self.energy_final + 0.0:>13.6g}")
        why = ("damping dissipates energy" if self.damping > 0 else
               "integration error: no damping, so the energy is conserved")
        lines.append(f"  change              {self.energy_change:.3g} J (final - initial)")
        lines.append(f"  largest drift       {self.energy_drift:.2g} of the energy in motion "
                     f"({why})")
        lines.append("")
        lines.append("Checks")
        lines.append(f"  max | ||b|| - 1 |   {self.max_unit_error:.3g}  (rod-length constraint "
                     "(5.6), not projected)")
        lines.append(f"  slack events        {self.slack_events}  (taut -> slack switches of any "
                     "string)")
        lines.append(f"  slack at the end    {self.slack_final} of {self.strings} strings; "
                     f"tensions {self.tension_final_min:.4g} .. {self.tension_final_max:.4g} N")
        if self.notes:
            lines.append("")
            lines.append("Defaults and notes")
            lines.extend(f"  - {n}" for n in self.notes)
        return "\n".join(lines)


def _count(n: int, what: str) -> str:
    return f"{n} {what}" + ("" if n == 1 else "s")


# --------------------------------------------------------------------------- the run
def structure_size(structure: Structure) -> float:
    """The size of a structure: the diagonal of its nodes' bounding box (m).

    The scale of ``perturb`` and of :attr:`SimulationRun.max_motion`.
    """
    return float(np.linalg.norm(np.ptp(np.asarray(structure.nodes, dtype=float), axis=1)))


def energy_parts(row: Any) -> dict[str, float]:
    """``{"kinetic": T, "strings": V_s, "gravity": V_g}`` (J) of one row of
    :attr:`SimulationResult.energy <tenseg.dynamics.SimulationResult.energy>`."""
    # + 0.0 turns -0.0 (a zero gravity term) into 0.0
    return {"kinetic": float(row[0]) + 0.0, "strings": float(row[1]) + 0.0,
            "gravity": float(row[2]) + 0.0}


def simulation_run(structure: Structure, t: float, integrator: RK4 | Adaptive, *,
                   label: str = "", gravity: bool = False, damping: float = 0.0,
                   perturb: float = 0.0, seed: int = 0, save_every: int = 1,
                   progress: Callable[[float], None] | None = None,
                   assumed: Sequence[str] = (), output: str | None = None) -> SimulationRun:
    r"""Simulate ``structure`` over ``[0, t]`` and sum the run up.

    Parameters
    ----------
    structure : Structure
        A class-1 structure with at least one bar, its member data complete
        (the rod model completes what it can and says so in its notes).
    t : float
        Simulated time (s), > 0.
    integrator : RK4 or Adaptive
        The integrator (:class:`~tenseg.dynamics.RK4`,
        :class:`~tenseg.dynamics.Adaptive`), with its step and its bounds.
    label : str
        The structure's name in the summary.
    gravity : bool
        Standard gravity (:data:`~tenseg.dynamics.STANDARD_GRAVITY`) along the
        last axis, downwards.
    damping : float
        Linear string damping c >= 0 (N s/m), active only while a string is taut.
    perturb : float
        Relative size eps >= 0 of a reproducible random displacement of every
        node from the structure's configuration (rod lengths kept); 0 starts in
        it.  The start is at rest.
    seed : int
        Seed of that displacement.
    save_every : int
        Keep every k-th step.
    progress : callable, optional
        Called with the fraction of the run done (:func:`~tenseg.dynamics.simulate`).
    assumed : sequence of str
        What was assumed for the member data the structure did not give
        (:attr:`SimulationRun.assumed`).
    output : str, optional
        Also write the whole run there (``.npz``, :meth:`SimulationResult.save
        <tenseg.dynamics.SimulationResult.save>`).

    Returns
    -------
    SimulationRun

    Raises
    ------
    StructureError
        For a structure the rod model cannot take (no bars, a bar of zero
        length or mass, class k > 1 ...).
    SolverError
        When the integration blows up or runs past the integrator's bounds.
    """
    # the package's public names, on call: tenseg.dynamics may export this module's names
    from . import rod_model, simulate

    model = rod_model(structure, gravity=True if gravity else None, damping=damping)
    # a start displaced past the float range overflows on the way to a later error; numpy's
    # warnings are never the message
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        x0 = model.perturbed_state(perturb, seed=seed) if perturb > 0 else model.initial_state()
    result = simulate(model, (0.0, t), x0, integrator=integrator, save_every=save_every,
                      progress=progress)
    if output is not None:
        result.save(output)
    return _summary(structure, model, result, integrator, label=label, t=t, damping=damping,
                    perturb=perturb, seed=seed, assumed=assumed, output=output)


def _step_of(integrator: RK4 | Adaptive) -> float | None:
    """The fixed step of RK4, the largest step of an adaptive integrator (None: unbounded)."""
    step = getattr(integrator, "dt", None)
    if step is None:
        step = getattr(integrator, "max_step", math.inf)
    return None if math.isinf(step) else float(step)


def _summary(structure: Structure, model: RodModel, result: SimulationResult,
             integrator: RK4 | Adaptive, *, label: str, t: float, damping: float,
             perturb: float, seed: int, assumed: Sequence[str],
             output: str | None) -> SimulationRun:
    """The :class:`SimulationRun` of a finished run: cost, energies, checks and motion."""
    energy = np.asarray(result.energy, dtype=float)
    tensions = np.asarray(result.tensions, dtype=float)
    slack = np.asarray(result.slack, dtype=bool)
    e0, e1 = float(energy[0, 3]), float(energy[-1, 3])
    wall = float(result.wall_s)
    steps = int(result.steps)
    summary: Mapping[str, Any] = result.summary() if hasattr(result, "summary") else {}
    motion, node = _largest_motion(structure, np.asarray(result.nodes, dtype=float))
    return SimulationRun(
        label=label, dim=int(structure.dim), nodes=int(structure.n_nodes),
        rods=int(structure.n_bars), strings=int(structure.n_strings),
        formulation=str(model.formulation), n_state=int(model.n_state),
        integrator=str(result.integrator), t_end=float(t), dt=_step_of(integrator),
        steps=steps, saved=int(energy.shape[0]), wall_s=wall,
        steps_per_s=steps / wall if wall > 0 else math.inf,
        simulated_per_wall_s=t / wall if wall > 0 else math.inf,
        perturb=perturb, seed=seed, gravity=tuple(float(v) for v in model.gravity),
        damping=damping, energy_initial=e0, energy_final=e1,
        energy_parts_initial=energy_parts(energy[0]),
        energy_parts_final=energy_parts(energy[-1]), energy_change=e1 - e0,
        energy_drift=float(result.energy_drift()),
        max_unit_error=float(np.max(result.unit_error)),
        slack_events=int(result.slack_events), slack_final=int(slack[-1].sum()),
        tension_final_min=float(tensions[-1].min()) if tensions.shape[1] else 0.0,
        tension_final_max=float(tensions[-1].max()) if tensions.shape[1] else 0.0,
        max_motion=motion, max_motion_node=node, size=structure_size(structure),
        assumed=tuple(assumed), notes=tuple(result.notes), output=output,
        extra={k: v for k, v in dict(summary).items() if isinstance(v, int | float | str)},
        core=_core_of(integrator, result))


def _core_of(integrator: RK4 | Adaptive, result: SimulationResult) -> str:
    """``"compiled"`` where the compiled loop ran, else ``"numpy"``."""
    from .fast import FALLBACK_NOTE, CompiledRK4

    ran = isinstance(integrator, CompiledRK4) and FALLBACK_NOTE not in result.notes
    return "compiled" if ran else "numpy"


def saved_state_bytes(structure: Structure) -> float:
    """The memory one saved state of a run of ``structure`` takes (bytes, estimated): the
    state (at most 2 d n numbers) twice (the recorder's list and the result's array) and
    its histories (nodes, rod points and vectors, tensions, slack, energies)."""
    d, n = int(structure.dim), int(structure.n_nodes)
    k, m_s = int(structure.n_bars), int(structure.n_strings)
    n_state = 2 * d * n
    return 8.0 * (2 * n_state + d * n + 2 * d * k + m_s + 5) + m_s + 112.0


def simulation_batch(structure: Structure, t: float, dt: float, *, copies: int,
                     label: str = "", gravity: bool = False, damping: float = 0.0,
                     prestress: Sequence[float] | None = None,
                     dampings: Sequence[float] | None = None, perturb: float = 0.0,
                     seed: int = 0, save_every: int = 1, max_wall_s: float = math.inf,
                     core: str = "auto", progress: Callable[[float], None] | None = None,
                     output: str | None = None) -> Any:
    r"""Simulate ``copies`` copies of ``structure`` over ``[0, t]`` with RK4 in one batch.

    Copy k starts displaced by ``perturb`` with seed ``seed + k`` and takes the k-th
    prestress level and damping where they are given (one value: every copy's);
    :func:`~tenseg.dynamics.simulate_batch` runs them (the compiled core's lanes, or
    the numpy path).  Before anything runs, the memory of the saved states of every
    copy is estimated and a batch over the limit (:mod:`tenseg.resources`) refused.

    Returns
    -------
    BatchResult
        With ``label``; written to ``output`` (``.npz``, :meth:`BatchResult.save`).

    Raises
    ------
    ResourceLimitError
        When the saved states would exceed the memory limit (naming the copies).
    StructureError, SolverError
        As :func:`~tenseg.dynamics.simulate_batch`.
    """
    from ..resources import check_memory, format_bytes
    from . import fast, rod_model, simulate_batch
    from .batch import batch_bytes

    model = rod_model(structure, gravity=True if gravity else None, damping=damping)
    steps = math.ceil(t / dt - 1e-9)
    saved = steps // save_every + 2
    in_turn = core == "numpy" or not fast.compiled_available()
    need = batch_bytes(int(model.n_state), copies, saved, in_turn) + saved * \
        saved_state_bytes(structure)
    check_memory(need, f"a batch of {copies:,} copies of {label or 'the structure'} with "
                 f"{saved:,} saved states each ({format_bytes(need / copies)} a copy)",
                 "give fewer --copies, a larger --save-every or a shorter --t")
    batch = simulate_batch(model, t, copies=copies, perturb=perturb, seed=seed,
                           prestress=_per_copy(prestress), damping=_per_copy(dampings), dt=dt,
                           save_every=save_every, max_wall_s=max_wall_s, core=core,
                           progress=progress, label=label)
    if output is not None:
        batch.save(output)
    return batch


def _per_copy(values: Sequence[float] | None) -> Any:
    """None, one value for every copy, or one per copy."""
    if values is None:
        return None
    return float(values[0]) if len(values) == 1 else [float(v) for v in values]


def _largest_motion(structure: Structure, nodes: np.ndarray) -> tuple[float, str]:
    """The largest displacement of a node from its start over the saved states (m), and
    the node's label."""
    motion = np.linalg.norm(nodes - nodes[:1], axis=1) if nodes.size else np.zeros((1, 1))
    if not motion.size:
        return 0.0, ""
    where = np.unravel_index(int(np.argmax(motion)), motion.shape)
    return float(motion[where]), structure.topology.node_label(int(where[1]))
