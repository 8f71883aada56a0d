"""Built-in VLM backends, registered through the same hook as third-party ones."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from skillnav_core.hookspecs import hookimpl
from skillnav_core.vlm.simulated import make_simulated_vlm

__all__ = ["skillnav_register_vlm_backends"]


@hookimpl
def skillnav_register_vlm_backends(register: Callable[[str, Callable[..., Any]], None]) -> None:
    """Register the simulated VLM as ``sim`` (``factory(**config) -> SimulatedVLM``)."""
    register("sim", make_simulated_vlm)
