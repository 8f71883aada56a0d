"""Small hand-made RGB views for the VLM API tests (no simulator involved)."""

from __future__ import annotations

import math
from collections.abc import Callable

import cv2
import numpy as np

from skillnav_core.state import CameraIntrinsics, EpisodeSpec, Panorama, Pose, View, camera_pose
from skillnav_core.vlm.types import Candidate

WIDTH, HEIGHT = 256, 192
WALL = (226, 218, 206)  # the houses' warm off-white wall, lit
FLOOR = (160, 150, 140)

Painter = Callable[[np.ndarray], None]


def camera_to_world(bearing: float, height: float = 0.88) -> np.ndarray:
    """A level camera at the origin looking along world ``bearing`` (OpenCV axes)."""
    return camera_pose(0.0, 0.0, height, bearing)


def room_image(paint: Painter | None = None) -> np.ndarray:
    """A wall above a floor, optionally with something painted on it."""
    rgb = np.zeros((HEIGHT, WIDTH, 3), dtype=np.uint8)
    rgb[:] = WALL
    rgb[int(HEIGHT * 0.6) :] = FLOOR
    if paint is not None:
        paint(rgb)
    return rgb


def make_view(bearing: float = 0.0, paint: Painter | None = None) -> View:
    """A view of :func:`room_image` with a flat depth of 3 m."""
    k = CameraIntrinsics.from_hfov(WIDTH, HEIGHT, 79.0)
    return View(
        rgb=room_image(paint),
        depth=np.full((HEIGHT, WIDTH), 3.0, dtype=np.float32),
        camera_to_world=camera_to_world(bearing),
        intrinsics=k,
        bearing=bearing,
    )


def make_panorama(paint: dict[int, Painter] | None = None, k: int = 6) -> Panorama:
    """K views at the fixed bearings, painted in the listed directions."""
    paint = paint or {}
    return Panorama(tuple(make_view(2.0 * math.pi * i / k, paint.get(i)) for i in range(k)))


def green_blob(u: int = 128, v: int = 80, r: int = 22) -> Painter:
    """Plant foliage: a saturated green disc."""
    return lambda rgb: cv2.circle(rgb, (u, v), r, (40, 128, 46), -1)


def dark_screen(u0: int = 80, v0: int = 50, w: int = 90, h: int = 52) -> Painter:
    """A TV: a near-black filled rectangle, wider than high."""
    return lambda rgb: cv2.rectangle(rgb, (u0, v0), (u0 + w, v0 + h), (16, 16, 18), -1)


def white_bowl(u0: int = 110, v0: int = 80, w: int = 34, h: int = 60) -> Painter:
    """A toilet: a neutral white block, low in the image."""
    return lambda rgb: cv2.rectangle(rgb, (u0, v0), (u0 + w, v0 + h), (236, 236, 235), -1)


def candidates(n: int = 4) -> list[Candidate]:
    """``n`` candidates spread left to right, the middle ones reaching highest in the image."""
    out = []
    for i in range(n):
        u = round(30 + i * (WIDTH - 60) / max(n - 1, 1))
        v = 120 + 20 * abs(i - (n - 1) / 2)
        dist = 1.5 - 0.2 * abs(i - (n - 1) / 2)
        out.append(Candidate(index=i + 1, distance=dist, bearing=0.3 - 0.2 * i, pixel=(u, int(v))))
    return out


def episode(seed: int = 7, target: str = "plant") -> EpisodeSpec:
    """A minimal episode spec."""
    return EpisodeSpec(
        id=f"ep-{seed}", scene="synthetic", scene_seed=0, target=target, start=Pose(0, 0), seed=seed
    )
