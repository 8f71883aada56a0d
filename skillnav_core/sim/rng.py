"""A seeded random source whose stream is identical on every machine.

Only :meth:`random.Random.random` and string seeding are promised by Python
to stay reproducible across versions, so every draw here is built from
``random()`` alone (numpy's ``Generator`` streams may change between numpy
releases, which would silently change the pinned house hashes).
"""

from __future__ import annotations

import math
import random
from collections.abc import Sequence
from typing import TypeVar

__all__ = ["Rng"]

T = TypeVar("T")


class Rng:
    """Deterministic draws from a string key such as ``"houses/3/attempt0"``."""

    def __init__(self, key: str) -> None:
        self._random = random.Random(key)

    def random(self) -> float:
        """Uniform in ``[0, 1)``."""
        return self._random.random()

    def uniform(self, low: float, high: float) -> float:
        """Uniform in ``[low, high)``."""
        return low + (high - low) * self._random.random()

    def integer(self, low: int, high: int) -> int:
        """Uniform integer in ``[low, high]`` (both inclusive)."""
        return low + min(math.floor(self._random.random() * (high - low + 1)), high - low)

    def chance(self, p: float) -> bool:
        """True with probability ``p``."""
        return self._random.random() < p

    def choice(self, items: Sequence[T]) -> T:
        """One element of a non-empty sequence."""
        if not items:
            raise ValueError("Rng.choice needs a non-empty sequence")
        return items[self.integer(0, len(items) - 1)]

    def shuffled(self, items: Sequence[T]) -> list[T]:
        """A new list with the items in random order (Fisher-Yates)."""
        out = list(items)
        for i in range(len(out) - 1, 0, -1):
            j = self.integer(0, i)
            out[i], out[j] = out[j], out[i]
        return out
