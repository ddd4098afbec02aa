"""Generators of command lines: every command surface of tenseg besides ``analyze FILE``.

Each generator takes a :class:`random.Random` and returns a
:class:`~fuzzing.mutations.Payload` whose ``argv`` is a ``tenseg`` command line
(``"{in}"`` the input file, the payload's ``data``; ``"{out}"`` the output file) and whose
``check`` says how an output written on exit 0 is read back (:mod:`.oracle`).  As for the
file mutators, a case is reproducible from its generator name, index and run seed.

The surfaces (:data:`SURFACE_OF`):

* ``simulate`` - ``tenseg simulate`` of a built-in (``simulate``) or of a mutated structure
  file (``simulate-file``), short runs (``--t`` of 1 to 10 ms) with mutated numeric,
  integrator (``--core`` too) and member options, sometimes ``-o RUN.npz``; batches
  (``simulate-batch``: ``--copies``, ``--prestress-levels``, ``--damping-levels``);
* ``design`` - ``tenseg design FAMILY`` of every family with every option of it mutated,
  ``--material`` strings included, now and then ``--verify`` or ``-o``;
* ``export`` - ``tenseg export`` as CSV (two tables or ``--table``), VTK and MJCF of
  built-ins with small mutated parameters (``export``) and of mutated files
  (``export-file``), with mutated export and member options;
* ``view`` - ``tenseg view TARGET -o out.html`` with mutated options (``--color-by``,
  ``--modes``, ``--simulate`` with its options, ``--magnify``, member options);
* ``control`` - ``tenseg control`` of the book's examples (and unknown targets) with
  mutated options and runs of a few steps;
* ``formfind`` - ``tenseg formfind TARGET`` (small built-ins and mutated files) with the
  methods, shapes, tolerances, iterations and member options mutated, sometimes ``-o``;
* ``solve`` - ``tenseg solve TARGET`` with mutated loads, rest lengths, fixed nodes, steps,
  methods and member options;
* ``npz`` - saved runs (``tenseg simulate -o``) damaged: bit flips, truncation, renamed
  members, bad CRCs, ``.npy`` header edits, wrong dtypes, NaN and infinity, scalars and
  arrays swapped, missing and extra entries, zip bombs, empty files; read by
  ``tenseg.dynamics.load_simulation`` (``via="api"``) and by
  ``tenseg view TARGET --simulation FILE`` (``via="cli"``);
* ``generate`` - ``tenseg generate NAME`` and ``tenseg analyze NAME --json`` of the
  built-ins with mutated parameters (huge orders, lengths of 1e308, ...).
"""

from __future__ import annotations

import functools
import io
import random
import struct
import tempfile
import warnings
import zipfile
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from .mutations import MUTATORS, Payload
from .seeds import SMALL

# ------------------------------------------------------------------ values

#: hostile and ordinary values of a float option, as typed
FLOATS = ["0", "-0", "0.0", "1e-320", "5e-324", "1e-300", "1e308", "-1e308", "1e309", "nan",
          "NaN", "inf", "-inf", "-1", "abc", "", "1e", "0x1p3", "1_0", " 2", "\uff19", "1e300",
          "1e154", "9" * 400, "1e-9", "2.5", "0.5", "1", "3", "10", "1e3", "-1e-320", "1e-12",
          "+1", "1,5", "--1"]
#: hostile and ordinary values of an int option
INTS = ["0", "-1", "1", "2", "3", "4", "5", "1.5", "2.0", "1e3", "abc", "", "10", "50", "100",
        "1000", "100000", "1000000", "100000000", "9" * 20, "9" * 400, "9" * 4301, "-" + "9" * 30,
        "0x10", "+3", "\uff13", " 3", "nan", "inf", "2147483648", "18446744073709551617"]
TEXTS = ["", "x", "\udcff", "名前", "a" * 10000, "nan", "-", "--x", "A", "B", "box", "tbar",
         "dbar", "buckling", "yield", "left", "right", "loaded", "unloaded", " A", "a\x00"]
MATERIAL_NAMES = ["x", "steel", "nylon", "", "\udcff", "名前", "a b", "x:y", "1e308"]


def _float(rng: random.Random, ordinary: list[str]) -> str:
    """Usually an ordinary value of the option, otherwise a hostile one."""
    return rng.choice(ordinary) if rng.random() < 0.6 else rng.choice(FLOATS)


def _int(rng: random.Random, ordinary: list[str]) -> str:
    return rng.choice(ordinary) if rng.random() < 0.6 else rng.choice(INTS)


def material(rng: random.Random) -> str:
    """A ``--material`` value: a name, or name:density,E,yield with extreme numbers."""
    r = rng.random()
    if r < 0.2:
        return rng.choice(["steel", "nylon", "unknown", "", "x:", ":1,1,1", "x:1,2",
                           "x:1,2,3,4", "x:a,b,c", "x:,,", "x:1;2;3", "steel:1,1,1",
                           "x:7862,2.06e11,6.9e8"])
    numbers = [rng.choice(["7862", "2.06e11", "6.9e8", "1", "1e3"]) if rng.random() < 0.5
               else rng.choice(FLOATS) for _ in range(3)]
    return f"{rng.choice(MATERIAL_NAMES)}:{','.join(numbers)}"


def member_options(rng: random.Random) -> list[str]:
    """Zero to two member-model options (material, radii, prestress level, stiffness)."""
    out: list[str] = []
    for _ in range(rng.choice([0, 0, 1, 1, 2])):
        opt = rng.choice(["--material", "--bar-radius", "--string-radius",
                          "--prestress-level", "--stiffness"])
        if opt == "--material":
            value = material(rng)
        elif opt == "--prestress-level":
            value = rng.choice(["given", "0.3", "1", "1.5", "Given", "1e-12", "1e-13"]) \
                if rng.random() < 0.4 else rng.choice(FLOATS)
        elif opt == "--stiffness":
            value = _float(rng, ["100", "1e4", "1e6", "1e50", "1e51"])
        else:
            value = _float(rng, ["0.01", "0.001", "0.1", "1e-50", "1e50"])
        out += [opt, value]
    return out


