"""What the simulated VLM can perceive in one view, from that view's buffers only.

These helpers read a :class:`~skillnav_core.state.View`'s depth, segmentation
and labels (and its camera, to turn a pixel into a bearing). They never look
anywhere else: no scene, no episode ground truth. Every figure is relative to
the view itself (pixel fractions, metric depth), which is what an image
model could plausibly judge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from skillnav_core.state import View

__all__ = [
    "Sighting",
    "object_pixel",
    "open_space",
    "pixel_bearing",
    "pixel_distance",
    "sightings",
]


@dataclass(frozen=True, slots=True)
class Sighting:
    """One labelled object seen in a view.

    ``pixels`` counts only the object's pixels closer than the detection
    range; ``fraction`` is that count over the image area.
    """

    object_id: int
    category: str
    pixels: int
    fraction: float


def sightings(view: View, detect_range: float, min_fraction: float) -> list[Sighting]:
    """Labelled objects covering at least ``min_fraction`` of the view within range.

    Sorted by size (largest first), then by id, so callers draw random numbers
    in a fixed order. Ids without a label (and background, ``-1``) are skipped;
    labels are used as given, unknown categories included.
    """
    if view.segmentation is None or not view.labels:
        return []
    area = view.intrinsics.width * view.intrinsics.height
    near = view.segmentation[view.depth <= detect_range]
    ids, counts = np.unique(near[near >= 0], return_counts=True)
    found = [
        Sighting(int(i), str(view.labels[int(i)]), int(n), int(n) / area)
        for i, n in zip(ids, counts, strict=True)
        if int(i) in view.labels and int(n) / area >= min_fraction
    ]
    found.sort(key=lambda s: (-s.pixels, s.object_id))
    return found


def open_space(view: View, saturation: float) -> float:
    """How open the view looks, in ``[0, 1]``: median depth of the middle band / ``saturation``.

    The middle third of the rows is where walls and passages show at eye
    level, so it says whether there is room to go that way.
    """
    h = view.intrinsics.height
    band = view.depth[h // 3 : max(h // 3 + 1, 2 * h // 3)]
    return float(np.clip(np.median(band) / saturation, 0.0, 1.0))


def object_pixel(view: View, object_id: int, detect_range: float) -> tuple[int, int]:
    """A pixel ``(u, v)`` on the object: the one nearest its in-range centroid.

    The centroid itself can fall off a concave object (between a chair's
    legs), and back-projecting it would then hit the wall behind.
    """
    if view.segmentation is None:
        raise ValueError("the view has no segmentation")
    mask = (view.segmentation == object_id) & (view.depth <= detect_range)
    vs, us = np.nonzero(mask)
    if us.size == 0:
        raise ValueError(f"object {object_id} has no pixel within {detect_range} m")
    cu, cv = us.mean(), vs.mean()
    best = int(np.argmin((us - cu) ** 2 + (vs - cv) ** 2))
    return int(us[best]), int(vs[best])


def pixel_bearing(view: View, pixel: tuple[int, int]) -> float:
    """World bearing, from the camera, of the point seen at ``pixel``."""
    point = view.back_project(pixel[0], pixel[1])
    origin = view.position
    return math.atan2(point[1] - origin[1], point[0] - origin[0])


def pixel_distance(view: View, pixel: tuple[int, int]) -> float:
    """Horizontal distance, metres, from the camera to the point seen at ``pixel``."""
    point = view.back_project(pixel[0], pixel[1])
    origin = view.position
    return math.hypot(point[0] - origin[0], point[1] - origin[1])
