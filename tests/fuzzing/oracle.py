"""One fuzz case run against its target, and the properties it must have.

A case is a payload (the bytes of a file) read one of four ways (``via``):

* ``"api"`` - ``tenseg.io.loads`` (or ``tenseg.io.load_matlab`` for ``.mat`` bytes);
* ``"file"`` - ``tenseg.load(path)`` of the bytes written to a file;
* ``"cli"`` - ``tenseg analyze FILE --json`` in this process (``click.testing.CliRunner``);
* ``"subprocess"`` - the same command as a real process.

The properties:

* the API raises a :class:`~tenseg.TensegError` or returns a structure; a structure that
  loads is written again (``tenseg.io.dumps``: strict JSON that loads back) and, when
  small, analysed (``tenseg.report.analyze``: a ``TensegError`` or a report whose
  ``to_json()`` is strict JSON, no ``NaN`` or ``Infinity``);
* the command line exits 0 with one strict JSON object on standard output, or exits 2
  with one line ``error: ...`` on standard error; never exit 1, never a traceback;
* no ``RuntimeWarning`` (an overflow or invalid value in numpy, as in the test suite);
* every case within its time bound (enforced by the runner).
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import random
import re
import subprocess
import sys
import traceback
import warnings
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from .mutations import Payload

#: a structure that loads is analysed only up to these sizes (the seeds are far smaller)
MAX_ANALYSED_MEMBERS = 300
MAX_ANALYSED_NODES = 200

VIAS = ("api", "file", "cli")
VIA_WEIGHTS = (70, 15, 15)

#: digests of the structures this process has analysed (many mutations load as the same)
_ANALYSED: set[bytes] = set()

_SUFFIX = {"json": ".json", "yaml": ".yaml", "matlab-json": ".json", "mat": ".mat"}


class CaseTimeout(BaseException):
    """Raised by the runner's timer when a case runs past its bound (not an ``Exception``,
    so that no ``except Exception`` in the code under test swallows it)."""


@dataclass(frozen=True)
class Case:
    """One input and how it is read."""

    generator: str
    index: int
    payload: Payload
    via: str
    fmt_arg: str | None  # the format passed to the API; None: from the extension / sniffed
    suffix: str  # of the file for "file", "cli" and "subprocess"
    with_metadata: bool

    def describe(self) -> dict[str, Any]:
        d = asdict(self)
        d["payload"] = {"fmt": self.payload.fmt, "note": self.payload.note,
                        "size": len(self.payload.data)}
        return d


def make_case(generator: str, index: int, payload: Payload, run_seed: int,
              via: str | None = None) -> Case:
    """How a payload is read: drawn from the case's own random stream."""
    rng = random.Random(f"{run_seed}:{generator}:{index}:via")
    if via is None:
        via = "api" if payload.fmt == "mat" and rng.random() < 0.5 else rng.choices(
            VIAS, VIA_WEIGHTS)[0]
    suffix = _SUFFIX[payload.fmt]
    if payload.fmt != "mat" and rng.random() < 0.1:
        suffix = rng.choice(["", ".yml", ".txt", ".JSON", ".yaml" if suffix == ".json"
                             else ".json"])
    fmt_arg: str | None = payload.fmt
    if payload.fmt in ("json", "yaml") and rng.random() < 0.2:
        fmt_arg = None  # sniffed from the first character
    return Case(generator, index, payload, via, fmt_arg, suffix,
                with_metadata=payload.fmt != "mat" and rng.random() < 0.3)


