"""Every hostile or extreme input of issue 18's "Why", run as a user runs it.

Each case is a whole ``tenseg`` process: it must end with exit status 2 and one
line ``error: ...`` (the words listed), or exit 0 with a correct result, using
at most 2 GB (its peak resident memory, from ``wait4``) and 20 s of processor
time.  The process also runs under an address-space limit of 4 GiB, so that a
regression fails here instead of taking the machine.  No wall-clock time is
asserted (the machine is shared); the processor time is the process's own.

The library-level checks of the same cases live beside their code
(``tests/dynamics/test_result_npz.py``, ``tests/dynamics/test_integrate_bounds.py``,
``tests/test_export_mjcf.py``, ``tests/test_geometry_pairs.py``, ``tests/test_io.py``);
these are the end-to-end regressions, one per case of the issue.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

from tenseg.errors import FileFormatError

#: The acceptance bounds of issue 18.
MAX_RSS_BYTES = 2 * 10**9
MAX_CPU_S = 20.0
#: Address space allowed to the child: a runaway allocation fails instead of swapping.
ADDRESS_SPACE = 4 << 30
#: Wall-clock kill switch for a hang (not an assertion on time: a hang is a failure).
HANG_S = 120.0

# The child records its own peak resident memory (VmHWM: of its address space since exec;
# ru_maxrss would include the RSS of this test process, inherited through fork) at exit.
_MAIN = """
import atexit, os, sys

def _peak():
    with open("/proc/self/status") as f:
        kb = next(int(ln.split()[1]) for ln in f if ln.startswith("VmHWM:"))
    with open(os.environ["TENSEG_TEST_PEAK"], "w") as out:
        out.write(str(kb * 1024))

