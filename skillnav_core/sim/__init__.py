"""The pybullet world: procedural houses, rendering, motion, ground truth, episodes.

Public API:

* Scenes: ``generate_house(seed) -> Layout`` (the ``houses`` generator),
  ``get_generator(name, generators=None)``, ``BUILTIN_GENERATORS``,
  ``Layout`` / ``Room`` / ``Door`` / ``SceneObject`` / ``Part``,
  ``layout_hash(layout)``, ``check_layout(layout) -> list[str]``.
* Simulation: ``World(layout=None, config=None, generators=None)`` implements
  ``Env`` (``reset(episode)``, ``step(action)``) plus ``panorama(pose, k)``;
  ``WorldConfig``, ``SensorConfig``, ``camera_to_world``.
* Ground truth (evaluator only): ``GroundTruth(layout)`` with ``geodesic``,
  ``is_success``, ``categories_present``; ``distance_field``; ``D_SUCC``.
* Episodes: ``BenchmarkConfig``, ``sample_episodes(cfg)``,
  ``export_episodes(cfg, path)``, ``load_episodes(path)``,
  ``resolve_episodes(cfg)``, ``episodes_hash(episodes)``.
* Pictures: ``render_scene(seed, out_path, generator="houses")``,
  ``top_down(layout)``, ``view_strip(panorama)``.
* Vocabulary: ``TARGET_CATEGORIES``, ``DISTRACTOR_CATEGORIES``,
  ``CLUTTER_CATEGORIES``, ``CONTEXT_CATEGORIES``, ``STRUCTURE_CATEGORIES``,
  ``ALL_CATEGORIES``, ``ROOM_TYPES``.

Layering: this package imports the minimal core (``skillnav_core.state``,
``skillnav_core.hookspecs``) and never ``vlm`` or ``mapping``.
"""

from skillnav_core.sim import _quiet  # noqa: F401  (first: silences pybullet's banner)
from skillnav_core.sim.categories import (
    ALL_CATEGORIES,
    CLUTTER_CATEGORIES,
    CONTEXT_CATEGORIES,
    DISTRACTOR_CATEGORIES,
    OBJECT_CATEGORIES,
    ROOM_TYPES,
    STRUCTURE_CATEGORIES,
    TARGET_CATEGORIES,
)
from skillnav_core.sim.episodes import (
    BenchmarkConfig,
    episodes_hash,
    export_episodes,
    load_episodes,
    resolve_episodes,
    sample_episodes,
)
from skillnav_core.sim.generators import BUILTIN_GENERATORS, get_generator
from skillnav_core.sim.geodesic import D_SUCC, GroundTruth, distance_field
from skillnav_core.sim.houses import fallback_house, generate_house
from skillnav_core.sim.layout import Door, Layout, Part, Room, SceneObject, layout_hash
from skillnav_core.sim.render import render_scene, top_down, view_strip
from skillnav_core.sim.validate import check_layout
from skillnav_core.sim.world import SensorConfig, World, WorldConfig, camera_to_world

__all__ = [
    "ALL_CATEGORIES",
    "BUILTIN_GENERATORS",
    "CLUTTER_CATEGORIES",
    "CONTEXT_CATEGORIES",
    "DISTRACTOR_CATEGORIES",
    "D_SUCC",
    "OBJECT_CATEGORIES",
    "ROOM_TYPES",
    "STRUCTURE_CATEGORIES",
    "TARGET_CATEGORIES",
    "BenchmarkConfig",
    "Door",
    "GroundTruth",
    "Layout",
    "Part",
    "Room",
    "SceneObject",
    "SensorConfig",
    "World",
    "WorldConfig",
    "camera_to_world",
    "check_layout",
    "distance_field",
    "episodes_hash",
    "export_episodes",
    "fallback_house",
    "generate_house",
    "get_generator",
    "layout_hash",
    "load_episodes",
    "render_scene",
    "resolve_episodes",
    "sample_episodes",
    "top_down",
    "view_strip",
]
