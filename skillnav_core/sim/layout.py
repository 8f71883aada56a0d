"""The scene layout: a plain, generator-independent description of a house.

A generator (see :mod:`skillnav_core.sim.generators`) turns an integer seed
into a :class:`Layout`; :class:`~skillnav_core.sim.world.World` builds
pybullet bodies from it and :class:`~skillnav_core.sim.geodesic.GroundTruth`
rasterises it. Anything that returns a ``Layout`` can therefore act as a
scene generator.

Every :class:`SceneObject` is one pybullet body and one segmentation instance;
its :class:`Part` primitives are given in world coordinates. Floats are
rounded to millimetres when parts are created, so the canonical JSON (and its
hash) depends on nothing but the seed.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "AGENT_BODY_Z",
    "Door",
    "Layout",
    "Part",
    "Room",
    "SceneObject",
    "Shape",
    "layout_hash",
]

Shape = Literal["box", "cylinder", "sphere"]

# Height band of the agent's collision cylinder: parts overlapping it block the body.
AGENT_BODY_Z: tuple[float, float] = (0.02, 1.5)


def _r(value: float) -> float:
    # Millimetre rounding; "+ 0.0" turns -0.0 into 0.0 so the JSON is canonical.
    return round(float(value), 3) + 0.0


@dataclass(frozen=True, slots=True)
class Part:
    """One primitive of an object, in world coordinates.

    ``size`` is the full extent ``(sx, sy, sz)`` in the part's own frame,
    which is rotated by ``yaw`` about ``z``. Cylinders and spheres use
    ``sx`` as the diameter (``sy`` is ignored; ``sz`` is a sphere's diameter
    too).
    """

    shape: Shape
    center: tuple[float, float, float]
    size: tuple[float, float, float]
    color: tuple[float, float, float]
    yaw: float = 0.0

    @staticmethod
    def make(
        shape: Shape,
        center: tuple[float, float, float],
        size: tuple[float, float, float],
        color: tuple[float, float, float],
        yaw: float = 0.0,
    ) -> Part:
        """Build a part with every float rounded canonically."""
        return Part(
            shape,
            (_r(center[0]), _r(center[1]), _r(center[2])),
            (_r(size[0]), _r(size[1]), _r(size[2])),
            (_r(color[0]), _r(color[1]), _r(color[2])),
            _r(math.remainder(yaw, 2.0 * math.pi)),
        )

    @property
    def z_range(self) -> tuple[float, float]:
        """Bottom and top height of the part."""
        return self.center[2] - self.size[2] / 2.0, self.center[2] + self.size[2] / 2.0

    def corners_xy(self) -> NDArray[np.float64]:
        """The four floor-plane corners ``(4, 2)`` of a box part's footprint."""
        hx, hy = self.size[0] / 2.0, self.size[1] / 2.0
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        local = np.array([[hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
        rot = np.array([[c, -s], [s, c]])
        return np.asarray(local @ rot.T + np.array(self.center[:2]), dtype=np.float64)

    def bounds_xy(self) -> tuple[float, float, float, float]:
        """Axis-aligned footprint bounds ``(x0, y0, x1, y1)``."""
        if self.shape == "box":
            pts = self.corners_xy()
            return (
                float(pts[:, 0].min()),
                float(pts[:, 1].min()),
                float(pts[:, 0].max()),
                float(pts[:, 1].max()),
            )
        r = self.size[0] / 2.0
        x, y = self.center[0], self.center[1]
        return x - r, y - r, x + r, y + r

    def to_dict(self) -> dict[str, Any]:
        """Canonical JSON form."""
        return {
            "shape": self.shape,
            "center": list(self.center),
            "size": list(self.size),
            "color": list(self.color),
            "yaw": self.yaw,
        }


@dataclass(frozen=True, slots=True)
class SceneObject:
    """One body of the scene: an object instance or a structural element."""

    instance_id: int
    category: str
    room: int
    parts: tuple[Part, ...]

    @property
    def bounds_xy(self) -> tuple[float, float, float, float]:
        """Axis-aligned footprint bounds of all parts."""
        b = np.array([p.bounds_xy() for p in self.parts])
        return (
            float(b[:, 0].min()),
            float(b[:, 1].min()),
            float(b[:, 2].max()),
            float(b[:, 3].max()),
        )

    @property
    def center(self) -> tuple[float, float, float]:
        """Centre of the 3D axis-aligned bounds."""
        x0, y0, x1, y1 = self.bounds_xy
        z0 = min(p.z_range[0] for p in self.parts)
        z1 = max(p.z_range[1] for p in self.parts)
        return (x0 + x1) / 2.0, (y0 + y1) / 2.0, (z0 + z1) / 2.0

    def to_dict(self) -> dict[str, Any]:
        """Canonical JSON form."""
        return {
            "instance_id": self.instance_id,
            "category": self.category,
            "room": self.room,
            "parts": [p.to_dict() for p in self.parts],
        }


@dataclass(frozen=True, slots=True)
class Room:
    """An axis-aligned rectangular room (wall centre lines) and its floor colour."""

    index: int
    type: str
    x0: float
    y0: float
    x1: float
    y1: float
    floor_color: tuple[float, float, float]

    @property
    def area(self) -> float:
        """Area inside the wall centre lines, m^2."""
        return (self.x1 - self.x0) * (self.y1 - self.y0)

    @property
    def center(self) -> tuple[float, float]:
        """Centre of the rectangle."""
        return (self.x0 + self.x1) / 2.0, (self.y0 + self.y1) / 2.0

    def contains(self, x: float, y: float) -> bool:
        """Whether a floor point lies inside the room rectangle."""
        return self.x0 <= x <= self.x1 and self.y0 <= y <= self.y1

    def to_dict(self) -> dict[str, Any]:
        """Canonical JSON form."""
        return {
            "index": self.index,
            "type": self.type,
            "rect": [_r(self.x0), _r(self.y0), _r(self.x1), _r(self.y1)],
            "floor_color": [_r(c) for c in self.floor_color],
        }


@dataclass(frozen=True, slots=True)
class Door:
    """A doorway (an opening in a wall) between two rooms.

    ``axis`` is the direction the opening spans: ``"x"`` for a gap in a wall
    that runs along ``x`` (the line ``y = const``), ``"y"`` for a wall along ``y``.
    """

    room_a: int
    room_b: int
    x: float
    y: float
    axis: Literal["x", "y"]
    width: float

    def to_dict(self) -> dict[str, Any]:
        """Canonical JSON form."""
        return {
            "rooms": [self.room_a, self.room_b],
            "center": [_r(self.x), _r(self.y)],
            "axis": self.axis,
            "width": _r(self.width),
        }


@dataclass(frozen=True)
class Layout:
    """A whole scene: rooms, doorways and bodies.

    ``attempt`` records which deterministic try produced the house (``-1``
    for the always-valid fallback construction).
    """

    generator: str
    seed: int
    rooms: tuple[Room, ...]
    doors: tuple[Door, ...]
    objects: tuple[SceneObject, ...]
    wall_height: float = 2.5
    wall_thickness: float = 0.1
    attempt: int = 0
    meta: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """Bounds ``(x0, y0, x1, y1)`` of the rooms' union."""
        return (
            min(r.x0 for r in self.rooms),
            min(r.y0 for r in self.rooms),
            max(r.x1 for r in self.rooms),
            max(r.y1 for r in self.rooms),
        )

    @property
    def area(self) -> float:
        """Floor area, m^2."""
        return sum(r.area for r in self.rooms)

    def instances(self, category: str) -> list[SceneObject]:
        """All objects of one category."""
        return [o for o in self.objects if o.category == category]

    @property
    def categories(self) -> tuple[str, ...]:
        """Sorted categories of the objects present (structure included)."""
        return tuple(sorted({o.category for o in self.objects}))

    def room_at(self, x: float, y: float) -> Room | None:
        """The room containing a floor point, if any."""
        for room in self.rooms:
            if room.contains(x, y):
                return room
        return None

    def to_dict(self) -> dict[str, Any]:
        """Canonical JSON form (what :func:`layout_hash` hashes)."""
        return {
            "generator": self.generator,
            "seed": self.seed,
            "attempt": self.attempt,
            "wall_height": _r(self.wall_height),
            "wall_thickness": _r(self.wall_thickness),
            "rooms": [r.to_dict() for r in self.rooms],
            "doors": [d.to_dict() for d in self.doors],
            "objects": [o.to_dict() for o in self.objects],
        }


def layout_hash(layout: Layout) -> str:
    """sha256 of the layout's canonical JSON (sorted keys, millimetre floats)."""
    text = json.dumps(layout.to_dict(), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
