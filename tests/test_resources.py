"""Memory bounded before it is spent (tenseg.resources; issue 18, deliverable 1).

The quick tests check the limits, their parsing and their messages.  The slow
ones check the estimates themselves: for every capped parameter (each
generator's size parameters, each command's work per member, each design
family, the dense blocks of the statics, the animation frames of the view, the
complexity curves and the ``.npz`` reader) the largest estimate checked on the
way is within a factor of two of the peak resident memory measured at three
sizes (``tests/memory_probe.py``: a fresh process, warmed up on a small case,
its peak reset before the call).
"""

from __future__ import annotations

import inspect
import io
import json
import math
import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from click.testing import CliRunner

import tenseg
from tenseg import resources
from tenseg.errors import ResourceLimitError, StructureError
from tenseg.resources import (
    check_lp_members,
    check_memory,
    format_bytes,
    memory_limit,
    normal_matrix_bytes,
    parse_size,
    recorded_estimates,
    spending,
)

PROBE = Path(__file__).with_name("memory_probe.py")


# --------------------------------------------------------------------------- the limits
@pytest.mark.parametrize(("text", "value"), [
    ("4G", 4 << 30), ("512M", 512 << 20), ("2.5GiB", 2.5 * (1 << 30)), ("3e9", 3e9),
    ("100", 100), ("64k", 64 << 10), ("1T", 1 << 40), (" 8 gb ", 8 << 30),
    ("unlimited", math.inf), ("none", math.inf),
])
def test_parse_size(text, value):
    assert parse_size(text) == value


@pytest.mark.parametrize("text", ["", "lots", "-1G", "0", "0.5", "1e400", "4X", "nan", "G"])
def test_parse_size_refuses_what_is_not_a_size(text):
    with pytest.raises(StructureError, match=r"TENSEG_MAX_MEMORY=.* is not a memory size; "
                                             "write it like 4G"):
        parse_size(text)


def test_memory_limit_follows_the_environment(monkeypatch):
    monkeypatch.delenv("TENSEG_MAX_MEMORY", raising=False)
    assert memory_limit() == resources.DEFAULT_MEMORY_LIMIT == 1 << 30
    monkeypatch.setenv("TENSEG_MAX_MEMORY", "2G")
    assert memory_limit() == 2 << 30
    monkeypatch.setenv("TENSEG_MAX_MEMORY", "  ")
    assert memory_limit() == 1 << 30


def test_format_bytes():
    assert [format_bytes(x) for x in (12, 12 << 10, 300 << 20, 1.5 * (1 << 30), 3 << 40,
                                      math.inf)] == [
        "12 bytes", "12 KiB", "300 MiB", "1.5 GiB", "3 TiB", "unlimited"]


def test_check_memory_message(monkeypatch):
    monkeypatch.setenv("TENSEG_MAX_MEMORY", "1G")
    check_memory(1 << 30, "a thing", "give less")  # at the limit: admitted
    with pytest.raises(ResourceLimitError) as info:
        check_memory(3 << 30, "a tower of 10^7 stages", "lower --n")
    e = info.value
    assert str(e) == ("a tower of 10^7 stages would take about 3 GiB of memory (estimated), "
                      "more than the limit of 1 GiB; lower --n, or raise the limit with "
                      "TENSEG_MAX_MEMORY=4G")
    assert isinstance(e, MemoryError) and isinstance(e, tenseg.TensegError)
    assert (e.estimate, e.limit) == (3 << 30, 1 << 30)
    for huge, shown in ((1e30, "about 1e+30 bytes"), (math.inf, "more than 1e308 bytes")):
        with pytest.raises(ResourceLimitError, match=r"would take " + re.escape(shown) + ".*"
                           "TENSEG_MAX_MEMORY=unlimited"):
            check_memory(huge, "x", "y")