@dataclass
class Outcome:
    """What a case did: ``kind`` is ok, error (a TensegError), or a failure."""

    kind: str  # "ok", "error", "exception", "non-strict JSON", "cli", "timeout", "crash"
    label: str = ""  # the error or exception class, or what the command line did wrong
    detail: str = ""
    elapsed: float = 0.0
    warnings: list[str] = field(default_factory=list)

    @property
    def failed(self) -> bool:
        return self.kind not in ("ok", "error")

    @property
    def key(self) -> str:
        """The row of the summary table."""
        if self.kind == "ok":
            return "ok"
        if self.kind == "error":
            return f"TensegError: {self.label}"
        return f"{self.kind}: {self.label}" if self.label else self.kind


    @property
    def signature(self) -> str:
        """The outcome with the innermost tenseg frame of its traceback: one failure class."""
        frames = [ln.strip() for ln in self.detail.splitlines()
                  if ln.strip().startswith('File "')]
        ours = [f for f in frames if "/tenseg/" in f and "/tests/" not in f] or frames
        if not ours:
            return self.key
        where = re.sub(r'^File ".*?/((?:tenseg|site-packages)/[^"]*)", line (\d+), in (.*)$',
                       r"\1:\2 \3", ours[-1])
        return f"{self.key} at {where}"


class NonStrictJSON(Exception):
    """Output that is not strict JSON (``NaN``, ``Infinity``) or not JSON at all."""


def _refuse_constant(name: str) -> Any:
    raise NonStrictJSON(f"non-strict JSON constant {name}")


def strict_json(text: str, what: str) -> Any:
    """Parse ``text`` as strict JSON; raise :class:`NonStrictJSON` naming ``what``."""
    try:
        return json.loads(text, parse_constant=_refuse_constant)
    except NonStrictJSON as exc:
        raise NonStrictJSON(f"{what}: {exc}") from None
    except ValueError as exc:
        raise NonStrictJSON(f"{what}: not JSON: {exc}") from None


def _tail(limit: int = 12) -> str:
    lines = traceback.format_exc().rstrip().splitlines()
    return "\n".join(lines[-limit:])


def run_case(case: Case, workdir: Path) -> Outcome:
    """Run one case; the properties above decide the outcome (no timer here)."""
    from tenseg.errors import TensegError

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        warnings.simplefilter("error", RuntimeWarning)
        try:
            if case.via in ("cli", "subprocess"):
                outcome = _run_cli(case, workdir)
            else:
                outcome = _run_api(case, workdir)
        except TensegError as exc:
            outcome = Outcome("error", type(exc).__name__, str(exc)[:500])
        except NonStrictJSON as exc:
            outcome = Outcome("non-strict JSON", "", str(exc)[:2000])
        except CaseTimeout:
            raise
        except BaseException as exc:  # everything else is what the harness looks for
            if isinstance(exc, KeyboardInterrupt):
                raise
            outcome = Outcome("exception", type(exc).__name__, _tail())
    outcome.warnings = sorted({f"{w.category.__name__}: {str(w.message)[:80]}"
                               for w in caught})
    return outcome


def _write(case: Case, workdir: Path) -> Path:
    path = workdir / f"case{case.suffix}"
    path.write_bytes(case.payload.data)
    return path


def _run_api(case: Case, workdir: Path) -> Outcome:
    import tenseg
    import tenseg.io as tio

    if case.payload.fmt == "mat":
        if case.via == "file":
            s = tenseg.load(_write(case, workdir))
        else:
            s = tio.load_matlab(io.BytesIO(case.payload.data))
    elif case.via == "file":
        loaded = tenseg.load(_write(case, workdir), with_metadata=case.with_metadata)
        s = loaded[0] if isinstance(loaded, tuple) else loaded
    else:
        text = case.payload.data
        if case.fmt_arg is None:
            loaded = tenseg.load(io.BytesIO(text), with_metadata=case.with_metadata)
        else:
            loaded = tio.loads(text, case.fmt_arg, with_metadata=case.with_metadata)
        s = loaded[0] if isinstance(loaded, tuple) else loaded
    return _loaded(s, loaded if case.payload.fmt != "mat" else None)


