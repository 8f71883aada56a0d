"""Pictures of a scene for people: a top-down plan and a strip of panorama views.

Drawn with OpenCV only. :func:`render_scene` is what ``skillnav scene show``
calls; :func:`top_down` and :func:`view_strip` are the two halves.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from numpy.typing import NDArray

from skillnav_core.sim.categories import OBJECT_CATEGORIES, TARGET_CATEGORIES
from skillnav_core.sim.layout import Layout
from skillnav_core.state import Panorama, Pose

__all__ = ["CATEGORY_COLORS", "render_scene", "top_down", "view_strip"]

Image = NDArray[np.uint8]


def _palette() -> dict[str, tuple[int, int, int]]:
    """A fixed, distinct BGR colour per object category (targets get the strongest hues)."""
    strong = {
        "chair": (40, 120, 255),
        "bed": (200, 60, 160),
        "plant": (40, 170, 40),
        "toilet": (220, 160, 0),
        "tv_monitor": (30, 30, 220),
        "sofa": (0, 200, 230),
    }
    out = dict(strong)
    others = [c for c in OBJECT_CATEGORIES if c not in strong]
    for k, cat in enumerate(others):
        hue = int(180 * k / len(others))
        hsv = np.array([[[hue, 70, 150]]], np.uint8)
        b, g, r = (int(v) for v in cv2.cvtColor(hsv, cv2.COLOR_HSV2BGR)[0, 0])
        out[cat] = (b, g, r)
    return out


CATEGORY_COLORS: dict[str, tuple[int, int, int]] = _palette()


def _text(
    img: Image, text: str, org: tuple[int, int], scale: float, color: tuple[int, int, int]
) -> None:
    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, (255, 255, 255), 3, cv2.LINE_AA)
    cv2.putText(img, text, org, cv2.FONT_HERSHEY_SIMPLEX, scale, color, 1, cv2.LINE_AA)


def top_down(layout: Layout, scale: float = 60.0, start: Pose | None = None) -> Image:
    """A plan of the house: floors by room type, walls, doorways, furniture by category."""
    bx0, by0, bx1, by1 = layout.bounds
    margin = 0.6
    legend_w = 190
    w = int((bx1 - bx0 + 2 * margin) * scale)
    h = int((by1 - by0 + 2 * margin) * scale)
    img = np.full((max(h, 470), w + legend_w, 3), 245, np.uint8)

    def px(x: float, y: float) -> tuple[int, int]:
        # Image rows grow downwards, world y upwards: flip so the plan reads like a map.
        return round((x - bx0 + margin) * scale), round(h - (y - by0 + margin) * scale)

    def poly(pts: NDArray[np.float64], color: tuple[int, int, int], outline: bool = True) -> None:
        p = np.array([px(float(x), float(y)) for x, y in pts], np.int32)
        cv2.fillPoly(img, [p], color, cv2.LINE_AA)
        if outline:
            cv2.polylines(img, [p], True, (40, 40, 40), 1, cv2.LINE_AA)

    for room in layout.rooms:
        r, g, b = (int(255 * c) for c in room.floor_color)
        cv2.rectangle(img, px(room.x0, room.y1), px(room.x1, room.y0), (b, g, r), -1)
    present = []
    for obj in layout.objects:
        if obj.category in ("floor", "door"):
            continue
        color = (60, 60, 60) if obj.category == "wall" else CATEGORY_COLORS[obj.category]
        if obj.category != "wall" and obj.category not in present:
            present.append(obj.category)
        # Draw low parts first so that a TV on its cabinet or a pillow on a bed stays visible.
        for part in sorted(obj.parts, key=lambda q: q.z_range[1]):
            if part.shape == "box":
                poly(part.corners_xy(), color, obj.category != "wall")
            else:
                c = px(part.center[0], part.center[1])
                cv2.circle(img, c, max(1, int(part.size[0] / 2 * scale)), color, -1, cv2.LINE_AA)
    for door in layout.doors:
        half = door.width / 2
        end0 = px(door.x - half, door.y) if door.axis == "x" else px(door.x, door.y - half)
        end1 = px(door.x + half, door.y) if door.axis == "x" else px(door.x, door.y + half)
        cv2.line(img, end0, end1, (0, 140, 255), 3, cv2.LINE_AA)
    for room in layout.rooms:
        cx, cy = px(room.x0 + 0.15, room.y1 - 0.3)
        _text(img, room.type.replace("_", " "), (cx, cy), 0.45, (20, 20, 20))
    for tx, ty in layout.meta.get("traps", []):
        cv2.drawMarker(img, px(tx, ty), (0, 0, 200), cv2.MARKER_TILTED_CROSS, 14, 2)
    if start is not None:
        centre = px(start.x, start.y)
        for k in range(6):
            bearing = 2 * math.pi * k / 6
            tip = px(start.x + 0.6 * math.cos(bearing), start.y + 0.6 * math.sin(bearing))
            cv2.line(img, centre, tip, (0, 0, 0), 1, cv2.LINE_AA)
            _text(img, str(k), (tip[0] - 4, tip[1] + 4), 0.4, (0, 0, 0))
        cv2.circle(img, centre, int(0.18 * scale), (0, 0, 0), -1, cv2.LINE_AA)

    # Legend: targets first, then everything else present.
    x0, y = w + 12, 24
    _text(img, f"{layout.generator} seed {layout.seed}", (x0, y), 0.5, (0, 0, 0))
    y += 22
    order = [c for c in TARGET_CATEGORIES if c in present] + [
        c for c in present if c not in TARGET_CATEGORIES
    ]
    for cat in order:
        cv2.rectangle(img, (x0, y - 10), (x0 + 14, y + 2), CATEGORY_COLORS[cat], -1)
        label = cat + (" *" if cat in TARGET_CATEGORIES else "")
        _text(img, label, (x0 + 20, y + 1), 0.42, (0, 0, 0))
        y += 17
    cv2.line(img, (x0, y), (x0 + 14, y), (0, 140, 255), 3)
    _text(img, "doorway", (x0 + 20, y + 4), 0.42, (0, 0, 0))
    y += 17
    cv2.drawMarker(img, (x0 + 7, y), (0, 0, 200), cv2.MARKER_TILTED_CROSS, 10, 2)
    _text(img, "narrow gap", (x0 + 20, y + 4), 0.42, (0, 0, 0))
    y += 17
    _text(img, "* = target category", (x0, y + 6), 0.38, (60, 60, 60))
    return img


def view_strip(panorama: Panorama, height: int = 180) -> Image:
    """The panorama's views side by side, labelled with direction and bearing."""
    tiles = []
    for k, view in enumerate(panorama.views):
        rgb = np.asarray(view.rgb)
        scale = height / rgb.shape[0]
        size = (int(rgb.shape[1] * scale), height)
        bgr = np.ascontiguousarray(rgb[:, :, ::-1])
        tile = np.asarray(cv2.resize(bgr, size, interpolation=cv2.INTER_AREA), np.uint8)
        _text(tile, f"{k}: {math.degrees(view.bearing):.0f} deg", (6, 18), 0.5, (0, 0, 0))
        tiles.append(tile)
        tiles.append(np.full((height, 3, 3), 255, np.uint8))
    return np.concatenate(tiles[:-1], axis=1)


