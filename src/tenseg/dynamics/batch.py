r"""Many independent copies of one rod model in one call: :func:`simulate_batch`.

A batch integrates copies of one structure (one topology) that differ in their
initial state, their rest lengths (or prestress level), string stiffness, damping
and gravity, or are whole models of one topology (``rod_model`` of variants with
other masses, loads or node positions).  The compiled core
(:mod:`tenseg.dynamics.compiled`) runs the copies as lanes of SIMD vectors, in
blocks spread over numba's threads; every copy is RK4 at the same ``dt`` and gives
the trajectory :func:`~tenseg.dynamics.simulate` gives it alone (to rounding).  A
copy that blows up or loses :math:`\|\mathbf b_j\| = 1` (5.6) stops alone: its
failure is in the summary, the others go on.  Without numba each copy runs the
numpy reference in turn (and the notes say so).

>>> from tenseg.topologies import regular_prism
>>> from tenseg.dynamics import rod_model
>>> m = rod_model(regular_prism(3))
>>> b = simulate_batch(m, 0.001, perturb=1e-4, copies=4, prestress=[0.5, 1.0, 1.5, 2.0])
>>> b.copies, b.steps, bool(b.failed_step.max() == 0)
(4, 10, True)
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import SolverError, StructureError
from ..results import Result
from ..validation import check_choice, check_int, check_real
from . import fast
from .batch_numpy import BatchRun, closed_loops, run_in_turn, summary_of_states
from .fast import CORES, FALLBACK_NOTE, _saves, packed
from .integrators import _CHECK_EVERY, RK4, check_step_bound
from .packed import block, concat, in_blocks, stack
from .result import SimulationResult

__all__ = ["BATCH_FORMAT", "BatchResult", "batch_bytes", "simulate_batch", "variant"]

# Lanes a block holds at most, and the state entries (rows x lanes) a block aims at: its
# work arrays stay in the core's cache.
_MAX_LANES = 256
_BLOCK_ENTRIES = 12288
_CHUNK_S = 0.05


def variant(model: Any, *, rest_lengths: Any = None, stiffness: Any = None,
            damping: float | None = None, gravity: Any = None) -> Any:
    """A copy of a rod model with other string rest lengths, stiffnesses, damping or gravity.

    The equations (:attr:`RodModel.equations`) take the new values; ``structure``
    stays the source structure (its member data are those it was built with).
    """
    eq = model.equations
    changes: dict[str, Any] = {}
    if rest_lengths is not None:
        changes["l0"] = _per_string(rest_lengths, eq.m_s, "rest_lengths")
    if stiffness is not None:
        changes["kappa"] = _per_string(stiffness, eq.m_s, "stiffness")
    if damping is not None:
        changes["damping"] = check_real("damping", damping, low=0.0, hint="N s/m")
    if gravity is not None:
        from .forces import gravity_vector

        g = gravity_vector(gravity, eq.d)
        dg = g - eq.gravity
        FQ = eq.FQ0.reshape(eq.nc, eq.d).copy()
        FQ += np.concatenate([eq.m, eq.f, eq.mp])[:, None] * dg
        changes["FQ0"], changes["gravity"] = FQ.ravel(), g
    if not changes:
        return model
    new = dataclasses.replace(eq, **changes)
    return dataclasses.replace(model, _core=new, damping=new.damping, gravity=new.gravity)


def _per_string(value: Any, m_s: int, name: str) -> np.ndarray:
    v = np.array(value, dtype=float).reshape(-1)
    if v.shape != (m_s,) or not np.all(np.isfinite(v)) or not np.all(v > 0):
        raise StructureError(f"{name} must be {m_s} finite numbers > 0, one per string")
    return v


def prestress_rest_lengths(model: Any, level: float) -> np.ndarray:
    r"""The rest lengths that scale the model's string prestress by ``level`` (2.7).

    At the structure's configuration the force densities are
    :math:`\gamma_i = \kappa_i(1 - l^0_i/\ell_i)`; ``level`` a gives
    :math:`l^0_i = \ell_i(1 - a\gamma_i/\kappa_i)`.
    """
    level = check_real("prestress level", level, hint="the factor of the string prestress")
    eq = model.equations
    length = model.string_lengths(model.initial_state())
    gamma = eq.kappa * (1.0 - eq.l0 / length)
    with np.errstate(over="ignore", invalid="ignore"):  # a huge level: refused below
        l0 = length * (1.0 - level * gamma / eq.kappa)
    if not np.all(l0 > 0):
        raise StructureError(f"prestress level {level:g} gives a rest length <= 0: the force "
                             "density would reach the string's stiffness (2.7)")
    return l0


@dataclass(frozen=True, eq=False)
class BatchResult(Result):
    r"""The copies of one batch: saved states and a summary per copy.

    Attributes
    ----------
    times : numpy.ndarray, shape (T,)
        Saved times (s), the same for every copy.
    states : numpy.ndarray, shape (B, T, n_state)
        The saved states of every copy; NaN after a copy's failure.
    parameters : dict of str to numpy.ndarray
        What varied between the copies, one row per copy (``prestress``, ``damping``,
        ``gravity``, ``perturb_seed``; ``rest_lengths`` and ``stiffness`` when given).
    failed_step : numpy.ndarray of int, shape (B,)
        The step at which a copy stopped (0: it ran to the end); ``failure`` says why.
    failure : tuple of str
    slack_events : numpy.ndarray of int, shape (B,)
        Taut-to-slack switches of any string of the copy, counted at every step.
    max_unit_error, energy_initial, energy_final, energy_drift, max_motion : numpy.ndarray
        Per copy over its saved states: the largest :math:`|\|b_j\| - 1|`, the total
        energy at the start and the end (J), the largest :math:`|E(t) - E(0)|` relative
        to the energy in motion, and the largest node displacement (m).
    steps, rods, lanes, threads : int
        RK4 steps, rods of one copy, copies per SIMD block, numba threads (0: numpy path).
    dt, wall_s : float
    integrator : str
    notes : tuple of str
    models : tuple
        The model of every copy (its closed loop under a controller).
    core : str
        ``"compiled"`` (the lanes of the compiled core; under a controller, the law's
        compiled pass) or ``"numpy"`` (the reference path).
    label : str
        The structure's name (the command line's target).
    """

    times: np.ndarray
    states: np.ndarray
    parameters: dict[str, np.ndarray]
    failed_step: np.ndarray
    failure: tuple[str, ...]
    slack_events: np.ndarray
    max_unit_error: np.ndarray
    energy_initial: np.ndarray
    energy_final: np.ndarray
    energy_drift: np.ndarray
    max_motion: np.ndarray
    steps: int
    rods: int
    lanes: int
    threads: int
    dt: float
    wall_s: float
    integrator: str
    notes: tuple[str, ...] = ()
    models: tuple[Any, ...] = field(default=(), repr=False)
    core: str = ""
    label: str = ""

    @property
    def copies(self) -> int:
        """B, the number of copies."""
        return int(self.states.shape[0])

    @property
    def steps_per_s(self) -> float:
        """Batch steps per second (every copy one step)."""
        return self.steps / self.wall_s if self.wall_s > 0 else math.inf

    @property
    def rod_steps_per_s(self) -> float:
        """Rod-RK4-steps per second: copies x rods x steps / wall time."""
        return self.copies * self.rods * self.steps_per_s

    def copy(self, i: int) -> SimulationResult:
        """Copy ``i`` as a :class:`~tenseg.dynamics.result.SimulationResult` (its histories)."""
        from .integrate import _histories

        i = check_int("i", i, 0, "a copy of the batch", maximum=self.copies - 1)
        ok = np.all(np.isfinite(self.states[i]), axis=1)
        states = self.states[i][ok]
        hist: dict[str, Any] = _histories(self.models[i], states)
        return SimulationResult(
            times=self.times[ok].copy(), states=states.copy(), **hist,
            steps=int(self.failed_step[i] or self.steps), rhs_calls=4 * self.steps,
            wall_s=self.wall_s / self.copies, integrator=self.integrator,
            slack_events=int(self.slack_events[i]), notes=self.notes)

    def table(self) -> list[dict[str, Any]]:
        """One row per copy: its varied parameters and its summary."""
        rows = []
        for i in range(self.copies):
            row: dict[str, Any] = {"copy": i}
            for key, values in self.parameters.items():
                if np.ndim(values) == 1:
                    row[key] = float(values[i])
            row.update(status=self.failure[i] or "ok", slack_events=int(self.slack_events[i]),
                       energy_drift=float(self.energy_drift[i]),
                       max_unit_error=float(self.max_unit_error[i]),
                       max_motion=float(self.max_motion[i]))
            rows.append(row)
        return rows

    def _export(self) -> dict[str, Any]:
        return {"label": self.label, "core": self.core, "copies": self.copies,
                "rods": self.rods, "steps": self.steps, "dt": self.dt,
                "t_end": float(self.times[-1]), "saved": int(self.times.size),
                "wall_s": self.wall_s, "steps_per_s": self.steps_per_s,
                "rod_steps_per_s": self.rod_steps_per_s, "lanes": self.lanes,
                "threads": self.threads, "integrator": self.integrator,
                "failed": int(np.count_nonzero(self.failed_step)), "table": self.table(),
                "notes": list(self.notes)}

    def to_text(self) -> str:
        """The summary table."""
        keys = [k for k, v in self.parameters.items() if np.ndim(v) == 1]
        lines = [f"tenseg simulate: {self.label}"] if self.label else []
        lines += [f"batch of {self.copies} copies ({self.rods} rods each), {self.steps} steps "
                  f"of {self.integrator}: {self.wall_s:.3g} s, {self.rod_steps_per_s:.3g} "
                  f"rod-steps/s ({self.lanes} lanes a block, {self.threads} threads)",
                  f"core: {self.core or 'numpy'}", ""]
        head = ["copy", *keys, "slack events", "energy drift", "max |‖b‖-1|", "max motion (m)",
                "status"]
        lines.append("  ".join(f"{h:>12}" for h in head))
        for row in self.table():
            cells = [f"{row['copy']:>12d}"] + [f"{row[k]:>12.4g}" for k in keys]
            cells += [f"{row['slack_events']:>12d}", f"{row['energy_drift']:>12.3g}",
                      f"{row['max_unit_error']:>12.3g}", f"{row['max_motion']:>12.3g}",
                      f"{row['status']:>12}"]
            lines.append("  ".join(cells))
        lines.extend(f"- {n}" for n in self.notes)
        return "\n".join(lines)


    def save(self, path: str | Path) -> Path:
        """Write the batch to ``path`` as an uncompressed ``.npz`` file, atomically
        (:func:`tenseg.io.atomic.atomic_write`): the saved times and states, the per-copy
        summary arrays, each varied parameter as ``parameter_NAME``, the failures, the
        scalars and the notes, with a format tag.  Returns the path."""
        from ..io.atomic import atomic_write

        data: dict[str, np.ndarray] = {"format": np.array(BATCH_FORMAT),
                                       "version": np.array(1)}
        for name in ("times", "states", "failed_step", "slack_events", "max_unit_error",
                     "energy_initial", "energy_final", "energy_drift", "max_motion"):
            data[name] = np.asarray(getattr(self, name))
        for key, values in self.parameters.items():
            data[f"parameter_{key}"] = np.asarray(values)
        for name in ("steps", "rods", "lanes", "threads", "dt", "wall_s", "integrator",
                     "core", "label"):
            data[name] = np.array(getattr(self, name))
        data["failure"] = np.array(self.failure, dtype=str).reshape(-1)
        data["notes"] = np.array(self.notes, dtype=str).reshape(-1)
        target = Path(path)
        # np.savez writes straight into the atomic writer's temporary file
        atomic_write(target, lambda f: np.savez(f, **data))  # type: ignore[arg-type]
        return target


#: The format tag of a saved batch (:meth:`BatchResult.save`).
BATCH_FORMAT = "tenseg-batch"


def batch_bytes(n_state: int, copies: int, saved: int, in_turn: bool = False) -> float:
    """The memory a batch's saved states take (bytes, estimated): the states of every copy
    (B x T x n_state floats, a quarter more for the chunks the lanes save into), with the
    numpy path (``in_turn``) each copy's whole result too (its histories, about three
    times its states) until the summary.  Measured on batches of 50 and 200 prisms of
    5,001 saved states: 0.8-0.9 of the peak compiled, 1.3 on the numpy path."""
    per_state = 8.0 * n_state * (4.0 if in_turn else 1.25) + (112.0 if in_turn else 0.0)
    return float(copies) * float(saved) * per_state


# --------------------------------------------------------------------------- the copies
def _broadcast(value: Any, count: int, name: str, width: int | None = None) -> np.ndarray | None:
    """A per-copy argument as (count,) or (count, width): one value for every copy, or one
    per copy."""
    if value is None:
        return None
    a = np.array(value, dtype=float)
    single = a.ndim == (0 if width is None else 1)
    if single:
        a = np.broadcast_to(a, (count,) if width is None else (count, width))
    shape = (count,) if width is None else (count, width)
    if a.shape != shape:
        raise StructureError(f"{name} has shape {a.shape}; expected one value for every copy "
                             f"or {shape} (one per copy)")
    if not np.all(np.isfinite(a)):
        raise StructureError(f"{name} must be finite")
    return np.ascontiguousarray(a)


def _count(models: Any, copies: Any, per_copy: dict[str, Any], m_s: int, d: int) -> int:
    """The number of copies: of the models given, ``copies``, or a per-copy argument's."""
    if isinstance(models, Sequence):
        return len(models)
    if copies is not None:
        return check_int("copies", copies, 1, "copies in the batch")
    widths = {"rest_lengths": m_s, "stiffness": m_s, "gravity": d, "x0": None}
    for name, value in per_copy.items():
        if value is None:
            continue
        a = np.asarray(value)
        single = a.ndim == (1 if widths.get(name, 0) else 0)
        if name == "x0":
            single = a.ndim == 1
        if not single:
            return int(a.shape[0])
    return 1


