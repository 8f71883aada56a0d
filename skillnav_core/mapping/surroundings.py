"""Per-direction facts for the skills: :class:`skillnav_core.state.Surroundings`.

How each field is computed (``R`` = ``radius``, 3 m by default):

``free_distance``
    From this step's depth only. Along heading ``theta_k``, the distance to
    the nearest obstacle point inside the body's corridor (half-width
    ``body_radius``, 0.18 m), measured along the heading on the floor plane.
    Without an obstacle in the corridor it is the scan's range cap (5 m, or
    the sensor's ``max_depth`` if shorter). It stops at anything the camera
    saw in the obstacle band; it cannot stop at what the camera could not see
    (low clutter closer than the lower edge of the vertical FOV).
``explored``
    Fraction of the heading's ray-mask cells (the sector ``theta_k +- pi/K``,
    rays to their free range, capped at ``R``) that had been observed
    **before this step**. After this step's integration every ray cell is
    observed by construction, so "now" would always read 1. The occupancy
    map stores when each cell was first seen, so the answer is the same
    whether this is called before or after :meth:`OccupancyMap.integrate`.
``visited``
    Fraction of the same ray cells that the body has stood on.
    For both fractions, the cells under the body at the current pose (a disk
    of ``body_radius``) are left out: they are trivially seen and visited.
    A heading with no ray cell outside the body (a wall at the bumper) reads
    ``explored = 1`` and ``visited = 0``.
``frontier``
    True when the heading's ray mask, grown by two cells, touches a frontier
    cluster (see :mod:`skillnav_core.mapping.frontiers`) within ``R``.
``coverage``
    Explored fraction, after this step's integration, of the cells within
    ``R`` that the agent could reach without crossing a known obstacle (the
    4-connected free-or-unknown region around it). Space behind a seen wall
    is left out, so a fully seen small room reaches a coverage near 1.
``mean_curiosity``
    Mean of ``value_scores`` over directions with ``free_distance`` above
    ``free_threshold`` (0.3 m); 0 when no direction has free space.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from numpy.typing import ArrayLike, NDArray

from skillnav_core.mapping.grid import Window
from skillnav_core.mapping.occupancy import BODY_RADIUS, OccupancyMap
from skillnav_core.mapping.rays import heading_masks
from skillnav_core.mapping.scan import PanoramaScan, as_scan
from skillnav_core.mapping.value_map import scan_window
from skillnav_core.state import Panorama, Pose, Surroundings

__all__ = ["free_distances", "surroundings"]

_GROW = np.ones((5, 5), dtype=np.uint8)


def free_distances(scan: PanoramaScan, body_radius: float = BODY_RADIUS) -> NDArray[np.float64]:
    """Metres of free floor along each heading ``(K,)`` for a body of ``body_radius``."""
    bearings = np.array([v.bearing for v in scan.views])
    out = np.full(scan.k, scan.cap)
    if len(scan.obstacles) == 0:
        return out
    rel = scan.obstacles - scan.pose.xy[None, :]
    along = rel @ np.stack([np.cos(bearings), np.sin(bearings)])  # (N, K)
    across = np.abs(rel @ np.stack([-np.sin(bearings), np.cos(bearings)]))
    in_corridor = (along > 0) & (across <= body_radius)
    nearest = np.where(in_corridor, along, np.inf).min(axis=0)
    return np.minimum(out, nearest)


def _coverage(pose: Pose, window: Window, occupancy: OccupancyMap, radius: float) -> float:
    """Explored share of the part of the disk the agent could reach without crossing obstacles.

    Cells behind a seen wall can never be observed from this room; counting
    them would keep a small, fully searched room far below any coverage
    threshold. So the denominator is the connected region of not-obstacle
    cells (free or unknown) around the agent, inside the disk.
    """
    not_obstacle = window.disk(pose.xy, radius) & ~occupancy.obstacle(window)
    col, row = (int(np.rint(v)) for v in window.pixels(pose.xy))
    if not (0 <= row < window.rows and 0 <= col < window.cols) or not not_obstacle[row, col]:
        region = not_obstacle
    else:
        _, labels = cv2.connectedComponents(not_obstacle.astype(np.uint8), connectivity=4)
        region = labels == labels[row, col]
    total = int(region.sum())
    return float((occupancy.explored(window) & region).sum() / total) if total else 0.0


def surroundings(
    pose: Pose,
    panorama: Panorama | PanoramaScan,
    value_scores: ArrayLike,
    occupancy: OccupancyMap,
    radius: float = 3.0,
    *,
    body_radius: float = BODY_RADIUS,
    free_threshold: float = 0.3,
) -> Surroundings:
    """Fill a :class:`Surroundings` for this step (see the module docstring).

    :param panorama: this step's panorama, or its scan. If it is the panorama
        (or scan) last integrated into ``occupancy``, that scan is reused.
    :param value_scores: read-back scores ``(K,)`` of this step.
    :param radius: surroundings radius ``R``, metres; also the ray length.
    """
    if not (math.isfinite(radius) and radius > 0):
        raise ValueError(f"surroundings: radius must be positive metres, got {radius}")
    last = occupancy.last_scan
    if last is not None and (panorama is last or panorama is last.panorama):
        scan = last
        before = occupancy.steps  # this scan was integrated as step ``steps``
    else:
        scan = as_scan(panorama, pose, occupancy.scan_config)
        before = occupancy.steps + 1  # not integrated yet: everything seen so far is "before"
    scores = np.asarray(value_scores, dtype=np.float64)
    if scores.shape != (scan.k,):
        raise ValueError(f"surroundings: expected {scan.k} value scores, got {scores.shape}")

    free = free_distances(scan, body_radius)
    res = occupancy.grid.resolution
    # The margin lets frontier detection see the unknown just beyond R.
    window = scan_window(scan, radius + 0.5, res)
    rays = heading_masks(scan, window, radius) & ~window.disk(pose.xy, body_radius)[None]
    counts = rays.sum(axis=(1, 2))
    has = counts > 0
    earlier = occupancy.explored(window, before=before)
    visited_cells = occupancy.visited(window)
    explored = np.ones(scan.k)
    visited = np.zeros(scan.k)
    explored[has] = (rays & earlier[None]).sum(axis=(1, 2))[has] / counts[has]
    visited[has] = (rays & visited_cells[None]).sum(axis=(1, 2))[has] / counts[has]

    fmask, _ = occupancy.frontier_mask(window)
    fmask &= window.disk(pose.xy, radius)
    frontier = np.zeros(scan.k, dtype=bool)
    if fmask.any():
        for k in range(scan.k):
            grown = cv2.dilate(rays[k].astype(np.uint8), _GROW).astype(bool)
            frontier[k] = bool((grown & fmask).any())

    coverage = _coverage(pose, window, occupancy, radius)

    open_dirs = free > free_threshold
    mean_curiosity = float(scores[open_dirs].mean()) if open_dirs.any() else 0.0
    return Surroundings(
        free_distance=free.astype(np.float64),
        explored=explored,
        frontier=frontier,
        visited=visited,
        coverage=coverage,
        mean_curiosity=mean_curiosity,
    )
