r"""The record of a simulation: :class:`SimulationResult`, its ``.npz`` file and its summary.

A run of :func:`tenseg.dynamics.simulate` keeps, at every saved time, the
state :math:`\mathbf x = (\mathbf q, \dot{\mathbf q})` and what the model
derives from it: the nodes :math:`\mathbf N = \mathbf Q\boldsymbol\Psi^T + \mathbf Y`
(5.17) (or :math:`\mathbf n = \boldsymbol\Phi\mathbf q + \mathbf y`, (5.42)),
the rod coordinates :math:`\mathbf R, \mathbf B` (5.33)-(5.34), the string
tensions :math:`\|\mathbf t_i\|` of (5.18) and slack flags
(:math:`\|\mathbf s_i\| < l^0_i`), the energies (kinetic (5.10), string
:math:`\sum_i \tfrac12\kappa_i(\|\mathbf s_i\| - l^0_i)_+^2`, gravity, total)
and the drift :math:`\max_j|\|\mathbf b_j\| - 1|` of the constraint (5.6).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import FileFormatError, MissingFileError, StructureError
from ..io.atomic import atomic_write
from ..io.npz import Entry, printable, read_npz
from ..results import Result

__all__ = ["ENERGY_COLUMNS", "MOTION_FRACTION", "SimulationResult", "load_simulation",
           "motion_magnification"]

#: The columns of :attr:`SimulationResult.energy`.
ENERGY_COLUMNS = ("kinetic", "strings", "gravity", "total")

_FORMAT = "tenseg-simulation"
_VERSION = 1
_ARRAYS = ("times", "states", "nodes", "rod_points", "rod_vectors", "tensions", "slack",
           "energy", "unit_error")
_SCALARS = {"steps": int, "rhs_calls": int, "wall_s": float, "integrator": str,
            "slack_events": int, "projected": bool, "max_drift_corrected": float}


def _none_if_not_finite(x: float) -> float | None:
    return x if math.isfinite(x) else None


@dataclass(frozen=True, eq=False)
class SimulationResult(Result):
    r"""Saved states of a simulation and the quantities derived from them.

    Attributes
    ----------
    times : numpy.ndarray, shape (T,)
        Saved times (s): the start, every ``save_every``-th step, the end.
    states : numpy.ndarray, shape (T, n_state)
        The states :math:`(\mathbf q, \dot{\mathbf q})` at those times.
    nodes : numpy.ndarray, shape (T, d, n)
        Node positions (5.17)/(5.42), m.
    rod_points, rod_vectors : numpy.ndarray, shape (T, d, k)
        :math:`\mathbf R` (the reference point :math:`\mathbf r_j =
        \mathbf v(\sigma_j)` of each rod) and :math:`\mathbf B` (the unit rod
        vectors), (5.33)-(5.34).
    tensions : numpy.ndarray, shape (T, m_s)
        String tensions :math:`\kappa_i(\|\mathbf s_i\| - l^0_i)` (N, 0 when slack), (5.18).
    slack : numpy.ndarray of bool, shape (T, m_s)
        True where :math:`\|\mathbf s_i\| < l^0_i`.
    energy : numpy.ndarray, shape (T, 4)
        Kinetic, string, gravity and total energy (J), :data:`ENERGY_COLUMNS`.
    unit_error : numpy.ndarray, shape (T,)
        :math:`\max_j|\|\mathbf b_j\| - 1|` (the drift of (5.6)).
    steps : int
        Integration steps taken (accepted steps of an adaptive solver).
    rhs_calls : int
        Evaluations of the right-hand side.
    wall_s : float
        Wall time of the integration (s), without the recording of histories.
    integrator : str
        The integrator and its settings, e.g. ``"RK4(dt=0.0001)"``.
    slack_events : int
        Number of taut-to-slack switches of any string, counted at every step.
    projected : bool
        Whether the state was projected onto :math:`\|\mathbf b_j\| = 1` after each step.
    max_drift_corrected : float
        With projection, the largest drift removed by it (0 without).
    notes : tuple of str
        The model's notes (defaults it applied).
    """

    times: np.ndarray
    states: np.ndarray
    nodes: np.ndarray
    rod_points: np.ndarray
    rod_vectors: np.ndarray
    tensions: np.ndarray
    slack: np.ndarray
    energy: np.ndarray
    unit_error: np.ndarray
    steps: int
    rhs_calls: int
    wall_s: float
    integrator: str
    slack_events: int
    projected: bool = False
    max_drift_corrected: float = 0.0
    notes: tuple[str, ...] = ()

    @property
    def n_saved(self) -> int:
        """Number of saved states T."""
        return int(self.times.size)

    @property
    def total_energy(self) -> np.ndarray:
        """Total energy at the saved times (J), shape (T,)."""
        return self.energy[:, 3]

    def energy_drift(self) -> float:
        r"""Largest change of the total energy, relative to the energy in motion.

        .. math:: \max_t |E(t) - E(t_0)| \,/\, \max_t (T + V_s + |V_g - V_g(t_0)|)

        (kinetic plus string energy plus the gravity energy exchanged); 0 for a
        system that never moves and holds no energy.
        """
        E = self.energy[:, 3]
        scale = float(np.max(self.energy[:, 0] + self.energy[:, 1]
                             + np.abs(self.energy[:, 2] - self.energy[0, 2])))
        change = float(np.max(np.abs(E - E[0])))
        return change / scale if scale > 0 else 0.0

    def summary(self) -> dict[str, Any]:
        """The numbers of the run as a strict-JSON dictionary (what ``tenseg simulate`` prints).

        Keys: ``steps``, ``rhs_calls``, ``wall_s``, ``steps_per_s``,
        ``simulated_s_per_wall_s`` (None when the wall time is 0),
        ``t_start``, ``t_end``, ``saved``, ``integrator``, ``energy_initial``,
        ``energy_final`` (kinetic + strings + gravity, J), ``energy_drift``
        (:meth:`energy_drift`), ``max_unit_error`` (over the saved states),
        ``max_drift_corrected``, ``projected``, ``slack_events``,
        ``slack_final`` (strings slack at the end), ``strings``, ``notes``.
        """
        span = float(self.times[-1] - self.times[0])
        wall = float(self.wall_s)
        return {
            "steps": int(self.steps),
            "rhs_calls": int(self.rhs_calls),
            "wall_s": wall,
            "steps_per_s": _none_if_not_finite(self.steps / wall) if wall > 0 else None,
            "simulated_s_per_wall_s": _none_if_not_finite(span / wall) if wall > 0 else None,
            "t_start": float(self.times[0]),
            "t_end": float(self.times[-1]),
            "saved": self.n_saved,
            "integrator": self.integrator,
            "energy_initial": float(self.energy[0, 3]),
            "energy_final": float(self.energy[-1, 3]),
            "energy_drift": float(self.energy_drift()),
            "max_unit_error": float(np.max(self.unit_error)),
            "max_drift_corrected": float(self.max_drift_corrected),
            "projected": bool(self.projected),
            "slack_events": int(self.slack_events),
            "slack_final": int(np.count_nonzero(self.slack[-1])),
            "strings": int(self.tensions.shape[1]),
            "notes": list(self.notes),
        }

    def save(self, path: str | Path) -> Path:
        """Write the result to ``path`` as an uncompressed ``.npz`` file, atomically.

        The file holds every field (arrays as arrays, the scalars as 0-d
        arrays, ``notes`` as a string array) and a format tag;
        :func:`load_simulation` restores the result.  Returns the path.
        Written by :func:`tenseg.io.atomic.atomic_write`: a new file gets the
        umask's mode, and a target that cannot be written raises
        :class:`~tenseg.errors.OutputError` naming ``path``.
        """
        target = Path(path)
        data: dict[str, np.ndarray] = {"format": np.array(_FORMAT),
                                       "version": np.array(_VERSION)}
        for name in _ARRAYS:
            data[name] = np.asarray(getattr(self, name))
        for name, kind in _SCALARS.items():
            data[name] = np.array(kind(getattr(self, name)))
        data["notes"] = np.array(self.notes, dtype=str).reshape(-1)
        # np.savez writes straight into the atomic writer's temporary file
        atomic_write(target, lambda f: np.savez(f, **data))  # type: ignore[arg-type]
        return target


def _check_shapes(shapes: dict[str, tuple[int, ...]], path: Path) -> None:
    """The entries' shapes agree (from their headers, before any data is read)."""
    times = shapes.get("times", ())
    T = times[0] if len(times) == 1 else -1
    wanted = {"states": 2, "nodes": 3, "rod_points": 3, "rod_vectors": 3, "tensions": 2,
              "slack": 2, "energy": 2, "unit_error": 1}
    if T < 1:
        raise FileFormatError(f"{printable(path)}: times must be a non-empty 1-D array")
    for name, ndim in wanted.items():
        shape = shapes.get(name, ())
        if len(shape) != ndim or shape[0] != T:
            raise FileFormatError(f"{printable(path)}: {name} has shape {shape}; "
                                  f"expected {ndim} dimensions with {T} saved states first")
    if shapes["energy"][1] != 4:
        raise FileFormatError(f"{printable(path)}: energy has {shapes['energy'][1]} "
                              f"columns; expected 4 ({', '.join(ENERGY_COLUMNS)})")