def _variants(base: Any, count: int, *, prestress: Any, rest_lengths: Any, stiffness: Any,
              damping: Any, gravity: Any) -> tuple[list[Any], dict[str, np.ndarray]]:
    """The model of every copy and the parameters that vary."""
    eq = base.equations
    params: dict[str, np.ndarray] = {}
    pre = _broadcast(prestress, count, "prestress")
    l0 = _broadcast(rest_lengths, count, "rest_lengths", eq.m_s)
    if pre is not None and l0 is not None:
        raise StructureError("give prestress or rest_lengths, not both")
    if pre is not None:
        params["prestress"] = pre
        l0 = np.stack([prestress_rest_lengths(base, a) for a in pre])
    elif l0 is not None:
        params["rest_lengths"] = l0
    kappa = _broadcast(stiffness, count, "stiffness", eq.m_s)
    if kappa is not None:
        params["stiffness"] = kappa
    damp = _broadcast(damping, count, "damping")
    if damp is not None:
        params["damping"] = damp
    grav = _gravities(base, gravity, count)
    if grav is not None:
        params["gravity"] = grav
    models = [variant(base, rest_lengths=None if l0 is None else l0[i],
                      stiffness=None if kappa is None else kappa[i],
                      damping=None if damp is None else float(damp[i]),
                      gravity=None if grav is None else grav[i]) for i in range(count)]
    return models, params


