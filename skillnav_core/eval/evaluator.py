"""Episode labels and metrics, computed from ground truth by the evaluator alone.

* ``success``: the agent emitted STOP and its true position is within
  ``d_succ`` (geodesically: on a success cell) of an instance of the target.
* ``false_positive``: the agent stopped anywhere else.
* ``max_steps``: the agent never stopped. There is no success at the step
  limit without STOP (WMNav counts one; we do not).
* ``error``: the episode crashed; it counts as a failure.

SPL = success * l / max(l, p), with l the geodesic start-to-goal distance
and p the length of the path actually travelled.

Stuck and loop events are counted from the true trajectory, so they exist
whether or not any skill runs:

* a *stuck* step is one where the agent's position moved less than
  ``STUCK_DISPLACEMENT`` over the last ``STUCK_WINDOW`` steps; an event is a
  maximal run of stuck steps;
* a *loop* step is one where the last four positions alternate A, B, A, B
  (A and B more than ``LOOP_TOLERANCE`` apart, the repeats within it); an
  event is a maximal run of loop steps.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from typing import Any

__all__ = [
    "LOOP_TOLERANCE",
    "STUCK_DISPLACEMENT",
    "STUCK_WINDOW",
    "count_loop_events",
    "count_stuck_events",
    "label_episode",
    "path_length",
]

STUCK_WINDOW = 2
STUCK_DISPLACEMENT = 0.1
LOOP_TOLERANCE = 0.3

Point = tuple[float, float]


def _dist(a: Point, b: Point) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def path_length(points: Sequence[Point]) -> float:
    """Length of a polyline in metres."""
    return sum(_dist(a, b) for a, b in itertools.pairwise(points))


def _runs(flags: Sequence[bool]) -> int:
    count, previous = 0, False
    for flag in flags:
        count += int(flag and not previous)
        previous = flag
    return count


def count_stuck_events(points: Sequence[Point]) -> int:
    """Maximal runs of steps with less than 0.1 m moved over a 2-step window."""
    flags = [
        _dist(points[t], points[t - STUCK_WINDOW]) < STUCK_DISPLACEMENT
        for t in range(STUCK_WINDOW, len(points))
    ]
    return _runs(flags)


def count_loop_events(points: Sequence[Point]) -> int:
    """Maximal runs of A-B-A-B alternation over the last four positions."""
    flags = []
    for t in range(3, len(points)):
        a0, b0, a1, b1 = points[t - 3], points[t - 2], points[t - 1], points[t]
        flags.append(
            _dist(a0, a1) < LOOP_TOLERANCE
            and _dist(b0, b1) < LOOP_TOLERANCE
            and _dist(a1, b1) > LOOP_TOLERANCE
        )
    return _runs(flags)


def label_episode(
    points: Sequence[Point],
    stopped: bool,
    geodesic: Callable[[Point], float],
    is_success: Callable[[Point], bool],
) -> dict[str, Any]:
    """Outcome and metrics of one episode from its true trajectory.

    ``geodesic(xy)`` is the geodesic distance to the nearest success cell of
    the target category; ``is_success(xy)`` says whether ``xy`` is one.
    """
    start, end = points[0], points[-1]
    start_distance = geodesic(start)
    travelled = path_length(points)
    if stopped:
        outcome = "success" if is_success(end) else "false_positive"
    else:
        outcome = "max_steps"
    success = outcome == "success"
    spl = 0.0
    if success:
        spl = start_distance / max(start_distance, travelled) if start_distance > 0 else 1.0
    end_distance = geodesic(end)
    return {
        "outcome": outcome,
        "success": success,
        "spl": round(spl, 6),
        "path_length": round(travelled, 4),
        "geodesic_start": round(start_distance, 4),
        "geodesic_end": round(end_distance, 4) if math.isfinite(end_distance) else None,
        "stuck_events": count_stuck_events(points),
        "loop_events": count_loop_events(points),
    }
