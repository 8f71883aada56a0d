"""The pybullet world: bodies from a layout, panoramas, and motion with collisions.

:class:`World` implements the :class:`~skillnav_core.state.Env` protocol.
Observations carry the panorama, the agent's own pose, the step count and
the motion feedback, and nothing else: ground truth lives in
:class:`~skillnav_core.sim.geodesic.GroundTruth`, which the evaluator builds
from the layout on its own.

Rendering uses pybullet's CPU renderer (``ER_TINY_RENDERER``) in ``DIRECT``
mode, without shadows. Every :class:`~skillnav_core.sim.layout.SceneObject`
is one multi-body whose links are its parts, so a segmentation pixel's body
id is directly the object instance.
"""

from __future__ import annotations

import contextlib
import math
import warnings
from collections.abc import Callable, Mapping
from typing import Literal

import numpy as np
import pybullet as p
from numpy.typing import NDArray
from pydantic import BaseModel, ConfigDict, Field

from skillnav_core.sim.categories import TARGET_CATEGORIES, check_category
from skillnav_core.sim.generators import get_generator
from skillnav_core.sim.layout import AGENT_BODY_Z, Layout, Part, SceneObject
from skillnav_core.state import (
    Action,
    CameraIntrinsics,
    EpisodeSpec,
    MoveAction,
    Observation,
    Panorama,
    Pose,
    StepFeedback,
    Stop,
    View,
    camera_pose,
    direction_bearings,
)

__all__ = ["SensorConfig", "World", "WorldConfig", "camera_to_world"]

_TOUCH = 1e-4  # penetration (m) below which two surfaces merely touch


