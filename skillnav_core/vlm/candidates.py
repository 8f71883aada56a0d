"""Navigable polar motion candidates of one view, and their numbered-arrow drawing.

The Action VLM does not invent motions: it picks one of a few numbered
arrows drawn on the chosen view. Each arrow is a polar primitive (distance,
world bearing) whose distance comes from the free space that the view's own
depth shows along that bearing, so every candidate is navigable as far as the
agent can tell. The recipe follows WMNav/VLMnav in spirit:

1. fan ``n_angles`` rays across the view's horizontal field of view (an odd
   count keeps one ray straight ahead);
2. back-project the depth to world points and keep the *obstacles*: points
   higher than ``step_height`` above the floor (up to ``body_height``) or
   lower than ``step_height`` below it (a drop, placed where its ray crossed
   the floor plane);
3. the free distance of a ray is the along-ray distance to the nearest
   obstacle inside a corridor as wide as the agent; a ray that meets none is
   free as far as its corridor was observed;
4. the candidate distance is ``scale`` times that free distance, capped at
   ``max_distance``; candidates of ``min_distance`` or less are dropped;
5. keep a subset whose bearings are at least ``min_spacing`` apart, longer
   candidates first (ties: closer to the view centre first);
6. number the survivors 1, 2, ... from left to right, as they are drawn.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import cv2
import numpy as np
from numpy.typing import NDArray

from skillnav_core.state import View, wrap_angle
from skillnav_core.vlm.types import MAX_CANDIDATE_DISTANCE, Candidate

__all__ = ["candidates_from_view", "draw_candidates"]


def candidates_from_view(
    view: View,
    *,
    n_angles: int = 61,
    max_distance: float = MAX_CANDIDATE_DISTANCE,
    min_distance: float = 0.75,
    scale: float = 0.66,
    min_spacing: float = 0.22,
    fov_fraction: float = 0.9,
    clearance: float = 0.18,
    floor_z: float = 0.0,
    step_height: float = 0.15,
    body_height: float = 1.5,
    stride: int = 4,
) -> list[Candidate]:
    """Navigable polar candidates of ``view``, numbered from 1, left to right.

    :param n_angles: rays fanned across ``fov_fraction`` of the horizontal FOV
        (the edges are left out because a corridor there is only half seen).
    :param max_distance: cap on a candidate's distance, metres (at most 1.7).
    :param min_distance: candidates this short or shorter are dropped.
    :param scale: fraction of the free distance a candidate travels, so the
        agent stops short of what it saw.
    :param min_spacing: minimum bearing difference between kept candidates, rad.
    :param clearance: half-width of the corridor checked along each ray (the
        agent's radius), metres.
    :param floor_z: world height of the floor.
    :param step_height: points within this height of the floor are walkable.
    :param body_height: points higher than this do not block the agent.
    :param stride: depth is sampled every ``stride`` pixels, for speed.
    """
    if not 0 < max_distance <= MAX_CANDIDATE_DISTANCE:
        raise ValueError(
            f"max_distance must be in (0, {MAX_CANDIDATE_DISTANCE}], got {max_distance}"
        )
    if n_angles < 1 or stride < 1:
        raise ValueError(f"n_angles and stride must be >= 1, got {n_angles} and {stride}")

    half = 0.5 * fov_fraction * view.intrinsics.hfov
    # Left of the image is counter-clockwise of the optical axis: larger bearing.
    offsets = np.linspace(half, -half, n_angles) if n_angles > 1 else np.zeros(1)
    bearings = view.bearing + offsets
    free = _free_distances(view, bearings, clearance, floor_z, step_height, body_height, stride)
    distances = np.minimum(scale * free, max_distance)

    order = sorted(
        (i for i in range(n_angles) if distances[i] > min_distance),
        key=lambda i: (-round(float(distances[i]), 6), abs(float(offsets[i])), i),
    )
    kept: list[int] = []
    for i in order:
        if all(abs(offsets[i] - offsets[j]) >= min_spacing for j in kept):
            kept.append(i)
    kept.sort()  # offsets decrease with i, so this is left to right in the image

    return [
        Candidate(
            index=n + 1,
            distance=float(distances[i]),
            bearing=wrap_angle(float(bearings[i])),
            pixel=_floor_pixel(view, float(bearings[i]), float(distances[i]), floor_z),
        )
        for n, i in enumerate(kept)
    ]


def _free_distances(
    view: View,
    bearings: NDArray[np.float64],
    clearance: float,
    floor_z: float,
    step_height: float,
    body_height: float,
    stride: int,
) -> NDArray[np.float64]:
    """Free along-ray distance, metres, for each world bearing, from the view's depth."""
    points, hit = view.points(stride)
    origin = view.position
    rel = points[:, :2] - origin[:2]
    height = points[:, 2] - floor_z
    # A point below the floor means the floor is missing where the ray crossed its
    # plane; the drop starts there, not at the far point the depth reports.
    below = hit & (height < -step_height)
    eye = origin[2] - floor_z
    if eye > 0:
        rel[below] *= (eye / (eye - height[below]))[:, None]
    # A pixel with nothing in range is a free ray: it can extend a corridor but never block.
    obstacle = below | hit & (height > step_height) & (height < body_height)

    cos_b, sin_b = np.cos(bearings), np.sin(bearings)
    along = rel[:, :1] * cos_b + rel[:, 1:2] * sin_b  # (N, A)
    across = np.abs(-rel[:, :1] * sin_b + rel[:, 1:2] * cos_b)
    in_corridor = (along > 0.0) & (across < clearance)

    blocked = np.where(in_corridor & obstacle[:, None], along, np.inf).min(axis=0)
    seen = np.where(in_corridor, along, 0.0).max(axis=0)
    free: NDArray[np.float64] = np.where(np.isfinite(blocked), blocked, seen)
    return free


def _floor_pixel(view: View, bearing: float, distance: float, floor_z: float) -> tuple[int, int]:
    """Pixel where the floor point ``distance`` metres along ``bearing`` appears, clipped."""
    k = view.intrinsics
    origin = view.position
    world = np.array(
        [
            origin[0] + distance * math.cos(bearing),
            origin[1] + distance * math.sin(bearing),
            floor_z,
            1.0,
        ]
    )
    cam = np.linalg.inv(view.camera_to_world) @ world
    z = max(float(cam[2]), 1e-3)  # a point behind the camera is pushed to the image edge
    u = k.fx * float(cam[0]) / z + k.cx
    v = k.fy * float(cam[1]) / z + k.cy
    return (int(np.clip(round(u), 0, k.width - 1)), int(np.clip(round(v), 0, k.height - 1)))


def draw_candidates(view: View, candidates: Sequence[Candidate]) -> NDArray[np.uint8]:
    """A copy of ``view.rgb`` with each candidate drawn as a numbered arrow.

    Arrows start at the bottom centre of the image (the agent's feet) and end
    at the candidate's pixel, where a white disc carries its number. Sizes
    scale with the image height so the numbers stay legible to a VLM.
    """
    image = np.ascontiguousarray(view.rgb.copy())
    h, w = image.shape[:2]
    unit = max(h / 480.0, 0.25)
    thickness = max(1, round(2 * unit))
    radius = max(6, round(14 * unit))
    font_scale = 0.6 * unit
    start = (w // 2, h - 1)
    for c in candidates:
        end = (int(c.pixel[0]), int(c.pixel[1]))
        cv2.arrowedLine(image, start, end, (220, 30, 30), thickness, cv2.LINE_AA, tipLength=0.08)
        cv2.circle(image, end, radius, (255, 255, 255), -1, cv2.LINE_AA)
        cv2.circle(image, end, radius, (220, 30, 30), thickness, cv2.LINE_AA)
        text = str(c.index)
        (tw, th), _ = cv2.getTextSize(text, cv2.FONT_HERSHEY_SIMPLEX, font_scale, thickness)
        org = (end[0] - tw // 2, end[1] + th // 2)
        cv2.putText(
            image,
            text,
            org,
            cv2.FONT_HERSHEY_SIMPLEX,
            font_scale,
            (0, 0, 0),
            thickness,
            cv2.LINE_AA,
        )
    return image
