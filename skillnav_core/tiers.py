"""The three intervention tiers and their immutable, validated interventions.

A skill declares one :class:`Tier` and, at each step, may return one
intervention of the matching type:

======================  =====================  ==================================
tier                    intervention           effect on a direction score
======================  =====================  ==================================
``Tier.SOFT``           :class:`SoftScaling`   multiply by ``gamma_k > 0``
``Tier.BOOST``          :class:`LowerBoundBoost`  raise to at least ``floor_k``
``Tier.OVERRIDE``       :class:`HardOverride`  replace by ``c_k >= 0``
======================  =====================  ==================================

Validation happens at construction, so an invalid intervention never reaches
the composer. Every error names the argument and the offending index.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "ALPHA_MAX",
    "ALPHA_SOFT",
    "Disk",
    "HardOverride",
    "Intervention",
    "LowerBoundBoost",
    "SoftScaling",
    "Tier",
    "as_vector",
]

#: The global maximum of a direction score (paper: alpha_max = 10).
ALPHA_MAX = 10.0
#: The soft ceiling that amplification stops at (paper: alpha_soft = 7).
ALPHA_SOFT = 7.0


class Tier(enum.IntEnum):
    """Intervention tiers, ordered by authority (``SOFT < BOOST < OVERRIDE``)."""

    SOFT = 1
    BOOST = 2
    OVERRIDE = 3

    @property
    def label(self) -> str:
        """Lower-case name used in configs, JSON and traces."""
        return self.name.lower()


def as_vector(
    name: str,
    values: ArrayLike,
    *,
    k: int | None = None,
    low: float | None = None,
    high: float | None = None,
    strict_low: bool = False,
) -> NDArray[np.float64]:
    """Convert ``values`` to a finite float ``(K,)`` vector or raise ``ValueError``.

    ``name`` is the argument name used in the message. ``low``/``high`` are
    inclusive bounds unless ``strict_low`` makes the lower bound exclusive.
    Nothing is clipped: out-of-range values are errors.
    """
    try:
        array = np.array(values, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a numeric vector: {exc}") from None
    if array.ndim != 1 or array.shape[0] == 0:
        raise ValueError(f"{name} must have shape (K,), got shape {array.shape}")
    if k is not None and array.shape[0] != k:
        raise ValueError(f"{name} must have shape ({k},), got shape {array.shape}")
    for i, value in enumerate(array):
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"{name}[{i}] must be finite, got {v}")
        if low is not None and (v <= low if strict_low else v < low):
            relation = ">" if strict_low else ">="
            raise ValueError(f"{name}[{i}] must be {relation} {low}, got {v}")
        if high is not None and v > high:
            raise ValueError(f"{name}[{i}] must be <= {high}, got {v}")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class SoftScaling:
    """Multiply direction scores by ``gamma`` (each finite and ``> 0``).

    ``gamma_k = 1`` leaves direction ``k`` alone; ``> 1`` amplifies it up to
    the soft ceiling; ``< 1`` suppresses it without ever reaching zero.
    """

    gamma: NDArray[np.float64]
    tier: Tier = field(default=Tier.SOFT, init=False)

    def __init__(self, gamma: ArrayLike) -> None:
        object.__setattr__(self, "gamma", as_vector("gamma", gamma, low=0.0, strict_low=True))
        object.__setattr__(self, "tier", Tier.SOFT)

    @property
    def k(self) -> int:
        """Number of directions."""
        return int(self.gamma.shape[0])

    def touched(self) -> tuple[int, ...]:
        """Directions this intervention changes (``gamma_k != 1``)."""
        return tuple(int(i) for i in np.flatnonzero(self.gamma != 1.0))

    def __repr__(self) -> str:
        return f"SoftScaling(gamma={self.gamma.tolist()})"


@dataclass(frozen=True, slots=True)
class Disk:
    """A map-level floor: cells within ``radius`` m of ``center`` read at least ``value``."""

    center: tuple[float, float]
    radius: float
    value: float = ALPHA_MAX

    def __post_init__(self) -> None:
        cx, cy = self.center
        if not (math.isfinite(cx) and math.isfinite(cy)):
            raise ValueError(f"Disk.center must be finite, got {self.center}")
        if not math.isfinite(self.radius) or self.radius <= 0:
            raise ValueError(f"Disk.radius must be finite and > 0, got {self.radius}")
        if not math.isfinite(self.value) or not 0.0 <= self.value <= ALPHA_MAX:
            raise ValueError(f"Disk.value must be in [0, {ALPHA_MAX}], got {self.value}")


@dataclass(frozen=True, eq=False)
class LowerBoundBoost:
    """Raise direction scores to at least ``floor`` (each in ``[0, alpha_max]``).

    ``disks`` are optional map-level floors (world metres) that the agent
    applies to its value map at read-back for as long as the skill keeps
    proposing them; the Refinement Layer also turns them into per-direction
    floors for the directions whose rays reach a disk.
    """

    floor: NDArray[np.float64]
    disks: tuple[Disk, ...] = ()
    alpha_max: float = ALPHA_MAX
    tier: Tier = field(default=Tier.BOOST, init=False)

    def __init__(
        self, floor: ArrayLike, disks: Iterable[Disk] = (), *, alpha_max: float = ALPHA_MAX
    ) -> None:
        object.__setattr__(self, "floor", as_vector("floor", floor, low=0.0, high=alpha_max))
        disks = tuple(disks)
        for i, disk in enumerate(disks):
            if not isinstance(disk, Disk):
                raise ValueError(f"disks[{i}] must be a Disk, got {type(disk).__name__}")
        object.__setattr__(self, "disks", disks)
        object.__setattr__(self, "alpha_max", float(alpha_max))
        object.__setattr__(self, "tier", Tier.BOOST)

    @property
    def k(self) -> int:
        """Number of directions."""
        return int(self.floor.shape[0])

    def touched(self) -> tuple[int, ...]:
        """Directions with a positive floor."""
        return tuple(int(i) for i in np.flatnonzero(self.floor > 0.0))

    def __repr__(self) -> str:
        return f"LowerBoundBoost(floor={self.floor.tolist()}, disks={list(self.disks)})"


@dataclass(frozen=True, eq=False)
class HardOverride:
    """Replace the scores of chosen directions: ``values[k] = c_k`` (finite, ``>= 0``).

    ``c_k = 0`` blocks a direction; ``c_k = alpha_max`` forces it.
    """

    values: Mapping[int, float]
    tier: Tier = field(default=Tier.OVERRIDE, init=False)

    def __init__(self, values: Mapping[int, float]) -> None:
        object.__setattr__(self, "values", _validate_override("values", values, k=None))
        object.__setattr__(self, "tier", Tier.OVERRIDE)

    def touched(self) -> tuple[int, ...]:
        """Overridden directions, sorted."""
        return tuple(sorted(self.values))

    def __repr__(self) -> str:
        return f"HardOverride(values={dict(self.values)})"


def _validate_override(name: str, values: Any, *, k: int | None) -> Mapping[int, float]:
    if not isinstance(values, Mapping):
        raise ValueError(f"{name} must be a mapping of direction index to value")
    out: dict[int, float] = {}
    for key, value in values.items():
        if isinstance(key, bool) or not isinstance(key, int | np.integer):
            raise ValueError(f"{name} keys must be direction indices (int), got {key!r}")
        index = int(key)
        if index < 0 or (k is not None and index >= k):
            bound = f"[0, {k})" if k is not None else ">= 0"
            raise ValueError(f"{name}[{index}]: direction index out of range {bound}")
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ValueError(f"{name}[{index}] must be a number, got {value!r}") from None
        if not math.isfinite(v) or v < 0:
            raise ValueError(f"{name}[{index}] must be finite and >= 0, got {v}")
        out[index] = v
    return MappingProxyType(dict(sorted(out.items())))


Intervention = SoftScaling | LowerBoundBoost | HardOverride

#: Which intervention type each tier must return.
INTERVENTION_FOR_TIER: dict[Tier, type[SoftScaling | LowerBoundBoost | HardOverride]] = {
    Tier.SOFT: SoftScaling,
    Tier.BOOST: LowerBoundBoost,
    Tier.OVERRIDE: HardOverride,
}
