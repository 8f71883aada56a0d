"""Benchmark: milliseconds of mapping per agent step on synthetic panoramas.

Mapping (depth projection, value-map update and read-back, occupancy,
surroundings) should stay within ~10 % of a 150-250 ms step, i.e. about
15 ms for 6 views of 256x192 on one core. Panoramas are rendered before the
clock starts; only the mapping is timed.

Run: ``PYTHONPATH=. python bench/bench_mapping.py [--steps 40] [--width 256 --height 192]``
"""

from __future__ import annotations

import argparse
import itertools
import os
import time

# One core, as in the budget; set before numpy/OpenCV start their thread pools.
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import cv2
import numpy as np

from skillnav_core.mapping import Mapper, scan_panorama, surroundings
from skillnav_core.mapping.synthetic import Box, box_room, render_panorama
from skillnav_core.state import Panorama, Pose


def _walk(steps: int) -> list[Pose]:
    # A loop around a 6 m x 5 m room, 0.5 m per step, then again.
    corners = np.array([[-2.0, -1.5], [2.0, -1.5], [2.0, 2.0], [-2.0, 2.0], [-2.0, -1.5]])
    points: list[Pose] = []
    while len(points) < steps:
        for a, b in itertools.pairwise(corners):
            n = max(1, int(np.linalg.norm(b - a) / 0.5))
            for t in np.linspace(0.0, 1.0, n, endpoint=False):
                p = a + t * (b - a)
                points.append(Pose(float(p[0]), float(p[1])))
    return points[:steps]


def main() -> None:
    """Render a walk, then time the mapping of each step and print ms per step."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=40)
    parser.add_argument("--width", type=int, default=256)
    parser.add_argument("--height", type=int, default=192)
    args = parser.parse_args()
    cv2.setNumThreads(1)

    scene = box_room(
        -3.0,
        -2.5,
        3.0,
        2.5,
        doors=[("east", 0.0, 1.0), ("north", -1.0, 1.0)],
        obstacles=[Box((0.3, 0.3, 0.0), (0.9, 0.9, 0.7)), Box((-1.2, -0.6, 0.0), (-0.8, 0.2, 1.2))],
    )
    poses = _walk(args.steps)
    panos: list[Panorama] = [
        render_panorama(scene, p, width=args.width, height=args.height) for p in poses
    ]
    rng = np.random.default_rng(0)
    scores = rng.uniform(0.0, 10.0, size=(len(poses), 6))

    mapper = Mapper()
    mapper.step(poses[0], panos[0], scores[0])  # warm-up (first allocation, imports)
    parts: dict[str, list[float]] = {
        k: [] for k in ("scan", "update", "occupancy", "read", "surroundings", "total")
    }
    for pose, pano, s in zip(poses, panos, scores):
        t0 = time.perf_counter()
        scan = scan_panorama(pano, pose, mapper.config.scan)
        t1 = time.perf_counter()
        mapper.value_map.update(pose, scan, s)
        t2 = time.perf_counter()
        mapper.occupancy.integrate(pose, scan)
        mapper.occupancy.mark_visited(pose)
        t3 = time.perf_counter()
        values = mapper.value_map.read(pose, scan, disks=[((0.6, 0.6), 0.5, 10.0)])
        t4 = time.perf_counter()
        surroundings(pose, scan, values, mapper.occupancy, 3.0)
        t5 = time.perf_counter()
        for key, dt in zip(parts, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t5 - t0)):
            parts[key].append(dt * 1e3)

    print(f"mapping, {len(poses)} steps, 6 views of {args.width}x{args.height}, one thread")
    for key, ms in parts.items():
        arr = np.array(ms)
        print(f"  {key:<13} median {np.median(arr):6.2f} ms   p90 {np.percentile(arr, 90):6.2f} ms")
    print(f"  map memory    {mapper.nbytes / 1024:.0f} KiB")
    print(f"ms/step: {np.median(parts['total']):.2f}")


if __name__ == "__main__":
    main()
