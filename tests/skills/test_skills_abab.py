"""abab: the oscillation detector fires, blocks the way back, and the block expires."""

from __future__ import annotations

import math

import pytest
from skills_synthetic import Driver, trace_of

from skillnav_core import Pose
from skillnav_core.testing import SkillConformance
from skillnav_skills import AbabOscillation

A, B = (0.0, 0.0), (1.0, 0.0)


class TestAbabConformance(SkillConformance):
    """The shared conformance kit (its ``oscillate`` scripts make the skill fire)."""

    skill_class = AbabOscillation
    invalid_params = [
        {"tolerance": 0.0},
        {"min_separation": -1.0},
        {"min_separation": 0.2},  # not above the default tolerance of 0.25 m
        {"half_width_deg": 180.0},
        {"block_steps": 0},
    ]


def walk(drive: Driver, *points: tuple[float, float]) -> None:
    """Step the driver through ``points``."""
    for x, y in points:
        drive(x, y)


def test_detector_fires_on_abab_and_returns_the_waypoint() -> None:
    skill = AbabOscillation()
    poses = [Pose(*A), Pose(*B), Pose(*A), Pose(*B)]
    assert skill.detect(poses) == Pose(*A)  # p[t-1], the place it would bounce back to


def test_fires_through_the_refinement_layer_and_blocks_the_way_back() -> None:
    drive = Driver([AbabOscillation()])
    walk(drive, A, B, A)
    assert [r.fired for r in drive.results] == [(), (), ()]
    refinement = drive(*B)
    # from B the waypoint A lies at bearing pi: direction 3
    assert trace_of(refinement, "abab") == {3: 0.0}
    assert refinement.scores[3] == 0.0 and refinement.heading != 3
    assert drive.history.failed == drive.history.failed_by("abab") == {3}


def test_fires_within_the_position_tolerance() -> None:
    drive = Driver([AbabOscillation()])
    walk(drive, A, B, (0.1, 0.05))
    assert trace_of(drive(1.05, -0.1), "abab") == {3: 0.0}


@pytest.mark.parametrize(
    "points",
    [
        [A, B, A],  # only three poses
        [A, B, (0.0, 1.0), B],  # not back where it was two steps ago
        [A, B, (0.4, 0.0), B],  # p[t-2] beyond the tolerance
        [A, A, A, A],  # standing still is anti_stuck's business
        [A, (0.4, 0.0), A, (0.4, 0.0)],  # the two places are not min_separation apart
    ],
    ids=["short", "three-places", "outside-tolerance", "standing", "too-close"],
)
def test_silent_without_an_abab_pattern(points: list[tuple[float, float]]) -> None:
    drive = Driver([AbabOscillation()])
    walk(drive, *points)
    assert all(r.fired == () for r in drive.results)
    assert drive.history.failed == frozenset()


def test_block_expires_after_block_steps() -> None:
    drive = Driver([AbabOscillation()])
    walk(drive, A, B, A, B)  # detected at step 3, blocked through step 6
    for y in (1.0, 2.0, 3.0):
        assert trace_of(drive(1.0, y), "abab") == {3: 0.0}
        assert drive.history.failed == {3}
    refinement = drive(1.0, 4.0)  # step 7
    assert refinement.fired == ()
    assert drive.history.failed_by("abab") == frozenset()


def test_block_duration_is_a_parameter() -> None:
    drive = Driver([AbabOscillation({"block_steps": 1})])
    walk(drive, A, B, A, B)
    assert drive.results[-1].fired == ("abab",)
    assert drive(1.0, 1.0).fired == ()


def test_continued_oscillation_blocks_both_ways_and_extends_the_block() -> None:
    drive = Driver([AbabOscillation()])
    walk(drive, A, B, A, B, A)  # step 4, at A: the waypoint B lies at bearing 0
    assert trace_of(drive.results[-1], "abab") == {0: 0.0, 3: 0.0}
    walk(drive, B)  # step 5 re-detects direction 3: blocked through step 8 now
    walk(drive, (1.0, 1.0), (1.0, 2.0), (1.0, 3.0))  # steps 6, 7, 8
    assert trace_of(drive.results[7], "abab") == {0: 0.0, 3: 0.0}  # 0 blocked until step 7
    assert trace_of(drive.results[8], "abab") == {3: 0.0}
    assert drive(1.0, 4.0).fired == ()  # step 9


def _ring(degrees: float) -> tuple[float, float]:
    return (math.cos(math.radians(degrees)), math.sin(math.radians(degrees)))


@pytest.mark.parametrize(
    ("bearing_deg", "params", "blocked"),
    [
        (0.0, {}, {0: 0.0}),
        (10.0, {}, {0: 0.0}),  # the neighbour (1) is 50 deg off
        (25.0, {}, {0: 0.0, 1: 0.0}),  # the neighbour is 35 deg off: within 40
        (25.0, {"half_width_deg": 0.0}, {0: 0.0}),  # nearest only
        (-25.0, {}, {0: 0.0, 5: 0.0}),
    ],
)
def test_blocks_the_nearest_heading_and_neighbours_within_the_half_width(
    bearing_deg: float, params: dict[str, float], blocked: dict[int, float]
) -> None:
    waypoint = _ring(bearing_deg)
    drive = Driver([AbabOscillation(params)])
    walk(drive, waypoint, (0.0, 0.0), waypoint, (0.0, 0.0))  # detected at the origin
    assert trace_of(drive.results[3], "abab") == blocked
