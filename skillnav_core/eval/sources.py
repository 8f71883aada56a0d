"""Build what a run needs from its validated config: episodes, worlds, VLM backends.

This is the one place where the evaluation meets the simulator's ground
truth: :func:`world_source` returns, for each scene, the ``Env`` the agent
drives and the :class:`~skillnav_core.sim.GroundTruth` only the evaluator reads.
"""

from __future__ import annotations

import inspect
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
    "preflight",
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
    make_vlm = vlm_factory(
        registry, cfg, share=cfg.eval.workers if cfg.eval.executor == "process" else 1
    )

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


def _budget(section: dict[str, Any], factory: Callable[..., Any], share: int) -> Any:
    """A process-wide spend budget for backends that take one (``openai``), else ``None``."""
    if "budget" not in inspect.signature(factory).parameters:
        return None
    from skillnav_core.vlm.openai_backend import Budget, OpenAIVLMConfig

    cfg = OpenAIVLMConfig(**section)
    # Each process enforces its share, so the run as a whole stays within the limits.
    usd = None if cfg.max_usd is None else cfg.max_usd / share
    tokens = None if cfg.max_tokens_total is None else cfg.max_tokens_total // share
    return Budget(cfg.prices, usd, tokens)


def vlm_factory(registry: Registry, cfg: RunConfig, *, share: int = 1) -> Callable[[], Any]:
    """A zero-argument factory of fresh backends, validated once now.

    Backends that bill (``openai``) share one :class:`Budget` in this process;
    ``share`` is the number of processes the run's limits are split over.
    """
    section = dict(cfg.vlm)
    name = str(section.get("backend", "sim"))
    factory = registry.vlm_backend(name)
    try:
        budget = _budget(section, factory, share)
        extra = {} if budget is None else {"budget": budget}
        factory(**section, **extra)
    except pydantic.ValidationError as exc:
        raise ConfigError(format_validation_error(exc, "vlm")) from None
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"vlm: {exc}") from None
    return lambda: factory(**section, **extra)


def preflight(registry: Registry, cfg: RunConfig, episodes: int) -> list[str]:
    """Before any episode: the cost estimate, and one cheap request to a real backend.

    Returns lines to print. Raises a ``FatalRunError`` (bad key, unknown model,
    unreachable server, estimate over the budget) so no episode is wasted.
    """
    section = dict(cfg.vlm)
    factory = registry.vlm_backend(str(section.get("backend", "sim")))
    budget = _budget(section, factory, 1)
    if budget is None:
        return []
    steps = int(cfg.benchmark.get("max_steps", 40))
    estimate = budget.check_estimate(episodes, steps, k=cfg.agent.k)
    lines = [
        f"VLM cost estimate (upper bound, every role at every step): {estimate.calls} calls, "
        f"{estimate.total_tokens} tokens, ${estimate.usd:.2f} for {episodes} episodes x {steps} "
        f"steps; limits max_usd={section.get('max_usd')}, "
        f"max_tokens_total={section.get('max_tokens_total')}"
    ]
    backend = factory(**section, budget=budget)
    try:
        backend.check()
    finally:
        close = getattr(backend, "close", None)
        if callable(close):
            close()
    lines.append(f"VLM check passed: {section.get('model')} at {section.get('base_url')}")
    return lines
