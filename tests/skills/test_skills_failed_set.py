"""F_t sharing: anti_stuck never escapes where abab blocks, whichever registered first.

The scene: the agent oscillates between A and B. From B the way back to A
(direction 3) is also the most open heading, so an escape that ignored
``F_t`` would pick exactly the heading abab blocks, and the merge (a block
beats a force) would silently cancel the escape.
"""

from __future__ import annotations

import numpy as np
import pytest
from skills_synthetic import Driver, surroundings, trace_of

from skillnav_core import Skill
from skillnav_skills import AbabOscillation, AntiStuck

FREE = (1.0, 3.0, 1.0, 4.0, 1.0, 1.0)  # 3 most open, then 1
ROOM = surroundings(free=FREE)
A, B = (0.0, 0.0), (1.0, 0.0)

ORDERS = {
    "anti_stuck-first": lambda: [AntiStuck(), AbabOscillation()],
    "abab-first": lambda: [AbabOscillation(), AntiStuck()],
}


def oscillate(skills: list[Skill]) -> Driver:
    """A, B, A, B with both skills registered in the given order."""
    drive = Driver(skills)
    for x, y in (A, B, A, B):
        drive(x, y, around=ROOM)
    return drive


@pytest.mark.parametrize("order", ORDERS)
def test_escape_avoids_the_abab_block_in_either_registration_order(order: str) -> None:
    drive = oscillate(ORDERS[order]())
    refinement = drive.results[3]
    assert set(refinement.fired) == {"abab", "anti_stuck"}
    assert trace_of(refinement, "abab") == {3: 0.0}
    # the escape is the second most open heading, not the blocked one
    assert trace_of(refinement, "anti_stuck") == {1: 10.0}
    assert refinement.heading == 1
    assert refinement.scores[3] == 0.0 and refinement.scores[1] == 10.0
    assert drive.history.failed == {3}


def test_both_orders_give_identical_refinements() -> None:
    first, second = (oscillate(make()) for make in ORDERS.values())
    for a, b in zip(first.results, second.results, strict=True):
        np.testing.assert_array_equal(a.scores, b.scores)
        assert a.heading == b.heading
        assert {t.skill: t for t in a.trace} == {t.skill: t for t in b.trace}


def test_without_abab_the_escape_takes_the_most_open_heading() -> None:
    # the control: the same walk with anti_stuck alone escapes along direction 3
    drive = oscillate([AntiStuck()])
    assert trace_of(drive.results[3], "anti_stuck") == {3: 10.0}


def test_union_of_both_owners_is_f_t() -> None:
    # stuck at B right after the oscillation: anti_stuck's failure and abab's block combine
    drive = oscillate([AbabOscillation(), AntiStuck()])
    drive(*B, around=ROOM)  # escape 1 executed, no movement: 1 fails
    assert drive.history.failed_by("anti_stuck") == {1}
    assert drive.history.failed_by("abab") == {3}
    assert drive.history.failed == {1, 3}
    # the next escape avoids both owners' directions
    assert trace_of(drive.results[4], "anti_stuck") == {0: 10.0, 1: 0.0}
