"""Shared pieces of the skill scenarios: hand-built rooms, scripted VLMs and a runner.

Everything here is a test double or a test harness:

* :func:`build_layout` makes a small :class:`Layout` by hand (axis-aligned
  rooms, door gaps, a few furniture models), so each scenario controls
  exactly where the agent can get wedged or what a room's door looks like.
* :class:`ScriptedVLM` implements the :class:`VLMBackend` protocol. Predict
  follows a script that sees only the panorama it is handed (and the step
  count it keeps itself); Plan, Goal and Act are delegated to the real
  :class:`SimulatedVLM`. It never reads the world.
* :func:`run_scenario` runs one real pybullet episode with the skills built
  through the registry, exactly as the evaluator does, and returns the log
  together with the true trajectory (the harness may use ground truth; the
  agent and the VLM never do).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from skillnav_core.agent import Agent, AgentConfig, EpisodeLog
from skillnav_core.eval.evaluator import (
    STUCK_DISPLACEMENT,
    STUCK_WINDOW,
    count_loop_events,
)
from skillnav_core.registry import load_registry
from skillnav_core.sim import (
    Door,
    Layout,
    Part,
    Room,
    SceneObject,
    SensorConfig,
    World,
    WorldConfig,
)
from skillnav_core.sim.houses import wall_parts
from skillnav_core.sim.objects import build
from skillnav_core.sim.rng import Rng
from skillnav_core.state import EpisodeSpec, Panorama, Pose, View
from skillnav_core.vlm.simulated import SimulatedVLM, SimVLMConfig
from skillnav_core.vlm.types import ActResult, Candidate, GoalResult, PlanResult, PredictResult

Point = tuple[float, float]
#: A Predict script: (panorama, step) -> K scores in [0, 10].
Scorer = Callable[[Panorama, int], Sequence[float]]

WALL_COLOR = (0.9, 0.88, 0.84)
#: Lower resolution than the 256x192 default keeps each scenario around a second;
#: the candidates and the mapper's free distances still work at this size.
SENSOR = SensorConfig(width=160, height=120)
REGISTRY = load_registry(env={"SKILLNAV_LOAD_PLUGINS": ""})


# -- scenes -----------------------------------------------------------------
@dataclass(frozen=True)
class Furniture:
    """One furniture model to place: category, room index, centre and yaw."""

    category: str
    room: int
    x: float
    y: float
    yaw: float = 0.0


@dataclass(frozen=True)
class LowBox:
    """Low clutter: a plain box footprint ``(x0, y0, x1, y1)`` of ``height`` metres."""

    x0: float
    y0: float
    x1: float
    y1: float
    height: float = 0.25


def build_layout(
    rooms: Sequence[Room],
    doors: Sequence[Door] = (),
    furniture: Sequence[Furniture] = (),
    clutter: Sequence[LowBox] = (),
) -> Layout:
    """A hand-built scene: walls, floors, furniture (models seeded by name) and low boxes."""
    objects = [
        SceneObject(0, "wall", -1, tuple(wall_parts(rooms, doors, WALL_COLOR))),
        SceneObject(
            1,
            "floor",
            -1,
            tuple(
                Part.make(
                    "box", (*r.center, -0.01), (r.x1 - r.x0, r.y1 - r.y0, 0.02), r.floor_color
                )
                for r in rooms
            ),
        ),
    ]
    for i, f in enumerate(furniture):
        model = build(f.category, Rng(f"scenario/{f.category}/{i}"))
        objects.append(model.place(len(objects), f.room, f.x, f.y, f.yaw))
    for b in clutter:
        center = ((b.x0 + b.x1) / 2, (b.y0 + b.y1) / 2, b.height / 2)
        size = (b.x1 - b.x0, b.y1 - b.y0, b.height)
        part = Part.make("box", center, size, (0.55, 0.42, 0.3))
        objects.append(SceneObject(len(objects), "box", 0, (part,)))
    return Layout("scenario", 0, tuple(rooms), tuple(doors), tuple(objects))


# -- the scripted VLM ---------------------------------------------------------
def direction_of(view: View, k: int = 6) -> int:
    """Panorama index of a view, from its fixed world bearing."""
    return round(view.bearing / (2.0 * math.pi / k)) % k


class ScriptedVLM:
    """A VLM backend whose Predict follows ``scorer``; Plan/Goal/Act are the simulated VLM's.

    The scorer gets only the panorama the agent handed over and this
    backend's own step count. The delegate's Predict is still called every
    step, because it is what opens the simulated VLM's step (its seeds).
    """

    def __init__(self, scorer: Scorer, config: SimVLMConfig | None = None) -> None:
        self.sim = SimulatedVLM(config)
        self.scorer = scorer
        self.step = -1

    def reset(self, episode: EpisodeSpec, target: str, hints: Sequence[str]) -> None:
        self.sim.reset(episode, target, hints)
        self.step = -1

    def predict(self, views: Panorama, target: str) -> PredictResult:
        delegated = self.sim.predict(views, target)
        self.step += 1
        scores = tuple(float(s) for s in self.scorer(views, self.step))
        return PredictResult.model_validate(
            {"scores": scores, "usage": delegated.usage}, context={"k": len(views)}
        )

    def plan(self, view: View, target: str, previous: str | None) -> PlanResult:
        return self.sim.plan(view, target, previous)

    def goal(self, view: View, target: str) -> GoalResult:
        return self.sim.goal(view, target)

    def act(self, view: View, candidates: Sequence[Candidate], subgoal: str) -> ActResult:
        return self.sim.act(view, candidates, subgoal)


# -- running and measuring ----------------------------------------------------
@dataclass
class Run:
    """One finished scenario episode: the agent's log and the true trajectory."""

    log: EpisodeLog
    points: list[Point]

    def fired(self, skill: str) -> list[int]:
        """Steps at which ``skill`` fired, from the refinement trace in the step log."""
        return [
            r["step"] for r in self.log.step_log if any(t["skill"] == skill for t in r["trace"])
        ]

    def trace(self, step: int, skill: str) -> dict:
        """The trace entry of ``skill`` at ``step``."""
        record = self.log.step_log[step]
        return next(t for t in record["trace"] if t["skill"] == skill)


