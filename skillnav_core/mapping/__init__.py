"""The agent's own maps: the curiosity value map ``M_t``, occupancy, frontiers, surroundings.

Everything here is built from what the agent observes (its depth and pose)
and depends only on :mod:`skillnav_core.state`, numpy and OpenCV. Typical use
per step::

    mapper = Mapper()
    out = mapper.step(pose, panorama, predict_scores, disks=anchor_disks)
    out.values        # (K,) read-back scores, anchor floors applied
    out.surroundings  # skillnav_core.state.Surroundings for the skills

See ``docs/mapping.md`` for the fusion rule and the conventions.
"""

from skillnav_core.mapping.frontiers import Frontier, frontier_clusters
from skillnav_core.mapping.grid import (
    DEFAULT_CHUNK,
    DEFAULT_RESOLUTION,
    Grid,
    Window,
    cell_to_world,
    world_to_cell,
)
from skillnav_core.mapping.mapper import Mapper, MappingConfig, MappingStep
from skillnav_core.mapping.occupancy import BODY_RADIUS, OccupancyMap
from skillnav_core.mapping.rays import fan_polygon, heading_masks, rasterize, ray_mask, view_masks
from skillnav_core.mapping.scan import (
    PanoramaScan,
    ScanConfig,
    ViewScan,
    as_scan,
    scan_panorama,
    scan_view,
)
from skillnav_core.mapping.surroundings import free_distances, surroundings
from skillnav_core.mapping.value_map import ALPHA_MAX, Disk, ValueMap, scan_window

__all__ = [
    "ALPHA_MAX",
    "BODY_RADIUS",
    "DEFAULT_CHUNK",
    "DEFAULT_RESOLUTION",
    "Disk",
    "Frontier",
    "Grid",
    "Mapper",
    "MappingConfig",
    "MappingStep",
    "OccupancyMap",
    "PanoramaScan",
    "ScanConfig",
    "ValueMap",
    "ViewScan",
    "Window",
    "as_scan",
    "cell_to_world",
    "fan_polygon",
    "free_distances",
    "frontier_clusters",
    "heading_masks",
    "rasterize",
    "ray_mask",
    "scan_panorama",
    "scan_view",
    "scan_window",
    "surroundings",
    "view_masks",
    "world_to_cell",
]
