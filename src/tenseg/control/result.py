r"""The record of a closed-loop run: :class:`ControlResult`, its summary and its ``.npz`` file.

At every saved time of the integration it keeps the state and what the law
makes of it: :math:`V(t)` (6.12) beside :math:`V(0)e^{-\delta t}`, the inputs
:math:`\mathbf u(t)` (force densities) and the string forces
:math:`u_i\|\mathbf s_i\|`, the margin :math:`\gamma(t)` of Lemma 6.2 (6.25),
the norm of the inputs, the distance :math:`\|\mathbf q - \mathbf q_d\|` to the
target and the drift :math:`\max_j|\|\mathbf b_j\| - 1|` of the rod constraint;
and of the whole run, every evaluation of the law (the integrator's stages
included): how many, the smallest margin, the infeasible ones.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import FileFormatError, MissingFileError
from ..io.atomic import atomic_write
from ..io.npz import Entry, printable, read_npz
from ..results import Null, Result, strict_data
from .rest_length import RestLengths, rest_lengths

__all__ = ["CONTROL_PLOTS", "ControlResult", "load_control"]

#: The ``kind`` values of :meth:`ControlResult.plot`.
CONTROL_PLOTS = ("lyapunov", "inputs", "margin", "coordinates", "error")

_FORMAT = "tenseg-control"
_VERSION = 1
#: name -> (kind, ndim, finite) of the arrays; the first axis of the time series is T
_SERIES = {"times": ("f", 1), "states": ("f", 2), "nodes": ("f", 3), "rod_vectors": ("f", 3),
           "rod_points": ("f", 3), "V": ("f", 1), "inputs": ("f", 2), "forces": ("f", 2),
           "string_lengths": ("f", 2), "rod_forces": ("f", 2), "margin": ("f", 1),
           "feasible": ("b", 1), "input_norm": ("f", 1), "error": ("f", 1), "unit_error": ("f", 1)}
_ARRAYS = {"target": ("f", 1), "target_inputs": ("f", 1), "target_rod_vectors": ("f", 2),
           "target_rod_points": ("f", 2), "u_min": ("f", 1),
           "stiffness": ("f", 1), "event_times": ("f", 1), "event_margins": ("f", 1)}
_SCALARS = {"norm": str, "delta": float, "band": float, "on_infeasible": str,
            "integrator": str, "steps": int, "rhs_calls": int, "wall_s": float,
            "evaluations": int, "infeasible_evaluations": int, "min_margin": float}
_TEXTS = ("notes", "string_labels")


@dataclass(frozen=True, eq=False)
class ControlResult(Result):
    r"""A closed-loop run of the Lyapunov law (Theorem 6.1, Lemma 6.2).

    Attributes
    ----------
    times : numpy.ndarray, shape (T,)
        Saved times (s).
    states : numpy.ndarray, shape (T, n_state)
        :math:`(\mathbf q, \dot{\mathbf q})`.
    nodes : numpy.ndarray, shape (T, d, n)
    rod_vectors, rod_points : numpy.ndarray, shape (T, d, k)
        :math:`\mathbf B` and :math:`\mathbf R`.
    V : numpy.ndarray, shape (T,)
        (6.12).
    inputs : numpy.ndarray, shape (T, M)
        The force densities :math:`\mathbf u` (N/m) the law gives at the saved states.
    forces : numpy.ndarray, shape (T, M)
        The string forces :math:`u_i\|\mathbf s_i\|` (N).
    string_lengths : numpy.ndarray, shape (T, M)
        :math:`\|\mathbf s_i\|` (m).
    rod_forces : numpy.ndarray, shape (T, k)
        The multipliers :math:`\lambda_j` of the rod constraint (N m;
        :meth:`AffineDynamics.rod_forces`): :math:`\lambda_j/\ell_j` is the axial force,
        negative in compression.
    margin : numpy.ndarray, shape (T,)
        :math:`\gamma` of (6.25) (inf where :math:`\alpha' = 0`).
    feasible : numpy.ndarray of bool, shape (T,)
    input_norm : numpy.ndarray, shape (T,)
        :math:`\|\mathbf u\|_p` in the norm the law minimises.
    error : numpy.ndarray, shape (T,)
        :math:`\|\mathbf q - \mathbf q_d\|`.
    unit_error : numpy.ndarray, shape (T,)
        :math:`\max_j|\|\mathbf b_j\| - 1|`.
    target, target_inputs : numpy.ndarray
        :math:`\mathbf q_d` and force densities :math:`\mathbf u_d` that hold it.
    target_rod_vectors, target_rod_points : numpy.ndarray, shape (d, k)
        :math:`\mathbf B_d` and :math:`\mathbf R_d` of the target.
    u_min, stiffness : numpy.ndarray, shape (M,)
        The floor of the inputs and the strings' stiffness (for :meth:`rest_lengths`).
    event_times, event_margins : numpy.ndarray
        The infeasible evaluations of the law (up to 10,000), time and margin.
    norm : str
        ``"1"``, ``"2"`` or ``"inf"``.
    delta, band : float
        The decay rate and the band of the 1-/inf-norm inputs (0: the book's).
    on_infeasible, integrator : str
    steps, rhs_calls : int
    wall_s : float
    evaluations, infeasible_evaluations : int
        Evaluations of the law over the run (every right-hand side), and the
        infeasible ones.
    min_margin : float
        The smallest margin over all evaluations.
    notes, string_labels : tuple of str

    ``.plot(kind=...)`` draws ``"lyapunov"`` (V and :math:`V(0)e^{-\delta t}`, log scale),
    ``"inputs"``, ``"margin"``, ``"coordinates"`` (the rod vectors) or ``"error"``.
    """

    times: np.ndarray
    states: np.ndarray
    nodes: np.ndarray
    rod_vectors: np.ndarray
    rod_points: np.ndarray
    V: np.ndarray
    inputs: np.ndarray
    forces: np.ndarray
    string_lengths: np.ndarray
    rod_forces: np.ndarray
    margin: np.ndarray
    feasible: np.ndarray
    input_norm: np.ndarray
    error: np.ndarray
    unit_error: np.ndarray
    target: np.ndarray
    target_inputs: np.ndarray
    target_rod_vectors: np.ndarray
    target_rod_points: np.ndarray
    u_min: np.ndarray
    stiffness: np.ndarray
    event_times: np.ndarray
    event_margins: np.ndarray
    norm: str
    delta: float
    band: float
    on_infeasible: str
    integrator: str
    steps: int
    rhs_calls: int
    wall_s: float
    evaluations: int
    infeasible_evaluations: int
    min_margin: float
    notes: tuple[str, ...] = ()
    string_labels: tuple[str, ...] = ()

    @property
    def V_expected(self) -> np.ndarray:
        r""":math:`V(0)e^{-\delta(t - t_0)}` at the saved times: what Theorem 6.1 promises."""
        return self.V[0] * np.exp(-self.delta * (self.times - self.times[0]))

    @property
    def all_feasible(self) -> bool:
        """True when the law was feasible at every evaluation of the run."""
        return self.infeasible_evaluations == 0 and bool(np.all(self.feasible))

    def decay_error(self) -> float:
        r""":math:`\max_t |V(t)/(V(0)e^{-\delta t}) - 1|`: how closely V follows the theorem."""
        if not self.V[0] > 0:
            return 0.0
        return float(np.max(np.abs(self.V / self.V_expected - 1.0)))

    def summary(self) -> dict[str, Any]:
        """The numbers of the run as strict-JSON data (what ``tenseg control --json`` prints).

        Keys: ``V_initial``, ``V_final``, ``V_ratio`` (final / initial),
        ``V_expected_ratio`` (:math:`e^{-\\delta T}`), ``decay_error``
        (:meth:`decay_error`), ``t_final``, ``feasible`` (at every evaluation),
        ``min_margin`` (the smallest gamma of Lemma 6.2 over every evaluation),
        ``final_error`` (:math:`\\|\\mathbf q - \\mathbf q_d\\|` at the end),
        ``max_u`` (largest input, N/m), ``max_force`` (N), ``max_input_norm``,
        ``steps``, ``rhs_calls``, ``wall_s``, ``norm``, ``delta``, ``band``,
        ``u_min`` (largest floor), ``on_infeasible``, ``integrator``,
        ``evaluations``, ``infeasible_evaluations``, ``first_infeasible_t``,
        ``max_unit_error``, ``notes``.
        """
        return strict_data(self._summary_data())

    def _summary_data(self) -> dict[str, Any]:
        span = float(self.times[-1] - self.times[0])
        V0, V1 = float(self.V[0]), float(self.V[-1])
        margin: Any = self.min_margin if math.isfinite(self.min_margin) else Null(
            "no evaluation had alpha' != 0 (u = u_min solved every one)")
        return {
            "V_initial": V0, "V_final": V1,
            "V_ratio": V1 / V0 if V0 > 0 else Null("V(0) = 0: the start is the target"),
            "V_expected_ratio": math.exp(-self.delta * span),
            "decay_error": self.decay_error(), "t_final": float(self.times[-1]),
            "feasible": self.all_feasible, "min_margin": margin,
            "final_error": float(self.error[-1]), "max_u": float(self.inputs.max(initial=0.0)),
            "max_force": float(self.forces.max(initial=0.0)),
            "max_input_norm": float(self.input_norm.max(initial=0.0)),
            "steps": int(self.steps), "rhs_calls": int(self.rhs_calls),
            "wall_s": float(self.wall_s), "norm": self.norm, "delta": float(self.delta),
            "band": float(self.band), "u_min": float(self.u_min.max(initial=0.0)),
            "on_infeasible": self.on_infeasible, "integrator": self.integrator,
            "evaluations": int(self.evaluations),
            "infeasible_evaluations": int(self.infeasible_evaluations),
            "first_infeasible_t": float(self.event_times[0]) if self.event_times.size
            else None,
            "max_unit_error": float(self.unit_error.max()), "notes": list(self.notes)}

    def _export(self) -> dict[str, Any]:
        data = self._summary_data()
        data.update({name: getattr(self, name) for name in (
            "times", "V", "inputs", "forces", "margin", "feasible", "input_norm", "error",
            "unit_error", "target", "target_inputs", "event_times", "event_margins")})
        data["string_labels"] = list(self.string_labels)
        return data

    def rest_lengths(self, stiffness: Any = None, *, l0_range: Any = None) -> RestLengths:
        r"""The rest lengths :math:`\|\mathbf s_i\|(1 - u_i/\kappa_i)` over the run (6.6).

        ``stiffness`` defaults to the model's strings; ``l0_range`` is the
        actuator's range (m).  The report names the strings that would need a
        rest length <= 0 or outside the range, and the first time.
        """
        kappa = self.stiffness if stiffness is None else stiffness
        return rest_lengths(self.inputs, self.string_lengths, kappa, l0_range=l0_range,
                            times=self.times, labels=self.string_labels)

    def save(self, path: str | Path) -> Path:
        """Write the run to ``path`` as an uncompressed ``.npz`` file, atomically.

        :func:`load_control` reads it back.  Returns the path.
        """
        target = Path(path)
        data: dict[str, np.ndarray] = {"format": np.array(_FORMAT),
                                       "version": np.array(_VERSION)}
        for name in (*_SERIES, *_ARRAYS):
            data[name] = np.asarray(getattr(self, name))
        for name, kind in _SCALARS.items():
            data[name] = np.array(kind(getattr(self, name)))
        for name in _TEXTS:
            data[name] = np.array(getattr(self, name), dtype=str).reshape(-1)
        atomic_write(target, lambda f: np.savez(f, **data))  # type: ignore[arg-type]
        return target


def _entries() -> dict[str, Entry]:
    spec = {"format": Entry("U", 0), "version": Entry("i", 0)}
    finite_exempt = {"margin", "min_margin", "event_margins"}
    for name, (kind, ndim) in {**_SERIES, **_ARRAYS}.items():
        spec[name] = Entry(kind, ndim, finite=name not in finite_exempt)
    kinds: dict[type, str] = {int: "i", float: "f", str: "U", bool: "b"}
    for name, typ in _SCALARS.items():
        spec[name] = Entry(kinds[typ], 0, finite=name not in finite_exempt)
    for name in _TEXTS:
        spec[name] = Entry("U", 1)
    return spec


def _check_shapes(shapes: dict[str, tuple[int, ...]], path: Path) -> None:
    times = shapes.get("times", ())
    if len(times) != 1 or times[0] < 1:
        raise FileFormatError(f"{printable(path)}: times must be a non-empty 1-D array")
    for name, (_kind, ndim) in _SERIES.items():
        shape = shapes.get(name, ())
        if len(shape) != ndim or shape[0] != times[0]:
            raise FileFormatError(f"{printable(path)}: {name} has shape {shape}; expected "
                                  f"{ndim} dimensions with {times[0]} saved states first")


def load_control(path: str | Path) -> ControlResult:
    """Read a :class:`ControlResult` written by :meth:`ControlResult.save`.

    Every entry is checked (dtype, dimensions, shapes, finiteness) before use
    by :func:`tenseg.io.npz.read_npz`.

    Raises
    ------
    MissingFileError
        When ``path`` does not exist.
    FileFormatError
        When the file is not a tenseg control run or is damaged (one line
        naming the file and the entry).
    """
    target = Path(path)
    where = printable(target)
    if not target.exists():
        raise MissingFileError(f"no control run {where}", path=str(target))
    spec = _entries()
    head = read_npz(target, {k: spec[k] for k in ("format", "version")}, required=())
    tag, version = str(head.get("format", "")), int(head.get("version", -1))
    problem = (f"{where} is a .npz file but not a tenseg control run (its 'format' entry is "
               "missing or different)" if tag != _FORMAT else
               f"{where}: control file version {version}; this tenseg reads {_VERSION}"
               if version != _VERSION else None)
    if problem is not None:
        raise FileFormatError(problem)
    files = read_npz(target, spec, check_shapes=lambda s: _check_shapes(s, target))
    fields: dict[str, Any] = {name: files[name] for name in (*_SERIES, *_ARRAYS)}
    for name, kind in _SCALARS.items():
        fields[name] = kind(files[name].item())
    for name in _TEXTS:
        fields[name] = tuple(printable(str(s)) for s in files[name].reshape(-1))
    fields["norm"] = printable(fields["norm"])
    return ControlResult(**fields)
