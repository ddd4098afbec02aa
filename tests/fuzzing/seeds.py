"""Valid documents the mutation-based generators start from.

Every seed is a small structure, so that whatever of a mutation still loads is analysed
in milliseconds: the built-in generators (``tenseg.topologies.GENERATORS``) with small
parameters, the files under ``tests/data`` and ``examples/data``, and one document that
sets every optional key of the format (rollers, sections, materials, loads, names,
metadata), so that every branch of the loader is a mutation away.
"""

from __future__ import annotations

import copy
import functools
import io
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import tenseg
import tenseg.io as tio
from tenseg.topologies import GENERATORS

ROOT = Path(__file__).resolve().parents[2]

#: generator name -> command-line parameters that keep the structure small
SMALL: dict[str, dict[str, Any]] = {
    "prism": {"p": 3},
    "class1-prism": {},
    "ball": {},
    "cross": {},
    "simple": {},
    "two-bar-unit": {},
    "pinned-rod": {},
    "clothesline": {},
    "box": {},
    "c4t16": {},
    "dbar": {"n": 1},
    "tbar": {"n": 1},
    "tower": {"n": 2},
    "snelson-tower": {"n": 2},
    "michell": {"q": 2},
    "column": {"n": 1},
    "uss-box": {},
    "uss-dbar": {"n": 2},
    "uss-tbar": {"n": 2},
    "tbar-constant-width": {"n": 1},
    "plate": {"rings": 1},
}

#: A document with every optional key of the format (the file-format page's prism,
#: extended with loads, rest lengths, masses, names and metadata).
FULL_DOCUMENT: dict[str, Any] = {
    "format": "tenseg/1",
    "name": "full prism",
    "description": "every optional key",
    "x-origin": {"by": "fuzz seeds", "tags": ["a", "b"]},
    "dim": 3,
    "nodes": [[1, 0, 0], [-0.5, 0.866, 0], [-0.5, -0.866, 0],
              [0.5, 0.866, 1], [-1, 0, 1], [0.5, -0.866, 1]],
    "bars": [[0, 4], [1, 5], [2, 3]],
    "strings": [[0, 1], [1, 2], [2, 0], [3, 4], [4, 5], [5, 3], [0, 3], [1, 4], [2, 5]],
    "supports": [[0, "xyz"], {"node": 1, "normal": [1, 1, 0]},
                 {"node": 2, "line": [0, 1, 1]}, {"node": 3, "fixed": [[0, 0, 1]]}],
    "loads": [[4, [0.0, 0.0, -1.0]], [5, [0.1, 0.0, -1.0]]],
    "mass": [1.0, 1.0, 1.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1],
    "materials": {"steel": {"density": 7862.0, "youngs_modulus": 2.06e11,
                            "yield_strength": 6.9e8}},
    "member_materials": ["steel"] * 11 + [None],
    "sections": {"bars": {"radius": 0.012, "inner_radius": 0.01},
                 "strings": {"radius": [0.002, 0.002, 0.002, 0.002, 0.002, 0.002,
                                        0.001, 0.001, 0.001]}},
    "node_names": ["a", "b", "c", "d", "e", "f"],
    "bar_names": ["b0", "b1", "b2"],
    "string_names": [f"s{k}" for k in range(9)],
}

#: The same prism with force densities, stiffnesses and rest lengths instead of materials.
ELASTIC_DOCUMENT: dict[str, Any] = {
    "format": "tenseg/1",
    "dim": 3,
    "nodes": FULL_DOCUMENT["nodes"],
    "bars": FULL_DOCUMENT["bars"],
    "strings": FULL_DOCUMENT["strings"],
    "supports": [[0, "xyz"], [1, "yz"], [2, "z"]],
    "force_density": [-1.0] * 3 + [0.5] * 9,
    "bar_stiffness": 100.0,
    "string_stiffness": [10.0] * 9,
}


@dataclass(frozen=True)
class Seed:
    """One valid document: its name, the parsed document and its JSON and YAML texts."""

    name: str
    doc: dict[str, Any]
    json: str
    yaml: str
    matlab: bool = False  # a document in the MATLAB convention (N, C_b, ...)


def _from_structure(name: str, s: tenseg.Structure) -> Seed:
    text = tio.dumps(s, "json")
    return Seed(name, json.loads(text), text, tio.dumps(s, "yaml"))


def _from_doc(name: str, doc: dict[str, Any], matlab: bool = False) -> Seed:
    import yaml

    text = json.dumps(doc, indent=1)
    return Seed(name, copy.deepcopy(doc), text, yaml.safe_dump(doc, sort_keys=False), matlab)


@functools.cache
def seeds() -> tuple[Seed, ...]:
    """Every seed document (built once per process)."""
    out = [_from_structure(f"gen:{name}", GENERATORS[name](**params))
           for name, params in SMALL.items() if name in GENERATORS]
    out.append(_from_doc("full", FULL_DOCUMENT))
    out.append(_from_doc("elastic", ELASTIC_DOCUMENT))
    for folder in ("tests/data", "examples/data"):
        for path in sorted((ROOT / folder).glob("*.json")):
            doc = json.loads(path.read_text())
            out.append(_from_doc(f"file:{path.name}", doc, matlab="format" not in doc))
    for path in sorted((ROOT / "tests/data").glob("*.yaml")):
        import yaml

        doc = yaml.safe_load(path.read_text())
        out.append(_from_doc(f"file:{path.name}", doc, matlab="format" not in doc))
    # the MATLAB convention of a few generated structures, as JSON documents
    for name in ("prism", "cross", "tower"):
        s = GENERATORS[name](**SMALL[name])
        mdoc = tio.to_matlab_dict(s, dense=True)
        out.append(_from_doc(f"matlab:{name}", _plain(mdoc), matlab=True))
    return tuple(out)


def _plain(value: Any) -> Any:
    """numpy arrays and scalars as JSON lists and numbers."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


@functools.cache
def mat_seeds() -> tuple[tuple[str, dict[str, Any], bytes], ...]:
    """(name, workspace variables, ``.mat`` bytes) of a few structures (``scipy.io.savemat``)."""
    import scipy.io

    out = []
    for name in ("prism", "cross", "tower", "simple", "dbar"):
        s = GENERATORS[name](**SMALL[name])
        for connectivity in ("matrix", "index"):
            d = tio.to_matlab_dict(s, dense=True, connectivity=connectivity)
            buf = io.BytesIO()
            scipy.io.savemat(buf, d)
            out.append((f"mat:{name}:{connectivity}", d, buf.getvalue()))
    return tuple(out)
