r"""The HTML analysis report: one self-contained page a newcomer can read.

:func:`report_html` turns an :class:`~tenseg.report.AnalysisReport` (from
:func:`tenseg.report.analyze`) and its structure into one HTML page with
inline CSS, inline PNG pictures and, where plotly is installed, the
interactive view with plotly.js inlined (nothing is fetched from the network):

- the verdict in words, first;
- the structure as the interactive 3-D view of ``tenseg view``
  (:func:`tenseg.view.structure_figure`: turn it, hover a member for its
  force, play the lowest mode), drawn with the numbers of the report; its
  still picture (:func:`tenseg.plot.draw`) is what a printout shows, and what
  the screen shows without plotly, with a line naming the extra to install;
- the command that opens this structure in ``tenseg view`` (its label as
  typed, e.g. ``tenseg view prism --p 5``, or its file);
- the counts (nodes, bars, strings, class, rank of the equilibrium matrix,
  self-stress states, mechanisms) each with a plain explanation;
- the prestress: which force densities were used, whether strings pull and
  bars push (the sign conditions), the margin of the prestress LP and the
  equilibrium residual;
- a table of the members: kind, nodes, length, force density, force, stiffness;
- the lowest elastic eigenvalues of the stiffness matrix (Sec. 2.5) with a
  picture of the lowest mode;
- the notes, every further field of the report (so that fields added to
  :class:`~tenseg.report.AnalysisReport` appear), and a glossary.

:func:`write_report` writes the page atomically (the ``--report`` option of
``tenseg analyze``).
"""

from __future__ import annotations

import base64
import html
import io
import json
import math
import os
import shlex
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._optional import install_hint, require
from ..errors import MissingDependencyError, StructureError, TensegError
from ..results import format_number
from ..structure import Structure
from .modes import MODE_AMPLITUDE
from .page_text import CSS, GLOSSARY, LOAD_CASES, USED, VERDICTS

__all__ = ["MAX_MEMBER_ROWS", "NO_PLOTLY", "VIEW_HEIGHT", "report_html", "view_target",
           "write_report"]

#: Most rows of the members table (the rest are counted, not listed).
MAX_MEMBER_ROWS = 400

#: The fields of AnalysisReport this page presents in its own sections; any other field
#: is listed under "More results".
_PRESENTED = frozenset({
    "name", "dim", "nodes", "bars", "strings", "class_k", "fixed_coordinates", "rank",
    "self_stress_count", "mechanism_count", "rigid_mode_count", "internal_mechanism_count",
    "isolated_node_count", "prestress_feasible", "prestress_margin", "prestress_message",
    "prestress_status", "prestress_used", "force_density", "force_density_source",
    "sign_status", "sign_message", "compressed_strings", "tensioned_bars", "slack_strings",
    "unloaded_bars", "stiffness", "stiffness_used", "stiffness_source",
    "equilibrium_residual", "lowest_elastic_eigenvalues", "stiffness_verdict", "stable",
    "verdict", "load_case", "loads", "member_forces", "displacements", "max_displacement",
    "max_displacement_node", "displacement_message", "reactions", "warnings", "notes",
    "member_labels", "node_labels", "member_lengths", "null_reasons", "assumed",
    "stiffness_margin", "stiffness_error_bound", "stiffness_rounding_level",
    "stiffness_explanation"})

def _esc(value: Any) -> str:
    return html.escape(str(value), quote=True)


def _num(value: Any, digits: int = 4) -> str:
    if value is None:
        return "—"
    v = float(value)
    if not math.isfinite(v):
        return "—"
    return format_number(v, digits)


