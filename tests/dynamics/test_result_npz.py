"""The hardened ``.npz`` reader: every damaged or hostile saved run is one FileFormatError.

Each file is built in ``tmp_path`` from a small synthetic run (no simulation), damaged one
way, and must be refused by :func:`load_simulation` with the file and the entry named, in
one printable line.
"""

from __future__ import annotations

import io
import json
import math
import os
import zipfile

import numpy as np
import pytest

from tenseg.dynamics.result import SimulationResult, load_simulation
from tenseg.errors import FileFormatError
from tenseg.io import npz

T, N_STATE, D, N, K, M = 3, 36, 3, 6, 3, 9


def _run() -> SimulationResult:
    rng = np.random.default_rng(0)
    energy = rng.random((T, 4))
    energy[:, 3] = energy[:, :3].sum(axis=1)
    return SimulationResult(
        times=np.linspace(0.0, 0.02, T), states=rng.random((T, N_STATE)),
        nodes=rng.random((T, D, N)), rod_points=rng.random((T, D, K)),
        rod_vectors=rng.random((T, D, K)), tensions=rng.random((T, M)),
        slack=np.zeros((T, M), dtype=bool), energy=energy, unit_error=np.zeros(T),
        steps=20, rhs_calls=80, wall_s=0.01, integrator="RK4(dt=0.001)", slack_events=0,
        projected=False, max_drift_corrected=0.0, notes=("a note",))


@pytest.fixture
def good(tmp_path):
    return _run().save(tmp_path / "run.npz")


def _members(path) -> dict[str, bytes]:
    with zipfile.ZipFile(path) as zf:
        return {i.filename: zf.read(i) for i in zf.infolist()}


def _write(path, members: dict[str, bytes], compression=zipfile.ZIP_STORED):
    with zipfile.ZipFile(path, "w", compression) as zf:
        for name, data in members.items():
            zf.writestr(name, data)
    return path


def _npy(a) -> bytes:
    buf = io.BytesIO()
    np.save(buf, np.asarray(a), allow_pickle=False)
    return buf.getvalue()


def _replace(good, tmp_path, name: str, data: bytes, out: str = "bad.npz"):
    members = _members(good)
    members[f"{name}.npy"] = data
    return _write(tmp_path / out, members)


def _refused(path, entry: str | None = None, match: str | None = None) -> str:
    with pytest.raises(FileFormatError) as info:
        load_simulation(path)
    message = str(info.value)
    assert str(path) in message
    if entry is not None:
        assert f"'{entry}'" in message, message
    if match is not None:
        assert match in message, message
    assert "\n" not in message and message.isprintable(), message
    assert type(info.value) is FileFormatError
    return message


def test_the_saved_run_loads_back(good):
    back = load_simulation(good)
    np.testing.assert_array_equal(back.nodes, _run().nodes)
    assert back.slack.dtype == bool and back.notes == ("a note",)
    assert back.summary() == _run().summary()


# ------------------------------------------------------------------ the zip container
def test_an_empty_file(tmp_path):
    (tmp_path / "empty.npz").write_bytes(b"")
    _refused(tmp_path / "empty.npz", match="empty")


def test_a_directory_or_a_fifo(tmp_path):
    (tmp_path / "dir.npz").mkdir()
    _refused(tmp_path / "dir.npz", match="not a regular file")
    if hasattr(os, "mkfifo"):
        os.mkfifo(tmp_path / "fifo.npz")  # opening it would block: never opened
        _refused(tmp_path / "fifo.npz", match="not a regular file")


@pytest.mark.parametrize("keep", [0.3, 0.6, 0.95])
def test_a_truncated_file(good, tmp_path, keep):
    data = good.read_bytes()
    bad = tmp_path / "cut.npz"
    bad.write_bytes(data[: int(len(data) * keep)])
    _refused(bad)


def test_a_bad_crc(good, tmp_path):
    # a flipped data byte of the nodes member: the CRC no longer matches
    data = bytearray(good.read_bytes())
    with zipfile.ZipFile(good) as zf:
        info = zf.getinfo("nodes.npy")
    start = info.header_offset + 30 + len(info.filename.encode()) + len(info.extra)
    data[start + info.file_size - 3] ^= 0x55
    bad = tmp_path / "crc.npz"
    bad.write_bytes(bytes(data))
    _refused(bad, "nodes", "damaged")


def test_flipped_crc_bytes_in_the_directory(good, tmp_path):
    data = bytearray(good.read_bytes())
    name = b"energy.npy"
    record = data.find(b"PK\x01\x02")  # the central directory's records
    while data[record + 46: record + 46 + len(name)] != name:
        record = data.find(b"PK\x01\x02", record + 4)
    data[record + 16: record + 18] = bytes(b ^ 0xFF for b in data[record + 16: record + 18])
    bad = tmp_path / "dircrc.npz"
    bad.write_bytes(bytes(data))
    _refused(bad, "energy", "damaged")


