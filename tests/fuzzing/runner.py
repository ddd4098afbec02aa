"""The fuzz run: worker processes, a time bound on every case, the summary by outcome.

The run is split into chunks of cases of one generator; each worker process (spawned, one
BLAS thread) takes a chunk at a time and, for every case, first sends the case to the
parent and then its outcome.  Two timers bound a case: in the worker, ``SIGALRM`` after
``case_timeout`` seconds raises :class:`~fuzzing.oracle.CaseTimeout` (counted as a
timeout); in the parent, a worker silent for ``case_timeout + grace`` seconds (a hang in
C code, where no signal handler runs) is killed, its case counted as a timeout and the
worker replaced.  A worker that dies (a crash, the memory limit) is counted as a crash
with the case it was running.  Failing inputs are saved for reproduction with a JSON note
of how they were read (``run.py --replay NOTE.json``).
"""

from __future__ import annotations

import json
import multiprocessing as mp
import os
import re
import shlex
import shutil
import signal
import sys
import tempfile
import time
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any

from .oracle import Case, CaseTimeout, Outcome

CHUNK = 50
TOP_UP_BASE = 2 * 10**9  # indices of the cases run again after a chunk ran short
#: memory per worker: a memory bomb becomes a MemoryError (a failure), not a swapping machine
MEMORY_LIMIT = 4 * 2**30
GRACE = 15.0
SAVED_PER_SIGNATURE = 5  # failing inputs kept per failure class (outcome and place)


class HarnessError(Exception):
    """A generator failed to make a case (a bug of the harness, not of tenseg)."""


def generator_weights() -> dict[str, float]:
    from .mutations import MUTATORS
    from .strategies import STRATEGIES
    from .surfaces import COMMANDS

    return {**{k: w for k, (_, w) in MUTATORS.items()},
            **{k: w for k, (_, w) in STRATEGIES.items()},
            **{k: w for k, (_, w) in COMMANDS.items()}}


def plan(cases: int, subprocesses: int, generators: list[str] | None = None
         ) -> list[tuple[str, int, int, str | None]]:
    """Chunks (generator, first index, count, forced via) summing to ``cases``; only the
    named ``generators`` when given."""
    weights = generator_weights()
    if generators:
        unknown = set(generators) - set(weights)
        if unknown:
            raise ValueError(f"no generator {', '.join(sorted(unknown))}; generators: "
                             f"{', '.join(sorted(weights))}")
        weights = {g: w for g, w in weights.items() if g in generators}
    total = sum(weights.values())
    api_cases = cases - subprocesses
    counts = {g: int(api_cases * w / total) for g, w in weights.items()}
    # the remainder of the rounding to the heaviest generators
    for g in sorted(weights, key=lambda g: -weights[g])[:api_cases - sum(counts.values())]:
        counts[g] += 1
    chunks: list[tuple[str, int, int, str | None]] = []
    for g, n in counts.items():
        chunks += [(g, start, min(CHUNK, n - start), None) for start in range(0, n, CHUNK)]
    sub_gens = ["tree", "simulate", "extreme", "design", "yaml", "export", "nesting", "view",
                "unicode", "npz", "bytes", "generate", "hyp-schema", "export-file", "mat",
                "simulate-file"]
    sub_gens = [g for g in sub_gens if g in weights] or sorted(weights)
    for k in range(subprocesses):  # distinct from the in-process cases: indices from 10**9
        chunks.append((sub_gens[k % len(sub_gens)], 10**9 + k, 1, "subprocess"))
    # interleave generators so that an interrupted or partial run still sees all of them
    chunks.sort(key=lambda c: (c[1] % 10**9, c[0]))
    return chunks


# ------------------------------------------------------------------ the worker


def _alarm(signum: int, frame: Any) -> None:
    raise CaseTimeout


def _worker(conn: Connection, run_seed: int, case_timeout: float) -> None:
    import resource

    try:
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    except (ValueError, OSError):
        pass
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles ^C
    from .oracle import make_case

    workdir = Path(tempfile.mkdtemp(prefix="tenseg-fuzz-"))
    _warm_up(workdir)

    def one(case: Case) -> None:
        conn.send(("start", case))
        conn.send(("done", timed_run(case, workdir, case_timeout)))

    try:
        while True:
            task = conn.recv()
            if task is None:
                break
            gen, start, count, via = task
            try:
                _run_chunk(gen, start, count, via, run_seed, one, make_case)
            except Exception as exc:  # the harness itself: reported, never hidden
                conn.send(("harness", f"{gen}@{start}: {type(exc).__name__}: {exc}"))
            conn.send(("chunk", None))
    finally:
        shutil.rmtree(workdir, ignore_errors=True)


