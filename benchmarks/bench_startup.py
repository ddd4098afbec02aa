"""Benchmark of the command line's start-up: wall time of whole ``tenseg`` processes.

Each command is run as a fresh process (its output to the null device), the
commands taking turns so that a burst of load on the machine falls on all of
them alike; ``python -c pass`` (the same interpreter) is the baseline of the
same run.  Every command is run under each BLAS setting asked for
(``OPENBLAS_NUM_THREADS=1`` and the default, unset).  Printed: the median,
the minimum and the median less the baseline's median, in seconds.

The bytecode is cached as after ``pip install`` (``--bytecode cached``, the
default): the processes write and read their ``.pyc`` files under a temporary
``PYTHONPYCACHEPREFIX``, and ``PYTHONDONTWRITEBYTECODE`` is dropped.  A
checkout run with ``PYTHONDONTWRITEBYTECODE=1`` compiles tenseg's sources at
every start (about 0.2 s of ``tenseg analyze``): ``--bytecode none`` measures
that.

Usage: ``.venv/bin/python benchmarks/bench_startup.py [--repeat 15] [--threads 1 default]
[--bytecode cached|none]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: label -> argument list; ``tenseg`` is the console script next to this interpreter
COMMANDS: dict[str, list[str]] = {
    "python -c pass": [sys.executable, "-c", "pass"],
    "python -c 'import tenseg.cli'": [sys.executable, "-c", "import tenseg.cli"],
    "tenseg --version": ["tenseg", "--version"],
    "tenseg --help": ["tenseg", "--help"],
    "tenseg analyze prism": ["tenseg", "analyze", "prism"],
    "tenseg analyze prism --json": ["tenseg", "analyze", "prism", "--json"],
    "tenseg generate prism": ["tenseg", "generate", "prism"],
    "tenseg design tbar": ["tenseg", "design", "tbar"],
    # what `analyze` cannot do without: the libraries it imports, and nothing of tenseg
    "analyze's libraries alone": [
        sys.executable, "-c", "import scipy.sparse, scipy.sparse.linalg, scipy.linalg, "
        "scipy.sparse.csgraph, rich.console, rich.table, click"],
}


def _script(name: str) -> str:
    path = Path(sys.executable).parent / name
    return str(path) if path.exists() else name


def run_once(argv: list[str], env: dict[str, str]) -> float:
    """Wall time of one process, from the start to its exit (it must succeed)."""
    argv = [_script(argv[0]), *argv[1:]] if argv[0] == "tenseg" else argv
    t = time.perf_counter()
    subprocess.run(argv, env=env, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
    return time.perf_counter() - t


def measure(repeat: int, threads: str, pycache: str | None) -> dict[str, list[float]]:
    """``repeat`` wall times of every command, the commands taking turns.

    ``pycache``: the folder for the bytecode (``PYTHONPYCACHEPREFIX``), or None
    to write none (``PYTHONDONTWRITEBYTECODE=1``).
    """
    env = dict(os.environ)
    env.pop("OPENBLAS_NUM_THREADS", None)
    if pycache is None:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
    else:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = pycache
    if threads != "default":
        env["OPENBLAS_NUM_THREADS"] = threads
    times: dict[str, list[float]] = {label: [] for label in COMMANDS}
    for _ in range(2):  # write the .pyc files, warm the file cache
        for argv in COMMANDS.values():
            run_once(argv, env)
    for _ in range(repeat):
        for label, argv in COMMANDS.items():
            times[label].append(run_once(argv, env))
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15, help="runs of each command")
    parser.add_argument("--threads", nargs="+", default=["1", "default"],
                        help="OPENBLAS_NUM_THREADS values (default: unset)")
    parser.add_argument("--bytecode", choices=["cached", "none"], default="cached",
                        help="cached .pyc files (as installed) or none (compile at each start)")
    args = parser.parse_args()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{os.cpu_count()} cores, load average {load:.2f}, Python "
          f"{sys.version.split()[0]}, {args.repeat} runs each, bytecode {args.bytecode}")
    with tempfile.TemporaryDirectory(prefix="tenseg-pycache-") as pycache:
        for threads in args.threads:
            times = measure(args.repeat, threads,
                            pycache if args.bytecode == "cached" else None)
            _print_table(threads, times)


def _print_table(threads: str, times: dict[str, list[float]]) -> None:
    """One markdown table: median, minimum and median less the baseline's, in seconds."""
    base = statistics.median(times["python -c pass"])
    print(f"\nOPENBLAS_NUM_THREADS={threads}")
    print("| command | median (s) | min (s) | median - baseline (s) |")
    print("|---|---|---|---|")
    for label, ts in times.items():
        med = statistics.median(ts)
        print(f"| `{label}` | {med:.3f} | {min(ts):.3f} | {med - base:.3f} |")


if __name__ == "__main__":
    main()