atexit.register(_peak)
from tenseg.cli import main
sys.exit(main())
"""


class Outcome:
    def __init__(self, status: int, stdout: str, stderr: str, rss: int, cpu: float) -> None:
        self.status, self.stdout, self.stderr, self.rss, self.cpu = (status, stdout, stderr,
                                                                      rss, cpu)

    @property
    def lines(self) -> list[str]:
        return [ln for ln in self.stderr.splitlines() if ln.strip()]


def tenseg(*args: str, cwd: Path, env: dict[str, str] | None = None,
           address_space: int = ADDRESS_SPACE) -> Outcome:
    """Run ``tenseg ARGS`` in ``cwd``; its exit status, output, peak RSS and CPU seconds."""
    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_AS, (address_space, address_space))

    # the default limits, whatever the caller's environment says
    full = {k: v for k, v in os.environ.items() if not k.startswith("TENSEG_MAX_")}
    full.update({"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
                 "PYTHONWARNINGS": "default", "TENSEG_TEST_PEAK": str(cwd / ".peak"),
                 **(env or {})})
    out, err = cwd / ".stdout", cwd / ".stderr"
    with open(out, "wb") as fo, open(err, "wb") as fe:
        proc = subprocess.Popen([sys.executable, "-c", _MAIN, *args], cwd=cwd, env=full,
                                stdout=fo, stderr=fe, stdin=subprocess.DEVNULL,
                                preexec_fn=limit)
        deadline = time.monotonic() + HANG_S
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.monotonic() > deadline:
                proc.kill()
                os.wait4(proc.pid, 0)
                pytest.fail(f"tenseg {' '.join(args)} hung for {HANG_S:g} s")
            time.sleep(0.02)
    proc.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen
    peak = cwd / ".peak"
    rss = int(peak.read_text()) if peak.exists() else -1
    peak.unlink(missing_ok=True)
    return Outcome(proc.returncode, out.read_text(errors="replace"),
                   err.read_text(errors="replace"), rss, usage.ru_utime + usage.ru_stime)


def bounded(res: Outcome) -> None:
    assert 0 < res.rss <= MAX_RSS_BYTES, f"peak memory {res.rss / 1e9:.2f} GB"
    assert res.cpu <= MAX_CPU_S, f"{res.cpu:.1f} s of processor time"
    assert "Traceback" not in res.stderr and "Warning" not in res.stderr, res.stderr


def refused(res: Outcome, *words: str) -> str:
    """Exit 2 with one line ``error: ...`` holding ``words``; within the bounds."""
    bounded(res)
    assert res.status == 2, (res.status, res.stderr)
    assert len(res.lines) == 1 and res.lines[0].startswith("error: "), res.stderr
    line = res.lines[0]
    for w in words:
        assert w in line, (w, line)
    assert "np.float64" not in line and "x0[" not in line and "model." not in line, line
    return line


def _structure_file(path: Path, nodes: list[list[float]], bars: list[list[int]],
                    strings: list[list[int]]) -> Path:
    path.write_text(json.dumps({"format": "tenseg/1", "dim": 3, "nodes": nodes, "bars": bars,
                                "strings": strings}))
    return path


# --------------------------------------------------------------------------- memory
@pytest.mark.parametrize("q", ["100000", "20000", "10000"])
def test_michell_orders_are_refused_from_their_estimate(q, tmp_path):
    # a dense (q+1)^2 index (74.5 GiB at q = 10^5) and a traceback; q = 20000 took the
    # machine, q = 10000 ran over 25 s
    line = refused(tenseg("design", "michell", "--rho", "0.25", "--q", q, cwd=tmp_path),
                   f"Michell truss of order q = {q}", "(estimated)", "lower --q",
                   "TENSEG_MAX_MEMORY=")
    assert "members would take about" in line


def test_a_tower_of_1e8_stages_is_refused_before_it_is_built(tmp_path):
    refused(tenseg("analyze", "tower", "--n", "100000000", cwd=tmp_path),
            "prism-tower --n 100000000 (to analyse)", "900,000,003 members",
            "lower --n or --p", "TENSEG_MAX_MEMORY=")


def test_a_column_of_1e6_units(tmp_path):
    refused(tenseg("generate", "column", "--n", "1000000", "-o", "c.json", cwd=tmp_path),
            "column --n 1000000 (to build and write)", "lower --n or --p")
    # with the estimate lifted, the operating system's memory limit (the Why case: a
    # traceback from io/text.py) is one line too, and no file is left behind
    res = tenseg("generate", "column", "--n", "1000000", "-o", "c.json", cwd=tmp_path,
                 env={"TENSEG_MAX_MEMORY": "unlimited"}, address_space=1_500_000_000)
    if res.status == 0:  # a machine with the memory: the file is whole
        bounded(res)
        assert json.loads((tmp_path / "c.json").read_text())["format"] == "tenseg/1"
    else:
        refused(res, "MemoryError")
        assert sorted(p.name for p in tmp_path.iterdir() if not p.name.startswith(".")) == []


@pytest.mark.parametrize("n", [10_000, pytest.param(100_000, marks=pytest.mark.slow)])
def test_nodes_at_one_point(n, tmp_path):
    # N/2 nodes at each of two points, a bar between each pair: the coincident-node warning
    # enumerated all N^2/2 pairs (10^4: 2.8 GB; 10^5: 17 GB, then std::bad_alloc)
    h = n // 2
    pairs = _structure_file(tmp_path / "pairs.json", [[0.0, 0.0, 0.0]] * h
                            + [[1.0, 0.0, 0.0]] * h, [[i, h + i] for i in range(h)], [])
    # answered since issue 21 (the local count: no dense basis), within the bounds: every
    # bar its own member, s = 0, 6 h - h mechanisms, no stable equilibrium
    res = tenseg("analyze", pairs.name, "--json", cwd=tmp_path)
    bounded(res)
    assert res.status == 0, res.stderr
    out = json.loads(res.stdout)
    assert (out["self_stress_count"], out["mechanism_count"], out["stable"]) == (0, 5 * h, False)
    # N nodes at one point, each a string to one hub: a dense normal matrix at the hub
    star = _structure_file(tmp_path / "star.json", [[0.0, 0.0, 0.0]] * n + [[1.0, 0.0, 0.0]],
                           [], [[i, n] for i in range(n)])
    refused(tenseg("analyze", star.name, cwd=tmp_path), "sparse factorisation",
            "fewer members at each node", "TENSEG_MAX_MEMORY=")
    res = tenseg("draw", pairs.name, "-o", "pairs.png", cwd=tmp_path)
    bounded(res)
    assert res.status == 0 and (tmp_path / "pairs.png").stat().st_size > 0, res.stderr


def test_design_prism_p_1e6(tmp_path):
    # 55 s before
    refused(tenseg("design", "prism", "--p", "1000000", cwd=tmp_path),
            "design prism --p 1000000 (to build, solve and size)", "lower --p")


@pytest.mark.slow  # 8 s: the JSON holds the curve's 999,999 points
def test_design_plate_rings_1e6_is_a_closed_form(tmp_path):
    res = tenseg("design", "plate", "--rings", "1000000", "--json", cwd=tmp_path)
    bounded(res)
    assert res.status == 0, res.stderr
    out = json.loads(res.stdout, parse_constant=lambda c: pytest.fail(f"non-strict {c}"))
    from tenseg.design.plate import hexagonal_plate_mass_ratio

    p = out["parameters"]
    assert p["rings"] == out["n"] == 1_000_000 and out["structure"] is None
    assert out["mass_ratio"] == pytest.approx(
        float(hexagonal_plate_mass_ratio(1_000_000, p["area_ratio"], p["eps"]).total),
        rel=1e-12)
    assert len(out["curve"]) == 999_999 and out["optimal_n"] == 4


def test_design_plate_rings_100_verify(tmp_path):
    refused(tenseg("design", "plate", "--rings", "100", "--verify", cwd=tmp_path),
            "design plate --rings 100 (to build, solve and size)", "504,917 members",
            "lower --rings")


def test_view_of_many_modes_is_estimated_first(tmp_path):
    refused(tenseg("view", "tower", "--n", "400", "--modes", "50", "-o", "v.html", cwd=tmp_path),
            "view --modes 50 of 3,603 members", "give fewer --modes")
    assert not (tmp_path / "v.html").exists()


# --------------------------------------------------------------------------- .npz files
@pytest.fixture
def good_run(tmp_path):
    sys.path.insert(0, str(Path(__file__).parent / "dynamics"))
    try:
        from test_result_npz import _run
    finally:
        sys.path.pop(0)
    return _run().save(tmp_path / "run.npz")


def _members(path: Path) -> dict[str, bytes]:
    with zipfile.ZipFile(path) as zf:
        return {i.filename: zf.read(i) for i in zf.infolist()}


def _write(path: Path, members: dict[str, bytes],
           compression: int = zipfile.ZIP_STORED) -> Path:
    with zipfile.ZipFile(path, "w", compression) as zf:
        for name, data in members.items():
            zf.writestr(name, data)
    return path


def _header(shape: tuple[int, ...], descr: str = "<f8") -> bytes:
    import io

    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(buf, {"descr": descr, "fortran_order": False,
                                               "shape": shape})
    return buf.getvalue()


def _npy(a: object) -> bytes:
    import io

    buf = io.BytesIO()
    np.save(buf, np.asarray(a), allow_pickle=False)
    return buf.getvalue()


def _damaged(good: Path, tmp: Path, case: str) -> Path:
    blob = good.read_bytes()
    members = _members(good)
    bad = tmp / f"{case}.npz"
    if case == "truncated":
        bad.write_bytes(blob[: len(blob) // 2])
    elif case == "empty":
        bad.write_bytes(b"")
    elif case == "bad-crc":
        # a flipped data byte of the times member
        with zipfile.ZipFile(good) as zf:
            info = zf.getinfo("times.npy")
        at = (info.header_offset + 30 + len(info.filename.encode()) + len(info.extra)
              + info.file_size - 3)
        bad.write_bytes(blob[:at] + bytes([blob[at] ^ 0x55]) + blob[at + 1:])
    elif case == "renamed-member":
        # the local header's name differs from the directory's
        at = blob.find(b"times.npy")
        bad.write_bytes(blob[:at] + b"tim3s.npy" + blob[at + 9:])
    elif case == "flipped-header":
        t = bytearray(members["times.npy"])
        t[8] = ord("(")
        members["times.npy"] = bytes(t)
        _write(bad, members)
    elif case == "trillion-floats":
        members["times.npy"] = _header((10**12,)) + bytes(24)
        _write(bad, members)
    elif case == "scalar-as-array":
        members["steps.npy"] = _npy([1, 2, 3])
        _write(bad, members)
    elif case == "nan-version":
        members["version.npy"] = _npy(float("nan"))
        _write(bad, members)
    elif case == "text-version":
        members["version.npy"] = _npy("one")
        _write(bad, members)
    elif case == "text-times":
        members["times.npy"] = _npy(["a", "b", "c"])
        _write(bad, members)
    elif case == "nan-energy":
        e = np.load(good)["energy"].copy()
        e[1, 0] = np.nan
        members["energy.npy"] = _npy(e)
        _write(bad, members)
    elif case == "bomb":
        # 800 MB of zeros in a few MB (the Why case: refused only after 0.85 GB): times
        # claims 10^8 states beside states of 3, refused from the headers alone
        with zipfile.ZipFile(bad, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
            for name, data in members.items():
                if name != "times.npy":
                    zf.writestr(name, data)
            with zf.open("times.npy", "w", force_zip64=True) as f:
                f.write(_header((10**8,)))
                chunk = bytes(1 << 22)
                for _ in range(8 * 10**8 >> 22):
                    f.write(chunk)
                f.write(bytes(8 * 10**8 - (8 * 10**8 >> 22 << 22)))
    else:  # pragma: no cover
        raise AssertionError(case)
    return bad


NPZ_CASES = {
    "truncated": "zip directory is cut short or damaged",
    "empty": "the file is empty",
    "bad-crc": "damaged member",
    "renamed-member": "times",
    "flipped-header": "not a valid .npy header",
    "trillion-floats": "implies 8000000000000 bytes",
    "scalar-as-array": "'steps'",
    "nan-version": "'version'",
    "text-version": "'version'",
    "text-times": "'times'",
    "nan-energy": "value[1, 0] is nan",
    "bomb": "expected 2 dimensions with 100000000 saved states first",
}


@pytest.mark.parametrize("case", list(NPZ_CASES))
def test_damaged_runs_in_the_view(case, good_run, tmp_path):
    pytest.importorskip("plotly", reason="tenseg view needs plotly (pip install tenseg[view])")
    bad = _damaged(good_run, tmp_path, case)
    refused(tenseg("view", "prism", "--simulation", bad.name, "-o", "v.html", cwd=tmp_path),
            f"error: {bad.name}", NPZ_CASES[case])
    assert not (tmp_path / "v.html").exists()


@pytest.mark.parametrize("case", list(NPZ_CASES))
def test_damaged_runs_in_load_simulation(case, good_run, tmp_path):
    from tenseg.dynamics import load_simulation

    bad = _damaged(good_run, tmp_path, case)
    with pytest.raises(FileFormatError) as info:
        load_simulation(bad)
    assert type(info.value) is FileFormatError and str(bad) in str(info.value)
    assert NPZ_CASES[case] in str(info.value)


# --------------------------------------------------------------------------- simulation
@pytest.mark.parametrize(("args", "words"), [
    (["--adaptive", "--dt", "1e-9", "--t", "1"], ["--adaptive --dt 1e-09", "--max-steps"]),
    (["--adaptive", "--t", "1e300"], ["1e+300 s needs more than", "--max-steps"]),
    # stiff: RK4 refuses at step 1 and points to --adaptive, which ran over 60 s (or failed
    # after 22 s and 17,696 steps at t = 1.3e-19 s)
    (["--t", "1", "--stiffness", "1e30"], ["--adaptive"]),
    (["--adaptive", "--t", "1", "--stiffness", "1e30"], ["too stiff for this span"]),
    (["--t", "0.005", "--perturb", "1e308"], ["--perturb 1e+308 is out of range"]),
])
def test_unbounded_simulations(args, words, tmp_path):
    refused(tenseg("simulate", "prism", *args, cwd=tmp_path), *words)


# --------------------------------------------------------------------------- clean errors
def test_design_with_an_overflowing_material(tmp_path):
    refused(tenseg("design", "clothesline", "--material", "x:1e308,1e308,1e-308", "--verify",
                   cwd=tmp_path), "--material 'x': density must lie within 1e-50..1e+50")


def test_export_of_a_huge_dbar(tmp_path):
    refused(tenseg("export", "dbar", "--length", "1e300", "-o", "d.xml", cwd=tmp_path),
            "dbar --length 1e+300 is beyond 1e50")
    assert not (tmp_path / "d.xml").exists()


def test_a_key_with_a_lone_surrogate(tmp_path):
    from tenseg.io import load

    path = tmp_path / "s.json"
    path.write_text('{"format": "tenseg/1", "dim": 3, "nodes": [[0,0,0],[1,0,0]], '
                    '"bars": [[0,1]], "strings": [], "\\ud800": 1}')
    line = refused(tenseg("analyze", "s.json", cwd=tmp_path), "s.json")
    assert line.isprintable() and "\\ud800" in line
    with pytest.raises(FileFormatError) as info:
        load(path)
    str(info.value).encode("utf-8")  # print(e) works on a strict UTF-8 stream


def test_a_format_of_4301_digits(tmp_path):
    path = tmp_path / "f.json"
    path.write_text(json.dumps({"format": "tenseg/" + "9" * 4301, "dim": 3,
                                "nodes": [[0, 0, 0], [1, 0, 0]], "bars": [[0, 1]],
                                "strings": []}))
    line = refused(tenseg("analyze", "f.json", cwd=tmp_path), "format", "tenseg/1")
    assert len(line) < 400


# --------------------------------------------------------------------------- exports
@pytest.mark.parametrize(("args", "words"), [
    (["--stiffness", "1e308", "--rod-mass", "1"], ["--stiffness 1e+308 is beyond 1e50"]),
    (["--stiffness", "1e200", "--rod-mass", "1e-200"], ["--stiffness 1e+200 is beyond 1e50"]),
    # within the range of magnitudes: the time step (was timestep="0.0") and the inertias
    # (were written as zeros) are checked against what MuJoCo accepts
    (["--stiffness", "1e40", "--rod-mass", "1"], ["below 1e-15 s", "--stiffness", "--rod-mass"]),
    (["--stiffness", "1e45", "--rod-mass", "1e-45"], ["inertia", "below 1e-12", "--rod-mass"]),
])
def test_exports_that_would_not_run(args, words, tmp_path):
    refused(tenseg("export", "prism", *args, "-o", "p.xml", cwd=tmp_path), *words)
    assert not (tmp_path / "p.xml").exists()
