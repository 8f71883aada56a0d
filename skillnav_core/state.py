"""Observation and state types shared by every layer of SkillNav.

This module is part of the minimal core: it depends on numpy only, so the
simulator, the mapping code, the VLM backends and the skills can all agree on
one vocabulary without importing each other.

Conventions (used everywhere in the project):

* World frame: ``x`` and ``y`` span the floor, ``z`` points up, metres. The
  floor is the plane ``z = 0``.
* A *bearing* or *yaw* is measured counter-clockwise from ``+x``, in radians.
* Direction ``k`` of a panorama with ``K`` views always looks along the fixed
  world bearing ``2*pi*k/K``. Indices therefore keep their meaning across
  steps, so failed directions, anchors and traces stay valid after turns.
* Camera frame: OpenCV convention, ``x`` right, ``y`` down, ``z`` forward.
  ``View.depth`` is metric depth along the optical axis (``z``), not the
  length of the ray. Pixels with nothing within range hold ``max_depth``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "STOP",
    "Action",
    "Anchor",
    "CameraIntrinsics",
    "Confirmation",
    "Env",
    "EpisodeSpec",
    "History",
    "MoveAction",
    "Observation",
    "Panorama",
    "Pose",
    "StepFeedback",
    "Stop",
    "Surroundings",
    "View",
    "anchor_from_confirmations",
    "camera_pose",
    "direction_bearings",
    "wrap_angle",
]


def wrap_angle(angle: float) -> float:
    """Return ``angle`` wrapped into ``[-pi, pi)``."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def direction_bearings(k: int) -> NDArray[np.float64]:
    """World bearings (radians) of the ``k`` panorama directions: ``2*pi*i/k``."""
    if k <= 0:
        raise ValueError(f"the number of directions must be positive, got k={k}")
    return np.arange(k, dtype=np.float64) * (2.0 * math.pi / k)


def camera_pose(
    x: float, y: float, z: float, bearing: float, pitch: float = 0.0
) -> NDArray[np.float64]:
    """4x4 camera-to-world pose of an OpenCV camera (x right, y down, z forward).

    The camera stands at ``(x, y, z)``, looks along world ``bearing`` and is
    tilted by ``pitch`` radians (negative looks down); it never rolls.
    """
    cp, sp = math.cos(pitch), math.sin(pitch)
    forward = np.array([math.cos(bearing) * cp, math.sin(bearing) * cp, sp])
    right = np.array([math.sin(bearing), -math.cos(bearing), 0.0])
    out = np.eye(4)
    out[:3, 0], out[:3, 1], out[:3, 2] = right, np.cross(forward, right), forward
    out[:3, 3] = (x, y, z)
    return out


def _readonly(array: NDArray[np.generic]) -> NDArray[np.generic]:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, slots=True)
class Pose:
    """The agent's planar pose: position on the floor and heading (yaw)."""

    x: float
    y: float
    yaw: float = 0.0

    @property
    def xy(self) -> NDArray[np.float64]:
        """Position as a ``(2,)`` array."""
        return np.array([self.x, self.y], dtype=np.float64)

    def distance_to(self, other: Pose) -> float:
        """Euclidean distance between two poses' positions, in metres."""
        return math.hypot(self.x - other.x, self.y - other.y)


