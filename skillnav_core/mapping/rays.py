"""Ray fans: which floor cells a view's or a heading's rays cover.

A *fan* is the polygon swept by a view's column rays, each ray running from
the camera to its free range (capped at a ray length). Two fans per
direction are used:

* the **view fan** of direction ``k`` spans the whole horizontal FOV of view
  ``k`` (79 degrees by default, so neighbouring view fans overlap). The value
  map *writes* over view fans, with an angular confidence that fades towards
  the image edges.
* the **heading fan** (the *ray mask*) of direction ``k`` spans the sector
  ``theta_k +- pi/K`` only. Heading fans tile the circle without overlap,
  which keeps directions apart when the value map is *read*, and when the
  surroundings count explored, visited and frontier cells per heading. When a
  view is narrower than its sector the heading fan is the view fan.

Fans are rasterised with ``cv2.fillPoly`` at 1/16-cell sub-pixel precision on
a small :class:`~skillnav_core.mapping.grid.Window` around the agent.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from numpy.typing import NDArray

from skillnav_core.mapping.grid import DEFAULT_RESOLUTION, Window
from skillnav_core.mapping.scan import PanoramaScan, ViewScan

__all__ = [
    "fan_polygon",
    "heading_masks",
    "rasterize",
    "ray_mask",
    "view_masks",
]

_SHIFT = 4  # sub-pixel bits for cv2.fillPoly


def fan_polygon(
    view: ViewScan, ray_length: float, sector: tuple[float, float] | None = None
) -> NDArray[np.float64]:
    """World vertices ``(M, 2)`` of a view's fan: the camera, then each ray's end.

    :param ray_length: cap on every ray, metres.
    :param sector: optional ``(lo, hi)`` bearing offsets (radians, relative to the
        view's bearing) to clip the fan to. Boundary rays are interpolated so
        that adjacent sectors meet without a gap.
    """
    offsets = view.offsets
    ranges = np.minimum(view.ranges, ray_length)
    if sector is not None:
        lo = max(sector[0], float(offsets[0]))
        hi = min(sector[1], float(offsets[-1]))
        inside = (offsets > lo) & (offsets < hi)
        # Interpolated boundary rays take the smaller neighbour so they never cross an obstacle.
        lo_r = _edge_range(offsets, ranges, lo)
        hi_r = _edge_range(offsets, ranges, hi)
        offsets = np.concatenate([[lo], offsets[inside], [hi]])
        ranges = np.concatenate([[lo_r], ranges[inside], [hi_r]])
    angles = offsets + view.bearing
    ends = view.origin[None, :] + ranges[:, None] * np.stack([np.cos(angles), np.sin(angles)], -1)
    return np.concatenate([view.origin[None, :], ends], axis=0)


def _edge_range(offsets: NDArray[np.float64], ranges: NDArray[np.float64], at: float) -> float:
    j = int(np.searchsorted(offsets, at))
    lo = max(j - 1, 0)
    hi = min(j, len(offsets) - 1)
    return float(min(ranges[lo], ranges[hi]))


def rasterize(
    window: Window, polygon_xy: NDArray[np.float64], out: NDArray[np.uint8] | None = None
) -> NDArray[np.uint8]:
    """Fill a world polygon into a ``uint8`` mask over ``window`` (cells set to 1)."""
    mask = np.zeros(window.shape, dtype=np.uint8) if out is None else out
    pts = np.round(window.pixels(polygon_xy) * (1 << _SHIFT)).astype(np.int32)
    cv2.fillPoly(mask, [pts.reshape(-1, 1, 2)], 1, lineType=cv2.LINE_8, shift=_SHIFT)
    return mask


def view_masks(scan: PanoramaScan, window: Window, ray_length: float) -> NDArray[np.bool_]:
    """``(K, rows, cols)`` masks of every view fan (whole HFOV), rays capped at ``ray_length``."""
    out = np.zeros((scan.k, *window.shape), dtype=np.uint8)
    for k, view in enumerate(scan.views):
        rasterize(window, fan_polygon(view, ray_length), out[k])
    return out.astype(bool)


def heading_masks(scan: PanoramaScan, window: Window, ray_length: float) -> NDArray[np.bool_]:
    """``(K, rows, cols)`` ray masks of every heading (sector ``+-pi/K``), rays capped."""
    half = math.pi / scan.k
    out = np.zeros((scan.k, *window.shape), dtype=np.uint8)
    for k, view in enumerate(scan.views):
        rasterize(window, fan_polygon(view, ray_length, (-half, half)), out[k])
    return out.astype(bool)


def ray_mask(
    scan: PanoramaScan,
    k: int,
    *,
    ray_length: float = 3.0,
    resolution: float = DEFAULT_RESOLUTION,
) -> tuple[Window, NDArray[np.bool_]]:
    """Which cells heading ``k``'s rays cover this step.

    :returns: a window around the camera and a boolean mask over it. Global
        cell ``(window.row0 + i, window.col0 + j)`` is covered when
        ``mask[i, j]``; :meth:`Window.centers` gives their world centres.
    """
    if not 0 <= k < scan.k:
        raise ValueError(f"direction {k} is out of range for a panorama of K={scan.k}")
    view = scan.views[k]
    window = Window.around(view.origin, ray_length + resolution, resolution)
    half = math.pi / scan.k
    mask = rasterize(window, fan_polygon(view, ray_length, (-half, half)))
    return window, mask.astype(bool)
