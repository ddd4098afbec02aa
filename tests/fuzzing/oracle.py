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
* every case within its time bound (enforced by the runner);
* an error message can be printed (no lone surrogate: ``str(exc).encode()`` works).

A command case (a payload with ``argv``, :mod:`.surfaces`) runs ``tenseg ARGV`` in a fresh
folder (``via`` ``"cli"`` in this process, ``"subprocess"`` as a real process) with the same
command-line property: exit 0 (strict JSON on standard output where ``--json`` is given)
or exit 2 with one ``error:`` line.  Besides:

* after exit 2 the output path does not exist, or still holds the earlier complete file;
* no file is left in the folder but the input and the outputs the command names;
* on exit 0 every output is read back (:data:`OUTPUT_CHECKS`): a run file by
  ``load_simulation``, a structure file by ``tenseg.load``, MJCF by MuJoCo (loaded and
  stepped: positive time step, finite state), VTK PolyData parsed (counts, finite
  numbers), CSV tables parsed (finite numbers), HTML complete (ends with ``</html>``).

A ``.npz`` case read through the API (``via="api"``) calls
``tenseg.dynamics.load_simulation``: a run whose ``summary()`` is strict JSON, or a
``FileFormatError`` naming the file.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
import random
import re
import shutil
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

_SUFFIX = {"json": ".json", "yaml": ".yaml", "matlab-json": ".json", "mat": ".mat",
           "npz": ".npz", "none": ""}

#: what the earlier complete file at an output path holds (``Payload.previous``)
PREVIOUS = b"the earlier complete file\n"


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

    @property
    def surface(self) -> str:
        """The surface of the summary table: the command, ``npz``, or for a structure file
        read by the loaders ``api`` and by ``tenseg analyze FILE`` ``analyze-file``."""
        from .surfaces import SURFACE_OF

        if self.generator in SURFACE_OF:
            return SURFACE_OF[self.generator]
        if self.payload.fmt == "npz":
            return "npz"
        if self.payload.argv:
            return str(self.payload.argv[0])
        return "analyze-file" if self.via in ("cli", "subprocess") else "api"

    def describe(self) -> dict[str, Any]:
        d = asdict(self)
        p = self.payload
        d["payload"] = {"fmt": p.fmt, "note": p.note, "size": len(p.data), "argv": list(p.argv),
                        "out": p.out, "check": p.check, "previous": p.previous}
        d["surface"] = self.surface
        return d


def make_case(generator: str, index: int, payload: Payload, run_seed: int,
              via: str | None = None) -> Case:
    """How a payload is read: drawn from the case's own random stream."""
    rng = random.Random(f"{run_seed}:{generator}:{index}:via")
    if payload.argv or payload.fmt in ("npz", "none"):  # a command (or a run file)
        if via is None:
            via = rng.choice(["api", "cli"]) if payload.fmt == "npz" else "cli"
        return Case(generator, index, payload, via, None, _SUFFIX[payload.fmt], False)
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
            if case.payload.fmt == "npz" and case.via == "api":
                outcome = _run_npz_api(case, workdir)
            elif case.payload.argv:
                outcome = _run_command(case, workdir)
            elif case.via in ("cli", "subprocess"):
                outcome = _run_cli(case, workdir)
            else:
                outcome = _run_api(case, workdir)
        except TensegError as exc:
            outcome = _error(exc)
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


