"""The pybullet world: panoramas, depth, segmentation, motion and the Env contract."""

from __future__ import annotations

import math

import numpy as np
import pytest

from skillnav_core.sim import GroundTruth, Layout, SceneObject, World, WorldConfig
from skillnav_core.state import STOP, Env, EpisodeSpec, MoveAction, Observation, Pose

# The hand-built room's east wall has its inner face at x = 4 - 0.05.
EAST_FACE = 3.95


def episode(x: float, y: float, max_steps: int = 40, scene: str = "test") -> EpisodeSpec:
    return EpisodeSpec("t-0", scene, 0, "chair", Pose(x, y, 0.0), 1, max_steps)


def distance_to_object(obj: SceneObject, point: np.ndarray) -> float:
    """Distance from a world point to the nearest part of an object."""
    best = math.inf
    for part in obj.parts:
        d = point - np.array(part.center)
        c, s = math.cos(-part.yaw), math.sin(-part.yaw)
        local = np.array([c * d[0] - s * d[1], s * d[0] + c * d[1], d[2]])
        half = np.array(part.size) / 2
        if part.shape == "box":
            gap = np.maximum(np.abs(local) - half, 0.0)
        elif part.shape == "cylinder":
            radial = max(math.hypot(local[0], local[1]) - half[0], 0.0)
            gap = np.array([radial, 0.0, max(abs(local[2]) - half[2], 0.0)])
        else:
            gap = np.array([max(float(np.linalg.norm(local)) - half[0], 0.0)])
        best = min(best, float(np.linalg.norm(gap)))
    return best


def test_world_is_an_env(room_world: World) -> None:
    assert isinstance(room_world, Env)


def test_panorama_views_look_along_fixed_world_bearings(room_world: World) -> None:
    cfg = room_world.config.sensor
    obs = room_world.reset(episode(2.0, 2.0))
    pano = obs.panorama
    assert pano.k == 6
    for k, view in enumerate(pano.views):
        assert view.bearing == pytest.approx(2 * math.pi * k / 6)
        assert view.rgb.shape == (cfg.height, cfg.width, 3) and view.rgb.dtype == np.uint8
        assert view.depth.dtype == np.float32 and view.segmentation is not None
        assert view.segmentation.dtype == np.int32
        assert set(np.unique(view.segmentation)) - {-1} == set(view.labels)
        forward = view.camera_to_world[:3, 2]
        assert math.atan2(forward[1], forward[0]) == pytest.approx(
            math.remainder(view.bearing, 2 * math.pi), abs=1e-9
        )
        assert forward[2] == pytest.approx(math.sin(cfg.pitch))
        assert view.position[2] == pytest.approx(cfg.camera_height)
    # The yaw of the agent does not change what direction k shows.
    turned = room_world.panorama(Pose(2.0, 2.0, 1.0))
    assert np.array_equal(turned[0].rgb, pano[0].rgb)


def test_depth_is_metric_z(room_world: World) -> None:
    """Wall pixels back-project onto the wall plane; the centre ray has the analytic depth."""
    view = room_world.render_view(2.0, 2.0, 0.0)
    k = view.intrinsics
    pts, hit = view.points()
    wall_id = next(i for i, c in view.labels.items() if c == "wall")
    on_wall = (view.segmentation.reshape(-1) == wall_id) & hit
    face = np.abs(pts[on_wall, 0] - EAST_FACE) < 0.03
    assert face.mean() > 0.95  # the rest are the side walls at the image edges
    centre = view.back_project(k.cx, k.cy, float(view.depth[int(k.cy), int(k.cx)]))
    assert centre[0] == pytest.approx(EAST_FACE, abs=0.02)
    expected = (EAST_FACE - 2.0) / math.cos(room_world.config.sensor.pitch)
    assert float(view.depth[round(k.cy), round(k.cx)]) == pytest.approx(expected, abs=0.03)
    assert float(view.depth.max()) <= view.max_depth
    floor_id = next(i for i, c in view.labels.items() if c == "floor")
    floor = (view.segmentation.reshape(-1) == floor_id) & hit
    assert np.abs(pts[floor, 2]).max() < 0.03


def test_background_holds_max_depth(house0_world: World, house0_gt: GroundTruth) -> None:
    for view in house0_world.panorama(Pose(*_open_spot(house0_gt))).views:
        background = view.segmentation == -1
        assert (view.depth[background] == view.max_depth).all()


def _open_spot(gt: GroundTruth) -> tuple[float, float]:
    i, j = np.unravel_index(int(np.argmax(gt.clearance)), gt.clearance.shape)
    return gt.spec.cell_center(int(i), int(j))