def _gravity(base: Any, g: Any) -> np.ndarray:
    from .forces import gravity_vector

    return gravity_vector(g if np.ndim(g) else float(g), base.equations.d)


def _gravities(base: Any, gravity: Any, count: int) -> np.ndarray | None:
    """The gravity vector of every copy: one value (a magnitude or a vector) for all, or
    one per copy (count magnitudes, or count vectors)."""
    if gravity is None:
        return None
    d = base.equations.d
    a = np.array(gravity, dtype=float)
    if a.ndim == 0 or (a.ndim == 1 and a.shape == (d,) and count != d):
        return np.stack([_gravity(base, a)] * count)
    if a.shape[0] != count or a.ndim > 2:
        raise StructureError(f"gravity has shape {a.shape}; expected a magnitude or a vector "
                             f"of {d} for every copy, or {count} of them")
    return np.stack([_gravity(base, g) for g in a])


def _initial_states(models: list[Any], x0: Any, perturb: float, limit: float,
                    seed: int = 0) -> np.ndarray:
    """(B, n_state): x0 for every copy, or x0 per copy, or the copies' own states displaced by
    ``perturb`` with seed ``seed`` + copy index (0: at rest in the structure's
    configuration)."""
    count, n = len(models), models[0].n_state
    if x0 is None:
        with np.errstate(over="ignore", invalid="ignore"):
            X = np.stack([m.perturbed_state(perturb, seed=seed + i) if perturb > 0 else
                          m.initial_state() for i, m in enumerate(models)])
    else:
        X = np.array(x0, dtype=float)
        if X.shape == (n,):
            X = np.broadcast_to(X, (count, n)).copy()
        if X.shape != (count, n) or not np.all(np.isfinite(X)):
            raise StructureError(f"x0 must be a finite state of {n} entries, or {count} of them "
                                 f"(one per copy); got shape {X.shape}")
    for i, (m, x) in enumerate(zip(models, X, strict=True)):
        err = float(m.unit_error(x))
        if not err <= limit:
            raise StructureError(f"x0 of copy {i} has max | ||b_j|| - 1 | = {err:.3g} > "
                                 f"max_unit_error = {limit:g}: its rod vectors must be unit "
                                 "(5.6); model.project(x0) normalises them")
    return X


