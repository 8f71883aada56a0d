"""Room exhaustion: leave a room that has nothing left to show (Tier.SOFT).

**Failure it fixes.** Once the agent has looked around a room, the Predict
VLM keeps handing out low, nearly flat scores, and the argmax wanders between
directions that lead back into space the agent has already seen (the paper's
"Invalid search!" failure).

**When it fires.** At a step where both

* ``surroundings.mean_curiosity < tau_exh`` (nothing in view looks
  promising), and
* ``surroundings.coverage > tau_cov`` (most of the free space around the agent
  is already observed),

hold. It then proposes ``SoftScaling(gamma)`` with, per direction ``k``:

* ``gamma_k = gamma_frontier`` (> 1) if the rays of ``k`` reach a frontier or
  doorway (``surroundings.frontier[k]``): the way out of the room;
* otherwise ``gamma_k = gamma_explored`` (< 1) if ``k`` is already explored
  (``surroundings.explored[k] >= explored_min``): more of the same room;
* otherwise ``gamma_k = 1``.

A frontier wins over "explored" because a heading that crosses a seen room to
reach its door is exactly the one to amplify. The skill returns ``None`` when
the condition does not hold, when there are no surroundings, or when every
``gamma_k`` would be 1.

Soft scaling only reorders the existing ranking: the Refinement Layer clamps
amplification at ``alpha_soft`` (7), so this skill can never outrank a boost or
an override.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pydantic import Field

from skillnav_core import Skill, SkillParams, SoftScaling, StepContext, Tier, hookimpl

__all__ = ["RoomExhaustion", "skillnav_register_skills"]


class RoomExhaustion(Skill):
    """Suppress explored headings and amplify frontier headings in an exhausted room."""

    name = "room_exhaustion"
    tier = Tier.SOFT

    class Params(SkillParams):
        """Thresholds and multipliers of room exhaustion.

        The paper names ``tau_exh`` and ``tau_cov`` without values; ours are
        chosen for scores in ``[0, 10]`` and for the agent's coverage fraction.
        """

        tau_exh: float = Field(
            default=3.0,
            gt=0.0,
            le=10.0,
            description=(
                "Mean curiosity below which the room counts as exhausted. 3 of 10: the "
                "Predict VLM gives 0-3 to views with nothing relevant in them."
            ),
        )
        tau_cov: float = Field(
            default=0.7,
            ge=0.0,
            lt=1.0,
            description=(
                "Coverage above which the surroundings count as seen. 0.7 leaves room for "
                "corners the panorama never sees, so the skill still fires in real rooms."
            ),
        )
        explored_min: float = Field(
            default=0.8,
            gt=0.0,
            le=1.0,
            description="Explored fraction of a heading's rays from which it counts as explored.",
        )
        gamma_explored: float = Field(
            default=0.5,
            gt=0.0,
            le=1.0,
            description="Multiplier of explored headings without a frontier (halves them).",
        )
        gamma_frontier: float = Field(
            default=1.5,
            ge=1.0,
            le=10.0,
            description="Multiplier of headings whose rays reach a frontier or doorway.",
        )

    params: Params

    def propose(self, context: StepContext) -> SoftScaling | None:
        """Return the exhaustion gammas, or ``None`` when the room is not exhausted."""
        s = context.surroundings
        p = self.params
        if s is None or not (s.mean_curiosity < p.tau_exh and s.coverage > p.tau_cov):
            return None
        explored = (np.asarray(s.explored) >= p.explored_min) & ~np.asarray(s.frontier)
        gamma = np.ones(s.k)
        gamma[explored] = p.gamma_explored
        gamma[np.asarray(s.frontier)] = p.gamma_frontier
        if np.all(gamma == 1.0):
            return None  # firing with an all-ones gamma would only clutter the trace
        return SoftScaling(gamma)


@hookimpl
def skillnav_register_skills(register: Callable[[type[Skill]], None]) -> None:
    """Register :class:`RoomExhaustion` (entry point ``skillnav.room_exhaustion``)."""
    register(RoomExhaustion)
