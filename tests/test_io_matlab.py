"""Tests of tenseg.io.matlab: the TsgFEM/MOTES MATLAB convention (.mat and its JSON form)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import scipy.io
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

import tenseg.io as tio
from tenseg import FileFormatError, Structure
from tenseg.io import (
    MATLAB_NAMES,
    from_matlab_dict,
    load_matlab,
    save_matlab,
    to_matlab_dict,
)
from tenseg.topologies import planar_cross, prism_tower, simple_planar

DATA = Path(__file__).parent / "data"


def loaded_prism() -> Structure:
    p = prism_tower(1)
    loads = np.zeros((3, p.n_nodes))
    loads[2, 3:] = -10.0
    loads[0, 4] = 1.0 / 3.0
    return p.replace(supports=[(0, "xyz"), (1, "yz"), (2, "z")], loads=loads)


STRUCTURES = {
    "cross": planar_cross,
    "simple": simple_planar,
    "loaded": loaded_prism,
    "tower": lambda: prism_tower(4, p=4),
}


def assert_same(a: Structure, b: Structure) -> None:
    """What the MATLAB convention holds, exactly: nodes, members, supports, loads, sigma."""
    for name in ("nodes", "bars", "strings", "supports", "loads", "force_density"):
        x, y = getattr(a, name), getattr(b, name)
        assert (x is None) == (y is None), name
        if x is not None:
            assert x.shape == y.shape and np.array_equal(x, y), name


def cross_vars() -> dict:
    """The planar cross in MATLAB form: 1-based index lists as a MOTES script has them."""
    return {"N": [[1.0, 0.0, -1.0, 0.0], [0.0, 1.0, 0.0, -1.0]],
            "C_b_in": [[1, 3], [2, 4]], "C_s_in": [[1, 2], [2, 3], [3, 4], [4, 1]]}


def message(exc: pytest.ExceptionInfo) -> str:
    return str(exc.value)


# ------------------------------------------------------------- round trips
@pytest.mark.parametrize("name", STRUCTURES)
@pytest.mark.parametrize("connectivity", ["matrix", "index"])
def test_mat_round_trip(tmp_path: Path, name: str, connectivity: str) -> None:
    s = STRUCTURES[name]()
    path = save_matlab(s, tmp_path / f"{name}.mat", connectivity=connectivity)
    assert_same(load_matlab(path), s)
    assert_same(tio.load(path), s)  # dispatched on the extension


@pytest.mark.parametrize("name", STRUCTURES)
@pytest.mark.parametrize("connectivity", ["matrix", "index"])
def test_matlab_json_round_trip(tmp_path: Path, name: str, connectivity: str) -> None:
    s = STRUCTURES[name]()
    path = tio.save(s, tmp_path / f"{name}.json", format="matlab-json",
                    connectivity=connectivity)
    doc = json.loads(path.read_text())
    assert "format" not in doc and "N" in doc
    assert_same(tio.load(path), s)  # detected from the keys
    assert_same(tio.load(path, format="matlab-json"), s)
    assert_same(load_matlab(path), s)
    assert_same(tio.loads(tio.dumps(s, "matlab-json"), "matlab-json"), s)


def test_mat_file_holds_matlab_variables(tmp_path: Path) -> None:
    s = loaded_prism()
    d = scipy.io.loadmat(save_matlab(s, tmp_path / "p.mat"))
    assert d["N"].shape == (3, 6)
    assert sp.issparse(d["C_b"]) and d["C_b"].shape == (3, 6)
    # M = N C^T (2.3): member vectors from the MATLAB matrices equal tenseg's.
    C = sp.vstack([d["C_b"], d["C_s"]])
    assert np.array_equal(d["N"] @ C.T.toarray(), s.M)
    assert np.array_equal(d["W"], s.loads)
    assert d["Pinned_nodes"].tolist() == [[1, 1, 1, 1], [2, 0, 1, 1], [3, 0, 0, 1]]
    assert np.array_equal(d["gamma"].ravel(), s.gamma)
    assert np.array_equal(d["lambda"].ravel(), s.lambda_)
    assert d["gamma"].shape == (9, 1)  # column vectors, as MATLAB code expects
    d = scipy.io.loadmat(save_matlab(s, tmp_path / "q.mat", connectivity="index"))
    assert d["C_b_in"].tolist() == (s.bars + 1).tolist()


def test_saved_workspace_with_other_variables(tmp_path: Path) -> None:
    """A MATLAB workspace dump: dense C, extra variables (n, tf, a struct) are ignored."""
    s = prism_tower(2)
    path = tmp_path / "workspace.mat"
    scipy.io.savemat(path, {
        "N": s.nodes, "C_b": s.C_b.toarray(), "C_s": s.C_s.toarray(),
        "C_b_in": s.bars + 1, "C_s_in": s.strings + 1,  # as the script built C_b from them
        "n": 9, "tf": 5.0, "prism": {"video": 0, "dt": 0.001},
        "q": s.force_density,
    })
    assert_same(load_matlab(path), s)


# ------------------------------------------------- the MATLAB tools' files
def test_motes_cross_index_lists() -> None:
    """MOTES Main_Example_cross_bar.m: Cb_in = [1 3; 2 4], Cs_in = [1 2; 2 3; 3 4; 4 1]."""
    s = tio.load(DATA / "motes_cross.json")
    assert s.bars.tolist() == [[0, 2], [1, 3]]
    assert s.strings.tolist() == [[0, 1], [1, 2], [2, 3], [3, 0]]
    assert s.dim == 3 and s.n_nodes == 4
    # tenseg_ind2C puts -1 at the first node and +1 at the second: bar 1 = n3 - n1.
    assert np.array_equal(s.B[:, 0], s.nodes[:, 2] - s.nodes[:, 0])


def test_tsgfem_cross_q_supports_and_loads() -> None:
    s = tio.load(DATA / "tsgfem_cross.yaml")
    assert np.array_equal(s.force_density, [-2.0, -2.0, 2.0, 2.0, 2.0, 2.0])
    assert s.supports.tolist() == [[True, True, False, False], [True, False, False, False]]
    assert s.loads[1, 2] == -1.5


def test_force_density_variables_agree() -> None:
    s = prism_tower(1)
    mb = s.n_bars
    sigma = s.force_density
    base = {"N": s.nodes, "C_b": s.C_b, "C_s": s.C_s}
    gamma, lam = sigma[mb:], -sigma[:mb]
    for extra in ({"q": sigma}, {"gamma": gamma, "lambda": lam},
                  {"Force_den": np.concatenate([gamma, lam])},  # MOTES: strings first
                  {"q": sigma, "gamma": gamma, "lambda": lam, "Force_den": np.r_[gamma, lam]}):
        assert np.array_equal(from_matlab_dict({**base, **extra}).force_density, sigma)
    # A string-only net needs no lambda.
    net = from_matlab_dict({"N": [[0.0, 1.0], [0.0, 0.0]], "C_s_in": [[1, 2]], "gamma": [3.0]})
    assert net.force_density.tolist() == [3.0]


def test_empty_matlab_matrices() -> None:
    s = from_matlab_dict({"N": np.array([[0.0, 1.0], [0.0, 0.0]]), "C_b": np.zeros((0, 0)),
                          "C_s": np.array([[-1.0, 1.0]]), "Pinned_nodes": np.zeros((0, 0))})
    assert s.n_bars == 0 and s.strings.tolist() == [[0, 1]] and not s.supports.any()


def test_names_documented() -> None:
    import tenseg.io.matlab as mod
    for name in MATLAB_NAMES:
        assert f"``{name}``" in mod.__doc__


# --------------------------------------------------------------- bad input
def _with(**changes) -> dict:
    d = cross_vars()
    d.update(changes)
    return {k: v for k, v in d.items() if v is not None}


C_S = [[-1, 1, 0, 0], [0, -1, 1, 0], [0, 0, -1, 1], [1, 0, 0, -1], [0, 0, 0, 0]]

BAD = {
    "C row with two -1": (_with(C_s_in=None, C_s=[[-1, 1, 0, 0], [0, -1, 1, 0], [0, 0, -1, 1],
                                                  [1, 0, 0, -1], [-1, 0, -1, 0]]),
                          "C_s row 4 (1-based 5) has entries -1 at node 0 (1-based 1), -1 at "
                          "node 2 (1-based 3); a row needs exactly one -1"),
    "C row of zeros": (_with(C_s_in=None, C_s=C_S),
                       "C_s row 4 (1-based 5) has entries no nonzeros"),
    "C entry 2": (_with(C_b_in=None, C_b=[[-1, 0, 2, 0], [0, -1, 0, 1]]),
                  "C_b row 0 (1-based 1) has entries -1 at node 0 (1-based 1), 2 at node 2"),
    "C columns": (_with(C_b_in=None, C_b=[[-1, 0, 1], [0, -1, 1]]),
                  "C_b: has 3 columns, but N has 4 nodes"),
    "C ragged": (_with(C_b_in=None, C_b=[[-1, 0, 1, 0], [0, -1]]), "C_b: must be a numeric"),
    "index 0": (_with(C_b_in=[[0, 2], [2, 4]]),
                "C_b_in row 0 (1-based 1) is [0, 2]: node 0 does not exist, C_b_in is 1-based "
                "(MATLAB): nodes are 1..4"),
    "index too large": (_with(C_s_in=[[1, 2], [2, 3], [3, 5], [4, 1]]),
                        "C_s_in row 2 (1-based 3) is [3, 5]: nodes are 1..4 (1-based)"),
    "index not whole": (_with(C_s_in=[[1, 2], [2, 3.5], [3, 4], [4, 1]]),
                        "C_s_in row 1 (1-based 2) is [2.0, 3.5]; node numbers must be whole"),
    "index shape": (_with(C_b_in=[[1, 3, 2]]), "C_b_in: has shape (1, 3); expected (m, 2)"),
    "index self join": (_with(Cb_in=[[1, 3], [2, 2]], C_b_in=None),
                        "Cb_in row 1 (1-based 2) joins node 2 to itself"),
    "matrix and list disagree": (_with(C_b=[[-1, 0, 1, 0], [0, 1, 0, -1]]),
                                 "C_b_in: disagrees with C_b"),
    "duplicate member": (_with(C_s_in=[[1, 2], [2, 3], [3, 4], [2, 1]]),
                         "duplicates string 0: both join nodes [0, 1]; remove one (give it the "
                         "combined stiffness if two members were meant) (tenseg counts nodes "
                         "and members from 0: add 1"),
    "N missing": (_with(N=None), "N: missing: the node matrix N"),
    "N transposed": (_with(N=[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0],
                              [0.0, -1.0, 0.0]]),
                     "N: has shape (4, 3); expected (d, n) with d = 2 or 3 (transpose it"),
    "N not finite": (_with(N=[[1.0, 0.0, -1.0, 0.0], [0.0, float("nan"), 0.0, -1.0]]),
                     "N: entry (2, 2) (1-based) is nan; every entry must be finite"),
    "W shape": (_with(W=[[0.0] * 4]), "W: has shape (1, 4); expected (2, 4), the shape of N"),
    "gamma length": (_with(gamma=[1.0] * 3, **{"lambda": [1.0, 1.0]}),
                     "gamma: 3 values for 4 strings"),
    "gamma without lambda": (_with(gamma=[1.0] * 4),
                             "lambda: missing: gamma (strings) and lambda (bars) come together"),
    "q length": (_with(q=[1.0] * 5), "q: 5 values for 6 members (bars first, then strings)"),
    "q matrix": (_with(q=[[1.0] * 3] * 2), "q: has shape (2, 3); expected a vector"),
    "q disagrees": (_with(q=[-1.0, -1.0, 1.0, 1.0, 1.0, 2.0], gamma=[1.0] * 4,
                          **{"lambda": [1.0, 1.0]}),
                    "q: disagrees with gamma/lambda at member 5"),
    "pinned node 0": (_with(Pinned_nodes=[[0, 1, 1]]),
                      "Pinned_nodes row 0 (1-based 1): node 0 does not exist (Pinned_nodes is "
                      "1-based); nodes are 1..4"),
    "pinned flag": (_with(Pinned_nodes=[[1, 1, 2]]),
                    "Pinned_nodes row 0 (1-based 1): flags [1.0, 2.0] must be 0 (free) or 1"),
    "pinned shape": (_with(Pinned_nodes=[[1, 1, 1, 1]]),
                     "Pinned_nodes: has shape (1, 4); expected (k, 3)"),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_variables(case: str) -> None:
    d, expected = BAD[case]
    with pytest.raises(FileFormatError) as exc:
        from_matlab_dict(d, source="model.mat")
    assert message(exc).startswith("model.mat: ")
    assert expected in message(exc)


@pytest.mark.parametrize("case", ["C row with two -1", "index 0", "pinned node 0", "q disagrees"])
def test_bad_mat_and_json_files_name_the_file(tmp_path: Path, case: str) -> None:
    d, expected = BAD[case]
    mat = tmp_path / "bad.mat"
    scipy.io.savemat(mat, {k: np.asarray(v, dtype=float) for k, v in d.items()})
    with pytest.raises(FileFormatError) as exc:
        load_matlab(mat)
    assert message(exc).startswith(f"{mat}: ") and expected in message(exc)
    js = tmp_path / "bad.json"
    js.write_text(json.dumps(d))
    with pytest.raises(FileFormatError) as exc:
        tio.load(js)
    assert message(exc).startswith(f"{js}: ") and expected in message(exc)


def test_unknown_keys_in_matlab_json() -> None:
    d = _with(C_S=[[-1, 1, 0, 0]])
    with pytest.raises(FileFormatError, match=r"C_S: unknown variable \(did you mean 'C_s'\?\)"):
        tio.loads(json.dumps(d), "matlab-json")
    assert tio.loads(json.dumps(_with(**{"x-note": "kept out"})), "matlab-json").n_bars == 2


def test_not_a_mat_file(tmp_path: Path) -> None:
    path = tmp_path / "junk.mat"
    path.write_bytes(b"\x00\x01 not a MATLAB file" * 20)
    with pytest.raises(FileFormatError, match=r"junk\.mat: not a readable MATLAB \.mat file"):
        load_matlab(path)
    with pytest.raises(FileFormatError, match="expected a mapping of MATLAB variables"):
        from_matlab_dict([1, 2])  # type: ignore[arg-type]


def test_bad_writer_arguments(tmp_path: Path) -> None:
    with pytest.raises(FileFormatError, match="connectivity must be 'matrix' or 'index'"):
        to_matlab_dict(planar_cross(), connectivity="list")
    with pytest.raises(FileFormatError, match="no place for metadata"):
        tio.save(planar_cross(), tmp_path / "c.mat", metadata={"name": "x"})


def test_failing_mat_write_leaves_old_file(tmp_path: Path, monkeypatch) -> None:
    path = save_matlab(planar_cross(), tmp_path / "s.mat")
    before = path.read_bytes()

    def half(f, *args, **kwargs):
        f.write(b"MATLAB 5.0 MAT-file, half")
        raise RuntimeError("savemat failed")

    monkeypatch.setattr(scipy.io, "savemat", half)
    with pytest.raises(RuntimeError, match="savemat failed"):
        save_matlab(prism_tower(2), path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["s.mat"]


# ------------------------------------------------------------- hypothesis
@st.composite
def matlab_structures(draw) -> Structure:
    dim = draw(st.sampled_from([2, 3]))
    n = draw(st.integers(2, 6))
    floats = st.floats(-1e6, 1e6, allow_nan=False)
    # values below 1e-50 as 0: force densities that are all tiny are refused (tenseg's range)
    floats = floats.map(lambda x: x if abs(x) >= 1e-50 else 0.0)
    x = np.arange(n, dtype=float)  # distinct x: no zero-length member
    rest = draw(st.lists(floats, min_size=(dim - 1) * n, max_size=(dim - 1) * n))
    nodes = np.vstack([x, np.reshape(rest, (dim - 1, n))])
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    members = draw(st.lists(st.sampled_from(pairs), min_size=1, unique=True))
    members = [p[::-1] if draw(st.booleans()) else p for p in members]
    mb = draw(st.integers(0, len(members)))
    sigma = draw(st.none() | st.lists(floats, min_size=len(members), max_size=len(members)))
    fixed = draw(st.lists(st.booleans(), min_size=dim * n, max_size=dim * n))
    return Structure(nodes, bars=members[:mb], strings=members[mb:], force_density=sigma,
                     supports=np.reshape(fixed, (dim, n)))


@settings(max_examples=40, deadline=None)
@given(s=matlab_structures(), connectivity=st.sampled_from(["matrix", "index"]))
def test_matlab_json_round_trip_random(s: Structure, connectivity: str) -> None:
    d = json.loads(tio.dumps(s, "matlab-json") if connectivity == "matrix" else
                   json.dumps(to_matlab_dict(s, connectivity="index", dense=True)))
    assert_same(from_matlab_dict(d, strict=True), s)