def _loaded(s: Any, loaded: Any) -> Outcome:
    """A structure that loaded: written again, read back, analysed when small."""
    import tenseg.io as tio
    from tenseg.errors import TensegError
    from tenseg.report import analyze

    metadata = loaded[1] if isinstance(loaded, tuple) else None
    try:
        text = tio.dumps(s, "json", metadata=metadata)
    except TensegError as exc:
        # what loads must be writable again (a name that cannot be encoded, say)
        return Outcome("round trip", f"dumps: {type(exc).__name__}", str(exc)[:500])
    strict_json(text, "tenseg.io.dumps")
    try:
        again = tio.loads(text, "json")
    except TensegError as exc:
        return Outcome("round trip", f"loads(dumps): {type(exc).__name__}", str(exc)[:500])
    if again.n_members != s.n_members or again.nodes.shape != s.nodes.shape:
        return Outcome("round trip", "different structure", text[:500])
    digest = hashlib.sha1(text.encode()).digest()
    if digest in _ANALYSED:
        return Outcome("ok")  # the same structure as an earlier case: the same analysis
    if s.n_members <= MAX_ANALYSED_MEMBERS and s.n_nodes <= MAX_ANALYSED_NODES:
        if len(_ANALYSED) < 200_000:
            _ANALYSED.add(digest)
        report = analyze(s, name="fuzz")
        strict_json(report.to_json(), "AnalysisReport.to_json()")
        if digest[0] < 16:  # the text report of one structure in 16 (rich tables are slow)
            report.to_text()
    return Outcome("ok")


def _check_cli(code: int, out: str, err: str, exc: BaseException | None = None,
               tb: str = "") -> Outcome:
    if exc is not None and not isinstance(exc, SystemExit):
        return Outcome("exception", type(exc).__name__, tb)
    if "Traceback (most recent call last)" in err:
        return Outcome("cli", "traceback", err[-3000:])
    if code == 0:
        strict_json(out, "tenseg analyze --json")
        if not out.strip().startswith("{"):
            return Outcome("cli", "exit 0 without a JSON object", out[:500])
        return Outcome("ok")
    if code == 2:
        # one line "error: ...", followed only by the indented list of a file's problems
        # ("N problems:" and one "  path: message" line each)
        lines = err.rstrip("\n").split("\n")
        if not lines[0].startswith("error: ") or any(not ln.startswith("  ")
                                                     for ln in lines[1:]):
            return Outcome("cli", "exit 2 without an error line", err[:3000])
        if out.strip():
            return Outcome("cli", "exit 2 with output", out[:500])
        return Outcome("error", "exit 2", lines[0][:500])
    return Outcome("cli", f"exit {code}", (err or out)[-3000:])


def _run_cli(case: Case, workdir: Path) -> Outcome:
    path = _write(case, workdir)
    if case.via == "subprocess":
        exe = Path(sys.executable).with_name("tenseg")
        env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1",
                   MKL_NUM_THREADS="1")
        try:
            proc = subprocess.run([str(exe), "analyze", str(path), "--json"],
                                  capture_output=True, timeout=60, env=env, check=False)
        except subprocess.TimeoutExpired:
            return Outcome("timeout", "subprocess", "over 60 s")
        out = proc.stdout.decode("utf-8", "replace")
        err = proc.stderr.decode("utf-8", "replace")
        if proc.returncode < 0:
            return Outcome("crash", f"signal {-proc.returncode}", err[-3000:])
        return _check_cli(proc.returncode, out, err)
    from click.testing import CliRunner

    from tenseg.cli import main

    result = CliRunner().invoke(main, ["analyze", str(path), "--json"])
    tb = ""
    if result.exc_info is not None and not isinstance(result.exception, SystemExit):
        tb = "".join(traceback.format_exception(*result.exc_info)[-12:])
        if isinstance(result.exception, CaseTimeout):
            raise result.exception
    return _check_cli(result.exit_code, result.stdout, result.stderr, result.exception, tb)