# ------------------------------------------------------------------ targets


def _generators() -> dict[str, Any]:
    from tenseg.topologies import GENERATORS

    return dict(GENERATORS.items())


def _small(name: str) -> dict[str, Any]:
    from tenseg.topologies import GENERATORS

    for alias, params in SMALL.items():
        if alias in GENERATORS and GENERATORS.canonical(alias) == name:
            return params
    return {"n": 2} if any(p.cli == "n" for p in GENERATORS[name].params) else {}


_ORDINARY_FLOATS = ["0.5", "1", "2", "0.3", "15", "30", "45", "1e-3"]


def builtin(rng: random.Random, mutate: float = 0.5,
            names: list[str] | None = None) -> tuple[list[str], str]:
    """A built-in target with small parameters, some of them (or one in ``mutate``) mutated:
    the command-line words and a note."""
    gens = _generators()
    name = rng.choice(names or sorted(gens))
    params = {p.cli: p for p in gens[name].params}
    values: dict[str, str] = {k: str(v) for k, v in _small(name).items()}
    if params and rng.random() < mutate:
        for _ in range(rng.choice([1, 1, 2])):
            p = rng.choice(list(params.values()))
            if p.kind is bool:
                values[p.cli] = ""
            elif p.kind is int:
                values[p.cli] = _int(rng, ["1", "2", "3", "4"])
            elif p.kind is float:
                values[p.cli] = _float(rng, _ORDINARY_FLOATS)
            else:
                values[p.cli] = rng.choice(list(p.choices or ()) + TEXTS[:6])
        if rng.random() < 0.05:
            values[rng.choice(["x", "nodes", "n-max"])] = "1"  # a parameter it does not have
    words = [rng.choice([name, f"builtin:{name}"]) if rng.random() < 0.1 else name]
    for k, v in values.items():
        words += [f"--{k}"] if params.get(k) is not None and params[k].kind is bool \
            else ([f"--{k}={v}"] if rng.random() < 0.1 else [f"--{k}", v])
    return words, " ".join(words)[:120]


_FILE_MUTATORS = ["tree", "tree", "tree", "extreme", "extreme", "bytes", "yaml", "unicode",
                  "mat", "truncate"]
_SUFFIX = {"json": ".json", "yaml": ".yaml", "matlab-json": ".json", "mat": ".mat"}


def mutated_file(rng: random.Random) -> tuple[bytes, str, str]:
    """A structure file: one time in three a valid seed (so that the command's own options
    are reached), otherwise one made by a file mutator: bytes, format, note."""
    if rng.random() < 0.35:
        from .seeds import seeds

        seed = rng.choice(seeds())
        fmt = rng.choice(["json", "yaml"])
        text = seed.json if fmt == "json" else seed.yaml
        if seed.matlab and fmt == "json":
            fmt = "matlab-json"
        return text.encode("utf-8", "surrogatepass"), fmt, f"seed {seed.name}"
    gen = rng.choice(_FILE_MUTATORS)
    p = MUTATORS[gen][0](rng)
    return p.data, p.fmt, f"{gen}: {p.note}"[:160]


# ------------------------------------------------------------------ simulate


def _simulate_options(rng: random.Random) -> list[str]:
    words = ["--t", rng.choice(["0.001", "0.002", "0.005", "0.01"])]
    opts: dict[str, Callable[[], str | None]] = {
        "--t": lambda: _float(rng, ["0.001", "0.003", "1e-6"]),
        "--dt": lambda: _float(rng, ["1e-4", "5e-4", "1e-3", "2e-5"]),
        "--perturb": lambda: _float(rng, ["0", "1e-3", "0.01", "0.1"]),
        "--damping": lambda: _float(rng, ["0", "0.5", "10"]),
        "--seed": lambda: _int(rng, ["0", "1", "42"]),
        "--save-every": lambda: _int(rng, ["1", "3", "10"]),
        "--max-steps": lambda: _int(rng, ["1", "5", "10", "1000"]),
        # a large valid guard with a long run would only measure patience: hostile values
        "--max-wall": lambda: rng.choice(["0", "-1", "nan", "inf", "1e-320", "abc", "", "0.5",
                                          "-0", "1e-9"]),
        "--adaptive": lambda: None,
        "--gravity": lambda: None,
        "--json": lambda: None,
        "--core": lambda: rng.choice(_CORES),
    }
    for _ in range(rng.choice([0, 1, 1, 2, 2, 3])):
        opt = rng.choice(list(opts))
        value = opts[opt]()
        words += [opt] if value is None else [opt, value]
    if rng.random() < 0.3 and "--adaptive" not in words:
        words.append("--adaptive")
    if "--max-wall" not in words:  # a valid tiny step asks for hours: the guard stops it
        words += ["--max-wall", "5"]
    return words + member_options(rng)


def _with_json(rng: random.Random, words: list[str]) -> list[str]:
    return [*words, "--json"] if "--json" not in words and rng.random() < 0.85 else words


