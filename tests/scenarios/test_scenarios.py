"""Skill scenarios: each built-in skill fixes a scripted failure in a real pybullet episode.

Every scenario is a small hand-built scene, a scripted Predict (see
``scenario_kit``) that produces the failure, and two runs that differ only
in the skill list. The test asserts the *outcome* from ground truth (the
true trajectory, ``GroundTruth``, the layout's room rectangles) with the
skill off failing and on succeeding, and that the refinement trace shows the
skill firing. ``docs/scenarios.md`` records the measured figures.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import pytest
from scenario_kit import (
    Furniture,
    LowBox,
    Run,
    ScriptedVLM,
    build_layout,
    direction_of,
    longest_stuck_run,
    loop_steps,
    max_distance,
    median_depth_scores,
    run_scenario,
)

from skillnav_core.eval.evaluator import count_loop_events
from skillnav_core.sim import Door, GroundTruth, Layout, Room
from skillnav_core.state import EpisodeSpec, Panorama, Pose, View, direction_bearings, wrap_angle
from skillnav_core.vlm.simulated import SimVLMConfig
from skillnav_core.vlm.types import GoalResult, PredictResult

pytestmark = pytest.mark.slow

BEDROOM = (0.78, 0.7, 0.6)
LIVING = (0.6, 0.45, 0.3)


# -- anti_stuck -------------------------------------------------------------
#: Low clutter: 0.2 m high, 0.3 m deep, 1.2 m wide. From 3 cm away the camera
#: (0.88 m up, lower FOV edge 46 deg below the horizon) cannot see it, so the
#: view ahead shows free floor and offers candidates, but the body is blocked.
LOW_BOX = LowBox(2.6, 0.4, 2.9, 1.6, height=0.2)
WEDGED_START = Pose(2.6 - 0.18 - 0.03, 1.0)


def _fixated(views: Panorama, step: int) -> list[float]:
    """Predict fixated on direction 0 (+x): straight into the low box."""
    scores = [3.0] * len(views)
    scores[0] = 9.0
    return scores


def _wedged_runs() -> tuple[Run, Run]:
    layout = build_layout(
        [Room(0, "bedroom", 0.0, 0.0, 4.0, 4.0, BEDROOM)],
        furniture=[Furniture("bed", 0, 1.0, 3.0)],
        clutter=[LOW_BOX],
    )
    runs = [
        run_scenario(layout, WEDGED_START, "bed", ScriptedVLM(_fixated), skills, max_steps=15)
        for skills in ([], ["anti_stuck"])
    ]
    return runs[0], runs[1]


def test_anti_stuck_escapes_low_clutter() -> None:
    """Wedged against invisible low clutter by a Predict that keeps scoring it highest.

    Off: the view ahead offers candidates every step and every step bumps the
    box; the agent never gets 0.1 m from the start. On: after the 2-step
    window the skill forces the most open other heading, the agent travels
    more than a metre, and no stuck run outlasts the window.
    """
    off, on = _wedged_runs()
    assert off.fired("anti_stuck") == []
    assert max_distance(off.points, off.points[0]) < 0.1
    assert longest_stuck_run(off.points) >= 10

    fired = on.fired("anti_stuck")
    assert fired, "anti_stuck never fired against the low box"
    assert max_distance(on.points, on.points[0]) > 1.5
    assert longest_stuck_run(on.points) <= 2
    for step in fired:
        record = on.log.step_log[step]
        trace = on.trace(step, "anti_stuck")
        forced = [d for d, v in zip(trace["directions"], trace["after"], strict=True) if v == 10.0]
        # The forced escape is the heading taken, not the blocked one, and the body moves.
        assert forced == [record["heading"]]
        assert record["heading"] != 0
        assert record["moved"] > 1.0


# -- abab -------------------------------------------------------------------
PIVOT = (3.5, 2.0)


def _toward_pivot(views: Panorama, step: int) -> list[float]:
    """Predict that scores the heading toward a fixed point highest.

    It reads the camera position of the views it is handed (part of every
    view), nothing else. Each 1.7 m move overshoots the point, so the best
    heading flips back and forth.
    """
    x, y = views[0].position[:2]
    bearing = math.atan2(PIVOT[1] - y, PIVOT[0] - x)
    gaps = [abs(wrap_angle(bearing - float(b))) for b in direction_bearings(len(views))]
    scores = [3.0] * len(views)
    scores[gaps.index(min(gaps))] = 9.0
    return scores


def _abab_runs() -> tuple[Run, Run]:
    layout = build_layout(
        [Room(0, "living_room", 0.0, 0.0, 7.0, 4.0, LIVING)],
        furniture=[Furniture("sofa", 0, 6.3, 3.3, math.pi)],
    )
    # act_error = 0: Act never picks a wrong candidate by chance, so only a skill can end the loop.
    config = SimVLMConfig(act_error=0.0)
    runs = [
        run_scenario(
            layout, Pose(1.0, 2.0), "tv_monitor", ScriptedVLM(_toward_pivot, config), skills, 20
        )
        for skills in ([], ["abab"])
    ]
    return runs[0], runs[1]


def test_abab_breaks_an_oscillation() -> None:
    """Two headings win in turn; the agent bounces between two places across the pivot.

    Off: the evaluator labels many steps as A-B-A-B and the episode ends in the
    loop. On: the skill blocks the way back (trace: score 0 on the heading
    toward the repeated waypoint), loop steps drop and the agent ends elsewhere.
    """
    off, on = _abab_runs()
    assert off.fired("abab") == []
    assert loop_steps(off.points) >= 6
    assert count_loop_events(off.points[-4:]) == 1, "off: the episode should end in the loop"

    fired = on.fired("abab")
    assert fired, "abab never fired on a real A-B-A-B trajectory"
    assert loop_steps(on.points) <= 2
    assert loop_steps(on.points) < loop_steps(off.points)
    assert count_loop_events(on.points[-4:]) == 0
    first = fired[0]
    trace = on.trace(first, "abab")
    assert trace["after"] and all(v == 0.0 for v in trace["after"])
    assert on.log.step_log[first]["heading"] not in trace["directions"]
    # The blocked heading looks back at the waypoint p[t-1].
    here, waypoint = on.points[first], on.points[first - 1]
    back = math.atan2(waypoint[1] - here[1], waypoint[0] - here[0])
    nearest = min(range(6), key=lambda k: abs(wrap_angle(back - math.pi / 3 * k)))
    assert nearest in trace["directions"]


# -- target_anchor ----------------------------------------------------------
# Far enough that the anchor forms more than blocked_stop_distance from the agent.
BED_XY = (8.3, 2.0)


class DistractedVLM(ScriptedVLM):
    """Simulated VLM whose Predict loses interest in the target once it has been confirmed.

    Until its own Goal role confirmed the target on two consecutive steps it
    scores like the simulated VLM. Afterwards the confirmed directions score
    0, their neighbours 2, and every other direction 9.5: the target has
    "left the view" as far as Predict is concerned. Only this backend's own
    answers are remembered; it never sees the world.
    """

    def __init__(self) -> None:
        super().__init__(lambda views, step: [0.0] * len(views))
        self.confirmed: list[tuple[int, int]] = []  # (step, direction) of each confirmation

    def reset(self, episode: EpisodeSpec, target: str, hints: Sequence[str]) -> None:
        super().reset(episode, target, hints)
        self.confirmed = []

    def _distracted(self) -> bool:
        steps = [s for s, _ in self.confirmed]
        return any(b == a + 1 for a, b in itertools.pairwise(steps))

    def predict(self, views: Panorama, target: str) -> PredictResult:
        delegated = self.sim.predict(views, target)
        self.step += 1
        if not self._distracted():
            return delegated
        k = len(views)
        scores = [9.5] * k
        seen = {d for _, d in self.confirmed}
        for d in seen:
            scores[(d + 1) % k] = scores[(d - 1) % k] = 2.0
        for d in seen:
            scores[d] = 0.0
        return PredictResult.model_validate(
            {"scores": tuple(scores), "usage": delegated.usage}, context={"k": k}
        )

    def goal(self, view: View, target: str) -> GoalResult:
        result = self.sim.goal(view, target)
        if result.pixel is not None:
            self.confirmed.append((self.step, direction_of(view)))
        return result


def _anchor_runs() -> tuple[Run, Run, GroundTruth]:
    layout = build_layout(
        [Room(0, "bedroom", 0.0, 0.0, 9.0, 4.0, BEDROOM)],
        furniture=[Furniture("bed", 0, *BED_XY, math.pi)],
    )
    runs = [
        run_scenario(layout, Pose(1.0, 2.0), "bed", DistractedVLM(), skills, max_steps=20)
        for skills in ([], ["target_anchor"])
    ]
    return runs[0], runs[1], GroundTruth(layout)


def test_target_anchor_brings_the_agent_back_to_a_lost_target() -> None:
    """The bed is confirmed twice, then Predict prefers other directions.

    Off: the agent walks away from the anchor and never STOPs (no success).
    On: the boost floors the heading toward the anchor at alpha_max, the agent
    reaches it and STOPs within the success distance of the bed.
    """
    off, on, gt = _anchor_runs()
    assert off.fired("target_anchor") == []
    assert off.log.step_log[-1]["anchor"] is not None, "off: the anchor formed, and was not used"
    assert not (off.log.stopped and gt.is_success(off.points[-1], "bed"))
    assert gt.geodesic(off.points[-1], "bed") > 0.5  # not even in the success region

    fired = on.fired("target_anchor")
    assert fired, "target_anchor never fired after two confirmations"
    assert on.log.stopped
    assert gt.is_success(on.points[-1], "bed")
    assert on.log.steps < 10
    for step in fired:
        trace = on.trace(step, "target_anchor")
        assert trace["disks"], "the boost carries the anchor disk"
        assert on.log.step_log[step]["heading"] in trace["directions"]
        assert all(v == 10.0 for v in trace["after"])


# -- room_exhaustion --------------------------------------------------------
LEAVE_WITHIN = 20


def _room_layout(side: float) -> Layout:
    """Room 0 (side x side) with one 1 m door in its north wall into room 1."""
    rooms = [
        Room(0, "bedroom", 0.0, 0.0, side, side, BEDROOM),
        Room(1, "living_room", 0.0, side, side, side + 3.0, LIVING),
    ]
    doors = [Door(0, 1, side / 2, side, "x", 1.0)]
    furniture = [
        Furniture("bed", 0, 1.0, 1.0),
        Furniture("sofa", 1, side - 0.6, side + 1.5, math.pi),
    ]
    return build_layout(rooms, doors, furniture)


def _flat(views: Panorama, step: int) -> list[float]:
    """Low, nearly flat scores (2 to 3), slightly higher for close-up views."""
    return median_depth_scores(views)


def _first_outside(points: Sequence[tuple[float, float]], room: Room) -> int | None:
    return next((i for i, p in enumerate(points) if not room.contains(*p)), None)


def _room_runs(side: float, max_steps: int, start: Pose | None = None) -> tuple[Run, Run, Room]:
    layout = _room_layout(side)
    start = start or Pose(side / 2, side / 2)
    # anti_stuck runs in both arms: the flat scores send the agent into walls, and
    # the question here is only whether room_exhaustion gets it out of the room.
    runs = [
        run_scenario(layout, start, "tv_monitor", ScriptedVLM(_flat), skills, max_steps)
        for skills in (["anti_stuck"], ["anti_stuck", "room_exhaustion"])
    ]
    return runs[0], runs[1], layout.rooms[0]


def test_room_exhaustion_leaves_a_covered_room() -> None:
    """A 5 x 5 m room, fully seen from its centre, with flat low scores.

    Off: the agent keeps circling inside room 0 for the whole episode. On: once
    the room counts as covered and the doorway's frontier is within reach, the
    skill halves the explored headings and amplifies the one reaching the
    frontier; the agent walks out through the door (ground-truth rectangle)
    within LEAVE_WITHIN steps.
    """
    off, on, room = _room_runs(5.0, 25)
    assert off.fired("room_exhaustion") == []
    assert _first_outside(off.points, room) is None

    fired = on.fired("room_exhaustion")
    assert fired, "room_exhaustion never fired"
    left = _first_outside(on.points, room)
    assert left is not None and left <= LEAVE_WITHIN
    # The step that leaves is the one right after a firing that amplified the heading taken.
    step = left - 1
    assert step in fired
    trace = on.trace(step, "room_exhaustion")
    gammas = dict(zip(trace["directions"], trace["proposed"], strict=True))
    assert gammas[on.log.step_log[step]["heading"]] > 1.0
    assert all(g < 1.0 for d, g in gammas.items() if d != on.log.step_log[step]["heading"])
    # ... and the move crosses the north wall inside the 1 m doorway (x in [2, 3]).
    (x0, y0), (x1, y1) = on.points[step], on.points[left]
    crossing = x0 + (x1 - x0) * (room.y1 - y0) / (y1 - y0)
    assert 2.0 <= crossing <= 3.0


def test_room_exhaustion_fires_in_a_small_covered_room() -> None:
    """A closed 4 x 4 m room, seen completely within a few steps: the skill should fire."""
    layout = build_layout(
        [Room(0, "bedroom", 0.0, 0.0, 4.0, 4.0, BEDROOM)], furniture=[Furniture("bed", 0, 1.0, 1.0)]
    )
    run = run_scenario(
        layout,
        Pose(2.0, 2.8),
        "tv_monitor",
        ScriptedVLM(_flat),
        ["anti_stuck", "room_exhaustion"],
        10,
    )
    assert run.fired("room_exhaustion"), "room_exhaustion never fired in the fully seen room"
