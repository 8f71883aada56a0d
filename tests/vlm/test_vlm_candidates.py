"""Navigable polar candidates from a hand-made depth view."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from vlm_synthetic import Patch, make_view

from skillnav_core.state import wrap_angle
from skillnav_core.vlm import MAX_CANDIDATE_DISTANCE, candidates_from_view, draw_candidates


def _offset(view_bearing: float, bearing: float) -> float:
    return wrap_angle(bearing - view_bearing)


def test_wall_at_two_metres_gives_two_thirds_of_free_distance() -> None:
    view = make_view(bearing=0.4, depth=2.0)
    cands = candidates_from_view(view)
    assert cands, "a wall at 2 m leaves room for candidates"
    for c in cands:
        # A flat wall at z = 2 m is 2/cos(offset) away along an off-axis ray; the
        # corridor's edge meets it a little sooner.
        free = 2.0 / math.cos(_offset(0.4, c.bearing))
        assert 0.66 * free * 0.9 <= c.distance <= min(0.66 * free, 1.7) + 1e-9
    straight = min(cands, key=lambda c: abs(_offset(0.4, c.bearing)))
    assert straight.distance == pytest.approx(0.66 * 2.0, abs=0.05)


def test_open_view_is_capped_and_near_wall_is_dropped() -> None:
    far = candidates_from_view(make_view(depth=8.0))
    assert far and all(c.distance == pytest.approx(MAX_CANDIDATE_DISTANCE) for c in far)
    # 0.66 * 1.0 m = 0.66 m <= 0.75 m: every candidate is dropped.
    assert candidates_from_view(make_view(depth=1.0)) == []


def test_candidates_are_spaced_numbered_left_to_right_and_in_fov() -> None:
    view = make_view(bearing=1.0, depth=6.0)
    cands = candidates_from_view(view, min_spacing=0.22)
    offsets = [_offset(1.0, c.bearing) for c in cands]
    assert [c.index for c in cands] == list(range(1, len(cands) + 1))
    assert offsets == sorted(offsets, reverse=True)  # left of the image = larger bearing
    assert all(a - b >= 0.22 - 1e-9 for a, b in itertools.pairwise(offsets))
    half = view.intrinsics.hfov / 2
    assert all(abs(o) <= half for o in offsets)
    us = [c.pixel[0] for c in cands]
    assert us == sorted(us)
    assert all(0 <= c.pixel[1] < view.intrinsics.height for c in cands)


def test_obstacle_blocks_only_its_side() -> None:
    # A box close on the left half of the image, open space elsewhere.
    view = make_view(depth=6.0, patches=[Patch("box", 0, 120, 0, 60, depth=0.9)])
    cands = candidates_from_view(view)
    assert cands
    assert all(_offset(0.0, c.bearing) < 0.2 for c in cands)  # nothing aims into the box


def test_drop_below_floor_counts_as_obstacle() -> None:
    # No floor under the horizon: every ray there sees 9 m, far below the floor plane.
    hole = np.full((120, 160), 6.0, dtype=np.float32)
    hole[61:, :] = 9.0
    solid = candidates_from_view(make_view(depth=6.0))
    assert all(c.distance == pytest.approx(1.7) for c in solid)
    # The lowest sampled rows cross the floor plane about 1.5 m out (a little farther
    # off-axis): the drop starts there, so no candidate gets near the 1.7 m cap.
    holed = candidates_from_view(make_view(depth=hole, floor=False))
    assert holed and all(c.distance < 0.66 * 1.8 for c in holed)


def test_rejects_a_cap_above_the_primitive_limit() -> None:
    with pytest.raises(ValueError, match="max_distance"):
        candidates_from_view(make_view(), max_distance=2.0)


def test_draw_candidates_marks_the_image_without_touching_the_view() -> None:
    view = make_view(depth=6.0)
    cands = candidates_from_view(view)
    image = draw_candidates(view, cands)
    assert image.shape == view.rgb.shape and image.dtype == np.uint8
    assert image.any() and not view.rgb.any()
