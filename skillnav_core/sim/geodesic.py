"""Ground truth for the evaluator: navigable grid, success cells, geodesic distance.

Nothing here is reachable from an :class:`~skillnav_core.state.Observation`
or from the :class:`~skillnav_core.sim.world.World`; the evaluator builds a
:class:`GroundTruth` from the same layout on its own.

Distances are shortest paths on the 8-connected grid (diagonal steps cost
``sqrt(2)`` cells). They are computed by *line sweeps*: along every row,
column and diagonal, in both directions, a segmented running minimum
propagates a distance exactly along that straight line in one vectorised
numpy pass. Repeating the eight sweeps until nothing changes gives the same
result as Dijkstra (each repetition handles at least one more straight run
of every shortest path), in a handful of passes for a house.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from skillnav_core.sim.categories import OBJECT_CATEGORIES, TARGET_CATEGORIES, check_category
from skillnav_core.sim.grid import (
    GridSpec,
    blocked_mask,
    clearance,
    footprint_mask,
    wall_mask,
)
from skillnav_core.sim.layout import Layout, SceneObject

__all__ = ["AGENT_RADIUS", "D_SUCC", "GroundTruth", "distance_field", "success_region"]

AGENT_RADIUS = 0.18
D_SUCC = 1.0
_INF = 1.0e6  # finite stand-in for "unreached" so the segment offsets stay exact
_BIG = 4.0e6  # > _INF + longest line: one segment's values can never leak into the next


@lru_cache(maxsize=8)
def _line_indices(rows: int, cols: int) -> tuple[tuple[NDArray[np.int64], float], ...]:
    """Flat cell indices of every straight line, padded with ``rows * cols`` (a sentinel)."""
    n = rows * cols
    idx = np.arange(n, dtype=np.int64).reshape(rows, cols)
    out: list[tuple[NDArray[np.int64], float]] = [(idx, 1.0), (np.ascontiguousarray(idx.T), 1.0)]
    ii, jj = np.mgrid[0:rows, 0:cols]
    for line_id in ((jj - ii + rows - 1), (ii + jj)):  # the two diagonal families
        lines = np.full((rows + cols - 1, rows), n, dtype=np.int64)
        lines[line_id.ravel(), ii.ravel()] = idx.ravel()
        out.append((lines, math.sqrt(2.0)))
    return tuple(out)


def _sweep(d: NDArray[np.float64], ok: NDArray[np.bool_], step: float) -> NDArray[np.float64]:
    """Exact propagation along each row of ``d`` (forward), stopping at blocked cells.

    Within a run of passable cells, ``d_i = min_j (d_j + step * (i - j))``
    ``= step * i + cummin(d_j - step * j)``. Subtracting a large per-run
    offset keeps one run's minimum from reaching the next run.
    """
    t = np.arange(d.shape[1], dtype=np.float64) * step
    offset = np.cumsum(~ok, axis=1) * _BIG
    val = np.where(ok, d - t, _INF) - offset
    best = np.minimum.accumulate(val, axis=1) + offset + t
    return np.where(ok, np.minimum(d, best), _INF)


def distance_field(
    passable: NDArray[np.bool_], sources: NDArray[np.float64], res: float, max_iter: int = 200
) -> NDArray[np.float64]:
    """Multi-source shortest-path distances (m) on the 8-connected grid.

    ``sources`` holds the starting distance of every source cell (``inf``
    elsewhere), so a source may start above zero. Cells that no path reaches
    get ``inf``.
    """
    rows, cols = passable.shape
    ok_flat = np.append(passable.ravel(), False)
    init = np.where(passable, np.asarray(sources, np.float64) / res, _INF).ravel()
    d = np.append(np.minimum(init, _INF), _INF)
    lines = _line_indices(rows, cols)
    oks = [ok_flat[ix] for ix, _ in lines]
    for _ in range(max_iter):
        before = d.copy()
        for (ix, step), ok in zip(lines, oks, strict=True):
            g = _sweep(d[ix], ok, step)
            g = _sweep(g[:, ::-1], ok[:, ::-1], step)[:, ::-1]
            d[ix] = np.minimum(d[ix], g)
            # The sentinel cell collects the padding's writes; keep it unreachable.
            d[-1] = _INF
        # Offsets cost a few ulps per pass, so converge on a tolerance, not equality.
        if float(np.max(before - d)) < 1e-6:
            break
    # The run offsets round by a few ulps; never let that dip below a source's zero.
    out = np.maximum(d[:-1].reshape(rows, cols) * res, 0.0)
    out[out >= _INF * res * 0.5] = np.inf
    return out


def success_region(
    obj: SceneObject,
    spec: GridSpec,
    walls: NDArray[np.bool_],
    navigable: NDArray[np.bool_],
    d_succ: float = D_SUCC,
) -> NDArray[np.bool_]:
    """Navigable cells within ``d_succ`` of an object's footprint, measured around walls.

    Distances start at the footprint and spread through every cell that is
    not a wall or outside the house, so a target behind a wall does not count
    as reached, while furniture in between does not lengthen the distance.
    """
    foot = footprint_mask(obj, spec)
    x0, y0, x1, y1 = obj.bounds_xy
    pad = d_succ + 2 * spec.res
    i0, j0 = spec.to_cell(x0 - pad, y0 - pad)
    i1, j1 = spec.to_cell(x1 + pad, y1 + pad)
    i0, j0 = max(i0, 0), max(j0, 0)
    i1, j1 = min(i1 + 1, spec.rows), min(j1 + 1, spec.cols)
    crop = (slice(i0, i1), slice(j0, j1))
    sources = np.where(foot[crop], 0.0, np.inf)
    passable = ~walls[crop] | foot[crop]
    field = distance_field(passable, sources, spec.res)
    out = np.zeros(spec.shape, bool)
    out[crop] = (field <= d_succ) & navigable[crop]
    return out


class GroundTruth:
    """The evaluator's view of a scene: what is navigable and how far each target is.

    ``geodesic(xy, category)`` is the shortest path length (m) over
    navigable cells from ``xy`` to the nearest success cell of the category
    (``inf`` when none is reachable); ``is_success`` says whether ``xy``
    stands on one. Fields are computed on first use and cached per category.
    """

    def __init__(
        self,
        layout: Layout,
        resolution: float = 0.05,
        agent_radius: float = AGENT_RADIUS,
        d_succ: float = D_SUCC,
    ) -> None:
        self.layout = layout
        self.spec = GridSpec.for_layout(layout, resolution)
        self.agent_radius = agent_radius
        self.d_succ = d_succ
        blocked = blocked_mask(layout, self.spec)
        self.clearance = clearance(blocked, resolution)
        self.navigable: NDArray[np.bool_] = self.clearance >= agent_radius
        self.walls = wall_mask(layout, self.spec)
        self._success: dict[str, NDArray[np.bool_]] = {}
        self._fields: dict[str, NDArray[np.float64]] = {}

    @property
    def categories_present(self) -> tuple[str, ...]:
        """Sorted object categories with at least one instance in the scene."""
        return tuple(c for c in sorted(set(self.layout.categories)) if c in OBJECT_CATEGORIES)

    @property
    def targets_present(self) -> tuple[str, ...]:
        """The target categories present, in :data:`TARGET_CATEGORIES` order."""
        present = set(self.layout.categories)
        return tuple(c for c in TARGET_CATEGORIES if c in present)

    def success_mask(self, category: str) -> NDArray[np.bool_]:
        """Success cells of a category (all instances), ``(rows, cols)``."""
        check_category(category)
        if category not in self._success:
            mask = np.zeros(self.spec.shape, bool)
            for obj in self.layout.instances(category):
                mask |= success_region(obj, self.spec, self.walls, self.navigable, self.d_succ)
            self._success[category] = mask
        return self._success[category]

    def instance_success_mask(self, instance_id: int) -> NDArray[np.bool_]:
        """Success cells of one object instance."""
        obj = self.layout.objects[instance_id]
        return success_region(obj, self.spec, self.walls, self.navigable, self.d_succ)

    def field(self, category: str) -> NDArray[np.float64]:
        """Geodesic distance (m) from every cell to the category's success cells."""
        if category not in self._fields:
            sources = np.where(self.success_mask(category), 0.0, np.inf)
            self._fields[category] = distance_field(self.navigable, sources, self.spec.res)
        return self._fields[category]

    def _snap(self, x: float, y: float) -> list[tuple[int, int, float]]:
        """Navigable cells for a query point: its own cell, or the nearby ones.

        The body can stand a few centimetres into cells that the conservative
        grid marks blocked, so those points borrow the nearest navigable
        cells within 0.15 m (adding the distance to their centres).
        """
        i, j = self.spec.to_cell(x, y)
        if self.spec.inside(i, j) and self.navigable[i, j]:
            return [(i, j, 0.0)]
        out = []
        reach = math.ceil(0.15 / self.spec.res)
        for di in range(-reach, reach + 1):
            for dj in range(-reach, reach + 1):
                a, b = i + di, j + dj
                if self.spec.inside(a, b) and self.navigable[a, b]:
                    cx, cy = self.spec.cell_center(a, b)
                    gap = math.hypot(cx - x, cy - y)
                    if gap <= 0.15 + 1e-9:
                        out.append((a, b, gap))
        return sorted(out, key=lambda c: c[2])

    def geodesic(self, xy: tuple[float, float] | NDArray[np.float64], category: str) -> float:
        """Geodesic distance (m) from ``xy`` to the nearest success cell; ``inf`` if unreachable."""
        field = self.field(category)
        x, y = float(xy[0]), float(xy[1])
        return min((float(field[i, j]) + gap for i, j, gap in self._snap(x, y)), default=math.inf)

    def is_success(self, xy: tuple[float, float] | NDArray[np.float64], category: str) -> bool:
        """Whether ``xy`` stands on a success cell of the category (STOP there succeeds)."""
        mask = self.success_mask(category)
        x, y = float(xy[0]), float(xy[1])
        cells = self._snap(x, y)
        return bool(cells) and bool(mask[cells[0][0], cells[0][1]])

    def is_navigable(self, xy: tuple[float, float] | NDArray[np.float64]) -> bool:
        """Whether ``xy`` lies on (or within 0.15 m of) a navigable cell."""
        return bool(self._snap(float(xy[0]), float(xy[1])))