def _lanes_per_block(count: int, n_state: int) -> int:
    """Copies a block holds: a power of two, its state (n_state x lanes) about
    _BLOCK_ENTRIES numbers, 4 to 256 lanes, no more than the copies need."""
    want = max(4, min(_MAX_LANES, 1 << max(0, int(math.log2(max(_BLOCK_ENTRIES // n_state,
                                                                 1))))))
    return int(min(want, 1 << max(0, math.ceil(math.log2(count)))))


def _failure_text(code: int, value: float, limit: float) -> str:
    if code == 1:
        return "the state is no longer finite"
    return f"max | ||b_j|| - 1 | = {value:.3g} exceeds max_unit_error = {limit:g}"


class _Blocks:
    """The lanes of a batch in blocks, and their bookkeeping between chunks."""

    def __init__(self, models: list[Any], X0: np.ndarray, W: int) -> None:
        count = X0.shape[0]
        self.W, self.count = W, count
        base = packed(models[0])
        P = concat([base if m.equations is models[0].equations else packed(m) for m in models])
        PB = stack(P, W)
        self.X = in_blocks(X0.T, W)
        self.n = self.X.shape[0]
        self.P = [block(PB, b) for b in range(self.n)]
        self.L0 = in_blocks(np.stack([m.equations.l0 for m in models], axis=1), W)
        # the slack flags of the start, as RK4's Recorder takes them
        flags = np.stack([m.slack(x) for m, x in zip(models, X0, strict=True)], axis=1)
        self.prev = in_blocks(flags.astype(float), W) > 0.5
        self.events = np.zeros((self.n, W), dtype=np.int64)
        self.drift = np.zeros((self.n, W))
        self.fail = np.zeros((self.n, 3, W))

    def lanes(self, a: np.ndarray) -> np.ndarray:
        """(blocks, ..., W) -> (..., copies)."""
        return np.moveaxis(a, 0, -2).reshape(*a.shape[1:-1], -1)[..., :self.count]


