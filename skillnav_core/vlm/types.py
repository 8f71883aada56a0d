"""Validated results of the four VLM roles, their usage record, and motion candidates.

Every backend (simulated or real) returns these models, so the agent never
handles a raw string. Validation happens once, where a result is built: a
score outside ``[0, ALPHA_MAX]``, a pixel outside the view or a choice that
names no candidate is rejected with a message that says which field was wrong.

Checks that need the caller's context (how many directions, the view size, the
number of candidates) are passed through pydantic's validation context::

    PredictResult.model_validate(data, context={"k": 6})
    GoalResult.model_validate(data, context={"width": 640, "height": 480})
    ActResult.model_validate(data, context={"n_candidates": 5})

Without a context the structural checks still apply.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator

from skillnav_core.state import MoveAction

__all__ = [
    "ALPHA_MAX",
    "MAX_CANDIDATE_DISTANCE",
    "ActResult",
    "Candidate",
    "GoalResult",
    "PlanResult",
    "PredictResult",
    "Usage",
]

#: Upper end of the Predict score range (the paper's alpha_max).
ALPHA_MAX = 10.0

#: Longest motion primitive, in metres (WMNav's cap, which we keep).
MAX_CANDIDATE_DISTANCE = 1.7


def _context(info: ValidationInfo, key: str) -> int | None:
    """Read an optional integer from the validation context."""
    if isinstance(info.context, dict) and info.context.get(key) is not None:
        return int(info.context[key])
    return None


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class Usage(_Frozen):
    """What one VLM call cost and how it went.

    ``prompt_tokens`` is an estimate for the simulated backend (see
    :func:`skillnav_core.vlm.estimate_tokens`) and the billed count for a real
    one. ``latency_s`` is wall time and is host-dependent, so evaluation logs
    keep it under ``timing``. ``fallback`` marks a result that a backend made
    up after an error (for example a retry budget ran out); ``error`` says why.
    """

    prompt_tokens: int = Field(ge=0)
    completion_tokens: int = Field(ge=0)
    images: int = Field(ge=0)
    latency_s: float = Field(ge=0.0, allow_inf_nan=False)
    cache_hit: bool = False
    fallback: bool = False
    error: str | None = None

    @property
    def total_tokens(self) -> int:
        """Prompt plus completion tokens."""
        return self.prompt_tokens + self.completion_tokens


class PredictResult(_Frozen):
    """Predict VLM: one curiosity score in ``[0, ALPHA_MAX]`` per panorama direction."""

    scores: tuple[float, ...]
    usage: Usage

    @field_validator("scores")
    @classmethod
    def _check_scores(cls, scores: tuple[float, ...], info: ValidationInfo) -> tuple[float, ...]:
        if not scores:
            raise ValueError("PredictResult.scores is empty; give one score per direction")
        k = _context(info, "k")
        if k is not None and len(scores) != k:
            raise ValueError(f"PredictResult.scores has {len(scores)} scores, expected K={k}")
        for i, s in enumerate(scores):
            if not math.isfinite(s):
                raise ValueError(f"PredictResult.scores[{i}] = {s} is not a finite number")
            if not 0.0 <= s <= ALPHA_MAX:
                raise ValueError(f"PredictResult.scores[{i}] = {s} is outside [0, {ALPHA_MAX:g}]")
        return scores


class PlanResult(_Frozen):
    """Plan VLM: a sub-goal for the Action VLM and the detection flag ``z``."""

    subgoal: str = Field(min_length=1, max_length=500)
    detected: bool
    usage: Usage

    @field_validator("subgoal")
    @classmethod
    def _check_subgoal(cls, subgoal: str) -> str:
        if not subgoal.strip():
            raise ValueError("PlanResult.subgoal is blank; describe what to move toward")
        return subgoal.strip()


class GoalResult(_Frozen):
    """Goal VLM: the confirmed target pixel ``(u, v)`` (column, row), or ``None`` to reject."""

    pixel: tuple[int, int] | None
    usage: Usage

    @field_validator("pixel")
    @classmethod
    def _check_pixel(
        cls, pixel: tuple[int, int] | None, info: ValidationInfo
    ) -> tuple[int, int] | None:
        if pixel is None:
            return None
        u, v = pixel
        if u < 0 or v < 0:
            raise ValueError(f"GoalResult.pixel {pixel} has a negative coordinate")
        width, height = _context(info, "width"), _context(info, "height")
        if width is not None and u >= width:
            raise ValueError(f"GoalResult.pixel u={u} is outside a view {width} pixels wide")
        if height is not None and v >= height:
            raise ValueError(f"GoalResult.pixel v={v} is outside a view {height} pixels high")
        return pixel

    @property
    def confirmed(self) -> bool:
        """Whether the Goal VLM confirmed the target."""
        return self.pixel is not None


class ActResult(_Frozen):
    """Action VLM: the 1-based number of the chosen candidate, or ``"STOP"``."""

    choice: int | Literal["STOP"]
    usage: Usage

    @field_validator("choice", mode="before")
    @classmethod
    def _check_choice(cls, choice: object, info: ValidationInfo) -> int | str:
        if isinstance(choice, str) and choice.strip().upper() == "STOP":
            return "STOP"
        # bool is an int subclass; True as "candidate 1" would hide a parsing bug.
        if isinstance(choice, bool) or not isinstance(choice, int):
            raise ValueError(
                f"ActResult.choice must be a candidate number or 'STOP', got {choice!r}"
            )
        if choice < 1:
            raise ValueError(f"ActResult.choice = {choice}; candidates are numbered from 1")
        n = _context(info, "n_candidates")
        if n is not None and choice > n:
            raise ValueError(f"ActResult.choice = {choice}, but only {n} candidates were drawn")
        return choice

    @property
    def stop(self) -> bool:
        """Whether the Action VLM chose STOP."""
        return self.choice == "STOP"


class Candidate(_Frozen):
    """One navigable polar motion primitive, as numbered on the annotated view.

    ``bearing`` is a world bearing (radians, counter-clockwise from ``+x``);
    ``pixel`` is where the candidate's arrow ends in the view, ``(u, v)``.
    """

    index: int = Field(ge=1)
    distance: float = Field(gt=0.0, le=MAX_CANDIDATE_DISTANCE, allow_inf_nan=False)
    bearing: float = Field(allow_inf_nan=False)
    pixel: tuple[int, int]

    def to_action(self) -> MoveAction:
        """The motion this candidate stands for."""
        return MoveAction(distance=self.distance, bearing=self.bearing)
