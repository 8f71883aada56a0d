"""Bootstrap confidence intervals of per-episode means (SR, SPL) and of paired differences.

Percentile bootstrap with a seeded :class:`numpy.random.Generator`, so a
report is the same every time it is made from the same folders. When two
configurations ran the same episodes, their difference is bootstrapped
*paired* (episodes resampled together), which removes the between-episode
variance that an unpaired comparison would carry.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "DEFAULT_RESAMPLES",
    "Interval",
    "bootstrap_mean",
    "episode_values",
    "paired_difference",
]

DEFAULT_RESAMPLES = 2000
_CHUNK_CELLS = 4_000_000  # resample indices drawn per chunk, to bound memory on big runs


@dataclass(frozen=True)
class Interval:
    """A point estimate with a bootstrap interval, over ``n`` episodes (nan when ``n == 0``)."""

    estimate: float
    low: float
    high: float
    n: int
    level: float = 0.95

    def format(self, digits: int = 1, signed: bool = False) -> str:
        """``'42.0 [35.1, 48.9]'`` (``'n/a'`` without episodes)."""
        if self.n == 0 or math.isnan(self.estimate):
            return "n/a"
        sign = "+" if signed else ""
        return (
            f"{self.estimate:{sign}.{digits}f} "
            f"[{self.low:{sign}.{digits}f}, {self.high:{sign}.{digits}f}]"
        )

    @property
    def excludes_zero(self) -> bool:
        """Whether the whole interval lies on one side of zero (for differences)."""
        return self.n > 0 and (self.low > 0 or self.high < 0)


def bootstrap_mean(
    values: Sequence[float] | np.ndarray,
    *,
    resamples: int = DEFAULT_RESAMPLES,
    seed: int = 0,
    level: float = 0.95,
) -> Interval:
    """Mean of ``values`` and its percentile-bootstrap interval."""
    x = np.asarray(values, dtype=np.float64)
    n = int(x.size)
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, 0, level)
    estimate = float(x.mean())
    if n == 1 or resamples < 1:
        return Interval(estimate, estimate, estimate, n, level)
    rng = np.random.default_rng(seed)
    means = np.empty(resamples, dtype=np.float64)
    rows = max(1, _CHUNK_CELLS // n)
    for start in range(0, resamples, rows):
        stop = min(resamples, start + rows)
        idx = rng.integers(0, n, size=(stop - start, n))
        means[start:stop] = x[idx].mean(axis=1)
    alpha = (1.0 - level) / 2.0
    low, high = np.quantile(means, [alpha, 1.0 - alpha])
    # Float round-off can put a constant sample's quantiles a hair off its mean.
    return Interval(estimate, min(float(low), estimate), max(float(high), estimate), n, level)


def paired_difference(
    baseline: Mapping[str, float],
    other: Mapping[str, float],
    *,
    resamples: int = DEFAULT_RESAMPLES,
    seed: int = 0,
    level: float = 0.95,
) -> Interval:
    """Mean of ``other - baseline`` over the episode ids both have, bootstrapped paired."""
    shared = sorted(set(baseline) & set(other))
    diffs = [float(other[k]) - float(baseline[k]) for k in shared]
    return bootstrap_mean(diffs, resamples=resamples, seed=seed, level=level)


def episode_values(lines: Iterable[Mapping[str, Any]], metric: str) -> dict[str, float]:
    """Per-episode values in percent, by id: ``'sr'`` (100 * success) or ``'spl'`` (100 * SPL).

    These are the per-episode terms whose mean is ``summary.json``'s ``sr``
    and ``spl``; crashed episodes count as 0.
    """
    if metric == "sr":
        return {str(e["id"]): 100.0 * float(e.get("outcome") == "success") for e in lines}
    if metric == "spl":
        return {str(e["id"]): 100.0 * float(e.get("spl") or 0.0) for e in lines}
    raise ValueError(f"unknown metric {metric!r}; expected 'sr' or 'spl'")
