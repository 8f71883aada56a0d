"""The composed run configuration, validated once by pydantic at the entry point.

Hydra composes ``configs/eval.yaml`` and its groups; :func:`validate_run_config`
turns the plain dict into a :class:`RunConfig` or raises a
:class:`~skillnav_core.errors.ConfigError` whose message gives the dotted path
of every bad key. The ``benchmark`` and ``vlm`` sections are validated by the
models that own them (the simulator's benchmark model, the backend's config).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

import pydantic

from skillnav_core.agent import AgentConfig
from skillnav_core.errors import ConfigError
from skillnav_core.skill import format_validation_error

__all__ = ["EvalConfig", "RunConfig", "validate_run_config"]


class EvalConfig(pydantic.BaseModel):
    """How the evaluation runs (``eval.*``); none of it changes results."""

    model_config = pydantic.ConfigDict(extra="forbid", frozen=True)

    resume: bool = False
    executor: Literal["serial", "process", "ray"] = "serial"
    workers: int = pydantic.Field(1, ge=1)
    ray_address: str | None = None
    concurrency: int = pydantic.Field(1, ge=1, le=64)
    shard: int = pydantic.Field(0, ge=0)
    num_shards: int = pydantic.Field(1, ge=1)
    progress: bool = True
    viz: Literal["none", "failures", "all"] = "failures"
    step_logs: bool = True

    @pydantic.model_validator(mode="after")
    def _shard_in_range(self) -> EvalConfig:
        if self.shard >= self.num_shards:
            raise ValueError(f"shard must be < num_shards ({self.num_shards}), got {self.shard}")
        return self


class RunConfig(pydantic.BaseModel):
    """Everything one ``skillnav eval`` run needs."""

    model_config = pydantic.ConfigDict(extra="forbid", frozen=True)

    benchmark: dict[str, Any]
    vlm: dict[str, Any]
    world: dict[str, Any] = {}
    agent: AgentConfig = AgentConfig()
    eval: EvalConfig = EvalConfig()
    skills: str | list[str] = "all"
    skill_params: dict[str, dict[str, Any]] = {}
    experiment: Any = None

    @pydantic.field_validator("skills")
    @classmethod
    def _skills_form(cls, value: str | list[str]) -> str | list[str]:
        if isinstance(value, str) and value not in ("all", "none"):
            return [v.strip() for v in value.split(",") if v.strip()]
        return value


def validate_run_config(raw: Mapping[str, Any]) -> RunConfig:
    """Validate a composed config; errors name the dotted path of each bad key."""
    data = {k: v for k, v in raw.items() if k != "hydra"}
    try:
        return RunConfig.model_validate(data)
    except pydantic.ValidationError as exc:
        raise ConfigError(format_validation_error(exc, "")) from None
