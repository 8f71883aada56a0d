"""ABAB oscillation breaker: block the way back to a repeated waypoint (Tier.OVERRIDE).

**Failure it fixes.** Two places look equally promising in turn, so the agent
walks A, B, A, B, ... and never explores anything else. Each step moves, so a
pure displacement test can miss it; the loop only shows in the positions.

**When it fires.** With ``p = history.poses`` and ``t`` the current step, the
detector fires when, over the last four poses,

* ``|p[t] - p[t-2]| <= tolerance`` and ``|p[t-1] - p[t-3]| <= tolerance`` (the
  agent is back where it was two steps ago, twice), and
* ``|p[t] - p[t-1]| > min_separation`` (the two places are distinct; standing
  still is anti-stuck's business, not a loop).

The repeated waypoint is ``p[t-1]``, the place the agent would bounce back to.
The skill blocks the heading whose bearing is nearest to the bearing from
``p[t]`` to ``p[t-1]``, plus any other heading whose bearing lies within
``half_width_deg`` of it. Each blocked heading stays blocked for
``block_steps`` steps, the detection step included; a new detection of the
same heading extends its block. While any block is active the skill proposes
``HardOverride({k: 0})`` for the blocked headings and keeps them staged in
``F_t`` with ``history.stage_failed``; an expired block leaves ``F_t`` at the
step it expires, before any skill proposes.

Positions are compared as plain floats with explicit tolerances; there is no
hashing of poses (a loop detector keyed on hashed states can silently never
fire, which is why the tests make this one fire).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any, Self

import pydantic
from pydantic import Field

from skillnav_core import (
    EpisodeSpec,
    HardOverride,
    Pose,
    Skill,
    SkillParams,
    StepContext,
    Tier,
    direction_bearings,
    hookimpl,
    wrap_angle,
)

__all__ = ["AbabOscillation", "skillnav_register_skills"]


class AbabOscillation(Skill):
    """Detect A-B-A-B oscillation and block the headings back toward the waypoint."""

    name = "abab"
    tier = Tier.OVERRIDE

    class Params(SkillParams):
        """Tolerances, angular width and block duration of the ABAB detector."""

        tolerance: float = Field(
            default=0.25,
            gt=0.0,
            description=(
                "Distance (m) within which two poses count as the same place. 0.25 m is "
                "about half the agent's footprint, far above pose noise."
            ),
        )
        min_separation: float = Field(
            default=0.5,
            gt=0.0,
            description=(
                "Distance (m) the two alternating places must be apart. 0.5 m is about the "
                "shortest step the agent takes; shorter back-and-forth is being stuck."
            ),
        )
        half_width_deg: float = Field(
            default=40.0,
            ge=0.0,
            lt=180.0,
            description=(
                "Besides the nearest heading, also block headings within this angle (deg) of "
                "the bearing to the waypoint. With K = 6 (60 deg apart) a neighbour is "
                "blocked only when the waypoint lies within 20 deg of a sector boundary."
            ),
        )
        block_steps: int = Field(
            default=4,
            ge=1,
            description=(
                "Steps a blocked heading stays blocked, the detection step included: two "
                "periods of the A-B loop, enough to carry the agent somewhere new."
            ),
        )

        @pydantic.model_validator(mode="after")
        def _places_distinct(self) -> Self:
            if self.min_separation <= self.tolerance:
                raise ValueError(
                    f"min_separation ({self.min_separation}) must exceed tolerance "
                    f"({self.tolerance}), or one place could count as two"
                )
            return self

    params: Params

    def __init__(self, params: SkillParams | Mapping[str, Any] | None = None) -> None:
        super().__init__(params)
        self.reset(None)

    def reset(self, episode: EpisodeSpec | None) -> None:
        """Forget all blocks."""
        self._until: dict[int, int] = {}  # blocked heading -> first step it is free again

    def observe(self, context: StepContext) -> None:
        """Expire old blocks, detect a new oscillation and stage the blocked set."""
        before = set(self._until)
        step = context.step
        self._until = {k: end for k, end in self._until.items() if end > step}
        waypoint = self.detect(context.history.poses)
        if waypoint is not None:
            for k in self.headings_toward(context.pose, waypoint, context.k):
                self._until[k] = step + self.params.block_steps
        if set(self._until) != before:
            context.history.stage_failed(self.name, self._until)

    def propose(self, context: StepContext) -> HardOverride | None:
        """Override every blocked heading to 0; ``None`` when nothing is blocked."""
        if not self._until:
            return None
        return HardOverride(dict.fromkeys(sorted(self._until), 0.0))

    # -- the detector, public so that tests and tools can call it directly --
    def detect(self, poses: list[Pose]) -> Pose | None:
        """The repeated waypoint ``p[t-1]`` if the last four poses oscillate, else ``None``."""
        if len(poses) < 4:
            return None
        p3, p2, p1, p0 = poses[-4:]  # p0 is the current pose p[t]
        tol = self.params.tolerance
        if p0.distance_to(p2) > tol or p1.distance_to(p3) > tol:
            return None
        if p0.distance_to(p1) <= self.params.min_separation:
            return None
        return p1

    def headings_toward(self, pose: Pose, waypoint: Pose, k: int) -> list[int]:
        """Headings that look from ``pose`` toward ``waypoint``: the nearest, plus neighbours."""
        target = math.atan2(waypoint.y - pose.y, waypoint.x - pose.x)
        gaps = [abs(wrap_angle(target - float(b))) for b in direction_bearings(k)]
        nearest = min(range(k), key=lambda i: gaps[i])
        limit = math.radians(self.params.half_width_deg)
        return sorted({nearest} | {i for i in range(k) if gaps[i] <= limit})


@hookimpl
def skillnav_register_skills(register: Callable[[type[Skill]], None]) -> None:
    """Register :class:`AbabOscillation` (entry point ``skillnav.abab``)."""
    register(AbabOscillation)
