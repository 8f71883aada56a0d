"""Bad input to the pure algebra raises ValueError naming the argument and index."""

from __future__ import annotations

import math

import pytest

from skillnav_core import ALPHA_MAX, Disk, HardOverride, LowerBoundBoost, SoftScaling, compose

GOOD = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"alpha": [1.0, math.nan, 1, 1, 1, 1]}, r"alpha\[1\] must be finite"),
        ({"alpha": [1.0, 1, math.inf, 1, 1, 1]}, r"alpha\[2\] must be finite"),
        ({"alpha": [1.0, 1, 1, -math.inf, 1, 1]}, r"alpha\[3\] must be finite"),
        ({"alpha": [1.0, 1, 1, 1, -0.5, 1]}, r"alpha\[4\] must be >= 0"),
        ({"alpha": [1.0, 1, 1, 1, 1, 10.5]}, r"alpha\[5\] must be <= 10"),
        ({"alpha": [[1.0, 2.0]]}, r"alpha must have shape \(K,\)"),
        ({"alpha": []}, r"alpha must have shape \(K,\)"),
        ({"alpha": "abc"}, r"alpha must be a numeric vector"),
        ({"gamma": [1.0, 1, 0.0, 1, 1, 1]}, r"gamma\[2\] must be > 0"),
        ({"gamma": [1.0, 1, 1, -2, 1, 1]}, r"gamma\[3\] must be > 0"),
        ({"gamma": [1.0, 1, 1, 1, 1]}, r"gamma must have shape \(6,\)"),
        ({"gamma": [1.0, 1, 1, 1, math.nan, 1]}, r"gamma\[4\] must be finite"),
        ({"floor": [0.0, 0, 0, 0, 0, ALPHA_MAX + 1]}, r"floor\[5\] must be <= 10"),
        ({"floor": [0.0, -1, 0, 0, 0, 0]}, r"floor\[1\] must be >= 0"),
        ({"override": {6: 0.0}}, r"override\[6\]: direction index out of range \[0, 6\)"),
        ({"override": {-1: 0.0}}, r"override\[-1\]: direction index out of range"),
        ({"override": {0: -1.0}}, r"override\[0\] must be finite and >= 0"),
        ({"override": {0: math.nan}}, r"override\[0\] must be finite and >= 0"),
        ({"override": {"a": 1.0}}, r"override keys must be direction indices"),
        ({"override": [1.0]}, r"override must be a mapping"),
    ],
)
def test_compose_rejects_bad_input(kwargs: dict, message: str) -> None:
    args = {"alpha": GOOD, **kwargs}
    with pytest.raises(ValueError, match=message):
        compose(args.pop("alpha"), **args)


def test_compose_rejects_bad_order_and_soft_ceiling() -> None:
    with pytest.raises(ValueError, match="order must be a permutation"):
        compose(GOOD, order=())
    with pytest.raises(ValueError, match="alpha_soft"):
        compose(GOOD, alpha_soft=11.0)


def test_interventions_validate_at_construction() -> None:
    with pytest.raises(ValueError, match=r"gamma\[0\] must be > 0"):
        SoftScaling([0.0, 1.0])
    with pytest.raises(ValueError, match=r"floor\[1\] must be <= 10"):
        LowerBoundBoost([0.0, 11.0])
    with pytest.raises(ValueError, match=r"values\[2\] must be finite and >= 0"):
        HardOverride({2: -3})
    with pytest.raises(ValueError, match="Disk.radius"):
        Disk((0.0, 0.0), 0.0)
    with pytest.raises(ValueError, match=r"disks\[0\] must be a Disk"):
        LowerBoundBoost([0.0], disks=[(0.0, 0.0)])  # type: ignore[list-item]


def test_interventions_are_immutable() -> None:
    s = SoftScaling([1.0, 2.0])
    with pytest.raises(ValueError):
        s.gamma[0] = 5.0
    with pytest.raises(AttributeError):
        s.gamma = None  # type: ignore[misc]
    o = HardOverride({1: 0.0})
    with pytest.raises(TypeError):
        o.values[1] = 3.0  # type: ignore[index]


def test_compose_does_not_mutate_or_clip() -> None:
    import numpy as np

    alpha = np.array(GOOD)
    out = compose(alpha, gamma=np.full(6, 2.0))
    assert alpha.tolist() == GOOD
    assert out.tolist() == [2.0, 4.0, 6.0, 7.0, 7.0, 7.0]