def _error(exc: BaseException) -> Outcome:
    """A ``TensegError``: an error outcome, or a failure when its message cannot be printed."""
    message = str(exc)
    try:
        message.encode("utf-8")
    except UnicodeEncodeError:
        return Outcome("unprintable message", type(exc).__name__,
                       message.encode("utf-8", "backslashreplace").decode()[:500])
    return Outcome("error", type(exc).__name__, message[:500])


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
               tb: str = "", *, want_json: bool = True,
               what: str = "tenseg analyze --json") -> Outcome:
    if exc is not None and not isinstance(exc, SystemExit):
        return Outcome("exception", type(exc).__name__, tb)
    if "Traceback (most recent call last)" in err:
        return Outcome("cli", "traceback", err[-3000:])
    if "RuntimeWarning" in err:
        return Outcome("cli", "RuntimeWarning on stderr", err[-3000:])
    if code == 0:
        if not want_json:
            return Outcome("ok")
        strict_json(out, what)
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
        ran = _invoke(["analyze", str(path), "--json"], "subprocess")
        if isinstance(ran, Outcome):
            return ran
        return _check_cli(ran[0], ran[1], ran[2])
    from click.testing import CliRunner

    from tenseg.cli import main

    result = CliRunner().invoke(main, ["analyze", str(path), "--json"])
    tb = ""
    if result.exc_info is not None and not isinstance(result.exception, SystemExit):
        tb = "".join(traceback.format_exception(*result.exc_info)[-12:])
        if isinstance(result.exception, CaseTimeout):
            raise result.exception
    return _check_cli(result.exit_code, result.stdout, result.stderr, result.exception, tb)


# ------------------------------------------------------------------ commands


def _subprocess_env() -> dict[str, str]:
    return dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1",
                MKL_NUM_THREADS="1", PYTHONWARNINGS="default::RuntimeWarning")


def _invoke(argv: list[str], via: str) -> tuple[int, str, str, BaseException | None, str] | \
        Outcome:
    """Run ``tenseg ARGV``: (exit code, stdout, stderr, exception, traceback)."""
    if via == "subprocess":
        exe = Path(sys.executable).with_name("tenseg")
        try:
            proc = subprocess.run([str(exe), *argv], capture_output=True, timeout=60,
                                  env=_subprocess_env(), check=False)
        except subprocess.TimeoutExpired:
            return Outcome("timeout", "subprocess", "over 60 s")
        out = proc.stdout.decode("utf-8", "replace")
        err = proc.stderr.decode("utf-8", "replace")
        if proc.returncode < 0:
            return Outcome("crash", f"signal {-proc.returncode}", err[-3000:])
        return proc.returncode, out, err, None, ""
    from click.testing import CliRunner

    from tenseg.cli import main

    result = CliRunner().invoke(main, argv)
    tb = ""
    if result.exc_info is not None and not isinstance(result.exception, SystemExit):
        if isinstance(result.exception, CaseTimeout):
            raise result.exception
        tb = "".join(traceback.format_exception(*result.exc_info)[-12:])
    return result.exit_code, result.stdout, result.stderr, result.exception, tb


def expected_outputs(case: Case) -> set[str]:
    """The names of the files the command may write in its folder."""
    p = case.payload
    if not p.out:
        return set()
    if p.check == "csv" and "--table" not in p.argv:
        # tenseg.export.csv.table_paths: only a .csv ending is taken off (out.txt writes
        # out.txt.members.csv)
        stem = p.out[:-4] if p.out.lower().endswith(".csv") else p.out
        return {f"{stem}.members.csv", f"{stem}.nodes.csv", p.out}
    return {p.out}


def _run_command(case: Case, workdir: Path) -> Outcome:
    p = case.payload
    folder = workdir / "cmd"
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    inp = folder / f"in{case.suffix}"
    if p.fmt != "none":
        inp.write_bytes(p.data)
    out = folder / p.out if p.out else None
    if out is not None and p.previous:
        out.write_bytes(PREVIOUS)
    before = set(os.listdir(folder))
    argv = [str(inp) if a == "{in}" else str(out) if a == "{out}" else a for a in p.argv]
    ran = _invoke(argv, case.via)
    if isinstance(ran, Outcome):
        return ran
    code, stdout, stderr, exc, tb = ran
    want_json = "--json" in argv or p.check == "stdout-json"
    outcome = _check_cli(code, stdout, stderr, exc, tb, want_json=want_json,
                         what=f"tenseg {argv[0]}" + (" --json" if "--json" in argv else ""))
    if outcome.failed:
        return outcome
    expected = expected_outputs(case)
    left = sorted(set(os.listdir(folder)) - before - expected)
    if left:
        return Outcome("output", "leftover file", f"{left[:5]} after exit {code}")
    if outcome.kind == "error":
        if out is not None and out.exists() and (not p.previous or
                                                 out.read_bytes() != PREVIOUS):
            return Outcome("output", "half-written file after exit 2",
                           f"{out.name}: {out.read_bytes()[:200]!r}")
        new = sorted((set(os.listdir(folder)) - before) & expected)
        if new:
            return Outcome("output", "file written before exit 2", str(new))
        return outcome
    if out is None or not p.check or p.check == "stdout-json":
        return outcome
    return _check_output(case, folder, out)


