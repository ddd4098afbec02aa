"""Check once at the edge, then pass arrays (issue 19): the statics do not climb back.

A public statics function checks its structure once (``as_structure``) and takes
its resolved data once (``Structure.resolved()``); its stages then work on the
:class:`~tenseg.resolved.ResolvedStructure`, never entering ``structure.py``
again.  Counted with ``sys.setprofile``: every call of a function defined in
``tenseg/structure.py`` during one analysis.
"""

from __future__ import annotations

import sys
from collections import Counter

import pytest

from tenseg import structure as structure_module
from tenseg.statics import prestress, self_stress, stability
from tenseg.topologies import planar_cross, prism_tower, regular_prism

ANALYSES = {"prestress": prestress, "self_stress": self_stress, "stability": stability}
GENERATORS = {"planar_cross": planar_cross, "regular_prism": regular_prism,
              "prism_tower": lambda: prism_tower(n=3)}


def _entries(call) -> Counter:
    """The functions of tenseg/structure.py entered during ``call()``, with their counts."""
    seen: Counter = Counter()
    path = structure_module.__file__

    def profile(frame, event, arg):
        if event == "call" and frame.f_code.co_filename == path:
            seen[frame.f_code.co_name] += 1

    previous = sys.getprofile()
    sys.setprofile(profile)
    try:
        call()
    finally:
        sys.setprofile(previous)
    return seen


def _structure(generator: str):
    # stiffnesses for the stability test; a fresh object: nothing resolved or cached yet
    return GENERATORS[generator]().with_stiffness(bars=100.0, strings=50.0)


@pytest.mark.parametrize("generator", sorted(GENERATORS))
@pytest.mark.parametrize("analysis", sorted(ANALYSES))
def test_one_analysis_checks_its_structure_once(analysis, generator):
    s = _structure(generator)
    seen = _entries(lambda: ANALYSES[analysis](s))
    # before: prestress entered as_structure/derived 13 times, stability 7, self_stress 6
    assert seen["as_structure"] + seen["derived"] <= 2, seen
    assert seen["as_structure"] == 1, seen
    assert seen["resolved"] == 1, seen


@pytest.mark.parametrize("analysis", sorted(ANALYSES))
def test_a_resolved_structure_is_not_entered_again(analysis):
    s = _structure("prism_tower")
    s.resolved()
    seen = _entries(lambda: ANALYSES[analysis](s))
    # the check, the resolved data, and (prestress) the count of members it refuses at 0
    assert set(seen) <= {"as_structure", "resolved", "n_members"}, seen
    assert sum(seen.values()) <= 3, seen


def test_the_analyses_of_a_structure_share_its_resolved_data_and_geometry_cache():
    s = _structure("prism_tower")
    data = s.resolved()
    prestress(s)
    assert s.resolved() is data
    # the self-stress prestress computed is the one self_stress returns
    assert self_stress(s) is data.cache["self_stress:auto:None:True"]
    # a copy with other force densities resolves its own, sharing the geometry cache
    copy = s.with_force_density(2 * s.force_density)
    assert copy.resolved() is not data
    assert copy.resolved().cache is data.cache
    assert self_stress(copy) is self_stress(s)