def timed_run(case: Case, workdir: Path, case_timeout: float) -> Outcome:
    """Run a case under a ``SIGALRM`` timer (main thread only): past the bound, a timeout."""
    from .oracle import run_case

    previous = signal.signal(signal.SIGALRM, _alarm)
    t0 = time.perf_counter()
    signal.setitimer(signal.ITIMER_REAL, case_timeout)
    try:
        outcome = run_case(case, workdir)
    except CaseTimeout:
        outcome = Outcome("timeout", "", f"over {case_timeout:g} s")
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    outcome.elapsed = time.perf_counter() - t0
    return outcome


def _warm_up(workdir: Path) -> None:
    """Import and run everything once, so that no case pays for the imports."""
    import scipy.io  # noqa: F401
    from click.testing import CliRunner

    import tenseg.io
    from tenseg.cli import main
    from tenseg.report import analyze
    from tenseg.topologies import GENERATORS

    from .surfaces import BOMB_SIZES, _bomb_body, npz_seeds

    s = GENERATORS["prism"]()
    analyze(tenseg.io.loads(tenseg.io.dumps(s))).to_json()
    path = workdir / "warm.json"
    path.write_text(tenseg.io.dumps(s))
    CliRunner().invoke(main, ["analyze", str(path), "--json"])
    # the command surfaces: their imports, the run files and the zip bombs made once
    for argv in (["simulate", "prism", "--t", "0.001", "--json"],
                 # the compiled core's kernels, 3-D and planar, one lane and lanes
                 ["simulate", "prism", "--t", "0.001", "--core", "compiled", "--json"],
                 ["simulate", "prism", "--t", "0.001", "--copies", "2", "--json"],
                 ["simulate", "planar-cross", "--t", "0.001", "--core", "compiled"],
                 ["simulate", "planar-cross", "--t", "0.001", "--copies", "2"],
                 ["design", "tbar", "--json"],
                 ["export", "prism", "-o", str(workdir / "warm.xml")],
                 ["export", "prism", "-o", str(workdir / "warm.vtp")],
                 ["view", "prism", "--simulate", "--t", "0.001", "-o",
                  str(workdir / "warm.html")]):
        CliRunner().invoke(main, argv)
    try:
        import mujoco  # type: ignore[import-untyped]

        mujoco.MjModel.from_xml_path(str(workdir / "warm.xml"))
    except Exception:
        pass
    for name in ("warm.xml", "warm.vtp", "warm.html"):
        (workdir / name).unlink(missing_ok=True)
    npz_seeds()
    for size in BOMB_SIZES:
        _bomb_body(size)


def _run_chunk(gen: str, start: int, count: int, via: str | None, run_seed: int,
               one: Any, make_case: Any) -> None:
    from .mutations import MUTATORS, make_payload
    from .surfaces import COMMANDS, make_command

    if gen in COMMANDS or gen in MUTATORS:
        make = make_command if gen in COMMANDS else make_payload
        for i in range(start, start + count):
            try:
                payload = make(gen, i, run_seed)
            except Exception as exc:  # a bug of the generator: reported, the run goes on
                raise HarnessError(f"{gen}#{i}: {type(exc).__name__}: {exc}") from exc
            one(make_case(gen, i, payload, run_seed, via))
        return
    from hypothesis import HealthCheck, Phase, Verbosity, given, settings
    from hypothesis import seed as hseed

    from .strategies import STRATEGIES

    index = iter(range(start, start + 10 * count + 10))

    @settings(max_examples=count, database=None, phases=[Phase.generate], deadline=None,
              suppress_health_check=list(HealthCheck), verbosity=Verbosity.quiet)
    @hseed(run_seed * 1_000_003 + start)
    @given(STRATEGIES[gen][0])
    def body(payload: Any) -> None:
        i = next(index)
        one(make_case(gen, i, payload, run_seed, via))

    body()


# ------------------------------------------------------------------ the parent


@dataclass
class _Slot:
    proc: Any
    conn: Connection
    chunk: tuple[str, int, int, str | None] | None = None
    case: Case | None = None
    since: float = 0.0
    done_in_chunk: int = 0


