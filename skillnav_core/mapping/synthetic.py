"""Synthetic RGB-D views by analytic ray casting, for tests of maps and skills.

A :class:`Scene` is a floor plane at ``z = 0``, an optional ceiling and a few
solid axis-aligned boxes (walls are boxes too, so a doorway is a gap between
two wall boxes). :func:`render_panorama` renders the ``K`` views at the fixed
world bearings ``2*pi*k/K`` from a :class:`~skillnav_core.state.Pose`, with
exact metric z-depth, so tests can state geometric truths ("the wall is
2.0 m ahead") and check the maps against them. Boxes with a ``label`` appear
in the views' ``segmentation`` and ``labels``.

This module knows nothing about the simulator; it only builds
:mod:`skillnav_core.state` types.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from skillnav_core.state import (
    CameraIntrinsics,
    Panorama,
    Pose,
    View,
    camera_pose,
    direction_bearings,
)

__all__ = [
    "Box",
    "Scene",
    "box_room",
    "camera_to_world",
    "render_depth",
    "render_panorama",
    "render_view",
]


@dataclass(frozen=True, slots=True)
class Box:
    """A solid axis-aligned box from corner ``lo`` to corner ``hi`` (world metres)."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    label: str | None = None

    def __post_init__(self) -> None:
        if not all(a < b for a, b in zip(self.lo, self.hi)):
            raise ValueError(f"Box corners must satisfy lo < hi on every axis, got {self}")


@dataclass(frozen=True, slots=True)
class Scene:
    """Floor at ``z = 0``, optional ceiling height, and solid boxes."""

    boxes: tuple[Box, ...] = ()
    ceiling: float | None = None


_SIDES = ("south", "north", "west", "east")


def box_room(
    xmin: float,
    ymin: float,
    xmax: float,
    ymax: float,
    *,
    height: float = 2.5,
    thickness: float = 0.1,
    doors: Iterable[tuple[str, float, float]] = (),
    obstacles: Iterable[Box] = (),
    ceiling: float | None = None,
) -> Scene:
    """A rectangular room whose walls' inner faces are at ``xmin, xmax, ymin, ymax``.

    :param doors: ``(side, center, width)`` gaps; ``side`` is ``"south"``
        (``y = ymin``), ``"north"``, ``"west"`` (``x = xmin``) or ``"east"``;
        ``center`` is the gap's coordinate along the wall.
    :param obstacles: extra boxes (furniture) inside or outside the room.
    """
    t = thickness
    spans = {
        "south": (xmin - t, xmax + t),
        "north": (xmin - t, xmax + t),
        "west": (ymin - t, ymax + t),
        "east": (ymin - t, ymax + t),
    }
    gaps: dict[str, list[tuple[float, float]]] = {s: [] for s in _SIDES}
    for side, center, width in doors:
        if side not in gaps:
            raise ValueError(f"box_room: unknown door side {side!r}; known: {list(_SIDES)}")
        gaps[side].append((center - width / 2.0, center + width / 2.0))
    boxes: list[Box] = []
    for side in _SIDES:
        start, end = spans[side]
        cuts = sorted(gaps[side])
        pieces: list[tuple[float, float]] = []
        cursor = start
        for g0, g1 in cuts:
            if g0 > cursor:
                pieces.append((cursor, g0))
            cursor = max(cursor, g1)
        if cursor < end:
            pieces.append((cursor, end))
        for a, b in pieces:
            if side == "south":
                boxes.append(Box((a, ymin - t, 0.0), (b, ymin, height)))
            elif side == "north":
                boxes.append(Box((a, ymax, 0.0), (b, ymax + t, height)))
            elif side == "west":
                boxes.append(Box((xmin - t, a, 0.0), (xmin, b, height)))
            else:
                boxes.append(Box((xmax, a, 0.0), (xmax + t, b, height)))
    boxes.extend(obstacles)
    return Scene(tuple(boxes), ceiling)


def camera_to_world(x: float, y: float, z: float, bearing: float) -> NDArray[np.float64]:
    """4x4 pose of a level OpenCV camera at ``(x, y, z)`` looking along world ``bearing``."""
    return camera_pose(x, y, z, bearing)


