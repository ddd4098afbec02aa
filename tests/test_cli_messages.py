"""Messages that used to mislead (issue 16, item 6): each says what is really wrong, one line."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import click
import pytest
from click.testing import CliRunner

from tenseg.cli import _Commands, main
from tenseg.errors import FileFormatError, MissingFileError, OutputError, StructureError

REPO = Path(__file__).resolve().parents[1]
COMMANDS = "analyze, control, design, draw, export, formfind, generate, simulate, solve, view"


@pytest.fixture
def runner():
    return CliRunner()


def _lines(res) -> list[str]:
    return res.output.splitlines()  # stdout and stderr: exactly the one line


# --------------------------------------------------------------- a missing simulation file
def test_view_of_a_missing_simulation_file(runner, tmp_path, monkeypatch):
    """Was: "cannot write the standard output: no simulation file missing.npz"."""
    pytest.importorskip("plotly", reason="tenseg view needs plotly (pip install tenseg[view])")
    monkeypatch.chdir(tmp_path)
    res = runner.invoke(main, ["view", "prism", "--simulation", "missing.npz"])
    assert (res.exit_code, _lines(res)) == (2, ["error: no simulation file missing.npz"])
    assert os.listdir(".") == []


def test_load_simulation_of_a_missing_file_is_a_tenseg_error(tmp_path):
    from tenseg.dynamics import load_simulation

    with pytest.raises(MissingFileError) as info:
        load_simulation(tmp_path / "none.npz")
    assert str(info.value) == f"no simulation file {tmp_path / 'none.npz'}"
    # still what it was: a FileNotFoundError (ENOENT), and now a FileFormatError too
    assert isinstance(info.value, FileNotFoundError) and isinstance(info.value, FileFormatError)
    assert info.value.errno == errno.ENOENT


def _group_raising(exc: BaseException) -> click.Group:
    @click.group(cls=_Commands)
    def group() -> None:
        pass

    @group.command()
    def boom() -> None:
        raise exc

    return group


def test_an_oserror_with_a_message_only_is_not_called_a_write_failure(capsys):
    """An OSError raised with a message (no errno) is that message, not "cannot write ..."."""
    with pytest.raises(SystemExit) as info:
        _group_raising(FileNotFoundError("no simulation file x.npz")).main(["boom"])
    assert info.value.code == 2
    assert capsys.readouterr().err.splitlines() == ["error: no simulation file x.npz"]


def test_a_tenseg_error_a_command_did_not_catch_is_one_line(runner):
    res = runner.invoke(_group_raising(StructureError("node 3 is odd; fix it")), ["boom"])
    assert (res.exit_code, _lines(res)) == (2, ["error: node 3 is odd; fix it"])


# --------------------------------------------------------------- a folder that takes no files
def test_a_folder_that_refuses_new_files_is_not_called_missing(tmp_path, monkeypatch):
    """Creating a file in /proc fails with ENOENT although /proc exists: say that."""
    from tenseg.io.atomic import atomic_write

    real_open = os.open

    def refuse(path, *args, **kwargs):
        if os.path.dirname(os.fspath(path)) == str(tmp_path):
            raise FileNotFoundError(errno.ENOENT, "No such file or directory", path)
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr(os, "open", refuse)
    with pytest.raises(OutputError) as info:
        atomic_write(tmp_path / "x.png", b"png")
    message = str(info.value)
    assert message == (f"cannot write {tmp_path / 'x.png'}: the folder {tmp_path} does not take "
                       "new files (creating one fails with 'No such file or directory', as in "
                       "a virtual file system such as /proc); choose another folder")
    assert "does not exist" not in message and info.value.errno == errno.ENOENT
    # a folder that really is missing keeps its message
    with pytest.raises(OutputError, match=r"the folder .*gone does not exist; create it first"):
        atomic_write(tmp_path / "gone" / "x.png", b"png")


@pytest.mark.skipif(not os.path.isdir("/proc/self"), reason="needs Linux's /proc")
def test_writing_into_proc(runner):
    """Was: "the folder /proc does not exist"."""
    res = runner.invoke(main, ["generate", "prism", "-o", "/proc/x.json"])
    assert res.exit_code == 2 and len(_lines(res)) == 1, res.output
    line = _lines(res)[0]
    assert line.startswith("error: cannot write /proc/x.json: the folder /proc ")
    assert "does not exist" not in line
    # root gets ENOENT from /proc, anyone else EACCES: each is named
    assert ("does not take new files" in line) or ("permission denied" in line)


# --------------------------------------------------------------- JSON errors
DOC = ('{\n  "format": "tenseg/1",\n  "dim": 2,\n  "nodes": [[0, 0], [1, 0]],\n'
       '  "bars": [],\n  "strings": [[0, 1]]\n}\n')


def test_a_truncated_json_file_has_one_at(runner, tmp_path):
    """Was: "Unterminated string starting at at line 4, column 3"."""
    path = tmp_path / "t.json"
    path.write_text(DOC[:DOC.index('"nodes"') + 3])
    res = runner.invoke(main, ["analyze", str(path)])
    assert (res.exit_code, _lines(res)) == (
        2, [f"error: {path}: not valid JSON: Unterminated string starting at line 4, column 3"])


@pytest.mark.parametrize("text", [
    *(DOC[:k] for k in range(1, len(DOC) - 1, 3)),
    '{"format": "tenseg/1", "a": "x\ny"}',           # a control character in a string
    '{"format": "tenseg/1", "a": "\\q"}',             # a bad escape
    '{"format": "tenseg/1", "a": "\\u12"}',           # a bad \\u escape
    '{"format": "tenseg/1"} x',                      # extra data
])
def test_no_json_error_says_at_at(text):
    from tenseg.io import loads

    with pytest.raises(FileFormatError) as info:
        loads(text, format="json")
    message = str(info.value)
    assert " at at " not in message and "\n" not in message
    if "not valid JSON" in message:
        assert message.count(" at line ") == 1 and " column " in message


# --------------------------------------------------------------- the class-k message
def test_simulating_the_designed_dbar_names_its_class_and_node(runner, tmp_path, monkeypatch):
    """Was: "... for stacked prisms use the class-1 snelson-tower" for a D-Bar.

    The generator's D-Bar is the topology ``tenseg design dbar --N 3 --n 3 -o d.json``
    writes (131 nodes, 27 bars at the load node), without the 2 s of sizing.
    """
    monkeypatch.chdir(tmp_path)
    res = runner.invoke(main, ["generate", "dbar", "--N", "3", "--n", "3", "-o", "d.json"])
    assert res.exit_code == 0, res.output
    res = runner.invoke(main, ["simulate", "d.json"])
    assert (res.exit_code, _lines(res)) == (2, [
        "error: the structure is class 27: 27 bars meet at node 0, but the rod model of "
        "Chapter 5 takes class-1 structures only (no two bars at a node)"])


@pytest.mark.parametrize(("name", "kwargs", "suggested"), [
    ("prism-tower", {"n": 3}, True),
    ("column", {}, True),
    ("dbar", {"N": 3, "n": 2}, False),
    ("tbar", {"N": 3, "n": 1}, False),
    ("tbar", {}, False),
    ("michell-topology", {}, False),
])
def test_the_snelson_tower_is_suggested_for_stacked_prisms_only(name, kwargs, suggested):
    from tenseg.dynamics import rod_model
    from tenseg.topologies import GENERATORS

    s = GENERATORS[name](**kwargs)
    with pytest.raises(StructureError) as info:
        rod_model(s)
    message = str(info.value)
    assert message.startswith(f"the structure is class {s.class_k}: {s.class_k} bars meet at "
                              "node ")
    assert "rod model of Chapter 5 takes class-1 structures only" in message
    assert ("snelson-tower" in message) == suggested


# --------------------------------------------------------------- unknown commands, usage
@pytest.mark.parametrize(("argv", "line"), [
    (["frobnicate"], f"error: no command 'frobnicate'; commands: {COMMANDS} (see tenseg --help)"),
    (["analyse", "prism"], "error: no command 'analyse' (did you mean analyze?); commands: "
                           f"{COMMANDS} (see tenseg --help)"),
    (["simulte"], "error: no command 'simulte' (did you mean simulate?); commands: "
                  f"{COMMANDS} (see tenseg --help)"),
])
def test_an_unknown_command_is_one_line_and_exit_2(runner, argv, line):
    """Was: click's usage, "Try 'tenseg -h' for help." and "Error: No such command"."""
    res = runner.invoke(main, argv)
    assert (res.exit_code, _lines(res)) == (2, [line])


