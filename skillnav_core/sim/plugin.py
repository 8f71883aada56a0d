"""The built-in scene plugin: registers the ``houses`` generator."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from skillnav_core.hookspecs import hookimpl
from skillnav_core.sim.houses import generate_house


@hookimpl
def skillnav_register_scenes(register: Callable[[str, Callable[..., Any]], None]) -> None:
    """Register ``houses``: ``generate_house(seed) -> Layout``."""
    register("houses", generate_house)
