"""The per-direction surroundings handed to the skills."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skillnav_core.mapping.grid import world_to_cell
from skillnav_core.mapping.mapper import Mapper
from skillnav_core.mapping.occupancy import OccupancyMap
from skillnav_core.mapping.rays import ray_mask
from skillnav_core.mapping.scan import scan_panorama
from skillnav_core.mapping.surroundings import surroundings
from skillnav_core.mapping.synthetic import render_panorama
from skillnav_core.state import Pose, Surroundings


def test_free_distance_stops_at_walls(closed_room, center_pose) -> None:
    out = Mapper().step(center_pose, render_panorama(closed_room, center_pose), [5.0] * 6)
    free = out.surroundings.free_distance
    assert free[0] == pytest.approx(2.0, abs=0.05)  # east wall at x = 2
    assert free[3] == pytest.approx(2.0, abs=0.05)  # west wall at x = -2
    # North wall at y = 3 along 60 degrees, less the body's half-width at 30 degrees off.
    assert free[1] == pytest.approx(
        3.0 / math.sin(math.pi / 3) - 0.18 * math.tan(math.pi / 6), abs=0.05
    )


def test_free_distance_stops_at_the_obstacle(furnished_pano, center_pose) -> None:
    out = Mapper().step(center_pose, furnished_pano, [5.0] * 6)
    # Direction 5 (300 degrees) passes the box's north-west corner at about 1.1-1.3 m.
    assert out.surroundings.free_distance[5] < 1.4
    assert out.surroundings.free_distance[4] > 2.0


def test_free_distance_through_the_door_is_the_range_cap(room, room_pano) -> None:
    pose = Pose(0.0, 0.5)
    out = Mapper().step(pose, render_panorama(room, pose), [5.0] * 6)
    assert out.surroundings.free_distance[0] == pytest.approx(5.0)


def test_frontier_directions_point_to_the_opening(room_pano, center_pose) -> None:
    s = Mapper().step(center_pose, room_pano, [5.0] * 6).surroundings
    assert s.frontier[0]
    assert not s.frontier[2:5].any()


def test_closed_room_has_no_frontier_direction(closed_room, center_pose) -> None:
    s = Mapper().step(center_pose, render_panorama(closed_room, center_pose), [5.0] * 6)
    assert not s.surroundings.frontier.any()


def test_explored_counts_only_earlier_steps(room_pano, center_pose) -> None:
    mapper = Mapper()
    first = mapper.step(center_pose, room_pano, [5.0] * 6).surroundings
    assert np.allclose(first.explored, 0.0)
    second = mapper.step(center_pose, room_pano, [5.0] * 6).surroundings
    assert np.all(second.explored > 0.97)


def test_explored_does_not_depend_on_call_order(room, room_pano, center_pose) -> None:
    here = Pose(1.0, 1.5)
    pano = render_panorama(room, here)
    occ_a, occ_b = OccupancyMap(), OccupancyMap()
    for occ in (occ_a, occ_b):
        occ.integrate(center_pose, room_pano)
    before = surroundings(here, pano, [5.0] * 6, occ_a)
    occ_b.integrate(here, pano)
    after = surroundings(here, pano, [5.0] * 6, occ_b)
    assert np.allclose(before.explored, after.explored)
    assert before.explored.min() < 0.95  # the door's direction reveals new cells


def test_visited_fraction_points_back_along_the_path(room) -> None:
    mapper = Mapper()
    for x in np.arange(-1.5, 1.01, 0.25):
        pose = Pose(float(x), 0.0)
        s = mapper.step(pose, render_panorama(room, pose, width=128, height=96), [5.0] * 6)
    visited = s.surroundings.visited
    assert visited[3] > 0.05  # behind: the path just walked
    assert visited[0] == pytest.approx(0.0)
    assert visited[1] == pytest.approx(0.0, abs=0.02)


def test_coverage_grows_as_more_is_observed(furnished_room) -> None:
    mapper = Mapper()
    start = Pose(-1.0, -1.0)
    first = mapper.step(start, render_panorama(furnished_room, start), [5.0] * 6)
    # From the far side of the box the agent sees the shadow the box cast.
    other = Pose(1.6, -1.6)
    mapper.step(other, render_panorama(furnished_room, other), [5.0] * 6)
    again = mapper.step(start, render_panorama(furnished_room, start), [5.0] * 6)
    assert again.surroundings.coverage > first.surroundings.coverage
    assert 0.0 < first.surroundings.coverage < 1.0


def test_mean_curiosity_skips_blocked_directions(closed_room) -> None:
    pose = Pose(1.85, 0.0)  # 0.15 m from the east wall
    pano = render_panorama(closed_room, pose)
    occ = OccupancyMap()
    occ.integrate(pose, pano)
    scores = np.array([10.0, 4.0, 4.0, 4.0, 4.0, 4.0])
    s = surroundings(pose, pano, scores, occ)
    assert s.free_distance[0] < 0.3
    assert s.mean_curiosity == pytest.approx(4.0)


def test_surroundings_is_a_state_surroundings(room_pano, center_pose) -> None:
    s = Mapper().step(center_pose, room_pano, [5.0] * 6).surroundings
    assert isinstance(s, Surroundings)
    assert s.k == 6
    assert np.all((s.explored >= 0) & (s.explored <= 1))
    assert np.all((s.visited >= 0) & (s.visited <= 1))


def test_ray_mask_covers_its_heading_only(closed_room) -> None:
    pose = Pose(0.0, 1.5)  # 1.5 m from the north wall
    scan = scan_panorama(render_panorama(closed_room, pose), pose)
    window, mask = ray_mask(scan, 1, ray_length=3.0)

    def covered(distance: float, bearing: float) -> bool:
        x = pose.x + distance * math.cos(bearing)
        y = pose.y + distance * math.sin(bearing)
        row, col = world_to_cell([x, y])
        return bool(mask[row - window.row0, col - window.col0])

    b = math.pi / 3
    assert covered(1.0, b)
    assert covered(1.0, b + 0.4) and covered(1.0, b - 0.4)
    assert not covered(1.0, 0.0)  # direction 0's axis
    assert not covered(1.0, b + 0.6)  # past the sector's edge at 90 degrees
    assert not covered(2.5, b)  # beyond the north wall, 1.73 m away along 60 degrees
    with pytest.raises(ValueError, match="direction 6"):
        ray_mask(scan, 6)