def test_back_projected_object_centres_land_on_the_object(
    house0: Layout, house0_gt: GroundTruth, house0_world: World
) -> None:
    checked = 0
    rng = np.random.default_rng(0)
    cells = np.argwhere(house0_gt.clearance > 0.4)
    for i, j in cells[rng.choice(len(cells), 4, replace=False)]:
        pano = house0_world.panorama(Pose(*house0_gt.spec.cell_center(int(i), int(j))))
        for view in pano.views:
            for inst, cat in view.labels.items():
                if cat in ("wall", "floor", "door"):
                    continue
                vs, us = np.nonzero(view.segmentation == inst)
                if len(us) < 40:
                    continue
                # The mask pixel nearest the mask's centroid (the centroid may miss a thin object).
                n = int(np.argmin((us - us.mean()) ** 2 + (vs - vs.mean()) ** 2))
                point = view.back_project(float(us[n]), float(vs[n]))
                assert distance_to_object(house0.objects[inst], point) < 0.3, (cat, inst)
                checked += 1
    assert checked >= 10


def test_walls_stop_motion(room_world: World) -> None:
    room_world.reset(episode(2.0, 3.0))
    obs = room_world.step(MoveAction(1.5, math.pi / 2))  # north, wall face at y = 3.95
    fb = obs.feedback
    assert fb is not None and fb.collided
    assert obs.pose.y == pytest.approx(3.95 - 0.18, abs=0.01)
    assert fb.distance_moved == pytest.approx(obs.pose.y - 3.0, abs=1e-9)
    assert fb.distance_moved < fb.commanded_distance == 1.5
    again = room_world.step(MoveAction(1.0, math.pi / 2))
    assert again.feedback is not None and again.feedback.collided
    assert again.feedback.distance_moved < 0.01


def test_low_clutter_stops_motion(room_world: World) -> None:
    """The 0.3 m box at x in [2.8, 3.2] blocks the body."""
    room_world.reset(episode(1.0, 1.0))
    obs = room_world.step(MoveAction(1.7, 0.0))
    assert obs.feedback is not None and obs.feedback.collided
    assert obs.pose.x == pytest.approx(2.8 - 0.18, abs=0.01)


def test_furniture_stops_motion(room_world: World) -> None:
    room_world.reset(episode(2.5, 3.0))
    obs = room_world.step(MoveAction(1.7, math.pi))  # west, into the chair at (1.0, 3.0)
    assert obs.feedback is not None and obs.feedback.collided
    assert 1.0 + 0.18 < obs.pose.x < 2.5


def test_free_motion_and_distance_cap(room_world: World) -> None:
    room_world.reset(episode(0.5, 2.0))
    obs = room_world.step(MoveAction(3.0, 0.0))  # capped at 1.7, nothing in the way
    assert obs.feedback is not None and not obs.feedback.collided
    assert obs.feedback.distance_moved == pytest.approx(1.7)
    assert obs.pose.x == pytest.approx(2.2) and obs.pose.yaw == 0.0


def test_slide_follows_the_wall(room_layout: Layout) -> None:
    with World(room_layout, WorldConfig(slide=True)) as world:
        world.reset(episode(2.0, 3.5))
        obs = world.step(MoveAction(1.0, math.radians(60)))
        assert obs.feedback is not None and obs.feedback.collided
        assert obs.pose.x > 2.0 + 0.5 * 0.5  # went further east than the blocked diagonal allows


def test_stop_and_step_limit_end_the_episode(room_world: World) -> None:
    room_world.reset(episode(2.0, 2.0, max_steps=2))
    first = room_world.step(MoveAction(0.0, 1.0))
    assert not first.done and first.step == 1 and first.pose.yaw == 1.0
    second = room_world.step(MoveAction(0.2, 0.0))
    assert second.done and second.step == 2
    with pytest.raises(RuntimeError, match="reset"):
        room_world.step(STOP)
    room_world.reset(episode(2.0, 2.0))
    stopped = room_world.step(STOP)
    assert stopped.done and stopped.step == 1


def test_observation_carries_no_ground_truth(room_world: World) -> None:
    obs = room_world.reset(episode(2.0, 2.0))
    assert isinstance(obs, Observation)
    assert set(vars(obs)) == {"panorama", "pose", "step", "feedback", "done"}
    assert not any(isinstance(v, GroundTruth) for v in vars(room_world).values())


def test_bad_episode_inputs(room_world: World) -> None:
    with pytest.raises(ValueError, match="couch"):
        room_world.reset(EpisodeSpec("t", "test", 0, "couch", Pose(2.0, 2.0), 0))
    with pytest.raises(ValueError, match="overlaps"):
        room_world.reset(episode(3.0, 1.0))  # inside the box
    with pytest.raises(ValueError, match="unknown scene generator"):
        World().reset(episode(2.0, 2.0, scene="castles"))


def test_random_walk_never_leaves_free_space(
    house0: Layout, house0_gt: GroundTruth, house0_world: World
) -> None:
    start = _open_spot(house0_gt)
    house0_world.reset(EpisodeSpec("w", "houses", 0, "bed", Pose(*start), 0, 60))
    rng = np.random.default_rng(1)
    bx0, by0, bx1, by1 = house0.bounds
    for _ in range(25):
        obs = house0_world.step(
            MoveAction(float(rng.uniform(0.3, 1.7)), float(rng.uniform(-math.pi, math.pi)))
        )
        assert bx0 < obs.pose.x < bx1 and by0 < obs.pose.y < by1
        assert not house0_world._collides(obs.pose.x, obs.pose.y)
        assert house0_gt.is_navigable(obs.pose.xy)