def test_an_unknown_option_of_the_group_is_one_line(runner):
    res = runner.invoke(main, ["--frobnicate", "analyze", "prism"])
    assert res.exit_code == 2 and len(_lines(res)) == 1, res.output
    assert _lines(res)[0].startswith("error: No such option") and "--frobnicate" in res.output


def test_the_commands_listed_are_the_commands(runner):
    res = runner.invoke(main, ["--help"])
    for name in COMMANDS.split(", "):
        assert f"  {name}" in res.output


# --------------------------------------------------------------- Ctrl-C
#: Runs ``tenseg ARGS`` and touches the marker file once the main thread is inside the
#: simulation (a function of the dynamics' integrator on its stack), so that the signal
#: comes mid-run.
WATCHED = textwrap.dedent('''
    import pathlib, sys, threading, time

    marker = pathlib.Path(sys.argv[1])
    main_id = threading.main_thread().ident

    def watch():
        while True:
            frame = sys._current_frames().get(main_id)
            while frame is not None:
                code = frame.f_code  # a function of the integrator, not its import
                if code.co_filename.replace("\\\\", "/").endswith(
                        "tenseg/dynamics/integrate.py") and code.co_name != "<module>":
                    marker.touch()
                    return
                frame = frame.f_back
            time.sleep(0.02)

    threading.Thread(target=watch, daemon=True).start()
    from tenseg.cli import main
    main(sys.argv[2:], prog_name="tenseg")
''')


@pytest.mark.skipif(os.name == "nt", reason="SIGINT to a child process is POSIX")
def test_ctrl_c_is_one_line_and_exit_130(tmp_path):
    """Was: "Aborted!" and exit status 1."""
    marker = tmp_path / "running"
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    proc = subprocess.Popen([sys.executable, "-c", WATCHED, str(marker), "simulate", "prism",
                             "--t", "100"], cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not marker.exists():
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "the simulation did not start"
            time.sleep(0.05)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert (proc.returncode, err.splitlines()) == (130, ["error: interrupted"]), err
    assert out == ""


def test_ctrl_c_is_documented():
    import tenseg.cli

    doc = " ".join((tenseg.cli.__doc__ or "").split())
    assert "Ctrl-C" in doc and "130" in doc
    guide = " ".join((REPO / "docs" / "cli.md").read_text().split())
    assert "Ctrl-C" in guide and "exit status 130" in guide and "error: interrupted" in guide

