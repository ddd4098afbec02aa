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

import functools
import inspect
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..errors import StructureError
from ..structure import Structure

__all__ = ["BYTES_PER_MEMBER", "GENERATORS", "PARAM_ALIASES", "Generator", "Param", "Registry",
           "SizeFunction", "build", "canonical_name", "check_size", "register", "size_counts"]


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
    size: SizeFunction | None = None
    bytes_per_member: MemberBytes = 0.0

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
        if self.size is not None:  # in the command line's words, before the function's check
            given = {p.kwarg: f"--{p.cli}" for p in self.params}
            shown = " ".join(f"{given[k]} {v}" for k, v in kwargs.items()
                             if k in given and cli_values.get(k) is not None
                             and not isinstance(v, bool))
            arguments = dict(inspect.signature(self.func).bind_partial(**kwargs).arguments)
            defaults = {k: p.default for k, p in inspect.signature(self.func).parameters.items()
                        if p.default is not p.empty}
            check_size(f"{self.name} {shown}".strip(), self.size, self.bytes_per_member,
                       {**defaults, **arguments}, given)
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
#: towers and plates do (both radii: r_t defaults to r_b); the clothesline's tension
#: ``--t`` is also ``--tension``, since ``view`` and ``simulate`` take ``--t`` for time.
PARAM_ALIASES: dict[str, dict[str, str]] = {"regular-prism": {"r": "rb"},
                                            "clothesline": {"tension": "t"}}


def canonical_name(name: str) -> str:
    """The one name of a generator given by its name or alias: ``"tower"`` -> ``"prism-tower"``."""
    return GENERATORS.canonical(name)


#: ``size(**arguments) -> (nodes, members)``: the counts a generator's arguments imply
SizeFunction = Callable[..., "tuple[float, float] | None"]
#: The memory a member costs while a generator builds (bytes): a number, or a function of
#: the generator's arguments where it depends on the shape (a factorisation's fill)
MemberBytes = float | Callable[..., float]

#: The measured peak memory of building a structure, bytes per member (``tenseg.resources``):
#: about 160-200 for the generators that stack units, more where each unit is placed in 3-D.
BYTES_PER_MEMBER = 200.0


def size_counts(size: SizeFunction, arguments: dict[str, Any]) -> tuple[float, float] | None:
    """The (nodes, members) of ``size`` for these arguments; None when they are not numbers.

    Arguments of the wrong type are left to the generator's own checks, which name
    them; the counts are computed in floats so that 10**30 stages give 1e30, not a
    huge integer.
    """
    try:
        counts = size(**arguments)
    except OverflowError:  # 2.0 ** 1e6 levels: beyond every limit
        return math.inf, math.inf
    except (TypeError, ValueError, ArithmeticError):
        return None
    if counts is None:
        return None
    nodes, members = (float(c) for c in counts)
    return (nodes, members) if nodes >= 0 and members >= 0 else None


def check_size(name: str, size: SizeFunction, bytes_per_member: MemberBytes,
               arguments: dict[str, Any], options: dict[str, str] | None = None) -> None:
    """Refuse, before building, a generator call whose structure exceeds the memory limit.

    ``name`` is what the message calls the call (``"prism_tower"``; the command
    line's ``"tower --n 100000000"``), ``options`` the names of the arguments
    there (``{"n": "--n"}``); without them the message shows ``name(n=...)``.
    """
    from ..resources import check_memory, pipeline_cost

    counts = size_counts(size, arguments)
    if counts is None:
        return
    nodes, members = counts
    if callable(bytes_per_member):
        try:
            bytes_per_member = float(bytes_per_member(**arguments))
        except (TypeError, ValueError, ArithmeticError):
            return  # arguments of the wrong type: the generator's own checks name them
    named = [p.name for p in inspect.signature(size).parameters.values()
             if p.kind is not p.VAR_KEYWORD]
    drivers = [k for k in named if isinstance(arguments.get(k), int | float)
               and not isinstance(arguments.get(k), bool)]
    if options is None:
        what = f"{name}({', '.join(f'{k}={arguments[k]!r}' for k in drivers)})"
        names = drivers
    else:
        what = name
        names = [options.get(k, k) for k in drivers]
    work, doing = pipeline_cost(arguments)
    if work > bytes_per_member:
        bytes_per_member = work
        what += f" ({doing})" if doing else ""
    check_memory(bytes_per_member * max(members, 1.0),
                 f"{what}: {_count(nodes)} nodes and {_count(members)} members",
                 f"lower {' or '.join(names) or 'the parameters'}")


def _count(x: float) -> str:
    return f"{x:,.0f}" if x < 1e15 else f"{x:.3g}" if math.isfinite(x) else "more than 1e308"


def register(name: str, *params: Param, summary: str | None = None,
             size: SizeFunction | None = None,
             bytes_per_member: MemberBytes = BYTES_PER_MEMBER
             ) -> Callable[[Callable[..., Structure]], Callable[..., Structure]]:
    """Decorator recording a generator under ``name`` with its command-line parameters.

    ``size``, given the function's arguments (defaults applied), returns the
    ``(nodes, members)`` they imply; the registered function then refuses, before
    building, a structure whose estimated memory (``bytes_per_member`` times the
    members; ``bytes_per_member`` may be a function of the same arguments) exceeds
    :func:`tenseg.resources.memory_limit`.
    """

    def deco(func: Callable[..., Structure]) -> Callable[..., Structure]:
        if size is not None:
            signature = inspect.signature(func)
            inner = func

            @functools.wraps(inner)
            def checked(*args: Any, **kwargs: Any) -> Structure:
                try:
                    bound = signature.bind(*args, **kwargs)
                except TypeError:
                    return inner(*args, **kwargs)  # let Python name the wrong argument
                bound.apply_defaults()
                check_size(inner.__name__, size, bytes_per_member, dict(bound.arguments))
                return inner(*args, **kwargs)

            func = checked
        # one name between Python and the command line: the function's
        canonical = func.__name__.replace("_", "-")
        if name in GENERATORS or canonical in GENERATORS:
            raise RuntimeError(f"generator {name!r} registered twice")
        doc = (func.__doc__ or "").strip().splitlines()
        dict.__setitem__(GENERATORS, canonical,
                         Generator(canonical, func, summary or (doc[0] if doc else name), params,
                                   size, bytes_per_member))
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
