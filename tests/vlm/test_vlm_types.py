"""Validation of the VLM result models: bad values are rejected with clear messages."""

from __future__ import annotations

import math

import pytest
from pydantic import ValidationError

from skillnav_core.state import MoveAction
from skillnav_core.vlm import (
    ActResult,
    Candidate,
    GoalResult,
    PlanResult,
    PredictResult,
    Usage,
)

USAGE = Usage(prompt_tokens=10, completion_tokens=2, images=1, latency_s=0.0)


def test_predict_accepts_scores_in_range() -> None:
    r = PredictResult(scores=(0.0, 10.0, 3.5), usage=USAGE)
    assert r.scores == (0.0, 10.0, 3.5)


@pytest.mark.parametrize(
    ("scores", "message"),
    [
        ((1.0, 11.0), r"scores\[1\] = 11.0 is outside \[0, 10\]"),
        ((-0.5,), r"scores\[0\] = -0.5 is outside"),
        ((1.0, math.nan), r"scores\[1\] = nan is not a finite number"),
        ((math.inf,), r"not a finite number"),
        ((), r"empty"),
    ],
)
def test_predict_rejects_bad_scores(scores: tuple[float, ...], message: str) -> None:
    with pytest.raises(ValidationError, match=message):
        PredictResult(scores=scores, usage=USAGE)


def test_predict_checks_k_from_context() -> None:
    data = {"scores": (1.0, 2.0), "usage": USAGE}
    with pytest.raises(ValidationError, match="has 2 scores, expected K=6"):
        PredictResult.model_validate(data, context={"k": 6})
    assert PredictResult.model_validate(data, context={"k": 2}).scores == (1.0, 2.0)


def test_plan_rejects_blank_subgoal_and_strips() -> None:
    with pytest.raises(ValidationError, match="subgoal"):
        PlanResult(subgoal="   ", detected=False, usage=USAGE)
    assert PlanResult(subgoal=" the door ", detected=True, usage=USAGE).subgoal == "the door"


def test_goal_pixel_checked_against_view_size() -> None:
    assert GoalResult(pixel=None, usage=USAGE).confirmed is False
    ok = GoalResult.model_validate(
        {"pixel": (639, 479), "usage": USAGE}, context={"width": 640, "height": 480}
    )
    assert ok.pixel == (639, 479) and ok.confirmed
    with pytest.raises(ValidationError, match="u=640 is outside a view 640 pixels wide"):
        GoalResult.model_validate(
            {"pixel": (640, 0), "usage": USAGE}, context={"width": 640, "height": 480}
        )
    with pytest.raises(ValidationError, match="negative"):
        GoalResult(pixel=(-1, 3), usage=USAGE)


def test_act_choice_number_or_stop() -> None:
    assert ActResult(choice="STOP", usage=USAGE).stop
    assert ActResult(choice="stop", usage=USAGE).choice == "STOP"  # type: ignore[arg-type]
    assert ActResult(choice=2, usage=USAGE).choice == 2
    with pytest.raises(ValidationError, match="numbered from 1"):
        ActResult(choice=0, usage=USAGE)
    with pytest.raises(ValidationError, match="only 3 candidates"):
        ActResult.model_validate({"choice": 4, "usage": USAGE}, context={"n_candidates": 3})
    with pytest.raises(ValidationError, match="candidate number or 'STOP'"):
        ActResult(choice="left", usage=USAGE)  # type: ignore[arg-type]
    with pytest.raises(ValidationError, match="candidate number or 'STOP'"):
        ActResult(choice=True, usage=USAGE)


def test_usage_rejects_negative_counts() -> None:
    with pytest.raises(ValidationError, match="prompt_tokens"):
        Usage(prompt_tokens=-1, completion_tokens=0, images=0, latency_s=0.0)
    assert USAGE.total_tokens == 12


def test_candidate_bounds_and_action() -> None:
    c = Candidate(index=1, distance=1.2, bearing=0.5, pixel=(3, 4))
    assert c.to_action() == MoveAction(distance=1.2, bearing=0.5)
    with pytest.raises(ValidationError, match="distance"):
        Candidate(index=1, distance=1.8, bearing=0.0, pixel=(0, 0))
    with pytest.raises(ValidationError, match="index"):
        Candidate(index=0, distance=1.0, bearing=0.0, pixel=(0, 0))


def test_results_are_frozen() -> None:
    r = PlanResult(subgoal="the door", detected=False, usage=USAGE)
    with pytest.raises(ValidationError):
        r.detected = True