def render_scene(
    seed: int,
    out_path: str | Path,
    generator: str = "houses",
    generators: Mapping[str, Callable[[int], Layout]] | None = None,
    start: Pose | None = None,
    **world_kwargs: Any,
) -> Path:
    """Write a PNG: the top-down plan above the six views from a start pose.

    Without ``start`` the pose is the most open navigable spot of the largest
    room. Returns the path written.
    """
    from skillnav_core.sim.generators import get_generator
    from skillnav_core.sim.geodesic import GroundTruth
    from skillnav_core.sim.world import World

    layout = get_generator(generator, generators)(int(seed))
    if start is None:
        gt = GroundTruth(layout)
        room = max(layout.rooms, key=lambda r: r.area)
        gx, gy = gt.spec.centers()
        inside = (gx > room.x0) & (gx < room.x1) & (gy > room.y0) & (gy < room.y1)
        score = np.where(inside & gt.navigable, gt.clearance, -1.0)
        i, j = np.unravel_index(int(np.argmax(score)), score.shape)
        x, y = gt.spec.cell_center(int(i), int(j))
        start = Pose(x, y, 0.0)
    with World(layout, **world_kwargs) as world:
        pano = world.panorama(start)
    plan = top_down(layout, start=start)
    strip = view_strip(pano)
    width = max(plan.shape[1], strip.shape[1])

    def pad(img: Image) -> Image:
        out = np.full((img.shape[0], width, 3), 255, np.uint8)
        out[:, : img.shape[1]] = img
        return out

    if strip.shape[1] > width:
        size = (width, int(strip.shape[0] * width / strip.shape[1]))
        strip = np.asarray(cv2.resize(strip, size, interpolation=cv2.INTER_AREA), np.uint8)
    picture = np.concatenate([pad(plan), np.full((6, width, 3), 255, np.uint8), pad(strip)], axis=0)
    path = Path(out_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), picture):
        raise OSError(f"could not write the scene picture to {path}")
    return path