@dataclass(frozen=True, slots=True)
class CameraIntrinsics:
    """Pinhole intrinsics of a view, in pixels."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_hfov(cls, width: int, height: int, hfov_deg: float) -> CameraIntrinsics:
        """Square-pixel intrinsics for a horizontal field of view in degrees."""
        fx = (width / 2.0) / math.tan(math.radians(hfov_deg) / 2.0)
        return cls(width, height, fx, fx, (width - 1) / 2.0, (height - 1) / 2.0)

    @property
    def hfov(self) -> float:
        """Horizontal field of view in radians."""
        return 2.0 * math.atan((self.width / 2.0) / self.fx)


@dataclass(frozen=True, eq=False)
class View:
    """One egocentric RGB-D view, with what is needed to back-project a pixel.

    ``segmentation`` holds per-pixel object ids of *this* view (``-1`` for
    background) and ``labels`` maps the ids present in it to a category name.
    A backend that must not see semantics (a real VLM, the pixel-only VLM)
    simply ignores both.
    """

    rgb: NDArray[np.uint8]
    depth: NDArray[np.float32]
    camera_to_world: NDArray[np.float64]
    intrinsics: CameraIntrinsics
    bearing: float
    max_depth: float = 10.0
    segmentation: NDArray[np.int32] | None = None
    labels: Mapping[int, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        h, w = self.intrinsics.height, self.intrinsics.width
        if self.rgb.shape != (h, w, 3):
            raise ValueError(f"View.rgb must have shape {(h, w, 3)}, got {self.rgb.shape}")
        if self.depth.shape != (h, w):
            raise ValueError(f"View.depth must have shape {(h, w)}, got {self.depth.shape}")
        if self.segmentation is not None and self.segmentation.shape != (h, w):
            raise ValueError(
                f"View.segmentation must have shape {(h, w)}, got {self.segmentation.shape}"
            )
        if self.camera_to_world.shape != (4, 4):
            raise ValueError("View.camera_to_world must be a 4x4 matrix")
        for array in (self.rgb, self.depth, self.camera_to_world, self.segmentation):
            if array is not None:
                array.setflags(write=False)

    @property
    def position(self) -> NDArray[np.float64]:
        """Camera centre in world coordinates, ``(3,)``."""
        return np.asarray(self.camera_to_world[:3, 3], dtype=np.float64)

    def back_project(self, u: float, v: float, depth: float | None = None) -> NDArray[np.float64]:
        """World point ``(3,)`` seen at pixel column ``u``, row ``v``.

        The depth is read from the view at the nearest pixel unless given.
        """
        k = self.intrinsics
        if not (0 <= u < k.width and 0 <= v < k.height):
            raise ValueError(f"pixel ({u}, {v}) is outside the {k.width}x{k.height} view")
        row = min(round(v), k.height - 1)
        col = min(round(u), k.width - 1)
        z = float(self.depth[row, col]) if depth is None else float(depth)
        cam = np.array([(u - k.cx) * z / k.fx, (v - k.cy) * z / k.fy, z, 1.0])
        return np.asarray((self.camera_to_world @ cam)[:3], dtype=np.float64)

    def points(self, stride: int = 1) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
        """Back-project every ``stride``-th pixel.

        Returns world points ``(N, 3)`` and a mask ``(N,)`` that is true where
        the depth hit something closer than ``max_depth``.
        """
        k = self.intrinsics
        vs, us = np.mgrid[0 : k.height : stride, 0 : k.width : stride]
        z = self.depth[::stride, ::stride].astype(np.float64)
        cam = np.stack(
            [(us - k.cx) * z / k.fx, (vs - k.cy) * z / k.fy, z, np.ones_like(z)], axis=-1
        ).reshape(-1, 4)
        world = cam @ self.camera_to_world.T
        hit = (z < self.max_depth * 0.999).reshape(-1)
        return world[:, :3], hit


@dataclass(frozen=True, eq=False)
class Panorama:
    """``K`` views at the fixed world bearings ``2*pi*k/K``, taken at one pose."""

    views: tuple[View, ...]

    def __post_init__(self) -> None:
        if not self.views:
            raise ValueError("a panorama needs at least one view")
        expected = direction_bearings(len(self.views))
        for k, (view, bearing) in enumerate(zip(self.views, expected, strict=True)):
            if abs(wrap_angle(view.bearing - float(bearing))) > 1e-6:
                raise ValueError(
                    f"panorama view {k} looks along {view.bearing:.4f} rad, "
                    f"expected the fixed world bearing {bearing:.4f} rad"
                )

    @property
    def k(self) -> int:
        """Number of directions."""
        return len(self.views)

    @property
    def bearings(self) -> NDArray[np.float64]:
        """World bearings of the directions, ``(K,)``."""
        return direction_bearings(self.k)

    def __len__(self) -> int:
        return len(self.views)

    def __getitem__(self, k: int) -> View:
        return self.views[k]


@dataclass(frozen=True, slots=True)
class MoveAction:
    """A polar motion primitive: go ``distance`` metres along world ``bearing``.

    The agent first turns in place (free, as in WMNav) and then translates.
    """

    distance: float
    bearing: float

    def __post_init__(self) -> None:
        if not math.isfinite(self.distance) or self.distance < 0:
            raise ValueError(f"MoveAction.distance must be finite and >= 0, got {self.distance}")
        if not math.isfinite(self.bearing):
            raise ValueError(f"MoveAction.bearing must be finite, got {self.bearing}")


@dataclass(frozen=True, slots=True)
class Stop:
    """The STOP action: the agent declares that the target is reached."""


STOP = Stop()
Action = MoveAction | Stop


@dataclass(frozen=True, slots=True)
class StepFeedback:
    """What the body reports after an action: how far it moved, and whether it hit."""

    distance_moved: float
    collided: bool
    commanded_distance: float = 0.0


@dataclass(frozen=True, eq=False)
class Observation:
    """Everything the agent perceives at one step."""

    panorama: Panorama
    pose: Pose
    step: int
    feedback: StepFeedback | None = None
    done: bool = False


@dataclass(frozen=True, slots=True)
class EpisodeSpec:
    """One episode as the agent and the world see it: no ground truth inside.

    ``target`` is the object category to find. The evaluator keeps the
    geodesic ground truth separately.
    """

    id: str
    scene: str
    scene_seed: int
    target: str
    start: Pose
    seed: int
    max_steps: int = 40


@runtime_checkable
class Env(Protocol):
    """What the agent needs from a simulator.

    The pybullet world implements it; an adapter for another simulator (for
    example Habitat) implements the same two calls and drives the same agent.
    """

    def reset(self, episode: EpisodeSpec) -> Observation:
        """Place the agent at the episode's start and return the first observation."""
        ...

    def step(self, action: Action) -> Observation:
        """Execute one action and return the next observation."""
        ...