def _check_output(case: Case, folder: Path, out: Path) -> Outcome:
    """An output written on exit 0, read back."""
    check = case.payload.check
    try:
        if check.startswith("csv"):
            table = check.partition("-")[2]
            if table in ("members", "nodes"):
                paths = [out]
            else:
                from tenseg.export.csv import table_paths

                paths = [Path(q) for q in table_paths(out)]
            for path in paths:
                check_csv(path)
        elif check == "mjcf":
            check_mjcf(out, timestep_given="--timestep" in case.payload.argv)
        else:
            OUTPUT_CHECKS[check](out)
    except OutputError as exc:
        return Outcome("output", f"{check}: {exc.args[0]}", str(exc.args[1:])[:2000])
    return Outcome("ok")


class OutputError(Exception):
    """An output file that cannot be read back: (short label, detail)."""


def _finite_text(text: str, where: str) -> None:
    for tok in text.split():
        try:
            v = float(tok)
        except ValueError:
            continue
        if not math.isfinite(v):
            raise OutputError("non-finite number", f"{where}: {tok}")


def check_structure(path: Path) -> None:
    import tenseg
    from tenseg.errors import TensegError

    if not path.exists():
        raise OutputError("no file after exit 0", path.name)
    try:
        tenseg.load(path)
    except TensegError as exc:
        raise OutputError("written structure does not load", str(exc)[:500]) from None


def check_npz(path: Path) -> None:
    from tenseg.dynamics import load_simulation
    from tenseg.errors import TensegError

    if not path.exists():
        raise OutputError("no file after exit 0", path.name)
    try:
        run = load_simulation(path)
    except TensegError as exc:
        raise OutputError("written run does not load", str(exc)[:500]) from None
    strict_json(json.dumps(run.summary()), "SimulationResult.summary() of the written run")


def check_html(path: Path) -> None:
    if not path.exists():
        raise OutputError("no file after exit 0", path.name)
    tail = path.read_bytes()[-200:].rstrip()
    if not tail.lower().endswith(b"</html>"):
        raise OutputError("incomplete HTML", repr(tail[-80:]))


def check_mjcf(path: Path, timestep_given: bool = False) -> None:
    """MuJoCo loads the model and steps it: positive finite time step, finite state, and
    with the default time step no instability warning in five steps."""
    if not path.exists():
        raise OutputError("no file after exit 0", path.name)
    try:
        import mujoco  # type: ignore[import-untyped]
    except ImportError:  # without MuJoCo: the XML and its numbers
        mujoco = None
    if mujoco is None:
        import xml.etree.ElementTree as ET

        root = ET.parse(path).getroot()
        opt = root.find("option")
        ts = float(opt.get("timestep", "0.002")) if opt is not None else 0.002
        if not (ts > 0 and math.isfinite(ts)):
            raise OutputError("timestep not positive", ts)
        for el in root.iter():
            for key, value in el.attrib.items():
                _finite_text(value, f"{el.tag}@{key}")
        return
    try:
        model = mujoco.MjModel.from_xml_path(str(path))
    except Exception as exc:  # MuJoCo's own error: the export cannot run
        raise OutputError("MuJoCo refuses the model", str(exc)[:500]) from None
    ts = float(model.opt.timestep)
    if not (ts > 0 and math.isfinite(ts)):
        raise OutputError("timestep not positive", ts)
    data = mujoco.MjData(model)
    if model.nkey:
        # the "equilibrium" keyframe holds the actuated strings' controls (their rest
        # lengths); from the default data (controls 0) an actuated model starts far from rest
        mujoco.mj_resetDataKeyframe(model, data, 0)
    t0 = data.time
    mujoco.set_mju_user_warning(lambda text: None)  # counted in data.warning, not printed
    for _ in range(5):
        mujoco.mj_step(model, data)
    if not data.time > t0:
        raise OutputError("MuJoCo does not advance", data.time)
    import numpy as np

    if not (np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))):
        raise OutputError("non-finite state after 5 steps", data.qpos[:6].tolist())
    bad = [w.name for w in (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
                            mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_INERTIA)
           if data.warning[int(w)].number > 0]
    if bad and not timestep_given:
        # with the time step tenseg chose (1/40 of the fastest period) the model must not
        # blow up in five steps; a --timestep of the user's is the user's choice
        raise OutputError("MuJoCo unstable with the default time step", bad)