def render_depth(
    scene: Scene,
    cam_to_world: NDArray[np.float64],
    intrinsics: CameraIntrinsics,
    max_depth: float = 10.0,
) -> tuple[NDArray[np.float32], NDArray[np.int32]]:
    """Metric z-depth ``(H, W)`` and the index of the box hit per pixel (-1: anything else)."""
    k = intrinsics
    vs, us = np.mgrid[0 : k.height, 0 : k.width]
    # Unnormalised camera rays with z = 1: the ray parameter of a hit *is* its z-depth.
    cam = np.stack([(us - k.cx) / k.fx, (vs - k.cy) / k.fy, np.ones(us.shape)], -1).reshape(-1, 3)
    d = cam @ cam_to_world[:3, :3].T
    o = cam_to_world[:3, 3]
    which = np.full(d.shape[0], -1, dtype=np.int32)
    with np.errstate(divide="ignore", invalid="ignore"):
        down = d[:, 2] < -1e-12
        depth = np.where(down, -o[2] / d[:, 2], np.inf)
        if scene.ceiling is not None:
            up = d[:, 2] > 1e-12
            depth = np.minimum(depth, np.where(up, (scene.ceiling - o[2]) / d[:, 2], np.inf))
        # Slab test one axis at a time on contiguous 1-D arrays: much faster than (N, 3) reductions.
        inv = [1.0 / np.where(np.abs(d[:, a]) < 1e-12, 1e-12, d[:, a]) for a in range(3)]
        for i, box in enumerate(scene.boxes):
            t_near = np.full(d.shape[0], -np.inf)
            t_far = np.full(d.shape[0], np.inf)
            for a in range(3):
                t1 = (box.lo[a] - o[a]) * inv[a]
                t2 = (box.hi[a] - o[a]) * inv[a]
                np.maximum(t_near, np.minimum(t1, t2), out=t_near)
                np.minimum(t_far, np.maximum(t1, t2), out=t_far)
            closer = (t_far >= t_near) & (t_near > 0) & (t_near < depth)
            depth[closer] = t_near[closer]
            which[closer] = i
    depth = np.minimum(depth, max_depth)
    which = np.where(depth >= max_depth, -1, which)
    return (
        depth.reshape(k.height, k.width).astype(np.float32),
        which.reshape(k.height, k.width).astype(np.int32),
    )


def render_view(
    scene: Scene,
    pose: Pose,
    bearing: float,
    *,
    width: int = 256,
    height: int = 192,
    hfov_deg: float = 79.0,
    camera_height: float = 0.88,
    max_depth: float = 10.0,
) -> View:
    """One level view from ``pose`` along world ``bearing``; RGB is a depth-shaded grey."""
    intr = CameraIntrinsics.from_hfov(width, height, hfov_deg)
    c2w = camera_to_world(pose.x, pose.y, camera_height, bearing)
    depth, which = render_depth(scene, c2w, intr, max_depth)
    shade = (255.0 * (1.0 - np.clip(depth / max_depth, 0.0, 1.0))).astype(np.uint8)
    rgb = np.repeat(shade[..., None], 3, axis=-1)
    labels: dict[int, str] = {}
    seg = np.full(which.shape, -1, dtype=np.int32)
    for i, box in enumerate(scene.boxes):
        if box.label is not None and bool((which == i).any()):
            seg[which == i] = i
            labels[i] = box.label
    return View(rgb, depth, c2w, intr, float(bearing), float(max_depth), seg, labels)


def render_panorama(
    scene: Scene,
    pose: Pose,
    *,
    k: int = 6,
    width: int = 256,
    height: int = 192,
    hfov_deg: float = 79.0,
    camera_height: float = 0.88,
    max_depth: float = 10.0,
) -> Panorama:
    """The ``k`` views at the fixed world bearings ``2*pi*i/k`` from ``pose``."""
    views = tuple(
        render_view(
            scene,
            pose,
            float(b),
            width=width,
            height=height,
            hfov_deg=hfov_deg,
            camera_height=camera_height,
            max_depth=max_depth,
        )
        for b in direction_bearings(k)
    )
    return Panorama(views)
