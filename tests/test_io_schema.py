"""The numpy validator against the published JSON Schema: on valid and invalid documents,
tenseg.io.validate.schema_problems and jsonschema (tenseg.io.validate_with_schema) give the
same problems at the same paths, with the same words."""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from importlib import resources
from typing import Any

import jsonschema
import numpy as np
import pytest

import tenseg.io as tio
import test_io
import test_io_members
from tenseg import FileFormatError
from tenseg.io.validate import MATERIAL_PROPERTIES, PROPERTIES, REQUIRED, schema_problems
from tenseg.topologies import GENERATORS


def _doc(structure) -> dict:
    return json.loads(tio.dumps(structure))


VALID: dict[str, Callable[[], Any]] = {
    f"generator {name}": (lambda name=name: _doc(GENERATORS[name]())) for name in GENERATORS}
VALID["loaded prism with metadata"] = lambda: json.loads(tio.dumps(
    test_io.loaded_prism(), metadata={"name": "p", "description": "d", "x-any": {"k": [1]}}))
VALID["dim as 3.0 and indices as floats"] = lambda: {**_doc(GENERATORS["prism"]()), "dim": 3.0,
                                                     "bars": [[0.0, 4], [1, 5.0], [2, 3]]}
VALID["sections and materials"] = lambda: _doc(test_io_members.steel_prism())
VALID["rollers in 3-D"] = lambda: _doc(test_io_members.rollers_3d())
VALID["rollers in 2-D"] = lambda: _doc(test_io_members.rollers_2d())
VALID["roller spellings, per-member sections"] = lambda: {
    **_doc(GENERATORS["prism"]()),
    "supports": [[0, "xyz"], {"node": 1, "normal": [0, 0, 1]}, {"node": 2.0, "line": [1, 1, 0]},
                 {"node": 3, "fixed": [[1, 0, 0], [0, 1.0, 1]]}, [3, "z"]],
    "sections": {"bars": {"radius": [0.01, 0.02, 0.03], "inner_radius": 0},
                 "strings": {"radius": 0.001, "inner_radius": [0.0] * 8 + [0.0005]}}}
VALID["sections of one group"] = lambda: {
    **_doc(GENERATORS["cross"]()), "sections": {"bars": {"radius": 1}, "strings": {"radius": 1}}}


def _cross() -> dict:
    return _doc(GENERATORS["cross"]())


def _with(**changes) -> dict:
    doc = _cross()
    doc.update(changes)
    return doc


MORE_INVALID: dict[str, Callable[[], Any]] = {
    "not a mapping": lambda: [1, 2],
    "nodes not a list": lambda: _with(nodes="abc"),
    "node not a list": lambda: _with(nodes=[[0, 0], 5, [1, 1], [2, 0]]),
    "node too short with text": lambda: _with(nodes=[[0, 0], ["a"], [1, 1], [2, 0]]),
    "node too long with bool": lambda: _with(nodes=[[0, 0], [1, 1, 1, True], [1, 1], [2, 0]]),
    "bool coordinate": lambda: _with(nodes=[[0, 0], [True, 1], [1, 1], [2, 0]]),
    "pair too long with bad items": lambda: _with(bars=[[-1, "a", "b"], [1, 3]]),
    "pair empty": lambda: _with(bars=[[], [1, 3]]),
    "fractional index": lambda: _with(bars=[[0.5, 2], [1, 3]]),
    "negative fractional index": lambda: _with(bars=[[-1.5, 2], [1, 3]]),
    "member a mapping": lambda: _with(strings=[{"i": 0}, [1, 2], [2, 3], [3, 0]]),
    "bars a number": lambda: _with(bars=7),
    "dim bool": lambda: _with(dim=True),
    "dim list": lambda: _with(dim=[2]),
    "dim float 2.5": lambda: _with(dim=2.5),
    "format wrong": lambda: _with(format="tenseg/2"),
    "name not text": lambda: _with(name=5, description=["x"]),
    "supports not a list": lambda: _with(supports={"0": "x"}),
    "support row not a list": lambda: _with(supports=[5]),
    "support too long": lambda: _with(supports=[[0, "x", "y"]]),
    "support letters not text": lambda: _with(supports=[[-1, 3]]),
    "support letters empty": lambda: _with(supports=[[0, ""]]),
    # "$" matches before a final newline: the schema accepts this; the loader does not
    "support letters newline": lambda: _with(supports=[[0, "x\n"]]),
    "loads row short": lambda: _with(loads=[[0]]),
    "load force not a list": lambda: _with(loads=[[0, 1.0]]),
    "load force long with text": lambda: _with(loads=[[1.5, [1, 2, 3, "a"]]]),
    "force density text": lambda: _with(force_density=[1, "1e-5", None, 2, 3, 4]),
    "force density not a list": lambda: _with(force_density=1.0),
    "stiffness text": lambda: _with(bar_stiffness="1e3", string_stiffness=[1, -2, 0, 3]),
    "stiffness negative": lambda: _with(bar_stiffness=-1, string_stiffness=None),
    "rest length": lambda: _with(rest_length=[1, 0, -1, float("-inf"), 2, True]),
    "mass": lambda: _with(mass=[0, -0.5, 1, 2, 3, "4"]),
    "materials not a mapping": lambda: _with(materials=[1], member_materials=[None] * 6),
    "material not a mapping": lambda: _with(materials={"a": 1}, member_materials=[None] * 6),
    "material values": lambda: _with(materials={"a": {"density": 0, "youngs_modulus": "x",
                                                      "yield_strength": -1, "colour": 1}},
                                     member_materials=[None] * 6),
    "member materials": lambda: _with(member_materials=[None, "a", 3, True, [], {}]),
    "names": lambda: _with(node_names=["a", 1, None, "d"], bar_names="ab"),
    "unknown and missing keys": lambda: {k: v for k, v in _with(forse_density=[],
                                                                    nods=1).items()
                                         if k not in ("dim", "strings")},
    "many bad members": lambda: {**_doc(GENERATORS["tower"](n=30)),
                                 "strings": [[-1, j] for j in range(200)]},
    "roller of bad types": lambda: _with(supports=[{"node": True, "normal": "a", "fixed": 5}]),
    "roller fixed rows mixed": lambda: _with(supports=[
        {"node": 0, "fixed": [[1, 0], [1], "a", [0, 1, 2, 3], [1, "b"]]}]),
    "roller without node, unknown keys": lambda: _with(supports=[{"plane": [1, 0], "x-a": 1}]),
    "roller line short, node fractional": lambda: _with(supports=[{"node": 0.5, "line": [1]}]),
    "roller among bad pairs": lambda: _with(supports=[[0], {"node": 0}, 5, [1, {"normal": [1]}],
                                                      {"node": -2, "line": [1, "2"]}]),
    "roller empty object": lambda: _with(supports=[{}]),
    "sections groups bad": lambda: _with(sections={
        "bars": 5, "strings": {"radius": [1, -1, "a", True], "inner_radius": [-1, "0"],
                               "colour": 1}}),
    "sections scalars bad": lambda: _with(sections={"bars": {"radius": 0, "inner_radius": "0.1"},
                                                    "strings": {"radius": None}}),
    "sections inner bool, radius list of lists": lambda: _with(sections={
        "bars": {"radius": [[1]], "inner_radius": True}}),
    "sections with an x- key": lambda: _with(sections={"x-note": 1, "bars": {}}),
    "sections null": lambda: _with(sections=None),
}


