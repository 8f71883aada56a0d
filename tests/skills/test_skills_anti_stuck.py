"""anti_stuck: fires on a small window displacement, eliminates dead ends, clears on moving."""

from __future__ import annotations

from skills_synthetic import Driver, context, surroundings, trace_of

from skillnav_core import HardOverride, History, Pose
from skillnav_core.testing import SkillConformance
from skillnav_skills import AntiStuck

# openness ranking: 1 (4.0), 3 (3.0), 5 (2.5), 2 (2.0), 0 (1.0), 4 (0.5)
FREE = (1.0, 4.0, 2.0, 3.0, 0.5, 2.5)
ROOM = surroundings(free=FREE)


class TestAntiStuckConformance(SkillConformance):
    """The shared conformance kit (its ``stuck`` scripts make the skill fire)."""

    skill_class = AntiStuck
    invalid_params = [
        {"window": 0},
        {"tau_move": 0.0},
        {"c_esc": 0.0},
        {"c_esc": 10.5},
    ]


def stuck_at_origin(steps: int, skill: AntiStuck | None = None) -> Driver:
    """An episode of ``steps`` steps in which the agent never leaves the origin."""
    drive = Driver([skill or AntiStuck()])
    for _ in range(steps):
        drive(0.0, 0.0, around=ROOM)
    return drive


def test_silent_while_the_history_is_shorter_than_the_window() -> None:
    drive = stuck_at_origin(2)
    assert [r.fired for r in drive.results] == [(), ()]


def test_silent_while_moving() -> None:
    drive = Driver([AntiStuck()])
    for t in range(6):
        assert drive(0.6 * t, 0.0, around=ROOM).fired == ()


def test_window_displacement_at_tau_is_not_stuck() -> None:
    drive = Driver([AntiStuck()])
    for x in (0.0, 0.05, 0.1):  # |p[2] - p[0]| = 0.1 m, not below tau_move
        assert drive(x, 0.0, around=ROOM).fired == ()


def test_fires_below_tau_and_forces_the_most_open_heading() -> None:
    drive = Driver([AntiStuck()])
    drive(0.0, 0.0, around=ROOM)
    drive(0.03, 0.0, around=ROOM)
    refinement = drive(0.05, 0.0, around=ROOM)  # 0.05 m over W = 2 steps
    assert trace_of(refinement, "anti_stuck") == {1: 10.0}
    assert refinement.heading == 1 and refinement.scores[1] == 10.0


def test_failed_escapes_are_eliminated_most_open_first() -> None:
    drive = stuck_at_origin(8)
    proposals = [trace_of(r, "anti_stuck") for r in drive.results[2:]]
    assert proposals == [
        {1: 10.0},
        {1: 0.0, 3: 10.0},
        {1: 0.0, 3: 0.0, 5: 10.0},
        {1: 0.0, 2: 10.0, 3: 0.0, 5: 0.0},
        {0: 10.0, 1: 0.0, 2: 0.0, 3: 0.0, 5: 0.0},
        {0: 0.0, 1: 0.0, 2: 0.0, 3: 0.0, 4: 10.0, 5: 0.0},
    ]
    assert [r.heading for r in drive.results[2:]] == [1, 3, 5, 2, 0, 4]
    assert drive.history.failed_by("anti_stuck") == {0, 1, 2, 3, 5}


def test_failed_set_is_shared_as_f_t() -> None:
    drive = stuck_at_origin(5)
    assert drive.history.failed == drive.history.failed_by("anti_stuck") == {1, 3}


def test_every_heading_failed_falls_back_to_the_least_recently_failed() -> None:
    drive = stuck_at_origin(10)
    # at step 8 all six failed (order 1, 3, 5, 2, 0, 4): retry 1; it fails again, retry 3
    blocked = dict.fromkeys(range(6), 0.0)
    assert trace_of(drive.results[8], "anti_stuck") == {**blocked, 1: 10.0}
    assert trace_of(drive.results[9], "anti_stuck") == {**blocked, 3: 10.0}
    assert [drive.results[t].heading for t in (8, 9)] == [1, 3]


def test_failed_set_clears_once_the_agent_moves_again() -> None:
    drive = stuck_at_origin(5)  # failed {1, 3}, escape 5 forced at step 4
    refinement = drive(0.0, 1.0, around=ROOM)  # the escape worked
    assert refinement.fired == ()
    assert drive.history.failed_by("anti_stuck") == frozenset()
    # stuck again later: elimination starts afresh from the most open heading
    drive(0.0, 1.0, around=ROOM)
    assert trace_of(drive(0.0, 1.0, around=ROOM), "anti_stuck") == {1: 10.0}


def test_an_escape_that_was_not_executed_does_not_count_as_failed() -> None:
    skill, history = AntiStuck(), History()
    for step in range(3):
        history.record_pose(Pose(0.0, 0.0), None)
        ctx = context(ROOM, step=step, history=history)
        skill.observe(ctx)
        history.commit()
        proposal = skill.propose(ctx)
        history.headings.append(4)  # the agent executed something else
    assert isinstance(proposal, HardOverride) and dict(proposal.values) == {1: 10.0}
    history.record_pose(Pose(0.0, 0.0), None)
    ctx = context(ROOM, step=3, history=history)
    skill.observe(ctx)
    history.commit()
    again = skill.propose(ctx)
    assert isinstance(again, HardOverride) and dict(again.values) == {1: 10.0}
    assert history.failed == frozenset()


def test_window_and_escape_value_are_parameters() -> None:
    drive = stuck_at_origin(4, AntiStuck({"window": 3, "c_esc": 8.0}))
    assert [r.fired for r in drive.results[:3]] == [(), (), ()]
    assert trace_of(drive.results[3], "anti_stuck") == {1: 8.0}


def test_abstains_without_a_map() -> None:
    drive = Driver([AntiStuck()])
    for _ in range(4):
        assert drive(0.0, 0.0, no_map=True).fired == ()