@dataclass(frozen=True, slots=True)
class Confirmation:
    """A target pixel confirmed by the Goal VLM, back-projected to the world."""

    step: int
    direction: int
    pixel: tuple[int, int]
    world: tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class Anchor:
    """A believed target location ``p*`` (world metres) and when it was set."""

    position: tuple[float, float, float]
    step: int

    @property
    def xy(self) -> NDArray[np.float64]:
        """Planar position as a ``(2,)`` array."""
        return np.array(self.position[:2], dtype=np.float64)


@dataclass(frozen=True, eq=False)
class Surroundings:
    """Per-direction facts derived from the agent's own maps at this step.

    The agent computes them (see ``skillnav_core.mapping``) so that skills can
    read them without depending on the mapping package. Every array has shape
    ``(K,)`` and is indexed by direction.

    ``free_distance``
        Metres of free space along each heading, from the agent's own depth.
    ``explored``
        Fraction in ``[0, 1]`` of the cells along each heading's rays that the
        agent has already observed.
    ``frontier``
        True where a heading's rays reach a frontier (explored free space next
        to unexplored space) or a doorway.
    ``visited``
        Fraction in ``[0, 1]`` of the cells along each heading's rays that the
        agent's body has already stood on.
    ``coverage``
        Explored fraction of the free space within the surroundings radius.
    ``mean_curiosity``
        Mean read-back score over the directions with visible free space.
    """

    free_distance: NDArray[np.float64]
    explored: NDArray[np.float64]
    frontier: NDArray[np.bool_]
    visited: NDArray[np.float64]
    coverage: float
    mean_curiosity: float

    def __post_init__(self) -> None:
        k = self.free_distance.shape
        for name in ("explored", "frontier", "visited"):
            if getattr(self, name).shape != k:
                raise ValueError(f"Surroundings.{name} must have shape {k}")
        for array in (self.free_distance, self.explored, self.frontier, self.visited):
            array.setflags(write=False)

    @property
    def k(self) -> int:
        """Number of directions."""
        return int(self.free_distance.shape[0])

    def reaches(self, pose: Pose, center_xy: Iterable[float], radius: float) -> NDArray[np.bool_]:
        """Which headings' rays (from ``pose``) touch a disk before hitting an obstacle.

        A heading's rays fan over ``+-pi/K`` around its bearing; a disk is
        reached when some ray of the fan passes within ``radius`` of its
        centre no farther than the heading's free distance. So a disk behind
        a wall is not reached, and a target standing inside its own disk
        (which stops the free distance) is.
        """
        cx, cy = (float(c) for c in center_xy)
        dx, dy = cx - pose.x, cy - pose.y
        dist = math.hypot(dx, dy)
        out = np.zeros(self.k, dtype=bool)
        if dist <= radius:
            out[:] = True
            return out
        to_center = math.atan2(dy, dx)
        half_width = math.asin(min(1.0, radius / dist))
        for k, bearing in enumerate(direction_bearings(self.k)):
            gap = abs(wrap_angle(to_center - float(bearing)))
            if gap > math.pi / self.k + half_width:
                continue
            out[k] = dist - radius <= float(self.free_distance[k])
        return out


