"""The size cap shared by the self-similar generators (tenseg.validation.check_order)."""

import pytest

from tenseg.errors import StructureError
from tenseg.topologies import GENERATORS
from tenseg.validation import MAX_BARS


@pytest.mark.parametrize(("name", "kw", "bars"), [
    ("tbar", {"N": 2}, lambda n: 3 * 2**n - 2),
    ("tbar", {"N": 5}, lambda n: 6 * 2**n - 5),
    ("dbar", {"N": 2}, lambda n: 4**n),
    ("dbar", {"N": 3}, lambda n: 6**n),
])
def test_order_cap_is_the_largest_order_within_the_bar_limit(name, kw, bars):
    """The cap refuses exactly the orders above MAX_BARS bars; its message gives the
    largest admissible order (the count formulas are checked on small built orders)."""
    for n in (1, 2, 3):
        assert GENERATORS[name](n=n, **kw).n_bars == bars(n)
    n_max = max(n for n in range(1, 40) if bars(n) <= MAX_BARS)
    with pytest.raises(StructureError, match=f"n must be at most {n_max} "):
        GENERATORS[name](n=n_max + 1, **kw)


def test_the_cap_is_two_million_bars():
    """The planar T-Bar (3 2^n - 2 bars) is capped at n = 19: 1,572,862 bars, while n = 20
    would have 3,145,726 > 2,000,000."""
    assert MAX_BARS == 2_000_000
    with pytest.raises(StructureError, match="n must be at most 19 "):
        GENERATORS["tbar"](n=60)
