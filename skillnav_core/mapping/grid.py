"""A world-aligned floor grid at 5 cm that grows in chunks as the agent moves.

Cells are indexed *globally*: cell ``(row, col)`` covers
``x in [col*res, (col+1)*res)`` and ``y in [row*res, (row+1)*res)``. Every grid
with the same resolution therefore agrees on what a cell index means, so a
mask computed once for a :class:`Window` applies to the value map and to the
occupancy map alike.

A :class:`Grid` stores a few same-shaped layers over the chunks it has been
asked to cover. A write outside the allocated area re-allocates every layer
with whole chunks of padding (4 m by default) and copies the old content at
its offset. Chunks are aligned to multiples of the chunk size, so growth never
shifts or resamples a cell. The area is only as large as what the agent has
looked at: a 10 m walk costs a few hundred kilobytes, not WMNav's 143 MiB.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, DTypeLike, NDArray

__all__ = [
    "DEFAULT_CHUNK",
    "DEFAULT_RESOLUTION",
    "Grid",
    "Window",
    "cell_to_world",
    "world_to_cell",
]

DEFAULT_RESOLUTION = 0.05
"""Cell size in metres (5 cm, as VLFM; WMNav's 1 cm is needlessly fine)."""

DEFAULT_CHUNK = 4.0
"""Growth quantum in metres: the grid is re-allocated in whole chunks of this size."""


def world_to_cell(xy: ArrayLike, resolution: float = DEFAULT_RESOLUTION) -> NDArray[np.int64]:
    """Global cell indices of world points.

    :param xy: points ``(..., 2)`` as ``(x, y)`` in metres.
    :returns: ``(..., 2)`` integer ``(row, col)`` = ``(floor(y/res), floor(x/res))``.
    """
    pts = np.asarray(xy, dtype=np.float64)
    cells = np.floor(pts[..., ::-1] / resolution).astype(np.int64)
    return cells


def cell_to_world(cells: ArrayLike, resolution: float = DEFAULT_RESOLUTION) -> NDArray[np.float64]:
    """World centres ``(..., 2)`` as ``(x, y)`` metres of global cells ``(row, col)``."""
    idx = np.asarray(cells, dtype=np.float64)
    return (idx[..., ::-1] + 0.5) * resolution


@dataclass(frozen=True, slots=True)
class Window:
    """A rectangle of global cells: rows ``row0 .. row0+rows-1``, cols ``col0 .. col0+cols-1``.

    Windows are how the per-step work stays small: the value-map update, the
    ray masks and the surroundings all run on a window of a few metres around
    the agent, never on the whole grid.
    """

    row0: int
    col0: int
    rows: int
    cols: int
    resolution: float = DEFAULT_RESOLUTION

    def __post_init__(self) -> None:
        if self.rows < 0 or self.cols < 0:
            raise ValueError(f"Window shape must be non-negative, got {self.rows}x{self.cols}")
        if not (math.isfinite(self.resolution) and self.resolution > 0):
            raise ValueError(f"Window.resolution must be positive, got {self.resolution}")

    @classmethod
    def around(
        cls, center_xy: ArrayLike, radius: float, resolution: float = DEFAULT_RESOLUTION
    ) -> Window:
        """The smallest window holding every cell that touches the square ``center +- radius``."""
        c = np.asarray(center_xy, dtype=np.float64)
        if c.shape != (2,) or not np.all(np.isfinite(c)):
            raise ValueError(f"Window.around needs a finite (x, y) centre, got {center_xy!r}")
        if not (math.isfinite(radius) and radius >= 0):
            raise ValueError(f"Window.around needs a finite radius >= 0, got {radius}")
        lo = world_to_cell(c - radius, resolution)
        hi = world_to_cell(c + radius, resolution)
        return cls(
            int(lo[0]), int(lo[1]), int(hi[0] - lo[0] + 1), int(hi[1] - lo[1] + 1), resolution
        )

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``."""
        return (self.rows, self.cols)

    def pixels(self, xy: ArrayLike) -> NDArray[np.float64]:
        """Continuous window pixel coordinates ``(..., 2)`` as OpenCV ``(x=col, y=row)``.

        Cell centres land on integers, which is OpenCV's drawing convention.
        """
        pts = np.asarray(xy, dtype=np.float64)
        out = pts / self.resolution - 0.5
        out[..., 0] -= self.col0
        out[..., 1] -= self.row0
        return out

    def centers(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Cell-centre coordinates, broadcastable: ``x`` ``(1, cols)``, ``y`` ``(rows, 1)``."""
        xs = (np.arange(self.cols, dtype=np.float64) + self.col0 + 0.5) * self.resolution
        ys = (np.arange(self.rows, dtype=np.float64) + self.row0 + 0.5) * self.resolution
        return xs[None, :], ys[:, None]

    def disk(self, center_xy: ArrayLike, radius: float) -> NDArray[np.bool_]:
        """Mask ``(rows, cols)`` of the cells whose centres lie within ``radius`` of a point."""
        cx, cy = (float(v) for v in np.asarray(center_xy, dtype=np.float64)[:2])
        xs, ys = self.centers()
        return np.asarray((xs - cx) ** 2 + (ys - cy) ** 2 <= radius * radius)

    def local(self, cells: NDArray[np.int64]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """Window-local ``(rows, cols)`` of global cells ``(N, 2)``; may fall outside."""
        return cells[:, 0] - self.row0, cells[:, 1] - self.col0


class Grid:
    """Named 2-D layers over a growing, chunk-aligned window of the floor.

    :param layers: ``name -> (dtype, fill)``; ``fill`` is the value of cells
        never written (for example ``0`` for "unobserved").
    :param resolution: cell size in metres.
    :param chunk: growth quantum in metres; must be a whole number of cells.
    """

    def __init__(
        self,
        layers: Mapping[str, tuple[DTypeLike, float]],
        *,
        resolution: float = DEFAULT_RESOLUTION,
        chunk: float = DEFAULT_CHUNK,
    ) -> None:
        if not layers:
            raise ValueError("a Grid needs at least one layer")
        if not (math.isfinite(resolution) and resolution > 0):
            raise ValueError(f"Grid resolution must be positive metres, got {resolution}")
        n = round(chunk / resolution)
        if n <= 0 or abs(n * resolution - chunk) > 1e-9 * max(1.0, chunk):
            raise ValueError(
                f"Grid chunk ({chunk} m) must be a positive multiple of the resolution "
                f"({resolution} m)"
            )
        self._resolution = float(resolution)
        self._chunk_cells = n
        self._spec = {name: (np.dtype(dt), fill) for name, (dt, fill) in layers.items()}
        self._row0 = 0
        self._col0 = 0
        self._layers: dict[str, NDArray[Any]] = {
            name: np.full((0, 0), fill, dtype=dt) for name, (dt, fill) in self._spec.items()
        }

    # -- geometry --------------------------------------------------------------
    @property
    def resolution(self) -> float:
        """Cell size in metres."""
        return self._resolution

    @property
    def chunk_cells(self) -> int:
        """Growth quantum in cells."""
        return self._chunk_cells

    @property
    def shape(self) -> tuple[int, int]:
        """Allocated ``(rows, cols)``."""
        first = next(iter(self._layers.values()))
        return (int(first.shape[0]), int(first.shape[1]))

    @property
    def window(self) -> Window:
        """The allocated area as a :class:`Window`."""
        rows, cols = self.shape
        return Window(self._row0, self._col0, rows, cols, self._resolution)

    @property
    def nbytes(self) -> int:
        """Bytes held by all layers."""
        return sum(int(a.nbytes) for a in self._layers.values())

    def world_to_cell(self, xy: ArrayLike) -> NDArray[np.int64]:
        """Global ``(row, col)`` of world points ``(..., 2)``; see :func:`world_to_cell`."""
        return world_to_cell(xy, self._resolution)

    def cell_to_world(self, cells: ArrayLike) -> NDArray[np.float64]:
        """World centres of global cells; see :func:`cell_to_world`."""
        return cell_to_world(cells, self._resolution)

    # -- growth ------------------------------------------------------------------
    def ensure(self, window: Window) -> None:
        """Grow (never shrink) every layer so that ``window`` is allocated."""
        self._check(window)
        if window.rows == 0 or window.cols == 0:
            return
        rows, cols = self.shape
        if (
            rows > 0
            and window.row0 >= self._row0
            and window.col0 >= self._col0
            and window.row0 + window.rows <= self._row0 + rows
            and window.col0 + window.cols <= self._col0 + cols
        ):
            return
        n = self._chunk_cells
        r_lo, r_hi = window.row0, window.row0 + window.rows
        c_lo, c_hi = window.col0, window.col0 + window.cols
        if rows > 0:
            r_lo, r_hi = min(r_lo, self._row0), max(r_hi, self._row0 + rows)
            c_lo, c_hi = min(c_lo, self._col0), max(c_hi, self._col0 + cols)
        # Snap to chunk boundaries so that growth happens once per chunk, not per step.
        r_lo, c_lo = (r_lo // n) * n, (c_lo // n) * n
        r_hi, c_hi = -((-r_hi) // n) * n, -((-c_hi) // n) * n
        dr, dc = self._row0 - r_lo, self._col0 - c_lo
        for name, (dt, fill) in self._spec.items():
            grown = np.full((r_hi - r_lo, c_hi - c_lo), fill, dtype=dt)
            if rows > 0:
                grown[dr : dr + rows, dc : dc + cols] = self._layers[name]
            self._layers[name] = grown
        self._row0, self._col0 = r_lo, c_lo

    # -- access ------------------------------------------------------------------
    def layer(self, name: str) -> NDArray[Any]:
        """The whole allocated array of one layer (a live view; offsets in :attr:`window`)."""
        try:
            return self._layers[name]
        except KeyError:
            raise KeyError(f"unknown grid layer {name!r}; known: {sorted(self._layers)}") from None

    def view(self, name: str, window: Window) -> NDArray[Any]:
        """A writable view of one layer over ``window``, growing the grid first if needed."""
        self.ensure(window)
        r, c = window.row0 - self._row0, window.col0 - self._col0
        return self.layer(name)[r : r + window.rows, c : c + window.cols]

    def peek(self, name: str, window: Window) -> NDArray[Any]:
        """A copy of one layer over ``window``, never growing; cells outside read as the fill."""
        self._check(window)
        arr = self.layer(name)
        dt, fill = self._spec[name]
        out = np.full(window.shape, fill, dtype=dt)
        rows, cols = self.shape
        r0 = max(window.row0, self._row0)
        c0 = max(window.col0, self._col0)
        r1 = min(window.row0 + window.rows, self._row0 + rows)
        c1 = min(window.col0 + window.cols, self._col0 + cols)
        if r1 > r0 and c1 > c0:
            out[r0 - window.row0 : r1 - window.row0, c0 - window.col0 : c1 - window.col0] = arr[
                r0 - self._row0 : r1 - self._row0, c0 - self._col0 : c1 - self._col0
            ]
        return out

    def sample(self, name: str, xy: ArrayLike) -> NDArray[Any]:
        """Values of one layer at world points ``(..., 2)``; points outside read as the fill."""
        cells = self.world_to_cell(xy)
        dt, fill = self._spec[name]
        out = np.full(cells.shape[:-1], fill, dtype=dt)
        rows, cols = self.shape
        r = cells[..., 0] - self._row0
        c = cells[..., 1] - self._col0
        inside = (r >= 0) & (r < rows) & (c >= 0) & (c < cols)
        out[inside] = self.layer(name)[r[inside], c[inside]]
        return out

    def _check(self, window: Window) -> None:
        if abs(window.resolution - self._resolution) > 1e-12:
            raise ValueError(
                f"window resolution {window.resolution} m does not match the grid's "
                f"{self._resolution} m"
            )
