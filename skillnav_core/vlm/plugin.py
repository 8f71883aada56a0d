"""Built-in VLM backends, registered through the same hook as third-party ones."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from skillnav_core.hookspecs import hookimpl
from skillnav_core.vlm.simulated import make_simulated_vlm

__all__ = ["make_openai_vlm", "make_pixel_vlm", "skillnav_register_vlm_backends"]


def make_openai_vlm(*, budget: Any = None, **config: Any) -> Any:
    """``openai``: imported lazily, so the ``openai`` package loads only when it is used.

    :param budget: a run-wide ``Budget`` that every backend of the process charges.
    """
    from skillnav_core.vlm.openai_backend import make_openai_vlm as factory

    return factory(budget=budget, **config)


def make_pixel_vlm(**config: Any) -> Any:
    """``pixel``: the pixel-only VLM (``skillnav_core.vlm.pixel``)."""
    from skillnav_core.vlm.pixel import make_pixel_vlm as factory

    return factory(**config)


@hookimpl
def skillnav_register_vlm_backends(register: Callable[[str, Callable[..., Any]], None]) -> None:
    """Register ``sim`` (simulated), ``openai`` (any OpenAI-compatible API) and ``pixel``."""
    register("sim", make_simulated_vlm)
    register("openai", make_openai_vlm)
    register("pixel", make_pixel_vlm)
