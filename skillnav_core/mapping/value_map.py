"""The curiosity value map ``M_t``: Predict scores ray-cast onto the floor and fused.

Writing (:meth:`ValueMap.update`)
    Direction ``k``'s score ``alpha_k`` is written over view ``k``'s fan: the
    column rays across the view's HFOV, each running to its free range from
    depth and capped at ``ray_length`` (3 m). Each covered cell gets an
    angular confidence ``c = c_min + (1 - c_min) * cos^2(pi/2 * phi / (hfov/2))``
    where ``phi`` is the cell's angle off the view's optical axis (1 on the
    axis, ``c_min`` = 0.25 at the image edge), because a VLM's judgement of a
    view is about its centre more than its edges.

    Overlapping views of the *same* step are combined first, per cell, into
    one observation: the confidence-weighted mean of the covering views'
    scores, with the largest of their confidences. So the result does not
    depend on the order of the views.

    That observation ``(s, c)`` is then fused into the cell's state ``(v, C)``
    by a *capped confidence-weighted average*::

        v <- (C*v + c*s) / (C + c)
        C <- min(C + c, confidence_cap)

    Until ``C`` reaches the cap (2.0 by default) this is the exact
    confidence-weighted mean of everything seen; afterwards each new full-
    confidence observation still moves the cell by at least 1/3 of the way.
    The map therefore neither forgets a direction after one noisy score nor
    freezes after many (a plain running mean would).

Reading (:meth:`ValueMap.read`)
    Direction ``k`` reads back the mean of the cells in its ray mask (the
    sector ``theta_k +- pi/K``, rays to their free range, capped at
    ``ray_length``). Cells never written count as ``prior`` (5.0, the middle
    of ``[0, alpha_max]``: no evidence either way).

    Map-level floors (anchor disks) are applied **only at read-back**: a cell
    inside a disk ``(center_xy, radius, value)`` reads as ``max(cell, value)``.
    Disks are never written into the map, and the refined per-step scores of
    the Refinement Layer are never written back either: writing them would
    compound soft scaling from step to step. The only writer of ``M_t`` is
    :meth:`update`, with the raw Predict scores.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from skillnav_core.mapping.grid import DEFAULT_CHUNK, DEFAULT_RESOLUTION, Grid, Window
from skillnav_core.mapping.rays import heading_masks, view_masks
from skillnav_core.mapping.scan import PanoramaScan, ScanConfig, as_scan
from skillnav_core.state import Panorama, Pose

__all__ = ["ALPHA_MAX", "Disk", "ValueMap", "scan_window"]

ALPHA_MAX = 10.0
"""Largest score a direction or a cell may hold."""

Disk = tuple[Sequence[float] | NDArray[np.float64], float, float]
"""A map-level floor: ``(center_xy metres, radius metres, value in [0, alpha_max])``."""


def scan_window(scan: PanoramaScan, radius: float, resolution: float) -> Window:
    """A window around the pose holding every fan of ``radius`` from any camera of ``scan``."""
    offset = max(float(np.hypot(*(v.origin - scan.pose.xy))) for v in scan.views)
    return Window.around(scan.pose.xy, radius + offset + resolution, resolution)


def _wrap(a: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.asarray(np.mod(a + math.pi, 2.0 * math.pi) - math.pi)


class ValueMap:
    """The curiosity value map ``M_t`` on a growing 5 cm grid (see the module docstring).

    :param ray_length: cap on every written and read ray, metres.
    :param alpha_max: largest allowed score.
    :param prior: value of never-observed cells at read-back.
    :param confidence_floor: angular confidence at a view's edge, in ``(0, 1]``.
    :param confidence_cap: cap on a cell's accumulated confidence.
    :param scan: depth projection used when a raw :class:`Panorama` is passed.
    """

    def __init__(
        self,
        *,
        resolution: float = DEFAULT_RESOLUTION,
        chunk: float = DEFAULT_CHUNK,
        ray_length: float = 3.0,
        alpha_max: float = ALPHA_MAX,
        prior: float = 5.0,
        confidence_floor: float = 0.25,
        confidence_cap: float = 2.0,
        scan: ScanConfig | None = None,
    ) -> None:
        if not (math.isfinite(ray_length) and ray_length > 0):
            raise ValueError(f"ValueMap.ray_length must be positive metres, got {ray_length}")
        if not (math.isfinite(alpha_max) and alpha_max > 0):
            raise ValueError(f"ValueMap.alpha_max must be positive, got {alpha_max}")
        if not (math.isfinite(prior) and 0 <= prior <= alpha_max):
            raise ValueError(f"ValueMap.prior must be in [0, {alpha_max}], got {prior}")
        if not 0 < confidence_floor <= 1:
            raise ValueError(f"ValueMap.confidence_floor must be in (0, 1], got {confidence_floor}")
        if not confidence_cap >= 1:
            raise ValueError(f"ValueMap.confidence_cap must be >= 1, got {confidence_cap}")
        self.ray_length = float(ray_length)
        self.alpha_max = float(alpha_max)
        self.prior = float(prior)
        self.confidence_floor = float(confidence_floor)
        self.confidence_cap = float(confidence_cap)
        self.scan_config = scan or ScanConfig()
        self._grid = Grid(
            {"value": (np.float32, 0.0), "confidence": (np.float32, 0.0)},
            resolution=resolution,
            chunk=chunk,
        )

    @property
    def grid(self) -> Grid:
        """The underlying grid (layers ``value`` and ``confidence``). Read it, don't write it."""
        return self._grid

    @property
    def nbytes(self) -> int:
        """Bytes held by the map."""
        return self._grid.nbytes

    # -- writing -----------------------------------------------------------------
    def update(
        self, pose: Pose, observation: Panorama | PanoramaScan, scores: ArrayLike
    ) -> PanoramaScan:
        """Ray-cast the Predict scores ``alpha`` ``(K,)`` of one step and fuse them into ``M_t``.

        :raises ValueError: if a score is NaN, infinite or outside ``[0, alpha_max]``
            (the message names the direction), or if ``scores`` is not ``(K,)``.
        :returns: the depth scan used, so callers can reuse it.
        """
        scan = as_scan(observation, pose, self.scan_config)
        alpha = self._check_scores(scores, scan.k)
        res = self._grid.resolution
        window = scan_window(scan, self.ray_length, res)
        masks = view_masks(scan, window, self.ray_length)
        xs, ys = window.centers()
        theta = np.arctan2(ys - pose.y, xs - pose.x).ravel()
        n = window.rows * window.cols
        num = np.zeros(n)
        den = np.zeros(n)
        conf = np.zeros(n)
        floor = self.confidence_floor
        for k, view in enumerate(scan.views):
            # Work on the covered cells only: a fan is a fraction of the window.
            idx = np.flatnonzero(masks[k])
            if idx.size == 0:
                continue
            off = np.abs(_wrap(theta[idx] - view.bearing)) / (view.hfov / 2.0)
            c = floor + (1.0 - floor) * np.cos(0.5 * math.pi * np.minimum(off, 1.0)) ** 2
            num[idx] += c * alpha[k]
            den[idx] += c
            conf[idx] = np.maximum(conf[idx], c)
        seen = (den > 0).reshape(window.shape)
        s = (num / np.where(den > 0, den, 1.0)).reshape(window.shape)[seen]
        c_new = conf.reshape(window.shape)[seen]
        value = self._grid.view("value", window)
        cell_conf = self._grid.view("confidence", window)
        c_old = cell_conf[seen].astype(np.float64)
        v_old = value[seen].astype(np.float64)
        total = c_old + c_new
        value[seen] = (c_old * v_old + c_new * s) / total
        cell_conf[seen] = np.minimum(total, self.confidence_cap)
        return scan

    def _check_scores(self, scores: ArrayLike, k: int) -> NDArray[np.float64]:
        alpha = np.asarray(scores, dtype=np.float64)
        if alpha.shape != (k,):
            raise ValueError(
                f"ValueMap: expected {k} scores (one per direction), got shape {alpha.shape}"
            )
        for d, a in enumerate(alpha):
            if not (math.isfinite(float(a)) and 0.0 <= a <= self.alpha_max):
                raise ValueError(
                    f"ValueMap: the score of direction {d} is {float(a)!r}; scores must be "
                    f"finite and in [0, {self.alpha_max}]"
                )
        return alpha

    # -- reading -----------------------------------------------------------------
    def read(
        self,
        pose: Pose,
        observation: Panorama | PanoramaScan,
        *,
        disks: Iterable[Disk] = (),
    ) -> NDArray[np.float64]:
        """Per-direction scores ``(K,)`` read back from ``M_t`` along each heading's rays.

        :param disks: map-level floors applied to this read only (see the module
            docstring); the stored map is never changed.
        """
        scan = as_scan(observation, pose, self.scan_config)
        res = self._grid.resolution
        window = scan_window(scan, self.ray_length, res)
        values = self.cells(window, disks=disks)
        masks = heading_masks(scan, window, self.ray_length)
        counts = masks.sum(axis=(1, 2))
        sums = (masks * values[None]).sum(axis=(1, 2))
        out = np.full(scan.k, self.prior)
        has = counts > 0
        out[has] = sums[has] / counts[has]
        return np.clip(out, 0.0, self.alpha_max)

    def cells(self, window: Window, *, disks: Iterable[Disk] = ()) -> NDArray[np.float64]:
        """Cell values over ``window`` as read-back sees them: prior where unseen, disks applied.

        Returns a new array; the map is not changed.
        """
        value = self._grid.peek("value", window).astype(np.float64)
        conf = self._grid.peek("confidence", window)
        value = np.where(conf > 0, value, self.prior)
        for i, disk in enumerate(disks):
            center, radius, floor = self._check_disk(i, disk)
            inside = window.disk(center, radius)
            value = np.where(inside, np.maximum(value, floor), value)
        return value

    def _check_disk(self, i: int, disk: Disk) -> tuple[NDArray[np.float64], float, float]:
        try:
            center_raw, radius_raw, value_raw = disk
            center = np.asarray(center_raw, dtype=np.float64).reshape(-1)[:2]
            radius, value = float(radius_raw), float(value_raw)
        except (TypeError, ValueError) as exc:
            raise ValueError(
                f"ValueMap.read: disk {i} must be (center_xy, radius, value), got {disk!r}"
            ) from exc
        if center.shape != (2,) or not np.all(np.isfinite(center)):
            raise ValueError(f"ValueMap.read: disk {i} needs a finite (x, y) centre, got {disk!r}")
        if not (math.isfinite(radius) and radius >= 0):
            raise ValueError(f"ValueMap.read: disk {i} needs a radius >= 0 metres, got {radius!r}")
        if not (math.isfinite(value) and 0 <= value <= self.alpha_max):
            raise ValueError(
                f"ValueMap.read: disk {i} value {value!r} must be in [0, {self.alpha_max}]"
            )
        return center, radius, value

    def value_at(self, xy: ArrayLike) -> NDArray[np.float64]:
        """Stored values at world points ``(..., 2)``: ``NaN`` where never observed."""
        v = self._grid.sample("value", xy).astype(np.float64)
        c = self._grid.sample("confidence", xy)
        return np.where(c > 0, v, np.nan)