def test_lp_member_limit(monkeypatch):
    import tenseg.resources as resources

    monkeypatch.delenv("TENSEG_MAX_LP_MEMBERS", raising=False)
    monkeypatch.setattr(resources, "_interior_point", lambda: True)  # Clarabel: ~linear
    check_lp_members(200_000, "the prestress", "give a smaller n")
    with pytest.raises(ResourceLimitError, match=r"limit of 200,000 \(about linear time"):
        check_lp_members(200_001, "the prestress", "give a smaller n")
    monkeypatch.setattr(resources, "_interior_point", lambda: False)  # HiGHS alone
    check_lp_members(10_000, "the prestress", "give a smaller n")
    with pytest.raises(ResourceLimitError, match=r"linear program over 10,001 members, more "
                       r"than the limit of 10,000 .*TENSEG_MAX_LP_MEMBERS=10001"):
        check_lp_members(10_001, "the prestress", "give a smaller n")
    monkeypatch.setenv("TENSEG_MAX_LP_MEMBERS", "20000")
    check_lp_members(20_000, "the prestress", "give a smaller n")
    monkeypatch.setenv("TENSEG_MAX_LP_MEMBERS", "many")
    with pytest.raises(StructureError, match="TENSEG_MAX_LP_MEMBERS='many' is not a number"):
        check_lp_members(1, "the prestress", "give a smaller n")


def test_recorded_estimates_and_spending():
    from tenseg.topologies import prism_tower, regular_prism

    with recorded_estimates() as seen:
        prism_tower(n=10)
    assert seen and seen[0].bytes == 200 * 93 and "prism_tower(n=10, p=3)" in seen[0].what
    # a generator inside a costlier work is estimated at that work's cost per member
    with recorded_estimates() as seen, spending(5000.0, "to do much"):
        regular_prism(p=4)
    assert seen[0].bytes == 5000.0 * 16 and "(to do much)" in seen[0].what
    with recorded_estimates() as seen, spending(lambda a: 1000.0 * a["p"], "per p"):
        regular_prism(p=4)
    assert seen[0].bytes == 4000.0 * 16
    # never below the generator's own cost of building
    with recorded_estimates() as seen, spending(1.0, "cheap"):
        regular_prism(p=4)
    assert seen[0].bytes == 300.0 * 16 and "cheap" not in seen[0].what
    assert resources.pipeline_cost({}) == (0.0, "")


def test_a_generator_refuses_before_building(monkeypatch):
    from tenseg.topologies import prism_tower

    monkeypatch.setenv("TENSEG_MAX_MEMORY", "1M")
    with pytest.raises(ResourceLimitError, match=r"prism_tower\(n=10000, p=3\): 30,003 nodes "
                       r"and 90,003 members would take about 17.2 MiB .*lower n or p"):
        prism_tower(n=10_000)


def test_normal_matrix_bytes_counts_a_node_once(monkeypatch):
    from tenseg.statics.equilibrium import equilibrium_matrix
    from tenseg.topologies import dbar, plate, prism_tower

    # with no fill the estimate is 12 bytes times its count of the nonzeros of B^T B
    monkeypatch.setattr(resources, "NORMAL_FILL", 0.0)
    monkeypatch.setattr(resources, "DENSE_FACTOR", 1.0)
    for s in (prism_tower(n=30), plate(rings=4), dbar(n=2, N=12), dbar(n=2, N=40)):
        A = equilibrium_matrix(s).tocsr()
        exact = (A.T @ A).nnz
        rows = np.diff(A.indptr).astype(float)
        count = normal_matrix_bytes(A) / 12.0
        # the coordinates of a node share their members: counted once, the count is the
        # exact one within 20 % (every row's pattern summed is about 3 times it)
        assert exact <= count <= 1.2 * exact, (exact, count)
        assert float(rows @ rows) > 2.2 * exact
    assert normal_matrix_bytes(sp.csr_matrix((5, 3))) == 0.0


def test_a_hub_of_many_members_is_refused_before_its_product(monkeypatch):
    # 2000 strings to one node: a dense 2000 x 2000 block; refused from the pattern alone
    from tenseg.statics import self_stress

    n = 2000
    nodes = np.zeros((3, n + 1))
    nodes[0, -1] = 1.0
    nodes[1, :n] = np.linspace(-1, 1, n)
    s = tenseg.Structure(nodes, strings=[(i, n) for i in range(n)])
    monkeypatch.setenv("TENSEG_MAX_MEMORY", "32M")
    with pytest.raises(ResourceLimitError, match=r"the sparse factorisation for the self-stress "
                       r"states of this structure .*fewer members at each node"):
        self_stress(s, method="sparse")


