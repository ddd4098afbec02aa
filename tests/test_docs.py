"""The documentation stays true: generators have pictures, links resolve, README opens right."""

import re
from pathlib import Path

import pytest

from tenseg.topologies import GENERATORS

ROOT = Path(__file__).resolve().parents[1]


def test_readme_opens_with_the_two_commands():
    text = (ROOT / "README.md").read_text()
    block = re.search(r"```\n(.*?)```", text, re.S).group(1)
    commands = [line.split("#")[0].strip() for line in block.strip().splitlines()]
    assert commands == ["make demo", "make test"]
    makefile = (ROOT / "Makefile").read_text()
    assert re.search(r"^demo:", makefile, re.M) and re.search(r"^test:", makefile, re.M)
    assert "make test" in (ROOT / ".ci" / "run").read_text()


def test_every_generator_is_in_the_gallery_with_its_pictures():
    text = (ROOT / "docs" / "gallery.md").read_text()
    for name in GENERATORS:
        assert f"## `{name}`" in text, f"generator {name} missing from docs/gallery.md"
    for png in re.findall(r"\]\((gallery/[^)]+\.png)\)", text):
        assert (ROOT / "docs" / png).is_file(), f"docs/{png} is missing"


def test_doc_links_resolve():
    for md in (ROOT / "docs").glob("*.md"):
        for target in re.findall(r"\]\(([^)#:]+\.md)\)", md.read_text()):
            assert (md.parent / target).is_file(), f"{md.name} links to missing {target}"


def test_api_reference_is_up_to_date():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_api", ROOT / "docs" / "make_api.py")
    make_api = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(make_api)
    assert (ROOT / "docs" / "api.md").read_text() == make_api.render(), (
        "docs/api.md is stale: run .venv/bin/python docs/make_api.py")


GUIDES = [("design.md", "design", "design"), ("michell.md", "michell", "design michell")]


@pytest.mark.parametrize(("page", "gallery", "command"), GUIDES)
def test_guide_shows_every_figure_and_its_code_runs(page, gallery, command, tmp_path,
                                                    monkeypatch):
    text = (ROOT / "docs" / page).read_text()
    figures = sorted(p.name for p in (ROOT / "docs" / "gallery" / gallery).glob("*.png"))
    shown = re.findall(rf"\]\(gallery/{gallery}/([^)]+\.png)\)", text)
    assert sorted(shown) == figures, f"docs/{page} must show every {gallery} figure once"
    # the Python blocks run as written (in a scratch folder)
    monkeypatch.chdir(tmp_path)
    for block in re.findall(r"```python\n(.*?)```", text, re.S):
        exec(compile(block, f"docs/{page}", "exec"), {})


@pytest.mark.parametrize(("page", "gallery", "command"), GUIDES)
def test_guide_commands_run(page, gallery, command, tmp_path, monkeypatch):
    from click.testing import CliRunner

    from tenseg.cli import main

    text = (ROOT / "docs" / page).read_text()
    lines = [line for line in re.findall(r"^\$? ?(tenseg design .*)$", text, re.M)]
    assert any(command in line for line in lines), f"docs/{page} shows no tenseg {command}"
    monkeypatch.chdir(tmp_path)
    for line in lines:
        cmd = line.split("#")[0].split("|")[0].split()
        res = CliRunner().invoke(main, cmd[1:])
        assert res.exit_code == 0, (line, res.output)
