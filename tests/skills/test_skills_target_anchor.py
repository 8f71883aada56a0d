"""target_anchor: forms on two consecutive agreeing confirmations, boosts, and is dropped."""

from __future__ import annotations

import numpy as np
import pytest
from skills_synthetic import Driver, confirmation, context, surroundings, trace_of

from skillnav_core import Anchor, Confirmation, Disk, History, LowerBoundBoost
from skillnav_core.testing import SkillConformance
from skillnav_skills import TargetAnchor

LOW = (1.0, 1.0, 6.0, 1.0, 1.0, 1.0)  # direction 2 would win without the boost


class TestTargetAnchorConformance(SkillConformance):
    """The shared conformance kit (its ``target`` scripts make the skill fire)."""

    skill_class = TargetAnchor
    invalid_params = [
        {"max_separation": 0.0},
        {"r": -0.5},
        {"reached_radius": 0.0},
        {"patience": 0},
    ]


def anchor_of(drive: Driver) -> Anchor | None:
    """The anchor held by the driver's target_anchor skill."""
    skill = drive.skills[0]
    assert isinstance(skill, TargetAnchor)
    return skill.anchor


def anchored(skill: TargetAnchor | None = None) -> Driver:
    """An episode in which the target, near (2.05, 0), is anchored at step 4.

    Confirmations follow the agent's timing: the one made at step ``t`` is
    appended during step ``t + 1``.
    """
    drive = Driver([skill or TargetAnchor()])
    for _ in range(3):
        drive(0.0, 0.0, scores=LOW)
    assert drive(0.0, 0.0, scores=LOW, confirm=confirmation(2, 2.0, 0.0)).fired == ()
    drive(0.0, 0.0, scores=LOW, confirm=confirmation(3, 2.1, 0.0))
    return drive


def test_anchor_is_the_world_mean_of_the_two_confirmations() -> None:
    assert anchor_of(anchored()) == Anchor((2.05, 0.0, 0.5), 3)


def test_boost_floors_the_headings_that_reach_the_disk() -> None:
    refinement = anchored().results[-1]
    assert refinement.fired == ("target_anchor",)
    assert trace_of(refinement, "target_anchor") == {0: 10.0}
    assert refinement.disks == (Disk((2.05, 0.0), 0.5, 10.0),)
    np.testing.assert_allclose(refinement.scores, [10.0, 1.0, 6.0, 1.0, 1.0, 1.0])
    assert refinement.heading == 0


def test_proposal_floor_is_alpha_max_exactly_where_rays_reach() -> None:
    skill = TargetAnchor()
    history = History()
    history.confirmations += [confirmation(2, 2.0, 0.0), confirmation(3, 2.1, 0.0)]
    ctx = context(surroundings(), step=4, history=history)
    skill.observe(ctx)
    proposal = skill.propose(ctx)
    assert isinstance(proposal, LowerBoundBoost)
    assert ctx.surroundings is not None
    reach = ctx.surroundings.reaches(ctx.pose, (2.05, 0.0), 0.5)
    np.testing.assert_array_equal(proposal.floor, np.where(reach, 10.0, 0.0))


def test_kit_timing_confirmation_visible_on_its_own_step_also_anchors() -> None:
    drive = Driver([TargetAnchor()])
    drive(0.0, 0.0, scores=LOW)
    drive(0.0, 0.0, scores=LOW, confirm=confirmation(1, 2.0, 0.0))
    assert drive(0.0, 0.0, scores=LOW, confirm=confirmation(2, 2.1, 0.0)).heading == 0


def test_boost_lasts_for_the_rest_of_the_episode_and_follows_the_pose() -> None:
    drive = anchored()
    for _ in range(10):
        assert drive(0.0, 0.0, scores=LOW).heading == 0
    # from the far side the anchor lies at bearing pi: direction 3
    refinement = drive(4.0, 0.0, scores=LOW)
    assert trace_of(refinement, "target_anchor") == {3: 10.0}


