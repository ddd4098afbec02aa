#!/usr/bin/env python
"""Sweep the numeric options of the tenseg commands with extreme values (issue 18, item 4).

Every float option is tried at 1e308, -1e308, 1e-320, nan, inf, -inf, 0 and -0,
every int option at 0, -1 and 10**30, on the built-in targets prism, tbar, dbar
and tower: the options of ``simulate``, ``export`` (each format), ``view`` and
``analyze``, the generator parameters of the targets (through ``generate``,
``analyze`` and ``draw``), and the options and ``--material`` of every
``design`` family, with and without ``--verify``.  A case is a *finding* when

(a) it fails (exit status not 0) and its standard error has more than one
    line that does not start with a space;
(b) its standard error holds ``Warning``, ``Traceback``, a numpy repr
    (``np.float64(``, ``array(``), an internal name (``x0[``, ``model.``,
    ``self.``) or a Python identifier with an underscore (``max_steps``) that
    is not a field of the file format;
(c) it exits with a status other than 0 or 2 (a crash, or killed: over
    ``--timeout`` seconds or ``--memory`` GiB).

Each case runs in a child forked from this process (tenseg and its command
modules imported once), in a fresh temporary folder, with Python's default
warning filters, so that a warning shows as a user would see it.

Usage::

    .venv/bin/python tools/sweep_options.py                 # everything, 2 workers
    .venv/bin/python tools/sweep_options.py --only design --jobs 1
    .venv/bin/python tools/sweep_options.py --targets prism --json findings.json

It prints the counts by criterion and command, and one reproducer line per
finding (grouped: cases whose first error line is the same are shown once, with
a count).  The exit status is 1 when there are findings, else 0.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import select
import shlex
import signal
import sys
import tempfile
import time
from collections import Counter, defaultdict
from collections.abc import Iterator
from dataclasses import dataclass, field

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # a forked child must not share threads
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

FLOATS = ("1e308", "-1e308", "1e-320", "nan", "inf", "-inf", "0", "-0")
INTS = ("0", "-1", str(10**30))
TARGETS = ("prism", "tbar", "dbar", "tower")
FAMILIES = ("tbar", "dbar", "box", "prism", "prism-column", "plate", "clothesline", "michell")
MATERIALS = ("x:1e308,1e308,1e-308", "x:1e-320,1,1", "x:1,1e308,1", "x:1,1,1e308",
             "x:1e50,1e-50,1e50", "x:1e-50,1e50,1e-50", "x:nan,1,1", "x:inf,1,1")
# the options whose values are numbers, by command (the rest take text, paths or choices)
_FLOAT_METAVARS = {"FLOAT", "M", "KAPPA", "F|given"}
_INT_METAVARS = {"INT", "K"}
# the fields of the file format and the material, which a message may name
_FIELDS = {"force_density", "bar_stiffness", "string_stiffness", "rest_length",
           "member_materials", "node_names", "bar_names", "string_names", "youngs_modulus",
           "yield_strength", "inner_radius", "density_youngs_modulus_yield_strength"}
_PATTERNS = ("Warning", "Traceback", "np.float64(", "array(", "x0[", "model.", "self.")
_IDENT = re.compile(r"(?<![-\w./])([a-z][a-z0-9]*(?:_[a-z0-9]+)+)\b")


@dataclass
class Case:
    command: str
    argv: list[str]
    option: str

    def line(self) -> str:
        return "tenseg " + " ".join(shlex.quote(a) for a in self.argv)


@dataclass
class Outcome:
    case: Case
    rc: int
    stderr: str
    seconds: float
    reasons: list[str] = field(default_factory=list)


# ------------------------------------------------------------------- the cases
def _numeric_options(command: str) -> list[tuple[str, str]]:
    """(flag, "float" | "int") of every numeric option of a command."""
    import click

    from tenseg.cli import main

    cmd = main.get_command(click.Context(main), command)
    assert cmd is not None
    out = []
    for p in cmd.params:
        if not isinstance(p, click.Option) or p.is_flag:
            continue
        flag = max(p.opts, key=len)
        if isinstance(p.type, click.types._NumberRangeBase) or p.type is click.INT:
            out.append((flag, "int" if isinstance(p.type, click.types.IntRange | type(click.INT))
                        else "float"))
        elif p.metavar in _FLOAT_METAVARS:
            out.append((flag, "float"))
        elif p.metavar in _INT_METAVARS:
            out.append((flag, "int"))
    return out


def _generator_params(target: str) -> list[tuple[str, str]]:
    from tenseg.topologies import GENERATORS

    return [(f"--{p.cli}", p.kind.__name__) for p in GENERATORS[target].params
            if p.kind in (int, float)]


def _values(kind: str) -> tuple[str, ...]:
    return INTS if kind == "int" else FLOATS


# the options each command is run with besides the one swept: short runs, files in the
# (temporary) working folder
_BASE = {
    "simulate": ["--t", "0.01"],
    "view": ["-o", "v.html"],
    "analyze": [],
    "export-csv": ["--format", "csv", "-o", "e.csv"],
    "export-vtk": ["--format", "vtk", "-o", "e.vtp"],
    "export-mjcf": ["--format", "mjcf", "-o", "e.xml"],
    "generate": ["-o", "g.json"],
    "draw": ["-o", "d.png"],
}


def cases(only: set[str] | None, targets: tuple[str, ...]) -> Iterator[Case]:
    def wanted(name: str) -> bool:
        return only is None or name in only or name.split("-")[0] in only

    for variant in ("simulate", "view", "analyze", "export-csv", "export-vtk", "export-mjcf"):
        if not wanted(variant):
            continue
        command = variant.split("-")[0]
        for target in targets:
            for flag, kind in _numeric_options(command):
                base = list(_BASE[variant])
                if flag in base:  # the swept option replaces the base one
                    i = base.index(flag)
                    del base[i:i + 2]
                for value in _values(kind):
                    yield Case(variant, [command, target, *base, flag, value], flag)
    for command in ("generate", "analyze", "draw"):
        if not wanted(command) and not wanted("params"):
            continue
        for target in targets:
            for flag, kind in _generator_params(target):
                for value in _values(kind):
                    yield Case(f"{command} (params)", [command, target, *_BASE[command], flag,
                                                       value], f"{target} {flag}")
    if wanted("design"):
        from tenseg.cli.design import DESIGN_OPTIONS
        from tenseg.design.families import family_options

        for family in FAMILIES:
            allowed = family_options(family)
            for verify in ([], ["--verify"]):
                for flag, dest, kind, _ in DESIGN_OPTIONS:
                    if dest not in allowed or kind is str:
                        continue
                    for value in _values("int" if kind is int else "float"):
                        yield Case("design", ["design", family, *verify, flag, value],
                                   f"{family} {flag}")
                if "material" in allowed:
                    for value in MATERIALS:
                        yield Case("design", ["design", family, *verify, "--material", value],
                                   f"{family} --material")


# ----------------------------------------------------------------- running one
def _child(case: Case, err_fd: int, memory: float) -> None:  # pragma: no cover - in a fork
    try:
        os.chdir(tempfile.mkdtemp(prefix="tsg-sweep-"))
        limit = int(memory * (1 << 30))
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.dup2(err_fd, 2)
        import warnings

        warnings.resetwarnings()  # Python's defaults: each warning shown once, as a user sees it
        warnings.simplefilter("default", RuntimeWarning)
        from tenseg.cli import main

        code = 0
        try:
            main.main(args=case.argv, prog_name="tenseg", standalone_mode=True)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        except BaseException:  # what a user would see: the traceback, exit 1
            import traceback

            traceback.print_exc()
            code = 1
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    except BaseException:
        os._exit(99)


def _ident_reasons(text: str) -> list[str]:
    found = []
    for line in text.splitlines():
        line = re.sub(r"\S*/\S*", "", line)  # file paths (the temporary folder) are not names
        for word in _IDENT.findall(line):
            # the book's notation (c_s, r_q, l_0, n_r) is not a Python name
            notation = all(len(part) <= 2 for part in word.split("_"))
            if word not in _FIELDS and not notation:
                found.append(word)
    return found


def classify(out: Outcome) -> None:
    text = out.stderr
    if out.rc not in (0, 2):
        out.reasons.append(f"(c) exit {out.rc}")
    if out.rc != 0:
        top = [ln for ln in text.splitlines() if ln.strip() and not ln.startswith(" ")]
        if len(top) > 1:
            out.reasons.append(f"(a) {len(top)} lines")
    for pattern in _PATTERNS:
        if pattern in text:
            out.reasons.append(f"(b) {pattern!r}")
    idents = _ident_reasons(text)
    if idents:
        out.reasons.append(f"(b) names {', '.join(sorted(set(idents)))}")


def run_all(todo: list[Case], jobs: int, timeout: float, memory: float,
            progress: bool) -> list[Outcome]:
    running: dict[int, tuple[Case, int, float, list[bytes]]] = {}
    done: list[Outcome] = []
    queue = list(reversed(todo))
    total = len(todo)
    while queue or running:
        while queue and len(running) < jobs:
            case = queue.pop()
            r, w = os.pipe()
            pid = os.fork()
            if pid == 0:  # pragma: no cover
                os.close(r)
                _child(case, w, memory)
            os.close(w)
            running[pid] = (case, r, time.monotonic(), [])
        fds = {v[1]: pid for pid, v in running.items()}
        ready, _, _ = select.select(list(fds), [], [], 0.05)
        for fd in ready:
            chunk = os.read(fd, 65536)
            if chunk:
                running[fds[fd]][3].append(chunk)
        for pid in list(running):
            case, fd, start, chunks = running[pid]
            finished, status = os.waitpid(pid, os.WNOHANG)
            late = time.monotonic() - start > timeout
            if not finished and late:
                os.kill(pid, signal.SIGKILL)
                finished, status = os.waitpid(pid, 0)
            if not finished:
                continue
            while True:
                chunk = os.read(fd, 65536)
                if not chunk:
                    break
                chunks.append(chunk)
            os.close(fd)
            del running[pid]
            rc = os.waitstatus_to_exitcode(status)
            rc = 124 if late else (128 - rc if rc < 0 else rc)
            out = Outcome(case, rc, b"".join(chunks).decode("utf-8", "backslashreplace"),
                          time.monotonic() - start)
            classify(out)
            done.append(out)
            if progress:
                print(f"\r{len(done)}/{total}", end="", file=sys.stderr, flush=True)
    if progress:
        print(file=sys.stderr)
    return done


# ------------------------------------------------------------------- report
def _key(out: Outcome) -> str:
    lines = [ln for ln in out.stderr.splitlines() if ln.strip()]
    first = next((ln for ln in lines if "Warning" in ln or ln.startswith(("error", "Trace"))),
                 lines[0] if lines else "")
    first = re.sub(r"[-+]?\d[\d.e+-]*", "#", first)  # group messages that differ in numbers
    return f"{out.case.command} {out.case.option}: {' '.join(out.reasons)}: {first[:160]}"


def report(done: list[Outcome]) -> int:
    bad = [o for o in done if o.reasons]
    by_reason = Counter(r.split(" ")[0] for o in bad for r in {r.split(" ")[0] for r in o.reasons})
    by_command = Counter(o.case.command for o in bad)
    print(f"{len(done)} cases, {len(bad)} findings "
          f"({', '.join(f'{k} {v}' for k, v in sorted(by_reason.items())) or 'none'})")
    for command, n in sorted(by_command.items()):
        print(f"  {command}: {n}")
    groups: dict[str, list[Outcome]] = defaultdict(list)
    for o in bad:
        groups[_key(o)].append(o)
    for key, outs in sorted(groups.items()):
        print(f"- [{len(outs)}] {key}")
        print(f"    {outs[0].case.line()}")
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", nargs="*", help="commands: simulate view analyze export "
                    "export-csv export-vtk export-mjcf generate draw params design")
    ap.add_argument("--targets", nargs="*", default=list(TARGETS))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=20.0, help="seconds per case")
    ap.add_argument("--memory", type=float, default=4.0, help="GiB of address space per case")
    ap.add_argument("--json", dest="json_path", help="also write every finding to this file")
    ap.add_argument("--list", action="store_true", help="print the cases and stop")
    args = ap.parse_args(argv)
    import tenseg.cli
    import tenseg.cli.export
    import tenseg.cli.simulate
    import tenseg.cli.view  # noqa: F401

    todo = list(cases(set(args.only) if args.only else None, tuple(args.targets)))
    if args.list:
        for c in todo:
            print(c.line())
        return 0
    done = run_all(todo, args.jobs, args.timeout, args.memory, sys.stderr.isatty())
    status = report(done)
    if args.json_path:
        with open(args.json_path, "w") as f:
            json.dump([{"command": o.case.line(), "rc": o.rc, "reasons": o.reasons,
                        "stderr": o.stderr} for o in done if o.reasons], f, indent=1)
    return status


if __name__ == "__main__":
    sys.exit(main())