def test_a_member_name_that_does_not_match_its_local_header(good, tmp_path):
    data = bytearray(good.read_bytes())
    local = data.find(b"tensions.npy")  # the first occurrence: the local header
    data[local: local + 8] = b"tensionX"
    bad = tmp_path / "renamed.npz"
    bad.write_bytes(bytes(data))
    _refused(bad, "tensions", "damaged")


def test_a_renamed_member_is_a_missing_entry(good, tmp_path):
    members = _members(good)
    members["energies.npy"] = members.pop("energy.npy")
    _refused(_write(tmp_path / "bad.npz", members), "energy", "lacks energy")


def test_a_duplicate_member(good, tmp_path):
    members = list(_members(good).items())
    bad = tmp_path / "dup.npz"
    with zipfile.ZipFile(bad, "w") as zf, pytest.warns(UserWarning, match="Duplicate"):
        for name, blob in [*members, members[3]]:
            zf.writestr(name, blob)
    _refused(bad, members[3][0][:-4], "twice")


def test_too_many_entries(good, tmp_path):
    members = _members(good)
    members.update({f"x{i}.npy": _npy(0.0) for i in range(npz.MAX_NPZ_ENTRIES)})
    _refused(_write(tmp_path / "many.npz", members), match="entries, over the limit")


