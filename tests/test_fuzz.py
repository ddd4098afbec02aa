"""The fuzz harness inside the test suite: a short run, the harness's own checks, and
explicit minimal cases of every failure class the fuzzing has found.

The property of every case (see ``tests/fuzzing/oracle.py``): a ``TensegError`` or a
valid result with strict JSON, within the time bound; on the command line exit 0 with
strict JSON or exit 2 with an ``error:`` line, never a traceback.  The long run is
``make fuzz`` (10^5 cases, ``docs/reliability.md``).
"""

from __future__ import annotations

import io
import json
import os
import random
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import scipy.io

import tenseg.io as tio
from fuzzing import oracle
from fuzzing.mutations import HUGE_INT, INT_2_1100, MUTATORS, Payload, make_payload
from fuzzing.oracle import Case, NonStrictJSON, make_case, run_case, strict_json
from fuzzing.runner import plan, run, timed_run
from fuzzing.strategies import STRATEGIES
from fuzzing.surfaces import COMMANDS, SURFACE_OF, SURFACES, make_command
from tenseg.topologies import GENERATORS

#: a reproducible short run; TENSEG_FUZZ_SEED=S runs another one
SEED = int(os.environ.get("TENSEG_FUZZ_SEED", "20261216"))
SHORT_RUN_CASES = 600


@pytest.mark.slow
def test_short_fuzz_run(tmp_path: Path) -> None:
    # The bound is generous here (a busy machine is not a failure): it catches a hang,
    # while `make fuzz` holds every case to 20 s.
    summary = run(SHORT_RUN_CASES, seed=SEED, jobs=2, case_timeout=120.0, subprocesses=2,
                  failures_dir=tmp_path / "failures", progress=False)
    report = summary.table()
    assert summary.cases == SHORT_RUN_CASES, report
    assert not summary.harness, report
    assert summary.failures == 0 and summary.over_limit == 0, \
        report + f"\nsaved: {summary.saved[:5]}"
    # every generator and every surface ran, and the run reached both sides of the property
    assert set(summary.by_generator) == set(MUTATORS) | set(STRATEGIES) | set(COMMANDS), report
    assert set(summary.by_surface) == set(SURFACES), report
    assert summary.by_outcome["ok"] > 0, report
    assert sum(n for k, n in summary.by_outcome.items() if k.startswith("TensegError")) > 0
    assert {"api", "file", "cli", "subprocess"} <= set(summary.by_via), report


# ------------------------------------------------------------------ the harness itself


def test_plan_covers_every_generator_with_the_requested_count() -> None:
    chunks = plan(10_000, 10)
    assert sum(c[2] for c in chunks) == 10_000
    assert sum(c[2] for c in chunks if c[3] == "subprocess") == 10
    assert {c[0] for c in chunks} == set(MUTATORS) | set(STRATEGIES) | set(COMMANDS)
    only = plan(100, 2, ["npz", "design"])
    assert {c[0] for c in only} == {"npz", "design"} and sum(c[2] for c in only) == 100


def test_cases_are_reproducible_from_generator_index_and_seed() -> None:
    for gen in MUTATORS:
        a, b = make_payload(gen, 7, 3), make_payload(gen, 7, 3)
        assert a == b
        assert isinstance(a.data, bytes) and a.fmt in ("json", "yaml", "matlab-json", "mat")


def _corpus(gen: str, count: int) -> list[Payload]:
    return [make_payload(gen, i, 0) for i in range(count)]