@dataclass
class Summary:
    """Counts by outcome, by generator and by way of reading; the failures saved."""

    cases: int = 0
    seconds: float = 0.0
    by_outcome: Counter[str] = field(default_factory=Counter)
    by_generator: dict[str, Counter[str]] = field(default_factory=lambda: defaultdict(Counter))
    by_via: dict[str, Counter[str]] = field(default_factory=lambda: defaultdict(Counter))
    by_surface: dict[str, Counter[str]] = field(default_factory=lambda: defaultdict(Counter))
    max_seconds: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    max_surface_seconds: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    total_surface_seconds: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    slowest: tuple[float, str] = (0.0, "")
    warnings: Counter[str] = field(default_factory=Counter)
    signatures: Counter[str] = field(default_factory=Counter)
    harness: list[str] = field(default_factory=list)
    saved: list[str] = field(default_factory=list)
    failures: int = 0
    over_limit: int = 0
    config: dict[str, Any] = field(default_factory=dict)

    def add(self, case: Case, outcome: Outcome, limit: float) -> None:
        self.cases += 1
        self.by_outcome[outcome.key] += 1
        col = "ok" if outcome.kind == "ok" else ("TensegError" if outcome.kind == "error"
                                                 else "failure")
        self.by_generator[case.generator][col] += 1
        self.by_via[case.via][col] += 1
        surface = case.surface
        self.by_surface[surface][col] += 1
        self.max_seconds[case.generator] = max(self.max_seconds[case.generator],
                                               outcome.elapsed)
        self.max_surface_seconds[surface] = max(self.max_surface_seconds[surface],
                                                outcome.elapsed)
        self.total_surface_seconds[surface] += outcome.elapsed
        if outcome.elapsed > self.slowest[0]:
            self.slowest = (outcome.elapsed, f"{case.generator}#{case.index}: "
                                             f"{case.payload.note[:80]}")
        if outcome.elapsed > limit:
            self.over_limit += 1
        for w in outcome.warnings:
            self.warnings[w] += 1
        if outcome.failed:
            self.failures += 1
            self.signatures[outcome.signature] += 1

    def to_dict(self) -> dict[str, Any]:
        return {
            "cases": self.cases, "seconds": round(self.seconds, 1), "failures": self.failures,
            "over_time_bound": self.over_limit, "config": self.config,
            "by_outcome": dict(self.by_outcome.most_common()),
            "by_generator": {g: dict(c) | {"max_s": round(self.max_seconds[g], 3)}
                             for g, c in sorted(self.by_generator.items())},
            "by_surface": {s: dict(c) | {
                "max_s": round(self.max_surface_seconds[s], 3),
                "mean_s": round(self.total_surface_seconds[s] / max(sum(c.values()), 1), 4)}
                for s, c in sorted(self.by_surface.items(), key=_surface_order)},
            "by_via": {v: dict(c) for v, c in sorted(self.by_via.items())},
            "slowest": {"seconds": round(self.slowest[0], 3), "case": self.slowest[1]},
            "failure_classes": dict(self.signatures.most_common()),
            "warnings": dict(self.warnings.most_common()),
            "harness_errors": self.harness, "saved": self.saved,
        }

    def table(self) -> str:
        """The summary as plain-text tables (the outcome table, then by generator)."""
        lines = [f"tenseg fuzz: {self.cases} cases in {self.seconds:.0f} s "
                 f"({self.config.get('jobs')} workers, seed {self.config.get('seed')}, "
                 f"bound {self.config.get('case_timeout')} s per case)", ""]
        width = max([len(k) for k in self.by_outcome] + [20])
        lines.append(f"{'outcome':<{width}}  {'cases':>7}  {'share':>6}")
        lines.append(f"{'-' * width}  {'-' * 7}  {'-' * 6}")
        for key, n in sorted(self.by_outcome.items(), key=_outcome_order):
            lines.append(f"{key:<{width}}  {n:>7}  {100 * n / max(self.cases, 1):>5.1f}%")
        lines.append("")
        gw = max([len(g) for g in self.by_generator] + [9])
        head = f"{'generator':<{gw}}  {'cases':>7}  {'ok':>7}  {'TensegError':>11}  " \
               f"{'failures':>8}  {'max s':>6}"
        lines += [head, "-" * len(head)]
        for g, c in sorted(self.by_generator.items()):
            lines.append(f"{g:<{gw}}  {sum(c.values()):>7}  {c['ok']:>7}  "
                         f"{c['TensegError']:>11}  {c['failure']:>8}  "
                         f"{self.max_seconds[g]:>6.2f}")
        lines.append("")
        sw = max([len(s) for s in self.by_surface] + [12])
        head = f"{'surface':<{sw}}  {'cases':>7}  {'ok':>7}  {'TensegError':>11}  " \
               f"{'failures':>8}  {'max s':>6}  {'mean s':>6}"
        lines += [head, "-" * len(head)]
        for name, c in sorted(self.by_surface.items(), key=_surface_order):
            n = sum(c.values())
            lines.append(f"{name:<{sw}}  {n:>7}  {c['ok']:>7}  {c['TensegError']:>11}  "
                         f"{c['failure']:>8}  {self.max_surface_seconds[name]:>6.2f}  "
                         f"{self.total_surface_seconds[name] / max(n, 1):>6.3f}")
        lines.append("")
        lines.append("read by: " + ", ".join(f"{v} {sum(c.values())}"
                                             for v, c in sorted(self.by_via.items())))
        lines.append(f"slowest case: {self.slowest[0]:.2f} s ({self.slowest[1]})")
        lines.append(f"cases over the {self.config.get('case_timeout')} s bound: "
                     f"{self.over_limit}; failures: {self.failures}")
        if self.signatures:
            lines.append("")
            lines.append("failure classes (outcome at the innermost tenseg frame):")
            for sig, n in self.signatures.most_common():
                lines.append(f"  {n:>6}  {sig}")
        if self.warnings:
            lines.append("warnings (not failures): " + "; ".join(
                f"{w} x{n}" for w, n in self.warnings.most_common(5)))
        for h in self.harness:
            lines.append(f"harness error: {h}")
        return "\n".join(lines)


