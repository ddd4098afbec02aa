"""The stability verdict follows the eigenvalues' resolution (tenseg.statics.stability_check).

Tall towers have physical lowest elastic eigenvalues far below any fixed multiple of
eps ||K||: n^4 xi_min ~ 1.8e3 N/m for the default stiffness (a slender column).  The
verdict encloses xi_min (Rayleigh quotient above, residual and gap below, member by
member) and compares the enclosure with the rounding level of the mode: "stable",
"infinitesimal mechanism", "unresolved" or "unstable".  True mechanisms stay mechanisms
at every scale; threads stay at one in every dense, LAPACK and ARPACK step.
"""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse.linalg as spla

import tenseg
from tenseg.members import member_stiffness
from tenseg.report import analyze
from tenseg.statics import modal, selfstress, stability_check
from tenseg.statics.feasibility import prestress
from tenseg.statics.selfstress import self_stress
from tenseg.statics.stability_check import VERDICTS, stability
from tenseg.topologies import prism_tower

SCALES = [1e-13, 1e13]


def default_tower(n: int):
    """The tower as ``tenseg analyze`` sees it without a member model: kappa = 10 max|sigma|."""
    s = prism_tower(n=n)
    sigma = np.asarray(s.force_density, dtype=float)
    return s, sigma, np.full(s.n_members, 10.0 * np.abs(sigma).max())


def steel_tower(n: int):
    """Steel, bars of 1 cm, strings of 2 mm (kappa = E A / l0), prestress from the LP."""
    s = prism_tower(n=n).with_materials(tenseg.STEEL).with_sections(
        bars=tenseg.CrossSection(0.01), strings=tenseg.CrossSection(0.002))
    return s, prestress(s).force_density, member_stiffness(s)


def check_stable(res) -> None:
    theta, b, rho = res.smallest_elastic_eigenvalue, res.error_bound, res.rounding_level
    assert res.verdict == "stable" and res.stable
    assert theta - b > rho > 0  # the enclosure lies above the rounding level
    assert res.margin == pytest.approx(theta / (b + rho)) and res.margin > 1
    assert res.tolerance == pytest.approx(b + rho)
    d = res.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["verdict"] == "stable" and d["margin"] == pytest.approx(res.margin)
    assert d["error_bound"] == b and d["rounding_level"] == rho
    assert d["explanation"].startswith("stable: ")


# ------------------------------------------------------------------ stable tall towers
@pytest.mark.parametrize("n", [
    500, 2000,
    pytest.param(5000, marks=pytest.mark.slow),
    pytest.param(11111, marks=pytest.mark.slow),
])
def test_tall_towers_with_the_default_stiffness_are_stable(n):
    """Formerly "infinitesimal mechanism" from about 4,000 stages: xi_min = 2.88e-12 N/m at
    5,000 stages is 125 eps ||K||_inf, below the fixed 1000 eps ||K||_inf."""
    s, sigma, kappa = default_tower(n)
    res = stability(s, k=20, force_density=sigma, stiffness=kappa)
    assert res.method == "sparse" and res.bound_source == "lanczos"
    check_stable(res)
    # the physics of a slender column: n^4 xi_min stays at 1.79e3-1.80e3 N/m
    assert 1.78e3 < n**4 * res.smallest_elastic_eigenvalue < 1.81e3
    # the two bending directions are one degenerate pair, bounded as one cluster
    assert res.lowest_elastic_eigenvalues[1] == pytest.approx(
        res.lowest_elastic_eigenvalues[0], rel=1e-6)
    assert res.cluster_size >= 2
    assert res.error_bound < 1e-2 * res.smallest_elastic_eigenvalue


@pytest.mark.parametrize("n", [100, 400, 600, pytest.param(2000, marks=pytest.mark.slow)])
def test_steel_towers_with_lp_prestress_are_stable(n):
    """Formerly "infinitesimal mechanism" from about 600 stages (margin 0.74 there)."""
    s, sigma, kappa = steel_tower(n)
    res = stability(s, k=20, force_density=sigma, stiffness=kappa)
    check_stable(res)
    assert res.margin > 10