def test_generators_produce_the_known_failure_classes() -> None:
    """Each class an earlier run found is among the first few hundred cases."""
    tree = _corpus("tree", 400) + _corpus("extreme", 300)
    texts = [p.data for p in tree]
    assert any(b'"dim": 2.0' in t or b"dim: 2.0" in t for t in texts)
    assert any(HUGE_INT.encode() in t for t in texts)  # over 4,300 digits
    assert any(INT_2_1100.encode() in t for t in texts)  # beyond the float range
    assert any(b"\\ud800" in t or b"\\udc00" in t for t in texts)  # lone surrogates
    assert any(b"e+154" in t or b"e154" in t for t in texts)
    assert any(b"1e+308" in t or b"1e308" in t for t in texts)
    deep = _corpus("nesting", 200)
    assert any(p.data.count(b"[") >= 10**5 or p.data.count(b"{") >= 10**5 for p in deep)
    yaml_notes = {p.note for p in _corpus("yaml", 300)}
    for kind in ("bomb", "recursive", "key", "tag", "anchor-rows", "multi"):
        assert f"yaml {kind}" in yaml_notes
    mat_notes = " ".join(p.note for p in _corpus("mat", 200))
    for kind in ("truncated", "header byte", "random bytes", "complex", "HDF5"):
        assert kind in mat_notes
    unicode_notes = " ".join(p.note for p in _corpus("unicode", 200))
    for kind in ("utf16", "invalid", "nul", "surrogate-esc"):
        assert kind in unicode_notes


def _case(data: bytes | str, fmt: str = "json", via: str = "api", *,
          with_metadata: bool = False) -> Case:
    raw = data.encode("utf-8", "surrogatepass") if isinstance(data, str) else data
    suffix = {"json": ".json", "yaml": ".yaml", "mat": ".mat"}[fmt]
    return Case("explicit", 0, Payload(raw, fmt, "explicit"), via, fmt, suffix, with_metadata)


MINIMAL = ('{"format": "tenseg/1", "dim": 2, "nodes": [[1, 0], [0, 1], [-1, 0], [0, -1]], '
           '"bars": [[0, 2], [1, 3]], "strings": [[0, 1], [1, 2], [2, 3], [3, 0]]}')


def test_oracle_recognises_every_kind_of_failure(tmp_path: Path, monkeypatch) -> None:
    """The harness can fail: a raw exception, non-strict JSON, a hang, a CLI traceback."""
    assert run_case(_case(MINIMAL), tmp_path).kind == "ok"
    assert run_case(_case(MINIMAL[:-1]), tmp_path).key == "TensegError: FileFormatError"

    import tenseg.report

    class NaNReport:
        def to_json(self) -> str:
            return '{"margin": NaN}'

    monkeypatch.setattr(tenseg.report, "analyze", lambda s, **kw: NaNReport())
    monkeypatch.setattr(oracle, "_ANALYSED", set())  # analyse the structure again
    assert run_case(_case(MINIMAL), tmp_path).kind == "non-strict JSON"
    monkeypatch.undo()

    def boom(*args: Any, **kwargs: Any) -> Any:
        raise ZeroDivisionError("raw")

    monkeypatch.setattr(tio, "loads", boom)
    out = run_case(_case(MINIMAL), tmp_path)
    assert out.key == "exception: ZeroDivisionError" and "raw" in out.detail

    import tenseg.cli.options

    # the name the analyze command resolves its target by (tenseg.cli.options, through
    # target_and_members; run_case's "cli" way is tenseg analyze FILE)
    monkeypatch.setattr(tenseg.cli.options, "resolve_target", boom)
    assert run_case(_case(MINIMAL, via="cli"), tmp_path).key == "exception: ZeroDivisionError"

    def slow(*args: Any, **kwargs: Any) -> Any:
        time.sleep(5)

    monkeypatch.setattr(tio, "loads", slow)
    # without the timer the sleep would end and the case fail on loads' None instead
    assert timed_run(_case(MINIMAL), tmp_path, 0.2).kind == "timeout"


def test_strict_json_refuses_nan_and_infinity() -> None:
    assert strict_json('{"a": 1e308, "b": null}', "x") == {"a": 1e308, "b": None}
    for text in ('{"a": NaN}', '{"a": -Infinity}', '{"a": 1', ""):
        with pytest.raises(NonStrictJSON, match=r"^x: "):
            strict_json(text, "x")


def test_outcomes_classify_the_command_line() -> None:
    from fuzzing.oracle import _check_cli

    assert _check_cli(0, '{"a": 1}\n', "").kind == "ok"
    assert _check_cli(2, "", "error: f.json: 2 problems:\n  a: x\n  b: y\n").kind == "error"
    assert _check_cli(2, "", "error: one\nsecond line\n").kind == "cli"
    assert _check_cli(1, "", "Traceback (most recent call last):\n ...").label == "traceback"
    assert _check_cli(1, "", "boom").label == "exit 1"
    with pytest.raises(NonStrictJSON, match="non-strict"):
        _check_cli(0, '{"a": NaN}', "")


