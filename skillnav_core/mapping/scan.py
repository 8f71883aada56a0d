"""Depth projection: one pass over a panorama's depth that every map shares.

Each step the panorama's depth is back-projected once, on a subsampled pixel
lattice (every ``stride``-th row and column), into a :class:`PanoramaScan`:

* per view and per sampled image column, the world bearing of that column and
  its *free range*: the horizontal distance to the nearest obstacle point in
  the column, or the range cap when the column sees no obstacle;
* the world ``(x, y)`` of every obstacle point within range, pooled over views.

An *obstacle point* is a depth hit whose height above the floor lies in the
band ``[obstacle_min_z, obstacle_max_z]`` (default 0.05 m .. 1.8 m): floor
hits are below it and ceiling or high shelves above it, so neither blocks the
body. The camera sees the floor only beyond the lower edge of its vertical
field of view (about 1.4 m for an 0.88 m high camera with 63 degrees of
vertical FOV), so low clutter closer than that, or clutter hidden behind a
taller obstacle, is missed until some other view sees it.

The column bearing is taken at the principal row. For a level camera (the
project's cameras are level) every pixel of a column shares that bearing;
for a pitched camera it is a small approximation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from skillnav_core.state import Panorama, Pose, View

__all__ = ["PanoramaScan", "ScanConfig", "ViewScan", "as_scan", "scan_panorama", "scan_view"]


@dataclass(frozen=True, slots=True)
class ScanConfig:
    """How depth becomes free ranges and obstacle points.

    :param stride: pixel subsampling step (rows and columns).
    :param floor_z: world height of the floor, metres.
    :param obstacle_min_z: lowest height above the floor that blocks, metres.
    :param obstacle_max_z: highest height above the floor that blocks, metres.
    :param max_range: cap on every free range and on obstacle points, metres.
    """

    stride: int = 4
    floor_z: float = 0.0
    obstacle_min_z: float = 0.05
    obstacle_max_z: float = 1.8
    max_range: float = 5.0

    def __post_init__(self) -> None:
        if self.stride < 1:
            raise ValueError(f"ScanConfig.stride must be >= 1, got {self.stride}")
        if not self.obstacle_min_z < self.obstacle_max_z:
            raise ValueError(
                "ScanConfig.obstacle_min_z must be below obstacle_max_z, got "
                f"{self.obstacle_min_z} and {self.obstacle_max_z}"
            )
        if not (math.isfinite(self.max_range) and self.max_range > 0):
            raise ValueError(f"ScanConfig.max_range must be positive metres, got {self.max_range}")


@dataclass(frozen=True, eq=False)
class ViewScan:
    """What one view's depth says about the floor around the camera.

    ``ray_bearings``, ``ranges`` and ``blocked`` are ``(C,)``, one entry per
    sampled image column, ordered by increasing bearing offset from
    ``bearing`` (that is, right to left in the image).
    """

    bearing: float
    hfov: float
    origin: NDArray[np.float64]
    ray_bearings: NDArray[np.float64]
    ranges: NDArray[np.float64]
    blocked: NDArray[np.bool_]
    cap: float

    @property
    def offsets(self) -> NDArray[np.float64]:
        """Column bearings relative to the view's bearing, radians, increasing."""
        return np.asarray(_wrap(self.ray_bearings - self.bearing))


@dataclass(frozen=True, eq=False)
class PanoramaScan:
    """The depth of one panorama, projected once and shared by every map."""

    pose: Pose
    panorama: Panorama
    config: ScanConfig
    views: tuple[ViewScan, ...]
    obstacles: NDArray[np.float64]

    @property
    def k(self) -> int:
        """Number of directions."""
        return len(self.views)

    @property
    def cap(self) -> float:
        """The free-range cap: ``max_range``, or less when a sensor's ``max_depth`` is shorter."""
        return min(v.cap for v in self.views)


