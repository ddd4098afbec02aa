"""Optional extras: whatever needs one and lacks it says so in one line, naming the extra.

The quick tests run tenseg in a subprocess whose import system refuses
matplotlib, plotly and mujoco (a ``sys.meta_path`` finder raising
``ModuleNotFoundError``, as a missing package does), so that they run where the
extras are installed.  The slow test builds a real virtual environment with
the core dependencies only (``pip install <repo>``) and runs the commands there.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import venv
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
PLOT = 'pip install "tenseg[plot]"'
VIEW = 'pip install "tenseg[view]"'

#: Runs in the subprocess: the import blocker, then each case (a command line or Python code),
#: recording exit status, stderr and any exception; the results go to the file argv[2].
DRIVER = textwrap.dedent('''
    import contextlib, io, json, os, sys, traceback

    BLOCKED = set(os.environ["BLOCKED"].split(","))

    class Blocker:
        """A meta-path finder that makes the blocked packages look not installed."""
        def find_spec(self, name, path=None, target=None):
            if name.partition(".")[0] in BLOCKED:
                raise ModuleNotFoundError(f"No module named {name!r}", name=name)
            return None

    sys.meta_path.insert(0, Blocker())
    from tenseg.cli import main

    results = []
    for case in json.loads(open(sys.argv[1]).read()):
        err, out = io.StringIO(), io.StringIO()
        result = {"code": 0, "exception": None}
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            try:
                if "argv" in case:
                    main(case["argv"], prog_name="tenseg")
                else:
                    exec(case["python"], {})
            except SystemExit as exc:
                result["code"] = exc.code
            except BaseException as exc:
                result["exception"] = {"message": str(exc),
                                       "bases": [c.__name__ for c in type(exc).__mro__],
                                       "traceback": traceback.format_exc()}
        result["stderr"] = err.getvalue()
        results.append(result)
    with open(sys.argv[2], "w") as f:
        json.dump(results, f)
''')


def run_blocked(tmp_path: Path, cases: list[dict], blocked: str = "matplotlib,mpl_toolkits,"
                "plotly,mujoco") -> list[dict]:
    """Run the cases in one subprocess without the blocked packages; their results."""
    driver, spec, out = tmp_path / "driver.py", tmp_path / "cases.json", tmp_path / "out.json"
    driver.write_text(DRIVER)
    spec.write_text(json.dumps(cases))
    env = {**os.environ, "BLOCKED": blocked, "PYTHONPATH": str(REPO / "src")}
    proc = subprocess.run([sys.executable, str(driver), str(spec), str(out)], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    return json.loads(out.read_text())


def _one_line(result: dict, expected: str) -> None:
    assert result["exception"] is None, result["exception"]["traceback"]
    assert (result["code"], result["stderr"].splitlines()) == (2, [expected])


CLI = [
    (["draw", "prism", "-o", "x.png"], f"error: tenseg draw needs matplotlib: {PLOT}"),
    (["draw", "tbar", "--color-by", "force", "-o", "t.svg"],
     f"error: tenseg draw needs matplotlib: {PLOT}"),
    (["analyze", "prism", "--report", "r.html"],
     f"error: tenseg analyze --report needs matplotlib: {PLOT}"),
    (["view", "prism", "-o", "v.html"], f"error: tenseg view needs plotly: {VIEW}"),
    (["view", "class1-prism", "--simulate", "0.01", "-o", "w.html"],
     f"error: tenseg view needs plotly: {VIEW}"),
]

#: Python code and the message of the MissingDependencyError it raises.
METHODS = [
    ("from tenseg.topologies import planar_cross\n"
     "from tenseg.statics import modes\n"
     "modes(planar_cross().with_stiffness(bars=5.0, strings=2.0)).plot()",
     f"ModesResult.plot() needs matplotlib: {PLOT}"),
    ("from tenseg.topologies import class1_prism\n"
     "from tenseg.dynamics import RK4, rod_model, simulate\n"
     "m = rod_model(class1_prism())\n"
     "simulate(m, (0.0, 1e-3), m.perturbed_state(0.01), integrator=RK4(1e-3)).plot()",
     f"SimulationResult.plot() needs matplotlib: {PLOT}"),
    ("from tenseg.design.families import design\n"
     "design('tbar', eps=0.05, alpha_deg=15.0).plot()",
     f"DesignResult.plot() needs matplotlib: {PLOT}"),
    ("import tenseg.plot\n"
     "from tenseg.topologies import regular_prism\n"
     "tenseg.plot.draw(regular_prism())",
     f"tenseg.plot needs matplotlib: {PLOT}"),
    ("import tenseg.plot\n"
     "tenseg.plot.render_figure(lambda: None, 'f.png')",
     f"tenseg.plot needs matplotlib: {PLOT}"),
    # the functions of tenseg.plot called directly, each of the modules that makes a figure
    ("from tenseg.topologies import planar_cross\n"
     "from tenseg.statics import modes\n"
     "from tenseg.plot import plot_modes\n"
     "plot_modes(modes(planar_cross().with_stiffness(bars=5.0, strings=2.0)))",
     f"tenseg.plot needs matplotlib: {PLOT}"),
    ("from tenseg.topologies import class1_prism\n"
     "from tenseg.dynamics import RK4, rod_model, simulate\n"
     "from tenseg.plot.dynamics import plot_simulation\n"
     "m = rod_model(class1_prism())\n"
     "plot_simulation(simulate(m, (0.0, 1e-3), m.initial_state(), integrator=RK4(1e-3)))",
     f"tenseg.plot needs matplotlib: {PLOT}"),
    ("import numpy as np\n"
     "from tenseg.topologies import planar_cross\n"
     "from tenseg.plot import draw_modes\n"
     "s = planar_cross()\n"
     "draw_modes(s, [np.ones_like(s.nodes)])",
     f"tenseg.plot needs matplotlib: {PLOT}"),
    ("from tenseg.plot import plot_curves_over\n"
     "plot_curves_over(None, [1.0, 2.0], [[1.0, 2.0]], labels=['a'])",
     f"tenseg.plot needs matplotlib: {PLOT}"),
    ("from tenseg.report import analyze\n"
     "from tenseg.topologies import regular_prism\n"
     "from tenseg.view.page import write_report\n"
     "s = regular_prism()\n"
     "write_report(s, analyze(s), 'r.html')",
     f"the report page needs matplotlib: {PLOT}"),
    ("from tenseg.topologies import regular_prism\n"
     "from tenseg.view import write_view\n"
     "write_view(regular_prism(), 'v.html')",
     f"the interactive view needs plotly: {VIEW}"),
]


@pytest.fixture(scope="module")
def blocked_results(tmp_path_factory):
    """Every quick case, run once in one subprocess (starting Python is the slow part)."""
    cases = [{"argv": argv} for argv, _ in CLI] + [{"python": code} for code, _ in METHODS]
    cases += [{"argv": ["analyze", "prism"]}, {"argv": ["generate", "prism", "-o", "p.json"]}]
    cases += [{"python": "from tenseg.topologies import planar_cross\n"
                         "s = planar_cross()\n"
                         "assert s._repr_png_() is None\n"
                         "print(s._repr_html_(), file=__import__('sys').stderr)"}]
    tmp = tmp_path_factory.mktemp("blocked")
    return tmp, run_blocked(tmp, cases)


@pytest.mark.parametrize(("index", "expected"), [(i, e) for i, (_, e) in enumerate(CLI)],
                         ids=[" ".join(a[:2]) for a, _ in CLI])
def test_a_command_without_its_extra_is_one_line_and_exit_2(blocked_results, index, expected):
    tmp, results = blocked_results
    _one_line(results[index], expected)
    # nothing written, no temporary file left
    assert not {"x.png", "t.svg", "r.html", "v.html", "w.html"} & {p.name for p in tmp.iterdir()}


@pytest.mark.parametrize(("index", "expected"),
                         [(len(CLI) + i, e) for i, (_, e) in enumerate(METHODS)],
                         ids=[e.split(" needs")[0] for _, e in METHODS])
def test_a_method_without_its_extra_raises_missing_dependency_error(blocked_results, index,
                                                                   expected):
    _, results = blocked_results
    exc = results[index]["exception"]
    assert exc is not None, results[index]
    assert exc["message"] == expected, exc["traceback"]
    # a TensegError that is also an ImportError (except ImportError keeps working)
    assert {"MissingDependencyError", "TensegError", "ImportError"} <= set(exc["bases"])


def test_what_needs_no_extra_works_without_them(blocked_results):
    tmp, results = blocked_results
    analyze, generate, notebook = results[len(CLI) + len(METHODS):]
    for r in (analyze, generate, notebook):
        assert (r["code"], r["exception"]) == (0, None), r
    assert (tmp / "p.json").is_file()
    # the notebook view is the table, with the extra to install in place of the picture
    assert "<table>" in notebook["stderr"] and "<img" not in notebook["stderr"]
    assert "The picture needs matplotlib: pip install &quot;tenseg[plot]&quot;" in \
        notebook["stderr"]


def test_the_report_page_is_written_without_plotly(tmp_path):
    """plotly is optional for the report: only matplotlib (its pictures) is required."""
    [r] = run_blocked(tmp_path, [{"argv": ["analyze", "prism", "--report", "r.html"]}],
                      blocked="plotly")
    assert (r["code"], r["exception"]) == (0, None), r
    assert "error" not in r["stderr"] and (tmp_path / "r.html").is_file()


def test_require_messages():
    from tenseg._optional import available, require
    from tenseg.errors import MissingDependencyError, TensegError

    assert require("json", "plot", "x").__name__ == "json" and available("json")
    assert not available("tenseg_no_such_module")
    with pytest.raises(MissingDependencyError) as info:
        require("tenseg_no_such_module.sub", "view", "tenseg view")
    assert str(info.value) == 'tenseg view needs tenseg_no_such_module: pip install "tenseg[view]"'
    assert isinstance(info.value, ImportError) and isinstance(info.value, TensegError)
    assert (info.value.name, info.value.extra) == ("tenseg_no_such_module", "view")


def test_require_names_a_broken_install(tmp_path, monkeypatch):
    """Installed but failing to import (a dependency of its own missing): said so, one line."""
    pkg = tmp_path / "tenseg_broken_pkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("import tenseg_absent_dependency\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    from tenseg._optional import require
    from tenseg.errors import MissingDependencyError

    with pytest.raises(MissingDependencyError) as info:
        require("tenseg_broken_pkg", "plot", "tenseg draw")
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith("tenseg draw needs tenseg_broken_pkg, which is installed but "
                              "fails to import (No module named 'tenseg_absent_dependency')")
    assert message.endswith('pip install --force-reinstall "tenseg[plot]"')


@pytest.mark.slow
def test_core_install_without_extras(tmp_path):
    """A real ``pip install <repo>`` (core dependencies only, from PyPI or pip's cache)."""
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    bindir = env_dir / ("Scripts" if os.name == "nt" else "bin")
    py = bindir / "python"
    proc = subprocess.run([str(py), "-m", "pip", "install", "--quiet",
                           "--disable-pip-version-check", str(REPO)],
                          capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        pytest.skip("cannot install tenseg's core dependencies here (no network?): "
                    + (proc.stderr.strip().splitlines() or ["pip failed"])[-1])
    check = subprocess.run([str(py), "-c", "import importlib.util as u; print([m for m in "
                            "('matplotlib', 'plotly', 'mujoco') if u.find_spec(m)])"],
                           capture_output=True, text=True, timeout=60)
    assert check.stdout.strip() == "[]", check  # a venv without the extras
    work = tmp_path / "work"
    work.mkdir()

    def tenseg(*args: str) -> subprocess.CompletedProcess[str]:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        return subprocess.run([str(bindir / "tenseg"), *args], cwd=work, env=env,
                              capture_output=True, text=True, timeout=120)

    r = tenseg("draw", "prism", "-o", "x.png")
    assert (r.returncode, r.stderr.splitlines()) == (
        2, [f"error: tenseg draw needs matplotlib: {PLOT}"])
    r = tenseg("analyze", "prism", "--report", "r.html")
    assert (r.returncode, r.stderr.splitlines()) == (
        2, [f"error: tenseg analyze --report needs matplotlib: {PLOT}"])
    assert sorted(p.name for p in work.iterdir()) == []
    r = tenseg("analyze", "prism")
    assert r.returncode == 0 and "stable" in r.stdout, r.stderr
