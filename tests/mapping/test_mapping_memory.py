"""Memory stays small: the grid follows the agent instead of pre-allocating a house."""

from __future__ import annotations

import numpy as np

from skillnav_core.mapping.mapper import Mapper
from skillnav_core.mapping.synthetic import box_room, render_panorama
from skillnav_core.state import Pose


def test_grid_bytes_bounded_for_a_ten_metre_walk() -> None:
    corridor = box_room(-1.0, -1.0, 11.0, 1.0)
    mapper = Mapper()
    for x in np.arange(0.0, 10.01, 0.5):
        pose = Pose(float(x), 0.0)
        out = mapper.step(pose, render_panorama(corridor, pose, width=96, height=72), [5.0] * 6)
    assert mapper.nbytes < 2 * 1024 * 1024  # WMNav's 1 cm map is 143 MiB
    rows, cols = mapper.occupancy.grid.shape
    assert cols * 0.05 <= 24.0 and rows * 0.05 <= 16.0
    # Values written at the start of the walk are still there.
    assert mapper.value_map.value_at(np.array([0.5, 0.0])) == np.float64(5.0)
    assert out.surroundings.visited[3] > 0.0
