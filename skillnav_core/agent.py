"""The SkillNav agent: one episode of panorama -> Predict -> map -> refine -> Plan/Goal/Act.

This is where the simulator side (anything implementing the core's ``Env``
protocol) meets the VLM side (any ``VLMBackend``); neither imports the other.
The agent sees only what it observes: the panorama's buffers, its own pose
and the motion feedback. Ground truth stays with the evaluator.

One step (``Agent._step``), following DESIGN.md:

1. record the pose and feedback in the history ``h_t``;
2. Predict scores the K views; the scores are fused into the value map and
   read back per direction, with the live anchor disks as a floor layer;
3. the Refinement Layer runs the skills and ranks the directions;
4. Plan on the heading's view (the argmax); Goal when Plan detects the
   target; a confirmed pixel is back-projected through its own depth and
   camera pose, and two agreeing confirmations on consecutive steps form an
   anchor ``p*``;
5. STOP when the anchor is within ``stop_distance``; otherwise the agent
   moves along the best-ranked direction whose view offers at least one
   navigable candidate (WMNav checks each direction's navigability the same
   way; usually this is the heading itself, but a target right in front of
   the agent blocks its own view), and the Action VLM picks one numbered
   candidate of that view (with an anchor, the candidate that gets closest to
   it, as WMNav's goal-reaching mode does); with no candidate anywhere, a
   short step along the heading;
6. the world executes the action.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import pydantic

from skillnav_core.mapping import Mapper
from skillnav_core.refinement import RefinementLayer
from skillnav_core.skill import Skill, StepContext
from skillnav_core.state import (
    STOP,
    Action,
    Confirmation,
    Env,
    EpisodeSpec,
    History,
    MoveAction,
    Observation,
    Pose,
    View,
    anchor_from_confirmations,
)
from skillnav_core.tiers import Disk
from skillnav_core.vlm import VLMBackend, candidates_from_view, load_hints
from skillnav_core.vlm.types import Candidate, Usage

__all__ = ["Agent", "AgentConfig", "EpisodeLog"]

#: A short step along the chosen heading when the view offers no candidate.
FALLBACK_DISTANCE = 0.5


class AgentConfig(pydantic.BaseModel):
    """Settings of the agent (``agent.*`` in the Hydra config)."""

    model_config = pydantic.ConfigDict(extra="forbid", frozen=True)

    k: int = pydantic.Field(6, ge=2, le=36, description="panorama directions")
    alpha_max: float = pydantic.Field(10.0, gt=0)
    alpha_soft: float = pydantic.Field(7.0, gt=0)
    memory: Literal["hints", "none"] = "hints"
    l_max: int = pydantic.Field(3, ge=0, le=20)
    stop_distance: float = pydantic.Field(0.8, gt=0, le=3.0)
    blocked_stop_distance: float = pydantic.Field(
        1.5,
        ge=0,
        le=3.0,
        description="also STOP when the anchor is this close and no candidate gets closer",
    )
    anchor_max_separation: float = pydantic.Field(1.0, gt=0)
    on_skill_error: Literal["raise", "disable"] = "raise"

    @pydantic.model_validator(mode="after")
    def _soft_below_max(self) -> AgentConfig:
        if self.alpha_soft > self.alpha_max:
            raise ValueError("alpha_soft must not exceed alpha_max")
        return self


@dataclass
class EpisodeLog:
    """What the agent did in one episode, as the agent knows it (no ground truth)."""

    episode: EpisodeSpec
    poses: list[Pose] = field(default_factory=list)
    stopped: bool = False
    steps: int = 0
    vlm_calls: int = 0
    cache_hits: int = 0
    prompt_tokens: int = 0
    completion_tokens: int = 0
    vlm_latency_s: float = 0.0
    vlm_errors: int = 0
    vlm_fallbacks: int = 0
    skill_activations: dict[str, int] = field(default_factory=dict)
    skill_failures: list[dict[str, Any]] = field(default_factory=list)
    step_log: list[dict[str, Any]] = field(default_factory=list)
    hints: list[str] = field(default_factory=list)

    def count(self, usage: Usage) -> None:
        """Account one VLM call."""
        self.vlm_calls += 1
        self.cache_hits += int(usage.cache_hit)
        self.prompt_tokens += usage.prompt_tokens
        self.completion_tokens += usage.completion_tokens
        self.vlm_latency_s += usage.latency_s
        self.vlm_errors += int(usage.error is not None)
        self.vlm_fallbacks += int(usage.fallback)


def _r(values: Any) -> list[float]:
    return [round(float(v), 4) for v in values]


class Agent:
    """Runs episodes in any ``Env`` with any ``VLMBackend`` and any set of skills."""

    def __init__(self, vlm: VLMBackend, skills: Sequence[Skill], config: AgentConfig) -> None:
        self.vlm = vlm
        self.config = config
        self.layer = RefinementLayer(
            list(skills),
            alpha_soft=config.alpha_soft,
            alpha_max=config.alpha_max,
            on_skill_error=config.on_skill_error,
        )

    # ------------------------------------------------------------------
    def run_episode(self, env: Env, episode: EpisodeSpec, *, step_logs: bool = True) -> EpisodeLog:
        """Run one episode to STOP or to ``episode.max_steps``."""
        cfg = self.config
        hints = (
            [] if cfg.memory == "none" else [h.text for h in load_hints(episode.target, cfg.l_max)]
        )
        log = EpisodeLog(episode, hints=hints)
        history = History()
        mapper = Mapper()
        self.layer.reset(episode)
        self.layer.failures.clear()
        self.vlm.reset(episode, episode.target, hints)
        obs = env.reset(episode)
        log.poses.append(obs.pose)
        subgoal: str | None = None
        disks: tuple[Disk, ...] = ()
        for t in range(episode.max_steps):
            action, subgoal, disks, record = self._step(
                t, obs, episode, history, mapper, log, subgoal, disks
            )
            obs = env.step(action)
            log.steps = t + 1
            log.poses.append(obs.pose)
            if step_logs:
                fb = obs.feedback
                record["moved"] = None if fb is None else round(fb.distance_moved, 4)
                record["collided"] = None if fb is None else fb.collided
                log.step_log.append(record)
            if action is STOP:
                log.stopped = True
                break
            if obs.done:
                break
        log.skill_failures = [vars(f) for f in self.layer.failures]
        return log

    def _should_stop(self, pose: Pose, anchor: np.ndarray, views: Sequence[View]) -> bool:
        """STOP at the believed target: close to the anchor, or as close as the scene allows.

        An anchor lies on the object's visible surface, often well inside a
        bed or a sofa, so the body may never come within ``stop_distance``
        of it. Within ``blocked_stop_distance``, when no candidate motion of
        any view would bring the agent closer by a quarter metre, the agent
        has arrived as far as it can and stops.
        """
        cfg = self.config
        gap = math.hypot(anchor[0] - pose.x, anchor[1] - pose.y)
        if gap <= cfg.stop_distance:
            return True
        if gap > cfg.blocked_stop_distance:
            return False
        candidates = [c for view in views for c in candidates_from_view(view)]
        if not candidates:
            return True
        return _gap_after(_closest_to(candidates, pose, anchor), pose, anchor) > gap - 0.25

    # ------------------------------------------------------------------
    def _step(
        self,
        t: int,
        obs: Observation,
        episode: EpisodeSpec,
        history: History,
        mapper: Mapper,
        log: EpisodeLog,
        subgoal: str | None,
        disks: tuple[Disk, ...],
    ) -> tuple[Action, str | None, tuple[Disk, ...], dict[str, Any]]:
        cfg, target, pose = self.config, episode.target, obs.pose
        history.record_pose(pose, obs.feedback)
        started = time.perf_counter()

        predicted = self.vlm.predict(obs.panorama, target)
        log.count(predicted.usage)
        map_disks = [(d.center, d.radius, d.value) for d in disks]
        mapped = mapper.step(pose, obs.panorama, predicted.scores, disks=map_disks)
        context = StepContext(
            t,
            mapped.values,
            obs,
            history,
            mapped.surroundings,
            episode,
            cfg.alpha_max,
            cfg.alpha_soft,
        )
        refinement = self.layer.refine(mapped.values, context)
        for name in refinement.fired:
            log.skill_activations[name] = log.skill_activations.get(name, 0) + 1
        heading = refinement.heading
        view = obs.panorama[heading]

        plan = self.vlm.plan(view, target, subgoal)
        log.count(plan.usage)
        confirmed: tuple[int, int] | None = None
        if plan.detected:
            goal = self.vlm.goal(view, target)
            log.count(goal.usage)
            confirmed = goal.pixel
            if confirmed is not None:
                u, v = confirmed
                world = view.back_project(u, v)
                history.confirmations.append(
                    Confirmation(
                        t, heading, (u, v), (float(world[0]), float(world[1]), float(world[2]))
                    )
                )
        anchor = anchor_from_confirmations(history.confirmations, t, cfg.anchor_max_separation)
        if anchor is not None:
            history.anchors.append(anchor)

        action: Action
        choice: int | str | None = None
        motion = heading
        current = history.anchor
        motion, candidates = _first_navigable(obs.panorama.views, refinement.ranking)
        if current is not None and self._should_stop(pose, current.xy, obs.panorama.views):
            action = STOP
        else:
            view = obs.panorama[motion]
            if not candidates:
                action, choice = MoveAction(FALLBACK_DISTANCE, view.bearing), "fallback"
            elif current is not None:
                best = _closest_to(candidates, pose, current.xy)
                action, choice = MoveAction(best.distance, best.bearing), best.index
            else:
                act = self.vlm.act(view, candidates, plan.subgoal)
                log.count(act.usage)
                picked = next((c for c in candidates if c.index == act.choice), None)
                if picked is None:  # STOP without a belief, or an unknown index
                    picked = max(candidates, key=lambda c: c.distance)
                    choice = f"ignored:{act.choice}"
                else:
                    choice = picked.index
                action = MoveAction(picked.distance, picked.bearing)
        history.headings.append(motion)
        history.actions.append(action)
        history.detections.append(plan.detected)

        record = {
            "step": t,
            "pose": [round(pose.x, 4), round(pose.y, 4), round(pose.yaw, 4)],
            "predict": _r(predicted.scores),
            "read": _r(refinement.scores_in),
            "refined": _r(refinement.scores),
            "heading": heading,
            "motion": motion,
            "trace": [tr.as_dict() for tr in refinement.trace if tr.fired],
            "subgoal": plan.subgoal,
            "detected": plan.detected,
            "goal_pixel": None if confirmed is None else list(confirmed),
            "anchor": None if current is None else _r(current.position),
            "action": "STOP"
            if action is STOP
            else {"distance": round(action.distance, 4), "bearing": round(action.bearing, 4)},  # type: ignore[union-attr]
            "choice": choice,
            "timing": {"agent_ms": round(1000 * (time.perf_counter() - started), 2)},
        }
        return action, plan.subgoal, refinement.disks, record


def _first_navigable(views: Sequence[View], ranking: Sequence[int]) -> tuple[int, list[Candidate]]:
    """The best-ranked direction whose view offers a motion candidate, and its candidates."""
    for k in ranking:
        candidates = candidates_from_view(views[k])
        if candidates:
            return k, candidates
    return ranking[0], []


def _gap_after(candidate: Candidate, pose: Pose, goal: np.ndarray) -> float:
    """Distance from ``candidate``'s end point to ``goal``."""
    x = pose.x + candidate.distance * math.cos(candidate.bearing)
    y = pose.y + candidate.distance * math.sin(candidate.bearing)
    return math.hypot(x - goal[0], y - goal[1])


def _closest_to(candidates: Sequence[Candidate], pose: Pose, goal: np.ndarray) -> Candidate:
    """The candidate whose end point lands nearest to ``goal``."""
    return min(candidates, key=lambda c: _gap_after(c, pose, goal))
