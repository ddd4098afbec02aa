"""Measure one call's peak memory beside tenseg's estimate of it (run as a script).

``python tests/memory_probe.py '{"cli": [...], "warm": [...]}'`` or
``'{"python": "prism_tower(n=20000)", "warm": "prism_tower(n=10)"}'`` runs the
warm-up first (imports and caches), then resets the process's peak resident
memory (``/proc/self/clear_refs``), runs the call under
:func:`tenseg.resources.recorded_estimates` with no memory limit, and prints
one JSON line: the largest estimate checked, what it was of, the resident
memory before the call and the peak above it.  Used by ``tests/test_resources.py``.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import sys


def _status(key: str) -> int:
    with open("/proc/self/status") as f:
        return 1024 * int(next(ln.split()[1] for ln in f if ln.startswith(key)))


def _run(spec: dict, which: str) -> None:
    if "cli" in spec:
        from tenseg.cli import main

        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
            try:
                main(spec[which], standalone_mode=False)
            except SystemExit as exc:  # pragma: no cover - a failed command is reported below
                if exc.code not in (0, None):
                    raise RuntimeError(f"tenseg {' '.join(spec[which])}: exit {exc.code}") \
                        from None
    else:
        namespace: dict = {}
        exec(spec.get("setup", ""), namespace)  # the test's own code
        eval(spec[which], namespace)


def main() -> None:
    spec = json.loads(sys.argv[1])
    os.environ["TENSEG_MAX_MEMORY"] = "unlimited"
    from tenseg.resources import recorded_estimates

    if spec.get("warm"):
        _run(spec, "warm")
    key = "cli" if "cli" in spec else "python"
    before = _status("VmRSS:")
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")  # the peak (VmHWM) starts again from the current resident memory
    with recorded_estimates() as seen:
        _run(spec, key)
    peak = _status("VmHWM:")
    top = max(seen, key=lambda e: e.bytes) if seen else None
    print(json.dumps({"estimate": top.bytes if top else None, "what": top.what if top else "",
                      "before": before, "delta": peak - before}))


if __name__ == "__main__":
    main()