# ------------------------------------------------------------------ the failure classes

_B_YAML = ("format: tenseg/1\ndim: 2\nnodes: [[1, 0], [0, 1], [-1, 0], [0, -1]]\n"
           "bars: [[0, 2], [1, 3]]\nstrings: [[0, 1], [1, 2], [2, 3], [3, 0]]\n")


def _yaml_with(key: str, value: str) -> str:
    return "".join(f"{key}: {value}\n" if ln.startswith(f"{key}:") else ln + "\n"
                   for ln in _B_YAML.splitlines())


def _doc(**changes: Any) -> dict[str, Any]:
    doc = json.loads(tio.dumps(GENERATORS["prism"]()))
    doc.update(changes)
    return doc


def _with_raw(doc: dict[str, Any], raw: str) -> str:
    """JSON text with every ``"RAW"`` string replaced by a literal (a huge integer, say)."""
    return json.dumps(doc).replace('"RAW"', raw)


def _mat(**variables: Any) -> bytes:
    d = tio.to_matlab_dict(GENERATORS["prism"](), connectivity="index")
    d.update(variables)
    buf = io.BytesIO()
    scipy.io.savemat(buf, d)
    return buf.getvalue()


_PRISM_MAT = _mat()
_NODES = np.array(_doc()["nodes"])
_EVERY_NUMERIC_FIELD = {  # one value beyond the float range in each numeric field
    "nodes": {"nodes": [["RAW", 0.0, 0.0], *_doc()["nodes"][1:]]},
    "force_density": {"force_density": ["RAW"] + [1.0] * 11},
    "bar_stiffness": {"bar_stiffness": "RAW"},
    "string_stiffness": {"string_stiffness": ["RAW"] + [1.0] * 8},
    "rest_length": {"rest_length": ["RAW"] + [1.0] * 11},
    "mass": {"mass": ["RAW"] + [1.0] * 11},
    "loads": {"loads": [[3, [0.0, 0.0, "RAW"]]]},
    "materials": {"materials": {"steel": {"density": "RAW", "youngs_modulus": 2e11,
                                          "yield_strength": 7e8}},
                  "member_materials": ["steel"] * 12,
                  "sections": {"bars": {"radius": 0.01}, "strings": {"radius": 0.001}}},
    "sections": {"sections": {"bars": {"radius": "RAW"}, "strings": {"radius": 0.001}}},
    "roller": {"supports": [{"node": 0, "normal": [0.0, 0.0, "RAW"]}]},
}