def test_a_zip_bomb_is_refused_before_it_is_inflated(good, tmp_path, monkeypatch):
    # ~300 KB that inflate to 64 MiB of zeros, over a limit lowered to 32 MiB (the default,
    # 1 GiB, would need a bomb of 1 MB and seconds to build): refused from the zip directory
    # alone, the member never inflated
    monkeypatch.setattr(npz, "MAX_NPZ_BYTES", 32 << 20)
    bad = tmp_path / "bomb.npz"
    with zipfile.ZipFile(bad, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as zf:
        for name, blob in _members(good).items():
            zf.writestr(name, blob)
        with zf.open("padding.npy", "w", force_zip64=True) as f:
            f.write(_npy_header(((64 << 20) // 8,)))
            chunk = bytes(1 << 22)
            for _ in range(16):
                f.write(chunk)
    assert bad.stat().st_size < 1 << 20
    message = _refused(bad, "padding", "refused before reading")
    assert "32.0 MiB" in message


def _npy_header(shape) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        buf, {"descr": "<f8", "fortran_order": False, "shape": tuple(shape)})
    return buf.getvalue()


# ------------------------------------------------------------------ the .npy headers
@pytest.mark.parametrize("at, byte", [
    (8, "("),      # the header length: the text is cut short (tokenize.TokenError before)
    (None, "("),   # the header dict's brace: no longer parses (ValueError)
])
def test_a_flipped_byte_in_a_header(good, tmp_path, at, byte):
    blob = bytearray(_members(good)["times.npy"])
    blob[blob.find(b"{") if at is None else at] = ord(byte)
    _refused(_replace(good, tmp_path, "times", bytes(blob)), "times", "not a valid .npy header")


def test_a_header_claiming_a_trillion_floats(good, tmp_path):
    blob = _npy_header((10**12,)) + bytes(8 * T)
    _refused(_replace(good, tmp_path, "times", blob), "times", "implies 8000000000000 bytes")


def test_a_member_that_is_not_npy(good, tmp_path):
    _refused(_replace(good, tmp_path, "states", b"hello world"), "states")


@pytest.mark.parametrize("entry, value, match", [
    ("times", 0.5, "expected 1 dimension"),                        # a scalar for an array
    ("steps", np.array([20, 21]), "expected 0 dimensions"),       # an array for a scalar
    ("version", math.nan, "expected int64"),                       # a NaN version
    ("version", "one", "expected int64"),                          # a text version
    ("times", np.array(["0", "1", "2"]), "expected float64"),      # text times
    ("energy", np.full((T, 4), "e"), "expected float64"),          # text energies
    ("nodes", np.full((T, D, N), "n"), "expected float64"),        # text nodes
    ("slack", np.zeros((T, M)), "expected bool"),                  # floats for flags
    ("wall_s", "fast", "expected float64"),
    ("integrator", 3.0, "expected text"),
    ("states", np.zeros((T, N_STATE), dtype=np.float32), "expected float64"),
    ("steps", -1, "negative"),
    ("wall_s", -1.0, "negative"),
])
def test_an_entry_of_the_wrong_kind(good, tmp_path, entry, value, match):
    _refused(_replace(good, tmp_path, entry, _npy(value)), entry, match)


def test_an_object_array_is_refused_without_unpickling(good, tmp_path):
    buf = io.BytesIO()
    np.save(buf, np.array([1, "a"], dtype=object), allow_pickle=True)
    _refused(_replace(good, tmp_path, "notes", buf.getvalue()), "notes", "expected text")


@pytest.mark.parametrize("entry", ["energy", "times", "nodes", "unit_error", "wall_s"])
def test_non_finite_values(good, tmp_path, entry):
    a = np.array(getattr(_run(), entry), dtype=float)
    a.reshape(-1)[-1] = np.nan if entry != "nodes" else np.inf
    _refused(_replace(good, tmp_path, entry, _npy(a)), entry, "must be finite")


def test_nan_energies_never_reach_the_summary(good, tmp_path):
    # what loaded before: summary() then held NaN, not strict JSON
    e = np.array(_run().energy)
    e[1, 0] = np.nan
    bad = _replace(good, tmp_path, "energy", _npy(e))
    _refused(bad, "energy")
    json.dumps(load_simulation(good).summary(), allow_nan=False)


def test_a_lone_surrogate_in_the_text(good, tmp_path):
    codes = np.array([0x61, 0xD800, 0x62], dtype="<u4")
    blob = _npy_header_for("<U3", ()) + codes.tobytes()
    message = _refused(_replace(good, tmp_path, "integrator", blob), "integrator", "surrogate")
    message.encode("utf-8")  # printable: no raw surrogate in the message


def _npy_header_for(descr: str, shape) -> bytes:
    buf = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        buf, {"descr": descr, "fortran_order": False, "shape": tuple(shape)})
    return buf.getvalue()


def test_a_file_name_with_a_surrogate_is_named_printably(tmp_path):
    bad = tmp_path / "bad\udcff.npz"
    try:
        bad.write_bytes(b"")
    except (UnicodeEncodeError, OSError):  # pragma: no cover - a file system without bytes
        pytest.skip("the file system cannot hold the name")
    with pytest.raises(FileFormatError) as info:
        load_simulation(bad)
    message = str(info.value)
    message.encode("utf-8")
    assert "\\udcff" in message


def test_a_deflated_run_loads(good, tmp_path):
    # numpy.savez_compressed writes deflated members: read the same way
    back = _write(tmp_path / "z.npz", _members(good), zipfile.ZIP_DEFLATED)
    assert load_simulation(back).steps == 20


# ------------------------------------------------------------------ the command line
def test_tenseg_view_with_a_damaged_simulation_is_one_line(good, tmp_path, monkeypatch):
    pytest.importorskip("plotly", reason="tenseg view needs plotly (pip install tenseg[view])")
    from click.testing import CliRunner

    from tenseg.cli import main

    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.npz").write_bytes(good.read_bytes()[:500])
    res = CliRunner().invoke(main, ["view", "prism", "--simulation", "bad.npz"])
    lines = res.output.splitlines()
    assert res.exit_code == 2, res.output
    assert len(lines) == 1 and lines[0].startswith("error: bad.npz"), lines
    (tmp_path / "empty.npz").write_bytes(b"")
    res = CliRunner().invoke(main, ["view", "prism", "--simulation", "empty.npz"])
    assert res.exit_code == 2 and res.output.splitlines() == [
        "error: empty.npz: the file is empty; expected a .npz file"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.npz", "empty.npz", "run.npz"]


def test_the_message_of_a_nan_energy(good, tmp_path):
    e = np.array(_run().energy)
    e[1, 0] = np.nan
    bad = _replace(good, tmp_path, "energy", _npy(e))
    assert _refused(bad) == (f"{bad}, entry 'energy': value[1, 0] is nan; every value must be "
                             "finite")


def test_shapes_that_disagree_are_refused_before_any_data_is_inflated(good, tmp_path,
                                                                     monkeypatch):
    # a times entry of 10^8 states (800 MB of zeros, a few MB deflated) beside states of T:
    # the headers alone refuse it; no member's data is read
    read = npz._read_member

    def never(zf, info, want, head, path, name):
        # the format and version tags are read first, alone
        assert name in ("format", "version"), f"{name} read before the shapes were checked"
        return read(zf, info, want, head, path, name)

    members = _members(good)
    members["times.npy"] = _npy_header((10**8,)) + bytes(8 * 10**8)
    bad = _write(tmp_path / "bomb.npz", members, zipfile.ZIP_DEFLATED)
    monkeypatch.setattr(npz, "_read_member", never)
    _refused(bad, match="states has shape (3, 36); expected 2 dimensions with 100000000 saved "
                        "states first")


def test_the_inflated_size_follows_the_memory_limit(good, tmp_path, monkeypatch):
    monkeypatch.setenv("TENSEG_MAX_MEMORY", "1K")
    message = _refused(good, match="more than 0.0 MiB (TENSEG_MAX_MEMORY), refused before "
                                   "reading")
    assert "MAX_NPZ_BYTES" not in message
    monkeypatch.setenv("TENSEG_MAX_MEMORY", "4G")
    assert load_simulation(good).steps == 20
