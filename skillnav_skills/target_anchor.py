"""Target anchor: never forget a confirmed target (Tier.BOOST).

**Failure it fixes.** The Goal VLM confirms the target, the agent turns or
steps, and at the next step the Predict scores of that direction have dropped
(occlusion, a bad view), so the agent walks away from the object it had found
(the paper's "Miss the target object!" failure).

**When it fires.** An anchor forms when the Goal VLM confirmed the target on
two consecutive steps at world points at most ``max_separation`` metres apart;
the anchor is their world-space mean
(:func:`skillnav_core.anchor_from_confirmations`).

*Timing.* The agent appends a confirmation made at step ``t`` after the Goal
call of step ``t``, so the skill usually sees it from step ``t + 1`` on; the
conformance kit's scripts append it before the refinement of step ``t``. The
skill supports both: it takes the step of the *latest* confirmation, accepts
it when that step is the current or the previous one, and asks
``anchor_from_confirmations`` for a pair ending exactly there. Each pair is
used once, so a dropped anchor is not rebuilt from the same stale pair. A
newer agreeing pair replaces the anchor: the latest sighting is the best
estimate of where the target is.

From the step the anchor forms on, the skill proposes, at every step,
``LowerBoundBoost(floor, disks=[Disk(anchor_xy, r, alpha_max)])`` where
``floor_k = alpha_max`` for the headings whose rays reach the disk
(:meth:`Surroundings.reaches`) and 0 elsewhere. The Refinement Layer turns the
disk into the same per-direction floors, so the two agree; the agent also
writes the disk onto its value map.

*Exceptions.*

* Inside the disk (closer than ``r`` to the anchor) every heading reaches it,
  so a floor would flatten all scores to ``alpha_max`` and tell the agent
  nothing; the skill abstains there and lets the scores (and the agent's STOP
  decision) choose.
* **Invalidation.** When the agent has stood within ``reached_radius`` of the
  anchor for ``patience`` consecutive steps and no new confirmation arrived
  in that time, the sighting is taken to be false (a look-alike, a mirror) and
  the anchor is dropped; otherwise the boost would pull the agent back to it
  for the rest of the episode. A later agreeing pair forms a new anchor.
* Without surroundings (no map) the skill still proposes the disk, with an
  all-zero direction floor.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from pydantic import Field

from skillnav_core import (
    Anchor,
    Disk,
    EpisodeSpec,
    LowerBoundBoost,
    Skill,
    SkillParams,
    StepContext,
    Tier,
    anchor_from_confirmations,
    hookimpl,
)

__all__ = ["TargetAnchor", "skillnav_register_skills"]


class TargetAnchor(Skill):
    """Keep every heading toward a twice-confirmed target at ``alpha_max``."""

    name = "target_anchor"
    tier = Tier.BOOST

    class Params(SkillParams):
        """Anchor formation, disk radius and invalidation of target anchor."""

        max_separation: float = Field(
            default=1.0,
            gt=0.0,
            description=(
                "Largest planar distance (m) between the two confirmed world points. 1 m "
                "allows for depth noise and for large objects (a bed, a sofa) whose two "
                "confirmed pixels land on different parts."
            ),
        )
        r: float = Field(
            default=0.5,
            gt=0.0,
            description=(
                "Radius (m) of the boosted disk B(p*, r). 0.5 m covers the back-projection "
                "error and stays well inside the 1 m success distance."
            ),
        )
        reached_radius: float = Field(
            default=1.0,
            gt=0.0,
            description=(
                "Distance (m) at which the agent counts as standing at the anchor; the "
                "success distance, where a real target would be confirmed again."
            ),
        )
        patience: int = Field(
            default=3,
            ge=1,
            description=(
                "Consecutive steps at the anchor without a new confirmation after which "
                "the anchor is dropped as a false sighting. 3 gives the Plan and Goal VLMs "
                "a few looks, since they are only asked about the chosen heading's view."
            ),
        )

    params: Params

    def __init__(self, params: SkillParams | Mapping[str, Any] | None = None) -> None:
        super().__init__(params)
        self.reset(None)

    def reset(self, episode: EpisodeSpec | None) -> None:
        """Forget the anchor and the confirmations seen."""
        self.anchor: Anchor | None = None
        self._pair_used = -1  # step of the latest confirmation already turned into an anchor
        self._seen = -1  # step of the latest confirmation seen at all
        self._idle_at_anchor = 0  # consecutive steps at the anchor with nothing confirmed

    def observe(self, context: StepContext) -> None:
        """Form, replace or drop the anchor from the confirmations and the pose."""
        confirmations = context.history.confirmations
        fresh = bool(confirmations) and confirmations[-1].step > self._seen
        if fresh:
            latest = confirmations[-1].step
            self._seen = latest
            if latest in (context.step, context.step - 1) and latest > self._pair_used:
                separation = self.params.max_separation
                anchor = anchor_from_confirmations(confirmations, latest, separation)
                if anchor is not None:
                    self.anchor = anchor
                    self._pair_used = latest
        if self.anchor is None:
            return
        distance = math.dist((context.pose.x, context.pose.y), self.anchor.position[:2])
        if distance > self.params.reached_radius or fresh:
            self._idle_at_anchor = 0
            return
        self._idle_at_anchor += 1
        if self._idle_at_anchor >= self.params.patience:
            self.anchor = None
            self._idle_at_anchor = 0

    def propose(self, context: StepContext) -> LowerBoundBoost | None:
        """Floor the headings toward the anchor at ``alpha_max``; ``None`` without one."""
        if self.anchor is None:
            return None
        center = (float(self.anchor.position[0]), float(self.anchor.position[1]))
        if math.dist((context.pose.x, context.pose.y), center) <= self.params.r:
            return None  # inside the disk every heading reaches it: no ranking to give
        floor = np.zeros(context.k)
        if context.surroundings is not None:
            reach = context.surroundings.reaches(context.pose, center, self.params.r)
            floor[reach] = context.alpha_max
        disk = Disk(center=center, radius=self.params.r, value=context.alpha_max)
        return LowerBoundBoost(floor, disks=[disk], alpha_max=context.alpha_max)


@hookimpl
def skillnav_register_skills(register: Callable[[type[Skill]], None]) -> None:
    """Register :class:`TargetAnchor` (entry point ``skillnav.target_anchor``)."""
    register(TargetAnchor)
