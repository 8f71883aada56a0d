"""Build what a run needs from its validated config: episodes, worlds, VLM backends.

This is the one place where the evaluation meets the simulator's ground
truth: :func:`world_source` returns, for each scene, the ``Env`` the agent
drives and the :class:`~skillnav_core.sim.GroundTruth` only the evaluator reads.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pydantic

from skillnav_core.errors import ConfigError
from skillnav_core.eval.config import RunConfig
from skillnav_core.eval.runner import EpisodeSource
from skillnav_core.registry import Registry
from skillnav_core.skill import format_validation_error
from skillnav_core.state import EpisodeSpec

__all__ = [
    "benchmark_config",
    "benchmark_episodes",
    "episode_source",
    "vlm_factory",
    "world_config",
]


def _validated(model: type[pydantic.BaseModel], data: dict[str, Any], where: str) -> Any:
    try:
        return model.model_validate(data)
    except pydantic.ValidationError as exc:
        raise ConfigError(format_validation_error(exc, where)) from None


def benchmark_config(cfg: RunConfig) -> Any:
    """The validated ``benchmark`` section."""
    from skillnav_core.sim import BenchmarkConfig

    return _validated(BenchmarkConfig, cfg.benchmark, "benchmark")


def world_config(cfg: RunConfig) -> Any:
    """The validated ``world`` section (body, motion, camera)."""
    from skillnav_core.sim import WorldConfig

    return _validated(WorldConfig, cfg.world, "world")


def benchmark_episodes(registry: Registry, cfg: RunConfig) -> tuple[list[EpisodeSpec], str]:
    """The configured benchmark's episodes and their content hash."""
    from skillnav_core.sim import episodes_hash, resolve_episodes

    bench = benchmark_config(cfg)
    registry.scene(bench.generator, "benchmark.generator")
    generators = {name: registry.scene(name) for name in registry.names("scene")}
    try:
        episodes = resolve_episodes(bench, generators)
    except (ValueError, OSError) as exc:
        raise ConfigError(f"benchmark: {exc}") from None
    return episodes, episodes_hash(episodes)


def episode_source(registry: Registry, cfg: RunConfig) -> EpisodeSource:
    """Worlds (with their ground truth) and agents for this process, validated now."""
    from skillnav_core.agent import Agent
    from skillnav_core.sim import GroundTruth, World

    world_cfg = world_config(cfg)
    generators = {name: registry.scene(name) for name in registry.names("scene")}
    names = registry.resolve_skills(cfg.skills)
    registry.create_skills(names, cfg.skill_params)  # validate before any episode
    make_vlm = vlm_factory(registry, cfg)

    def make_world(episode: EpisodeSpec) -> tuple[Any, Any]:
        layout = registry.scene(episode.scene)(episode.scene_seed)
        return World(layout, world_cfg, generators), GroundTruth(layout)

    def agent_factory() -> Agent:
        return Agent(make_vlm(), registry.create_skills(names, cfg.skill_params), cfg.agent)

    return EpisodeSource(
        make_world=make_world,
        agent_factory=agent_factory,
        skills=names,
        close_world=lambda world: world.close(),
    )


def vlm_factory(registry: Registry, cfg: RunConfig) -> Callable[[], Any]:
    """A zero-argument factory of fresh backends, validated once now."""
    section = dict(cfg.vlm)
    name = str(section.get("backend", "sim"))
    factory = registry.vlm_backend(name)
    try:
        factory(**section)
    except pydantic.ValidationError as exc:
        raise ConfigError(format_validation_error(exc, "vlm")) from None
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"vlm: {exc}") from None
    return lambda: factory(**section)
