"""The Chapter 2 pipeline on a tower of stacked 3-bar prisms.

Counts (Maxwell–Calladine), a prestress by LP, the stiffness and the lowest
elastic modes of a 20-stage tower; each stage carries one state of
self-stress, and its 2 n + 6 mechanisms are stabilised by the prestress.
Run it to print the report and draw the lowest elastic mode::

    .venv/bin/python examples/ex_tower_analysis.py [stages] [out.png]
"""

from __future__ import annotations

import sys

import tenseg
from tenseg.report import analyze
from tenseg.topologies import prism_tower


def main(stages: int = 20, path: str | None = None) -> dict:
    tower = prism_tower(n=stages).replace(force_density=None)
    report = analyze(tower, name=f"tower, {stages} stages")
    print(report.to_text(max_members=9))
    if path:
        import matplotlib

        matplotlib.use("Agg")
        from tenseg.plot import save_figure

        sigma = report.force_density
        st = tenseg.stability(tower, force_density=sigma, stiffness=1.0)
        ax = st.plot(0)
        save_figure(ax.figure, path)
    return report.to_dict()


def test_tower_report():
    out = main(12)
    assert (out["self_stress_count"], out["mechanism_count"], out["rigid_mode_count"]) \
        == (12, 18, 6)
    assert out["prestress_feasible"] and out["stable"]


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    main(n, sys.argv[2] if len(sys.argv) > 2 else "tower_mode.png")