def anchor_from_confirmations(
    confirmations: Iterable[Confirmation], step: int, max_separation: float
) -> Anchor | None:
    """An anchor from the last two confirmations, if they agree.

    The paper averages two confirmed *pixels*; its two views come from
    different poses, so we average the two back-projected *world* points
    instead. An anchor forms when the two most recent confirmations are on
    consecutive steps, the later one at ``step``, and lie within
    ``max_separation`` metres of each other (planar distance).
    """
    last = list(confirmations)[-2:]
    if len(last) < 2:
        return None
    a, b = last
    if b.step != step or a.step != step - 1:
        return None
    if math.hypot(a.world[0] - b.world[0], a.world[1] - b.world[1]) > max_separation:
        return None
    mean = tuple((p + q) / 2.0 for p, q in zip(a.world, b.world, strict=True))
    return Anchor((mean[0], mean[1], mean[2]), step)


class History:
    """The agent's cross-step memory ``h_t``.

    The agent appends what it observed (poses, displacement, collisions,
    detections, confirmations). Skills never write to the lists; the one
    shared field they may write is the failed-direction set ``F_t``, through
    :meth:`stage_failed`. Writes are *staged*: a skill's write during
    ``observe`` becomes visible to everybody only after :meth:`commit`, which
    the Refinement Layer calls between the observe and propose phases. So no
    skill ever sees another's write of the same phase, and the result does
    not depend on registration order.

    ``F_t`` (:attr:`failed`) is the union of the sets that each owner (a skill
    name) has staged and committed.
    """

    def __init__(self) -> None:
        self.poses: list[Pose] = []
        self.displacements: list[float] = []
        self.collisions: list[bool] = []
        self.actions: list[Action] = []
        self.headings: list[int] = []
        self.detections: list[bool] = []
        self.confirmations: list[Confirmation] = []
        self.anchors: list[Anchor] = []
        self._failed: dict[str, frozenset[int]] = {}
        self._staged: dict[str, frozenset[int]] = {}

    # -- written by the agent -------------------------------------------------
    def record_pose(self, pose: Pose, feedback: StepFeedback | None) -> None:
        """Append the pose reached at this step and the motion feedback."""
        self.poses.append(pose)
        self.displacements.append(0.0 if feedback is None else float(feedback.distance_moved))
        self.collisions.append(False if feedback is None else bool(feedback.collided))

    # -- the shared failed-direction set F_t ---------------------------------
    def stage_failed(self, owner: str, directions: Iterable[int]) -> None:
        """Stage ``owner``'s whole blocked set; it replaces the owner's previous set."""
        self._staged[owner] = frozenset(int(d) for d in directions)

    def commit(self) -> None:
        """Make staged writes visible. Called by the Refinement Layer only."""
        self._failed.update(self._staged)
        self._staged.clear()

    @property
    def failed(self) -> frozenset[int]:
        """``F_t``: the union of every owner's committed blocked set."""
        out: frozenset[int] = frozenset()
        for directions in self._failed.values():
            out |= directions
        return out

    def failed_by(self, owner: str) -> frozenset[int]:
        """The committed blocked set of one owner."""
        return self._failed.get(owner, frozenset())

    @property
    def anchor(self) -> Anchor | None:
        """The most recent anchor, if any."""
        return self.anchors[-1] if self.anchors else None

    @property
    def positions(self) -> NDArray[np.float64]:
        """All recorded positions as an ``(N, 2)`` array."""
        if not self.poses:
            return np.zeros((0, 2))
        return np.array([[p.x, p.y] for p in self.poses], dtype=np.float64)
