"""Benchmark: where an agent step's time goes, with ``vlm=sim`` and every built-in skill.

Runs real 40-step episodes in pybullet houses on one core and times each
stage of the step by wrapping the stage's entry point. Prints the episode
wall time and each stage as a share of the measured step time, side by side
from the same run. Prints figures, not pass/fail.

Run: ``python bench/bench_agent.py [--episodes 3]``
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections import defaultdict
from collections.abc import Callable
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("SKILLNAV_LOAD_PLUGINS", "")

import cv2

from skillnav_core import agent as agent_mod
from skillnav_core.agent import Agent, AgentConfig
from skillnav_core.mapping import Mapper
from skillnav_core.refinement import RefinementLayer
from skillnav_core.registry import get_registry
from skillnav_core.sim import (
    BenchmarkConfig,
    GroundTruth,
    World,
    generate_house,
    sample_episodes,
)
from skillnav_core.vlm import SimulatedVLM

TIMES: dict[str, float] = defaultdict(float)


def timed(name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
    """Wrap ``fn`` so its wall time accumulates under ``name``."""

    def wrapper(*args: Any, **kwargs: Any) -> Any:
        start = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            TIMES[name] += time.perf_counter() - start

    return wrapper


def instrument() -> None:
    """Time the stages: world (motion + panorama), VLM roles, mapping, refinement, candidates."""
    World.step = timed("world step (motion + panorama)", World.step)  # type: ignore[method-assign]
    Mapper.step = timed("mapping", Mapper.step)  # type: ignore[method-assign]
    RefinementLayer.refine = timed("refinement layer", RefinementLayer.refine)  # type: ignore[method-assign]
    for role in ("predict", "plan", "goal", "act"):
        setattr(SimulatedVLM, role, timed(f"sim VLM {role}", getattr(SimulatedVLM, role)))
    agent_mod.candidates_from_view = timed("candidates", agent_mod.candidates_from_view)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=3)
    parser.add_argument("--scene", type=int, default=0)
    args = parser.parse_args()
    cv2.setNumThreads(1)
    instrument()
    registry = get_registry()
    names = ["abab", "anti_stuck", "room_exhaustion", "target_anchor"]
    bench = BenchmarkConfig(
        scene_seeds=[args.scene], episodes_per_scene=args.episodes, max_steps=40
    )
    episodes = sample_episodes(bench)
    layout = generate_house(args.scene)
    world = World(layout)
    GroundTruth(layout)
    walls, steps = [], 0
    for episode in episodes:
        agent = Agent(SimulatedVLM(), registry.create_skills(names), AgentConfig())
        start = time.perf_counter()
        log = agent.run_episode(world, episode)
        walls.append(time.perf_counter() - start)
        steps += log.steps
    world.close()
    total = sum(walls)
    per_step = 1000 * total / steps
    print(f"episodes: {len(walls)}, steps: {steps}, one core")
    print(
        f"episode wall time: median {statistics.median(walls):.2f} s "
        f"(max steps {episodes[0].max_steps}; episodes that STOP early are shorter)"
    )
    print(f"step wall time: {per_step:.1f} ms")
    print(f"{'stage':34s} {'ms/step':>8s} {'share of step':>14s}")
    for name, seconds in sorted(TIMES.items(), key=lambda kv: -kv[1]):
        ms = 1000 * seconds / steps
        print(f"{name:34s} {ms:8.2f} {100 * seconds / total:13.2f}%")
    accounted = sum(TIMES.values())
    print(
        f"{'other (agent bookkeeping, reset)':34s} {1000 * (total - accounted) / steps:8.2f} "
        f"{100 * (total - accounted) / total:13.2f}%"
    )


if __name__ == "__main__":
    main()
