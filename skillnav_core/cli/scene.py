"""``skillnav scene show SEED --out house.png``: look at a generated house."""

from __future__ import annotations

import argparse
from typing import Any

from skillnav_core.errors import ConfigError
from skillnav_core.registry import get_registry


def add_parser(sub: Any) -> None:
    """Add the ``scene`` sub-command."""
    p = sub.add_parser("scene", help="look at generated scenes")
    actions = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    show = actions.add_parser("show", help="write a top-down picture and the six views")
    show.add_argument("seed", type=int, help="scene seed (every integer is a valid house)")
    show.add_argument("--out", required=True, help="PNG file to write")
    show.add_argument("--generator", default="houses", help="scene generator (default: houses)")
    show.set_defaults(handler=run)


def run(ns: argparse.Namespace) -> int:
    """Render the scene and say where it went."""
    from skillnav_core.sim import render_scene

    registry = get_registry()
    registry.scene(ns.generator, "--generator")
    generators = {name: registry.scene(name) for name in registry.names("scene")}
    try:
        path = render_scene(ns.seed, ns.out, ns.generator, generators)
    except OSError as exc:
        raise ConfigError(f"--out: {exc}") from None
    print(f"wrote {path}")
    return 0