def test_analyze_of_a_600_stage_steel_tower_is_stable():
    """``tenseg analyze`` of the steel tower with the LP prestress: stable, with its margin in
    the report, the text and the JSON."""
    s, _, _ = steel_tower(600)
    report = analyze(s, name="steel tower", prestress="lp")
    assert report.stiffness_verdict == "stable" and report.stable
    assert report.verdict == "stable"
    assert report.stiffness_margin is not None and report.stiffness_margin > 10
    assert 0 < report.stiffness_error_bound < report.lowest_elastic_eigenvalues[0]
    text = report.to_text(max_members=2)
    assert "resolution" in text and "margin" in text
    d = report.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["stiffness_margin"] == pytest.approx(report.stiffness_margin)
    assert d["stiffness_explanation"].startswith("stable: ")


@pytest.mark.slow
def test_analyze_tower_2000_with_the_member_model_is_stable():
    """``tenseg analyze tower --n 2000``: steel, bars 10 mm, strings 1 mm, prestress at 30 %
    of yield; formerly "infinitesimal mechanism" (lowest eigenvalue 5.67e-6 N/m)."""
    from tenseg.member_model import DEFAULT_MEMBERS

    report = analyze(prism_tower(n=2000), name="tower --n 2000", members=DEFAULT_MEMBERS)
    assert report.stiffness_verdict == "stable" and report.stable
    assert report.lowest_elastic_eigenvalues[0] == pytest.approx(5.667e-6, rel=1e-3)
    assert report.stiffness_margin > 10


@pytest.mark.slow
def test_analyze_of_a_5000_stage_tower_is_stable():
    report = analyze(prism_tower(n=5000), name="tower 5000")
    assert report.stiffness_verdict == "stable" and report.stable
    assert report.stiffness_margin > 10


# ------------------------------------------------------------ true mechanisms stay so
def square():
    """Two bars and two strings around a unit square: one internal mechanism, no prestress."""
    return (tenseg.Structure(np.array([[0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0]]),
                             bars=np.array([[0, 1], [2, 3]]),
                             strings=np.array([[1, 2], [3, 0]])),
            np.zeros(4), np.ones(4))


def bare_prism():
    """A prism with its prestress removed: the twist is a mechanism."""
    s = prism_tower(n=1)
    return s, np.zeros(s.n_members), np.full(s.n_members, 11.547)