def _run_compiled(models: list[Any], X0: np.ndarray, grid: tuple[int, bool, float, float],
                  opts: dict[str, Any], progress: Callable[[float], Any] | None) -> tuple[
                      BatchRun, int, int]:
    """The copies in blocks of lanes on Python threads (the kernels release the GIL);
    (run, lanes a block, threads)."""
    from concurrent.futures import ThreadPoolExecutor

    from .compiled import kernels

    n, exact, dt, t_last = grid
    count, ns = X0.shape
    bl = _Blocks(models, X0, _lanes_per_block(count, ns))
    kern = kernels(models[0].equations.d)
    run = BatchRun(count, _saves(0, n, n, opts["save_every"]).size + 1, ns)
    run.states[:, 0] = X0
    threads = max(1, min(opts["threads"], bl.n))
    k, chunk, at = 0, 8, 1
    started = time.perf_counter()
    with ThreadPoolExecutor(threads) as pool:
        while k < n:
            short = not exact and k == n - 1
            m = 1 if short else min(chunk, (n if exact else n - 1) - k)
            steps = _saves(k, m, n, opts["save_every"])
            saved = np.empty((bl.n, max(steps.size, 1), ns, bl.W))
            h = float(t_last if short else dt)
            t_chunk = time.perf_counter()

            def one(b: int, m: int = m, h: float = h, k: int = k,
                    saved: np.ndarray = saved) -> int:
                return kern.run_lanes(bl.X[b], bl.L0[b], bl.P[b], h, int(m), int(k), int(n),
                                      int(opts["save_every"]), _CHECK_EVERY,
                                      float(opts["limit"]), bool(opts["project"]),
                                      bl.prev[b], bl.events[b], bl.fail[b], bl.drift[b],
                                      saved[b])

            got = list(pool.map(one, range(bl.n)))
            for b, g in enumerate(got):
                lanes = np.arange(b * bl.W, min((b + 1) * bl.W, count))
                run.states[lanes, at:at + g] = saved[b, :g, :, :lanes.size].transpose(2, 0, 1)
            at += steps.size
            k += m
            if time.perf_counter() - started > opts["max_wall_s"]:
                raise SolverError(f"batch stopped at step {k} of {n}: it ran past the "
                                  f"wall-clock guard max_wall_s = {opts['max_wall_s']:g} s")
            if progress is not None:
                progress(k / n)
            spent = time.perf_counter() - t_chunk
            chunk = max(1, min(chunk * 4, int(m * _CHUNK_S / spent) if spent > 0 else
                               chunk * 4))
    _finish(run, bl, models, opts["limit"])
    return run, bl.W, threads