def _surface_order(item: tuple[str, Any]) -> tuple[int, str]:
    from .surfaces import SURFACES

    name = item[0]
    return (SURFACES.index(name) if name in SURFACES else len(SURFACES), name)


def _outcome_order(item: tuple[str, int]) -> tuple[int, str]:
    key = item[0]
    rank = 0 if key == "ok" else 1 if key.startswith("TensegError") else 2
    return rank, key


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "-", text).strip("-")[:60] or "x"


def save_failure(case: Case, outcome: Outcome, folder: Path, run_seed: int) -> Path:
    """Write the input and a JSON note (how it was read, what happened) for reproduction."""
    sub = folder / _slug(outcome.key)
    sub.mkdir(parents=True, exist_ok=True)
    stem = f"{case.generator}-{case.index}"
    data = sub / f"{stem}{case.suffix or '.bin'}"
    data.write_bytes(case.payload.data)
    note = sub / f"{stem}.case.json"
    command = ""
    if case.payload.argv:  # a one-line reproducer of a command case
        command = "tenseg " + shlex.join(
            str(data) if a == "{in}" else case.payload.out if a == "{out}" else a
            for a in case.payload.argv)
    note.write_text(json.dumps({
        "input": data.name, "seed": run_seed, "case": case.describe(), "command": command,
        "outcome": {"kind": outcome.kind, "label": outcome.label,
                    "elapsed": round(outcome.elapsed, 3), "detail": outcome.detail},
        "replay": f".venv/bin/python tests/fuzzing/run.py --replay {note}",
    }, indent=1, ensure_ascii=True))
    return note