@pytest.mark.parametrize(
    ("first", "second"),
    [
        (confirmation(2, 2.0, 0.0), confirmation(4, 2.1, 0.0)),  # not consecutive
        (confirmation(2, 2.0, 0.0), confirmation(3, 3.5, 0.0)),  # 1.5 m apart
    ],
    ids=["gap-step", "too-far-apart"],
)
def test_no_anchor_without_two_consecutive_agreeing_confirmations(
    first: Confirmation, second: Confirmation
) -> None:
    drive = Driver([TargetAnchor()])
    for t in range(7):
        confirm = first if t == first.step + 1 else second if t == second.step + 1 else None
        assert drive(0.0, 0.0, scores=LOW, confirm=confirm).fired == ()


def test_stale_pair_is_ignored() -> None:
    # a pair whose latest confirmation is older than the previous step never anchors
    skill = TargetAnchor()
    history = History()
    history.confirmations += [confirmation(2, 2.0, 0.0), confirmation(3, 2.1, 0.0)]
    ctx = context(surroundings(), step=6, history=history)
    skill.observe(ctx)
    assert skill.anchor is None and skill.propose(ctx) is None


def test_abstains_inside_the_disk_but_keeps_the_anchor() -> None:
    drive = anchored()
    refinement = drive(2.0, 0.1, scores=LOW)  # 0.11 m from the anchor
    assert refinement.fired == () and refinement.heading == 2
    assert anchor_of(drive) is not None


def test_anchor_dropped_after_patience_steps_at_it_with_nothing_confirmed() -> None:
    drive = anchored()
    # 0.55 m from the anchor: within reached_radius (1 m), outside the disk (0.5 m)
    assert drive(1.5, 0.0, scores=LOW).fired == ("target_anchor",)  # idle 1
    assert drive(1.5, 0.0, scores=LOW).fired == ("target_anchor",)  # idle 2
    assert drive(1.5, 0.0, scores=LOW).fired == ()  # idle 3 = patience: dropped
    assert anchor_of(drive) is None
    # the same old pair is not turned into an anchor again
    assert drive(0.0, 0.0, scores=LOW).fired == ()


def test_a_new_confirmation_at_the_anchor_keeps_it_alive() -> None:
    drive = anchored()
    drive(1.5, 0.0, scores=LOW)  # idle 1
    drive(1.5, 0.0, scores=LOW)  # idle 2
    drive(1.5, 0.0, scores=LOW, confirm=confirmation(6, 2.0, 0.0))  # fresh: idle 0
    assert drive(1.5, 0.0, scores=LOW).fired == ("target_anchor",)  # idle 1
    assert drive(1.5, 0.0, scores=LOW).fired == ("target_anchor",)  # idle 2
    assert drive(1.5, 0.0, scores=LOW).fired == ()  # idle 3: dropped


def test_patience_is_a_parameter() -> None:
    drive = anchored(TargetAnchor({"patience": 1}))
    assert drive(1.5, 0.0, scores=LOW).fired == ()


def test_a_newer_agreeing_pair_replaces_the_anchor() -> None:
    drive = anchored()
    drive(0.0, 0.0, scores=LOW, confirm=confirmation(5, 0.0, 2.0))
    refinement = drive(0.0, 0.0, scores=LOW, confirm=confirmation(6, 0.0, 2.2))
    assert anchor_of(drive) == Anchor((0.0, 2.1, 0.5), 6)
    assert refinement.disks == (Disk((0.0, 2.1), 0.5, 10.0),)
    assert 1 in trace_of(refinement, "target_anchor")  # bearing pi/2 lies between 1 and 2


def test_without_a_map_only_the_disk_is_proposed() -> None:
    skill = TargetAnchor()
    history = History()
    history.confirmations += [confirmation(2, 2.0, 0.0), confirmation(3, 2.1, 0.0)]
    ctx = context(None, step=4, history=history)
    skill.observe(ctx)
    proposal = skill.propose(ctx)
    assert isinstance(proposal, LowerBoundBoost)
    assert proposal.touched() == () and proposal.disks == (Disk((2.05, 0.0), 0.5, 10.0),)
