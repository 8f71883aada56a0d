"""The hook specifications of SkillNav: the whole plugin surface.

A plugin is a module (or object) with functions marked ``@hookimpl`` whose
names match the specs below, advertised through an entry point in the
``skillnav`` group::

    [project.entry-points.skillnav]
    my_skill = "my_package.plugin"

Every hook receives a ``register`` callback, so the registry records which
distribution provided each skill, VLM backend or scene generator. The
built-in skills, backends and scenes arrive through exactly the same hooks.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pluggy

__all__ = ["PROJECT", "hookimpl", "hookspec"]

PROJECT = "skillnav"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


# --------------------------------------------------------------------------
# Skills
# --------------------------------------------------------------------------
@hookspec
def skillnav_register_skills(register: Callable[[type[Any]], None]) -> None:
    """Register skill classes.

    Called once, when the registry loads plugins.

    :param register: call ``register(SkillClass)`` once per skill. The class
        must subclass :class:`skillnav_core.Skill`, set a unique ``name``, a
        ``tier`` and a pydantic ``Params`` model with ``extra="forbid"``.
        A name that another distribution already registered is an error that
        names both distributions.
    """


# --------------------------------------------------------------------------
# VLM backends
# --------------------------------------------------------------------------
@hookspec
def skillnav_register_vlm_backends(register: Callable[[str, Callable[..., Any]], None]) -> None:
    """Register VLM backend factories.

    Called once, when the registry loads plugins.

    :param register: call ``register(name, factory)``; ``factory(**config)``
        returns an object implementing the VLM backend protocol of
        ``skillnav_core.vlm``. ``name`` is what ``vlm.backend=NAME`` selects.
    """


# --------------------------------------------------------------------------
# Scenes
# --------------------------------------------------------------------------
@hookspec
def skillnav_register_scenes(register: Callable[[str, Callable[..., Any]], None]) -> None:
    """Register scene generators.

    Called once, when the registry loads plugins.

    :param register: call ``register(name, generator)``; ``generator`` builds
        a scene from an integer seed (see ``skillnav_core.sim``). ``name`` is
        what ``benchmark.generator=NAME`` selects.
    """
