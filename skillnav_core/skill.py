"""The skill protocol: what every built-in and third-party skill implements.

A skill is a small class with a ``name``, a declared :class:`~skillnav_core.Tier`
and a pydantic ``Params`` model. At each step the Refinement Layer calls
:meth:`Skill.observe` on every skill, commits the staged history writes, then
calls :meth:`Skill.propose`, which returns one intervention of the skill's
tier, or ``None`` to abstain.

A skill keeps its own memory in instance attributes (reset per episode). The
one shared field it may write is the failed-direction set ``F_t``, through
``context.history.stage_failed(self.name, directions)`` during ``observe``.
"""

from __future__ import annotations

import abc
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import pydantic
from numpy.typing import NDArray

from skillnav_core.errors import ConfigError
from skillnav_core.state import EpisodeSpec, History, Observation, Pose, Surroundings
from skillnav_core.tiers import ALPHA_MAX, ALPHA_SOFT, Intervention, Tier

__all__ = ["Skill", "SkillParams", "StepContext", "format_validation_error"]


class SkillParams(pydantic.BaseModel):
    """Base of every skill's ``Params``: frozen and rejecting unknown keys."""

    model_config = pydantic.ConfigDict(extra="forbid", frozen=True)


@dataclass(frozen=True, eq=False)
class StepContext:
    """What a skill may look at during one step.

    ``scores`` are the per-direction scores entering the Refinement Layer
    (read back from the value map), read-only. ``surroundings`` holds the
    agent's map-derived facts; it is ``None`` when the caller has no map
    (e.g. pure unit tests of the composer).
    """

    step: int
    scores: NDArray[np.float64]
    observation: Observation
    history: History
    surroundings: Surroundings | None = None
    episode: EpisodeSpec | None = None
    alpha_max: float = ALPHA_MAX
    alpha_soft: float = ALPHA_SOFT

    @property
    def k(self) -> int:
        """Number of directions."""
        return int(self.scores.shape[0])

    @property
    def pose(self) -> Pose:
        """The agent's pose at this step."""
        return self.observation.pose


def format_validation_error(exc: pydantic.ValidationError, prefix: str) -> str:
    """Render a pydantic error as ``prefix.field: message`` lines."""
    lines = []
    for error in exc.errors():
        path = ".".join(str(p) for p in (prefix, *error["loc"]) if p != "")
        value = error.get("input")
        shown = "" if isinstance(value, dict) else f" (got {value!r})"
        lines.append(f"{path}: {error['msg']}{shown}")
    return "; ".join(lines)


class Skill(abc.ABC):
    """Base class of skills.

    Subclasses set the class attributes ``name`` and ``tier``, may define a
    nested ``Params(SkillParams)`` model, and implement :meth:`propose`.
    """

    name: ClassVar[str]
    tier: ClassVar[Tier]
    Params: ClassVar[type[SkillParams]] = SkillParams

    def __init__(self, params: SkillParams | Mapping[str, Any] | None = None) -> None:
        self.params = self.validate_params(params)

    @classmethod
    def validate_params(cls, params: SkillParams | Mapping[str, Any] | None) -> Any:
        """Validate raw parameters; errors carry the path ``skill_params.NAME.KEY``."""
        if isinstance(params, cls.Params):
            return params
        try:
            return cls.Params.model_validate(dict(params or {}))
        except pydantic.ValidationError as exc:
            raise ConfigError(format_validation_error(exc, f"skill_params.{cls.name}")) from None

    def reset(self, episode: EpisodeSpec | None) -> None:  # noqa: B027 - optional hook
        """Forget per-episode memory. Called before the first step of each episode."""

    def observe(self, context: StepContext) -> None:  # noqa: B027 - optional hook
        """Update the skill's memory from the new state; may stage ``F_t`` writes."""

    @abc.abstractmethod
    def propose(self, context: StepContext) -> Intervention | None:
        """Return an intervention of this skill's tier, or ``None`` to abstain."""

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r} tier={self.tier.label}>"
