"""The occupancy map: obstacles, free space, visited cells and frontiers from own depth."""

from __future__ import annotations

import numpy as np

from skillnav_core.mapping.grid import Window
from skillnav_core.mapping.occupancy import OccupancyMap
from skillnav_core.mapping.synthetic import render_panorama
from skillnav_core.state import Pose


def _integrated(pano, pose) -> OccupancyMap:
    occ = OccupancyMap()
    occ.integrate(pose, pano)
    return occ


def test_obstacle_cells_are_marked_at_the_box(furnished_pano, center_pose, box) -> None:
    occ = _integrated(furnished_pano, center_pose)
    # The box faces the agent with its west (x = 0.8) and north (y = -0.8) sides.
    around_box = Window.around([1.0, -1.0], 0.3)
    assert occ.obstacle(around_box).sum() >= 10
    xs, ys = around_box.centers()
    inside = (xs >= box.lo[0] - 0.05) & (xs <= box.hi[0] + 0.05)
    inside = inside & (ys >= box.lo[1] - 0.05) & (ys <= box.hi[1] + 0.05)
    marked = occ.obstacle(around_box)
    assert np.all(inside[marked]), "an obstacle cell was marked off the box"


def test_open_floor_is_free_and_not_obstacle(furnished_pano, center_pose) -> None:
    occ = _integrated(furnished_pano, center_pose)
    window = Window.around([0.0, 0.0], 1.9)
    near = window.disk([0.0, 0.0], 0.7)
    assert occ.free(window)[near].all()
    assert not occ.obstacle(window)[near].any()


def test_walls_are_obstacles_and_behind_walls_is_unknown(closed_room, center_pose) -> None:
    occ = _integrated(render_panorama(closed_room, center_pose), center_pose)
    wall = Window.around([-2.025, 0.0], 0.3)  # the west wall's face around y = 0
    assert occ.obstacle(wall).any(axis=1).sum() >= 8
    behind = Window.around([-3.0, 0.0], 0.5)
    assert not occ.explored(behind).any()


def test_shadow_behind_the_box_stays_unknown(furnished_pano, center_pose) -> None:
    occ = _integrated(furnished_pano, center_pose)
    behind = Window.around([1.35, -1.5], 0.1)  # past the box, seen from the origin
    assert not occ.explored(behind).any()


def test_mark_visited_covers_the_body_disk(room_pano, center_pose) -> None:
    occ = _integrated(room_pano, center_pose)
    occ.mark_visited(Pose(0.5, 0.5), radius=0.18)
    window = Window.around([0.5, 0.5], 0.5)
    visited = occ.visited(window)
    expected = np.pi * 0.18**2 / 0.05**2
    assert abs(int(visited.sum()) - expected) < 0.25 * expected
    assert visited[window.disk([0.5, 0.5], 0.1)].all()
    assert not visited[~window.disk([0.5, 0.5], 0.25)].any()


def test_frontier_lies_through_the_door(room_pano, center_pose) -> None:
    occ = _integrated(room_pano, center_pose)
    fronts = occ.frontiers()
    assert fronts, "the open door must make a frontier"
    x, y = fronts[0].centroid
    assert x > 2.0 and -1.0 < y < 2.0


def test_closed_room_has_no_frontier(closed_room, center_pose) -> None:
    occ = _integrated(render_panorama(closed_room, center_pose), center_pose)
    assert occ.frontiers() == []


def test_local_frontier_query_matches_the_global_one(room_pano, center_pose) -> None:
    occ = _integrated(room_pano, center_pose)
    assert occ.frontiers(center_pose.xy, 2.0) == []
    assert len(occ.frontiers(center_pose.xy, 6.0)) >= 1
