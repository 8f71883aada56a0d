"""Builders shared by the skill tests: synthetic surroundings and a step driver.

The driver feeds a :class:`RefinementLayer` exactly the way the agent does:
record the pose, append a confirmation if one is due, refine, then record the
executed heading. Tests keep the history, so they can look at ``F_t``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from skillnav_core import (
    Confirmation,
    History,
    Observation,
    Pose,
    Refinement,
    RefinementLayer,
    Skill,
    StepContext,
    StepFeedback,
    Surroundings,
)
from skillnav_core.testing import synthetic_panorama

K = 6


def surroundings(
    *,
    free: Sequence[float] = (2.0,) * K,
    explored: Sequence[float] = (0.0,) * K,
    frontier: Sequence[bool] = (False,) * K,
    visited: Sequence[float] = (0.0,) * K,
    coverage: float = 0.0,
    curiosity: float = 5.0,
) -> Surroundings:
    """A :class:`Surroundings` with neutral defaults; pass only what the test is about."""
    return Surroundings(
        free_distance=np.array(free, dtype=np.float64),
        explored=np.array(explored, dtype=np.float64),
        frontier=np.array(frontier, dtype=bool),
        visited=np.array(visited, dtype=np.float64),
        coverage=coverage,
        mean_curiosity=curiosity,
    )


@dataclass
class Driver:
    """Steps a set of skills through a RefinementLayer, one agent step at a time."""

    skills: Sequence[Skill]
    history: History = field(default_factory=History)
    step: int = 0
    results: list[Refinement] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.layer = RefinementLayer(list(self.skills), on_skill_error="raise")
        self.layer.reset(None)

    def __call__(
        self,
        x: float,
        y: float,
        *,
        scores: Sequence[float] = (5.0,) * K,
        around: Surroundings | None = None,
        confirm: Confirmation | None = None,
        no_map: bool = False,
    ) -> Refinement:
        """One step at ``(x, y)``; ``confirm`` is appended before refining, as the agent does."""
        pose = Pose(x, y, 0.0)
        moved = self.history.poses[-1].distance_to(pose) if self.history.poses else 0.0
        feedback = StepFeedback(moved, False, 1.0) if self.history.poses else None
        self.history.record_pose(pose, feedback)
        if confirm is not None:
            self.history.confirmations.append(confirm)
        alpha = np.array(scores, dtype=np.float64)
        alpha.setflags(write=False)
        obs = Observation(synthetic_panorama(pose, len(alpha)), pose, self.step, feedback)
        s = None if no_map else (around if around is not None else surroundings())
        refinement = self.layer.refine(alpha, StepContext(self.step, alpha, obs, self.history, s))
        self.history.headings.append(refinement.heading)
        self.results.append(refinement)
        self.step += 1
        return refinement


def confirmation(step: int, x: float, y: float) -> Confirmation:
    """A Goal-VLM confirmation made at ``step`` of a target at world ``(x, y)``."""
    return Confirmation(step=step, direction=0, pixel=(8, 6), world=(x, y, 0.5))


def trace_of(refinement: Refinement, skill: str) -> dict[int, float]:
    """``{direction: proposed value}`` of one skill in a refinement's trace."""
    (trace,) = [t for t in refinement.trace if t.skill == skill]
    return dict(zip(trace.directions, trace.proposed, strict=True))


def context(
    around: Surroundings | None = None,
    *,
    x: float = 0.0,
    y: float = 0.0,
    step: int = 0,
    history: History | None = None,
    scores: Sequence[float] = (2.0,) * K,
) -> StepContext:
    """A single-step context for calling a skill's ``observe``/``propose`` directly."""
    pose = Pose(x, y, 0.0)
    alpha = np.array(scores, dtype=np.float64)
    obs = Observation(synthetic_panorama(pose, len(alpha)), pose, step)
    return StepContext(step, alpha, obs, history if history is not None else History(), around)
