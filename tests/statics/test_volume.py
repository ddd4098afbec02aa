"""Member volumes and Michell's J (Sec. 2.6.1, lines 1232-1306, eq. 2.10)."""

from __future__ import annotations

import numpy as np
import pytest

from tenseg import STEEL, Structure, StructureError
from tenseg.statics.equilibrium import equilibrium_residual
from tenseg.statics.feasibility import prestress
from tenseg.statics.volume import member_volumes, structure_volume
from tenseg.topologies import planar_cross, prism_tower

REL = 1e-12  # sums of a few dozen positive terms


def _loaded_equilibrium(seed: int) -> tuple[Structure, np.ndarray]:
    """A tower with random admissible force densities and the loads that balance them."""
    rng = np.random.default_rng(seed)
    s = prism_tower(n=3)
    sigma = rng.uniform(0.5, 2.0, s.n_members)
    sigma[: s.n_bars] *= -1  # bars in compression, strings in tension
    W = equilibrium_residual(s, sigma, loads=np.zeros((3, s.n_nodes)))  # = N C^T Sigma C
    return s.with_loads(W), sigma


@pytest.mark.parametrize("seed", range(4))
def test_trace_identity_at_loaded_equilibrium(seed):
    """tr(S Gamma S^T) - tr(B Lambda B^T) = tr(W N^T) (line 1290)."""
    s, sigma = _loaded_equilibrium(seed)
    v = structure_volume(s, sigma, yield_bars=STEEL.yield_strength,
                         yield_strings=STEEL.yield_strength)
    B, S = s.B, s.S
    tr_sgs = np.trace(S @ np.diag(sigma[s.n_bars:]) @ S.T)
    tr_blb = np.trace(B @ np.diag(-sigma[: s.n_bars]) @ B.T)
    assert v.trace_SGS == pytest.approx(tr_sgs, rel=REL)
    assert v.trace_BLB == pytest.approx(tr_blb, rel=REL)
    assert tr_sgs - tr_blb == pytest.approx(np.trace(s.loads @ s.nodes.T), rel=1e-10)
    assert v.trace_WN == pytest.approx(tr_sgs - tr_blb, rel=1e-10)


@pytest.mark.parametrize(("lam_bar", "gam_bar"), [(6.9e8, 6.9e8), (3e8, 1.2e9)])
def test_michell_J(lam_bar, gam_bar):
    """(2.10): J = (lambda_bar + gamma_bar)[tr(S Gamma S^T) + tr(B Lambda B^T)].

    The book states it for gamma_bar = lambda_bar; at equilibrium it holds for any
    yield stresses (the printed middle line of (2.10) is a misprint, see volume.py)."""
    s, sigma = _loaded_equilibrium(7)
    v = structure_volume(s, sigma, yield_bars=lam_bar, yield_strings=gam_bar)
    assert v.volume == pytest.approx(v.trace_SGS / gam_bar + v.trace_BLB / lam_bar, rel=REL)
    assert v.J == pytest.approx((lam_bar + gam_bar) * (v.trace_SGS + v.trace_BLB), rel=1e-10)
    assert v.J == pytest.approx(v.J_trace_form, rel=1e-10)
    if lam_bar == gam_bar:
        assert v.J == pytest.approx(2 * lam_bar**2 * v.volume, rel=REL)


def test_member_volumes_and_supports():
    s = planar_cross().with_supports([(0, "xy"), (2, "y")])
    W = np.zeros((2, 4))
    W[1, 1] = -1000.0
    p = prestress(s, loads=W)
    Vk = member_volumes(s, p.force_density, yield_bars=2e8, yield_strings=1e9)
    np.testing.assert_allclose(
        Vk, np.abs(p.force_density) * s.lengths**2 / np.r_[2e8, 2e8, 1e9, 1e9, 1e9, 1e9])
    v = structure_volume(s.with_loads(W), p.force_density, yield_bars=2e8, yield_strings=1e9)
    assert v.volume == pytest.approx(Vk.sum())
    # the reactions are external forces: the identity holds with them included
    assert v.trace_WN == pytest.approx(v.trace_SGS - v.trace_BLB, rel=1e-8)


def test_per_member_yield_gives_no_J():
    s = planar_cross()
    v = structure_volume(s, yield_bars=[1.0, 2.0], yield_strings=[1.0, 1, 1, 1])
    assert np.isnan(v.J)
    # V = sum |sigma_k| l_k^2 / yield_k: bars 2 m long (4/1 + 4/2), strings sqrt 2 (4 x 2/1)
    assert v.volume == pytest.approx(14.0, rel=REL)


def test_bad_input():
    s = planar_cross()
    with pytest.raises(StructureError, match=r"string 1 .*cannot push"):
        member_volumes(s, [-1, -1, 1, -1, 1, 1], yield_bars=1.0, yield_strings=1.0)
    with pytest.raises(StructureError, match="yield_bars"):
        member_volumes(s, yield_bars=-1.0, yield_strings=1.0)
    with pytest.raises(StructureError, match="yield_strings"):
        structure_volume(s, yield_bars=1.0, yield_strings=[1.0, 2.0])
    with pytest.raises(StructureError, match="yield_bars"):
        structure_volume(s, yield_bars="steel", yield_strings=1.0)
    with pytest.raises(StructureError, match=r"expected \(6,\)"):
        structure_volume(s, [1.0], yield_bars=1.0, yield_strings=1.0)
    with pytest.raises(StructureError, match="loads"):
        structure_volume(s, yield_bars=1.0, yield_strings=1.0, loads=np.zeros(3))