def gen_simulate(rng: random.Random) -> Payload:
    """``tenseg simulate BUILTIN`` with mutated options, sometimes ``-o RUN.npz``."""
    target, note = builtin(rng, mutate=0.3, names=_SIMULATED)
    words = _with_json(rng, ["simulate", *target, *_simulate_options(rng)])
    out, previous = "", False
    if rng.random() < 0.2:
        out = rng.choice(["run.npz", "run.npz", "run", "run.NPZ", "run.json"])
        words += ["-o", "{out}"]
        previous = rng.random() < 0.3
    return Payload(b"", "none", f"{note}: {' '.join(words[len(target) + 1:])}"[:200],
                   tuple(words), out, "npz" if out else "", previous)


def gen_simulate_file(rng: random.Random) -> Payload:
    """``tenseg simulate FILE`` of a mutated structure file."""
    data, fmt, note = mutated_file(rng)
    words = _with_json(rng, ["simulate", "{in}", *_simulate_options(rng)])
    return Payload(data, fmt, f"{note} | {' '.join(words[2:])}"[:240], tuple(words))


#: values of --core: the three cores and what is none of them
_CORES = ["auto", "compiled", "numpy", "numpy", "compiled", "fast", "", "COMPILED", "auto,numpy"]
#: values of a batch's level lists (--prestress-levels, --damping-levels): ordinary ones
#: and hostile ones
_LEVELS = ["1", "0.5,1,2", "0,1", "1,1,1,1", "2", "0.5,2"]
_BAD_LEVELS = ["0", "-1", "1,,2", "nan", "inf", "1e308", "a,b", ",", "1;2", "1e6",
               "0.5," * 40 + "1", "9" * 400, "", " 1 , 2 ", "1,2,"]


def gen_simulate_batch(rng: random.Random) -> Payload:
    """``tenseg simulate BUILTIN`` as a batch: --copies, --prestress-levels and
    --damping-levels mutated with the options of a single run, sometimes ``-o``."""
    target, note = builtin(rng, mutate=0.2, names=_SIMULATED)
    words = ["simulate", *target, *_simulate_options(rng)]
    if rng.random() < 0.8:  # a batch is RK4: --adaptive is refused
        words = [w for w in words if w != "--adaptive"]

    def levels() -> str:
        return rng.choice(_LEVELS if rng.random() < 0.6 else _BAD_LEVELS)

    batch = {"--copies": lambda: _int(rng, ["1", "2", "3", "8"]),
             "--prestress-levels": levels, "--damping-levels": levels}
    for flag in rng.sample(sorted(batch), rng.randint(1, 3)):
        words += [flag, batch[flag]()]
    words = _with_json(rng, words)
    out = ""
    if rng.random() < 0.2:
        out = rng.choice(["batch.npz", "batch", "batch.json"])
        words += ["-o", "{out}"]
    return Payload(b"", "none", f"{note}: {' '.join(words[len(target) + 1:])}"[:200],
                   tuple(words), out, "", False)


#: built-ins whose short simulations stay cheap (tens of ms for 100 steps)
_SIMULATED = ["regular-prism", "class1-prism", "planar-cross", "simple-planar", "six-bar-ball",
              "pinned-rod", "two-bar-unit", "dbar", "tbar", "box", "prism-tower", "c4t16",
              "snelson-tower", "michell-topology", "clothesline", "uss-box"]


# ------------------------------------------------------------------ design


@functools.cache
def _design_flags() -> dict[str, tuple[str, type]]:
    from tenseg.cli.design import DESIGN_OPTIONS

    return {dest: (flag, kind) for flag, dest, kind, _ in DESIGN_OPTIONS}


_DESIGN_ORDINARY: dict[str, list[str]] = {
    "n": ["1", "2", "3", "4"], "eps": ["0.05", "0.02", "0.1", "0.5"],
    "alpha_deg": ["15", "10", "30", "45"], "N": ["2", "3", "4"], "p": ["3", "4", "6"],
    "aspect": ["10", "5", "20"], "rings": ["1", "2", "3"], "area_ratio": ["10", "5", "100"],
    "length": ["1", "10", "0.5"], "n_max": ["5", "10", "20"], "mode": ["buckling", "yield"],
    "unit": ["box", "dbar", "tbar"], "topology": ["A", "B"], "rho": ["0.25", "0.5", "0.1"],
    "q": ["2", "4", "8"], "joint_mass": ["0.01", "0.1", "0.001"],
}


def gen_design(rng: random.Random) -> Payload:
    """``tenseg design FAMILY`` with every option of the family mutated."""
    from tenseg.design.families import FAMILIES, family_options

    flags = _design_flags()
    family = rng.choice(sorted(FAMILIES)) if rng.random() < 0.97 else rng.choice(
        ["", "Tbar", "x", "\udcff", "michel"])
    allowed = [k for k in (family_options(family) if family in FAMILIES else [])
               if k in flags]
    words = ["design", family]
    for _ in range(rng.choice([0, 1, 1, 2, 2, 3, 4])):
        key = rng.choice(allowed) if allowed and rng.random() < 0.95 else rng.choice(
            sorted(flags))
        flag, kind = flags[key]
        ordinary = _DESIGN_ORDINARY.get(key, ["1"])
        if kind is int:
            value = _int(rng, ordinary)
        elif kind is float:
            value = _float(rng, ordinary)
        else:
            value = rng.choice(ordinary) if rng.random() < 0.5 else rng.choice(TEXTS)
        words += [f"{flag}={value}"] if rng.random() < 0.1 else [flag, value]
    if rng.random() < 0.3:
        words += ["--material", material(rng)]
    if rng.random() < 0.08:
        words.append("--verify")
    if rng.random() < 0.8:
        words.append("--json")
    out, previous = "", False
    if rng.random() < 0.2:
        out = rng.choice(["design.json", "design.yaml", "design.mat", "design.txt", "design"])
        words += ["-o", "{out}"]
        previous = rng.random() < 0.3
    return Payload(b"", "none", " ".join(words)[:240], tuple(words), out,
                   "structure" if out else "", previous)