KNOWN_CLASSES: dict[str, tuple[str | bytes, str]] = {
    "dim 2.0": (MINIMAL.replace('"dim": 2', '"dim": 2.0'), "json"),
    "dim '3'": (MINIMAL.replace('"dim": 2', '"dim": "3"'), "json"),
    "deep nesting, top": ("[" * 100_000 + "]" * 100_000, "json"),
    "deep nesting, in nodes": (MINIMAL.replace('"nodes": [[1, 0]',
                                               '"nodes": [' + "[" * 100_000 + "]" * 100_000
                                               + ', [1, 0]'), "json"),
    "deep nesting, x- key": (MINIMAL[:-1] + ', "x-deep": ' + "[" * 50_000 + "]" * 50_000
                             + "}", "json"),
    "deep nesting, yaml": (_B_YAML + "x-deep: " + "[" * 100_000 + "]" * 100_000 + "\n",
                           "yaml"),
    "int of 5000 digits": (_with_raw(_doc(nodes=[["RAW", 0, 0], *_doc()["nodes"][1:]]),
                                     HUGE_INT), "json"),
    **{f"2**1100 in {k}": (_with_raw(_doc(**v), INT_2_1100), "json")
       for k, v in _EVERY_NUMERIC_FIELD.items()},
    "yaml non-scalar key": (_B_YAML + "? [a, b]\n: 1\n", "yaml"),
    "yaml recursive alias": (_B_YAML + "x-r: &r [*r]\n", "yaml"),
    "yaml recursive alias in bars": (_yaml_with("bars", "&a [[0, 2], *a]"), "yaml"),
    "yaml alias bomb": (_B_YAML + "x-a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n"
                        + "".join(f"x-a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]\n"
                                  for k in range(1, 10)), "yaml"),
    "coordinates near 1e154": (json.dumps(_doc(nodes=(_NODES * 1e154).tolist())), "json"),
    "coordinates 1e-160": (json.dumps(_doc(nodes=(_NODES * 1e-160).tolist())), "json"),
    "stiffness 1e308": (json.dumps(_doc(bar_stiffness=1e308)), "json"),
    "force density 1e308": (json.dumps(_doc(force_density=[-1e308] * 3 + [1e308] * 9)),
                            "json"),
    "loads 1e300": (json.dumps(_doc(loads=[[3, [0.0, 0.0, -1e300]]])), "json"),
    "lone surrogate in a name": (MINIMAL[:-1] + ', "node_names": ["\\ud800", "b", "c", "d"]}',
                                 "json"),
    "lone surrogate in a key": (MINIMAL[:-1] + ', "x-\\udfff": 1}', "json"),
    "mat truncated": (_PRISM_MAT[:200], "mat"),
    "mat random bytes": (random.Random(0).randbytes(300), "mat"),
    "mat header only": (_PRISM_MAT[:128], "mat"),
    "mat HDF5 signature": (b"\x89HDF\r\n\x1a\n" + _PRISM_MAT[8:], "mat"),
    # found by this harness (tests/fuzzing), 2026-12
    "yaml !!timestamp of a non-date": (_yaml_with("nodes", "!!timestamp x"), "yaml"),
    "yaml !!bool of a non-boolean": (_yaml_with("format", "!!bool 2001-12-14"), "yaml"),
    "yaml !!set of lists": (_yaml_with("format", "!!set [[0, 1]]"), "yaml"),
    "yaml !!map of a scalar": (_yaml_with("bars", "!!map aGVsbG8="), "yaml"),
    "mat complex N": (_mat(N=tio.to_matlab_dict(GENERATORS["prism"]())["N"] + 1j), "mat"),
    "mat index list 1e300": (_mat(C_s_in=np.array(tio.to_matlab_dict(
        GENERATORS["prism"](), connectivity="index")["C_s_in"]) * 1e300), "mat"),
    "yaml !!int of a float": (_yaml_with("dim", "!!int 1e400"), "yaml"),
    "yaml !!int of nothing": (_yaml_with("dim", "!!int ''"), "yaml"),
    "yaml !!float of a hex": (_yaml_with("dim", "!!float 0x1f"), "yaml"),
    "yaml !!binary in an x- key": (_B_YAML + "x-t: !!binary aGk=\n", "yaml"),
    "matlab N null": ("N: null\nC_b_in: [[1, 2]]\nC_s_in: []\n", "yaml"),
    "newline in a key": (MINIMAL[:-1] + ', "x-a\\nb": NaN}', "json"),
    "section radius 1e153": (json.dumps(_doc(
        materials={"steel": {"density": 7862.0, "youngs_modulus": 2.06e11,
                             "yield_strength": 6.9e8}},
        member_materials=["steel"] * 12,
        sections={"bars": {"radius": 1.2e153}, "strings": {"radius": 2e152}})), "json"),
    "section radius 1e198": (json.dumps(_doc(
        materials={"steel": {"density": 7862.0, "youngs_modulus": 2.06e11,
                             "yield_strength": 6.9e8}},
        member_materials=["steel"] * 12,
        sections={"bars": {"radius": 1.2e198}, "strings": {"radius": 2e197}})), "json"),
    "yaml !!float of nothing": (_yaml_with("nodes", "!!float"), "yaml"),
    "yaml !!set in an x- key": (_B_YAML + "x-t: !!set {a, b}\n", "yaml"),
    "newline in a key of a wrong value": (MINIMAL[:-1] + ', "bar_names": {"\\nT": "a"}}',
                                          "json"),
    "materials 2**64 + 1": (json.dumps(_doc(
        materials={"steel": {"density": 2**64 + 1, "youngs_modulus": 2**64 + 1,
                             "yield_strength": 2**64 + 1}},
        member_materials=["steel"] * 12,
        sections={"bars": {"radius": 0.012, "inner_radius": 0.01},
                  "strings": {"radius": 0.002}})), "json"),
    "force densities 1e-300 with loads": (json.dumps(
        {**json.loads(tio.dumps(GENERATORS["c4t16"]())), "force_density": [1e-300] * 20}),
        "json"),
}

