"""The synthetic renderer gives exact geometry, so the other tests can trust it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skillnav_core.mapping.synthetic import Box, box_room, render_panorama, render_view
from skillnav_core.state import Pose


def test_centre_pixel_depth_is_distance_to_wall(closed_room) -> None:
    view = render_view(closed_room, Pose(0.0, 0.0), 0.0)
    h, w = view.depth.shape
    # Pixels around the optical axis see the east wall 2 m ahead.
    assert view.depth[h // 2, w // 2] == pytest.approx(2.0, abs=1e-3)


def test_depth_is_z_depth_not_ray_length(closed_room) -> None:
    view = render_view(closed_room, Pose(0.0, 0.0), 0.0)
    row = view.depth.shape[0] // 2
    # A flat wall facing the camera has constant z-depth across the row.
    assert np.allclose(view.depth[row, 10:-10], 2.0, atol=1e-3)


def test_back_projection_lands_on_the_wall(closed_room) -> None:
    view = render_view(closed_room, Pose(0.5, 0.5), math.pi / 2)
    p = view.back_project(30.0, 90.0)
    assert p[1] == pytest.approx(3.0, abs=1e-3)


def test_panorama_uses_fixed_world_bearings(room) -> None:
    pano = render_panorama(room, Pose(0.0, 0.0, yaw=1.0), k=6, width=32, height=24)
    assert np.allclose([v.bearing for v in pano.views], np.arange(6) * math.pi / 3)


def test_labelled_boxes_appear_in_segmentation() -> None:
    scene = box_room(-2, -2, 2, 2, obstacles=[Box((1.0, -0.2, 0.0), (1.4, 0.2, 1.0), "chair")])
    view = render_view(scene, Pose(0.0, 0.0), 0.0, width=64, height=48)
    assert view.segmentation is not None
    assert "chair" in view.labels.values()
    assert (view.segmentation >= 0).any()


def test_no_hit_reads_max_depth() -> None:
    scene = box_room(-2, -2, 2, 2, doors=[("east", 0.0, 1.5)])
    view = render_view(scene, Pose(0.0, 0.0), 0.0, width=64, height=48, max_depth=10.0)
    assert view.depth[10, 32] == pytest.approx(10.0)