def _png(fig: Any) -> str:
    """A matplotlib figure as an inline ``data:`` URI (then closed)."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
    finally:
        plt.close(fig)
    return "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def _figure(draw: Any, dim: int) -> str:
    from ..plot.figures import use_headless_backend

    require("matplotlib", "plot", "the report page")  # its pictures, the printed one included
    use_headless_backend()
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(5.2, 5.2))
    ax = fig.add_subplot(111, projection="3d" if dim == 3 else None)
    draw(ax)
    return _png(fig)


def _sigma(report: Any, m: int) -> np.ndarray | None:
    return None if report.force_density is None else np.asarray(report.force_density, float)


def _lowest_mode(structure: Structure, report: Any) -> tuple[Any, str]:
    """The stability result of the lowest elastic mode (a StabilityResult), or why there is none.

    The report's own stability test, which holds its lowest modes; for a
    report without its results, the lowest mode is computed with its numbers.
    """
    if not report.lowest_elastic_eigenvalues:
        return None, "no elastic eigenvalues were computed"
    if report.results is not None:
        return report.results.stability, ""
    from ..statics.stability_check import stability

    sigma = _sigma(report, structure.n_members)
    try:
        st = stability(structure, k=1,
                       force_density=np.zeros(structure.n_members) if sigma is None else sigma,
                       stiffness=np.asarray(report.stiffness, dtype=float),
                       loads=np.zeros_like(structure.nodes))
    except TensegError as exc:
        return None, f"the mode could not be computed: {exc}"
    return st, ""


#: Height of the interactive view in the page.
VIEW_HEIGHT = "620px"

#: The line the page shows where plotly is missing.
NO_PLOTLY = ("The interactive 3-D view needs plotly, which is not installed: "
             + install_hint("view"))


def view_target(name: str, target: str | None = None) -> str | None:
    """What follows ``tenseg view`` to open this structure, or None if no command can.

    Parameters
    ----------
    name : str
        The report's name: for ``tenseg analyze`` the label of the target, a
        built-in with its parameters as typed (``"prism --p 5"``) or a file name.
    target : str, optional
        The file the structure was read from, as typed (a path); it wins over
        ``name``.

    Returns
    -------
    str or None
        ``"prism --p 5"``, ``"'my prism.json'"`` (quoted for a POSIX shell), or
        None when ``name`` is neither a built-in nor a structure file (a
        structure built in Python).
    """
    from ..io.files import SUFFIXES as STRUCTURE_SUFFIXES
    from ..topologies import GENERATORS

    if target:
        return shlex.quote(str(target))
    words = str(name).split()
    if words and words[0].removeprefix("builtin:") in GENERATORS:
        return str(name)
    if os.path.splitext(str(name))[1].lower() in STRUCTURE_SUFFIXES:
        return shlex.quote(str(name))
    return None


def _view_hint(report: Any, target: str | None, *, interactive: bool) -> str:
    """The sentence that names the ``tenseg view`` command of this structure."""
    count = len(report.lowest_elastic_eigenvalues)
    args = view_target(str(report.name), target)
    if args is None:
        call = (f'tenseg.view.write_view(structure, "view.html"'
                f'{f", modes={count}" if count else ""})')
        return (f"To open it in a page of its own{' with more modes' if count else ''}, from "
                f"Python: <code>{_esc(call)}</code>.")
    more = f" --modes {count}" if count > 1 else ""
    what = f"with its {count} lowest modes" if count > 1 else "in a page of its own"
    if not interactive:
        return (f"For a view you can turn, with the forces on hover: <code>tenseg view "
                f"{_esc(args)}{_esc(more)}</code>.")
    return (f"To open it {what}, or to play a simulation (see <code>tenseg view --help</code>)"
            f": <code>tenseg view {_esc(args)}{_esc(more)}</code>.")


def _interactive(structure: Structure, report: Any, lowest: Any) -> str | None:
    """The interactive view of ``tenseg view`` drawn with the report's numbers, as an HTML block.

    None where plotly is not installed.  The force densities and stiffnesses
    are those of the report (nothing is analysed again); the lowest mode, when
    there is one (``lowest``: the report's stability test, or the one computed
    for a report without it), is animated.
    """
    try:
        require("plotly.graph_objects", "view", "the interactive view")
    except MissingDependencyError:
        return None
    from . import interactive as iv

    m = structure.n_members
    sigma = _sigma(report, m)
    shown = structure
    try:  # the hover texts then give the report's stiffnesses and their rest lengths (2.7)
        shown = structure.replace(force_density=np.zeros(m) if sigma is None else sigma,
                                  stiffness=np.asarray(report.stiffness, dtype=float))
    except TensegError:
        pass
    colour = None if sigma is None else "force"
    # the first mode of the report's own test; a test computed here has that one alone
    modes = None if lowest is None else 1 if report.results is not None else lowest
    try:
        fig = iv.structure_figure(shown, color_by=colour, force_density=sigma, modes=modes,
                                  title=str(report.name), report=report)
    except TensegError:  # a mode the view cannot draw: the structure still is
        fig = iv.structure_figure(shown, color_by=colour, force_density=sigma,
                                  title=str(report.name))
    if fig.frames:  # the view calls them "given modes": here, the report's lowest one
        counts = str(fig.layout.title.subtitle.text).split("<br>")[0]
        fig.update_layout(title_subtitle_text=(
            f"{counts}<br>the lowest elastic mode plays from the menu below; amplitude "
            f"{MODE_AMPLITUDE:.0%} of the size"))
    # the page's own scripts: plotly.js and the figure, inline (no network)
    div: str = fig.to_html(full_html=False, include_plotlyjs=True, auto_play=False,
                           div_id="structure-view", default_width="100%",
                           default_height=VIEW_HEIGHT,
                           config={"responsive": True, "displaylogo": False})
    return iv.QUIET_INTERRUPTS + div


def _structure_section(report: Any, picture: str, view: str | None,
                       target: str | None, has_mode: bool) -> str:
    still = ('<div class="figures still"><figure>'
             f'<img alt="the structure" src="{picture}"><figcaption>Bars thick dark red, '
             "strings thin blue (grey when slack), supports as green triangles, loads as "
             "orange arrows.</figcaption></figure></div>")
    hint = _view_hint(report, target, interactive=view is not None)
    if view is None:
        return (f'<h2 id="structure">The structure</h2>{still}<p class="caption">{hint}</p>'
                f'<p class="note" id="no-plotly">{_esc(NO_PLOTLY)}.</p>')
    mode = (" The menu below it plays the lowest mode (the first row of the table under "
            "Stiffness); <i>rest shape</i> brings the structure back." if has_mode else "")
    caption = ("Drag to turn the structure, scroll to zoom, hover a member or a node for its "
               "numbers (force, force density, length, rest length, stiffness, as in the "
               "members table). Bars are thick lines, strings thin ones, coloured by their "
               f"force: compression red, tension blue.{mode} {hint}")
    return (f'<h2 id="structure">The structure</h2><div class="interactive">{view}</div>'
            f'<p class="caption">{caption}</p>{still}')


def _draw_mode(structure: Structure, H: np.ndarray, ax: Any, title: str) -> None:
    from .. import plot

    draw_mode = getattr(plot, "draw_mode", None)
    if draw_mode is not None:
        try:
            draw_mode(structure, H, ax=ax, title=title)
            return
        except TypeError:  # another signature: the displacement drawing shows the same
            pass
    plot.draw_displacement(structure, H, ax, title=title)


def _row(cells: Sequence[str], *, header: bool = False) -> str:
    tag = "th" if header else "td"
    return "<tr>" + "".join(c if c.startswith("<td") else f"<{tag}>{c}</{tag}>"
                            for c in cells) + "</tr>"


def _numcell(text: str, cls: str = "num") -> str:
    return f'<td class="{cls}">{text}</td>'


def _counts(report: Any) -> str:
    rows = [
        ("Dimension", report.dim, "2: a planar structure, 3: a spatial one."),
        ("Nodes", report.nodes, "Joints where members meet."),
        ("Bars", report.bars, "Members that push (compression)."),
        ("Strings", report.strings, "Cables that can only pull (tension)."),
        ("Class k", report.class_k, "The most bars meeting at one node; class 1 means no two "
                                    "bars touch."),
    ]
    if report.fixed_coordinates:
        rows.append(("Fixed coordinates", report.fixed_coordinates,
                     "Node coordinates held by supports."))
    rows += [
        ("Rank of the equilibrium matrix", report.rank,
         "Independent ways the members can push and pull the nodes."),
        ("Self-stress states", report.self_stress_count,
         "Ways the structure can hold tension without loads (its possible prestresses)."),
        ("Mechanisms", report.mechanism_count,
         "Ways the nodes can move, to first order, without changing any member length."),
        ("of which rigid motions", report.rigid_mode_count,
         "Moving or turning the whole structure as one body."),
        ("of which internal", report.internal_mechanism_count,
         "Changes of shape; only the prestress can stiffen them."),
    ]
    if report.isolated_node_count:
        rows.append(("Isolated nodes", report.isolated_node_count,
                     "Nodes no member reaches; their coordinates are counted apart."))
    body = "".join(_row([_esc(a), _numcell(_esc(b)), f'<td class="explain">{_esc(c)}</td>'])
                   for a, b, c in rows)
    return (f"<table>{_row(['', 'count', 'what it means'], header=True)}{body}</table>"
            f"<p>Maxwell's rule ties these together: members − rank = self-stress states "
            f"({report.bars + report.strings} − {report.rank} = {report.self_stress_count}), "
            "and free coordinates − rank = mechanisms.</p>")


_SIGN_CLASS = {"strict": "good", "slack": "warn", "violated": "bad", "none": "warn"}


def _signs(report: Any) -> str:
    kind = _SIGN_CLASS.get(str(report.sign_status), "warn")
    lists = [("Strings that push (strings cannot)", report.compressed_strings),
             ("Bars in tension", report.tensioned_bars),
             ("Slack strings (no force)", report.slack_strings),
             ("Unloaded bars", report.unloaded_bars)]
    items = "".join(f"<li>{_esc(what)}: {_esc(', '.join(names[:12]))}"
                    f"{_esc(f' and {len(names) - 12} more') if len(names) > 12 else ''}</li>"
                    for what, names in lists if names)
    return (f'<div class="verdict {kind}"><b>Sign check:</b> {_esc(report.sign_message)}.'
            f"{f'<ul>{items}</ul>' if items else ''}</div>")


def _prestress(report: Any) -> str:
    if report.prestress_feasible is None:  # not run: the structure's own force densities
        lp = f"The prestress linear program was {_esc(report.prestress_message)}."  # "not run: ..."
    elif report.prestress_feasible:
        lp = ("A prestress exists in which every string pulls and every bar pushes: the "
              f"linear program found one with margin {_num(report.prestress_margin)} (the "
              "smallest |σ| of any member when the largest is 1 N/m, strings pulling and "
              "bars pushing; larger is safer).")
    else:
        lp = (f'<span class="bad">No prestress exists in which every string pulls and every '
              f"bar pushes</span> ({_esc(report.prestress_status)}: "
              f"{_esc(report.prestress_message)}).")
    used = USED.get(str(report.prestress_used), str(report.prestress_used))
    rows = [("Force densities used", f"{_esc(used)}: {_esc(report.force_density_source)}"),
            ("Stiffness used", _esc(report.stiffness_source)),
            ("Equilibrium residual", f"{_num(report.equilibrium_residual, 3)} N (the largest "
             "unbalanced force at a node; zero up to rounding at an equilibrium)")]
    table = "<table>" + "".join(_row([a, b]) for a, b in rows) + "</table>"
    assumed = tuple(getattr(report, "assumed", ()) or ())
    said = ("" if not assumed else
            "<p><b>Assumed</b> (member data the structure does not give):</p><ul>"
            + "".join(f"<li>{_esc(a)}</li>" for a in assumed) + "</ul>")
    return f"<p>{lp}</p>{said}{table}{_signs(report)}"


_STATE_NOTE = {"unloaded": "unloaded", "slack": "slack"}


def _state(is_bar: bool, force: float, tol: float) -> str:
    if abs(force) <= tol:
        return "unloaded" if is_bar else "slack"
    if is_bar:
        return "compression" if force < 0 else '<span class="bad">tension (bar pulls)</span>'
    return "tension" if force > 0 else '<span class="bad">pushes (a string cannot)</span>'


def _members(structure: Structure, report: Any) -> str:
    m = structure.n_members
    sigma = _sigma(report, m)
    lengths = np.asarray(report.member_lengths or structure.lengths, dtype=float)
    kappa = np.asarray(report.stiffness, dtype=float)
    labels = list(report.member_labels) or [structure.member_label(k) for k in range(m)]
    pairs = structure.members
    names = structure.node_names
    prestress_force = None if sigma is None else sigma * lengths
    loaded = report.load_case == "increment" and report.member_forces is not None
    tol = 1e-9 * float(np.abs(prestress_force).max(initial=0.0)) \
        if prestress_force is not None else 0.0
    rows = []
    shown = min(m, MAX_MEMBER_ROWS)
    for k in range(shown):  # one table row per member: text, not arithmetic
        is_bar = bool(structure.is_bar[k])
        a, b = int(pairs[k, 0]), int(pairs[k, 1])
        ends = f"{a} – {b}" if names is None else \
            f"{a} – {b} ({_esc(names[a])} – {_esc(names[b])})"
        cells = [_numcell(str(k)),
                 f'<td class="{"bar" if is_bar else "string"}">{_esc(labels[k])}</td>',
                 f"<td>{ends}</td>", _numcell(_num(lengths[k])),
                 _numcell("—" if sigma is None else _num(sigma[k])),
                 _numcell("—" if prestress_force is None else _num(prestress_force[k]))]
        if loaded:
            cells.append(_numcell(_num(report.member_forces[k])))
        state = "" if prestress_force is None else _state(is_bar, prestress_force[k], tol)
        cells += [_numcell(_num(kappa[k])), f"<td>{state}</td>"]
        rows.append(_row(cells))
    columns = ["#", "member", "nodes", "length (m)", "force density σ (N/m)", "force (N)"]
    if loaded:
        columns[-1] = "prestress force (N)"
        columns.append("force under the loads (N)")
    columns += ["stiffness κ (N/m)", "state"]
    more = (f"<p>… and {m - shown} more members (the report's JSON, tenseg analyze --json, "
            "lists every one).</p>" if m > shown else "")
    return (f'<div class="scroll"><table>{_row(columns, header=True)}{"".join(rows)}'
            f"</table></div>{more}<p>Forces are positive in tension (pulling) and negative "
            "in compression (pushing).</p>")


def _node_table(structure: Structure, report: Any, V: np.ndarray, nodes: np.ndarray,
                unit: str) -> str:
    labels = list(report.node_labels) or [f"node {i}" for i in range(structure.n_nodes)]
    axes = "xyz"[:structure.dim]
    # entries at rounding level of the largest (a sparse solve's 1e-17) are shown as 0
    V = np.where(np.abs(V) <= 1e-12 * float(np.abs(V).max(initial=0.0)), 0.0, V)
    head = _row(["node", *(f"{a} ({unit})" for a in axes), f"size ({unit})"], header=True)
    body = "".join(_row([_esc(labels[i]), *(_numcell(_num(V[c, i])) for c in range(len(axes))),
                         _numcell(_num(np.linalg.norm(V[:, i])))]) for i in nodes[:60])
    more = f"<p>… and {nodes.size - 60} more nodes.</p>" if nodes.size > 60 else ""
    return f"<table>{head}{body}</table>{more}"


def _loads(structure: Structure, report: Any, picture: str | None) -> str:
    if report.load_case == "none" or report.loads is None:
        return ""
    W = np.asarray(report.loads, dtype=float)
    loaded = np.flatnonzero(np.linalg.norm(W, axis=0) > 0)
    parts = ['<h2 id="loads">Loads</h2>',
             f"<p>{_esc(LOAD_CASES.get(str(report.load_case), str(report.load_case)))}</p>",
             "<h3>Applied loads</h3>", _node_table(structure, report, W, loaded, "N")]
    if report.displacements is not None:
        H = np.asarray(report.displacements, dtype=float)
        size = np.linalg.norm(H, axis=0)
        moved = [int(i) for i in np.argsort(-size)[:12] if size[i] > 0]
        how = str(report.displacement_message)
        # the load case above already says how the displacements were obtained
        how = "" if report.load_case in LOAD_CASES else f" {how[:1].upper() + how[1:]}."
        parts += [f"<h3>Displacements</h3><p>Largest: {_num(report.max_displacement)} m at "
                  f"{_esc(report.max_displacement_node)}.{_esc(how)} The nodes that move "
                  "most:</p>", _node_table(structure, report, H, np.array(moved, dtype=int),
                                           "m")]
        if picture is not None:
            parts.append(f'<figure><img alt="displaced shape" src="{picture}"><figcaption>The '
                         "structure (faint) and its displaced shape (exaggerated)."
                         "</figcaption></figure>")
    else:
        parts.append(f"<p>No displacements: {_esc(report.displacement_message)}</p>")
    if report.reactions is not None:
        R = np.asarray(report.reactions, dtype=float)
        held = np.flatnonzero(structure.topology.supported_nodes)
        parts += ["<h3>Support reactions</h3><p>The forces the supports exert on the "
                  "structure.</p>", _node_table(structure, report, R, held, "N")]
    return "".join(parts)


def _modes(structure: Structure, report: Any, mode_img: str | None, why: str) -> str:
    values = list(report.lowest_elastic_eigenvalues)
    if not values:
        return "<p>No elastic eigenvalues were computed.</p>"
    body = "".join(_row([_numcell(str(i + 1)), _numcell(_num(v, 6)),
                         f'<td class="explain">{"weakest" if i == 0 else ""}</td>'])
                   for i, v in enumerate(values))
    table = (f"<table>{_row(['mode', 'eigenvalue (N/m)', ''], header=True)}{body}</table>")
    text = ("<p>Each eigenvalue is the stiffness of the structure along one pattern of "
            "node displacements (a mode), rigid motions left out. Positive: the structure "
            "resists that pattern; zero: it gives way; negative: it runs away from it.</p>")
    if getattr(report, "stiffness_explanation", ""):  # the numbers behind the verdict
        text += f"<p>Resolution: {_esc(report.stiffness_explanation)}.</p>"
    if mode_img is None:
        pic = f"<p>{_esc(why)}</p>" if why else ""
    else:
        pic = (f'<figure><img alt="lowest mode" src="{mode_img}"><figcaption>The lowest '
               f"mode (eigenvalue {_num(values[0], 6)} N/m): the structure (faint) and the "
               "shape it takes when displaced along this mode (exaggerated).</figcaption>"
               "</figure>")
    return text + f'<div class="figures">{table}{pic}</div>'


def _value_html(value: Any, depth: int = 0) -> str:
    """A JSON value as HTML: scalars inline, short lists inline, mappings as tables."""
    if isinstance(value, dict):
        if not value:
            return "—"
        rows = "".join(_row([_esc(k), f"<td>{_value_html(v, depth + 1)}</td>"])
                       for k, v in value.items())
        return f"<table>{rows}</table>"
    if isinstance(value, list):
        if all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
            shown = ", ".join(_num(v) for v in value[:24])
            return _esc(f"[{shown}{', …' if len(value) > 24 else ''}]"
                        + (f" ({len(value)} values)" if len(value) > 24 else ""))
        if all(isinstance(v, str) for v in value):
            return "<ul>" + "".join(f"<li>{_esc(v)}</li>" for v in value[:50]) + "</ul>"
        text = json.dumps(value, indent=1)
        return f"<pre>{_esc(text[:4000])}{'…' if len(text) > 4000 else ''}</pre>"
    if isinstance(value, float):
        return _num(value, 6)
    if value is None:
        return "—"
    return _esc(value)


def _extra(report: Any) -> str:
    data = report.to_dict()
    extra = {k: v for k, v in data.items() if k not in _PRESENTED}
    if not extra:
        return ""
    rows = "".join(_row([_esc(k.replace("_", " ")), f"<td>{_value_html(v)}</td>"])
                   for k, v in extra.items())
    return (f'<h2 id="more">More results</h2>'
            f"<p>Further results of the analysis, as the report gives "
            f"them.</p><table>{rows}</table>")


def _contents(report: Any) -> str:
    sections = [("structure", "The structure"), ("counts", "Counts"),
                ("prestress", "Prestress"), ("members", "Members")]
    if report.load_case != "none" and report.loads is not None:
        sections.append(("loads", "Loads"))
    sections.append(("modes", "Stiffness and modes"))
    if report.notes:
        sections.append(("notes", "Notes"))
    if any(k not in _PRESENTED for k in report.to_dict()):
        sections.append(("more", "More results"))
    sections.append(("glossary", "Glossary"))
    links = " · ".join(f'<a href="#{a}">{_esc(b)}</a>' for a, b in sections)
    return f'<p class="contents">Contents: {links}</p>'


def report_html(structure: Structure, report: Any, *, title: str | None = None,
                target: str | None = None) -> str:
    """The analysis report of ``structure`` as one self-contained HTML page.

    The page draws the results the report holds (:class:`~tenseg.report.AnalysisResults`:
    the lowest mode is that of its stability test); a report without them has
    its lowest mode computed once, with its numbers.

    Parameters
    ----------
    structure : Structure
        The structure analysed.
    report : AnalysisReport
        From :func:`tenseg.report.analyze` of this structure.
    title : str, optional
        Heading of the page (default: "Analysis of <report.name>").
    target : str, optional
        The structure file as typed on the command line, for the ``tenseg view``
        command the page gives (default: from ``report.name``, see :func:`view_target`).

    Returns
    -------
    str
        The page: inline CSS and PNG pictures, and where plotly is installed
        the interactive view with plotly.js inline; no external references.

    Raises
    ------
    StructureError
        ``report`` is not an analysis report of this structure.
    """
    _check_report(structure, report)
    heading = title or f"Analysis of {report.name}"
    kind, short, long = _verdict(report)
    lowest, why = _lowest_mode(structure, report)
    pictures = _pictures(structure, report, lowest)
    view = _interactive(structure, report, lowest)
    warnings = "".join(f"<li><b>{_esc(w.kind)}</b>: {_esc(w.message)}</li>"
                       for w in report.warnings)
    notes = "".join(f"<li>{_esc(n)}</li>" for n in report.notes)
    gloss = "".join(f"<dt>{_esc(a)}</dt><dd>{_esc(b)}</dd>" for a, b in GLOSSARY)
    parts = [
        "<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{_esc(heading)}</title><style>{CSS}</style></head><body><main>",
        f"<h1>{_esc(heading)}</h1>",
        f'<p class="lead">A tensegrity structure of {report.nodes} nodes, {report.bars} bars '
        f"(push) and {report.strings} strings (pull), in {report.dim} dimensions, "
        "analysed with tenseg. Terms are explained in the glossary at the end.</p>",
        f'<div class="verdict {kind}"><b>{_esc(short)}</b> {_esc(long)}</div>',
        _contents(report),
    ]
    if warnings:
        parts.append(f'<div class="verdict warn"><b>Geometry warnings</b><ul>{warnings}</ul>'
                     "</div>")
    parts += [
        _structure_section(report, pictures.structure, view, target, lowest is not None),
        '<h2 id="counts">Counts</h2>', _counts(report),
        '<h2 id="prestress">Prestress</h2>', _prestress(report),
        '<h2 id="members">Members</h2>', _members(structure, report),
        _loads(structure, report, pictures.displaced),
        '<h2 id="modes">Stiffness and the lowest modes</h2>',
        _modes(structure, report, pictures.mode, why),
        f'<div class="verdict {kind}"><b>Verdict: {_esc(report.verdict)}.</b> '
        f"{_esc(long)}</div>",
    ]
    if notes:
        parts.append(f'<h2 id="notes">Notes</h2><ul class="notes">{notes}</ul>')
    parts += [_extra(report), f'<h2 id="glossary">Glossary</h2><dl class="glossary">{gloss}</dl>',
              "<p class=\"lead\">Method: R. E. Skelton and M. C. de Oliveira, <i>Tensegrity "
              "Systems</i> (Springer 2009), Chapter 2.</p>", "</main></body></html>"]
    return "\n".join(parts)


def _check_report(structure: Any, report: Any) -> None:
    """Refuse anything but an analysis report of this structure."""
    from ..report import AnalysisReport

    if not isinstance(structure, Structure):
        raise StructureError(f"report_html needs a Structure; got {type(structure).__name__}")
    if not isinstance(report, AnalysisReport):
        raise StructureError(f"report_html needs an AnalysisReport (tenseg.report.analyze); got "
                             f"{type(report).__name__}")
    if (report.nodes, report.bars, report.strings) != (structure.n_nodes, structure.n_bars,
                                                       structure.n_strings):
        raise StructureError(f"the report is of a structure with {report.nodes} nodes, "
                             f"{report.bars} bars and {report.strings} strings; this one has "
                             f"{structure.n_nodes}, {structure.n_bars} and {structure.n_strings}"
                             ": analyse this structure")


def _verdict(report: Any) -> tuple[str, str, str]:
    """The verdict box: its kind (good, warn, bad), the verdict in short and explained."""
    explain = VERDICTS.get(str(report.stiffness_verdict), ("warn", "", ""))
    if report.stable:
        return explain
    kind = "bad" if report.stiffness_verdict == "unstable" \
        or report.sign_status == "violated" else "warn"
    short = str(report.verdict)[:1].upper() + str(report.verdict)[1:] + "."
    said = str(report.stiffness_verdict) in str(report.verdict)
    long = "" if said else f"The stiffness test alone says: {report.stiffness_verdict}. "
    return kind, short, long + explain[2]


@dataclass(frozen=True)
class _Pictures:
    """The still pictures of the page (``data:`` URIs): the structure, its lowest mode, its
    displaced shape (None where there is none)."""

    structure: str
    mode: str | None
    displaced: str | None


def _pictures(structure: Structure, report: Any, lowest: Any) -> _Pictures:
    from .. import plot

    picture = _figure(lambda ax: plot.draw(structure, ax, title=str(report.name)),
                      structure.dim)
    mode_img = None
    if lowest is not None:
        H = lowest.mode_shape(0)
        mode_img = _figure(lambda ax: _draw_mode(structure, H, ax, "lowest mode"),
                           structure.dim)
    moved = None
    if report.displacements is not None and np.any(report.displacements):
        D = np.asarray(report.displacements, dtype=float)
        moved = _figure(lambda ax: plot.draw_displacement(structure, D, ax,
                                                          title="under the loads"),
                        structure.dim)
    return _Pictures(picture, mode_img, moved)


def write_report(structure: Structure, report: Any, path: str | os.PathLike[str], *,
                 title: str | None = None, target: str | None = None) -> None:
    """Write :func:`report_html` to ``path`` atomically.

    ``title`` and ``target`` are those of :func:`report_html`.

    Raises
    ------
    OutputError
        The file cannot be written (:func:`tenseg.io.atomic.atomic_write`).
    """
    from ..io.atomic import atomic_write

    atomic_write(path, report_html(structure, report, title=title,
                                   target=target).encode("utf-8"))