def test_memory_error_on_the_command_line_is_one_line(monkeypatch):
    import tenseg.report

    def boom(*args, **kwargs):
        raise MemoryError("Unable to allocate 8.00 GiB for an array with shape (1000000000,)")

    monkeypatch.setattr(tenseg.report, "analyze", boom)
    from tenseg.cli import main

    res = CliRunner().invoke(main, ["analyze", "prism"])
    assert res.exit_code == 2
    assert res.output.splitlines() == [
        "error: out of memory (Unable to allocate 8.00 GiB for an array with shape "
        "(1000000000,)); give smaller parameters or free memory (tenseg's estimates are "
        "limited by TENSEG_MAX_MEMORY, see tenseg.resources)"]


def test_a_bad_limit_on_the_command_line_is_one_line(monkeypatch):
    from tenseg.cli import main

    monkeypatch.setenv("TENSEG_MAX_MEMORY", "plenty")
    res = CliRunner().invoke(main, ["generate", "tower", "--n", "3"])
    assert res.exit_code == 2 and len(res.output.splitlines()) == 1
    assert res.output.startswith("error: ") and "TENSEG_MAX_MEMORY='plenty' is not a memory " \
        "size; write it like 4G" in res.output


# --------------------------------------------------------------------------- the estimates
_SETUP = ("from tenseg.topologies import *\n"
          "from tenseg.dynamics import load_simulation\n")


def _py(call: str, warm: str) -> dict:
    return {"python": call, "warm": warm, "setup": _SETUP}


def _cli(args: list[str], warm: list[str]) -> dict:
    return {"cli": args, "warm": warm}


def _gen(call: str, warm: str, sizes: tuple) -> list[dict]:
    return [_py(call.format(v), warm) for v in sizes]


