"""One mapping step for the agent: project depth once, then update and read every map."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from skillnav_core.mapping.grid import DEFAULT_CHUNK, DEFAULT_RESOLUTION
from skillnav_core.mapping.occupancy import BODY_RADIUS, OccupancyMap
from skillnav_core.mapping.scan import PanoramaScan, ScanConfig, scan_panorama
from skillnav_core.mapping.surroundings import surroundings
from skillnav_core.mapping.value_map import ALPHA_MAX, Disk, ValueMap
from skillnav_core.state import Panorama, Pose, Surroundings

__all__ = ["Mapper", "MappingConfig", "MappingStep"]


@dataclass(frozen=True, slots=True)
class MappingConfig:
    """Every mapping setting in one place (metres, radians, scores in ``[0, alpha_max]``)."""

    resolution: float = DEFAULT_RESOLUTION
    chunk: float = DEFAULT_CHUNK
    scan: ScanConfig = field(default_factory=ScanConfig)
    ray_length: float = 3.0
    radius: float = 3.0
    body_radius: float = BODY_RADIUS
    alpha_max: float = ALPHA_MAX
    prior: float = 5.0
    confidence_floor: float = 0.25
    confidence_cap: float = 2.0
    frontier_min_size: float = 0.3
    free_threshold: float = 0.3


@dataclass(frozen=True, eq=False)
class MappingStep:
    """What one mapping step returns to the agent."""

    scan: PanoramaScan
    values: NDArray[np.float64]
    surroundings: Surroundings


class Mapper:
    """The value map and the occupancy map, driven together once per step.

    Order within :meth:`step`: project depth; fuse the Predict scores into the
    value map; integrate occupancy; mark the body's cells visited; read the
    per-direction scores back (with the anchor floors); fill the surroundings.
    """

    def __init__(self, config: MappingConfig | None = None) -> None:
        self.config = cfg = config or MappingConfig()
        self.value_map = ValueMap(
            resolution=cfg.resolution,
            chunk=cfg.chunk,
            ray_length=cfg.ray_length,
            alpha_max=cfg.alpha_max,
            prior=cfg.prior,
            confidence_floor=cfg.confidence_floor,
            confidence_cap=cfg.confidence_cap,
            scan=cfg.scan,
        )
        self.occupancy = OccupancyMap(
            resolution=cfg.resolution,
            chunk=cfg.chunk,
            scan=cfg.scan,
            frontier_min_size=cfg.frontier_min_size,
        )

    @property
    def nbytes(self) -> int:
        """Bytes held by both maps."""
        return self.value_map.nbytes + self.occupancy.nbytes

    def step(
        self, pose: Pose, panorama: Panorama, scores: ArrayLike, *, disks: Iterable[Disk] = ()
    ) -> MappingStep:
        """Run one step with the raw Predict scores ``(K,)``; returns read-back and surroundings."""
        cfg = self.config
        scan = scan_panorama(panorama, pose, cfg.scan)
        self.value_map.update(pose, scan, scores)
        self.occupancy.integrate(pose, scan)
        self.occupancy.mark_visited(pose, cfg.body_radius)
        values = self.value_map.read(pose, scan, disks=disks)
        surr = surroundings(
            pose,
            scan,
            values,
            self.occupancy,
            cfg.radius,
            body_radius=cfg.body_radius,
            free_threshold=cfg.free_threshold,
        )
        return MappingStep(scan, values, surr)