# ------------------------------------------------------------------ export

_EXPORT_OUT = {"csv": ["out.csv", "out.CSV"], "vtk": ["out.vtp"], "mjcf": ["out.xml", "out.mjcf"]}


def _export_options(rng: random.Random) -> tuple[list[str], str, str]:
    fmt = rng.choice(["csv", "vtk", "mjcf", "mjcf"])
    out = rng.choice(_EXPORT_OUT[fmt])
    words: list[str] = []
    if rng.random() < 0.15:  # the format named, the ending another
        words += ["--format", fmt]
        out = rng.choice(["out.txt", "out", "out.xml", "out.csv"])
    elif rng.random() < 0.03:
        words += ["--format", rng.choice(["stl", "", "MJCF", "vtk "])]
    check = fmt
    if fmt == "csv" and rng.random() < 0.3:
        table = rng.choice(["members", "nodes", "members", "both", ""])
        words += ["--table", table]
        check = f"csv-{table}"
    extra: dict[str, Callable[[], str | None]] = {
        "--rod-mass": lambda: _float(rng, ["1", "0.1", "1e-3", "1e-200"]),
        "--point-mass": lambda: _float(rng, ["1", "0.01", "1e-6"]),
        "--damping": lambda: _float(rng, ["0", "0.5", "10"]),
        "--timestep": lambda: _float(rng, ["1e-3", "1e-4", "0.01", "1e-6"]),
        "--integrator": lambda: rng.choice(["RK4", "Euler", "implicit", "implicitfast",
                                            "rk4", "", "x", "\udcff"]),
        "--gravity": lambda: None,
        "--actuated": lambda: None,
    }
    for _ in range(rng.choice([0, 1, 1, 2, 3])):
        opt = rng.choice(list(extra))
        value = extra[opt]()
        words += [opt] if value is None else [opt, value]
    return words + member_options(rng), out, check


def gen_export(rng: random.Random) -> Payload:
    """``tenseg export BUILTIN -o FILE`` as CSV, VTK or MJCF with mutated options."""
    target, note = builtin(rng, mutate=0.3)
    opts, out, check = _export_options(rng)
    words = ["export", *target, "-o", "{out}", *opts]
    return Payload(b"", "none", f"{note} | {' '.join(opts)}"[:240], tuple(words), out, check,
                   rng.random() < 0.2)


def gen_export_file(rng: random.Random) -> Payload:
    """``tenseg export FILE -o FILE`` of a mutated structure file."""
    data, fmt, note = mutated_file(rng)
    opts, out, check = _export_options(rng)
    words = ["export", "{in}", "-o", "{out}", *opts]
    return Payload(data, fmt, f"{note} | {' '.join(opts)}"[:240], tuple(words), out, check,
                   rng.random() < 0.2)


# ------------------------------------------------------------------ view


_VIEW_T = ["0", "-0", "-1", "nan", "inf", "1e308", "1e309", "1e-320", "abc", "", "0.001",
           "0.003", "1e-6"]


def gen_view(rng: random.Random) -> Payload:
    """``tenseg view TARGET -o out.html`` with mutated options."""
    data, fmt = b"", "none"
    if rng.random() < 0.25:
        data, fmt, note = mutated_file(rng)
        target = ["{in}"]
    else:
        target, note = builtin(rng, mutate=0.25, names=_SIMULATED)
    words = ["view", *target, "-o", "{out}"]
    opts: dict[str, Callable[[], str | None]] = {
        "--color-by": lambda: rng.choice(["kind", "force", "force-density", "Force", "",
                                          "x"]),
        "--modes": lambda: _int(rng, ["1", "2", "4", "50"]),
        "--magnify": lambda: _float(rng, ["1", "10", "1e3"]),
        "--title": lambda: rng.choice([*TEXTS, "<script>alert(1)</script>", "</html>"]),
        "--seed": lambda: _int(rng, ["0", "1"]),
    }
    for _ in range(rng.choice([0, 1, 1, 2])):
        opt = rng.choice(list(opts))
        value = opts[opt]()
        words += [opt] if value is None else [opt, value]
    if rng.random() < 0.3:  # a short simulation, its options mutated now and then
        words += ["--simulate", "--t", rng.choice(["0.001", "0.002", "0.005"])]
        sim: dict[str, Callable[[], str | None]] = {
            # view has no --max-wall: no valid value asking for minutes of simulation
            "--t": lambda: rng.choice(_VIEW_T),
            "--dt": lambda: rng.choice([v for v in FLOATS if v not in ("1e-9", "1e-12")]),
            "--perturb": lambda: _float(rng, ["0", "1e-3", "0.01"]),
            "--damping": lambda: _float(rng, ["0", "0.5"]),
            "--magnify": lambda: _float(rng, ["1", "100"]),
            "--gravity": lambda: None,
        }
        for _ in range(rng.choice([0, 1, 2])):
            opt = rng.choice(list(sim))
            value = sim[opt]()
            words += [opt] if value is None else [opt, value]
    words += member_options(rng)
    out = rng.choice(["out.html", "out.html", "out.htm", "out"])
    return Payload(data, fmt, f"{note} | {' '.join(words[len(target) + 3:])}"[:240],
                   tuple(words), out, "html", rng.random() < 0.2)


# ------------------------------------------------------------------ generate and analyze


