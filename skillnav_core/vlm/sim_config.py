"""Knobs of the simulated VLM, with their documented defaults.

Every number that shapes the simulated VLM's behaviour is a field here and is
mirrored in ``configs/vlm/sim.yaml``. The defaults were chosen as plausible
for a mid-sized open VLM *before* any skill was tuned; they are to be
calibrated against the paper's skills-off baseline (SR about 70, FP about 10,
MS about 20 on HM3D v0.2), never against the skills. ``docs/vlm.md`` explains
each one.

Fractions (``*_saturation``, ``min_fraction``) are shares of the image area;
distances are metres; rates are probabilities.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from skillnav_core.vlm.prompting import Role

__all__ = ["DEFAULT_LOOKALIKES", "DEFAULT_PRIORS", "TARGETS", "SimVLMConfig"]

#: The target categories of the benchmark.
TARGETS: tuple[str, ...] = ("chair", "bed", "plant", "toilet", "tv_monitor", "sofa")

#: target -> categories a VLM may take for it. sofa and bed go both ways.
DEFAULT_LOOKALIKES: dict[str, tuple[str, ...]] = {
    "chair": ("stool",),
    "sofa": ("bench", "ottoman", "bed"),
    "bed": ("sofa",),
    "tv_monitor": ("picture_frame", "mirror"),
    "plant": (),
    "toilet": (),
}

#: target -> {category seen: weight in [-1, 1]}: how much seeing that category
#: suggests the target is this way. Positive weights are co-occurring objects;
#: negative ones are room cues against (a kitchen is no place for a bed). The
#: ``"*"`` row applies to every target: a door leads to rooms not yet seen.
DEFAULT_PRIORS: dict[str, dict[str, float]] = {
    "*": {"door": 0.3},
    "chair": {
        "table": 1.0,
        "desk": 1.0,
        "counter": 0.4,
        "coffee_table": 0.4,
        "sofa": 0.3,
        "bookshelf": 0.3,
        "lamp": 0.2,
        "bathtub": -0.5,
        "toilet": -0.3,
    },
    "bed": {
        "nightstand": 1.0,
        "wardrobe": 0.8,
        "lamp": 0.3,
        "fridge": -0.5,
        "counter": -0.4,
        "bathtub": -0.5,
        "toilet": -0.5,
    },
    "plant": {
        "sofa": 0.3,
        "coffee_table": 0.3,
        "bookshelf": 0.3,
        "table": 0.3,
        "tv_stand": 0.2,
        "lamp": 0.2,
        "desk": 0.2,
    },
    "toilet": {
        "sink": 1.0,
        "bathtub": 1.0,
        "bed": -0.5,
        "sofa": -0.5,
        "fridge": -0.5,
        "counter": -0.3,
    },
    "tv_monitor": {
        "tv_stand": 1.0,
        "sofa": 0.7,
        "coffee_table": 0.6,
        "desk": 0.5,
        "bathtub": -0.5,
        "toilet": -0.5,
    },
    "sofa": {
        "coffee_table": 1.0,
        "tv_stand": 0.7,
        "tv_monitor": 0.5,
        "lamp": 0.3,
        "bookshelf": 0.2,
        "bathtub": -0.5,
        "toilet": -0.5,
    },
}


def _rate(default: float) -> Any:
    """A probability field."""
    return Field(default=default, ge=0.0, le=1.0)


def _positive(default: float) -> Any:
    """A strictly positive, finite field."""
    return Field(default=default, gt=0.0, allow_inf_nan=False)


def _non_negative(default: float) -> Any:
    """A non-negative, finite field."""
    return Field(default=default, ge=0.0, allow_inf_nan=False)


class SimVLMConfig(BaseModel):
    """Configuration of :class:`~skillnav_core.vlm.simulated.SimulatedVLM` (``vlm=sim``)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    backend: Literal["sim"] = "sim"
    seed: int = Field(
        default=0, ge=0, description="mixed into every draw, besides the episode seed"
    )

    # -- perception shared by the roles ---------------------------------------
    detect_range: float = Field(
        default=5.0, gt=0.0, description="objects farther than this are unseen"
    )
    min_fraction: float = Field(default=1e-4, ge=0.0, le=1.0, description="smallest visible object")

    # -- Predict ----------------------------------------------------------------
    predict_base: float = Field(default=2.0, ge=0.0, le=10.0)
    predict_target_weight: float = _non_negative(7.0)
    predict_target_saturation: float = _positive(0.01)
    predict_context_weight: float = _non_negative(3.0)
    predict_context_saturation: float = _positive(0.02)
    predict_open_weight: float = _non_negative(1.5)
    predict_open_saturation: float = _positive(4.0)
    predict_noise_sigma: float = _non_negative(1.0)
    predict_confusion: float = _rate(0.35)

    # -- Plan -----------------------------------------------------------------
    plan_recall: float = _rate(0.9)
    plan_saturation: float = _positive(0.01)
    plan_confusion: float = _rate(0.3)
    plan_false_alarm: float = _rate(0.02)

    # -- Goal -----------------------------------------------------------------
    goal_recall: float = _rate(0.85)
    goal_saturation: float = _positive(0.005)
    goal_confusion: float = _rate(0.3)
    goal_pixel_sigma: float = _non_negative(4.0)

    # -- Act ------------------------------------------------------------------
    act_error: float = _rate(0.1)
    act_stop_distance: float = _non_negative(0.8)

    # -- experience hints -------------------------------------------------------
    hint_factor: float = _rate(0.3)
    hint_roles: tuple[Role, ...] = ("predict", "plan")

    # -- tables -----------------------------------------------------------------
    lookalikes: dict[str, tuple[str, ...]] = Field(default_factory=lambda: dict(DEFAULT_LOOKALIKES))
    priors: dict[str, dict[str, float]] = Field(
        default_factory=lambda: {k: dict(v) for k, v in DEFAULT_PRIORS.items()}
    )

    @model_validator(mode="after")
    def _check_tables(self) -> SimVLMConfig:
        for target, row in self.priors.items():
            for category, weight in row.items():
                if not -1.0 <= weight <= 1.0:
                    raise ValueError(f"priors.{target}.{category} = {weight} is outside [-1, 1]")
        for target, alikes in self.lookalikes.items():
            if target in alikes:
                raise ValueError(f"lookalikes.{target} lists the target itself")
        return self
