"""Ground truth: the distance field, success cells and geodesic distances."""

from __future__ import annotations

import heapq
import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from skillnav_core.sim import D_SUCC, GroundTruth, Layout, distance_field


def dijkstra(passable: np.ndarray, sources: np.ndarray) -> np.ndarray:
    """Reference 8-connected Dijkstra with sqrt(2) diagonals."""
    rows, cols = passable.shape
    dist = np.full(passable.shape, np.inf)
    heap = []
    for i, j in zip(*np.nonzero(np.isfinite(sources) & passable), strict=True):
        dist[i, j] = sources[i, j]
        heap.append((float(sources[i, j]), int(i), int(j)))
    heapq.heapify(heap)
    while heap:
        d, i, j = heapq.heappop(heap)
        if d > dist[i, j]:
            continue
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                a, b = i + di, j + dj
                if (di or dj) and 0 <= a < rows and 0 <= b < cols and passable[a, b]:
                    nd = d + (math.sqrt(2.0) if di and dj else 1.0)
                    if nd < dist[a, b]:
                        dist[a, b] = nd
                        heapq.heappush(heap, (nd, a, b))
    return dist


@st.composite
def grids(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """A random obstacle grid and one to three sources with small start offsets."""
    rows = draw(st.integers(1, 24))
    cols = draw(st.integers(1, 24))
    seed = draw(st.integers(0, 2**32 - 1))
    density = draw(st.floats(0.0, 0.5))
    rng = np.random.default_rng(seed)
    passable = rng.random((rows, cols)) >= density
    sources = np.full((rows, cols), np.inf)
    for _ in range(draw(st.integers(1, 3))):
        sources[rng.integers(rows), rng.integers(cols)] = float(rng.integers(0, 3))
    return passable, sources


@given(grids())
@settings(max_examples=60)
def test_distance_field_equals_dijkstra(case: tuple[np.ndarray, np.ndarray]) -> None:
    passable, sources = case
    got = distance_field(passable, sources, 1.0)
    want = dijkstra(passable, sources)
    assert np.array_equal(np.isinf(got), np.isinf(want))
    finite = np.isfinite(want)
    assert np.allclose(got[finite], want[finite], atol=1e-6)


def test_distance_field_scales_with_resolution() -> None:
    passable = np.ones((5, 40), bool)
    sources = np.full(passable.shape, np.inf)
    sources[2, 0] = 0.0
    assert distance_field(passable, sources, 0.05)[2, 39] == pytest.approx(39 * 0.05)


@pytest.fixture(scope="module")
def success_cells(house0_gt: GroundTruth) -> dict[str, np.ndarray]:
    out = {}
    for cat in house0_gt.targets_present:
        i, j = np.nonzero(house0_gt.success_mask(cat))
        xs = house0_gt.spec.x0 + (j + 0.5) * house0_gt.spec.res
        ys = house0_gt.spec.y0 + (i + 0.5) * house0_gt.spec.res
        out[cat] = np.stack([xs, ys], axis=1)
    return out


@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.integers(0, 5))
@example(u=0.75, v=0.875, k=0)  # found by Hypothesis: rounding once gave -6e-9 on a success cell
@settings(max_examples=150)
def test_geodesic_at_least_euclidean(
    house0: Layout,
    house0_gt: GroundTruth,
    success_cells: dict[str, np.ndarray],
    u: float,
    v: float,
    k: int,
) -> None:
    """Geodesic >= straight-line distance to the nearest success cell (its square)."""
    cats = house0_gt.targets_present
    cat = cats[k % len(cats)]
    x0, y0, x1, y1 = house0.bounds
    x, y = x0 + u * (x1 - x0), y0 + v * (y1 - y0)
    geo = house0_gt.geodesic((x, y), cat)
    half = house0_gt.spec.res / 2
    gap = np.maximum(np.abs(success_cells[cat] - [x, y]) - half, 0.0)
    euclid = float(np.sqrt((gap**2).sum(axis=1)).min())
    assert geo >= euclid - 1e-9


def test_success_cells_are_near_their_target(house0: Layout, house0_gt: GroundTruth) -> None:
    for cat in house0_gt.targets_present:
        mask = house0_gt.success_mask(cat)
        assert mask.any() and not (mask & ~house0_gt.navigable).any()
        gx, gy = house0_gt.spec.centers()
        near = np.zeros_like(mask)
        for obj in house0.instances(cat):
            bx0, by0, bx1, by1 = obj.bounds_xy
            dx = np.maximum(np.maximum(bx0 - gx, gx - bx1), 0.0)
            dy = np.maximum(np.maximum(by0 - gy, gy - by1), 0.0)
            near |= np.hypot(dx, dy) <= D_SUCC + house0_gt.spec.res
        assert not (mask & ~near).any()


def test_geodesic_zero_on_success_and_positive_elsewhere(house0_gt: GroundTruth) -> None:
    cat = house0_gt.targets_present[0]
    i, j = map(int, np.argwhere(house0_gt.success_mask(cat))[0])
    xy = house0_gt.spec.cell_center(i, j)
    assert house0_gt.is_success(xy, cat)
    assert house0_gt.geodesic(xy, cat) == 0.0
    field = house0_gt.field(cat)
    reachable = np.isfinite(field) & ~house0_gt.success_mask(cat)
    assert (field[reachable] > 0).all()


def test_absent_or_outside_is_infinite(house0_gt: GroundTruth) -> None:
    absent = [c for c in ("ottoman", "bench", "table") if c not in house0_gt.categories_present]
    if absent:
        assert house0_gt.geodesic((1.0, 1.0), absent[0]) == math.inf
    far = (house0_gt.spec.x0 - 5.0, house0_gt.spec.y0 - 5.0)
    assert house0_gt.geodesic(far, house0_gt.targets_present[0]) == math.inf
    assert not house0_gt.is_success(far, house0_gt.targets_present[0])


def test_unknown_category_is_an_error(house0_gt: GroundTruth) -> None:
    with pytest.raises(ValueError, match="couch.*known categories"):
        house0_gt.geodesic((1.0, 1.0), "couch")


def test_success_does_not_leak_through_walls(room_layout: Layout) -> None:
    """Cells behind a wall are never success cells, even within 1 m straight-line."""
    gt = GroundTruth(room_layout)
    mask = gt.success_mask("chair")
    gx, gy = gt.spec.centers()
    assert not (mask & ((gx < 0.0) | (gy > 4.0))).any()
    assert gt.is_success((1.6, 3.0), "chair") and not gt.is_success((3.0, 3.0), "chair")