#: .mat files (byte mutations of savemat outputs) on which scipy.io.loadmat crashes the
#: process (SIGSEGV): only a separate process can run them
CRASHING_MAT = sorted((Path(__file__).parent / "fuzzing" / "corpus").glob("segfault-*.mat"))


@pytest.mark.parametrize("via", ["api", "cli"])
@pytest.mark.parametrize("name", sorted(KNOWN_CLASSES))
def test_known_failure_classes(tmp_path: Path, name: str, via: str) -> None:
    data, fmt = KNOWN_CLASSES[name]
    case = _case(data, fmt, via, with_metadata=True)
    outcome = timed_run(case, tmp_path, 120.0)  # a hang, not a busy machine
    assert not outcome.failed, f"{name}: {outcome.key}\n{outcome.detail}"


@pytest.mark.parametrize("name", ["minimal", "deep nesting, top", "lone surrogate in a name",
                                  "mat truncated"])
def test_real_processes(tmp_path: Path, name: str) -> None:
    """``tenseg analyze FILE --json`` as a process: exit 0 and JSON, or exit 2 and a line."""
    data, fmt = (MINIMAL, "json") if name == "minimal" else KNOWN_CLASSES[name]
    outcome = run_case(_case(data, fmt, "subprocess"), tmp_path)
    assert not outcome.failed, f"{name}: {outcome.key}\n{outcome.detail}"
    assert outcome.kind == ("ok" if name == "minimal" else "error")


@pytest.mark.parametrize("path", CRASHING_MAT, ids=lambda p: p.name)
def test_corrupt_mat_files_do_not_crash(tmp_path: Path, path: Path) -> None:
    code = ("import sys, tenseg.io\n"
            "try:\n    tenseg.io.load_matlab(sys.argv[1])\n"
            "except tenseg.TensegError as exc:\n    print(type(exc).__name__)\n")
    proc = subprocess.run([sys.executable, "-c", code, str(path)], capture_output=True,
                          text=True, timeout=120, check=False)
    assert proc.returncode == 0, f"load_matlab({path.name}): exit {proc.returncode}"
    outcome = run_case(_case(path.read_bytes(), "mat", "subprocess"), tmp_path)
    assert not outcome.failed, f"{path.name}: {outcome.key}\n{outcome.detail}"


def test_make_case_draws_every_way_of_reading() -> None:
    vias = {make_case("tree", i, make_payload("tree", i, 0), 0).via for i in range(200)}
    assert vias == {"api", "file", "cli"}


# ------------------------------------------------------------------ the command surfaces


def test_command_cases_are_reproducible_and_cover_every_surface() -> None:
    for gen in COMMANDS:
        a, b = make_command(gen, 5, 3), make_command(gen, 5, 3)
        assert a == b and a.argv, gen
    assert set(SURFACE_OF.values()) | {"api", "analyze-file"} == set(SURFACES)
    design = " ".join(" ".join(make_command("design", i, 0).argv) for i in range(400))
    from tenseg.design.families import FAMILIES

    for family in FAMILIES:
        assert f"design {family} " in design + " ", family
    for flag in ("--verify", "--material", "--q", "--rings", "--p", "-o"):
        assert flag in design, flag
    exports = [make_command(g, i, 0) for g in ("export", "export-file") for i in range(300)]
    assert {p.check for p in exports} >= {"csv", "vtk", "mjcf", "csv-members", "csv-nodes"}
    npz = " ".join(make_command("npz", i, 0).note for i in range(400))
    for kind in ("bit flip", "truncated", "renamed", "bad CRC", "header shape", "header descr",
                 "header fortran", ": text", ": object", ": complex", ": nan", ": scalar",
                 "missing entries", "an extra entry", "zip bomb", "empty"):
        assert kind in npz, kind


