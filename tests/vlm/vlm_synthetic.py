"""Hand-made views for the VLM tests: small arrays, a camera, labelled patches."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from skillnav_core.state import CameraIntrinsics, EpisodeSpec, Panorama, Pose, View, camera_pose

WIDTH, HEIGHT, HFOV = 160, 120, 79.0


@dataclass(frozen=True)
class Patch:
    """A labelled rectangle at a depth: rows ``v0:v1``, columns ``u0:u1``."""

    category: str
    v0: int
    v1: int
    u0: int
    u1: int
    depth: float = 2.0


def camera_to_world(
    bearing: float, height: float = 0.88, xy: Sequence[float] = (0.0, 0.0)
) -> np.ndarray:
    """A level camera at ``xy`` looking along world ``bearing`` (OpenCV axes)."""
    return camera_pose(xy[0], xy[1], height, bearing)


def floor_depth(k: CameraIntrinsics, eye: float = 0.88) -> np.ndarray:
    """Depth of the floor seen by each row of a level camera ``eye`` metres up (inf above)."""
    rows = np.arange(k.height, dtype=np.float64) - k.cy
    with np.errstate(divide="ignore"):
        return np.where(rows > 0, eye * k.fy / rows, np.inf)


def make_view(
    bearing: float = 0.0,
    depth: float | np.ndarray = 3.0,
    patches: Sequence[Patch] = (),
    *,
    width: int = WIDTH,
    height: int = HEIGHT,
    labels: Mapping[int, str] | None = None,
    floor: bool = True,
) -> View:
    """A view of a flat wall at ``depth`` (or a given depth image) with labelled patches."""
    k = CameraIntrinsics.from_hfov(width, height, HFOV)
    d = np.array(np.broadcast_to(depth, (height, width)), dtype=np.float32)
    if floor:  # rows under the horizon see the floor where it is nearer than the wall
        d = np.minimum(d, floor_depth(k)[:, None]).astype(np.float32)
    seg = np.full((height, width), -1, dtype=np.int32)
    names: dict[int, str] = {}
    for i, p in enumerate(patches):
        seg[p.v0 : p.v1, p.u0 : p.u1] = i + 1
        d[p.v0 : p.v1, p.u0 : p.u1] = p.depth
        names[i + 1] = p.category
    rgb = np.zeros((height, width, 3), dtype=np.uint8)
    return View(
        rgb=rgb,
        depth=d,
        camera_to_world=camera_to_world(bearing),
        intrinsics=k,
        bearing=bearing,
        segmentation=seg,
        labels=names if labels is None else labels,
    )


def make_panorama(
    per_direction: Mapping[int, Sequence[Patch]] | None = None, k: int = 6, depth: float = 3.0
) -> Panorama:
    """K views at the fixed bearings, with patches in the listed directions."""
    per_direction = per_direction or {}
    return Panorama(
        tuple(make_view(2.0 * math.pi * i / k, depth, per_direction.get(i, ())) for i in range(k))
    )


def episode(seed: int = 7, target: str = "chair") -> EpisodeSpec:
    """A minimal episode spec."""
    return EpisodeSpec(
        id=f"ep-{seed}",
        scene="synthetic",
        scene_seed=0,
        target=target,
        start=Pose(0.0, 0.0),
        seed=seed,
    )
