"""Scene generators by name: seed -> :class:`~skillnav_core.sim.layout.Layout`.

The registry (``skillnav_register_scenes``) is wired by the lead; until then,
and for tests, a plain ``dict[str, callable]`` can be passed wherever a
generator is looked up. Without one the built-in generators are used.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from skillnav_core.sim.houses import generate_house
from skillnav_core.sim.layout import Layout

__all__ = ["BUILTIN_GENERATORS", "Generator", "get_generator"]

Generator = Callable[[int], Layout]

BUILTIN_GENERATORS: dict[str, Generator] = {"houses": generate_house}


def get_generator(name: str, generators: Mapping[str, Generator] | None = None) -> Generator:
    """The generator called ``name``; a ValueError lists the known names if there is none."""
    known = BUILTIN_GENERATORS if generators is None else generators
    try:
        return known[name]
    except KeyError:
        names = ", ".join(sorted(known)) or "(none)"
        raise ValueError(f"unknown scene generator {name!r}; known generators: {names}") from None
