"""Progress of the long computations: the stages that ``tenseg design`` shows as a bar."""

from __future__ import annotations

import io
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import pytest
from click.testing import CliRunner

import tenseg.cli as cli
from tenseg._progress import reporting, stage
from tenseg.design.families import design
from tenseg.design.verification import verify_design


def test_stages_go_to_the_innermost_callback_and_nowhere_without_one() -> None:
    outer: list[str] = []
    inner: list[str] = []
    stage("nobody listens")  # no callback: nothing happens
    with reporting(outer.append):
        stage("a")
        with reporting(inner.append):
            stage("b")
        with reporting(None):  # None keeps the enclosing callback
            stage("c")
        stage("d")
    stage("e")
    assert (outer, inner) == (["a", "c", "d"], ["b"])


def test_a_callback_that_raises_leaves_no_callback_behind() -> None:
    def boom(name: str) -> None:
        raise RuntimeError(name)

    with pytest.raises(RuntimeError, match="x"), reporting(boom):
        stage("x")
    stage("y")  # would raise if boom were still set


def test_the_dbar_design_and_its_check_report_build_solve_size_compare() -> None:
    seen: list[str] = []
    result = design("dbar", N=3, n=2, progress=seen.append)
    # the loaded case and one prestress case per level, then the sizing
    assert seen == ["build", "solve", "solve", "solve", "size"]
    checked: list[str] = []
    check = verify_design("dbar", N=3, n=2, progress=checked.append)
    assert checked == ["build", "solve", "solve", "solve", "size", "compare"]
    # the stages change nothing that is computed
    assert check.agrees
    assert design("dbar", N=3, n=2).to_dict() == result.to_dict()


@pytest.mark.parametrize("family", ["prism", "plate", "clothesline"])
def test_every_built_design_solves_then_sizes(family: str) -> None:
    seen: list[str] = []
    design(family, progress=seen.append)
    assert seen[0] == "build" and seen[-1] == "size" and "solve" in seen


def _record_bars(monkeypatch: pytest.MonkeyPatch) -> list[dict[str, Any]]:
    """Replace the command line's progress bar by one that records its label, stages,
    setting and the stages reported; returns the list the bars are appended to."""
    bars: list[dict[str, Any]] = []

    @contextmanager
    def recorded(label: str, stages: Sequence[str], *, enabled: bool | None = None
                 ) -> Iterator[Callable[[str], None]]:
        bar: dict[str, Any] = {"label": label, "stages": list(stages), "enabled": enabled,
                               "seen": []}
        bars.append(bar)
        yield bar["seen"].append

    # each command's own name for it (imported from tenseg.cli.options)
    for command in ("analyze", "design", "draw", "export", "view"):
        monkeypatch.setattr(f"tenseg.cli.{command}.progress_stages", recorded)
    return bars


def test_the_design_command_shows_its_stages_on_a_bar(monkeypatch: pytest.MonkeyPatch
                                                      ) -> None:
    bars = _record_bars(monkeypatch)
    runner = CliRunner()
    res = runner.invoke(cli.main, ["design", "dbar", "--N", "3", "--n", "2", "--verify"])
    assert res.exit_code == 0, res.output
    (bar,) = bars
    assert bar["label"] == "design dbar" and bar["enabled"] is None  # on a terminal only
    assert bar["stages"] == ["build", "solve", "size", "verify: build", "verify: solve",
                             "verify: size", "verify: compare"]
    # every stage reported is one of the bar's, in the bar's order
    order = [bar["stages"].index(name) for name in bar["seen"]]
    assert order == sorted(order) and set(bar["seen"]) == set(bar["stages"])
    res = runner.invoke(cli.main, ["design", "tbar", "--n", "2", "--json"])
    assert res.exit_code == 0, res.output
    assert bars[-1]["enabled"] is False and bars[-1]["stages"] == ["build", "solve", "size"]


def test_the_bar_is_drawn_on_a_terminal_and_gone_at_the_end(monkeypatch: pytest.MonkeyPatch
                                                            ) -> None:
    class Terminal(io.StringIO):
        def isatty(self) -> bool:
            return True

    tty = Terminal()
    monkeypatch.setattr("sys.stderr", tty)
    with cli.progress_stages("design dbar", ["build", "solve"]) as step:
        step("build")
        step("solve")
    text = tty.getvalue()
    assert "design dbar: " in text and "2/2" in text
    quiet = io.StringIO()  # not a terminal: nothing
    monkeypatch.setattr("sys.stderr", quiet)
    with cli.progress_stages("design dbar", ["build"]) as step:
        step("build")
    assert quiet.getvalue() == ""


@pytest.mark.parametrize(("args", "label", "stages", "big_args"), [
    (["draw", "prism", "-o", "{tmp}/p.png"], "draw prism", ["draw", "save"],
     ["draw", "tower", "--n", "400", "-o", "{tmp}/t.png"]),
    (["export", "prism", "-o", "{tmp}/p.vtp"], "export prism", ["members", "write"],
     ["export", "tower", "--n", "400", "-o", "{tmp}/t.vtp"]),
    (["view", "prism", "-o", "{tmp}/p.html"], "view prism", ["members", "page"],
     ["view", "prism", "--simulate", "--t", "0.001", "-o", "{tmp}/s.html"]),
], ids=["draw", "export", "view"])
def test_draw_export_and_view_show_their_stages_where_they_take_a_while(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Any, args: list[str], label: str,
        stages: list[str], big_args: list[str]) -> None:
    """Issue 16: a bar on every phase over 1 s.  Saving the PNG of a 5,000-stage tower takes
    1 s, its MJCF 1.5 s, a simulation in the view seconds: those get a bar (on a terminal);
    a prism does not."""
    bars = _record_bars(monkeypatch)
    runner = CliRunner()
    res = runner.invoke(cli.main, [a.format(tmp=tmp_path) for a in args])
    assert res.exit_code == 0, res.output
    assert (bars[-1]["label"], bars[-1]["stages"]) == (label, stages)
    assert bars[-1]["enabled"] is False and bars[-1]["seen"] == stages  # quick: no bar
    res = runner.invoke(cli.main, [a.format(tmp=tmp_path) for a in big_args])
    assert res.exit_code == 0, res.output
    assert bars[-1]["enabled"] is None  # a bar on a terminal
    assert bars[-1]["seen"] == bars[-1]["stages"]