class SensorConfig(BaseModel):
    """The panorama camera. Defaults follow WMNav except the resolution (256x192, for speed).

    ``pitch`` is the camera's downward tilt in radians (negative looks down).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    width: int = Field(256, ge=32)
    height: int = Field(192, ge=24)
    hfov_deg: float = Field(79.0, gt=10.0, lt=170.0)
    camera_height: float = Field(0.88, gt=0.0)
    pitch: float = Field(-0.25, ge=-1.2, le=1.2)
    max_depth: float = Field(10.0, gt=0.5)
    near: float = Field(0.05, gt=0.0)
    directions: int = Field(6, ge=1)

    @property
    def intrinsics(self) -> CameraIntrinsics:
        """Square-pixel pinhole intrinsics for this resolution and HFOV."""
        return CameraIntrinsics.from_hfov(self.width, self.height, self.hfov_deg)

    @property
    def vfov_deg(self) -> float:
        """Vertical field of view implied by the HFOV and the aspect ratio."""
        half = math.atan(math.tan(math.radians(self.hfov_deg) / 2) * self.height / self.width)
        return math.degrees(2 * half)


class WorldConfig(BaseModel):
    """The body and its motion.

    A move is executed in ``substep`` increments; a blocked increment is
    bisected so that the body stops within a centimetre of the contact.
    With ``slide`` the remaining motion continues along the free axis
    after a contact (axis-aligned walls make this the wall's direction).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    sensor: SensorConfig = SensorConfig()
    agent_radius: float = Field(0.18, gt=0.0)
    max_move: float = Field(1.7, gt=0.0)
    substep: float = Field(0.05, gt=0.0)
    slide: bool = False
    renderer: Literal["tiny", "egl"] = "tiny"


def camera_to_world(
    x: float, y: float, bearing: float, sensor: SensorConfig
) -> NDArray[np.float64]:
    """4x4 pose of the sensor's OpenCV camera at ``(x, y)`` looking along ``bearing``."""
    return camera_pose(x, y, sensor.camera_height, bearing, sensor.pitch)


class World:
    """A simulated house the agent moves through (implements ``Env``).

    Build it from a :class:`Layout`, or let :meth:`reset` generate the
    episode's scene (``episode.scene`` names the generator and
    ``episode.scene_seed`` the seed). Close it (or use ``with``) to free
    the pybullet client.
    """

    def __init__(
        self,
        layout: Layout | None = None,
        config: WorldConfig | None = None,
        generators: Mapping[str, Callable[[int], Layout]] | None = None,
    ) -> None:
        self.config = config or WorldConfig()
        self._generators = generators
        self._client = p.connect(p.DIRECT)
        self._renderer = self._setup_renderer()
        self._layout: Layout | None = None
        self._lut = np.full(1, -1, np.int32)
        self._labels: dict[int, str] = {}
        self._agent = -1
        self._pose = Pose(0.0, 0.0, 0.0)
        self._episode: EpisodeSpec | None = None
        self._steps = 0
        self._done = True
        self._pano_cache: tuple[tuple[float, float, int], Panorama] | None = None
        if layout is not None:
            self._load(layout)

    # -- lifecycle ------------------------------------------------------------
    def close(self) -> None:
        """Disconnect the pybullet client (idempotent)."""
        if self._client >= 0:
            with contextlib.suppress(p.error):
                p.disconnect(physicsClientId=self._client)
            self._client = -1

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        self.close()

    @classmethod
    def from_seed(
        cls,
        seed: int,
        generator: str = "houses",
        config: WorldConfig | None = None,
        generators: Mapping[str, Callable[[int], Layout]] | None = None,
    ) -> World:
        """A world holding ``generator``'s scene for ``seed``."""
        return cls(get_generator(generator, generators)(int(seed)), config, generators)

    @property
    def scene(self) -> tuple[str, int] | None:
        """``(generator, seed)`` of the loaded scene."""
        return None if self._layout is None else (self._layout.generator, self._layout.seed)

    @property
    def pose(self) -> Pose:
        """The agent's current pose."""
        return self._pose

    @property
    def step_count(self) -> int:
        """Primitives executed since the last reset."""
        return self._steps

    @property
    def done(self) -> bool:
        """Whether the episode has ended (STOP or the step limit)."""
        return self._done

    # -- building -------------------------------------------------------------
    def _setup_renderer(self) -> int:
        if self.config.renderer == "egl":
            try:
                import importlib.util

                spec = importlib.util.find_spec("eglRenderer")
                if spec is None or spec.origin is None:
                    raise RuntimeError("pybullet has no eglRenderer plugin")
                plugin = p.loadPlugin(
                    spec.origin, "_eglRendererPlugin", physicsClientId=self._client
                )
                if plugin < 0:
                    raise RuntimeError("the EGL plugin failed to load")
                return int(p.ER_BULLET_HARDWARE_OPENGL)
            except Exception as exc:  # any EGL failure: keep working on the CPU
                warnings.warn(
                    f"EGL rendering unavailable ({exc}); using the tiny CPU renderer", stacklevel=3
                )
        return int(p.ER_TINY_RENDERER)

    def _shapes(self, part: Part, collide: bool) -> tuple[int, int]:
        c = self._client
        rgba = [*part.color, 1.0]
        if part.shape == "box":
            half = [s / 2 for s in part.size]
            vis = p.createVisualShape(
                p.GEOM_BOX, halfExtents=half, rgbaColor=rgba, physicsClientId=c
            )
            col = (
                p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c)
                if collide
                else -1
            )
        elif part.shape == "cylinder":
            r, h = part.size[0] / 2, part.size[2]
            vis = p.createVisualShape(
                p.GEOM_CYLINDER, radius=r, length=h, rgbaColor=rgba, physicsClientId=c
            )
            col = (
                p.createCollisionShape(p.GEOM_CYLINDER, radius=r, height=h, physicsClientId=c)
                if collide
                else -1
            )
        else:
            r = part.size[0] / 2
            vis = p.createVisualShape(p.GEOM_SPHERE, radius=r, rgbaColor=rgba, physicsClientId=c)
            col = (
                p.createCollisionShape(p.GEOM_SPHERE, radius=r, physicsClientId=c)
                if collide
                else -1
            )
        return col, vis

    def _body(self, obj: SceneObject) -> int:
        # Floors and door lintels sit outside the body's height band, so they only need visuals.
        collide = obj.category not in ("floor", "door")
        shapes = [self._shapes(part, collide) for part in obj.parts]
        n = len(shapes)
        return int(
            p.createMultiBody(
                baseMass=0,
                baseCollisionShapeIndex=-1,
                baseVisualShapeIndex=-1,
                basePosition=[0, 0, 0],
                linkMasses=[0] * n,
                linkCollisionShapeIndices=[s[0] for s in shapes],
                linkVisualShapeIndices=[s[1] for s in shapes],
                linkPositions=[list(part.center) for part in obj.parts],
                linkOrientations=[p.getQuaternionFromEuler([0, 0, part.yaw]) for part in obj.parts],
                linkInertialFramePositions=[[0, 0, 0]] * n,
                linkInertialFrameOrientations=[[0, 0, 0, 1]] * n,
                linkParentIndices=[0] * n,
                linkJointTypes=[p.JOINT_FIXED] * n,
                linkJointAxis=[[0, 0, 1]] * n,
                physicsClientId=self._client,
            )
        )

    def _load(self, layout: Layout) -> None:
        c = self._client
        p.resetSimulation(physicsClientId=c)
        p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0, physicsClientId=c)
        uid_to_instance: dict[int, int] = {}
        for obj in layout.objects:
            uid_to_instance[self._body(obj)] = obj.instance_id
        z0, z1 = AGENT_BODY_Z
        cyl = p.createCollisionShape(
            p.GEOM_CYLINDER, radius=self.config.agent_radius, height=z1 - z0, physicsClientId=c
        )
        # The body has no visual shape: the cameras sit inside it.
        self._agent = int(p.createMultiBody(0, cyl, -1, [0, 0, (z0 + z1) / 2], physicsClientId=c))
        self._lut = np.full(max(uid_to_instance) + 2, -1, np.int32)
        for uid, inst in uid_to_instance.items():
            self._lut[uid] = inst
        self._labels = {o.instance_id: o.category for o in layout.objects}
        self._layout = layout
        self._pano_cache = None

    # -- sensing --------------------------------------------------------------
    def render_view(self, x: float, y: float, bearing: float) -> View:
        """One RGB-D-segmentation view from ``(x, y)`` along the world ``bearing``."""
        if self._layout is None:
            raise RuntimeError("the world has no scene yet; pass a layout or call reset(episode)")
        s = self.config.sensor
        pose = camera_to_world(x, y, bearing, s)
        eye, forward, down = pose[:3, 3], pose[:3, 2], pose[:3, 1]
        view_m = p.computeViewMatrix(
            list(eye), list(eye + forward), list(-down), physicsClientId=self._client
        )
        proj = p.computeProjectionMatrixFOV(
            s.vfov_deg, s.width / s.height, s.near, s.max_depth, physicsClientId=self._client
        )
        _, _, rgba, zbuf, seg = p.getCameraImage(
            s.width,
            s.height,
            view_m,
            proj,
            shadow=0,
            lightDirection=[0.35, 0.6, 1.0],
            lightAmbientCoeff=0.68,
            lightDiffuseCoeff=0.4,
            lightSpecularCoeff=0.02,
            renderer=self._renderer,
            flags=p.ER_SEGMENTATION_MASK_OBJECT_AND_LINKINDEX,
            physicsClientId=self._client,
        )
        rgb = np.ascontiguousarray(
            np.asarray(rgba, np.uint8).reshape(s.height, s.width, 4)[:, :, :3]
        )
        zb = np.asarray(zbuf, np.float64).reshape(s.height, s.width)
        # OpenGL depth buffer -> metric z along the optical axis.
        far, near = s.max_depth, s.near
        metric = far * near / (far - (far - near) * zb)
        depth = np.where(zb >= 1.0 - 1e-7, far, np.minimum(metric, far)).astype(np.float32)
        raw = np.asarray(seg, np.int64).reshape(s.height, s.width)
        uid = np.where(raw >= 0, raw & ((1 << 24) - 1), -1)
        ids = np.where(uid >= 0, self._lut[np.clip(uid, 0, len(self._lut) - 1)], -1).astype(
            np.int32
        )
        present = np.unique(ids)
        labels = {int(i): self._labels[int(i)] for i in present if i >= 0}
        return View(
            rgb=rgb,
            depth=depth,
            camera_to_world=pose,
            intrinsics=s.intrinsics,
            bearing=bearing,
            max_depth=far,
            segmentation=ids,
            labels=labels,
        )

    def panorama(self, pose: Pose | None = None, k: int | None = None) -> Panorama:
        """``k`` views at the fixed world bearings ``2*pi*i/k`` from ``pose`` (default: agent)."""
        pose = self._pose if pose is None else pose
        k = self.config.sensor.directions if k is None else int(k)
        key = (round(pose.x, 6), round(pose.y, 6), k)
        # Views depend on position only (bearings are fixed), so turning in place re-uses them.
        if self._pano_cache is not None and self._pano_cache[0] == key:
            return self._pano_cache[1]
        pano = Panorama(
            tuple(self.render_view(pose.x, pose.y, float(b)) for b in direction_bearings(k))
        )
        self._pano_cache = (key, pano)
        return pano

    # -- motion ---------------------------------------------------------------
    def _collides(self, x: float, y: float) -> bool:
        c = self._client
        z0, z1 = AGENT_BODY_Z
        p.resetBasePositionAndOrientation(
            self._agent, [x, y, (z0 + z1) / 2], [0, 0, 0, 1], physicsClientId=c
        )
        r = self.config.agent_radius
        near = (
            p.getOverlappingObjects([x - r, y - r, z0], [x + r, y + r, z1], physicsClientId=c) or ()
        )
        for uid in sorted({int(u) for u, _ in near} - {self._agent}):
            for point in p.getClosestPoints(self._agent, uid, 0.0, physicsClientId=c):
                if point[8] < -_TOUCH:
                    return True
        return False

    def _advance(
        self, x: float, y: float, dx: float, dy: float, dist: float
    ) -> tuple[float, float, float, bool]:
        """Move along the unit vector ``(dx, dy)`` up to ``dist``; stop at contact."""
        moved = 0.0
        sub = self.config.substep
        while moved < dist - 1e-9:
            step = min(sub, dist - moved)
            if not self._collides(x + dx * step, y + dy * step):
                x, y, moved = x + dx * step, y + dy * step, moved + step
                continue
            lo, hi = 0.0, step
            for _ in range(5):  # 5 cm / 2^5 < 2 mm
                mid = (lo + hi) / 2
                if self._collides(x + dx * mid, y + dy * mid):
                    hi = mid
                else:
                    lo = mid
            return x + dx * lo, y + dy * lo, moved + lo, True
        return x, y, moved, False

    def _move(self, distance: float, bearing: float) -> tuple[Pose, StepFeedback]:
        dist = min(distance, self.config.max_move)
        dx, dy = math.cos(bearing), math.sin(bearing)
        x, y, moved, hit = self._advance(self._pose.x, self._pose.y, dx, dy, dist)
        if hit and self.config.slide and dist - moved > 1e-6:
            rest = dist - moved
            for ax, ay in sorted(
                ((math.copysign(1.0, dx), 0.0), (0.0, math.copysign(1.0, dy))),
                key=lambda a: -abs(a[0] * dx + a[1] * dy),
            ):
                share = rest * abs(ax * dx + ay * dy)
                if share < 1e-3:
                    continue
                nx, ny, more, _ = self._advance(x, y, ax, ay, share)
                if more > 1e-3:
                    x, y, moved = nx, ny, moved + more
                    break
        return Pose(x, y, bearing), StepFeedback(moved, hit, dist)

    # -- Env ------------------------------------------------------------------
    def reset(self, episode: EpisodeSpec) -> Observation:
        """Load the episode's scene if needed, place the agent, and observe."""
        check_category(episode.target, TARGET_CATEGORIES)
        if self.scene != (episode.scene, episode.scene_seed):
            self._load(get_generator(episode.scene, self._generators)(episode.scene_seed))
        if self._collides(episode.start.x, episode.start.y):
            raise ValueError(
                f"episode {episode.id}: the start ({episode.start.x:.2f}, {episode.start.y:.2f}) "
                "overlaps the scene; sample starts on navigable cells"
            )
        self._episode = episode
        self._pose = episode.start
        self._steps = 0
        self._done = False
        return Observation(self.panorama(), self._pose, 0, None, False)

    def step(self, action: Action) -> Observation:
        """Execute one primitive (a move or STOP); every primitive counts as a step."""
        if self._episode is None or self._done:
            raise RuntimeError(
                "the episode is over (or was never started); call reset(episode) first"
            )
        if isinstance(action, Stop):
            feedback = StepFeedback(0.0, False, 0.0)
            stopped = True
        elif isinstance(action, MoveAction):
            self._pose, feedback = self._move(action.distance, action.bearing)
            stopped = False
        else:
            raise TypeError(f"World.step expects a MoveAction or STOP, got {type(action).__name__}")
        self._steps += 1
        self._done = stopped or self._steps >= self._episode.max_steps
        return Observation(self.panorama(), self._pose, self._steps, feedback, self._done)
