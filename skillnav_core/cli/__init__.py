"""The ``skillnav`` command.

``skillnav eval ...`` hands the rest of the command line to the Hydra app, so
overrides and ``-m`` multiruns work as in any Hydra program. The other
sub-commands are small argparse commands. Every user error (a
:class:`~skillnav_core.errors.SkillNavError`) is printed as one line on
stderr, without a traceback, and exits with status 2.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence
from typing import Any

from skillnav_core.errors import SkillNavError

__all__ = ["main"]

USER_ERROR = 2


def _fail(message: str) -> int:
    print(f"skillnav: error: {message}", file=sys.stderr)
    return USER_ERROR


def _parser() -> argparse.ArgumentParser:
    from skillnav_core.cli import plugins as plugins_cmd

    parser = argparse.ArgumentParser(
        prog="skillnav",
        description="SkillNav: score-level skill intervention for object-goal navigation.",
        epilog="`skillnav eval --help` shows the Hydra options of the evaluation.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.add_parser("eval", help="run an evaluation (Hydra app; try `skillnav eval --help`)")
    plugins_cmd.add_parser(sub)
    for module in _optional_commands():
        module.add_parser(sub)
    return parser


def _optional_commands() -> list[Any]:
    """Sub-command modules that exist in this build (added as the runtime grows)."""
    import importlib

    found = []
    for name in ("scene", "benchmark", "report", "serve_vlm"):
        try:
            found.append(importlib.import_module(f"skillnav_core.cli.{name}"))
        except ModuleNotFoundError as exc:
            if exc.name != f"skillnav_core.cli.{name}":
                raise
    return found


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``skillnav`` console script."""
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        if args and args[0] == "eval":
            from skillnav_core.cli.eval import run_hydra

            return run_hydra(args[1:])
        parser = _parser()
        ns = parser.parse_args(args)
        handler: Callable[[argparse.Namespace], int] | None = getattr(ns, "handler", None)
        if handler is None:
            parser.print_help()
            return 0
        return handler(ns)
    except SkillNavError as exc:
        return _fail(str(exc))
    except KeyboardInterrupt:
        return _fail("interrupted")
    except BrokenPipeError:  # e.g. `skillnav plugins --json | head`
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