def _entries() -> dict[str, Entry]:
    spec = {"format": Entry("U", 0), "version": Entry("i", 0)}
    ndims = {"times": 1, "states": 2, "nodes": 3, "rod_points": 3, "rod_vectors": 3,
             "tensions": 2, "slack": 2, "energy": 2, "unit_error": 1}
    for name, ndim in ndims.items():
        spec[name] = Entry("b" if name == "slack" else "f", ndim)
    kinds = {int: "i", float: "f", str: "U", bool: "b"}
    for name, kind in _SCALARS.items():
        spec[name] = Entry(kinds[kind], 0)
    spec["notes"] = Entry("U", 1)
    return spec


def load_simulation(path: str | Path) -> SimulationResult:
    """Read a :class:`SimulationResult` written by :meth:`SimulationResult.save`.

    The file is read by :func:`tenseg.io.npz.read_npz`: its inflated size and
    entry count are bounded (the memory limit, 1 GiB unless ``TENSEG_MAX_MEMORY``
    says otherwise, and 64 entries: :data:`tenseg.io.npz.MAX_NPZ_BYTES`,
    :data:`~tenseg.io.npz.MAX_NPZ_ENTRIES`) before anything is inflated;
    every entry's dtype (float64, bool, int64 or text), dimensions and byte
    size, and the agreement of the shapes, are checked before any data is
    read, then the floats for finiteness.

    Raises
    ------
    MissingFileError
        When ``path`` does not exist (a ``FileFormatError`` that is also a
        ``FileNotFoundError``).
    FileFormatError
        When the file is not a tenseg simulation (``.npz`` with the format
        tag), is damaged or over a limit, lacks a field, or holds an entry of
        the wrong dtype, non-finite values or arrays of inconsistent shapes:
        one line naming the file and the entry.
    """
    target = Path(path)
    if not target.exists():
        raise MissingFileError(f"no simulation file {printable(target)}", path=str(target))
    spec = _entries()
    head = read_npz(target, {k: spec[k] for k in ("format", "version")}, required=())
    if "format" not in head or str(head["format"]) != _FORMAT:
        raise FileFormatError(f"{printable(target)} is a .npz file but not a tenseg simulation "
                              "(its 'format' entry is missing or different)")
    version = int(head["version"]) if "version" in head else -1
    if version != _VERSION:
        raise FileFormatError(f"{printable(target)}, entry 'version': simulation file version "
                              f"{version}; this tenseg reads version {_VERSION}")
    files = read_npz(target, spec, check_shapes=lambda shapes: _check_shapes(shapes, target))
    fields: dict[str, Any] = {k: files[k] for k in _ARRAYS}
    for name, kind in _SCALARS.items():
        fields[name] = kind(files[name].item())
    for name in ("wall_s", "max_drift_corrected"):
        if fields[name] < 0:
            raise FileFormatError(f"{printable(target)}, entry {name!r}: {fields[name]!r} is "
                                  "negative; expected a value >= 0")
    for name in ("steps", "rhs_calls", "slack_events"):
        if fields[name] < 0:
            raise FileFormatError(f"{printable(target)}, entry {name!r}: {fields[name]} is "
                                  "negative; expected a count >= 0")
    fields["integrator"] = printable(fields["integrator"])
    fields["notes"] = tuple(str(s) for s in files["notes"].reshape(-1))
    try:
        return SimulationResult(**fields)
    except (TypeError, StructureError) as exc:  # pragma: no cover - shapes checked above
        raise FileFormatError(f"{printable(target)}: {printable(exc)}") from None