def _finish(run: BatchRun, bl: _Blocks, models: list[Any], limit: float) -> None:
    """Failures, slack events (with the switches into the final state) and drift per copy."""
    fail = bl.lanes(bl.fail)
    run.failed_step = fail[0].astype(np.int64)
    run.failure = [_failure_text(int(c), v, limit) if c else "" for c, v in
                   zip(fail[1], fail[2], strict=True)]
    run.events = bl.lanes(bl.events[:, None, :])[0].copy()
    run.drift = bl.lanes(bl.drift[:, None, :])[0].copy()
    last = bl.lanes(bl.prev)
    for i, model in enumerate(models):
        if not run.failed_step[i]:
            final = np.asarray(model.slack(run.states[i, -1]), dtype=bool)
            run.events[i] += int(np.count_nonzero(final > last[:, i]))


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot products of (T, k, d) arrays: (T, k)."""
    return np.einsum("tkd,tkd->tk", a, b)


def _copy_summary(model: Any, states: np.ndarray) -> tuple[float, float, float, float, float]:
    """(max unit error, energy at the start and the end, energy drift, largest node motion)
    over the finite saved states of one copy, vectorised over the states: the formulas of
    :meth:`RodModel.energy <tenseg.dynamics.model.RodModel.energy>` and
    :meth:`~tenseg.dynamics.result.SimulationResult.energy_drift`."""
    states = states[np.all(np.isfinite(states), axis=1)]
    c = model.equations
    nq, k = c.nq, c.k
    q, qd = states[:, :nq], states[:, nq:]
    if c.H is None:
        Q, Qd = q.reshape(-1, c.nc, c.d), qd.reshape(-1, c.nc, c.d)
    else:
        Q = (c.H @ q.T).T.reshape(-1, c.nc, c.d) + c.q0.reshape(c.nc, c.d)
        Qd = (c.H @ qd.T).T.reshape(-1, c.nc, c.d)
    B = q[:, c.b_idx]
    unit = float(np.max(np.abs(np.sqrt(np.einsum("tkd,tkd->tk", B, B)) - 1.0))) if k else 0.0
    Rd, Bd, Pd = Qd[:, :k], Qd[:, k:2 * k], Qd[:, 2 * k:]
    kin = 0.5 * (_dot(Rd, Rd) @ c.m + 2.0 * _dot(Rd, Bd) @ c.f + _dot(Bd, Bd) @ c.J
                 + _dot(Pd, Pd) @ c.mp)
    S = (c.K @ q.T).T + (0.0 if c.s0 is None else c.s0)
    length = np.sqrt(np.sum(S.reshape(-1, c.d, c.m_s) ** 2, axis=1))
    pot = 0.5 * (np.maximum(length - c.l0, 0.0) ** 2) @ c.kappa
    grav = -(Q[:, :k] @ c.gravity) @ c.m - (Q[:, k:2 * k] @ c.gravity) @ c.f \
        - (Q[:, 2 * k:] @ c.gravity) @ c.mp
    N = np.einsum("nc,tcd->tnd", model.Psi.toarray(), Q) if Q.shape[0] else Q
    if c.W.any():
        grav = grav - np.einsum("dn,tnd->t", c.W, N + model.Y.T)
    E = kin + pot + grav
    scale = float(np.max(kin + pot + np.abs(grav - grav[0])))
    drift = float(np.max(np.abs(E - E[0]))) / scale if scale > 0 else 0.0
    motion = float(np.max(np.linalg.norm(N - N[:1], axis=2)))
    return unit, float(E[0]), float(E[-1]), drift, motion


def simulate_batch(model: Any, t_span: Sequence[float] | float, x0: Any = None, *,
                   copies: int | None = None, perturb: float = 0.0, prestress: Any = None,
                   rest_lengths: Any = None, stiffness: Any = None, damping: Any = None,
                   gravity: Any = None, dt: float = 1e-4, save_every: int = 1,
                   project: bool = False, max_unit_error: float = 1e-3,
                   max_wall_s: float = math.inf, threads: int | None = None,
                   progress: Callable[[float], Any] | None = None, seed: int = 0,
                   controller: Any = None, core: str = "auto",
                   label: str = "") -> BatchResult:
    r"""Integrate many independent copies of a rod model with RK4 in one call.

    Parameters
    ----------
    model : RodModel or sequence of RodModel
        One model, whose copies differ by the per-copy arguments below, or one model per
        copy (of one topology: same nodes, members, supports and formulation).
    t_span : (float, float) or float
        As for :func:`~tenseg.dynamics.simulate`.
    x0 : array_like (n_state,) or (B, n_state), optional
        The start of every copy, or one per copy; default the copy's configuration at
        rest, displaced by ``perturb`` with seed ``seed + k`` for copy k.
    copies : int, optional
        B, where no per-copy argument says it.
    perturb : float
        Relative size of the random initial displacement (``model.perturbed_state``).
    prestress : float or array_like (B,), optional
        Prestress level: the string force densities of the configuration times this
        factor (rest lengths by (2.7), :func:`prestress_rest_lengths`).
    rest_lengths, stiffness : array_like (m_s,) or (B, m_s), optional
        String rest lengths (m) and stiffnesses (N/m) of every copy.
    damping : float or array_like (B,), optional
        String damping (N s/m).
    gravity : float, array_like (d,), (B,) or (B, d), optional
        Gravity of every copy (a magnitude along the last axis, or a vector).
    dt, save_every, project, max_unit_error, max_wall_s : optional
        As for :class:`~tenseg.dynamics.RK4` and :func:`~tenseg.dynamics.simulate`;
        a copy that stops being finite or exceeds ``max_unit_error`` stops alone.
    threads : int, optional
        Threads that run the blocks of copies (default: the cores this process may use).
    progress : callable, optional
        Called with the fraction done after each chunk of steps.
    seed : int
        The seed of copy 0's displacement (copy k: ``seed + k``), >= 0.
    controller : control law or sequence of them, optional
        Copies under a controller: one law for every copy or one per copy (e.g.
        :func:`tenseg.control.batch_controllers`, laws of one target with per-copy
        gains); every copy then runs the single closed-loop run of its law (RK4, the
        law's pass compiled where numba is installed), and the gains that differ are
        columns of the table.  See :mod:`tenseg.dynamics.batch_numpy`.
    core : {"auto", "compiled", "numpy"}
        ``"auto"`` and ``"compiled"`` run the copies as lanes of the compiled core where
        numba is installed (else the numpy path, and the notes say so once);
        ``"numpy"`` runs the numpy reference, copy after copy.
    label : str
        The structure's name in the summary.

    Returns
    -------
    BatchResult

    Raises
    ------
    StructureError
        Bad arguments; models of different topologies.
    SolverError
        The wall-clock guard.
    """
    from .integrate import _run_options, _time_span

    models_in = list(model) if isinstance(model, Sequence) else None
    if models_in is not None and not models_in:
        raise StructureError("model is an empty sequence: give a rod model, or one per copy")
    base = models_in[0] if models_in else model
    core = check_choice("core", core, CORES)
    eq = base.equations
    per = {"x0": x0, "prestress": prestress, "rest_lengths": rest_lengths,
           "stiffness": stiffness, "damping": damping, "gravity": gravity}
    if copies is None and isinstance(controller, Sequence):
        copies = len(controller)  # one law per copy
    count = _count(models_in if models_in else model, copies, per, eq.m_s, eq.d)
    t0, t1 = _time_span(t_span)
    save_every, limit = _run_options(save_every, project, max_unit_error, progress)
    integrator = RK4(dt, max_wall_s)
    params: dict[str, np.ndarray] = {}
    if models_in is not None:
        models = models_in
        concat([packed(m) for m in models])  # one topology, or a StructureError
    else:
        models, params = _variants(base, count, prestress=prestress, rest_lengths=rest_lengths,
                                   stiffness=stiffness, damping=damping, gravity=gravity)
    perturb = check_real("perturb", perturb, low=0.0, hint="relative displacement")
    seed = check_int("seed", seed, 0, "the seed of copy 0's displacement")
    if x0 is None and perturb > 0:
        params["perturb_seed"] = np.arange(seed, seed + count, dtype=float)
    X0 = _initial_states(models, x0, perturb, limit, seed)
    opts = {"save_every": save_every, "limit": limit, "project": bool(project),
            "max_wall_s": integrator.max_wall_s, "threads": _threads(threads), "core": core,
            "label": str(label)}
    return _batch(models, X0, (t0, t1), integrator.dt, opts, params, progress, controller)


def _check_step_bounds(models: list[Any], X0: np.ndarray, dt: float, t0: float) -> None:
    """RK4's stability bound (:func:`~tenseg.dynamics.integrators.check_step_bound`) for
    the first copy and those of the largest damping, the stiffest string and the shortest
    rest lengths (the most prestress): the fastest rates of a batch; a few checks, not one
    a copy."""
    eqs = [m.equations for m in models]
    picks = {0, int(np.argmax([e.damping for e in eqs])),
             int(np.argmax([np.max(e.kappa, initial=0.0) for e in eqs])),
             int(np.argmin([np.sum(e.l0) for e in eqs]))}
    for k in sorted(picks):
        check_step_bound(models[k], dt, t0, X0[k], what=f"the batch (copy {k})")


def _batch(models: list[Any], X0: np.ndarray, span: tuple[float, float], dt: float,
           opts: dict[str, Any], params: dict[str, np.ndarray],
           progress: Callable[[float], Any] | None, controller: Any) -> BatchResult:
    """Run the copies (compiled, the numpy path, or under their laws) and sum every copy up."""
    t0, t1 = span
    if controller is None:  # a controlled copy is checked by its own closed-loop run
        _check_step_bounds(models, X0, dt, t0)
    n = round((t1 - t0) / dt)
    exact = n >= 1 and abs(n * dt - (t1 - t0)) <= 1e-9 * (t1 - t0)
    n = n if exact else math.ceil((t1 - t0) / dt)
    notes: list[str] = []
    wanted = opts["core"] != "numpy"
    if wanted and not fast.compiled_available():
        notes.append(FALLBACK_NOTE)
    laws, results, lanes, threads = None, None, 1, 0
    if controller is not None:
        laws, runs_of, gains = closed_loops(models, controller)
        params.update(gains)
        core = "compiled" if all(getattr(law, "backend", "") == "numba" for law in laws) \
            else "numpy"
        integrator = f"RK4(dt={dt:g}, closed loop)"  # the core: the law's pass
    else:
        runs_of = models
        core = "compiled" if wanted and fast.compiled_available() else "numpy"
        integrator = f"RK4(dt={dt:g}, {core})"
    started = time.perf_counter()
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        if controller is None and core == "compiled":
            grid = (n, exact, dt, t1 - (t0 + (n - 1) * dt))
            run, lanes, threads = _run_compiled(models, X0, grid, opts, progress)
        else:
            run, results = run_in_turn(runs_of, X0, (t0, t1), dt, opts, laws, progress)
    wall = time.perf_counter() - started
    steps = _saves(0, n, n, opts["save_every"])
    times = np.concatenate([[t0], np.where(steps == n, t1, t0 + steps * dt)])
    for i in np.flatnonzero(run.failed_step > 0):
        run.states[i, 1:][steps >= run.failed_step[i]] = np.nan
    if controller is None:
        rows = np.array([_copy_summary(m, s) for m, s in zip(models, run.states, strict=True)])
    else:
        assert results is not None
        rows = np.array([summary_of_states(m, s, r) for m, s, r in
                         zip(runs_of, run.states, results, strict=True)])
    return BatchResult(
        times=times, states=run.states, parameters=params, failed_step=run.failed_step,
        failure=tuple(run.failure), slack_events=run.events, max_unit_error=rows[:, 0],
        energy_initial=rows[:, 1], energy_final=rows[:, 2], energy_drift=rows[:, 3],
        max_motion=rows[:, 4], steps=int(n), rods=int(models[0].n_rods), lanes=lanes,
        threads=threads, dt=dt, wall_s=wall, integrator=integrator,
        notes=_common_notes(runs_of) + tuple(notes), models=tuple(runs_of), core=core,
        label=opts["label"])


def _common_notes(models: list[Any]) -> tuple[str, ...]:
    """The notes every copy's model has, and one line for those that differ (the laws of a
    controlled batch: their gains are the table's columns)."""
    first = tuple(str(n) for n in models[0].notes)
    common = tuple(n for n in first if all(n in m.notes for m in models[1:]))
    if len(common) < len(first):
        common += ("the copies' models differ (each copy's law or model; what varies is "
                   "in the table)",)
    return common


def _threads(threads: Any) -> int:
    """The threads of a batch: given, else the cores this process may use."""
    if threads is not None:
        return check_int("threads", threads, 1, "threads of the batch")
    import os

    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (
        os.cpu_count() or 1)
