"""The integer search of optimal complexity (tenseg.formulas.complexity)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tenseg import StructureError
from tenseg.design import optimal_complexity


def test_true_integer_optimum_and_local_minima():
    # a curve with a local minimum at n = 3 and the global one at n = 9
    mu = {1: 1.0, 2: 0.8, 3: 0.7, 4: 0.75, 5: 0.72, 6: 0.6, 7: 0.5, 8: 0.45, 9: 0.44, 10: 0.5}
    c = optimal_complexity(lambda n: np.array([mu[int(k)] for k in n]), n_max=10)
    assert (c.optimal_n, c.optimal_mass_ratio) == (9, 0.44)
    assert c.local_minima.tolist() == [3, 9]
    assert c.at(4) == 0.75 and c.table()[0] == (1, 1.0)


def test_limit_caps_the_optimum():
    c = optimal_complexity(lambda n: 1.0 / n, n_max=20, limit_n=7, limit_reason="yield (3.26)",
                           formula="(test)")
    assert c.optimal_n == 7 and c.limit_n == 7 and c.limit_reason == "yield (3.26)"
    data = json.loads(c.to_json())
    assert data["curve"][0] == [1, 1.0] and data["optimal_n"] == 7
    # the limit only caps: a limit beyond the range changes nothing
    assert optimal_complexity(lambda n: 1.0 / n, n_max=5, limit_n=50).optimal_n == 5


def test_bad_curves_and_ranges_are_refused():
    with pytest.raises(StructureError, match="n_max"):
        optimal_complexity(lambda n: n * 1.0, n_max=0)
    with pytest.raises(StructureError, match="mass ratio at n = 2 is"):
        optimal_complexity(lambda n: np.where(n == 2, np.nan, 1.0), n_max=4)
    with pytest.raises(StructureError, match="vectorised"):
        optimal_complexity(lambda n: 1.0, n_max=4)
    with pytest.raises(StructureError, match="limit_n"):
        optimal_complexity(lambda n: n * 1.0, n_max=4, n_min=2, limit_n=1)
    c = optimal_complexity(lambda n: n * 1.0, n_max=4)
    with pytest.raises(StructureError, match="beyond this curve"):
        c.at(5)


def test_plot_marks_the_optimum(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    c = optimal_complexity(lambda n: (n - 4.2) ** 2 + 1.0, n_max=9, limit_n=8, limit_reason="r")
    ax = c.plot()
    lines = ax.get_lines()
    np.testing.assert_array_equal(lines[0].get_xdata(), np.arange(1, 10))
    assert lines[1].get_xdata().tolist() == [4]
    assert "optimum n* = 4" in ax.get_legend().get_texts()[1].get_text()
