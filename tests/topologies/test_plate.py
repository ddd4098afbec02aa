"""Plates of three-bar minimal prisms, topologies A and B (Secs. 3.8, 3.11.2)."""

import numpy as np
import pytest

from support import qr_counts
from tenseg import StructureError, nodal_forces
from tenseg.statics.selfstress import self_stress
from tenseg.topologies.geometry import find_nodes_on_strings
from tenseg.topologies.plates import hexagonal_lattice, plate, plate_offset, plate_units
from tenseg.topologies.prism import regular_prism
from tenseg.topologies.registry import build


def residual(s):
    return np.abs(nodal_forces(s)).max() / np.abs(s.member_forces).max()


@pytest.mark.parametrize("alpha", [np.pi / 6, 0.6, 0.9, 1.2])
@pytest.mark.parametrize("topology", ["A", "B"])
def test_offset_closed_forms_solve_356_360(alpha, topology):
    # 3.11.2 (book lines 2545, 2575) against the linear problems (3.56)-(3.60) solved here,
    # on the ERRATA 16 node placement; t_3B carries the factor r (ERRATA 17)
    r = 1.7
    n = regular_prism(3, rb=r, alpha=alpha, diagonal=True).nodes[:2]
    if topology == "A":
        A = np.column_stack([n[:, 2] - n[:, 1], n[:, 4] - n[:, 3]])
        b = n[:, 4] - n[:, 5] - n[:, 1] + n[:, 0]
    else:
        A = np.column_stack([n[:, 2] - n[:, 1], n[:, 4] - n[:, 5]])
        b = n[:, 3] - n[:, 1] + n[:, 0] - n[:, 5]
    beta = np.linalg.solve(A, b)
    t = beta[0] * n[:, 2] + (1 - beta[0]) * n[:, 1] - n[:, 0]
    off = plate_offset(topology, r, alpha)
    np.testing.assert_allclose([off.beta_b, off.beta_t], beta, rtol=1e-12)
    np.testing.assert_allclose(off.t, t, rtol=1e-12, atol=1e-15)


def test_offsets_358_361():
    s3 = np.sqrt(3)
    a, b = plate_offset("A", 2.0), plate_offset("B", 2.0)
    np.testing.assert_allclose(a.t, [-3.0, 3.0 * (s3 - 2)])
    assert a.beta_b == pytest.approx(s3 - 1)
    np.testing.assert_allclose(b.t, [-3.0, 3.0 * (2 - s3)])
    assert b.beta_b == pytest.approx(2 - s3)
    # ||t3|| = 3 sqrt(2 - sqrt 3) r for both (book line 2398)
    for off in (a, b):
        assert np.linalg.norm(off.t) == pytest.approx(2.0 * 3 * np.sqrt(2 - s3))


def test_lattice_counts_364():
    for nr in range(1, 7):
        cells = hexagonal_lattice(nr)
        assert len(cells) == 1 + 3 * nr * (nr - 1)
        assert len(np.unique(cells, axis=0)) == len(cells)


@pytest.mark.parametrize("topology", ["A", "B"])
@pytest.mark.parametrize("rings", [1, 2, 3, 4])
def test_plate_equilibrium_and_contacts(topology, rings):
    s = plate(rings, topology=topology, r=0.8, h=1.5)
    n = 1 + 3 * rings * (rings - 1)
    assert (s.n_nodes, s.n_bars, s.class_k) == (6 * n, 3 * n, 1)
    cells = hexagonal_lattice(rings)
    # lattice neighbours: each pair is joined by two node-on-string contacts (A and B)
    steps = {(1, 0), (0, 1), (-1, 1), (-1, 0), (0, -1), (1, -1)}
    cs = {tuple(c) for c in cells.tolist()}
    pairs = sum((a + da, b + db) in cs for a, b in cs for da, db in steps) // 2
    assert s.n_strings == 9 * n + 2 * pairs
    assert residual(s) < 1e-13          # each prism keeps (3.49): Sec. 3.8.3
    assert np.all(s.gamma > 0)
    assert len(find_nodes_on_strings(s)[0]) == 0  # every contact has been split


def test_contact_counts():
    # A node on a straight string constrains it at first order only along the string:
    # each contact adds one to the rank (the cross-string constraints come from
    # prestress).  Every prism keeps its own self-stress state.
    one = self_stress(regular_prism(3))
    for cells, contacts in (([[0, 0], [1, 0]], 2), ([[0, 0], [1, 0], [0, 1]], 6)):
        k = len(cells)
        r = self_stress(plate_units(cells))
        assert r.rank == k * one.rank + contacts
        # internal mechanisms: each prism's own 1 + 6 rigid, less the 6 of the whole, less
        # one per contact; both counts also from a pivoted QR (not from the rank above)
        k_int = k * (one.n_internal_mechanisms + 6) - 6 - contacts
        assert (r.n_self_stress, r.n_internal_mechanisms) == (k, k_int)
        assert qr_counts(plate_units(cells)) == (k, k_int)
    assert one.n_internal_mechanisms == 1  # the minimal prism's twist (Sec. 3.6)


def test_registry_and_bad_input():
    assert build("plate", rings=2, topology="B").n_bars == 21
    with pytest.raises(StructureError, match="rings must be an integer >= 1"):
        plate(0)
    with pytest.raises(StructureError, match="topology must be one of 'A', 'B'"):
        plate(2, topology="C")
    with pytest.raises(StructureError, match="--topology must be one of A, B"):
        build("plate", topology="C")
    with pytest.raises(StructureError, match="r must be"):
        plate(2, r=-1.0)
    with pytest.raises(StructureError, match="twice"):
        plate_units([[0, 0], [0, 0]])
    with pytest.raises(StructureError, match="shape"):
        plate_units([1, 2, 3])