def _wrap(a: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.asarray(np.mod(a + math.pi, 2.0 * math.pi) - math.pi)


def _lattice(n: int, stride: int) -> NDArray[np.intp]:
    # Always include the last row/column so the fan spans the whole field of view.
    idx = np.arange(0, n, stride)
    if idx[-1] != n - 1:
        idx = np.append(idx, n - 1)
    return idx


def scan_view(view: View, config: ScanConfig) -> tuple[ViewScan, NDArray[np.float64]]:
    """Project one view's depth: its :class:`ViewScan` and its obstacle points ``(N, 2)``."""
    intr = view.intrinsics
    rows = _lattice(intr.height, config.stride)
    cols = _lattice(intr.width, config.stride)
    z = np.asarray(view.depth[np.ix_(rows, cols)], dtype=np.float64)
    xn = (cols - intr.cx) / intr.fx
    yn = (rows - intr.cy) / intr.fy
    rot = view.camera_to_world[:3, :3]
    t = view.camera_to_world[:3, 3]
    # World offset of each sampled point from the camera, one axis at a time (cheap broadcasting).
    dx = z * (rot[0, 0] * xn[None, :] + rot[0, 1] * yn[:, None] + rot[0, 2])
    dy = z * (rot[1, 0] * xn[None, :] + rot[1, 1] * yn[:, None] + rot[1, 2])
    dz = z * (rot[2, 0] * xn[None, :] + rot[2, 1] * yn[:, None] + rot[2, 2])
    height = t[2] + dz - config.floor_z
    hit = np.isfinite(z) & (z > 0) & (z < view.max_depth * 0.999)
    horiz = np.hypot(dx, dy)
    cap = min(config.max_range, float(view.max_depth))
    obstacle = hit & (height >= config.obstacle_min_z) & (height <= config.obstacle_max_z)
    nearest = np.where(obstacle, horiz, np.inf).min(axis=0)
    ranges = np.minimum(nearest, cap)
    blocked = nearest < cap

    ray_dx = rot[0, 0] * xn + rot[0, 2]
    ray_dy = rot[1, 0] * xn + rot[1, 2]
    bearings = np.arctan2(ray_dy, ray_dx)
    order = np.argsort(_wrap(bearings - view.bearing))
    in_range = obstacle & (horiz <= cap)
    pts = np.stack([t[0] + dx[in_range], t[1] + dy[in_range]], axis=-1)
    scan = ViewScan(
        bearing=float(view.bearing),
        hfov=float(intr.hfov),
        origin=np.array(t[:2], dtype=np.float64),
        ray_bearings=bearings[order],
        ranges=ranges[order],
        blocked=blocked[order],
        cap=cap,
    )
    return scan, pts


def scan_panorama(panorama: Panorama, pose: Pose, config: ScanConfig | None = None) -> PanoramaScan:
    """Project every view of a panorama taken at ``pose``."""
    cfg = config or ScanConfig()
    views: list[ViewScan] = []
    points: list[NDArray[np.float64]] = []
    for view in panorama.views:
        vs, pts = scan_view(view, cfg)
        views.append(vs)
        points.append(pts)
    obstacles = np.concatenate(points, axis=0) if points else np.zeros((0, 2))
    return PanoramaScan(pose, panorama, cfg, tuple(views), obstacles)


def as_scan(
    observation: Panorama | PanoramaScan, pose: Pose, config: ScanConfig | None = None
) -> PanoramaScan:
    """Return ``observation`` if it is already a scan, else project it with ``config``.

    :raises ValueError: if a scan taken at another pose is passed.
    """
    if isinstance(observation, PanoramaScan):
        if observation.pose.distance_to(pose) > 1e-6:
            raise ValueError(
                f"the scan was taken at {observation.pose}, not at {pose}; project this "
                "step's panorama with scan_panorama(panorama, pose)"
            )
        return observation
    return scan_panorama(observation, pose, config)