#: (generator, size parameter) -> the calls at three sizes (with the other parameters at
#: their defaults, or what keeps the geometry valid) and the words the estimate's text holds
GENERATOR_CASES: dict[tuple[str, str], tuple[list[dict], str]] = {
    ("prism-tower", "n"): (_gen("prism_tower(n={})", "prism_tower(n=3)",
                                (20000, 40000, 80000)), "prism_tower("),
    ("prism-tower", "p"): (_gen("prism_tower(n=2, p={})", "prism_tower(n=2)",
                                (30000, 60000, 120000)), "prism_tower("),
    ("column", "n"): (_gen("column(n={})", "column(n=3)", (20000, 40000, 80000)), "column("),
    ("column", "p"): (_gen("column(n=2, p={})", "column(n=2)", (30000, 60000, 120000)),
                      "column("),
    ("plate", "rings"): (_gen("plate(rings={})", "plate(rings=2)", (45, 65, 90)), "plate("),
    ("dbar", "n"): (_gen("dbar(n={})", "dbar(n=2)", (7, 8, 9)), "dbar("),
    ("dbar", "N"): (_gen("dbar(n=1, N={})", "dbar(n=1)", (30000, 60000, 120000)), "dbar("),
    ("tbar", "n"): (_gen("tbar(n={})", "tbar(n=2)", (14, 15, 16)), "tbar("),
    ("tbar", "N"): (_gen("tbar(n=1, N={})", "tbar(n=1)", (60000, 120000, 240000)), "tbar("),
    ("tbar-constant-width", "n"): (_gen("tbar_constant_width(n={})",
                                        "tbar_constant_width(n=2)", (14, 15, 16)),
                                   "tbar_constant_width("),
    ("michell-topology", "q"): (_gen("michell_topology(q={0}, phi=1.5707/{0})",
                                     "michell_topology(q=3)", (200, 300, 450)),
                                "michell_topology("),
    ("regular-prism", "p"): (_gen("regular_prism(p={})", "regular_prism(p=5)",
                                  (50000, 100000, 200000)), "regular_prism("),
    ("uss-box", "n"): (_gen("uss_box(n={})", "uss_box(n=3)", (20000, 40000, 80000)),
                       "uss_box("),
    ("uss-dbar", "n"): (_gen("uss_dbar(n={})", "uss_dbar(n=3)", (20000, 40000, 80000)),
                        "uss_dbar("),
    ("uss-tbar", "n"): (_gen("uss_tbar(n={})", "uss_tbar(n=3)", (20000, 40000, 80000)),
                        "uss_tbar("),
    ("deployable-column", "n"): (_gen("deployable_column(n={})", "deployable_column(n=2)",
                                      (13, 14, 15)), "deployable_column("),
    # the prestress LP (HiGHS) dominates; its members are bounded by TENSEG_MAX_LP_MEMBERS
    ("snelson-tower", "n"): (_gen("snelson_tower(n={})", "snelson_tower(n=2)",
                                  (100, 200, 400)), "snelson_tower("),
    ("snelson-tower", "p"): (_gen("snelson_tower(n=2, p={})", "snelson_tower(n=2)",
                                  (100, 200, 300)), "snelson_tower("),
    # the prestress LP (HiGHS) again, within TENSEG_MAX_LP_MEMBERS (10^4): 4,500-9,900
    # members (measured 24-49 MB, not monotone in the size: HiGHS's own work arrays)
    ("geiger-dome", "n"): (_gen("geiger_dome(n={})", "geiger_dome(n=3)", (500, 750, 1000)),
                           "geiger_dome("),
    ("geiger-dome", "k"): (_gen("geiger_dome(k={})", "geiger_dome(n=3)", (100, 150, 200)),
                           "geiger_dome("),
    # one sparse LU of D_ff: square grids fill more than strips (1,170 bytes a member at
    # nx = 200, 520 on strips 11 points wide), the estimate of 800 lies between
    ("tensegrity-grid", "nx"): (_gen("tensegrity_grid(nx={})", "tensegrity_grid(nx=2)",
                                     (100, 150, 200)), "tensegrity_grid("),
    ("tensegrity-grid", "ny"): (_gen("tensegrity_grid(ny={})", "tensegrity_grid(nx=2)",
                                     (1000, 2000, 4000)), "tensegrity_grid("),
}


def _tower(command: str, sizes: tuple, *extra: str) -> list[dict]:
    return [_cli([command, "tower", "--n", str(n), *extra], [command, "tower", "--n", "2",
                                                             *extra]) for n in sizes]


def _design(family: str, option: str, sizes: tuple, *extra: str,
            warm: tuple = ()) -> list[dict]:
    return [_cli(["design", family, option, str(v), *extra, "--json"],
                 ["design", family, *warm, *extra, "--json"]) for v in sizes]


def _pairs_file(tmp: Path, h: int) -> str:
    # h free bars between two points: 5h mechanisms, a dense basis
    path = tmp / f"pairs{h}.json"
    if not path.exists():
        path.write_text(json.dumps({
            "format": "tenseg/1", "dim": 3,
            "nodes": [[0.0, 0.0, 0.0]] * h + [[1.0, 0.0, 0.0]] * h,
            "bars": [[i, h + i] for i in range(h)], "strings": []}))
    return str(path)