def gen_generate(rng: random.Random) -> Payload:
    """``tenseg generate NAME`` (stdout or ``-o``) and ``tenseg analyze NAME --json`` of the
    built-ins with mutated parameters."""
    target, note = builtin(rng, mutate=0.9)
    if rng.random() < 0.5:
        words = ["analyze", *target, "--json"]
        if rng.random() < 0.2:
            words += ["--modes", _int(rng, ["1", "6", "200"])]
        return Payload(b"", "none", f"analyze {note}"[:240], tuple(words))
    words = ["generate", *target]
    out, previous = "", False
    if rng.random() < 0.4:
        out = rng.choice(["gen.json", "gen.yaml", "gen.yml", "gen.mat", "gen.txt"])
        words += ["-o", "{out}"]
        previous = rng.random() < 0.3
    return Payload(b"", "none", f"generate {note}"[:240], tuple(words), out,
                   "structure" if out else "stdout-json", previous)


# ------------------------------------------------------------------ .npz run files

#: built-ins and options of the saved runs the .npz mutations start from
_RUNS = [("regular-prism", ["--t", "0.005"]), ("planar-cross", ["--t", "0.005"]),
         ("class1-prism", ["--t", "0.003", "--gravity"]),
         ("regular-prism", ["--t", "0.003", "--adaptive"]),
         ("pinned-rod", ["--t", "0.002", "--damping", "0.5"])]


@functools.cache
def npz_seeds() -> tuple[tuple[str, bytes], ...]:
    """(target, bytes) of a few real run files written by ``tenseg simulate -o``."""
    from click.testing import CliRunner

    from tenseg.cli import main

    out = []
    with tempfile.TemporaryDirectory(prefix="tenseg-fuzz-npz-") as folder:
        for k, (target, opts) in enumerate(_RUNS):
            path = Path(folder) / f"run{k}.npz"
            result = CliRunner().invoke(main, ["simulate", target, *opts, "-o", str(path)])
            if result.exit_code != 0:
                raise RuntimeError(f"simulate {target}: {result.output}")
            out.append((target, path.read_bytes()))
    return tuple(out)


