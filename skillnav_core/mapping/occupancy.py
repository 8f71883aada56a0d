"""The occupancy / explored map, built from the agent's own depth only.

Layers (all on a growing 5 cm :class:`~skillnav_core.mapping.grid.Grid`):

``obstacle``
    Cells holding at least one depth point in the obstacle height band
    (0.05 m .. 1.8 m above the floor, see :mod:`skillnav_core.mapping.scan`).
    Obstacles are sticky: the world is static, and a later grazing ray that
    happens to rasterise over a wall cell must not erase it.
``seen``
    ``0`` for a never-observed cell, otherwise the (1-based) index of the
    integration that first observed it. A cell is observed when it lies on a
    ray fan from the camera to the ray's free range (the cell is then free
    unless it is an obstacle) or holds an obstacle point. Keeping the index
    rather than a flag lets the surroundings ask "explored *before* this
    step?" whatever the call order.
``visited``
    Cells the body has stood on (:meth:`OccupancyMap.mark_visited`).

Derived: *explored* = ``seen > 0``; *free* = explored and not obstacle.
"""

from __future__ import annotations

import math

import cv2
import numpy as np
from numpy.typing import NDArray

from skillnav_core.mapping.frontiers import Frontier, frontier_clusters
from skillnav_core.mapping.grid import DEFAULT_CHUNK, DEFAULT_RESOLUTION, Grid, Window
from skillnav_core.mapping.rays import fan_polygon, rasterize
from skillnav_core.mapping.scan import PanoramaScan, ScanConfig, as_scan
from skillnav_core.mapping.value_map import scan_window
from skillnav_core.state import Panorama, Pose

__all__ = ["BODY_RADIUS", "OccupancyMap"]

BODY_RADIUS = 0.18
"""Radius of the agent's body footprint, metres."""

_SEEN_MAX = np.iinfo(np.uint16).max