def check_vtk(path: Path) -> None:
    """VTK PolyData (XML, ascii): point and line counts, finite numbers."""
    import xml.etree.ElementTree as ET

    if not path.exists():
        raise OutputError("no file after exit 0", path.name)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise OutputError("VTK is not XML", str(exc)) from None
    piece = root.find("PolyData/Piece")
    if root.tag != "VTKFile" or piece is None:
        raise OutputError("not VTK PolyData", root.tag)
    n_points = int(piece.get("NumberOfPoints", "-1"))
    n_lines = int(piece.get("NumberOfLines", "-1"))
    for section, count in (("PointData", n_points), ("CellData", n_lines)):
        for arr in piece.findall(f"{section}/DataArray"):
            values = (arr.text or "").split()
            comps = int(arr.get("NumberOfComponents", "1"))
            if len(values) != count * comps:
                raise OutputError("VTK array length", f"{arr.get('Name')}: {len(values)} "
                                                      f"values for {count} x {comps}")
            _finite_text(arr.text or "", f"{section}/{arr.get('Name')}")
    points = piece.find("Points/DataArray")
    if points is None or len((points.text or "").split()) != 3 * n_points:
        raise OutputError("VTK points", "missing or wrong length")
    _finite_text(points.text or "", "Points")
    conn = piece.find("Lines/DataArray[@Name='connectivity']")
    if conn is None or len((conn.text or "").split()) != 2 * n_lines:
        raise OutputError("VTK lines", "missing or wrong length")
    if any(not 0 <= int(v) < n_points for v in (conn.text or "").split()):
        raise OutputError("VTK lines", "index out of range")


def check_csv(path: Path) -> None:
    """A CSV table: a header and rows of its width, every number finite."""
    if not path.exists():
        raise OutputError("no file after exit 0", path.name)
    with path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows or not rows[0]:
        raise OutputError("CSV without a header", path.name)
    for k, row in enumerate(rows[1:], 1):
        if len(row) != len(rows[0]):
            raise OutputError("CSV row width", f"{path.name} row {k}")
        for cell in row:
            try:
                v = float(cell)
            except ValueError:
                continue
            if not math.isfinite(v):
                raise OutputError("non-finite number", f"{path.name} row {k}: {cell}")


OUTPUT_CHECKS = {"structure": check_structure, "npz": check_npz, "html": check_html,
                 "mjcf": check_mjcf, "vtk": check_vtk}


def _run_npz_api(case: Case, workdir: Path) -> Outcome:
    """``load_simulation`` of a run file: a run with a strict-JSON summary, or a
    ``FileFormatError`` that names the file."""
    from tenseg.dynamics import load_simulation
    from tenseg.errors import FileFormatError, TensegError

    path = workdir / f"run{case.suffix}"
    path.write_bytes(case.payload.data)
    try:
        run = load_simulation(path)
    except TensegError as exc:
        outcome = _error(exc)
        if outcome.failed:
            return outcome
        if not isinstance(exc, FileFormatError):
            return Outcome("npz", f"{type(exc).__name__}, not FileFormatError", str(exc)[:500])
        if path.name not in str(exc):
            return Outcome("npz", "error does not name the file", str(exc)[:500])
        return outcome
    strict_json(json.dumps(run.summary()), "SimulationResult.summary()")
    return Outcome("ok")
