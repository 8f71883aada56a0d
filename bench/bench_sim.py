"""Benchmark of the pybullet world: panorama cost, scene build time, memory.

Prints figures, not pass/fail. Run from the checkout::

    PYTHONPATH=. python bench/bench_sim.py            # houses 0..4
    PYTHONPATH=. python bench/bench_sim.py --seeds 0 1 2 --repeats 20

Panorama cost is reported in ms and as a ratio to one ``getCameraImage``
call of the same scene and resolution, averaged over the K bearings (a
K-view panorama cannot be cheaper than about K such calls). Build time
covers layout generation, pybullet bodies, the navigable grid and the
geodesic field of every target present.
Memory is the process's peak resident set size (``ru_maxrss``).
"""

from __future__ import annotations

import argparse
import math
import resource
import statistics
import time

import numpy as np
import pybullet as p

from skillnav_core.sim import GroundTruth, SensorConfig, World, WorldConfig, generate_house
from skillnav_core.state import Pose


def _open_spot(gt: GroundTruth) -> Pose:
    i, j = np.unravel_index(int(np.argmax(gt.clearance)), gt.clearance.shape)
    x, y = gt.spec.cell_center(int(i), int(j))
    return Pose(x, y, 0.0)


def _one_call_ms(world: World, pose: Pose, repeats: int) -> float:
    """Median time of one bare getCameraImage, averaged over the panorama's bearings."""
    s = world.config.sensor
    client = world._client
    eye = [pose.x, pose.y, s.camera_height]
    proj = p.computeProjectionMatrixFOV(
        s.vfov_deg, s.width / s.height, s.near, s.max_depth, physicsClientId=client
    )
    per_bearing = []
    for k in range(s.directions):
        b = 2 * math.pi * k / s.directions
        target = [
            pose.x + math.cos(b) * math.cos(s.pitch),
            pose.y + math.sin(b) * math.cos(s.pitch),
            s.camera_height + math.sin(s.pitch),
        ]
        view = p.computeViewMatrix(eye, target, [0, 0, 1], physicsClientId=client)
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            p.getCameraImage(
                s.width, s.height, view, proj, renderer=p.ER_TINY_RENDERER, physicsClientId=client
            )
            times.append(time.perf_counter() - t0)
        per_bearing.append(statistics.median(times))
    return 1000 * statistics.mean(per_bearing)


def main() -> None:
    """Run the benchmark and print one line per house plus a summary."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--repeats", type=int, default=10)
    parser.add_argument("--width", type=int, default=SensorConfig().width)
    parser.add_argument("--height", type=int, default=SensorConfig().height)
    args = parser.parse_args()
    config = WorldConfig(sensor=SensorConfig(width=args.width, height=args.height))

    pano_ms, ratios, builds = [], [], []
    print(f"resolution {args.width}x{args.height}, {config.sensor.directions} views, tiny renderer")
    for seed in args.seeds:
        t0 = time.perf_counter()
        layout = generate_house(seed)
        world = World(layout, config)
        gt = GroundTruth(layout)
        for cat in gt.targets_present:
            gt.field(cat)
        build = time.perf_counter() - t0
        pose = _open_spot(gt)
        times = []
        for _ in range(args.repeats):
            world._pano_cache = None  # measure rendering, not the position cache
            t1 = time.perf_counter()
            world.panorama(pose)
            times.append(time.perf_counter() - t1)
        ms = 1000 * statistics.median(times)
        one = _one_call_ms(world, pose, args.repeats)
        parts = sum(len(o.parts) for o in layout.objects)
        print(
            f"house {seed:4d}: {len(layout.rooms)} rooms {layout.area:5.1f} m2 "
            f"{len(layout.objects):3d} bodies {parts:4d} parts | build+geodesic {build:5.2f} s | "
            f"panorama {ms:6.1f} ms = {ms / one:4.1f} x one getCameraImage ({one:5.1f} ms)"
        )
        pano_ms.append(ms)
        ratios.append(ms / one)
        builds.append(build)
        world.close()
    rss_mib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(
        f"median panorama {statistics.median(pano_ms):.1f} ms "
        f"(ratio {statistics.median(ratios):.2f}); "
        f"max build+geodesic {max(builds):.2f} s; peak RSS {rss_mib:.0f} MiB"
    )


if __name__ == "__main__":
    main()