def _invalid() -> dict[str, Callable[[], Any]]:
    cases: dict[str, Callable[[], Any]] = {f"test_io {name}": make
                                           for name, (make, _) in test_io.BAD.items()}
    cases.update({f"test_io_members {name}": make
                  for name, (make, _, _) in test_io_members.BAD.items()})
    cases.update(MORE_INVALID)
    return cases


INVALID = _invalid()


def _schema_verdict(doc) -> list[tuple[str, str]]:
    return tio.validate_with_schema(doc)


@pytest.mark.parametrize("case", VALID)
def test_valid_documents(case: str) -> None:
    doc = VALID[case]()
    jsonschema.Draft202012Validator(tio.schema()).validate(doc)
    assert schema_problems(doc) == [] == _schema_verdict(doc)
    tio.from_dict(doc)


@pytest.mark.parametrize("case", INVALID)
def test_invalid_documents_agree_with_the_schema(case: str) -> None:
    doc = INVALID[case]()
    original = copy.deepcopy(doc) if not isinstance(doc, dict) or "x-data" not in doc else None
    expected = _schema_verdict(doc)
    got = schema_problems(doc)
    assert got == expected
    if original is not None:  # neither checker changes the document (NaN != NaN: skipped)
        assert doc == original
    valid = jsonschema.Draft202012Validator(tio.schema()).is_valid(doc)
    assert valid == (not got)


def test_every_rule_of_the_schema_is_exercised_invalid() -> None:
    """The invalid set breaks the schema itself, not only the checks after it."""
    valid = [case for case, make in MORE_INVALID.items() if not schema_problems(make())]
    assert valid == ["support letters newline"]
    with pytest.raises(FileFormatError, match="has no coordinate"):
        tio.from_dict(MORE_INVALID["support letters newline"]())
    many = schema_problems(MORE_INVALID["many bad members"]())
    assert len(many) == 200 and many[0] == ("strings/0/0", "-1 is less than the minimum of 0")


def test_key_lists_follow_the_schema_file() -> None:
    sch = tio.schema()
    assert tuple(sch["properties"]) == PROPERTIES
    assert tuple(sch["required"]) == REQUIRED
    material = sch["$defs"]["material"]
    assert tuple(material["properties"]) == tuple(material["required"]) == MATERIAL_PROPERTIES
    text = resources.files("tenseg").joinpath("schemas/tenseg-1.schema.json").read_text("utf-8")
    assert json.loads(text) == sch
    jsonschema.Draft202012Validator.check_schema(sch)


def test_numpy_scalars_are_judged_like_the_schema() -> None:
    """numpy floats are numbers for both; numpy ints are numbers but not JSON integers."""
    doc = _cross()
    doc["nodes"][1] = [np.float64(0.5), 1.0]
    doc["bars"][0] = [np.int64(0), 2]
    assert schema_problems(doc) == _schema_verdict(doc) == [
        ("bars/0/0", "np.int64(0) is not of type 'integer'")]