def run_scenario(
    layout: Layout,
    start: Pose,
    target: str,
    vlm: ScriptedVLM,
    skills: Sequence[str],
    max_steps: int,
    seed: int = 0,
) -> Run:
    """Run one real episode in ``layout`` with ``skills`` built through the registry."""
    world = World(layout, WorldConfig(sensor=SENSOR))
    try:
        episode = EpisodeSpec("scenario", "scenario", 0, target, start, seed, max_steps)
        agent = Agent(vlm, REGISTRY.create_skills(list(skills)), AgentConfig())
        log = agent.run_episode(world, episode, step_logs=True)
    finally:
        world.close()
    return Run(log, [(p.x, p.y) for p in log.poses])


def longest_stuck_run(points: Sequence[Point]) -> int:
    """Longest run of steps the evaluator labels stuck (its own window and threshold)."""
    best = current = 0
    for t in range(STUCK_WINDOW, len(points)):
        a, b = points[t], points[t - STUCK_WINDOW]
        current = current + 1 if math.dist(a, b) < STUCK_DISPLACEMENT else 0
        best = max(best, current)
    return best


def loop_steps(points: Sequence[Point]) -> int:
    """Steps whose last four positions the evaluator labels an A-B-A-B loop."""
    return sum(count_loop_events(points[t - 3 : t + 1]) for t in range(3, len(points)))


def max_distance(points: Sequence[Point], origin: Point) -> float:
    """Farthest the trajectory got from ``origin``, metres."""
    return max(math.dist(p, origin) for p in points)


def median_depth_scores(views: Panorama, base: float = 3.0, slope: float = 0.4) -> list[float]:
    """Low scores that slightly prefer close-up views (walls, furniture) over long vistas."""
    return [
        float(np.clip(base - slope * float(np.median(v.depth)), 0.5, base)) for v in views.views
    ]