def test_string_fields_are_mutated_format_included() -> None:
    texts = [p.data for p in _corpus("tree", 600)]
    assert any(b'"format": "tenseg/' + b"9" * 4301 in t or b"tenseg/" + b"9" * 4301 in t
               for t in texts)
    assert any(b"string at 'format'" in p.note.encode() for p in _corpus("tree", 600))


def _command_case(gen: str, argv: tuple[str, ...], *, data: bytes = b"", fmt: str = "none",
                  out: str = "", check: str = "", previous: bool = False,
                  via: str = "cli") -> Case:
    payload = Payload(data, fmt, "explicit", argv, out, check, previous)
    return make_case(gen, 0, payload, 0, via)


def _fake_command(monkeypatch: pytest.MonkeyPatch, name: str, body: Any) -> None:
    """Make ``tenseg NAME ...`` run ``body(output=...)``: a fake command line."""
    import click

    import tenseg.cli

    @click.group()
    def fake() -> None:
        pass

    @fake.command(name, context_settings={"ignore_unknown_options": True,
                                          "allow_extra_args": True})
    @click.option("-o", "--output", default=None)
    @click.option("--json", "as_json", is_flag=True)
    @click.argument("target", required=False)
    def command(output: str | None, as_json: bool, target: str | None) -> None:
        body(output=output)

    monkeypatch.setattr(tenseg.cli, "main", fake)


def test_harness_notices_a_failure_on_every_command_surface(tmp_path: Path,
                                                             monkeypatch) -> None:
    """A traceback, exit 1, a bad error line, non-strict JSON, a half-written or leftover
    file and an unreadable output: each is a failure of the surface it happens on."""
    cases = {
        "simulate": _command_case("simulate", ("simulate", "prism", "--t", "0.001", "--json")),
        "design": _command_case("design", ("design", "tbar", "--json")),
        "export": _command_case("export", ("export", "prism", "-o", "{out}"), out="out.xml",
                                check="mjcf"),
        "view": _command_case("view", ("view", "prism", "-o", "{out}"), out="out.html",
                              check="html"),
        "generate": _command_case("generate", ("generate", "prism")),
        "npz": _command_case("npz", ("view", "prism", "--simulation", "{in}", "-o", "{out}"),
                             data=b"", fmt="npz", out="out.html", check="html"),
    }
    for name, case in cases.items():  # the real commands pass
        assert case.surface == name
        outcome = timed_run(case, tmp_path, 120.0)
        assert not outcome.failed, f"{name}: {outcome.key}\n{outcome.detail}"

    def boom(**kwargs: Any) -> None:
        raise ZeroDivisionError("raw")

    def exit1(**kwargs: Any) -> None:
        raise SystemExit(1)

    def two_lines(**kwargs: Any) -> None:
        import click

        click.echo("error: one\nsecond line", err=True)
        raise SystemExit(2)

    def nan_json(**kwargs: Any) -> None:
        import click

        click.echo('{"energy": NaN}')

    def half_written(**kwargs: Any) -> None:
        Path(kwargs["output"]).write_text("<html><body>")
        import click

        click.echo("error: failed half way", err=True)
        raise SystemExit(2)

    def leftover(**kwargs: Any) -> None:
        Path(kwargs["output"] + ".tmp").write_text("x")

    def incomplete(**kwargs: Any) -> None:
        Path(kwargs["output"]).write_text("<html><body>")

    expectations = [
        ("simulate", boom, "exception: ZeroDivisionError"),
        ("design", exit1, "cli: exit 1"),
        ("generate", two_lines, "cli: exit 2 without an error line"),
        ("simulate", nan_json, "non-strict JSON"),
        ("view", half_written, "output: half-written file after exit 2"),
        ("export", leftover, "output: leftover file"),
        ("view", incomplete, "output: html: incomplete HTML"),
        ("export", incomplete, "output: mjcf: MuJoCo refuses the model"),
    ]
    for surface, fake, key in expectations:
        with monkeypatch.context() as m:
            _fake_command(m, cases[surface].payload.argv[0], fake)
            outcome = run_case(cases[surface], tmp_path)
        assert outcome.key == key, f"{surface}: {outcome.key}\n{outcome.detail}"
    with monkeypatch.context() as m:  # view --simulation, the CLI of the npz surface
        _fake_command(m, "view", boom)
        assert run_case(cases["npz"], tmp_path).key == "exception: ZeroDivisionError"


