"""Optional dependencies: one import helper, one message naming the extra to install.

tenseg's core needs numpy, scipy and a few small libraries; figures, the
interactive view, the MuJoCo checks and the documentation need the extras of
``pyproject.toml`` (``[project.optional-dependencies]``):

==============  ==========  ============================================
module          extra       used by
==============  ==========  ============================================
``matplotlib``  ``plot``    every ``.plot()``, :mod:`tenseg.plot`, ``tenseg draw``,
                            the report page (``tenseg analyze --report``)
``plotly``      ``view``    :mod:`tenseg.view` (``tenseg view``)
``mujoco``      ``mujoco``  loading the MJCF export into MuJoCo
``numba``       ``fast``    the compiled dynamics core: :class:`~tenseg.dynamics.CompiledRK4`,
                            the lanes of :func:`~tenseg.dynamics.simulate_batch`,
                            ``tenseg simulate --core``, and the closed loop's law in one
                            pass (:mod:`tenseg.control.compiled`); 8-15x MuJoCo's steps/s
                            on the book's structures (``benchmarks/README.md``);
                            without it, the numpy path (the same trajectory, slower; the
                            summary says so once)
``clarabel``    ``lp``      the interior point method of the large prestress LPs
                            (:mod:`tenseg.statics.lp_solvers`; about linear time in the
                            members, some 2.5 s at 10^5; without it, HiGHS, about
                            quadratic, and a limit of 10^4 members)
``sphinx``      ``docs``    the documentation build
==============  ==========  ============================================

:func:`require` imports such a module or raises
:class:`~tenseg.errors.MissingDependencyError`, one line such as::

    tenseg draw needs matplotlib: pip install "tenseg[plot]"

which the command line prints as ``error: ...`` with exit status 2.
:func:`available` answers whether the module imports, for code that does
without it (the notebook views show their table alone).
"""

from __future__ import annotations

import importlib
from types import ModuleType

from .errors import MissingDependencyError

__all__ = ["available", "install_hint", "require"]


def install_hint(extra: str) -> str:
    """The command that installs an extra: ``pip install "tenseg[plot]"``."""
    return f'pip install "tenseg[{extra}]"'


def require(module: str, extra: str, what: str) -> ModuleType:
    """Import ``module``, or raise a one-line error naming the extra that installs it.

    Parameters
    ----------
    module : str
        The module to import, e.g. ``"matplotlib"`` or ``"plotly.graph_objects"``.
    extra : str
        The extra of tenseg that installs it (a key of ``[project.optional-dependencies]``).
    what : str
        What needs it, as the user called it: ``"tenseg draw"``,
        ``"SimulationResult.plot()"``.

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    MissingDependencyError
        The module is not installed (``"{what} needs {top}: pip install
        "tenseg[{extra}]""``), or it is installed but fails to import (a
        missing or broken dependency of its own; the message says so and how
        to reinstall it).

    Examples
    --------
    >>> require("json", "plot", "this example").__name__
    'json'
    >>> try:
    ...     require("no_such_module", "plot", "tenseg draw")
    ... except ImportError as exc:
    ...     print(exc)
    tenseg draw needs no_such_module: pip install "tenseg[plot]"
    """
    top = module.partition(".")[0]
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        missing = getattr(exc, "name", None)
        if isinstance(exc, ModuleNotFoundError) and missing is not None \
                and missing.partition(".")[0] == top:
            raise MissingDependencyError(f"{what} needs {top}: {install_hint(extra)}",
                                         name=top, extra=extra) from None
        # installed, but it does not import: a dependency of its own is missing or broken
        reason = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise MissingDependencyError(
            f"{what} needs {top}, which is installed but fails to import ({reason}); "
            f"reinstall it: pip install --force-reinstall \"tenseg[{extra}]\"",
            name=top, extra=extra) from exc


def available(module: str) -> bool:
    """Whether ``module`` imports (an optional dependency that is installed and works)."""
    try:
        importlib.import_module(module)
    except ImportError:
        return False
    return True