class OccupancyMap:
    """Obstacles, explored and visited cells from the agent's depth (see the module docstring).

    :param scan: depth projection settings (height band, stride, ``max_range`` =
        how far a ray marks free space, default 5 m).
    :param frontier_min_size: smallest frontier cluster kept, metres of frontier.
    :param obstacle_dilation: obstacle growth used by frontier detection, metres.
    """

    def __init__(
        self,
        *,
        resolution: float = DEFAULT_RESOLUTION,
        chunk: float = DEFAULT_CHUNK,
        scan: ScanConfig | None = None,
        frontier_min_size: float = 0.3,
        obstacle_dilation: float = 0.1,
    ) -> None:
        self.scan_config = scan or ScanConfig()
        self._grid = Grid(
            {"obstacle": (np.uint8, 0), "seen": (np.uint16, 0), "visited": (np.uint8, 0)},
            resolution=resolution,
            chunk=chunk,
        )
        self.frontier_min_cells = max(1, math.ceil(frontier_min_size / resolution - 1e-9))
        self.obstacle_dilation_cells = max(0, round(obstacle_dilation / resolution))
        self._steps = 0
        self._last_scan: PanoramaScan | None = None

    # -- state -------------------------------------------------------------------
    @property
    def grid(self) -> Grid:
        """The underlying grid (layers ``obstacle``, ``seen``, ``visited``). Read it only."""
        return self._grid

    @property
    def nbytes(self) -> int:
        """Bytes held by the map."""
        return self._grid.nbytes

    @property
    def steps(self) -> int:
        """How many panoramas have been integrated."""
        return self._steps

    @property
    def last_scan(self) -> PanoramaScan | None:
        """The scan of the latest :meth:`integrate`, so later consumers need not re-project."""
        return self._last_scan

    # -- writing -----------------------------------------------------------------
    def integrate(self, pose: Pose, observation: Panorama | PanoramaScan) -> PanoramaScan:
        """Mark this step's obstacles and free ray fans. Returns the scan used."""
        scan = as_scan(observation, pose, self.scan_config)
        self._steps += 1
        index = min(self._steps, _SEEN_MAX)
        res = self._grid.resolution
        window = scan_window(scan, scan.cap, res)
        fans = np.zeros(window.shape, dtype=np.uint8)
        for view in scan.views:
            rasterize(window, fan_polygon(view, scan.cap), fans)
        seen = self._grid.view("seen", window)
        obstacle = self._grid.view("obstacle", window)
        if len(scan.obstacles):
            rows, cols = window.local(self._grid.world_to_cell(scan.obstacles))
            ok = (rows >= 0) & (rows < window.rows) & (cols >= 0) & (cols < window.cols)
            obstacle[rows[ok], cols[ok]] = 1
            fans[rows[ok], cols[ok]] = 1
        seen[(fans > 0) & (seen == 0)] = index
        self._last_scan = scan
        return scan

    def mark_visited(self, pose: Pose, radius: float = BODY_RADIUS) -> None:
        """Mark the cells under the body (a disk of ``radius`` metres) as visited and observed."""
        if not (math.isfinite(radius) and radius >= 0):
            raise ValueError(f"OccupancyMap.mark_visited: radius must be >= 0 m, got {radius}")
        res = self._grid.resolution
        window = Window.around(pose.xy, radius + res, res)
        disk = window.disk(pose.xy, radius)
        if not disk.any():
            # A radius below half a cell still stands on the cell under the pose.
            disk = np.zeros(window.shape, dtype=bool)
            r, c = window.local(self._grid.world_to_cell(pose.xy[None, :]))
            disk[int(r[0]), int(c[0])] = True
        self._grid.view("visited", window)[disk] = 1
        seen = self._grid.view("seen", window)
        seen[disk & (seen == 0)] = max(1, min(self._steps, _SEEN_MAX))

    # -- reading -----------------------------------------------------------------
    def obstacle(self, window: Window) -> NDArray[np.bool_]:
        """Obstacle cells over ``window``."""
        return np.asarray(self._grid.peek("obstacle", window) > 0)

    def explored(self, window: Window, before: int | None = None) -> NDArray[np.bool_]:
        """Observed cells over ``window``; with ``before``, only those first seen earlier."""
        seen = self._grid.peek("seen", window)
        if before is None:
            return np.asarray(seen > 0)
        return np.asarray((seen > 0) & (seen < before))

    def free(self, window: Window) -> NDArray[np.bool_]:
        """Explored, non-obstacle cells over ``window``."""
        return self.explored(window) & ~self.obstacle(window)

    def visited(self, window: Window) -> NDArray[np.bool_]:
        """Cells the body has stood on over ``window``."""
        return np.asarray(self._grid.peek("visited", window) > 0)

    def frontier_mask(self, window: Window) -> tuple[NDArray[np.bool_], list[Frontier]]:
        """Frontier cells of the kept clusters over ``window``, and those clusters."""
        return frontier_clusters(
            self.explored(window),
            self.obstacle(window),
            window,
            min_cells=self.frontier_min_cells,
            obstacle_dilation=self.obstacle_dilation_cells,
        )

    def frontiers(
        self, center_xy: NDArray[np.float64] | None = None, radius: float | None = None
    ) -> list[Frontier]:
        """Frontier clusters, largest first, with world centroids.

        Over the whole map by default, or within ``radius`` metres of ``center_xy``
        (a square window; frontier cells are computed with a one-cell margin).
        """
        if center_xy is None or radius is None:
            whole = self._grid.window
            window = Window(
                whole.row0 - 1, whole.col0 - 1, whole.rows + 2, whole.cols + 2, whole.resolution
            )
        else:
            window = Window.around(
                center_xy, radius + 2 * self._grid.resolution, self._grid.resolution
            )
        return self.frontier_mask(window)[1]

    def draw_debug(self, window: Window) -> NDArray[np.uint8]:
        """A BGR picture of ``window``: unknown grey, free white, obstacle black, visited blue."""
        img = np.full((*window.shape, 3), 128, dtype=np.uint8)
        img[self.free(window)] = 255
        img[self.obstacle(window)] = 0
        img[self.visited(window)] = (255, 128, 0)
        return np.asarray(cv2.flip(img, 0))  # rows grow with +y; flip so +y is up
