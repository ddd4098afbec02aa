"""docs/formfind.md (issue 22): every figure of docs/gallery/formfind once, its Python runs
as written and prints what the page shows, and its command lines run with the output shown."""

from __future__ import annotations

import contextlib
import io
import re
import shlex
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "formfind.md"


def test_page_shows_every_formfind_figure_once_and_is_in_the_index():
    text = PAGE.read_text()
    folder = ROOT / "docs" / "gallery" / "formfind"
    pngs = list(folder.glob("*.png"))
    assert len(pngs) == 3
    for png in pngs:  # each picture once, and no link to a picture that is not there
        assert text.count(f"](gallery/formfind/{png.name})") == 1, png.name
    for name in re.findall(r"\]\(gallery/formfind/([^)]+)\)", text):
        assert (folder / name).is_file(), name
    index = (ROOT / "docs" / "index.md").read_text()
    assert "(formfind.md)" in index and "\nformfind\n" in index
    for cite in ("Schek", "Zhang and", "Barnes", "Sec. 2.4", "Sec. 2.5"):
        assert cite in text


def _blocks(text: str) -> list[tuple[str, str | None]]:
    """Each Python block with the text block right after it (what it prints), if any."""
    pattern = re.compile(r"```python\n(.*?)```\n(?:\n```text\n(.*?)```)?", re.S)
    return [(m.group(1), m.group(2)) for m in pattern.finditer(text)]


def _same(got: str, shown: str) -> bool:
    """A printed token is what the page shows; a rounding-level number (below 1e-9, a
    residual) need only stay at that level."""
    try:
        g, w = float(got.strip("[],")), float(shown.strip("[],"))
    except ValueError:
        return got == shown
    return got == shown or (abs(w) < 1e-9 and abs(g) < 1e-9)


def _commands(text: str) -> list[tuple[str, list[str]]]:
    """The ``$ tenseg ...`` lines and the output lines shown under each."""
    out: list[tuple[str, list[str]]] = []
    for block in re.findall(r"```\n(\$ tenseg .*?)```", text, re.S):
        for line in block.splitlines():
            if line.startswith("$ "):
                out.append((line[2:], []))
            elif out:
                out[-1][1].append(line)
    return out


@pytest.mark.slow
def test_page_python_prints_what_it_shows_and_its_commands_run(tmp_path, monkeypatch):
    from click.testing import CliRunner

    from tenseg.cli import main

    monkeypatch.chdir(tmp_path)
    text = PAGE.read_text()
    blocks = _blocks(text)
    assert len(blocks) >= 5
    for code, shown in blocks:
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            exec(compile(code, "docs/formfind.md", "exec"), {})
        if shown is not None:
            got, want = buf.getvalue().split(), shown.split()
            assert len(got) == len(want), (code[:200], got)
            for g, w in zip(got, want, strict=True):
                assert _same(g, w), (code[:200], g, w)
    commands = _commands(text)
    assert {c.split()[1] for c, _ in commands} == {"formfind", "solve"}
    for command, shown in commands:
        res = CliRunner().invoke(main, shlex.split(command)[1:])
        assert res.exit_code == 0, (command, res.output)
        # the first line names the run and how it ended (numbers in the last digits
        # may differ with the BLAS); a JSON line: the same keys
        first = res.output.splitlines()[0]
        if first.startswith("{"):
            import json

            assert json.loads(first).keys() == json.loads(shown[0]).keys()
        else:
            assert first.split(":")[0] == shown[0].split(":")[0], (command, first)