#: what -> the calls at three sizes and the words of the estimate that bounds them
OTHER_CASES: dict[str, tuple[list[dict] | str, str]] = {
    "generate (to build and write)": (_tower("generate", (10000, 20000, 40000), "-o",
                                             "{tmp}/g.json"), "to build and write"),
    "analyze (to analyse)": (_tower("analyze", (1000, 2000, 4000), "--json"), "to analyse"),
    "draw (to draw)": (_tower("draw", (2000, 4000, 8000), "-o", "{tmp}/d.png"), "to draw"),
    "export (to export)": (_tower("export", (2000, 4000, 8000), "-o", "{tmp}/e.xml"),
                           "to export"),
    "view (to view)": (_tower("view", (1000, 2000, 4000), "-o", "{tmp}/v.html"), "to view"),
    "view --modes (frames)": ([_cli(["view", "tower", "--n", "100", "--modes", str(k), "-o",
                                     "{tmp}/v.html"],
                                    ["view", "tower", "--n", "2", "--modes", "2", "-o",
                                     "{tmp}/v.html"]) for k in (12, 25, 50)], "frames of"),
    "simulate (to simulate)": ([_cli(["simulate", "regular-prism", "--p", str(p), "--t",
                                      "5e-5", "--dt", "1e-5"],
                                     ["simulate", "prism", "--t", "0.0005"])
                                for p in (2000, 4000, 8000)], "to simulate"),
    "design prism --p": (_design("prism", "--p", (5000, 10000, 20000)),
                         "(to build, solve and size)"),
    "design prism --p --verify": (_design("prism", "--p", (2000, 4000, 8000), "--verify"),
                                  "(to build, solve and size)"),
    "design plate --rings --verify": (_design("plate", "--rings", (10, 15, 20), "--verify"),
                                      "(to build, solve and size)"),
    "design box --n": (_design("box", "--n", (2000, 4000, 8000)),
                       "(to build, solve and size)"),
    "design prism-column --n": (_design("prism-column", "--n", (1000, 1500, 2000)),
                                "sparse solve for the forces"),
    # (built up to COLUMN_BUILD_LIMIT members: 2000 bars a unit at most with n = 2)
    "design prism-column --p": (_design("prism-column", "--p", (800, 1300, 2000), "--n",
                                        "2"), "sparse solve for the forces"),
    "design tbar --n --verify": (_design("tbar", "--n", (10, 11, 12), "--verify"),
                                 "(to build, solve and size)"),
    "design dbar --n --verify": (_design("dbar", "--n", (6, 7, 8), "--verify"),
                                 "dbar"),
    # many bars at a node: the dense blocks of the normal matrix
    "design dbar --N --verify": (_design("dbar", "--N", (20, 30, 40), "--n", "2",
                                         "--verify"), "sparse solve for the forces"),
    "design michell --q": (_design("michell", "--q", (200, 300, 450), "--rho", "0.25",
                                   warm=("--q", "3")), "Michell truss of order"),
    "design michell --q --verify": (_design("michell", "--q", (100, 150, 220), "--rho",
                                            "0.25", "--verify", warm=("--q", "3")),
                                    "(to build, solve and size)"),
    "the mass-ratio curve": ([_cli(["design", "plate", "--rings", str(r)], ["design", "plate"])
                              for r in (250000, 500000, 1000000)], "mass-ratio curve"),
    "the JSON of the curve": (_design("plate", "--rings", (250000, 500000, 1000000)),
                              "the JSON of design plate"),
    "the dense SVD": ("pairs", "the dense SVD"),
    # the found grid analysed (tenseg analyze's statics on a square grid: more than on the
    # towers of "analyze", whose estimate is per member of a chain)
    "formfind (to form-find and analyse)": ([_cli(["formfind", "grid", "--nx", str(n),
                                                   "--json"],
                                                  ["formfind", "grid", "--nx", "2", "--json"])
                                             for n in (20, 30, 40)], "to form-find and"),
    "solve (to solve the nonlinear statics)": ([_cli(["solve", "grid", "--nx", str(n),
                                                      "--json"],
                                                     ["solve", "grid", "--nx", "2", "--json"])
                                                for n in (20, 30, 40)], "to solve the"),
    # (the sparse block basis of the mechanisms: no longer built by analyze on these free
    # bars, whose count the local count of issue 21 decides without a basis)
}

#: Sizes of the structures of free bars (h bars): a dense SVD below AUTO_SPARSE_SIZE, the
#: sparse block basis above
PAIRS = {"the dense SVD": (400, 450, 500)}


def test_every_capped_generator_parameter_has_a_case():
    from tenseg.topologies.registry import GENERATORS

    capped = set()
    for name, g in GENERATORS.items():
        if g.size is None:
            continue
        for p in inspect.signature(g.size).parameters.values():
            if p.kind is not p.VAR_KEYWORD and p.annotation not in ("bool", bool):
                capped.add((name, p.name))
    assert capped == set(GENERATOR_CASES)


