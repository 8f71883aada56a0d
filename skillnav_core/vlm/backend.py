"""The VLM backend protocol: the four roles of the pipeline behind one object.

A backend answers the Predict, Plan, Goal and Action questions of one step.
Every call returns a validated result model (see :mod:`skillnav_core.vlm.types`)
that carries a :class:`~skillnav_core.vlm.types.Usage` record, so the agent
can account tokens, calls, errors and fallbacks without knowing the backend.

Lifetime: **one backend instance serves one episode at a time.** ``reset``
starts an episode (seeding, per-episode prompt state such as the experience
hints); the calls of that episode follow in pipeline order. A runner that
keeps several episodes in flight makes one backend per episode, through the
factory registered under the backend's name (``skillnav_register_vlm_backends``).

Steps: a backend that needs the step index (the simulated VLM seeds its noise
with it) counts it itself. ``reset`` sets it to zero and every ``predict``
call opens a new step, because Predict is the first call of every step; the
Plan, Goal and Action calls that follow belong to that step.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

from skillnav_core.state import EpisodeSpec, Panorama, View
from skillnav_core.vlm.types import ActResult, Candidate, GoalResult, PlanResult, PredictResult

__all__ = ["VLMBackend"]


@runtime_checkable
class VLMBackend(Protocol):
    """What the agent needs from a vision-language model, one role per method."""

    def reset(self, episode: EpisodeSpec, target: str, hints: Sequence[str]) -> None:
        """Start ``episode``: seed the noise and fix the prompts' per-episode parts.

        :param episode: the episode being run (a backend may read its ``seed``
            and ``id``; nothing in it is ground truth).
        :param target: the object category searched for.
        :param hints: the experience hints' texts (at most ``L_max``), fixed
            for the whole episode.
        """
        ...

    def predict(self, views: Panorama, target: str) -> PredictResult:
        """Score each panorama direction in ``[0, 10]``; opens a new step."""
        ...

    def plan(self, view: View, target: str, previous: str | None) -> PlanResult:
        """Sub-goal text and detection flag for the chosen direction's view.

        :param previous: the sub-goal of the previous step, if any.
        """
        ...

    def goal(self, view: View, target: str) -> GoalResult:
        """Confirm the target and return its pixel ``(u, v)``, or reject (``None``)."""
        ...

    def act(self, view: View, candidates: Sequence[Candidate], subgoal: str) -> ActResult:
        """Choose one of ``candidates`` (by its 1-based ``index``) or ``"STOP"``.

        Callers pass at least one candidate unless they accept only STOP; the
        agent should turn to another direction when a view has none.
        """
        ...
