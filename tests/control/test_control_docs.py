"""docs/control.md: every figure of docs/gallery/control once, and its Python runs as written."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "control.md"


def test_page_shows_every_control_figure_once():
    text = PAGE.read_text()
    figures = sorted(p.name for p in (ROOT / "docs" / "gallery" / "control").glob("*.png"))
    shown = re.findall(r"\]\(gallery/control/([^)]+\.png)\)", text)
    assert sorted(shown) == figures
    for number in ("6.1", "6.3", "6.4", "6.5", "6.6", "6.7", "6.8"):
        assert f"![Fig. {number}" in text


@pytest.mark.slow
def test_page_python_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for block in re.findall(r"```python\n(.*?)```", PAGE.read_text(), re.S):
        exec(compile(block, "docs/control.md", "exec"), {})
