"""Rasterising a layout onto a floor grid (5 cm cells by default).

Row ``i`` of a grid runs along ``y`` and column ``j`` along ``x``; cell
``(i, j)`` has its centre at ``origin + ((j + 0.5) * res, (i + 0.5) * res)``.
Rasterisation is slightly conservative (a cell touched by an edge counts as
covered), so the navigable grid never claims space the body cannot use.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from skillnav_core.sim.layout import AGENT_BODY_Z, Layout, Part, SceneObject

__all__ = [
    "GridSpec",
    "blocked_mask",
    "clearance",
    "footprint_mask",
    "navigable_mask",
    "rasterize_parts",
    "wall_mask",
]

_SHIFT = 4  # fractional bits for cv2 drawing: 1/16 of a cell
_NONBLOCKING = frozenset({"floor", "door"})


@dataclass(frozen=True)
class GridSpec:
    """Placement of a floor grid in the world."""

    x0: float
    y0: float
    res: float
    rows: int
    cols: int

    @classmethod
    def for_layout(cls, layout: Layout, res: float = 0.05, margin: float = 0.3) -> GridSpec:
        """A grid covering the house plus a margin."""
        bx0, by0, bx1, by1 = layout.bounds
        x0, y0 = bx0 - margin, by0 - margin
        cols = math.ceil((bx1 + margin - x0) / res)
        rows = math.ceil((by1 + margin - y0) / res)
        return cls(x0, y0, res, rows, cols)

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        return self.rows, self.cols

    def to_cell(self, x: float, y: float) -> tuple[int, int]:
        """The cell containing a point (may lie outside the grid)."""
        return math.floor((y - self.y0) / self.res), math.floor((x - self.x0) / self.res)

    def inside(self, i: int, j: int) -> bool:
        """Whether a cell index lies on the grid."""
        return 0 <= i < self.rows and 0 <= j < self.cols

    def cell_center(self, i: int, j: int) -> tuple[float, float]:
        """World centre of cell ``(i, j)``."""
        return self.x0 + (j + 0.5) * self.res, self.y0 + (i + 0.5) * self.res

    def centers(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World ``x`` and ``y`` of every cell centre, each ``(rows, cols)``."""
        xs = self.x0 + (np.arange(self.cols) + 0.5) * self.res
        ys = self.y0 + (np.arange(self.rows) + 0.5) * self.res
        gx, gy = np.meshgrid(xs, ys)
        return gx, gy

    def _pix(self, x: float, y: float) -> tuple[int, int]:
        scale = 1 << _SHIFT
        return (
            round(((x - self.x0) / self.res - 0.5) * scale),
            round(((y - self.y0) / self.res - 0.5) * scale),
        )


def rasterize_parts(
    spec: GridSpec, parts: Iterable[Part], out: NDArray[np.uint8] | None = None
) -> NDArray[np.uint8]:
    """Mark (value 1) the cells under the floor-plane footprint of each part."""
    img = np.zeros(spec.shape, np.uint8) if out is None else out
    for part in parts:
        if part.shape == "box":
            pts = np.array([spec._pix(float(x), float(y)) for x, y in part.corners_xy()], np.int32)
            cv2.fillPoly(img, [pts], 1, lineType=cv2.LINE_8, shift=_SHIFT)
        else:
            center = spec._pix(part.center[0], part.center[1])
            radius = round(part.size[0] / 2.0 / spec.res * (1 << _SHIFT))
            cv2.circle(img, center, radius, 1, -1, lineType=cv2.LINE_8, shift=_SHIFT)
    return img


def _interior(layout: Layout, spec: GridSpec) -> NDArray[np.bool_]:
    gx, gy = spec.centers()
    inside = np.zeros(spec.shape, bool)
    for room in layout.rooms:
        inside |= (gx >= room.x0) & (gx <= room.x1) & (gy >= room.y0) & (gy <= room.y1)
    return inside


def blocked_mask(
    layout: Layout, spec: GridSpec, objects: Iterable[SceneObject] | None = None
) -> NDArray[np.bool_]:
    """Cells the body cannot occupy: outside the house, or under a part in its height band."""
    z0, z1 = AGENT_BODY_Z
    parts = [
        part
        for obj in (layout.objects if objects is None else objects)
        if obj.category not in _NONBLOCKING
        for part in obj.parts
        if part.z_range[0] < z1 and part.z_range[1] > z0
    ]
    return ~_interior(layout, spec) | rasterize_parts(spec, parts).astype(bool)


def wall_mask(layout: Layout, spec: GridSpec) -> NDArray[np.bool_]:
    """Cells outside the house or under a wall (what success distances go around)."""
    walls = [p for o in layout.objects if o.category == "wall" for p in o.parts]
    return ~_interior(layout, spec) | rasterize_parts(spec, walls).astype(bool)


def footprint_mask(obj: SceneObject, spec: GridSpec) -> NDArray[np.bool_]:
    """Cells under any part of one object, whatever its height."""
    return rasterize_parts(spec, obj.parts).astype(bool)


def clearance(blocked: NDArray[np.bool_], res: float) -> NDArray[np.float32]:
    """Distance (m) from each free cell's centre to the nearest blocked cell's edge."""
    free = (~blocked).astype(np.uint8)
    dist = cv2.distanceTransform(free, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    # distanceTransform measures centre to centre; the blocked cell's edge is half a cell nearer.
    return np.maximum(dist - 0.5, 0.0).astype(np.float32) * np.float32(res) * (free > 0)


def navigable_mask(blocked: NDArray[np.bool_], res: float, radius: float) -> NDArray[np.bool_]:
    """Cells where a disk of ``radius`` fits: footprints inflated by the agent radius."""
    return np.asarray(clearance(blocked, res) >= radius, dtype=bool)