def _probe(spec: dict, tmp: Path) -> dict:
    text = json.dumps(spec).replace("{tmp}", str(tmp))
    env = {k: v for k, v in os.environ.items() if not k.startswith("TENSEG_MAX_")}
    env.update(OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    res = subprocess.run([sys.executable, str(PROBE), text], capture_output=True, text=True,
                         env=env, cwd=tmp, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    return json.loads(res.stdout.strip().splitlines()[-1])


def _within_two(out: dict, words: str) -> None:
    assert out["estimate"] is not None, "no estimate was checked"
    assert words in out["what"], out["what"]
    ratio = out["estimate"] / max(out["delta"], 1)
    assert 0.5 <= ratio <= 2.0, (f"estimate {out['estimate'] / 2**20:.1f} MiB, measured "
                                 f"{out['delta'] / 2**20:.1f} MiB: {out['what']}")


@pytest.mark.slow
@pytest.mark.parametrize("size", [0, 1, 2])
@pytest.mark.parametrize("case", list(GENERATOR_CASES), ids=lambda c: f"{c[0]}-{c[1]}")
def test_generator_estimate_within_two_of_the_peak(case, size, tmp_path):
    specs, words = GENERATOR_CASES[case]
    _within_two(_probe(specs[size], tmp_path), words)


@pytest.mark.slow
@pytest.mark.parametrize("size", [0, 1, 2])
@pytest.mark.parametrize("case", list(OTHER_CASES))
def test_work_estimate_within_two_of_the_peak(case, size, tmp_path):
    specs, words = OTHER_CASES[case]
    if specs == "pairs":
        h = PAIRS[case][size]
        spec = _cli(["analyze", _pairs_file(tmp_path, h), "--json"],
                    ["analyze", _pairs_file(tmp_path, h // 4), "--json"])
    else:
        spec = specs[size]
    _within_two(_probe(spec, tmp_path), words)


def _big_run(path: Path, T: int) -> int:
    """A consistent saved run of T states (zeros, deflated); its inflated size."""
    shapes = {"times": (T,), "states": (T, 36), "nodes": (T, 3, 6), "rod_points": (T, 3, 3),
              "rod_vectors": (T, 3, 3), "tensions": (T, 9), "slack": (T, 9),
              "energy": (T, 4), "unit_error": (T,)}
    sys.path.insert(0, str(Path(__file__).parent / "dynamics"))
    try:
        from test_result_npz import _members, _run
    finally:
        sys.path.pop(0)
    small = _members(_run().save(path.with_name("small.npz")))
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
        for name, blob in small.items():
            if name[:-4] not in shapes:
                zf.writestr(name, blob)
        for name, shape in shapes.items():
            descr = "|b1" if name == "slack" else "<f8"
            buf = io.BytesIO()
            np.lib.format.write_array_header_1_0(buf, {"descr": descr, "fortran_order": False,
                                                       "shape": shape})
            left = math.prod(shape) * (1 if name == "slack" else 8)
            with zf.open(name + ".npy", "w", force_zip64=True) as f:
                f.write(buf.getvalue())
                if name == "times":
                    f.write(np.arange(T, dtype=float).tobytes())
                    continue
                chunk = bytes(1 << 22)
                while left > 0:
                    f.write(chunk[:min(left, 1 << 22)])
                    left -= 1 << 22
    with zipfile.ZipFile(path) as zf:
        return sum(i.file_size for i in zf.infolist())


@pytest.mark.slow
@pytest.mark.parametrize("states", [100_000, 200_000, 400_000])
def test_npz_inflated_size_within_two_of_the_read(states, tmp_path):
    # the reader bounds the inflated size (TENSEG_MAX_MEMORY): a read takes about that
    path = tmp_path / "big.npz"
    inflated = _big_run(path, states)
    out = _probe(_py(f"load_simulation({str(path)!r})",
                     f"load_simulation({str(path.with_name('small.npz'))!r})"), tmp_path)
    ratio = inflated / max(out["delta"], 1)
    assert 0.5 <= ratio <= 2.0, (inflated, out["delta"])
