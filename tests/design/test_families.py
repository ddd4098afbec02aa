"""The family records (tenseg.design.family) and the registry built from them (families)."""

from __future__ import annotations

import inspect

import pytest

from tenseg import StructureError
from tenseg.design import FAMILIES, Family, design, verify_design
from tenseg.design.families import design_function, family_options, work_cost
from tenseg.design.verification import check_options
from tenseg.resources import pipeline_cost
from tenseg.topologies import GENERATORS


def test_the_registry_holds_one_record_per_family_under_its_name():
    assert list(FAMILIES) == ["tbar", "dbar", "box", "prism", "prism-column", "plate",
                              "clothesline", "michell"]
    for name, record in FAMILIES.items():
        assert isinstance(record, Family) and record.name == name
        assert record.summary and record.design.__name__.endswith("_design")
        assert record.check is not None and record.check.__name__.startswith("check_")
        # the record is its family module's FAMILY, next to the design and the check
        module = inspect.getmodule(record.design)
        assert module is not None and module.FAMILY is record  # type: ignore[attr-defined]
        assert inspect.getmodule(record.check) is module


def test_the_registry_cannot_be_changed():
    with pytest.raises(TypeError):
        FAMILIES["nope"] = FAMILIES["tbar"]  # type: ignore[index]


def test_every_generator_is_a_registered_topology():
    funcs = {g.func for g in GENERATORS.values()}
    for record in FAMILIES.values():
        assert record.generator in funcs, record.name


def test_the_options_come_from_the_signatures():
    for name, record in FAMILIES.items():
        params = inspect.signature(record.design).parameters
        assert record.options == tuple(params)
        assert family_options(name) == list(params)
        assert design_function(name) is record.design
        assert check_options(name) == list(inspect.signature(record.check).parameters)
    assert check_options("nope") == []


def test_work_cost_sets_the_memory_per_member_of_the_family():
    for name, record in FAMILIES.items():
        with work_cost(name):
            assert pipeline_cost({}) == (record.work_bytes_per_member,
                                         "to build, solve and size")
    with work_cost("nope"):
        assert pipeline_cost({})[0] == 5000.0
    assert FAMILIES["plate"].work_bytes_per_member > FAMILIES["tbar"].work_bytes_per_member


def test_unknown_names_and_options_are_named():
    with pytest.raises(StructureError, match=r"no design family 'nope'; known: tbar, dbar, box"):
        design("nope")
    with pytest.raises(StructureError, match="no design check 'nope'; known: box, clothesline"):
        verify_design("nope")
    with pytest.raises(StructureError, match="design tbar has no option --zz-top; its options: "
                                             "--n, --alpha-deg"):
        design("tbar", zz_top=1)


def test_run_and_verify_are_design_and_verify_design():
    record = FAMILIES["tbar"]
    assert record.run(n=2, build=False).to_dict() == design("tbar", n=2, build=False).to_dict()
    seen: list[str] = []
    check = record.verify(n=2, progress=seen.append)
    assert check.agrees and seen[0] == "build" and seen[-1] == "compare"


def test_the_figure_is_the_designs():
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = FAMILIES["dbar"].plot(n=2, build=False)
    assert ax.get_title().startswith("dbar: mu_n")
    plt.close(ax.figure)


#: The formula modules whose every name each family module exports.
CLOSED_FORMS = {"tbar": ("tbar", "tbar_complexity"), "dbar": ("dbar",),
                "selfsimilar": ("selfsimilar",), "prism": ("prism",), "column": ("column",),
                "plate": ("plate",), "clothesline": ("clothesline",),
                "michell": ("michell", "michell_volume")}


def test_every_family_module_exports_the_closed_forms_of_its_family():
    import importlib

    import tenseg.design

    for family, homes in CLOSED_FORMS.items():
        module = getattr(tenseg.design, family)
        assert inspect.ismodule(module) and module.FAMILY in FAMILIES.values()
        for home in homes:
            formulas = importlib.import_module(f"tenseg.formulas.{home}")
            missing = [name for name in formulas.__all__ if name not in module.__all__
                       or getattr(module, name) is not getattr(formulas, name)]
            assert missing == [], f"tenseg.design.{family} lacks {missing}"


def test_the_formulas_import_neither_the_designs_nor_the_generators():
    import layers

    wrong = [f"{i.module}:{i.line} imports {i.target}" for i in layers.imports()
             if i.source_unit == "tenseg.formulas"
             and i.target_unit in ("tenseg.design", "tenseg.topologies")]
    assert wrong == []


def test_importing_the_design_package_loads_no_scipy():
    # the designs import the statics (SciPy) only when they solve a structure
    import subprocess
    import sys

    code = "import sys, tenseg.design; print(sorted({m.split('.')[0] for m in sys.modules}))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=120).stdout
    assert "'scipy'" not in out and "'tenseg'" in out
