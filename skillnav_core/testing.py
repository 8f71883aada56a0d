"""Conformance kit for skill packages, ours and third-party alike.

Subclass :class:`SkillConformance` in your package's tests and set
``skill_class``; pytest collects the inherited tests::

    from skillnav_core.testing import SkillConformance
    from my_package import MySkill

    class TestMySkill(SkillConformance):
        skill_class = MySkill
        invalid_params = [{"strength": -1.0}]

The kit drives the skill through the real :class:`RefinementLayer` on
synthetic episodes (:func:`scripted_episode`) that contain walking, being
stuck, oscillating and target confirmations, and checks that the declared
tier matches the interventions, that shapes and values are in range, that
the skill is deterministic and resets cleanly, that it never mutates its
inputs, and that bad parameters fail with a clear, dotted-path error.
Override :meth:`SkillConformance.scripts` to feed situations in which your
skill fires; ``must_fire`` makes the kit insist that it does.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from skillnav_core.errors import ConfigError
from skillnav_core.refinement import Refinement, RefinementLayer
from skillnav_core.skill import Skill, StepContext
from skillnav_core.state import (
    CameraIntrinsics,
    Confirmation,
    EpisodeSpec,
    History,
    Observation,
    Panorama,
    Pose,
    StepFeedback,
    Surroundings,
    View,
    camera_pose,
    direction_bearings,
)
from skillnav_core.tiers import ALPHA_MAX, HardOverride, LowerBoundBoost, SoftScaling

__all__ = [
    "ScriptedStep",
    "SkillConformance",
    "run_script",
    "scripted_episode",
    "synthetic_panorama",
]


def synthetic_panorama(pose: Pose, k: int = 6, depth: float = 2.0, size: int = 16) -> Panorama:
    """A tiny panorama of ``k`` flat views at the fixed world bearings."""
    intr = CameraIntrinsics.from_hfov(size, size * 3 // 4, 79.0)
    views = []
    for bearing in direction_bearings(k):
        pose_m = camera_pose(pose.x, pose.y, 0.88, float(bearing))
        views.append(
            View(
                rgb=np.zeros((intr.height, intr.width, 3), np.uint8),
                depth=np.full((intr.height, intr.width), depth, np.float32),
                camera_to_world=pose_m,
                intrinsics=intr,
                bearing=float(bearing),
            )
        )
    return Panorama(tuple(views))


@dataclass(frozen=True)
class ScriptedStep:
    """One synthetic step: where the agent is, what it felt and what the maps say."""

    pose: Pose
    feedback: StepFeedback | None
    scores: np.ndarray
    surroundings: Surroundings
    confirmation: Confirmation | None = None
    heading: int = 0


def scripted_episode(
    seed: int, k: int = 6, steps: int = 16, mode: str = "walk"
) -> list[ScriptedStep]:
    """A seeded synthetic episode.

    ``mode`` is ``walk`` (random progress), ``stuck`` (no displacement,
    collisions), ``oscillate`` (ABAB between two points), ``explored``
    (covered surroundings with low curiosity) or ``target`` (two nearby
    confirmations on consecutive steps, then walking on).
    """
    rng = np.random.default_rng(seed)
    x, y = 0.0, 0.0
    out: list[ScriptedStep] = []
    for t in range(steps):
        feedback: StepFeedback | None = None
        confirmation = None
        if t > 0:
            if mode == "stuck":
                moved, hit = 0.01 * rng.random(), True
            elif mode == "oscillate":
                x, y = (1.0, 0.0) if t % 2 else (0.0, 0.0)
                moved, hit = 1.0, False
            else:
                heading = rng.uniform(0, 2 * math.pi)
                moved, hit = rng.uniform(0.4, 1.5), bool(rng.random() < 0.1)
                x, y = x + moved * math.cos(heading), y + moved * math.sin(heading)
            feedback = StepFeedback(moved, hit, 1.0)
        if mode == "target" and t in (3, 4):
            wx, wy = 2.0 + 0.1 * (t - 3), 1.0
            confirmation = Confirmation(t, 0, (8, 6), (wx, wy, 0.5))
        explored = mode == "explored"
        scores = rng.uniform(0.0, 2.5 if explored else ALPHA_MAX, size=k)
        surroundings = Surroundings(
            free_distance=rng.uniform(0.0 if mode == "stuck" else 0.5, 4.0, size=k),
            explored=rng.uniform(0.7 if explored else 0.0, 1.0, size=k),
            frontier=rng.random(k) < (0.3 if explored else 0.5),
            visited=rng.uniform(0.0, 0.6, size=k),
            coverage=float(rng.uniform(0.8, 1.0) if explored else rng.uniform(0.0, 0.6)),
            mean_curiosity=float(scores.mean()),
        )
        out.append(
            ScriptedStep(Pose(x, y, 0.0), feedback, scores, surroundings, confirmation, t % k)
        )
    return out


def run_script(
    layer: RefinementLayer, script: Sequence[ScriptedStep], episode: EpisodeSpec | None = None
) -> list[Refinement]:
    """Drive ``layer`` through a script the way the agent does; return each refinement."""
    history = History()
    layer.reset(episode)
    results = []
    for t, step in enumerate(script):
        history.record_pose(step.pose, step.feedback)
        if step.confirmation is not None:
            history.confirmations.append(step.confirmation)
        obs = Observation(
            synthetic_panorama(step.pose, len(step.scores)), step.pose, t, step.feedback
        )
        scores = np.array(step.scores)
        scores.setflags(write=False)
        ctx = StepContext(t, scores, obs, history, step.surroundings, episode)
        refinement = layer.refine(scores, ctx)
        history.headings.append(refinement.heading)
        results.append(refinement)
    return results


@dataclass
class _Run:
    refinements: list[Refinement] = field(default_factory=list)


class SkillConformance:
    """Inherited pytest tests that every skill must pass. Set ``skill_class``."""

    skill_class: ClassVar[type[Skill]]
    #: Parameters used to build the skill under test.
    params: ClassVar[dict[str, Any]] = {}
    #: Parameter sets that must be rejected by ``Params`` validation.
    invalid_params: ClassVar[list[dict[str, Any]]] = []
    #: Whether the skill must fire at least once over :meth:`scripts`.
    must_fire: ClassVar[bool] = True
    k: ClassVar[int] = 6

    def scripts(self) -> list[list[ScriptedStep]]:
        """Synthetic episodes to run; override to add situations your skill handles."""
        modes = ("walk", "stuck", "oscillate", "explored", "target")
        return [scripted_episode(seed, self.k, 16, mode) for seed in (0, 1) for mode in modes]

    def make_skill(self) -> Skill:
        """A fresh skill instance built from :attr:`params`."""
        return self.skill_class(dict(self.params))

    def _run_all(self) -> list[list[Refinement]]:
        skill = self.make_skill()
        layer = RefinementLayer([skill], on_skill_error="raise")
        return [run_script(layer, script) for script in self.scripts()]

    # ------------------------------------------------------------------
    def test_declares_name_and_tier(self) -> None:
        """The class has a snake_case name, a Tier and a forbidding Params model."""
        from skillnav_core.registry import _check_skill_class

        _check_skill_class(self.skill_class, "conformance")

    def test_params_reject_unknown_keys(self) -> None:
        """An unknown parameter is a ConfigError with the dotted path."""
        try:
            self.skill_class({"definitely_not_a_param": 1})
        except ConfigError as exc:
            assert f"skill_params.{self.skill_class.name}.definitely_not_a_param" in str(exc)
        else:
            raise AssertionError("an unknown parameter was accepted")

    def test_invalid_params_rejected(self) -> None:
        """Every entry of ``invalid_params`` fails validation with the skill's path."""
        for bad in self.invalid_params:
            try:
                self.skill_class(bad)
            except ConfigError as exc:
                assert f"skill_params.{self.skill_class.name}" in str(exc)
            else:
                raise AssertionError(f"invalid parameters {bad} were accepted")

    def test_defaults_construct(self) -> None:
        """The skill builds with its default parameters."""
        assert self.skill_class().params == self.skill_class.Params()

    def test_interventions_match_tier_and_ranges(self) -> None:
        """Every proposal is of the declared tier; refined scores stay in range."""
        fired = False
        for refinements in self._run_all():
            for r in refinements:
                assert r.scores.shape == (self.k,)
                assert np.all(np.isfinite(r.scores))
                trace = r.trace[0]
                assert trace.tier is self.skill_class.tier
                fired |= trace.fired
                ceiling = max([ALPHA_MAX, *trace.proposed]) if trace.fired else ALPHA_MAX
                assert np.all(r.scores >= 0.0) and np.all(r.scores <= ceiling + 1e-9)
                assert 0 <= r.heading < self.k
        if self.must_fire:
            assert fired, f"{self.skill_class.name} never fired on the conformance scripts"

    def test_deterministic(self) -> None:
        """Two fresh instances on the same scripts give identical refinements."""
        first, second = self._run_all(), self._run_all()
        for run_a, run_b in zip(first, second, strict=True):
            for a, b in zip(run_a, run_b, strict=True):
                np.testing.assert_array_equal(a.scores, b.scores)
                assert a.trace == b.trace

    def test_reset_forgets_the_episode(self) -> None:
        """Replaying a script on a reused instance equals a fresh instance."""
        skill = self.make_skill()
        layer = RefinementLayer([skill], on_skill_error="raise")
        scripts = self.scripts()
        for script in scripts:
            run_script(layer, script)
        for script in scripts:
            again = run_script(layer, script)
            fresh = run_script(RefinementLayer([self.make_skill()], on_skill_error="raise"), script)
            assert [r.trace for r in again] == [r.trace for r in fresh]

    def test_inputs_not_mutated(self) -> None:
        """Proposals never change the context's scores, observation or history lists."""
        for script in self.scripts():
            skill = self.make_skill()
            history = History()
            skill.reset(None)
            for t, step in enumerate(script):
                history.record_pose(step.pose, step.feedback)
                if step.confirmation is not None:
                    history.confirmations.append(step.confirmation)
                scores = np.array(step.scores)
                obs = Observation(
                    synthetic_panorama(step.pose, self.k), step.pose, t, step.feedback
                )
                ctx = StepContext(t, scores.copy(), obs, history, step.surroundings)
                lengths = [len(history.poses), len(history.confirmations), len(history.anchors)]
                skill.observe(ctx)
                history.commit()
                intervention = skill.propose(ctx)
                np.testing.assert_array_equal(ctx.scores, scores)
                assert [len(history.poses), len(history.confirmations)] == lengths[:2]
                if intervention is not None:
                    assert isinstance(intervention, SoftScaling | LowerBoundBoost | HardOverride)
                history.headings.append(t % self.k)
