"""The one atomic writer (tenseg.io.atomic): every writing failure of issue 10 is an OutputError.

Each case checks the three promises: the error names the user's path (never
the temporary one), the target is untouched, and no temporary file is left.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

import matplotlib
import pytest

import tenseg
from tenseg.dynamics import rod_model
from tenseg.dynamics.integrate import RK4, simulate
from tenseg.dynamics.result import SimulationResult
from tenseg.errors import FileFormatError, OutputError, TensegError
from tenseg.io import save
from tenseg.io.atomic import atomic_write
from tenseg.plot import save_figure
from tenseg.topologies import planar_cross, regular_prism

matplotlib.use("Agg")
import matplotlib.pyplot as plt

posix = pytest.mark.skipif(os.name != "posix", reason="POSIX files, modes and FIFOs")


def _temporaries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _failing(name: str, code: int, monkeypatch: pytest.MonkeyPatch) -> None:
    def fail(*args: object) -> None:
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(os, name, fail)


def test_output_error_is_a_tenseg_error_and_an_oserror() -> None:
    assert issubclass(OutputError, TensegError) and issubclass(OutputError, OSError)
    assert tenseg.OutputError is OutputError
    e = OutputError("cannot write x", path="x", errno=errno.ENOSPC)
    assert str(e) == "cannot write x" and e.errno == errno.ENOSPC and e.path == "x"


def test_writes_and_replaces(tmp_path: Path) -> None:
    target = tmp_path / "a.bin"
    atomic_write(target, b"one")
    atomic_write(str(target), lambda f: f.write(b"two"))
    assert target.read_bytes() == b"two"
    assert _temporaries(tmp_path) == []


@pytest.mark.parametrize("code, words", [(errno.ENOSPC, "no space left"),
                                         (errno.EFBIG, "file-size limit")])
def test_full_disk_and_file_size_limit(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                       code: int, words: str) -> None:
    target = tmp_path / "s.json"
    target.write_bytes(b"old")
    _failing("fsync", code, monkeypatch)
    with pytest.raises(OutputError, match=words) as info:
        atomic_write(target, b"new")
    assert str(target) in str(info.value) and ".tmp" not in str(info.value)
    assert info.value.errno == code
    assert target.read_bytes() == b"old"
    assert _temporaries(tmp_path) == []


def test_write_raising_enospc_inside_the_content_function(tmp_path: Path) -> None:
    target = tmp_path / "fig.png"

    def writer(f: object) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    with pytest.raises(OutputError, match=r"fig\.png: no space left"):
        atomic_write(target, writer)
    assert not target.exists() and _temporaries(tmp_path) == []


def test_missing_folder(tmp_path: Path) -> None:
    target = tmp_path / "nope" / "s.json"
    with pytest.raises(OutputError, match="does not exist; create it first") as info:
        atomic_write(target, b"x")
    assert str(target) in str(info.value)
    assert not target.parent.exists()


@posix
@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0,
                    reason="running as root: chmod does not stop root writing to the folder")
def test_read_only_folder(tmp_path: Path) -> None:
    folder = tmp_path / "ro"
    folder.mkdir()
    target = folder / "s.json"
    target.write_bytes(b"old")
    folder.chmod(0o555)
    try:
        with pytest.raises(OutputError, match="not writable") as info:
            atomic_write(target, b"new")
        assert str(target) in str(info.value)
        assert target.read_bytes() == b"old"
        assert _temporaries(folder) == []
    finally:
        folder.chmod(0o755)


@posix
def test_read_only_target_is_refused_unless_asked(tmp_path: Path) -> None:
    target = tmp_path / "s.json"
    target.write_bytes(b"old")
    target.chmod(0o444)
    with pytest.raises(OutputError, match=r"s\.json: the file is read-only; make it writable"):
        atomic_write(target, b"new")
    assert target.read_bytes() == b"old" and _temporaries(tmp_path) == []
    atomic_write(target, b"new", replace_special=True)
    assert target.read_bytes() == b"new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o444  # keeps its mode


@posix
def test_fifo_is_refused(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match=r"pipe\.json: it is a FIFO .* not a regular file"):
        atomic_write(fifo, b"x")
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and _temporaries(tmp_path) == []


@posix
def test_device_node_is_refused() -> None:
    with pytest.raises(OutputError, match="refusing to replace /dev/null: it is a character"):
        atomic_write("/dev/null", b"x")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_directory_is_refused_even_when_asked(tmp_path: Path) -> None:
    folder = tmp_path / "d.json"
    folder.mkdir()
    (folder / "keep").write_bytes(b"k")
    for special in (False, True):
        with pytest.raises(OutputError, match=r"d\.json: it is a directory"):
            atomic_write(folder, b"x", replace_special=special)
    assert (folder / "keep").read_bytes() == b"k" and _temporaries(tmp_path) == []


@posix
def test_name_of_250_characters(tmp_path: Path) -> None:
    # the old temporary name (".{name}.{12 hex}.tmp") was 268 characters, over the limit of 255
    target = tmp_path / ("s" * 245 + ".json")
    assert len(target.name) == 250
    atomic_write(target, b"x")
    assert target.read_bytes() == b"x" and _temporaries(tmp_path) == []


@posix
def test_name_too_long(tmp_path: Path) -> None:
    target = tmp_path / ("s" * 300 + ".json")
    with pytest.raises(OutputError, match="too long for this file system; choose a shorter"):
        atomic_write(target, b"x")
    assert _temporaries(tmp_path) == []


@posix
def test_symlink_loop(tmp_path: Path) -> None:
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    a.symlink_to(b)
    b.symlink_to(a)
    with pytest.raises(OutputError, match=r"a\.json: the path is a loop of symbolic links"):
        atomic_write(a, b"x")
    assert a.is_symlink() and b.is_symlink() and _temporaries(tmp_path) == []


def test_keyboard_interrupt_leaves_no_temporary(tmp_path: Path) -> None:
    target = tmp_path / "s.json"
    target.write_bytes(b"old")

    def interrupted(f: object) -> None:
        f.write(b"half")  # type: ignore[attr-defined]
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(target, interrupted)
    assert target.read_bytes() == b"old" and _temporaries(tmp_path) == []


def test_failing_rename_names_the_user_path(tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "s.json"
    target.write_bytes(b"old")
    _failing("replace", errno.EIO, monkeypatch)
    with pytest.raises(OutputError, match=r"cannot write .*s\.json: Input/output error"):
        atomic_write(target, b"new")
    assert target.read_bytes() == b"old" and _temporaries(tmp_path) == []


# ------------------------------------------------------------------ modes of every output
@posix
def test_new_files_follow_the_umask(tmp_path: Path) -> None:

    old = os.umask(0o027)
    try:
        wanted = 0o666 & ~_umask()
        paths = [save(planar_cross(), tmp_path / "s.json")]
        fig, ax = plt.subplots()
        ax.plot([0, 1])
        save_figure(fig, tmp_path / "f.png")
        plt.close(fig)
        paths.append(tmp_path / "f.png")
        run = _small_result()
        paths.append(run.save(tmp_path / "r.npz"))
    finally:
        os.umask(old)
    assert wanted == 0o640
    for p in paths:
        assert stat.S_IMODE(p.stat().st_mode) == wanted, p
    assert _temporaries(tmp_path) == []


def _small_result() -> SimulationResult:
    # a few RK4 steps of the prism of Sec. 5 (kept tiny: only the file is under test)
    model = rod_model(regular_prism(3))
    return simulate(model, 0.01, model.perturbed_state(1e-3, seed=1), integrator=RK4(1e-3))


def test_figure_with_unknown_extension_writes_nothing(tmp_path: Path) -> None:
    fig, _ = plt.subplots()
    try:
        with pytest.raises(FileFormatError, match=r"x\.foo: matplotlib cannot write \.foo "
                                                  r"figures; use one of .*\.png"):
            save_figure(fig, tmp_path / "x.foo")
    finally:
        plt.close(fig)
    assert list(tmp_path.iterdir()) == []


@posix
def test_figure_and_result_refuse_a_fifo(tmp_path: Path) -> None:
    fifo = tmp_path / "f.png"
    os.mkfifo(fifo)
    fig, _ = plt.subplots()
    try:
        with pytest.raises(OutputError, match=r"f\.png: it is a FIFO"):
            save_figure(fig, fifo)
    finally:
        plt.close(fig)
    npz = tmp_path / "r.npz"
    os.mkfifo(npz)
    with pytest.raises(OutputError, match=r"r\.npz: it is a FIFO"):
        _small_result().save(npz)
    assert _temporaries(tmp_path) == []


def test_unwritable_folder_reported_even_as_root(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    # the chmod test above is skipped as root; here the refusal comes from os.open itself
    target = tmp_path / "s.json"
    target.write_bytes(b"old")
    _failing("open", errno.EACCES, monkeypatch)
    with pytest.raises(OutputError, match=r"s\.json: the folder .* is not writable"):
        atomic_write(target, b"new")
    monkeypatch.undo()
    assert target.read_bytes() == b"old" and _temporaries(tmp_path) == []
