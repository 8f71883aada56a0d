"""Checks that a layout is a usable house (layout only: no pybullet needed).

:func:`check_layout` returns the list of problems (empty when valid). The
generator retries on a non-empty list, and tests run it over many seeds.
"""

from __future__ import annotations

import cv2
import numpy as np

from skillnav_core.sim.categories import ALL_CATEGORIES, ROOM_TYPES, TARGET_CATEGORIES
from skillnav_core.sim.geodesic import AGENT_RADIUS, D_SUCC, success_region
from skillnav_core.sim.grid import GridSpec, blocked_mask, clearance, wall_mask
from skillnav_core.sim.layout import Layout

__all__ = ["MIN_TARGET_CATEGORIES", "check_layout"]

# A house must offer a few different goals, or episodes would all ask for the same thing.
MIN_TARGET_CATEGORIES = 3


def check_layout(
    layout: Layout, resolution: float = 0.05, agent_radius: float = AGENT_RADIUS
) -> list[str]:
    """Problems with ``layout``: room count and area, doorways, connectivity, reachable targets."""
    issues: list[str] = []
    if not 3 <= len(layout.rooms) <= 8:
        issues.append(f"{len(layout.rooms)} rooms, expected 3 to 8")
    if not 40.0 - 1e-6 <= layout.area <= 150.0 + 1e-6:
        issues.append(f"floor area {layout.area:.1f} m^2, expected 40 to 150")
    for room in layout.rooms:
        if room.type not in ROOM_TYPES:
            issues.append(f"room {room.index} has unknown type {room.type!r}")
    for door in layout.doors:
        if not 0.9 - 1e-6 <= door.width <= 1.1 + 1e-6:
            issues.append(f"door {door.room_a}-{door.room_b} is {door.width:.2f} m wide")
    for index, obj in enumerate(layout.objects):
        if obj.category not in ALL_CATEGORIES:
            issues.append(f"object {obj.instance_id} has unknown category {obj.category!r}")
        if obj.instance_id != index:
            issues.append(f"object {obj.instance_id} is stored at another index")
    if issues:
        return issues

    spec = GridSpec.for_layout(layout, resolution)
    navigable = clearance(blocked_mask(layout, spec), resolution) >= agent_radius
    count, labels = cv2.connectedComponents(navigable.astype(np.uint8), connectivity=8)
    if count < 2:
        return ["no navigable space"]
    main = int(np.bincount(labels[labels > 0]).argmax())
    reachable = labels == main
    gx, gy = spec.centers()
    for room in layout.rooms:
        inside = (gx > room.x0) & (gx < room.x1) & (gy > room.y0) & (gy < room.y1)
        if not (reachable & inside).any():
            issues.append(f"room {room.index} ({room.type}) is not reachable")
    walls = wall_mask(layout, spec)
    targets = set()
    for obj in layout.objects:
        if obj.category in TARGET_CATEGORIES:
            region = success_region(obj, spec, walls, navigable, D_SUCC)
            if not (region & reachable).any():
                issues.append(f"{obj.category} {obj.instance_id} has no reachable success cell")
            targets.add(obj.category)
    if len(targets) < MIN_TARGET_CATEGORIES:
        issues.append(f"only {len(targets)} target categories present: {sorted(targets)}")
    return issues
