"""Run the fuzz harness: ``make fuzz`` is ``run.py --cases 100000``.

Usage::

    .venv/bin/python tests/fuzzing/run.py --cases 100000 [--seed S] [--jobs J]
        [--out summary.json] [--failures build/fuzz-failures] [--case-timeout 20]
    .venv/bin/python tests/fuzzing/run.py --replay build/fuzz-failures/.../X.case.json

Prints the summary table by outcome (ok, TensegError by class, other exceptions,
timeouts, non-strict JSON, command-line misbehaviour, crashes) and by generator; saves
every failing input (up to 25 per outcome) with a note for ``--replay``; exits 1 if any
case failed or ran past the time bound.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the tests folder: `fuzzing`

from fuzzing.runner import replay, run


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=1000, help="number of cases")
    parser.add_argument("--seed", type=int, default=1, help="run seed (cases are reproducible)")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes")
    parser.add_argument("--out", type=Path, help="write the summary as JSON here")
    parser.add_argument("--failures", type=Path, default=Path("build/fuzz-failures"),
                        help="folder for the failing inputs")
    parser.add_argument("--case-timeout", type=float, default=20.0,
                        help="time bound of one case, seconds")
    parser.add_argument("--subprocesses", type=int, default=None,
                        help="cases run as real `tenseg analyze` processes "
                             "(default: one in two thousand, at least 2)")
    parser.add_argument("--generators", default=None,
                        help="comma-separated generators to run (default: all of them)")
    parser.add_argument("--replay", type=Path, help="run one saved case again")
    args = parser.parse_args(argv)
    if args.replay is not None:
        outcome = replay(args.replay, args.case_timeout)
        note = json.loads(args.replay.read_text())
        if note.get("command"):
            print(note["command"])
        print(f"{outcome.key} in {outcome.elapsed:.3f} s")
        if outcome.detail:
            print(outcome.detail)
        return 1 if outcome.failed else 0
    if args.cases < 1:
        parser.error("--cases must be at least 1")
    summary = run(args.cases, seed=args.seed, jobs=args.jobs, case_timeout=args.case_timeout,
                  subprocesses=args.subprocesses, failures_dir=args.failures,
                  generators=args.generators.split(",") if args.generators else None)
    print(summary.table())
    if summary.saved:
        print(f"failing inputs saved under {args.failures}/ "
              f"(replay one with --replay NOTE.case.json)")
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(summary.to_dict(), indent=1, ensure_ascii=True) + "\n")
    return 1 if summary.failures or summary.over_limit else 0


if __name__ == "__main__":
    sys.exit(main())