def run(cases: int, *, seed: int = 1, jobs: int = 2, case_timeout: float = 20.0,
        subprocesses: int | None = None, failures_dir: Path | None = None,
        progress: bool = True, generators: list[str] | None = None) -> Summary:
    """Run ``cases`` fuzz cases on ``jobs`` worker processes; return the summary."""
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")  # inherited by the workers: one core each
    if subprocesses is None:
        subprocesses = max(2, cases // 2000)
    subprocesses = min(subprocesses, cases)
    queue = plan(cases, subprocesses, generators)
    queue.reverse()  # pop() from the end
    summary = Summary(config={"cases": cases, "seed": seed, "jobs": jobs,
                              "case_timeout": case_timeout, "subprocesses": subprocesses,
                              "generators": generators or "all"})
    saved_per_signature: Counter[str] = Counter()
    topped_up = [0]
    ctx = mp.get_context("spawn")
    t0 = time.perf_counter()

    def spawn() -> _Slot:
        parent, child = ctx.Pipe()
        proc = ctx.Process(target=_worker, args=(child, seed, case_timeout), daemon=True)
        proc.start()
        child.close()
        return _Slot(proc, parent)

    def record(slot: _Slot, outcome: Outcome) -> None:
        assert slot.case is not None
        summary.add(slot.case, outcome, case_timeout)
        if outcome.failed and failures_dir is not None and \
                saved_per_signature[outcome.signature] < SAVED_PER_SIGNATURE:
            saved_per_signature[outcome.signature] += 1
            summary.saved.append(str(save_failure(slot.case, outcome, failures_dir, seed)))
        slot.case = None
        slot.done_in_chunk += 1

    def _top_up(slot: _Slot) -> None:
        """A chunk that ran short (a generator error, hypothesis stopping early): the
        missing cases again, under indices no other chunk uses."""
        if slot.chunk is None:
            return
        gen, _start, count, via = slot.chunk
        left = count - slot.done_in_chunk
        if left > 0 and topped_up[0] < cases:
            topped_up[0] += left
            queue.append((gen, TOP_UP_BASE + topped_up[0], left, via))

    def requeue_rest(slot: _Slot) -> None:
        """After a killed or dead worker: the chunk's cases not yet run, from the next one."""
        if slot.chunk is None:
            return
        gen, start, count, via = slot.chunk
        left = count - slot.done_in_chunk
        if left > 0:
            queue.append((gen, start + slot.done_in_chunk, left, via))

    def assign(slot: _Slot) -> bool:
        if not queue:
            slot.chunk = None
            return False
        slot.chunk = queue.pop()
        slot.done_in_chunk = 0
        slot.conn.send(slot.chunk)
        return True

    slots = [spawn() for _ in range(max(1, jobs))]
    for slot in slots:
        slot.since = time.perf_counter()
        assign(slot)
    last_report = time.perf_counter()
    warm_up_allowance = 120.0  # the first message of a new worker follows its imports
    try:
        while any(s.chunk is not None for s in slots):
            ready = wait([s.conn for s in slots if s.chunk is not None], timeout=1.0)
            now = time.perf_counter()
            for slot in [s for s in slots if s.conn in ready]:
                try:
                    msg = slot.conn.recv()
                except (EOFError, OSError):
                    msg = ("died", None)
                kind, value = msg
                if kind == "start":
                    slot.case, slot.since = value, now
                elif kind == "done":
                    record(slot, value)
                    slot.since = now
                elif kind == "harness":
                    summary.harness.append(value)
                elif kind == "chunk":
                    slot.since = now
                    _top_up(slot)
                    assign(slot)
                else:  # the worker died
                    slot.proc.join(5)
                    if slot.case is not None:
                        record(slot, Outcome("crash", f"exit code {slot.proc.exitcode}",
                                             "the worker process died running this case"))
                    requeue_rest(slot)
                    new = spawn()
                    new.since = now
                    slots[slots.index(slot)] = new
                    assign(new)
            for k, slot in enumerate(slots):
                if slot.chunk is None:
                    continue
                limit = case_timeout + GRACE if slot.case is not None else warm_up_allowance
                if now - slot.since > limit:
                    slot.proc.kill()
                    slot.proc.join(5)
                    if slot.case is not None:
                        record(slot, Outcome("timeout", "killed",
                                             f"no answer in {limit:g} s (a hang in C code?)",
                                             elapsed=now - slot.since))
                    requeue_rest(slot)
                    new = spawn()
                    new.since = now
                    slots[k] = new
                    assign(new)
            if progress and now - last_report > 15:
                last_report = now
                rate = summary.cases / max(now - t0, 1e-9)
                print(f"  {summary.cases}/{cases} cases, {rate:.0f}/s, "
                      f"{summary.failures} failures", file=sys.stderr, flush=True)
    finally:
        for slot in slots:
            try:
                slot.conn.send(None)
            except (OSError, ValueError):
                pass
        for slot in slots:
            slot.proc.join(10)
            if slot.proc.is_alive():
                slot.proc.kill()
    summary.seconds = time.perf_counter() - t0
    return summary


def replay(note_path: Path, case_timeout: float = 20.0) -> Outcome:
    """Run a saved failing case again, in this process."""
    from .mutations import Payload

    note = json.loads(note_path.read_text())
    c = note["case"]
    data = (note_path.parent / note["input"]).read_bytes()
    pl = c["payload"]
    case = Case(c["generator"], c["index"],
                Payload(data, pl["fmt"], pl["note"], tuple(pl.get("argv", ())),
                        pl.get("out", ""), pl.get("check", ""), pl.get("previous", False)),
                c["via"], c["fmt_arg"], c["suffix"], c["with_metadata"])
    workdir = Path(tempfile.mkdtemp(prefix="tenseg-fuzz-"))
    try:
        return timed_run(case, workdir, case_timeout)
    finally:
        shutil.rmtree(workdir, ignore_errors=True)
