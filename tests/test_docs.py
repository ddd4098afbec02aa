"""The documentation stays true: generators have pictures, links resolve, README opens right,
the site builds without warnings and its reference covers every public name."""

import re
import sys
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


def _make_api():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_api", ROOT / "docs" / "make_api.py")
    make_api = importlib.util.module_from_spec(spec)
    sys.modules["make_api"] = make_api  # its dataclass looks its module up there
    spec.loader.exec_module(make_api)
    return make_api


def test_api_reference_is_up_to_date():
    make_api = _make_api()
    stale = "is stale: run .venv/bin/python docs/make_api.py"
    assert (ROOT / "docs" / "api.md").read_text() == make_api.render(), f"docs/api.md {stale}"
    pages = make_api.render_reference()
    on_disk = {p.name for p in (ROOT / "docs" / "reference").glob("*.md")}
    assert on_disk == set(pages), f"docs/reference/ {stale}"
    for name, text in pages.items():
        assert (ROOT / "docs" / "reference" / name).read_text() == text, (
            f"docs/reference/{name} {stale}")


_DIRECTIVE = re.compile(r"^\.\. (?:autofunction|autoclass|autoexception):: (\S+)$", re.M)
_DATA = re.compile(r"^\.\. py:data:: (\w+)\n   :module: (\S+)$", re.M)


def _documented() -> list[str]:
    """Every object the reference pages document, by the name they give it."""
    names = []
    for page in (ROOT / "docs" / "reference").glob("*.md"):
        text = page.read_text()
        names += _DIRECTIVE.findall(text)
        names += [f"{module}.{name}" for name, module in _DATA.findall(text)]
    return names


def _resolve(dotted: str):
    """The object at a dotted path, by attribute access from the top package."""
    import importlib

    parts = dotted.split(".")
    obj = importlib.import_module(parts[0])
    for i, part in enumerate(parts[1:], start=2):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            # a submodule that nothing has imported yet (the order of the tests decides)
            obj = importlib.import_module(".".join(parts[:i]))
    return obj


def test_reference_documents_every_public_name_of_every_listed_module():
    import importlib
    import inspect

    documented = _documented()
    assert len(documented) == len(set(documented)), "an object is documented twice"
    objects = {id(_resolve(name)) for name in documented}
    data = {(name.rsplit(".", 1)[1], id(_resolve(name))) for name in documented}
    missing = []
    for modname in _make_api().MODULES:
        module = importlib.import_module(modname)
        public = getattr(module, "__all__", None) or [
            n for n in vars(module) if not n.startswith("_")]
        for name in public:
            obj = getattr(module, name)
            if inspect.ismodule(obj):
                continue
            found = id(obj) in objects if callable(obj) else (name, id(obj)) in data
            if not found:
                missing.append(f"{modname}.{name}")
    assert not missing, f"not in docs/reference/: {missing}; run docs/make_api.py"


def test_every_public_module_is_in_the_reference():
    import pkgutil

    import tenseg

    make_api = _make_api()
    listed = set(make_api.MODULES) | set(make_api.NOT_IN_REFERENCE)
    public = {f"tenseg.{m.name}" for m in pkgutil.iter_modules(tenseg.__path__)
              if not m.name.startswith("_")}
    assert public <= listed, (
        f"add {sorted(public - listed)} to MODULES in docs/make_api.py (or NOT_IN_REFERENCE)")


def _all_modules() -> list[str]:
    import pkgutil

    import tenseg

    return ["tenseg", *sorted(m.name for m in pkgutil.walk_packages(tenseg.__path__, "tenseg."))]


# Modules that a function of the same name exported by their package still hides (none now:
# keep the mechanism, so that a new one is declared here with its reason).
_HIDDEN: set[str] = set()


@pytest.mark.parametrize("modname", [
    pytest.param(m, marks=pytest.mark.xfail(
        strict=True, reason="the package exports a function of the module's name"))
    if m in _HIDDEN else m for m in _all_modules()])
def test_every_module_is_reachable_as_a_module(modname):
    """``tenseg.topologies.tbars`` by attribute access is the module, not a function.

    ``import a.b.c as m`` and Sphinx's cross-references walk the attributes: a function
    exported under the module's name would stand in for the module and its notes.
    """
    import importlib
    import inspect

    try:
        importlib.import_module(modname)
    except ModuleNotFoundError as exc:
        if exc.name not in ("matplotlib", "plotly", "mujoco"):
            raise
        pytest.skip(f"{modname} needs the optional {exc.name}")
    assert inspect.ismodule(_resolve(modname)), (
        f"{modname} is a {type(_resolve(modname)).__name__}, not the module: rename the module")


def test_modules_named_in_docstrings_and_pages_import():
    import importlib

    pattern = re.compile(r":mod:`~?(tenseg(?:\.\w+)*)`")
    named = set()
    for path in [*(ROOT / "src").rglob("*.py"), *(ROOT / "docs").rglob("*.md")]:
        named.update(pattern.findall(path.read_text()))
    assert "tenseg.topologies.tbars" in named
    for modname in sorted(named):
        try:
            importlib.import_module(modname)
        except ImportError as exc:
            pytest.fail(f"{modname}, named with :mod:, does not import: {exc}")


@pytest.mark.slow
def test_the_site_builds_without_warnings(tmp_path):
    """``make docs``: Sphinx with MyST and autodoc, warnings as errors."""
    import subprocess

    pytest.importorskip("sphinx", reason="the docs extra (Sphinx) is not installed")
    pytest.importorskip("myst_parser", reason="the docs extra (myst-parser) is not installed")
    out = tmp_path / "html"
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-j", "1", "-b", "html",
         "-d", str(tmp_path / "doctrees"), str(ROOT / "docs"), str(out)],
        capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-4000:]
    pages = {p.relative_to(out).with_suffix("").as_posix() for p in out.rglob("*.html")}
    for md in (ROOT / "docs").rglob("*.md"):
        assert md.relative_to(ROOT / "docs").with_suffix("").as_posix() in pages
    # autodoc filled the reference: every documented name is an anchor of its page
    html = "".join(p.read_text() for p in (out / "reference").glob("*.html"))
    absent = [n for n in _documented() if f'id="{n}"' not in html]
    assert not absent, f"documented but not rendered: {absent[:10]}"
    # the gallery's pictures are in the site
    gallery = (out / "gallery.html").read_text()
    shown = re.findall(r"\]\((gallery/[^)]+\.png)\)", (ROOT / "docs" / "gallery.md").read_text())
    assert shown
    for png in shown:
        assert (out / "_images" / Path(png).name).is_file(), f"{png} not copied into the site"
        assert Path(png).name in gallery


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
