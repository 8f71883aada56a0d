"""``skillnav benchmark export NAME --out FILE``: freeze a benchmark's episodes.

``NAME`` is a config of the ``benchmark`` group (``houses_val``, ``houses_test``,
``default``) or a path to such a YAML file. The JSON file records a sha256 of
its episodes; ``benchmark.episodes_file=FILE`` runs exactly those episodes
and the results record the same hash.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import pydantic
import yaml

from skillnav_core.errors import ConfigError
from skillnav_core.registry import get_registry
from skillnav_core.resources import config_dir
from skillnav_core.skill import format_validation_error


def add_parser(sub: Any) -> None:
    """Add the ``benchmark`` sub-command."""
    p = sub.add_parser("benchmark", help="freeze benchmark episodes to a file")
    actions = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    export = actions.add_parser("export", help="write a benchmark's episodes as versioned JSON")
    export.add_argument("name", help="benchmark config name (e.g. houses_val) or YAML path")
    export.add_argument("--out", required=True, help="JSON file to write")
    export.set_defaults(handler=run)


def _benchmark_yaml(name: str) -> Path:
    path = Path(name)
    if path.suffix in (".yaml", ".yml") and path.is_file():
        return path
    candidate = config_dir() / "benchmark" / f"{name}.yaml"
    if candidate.is_file():
        return candidate
    known = sorted(p.stem for p in (config_dir() / "benchmark").glob("*.yaml"))
    raise ConfigError(f"unknown benchmark {name!r}. Known benchmarks: {', '.join(known)}")


def run(ns: argparse.Namespace) -> int:
    """Sample the benchmark's episodes and write them with their hash."""
    from skillnav_core.sim import BenchmarkConfig, export_episodes

    source = _benchmark_yaml(ns.name)
    raw = yaml.safe_load(source.read_text()) or {}
    try:
        cfg = BenchmarkConfig.model_validate(raw)
    except pydantic.ValidationError as exc:
        raise ConfigError(f"{source}: {format_validation_error(exc, 'benchmark')}") from None
    registry = get_registry()
    registry.scene(cfg.generator, "benchmark.generator")
    generators = {name: registry.scene(name) for name in registry.names("scene")}
    try:
        digest = export_episodes(cfg, ns.out, generators=generators)
    except ValueError as exc:
        raise ConfigError(f"benchmark: {exc}") from None
    print(f"wrote {ns.out} (sha256 {digest})")
    return 0
