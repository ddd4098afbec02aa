"""The registry of structure generators behind ``tenseg generate`` and ``tenseg analyze``.

A generator is a plain function returning a :class:`~tenseg.Structure`.  The
:func:`register` decorator records it under a command-line name together with
its parameters, so the CLI can list them (``tenseg generate --list``) and
call them by name (``tenseg analyze prism --p 5``).

One name for each structure: the command-line name is the Python function's
name with ``-`` for ``_`` (``regular-prism`` is :func:`~tenseg.topologies.regular_prism`,
``prism-tower`` is :func:`~tenseg.topologies.prism_tower`).  The shorter names a
generator is registered under (``prism``, ``tower``, ``cross``, ``ball``, ...)
stay accepted as aliases: :data:`GENERATORS` answers to both, but lists (iterates
over) each generator once, under its one name.

Command-line parameters follow the book's symbols (``--p``, ``--n``, ``--N``,
``--alpha-deg``, ...).  A parameter whose name ends in ``-deg`` is given in
degrees on the command line and passed to the function in radians under the
name without the suffix (``--alpha-deg 30`` becomes ``alpha=pi/6``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..errors import StructureError
from ..structure import Structure

__all__ = ["GENERATORS", "PARAM_ALIASES", "Generator", "Param", "Registry", "build",
           "canonical_name", "register"]


@dataclass(frozen=True)
class Param:
    """One command-line parameter of a generator.

    Attributes
    ----------
    cli : str
        The option name without dashes, e.g. ``"p"``, ``"alpha-deg"``, ``"topology"``.
    kind : type
        ``int``, ``float``, ``str`` or ``bool`` (a flag).
    default : Any
        Default value in command-line units (degrees for ``-deg``); ``None``
        lets the function choose (e.g. the equilibrium twist).
    help : str
        One line for ``--list``.
    choices : tuple of str, optional
        Allowed values of a ``str`` parameter.
    """

    cli: str
    kind: type
    default: Any
    help: str
    choices: tuple[str, ...] | None = None

    @property
    def kwarg(self) -> str:
        """The keyword argument of the Python function."""
        name = self.cli[:-4] if self.cli.endswith("-deg") else self.cli
        return name.replace("-", "_")

    def convert(self, value: Any) -> Any:
        """Turn a command-line value into the function's argument."""
        if value is None:
            return None
        if self.kind is bool:
            return bool(value)
        if self.choices is not None and value not in self.choices:
            raise StructureError(
                f"--{self.cli} must be one of {', '.join(self.choices)}; got {value!r}"
            )
        value = self.kind(value)
        return math.radians(value) if self.cli.endswith("-deg") else value


@dataclass(frozen=True)
class Generator:
    """A registered generator: its name, function, summary and parameters."""

    name: str
    func: Callable[..., Structure]
    summary: str
    params: tuple[Param, ...]

    def __call__(self, **cli_values: Any) -> Structure:
        """Build the structure from command-line values (missing ones take defaults)."""
        known = {p.cli.replace("-", "_"): p for p in self.params}
        for alias, target in PARAM_ALIASES.get(self.name, {}).items():
            key, to = alias.replace("-", "_"), target.replace("-", "_")
            if key in cli_values and to not in cli_values:
                cli_values = {(to if k == key else k): v for k, v in cli_values.items()}
        unknown = set(cli_values) - set(known)
        if unknown:
            names = ", ".join("--" + u.replace("_", "-") for u in sorted(unknown))
            allowed = ", ".join("--" + p.cli for p in self.params) or "none"
            raise StructureError(
                f"generator {self.name!r} has no parameter {names}; its parameters: {allowed}"
            )
        kwargs = {}
        for key, p in known.items():
            value = cli_values.get(key, p.default)
            if value is not None:
                kwargs[p.kwarg] = p.convert(value)
        return self.func(**kwargs)


class Registry(dict[str, Generator]):
    """The generators by name; an alias finds the same generator as its name.

    Iteration, ``len``, ``keys()`` and ``items()`` see each generator once,
    under its name; ``registry[alias]``, ``alias in registry`` and
    ``registry.get(alias)`` accept the aliases too (:attr:`aliases`).
    """

    def __init__(self) -> None:
        super().__init__()
        self.aliases: dict[str, str] = {}

    def canonical(self, name: str) -> str:
        """The generator's name for ``name`` (itself when it is no alias)."""
        return self.aliases.get(name, name)

    def __getitem__(self, name: str) -> Generator:
        return super().__getitem__(self.canonical(name))

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and super().__contains__(self.canonical(name))

    def get(self, name: str, default: Any = None) -> Any:
        return super().get(self.canonical(name), default)

    def aliases_of(self, name: str) -> list[str]:
        """The aliases of generator ``name``, sorted."""
        return sorted(a for a, c in self.aliases.items() if c == name)


GENERATORS: Registry = Registry()

#: Parameter aliases, ``{generator: {alias: parameter}}``: the prism takes ``--r`` as the
#: towers and plates do (both radii: r_t defaults to r_b).
PARAM_ALIASES: dict[str, dict[str, str]] = {"regular-prism": {"r": "rb"}}


def canonical_name(name: str) -> str:
    """The one name of a generator given by its name or alias: ``"tower"`` -> ``"prism-tower"``."""
    return GENERATORS.canonical(name)


def register(name: str, *params: Param, summary: str | None = None
             ) -> Callable[[Callable[..., Structure]], Callable[..., Structure]]:
    """Decorator recording a generator under ``name`` with its command-line parameters."""

    def deco(func: Callable[..., Structure]) -> Callable[..., Structure]:
        # one name between Python and the command line: the function's
        canonical = func.__name__.replace("_", "-")
        if name in GENERATORS or canonical in GENERATORS:
            raise RuntimeError(f"generator {name!r} registered twice")
        doc = (func.__doc__ or "").strip().splitlines()
        dict.__setitem__(GENERATORS, canonical,
                         Generator(canonical, func, summary or (doc[0] if doc else name), params))
        if name != canonical:
            GENERATORS.aliases[name] = canonical
        return func

    return deco


def build(name: str, **cli_values: Any) -> Structure:
    """Build the registered structure ``name`` from command-line style values."""
    try:
        gen = GENERATORS[name]
    except KeyError:
        raise StructureError(
            f"no built-in structure {name!r}; known: {', '.join(sorted(GENERATORS))} "
            f"(also: {', '.join(sorted(GENERATORS.aliases))})"
        ) from None
    return gen(**cli_values)