#: Largest node motion of the automatic magnification, as a fraction of the structure's size.
MOTION_FRACTION = 0.1


def _round_down(x: float) -> float:
    """``x`` (> 0) rounded down to two significant digits: 1880 -> 1800."""
    power = 10.0 ** (math.floor(math.log10(x)) - 1)
    return math.floor(x / power * (1 + 1e-12)) * power


def motion_magnification(nodes: np.ndarray, *, fraction: float = MOTION_FRACTION) -> float:
    """The automatic magnification of node motions: the largest is ``fraction`` of the size.

    ``nodes`` has shape (T, d, n): positions over time.  The largest distance
    of a node from its initial position, times the factor, is about
    ``fraction`` (default 0.1) of the initial configuration's size (its
    largest extent), the factor rounded down to two significant digits.
    Motions that are already that large, or none, get 1: the figure never
    shrinks them.
    """
    N = np.asarray(nodes, dtype=float)
    motion = float(np.linalg.norm(N - N[:1], axis=1).max(initial=0.0))
    size = float(np.ptp(N[0], axis=1).max(initial=0.0)) if N[0].size else 0.0
    if not (motion > 0 and size > 0 and math.isfinite(motion)):
        return 1.0
    want = fraction * size / motion
    return _round_down(want) if want > 1.0 else 1.0
