"""The composer: the pure operator algebra of the Refinement Layer on R^K.

For scores ``alpha`` in ``[0, alpha_max]^K``:

* Soft:     ``S(a)_k = min(gamma_k * a_k, max(a_k, alpha_soft))``
* Boost:    ``B(a)_k = max(a_k, floor_k)``
* Override: ``O(a)_k = c_k`` for ``k`` in the override set, else ``a_k``

The canonical order of application is Soft, then Boost, then Override
(the paper's ``O . B . S``). Under it three laws hold for all inputs:

* P1 floor preservation: ``floor_k > 0`` and ``k`` not overridden imply
  ``result_k >= floor_k``;
* P2 override dominance: ``k`` overridden implies ``result_k = c_k``;
* P3 scaling neutrality: ``gamma_k = 1``, ``floor_k = 0`` and ``k`` not
  overridden imply ``result_k = alpha_k``.

The soft clamp deliberately differs from the paper's literal
``min(gamma*a, alpha_soft)``: that formula lowers a score already above the
ceiling even when ``gamma = 1``, which breaks P3. Ours never lowers a score
with ``gamma >= 1`` and still stops amplification at the ceiling.

Merging several interventions of the same tier is also defined here, so that
it is independent of registration order: gammas multiply in sorted order,
floors take the maximum, and overrides on one direction take the smallest
value (a block beats a force).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from skillnav_core.tiers import ALPHA_MAX, ALPHA_SOFT, Tier, _validate_override, as_vector

__all__ = [
    "CANONICAL_ORDER",
    "apply_boost",
    "apply_override",
    "apply_soft",
    "compose",
    "merge_floors",
    "merge_gammas",
    "merge_overrides",
]

CANONICAL_ORDER: tuple[Tier, Tier, Tier] = (Tier.SOFT, Tier.BOOST, Tier.OVERRIDE)


def apply_soft(
    alpha: NDArray[np.float64], gamma: NDArray[np.float64], alpha_soft: float
) -> NDArray[np.float64]:
    """Soft scaling with the neutral clamp ``min(gamma*a, max(a, alpha_soft))``."""
    return np.minimum(gamma * alpha, np.maximum(alpha, alpha_soft))


def apply_boost(alpha: NDArray[np.float64], floor: NDArray[np.float64]) -> NDArray[np.float64]:
    """Lower-bound boost ``max(a, floor)``."""
    return np.maximum(alpha, floor)


def apply_override(
    alpha: NDArray[np.float64], override: Mapping[int, float]
) -> NDArray[np.float64]:
    """Hard override: replace ``a_k`` by ``c_k`` for every ``k`` in ``override``."""
    out = alpha.copy()
    for k, c in override.items():
        out[k] = c
    return out


def compose(
    alpha: ArrayLike,
    *,
    gamma: ArrayLike | None = None,
    floor: ArrayLike | None = None,
    override: Mapping[int, float] | None = None,
    alpha_soft: float = ALPHA_SOFT,
    alpha_max: float = ALPHA_MAX,
    order: Sequence[Tier] = CANONICAL_ORDER,
) -> NDArray[np.float64]:
    """Apply merged soft, boost and override interventions to ``alpha``.

    ``alpha``, ``gamma`` and ``floor`` have shape ``(K,)``; ``override`` maps
    direction indices to replacement values. Missing interventions are
    neutral. ``order`` is the order of *application* and exists so tests can
    show that the non-canonical orders break the laws; the runtime always
    uses :data:`CANONICAL_ORDER`.

    Raises ``ValueError`` naming the argument and index for NaN, infinities,
    negative or out-of-range values, wrong shapes and bad override indices.
    Nothing is silently clipped.
    """
    if not (0.0 < alpha_soft <= alpha_max):
        raise ValueError(f"alpha_soft must be in (0, alpha_max={alpha_max}], got {alpha_soft}")
    a = as_vector("alpha", alpha, low=0.0, high=alpha_max)
    k = a.shape[0]
    g = np.ones(k) if gamma is None else as_vector("gamma", gamma, k=k, low=0.0, strict_low=True)
    f = np.zeros(k) if floor is None else as_vector("floor", floor, k=k, low=0.0, high=alpha_max)
    o = _validate_override("override", {} if override is None else override, k=k)
    order = tuple(order)
    if sorted(order) != sorted(CANONICAL_ORDER):
        raise ValueError(f"order must be a permutation of {[t.name for t in CANONICAL_ORDER]}")
    out = a.copy()
    for tier in order:
        if tier is Tier.SOFT:
            out = apply_soft(out, g, alpha_soft)
        elif tier is Tier.BOOST:
            out = apply_boost(out, f)
        else:
            out = apply_override(out, o)
    return out


def merge_gammas(gammas: Iterable[tuple[str, ArrayLike]], k: int) -> NDArray[np.float64]:
    """Multiply the gammas of several soft skills, in sorted skill-name order.

    The sort makes float rounding independent of registration order.
    """
    out = np.ones(k, dtype=np.float64)
    for _, gamma in sorted(gammas, key=lambda item: item[0]):
        out = out * np.asarray(gamma, dtype=np.float64)
    return out


def merge_floors(floors: Iterable[ArrayLike], k: int) -> NDArray[np.float64]:
    """Element-wise maximum of several floors (order-independent)."""
    out = np.zeros(k, dtype=np.float64)
    for floor in floors:
        out = np.maximum(out, np.asarray(floor, dtype=np.float64))
    return out


def merge_overrides(overrides: Iterable[Mapping[int, float]]) -> dict[int, float]:
    """Union of override maps; on a shared direction the smallest value wins.

    A block (0) therefore beats a force (``c_esc``), so a loop block cancels
    an escape toward the same direction.
    """
    out: dict[int, float] = {}
    for override in overrides:
        for key, value in override.items():
            out[key] = min(value, out.get(key, value))
    return dict(sorted(out.items()))