def cut_tower(n: int, prestressed: bool):
    """A tower whose middle stage has lost a vertical string.

    Prestressed: the tower's force densities projected on the self-stress states that
    remain (the cut stage carries none); its mechanism turns the upper part.
    """
    t = prism_tower(n=n)
    cut = t.n_bars + 3 * (n // 2)
    keep = [k for k in range(t.n_strings) if t.n_bars + k != cut]
    s = tenseg.Structure(t.nodes, bars=t.members[: t.n_bars],
                         strings=t.members[t.n_bars:][keep])
    if not prestressed:
        return s, np.zeros(s.n_members), np.ones(s.n_members)
    sigma0 = np.concatenate([t.force_density[: t.n_bars], t.force_density[t.n_bars:][keep]])
    Z = self_stress(s).self_stress
    sigma = Z @ np.linalg.lstsq(Z, sigma0, rcond=None)[0]
    return s, sigma, np.full(s.n_members, 10.0 * np.abs(sigma).max())


MECHANISMS = {
    "square": square,
    "bare prism": bare_prism,
    "cut tower (no prestress)": lambda: cut_tower(10, False),
    "cut tower (prestressed)": lambda: cut_tower(10, True),
    "cut tower, sparse (no prestress)": lambda: cut_tower(40, False),
    "cut tower, sparse (prestressed)": lambda: cut_tower(40, True),
}


@pytest.mark.parametrize("name", list(MECHANISMS))
def test_true_mechanisms_are_called_so_at_every_scale(name):
    s, sigma, kappa = MECHANISMS[name]()
    ref = stability(s, k=20, force_density=sigma, stiffness=kappa)
    assert ref.verdict == "infinitesimal mechanism" and not ref.stable
    assert ref.n_zero_modes >= 1
    assert abs(ref.smallest_elastic_eigenvalue) <= ref.rounding_level
    assert ref.smallest_elastic_eigenvalue - ref.error_bound >= -ref.rounding_level
    assert -1 <= ref.margin <= 1
    assert ref.explanation.startswith("infinitesimal mechanism: ")
    for f in SCALES:
        big = s.with_nodes(s.nodes * f)  # the size of the structure
        assert stability(big, k=20, force_density=sigma, stiffness=kappa).verdict == \
            "infinitesimal mechanism", f"nodes x {f:g}"
        res = stability(s, k=20, force_density=sigma * f, stiffness=kappa * f)  # the units
        assert res.verdict == "infinitesimal mechanism", f"forces x {f:g}"
        assert res.n_zero_modes == ref.n_zero_modes


def test_a_bare_tall_tower_is_a_mechanism_without_a_gap():
    """300 stages without prestress: every one of the 25 computed modes is zero, so no gap
    bounds them; positive semidefinite member blocks (sigma = 0) bound them below by 0."""
    s = prism_tower(n=300)
    res = stability(s, k=20, force_density=np.zeros(s.n_members), stiffness=1.0)
    assert res.method == "sparse" and res.verdict == "infinitesimal mechanism"
    assert res.n_zero_modes == 20 and res.cluster_size == 0


def test_stable_tower_scaled_keeps_its_verdict_and_margin():
    s, sigma, kappa = default_tower(10)
    ref = stability(s, force_density=sigma, stiffness=kappa)
    for f in SCALES:
        res = stability(s.with_nodes(s.nodes * f), force_density=sigma * f, stiffness=kappa * f)
        assert res.verdict == "stable"
        np.testing.assert_allclose(res.lowest_elastic_eigenvalues,
                                   f * ref.lowest_elastic_eigenvalues, rtol=1e-9)
        assert res.margin == pytest.approx(ref.margin, rel=0.5)


# ------------------------------------------------------------------------- unresolved
def stiff_ring_tower():
    """Ten stages with one ring string 1e14 times stiffer than the rest: the soft modes
    (0.1 N/m) lie far below eps ||K||_inf (20 N/m), and the residuals of any solver of the
    assembled matrix exceed the gaps between them."""
    s, sigma, kappa = default_tower(10)
    kappa = kappa.copy()
    kappa[-1] = 1e15
    return s, sigma, kappa


def test_an_eigenvalue_inside_its_error_bound_is_unresolved():
    s, sigma, kappa = stiff_ring_tower()
    res = stability(s, force_density=sigma, stiffness=kappa)
    assert res.verdict == "unresolved" and not res.stable
    theta, b, rho = res.smallest_elastic_eigenvalue, res.error_bound, res.rounding_level
    assert b > theta > 0  # the eigenvalue lies inside its error bound
    assert theta - b < -rho  # ... and the enclosure leaves the rounding band
    assert -1 <= res.margin <= 1
    assert res.explanation.startswith("unresolved: ")
    d = res.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["verdict"] == "unresolved" and d["stable"] is False
    assert set(VERDICTS) == {"stable", "infinitesimal mechanism", "unresolved", "unstable"}


def test_report_of_an_unresolved_structure_is_not_stable():
    """``tenseg analyze``: ``stable`` is False and the verdict says why, with its numbers."""
    s, _, kappa = stiff_ring_tower()
    report = analyze(s.with_stiffness(kappa), name="stiff ring")
    assert report.stiffness_verdict == "unresolved" and report.stable is False
    assert report.verdict.startswith("unresolved: the lowest elastic eigenvalue")
    assert "error bound" in report.verdict and "rounding level" in report.verdict
    text = report.to_text(max_members=2)
    assert "unresolved" in text and "resolution" in text
    d = report.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["stable"] is False and d["stiffness_verdict"] == "unresolved"
    assert d["stiffness_margin"] == pytest.approx(report.stiffness_margin)


def test_report_page_of_an_unresolved_structure_explains_it():
    """The page's verdict box (tenseg.view.page): a warning with the numbers and what
    "unresolved" means; the numbers again under "Stiffness and modes"."""
    from tenseg.view.page import report_html

    s, _, kappa = stiff_ring_tower()
    s = s.with_stiffness(kappa)
    page = report_html(s, analyze(s, name="stiff ring"))
    assert 'class="verdict warn"' in page and "Unresolved: the lowest elastic" in page
    assert "cannot tell whether the structure is stable" in page
    assert "<p>Resolution: unresolved: " in page and "More results" not in page


# ------------------------------------------------------------------------- the bounds
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_dense_and_sparse_enclosures_agree(sign):
    """The same tower by both paths: each eigenvalue of one lies in the enclosure of the
    other, widened by the rounding levels."""
    s, sigma, kappa = default_tower(25)
    dense = stability(s, k=8, force_density=sign * sigma, stiffness=kappa, method="dense")
    sparse = stability(s, k=8, force_density=sign * sigma, stiffness=kappa, method="sparse")
    assert dense.verdict == sparse.verdict == ("stable" if sign > 0 else "unstable")
    for a, b in ((dense, sparse), (sparse, dense)):
        lo = a.lowest_elastic_eigenvalues - a.error_bounds - a.rounding_levels
        hi = a.lowest_elastic_eigenvalues + a.rounding_levels
        xi = b.lowest_elastic_eigenvalues
        assert np.all(lo <= xi + b.rounding_levels) and np.all(xi - b.error_bounds <= hi)
    assert np.all(dense.error_bounds >= 0) and np.all(sparse.residual_norms > 0)
    assert sparse.shift < 0 and sparse.to_dict()["shift"] == sparse.shift
    assert "shift" not in dense.to_dict()  # defined for the sparse path only


def test_rounding_level_includes_the_equilibrium_error():
    """Force densities that balance only to 1e-11 widen the band by e max|sigma| sum |d|^2."""
    s, sigma, kappa = cut_tower(10, True)
    ref = stability(s, force_density=sigma, stiffness=kappa)
    rng = np.random.default_rng(1)
    off = sigma * (1 + 1e-11 * rng.standard_normal(sigma.size))
    res = stability(s, force_density=off, stiffness=kappa)
    assert 1e-13 < res.equilibrium_residual < stability_check.EQUILIBRIUM_RTOL
    assert res.rounding_level > 10 * ref.rounding_level
    assert res.verdict == "infinitesimal mechanism"


# ---------------------------------------------------------------------------- threads
def _record_threads(monkeypatch, module, name, seen):
    original = getattr(module, name)

    def wrapped(*args, **kwargs):
        from threadpoolctl import threadpool_info

        seen.append((name, max(i["num_threads"] for i in threadpool_info()
                               if i["user_api"] == "blas")))
        return original(*args, **kwargs)

    monkeypatch.setattr(module, name, wrapped)


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="one CPU: the pool cannot be larger")
def test_every_dense_lapack_and_arpack_step_runs_on_one_thread(monkeypatch):
    """With the BLAS pool at 2 threads outside, the sparse stability and the LU count run
    their SVD, QR, eigh, splu and ARPACK calls with one (tenseg._threads)."""
    from threadpoolctl import threadpool_limits

    monkeypatch.delenv("TENSEG_BLAS_THREADS", raising=False)
    seen: list[tuple[str, int]] = []
    for module, names in ((sla, ("svd", "qr", "eigh", "eigvalsh", "null_space", "orth")),
                          (spla, ("eigsh", "splu"))):
        for name in names:
            _record_threads(monkeypatch, module, name, seen)
    s, sigma, kappa = default_tower(60)
    with threadpool_limits(limits=2, user_api="blas"):
        res = stability(s, k=6, force_density=sigma, stiffness=kappa)
        count = self_stress(prism_tower(n=60), bases=False)
    assert res.method == "sparse" and res.verdict == "stable"
    assert count.method == "lu" and count.rank > 0
    called = {name for name, _ in seen}
    assert {"svd", "qr", "eigh", "eigsh", "splu"} <= called
    assert all(threads == 1 for _, threads in seen), seen
    assert modal.sparse_blas_threads is selfstress.sparse_blas_threads
