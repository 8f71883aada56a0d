"""Ground-truth labels, SPL, and the evaluator's stuck and loop counters."""

from __future__ import annotations

import pytest

from skillnav_core.eval.evaluator import count_loop_events, count_stuck_events, label_episode
from skillnav_core.eval.summary import summarize


def straight(n: int, step: float = 1.0) -> list[tuple[float, float]]:
    return [(i * step, 0.0) for i in range(n)]


def geodesic_to_x(goal_x: float):
    return lambda xy: abs(goal_x - xy[0])


def test_success_requires_stop_within_the_success_region() -> None:
    path = straight(5)
    is_success = lambda xy: abs(4.0 - xy[0]) <= 1.0  # noqa: E731
    ok = label_episode(path, True, geodesic_to_x(4.0), is_success)
    assert ok["outcome"] == "success" and ok["spl"] == pytest.approx(1.0)
    not_stopped = label_episode(path, False, geodesic_to_x(4.0), is_success)
    assert not_stopped["outcome"] == "max_steps" and not_stopped["spl"] == 0.0
    early = label_episode(path[:2], True, geodesic_to_x(4.0), is_success)
    assert early["outcome"] == "false_positive"


def test_spl_uses_the_travelled_path() -> None:
    detour = [(0.0, 0.0), (0.0, 3.0), (4.0, 3.0), (4.0, 0.0)]
    out = label_episode(detour, True, geodesic_to_x(4.0), lambda xy: xy[0] >= 3.9)
    assert out["path_length"] == pytest.approx(10.0)
    assert out["spl"] == pytest.approx(4.0 / 10.0)


def test_stuck_detector_fires_on_a_wedged_agent() -> None:
    wedged = [(0.0, 0.0), (1.0, 0.0), (1.02, 0.0), (1.03, 0.0), (1.03, 0.0), (2.5, 0.0)]
    assert count_stuck_events(wedged) == 1
    assert count_stuck_events(straight(10)) == 0


def test_loop_detector_fires_on_abab() -> None:
    abab = [(0.0, 0.0), (1.0, 0.0), (0.05, 0.0), (1.0, 0.05), (0.0, 0.0), (3.0, 3.0)]
    assert count_loop_events(abab) == 1
    assert count_loop_events(straight(10)) == 0
    assert count_loop_events([(0.0, 0.0)] * 6) == 0  # standing still is stuck, not a loop


def _line(i: int, outcome: str, cat: str, spl: float = 0.0) -> dict:
    return {
        "id": f"e{i}",
        "category": cat,
        "outcome": outcome,
        "spl": spl,
        "steps": 10,
        "vlm_calls": 30,
        "prompt_tokens": 900,
        "completion_tokens": 100,
        "skill_activations": {"abab": 1},
        "stuck_events": 1,
        "loop_events": 0,
    }


def test_summary_rates_are_percentages_and_errors_count_as_failures() -> None:
    lines = [
        _line(0, "success", "bed", 0.5),
        _line(1, "false_positive", "bed"),
        _line(2, "max_steps", "chair"),
        {"id": "e3", "category": "chair", "outcome": "error"},
    ]
    s = summarize(lines, {"k": 1})
    assert s["episodes"] == 4 and s["errors"] == 1
    assert (s["sr"], s["fp_rate"], s["ms_rate"]) == (25.0, 25.0, 25.0)
    assert s["spl"] == 12.5
    assert s["per_category"]["bed"] == {"succ": 1, "total": 2, "sr": 50.0, "spl": 25.0}
    assert s["tokens_per_episode"] == 750.0 and s["vlm_calls_per_episode"] == 22.5
    assert s["skill_activations"] == {"abab": 3} and s["stuck_events"] == 3
    assert summarize(list(reversed(lines)), {"k": 1}) == s
