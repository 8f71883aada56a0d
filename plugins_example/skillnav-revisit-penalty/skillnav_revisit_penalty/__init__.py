"""Revisit penalty: a third-party SkillNav skill (Tier.SOFT).

**Failure it fixes.** The agent walks back over ground it has already stood
on, spending steps on paths that cannot show it anything new.

**When it fires.** At every step where some heading's rays run through cells
the agent's body has already occupied (``surroundings.visited[k] > 0``), it
proposes ``SoftScaling(gamma)`` with

    ``gamma_k = max(min_gamma, 1 - strength * visited_k)``

so a heading is damped in proportion to how much of it is a revisit, never
below ``min_gamma``. Headings over fresh ground keep ``gamma_k = 1``. It
returns ``None`` without surroundings or when no heading is damped.

Being a *soft* skill it only reorders: it cannot lower a boosted direction
below its floor nor touch an overridden one (the composer applies Soft, then
Boost, then Override).

The package is also the template for writing a skill of your own; see its
README.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from pydantic import Field
from skillnav_core import Skill, SkillParams, SoftScaling, StepContext, Tier, hookimpl

__all__ = ["RevisitPenalty", "skillnav_register_skills"]
__version__ = "0.1.0"


class RevisitPenalty(Skill):
    """Damp the headings whose rays run over places the agent already stood on."""

    name = "revisit_penalty"
    tier = Tier.SOFT

    class Params(SkillParams):
        """How hard revisits are damped."""

        strength: float = Field(
            default=0.8,
            ge=0.0,
            le=1.0,
            description="Damping per unit of visited fraction; 0 switches the skill off.",
        )
        min_gamma: float = Field(
            default=0.3,
            gt=0.0,
            le=1.0,
            description="Smallest multiplier, so a fully revisited heading is damped, not erased.",
        )

    params: Params

    def propose(self, context: StepContext) -> SoftScaling | None:
        """Return the revisit gammas, or ``None`` when nothing is damped."""
        if context.surroundings is None:
            return None
        visited = np.asarray(context.surroundings.visited, dtype=np.float64)
        gamma = np.maximum(self.params.min_gamma, 1.0 - self.params.strength * visited)
        if np.all(gamma == 1.0):
            return None
        return SoftScaling(gamma)


@hookimpl
def skillnav_register_skills(register: Callable[[type[Skill]], None]) -> None:
    """Register :class:`RevisitPenalty` with SkillNav."""
    register(RevisitPenalty)
