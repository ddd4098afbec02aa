r"""The analysis report behind ``tenseg analyze``.

:func:`analyze` runs the Chapter 2 pipeline on one structure: geometry
warnings, counts and class, the rank of the equilibrium matrix with its
self-stress states and mechanisms (Maxwell–Calladine), the prestress LP, the
sign check of the force densities the analysis uses, the stability verdict
with the lowest elastic eigenvalues of the stiffness matrix, and for a loaded
structure the displacements, support reactions and member forces.

Which numbers are used, and nothing else:

- *Force densities* (``prestress``): ``"given"`` uses the structure's own
  (its force densities, else the ones the elastic law (2.6) gives from its
  rest lengths and stiffnesses) exactly as given; ``"lp"`` uses those of the
  prestress LP (Secs. 2.4, 2.6; for the loads when the structure is loaded).
  The default is ``"given"`` when the structure has force densities, else
  ``"lp"``.  Nothing is rescaled.
- *Sign check*: the force densities used must be those of a tensegrity:
  strings :math:`\sigma_k \ge 0` (pulling; :math:`\sigma_k = 0` is a slack
  string, named), bars :math:`\sigma_k < 0` (:math:`\lambda_k = -\sigma_k > 0`,
  pushing; an unloaded bar is named).  A string that pushes is no tensegrity
  prestress, and the verdict says so whatever the stiffness matrix says.
- *Stiffnesses* :math:`\kappa_k` (N/m, the axial stiffness of the elastic law
  :math:`\sigma = \kappa(1 - \ell^0/\ell)`, (2.6)): the structure's own, from its
  materials and sections, else ``stiffness`` for every member without one,
  else :data:`DEFAULT_STIFFNESS_RATIO` times the largest :math:`|\sigma|`, so
  that every rest length stays positive (:math:`\kappa > \sigma`, (2.7)).  The
  report says which.  The stability verdict does not depend on a common
  scale of :math:`(\kappa, \sigma)`; eigenvalues and displacements do.
- *Loads* W: when the force densities balance them (``load_case ==
  "carried"``: the given state is the loaded equilibrium, e.g. a T-Bar design
  case), the member forces are :math:`\sigma_k\ell_k` and the reactions
  :math:`\boldsymbol\rho = -(\mathbf F + \mathbf W)` at the supports; the
  displacements are the linearised response :math:`\mathbf K\mathbf h =
  \mathbf w` (Sec. 2.5.4) to a further load W.  When the force densities are a
  self-stress and the loads come on top (``"increment"``), the response
  :math:`\mathbf K\mathbf h = \mathbf w` gives the displacements, the member
  forces :math:`\sigma_k\ell_k + \kappa_k\,\delta\ell_k` and the reactions.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import StructureError, TensegError
from .geometry import GeometryWarning, geometry_warnings, isolated_nodes
from .results import Null, Result
from .results import format_number as _fmt
from .statics.equilibrium import free_dof_residual, support_reactions
from .statics.feasibility import prestress as run_prestress
from .statics.selfstress import self_stress
from .statics.stability_check import stability
from .structure import Structure, as_structure

if TYPE_CHECKING:
    from .member_model import MemberModel

__all__ = ["DEFAULT_STIFFNESS_RATIO", "SIGN_RTOL", "AnalysisReport", "analyze"]

#: Without any stiffness, every member gets kappa = this times the largest ``|sigma|`` (1 N/m
#: without prestress): every rest length stays positive (kappa > sigma, 2.7), and the
#: verdict is that of any stiffness this much above the prestress.
DEFAULT_STIFFNESS_RATIO = 10.0

#: A member force below this times the largest member force counts as zero (slack).
SIGN_RTOL = 1e-9

#: Force densities out of balance by more than this times the largest force are no equilibrium.
EQUILIBRIUM_RTOL = 1e-8

_PRESTRESS_CHOICES = ("given", "lp")
_AXES = "xyz"


@dataclass(frozen=True, eq=False)
class AnalysisReport(Result):
    """What ``tenseg analyze`` prints: numbers, verdicts and how they were obtained.

    ``to_dict()`` / ``to_json()`` give strict JSON (the ``--json`` output): a
    prestress margin that does not exist (the loads cannot be carried) is
    ``null``, with the prestress status and message under ``null_reasons``.
    ``.plot(ax=None)`` draws the force densities used
    (:func:`tenseg.plot.plot_report`).

    Attributes
    ----------
    name : str
        The label (file name, or the built-in name with its parameters).
    dim, nodes, bars, strings, class_k, fixed_coordinates : int
        Sizes; ``class_k`` the largest number of bars at a node.
    rank, self_stress_count, mechanism_count : int
        Rank r of the equilibrium matrix, s = m - r and the mechanisms
        (free coordinates - r), Sec. 2.4.
    rigid_mode_count, internal_mechanism_count, isolated_node_count : int
        The mechanisms split into rigid motions the supports leave free,
        internal mechanisms, and the free coordinates of isolated nodes (no
        member: counted apart, see ``warnings``); ``isolated_node_count`` is the
        number of such nodes.
    prestress_feasible, prestress_margin, prestress_message, prestress_status
        The prestress LP (is there a strictly feasible prestress?), whether or
        not its force densities are used.
    prestress_used : str
        ``"given"`` (the structure's own), ``"lp"`` or ``"none"`` (no
        prestress: analysed unstressed).
    force_density : tuple of float or None
        The force densities used (N/m), exactly as given or computed.
    force_density_source : str
        Where they come from, in words.
    sign_status : str
        Sign check of ``force_density``: ``"strict"`` (strings pull, bars
        push), ``"slack"`` (no sign wrong, some strings slack or bars
        unloaded), ``"violated"`` (strings pushing or bars pulling) or
        ``"none"``.
    sign_message : str
        The sign check in words, naming the members.
    compressed_strings, tensioned_bars, slack_strings, unloaded_bars : tuple of str
        The members of each kind (labels).
    stiffness : tuple of float
        The member stiffnesses kappa used (N/m).
    stiffness_used : str
        ``"given"``, ``"materials"``, ``"option"`` (the ``stiffness`` argument,
        ``--stiffness``), ``"given and option"`` or ``"default"``.
    stiffness_source : str
        The same in words.
    equilibrium_residual : float
        Largest unbalanced force at a free coordinate (N) of the state analysed.
    lowest_elastic_eigenvalues : tuple of float
        Of :math:`\\mathbf K_E` (N/m), ascending.
    stiffness_verdict : str
        The test of :math:`\\mathbf K_E` alone: ``"stable"``, ``"infinitesimal
        mechanism"``, ``"unresolved"`` (the smallest eigenvalue lies within its
        error bound of the rounding level: not stable, not known to be a
        mechanism) or ``"unstable"`` (:func:`tenseg.statics.stability`).
    stiffness_margin : float or None
        The smallest elastic eigenvalue over what the computation resolves
        (error bound plus rounding level, :attr:`StabilityResult.margin
        <tenseg.statics.stability_check.StabilityResult.margin>`): above 1
        stable, below -1 unstable.
    stiffness_error_bound, stiffness_rounding_level : float or None
        The numbers behind it (N/m): the smallest elastic eigenvalue lies in
        ``[lowest - error_bound, lowest]``, and within ``rounding_level`` of 0
        it counts as zero.
    stiffness_explanation : str
        The stiffness test in one sentence, with those numbers.
    stable : bool
        A stable tensegrity equilibrium: in equilibrium, no string pushing,
        :math:`\\mathbf K_E \\succ 0` resolved (False for ``"unresolved"``).
    verdict : str
        The overall verdict in words.
    load_case : str
        ``"none"``, ``"carried"`` (the force densities balance the loads),
        ``"increment"`` (the loads come on top of a self-stress) or
        ``"unbalanced"`` (neither).
    loads : numpy.ndarray, shape (d, n), or None
        The loads W (N), ``None`` when unloaded.
    member_forces : tuple of float or None
        Member forces (N, tension positive) in the loaded state (the
        prestress alone when unloaded).
    displacements : numpy.ndarray, shape (d, n), or None
        Nodal displacements (m) under the loads, :math:`\\mathbf K\\mathbf h =
        \\mathbf w`; ``None`` when unloaded or not solvable (see
        ``displacement_message``).
    max_displacement : float or None
        Largest nodal displacement :math:`\\|\\mathbf h_i\\|` (m).
    max_displacement_node : str or None
        The node that moves most.
    displacement_message : str
        How the displacements were obtained, or why there are none.
    reactions : numpy.ndarray, shape (d, n), or None
        Support reactions (N) of the loaded state, ``None`` without supports.
    warnings : tuple of GeometryWarning
        Geometry that looks wrong (:func:`tenseg.geometry_warnings`).
    notes : tuple of str
        Everything else worth knowing.
    assumed : tuple of str
        What the member model (:class:`tenseg.member_model.MemberModel`, the
        ``members`` argument of :func:`analyze`) assumed for member data the
        structure does not give; empty without one.
    member_labels, node_labels : tuple of str
        ``"bar 0 ('b0')"``, ``"node 3"``: how the report names members and nodes.
    member_lengths : tuple of float
        Member lengths (m), bars first.
    """

    name: str
    dim: int
    nodes: int
    bars: int
    strings: int
    class_k: int
    fixed_coordinates: int
    rank: int
    self_stress_count: int
    mechanism_count: int
    rigid_mode_count: int
    internal_mechanism_count: int
    isolated_node_count: int
    prestress_feasible: bool
    prestress_margin: float | None
    prestress_message: str
    prestress_status: str
    prestress_used: str
    force_density: tuple[float, ...] | None
    force_density_source: str
    sign_status: str
    sign_message: str
    compressed_strings: tuple[str, ...]
    tensioned_bars: tuple[str, ...]
    slack_strings: tuple[str, ...]
    unloaded_bars: tuple[str, ...]
    stiffness: tuple[float, ...]
    stiffness_used: str
    stiffness_source: str
    equilibrium_residual: float
    lowest_elastic_eigenvalues: tuple[float, ...]
    stiffness_verdict: str
    stable: bool
    verdict: str
    load_case: str
    loads: np.ndarray | None
    member_forces: tuple[float, ...] | None
    displacements: np.ndarray | None
    max_displacement: float | None
    max_displacement_node: str | None
    displacement_message: str
    reactions: np.ndarray | None
    warnings: tuple[GeometryWarning, ...] = field(default_factory=tuple)
    notes: tuple[str, ...] = field(default_factory=tuple)
    assumed: tuple[str, ...] = field(default_factory=tuple)
    member_labels: tuple[str, ...] = field(default_factory=tuple, repr=False)
    node_labels: tuple[str, ...] = field(default_factory=tuple, repr=False)
    member_lengths: tuple[float, ...] = field(default_factory=tuple, repr=False)
    stiffness_margin: float | None = None
    stiffness_error_bound: float | None = None
    stiffness_rounding_level: float | None = None
    stiffness_explanation: str = ""

    def _export(self) -> dict[str, Any]:
        data = {name: getattr(self, name) for name in self.__dataclass_fields__}
        margin = self.prestress_margin
        if margin is not None and not math.isfinite(margin):
            # -inf is the LP's way of saying that no force densities carry the loads
            data["prestress_margin"] = Null(f"{self.prestress_status}: {self.prestress_message}")
        return data

    def to_text(self, *, max_members: int = 24, max_nodes: int = 24) -> str:
        """The report as plain text (aligned tables, no colour): what a pipe receives."""
        import io

        from rich.console import Console

        buffer = io.StringIO()
        console = Console(file=buffer, width=100, force_terminal=False, no_color=True,
                          highlight=False, emoji=False, markup=False)
        for part in self.renderables(fancy=False, max_members=max_members, max_nodes=max_nodes):
            console.print(part)
        return "\n".join(line.rstrip() for line in buffer.getvalue().splitlines())

    def renderables(self, *, fancy: bool = True, max_members: int = 24,
                    max_nodes: int = 24) -> list[Any]:
        """The report as :mod:`rich` renderables: headings, key-value and member tables.

        ``fancy`` draws table borders and colours (a terminal); otherwise the
        tables are plain aligned columns (:meth:`to_text`).
        """
        return _renderables(self, fancy=fancy, max_members=max_members, max_nodes=max_nodes)


def _names(labels: list[str], limit: int = 6) -> str:
    shown = ", ".join(labels[:limit])
    return shown + (f" and {len(labels) - limit} more" if len(labels) > limit else "")


def _sign_check(structure: Structure, sigma: np.ndarray | None
                ) -> tuple[str, str, list[str], list[str], list[str], list[str]]:
    """Do the force densities satisfy the tensegrity sign conditions? (DESIGN sign conventions)."""
    if sigma is None:
        return "none", "no force densities: the structure is analysed unstressed", [], [], [], []
    force = sigma * structure.lengths
    tol = SIGN_RTOL * float(np.abs(force).max(initial=0.0))
    bar = structure.is_bar
    label = structure.member_label
    pushed = [label(int(k)) for k in np.flatnonzero(~bar & (force < -tol))]
    pulled = [label(int(k)) for k in np.flatnonzero(bar & (force > tol))]
    slack = [label(int(k)) for k in np.flatnonzero(~bar & (np.abs(force) <= tol))]
    idle = [label(int(k)) for k in np.flatnonzero(bar & (np.abs(force) <= tol))]
    parts = []
    if pushed:
        parts.append(f"{len(pushed)} string(s) push ({_names(pushed)}): a string cannot push, "
                     "so this is not a tensegrity prestress")
    if pulled:
        parts.append(f"{len(pulled)} bar(s) pull ({_names(pulled)}): bars of a tensegrity are "
                     "in compression")
    if pushed or pulled:
        status = "violated"
    elif slack or idle:
        status = "slack"
    else:
        status = "strict"
    if slack:
        parts.append(f"{len(slack)} string(s) slack, sigma = 0 ({_names(slack)})")
    if idle:
        parts.append(f"{len(idle)} bar(s) unloaded, sigma = 0 ({_names(idle)})")
    if status == "strict":
        message = "every string in tension, every bar in compression"
    elif status == "slack":
        message = "no string pushes and no bar pulls; " + "; ".join(parts)
    else:
        message = "; ".join(parts)
    return status, message, pushed, pulled, slack, idle


def _choose_force_density(structure: Structure, choice: str | None, ps: Any, loaded: bool
                          ) -> tuple[np.ndarray | None, str, str, list[str]]:
    notes: list[str] = []
    props = structure.member_properties
    has_given = structure.force_density is not None or props.known("force_density")
    if choice is None:
        choice = "given" if has_given else "lp"
    if choice not in _PRESTRESS_CHOICES:
        raise StructureError(f"prestress must be 'given' or 'lp'; got {choice!r}")
    if choice == "given":
        if not has_given:
            raise StructureError(
                "the structure has no force densities of its own (nor rest lengths with "
                "stiffnesses): use the prestress LP (prestress='lp'; on the command line "
                "--prestress lp) or give force densities")
        if structure.force_density is not None:
            return (np.asarray(structure.force_density, dtype=float).copy(), "given",
                    "as given in the structure", notes)
        return (props.force_density.copy(), "given",
                "from the rest lengths and stiffnesses by the elastic law (2.6): "
                + props.sources["force_density"], notes)
    if has_given:
        notes.append("the structure's own force densities are not used: the prestress LP's are "
                     "(prestress 'lp')")
    if ps.feasible:
        what = "computed by the prestress LP" + (" for the given loads" if loaded else "")
        return np.asarray(ps.force_density, dtype=float).copy(), "lp", what, notes
    return None, "none", "none: the prestress LP found no feasible prestress, analysed " \
        "without prestress", notes


def _choose_stiffness(structure: Structure, value: float | None, sigma: np.ndarray | None
                      ) -> tuple[np.ndarray, str, str, list[str]]:
    notes: list[str] = []
    props = structure.member_properties
    if structure.stiffness is not None:
        kappa = np.asarray(structure.stiffness, dtype=float).copy()
        used, source = "given", "as given in the structure"
    else:
        kappa = np.array(props.stiffness, dtype=float)
        known = np.isfinite(kappa)
        used = "materials" if known.any() else ""
        source = (f"from the materials and sections: {props.sources['stiffness']}"
                  if known.any() else "")
    missing = ~np.isfinite(kappa)
    if not missing.any():
        if value is not None:
            notes.append(f"the stiffness {_fmt(value)} N/m is not used: every member has its own")
        return kappa, used, source, notes
    if value is not None:
        kappa[missing] = value
        what = f"{_fmt(value)} N/m (stiffness option)"
        if missing.all():
            return kappa, "option", f"{what} for every member", notes
        return kappa, f"{used} and option", f"{source}; {what} for the {int(missing.sum())} " \
            "member(s) without one", notes
    peak = 0.0 if sigma is None else float(np.abs(sigma).max(initial=0.0))
    default = DEFAULT_STIFFNESS_RATIO * peak if peak > 0 else 1.0
    kappa[missing] = default
    how = (f"{DEFAULT_STIFFNESS_RATIO:g} x the largest |sigma|" if peak > 0
           else "1 N/m, no prestress")
    where = "every member" if missing.all() else f"the {int(missing.sum())} member(s) without one"
    return kappa, "default", (f"none given: {_fmt(default)} N/m ({how}) for {where}, so that "
                              "every rest length stays positive (2.7); give the stiffness "
                              "(--stiffness) for real displacements and eigenvalues"), notes


def _finite(value: float) -> float | None:
    """A finite float, else None (the report's numbers are strict JSON)."""
    return float(value) if math.isfinite(value) else None


def _relative_residual(structure: Structure, sigma: np.ndarray, W: np.ndarray
                       ) -> tuple[float, float]:
    r = free_dof_residual(structure, sigma, loads=W)
    worst = float(np.abs(r).max(initial=0.0))
    scale = max(float(np.abs(sigma * structure.lengths).max(initial=0.0)),
                float(np.abs(W).max(initial=0.0)))
    return worst, (worst / scale if scale > 0 else 0.0)


def analyze(structure: Structure, *, name: str = "structure", n_modes: int = 6,
            prestress: str | None = None, stiffness: float | None = None,
            members: MemberModel | None = None,
            progress: Callable[[str], None] | None = None) -> AnalysisReport:
    r"""Run the Chapter 2 analysis of a structure (see the module notes).

    Parameters
    ----------
    structure : Structure
    name : str
        Label for the report.
    n_modes : int
        How many of the lowest elastic eigenvalues to report.
    prestress : {"given", "lp"}, optional
        Whose force densities to analyse: the structure's own (``"given"``,
        the default when it has some) or the prestress LP's (``"lp"``, the
        default otherwise).
    stiffness : float, optional
        Axial stiffness :math:`\kappa` (N/m, (2.6)) for every member without
        one.
    members : MemberModel, optional
        The member model for the data the structure does not give (materials,
        sections, the prestress level; :mod:`tenseg.member_model`), as every
        command uses it (:data:`~tenseg.member_model.DEFAULT_MEMBERS`).  It is
        applied to the force densities chosen by ``prestress``; the report's
        ``assumed`` says what it filled in.  Without it (the default) the
        structure is analysed with its own data only, and the stiffness rule
        above.
    progress : callable, optional
        Called with the name of each stage as it starts (the command line
        shows them as a progress bar).

    Returns
    -------
    AnalysisReport

    Raises
    ------
    StructureError
        ``prestress="given"`` for a structure without force densities, an
        unknown ``prestress``, or a stiffness that is not a positive number.
    """
    as_structure(structure)
    if stiffness is not None:
        stiffness = float(stiffness)
        if not (math.isfinite(stiffness) and stiffness > 0):
            raise StructureError(f"stiffness must be a positive number of N/m; got {stiffness!r}")

    def stage(what: str) -> None:
        if progress is not None:
            progress(what)

    notes: list[str] = []
    stage("geometry")
    warnings = geometry_warnings(structure)
    stage("self-stress")
    ss = self_stress(structure, bases=False)
    loads = None if structure.loads is None else np.asarray(structure.loads, dtype=float)
    loaded = loads is not None and bool(np.any(loads))
    W = np.zeros((structure.dim, structure.n_nodes)) if loads is None else loads
    stage("prestress")
    ps = run_prestress(structure, loads=W)
    sigma, used, fd_source, more = _choose_force_density(structure, prestress, ps, loaded)
    notes += more
    assumed: tuple[str, ...] = ()
    if members is not None:
        own_stiffness = (np.zeros(structure.n_members, dtype=bool)
                         if structure.stiffness is None
                         else np.isfinite(np.asarray(structure.stiffness, dtype=float)))
        done = members.apply(structure, lp_when_missing=False, force_density=sigma)
        structure = done.structure
        assumed = done.notes
        if sigma is not None and done.force_density is not None:
            sigma = np.asarray(done.force_density, dtype=float).copy()
            if done.scale != 1.0:
                fd_source += f"; scaled by {_fmt(done.scale, 6)} to the prestress level"
    sign_status, sign_message, pushed, pulled, slack, idle = _sign_check(structure, sigma)
    kappa, k_used, k_source, more = _choose_stiffness(structure, stiffness, sigma)
    notes += more
    if members is not None and members.stiffness is not None and not own_stiffness.all():
        # the model wrote the option into the structure: name it as the source
        what = f"{_fmt(members.stiffness)} N/m (stiffness option)"
        k_used, k_source = (("option", f"{what} for every member") if not own_stiffness.any()
                            else ("given and option", f"as given in the structure; {what} for "
                                  f"the {int((~own_stiffness).sum())} member(s) without one"))
    sigma_eval = np.zeros(structure.n_members) if sigma is None else sigma

    # which state is analysed: the loads carried by sigma, or added to a self-stress
    worst_with, rel_with = _relative_residual(structure, sigma_eval, W)
    if not loaded:
        load_case, residual, rel = "none", worst_with, rel_with
    else:
        worst_without, rel_without = _relative_residual(structure, sigma_eval, 0 * W)
        if rel_with <= EQUILIBRIUM_RTOL:
            load_case, residual, rel = "carried", worst_with, rel_with
        elif rel_without <= EQUILIBRIUM_RTOL:
            load_case, residual, rel = "increment", worst_without, rel_without
        else:
            load_case, residual, rel = "unbalanced", worst_with, rel_with
    in_equilibrium = rel <= EQUILIBRIUM_RTOL

    if sigma is not None:
        over = np.flatnonzero(~structure.is_bar & (sigma >= kappa))
        if over.size:
            notes.append(f"{over.size} string(s) have force density >= stiffness, e.g. "
                         f"{structure.member_label(int(over[0]))}: their rest lengths would be "
                         "zero or negative (2.7); give larger stiffnesses or less prestress")
    stage("stability")
    st = stability(structure, k=n_modes, force_density=sigma_eval, stiffness=kappa,
                   loads=W if load_case in ("carried", "unbalanced") else 0 * W)
    notes.extend(n for n in st.notes if "equilibrium" not in n)
    if ss.n_internal_mechanisms and sigma is None:
        notes.append("the structure has internal mechanisms and no prestress to stiffen them")

    lonely = isolated_nodes(structure)
    lonely_dofs = (int(np.count_nonzero(~structure.supports[:, lonely])) if not structure.rollers
                   else structure.dim * lonely.size)
    internal = max(int(ss.n_internal_mechanisms) - lonely_dofs, 0)

    stage("loads")
    force = sigma_eval * structure.lengths
    H = reactions = None
    max_disp = None
    max_node = None
    disp_message = "no loads"
    if structure.topology.n_fixed:
        try:
            reactions = support_reactions(structure, sigma_eval,
                                          loads=W if load_case == "carried" else 0 * W,
                                          rtol=None)
        except TensegError:  # pragma: no cover - rtol=None does not check
            reactions = None
    if loaded:
        from .statics.displacement import static_displacements

        try:
            disp = static_displacements(structure, loads=W, force_density=sigma_eval,
                                        stiffness=kappa)
        except TensegError as exc:
            disp_message = f"not computed: {exc}"
        else:
            H = np.array(disp.displacements)
            norms = np.linalg.norm(H, axis=0)
            i = int(np.argmax(norms)) if norms.size else 0
            max_disp = float(norms[i]) if norms.size else 0.0
            max_node = structure.topology.node_label(i)
            if load_case == "carried":
                disp_message = ("the force densities already carry the loads (the nodes are the "
                                "loaded equilibrium): the displacements are the linearised "
                                "response K h = w to a further load W (Sec. 2.5.4)")
            else:
                disp_message = ("the loads on the prestressed structure: the linearised "
                                "response K h = w (Sec. 2.5.4)")
                force = force + np.asarray(disp.member_force_changes)
                if reactions is not None:
                    reactions = reactions + np.asarray(disp.reactions)
                tol = SIGN_RTOL * float(np.abs(force).max(initial=0.0))
                now_slack = np.flatnonzero(~structure.is_bar & (force < -tol))
                if now_slack.size:
                    names = _names([structure.member_label(int(k)) for k in now_slack])
                    notes.append(f"under the loads {now_slack.size} string(s) would push in the "
                                 f"linearised response ({names}): they go slack, and the linear "
                                 "response no longer holds")
        if load_case == "unbalanced":
            disp_message = ("the force densities neither carry the loads nor form a self-stress: "
                            "no loaded state to report; " + disp_message)

    stable = bool(st.stable) and in_equilibrium and not pushed
    if not in_equilibrium:
        what = "with the loads" if load_case == "unbalanced" else ""
        verdict = (f"not an equilibrium: the force densities leave {residual:.3g} N unbalanced "
                   f"{what} (relative {rel:.3g}); the stiffness test alone says {st.verdict}")
        verdict = " ".join(verdict.split())
        notes.append(f"the force densities are not in equilibrium: residual {residual:.3g} N "
                     f"against member forces up to {float(np.abs(force).max(initial=0)):.3g} N")
    elif pushed:
        verdict = (f"not a tensegrity prestress: {len(pushed)} string(s) push "
                   f"({_names(pushed)}); the stiffness test alone says {st.verdict}")
    elif st.verdict == "unresolved":
        verdict = st.explanation
    else:
        verdict = str(st.verdict)
    if pulled and not pushed and in_equilibrium:
        verdict += f" (but {len(pulled)} bar(s) in tension: {_names(pulled)})"

    label = structure.topology.node_label
    return AnalysisReport(
        name=name,
        dim=structure.dim,
        nodes=structure.n_nodes,
        bars=structure.n_bars,
        strings=structure.n_strings,
        class_k=structure.class_k,
        fixed_coordinates=int(structure.topology.n_fixed),
        rank=int(ss.rank),
        self_stress_count=int(ss.n_self_stress),
        mechanism_count=int(ss.n_mechanisms),
        rigid_mode_count=int(ss.n_rigid_modes),
        internal_mechanism_count=internal,
        isolated_node_count=int(lonely.size),
        prestress_feasible=bool(ps.feasible),
        prestress_margin=None if ps.margin is None else float(ps.margin),
        prestress_message=str(ps.message),
        prestress_status=str(ps.status),
        prestress_used=used,
        force_density=None if sigma is None else tuple(float(v) for v in sigma),
        force_density_source=fd_source,
        sign_status=sign_status,
        sign_message=sign_message,
        compressed_strings=tuple(pushed),
        tensioned_bars=tuple(pulled),
        slack_strings=tuple(slack),
        unloaded_bars=tuple(idle),
        stiffness=tuple(float(v) for v in kappa),
        stiffness_used=k_used,
        stiffness_source=k_source,
        equilibrium_residual=float(residual),
        lowest_elastic_eigenvalues=tuple(float(v) for v in st.lowest_elastic_eigenvalues),
        stiffness_verdict=str(st.verdict),
        stiffness_margin=_finite(st.margin),
        stiffness_error_bound=_finite(st.error_bound),
        stiffness_rounding_level=_finite(st.rounding_level),
        stiffness_explanation=st.explanation,
        stable=stable,
        verdict=verdict,
        load_case=load_case,
        loads=W if loaded else None,
        member_forces=tuple(float(v) for v in force) if (sigma is not None or loaded) else None,
        displacements=H,
        max_displacement=max_disp,
        max_displacement_node=max_node,
        displacement_message=disp_message,
        reactions=reactions,
        warnings=warnings,
        notes=tuple(notes),
        assumed=assumed,
        member_labels=tuple(structure.member_label(k) for k in range(structure.n_members)),
        node_labels=tuple(label(i) for i in range(structure.n_nodes)),
        member_lengths=tuple(float(v) for v in structure.lengths),
    )


# ----------------------------------------------------------------------- text and tables
def _table(fancy: bool, *columns: str, right: tuple[int, ...] = ()) -> Any:
    from rich import box
    from rich.table import Table

    table = Table(box=box.SIMPLE_HEAD if fancy else None, show_header=True,
                  header_style="bold" if fancy else "", pad_edge=False,
                  padding=(0, 1) if fancy else (0, 2, 0, 0))
    for k, col in enumerate(columns):
        table.add_column(col, justify="right" if k in right else "left", no_wrap=True)
    return table


def _pairs(rows: list[tuple[str, str]], fancy: bool, style: str = "cyan") -> Any:
    from rich.table import Table

    table = Table.grid(padding=(0, 2))
    table.add_column(style=style if fancy else "", no_wrap=True)
    table.add_column(overflow="fold")
    for key, value in rows:
        table.add_row("  " + key, value)
    return table


def _escape(text: str) -> str:
    from rich.markup import escape

    return escape(text)


def _heading(text: str, fancy: bool) -> Any:
    from rich.text import Text

    return Text("\n" + text, style="bold" if fancy else "")


def _member_state(report: AnalysisReport, k: int, x: float, tol: float) -> str:
    bar = k < report.bars
    if abs(x) <= tol:
        return "unloaded" if bar else "slack"
    if bar:
        return "compression" if x < 0 else "TENSION (bar pulls)"
    return "tension" if x > 0 else "PUSHES (string)"


def _member_rows(report: AnalysisReport, fancy: bool, limit: int) -> list[Any]:
    m = report.bars + report.strings
    if report.force_density is None and report.member_forces is None:
        return []
    sigma = np.zeros(m) if report.force_density is None else np.asarray(report.force_density)
    prestress_force = sigma * np.asarray(report.member_lengths)
    force = (prestress_force if report.member_forces is None
             else np.asarray(report.member_forces))
    loaded_forces = report.load_case == "increment" and report.displacements is not None
    columns = ["member", "sigma (N/m)", "force (N)", "kappa (N/m)", "state"]
    if loaded_forces:
        columns[2] = "prestress force (N)"
        columns.insert(3, "loaded force (N)")
    table = _table(fancy, *columns, right=tuple(range(1, len(columns) - 1)))
    tol = SIGN_RTOL * float(np.abs(prestress_force).max(initial=0.0))
    shown = range(min(m, limit))
    for k in shown:
        row = [report.member_labels[k] if report.member_labels else str(k), _fmt(sigma[k]),
               _fmt(prestress_force[k])]
        if loaded_forces:
            row.append(_fmt(force[k]))
        row += [_fmt(report.stiffness[k]), _member_state(report, k, prestress_force[k], tol)]
        table.add_row(*row)
    out: list[Any] = [table]
    if m > limit:
        from rich.text import Text

        out.append(Text(f"  ... {m - limit} more members ({m} in all; --json lists every one)"))
    return out


def _clean(values: np.ndarray, scale: np.ndarray | None = None) -> np.ndarray:
    """Entries below 1e-12 of the largest (of ``scale``) set to zero, for printing.

    What a sparse solve leaves at the rounding level (1e-19 next to 0.3) is not a number
    worth printing.
    """
    peak = float(np.abs(values if scale is None else scale).max(initial=0.0))
    return np.where(np.abs(values) <= 1e-12 * peak, 0.0, values)


def _node_rows(report: AnalysisReport, fancy: bool, limit: int) -> list[Any]:
    H, R = report.displacements, report.reactions
    if H is None and R is None:
        return []
    d, n = report.dim, report.nodes
    cols = ["node"]
    if H is not None:
        cols += [f"h_{a} (m)" for a in _AXES[:d]] + ["|h| (m)"]
    if R is not None:
        cols += [f"R_{a} (N)" for a in _AXES[:d]]
    table = _table(fancy, *cols, right=tuple(range(1, len(cols))))
    norms = np.zeros(n) if H is None else np.linalg.norm(H, axis=0)
    supported = (np.zeros(n, dtype=bool) if R is None
                 else np.asarray(np.any(R != 0, axis=0)))
    if n <= limit:
        order = np.arange(n)
    else:  # the nodes that move most, then those with a reaction
        pick = np.argsort(-norms, kind="stable")[:limit]
        order = np.unique(np.concatenate([pick, np.flatnonzero(supported)[:limit]]))
    # entries at the rounding level of the largest one print as 0, not as 1e-19 noise
    Hs = None if H is None else _clean(np.asarray(H))
    Rs = None if R is None else _clean(np.asarray(R))
    for i in order:
        row = [report.node_labels[i] if report.node_labels else str(i)]
        if Hs is not None:
            row += [_fmt(v) for v in Hs[:, i]] + [_fmt(norms[i])]
        if Rs is not None:
            row += [_fmt(v) if supported[i] else "" for v in Rs[:, i]]
        table.add_row(*row)
    out: list[Any] = [table]
    if n > len(order):
        from rich.text import Text

        out.append(Text(f"  ... {n - len(order)} more nodes ({n} in all; --json lists every "
                        "one)"))
    return out


def _renderables(report: AnalysisReport, *, fancy: bool, max_members: int, max_nodes: int
                 ) -> list[Any]:
    from rich.text import Text

    r = report
    out: list[Any] = [Text(f"tenseg analysis: {r.name}", style="bold" if fancy else "")]
    rows = [("dimension", str(r.dim)), ("nodes", str(r.nodes)),
            ("bars, strings", f"{r.bars}, {r.strings}"), ("class k", str(r.class_k))]
    if r.fixed_coordinates:
        rows.append(("fixed coordinates", str(r.fixed_coordinates)))
    out.append(_pairs(rows, fancy))
    if r.assumed:
        out.append(_heading("Assumed (member data the structure does not give)", fancy))
        out.extend(Text(f"  - {n}") for n in r.assumed)
    if r.warnings:
        out.append(_heading("Warnings", fancy))
        out.append(_pairs([("!", w.message) for w in r.warnings], fancy, style="yellow"))
    out.append(_heading("Equilibrium matrix (Sec. 2.4)", fancy))
    split = f"{r.rigid_mode_count} rigid, {r.internal_mechanism_count} internal"
    if r.isolated_node_count:
        lonely = r.mechanism_count - r.rigid_mode_count - r.internal_mechanism_count
        split += f", {lonely} of {r.isolated_node_count} isolated node(s)"
    out.append(_pairs([("rank", str(r.rank)), ("self-stress states", str(r.self_stress_count)),
                       ("mechanisms", f"{r.mechanism_count} ({split})")], fancy))

    out.append(_heading("Prestress (Secs. 2.4 and 2.6)", fancy))
    if r.prestress_feasible:
        lp = f"feasible (margin {_fmt(r.prestress_margin or 0.0)})"
    else:
        lp = f"no strictly feasible prestress: {r.prestress_message}"
    rows = [("prestress LP" + (" (for the loads)" if r.loads is not None else ""), lp),
            ("force densities used", r.force_density_source)]
    if r.force_density is not None:
        sign = {"strict": "ok", "slack": "ok with slack", "violated": "VIOLATED"}[r.sign_status]
        rows.append(("sign check", f"{sign}: {r.sign_message}"))
    rows.append(("equilibrium residual", f"{_fmt(r.equilibrium_residual, 3)} N"))
    out.append(_pairs(rows, fancy))

    out.append(_heading("Stiffness (Sec. 2.5)", fancy))
    rows = [("stiffness", r.stiffness_source), ("stiffness test", r.stiffness_verdict)]
    if r.lowest_elastic_eigenvalues:
        rows.append(("lowest elastic eigenvalues",
                     ", ".join(_fmt(v, 6) for v in r.lowest_elastic_eigenvalues) + " N/m"))
    if r.stiffness_margin is not None and r.stiffness_rounding_level is not None:
        bound = ("no lower bound" if r.stiffness_error_bound is None
                 else f"error bound {_fmt(r.stiffness_error_bound, 3)} N/m")
        rows.append(("resolution", f"margin {_fmt(r.stiffness_margin, 4)} ({bound}, rounding "
                                   f"level {_fmt(r.stiffness_rounding_level, 3)} N/m)"))
    rows.append(("verdict", f"[bold {'green' if r.stable else 'red'}]{_escape(r.verdict)}[/]"
                 if fancy else r.verdict))
    out.append(_pairs(rows, fancy))

    if r.loads is not None:
        out.append(_heading("Loads (Secs. 2.5.4 and 2.6)", fancy))
        total = np.asarray(r.loads).sum(axis=1)
        rows = [("total load", "(" + ", ".join(_fmt(v) for v in total) + ") N"),
                ("load case", {"carried": "carried by the force densities",
                               "increment": "applied to the prestressed structure",
                               "unbalanced": "not balanced by the force densities"
                               }[r.load_case]),
                ("displacements", r.displacement_message)]
        if r.max_displacement is not None:
            rows.append(("largest displacement",
                         f"{_fmt(r.max_displacement)} m at {r.max_displacement_node}"))
        if r.reactions is not None:
            net = _clean(np.asarray(r.reactions).sum(axis=1), np.asarray(r.reactions))
            rows.append(("total reaction", "(" + ", ".join(_fmt(v) for v in net) + ") N"))
        out.append(_pairs(rows, fancy))
        out.extend(_node_rows(r, fancy, max_nodes))
    elif r.reactions is not None and np.any(np.asarray(r.reactions)):
        out.append(_heading("Support reactions", fancy))
        out.extend(_node_rows(r, fancy, max_nodes))

    members = _member_rows(r, fancy, max_members)
    if members:
        out.append(_heading("Members (sigma as used; force = sigma l, tension positive)", fancy))
        out.extend(members)
    if r.notes:
        out.append(_heading("Notes", fancy))
        out.extend(Text(f"  - {n}") for n in r.notes)
    return out
