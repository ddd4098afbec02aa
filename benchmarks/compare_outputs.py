"""Record the command line's JSON outputs, and compare two records byte for byte.

The safety net of a refactoring that must not change a number (issue 19): record
at the commit before it, record again after, compare on the same machine::

    .venv/bin/python benchmarks/compare_outputs.py record build/outputs-before
    ... change the code ...
    .venv/bin/python benchmarks/compare_outputs.py record build/outputs-after
    .venv/bin/python benchmarks/compare_outputs.py compare build/outputs-before build/outputs-after

A record holds, as one file each, ``tenseg generate NAME`` and ``tenseg analyze
NAME --json`` of every built-in generator with its defaults, ``tenseg design
FAMILY --json`` of every design family (with and without ``--verify``) and
``tenseg simulate NAME --t 0.002 --json`` of every class-1 built-in.  Timings
(``wall_s``, ``steps_per_s``, ``simulated_per_wall_s``,
``simulated_s_per_wall_s``) are replaced by ``null``; everything else is kept as
printed.  ``compare`` exits 1 when a file differs, naming it and the first key
path that differs.  The commands run in one process with one BLAS thread, so that
two records of the same code on the same machine agree exactly.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

#: Keys whose values are timings of the run, not results.
TIMING_KEYS = frozenset({"wall_s", "steps_per_s", "simulated_per_wall_s",
                         "simulated_s_per_wall_s"})

#: Extra arguments a design family needs on the command line.
DESIGN_ARGS = {"michell": ["--rho", "0.25", "--q", "4"]}


def _commands() -> list[tuple[str, list[str]]]:
    from tenseg.design.families import FAMILIES
    from tenseg.topologies.registry import GENERATORS

    out: list[tuple[str, list[str]]] = []
    for name in sorted(GENERATORS):
        out.append((f"generate-{name}", ["generate", name]))
        out.append((f"analyze-{name}", ["analyze", name, "--json"]))
    for family in sorted(FAMILIES):
        extra = DESIGN_ARGS.get(family, [])
        out.append((f"design-{family}", ["design", family, *extra, "--json"]))
        out.append((f"design-{family}-verify", ["design", family, *extra, "--verify",
                                                "--json"]))
    for name in sorted(GENERATORS):
        out.append((f"simulate-{name}", ["simulate", name, "--t", "0.002", "--json"]))
    return out


def _strip(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: (None if k in TIMING_KEYS else _strip(v)) for k, v in value.items()}
    if isinstance(value, list):
        return [_strip(v) for v in value]
    return value


def record(folder: Path) -> int:
    from click.testing import CliRunner

    from tenseg.cli import main

    folder.mkdir(parents=True, exist_ok=True)
    runner = CliRunner()
    written = 0
    for label, argv in _commands():
        res = runner.invoke(main, argv)
        if res.exit_code != 0:
            # a class-2 structure that simulate refuses, say: the refusal is recorded too
            text = f"exit {res.exit_code}\n{res.stderr if res.stderr_bytes else res.output}"
        else:
            text = json.dumps(_strip(json.loads(res.stdout)), indent=1, sort_keys=True,
                              allow_nan=False) + "\n"
        (folder / f"{label}.json").write_text(text, encoding="utf-8")
        written += 1
    print(f"recorded {written} outputs in {folder}")
    return 0


def _first_difference(a: Any, b: Any, path: str = "") -> str:
    if type(a) is not type(b):
        return f"{path or '/'}: {type(a).__name__} != {type(b).__name__}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{path}/{k}: only in {'the second' if k not in a else 'the first'}"
            if a[k] != b[k]:
                return _first_difference(a[k], b[k], f"{path}/{k}")
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{path or '/'}: {len(a)} items != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            if x != y:
                return _first_difference(x, y, f"{path}[{i}]")
    return f"{path or '/'}: {a!r} != {b!r}"


def compare(first: Path, second: Path) -> int:
    for folder in (first, second):
        if not folder.is_dir() or not any(folder.glob("*.json")):
            print(f"error: {folder} holds no record (make one with: record {folder})",
                  file=sys.stderr)
            return 2
    names = sorted({p.name for p in first.glob("*.json")} | {p.name for p in second.glob("*.json")})
    differ = 0
    for name in names:
        a, b = first / name, second / name
        if not a.exists() or not b.exists():
            print(f"{name}: only in {second if not a.exists() else first}")
            differ += 1
            continue
        ta, tb = a.read_text(encoding="utf-8"), b.read_text(encoding="utf-8")
        if ta == tb:
            continue
        differ += 1
        try:
            where = _first_difference(json.loads(ta), json.loads(tb))
        except json.JSONDecodeError:
            where = "the text differs"
        print(f"{name}: {where}")
    print(f"{len(names) - differ} of {len(names)} outputs identical")
    return 1 if differ else 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("record").add_argument("folder", type=Path)
    cmp = sub.add_parser("compare")
    cmp.add_argument("first", type=Path)
    cmp.add_argument("second", type=Path)
    args = parser.parse_args(argv)
    if args.command == "record":
        return record(args.folder)
    return compare(args.first, args.second)


if __name__ == "__main__":
    sys.exit(main())
