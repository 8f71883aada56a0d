"""Frontiers: explored free cells next to unexplored ones, clustered with OpenCV.

Three guards keep rasterisation noise from becoming frontiers:

* the explored mask is morphologically *closed* (3x3) first, so one-cell
  holes between neighbouring ray fans are not "unexplored";
* obstacles are *dilated* by ``obstacle_dilation`` cells (10 cm by default)
  so the gaps between subsampled depth points on a wall do not let the
  unknown space behind it touch the free space in front of it;
* clusters smaller than ``min_cells`` (8-connected) are dropped.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
from numpy.typing import NDArray

from skillnav_core.mapping.grid import Window

__all__ = ["Frontier", "frontier_clusters"]

_CROSS = cv2.getStructuringElement(cv2.MORPH_CROSS, (3, 3))
_SQUARE = np.ones((3, 3), dtype=np.uint8)


@dataclass(frozen=True, slots=True)
class Frontier:
    """One frontier cluster.

    :ivar centroid: world ``(x, y)`` of the cluster's cell centres' mean, metres.
    :ivar size: number of frontier cells.
    :ivar length: approximate frontier length, metres (``size * resolution``).
    """

    centroid: tuple[float, float]
    size: int
    length: float


def frontier_clusters(
    explored: NDArray[np.bool_],
    obstacle: NDArray[np.bool_],
    window: Window,
    *,
    min_cells: int = 6,
    obstacle_dilation: int = 2,
) -> tuple[NDArray[np.bool_], list[Frontier]]:
    """Frontier cells and clusters over ``window``.

    :param explored: ``(rows, cols)`` cells observed (free or obstacle).
    :param obstacle: ``(rows, cols)`` cells holding an obstacle.
    :returns: the mask of cells belonging to kept clusters, and the clusters.
        Cells outside the window are treated as *not* unknown, so the window's
        own border never makes a frontier; pass a window larger than the area
        of interest.
    """
    seen = cv2.morphologyEx(explored.astype(np.uint8), cv2.MORPH_CLOSE, _SQUARE)
    obst: NDArray[np.uint8] = obstacle.astype(np.uint8)
    if obstacle_dilation > 0:
        size = 2 * obstacle_dilation + 1
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (size, size))
        obst = np.asarray(cv2.dilate(obst, kernel), dtype=np.uint8)
    free = (seen > 0) & (obst == 0)
    unknown = ((seen == 0) & (obst == 0)).astype(np.uint8)
    near_unknown = cv2.dilate(
        unknown, _CROSS, borderType=cv2.BORDER_CONSTANT, borderValue=0
    ).astype(bool)
    frontier = (free & near_unknown).astype(np.uint8)
    n, labels, stats, centroids = cv2.connectedComponentsWithStats(frontier, connectivity=8)
    keep = np.zeros(n, dtype=bool)
    clusters: list[Frontier] = []
    res = window.resolution
    for label in range(1, n):
        area = int(stats[label, cv2.CC_STAT_AREA])
        if area < min_cells:
            continue
        keep[label] = True
        col, row = centroids[label]
        x = (float(col) + window.col0 + 0.5) * res
        y = (float(row) + window.row0 + 0.5) * res
        clusters.append(Frontier((x, y), area, area * res))
    clusters.sort(key=lambda f: -f.size)
    return keep[labels], clusters