def _entries(data: bytes) -> dict[str, np.ndarray]:
    with np.load(io.BytesIO(data), allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def _savez(entries: dict[str, Any], compressed: bool = False) -> bytes:
    buf = io.BytesIO()
    (np.savez_compressed if compressed else np.savez)(buf, **entries)
    return buf.getvalue()


def _npy(arr: np.ndarray) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array(buf, arr, allow_pickle=True)
    return buf.getvalue()


def _zip(members: list[tuple[str, bytes]], compressed: bool = False) -> bytes:
    buf = io.BytesIO()
    method = zipfile.ZIP_DEFLATED if compressed else zipfile.ZIP_STORED
    with zipfile.ZipFile(buf, "w", method) as zf, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a duplicate name is one of the mutations
        for name, raw in members:
            zf.writestr(name, raw)
    return buf.getvalue()


def _members(data: bytes) -> list[tuple[str, bytes]]:
    with zipfile.ZipFile(io.BytesIO(data)) as zf:
        return [(i.filename, zf.read(i)) for i in zf.infolist()]


def _header_edit(raw: bytes, rng: random.Random) -> tuple[bytes, str]:
    """A ``.npy`` member with its header edited (shape, dtype, order, a flipped byte)."""
    hlen = struct.unpack("<H", raw[8:10])[0] if raw[6:7] == b"\x01" else \
        struct.unpack("<I", raw[8:12])[0]
    start = 10 if raw[6:7] == b"\x01" else 12
    header = raw[start:start + hlen].decode("latin-1")
    kind = rng.choice(["shape", "shape", "descr", "fortran", "flip", "garbage", "version",
                       "length"])
    if kind == "shape":
        shape = rng.choice(["(1000000000000,)", "(1000000, 1000000)", "(-1,)", "(0,)",
                            "(3, -5)", "(2**64,)", "(99999999999999999999,)", "()", "(1e3,)",
                            "(10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10,"
                            " 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10, 10)"])
        new = header[:header.index("'shape':")] + f"'shape': {shape}, }}"
    elif kind == "descr":
        d = rng.choice(["'<c16'", "'|O'", "'<i8'", "'<U5'", "'>f8'", "'<f4'", "'|b1'", "'<M8'",
                        "'|V8'", "[('a', '<f8')]", "'<f16'", "'x'", "'<U1000000000'"])
        new = header.replace(header[header.index("'descr':"):header.index(",") + 1],
                             f"'descr': {d},", 1)
    elif kind == "fortran":
        new = header.replace("'fortran_order': False", "'fortran_order': True")
    elif kind == "flip":
        b = bytearray(raw)
        k = start + rng.randrange(hlen)
        b[k] = rng.choice([ord(c) for c in "{}()[],:'\"0123456789 x\\"] + [0, 255])
        return bytes(b), f"header byte {k - start}"
    elif kind == "garbage":
        new = rng.choice(["__import__('os')", "{'descr': '<f8'}", "[1, 2]", "{" * 200,
                          "'" + "a" * 100, "{'descr': '<f8', 'fortran_order': False}"])
    elif kind == "version":
        return raw[:6] + bytes([rng.choice([0, 2, 3, 9, 255]), 0]) + raw[8:], "npy version"
    else:
        return raw[:8] + struct.pack("<H", rng.choice([0, 1, 65535, hlen + 7])) + raw[10:], \
            "header length"
    enc = new.encode("latin-1", "replace")
    pad = (-(start + len(enc) + 1)) % 64
    enc = enc + b" " * pad + b"\n"
    fmt_len = struct.pack("<H", len(enc)) if start == 10 else struct.pack("<I", len(enc))
    return raw[:8] + fmt_len + enc + raw[start + hlen:], f"header {kind}"


def _value_edit(arr: np.ndarray, rng: random.Random) -> tuple[Any, str]:
    kind = rng.choice(["text", "object", "complex", "int", "nan", "inf", "scalar", "array",
                       "empty", "shape", "bool", "huge", "negative", "float32", "3d"])
    with np.errstate(all="ignore"):
        if kind == "text":
            return np.array([str(v) for v in np.ravel(arr)[:8]] or ["x"]).reshape(-1), kind
        if kind == "object":
            return np.array([1, "x", None], dtype=object), kind
        if kind == "complex":
            return np.asarray(arr, dtype=complex) + 1j if arr.dtype.kind in "fiub" else \
                np.array([1j]), kind
        if kind == "int":
            return np.ones(arr.shape, dtype=np.int64), kind
        if kind in ("nan", "inf"):
            new = np.array(arr, dtype=float) if arr.dtype.kind in "fiub" else np.zeros(3)
            if not new.size:
                return np.float64(np.nan), kind
            new.flat[rng.randrange(new.size)] = np.nan if kind == "nan" else -np.inf
            return new, kind
        if kind == "scalar":
            return np.float64(rng.choice([1.0, 0.0, np.nan])), kind
        if kind == "array":
            return np.atleast_1d(arr).repeat(2), kind
        if kind == "empty":
            return np.zeros((0, *arr.shape[1:])), kind
        if kind == "shape":
            return np.ones((rng.randint(1, 5), rng.randint(1, 5))), kind
        if kind == "bool":
            return np.ones(arr.shape, dtype=bool), kind
        if kind == "huge":
            return (np.asarray(arr, dtype=float) if arr.dtype.kind in "fiub" else
                    np.ones(3)) * 1e308 * 10, kind
        if kind == "negative":
            return -np.abs(np.asarray(arr, dtype=float)) if arr.dtype.kind in "fiub" else \
                np.array(-1), kind
        if kind == "float32":
            return np.asarray(arr, dtype=np.float32) if arr.dtype.kind in "fiub" else \
                np.float32(1), kind
        return np.stack([np.atleast_1d(arr)] * 2, axis=-1), kind


def _bomb(inflated: int, lie: bool) -> bytes:
    """A zip with one ``times.npy`` inflating to ``inflated`` bytes (zeros after a valid
    header); with ``lie`` its directory claims 1,000 bytes."""
    body = _bomb_body(inflated)
    size = 1000 if lie else inflated
    crc = 0  # unknown without inflating: a bomb need not be honest about it
    name = b"times.npy"
    local = struct.pack("<IHHHHHIIIHH", 0x04034B50, 20, 0, 8, 0, 0, crc, len(body), size,
                        len(name), 0) + name
    central = struct.pack("<IHHHHHHIIIHHHHHII", 0x02014B50, 20, 20, 0, 8, 0, 0, crc,
                          len(body), size, len(name), 0, 0, 0, 0, 0, 0) + name
    end = struct.pack("<IHHHHIIH", 0x06054B50, 0, 0, 1, 1, len(central),
                      len(local) + len(body), 0)
    return local + body + central + end


BOMB_SIZES = (2**30 + 2**20, 2**31)


@functools.cache
def _bomb_body(inflated: int) -> bytes:
    """The deflated stream of a ``.npy`` of ``inflated`` bytes (built once per process)."""
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(header, {"descr": "<f8", "fortran_order": False,
                                                  "shape": ((inflated - 128) // 8,)})
    head = header.getvalue()
    comp = zlib.compressobj(1, zlib.DEFLATED, -15)
    parts = [comp.compress(head)]
    chunk = bytes(2**24)
    left = inflated - len(head)
    while left > 0:
        parts.append(comp.compress(chunk[:min(left, len(chunk))]))
        left -= len(chunk)
    parts.append(comp.flush())
    return b"".join(parts)


def gen_npz(rng: random.Random) -> Payload:
    """A damaged run file; ``argv`` reads it with ``tenseg view TARGET --simulation``."""
    target, data = rng.choice(npz_seeds())
    kind = rng.choice(["bytes", "bytes", "truncate", "rename", "crc", "header", "header",
                       "value", "value", "value", "missing", "extra", "many", "bomb",
                       "empty", "other", "compressed", "valid"])
    note = kind
    if kind == "bytes":
        buf = bytearray(data)
        for _ in range(rng.choice([1, 1, 2, 8])):
            k = rng.randrange(len(buf))
            if rng.random() < 0.5:
                buf[k] ^= 1 << rng.randrange(8)
            else:
                buf[k] = rng.randrange(256)
        # near the directory and the headers, where a flip matters most, half the time
        out = bytes(buf)
        if rng.random() < 0.5:
            buf = bytearray(data)
            k = rng.choice([rng.randrange(len(buf) - 200, len(buf)), rng.randrange(200)])
            buf[k] ^= 1 << rng.randrange(8)
            out = bytes(buf)
            note = f"bit flip at {k}"
    elif kind == "truncate":
        cut = rng.choice([0, 1, 4, 22, 100, rng.randrange(len(data)), len(data) - 1,
                          len(data) - 22, len(data) // 2])
        out, note = data[:cut], f"truncated at {cut}"
    elif kind == "rename":
        members = _members(data)
        k = rng.randrange(len(members))
        old = members[k][0]
        new = rng.choice(["timez.npy", old[:-4], old + ".npy", "../" + old, "/abs.npy",
                          old.upper(), "\u00e9.npy", "times.npy", "a/b.npy", "x"])
        if rng.random() < 0.5:  # the local header and the directory disagree
            b = data.replace(old.encode(), new.encode()[:len(old)].ljust(len(old), b"x"), 1)
            out, note = b, f"local name of {old}"
        else:
            members[k] = (new, members[k][1])
            out, note = _zip(members), f"member {old} renamed {new!r}"
    elif kind == "crc":
        zf = zipfile.ZipFile(io.BytesIO(data))
        info = rng.choice(zf.infolist())
        crc = bytearray(data)
        where = rng.choice(["local", "data"])
        if where == "local":
            off = info.header_offset + 14
            crc[off:off + 4] = struct.pack("<I", (info.CRC + 1) & 0xFFFFFFFF)
        else:
            off = info.header_offset + 30 + len(info.filename) + 128 + rng.randrange(
                max(1, info.compress_size - 128))
            off = min(off, len(crc) - 1)
            crc[off] ^= 0x55
        out, note = bytes(crc), f"bad CRC of {info.filename} ({where})"
    elif kind == "header":
        members = _members(data)
        k = rng.randrange(len(members))
        raw, how = _header_edit(members[k][1], rng)
        members[k] = (members[k][0], raw)
        out, note = _zip(members), f"{members[k][0]}: {how}"
    elif kind == "value":
        entries = _entries(data)
        key = rng.choice(sorted(entries))
        entries[key], how = _value_edit(entries[key], rng)
        members = [(f"{k}.npy", _npy(v)) for k, v in entries.items()]
        out, note = _zip(members, rng.random() < 0.2), f"{key}: {how}"
    elif kind == "missing":
        entries = _entries(data)
        for key in rng.sample(sorted(entries), rng.choice([1, 1, 3])):
            del entries[key]
        out, note = _savez(entries), "missing entries"
    elif kind == "extra":
        entries = _entries(data)
        entries[rng.choice(["x", "extra", "format2", "times_", "a" * 200])] = \
            rng.choice([np.ones(3), np.array("x"), np.zeros((2, 2))])
        out, note = _savez(entries), "an extra entry"
    elif kind == "many":
        entries = _entries(data)
        for k in range(rng.choice([50, 100, 10_000])):
            entries[f"x{k}"] = np.zeros(1)
        out, note = _savez(entries), f"{len(entries)} entries"
    elif kind == "bomb":
        size = rng.choice(BOMB_SIZES)
        lie = rng.random() < 0.5
        out, note = _bomb(size, lie), f"zip bomb of {size} bytes{' (lying)' if lie else ''}"
    elif kind == "empty":
        out, note = rng.choice([b"", b"PK", b"PK\x05\x06" + bytes(18), b"\x00" * 100]), "empty"
    elif kind == "other":
        choice = rng.choice(["npy", "json", "random", "zip-text", "npz-plain"])
        if choice == "npy":
            out = _npy(np.ones(3))
        elif choice == "json":
            out = b'{"format": "tenseg/1"}'
        elif choice == "random":
            out = rng.randbytes(rng.randint(1, 2000))
        elif choice == "zip-text":
            out = _zip([("readme.txt", b"hello")])
        else:
            out = _savez({"a": np.ones(3)})
        note = f"not a run: {choice}"
    elif kind == "compressed":
        out, note = _savez(_entries(data), compressed=True), "savez_compressed"
    else:
        out, note = data, "unchanged"
    words = ("view", target, "--simulation", "{in}", "-o", "{out}")
    return Payload(out, "npz", f"{target} run: {note}"[:200], words, "out.html", "html")


#: short runs only: --t of a few steps, the hostile values refused before any step
_CONTROL_T = ["0.002", "0.005", "0.01", "0", "-1", "nan", "inf", "1e308", "1e309", "abc", ""]
_CONTROL_OPTIONS: dict[str, list[str]] = {
    "--delta": ["0.15", "1", "0", "-1", "nan", "inf", "1e308", "abc"],
    "--norm": ["1", "2", "inf", "3", "0", "", "x", "-inf"],
    "--u-min": ["0", "0.01", "-1", "nan", "1e308", "abc"],
    "--dt": ["1e-3", "5e-4", "0", "-1e-3", "1e-300", "nan", "abc"],
    "--band": ["0", "1e-3", "0.5", "0.6", "-1", "nan"],
    "--on-infeasible": ["raise", "hold", "passive", "x", ""],
    "--weights": ["1,1,1.5", "1,0,1", "-1,1,1", "1,1", "a,b,c", "1,1,1.5,1,1,1.5", "nan,1,1"],
    "--strings": ["9", "12", "10", "0", "-1", "abc"],
    "--save-every": ["1", "10", "0", "-1", "1e9", "abc"],
}


def gen_control(rng: random.Random) -> Payload:
    """``tenseg control ex6.1|ex6.2`` (Chapter 6) with mutated options and short runs."""
    target = rng.choice(["ex6.1", "ex6.2", "ex6.2", "ex6.3", "prism"])
    words = ["control", target, "--t", rng.choice(_CONTROL_T)]
    for flag in rng.sample(sorted(_CONTROL_OPTIONS), rng.randint(0, 4)):
        words += [flag, rng.choice(_CONTROL_OPTIONS[flag])]
    if rng.random() < 0.2:
        words.append("--adaptive")
    words = _with_json(rng, words)
    return Payload(b"", "none", " ".join(words[1:])[:200], tuple(words))


#: built-ins whose form-finding and nonlinear statics stay cheap (small sizes, SMALL)
_FORMFOUND = ["regular-prism", "six-bar-ball", "tensegrity-sphere", "geiger-dome",
              "tensegrity-grid", "prism-tower", "planar-cross", "dbar", "tbar", "snelson-tower",
              "clothesline", "c4t16"]
#: (ordinary values, hostile values) of each option; a value is hostile one time in four
_FORMFIND_OPTIONS: dict[str, tuple[list[str], list[str]]] = {
    "--method": (["fdm", "afdm", "dr"], ["x", "", "FDM"]),
    "--shape": (["reference", "canonical"], ["x", ""]),
    "--tol": (["1e-10", "1e-6", "1e-12"], ["1e-14", "1e-300", "0", "1", "-1", "nan", "inf",
                                           "abc"]),
    "--max-iterations": (["50", "500", "2000"], ["1", "2", "0", "-1", "10000000", "1e9",
                                                 "abc"]),
}


def _pick(rng: random.Random, values: tuple[list[str], list[str]]) -> str:
    return rng.choice(values[0] if rng.random() < 0.75 else values[1])


def _formfind_target(rng: random.Random) -> tuple[list[str], bytes, str, str]:
    if rng.random() < 0.25:
        data, fmt, note = mutated_file(rng)
        return ["{in}"], data, fmt, note
    target, note = builtin(rng, mutate=0.25, names=_FORMFOUND)
    return target, b"", "none", note


def gen_formfind(rng: random.Random) -> Payload:
    """``tenseg formfind TARGET`` with mutated methods and options, sometimes ``-o FILE``."""
    target, data, fmt, note = _formfind_target(rng)
    words = ["formfind", *target]
    for flag in rng.sample(sorted(_FORMFIND_OPTIONS), rng.randint(0, 3)):
        words += [flag, _pick(rng, _FORMFIND_OPTIONS[flag])]
    words += member_options(rng) if rng.random() < 0.3 else []
    out, previous = "", False
    if rng.random() < 0.25:
        out = rng.choice(["shape.json", "shape.json", "shape.yaml", "shape.txt", "shape"])
        words += ["-o", "{out}"]
        previous = rng.random() < 0.3
    words = _with_json(rng, words)
    return Payload(data, fmt, f"{note} | {' '.join(words[len(target) + 1:])}"[:240],
                   tuple(words), out, "structure" if out else "", previous)


_LOAD_NODES = (["3", "4", "5"], ["0", "-1", "99", "x", ""])
_LOAD_FORCES = (["0,0,-10", "0,0,-1e3", "0.3,0,-1", "1,0,0"],
                ["0,0", "0,0,0,0", "nan,0,0", "inf,0,0", "1e308,0,0", "0,0,-1e9", "a,b,c", ""])
_REST = (["0.98", "1.02", "0.9"], ["1.5", "5", "1e-9", "0", "-1", "nan", "inf", "1e308", "x"])
_SOLVE_OPTIONS: dict[str, tuple[list[str], list[str]]] = {
    "--steps": (["1", "3", "10", "20"], ["0", "-1", "10001", "abc"]),
    "--method": (["newton", "arc-length"], ["x", ""]),
}


def _solve_options(rng: random.Random) -> list[str]:
    words: list[str] = []
    if rng.random() < 0.8:  # the base held, so that loads need not balance
        for node in ["0", "1", "2"]:
            words += ["--fix", node]
    if rng.random() < 0.1:
        words += ["--fix", rng.choice(["-1", "99", "x", "1e3"])]
    for _ in range(rng.choice([0, 1, 1, 2])):
        words += ["--load", f"{_pick(rng, _LOAD_NODES)}:{_pick(rng, _LOAD_FORCES)}"]
    for _ in range(rng.choice([0, 0, 1, 2])):
        member = rng.choice(["9", "10", "11"] if rng.random() < 0.75 else ["0", "99", "-1"])
        words += ["--rest-length", f"{member}:{_pick(rng, _REST)}"]
    for flag in rng.sample(sorted(_SOLVE_OPTIONS), rng.randint(0, 2)):
        words += [flag, _pick(rng, _SOLVE_OPTIONS[flag])]
    if rng.random() < 0.15:
        words.append("--rigid-bars")
    return words + (member_options(rng) if rng.random() < 0.3 else [])


def gen_solve(rng: random.Random) -> Payload:
    """``tenseg solve TARGET`` with mutated loads, rest lengths, supports and options."""
    target, data, fmt, note = _formfind_target(rng)
    words = _with_json(rng, ["solve", *target, *_solve_options(rng)])
    return Payload(data, fmt, f"{note} | {' '.join(words[len(target) + 1:])}"[:240],
                   tuple(words))


# ------------------------------------------------------------------ the table

#: name -> (generator, weight in a run); the weights follow the measured cost of a case
#: (docs/reliability.md: a 10^5 run in about half an hour on two workers)
COMMANDS: dict[str, tuple[Callable[[random.Random], Payload], float]] = {
    "simulate": (gen_simulate, 0.5),
    "simulate-file": (gen_simulate_file, 0.3),
    "simulate-batch": (gen_simulate_batch, 0.3),
    "design": (gen_design, 0.8),
    "export": (gen_export, 0.5),
    "export-file": (gen_export_file, 0.3),
    "view": (gen_view, 0.3),
    "npz": (gen_npz, 0.8),
    "generate": (gen_generate, 0.5),
    "control": (gen_control, 0.3),
    "formfind": (gen_formfind, 0.3),
    "solve": (gen_solve, 0.3),
}

#: generator -> surface of the summary table (the file generators: "api" or "analyze-file"
#: by how the case reads the file)
SURFACE_OF = {"simulate": "simulate", "simulate-file": "simulate",
              "simulate-batch": "simulate", "design": "design",
              "export": "export", "export-file": "export", "view": "view", "npz": "npz",
              "generate": "generate", "control": "control", "formfind": "formfind",
              "solve": "solve"}
SURFACES = ("api", "analyze-file", "simulate", "design", "export", "view", "npz", "generate",
            "control", "formfind", "solve")


def make_command(generator: str, index: int, run_seed: int) -> Payload:
    """The payload of case ``index`` of a command generator in the run ``run_seed``."""
    rng = random.Random(f"{run_seed}:{generator}:{index}")
    return COMMANDS[generator][0](rng)
