"""Shared synthetic scenes for the mapping tests.

The room is 4 m x 5 m (inner faces at x = -2, 2 and y = -2, 3), with a 1 m
door in the east wall centred at y = 0.5. Nothing lies outside, so rays
through the door see no hit.
"""

from __future__ import annotations

import pytest

from skillnav_core.mapping.synthetic import Box, Scene, box_room, render_panorama
from skillnav_core.state import Panorama, Pose

BOX = Box((0.8, -1.2, 0.0), (1.2, -0.8, 0.6))


@pytest.fixture(scope="session")
def box() -> Box:
    """The furniture box of :func:`furnished_room`."""
    return BOX


@pytest.fixture(scope="session")
def room() -> Scene:
    """The room with the east door and no furniture."""
    return box_room(-2.0, -2.0, 2.0, 3.0, doors=[("east", 0.5, 1.0)])


@pytest.fixture(scope="session")
def closed_room() -> Scene:
    """The same room without a door."""
    return box_room(-2.0, -2.0, 2.0, 3.0)


@pytest.fixture(scope="session")
def furnished_room() -> Scene:
    """The room with the door and one 0.4 m x 0.4 m x 0.6 m box."""
    return box_room(-2.0, -2.0, 2.0, 3.0, doors=[("east", 0.5, 1.0)], obstacles=[BOX])


@pytest.fixture(scope="session")
def center_pose() -> Pose:
    """The agent at the origin, facing +x."""
    return Pose(0.0, 0.0, 0.0)


@pytest.fixture(scope="session")
def room_pano(room: Scene, center_pose: Pose) -> Panorama:
    """The panorama of :func:`room` from the origin."""
    return render_panorama(room, center_pose)


@pytest.fixture(scope="session")
def furnished_pano(furnished_room: Scene, center_pose: Pose) -> Panorama:
    """The panorama of :func:`furnished_room` from the origin."""
    return render_panorama(furnished_room, center_pose)
