"""Shared scenes for the simulator tests: a hand-built room and generated houses."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from skillnav_core.sim import GroundTruth, Layout, World, generate_house
from skillnav_core.sim.houses import wall_parts
from skillnav_core.sim.layout import Door, Part, Room, SceneObject
from skillnav_core.sim.objects import build
from skillnav_core.sim.rng import Rng


def box_room() -> Layout:
    """A 4 x 4 m room (walls on x, y in {0, 4}) with a low box and a chair.

    The box occupies x in [2.8, 3.2], y in [0.8, 1.2] and is 0.3 m high: low
    clutter. The chair stands at (1.0, 3.0).
    """
    room = Room(0, "living_room", 0.0, 0.0, 4.0, 4.0, (0.6, 0.45, 0.3))
    walls = SceneObject(0, "wall", -1, tuple(wall_parts([room], [], (0.9, 0.9, 0.85))))
    floor = SceneObject(
        1, "floor", -1, (Part.make("box", (2.0, 2.0, -0.01), (4.0, 4.0, 0.02), room.floor_color),)
    )
    clutter = SceneObject(
        2, "box", 0, (Part.make("box", (3.0, 1.0, 0.15), (0.4, 0.4, 0.3), (0.66, 0.5, 0.32)),)
    )
    chair = build("chair", Rng("test-chair")).place(3, 0, 1.0, 3.0, 0.0)
    return Layout("test", 0, (room,), tuple[Door, ...](), (walls, floor, clutter, chair))


@pytest.fixture(scope="session")
def room_layout() -> Layout:
    """The hand-built room."""
    return box_room()


@pytest.fixture(scope="session")
def room_world(room_layout: Layout) -> Iterator[World]:
    """A world holding the hand-built room."""
    world = World(room_layout)
    yield world
    world.close()


@pytest.fixture(scope="session")
def house0() -> Layout:
    """Generated house 0."""
    return generate_house(0)


@pytest.fixture(scope="session")
def house0_gt(house0: Layout) -> GroundTruth:
    """Ground truth of house 0."""
    return GroundTruth(house0)


@pytest.fixture(scope="session")
def house0_world(house0: Layout) -> Iterator[World]:
    """A world holding house 0."""
    world = World(house0)
    yield world
    world.close()
