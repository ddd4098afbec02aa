r"""The control problems of the book's Examples 6.1 and 6.2, ready to run.

- :func:`example_6_1` (book line 4142, Fig. 6.2): a rod of m = 1 kg, l = 1 m
  pinned at the origin (:math:`\sigma = 0`, f = 1/2, J = 1/3), three strings to
  anchors at radius 1.2 (ERRATA 26), from :math:`\mathbf b(0) = (0, -\sqrt2, 1)/\sqrt3`
  to :math:`\mathbf b_d = (1, \sqrt2, \sqrt2)/\sqrt5`, :math:`\delta = 0.15`,
  :math:`\mathbf X_b = \mathbf Y_b = \mathbf I`, :math:`\mathbf Z_b = \tfrac32\mathbf I`, 60 s.
- :func:`example_6_2` (book line 4195, Figs. 6.7-6.8): the class-1 prism of
  Example 5.4 with the constraints of Example 5.8 (rod 1 pinned at the origin,
  rod 2's bottom on the xy-plane, rod 3's on the y-axis), rods of 1 kg and 1 m
  (the book gives no mass), from height 0.8 to 0.6 m, :math:`\delta = 1`,
  :math:`\mathbf X = \mathbf Y = \mathbf I`, :math:`\mathbf Z = \tfrac32\mathbf I` for every
  block (:math:`\mathbf Y_r` is not given; I, ERRATA 27), 10 s; the states are the
  exact 30-degree-twist minimal prisms of which the printed 4-decimal vectors
  are roundings (ERRATA 27: side 0.5379 and 0.7173), true equilibria; with
  the 12 strings of Example 5.4 (ERRATA 23: the three diagonals the printed
  connectivity lacks) or the 9 of the printed matrix.

The strings get the model's documented steel defaults (their stiffness
matters only for the rest-length conversion).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..dynamics import RodModel, rod_model
from ..topologies import class1_prism, pinned_rod
from .errors import ControlError
from .lyapunov import LyapunovWeights
from .result import ControlResult
from .run import control
from .target import resolve_state

__all__ = ["B_D_6_1", "EXAMPLES", "ControlProblem", "example", "example_6_1", "example_6_2"]

#: The target rod vector of Example 6.1.
B_D_6_1 = np.array([1.0, np.sqrt(2.0), np.sqrt(2.0)]) / np.sqrt(5.0)
#: Example 5.8's supports: rod 1's bottom fixed, rod 2's on the xy-plane, rod 3's on the y-axis.
SUPPORTS_5_8 = [(0, "xyz"), (2, "z"), (4, "xz")]


@dataclass(frozen=True, eq=False)
class ControlProblem:
    """A control problem: plant, initial state, target and the law's settings.

    :meth:`run` solves it with :func:`tenseg.control.control`; keywords
    override the settings (``run(norm=1, band=1e-3, integrator=RK4(1e-3))``).
    """

    name: str
    model: RodModel
    x0: np.ndarray
    target: np.ndarray
    delta: float
    t: float
    norm: str = "2"
    weights: LyapunovWeights = field(default_factory=LyapunovWeights)
    line: int = 0

    def run(self, **overrides: Any) -> ControlResult:
        """Run the closed loop (:func:`~tenseg.control.control`) with these settings."""
        settings: dict[str, Any] = {"x0": self.x0, "t": self.t, "delta": self.delta,
                                    "norm": self.norm, "weights": self.weights}
        settings.update(overrides)
        return control(self.model, self.target, **settings)

    def run_mujoco(self, **overrides: Any) -> ControlResult:
        """The same problem on the MuJoCo model (:func:`~tenseg.control.run_mujoco`)."""
        from .mujoco_plant import run_mujoco

        settings: dict[str, Any] = {"x0": self.x0, "t": self.t, "delta": self.delta,
                                    "norm": self.norm, "weights": self.weights}
        settings.update(overrides)
        return run_mujoco(self.model, self.target, **settings)

    def with_settings(self, **changes: Any) -> ControlProblem:
        """A copy with other settings (delta, t, norm, weights)."""
        return replace(self, **changes)


def _unit_rods(structure: Any) -> Any:
    """1 kg rods; massless strings (assumption b of Chapter 5)."""
    return structure.with_mass(np.r_[np.ones(structure.n_bars), np.zeros(structure.n_strings)])


def example_6_1(norm: Any = 2) -> ControlProblem:
    """Example 6.1 (book line 4142): the pinned rod and three strings, from b(0) to b_d."""
    model = rod_model(_unit_rods(pinned_rod()), prestress="none")
    x0 = model.initial_state()
    x_d = resolve_state(model, pinned_rod(B_D_6_1).nodes, "the target")
    return ControlProblem("Example 6.1", model, x0, x_d, delta=0.15, t=60.0,
                          norm=str(norm), line=4142)


def example_6_2(strings: int = 12, norm: Any = 2) -> ControlProblem:
    """Example 6.2 (book line 4195): the constrained prism from height 0.8 to 0.6 m."""
    if strings not in (9, 12):
        raise ControlError(f"strings = {strings!r}: Example 6.2 has the 12 strings of Example 5.4 "
                           "or the 9 of its printed connectivity (ERRATA 23)")
    start = class1_prism(h=0.8)
    if strings == 9:
        sigma = start.force_density
        assert sigma is not None  # the generator sets the prestress (3.66)
        start = start.replace(strings=start.strings[:9], force_density=sigma[:12],
                              string_names=tuple(f"s{k}" for k in range(1, 10)))
    structure = _unit_rods(start.with_supports(SUPPORTS_5_8))
    model = rod_model(structure, prestress="none")
    x_d = resolve_state(model, class1_prism(h=0.6).nodes, "the target")
    return ControlProblem(f"Example 6.2 ({strings} strings)", model, model.initial_state(),
                          x_d, delta=1.0, t=10.0, norm=str(norm), line=4195)


#: The book's examples by the names the command line takes.
EXAMPLES: dict[str, Callable[..., ControlProblem]] = {"ex6.1": example_6_1,
                                                      "ex6.2": example_6_2}


def example(name: str, **options: Any) -> ControlProblem:
    """The problem of ``"ex6.1"`` (``norm=``) or ``"ex6.2"`` (``strings=``, ``norm=``)."""
    if name not in EXAMPLES:
        raise ControlError(f"no control example {name!r}; the book's are {', '.join(EXAMPLES)}")
    return EXAMPLES[name](**options)
