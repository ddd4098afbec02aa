"""Costs of this project's bounds work, each against its baseline in the same run.

* strict JSON of a design curve of 10^6 points (``tenseg design plate --rings
  1000000 --json``): the one-pass path for rows of plain numbers against the
  per-entry conversion (the fast path switched off);
* the view of 50 modes of a 20-stage tower: the page with at most 480 mode frames
  (``MAX_MODE_FRAMES``) against the 32 frames a mode it had before.

Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/bench_bounds.py``.
"""

from __future__ import annotations

import os
import tempfile

from _timing import timed


def main() -> None:
    import tenseg.results as results
    import tenseg.view.interactive as interactive
    from tenseg.design.families import design
    from tenseg.topologies import prism_tower
    from tenseg.view import write_view

    res = design("plate", rings=1_000_000)
    fast, _ = timed(lambda: res.to_dict(), repeat=3)
    plain = results._plain
    results._plain = lambda x: False  # every entry through _convert, as before
    try:
        slow, _ = timed(lambda: res.to_dict(), repeat=3)
    finally:
        results._plain = plain
    print(f"strict JSON of a 999,999-point curve: {fast:.2f} s one pass, {slow:.2f} s per entry "
          f"({slow / fast:.1f}x)")

    s = prism_tower(n=20)
    path = os.path.join(tempfile.mkdtemp(), "v.html")
    capped, _ = timed(lambda: write_view(s, path, modes=50), repeat=2)
    limit = interactive.MAX_MODE_FRAMES
    interactive.MAX_MODE_FRAMES = 10**9  # 32 frames a mode
    try:
        full, _ = timed(lambda: write_view(s, path, modes=50), repeat=2)
    finally:
        interactive.MAX_MODE_FRAMES = limit
    print(f"view of 50 modes, 20-stage tower: {capped:.2f} s with at most 480 frames, "
          f"{full:.2f} s with 32 a mode ({full / capped:.1f}x)")


if __name__ == "__main__":
    main()