def test_harness_checks_the_npz_api(tmp_path: Path, monkeypatch) -> None:
    import tenseg.dynamics
    from tenseg.errors import FileFormatError, StructureError

    case = _command_case("npz", ("view", "prism", "--simulation", "{in}", "-o", "{out}"),
                         data=b"", fmt="npz", via="api")
    assert case.surface == "npz"
    assert run_case(case, tmp_path).key == "TensegError: FileFormatError"

    def raising(exc: BaseException) -> Any:
        def load(path: Any) -> Any:
            raise exc
        return load

    for exc, key in [(ValueError("x"), "exception: ValueError"),
                     (StructureError("run.npz: x"), "npz: StructureError, not FileFormatError"),
                     (FileFormatError("damaged"), "npz: error does not name the file"),
                     (FileFormatError("run.npz: \ud800"),
                      "unprintable message: FileFormatError")]:
        monkeypatch.setattr(tenseg.dynamics, "load_simulation", raising(exc))
        assert run_case(case, tmp_path).key == key


def test_output_checks_read_the_exports_back(tmp_path: Path) -> None:
    from fuzzing.oracle import OutputError, check_csv, check_mjcf, check_vtk

    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,nan\n")
    with pytest.raises(OutputError, match="non-finite"):
        check_csv(bad)
    xml = tmp_path / "m.xml"
    xml.write_text('<mujoco><option timestep="0"/><worldbody/></mujoco>')
    with pytest.raises(OutputError):
        check_mjcf(xml)
    vtp = tmp_path / "p.vtp"
    vtp.write_text('<VTKFile type="PolyData"><PolyData><Piece NumberOfPoints="1" '
                   'NumberOfLines="0"><Points><DataArray>0 0 inf</DataArray></Points>'
                   '</Piece></PolyData></VTKFile>')
    with pytest.raises(OutputError, match="non-finite"):
        check_vtk(vtp)


@pytest.mark.parametrize(("out", "tables"), [("out.csv", ("out.members.csv", "out.nodes.csv")),
                                             ("out.txt", ("out.txt.members.csv",
                                                          "out.txt.nodes.csv"))])
def test_the_oracle_expects_the_csv_tables_export_writes(out, tables):
    # tenseg.export.csv.table_paths takes only a .csv ending off; the oracle took any
    # ending off and counted out.txt.members.csv as a leftover file (the 10^5 run of
    # 2026-12-22)
    from tenseg.export.csv import table_paths

    p = Payload(b"", "none", "export", argv=("export", "prism", "-o", "{out}", "--format",
                                                "csv"), out=out, check="csv")
    case = make_case("export", 0, p, 1, None)
    assert oracle.expected_outputs(case) == {*tables, out}
    assert set(table_paths(out)) == set(tables)


def test_the_oracle_steps_an_actuated_model_from_its_keyframe(tmp_path):
    # the actuated strings' controls are their rest lengths, held in the "equilibrium"
    # keyframe; from MuJoCo's default data (controls 0) a stiff actuated model blew up
    pytest.importorskip("mujoco")
    from tenseg.export import write_mjcf
    from tenseg.member_model import MemberModel
    from tenseg.topologies import prism_tower

    s = MemberModel(string_radius=1.0).apply(prism_tower(n=2)).structure
    path = tmp_path / "out.xml"
    write_mjcf(s, path, actuated=True)
    oracle.check_mjcf(path, timestep_given=False)
