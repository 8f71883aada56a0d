"""room_exhaustion: fires only in an exhausted, covered room, with the documented gammas."""

from __future__ import annotations

import numpy as np
import pytest
from skills_synthetic import Driver, context, surroundings, trace_of

from skillnav_core import SoftScaling, Surroundings
from skillnav_core.testing import SkillConformance
from skillnav_skills import RoomExhaustion

# explored fractions and frontiers of a room seen from its middle
EXPLORED = (0.9, 0.9, 0.2, 0.95, 0.5, 0.85)
FRONTIER = (False, False, False, True, False, False)


def exhausted(coverage: float = 0.9, curiosity: float = 1.5) -> Surroundings:
    """Surroundings of a covered room with nothing interesting in view."""
    return surroundings(
        explored=EXPLORED, frontier=FRONTIER, coverage=coverage, curiosity=curiosity
    )


class TestRoomExhaustionConformance(SkillConformance):
    """The shared conformance kit (its ``explored`` scripts make the skill fire)."""

    skill_class = RoomExhaustion
    invalid_params = [
        {"tau_exh": 0.0},
        {"tau_cov": 1.0},
        {"tau_cov": -0.1},
        {"explored_min": 0.0},
        {"gamma_explored": 0.0},
        {"gamma_explored": 1.5},
        {"gamma_frontier": 0.9},
    ]


def test_fires_with_the_documented_gammas() -> None:
    proposal = RoomExhaustion().propose(context(exhausted()))
    assert isinstance(proposal, SoftScaling)
    # explored and no frontier -> 0.5; frontier (even if explored) -> 1.5; else 1
    np.testing.assert_array_equal(proposal.gamma, [0.5, 0.5, 1.0, 1.5, 1.0, 0.5])


def test_refined_scores_follow_the_soft_clamp() -> None:
    refinement = Driver([RoomExhaustion()])(0.0, 0.0, scores=(4, 2, 3, 5, 6, 1), around=exhausted())
    # gamma * alpha, amplification stopped at alpha_soft = 7 (1.5 * 5 = 7.5 -> 7)
    np.testing.assert_allclose(refinement.scores, [2.0, 1.0, 3.0, 7.0, 6.0, 0.5])
    assert trace_of(refinement, "room_exhaustion") == {0: 0.5, 1: 0.5, 3: 1.5, 5: 0.5}


def test_exhaustion_steers_toward_the_doorway() -> None:
    # without the skill direction 4 (6.0) wins; with it the doorway (3) does
    refinement = Driver([RoomExhaustion()])(0.0, 0.0, scores=(4, 2, 3, 5, 6, 1), around=exhausted())
    assert refinement.heading == 3


@pytest.mark.parametrize(
    "overrides",
    [
        {"curiosity": 3.0},  # not below tau_exh (strict)
        {"curiosity": 6.0},
        {"coverage": 0.7},  # not above tau_cov (strict)
        {"coverage": 0.2},
    ],
    ids=["curiosity-at-threshold", "curious", "coverage-at-threshold", "uncovered"],
)
def test_silent_unless_both_conditions_hold(overrides: dict[str, float]) -> None:
    assert RoomExhaustion().propose(context(exhausted(**overrides))) is None


def test_silent_without_surroundings() -> None:
    refinement = Driver([RoomExhaustion()])(0.0, 0.0, no_map=True)
    assert refinement.fired == ()


def test_silent_when_no_direction_is_explored_or_open() -> None:
    around = surroundings(explored=(0.3,) * 6, coverage=0.9, curiosity=1.0)
    assert RoomExhaustion().propose(context(around)) is None


def test_params_change_the_gammas_and_thresholds() -> None:
    skill = RoomExhaustion({"gamma_explored": 0.8, "gamma_frontier": 2.0, "tau_exh": 1.0})
    assert skill.propose(context(exhausted())) is None  # curiosity 1.5 is now too high
    proposal = skill.propose(context(exhausted(curiosity=0.5)))
    assert isinstance(proposal, SoftScaling)
    np.testing.assert_array_equal(proposal.gamma, [0.8, 0.8, 1.0, 2.0, 1.0, 0.8])
